package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.fail;

import com.fasterxml.jackson.databind.JsonNode;
import java.nio.file.Path;

/** Paths and small matrix helpers shared by the tests; results come from outside the code under test. */
final class Fixtures {
    private Fixtures() {}

    /** The repository root: the parent of java/. */
    static Path repo() {
        return Path.of(System.getProperty("basedir", "."))
                .toAbsolutePath()
                .resolve("..")
                .normalize();
    }

    /** A JSON matrix (list of rows) to a row-major array. */
    static double[] rowMajor(JsonNode rows) {
        int m = rows.size(), n = rows.get(0).size();
        double[] a = new double[m * n];
        for (int i = 0; i < m; i++) {
            for (int j = 0; j < n; j++) {
                a[n * i + j] = rows.get(i).get(j).doubleValue();
            }
        }
        return a;
    }

    /** {@code A (m x k) B (k x n)}, row-major. */
    static double[] matmul(double[] A, double[] B, int m, int k, int n) {
        double[] C = new double[m * n];
        for (int i = 0; i < m; i++) {
            for (int j = 0; j < n; j++) {
                double s = 0;
                for (int l = 0; l < k; l++) {
                    s += A[k * i + l] * B[n * l + j];
                }
                C[n * i + j] = s;
            }
        }
        return C;
    }

    /** Entry-wise {@code |expected - actual| <= tol} for an m x n row-major matrix, naming the entry. */
    static void assertClose(double[] expected, double[] actual, int n, double tol, String what) {
        if (expected.length != actual.length) {
            fail(what + ": expected " + expected.length + " entries, got " + actual.length);
        }
        for (int i = 0; i < expected.length; i++) {
            double err = Math.abs(expected[i] - actual[i]);
            if (!(err <= tol)) {
                fail(what + ": entry (" + i / n + ", " + i % n + "): expected " + expected[i] + ", got " + actual[i]
                        + " (|error| " + err + " > " + tol + ")");
            }
        }
    }

    /** {@code Js} with its two 3-row blocks swapped: the order {@code vw}. */
    static double[] swapHalves(double[] J, int n) {
        double[] S = new double[6 * n];
        System.arraycopy(J, 3 * n, S, 0, 3 * n);
        System.arraycopy(J, 0, S, 3 * n, 3 * n);
        return S;
    }

    /** The 6x6 block-diagonal {@code blkdiag(A, A)} of a 3x3 block taken from a transform. */
    static double[] blockDiagonalRotation(double[] T) {
        double[] B = new double[36];
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                B[6 * i + j] = T[4 * i + j];
                B[6 * (i + 3) + j + 3] = T[4 * i + j];
            }
        }
        return B;
    }

    /** {@code [[I, 0], [-[p], I]]} for the position {@code p} of a transform. */
    static double[] pointShift(double[] T) {
        double px = T[3], py = T[7], pz = T[11];
        double[] S = new double[36];
        for (int i = 0; i < 6; i++) {
            S[7 * i] = 1;
        }
        double[] minusHatP = {0, pz, -py, -pz, 0, px, py, -px, 0};
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                S[6 * (i + 3) + j] = minusHatP[3 * i + j];
            }
        }
        return S;
    }
}
