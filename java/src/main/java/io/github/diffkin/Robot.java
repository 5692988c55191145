package io.github.diffkin;

import java.util.ArrayList;
import java.util.Arrays;
import java.util.HashMap;
import java.util.List;
import java.util.Map;
import java.util.stream.IntStream;

/**
 * A serial manipulator, {@code T(q) = base · T_chain(q) · tool}, compiled from a DH table, a
 * product of exponentials or a URDF chain to the canonical chain
 * {@code T(q) = F_1 J_1(q_1) ... F_n J_n(q_n) F_{n+1}} of spec/CONVENTIONS.md, section 6.3.
 *
 * <p><b>Two index spaces</b> (section 6.5). The <em>chain joints</em>
 * {@code i = 0 .. chainSize() - 1} are the moving joints along the chain, followers included:
 * {@link #frames}, {@link #screws}, link {@code i + 1} and {@link #chainJointType(int)},
 * {@link #chainJointPitch(int)} and {@link #chainJointInfo()} are indexed by chain joint. The
 * <em>joint variables</em> {@code k = 0 .. dof() - 1} are the entries of {@code q} and the
 * columns of every Jacobian: the chain's independent joints and its off-chain leaders
 * ({@link #offChain()}), in chain order, an off-chain leader at the place of its first follower.
 * {@link #variableName(int)}, {@link #variableType(int)}, {@link #variableLower(int)} and their
 * siblings are indexed by joint variable, and {@link #variableChainIndex(int)} maps a variable to
 * its chain joint. A chain joint that follows another ({@link Mimic}) moves with its leader's
 * variable; {@link #hasFollowers()} says whether any does.
 *
 * <p>Its links are named (section 6.7): {@link #linkNames()} names the base and the
 * {@link #chainSize()} links of {@link #frames}, and a URDF robot also has
 * {@link #namedFrames()}, the links fixed to them. {@link #frame(String)},
 * {@link #point(String, double[])} and their siblings name a {@link FrameOnLink}, and
 * {@link #jacobians} gives the Jacobians and poses of any list of them from one walk of the
 * chain.
 *
 * <p>Immutable and thread-safe: share one robot between threads, and give each thread its
 * own {@link Workspace}. With a workspace, {@link #fk}, {@link #frames}, {@link #jacobian},
 * {@link #fkJacobian} and {@link #jacobians} allocate nothing: they write into
 * caller-provided {@code double[]}.
 *
 * <p>Arrays: a transform is a row-major 4x4 {@code double[16]} ({@code T[4 * i + j]});
 * a Jacobian is a row-major 6 x dof {@code double[6 * dof]} ({@code J[dof * row + k]}, column
 * {@code k} the joint variable {@code k}), rows in the {@link Order} asked for; {@code q} holds
 * the {@link #dof()} joint variables in radians (revolute, screw) or metres (prismatic), each
 * finite ({@code non_finite}) and at most 1e100 in magnitude ({@code out_of_range}, section
 * 8.1). Invalid models and {@code q} throw {@link DiffkinException} with the codes of section
 * 9, and so do output arrays of the wrong length and workspaces too small for the robot
 * ({@code wrong_shape}), and indices out of range ({@code out_of_range}).
 */
public final class Robot {
    /** The chain size. */
    private final int n;
    /** {@code F_1 .. F_{n+1}}, 16 entries each. */
    private final double[] F;
    /** The type and pitch of each chain joint. */
    private final JointType[] types;

    private final double[] pitch;
    /** {@code L_i} with {@code frames[i] = T_w_ji L_i} (standard DH: {@code C_i}); null when all are I. */
    private final double[] linkOffsets;

    private final double[] T_w_base;
    private final double[] T_ee_tool;
    /** Names, limits and mimics of the chain joints. */
    private final JointInfo[] joints;
    /** The off-chain leaders, in the order they were given. */
    private final OffChainJoint[] offChain;

    private final String name;
    /** The chain joint of each joint variable, -1 for an off-chain leader. */
    private final int[] variableChain;
    /** The index in {@link #offChain} of each joint variable, -1 for a chain joint. */
    private final int[] variableOffChain;
    /** Null without followers; else the joint variable (the Jacobian column) that drives chain joint i. */
    private final int[] column;
    /** With followers, chain joint value {@code i} is {@code multiplier[i] * q[column[i]] + offset[i]}. */
    private final double[] multiplier;

    private final double[] offset;
    /** The chain as the walk takes it. */
    private final WalkPlan plan;
    /** {@code n + 1} names: the base, then each link of {@link #frames}. */
    private final String[] linkNames;
    /** The frames fixed to the links (URDF). */
    private final NamedFrame[] namedFrames;
    /** The frames of links {@code 1..n}, made on first use; immutable, so a race makes equal lists. */
    private List<FrameOnLink> linkFrames;

    /** A chain with default joint names, no limits and no followers. */
    Robot(double[] F, JointType[] types, double[] pitch, double[] linkOffsets, double[] T_w_base, double[] T_ee_tool) {
        this(
                F,
                types,
                pitch,
                linkOffsets,
                T_w_base,
                T_ee_tool,
                IntStream.range(0, types.length)
                        .mapToObj(i -> JointInfo.unlimited(defaultName(i)))
                        .toArray(JointInfo[]::new),
                new OffChainJoint[0],
                "",
                defaultLinkNames(types.length),
                new NamedFrame[0]);
    }

    /**
     * {@code joints} (one per chain joint, named) and {@code offChain} are checked; link names
     * and named frames are checked by {@link #withLinks}.
     */
    private Robot(
            double[] F,
            JointType[] types,
            double[] pitch,
            double[] linkOffsets,
            double[] T_w_base,
            double[] T_ee_tool,
            JointInfo[] joints,
            OffChainJoint[] offChain,
            String name,
            String[] linkNames,
            NamedFrame[] namedFrames) {
        this.n = types.length;
        this.F = F;
        this.types = types;
        this.pitch = pitch;
        this.linkOffsets = linkOffsets;
        this.T_w_base = T_w_base;
        this.T_ee_tool = T_ee_tool;
        this.joints = joints;
        this.offChain = offChain;
        this.name = name;
        this.linkNames = linkNames;
        this.namedFrames = namedFrames;
        this.plan = new WalkPlan(F, n, linkOffsets);
        boolean followers = Arrays.stream(joints).anyMatch(j -> j.mimic() != null);
        int[] ofChain = new int[n], ofOffChain = new int[offChain.length];
        Arrays.fill(ofOffChain, -1);
        int[] chainOf = new int[n + offChain.length], offChainOf = new int[n + offChain.length];
        int dof = 0;
        for (int i = 0; i < n; i++) {
            Mimic m = joints[i].mimic();
            if (m == null) {
                chainOf[dof] = i;
                offChainOf[dof] = -1;
                ofChain[i] = dof++;
            } else if (m.leaderOffChain() && ofOffChain[m.leader()] < 0) {
                chainOf[dof] = -1;
                offChainOf[dof] = m.leader();
                ofOffChain[m.leader()] = dof++;
            }
        }
        this.variableChain = Arrays.copyOf(chainOf, dof);
        this.variableOffChain = Arrays.copyOf(offChainOf, dof);
        this.column = followers ? new int[n] : null;
        this.multiplier = followers ? new double[n] : null;
        this.offset = followers ? new double[n] : null;
        if (followers) {
            for (int i = 0; i < n; i++) {
                Mimic m = joints[i].mimic();
                column[i] = m == null ? ofChain[i] : m.leaderOffChain() ? ofOffChain[m.leader()] : ofChain[m.leader()];
                multiplier[i] = m == null ? 1 : m.multiplier();
                offset[i] = m == null ? 0 : m.offset();
            }
        }
    }

    /**
     * A robot from a Denavit–Hartenberg table (section 6.2).
     *
     * @param joints     the rows, joint 1 first; at least one
     * @param convention standard or modified
     * @param base       row-major 4x4 {@code T_w_0}, or null for the identity
     * @param tool       row-major 4x4 from the last DH frame to the end effector, or null
     * @return the robot, its joints named {@code joint1, joint2, ...}, without limits or
     *         followers ({@link #withJointInfo} adds them); its {@link #frames} are the DH frames
     * @throws DiffkinException {@code empty_chain}, {@code unknown_joint_type},
     *                          {@code unknown_convention}, {@code non_finite},
     *                          {@code wrong_shape}, {@code not_rigid}
     */
    public static Robot fromDh(List<DHJoint> joints, DHConvention convention, double[] base, double[] tool) {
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
     * @return the robot, its joints named {@code joint1, joint2, ...}, without limits or
     *         followers ({@link #withJointInfo} adds them); its {@link #frames} are the joint
     *         frames of section 6.3
     * @throws DiffkinException {@code empty_chain}, {@code bad_screw_axis},
     *                          {@code bad_prismatic_axis}, {@code unknown_form},
     *                          {@code non_finite}, {@code wrong_shape}, {@code not_rigid}
     */
    public static Robot fromPoe(double[][] screws, double[] M, PoeForm form, double[] base, double[] tool) {
        return Poe.compile(screws, M, form, base, tool, Where.root(null), Where.root(null));
    }

    /**
     * {@link #withJointInfo(List, List)} without off-chain leaders: every follower's leader is
     * a chain joint.
     *
     * @param info {@link #chainSize()} entries, one per chain joint
     * @return the robot with that information
     */
    public Robot withJointInfo(List<JointInfo> info) {
        return withJointInfo(info, List.of());
    }

    /**
     * The same robot with names, limits and mimic relations (section 6.5), one entry per chain
     * joint, and the off-chain leaders that some of them follow. Its joint variables are the
     * independent chain joints and the off-chain leaders, in chain order, each off-chain leader
     * at the place of its first follower. Its link names and named frames stay.
     *
     * @param info     {@link #chainSize()} entries; a null or empty name is {@code joint<i + 1>}
     * @param offChain the off-chain leaders, in any order, each led by at least one chain
     *                 joint; a {@link Mimic#leaderOffChain()} mimic indexes this list
     * @return the robot with that information
     * @throws DiffkinException {@code wrong_shape} (another number of entries, a null list),
     *                          {@code wrong_type} (a null entry, an off-chain leader without a
     *                          name), {@code duplicate_name} (among chain joints and off-chain
     *                          leaders), {@code bad_limits} (lower > upper, NaN),
     *                          {@code unknown_joint_type} (an off-chain leader neither revolute
     *                          nor prismatic), {@code bad_mimic} (a leader out of range, the joint
     *                          itself, or a follower; an off-chain leader that leads no chain
     *                          joint), {@code non_finite} (multiplier, offset), naming the joint
     */
    public Robot withJointInfo(List<JointInfo> info, List<OffChainJoint> offChain) {
        return withJointInfo(info, offChain, "", "");
    }

    /**
     * {@link #withJointInfo(List, List)}, with {@code prefix} before every message about a
     * chain joint and {@code offChainPrefix} before every message about an off-chain leader.
     */
    Robot withJointInfo(List<JointInfo> info, List<OffChainJoint> offChain, String prefix, String offChainPrefix) {
        String[] ids = checkNames(info, offChain, prefix, offChainPrefix);
        JointInfo[] named = new JointInfo[n];
        for (int i = 0; i < n; i++) {
            JointInfo j = info.get(i);
            checkLimits(j.lower(), j.upper(), "bad_limits", jointError(prefix, i, ids[i]));
            checkMimic(info, offChain.size(), i, prefix, ids[i]);
            named[i] = new JointInfo(ids[i], j.lower(), j.upper(), j.mimic());
        }
        for (int l = 0; l < offChain.size(); l++) {
            OffChainJoint j = offChain.get(l);
            String what = offChainError(offChainPrefix, l, j.name());
            if (j.type() != JointType.REVOLUTE && j.type() != JointType.PRISMATIC) {
                throw new DiffkinException(
                        "unknown_joint_type",
                        what + "type: expected revolute or prismatic, got "
                                + (j.type() == null ? "null" : j.type().id()));
            }
            checkLimits(j.lower(), j.upper(), "bad_limits", what);
            final int leader = l;
            if (info.stream()
                    .map(JointInfo::mimic)
                    .noneMatch(m -> m != null && m.leaderOffChain() && m.leader() == leader)) {
                throw new DiffkinException(
                        "bad_mimic",
                        what + "leads no chain joint; an off-chain leader is an "
                                + "entry of q only through its followers");
            }
        }
        return new Robot(
                F,
                types,
                pitch,
                linkOffsets,
                T_w_base,
                T_ee_tool,
                named,
                offChain.toArray(OffChainJoint[]::new),
                name,
                linkNames,
                namedFrames);
    }

    /**
     * Checks the entries and the names of {@link #withJointInfo(List, List)}: one entry per
     * chain joint, none null, every off-chain leader named, no name given twice among the chain
     * joints (a null or empty name being {@code joint<i + 1>}) and the off-chain leaders.
     *
     * @return the name of each chain joint
     * @throws DiffkinException {@code wrong_shape}, {@code wrong_type}, {@code duplicate_name}
     */
    String[] checkNames(List<JointInfo> info, List<OffChainJoint> offChain, String prefix, String offChainPrefix) {
        if (info == null || info.size() != n) {
            throw new DiffkinException(
                    "wrong_shape",
                    prefix + "joints: expected " + n + " entries, got " + (info == null ? "null" : info.size()));
        }
        if (offChain == null) {
            throw new DiffkinException("wrong_shape", offChainPrefix + "off-chain leaders: expected a list, got null");
        }
        for (int i = 0; i < n; i++) {
            if (info.get(i) == null) {
                throw new DiffkinException("wrong_type", prefix + "joint " + i + ": expected a JointInfo, got null");
            }
        }
        for (int l = 0; l < offChain.size(); l++) {
            OffChainJoint j = offChain.get(l);
            if (j == null || j.name() == null || j.name().isEmpty()) {
                throw new DiffkinException(
                        "wrong_type",
                        offChainPrefix + "off-chain leader " + l + ": expected "
                                + (j == null ? "an OffChainJoint, got null" : "a name, got " + Names.quote(j.name())));
            }
        }
        String[] ids = new String[n];
        Map<String, String> seen = new HashMap<>();
        for (int i = 0; i < n; i++) {
            String given = info.get(i).name();
            ids[i] = given == null || given.isEmpty() ? defaultName(i) : given;
            String before = seen.putIfAbsent(ids[i], "joint " + i);
            if (before != null) {
                throw new DiffkinException(
                        "duplicate_name", jointError(prefix, i, ids[i]) + "the name is already used by " + before);
            }
        }
        for (int l = 0; l < offChain.size(); l++) {
            String id = offChain.get(l).name();
            String before = seen.putIfAbsent(id, "off-chain leader " + l);
            if (before != null) {
                throw new DiffkinException(
                        "duplicate_name",
                        offChainError(offChainPrefix, l, id) + "the name is already used by " + before);
            }
        }
        return ids;
    }

    private static void checkLimits(double lower, double upper, String code, String what) {
        if (Double.isNaN(lower) || Double.isNaN(upper) || lower > upper) {
            throw new DiffkinException(
                    code, what + "limits: expected lower <= upper, got [" + lower + ", " + upper + "]");
        }
    }

    private void checkMimic(List<JointInfo> info, int offChainCount, int i, String prefix, String id) {
        Mimic m = info.get(i).mimic();
        if (m == null) {
            return;
        }
        if (m.leaderOffChain()) {
            if (m.leader() < 0 || m.leader() >= offChainCount) {
                throw new DiffkinException(
                        "bad_mimic",
                        jointError(prefix, i, id) + "mimics off-chain leader index " + m.leader()
                                + ", which is not one of the robot's " + offChainCount + " off-chain leaders");
            }
        } else if (m.leader() < 0 || m.leader() >= n || m.leader() == i) {
            throw new DiffkinException(
                    "bad_mimic",
                    jointError(prefix, i, id) + "mimics joint index " + m.leader()
                            + ", which is not another joint of the chain");
        } else if (info.get(m.leader()).mimic() != null) {
            throw new DiffkinException(
                    "bad_mimic",
                    jointError(prefix, i, id) + "mimics joint " + m.leader() + ", which is itself a follower");
        }
        if (!Double.isFinite(m.multiplier()) || !Double.isFinite(m.offset())) {
            throw new DiffkinException(
                    "non_finite",
                    jointError(prefix, i, id) + "mimic multiplier and offset must be finite, got " + m.multiplier()
                            + " and " + m.offset());
        }
    }

    /** {@code prefix joint i ("id"): }, the start of a message about chain joint {@code i}. */
    private static String jointError(String prefix, int i, String id) {
        return prefix + "joint " + i + " (" + Names.quote(id) + "): ";
    }

    /** The start of a message about off-chain leader {@code l}. */
    private static String offChainError(String prefix, int l, String id) {
        return prefix + "off-chain leader " + l + " (" + Names.quote(id) + "): ";
    }

    /**
     * This robot between a further base and tool: {@code T'(q) = base T(q) tool}; its frames
     * move with the base, and its joint information, link names and named frames stay.
     *
     * @param base row-major 4x4, or null for the identity
     * @param tool row-major 4x4, or null for the identity
     * @return the robot, with {@code base() = base · base()} and {@code tool() = tool() · tool}
     * @throws DiffkinException {@code wrong_shape}, {@code non_finite}, {@code not_rigid},
     *                          naming {@code base} or {@code tool}
     */
    public Robot withBaseTool(double[] base, double[] tool) {
        double[] B = transformOrIdentity(base, Where.root(null).at("base"));
        double[] T = transformOrIdentity(tool, Where.root(null).at("tool"));
        double[] F2 = F.clone();
        SE3.multiply(B, 0, F, 0, F2, 0);
        SE3.multiply(F, 16 * n, T, 0, F2, 16 * n);
        return new Robot(
                F2,
                types,
                pitch,
                linkOffsets,
                SE3.multiply(B, T_w_base, new double[16]),
                SE3.multiply(T_ee_tool, T, new double[16]),
                joints,
                offChain,
                name,
                linkNames,
                namedFrames);
    }

    /**
     * @param name the robot's name, or null for none
     * @return the same robot with that name, joint information, link names and named frames
     */
    public Robot withName(String name) {
        return new Robot(
                F,
                types,
                pitch,
                linkOffsets,
                T_w_base,
                T_ee_tool,
                joints,
                offChain,
                name == null ? "" : name,
                linkNames,
                namedFrames);
    }

    /** @return the robot's name, {@code ""} when none was given */
    public String name() {
        return name;
    }

    /**
     * @return the number of joint variables: the length of {@code q}, the columns of a
     *         Jacobian (the independent chain joints and the off-chain leaders)
     */
    public int dof() {
        return variableChain.length;
    }

    /** @return the number of chain joints, the moving joints of the chain, followers included */
    public int chainSize() {
        return n;
    }

    /** @return whether some chain joint is a follower ({@link JointInfo#mimic()} not null) */
    public boolean hasFollowers() {
        return column != null;
    }

    /**
     * @param i chain joint index, 0-based, below {@link #chainSize()}
     * @return the type of chain joint {@code i}, as classified from its screw
     * @throws DiffkinException {@code out_of_range} for another index
     */
    public JointType chainJointType(int i) {
        return types[chainJoint(i)];
    }

    /**
     * @param i chain joint index, 0-based, below {@link #chainSize()}
     * @return its pitch in m/rad, 0 unless {@link JointType#SCREW}
     * @throws DiffkinException {@code out_of_range} for another index
     */
    public double chainJointPitch(int i) {
        return pitch[chainJoint(i)];
    }

    /**
     * @return names, limits and mimics of the {@link #chainSize()} chain joints, indexed by
     *         chain joint, unmodifiable
     */
    public List<JointInfo> chainJointInfo() {
        return List.of(joints);
    }

    /**
     * @return the off-chain leaders (section 6.5), in the order given, unmodifiable; a
     *         {@link Mimic#leaderOffChain()} mimic indexes this list. Empty when every follower
     *         follows a chain joint.
     */
    public List<OffChainJoint> offChain() {
        return List.of(offChain);
    }

    /**
     * @param k joint variable index, 0-based, below {@link #dof()}
     * @return its chain joint index, or -1 for an off-chain leader
     * @throws DiffkinException {@code out_of_range} for another index
     */
    public int variableChainIndex(int k) {
        return variableChain[variable(k)];
    }

    /**
     * @param k joint variable index, 0-based, below {@link #dof()}
     * @return its name: the chain joint's or the off-chain leader's
     * @throws DiffkinException {@code out_of_range} for another index
     */
    public String variableName(int k) {
        int i = variableChain[variable(k)];
        return i >= 0 ? joints[i].name() : offChain[variableOffChain[k]].name();
    }

    /**
     * @param k joint variable index, 0-based, below {@link #dof()}
     * @return its type: the chain joint's, or the off-chain leader's (revolute or prismatic)
     * @throws DiffkinException {@code out_of_range} for another index
     */
    public JointType variableType(int k) {
        int i = variableChain[variable(k)];
        return i >= 0 ? types[i] : offChain[variableOffChain[k]].type();
    }

    /**
     * @param k joint variable index, 0-based, below {@link #dof()}
     * @return its pitch in m/rad: the chain joint's, 0 for an off-chain leader
     * @throws DiffkinException {@code out_of_range} for another index
     */
    public double variablePitch(int k) {
        int i = variableChain[variable(k)];
        return i >= 0 ? pitch[i] : 0;
    }

    /**
     * @param k joint variable index, 0-based, below {@link #dof()}
     * @return its lower limit, rad or m, {@code -Infinity} when unlimited
     * @throws DiffkinException {@code out_of_range} for another index
     */
    public double variableLower(int k) {
        int i = variableChain[variable(k)];
        return i >= 0 ? joints[i].lower() : offChain[variableOffChain[k]].lower();
    }

    /**
     * @param k joint variable index, 0-based, below {@link #dof()}
     * @return its upper limit, rad or m, {@code +Infinity} when unlimited
     * @throws DiffkinException {@code out_of_range} for another index
     */
    public double variableUpper(int k) {
        int i = variableChain[variable(k)];
        return i >= 0 ? joints[i].upper() : offChain[variableOffChain[k]].upper();
    }

    /** @return the names of the {@link #dof()} joint variables, the entries of {@code q} */
    public List<String> variableNames() {
        return IntStream.range(0, dof()).mapToObj(this::variableName).toList();
    }

    /**
     * @return {@link #dof()} new arrays {@code {lower, upper}}, the limits of the joint
     *         variables in rad or m, infinite where unlimited
     */
    public double[][] variableLimits() {
        return IntStream.range(0, dof())
                .mapToObj(k -> new double[] {variableLower(k), variableUpper(k)})
                .toArray(double[][]::new);
    }

    /** The name of a mimic's leader, a chain joint or an off-chain leader of this robot. */
    String leaderName(Mimic m) {
        return m.leaderOffChain() ? offChain[m.leader()].name() : joints[m.leader()].name();
    }

    /** {@code i}, checked to be a chain joint index. */
    private int chainJoint(int i) {
        if (i < 0 || i >= n) {
            throw new DiffkinException(
                    "out_of_range", "chain joint: expected an index in 0.." + (n - 1) + ", got " + i);
        }
        return i;
    }

    /** {@code k}, checked to be a joint variable index. */
    private int variable(int k) {
        if (k < 0 || k >= variableChain.length) {
            throw new DiffkinException(
                    "out_of_range",
                    "joint variable: expected an index in 0.." + (variableChain.length - 1) + ", got " + k);
        }
        return k;
    }

    /** @return a workspace sized for this robot's chain */
    public Workspace newWorkspace() {
        return new Workspace(n);
    }

    /**
     * End-effector pose {@code T_w_e(q)}.
     *
     * @param q   {@link #dof()} joint variables
     * @param ws  this thread's workspace
     * @param out {@code double[16]}, row-major
     * @return {@code out}
     * @throws DiffkinException {@code q_shape}, {@code non_finite}, {@code out_of_range} (q), {@code wrong_shape}
     */
    public double[] fk(double[] q, Workspace ws, double[] out) {
        Validation.length(out, 16, "fk out");
        walk(q, ws, null, null);
        System.arraycopy(ws.T, 0, out, 0, 16);
        return out;
    }

    /**
     * World poses of the base and the links (section 6.6), one per chain joint, followers
     * included: {@code frames[0]} is the base, {@code frames[i]} link {@code i}'s frame: the
     * DH frame for DH robots, the URDF link frame for URDF robots, the joint frame
     * {@code T_w_ji} for PoE robots. A PoE joint frame has z along the joint axis, its origin
     * at home at the point of the axis nearest the base origin (the base origin itself for a
     * prismatic joint) and a fixed x axis perpendicular to z.
     *
     * @param q   {@link #dof()} joint variables
     * @param ws  this thread's workspace
     * @param out {@code double[16 * (chainSize() + 1)]}: pose {@code i}, row-major, at {@code out[16 i ..]}
     * @return {@code out}
     * @throws DiffkinException {@code q_shape}, {@code non_finite}, {@code out_of_range} (q), {@code wrong_shape}
     */
    public double[] frames(double[] q, Workspace ws, double[] out) {
        Validation.length(out, 16 * (n + 1), "frames out");
        walk(q, ws, out, null);
        return out;
    }

    /**
     * Geometric Jacobian in {@code frame} (section 4), {@code V = J qdot}, one column per joint
     * variable: a chain joint's own column plus each follower's column times its multiplier
     * (section 6.5); an off-chain leader's column is the sum of its followers' columns times
     * their multipliers.
     *
     * @param q     {@link #dof()} joint variables
     * @param frame space ({@code Js}), body ({@code Jb}) or hybrid ({@code Jh})
     * @param order row order of the twist halves
     * @param ws    this thread's workspace
     * @param out   {@code double[6 * dof()]}, row-major 6 x dof; columns per radian or per metre
     * @return {@code out}
     * @throws DiffkinException {@code q_shape}, {@code non_finite}, {@code out_of_range} (q), {@code wrong_shape},
     *                          {@code unknown_frame} or {@code unknown_order} for a null frame or order
     */
    public double[] jacobian(double[] q, Frame frame, Order order, Workspace ws, double[] out) {
        requireFrameOrder(frame, order);
        Validation.length(out, 6 * variableChain.length, "jacobian out");
        walk(q, ws, null, null);
        Columns.fill(types, pitch, column, multiplier, variableChain.length, ws.T, ws.z, ws.o, frame, order, out);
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
     * The end-effector pose and one geometric Jacobian from one walk of the chain: what
     * {@link #fk} and {@link #jacobian(double[], Frame, Order, Workspace, double[])} give, for
     * the price of one of them.
     *
     * @param q     {@link #dof()} joint variables
     * @param frame space, body or hybrid
     * @param order row order of the twist halves
     * @param ws    this thread's workspace
     * @param outT  {@code double[16]}, row-major {@code T_w_e}
     * @param outJ  {@code double[6 * dof()]}, row-major 6 x dof
     * @return {@code outJ}
     * @throws DiffkinException {@code q_shape}, {@code non_finite}, {@code out_of_range} (q), {@code wrong_shape},
     *                          {@code unknown_frame}, {@code unknown_order}
     */
    public double[] fkJacobian(double[] q, Frame frame, Order order, Workspace ws, double[] outT, double[] outJ) {
        requireFrameOrder(frame, order);
        Validation.length(outT, 16, "fkJacobian outT");
        Validation.length(outJ, 6 * variableChain.length, "fkJacobian outJ");
        walk(q, ws, null, null);
        System.arraycopy(ws.T, 0, outT, 0, 16);
        Columns.fill(types, pitch, column, multiplier, variableChain.length, ws.T, ws.z, ws.o, frame, order, outJ);
        return outJ;
    }

    /**
     * The Jacobians, and the poses, of frames on links (section 6.7), from one walk of the
     * chain: each joint's world axis and its space column once, each link pose that a frame
     * needs once, then each frame's columns. The Jacobian of a frame {@code f} on link
     * {@code k} is that of section 4 with the end effector replaced by {@code f}: chain joint
     * {@code i} (1-based) contributes its column when {@code i <= k} and nothing otherwise; a
     * follower adds its column, times its multiplier, to its leader's variable only when the
     * follower itself is at {@code i <= k}, so an off-chain leader's column is zero on the links
     * before its first follower. A frame on the base ({@code k = 0}) has a zero Jacobian.
     *
     * @param q      {@link #dof()} joint variables
     * @param frame  space, body or hybrid, with the reference point and rotation of each
     *               frame {@code f}
     * @param order  row order of the twist halves
     * @param frames the frames, on links {@code 0..chainSize()}, for example
     *               {@link #linkFrames()} or {@code List.of(frame("panda_hand"), point(3, p))}
     * @param ws     this thread's workspace
     * @param outJ   {@code double[frames.size() * 6 * dof()]}: frame {@code f}'s row-major 6 x
     *               dof Jacobian at {@code outJ[6 dof f ..]}
     * @param outT   {@code double[16 * frames.size()]} for the poses {@code T_w_f}, row-major,
     *               at {@code outT[16 f ..]}; or null
     * @return {@code outJ}
     * @throws DiffkinException {@code q_shape}, {@code non_finite}, {@code out_of_range} (q), {@code wrong_shape} (an
     *                          output of another length, a null list), {@code wrong_type} (a
     *                          null frame), {@code out_of_range} (a link outside
     *                          {@code 0..chainSize()}), {@code unknown_frame},
     *                          {@code unknown_order}
     */
    public double[] jacobians(
            double[] q,
            Frame frame,
            Order order,
            List<FrameOnLink> frames,
            Workspace ws,
            double[] outJ,
            double[] outT) {
        requireFrameOrder(frame, order);
        if (frames == null) {
            throw new DiffkinException("wrong_shape", "frames: expected a list of frames on links, got null");
        }
        int count = frames.size();
        Validation.length(outJ, count * 6 * variableChain.length, "jacobians outJ");
        if (outT != null) {
            Validation.length(outT, 16 * count, "jacobians outT");
        }
        if (ws == null) {
            throw new DiffkinException("wrong_shape", "workspace: expected a workspace, got null");
        }
        ws.require(n);
        ws.requireFrames(n);
        boolean[] needed = ws.needed;
        Arrays.fill(needed, 0, n + 1, false);
        for (int f = 0; f < count; f++) {
            FrameOnLink on = frames.get(f);
            if (on == null) {
                throw new DiffkinException("wrong_type", "frames[" + f + "]: expected a frame on a link, got null");
            }
            if (on.link() > n) {
                throw new DiffkinException(
                        "out_of_range",
                        "frames[" + f + "].link: expected a link index in 0.." + n + ", got " + on.link());
            }
            needed[on.link()] = true;
        }
        walk(q, ws, ws.links, needed);
        Columns.spaceColumns(types, pitch, ws.z, ws.o, ws.space);
        Columns.frames(
                column,
                multiplier,
                variableChain.length,
                ws.links,
                ws.space,
                frames,
                frame,
                order,
                outJ,
                outT,
                ws.frame);
        return outJ;
    }

    /**
     * {@link #jacobians(double[], Frame, Order, List, Workspace, double[], double[])} of every
     * link, {@link #linkFrames()}: {@code outJ} holds {@code chainSize()} Jacobians, link
     * {@code k}'s at {@code outJ[6 dof (k - 1) ..]}, and {@code outT} (or null) the link poses
     * {@code frames(q)[1..]}.
     */
    public double[] jacobians(double[] q, Frame frame, Order order, Workspace ws, double[] outJ, double[] outT) {
        return jacobians(q, frame, order, linkFrames(), ws, outJ, outT);
    }

    private static void requireFrameOrder(Frame frame, Order order) {
        if (frame == null) {
            throw new DiffkinException("unknown_frame", "frame: expected space, body or hybrid, got null");
        }
        if (order == null) {
            throw new DiffkinException("unknown_order", "order: expected wv or vw, got null");
        }
    }

    /**
     * @return the {@link #chainSize()} + 1 link names (section 6.7): {@code linkNames().get(0)}
     *         names the base and {@code get(i)} link {@code i}, whose pose is
     *         {@code frames(q)[i]}; for a URDF robot the base link and the child link of each
     *         moving joint, for DH and PoE robots {@code base}, {@code link1}, ...
     */
    public List<String> linkNames() {
        return List.of(linkNames);
    }

    /**
     * @return the named frames (section 6.7): for a URDF robot every other link that hangs
     *         from a chain link or the base link through fixed joints only, in the order of
     *         their links; none for DH and PoE robots
     */
    public List<NamedFrame> namedFrames() {
        return List.of(namedFrames);
    }

    /**
     * @return the frames of links {@code 1..chainSize()}, in order, each with
     *         {@code T_link_frame = I}: the list {@link #jacobians} takes for every link
     */
    public List<FrameOnLink> linkFrames() {
        List<FrameOnLink> frames = linkFrames;
        if (frames == null) {
            FrameOnLink[] all = new FrameOnLink[n];
            for (int k = 1; k <= n; k++) {
                all[k - 1] = FrameOnLink.of(k);
            }
            frames = List.of(all);
            linkFrames = frames;
        }
        return frames;
    }

    /**
     * @param name a link name ({@link #linkNames()}) or a named frame ({@link #namedFrames()})
     * @return that link's frame, or that named frame on its link
     * @throws DiffkinException {@code not_in_chain} for any other name, listing the names
     */
    public FrameOnLink frame(String name) {
        for (int k = 0; k <= n; k++) {
            if (linkNames[k].equals(name)) {
                return FrameOnLink.of(k);
            }
        }
        for (NamedFrame f : namedFrames) {
            if (f.name().equals(name)) {
                return f.frame();
            }
        }
        throw new DiffkinException(
                "not_in_chain",
                "frame " + Names.quote(name)
                        + ": expected a link name or a named frame of this robot; links: " + names(List.of(linkNames))
                        + "; named frames: "
                        + names(namedFrames().stream().map(NamedFrame::name).toList()));
    }

    /**
     * @param name a link name or a named frame
     * @param X    row-major 4x4 {@code double[16]}, rigid: a transform applied after the named one
     * @return the frame {@code (k, T_link_name X)}
     * @throws DiffkinException {@code not_in_chain}; {@code wrong_shape}, {@code non_finite}
     *                          or {@code not_rigid} for {@code X}
     */
    public FrameOnLink frame(String name, double[] X) {
        Validation.rigid(X, "X");
        FrameOnLink named = frame(name);
        return new FrameOnLink(named.link(), SE3.multiply(named.transform(), X, new double[16]));
    }

    /**
     * @param name a link name or a named frame
     * @param p    3 numbers, a point in the coordinates of that frame
     * @return the frame at {@code p} with the named frame's axes: {@code (k, T_link_name [[I, p], [0, 1]])}
     * @throws DiffkinException {@code not_in_chain}; {@code wrong_shape} (not 3 numbers) or
     *                          {@code non_finite} for {@code p}
     */
    public FrameOnLink point(String name, double[] p) {
        double[] X = translation(p);
        FrameOnLink named = frame(name);
        return new FrameOnLink(named.link(), SE3.multiply(named.transform(), X, new double[16]));
    }

    /**
     * @param link a link index, {@code 0..chainSize()}: 0 the base, {@code k} link {@code k}
     * @return that link's frame
     * @throws DiffkinException {@code out_of_range} for another index
     */
    public FrameOnLink frame(int link) {
        return FrameOnLink.of(linkIndex(link));
    }

    /**
     * @param link a link index, {@code 0..chainSize()}
     * @param X    row-major 4x4 {@code double[16]}, rigid: {@code T_link_frame}
     * @return the frame {@code (link, X)}
     * @throws DiffkinException {@code out_of_range}; {@code wrong_shape}, {@code non_finite}
     *                          or {@code not_rigid} for {@code X}
     */
    public FrameOnLink frame(int link, double[] X) {
        Validation.rigid(X, "X");
        return new FrameOnLink(linkIndex(link), X);
    }

    /**
     * @param link a link index, {@code 0..chainSize()}
     * @param p    3 numbers, a point in the link's frame
     * @return the frame {@code (link, [[I, p], [0, 1]])}
     * @throws DiffkinException {@code out_of_range}; {@code wrong_shape} (not 3 numbers) or
     *                          {@code non_finite} for {@code p}
     */
    public FrameOnLink point(int link, double[] p) {
        double[] X = translation(p);
        return new FrameOnLink(linkIndex(link), X);
    }

    private int linkIndex(int link) {
        if (link < 0 || link > n) {
            throw new DiffkinException("out_of_range", "link: expected a link index in 0.." + n + ", got " + link);
        }
        return link;
    }

    /** {@code [[I, p], [0, 1]]}, {@code p} checked. */
    private static double[] translation(double[] p) {
        if (p == null) {
            throw new DiffkinException("wrong_shape", "point: expected 3 numbers, got null");
        }
        if (p.length != 3) {
            throw new DiffkinException("wrong_shape", "point: expected 3 numbers, got " + p.length);
        }
        for (int i = 0; i < 3; i++) {
            if (!Double.isFinite(p[i])) {
                throw new DiffkinException("non_finite", "point[" + i + "]: expected a finite number, got " + p[i]);
            }
        }
        double[] X = SE3.identity(new double[16]);
        X[3] = p[0];
        X[7] = p[1];
        X[11] = p[2];
        return X;
    }

    /** A list of names for a message, the first 20 of a longer one. */
    private static String names(List<String> names) {
        if (names.isEmpty()) {
            return "(none)";
        }
        int shown = Math.min(names.size(), 20);
        String listed = String.join(", ", names.subList(0, shown));
        return shown == names.size() ? listed : listed + ", ... (" + (names.size() - shown) + " more)";
    }

    /**
     * The same robot with link names and named frames (section 6.7).
     *
     * @param names  {@code chainSize() + 1} names, unique
     * @param frames named frames on links {@code 0..chainSize()}, their names unique and none a link name
     * @param prefix before every message
     * @throws DiffkinException {@code wrong_shape}, {@code duplicate_name}, {@code out_of_range}
     */
    Robot withLinks(List<String> names, List<NamedFrame> frames, String prefix) {
        if (names.size() != n + 1) {
            throw new DiffkinException(
                    "wrong_shape", prefix + "link names: expected " + (n + 1) + " names, got " + names.size());
        }
        Map<String, String> seen = new HashMap<>();
        List<String> all = new ArrayList<>(names);
        frames.forEach(f -> all.add(f.name()));
        for (int i = 0; i < all.size(); i++) {
            String id = all.get(i);
            String what = i <= n
                    ? "link " + i
                    : "named frame on link " + frames.get(i - n - 1).link();
            if (id == null || id.isEmpty()) {
                throw new DiffkinException("wrong_type", prefix + what + ": expected a name, got " + Names.quote(id));
            }
            String before = seen.putIfAbsent(id, what);
            if (before != null) {
                throw new DiffkinException(
                        "duplicate_name",
                        prefix + what + " (" + Names.quote(id) + "): the name is already used by " + before);
            }
            if (i > n && frames.get(i - n - 1).link() > n) {
                throw new DiffkinException(
                        "out_of_range",
                        prefix + "named frame " + Names.quote(id) + ": expected a link index in 0.." + n + ", got "
                                + frames.get(i - n - 1).link());
            }
        }
        return new Robot(
                F,
                types,
                pitch,
                linkOffsets,
                T_w_base,
                T_ee_tool,
                joints,
                offChain,
                name,
                names.toArray(String[]::new),
                frames.toArray(NamedFrame[]::new));
    }

    /**
     * Screws of the chain joints at home (section 6.1), whatever the description: all chain
     * values zero, mimic offsets not applied.
     *
     * @param form space: {@code S_i} in the base frame; body: {@code B_i = Ad_{M^-1} S_i}
     * @return {@link #chainSize()} new arrays {@code (wx, wy, wz, vx, vy, vz)}
     */
    public double[][] screws(PoeForm form) {
        if (form == null) {
            throw new DiffkinException("unknown_form", "form: expected space or body, got null");
        }
        double[] frames = chainFramesHome();
        double[] T_base_w = SE3.inverse(T_w_base, new double[16]);
        double[] M_inv = SE3.inverse(home(), new double[16]);
        double[] G = new double[16];
        double[][] screws = new double[n][];
        for (int i = 0; i < n; i++) {
            SE3.multiply(T_base_w, 0, frames, 16 * i, G, 0);
            double[] local = types[i] == JointType.PRISMATIC
                    ? new double[] {0, 0, 0, 0, 0, 1}
                    : new double[] {0, 0, 1, 0, 0, pitch[i]};
            screws[i] = SE3.adjointTimes(G, local, new double[6]);
            if (form == PoeForm.BODY) {
                SE3.adjointTimes(M_inv, screws[i], screws[i]);
            }
        }
        return screws;
    }

    /**
     * @return a new {@code double[16]}, the home pose {@code M} in the base frame, before the
     *         tool: {@code T = base M tool} with all chain values zero (mimic offsets not applied)
     */
    public double[] home() {
        double[] frames = chainFramesHome();
        double[] T_w_e = Arrays.copyOfRange(frames, 16 * n, 16 * n + 16);
        double[] T_base_e = SE3.multiply(SE3.inverse(T_w_base, new double[16]), T_w_e, new double[16]);
        return SE3.multiply(T_base_e, SE3.inverse(T_ee_tool, new double[16]), new double[16]);
    }

    /**
     * The world poses of the joint frames with all chain values zero, then the end-effector
     * pose: {@code F_1}, {@code F_1 F_2}, ..., {@code F_1 ... F_{n+1}}, {@code 16 * (n + 1)} entries.
     */
    double[] chainFramesHome() {
        double[] out = F.clone();
        for (int i = 1; i <= n; i++) {
            SE3.multiply(out, 16 * (i - 1), F, 16 * i, out, 16 * i);
        }
        return out;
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
     * The same robot described as a product of exponentials, with the same names, limits,
     * mimics, off-chain leaders and name: equal {@link #fk} and Jacobians; its {@link #frames} are joint frames,
     * so its link names are the defaults ({@code base}, {@code link1}, ...) and it has no named
     * frames (CONVENTIONS 6.7), as in C++ and Python.
     *
     * @param form the form of the description
     * @return {@code fromPoe(screws(form), home(), form, base(), tool())} with this joint information
     */
    public Robot toPoe(PoeForm form) {
        return fromPoe(screws(form), home(), form, T_w_base, T_ee_tool)
                .withJointInfo(chainJointInfo(), offChain())
                .withName(name);
    }

    /** Checks a base or tool transform; null is the identity. */
    static double[] transformOrIdentity(double[] T, Where where) {
        if (T == null) {
            return SE3.identity(new double[16]);
        }
        Validation.rigid(T, where.toString());
        return T.clone();
    }

    private static String defaultName(int i) {
        return "joint" + (i + 1);
    }

    /** {@code base}, {@code link1}, ..., {@code link<n>}. */
    private static String[] defaultLinkNames(int n) {
        String[] names = new String[n + 1];
        names[0] = "base";
        for (int i = 1; i <= n; i++) {
            names[i] = "link" + i;
        }
        return names;
    }

    /**
     * Walks the chain in the form of {@link WalkPlan}: leaves {@code T_w_e} in {@code ws.T},
     * each joint's world axis and a point on it in {@code ws.z}, {@code ws.o}, and the link
     * frames in {@code framesOut} when it is not null (only those marked in {@code needed}
     * when that is not null). The sines and cosines of all joints are
     * taken first; the pose is kept in locals, and each joint is a step {@code Tx(a) Rx(alpha)}
     * (30 multiply-adds with the joint's motion) or, where the plan keeps one, a rigid product.
     */
    private void walk(double[] q, Workspace ws, double[] framesOut, boolean[] needed) {
        if (ws == null) {
            throw new DiffkinException("wrong_shape", "workspace: expected a workspace, got null");
        }
        ws.require(n);
        Validation.q(q, variableChain.length);
        final WalkPlan p = plan;
        double[] value = ws.value, angle = ws.angle, s = ws.s, c = ws.c, z = ws.z, o = ws.o;
        for (int i = 0; i < n; i++) {
            value[i] = column == null ? q[i] : multiplier[i] * q[column[i]] + offset[i];
            angle[i] = types[i] == JointType.PRISMATIC ? 0 : value[i] + p.theta0[i];
        }
        SinCos.of(angle, n, s, c);
        if (framesOut != null) {
            System.arraycopy(T_w_base, 0, framesOut, 0, 16);
        }
        double[] S = p.start;
        double t00 = S[0], t01 = S[1], t02 = S[2], t03 = S[3];
        double t10 = S[4], t11 = S[5], t12 = S[6], t13 = S[7];
        double t20 = S[8], t21 = S[9], t22 = S[10], t23 = S[11];
        double[] B = p.G;
        for (int i = 0; i <= n; i++) {
            int b = 16 * i;
            if ((i & 1023) == 0 && i > 0) { // R <- R (3 I - R^T R) / 2
                double m00 = 1.5 - 0.5 * (t00 * t00 + t10 * t10 + t20 * t20);
                double m11 = 1.5 - 0.5 * (t01 * t01 + t11 * t11 + t21 * t21);
                double m22 = 1.5 - 0.5 * (t02 * t02 + t12 * t12 + t22 * t22);
                double m01 = -0.5 * (t00 * t01 + t10 * t11 + t20 * t21);
                double m02 = -0.5 * (t00 * t02 + t10 * t12 + t20 * t22);
                double m12 = -0.5 * (t01 * t02 + t11 * t12 + t21 * t22);
                double x0 = t00, x1 = t01, x2 = t02;
                t00 = x0 * m00 + x1 * m01 + x2 * m02;
                t01 = x0 * m01 + x1 * m11 + x2 * m12;
                t02 = x0 * m02 + x1 * m12 + x2 * m22;
                x0 = t10;
                x1 = t11;
                x2 = t12;
                t10 = x0 * m00 + x1 * m01 + x2 * m02;
                t11 = x0 * m01 + x1 * m11 + x2 * m12;
                t12 = x0 * m02 + x1 * m12 + x2 * m22;
                x0 = t20;
                x1 = t21;
                x2 = t22;
                t20 = x0 * m00 + x1 * m01 + x2 * m02;
                t21 = x0 * m01 + x1 * m11 + x2 * m12;
                t22 = x0 * m02 + x1 * m12 + x2 * m22;
            }
            if (i == n) {
                B = F; // the last step: F_{n+1}
            }
            if (i == n || (i > 0 && p.general[i])) {
                double b00 = B[b], b01 = B[b + 1], b02 = B[b + 2], b03 = B[b + 3];
                double b10 = B[b + 4], b11 = B[b + 5], b12 = B[b + 6], b13 = B[b + 7];
                double b20 = B[b + 8], b21 = B[b + 9], b22 = B[b + 10], b23 = B[b + 11];
                double a0 = t00, a1 = t01, a2 = t02;
                t00 = a0 * b00 + a1 * b10 + a2 * b20;
                t01 = a0 * b01 + a1 * b11 + a2 * b21;
                t02 = a0 * b02 + a1 * b12 + a2 * b22;
                t03 += a0 * b03 + a1 * b13 + a2 * b23;
                a0 = t10;
                a1 = t11;
                a2 = t12;
                t10 = a0 * b00 + a1 * b10 + a2 * b20;
                t11 = a0 * b01 + a1 * b11 + a2 * b21;
                t12 = a0 * b02 + a1 * b12 + a2 * b22;
                t13 += a0 * b03 + a1 * b13 + a2 * b23;
                a0 = t20;
                a1 = t21;
                a2 = t22;
                t20 = a0 * b00 + a1 * b10 + a2 * b20;
                t21 = a0 * b01 + a1 * b11 + a2 * b21;
                t22 = a0 * b02 + a1 * b12 + a2 * b22;
                t23 += a0 * b03 + a1 * b13 + a2 * b23;
                if (i == n) {
                    break;
                }
            } else if (i > 0) {
                double a = p.a[i], ca = p.cosAlpha[i], sa = p.sinAlpha[i], y, w;
                if (a != 0) {
                    t03 += a * t00;
                    t13 += a * t10;
                    t23 += a * t20;
                }
                if (ca == 0) { // a quarter turn: y' = sa z, z' = -sa y with sa = +-1
                    y = t01;
                    t01 = sa * t02;
                    t02 = -sa * y;
                    y = t11;
                    t11 = sa * t12;
                    t12 = -sa * y;
                    y = t21;
                    t21 = sa * t22;
                    t22 = -sa * y;
                } else if (ca != 1 || sa != 0) {
                    y = t01;
                    w = t02;
                    t01 = ca * y + sa * w;
                    t02 = ca * w - sa * y;
                    y = t11;
                    w = t12;
                    t11 = ca * y + sa * w;
                    t12 = ca * w - sa * y;
                    y = t21;
                    w = t22;
                    t21 = ca * y + sa * w;
                    t22 = ca * w - sa * y;
                }
            }
            z[3 * i] = t02;
            z[3 * i + 1] = t12;
            z[3 * i + 2] = t22;
            o[3 * i] = t03;
            o[3 * i + 1] = t13;
            o[3 * i + 2] = t23;
            JointType type = types[i];
            boolean prismatic = type == JointType.PRISMATIC;
            double ci = prismatic ? p.cosTheta0[i] : c[i], si = prismatic ? p.sinTheta0[i] : s[i], x, y;
            if (!prismatic || p.theta0[i] != 0) {
                x = t00;
                y = t01;
                t00 = ci * x + si * y;
                t01 = ci * y - si * x;
                x = t10;
                y = t11;
                t10 = ci * x + si * y;
                t11 = ci * y - si * x;
                x = t20;
                y = t21;
                t20 = ci * x + si * y;
                t21 = ci * y - si * x;
            }
            double shift = p.d0[i] + (prismatic ? value[i] : type == JointType.SCREW ? pitch[i] * value[i] : 0);
            if (shift != 0) {
                t03 += shift * t02;
                t13 += shift * t12;
                t23 += shift * t22;
            }
            if (framesOut != null && (needed == null || needed[i + 1])) {
                store(ws.T, t00, t01, t02, t03, t10, t11, t12, t13, t20, t21, t22, t23);
                SE3.multiply(ws.T, 0, p.frameOffsets, 16 * i, framesOut, 16 * (i + 1));
            }
        }
        store(ws.T, t00, t01, t02, t03, t10, t11, t12, t13, t20, t21, t22, t23);
    }

    private static void store(
            double[] T,
            double t00,
            double t01,
            double t02,
            double t03,
            double t10,
            double t11,
            double t12,
            double t13,
            double t20,
            double t21,
            double t22,
            double t23) {
        T[0] = t00;
        T[1] = t01;
        T[2] = t02;
        T[3] = t03;
        T[4] = t10;
        T[5] = t11;
        T[6] = t12;
        T[7] = t13;
        T[8] = t20;
        T[9] = t21;
        T[10] = t22;
        T[11] = t23;
        T[12] = 0;
        T[13] = 0;
        T[14] = 0;
        T[15] = 1;
    }
}
