// diffkin::ik: the Jacobian at work. Resolved-rate motion (joint_rates: joint velocities from
// a desired twist by damped least squares, with weights, a null-space secondary task and
// joint velocity limits) and numerical inverse kinematics (solve: Levenberg-Marquardt on the
// pose error, joint limits, random restarts; solve_batch: many targets over threads).
// Formulas, citations and examples: docs/ik.md. Conventions (twist order, frames, the pose
// error): spec/CONVENTIONS.md §4 and §12. Uses only the Robot's public API.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "analysis.hpp"
#include "robot.hpp"
#include "thread_pool.hpp"

namespace diffkin {

namespace errc {
/// A secondary task of resolved-rate motion other than centering, manipulability or a
/// gradient (spec/CONVENTIONS.md §9; the Python names).
inline constexpr const char* unknown_secondary = "unknown_secondary";
}  // namespace errc

namespace ik {

using analysis::Rows;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// All six rows of a twist (order wv).
inline Rows all_rows() { return Rows().set(); }

/// The secondary task of joint_rates, carried out in the null space of the primary task:
///   None            no secondary motion
///   Centering       keeps the joints from their limits: descends h(q) = 1/2 sum_i
///                   ((q_i - c_i) / (u_i - l_i))^2, c_i the middle of [l_i, u_i], over the
///                   joints with both limits finite (Liegeois 1977)
///   Manipulability  ascends the manipulability measure (RateOptions::measure and ::task;
///                   descends it for Condition), by analysis::manipulability_gradient
///                   (Yoshikawa 1985)
///   Gradient        descends the user's cost, whose gradient RateOptions::gradient gives
enum class Secondary { None, Centering, Manipulability, Gradient };

inline constexpr Names<Secondary, 4> secondary_names{errc::unknown_secondary,
                                                     {{{Secondary::None, "none"},
                                                       {Secondary::Centering, "centering"},
                                                       {Secondary::Manipulability, "manipulability"},
                                                       {Secondary::Gradient, "gradient"}}}};

inline const char* to_string(Secondary secondary) { return secondary_names.id(secondary); }

/// What joint_rates does. Rows and task weights are in order wv whatever the twist's order.
struct RateOptions {
  Frame frame = Frame::Hybrid;  ///< the frame of the twist and of the Jacobian (spec/CONVENTIONS.md §4)
  Order order = Order::WV;      ///< the order of the twist's halves
  Rows rows = all_rows();       ///< the rows of the twist to track (order wv); the others are free
  /// Damped least squares (Nakamura and Hanafusa 1986) with the damping of Chiaverini (1997):
  /// lambda^2 = (1 - (sigma_min / threshold)^2) max_damping^2 while the smallest singular
  /// value sigma_min of the weighted task Jacobian is below threshold, else 0 (the exact
  /// pseudo-inverse). Units: those of the weighted task Jacobian (m or rad per joint unit).
  double max_damping = 0.05;
  double singular_threshold = 0.05;
  /// Joint weights w_i > 0 (n, empty: all 1): the rates minimise qdot^T W qdot among those
  /// that track the twist, so a heavier joint moves less.
  Eigen::VectorXd joint_weights;
  /// Task weights (order wv, > 0): row r of the twist and of J is scaled by sqrt(weight r),
  /// which sets how metres and radians trade off where the task cannot be tracked exactly.
  Vector6d task_weights = Vector6d::Ones();
  Secondary secondary = Secondary::None;
  double gain = 1.0;  ///< k >= 0: the secondary motion is -k N W^-1 grad h (N the null-space projector)
  /// For Centering: n x 2 limits (lower, upper); empty: the robot's joint limits.
  Eigen::MatrixXd limits;
  /// For Manipulability: the measure and its task (rows, frame, characteristic length).
  analysis::Measure measure = analysis::Measure::Yoshikawa;
  analysis::Task manipulability_task = analysis::Task();
  /// For Gradient: writes grad h(q) (n values) of the cost h to descend into its second argument.
  std::function<void(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> gradient)> gradient;
  /// Joint velocity limits (n, > 0, rad/s or m/s; empty: none). Where a rate would exceed
  /// its limit, every rate is scaled by the same factor, so the motion keeps its direction.
  Eigen::VectorXd velocity_limits;
};

/// What joint_rates found besides the rates.
struct RateReport {
  double sigma_min = 0.0;  ///< the smallest singular value of the weighted task Jacobian (of min(k, n))
  double damping = 0.0;    ///< the damping lambda used (0: the exact pseudo-inverse)
  int rank = 0;            ///< singular values above 1e-9 sigma_1: the directions the null space excludes
  double scale = 1.0;      ///< the factor the velocity limits applied (1: none)
};

/// What solve does. Rows and task weights are in order wv.
struct IkOptions {
  /// The frame of the pose error e and of the Jacobian the iteration uses (spec/CONVENTIONS.md §12):
  ///   Body    e = log(T^-1 T_target), with Jb (the SE(3) log in end-effector coordinates)
  ///   Space   e = log(T_target T^-1), with Js
  ///   Hybrid  e = (log(R_target R^T), p_target - p), with Jh (world axes at the end effector)
  Frame frame = Frame::Body;
  /// The rows of the error to drive to zero (order wv): all six for a pose, the linear rows
  /// for a position (with Frame::Hybrid, whose linear rows are the position difference).
  Rows rows = all_rows();
  /// Convergence: the selected rows of the rotation vector and the position difference, in
  /// end-effector axes (Body) or world axes (Space, Hybrid), have norms within these.
  double position_tolerance = 1e-6;  ///< m
  double rotation_tolerance = 1e-6;  ///< rad
  int max_iterations = 100;  ///< Levenberg-Marquardt steps of one attempt (>= 1)
  int max_restarts = 100;    ///< random restarts after the attempt from q0 (>= 0)
  /// Iterations over which an attempt must have reduced its error by a tenth, else it has
  /// stalled and the next attempt starts.
  int stall_iterations = 10;
  std::uint64_t seed = 0;  ///< the random restarts' generator (solve_batch: target i takes a stream of its own)
  /// n x 2 joint limits (lower, upper) that every iterate respects; empty: the robot's. An
  /// infinite bound is no limit; restarts draw unlimited revolute joints from [-pi, pi] and
  /// unlimited prismatic ones from [-1, 1] m.
  Eigen::MatrixXd limits;
  /// The damping bias w_N of Sugihara (2011): each step solves (J^T W J + (E + w_N) I) dq =
  /// J^T W e with E = e^T W e / 2, so the damping falls with the error (>= 0). Sugihara takes
  /// 1e-3; that holds the steps short along directions with sigma^2 below it, and 4% of UR5
  /// targets near a singular configuration (sigma_min ~ 1e-3) then stalled in every attempt.
  double damping = 1e-8;
  Vector6d task_weights = Vector6d::Ones();  ///< W (order wv, > 0)
};

/// The outcome of one solve. When converged is false, q is the closest configuration found
/// (the smallest max(position / position_tolerance, rotation / rotation_tolerance) of the
/// selected rows over every iterate of every attempt) and the errors are its own.
struct IkResult {
  bool converged = false;
  int iterations = 0;          ///< Levenberg-Marquardt steps of all attempts together
  int restart = 0;             ///< the attempt q comes from: 0 from q0, k the k-th random restart
  double position_error = 0.0; ///< m: |p_target - p(q)|, whatever the rows
  double rotation_error = 0.0; ///< rad: the angle of R(q)^T R_target, whatever the rows
  Eigen::VectorXd q;           ///< n joint values, within the limits
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();  ///< T_w_e(q), the pose reached
};

/// Buffers of joint_rates and solve for one Robot, so that neither allocates. One workspace
/// belongs to one thread at a time.
class IkWorkspace {
 public:
  explicit IkWorkspace(const Robot& robot)
      : analysis(robot),
        J(6, robot.dof()),
        W(6, robot.dof()),
        q(robot.dof()),
        step(robot.dof()),
        best_q(robot.dof()),
        gradient(robot.dof()),
        root_weights(robot.dof()),
        lower(robot.dof()),
        upper(robot.dof()),
        draw_lower(robot.dof()),
        draw_upper(robot.dof()),
        dof_(robot.dof()) {}

  /// The number of joint variables of the robot it was made for.
  int dof() const { return dof_; }

  analysis::AnalysisWorkspace analysis;  ///< its kinematics workspace serves fk and jacobian
  Matrix6Xd J;                           ///< the Jacobian, 6 x n
  Matrix6Xd W;                           ///< the weighted task rows of J (k x n in the top rows)
  Eigen::VectorXd q, step, best_q, gradient, root_weights;
  Eigen::VectorXd lower, upper;            ///< the limits in force
  Eigen::VectorXd draw_lower, draw_upper;  ///< the box the restarts draw from

 private:
  int dof_;
};

namespace detail {

using analysis::detail::check_joint_vector;
using analysis::detail::check_shape;

/// A finite number >= 0 (strictly > 0 when positive), or Error naming `what`.
inline void check_number(double x, const char* what, bool positive) {
  if (!std::isfinite(x)) {
    std::ostringstream msg;
    msg << what << ": expected a finite number, got " << x;
    throw Error(errc::non_finite, msg.str());
  }
  if (positive ? x <= 0.0 : x < 0.0) {
    std::ostringstream msg;
    msg << what << ": expected a " << (positive ? "positive" : "non-negative") << " number, got " << x;
    throw Error(errc::out_of_range, msg.str());
  }
}

/// An optional vector of n positive numbers (empty: absent).
inline void check_positive_vector(const Eigen::VectorXd& x, int n, const char* what) {
  if (x.size() == 0) return;
  if (x.size() != n) {
    std::ostringstream msg;
    msg << what << ": expected " << n << " values, got " << x.size();
    throw Error(errc::wrong_shape, msg.str());
  }
  for (int i = 0; i < n; ++i) {
    if (!(std::isfinite(x[i]) && x[i] > 0.0)) {
      check_number(x[i], (std::string(what) + "[" + std::to_string(i) + "]").c_str(), true);
    }
  }
}

inline void check_task_weights(const Vector6d& w) {
  for (int r = 0; r < 6; ++r) {
    if (!(std::isfinite(w[r]) && w[r] > 0.0))
      check_number(w[r], ("task_weights[" + std::to_string(r) + "]").c_str(), true);
  }
}

inline void check_workspace(const Robot& robot, const IkWorkspace& ws) {
  if (ws.dof() != robot.dof()) {
    std::ostringstream msg;
    msg << "workspace: made for a robot with " << ws.dof() << " joint variables, this robot has " << robot.dof();
    throw Error(errc::wrong_shape, msg.str());
  }
}

/// The limits in force into ws.lower and ws.upper, per joint variable k: `limits` (n x 2)
/// or, when empty, the robot's (variable_lower, variable_upper); and the box restarts draw
/// from into ws.draw_lower, ws.draw_upper (by variable_type where a bound is infinite).
/// Throws Error(wrong_shape, non_finite: NaN, out_of_range: lower > upper).
inline void load_limits(const Robot& robot, const Eigen::MatrixXd& limits, IkWorkspace& ws) {
  const int n = robot.dof();
  if (limits.size() != 0) check_shape(limits.rows(), limits.cols(), n, 2, "limits");
  for (int k = 0; k < n; ++k) {
    const double lower = limits.size() ? limits(k, 0) : robot.variable_lower(k);
    const double upper = limits.size() ? limits(k, 1) : robot.variable_upper(k);
    if (std::isnan(lower) || std::isnan(upper)) {
      throw Error(errc::non_finite, "limits[" + std::to_string(k) + "]: contains NaN");
    }
    if (lower > upper) {
      std::ostringstream msg;
      msg << "limits[" << k << "]: expected lower <= upper, got [" << lower << ", " << upper << "]";
      throw Error(errc::out_of_range, msg.str());
    }
    ws.lower[k] = lower;
    ws.upper[k] = upper;
    const double range = robot.variable_type(k) == JointType::Prismatic ? 1.0 : analysis::kPi;
    double draw_lower = std::isfinite(lower) ? lower : -range;
    double draw_upper = std::isfinite(upper) ? upper : range;
    if (!std::isfinite(lower)) draw_lower = std::min(draw_lower, draw_upper);
    if (!std::isfinite(upper)) draw_upper = std::max(draw_upper, draw_lower);
    ws.draw_lower[k] = draw_lower;
    ws.draw_upper[k] = draw_upper;
  }
}

/// SplitMix64 (Steele, Lea and Flood 2014): a small, fast generator with a 64-bit state,
/// enough to draw restarts; also mixes a seed and a target index into a stream of its own.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// A uniform number in [0, 1) from the top 53 bits.
inline double unit_uniform(std::uint64_t& state) { return double(splitmix64(state) >> 11) * 0x1.0p-53; }

/// The rotation vector and the position difference from T to T_target, in end-effector axes
/// (Body) or world axes (Space, Hybrid): what the tolerances measure.
inline Vector6d geometric_error(const Eigen::Matrix4d& T, const Eigen::Matrix4d& T_target, Frame frame) {
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>(), R_target = T_target.topLeftCorner<3, 3>();
  const Eigen::Vector3d dp = T_target.topRightCorner<3, 1>() - T.topRightCorner<3, 1>();
  Vector6d e;
  if (frame == Frame::Body) {
    e.segment<3>(ANGULAR) = so3::log(R.transpose() * R_target);
    e.segment<3>(LINEAR) = R.transpose() * dp;
  } else {
    e.segment<3>(ANGULAR) = so3::log(R_target * R.transpose());
    e.segment<3>(LINEAR) = dp;
  }
  return e;
}

/// The pose error of IkOptions::frame (order wv), the twist that takes T to T_target, from
/// the geometric error g of the same frame without a second rotation log: the SE(3) log of
/// X = (R_X, p_X) is (omega, V^-1(omega) p_X) with omega = log R_X (se3::log), and
///   Body   X = T^-1 T_target:  R_X = R^T R_target, p_X = R^T (p_target - p), the linear part of g
///   Space  X = T_target T^-1:  R_X = R_target R^T, p_X = p_target - R_X p
///   Hybrid e = g.
inline Vector6d pose_error(const Vector6d& g, const Eigen::Matrix4d& T, const Eigen::Matrix4d& T_target, Frame frame) {
  if (frame == Frame::Hybrid) return g;
  const Eigen::Vector3d w = g.segment<3>(ANGULAR);
  const Eigen::Vector3d p_X =
      frame == Frame::Body ? Eigen::Vector3d(g.segment<3>(LINEAR))
                           : Eigen::Vector3d(T_target.topRightCorner<3, 1>() - T_target.topLeftCorner<3, 3>() *
                                                                                   T.topLeftCorner<3, 3>().transpose() *
                                                                                   T.topRightCorner<3, 1>());
  const double t2 = w.squaredNorm(), t = std::sqrt(t2);
  // V^-1 = I - [w]/2 + k [w]^2, k = (1 - (t/2) cot(t/2)) / t^2, as se3::log.
  const double k = t < 1e-2 ? 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 + t2 * t2 * t2 / 1209600.0
                            : (1.0 - 0.5 * t / std::tan(0.5 * t)) / t2;
  Vector6d e;
  e.segment<3>(ANGULAR) = w;
  e.segment<3>(LINEAR) = p_X - 0.5 * w.cross(p_X) + k * w.cross(w.cross(p_X));
  return e;
}

/// |x| without overflow or underflow of the squares, for errors of any size.
inline double safe_norm(double a, double b, double c) { return std::hypot(std::hypot(a, b), c); }

/// max(|selected linear rows| / position tolerance, |selected angular rows| / rotation
/// tolerance): at most 1 when converged.
inline double error_score(const Vector6d& e, const IkOptions& options) {
  double linear[3], angular[3];
  for (int r = 0; r < 3; ++r) {
    angular[r] = options.rows.test(ANGULAR + r) ? e[ANGULAR + r] : 0.0;
    linear[r] = options.rows.test(LINEAR + r) ? e[LINEAR + r] : 0.0;
  }
  return std::max(safe_norm(linear[0], linear[1], linear[2]) / options.position_tolerance,
                  safe_norm(angular[0], angular[1], angular[2]) / options.rotation_tolerance);
}

inline void check_ik_options(const IkOptions& options) {
  if (options.rows.none())
    throw Error(errc::unknown_part, "rows: expected at least one row of the pose error, got none");
  check_number(options.position_tolerance, "position_tolerance", true);
  check_number(options.rotation_tolerance, "rotation_tolerance", true);
  check_number(options.damping, "damping", false);
  check_task_weights(options.task_weights);
  if (options.max_iterations < 1 || options.max_restarts < 0 || options.stall_iterations < 1) {
    std::ostringstream msg;
    msg << "iterations: expected max_iterations >= 1, max_restarts >= 0 and stall_iterations >= 1, got "
        << options.max_iterations << ", " << options.max_restarts << " and " << options.stall_iterations;
    throw Error(errc::out_of_range, msg.str());
  }
}

/// T_target as a rigid transform, or Error(non_finite, not_rigid) naming `what`.
inline void check_target(const Eigen::Matrix4d& T_target, const std::string& what) { se3::check_rigid(T_target, what); }

/// One solve after the checks: the limits are in ws, q0 has been read.
inline void solve_checked(const Robot& robot, const Eigen::Matrix4d& T_target,
                          const Eigen::Ref<const Eigen::VectorXd>& q0, const IkOptions& options, std::uint64_t seed,
                          IkWorkspace& ws, IkResult& result) {
  const int n = robot.dof();
  int rows_of[6];
  double root_weight[6];
  int k = 0;
  for (int r = 0; r < 6; ++r) {
    if (!options.rows.test(r)) continue;
    rows_of[k] = r;
    root_weight[k++] = std::sqrt(options.task_weights[r]);
  }
  using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
  TaskMatrix A(k, k);
  TaskVector e_task(k), y(k);
  Eigen::LLT<TaskMatrix> llt(k);
  std::uint64_t rng = seed;
  Workspace& kinematics = ws.analysis.kinematics;
  double best_score = std::numeric_limits<double>::infinity();
  result.q.resize(n);
  result.converged = false;
  result.iterations = 0;
  result.restart = 0;
  ws.best_q = ws.q = q0.cwiseMax(ws.lower).cwiseMin(ws.upper);
  for (int attempt = 0; attempt <= options.max_restarts && !result.converged; ++attempt) {
    if (attempt > 0) {
      for (int j = 0; j < n; ++j)
        ws.q[j] = ws.draw_lower[j] + unit_uniform(rng) * (ws.draw_upper[j] - ws.draw_lower[j]);
    }
    double window_start = std::numeric_limits<double>::infinity();
    for (int iteration = 0;; ++iteration) {
      robot.jacobian(ws.q, options.frame, kinematics, ws.J);
      const Eigen::Matrix4d T = kinematics.end_effector();
      const Vector6d g = geometric_error(T, T_target, options.frame);
      const double score = error_score(g, options);
      if (score < best_score) {
        best_score = score;
        ws.best_q = ws.q;
        result.restart = attempt;
      }
      if (score <= 1.0) {
        result.converged = true;
        break;
      }
      if (iteration == options.max_iterations) break;
      // Stalled: the error has not fallen by a tenth over the last stall_iterations steps.
      if (iteration % options.stall_iterations == 0) {
        if (score > 0.9 * window_start) break;
        window_start = score;
      }
      const Vector6d e = pose_error(g, T, T_target, options.frame);
      double E = 0.0;
      for (int t = 0; t < k; ++t) {
        e_task[t] = root_weight[t] * e[rows_of[t]];
        E += 0.5 * e_task[t] * e_task[t];
        ws.W.row(t) = root_weight[t] * ws.J.row(rows_of[t]);
      }
      // (J^T W J + lambda I)^-1 J^T W e = J~^T (J~ J~^T + lambda I)^-1 e~, a k x k system.
      const double lambda = E + options.damping;
      A.noalias() = ws.W.topRows(k) * ws.W.topRows(k).transpose();
      A.diagonal().array() += lambda;
      llt.compute(A);
      y = llt.solve(e_task);
      ws.step.noalias() = ws.W.topRows(k).transpose() * y;
      ++result.iterations;
      if (!ws.step.allFinite() || ws.step.cwiseAbs().maxCoeff() < 1e-14) break;  // nothing left to gain here
      ws.q = (ws.q + ws.step).cwiseMax(ws.lower).cwiseMin(ws.upper);
    }
  }
  result.q = ws.best_q;
  result.T = robot.fk(result.q, kinematics);
  const Eigen::Vector3d dp = T_target.topRightCorner<3, 1>() - result.T.topRightCorner<3, 1>();
  result.position_error = safe_norm(dp.x(), dp.y(), dp.z());
  result.rotation_error = so3::log(result.T.topLeftCorner<3, 3>().transpose() * T_target.topLeftCorner<3, 3>()).norm();
}

/// The seed of target `index` of a batch: a stream of its own, whatever the threads.
inline std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t state = seed ^ (0xD1B54A32D192ED03ULL * (index + 1));
  return splitmix64(state);
}

}  // namespace detail

// ----------------------------------------------------------------------------------------
// Resolved-rate motion

/// The joint rates qdot (n) that make the twist V (in options.frame, halves in
/// options.order) at q, by damped least squares on the selected rows:
///   qdot = W_q^-1/2 [ sum_i (u_i . V~) / (sigma_i^2 + lambda^2) sigma_i v_i + N~ z~ ]
/// with J~ = W_x^1/2 J W_q^-1/2 = sum_i sigma_i u_i v_i^T (the weighted task rows),
/// V~ = W_x^1/2 V, lambda from sigma_min (RateOptions::max_damping), N~ = I - sum_{sigma_i >
/// 1e-9 sigma_1} v_i v_i^T the exact projector onto the null space of J~ (so J qdot_N = 0,
/// damping or not), z~ = -gain W_q^-1/2 grad h for the secondary task, then the velocity
/// limits' common scale. Units: V in rad/s and m/s, qdot in rad/s (m/s for prismatic
/// joints). Allocation-free (the user's gradient function aside).
/// Throws Error(q_shape, non_finite: q or V; wrong_shape: V, out, ws or an option's length;
/// out_of_range: a weight, limit, gain or damping out of its range; unknown_part: no rows;
/// wrong_type: a Gradient task without a function; mimic_unsupported: Manipulability on a
/// robot with mimic joints).
template <class Derived>
RateReport joint_rates(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& V, const RateOptions& options, IkWorkspace& ws,
                       const Eigen::MatrixBase<Derived>& qdot_out) {
  auto& qdot = const_cast<Eigen::MatrixBase<Derived>&>(qdot_out);
  const int n = robot.dof();
  detail::check_workspace(robot, ws);
  detail::check_joint_vector(q, n, "q");
  if (V.size() != 6) {
    throw Error(errc::wrong_shape, "twist: expected 6 values, got " + std::to_string(V.size()));
  }
  if (!V.allFinite()) throw Error(errc::non_finite, "twist: contains NaN or infinity");
  if (qdot.size() != n) {
    throw Error(errc::wrong_shape,
                "joint_rates output: expected " + std::to_string(n) + " entries, got " + std::to_string(qdot.size()));
  }
  if (options.rows.none()) throw Error(errc::unknown_part, "rows: expected at least one row of the twist, got none");
  detail::check_number(options.max_damping, "max_damping", false);
  detail::check_number(options.singular_threshold, "singular_threshold", true);
  detail::check_number(options.gain, "gain", false);
  detail::check_positive_vector(options.joint_weights, n, "joint_weights");
  detail::check_positive_vector(options.velocity_limits, n, "velocity_limits");
  detail::check_task_weights(options.task_weights);
  if (options.secondary == Secondary::Gradient && !options.gradient) {
    throw Error(errc::wrong_type, "gradient: the secondary task Gradient needs a gradient function, got none");
  }
  if (options.secondary == Secondary::Centering) detail::load_limits(robot, options.limits, ws);

  robot.jacobian(q, options.frame, ws.analysis.kinematics, ws.J);
  for (int j = 0; j < n; ++j) {
    ws.root_weights[j] = options.joint_weights.size() ? std::sqrt(options.joint_weights[j]) : 1.0;
  }
  // The twist in order wv, and the weighted task rows J~ and V~.
  const int swap = options.order == Order::WV ? 0 : 3;
  Vector6d V_task;
  int k = 0;
  for (int r = 0; r < 6; ++r) {
    if (!options.rows.test(r)) continue;
    const double s = std::sqrt(options.task_weights[r]);
    V_task[k] = s * V[(r + swap) % 6];
    ws.W.row(k++) = s * ws.J.row(r).cwiseQuotient(ws.root_weights.transpose());
  }
  Matrix6d U;
  Vector6d sigma;
  analysis::detail::row_jacobi(ws.W.topRows(k), U, sigma);  // W row i = sigma_i v_i^T
  const int p = std::min(k, n);
  RateReport report;
  report.sigma_min = sigma[p - 1];
  const double ratio = report.sigma_min / options.singular_threshold;
  const double lambda2 = ratio < 1.0 ? (1.0 - ratio * ratio) * options.max_damping * options.max_damping : 0.0;
  report.damping = std::sqrt(lambda2);
  const double rank_floor = analysis::kSingularTolerance * sigma[0];
  ws.step.setZero();
  for (int i = 0; i < p; ++i) {
    const bool kept = sigma[i] > rank_floor && sigma[i] > 0.0;
    report.rank += kept;
    if (!kept && lambda2 == 0.0) continue;  // a lost direction of the exact pseudo-inverse
    double along = 0.0;  // u_i . V~
    for (int t = 0; t < k; ++t) along += U(t, i) * V_task[t];
    ws.step += (along / (sigma[i] * sigma[i] + lambda2)) * ws.W.row(i).transpose();
  }
  if (options.secondary != Secondary::None && options.gain > 0.0) {
    switch (options.secondary) {
      case Secondary::Centering:
        for (int j = 0; j < n; ++j) {
          const double range = ws.upper[j] - ws.lower[j];
          const bool limited = std::isfinite(ws.lower[j]) && std::isfinite(ws.upper[j]) && range > 0.0;
          ws.gradient[j] = limited ? (q[j] - 0.5 * (ws.lower[j] + ws.upper[j])) / (range * range) : 0.0;
        }
        break;
      case Secondary::Manipulability:
        try {
          analysis::manipulability_gradient(robot, q, options.measure, options.manipulability_task, ws.analysis,
                                            ws.gradient);
          if (options.measure != analysis::Measure::Condition) ws.gradient = -ws.gradient;  // ascend
        } catch (const Error& error) {
          if (error.code() != errc::not_differentiable) throw;
          ws.gradient.setZero();  // at a singularity of the measure: no secondary motion
        }
        break;
      case Secondary::Gradient:
        ws.gradient.setZero();
        options.gradient(q, ws.gradient);
        if (!ws.gradient.allFinite()) throw Error(errc::non_finite, "gradient: the function gave NaN or infinity");
        break;
      case Secondary::None:
        break;
    }
    // z~ = -gain W^-1/2 grad h, then its part in the null space of J~.
    ws.gradient = -options.gain * ws.gradient.cwiseQuotient(ws.root_weights);
    for (int i = 0; i < p; ++i) {
      if (sigma[i] <= rank_floor || sigma[i] == 0.0) continue;
      ws.gradient -= (ws.W.row(i).dot(ws.gradient) / (sigma[i] * sigma[i])) * ws.W.row(i).transpose();
    }
    ws.step += ws.gradient;
  }
  qdot = ws.step.cwiseQuotient(ws.root_weights);
  if (options.velocity_limits.size()) {
    for (int j = 0; j < n; ++j) {
      const double speed = std::abs(qdot[j]);
      if (speed > options.velocity_limits[j]) report.scale = std::min(report.scale, options.velocity_limits[j] / speed);
    }
    qdot *= report.scale;
  }
  return report;
}

/// joint_rates into a new vector, with its own workspace.
inline Eigen::VectorXd joint_rates(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& V, const RateOptions& options = {}) {
  IkWorkspace ws(robot);
  Eigen::VectorXd qdot(robot.dof());
  joint_rates(robot, q, V, options, ws, qdot);
  return qdot;
}

// ----------------------------------------------------------------------------------------
// Inverse kinematics

/// The middle of the limits in force (options.limits, else the robot's), 0 for an unlimited
/// joint and the finite bound nearest 0 for a joint limited on one side: the nominal start.
inline Eigen::VectorXd nominal_configuration(const Robot& robot, const Eigen::MatrixXd& limits = Eigen::MatrixXd()) {
  IkWorkspace ws(robot);
  detail::load_limits(robot, limits, ws);
  Eigen::VectorXd q(robot.dof());
  for (int j = 0; j < robot.dof(); ++j) {
    const double lower = ws.lower[j], upper = ws.upper[j];
    q[j] = std::isfinite(lower) && std::isfinite(upper) ? 0.5 * (lower + upper) : std::min(std::max(0.0, lower), upper);
  }
  return q;
}

/// Inverse kinematics of the pose T_w_target (4x4, rigid) from q0 (n): Levenberg-Marquardt
/// (damped Gauss-Newton) on the pose error e of options.frame (spec/CONVENTIONS.md §12),
///   dq = (J~^T J~ + (E + w_N) I)^-1 J~^T e~,  E = e~^T e~ / 2  (Sugihara 2011)
/// over the selected rows (J~ = W^1/2 J, e~ = W^1/2 e), each iterate clamped into the joint
/// limits; an attempt ends when it converges, stalls or spends max_iterations, and the next
/// starts from a configuration drawn uniformly within the limits. q0 is clamped into the
/// limits first. The result is written into `result` (its q resized to n); it always holds
/// finite values: an unreachable target gives converged = false and the closest pose found.
/// Allocation-free once result.q has n entries (options.limits may be given).
/// Throws Error(not_rigid, non_finite: the target; q_shape, non_finite: q0; wrong_shape:
/// ws, limits; out_of_range: a tolerance, weight, count or limits out of range; unknown_part:
/// no rows).
inline void solve(const Robot& robot, const Eigen::Matrix4d& T_w_target, const Eigen::Ref<const Eigen::VectorXd>& q0,
                  const IkOptions& options, IkWorkspace& ws, IkResult& result) {
  detail::check_workspace(robot, ws);
  detail::check_joint_vector(q0, robot.dof(), "q0");
  detail::check_target(T_w_target, "target");
  detail::check_ik_options(options);
  detail::load_limits(robot, options.limits, ws);
  detail::solve_checked(robot, T_w_target, q0, options, options.seed, ws, result);
}

/// solve into a new result, with its own workspace.
inline IkResult solve(const Robot& robot, const Eigen::Matrix4d& T_w_target,
                      const Eigen::Ref<const Eigen::VectorXd>& q0, const IkOptions& options = {}) {
  IkWorkspace ws(robot);
  IkResult result;
  solve(robot, T_w_target, q0, options, ws, result);
  return result;
}

/// N solves at once over `threads` cores of ThreadPool::shared() (0: all): T_targets
/// row-major (N, 4, 4), q0 row-major (N, n), or (n) for all when seeds == 1, results an
/// array of N. Target i draws its restarts from a stream of its own (options.seed and i),
/// so its result does not depend on the threads. Every target is checked before any solve.
/// Throws Error as solve does, naming the target "targets[i]" or "q0[i]".
inline void solve_batch(const Robot& robot, const double* T_targets, std::size_t N, const double* q0, std::size_t seeds,
                        const IkOptions& options, IkResult* results, int threads = 0) {
  const int n = robot.dof();
  detail::check_ik_options(options);
  if (seeds != 1 && seeds != N) {
    std::ostringstream msg;
    msg << "q0: expected 1 or " << N << " starting configurations, got " << seeds;
    throw Error(errc::q_shape, msg.str());
  }
  for (std::size_t i = 0; i < N; ++i) {
    const Eigen::Matrix4d T = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(T_targets + 16 * i);
    detail::check_target(T, "targets[" + std::to_string(i) + "]");
  }
  for (std::size_t s = 0; s < seeds; ++s) {
    detail::check_joint_vector(Eigen::Map<const Eigen::VectorXd>(q0 + n * s, n), n,
                               seeds == 1 ? "q0" : ("q0[" + std::to_string(s) + "]").c_str());
  }
  {
    IkWorkspace probe(robot);
    detail::load_limits(robot, options.limits, probe);  // the limits' errors before any thread starts
  }
  ThreadPool& pool = ThreadPool::shared();
  std::size_t workers = threads > 0 ? std::size_t(threads) : pool.threads();
  workers = std::max<std::size_t>(1, std::min({workers, pool.threads(), N}));
  std::atomic<std::size_t> next{0};
  const auto work = [&](std::size_t) {
    IkWorkspace ws(robot);
    detail::load_limits(robot, options.limits, ws);
    for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < N;) {
      const Eigen::Matrix4d T = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(T_targets + 16 * i);
      const Eigen::Map<const Eigen::VectorXd> start(q0 + (seeds == 1 ? 0 : n * i), n);
      detail::solve_checked(robot, T, start, options, detail::stream_seed(options.seed, i), ws, results[i]);
    }
  };
  if (workers == 1) {
    work(0);
    return;
  }
  pool.run(workers, work);
}

}  // namespace ik
}  // namespace diffkin
