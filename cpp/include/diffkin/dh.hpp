// diffkin::dh: Denavit–Hartenberg parameters (spec/CONVENTIONS.md §6.2).
#pragma once

#include <Eigen/Geometry>
#include <cmath>

#include "joint.hpp"

namespace diffkin {

/// Standard: A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha), joint i about z_{i-1}.
/// Modified (Craig): A_i = Rx(alpha) Tx(a) Rz(theta) Tz(d), joint i about z_i.
enum class DHConvention { Standard, Modified };

inline constexpr Names<DHConvention, 2> dh_convention_names{
    errc::unknown_convention, {{{DHConvention::Standard, "standard"}, {DHConvention::Modified, "modified"}}}};

/// One DH row. Lengths in metres, angles in radians; theta (revolute) or d (prismatic)
/// is the offset that the joint variable adds to. type is Revolute or Prismatic.
struct DHJoint {
  JointType type = JointType::Revolute;
  double a = 0.0;
  double alpha = 0.0;
  double d = 0.0;
  double theta = 0.0;
};

namespace dh {

/// The fixed part C of a row (its A at q = 0), in the row's convention.
inline Eigen::Isometry3d fixed_transform(const DHJoint& row, DHConvention convention) {
  const Eigen::AngleAxisd Rz(row.theta, Eigen::Vector3d::UnitZ());
  const Eigen::AngleAxisd Rx(row.alpha, Eigen::Vector3d::UnitX());
  const Eigen::Translation3d Tz(0.0, 0.0, row.d);
  const Eigen::Translation3d Tx(row.a, 0.0, 0.0);
  Eigen::Isometry3d C;
  if (convention == DHConvention::Standard) {
    C = Rz * Tz * Tx * Rx;
  } else {
    C = Rx * Tx * Rz * Tz;
  }
  return C;
}

/// A_i(q): the row's transform with joint value q added to theta or d.
inline Eigen::Matrix4d transform(const DHJoint& row, DHConvention convention, double q) {
  DHJoint moved = row;
  (row.type == JointType::Prismatic ? moved.d : moved.theta) += q;
  return fixed_transform(moved, convention).matrix();
}

}  // namespace dh
}  // namespace diffkin
