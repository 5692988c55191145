package io.github.diffkin;

import java.util.Arrays;

/**
 * Jacobian columns from the joint axes of a chain walk (spec/CONVENTIONS.md, section 4):
 * space {@code (z, o x z + h z)}, hybrid {@code (z, z x (p - o) + h z)}, prismatic
 * {@code (0, z)} in both, and body {@code = blkdiag(R^T, R^T)} hybrid. With mimic joints
 * (section 6.5) a follower's column, times its multiplier, is added to its leader's.
 */
final class Jacobian {
    private Jacobian() {
    }

    /**
     * @param column the output column of each chain joint, or null when column {@code i} is joint {@code i}
     * @param scale  the multiplier of each chain joint (used only with {@code column})
     * @param cols   the number of output columns, the robot's dof
     * @param T_w_e  end-effector pose, row-major 4x4
     * @param z      world joint axes, {@code 3 * types.length}
     * @param o      world points on the axes, {@code 3 * types.length}
     * @param out    row-major 6 x cols
     */
    static void fill(JointType[] types, double[] pitch, int[] column, double[] scale, int cols,
                     double[] T_w_e, double[] z, double[] o, Frame frame, Order order, double[] out) {
        int rw = order.angular() * cols, rv = order.linear() * cols;
        double px = T_w_e[3], py = T_w_e[7], pz = T_w_e[11];
        if (column != null) {
            Arrays.fill(out, 0);
        }
        for (int i = 0; i < types.length; i++) {
            double zx = z[3 * i], zy = z[3 * i + 1], zz = z[3 * i + 2];
            double wx = 0, wy = 0, wz = 0, vx = zx, vy = zy, vz = zz;
            if (types[i] != JointType.PRISMATIC) {
                double h = pitch[i];
                double ox = o[3 * i], oy = o[3 * i + 1], oz = o[3 * i + 2];
                if (frame == Frame.SPACE) {
                    vx = oy * zz - oz * zy + h * zx;
                    vy = oz * zx - ox * zz + h * zy;
                    vz = ox * zy - oy * zx + h * zz;
                } else {
                    double dx = px - ox, dy = py - oy, dz = pz - oz;
                    vx = zy * dz - zz * dy + h * zx;
                    vy = zz * dx - zx * dz + h * zy;
                    vz = zx * dy - zy * dx + h * zz;
                }
                wx = zx; wy = zy; wz = zz;
            }
            if (frame == Frame.BODY) {
                double bx = T_w_e[0] * wx + T_w_e[4] * wy + T_w_e[8] * wz;
                double by = T_w_e[1] * wx + T_w_e[5] * wy + T_w_e[9] * wz;
                double bz = T_w_e[2] * wx + T_w_e[6] * wy + T_w_e[10] * wz;
                wx = bx; wy = by; wz = bz;
                bx = T_w_e[0] * vx + T_w_e[4] * vy + T_w_e[8] * vz;
                by = T_w_e[1] * vx + T_w_e[5] * vy + T_w_e[9] * vz;
                bz = T_w_e[2] * vx + T_w_e[6] * vy + T_w_e[10] * vz;
                vx = bx; vy = by; vz = bz;
            }
            if (column == null) {
                out[rw + i] = wx; out[rw + cols + i] = wy; out[rw + 2 * cols + i] = wz;
                out[rv + i] = vx; out[rv + cols + i] = vy; out[rv + 2 * cols + i] = vz;
            } else {
                int c = column[i];
                double m = scale[i];
                out[rw + c] += m * wx; out[rw + cols + c] += m * wy; out[rw + 2 * cols + c] += m * wz;
                out[rv + c] += m * vx; out[rv + cols + c] += m * vy; out[rv + 2 * cols + c] += m * vz;
            }
        }
    }
}
