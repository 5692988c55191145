package io.github.diffkin;

/**
 * A joint that follows another (spec/CONVENTIONS.md, section 6.5, URDF {@code <mimic>}): its
 * value is {@code multiplier * q_leader + offset}.
 *
 * @param leader     the chain index of the leading joint, an independent joint of the same chain
 * @param multiplier the factor on the leader's value
 * @param offset     rad, or m for a prismatic follower
 */
public record Mimic(int leader, double multiplier, double offset) {
}
