package io.github.diffkin;

/**
 * What a model says about one chain joint besides its motion (spec/CONVENTIONS.md, section
 * 6.5): a name, limits and, for a follower, whom it follows. Checked by
 * {@link Robot#withJointInfo}.
 *
 * @param name  the joint's name; null or empty for the default {@code joint<i + 1>}
 * @param lower the lower limit, rad or m; {@code -Infinity} when unlimited
 * @param upper the upper limit, rad or m; {@code +Infinity} when unlimited
 * @param mimic the joint it follows, or null for an independent joint
 */
public record JointInfo(String name, double lower, double upper, Mimic mimic) {
    /**
     * @param name the joint's name, or null for the default
     * @return an independent joint without limits
     */
    public static JointInfo unlimited(String name) {
        return new JointInfo(name, Double.NEGATIVE_INFINITY, Double.POSITIVE_INFINITY, null);
    }

    /** @return whether both limits are finite */
    public boolean limited() {
        return Double.isFinite(lower) && Double.isFinite(upper);
    }
}
