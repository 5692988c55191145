package io.github.diffkin;

/**
 * Product of exponentials: screw classification (spec/CONVENTIONS.md, section 5) and the
 * compilation to the canonical chain (section 6.3), {@code F_1 = G_1},
 * {@code F_i = G_{i-1}^-1 G_i}, {@code F_{n+1} = G_n^-1 base M tool}, where
 * {@code G_i = base H_i} is the world frame of axis {@code i} at home.
 */
final class Poe {
    private Poe() {}

    /** Checks the description and builds the robot; screws and M sit at {@code where}. */
    static Robot compile(
            double[][] screws, double[] M, PoeForm form, double[] base, double[] tool, Where where, Where root) {
        if (form == null) {
            throw where.at("form").error("unknown_form", "expected \"space\" or \"body\", got null");
        }
        if (screws == null || screws.length == 0) {
            throw where.at("screws").error("empty_chain", "expected at least one screw, got none");
        }
        Validation.rigid(M, where.at("M").toString());
        double[] T_base = Robot.transformOrIdentity(base, root.at("base"));
        double[] T_tool = Robot.transformOrIdentity(tool, root.at("tool"));
        int n = screws.length;
        JointType[] types = new JointType[n];
        double[] pitch = new double[n];
        double[] F = new double[16 * (n + 1)];
        double[] G_prev_inv = SE3.identity(new double[16]);
        double[] H = new double[16];
        double[] G = new double[16];
        double[] S = new double[6];
        for (int i = 0; i < n; i++) {
            Where ws = where.at("screws").index(i);
            checkShape(screws[i], ws);
            if (form == PoeForm.BODY) {
                SE3.adjointTimes(M, screws[i], S);
            } else {
                System.arraycopy(screws[i], 0, S, 0, 6);
            }
            types[i] = classify(screws[i], ws);
            pitch[i] = axisFrame(S, types[i], H);
            SE3.multiply(T_base, H, G);
            System.arraycopy(SE3.multiply(G_prev_inv, G, new double[16]), 0, F, 16 * i, 16);
            SE3.inverse(G, G_prev_inv);
        }
        double[] T_end = SE3.multiply(SE3.multiply(T_base, M, new double[16]), T_tool, new double[16]);
        System.arraycopy(SE3.multiply(G_prev_inv, T_end, new double[16]), 0, F, 16 * n, 16);
        return new Robot(F, types, pitch, null, T_base, T_tool);
    }

    private static void checkShape(double[] s, Where ws) {
        if (s == null || s.length != 6) {
            throw ws.error(
                    "wrong_shape",
                    "expected a screw of 6 numbers (wx, wy, wz, vx, vy, vz), got "
                            + (s == null ? "null" : s.length + " numbers"));
        }
        Validation.finite(s, ws.toString());
    }

    /**
     * Joint type from a screw: {@code |w| = 1} revolute (pitch 0) or screw, {@code w = 0}
     * with {@code |v| = 1} prismatic; anything else is rejected. Never normalises.
     */
    static JointType classify(double[] S, Where ws) {
        double nw = Math.sqrt(S[0] * S[0] + S[1] * S[1] + S[2] * S[2]);
        double nv = Math.sqrt(S[3] * S[3] + S[4] * S[4] + S[5] * S[5]);
        if (nw <= Validation.ZERO_TOL) {
            if (Math.abs(nv - 1) > Validation.UNIT_TOL) {
                throw ws.error("bad_prismatic_axis", "omega = 0, so expected a unit v (|v| = 1), got |v| = " + nv);
            }
            return JointType.PRISMATIC;
        }
        if (Math.abs(nw - 1) > Validation.UNIT_TOL) {
            throw ws.error(
                    "bad_screw_axis",
                    "expected |omega| = 1 (revolute or screw) or 0 (prismatic), got |omega| = " + nw
                            + " (diffkin never normalises a screw)");
        }
        double h = S[0] * S[3] + S[1] * S[4] + S[2] * S[5];
        return Math.abs(h) <= Validation.ZERO_TOL ? JointType.REVOLUTE : JointType.SCREW;
    }

    /**
     * A frame {@code H} with z along the axis of the space screw {@code S} and origin on it
     * (the point nearest the origin; the origin itself for a prismatic joint).
     *
     * @return the pitch {@code h = w . v}
     */
    private static double axisFrame(double[] S, JointType type, double[] H) {
        double[] z = new double[3];
        double[] r = new double[3];
        double h = 0;
        if (type == JointType.PRISMATIC) {
            double nv = Math.sqrt(S[3] * S[3] + S[4] * S[4] + S[5] * S[5]);
            z[0] = S[3] / nv;
            z[1] = S[4] / nv;
            z[2] = S[5] / nv;
        } else {
            double nw2 = S[0] * S[0] + S[1] * S[1] + S[2] * S[2];
            double nw = Math.sqrt(nw2);
            z[0] = S[0] / nw;
            z[1] = S[1] / nw;
            z[2] = S[2] / nw;
            h = (S[0] * S[3] + S[1] * S[4] + S[2] * S[5]) / nw2;
            r[0] = (S[1] * S[5] - S[2] * S[4]) / nw2;
            r[1] = (S[2] * S[3] - S[0] * S[5]) / nw2;
            r[2] = (S[0] * S[4] - S[1] * S[3]) / nw2;
        }
        frameFromZ(z, r, H);
        return h;
    }

    /** A rigid frame with the given unit z axis and origin; x from the world axis least along z. */
    static void frameFromZ(double[] z, double[] origin, double[] H) {
        double ax = Math.abs(z[0]), ay = Math.abs(z[1]), az = Math.abs(z[2]);
        int k = ax <= ay && ax <= az ? 0 : (ay <= az ? 1 : 2);
        double[] x = {0, 0, 0};
        x[k] = 1;
        double dot = x[0] * z[0] + x[1] * z[1] + x[2] * z[2];
        for (int i = 0; i < 3; i++) {
            x[i] -= dot * z[i];
        }
        double nx = Math.sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        for (int i = 0; i < 3; i++) {
            x[i] /= nx;
        }
        double[] y = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
        for (int i = 0; i < 3; i++) {
            H[4 * i] = x[i];
            H[4 * i + 1] = y[i];
            H[4 * i + 2] = z[i];
            H[4 * i + 3] = origin[i];
        }
        H[12] = 0;
        H[13] = 0;
        H[14] = 0;
        H[15] = 1;
    }
}
