package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Random;
import org.junit.jupiter.api.Test;

/**
 * Ik.solve on targets made by FK of random configurations within the Panda's URDF limits:
 * the pose reached is checked (by FK and a trace-based angle), not the joints; limits,
 * unreachable and invalid targets.
 */
class IkTest {
    private static final Robot PANDA =
            ModelLoader.load(Fixtures.repo().resolve("spec/vectors/urdf/panda.urdf"), "panda_link0", "panda_link8");

    private static double[] within(Random random, double[][] limits) {
        double[] q = new double[limits.length];
        for (int j = 0; j < q.length; j++) {
            q[j] = limits[j][0] + random.nextDouble() * (limits[j][1] - limits[j][0]);
        }
        return q;
    }

    private static double[] fk(double[] q) {
        return PANDA.fk(q, PANDA.newWorkspace(), new double[16]);
    }

    private static double positionError(double[] T, double[] target) {
        return Math.sqrt(
                Math.pow(T[3] - target[3], 2) + Math.pow(T[7] - target[7], 2) + Math.pow(T[11] - target[11], 2));
    }

    /** The angle of R^T R_target from its trace. */
    private static double angle(double[] T, double[] target) {
        double trace = 0;
        for (int i = 0; i < 3; i++) {
            for (int m = 0; m < 3; m++) {
                trace += T[4 * m + i] * target[4 * m + i];
            }
        }
        double c = Math.max(-1, Math.min(1, (trace - 1) / 2));
        return c > 0.99 ? Math.sqrt(Math.max(0, 2 * (1 - c))) : Math.acos(c);
    }

    @Test
    void reachesTargetsMadeByFkInEveryFrame() {
        Random random = new Random(3);
        double[][] limits = PANDA.variableLimits();
        double[] q0 = Ik.nominalConfiguration(PANDA, null);
        for (Frame frame : Frame.values()) {
            Ik.Options options = new Ik.Options();
            options.frame = frame;
            for (int trial = 0; trial < 25; trial++) {
                double[] target = fk(within(random, limits));
                options.seed = trial;
                Ik.Result result = Ik.solve(PANDA, target, q0, options);
                assertTrue(result.converged(), frame + " trial " + trial);
                double[] T = fk(result.q());
                assertTrue(positionError(T, target) <= 1e-6);
                assertTrue(angle(T, target) <= 2e-6);
                assertEquals(positionError(T, target), result.positionError(), 1e-12);
                for (int j = 0; j < 7; j++) {
                    assertTrue(result.q()[j] >= limits[j][0] && result.q()[j] <= limits[j][1]);
                }
            }
        }
    }

    @Test
    void positionOnlyLeavesTheOrientationFree() {
        Random random = new Random(4);
        Ik.Options options = new Ik.Options();
        options.frame = Frame.HYBRID;
        options.rows = new boolean[] {false, false, false, true, true, true};
        for (int trial = 0; trial < 10; trial++) {
            double[] target = fk(within(random, PANDA.variableLimits()));
            double[] turned = SE3.multiply(
                    target, SE3.exp(new double[] {0.3, -0.2, 0.5, 0, 0, 0}, new double[16]), new double[16]);
            Ik.Result result = Ik.solve(PANDA, turned, Ik.nominalConfiguration(PANDA, null), options);
            assertTrue(result.converged());
            assertTrue(positionError(fk(result.q()), turned) <= 1e-6);
        }
    }

    @Test
    void anUnreachableTargetGivesTheClosestPoseWithinTheLimits() {
        double[] target = {1, 0, 0, 3, 0, 1, 0, 0, 0, 0, 1, 0.5, 0, 0, 0, 1};
        Ik.Options options = new Ik.Options();
        options.maxRestarts = 3;
        Ik.Result result = Ik.solve(PANDA, target, Ik.nominalConfiguration(PANDA, null), options);
        assertFalse(result.converged());
        assertTrue(Double.isFinite(result.positionError()) && result.positionError() < 2.5);
        double[][] limits = PANDA.variableLimits();
        for (int j = 0; j < 7; j++) {
            assertTrue(Double.isFinite(result.q()[j]));
            assertTrue(result.q()[j] >= limits[j][0] && result.q()[j] <= limits[j][1]);
        }
    }

    @Test
    void aTargetThatIsNotRigidIsRefused() {
        double[] q0 = new double[7];
        double[] scaled = {1.1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        assertEquals(
                "not_rigid",
                assertThrows(DiffkinException.class, () -> Ik.solve(PANDA, scaled, q0, new Ik.Options()))
                        .code());
        double[] nan = {1, 0, 0, Double.NaN, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        assertEquals(
                "non_finite",
                assertThrows(DiffkinException.class, () -> Ik.solve(PANDA, nan, q0, new Ik.Options()))
                        .code());
        assertEquals(
                "wrong_shape",
                assertThrows(DiffkinException.class, () -> Ik.solve(PANDA, new double[12], q0, new Ik.Options()))
                        .code());
        Ik.Options bad = new Ik.Options();
        bad.positionTolerance = 0;
        assertEquals(
                "out_of_range",
                assertThrows(DiffkinException.class, () -> Ik.solve(PANDA, fk(q0), q0, bad))
                        .code());
    }
}
