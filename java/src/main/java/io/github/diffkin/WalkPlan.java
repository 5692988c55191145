package io.github.diffkin;

/**
 * The canonical chain in the form the fast walk of {@link Robot#fk} and {@link Robot#jacobian}
 * takes (spec/CONVENTIONS.md, section 6.3, and the C++ kernel's {@code plan_batch_walk}):
 * {@code T(q) = start J'_1 L_2 J'_2 ... L_n J'_n F_{n+1}} with {@code L_i = Tx(a_i) Rx(alpha_i)}
 * and {@code J'_i = Rz(theta0_i + angle) Tz(d0_i + shift)}. Each joint frame but the last is
 * moved along and about its own axis, which changes no motion, until its x axis is the
 * common normal to the next joint's axis (unless that normal's foot is more than
 * {@code 10 (1 + d)} m away, d the distance between the joint origins); a step that does not
 * then take the form {@code Tx Rx Rz Tz} to 1e-14 stays a general rigid product {@code G_i}.
 */
final class WalkPlan {
    /** Row-major 4x4 pose of the first (moved) joint frame. */
    final double[] start;
    /** Per joint: whether the step before it is the general product {@code G[16 i ..]}. */
    final boolean[] general;

    final double[] G;
    final double[] a, cosAlpha, sinAlpha, theta0, cosTheta0, sinTheta0, d0;
    /**
     * Per joint: link frame {@code i} in the moved joint frame, {@code M_i^-1 L_i} ({@code M_i}
     * the move of joint frame {@code i}, in its own frame), so
     * that {@code frames[i]} is the walk's pose after joint {@code i} times it.
     */
    final double[] frameOffsets;

    /**
     * @param F           {@code F_1 .. F_{n+1}}, row-major, 16 entries each
     * @param linkOffsets {@code L_i}, 16 entries each, or null when all are I
     */
    WalkPlan(double[] F, int n, double[] linkOffsets) {
        general = new boolean[n];
        G = new double[16 * n];
        a = new double[n];
        cosAlpha = new double[n];
        sinAlpha = new double[n];
        theta0 = new double[n];
        cosTheta0 = new double[n];
        sinTheta0 = new double[n];
        d0 = new double[n];
        java.util.Arrays.fill(cosAlpha, 1);
        java.util.Arrays.fill(cosTheta0, 1);
        // Each joint frame's move M_i, in its own frame; each step M_{i-1}^-1 F_i M_i. Made from
        // the relative transforms F_i, never from world frames accumulated along the chain, so
        // that a step carries its own rounding only, at any length of chain.
        double[] moves = new double[16 * n];
        for (int i = 0; i < n; i++) {
            moves[16 * i] = moves[16 * i + 5] = moves[16 * i + 10] = moves[16 * i + 15] = 1;
        }
        for (int i = 0; i + 1 < n; i++) { // the last frame stays: F_{n+1} follows it
            moveToCommonNormal(F, i, moves);
        }
        start = new double[16];
        SE3.multiply(F, 0, moves, 0, start, 0);
        frameOffsets = new double[16 * n];
        double[] inverse = new double[16], previous = new double[16], step = new double[16], D = new double[16];
        for (int i = 0; i < n; i++) {
            SE3.inverse(java.util.Arrays.copyOfRange(moves, 16 * i, 16 * i + 16), inverse);
            if (linkOffsets != null) {
                SE3.multiply(inverse, 0, linkOffsets, 16 * i, frameOffsets, 16 * i);
            } else {
                System.arraycopy(inverse, 0, frameOffsets, 16 * i, 16);
            }
            if (i > 0) {
                SE3.multiply(F, 16 * i, moves, 16 * i, step, 0);
                SE3.multiply(previous, 0, step, 0, D, 0);
                decompose(D, i);
            }
            System.arraycopy(inverse, 0, previous, 0, 16);
        }
    }

    /**
     * Moves joint frame {@code i} along and about its own axis to the common normal with axis
     * {@code i + 1}: writes the move {@code Rz(phi) Tz(t)} to {@code moves[16 i ..]}. Found in
     * frame {@code i}, where axis {@code i} is z through the origin and axis {@code i + 1} is
     * {@code F_{i+1}}'s z through its origin.
     */
    private static void moveToCommonNormal(double[] F, int i, double[] moves) {
        int b = 16 * i, c = 16 * (i + 1);
        double[] z = {0, 0, 1};
        double[] zNext = {F[c + 2], F[c + 6], F[c + 10]};
        double[] d = {F[c + 3], F[c + 7], F[c + 11]};
        double[] normal = cross(z, zNext);
        double normalNorm = norm(normal), dNorm = norm(d);
        double[] x;
        double t = 0; // the foot t z
        if (normalNorm > 1e-9) {
            x = scale(normal, 1 / normalNorm);
            t = dot(cross(d, zNext), normal) / (normalNorm * normalNorm);
        } else {
            double[] across = {d[0], d[1], 0};
            double acrossNorm = norm(across);
            x = acrossNorm > 1e-12 * (1 + dNorm) ? scale(across, 1 / acrossNorm) : new double[] {1, 0, 0};
        }
        if (Math.abs(t) > 10 * (1 + dNorm)) { // far away, the step would lose digits
            return;
        }
        // x is taken into the plane z = 0 again, so that the move is rigid whatever x's direction.
        x[2] = 0;
        x = scale(x, 1 / norm(x));
        double[] y = cross(z, x);
        for (int r = 0; r < 3; r++) {
            moves[b + 4 * r] = x[r];
            moves[b + 4 * r + 1] = y[r];
        }
        moves[b + 11] = t;
    }

    /** Step {@code D} between moved frames {@code i - 1} and {@code i}, as {@code Tx Rx Rz Tz} or general. */
    private void decompose(double[] D, int i) {
        double scale = 1 + Math.max(Math.abs(D[3]), Math.max(Math.abs(D[7]), Math.abs(D[11])));
        // Rounding leaves 1e-17 where the description has 0: such parts are set to 0.
        // turn() makes alpha's cos and sin exact near 0 as well; theta itself is kept.
        double theta = exact(Math.atan2(-D[1], D[0]), 1);
        double[] turnAlpha = turn(Math.atan2(-D[6], D[10])), turnTheta = turn(theta);
        double ca = turnAlpha[0], sa = turnAlpha[1], ct = turnTheta[0], st = turnTheta[1];
        double length = exact(D[3], scale), offset = exact(ca * D[11] - sa * D[7], scale);
        double[] form = {
            ct, -st, 0, length, ca * st, ca * ct, -sa, -sa * offset, sa * st, sa * ct, ca, ca * offset, 0, 0, 0, 1
        };
        double rotation = 0, translation = 0;
        for (int r = 0; r < 3; r++) {
            for (int k = 0; k < 3; k++) {
                rotation = Math.max(rotation, Math.abs(form[4 * r + k] - D[4 * r + k]));
            }
            translation = Math.max(translation, Math.abs(form[4 * r + 3] - D[4 * r + 3]));
        }
        if (rotation <= 1e-14 && translation <= 1e-14 * scale) {
            a[i] = length;
            cosAlpha[i] = ca;
            sinAlpha[i] = sa;
            theta0[i] = theta;
            cosTheta0[i] = ct;
            sinTheta0[i] = st;
            d0[i] = offset;
        } else {
            general[i] = true;
            System.arraycopy(D, 0, G, 16 * i, 16);
        }
    }

    /**
     * cos and sin of an angle, made exactly 0 and +-1 within 1e-15 of a multiple of pi/2, where
     * the walk then swaps axes instead of rotating them.
     */
    private static double[] turn(double angle) {
        double c = Math.cos(angle), s = Math.sin(angle);
        if (Math.abs(c) <= 1e-15) {
            c = 0;
            s = Math.signum(s);
        }
        if (Math.abs(s) <= 1e-15) {
            s = 0;
            c = Math.signum(c);
        }
        return new double[] {c, s};
    }

    private static double exact(double x, double unit) {
        return Math.abs(x) <= 1e-15 * unit ? 0 : x;
    }

    private static double[] cross(double[] u, double[] v) {
        return new double[] {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    }

    private static double dot(double[] u, double[] v) {
        return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    }

    private static double norm(double[] u) {
        return Math.sqrt(dot(u, u));
    }

    private static double[] scale(double[] u, double k) {
        return new double[] {k * u[0], k * u[1], k * u[2]};
    }
}
