package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import java.util.Random;
import org.junit.jupiter.api.Test;

/**
 * Link names, named frames and the Jacobians of frames on links (spec/CONVENTIONS.md, section
 * 6.7): closed forms of planar arms, central differences on SE(3) of every link of the Panda
 * and the UR5 and of points and transforms on them, the relations of section 4 for every
 * frame, each link against the end effector of the chain cut there, mimic joints before and
 * after the follower, copies of robots, and every error code.
 */
class FramesTest {
    private static final Path URDFS = Fixtures.repo().resolve("spec/vectors/urdf");
    private static final double TOL = 1e-12;
    private static final double FD_STEP = 1e-6;
    private static final double FD_TOL = 1e-8;
    private static final Frame[] FRAMES = {Frame.SPACE, Frame.BODY, Frame.HYBRID};

    /**
     * world -fixed-> base -j1-> l1 -j2-> l2 -fixed-> flange -fixed-> tcp; l1 -fixed-> camera;
     * l1 -j9-> gripper -fixed-> pad (off the chain, behind a moving joint).
     */
    private static final String BRANCHED = """
            <?xml version="1.0"?>
            <robot name="branched">
              <link name="world"/><link name="base"/><link name="l1"/><link name="l2"/><link name="flange"/>
              <link name="tcp"/><link name="camera"/><link name="gripper"/><link name="pad"/>
              <joint name="mount" type="fixed"><parent link="world"/><child link="base"/>
                <origin xyz="0.1 0 0.2" rpy="0 0 0.5"/></joint>
              <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
                <origin xyz="0 0 0.3" rpy="0.2 -0.4 0.9"/><axis xyz="0 0 1"/><limit lower="-2" upper="2"/></joint>
              <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
                <origin xyz="0.4 0.1 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 1 0"/></joint>
              <joint name="flange_joint" type="fixed"><parent link="l2"/><child link="flange"/>
                <origin xyz="0 0 0.05" rpy="0 0.3 0"/></joint>
              <joint name="tcp_joint" type="fixed"><parent link="flange"/><child link="tcp"/>
                <origin xyz="0.02 0 0.1" rpy="0.1 0 0"/></joint>
              <joint name="camera_joint" type="fixed"><parent link="l1"/><child link="camera"/>
                <origin xyz="0 0.05 0.02" rpy="0 0 1.2"/></joint>
              <joint name="j9" type="prismatic"><parent link="l1"/><child link="gripper"/><axis xyz="1 0 0"/></joint>
              <joint name="pad_joint" type="fixed"><parent link="gripper"/><child link="pad"/><origin xyz="0 0 0.01"/></joint>
            </robot>
            """;

    private static Robot panda() {
        return ModelLoader.load(URDFS.resolve("panda.urdf"), "panda_link0", "panda_link8");
    }

    private static Robot ur5() {
        return ModelLoader.load(URDFS.resolve("ur5.urdf"), "base_link", "tool0");
    }

    private static Robot planar(String model) {
        return ModelLoader.load(Fixtures.repo().resolve("models/" + model + ".json"));
    }

    // ---- link names and named frames

    @Test
    void dhAndPoeRobotsNameTheirLinks() {
        Robot puma = ModelLoader.load("puma560");
        assertEquals(List.of("base", "link1", "link2", "link3", "link4", "link5", "link6"), puma.linkNames());
        assertEquals(List.of(), puma.namedFrames());
        Robot poe = Robot.fromPoe(
                new double[][] {{0, 0, 1, 0, 0, 0}}, SE3.identity(new double[16]), PoeForm.SPACE, null, null);
        assertEquals(List.of("base", "link1"), poe.linkNames());
        assertEquals(List.of(), poe.namedFrames());
    }

    @Test
    void urdfLinkNamesAreTheBaseAndTheChildrenOfMovingJoints() {
        assertEquals(
                List.of(
                        "panda_link0",
                        "panda_link1",
                        "panda_link2",
                        "panda_link3",
                        "panda_link4",
                        "panda_link5",
                        "panda_link6",
                        "panda_link7"),
                panda().linkNames());
        assertEquals(
                List.of(
                        "base_link",
                        "shoulder_link",
                        "upper_arm_link",
                        "forearm_link",
                        "wrist_1_link",
                        "wrist_2_link",
                        "wrist_3_link"),
                ur5().linkNames());
        Robot branched = ModelLoader.loadUrdf(BRANCHED, "world", "tcp", "branched.urdf");
        assertEquals(List.of("world", "l1", "l2"), branched.linkNames());
    }

    @Test
    void namedFramesHangFromTheChainThroughFixedJointsOnly() {
        Robot r = ModelLoader.loadUrdf(BRANCHED, "world", "tcp", "branched.urdf");
        List<NamedFrame> frames = r.namedFrames();
        assertEquals(
                List.of("base", "camera", "flange", "tcp"),
                frames.stream().map(NamedFrame::name).toList(),
                "gripper and pad hang behind the moving joint j9");
        assertEquals(List.of(0, 1, 2, 2), frames.stream().map(NamedFrame::link).toList());
        Fixtures.assertClose(origin(0.1, 0, 0.2, 0, 0, 0.5), frames.get(0).T_link_frame(), 4, TOL, "base");
        Fixtures.assertClose(origin(0, 0.05, 0.02, 0, 0, 1.2), frames.get(1).T_link_frame(), 4, TOL, "camera");
        double[] flange = origin(0, 0, 0.05, 0, 0.3, 0);
        Fixtures.assertClose(flange, frames.get(2).T_link_frame(), 4, TOL, "flange");
        Fixtures.assertClose(
                SE3.multiply(flange, origin(0.02, 0, 0.1, 0.1, 0, 0), new double[16]),
                frames.get(3).T_link_frame(),
                4,
                TOL,
                "tcp: the product of the fixed origins");
        assertThrows(DiffkinException.class, () -> r.frame("gripper"));
        assertEquals(new FrameOnLink(2, frames.get(3).T_link_frame()), r.frame("tcp"));
        assertEquals(FrameOnLink.of(1), r.frame("l1"));
    }

    @Test
    void linksAboveTheBaseAreNamedFramesOnIt() {
        Robot r = ModelLoader.loadUrdf(BRANCHED, "base", "tcp", "branched.urdf");
        assertEquals(List.of("base", "l1", "l2"), r.linkNames());
        List<NamedFrame> frames = r.namedFrames();
        assertEquals(
                List.of("camera", "flange", "tcp", "world"),
                frames.stream().map(NamedFrame::name).toList(),
                "world, which base hangs from, follows the links below the chain");
        assertEquals(List.of(1, 2, 2, 0), frames.stream().map(NamedFrame::link).toList());
        double[] worldInBase = SE3.inverse(origin(0.1, 0, 0.2, 0, 0, 0.5), new double[16]);
        Fixtures.assertClose(worldInBase, r.frame("world").T_link_frame(), 4, TOL, "world: the mount inverted");
        double[] q = {0.4, -0.9};
        Workspace ws = r.newWorkspace();
        for (Frame frame : FRAMES) {
            double[] J = new double[6 * r.dof()];
            double[] T = new double[16];
            r.jacobians(q, frame, Order.WV, List.of(r.frame("world")), ws, J, T);
            Fixtures.assertClose(worldInBase, T, 4, TOL, "world's pose");
            assertTrue(Arrays.stream(J).allMatch(x -> x == 0.0), frame + ": world is rigid with the base");
        }
    }

    @Test
    void pandaAndUr5NamedFrames() {
        Robot panda = panda();
        assertEquals(
                List.of("panda_link8", "panda_hand", "panda_hand_tcp"),
                panda.namedFrames().stream().map(NamedFrame::name).toList(),
                "the fingers move");
        double[] link8 = origin(0, 0, 0.107, 0, 0, 0);
        double[] hand = SE3.multiply(link8, origin(0, 0, 0, 0, 0, -Math.PI / 4), new double[16]);
        Fixtures.assertClose(hand, panda.frame("panda_hand").T_link_frame(), 4, TOL, "panda_hand");
        assertEquals(7, panda.frame("panda_hand_tcp").link());
        Fixtures.assertClose(
                SE3.multiply(hand, origin(0, 0, 0.1034, 0, 0, 0), new double[16]),
                panda.frame("panda_hand_tcp").T_link_frame(),
                4,
                TOL,
                "panda_hand_tcp");
        Robot ur5 = ur5();
        assertEquals(
                List.of("base", "ee_link", "tool0", "world"),
                ur5.namedFrames().stream().map(NamedFrame::name).toList(),
                "base_link hangs from world");
        assertEquals(
                List.of(0, 6, 6, 0),
                ur5.namedFrames().stream().map(NamedFrame::link).toList());
        // A chain that runs through fixed joints: the fixed links on it are named frames too.
        Robot toHand = ModelLoader.load(URDFS.resolve("panda.urdf"), "panda_link0", "panda_hand");
        assertEquals(panda.linkNames(), toHand.linkNames());
        assertEquals(panda.namedFrames(), toHand.namedFrames());
    }

    @Test
    void theEndEffectorOfAUrdfChainIsItsTipFrame() {
        Robot ur5 = ur5();
        double[] q = {0.3, -1.1, 0.8, 0.2, -0.5, 1.4};
        Workspace ws = ur5.newWorkspace();
        double[] T = new double[16];
        double[] J = new double[36];
        ur5.jacobians(q, Frame.BODY, Order.WV, List.of(ur5.frame("tool0")), ws, J, T);
        Fixtures.assertClose(ur5.fk(q, ws, new double[16]), T, 4, TOL, "T of tool0");
        Fixtures.assertClose(ur5.jacobian(q, Frame.BODY, ws, new double[36]), J, 6, TOL, "J_body of tool0");
    }

    @Test
    void linkNamesAndNamedFramesSurviveCopies() {
        Robot panda = panda();
        double[] base = origin(0.3, -0.2, 0.1, 0.2, 0.1, -0.4);
        double[] tool = origin(0, 0, 0.2, 0, 0, 0.3);
        List<JointInfo> info = new ArrayList<>(panda.chainJointInfo());
        info.set(3, new JointInfo("elbow", -3, 0, null));
        List<Robot> copies = List.of(panda.withName("p"), panda.withBaseTool(null, tool), panda.withJointInfo(info));
        for (Robot copy : copies) {
            assertEquals(panda.linkNames(), copy.linkNames());
            assertEquals(
                    panda.namedFrames().stream().map(NamedFrame::name).toList(),
                    copy.namedFrames().stream().map(NamedFrame::name).toList());
        }
        assertEquals(panda.namedFrames(), copies.get(2).namedFrames(), "withJointInfo keeps the transforms");
        double[] q = {0.1, -0.7, 0.4, -2.0, 0.3, 1.6, -0.5};
        // toPoe's link frames are joint frames: the default names, no named frames.
        for (PoeForm form : PoeForm.values()) {
            Robot poe = panda.toPoe(form);
            assertEquals(
                    List.of("base", "link1", "link2", "link3", "link4", "link5", "link6", "link7"), poe.linkNames());
            assertEquals(List.of(), poe.namedFrames());
        }
        Robot moved = panda.withBaseTool(base, null);
        double[][] a = evaluate(panda, q, Frame.SPACE, Order.WV, List.of(panda.frame("panda_hand")));
        double[][] b = evaluate(moved, q, Frame.SPACE, Order.WV, List.of(moved.frame("panda_hand")));
        Fixtures.assertClose(SE3.multiply(base, a[1], new double[16]), b[1], 4, TOL, "frames move with the base");
    }

    // ---- closed forms

    @Test
    void planar2rLinkFramesByHand() {
        Robot r = planar("planar2r");
        double a1 = 1.0, a2 = 0.8, q1 = 0.5, q2 = -0.3;
        double c1 = Math.cos(q1), s1 = Math.sin(q1), c12 = Math.cos(q1 + q2), s12 = Math.sin(q1 + q2);
        double x1 = a1 * c1, y1 = a1 * s1, x2 = x1 + a2 * c12, y2 = y1 + a2 * s12;
        double[][] got = evaluate(r, new double[] {q1, q2}, Frame.HYBRID, Order.WV, r.linkFrames());
        // Rows w_x, w_y, w_z, v_x, v_y, v_z; columns joint 1, joint 2.
        double[] link1 = {0, 0, 0, 0, 1, 0, -y1, 0, x1, 0, 0, 0};
        double[] link2 = {0, 0, 0, 0, 1, 1, -y2, -(y2 - y1), x2, x2 - x1, 0, 0};
        Fixtures.assertClose(link1, Arrays.copyOfRange(got[0], 0, 12), 2, TOL, "link 1 J_hybrid");
        Fixtures.assertClose(link2, Arrays.copyOfRange(got[0], 12, 24), 2, TOL, "link 2 J_hybrid");
        double[] T1 = {c1, -s1, 0, x1, s1, c1, 0, y1, 0, 0, 1, 0, 0, 0, 0, 1};
        Fixtures.assertClose(T1, Arrays.copyOfRange(got[1], 0, 16), 4, TOL, "link 1 pose");
        // The space Jacobian of any frame on link 2: joint 1 at the origin, joint 2 through (x1, y1).
        double[][] space = evaluate(r, new double[] {q1, q2}, Frame.SPACE, Order.WV, r.linkFrames());
        double[] link2Space = {0, 0, 0, 0, 1, 1, 0, y1, 0, -x1, 0, 0};
        Fixtures.assertClose(link2Space, Arrays.copyOfRange(space[0], 12, 24), 2, TOL, "link 2 J_space");
    }

    @Test
    void planar3rPointsOnLinksOneAndTwoByHand() {
        Robot r = planar("planar3r");
        double a1 = 1.0, a2 = 0.8, q1 = 0.7, q2 = 0.4, q3 = -1.1;
        double[] q = {q1, q2, q3};
        double c1 = Math.cos(q1), s1 = Math.sin(q1), c12 = Math.cos(q1 + q2), s12 = Math.sin(q1 + q2);
        // Points in the link frames of standard DH: frame 1 at the end of link 1, x along it.
        double px = -0.4, py = 0.2, pz = 0.3, ux = -0.5, uy = -0.1, uz = 0;
        double X1 = a1 * c1 + px * c1 - py * s1, Y1 = a1 * s1 + px * s1 + py * c1;
        double ex = a1 * c1 + a2 * c12, ey = a1 * s1 + a2 * s12;
        double X2 = ex + ux * c12 - uy * s12, Y2 = ey + ux * s12 + uy * c12;
        List<FrameOnLink> points =
                List.of(r.point(1, new double[] {px, py, pz}), r.point("link2", new double[] {ux, uy, uz}));
        double[][] hybrid = evaluate(r, q, Frame.HYBRID, Order.WV, points);
        double[] onLink1 = {0, 0, 0, 0, 0, 0, 1, 0, 0, -Y1, 0, 0, X1, 0, 0, 0, 0, 0};
        double[] onLink2 = {0, 0, 0, 0, 0, 0, 1, 1, 0, -Y2, -(Y2 - a1 * s1), 0, X2, X2 - a1 * c1, 0, 0, 0, 0};
        Fixtures.assertClose(onLink1, Arrays.copyOfRange(hybrid[0], 0, 18), 3, TOL, "point on link 1");
        Fixtures.assertClose(onLink2, Arrays.copyOfRange(hybrid[0], 18, 36), 3, TOL, "point on link 2");
        Fixtures.assertClose(
                new double[] {X1, Y1, pz},
                new double[] {hybrid[1][3], hybrid[1][7], hybrid[1][11]},
                3,
                TOL,
                "where the point on link 1 is");
        // Body: the point frame keeps its link's axes, rotated by q1 (link 1) about z.
        double[][] body = evaluate(r, q, Frame.BODY, Order.WV, points);
        double[] bodyOnLink1 = {0, 0, 0, 0, 0, 0, 1, 0, 0, c1 * -Y1 + s1 * X1, 0, 0, -s1 * -Y1 + c1 * X1, 0, 0, 0, 0, 0
        };
        Fixtures.assertClose(bodyOnLink1, Arrays.copyOfRange(body[0], 0, 18), 3, TOL, "body J of the point on link 1");
    }

    @Test
    void theBaseHasAZeroJacobian() {
        Robot puma = ModelLoader.load("puma560").withBaseTool(origin(0.1, 0.2, 0.3, 0.4, 0.5, 0.6), null);
        double[] X = origin(0.5, 0, 0, 0, 0.2, 0);
        for (Frame frame : FRAMES) {
            double[][] got = evaluate(
                    puma,
                    new double[] {0.1, 0.2, 0.3, 0.4, 0.5, 0.6},
                    frame,
                    Order.WV,
                    List.of(puma.frame(0, X), puma.frame("base")));
            Fixtures.assertClose(new double[72], got[0], 6, 0, "base " + frame);
            Fixtures.assertClose(
                    SE3.multiply(puma.base(), X, new double[16]), Arrays.copyOfRange(got[1], 0, 16), 4, TOL, "pose");
        }
    }

    // ---- finite differences on SE(3)

    @Test
    void everyLinkOfThePandaAndTheUr5IsTheFiniteDifferenceOfItsPose() {
        Random random = new Random(19);
        for (Robot robot : List.of(panda(), ur5(), ModelLoader.load("panda"), ModelLoader.load("ur5"))) {
            for (int trial = 0; trial < 3; trial++) {
                double[] q = randomQ(random, robot.dof());
                List<FrameOnLink> frames = new ArrayList<>(robot.linkFrames());
                for (int k = 0; k <= robot.chainSize(); k++) {
                    frames.add(robot.point(k, new double[] {
                        random.nextGaussian() * 0.2, random.nextGaussian() * 0.2, random.nextGaussian() * 0.2
                    }));
                    frames.add(robot.frame(k, randomTransform(random)));
                }
                robot.namedFrames().forEach(f -> frames.add(f.frame()));
                assertFiniteDifferences(robot, q, frames, robot.name() + " trial " + trial);
            }
        }
    }

    /** J qdot against central differences of {@code frames(q)[k] X} on SE(3), column by column. */
    private static void assertFiniteDifferences(Robot robot, double[] q, List<FrameOnLink> frames, String what) {
        int n = robot.dof(), count = frames.size();
        double[][][] fd = new double[3][count][6 * n];
        for (int i = 0; i < n; i++) {
            double[] plus = q.clone(), minus = q.clone();
            plus[i] += FD_STEP;
            minus[i] -= FD_STEP;
            for (int f = 0; f < count; f++) {
                double[] Tp = pose(robot, plus, frames.get(f)), Tm = pose(robot, minus, frames.get(f));
                double[] Tm_inv = SE3.inverse(Tm, new double[16]);
                double[] Vs = SE3.log(SE3.multiply(Tp, Tm_inv, new double[16]), new double[6]);
                double[] Vb = SE3.log(SE3.multiply(Tm_inv, Tp, new double[16]), new double[6]);
                double[] Vh = {Vs[0], Vs[1], Vs[2], Tp[3] - Tm[3], Tp[7] - Tm[7], Tp[11] - Tm[11]};
                double[][] V = {Vs, Vb, Vh};
                for (int kind = 0; kind < 3; kind++) {
                    for (int row = 0; row < 6; row++) {
                        fd[kind][f][n * row + i] = V[kind][row] / (2 * FD_STEP);
                    }
                }
            }
        }
        for (int kind = 0; kind < 3; kind++) {
            double[][] got = evaluate(robot, q, FRAMES[kind], Order.WV, frames);
            for (int f = 0; f < count; f++) {
                FrameOnLink frame = frames.get(f);
                String name = what + " frame " + f + " on link " + frame.link() + " " + FRAMES[kind];
                Fixtures.assertClose(
                        fd[kind][f], Arrays.copyOfRange(got[0], 6 * n * f, 6 * n * (f + 1)), n, FD_TOL, name);
                Fixtures.assertClose(
                        pose(robot, q, frame), Arrays.copyOfRange(got[1], 16 * f, 16 * f + 16), 4, TOL, name + " pose");
            }
        }
    }

    // ---- the relations of section 4 and the order

    @Test
    void theRelationsOfSectionFourHoldForEveryFrame() {
        Random random = new Random(4);
        for (Robot robot : List.of(panda(), ur5(), ModelLoader.load("stanford"), ModelLoader.load("puma560"))) {
            int n = robot.dof();
            double[] q = randomQ(random, n);
            List<FrameOnLink> frames = new ArrayList<>(robot.linkFrames());
            frames.add(robot.frame(robot.chainSize(), randomTransform(random)));
            frames.add(robot.point(2, new double[] {0.1, -0.3, 0.2}));
            double[][] space = evaluate(robot, q, Frame.SPACE, Order.WV, frames);
            double[][] body = evaluate(robot, q, Frame.BODY, Order.WV, frames);
            double[][] hybrid = evaluate(robot, q, Frame.HYBRID, Order.WV, frames);
            for (int f = 0; f < frames.size(); f++) {
                double[] T = Arrays.copyOfRange(space[1], 16 * f, 16 * f + 16);
                double[] Js = Arrays.copyOfRange(space[0], 6 * n * f, 6 * n * (f + 1));
                double[] Jb = Arrays.copyOfRange(body[0], 6 * n * f, 6 * n * (f + 1));
                double[] Jh = Arrays.copyOfRange(hybrid[0], 6 * n * f, 6 * n * (f + 1));
                String what = robot.name() + " frame " + f;
                double[] Ad = SE3.adjoint(SE3.inverse(T, new double[16]), new double[36]);
                Fixtures.assertClose(Fixtures.matmul(Ad, Js, 6, 6, n), Jb, n, 1e-12, what + ": Jb = Ad(T^-1) Js");
                Fixtures.assertClose(
                        Fixtures.matmul(Fixtures.pointShift(T), Js, 6, 6, n),
                        Jh,
                        n,
                        1e-12,
                        what + ": Jh = [[I, 0], [-[p], I]] Js");
                Fixtures.assertClose(
                        Fixtures.matmul(Fixtures.blockDiagonalRotation(T), Jb, 6, 6, n),
                        Jh,
                        n,
                        1e-12,
                        what + ": Jh = blkdiag(R, R) Jb");
                Fixtures.assertClose(Arrays.copyOfRange(body[1], 16 * f, 16 * f + 16), T, 4, 0, what + ": one pose");
            }
            for (Frame frame : FRAMES) {
                double[][] wv = evaluate(robot, q, frame, Order.WV, frames),
                        vw = evaluate(robot, q, frame, Order.VW, frames);
                for (int f = 0; f < frames.size(); f++) {
                    Fixtures.assertClose(
                            Fixtures.swapHalves(Arrays.copyOfRange(wv[0], 6 * n * f, 6 * n * (f + 1)), n),
                            Arrays.copyOfRange(vw[0], 6 * n * f, 6 * n * (f + 1)),
                            n,
                            0,
                            frame + " vw");
                }
            }
        }
    }

    @Test
    void fkJacobianIsFkAndJacobianAtOnce() {
        Robot robot = ModelLoader.load("iiwa14");
        double[] q = {0.3, -0.2, 0.9, 1.1, -0.6, 0.4, 0.8};
        Workspace ws = robot.newWorkspace();
        for (Frame frame : FRAMES) {
            for (Order order : Order.values()) {
                double[] T = new double[16], J = new double[42];
                assertTrue(J == robot.fkJacobian(q, frame, order, ws, T, J));
                Fixtures.assertClose(robot.fk(q, ws, new double[16]), T, 4, 0, "T");
                Fixtures.assertClose(
                        robot.jacobian(q, frame, order, ws, new double[42]), J, 7, 0, "J " + frame + " " + order);
            }
        }
    }

    // ---- each link against the end effector of the chain cut there

    @Test
    void linkKIsTheEndEffectorOfTheChainCutAtK() throws Exception {
        Random random = new Random(6);
        // DH: the first k rows of the table, same base, no tool.
        List<DHJoint> rows = List.of(
                new DHJoint(JointType.REVOLUTE, 0.1, 0.4, 0.3, 0.2),
                new DHJoint(JointType.PRISMATIC, -0.2, -1.1, 0.5, 0.7),
                new DHJoint(JointType.REVOLUTE, 0.6, 1.5707963267948966, 0, 0),
                new DHJoint(JointType.REVOLUTE, 0, -0.9, 0.2, -0.3),
                new DHJoint(JointType.REVOLUTE, 0.3, 0, 0.1, 1.0));
        double[] base = randomTransform(random), tool = randomTransform(random);
        for (DHConvention convention : DHConvention.values()) {
            Robot full = Robot.fromDh(rows, convention, base, tool);
            for (int k = 1; k <= rows.size(); k++) {
                Robot cut = Robot.fromDh(rows.subList(0, k), convention, base, null);
                assertCut(full, full.frame(k), cut, randomQ(random, full.dof()), convention + " link " + k);
            }
            // PoE: the first k screws, with M the home pose of link k's frame (a joint frame).
            Robot poe = full.toPoe(PoeForm.SPACE);
            double[][] screws = poe.screws(PoeForm.SPACE);
            double[] home = poe.frames(new double[poe.dof()], poe.newWorkspace(), new double[16 * (rows.size() + 1)]);
            double[] base_inv = SE3.inverse(base, new double[16]);
            for (int k = 1; k <= rows.size(); k++) {
                double[] M = SE3.multiply(base_inv, Arrays.copyOfRange(home, 16 * k, 16 * k + 16), new double[16]);
                Robot cut = Robot.fromPoe(Arrays.copyOf(screws, k), M, PoeForm.SPACE, base, null);
                assertCut(poe, poe.frame(k), cut, randomQ(random, full.dof()), convention + " as PoE, link " + k);
            }
        }
        // URDF: the chain from the same base to link k's name, and to each named frame's.
        String panda = Files.readString(URDFS.resolve("panda.urdf")), ur5 = Files.readString(URDFS.resolve("ur5.urdf"));
        for (String[] urdf : new String[][] {
            {panda, "panda_link0", "panda_link8"}, {ur5, "base_link", "tool0"}, {BRANCHED, "world", "tcp"}
        }) {
            Robot full = ModelLoader.loadUrdf(urdf[0], urdf[1], urdf[2], "full.urdf");
            List<String> tips = new ArrayList<>(full.linkNames().subList(1, full.chainSize() + 1));
            full.namedFrames().stream().filter(f -> f.link() > 0).forEach(f -> tips.add(f.name()));
            for (String tip : tips) {
                Robot cut = ModelLoader.loadUrdf(urdf[0], urdf[1], tip, "cut.urdf");
                assertCut(full, full.frame(tip), cut, randomQ(random, full.dof()), full.name() + " " + tip);
            }
        }
    }

    /** The frame's Jacobians and pose are the cut robot's end effector's, its further columns zero. */
    private static void assertCut(Robot full, FrameOnLink frame, Robot cut, double[] q, String what) {
        int n = full.dof(), m = cut.dof();
        double[] qCut = Arrays.copyOf(q, m);
        Workspace ws = full.newWorkspace();
        for (Frame kind : FRAMES) {
            double[][] got = evaluate(full, q, kind, Order.WV, List.of(frame));
            double[] expected = new double[6 * n];
            double[] J = cut.jacobian(qCut, kind, ws, new double[6 * m]);
            for (int row = 0; row < 6; row++) {
                System.arraycopy(J, m * row, expected, n * row, m);
            }
            Fixtures.assertClose(expected, got[0], n, 1e-12, what + " " + kind);
            Fixtures.assertClose(cut.fk(qCut, ws, new double[16]), got[1], 4, 1e-12, what + " pose");
        }
    }

    // ---- mimic joints

    @Test
    void aFollowerCountsOnlyForFramesAfterIt() throws Exception {
        String text = Files.readString(URDFS.resolve("mimic_arm.urdf"));
        Robot mimic = ModelLoader.loadUrdf(text, "base_link", "tool0", "mimic_arm.urdf");
        String freeText = text.replace("<mimic joint=\"j2\" multiplier=\"-1.5\" offset=\"0.2\"/>", "");
        assertTrue(!freeText.equals(text));
        assertEquals(List.of("base_link", "link1", "link2", "link3", "link4"), mimic.linkNames());
        assertEquals(3, mimic.dof());
        double[] q = {0.4, -0.7, 0.3};
        double[] expanded = {0.4, -0.7, -1.5 * -0.7 + 0.2, 0.3};
        Random random = new Random(3);
        // Frames before the follower (links 1, 2), at it (link 3) and after it (link 4, tool0).
        List<FrameOnLink> frames = new ArrayList<>(mimic.linkFrames());
        frames.add(mimic.point("link2", new double[] {0.1, 0.2, -0.1}));
        frames.add(mimic.frame("link3", randomTransform(random)));
        frames.add(mimic.frame("tool0"));
        assertFiniteDifferences(mimic, q, frames, "mimic_arm");
        // Against the closed form: the free arm's columns, the follower's times -1.5 on j2's,
        // from the chains cut at each link.
        String[] tips = {"link1", "link2", "link3", "link4", "link2", "link3", "tool0"};
        for (int f = 0; f < frames.size(); f++) {
            Robot cut = ModelLoader.loadUrdf(freeText, "base_link", tips[f], "free.urdf");
            FrameOnLink on = frames.get(f);
            double[] X = on.T_link_frame();
            if (f == 4 || f == 5) {
                cut = cut.withBaseTool(null, X);
            }
            int m = cut.dof();
            for (Frame kind : FRAMES) {
                double[] free = cut.jacobian(Arrays.copyOf(expanded, m), kind, cut.newWorkspace(), new double[6 * m]);
                double[] expected = new double[18];
                for (int row = 0; row < 6; row++) {
                    for (int c = 0; c < m; c++) {
                        int column = c == 0 ? 0 : c == 1 || c == 2 ? 1 : 2;
                        expected[3 * row + column] += (c == 2 ? -1.5 : 1) * free[m * row + c];
                    }
                }
                double[][] got = evaluate(mimic, q, kind, Order.WV, List.of(on));
                Fixtures.assertClose(expected, got[0], 3, 1e-12, "mimic frame " + f + " (" + tips[f] + ") " + kind);
            }
        }
    }

    // ---- errors

    @Test
    void everyErrorCode() {
        Robot panda = panda();
        double[] I = SE3.identity(new double[16]);
        assertCode(
                "not_in_chain",
                () -> panda.frame("panda_leftfinger"),
                "frame \"panda_leftfinger\"",
                "panda_link0",
                "panda_hand_tcp");
        assertCode("not_in_chain", () -> panda.point("nope", new double[3]), "\"nope\"");
        assertCode("not_in_chain", () -> panda.frame("nope", I), "\"nope\"");
        assertCode("out_of_range", () -> panda.frame(8), "link", "0..7", "got 8");
        assertCode("out_of_range", () -> panda.frame(-1), "link", "got -1");
        assertCode("out_of_range", () -> panda.point(9, new double[3]), "got 9");
        assertCode("out_of_range", () -> panda.frame(8, I), "got 8");
        assertCode("out_of_range", () -> FrameOnLink.of(-2), "link", "got -2");
        assertCode(
                "out_of_range",
                () -> panda.jacobians(
                        new double[7],
                        Frame.SPACE,
                        Order.WV,
                        List.of(FrameOnLink.of(8)),
                        panda.newWorkspace(),
                        new double[42],
                        null),
                "frames[0].link",
                "0..7",
                "got 8");
        assertCode("wrong_shape", () -> panda.point(1, new double[2]), "point", "3 numbers", "got 2");
        assertCode("wrong_shape", () -> panda.point("panda_hand", null), "point", "got null");
        assertCode("wrong_shape", () -> panda.frame(1, new double[9]), "X", "4x4", "got 9");
        assertCode("wrong_shape", () -> panda.frame("panda_hand", new double[12]), "X", "got 12");
        assertCode("wrong_shape", () -> new FrameOnLink(1, null), "T_link_frame", "got null");
        assertCode(
                "wrong_shape",
                () -> panda.jacobians(
                        new double[7],
                        Frame.SPACE,
                        Order.WV,
                        panda.linkFrames(),
                        panda.newWorkspace(),
                        new double[42],
                        null),
                "jacobians outJ",
                "double[294]",
                "got double[42]");
        assertCode(
                "wrong_shape",
                () -> panda.jacobians(
                        new double[7],
                        Frame.SPACE,
                        Order.WV,
                        panda.linkFrames(),
                        panda.newWorkspace(),
                        new double[294],
                        new double[16]),
                "jacobians outT",
                "double[112]");
        assertCode(
                "wrong_shape",
                () -> panda.jacobians(
                        new double[7], Frame.SPACE, Order.WV, null, panda.newWorkspace(), new double[0], null),
                "frames",
                "got null");
        assertCode(
                "wrong_shape",
                () -> panda.jacobians(
                        new double[7],
                        Frame.SPACE,
                        Order.WV,
                        panda.linkFrames(),
                        new Workspace(3),
                        new double[294],
                        null),
                "workspace");
        assertCode(
                "wrong_shape",
                () -> panda.fkJacobian(
                        new double[7], Frame.SPACE, Order.WV, panda.newWorkspace(), new double[12], new double[42]),
                "fkJacobian outT");
        assertCode("non_finite", () -> panda.point(1, new double[] {0, Double.NaN, 0}), "point[1]", "NaN");
        double[] infinite = I.clone();
        infinite[7] = Double.POSITIVE_INFINITY;
        assertCode("non_finite", () -> panda.frame(1, infinite), "X", "Infinity");
        double[] scaled = I.clone();
        scaled[0] = 2;
        assertCode("not_rigid", () -> panda.frame(1, scaled), "X", "rigid");
        assertCode("not_rigid", () -> panda.frame("panda_hand", scaled), "X", "rigid");
        double[] mirrored = I.clone();
        mirrored[10] = -1;
        assertCode("not_rigid", () -> new FrameOnLink(2, mirrored), "T_link_frame", "det R");
        List<FrameOnLink> withNull = new ArrayList<>(panda.linkFrames());
        withNull.set(3, null);
        assertCode(
                "wrong_type",
                () -> panda.jacobians(
                        new double[7], Frame.SPACE, Order.WV, withNull, panda.newWorkspace(), new double[294], null),
                "frames[3]",
                "got null");
        assertCode(
                "unknown_frame",
                () -> panda.jacobians(new double[7], null, Order.WV, panda.newWorkspace(), new double[294], null),
                "frame");
        assertCode(
                "unknown_order",
                () -> panda.jacobians(new double[7], Frame.BODY, null, panda.newWorkspace(), new double[294], null),
                "order");
        assertCode(
                "q_shape",
                () -> panda.jacobians(new double[6], Frame.BODY, Order.WV, panda.newWorkspace(), new double[294], null),
                "q");
        assertCode(
                "non_finite",
                () -> panda.jacobians(
                        new double[] {0, 0, Double.NaN, 0, 0, 0, 0},
                        Frame.BODY,
                        Order.WV,
                        panda.newWorkspace(),
                        new double[294],
                        null),
                "q[2]");
    }

    // ---- shared helpers

    /** The Jacobians ({@code [0]}) and poses ({@code [1]}) of {@code frames}. */
    static double[][] evaluate(Robot robot, double[] q, Frame frame, Order order, List<FrameOnLink> frames) {
        double[] J = new double[frames.size() * 6 * robot.dof()], T = new double[frames.size() * 16];
        assertTrue(J == robot.jacobians(q, frame, order, frames, robot.newWorkspace(), J, T), "returns outJ");
        return new double[][] {J, T};
    }

    /** {@code frames(q)[k] T_link_frame}, from the link frames. */
    static double[] pose(Robot robot, double[] q, FrameOnLink frame) {
        double[] frames = robot.frames(q, robot.newWorkspace(), new double[16 * (robot.chainSize() + 1)]);
        int k = frame.link();
        return SE3.multiply(Arrays.copyOfRange(frames, 16 * k, 16 * k + 16), frame.T_link_frame(), new double[16]);
    }

    /** {@code Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)}, each factor an exponential. */
    private static double[] origin(double x, double y, double z, double roll, double pitch, double yaw) {
        double[] T = SE3.exp(new double[] {0, 0, 0, x, y, z}, new double[16]);
        for (double[] V : new double[][] {{0, 0, yaw, 0, 0, 0}, {0, pitch, 0, 0, 0, 0}, {roll, 0, 0, 0, 0, 0}}) {
            T = SE3.multiply(T, SE3.exp(V, new double[16]), new double[16]);
        }
        return T;
    }

    private static double[] randomQ(Random random, int n) {
        double[] q = new double[n];
        for (int i = 0; i < n; i++) {
            q[i] = (random.nextDouble() * 2 - 1) * 2.5;
        }
        return q;
    }

    private static double[] randomTransform(Random random) {
        double[] V = new double[6];
        for (int i = 0; i < 6; i++) {
            V[i] = random.nextGaussian() * 0.6;
        }
        return SE3.exp(V, new double[16]);
    }

    static void assertCode(String code, org.junit.jupiter.api.function.Executable call, String... mentions) {
        DiffkinException e = assertThrows(DiffkinException.class, call, "expected " + code);
        assertEquals(code, e.code(), e.getMessage());
        for (String mention : mentions) {
            assertTrue(e.getMessage().contains(mention), "the message names " + mention + ": " + e.getMessage());
        }
    }
}
