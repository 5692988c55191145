package io.github.diffkin;

/**
 * Layout of a twist {@code V = (omega, v)} in order {@link Order#WV}, the default of every
 * call (spec/CONVENTIONS.md, section 2). A twist is a {@code double[6]}; a Jacobian is a
 * row-major 6 x n {@code double[6 * n]} whose rows follow the same layout.
 *
 * <p>Index the halves through these constants, or through {@link Order#angular()} and
 * {@link Order#linear()} when the order is a parameter, never through a bare 0 or 3.
 */
public final class Twist {
    /** First index of the angular half {@code omega} in order {@code wv}. */
    public static final int ANGULAR = 0;
    /** First index of the linear half {@code v} in order {@code wv}. */
    public static final int LINEAR = 3;

    private Twist() {}
}
