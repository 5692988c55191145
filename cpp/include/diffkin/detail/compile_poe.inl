// Robot::from_poe: product-of-exponentials screws (spec/CONVENTIONS.md §6.1) compiled to the
// canonical chain (§6.3), as Java's Poe.compile. robot.hpp includes this file at its end; it is
// not meant to be included alone.
//
// Each screw's axis at home, in world coordinates, is the z axis of a joint frame G_i
// (frame_on_axis); then F_i = G_{i-1}^-1 G_i (G_0 the identity) and F_end = G_n^-1 base M tool.
#pragma once

#include <cmath>
#include <string>

#include "../joint.hpp"
#include "../poe.hpp"
#include "../se3.hpp"

namespace diffkin {

inline Robot Robot::from_poe(const Screws& screws, const Eigen::Matrix4d& M, PoeForm form, const Eigen::Matrix4d& base,
                             const Eigen::Matrix4d& tool) {
  if (screws.rows() == 0) throw Error(errc::empty_chain, "poe.screws: a robot needs at least one joint");
  se3::check_rigid(M, "poe.M");
  se3::check_rigid(base, "base");
  se3::check_rigid(tool, "tool");
  Robot robot;
  robot.base_ = base;
  robot.tool_ = tool;
  const Eigen::Isometry3d T_b_M(M);
  Eigen::Isometry3d G_prev = Eigen::Isometry3d::Identity();  // world pose of the previous joint frame
  for (Eigen::Index i = 0; i < screws.rows(); ++i) {
    const ScrewAxis axis = classify_screw(screws.row(i).transpose(), "poe.screws[" + std::to_string(i) + "]");
    // The axis in base coordinates: body screws are given in the home end-effector frame.
    const Eigen::Vector3d direction_b =
        form == PoeForm::Space ? axis.direction : Eigen::Vector3d(T_b_M.linear() * axis.direction);
    const Eigen::Vector3d point_b = form == PoeForm::Space ? axis.point : Eigen::Vector3d(T_b_M * axis.point);
    const Eigen::Isometry3d G = Eigen::Isometry3d(base) * frame_on_axis(direction_b, point_b);
    robot.links_.push_back({G_prev.inverse() * G, Eigen::Isometry3d::Identity(), axis.type, axis.pitch});
    G_prev = G;
  }
  robot.F_end_ = G_prev.inverse() * Eigen::Isometry3d(base) * T_b_M * Eigen::Isometry3d(tool);
  return robot.finish();
}

inline Eigen::Isometry3d Robot::frame_on_axis(const Eigen::Vector3d& direction, const Eigen::Vector3d& point) {
  const Eigen::Vector3d z = direction.normalized();
  const Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = (helper - helper.dot(z) * z).normalized();
  Eigen::Isometry3d G = Eigen::Isometry3d::Identity();
  G.linear() << x, z.cross(x), z;
  G.translation() = point;
  return G;
}

}  // namespace diffkin
