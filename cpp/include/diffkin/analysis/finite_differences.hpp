// diffkin::analysis: central differences of FK and of the Jacobian (the references of check),
// their steps, and joint configurations drawn within limits. Formulas: docs/analysis.md.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../error.hpp"
#include "../robot.hpp"
#include "../se3.hpp"
#include "../types.hpp"
#include "detail/common.hpp"
#include "task.hpp"

namespace diffkin {
namespace analysis {

/// True when joint variable k slides: variable_type(k) == Prismatic (spec/CONVENTIONS.md
/// §6.5), whether it is a chain joint or an off-chain leader.
inline std::vector<bool> sliding_joints(const Robot& robot) {
  const int n = robot.dof();
  std::vector<bool> sliding(n);
  for (int k = 0; k < n; ++k) sliding[k] = robot.variable_type(k) == JointType::Prismatic;
  return sliding;
}

/// The central-difference step of each joint variable: kRevoluteStep (rad) or
/// kPrismaticStep (m).
inline Eigen::VectorXd default_steps(const Robot& robot) {
  const std::vector<bool> sliding = sliding_joints(robot);
  Eigen::VectorXd steps(robot.dof());
  for (int k = 0; k < robot.dof(); ++k) steps[k] = sliding[k] ? kPrismaticStep : kRevoluteStep;
  return steps;
}

/// Joint limits, n x 2 (lower, upper; rad or m), checked: an empty matrix gives the defaults
/// [-pi, pi] (revolute, screw) and [-1, 1] m (prismatic), and so does a non-finite bound.
/// Throws Error(wrong_shape, non_finite: NaN, out_of_range: lower > upper).
inline Eigen::MatrixXd sampling_limits(const Robot& robot, const Eigen::MatrixXd& limits) {
  const int n = robot.dof();
  const std::vector<bool> sliding = sliding_joints(robot);
  Eigen::MatrixXd out(n, 2);
  if (limits.size() != 0) detail::check_shape(limits.rows(), limits.cols(), n, 2, "limits");
  for (int k = 0; k < n; ++k) {
    const double range = sliding[k] ? 1.0 : kPi;
    double lower = -range, upper = range;
    if (limits.size() != 0) {
      if (std::isnan(limits(k, 0)) || std::isnan(limits(k, 1))) {
        throw Error(diffkin::errc::non_finite, "limits[" + std::to_string(k) + "]: contains NaN");
      }
      if (limits(k, 0) > limits(k, 1)) {
        std::ostringstream msg;
        msg << "limits[" << k << "]: expected lower <= upper, got [" << limits(k, 0) << ", " << limits(k, 1) << "]";
        throw Error(errc::out_of_range, msg.str());
      }
      if (std::isfinite(limits(k, 0))) lower = limits(k, 0);
      if (std::isfinite(limits(k, 1))) upper = limits(k, 1);
      if (!std::isfinite(limits(k, 0)) && std::isfinite(limits(k, 1))) lower = std::min(lower, upper);
      if (!std::isfinite(limits(k, 1)) && std::isfinite(limits(k, 0))) upper = std::max(upper, lower);
    }
    out(k, 0) = lower;
    out(k, 1) = upper;
  }
  return out;
}

/// A configuration drawn uniformly within the limits (see sampling_limits) by a
/// std::mt19937_64 seeded with `seed`.
inline Eigen::VectorXd random_configuration(const Robot& robot, std::uint64_t seed,
                                            const Eigen::MatrixXd& limits = Eigen::MatrixXd()) {
  const Eigen::MatrixXd box = sampling_limits(robot, limits);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd q(robot.dof());
  for (int k = 0; k < robot.dof(); ++k) q[k] = box(k, 0) + unit(rng) * (box(k, 1) - box(k, 0));
  return q;
}

/// Central differences of FK on SE(3), one column per joint with its step h_i:
///   space   log(T(q + h_i e_i) T(q - h_i e_i)^-1) / 2h_i
///   body    log(T(q - h_i e_i)^-1 T(q + h_i e_i)) / 2h_i
///   hybrid  (the space angular part, (p(q + h_i e_i) - p(q - h_i e_i)) / 2h_i)
/// rows in `order`. The reference of check().
namespace detail {

/// finite_difference_jacobian of the pose pose_of(q) of any frame.
template <class PoseOf>
Matrix6Xd finite_difference_of(const PoseOf& pose_of, const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame,
                               const Eigen::Ref<const Eigen::VectorXd>& steps, Order order) {
  const int n = static_cast<int>(q.size());
  check_joint_vector(steps, n, "steps");
  Matrix6Xd J(6, n);
  for (int i = 0; i < n; ++i) {
    check_positive(steps[i], "steps[i]");
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += steps[i];
    qm[i] -= steps[i];
    const Eigen::Matrix4d Tp = pose_of(qp), Tm = pose_of(qm);
    const double h2 = 2.0 * steps[i];
    if (frame == Frame::Body) {
      J.col(i) = se3::log(se3::inverse(Tm) * Tp) / h2;
    } else {
      J.col(i) = se3::log(Tp * se3::inverse(Tm)) / h2;
      if (frame == Frame::Hybrid) J.col(i).segment<3>(LINEAR) = (Tp - Tm).topRightCorner<3, 1>() / h2;
    }
  }
  if (order == Order::VW) swap_halves_in_place(J);
  return J;
}

}  // namespace detail

inline Matrix6Xd finite_difference_jacobian(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame,
                                            const Eigen::Ref<const Eigen::VectorXd>& steps, Order order = Order::WV) {
  detail::check_joint_vector(q, robot.dof(), "q");
  Workspace ws(robot);
  return detail::finite_difference_of([&](const Eigen::VectorXd& x) { return robot.fk(x, ws); }, q, frame, steps,
                                      order);
}

/// The same for a frame on a link (spec/CONVENTIONS.md §6.7): of its pose frames(q)[link] T_link_frame.
inline Matrix6Xd finite_difference_jacobian(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const FrameOnLink& on, Frame frame,
                                            const Eigen::Ref<const Eigen::VectorXd>& steps, Order order = Order::WV) {
  detail::check_joint_vector(q, robot.dof(), "q");
  Workspace ws(robot);
  const Eigen::Matrix4d X = on.T_link_frame().matrix();
  const auto pose_of = [&](const Eigen::VectorXd& x) { return Eigen::Matrix4d(robot.frames(x, ws).at(on.link()) * X); };
  return detail::finite_difference_of(pose_of, q, frame, steps, order);
}

/// Central differences of the Jacobian along qdot: (J(q + t qdot) - J(q - t qdot)) / 2t.
inline Matrix6Xd finite_difference_jacobian_dot(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                                const Eigen::Ref<const Eigen::VectorXd>& qdot, Frame frame, double t,
                                                Order order = Order::WV) {
  const int n = robot.dof();
  detail::check_joint_vector(q, n, "q");
  detail::check_joint_vector(qdot, n, "qdot");
  detail::check_positive(t, "step");
  Workspace ws(robot);
  Matrix6Xd Jp(6, n), Jm(6, n);
  robot.jacobian(q + t * qdot, frame, ws, Jp, order);
  robot.jacobian(q - t * qdot, frame, ws, Jm, order);
  return (Jp - Jm) / (2.0 * t);
}

/// Central differences of the Jacobian along each joint: block k of the 6 x n^2 result is
/// (J(q + h_k e_k) - J(q - h_k e_k)) / 2h_k, the layout of hessian().
inline Matrix6Xd finite_difference_hessian(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame,
                                           const Eigen::Ref<const Eigen::VectorXd>& steps, Order order = Order::WV) {
  const int n = robot.dof();
  detail::check_joint_vector(q, n, "q");
  detail::check_joint_vector(steps, n, "steps");
  Workspace ws(robot);
  Matrix6Xd H(6, Eigen::Index(n) * n), Jp(6, n), Jm(6, n);
  for (int k = 0; k < n; ++k) {
    detail::check_positive(steps[k], "steps[k]");
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += steps[k];
    qm[k] -= steps[k];
    robot.jacobian(qp, frame, ws, Jp, order);
    robot.jacobian(qm, frame, ws, Jm, order);
    H.middleCols(Eigen::Index(k) * n, n) = (Jp - Jm) / (2.0 * steps[k]);
  }
  return H;
}

}  // namespace analysis
}  // namespace diffkin
