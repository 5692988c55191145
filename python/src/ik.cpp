// Python bindings of diffkin::ik (functions ik_* of diffkin._core). The public API, with its
// documentation, is diffkin.ik (python/diffkin/ik.py), which checks shapes and names before
// calling these; conventions: spec/CONVENTIONS.md.
#include <diffkin/ik.hpp>

#include <nanobind/stl/function.h>
#include <nanobind/stl/tuple.h>

#include "common.hpp"

using namespace nb::literals;
using namespace dkpy;
namespace dki = diffkin::ik;
namespace dka = diffkin::analysis;

namespace {

using MapVector = Eigen::Map<const Eigen::VectorXd>;

dka::Rows rows_of(int mask, const char* what) {
  if (mask < 1 || mask > 63)
    raise(diffkin::errc::unknown_part, std::string(what) + ": expected a non-empty set of rows 0..5");
  return dka::Rows(static_cast<unsigned long>(mask));
}

/// An optional (n, 2) array of limits.
Eigen::MatrixXd limits_of(nb::handle limits, int n) {
  if (limits.is_none()) return Eigen::MatrixXd();
  const InArray a = nb::cast<InArray>(limits);
  if (a.ndim() != 2 || a.shape(0) != size_t(n) || a.shape(1) != 2) {
    raise(diffkin::errc::wrong_shape, "limits: expected shape (" + std::to_string(n) + ", 2), got " + shape_string(a));
  }
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(a.data(), n, 2);
}

/// An optional array of `size` numbers.
Eigen::VectorXd vector_of(nb::handle values, size_t size, const char* what) {
  if (values.is_none()) return Eigen::VectorXd();
  const InArray a = nb::cast<InArray>(values);
  if (a.ndim() != 1 || a.shape(0) != size) {
    raise(diffkin::errc::wrong_shape,
          std::string(what) + ": expected shape (" + std::to_string(size) + ",), got " + shape_string(a));
  }
  return MapVector(a.data(), Eigen::Index(size));
}

Array vector_out(const Eigen::VectorXd& v) {
  Array out = new_array({size_t(v.size())});
  Eigen::Map<Eigen::VectorXd>(out.data(), v.size()) = v;
  return out;
}

dka::Measure measure_of(const std::string& name) { return dka::measure_names.parse(name, "measure"); }

/// Solves one target (T of shape (4, 4), q0 (n,)) or N (T (N, 4, 4), q0 (n,) or (N, n)).
/// Returns (q, T, converged, iterations, restart, position_error, rotation_error): arrays
/// with a leading N for a batch.
nb::tuple solve(const PyRobot& self, const InArray& T_in, const InArray& q0, const std::string& frame, int rows,
                double position_tolerance, double rotation_tolerance, int max_iterations, int max_restarts,
                int stall_iterations, std::uint64_t seed, nb::handle limits, double damping,
                const InArray& task_weights, int threads) {
  const int n = self.robot.dof();
  dki::IkOptions options;
  options.frame = frame_of(frame);
  options.rows = rows_of(rows, "rows");
  options.position_tolerance = position_tolerance;
  options.rotation_tolerance = rotation_tolerance;
  options.max_iterations = max_iterations;
  options.max_restarts = max_restarts;
  options.stall_iterations = stall_iterations;
  options.seed = seed;
  options.limits = limits_of(limits, n);
  options.damping = damping;
  options.task_weights = MapVector(task_weights.data(), 6);
  const bool batch = T_in.ndim() == 3;
  const size_t N = batch ? T_in.shape(0) : 1;
  const size_t seeds = q0.ndim() == 2 ? q0.shape(0) : 1;
  std::vector<dki::IkResult> results(N);
  {
    nb::gil_scoped_release release;
    dki::solve_batch(self.robot, T_in.data(), N, q0.data(), seeds, options, results.data(), batch ? threads : 1);
  }
  Array q = batch ? new_array({N, size_t(n)}) : new_array({size_t(n)});
  Array T = batch ? new_array({N, 4, 4}) : new_array({4, 4});
  Array position = new_array({N}), rotation = new_array({N});
  std::vector<int> iterations(N), restart(N);
  bool* flags = new bool[N];
  for (size_t i = 0; i < N; ++i) {
    Eigen::Map<Eigen::VectorXd>(q.data() + n * i, n) = results[i].q;
    RowMajor4(T.data() + 16 * i) = results[i].T;
    position.data()[i] = results[i].position_error;
    rotation.data()[i] = results[i].rotation_error;
    flags[i] = results[i].converged;
    iterations[i] = results[i].iterations;
    restart[i] = results[i].restart;
  }
  nb::capsule owner(flags, [](void* p) noexcept { delete[] static_cast<bool*>(p); });
  nb::ndarray<nb::numpy, bool> converged_out(flags, {N}, owner);
  return nb::make_tuple(q, T, converged_out, iterations, restart, position, rotation);
}

/// The joint rates at q (n,) for the twist V (6,). Returns (qdot, sigma_min, damping, rank, scale).
nb::tuple joint_rates(PyRobot& self, const InArray& q, const InArray& V, const std::string& frame,
                      const std::string& order, int rows, double max_damping, double singular_threshold,
                      nb::handle joint_weights, const InArray& task_weights, const std::string& secondary, double gain,
                      nb::handle limits, const std::string& measure, int measure_rows, double length,
                      const std::string& measure_frame, nb::object gradient, nb::handle velocity_limits) {
  const int n = self.robot.dof();
  dki::RateOptions options;
  options.frame = frame_of(frame);
  options.order = order_of(order);
  options.rows = rows_of(rows, "rows");
  options.max_damping = max_damping;
  options.singular_threshold = singular_threshold;
  options.joint_weights = vector_of(joint_weights, n, "joint_weights");
  options.task_weights = MapVector(task_weights.data(), 6);
  options.gain = gain;
  options.limits = limits_of(limits, n);
  options.velocity_limits = vector_of(velocity_limits, n, "velocity_limits");
  options.secondary = dki::secondary_names.parse(secondary, "secondary");
  if (options.secondary == dki::Secondary::Manipulability) {
    options.measure = measure_of(measure);
    options.manipulability_task = dka::Task(rows_of(measure_rows, "part"), frame_of(measure_frame), length);
  } else if (options.secondary == dki::Secondary::Gradient) {
    // The user's function runs under the GIL, which this call holds; its result is checked
    // for shape here and for finite values by joint_rates.
    options.gradient = [gradient, n](const Eigen::Ref<const Eigen::VectorXd>& at, Eigen::Ref<Eigen::VectorXd> out) {
      Array q_now = new_array({size_t(n)});
      Eigen::Map<Eigen::VectorXd>(q_now.data(), n) = at;
      nb::object result = gradient(q_now);
      nb::object converted;
      try {
        converted = nb::module_::import_("numpy").attr("ascontiguousarray")(result, "dtype"_a = "float64");
      } catch (nb::python_error&) {
        raise(diffkin::errc::wrong_type, "gradient: expected the function to return an array of numbers, got " +
                                             std::string(nb::str(nb::type_name(result.type())).c_str()));
      }
      const InArray g = nb::cast<InArray>(converted);
      if (g.ndim() != 1 || g.shape(0) != size_t(n)) {
        raise(diffkin::errc::wrong_shape,
              "gradient: expected the function to return shape (" + std::to_string(n) + ",), got " + shape_string(g));
      }
      out = MapVector(g.data(), n);
    };
  }
  dki::IkWorkspace ws(self.robot);
  Eigen::VectorXd qdot(n);
  const dki::RateReport report =
      dki::joint_rates(self.robot, MapVector(q.data(), n), MapVector(V.data(), 6), options, ws, qdot);
  return nb::make_tuple(vector_out(qdot), report.sigma_min, report.damping, report.rank, report.scale);
}

}  // namespace

void bind_ik(nb::module_& m) {
  m.def("ik_solve", &solve, "robot"_a, "T"_a, "q0"_a, "frame"_a, "rows"_a, "position_tolerance"_a,
        "rotation_tolerance"_a, "max_iterations"_a, "max_restarts"_a, "stall_iterations"_a, "seed"_a, "limits"_a.none(),
        "damping"_a, "task_weights"_a, "threads"_a);
  m.def("ik_joint_rates", &joint_rates, "robot"_a, "q"_a, "V"_a, "frame"_a, "order"_a, "rows"_a, "max_damping"_a,
        "singular_threshold"_a, "joint_weights"_a.none(), "task_weights"_a, "secondary"_a, "gain"_a, "limits"_a.none(),
        "measure"_a, "measure_rows"_a, "length"_a, "measure_frame"_a, "gradient"_a.none(), "velocity_limits"_a.none());
  m.def(
      "ik_nominal",
      [](const PyRobot& self, nb::handle limits) {
        return vector_out(dki::nominal_configuration(self.robot, limits_of(limits, self.robot.dof())));
      },
      "robot"_a, "limits"_a.none());
}
