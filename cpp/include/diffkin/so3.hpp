// diffkin::so3: rotations. Conventions: spec/CONVENTIONS.md §2.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <string>

#include "error.hpp"

namespace diffkin {

/// Tolerances of spec/CONVENTIONS.md §1.
inline constexpr double kRigidTolerance = 1e-9;
inline constexpr double kUnitTolerance = 1e-9;
inline constexpr double kZeroTolerance = 1e-12;

namespace so3 {

/// [w]: the 3x3 skew matrix with hat(w) x = w × x.
inline Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  // clang-format off: the matrix in rows, as on paper
  W << 0.0, -w.z(), w.y(),
       w.z(), 0.0, -w.x(),
       -w.y(), w.x(), 0.0;
  // clang-format on
  return W;
}

/// vee([w]) = w. Reads the lower triangle; the caller guarantees W is skew.
inline Eigen::Vector3d vee(const Eigen::Matrix3d& W) { return Eigen::Vector3d(W(2, 1), W(0, 2), W(1, 0)); }

/// e^{[w]}: rotation by |w| about w/|w| (Rodrigues), with a Taylor series below 1e-4 rad.
inline Eigen::Matrix3d exp(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  double a, b;  // R = I + a [w] + b [w]^2
  if (theta < 1e-4) {
    a = 1.0 - theta2 / 6.0 + theta2 * theta2 / 120.0;
    b = 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0;
  } else {
    const double half_sin = std::sin(0.5 * theta);
    a = std::sin(theta) / theta;
    b = 2.0 * half_sin * half_sin / theta2;  // (1 - cos) / theta^2 without cancellation
  }
  const Eigen::Matrix3d W = hat(w);
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

/// log R: the rotation vector w with |w| in [0, pi] and exp(w) = R.
/// Accurate near 0 (series) and near pi (from the symmetric part), never NaN.
/// The caller guarantees R is a rotation (see is_rotation).
inline Eigen::Vector3d log(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d axis_sin = 0.5 * vee(R - R.transpose());  // sin(theta) * axis
  const double s = axis_sin.norm();
  const double c = 0.5 * (R.trace() - 1.0);
  const double theta = std::atan2(s, c);
  if (c > 0.0) {
    // theta < pi/2: theta / sin(theta), by its series when theta is small.
    const double t2 = theta * theta;
    const double k = theta < 1e-4 ? 1.0 + t2 / 6.0 + 7.0 * t2 * t2 / 360.0 : theta / s;
    return k * axis_sin;
  }
  // theta >= pi/2: (R + R^T)/2 - cos(theta) I = (1 - cos(theta)) axis axis^T.
  const Eigen::Matrix3d B = (0.5 * (R + R.transpose()) - c * Eigen::Matrix3d::Identity()) / (1.0 - c);
  Eigen::Index k;
  B.diagonal().maxCoeff(&k);
  Eigen::Vector3d axis = B.col(k) / std::sqrt(B(k, k));
  if (axis.dot(axis_sin) < 0.0) axis = -axis;
  return theta * axis.normalized();
}

/// True when R^T R = I within tol (max abs entry) and det R > 0.
inline bool is_rotation(const Eigen::Matrix3d& R, double tol = kRigidTolerance) {
  const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return err <= tol && R.determinant() > 0.0;
}

/// Throws Error(not_rigid) naming `what` unless R is a rotation; non_finite for NaN/inf.
inline void check_rotation(const Eigen::Matrix3d& R, const std::string& what) {
  if (!R.allFinite()) throw Error(errc::non_finite, what + ": contains NaN or infinity");
  if (!is_rotation(R)) {
    std::ostringstream msg;
    msg << what << ": not a rotation: expected R^T R = I within " << kRigidTolerance
        << " and det R > 0, got max|R^T R - I| = "
        << (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff()
        << " and det R = " << R.determinant();
    throw Error(errc::not_rigid, msg.str());
  }
}

}  // namespace so3
}  // namespace diffkin
