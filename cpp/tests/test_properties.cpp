// Properties over random chains: the exact relations of spec/CONVENTIONS.md §4, DH = its PoE
// form, and every Jacobian against central finite differences of FK on SE(3).
#include "support.hpp"

namespace diffkin::test {
namespace {

std::vector<Robot> random_robots(std::mt19937& rng) {
  std::vector<Robot> robots;
  for (int n : {1, 2, 6, 7, 12}) {
    robots.push_back(random_dh_robot(rng, n, DHConvention::Standard));
    robots.push_back(random_dh_robot(rng, n, DHConvention::Modified));
    robots.push_back(random_poe_robot(rng, n, PoeForm::Space));
    robots.push_back(random_poe_robot(rng, n, PoeForm::Body));
  }
  return robots;
}

TEST(Properties, FrameRelations) {
  std::mt19937 rng(10);
  for (const Robot& robot : random_robots(rng)) {
    for (int k = 0; k < 10; ++k) {
      const Eigen::VectorXd q = random_q(rng, robot.dof());
      const Eigen::Matrix4d T = fk(robot, q);
      const Matrix6Xd Js = jacobian(robot, q, Frame::Space);
      const Matrix6Xd Jb = jacobian(robot, q, Frame::Body);
      const Matrix6Xd Jh = jacobian(robot, q, Frame::Hybrid);
      expect_near(Jb, se3::adjoint(se3::inverse(T)) * Js, 1e-12, "Jb = Ad(T^-1) Js");
      Matrix6d shift = Matrix6d::Identity();
      shift.block<3, 3>(LINEAR, ANGULAR) = -so3::hat(T.topRightCorner<3, 1>());
      expect_near(Jh, shift * Js, 1e-12, "Jh = [[I,0],[-[p],I]] Js");
      Matrix6d rotate = Matrix6d::Zero();
      rotate.block<3, 3>(ANGULAR, ANGULAR) = rotate.block<3, 3>(LINEAR, LINEAR) = T.topLeftCorner<3, 3>();
      expect_near(Jh, rotate * Jb, 1e-12, "Jh = blkdiag(R,R) Jb");
    }
  }
}

TEST(Properties, JacobiansMatchFiniteDifferences) {
  std::mt19937 rng(11);
  for (const Robot& robot : random_robots(rng)) {
    for (int k = 0; k < 5; ++k) {
      const Eigen::VectorXd q = random_q(rng, robot.dof());
      for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
        expect_near(jacobian(robot, q, frame), finite_difference(robot, q, frame), 1e-6,
                    "finite difference, frame " + std::to_string(static_cast<int>(frame)));
      }
    }
  }
}

TEST(Properties, PoeFormsAreTheSameRobot) {
  std::mt19937 rng(12);
  for (const Robot& robot : random_robots(rng)) {
    for (PoeForm form : {PoeForm::Space, PoeForm::Body}) {
      const Robot poe = robot.to_poe(form);
      for (int k = 0; k < 5; ++k) {
        const Eigen::VectorXd q = random_q(rng, robot.dof());
        expect_near(fk(poe, q), fk(robot, q), 1e-12, "to_poe fk");
        for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
          expect_near(jacobian(poe, q, frame), jacobian(robot, q, frame), 1e-11, "to_poe jacobian");
        }
      }
    }
  }
}

TEST(Properties, PoeFkIsTheProductOfExponentials) {
  // T = base e^{[S_1] q_1} ... e^{[S_n] q_n} M tool, straight from the definition.
  std::mt19937 rng(13);
  for (const Robot& robot : random_robots(rng)) {
    const Screws S = robot.screws(PoeForm::Space);
    const Screws B = robot.screws(PoeForm::Body);
    const Eigen::Matrix4d M = robot.home();
    const Eigen::VectorXd q = random_q(rng, robot.dof());
    Eigen::Matrix4d product_space = Eigen::Matrix4d::Identity(), product_body = M;
    for (int i = 0; i < robot.dof(); ++i) {
      product_space = product_space * se3::exp(S.row(i).transpose() * q[i]);
      product_body = product_body * se3::exp(B.row(i).transpose() * q[i]);
    }
    const Eigen::Matrix4d expected = robot.base() * product_space * M * robot.tool();
    expect_near(fk(robot, q), expected, 1e-11, "space form");
    expect_near(robot.base() * product_body * robot.tool(), expected, 1e-11, "body form");
  }
}

TEST(Properties, DhFkIsTheProductOfRows) {
  std::mt19937 rng(14);
  for (DHConvention convention : {DHConvention::Standard, DHConvention::Modified}) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<DHJoint> rows(5);
    for (DHJoint& row : rows)
      row = {rng() % 3 == 0 ? JointType::Prismatic : JointType::Revolute, u(rng), u(rng), u(rng), u(rng)};
    const Robot robot = Robot::from_dh(rows, convention);
    const Eigen::VectorXd q = random_q(rng, 5);
    Eigen::Matrix4d expected = Eigen::Matrix4d::Identity();
    Workspace ws(robot);
    const std::vector<Eigen::Matrix4d> frames = robot.frames(q, ws);
    ASSERT_EQ(frames.size(), 6u);
    for (int i = 0; i < 5; ++i) {
      expected = expected * dh::transform(rows[i], convention, q[i]);
      expect_near(frames[i + 1], expected, 1e-12, "DH frame " + std::to_string(i + 1));
    }
    expect_near(fk(robot, q), expected, 1e-12, "DH fk");
  }
}

}  // namespace
}  // namespace diffkin::test
