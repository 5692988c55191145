package io.github.diffkin;

/**
 * A chain joint that follows another (spec/CONVENTIONS.md, section 6.5, URDF {@code <mimic>}):
 * its value is {@code multiplier * q_leader + offset}. The leader is an independent joint of
 * the same chain, or an off-chain leader of the robot ({@link Robot#offChain()}).
 *
 * @param leader         the leader's chain joint index, or its index in
 *                       {@link Robot#offChain()} when {@code leaderOffChain}
 * @param multiplier     the factor on the leader's value
 * @param offset         rad, or m for a prismatic follower
 * @param leaderOffChain whether the leader is an off-chain leader
 */
public record Mimic(int leader, double multiplier, double offset, boolean leaderOffChain) {
    /**
     * A follower of chain joint {@code leader}.
     *
     * @param leader     the chain joint index of the leader, an independent joint
     * @param multiplier the factor on the leader's value
     * @param offset     rad, or m for a prismatic follower
     */
    public Mimic(int leader, double multiplier, double offset) {
        this(leader, multiplier, offset, false);
    }

    /**
     * @param leader     the index of the leader in {@link Robot#offChain()}
     * @param multiplier the factor on the leader's value
     * @param offset     rad, or m for a prismatic follower
     * @return a follower of that off-chain leader
     */
    public static Mimic offChain(int leader, double multiplier, double offset) {
        return new Mimic(leader, multiplier, offset, true);
    }
}
