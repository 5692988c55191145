// The lesson's planar 2R arm (l1 = 1, l2 = 0.8) and its errata (../shared/reference/ERRATA.md),
// against closed forms.
#include "support.hpp"

namespace diffkin::test {
namespace {

constexpr double l1 = 1.0, l2 = 0.8;

Robot planar2r() { return load(DIFFKIN_MODELS_DIR "/planar2r.json"); }

Eigen::Matrix<double, 3, 2> planar_closed_form(double q1, double q2) {
  Eigen::Matrix<double, 3, 2> J;
  // clang-format off: the matrix in rows, as on paper
  J << 1, 1,
      -l1 * std::sin(q1) - l2 * std::sin(q1 + q2), -l2 * std::sin(q1 + q2),
      l1 * std::cos(q1) + l2 * std::cos(q1 + q2), l2 * std::cos(q1 + q2);
  // clang-format on
  return J;
}

Eigen::Matrix<double, 3, 2> planar_rows(const Matrix6Xd& J) {
  Eigen::Matrix<double, 3, 2> rows;
  rows << J.row(ANGULAR + 2), J.row(LINEAR + 0), J.row(LINEAR + 1);
  return rows;
}

TEST(Lesson, Section7PlanarJacobianIsTheHybridOne) {
  std::mt19937 rng(20);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = random_q(rng, 2);
    expect_near(planar_rows(jacobian(planar2r(), q, Frame::Hybrid)), planar_closed_form(q[0], q[1]), 1e-14, "J_planar");
  }
}

TEST(Lesson, Erratum1SpaceIsNotHybrid) {
  const Eigen::Vector2d q(0.5, -0.3);
  Eigen::Matrix<double, 3, 2> space_expected, hybrid_expected;
  space_expected << 1, 1, 0, std::sin(0.5), 0, -std::cos(0.5);  // (0, 0.4794), (0, -0.8776)
  expect_near(planar_rows(jacobian(planar2r(), q, Frame::Space)), space_expected, 1e-14, "Js");
  hybrid_expected = planar_closed_form(0.5, -0.3);
  expect_near(planar_rows(jacobian(planar2r(), q, Frame::Hybrid)), hybrid_expected, 1e-14, "J_hybrid");
  EXPECT_NEAR(hybrid_expected(1, 0), -0.6384, 1e-4);
  EXPECT_NEAR(hybrid_expected(2, 1), 0.7841, 1e-4);
  // Problem 2, corrected: Ad_{T_{j-1}(q)} xi_j(home) = (z_{j-1}(q), -z_{j-1}(q) x o_{j-1}(q)).
  const Eigen::Vector3d o1(l1 * std::cos(0.5), l1 * std::sin(0.5), 0), z(0, 0, 1);
  Eigen::Matrix4d T1 = Eigen::Matrix4d::Identity();
  T1.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.5, z).toRotationMatrix();
  Vector6d xi2_home;
  xi2_home << 0, 0, 1, 0, -l1, 0;
  Vector6d expected_column;
  expected_column << z, -z.cross(o1);
  expect_near(se3::adjoint(T1) * xi2_home, expected_column, 1e-15, "Ad_{T_1} xi_2");
  expect_near(jacobian(planar2r(), q, Frame::Space).col(1), expected_column, 1e-14, "Js column 2");
}

TEST(Lesson, Erratum3BodyColumnsUseTheLaterJoints) {
  // Jb_1 = Ad_{e^{-[B_2] q_2}} B_1 for T = M e^{[B_1] q_1} e^{[B_2] q_2}.
  const Eigen::Vector2d q(0.5, -0.3);
  Vector6d B1, B2;
  B1 << 0, 0, 1, 0, 1.8, 0;
  B2 << 0, 0, 1, 0, 0.8, 0;
  const Vector6d expected = se3::adjoint(se3::exp(-B2 * q[1])) * B1;
  EXPECT_NEAR(expected[LINEAR + 0], l1 * std::sin(q[1]), 1e-15);  // -0.2955
  EXPECT_NEAR(expected[LINEAR + 1], l2 + l1 * std::cos(q[1]), 1e-15);  // 1.7553
  const Robot body = planar2r().to_poe(PoeForm::Body);
  expect_near(body.screws(PoeForm::Body).row(0).transpose(), B1, 1e-15, "B1");
  expect_near(jacobian(body, q, Frame::Body).col(0), expected, 1e-14, "Jb column 1");
  expect_near(jacobian(body, q, Frame::Body).col(1), B2, 1e-14, "Jb column 2 = B2");
}

TEST(Lesson, Erratum4NonUnitScrewIsRejected) {
  Screws S(1, 6);
  S << 0, 0, 2, 0, 0, 0;
  EXPECT_THROW(Robot::from_poe(S, Eigen::Matrix4d::Identity(), PoeForm::Space), Error);
}

}  // namespace
}  // namespace diffkin::test
