// Python bindings of the diffkin C++ core (module diffkin._core). The public Python API,
// with its documentation, is the package diffkin; conventions: spec/CONVENTIONS.md.
#include "common.hpp"
#include "docstrings.hpp"

#include <algorithm>
#include <cstring>

// fk and jacobian, the hot calls, read q and create their results through numpy's C API:
// a few tens of nanoseconds, where the generic ndarray path costs hundreds.
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

using namespace nb::literals;
using namespace dkpy;

namespace {

nb::object error_type;  // diffkin.DiffkinError, registered by the package at import

std::string shape_of(PyArrayObject* a) { return shape_string(PyArray_DIMS(a), size_t(PyArray_NDIM(a))); }

/// q as a C-contiguous float64 numpy array of shape (dof,) or (N, dof); such arrays pass
/// through, anything else is converted by numpy. Throws Error(q_shape).
nb::object q_array(nb::handle q, int dof) {
  nb::object array;
  PyObject* obj = q.ptr();
  if (PyArray_Check(obj) && PyArray_TYPE(reinterpret_cast<PyArrayObject*>(obj)) == NPY_DOUBLE &&
      PyArray_IS_C_CONTIGUOUS(reinterpret_cast<PyArrayObject*>(obj))) {
    array = nb::borrow(q);
  } else {
    PyObject* converted = PyArray_FROMANY(obj, NPY_DOUBLE, 0, 0, NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED);
    if (!converted) {
      PyErr_Clear();
      raise(diffkin::errc::q_shape, "q: expected an array of joint values, got " +
                                        std::string(nb::str(nb::type_name(q.type())).c_str()));
    }
    array = nb::steal(converted);
  }
  PyArrayObject* a = reinterpret_cast<PyArrayObject*>(array.ptr());
  const int ndim = PyArray_NDIM(a);
  if ((ndim != 1 && ndim != 2) || PyArray_DIM(a, ndim - 1) != dof) {
    raise(diffkin::errc::q_shape, "q: expected shape (" + std::to_string(dof) + ",) or (N, " + std::to_string(dof) +
                                      "), got " + shape_of(a));
  }
  return array;
}

/// A new uninitialised C-ordered float64 numpy array.
nb::object empty(std::initializer_list<npy_intp> shape) {
  PyObject* array = PyArray_SimpleNew(static_cast<int>(shape.size()), const_cast<npy_intp*>(shape.begin()), NPY_DOUBLE);
  if (!array) throw nb::python_error();
  return nb::steal(array);
}

/// The array a result goes to: a new one, or `out` where it is given, after checking that it
/// is a writeable C-contiguous float64 array of that shape that shares no memory with q.
/// Throws Error(wrong_type) or Error(wrong_shape).
nb::object result_array(nb::handle out, std::initializer_list<npy_intp> shape, const nb::object& q) {
  if (out.is_none()) return empty(shape);
  PyObject* obj = out.ptr();
  PyArrayObject* a = reinterpret_cast<PyArrayObject*>(obj);
  if (!PyArray_Check(obj) || PyArray_TYPE(a) != NPY_DOUBLE || !PyArray_IS_C_CONTIGUOUS(a) || !PyArray_ISWRITEABLE(a) ||
      !PyArray_ISALIGNED(a)) {
    const std::string got = PyArray_Check(obj) ? std::string("a ") + (PyArray_ISWRITEABLE(a) ? "" : "read-only ") +
                                                     (PyArray_IS_C_CONTIGUOUS(a) ? "" : "non-contiguous ") +
                                                     nb::str(nb::handle(reinterpret_cast<PyObject*>(PyArray_DESCR(a)))).c_str() + " array"
                                               : std::string(nb::str(nb::type_name(out.type())).c_str());
    raise(diffkin::errc::wrong_type, "out: expected a writeable C-contiguous float64 numpy array, got " + got);
  }
  const int ndim = static_cast<int>(shape.size());
  if (PyArray_NDIM(a) != ndim || !std::equal(shape.begin(), shape.end(), PyArray_DIMS(a))) {
    raise(diffkin::errc::wrong_shape, "out: expected shape " + shape_string(shape.begin(), shape.size()) + ", got " + shape_of(a));
  }
  PyArrayObject* qa = reinterpret_cast<PyArrayObject*>(q.ptr());
  const char *q_begin = PyArray_BYTES(qa), *out_begin = PyArray_BYTES(a);
  if (q_begin < out_begin + PyArray_NBYTES(a) && out_begin < q_begin + PyArray_NBYTES(qa)) {
    raise(diffkin::errc::wrong_type, "out: expected an array apart from q, got one that shares memory with it");
  }
  return nb::borrow(out);
}

double* data_of(const nb::object& array) { return static_cast<double*>(PyArray_DATA(reinterpret_cast<PyArrayObject*>(array.ptr()))); }
npy_intp rows_of(const nb::object& array) { return PyArray_DIM(reinterpret_cast<PyArrayObject*>(array.ptr()), 0); }
bool is_batch(const nb::object& array) { return PyArray_NDIM(reinterpret_cast<PyArrayObject*>(array.ptr())) == 2; }

nb::object fk(PyRobot& self, nb::handle q_in, nb::handle out_in) {
  const int n = self.robot.dof();
  const nb::object q = q_array(q_in, n);
  if (!is_batch(q)) {
    nb::object out = result_array(out_in, {4, 4}, q);
    RowMajor4(data_of(out)) = self.robot.fk(Eigen::Map<const Eigen::VectorXd>(data_of(q), n), self.ws);
    return out;
  }
  const npy_intp N = rows_of(q);
  nb::object out = result_array(out_in, {N, 4, 4}, q);
  double* T = data_of(out);
  const double* Q = data_of(q);
  nb::gil_scoped_release release;
  self.robot.fk_batch(Q, N, T);
  return out;
}

nb::object jacobian(PyRobot& self, nb::handle q_in, const char* frame_name, const char* order_name, nb::handle out_in) {
  const diffkin::Frame frame = frame_of(frame_name);
  const diffkin::Order order = order_of(order_name);
  const int n = self.robot.dof();
  const nb::object q = q_array(q_in, n);
  if (!is_batch(q)) {
    nb::object out = result_array(out_in, {6, n}, q);
    RowMajor6X J(data_of(out), 6, n);
    self.robot.jacobian(Eigen::Map<const Eigen::VectorXd>(data_of(q), n), frame, self.ws, J, order);
    return out;
  }
  const npy_intp N = rows_of(q);
  nb::object out = result_array(out_in, {N, 6, n}, q);
  double* J = data_of(out);
  const double* Q = data_of(q);
  nb::gil_scoped_release release;
  self.robot.jacobian_batch(Q, N, frame, J, nullptr, order);
  return out;
}

nb::object frames(PyRobot& self, nb::handle q_in) {
  const int n = self.robot.dof();
  const nb::object q = q_array(q_in, n);
  const npy_intp N = is_batch(q) ? rows_of(q) : 1;
  const npy_intp count = self.robot.chain_size() + 1;
  nb::object out = is_batch(q) ? empty({N, count, 4, 4}) : empty({count, 4, 4});
  double* T = data_of(out);
  const double* Q = data_of(q);
  for (npy_intp k = 0; k < N; ++k) {
    const auto poses = self.robot.frames(Eigen::Map<const Eigen::VectorXd>(Q + n * k, n), self.ws);
    for (npy_intp i = 0; i < count; ++i) RowMajor4(T + 16 * (count * k + i)) = poses[i];
  }
  return out;
}

}  // namespace

void bind_analysis(nb::module_& m);  // python/src/analysis.cpp

NB_MODULE(_core, m) {
  m.doc() = "Compiled core of diffkin. Use the package diffkin, not this module.";
  if (_import_array() < 0) throw nb::python_error();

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
      .def_static("_from_model", [](nb::handle model, const std::string& source, const std::string& base_dir) {
            return PyRobot(diffkin::from_json(to_json(model, ""), source, base_dir));
          }, "model"_a, "source"_a, "base_dir"_a)
      .def_static("_load", [](const std::string& path, const std::string& base, const std::string& tip) {
            return PyRobot(diffkin::load(path, base, tip));
          }, "path"_a, "base"_a, "tip"_a)
      .def_static("_from_urdf", [](const std::string& text, const std::string& base, const std::string& tip,
                                   const std::string& source) {
            return PyRobot(diffkin::urdf::from_urdf(text, base, tip, source));
          }, "text"_a, "base"_a, "tip"_a, "source"_a)
      .def("_to_model_json", [](const PyRobot& self) { return diffkin::to_json(self.robot).dump(); })
      .def("_to_urdf", [](const PyRobot& self) { return diffkin::to_urdf(self.robot); })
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
      .def_prop_ro("chain_size", [](const PyRobot& self) { return self.robot.chain_size(); },
                   "The number of moving joints in the chain, mimic followers included (>= dof).")
      .def_prop_ro("joint_names", [](const PyRobot& self) {
            std::vector<std::string> names;
            for (int k = 0; k < self.robot.dof(); ++k) names.push_back(self.robot.joint_info()[self.robot.chain_index(k)].name);
            return names;
          }, "The names of the dof independent joints, the entries of q.")
      .def_prop_ro("limits", [](const PyRobot& self) {
            Array out = new_array({size_t(self.robot.dof()), 2});
            for (int k = 0; k < self.robot.dof(); ++k) {
              const diffkin::JointInfo& info = self.robot.joint_info()[self.robot.chain_index(k)];
              out.data()[2 * k] = info.lower;
              out.data()[2 * k + 1] = info.upper;
            }
            return out;
          }, nb::rv_policy::move, "(dof, 2) lower and upper limits of q in rad or m; -inf/inf where unlimited.")
      .def_prop_ro("mimics", [](const PyRobot& self) {
            nb::list out;
            for (const diffkin::JointInfo& info : self.robot.joint_info()) {
              if (!info.mimic) continue;
              nb::dict entry;
              entry["joint"] = info.name;
              entry["leader"] = self.robot.joint_info()[info.mimic->leader].name;
              entry["multiplier"] = info.mimic->multiplier;
              entry["offset"] = info.mimic->offset;
              out.append(entry);
            }
            return out;
          }, "The mimic joints: dicts of joint, leader, multiplier, offset (follower = multiplier * leader + offset).")
      .def("fk", &fk, "q"_a, nb::kw_only(), "out"_a = nb::none(),
           nb::sig("def fk(self, q: numpy.typing.ArrayLike, *, out: numpy.typing.NDArray[numpy.float64] | None = None) "
                   "-> numpy.typing.NDArray[numpy.float64]"),
           doc::fk)
      .def("frames", &frames, "q"_a, doc::frames)
      .def("jacobian", &jacobian, "q"_a, "frame"_a = "space", "order"_a = "wv", nb::kw_only(), "out"_a = nb::none(),
           nb::sig("def jacobian(self, q: numpy.typing.ArrayLike, frame: str = 'space', order: str = 'wv', *, "
                   "out: numpy.typing.NDArray[numpy.float64] | None = None) -> numpy.typing.NDArray[numpy.float64]"),
           doc::jacobian)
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

  m.def("_simd", [] { return std::string(diffkin::simd_level_id(diffkin::simd_level())); });
  m.def("_simd_levels", [] {
    std::vector<std::string> ids;
    for (diffkin::SimdLevel level : diffkin::simd_levels()) ids.push_back(diffkin::simd_level_id(level));
    return ids;
  });
  m.def("_set_simd", [](const std::string& id) { diffkin::set_simd_level(diffkin::simd_level_of(id, "set_simd")); });
  m.def("_threads", [] { return diffkin::threads(); });
  m.def("_set_threads", [](int n) { diffkin::set_threads(n); });

  bind_analysis(m);
}
