// Frames on links (spec/CONVENTIONS.md §6.7): link names, named frames, the Jacobians of every
// link and of points from one walk, against finite differences on SE(3), closed forms, the
// relations of §4, truncated robots and the vectors of spec/vectors/frames.
#include <cmath>
#include <filesystem>
#include <random>

#include "support.hpp"

namespace diffkin::test {
namespace {

const std::filesystem::path kSpec = DIFFKIN_SPEC_DIR;

using RowMajor4 = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;

/// The Jacobians and poses of `frames` as matrices, from one jacobians() call.
struct FrameResults {
  std::vector<Matrix6Xd> J;
  std::vector<Eigen::Matrix4d> T;
};

FrameResults jacobians(const Robot& robot, const Eigen::VectorXd& q, Frame frame,
                       const std::vector<FrameOnLink>& frames, Order order = Order::WV) {
  Workspace ws(robot);
  const int n = robot.dof();
  std::vector<double> J(frames.size() * 6 * n, std::nan("")), T(frames.size() * 16, std::nan(""));
  robot.jacobians(q, frame, ws, frames, J.data(), T.data(), order);
  FrameResults out;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    out.J.push_back(
        Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(J.data() + f * 6 * n, 6, n));
    out.T.push_back(Eigen::Map<const RowMajor4>(T.data() + 16 * f));
  }
  return out;
}

/// The pose of frame f at q through frames(q), a walk apart from jacobians().
Eigen::Matrix4d pose_through_frames(const Robot& robot, const FrameOnLink& f, const Eigen::VectorXd& q) {
  Workspace ws(robot);
  return robot.frames(q, ws)[f.link()] * f.T_link_frame().matrix();
}

Eigen::Isometry3d offset_pose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  X.translation() << 0.05, -0.1, 0.2;
  return X;
}

/// Every link frame, a point on link 2, a frame X on the last link, and the base.
std::vector<FrameOnLink> frames_of(const Robot& robot) {
  std::vector<FrameOnLink> frames = robot.link_frames();
  frames.push_back(robot.point(robot.link_names()[2], Eigen::Vector3d(0.1, -0.2, 0.3)));
  frames.push_back(robot.frame(robot.chain_size(), offset_pose()));
  frames.push_back(robot.frame(0));
  return frames;
}

void expect_finite_differences(const Robot& robot, const Eigen::VectorXd& q, const std::string& what) {
  const std::vector<FrameOnLink> frames = frames_of(robot);
  for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
    const FrameResults results = jacobians(robot, q, frame, frames);
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const auto pose_of = [&](const Eigen::VectorXd& x) { return pose_through_frames(robot, frames[f], x); };
      const std::string where = what + " frame " + std::to_string(f) + " on link " + std::to_string(frames[f].link()) +
                                " (" + std::to_string(static_cast<int>(frame)) + ")";
      expect_near(results.T[f], pose_of(q), 1e-12, where + " pose");
      expect_near(results.J[f], finite_difference_of(pose_of, q, frame), 1e-7, where);
    }
  }
}

TEST(LinkFrames, FiniteDifferencesOnEveryLinkOfTheModels) {
  std::mt19937 rng(19);
  for (const char* name : {"panda", "ur5", "puma560", "stanford", "iiwa14"}) {
    const Robot robot = load(name);
    for (int trial = 0; trial < 3; ++trial) expect_finite_differences(robot, random_q(rng, robot.dof()), name);
  }
}

TEST(LinkFrames, FiniteDifferencesOnRandomDhAndPoeRobots) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 3 + trial;
    expect_finite_differences(random_dh_robot(rng, n, DHConvention::Standard), random_q(rng, n), "standard DH");
    expect_finite_differences(random_dh_robot(rng, n, DHConvention::Modified), random_q(rng, n), "modified DH");
    expect_finite_differences(random_poe_robot(rng, n, PoeForm::Space), random_q(rng, n), "PoE with screws");
  }
}

TEST(LinkFrames, PlanarPointsInClosedForm) {
  // Planar 2R, links 1 and 1.5 m: a point at distance r along link 1 and the tip of link 2.
  const Robot robot = Robot::from_dh(
      {{JointType::Revolute, 1.0, 0.0, 0.0, 0.0}, {JointType::Revolute, 1.5, 0.0, 0.0, 0.0}}, DHConvention::Standard);
  const double q1 = 0.4, q2 = -1.1, r = 0.3;
  // Standard DH: link 1's frame sits at the end of link 1; the point r along it is at -(1 - r) x.
  const std::vector<FrameOnLink> frames = {robot.point("link1", Eigen::Vector3d(r - 1.0, 0, 0)), robot.frame("link2")};
  const FrameResults hybrid = jacobians(robot, Eigen::Vector2d(q1, q2), Frame::Hybrid, frames);
  Matrix6Xd point(6, 2), tip(6, 2);
  point << 0, 0, 0, 0, 1, 0, -r * std::sin(q1), 0, r * std::cos(q1), 0, 0, 0;
  const double s1 = std::sin(q1), c1 = std::cos(q1), s12 = std::sin(q1 + q2), c12 = std::cos(q1 + q2);
  tip << 0, 0, 0, 0, 1, 1, -s1 - 1.5 * s12, -1.5 * s12, c1 + 1.5 * c12, 1.5 * c12, 0, 0;
  expect_near(hybrid.J[0], point, 1e-15, "point on link 1");
  expect_near(hybrid.J[1], tip, 1e-15, "link 2");
}

TEST(LinkFrames, RelationsOfSectionFourHoldForEveryFrame) {
  std::mt19937 rng(5);
  const Robot robot = load("panda");
  const Eigen::VectorXd q = random_q(rng, robot.dof());
  const std::vector<FrameOnLink> frames = frames_of(robot);
  const FrameResults space = jacobians(robot, q, Frame::Space, frames), body = jacobians(robot, q, Frame::Body, frames),
                     hybrid = jacobians(robot, q, Frame::Hybrid, frames),
                     vw = jacobians(robot, q, Frame::Hybrid, frames, Order::VW);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const Eigen::Matrix4d& T = space.T[f];
    expect_near(body.J[f], se3::adjoint(se3::inverse(T)) * space.J[f], 1e-12, "Jb = Ad(T^-1) Js");
    Matrix6Xd shifted = space.J[f];
    shifted.bottomRows<3>() -= so3::hat(T.topRightCorner<3, 1>()) * space.J[f].topRows<3>();
    expect_near(hybrid.J[f], shifted, 1e-12, "Jh = [I 0; -[p] I] Js");
    Matrix6Xd swapped(6, robot.dof());
    swapped << hybrid.J[f].bottomRows<3>(), hybrid.J[f].topRows<3>();
    expect_near(vw.J[f], swapped, 0.0, "order vw");
  }
}

TEST(LinkFrames, LinkKIsTheTipOfTheRobotCutAfterJointK) {
  // The first k DH rows are a robot whose end effector is link k.
  std::mt19937 rng(7);
  const Robot robot = load("puma560");
  const nlohmann::json model = read_json_file(std::filesystem::path(DIFFKIN_MODELS_DIR) / "puma560.json");
  const Eigen::VectorXd q = random_q(rng, robot.dof());
  const std::vector<FrameOnLink> frames = robot.link_frames();
  for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
    const FrameResults all = jacobians(robot, q, frame, frames);
    for (int k = 1; k <= robot.chain_size(); ++k) {
      nlohmann::json cut = model;
      cut["dh"]["joints"] =
          nlohmann::json(std::vector<nlohmann::json>(model["dh"]["joints"].begin(), model["dh"]["joints"].begin() + k));
      cut.erase("tool");
      const Robot first = from_json(cut, "puma560 cut");
      Matrix6Xd expected = Matrix6Xd::Zero(6, robot.dof());
      expected.leftCols(k) = jacobian(first, q.head(k), frame);
      expect_near(all.J[k - 1], expected, 1e-12, "link " + std::to_string(k));
      expect_near(all.T[k - 1], fk(first, q.head(k)), 1e-12, "pose of link " + std::to_string(k));
    }
  }
}

TEST(LinkFrames, UrdfLinkNamesAndNamedFrames) {
  const Robot robot = load((kSpec / "vectors/urdf/panda.urdf").string(), "panda_link0", "panda_link8");
  ASSERT_EQ(robot.link_names().size(), 8u);
  EXPECT_EQ(robot.link_names()[0], "panda_link0");
  EXPECT_EQ(robot.link_names()[7], "panda_link7");
  std::vector<std::string> named;
  for (const NamedFrame& f : robot.named_frames()) named.push_back(f.name);
  // panda_link8 and the hand hang from link 7 through fixed joints; the fingers move.
  for (const char* name : {"panda_link8", "panda_hand", "panda_hand_tcp"}) {
    EXPECT_NE(std::find(named.begin(), named.end(), name), named.end()) << name;
  }
  for (const char* name : {"panda_leftfinger", "panda_rightfinger"}) {
    EXPECT_EQ(std::find(named.begin(), named.end(), name), named.end()) << name;
  }
  // The tip link, a named frame, is the end effector.
  std::mt19937 rng(3);
  const Eigen::VectorXd q = random_q(rng, robot.dof());
  const FrameResults tip = jacobians(robot, q, Frame::Body, {robot.frame("panda_link8")});
  expect_near(tip.J[0], jacobian(robot, q, Frame::Body), 1e-12, "panda_link8 against the end effector");
  expect_near(tip.T[0], fk(robot, q), 1e-12, "panda_link8 pose");
}

/// Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll), spec/CONVENTIONS.md §6.4.
Eigen::Isometry3d urdf_origin(const Eigen::Vector3d& xyz, double roll, double pitch, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = xyz;
  return T;
}

TEST(LinkFrames, LinksAboveTheBaseAreNamedFramesOnIt) {
  // base_link hangs from pedestal and world through fixed joints; camera hangs from world.
  const Robot robot = load((kSpec / "vectors/urdf/mounted_arm.urdf").string(), "base_link", "flange");
  const Eigen::Isometry3d world_pedestal = urdf_origin({0.5, -0.2, 0.1}, 0.1, 0.2, 0.3);
  const Eigen::Isometry3d pedestal_base = urdf_origin({0, 0, 0.8}, 0, 0, 1.2);
  const Eigen::Isometry3d world_camera = urdf_origin({1.5, 0, 2}, 3.0, 0.4, 0);
  const std::vector<std::pair<std::string, Eigen::Isometry3d>> expected{
      {"pedestal", pedestal_base.inverse()},
      {"world", (world_pedestal * pedestal_base).inverse()},
      {"camera", (world_pedestal * pedestal_base).inverse() * world_camera}};
  ASSERT_EQ(robot.named_frames().size(), 4u);
  EXPECT_EQ(robot.named_frames()[0].name, "flange");
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.7);
  for (std::size_t f = 0; f < expected.size(); ++f) {
    const NamedFrame& named = robot.named_frames()[f + 1];
    EXPECT_EQ(named.name, expected[f].first);
    EXPECT_EQ(named.link, 0) << named.name;
    expect_near(named.T_link_frame.matrix(), expected[f].second.matrix(), 1e-12, named.name);
    for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
      const FrameResults at = jacobians(robot, q, frame, {robot.frame(named.name)});
      expect_near(at.T[0], expected[f].second.matrix(), 1e-12, named.name + " pose");
      EXPECT_TRUE(at.J[0].isZero(0.0)) << named.name << ": rigid with the base, moved by no joint";
    }
  }
}

TEST(LinkFrames, FollowersCountOnlyBeforeTheFrame) {
  // mimic_arm: j3 follows j2 (-1.5 q2 + 0.2); links 2 (before j3) and 3, 4 (after it).
  const Robot robot = load((kSpec / "vectors/urdf/mimic_arm.urdf").string());
  ASSERT_EQ(robot.dof(), 3);
  ASSERT_EQ(robot.chain_size(), 4);
  const Eigen::Vector3d q(0.3, -0.7, 0.25);
  std::vector<FrameOnLink> frames = robot.link_frames();
  frames.push_back(robot.point("link3", Eigen::Vector3d(0.1, 0.2, -0.1)));
  frames.push_back(robot.frame("tool0"));
  for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
    const FrameResults results = jacobians(robot, q, frame, frames);
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const auto pose_of = [&](const Eigen::VectorXd& x) { return pose_through_frames(robot, frames[f], x); };
      expect_near(results.J[f], finite_difference_of(pose_of, q, frame), 1e-7, "mimic frame " + std::to_string(f));
    }
  }
  const FrameResults tool = jacobians(robot, q, Frame::Hybrid, {robot.frame("tool0")});
  expect_near(tool.J[0], jacobian(robot, q, Frame::Hybrid), 1e-12, "tool0 against the end effector");
}

TEST(LinkFrames, BatchesEqualSingleEvaluations) {
  std::mt19937 rng(11);
  const Robot robot = load("panda");
  const std::vector<FrameOnLink> frames = frames_of(robot);
  const std::size_t N = 37, n = robot.dof(), count = frames.size();
  std::vector<double> Q(N * n);
  for (double& x : Q) x = std::uniform_real_distribution<double>(-3, 3)(rng);
  std::vector<double> J(N * count * 6 * n), T(N * count * 16);
  robot.jacobians_batch(Q.data(), N, Frame::Body, frames, J.data(), T.data(), Order::VW, 2);
  for (std::size_t k = 0; k < N; ++k) {
    const FrameResults one =
        jacobians(robot, Eigen::Map<const Eigen::VectorXd>(Q.data() + k * n, n), Frame::Body, frames, Order::VW);
    for (std::size_t f = 0; f < count; ++f) {
      const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>> Jk(
          J.data() + (k * count + f) * 6 * n, 6, n);
      expect_near(Jk, one.J[f], 1e-12, "configuration " + std::to_string(k));
      expect_near(Eigen::Map<const RowMajor4>(T.data() + 16 * (k * count + f)), one.T[f], 1e-12, "pose");
    }
  }
}

TEST(LinkFrames, FkJacobianGivesBoth) {
  std::mt19937 rng(13);
  const Robot robot = load("ur5");
  const Eigen::VectorXd q = random_q(rng, robot.dof());
  Workspace ws(robot);
  Matrix6Xd J(6, robot.dof());
  const Eigen::Matrix4d T = robot.fk_jacobian(q, Frame::Hybrid, ws, J);
  expect_near(T, fk(robot, q), 1e-12, "pose");  // fk() and jacobian() walk with different needs: may round apart
  expect_near(J, jacobian(robot, q, Frame::Hybrid), 0.0, "Jacobian");
}

TEST(LinkFrames, BadFramesAreRefusedWithTheirCodes) {
  const Robot robot = load("ur5");
  const auto code_of = [](auto&& call) {
    try {
      call();
    } catch (const Error& e) {
      return e.code();
    }
    return std::string("none");
  };
  EXPECT_EQ(code_of([&] { robot.frame("no_such_link"); }), errc::not_in_chain);
  EXPECT_EQ(code_of([&] { robot.frame(7); }), errc::out_of_range);
  EXPECT_EQ(code_of([&] { robot.frame(-1); }), errc::out_of_range);
  EXPECT_EQ(code_of([&] { robot.point("link2", Eigen::Vector3d(0, std::nan(""), 0)); }), errc::non_finite);
  Eigen::Isometry3d sheared = Eigen::Isometry3d::Identity();
  sheared.linear()(0, 1) = 0.5;
  EXPECT_EQ(code_of([&] { robot.frame("link2", sheared); }), errc::not_rigid);
  // A frame of a longer robot on this one.
  const Robot panda = load("panda");
  const std::vector<FrameOnLink> foreign = {panda.frame(7)};
  Workspace ws(robot);
  std::vector<double> J(6 * robot.dof());
  EXPECT_EQ(code_of([&] { robot.jacobians(Eigen::VectorXd::Zero(6), Frame::Space, ws, foreign, J.data()); }),
            errc::out_of_range);
  try {
    robot.frame("no_such_link");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("link3"), std::string::npos) << "the message lists the names: " << e.what();
  }
  EXPECT_EQ(code_of([&] { robot.with_frames({"a", "b"}, {}); }), errc::wrong_shape);
  EXPECT_EQ(code_of([&] { robot.with_frames({"a", "b", "c", "d", "e", "f", "a"}, {}); }), errc::duplicate_name);
}

/// Every case of spec/vectors/frames (from Pinocchio and a second peer).
TEST(LinkFrames, Vectors) {
  const std::filesystem::path dir = kSpec / "vectors/frames";
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  int cases = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    const nlohmann::json file = read_json_file(entry.path());
    const double tol = file["tolerance"]["abs"].get<double>();
    for (const nlohmann::json& group : file["groups"]) {
      const Robot robot = from_json(group["model"], entry.path().string(), entry.path().parent_path().string());
      std::vector<FrameOnLink> frames;
      for (const nlohmann::json& spec : group["frames"]) {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        if (spec.contains("point"))
          X.translation() = matrix_from_json(nlohmann::json::array({spec["point"]})).transpose();
        if (spec.contains("X")) X = Eigen::Isometry3d(Eigen::Matrix4d(matrix_from_json(spec["X"])));
        frames.push_back(spec["link"].is_string() ? robot.frame(spec["link"].get<std::string>(), X)
                                                  : robot.frame(spec["link"].get<int>(), X));
      }
      for (const nlohmann::json& c : group["cases"]) {
        const Eigen::VectorXd q = matrix_from_json(nlohmann::json::array({c["q"]})).transpose();
        const std::pair<Frame, const char*> quantities[] = {
            {Frame::Space, "J_space"}, {Frame::Body, "J_body"}, {Frame::Hybrid, "J_hybrid"}};
        for (const auto& [frame, key] : quantities) {
          const FrameResults results = jacobians(robot, q, frame, frames);
          for (std::size_t f = 0; f < frames.size(); ++f) {
            const std::string where = c["id"].get<std::string>() + " frame " + std::to_string(f) + " " + key;
            expect_near(results.J[f], matrix_from_json(c["frames"][f][key]), tol, where);
            expect_near(results.T[f], matrix_from_json(c["frames"][f]["T"]), tol, where + " T");
          }
        }
        ++cases;
      }
    }
  }
  EXPECT_GT(cases, 0);
}

}  // namespace
}  // namespace diffkin::test
