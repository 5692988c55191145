package io.github.diffkin;

import java.util.ArrayList;
import java.util.Collections;
import java.util.List;
import java.util.Locale;

/**
 * The {@code analysis} module: manipulability measures of a Jacobian, its condition number,
 * and {@link #check} (finite-difference verification of Jacobians), with the definitions and
 * results of the C++ and Python {@code analysis} modules (docs/analysis.md).
 *
 * <p>A Jacobian is a row-major 6 x n {@code double[6 * n]} in order {@link Order#WV}, rows
 * {@code (omega, v)}. A task is a {@link Part} of its rows, the linear rows divided by a
 * characteristic length {@code L} (metres, 1 for none): the full Jacobian mixes metres and
 * radians, so its measures change with the unit of length unless {@code L} is given.
 * Every measure is computed from the singular values of the k x n task matrix, by one-sided
 * (Hestenes) Jacobi rotations, as in C++.
 */
public final class Analysis {
    /** Relative tolerance on singular values of a singular task. */
    public static final double SINGULAR_TOLERANCE = 1e-9;
    /** Central-difference step of revolute and screw joints, radians. */
    public static final double REVOLUTE_STEP = 1e-5;
    /** Central-difference step of prismatic joints, metres (FK is affine in them). */
    public static final double PRISMATIC_STEP = 1e-3;

    private Analysis() {}

    /**
     * Manipulability measures of a task matrix A with singular values
     * {@code s_1 >= ... >= s_p}, {@code p = min(k, n)}.
     */
    public enum Measure implements Names.Named {
        /** {@code sqrt(det(A A^T)) = prod s_i} (Yoshikawa 1985). */
        YOSHIKAWA("yoshikawa"),
        /** {@code s_1 / s_p}, infinite at a singularity (Salisbury and Craig 1982). */
        CONDITION("condition"),
        /** {@code s_p / s_1}, in [0, 1] (Klein and Blaho 1987). */
        INVERSE_CONDITION("inverse_condition"),
        /** {@code s_p} (Klein and Blaho 1987). */
        MIN_SINGULAR_VALUE("min_singular_value"),
        /** {@code (prod s_i^2)^(1/p) / (sum s_i^2 / p)}, in [0, 1] (Kim and Khosla 1991). */
        ISOTROPY("isotropy");

        private final String id;

        Measure(String id) {
            this.id = id;
        }

        /** @return the name used in files and in the other languages */
        @Override
        public String id() {
            return id;
        }

        /**
         * @param id a measure's name, for example {@code "isotropy"}
         * @return the measure
         * @throws DiffkinException {@code unknown_measure} for any other name
         */
        public static Measure of(String id) {
            return Names.choice(values(), id, "unknown_measure", "measure");
        }
    }

    /** The rows of a Jacobian (order wv) that form the task. */
    public enum Part implements Names.Named {
        /** The linear rows v (m/s per rad/s), the default. */
        TRANSLATIONAL("translational", new int[] {Twist.LINEAR, Twist.LINEAR + 1, Twist.LINEAR + 2}),
        /** The angular rows omega. */
        ROTATIONAL("rotational", new int[] {Twist.ANGULAR, Twist.ANGULAR + 1, Twist.ANGULAR + 2}),
        /** All six rows: mixes metres and radians; give a characteristic length. */
        FULL("full", new int[] {0, 1, 2, 3, 4, 5});

        private final String id;
        private final int[] rows;

        Part(String id, int[] rows) {
            this.id = id;
            this.rows = rows;
        }

        /** @return the name used in files and in the other languages */
        @Override
        public String id() {
            return id;
        }

        /** @return the rows of this part, ascending, in order wv */
        public int[] rows() {
            return rows.clone();
        }

        /**
         * @param id {@code "translational"}, {@code "rotational"} or {@code "full"}
         * @return the part
         * @throws DiffkinException {@code unknown_part} for any other name
         */
        public static Part of(String id) {
            return Names.choice(values(), id, "unknown_part", "part");
        }
    }

    // ------------------------------------------------------------------------------------
    // Singular values and measures

    /**
     * The singular values of the task matrix of a Jacobian, descending: {@code min(k, n)}
     * values, k the rows of the part.
     *
     * @param J      row-major 6 x n Jacobian, order wv
     * @param n      its columns
     * @param part   the task rows
     * @param length characteristic length (m, &gt; 0) dividing the linear rows; 1 for none
     * @return a new array
     * @throws DiffkinException {@code wrong_shape}, {@code non_finite}, {@code unknown_part},
     *                          {@code out_of_range} (length)
     */
    public static double[] singularValues(double[] J, int n, Part part, double length) {
        double[] sigma = taskSingularValues(J, n, part, length);
        int p = Math.min(part.rows.length, n);
        double[] out = new double[p];
        System.arraycopy(sigma, 0, out, 0, p);
        return out;
    }

    /**
     * A manipulability measure of the task rows of a Jacobian.
     *
     * @param J       row-major 6 x n Jacobian, order wv (for example the hybrid one)
     * @param n       its columns
     * @param measure the measure
     * @param part    the task rows
     * @param length  characteristic length (m, &gt; 0) dividing the linear rows; 1 for none
     * @return the measure; {@link Double#POSITIVE_INFINITY} for the condition number of a
     *         matrix with a zero singular value
     * @throws DiffkinException {@code unknown_measure}, {@code wrong_shape},
     *                          {@code non_finite}, {@code unknown_part}, {@code out_of_range}
     */
    public static double manipulability(double[] J, int n, Measure measure, Part part, double length) {
        if (measure == null) {
            throw new DiffkinException(
                    "unknown_measure",
                    "measure: expected yoshikawa, condition, inverse_condition, min_singular_value or isotropy, got null");
        }
        double[] sigma = taskSingularValues(J, n, part, length);
        return measureOf(sigma, Math.min(part.rows.length, n), measure);
    }

    /**
     * A measure of any k x n task matrix A (1 &lt;= k &lt;= 6), for rows other than a
     * {@link Part}, for example the rows (v_x, v_y) of a planar arm.
     *
     * @param A       row-major k x n
     * @param k       its rows
     * @param n       its columns
     * @param measure the measure
     * @return the measure of the {@code min(k, n)} singular values of A
     * @throws DiffkinException {@code unknown_measure}, {@code wrong_shape}, {@code non_finite}
     */
    public static double measure(double[] A, int k, int n, Measure measure) {
        if (measure == null) {
            throw new DiffkinException("unknown_measure", "measure: expected a measure, got null");
        }
        if (A == null || k < 1 || k > 6 || n < 1 || A.length != k * n) {
            throw new DiffkinException(
                    "wrong_shape",
                    "A: expected a row-major k x n matrix with 1 <= k <= 6, got "
                            + (A == null ? "null" : A.length + " numbers for " + k + " x " + n));
        }
        Validation.finite(A, "A");
        double[][] W = new double[k][n];
        for (int t = 0; t < k; t++) {
            System.arraycopy(A, n * t, W[t], 0, n);
        }
        return measureOf(rowJacobi(W, n), Math.min(k, n), measure);
    }

    /** {@link #manipulability(double[], int, Measure, Part, double)} without a length. */
    public static double manipulability(double[] J, int n, Measure measure, Part part) {
        return manipulability(J, n, measure, part, 1.0);
    }

    /**
     * The condition number {@code s_1 / s_p} of the task rows of a Jacobian.
     *
     * @see #manipulability(double[], int, Measure, Part, double)
     */
    public static double conditionNumber(double[] J, int n, Part part, double length) {
        return manipulability(J, n, Measure.CONDITION, part, length);
    }

    /**
     * A manipulability measure of the robot's Jacobian at q in {@code frame} (hybrid and body
     * give the same values).
     *
     * @throws DiffkinException the codes of {@link Robot#jacobian} and of
     *                          {@link #manipulability(double[], int, Measure, Part, double)}
     */
    public static double manipulability(
            Robot robot, double[] q, Frame frame, Measure measure, Part part, double length) {
        int n = robot.dof();
        double[] J = robot.jacobian(q, frame, Order.WV, robot.newWorkspace(), new double[6 * n]);
        return manipulability(J, n, measure, part, length);
    }

    static double measureOf(double[] sigma, int p, Measure measure) {
        double largest = sigma[0], smallest = sigma[p - 1];
        switch (measure) {
            case YOSHIKAWA: {
                double product = 1;
                for (int i = 0; i < p; i++) {
                    product *= sigma[i];
                }
                return product;
            }
            case CONDITION:
                return smallest == 0 ? Double.POSITIVE_INFINITY : largest / smallest;
            case INVERSE_CONDITION:
                return largest == 0 ? 0 : smallest / largest;
            case MIN_SINGULAR_VALUE:
                return smallest;
            case ISOTROPY: {
                if (smallest == 0) {
                    return 0;
                }
                double logSum = 0, sum = 0;
                for (int i = 0; i < p; i++) {
                    logSum += Math.log(sigma[i]);
                    sum += sigma[i] * sigma[i];
                }
                return Math.min(1.0, Math.exp(2 * logSum / p) / (sum / p));
            }
            default:
                throw new IllegalStateException("measure " + measure);
        }
    }

    /** The k singular values of the task rows (zero beyond n), descending. */
    private static double[] taskSingularValues(double[] J, int n, Part part, double length) {
        if (part == null) {
            throw new DiffkinException("unknown_part", "part: expected translational, rotational or full, got null");
        }
        if (!Double.isFinite(length)) {
            throw new DiffkinException("non_finite", "length: expected a finite number, got " + length);
        }
        if (length <= 0) {
            throw new DiffkinException("out_of_range", "length: expected a positive length in metres, got " + length);
        }
        if (J == null || n < 1 || J.length != 6 * n) {
            throw new DiffkinException(
                    "wrong_shape",
                    "J: expected a row-major 6 x " + n + " matrix (" + 6 * Math.max(n, 0) + " numbers), got "
                            + (J == null ? "null" : J.length + " numbers"));
        }
        Validation.finite(J, "J");
        int k = part.rows.length;
        double[][] W = new double[k][n];
        for (int t = 0; t < k; t++) {
            int r = part.rows[t];
            double scale = r >= Twist.LINEAR ? 1.0 / length : 1.0;
            for (int c = 0; c < n; c++) {
                W[t][c] = scale * J[n * r + c];
            }
        }
        return rowJacobi(W, n);
    }

    /**
     * One-sided (Hestenes) Jacobi on the rows of W (k x n): rotates pairs of rows until they
     * are orthogonal; the singular values are the row norms, sorted descending, zero beyond n.
     */
    static double[] rowJacobi(double[][] W, int n) {
        int k = W.length;
        for (int sweep = 0; sweep < 80; sweep++) {
            boolean rotated = false;
            for (int i = 0; i + 1 < k; i++) {
                for (int j = i + 1; j < k; j++) {
                    double a = 0, b = 0, c = 0;
                    for (int col = 0; col < n; col++) {
                        a += W[i][col] * W[i][col];
                        b += W[j][col] * W[j][col];
                        c += W[i][col] * W[j][col];
                    }
                    if (c == 0 || Math.abs(c) <= 1e-15 * Math.sqrt(a * b)) {
                        continue;
                    }
                    rotated = true;
                    double zeta = (b - a) / (2 * c);
                    double t = (zeta >= 0 ? 1.0 : -1.0) / (Math.abs(zeta) + Math.sqrt(1 + zeta * zeta));
                    double cs = 1 / Math.sqrt(1 + t * t), sn = cs * t;
                    for (int col = 0; col < n; col++) {
                        double x = W[i][col], y = W[j][col];
                        W[i][col] = cs * x - sn * y;
                        W[j][col] = sn * x + cs * y;
                    }
                }
            }
            if (!rotated) {
                break;
            }
        }
        double[] sigma = new double[k];
        for (int i = 0; i < k; i++) {
            double s = 0;
            for (int col = 0; col < n; col++) {
                s += W[i][col] * W[i][col];
            }
            sigma[i] = Math.sqrt(s);
        }
        java.util.Arrays.sort(sigma);
        for (int i = 0; i < k / 2; i++) {
            double x = sigma[i];
            sigma[i] = sigma[k - 1 - i];
            sigma[k - 1 - i] = x;
        }
        for (int i = Math.min(k, n); i < k; i++) {
            sigma[i] = 0;
        }
        return sigma;
    }

    // ------------------------------------------------------------------------------------
    // Finite differences and check

    /** A Jacobian to verify: {@code J(q)}, row-major 6 x n. */
    @FunctionalInterface
    public interface JacobianFunction {
        /**
         * @param q n joint values (a copy)
         * @return row-major 6 x n Jacobian
         */
        double[] jacobian(double[] q);
    }

    /**
     * The central-difference step of each joint variable: {@link #PRISMATIC_STEP} for a
     * prismatic variable ({@link Robot#variableType(int)}), else {@link #REVOLUTE_STEP}.
     *
     * @param robot the robot
     * @return a new array of dof steps
     */
    public static double[] defaultSteps(Robot robot) {
        double[] steps = new double[robot.dof()];
        for (int k = 0; k < steps.length; k++) {
            steps[k] = robot.variableType(k) == JointType.PRISMATIC ? PRISMATIC_STEP : REVOLUTE_STEP;
        }
        return steps;
    }

    /**
     * Central differences of FK on SE(3): column i is {@code log(T(q + h e_i) T(q - h e_i)^-1) / 2h}
     * (space), {@code log(T(q - h e_i)^-1 T(q + h e_i)) / 2h} (body), or the space angular part
     * with {@code (p(q + h e_i) - p(q - h e_i)) / 2h} (hybrid).
     *
     * @param robot the robot
     * @param q     n joint values
     * @param frame the frame
     * @param order the row order
     * @param steps n positive steps (see {@link #defaultSteps})
     * @return a new row-major 6 x n matrix
     * @throws DiffkinException {@code q_shape}, {@code non_finite}, {@code out_of_range} (a step)
     */
    public static double[] finiteDifference(Robot robot, double[] q, Frame frame, Order order, double[] steps) {
        int n = robot.dof();
        Validation.q(q, n);
        if (steps == null || steps.length != n) {
            throw new DiffkinException("q_shape", "steps: expected " + n + " steps");
        }
        Workspace ws = robot.newWorkspace();
        double[] J = new double[6 * n], Tp = new double[16], Tm = new double[16], X = new double[16];
        double[] Xi = new double[16], V = new double[6];
        int rw = order.angular() * n, rv = order.linear() * n;
        for (int i = 0; i < n; i++) {
            double h = steps[i];
            if (!(h > 0) || !Double.isFinite(h)) {
                throw new DiffkinException("out_of_range", "steps[" + i + "]: expected a positive number, got " + h);
            }
            double[] qp = q.clone(), qm = q.clone();
            qp[i] += h;
            qm[i] -= h;
            robot.fk(qp, ws, Tp);
            robot.fk(qm, ws, Tm);
            if (frame == Frame.BODY) {
                SE3.multiply(SE3.inverse(Tm, Xi), Tp, X);
            } else {
                SE3.multiply(Tp, SE3.inverse(Tm, Xi), X);
            }
            SE3.log(X, V);
            if (frame == Frame.HYBRID) {
                V[3] = Tp[3] - Tm[3];
                V[4] = Tp[7] - Tm[7];
                V[5] = Tp[11] - Tm[11];
            }
            for (int r = 0; r < 3; r++) {
                J[rw + r * n + i] = V[r] / (2 * h);
                J[rv + r * n + i] = V[3 + r] / (2 * h);
            }
        }
        return J;
    }

    /** One checked Jacobian in one frame and order: the largest error of each column. */
    public static final class CheckEntry {
        private final Frame frame;
        private final Order order;
        private final double[] errors;
        private final double[] tolerances;
        private final boolean passed;

        CheckEntry(Frame frame, Order order, double[] errors, double[] tolerances) {
            this.frame = frame;
            this.order = order;
            this.errors = errors;
            this.tolerances = tolerances;
            boolean ok = true;
            for (int c = 0; c < errors.length; c++) {
                ok &= errors[c] <= tolerances[c]; // NaN fails
            }
            this.passed = ok;
        }

        /** @return the frame compared with */
        public Frame frame() {
            return frame;
        }

        /** @return the row order compared with */
        public Order order() {
            return order;
        }

        /** @return a copy of the largest |entry - reference| of each column */
        public double[] errors() {
            return errors.clone();
        }

        /** @return a copy of the tolerance of each column */
        public double[] tolerances() {
            return tolerances.clone();
        }

        /** @return whether every column is within its tolerance */
        public boolean passed() {
            return passed;
        }
    }

    /** The result of {@link #check}; {@link #toString()} is a table. */
    public static final class CheckReport {
        private final boolean passed;
        private final double[] q;
        private final double[] steps;
        private final List<CheckEntry> entries;
        private final List<String> matches;

        CheckReport(boolean passed, double[] q, double[] steps, List<CheckEntry> entries, List<String> matches) {
            this.passed = passed;
            this.q = q;
            this.steps = steps;
            this.entries = Collections.unmodifiableList(entries);
            this.matches = Collections.unmodifiableList(matches);
        }

        /** @return whether the check passed */
        public boolean passed() {
            return passed;
        }

        /** @return a copy of the configuration checked */
        public double[] q() {
            return q.clone();
        }

        /** @return a copy of the step of each joint (rad or m) */
        public double[] steps() {
            return steps.clone();
        }

        /** @return one entry per frame (and order) compared */
        public List<CheckEntry> entries() {
            return entries;
        }

        /** @return "frame/order" of each match of a user Jacobian, for example {@code "hybrid/wv"} */
        public List<String> matches() {
            return matches;
        }

        @Override
        public String toString() {
            StringBuilder out = new StringBuilder("diffkin check: " + (passed ? "PASSED" : "FAILED") + " at q = "
                    + java.util.Arrays.toString(q) + "\n");
            for (CheckEntry e : entries) {
                out.append(String.format(
                        Locale.ROOT, "jacobian  %-7s %-3s %-5s", e.frame.id(), e.order.id(), e.passed ? "ok" : "FAIL"));
                for (int c = 0; c < e.errors.length; c++) {
                    out.append(String.format(Locale.ROOT, "  %.1e/%.1e", e.errors[c], e.tolerances[c]));
                }
                out.append('\n');
            }
            for (String match : matches) {
                out.append("the Jacobian checked matches ").append(match).append('\n');
            }
            return out.toString();
        }
    }

    /**
     * Checks the robot's own Jacobians in the three frames (order wv) at q against
     * {@link #finiteDifference}, column by column. Tolerance of column i:
     * {@code 100 (h_i^2 + eps / h_i)(1 + L)}, the {@code h^2} term dropped for prismatic
     * joints, {@code L} the robot's reach at q in metres (the largest of |p| and the linear
     * parts of the space and hybrid Jacobian columns), as in C++ and Python.
     *
     * @param robot the robot
     * @param q     n joint values
     * @return the report
     * @throws DiffkinException {@code q_shape}, {@code non_finite}
     */
    public static CheckReport check(Robot robot, double[] q) {
        return check(robot, q, null, null, Order.WV, 0);
    }

    /**
     * Checks a user's Jacobian function against {@link #finiteDifference}.
     *
     * @param robot     the robot whose FK is differentiated
     * @param q         n joint values
     * @param jacobian  the function to check; null checks the robot's own Jacobians
     * @param frame     the frame the function claims; null compares it with every frame and
     *                  order and passes when one matches ({@link CheckReport#matches()})
     * @param order     the row order the function claims
     * @param tolerance one absolute tolerance for every column, or 0 for the step-tied ones
     * @return the report
     * @throws DiffkinException {@code q_shape}, {@code non_finite}, {@code out_of_range}
     *                          (tolerance &lt; 0), {@code wrong_shape} (the function's result)
     */
    public static CheckReport check(
            Robot robot, double[] q, JacobianFunction jacobian, Frame frame, Order order, double tolerance) {
        int n = robot.dof();
        Validation.q(q, n);
        if (!(tolerance >= 0) || !Double.isFinite(tolerance)) {
            throw new DiffkinException("out_of_range", "tolerance: expected 0 or a positive number, got " + tolerance);
        }
        if (order == null) {
            throw new DiffkinException("unknown_order", "order: expected wv or vw, got null");
        }
        double[] steps = defaultSteps(robot);
        Workspace ws = robot.newWorkspace();
        double scale = 1 + reach(robot, q, ws);
        double[] tolerances = new double[n];
        for (int c = 0; c < n; c++) {
            double h = steps[c];
            boolean curved = h != PRISMATIC_STEP;
            tolerances[c] = tolerance > 0 ? tolerance : 100 * ((curved ? h * h : 0) + Math.ulp(1.0) / h) * scale;
        }
        List<CheckEntry> entries = new ArrayList<>();
        List<String> matches = new ArrayList<>();
        boolean identify = jacobian != null && frame == null;
        double[] user = null;
        if (jacobian != null) {
            user = jacobian.jacobian(q.clone());
            if (user == null || user.length != 6 * n) {
                throw new DiffkinException(
                        "wrong_shape",
                        "jacobian(q): expected a row-major 6 x " + n + " matrix (" + 6 * n + " numbers), got "
                                + (user == null ? "null" : user.length + " numbers"));
            }
        }
        for (Frame f : Frame.values()) {
            for (Order o : Order.values()) {
                boolean wanted = identify
                        || (jacobian == null
                                ? o == Order.WV && (frame == null || f == frame)
                                : f == frame && o == order);
                if (!wanted) {
                    continue;
                }
                double[] actual = user != null ? user : robot.jacobian(q, f, o, ws, new double[6 * n]);
                double[] reference = finiteDifference(robot, q, f, o, steps);
                double[] errors = new double[n];
                for (int c = 0; c < n; c++) {
                    double e = 0;
                    for (int r = 0; r < 6; r++) {
                        double d = Math.abs(actual[n * r + c] - reference[n * r + c]);
                        e = Double.isNaN(d) ? Double.NaN : Math.max(e, d);
                    }
                    errors[c] = e;
                }
                CheckEntry entry = new CheckEntry(f, o, errors, tolerances);
                entries.add(entry);
                if (jacobian != null && entry.passed()) {
                    matches.add(f.id() + "/" + o.id());
                }
            }
        }
        boolean passed = identify ? !matches.isEmpty() : entries.stream().allMatch(CheckEntry::passed);
        return new CheckReport(passed, q.clone(), steps, entries, matches);
    }

    /** The largest of |p| and the linear parts of the space and hybrid Jacobian columns (m). */
    static double reach(Robot robot, double[] q, Workspace ws) {
        int n = robot.dof();
        double[] T = robot.fk(q, ws, new double[16]);
        double reach = Math.sqrt(T[3] * T[3] + T[7] * T[7] + T[11] * T[11]);
        double[] J = new double[6 * n];
        for (Frame f : new Frame[] {Frame.SPACE, Frame.HYBRID}) {
            robot.jacobian(q, f, Order.WV, ws, J);
            for (int c = 0; c < n; c++) {
                double vx = J[3 * n + c], vy = J[4 * n + c], vz = J[5 * n + c];
                reach = Math.max(reach, Math.sqrt(vx * vx + vy * vy + vz * vz));
            }
        }
        return reach;
    }
}
