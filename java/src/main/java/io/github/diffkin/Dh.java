package io.github.diffkin;

import java.util.List;

/** Compiles a DH table to the canonical chain (spec/CONVENTIONS.md, sections 6.2 and 6.3). */
final class Dh {
    private Dh() {}

    /**
     * Link transform {@code C_i}: {@code Rz(theta) Tz(d) Tx(a) Rx(alpha)} (standard) or
     * {@code Rx(alpha) Tx(a) Rz(theta) Tz(d)} (modified), into {@code out[off .. off + 15]}.
     */
    static void link(DHConvention convention, DHJoint j, double[] out, int off) {
        double ct = Math.cos(j.theta()), st = Math.sin(j.theta());
        double ca = Math.cos(j.alpha()), sa = Math.sin(j.alpha());
        double a = j.a(), d = j.d();
        double[] C = convention == DHConvention.STANDARD
                ? new double[] {ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0, sa, ca, d, 0, 0, 0, 1}
                : new double[] {ct, -st, 0, a, st * ca, ct * ca, -sa, -d * sa, st * sa, ct * sa, ca, d * ca, 0, 0, 0, 1
                };
        System.arraycopy(C, 0, out, off, 16);
    }

    /** Checks the table and builds the robot; {@code joints} sit at {@code where}. */
    static Robot compile(
            List<DHJoint> joints, DHConvention convention, double[] base, double[] tool, Where where, Where root) {
        if (convention == null) {
            throw where.at("convention").error("unknown_convention", "expected \"standard\" or \"modified\", got null");
        }
        if (joints == null || joints.isEmpty()) {
            throw where.at("joints").error("empty_chain", "expected at least one joint, got none");
        }
        double[] T_base = Robot.transformOrIdentity(base, root.at("base"));
        double[] T_tool = Robot.transformOrIdentity(tool, root.at("tool"));
        int n = joints.size();
        JointType[] types = new JointType[n];
        double[] C = new double[16 * n];
        for (int i = 0; i < n; i++) {
            DHJoint j = joints.get(i);
            Where wj = where.at("joints").index(i);
            types[i] = check(j, wj);
            link(convention, j, C, 16 * i);
        }
        double[] F = new double[16 * (n + 1)];
        double[] C_n = java.util.Arrays.copyOfRange(C, 16 * (n - 1), 16 * n);
        if (convention == DHConvention.STANDARD) {
            System.arraycopy(T_base, 0, F, 0, 16);
            System.arraycopy(C, 0, F, 16, 16 * (n - 1));
            putProduct(C_n, T_tool, F, 16 * n);
            return new Robot(F, types, new double[n], C, T_base, T_tool);
        }
        putProduct(T_base, java.util.Arrays.copyOfRange(C, 0, 16), F, 0);
        System.arraycopy(C, 16, F, 16, 16 * (n - 1));
        System.arraycopy(T_tool, 0, F, 16 * n, 16);
        return new Robot(F, types, new double[n], null, T_base, T_tool);
    }

    private static JointType check(DHJoint j, Where wj) {
        if (j == null) {
            throw wj.error("wrong_type", "expected a DH joint, got null");
        }
        if (j.type() != JointType.REVOLUTE && j.type() != JointType.PRISMATIC) {
            throw wj.at("type")
                    .error(
                            "unknown_joint_type",
                            "expected \"revolute\" or \"prismatic\", got "
                                    + (j.type() == null
                                            ? "null"
                                            : Names.quote(j.type().id())));
        }
        finite(j.a(), wj, "a");
        finite(j.alpha(), wj, "alpha");
        finite(j.d(), wj, "d");
        finite(j.theta(), wj, "theta");
        return j.type();
    }

    private static void finite(double x, Where wj, String field) {
        if (!Double.isFinite(x)) {
            throw wj.at(field).error("non_finite", "expected a finite number, got " + x);
        }
    }

    private static void putProduct(double[] A, double[] B, double[] out, int off) {
        double[] AB = SE3.multiply(A, B, new double[16]);
        System.arraycopy(AB, 0, out, off, 16);
    }
}
