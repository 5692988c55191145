// Every case of every file in spec/vectors, generated from peer libraries.
#include "support.hpp"

namespace diffkin::test {
namespace {

std::vector<std::filesystem::path> vector_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(DIFFKIN_SPEC_DIR "/vectors")) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Vectors, FilesArePresent) { EXPECT_GE(vector_files().size(), 5u); }

TEST(Vectors, EveryCaseMatchesThePeers) {
  int cases = 0;
  int off_chain_groups = 0, moved_variable_groups = 0;  // groups of robots with off-chain leaders, with variables moved
  for (const auto& path : vector_files()) {
    const nlohmann::json file = read_json_file(path);
    const double tol = file.at("tolerance").at("abs").get<double>();
    int file_cases = 0;
    for (const auto& group : file.at("groups")) {
      const Robot robot = from_json(group.at("model"), path.string(), path.parent_path().string());
      off_chain_groups += !robot.off_chain().empty();
      bool moved = false;
      for (int k = 0; k < robot.dof(); ++k) moved = moved || robot.variable_chain_index(k) != k;
      moved_variable_groups += moved;
      for (const auto& c : group.at("cases")) {
        const std::string id = path.filename().string() + ":" + c.at("id").get<std::string>();
        const Eigen::VectorXd q = matrix_from_json(nlohmann::json::array({c.at("q")})).row(0).transpose();
        expect_near(fk(robot, q), matrix_from_json(c.at("T")), tol, id + " T");
        const std::pair<const char*, Frame> frames[] = {
            {"J_space", Frame::Space}, {"J_body", Frame::Body}, {"J_hybrid", Frame::Hybrid}};
        for (const auto& [key, frame] : frames) {
          const Eigen::MatrixXd expected = matrix_from_json(c.at(key));
          expect_near(jacobian(robot, q, frame), expected, tol, id + " " + key);
          expect_near(jacobian(robot, q, frame, Order::VW), jacobian::swap_halves(expected), tol,
                      id + " " + key + " order vw");
        }
        ++file_cases;
      }
    }
    EXPECT_EQ(file_cases, file.at("number_of_cases").get<int>()) << path;
    cases += file_cases;
  }
  EXPECT_GT(cases, 0);
  // joints.json: the Panda's right finger and Tiago Pro's fingertip (off-chain leaders), and
  // these with the DH follower before a prismatic joint and the mimic arms (variables k whose
  // chain joint is not k).
  EXPECT_GE(off_chain_groups, 2);
  EXPECT_GE(moved_variable_groups, 4);
}

}  // namespace
}  // namespace diffkin::test
