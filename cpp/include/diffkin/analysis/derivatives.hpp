// diffkin::analysis: the Jacobian's time derivative (jacobian_dot) and the kinematic Hessian
// (hessian), in closed form in the three frames. Formulas: docs/analysis.md.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "../robot.hpp"
#include "../se3.hpp"
#include "../types.hpp"
#include "detail/common.hpp"
#include "task.hpp"

namespace diffkin {
namespace analysis {

namespace detail {

/// ad(A) B = [A, B] for twists in order wv: (wA x wB, vA x wB + wA x vB).
inline Vector6d ad_times(const Vector6d& A, const Vector6d& B) {
  Vector6d out;
  const Eigen::Vector3d wA = A.segment<3>(ANGULAR), vA = A.segment<3>(LINEAR);
  const Eigen::Vector3d wB = B.segment<3>(ANGULAR), vB = B.segment<3>(LINEAR);
  out.segment<3>(ANGULAR) = wA.cross(wB);
  out.segment<3>(LINEAR) = vA.cross(wB) + wA.cross(vB);
  return out;
}

}  // namespace detail

/// dJ/dt at (q, qdot) in `frame`, rows in `order`, written into out (6 x n), in closed form
/// (Park 1994; Lynch and Park 2017, §5.1; docs/analysis.md):
///   space   dJs_i/dt = ad(sum_{k<i} Js_k qdot_k) Js_i
///   body    dJb_i/dt = ad(Jb_i) sum_{k>i} Jb_k qdot_k
///   hybrid  dJh/dt = [[I, 0], [-[p], I]] dJs/dt + [[0, 0], [-[pdot], 0]] Js,  pdot = Jh_v qdot
/// with ad(w, v) = [[ [w], 0 ], [ [v], [w] ]]. Units: the Jacobian's per second (qdot in
/// rad/s or m/s). Allocation-free.
/// Throws Error(q_shape, non_finite: q or qdot; wrong_shape: out or ws; mimic_unsupported).
template <class Derived>
void jacobian_dot(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& qdot, Frame frame, AnalysisWorkspace& ws,
                  const Eigen::MatrixBase<Derived>& out_, Order order = Order::WV) {
  auto& out = const_cast<Eigen::MatrixBase<Derived>&>(out_);
  const int n = robot.dof();
  detail::check_workspace(robot, ws);
  detail::check_joint_vector(q, n, "q");
  detail::check_joint_vector(qdot, n, "qdot");
  detail::check_shape(out.rows(), out.cols(), 6, n, "jacobian_dot output");
  detail::check_independent(ws, "jacobian_dot");
  if (frame == Frame::Body) {
    robot.jacobian(q, Frame::Body, ws.kinematics, out);
    Vector6d later = Vector6d::Zero();  // sum_{k>i} Jb_k qdot_k
    for (int i = n - 1; i >= 0; --i) {
      const Vector6d Jb_i = out.col(i);
      out.col(i) = detail::ad_times(Jb_i, later);
      later += Jb_i * qdot[i];
    }
  } else {
    robot.jacobian(q, Frame::Space, ws.kinematics, out);
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), pdot = Eigen::Vector3d::Zero();
    if (frame == Frame::Hybrid) {
      p = robot.fk(q, ws.kinematics).topRightCorner<3, 1>();
      Vector6d V_space = Vector6d::Zero();
      for (int i = 0; i < n; ++i) V_space += out.col(i) * qdot[i];
      pdot = V_space.segment<3>(LINEAR) - p.cross(V_space.segment<3>(ANGULAR));
    }
    Vector6d earlier = Vector6d::Zero();  // sum_{k<i} Js_k qdot_k
    for (int i = 0; i < n; ++i) {
      const Vector6d Js_i = out.col(i);
      Vector6d d = detail::ad_times(earlier, Js_i);
      if (frame == Frame::Hybrid) {
        d.segment<3>(LINEAR) += -p.cross(d.segment<3>(ANGULAR)) + Eigen::Vector3d(Js_i.segment<3>(ANGULAR)).cross(pdot);
      }
      out.col(i) = d;
      earlier += Js_i * qdot[i];
    }
  }
  if (order == Order::VW) detail::swap_halves_in_place(out);
}

/// jacobian_dot into a new 6 x n matrix.
inline Matrix6Xd jacobian_dot(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& qdot, Frame frame, Order order = Order::WV) {
  AnalysisWorkspace ws(robot);
  Matrix6Xd out(6, robot.dof());
  jacobian_dot(robot, q, qdot, frame, ws, out, order);
  return out;
}

/// The kinematic Hessian in `frame`, rows in `order`: out is 6 x n^2 and its k-th 6 x n
/// block, out.middleCols(k * n, n), is H[k] = dJ/dq_k, so that column i of block k is
/// d(J_i)/dq_k and dJ/dt = sum_k H[k] qdot_k. In closed form (docs/analysis.md):
///   space   dJs_i/dq_k = ad(Js_k) Js_i for k < i, else 0
///   body    dJb_i/dq_k = ad(Jb_i) Jb_k for k > i, else 0
///   hybrid  dJh_i/dq_k = [[I, 0], [-[p], I]] dJs_i/dq_k + (0, w_i x v_k) with (w_i, v_k) from Jh
/// Allocation-free. Throws Error(q_shape, non_finite, wrong_shape, mimic_unsupported).
template <class Derived>
void hessian(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame, AnalysisWorkspace& ws,
             const Eigen::MatrixBase<Derived>& out_, Order order = Order::WV) {
  auto& out = const_cast<Eigen::MatrixBase<Derived>&>(out_);
  const int n = robot.dof();
  detail::check_workspace(robot, ws);
  detail::check_joint_vector(q, n, "q");
  detail::check_shape(out.rows(), out.cols(), 6, Eigen::Index(n) * n, "hessian output");
  detail::check_independent(ws, "hessian");
  if (frame == Frame::Body) {
    // Block 0 (dJb/dq_0) is zero: it holds Jb until the end.
    robot.jacobian(q, Frame::Body, ws.kinematics, out.middleCols(0, n));
    for (int k = 1; k < n; ++k) {
      for (int i = 0; i < n; ++i) {
        out.col(k * n + i) = i < k ? detail::ad_times(out.col(i), out.col(k)) : Vector6d::Zero();
      }
    }
    out.middleCols(0, n).setZero();
  } else {
    // Block n-1 holds Js: dJs/dq_{n-1} is zero, and the hybrid block n-1 needs only Js.
    const Eigen::Index last = Eigen::Index(n - 1) * n;
    robot.jacobian(q, Frame::Space, ws.kinematics, out.middleCols(last, n));
    const bool hybrid = frame == Frame::Hybrid;
    const Eigen::Vector3d p =
        hybrid ? Eigen::Vector3d(robot.fk(q, ws.kinematics).topRightCorner<3, 1>()) : Eigen::Vector3d::Zero();
    for (int k = 0; k + 1 < n; ++k) {
      const Vector6d Js_k = out.col(last + k);
      const Eigen::Vector3d v_k = Js_k.segment<3>(LINEAR) - p.cross(Js_k.segment<3>(ANGULAR));  // hybrid
      for (int i = 0; i < n; ++i) {
        const Vector6d Js_i = out.col(last + i);
        Vector6d d = k < i ? detail::ad_times(Js_k, Js_i) : Vector6d::Zero();
        if (hybrid) {
          d.segment<3>(LINEAR) +=
              -p.cross(d.segment<3>(ANGULAR)) + Eigen::Vector3d(Js_i.segment<3>(ANGULAR)).cross(v_k);
        }
        out.col(k * n + i) = d;
      }
    }
    if (hybrid) {
      const Vector6d Js_last = out.col(last + n - 1);
      const Eigen::Vector3d v_last = Js_last.segment<3>(LINEAR) - p.cross(Js_last.segment<3>(ANGULAR));
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d w_i = out.col(last + i).template segment<3>(ANGULAR);
        out.col(last + i).setZero();
        out.col(last + i).template segment<3>(LINEAR) = w_i.cross(v_last);
      }
    } else {
      out.middleCols(last, n).setZero();
    }
  }
  if (order == Order::VW) detail::swap_halves_in_place(out);
}

/// The kinematic Hessian as n matrices 6 x n, H[k] = dJ/dq_k (see the allocation-free form);
/// allocates the returned vector.
inline std::vector<Matrix6Xd> hessian(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame,
                                      AnalysisWorkspace& ws, Order order = Order::WV) {
  const int n = robot.dof();
  hessian(robot, q, frame, ws, ws.H, order);
  std::vector<Matrix6Xd> H;
  for (int k = 0; k < n; ++k) H.emplace_back(ws.H.middleCols(Eigen::Index(k) * n, n));
  return H;
}

/// The kinematic Hessian as n matrices 6 x n, H[k] = dJ/dq_k, with its own workspace.
inline std::vector<Matrix6Xd> hessian(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame,
                                      Order order = Order::WV) {
  AnalysisWorkspace ws(robot);
  return hessian(robot, q, frame, ws, order);
}

}  // namespace analysis
}  // namespace diffkin
