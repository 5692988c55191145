// diffkin::kernel: the walk of every link frame at once (spec/CONVENTIONS.md §6.7), for
// Robot::jacobians. One walk of the chain gives each joint's space column and each link's
// pose; each frame on a link then takes the columns of the joints before it, shifted to its
// origin and, for the body frame, turned into its axes. Robot uses it; users call Robot's
// methods.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "../types.hpp"
#include "chain.hpp"

namespace diffkin {
namespace kernel {

/// A rigid transform as the walk reads it: rotation row-major R[3 * row + col], origin p.
struct Rigid {
  double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double p[3] = {0, 0, 0};
  bool identity = true;

  Rigid() = default;
  explicit Rigid(const Eigen::Isometry3d& T) {
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) R[3 * row + col] = T.linear()(row, col);
      p[row] = T.translation()[row];
    }
    identity = T.matrix() == Eigen::Matrix4d::Identity();
  }
};

/// out = A * B.
inline void compose(const Rigid& A, const Rigid& B, Rigid& out) {
  for (int row = 0; row < 3; ++row) {
    const double a0 = A.R[3 * row], a1 = A.R[3 * row + 1], a2 = A.R[3 * row + 2];
    for (int col = 0; col < 3; ++col) out.R[3 * row + col] = a0 * B.R[col] + a1 * B.R[3 + col] + a2 * B.R[6 + col];
    out.p[row] = A.p[row] + a0 * B.p[0] + a1 * B.p[1] + a2 * B.p[2];
  }
  out.identity = false;
}

/// One chain joint as the link walk takes it: F from the previous joint frame, the joint's
/// motion about (or along) local z, then L to its link frame.
struct LinkStep {
  Rigid F, L;
  Chain::Kind kind = Chain::Revolute;
  double pitch = 0.0;
};

/// What the link walk writes for one configuration: each chain joint's space column in
/// rows of chain joints (w[c * n + i], v[c * n + i], c = x, y, z), so that the columns of a
/// frame's rows are contiguous; and each link's pose, links[0] the base.
struct LinkBuffers {
  explicit LinkBuffers(int chain_size)
      : n(chain_size),
        w(3 * chain_size),
        v(3 * chain_size),
        links(chain_size + 1),
        frame_J(6 * chain_size),
        joint(chain_size) {
    for (int i = 0; i < chain_size; ++i) joint[i] = i;
  }
  int n;
  std::vector<double> w, v;
  std::vector<Rigid> links;
  std::vector<double> frame_J;  // one frame's columns per chain joint (w, v), for followers
  // joint[i] = i, read from memory in frame_jacobian's test of which columns move the frame:
  // a test of the loop counter itself lets GCC split the loop and write the zeros with six
  // calls to memset, which cost more than the columns on short chains.
  std::vector<int> joint;
};

/// Walks the chain for joint values `value` (one per chain joint; sin and cos of each, read for
/// revolute and screw joints): each joint's space column (spec/CONVENTIONS.md §4) and each
/// link's pose T_w_link_i = T_w_j_i L_i, links[0] = base.
inline void walk_links(const std::vector<LinkStep>& steps, const Rigid& base, const double* value, const double* sin,
                       const double* cos, LinkBuffers& b) {
  const int n = static_cast<int>(steps.size());
  b.links[0] = base;
  Rigid A, next;  // the joint frame, world coordinates
  for (int i = 0; i < n; ++i) {
    const LinkStep& step = steps[i];
    if (i == 0) {
      A = step.F;
    } else {
      compose(A, step.F, next);
      A = next;
    }
    const double z[3] = {A.R[2], A.R[5], A.R[8]};
    const double* o = A.p;
    const double q = value[i];
    if (step.kind == Chain::Prismatic) {
      for (int c = 0; c < 3; ++c) {
        b.w[c * n + i] = 0.0;
        b.v[c * n + i] = z[c];
        A.p[c] += q * z[c];
      }
    } else {
      // o x z + h z, before the joint moves the origin along z (which leaves o x z as it is).
      b.w[i] = z[0], b.w[n + i] = z[1], b.w[2 * n + i] = z[2];
      b.v[i] = o[1] * z[2] - o[2] * z[1] + step.pitch * z[0];
      b.v[n + i] = o[2] * z[0] - o[0] * z[2] + step.pitch * z[1];
      b.v[2 * n + i] = o[0] * z[1] - o[1] * z[0] + step.pitch * z[2];
      const double c = cos[i], s = sin[i];
      for (int row = 0; row < 3; ++row) {
        const double x = A.R[3 * row], y = A.R[3 * row + 1];
        A.R[3 * row] = c * x + s * y;
        A.R[3 * row + 1] = c * y - s * x;
      }
      if (step.kind == Chain::Screw) {
        for (int row = 0; row < 3; ++row) A.p[row] += step.pitch * q * z[row];
      }
    }
    if (step.L.identity) {
      b.links[i + 1] = A;
    } else {
      compose(A, step.L, b.links[i + 1]);
    }
  }
}

/// The frame f = T_w_link * X of a frame on a link, X = T_link_frame.
inline void frame_pose(const Rigid& T_w_link, const Rigid& X, Rigid& T_w_f) {
  if (X.identity) {
    T_w_f = T_w_link;
  } else {
    compose(T_w_link, X, T_w_f);
  }
}

/// Runs of zeros longer than this are written by memset, shorter ones with the columns.
constexpr int kLongZeros = 16;

/// Writes the row-major 6 x n Jacobian J of frame f (pose T_w_f) on link k: the columns of the
/// chain joints i < k (0-based; joint i moves links i + 1 and after), zeros after. Without
/// followers (dof = chain size). One pass over the columns writes all six rows, the zeros
/// included.
inline void frame_jacobian(const LinkBuffers& b, int k, const Rigid& T_w_f, Frame frame, Order order, double* J) {
  const int n = b.n;
  const int row_w = order == Order::WV ? ANGULAR : LINEAR;
  const int row_v = order == Order::WV ? LINEAR : ANGULAR;
  const double *wx = b.w.data(), *wy = wx + n, *wz = wy + n;
  const double *vx = b.v.data(), *vy = vx + n, *vz = vy + n;
  double *Wx = J + row_w * n, *Wy = Wx + n, *Wz = Wy + n;
  double *Vx = J + row_v * n, *Vy = Vx + n, *Vz = Vy + n;
  const double px = T_w_f.p[0], py = T_w_f.p[1], pz = T_w_f.p[2];
  const double* R = T_w_f.R;
  // The zeros after column k in the same pass, unless they are long enough to be worth a
  // memset a row.
  const int end = n - k > kLongZeros ? k : n;
  const int* joint = b.joint.data();
  for (int i = 0; i < end; ++i) {
    const bool moves = joint[i] < k;
    const double w0 = wx[i], w1 = wy[i], w2 = wz[i];
    double v0 = vx[i], v1 = vy[i], v2 = vz[i];
    if (frame != Frame::Space) {  // v + w x p: the velocity of the point at p
      v0 += w1 * pz - w2 * py;
      v1 += w2 * px - w0 * pz;
      v2 += w0 * py - w1 * px;
    }
    if (frame == Frame::Body) {  // R^T x: row r of the result is column r of R
      Wx[i] = moves ? R[0] * w0 + R[3] * w1 + R[6] * w2 : 0.0;
      Wy[i] = moves ? R[1] * w0 + R[4] * w1 + R[7] * w2 : 0.0;
      Wz[i] = moves ? R[2] * w0 + R[5] * w1 + R[8] * w2 : 0.0;
      Vx[i] = moves ? R[0] * v0 + R[3] * v1 + R[6] * v2 : 0.0;
      Vy[i] = moves ? R[1] * v0 + R[4] * v1 + R[7] * v2 : 0.0;
      Vz[i] = moves ? R[2] * v0 + R[5] * v1 + R[8] * v2 : 0.0;
    } else {
      Wx[i] = moves ? w0 : 0.0, Wy[i] = moves ? w1 : 0.0, Wz[i] = moves ? w2 : 0.0;
      Vx[i] = moves ? v0 : 0.0, Vy[i] = moves ? v1 : 0.0, Vz[i] = moves ? v2 : 0.0;
    }
  }
  if (end < n) {
    for (int r = 0; r < 6; ++r) std::fill(J + r * n + k, J + (r + 1) * n, 0.0);
  }
}

/// The same for a chain with followers: joint i's column, scaled by multiplier[i], goes to
/// column variable[i] of the row-major 6 x dof J, for the joints i < k alone.
inline void frame_jacobian_mimic(LinkBuffers& b, int k, const Rigid& T_w_f, Frame frame, Order order,
                                 const Chain& chain, double* J) {
  const int n = b.n, dof = chain.dof;
  std::fill(J, J + 6 * dof, 0.0);
  if (k == 0) return;
  // The frame's columns per chain joint, row-major 6 x n, then summed into the variables.
  frame_jacobian(b, k, T_w_f, frame, Order::WV, b.frame_J.data());
  const int row_w = order == Order::WV ? ANGULAR : LINEAR;
  const int row_v = order == Order::WV ? LINEAR : ANGULAR;
  for (int i = 0; i < k; ++i) {
    const int col = chain.variable[i];
    const double m = chain.multiplier[i];
    for (int c = 0; c < 3; ++c) {
      J[(row_w + c) * dof + col] += m * b.frame_J[c * n + i];
      J[(row_v + c) * dof + col] += m * b.frame_J[(3 + c) * n + i];
    }
  }
}

/// Stores a rigid transform as a row-major 4 x 4 matrix.
inline void store_rigid(const Rigid& T, double* out) {
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) out[4 * row + col] = T.R[3 * row + col];
    out[4 * row + 3] = T.p[row];
  }
  out[12] = out[13] = out[14] = 0.0;
  out[15] = 1.0;
}

}  // namespace kernel
}  // namespace diffkin
