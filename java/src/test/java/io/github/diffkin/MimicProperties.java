package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;

import java.util.ArrayList;
import java.util.List;
import net.jqwik.api.Arbitraries;
import net.jqwik.api.Arbitrary;
import net.jqwik.api.Combinators;
import net.jqwik.api.ForAll;
import net.jqwik.api.Property;
import net.jqwik.api.Provide;

/**
 * Mimic joints (spec/CONVENTIONS.md, section 6.5) against their closed form: a robot whose
 * followers move as {@code q_f = m q_leader + o} is the unconstrained robot evaluated at the
 * expanded joint vector, and its Jacobian column of a joint variable is the unconstrained
 * column of its chain joint (none for an off-chain leader) plus {@code m} times the column of
 * each of its followers. The leaders are chain joints or an off-chain leader {@code "off"},
 * a joint variable at the place of its first follower. And such robots, with random bases and
 * tools, survive export to a model and to a URDF.
 */
class MimicProperties {
    private static final double TOL = 1e-12;

    /**
     * An unconstrained robot, the mimics laid on it, its off-chain leaders (none, or one that
     * some joint follows), and a configuration of the joint variables.
     */
    record Sample(Robot free, List<JointInfo> info, List<OffChainJoint> offChain, double[] q) {
        Robot mimic() {
            return free.withJointInfo(info, offChain);
        }

        /**
         * The entry of q of each chain joint's own variable (-1 for a follower), then, last,
         * that of the off-chain leader (-1 without one): variables in chain order, the
         * off-chain leader at its first follower.
         */
        int[] variables() {
            int[] of = new int[info.size() + 1];
            of[info.size()] = -1;
            int k = 0;
            for (int i = 0; i < info.size(); i++) {
                Mimic m = info.get(i).mimic();
                of[i] = m == null ? k++ : -1;
                if (m != null && m.leaderOffChain() && of[info.size()] < 0) {
                    of[info.size()] = k++;
                }
            }
            return of;
        }

        /** The chain values: independent joints from q; followers from their leaders. */
        double[] expanded() {
            int[] of = variables();
            double[] full = new double[info.size()];
            for (int i = 0; i < full.length; i++) {
                if (of[i] >= 0) {
                    full[i] = q[of[i]];
                }
            }
            for (int i = 0; i < full.length; i++) {
                Mimic m = info.get(i).mimic();
                if (m != null) {
                    double leader = m.leaderOffChain() ? q[of[full.length]] : full[m.leader()];
                    full[i] = m.multiplier() * leader + m.offset();
                }
            }
            return full;
        }
    }

    @Provide
    Arbitrary<Sample> mimicRobots() {
        Arbitrary<DHJoint> joint = Combinators.combine(
                        Arbitraries.of(JointType.REVOLUTE, JointType.PRISMATIC).withoutEdgeCases(),
                        KinematicsProperties.real(-1, 1),
                        KinematicsProperties.real(-Math.PI, Math.PI),
                        KinematicsProperties.real(-1, 1),
                        KinematicsProperties.real(-Math.PI, Math.PI))
                .as(DHJoint::new);
        return joint.list()
                .ofMinSize(2)
                .ofMaxSize(7)
                .flatMap(joints -> Combinators.combine(
                                Arbitraries.of(DHConvention.class),
                                Arbitraries.of(false, true),
                                KinematicsProperties.transform(),
                                KinematicsProperties.transform(),
                                Arbitraries.integers()
                                        .between(-2, joints.size() - 1)
                                        .list()
                                        .ofSize(joints.size()),
                                KinematicsProperties.real(-2, 2).list().ofSize(joints.size()),
                                KinematicsProperties.real(-1, 1).list().ofSize(joints.size()),
                                KinematicsProperties.real(-Math.PI, Math.PI)
                                        .list()
                                        .ofSize(joints.size()))
                        .as((convention, asPoe, base, tool, leaders, multipliers, offsets, values) -> {
                            Robot dh = Robot.fromDh(joints, convention, base, tool);
                            Robot free = asPoe ? dh.toPoe(PoeForm.BODY) : dh;
                            List<JointInfo> info = mimics(leaders, multipliers, offsets);
                            boolean led = info.stream()
                                    .anyMatch(
                                            j -> j.mimic() != null && j.mimic().leaderOffChain());
                            List<OffChainJoint> offChain = led
                                    ? List.of(new OffChainJoint(
                                            "off", joints.get(0).type(), -2, 2))
                                    : List.of();
                            int dof = (int) info.stream()
                                            .filter(j -> j.mimic() == null)
                                            .count()
                                    + offChain.size();
                            return new Sample(
                                    free,
                                    info,
                                    offChain,
                                    values.subList(0, dof).stream()
                                            .mapToDouble(x -> x)
                                            .toArray());
                        }));
    }

    /**
     * Joint {@code i} follows {@code leaders[i]} when that is another joint that follows no
     * one, and no joint follows {@code i} yet; leaders are independent, as section 6.5 requires.
     * A leader of -2 is the off-chain leader "off".
     */
    private static List<JointInfo> mimics(List<Integer> leaders, List<Double> multipliers, List<Double> offsets) {
        int n = leaders.size();
        boolean[] follower = new boolean[n], leader = new boolean[n];
        List<JointInfo> info = new ArrayList<>();
        for (int i = 0; i < n; i++) {
            int l = leaders.get(i);
            Mimic mimic = null;
            if (l == -2 && !leader[i]) {
                follower[i] = true;
                mimic = Mimic.offChain(0, multipliers.get(i), offsets.get(i));
            } else if (l >= 0 && l != i && !follower[l] && !leader[i]) {
                follower[i] = true;
                leader[l] = true;
                mimic = new Mimic(l, multipliers.get(i), offsets.get(i));
            }
            info.add(new JointInfo("j" + i, Double.NEGATIVE_INFINITY, Double.POSITIVE_INFINITY, mimic));
        }
        return info;
    }

    @Property
    void fkIsTheFreeRobotAtTheExpandedQ(@ForAll("mimicRobots") Sample s) {
        Robot mimic = s.mimic();
        double[] full = s.expanded();
        assertEquals(s.q().length, mimic.dof(), "dof counts the independent joints");
        assertEquals(full.length, mimic.chainSize(), "chainSize counts every joint");
        Fixtures.assertClose(
                s.free().fk(full, s.free().newWorkspace(), new double[16]),
                mimic.fk(s.q(), mimic.newWorkspace(), new double[16]),
                4,
                TOL,
                "T");
        int frames = 16 * (full.length + 1);
        Fixtures.assertClose(
                s.free().frames(full, s.free().newWorkspace(), new double[frames]),
                mimic.frames(s.q(), mimic.newWorkspace(), new double[frames]),
                4,
                TOL,
                "frames");
    }

    @Property
    void jacobianColumnsAreLeaderPlusMultiplierTimesFollowers(@ForAll("mimicRobots") Sample s) {
        Robot mimic = s.mimic();
        int n = s.info().size(), dof = mimic.dof();
        double[] full = s.expanded();
        int[] of = s.variables();
        for (Frame frame : Frame.values()) {
            for (Order order : Order.values()) {
                double[] J_free = s.free().jacobian(full, frame, order, s.free().newWorkspace(), new double[6 * n]);
                double[] expected = new double[6 * dof];
                for (int i = 0; i < n; i++) {
                    Mimic m = s.info().get(i).mimic();
                    int k = m == null ? of[i] : m.leaderOffChain() ? of[n] : of[m.leader()];
                    double scale = m == null ? 1 : m.multiplier();
                    for (int r = 0; r < 6; r++) {
                        expected[dof * r + k] += scale * J_free[n * r + i];
                    }
                }
                Fixtures.assertClose(
                        expected,
                        mimic.jacobian(s.q(), frame, order, mimic.newWorkspace(), new double[6 * dof]),
                        dof,
                        TOL,
                        "J " + frame + " " + order);
            }
        }
    }

    @Property
    void screwsAndHomeIgnoreTheMimics(@ForAll("mimicRobots") Sample s) {
        Robot mimic = s.mimic();
        for (PoeForm form : PoeForm.values()) {
            double[][] expected = s.free().screws(form), actual = mimic.screws(form);
            assertEquals(expected.length, actual.length, "one screw per chain joint");
            for (int i = 0; i < expected.length; i++) {
                Fixtures.assertClose(expected[i], actual[i], 6, TOL, form + " screw " + i);
            }
        }
        Fixtures.assertClose(s.free().home(), mimic.home(), 4, TOL, "home");
    }

    @Property
    void toPoeKeepsTheMimics(@ForAll("mimicRobots") Sample s) {
        Robot mimic = s.mimic();
        for (PoeForm form : PoeForm.values()) {
            Robot poe = mimic.toPoe(form);
            assertEquals(mimic.chainJointInfo(), poe.chainJointInfo(), "joint information");
            assertEquals(mimic.offChain(), poe.offChain(), "off-chain leaders");
            KinematicsProperties.assertSameKinematics(mimic, poe, s.q(), 1e-9);
        }
    }

    @Property(tries = 200)
    void exportsReadBackAsTheSameRobot(@ForAll("mimicRobots") Sample s) {
        ExportTest.assertRoundTrips(s.mimic());
    }
}
