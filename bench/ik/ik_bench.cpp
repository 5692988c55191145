// Inverse kinematics against KDL on the same targets: diffkin's ik::solve (with and without
// restarts, and ik::solve_batch over all cores) and KDL's ChainIkSolverPos_LMA and
// ChainIkSolverPos_NR_JL, each target timed alone, in CPU time (the machines these run on
// are shared: wall time there measures the other work as much as the solver) and in wall
// time. Every solver's answer is judged by
// diffkin's FK the same way (bench/python/ik_bench.py does the Python peers).
//
//   ik_bench TARGETS.json RESULTS.json
//
// TARGETS.json (bench/ik/peers.py writes it): per robot its model (with limits), the
// targets (N row-major 4x4), a fixed random start and the nominal start.
#include <diffkin/ik.hpp>
#include <diffkin/io.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <time.h>
#include <vector>

#include "kdl_solvers.hpp"

namespace {

using Clock = std::chrono::steady_clock;

/// Success: FK of the answer within these of the target, and q within the limits.
constexpr double kPositionTolerance = 1e-5;  // m
constexpr double kRotationTolerance = 1e-5;  // rad
constexpr double kLimitSlack = 1e-9;

struct Outcome {
  std::size_t reached = 0;        // the pose within the tolerances
  std::size_t within_limits = 0;  // the pose reached and q within the limits: a success
  std::vector<double> seconds;    // CPU time per solve, every thread of the process
  double wall = 0.0;              // wall time of all solves
};

/// The CPU time of the process (all its threads), in seconds.
double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Judge {
  const diffkin::Robot& robot;
  diffkin::Workspace ws;
  Eigen::VectorXd lower, upper;
  explicit Judge(const diffkin::Robot& r) : robot(r), ws(r), lower(r.dof()), upper(r.dof()) {
    for (int k = 0; k < r.dof(); ++k) {
      lower[k] = r.joint_info()[r.chain_index(k)].lower;
      upper[k] = r.joint_info()[r.chain_index(k)].upper;
    }
  }
  void score(const Eigen::VectorXd& q, const Eigen::Matrix4d& T_target, Outcome& outcome) {
    if (!q.allFinite()) return;
    const Eigen::Matrix4d T = robot.fk(q, ws);
    const double position = (T.topRightCorner<3, 1>() - T_target.topRightCorner<3, 1>()).norm();
    const double rotation =
        Eigen::AngleAxisd(Eigen::Matrix3d(T.topLeftCorner<3, 3>().transpose() * T_target.topLeftCorner<3, 3>()))
            .angle();
    if (!(position <= kPositionTolerance && rotation <= kRotationTolerance)) return;
    ++outcome.reached;
    const bool inside = ((q - lower).array() >= -kLimitSlack).all() && ((upper - q).array() >= -kLimitSlack).all();
    outcome.within_limits += inside;
  }
};

nlohmann::json summary(const std::string& solver, const Outcome& outcome) {
  std::vector<double> t = outcome.seconds;
  std::sort(t.begin(), t.end());
  double sum = 0.0;
  for (double x : t) sum += x;
  const std::size_t N = t.size();
  return {{"solver", solver},
          {"targets", N},
          {"reached", outcome.reached},
          {"success", outcome.within_limits},
          {"mean_s", sum / N},
          {"median_s", t[N / 2]},
          {"p99_s", t[std::min(N - 1, std::size_t(0.99 * N))]},
          {"max_s", t.back()},
          {"wall_mean_s", outcome.wall / N}};
}

/// The robot's canonical chain as plain numbers (every joint revolute, as in the three robots
/// benchmarked), with its limits.
bench::RevoluteChain plain_chain(const diffkin::Robot& robot, const Eigen::VectorXd& lower,
                                 const Eigen::VectorXd& upper) {
  const std::vector<Eigen::Matrix4d> G = robot.chain_frames_home();
  bench::RevoluteChain chain;
  const auto rows = [](const Eigen::Matrix4d& F) {
    std::array<double, 12> out;
    for (int k = 0; k < 12; ++k) out[k] = F(k / 4, k % 4);
    return out;
  };
  chain.F.push_back(rows(G[0]));
  for (int i = 0; i < robot.chain_size(); ++i) chain.F.push_back(rows(diffkin::se3::inverse(G[i]) * G[i + 1]));
  chain.lower.assign(lower.data(), lower.data() + lower.size());
  chain.upper.assign(upper.data(), upper.data() + upper.size());
  return chain;
}

Eigen::VectorXd vector_of(const nlohmann::json& values) {
  Eigen::VectorXd v(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) v[i] = values[i].get<double>();
  return v;
}

template <class Solve>
Outcome run(const std::vector<Eigen::Matrix4d>& targets, Judge& judge, Solve solve) {
  Outcome outcome;
  outcome.seconds.reserve(targets.size());
  Eigen::VectorXd q(judge.robot.dof());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const auto wall = Clock::now();
    const double start = cpu_seconds();
    solve(i, targets[i], q);
    outcome.seconds.push_back(cpu_seconds() - start);
    outcome.wall += std::chrono::duration<double>(Clock::now() - wall).count();
    judge.score(q, targets[i], outcome);
  }
  return outcome;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: ik_bench TARGETS.json RESULTS.json\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  const nlohmann::json input = nlohmann::json::parse(in);
  nlohmann::json results = nlohmann::json::array();
  for (const nlohmann::json& entry : input["robots"]) {
    const std::string name = entry["name"];
    const diffkin::Robot robot = diffkin::from_json(entry["model"], name);
    const int n = robot.dof();
    std::vector<Eigen::Matrix4d> targets;
    std::vector<double> flat;
    for (const nlohmann::json& T : entry["targets"]) {
      Eigen::Matrix4d M;
      for (int k = 0; k < 16; ++k) M(k / 4, k % 4) = T[k].get<double>();
      targets.push_back(M);
      for (int k = 0; k < 16; ++k) flat.push_back(T[k].get<double>());
    }
    Judge judge(robot);
    // KDL, built from the same chain and checked against diffkin's FK first.
    bench::KdlSolvers kdl(plain_chain(robot, judge.lower, judge.upper));
    {
      const Eigen::VectorXd q = vector_of(entry["starts"]["random"]);
      Eigen::Matrix<double, 4, 4, Eigen::RowMajor> T_kdl;
      kdl.fk(q.data(), T_kdl.data());
      diffkin::Workspace ws(robot);
      const double error = (Eigen::Matrix4d(T_kdl) - robot.fk(q, ws)).cwiseAbs().maxCoeff();
      if (!(error < 1e-12)) {
        std::cerr << "ik_bench: KDL's chain of " << name << " differs from diffkin's by " << error << "\n";
        return 1;
      }
    }
    for (const char* start_name : {"random", "nominal"}) {
      const Eigen::VectorXd q0 = vector_of(entry["starts"][start_name]);
      nlohmann::json solvers = nlohmann::json::array();
      diffkin::ik::IkWorkspace ws(robot);
      diffkin::ik::IkResult result;
      diffkin::ik::IkOptions options;
      long iterations = 0, restarted = 0;
      Outcome mine = run(targets, judge, [&](std::size_t i, const Eigen::Matrix4d& T, Eigen::VectorXd& q) {
        options.seed = i;
        diffkin::ik::solve(robot, T, q0, options, ws, result);
        q = result.q;
        iterations += result.iterations;
        restarted += result.restart > 0;
      });
      nlohmann::json row = summary("diffkin", mine);
      row["iterations_mean"] = double(iterations) / targets.size();
      row["restarted"] = restarted;
      solvers.push_back(row);
      diffkin::ik::IkOptions once = options;
      once.max_restarts = 0;
      solvers.push_back(summary("diffkin, no restarts",
                                run(targets, judge, [&](std::size_t i, const Eigen::Matrix4d& T, Eigen::VectorXd& q) {
                                  once.seed = i;
                                  diffkin::ik::solve(robot, T, q0, once, ws, result);
                                  q = result.q;
                                })));
      {  // the batch over all cores: its CPU time and wall time shared out over the targets
        std::vector<diffkin::ik::IkResult> batch(targets.size());
        const auto wall = Clock::now();
        const double start = cpu_seconds();
        diffkin::ik::solve_batch(robot, flat.data(), targets.size(), q0.data(), 1, options, batch.data(), 0);
        const double seconds = cpu_seconds() - start;
        Outcome outcome;
        outcome.wall = std::chrono::duration<double>(Clock::now() - wall).count();
        for (std::size_t i = 0; i < targets.size(); ++i) judge.score(batch[i].q, targets[i], outcome);
        outcome.seconds.assign(targets.size(), seconds / targets.size());
        nlohmann::json batch_row = summary("diffkin, batch (all cores)", outcome);
        batch_row["cores"] = diffkin::ThreadPool::shared().threads();
        solvers.push_back(batch_row);
      }
      const auto row_major = [](const Eigen::Matrix4d& T) {
        std::array<double, 16> out;
        for (int k = 0; k < 16; ++k) out[k] = T(k / 4, k % 4);
        return out;
      };
      solvers.push_back(
          summary("KDL LMA", run(targets, judge, [&](std::size_t, const Eigen::Matrix4d& T, Eigen::VectorXd& q) {
                    kdl.lma(q0.data(), row_major(T).data(), q.data());
                  })));
      solvers.push_back(
          summary("KDL NR_JL", run(targets, judge, [&](std::size_t, const Eigen::Matrix4d& T, Eigen::VectorXd& q) {
                    kdl.nr_jl(q0.data(), row_major(T).data(), q.data());
                  })));
      results.push_back({{"robot", name}, {"start", start_name}, {"solvers", solvers}});
      std::cerr << "ik_bench: " << name << " from the " << start_name << " start done\n";
    }
  }
  std::ofstream(argv[2]) << results.dump(1) << "\n";
  return 0;
}
