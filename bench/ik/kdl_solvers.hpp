// KDL's position IK solvers behind an interface without Eigen types: the benchmark's side of
// diffkin sees none of KDL's headers (bench/ik/CMakeLists.txt says how both are compiled).
#pragma once

#include <array>
#include <memory>
#include <vector>

namespace bench {

/// A serial chain of revolute joints about their local z: T(q) = F_0 Rz(q_1) F_1 ... Rz(q_n) F_n,
/// each F row-major 3x4, with joint limits.
struct RevoluteChain {
  std::vector<std::array<double, 12>> F;  // n + 1 fixed transforms
  std::vector<double> lower, upper;
};

/// ChainIkSolverPos_LMA (unit weights, E < 1e-12, 500 iterations) and ChainIkSolverPos_NR_JL
/// (ChainIkSolverVel_pinv, 100 iterations, eps 1e-6) on one chain, as a user sets them up.
class KdlSolvers {
 public:
  explicit KdlSolvers(const RevoluteChain& chain);
  ~KdlSolvers();
  /// T_target row-major 4x4; writes n joint values; returns KDL's error code.
  int lma(const double* q0, const double* T_target, double* q_out);
  int nr_jl(const double* q0, const double* T_target, double* q_out);
  /// FK by KDL's ChainFkSolverPos_recursive, row-major 4x4: to check the chain.
  void fk(const double* q, double* T_out);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace bench
