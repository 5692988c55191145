package io.github.diffkin;

/**
 * Rigid motions: {@code [V]}, {@code vee}, {@code e^{[V]}}, {@code log T}, {@code Ad_T},
 * {@code T^-1} and products (spec/CONVENTIONS.md, sections 2 and 7).
 *
 * <p>A twist is a {@code double[6]} {@code (omega, v)}, order {@link Order#WV} (index the
 * halves with {@link Twist#ANGULAR} and {@link Twist#LINEAR}). A transform is a row-major
 * {@code double[16]}, {@code T[4 * i + j]} = row {@code i}, column {@code j}; inputs are
 * assumed rigid (last row {@code 0 0 0 1}) and are not checked. An adjoint is a row-major
 * {@code double[36]}. Each function writes into {@code out} and returns it; {@code out} may
 * be an input array except where stated. Arrays of the wrong length throw
 * {@link DiffkinException} {@code wrong_shape}; an {@code out} that must not alias an input
 * but does throws {@link IllegalArgumentException}.
 */
public final class SE3 {
    private SE3() {}

    /**
     * @param out {@code double[16]}
     * @return {@code out} set to the identity
     */
    public static double[] identity(double[] out) {
        Validation.length(out, 16, "out");
        java.util.Arrays.fill(out, 0);
        out[0] = 1;
        out[5] = 1;
        out[10] = 1;
        out[15] = 1;
        return out;
    }

    /**
     * {@code [V] = [[ [w], v ], [0, 0]]}.
     *
     * @param V   {@code double[6]} twist
     * @param out {@code double[16]}
     * @return {@code out}
     */
    public static double[] hat(double[] V, double[] out) {
        Validation.length(V, 6, "V");
        Validation.length(out, 16, "out");
        double wx = V[0], wy = V[1], wz = V[2], vx = V[3], vy = V[4], vz = V[5];
        out[0] = 0;
        out[1] = -wz;
        out[2] = wy;
        out[3] = vx;
        out[4] = wz;
        out[5] = 0;
        out[6] = -wx;
        out[7] = vy;
        out[8] = -wy;
        out[9] = wx;
        out[10] = 0;
        out[11] = vz;
        out[12] = 0;
        out[13] = 0;
        out[14] = 0;
        out[15] = 0;
        return out;
    }

    /**
     * Inverse of {@link #hat}: {@code (vee of the skew block, last column)}.
     *
     * @param X   {@code double[16]} element of se(3)
     * @param out {@code double[6]}
     * @return {@code out}
     */
    public static double[] vee(double[] X, double[] out) {
        Validation.length(X, 16, "X");
        Validation.length(out, 6, "out");
        double wx = 0.5 * (X[9] - X[6]), wy = 0.5 * (X[2] - X[8]), wz = 0.5 * (X[4] - X[1]);
        double vx = X[3], vy = X[7], vz = X[11];
        out[0] = wx;
        out[1] = wy;
        out[2] = wz;
        out[3] = vx;
        out[4] = vy;
        out[5] = vz;
        return out;
    }

    /**
     * Exponential: {@code R = e^{[w]}}, {@code p = (I + B [w] + C [w]^2) v} with
     * {@code B = (1 - cos t) / t^2}, {@code C = (t - sin t) / t^3}, {@code t = |w|}
     * (series for small {@code t}).
     *
     * @param V   {@code double[6]} twist times the motion (radians or metres)
     * @param out {@code double[16]}
     * @return {@code out}
     */
    public static double[] exp(double[] V, double[] out) {
        Validation.length(V, 6, "V");
        Validation.length(out, 16, "out");
        double wx = V[0], wy = V[1], wz = V[2], vx = V[3], vy = V[4], vz = V[5];
        double t2 = wx * wx + wy * wy + wz * wz, t = Math.sqrt(t2);
        double a = SO3.sinc(t, t2), b = SO3.oneMinusCosOverT2(t, t2), c = SO3.tMinusSinOverT3(t, t2);
        double cx = wy * vz - wz * vy, cy = wz * vx - wx * vz, cz = wx * vy - wy * vx;
        double ccx = wy * cz - wz * cy, ccy = wz * cx - wx * cz, ccz = wx * cy - wy * cx;
        out[0] = 1 - b * (wy * wy + wz * wz);
        out[1] = -a * wz + b * wx * wy;
        out[2] = a * wy + b * wx * wz;
        out[4] = a * wz + b * wx * wy;
        out[5] = 1 - b * (wx * wx + wz * wz);
        out[6] = -a * wx + b * wy * wz;
        out[8] = -a * wy + b * wx * wz;
        out[9] = a * wx + b * wy * wz;
        out[10] = 1 - b * (wx * wx + wy * wy);
        out[3] = vx + b * cx + c * ccx;
        out[7] = vy + b * cy + c * ccy;
        out[11] = vz + b * cz + c * ccz;
        out[12] = 0;
        out[13] = 0;
        out[14] = 0;
        out[15] = 1;
        return out;
    }

    /**
     * Logarithm: {@code w = log R} (see {@link SO3#log}, angle in {@code [0, pi]}) and
     * {@code v = (I - [w]/2 + D [w]^2) p} with {@code D = (1 - (t/2) cot(t/2)) / t^2}
     * (series for small {@code t}); finite up to and including {@code t = pi}.
     *
     * @param T   {@code double[16]} rigid transform
     * @param out {@code double[6]} twist
     * @return {@code out}
     */
    public static double[] log(double[] T, double[] out) {
        Validation.length(T, 16, "T");
        Validation.length(out, 6, "out");
        double px = T[3], py = T[7], pz = T[11];
        SO3.log(T, 4, out);
        double wx = out[0], wy = out[1], wz = out[2];
        double t2 = wx * wx + wy * wy + wz * wz, t = Math.sqrt(t2);
        double d = t < SO3.SMALL_ANGLE
                ? 1.0 / 12 + t2 / 720 + t2 * t2 / 30240 + t2 * t2 * t2 / 1209600
                : (1 - 0.5 * t * Math.cos(0.5 * t) / Math.sin(0.5 * t)) / t2;
        double cx = wy * pz - wz * py, cy = wz * px - wx * pz, cz = wx * py - wy * px;
        double ccx = wy * cz - wz * cy, ccy = wz * cx - wx * cz, ccz = wx * cy - wy * cx;
        out[3] = px - 0.5 * cx + d * ccx;
        out[4] = py - 0.5 * cy + d * ccy;
        out[5] = pz - 0.5 * cz + d * ccz;
        return out;
    }

    /**
     * Inverse {@code T^-1 = (R^T, -R^T p)}.
     *
     * @param T   {@code double[16]} rigid transform {@code T_a_b}
     * @param out {@code double[16]}, {@code T_b_a}
     * @return {@code out}
     */
    public static double[] inverse(double[] T, double[] out) {
        Validation.length(T, 16, "T");
        Validation.length(out, 16, "out");
        double r00 = T[0], r01 = T[1], r02 = T[2], r10 = T[4], r11 = T[5], r12 = T[6];
        double r20 = T[8], r21 = T[9], r22 = T[10], px = T[3], py = T[7], pz = T[11];
        out[0] = r00;
        out[1] = r10;
        out[2] = r20;
        out[4] = r01;
        out[5] = r11;
        out[6] = r21;
        out[8] = r02;
        out[9] = r12;
        out[10] = r22;
        out[3] = -(r00 * px + r10 * py + r20 * pz);
        out[7] = -(r01 * px + r11 * py + r21 * pz);
        out[11] = -(r02 * px + r12 * py + r22 * pz);
        out[12] = 0;
        out[13] = 0;
        out[14] = 0;
        out[15] = 1;
        return out;
    }

    /**
     * Product {@code A B} of rigid transforms, for example {@code T_a_c = T_a_b T_b_c}.
     * {@code out} may be {@code A} but not {@code B}.
     *
     * @param A   {@code double[16]}
     * @param B   {@code double[16]}
     * @param out {@code double[16]}
     * @return {@code out}
     * @throws IllegalArgumentException when {@code out == B}
     */
    public static double[] multiply(double[] A, double[] B, double[] out) {
        Validation.length(A, 16, "A");
        Validation.length(B, 16, "B");
        Validation.length(out, 16, "out");
        if (out == B) {
            throw new IllegalArgumentException("multiply: out must not be the array B");
        }
        multiply(A, 0, B, 0, out, 0);
        return out;
    }

    /**
     * {@code out[oo..] = A[oa..] B[ob..]} for rigid transforms stored at offsets; row by row,
     * so the block of {@code out} may be the block of {@code A} but must not overlap {@code B}'s.
     */
    static void multiply(double[] A, int oa, double[] B, int ob, double[] out, int oo) {
        double b00 = B[ob], b01 = B[ob + 1], b02 = B[ob + 2], b03 = B[ob + 3];
        double b10 = B[ob + 4], b11 = B[ob + 5], b12 = B[ob + 6], b13 = B[ob + 7];
        double b20 = B[ob + 8], b21 = B[ob + 9], b22 = B[ob + 10], b23 = B[ob + 11];
        for (int r = 0; r < 12; r += 4) {
            double a0 = A[oa + r], a1 = A[oa + r + 1], a2 = A[oa + r + 2], a3 = A[oa + r + 3];
            out[oo + r] = a0 * b00 + a1 * b10 + a2 * b20;
            out[oo + r + 1] = a0 * b01 + a1 * b11 + a2 * b21;
            out[oo + r + 2] = a0 * b02 + a1 * b12 + a2 * b22;
            out[oo + r + 3] = a0 * b03 + a1 * b13 + a2 * b23 + a3;
        }
        out[oo + 12] = 0;
        out[oo + 13] = 0;
        out[oo + 14] = 0;
        out[oo + 15] = 1;
    }

    /**
     * Adjoint {@code Ad_T = [[R, 0], [[p] R, R]]}, so that {@code V_a = Ad_{T_a_b} V_b}.
     *
     * @param T   {@code double[16]} rigid transform
     * @param out {@code double[36]}, row-major 6x6; must not be {@code T}
     * @return {@code out}
     */
    public static double[] adjoint(double[] T, double[] out) {
        Validation.length(T, 16, "T");
        Validation.length(out, 36, "out");
        double px = T[3], py = T[7], pz = T[11];
        for (int j = 0; j < 3; j++) {
            double rx = T[j], ry = T[4 + j], rz = T[8 + j];
            for (int i = 0; i < 3; i++) {
                double rij = T[4 * i + j];
                out[6 * i + j] = rij;
                out[6 * i + 3 + j] = 0;
                out[6 * (i + 3) + 3 + j] = rij;
            }
            out[6 * 3 + j] = py * rz - pz * ry;
            out[6 * 4 + j] = pz * rx - px * rz;
            out[6 * 5 + j] = px * ry - py * rx;
        }
        return out;
    }

    /**
     * {@code Ad_T V = (R w, p × (R w) + R v)} without forming the 6x6 matrix.
     *
     * @param T   {@code double[16]} rigid transform {@code T_a_b}
     * @param V   {@code double[6]} twist in frame {@code b}
     * @param out {@code double[6]} the twist in frame {@code a}
     * @return {@code out}
     */
    public static double[] adjointTimes(double[] T, double[] V, double[] out) {
        Validation.length(T, 16, "T");
        Validation.length(V, 6, "V");
        Validation.length(out, 6, "out");
        double wx = V[0], wy = V[1], wz = V[2], vx = V[3], vy = V[4], vz = V[5];
        double px = T[3], py = T[7], pz = T[11];
        double ax = T[0] * wx + T[1] * wy + T[2] * wz;
        double ay = T[4] * wx + T[5] * wy + T[6] * wz;
        double az = T[8] * wx + T[9] * wy + T[10] * wz;
        out[0] = ax;
        out[1] = ay;
        out[2] = az;
        out[3] = py * az - pz * ay + T[0] * vx + T[1] * vy + T[2] * vz;
        out[4] = pz * ax - px * az + T[4] * vx + T[5] * vy + T[6] * vz;
        out[5] = px * ay - py * ax + T[8] * vx + T[9] * vy + T[10] * vz;
        return out;
    }
}
