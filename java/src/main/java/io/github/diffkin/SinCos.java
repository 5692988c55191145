package io.github.diffkin;

/**
 * Sine and cosine of an angle together, for the chain walk: one Cody–Waite reduction by
 * {@code pi/2} in three parts, then fdlibm's minimax polynomials on {@code [-pi/4, pi/4]}
 * (within an ulp or so of {@link Math#sin}); the same method as the C++ kernel's
 * {@code kernel::sincos}. Angles beyond {@link #RANGE} go to {@link Math#sin} and
 * {@link Math#cos}.
 */
final class SinCos {
    /** {@code |x|} beyond which the three-part reduction loses accuracy. */
    static final double RANGE = 1e5;

    private static final double TWO_OVER_PI = 6.36619772367581382433e-01;
    private static final double PIO2_1 = 1.57079632673412561417e+00; // first 33 bits of pi/2
    private static final double PIO2_2 = 6.07710050650619224932e-11; // next 33 bits
    private static final double PIO2_3 = 2.02226624879595063154e-21; // the rest

    private SinCos() {}

    /** {@code s[i] = sin(x[i])}, {@code c[i] = cos(x[i])} for {@code i < n}. */
    static void of(double[] x, int n, double[] s, double[] c) {
        for (int i = 0; i < n; i++) {
            double xi = x[i];
            if (!(Math.abs(xi) <= RANGE)) {
                s[i] = Math.sin(xi);
                c[i] = Math.cos(xi);
                continue;
            }
            double k = Math.rint(xi * TWO_OVER_PI);
            double r = ((xi - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
            double z = r * r;
            double sinR = r
                    + r
                            * z
                            * (-1.66666666666666324348e-01
                                    + z
                                            * (8.33333333332248946124e-03
                                                    + z
                                                            * (-1.98412698298579493134e-04
                                                                    + z
                                                                            * (2.75573137070700676789e-06
                                                                                    + z
                                                                                            * (-2.50507602534068634195e-08
                                                                                                    + z
                                                                                                            * 1.58969099521155010221e-10)))));
            double cosR = 1.0
                    - 0.5 * z
                    + z
                            * z
                            * (4.16666666666666019037e-02
                                    + z
                                            * (-1.38888888888741095749e-03
                                                    + z
                                                            * (2.48015872894767294178e-05
                                                                    + z
                                                                            * (-2.75573143513906633035e-07
                                                                                    + z
                                                                                            * (2.08757232129817482790e-09
                                                                                                    + z
                                                                                                            * -1.13596475577881948265e-11)))));
            int quadrant = (int) ((long) k & 3);
            double s0 = (quadrant & 1) == 0 ? sinR : cosR;
            double c0 = (quadrant & 1) == 0 ? cosR : sinR;
            s[i] = quadrant >= 2 ? -s0 : s0;
            c[i] = quadrant == 1 || quadrant == 2 ? -c0 : c0;
        }
    }
}
