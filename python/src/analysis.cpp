// Python bindings of diffkin::analysis (functions analysis_* of diffkin._core). The public
// API, with its documentation, is diffkin.analysis (python/diffkin/analysis.py), which checks
// shapes and names before calling these; conventions: spec/CONVENTIONS.md.
#include <atomic>
#include <diffkin/analysis.hpp>

#include "common.hpp"

using namespace nb::literals;
using namespace dkpy;
namespace dka = diffkin::analysis;

namespace {

dka::Measure measure_of(const std::string& name) { return dka::measure_names.parse(name, "measure"); }

dka::Representation representation_of(const std::string& name) {
  return dka::representation_names.parse(name, "representation");
}

dka::EllipsoidKind kind_of(const std::string& name) { return dka::ellipsoid_kind_names.parse(name, "kind"); }

dka::Task task_of(int mask, double length, const std::string& frame) {
  if (mask < 1 || mask > 63) raise(diffkin::errc::unknown_part, "part: expected a non-empty set of rows 0..5");
  return dka::Task(dka::Rows(static_cast<unsigned long>(mask)), frame_of(frame), length);
}

using RowMajorX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MapVector = Eigen::Map<const Eigen::VectorXd>;

Array vector_out(const Eigen::VectorXd& v) {
  Array out = new_array({size_t(v.size())});
  Eigen::Map<Eigen::VectorXd>(out.data(), v.size()) = v;
  return out;
}

/// The (6, n) or (N, 6, n) Jacobians given from Python, as a count and a pointer.
size_t jacobian_count(const InArray& J, const char* what) {
  const bool ok = (J.ndim() == 2 || J.ndim() == 3) && J.shape(J.ndim() - 2) == 6 && J.shape(J.ndim() - 1) >= 1;
  if (!ok)
    raise(diffkin::errc::wrong_shape,
          std::string(what) + ": expected shape (6, n) or (N, 6, n), got " + shape_string(J));
  return J.ndim() == 2 ? 1 : J.shape(0);
}

Eigen::Matrix3d rotation_of(const InArray& R_in) {
  if (R_in.ndim() != 2 || R_in.shape(0) != 3 || R_in.shape(1) != 3) {
    raise(diffkin::errc::wrong_shape, "R: expected shape (3, 3), got " + shape_string(R_in));
  }
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R_in.data());
  diffkin::so3::check_rotation(R, "R");
  return R;
}

/// A user function's result as a contiguous float64 array of the given shape.
InArray user_array(nb::handle result, std::initializer_list<size_t> shape, const char* what) {
  nb::object converted;
  try {
    converted = nb::module_::import_("numpy").attr("ascontiguousarray")(result, "dtype"_a = "float64");
  } catch (nb::python_error&) {
    raise(diffkin::errc::wrong_type, std::string(what) + ": expected an array of numbers, got " +
                                         std::string(nb::str(nb::type_name(result.type())).c_str()));
  }
  InArray a = nb::cast<InArray>(converted);
  bool ok = a.ndim() == shape.size();
  size_t d = 0;
  for (size_t s : shape) ok = ok && a.shape(d++) == s;
  if (!ok) {
    std::string want = "(";
    d = 0;
    for (size_t s : shape) want += (d++ ? ", " : "") + std::to_string(s);
    raise(diffkin::errc::wrong_shape, std::string(what) + ": expected shape " + want + "), got " + shape_string(a));
  }
  return a;
}

nb::object jacobian_dot(const PyRobot& self, const InArray& q, const InArray& qdot, const std::string& frame_name,
                        const std::string& order_name) {
  const diffkin::Frame frame = frame_of(frame_name);
  const diffkin::Order order = order_of(order_name);
  const int n = self.robot.dof();
  const size_t N = q.ndim() == 1 ? 1 : q.shape(0);
  Array out = q.ndim() == 1 ? new_array({6, size_t(n)}) : new_array({N, 6, size_t(n)});
  {
    nb::gil_scoped_release release;
    dka::AnalysisWorkspace ws(self.robot);
    for (size_t k = 0; k < N; ++k) {
      RowMajor6X J(out.data() + 6 * n * k, 6, n);
      dka::jacobian_dot(self.robot, MapVector(q.data() + n * k, n), MapVector(qdot.data() + n * k, n), frame, ws, J,
                        order);
    }
  }
  return nb::cast(out);
}

nb::object hessian(const PyRobot& self, const InArray& q, const std::string& frame_name,
                   const std::string& order_name) {
  const diffkin::Frame frame = frame_of(frame_name);
  const diffkin::Order order = order_of(order_name);
  const size_t n = size_t(self.robot.dof());
  const size_t N = q.ndim() == 1 ? 1 : q.shape(0);
  Array out = q.ndim() == 1 ? new_array({n, 6, n}) : new_array({N, n, 6, n});
  {
    nb::gil_scoped_release release;
    dka::AnalysisWorkspace ws(self.robot);
    for (size_t s = 0; s < N; ++s) {
      dka::hessian(self.robot, MapVector(q.data() + n * s, n), frame, ws, ws.H, order);
      double* H = out.data() + 6 * n * n * s;
      for (size_t k = 0; k < n; ++k) RowMajor6X(H + 6 * n * k, 6, n) = ws.H.middleCols(k * n, n);
    }
  }
  return nb::cast(out);
}

nb::object manipulability(const PyRobot& self, const InArray& q, const std::string& measure_name, int mask,
                          double length, const std::string& frame) {
  const dka::Measure measure = measure_of(measure_name);
  const dka::Task task = task_of(mask, length, frame);
  const int n = self.robot.dof();
  dka::AnalysisWorkspace ws(self.robot);
  if (q.ndim() == 1) return nb::float_(dka::manipulability(self.robot, MapVector(q.data(), n), measure, task, ws));
  const size_t N = q.shape(0);
  Array out = new_array({N});
  {
    nb::gil_scoped_release release;
    for (size_t k = 0; k < N; ++k) {
      out.data()[k] = dka::manipulability(self.robot, MapVector(q.data() + n * k, n), measure, task, ws);
    }
  }
  return nb::cast(out);
}

nb::object measure_of_jacobians(const InArray& J, const std::string& measure_name, int mask, double length) {
  const dka::Measure measure = measure_of(measure_name);
  const dka::Task task = task_of(mask, length, "hybrid");
  const size_t N = jacobian_count(J, "J");
  const size_t n = J.shape(J.ndim() - 1);
  auto one = [&](size_t k) {
    return dka::manipulability(
        Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(J.data() + 6 * n * k, 6, n),
        measure, task);
  };
  if (J.ndim() == 2) return nb::float_(one(0));
  Array out = new_array({N});
  for (size_t k = 0; k < N; ++k) out.data()[k] = one(k);
  return nb::cast(out);
}

/// The min(k, n) singular values, descending, of the task rows of N Jacobians (N, 6, n) in
/// order wv: (N, min(k, n)), by the one-sided Jacobi of manipulability(), so that every
/// measure of a configuration comes from one decomposition (diffkin.sweep). The linear rows
/// are divided by length. Spread over the batch threads (ThreadPool::shared(), set_threads)
/// in blocks of 256 Jacobians; each value depends on its Jacobian alone, whatever the threads.
nb::object task_singular_values(const InArray& J, int mask, double length) {
  const dka::Task task = task_of(mask, length, "hybrid");
  if (J.ndim() != 3 || J.shape(1) != 6 || J.shape(2) < 1) {
    raise(diffkin::errc::wrong_shape, "J: expected shape (N, 6, n), got " + shape_string(J));
  }
  const size_t N = J.shape(0), n = J.shape(2);
  const size_t p = std::min(task.rows.count(), n);
  Array out = new_array({N, p});
  const double* J_all = J.data();
  double* sigma_all = out.data();
  {
    nb::gil_scoped_release release;
    constexpr size_t block = 256;
    const size_t blocks = (N + block - 1) / block;
    std::atomic<size_t> next{0};
    diffkin::ThreadPool& pool = diffkin::ThreadPool::shared();
    pool.run(std::max<size_t>(1, std::min(pool.threads(), blocks)), [&](size_t) {
      dka::Matrix6Xd rows(6, n);
      diffkin::Matrix6d U;
      diffkin::Vector6d sigma;
      for (size_t b; (b = next.fetch_add(1, std::memory_order_relaxed)) < blocks;) {
        for (size_t i = b * block; i < std::min(N, (b + 1) * block); ++i) {
          const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>> J_i(J_all + 6 * n * i, 6,
                                                                                                n);
          if (!J_i.allFinite()) {
            raise(diffkin::errc::non_finite, "J[" + std::to_string(i) + "]: contains NaN or infinity");
          }
          const int k = dka::detail::fill_task(J_i, task, rows);
          dka::detail::row_jacobi(rows.topRows(k), U, sigma);
          for (size_t j = 0; j < p; ++j) sigma_all[p * i + j] = sigma[j];
        }
      }
    });
  }
  return nb::cast(out);
}

nb::object gradient(const PyRobot& self, const InArray& q, const std::string& measure_name, int mask, double length,
                    const std::string& frame) {
  const dka::Measure measure = measure_of(measure_name);
  const dka::Task task = task_of(mask, length, frame);
  const int n = self.robot.dof();
  const size_t N = q.ndim() == 1 ? 1 : q.shape(0);
  Array out = q.ndim() == 1 ? new_array({size_t(n)}) : new_array({N, size_t(n)});
  dka::AnalysisWorkspace ws(self.robot);
  for (size_t k = 0; k < N; ++k) {
    Eigen::Map<Eigen::VectorXd> g(out.data() + n * k, n);
    dka::manipulability_gradient(self.robot, MapVector(q.data() + n * k, n), measure, task, ws, g);
  }
  return nb::cast(out);
}

/// One (6, n) Jacobian given from Python; returns n.
size_t single_jacobian(const InArray& J) {
  if (J.ndim() != 2 || J.shape(0) != 6 || J.shape(1) < 1) {
    raise(diffkin::errc::wrong_shape, "J: expected shape (6, n), got " + shape_string(J));
  }
  return J.shape(1);
}

nb::tuple ellipsoid(const InArray& J, const std::string& kind, int mask, double length) {
  const size_t n = single_jacobian(J);
  const dka::Ellipsoid e =
      dka::ellipsoid(Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(J.data(), 6, n),
                     kind_of(kind), task_of(mask, length, "hybrid"));
  return nb::make_tuple(matrix_out(e.axes), vector_out(e.lengths), vector_out(e.singular_values));
}

nb::dict singularities(const InArray& J, int mask, double tolerance) {
  const size_t n = single_jacobian(J);
  const dka::SingularityReport r =
      dka::singularities(Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(J.data(), 6, n),
                         task_of(mask, 1.0, "hybrid"), tolerance);
  nb::dict out;
  out["rank"] = r.rank;
  out["singular"] = r.singular;
  out["singular_values"] = vector_out(r.singular_values);
  out["lost_directions"] = matrix_out(r.lost_directions);
  out["null_directions"] = matrix_out(r.null_directions);
  out["joints_involved"] = r.joints_involved;
  return out;
}

nb::object analytic_jacobian(const PyRobot& self, const InArray& q, const std::string& representation_name,
                             const std::string& order_name, double tolerance) {
  const dka::Representation representation = representation_of(representation_name);
  const diffkin::Order order = order_of(order_name);
  const size_t n = size_t(self.robot.dof()), m = size_t(dka::coordinate_count(representation)) + 3;
  const size_t N = q.ndim() == 1 ? 1 : q.shape(0);
  Array out = q.ndim() == 1 ? new_array({m, n}) : new_array({N, m, n});
  diffkin::Workspace ws(self.robot);
  for (size_t k = 0; k < N; ++k) {
    Eigen::Map<RowMajorX> J(out.data() + m * n * k, m, n);
    dka::analytic_jacobian(self.robot, MapVector(q.data() + n * k, n), representation, ws, J, order, tolerance);
  }
  return nb::cast(out);
}

nb::dict check(const PyRobot& self, const InArray& q, nb::object qdot, double tolerance, uint64_t seed,
               nb::object jacobian, nb::object jacobian_dot_fn, nb::object hessian_fn, nb::object frame,
               const std::string& order_name, nb::object on_link) {
  const int n = self.robot.dof();
  dka::CheckOptions options;
  if (!on_link.is_none()) options.on_link = nb::cast<diffkin::FrameOnLink>(on_link);
  options.tolerance = tolerance;
  options.seed = seed;
  options.order = order_of(order_name);
  if (!frame.is_none()) options.frame = frame_of(nb::cast<std::string>(frame));
  if (!qdot.is_none()) {
    const InArray v = nb::cast<InArray>(qdot);
    options.qdot = MapVector(v.data(), n);
  }
  const size_t un = size_t(n);
  if (!jacobian.is_none()) {
    options.jacobian = [jacobian, un](const Eigen::VectorXd& x) {
      const InArray J = user_array(jacobian(vector_out(x)), {6, un}, "jacobian(q)");
      return dka::Matrix6Xd(
          Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(J.data(), 6, un));
    };
  }
  if (!jacobian_dot_fn.is_none()) {
    options.jacobian_dot = [jacobian_dot_fn, un](const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
      const InArray J = user_array(jacobian_dot_fn(vector_out(x), vector_out(v)), {6, un}, "jacobian_dot(q, qdot)");
      return dka::Matrix6Xd(
          Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(J.data(), 6, un));
    };
  }
  if (!hessian_fn.is_none()) {
    options.hessian = [hessian_fn, un](const Eigen::VectorXd& x) {
      const InArray H = user_array(hessian_fn(vector_out(x)), {un, 6, un}, "hessian(q)");
      dka::Matrix6Xd out(6, un * un);
      for (size_t k = 0; k < un; ++k) {
        out.middleCols(k * un, un) =
            Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(H.data() + 6 * un * k, 6, un);
      }
      return out;
    };
  }
  const dka::CheckReport r = dka::check(self.robot, MapVector(q.data(), n), options);
  nb::list entries;
  for (const dka::CheckEntry& e : r.entries) {
    nb::dict entry;
    entry["quantity"] = e.quantity;
    entry["frame"] = std::string(dka::to_string(e.frame));
    entry["order"] = std::string(dka::to_string(e.order));
    entry["errors"] = vector_out(e.errors);
    entry["tolerances"] = vector_out(e.tolerances);
    entry["passed"] = e.passed;
    entries.append(entry);
  }
  nb::list matches;
  for (const auto& [f, o] : r.matches) matches.append(nb::make_tuple(dka::to_string(f), dka::to_string(o)));
  nb::dict out;
  out["passed"] = r.passed;
  out["q"] = vector_out(r.q);
  out["qdot"] = vector_out(r.qdot);
  out["steps"] = vector_out(r.steps);
  out["jacobian_dot_step"] = r.jacobian_dot_step;
  out["length_scale"] = r.length_scale;
  out["entries"] = entries;
  out["matches"] = matches;
  out["notes"] = r.notes;
  out["text"] = r.to_string();
  return out;
}

nb::dict equivalent(const PyRobot& a, const PyRobot& b, int samples, bool base_offset, bool tool_offset, uint64_t seed,
                    double tolerance, nb::object limits) {
  dka::EquivalenceOptions options;
  options.samples = samples;
  options.base_offset = base_offset;
  options.tool_offset = tool_offset;
  options.seed = seed;
  options.tolerance = tolerance;
  if (!limits.is_none()) {
    const InArray L = nb::cast<InArray>(limits);
    options.limits = Eigen::Map<const RowMajorX>(L.data(), L.shape(0), L.shape(1));
  }
  const dka::EquivalenceReport r = dka::equivalent(a.robot, b.robot, options);
  nb::dict errors;
  for (const auto& [name, error] : r.errors) errors[name.c_str()] = error;
  nb::dict out;
  out["equivalent"] = r.equivalent;
  out["reason"] = r.reason;
  out["samples"] = r.samples;
  out["worst_q"] = r.worst_q.size() ? nb::cast(vector_out(r.worst_q)) : nb::none();
  out["worst_error"] = r.worst_error;
  out["errors"] = errors;
  out["base_offset"] = matrix_out(r.base_offset);
  out["tool_offset"] = matrix_out(r.tool_offset);
  out["text"] = r.to_string();
  return out;
}

Array finite_difference(const PyRobot& self, const InArray& q, const std::string& frame, const std::string& order,
                        nb::object steps) {
  const int n = self.robot.dof();
  Eigen::VectorXd h = dka::default_steps(self.robot);
  if (!steps.is_none()) {
    const InArray s = nb::cast<InArray>(steps);
    h = MapVector(s.data(), n);
  }
  const dka::Matrix6Xd J =
      dka::finite_difference_jacobian(self.robot, MapVector(q.data(), n), frame_of(frame), h, order_of(order));
  return matrix_out(J);
}

}  // namespace

void bind_analysis(nb::module_& m) {
  m.def("analysis_jacobian_dot", &jacobian_dot, "robot"_a, "q"_a, "qdot"_a, "frame"_a, "order"_a);
  m.def("analysis_hessian", &hessian, "robot"_a, "q"_a, "frame"_a, "order"_a);
  m.def("analysis_manipulability", &manipulability, "robot"_a, "q"_a, "measure"_a, "rows"_a, "length"_a, "frame"_a);
  m.def("analysis_measure_of_jacobians", &measure_of_jacobians, "J"_a, "measure"_a, "rows"_a, "length"_a);
  m.def("analysis_task_singular_values", &task_singular_values, "J"_a, "rows"_a, "length"_a);
  m.def("analysis_gradient", &gradient, "robot"_a, "q"_a, "measure"_a, "rows"_a, "length"_a, "frame"_a);
  m.def("analysis_ellipsoid", &ellipsoid, "J"_a, "kind"_a, "rows"_a, "length"_a);
  m.def("analysis_singularities", &singularities, "J"_a, "rows"_a, "tolerance"_a);
  m.def("analysis_analytic_jacobian", &analytic_jacobian, "robot"_a, "q"_a, "representation"_a, "order"_a,
        "tolerance"_a);
  m.def(
      "analysis_orientation",
      [](const InArray& R, const std::string& representation) {
        return vector_out(dka::orientation_coordinates(rotation_of(R), representation_of(representation)));
      },
      "R"_a, "representation"_a);
  m.def(
      "analysis_representation_margin",
      [](const InArray& R, const std::string& representation) {
        return dka::representation_margin(rotation_of(R), representation_of(representation));
      },
      "R"_a, "representation"_a);
  m.def("analysis_check", &check, "robot"_a, "q"_a, "qdot"_a.none(), "tolerance"_a, "seed"_a, "jacobian"_a.none(),
        "jacobian_dot"_a.none(), "hessian"_a.none(), "frame"_a.none(), "order"_a, "on_link"_a.none());
  m.def("analysis_equivalent", &equivalent, "a"_a, "b"_a, "samples"_a, "base_offset"_a, "tool_offset"_a, "seed"_a,
        "tolerance"_a, "limits"_a.none());
  m.def("analysis_finite_difference", &finite_difference, "robot"_a, "q"_a, "frame"_a, "order"_a, "steps"_a.none());
  m.def(
      "analysis_default_steps", [](const PyRobot& self) { return vector_out(dka::default_steps(self.robot)); },
      "robot"_a);
}
