// Generated code against diffkin's generic single path, in one run: the hybrid Jacobian
// of the UR5 (its DH model file and its URDF) from the header diffkin codegen writes
// (bench/symbolic.py generates ur5_dh.hpp and ur5_urdf.hpp before building this) and
// from Robot::jacobian with a kept Workspace. Both answers are compared before timing.
#include <benchmark/benchmark.h>

#include <diffkin/io.hpp>
#include <cstdlib>
#include <iostream>
#include <random>
#include <vector>

#include "ur5_dh.hpp"
#include "ur5_urdf.hpp"

namespace {

constexpr int kConfigurations = 64;  // cycled, so that no single q is what is measured

std::vector<Eigen::Matrix<double, 6, 1>> configurations() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159);
  std::vector<Eigen::Matrix<double, 6, 1>> out(kConfigurations);
  for (auto& q : out) {
    for (int i = 0; i < 6; ++i) q[i] = angle(rng);
  }
  return out;
}

diffkin::Robot ur5(const std::string& which) {
  return which == "dh" ? diffkin::load(DIFFKIN_MODELS_DIR "/ur5.json")
                       : diffkin::load(DIFFKIN_SPEC_DIR "/vectors/urdf/ur5.urdf", "base_link", "tool0");
}

template <class Generated>
void check(const std::string& which, Generated generated) {
  diffkin::Robot robot = ur5(which);
  diffkin::Workspace ws(robot);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 6);
  Eigen::Matrix<double, 6, 6> J_generated;
  for (const auto& q : configurations()) {
    robot.jacobian(q, diffkin::Frame::Hybrid, ws, J);
    generated(q, J_generated);
    if ((J - J_generated).cwiseAbs().maxCoeff() > 1e-12) {
      std::cerr << "codegen_bench: the generated " << which << " Jacobian differs from diffkin's\n";
      std::exit(1);
    }
  }
}

void generic(benchmark::State& state, const std::string& which) {
  diffkin::Robot robot = ur5(which);
  diffkin::Workspace ws(robot);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 6);
  const auto Q = configurations();
  int k = 0;
  for (auto _ : state) {
    robot.jacobian(Q[k], diffkin::Frame::Hybrid, ws, J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

template <class Generated>
void generated(benchmark::State& state, Generated function) {
  Eigen::Matrix<double, 6, 6> J;
  const auto Q = configurations();
  int k = 0;
  for (auto _ : state) {
    function(Q[k], J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

}  // namespace

int main(int argc, char** argv) {
  check("dh", ur5_dh::jacobian_hybrid);
  check("urdf", ur5_urdf::jacobian_hybrid);
  benchmark::RegisterBenchmark("generic/ur5-dh/hybrid", generic, std::string("dh"));
  benchmark::RegisterBenchmark("generated/ur5-dh/hybrid", generated<decltype(&ur5_dh::jacobian_hybrid)>,
                               &ur5_dh::jacobian_hybrid);
  benchmark::RegisterBenchmark("generic/ur5-urdf/hybrid", generic, std::string("urdf"));
  benchmark::RegisterBenchmark("generated/ur5-urdf/hybrid", generated<decltype(&ur5_urdf::jacobian_hybrid)>,
                               &ur5_urdf::jacobian_hybrid);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
