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
      <limit lower="-1" upper="1" effort="1" velocity="1"/>)" +
         mimic + R"(</joint>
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

/// The model of the group of spec/vectors/joints.json whose name is `name`.
nlohmann::json joints_group_model(const std::string& name) {
  const nlohmann::json file = read_json_file(DIFFKIN_SPEC_DIR "/vectors/joints.json");
  for (const auto& group : file.at("groups")) {
    if (group.at("model").value("name", "") == name) return group.at("model");
  }
  ADD_FAILURE() << "joints.json has no group named " << name;
  return nullptr;
}

std::string read_text(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

TEST(Io, VariablesAndChainJointsAreIndexedApart) {
  // Chain joints turn, coupled (follows turn), slide, wrist; variables turn, slide, wrist.
  const Robot robot = from_json(joints_group_model("DH modified with a follower before a prismatic joint"));
  ASSERT_EQ(robot.chain_size(), 4);
  ASSERT_EQ(robot.dof(), 3);
  EXPECT_TRUE(robot.has_followers());
  EXPECT_TRUE(robot.off_chain().empty());
  EXPECT_EQ(robot.chain_joint_type(1), JointType::Revolute);
  EXPECT_EQ(robot.chain_joint_type(2), JointType::Prismatic);
  EXPECT_EQ(robot.variable_type(0), JointType::Revolute);
  EXPECT_EQ(robot.variable_type(1), JointType::Prismatic);
  EXPECT_EQ(robot.variable_type(2), JointType::Revolute);
  const char* names[] = {"turn", "slide", "wrist"};
  const int chain_index[] = {0, 2, 3};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(robot.variable_name(k), names[k]) << k;
    EXPECT_EQ(robot.variable_chain_index(k), chain_index[k]) << k;
    EXPECT_EQ(robot.variable_pitch(k), 0.0) << k;
  }
  // angle_unit "deg" scales the revolute limits alone: the slide's stay in metres.
  EXPECT_NEAR(robot.variable_lower(0), -170.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(robot.variable_upper(0), 170.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(robot.variable_lower(1), 0.0);
  EXPECT_EQ(robot.variable_upper(1), 0.8);
  EXPECT_TRUE(std::isinf(robot.variable_lower(2)) && std::isinf(robot.variable_upper(2)));
  // The finite-difference steps and the sampling box follow the variables' types.
  const Eigen::VectorXd steps = analysis::default_steps(robot);
  EXPECT_EQ(steps[1], analysis::kPrismaticStep);
  EXPECT_EQ(steps[2], analysis::kRevoluteStep);
  const Eigen::MatrixXd box = analysis::sampling_limits(robot, Eigen::MatrixXd());
  EXPECT_EQ(box(2, 0), -M_PI);
  EXPECT_EQ(box(2, 1), M_PI);
}

TEST(Io, OffChainLeaderColumnIsItsFollowersColumn) {
  // The Panda's right finger: panda_finger_joint2 (chain joint 7) follows panda_finger_joint1,
  // on the left finger, which becomes joint variable 7.
  const Robot robot = load(kUrdfDir + "panda.urdf", "panda_link0", "panda_rightfinger");
  ASSERT_EQ(robot.chain_size(), 8);
  ASSERT_EQ(robot.dof(), 8);
  EXPECT_TRUE(robot.has_followers());
  ASSERT_EQ(robot.off_chain().size(), 1u);
  EXPECT_EQ(robot.off_chain()[0].name, "panda_finger_joint1");
  EXPECT_EQ(robot.off_chain()[0].type, JointType::Prismatic);
  EXPECT_EQ(robot.off_chain()[0].lower, 0.0);
  EXPECT_EQ(robot.off_chain()[0].upper, 0.04);
  EXPECT_EQ(robot.variable_name(7), "panda_finger_joint1");
  EXPECT_EQ(robot.variable_type(7), JointType::Prismatic);
  EXPECT_EQ(robot.variable_chain_index(7), -1);
  EXPECT_EQ(robot.variable_pitch(7), 0.0);
  EXPECT_EQ(robot.variable_upper(7), 0.04);
  EXPECT_EQ(robot.variable_chain_index(6), 6);
  ASSERT_TRUE(robot.joint_info()[7].mimic.has_value());
  EXPECT_EQ(robot.joint_info()[7].mimic->leader, robot.chain_size());
  EXPECT_EQ(robot.leader_name(*robot.joint_info()[7].mimic), "panda_finger_joint1");
  // The same chain with the follower made independent: its column 7 is chain joint 7's own.
  std::string text = read_text(kUrdfDir + "panda.urdf");
  const std::string mimic = R"(<mimic joint="panda_finger_joint1" />)";
  ASSERT_NE(text.find(mimic), std::string::npos);
  text.erase(text.find(mimic), mimic.size());
  const Robot free = urdf::from_urdf(text, "panda_link0", "panda_rightfinger");
  ASSERT_EQ(free.dof(), 8);
  ASSERT_EQ(free.variable_name(7), "panda_finger_joint2");
  std::mt19937 rng(15);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd q = random_q(rng, 8);
    q[7] = 0.01 * (trial + 1);
    expect_near(fk(robot, q), fk(free, q), 1e-15, "fk");
    for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
      const Matrix6Xd J = jacobian(robot, q, frame);
      expect_near(J, jacobian(free, q, frame), 1e-14, "the follower's chain column, multiplier 1");
      expect_near(J, finite_difference(robot, q, frame), 1e-7, "finite differences");
    }
    // The leader's column is zero on the frames before its follower (link 7, panda_link7).
    const std::vector<FrameOnLink> hand{robot.frame(7)};
    Eigen::Matrix<double, 6, 8, Eigen::RowMajor> J_hand;
    Workspace ws(robot);
    robot.jacobians(q, Frame::Space, ws, hand, J_hand.data());
    EXPECT_EQ(J_hand.col(7).norm(), 0.0);
    EXPECT_GT(J_hand.col(6).norm(), 0.0);
  }
}

/// Two revolute joints and a prismatic one; joint 1 follows the off-chain "finger" and joint
/// 2 the off-chain "thumb", named with the characters XML escapes.
Robot robot_with_off_chain_leaders() {
  std::vector<DHJoint> joints(3);
  joints[0] = {JointType::Revolute, 0.3, 0.4, 0.1, 0.2};
  joints[1] = {JointType::Revolute, 0.2, -0.7, 0.0, 0.5};
  joints[2] = {JointType::Prismatic, 0.1, 1.1, 0.2, -0.3};
  std::vector<JointInfo> info(3);
  info[0] = {"shoulder", -2.0, 2.0, std::nullopt};
  info[1] = {"knuckle", -1.0, 1.5, Mimic{4, -0.5, 0.25}};
  info[2] = {"slide", 0.0, 0.3, Mimic{3, 2.0, 0.01}};
  std::vector<OffChainJoint> off_chain{{"thumb & <\"'>", JointType::Prismatic, 0.0, 0.04},
                                       {"finger <&'\">", JointType::Revolute, -0.5, 0.5}};
  return Robot::from_dh(joints, DHConvention::Standard).with_joint_info(info, off_chain).with_name("hand");
}

TEST(Io, OffChainLeadersTakeTheirFirstFollowersPlace) {
  const Robot robot = robot_with_off_chain_leaders();
  ASSERT_EQ(robot.dof(), 3);
  // Variables: shoulder, then the finger (knuckle's leader), then the thumb (slide's).
  EXPECT_EQ(robot.variable_name(0), "shoulder");
  EXPECT_EQ(robot.variable_name(1), "finger <&'\">");
  EXPECT_EQ(robot.variable_name(2), "thumb & <\"'>");
  EXPECT_EQ(robot.variable_type(1), JointType::Revolute);
  EXPECT_EQ(robot.variable_type(2), JointType::Prismatic);
  EXPECT_EQ(robot.variable_chain_index(1), -1);
  EXPECT_EQ(robot.variable_lower(1), -0.5);
  ASSERT_EQ(robot.off_chain().size(), 2u);
  EXPECT_EQ(robot.off_chain()[0].name, "finger <&'\">");
  EXPECT_EQ(robot.joint_info()[1].mimic->leader, 3);
  EXPECT_EQ(robot.joint_info()[2].mimic->leader, 4);
  // q_chain = E q + c (spec/CONVENTIONS.md §6.5).
  const Robot free = Robot::from_dh({{JointType::Revolute, 0.3, 0.4, 0.1, 0.2},
                                     {JointType::Revolute, 0.2, -0.7, 0.0, 0.5},
                                     {JointType::Prismatic, 0.1, 1.1, 0.2, -0.3}},
                                    DHConvention::Standard);
  const Eigen::Vector3d q(0.4, -0.3, 0.02);
  const Eigen::Vector3d q_chain(q[0], -0.5 * q[1] + 0.25, 2.0 * q[2] + 0.01);
  expect_near(fk(robot, q), fk(free, q_chain), 1e-15, "fk");
  const Matrix6Xd J_chain = jacobian(free, q_chain, Frame::Space);
  Matrix6Xd expected(6, 3);
  expected << J_chain.col(0), -0.5 * J_chain.col(1), 2.0 * J_chain.col(2);
  expect_near(jacobian(robot, q, Frame::Space), expected, 1e-14, "J = J_chain E");
}

TEST(Io, OffChainLeadersRoundTrip) {
  const Robot robot = robot_with_off_chain_leaders();
  const nlohmann::json model = to_json(robot);
  ASSERT_TRUE(model.at("poe").contains("off_chain"));
  EXPECT_EQ(model["poe"]["off_chain"][0]["name"], "finger <&'\">");
  EXPECT_EQ(model["poe"]["off_chain"][0]["type"], "revolute");
  EXPECT_EQ(model["poe"]["off_chain"][1]["type"], "prismatic");
  EXPECT_EQ(model["poe"]["joints"][1]["mimic"]["joint"], "finger <&'\">");
  EXPECT_FALSE(to_json(load("ur5")).at("poe").contains("off_chain"));
  const std::string text = to_urdf(robot);
  EXPECT_NE(text.find("<child link=\"off_chain1\"/>"), std::string::npos) << text;
  EXPECT_NE(text.find("<child link=\"off_chain2\"/>"), std::string::npos) << text;
  // The chain hangs from a fixed joint named after the greatest leader name, which sorts
  // after both leaders (spec/CONVENTIONS.md §8).
  EXPECT_NE(
      text.find(
          "<joint name=\"thumb &amp; &lt;&quot;&apos;&gt;_chain\" type=\"fixed\">\n    <parent link=\"base_link\"/>\n"
          "    <child link=\"chain_base\"/>\n  </joint>"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("<parent link=\"chain_base\"/>\n    <child link=\"link1\"/>"), std::string::npos) << text;
  EXPECT_EQ(to_urdf(load("ur5")).find("chain_base"), std::string::npos);
  const Robot from_model = load_json(model.dump());
  const Robot from_urdf = urdf::from_urdf(text, "", "tool0");
  const Eigen::Vector3d q(-0.6, 0.2, 0.03);
  for (const Robot* again : {&from_model, &from_urdf}) {
    ASSERT_EQ(again->dof(), robot.dof());
    ASSERT_EQ(again->off_chain().size(), 2u);
    for (std::size_t j = 0; j < 2; ++j) {
      EXPECT_EQ(again->off_chain()[j].name, robot.off_chain()[j].name) << j;
      EXPECT_EQ(again->off_chain()[j].type, robot.off_chain()[j].type) << j;
      EXPECT_EQ(again->off_chain()[j].lower, robot.off_chain()[j].lower) << j;
      EXPECT_EQ(again->off_chain()[j].upper, robot.off_chain()[j].upper) << j;
    }
    for (int i = 0; i < robot.chain_size(); ++i) {
      EXPECT_EQ(again->joint_info()[i].name, robot.joint_info()[i].name) << i;
      EXPECT_EQ(again->joint_info()[i].mimic.has_value(), robot.joint_info()[i].mimic.has_value()) << i;
      if (robot.joint_info()[i].mimic) {
        EXPECT_EQ(again->joint_info()[i].mimic->leader, robot.joint_info()[i].mimic->leader) << i;
        EXPECT_EQ(again->joint_info()[i].mimic->multiplier, robot.joint_info()[i].mimic->multiplier) << i;
        EXPECT_EQ(again->joint_info()[i].mimic->offset, robot.joint_info()[i].mimic->offset) << i;
      }
    }
    for (int k = 0; k < robot.dof(); ++k) EXPECT_EQ(again->variable_name(k), robot.variable_name(k)) << k;
    expect_near(fk(*again, q), fk(robot, q), 1e-12, "fk");
    for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
      expect_near(jacobian(*again, q, frame), jacobian(robot, q, frame), 1e-12, "jacobian");
    }
  }
}

TEST(Io, OffChainErrorsNameTheJoint) {
  const Robot two = Robot::from_dh({{JointType::Revolute, 0.1, 0, 0, 0}, {JointType::Revolute, 0.1, 0, 0, 0}},
                                   DHConvention::Standard);
  std::vector<JointInfo> info(2);
  info[1].mimic = Mimic{2, 1.0, 0.0};
  const auto code_of = [&](const std::vector<JointInfo>& joints, const std::vector<OffChainJoint>& off_chain) {
    try {
      two.with_joint_info(joints, off_chain);
    } catch (const Error& e) {
      return std::string(e.code()) + " " + e.what();
    }
    return std::string("no error");
  };
  const std::string nothing_led = code_of(std::vector<JointInfo>(2), {{"finger", JointType::Prismatic}});
  EXPECT_EQ(nothing_led.rfind("bad_mimic off_chain[0] (\"finger\")", 0), 0u) << nothing_led;
  const std::string screw = code_of(info, {{"finger", JointType::Screw}});
  EXPECT_EQ(screw.rfind("unknown_joint_type off_chain[0] (\"finger\")", 0), 0u) << screw;
  const std::string twice = code_of(info, {{"joint1", JointType::Revolute}});
  EXPECT_EQ(twice.rfind("duplicate_name off_chain[0] (\"joint1\")", 0), 0u) << twice;
  const std::string limits = code_of(info, {{"finger", JointType::Revolute, 1.0, 0.0}});
  EXPECT_EQ(limits.rfind("bad_limits off_chain[0] (\"finger\")", 0), 0u) << limits;
  EXPECT_EQ(code_of(info, {{"", JointType::Revolute}}).rfind("missing_field", 0), 0u);
  info[1].mimic = Mimic{3, 1.0, 0.0};
  EXPECT_EQ(code_of(info, {{"finger", JointType::Revolute}}).rfind("bad_mimic", 0), 0u);
  info[1].mimic = Mimic{2, 1.0, 0.0};
  EXPECT_EQ(code_of(info, {{"finger", JointType::Revolute}}), "no error");
}

}  // namespace
}  // namespace diffkin::test
