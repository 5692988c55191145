// diffkin::analysis: analytic Jacobians, d(phi, p)/dq for orientation coordinates phi (RPY,
// ZYX, exponential coordinates, quaternion), and the maps between omega and phidot.
// Formulas: docs/analysis.md.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "../error.hpp"
#include "../robot.hpp"
#include "../so3.hpp"
#include "../types.hpp"
#include "detail/common.hpp"
#include "task.hpp"

namespace diffkin {
namespace analysis {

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

}  // namespace analysis
}  // namespace diffkin
