// diffkin::kernel: the compiled chain and the plan of its walk, made once per Robot by
// plan_batch_walk and read by every SIMD level's walk (kernel/walk.inl). Robot uses it;
// users call Robot's methods.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <utility>
#include <vector>

namespace diffkin {
namespace kernel {

/// A pose of scalar type T: rotation columns x, y, z and origin p, each (x, y, z).
template <class T>
struct Pose {
  T R[9];  // column-major: R[3 * col + row]
  T p[3];
};

/// Stores a pose as a row-major 4 x 4 matrix.
inline void store_pose(const Pose<double>& E, double* T) {
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) T[4 * row + col] = E.R[3 * col + row];
    T[4 * row + 3] = E.p[row];
  }
  T[12] = T[13] = T[14] = 0.0;
  T[15] = 1.0;
}

/// One step of the batched walk (plan_batch_walk): the link before joint i, either
/// Tx(a) Rx(alpha) or, where that form does not hold to rounding, a general rigid G; then
/// joint i's motion Rz(theta0 + angle) Tz(d0 + shift).
struct BatchLink {
  /// What the walk does at this link, in this order (bits of `steps`, made by plan_batch_walk
  /// from the fields below and the joint's kind): one test of a bit each, where comparing the
  /// fields themselves would take several instructions a link in the batched kernel's loop.
  enum Step : unsigned {
    kGeneral = 1u << 0,       // A <- A G
    kSlideX = 1u << 1,        // p += a x
    kQuarterPlus = 1u << 2,   // alpha = +pi/2: y' = z, z' = -y
    kQuarterMinus = 1u << 3,  // alpha = -pi/2: y' = -z, z' = y
    kTurnX = 1u << 4,         // any other alpha but 0
    kTurnJoint = 1u << 5,     // Rz(theta0 + q): revolute and screw joints
    kTurnFixed = 1u << 6,     // Rz(theta0): a prismatic joint's offset
    kSlideFixed = 1u << 7,    // p += d0 z: a revolute joint's offset
    kSlideJoint = 1u << 8,    // p += (d0 + q) z: prismatic
    kSlideScrew = 1u << 9,    // p += (d0 + pitch q) z: screw
  };
  unsigned steps = 0;
  bool general = false;
  double a = 0.0, cos_alpha = 1.0, sin_alpha = 0.0;
  Eigen::Matrix4d G = Eigen::Matrix4d::Identity();
  double theta0 = 0.0, cos_theta0 = 1.0, sin_theta0 = 0.0, d0 = 0.0;
};

/// The compiled chain T(q) = F_1 J_1(q_1) ... F_n J_n(q_n) F_end as the walk takes it,
/// T(q) = start J'_1 L_2 J'_2 ... L_n J'_n F_end (plan_batch_walk), with each joint's kind
/// and its drive from q.
struct Chain {
  enum Kind : unsigned char { Revolute, Prismatic, Screw };
  int dof = 0;  // the number of joint variables, the length of q
  Eigen::Matrix4d F_end = Eigen::Matrix4d::Identity();
  std::vector<Kind> kind;
  std::vector<double> pitch;
  std::vector<int> variable;  // joint value = multiplier * q[variable] + offset
  std::vector<double> multiplier, offset;
  bool has_mimic = false;
  Eigen::Matrix4d batch_start = Eigen::Matrix4d::Identity();
  std::vector<BatchLink> batch_link;  // one per joint; batch_link[0] is joint 1's motion only
  int size() const { return static_cast<int>(kind.size()); }
};

/// cos and sin of an angle, made exactly 0 and +-1 within 1e-15 of a multiple of pi/2,
/// where the walk then swaps axes instead of rotating them.
inline std::pair<double, double> turn(double angle) {
  double c = std::cos(angle), s = std::sin(angle);
  if (std::abs(c) <= 1e-15) c = 0.0, s = s > 0.0 ? 1.0 : -1.0;
  if (std::abs(s) <= 1e-15) s = 0.0, c = c > 0.0 ? 1.0 : -1.0;
  return {c, s};
}

/// Plans the walk of the chain whose fixed transforms are F (F_1 .. F_n; chain.F_end follows).
/// Moving joint frame i along and about its own axis changes none
/// of the chain's motions (J_i commutes with it), so each frame but the last is moved until
/// its x axis is the common normal to the next joint's axis, its origin that normal's foot.
/// Then the step between frames i-1 and i is Tx(a) Rx(alpha) Rz(theta0) Tz(d0), the modified
/// DH form, and Rz(theta0) Tz(d0) joins joint i's motion: 30 multiply-adds a joint instead of a rigid
/// product's 36 and a turn's 12. A step that does not take that form to 1e-14 (axes parallel
/// up to rounding; a foot more than 10 (1 + d) m away, d the distance between the joint
/// origins) stays a general product.
/// Each move M_i = Rz(phi_i) Tz(t_i) is found in joint frame i from F_{i+1} alone, and each
/// step is M_{i-1}^-1 F_i M_i: made from the chain's relative transforms, never from world
/// frames accumulated along it, so that a step carries its own rounding only and the walk of
/// a chain of any length keeps the accuracy of a plain product of its steps.
inline void plan_batch_walk(Chain& chain, const std::vector<Eigen::Matrix4d>& F) {
  const int n = chain.size();
  chain.batch_link.assign(n, BatchLink{});
  if (n == 0) return;
  // The moves of the joint frames, each in its own frame: the identity where a frame stays.
  std::vector<Eigen::Isometry3d> move(n, Eigen::Isometry3d::Identity());
  for (int i = 0; i + 1 < n; ++i) {  // the last frame stays: F_end follows it
    // Joint i's axis is z = (0, 0, 1) through the origin; joint i + 1's is F_{i+1}'s z
    // through its origin d.
    const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d z_next = F[i + 1].block<3, 1>(0, 2), d = F[i + 1].block<3, 1>(0, 3);
    const Eigen::Vector3d normal = z.cross(z_next);
    Eigen::Vector3d x;
    double t = 0.0;  // the foot t z
    if (normal.norm() > 1e-9) {
      x = normal.normalized();
      t = d.cross(z_next).dot(normal) / normal.squaredNorm();
    } else {
      const Eigen::Vector3d across = d - z * z.dot(d);
      x = across.norm() > 1e-12 * (1.0 + d.norm()) ? Eigen::Vector3d(across.normalized()) : Eigen::Vector3d::UnitX();
    }
    if (std::abs(t) > 10.0 * (1.0 + d.norm())) continue;  // far away, the step would lose digits
    // x is taken into the plane z = 0 again, so that the move is rigid whatever x's direction.
    x.z() = 0.0;
    x.normalize();
    move[i].linear().col(0) = x;
    move[i].linear().col(1) = z.cross(x);
    move[i].translation() = t * z;
  }
  chain.batch_start = F[0] * move[0].matrix();
  for (int i = 1; i < n; ++i) {
    BatchLink& link = chain.batch_link[i];
    const Eigen::Matrix4d D = (move[i - 1].inverse(Eigen::Isometry) * Eigen::Isometry3d(F[i]) * move[i]).matrix();
    // Rounding leaves 1e-17 where the description has 0 (a joint at 0, a link of no
    // length): such parts are set to 0, so that the walk skips them.
    const double scale = 1.0 + D.block<3, 1>(0, 3).cwiseAbs().maxCoeff();
    const auto exact = [](double x, double unit) { return std::abs(x) <= 1e-15 * unit ? 0.0 : x; };
    // turn() makes alpha's cos and sin exact near 0 as well; theta0 itself is kept.
    const double theta0 = exact(std::atan2(-D(0, 1), D(0, 0)), 1.0);
    const auto [ca, sa] = turn(std::atan2(-D(1, 2), D(2, 2)));
    const double a = exact(D(0, 3), scale), d0 = exact(ca * D(2, 3) - sa * D(1, 3), scale);
    Eigen::Matrix4d form = Eigen::Matrix4d::Identity();  // Tx(a) Rx(alpha) Rz(theta0) Tz(d0)
    const auto [ct, st] = turn(theta0);
    form.block<3, 3>(0, 0) << ct, -st, 0.0, ca * st, ca * ct, -sa, sa * st, sa * ct, ca;
    form.block<3, 1>(0, 3) << a, -sa * d0, ca * d0;
    const Eigen::Matrix4d error = (form - D).cwiseAbs();
    if (error.topLeftCorner<3, 3>().maxCoeff() <= 1e-14 && error.topRightCorner<3, 1>().maxCoeff() <= 1e-14 * scale) {
      link.a = a;
      link.cos_alpha = ca;
      link.sin_alpha = sa;
      link.theta0 = theta0;
      link.cos_theta0 = ct;
      link.sin_theta0 = st;
      link.d0 = d0;
    } else {
      link.general = true;
      link.G = D;
    }
  }
  for (int i = 0; i < n; ++i) {
    BatchLink& link = chain.batch_link[i];
    const Chain::Kind kind = chain.kind[i];
    unsigned steps = 0;
    if (i > 0 && link.general) steps |= BatchLink::kGeneral;
    if (i > 0 && !link.general) {
      if (link.a != 0.0) steps |= BatchLink::kSlideX;
      if (link.cos_alpha == 0.0)
        steps |= link.sin_alpha > 0.0 ? BatchLink::kQuarterPlus : BatchLink::kQuarterMinus;
      else if (link.cos_alpha != 1.0 || link.sin_alpha != 0.0)
        steps |= BatchLink::kTurnX;
    }
    if (kind != Chain::Prismatic)
      steps |= BatchLink::kTurnJoint;
    else if (link.theta0 != 0.0)
      steps |= BatchLink::kTurnFixed;
    if (kind == Chain::Revolute && link.d0 != 0.0) steps |= BatchLink::kSlideFixed;
    if (kind == Chain::Prismatic) steps |= BatchLink::kSlideJoint;
    if (kind == Chain::Screw) steps |= BatchLink::kSlideScrew;
    link.steps = steps;
  }
}

}  // namespace kernel
}  // namespace diffkin
