// diffkin::analysis: velocity and force ellipsoids, and singularity analysis (rank, lost and
// null directions). Formulas: docs/analysis.md.
#pragma once

#include <Eigen/Core>
#include <Eigen/SVD>
#include <algorithm>
#include <limits>
#include <vector>

#include "../error.hpp"
#include "../robot.hpp"
#include "../se3.hpp"
#include "detail/common.hpp"
#include "task.hpp"

namespace diffkin {
namespace analysis {

/// An ellipsoid in the task space of k rows (order wv, in the task's units):
/// axes.col(i) (unit, the left singular vector u_i of the task Jacobian) has half-length
/// lengths[i]: sigma_i for the velocity ellipsoid, 1 / sigma_i (+inf when sigma_i = 0) for
/// the force ellipsoid. Ordered by decreasing sigma_i.
struct Ellipsoid {
  EllipsoidKind kind = EllipsoidKind::Velocity;
  Rows rows;
  Eigen::MatrixXd axes;
  Eigen::VectorXd lengths;
  Eigen::VectorXd singular_values;
};

/// The ellipsoid of the task rows of a 6 x n Jacobian J (order wv).
/// Throws Error(wrong_shape, non_finite, out_of_range, unknown_part).
inline Ellipsoid ellipsoid(const Eigen::Ref<const Eigen::MatrixXd>& J, EllipsoidKind kind, const Task& task = Task()) {
  detail::check_task(task);
  detail::check_shape(J.rows(), J.cols(), 6, J.cols(), "J");
  if (J.cols() < 1) throw Error(diffkin::errc::wrong_shape, "J: expected at least one column");
  if (!J.allFinite()) throw Error(diffkin::errc::non_finite, "J: contains NaN or infinity");
  Matrix6Xd W(6, J.cols());
  const int k = detail::fill_task(J, task, W);
  Matrix6d U;
  Vector6d sigma;
  detail::row_jacobi(W.topRows(k), U, sigma);
  Ellipsoid e;
  e.kind = kind;
  e.rows = task.rows;
  e.axes = U.topLeftCorner(k, k);
  e.singular_values = sigma.head(k);
  e.lengths.resize(k);
  for (int i = 0; i < k; ++i) {
    e.lengths[i] = kind == EllipsoidKind::Velocity ? sigma[i]
                   : sigma[i] == 0.0               ? std::numeric_limits<double>::infinity()
                                                   : 1.0 / sigma[i];
  }
  return e;
}

/// The ellipsoid of the robot's task Jacobian at q (task.frame).
inline Ellipsoid ellipsoid(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, EllipsoidKind kind,
                           const Task& task = Task()) {
  Workspace ws(robot);
  Matrix6Xd J(6, robot.dof());
  robot.jacobian(q, task.frame, ws, J);
  return ellipsoid(J, kind, task);
}

/// What a task Jacobian A (the task rows of J, k x n) loses at a configuration:
/// singular_values: the min(k, n) singular values of A, descending;
/// rank: how many exceed tolerance * sigma_1; singular: rank < min(k, n);
/// lost_directions: 6 x (k - rank), unit task-space directions u (order wv, zero outside the
///   task rows) with u^T A = 0: twists the end effector cannot make;
/// null_directions: n x (n - rank), unit joint velocities with A qdot = 0 (including the
///   self-motions of a redundant robot);
/// joints_involved: the joints that some null direction moves, (N N^T)_ii > 1e-12.
/// Each direction's largest entry is positive.
struct SingularityReport {
  int rank = 0;
  bool singular = false;
  double tolerance = kSingularTolerance;
  Rows rows;
  Eigen::VectorXd singular_values;
  Matrix6Xd lost_directions;
  Eigen::MatrixXd null_directions;
  std::vector<int> joints_involved;
};

namespace detail {
template <class Derived>
void normalise_signs(Eigen::MatrixBase<Derived>& M) {
  for (Eigen::Index c = 0; c < M.cols(); ++c) {
    Eigen::Index r;
    M.col(c).cwiseAbs().maxCoeff(&r);
    if (M(r, c) < 0.0) M.col(c) *= -1.0;
  }
}
}  // namespace detail

/// Singularity analysis of the task rows of a 6 x n Jacobian J (order wv); task.length is
/// not used: rank and null spaces do not depend on units at an exact singularity.
/// Throws Error(wrong_shape, non_finite, unknown_part, out_of_range: tolerance).
inline SingularityReport singularities(const Eigen::Ref<const Eigen::MatrixXd>& J, const Task& task = Task(Part::Full),
                                       double tolerance = kSingularTolerance) {
  detail::check_task(task);
  detail::check_positive(tolerance, "tolerance");
  detail::check_shape(J.rows(), J.cols(), 6, J.cols(), "J");
  if (J.cols() < 1) throw Error(diffkin::errc::wrong_shape, "J: expected at least one column");
  if (!J.allFinite()) throw Error(diffkin::errc::non_finite, "J: contains NaN or infinity");
  const int n = static_cast<int>(J.cols());
  const int k = static_cast<int>(task.rows.count());
  Eigen::MatrixXd A(k, n);
  std::vector<int> row_of;
  for (int r = 0; r < 6; ++r) {
    if (task.rows.test(r)) {
      A.row(static_cast<Eigen::Index>(row_of.size())) = J.row(r);
      row_of.push_back(r);
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  SingularityReport report;
  report.tolerance = tolerance;
  report.rows = task.rows;
  report.singular_values = svd.singularValues();
  const double largest = report.singular_values.size() ? report.singular_values[0] : 0.0;
  for (Eigen::Index i = 0; i < report.singular_values.size(); ++i) {
    if (report.singular_values[i] > tolerance * largest && largest > 0.0) ++report.rank;
  }
  report.singular = report.rank < std::min(k, n);
  Eigen::MatrixXd lost = svd.matrixU().rightCols(k - report.rank);
  detail::normalise_signs(lost);
  report.lost_directions = Matrix6Xd::Zero(6, k - report.rank);
  report.null_directions = svd.matrixV().rightCols(n - report.rank);
  detail::normalise_signs(report.null_directions);
  // Rows of a matrix without columns are not taken: its data pointer is null, and a row's
  // offset from it is undefined behaviour (UndefinedBehaviorSanitizer reports it).
  if (k > report.rank) {
    for (int t = 0; t < k; ++t) report.lost_directions.row(row_of[t]) = lost.row(t);
  }
  if (n > report.rank) {
    for (int i = 0; i < n; ++i) {
      if (report.null_directions.row(i).squaredNorm() > 1e-12) report.joints_involved.push_back(i);
    }
  }
  return report;
}

/// Singularity analysis of the robot's Jacobian at q (task.frame, task.rows; Full rows by default).
inline SingularityReport singularities(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Task& task = Task(Part::Full), double tolerance = kSingularTolerance) {
  Workspace ws(robot);
  Matrix6Xd J(6, robot.dof());
  robot.jacobian(q, task.frame, ws, J);
  return singularities(J, task, tolerance);
}

}  // namespace analysis
}  // namespace diffkin
