package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;

import java.util.Random;
import org.junit.jupiter.api.Test;

/** The walk's sine and cosine against the JDK's, over the reduced range and beyond it. */
class SinCosTest {
    private static final double TOL = 4e-16;

    private static void assertMatches(double x) {
        double[] s = new double[1], c = new double[1];
        SinCos.of(new double[] {x}, 1, s, c);
        assertEquals(Math.sin(x), s[0], TOL, () -> "sin " + x);
        assertEquals(Math.cos(x), c[0], TOL, () -> "cos " + x);
    }

    @Test
    void matchesTheJdkOnRandomAngles() {
        Random rng = new Random(51);
        for (int k = 0; k < 100_000; k++) {
            assertMatches(k % 2 == 0 ? 14 * rng.nextDouble() - 7 : 2e5 * rng.nextDouble() - 1e5);
        }
    }

    @Test
    void matchesTheJdkAtQuadrantBoundariesAndTinyAngles() {
        for (int k = -8; k <= 8; k++) {
            double x = k * Math.PI / 4;
            assertMatches(x);
            assertMatches(Math.nextUp(x));
            assertMatches(Math.nextDown(x));
        }
        for (double x : new double[] {0.0, -0.0, 1e-300, 5e-324, -1e-8}) {
            assertMatches(x);
        }
    }

    @Test
    void fallsBackBeyondTheReducedRange() {
        for (double x : new double[] {SinCos.RANGE, -SinCos.RANGE, Math.nextUp(SinCos.RANGE), 1e9, -3.5e15, 1e300}) {
            assertMatches(x);
        }
    }
}
