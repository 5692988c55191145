// diffkin::se3: rigid motions and twists. Twist order (omega, v): spec/CONVENTIONS.md §2.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <string>

#include "so3.hpp"
#include "types.hpp"

namespace diffkin {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

namespace se3 {

/// [V] for V = (omega, v): the 4x4 matrix [[ [omega], v ], [0, 0]].
inline Eigen::Matrix4d hat(const Vector6d& V) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Zero();
  X.topLeftCorner<3, 3>() = so3::hat(V.segment<3>(ANGULAR));
  X.topRightCorner<3, 1>() = V.segment<3>(LINEAR);
  return X;
}

/// vee([V]) = V, in order (omega, v).
inline Vector6d vee(const Eigen::Matrix4d& X) {
  Vector6d V;
  V.segment<3>(ANGULAR) = so3::vee(X.topLeftCorner<3, 3>());
  V.segment<3>(LINEAR) = X.topRightCorner<3, 1>();
  return V;
}

/// e^{[V]} for any twist V = (omega, v), |omega| not necessarily 1 (lesson erratum 4):
/// R = e^{[omega]}, p = (I + (1 - cos t)/t^2 [omega] + (t - sin t)/t^3 [omega]^2) v, t = |omega|.
inline Eigen::Matrix4d exp(const Vector6d& V) {
  const Eigen::Vector3d w = V.segment<3>(ANGULAR);
  const double t2 = w.squaredNorm();
  const double t = std::sqrt(t2);
  double b, c;
  if (t < 1e-2) {
    b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0 - t2 * t2 * t2 / 40320.0;
    c = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0 - t2 * t2 * t2 / 362880.0;
  } else {
    const double half_sin = std::sin(0.5 * t);
    b = 2.0 * half_sin * half_sin / t2;
    c = (t - std::sin(t)) / (t2 * t);
  }
  const Eigen::Matrix3d W = so3::hat(w);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = so3::exp(w);
  T.topRightCorner<3, 1>() = (Eigen::Matrix3d::Identity() + b * W + c * W * W) * V.segment<3>(LINEAR);
  return T;
}

/// log T: the twist V with |omega| in [0, pi] and exp(V) = T. The caller guarantees T is rigid.
inline Vector6d log(const Eigen::Matrix4d& T) {
  const Eigen::Vector3d w = so3::log(T.topLeftCorner<3, 3>());
  const double t2 = w.squaredNorm();
  const double t = std::sqrt(t2);
  // V^-1 = I - [w]/2 + k [w]^2, k = (1 - t sin t / (2 (1 - cos t))) / t^2 = (1 - (t/2) cot(t/2)) / t^2,
  // by its series below 1e-2 where the closed form cancels.
  const double k = t < 1e-2 ? 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 + t2 * t2 * t2 / 1209600.0
                            : (1.0 - 0.5 * t / std::tan(0.5 * t)) / t2;
  const Eigen::Matrix3d W = so3::hat(w);
  Vector6d V;
  V.segment<3>(ANGULAR) = w;
  V.segment<3>(LINEAR) = (Eigen::Matrix3d::Identity() - 0.5 * W + k * W * W) * T.topRightCorner<3, 1>();
  return V;
}

/// Ad_T = [[R, 0], [[p] R, R]], so that V_a = Ad_{T_a_b} V_b.
inline Matrix6d adjoint(const Eigen::Matrix4d& T) {
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  Matrix6d Ad = Matrix6d::Zero();
  Ad.block<3, 3>(ANGULAR, ANGULAR) = R;
  Ad.block<3, 3>(LINEAR, LINEAR) = R;
  Ad.block<3, 3>(LINEAR, ANGULAR) = so3::hat(T.topRightCorner<3, 1>()) * R;
  return Ad;
}

/// T^-1 = [[R^T, -R^T p], [0, 1]]. The caller guarantees T is rigid.
inline Eigen::Matrix4d inverse(const Eigen::Matrix4d& T) {
  const Eigen::Matrix3d Rt = T.topLeftCorner<3, 3>().transpose();
  Eigen::Matrix4d Ti = Eigen::Matrix4d::Identity();
  Ti.topLeftCorner<3, 3>() = Rt;
  Ti.topRightCorner<3, 1>() = -Rt * T.topRightCorner<3, 1>();
  return Ti;
}

/// Throws Error naming `what` unless T is a finite rigid transform (spec/CONVENTIONS.md §1).
inline void check_rigid(const Eigen::Matrix4d& T, const std::string& what) {
  if (!T.allFinite()) throw Error(errc::non_finite, what + ": contains NaN or infinity");
  const double row_err = (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff();
  if (row_err > kRigidTolerance) {
    std::ostringstream msg;
    msg << what << ": not a rigid transform: expected last row 0 0 0 1, got " << T.row(3);
    throw Error(errc::not_rigid, msg.str());
  }
  so3::check_rotation(T.topLeftCorner<3, 3>(), what);
}

}  // namespace se3
}  // namespace diffkin
