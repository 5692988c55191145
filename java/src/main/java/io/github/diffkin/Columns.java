package io.github.diffkin;

import java.util.Arrays;
import java.util.List;

/**
 * Jacobian columns from the joint axes of a chain walk (spec/CONVENTIONS.md, section 4):
 * space {@code (z, o x z + h z)}, hybrid {@code (z, z x (p - o) + h z)}, prismatic
 * {@code (0, z)} in both, and body {@code = blkdiag(R^T, R^T)} hybrid. The output has one
 * column per joint variable; with mimic joints (section 6.5) each chain joint's column, times
 * its multiplier, is added to the column of the variable that drives it, so an off-chain
 * leader's column is the sum over its followers. For frames on links (section 6.7) each
 * joint's space column is taken once and moved to each frame.
 */
final class Columns {
    private Columns() {}

    /**
     * @param column the joint variable (output column) that drives each chain joint, or null
     *               when column {@code i} is chain joint {@code i} (no followers)
     * @param scale  the multiplier of each chain joint (used only with {@code column})
     * @param cols   the number of output columns, the robot's dof
     * @param T_w_e  end-effector pose, row-major 4x4
     * @param z      world joint axes, {@code 3 * types.length}
     * @param o      world points on the axes, {@code 3 * types.length}
     * @param out    row-major 6 x cols
     */
    static void fill(
            JointType[] types,
            double[] pitch,
            int[] column,
            double[] scale,
            int cols,
            double[] T_w_e,
            double[] z,
            double[] o,
            Frame frame,
            Order order,
            double[] out) {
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
                wx = zx;
                wy = zy;
                wz = zz;
            }
            if (frame == Frame.BODY) {
                double bx = T_w_e[0] * wx + T_w_e[4] * wy + T_w_e[8] * wz;
                double by = T_w_e[1] * wx + T_w_e[5] * wy + T_w_e[9] * wz;
                double bz = T_w_e[2] * wx + T_w_e[6] * wy + T_w_e[10] * wz;
                wx = bx;
                wy = by;
                wz = bz;
                bx = T_w_e[0] * vx + T_w_e[4] * vy + T_w_e[8] * vz;
                by = T_w_e[1] * vx + T_w_e[5] * vy + T_w_e[9] * vz;
                bz = T_w_e[2] * vx + T_w_e[6] * vy + T_w_e[10] * vz;
                vx = bx;
                vy = by;
                vz = bz;
            }
            if (column == null) {
                out[rw + i] = wx;
                out[rw + cols + i] = wy;
                out[rw + 2 * cols + i] = wz;
                out[rv + i] = vx;
                out[rv + cols + i] = vy;
                out[rv + 2 * cols + i] = vz;
            } else {
                int c = column[i];
                double m = scale[i];
                out[rw + c] += m * wx;
                out[rw + cols + c] += m * wy;
                out[rw + 2 * cols + c] += m * wz;
                out[rv + c] += m * vx;
                out[rv + cols + c] += m * vy;
                out[rv + 2 * cols + c] += m * vz;
            }
        }
    }

    /**
     * The space column {@code (z, o x z + h z)}, or {@code (0, z)} for a prismatic joint, of
     * each chain joint, {@code 6 i ..} in {@code space}.
     */
    static void spaceColumns(JointType[] types, double[] pitch, double[] z, double[] o, double[] space) {
        for (int i = 0; i < types.length; i++) {
            double zx = z[3 * i], zy = z[3 * i + 1], zz = z[3 * i + 2];
            int b = 6 * i;
            if (types[i] == JointType.PRISMATIC) {
                space[b] = 0;
                space[b + 1] = 0;
                space[b + 2] = 0;
                space[b + 3] = zx;
                space[b + 4] = zy;
                space[b + 5] = zz;
            } else {
                double h = pitch[i], ox = o[3 * i], oy = o[3 * i + 1], oz = o[3 * i + 2];
                space[b] = zx;
                space[b + 1] = zy;
                space[b + 2] = zz;
                space[b + 3] = oy * zz - oz * zy + h * zx;
                space[b + 4] = oz * zx - ox * zz + h * zy;
                space[b + 5] = ox * zy - oy * zx + h * zz;
            }
        }
    }

    /**
     * The Jacobian and pose of each frame on a link (section 6.7): chain joint {@code i}
     * (0-based) contributes to a frame on link {@code k} when {@code i < k}; hybrid and body
     * move the space column's reference point to the frame's origin {@code p},
     * {@code v + w x p}, and body turns both halves by {@code R^T}.
     *
     * @param links  link poses, {@code 16 k ..} for each link a frame is on
     * @param space  {@link #spaceColumns} of the chain
     * @param outJ   {@code frames.size()} row-major 6 x cols blocks, one after the other
     * @param outT   {@code frames.size()} row-major 4x4 poses, or null
     * @param T_w_f  scratch 4x4, used when {@code outT} is null
     */
    static void frames(
            int[] column,
            double[] scale,
            int cols,
            double[] links,
            double[] space,
            List<FrameOnLink> frames,
            Frame frame,
            Order order,
            double[] outJ,
            double[] outT,
            double[] T_w_f) {
        int size = 6 * cols, rw = order.angular() * cols, rv = order.linear() * cols;
        boolean shift = frame != Frame.SPACE, turn = frame == Frame.BODY;
        for (int f = 0, count = frames.size(); f < count; f++) {
            FrameOnLink on = frames.get(f);
            int k = on.link();
            double[] X = on.transform();
            double[] T = outT == null ? T_w_f : outT;
            int t = outT == null ? 0 : 16 * f;
            if (isIdentity(X)) {
                System.arraycopy(links, 16 * k, T, t, 16);
            } else {
                SE3.multiply(links, 16 * k, X, 0, T, t);
            }
            int b = size * f;
            if (column != null || k < cols) {
                Arrays.fill(outJ, b, b + size, 0);
            }
            double px = T[t + 3], py = T[t + 7], pz = T[t + 11];
            double r00 = T[t], r01 = T[t + 1], r02 = T[t + 2];
            double r10 = T[t + 4], r11 = T[t + 5], r12 = T[t + 6];
            double r20 = T[t + 8], r21 = T[t + 9], r22 = T[t + 10];
            int w0 = b + rw, v0 = b + rv;
            for (int i = 0; i < k; i++) {
                int s = 6 * i;
                double wx = space[s], wy = space[s + 1], wz = space[s + 2];
                double vx = space[s + 3], vy = space[s + 4], vz = space[s + 5];
                if (shift) {
                    vx += wy * pz - wz * py;
                    vy += wz * px - wx * pz;
                    vz += wx * py - wy * px;
                    if (turn) {
                        double x = r00 * wx + r10 * wy + r20 * wz;
                        double y = r01 * wx + r11 * wy + r21 * wz;
                        wz = r02 * wx + r12 * wy + r22 * wz;
                        wx = x;
                        wy = y;
                        x = r00 * vx + r10 * vy + r20 * vz;
                        y = r01 * vx + r11 * vy + r21 * vz;
                        vz = r02 * vx + r12 * vy + r22 * vz;
                        vx = x;
                        vy = y;
                    }
                }
                if (column == null) {
                    outJ[w0 + i] = wx;
                    outJ[w0 + cols + i] = wy;
                    outJ[w0 + 2 * cols + i] = wz;
                    outJ[v0 + i] = vx;
                    outJ[v0 + cols + i] = vy;
                    outJ[v0 + 2 * cols + i] = vz;
                } else {
                    int c = column[i];
                    double m = scale[i];
                    outJ[w0 + c] += m * wx;
                    outJ[w0 + cols + c] += m * wy;
                    outJ[w0 + 2 * cols + c] += m * wz;
                    outJ[v0 + c] += m * vx;
                    outJ[v0 + cols + c] += m * vy;
                    outJ[v0 + 2 * cols + c] += m * vz;
                }
            }
        }
    }

    /** Whether a rigid transform is exactly the identity. */
    private static boolean isIdentity(double[] X) {
        return X[0] == 1
                && X[5] == 1
                && X[10] == 1
                && X[1] == 0
                && X[2] == 0
                && X[3] == 0
                && X[4] == 0
                && X[6] == 0
                && X[7] == 0
                && X[8] == 0
                && X[9] == 0
                && X[11] == 0;
    }
}
