package io.github.diffkin;

/**
 * The rotation group: {@code [w]}, {@code vee}, {@code e^{[w]}} and {@code log R}
 * (spec/CONVENTIONS.md, sections 2 and 7).
 *
 * <p>A vector is a {@code double[3]}; a rotation or skew matrix is a row-major
 * {@code double[9]}, {@code R[3 * i + j]} = row {@code i}, column {@code j}. Each function
 * writes into {@code out} and returns it; {@code out} may be the input array. Angles are in
 * radians. Arrays of the wrong length throw {@link DiffkinException} {@code wrong_shape}.
 */
public final class SO3 {
    /** Below this angle the series forms replace the closed forms. */
    static final double SMALL_ANGLE = 0.1;

    private SO3() {}

    /**
     * Skew matrix, {@code [w] x = w × x}.
     *
     * @param w   {@code double[3]}
     * @param out {@code double[9]}
     * @return {@code out}
     */
    public static double[] hat(double[] w, double[] out) {
        Validation.length(w, 3, "w");
        Validation.length(out, 9, "out");
        double x = w[0], y = w[1], z = w[2];
        out[0] = 0;
        out[1] = -z;
        out[2] = y;
        out[3] = z;
        out[4] = 0;
        out[5] = -x;
        out[6] = -y;
        out[7] = x;
        out[8] = 0;
        return out;
    }

    /**
     * Inverse of {@link #hat}, reading the antisymmetric part of {@code W}.
     *
     * @param W   {@code double[9]} skew matrix
     * @param out {@code double[3]}
     * @return {@code out}
     */
    public static double[] vee(double[] W, double[] out) {
        Validation.length(W, 9, "W");
        Validation.length(out, 3, "out");
        double x = 0.5 * (W[7] - W[5]), y = 0.5 * (W[2] - W[6]), z = 0.5 * (W[3] - W[1]);
        out[0] = x;
        out[1] = y;
        out[2] = z;
        return out;
    }

    /**
     * Rodrigues' formula {@code R = I + (sin t / t) [w] + ((1 - cos t) / t^2) [w]^2},
     * {@code t = |w|}, with series coefficients for small {@code t}.
     *
     * @param w   {@code double[3]}, axis times angle (radians)
     * @param out {@code double[9]} rotation
     * @return {@code out}
     */
    public static double[] exp(double[] w, double[] out) {
        Validation.length(w, 3, "w");
        Validation.length(out, 9, "out");
        double x = w[0], y = w[1], z = w[2];
        double t2 = x * x + y * y + z * z;
        double t = Math.sqrt(t2);
        double a = sinc(t, t2), b = oneMinusCosOverT2(t, t2);
        out[0] = 1 - b * (y * y + z * z);
        out[1] = -a * z + b * x * y;
        out[2] = a * y + b * x * z;
        out[3] = a * z + b * x * y;
        out[4] = 1 - b * (x * x + z * z);
        out[5] = -a * x + b * y * z;
        out[6] = -a * y + b * x * z;
        out[7] = a * x + b * y * z;
        out[8] = 1 - b * (x * x + y * y);
        return out;
    }

    /**
     * Logarithm: the {@code w} with {@code |w|} in {@code [0, pi]} and {@code e^{[w]} = R}.
     * The angle is {@code atan2(|vee(R - R^T)| / 2, (tr R - 1) / 2)}, accurate over the whole
     * range. Past {@code pi/2} the axis comes from the symmetric part
     * {@code (R + R^T)/2 - cos t I = (1 - cos t) u u^T}, so that angles at and near
     * {@code pi} give a finite, accurate result (at exactly {@code pi} either sign of the axis
     * is a logarithm). The input is assumed to be a rotation; it is not checked.
     *
     * @param R   {@code double[9]} rotation
     * @param out {@code double[3]}
     * @return {@code out}
     */
    public static double[] log(double[] R, double[] out) {
        Validation.length(R, 9, "R");
        Validation.length(out, 3, "out");
        log(R, 3, out);
        return out;
    }

    /**
     * {@link #log(double[], double[])} of the rotation {@code R[i][j] = M[stride * i + j]},
     * written to {@code out[0..2]}; {@code stride} 3 reads a rotation, 4 a transform.
     */
    static void log(double[] M, int stride, double[] out) {
        int r1 = stride, r2 = 2 * stride;
        double r00 = M[0], r01 = M[1], r02 = M[2];
        double r10 = M[r1], r11 = M[r1 + 1], r12 = M[r1 + 2];
        double r20 = M[r2], r21 = M[r2 + 1], r22 = M[r2 + 2];
        double sx = 0.5 * (r21 - r12), sy = 0.5 * (r02 - r20), sz = 0.5 * (r10 - r01);
        double sinT = Math.sqrt(sx * sx + sy * sy + sz * sz);
        double cosT = 0.5 * (r00 + r11 + r22 - 1);
        double t = Math.atan2(sinT, cosT);
        if (cosT >= 0) {
            double k = t < SMALL_ANGLE ? tOverSin(t * t) : t / sinT;
            out[0] = k * sx;
            out[1] = k * sy;
            out[2] = k * sz;
            return;
        }
        double oneMinusCos = 1 - cosT;
        double ux, uy, uz;
        if (r00 >= r11 && r00 >= r22) {
            ux = Math.sqrt((r00 - cosT) / oneMinusCos);
            uy = (r01 + r10) / (2 * oneMinusCos * ux);
            uz = (r02 + r20) / (2 * oneMinusCos * ux);
        } else if (r11 >= r22) {
            uy = Math.sqrt((r11 - cosT) / oneMinusCos);
            ux = (r01 + r10) / (2 * oneMinusCos * uy);
            uz = (r12 + r21) / (2 * oneMinusCos * uy);
        } else {
            uz = Math.sqrt((r22 - cosT) / oneMinusCos);
            ux = (r02 + r20) / (2 * oneMinusCos * uz);
            uy = (r12 + r21) / (2 * oneMinusCos * uz);
        }
        double sign = ux * sx + uy * sy + uz * sz < 0 ? -1 : 1;
        double k = sign * t / Math.sqrt(ux * ux + uy * uy + uz * uz);
        out[0] = k * ux;
        out[1] = k * uy;
        out[2] = k * uz;
    }

    /** {@code sin t / t}. */
    static double sinc(double t, double t2) {
        if (t < SMALL_ANGLE) {
            return 1 - t2 / 6 * (1 - t2 / 20 * (1 - t2 / 42 * (1 - t2 / 72)));
        }
        return Math.sin(t) / t;
    }

    /** {@code (1 - cos t) / t^2}. */
    static double oneMinusCosOverT2(double t, double t2) {
        if (t < SMALL_ANGLE) {
            return 0.5 * (1 - t2 / 12 * (1 - t2 / 30 * (1 - t2 / 56 * (1 - t2 / 90))));
        }
        double s = Math.sin(0.5 * t);
        return 2 * s * s / t2;
    }

    /** {@code (t - sin t) / t^3}. */
    static double tMinusSinOverT3(double t, double t2) {
        if (t < SMALL_ANGLE) {
            return (1 - t2 / 20 * (1 - t2 / 42 * (1 - t2 / 72 * (1 - t2 / 110)))) / 6;
        }
        return (t - Math.sin(t)) / (t2 * t);
    }

    /** {@code t / sin t} for small {@code t}, from {@code t^2}. */
    private static double tOverSin(double t2) {
        return 1 + t2 / 6 + 7 * t2 * t2 / 360 + 31 * t2 * t2 * t2 / 15120;
    }
}
