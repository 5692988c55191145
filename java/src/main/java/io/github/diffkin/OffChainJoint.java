package io.github.diffkin;

/**
 * An off-chain leader (spec/CONVENTIONS.md, section 6.5): a joint that is not on the chain
 * (it moves another branch of the robot, such as a gripper's other finger) and acts on the
 * chain only through the chain joints that follow it. It is a joint variable, an entry of
 * {@code q} and a column of every Jacobian, at the place of its first follower. Checked by
 * {@link Robot#withJointInfo(java.util.List, java.util.List)}.
 *
 * @param name  its name, unique among all the robot's joint names; not empty
 * @param type  {@link JointType#REVOLUTE} or {@link JointType#PRISMATIC}
 * @param lower the lower limit, rad or m; {@code -Infinity} when unlimited
 * @param upper the upper limit, rad or m; {@code +Infinity} when unlimited
 */
public record OffChainJoint(String name, JointType type, double lower, double upper) {
    /**
     * @param name its name
     * @param type revolute or prismatic
     * @return an off-chain leader without limits
     */
    public static OffChainJoint unlimited(String name, JointType type) {
        return new OffChainJoint(name, type, Double.NEGATIVE_INFINITY, Double.POSITIVE_INFINITY);
    }

    /** @return whether both limits are finite */
    public boolean limited() {
        return Double.isFinite(lower) && Double.isFinite(upper);
    }
}
