// The batched kernels (SIMD across configurations, threads across cores) give the single
// path's results to 1e-12 (relative to the size of the values, which reach 1e5 m for the
// prismatic joints driven to 2e5 below), for every frame, order, joint type and mimic joints.
#include <time.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "support.hpp"

namespace diffkin::test {
namespace {

void expect_batch_equals_single(const Robot& robot, std::size_t N, int threads) {
  std::mt19937 rng(static_cast<unsigned>(N) + threads);
  const int n = robot.dof();
  std::vector<double> Q(N * n);
  std::uniform_real_distribution<double> angle(-4.0, 4.0);
  for (double& x : Q) x = angle(rng);
  Q[0] = 2e5;  // beyond the polynomial's range: the batch falls back to std::sin for this lane
  for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
    for (Order order : {Order::WV, Order::VW}) {
      std::vector<double> J(N * 6 * n), T(N * 16);
      robot.jacobian_batch(Q.data(), N, frame, J.data(), T.data(), order, threads);
      for (std::size_t k = 0; k < N; ++k) {
        const Eigen::Map<const Eigen::VectorXd> q(Q.data() + k * n, n);
        const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>> J_k(J.data() + 6 * n * k, 6,
                                                                                              n);
        const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> T_k(T.data() + 16 * k);
        const Matrix6Xd J_single = jacobian(robot, q, frame, order);
        const Eigen::Matrix4d T_single = fk(robot, q);
        // Columns are differences of positions (p - o), so their rounding scales with |T|.
        const double scale = std::max({1.0, J_single.cwiseAbs().maxCoeff(), T_single.cwiseAbs().maxCoeff()});
        expect_near(J_k, J_single, 1e-12 * scale, "batch jacobian " + std::to_string(k));
        expect_near(T_k, T_single, 1e-12 * scale, "batch pose " + std::to_string(k));
      }
    }
  }
  std::vector<double> T(N * 16);
  robot.fk_batch(Q.data(), N, T.data(), threads);
  for (std::size_t k = 0; k < N; ++k) {
    const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> T_k(T.data() + 16 * k);
    const Eigen::Matrix4d T_single = fk(robot, Eigen::Map<const Eigen::VectorXd>(Q.data() + k * n, n));
    expect_near(T_k, T_single, 1e-12 * std::max(1.0, T_single.cwiseAbs().maxCoeff()), "fk_batch");
  }
}

TEST(Batch, EqualsTheSinglePath) {
  std::mt19937 rng(50);
  const std::vector<Robot> robots = {random_dh_robot(rng, 6, DHConvention::Standard),
                                     random_dh_robot(rng, 7, DHConvention::Modified),
                                     random_poe_robot(rng, 9, PoeForm::Space), load("stanford")};
  for (const Robot& robot : robots) {
    for (std::size_t N : {1, 3, 7, 8, 9, 19, 33})
      expect_batch_equals_single(robot, N, 1);  // 19, 33: two packs and more, and a rest, at every level
    expect_batch_equals_single(robot, 1500, 2);
  }
}

/// A chain of revolute joints whose axes are given in the world at home: axis i through
/// point[i] along direction[i].
Robot axes_robot(const std::vector<Eigen::Vector3d>& point, const std::vector<Eigen::Vector3d>& direction) {
  std::vector<ChainJoint> joints(point.size());
  Eigen::Isometry3d previous = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < point.size(); ++i) {
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    frame.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), direction[i]).toRotationMatrix();
    frame.translation() = point[i];
    joints[i].F = previous.inverse() * frame;
    joints[i].type = i % 3 == 2 ? JointType::Screw : JointType::Revolute;
    joints[i].pitch = i % 3 == 2 ? 0.05 : 0.0;
    previous = frame;
  }
  Eigen::Isometry3d F_end = Eigen::Isometry3d::Identity();
  F_end.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  return Robot::from_chain(joints, F_end);
}

TEST(Batch, AwkwardAxes) {
  // Axes parallel, parallel up to rounding, coincident, nearly parallel (their common
  // normal's foot 1e5 m away), crossing at right angles and at other angles.
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d tilted = Eigen::Vector3d(1e-6, 0.0, 1.0).normalized();
  const Eigen::Vector3d rounded = Eigen::AngleAxisd(1e-17, x) * z;
  const Robot robot = axes_robot({{0, 0, 0},
                                  {0.4, 0, 0.1},
                                  {0.8, 0.1, 0.1},
                                  {0.8, 0.1, 0.1},
                                  {0.9, 0.1, 0.5},
                                  {1.0, 0.3, 0.5},
                                  {1.0, 0.3, 0.2},
                                  {1.0, 0.5, 0.2}},
                                 {z, z, rounded, rounded, tilted, x, Eigen::Vector3d(0, 1, 1).normalized(), z});
  for (std::size_t N : {8, 19}) expect_batch_equals_single(robot, N, 1);
  // Axes 3e-12 rad apart that meet 0.47 m away (found by jqwik in the Java walk, which takes
  // the same plan): the offset across the first axis, 1.5e-12 m, has no digits to give the
  // common normal a direction, and the moved frame must stay rigid all the same.
  std::mt19937 rng(53);
  for (int k = 0; k < 20; ++k) {
    const Robot tilted = Robot::from_dh(
        {{JointType::Revolute, 0, 0, 0, 0}, {JointType::Revolute, 0, -3.141487070479343e-12, -0.466965228385, 0}},
        DHConvention::Modified, random_pose(rng), random_pose(rng));
    expect_batch_equals_single(tilted, 8, 1);
  }
}

/// Standard DH's Rz(theta) Tz(d) Tx(a) Rx(alpha).
Eigen::Matrix4d dh_link(double theta, double d, double a, double alpha) {
  Eigen::Matrix4d A = Eigen::Matrix4d::Identity();
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
  A << ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0, sa, ca, d, 0, 0, 0, 1;
  return A;
}

TEST(Batch, PlansTheModifiedDhFormWhereItHolds) {
  // A chain whose steps are DH links (the UR5's table, then random tables) takes the cheap
  // form at every link; a step between axes not quite parallel (tilted by 1e-6 rad across
  // their 0.3 m offset, so that their common normal's foot is 3e5 m away) keeps a general
  // product.
  std::mt19937 rng(52);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), length(-0.5, 0.5);
  std::vector<std::vector<std::array<double, 4>>> tables = {{{0, 0.089159, 0, M_PI / 2},
                                                             {0, 0, -0.425, 0},
                                                             {0, 0, -0.39225, 0},
                                                             {0, 0.10915, 0, M_PI / 2},
                                                             {0, 0.09465, 0, -M_PI / 2},
                                                             {0, 0.0823, 0, 0}}};
  for (int t = 0; t < 20; ++t) {
    tables.emplace_back();
    for (int i = 0; i < 7; ++i) tables.back().push_back({angle(rng), length(rng), length(rng), angle(rng)});
  }
  for (const auto& table : tables) {
    kernel::Chain chain;
    std::vector<Eigen::Matrix4d> F = {random_pose(rng)};
    for (std::size_t i = 0; i < table.size(); ++i) {
      const Eigen::Matrix4d A = dh_link(table[i][0], table[i][1], table[i][2], table[i][3]);
      if (i + 1 < table.size())
        F.push_back(A);
      else
        chain.F_end = A;
      chain.kind.push_back(kernel::Chain::Revolute);
    }
    kernel::plan_batch_walk(chain, F);
    for (int i = 1; i < chain.size(); ++i) EXPECT_FALSE(chain.batch_link[i].general) << "link " << i;
  }
  kernel::Chain chain;
  chain.kind.assign(3, kernel::Chain::Revolute);
  std::vector<Eigen::Matrix4d> steps;
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  steps.push_back(F);
  F.block<3, 1>(0, 3) << 0.3, 0.0, 0.1;  // parallel to the first, 0.3 m away
  steps.push_back(F);
  F.block<3, 3>(0, 0) = Eigen::AngleAxisd(1e-6, Eigen::Vector3d::UnitX()).toRotationMatrix();
  F.block<3, 1>(0, 3) << 0.0, 0.3, 0.1;  // 0.3 m away across the tilt
  steps.push_back(F);
  kernel::plan_batch_walk(chain, steps);
  EXPECT_FALSE(chain.batch_link[1].general);
  EXPECT_DOUBLE_EQ(chain.batch_link[1].a, 0.3);
  EXPECT_EQ(chain.batch_link[1].sin_alpha, 0.0);
  EXPECT_EQ(chain.batch_link[1].cos_alpha, 1.0);
  EXPECT_DOUBLE_EQ(chain.batch_link[1].d0, 0.1);
  EXPECT_TRUE(chain.batch_link[2].general);
}

TEST(Batch, MimicJoints) {
  const Robot robot =
      urdf::from_urdf(R"(<robot name="m"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
    <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.3" rpy="0.2 0 0"/><axis xyz="0 1 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j2" type="prismatic"><parent link="b"/><child link="c"/><origin xyz="0.3 0 0"/><axis xyz="1 0 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j3" type="revolute"><parent link="c"/><child link="d"/><origin xyz="0 0.1 0"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1" multiplier="-2" offset="0.3"/></joint></robot>)");
  ASSERT_EQ(robot.dof(), 2);
  expect_batch_equals_single(robot, 19, 1);
}

TEST(Batch, StreamsResultsLargerThanTheCaches) {
  // Results beyond kernel::stream_threshold() go out with non-temporal stores, whole cache
  // lines only: here into arrays one double off a line, with a partial last pack.
  const Robot robot = load("ur5");
  const int n = robot.dof();
  const std::size_t N = kernel::stream_threshold() / (sizeof(double) * (6 * n + 16)) + 13;
  std::mt19937 rng(54);
  std::uniform_real_distribution<double> angle(-4.0, 4.0);
  std::vector<double> Q(N * n), J_memory(N * 6 * n + 8), T_memory(N * 16 + 8);
  for (double& x : Q) x = angle(rng);
  const auto off_the_line = [](std::vector<double>& memory) {
    double* p = memory.data();
    while (reinterpret_cast<std::uintptr_t>(p) % 64 != 8) ++p;
    return p;
  };
  double* const J = off_the_line(J_memory);
  double* const T = off_the_line(T_memory);
  for (int threads : {1, 2}) {
    robot.jacobian_batch(Q.data(), N, Frame::Hybrid, J, T, Order::WV, threads);
    for (std::size_t k = 0; k < N; ++k) {
      const Eigen::Map<const Eigen::VectorXd> q(Q.data() + k * n, n);
      const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>> J_k(J + 6 * n * k, 6, n);
      const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> T_k(T + 16 * k);
      expect_near(J_k, jacobian(robot, q, Frame::Hybrid, Order::WV), 1e-12, "streamed jacobian " + std::to_string(k));
      expect_near(T_k, fk(robot, q), 1e-12, "streamed pose " + std::to_string(k));
    }
  }
}

TEST(Batch, RejectsNonFiniteValues) {
  const Robot robot = load("ur5");
  std::vector<double> Q(6 * 20, 0.1), J(6 * 6 * 20);
  Q[6 * 13 + 4] = std::nan("");
  try {
    robot.jacobian_batch(Q.data(), 20, Frame::Hybrid, J.data());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), "non_finite");
    EXPECT_NE(std::string(e.what()).find("q[13][4]"), std::string::npos) << e.what();
  }
}

TEST(ThreadPool, RunsEveryTaskOnceAndRethrows) {
  ThreadPool pool(3);
  ASSERT_EQ(pool.threads(), 4u);
  for (std::size_t count : {1, 2, 4, 9}) {
    std::vector<std::atomic<int>> ran(count);
    pool.run(count, [&](std::size_t i) { ++ran[i]; });
    for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(ran[i], 1) << "task " << i << " of " << count;
  }
  EXPECT_THROW(pool.run(4,
                        [](std::size_t i) {
                          if (i == 2) throw Error(errc::wrong_shape, "task 2");
                        }),
               Error);
  // Runs from several threads at once: one spreads over the pool, the others run alone.
  std::atomic<int> total{0};
  std::vector<std::thread> callers;
  for (int t = 0; t < 4; ++t) {
    callers.emplace_back([&] {
      for (int k = 0; k < 50; ++k) pool.run(4, [&](std::size_t) { ++total; });
    });
  }
  for (std::thread& caller : callers) caller.join();
  EXPECT_EQ(total, 4 * 50 * 4);
}

TEST(ThreadPool, BatchesInsideATaskRunOnTheTasksThread) {
  // A batch called from a pool task (a user's own parallel loop over robots) neither waits
  // for the pool it runs on nor tries the run mutex its thread holds.
  ThreadPool pool(2);
  std::mt19937 rng(61);
  const Robot robot = random_dh_robot(rng, 6, DHConvention::Standard);
  std::atomic<int> elsewhere{0};
  pool.run(2, [&](std::size_t) {
    const std::thread::id mine = std::this_thread::get_id();
    pool.run(4, [&](std::size_t) {
      if (std::this_thread::get_id() != mine) ++elsewhere;
    });
    expect_batch_equals_single(robot, 600, 2);
  });
  EXPECT_EQ(elsewhere.load(), 0);
}

TEST(ThreadPool, LeavesSleepingWorkersAsleepWithoutWake) {
  // Long after its last run the worker sleeps; a run that does not wake it takes its task.
  ThreadPool pool(1);
  pool.run(2, [](std::size_t) {});
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(pool.warm());
  std::vector<std::thread::id> ran(2);
  pool.run(2, [&](std::size_t i) { ran[i] = std::this_thread::get_id(); }, false);
  EXPECT_EQ(ran[0], std::this_thread::get_id());
  EXPECT_EQ(ran[1], std::this_thread::get_id());
}

TEST(ThreadPool, WorkersStopSpinningWithinTheBound) {
  // After a run the workers spin for ThreadPool::kSpin (200 us), then sleep: soon after, all
  // are asleep, and the process spends no processor time while the caller sleeps.
  ThreadPool pool(3);
  std::atomic<int> ran{0};
  pool.run(4, [&](std::size_t) { ++ran; });
  EXPECT_EQ(ran, 4);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  while (!pool.idle() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_TRUE(pool.idle());
  const auto cpu_ns = [] {
    timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec * 1e9 + t.tv_nsec;
  };
  const double before = cpu_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_LT(cpu_ns() - before, 5e6) << "ns of processor time while the pool was idle";
}

TEST(ThreadPool, ResizesAndRefusesCountsOutOfRange) {
  ThreadPool pool(1);
  for (std::size_t threads : {1, 3, 2}) {
    pool.resize(threads);
    ASSERT_EQ(pool.threads(), threads);
    std::vector<std::atomic<int>> ran(5);
    pool.run(5, [&](std::size_t i) { ++ran[i]; });
    for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(ran[i], 1) << threads << " threads, task " << i;
  }
  for (std::size_t bad : {std::size_t(0), ThreadPool::kMaxThreads + 1}) {
    try {
      pool.resize(bad);
      FAIL() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), errc::out_of_range);
    }
  }
  EXPECT_THROW(set_threads(0), Error);
  EXPECT_THROW(set_threads(-2), Error);
}

TEST(Batch, EqualsTheSinglePathWhateverTheThreads) {
  // The same results on one thread and on several, the pool resized between runs.
  const Robot robot = load("panda");
  const int before = threads();
  std::mt19937 rng(55);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  const std::size_t N = 3001;
  std::vector<double> Q(N * 7), J_one(N * 42), J(N * 42);
  for (double& x : Q) x = angle(rng);
  robot.jacobian_batch(Q.data(), N, Frame::Hybrid, J_one.data(), nullptr, Order::WV, 1);
  for (int n : {2, 3}) {
    set_threads(n);
    EXPECT_EQ(threads(), n);
    robot.jacobian_batch(Q.data(), N, Frame::Hybrid, J.data());
    EXPECT_EQ(J, J_one) << n << " threads";  // each configuration takes the same arithmetic on any thread
  }
  set_threads(before);
}

TEST(Sincos, MatchesTheStandardLibrary) {
  // The sincos of the level in use, a whole pack of angles at a time.
  const kernel::Level& level = kernel::active();
  std::mt19937 rng(51);
  std::uniform_real_distribution<double> wide(-1e5, 1e5), narrow(-7.0, 7.0);
  double x[kernel::kMaxLanes], s[kernel::kMaxLanes], c[kernel::kMaxLanes];
  for (int k = 0; k < 100000; k += kernel::kMaxLanes) {
    for (int i = 0; i < kernel::kMaxLanes; ++i) x[i] = (k + i) % 2 ? wide(rng) : narrow(rng);
    level.sincos(x, s, c, kernel::kMaxLanes);
    for (int i = 0; i < kernel::kMaxLanes; ++i) {
      ASSERT_NEAR(s[i], std::sin(x[i]), 4e-16) << x[i];
      ASSERT_NEAR(c[i], std::cos(x[i]), 4e-16) << x[i];
    }
  }
  // Special values, and angles beyond the reduction's range that take std::sin, each among
  // ordinary ones in the same pack.
  for (double special : {0.0, -0.0, M_PI, -M_PI, M_PI / 2, 1e-300, 5e-324, 2e5, -3e9, 1e300}) {
    for (int i = 0; i < kernel::kMaxLanes; ++i) x[i] = i == 3 ? special : narrow(rng);
    level.sincos(x, s, c, kernel::kMaxLanes);
    for (int i = 0; i < kernel::kMaxLanes; ++i) {
      EXPECT_NEAR(s[i], std::sin(x[i]), 4e-16) << x[i];
      EXPECT_NEAR(c[i], std::cos(x[i]), 4e-16) << x[i];
    }
  }
}

}  // namespace
}  // namespace diffkin::test
