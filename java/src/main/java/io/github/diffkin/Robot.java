package io.github.diffkin;

import java.util.List;

/**
 * A serial manipulator, {@code T(q) = base · T_chain(q) · tool}, compiled from a DH table or
 * a product of exponentials to the canonical chain
 * {@code T(q) = F_1 J_1(q_1) ... F_n J_n(q_n) F_{n+1}} of spec/CONVENTIONS.md, section 6.3.
 *
 * <p>Immutable and thread-safe: share one robot between threads, and give each thread its
 * own {@link Workspace}. With a workspace, {@link #fk}, {@link #frames} and
 * {@link #jacobian} allocate nothing: they write into caller-provided {@code double[]}.
 *
 * <p>Arrays: a transform is a row-major 4x4 {@code double[16]} ({@code T[4 * i + j]});
 * a Jacobian is a row-major 6 x n {@code double[6 * n]} ({@code J[n * row + joint]}), rows
 * in the {@link Order} asked for; {@code q} is in radians (revolute, screw) or metres
 * (prismatic). Invalid models and {@code q} throw {@link DiffkinException} with the codes of
 * section 9; output arrays or workspaces of the wrong size throw
 * {@link IllegalArgumentException}.
 */
public final class Robot {
    private final int n;
    /** {@code F_1 .. F_{n+1}}, 16 entries each. */
    private final double[] F;
    private final JointType[] types;
    private final double[] pitch;
    /** {@code L_i} with {@code frames[i] = T_w_ji L_i} (standard DH: {@code C_i}); null when all are I. */
    private final double[] linkOffsets;
    private final double[] T_w_base;
    private final double[] T_ee_tool;

    Robot(double[] F, JointType[] types, double[] pitch, double[] linkOffsets,
          double[] T_w_base, double[] T_ee_tool) {
        this.n = types.length;
        this.F = F;
        this.types = types;
        this.pitch = pitch;
        this.linkOffsets = linkOffsets;
        this.T_w_base = T_w_base;
        this.T_ee_tool = T_ee_tool;
    }

    /**
     * A robot from a Denavit–Hartenberg table (section 6.2).
     *
     * @param joints     the rows, joint 1 first; at least one
     * @param convention standard or modified
     * @param base       row-major 4x4 {@code T_w_0}, or null for the identity
     * @param tool       row-major 4x4 from the last DH frame to the end effector, or null
     * @return the robot; its {@link #frames} are the DH frames
     * @throws DiffkinException {@code empty_chain}, {@code unknown_joint_type},
     *                          {@code unknown_convention}, {@code non_finite},
     *                          {@code wrong_shape}, {@code not_rigid}
     */
    public static Robot fromDh(List<DHJoint> joints, DHConvention convention, double[] base,
                               double[] tool) {
        return Dh.compile(joints, convention, base, tool, Where.root(null), Where.root(null));
    }

    /**
     * A robot from a product of exponentials (section 6.1). Each screw is classified by
     * section 5 and never normalised.
     *
     * @param screws n screws {@code (wx, wy, wz, vx, vy, vz)}: in the base frame at home
     *               (space form) or in the end-effector frame at home, before the tool (body)
     * @param M      row-major 4x4 home pose of the end effector in the base frame, before the tool
     * @param form   space or body
     * @param base   row-major 4x4 {@code T_w_base}, or null for the identity
     * @param tool   row-major 4x4, or null for the identity
     * @return the robot; its {@link #frames} are the joint frames of section 6.3
     * @throws DiffkinException {@code empty_chain}, {@code bad_screw_axis},
     *                          {@code bad_prismatic_axis}, {@code unknown_form},
     *                          {@code non_finite}, {@code wrong_shape}, {@code not_rigid}
     */
    public static Robot fromPoe(double[][] screws, double[] M, PoeForm form, double[] base,
                                double[] tool) {
        return Poe.compile(screws, M, form, base, tool, Where.root(null), Where.root(null));
    }

    /** @return the number of joints n */
    public int dof() {
        return n;
    }

    /**
     * @param i joint index, 0-based
     * @return the type of joint {@code i}, as classified from its screw
     */
    public JointType jointType(int i) {
        return types[i];
    }

    /** @return a workspace sized for this robot */
    public Workspace newWorkspace() {
        return new Workspace(n);
    }

    /**
     * End-effector pose {@code T_w_e(q)}.
     *
     * @param q   n joint values
     * @param ws  this thread's workspace
     * @param out {@code double[16]}, row-major
     * @return {@code out}
     * @throws DiffkinException {@code q_shape}, {@code non_finite}
     */
    public double[] fk(double[] q, Workspace ws, double[] out) {
        Check.length(out, 16, "fk out");
        walk(q, ws, null);
        System.arraycopy(ws.T, 0, out, 0, 16);
        return out;
    }

    /**
     * World poses of the base and the links (section 6.4): {@code frames[0]} is the base,
     * {@code frames[i]} link {@code i}'s frame: the DH frame for DH robots, the joint frame
     * {@code T_w_ji} for PoE robots. A PoE joint frame has z along the joint axis, its origin
     * at home at the point of the axis nearest the base origin (the base origin itself for a
     * prismatic joint) and a fixed x axis perpendicular to z.
     *
     * @param q   n joint values
     * @param ws  this thread's workspace
     * @param out {@code double[16 * (n + 1)]}: pose {@code i}, row-major, at {@code out[16 i ..]}
     * @return {@code out}
     * @throws DiffkinException {@code q_shape}, {@code non_finite}
     */
    public double[] frames(double[] q, Workspace ws, double[] out) {
        Check.length(out, 16 * (n + 1), "frames out");
        walk(q, ws, out);
        return out;
    }

    /**
     * Geometric Jacobian in {@code frame} (section 4), {@code V = J qdot}.
     *
     * @param q     n joint values
     * @param frame space ({@code Js}), body ({@code Jb}) or hybrid ({@code Jh})
     * @param order row order of the twist halves
     * @param ws    this thread's workspace
     * @param out   {@code double[6 * n]}, row-major 6 x n; columns per radian or per metre
     * @return {@code out}
     * @throws DiffkinException {@code q_shape}, {@code non_finite}, {@code unknown_frame}
     *                          or {@code unknown_order} for a null frame or order
     */
    public double[] jacobian(double[] q, Frame frame, Order order, Workspace ws, double[] out) {
        if (frame == null) {
            throw new DiffkinException("unknown_frame", "frame: expected space, body or hybrid, got null");
        }
        if (order == null) {
            throw new DiffkinException("unknown_order", "order: expected wv or vw, got null");
        }
        Check.length(out, 6 * n, "jacobian out");
        walk(q, ws, null);
        Jacobian.fill(types, pitch, ws.T, ws.z, ws.o, frame, order, out);
        return out;
    }

    /**
     * {@link #jacobian(double[], Frame, Order, Workspace, double[])} in the default order
     * {@link Order#WV}.
     */
    public double[] jacobian(double[] q, Frame frame, Workspace ws, double[] out) {
        return jacobian(q, frame, Order.WV, ws, out);
    }

    /**
     * Screws of this robot at home (section 6.1), whatever its description.
     *
     * @param form space: {@code S_i} in the base frame; body: {@code B_i = Ad_{M^-1} S_i}
     * @return n new arrays {@code (wx, wy, wz, vx, vy, vz)}
     */
    public double[][] screws(PoeForm form) {
        if (form == null) {
            throw new DiffkinException("unknown_form", "form: expected space or body, got null");
        }
        double[] J_space = jacobian(new double[n], Frame.SPACE, Order.WV, newWorkspace(), new double[6 * n]);
        double[] T_base_w = SE3.inverse(T_w_base, new double[16]);
        double[] M_inv = SE3.inverse(home(), new double[16]);
        double[][] screws = new double[n][6];
        double[] column = new double[6];
        for (int i = 0; i < n; i++) {
            for (int r = 0; r < 6; r++) {
                column[r] = J_space[r * n + i];
            }
            SE3.adjointTimes(T_base_w, column, screws[i]);
            if (form == PoeForm.BODY) {
                SE3.adjointTimes(M_inv, screws[i], screws[i]);
            }
        }
        return screws;
    }

    /** @return a new {@code double[16]}, the home pose {@code M = T_chain(0)} in the base frame, before the tool */
    public double[] home() {
        double[] T_w_e = fk(new double[n], newWorkspace(), new double[16]);
        double[] T_base_e = SE3.multiply(SE3.inverse(T_w_base, new double[16]), T_w_e, new double[16]);
        return SE3.multiply(T_base_e, SE3.inverse(T_ee_tool, new double[16]), new double[16]);
    }

    /** @return a new {@code double[16]}, the base transform */
    public double[] base() {
        return T_w_base.clone();
    }

    /** @return a new {@code double[16]}, the tool transform */
    public double[] tool() {
        return T_ee_tool.clone();
    }

    /**
     * The same robot described as a product of exponentials: equal {@link #fk} and
     * Jacobians; its {@link #frames} are joint frames.
     *
     * @param form the form of the description
     * @return {@code fromPoe(screws(form), home(), form, base(), tool())}
     */
    public Robot toPoe(PoeForm form) {
        return fromPoe(screws(form), home(), form, T_w_base, T_ee_tool);
    }

    /** Checks a base or tool transform; null is the identity. */
    static double[] transformOrIdentity(double[] T, Where where) {
        if (T == null) {
            return SE3.identity(new double[16]);
        }
        Check.rigid(T, where.toString());
        return T.clone();
    }

    /**
     * Walks the canonical chain: leaves {@code T_w_e} in {@code ws.T}, each joint's world
     * axis and a point on it in {@code ws.z}, {@code ws.o}, and the link frames in
     * {@code framesOut} when it is not null.
     */
    private void walk(double[] q, Workspace ws, double[] framesOut) {
        if (ws == null) {
            throw new IllegalArgumentException("Workspace: expected a workspace, got null");
        }
        ws.require(n);
        Check.q(q, n);
        double[] T = ws.T;
        System.arraycopy(F, 0, T, 0, 16);
        if (framesOut != null) {
            System.arraycopy(T_w_base, 0, framesOut, 0, 16);
        }
        for (int i = 0; i < n; i++) {
            if (i > 0) {
                SE3.multiply(T, 0, F, 16 * i, T, 0);
            }
            ws.z[3 * i] = T[2]; ws.z[3 * i + 1] = T[6]; ws.z[3 * i + 2] = T[10];
            ws.o[3 * i] = T[3]; ws.o[3 * i + 1] = T[7]; ws.o[3 * i + 2] = T[11];
            move(T, types[i], pitch[i], q[i]);
            if (framesOut != null) {
                storeFrame(T, i, framesOut);
            }
        }
        SE3.multiply(T, 0, F, 16 * n, T, 0);
    }

    /** {@code T <- T J(q)}: {@code Rz(q) Tz(h q)} (revolute, screw) or {@code Tz(q)} (prismatic). */
    private static void move(double[] T, JointType type, double h, double q) {
        if (type != JointType.PRISMATIC) {
            double c = Math.cos(q), s = Math.sin(q);
            for (int r = 0; r < 12; r += 4) {
                double x = T[r], y = T[r + 1];
                T[r] = c * x + s * y;
                T[r + 1] = c * y - s * x;
            }
            q *= h;
        }
        T[3] += q * T[2]; T[7] += q * T[6]; T[11] += q * T[10];
    }

    private void storeFrame(double[] T_w_ji, int i, double[] framesOut) {
        int at = 16 * (i + 1);
        if (linkOffsets == null) {
            System.arraycopy(T_w_ji, 0, framesOut, at, 16);
        } else {
            SE3.multiply(T_w_ji, 0, linkOffsets, 16 * i, framesOut, at);
        }
    }
}
