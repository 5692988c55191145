// The peers of the C++ benchmark behind an interface without Eigen types, so that each is
// compiled with the flags its library was built with (Pinocchio's wheel: no -march=native).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace bench {

/// A serial chain as plain numbers: T(q) = F_1 Rz(q_1) F_2 Rz(q_2) ... F_n Rz(q_n) F_end, each
/// F row-major 3x4 (revolute joints about their local z).
struct Chain {
  std::vector<std::array<double, 12>> F;
  std::array<double, 12> F_end;
  /// Where link i's frame has its origin, in joint frame i's coordinates after the joint's
  /// motion (a URDF's link frame need not sit on its joint frame); empty: on the joint frame.
  std::vector<std::array<double, 3>> link_origin;
};

/// Outputs of one evaluation: T row-major 4x4, J row-major 6 x n in order (v, omega).
struct Result {
  std::array<double, 16> T;
  std::vector<double> J;
};

/// Registers the Pinocchio benchmarks (URDF models and the given chains) and returns a
/// function that evaluates each named model for the correctness check.
void register_pinocchio(const std::string& urdf_dir, const std::vector<std::pair<std::string, Chain>>& chains);
Result pinocchio_hybrid(const std::string& model, const std::vector<double>& q);

/// The hybrid Jacobians of every link frame (order v, omega), row-major (links, 6, n), from
/// computeJointJacobians and getFrameJacobian of each link; registers their benchmarks.
void register_pinocchio_links(const std::vector<std::string>& models);
std::vector<double> pinocchio_links(const std::string& model, const std::vector<double>& q);

/// The same from MuJoCo (mj_kinematics, mj_comPos and mj_jacSite of each link) on the given
/// chains, written as MJCF; registers their benchmarks.
void register_mujoco_links(const std::vector<std::pair<std::string, Chain>>& chains);
std::vector<double> mujoco_links(const std::string& model, const std::vector<double>& q);

void register_kdl(const std::vector<std::pair<std::string, Chain>>& chains);
Result kdl_hybrid(const std::string& model, const std::vector<double>& q);

}  // namespace bench
