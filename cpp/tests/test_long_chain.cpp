// Accuracy at any length: chains of up to 100 000 identical modified DH rows against their
// exact pose (spec/vectors/long/long_chain.json, A^N in mpmath at 40 digits), one
// configuration and a batch.
#include <map>

#include "support.hpp"

namespace diffkin::test {
namespace {

/// The chain a case's "generate" entry describes: that many copies of its one row.
Robot generated_chain(const nlohmann::json& spec) {
  EXPECT_EQ(spec.at("kind"), "modified_dh_chain");
  const nlohmann::json& row = spec.at("row");
  EXPECT_EQ(row.at("type"), "revolute");
  const DHJoint joint{JointType::Revolute, row.at("a").get<double>(), row.at("alpha").get<double>(),
                      row.at("d").get<double>(), row.at("theta").get<double>()};
  return Robot::from_dh(std::vector<DHJoint>(spec.at("joints").get<std::size_t>(), joint), DHConvention::Modified);
}

/// max |R^T R - I| of a pose's rotation.
double rigidity(const Eigen::Matrix4d& T) {
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
}

TEST(LongChain, PoseIsExactAndRigidAtAnyLength) {
  const nlohmann::json file = read_json_file(DIFFKIN_SPEC_DIR "/vectors/long/long_chain.json");
  ASSERT_EQ(file.at("schema"), "diffkin-long-chain/1");
  const double tol = file.at("tolerance").at("T_abs").get<double>();
  const double rigid = file.at("tolerance").at("rigid").get<double>();
  std::size_t longest = 0;
  std::map<std::string, Robot> chains;  // each chain built once for all its cases
  for (const auto& c : file.at("cases")) {
    const std::string id = c.at("id").get<std::string>();
    const std::string description = c.at("generate").dump();
    if (!chains.count(description)) chains.emplace(description, generated_chain(c.at("generate")));
    const Robot& robot = chains.at(description);
    longest = std::max<std::size_t>(longest, robot.dof());
    ASSERT_EQ(c.at("q").at("rule"), "constant") << id;
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(robot.dof(), c.at("q").at("value").get<double>());
    const Eigen::Matrix4d expected = matrix_from_json(c.at("T"));
    const Eigen::Matrix4d T = fk(robot, q);
    EXPECT_LE((T - expected).cwiseAbs().maxCoeff(), tol) << id << " fk";
    EXPECT_LE(rigidity(T), rigid) << id << " fk: R^T R - I";
    // A batch of one pack of the widest level (8 lanes) and one more through the single path.
    const std::size_t N = 9;
    std::vector<double> Q(N * robot.dof()), poses(16 * N);
    for (std::size_t k = 0; k < N; ++k) Eigen::Map<Eigen::VectorXd>(Q.data() + k * robot.dof(), robot.dof()) = q;
    robot.fk_batch(Q.data(), N, poses.data(), 1);
    for (std::size_t k = 0; k < N; ++k) {
      const Eigen::Matrix4d T_k = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(poses.data() + 16 * k);
      EXPECT_LE((T_k - expected).cwiseAbs().maxCoeff(), tol) << id << " fk_batch[" << k << "]";
      EXPECT_LE(rigidity(T_k), rigid) << id << " fk_batch[" << k << "]: R^T R - I";
    }
  }
  EXPECT_EQ(longest, 100000u);
}

}  // namespace
}  // namespace diffkin::test
