// diffkin::analysis: check, the Jacobians, J-dot and the Hessian (diffkin's or the user's)
// verified against central differences, with a report. Formulas: docs/analysis.md.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../error.hpp"
#include "../robot.hpp"
#include "../types.hpp"
#include "derivatives.hpp"
#include "detail/common.hpp"
#include "finite_differences.hpp"
#include "task.hpp"

namespace diffkin {
namespace analysis {

/// What check() verifies, and how.
struct CheckOptions {
  /// Joint velocities for the J-dot check; empty: drawn from `seed` in [-1, 1].
  Eigen::VectorXd qdot;
  /// One absolute tolerance for every entry; 0: tied to each step (see check()).
  double tolerance = 0.0;
  std::uint64_t seed = 0;
  /// A Jacobian to verify instead of diffkin's own: J(q), 6 x n. With `frame` empty it is
  /// compared with every frame and order, and passes when one matches.
  std::function<Matrix6Xd(const Eigen::VectorXd&)> jacobian;
  /// A J-dot to verify: Jdot(q, qdot), 6 x n, in `frame` (required).
  std::function<Matrix6Xd(const Eigen::VectorXd&, const Eigen::VectorXd&)> jacobian_dot;
  /// A Hessian to verify: H(q), 6 x n^2 in the layout of hessian(), in `frame` (required).
  std::function<Matrix6Xd(const Eigen::VectorXd&)> hessian;
  /// The frame the user's functions claim; without user functions, the only frame checked
  /// (empty: all three).
  std::optional<Frame> frame;
  /// The row order of the user's functions (and of diffkin's, when checking its own).
  Order order = Order::WV;
  /// A frame on a link whose Jacobian is checked instead of the end effector's (jacobian
  /// only: J-dot and the Hessian are the end effector's, and are then not checked).
  std::optional<FrameOnLink> on_link;
};

/// One verified quantity in one frame: errors[c] is the largest |entry - reference| of
/// column c (jacobian, jacobian_dot) or of the block dJ/dq_c (hessian); passed when every
/// error is within its tolerance.
struct CheckEntry {
  std::string quantity;  ///< "jacobian", "jacobian_dot" or "hessian"
  Frame frame = Frame::Space;
  Order order = Order::WV;
  Eigen::VectorXd errors;
  Eigen::VectorXd tolerances;
  bool passed = false;
};

/// The result of check(): passed, the configuration, the steps, one entry per quantity and
/// frame, and the (frame, order) pairs that a user Jacobian matched. to_string() is a table.
struct CheckReport {
  bool passed = false;
  Eigen::VectorXd q, qdot, steps;
  double jacobian_dot_step = 0.0;
  double tolerance = 0.0;  ///< the absolute override, 0 when tied to the steps
  double length_scale = 0.0;
  std::vector<CheckEntry> entries;
  std::vector<std::pair<Frame, Order>> matches;
  std::vector<std::string> notes;

  std::string to_string() const {
    std::ostringstream out;
    out << "diffkin check: " << (passed ? "PASSED" : "FAILED") << " at q = " << detail::vector_string(q, 6) << "\n";
    out << std::left << std::setw(14) << "quantity" << std::setw(8) << "frame" << std::setw(7) << "order"
        << std::setw(8) << "result" << "error / tolerance per column\n";
    for (const CheckEntry& e : entries) {
      out << std::left << std::setw(14) << e.quantity << std::setw(8) << analysis::to_string(e.frame) << std::setw(7)
          << analysis::to_string(e.order) << std::setw(8) << (e.passed ? "ok" : "FAIL");
      for (Eigen::Index c = 0; c < e.errors.size(); ++c) {
        out << (c ? "  " : "") << std::scientific << std::setprecision(1) << e.errors[c] << "/" << e.tolerances[c];
      }
      out << std::defaultfloat << "\n";
    }
    for (const auto& [frame, order] : matches) {
      out << "the Jacobian checked matches frame \"" << analysis::to_string(frame) << "\", order \""
          << analysis::to_string(order) << "\"\n";
    }
    for (const std::string& note : notes) out << "note: " << note << "\n";
    return out.str();
  }
};

namespace detail {

/// The robot's size at q (m): the largest of |p| and the linear parts of the space and
/// hybrid Jacobian columns (for a revolute joint, the distances of its axis from the world
/// origin and from the end effector).
inline double reach(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws) {
  double reach = robot.fk(q, ws).topRightCorner<3, 1>().norm();
  Matrix6Xd J(6, robot.dof());
  for (Frame frame : {Frame::Space, Frame::Hybrid}) {
    robot.jacobian(q, frame, ws, J);
    reach = std::max(reach, J.middleRows<3>(LINEAR).colwise().norm().maxCoeff());
  }
  return reach;
}

/// The tolerance of a central difference with step h on a robot of size `scale` (1 + reach
/// in m): 100 (c h^2 + eps / h) scale, c = 1 where the function is curved, 0 where it is
/// affine (prismatic joints).
inline double step_tolerance(double h, bool curved, double scale) {
  const double eps = std::numeric_limits<double>::epsilon();
  return 100.0 * ((curved ? h * h : 0.0) + eps / h) * scale;
}

inline Eigen::VectorXd column_errors(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& reference, int n,
                                     bool blocks) {
  Eigen::VectorXd errors(n);
  for (int c = 0; c < n; ++c) {
    errors[c] = blocks ? (actual.middleCols(Eigen::Index(c) * n, n) - reference.middleCols(Eigen::Index(c) * n, n))
                             .cwiseAbs()
                             .maxCoeff()
                       : (actual.col(c) - reference.col(c)).cwiseAbs().maxCoeff();
  }
  return errors;
}

inline CheckEntry make_entry(const std::string& quantity, Frame frame, Order order, const Eigen::MatrixXd& actual,
                             const Eigen::MatrixXd& reference, const Eigen::VectorXd& tolerances) {
  CheckEntry e;
  e.quantity = quantity;
  e.frame = frame;
  e.order = order;
  const int n = static_cast<int>(tolerances.size());
  check_shape(actual.rows(), actual.cols(), reference.rows(), reference.cols(), quantity.c_str());
  e.errors = column_errors(actual, reference, n, quantity == "hessian");
  e.passed = true;
  for (int c = 0; c < n; ++c) {
    if (!(e.errors[c] <= tolerances[c])) e.passed = false;  // NaN fails
  }
  e.tolerances = tolerances;
  return e;
}

inline Eigen::MatrixXd checked_user_matrix(const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols,
                                           const char* what) {
  check_shape(M.rows(), M.cols(), rows, cols, what);
  if (!M.allFinite()) throw Error(diffkin::errc::non_finite, std::string(what) + ": contains NaN or infinity");
  return M;
}

}  // namespace detail

/// Verifies the Jacobians at q against central differences of FK on SE(3)
/// (finite_difference_jacobian, in the frame that matches), and J-dot and the Hessian against
/// central differences of the verified Jacobian (finite_difference_jacobian_dot and
/// finite_difference_hessian). Steps: default_steps (1e-5 rad, 1e-3 m); J-dot moves along
/// qdot by t = 1e-5 / max|qdot|. Tolerance of column i: 100 (h_i^2 + eps/h_i)(1 + L), the
/// h^2 term dropped for prismatic joints and L the robot's reach at q (m; detail::reach: the
/// largest of |p| and the distances of the joint axes from the world origin and from p);
/// J-dot's is multiplied by max(1, max|qdot|);
/// options.tolerance > 0 replaces them all. Without user functions it checks diffkin's own
/// jacobian, jacobian_dot and hessian in all three frames (J-dot and the Hessian are
/// skipped, with a note, for robots with mimic joints). With options.jacobian (or
/// jacobian_dot, hessian) it checks only the user's functions.
/// Throws Error(q_shape, non_finite, wrong_shape: a user function's result, unknown_frame:
/// a user jacobian_dot or hessian without options.frame).
inline CheckReport check(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const CheckOptions& options = CheckOptions()) {
  const int n = robot.dof();
  detail::check_joint_vector(q, n, "q");
  if (options.tolerance != 0.0) detail::check_positive(options.tolerance, "tolerance");
  CheckReport report;
  report.q = q;
  report.tolerance = options.tolerance;
  if (options.qdot.size() != 0) {
    detail::check_joint_vector(options.qdot, n, "qdot");
    report.qdot = options.qdot;
  } else {
    std::mt19937_64 rng(options.seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    report.qdot.resize(n);
    for (int k = 0; k < n; ++k) report.qdot[k] = unit(rng);
  }
  const std::vector<bool> sliding = sliding_joints(robot);
  report.steps = default_steps(robot);
  Workspace ws(robot);
  report.length_scale = detail::reach(robot, q, ws);
  const double scale = 1.0 + report.length_scale;
  const double qdot_max = report.qdot.cwiseAbs().maxCoeff();
  report.jacobian_dot_step = qdot_max > 0.0 ? kRevoluteStep / qdot_max : kRevoluteStep;
  Eigen::VectorXd tol_columns(n), tol_dot(n);
  for (int k = 0; k < n; ++k) {
    tol_columns[k] =
        options.tolerance > 0.0 ? options.tolerance : detail::step_tolerance(report.steps[k], !sliding[k], scale);
    tol_dot[k] = options.tolerance > 0.0 ? options.tolerance
                                         : detail::step_tolerance(kRevoluteStep, true, scale) * std::max(1.0, qdot_max);
  }
  const Frame frames[] = {Frame::Space, Frame::Body, Frame::Hybrid};
  const bool user = options.jacobian || options.jacobian_dot || options.hessian;
  if (options.on_link && (options.jacobian_dot || options.hessian)) {
    throw Error(diffkin::errc::wrong_type,
                "on_link: only a Jacobian can be checked on a frame on a link, not jacobian_dot or hessian");
  }
  const auto reference = [&](Frame frame, Order order) {  // central differences of the checked frame's pose
    return options.on_link ? finite_difference_jacobian(robot, q, *options.on_link, frame, report.steps, order)
                           : finite_difference_jacobian(robot, q, frame, report.steps, order);
  };
  AnalysisWorkspace aws(robot);
  bool identify = false;
  if (!user) {
    Matrix6Xd J(6, n), Jdot(6, n);
    auto wanted = [&](Frame frame) { return !options.frame || *options.frame == frame; };
    for (Frame frame : frames) {
      if (!wanted(frame)) continue;
      if (options.on_link) {
        Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> J_on(6, n);
        robot.jacobians(q, frame, ws, {*options.on_link}, J_on.data(), nullptr, options.order);
        J = J_on;
      } else {
        robot.jacobian(q, frame, ws, J, options.order);
      }
      report.entries.push_back(
          detail::make_entry("jacobian", frame, options.order, J, reference(frame, options.order), tol_columns));
    }
    if (options.on_link) {
      report.notes.push_back("checked the Jacobian of a frame on link " + std::to_string(options.on_link->link()) +
                             "; jacobian_dot and hessian are the end effector's and were not checked");
    } else if (aws.independent()) {
      for (Frame frame : frames) {
        if (!wanted(frame)) continue;
        jacobian_dot(robot, q, report.qdot, frame, aws, Jdot, options.order);
        report.entries.push_back(detail::make_entry(
            "jacobian_dot", frame, options.order, Jdot,
            finite_difference_jacobian_dot(robot, q, report.qdot, frame, report.jacobian_dot_step, options.order),
            tol_dot));
      }
      for (Frame frame : frames) {
        if (!wanted(frame)) continue;
        hessian(robot, q, frame, aws, aws.H, options.order);
        report.entries.push_back(
            detail::make_entry("hessian", frame, options.order, aws.H,
                               finite_difference_hessian(robot, q, frame, report.steps, options.order), tol_columns));
      }
    } else {
      report.notes.push_back("jacobian_dot and hessian not checked: the robot has mimic joints");
    }
  } else {
    const Eigen::VectorXd q_copy = q;
    if (options.jacobian) {
      const Eigen::MatrixXd J = detail::checked_user_matrix(options.jacobian(q_copy), 6, n, "jacobian(q)");
      identify = !options.frame.has_value();
      for (Frame frame : frames) {
        for (Order order : {Order::WV, Order::VW}) {
          if (!identify && (frame != *options.frame || order != options.order)) continue;
          report.entries.push_back(
              detail::make_entry("jacobian", frame, order, J, reference(frame, order), tol_columns));
          if (report.entries.back().passed) report.matches.emplace_back(frame, order);
        }
      }
    }
    if ((options.jacobian_dot || options.hessian) && !options.frame) {
      throw Error(diffkin::errc::unknown_frame,
                  "frame: checking a user jacobian_dot or hessian needs the frame it claims (\"space\", \"body\" "
                  "or \"hybrid\")");
    }
    if (options.jacobian_dot) {
      const Eigen::MatrixXd Jdot =
          detail::checked_user_matrix(options.jacobian_dot(q_copy, report.qdot), 6, n, "jacobian_dot(q, qdot)");
      report.entries.push_back(
          detail::make_entry("jacobian_dot", *options.frame, options.order, Jdot,
                             finite_difference_jacobian_dot(robot, q, report.qdot, *options.frame,
                                                            report.jacobian_dot_step, options.order),
                             tol_dot));
    }
    if (options.hessian) {
      const Eigen::MatrixXd H =
          detail::checked_user_matrix(options.hessian(q_copy), 6, Eigen::Index(n) * n, "hessian(q)");
      report.entries.push_back(detail::make_entry(
          "hessian", *options.frame, options.order, H,
          finite_difference_hessian(robot, q, *options.frame, report.steps, options.order), tol_columns));
    }
  }
  report.passed = true;
  bool any_jacobian = false;
  for (const CheckEntry& e : report.entries) {
    if (identify && e.quantity == "jacobian") {
      any_jacobian = any_jacobian || e.passed;
    } else if (!e.passed) {
      report.passed = false;
    }
  }
  if (identify && !any_jacobian) report.passed = false;
  return report;
}

}  // namespace analysis
}  // namespace diffkin
