// One Robot shared by several threads at once: each thread with its own Workspace and outputs
// runs single calls, batches on the pool and the all-links Jacobians, and gets the answers of
// one thread alone. Built into diffkin_tests, and with ThreadSanitizer into
// diffkin_thread_tests (make test-cpp-tsan), which also finds the races these values miss.
#include <thread>

#include "support.hpp"

namespace diffkin::test {
namespace {

struct Answers {
  std::vector<double> J, T, links;
};

Answers answers(const Robot& robot, const std::vector<double>& Q, std::size_t N, int threads) {
  const std::size_t n = std::size_t(robot.dof()), count = std::size_t(robot.chain_size());
  Answers out{std::vector<double>(N * 6 * n), std::vector<double>(N * 16), std::vector<double>(N * count * 6 * n)};
  robot.jacobian_batch(Q.data(), N, Frame::Body, out.J.data(), out.T.data(), Order::WV, threads);
  robot.jacobians_batch(Q.data(), N, Frame::Hybrid, robot.link_frames(), out.links.data(), nullptr, Order::WV, threads);
  return out;
}

TEST(Concurrency, OneRobotFromSeveralThreadsAtOnce) {
  std::mt19937 rng(71);
  const Robot robot = random_dh_robot(rng, 7, DHConvention::Modified);
  const std::size_t N = 257;
  const int n = robot.dof();
  std::vector<double> Q(N * std::size_t(n));
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (double& x : Q) x = angle(rng);
  const Answers alone = answers(robot, Q, N, 1);
  constexpr int kCallers = 4;
  std::vector<Answers> got(kCallers);
  std::vector<double> worst(kCallers, 0.0);
  std::vector<std::thread> callers;
  for (int t = 0; t < kCallers; ++t) {
    callers.emplace_back([&, t] {
      got[t] = answers(robot, Q, N, 2);
      Workspace ws(robot);
      Matrix6Xd J(6, n);
      for (std::size_t k = 0; k < N; k += 16) {
        const Eigen::Map<const Eigen::VectorXd> q(Q.data() + k * n, n);
        robot.jacobian(q, Frame::Body, ws, J);
        const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>> J_alone(
            alone.J.data() + 6 * n * k, 6, n);
        worst[t] = std::max(worst[t], (J - Matrix6Xd(J_alone)).cwiseAbs().maxCoeff());
      }
    });
  }
  for (std::thread& caller : callers) caller.join();
  for (int t = 0; t < kCallers; ++t) {
    EXPECT_EQ(got[t].J, alone.J) << "caller " << t;  // the same arithmetic on any thread
    EXPECT_EQ(got[t].T, alone.T) << "caller " << t;
    EXPECT_EQ(got[t].links, alone.links) << "caller " << t;
    EXPECT_LT(worst[t], 1e-12) << "caller " << t << ": single calls against the batch";
  }
}

}  // namespace
}  // namespace diffkin::test
