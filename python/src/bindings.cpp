// Python bindings of the diffkin C++ core (module diffkin._core). The public Python API,
// with its documentation, is the package diffkin; conventions: spec/CONVENTIONS.md.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <diffkin/diffkin.hpp>
#include "docstrings.hpp"
#include <string>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using Array = nb::ndarray<nb::numpy, double>;
using InArray = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;
using RowMajor6X = Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>;
using RowMajor4 = Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>;

nb::object error_type;  // diffkin.DiffkinError, registered by the package at import

[[noreturn]] void raise(const char* code, const std::string& message) { throw diffkin::Error(code, message); }

/// A new C-ordered float64 numpy array of the given shape, zero-filled.
Array new_array(std::initializer_list<size_t> shape_list) {
  std::vector<size_t> shape(shape_list);
  size_t size = 1;
  for (size_t s : shape) size *= s;
  double* data = new double[size]();
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<double*>(p); });
  return Array(data, shape.size(), shape.data(), owner);
}

std::string shape_string(const InArray& a) {
  std::string s = "(";
  for (size_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// q as a contiguous float64 array: numpy arrays pass through, sequences go through numpy.
InArray as_q(nb::handle q, int dof) {
  InArray array;
  if (!nb::try_cast(q, array, false)) {
    nb::object converted;
    try {
      converted = nb::module_::import_("numpy").attr("ascontiguousarray")(q, "dtype"_a = "float64");
    } catch (nb::python_error& e) {
      raise(diffkin::errc::q_shape, "q: expected an array of joint values, got " +
                                        std::string(nb::str(nb::type_name(q.type())).c_str()));
    }
    array = nb::cast<InArray>(converted);
  }
  const bool ok = (array.ndim() == 1 || array.ndim() == 2) && array.shape(array.ndim() - 1) == size_t(dof);
  if (!ok) {
    raise(diffkin::errc::q_shape, "q: expected shape (" + std::to_string(dof) + ",) or (N, " +
                                      std::to_string(dof) + "), got " + shape_string(array));
  }
  return array;
}

diffkin::Frame frame_of(const std::string& name) {
  if (name == "space") return diffkin::Frame::Space;
  if (name == "body") return diffkin::Frame::Body;
  if (name == "hybrid") return diffkin::Frame::Hybrid;
  raise(diffkin::errc::unknown_frame, "frame: expected \"space\", \"body\" or \"hybrid\", got \"" + name + "\"");
}

diffkin::Order order_of(const std::string& name) {
  if (name == "wv") return diffkin::Order::WV;
  if (name == "vw") return diffkin::Order::VW;
  raise(diffkin::errc::unknown_order, "order: expected \"wv\" or \"vw\", got \"" + name + "\"");
}

diffkin::PoeForm form_of(const std::string& name) {
  if (name == "space") return diffkin::PoeForm::Space;
  if (name == "body") return diffkin::PoeForm::Body;
  raise(diffkin::errc::unknown_form, "form: expected \"space\" or \"body\", got \"" + name + "\"");
}

/// A Python object (dict, list, tuple, numpy array, number, string, bool, None) as JSON.
nlohmann::json to_json(nb::handle obj, const std::string& path) {
  if (obj.is_none()) return nullptr;
  if (nb::isinstance<nb::bool_>(obj)) return nb::cast<bool>(obj);
  if (nb::isinstance<nb::int_>(obj)) return nb::cast<double>(obj);
  if (nb::isinstance<nb::float_>(obj)) return nb::cast<double>(obj);
  if (nb::isinstance<nb::str>(obj)) return nb::cast<std::string>(obj);
  if (nb::isinstance<nb::dict>(obj)) {
    nlohmann::json out = nlohmann::json::object();
    for (auto [key, value] : nb::borrow<nb::dict>(obj)) {
      const std::string k = nb::cast<std::string>(nb::str(key));
      out[k] = to_json(value, path.empty() ? k : path + "." + k);
    }
    return out;
  }
  if (nb::hasattr(obj, "tolist")) return to_json(obj.attr("tolist")(), path);  // numpy arrays and scalars
  if (nb::isinstance<nb::list>(obj) || nb::isinstance<nb::tuple>(obj)) {
    nlohmann::json out = nlohmann::json::array();
    size_t i = 0;
    for (nb::handle item : obj) out.push_back(to_json(item, path + "[" + std::to_string(i++) + "]"));
    return out;
  }
  raise(diffkin::errc::wrong_type,
        path + ": cannot be read as JSON: " + std::string(nb::str(nb::type_name(obj.type())).c_str()));
}

/// The model object of a DH robot given from Python (rows may be 4-number arrays).
nlohmann::json dh_model(nb::handle joints, const std::string& convention, nb::handle base, nb::handle tool,
                        const std::string& angle_unit, const std::string& name) {
  nlohmann::json rows = to_json(joints, "dh.joints");
  if (rows.is_array()) {
    for (auto& row : rows) {
      if (row.is_array() && row.size() == 4) {
        row = {{"type", "revolute"}, {"a", row[0]}, {"alpha", row[1]}, {"d", row[2]}, {"theta", row[3]}};
      }
    }
  }
  nlohmann::json model = {{"dh", {{"convention", convention}, {"joints", rows}}}, {"angle_unit", angle_unit}};
  if (!name.empty()) model["name"] = name;
  if (!base.is_none()) model["base"] = to_json(base, "base");
  if (!tool.is_none()) model["tool"] = to_json(tool, "tool");
  return model;
}

nlohmann::json poe_model(nb::handle screws, nb::handle M, const std::string& form, nb::handle base,
                         nb::handle tool, const std::string& name) {
  nlohmann::json model = {{"poe", {{"form", form}, {"screws", to_json(screws, "poe.screws")}, {"M", to_json(M, "poe.M")}}}};
  if (!name.empty()) model["name"] = name;
  if (!base.is_none()) model["base"] = to_json(base, "base");
  if (!tool.is_none()) model["tool"] = to_json(tool, "tool");
  return model;
}

Eigen::Matrix4d matrix4_of(const InArray& a, const char* what) {
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
    raise(diffkin::errc::wrong_shape, std::string(what) + ": expected shape (4, 4), got " + shape_string(a));
  }
  return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(a.data());
}

/// The Python-side robot: the immutable model and a workspace for single evaluations
/// (used under the GIL); batches make their own.
struct PyRobot {
  diffkin::Robot robot;
  diffkin::Workspace ws;
  explicit PyRobot(diffkin::Robot r) : robot(std::move(r)), ws(robot) {}
};

Array fk(PyRobot& self, nb::handle q_in) {
  const InArray q = as_q(q_in, self.robot.dof());
  const int n = self.robot.dof();
  if (q.ndim() == 1) {
    Array out = new_array({4, 4});
    RowMajor4(out.data()) = self.robot.fk(Eigen::Map<const Eigen::VectorXd>(q.data(), n), self.ws);
    return out;
  }
  const size_t N = q.shape(0);
  Array out = new_array({N, 4, 4});
  nb::gil_scoped_release release;
  diffkin::Workspace ws(self.robot);
  for (size_t k = 0; k < N; ++k) {
    RowMajor4(out.data() + 16 * k) = self.robot.fk(Eigen::Map<const Eigen::VectorXd>(q.data() + n * k, n), ws);
  }
  return out;
}

Array jacobian(PyRobot& self, nb::handle q_in, const std::string& frame_name, const std::string& order_name) {
  const diffkin::Frame frame = frame_of(frame_name);
  const diffkin::Order order = order_of(order_name);
  const InArray q = as_q(q_in, self.robot.dof());
  const int n = self.robot.dof();
  if (q.ndim() == 1) {
    Array out = new_array({6, size_t(n)});
    RowMajor6X J(out.data(), 6, n);
    self.robot.jacobian(Eigen::Map<const Eigen::VectorXd>(q.data(), n), frame, self.ws, J, order);
    return out;
  }
  const size_t N = q.shape(0);
  Array out = new_array({N, 6, size_t(n)});
  nb::gil_scoped_release release;
  diffkin::Workspace ws(self.robot);
  for (size_t k = 0; k < N; ++k) {
    RowMajor6X J(out.data() + 6 * n * k, 6, n);
    self.robot.jacobian(Eigen::Map<const Eigen::VectorXd>(q.data() + n * k, n), frame, ws, J, order);
  }
  return out;
}

Array frames(PyRobot& self, nb::handle q_in) {
  const InArray q = as_q(q_in, self.robot.dof());
  const int n = self.robot.dof();
  const size_t N = q.ndim() == 1 ? 1 : q.shape(0);
  Array out = q.ndim() == 1 ? new_array({size_t(n + 1), 4, 4}) : new_array({N, size_t(n + 1), 4, 4});
  diffkin::Workspace ws(self.robot);
  for (size_t k = 0; k < N; ++k) {
    const auto poses = self.robot.frames(Eigen::Map<const Eigen::VectorXd>(q.data() + n * k, n), ws);
    for (int i = 0; i <= n; ++i) RowMajor4(out.data() + 16 * ((n + 1) * k + i)) = poses[i];
  }
  return out;
}

Array matrix_out(const Eigen::MatrixXd& M) {
  Array out = new_array({size_t(M.rows()), size_t(M.cols())});
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(out.data(), M.rows(), M.cols()) = M;
  return out;
}

}  // namespace

NB_MODULE(_core, m) {
  m.doc() = "Compiled core of diffkin. Use the package diffkin, not this module.";

  m.def("_register_error_type", [](nb::object type) { error_type = type; });
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const diffkin::Error& e) {
      if (!error_type.is_valid()) throw;
      nb::object exc = error_type(e.code(), e.what());
      PyErr_SetObject(error_type.ptr(), exc.ptr());
    }
  });

  nb::class_<PyRobot>(m, "Robot", doc::robot)
      .def_static("from_dh", [](nb::handle joints, const std::string& convention, nb::handle base, nb::handle tool,
                                const std::string& angle_unit, const std::string& name) {
            return PyRobot(diffkin::from_json(dh_model(joints, convention, base, tool, angle_unit, name), "Robot.from_dh"));
          }, "joints"_a, "convention"_a = "standard", "base"_a = nb::none(), "tool"_a = nb::none(),
          "angle_unit"_a = "rad", "name"_a = "", doc::from_dh)
      .def_static("from_poe", [](nb::handle screws, nb::handle M, const std::string& form, nb::handle base,
                                 nb::handle tool, const std::string& name) {
            return PyRobot(diffkin::from_json(poe_model(screws, M, form, base, tool, name), "Robot.from_poe"));
          }, "screws"_a, "M"_a, "form"_a = "space", "base"_a = nb::none(), "tool"_a = nb::none(), "name"_a = "",
          doc::from_poe)
      .def_static("_from_model", [](nb::handle model, const std::string& source) {
            return PyRobot(diffkin::from_json(to_json(model, ""), source));
          }, "model"_a, "source"_a)
      .def_static("_load_json", [](const std::string& text, const std::string& source) {
            return PyRobot(diffkin::load_json(text, source));
          }, "text"_a, "source"_a)
      .def_static("_load", [](const std::string& path) { return PyRobot(diffkin::load(path)); }, "path"_a)
      .def_prop_ro("dof", [](const PyRobot& self) { return self.robot.dof(); }, "The number of joints n.")
      .def_prop_ro("name", [](const PyRobot& self) { return self.robot.name(); }, "The robot's name.")
      .def_prop_ro("base", [](const PyRobot& self) { return matrix_out(self.robot.base()); }, nb::rv_policy::move,
                    "The base transform T_w_base, (4, 4).")
      .def_prop_ro("tool", [](const PyRobot& self) { return matrix_out(self.robot.tool()); }, nb::rv_policy::move,
                    "The tool transform applied after the chain, (4, 4).")
      .def_prop_ro("joint_types", [](const PyRobot& self) {
            std::vector<std::string> types;
            for (int i = 0; i < self.robot.dof(); ++i) types.push_back(diffkin::to_string(self.robot.joint_type(i)));
            return types;
          }, "Each joint's type: \"revolute\", \"prismatic\" or \"screw\".")
      .def_prop_ro("pitches", [](const PyRobot& self) {
            std::vector<double> pitches;
            for (int i = 0; i < self.robot.dof(); ++i) pitches.push_back(self.robot.pitch(i));
            return pitches;
          }, "Each joint's pitch in m/rad (0 unless a screw joint).")
      .def("fk", &fk, "q"_a, doc::fk)
      .def("frames", &frames, "q"_a, doc::frames)
      .def("jacobian", &jacobian, "q"_a, "frame"_a = "space", "order"_a = "wv", doc::jacobian)
      .def("screws", [](const PyRobot& self, const std::string& form) {
            return matrix_out(self.robot.screws(form_of(form)));
          }, "form"_a = "space", doc::screws)
      .def("home", [](const PyRobot& self) { return matrix_out(self.robot.home()); }, doc::home)
      .def("to_poe", [](const PyRobot& self, const std::string& form) {
            return PyRobot(self.robot.to_poe(form_of(form)));
          }, "form"_a = "space", doc::to_poe)
      .def("__repr__", [](const PyRobot& self) {
            std::string types;
            for (int i = 0; i < self.robot.dof(); ++i) types += diffkin::to_string(self.robot.joint_type(i))[0];
            return "Robot(name=\"" + self.robot.name() + "\", dof=" + std::to_string(self.robot.dof()) + ", joints=" + types + ")";
          });

  m.def("so3_hat", [](const InArray& w) {
    return matrix_out(diffkin::so3::hat(Eigen::Map<const Eigen::Vector3d>(w.data())));
  });
  m.def("so3_vee", [](const InArray& W) {
    return matrix_out(diffkin::so3::vee(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(W.data())));
  });
  m.def("so3_exp", [](const InArray& w) {
    return matrix_out(diffkin::so3::exp(Eigen::Map<const Eigen::Vector3d>(w.data())));
  });
  m.def("so3_log", [](const InArray& R_in) {
    const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R_in.data());
    diffkin::so3::check_rotation(R, "R");
    return matrix_out(diffkin::so3::log(R));
  });
  m.def("se3_hat", [](const InArray& V) {
    return matrix_out(diffkin::se3::hat(Eigen::Map<const diffkin::Vector6d>(V.data())));
  });
  m.def("se3_vee", [](const InArray& X) { return matrix_out(diffkin::se3::vee(matrix4_of(X, "X"))); });
  m.def("se3_exp", [](const InArray& V) {
    return matrix_out(diffkin::se3::exp(Eigen::Map<const diffkin::Vector6d>(V.data())));
  });
  m.def("se3_log", [](const InArray& T_in) {
    const Eigen::Matrix4d T = matrix4_of(T_in, "T");
    diffkin::se3::check_rigid(T, "T");
    return matrix_out(diffkin::se3::log(T));
  });
  m.def("se3_adjoint", [](const InArray& T_in) {
    const Eigen::Matrix4d T = matrix4_of(T_in, "T");
    diffkin::se3::check_rigid(T, "T");
    return matrix_out(diffkin::se3::adjoint(T));
  });
  m.def("se3_inverse", [](const InArray& T_in) {
    const Eigen::Matrix4d T = matrix4_of(T_in, "T");
    diffkin::se3::check_rigid(T, "T");
    return matrix_out(diffkin::se3::inverse(T));
  });
}
