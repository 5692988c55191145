package io.github.diffkin;

/** Validation shared by the public calls and the loader (spec/CONVENTIONS.md, sections 1 and 9). */
final class Validation {
    /** Orthonormality and last-row tolerance of a rigid transform. */
    static final double RIGID_TOL = 1e-9;
    /** Tolerance of a unit axis, {@code ||w| - 1|}. */
    static final double UNIT_TOL = 1e-9;
    /** Norm at or below which a vector is zero. */
    static final double ZERO_TOL = 1e-12;

    private Validation() {}

    /** {@code wrong_shape} check of an array's length (an output buffer, a transform). */
    static void length(double[] a, int n, String name) {
        if (a == null) {
            throw new DiffkinException("wrong_shape", name + ": expected double[" + n + "], got null");
        }
        if (a.length != n) {
            throw new DiffkinException(
                    "wrong_shape", name + ": expected double[" + n + "], got double[" + a.length + "]");
        }
    }

    /**
     * The largest magnitude of a joint value (spec/CONVENTIONS.md, section 8.1): no robot
     * moves that far, and beyond it a pose may overflow to infinity from finite input.
     */
    static final double MAX_JOINT_VALUE = 1e100;

    /**
     * {@code q_shape}, {@code non_finite} and {@code out_of_range} (a magnitude beyond
     * {@link #MAX_JOINT_VALUE}) checks of a joint vector.
     */
    static void q(double[] q, int dof) {
        if (q == null) {
            throw new DiffkinException("q_shape", "q: expected " + dof + " joint values, got null");
        }
        if (q.length != dof) {
            throw new DiffkinException("q_shape", "q: expected " + dof + " joint values, got " + q.length);
        }
        for (int i = 0; i < dof; i++) {
            if (!Double.isFinite(q[i])) {
                throw new DiffkinException(
                        "non_finite", "q[" + i + "] (joint " + i + "): expected a finite number, got " + q[i]);
            }
            if (Math.abs(q[i]) > MAX_JOINT_VALUE) {
                throw new DiffkinException(
                        "out_of_range",
                        "q[" + i + "] (joint " + i + "): expected a magnitude of at most 1e100, got " + q[i]);
            }
        }
    }

    /** {@code non_finite} check of a model number array. */
    static void finite(double[] a, String where) {
        for (int i = 0; i < a.length; i++) {
            if (!Double.isFinite(a[i])) {
                throw new DiffkinException(
                        "non_finite", where + ": expected finite numbers, got " + a[i] + " at index " + i);
            }
        }
    }

    /** {@code non_finite} check of one model number. */
    static void finite(double x, String where) {
        if (!Double.isFinite(x)) {
            throw new DiffkinException("non_finite", where + ": expected a finite number, got " + x);
        }
    }

    /**
     * Shape, finiteness and rigidity of a row-major 4x4 transform:
     * {@code max|R^T R - I| <= 1e-9}, {@code det R > 0}, last row {@code 0 0 0 1} within 1e-9.
     */
    static void rigid(double[] T, String where) {
        if (T == null) {
            throw new DiffkinException("wrong_shape", where + ": expected a 4x4 matrix, got null");
        }
        if (T.length != 16) {
            throw new DiffkinException(
                    "wrong_shape", where + ": expected a 4x4 matrix (16 numbers), got " + T.length + " numbers");
        }
        finite(T, where);
        double orth = 0;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                double dot = T[i] * T[j] + T[4 + i] * T[4 + j] + T[8 + i] * T[8 + j];
                orth = Math.max(orth, Math.abs(dot - (i == j ? 1 : 0)));
            }
        }
        double lastRow =
                Math.max(Math.max(Math.abs(T[12]), Math.abs(T[13])), Math.max(Math.abs(T[14]), Math.abs(T[15] - 1)));
        double det = T[0] * (T[5] * T[10] - T[6] * T[9])
                - T[1] * (T[4] * T[10] - T[6] * T[8])
                + T[2] * (T[4] * T[9] - T[5] * T[8]);
        if (orth > RIGID_TOL || det <= 0 || lastRow > RIGID_TOL) {
            throw new DiffkinException(
                    "not_rigid",
                    where
                            + ": expected a rigid transform (max|R^T R - I| <= 1e-9, det R > 0, last row 0 0 0 1), got "
                            + "max|R^T R - I| = " + orth + ", det R = " + det
                            + ", last row deviation = " + lastRow);
        }
    }
}
