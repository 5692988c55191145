// Built-in models by name, URDF import, mimic joints and export round trips, against closed
// forms and the same robot built another way.
#include "support.hpp"

namespace diffkin::test {
namespace {

const std::string kUrdfDir = DIFFKIN_SPEC_DIR "/vectors/urdf/";

std::string three_joint_urdf(const std::string& mimic) {
  return R"(<robot name="three"><link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tip"/>
    <joint name="a" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.3" rpy="0.1 0.2 0.3"/>
      <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
    <joint name="b" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="0.4 0 0" rpy="0 0.5 0"/><axis xyz="0 1 1"/></joint>
    <joint name="c" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0 0.2 0.1"/><axis xyz="-1 0 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/>)" + mimic + R"(</joint>
    <joint name="flange" type="fixed"><parent link="l3"/><child link="tip"/><origin xyz="0 0 0.15" rpy="0 0 1.0"/></joint></robot>)";
}

TEST(Io, BuiltInModelsLoadByName) {
  const std::vector<std::string> names = models();
  EXPECT_GE(names.size(), 9u);
  for (const std::string& name : names) {
    const Robot by_name = load(name), by_path = load(DIFFKIN_MODELS_DIR "/" + name + ".json");
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(by_name.dof(), 0.3);
    expect_near(fk(by_name, q), fk(by_path, q), 0.0, name);
  }
  EXPECT_THROW(load("ur55"), Error);
}

TEST(Io, UrdfChainSelection) {
  const Robot ur5 = load(kUrdfDir + "ur5.urdf", "base_link", "tool0");
  EXPECT_EQ(ur5.dof(), 6);
  EXPECT_EQ(ur5.joint_info()[0].name, "shoulder_pan_joint");
  EXPECT_EQ(load(kUrdfDir + "ur5.urdf", "base_link", "wrist_1_link").dof(), 4);
  try {
    load(kUrdfDir + "panda.urdf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), "not_in_chain");
    EXPECT_NE(std::string(e.what()).find("panda_leftfinger"), std::string::npos) << e.what();
  }
}

TEST(Io, MimicColumnsAddToTheLeader) {
  const Robot free = urdf::from_urdf(three_joint_urdf(""));
  const Robot follower = urdf::from_urdf(three_joint_urdf(R"(<mimic joint="a" multiplier="-1.5" offset="0.2"/>)"));
  ASSERT_EQ(follower.dof(), 2);
  ASSERT_EQ(follower.chain_size(), 3);
  const Eigen::Vector2d q(0.7, -0.4);
  const Eigen::Vector3d q_chain(q[0], q[1], -1.5 * q[0] + 0.2);
  expect_near(fk(follower, q), fk(free, q_chain), 1e-15, "fk");
  for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
    const Matrix6Xd J_free = jacobian(free, q_chain, frame);
    Matrix6Xd expected(6, 2);
    expected << J_free.col(0) - 1.5 * J_free.col(2), J_free.col(1);
    expect_near(jacobian(follower, q, frame), expected, 1e-14, "mimic jacobian");
  }
}

TEST(Io, ExportRoundTrips) {
  for (const std::string name : {"ur5", "panda", "stanford", "iiwa14"}) {
    const Robot robot = load(name);
    const Robot from_model = from_json(to_json(robot));
    const Robot from_urdf = urdf::from_urdf(to_urdf(robot), "base_link", "tool0");
    std::mt19937 rng(40);
    const Eigen::VectorXd q = random_q(rng, robot.dof());
    for (const Robot* again : {&from_model, &from_urdf}) {
      expect_near(fk(*again, q), fk(robot, q), 1e-12, name + " fk");
      for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
        expect_near(jacobian(*again, q, frame), jacobian(robot, q, frame), 1e-12, name + " jacobian");
      }
      for (int i = 0; i < robot.dof(); ++i) EXPECT_EQ(again->joint_info()[i].name, robot.joint_info()[i].name);
    }
  }
  Screws screw(1, 6);
  screw << 0, 0, 1, 0, 0, 0.1;
  EXPECT_THROW(to_urdf(Robot::from_poe(screw, Eigen::Matrix4d::Identity(), PoeForm::Space)), Error);
}

}  // namespace
}  // namespace diffkin::test
