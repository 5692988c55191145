// diffkin: joint types and the classification of a screw (spec/CONVENTIONS.md §5).
#pragma once

#include <cmath>
#include <sstream>
#include <string>

#include "se3.hpp"

namespace diffkin {

/// Revolute (pitch 0), Screw (revolute with pitch h, metres per radian), Prismatic.
enum class JointType { Revolute, Prismatic, Screw };

/// The ids of the joint types. A model file's DH row or off-chain leader takes only revolute
/// and prismatic (diffkin::from_json); a screw joint comes from a PoE screw of nonzero pitch.
inline constexpr Names<JointType, 3> joint_type_names{
    errc::unknown_joint_type,
    {{{JointType::Revolute, "revolute"}, {JointType::Prismatic, "prismatic"}, {JointType::Screw, "screw"}}}};

inline const char* to_string(JointType type) { return joint_type_names.id(type); }

/// A joint axis in some frame: unit direction, a point on the axis, type and pitch.
struct ScrewAxis {
  JointType type;
  Eigen::Vector3d direction;
  Eigen::Vector3d point;
  double pitch;  // m/rad; 0 unless type == Screw
};

/// Reads the joint that a screw S = (omega, v) describes: |omega| = 1 gives a revolute
/// joint (or a screw joint when h = omega·v != 0) through the point omega × v;
/// omega = 0 with |v| = 1 gives a prismatic joint along v.
/// Throws Error(bad_screw_axis / bad_prismatic_axis / non_finite) naming `what`.
inline ScrewAxis classify_screw(const Vector6d& S, const std::string& what) {
  if (!S.allFinite()) throw Error(errc::non_finite, what + ": contains NaN or infinity");
  const Eigen::Vector3d w = S.segment<3>(ANGULAR);
  const Eigen::Vector3d v = S.segment<3>(LINEAR);
  const double w_norm = w.norm();
  if (w_norm <= kZeroTolerance) {
    if (std::abs(v.norm() - 1.0) > kUnitTolerance) {
      std::ostringstream msg;
      msg.precision(17);
      msg << what << ": a prismatic screw (omega = 0) needs a unit v, got |v| = " << v.norm();
      throw Error(errc::bad_prismatic_axis, msg.str());
    }
    return {JointType::Prismatic, v, Eigen::Vector3d::Zero(), 0.0};
  }
  if (std::abs(w_norm - 1.0) > kUnitTolerance) {
    std::ostringstream msg;
    msg.precision(17);
    msg << what << ": omega must be 0 (prismatic) or unit (revolute, screw), got |omega| = " << w_norm
        << "; normalise the screw and scale its joint variable instead";
    throw Error(errc::bad_screw_axis, msg.str());
  }
  const double pitch = w.dot(v);
  const JointType type = std::abs(pitch) <= kZeroTolerance ? JointType::Revolute : JointType::Screw;
  return {type, w, w.cross(v), type == JointType::Screw ? pitch : 0.0};
}

}  // namespace diffkin
