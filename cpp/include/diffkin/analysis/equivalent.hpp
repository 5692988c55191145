// diffkin::analysis: equivalent, whether two descriptions are the same robot (T and the
// three Jacobians compared at sampled configurations, with fitted base and tool offsets).
// Formulas: docs/analysis.md.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../error.hpp"
#include "../jacobian.hpp"
#include "../robot.hpp"
#include "../se3.hpp"
#include "../so3.hpp"
#include "../types.hpp"
#include "detail/common.hpp"
#include "finite_differences.hpp"
#include "task.hpp"

namespace diffkin {
namespace analysis {

struct EquivalenceOptions {
  int samples = 100;           ///< configurations compared, at least 1
  bool base_offset = false;    ///< allow T_b(q) = X T_a(q) Y with a constant base offset X
  bool tool_offset = false;    ///< ... and a constant tool offset Y
  std::uint64_t seed = 0;
  double tolerance = 1e-9;     ///< largest entrywise difference of T and of every Jacobian
  Eigen::MatrixXd limits;      ///< n x 2 sampling limits (sampling_limits); empty: defaults
};

/// The result of equivalent(): the largest entrywise difference over the samples of each
/// quantity ("T", "J_space", "J_body", "J_hybrid"), the configuration where the difference
/// was largest, and the fitted offsets (identity unless allowed), with T_b = X T_a Y.
struct EquivalenceReport {
  bool equivalent = false;
  std::string reason;
  int samples = 0;
  double tolerance = 0.0;
  Eigen::VectorXd worst_q;
  double worst_error = 0.0;
  std::vector<std::pair<std::string, double>> errors;
  Eigen::Matrix4d base_offset = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d tool_offset = Eigen::Matrix4d::Identity();

  std::string to_string() const {
    std::ostringstream out;
    out << "diffkin equivalent: " << (equivalent ? "EQUIVALENT" : "NOT EQUIVALENT");
    if (!reason.empty()) out << " (" << reason << ")";
    out << "\n";
    for (const auto& [name, error] : errors) out << "  max |" << name << " difference| = " << error << "\n";
    if (worst_q.size()) out << "  worst q = " << detail::vector_string(worst_q, 6) << "\n";
    return out.str();
  }
};

namespace detail {

/// The rotation R minimising sum |R a_i - b_i|^2 (Kabsch); `rank` receives the rank of the
/// cross-covariance (1 when every pair is parallel: R is then free about `axis`, the
/// direction of the b_i).
inline Eigen::Matrix3d kabsch(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b, int& rank, Eigen::Vector3d& axis) {
  const Eigen::Matrix3d C = b * a.transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  rank = s[0] <= 0.0 ? 0 : (s[1] > 1e-9 * s[0] ? 2 : 1);
  axis = svd.matrixU().col(0);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

inline Eigen::Matrix4d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = p;
  return T;
}

/// Fits T_b(q) = X T_a(q) Y over the samples: Y from the body Jacobians (Jb_b = Ad_{Y^-1} Jb_a,
/// Kabsch on the joint directions, then the translation by least squares, several starts
/// about the axis when all joint directions are parallel), X from the first sample, both
/// refined by Gauss-Newton on log(X T_a Y T_b^-1).
inline void fit_both_offsets(const std::vector<Eigen::Matrix4d>& T_a, const std::vector<Eigen::Matrix4d>& T_b,
                             const std::vector<Matrix6Xd>& Jb_a, const std::vector<Matrix6Xd>& Jb_b, Eigen::Matrix4d& X,
                             Eigen::Matrix4d& Y) {
  std::vector<Eigen::Vector3d> from, to;
  for (std::size_t s = 0; s < Jb_a.size(); ++s) {
    for (Eigen::Index i = 0; i < Jb_a[s].cols(); ++i) {
      const bool turns = Jb_a[s].col(i).segment<3>(ANGULAR).norm() > 0.5;
      from.push_back(Jb_a[s].col(i).segment<3>(turns ? ANGULAR : LINEAR));
      to.push_back(Jb_b[s].col(i).segment<3>(turns ? ANGULAR : LINEAR));
    }
  }
  Eigen::Matrix3Xd a(3, from.size()), b(3, to.size());
  for (std::size_t i = 0; i < from.size(); ++i) {
    a.col(i) = from[i];
    b.col(i) = to[i];
  }
  int rank = 0;
  Eigen::Vector3d axis;
  const Eigen::Matrix3d R0 = kabsch(a, b, rank, axis);
  const int starts = rank == 1 ? 12 : 1;
  const std::size_t fit_samples = std::min<std::size_t>(T_a.size(), 20);
  double best = std::numeric_limits<double>::infinity();
  for (int start = 0; start < starts; ++start) {
    // G = Y^-1 = (Rg, tg): w_b = Rg w_a, v_b = tg x (Rg w_a) + Rg v_a.
    const Eigen::Matrix3d Rg = Eigen::AngleAxisd(2.0 * kPi * start / starts, axis).toRotationMatrix() * R0;
    std::vector<Eigen::Matrix3d> blocks;
    std::vector<Eigen::Vector3d> rhs;
    for (std::size_t s = 0; s < Jb_a.size(); ++s) {
      for (Eigen::Index i = 0; i < Jb_a[s].cols(); ++i) {
        const Eigen::Vector3d w = Rg * Jb_a[s].col(i).segment<3>(ANGULAR);
        if (w.norm() <= 0.5) continue;
        blocks.push_back(-so3::hat(w));
        rhs.push_back(Jb_b[s].col(i).segment<3>(LINEAR) - Rg * Jb_a[s].col(i).segment<3>(LINEAR));
      }
    }
    Eigen::Vector3d tg = Eigen::Vector3d::Zero();
    if (!blocks.empty()) {
      Eigen::MatrixXd A(3 * blocks.size(), 3);
      Eigen::VectorXd r(3 * blocks.size());
      for (std::size_t i = 0; i < blocks.size(); ++i) {
        A.middleRows(3 * i, 3) = blocks[i];
        r.segment(3 * i, 3) = rhs[i];
      }
      tg = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(r);
    }
    Eigen::Matrix4d Yc = se3::inverse(pose(Rg, tg));
    Eigen::Matrix4d Xc = T_b[0] * se3::inverse(Yc) * se3::inverse(T_a[0]);
    double residual = 0.0;
    for (int iteration = 0; iteration < 40; ++iteration) {
      Eigen::MatrixXd A(6 * fit_samples, 12);
      Eigen::VectorXd r(6 * fit_samples);
      for (std::size_t s = 0; s < fit_samples; ++s) {
        const Eigen::Matrix4d E = Xc * T_a[s] * Yc * se3::inverse(T_b[s]);
        r.segment<6>(6 * s) = se3::log(E);
        A.block<6, 6>(6 * s, 0) = Matrix6d::Identity();
        A.block<6, 6>(6 * s, 6) = se3::adjoint(E) * se3::adjoint(T_b[s]);
      }
      residual = r.cwiseAbs().maxCoeff();
      const Eigen::VectorXd delta = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(-r);
      Xc = se3::exp(delta.head<6>()) * Xc;
      Yc = Yc * se3::exp(delta.tail<6>());
      if (delta.norm() < 1e-15) break;
    }
    if (residual < best) {
      best = residual;
      X = Xc;
      Y = Yc;
    }
  }
}

}  // namespace detail

/// Whether robots a and b are the same robot: T and the three Jacobians agree within
/// options.tolerance at options.samples configurations drawn within the limits of a (the
/// first configurations of random_configuration's stream). With base_offset and/or
/// tool_offset it first fits constant offsets with T_b(q) = X T_a(q) Y and compares
/// X T_a Y, Ad_X Js_a, Ad_{Y^-1} Jb_a and the hybrid Jacobian of X T_a Y. Robots with a
/// different number of joints are not equivalent (reason says why); no error.
/// Throws Error(out_of_range: samples < 1 or tolerance <= 0; wrong_shape: limits).
inline EquivalenceReport equivalent(const Robot& a, const Robot& b,
                                    const EquivalenceOptions& options = EquivalenceOptions()) {
  if (options.samples < 1) {
    throw Error(errc::out_of_range, "samples: expected at least 1, got " + std::to_string(options.samples));
  }
  detail::check_positive(options.tolerance, "tolerance");
  EquivalenceReport report;
  report.samples = options.samples;
  report.tolerance = options.tolerance;
  const int n = a.dof();
  if (b.dof() != n) {
    report.reason = "a has " + std::to_string(n) + " joint variables, b has " + std::to_string(b.dof());
    return report;
  }
  const Eigen::MatrixXd box = sampling_limits(a, options.limits);
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Workspace ws_a(a), ws_b(b);
  std::vector<Eigen::VectorXd> qs;
  std::vector<Eigen::Matrix4d> T_a, T_b;
  std::vector<Matrix6Xd> Js_a, Jb_a, Js_b, Jb_b, Jh_b;
  Matrix6Xd J(6, n);
  for (int s = 0; s < options.samples; ++s) {
    Eigen::VectorXd q(n);
    for (int k = 0; k < n; ++k) q[k] = box(k, 0) + unit(rng) * (box(k, 1) - box(k, 0));
    qs.push_back(q);
    T_a.push_back(a.fk(q, ws_a));
    T_b.push_back(b.fk(q, ws_b));
    a.jacobian(q, Frame::Space, ws_a, J);
    Js_a.push_back(J);
    a.jacobian(q, Frame::Body, ws_a, J);
    Jb_a.push_back(J);
    b.jacobian(q, Frame::Space, ws_b, J);
    Js_b.push_back(J);
    b.jacobian(q, Frame::Body, ws_b, J);
    Jb_b.push_back(J);
    b.jacobian(q, Frame::Hybrid, ws_b, J);
    Jh_b.push_back(J);
  }
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity(), Y = Eigen::Matrix4d::Identity();
  if (options.base_offset && options.tool_offset) {
    detail::fit_both_offsets(T_a, T_b, Jb_a, Jb_b, X, Y);
  } else if (options.base_offset) {
    X = T_b[0] * se3::inverse(T_a[0]);
  } else if (options.tool_offset) {
    Y = se3::inverse(T_a[0]) * T_b[0];
  }
  report.base_offset = X;
  report.tool_offset = Y;
  const Matrix6d Ad_X = se3::adjoint(X), Ad_Y_inv = se3::adjoint(se3::inverse(Y));
  double worst[4] = {0.0, 0.0, 0.0, 0.0};
  for (int s = 0; s < options.samples; ++s) {
    const Eigen::Matrix4d T = X * T_a[s] * Y;
    const Matrix6Xd Js = Ad_X * Js_a[s];
    const double e[4] = {(T - T_b[s]).cwiseAbs().maxCoeff(), (Js - Js_b[s]).cwiseAbs().maxCoeff(),
                         (Ad_Y_inv * Jb_a[s] - Jb_b[s]).cwiseAbs().maxCoeff(),
                         (jacobian::space_to_hybrid(Js, T.topRightCorner<3, 1>()) - Jh_b[s]).cwiseAbs().maxCoeff()};
    double sample_worst = 0.0;
    for (int i = 0; i < 4; ++i) {
      worst[i] = std::max(worst[i], e[i]);
      sample_worst = std::max(sample_worst, e[i]);
    }
    if (s == 0 || sample_worst > report.worst_error || std::isnan(sample_worst)) {
      report.worst_error = std::isnan(sample_worst) ? std::numeric_limits<double>::infinity() : sample_worst;
      report.worst_q = qs[s];
    }
  }
  const char* names[4] = {"T", "J_space", "J_body", "J_hybrid"};
  for (int i = 0; i < 4; ++i) report.errors.emplace_back(names[i], worst[i]);
  report.equivalent = report.worst_error <= options.tolerance;
  if (!report.equivalent) {
    std::ostringstream msg;
    msg << "they differ by up to " << report.worst_error << " (tolerance " << options.tolerance << ")";
    report.reason = msg.str();
  }
  return report;
}

}  // namespace analysis
}  // namespace diffkin
