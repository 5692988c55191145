package io.github.diffkin;

/**
 * One row of a Denavit–Hartenberg table (spec/CONVENTIONS.md, section 6.2), in the order of
 * a model file's joint object. Lengths in metres, angles in radians. {@code theta} and
 * {@code d} are offsets: the joint variable adds to {@code theta} (revolute) or {@code d}
 * (prismatic). For the modified convention {@code alpha} and {@code a} are Craig's
 * {@code alpha_{i-1}}, {@code a_{i-1}}. Values are checked by {@link Robot#fromDh}.
 *
 * @param type  {@link JointType#REVOLUTE} or {@link JointType#PRISMATIC}
 * @param a     link length (m)
 * @param alpha link twist (rad)
 * @param d     link offset (m)
 * @param theta joint angle offset (rad)
 */
public record DHJoint(JointType type, double a, double alpha, double d, double theta) {
    /** @return a revolute row */
    public static DHJoint revolute(double a, double alpha, double d, double theta) {
        return new DHJoint(JointType.REVOLUTE, a, alpha, d, theta);
    }

    /** @return a prismatic row */
    public static DHJoint prismatic(double a, double alpha, double d, double theta) {
        return new DHJoint(JointType.PRISMATIC, a, alpha, d, theta);
    }
}
