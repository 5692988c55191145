// diffkin::kernel: the evaluation of a compiled chain, written once for a scalar type T that
// is either double (one configuration) or a SIMD pack of doubles (one configuration per
// lane). Robot uses it; users call Robot's methods.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <experimental/simd>
#include <vector>

namespace diffkin {
namespace kernel {

namespace stdx = std::experimental;

/// The SIMD pack of the batched kernels: as many doubles as the target's widest vectors.
using Pack = stdx::native_simd<double>;
inline constexpr int kLanes = static_cast<int>(Pack::size());

// Elementwise helpers with one spelling for double and for Pack.
inline double select(bool mask, double a, double b) { return mask ? a : b; }
inline Pack select(const Pack::mask_type& mask, const Pack& a, const Pack& b) {
  Pack out = b;
  stdx::where(mask, out) = a;
  return out;
}
/// x rounded to the nearest integer, for |x| < 2^51: adding and removing 1.5 * 2^52 leaves
/// no fraction bits (two additions, the same for every T).
template <class T>
inline T round_nearest(const T& x) {
  constexpr double shifter = 6755399441055744.0;
  return (x + shifter) - shifter;
}

/// |x| beyond which the three-part reduction below loses accuracy; such angles go to std::sin.
inline constexpr double kSincosRange = 1e5;

/// sin x and cos x for |x| <= kSincosRange, within 2 ulp: reduction by pi/2 in three parts
/// (Cody-Waite), then the minimax polynomials of fdlibm's __kernel_sin and __kernel_cos on
/// [-pi/4, pi/4]. The same arithmetic for every T, so a batch equals the single path.
template <class T>
inline void sincos(const T& x, T& s, T& c) {
  constexpr double two_over_pi = 6.36619772367581382433e-01;
  constexpr double pio2_1 = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double pio2_2 = 6.07710050650619224932e-11;  // next 33 bits
  constexpr double pio2_3 = 2.02226624879595063154e-21;  // the rest
  const T k = round_nearest(x * two_over_pi);
  const T r = ((x - k * pio2_1) - k * pio2_2) - k * pio2_3;
  const T z = r * r;
  const T sin_r = r + r * z * (-1.66666666666666324348e-01 +
                               z * (8.33333333332248946124e-03 +
                                    z * (-1.98412698298579493134e-04 +
                                         z * (2.75573137070700676789e-06 +
                                              z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
  const T cos_r = 1.0 - 0.5 * z + z * z * (4.16666666666666019037e-02 +
                                           z * (-1.38888888888741095749e-03 +
                                                z * (2.48015872894767294178e-05 +
                                                     z * (-2.75573143513906633035e-07 +
                                                          z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  const T quadrant = k - 4.0 * round_nearest(k * 0.25 - 0.375);  // k mod 4: 0, 1, 2 or 3
  const auto odd = (quadrant == 1.0) || (quadrant == 3.0);
  const T s0 = select(odd, cos_r, sin_r);
  const T c0 = select(odd, sin_r, cos_r);
  s = select(quadrant >= 2.0, -s0, s0);
  c = select((quadrant == 1.0) || (quadrant == 2.0), -c0, c0);
}

/// The length of a buffer of n angles for sincos_padded: n rounded up to whole packs.
inline int padded(int n) { return (n + kLanes - 1) / kLanes * kLanes; }

/// sin and cos of the padded(n) angles of x, a SIMD pack at a time, so that a robot's joints
/// take one or two vector calls; angles beyond kSincosRange use std::sin. The buffers
/// hold padded(n) entries; x's padding must be finite (zero, say).
inline void sincos_padded(const double* x, double* s, double* c, int n) {
  bool in_range = true;
  for (int i = 0; i < n; i += kLanes) {
    const Pack xv(x + i, stdx::element_aligned);
    Pack sv, cv;
    sincos(xv, sv, cv);
    sv.copy_to(s + i, stdx::element_aligned);
    cv.copy_to(c + i, stdx::element_aligned);
    in_range = in_range && stdx::all_of(stdx::abs(xv) <= kSincosRange);
  }
  if (in_range) return;
  for (int i = 0; i < n; ++i) {
    if (!(std::abs(x[i]) <= kSincosRange)) {
      s[i] = std::sin(x[i]);
      c[i] = std::cos(x[i]);
    }
  }
}

/// A pose of scalar type T: rotation columns x, y, z and origin p, each (x, y, z).
template <class T>
struct Pose {
  T R[9];  // column-major: R[3 * col + row]
  T p[3];
};

/// The compiled chain: T(q) = F_1 J_1(q_1) ... F_n J_n(q_n) F_end, with each joint's kind
/// and its drive from q.
struct Chain {
  enum Kind : unsigned char { Revolute, Prismatic, Screw };
  std::vector<Eigen::Matrix4d> F;  // one per joint
  Eigen::Matrix4d F_end = Eigen::Matrix4d::Identity();
  std::vector<Kind> kind;
  std::vector<double> pitch;
  std::vector<int> variable;  // joint value = multiplier * q[variable] + offset
  std::vector<double> multiplier, offset;
  bool has_mimic = false;
  int size() const { return static_cast<int>(kind.size()); }
};

/// out = A * F for a rigid F (column-major 4x4 constants).
template <class T>
inline void compose(const Pose<T>& A, const Eigen::Matrix4d& F_in, Pose<T>& out) {
  const double* F = F_in.data();
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) {
      out.R[3 * col + row] = A.R[row] * F[4 * col] + A.R[3 + row] * F[4 * col + 1] + A.R[6 + row] * F[4 * col + 2];
    }
  }
  for (int row = 0; row < 3; ++row) {
    out.p[row] = A.p[row] + A.R[row] * F[12] + A.R[3 + row] * F[13] + A.R[6 + row] * F[14];
  }
}

/// Walks the chain for joint values whose sines and cosines are s, c (revolute and screw
/// joints) and whose values are value (prismatic and screw joints). Writes joint i's
/// world axis z_i and origin o_i (3 per joint) and returns T_w_e.
template <class T>
inline Pose<T> forward(const Chain& chain, const T* value, const T* s, const T* c, T* axes, T* origins) {
  Pose<T> poses[2];
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) poses[0].R[3 * col + row] = chain.F[0](row, col);
  }
  for (int k = 0; k < 3; ++k) poses[0].p[k] = chain.F[0](k, 3);
  for (int i = 0; i < chain.size(); ++i) {
    if (i > 0) compose(poses[(i - 1) & 1], chain.F[i], poses[i & 1]);
    Pose<T>& A = poses[i & 1];
    for (int k = 0; k < 3; ++k) {
      axes[3 * i + k] = A.R[6 + k];
      origins[3 * i + k] = A.p[k];
    }
    if (chain.kind[i] == Chain::Prismatic) {
      for (int k = 0; k < 3; ++k) A.p[k] = A.p[k] + value[i] * A.R[6 + k];
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const T x = A.R[k], y = A.R[3 + k];
      A.R[k] = c[i] * x + s[i] * y;
      A.R[3 + k] = c[i] * y - s[i] * x;
    }
    if (chain.kind[i] == Chain::Screw) {
      for (int k = 0; k < 3; ++k) A.p[k] = A.p[k] + (chain.pitch[i] * value[i]) * A.R[6 + k];
    }
  }
  Pose<T> E;
  compose(poses[(chain.size() - 1) & 1], chain.F_end, E);
  return E;
}

/// Frame selector of column(): 0 space, 1 body, 2 hybrid (Frame's order).
/// Writes joint i's Jacobian column, angular half w and linear half v, from its axis z and
/// origin o and the end-effector pose E (spec/CONVENTIONS.md §4).
template <class T>
inline void column(const Chain& chain, int i, int frame, const T* z, const T* o, const Pose<T>& E, T* w, T* v) {
  if (chain.kind[i] == Chain::Prismatic) {
    for (int k = 0; k < 3; ++k) {
      w[k] = 0.0;
      v[k] = z[k];
    }
  } else {
    T r[3];  // the reference point minus o: -o (space) or p - o (hybrid, body)
    for (int k = 0; k < 3; ++k) r[k] = frame == 0 ? -o[k] : E.p[k] - o[k];
    v[0] = z[1] * r[2] - z[2] * r[1];
    v[1] = z[2] * r[0] - z[0] * r[2];
    v[2] = z[0] * r[1] - z[1] * r[0];
    for (int k = 0; k < 3; ++k) w[k] = z[k];
    if (chain.kind[i] == Chain::Screw) {
      for (int k = 0; k < 3; ++k) v[k] = v[k] + chain.pitch[i] * z[k];
    }
  }
  if (frame == 1) {  // body: rotate both halves into end-effector axes, R^T x
    T w_b[3], v_b[3];
    for (int col = 0; col < 3; ++col) {
      w_b[col] = E.R[3 * col] * w[0] + E.R[3 * col + 1] * w[1] + E.R[3 * col + 2] * w[2];
      v_b[col] = E.R[3 * col] * v[0] + E.R[3 * col + 1] * v[1] + E.R[3 * col + 2] * v[2];
    }
    for (int k = 0; k < 3; ++k) {
      w[k] = w_b[k];
      v[k] = v_b[k];
    }
  }
}

}  // namespace kernel
}  // namespace diffkin
