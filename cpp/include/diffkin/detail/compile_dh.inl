// Robot::from_dh: a DH table (spec/CONVENTIONS.md §6.2) compiled to the canonical chain
// (§6.3), as Java's Dh.compile. robot.hpp includes this file at its end; it is not meant to be
// included alone.
//
// A row's fixed part C_i (dh::fixed_transform) and its joint motion J_i(q) commute into the
// chain's form: a standard row is A_i = J_i(q_i) C_i (the joint moves about z_{i-1}), so
// F_1 = base, F_i = C_{i-1}, F_end = C_n tool and link frame i lies C_i past joint frame i;
// a modified row is A_i = C_i J_i(q_i) (about z_i), so F_1 = base C_1, F_i = C_i, F_end = tool
// and link frame i is joint frame i.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "../dh.hpp"
#include "../se3.hpp"

namespace diffkin {

inline Robot Robot::from_dh(const std::vector<DHJoint>& joints, DHConvention convention, const Eigen::Matrix4d& base,
                            const Eigen::Matrix4d& tool) {
  if (joints.empty()) throw Error(errc::empty_chain, "dh.joints: a robot needs at least one joint");
  se3::check_rigid(base, "base");
  se3::check_rigid(tool, "tool");
  Robot robot;
  robot.base_ = base;
  robot.tool_ = tool;
  const int n = static_cast<int>(joints.size());
  std::vector<Eigen::Isometry3d> C(n);
  for (int i = 0; i < n; ++i) {
    const DHJoint& row = joints[i];
    const std::string where = "dh.joints[" + std::to_string(i) + "]";
    const std::pair<const char*, double> fields[] = {
        {"a", row.a}, {"alpha", row.alpha}, {"d", row.d}, {"theta", row.theta}};
    for (const auto& [field, value] : fields) {
      if (!std::isfinite(value)) {
        throw Error(errc::non_finite, where + "." + field + ": expected a finite number");
      }
    }
    if (row.type == JointType::Screw) {
      throw Error(errc::unknown_joint_type, where + ".type: a DH joint is revolute or prismatic, got screw");
    }
    C[i] = dh::fixed_transform(row, convention);
  }
  const Eigen::Isometry3d T_base(base);
  const Eigen::Isometry3d T_tool(tool);
  for (int i = 0; i < n; ++i) {
    Link link;
    link.type = joints[i].type;
    link.pitch = 0.0;
    if (convention == DHConvention::Standard) {
      link.F = i == 0 ? T_base : C[i - 1];
      link.L = C[i];
    } else {
      link.F = i == 0 ? T_base * C[0] : C[i];
      link.L = Eigen::Isometry3d::Identity();
    }
    robot.links_.push_back(link);
  }
  robot.F_end_ = convention == DHConvention::Standard ? C[n - 1] * T_tool : T_tool;
  return robot.finish();
}

}  // namespace diffkin
