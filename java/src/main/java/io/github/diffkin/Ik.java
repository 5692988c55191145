package io.github.diffkin;

/**
 * Numerical inverse kinematics, as C++'s {@code diffkin::ik::solve} (docs/ik.md,
 * spec/CONVENTIONS.md section 12): Levenberg-Marquardt on the pose error within the joint
 * limits, with random restarts when an attempt stalls.
 *
 * <p>Each step solves {@code (J^T W J + (E + w_N) I) dq = J^T W e} over the selected rows of
 * the pose error {@code e} ({@code E = e^T W e / 2}, Sugihara 2011) in task space, and clamps
 * the iterate into the limits. The pose error of each frame:
 * body {@code log(T^-1 T_target)} with {@code Jb}; space {@code log(T_target T^-1)} with
 * {@code Js}; hybrid {@code (log(R_target R^T), p_target - p)} with {@code Jh}.
 * Resolved-rate motion ({@code joint_rates}) is in C++ and Python only.
 */
public final class Ik {
    private Ik() {}

    /** What {@link #solve} does; the defaults are those of C++ and Python. */
    public static final class Options {
        /** The frame of the pose error and of the Jacobian. */
        public Frame frame = Frame.BODY;
        /** The rows of the error to reach (order wv: 0-2 omega, 3-5 v). */
        public boolean[] rows = {true, true, true, true, true, true};
        /** m: the selected rows of the position difference. */
        public double positionTolerance = 1e-6;
        /** rad: the selected rows of the rotation vector. */
        public double rotationTolerance = 1e-6;
        /** Steps of one attempt (at least 1). */
        public int maxIterations = 100;
        /** Random restarts after the attempt from {@code q0} (at least 0). */
        public int maxRestarts = 100;
        /** Steps over which an attempt must cut its error by a tenth, else it has stalled. */
        public int stallIterations = 10;
        /** The restarts' random stream. */
        public long seed = 0;
        /** {@code dof x 2} limits (lower, upper), or null for the robot's. */
        public double[][] limits = null;
        /** The damping bias {@code w_N}. */
        public double damping = 1e-8;
        /** W, the weights of the six rows (order wv, positive). */
        public double[] taskWeights = {1, 1, 1, 1, 1, 1};
    }

    /**
     * The outcome of one solve: {@code q} within the limits, {@code T} the pose reached
     * (row-major), the errors of the full pose, the steps of all attempts together, and the
     * attempt {@code q} comes from (0: from {@code q0}). When {@code converged} is false,
     * {@code q} is the closest configuration found.
     */
    public record Result(
            boolean converged,
            double[] q,
            double[] T,
            double positionError,
            double rotationError,
            int iterations,
            int restart) {}

    /**
     * Inverse kinematics of the pose {@code T_target} (row-major 4x4, rigid) from {@code q0}.
     *
     * @throws DiffkinException {@code not_rigid}, {@code non_finite}, {@code wrong_shape}
     *                          (the target), {@code q_shape}, {@code non_finite} ({@code q0}),
     *                          {@code out_of_range} (a tolerance, count, weight or limit),
     *                          {@code unknown_part} (no rows), {@code unknown_frame}
     */
    public static Result solve(Robot robot, double[] T_target, double[] q0, Options options) {
        int n = robot.dof();
        Validation.rigid(T_target, "target");
        Validation.q(q0, n);
        checkOptions(options);
        double[][] box = limits(robot, options.limits);
        double[] lower = box[0], upper = box[1], drawLower = box[2], drawUpper = box[3];
        int[] rowOf = new int[6];
        double[] rootWeight = new double[6];
        int k = 0;
        for (int r = 0; r < 6; r++) {
            if (options.rows[r]) {
                rowOf[k] = r;
                rootWeight[k++] = Math.sqrt(options.taskWeights[r]);
            }
        }
        Workspace ws = robot.newWorkspace();
        double[] J = new double[6 * n], W = new double[6 * n], A = new double[36], e = new double[6], y = new double[6];
        double[] q = clamp(q0.clone(), lower, upper), best = q.clone(), T = new double[16], step = new double[n];
        long[] rng = {options.seed};
        double bestScore = Double.POSITIVE_INFINITY;
        int iterations = 0, restart = 0;
        boolean converged = false;
        for (int attempt = 0; attempt <= options.maxRestarts && !converged; attempt++) {
            if (attempt > 0) {
                for (int j = 0; j < n; j++) {
                    q[j] = drawLower[j] + unitUniform(rng) * (drawUpper[j] - drawLower[j]);
                }
            }
            double windowStart = Double.POSITIVE_INFINITY;
            for (int iteration = 0; ; iteration++) {
                robot.jacobian(q, options.frame, ws, J);
                System.arraycopy(ws.T, 0, T, 0, 16); // the pose of that walk
                double score = score(geometricError(T, T_target, options.frame), options);
                if (score < bestScore) {
                    bestScore = score;
                    System.arraycopy(q, 0, best, 0, n);
                    restart = attempt;
                }
                if (score <= 1) {
                    converged = true;
                    break;
                }
                if (iteration == options.maxIterations) {
                    break;
                }
                if (iteration % options.stallIterations == 0) {
                    if (score > 0.9 * windowStart) {
                        break;
                    }
                    windowStart = score;
                }
                poseError(T, T_target, options.frame, e);
                double E = 0;
                for (int t = 0; t < k; t++) {
                    y[t] = rootWeight[t] * e[rowOf[t]];
                    E += 0.5 * y[t] * y[t];
                    for (int j = 0; j < n; j++) {
                        W[t * n + j] = rootWeight[t] * J[rowOf[t] * n + j];
                    }
                }
                double lambda = E + options.damping;
                for (int a = 0; a < k; a++) {
                    for (int b = 0; b <= a; b++) {
                        double s = 0;
                        for (int j = 0; j < n; j++) {
                            s += W[a * n + j] * W[b * n + j];
                        }
                        A[a * k + b] = A[b * k + a] = s + (a == b ? lambda : 0);
                    }
                }
                choleskySolve(A, k, y);
                double largest = 0;
                for (int j = 0; j < n; j++) {
                    double s = 0;
                    for (int t = 0; t < k; t++) {
                        s += W[t * n + j] * y[t];
                    }
                    step[j] = s;
                    largest = Math.max(largest, Math.abs(s));
                }
                iterations++;
                if (!(largest >= 1e-14) || !Double.isFinite(largest)) {
                    break;
                }
                for (int j = 0; j < n; j++) {
                    q[j] = Math.min(Math.max(q[j] + step[j], lower[j]), upper[j]);
                }
            }
        }
        robot.fk(best, ws, T);
        double dx = T_target[3] - T[3], dy = T_target[7] - T[7], dz = T_target[11] - T[11];
        double[] rotation = geometricError(T, T_target, Frame.BODY);
        double angle = Math.sqrt(rotation[0] * rotation[0] + rotation[1] * rotation[1] + rotation[2] * rotation[2]);
        return new Result(converged, best, T, Math.hypot(Math.hypot(dx, dy), dz), angle, iterations, restart);
    }

    /** The middle of the limits (or the robot's), 0 for an unlimited joint: the nominal start. */
    public static double[] nominalConfiguration(Robot robot, double[][] limits) {
        double[][] box = limits(robot, limits);
        double[] q = new double[robot.dof()];
        for (int j = 0; j < q.length; j++) {
            double lower = box[0][j], upper = box[1][j];
            q[j] = Double.isFinite(lower) && Double.isFinite(upper)
                    ? 0.5 * (lower + upper)
                    : Math.min(Math.max(0, lower), upper);
        }
        return q;
    }

    private static void checkOptions(Options options) {
        if (options.frame == null) {
            throw new DiffkinException("unknown_frame", "frame: expected space, body or hybrid, got null");
        }
        Validation.length(options.taskWeights, 6, "taskWeights");
        if (options.rows == null || options.rows.length != 6) {
            throw new DiffkinException("wrong_shape", "rows: expected boolean[6] (order wv)");
        }
        boolean any = false;
        for (boolean r : options.rows) {
            any |= r;
        }
        if (!any) {
            throw new DiffkinException("unknown_part", "rows: expected at least one row of the pose error, got none");
        }
        positive(options.positionTolerance, "positionTolerance");
        positive(options.rotationTolerance, "rotationTolerance");
        for (int r = 0; r < 6; r++) {
            positive(options.taskWeights[r], "taskWeights[" + r + "]");
        }
        Validation.finite(options.damping, "damping");
        if (options.damping < 0
                || options.maxIterations < 1
                || options.maxRestarts < 0
                || options.stallIterations < 1) {
            throw new DiffkinException(
                    "out_of_range",
                    "expected damping >= 0, maxIterations >= 1, maxRestarts >= 0 and "
                            + "stallIterations >= 1, got " + options.damping + ", " + options.maxIterations + ", "
                            + options.maxRestarts + " and " + options.stallIterations);
        }
    }

    private static void positive(double x, String where) {
        Validation.finite(x, where);
        if (x <= 0) {
            throw new DiffkinException("out_of_range", where + ": expected a positive number, got " + x);
        }
    }

    /**
     * lower, upper, and the box restarts draw from ([-pi, pi] or [-1, 1] m where unlimited), one
     * column per joint variable, its range by the variable's type.
     */
    private static double[][] limits(Robot robot, double[][] given) {
        int n = robot.dof();
        double[][] own = robot.variableLimits();
        if (given != null && given.length != n) {
            throw new DiffkinException("wrong_shape", "limits: expected " + n + " rows, got " + given.length);
        }
        double[][] box = new double[4][n];
        for (int j = 0; j < n; j++) {
            double[] row = given == null ? own[j] : given[j];
            if (row == null || row.length != 2) {
                throw new DiffkinException("wrong_shape", "limits[" + j + "]: expected (lower, upper)");
            }
            double lower = row[0], upper = row[1];
            if (Double.isNaN(lower) || Double.isNaN(upper)) {
                throw new DiffkinException("non_finite", "limits[" + j + "]: contains NaN");
            }
            if (lower > upper) {
                throw new DiffkinException(
                        "out_of_range",
                        "limits[" + j + "]: expected lower <= upper, got [" + lower + ", " + upper + "]");
            }
            double range = robot.variableType(j) == JointType.PRISMATIC ? 1 : Math.PI;
            double drawLower = Double.isFinite(lower) ? lower : -range,
                    drawUpper = Double.isFinite(upper) ? upper : range;
            if (!Double.isFinite(lower)) {
                drawLower = Math.min(drawLower, drawUpper);
            }
            if (!Double.isFinite(upper)) {
                drawUpper = Math.max(drawUpper, drawLower);
            }
            box[0][j] = lower;
            box[1][j] = upper;
            box[2][j] = drawLower;
            box[3][j] = drawUpper;
        }
        return box;
    }

    private static double[] clamp(double[] q, double[] lower, double[] upper) {
        for (int j = 0; j < q.length; j++) {
            q[j] = Math.min(Math.max(q[j], lower[j]), upper[j]);
        }
        return q;
    }

    /** SplitMix64 (Steele, Lea and Flood 2014), the C++ solver's generator. */
    private static double unitUniform(long[] state) {
        long z = (state[0] += 0x9E3779B97F4A7C15L);
        z = (z ^ (z >>> 30)) * 0xBF58476D1CE4E5B9L;
        z = (z ^ (z >>> 27)) * 0x94D049BB133111EBL;
        z = z ^ (z >>> 31);
        return (z >>> 11) * 0x1.0p-53;
    }

    private static void poseError(double[] T, double[] T_target, Frame frame, double[] e) {
        double[] inverse = SE3.inverse(T, new double[16]), product = new double[16];
        switch (frame) {
            case BODY -> SE3.log(SE3.multiply(inverse, T_target, product), e);
            case SPACE -> SE3.log(SE3.multiply(T_target, inverse, product), e);
            default -> {
                double[] g = geometricError(T, T_target, Frame.HYBRID);
                System.arraycopy(g, 0, e, 0, 6);
            }
        }
    }

    /** The rotation vector and position difference, in end-effector axes (body) or world axes. */
    private static double[] geometricError(double[] T, double[] T_target, Frame frame) {
        double[] R = new double[9], Rt = new double[9], relative = new double[9], out = new double[6];
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                R[3 * i + j] = T[4 * i + j];
                Rt[3 * i + j] = T_target[4 * i + j];
            }
        }
        double[] dp = {T_target[3] - T[3], T_target[7] - T[7], T_target[11] - T[11]};
        boolean body = frame == Frame.BODY;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                double s = 0;
                for (int m = 0; m < 3; m++) {
                    s += body ? R[3 * m + i] * Rt[3 * m + j] : Rt[3 * i + m] * R[3 * j + m];
                }
                relative[3 * i + j] = s;
            }
        }
        double[] w = SO3.log(relative, new double[3]);
        for (int i = 0; i < 3; i++) {
            out[i] = w[i];
            out[3 + i] = body ? R[i] * dp[0] + R[3 + i] * dp[1] + R[6 + i] * dp[2] : dp[i];
        }
        return out;
    }

    private static double score(double[] e, Options options) {
        double linear = 0, angular = 0;
        for (int r = 0; r < 3; r++) {
            if (options.rows[r]) {
                angular += e[r] * e[r];
            }
            if (options.rows[3 + r]) {
                linear += e[3 + r] * e[3 + r];
            }
        }
        return Math.max(
                Math.sqrt(linear) / options.positionTolerance,
                Math.sqrt(angular) / options.rotationTolerance); // inf past 1e154: never the best
    }

    /** Solves A x = b in place (b becomes x) for the symmetric positive definite k x k A. */
    private static void choleskySolve(double[] A, int k, double[] b) {
        double[] L = new double[k * k];
        for (int i = 0; i < k; i++) {
            for (int j = 0; j <= i; j++) {
                double s = A[i * k + j];
                for (int m = 0; m < j; m++) {
                    s -= L[i * k + m] * L[j * k + m];
                }
                L[i * k + j] = i == j ? Math.sqrt(Math.max(s, Double.MIN_NORMAL)) : s / L[j * k + j];
            }
        }
        for (int i = 0; i < k; i++) {
            double s = b[i];
            for (int m = 0; m < i; m++) {
                s -= L[i * k + m] * b[m];
            }
            b[i] = s / L[i * k + i];
        }
        for (int i = k - 1; i >= 0; i--) {
            double s = b[i];
            for (int m = i + 1; m < k; m++) {
                s -= L[m * k + i] * b[m];
            }
            b[i] = s / L[i * k + i];
        }
    }
}
