package io.github.diffkin;

/**
 * Scratch buffers for one evaluation of a {@link Robot}: with a workspace the calls
 * {@link Robot#fk}, {@link Robot#frames}, {@link Robot#jacobian}, {@link Robot#fkJacobian}
 * and {@link Robot#jacobians} allocate nothing ({@code jacobians} grows its buffers on its
 * first call for a chain, and allocates nothing after that).
 *
 * <p>Not thread-safe: give each thread its own workspace (one per thread, reused across
 * calls and across robots of at most {@link #capacity()} chain joints, mimic followers
 * included: {@link Robot#chainSize()}). Its contents between calls are unspecified.
 */
public final class Workspace {
    /** Current pose in the chain walk, row-major 4x4. */
    final double[] T = new double[16];
    /** World axis {@code z_i} of each chain joint, {@code 3 * capacity}. */
    final double[] z;
    /** World point {@code o_i} on each joint axis, {@code 3 * capacity}. */
    final double[] o;
    /** Joint value, angle of its turn, and that angle's sine and cosine, {@code capacity} each. */
    final double[] value;

    final double[] angle;
    final double[] s;
    final double[] c;
    /** The link poses of {@code jacobians}, {@code 16 (chain size + 1)}; grown on use. */
    double[] links = new double[0];
    /** Which link poses {@code jacobians} needs, {@code chain size + 1}; grown on use. */
    boolean[] needed = new boolean[0];
    /** The space column of each chain joint, {@code 6 * chain size}; grown on use. */
    double[] space = new double[0];
    /** One pose of a frame on a link. */
    final double[] frame = new double[16];

    private final int capacity;

    /**
     * @param capacity the largest chain size of the robots it will serve, at least 1
     * @throws DiffkinException {@code wrong_shape} when {@code capacity < 1}
     */
    public Workspace(int capacity) {
        if (capacity < 1) {
            throw new DiffkinException("wrong_shape", "workspace: expected capacity >= 1, got " + capacity);
        }
        this.capacity = capacity;
        this.z = new double[3 * capacity];
        this.o = new double[3 * capacity];
        this.value = new double[capacity];
        this.angle = new double[capacity];
        this.s = new double[capacity];
        this.c = new double[capacity];
    }

    /** @return the largest chain size this workspace serves */
    public int capacity() {
        return capacity;
    }

    /** Grows the buffers of {@code jacobians} to a chain of {@code chainSize} joints. */
    void requireFrames(int chainSize) {
        if (links.length < 16 * (chainSize + 1)) {
            links = new double[16 * (chainSize + 1)];
            needed = new boolean[chainSize + 1];
            space = new double[6 * chainSize];
        }
    }

    /** {@code wrong_shape} unless this workspace serves a chain of {@code chainSize} joints. */
    void require(int chainSize) {
        if (chainSize > capacity) {
            throw new DiffkinException(
                    "wrong_shape",
                    "workspace: made for a chain of at most " + capacity + " joints, this robot has " + chainSize);
        }
    }
}
