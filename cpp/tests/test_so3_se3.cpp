// Group functions: closed forms and exp/log round trips, including small angles and pi.
#include "support.hpp"

namespace diffkin::test {
namespace {

TEST(So3, HatIsTheCrossProduct) {
  const Eigen::Vector3d w(0.3, -1.2, 2.0), x(-0.7, 0.4, 1.1);
  expect_near(so3::hat(w) * x, w.cross(x), 1e-15, "hat(w) x");
  expect_near(so3::vee(so3::hat(w)), w, 0.0, "vee(hat(w))");
}

TEST(So3, ExpMatchesAngleAxis) {
  for (double angle : {0.0, 1e-9, 1e-7, 1e-4, 0.5, 2.0, M_PI - 1e-9, M_PI}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    expect_near(so3::exp(angle * axis), expected, 1e-14, "exp at angle " + std::to_string(angle));
  }
}

TEST(So3, LogRoundTripsNearZeroAndPi) {
  std::mt19937 rng(1);
  std::normal_distribution<double> normal;
  for (double angle : {0.0, 1e-12, 1e-7, 1e-3, 1.0, 3.0, M_PI - 1e-6, M_PI - 1e-10, M_PI}) {
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d axis = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      const Eigen::Vector3d w = so3::log(R);
      ASSERT_TRUE(w.allFinite()) << "angle " << angle;
      EXPECT_NEAR(w.norm(), angle, 1e-9);
      expect_near(so3::exp(w), R, 1e-12, "exp(log R) at angle " + std::to_string(angle));
    }
  }
}

TEST(Se3, ExpOfARevoluteScrewIsARotationAboutItsAxis) {
  // A unit screw through point r turned by t: rotation about the line, closed form R (x - r) + r.
  const Eigen::Vector3d w = Eigen::Vector3d(0, 1, 1).normalized(), r(0.4, -0.2, 1.0);
  const double t = 1.3;
  Vector6d S;
  S << w, -w.cross(r);
  const Eigen::Matrix4d T = se3::exp(S * t);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(t, w).toRotationMatrix();
  expect_near(T.topLeftCorner<3, 3>(), R, 1e-14, "rotation");
  expect_near(T.topRightCorner<3, 1>(), r - R * r, 1e-14, "translation");
}

TEST(Se3, ExpHandlesNonUnitOmega) {
  // Lesson erratum 4: e^{[V]} for |omega| = 2 equals the unit screw turned twice as far.
  Vector6d unit;
  unit << 0, 0, 1, 0, -1, 0.2;
  expect_near(se3::exp(2.0 * unit * 0.7), se3::exp(unit * 1.4), 1e-14, "scaled screw");
  Vector6d translation;
  translation << 0, 0, 0, 1, 2, 3;
  Eigen::Matrix4d expected = Eigen::Matrix4d::Identity();
  expected.topRightCorner<3, 1>() << 1, 2, 3;
  expect_near(se3::exp(translation), expected, 0.0, "pure translation");
}

TEST(Se3, LogRoundTrips) {
  std::mt19937 rng(2);
  std::normal_distribution<double> normal;
  for (double angle : {0.0, 1e-9, 1e-5, 1e-4, 0.0099, 1e-2, 0.7, 2.5, M_PI - 1e-8, M_PI}) {
    for (int k = 0; k < 20; ++k) {
      Vector6d V;
      V << Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized() * angle, normal(rng), normal(rng),
          normal(rng);
      const Eigen::Matrix4d T = se3::exp(V);
      const Vector6d V_back = se3::log(T);
      ASSERT_TRUE(V_back.allFinite());
      expect_near(se3::exp(V_back), T, 1e-12, "exp(log T) at angle " + std::to_string(angle));
      if (angle < M_PI - 1e-3) expect_near(V_back, V, 1e-9, "log(exp V)");
    }
  }
}

TEST(Se3, AdjointMapsHatByConjugation) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  const Eigen::Matrix4d T = random_pose(rng);
  Vector6d V;
  for (int i = 0; i < 6; ++i) V[i] = normal(rng);
  expect_near(se3::hat(se3::adjoint(T) * V), T * se3::hat(V) * se3::inverse(T), 1e-13, "Ad_T V");
  expect_near(se3::inverse(T) * T, Eigen::Matrix4d::Identity(), 1e-14, "inverse");
}

}  // namespace
}  // namespace diffkin::test
