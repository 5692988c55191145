// diffkin::Robot: an immutable serial chain, its forward kinematics and its Jacobians.
// Conventions (twist order, frames, DH, the canonical chain): spec/CONVENTIONS.md.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "dh.hpp"
#include "joint.hpp"
#include "poe.hpp"
#include "se3.hpp"

namespace diffkin {

/// The frame of a Jacobian (spec/CONVENTIONS.md §4).
enum class Frame { Space, Body, Hybrid };

/// The order of a twist's halves: WV = (omega, v), VW = (v, omega).
enum class Order { WV, VW };

class Robot;

/// Per-evaluation buffers for one Robot, reused across calls so that fk and jacobian
/// allocate nothing. One Workspace belongs to one thread at a time.
class Workspace {
 public:
  explicit Workspace(const Robot& robot);

  /// The number of joints this workspace was made for.
  int dof() const { return static_cast<int>(axes_w_.cols()); }

 private:
  friend class Robot;
  Eigen::Matrix<double, 3, Eigen::Dynamic> axes_w_;     // z of joint frame i, world coordinates
  Eigen::Matrix<double, 3, Eigen::Dynamic> origins_w_;  // origin of joint frame i, world coordinates
};

/// An immutable serial manipulator, compiled from any description into the canonical chain
/// T(q) = F_1 J_1(q_1) ... F_n J_n(q_n) F_{n+1} (spec/CONVENTIONS.md §6.3). Safe to share
/// between threads; every evaluation takes the caller's Workspace.
class Robot {
 public:
  /// A robot from DH rows (angles in radians) in the given convention, with optional base
  /// and tool: T = base A_1 ... A_n tool. Throws Error (non_finite, unknown_joint_type,
  /// not_rigid, empty_chain) naming the field, e.g. "dh.joints[2].alpha".
  static Robot from_dh(const std::vector<DHJoint>& joints, DHConvention convention,
                       const Eigen::Matrix4d& base = Eigen::Matrix4d::Identity(),
                       const Eigen::Matrix4d& tool = Eigen::Matrix4d::Identity()) {
    if (joints.empty()) throw Error(errc::empty_chain, "dh.joints: a robot needs at least one joint");
    se3::check_rigid(base, "base");
    se3::check_rigid(tool, "tool");
    Robot robot;
    robot.base_ = base;
    robot.tool_ = tool;
    const int n = static_cast<int>(joints.size());
    std::vector<Eigen::Isometry3d> C(n);
    for (int i = 0; i < n; ++i) {
      const DHJoint& row = joints[i];
      const std::string where = "dh.joints[" + std::to_string(i) + "]";
      const std::pair<const char*, double> fields[] = {
          {"a", row.a}, {"alpha", row.alpha}, {"d", row.d}, {"theta", row.theta}};
      for (const auto& [field, value] : fields) {
        if (!std::isfinite(value)) {
          throw Error(errc::non_finite, where + "." + field + ": expected a finite number");
        }
      }
      if (row.type == JointType::Screw) {
        throw Error(errc::unknown_joint_type,
                    where + ".type: a DH joint is revolute or prismatic, got screw");
      }
      C[i] = dh::fixed_transform(row, convention);
    }
    const Eigen::Isometry3d T_base(base);
    const Eigen::Isometry3d T_tool(tool);
    for (int i = 0; i < n; ++i) {
      Link link;
      link.type = joints[i].type;
      link.pitch = 0.0;
      if (convention == DHConvention::Standard) {
        link.F = i == 0 ? T_base : C[i - 1];
        link.L = C[i];
      } else {
        link.F = i == 0 ? T_base * C[0] : C[i];
        link.L = Eigen::Isometry3d::Identity();
      }
      robot.links_.push_back(link);
    }
    robot.F_end_ = convention == DHConvention::Standard ? C[n - 1] * T_tool : T_tool;
    return robot;
  }

  /// A robot from n screws (rows (omega, v)) and the home pose M, in space or body form
  /// (spec/CONVENTIONS.md §6.1), with optional base and tool: T = base T_poe(q) tool.
  /// Throws Error (non_finite, bad_screw_axis, bad_prismatic_axis, not_rigid, empty_chain)
  /// naming the field, e.g. "poe.screws[1]".
  static Robot from_poe(const Screws& screws, const Eigen::Matrix4d& M, PoeForm form,
                        const Eigen::Matrix4d& base = Eigen::Matrix4d::Identity(),
                        const Eigen::Matrix4d& tool = Eigen::Matrix4d::Identity()) {
    if (screws.rows() == 0) throw Error(errc::empty_chain, "poe.screws: a robot needs at least one joint");
    se3::check_rigid(M, "poe.M");
    se3::check_rigid(base, "base");
    se3::check_rigid(tool, "tool");
    Robot robot;
    robot.base_ = base;
    robot.tool_ = tool;
    const Eigen::Isometry3d T_b_M(M);
    Eigen::Isometry3d G_prev = Eigen::Isometry3d::Identity();  // world pose of the previous joint frame
    for (Eigen::Index i = 0; i < screws.rows(); ++i) {
      const ScrewAxis axis = classify_screw(screws.row(i).transpose(),
                                            "poe.screws[" + std::to_string(i) + "]");
      // The axis in base coordinates: body screws are given in the home end-effector frame.
      const Eigen::Vector3d direction_b =
          form == PoeForm::Space ? axis.direction : Eigen::Vector3d(T_b_M.linear() * axis.direction);
      const Eigen::Vector3d point_b = form == PoeForm::Space ? axis.point : Eigen::Vector3d(T_b_M * axis.point);
      const Eigen::Isometry3d G = Eigen::Isometry3d(base) * frame_on_axis(direction_b, point_b);
      robot.links_.push_back({G_prev.inverse() * G, Eigen::Isometry3d::Identity(), axis.type, axis.pitch});
      G_prev = G;
    }
    robot.F_end_ = G_prev.inverse() * Eigen::Isometry3d(base) * T_b_M * Eigen::Isometry3d(tool);
    return robot;
  }

  /// The number of joints n.
  int dof() const { return static_cast<int>(links_.size()); }

  /// The robot's name ("" when none was given).
  const std::string& name() const { return name_; }

  /// A copy of this robot with another name.
  Robot with_name(std::string name) const {
    Robot copy = *this;
    copy.name_ = std::move(name);
    return copy;
  }

  /// The base transform T_w_base and the tool transform (identity when none was given).
  const Eigen::Matrix4d& base() const { return base_; }
  const Eigen::Matrix4d& tool() const { return tool_; }

  /// Joint i's type and pitch (m/rad; 0 unless Screw), i in [0, dof).
  JointType joint_type(int i) const { return links_.at(i).type; }
  double pitch(int i) const { return links_.at(i).pitch; }

  /// The end-effector pose T_w_e(q), 4x4. q: dof joint values (rad, m for prismatic).
  /// Allocation-free. Throws Error(q_shape, non_finite, wrong_shape).
  Eigen::Matrix4d fk(const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws) const {
    check_input(q, ws);
    return forward(q, ws).matrix();
  }

  /// The base and the n link frames in world coordinates, n + 1 poses
  /// (spec/CONVENTIONS.md §6.4). Allocates the returned vector.
  std::vector<Eigen::Matrix4d> frames(const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws) const {
    check_input(q, ws);
    std::vector<Eigen::Matrix4d> out;
    out.reserve(links_.size() + 1);
    out.push_back(base_);
    Eigen::Isometry3d T_w_j = Eigen::Isometry3d::Identity();
    for (int i = 0; i < dof(); ++i) {
      T_w_j = T_w_j * links_[i].F;
      apply_joint(links_[i], q[i], T_w_j);
      out.push_back((T_w_j * links_[i].L).matrix());
    }
    return out;
  }

  /// The 6 x n geometric Jacobian in `frame` (Space: Js, Body: Jb, Hybrid: world-aligned at
  /// the end effector; spec/CONVENTIONS.md §4), rows in `order`, written into J (6 x dof,
  /// any Eigen dense expression that can be written to, e.g. a Matrix<double, 6, Dynamic>
  /// or a row-major Map). Columns per radian (per metre for prismatic joints).
  /// Allocation-free. Throws Error(q_shape, non_finite, wrong_shape).
  template <class Derived>
  void jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame, Workspace& ws,
                const Eigen::MatrixBase<Derived>& J_out, Order order = Order::WV) const {
    check_input(q, ws);
    auto& J = const_cast<Eigen::MatrixBase<Derived>&>(J_out);
    if (J.rows() != 6 || J.cols() != dof()) {
      std::ostringstream msg;
      msg << "jacobian output: expected a 6 x " << dof() << " matrix, got " << J.rows() << " x " << J.cols();
      throw Error(errc::wrong_shape, msg.str());
    }
    const Eigen::Isometry3d T_w_e = forward(q, ws);
    const Eigen::Vector3d p = T_w_e.translation();
    const Eigen::Matrix3d R_e_w = T_w_e.linear().transpose();
    const int row_w = order == Order::WV ? ANGULAR : LINEAR;
    const int row_v = order == Order::WV ? LINEAR : ANGULAR;
    for (int i = 0; i < dof(); ++i) {
      const Eigen::Vector3d z = ws.axes_w_.col(i);
      const Eigen::Vector3d o = ws.origins_w_.col(i);
      Eigen::Vector3d w, v;
      if (links_[i].type == JointType::Prismatic) {
        w.setZero();
        v = z;
      } else {
        w = z;
        v = (frame == Frame::Space ? o.cross(z) : z.cross(p - o)) + links_[i].pitch * z;
      }
      if (frame == Frame::Body) {
        w = R_e_w * w;
        v = R_e_w * v;
      }
      J.template block<3, 1>(row_w, i) = w;
      J.template block<3, 1>(row_v, i) = v;
    }
  }

  /// The screws of this robot at home, one row (omega, v) each: in the base frame (Space)
  /// or in the home end-effector frame before the tool (Body).
  Screws screws(PoeForm form) const {
    Screws S(dof(), 6);
    Eigen::Isometry3d G = Eigen::Isometry3d(se3::inverse(base_));
    for (int i = 0; i < dof(); ++i) {
      G = G * links_[i].F;
      Vector6d local = Vector6d::Zero();
      if (links_[i].type == JointType::Prismatic) {
        local[LINEAR + 2] = 1.0;
      } else {
        local[ANGULAR + 2] = 1.0;
        local[LINEAR + 2] = links_[i].pitch;
      }
      S.row(i) = (se3::adjoint(G.matrix()) * local).transpose();
    }
    return form == PoeForm::Space ? S : poe::space_to_body(S, home());
  }

  /// The home pose M of the PoE form: T(0) = base M tool.
  Eigen::Matrix4d home() const {
    Eigen::Isometry3d T = Eigen::Isometry3d(se3::inverse(base_));
    for (const Link& link : links_) T = T * link.F;
    return (T * F_end_ * Eigen::Isometry3d(se3::inverse(tool_))).matrix();
  }

  /// The same robot described by PoE screws in the given form, with the same base and tool.
  Robot to_poe(PoeForm form) const {
    return from_poe(screws(form), home(), form, base_, tool_).with_name(name_);
  }

 private:
  struct Link {
    Eigen::Isometry3d F;  // fixed transform from the previous joint frame to this joint frame
    Eigen::Isometry3d L;  // this joint frame to link frame i (spec/CONVENTIONS.md §6.4)
    JointType type;
    double pitch;
  };

  Robot() = default;

  /// A frame with z along the unit `direction` and origin at `point`.
  static Eigen::Isometry3d frame_on_axis(const Eigen::Vector3d& direction, const Eigen::Vector3d& point) {
    const Eigen::Vector3d z = direction.normalized();
    const Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d x = (helper - helper.dot(z) * z).normalized();
    Eigen::Isometry3d G = Eigen::Isometry3d::Identity();
    G.linear() << x, z.cross(x), z;
    G.translation() = point;
    return G;
  }

  /// T <- T J(q): a turn of q about the local z axis (with its pitch), or a slide along it.
  static void apply_joint(const Link& link, double q, Eigen::Isometry3d& T) {
    auto R = T.linear();
    if (link.type == JointType::Prismatic) {
      T.translation() += q * R.col(2);
      return;
    }
    const double c = std::cos(q), s = std::sin(q);
    const Eigen::Vector3d x = R.col(0);
    R.col(0) = c * x + s * R.col(1);
    R.col(1) = c * R.col(1) - s * x;
    if (link.type == JointType::Screw) T.translation() += link.pitch * q * R.col(2);
  }

  void check_input(const Eigen::Ref<const Eigen::VectorXd>& q, const Workspace& ws) const {
    if (q.size() != dof()) {
      std::ostringstream msg;
      msg << "q: expected " << dof() << " joint values, got " << q.size();
      throw Error(errc::q_shape, msg.str());
    }
    for (int i = 0; i < dof(); ++i) {
      if (!std::isfinite(q[i])) {
        std::ostringstream msg;
        msg << "q[" << i << "]: expected a finite joint value, got " << q[i];
        throw Error(errc::non_finite, msg.str());
      }
    }
    if (ws.dof() != dof()) {
      std::ostringstream msg;
      msg << "workspace: made for a robot with " << ws.dof() << " joints, this robot has " << dof();
      throw Error(errc::wrong_shape, msg.str());
    }
  }

  /// Walks the chain at q, storing each joint axis and origin in ws; returns T_w_e.
  Eigen::Isometry3d forward(const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws) const {
    Eigen::Isometry3d T_w_j = Eigen::Isometry3d::Identity();
    for (int i = 0; i < dof(); ++i) {
      T_w_j = T_w_j * links_[i].F;
      ws.axes_w_.col(i) = T_w_j.linear().col(2);
      ws.origins_w_.col(i) = T_w_j.translation();
      apply_joint(links_[i], q[i], T_w_j);
    }
    return T_w_j * F_end_;
  }

  std::vector<Link> links_;
  Eigen::Isometry3d F_end_ = Eigen::Isometry3d::Identity();
  Eigen::Matrix4d base_ = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d tool_ = Eigen::Matrix4d::Identity();
  std::string name_;
};

inline Workspace::Workspace(const Robot& robot)
    : axes_w_(3, robot.dof()), origins_w_(3, robot.dof()) {}

}  // namespace diffkin
