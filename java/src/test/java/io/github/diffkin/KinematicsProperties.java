package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;

import java.util.List;
import net.jqwik.api.Arbitraries;
import net.jqwik.api.Arbitrary;
import net.jqwik.api.Combinators;
import net.jqwik.api.ForAll;
import net.jqwik.api.Property;
import net.jqwik.api.Provide;

/**
 * Properties of random chains (spec/CONVENTIONS.md, section 4 and 6): the frame relations,
 * DH against its PoE description, and {@code J qdot} against a central finite difference of
 * FK on SE(3).
 */
class KinematicsProperties {
    private static final double TOL = 1e-9;
    private static final double FD_STEP = 1e-5;
    private static final double FD_TOL = 1e-6;

    /** The arguments of a {@link Robot#fromPoe} call. */
    record PoeModel(double[][] screws, double[] M, PoeForm form, double[] base, double[] tool) {
        Robot robot() {
            return Robot.fromPoe(screws, M, form, base, tool);
        }
    }

    /** A robot with a configuration and a joint velocity, and the description it came from. */
    record Sample(Robot robot, double[] q, double[] qdot, DHConvention convention, List<DHJoint> joints, PoeModel poe) {
        int n() {
            return robot.dof();
        }

        double[] J(Frame frame) {
            return robot.jacobian(q, frame, Order.WV, robot.newWorkspace(), new double[6 * n()]);
        }

        double[] T() {
            return robot.fk(q, robot.newWorkspace(), new double[16]);
        }
    }

    @Provide
    Arbitrary<Sample> dhRobots() {
        Arbitrary<DHJoint> joint = Combinators.combine(
                        Arbitraries.of(JointType.REVOLUTE, JointType.PRISMATIC).withoutEdgeCases(),
                        length(),
                        angle(),
                        length(),
                        angle())
                .as(DHJoint::new);
        return joint.list()
                .ofMinSize(1)
                .ofMaxSize(7)
                .flatMap(joints -> Combinators.combine(
                                Arbitraries.of(DHConvention.class),
                                transform(),
                                transform(),
                                joints(joints.size()),
                                joints(joints.size()))
                        .as((convention, base, tool, q, qdot) -> new Sample(
                                Robot.fromDh(joints, convention, base, tool), q, qdot, convention, joints, null)));
    }

    @Provide
    Arbitrary<Sample> poeRobots() {
        Arbitrary<double[]> screw = Combinators.combine(
                        Arbitraries.of(JointType.class), unitVector(), point(), real(-0.5, 0.5))
                .as(KinematicsProperties::screw);
        return screw.list()
                .ofMinSize(1)
                .ofMaxSize(7)
                .flatMap(screws -> Combinators.combine(
                                Arbitraries.of(PoeForm.class),
                                transform(),
                                transform(),
                                transform(),
                                joints(screws.size()),
                                joints(screws.size()))
                        .as((form, M, base, tool, q, qdot) -> {
                            PoeModel poe = new PoeModel(screws.toArray(new double[0][]), M, form, base, tool);
                            return new Sample(poe.robot(), q, qdot, null, null, poe);
                        }));
    }

    @Provide
    Arbitrary<Sample> anyRobots() {
        return Arbitraries.oneOf(dhRobots(), poeRobots());
    }

    @Property
    void bodyIsAdjointOfInverseTimesSpace(@ForAll("anyRobots") Sample s) {
        double[] Ad = SE3.adjoint(SE3.inverse(s.T(), new double[16]), new double[36]);
        Fixtures.assertClose(
                Fixtures.matmul(Ad, s.J(Frame.SPACE), 6, 6, s.n()), s.J(Frame.BODY), s.n(), TOL, "Jb = Ad(T^-1) Js");
    }

    @Property
    void hybridIsSpaceShiftedToTheEndEffector(@ForAll("anyRobots") Sample s) {
        Fixtures.assertClose(
                Fixtures.matmul(Fixtures.pointShift(s.T()), s.J(Frame.SPACE), 6, 6, s.n()),
                s.J(Frame.HYBRID),
                s.n(),
                TOL,
                "Jh = [[I, 0], [-[p], I]] Js");
    }

    @Property
    void hybridIsBodyRotatedToWorldAxes(@ForAll("anyRobots") Sample s) {
        Fixtures.assertClose(
                Fixtures.matmul(Fixtures.blockDiagonalRotation(s.T()), s.J(Frame.BODY), 6, 6, s.n()),
                s.J(Frame.HYBRID),
                s.n(),
                TOL,
                "Jh = blkdiag(R, R) Jb");
    }

    @Property
    void orderVwSwapsTheHalves(@ForAll("anyRobots") Sample s) {
        for (Frame frame : Frame.values()) {
            double[] vw = s.robot().jacobian(s.q(), frame, Order.VW, s.robot().newWorkspace(), new double[6 * s.n()]);
            Fixtures.assertClose(Fixtures.swapHalves(s.J(frame), s.n()), vw, s.n(), 0, frame + " vw");
        }
    }

    @Property
    void dhEqualsItsPoeDescriptions(@ForAll("dhRobots") Sample s) {
        for (PoeForm form : PoeForm.values()) {
            assertSameKinematics(s.robot(), s.robot().toPoe(form), s.q(), TOL);
        }
    }

    @Property
    void poeSurvivesARoundTripThroughTheOtherForm(@ForAll("poeRobots") Sample s) {
        for (PoeForm form : PoeForm.values()) {
            Robot again = Robot.fromPoe(
                    s.robot().screws(form),
                    s.robot().home(),
                    form,
                    s.robot().base(),
                    s.robot().tool());
            assertSameKinematics(s.robot(), again, s.q(), TOL);
        }
    }

    @Property
    void spaceJacobianIsTheFiniteDifferenceOfFk(@ForAll("anyRobots") Sample s) {
        double[][] T = displaced(s);
        double[] T_minus_inv = SE3.inverse(T[1], new double[16]);
        double[] V_s = SE3.log(SE3.multiply(T[0], T_minus_inv, new double[16]), new double[6]);
        double[] expected = Fixtures.matmul(s.J(Frame.SPACE), s.qdot(), 6, s.n(), 1);
        Fixtures.assertClose(
                expected,
                scale(V_s, 1 / (2 * FD_STEP)),
                1,
                FD_TOL,
                "log(T(q + h qdot) T(q - h qdot)^-1) / 2h = Js qdot");
    }

    @Property
    void bodyJacobianIsTheFiniteDifferenceOfFk(@ForAll("anyRobots") Sample s) {
        double[][] T = displaced(s);
        double[] T_minus_inv = SE3.inverse(T[1], new double[16]);
        double[] V_b = SE3.log(SE3.multiply(T_minus_inv, T[0], new double[16]), new double[6]);
        double[] expected = Fixtures.matmul(s.J(Frame.BODY), s.qdot(), 6, s.n(), 1);
        Fixtures.assertClose(
                expected,
                scale(V_b, 1 / (2 * FD_STEP)),
                1,
                FD_TOL,
                "log(T(q - h qdot)^-1 T(q + h qdot)) / 2h = Jb qdot");
    }

    @Property
    void dhFramesAreTheProductsOfTheLinkTransforms(@ForAll("dhRobots") Sample s) {
        int n = s.n();
        double[] frames = s.robot().frames(s.q(), s.robot().newWorkspace(), new double[16 * (n + 1)]);
        double[] expected = s.robot().base();
        Fixtures.assertClose(expected, slice(frames, 0), 4, 0, "frames[0] = base");
        for (int i = 0; i < n; i++) {
            expected = SE3.multiply(
                    expected, linkTransform(s.convention(), s.joints().get(i), s.q()[i]), new double[16]);
            Fixtures.assertClose(expected, slice(frames, i + 1), 4, TOL, "frames[" + (i + 1) + "]");
        }
        Fixtures.assertClose(
                SE3.multiply(expected, s.robot().tool(), new double[16]), s.T(), 4, TOL, "fk = frames[n] tool");
    }

    @Property
    void poeFkIsTheProductOfExponentials(@ForAll("poeRobots") Sample s) {
        PoeModel poe = s.poe();
        double[] T_chain = SE3.identity(new double[16]);
        if (poe.form() == PoeForm.BODY) {
            T_chain = poe.M().clone();
        }
        for (int i = 0; i < s.n(); i++) {
            double[] motion = SE3.exp(scale(poe.screws()[i], s.q()[i]), new double[16]);
            T_chain = SE3.multiply(T_chain, motion, new double[16]);
        }
        if (poe.form() == PoeForm.SPACE) {
            T_chain = SE3.multiply(T_chain, poe.M(), new double[16]);
        }
        double[] expected = SE3.multiply(SE3.multiply(poe.base(), T_chain, new double[16]), poe.tool(), new double[16]);
        Fixtures.assertClose(expected, s.T(), 4, TOL, "T = base e^[S1]q1 ... M tool (or base M e^[B1]q1 ... tool)");
    }

    @Property
    void poeFramesSitOnTheJointAxes(@ForAll("poeRobots") Sample s) {
        int n = s.n();
        double[] frames = s.robot().frames(s.q(), s.robot().newWorkspace(), new double[16 * (n + 1)]);
        double[] J_space = s.J(Frame.SPACE);
        for (int i = 0; i < n; i++) {
            double[] F = slice(frames, i + 1);
            double[] z = {F[2], F[6], F[10]};
            double[] o = {F[3], F[7], F[11]};
            double[] w = {J_space[i], J_space[n + i], J_space[2 * n + i]};
            double[] v = {J_space[3 * n + i], J_space[4 * n + i], J_space[5 * n + i]};
            if (s.robot().chainJointType(i) == JointType.PRISMATIC) {
                Fixtures.assertClose(new double[3], w, 3, TOL, "prismatic joint " + i + " omega");
                Fixtures.assertClose(z, v, 3, TOL, "prismatic joint " + i + " axis");
            } else {
                Fixtures.assertClose(z, w, 3, TOL, "joint " + i + " axis");
                double[] offAxis = cross(sub(v, cross(o, z)), z);
                Fixtures.assertClose(new double[3], offAxis, 3, TOL, "joint " + i + " origin on its axis");
            }
        }
    }

    /** FK and the three Jacobians of two robots agree at {@code q}, and so do their joint types. */
    static void assertSameKinematics(Robot expected, Robot actual, double[] q, double tol) {
        int n = expected.dof();
        assertEquals(n, actual.dof(), "dof");
        assertEquals(expected.chainSize(), actual.chainSize(), "chainSize");
        Workspace ws = new Workspace(expected.chainSize());
        Fixtures.assertClose(expected.fk(q, ws, new double[16]), actual.fk(q, ws, new double[16]), 4, tol, "T");
        for (Frame frame : Frame.values()) {
            Fixtures.assertClose(
                    expected.jacobian(q, frame, Order.WV, ws, new double[6 * n]),
                    actual.jacobian(q, frame, Order.WV, ws, new double[6 * n]),
                    n,
                    tol,
                    "J " + frame);
        }
        for (int i = 0; i < expected.chainSize(); i++) {
            assertEquals(expected.chainJointType(i), actual.chainJointType(i), "joint " + i + " type");
        }
    }

    private static double[][] displaced(Sample s) {
        double[] plus = s.q().clone(), minus = s.q().clone();
        for (int i = 0; i < s.n(); i++) {
            plus[i] += FD_STEP * s.qdot()[i];
            minus[i] -= FD_STEP * s.qdot()[i];
        }
        Workspace ws = s.robot().newWorkspace();
        return new double[][] {s.robot().fk(plus, ws, new double[16]), s.robot().fk(minus, ws, new double[16])};
    }

    /** The DH link transform by elementary exponentials, independent of the library's closed form. */
    private static double[] linkTransform(DHConvention convention, DHJoint j, double q) {
        boolean revolute = j.type() == JointType.REVOLUTE;
        double[] Rz = SE3.exp(new double[] {0, 0, j.theta() + (revolute ? q : 0), 0, 0, 0}, new double[16]);
        double[] Tz = SE3.exp(new double[] {0, 0, 0, 0, 0, j.d() + (revolute ? 0 : q)}, new double[16]);
        double[] Tx = SE3.exp(new double[] {0, 0, 0, j.a(), 0, 0}, new double[16]);
        double[] Rx = SE3.exp(new double[] {j.alpha(), 0, 0, 0, 0, 0}, new double[16]);
        double[][] order =
                convention == DHConvention.STANDARD ? new double[][] {Rz, Tz, Tx, Rx} : new double[][] {Rx, Tx, Rz, Tz};
        double[] A = SE3.identity(new double[16]);
        for (double[] factor : order) {
            A = SE3.multiply(A, factor, new double[16]);
        }
        return A;
    }

    private static double[] screw(JointType type, double[] w, double[] r, double h) {
        if (type == JointType.PRISMATIC) {
            return new double[] {0, 0, 0, w[0], w[1], w[2]};
        }
        double pitch = type == JointType.SCREW ? (Math.abs(h) < 0.01 ? 0.1 : h) : 0;
        double[] v = cross(r, w);
        return new double[] {w[0], w[1], w[2], v[0] + pitch * w[0], v[1] + pitch * w[1], v[2] + pitch * w[2]};
    }

    /** Uniform reals in {@code [min, max]} with 12 decimals (jqwik's default is 2). */
    static Arbitrary<Double> real(double min, double max) {
        return Arbitraries.doubles().between(-1, 1).ofScale(12).map(x -> min + (x + 1) * 0.5 * (max - min));
    }

    private static Arbitrary<Double> length() {
        return real(-1, 1);
    }

    private static Arbitrary<Double> angle() {
        return real(-Math.PI, Math.PI);
    }

    private static Arbitrary<double[]> joints(int n) {
        return angle().array(double[].class).ofSize(n);
    }

    private static Arbitrary<double[]> point() {
        return real(-1, 1).array(double[].class).ofSize(3);
    }

    static Arbitrary<double[]> unitVector() {
        return point().filter(p -> norm(p) > 0.1).map(p -> scale(p, 1 / norm(p)));
    }

    /** A random rigid transform, the exponential of a random twist. */
    static Arbitrary<double[]> transform() {
        return real(-2, 2).array(double[].class).ofSize(6).map(V -> SE3.exp(V, new double[16]));
    }

    static double norm(double[] a) {
        return Math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    }

    static double[] scale(double[] a, double k) {
        double[] b = a.clone();
        for (int i = 0; i < b.length; i++) {
            b[i] *= k;
        }
        return b;
    }

    private static double[] cross(double[] a, double[] b) {
        return new double[] {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    }

    private static double[] sub(double[] a, double[] b) {
        return new double[] {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    }

    private static double[] slice(double[] frames, int i) {
        return java.util.Arrays.copyOfRange(frames, 16 * i, 16 * i + 16);
    }
}
