// Shared helpers of the Python bindings: numpy arrays in and out, names to enums, Python
// objects to JSON, and the Python-side robot.
#pragma once

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <diffkin/diffkin.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;

namespace dkpy {

using Array = nb::ndarray<nb::numpy, double>;
using InArray = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;
using RowMajor6X = Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>;
using RowMajor4 = Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>;

[[noreturn]] inline void raise(const char* code, const std::string& message) { throw diffkin::Error(code, message); }

/// A new C-ordered float64 numpy array of the given shape, uninitialised: every caller
/// writes all of it.
inline Array new_array(std::initializer_list<size_t> shape_list) {
  std::vector<size_t> shape(shape_list);
  size_t size = 1;
  for (size_t s : shape) size *= s;
  double* data = new double[size];
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<double*>(p); });
  return Array(data, shape.size(), shape.data(), owner);
}

/// A shape as Python writes it: "(4, 4)", "(6,)".
template <class Extent>
std::string shape_string(const Extent* extents, size_t ndim) {
  std::string s = "(";
  for (size_t i = 0; i < ndim; ++i) s += (i ? ", " : "") + std::to_string(extents[i]);
  return s + (ndim == 1 ? ",)" : ")");
}
inline std::string shape_string(const InArray& a) { return shape_string(a.shape_ptr(), a.ndim()); }

// Names of enumerations, read by the core's tables (spec/names.json); a diffkin::Error becomes
// a DiffkinError with its code.
inline diffkin::Frame frame_of(std::string_view name) { return diffkin::frame_names.parse(name, "frame"); }
inline diffkin::Order order_of(std::string_view name) { return diffkin::order_names.parse(name, "order"); }
inline diffkin::PoeForm form_of(std::string_view name) { return diffkin::poe_form_names.parse(name, "form"); }

/// A Python str as UTF-8, or Error(wrong_type) naming `path` for one holding lone surrogates.
inline std::string utf8_of(nb::handle str, const std::string& path) {
  Py_ssize_t size = 0;
  const char* data = PyUnicode_AsUTF8AndSize(str.ptr(), &size);
  if (!data) {
    PyErr_Clear();
    raise(diffkin::errc::wrong_type,
          path + ": expected a string of Unicode characters, got one holding a lone surrogate");
  }
  return std::string(data, static_cast<size_t>(size));
}

/// A Python object (dict, list, tuple, numpy array, number, string, bool, None) as JSON, read
/// as a model file is (spec/CONVENTIONS.md §8.1): an integer as its nearest double, and
/// nesting deeper than 64 levels (a list that holds itself included) refused with wrong_type.
inline nlohmann::json to_json(nb::handle obj, const std::string& path, int depth = 1) {
  constexpr int max_depth = 64;
  if (obj.is_none()) return nullptr;
  if (nb::isinstance<nb::bool_>(obj)) return nb::cast<bool>(obj);
  if (nb::isinstance<nb::int_>(obj)) {
    const double value = PyLong_AsDouble(obj.ptr());
    if (value == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      raise(diffkin::errc::non_finite, path + ": expected a finite number, got an integer beyond the double range");
    }
    return value;
  }
  if (nb::isinstance<nb::float_>(obj)) return nb::cast<double>(obj);
  if (nb::isinstance<nb::str>(obj)) return utf8_of(obj, path);
  const bool container =
      nb::isinstance<nb::dict>(obj) || nb::isinstance<nb::list>(obj) || nb::isinstance<nb::tuple>(obj);
  if (container && depth > max_depth) {
    raise(diffkin::errc::wrong_type, (path.empty() ? std::string("model") : path) + ": expected at most " +
                                         std::to_string(max_depth) +
                                         " levels of nesting (or a list that holds itself)");
  }
  if (nb::isinstance<nb::dict>(obj)) {
    nlohmann::json out = nlohmann::json::object();
    for (auto [key, value] : nb::borrow<nb::dict>(obj)) {
      if (!nb::isinstance<nb::str>(key)) {
        raise(diffkin::errc::wrong_type, (path.empty() ? std::string("model") : path) +
                                             ": expected string keys, got a " +
                                             std::string(nb::str(nb::type_name(key.type())).c_str()));
      }
      const std::string k = utf8_of(key, path);
      out[k] = to_json(value, path.empty() ? k : path + "." + k, depth + 1);
    }
    return out;
  }
  if (!container && nb::hasattr(obj, "tolist"))
    return to_json(obj.attr("tolist")(), path, depth);  // numpy arrays, scalars
  if (container) {
    nlohmann::json out = nlohmann::json::array();
    size_t i = 0;
    for (nb::handle item : obj) out.push_back(to_json(item, path + "[" + std::to_string(i++) + "]", depth + 1));
    return out;
  }
  raise(diffkin::errc::wrong_type,
        path + ": cannot be read as JSON: " + std::string(nb::str(nb::type_name(obj.type())).c_str()));
}

/// The model object of a DH robot given from Python (rows may be 4-number arrays), with its
/// off-chain leaders unless off_chain is None.
inline nlohmann::json dh_model(nb::handle joints, const std::string& convention, nb::handle base, nb::handle tool,
                               const std::string& angle_unit, const std::string& name, nb::handle off_chain) {
  nlohmann::json rows = to_json(joints, "dh.joints");
  if (rows.is_array()) {
    for (auto& row : rows) {
      if (row.is_array() && row.size() == 4) {
        row = {{"type", "revolute"}, {"a", row[0]}, {"alpha", row[1]}, {"d", row[2]}, {"theta", row[3]}};
      }
    }
  }
  nlohmann::json model = {{"dh", {{"convention", convention}, {"joints", rows}}}, {"angle_unit", angle_unit}};
  if (!off_chain.is_none()) model["dh"]["off_chain"] = to_json(off_chain, "dh.off_chain");
  if (!name.empty()) model["name"] = name;
  if (!base.is_none()) model["base"] = to_json(base, "base");
  if (!tool.is_none()) model["tool"] = to_json(tool, "tool");
  return model;
}

/// The model object of a PoE robot given from Python, with the names, limits and mimics of
/// its joints and its off-chain leaders unless joints or off_chain is None.
inline nlohmann::json poe_model(nb::handle screws, nb::handle M, const std::string& form, nb::handle base,
                                nb::handle tool, const std::string& name, nb::handle joints, nb::handle off_chain) {
  nlohmann::json model = {
      {"poe", {{"form", form}, {"screws", to_json(screws, "poe.screws")}, {"M", to_json(M, "poe.M")}}}};
  if (!joints.is_none()) model["poe"]["joints"] = to_json(joints, "poe.joints");
  if (!off_chain.is_none()) model["poe"]["off_chain"] = to_json(off_chain, "poe.off_chain");
  if (!name.empty()) model["name"] = name;
  if (!base.is_none()) model["base"] = to_json(base, "base");
  if (!tool.is_none()) model["tool"] = to_json(tool, "tool");
  return model;
}

inline Eigen::Matrix4d matrix4_of(const InArray& a, const char* what) {
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
    raise(diffkin::errc::wrong_shape, std::string(what) + ": expected shape (4, 4), got " + shape_string(a));
  }
  return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(a.data());
}

/// The Python-side robot: the immutable model, a workspace for single evaluations (used
/// under the GIL; batches make their own), and the description it was built from, which
/// pickle keeps (description.hpp).
struct PyRobot {
  diffkin::Robot robot;
  diffkin::Workspace ws;
  nlohmann::json description;
  std::vector<diffkin::FrameOnLink> link_frames;  // links 1..chain_size, what jacobians() gives by default
  PyRobot(diffkin::Robot r, nlohmann::json d)
      : robot(std::move(r)), ws(robot), description(std::move(d)), link_frames(robot.link_frames()) {}
  /// The same robot with a workspace of its own.
  PyRobot copy() const { return PyRobot(robot, description); }
};

inline Array matrix_out(const Eigen::MatrixXd& M) {
  Array out = new_array({size_t(M.rows()), size_t(M.cols())});
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(out.data(), M.rows(), M.cols()) =
      M;
  return out;
}

}  // namespace dkpy
