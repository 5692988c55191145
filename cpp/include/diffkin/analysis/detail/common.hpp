// diffkin::analysis::detail: the helpers the analysis headers share, not API. Input checks
// with their errors, the task rows of a Jacobian, and a one-sided Jacobi SVD of up to six rows.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "../../error.hpp"
#include "../../robot.hpp"
#include "../../se3.hpp"
#include "../../types.hpp"
#include "../task.hpp"

namespace diffkin {
namespace analysis {

namespace detail {

inline std::string vector_string(const Eigen::Ref<const Eigen::VectorXd>& x, int precision = 17) {
  std::ostringstream out;
  out.precision(precision);
  out << "[";
  for (Eigen::Index i = 0; i < x.size(); ++i) out << (i ? ", " : "") << x[i];
  out << "]";
  return out.str();
}

/// q_shape / non_finite checks of a vector of n joint values named `what` (q, qdot).
inline void check_joint_vector(const Eigen::Ref<const Eigen::VectorXd>& x, int n, const char* what) {
  if (x.size() != n) {
    std::ostringstream msg;
    msg << what << ": expected " << n << " joint values, got " << x.size();
    throw Error(diffkin::errc::q_shape, msg.str());
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) {
      std::ostringstream msg;
      msg << what << "[" << i << "]: expected a finite number, got " << x[i];
      throw Error(diffkin::errc::non_finite, msg.str());
    }
  }
}

inline void check_shape(Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows, Eigen::Index want_cols,
                        const char* what) {
  if (rows != want_rows || cols != want_cols) {
    std::ostringstream msg;
    msg << what << ": expected a " << want_rows << " x " << want_cols << " matrix, got " << rows << " x " << cols;
    throw Error(diffkin::errc::wrong_shape, msg.str());
  }
}

inline void check_workspace(const Robot& robot, const AnalysisWorkspace& ws) {
  if (ws.dof() != robot.dof()) {
    std::ostringstream msg;
    msg << "workspace: made for a robot with " << ws.dof() << " joint variables, this robot has " << robot.dof();
    throw Error(diffkin::errc::wrong_shape, msg.str());
  }
}

inline void check_independent(const AnalysisWorkspace& ws, const char* what) {
  if (!ws.independent()) {
    throw Error(errc::mimic_unsupported, std::string(what) +
                                             ": the robot has mimic (follower) joints; the closed form needs one "
                                             "variable per chain joint");
  }
}

/// A positive finite number, or Error(non_finite / out_of_range) naming `what`.
inline void check_positive(double x, const char* what) {
  if (!std::isfinite(x)) {
    std::ostringstream msg;
    msg << what << ": expected a finite number, got " << x;
    throw Error(diffkin::errc::non_finite, msg.str());
  }
  if (x <= 0.0) {
    std::ostringstream msg;
    msg << what << ": expected a positive number, got " << x;
    throw Error(errc::out_of_range, msg.str());
  }
}

inline void check_task(const Task& task) {
  if (task.rows.none()) throw Error(errc::unknown_part, "part: expected at least one row of the Jacobian, got none");
  check_positive(task.length, "length");
}

template <class Derived>
void swap_halves_in_place(Eigen::MatrixBase<Derived>& M) {
  for (Eigen::Index c = 0; c < M.cols(); ++c) {
    for (int r = 0; r < 3; ++r) std::swap(M(r, c), M(r + 3, c));
  }
}

/// The task rows of J (6 x n, order wv) into the top rows of `task`, linear rows divided by
/// the length; returns k.
template <class DerivedJ>
int fill_task(const Eigen::MatrixBase<DerivedJ>& J, const Task& task, Matrix6Xd& out) {
  int k = 0;
  for (int r = 0; r < 6; ++r) {
    if (!task.rows.test(r)) continue;
    const double scale = r >= LINEAR ? 1.0 / task.length : 1.0;
    out.row(k++) = scale * J.row(r);
  }
  return k;
}

/// One-sided (Hestenes) Jacobi on the k rows of W (k <= 6): on return W = Sigma V^T (row i
/// is sigma_i v_i^T), U (top-left k x k) is orthogonal with A = U W, sigma (first k entries)
/// descending; sigma_i = 0 for i >= n. Accurate to high relative precision, allocation-free.
template <class Block>
void row_jacobi(Block&& W, Matrix6d& U, Vector6d& sigma) {
  const int k = static_cast<int>(W.rows()), n = static_cast<int>(W.cols());
  U.setIdentity();
  for (int sweep = 0; sweep < 80; ++sweep) {
    bool rotated = false;
    for (int i = 0; i + 1 < k; ++i) {
      for (int j = i + 1; j < k; ++j) {
        const double a = W.row(i).squaredNorm(), b = W.row(j).squaredNorm(), c = W.row(i).dot(W.row(j));
        if (c == 0.0 || std::abs(c) <= 1e-15 * std::sqrt(a * b)) continue;
        rotated = true;
        const double zeta = (b - a) / (2.0 * c);
        const double t = (zeta >= 0.0 ? 1.0 : -1.0) / (std::abs(zeta) + std::sqrt(1.0 + zeta * zeta));
        const double cs = 1.0 / std::sqrt(1.0 + t * t), sn = cs * t;
        for (int col = 0; col < n; ++col) {
          const double x = W(i, col), y = W(j, col);
          W(i, col) = cs * x - sn * y;
          W(j, col) = sn * x + cs * y;
        }
        for (int r = 0; r < k; ++r) {
          const double x = U(r, i), y = U(r, j);
          U(r, i) = cs * x - sn * y;
          U(r, j) = sn * x + cs * y;
        }
      }
    }
    if (!rotated) break;
  }
  for (int i = 0; i < k; ++i) sigma[i] = W.row(i).norm();
  for (int i = 0; i < k; ++i) {
    int m = i;
    for (int j = i + 1; j < k; ++j) {
      if (sigma[j] > sigma[m]) m = j;
    }
    if (m == i) continue;
    std::swap(sigma[i], sigma[m]);
    W.row(i).swap(W.row(m));
    U.col(i).swap(U.col(m));
  }
  for (int i = std::min(k, n); i < k; ++i) {
    sigma[i] = 0.0;
    W.row(i).setZero();
  }
}

}  // namespace detail

}  // namespace analysis
}  // namespace diffkin
