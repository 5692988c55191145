// diffkin::io: model files (spec/CONVENTIONS.md §8), read with nlohmann-json.
#pragma once

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "robot.hpp"

namespace diffkin {
namespace io_detail {

using nlohmann::json;

/// Reads one model object, prefixing every error with its source and field path.
class ModelReader {
 public:
  explicit ModelReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const char* code, const std::string& path, const std::string& what) const {
    throw Error(code, source_ + ": " + path + ": " + what);
  }

  const json& field(const json& object, const std::string& path, const char* key) const {
    const auto it = object.find(key);
    if (it == object.end()) fail(errc::missing_field, path.empty() ? key : path + "." + key, "required field is missing");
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
    expect_object(model, "model", {"name", "source", "angle_unit", "dh", "poe", "base", "tool"});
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
    const bool has_dh = model.contains("dh"), has_poe = model.contains("poe");
    if (has_dh == has_poe) {
      fail(errc::model_form, "model", has_dh ? "gives both \"dh\" and \"poe\"; expected exactly one"
                                             : "gives neither \"dh\" nor \"poe\"; expected exactly one");
    }
    try {
      Robot robot = has_dh ? read_dh(model["dh"], angle_scale, base, tool) : read_poe(model["poe"], base, tool);
      return robot.with_name(model.value("name", ""));
    } catch (const Error& e) {
      if (std::string(e.what()).rfind(source_ + ": ", 0) == 0) throw;
      throw Error(e.code(), source_ + ": " + e.what());
    }
  }

 private:
  Robot read_dh(const json& dh, double angle_scale, const Eigen::Matrix4d& base, const Eigen::Matrix4d& tool) const {
    expect_object(dh, "dh", {"convention", "joints"});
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
      expect_object(row, path, {"type", "a", "alpha", "d", "theta"});
      DHJoint joint;
      const std::string type = string(field(row, path, "type"), path + ".type");
      if (type == "revolute") {
        joint.type = JointType::Revolute;
      } else if (type == "prismatic") {
        joint.type = JointType::Prismatic;
      } else {
        fail(errc::unknown_joint_type, path + ".type", "expected \"revolute\" or \"prismatic\", got \"" + type + "\"");
      }
      joint.a = number(field(row, path, "a"), path + ".a");
      joint.alpha = angle_scale * number(field(row, path, "alpha"), path + ".alpha");
      joint.d = number(field(row, path, "d"), path + ".d");
      joint.theta = angle_scale * number(field(row, path, "theta"), path + ".theta");
      joints.push_back(joint);
    }
    return Robot::from_dh(joints, convention, base, tool);
  }

  Robot read_poe(const json& poe, const Eigen::Matrix4d& base, const Eigen::Matrix4d& tool) const {
    expect_object(poe, "poe", {"form", "screws", "M"});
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
    return Robot::from_poe(screws, M, form, base, tool);
  }

  std::string source_;
};

/// Parses JSON text strictly, mapping the parser's errors to diffkin codes.
inline json parse(const std::string& text, const std::string& source) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    std::string reason = e.what();
    const auto at = reason.find("parse error");
    if (at != std::string::npos) reason = reason.substr(at + std::string("parse error").size() + 1);
    throw Error(errc::json_syntax, source + ": not well-formed JSON " + reason);
  } catch (const json::out_of_range& e) {
    throw Error(errc::non_finite, source + ": a number overflows to infinity (" + e.what() + ")");
  }
}

}  // namespace io_detail

/// A Robot from a parsed model object (spec/CONVENTIONS.md §8). `source` names it in errors.
inline Robot from_json(const nlohmann::json& model, const std::string& source = "<model>") {
  return io_detail::ModelReader(source).read(model);
}

/// A Robot from model JSON text. `source` names it in errors (a file name, "<stdin>").
inline Robot load_json(const std::string& text, const std::string& source = "<string>") {
  return from_json(io_detail::parse(text, source), source);
}

/// A Robot from a model file. Throws Error(io_error) if it cannot be read, and the codes
/// of spec/CONVENTIONS.md §9 for its content, each message starting with the path.
inline Robot load(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(errc::io_error, path + ": cannot open the file for reading");
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw Error(errc::io_error, path + ": read failed");
  return load_json(text.str(), path);
}

}  // namespace diffkin
