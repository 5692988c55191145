package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import net.jqwik.api.Arbitraries;
import net.jqwik.api.Arbitrary;
import net.jqwik.api.ForAll;
import net.jqwik.api.Property;
import net.jqwik.api.Provide;
import net.jqwik.api.constraints.DoubleRange;
import net.jqwik.api.constraints.Scale;

/**
 * SO(3) and SE(3): hat/vee, exp/log round trips at ordinary angles, near 0 and near and at
 * pi, and the adjoint identity {@code [Ad_T V] = T [V] T^-1}.
 */
class LieGroupProperties {
    private static final double TOL = 1e-9;

    /** Angles over the whole range, with many near 0 and near pi. */
    @Provide
    Arbitrary<Double> angles() {
        return Arbitraries.oneOf(
                KinematicsProperties.real(0, Math.PI),
                KinematicsProperties.real(-12, -1).map(e -> Math.pow(10, e)),
                KinematicsProperties.real(-12, -1).map(e -> Math.PI - Math.pow(10, e)),
                Arbitraries.just(0.0),
                Arbitraries.just(Math.PI));
    }

    @Provide
    Arbitrary<double[]> axes() {
        return KinematicsProperties.unitVector();
    }

    @Property
    void so3HatVee(@ForAll("axes") double[] u, @ForAll @DoubleRange(min = -5, max = 5) @Scale(12) double k) {
        double[] w = KinematicsProperties.scale(u, k);
        double[] W = SO3.hat(w, new double[9]);
        Fixtures.assertClose(w, SO3.vee(W, new double[3]), 3, 0, "vee(hat(w))");
        double[] x = {0.3, -1.2, 0.7};
        double[] Wx = Fixtures.matmul(W, x, 3, 3, 1);
        double[] wxx = {w[1] * x[2] - w[2] * x[1], w[2] * x[0] - w[0] * x[2], w[0] * x[1] - w[1] * x[0]};
        Fixtures.assertClose(wxx, Wx, 1, 1e-12, "[w] x = w x x");
    }

    @Property
    void so3ExpIsARotationAndLogInvertsIt(@ForAll("axes") double[] u, @ForAll("angles") double t) {
        double[] w = KinematicsProperties.scale(u, t);
        double[] R = SO3.exp(w, new double[9]);
        double[] RtR = Fixtures.matmul(transpose(R), R, 3, 3, 3);
        Fixtures.assertClose(new double[] {1, 0, 0, 0, 1, 0, 0, 0, 1}, RtR, 3, 1e-12, "R^T R");
        double[] logR = SO3.log(R, new double[3]);
        for (double x : logR) {
            assertTrue(Double.isFinite(x), "log R is finite");
        }
        assertEquals(t, KinematicsProperties.norm(logR), 1e-9, "|log R|");
        Fixtures.assertClose(R, SO3.exp(logR, new double[9]), 3, 1e-12, "exp(log R)");
        if (t < Math.PI - 1e-6) {
            Fixtures.assertClose(w, logR, 3, TOL, "log(exp(w))");
        }
    }

    @Property
    void se3HatVee(@ForAll("twists") double[] V) {
        Fixtures.assertClose(V, SE3.vee(SE3.hat(V, new double[16]), new double[6]), 6, 0, "vee(hat(V))");
    }

    @Property
    void se3ExpLogRoundTrip(@ForAll("axes") double[] u, @ForAll("angles") double t, @ForAll("twists") double[] V0) {
        double[] w = KinematicsProperties.scale(u, t);
        double[] V = {w[0], w[1], w[2], V0[3], V0[4], V0[5]};
        double[] T = SE3.exp(V, new double[16]);
        double[] logT = SE3.log(T, new double[6]);
        for (double x : logT) {
            assertTrue(Double.isFinite(x), "log T is finite");
        }
        Fixtures.assertClose(T, SE3.exp(logT, new double[16]), 4, TOL, "exp(log T)");
        if (t < Math.PI - 1e-6) {
            Fixtures.assertClose(V, logT, 6, 1e-8, "log(exp(V))");
        }
    }

    @Property
    void se3ExpMatchesTheMatrixSeries(@ForAll("twists") double[] V) {
        double[] X = SE3.hat(V, new double[16]);
        double[] sum = SE3.identity(new double[16]);
        double[] term = SE3.identity(new double[16]);
        for (int k = 1; k < 60; k++) {
            term = KinematicsProperties.scale(Fixtures.matmul(term, X, 4, 4, 4), 1.0 / k);
            for (int i = 0; i < 16; i++) {
                sum[i] += term[i];
            }
        }
        Fixtures.assertClose(sum, SE3.exp(V, new double[16]), 4, 1e-12, "exp([V]) = sum [V]^k / k!");
    }

    @Property
    void adjointConjugates(@ForAll("transforms") double[] T, @ForAll("twists") double[] V) {
        double[] AdV = Fixtures.matmul(SE3.adjoint(T, new double[36]), V, 6, 6, 1);
        Fixtures.assertClose(AdV, SE3.adjointTimes(T, V, new double[6]), 1, 1e-12, "adjointTimes");
        double[] conjugate = Fixtures.matmul(
                Fixtures.matmul(T, SE3.hat(V, new double[16]), 4, 4, 4), SE3.inverse(T, new double[16]), 4, 4, 4);
        Fixtures.assertClose(conjugate, SE3.hat(AdV, new double[16]), 4, 1e-12, "[Ad_T V] = T [V] T^-1");
    }

    @Property
    void inverseAndMultiply(@ForAll("transforms") double[] A, @ForAll("transforms") double[] B) {
        Fixtures.assertClose(
                SE3.identity(new double[16]),
                SE3.multiply(A, SE3.inverse(A, new double[16]), new double[16]),
                4,
                1e-12,
                "T T^-1");
        Fixtures.assertClose(Fixtures.matmul(A, B, 4, 4, 4), SE3.multiply(A, B, new double[16]), 4, 1e-12, "A B");
        double[] inPlace = A.clone();
        Fixtures.assertClose(Fixtures.matmul(A, B, 4, 4, 4), SE3.multiply(inPlace, B, inPlace), 4, 1e-12, "A B into A");
    }

    @Provide
    Arbitrary<double[]> twists() {
        return KinematicsProperties.real(-3, 3).array(double[].class).ofSize(6);
    }

    @Provide
    Arbitrary<double[]> transforms() {
        return KinematicsProperties.transform();
    }

    private static double[] transpose(double[] R) {
        return new double[] {R[0], R[3], R[6], R[1], R[4], R[7], R[2], R[5], R[8]};
    }
}
