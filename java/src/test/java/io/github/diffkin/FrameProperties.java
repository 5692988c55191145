package io.github.diffkin;

import java.util.ArrayList;
import java.util.List;
import net.jqwik.api.Arbitrary;
import net.jqwik.api.ForAll;
import net.jqwik.api.Property;
import net.jqwik.api.Provide;

/**
 * Frames on links (spec/CONVENTIONS.md, section 6.7) of random DH and PoE chains and of
 * random mimic joints: {@code J qdot} of a frame {@code (k, X)} on every link against a
 * central difference of {@code frames(q)[k] X} on SE(3), and a mimic robot's frame Jacobians
 * against the unconstrained robot's, a follower's column times its multiplier added to its
 * leader's only for frames on links at or after it.
 */
class FrameProperties {
    private static final double FD_STEP = 1e-5;
    private static final double FD_TOL = 1e-6;
    private static final double TOL = 1e-12;
    private static final Frame[] FRAMES = {Frame.SPACE, Frame.BODY, Frame.HYBRID};

    @Provide
    Arbitrary<KinematicsProperties.Sample> anyRobots() {
        return new KinematicsProperties().anyRobots();
    }

    @Provide
    Arbitrary<double[]> transforms() {
        return KinematicsProperties.transform();
    }

    @Provide
    Arbitrary<MimicProperties.Sample> mimicRobots() {
        return new MimicProperties().mimicRobots();
    }

    @Property(tries = 200)
    void everyFrameIsTheFiniteDifferenceOfItsPose(
            @ForAll("anyRobots") KinematicsProperties.Sample s, @ForAll("transforms") double[] X) {
        Robot robot = s.robot();
        int n = robot.dof();
        List<FrameOnLink> frames = new ArrayList<>();
        for (int k = 0; k <= robot.chainSize(); k++) {
            frames.add(robot.frame(k, X));
        }
        double[] plus = s.q().clone(), minus = s.q().clone();
        for (int i = 0; i < n; i++) {
            plus[i] += FD_STEP * s.qdot()[i];
            minus[i] -= FD_STEP * s.qdot()[i];
        }
        double[][] J = new double[3][];
        for (int kind = 0; kind < 3; kind++) {
            J[kind] = FramesTest.evaluate(robot, s.q(), FRAMES[kind], Order.WV, frames)[0];
        }
        for (int f = 0; f < frames.size(); f++) {
            double[] Tp = FramesTest.pose(robot, plus, frames.get(f)),
                    Tm = FramesTest.pose(robot, minus, frames.get(f));
            double[] Tm_inv = SE3.inverse(Tm, new double[16]);
            double[] Vs = SE3.log(SE3.multiply(Tp, Tm_inv, new double[16]), new double[6]);
            double[] Vb = SE3.log(SE3.multiply(Tm_inv, Tp, new double[16]), new double[6]);
            double[] Vh = {Vs[0], Vs[1], Vs[2], Tp[3] - Tm[3], Tp[7] - Tm[7], Tp[11] - Tm[11]};
            double[][] V = {Vs, Vb, Vh};
            for (int kind = 0; kind < 3; kind++) {
                double[] Jf = java.util.Arrays.copyOfRange(J[kind], 6 * n * f, 6 * n * (f + 1));
                Fixtures.assertClose(
                        Fixtures.matmul(Jf, s.qdot(), 6, n, 1),
                        KinematicsProperties.scale(V[kind], 1 / (2 * FD_STEP)),
                        1,
                        FD_TOL,
                        "frame on link " + f + " " + FRAMES[kind] + ": J qdot");
            }
        }
    }

    @Property(tries = 200)
    void aFollowerMovesOnlyTheFramesAfterIt(
            @ForAll("mimicRobots") MimicProperties.Sample s, @ForAll("transforms") double[] X) {
        Robot mimic = s.mimic(), free = s.free();
        int n = mimic.chainSize(), dof = mimic.dof();
        List<FrameOnLink> frames = new ArrayList<>();
        for (int k = 0; k <= n; k++) {
            frames.add(mimic.frame(k, X));
        }
        int[] of = s.variables();
        int[] column = new int[n];
        double[] multiplier = new double[n];
        for (int i = 0; i < n; i++) {
            Mimic m = s.info().get(i).mimic();
            multiplier[i] = m == null ? 1 : m.multiplier();
            column[i] = m == null ? of[i] : m.leaderOffChain() ? of[n] : of[m.leader()];
        }
        for (Frame kind : FRAMES) {
            double[] got = FramesTest.evaluate(mimic, s.q(), kind, Order.WV, frames)[0];
            double[] unconstrained = FramesTest.evaluate(free, s.expanded(), kind, Order.WV, frames)[0];
            for (int k = 0; k <= n; k++) {
                double[] expected = new double[6 * dof];
                for (int row = 0; row < 6; row++) {
                    for (int i = 0; i < n; i++) {
                        expected[dof * row + column[i]] += multiplier[i] * unconstrained[6 * n * k + n * row + i];
                    }
                }
                Fixtures.assertClose(
                        expected,
                        java.util.Arrays.copyOfRange(got, 6 * dof * k, 6 * dof * (k + 1)),
                        dof,
                        TOL * (1 + maxAbs(unconstrained)),
                        "link " + k + " " + kind);
            }
        }
    }

    private static double maxAbs(double[] a) {
        double m = 0;
        for (double x : a) {
            m = Math.max(m, Math.abs(x));
        }
        return m;
    }
}
