package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTimeoutPreemptively;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.nio.file.Files;
import java.nio.file.Path;
import java.time.Duration;
import java.util.Arrays;
import java.util.List;
import java.util.Locale;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;

/**
 * URDF reading (spec/CONVENTIONS.md, section 6.4): the copies of the UR5 and Panda URDFs in
 * spec/vectors/urdf, a small arm whose link frames are composed here from elementary
 * exponentials, the {@code urdf} model form, and every URDF error code with what its message names.
 */
class UrdfTest {
    private static final Path URDFS = Fixtures.repo().resolve("spec/vectors/urdf");
    private static final double INF = Double.POSITIVE_INFINITY;
    private static final double SQRT_HALF = Math.sqrt(0.5);

    /** world -fixed-> base -j1-> l1 -j2-> l2 -j3-> l3 -fixed-> flange, with a transmission to ignore. */
    private static final String ARM = """
            <?xml version="1.0"?>
            <robot name="arm">
              <link name="world"/><link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="flange"/>
              <transmission name="t1"><joint name="j1"/></transmission>
              <joint name="mount" type="fixed"><parent link="world"/><child link="base"/>
                <origin xyz="0.1 0 0.2" rpy="0 0 0.5"/></joint>
              <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
                <origin xyz="0 0 0.3" rpy="0.2 -0.4 0.9"/><axis xyz="0 0 -1"/><limit lower="-2" upper="2"/></joint>
              <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
                <origin xyz="0.4 0.1 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 2 0"/><limit lower="-1" upper="1"/></joint>
              <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/>
                <origin xyz="0 0 0.25" rpy="-0.3 0.2 0.1"/><axis xyz="1 1 0"/><limit lower="0" upper="0.5"/></joint>
              <joint name="tool" type="fixed"><parent link="l3"/><child link="flange"/><origin xyz="0 0 0.05"/></joint>
            </robot>
            """;

    private static double[] twist(double wx, double wy, double wz, double vx, double vy, double vz) {
        return SE3.exp(new double[] {wx, wy, wz, vx, vy, vz}, new double[16]);
    }

    private static double[] times(double[]... transforms) {
        double[] T = SE3.identity(new double[16]);
        for (double[] factor : transforms) {
            T = SE3.multiply(T, factor, new double[16]);
        }
        return T;
    }

    /** {@code Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)}, each factor an exponential. */
    private static double[] origin(double x, double y, double z, double roll, double pitch, double yaw) {
        return times(
                twist(0, 0, 0, x, y, z),
                twist(0, 0, yaw, 0, 0, 0),
                twist(0, pitch, 0, 0, 0, 0),
                twist(roll, 0, 0, 0, 0, 0));
    }

    /** The URDF link frames of l1, l2, l3 and the flange at q, composed link by link. */
    private static double[][] armFrames(double[] q) {
        double[] l1 =
                times(origin(0.1, 0, 0.2, 0, 0, 0.5), origin(0, 0, 0.3, 0.2, -0.4, 0.9), twist(0, 0, -q[0], 0, 0, 0));
        double[] l2 = times(l1, origin(0.4, 0.1, 0, Math.PI / 2, 0, 0), twist(0, q[1], 0, 0, 0, 0));
        double[] l3 =
                times(l2, origin(0, 0, 0.25, -0.3, 0.2, 0.1), twist(0, 0, 0, SQRT_HALF * q[2], SQRT_HALF * q[2], 0));
        return new double[][] {l1, l2, l3, times(l3, origin(0, 0, 0.05, 0, 0, 0))};
    }

    private static String robot(String body) {
        return "<robot name=\"r\">\n" + body + "\n</robot>\n";
    }

    private static String joint(String name, String type, String parent, String child, String extra) {
        return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\""
                + child + "\"/>" + extra + "</joint>";
    }

    private static String links(String... names) {
        return Arrays.stream(names).map(n -> "<link name=\"" + n + "\"/>").reduce("", String::concat);
    }

    /** a -j1-> b -j2-> c, revolute about z; {@code extra2} goes into j2. */
    private static String twoJoints(String extra2) {
        return robot(links("a", "b", "c")
                + joint("j1", "revolute", "a", "b", "<axis xyz=\"0 0 1\"/>")
                + joint("j2", "revolute", "b", "c", "<axis xyz=\"0 0 1\"/>" + extra2));
    }

    @Test
    void linkFramesAndFkAreTheUrdfComposition() {
        Robot arm = ModelLoader.loadUrdf(ARM, "world", "flange", "arm.urdf");
        assertEquals("arm", arm.name());
        assertEquals(List.of("j1", "j2", "j3"), arm.variableNames());
        assertEquals(
                List.of(JointType.REVOLUTE, JointType.REVOLUTE, JointType.PRISMATIC),
                List.of(arm.chainJointType(0), arm.chainJointType(1), arm.chainJointType(2)));
        double[][] limits = arm.variableLimits();
        assertEquals(
                List.of(-2.0, 2.0, -INF, INF, 0.0, 0.5),
                List.of(limits[0][0], limits[0][1], limits[1][0], limits[1][1], limits[2][0], limits[2][1]),
                "continuous joints have no limits");
        for (double[] q : new double[][] {{0, 0, 0}, {0.7, -1.1, 0.3}, {-2.5, 3.0, -0.4}}) {
            double[][] expected = armFrames(q);
            double[] frames = arm.frames(q, arm.newWorkspace(), new double[64]);
            Fixtures.assertClose(SE3.identity(new double[16]), Arrays.copyOfRange(frames, 0, 16), 4, 0, "frames[0]");
            for (int i = 0; i < 3; i++) {
                Fixtures.assertClose(
                        expected[i],
                        Arrays.copyOfRange(frames, 16 * (i + 1), 16 * (i + 2)),
                        4,
                        1e-12,
                        "frames[" + (i + 1) + "] at " + Arrays.toString(q));
            }
            Fixtures.assertClose(expected[3], arm.fk(q, arm.newWorkspace(), new double[16]), 4, 1e-12, "fk");
        }
        KinematicsProperties.assertSameKinematics(
                arm, ModelLoader.loadUrdf(ARM, null, null, "arm.urdf"), new double[] {0.2, 0.4, 0.1}, 0);
    }

    @Test
    void spaceJacobianIsTheFiniteDifferenceOfTheComposition() {
        Robot arm = ModelLoader.loadUrdf(ARM, null, null, "arm.urdf");
        double[] q = {0.7, -1.1, 0.3};
        double[] J_space = arm.jacobian(q, Frame.SPACE, arm.newWorkspace(), new double[18]);
        double h = 1e-6;
        for (int k = 0; k < 3; k++) {
            double[] plus = q.clone(), minus = q.clone();
            plus[k] += h;
            minus[k] -= h;
            double[] dT =
                    SE3.multiply(armFrames(plus)[3], SE3.inverse(armFrames(minus)[3], new double[16]), new double[16]);
            double[] V = SE3.log(dT, new double[6]);
            for (int r = 0; r < 6; r++) {
                assertEquals(V[r] / (2 * h), J_space[3 * r + k], 1e-7, "J_space row " + r + ", joint " + k);
            }
        }
    }

    @Test
    void axesAreNormalised() {
        Robot unit = ModelLoader.loadUrdf(twoJoints(""), null, null, "unit");
        Robot scaled = ModelLoader.loadUrdf(twoJoints("").replace("0 0 1", "0 0 2.5"), null, null, "scaled");
        KinematicsProperties.assertSameKinematics(unit, scaled, new double[] {0.4, -0.9}, 1e-15);
    }

    @Test
    void mimicJointsFollowTheirLeader() {
        String mimic = twoJoints("<mimic joint=\"j1\" multiplier=\"-0.5\" offset=\"0.2\"/>");
        Robot robot = ModelLoader.loadUrdf(mimic, null, null, "mimic");
        Robot free = ModelLoader.loadUrdf(twoJoints(""), null, null, "free");
        assertEquals(List.of("j1"), robot.variableNames());
        assertEquals(2, robot.chainSize());
        assertEquals(new Mimic(0, -0.5, 0.2), robot.chainJointInfo().get(1).mimic());
        double q = 0.8;
        double[] full = {q, -0.5 * q + 0.2};
        Fixtures.assertClose(
                free.fk(full, free.newWorkspace(), new double[16]),
                robot.fk(new double[] {q}, robot.newWorkspace(), new double[16]),
                4,
                1e-15,
                "T");
        double[] J_free = free.jacobian(full, Frame.HYBRID, free.newWorkspace(), new double[12]);
        double[] J = robot.jacobian(new double[] {q}, Frame.HYBRID, robot.newWorkspace(), new double[6]);
        for (int r = 0; r < 6; r++) {
            assertEquals(J_free[2 * r] - 0.5 * J_free[2 * r + 1], J[r], 1e-15, "row " + r);
        }
    }

    @Test
    void ur5AndPandaCopies() {
        Robot ur5 = ModelLoader.load(URDFS.resolve("ur5.urdf"), "base_link", "tool0");
        assertEquals("ur5", ur5.name());
        assertEquals(
                List.of(
                        "shoulder_pan_joint",
                        "shoulder_lift_joint",
                        "elbow_joint",
                        "wrist_1_joint",
                        "wrist_2_joint",
                        "wrist_3_joint"),
                ur5.variableNames());
        assertEquals(3.14159265359, ur5.variableLimits()[2][1]);
        assertUrdfCode(
                "not_in_chain",
                () -> ModelLoader.load(URDFS.resolve("ur5.urdf")),
                "no tip link given",
                "tree under \"world\"",
                "base, ee_link, tool0");
        Path panda = URDFS.resolve("panda.urdf");
        assertEquals(7, ModelLoader.load(panda, "panda_link0", "panda_link8").dof());
        Robot gripper = ModelLoader.load(panda, null, "panda_leftfinger");
        assertEquals(8, gripper.dof());
        assertEquals(JointType.PRISMATIC, gripper.chainJointType(7));
        assertEquals(0.04, gripper.variableLimits()[7][1]);
        Robot right = ModelLoader.load(panda, null, "panda_rightfinger");
        assertEquals(8, right.dof(), "the seven arm joints and the off-chain panda_finger_joint1");
        assertEquals(8, right.chainSize(), "panda_finger_joint2 follows, so it is no entry of q");
        assertEquals("panda_finger_joint1", right.variableName(7));
        assertEquals(-1, right.variableChainIndex(7), "panda_finger_joint1 is off the chain");
        assertEquals(JointType.PRISMATIC, right.variableType(7));
        assertEquals(List.of(0.0, 0.04), List.of(right.variableLower(7), right.variableUpper(7)));
        assertEquals(List.of(new OffChainJoint("panda_finger_joint1", JointType.PRISMATIC, 0, 0.04)), right.offChain());
        assertEquals(Mimic.offChain(0, 1, 0), right.chainJointInfo().get(7).mimic());
        assertTrue(right.hasFollowers());
        assertUrdfCode(
                "not_in_chain", () -> ModelLoader.load(panda), "panda_hand_tcp, panda_leftfinger, panda_rightfinger");
    }

    /**
     * The Panda's right finger: panda_finger_joint2 follows panda_finger_joint1, which is off
     * the chain and the last joint variable. Every Jacobian column, the leader's included, is
     * the central difference of fk; on the links before its follower the leader's column is zero.
     */
    @Test
    void offChainLeaderColumnIsTheFiniteDifference() {
        Robot right = ModelLoader.load(URDFS.resolve("panda.urdf"), "panda_link0", "panda_rightfinger");
        double[] q = {0.1, -0.7, 0.4, -2.0, 0.3, 1.6, -0.5, 0.015};
        int n = right.dof();
        Workspace ws = right.newWorkspace();
        double h = 1e-6;
        for (Frame frame : Frame.values()) {
            double[] J = right.jacobian(q, frame, ws, new double[6 * n]);
            for (int k = 0; k < n; k++) {
                double[] plus = q.clone(), minus = q.clone();
                plus[k] += h;
                minus[k] -= h;
                double[] Tp = right.fk(plus, ws, new double[16]), Tm = right.fk(minus, ws, new double[16]);
                double[] V = frame == Frame.BODY
                        ? SE3.log(SE3.multiply(SE3.inverse(Tm, new double[16]), Tp, new double[16]), new double[6])
                        : SE3.log(SE3.multiply(Tp, SE3.inverse(Tm, new double[16]), new double[16]), new double[6]);
                if (frame == Frame.HYBRID) {
                    V[3] = Tp[3] - Tm[3];
                    V[4] = Tp[7] - Tm[7];
                    V[5] = Tp[11] - Tm[11];
                }
                for (int r = 0; r < 6; r++) {
                    assertEquals(V[r] / (2 * h), J[n * r + k], 1e-7, frame + " row " + r + ", variable " + k);
                }
            }
        }
        double[] J_tip = right.jacobian(q, Frame.HYBRID, ws, new double[6 * n]);
        double[] J = right.jacobians(q, Frame.HYBRID, Order.WV, ws, new double[8 * 6 * n], null);
        for (int link = 1; link <= 7; link++) {
            for (int r = 0; r < 6; r++) {
                assertEquals(
                        0.0,
                        J[6 * n * (link - 1) + n * r + 7],
                        "link " + link + " row " + r + ": panda_finger_joint1 moves only the finger");
            }
        }
        Fixtures.assertClose(J_tip, Arrays.copyOfRange(J, 6 * n * 7, 6 * n * 8), n, 1e-15, "panda_rightfinger");
        assertTrue(Analysis.check(right, q).passed(), "Analysis.check");
        assertEquals(Analysis.PRISMATIC_STEP, Analysis.defaultSteps(right)[7]);
        assertEquals(0.02, Ik.nominalConfiguration(right, null)[7], 1e-17, "the middle of [0, 0.04] m");
    }

    @Test
    void offChainLeadersMustLead() {
        String gripper = robot(
                links("base", "palm", "left", "right")
                        + joint("arm", "revolute", "base", "palm", "<axis xyz=\"0 0 1\"/>")
                        + joint("left_finger", "%s", "palm", "left", "<axis xyz=\"0 1 0\"/>%s")
                        + joint(
                                "right_finger",
                                "prismatic",
                                "palm",
                                "right",
                                "<axis xyz=\"0 -1 0\"/><limit lower=\"0\" upper=\"0.04\"/><mimic joint=\"left_finger\" multiplier=\"2\"/>"));
        Robot continuous = ModelLoader.loadUrdf(
                String.format(gripper, "continuous", "<limit lower=\"0\" upper=\"1\"/>"), "base", "right", "gripper");
        assertEquals(
                List.of(OffChainJoint.unlimited("left_finger", JointType.REVOLUTE)),
                continuous.offChain(),
                "a continuous joint has no limits");
        Robot revolute = ModelLoader.loadUrdf(
                String.format(gripper, "revolute", "<limit lower=\"-0.5\" upper=\"1\"/>"), "base", "right", "gripper");
        assertEquals(List.of(new OffChainJoint("left_finger", JointType.REVOLUTE, -0.5, 1)), revolute.offChain());
        assertEquals(List.of("arm", "left_finger"), revolute.variableNames());
        assertUrdfCode(
                "bad_mimic",
                () -> ModelLoader.loadUrdf(String.format(gripper, "fixed", ""), "base", "right", "gripper"),
                "\"right_finger\" mimics \"left_finger\"",
                "\"fixed\"");
        assertUrdfCode(
                "bad_mimic",
                () -> ModelLoader.loadUrdf(
                        String.format(gripper, "prismatic", "<mimic joint=\"arm\"/>"), "base", "right", "gripper"),
                "\"right_finger\" mimics \"left_finger\"",
                "itself mimics \"arm\"");
        assertUrdfCode(
                "bad_mimic",
                () -> ModelLoader.loadUrdf(
                        String.format(gripper, "prismatic", "")
                                .replace("<mimic joint=\"left_finger\"", "<mimic joint=\"nowhere\""),
                        "base",
                        "right",
                        "gripper"),
                "\"right_finger\" mimics \"nowhere\"",
                "not in the URDF");
    }

    @Test
    void theUrdfModelForm(@TempDir Path dir) throws Exception {
        Files.writeString(dir.resolve("arm.urdf"), ARM);
        double[] base = twist(0.1, 0.2, 0.3, 1, 2, 3), tool = twist(0, 0, 0.5, 0, 0, 0.1);
        String model =
                "{\"name\": \"mounted\", \"urdf\": {\"path\": \"arm.urdf\", \"base\": \"base\", \"tip\": \"flange\"}, "
                        + "\"base\": " + rows(base) + ", \"tool\": " + rows(tool) + "}";
        Path file = dir.resolve("mounted.json");
        Files.writeString(file, model);
        Robot mounted = ModelLoader.load(file);
        assertEquals("mounted", mounted.name());
        double[] q = {0.7, -1.1, 0.3};
        double[] T_base_world = SE3.inverse(origin(0.1, 0, 0.2, 0, 0, 0.5), new double[16]);
        double[] T_base_flange = SE3.multiply(T_base_world, armFrames(q)[3], new double[16]);
        Fixtures.assertClose(
                times(base, T_base_flange, tool),
                mounted.fk(q, mounted.newWorkspace(), new double[16]),
                4,
                1e-12,
                "T = base T_urdf tool");
        Fixtures.assertClose(base, mounted.base(), 4, 0, "base");
        KinematicsProperties.assertSameKinematics(mounted, ModelLoader.loadJson(model, "m", dir), q, 0);
        assertEquals(
                "arm",
                ModelLoader.loadJson(model.replace("\"name\": \"mounted\", ", ""), "m", dir)
                        .name(),
                "without a model name, the URDF's");
        DiffkinException e = assertThrows(DiffkinException.class, () -> ModelLoader.loadJson(model, "m"));
        assertEquals("io_error", e.code());
        assertTrue(e.getMessage().startsWith("m: urdf.path: arm.urdf: cannot read"), e.getMessage());
        Files.writeString(dir.resolve("broken.urdf"), ARM.replace("type=\"prismatic\"", "type=\"planar\""));
        e = assertThrows(
                DiffkinException.class, () -> ModelLoader.loadJson(model.replace("arm.urdf", "broken.urdf"), "m", dir));
        assertEquals("unsupported_joint", e.code());
        assertTrue(e.getMessage().startsWith("m: " + dir.resolve("broken.urdf") + ": joint \"j3\""), e.getMessage());
    }

    @Test
    void urdfFormFieldsAndLoadArguments(@TempDir Path dir) throws Exception {
        assertModelCode("unknown_field", "{\"urdf\": {\"path\": \"a.urdf\", \"file\": \"b\"}}", "urdf", "\"file\"");
        assertModelCode("missing_field", "{\"urdf\": {\"tip\": \"x\"}}", "urdf", "\"path\"");
        assertModelCode("wrong_type", "{\"urdf\": {\"path\": 3}}", "urdf.path", "string");
        assertModelCode("wrong_type", "{\"urdf\": {\"path\": \"a.urdf\", \"base\": [\"x\"]}}", "urdf.base");
        Path urdf = dir.resolve("arm.xml");
        Files.writeString(urdf, ARM);
        KinematicsProperties.assertSameKinematics(
                ModelLoader.loadUrdf(ARM, null, null, null),
                ModelLoader.load(urdf.toString()),
                new double[] {0.1, 0.2, 0.3},
                0);
        Path json = Fixtures.repo().resolve("models/planar2r.json");
        assertUrdfCode("wrong_type", () -> ModelLoader.load(json, "base", null), "URDF files only");
    }

    private static String rows(double[] T) {
        StringBuilder s = new StringBuilder("[");
        for (int i = 0; i < 4; i++) {
            s.append(i == 0 ? "[" : ", [");
            for (int j = 0; j < 4; j++) {
                s.append(j == 0 ? "" : ", ").append(T[4 * i + j]);
            }
            s.append("]");
        }
        return s.append("]").toString();
    }

    @Test
    void xmlSyntax() {
        assertUrdfCode(
                "xml_syntax",
                () -> read("<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/></robots>\n"),
                "r.urdf: not well-formed XML at line 3");
        assertUrdfCode("xml_syntax", () -> read(""), "not well-formed XML");
        String entity = "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [<!ENTITY secret SYSTEM \"file:///etc/passwd\">]>\n"
                + robot(links("a", "b") + joint("&secret;", "revolute", "a", "b", ""));
        assertUrdfCode("xml_syntax", () -> read(entity), "DOCTYPE");
    }

    @Test
    void treeStructure() {
        String base = links("a", "b", "c");
        assertUrdfCode(
                "urdf_cycle",
                () -> read(robot(links("r", "a", "b")
                        + joint("j1", "revolute", "a", "b", "")
                        + joint("j2", "revolute", "b", "a", ""))),
                "cycle",
                "link \"a\"");
        assertUrdfCode(
                "urdf_two_parents",
                () -> read(robot(base + joint("j1", "revolute", "a", "c", "") + joint("j2", "revolute", "b", "c", ""))),
                "link \"c\"",
                "\"j1\" and \"j2\"");
        assertUrdfCode(
                "urdf_missing_link",
                () -> read(robot(base + joint("j1", "revolute", "a", "d", ""))),
                "joint \"j1\"",
                "link \"d\"");
        assertUrdfCode("duplicate_name", () -> read(robot(base + links("b"))), "link \"b\" is defined twice");
        assertUrdfCode(
                "duplicate_name",
                () -> read(robot(base + joint("j", "revolute", "a", "b", "") + joint("j", "revolute", "b", "c", ""))),
                "joint \"j\" is defined twice");
        assertUrdfCode("missing_field", () -> read("<model/>"), "<robot>");
        assertUrdfCode("missing_field", () -> read(robot("<link/>")), "<link>: the name is missing");
        assertUrdfCode(
                "missing_field",
                () -> read(robot(base + "<joint name=\"j\"><parent link=\"a\"/><child link=\"b\"/></joint>")),
                "joint \"j\": the type is missing");
        assertUrdfCode(
                "missing_field",
                () -> read(robot(base + "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/></joint>")),
                "joint \"j\" <child>");
    }

    @Test
    void notInChainListsTheCandidates() {
        String tree = twoJoints("");
        String forked = robot(links("a", "b", "c", "d")
                + joint("j1", "revolute", "a", "b", "")
                + joint("j2", "revolute", "a", "c", "")
                + joint("j3", "revolute", "b", "d", ""));
        assertUrdfCode(
                "not_in_chain", () -> read(tree, "x", "c"), "base link \"x\" is not in the URDF; links: a, b, c");
        assertUrdfCode("not_in_chain", () -> read(tree, "a", "y"), "tip link \"y\"", "links: a, b, c");
        assertUrdfCode(
                "not_in_chain",
                () -> read(tree, "b", "a"),
                "not a descendant of base link \"b\"",
                "descendants of \"b\": c");
        assertUrdfCode("not_in_chain", () -> read(forked), "tree under \"a\" has 2 leaves: c, d");
        assertUrdfCode(
                "not_in_chain",
                () -> read(robot(links("a", "b", "c") + joint("j1", "revolute", "a", "b", ""))),
                "the URDF has 2 roots: a, c");
        assertEquals(2, read(forked, null, "d").dof());
        assertEquals(1, read(forked, "b", null).dof());
    }

    @Test
    void joints() {
        String base = links("a", "b");
        for (String type : List.of("floating", "planar", "ball")) {
            assertUrdfCode(
                    "unsupported_joint",
                    () -> read(robot(base + joint("j", type, "a", "b", ""))),
                    "joint \"j\": type \"" + type + "\"");
        }
        assertUrdfCode(
                "zero_axis",
                () -> read(twoJoints("").replace("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>")),
                "joint \"j1\" <axis>: the axis is zero");
        assertUrdfCode(
                "empty_chain",
                () -> read(robot(links("a", "b") + joint("j", "fixed", "a", "b", ""))),
                "no moving joint");
        assertUrdfCode("bad_limits", () -> read(twoJoints("<limit lower=\"1\" upper=\"-1\"/>")), "joint 1 (\"j2\")");
        assertEquals(
                0.0, read(twoJoints("<limit effort=\"1\"/>")).variableLimits()[1][1], "URDF's default limits are 0");
    }

    @Test
    void mimicErrors() {
        assertUrdfCode(
                "bad_mimic", () -> read(twoJoints("<mimic joint=\"j9\"/>")), "\"j2\" mimics \"j9\"", "not in the URDF");
        assertUrdfCode("bad_mimic", () -> read(twoJoints("<mimic multiplier=\"2\"/>")), "the leading joint is missing");
        assertUrdfCode("bad_mimic", () -> read(twoJoints("<mimic joint=\"j2\"/>")), "not another joint");
        String chain = robot(links("a", "b", "c", "d")
                + joint("j1", "revolute", "a", "b", "")
                + joint("j2", "revolute", "b", "c", "<mimic joint=\"j1\"/>")
                + joint("j3", "revolute", "c", "d", "<mimic joint=\"j2\"/>"));
        assertUrdfCode("bad_mimic", () -> read(chain), "itself a follower");
    }

    @Test
    void numbersInAttributes() {
        String origin = "<origin xyz=\"%s\"/>";
        assertUrdfCode(
                "wrong_type",
                () -> read(twoJoints(String.format(origin, "0 zero 1"))),
                "joint \"j2\" <origin> xyz: expected numbers, got \"0 zero 1\"");
        assertUrdfCode("wrong_type", () -> read(twoJoints(String.format(origin, "0 1d 1"))), "<origin> xyz");
        assertUrdfCode("wrong_shape", () -> read(twoJoints(String.format(origin, "0 1"))), "expected 3 numbers");
        assertUrdfCode("wrong_shape", () -> read(twoJoints(String.format(origin, ""))), "expected 3 numbers");
        assertUrdfCode("non_finite", () -> read(twoJoints(String.format(origin, "0 0 1e999"))), "finite");
        assertUrdfCode("non_finite", () -> read(twoJoints("<limit lower=\"-inf\" upper=\"1\"/>")), "<limit> lower");
        assertUrdfCode(
                "non_finite", () -> read(twoJoints("<mimic joint=\"j1\" multiplier=\"NaN\"/>")), "<mimic> multiplier");
        Robot spaced = read(twoJoints(String.format(origin, "  .5\t-1E-1 +2.  ")));
        double[] T = spaced.frames(new double[2], spaced.newWorkspace(), new double[48]);
        Fixtures.assertClose(
                new double[] {0.5, -0.1, 2}, new double[] {T[32 + 3], T[32 + 7], T[32 + 11]}, 3, 1e-15, "xyz");
    }

    @Test
    void numbersDoNotFollowTheLocale() {
        Locale before = Locale.getDefault();
        try {
            Locale.setDefault(Locale.GERMANY);
            Robot robot = read(twoJoints("<origin xyz=\"0.5 -0.25 1e-1\"/>"));
            double[] T = robot.frames(new double[2], robot.newWorkspace(), new double[48]);
            Fixtures.assertClose(
                    new double[] {0.5, -0.25, 0.1},
                    new double[] {T[32 + 3], T[32 + 7], T[32 + 11]},
                    3,
                    1e-15,
                    "xyz under de_DE");
            assertUrdfCode(
                    "wrong_type",
                    () -> read(twoJoints("<origin xyz=\"0,5 0 0\"/>")),
                    "joint \"j2\" <origin> xyz: expected numbers, got \"0,5 0 0\"");
            assertUrdfCode("wrong_type", () -> read(twoJoints("<limit lower=\"-0,5\" upper=\"1\"/>")), "<limit> lower");
        } finally {
            Locale.setDefault(before);
        }
    }

    /**
     * A chain of 20000 revolute joints whose link and joint names sort against the chain
     * order, read with its default tip: in time linear in the chain (a generous bound).
     */
    @Test
    void aLongChainWithNamesAgainstItsOrderLoadsQuickly() {
        int n = 20000;
        StringBuilder text = new StringBuilder("<robot name=\"long\">");
        for (int i = 0; i <= n; i++) {
            text.append("<link name=\"l").append(String.format("%06d", n - i)).append("\"/>");
        }
        for (int i = 0; i < n; i++) {
            text.append(joint(
                    String.format("j%06d", n - i),
                    "revolute",
                    String.format("l%06d", n - i),
                    String.format("l%06d", n - i - 1),
                    "<origin xyz=\"0.001 0 0\"/><axis xyz=\"0 0 1\"/>"));
        }
        String urdf = text.append("</robot>").toString();
        Robot robot = assertTimeoutPreemptively(Duration.ofSeconds(30), () -> read(urdf));
        assertEquals(n, robot.dof());
        assertEquals(String.format("j%06d", n), robot.chainJointInfo().get(0).name());
        assertEquals("l000000", robot.linkNames().get(n));
        double[] T = robot.fk(new double[n], robot.newWorkspace(), new double[16]);
        assertEquals(n * 0.001, T[3], 1e-9, "x at q = 0: the sum of the offsets");
    }

    private static Robot read(String text) {
        return read(text, null, null);
    }

    private static Robot read(String text, String base, String tip) {
        return ModelLoader.loadUrdf(text, base, tip, "r.urdf");
    }

    private static void assertUrdfCode(
            String code, org.junit.jupiter.api.function.Executable call, String... mentions) {
        DiffkinException e = assertThrows(DiffkinException.class, call, "expected " + code);
        assertEquals(code, e.code(), e.getMessage());
        for (String m : mentions) {
            assertTrue(e.getMessage().contains(m), "mentions " + m + ": " + e.getMessage());
        }
    }

    private static void assertModelCode(String code, String json, String... mentions) {
        assertUrdfCode(code, () -> ModelLoader.loadJson(json, "model.json"), mentions);
    }
}
