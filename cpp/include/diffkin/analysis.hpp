// diffkin::analysis: verification and analysis of differential kinematics. Finite-difference
// checks of the Jacobians (check), equivalence of two descriptions (equivalent), the
// Jacobian's time derivative and the kinematic Hessian, manipulability measures and their
// gradients, velocity and force ellipsoids, singularity analysis, and analytic Jacobians.
// Formulas, citations and examples: docs/analysis.md. Conventions (twist order, frames):
// spec/CONVENTIONS.md. Uses only the Robot's public API.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <bitset>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "jacobian.hpp"
#include "robot.hpp"

namespace diffkin {
namespace analysis {

/// Relative tolerance on singular values below which a direction counts as lost.
inline constexpr double kSingularTolerance = 1e-9;
/// Distance to a representation singularity (|cos pitch|, pi - |phi|) that raises.
inline constexpr double kRepresentationTolerance = 1e-9;
/// Relative gap below which a singular value counts as zero or repeated for gradients.
inline constexpr double kGradientTolerance = 1e-12;
/// Central-difference steps of check(): radians for revolute and screw joints, metres for
/// prismatic joints (FK is affine in a prismatic variable, so its step can be large).
inline constexpr double kRevoluteStep = 1e-5;
inline constexpr double kPrismaticStep = 1e-3;
/// pi.
inline constexpr double kPi = 3.14159265358979323846;

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Manipulability measures of a k x n task Jacobian A with singular values
/// sigma_1 >= ... >= sigma_p, p = min(k, n), lambda_i = sigma_i^2:
///   Yoshikawa         prod sigma_i = sqrt(det(A A^T)) (k <= n)  (Yoshikawa 1985)
///   Condition         sigma_1 / sigma_p, +inf when sigma_p = 0  (Salisbury and Craig 1982)
///   InverseCondition  sigma_p / sigma_1, in [0, 1]             (Klein and Blaho 1987)
///   MinSingularValue  sigma_p                                  (Klein and Blaho 1987)
///   Isotropy          (prod lambda_i)^(1/p) / (sum lambda_i / p), in [0, 1]: the geometric
///                     over the arithmetic mean of the eigenvalues of A A^T (Kim and Khosla 1991)
/// With more task rows than joints (k > n, e.g. the translational rows of a planar arm,
/// whose v_z row is zero) they measure the p = n directions the arm reaches:
/// Yoshikawa is then sqrt(det(A^T A)).
enum class Measure { Yoshikawa, Condition, InverseCondition, MinSingularValue, Isotropy };

/// Which rows of a Jacobian (order wv) form the task: v (Translational, the default, in
/// metres), omega (Rotational, radians) or all six (Full). Full mixes metres and radians:
/// give a characteristic length L, which divides the linear rows (docs/analysis.md).
enum class Part { Translational, Rotational, Full };

/// Orientation coordinates phi of R for analytic Jacobians:
///   RPY   (roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll) (URDF rpy, roboticstoolbox "rpy/zyx")
///   ZYX   (alpha, beta, gamma) with R = Rz(alpha) Ry(beta) Rx(gamma): the same angles as RPY
///         in the reverse order; both are singular at pitch = beta = +-pi/2
///   ExponentialCoordinates  phi = log R, |phi| in [0, pi]; not unique (phi, -phi) at |phi| = pi
///   Quaternion  (w, x, y, z), unit, w >= 0; no singularity
enum class Representation { RPY, ZYX, ExponentialCoordinates, Quaternion };

/// Velocity ellipsoid {J qdot : |qdot| <= 1} or force ellipsoid {F : |J^T F| <= 1}.
enum class EllipsoidKind { Velocity, Force };

inline const char* to_string(Measure measure) {
  switch (measure) {
    case Measure::Yoshikawa:
      return "yoshikawa";
    case Measure::Condition:
      return "condition";
    case Measure::InverseCondition:
      return "inverse_condition";
    case Measure::MinSingularValue:
      return "min_singular_value";
    case Measure::Isotropy:
      return "isotropy";
  }
  return "?";
}

inline const char* to_string(Part part) {
  switch (part) {
    case Part::Translational:
      return "translational";
    case Part::Rotational:
      return "rotational";
    case Part::Full:
      return "full";
  }
  return "?";
}

inline const char* to_string(Representation representation) {
  switch (representation) {
    case Representation::RPY:
      return "rpy";
    case Representation::ZYX:
      return "zyx";
    case Representation::ExponentialCoordinates:
      return "exp";
    case Representation::Quaternion:
      return "quat";
  }
  return "?";
}

inline const char* to_string(EllipsoidKind kind) { return kind == EllipsoidKind::Velocity ? "velocity" : "force"; }
inline const char* to_string(Frame frame) {
  return frame == Frame::Space ? "space" : frame == Frame::Body ? "body" : "hybrid";
}
inline const char* to_string(Order order) { return order == Order::WV ? "wv" : "vw"; }

/// A set of Jacobian rows in order wv: bit r is row r (ANGULAR + 0..2, LINEAR + 0..2).
using Rows = std::bitset<6>;

/// The rows of a Part: LINEAR..LINEAR+2, ANGULAR..ANGULAR+2 or all six.
inline Rows rows_of(Part part) {
  Rows rows;
  for (int r = 0; r < 3; ++r) {
    if (part != Part::Rotational) rows.set(LINEAR + r);
    if (part != Part::Translational) rows.set(ANGULAR + r);
  }
  return rows;
}

/// The task of a manipulability measure, ellipsoid or singularity analysis: the rows of the
/// Jacobian, its frame, and the characteristic length L (m, > 0) that divides the linear
/// rows (L = 1: no scaling). Converts from a Part.
struct Task {
  Rows rows = rows_of(Part::Translational);
  Frame frame = Frame::Hybrid;
  double length = 1.0;

  Task() = default;
  Task(Part part, Frame frame_ = Frame::Hybrid, double length_ = 1.0)  // NOLINT: implicit from Part
      : rows(rows_of(part)), frame(frame_), length(length_) {}
  Task(Rows rows_, Frame frame_ = Frame::Hybrid, double length_ = 1.0) : rows(rows_), frame(frame_), length(length_) {}
};

/// Scratch buffers of the analysis functions for one Robot, so that jacobian_dot, hessian,
/// manipulability and manipulability_gradient allocate nothing. Contents between calls are
/// unspecified; one workspace belongs to one thread at a time.
class AnalysisWorkspace {
 public:
  explicit AnalysisWorkspace(const Robot& robot)
      : kinematics(robot),
        J(6, robot.dof()),
        H(6, robot.dof() * robot.dof()),
        task(6, robot.dof()),
        dof_(robot.dof()),
        independent_(!robot.has_followers()) {}

  /// The number of joint variables of the robot it was made for.
  int dof() const { return dof_; }
  /// False when some chain joint follows another (a mimic joint, Robot::has_followers): then the closed forms of
  /// jacobian_dot, hessian and manipulability_gradient do not apply (mimic_unsupported).
  bool independent() const { return independent_; }

  Workspace kinematics;  ///< for robot.fk and robot.jacobian
  Matrix6Xd J;           ///< a 6 x n Jacobian
  Matrix6Xd H;           ///< a 6 x n^2 Hessian
  Matrix6Xd task;        ///< the rows of a task Jacobian (k x n in the top rows)

 private:
  int dof_;
  bool independent_;
};

namespace detail {

/// ad(A) B = [A, B] for twists in order wv: (wA x wB, vA x wB + wA x vB).
inline Vector6d ad_times(const Vector6d& A, const Vector6d& B) {
  Vector6d out;
  const Eigen::Vector3d wA = A.segment<3>(ANGULAR), vA = A.segment<3>(LINEAR);
  const Eigen::Vector3d wB = B.segment<3>(ANGULAR), vB = B.segment<3>(LINEAR);
  out.segment<3>(ANGULAR) = wA.cross(wB);
  out.segment<3>(LINEAR) = vA.cross(wB) + wA.cross(vB);
  return out;
}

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

// ----------------------------------------------------------------------------------------
// Jacobian time derivative and kinematic Hessian

/// dJ/dt at (q, qdot) in `frame`, rows in `order`, written into out (6 x n), in closed form
/// (Park 1994; Lynch and Park 2017, §5.1; docs/analysis.md):
///   space   dJs_i/dt = ad(sum_{k<i} Js_k qdot_k) Js_i
///   body    dJb_i/dt = ad(Jb_i) sum_{k>i} Jb_k qdot_k
///   hybrid  dJh/dt = [[I, 0], [-[p], I]] dJs/dt + [[0, 0], [-[pdot], 0]] Js,  pdot = Jh_v qdot
/// with ad(w, v) = [[ [w], 0 ], [ [v], [w] ]]. Units: the Jacobian's per second (qdot in
/// rad/s or m/s). Allocation-free.
/// Throws Error(q_shape, non_finite: q or qdot; wrong_shape: out or ws; mimic_unsupported).
template <class Derived>
void jacobian_dot(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& qdot, Frame frame, AnalysisWorkspace& ws,
                  const Eigen::MatrixBase<Derived>& out_, Order order = Order::WV) {
  auto& out = const_cast<Eigen::MatrixBase<Derived>&>(out_);
  const int n = robot.dof();
  detail::check_workspace(robot, ws);
  detail::check_joint_vector(q, n, "q");
  detail::check_joint_vector(qdot, n, "qdot");
  detail::check_shape(out.rows(), out.cols(), 6, n, "jacobian_dot output");
  detail::check_independent(ws, "jacobian_dot");
  if (frame == Frame::Body) {
    robot.jacobian(q, Frame::Body, ws.kinematics, out);
    Vector6d later = Vector6d::Zero();  // sum_{k>i} Jb_k qdot_k
    for (int i = n - 1; i >= 0; --i) {
      const Vector6d Jb_i = out.col(i);
      out.col(i) = detail::ad_times(Jb_i, later);
      later += Jb_i * qdot[i];
    }
  } else {
    robot.jacobian(q, Frame::Space, ws.kinematics, out);
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), pdot = Eigen::Vector3d::Zero();
    if (frame == Frame::Hybrid) {
      p = robot.fk(q, ws.kinematics).topRightCorner<3, 1>();
      Vector6d V_space = Vector6d::Zero();
      for (int i = 0; i < n; ++i) V_space += out.col(i) * qdot[i];
      pdot = V_space.segment<3>(LINEAR) - p.cross(V_space.segment<3>(ANGULAR));
    }
    Vector6d earlier = Vector6d::Zero();  // sum_{k<i} Js_k qdot_k
    for (int i = 0; i < n; ++i) {
      const Vector6d Js_i = out.col(i);
      Vector6d d = detail::ad_times(earlier, Js_i);
      if (frame == Frame::Hybrid) {
        d.segment<3>(LINEAR) += -p.cross(d.segment<3>(ANGULAR)) + Eigen::Vector3d(Js_i.segment<3>(ANGULAR)).cross(pdot);
      }
      out.col(i) = d;
      earlier += Js_i * qdot[i];
    }
  }
  if (order == Order::VW) detail::swap_halves_in_place(out);
}

/// jacobian_dot into a new 6 x n matrix.
inline Matrix6Xd jacobian_dot(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& qdot, Frame frame, Order order = Order::WV) {
  AnalysisWorkspace ws(robot);
  Matrix6Xd out(6, robot.dof());
  jacobian_dot(robot, q, qdot, frame, ws, out, order);
  return out;
}

/// The kinematic Hessian in `frame`, rows in `order`: out is 6 x n^2 and its k-th 6 x n
/// block, out.middleCols(k * n, n), is H[k] = dJ/dq_k, so that column i of block k is
/// d(J_i)/dq_k and dJ/dt = sum_k H[k] qdot_k. In closed form (docs/analysis.md):
///   space   dJs_i/dq_k = ad(Js_k) Js_i for k < i, else 0
///   body    dJb_i/dq_k = ad(Jb_i) Jb_k for k > i, else 0
///   hybrid  dJh_i/dq_k = [[I, 0], [-[p], I]] dJs_i/dq_k + (0, w_i x v_k) with (w_i, v_k) from Jh
/// Allocation-free. Throws Error(q_shape, non_finite, wrong_shape, mimic_unsupported).
template <class Derived>
void hessian(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame, AnalysisWorkspace& ws,
             const Eigen::MatrixBase<Derived>& out_, Order order = Order::WV) {
  auto& out = const_cast<Eigen::MatrixBase<Derived>&>(out_);
  const int n = robot.dof();
  detail::check_workspace(robot, ws);
  detail::check_joint_vector(q, n, "q");
  detail::check_shape(out.rows(), out.cols(), 6, Eigen::Index(n) * n, "hessian output");
  detail::check_independent(ws, "hessian");
  if (frame == Frame::Body) {
    // Block 0 (dJb/dq_0) is zero: it holds Jb until the end.
    robot.jacobian(q, Frame::Body, ws.kinematics, out.middleCols(0, n));
    for (int k = 1; k < n; ++k) {
      for (int i = 0; i < n; ++i) {
        out.col(k * n + i) = i < k ? detail::ad_times(out.col(i), out.col(k)) : Vector6d::Zero();
      }
    }
    out.middleCols(0, n).setZero();
  } else {
    // Block n-1 holds Js: dJs/dq_{n-1} is zero, and the hybrid block n-1 needs only Js.
    const Eigen::Index last = Eigen::Index(n - 1) * n;
    robot.jacobian(q, Frame::Space, ws.kinematics, out.middleCols(last, n));
    const bool hybrid = frame == Frame::Hybrid;
    const Eigen::Vector3d p =
        hybrid ? Eigen::Vector3d(robot.fk(q, ws.kinematics).topRightCorner<3, 1>()) : Eigen::Vector3d::Zero();
    for (int k = 0; k + 1 < n; ++k) {
      const Vector6d Js_k = out.col(last + k);
      const Eigen::Vector3d v_k = Js_k.segment<3>(LINEAR) - p.cross(Js_k.segment<3>(ANGULAR));  // hybrid
      for (int i = 0; i < n; ++i) {
        const Vector6d Js_i = out.col(last + i);
        Vector6d d = k < i ? detail::ad_times(Js_k, Js_i) : Vector6d::Zero();
        if (hybrid) {
          d.segment<3>(LINEAR) +=
              -p.cross(d.segment<3>(ANGULAR)) + Eigen::Vector3d(Js_i.segment<3>(ANGULAR)).cross(v_k);
        }
        out.col(k * n + i) = d;
      }
    }
    if (hybrid) {
      const Vector6d Js_last = out.col(last + n - 1);
      const Eigen::Vector3d v_last = Js_last.segment<3>(LINEAR) - p.cross(Js_last.segment<3>(ANGULAR));
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d w_i = out.col(last + i).template segment<3>(ANGULAR);
        out.col(last + i).setZero();
        out.col(last + i).template segment<3>(LINEAR) = w_i.cross(v_last);
      }
    } else {
      out.middleCols(last, n).setZero();
    }
  }
  if (order == Order::VW) detail::swap_halves_in_place(out);
}

/// The kinematic Hessian as n matrices 6 x n, H[k] = dJ/dq_k (see the allocation-free form);
/// allocates the returned vector.
inline std::vector<Matrix6Xd> hessian(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame,
                                      AnalysisWorkspace& ws, Order order = Order::WV) {
  const int n = robot.dof();
  hessian(robot, q, frame, ws, ws.H, order);
  std::vector<Matrix6Xd> H;
  for (int k = 0; k < n; ++k) H.emplace_back(ws.H.middleCols(Eigen::Index(k) * n, n));
  return H;
}

/// The kinematic Hessian as n matrices 6 x n, H[k] = dJ/dq_k, with its own workspace.
inline std::vector<Matrix6Xd> hessian(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame,
                                      Order order = Order::WV) {
  AnalysisWorkspace ws(robot);
  return hessian(robot, q, frame, ws, order);
}

// ----------------------------------------------------------------------------------------
// Manipulability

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

// ----------------------------------------------------------------------------------------
// Ellipsoids and singularities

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

// ----------------------------------------------------------------------------------------
// Analytic Jacobians

/// Up to four orientation coordinates, without heap allocation.
using OrientationVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;
/// The map from omega (world) to the rate of the orientation coordinates: 3x3 or 4x3.
using RateMap = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, 4, 3>;

/// The number of coordinates of a representation: 3, or 4 for the quaternion.
inline int coordinate_count(Representation representation) {
  return representation == Representation::Quaternion ? 4 : 3;
}

/// The orientation coordinates of a rotation R (see Representation). RPY and ZYX give
/// pitch in [-pi/2, pi/2], yaw and roll in (-pi, pi]; the quaternion has w >= 0.
/// The caller guarantees that R is a rotation.
inline OrientationVector orientation_coordinates(const Eigen::Matrix3d& R, Representation representation) {
  OrientationVector phi(coordinate_count(representation));
  switch (representation) {
    case Representation::RPY:
    case Representation::ZYX: {
      const double yaw = std::atan2(R(1, 0), R(0, 0));
      const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
      const double roll = std::atan2(R(2, 1), R(2, 2));
      if (representation == Representation::RPY) {
        phi << roll, pitch, yaw;
      } else {
        phi << yaw, pitch, roll;
      }
      break;
    }
    case Representation::ExponentialCoordinates:
      phi = so3::log(R);
      break;
    case Representation::Quaternion: {
      Eigen::Quaterniond quat(R);
      quat.normalize();
      Eigen::Vector4d wxyz(quat.w(), quat.x(), quat.y(), quat.z());
      Eigen::Index first = 0;
      while (first < 4 && wxyz[first] == 0.0) ++first;
      if (first < 4 && wxyz[first] < 0.0) wxyz = -wxyz;
      phi = wxyz;
      break;
    }
  }
  return phi;
}

/// How far R is from the representation's own singularity: |cos(pitch)| for RPY and ZYX,
/// pi - |log R| for exponential coordinates, +inf for the quaternion (it has none).
inline double representation_margin(const Eigen::Matrix3d& R, Representation representation) {
  switch (representation) {
    case Representation::RPY:
    case Representation::ZYX:
      return std::hypot(R(0, 0), R(1, 0));
    case Representation::ExponentialCoordinates:
      return kPi - so3::log(R).norm();
    case Representation::Quaternion:
      return std::numeric_limits<double>::infinity();
  }
  return 0.0;
}

/// The map E^{-1}(phi) with phidot = E^{-1} omega, omega the angular velocity in world
/// coordinates and phi = orientation_coordinates(R, representation):
///   RPY   [[cy/cp, sy/cp, 0], [-sy, cy, 0], [cy tp, sy tp, 1]] (rows roll, pitch, yaw;
///         y = yaw, p = pitch, c, s, t = cos, sin, tan); ZYX: the same rows reversed
///   exp   J_l^{-1}(phi) = I - [phi]/2 + (1 - (t/2) cot(t/2)) / t^2 [phi]^2, t = |phi|
///   quat  1/2 [[-x, -y, -z], [w, z, -y], [-z, w, x], [y, -x, w]]
/// Throws Error(representation_singular) when representation_margin(R) <= tolerance,
/// naming `where`.
inline RateMap orientation_rate_map(const Eigen::Matrix3d& R, Representation representation,
                                    double tolerance = kRepresentationTolerance, const char* where = "R") {
  const double margin = representation_margin(R, representation);
  if (margin <= tolerance) {
    std::ostringstream msg;
    msg.precision(17);
    const OrientationVector phi = orientation_coordinates(R, representation);
    msg << where << ": representation \"" << to_string(representation) << "\" is singular: ";
    if (representation == Representation::ExponentialCoordinates) {
      msg << "|phi| = " << phi.norm() << " rad, pi - |phi| = " << margin
          << ", where log R is not unique (phi and -phi) and jumps";
    } else {
      msg << "pitch = " << phi[1] << " rad, |cos(pitch)| = " << margin << " (gimbal lock)";
    }
    msg << "; tolerance " << tolerance << ". Use \"quat\", which has no singularity";
    throw Error(errc::representation_singular, msg.str());
  }
  RateMap E(coordinate_count(representation), 3);
  const OrientationVector phi = orientation_coordinates(R, representation);
  switch (representation) {
    case Representation::RPY:
    case Representation::ZYX: {
      const double yaw = representation == Representation::RPY ? phi[2] : phi[0];
      const double pitch = phi[1];
      const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), tp = std::tan(pitch);
      Eigen::Matrix3d rpy;
      // clang-format off: the matrix in rows, as on paper
      rpy << cy / cp, sy / cp, 0.0,
             -sy, cy, 0.0,
             cy * tp, sy * tp, 1.0;
      // clang-format on
      E = representation == Representation::RPY ? rpy : Eigen::Matrix3d(rpy.colwise().reverse());
      break;
    }
    case Representation::ExponentialCoordinates: {
      const Eigen::Vector3d w = phi;
      const double t2 = w.squaredNorm(), t = std::sqrt(t2);
      const double k = t < 1e-2 ? 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 + t2 * t2 * t2 / 1209600.0
                                : (1.0 - 0.5 * t / std::tan(0.5 * t)) / t2;
      const Eigen::Matrix3d W = so3::hat(w);
      E = Eigen::Matrix3d::Identity() - 0.5 * W + k * W * W;
      break;
    }
    case Representation::Quaternion: {
      const double qw = phi[0], qx = phi[1], qy = phi[2], qz = phi[3];
      // clang-format off: the matrix in rows, as on paper
      E << -qx, -qy, -qz,
           qw, qz, -qy,
           -qz, qw, qx,
           qy, -qx, qw;
      // clang-format on
      E *= 0.5;
      break;
    }
  }
  return E;
}

/// The analytic Jacobian at q: d(phi, p)/dq for the end-effector position p and the
/// orientation coordinates phi = orientation_coordinates(R, representation), from the
/// hybrid Jacobian: phi rows E^{-1} Jh_omega, p rows Jh_v. Rows in `order`: WV gives
/// (phi, p), VW gives (p, phi) (roboticstoolbox's jacob0_analytical); out is (m + 3) x n,
/// m = coordinate_count(representation). Allocation-free.
/// Throws Error(representation_singular) naming q when the representation is singular
/// there (within tolerance), and Error(q_shape, non_finite, wrong_shape, out_of_range).
template <class Derived>
void analytic_jacobian(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Representation representation,
                       Workspace& ws, const Eigen::MatrixBase<Derived>& out_, Order order = Order::WV,
                       double tolerance = kRepresentationTolerance) {
  auto& out = const_cast<Eigen::MatrixBase<Derived>&>(out_);
  const int n = robot.dof(), m = coordinate_count(representation);
  detail::check_joint_vector(q, n, "q");
  detail::check_shape(out.rows(), out.cols(), m + 3, n, "analytic_jacobian output");
  detail::check_positive(tolerance, "tolerance");
  const Eigen::Matrix3d R = robot.fk(q, ws).topLeftCorner<3, 3>();
  if (representation_margin(R, representation) <= tolerance) {
    orientation_rate_map(R, representation, tolerance,
                         ("analytic_jacobian at q = " + detail::vector_string(q)).c_str());
  }
  const RateMap E = orientation_rate_map(R, representation, tolerance);
  const int row_phi = order == Order::WV ? 0 : 3, row_p = order == Order::WV ? m : 0;
  // The hybrid Jacobian (order wv) into the top six rows, then each column in place.
  robot.jacobian(q, Frame::Hybrid, ws, out.topRows(6));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d omega = out.col(i).template segment<3>(ANGULAR);
    const Eigen::Vector3d v = out.col(i).template segment<3>(LINEAR);
    out.col(i).segment(row_phi, m) = E * omega;
    out.col(i).template segment<3>(row_p) = v;
  }
}

/// analytic_jacobian into a new (m + 3) x n matrix.
inline Eigen::MatrixXd analytic_jacobian(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                         Representation representation, Order order = Order::WV,
                                         double tolerance = kRepresentationTolerance) {
  Workspace ws(robot);
  Eigen::MatrixXd out(coordinate_count(representation) + 3, robot.dof());
  analytic_jacobian(robot, q, representation, ws, out, order, tolerance);
  return out;
}

// ----------------------------------------------------------------------------------------
// Finite differences and configurations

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

// ----------------------------------------------------------------------------------------
// check: verification against finite differences

/// What check() verifies, and how.
struct CheckOptions {
  /// Joint velocities for the J-dot check; empty: drawn from `seed` in [-1, 1].
  Eigen::VectorXd qdot;
  /// One absolute tolerance for every entry; 0: tied to each step (see check()).
  double tolerance = 0.0;
  std::uint64_t seed = 0;
  /// A Jacobian to verify instead of diffkin's own: J(q), 6 x n. With `frame` empty it is
  /// compared with every frame and order, and passes when one matches.
  std::function<Matrix6Xd(const Eigen::VectorXd&)> jacobian;
  /// A J-dot to verify: Jdot(q, qdot), 6 x n, in `frame` (required).
  std::function<Matrix6Xd(const Eigen::VectorXd&, const Eigen::VectorXd&)> jacobian_dot;
  /// A Hessian to verify: H(q), 6 x n^2 in the layout of hessian(), in `frame` (required).
  std::function<Matrix6Xd(const Eigen::VectorXd&)> hessian;
  /// The frame the user's functions claim; without user functions, the only frame checked
  /// (empty: all three).
  std::optional<Frame> frame;
  /// The row order of the user's functions (and of diffkin's, when checking its own).
  Order order = Order::WV;
  /// A frame on a link whose Jacobian is checked instead of the end effector's (jacobian
  /// only: J-dot and the Hessian are the end effector's, and are then not checked).
  std::optional<FrameOnLink> on_link;
};

/// One verified quantity in one frame: errors[c] is the largest |entry - reference| of
/// column c (jacobian, jacobian_dot) or of the block dJ/dq_c (hessian); passed when every
/// error is within its tolerance.
struct CheckEntry {
  std::string quantity;  ///< "jacobian", "jacobian_dot" or "hessian"
  Frame frame = Frame::Space;
  Order order = Order::WV;
  Eigen::VectorXd errors;
  Eigen::VectorXd tolerances;
  bool passed = false;
};

/// The result of check(): passed, the configuration, the steps, one entry per quantity and
/// frame, and the (frame, order) pairs that a user Jacobian matched. to_string() is a table.
struct CheckReport {
  bool passed = false;
  Eigen::VectorXd q, qdot, steps;
  double jacobian_dot_step = 0.0;
  double tolerance = 0.0;  ///< the absolute override, 0 when tied to the steps
  double length_scale = 0.0;
  std::vector<CheckEntry> entries;
  std::vector<std::pair<Frame, Order>> matches;
  std::vector<std::string> notes;

  std::string to_string() const {
    std::ostringstream out;
    out << "diffkin check: " << (passed ? "PASSED" : "FAILED") << " at q = " << detail::vector_string(q, 6) << "\n";
    out << std::left << std::setw(14) << "quantity" << std::setw(8) << "frame" << std::setw(7) << "order"
        << std::setw(8) << "result" << "error / tolerance per column\n";
    for (const CheckEntry& e : entries) {
      out << std::left << std::setw(14) << e.quantity << std::setw(8) << analysis::to_string(e.frame) << std::setw(7)
          << analysis::to_string(e.order) << std::setw(8) << (e.passed ? "ok" : "FAIL");
      for (Eigen::Index c = 0; c < e.errors.size(); ++c) {
        out << (c ? "  " : "") << std::scientific << std::setprecision(1) << e.errors[c] << "/" << e.tolerances[c];
      }
      out << std::defaultfloat << "\n";
    }
    for (const auto& [frame, order] : matches) {
      out << "the Jacobian checked matches frame \"" << analysis::to_string(frame) << "\", order \""
          << analysis::to_string(order) << "\"\n";
    }
    for (const std::string& note : notes) out << "note: " << note << "\n";
    return out.str();
  }
};

namespace detail {

/// The robot's size at q (m): the largest of |p| and the linear parts of the space and
/// hybrid Jacobian columns (for a revolute joint, the distances of its axis from the world
/// origin and from the end effector).
inline double reach(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws) {
  double reach = robot.fk(q, ws).topRightCorner<3, 1>().norm();
  Matrix6Xd J(6, robot.dof());
  for (Frame frame : {Frame::Space, Frame::Hybrid}) {
    robot.jacobian(q, frame, ws, J);
    reach = std::max(reach, J.middleRows<3>(LINEAR).colwise().norm().maxCoeff());
  }
  return reach;
}

/// The tolerance of a central difference with step h on a robot of size `scale` (1 + reach
/// in m): 100 (c h^2 + eps / h) scale, c = 1 where the function is curved, 0 where it is
/// affine (prismatic joints).
inline double step_tolerance(double h, bool curved, double scale) {
  const double eps = std::numeric_limits<double>::epsilon();
  return 100.0 * ((curved ? h * h : 0.0) + eps / h) * scale;
}

inline Eigen::VectorXd column_errors(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& reference, int n,
                                     bool blocks) {
  Eigen::VectorXd errors(n);
  for (int c = 0; c < n; ++c) {
    errors[c] = blocks ? (actual.middleCols(Eigen::Index(c) * n, n) - reference.middleCols(Eigen::Index(c) * n, n))
                             .cwiseAbs()
                             .maxCoeff()
                       : (actual.col(c) - reference.col(c)).cwiseAbs().maxCoeff();
  }
  return errors;
}

inline CheckEntry make_entry(const std::string& quantity, Frame frame, Order order, const Eigen::MatrixXd& actual,
                             const Eigen::MatrixXd& reference, const Eigen::VectorXd& tolerances) {
  CheckEntry e;
  e.quantity = quantity;
  e.frame = frame;
  e.order = order;
  const int n = static_cast<int>(tolerances.size());
  check_shape(actual.rows(), actual.cols(), reference.rows(), reference.cols(), quantity.c_str());
  e.errors = column_errors(actual, reference, n, quantity == "hessian");
  e.passed = true;
  for (int c = 0; c < n; ++c) {
    if (!(e.errors[c] <= tolerances[c])) e.passed = false;  // NaN fails
  }
  e.tolerances = tolerances;
  return e;
}

inline Eigen::MatrixXd checked_user_matrix(const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols,
                                           const char* what) {
  check_shape(M.rows(), M.cols(), rows, cols, what);
  if (!M.allFinite()) throw Error(diffkin::errc::non_finite, std::string(what) + ": contains NaN or infinity");
  return M;
}

}  // namespace detail

/// Verifies the Jacobians at q against central differences of FK on SE(3)
/// (finite_difference_jacobian, in the frame that matches), and J-dot and the Hessian against
/// central differences of the verified Jacobian (finite_difference_jacobian_dot and
/// finite_difference_hessian). Steps: default_steps (1e-5 rad, 1e-3 m); J-dot moves along
/// qdot by t = 1e-5 / max|qdot|. Tolerance of column i: 100 (h_i^2 + eps/h_i)(1 + L), the
/// h^2 term dropped for prismatic joints and L the robot's reach at q (m; detail::reach: the
/// largest of |p| and the distances of the joint axes from the world origin and from p);
/// J-dot's is multiplied by max(1, max|qdot|);
/// options.tolerance > 0 replaces them all. Without user functions it checks diffkin's own
/// jacobian, jacobian_dot and hessian in all three frames (J-dot and the Hessian are
/// skipped, with a note, for robots with mimic joints). With options.jacobian (or
/// jacobian_dot, hessian) it checks only the user's functions.
/// Throws Error(q_shape, non_finite, wrong_shape: a user function's result, unknown_frame:
/// a user jacobian_dot or hessian without options.frame).
inline CheckReport check(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const CheckOptions& options = CheckOptions()) {
  const int n = robot.dof();
  detail::check_joint_vector(q, n, "q");
  if (options.tolerance != 0.0) detail::check_positive(options.tolerance, "tolerance");
  CheckReport report;
  report.q = q;
  report.tolerance = options.tolerance;
  if (options.qdot.size() != 0) {
    detail::check_joint_vector(options.qdot, n, "qdot");
    report.qdot = options.qdot;
  } else {
    std::mt19937_64 rng(options.seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    report.qdot.resize(n);
    for (int k = 0; k < n; ++k) report.qdot[k] = unit(rng);
  }
  const std::vector<bool> sliding = sliding_joints(robot);
  report.steps = default_steps(robot);
  Workspace ws(robot);
  report.length_scale = detail::reach(robot, q, ws);
  const double scale = 1.0 + report.length_scale;
  const double qdot_max = report.qdot.cwiseAbs().maxCoeff();
  report.jacobian_dot_step = qdot_max > 0.0 ? kRevoluteStep / qdot_max : kRevoluteStep;
  Eigen::VectorXd tol_columns(n), tol_dot(n);
  for (int k = 0; k < n; ++k) {
    tol_columns[k] =
        options.tolerance > 0.0 ? options.tolerance : detail::step_tolerance(report.steps[k], !sliding[k], scale);
    tol_dot[k] = options.tolerance > 0.0 ? options.tolerance
                                         : detail::step_tolerance(kRevoluteStep, true, scale) * std::max(1.0, qdot_max);
  }
  const Frame frames[] = {Frame::Space, Frame::Body, Frame::Hybrid};
  const bool user = options.jacobian || options.jacobian_dot || options.hessian;
  if (options.on_link && (options.jacobian_dot || options.hessian)) {
    throw Error(diffkin::errc::wrong_type,
                "on_link: only a Jacobian can be checked on a frame on a link, not jacobian_dot or hessian");
  }
  const auto reference = [&](Frame frame, Order order) {  // central differences of the checked frame's pose
    return options.on_link ? finite_difference_jacobian(robot, q, *options.on_link, frame, report.steps, order)
                           : finite_difference_jacobian(robot, q, frame, report.steps, order);
  };
  AnalysisWorkspace aws(robot);
  bool identify = false;
  if (!user) {
    Matrix6Xd J(6, n), Jdot(6, n);
    auto wanted = [&](Frame frame) { return !options.frame || *options.frame == frame; };
    for (Frame frame : frames) {
      if (!wanted(frame)) continue;
      if (options.on_link) {
        Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> J_on(6, n);
        robot.jacobians(q, frame, ws, {*options.on_link}, J_on.data(), nullptr, options.order);
        J = J_on;
      } else {
        robot.jacobian(q, frame, ws, J, options.order);
      }
      report.entries.push_back(
          detail::make_entry("jacobian", frame, options.order, J, reference(frame, options.order), tol_columns));
    }
    if (options.on_link) {
      report.notes.push_back("checked the Jacobian of a frame on link " + std::to_string(options.on_link->link()) +
                             "; jacobian_dot and hessian are the end effector's and were not checked");
    } else if (aws.independent()) {
      for (Frame frame : frames) {
        if (!wanted(frame)) continue;
        jacobian_dot(robot, q, report.qdot, frame, aws, Jdot, options.order);
        report.entries.push_back(detail::make_entry(
            "jacobian_dot", frame, options.order, Jdot,
            finite_difference_jacobian_dot(robot, q, report.qdot, frame, report.jacobian_dot_step, options.order),
            tol_dot));
      }
      for (Frame frame : frames) {
        if (!wanted(frame)) continue;
        hessian(robot, q, frame, aws, aws.H, options.order);
        report.entries.push_back(
            detail::make_entry("hessian", frame, options.order, aws.H,
                               finite_difference_hessian(robot, q, frame, report.steps, options.order), tol_columns));
      }
    } else {
      report.notes.push_back("jacobian_dot and hessian not checked: the robot has mimic joints");
    }
  } else {
    const Eigen::VectorXd q_copy = q;
    if (options.jacobian) {
      const Eigen::MatrixXd J = detail::checked_user_matrix(options.jacobian(q_copy), 6, n, "jacobian(q)");
      identify = !options.frame.has_value();
      for (Frame frame : frames) {
        for (Order order : {Order::WV, Order::VW}) {
          if (!identify && (frame != *options.frame || order != options.order)) continue;
          report.entries.push_back(
              detail::make_entry("jacobian", frame, order, J, reference(frame, order), tol_columns));
          if (report.entries.back().passed) report.matches.emplace_back(frame, order);
        }
      }
    }
    if ((options.jacobian_dot || options.hessian) && !options.frame) {
      throw Error(diffkin::errc::unknown_frame,
                  "frame: checking a user jacobian_dot or hessian needs the frame it claims (\"space\", \"body\" "
                  "or \"hybrid\")");
    }
    if (options.jacobian_dot) {
      const Eigen::MatrixXd Jdot =
          detail::checked_user_matrix(options.jacobian_dot(q_copy, report.qdot), 6, n, "jacobian_dot(q, qdot)");
      report.entries.push_back(
          detail::make_entry("jacobian_dot", *options.frame, options.order, Jdot,
                             finite_difference_jacobian_dot(robot, q, report.qdot, *options.frame,
                                                            report.jacobian_dot_step, options.order),
                             tol_dot));
    }
    if (options.hessian) {
      const Eigen::MatrixXd H =
          detail::checked_user_matrix(options.hessian(q_copy), 6, Eigen::Index(n) * n, "hessian(q)");
      report.entries.push_back(detail::make_entry(
          "hessian", *options.frame, options.order, H,
          finite_difference_hessian(robot, q, *options.frame, report.steps, options.order), tol_columns));
    }
  }
  report.passed = true;
  bool any_jacobian = false;
  for (const CheckEntry& e : report.entries) {
    if (identify && e.quantity == "jacobian") {
      any_jacobian = any_jacobian || e.passed;
    } else if (!e.passed) {
      report.passed = false;
    }
  }
  if (identify && !any_jacobian) report.passed = false;
  return report;
}

// ----------------------------------------------------------------------------------------
// equivalent: are two descriptions the same robot?

struct EquivalenceOptions {
  int samples = 100;           ///< configurations compared, at least 1
  bool base_offset = false;    ///< allow T_b(q) = X T_a(q) Y with a constant base offset X
  bool tool_offset = false;    ///< ... and a constant tool offset Y
  std::uint64_t seed = 0;
  double tolerance = 1e-9;     ///< largest entrywise difference of T and of every Jacobian
  Eigen::MatrixXd limits;      ///< n x 2 sampling limits (sampling_limits); empty: defaults
};

/// The result of equivalent(): the largest entrywise difference over the samples of each
/// quantity ("T", "J_space", "J_body", "J_hybrid"), the configuration where the difference
/// was largest, and the fitted offsets (identity unless allowed), with T_b = X T_a Y.
struct EquivalenceReport {
  bool equivalent = false;
  std::string reason;
  int samples = 0;
  double tolerance = 0.0;
  Eigen::VectorXd worst_q;
  double worst_error = 0.0;
  std::vector<std::pair<std::string, double>> errors;
  Eigen::Matrix4d base_offset = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d tool_offset = Eigen::Matrix4d::Identity();

  std::string to_string() const {
    std::ostringstream out;
    out << "diffkin equivalent: " << (equivalent ? "EQUIVALENT" : "NOT EQUIVALENT");
    if (!reason.empty()) out << " (" << reason << ")";
    out << "\n";
    for (const auto& [name, error] : errors) out << "  max |" << name << " difference| = " << error << "\n";
    if (worst_q.size()) out << "  worst q = " << detail::vector_string(worst_q, 6) << "\n";
    return out.str();
  }
};

namespace detail {

/// The rotation R minimising sum |R a_i - b_i|^2 (Kabsch); `rank` receives the rank of the
/// cross-covariance (1 when every pair is parallel: R is then free about `axis`, the
/// direction of the b_i).
inline Eigen::Matrix3d kabsch(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b, int& rank, Eigen::Vector3d& axis) {
  const Eigen::Matrix3d C = b * a.transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  rank = s[0] <= 0.0 ? 0 : (s[1] > 1e-9 * s[0] ? 2 : 1);
  axis = svd.matrixU().col(0);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

inline Eigen::Matrix4d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = p;
  return T;
}

/// Fits T_b(q) = X T_a(q) Y over the samples: Y from the body Jacobians (Jb_b = Ad_{Y^-1} Jb_a,
/// Kabsch on the joint directions, then the translation by least squares, several starts
/// about the axis when all joint directions are parallel), X from the first sample, both
/// refined by Gauss-Newton on log(X T_a Y T_b^-1).
inline void fit_both_offsets(const std::vector<Eigen::Matrix4d>& T_a, const std::vector<Eigen::Matrix4d>& T_b,
                             const std::vector<Matrix6Xd>& Jb_a, const std::vector<Matrix6Xd>& Jb_b, Eigen::Matrix4d& X,
                             Eigen::Matrix4d& Y) {
  std::vector<Eigen::Vector3d> from, to;
  for (std::size_t s = 0; s < Jb_a.size(); ++s) {
    for (Eigen::Index i = 0; i < Jb_a[s].cols(); ++i) {
      const bool turns = Jb_a[s].col(i).segment<3>(ANGULAR).norm() > 0.5;
      from.push_back(Jb_a[s].col(i).segment<3>(turns ? ANGULAR : LINEAR));
      to.push_back(Jb_b[s].col(i).segment<3>(turns ? ANGULAR : LINEAR));
    }
  }
  Eigen::Matrix3Xd a(3, from.size()), b(3, to.size());
  for (std::size_t i = 0; i < from.size(); ++i) {
    a.col(i) = from[i];
    b.col(i) = to[i];
  }
  int rank = 0;
  Eigen::Vector3d axis;
  const Eigen::Matrix3d R0 = kabsch(a, b, rank, axis);
  const int starts = rank == 1 ? 12 : 1;
  const std::size_t fit_samples = std::min<std::size_t>(T_a.size(), 20);
  double best = std::numeric_limits<double>::infinity();
  for (int start = 0; start < starts; ++start) {
    // G = Y^-1 = (Rg, tg): w_b = Rg w_a, v_b = tg x (Rg w_a) + Rg v_a.
    const Eigen::Matrix3d Rg = Eigen::AngleAxisd(2.0 * kPi * start / starts, axis).toRotationMatrix() * R0;
    std::vector<Eigen::Matrix3d> blocks;
    std::vector<Eigen::Vector3d> rhs;
    for (std::size_t s = 0; s < Jb_a.size(); ++s) {
      for (Eigen::Index i = 0; i < Jb_a[s].cols(); ++i) {
        const Eigen::Vector3d w = Rg * Jb_a[s].col(i).segment<3>(ANGULAR);
        if (w.norm() <= 0.5) continue;
        blocks.push_back(-so3::hat(w));
        rhs.push_back(Jb_b[s].col(i).segment<3>(LINEAR) - Rg * Jb_a[s].col(i).segment<3>(LINEAR));
      }
    }
    Eigen::Vector3d tg = Eigen::Vector3d::Zero();
    if (!blocks.empty()) {
      Eigen::MatrixXd A(3 * blocks.size(), 3);
      Eigen::VectorXd r(3 * blocks.size());
      for (std::size_t i = 0; i < blocks.size(); ++i) {
        A.middleRows(3 * i, 3) = blocks[i];
        r.segment(3 * i, 3) = rhs[i];
      }
      tg = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(r);
    }
    Eigen::Matrix4d Yc = se3::inverse(pose(Rg, tg));
    Eigen::Matrix4d Xc = T_b[0] * se3::inverse(Yc) * se3::inverse(T_a[0]);
    double residual = 0.0;
    for (int iteration = 0; iteration < 40; ++iteration) {
      Eigen::MatrixXd A(6 * fit_samples, 12);
      Eigen::VectorXd r(6 * fit_samples);
      for (std::size_t s = 0; s < fit_samples; ++s) {
        const Eigen::Matrix4d E = Xc * T_a[s] * Yc * se3::inverse(T_b[s]);
        r.segment<6>(6 * s) = se3::log(E);
        A.block<6, 6>(6 * s, 0) = Matrix6d::Identity();
        A.block<6, 6>(6 * s, 6) = se3::adjoint(E) * se3::adjoint(T_b[s]);
      }
      residual = r.cwiseAbs().maxCoeff();
      const Eigen::VectorXd delta = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(-r);
      Xc = se3::exp(delta.head<6>()) * Xc;
      Yc = Yc * se3::exp(delta.tail<6>());
      if (delta.norm() < 1e-15) break;
    }
    if (residual < best) {
      best = residual;
      X = Xc;
      Y = Yc;
    }
  }
}

}  // namespace detail

/// Whether robots a and b are the same robot: T and the three Jacobians agree within
/// options.tolerance at options.samples configurations drawn within the limits of a (the
/// first configurations of random_configuration's stream). With base_offset and/or
/// tool_offset it first fits constant offsets with T_b(q) = X T_a(q) Y and compares
/// X T_a Y, Ad_X Js_a, Ad_{Y^-1} Jb_a and the hybrid Jacobian of X T_a Y. Robots with a
/// different number of joints are not equivalent (reason says why); no error.
/// Throws Error(out_of_range: samples < 1 or tolerance <= 0; wrong_shape: limits).
inline EquivalenceReport equivalent(const Robot& a, const Robot& b,
                                    const EquivalenceOptions& options = EquivalenceOptions()) {
  if (options.samples < 1) {
    throw Error(errc::out_of_range, "samples: expected at least 1, got " + std::to_string(options.samples));
  }
  detail::check_positive(options.tolerance, "tolerance");
  EquivalenceReport report;
  report.samples = options.samples;
  report.tolerance = options.tolerance;
  const int n = a.dof();
  if (b.dof() != n) {
    report.reason = "a has " + std::to_string(n) + " joint variables, b has " + std::to_string(b.dof());
    return report;
  }
  const Eigen::MatrixXd box = sampling_limits(a, options.limits);
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Workspace ws_a(a), ws_b(b);
  std::vector<Eigen::VectorXd> qs;
  std::vector<Eigen::Matrix4d> T_a, T_b;
  std::vector<Matrix6Xd> Js_a, Jb_a, Js_b, Jb_b, Jh_b;
  Matrix6Xd J(6, n);
  for (int s = 0; s < options.samples; ++s) {
    Eigen::VectorXd q(n);
    for (int k = 0; k < n; ++k) q[k] = box(k, 0) + unit(rng) * (box(k, 1) - box(k, 0));
    qs.push_back(q);
    T_a.push_back(a.fk(q, ws_a));
    T_b.push_back(b.fk(q, ws_b));
    a.jacobian(q, Frame::Space, ws_a, J);
    Js_a.push_back(J);
    a.jacobian(q, Frame::Body, ws_a, J);
    Jb_a.push_back(J);
    b.jacobian(q, Frame::Space, ws_b, J);
    Js_b.push_back(J);
    b.jacobian(q, Frame::Body, ws_b, J);
    Jb_b.push_back(J);
    b.jacobian(q, Frame::Hybrid, ws_b, J);
    Jh_b.push_back(J);
  }
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity(), Y = Eigen::Matrix4d::Identity();
  if (options.base_offset && options.tool_offset) {
    detail::fit_both_offsets(T_a, T_b, Jb_a, Jb_b, X, Y);
  } else if (options.base_offset) {
    X = T_b[0] * se3::inverse(T_a[0]);
  } else if (options.tool_offset) {
    Y = se3::inverse(T_a[0]) * T_b[0];
  }
  report.base_offset = X;
  report.tool_offset = Y;
  const Matrix6d Ad_X = se3::adjoint(X), Ad_Y_inv = se3::adjoint(se3::inverse(Y));
  double worst[4] = {0.0, 0.0, 0.0, 0.0};
  for (int s = 0; s < options.samples; ++s) {
    const Eigen::Matrix4d T = X * T_a[s] * Y;
    const Matrix6Xd Js = Ad_X * Js_a[s];
    const double e[4] = {(T - T_b[s]).cwiseAbs().maxCoeff(), (Js - Js_b[s]).cwiseAbs().maxCoeff(),
                         (Ad_Y_inv * Jb_a[s] - Jb_b[s]).cwiseAbs().maxCoeff(),
                         (jacobian::space_to_hybrid(Js, T.topRightCorner<3, 1>()) - Jh_b[s]).cwiseAbs().maxCoeff()};
    double sample_worst = 0.0;
    for (int i = 0; i < 4; ++i) {
      worst[i] = std::max(worst[i], e[i]);
      sample_worst = std::max(sample_worst, e[i]);
    }
    if (s == 0 || sample_worst > report.worst_error || std::isnan(sample_worst)) {
      report.worst_error = std::isnan(sample_worst) ? std::numeric_limits<double>::infinity() : sample_worst;
      report.worst_q = qs[s];
    }
  }
  const char* names[4] = {"T", "J_space", "J_body", "J_hybrid"};
  for (int i = 0; i < 4; ++i) report.errors.emplace_back(names[i], worst[i]);
  report.equivalent = report.worst_error <= options.tolerance;
  if (!report.equivalent) {
    std::ostringstream msg;
    msg << "they differ by up to " << report.worst_error << " (tolerance " << options.tolerance << ")";
    report.reason = msg.str();
  }
  return report;
}

}  // namespace analysis
}  // namespace diffkin
