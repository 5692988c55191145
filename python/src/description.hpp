// What a Python robot was built from, kept so that pickle can build it again by the same
// steps: the copy in another process has the same chain, bit for bit, and so compares equal
// (robot_equal) and gives the same results.
//
// A description is a JSON object of one of these forms:
//   {"model": <model object, "dh" or "poe">, "source": "..."}       diffkin::from_json
//   {"urdf": "<URDF text>", "base": "link", "tip": "link", "source": "...",
//    "then": {"base": 4x4, "tool": 4x4, "name": "..."}}             urdf::from_urdf, then
//                                                                  with_base_tool, with_name
//   {"to_poe": "space" | "body", "of": <description>}              Robot::to_poe
// A model object whose "urdf" names a file becomes the second form, with the file's text,
// so that the description never depends on a file that may be gone where it is unpickled.
#pragma once

#include <cstring>
#include <diffkin/diffkin.hpp>
#include <filesystem>
#include <functional>
#include <string>

namespace dkpy {

/// The pickled state's tag: the first item of Robot.__getstate__().
inline constexpr const char* kDescriptionFormat = "diffkin-robot/1";

/// A 4x4 matrix of a model object that the model reader has already accepted.
inline Eigen::Matrix4d accepted_matrix4(const nlohmann::json& rows) {
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T(r, c) = rows.at(r).at(c).get<double>();
  }
  return T;
}

/// The description of a robot read from a model object by diffkin::from_json(model, source,
/// base_dir); a URDF file it names is read here, at the path the model reader resolves.
inline nlohmann::json model_description(const nlohmann::json& model, const std::string& source,
                                        const std::string& base_dir) {
  if (!model.contains("urdf")) return {{"model", model}, {"source", source}};
  const nlohmann::json& urdf = model["urdf"];
  const std::string path = (std::filesystem::path(base_dir) / urdf["path"].get<std::string>()).string();
  const nlohmann::json identity = diffkin::io_detail::matrix_json(Eigen::Matrix4d::Identity());
  nlohmann::json then = {{"base", model.value("base", identity)}, {"tool", model.value("tool", identity)}};
  if (model.contains("name")) then["name"] = model["name"];
  return {{"urdf", diffkin::io_detail::read_file(path)},
          {"base", urdf.value("base", "")},
          {"tip", urdf.value("tip", "")},
          {"source", path},
          {"then", then}};
}

inline nlohmann::json urdf_description(const std::string& text, const std::string& base, const std::string& tip,
                                       const std::string& source) {
  return {{"urdf", text}, {"base", base}, {"tip", tip}, {"source", source}};
}

/// The robot a description describes, built by the steps that first built it. Throws
/// Error(wrong_type) for an object that is no description.
inline diffkin::Robot robot_from_description(const nlohmann::json& d) {
  if (d.is_object() && d.contains("model")) return diffkin::from_json(d["model"], d.value("source", "<model>"));
  if (d.is_object() && d.contains("urdf")) {
    diffkin::Robot robot = diffkin::urdf::from_urdf(d["urdf"].get<std::string>(), d["base"].get<std::string>(),
                                                    d["tip"].get<std::string>(), d["source"].get<std::string>());
    if (!d.contains("then")) return robot;
    const nlohmann::json& then = d["then"];
    robot = robot.with_base_tool(accepted_matrix4(then["base"]), accepted_matrix4(then["tool"]));
    return then.contains("name") ? robot.with_name(then["name"].get<std::string>()) : robot;
  }
  if (d.is_object() && d.contains("to_poe")) {
    const diffkin::PoeForm form = d["to_poe"] == "body" ? diffkin::PoeForm::Body : diffkin::PoeForm::Space;
    return robot_from_description(d["of"]).to_poe(form);
  }
  throw diffkin::Error(diffkin::errc::wrong_type, "Robot.__setstate__: not the state of a diffkin robot");
}

/// Whether two robots are the same model: the same name, the same chain joints (types,
/// pitches, names, limits, mimics), the same off-chain leaders (names, types, limits), the
/// same base and tool, and the same chain, compared exactly at home: every joint frame,
/// every link frame and the end effector.
inline bool robot_equal(const diffkin::Robot& a, const diffkin::Robot& b) {
  if (a.name() != b.name() || a.chain_size() != b.chain_size() || a.dof() != b.dof() || a.base() != b.base() ||
      a.tool() != b.tool() || a.off_chain().size() != b.off_chain().size()) {
    return false;
  }
  for (std::size_t j = 0; j < a.off_chain().size(); ++j) {
    const diffkin::OffChainJoint &x = a.off_chain()[j], &y = b.off_chain()[j];
    if (x.name != y.name || x.type != y.type || x.lower != y.lower || x.upper != y.upper) return false;
  }
  for (int i = 0; i < a.chain_size(); ++i) {
    const diffkin::JointInfo &x = a.joint_info()[i], &y = b.joint_info()[i];
    const bool same_mimic =
        x.mimic.has_value() == y.mimic.has_value() &&
        (!x.mimic || (x.mimic->leader == y.mimic->leader && x.mimic->multiplier == y.mimic->multiplier &&
                      x.mimic->offset == y.mimic->offset));
    if (a.chain_joint_type(i) != b.chain_joint_type(i) || a.chain_joint_pitch(i) != b.chain_joint_pitch(i) ||
        x.name != y.name || x.lower != y.lower || x.upper != y.upper || !same_mimic) {
      return false;
    }
  }
  if (a.chain_frames_home() != b.chain_frames_home()) return false;
  diffkin::Workspace ws_a(a), ws_b(b);
  const Eigen::VectorXd q_home = Eigen::VectorXd::Zero(a.dof());
  return a.frames(q_home, ws_a) == b.frames(q_home, ws_b);
}

/// A hash that equal robots share: of the name, the chain's size and the home pose.
inline size_t robot_hash(const diffkin::Robot& robot) {
  size_t h = std::hash<std::string>()(robot.name()) ^ (std::hash<int>()(robot.chain_size()) << 1);
  const Eigen::Matrix4d T_home = robot.chain_frames_home().back();
  for (int k = 0; k < 16; ++k) {
    const double x = T_home.data()[k] + 0.0;  // -0.0 and 0.0 are equal, so they hash alike
    uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    h = h * 1099511628211u ^ std::hash<uint64_t>()(bits);
  }
  return h;
}

}  // namespace dkpy
