// diffkin::io: model files (spec/CONVENTIONS.md §8), read with nlohmann-json.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <locale>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "robot.hpp"
#include "urdf.hpp"

namespace diffkin {
namespace io_detail {

using nlohmann::json;

inline std::string read_file(const std::string& path);

/// Reads one model object, prefixing every error with its source and field path.
class ModelReader {
 public:
  ModelReader(std::string source, std::filesystem::path base_dir)
      : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  [[noreturn]] void fail(const char* code, const std::string& path, const std::string& what) const {
    throw Error(code, printable(source_ + ": " + path + ": " + what));
  }

  const json& field(const json& object, const std::string& path, const char* key) const {
    const auto it = object.find(key);
    if (it == object.end())
      fail(errc::missing_field, path.empty() ? key : path + "." + key, "required field is missing");
    return *it;
  }

  void expect_object(const json& j, const std::string& path, std::initializer_list<const char*> keys) const {
    if (!j.is_object()) fail(errc::wrong_type, path, std::string("expected an object, got ") + j.type_name());
    for (const auto& item : j.items()) {
      bool known = false;
      for (const char* key : keys) known = known || item.key() == key;
      if (!known) {
        std::string list;
        for (const char* key : keys) list += std::string(list.empty() ? "" : ", ") + key;
        fail(errc::unknown_field, path.empty() ? item.key() : path + "." + item.key(),
             "unknown field; expected one of: " + list);
      }
    }
  }

  double number(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(errc::wrong_type, path, std::string("expected a number, got ") + j.type_name());
    const double value = j.get<double>();
    if (!std::isfinite(value)) fail(errc::non_finite, path, "expected a finite number");
    return value;
  }

  std::string string(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(errc::wrong_type, path, std::string("expected a string, got ") + j.type_name());
    return j.get<std::string>();
  }

  const json& array(const json& j, const std::string& path, std::size_t size = 0) const {
    if (!j.is_array()) fail(errc::wrong_type, path, std::string("expected an array, got ") + j.type_name());
    if (size != 0 && j.size() != size) {
      fail(errc::wrong_shape, path, "expected " + std::to_string(size) + " entries, got " + std::to_string(j.size()));
    }
    return j;
  }

  Eigen::Matrix4d matrix4(const json& j, const std::string& path) const {
    array(j, path, 4);
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r) {
      const std::string row_path = path + "[" + std::to_string(r) + "]";
      const json& row = array(j[r], row_path, 4);
      for (int c = 0; c < 4; ++c) T(r, c) = number(row[c], row_path + "[" + std::to_string(c) + "]");
    }
    return T;
  }

  Robot read(const json& model) const {
    expect_object(model, "model", {"name", "source", "angle_unit", "dh", "poe", "urdf", "base", "tool"});
    double angle_scale = 1.0;
    if (model.contains("angle_unit")) {
      const std::string unit = string(model["angle_unit"], "angle_unit");
      if (unit == "deg") {
        angle_scale = M_PI / 180.0;
      } else if (unit != "rad") {
        fail(errc::unknown_angle_unit, "angle_unit", "expected \"rad\" or \"deg\", got \"" + unit + "\"");
      }
    }
    if (model.contains("name")) string(model["name"], "name");
    if (model.contains("source")) string(model["source"], "source");
    const Eigen::Matrix4d base = model.contains("base") ? matrix4(model["base"], "base") : Eigen::Matrix4d::Identity();
    const Eigen::Matrix4d tool = model.contains("tool") ? matrix4(model["tool"], "tool") : Eigen::Matrix4d::Identity();
    const int forms = int(model.contains("dh")) + int(model.contains("poe")) + int(model.contains("urdf"));
    if (forms != 1) {
      fail(errc::model_form, "model",
           std::string("gives ") + (forms == 0 ? "none" : "more than one") +
               " of \"dh\", \"poe\" and \"urdf\"; expected exactly one");
    }
    try {
      Robot robot = model.contains("dh")    ? read_dh(model["dh"], angle_scale, base, tool)
                    : model.contains("poe") ? read_poe(model["poe"], angle_scale, base, tool)
                                            : read_urdf(model["urdf"], base, tool);
      return model.contains("name") ? robot.with_name(model["name"].get<std::string>()) : robot;
    } catch (const Error& e) {
      const std::string prefix = printable(source_ + ": ");
      if (std::string(e.what()).rfind(prefix, 0) == 0) throw;
      throw Error(e.code(), prefix + printable(e.what()));
    }
  }

 private:
  Robot read_dh(const json& dh, double angle_scale, const Eigen::Matrix4d& base, const Eigen::Matrix4d& tool) const {
    expect_object(dh, "dh", {"convention", "joints", "off_chain"});
    const std::string convention_name = string(field(dh, "dh", "convention"), "dh.convention");
    DHConvention convention;
    if (convention_name == "standard") {
      convention = DHConvention::Standard;
    } else if (convention_name == "modified") {
      convention = DHConvention::Modified;
    } else {
      fail(errc::unknown_convention, "dh.convention",
           "expected \"standard\" or \"modified\", got \"" + convention_name + "\"");
    }
    const json& rows = array(field(dh, "dh", "joints"), "dh.joints");
    std::vector<DHJoint> joints;
    joints.reserve(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string path = "dh.joints[" + std::to_string(i) + "]";
      const json& row = rows[i];
      expect_object(row, path, {"type", "a", "alpha", "d", "theta", "name", "limits", "mimic"});
      DHJoint joint;
      joint.type = joint_type(row, path);
      joint.a = number(field(row, path, "a"), path + ".a");
      joint.alpha = angle_scale * number(field(row, path, "alpha"), path + ".alpha");
      joint.d = number(field(row, path, "d"), path + ".d");
      joint.theta = angle_scale * number(field(row, path, "theta"), path + ".theta");
      joints.push_back(joint);
    }
    const Robot robot = Robot::from_dh(joints, convention, base, tool);
    const std::vector<OffChainJoint> off_chain = read_off_chain(dh, "dh", angle_scale);
    return robot.with_joint_info(read_joint_info(&rows, "dh.joints", robot, angle_scale, off_chain), off_chain);
  }

  /// The "type" field of a DH row or an off-chain leader at `path`: revolute or prismatic.
  JointType joint_type(const json& object, const std::string& path) const {
    const std::string type = string(field(object, path, "type"), path + ".type");
    if (type == "revolute") return JointType::Revolute;
    if (type != "prismatic") {
      fail(errc::unknown_joint_type, path + ".type", "expected \"revolute\" or \"prismatic\", got \"" + type + "\"");
    }
    return JointType::Prismatic;
  }

  /// The "limits" field [lower, upper] of the joint at `at`, times `scale` (rad per unit).
  void read_limits(const json& value, const std::string& at, double scale, double& lower, double& upper) const {
    const json& limits = array(value, at + ".limits", 2);
    lower = scale * number(limits[0], at + ".limits[0]");
    upper = scale * number(limits[1], at + ".limits[1]");
  }

  /// The off-chain leaders of `form` ("dh" or "poe"; spec/CONVENTIONS.md §8), none when absent:
  /// each a name, a type (revolute or prismatic) and optional limits, rad (or degrees by
  /// angle_unit) for revolute ones.
  std::vector<OffChainJoint> read_off_chain(const json& form, const std::string& path, double angle_scale) const {
    std::vector<OffChainJoint> out;
    if (!form.contains("off_chain")) return out;
    const std::string list_path = path + ".off_chain";
    const json& list = array(form["off_chain"], list_path);
    for (std::size_t j = 0; j < list.size(); ++j) {
      const std::string at = list_path + "[" + std::to_string(j) + "]";
      expect_object(list[j], at, {"name", "type", "limits"});
      OffChainJoint joint;
      joint.name = string(field(list[j], at, "name"), at + ".name");
      joint.type = joint_type(list[j], at);
      if (list[j].contains("limits")) {
        read_limits(list[j]["limits"], at, joint.type == JointType::Prismatic ? 1.0 : angle_scale, joint.lower,
                    joint.upper);
      }
      out.push_back(joint);
    }
    return out;
  }

  /// Names, limits and mimics from one object per chain joint (DH rows or poe.joints; null
  /// for none: default names, no limits, no mimics); a mimic's joint names a chain joint or
  /// one of `off_chain`, whose names are checked against the chain's first.
  std::vector<JointInfo> read_joint_info(const json* rows, const std::string& path, const Robot& robot,
                                         double angle_scale, const std::vector<OffChainJoint>& off_chain) const {
    const int n = robot.chain_size();
    std::vector<JointInfo> info(n);
    std::unordered_map<std::string, int> leaders;  // a name given in the model -> leader index (Mimic::leader)
    for (int i = 0; rows && i < n; ++i) {
      const std::string at = path + "[" + std::to_string(i) + "]";
      const json& row = (*rows)[i];
      const double scale = robot.chain_joint_type(i) == JointType::Prismatic ? 1.0 : angle_scale;
      if (row.contains("name")) {
        info[i].name = string(row["name"], at + ".name");
        leaders.emplace(info[i].name, i);
      }
      if (row.contains("limits")) read_limits(row["limits"], at, scale, info[i].lower, info[i].upper);
    }
    for (std::size_t j = 0; j < off_chain.size(); ++j) {
      const auto [it, fresh] = leaders.emplace(off_chain[j].name, n + static_cast<int>(j));
      if (!fresh) {
        const std::string other =
            it->second < n ? path + "[" + std::to_string(it->second) + "]"
                           : path.substr(0, path.find('.')) + ".off_chain[" + std::to_string(it->second - n) + "]";
        fail(errc::duplicate_name, path.substr(0, path.find('.')) + ".off_chain[" + std::to_string(j) + "].name",
             "the name \"" + off_chain[j].name + "\" is already used by " + other);
      }
    }
    for (int i = 0; rows && i < n; ++i) {
      if (!(*rows)[i].contains("mimic")) continue;
      const std::string at = path + "[" + std::to_string(i) + "].mimic";
      const json& mimic = (*rows)[i]["mimic"];
      expect_object(mimic, at, {"joint", "multiplier", "offset"});
      const std::string leader = string(field(mimic, at, "joint"), at + ".joint");
      const auto it = leaders.find(leader);
      if (it == leaders.end()) fail(errc::bad_mimic, at + ".joint", "no joint is named \"" + leader + "\"");
      const double scale = robot.chain_joint_type(i) == JointType::Prismatic ? 1.0 : angle_scale;
      info[i].mimic =
          Mimic{it->second, mimic.contains("multiplier") ? number(mimic["multiplier"], at + ".multiplier") : 1.0,
                mimic.contains("offset") ? scale * number(mimic["offset"], at + ".offset") : 0.0};
    }
    return info;
  }

  Robot read_urdf(const json& urdf, const Eigen::Matrix4d& base, const Eigen::Matrix4d& tool) const {
    expect_object(urdf, "urdf", {"path", "base", "tip"});
    const std::filesystem::path path = base_dir_ / string(field(urdf, "urdf", "path"), "urdf.path");
    const std::string base_link = urdf.contains("base") ? string(urdf["base"], "urdf.base") : "";
    const std::string tip_link = urdf.contains("tip") ? string(urdf["tip"], "urdf.tip") : "";
    return urdf::from_urdf(read_file(path.string()), base_link, tip_link, path.string()).with_base_tool(base, tool);
  }

  Robot read_poe(const json& poe, double angle_scale, const Eigen::Matrix4d& base, const Eigen::Matrix4d& tool) const {
    expect_object(poe, "poe", {"form", "screws", "M", "joints", "off_chain"});
    const std::string form_name = string(field(poe, "poe", "form"), "poe.form");
    PoeForm form;
    if (form_name == "space") {
      form = PoeForm::Space;
    } else if (form_name == "body") {
      form = PoeForm::Body;
    } else {
      fail(errc::unknown_form, "poe.form", "expected \"space\" or \"body\", got \"" + form_name + "\"");
    }
    const json& rows = array(field(poe, "poe", "screws"), "poe.screws");
    Screws screws(rows.size(), 6);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string path = "poe.screws[" + std::to_string(i) + "]";
      const json& row = array(rows[i], path, 6);
      for (int k = 0; k < 6; ++k) screws(i, k) = number(row[k], path + "[" + std::to_string(k) + "]");
    }
    const Eigen::Matrix4d M = matrix4(field(poe, "poe", "M"), "poe.M");
    const Robot robot = Robot::from_poe(screws, M, form, base, tool);
    const std::vector<OffChainJoint> off_chain = read_off_chain(poe, "poe", angle_scale);
    if (!poe.contains("joints") && !poe.contains("off_chain")) return robot;
    const json* joints = nullptr;
    if (poe.contains("joints")) {
      joints = &array(poe["joints"], "poe.joints", rows.size());
      for (std::size_t i = 0; i < joints->size(); ++i) {
        expect_object((*joints)[i], "poe.joints[" + std::to_string(i) + "]", {"name", "limits", "mimic"});
      }
    }
    return robot.with_joint_info(read_joint_info(joints, "poe.joints", robot, angle_scale, off_chain), off_chain);
  }

  std::string source_;
  std::filesystem::path base_dir_;
};

/// The most bytes a model file or a URDF may hold (spec/CONVENTIONS.md §8.1).
inline constexpr std::uintmax_t kMaxFileSize = std::uintmax_t(64) << 20;

/// The whole content of a regular file of at most kMaxFileSize bytes (links followed), or
/// Error(io_error) naming the path and what it is: missing, a directory, a FIFO, a device,
/// a socket, or too large (spec/CONVENTIONS.md §8.1).
inline std::string read_file(const std::string& path) {
  namespace fs = std::filesystem;
  const std::string where = printable(path);
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (status.type() == fs::file_type::not_found) throw Error(errc::io_error, where + ": no such file");
  if (error) throw Error(errc::io_error, where + ": cannot read the file (" + error.message() + ")");
  const char* kind = nullptr;
  switch (status.type()) {
    case fs::file_type::regular:
      break;
    case fs::file_type::directory:
      kind = "a directory";
      break;
    case fs::file_type::fifo:
      kind = "a FIFO";
      break;
    case fs::file_type::character:
      kind = "a character device";
      break;
    case fs::file_type::block:
      kind = "a block device";
      break;
    case fs::file_type::socket:
      kind = "a socket";
      break;
    default:
      kind = "not a regular file";
      break;
  }
  if (kind) throw Error(errc::io_error, where + ": expected a regular file, got " + kind);
  const std::uintmax_t size = fs::file_size(path, error);
  if (!error && size > kMaxFileSize) {
    throw Error(errc::io_error, where + ": expected a file of at most 64 MiB, got " + std::to_string(size) + " bytes");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(errc::io_error, where + ": cannot open the file for reading");
  // Read at most one byte past the limit, in case the file grew since it was measured.
  std::string text;
  char buffer[1 << 16];
  while (file && text.size() <= kMaxFileSize) {
    file.read(buffer, sizeof buffer);
    text.append(buffer, static_cast<std::size_t>(file.gcount()));
  }
  if (file.bad()) throw Error(errc::io_error, where + ": read failed");
  if (text.size() > kMaxFileSize) throw Error(errc::io_error, where + ": expected a file of at most 64 MiB, got more");
  return text;
}

/// The deepest nesting of arrays and objects that JSON text may have (spec/CONVENTIONS.md §8.1).
inline constexpr std::size_t kMaxJsonDepth = 64;

/// Builds a json value from nlohmann's SAX events by the rules of spec/CONVENTIONS.md §8.1:
/// a key given twice in one object and nesting deeper than kMaxJsonDepth are json_syntax;
/// a number beyond the double range is non_finite; every other parse error is json_syntax.
class StrictJsonBuilder {
 public:
  explicit StrictJsonBuilder(const std::string& source) : source_(source) {}

  json result;

  bool null() { return put(nullptr); }
  bool boolean(bool value) { return put(value); }
  bool number_integer(json::number_integer_t value) { return put(value); }
  bool number_unsigned(json::number_unsigned_t value) { return put(value); }
  bool number_float(json::number_float_t value, const json::string_t&) { return put(value); }
  bool string(json::string_t& value) { return put(std::move(value)); }
  bool binary(json::binary_t& value) { return put(json::binary(std::move(value))); }
  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& name) {
    if (open_.back().value->contains(name)) {
      const std::string& at = open_.back().path;
      throw Error(errc::json_syntax, printable(source_ + ": " + (at.empty() ? "" : at + ": ") + "the key \"" + name +
                                               "\" is given twice in one object"));
    }
    key_ = std::move(name);
    return true;
  }

  bool parse_error(std::size_t, const std::string& token, const json::exception& e) {
    if (e.id == 406) {  // nlohmann's out_of_range.406: a number that overflows
      const std::string shown =
          token.size() > 40 ? token.substr(0, 40) + "... (" + std::to_string(token.size()) + " characters)" : token;
      throw Error(errc::non_finite,
                  printable(source_ + ": expected a finite number, got " + shown + ", beyond the double range"));
    }
    std::string reason = e.what();
    const auto at = reason.find("parse error");
    if (at != std::string::npos) reason = reason.substr(at + std::string("parse error").size() + 1);
    throw Error(errc::json_syntax, printable(source_ + ": not well-formed JSON " + reason));
  }

 private:
  struct Open {
    json* value;
    std::string path;
  };

  /// The place of the next value: the root, the next entry of the open array, or the key
  /// just read in the open object.
  std::pair<json*, std::string> place(json value) {
    if (open_.empty()) {
      result = std::move(value);
      return {&result, ""};
    }
    Open& parent = open_.back();
    if (parent.value->is_array()) {
      const std::string path = parent.path + "[" + std::to_string(parent.value->size()) + "]";
      parent.value->push_back(std::move(value));
      return {&parent.value->back(), path};
    }
    json& slot = (*parent.value)[key_];
    slot = std::move(value);
    return {&slot, parent.path.empty() ? key_ : parent.path + "." + key_};
  }

  bool put(json value) {
    place(std::move(value));
    return true;
  }

  bool open(json container) {
    if (open_.size() >= kMaxJsonDepth) {
      throw Error(errc::json_syntax, printable(source_) + ": arrays and objects nested deeper than " +
                                         std::to_string(kMaxJsonDepth) + " levels");
    }
    auto [value, path] = place(std::move(container));
    open_.push_back({value, std::move(path)});
    return true;
  }

  bool close() {
    open_.pop_back();
    return true;
  }

  const std::string& source_;
  std::vector<Open> open_;
  std::string key_;
};

/// Parses JSON text strictly (spec/CONVENTIONS.md §8.1), mapping the parser's errors to
/// diffkin codes: one leading byte-order mark is skipped; malformed text, invalid UTF-8, a
/// lone surrogate escape, a duplicate key or nesting deeper than 64 levels is json_syntax;
/// a number beyond the double range is non_finite.
inline json parse(const std::string& text, const std::string& source) {
  StrictJsonBuilder builder(source);
  json::sax_parse(text, &builder);
  return std::move(builder.result);
}

}  // namespace io_detail

/// A Robot from a parsed model object (spec/CONVENTIONS.md §8). `source` names it in errors;
/// a relative URDF path resolves against `base_dir`.
inline Robot from_json(const nlohmann::json& model, const std::string& source = "<model>",
                       const std::string& base_dir = "") {
  return io_detail::ModelReader(source, base_dir).read(model);
}

/// A Robot from model JSON text. `source` names it in errors (a file name, "<stdin>").
inline Robot load_json(const std::string& text, const std::string& source = "<string>",
                       const std::string& base_dir = "") {
  return from_json(io_detail::parse(text, source), source, base_dir);
}

/// The folder of the built-in models: $DIFFKIN_MODELS_DIR, else the one this build knows.
inline std::string models_dir() {
  if (const char* dir = std::getenv("DIFFKIN_MODELS_DIR"); dir && *dir) return dir;
#ifdef DIFFKIN_MODELS_DIR
  return DIFFKIN_MODELS_DIR;
#else
  throw Error(errc::io_error, "the built-in models are not installed; set DIFFKIN_MODELS_DIR");
#endif
}

/// The names of the built-in models, sorted ("planar2r", "puma560", "ur5", ...).
inline std::vector<std::string> models() {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(models_dir(), error)) {
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  }
  if (error) throw Error(errc::io_error, models_dir() + ": " + error.message());
  std::sort(names.begin(), names.end());
  return names;
}

/// A Robot from a model file (.json), a URDF (.urdf: the chain from link `base` to link
/// `tip`, empty for the root and the only leaf), or the name of a built-in model ("ur5").
/// Throws Error(io_error) if it cannot be read, and the codes of spec/CONVENTIONS.md §9
/// for its content, each message starting with the path.
inline Robot load(const std::string& path_or_name, const std::string& base = "", const std::string& tip = "") {
  std::filesystem::path path(path_or_name);
  if (!path.has_parent_path() && !path.has_extension() && !std::filesystem::exists(path)) {
    path = std::filesystem::path(models_dir()) / (path_or_name + ".json");
    if (!std::filesystem::exists(path)) {
      std::string names;
      for (const std::string& name : models()) names += (names.empty() ? "" : ", ") + name;
      throw Error(errc::io_error, path_or_name + ": no such file or built-in model; built-in models: " + names);
    }
  }
  const std::string text = io_detail::read_file(path.string());
  if (path.extension() == ".urdf" || path.extension() == ".xml") return urdf::from_urdf(text, base, tip, path.string());
  if (!base.empty() || !tip.empty()) {
    throw Error(errc::wrong_type, path.string() + ": base and tip links apply to URDF files only");
  }
  return load_json(text, path.string(), path.parent_path().string());
}

namespace io_detail {

inline nlohmann::json matrix_json(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < M.cols(); ++c) row.push_back(M(r, c));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace io_detail

/// The robot as a model object in PoE space form with its base, tool, joint names, limits,
/// mimics and off-chain leaders (poe.off_chain, when there are any; spec/CONVENTIONS.md §8):
/// from_json(to_json(robot)) is the same robot. Throws Error(bad_limits) for a joint limited
/// on one side only, which a model file cannot hold.
inline nlohmann::json to_json(const Robot& robot) {
  const auto add_limits = [](nlohmann::json& joint, const std::string& name, double lower, double upper) {
    if (std::isfinite(lower) || std::isfinite(upper)) {
      if (!std::isfinite(lower) || !std::isfinite(upper)) {
        throw Error(errc::bad_limits, "joint \"" + name + "\": a model file holds two finite limits or none");
      }
      joint["limits"] = {lower, upper};
    }
  };
  nlohmann::json joints = nlohmann::json::array();
  for (const JointInfo& info : robot.joint_info()) {
    nlohmann::json joint = {{"name", info.name}};
    add_limits(joint, info.name, info.lower, info.upper);
    if (info.mimic) {
      joint["mimic"] = {{"joint", robot.leader_name(*info.mimic)},
                        {"multiplier", info.mimic->multiplier},
                        {"offset", info.mimic->offset}};
    }
    joints.push_back(joint);
  }
  nlohmann::json model = {{"poe",
                           {{"form", "space"},
                            {"screws", io_detail::matrix_json(robot.screws(PoeForm::Space))},
                            {"M", io_detail::matrix_json(robot.home())},
                            {"joints", joints}}},
                          {"base", io_detail::matrix_json(robot.base())},
                          {"tool", io_detail::matrix_json(robot.tool())}};
  if (!robot.off_chain().empty()) {
    nlohmann::json off_chain = nlohmann::json::array();
    for (const OffChainJoint& leader : robot.off_chain()) {
      nlohmann::json joint = {{"name", leader.name}, {"type", to_string(leader.type)}};
      add_limits(joint, leader.name, leader.lower, leader.upper);
      off_chain.push_back(joint);
    }
    model["poe"]["off_chain"] = off_chain;
  }
  if (!robot.name().empty()) model["name"] = robot.name();
  return model;
}

}  // namespace diffkin
