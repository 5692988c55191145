// The batched kernels (SIMD across configurations, threads across cores) give the single
// path's results to 1e-12 (relative to the size of the values, which reach 1e5 m for the
// prismatic joints driven to 2e5 below), for every frame, order, joint type and mimic joints.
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
        const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>> J_k(J.data() + 6 * n * k, 6, n);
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
    for (std::size_t N : {1, 7, 8, 9, 33}) expect_batch_equals_single(robot, N, 1);
    expect_batch_equals_single(robot, 1500, 2);
  }
}

TEST(Batch, MimicJoints) {
  const Robot robot = urdf::from_urdf(R"(<robot name="m"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
    <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.3" rpy="0.2 0 0"/><axis xyz="0 1 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j2" type="prismatic"><parent link="b"/><child link="c"/><origin xyz="0.3 0 0"/><axis xyz="1 0 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j3" type="revolute"><parent link="c"/><child link="d"/><origin xyz="0 0.1 0"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1" multiplier="-2" offset="0.3"/></joint></robot>)");
  ASSERT_EQ(robot.dof(), 2);
  expect_batch_equals_single(robot, 19, 1);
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

TEST(Sincos, MatchesTheStandardLibrary) {
  std::mt19937 rng(51);
  std::uniform_real_distribution<double> wide(-1e5, 1e5), narrow(-7.0, 7.0);
  for (int k = 0; k < 100000; ++k) {
    const double x = k % 2 ? wide(rng) : narrow(rng);
    double s, c;
    kernel::sincos(x, s, c);
    ASSERT_NEAR(s, std::sin(x), 4e-16) << x;
    ASSERT_NEAR(c, std::cos(x), 4e-16) << x;
  }
  for (double x : {0.0, -0.0, M_PI, -M_PI, M_PI / 2, 1e-300, 5e-324}) {
    double s, c;
    kernel::sincos(x, s, c);
    EXPECT_NEAR(s, std::sin(x), 4e-16);
    EXPECT_NEAR(c, std::cos(x), 4e-16);
  }
}

}  // namespace
}  // namespace diffkin::test
