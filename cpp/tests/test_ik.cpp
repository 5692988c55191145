// diffkin::ik: inverse kinematics of targets made by FK of random configurations (the pose
// checked, not the joints), joint limits, unreachable and invalid targets, batches; joint
// rates against closed forms computed with Eigen's own decompositions, the null-space
// property checked with finite differences of FK, damping, weights and velocity limits.
#include <diffkin/ik.hpp>

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "support.hpp"

namespace diffkin::test {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

const std::string kUrdfDir = std::string(DIFFKIN_SPEC_DIR) + "/vectors/urdf/";

Robot ur5() { return load(kUrdfDir + "ur5.urdf", "base_link", "tool0"); }
Robot panda() { return load(kUrdfDir + "panda.urdf", "panda_link0", "panda_link8"); }

/// The built-in iiwa 14 with KUKA's axis limits (LBR iiwa 14 R820 specification: A1, A3,
/// A5 +-170 deg, A2, A4, A6 +-120 deg, A7 +-175 deg).
Robot iiwa14() {
  const Robot robot = load("iiwa14");
  std::vector<JointInfo> info = robot.joint_info();
  const double degrees[] = {170, 120, 170, 120, 170, 120, 175};
  for (int i = 0; i < 7; ++i) {
    info[i].lower = -degrees[i] * M_PI / 180.0;
    info[i].upper = degrees[i] * M_PI / 180.0;
  }
  return robot.with_joint_info(info);
}

MatrixXd limits_of(const Robot& robot) {
  MatrixXd limits(robot.dof(), 2);
  for (int k = 0; k < robot.dof(); ++k) {
    limits(k, 0) = robot.variable_lower(k);
    limits(k, 1) = robot.variable_upper(k);
  }
  return limits;
}

VectorXd uniform_within(std::mt19937& rng, const MatrixXd& limits) {
  VectorXd q(limits.rows());
  for (Eigen::Index k = 0; k < limits.rows(); ++k) {
    const double lower = std::isfinite(limits(k, 0)) ? limits(k, 0) : -M_PI;
    const double upper = std::isfinite(limits(k, 1)) ? limits(k, 1) : M_PI;
    q[k] = std::uniform_real_distribution<double>(lower, upper)(rng);
  }
  return q;
}

void expect_within(const VectorXd& q, const MatrixXd& limits) {
  for (Eigen::Index k = 0; k < q.size(); ++k) {
    EXPECT_GE(q[k], limits(k, 0)) << "joint " << k;
    EXPECT_LE(q[k], limits(k, 1)) << "joint " << k;
  }
}

double position_error(const Eigen::Matrix4d& T, const Eigen::Matrix4d& T_target) {
  return (T.topRightCorner<3, 1>() - T_target.topRightCorner<3, 1>()).norm();
}

/// The rotation angle of R^T R_target from the trace, not through so3::log.
double rotation_angle(const Eigen::Matrix4d& T, const Eigen::Matrix4d& T_target) {
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>().transpose() * T_target.topLeftCorner<3, 3>();
  return Eigen::AngleAxisd(R).angle();
}

struct Named {
  std::string name;
  Robot robot;
};

std::vector<Named> limited_robots() { return {{"ur5", ur5()}, {"panda", panda()}, {"iiwa14", iiwa14()}}; }

// ----------------------------------------------------------------------------------------
// Inverse kinematics

TEST(Ik, ReachesTargetsMadeByFkInEveryFrame) {
  for (const auto& [name, robot] : limited_robots()) {
    const MatrixXd limits = limits_of(robot);
    const VectorXd q_nominal = ik::nominal_configuration(robot);
    std::mt19937 rng(11);
    for (Frame frame : {Frame::Body, Frame::Space, Frame::Hybrid}) {
      ik::IkOptions options;
      options.frame = frame;
      ik::IkWorkspace ws(robot);
      ik::IkResult result;
      for (int trial = 0; trial < 60; ++trial) {
        const Eigen::Matrix4d T_target = fk(robot, uniform_within(rng, limits));
        options.seed = trial;
        ik::solve(robot, T_target, q_nominal, options, ws, result);
        SCOPED_TRACE(name + " " + analysis::to_string(frame) + " trial " + std::to_string(trial));
        ASSERT_TRUE(result.converged);
        const Eigen::Matrix4d T = fk(robot, result.q);
        EXPECT_LE(position_error(T, T_target), options.position_tolerance);
        EXPECT_LE(rotation_angle(T, T_target), options.rotation_tolerance * (1 + 1e-9));
        EXPECT_NEAR(result.position_error, position_error(T, T_target), 1e-12);
        EXPECT_NEAR(result.rotation_error, rotation_angle(T, T_target), 1e-9);
        EXPECT_LT((result.T - T).cwiseAbs().maxCoeff(), 1e-14);
        expect_within(result.q, limits);
      }
    }
  }
}

TEST(Ik, ThePoseErrorIsTheLogOfTheFrame) {
  std::mt19937 rng(10);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix4d T = random_pose(rng), T_target = random_pose(rng);
    const Vector6d body = se3::log(se3::inverse(T) * T_target), space = se3::log(T_target * se3::inverse(T));
    const auto error = [&](Frame frame) {
      return ik::detail::pose_error(ik::detail::geometric_error(T, T_target, frame), T, T_target, frame);
    };
    EXPECT_LT((error(Frame::Body) - body).norm(), 1e-12);
    EXPECT_LT((error(Frame::Space) - space).norm(), 1e-12);
    EXPECT_LT((error(Frame::Hybrid).segment<3>(LINEAR) - (T_target - T).topRightCorner<3, 1>()).norm(), 1e-15);
    EXPECT_LT((error(Frame::Hybrid).segment<3>(ANGULAR) - space.segment<3>(ANGULAR)).norm(), 1e-15);
  }
}

TEST(Ik, TighterTolerancesAreMet) {
  const Robot robot = panda();
  std::mt19937 rng(12);
  ik::IkOptions options;
  options.position_tolerance = 1e-10;
  options.rotation_tolerance = 1e-10;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix4d T_target = fk(robot, uniform_within(rng, limits_of(robot)));
    const ik::IkResult result = ik::solve(robot, T_target, ik::nominal_configuration(robot), options);
    ASSERT_TRUE(result.converged);
    EXPECT_LE(position_error(fk(robot, result.q), T_target), 1e-10);
    EXPECT_LE(rotation_angle(fk(robot, result.q), T_target), 1e-10 * (1 + 1e-6));
  }
}

TEST(Ik, PositionOnlyLeavesTheOrientationFree) {
  for (const auto& [name, robot] : limited_robots()) {
    std::mt19937 rng(13);
    ik::IkOptions options;
    options.frame = Frame::Hybrid;
    options.rows = analysis::rows_of(analysis::Part::Translational);
    int turned = 0;
    for (int trial = 0; trial < 30; ++trial) {
      Eigen::Matrix4d T_target = fk(robot, uniform_within(rng, limits_of(robot)));
      T_target.topLeftCorner<3, 3>() = random_pose(rng).topLeftCorner<3, 3>();
      const ik::IkResult result = ik::solve(robot, T_target, ik::nominal_configuration(robot), options);
      ASSERT_TRUE(result.converged) << name;
      EXPECT_LE(position_error(fk(robot, result.q), T_target), options.position_tolerance);
      turned += rotation_angle(fk(robot, result.q), T_target) > 1e-3;  // the orientation was not sought
    }
    EXPECT_GT(turned, 20) << name;
  }
}

TEST(Ik, ARowSubsetFreesTheRotationAboutTheToolAxis) {
  // Body rows omega_x, omega_y and v: the tool's z axis and position are the task, the turn
  // about that axis is free.
  const Robot robot = ur5();
  std::mt19937 rng(14);
  ik::IkOptions options;
  options.rows = ik::all_rows().reset(ANGULAR + 2);
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::Matrix4d T_target = fk(robot, uniform_within(rng, limits_of(robot)));
    const double turn = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
    T_target.topLeftCorner<3, 3>() =
        T_target.topLeftCorner<3, 3>() * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const ik::IkResult result = ik::solve(robot, T_target, ik::nominal_configuration(robot), options);
    ASSERT_TRUE(result.converged);
    const Eigen::Matrix4d T = fk(robot, result.q);
    EXPECT_LE(position_error(T, T_target), 1e-6);
    const double tool_axes_cosine = T.block<3, 1>(0, 2).dot(T_target.block<3, 1>(0, 2));
    EXPECT_GT(tool_axes_cosine, 1.0 - 1e-11);
  }
}

TEST(Ik, LimitsAreNeverExceeded) {
  // Narrow limits, targets inside them and outside them (unreachable within them).
  const Robot robot = panda();
  MatrixXd narrow = limits_of(robot);
  narrow.col(0) = 0.7 * narrow.col(0) + 0.3 * narrow.rowwise().mean();
  narrow.col(1) = 0.7 * narrow.col(1) + 0.3 * narrow.rowwise().mean();
  ik::IkOptions options;
  options.limits = narrow;
  std::mt19937 rng(15);
  int converged_inside = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const bool inside = trial % 2 == 0;
    const Eigen::Matrix4d T_target = fk(robot, uniform_within(rng, inside ? narrow : limits_of(robot)));
    const VectorXd q0 = uniform_within(rng, limits_of(robot));  // may lie outside the narrow limits
    const ik::IkResult result = ik::solve(robot, T_target, q0, options);
    expect_within(result.q, narrow);
    EXPECT_TRUE(result.q.allFinite());
    converged_inside += inside && result.converged;
  }
  EXPECT_EQ(converged_inside, 20);
}

TEST(Ik, RestartsFindWhatOneAttemptMisses) {
  const Robot robot = ur5();
  std::mt19937 rng(16);
  const VectorXd q0 = uniform_within(rng, limits_of(robot));
  ik::IkOptions once;
  once.max_restarts = 0;
  ik::IkOptions restarting;
  int missed = 0, found_by_restart = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Matrix4d T_target = fk(robot, uniform_within(rng, limits_of(robot)));
    const ik::IkResult first = ik::solve(robot, T_target, q0, once);
    EXPECT_EQ(first.restart, 0);
    restarting.seed = trial;
    const ik::IkResult result = ik::solve(robot, T_target, q0, restarting);
    ASSERT_TRUE(result.converged);
    EXPECT_LE(position_error(fk(robot, result.q), T_target), 1e-6);
    missed += !first.converged;
    found_by_restart += result.restart > 0;
    if (first.converged) {
      EXPECT_EQ(result.restart, 0);
    }
  }
  EXPECT_GT(missed, 0);
  EXPECT_EQ(found_by_restart, missed);
}

TEST(Ik, AnUnreachableTargetGivesTheClosestPoseFound) {
  const Robot robot = ur5();
  ik::IkOptions options;
  options.max_restarts = 3;
  const VectorXd q0 = ik::nominal_configuration(robot);
  for (double distance : {3.0, 1e6, 1e150}) {
    Eigen::Matrix4d T_target = Eigen::Matrix4d::Identity();
    T_target.topRightCorner<3, 1>() = Eigen::Vector3d(1.0, 2.0, 2.0) / 3.0 * distance;
    const ik::IkResult result = ik::solve(robot, T_target, q0, options);
    EXPECT_FALSE(result.converged);
    EXPECT_TRUE(result.q.allFinite());
    EXPECT_TRUE(result.T.allFinite());
    EXPECT_TRUE(std::isfinite(result.position_error) && std::isfinite(result.rotation_error));
    EXPECT_LT((result.T - fk(robot, result.q)).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(result.position_error, position_error(result.T, T_target), 1e-12 * distance);
    EXPECT_GT(result.iterations, 0);
    expect_within(result.q, limits_of(robot));
    if (distance == 3.0) {
      // The UR5 reaches about 1 m from its base: the closest pose is about 2 m short, and
      // closer than the start.
      EXPECT_LT(result.position_error, 2.2);
      EXPECT_LT(result.position_error, position_error(fk(robot, q0), T_target));
    }
  }
}

TEST(Ik, TargetsThatAreNotRigidAreRefused) {
  const Robot robot = ur5();
  const VectorXd q0 = VectorXd::Zero(robot.dof());
  const auto code_of = [&](const Eigen::Matrix4d& T) {
    try {
      ik::solve(robot, T, q0);
    } catch (const Error& e) {
      return e.code();
    }
    return std::string("none");
  };
  Eigen::Matrix4d scaled = Eigen::Matrix4d::Identity();
  scaled.topLeftCorner<3, 3>() *= 1.1;
  EXPECT_EQ(code_of(scaled), "not_rigid");
  Eigen::Matrix4d reflected = Eigen::Matrix4d::Identity();
  reflected(2, 2) = -1.0;
  EXPECT_EQ(code_of(reflected), "not_rigid");
  Eigen::Matrix4d last_row = Eigen::Matrix4d::Identity();
  last_row(3, 0) = 0.5;
  EXPECT_EQ(code_of(last_row), "not_rigid");
  Eigen::Matrix4d nan = Eigen::Matrix4d::Identity();
  nan(0, 3) = std::nan("");
  EXPECT_EQ(code_of(nan), "non_finite");
  try {
    ik::solve(robot, scaled, q0);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("target"), std::string::npos) << e.what();
  }
}

TEST(Ik, BadOptionsAndStartsAreRefused) {
  const Robot robot = ur5();
  const Eigen::Matrix4d T = fk(robot, VectorXd::Constant(6, 0.3));
  const auto code_of = [&](const ik::IkOptions& options, const VectorXd& q0) {
    try {
      ik::solve(robot, T, q0, options);
    } catch (const Error& e) {
      return e.code();
    }
    return std::string("none");
  };
  const VectorXd q0 = VectorXd::Zero(6);
  EXPECT_EQ(code_of({}, VectorXd::Zero(5)), "q_shape");
  EXPECT_EQ(code_of({}, VectorXd::Constant(6, std::nan(""))), "non_finite");
  ik::IkOptions options;
  options.position_tolerance = 0.0;
  EXPECT_EQ(code_of(options, q0), "out_of_range");
  options = {};
  options.rotation_tolerance = std::numeric_limits<double>::infinity();
  EXPECT_EQ(code_of(options, q0), "non_finite");
  options = {};
  options.max_iterations = 0;
  EXPECT_EQ(code_of(options, q0), "out_of_range");
  options = {};
  options.rows.reset();
  EXPECT_EQ(code_of(options, q0), "unknown_part");
  options = {};
  options.task_weights[4] = -1.0;
  EXPECT_EQ(code_of(options, q0), "out_of_range");
  options = {};
  options.limits = MatrixXd::Zero(5, 2);
  EXPECT_EQ(code_of(options, q0), "wrong_shape");
  options.limits = MatrixXd::Zero(6, 2);
  options.limits(2, 0) = 1.0;
  EXPECT_EQ(code_of(options, q0), "out_of_range");
  options.limits(2, 0) = std::nan("");
  EXPECT_EQ(code_of(options, q0), "non_finite");
}

TEST(Ik, BatchesOverThreadsEqualSingleSolves) {
  const Robot robot = iiwa14();
  std::mt19937 rng(17);
  const std::size_t N = 64;
  std::vector<double> targets(16 * N);
  for (std::size_t i = 0; i < N; ++i) {
    Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(targets.data() + 16 * i) =
        fk(robot, uniform_within(rng, limits_of(robot)));
  }
  const VectorXd q0 = ik::nominal_configuration(robot);
  ik::IkOptions options;
  options.seed = 5;
  std::vector<ik::IkResult> one(N), all(N);
  ik::solve_batch(robot, targets.data(), N, q0.data(), 1, options, one.data(), 1);
  ik::solve_batch(robot, targets.data(), N, q0.data(), 1, options, all.data(), 0);
  for (std::size_t i = 0; i < N; ++i) {
    const Eigen::Matrix4d T_target =
        Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(targets.data() + 16 * i);
    ASSERT_TRUE(all[i].converged);
    EXPECT_LE(position_error(fk(robot, all[i].q), T_target), 1e-6);
    EXPECT_LE(rotation_angle(fk(robot, all[i].q), T_target), 1e-6);
    EXPECT_LT((one[i].q - all[i].q).cwiseAbs().maxCoeff(), 1e-12) << i;
    EXPECT_EQ(one[i].restart, all[i].restart);
    ik::IkOptions single = options;
    single.seed = ik::detail::stream_seed(options.seed, i);
    const ik::IkResult alone = ik::solve(robot, T_target, q0, single);
    EXPECT_LT((alone.q - all[i].q).cwiseAbs().maxCoeff(), 1e-12) << i;
  }
  // One start per target, and a bad target named by its index.
  std::vector<double> starts(N * 7);
  for (std::size_t i = 0; i < N; ++i) Eigen::Map<VectorXd>(starts.data() + 7 * i, 7) = q0;
  ik::solve_batch(robot, targets.data(), N, starts.data(), N, options, all.data());
  for (std::size_t i = 0; i < N; ++i) EXPECT_TRUE(all[i].converged);
  targets[16 * 9 + 0] = 2.0;
  try {
    ik::solve_batch(robot, targets.data(), N, q0.data(), 1, options, all.data());
    ADD_FAILURE() << "a scaled target was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), "not_rigid");
    EXPECT_NE(std::string(e.what()).find("targets[9]"), std::string::npos) << e.what();
  }
}

// ----------------------------------------------------------------------------------------
// Joint rates

/// The Moore-Penrose pseudo-inverse by Eigen's complete orthogonal decomposition.
MatrixXd pseudo_inverse(const MatrixXd& A) { return A.completeOrthogonalDecomposition().pseudoInverse(); }

TEST(JointRates, TrackTheTwistWithTheMinimumNormRates) {
  for (const auto& [name, robot] : limited_robots()) {
    std::mt19937 rng(21);
    ik::IkWorkspace ws(robot);
    VectorXd qdot(robot.dof());
    for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
      ik::RateOptions options;
      options.frame = frame;
      for (int trial = 0; trial < 10; ++trial) {
        const VectorXd q = uniform_within(rng, limits_of(robot));
        const Vector6d V = Vector6d::Random();
        const ik::RateReport report = ik::joint_rates(robot, q, V, options, ws, qdot);
        const Matrix6Xd J = jacobian(robot, q, frame);
        if (report.sigma_min < options.singular_threshold) continue;  // damped: checked below
        EXPECT_EQ(report.damping, 0.0);
        EXPECT_LT((J * qdot - V).norm(), 1e-9 * (1 + V.norm())) << name;
        EXPECT_LT((qdot - pseudo_inverse(J) * V).norm(), 1e-9 * (1 + qdot.norm())) << name;
        const Eigen::JacobiSVD<MatrixXd> svd(J);
        EXPECT_NEAR(report.sigma_min, svd.singularValues()[5], 1e-10);
      }
    }
  }
}

TEST(JointRates, OrderAndRowsAreRespected) {
  const Robot robot = panda();
  const VectorXd q = ik::nominal_configuration(robot);
  const Vector6d V = (Vector6d() << 0.1, -0.2, 0.3, 0.05, 0.02, -0.04).finished();
  ik::RateOptions wv;
  ik::RateOptions vw;
  vw.order = Order::VW;
  Vector6d V_vw;
  V_vw << V.segment<3>(LINEAR), V.segment<3>(ANGULAR);
  EXPECT_LT((ik::joint_rates(robot, q, V, wv) - ik::joint_rates(robot, q, V_vw, vw)).norm(), 1e-14);
  ik::RateOptions linear;
  linear.rows = analysis::rows_of(analysis::Part::Translational);
  const VectorXd qdot = ik::joint_rates(robot, q, V, linear);
  const Matrix6Xd J = jacobian(robot, q, Frame::Hybrid);
  EXPECT_LT((J.middleRows<3>(LINEAR) * qdot - V.segment<3>(LINEAR)).norm(), 1e-12);
  EXPECT_LT((qdot - pseudo_inverse(J.middleRows<3>(LINEAR)) * V.segment<3>(LINEAR)).norm(), 1e-12);
}

TEST(JointRates, WeightsGiveTheWeightedMinimumNormRates) {
  const Robot robot = iiwa14();
  std::mt19937 rng(22);
  const VectorXd q = uniform_within(rng, limits_of(robot));
  ik::RateOptions options;
  options.joint_weights = (VectorXd(7) << 1, 4, 1, 9, 1, 2, 0.5).finished();
  options.task_weights << 2, 2, 2, 1, 1, 1;  // no effect where the twist is tracked exactly
  const Vector6d V = Vector6d::Random();
  const VectorXd qdot = ik::joint_rates(robot, q, V, options);
  const Matrix6Xd J = jacobian(robot, q, Frame::Hybrid);
  // argmin qdot^T W qdot subject to J qdot = V: W^-1 J^T (J W^-1 J^T)^-1 V.
  const MatrixXd W_inverse = options.joint_weights.cwiseInverse().asDiagonal();
  const VectorXd expected = W_inverse * J.transpose() * (J * W_inverse * J.transpose()).lu().solve(V);
  EXPECT_LT((qdot - expected).norm(), 1e-10 * expected.norm());
}

TEST(JointRates, DampingRisesAsTheSmallestSingularValueFalls) {
  // The UR5 with its wrist straight (q5 = 0) is singular: joints 4 and 6 turn about one axis.
  const Robot robot = ur5();
  ik::RateOptions options;
  ik::IkWorkspace ws(robot);
  VectorXd qdot(6);
  const Vector6d V = (Vector6d() << 0.1, 0.2, -0.1, 0.05, -0.05, 0.1).finished();
  double previous_damping = -1.0;
  for (double q5 : {0.3, 0.04, 0.02, 0.01, 0.0}) {
    const VectorXd q = (VectorXd(6) << 0.2, -1.0, 1.2, 0.3, q5, 0.4).finished();
    const ik::RateReport report = ik::joint_rates(robot, q, V, options, ws, qdot);
    const Matrix6Xd J = jacobian(robot, q, Frame::Hybrid);
    const double sigma_min = Eigen::JacobiSVD<MatrixXd>(J).singularValues()[5];
    EXPECT_NEAR(report.sigma_min, sigma_min, 1e-12);
    const double ratio = sigma_min / options.singular_threshold;
    const double lambda2 = ratio < 1 ? (1 - ratio * ratio) * options.max_damping * options.max_damping : 0.0;
    EXPECT_NEAR(report.damping, std::sqrt(lambda2), 1e-9);
    EXPECT_GE(report.damping, previous_damping);
    previous_damping = report.damping;
    // qdot = J^T (J J^T + lambda^2 I)^-1 V, by Eigen's LDLT.
    const MatrixXd JJt = J * J.transpose() + lambda2 * MatrixXd::Identity(6, 6);
    const VectorXd expected = J.transpose() * JJt.ldlt().solve(V);
    EXPECT_TRUE(qdot.allFinite());
    if (lambda2 > 0) {
      EXPECT_LT((qdot - expected).norm(), 1e-8 * expected.norm()) << "q5 = " << q5;
    }
  }
  EXPECT_NEAR(previous_damping, options.max_damping, 1e-9);  // at the singularity
  EXPECT_LT(qdot.norm(), 100.0);
}

/// h(q) = 1/2 sum ((q - c) / (u - l))^2, the centring cost, computed here.
double centring_cost(const VectorXd& q, const MatrixXd& limits) {
  const VectorXd middle = limits.rowwise().mean(), range = limits.col(1) - limits.col(0);
  return 0.5 * (q - middle).cwiseQuotient(range).squaredNorm();
}

TEST(JointRates, TheSecondaryTaskStaysInTheNullSpace) {
  for (const auto& [name, robot] : {Named{"panda", panda()}, Named{"iiwa14", iiwa14()}}) {
    const MatrixXd limits = limits_of(robot);
    std::mt19937 rng(23);
    analysis::AnalysisWorkspace measure_ws(robot);
    for (ik::Secondary secondary : {ik::Secondary::Centering, ik::Secondary::Manipulability, ik::Secondary::Gradient}) {
      for (int trial = 0; trial < 8; ++trial) {
        const VectorXd q = uniform_within(rng, limits);
        const VectorXd q_pose = uniform_within(rng, limits);  // the user's cost: |q - q_pose|^2 / 2
        ik::RateOptions primary;
        primary.frame = trial % 2 ? Frame::Body : Frame::Hybrid;
        ik::RateOptions both = primary;
        both.secondary = secondary;
        both.gain = 0.5;
        both.gradient = [&](const Eigen::Ref<const VectorXd>& at, Eigen::Ref<VectorXd> gradient) {
          gradient = at - q_pose;
        };
        const Vector6d V = 0.1 * Vector6d::Random();
        const VectorXd qdot_task = ik::joint_rates(robot, q, V, primary);
        const VectorXd qdot = ik::joint_rates(robot, q, V, both);
        const VectorXd qdot_null = qdot - qdot_task;
        SCOPED_TRACE(name + " " + ik::to_string(secondary) + " trial " + std::to_string(trial));
        ASSERT_GT(qdot_null.norm(), 1e-8);
        const Matrix6Xd J = jacobian(robot, q, primary.frame);
        EXPECT_LT((J * qdot_null).norm(), 1e-10 * qdot_null.norm());
        // The end effector stands still to first order along the secondary motion: central
        // differences of FK on SE(3) along qdot_null vanish as t^2.
        const double t = 1e-4;
        const Eigen::Matrix4d T_plus = fk(robot, q + t * qdot_null), T_minus = fk(robot, q - t * qdot_null);
        const double moved = se3::log(T_plus * se3::inverse(T_minus)).norm() / (2 * t);
        EXPECT_LT(moved, 1e-6 * qdot_null.norm());
        // The secondary cost falls along the secondary motion (finite differences).
        const double step = 1e-3 / qdot_null.norm();
        double before = 0, after = 0;
        switch (secondary) {
          case ik::Secondary::Centering:
            before = centring_cost(q, limits);
            after = centring_cost(q + step * qdot_null, limits);
            break;
          case ik::Secondary::Manipulability:
            before = -analysis::manipulability(robot, q, analysis::Measure::Yoshikawa, analysis::Task(), measure_ws);
            after = -analysis::manipulability(robot, q + step * qdot_null, analysis::Measure::Yoshikawa,
                                              analysis::Task(), measure_ws);
            break;
          default:
            before = 0.5 * (q - q_pose).squaredNorm();
            after = 0.5 * (q + step * qdot_null - q_pose).squaredNorm();
        }
        EXPECT_LT(after, before);
      }
    }
  }
}

TEST(JointRates, TheSecondaryTaskIsEmptyWithoutRedundancy) {
  const Robot robot = ur5();
  const VectorXd q = (VectorXd(6) << 0.2, -1.0, 1.2, 0.3, 0.8, 0.4).finished();
  ik::RateOptions options, centring;
  centring.secondary = ik::Secondary::Centering;
  const Vector6d V = Vector6d::Random();
  EXPECT_LT((ik::joint_rates(robot, q, V, options) - ik::joint_rates(robot, q, V, centring)).norm(), 1e-12);
}

TEST(JointRates, VelocityLimitsScaleEveryRateAlike) {
  const Robot robot = panda();
  const VectorXd q = ik::nominal_configuration(robot);
  const Vector6d V = (Vector6d() << 0.5, -0.4, 0.3, 0.4, 0.3, -0.2).finished();
  ik::RateOptions free_options, limited;
  limited.velocity_limits = VectorXd::Constant(7, 0.2);
  limited.velocity_limits[3] = 0.05;
  ik::IkWorkspace ws(robot);
  VectorXd qdot(7);
  const VectorXd unlimited = ik::joint_rates(robot, q, V, free_options);
  const ik::RateReport report = ik::joint_rates(robot, q, V, limited, ws, qdot);
  ASSERT_LT(report.scale, 1.0);
  for (int j = 0; j < 7; ++j) EXPECT_LE(std::abs(qdot[j]), limited.velocity_limits[j] * (1 + 1e-12));
  EXPECT_NEAR((qdot.cwiseQuotient(limited.velocity_limits)).cwiseAbs().maxCoeff(), 1.0, 1e-12);  // one at its limit
  EXPECT_LT((qdot - report.scale * unlimited).norm(), 1e-12);
}

TEST(JointRates, BadInputIsRefused) {
  const Robot robot = panda();
  const VectorXd q = ik::nominal_configuration(robot);
  const auto code_of = [&](const ik::RateOptions& options, const VectorXd& V) {
    try {
      ik::joint_rates(robot, q, V, options);
    } catch (const Error& e) {
      return e.code();
    }
    return std::string("none");
  };
  const VectorXd V = VectorXd::Zero(6);
  EXPECT_EQ(code_of({}, VectorXd::Zero(5)), "wrong_shape");
  EXPECT_EQ(code_of({}, VectorXd::Constant(6, std::nan(""))), "non_finite");
  ik::RateOptions options;
  options.secondary = ik::Secondary::Gradient;
  EXPECT_EQ(code_of(options, V), "wrong_type");
  options = {};
  options.joint_weights = VectorXd::Ones(3);
  EXPECT_EQ(code_of(options, V), "wrong_shape");
  options.joint_weights = VectorXd::Ones(7);
  options.joint_weights[2] = 0.0;
  EXPECT_EQ(code_of(options, V), "out_of_range");
  options = {};
  options.velocity_limits = VectorXd::Constant(7, -1.0);
  EXPECT_EQ(code_of(options, V), "out_of_range");
  options = {};
  options.singular_threshold = 0.0;
  EXPECT_EQ(code_of(options, V), "out_of_range");
  options = {};
  options.rows.reset();
  EXPECT_EQ(code_of(options, V), "unknown_part");
}

}  // namespace
}  // namespace diffkin::test
