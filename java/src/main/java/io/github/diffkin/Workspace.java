package io.github.diffkin;

/**
 * Scratch buffers for one evaluation of a {@link Robot}: with a workspace the calls
 * {@link Robot#fk}, {@link Robot#frames} and {@link Robot#jacobian} allocate nothing.
 *
 * <p>Not thread-safe: give each thread its own workspace (one per thread, reused across
 * calls and across robots of at most {@link #capacity()} joints). Its contents between
 * calls are unspecified.
 */
public final class Workspace {
    /** Current pose in the chain walk, row-major 4x4. */
    final double[] T = new double[16];
    /** World axis {@code z_i} of each joint, {@code 3 * capacity}. */
    final double[] z;
    /** World point {@code o_i} on each joint axis, {@code 3 * capacity}. */
    final double[] o;
    private final int capacity;

    /**
     * @param capacity the largest number of joints of the robots it will serve, at least 1
     * @throws IllegalArgumentException when {@code capacity < 1}
     */
    public Workspace(int capacity) {
        if (capacity < 1) {
            throw new IllegalArgumentException("Workspace: expected capacity >= 1, got " + capacity);
        }
        this.capacity = capacity;
        this.z = new double[3 * capacity];
        this.o = new double[3 * capacity];
    }

    /** @return the largest number of joints this workspace serves */
    public int capacity() {
        return capacity;
    }

    void require(int dof) {
        if (dof > capacity) {
            throw new IllegalArgumentException(
                    "Workspace: robot has " + dof + " joints, workspace capacity is " + capacity);
        }
    }
}
