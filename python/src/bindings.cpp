// Python bindings of the diffkin C++ core (module diffkin._core). The public Python API,
// with its documentation, is the package diffkin; conventions: spec/CONVENTIONS.md.
#include "common.hpp"
#include "description.hpp"
#include "docstrings.hpp"

#include <algorithm>
#include <cstring>
#include <nanobind/stl/string_view.h>
#include <nanobind/stl/tuple.h>

// fk and jacobian, the hot calls, read q and create their results through numpy's C API:
// a few tens of nanoseconds, where the generic ndarray path costs hundreds.
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

using namespace nb::literals;
using namespace dkpy;

namespace {

nb::object error_type;  // diffkin.DiffkinError, registered by the package at import

/// A Python object's type name, for messages.
std::string type_name_of(nb::handle obj) { return nb::str(nb::type_name(obj.type())).c_str(); }

std::string shape_of(PyArrayObject* a) { return shape_string(PyArray_DIMS(a), size_t(PyArray_NDIM(a))); }

/// Whether a list or tuple of joint values (or of rows of them) holds an element that numpy
/// would quietly turn into a number: a bool, a string or bytes.
bool holds_non_number(PyObject* obj, int depth) {
  if (PyBool_Check(obj) || PyUnicode_Check(obj) || PyBytes_Check(obj)) return true;
  if (depth == 0 || !(PyList_Check(obj) || PyTuple_Check(obj))) return false;
  const Py_ssize_t size = PySequence_Fast_GET_SIZE(obj);
  PyObject** items = PySequence_Fast_ITEMS(obj);
  for (Py_ssize_t i = 0; i < size; ++i) {
    if (holds_non_number(items[i], depth - 1)) return true;
  }
  return false;
}

/// q as a C-contiguous float64 numpy array of shape (dof,) or (N, dof). Native float64 arrays
/// pass through; integer and other float arrays (byte-swapped ones included), lists and
/// tuples of numbers are converted. Booleans, strings, complex numbers, objects and masked
/// entries are refused, not converted. Throws Error(wrong_type, q_shape).
nb::object q_array(nb::handle q, int dof) {
  nb::object array;
  PyObject* obj = q.ptr();
  if (PyArray_CheckExact(obj) && PyArray_TYPE(reinterpret_cast<PyArrayObject*>(obj)) == NPY_DOUBLE &&
      PyArray_IS_C_CONTIGUOUS(reinterpret_cast<PyArrayObject*>(obj)) &&
      PyArray_ISNOTSWAPPED(reinterpret_cast<PyArrayObject*>(obj)) &&
      PyArray_ISALIGNED(reinterpret_cast<PyArrayObject*>(obj))) {
    array = nb::borrow(q);
  } else {
    const std::string got = type_name_of(q);
    if (PyArray_Check(obj) && nb::hasattr(q, "mask")) {
      const nb::object masked = nb::module_::import_("numpy.ma").attr("is_masked")(q);
      if (nb::cast<bool>(masked))
        raise(diffkin::errc::wrong_type, "q: expected joint values, got a masked array with masked entries");
    }
    if (holds_non_number(obj, 2))
      raise(diffkin::errc::wrong_type, "q: expected numbers, got a " + got + " holding a bool or a string");
    PyObject* natural = PyArray_FromAny(obj, nullptr, 0, 0, 0, nullptr);
    if (!natural) {
      if (!PyErr_ExceptionMatches(PyExc_TypeError) && !PyErr_ExceptionMatches(PyExc_ValueError)) {
        throw nb::python_error();  // KeyboardInterrupt, MemoryError, ...: not the caller's q
      }
      PyErr_Clear();
      raise(diffkin::errc::q_shape, "q: expected an array of joint values, got " + got);
    }
    const nb::object natural_array = nb::steal(natural);
    const int type = PyArray_TYPE(reinterpret_cast<PyArrayObject*>(natural));
    if (!PyTypeNum_ISINTEGER(type) && !PyTypeNum_ISFLOAT(type)) {
      const std::string dtype =
          nb::str(nb::handle(reinterpret_cast<PyObject*>(PyArray_DESCR(reinterpret_cast<PyArrayObject*>(natural)))))
              .c_str();
      raise(diffkin::errc::wrong_type, "q: expected an array of real numbers, got " + got + " of dtype " + dtype);
    }
    PyObject* converted = PyArray_FromAny(
        natural, PyArray_DescrFromType(NPY_DOUBLE), 0, 0,
        NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED | NPY_ARRAY_NOTSWAPPED | NPY_ARRAY_ENSUREARRAY, nullptr);
    if (!converted) throw nb::python_error();
    array = nb::steal(converted);
  }
  PyArrayObject* a = reinterpret_cast<PyArrayObject*>(array.ptr());
  const int ndim = PyArray_NDIM(a);
  if ((ndim != 1 && ndim != 2) || PyArray_DIM(a, ndim - 1) != dof) {
    raise(diffkin::errc::q_shape,
          "q: expected shape (" + std::to_string(dof) + ",) or (N, " + std::to_string(dof) + "), got " + shape_of(a));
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
      !PyArray_ISALIGNED(a) || !PyArray_ISNOTSWAPPED(a)) {
    const std::string got =
        PyArray_Check(obj) ? std::string("a ") + (PyArray_ISWRITEABLE(a) ? "" : "read-only ") +
                                 (PyArray_IS_C_CONTIGUOUS(a) ? "" : "non-contiguous ") +
                                 nb::str(nb::handle(reinterpret_cast<PyObject*>(PyArray_DESCR(a)))).c_str() + " array"
                           : std::string(nb::str(nb::type_name(out.type())).c_str());
    raise(diffkin::errc::wrong_type, "out: expected a writeable C-contiguous float64 numpy array, got " + got);
  }
  const int ndim = static_cast<int>(shape.size());
  if (PyArray_NDIM(a) != ndim || !std::equal(shape.begin(), shape.end(), PyArray_DIMS(a))) {
    raise(diffkin::errc::wrong_shape,
          "out: expected shape " + shape_string(shape.begin(), shape.size()) + ", got " + shape_of(a));
  }
  PyArrayObject* qa = reinterpret_cast<PyArrayObject*>(q.ptr());
  const char *q_begin = PyArray_BYTES(qa), *out_begin = PyArray_BYTES(a);
  if (q_begin < out_begin + PyArray_NBYTES(a) && out_begin < q_begin + PyArray_NBYTES(qa)) {
    raise(diffkin::errc::wrong_type, "out: expected an array apart from q, got one that shares memory with it");
  }
  return nb::borrow(out);
}

double* data_of(const nb::object& array) {
  return static_cast<double*>(PyArray_DATA(reinterpret_cast<PyArrayObject*>(array.ptr())));
}
npy_intp rows_of(const nb::object& array) { return PyArray_DIM(reinterpret_cast<PyArrayObject*>(array.ptr()), 0); }
bool is_batch(const nb::object& array) { return PyArray_NDIM(reinterpret_cast<PyArrayObject*>(array.ptr())) == 2; }

/// A robot read from a model object, with its description (description.hpp).
PyRobot robot_of_model(const nlohmann::json& model, const std::string& source, const std::string& base_dir) {
  diffkin::Robot robot = diffkin::from_json(model, source, base_dir);
  return PyRobot(std::move(robot), model_description(model, source, base_dir));
}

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

/// T_link_frame from an offset: None (the frame itself), a point (3,) or a rigid transform (4, 4).
/// Throws Error(wrong_type, wrong_shape, non_finite).
Eigen::Isometry3d offset_of(nb::handle offset, const std::string& what) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (offset.is_none()) return X;
  PyObject* converted = PyArray_FROMANY(offset.ptr(), NPY_DOUBLE, 0, 0, NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED);
  if (!converted) {
    PyErr_Clear();
    raise(diffkin::errc::wrong_type,
          what + ": expected a point (3,) or a transform (4, 4), got " + type_name_of(offset));
  }
  const nb::object array = nb::steal(converted);
  PyArrayObject* a = reinterpret_cast<PyArrayObject*>(converted);
  const double* x = static_cast<const double*>(PyArray_DATA(a));
  if (PyArray_NDIM(a) == 1 && PyArray_DIM(a, 0) == 3) {
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(x[k]))
        raise(diffkin::errc::non_finite, what + ": expected 3 finite numbers, got a NaN or an infinity");
    }
    X.translation() = Eigen::Map<const Eigen::Vector3d>(x);
  } else if (PyArray_NDIM(a) == 2 && PyArray_DIM(a, 0) == 4 && PyArray_DIM(a, 1) == 4) {
    X = Eigen::Isometry3d(Eigen::Matrix4d(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(x)));
    diffkin::se3::check_rigid(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(x), what);
  } else {
    raise(diffkin::errc::wrong_shape, what + ": expected a point (3,) or a transform (4, 4), got shape " + shape_of(a));
  }
  return X;
}

/// A frame on a link from a link name or index (link_names) and an offset.
diffkin::FrameOnLink frame_on_link(const PyRobot& self, nb::handle link, nb::handle offset, const std::string& what) {
  const Eigen::Isometry3d X = offset_of(offset, what + " offset");
  if (nb::isinstance<nb::str>(link)) return self.robot.frame(nb::cast<std::string>(link), X);
  if (PyLong_Check(link.ptr()) && !PyBool_Check(link.ptr())) {
    const long long index = PyLong_AsLongLong(link.ptr());
    if (PyErr_Occurred()) {
      PyErr_Clear();
      raise(diffkin::errc::out_of_range,
            what + ": expected a link index in 0.." + std::to_string(self.robot.chain_size()));
    }
    if (index < 0 || index > self.robot.chain_size()) {
      raise(diffkin::errc::out_of_range, what + ": expected a link index in 0.." +
                                             std::to_string(self.robot.chain_size()) + ", got " +
                                             std::to_string(index));
    }
    return self.robot.frame(static_cast<int>(index), X);
  }
  raise(diffkin::errc::wrong_type, what + ": expected a link name (str) or index (int), got " + type_name_of(link));
}

/// The frames of jacobians(): every link (links None), or the named ones with their offsets.
std::vector<diffkin::FrameOnLink> frames_of(const PyRobot& self, nb::handle links, nb::handle offsets) {
  if (links.is_none()) {
    if (!offsets.is_none()) raise(diffkin::errc::wrong_type, "offsets: given without links");
    return self.link_frames;
  }
  if (nb::isinstance<nb::str>(links) || !PySequence_Check(links.ptr())) {
    raise(diffkin::errc::wrong_type, "links: expected a list of link names or indices, got " + type_name_of(links));
  }
  const nb::sequence names = nb::borrow<nb::sequence>(links);
  const std::size_t count = nb::len(names);
  if (!offsets.is_none() &&
      (nb::isinstance<nb::str>(offsets) || !PySequence_Check(offsets.ptr()) || nb::len(offsets) != count)) {
    raise(diffkin::errc::wrong_shape,
          "offsets: expected one offset (None, a point or a transform) per link, " + std::to_string(count) + " in all");
  }
  std::vector<diffkin::FrameOnLink> frames;
  frames.reserve(count);
  for (std::size_t f = 0; f < count; ++f) {
    const nb::object offset = offsets.is_none() ? nb::none() : nb::object(offsets[f]);
    frames.push_back(frame_on_link(self, names[f], offset, "links[" + std::to_string(f) + "]"));
  }
  return frames;
}

nb::object jacobian(PyRobot& self, nb::handle q_in, std::string_view frame_name, std::string_view order_name,
                    nb::handle link, nb::handle offset, nb::handle out_in) {
  const diffkin::Frame frame = frame_of(frame_name);
  const diffkin::Order order = order_of(order_name);
  const int n = self.robot.dof();
  const nb::object q = q_array(q_in, n);
  if (!link.is_none() || !offset.is_none()) {  // a frame on a link: the link walk
    if (link.is_none()) raise(diffkin::errc::wrong_type, "offset: given without link");
    const std::vector<diffkin::FrameOnLink> frames{frame_on_link(self, link, offset, "link")};
    if (!is_batch(q)) {
      nb::object out = result_array(out_in, {6, n}, q);
      self.robot.jacobians(Eigen::Map<const Eigen::VectorXd>(data_of(q), n), frame, self.ws, frames, data_of(out),
                           nullptr, order);
      return out;
    }
    const npy_intp N = rows_of(q);
    nb::object out = result_array(out_in, {N, 6, n}, q);
    double* J = data_of(out);
    const double* Q = data_of(q);
    nb::gil_scoped_release release;
    self.robot.jacobians_batch(Q, N, frame, frames, J, nullptr, order);
    return out;
  }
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

nb::object jacobians(PyRobot& self, nb::handle q_in, std::string_view frame_name, std::string_view order_name,
                     nb::handle links, nb::handle offsets, bool poses, nb::handle out_in) {
  const diffkin::Frame frame = frame_of(frame_name);
  const diffkin::Order order = order_of(order_name);
  const int n = self.robot.dof();
  const nb::object q = q_array(q_in, n);
  const std::vector<diffkin::FrameOnLink> frames = frames_of(self, links, offsets);
  const npy_intp count = static_cast<npy_intp>(frames.size());
  nb::object J_out = nb::none(), T_out = nb::none();
  if (poses && !out_in.is_none()) {
    if (!PyTuple_Check(out_in.ptr()) || nb::len(out_in) != 2) {
      raise(diffkin::errc::wrong_type,
            "out: with poses=True, expected a tuple (T, J) of arrays, got " + type_name_of(out_in));
    }
  }
  const nb::handle J_given = poses && !out_in.is_none() ? nb::handle(nb::tuple(nb::borrow(out_in))[1]) : out_in;
  const nb::handle T_given =
      poses && !out_in.is_none() ? nb::handle(nb::tuple(nb::borrow(out_in))[0]) : nb::handle(Py_None);
  if (!is_batch(q)) {
    J_out = result_array(J_given, {count, 6, n}, q);
    if (poses) T_out = result_array(T_given, {count, 4, 4}, q);
    self.robot.jacobians(Eigen::Map<const Eigen::VectorXd>(data_of(q), n), frame, self.ws, frames, data_of(J_out),
                         poses ? data_of(T_out) : nullptr, order);
  } else {
    const npy_intp N = rows_of(q);
    J_out = result_array(J_given, {N, count, 6, n}, q);
    if (poses) T_out = result_array(T_given, {N, count, 4, 4}, q);
    double* J = data_of(J_out);
    double* T = poses ? data_of(T_out) : nullptr;
    const double* Q = data_of(q);
    nb::gil_scoped_release release;
    self.robot.jacobians_batch(Q, N, frame, frames, J, T, order);
  }
  if (poses) return nb::make_tuple(T_out, J_out);
  return J_out;
}

nb::object fk_jacobian(PyRobot& self, nb::handle q_in, std::string_view frame_name, std::string_view order_name,
                       nb::handle link, nb::handle offset, nb::handle out_in) {
  const diffkin::Frame frame = frame_of(frame_name);
  const diffkin::Order order = order_of(order_name);
  const int n = self.robot.dof();
  const nb::object q = q_array(q_in, n);
  if (!out_in.is_none() && (!PyTuple_Check(out_in.ptr()) || nb::len(out_in) != 2)) {
    raise(diffkin::errc::wrong_type, "out: expected a tuple (T, J) of arrays, got " + type_name_of(out_in));
  }
  const nb::handle T_given = out_in.is_none() ? nb::handle(Py_None) : nb::handle(PyTuple_GET_ITEM(out_in.ptr(), 0));
  const nb::handle J_given = out_in.is_none() ? nb::handle(Py_None) : nb::handle(PyTuple_GET_ITEM(out_in.ptr(), 1));
  const bool batch = is_batch(q);
  const npy_intp N = batch ? rows_of(q) : 1;
  nb::object T_out = batch ? result_array(T_given, {N, 4, 4}, q) : result_array(T_given, {4, 4}, q);
  nb::object J_out = batch ? result_array(J_given, {N, 6, n}, q) : result_array(J_given, {6, n}, q);
  if (!link.is_none() || !offset.is_none()) {  // a frame on a link: the link walk
    if (link.is_none()) raise(diffkin::errc::wrong_type, "offset: given without link");
    const std::vector<diffkin::FrameOnLink> frames{frame_on_link(self, link, offset, "link")};
    if (!batch) {
      self.robot.jacobians(Eigen::Map<const Eigen::VectorXd>(data_of(q), n), frame, self.ws, frames, data_of(J_out),
                           data_of(T_out), order);
    } else {
      double *J = data_of(J_out), *T = data_of(T_out);
      const double* Q = data_of(q);
      nb::gil_scoped_release release;
      self.robot.jacobians_batch(Q, N, frame, frames, J, T, order);
    }
  } else if (!batch) {
    RowMajor6X J(data_of(J_out), 6, n);
    RowMajor4(data_of(T_out)) =
        self.robot.fk_jacobian(Eigen::Map<const Eigen::VectorXd>(data_of(q), n), frame, self.ws, J, order);
  } else {
    double *J = data_of(J_out), *T = data_of(T_out);
    const double* Q = data_of(q);
    nb::gil_scoped_release release;
    self.robot.jacobian_batch(Q, N, frame, J, T, order);
  }
  return nb::make_tuple(T_out, J_out);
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

// The joint variables' names, types and pitches (spec/CONVENTIONS.md §6.5), one entry per
// element of q: the variable_* properties and their joint_* aliases.
std::vector<std::string> variable_names(const PyRobot& self) {
  std::vector<std::string> names;
  for (int k = 0; k < self.robot.dof(); ++k) names.push_back(self.robot.variable_name(k));
  return names;
}

std::vector<std::string> variable_types(const PyRobot& self) {
  std::vector<std::string> types;
  for (int k = 0; k < self.robot.dof(); ++k) types.push_back(diffkin::to_string(self.robot.variable_type(k)));
  return types;
}

std::vector<double> variable_pitches(const PyRobot& self) {
  std::vector<double> pitches;
  for (int k = 0; k < self.robot.dof(); ++k) pitches.push_back(self.robot.variable_pitch(k));
  return pitches;
}

}  // namespace

void bind_analysis(nb::module_& m);  // python/src/analysis.cpp
void bind_ik(nb::module_& m);        // python/src/ik.cpp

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

  nb::class_<diffkin::FrameOnLink>(m, "_FrameOnLink", "A frame fixed on a link of one robot (Robot._frame_on_link).")
      .def_prop_ro("link", &diffkin::FrameOnLink::link)
      .def_prop_ro("T_link_frame", [](const diffkin::FrameOnLink& f) { return matrix_out(f.T_link_frame().matrix()); });

  nb::class_<PyRobot>(m, "Robot", doc::robot)
      .def_static(
          "from_dh",
          [](nb::handle joints, const std::string& convention, nb::handle base, nb::handle tool,
             const std::string& angle_unit, const std::string& name, nb::handle off_chain) {
            return robot_of_model(dh_model(joints, convention, base, tool, angle_unit, name, off_chain),
                                  "Robot.from_dh", "");
          },
          "joints"_a, "convention"_a = "standard", "base"_a = nb::none(), "tool"_a = nb::none(), "angle_unit"_a = "rad",
          "name"_a = "", nb::kw_only(), "off_chain"_a = nb::none(),
          nb::sig("def from_dh(joints: typing.Any, convention: typing.Literal['standard', 'modified'] = 'standard', "
                  "base: numpy.typing.ArrayLike | None = None, tool: numpy.typing.ArrayLike | None = None, "
                  "angle_unit: typing.Literal['rad', 'deg'] = 'rad', name: str = '', *, "
                  "off_chain: typing.Sequence[typing.Mapping[str, typing.Any]] | None = None) -> Robot"),
          doc::from_dh)
      .def_static(
          "from_poe",
          [](nb::handle screws, nb::handle M, const std::string& form, nb::handle base, nb::handle tool,
             const std::string& name, nb::handle joints, nb::handle off_chain) {
            return robot_of_model(poe_model(screws, M, form, base, tool, name, joints, off_chain), "Robot.from_poe",
                                  "");
          },
          "screws"_a, "M"_a, "form"_a = "space", "base"_a = nb::none(), "tool"_a = nb::none(), "name"_a = "",
          nb::kw_only(), "joints"_a = nb::none(), "off_chain"_a = nb::none(),
          nb::sig("def from_poe(screws: numpy.typing.ArrayLike, M: numpy.typing.ArrayLike, "
                  "form: typing.Literal['space', 'body'] = 'space', base: numpy.typing.ArrayLike | None = None, "
                  "tool: numpy.typing.ArrayLike | None = None, name: str = '', *, "
                  "joints: typing.Sequence[typing.Mapping[str, typing.Any]] | None = None, "
                  "off_chain: typing.Sequence[typing.Mapping[str, typing.Any]] | None = None) -> Robot"),
          doc::from_poe)
      .def_static(
          "_from_model",
          [](nb::handle model, const std::string& source, const std::string& base_dir) {
            return robot_of_model(to_json(model, ""), source, base_dir);
          },
          "model"_a, "source"_a, "base_dir"_a)
      .def_static(
          "_from_urdf",
          [](const std::string& text, const std::string& base, const std::string& tip, const std::string& source) {
            return PyRobot(diffkin::urdf::from_urdf(text, base, tip, source),
                           urdf_description(text, base, tip, source));
          },
          "text"_a, "base"_a, "tip"_a, "source"_a)
      .def(
          "__getstate__",
          [](const PyRobot& self) { return nb::make_tuple(kDescriptionFormat, self.description.dump()); },
          nb::sig("def __getstate__(self) -> tuple[str, str]"), doc::getstate)
      .def(
          "__setstate__",
          [](PyRobot& self, const std::tuple<std::string, std::string>& state) {
            if (std::get<0>(state) != kDescriptionFormat) {
              raise(diffkin::errc::wrong_type, "Robot.__setstate__: expected the state of a \"" +
                                                   std::string(kDescriptionFormat) + "\" robot, got \"" +
                                                   std::get<0>(state) + "\"");
            }
            nlohmann::json description = diffkin::io_detail::parse(std::get<1>(state), "Robot.__setstate__");
            diffkin::Robot robot = robot_from_description(description);
            new (&self) PyRobot(std::move(robot), std::move(description));
          },
          nb::sig("def __setstate__(self, state: tuple[str, str]) -> None"))
      .def(
          "__copy__", [](const PyRobot& self) { return self.copy(); }, nb::sig("def __copy__(self) -> Robot"))
      .def(
          "__deepcopy__", [](const PyRobot& self, nb::handle) { return self.copy(); }, "memo"_a,
          nb::sig("def __deepcopy__(self, memo: dict[int, typing.Any]) -> Robot"))
      .def(
          "__eq__",
          [](const PyRobot& self, nb::handle other) -> nb::object {
            if (!nb::isinstance<PyRobot>(other)) return nb::borrow(Py_NotImplemented);
            return nb::bool_(robot_equal(self.robot, nb::cast<const PyRobot&>(other).robot));
          },
          "other"_a, nb::sig("def __eq__(self, other: object) -> bool"), doc::eq)
      .def("__hash__", [](const PyRobot& self) { return robot_hash(self.robot); })
      .def("_to_model_json", [](const PyRobot& self) { return diffkin::to_json(self.robot).dump(); })
      .def("_to_urdf", [](const PyRobot& self) { return diffkin::to_urdf(self.robot); })
      .def_prop_ro(
          "dof", [](const PyRobot& self) { return self.robot.dof(); },
          "The number of joint variables n: the entries of q and the columns of every Jacobian.")
      .def_prop_ro(
          "name", [](const PyRobot& self) { return self.robot.name(); }, "The robot's name.")
      .def_prop_ro(
          "base", [](const PyRobot& self) { return matrix_out(self.robot.base()); }, nb::rv_policy::move,
          "The base transform T_w_base, (4, 4).")
      .def_prop_ro(
          "tool", [](const PyRobot& self) { return matrix_out(self.robot.tool()); }, nb::rv_policy::move,
          "The tool transform applied after the chain, (4, 4).")
      .def_prop_ro("variable_types", &variable_types,
                   "The type of each joint variable k, the entries of q (spec/CONVENTIONS.md §6.5): \"revolute\", "
                   "\"prismatic\" or \"screw\"; an off-chain leader's own type.")
      .def_prop_ro("joint_types", &variable_types, "The types of the entries of q: variable_types, by another name.")
      .def_prop_ro("variable_pitches", &variable_pitches,
                   "The pitch of each joint variable k in m/rad (0 unless a screw joint; 0 for an off-chain leader).")
      .def_prop_ro("pitches", &variable_pitches, "The pitches of the entries of q: variable_pitches, by another name.")
      .def_prop_ro(
          "variable_names", &variable_names,
          "The name of each joint variable k, the entries of q: the chain's independent joints and its off-chain "
          "leaders, in chain order, each off-chain leader at its first follower's place.")
      .def_prop_ro("joint_names", &variable_names, "The names of the entries of q: variable_names, by another name.")
      .def_prop_ro(
          "chain_size", [](const PyRobot& self) { return self.robot.chain_size(); },
          "The number of chain joints i, the moving joints from base to tip, mimic followers included.")
      .def_prop_ro(
          "chain_joint_names",
          [](const PyRobot& self) {
            std::vector<std::string> names;
            for (const diffkin::JointInfo& info : self.robot.joint_info()) names.push_back(info.name);
            return names;
          },
          "The name of each chain joint i (chain_size entries), followers included.")
      .def_prop_ro(
          "chain_joint_types",
          [](const PyRobot& self) {
            std::vector<std::string> types;
            for (int i = 0; i < self.robot.chain_size(); ++i)
              types.push_back(diffkin::to_string(self.robot.chain_joint_type(i)));
            return types;
          },
          "The type of each chain joint i (chain_size entries): \"revolute\", \"prismatic\" or \"screw\".")
      .def_prop_ro(
          "chain_joint_pitches",
          [](const PyRobot& self) {
            std::vector<double> pitches;
            for (int i = 0; i < self.robot.chain_size(); ++i) pitches.push_back(self.robot.chain_joint_pitch(i));
            return pitches;
          },
          "The pitch of each chain joint i in m/rad (chain_size entries; 0 unless a screw joint).")
      .def_prop_ro(
          "has_followers", [](const PyRobot& self) { return self.robot.has_followers(); },
          "Whether some chain joint follows another joint (a mimic joint): then J = J_chain E "
          "(spec/CONVENTIONS.md §6.5), and J-dot, the Hessian and the manipulability gradient refuse the "
          "robot (mimic_unsupported).")
      .def_prop_ro(
          "limits",
          [](const PyRobot& self) {
            Array out = new_array({size_t(self.robot.dof()), 2});
            for (int k = 0; k < self.robot.dof(); ++k) {
              out.data()[2 * k] = self.robot.variable_lower(k);
              out.data()[2 * k + 1] = self.robot.variable_upper(k);
            }
            return out;
          },
          nb::rv_policy::move,
          "(dof, 2) lower and upper limits of each joint variable k (the entries of q) in rad "
          "or m; -inf/inf where unlimited.")
      .def_prop_ro(
          "off_chain",
          [](const PyRobot& self) {
            nb::list out;
            for (const diffkin::OffChainJoint& leader : self.robot.off_chain()) {
              nb::dict entry;
              entry["name"] = leader.name;
              entry["type"] = diffkin::to_string(leader.type);
              nb::list limits;
              limits.append(leader.lower);
              limits.append(leader.upper);
              entry["limits"] = limits;
              out.append(entry);
            }
            return out;
          },
          nb::for_getter(nb::sig("def off_chain(self) -> list[dict[str, typing.Any]]")),
          "The off-chain leaders (spec/CONVENTIONS.md §6.5), joints off the chain that move it only through their "
          "followers, in the order of their joint variables: dicts of name, type (\"revolute\" or \"prismatic\") "
          "and limits [lower, upper] (rad or m; -inf/inf where unlimited). Empty for most robots.")
      .def_prop_ro(
          "mimics",
          [](const PyRobot& self) {
            nb::list out;
            for (const diffkin::JointInfo& info : self.robot.joint_info()) {
              if (!info.mimic) continue;
              nb::dict entry;
              entry["joint"] = info.name;
              entry["leader"] = self.robot.leader_name(*info.mimic);
              entry["multiplier"] = info.mimic->multiplier;
              entry["offset"] = info.mimic->offset;
              out.append(entry);
            }
            return out;
          },
          nb::for_getter(nb::sig("def mimics(self) -> list[dict[str, typing.Any]]")),
          "The mimic joints (followers) of the chain: dicts of joint, leader (a chain joint or an off-chain leader), "
          "multiplier, offset (follower = multiplier * leader + offset).")
      .def("fk", &fk, "q"_a.none(), nb::kw_only(), "out"_a = nb::none(),
           nb::sig("def fk(self, q: numpy.typing.ArrayLike, *, out: numpy.typing.NDArray[numpy.float64] | None = None) "
                   "-> numpy.typing.NDArray[numpy.float64]"),
           doc::fk)
      .def("frames", &frames, "q"_a.none(),
           nb::sig("def frames(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]"), doc::frames)
      .def("jacobian", &jacobian, "q"_a.none(), "frame"_a = "space", "order"_a = "wv", nb::kw_only(),
           "link"_a = nb::none(), "offset"_a = nb::none(), "out"_a = nb::none(),
           nb::sig("def jacobian(self, q: numpy.typing.ArrayLike, frame: typing.Literal['space', 'body', 'hybrid'] = "
                   "'space', "
                   "order: typing.Literal['wv', 'vw'] = 'wv', *, link: str | int | None = None, "
                   "offset: numpy.typing.ArrayLike | None = None, "
                   "out: numpy.typing.NDArray[numpy.float64] | None = None) -> numpy.typing.NDArray[numpy.float64]"),
           doc::jacobian)
      .def("jacobians", &jacobians, "q"_a.none(), "frame"_a = "space", "order"_a = "wv", "links"_a = nb::none(),
           nb::kw_only(), "offsets"_a = nb::none(), "poses"_a = false, "out"_a = nb::none(),
           nb::sig("def jacobians(self, q: numpy.typing.ArrayLike, frame: typing.Literal['space', 'body', 'hybrid'] = "
                   "'space', "
                   "order: typing.Literal['wv', 'vw'] = 'wv', links: typing.Sequence[str | int] | None = None, *, "
                   "offsets: typing.Sequence[numpy.typing.ArrayLike | None] | None = None, poses: bool = False, "
                   "out: typing.Any = None) -> typing.Any"),
           doc::jacobians)
      .def(
          "fk_jacobian", &fk_jacobian, "q"_a.none(), "frame"_a = "space", "order"_a = "wv", nb::kw_only(),
          "link"_a = nb::none(), "offset"_a = nb::none(), "out"_a = nb::none(),
          nb::sig("def fk_jacobian(self, q: numpy.typing.ArrayLike, frame: typing.Literal['space', 'body', 'hybrid'] = "
                  "'space', "
                  "order: typing.Literal['wv', 'vw'] = 'wv', *, link: str | int | None = None, "
                  "offset: numpy.typing.ArrayLike | None = None, "
                  "out: tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]] | None = None) "
                  "-> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]"),
          doc::fk_jacobian)
      .def(
          "_frame_on_link",
          [](const PyRobot& self, nb::handle link, nb::handle offset) {
            return frame_on_link(self, link, offset, "link");
          },
          "link"_a, "offset"_a.none())
      .def_prop_ro(
          "link_names", [](const PyRobot& self) { return self.robot.link_names(); },
          nb::for_getter(nb::sig("def link_names(self) -> list[str]")),
          "The names of the base and the chain_size link frames, the poses of frames(q) (CONVENTIONS 6.7).")
      .def_prop_ro(
          "named_frames",
          [](const PyRobot& self) {
            nb::list out;
            for (const diffkin::NamedFrame& named : self.robot.named_frames()) {
              nb::dict entry;
              entry["name"] = named.name;
              entry["link"] = self.robot.link_names()[named.link];
              entry["T_link_frame"] = matrix_out(named.T_link_frame.matrix());
              out.append(entry);
            }
            return out;
          },
          nb::for_getter(nb::sig("def named_frames(self) -> list[dict[str, typing.Any]]")),
          "The frames a URDF hangs from chain links through fixed joints: dicts of name, link (the link it hangs "
          "from) and T_link_frame (4, 4). Empty for DH and PoE robots.")
      .def(
          "screws",
          [](const PyRobot& self, const std::string& form) { return matrix_out(self.robot.screws(form_of(form))); },
          "form"_a = "space",
          nb::sig("def screws(self, form: typing.Literal['space', 'body'] = 'space') -> "
                  "numpy.typing.NDArray[numpy.float64]"),
          doc::screws)
      .def(
          "home", [](const PyRobot& self) { return matrix_out(self.robot.home()); },
          nb::sig("def home(self) -> numpy.typing.NDArray[numpy.float64]"), doc::home)
      .def(
          "to_poe",
          [](const PyRobot& self, const std::string& form) {
            return PyRobot(self.robot.to_poe(form_of(form)), {{"to_poe", form}, {"of", self.description}});
          },
          "form"_a = "space", nb::sig("def to_poe(self, form: typing.Literal['space', 'body'] = 'space') -> Robot"),
          doc::to_poe)
      .def("__repr__", [](const PyRobot& self) {
        std::string types;
        for (int k = 0; k < self.robot.dof(); ++k) types += diffkin::to_string(self.robot.variable_type(k))[0];
        return "Robot(name=\"" + self.robot.name() + "\", dof=" + std::to_string(self.robot.dof()) +
               ", joints=" + types + ")";
      });

  m.def("so3_hat",
        [](const InArray& w) { return matrix_out(diffkin::so3::hat(Eigen::Map<const Eigen::Vector3d>(w.data()))); });
  m.def("so3_vee", [](const InArray& W) {
    return matrix_out(diffkin::so3::vee(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(W.data())));
  });
  m.def("so3_exp",
        [](const InArray& w) { return matrix_out(diffkin::so3::exp(Eigen::Map<const Eigen::Vector3d>(w.data()))); });
  m.def("so3_log", [](const InArray& R_in) {
    const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R_in.data());
    diffkin::so3::check_rotation(R, "R");
    return matrix_out(diffkin::so3::log(R));
  });
  m.def("se3_hat",
        [](const InArray& V) { return matrix_out(diffkin::se3::hat(Eigen::Map<const diffkin::Vector6d>(V.data()))); });
  m.def("se3_vee", [](const InArray& X) { return matrix_out(diffkin::se3::vee(matrix4_of(X, "X"))); });
  m.def("se3_exp",
        [](const InArray& V) { return matrix_out(diffkin::se3::exp(Eigen::Map<const diffkin::Vector6d>(V.data()))); });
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
  bind_ik(m);
}
