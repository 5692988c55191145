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
     * Per joint: link frame {@code i} in the moved joint frame, {@code moved_i^-1 W_i L_i}, so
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
        double[] W = new double[16 * n];  // home world frames of the joints
        System.arraycopy(F, 0, W, 0, 16);
        for (int i = 1; i < n; i++) {
            SE3.multiply(W, 16 * (i - 1), F, 16 * i, W, 16 * i);
        }
        double[] moved = W.clone();
        for (int i = 0; i + 1 < n; i++) {  // the last frame stays: F_{n+1} follows it
            moveToCommonNormal(W, i, moved);
        }
        start = java.util.Arrays.copyOfRange(moved, 0, 16);
        frameOffsets = new double[16 * n];
        double[] inverse = new double[16], D = new double[16];
        for (int i = 0; i < n; i++) {
            SE3.inverse(java.util.Arrays.copyOfRange(moved, 16 * i, 16 * i + 16), inverse);
            SE3.multiply(inverse, 0, W, 16 * i, frameOffsets, 16 * i);
            if (linkOffsets != null) {
                SE3.multiply(frameOffsets, 16 * i, linkOffsets, 16 * i, frameOffsets, 16 * i);
            }
            if (i > 0) {
                SE3.inverse(java.util.Arrays.copyOfRange(moved, 16 * (i - 1), 16 * i), inverse);
                SE3.multiply(inverse, 0, moved, 16 * i, D, 0);
                decompose(D, i);
            }
        }
    }

    /** Moves frame {@code i} of {@code moved} to the common normal with axis {@code i + 1}. */
    private static void moveToCommonNormal(double[] W, int i, double[] moved) {
        int b = 16 * i, c = 16 * (i + 1);
        double[] z = {W[b + 2], W[b + 6], W[b + 10]}, o = {W[b + 3], W[b + 7], W[b + 11]};
        double[] zNext = {W[c + 2], W[c + 6], W[c + 10]};
        double[] d = {W[c + 3] - o[0], W[c + 7] - o[1], W[c + 11] - o[2]};
        double[] normal = cross(z, zNext);
        double normalNorm = norm(normal), dNorm = norm(d);
        double[] x;
        double t = 0;  // the foot o + t z
        if (normalNorm > 1e-9) {
            x = scale(normal, 1 / normalNorm);
            t = dot(cross(d, zNext), normal) / (normalNorm * normalNorm);
        } else {
            double along = dot(z, d);
            double[] across = {d[0] - along * z[0], d[1] - along * z[1], d[2] - along * z[2]};
            double acrossNorm = norm(across);
            x = acrossNorm > 1e-12 * (1 + dNorm) ? scale(across, 1 / acrossNorm)
                    : new double[] {W[b], W[b + 4], W[b + 8]};
        }
        if (Math.abs(t) > 10 * (1 + dNorm)) {  // far away, the step would lose digits
            return;
        }
        // Cancellation leaves x off the perpendicular to z by up to 1e-16 / |normal| (or
        // / |across|): taken out again, so that the moved frame is rigid whatever x's direction.
        double along = dot(z, x);
        x = new double[] {x[0] - along * z[0], x[1] - along * z[1], x[2] - along * z[2]};
        x = scale(x, 1 / norm(x));
        double[] y = cross(z, x);
        for (int r = 0; r < 3; r++) {
            moved[b + 4 * r] = x[r];
            moved[b + 4 * r + 1] = y[r];
            moved[b + 4 * r + 3] = o[r] + t * z[r];
        }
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
            ct, -st, 0, length,
            ca * st, ca * ct, -sa, -sa * offset,
            sa * st, sa * ct, ca, ca * offset,
            0, 0, 0, 1};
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
