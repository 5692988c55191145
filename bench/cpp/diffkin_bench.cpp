// diffkin against Pinocchio and KDL in one run: FK plus the hybrid or space Jacobian of the
// UR5 and Panda URDFs, chains of 6 to 100 joints, and batches at every SIMD level this
// processor runs; every link's Jacobian against Pinocchio and MuJoCo. Every peer's answer is
// checked against diffkin's before anything is timed.
#include <benchmark/benchmark.h>

#include <diffkin/io.hpp>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <random>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "peers.hpp"

namespace {

struct Model {
  std::string name;
  diffkin::Robot robot;
};

std::vector<Model>& models() {
  static std::vector<Model> all;
  return all;
}

/// The robot's canonical chain as plain numbers (all joints revolute).
bench::Chain plain_chain(const diffkin::Robot& robot) {
  const std::vector<Eigen::Matrix4d> G = robot.chain_frames_home();
  bench::Chain chain;
  Eigen::Matrix4d previous = Eigen::Matrix4d::Identity();
  const auto rows = [](const Eigen::Matrix4d& F) {
    std::array<double, 12> out;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) out[4 * r + c] = F(r, c);
    }
    return out;
  };
  for (int i = 0; i < robot.chain_size(); ++i) {
    chain.F.push_back(rows(diffkin::se3::inverse(previous) * G[i]));
    previous = G[i];
  }
  chain.F_end = rows(diffkin::se3::inverse(previous) * G.back());
  diffkin::Workspace ws(robot);
  const std::vector<Eigen::Matrix4d> links = robot.frames(Eigen::VectorXd::Zero(robot.dof()), ws);
  for (int i = 0; i < robot.chain_size(); ++i) {
    const Eigen::Vector3d origin = (diffkin::se3::inverse(G[i]) * links[i + 1]).block<3, 1>(0, 3);
    chain.link_origin.push_back({origin[0], origin[1], origin[2]});
  }
  return chain;
}

/// A chain of n revolute joints with seeded random fixed transforms of about 0.1 m.
diffkin::Robot random_chain(int n) {
  std::mt19937 rng(n);
  std::normal_distribution<double> normal;
  std::vector<diffkin::ChainJoint> joints(n);
  for (auto& joint : joints) {
    Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
    joint.F.linear() = Eigen::AngleAxisd(normal(rng), axis.normalized()).toRotationMatrix();
    joint.F.translation() = 0.1 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  }
  Eigen::Isometry3d end = Eigen::Isometry3d::Identity();
  end.translation() << 0.0, 0.0, 0.1;
  return diffkin::Robot::from_chain(joints, end);
}

void check_peer(const Model& model, const char* peer,
                bench::Result (*evaluate)(const std::string&, const std::vector<double>&)) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  diffkin::Workspace ws(model.robot);
  const int n = model.robot.dof();
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> J(6, n);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> q(n);
    for (double& x : q) x = angle(rng);
    model.robot.jacobian(Eigen::Map<const Eigen::VectorXd>(q.data(), n), diffkin::Frame::Hybrid, ws, J,
                         diffkin::Order::VW);
    const Eigen::Matrix4d T = ws.end_effector();
    const bench::Result result = evaluate(model.name, q);
    double error = 0.0;
    for (int k = 0; k < 6 * n; ++k) error = std::max(error, std::abs(J.data()[k] - result.J[k]));
    for (int k = 0; k < 16; ++k) error = std::max(error, std::abs(T(k / 4, k % 4) - result.T[k]));
    if (!(error < 1e-12)) {
      std::cerr << "diffkin_bench: " << peer << " and diffkin differ by " << error << " on " << model.name << "\n";
      std::exit(1);
    }
  }
}

/// The SIMD level a benchmark runs at: the default (the best) unless one is named.
struct Level {
  std::string id;  // "" for the default
  void use() const {
    const std::vector<diffkin::SimdLevel> levels = diffkin::simd_levels();
    diffkin::set_simd_level(id.empty() ? levels.back() : diffkin::simd_level_of(id));
  }
};

/// diffkin's Jacobians of every link against a peer's, to 1e-12, before either is timed.
void check_links(const Model& model, const char* peer_name,
                 std::vector<double> (*peer_links)(const std::string&, const std::vector<double>&)) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  diffkin::Workspace ws(model.robot);
  const int n = model.robot.dof();
  const std::vector<diffkin::FrameOnLink> frames = model.robot.link_frames();
  std::vector<double> J(frames.size() * 6 * n);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<double> q(n);
    for (double& x : q) x = angle(rng);
    model.robot.jacobians(Eigen::Map<const Eigen::VectorXd>(q.data(), n), diffkin::Frame::Hybrid, ws, frames, J.data(),
                          nullptr, diffkin::Order::VW);
    const std::vector<double> peer = peer_links(model.name, q);
    double error = peer.size() == J.size() ? 0.0 : INFINITY;
    for (std::size_t k = 0; k < J.size() && k < peer.size(); ++k) error = std::max(error, std::abs(J[k] - peer[k]));
    if (!(error < 1e-12)) {
      std::cerr << "diffkin_bench: " << peer_name << "'s link Jacobians and diffkin's differ by " << error << " on "
                << model.name << "\n";
      std::exit(1);
    }
  }
}

/// Every link's hybrid Jacobian from one walk (Robot::jacobians).
void links(benchmark::State& state, const diffkin::Robot* robot) {
  diffkin::Workspace ws(*robot);
  const std::vector<diffkin::FrameOnLink> frames = robot->link_frames();
  std::vector<double> J(frames.size() * 6 * robot->dof());
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(robot->dof(), 0.2, -0.6);
  for (auto _ : state) {
    robot->jacobians(q, diffkin::Frame::Hybrid, ws, frames, J.data(), nullptr, diffkin::Order::VW);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
}

void single(benchmark::State& state, const diffkin::Robot* robot, diffkin::Frame frame, bool jacobian,
            const Level& level = {}) {
  level.use();
  diffkin::Workspace ws(*robot);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(robot->dof(), 0.2, -0.6);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, robot->dof());
  Eigen::Matrix4d T;
  for (auto _ : state) {
    if (jacobian) {
      robot->jacobian(q, frame, ws, J);
      T = ws.end_effector();
    } else {
      T = robot->fk(q, ws);
    }
    benchmark::DoNotOptimize(J.data());
    benchmark::DoNotOptimize(T.data());
    benchmark::ClobberMemory();
  }
}

/// N configurations: the Jacobians in frame, and the poses unless jacobian_only.
void batch(benchmark::State& state, const diffkin::Robot* robot, diffkin::Frame frame, int threads, bool jacobian_only,
           const Level& level) {
  level.use();
  const std::size_t N = state.range(0);
  const int n = robot->dof();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::vector<double> Q(N * n), J(N * 6 * n), T(N * 16);
  for (double& x : Q) x = angle(rng);
  for (auto _ : state) {
    robot->jacobian_batch(Q.data(), N, frame, J.data(), jacobian_only ? nullptr : T.data(), diffkin::Order::WV,
                          threads);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * N);
}

#if defined(__x86_64__)
/// Fills whole cache lines [line, end) with non-temporal stores, 32 bytes a store (AVX; the
/// write bandwidth is the same with 64-byte stores).
__attribute__((target("avx"))) void stream_lines_avx(double* line, double* end) {
  for (const __m256d value = _mm256_set1_pd(1.0); line < end; line += 8) {
    _mm256_stream_pd(line, value);
    _mm256_stream_pd(line + 4, value);
  }
  _mm_sfence();
}
#endif

void stream_lines(double* line, double* end) {
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx")) return stream_lines_avx(line, end);
  for (const __m128d value = _mm_set1_pd(1.0); line < end; line += 2) _mm_stream_pd(line, value);
  _mm_sfence();
#else
  std::fill(line, end, 1.0);
#endif
}

/// What memory allows a batch that is written past the caches: N results of `bytes` each,
/// whole cache lines with non-temporal stores and nothing else, shared out over `threads`
/// threads of the thread pool as the batch's are (0: all of them).
void memory_floor(benchmark::State& state, std::size_t bytes, int threads) {
  const std::size_t N = state.range(0);
  diffkin::ThreadPool& pool = diffkin::ThreadPool::shared();
  const std::size_t shares = threads > 0 ? std::size_t(threads) : pool.threads();
  const std::size_t lines = N * bytes / 64, per_share = (lines + shares - 1) / shares;
  const auto free = [](double* p) { std::free(p); };
  std::unique_ptr<double, decltype(free)> results(static_cast<double*>(std::aligned_alloc(64, lines * 64)), free);
  std::fill(results.get(), results.get() + 8 * lines, 0.0);  // the pages in place before the clock starts
  const auto write = [&](std::size_t share) {
    double* line = results.get() + 8 * share * per_share;
    double* const end = results.get() + 8 * std::min(lines, (share + 1) * per_share);
    stream_lines(line, end);
  };
  for (auto _ : state) {
    pool.run(shares, write);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * N);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string urdf_dir = DIFFKIN_SPEC_DIR "/vectors/urdf";
  models().push_back({"ur5", diffkin::load(urdf_dir + "/ur5.urdf", "base_link", "tool0")});
  models().push_back({"panda", diffkin::load(urdf_dir + "/panda.urdf", "panda_link0", "panda_link8")});
  std::vector<std::pair<std::string, bench::Chain>> chains;
  for (int n : {6, 12, 25, 50, 100}) {
    models().push_back({"chain" + std::to_string(n), random_chain(n)});
  }
  for (const Model& model : models()) {
    if (model.name.rfind("chain", 0) == 0) chains.emplace_back(model.name, plain_chain(model.robot));
  }
  std::vector<std::pair<std::string, bench::Chain>> peer_chains = chains;
  peer_chains.emplace_back("ur5", plain_chain(models()[0].robot));
  peer_chains.emplace_back("panda", plain_chain(models()[1].robot));
  bench::register_pinocchio(urdf_dir, chains);
  bench::register_kdl(peer_chains);
  std::vector<std::string> names;
  for (const Model& model : models()) names.push_back(model.name);
  bench::register_pinocchio_links(names);
  bench::register_mujoco_links(peer_chains);
  for (const Model& model : models()) {
    check_links(model, "Pinocchio", bench::pinocchio_links);
    check_links(model, "MuJoCo", bench::mujoco_links);
    const diffkin::Robot* robot_links = &model.robot;
    benchmark::RegisterBenchmark(("links/hybrid/" + model.name + "/diffkin").c_str(),
                                 [robot_links](benchmark::State& s) { links(s, robot_links); });
  }
  for (const Model& model : models()) {
    check_peer(model, "Pinocchio", bench::pinocchio_hybrid);
    check_peer(model, "KDL", bench::kdl_hybrid);
    const diffkin::Robot* robot = &model.robot;
    benchmark::RegisterBenchmark(("single/hybrid/" + model.name + "/diffkin").c_str(),
                                 [robot](benchmark::State& s) { single(s, robot, diffkin::Frame::Hybrid, true); });
    benchmark::RegisterBenchmark(("single/space/" + model.name + "/diffkin").c_str(),
                                 [robot](benchmark::State& s) { single(s, robot, diffkin::Frame::Space, true); });
    benchmark::RegisterBenchmark(("single/fk/" + model.name + "/diffkin").c_str(),
                                 [robot](benchmark::State& s) { single(s, robot, diffkin::Frame::Space, false); });
  }
  // The standard-DH UR5 of models/ur5.json, the robot of the Java benchmark (java/bench).
  static const diffkin::Robot ur5_dh = diffkin::load("ur5");
  benchmark::RegisterBenchmark("single/hybrid/ur5-dh/diffkin",
                               [](benchmark::State& s) { single(s, &ur5_dh, diffkin::Frame::Hybrid, true); });
  // Batches at every level this processor runs (the default one is the last).
  std::vector<Level> levels;
  for (diffkin::SimdLevel level : diffkin::simd_levels()) levels.push_back({diffkin::simd_level_id(level)});
  const diffkin::Robot* ur5 = &models()[0].robot;
  const diffkin::Robot* panda = &models()[1].robot;
  for (const Level& level : levels) {
    // The single call at this level, for the batches of 1 to 3 below.
    benchmark::RegisterBenchmark(("single/hybrid/ur5/diffkin/" + level.id).c_str(), [ur5, level](benchmark::State& s) {
      single(s, ur5, diffkin::Frame::Hybrid, true, level);
    });
    for (bool jacobian_only : {false, true}) {
      for (int threads : {1, 0}) {
        const std::string name = std::string(jacobian_only ? "batch/jacobian-only" : "batch/hybrid") + "/ur5/diffkin/" +
                                 level.id + "/threads:" + (threads ? "1" : "all");
        auto* b = benchmark::RegisterBenchmark(name.c_str(), [ur5, threads, jacobian_only, level](benchmark::State& s) {
          batch(s, ur5, diffkin::Frame::Hybrid, threads, jacobian_only, level);
        });
        if (threads == 1 && jacobian_only) b->Arg(1)->Arg(2)->Arg(3);
        b->RangeMultiplier(8)->Range(8, 262144)->UseRealTime();
      }
    }
    // The Panda, and the other cases of the targets (UR5 space; Panda hybrid and space), one thread.
    for (bool jacobian_only : {false, true}) {
      for (const auto& [robot_index, frame] :
           {std::pair{0, diffkin::Frame::Space}, std::pair{1, diffkin::Frame::Hybrid},
            std::pair{1, diffkin::Frame::Space}}) {
        if (jacobian_only && frame == diffkin::Frame::Space) continue;
        const Model& model = models()[robot_index];
        const diffkin::Robot* robot = &model.robot;
        const std::string name = std::string("batch/") +
                                 (jacobian_only                    ? "jacobian-only"
                                  : frame == diffkin::Frame::Space ? "space"
                                                                   : "hybrid") +
                                 "/" + model.name + "/diffkin/" + level.id + "/threads:1";
        benchmark::RegisterBenchmark(name.c_str(),
                                     [robot, frame, jacobian_only, level](benchmark::State& s) {
                                       batch(s, robot, frame, 1, jacobian_only, level);
                                     })
            ->Arg(512)
            ->Arg(4096)
            ->Arg(32768)
            ->UseRealTime();
      }
    }
    // The Panda's reference for the Python batches: Jacobians only, all cores.
    benchmark::RegisterBenchmark(
        ("batch/jacobian-only/panda/diffkin/" + level.id + "/threads:all").c_str(),
        [panda, level](benchmark::State& s) { batch(s, panda, diffkin::Frame::Hybrid, 0, true, level); })
        ->Arg(32768)
        ->UseRealTime();
  }
  // The floor under the UR5 batches past the caches: 416 bytes a configuration (J and T),
  // 288 (J only).
  for (const auto& [label, bytes] : {std::pair{"hybrid", 416}, std::pair{"jacobian-only", 288}}) {
    for (int threads : {1, 0}) {
      const std::string name = std::string("memory/") + label + "/ur5/threads:" + (threads ? "1" : "all");
      benchmark::RegisterBenchmark(name.c_str(),
                                   [bytes = bytes, threads](benchmark::State& s) { memory_floor(s, bytes, threads); })
          ->Arg(32768)
          ->Arg(262144)
          ->UseRealTime();
    }
  }
  std::cerr << "diffkin_bench: Pinocchio, KDL and MuJoCo agree with diffkin to 1e-12 on every model\n";
  benchmark::AddCustomContext("stream_threshold_bytes", std::to_string(diffkin::kernel::stream_threshold()));
  benchmark::AddCustomContext("simd_levels", diffkin::kernel::level_list(diffkin::simd_levels()));
  benchmark::AddCustomContext("simd_dispatch", DIFFKIN_SIMD_DISPATCH ? "on" : "off");
  benchmark::AddCustomContext("threads", std::to_string(diffkin::threads()));
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
