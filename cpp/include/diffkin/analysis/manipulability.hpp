// diffkin::analysis: manipulability measures and their gradients. Formulas: docs/analysis.md.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "../error.hpp"
#include "../robot.hpp"
#include "../se3.hpp"
#include "../types.hpp"
#include "derivatives.hpp"
#include "detail/common.hpp"
#include "task.hpp"

namespace diffkin {
namespace analysis {

namespace detail {

/// The measure of the first k singular values (k = min(rows, joints)).
inline double measure_of(const Vector6d& sigma, int k, Measure measure) {
  if (k < 1 || k > 6) return 0.0;  // never: every task has 1 to 6 rows
  const double largest = sigma[0], smallest = sigma[k - 1];
  switch (measure) {
    case Measure::Yoshikawa: {
      double product = 1.0;
      for (int i = 0; i < k; ++i) product *= sigma[i];
      return product;
    }
    case Measure::Condition:
      return smallest == 0.0 ? std::numeric_limits<double>::infinity() : largest / smallest;
    case Measure::InverseCondition:
      return largest == 0.0 ? 0.0 : smallest / largest;
    case Measure::MinSingularValue:
      return smallest;
    case Measure::Isotropy: {
      if (smallest == 0.0) return 0.0;
      double log_sum = 0.0, sum = 0.0;
      for (int i = 0; i < k; ++i) {
        log_sum += std::log(sigma[i]);
        sum += sigma[i] * sigma[i];
      }
      return std::min(1.0, std::exp(2.0 * log_sum / k) / (sum / k));
    }
  }
  return 0.0;
}

}  // namespace detail

/// The singular values of a k x n task Jacobian A (1 <= k <= 6), descending: k values, the
/// square roots of the eigenvalues of A A^T (so zero beyond n when k > n).
/// Throws Error(wrong_shape, non_finite).
inline Eigen::VectorXd task_singular_values(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  if (A.rows() < 1 || A.rows() > 6 || A.cols() < 1) {
    std::ostringstream msg;
    msg << "task Jacobian: expected 1 to 6 rows and at least one column, got " << A.rows() << " x " << A.cols();
    throw Error(diffkin::errc::wrong_shape, msg.str());
  }
  if (!A.allFinite()) throw Error(diffkin::errc::non_finite, "task Jacobian: contains NaN or infinity");
  Matrix6Xd W(6, A.cols());
  const int k = static_cast<int>(A.rows());
  W.topRows(k) = A;
  Matrix6d U;
  Vector6d sigma;
  detail::row_jacobi(W.topRows(k), U, sigma);
  return sigma.head(k);
}

/// `measure` of any k x n task Jacobian A (1 <= k <= 6, rows of one unit). Allocates a copy.
/// Throws Error(wrong_shape, non_finite).
inline double measure(const Eigen::Ref<const Eigen::MatrixXd>& A, Measure measure) {
  const Eigen::VectorXd s = task_singular_values(A);
  Vector6d sigma = Vector6d::Zero();
  sigma.head(s.size()) = s;
  return detail::measure_of(sigma, static_cast<int>(std::min(A.rows(), A.cols())), measure);
}

/// `measure` of the task rows of a 6 x n Jacobian J (order wv): Part (Translational by
/// default) or explicit Rows, the linear rows divided by the characteristic length (m).
/// Throws Error(wrong_shape, non_finite, out_of_range: length, unknown_part: no rows).
inline double manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J, Measure measure, const Task& task = Task()) {
  detail::check_task(task);
  detail::check_shape(J.rows(), J.cols(), 6, J.cols(), "J");
  if (J.cols() < 1) throw Error(diffkin::errc::wrong_shape, "J: expected at least one column");
  if (!J.allFinite()) throw Error(diffkin::errc::non_finite, "J: contains NaN or infinity");
  Matrix6Xd task_rows(6, J.cols());
  const int k = detail::fill_task(J, task, task_rows);
  return analysis::measure(task_rows.topRows(k), measure);
}

/// manipulability(J, measure, Task(part, Frame::Hybrid, length)).
inline double manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J, Measure measure, Part part,
                             double length = 1.0) {
  return manipulability(J, measure, Task(part, Frame::Hybrid, length));
}

/// `measure` of the robot's task Jacobian at q (task.frame; hybrid by default).
/// Allocation-free. Throws Error(q_shape, non_finite, wrong_shape, out_of_range, unknown_part).
inline double manipulability(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Measure measure,
                             const Task& task, AnalysisWorkspace& ws) {
  detail::check_task(task);
  detail::check_workspace(robot, ws);
  robot.jacobian(q, task.frame, ws.kinematics, ws.J);
  const int k = detail::fill_task(ws.J, task, ws.task);
  Matrix6d U;
  Vector6d sigma;
  detail::row_jacobi(ws.task.topRows(k), U, sigma);
  return detail::measure_of(sigma, std::min(k, robot.dof()), measure);
}

/// The gradient d(measure)/dq (n values) of manipulability(robot, q, measure, task), from
/// d(sigma_i)/dq_j = u_i^T (dA/dq_j) v_i with dA/dq_j the task rows of the Hessian
/// (docs/analysis.md). Allocation-free.
/// Throws Error(not_differentiable) where the measure has no gradient: a zero singular value
/// (at or within 1e-12 sigma_1 of a singularity), or, for
/// Condition, InverseCondition and MinSingularValue, a repeated extreme singular value;
/// and Error(q_shape, non_finite, wrong_shape, out_of_range, unknown_part, mimic_unsupported).
template <class Derived>
void manipulability_gradient(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Measure measure,
                             const Task& task, AnalysisWorkspace& ws, const Eigen::MatrixBase<Derived>& out_) {
  auto& out = const_cast<Eigen::MatrixBase<Derived>&>(out_);
  const int n = robot.dof();
  detail::check_task(task);
  detail::check_workspace(robot, ws);
  if (out.size() != n) {
    std::ostringstream msg;
    msg << "manipulability_gradient output: expected " << n << " entries, got " << out.size();
    throw Error(diffkin::errc::wrong_shape, msg.str());
  }
  robot.jacobian(q, task.frame, ws.kinematics, ws.J);
  hessian(robot, q, task.frame, ws, ws.H);
  const int rows = detail::fill_task(ws.J, task, ws.task);
  Matrix6d U;
  Vector6d sigma;
  detail::row_jacobi(ws.task.topRows(rows), U, sigma);
  const int k = std::min(rows, n);  // the singular values measured
  const double largest = sigma[0], smallest = sigma[k - 1];
  const double gap = kGradientTolerance * largest;
  if (smallest <= gap || largest == 0.0) {
    std::ostringstream msg;
    msg.precision(3);
    msg << "manipulability_gradient: " << to_string(measure)
        << " is not differentiable at q = " << detail::vector_string(q) << ": the smallest singular value " << smallest
        << " is zero (a singular configuration)";
    throw Error(errc::not_differentiable, msg.str());
  }
  const bool extremes =
      measure == Measure::Condition || measure == Measure::InverseCondition || measure == Measure::MinSingularValue;
  if (extremes && k > 1 &&
      (sigma[k - 2] - smallest <= gap || (measure != Measure::MinSingularValue && largest - sigma[1] <= gap))) {
    std::ostringstream msg;
    msg << "manipulability_gradient: " << to_string(measure)
        << " is not differentiable at q = " << detail::vector_string(q) << ": its extreme singular value is repeated";
    throw Error(errc::not_differentiable, msg.str());
  }
  int row_of[6];
  double scale_of[6];
  for (int r = 0, t = 0; r < 6; ++r) {
    if (!task.rows.test(r)) continue;
    row_of[t] = r;
    scale_of[t++] = r >= LINEAR ? 1.0 / task.length : 1.0;
  }
  const double value = detail::measure_of(sigma, k, measure);
  for (int j = 0; j < n; ++j) {
    Vector6d dsigma = Vector6d::Zero();
    for (int i = 0; i < k; ++i) {
      double s = 0.0;
      for (int t = 0; t < rows; ++t) {
        s += U(t, i) * scale_of[t] * ws.H.row(row_of[t]).segment(Eigen::Index(j) * n, n).dot(ws.task.row(i));
      }
      dsigma[i] = s / sigma[i];
    }
    double g = 0.0;
    switch (measure) {
      case Measure::Yoshikawa:
        for (int i = 0; i < k; ++i) g += dsigma[i] / sigma[i];
        g *= value;
        break;
      case Measure::Condition:
        g = (dsigma[0] * smallest - largest * dsigma[k - 1]) / (smallest * smallest);
        break;
      case Measure::InverseCondition:
        g = (dsigma[k - 1] * largest - smallest * dsigma[0]) / (largest * largest);
        break;
      case Measure::MinSingularValue:
        g = dsigma[k - 1];
        break;
      case Measure::Isotropy: {
        double sum = 0.0, dsum = 0.0, dlog = 0.0;
        for (int i = 0; i < k; ++i) {
          sum += sigma[i] * sigma[i];
          dsum += 2.0 * sigma[i] * dsigma[i];
          dlog += 2.0 * dsigma[i] / sigma[i];
        }
        g = value * (dlog / k - dsum / sum);
        break;
      }
    }
    out[j] = g;
  }
}

/// manipulability_gradient into a new vector.
inline Eigen::VectorXd manipulability_gradient(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                               Measure measure, const Task& task = Task()) {
  AnalysisWorkspace ws(robot);
  Eigen::VectorXd out(robot.dof());
  manipulability_gradient(robot, q, measure, task, ws, out);
  return out;
}

}  // namespace analysis
}  // namespace diffkin
