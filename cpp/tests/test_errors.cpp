// Bad input: each error code of spec/CONVENTIONS.md §9, and messages that say where.
#include "support.hpp"

namespace diffkin::test {
namespace {

std::string code_of(const std::string& model_text) {
  try {
    load_json(model_text, "test.json");
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("test.json: ", 0), 0u) << e.what();
    return e.code();
  }
  return "no error";
}

const std::string kJoint = R"({"type": "revolute", "a": 1, "alpha": 0, "d": 0, "theta": 0})";
const std::string kIdentity = "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";

std::string dh_model(const std::string& joints, const std::string& extra = "") {
  return R"({"dh": {"convention": "standard", "joints": [)" + joints + "]}" + extra + "}";
}

std::string poe_model(const std::string& screws, const std::string& M = kIdentity) {
  return R"({"poe": {"form": "space", "screws": [)" + screws + R"(], "M": )" + M + "}}";
}

TEST(Errors, JsonSyntax) {
  EXPECT_EQ(code_of(""), "json_syntax");
  EXPECT_EQ(code_of(dh_model(kJoint).substr(0, 30)), "json_syntax");
  EXPECT_EQ(code_of(dh_model(kJoint) + " x"), "json_syntax");
  EXPECT_EQ(code_of(R"({"dh": {"convention": "standard", "joints": [{"type": "revolute", "a": NaN}]}})"),
            "json_syntax");
  try {
    load_json("{\n  \"dh\": ,\n}", "bad.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}

TEST(Errors, StructureAndTypes) {
  EXPECT_EQ(code_of("[]"), "wrong_type");
  EXPECT_EQ(code_of("{}"), "model_form");
  EXPECT_EQ(code_of(R"({"dh": {"convention": "standard", "joints": []}, "poe": {}})"), "model_form");
  EXPECT_EQ(code_of(R"({"dh": {"joints": []}})"), "missing_field");
  EXPECT_EQ(code_of(dh_model(R"({"type": "revolute", "a": 1, "alpha": 0, "d": 0})")), "missing_field");
  EXPECT_EQ(code_of(dh_model(R"({"type": "revolute", "a": "1", "alpha": 0, "d": 0, "theta": 0})")), "wrong_type");
  EXPECT_EQ(code_of(dh_model(R"({"type": "revolute", "a": 1, "alpah": 0, "d": 0, "theta": 0})")), "unknown_field");
  EXPECT_EQ(code_of(dh_model(kJoint, R"(, "colour": "red")")), "unknown_field");
  EXPECT_EQ(code_of(dh_model("")), "empty_chain");
  EXPECT_EQ(code_of(dh_model(kJoint, R"(, "base": [[1,0,0],[0,1,0],[0,0,1]])")), "wrong_shape");
  EXPECT_EQ(code_of(poe_model("[0,0,1,0,0]")), "wrong_shape");
}

TEST(Errors, Values) {
  EXPECT_EQ(code_of(dh_model(R"({"type": "revolute", "a": 1e999, "alpha": 0, "d": 0, "theta": 0})")), "non_finite");
  EXPECT_EQ(code_of(dh_model(R"({"type": "spherical", "a": 1, "alpha": 0, "d": 0, "theta": 0})")),
            "unknown_joint_type");
  EXPECT_EQ(code_of(R"({"dh": {"convention": "craig", "joints": [)" + kJoint + "]}}"), "unknown_convention");
  EXPECT_EQ(code_of(R"({"poe": {"form": "spatial", "screws": [[0,0,1,0,0,0]], "M": )" + kIdentity + "}}"),
            "unknown_form");
  EXPECT_EQ(code_of(dh_model(kJoint, R"(, "angle_unit": "grad")")), "unknown_angle_unit");
  EXPECT_EQ(code_of(poe_model("[0,0,2,0,0,0]")), "bad_screw_axis");
  EXPECT_EQ(code_of(poe_model("[0,0,0,0,0,0]")), "bad_prismatic_axis");
  EXPECT_EQ(code_of(poe_model("[0,0,0,0,0,2]")), "bad_prismatic_axis");
  EXPECT_EQ(code_of(poe_model("[0,0,1,0,0,0]", "[[1,0,0,0],[0,1,0,0],[0,0,1.001,0],[0,0,0,1]]")), "not_rigid");
  EXPECT_EQ(code_of(poe_model("[0,0,1,0,0,0]", "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1,1]]")), "not_rigid");
  EXPECT_EQ(code_of(dh_model(kJoint, R"(, "tool": [[-1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]])")), "not_rigid");
  EXPECT_EQ(code_of(dh_model(kJoint)), "no error");
}

TEST(Errors, MessagesNameTheField) {
  try {
    load_json(poe_model("[0,0,1,0,0,0],[0,0,0.5,0,0,0]"), "arm.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), "bad_screw_axis");
    EXPECT_NE(std::string(e.what()).find("arm.json: poe.screws[1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0.5"), std::string::npos) << e.what();
  }
}

TEST(Errors, MissingFile) {
  try {
    load("/nonexistent/robot.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), "io_error");
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.json"), std::string::npos);
  }
}

TEST(Errors, BadQ) {
  const Robot robot = load_json(dh_model(kJoint + "," + kJoint), "two.json");
  Workspace ws(robot);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 2);
  const auto code = [&](const Eigen::VectorXd& q) {
    try {
      robot.jacobian(q, Frame::Space, ws, J);
    } catch (const Error& e) {
      return e.code();
    }
    return std::string("no error");
  };
  EXPECT_EQ(code(Eigen::VectorXd::Zero(3)), "q_shape");
  EXPECT_EQ(code(Eigen::Vector2d(0.1, std::nan(""))), "non_finite");
  EXPECT_EQ(code(Eigen::Vector2d(0.1, INFINITY)), "non_finite");
  EXPECT_EQ(code(Eigen::Vector2d(0.1, 0.2)), "no error");
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_wrong(6, 3);
  EXPECT_THROW(robot.jacobian(Eigen::Vector2d(0, 0), Frame::Space, ws, J_wrong), Error);
  const Robot other = load_json(dh_model(kJoint), "one.json");
  Workspace ws_other(other);
  EXPECT_THROW(robot.fk(Eigen::Vector2d(0, 0), ws_other), Error);
}

}  // namespace
}  // namespace diffkin::test

namespace diffkin::test {
namespace {

/// The model a corpus case's "generate" entry describes.
nlohmann::json generated_model(const nlohmann::json& spec) {
  EXPECT_EQ(spec.at("kind"), "dh_chain");
  const nlohmann::json row = {
      {"type", "revolute"}, {"a", spec.at("a")}, {"alpha", spec.at("alpha")}, {"d", 0.0}, {"theta", 0.0}};
  return {{"dh", {{"convention", "standard"}, {"joints", nlohmann::json(spec.at("joints").get<std::size_t>(), row)}}}};
}

/// The robot of a corpus case: its URDF, model (raw text or object) or generated model.
Robot robot_of(const nlohmann::json& c) {
  const std::string id = c.at("id").get<std::string>();
  const std::string source = id + ".json";
  if (c.contains("urdf"))
    return urdf::from_urdf(c["urdf"].get<std::string>(), c.value("base", ""), c.value("tip", ""), id + ".urdf");
  if (c.contains("generate")) return from_json(generated_model(c["generate"]), source);
  const nlohmann::json& input = c.at("input");
  return input.is_string() ? load_json(input.get<std::string>(), source) : from_json(input, source);
}

/// Loads a corpus case and evaluates its q (default: q = 0).
void evaluate(const nlohmann::json& c) {
  const std::string id = c.at("id").get<std::string>();
  const Robot robot = robot_of(c);
  nlohmann::json qs = nlohmann::json::array({std::vector<double>(robot.dof(), 0.0)});
  if (c.contains("q")) qs = c["q"];
  if (c.contains("q_text")) qs = io_detail::parse(c["q_text"].get<std::string>(), id + ".json q");
  Workspace ws(robot);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, robot.dof());
  for (const auto& q_json : qs) {
    const std::vector<double> q = q_json.get<std::vector<double>>();
    const Eigen::Map<const Eigen::VectorXd> q_map(q.data(), q.size());
    robot.jacobian(q_map, Frame::Hybrid, ws, J);
    EXPECT_TRUE(J.allFinite() && robot.fk(q_map, ws).allFinite()) << id;
  }
}

/// A case that loads must give what its plain model "same_as" gives: the pose and the three
/// Jacobians to 1e-12 at q = 0 and at q_i = 0.1 (i + 1).
void expect_same_as(const nlohmann::json& c) {
  const std::string id = c.at("id").get<std::string>();
  const Robot robot = robot_of(c), plain = from_json(c.at("same_as"), id + ".json same_as");
  ASSERT_EQ(robot.dof(), plain.dof()) << id;
  Eigen::VectorXd q_rising(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) q_rising[i] = 0.1 * (i + 1);
  for (const Eigen::VectorXd& q : {Eigen::VectorXd(Eigen::VectorXd::Zero(robot.dof())), q_rising}) {
    expect_near(fk(robot, q), fk(plain, q), 1e-12, id + " fk");
    for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
      expect_near(jacobian(robot, q, frame), jacobian(plain, q, frame), 1e-12, id + " jacobian");
    }
  }
}

TEST(Errors, InvalidCorpus) {
  int cases = 0;
  for (const auto& entry : std::filesystem::directory_iterator(DIFFKIN_SPEC_DIR "/vectors/invalid")) {
    const nlohmann::json file = read_json_file(entry.path());
    for (const auto& c : file.at("cases")) {
      const std::string id = c.at("id").get<std::string>();
      if (c.at("expected_error").is_null()) {
        try {
          evaluate(c);
          if (c.contains("same_as")) expect_same_as(c);
        } catch (const Error& e) {
          ADD_FAILURE() << id << ": expected to load, got " << e.code() << ": " << e.what();
        }
        ++cases;
        continue;
      }
      try {
        evaluate(c);
        ADD_FAILURE() << id << ": no error, expected " << c.at("expected_error");
      } catch (const Error& e) {
        EXPECT_EQ(e.code(), c.at("expected_error").get<std::string>()) << id << ": " << e.what();
      }
      ++cases;
    }
  }
  EXPECT_GE(cases, 25);
}

}  // namespace
}  // namespace diffkin::test
