// diffkin::kernel: the evaluation of a compiled chain, written once for a scalar type T that
// is either double (one configuration) or a SIMD pack of doubles (one configuration per
// lane). Robot uses it; users call Robot's methods.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <experimental/simd>
#include <utility>
#include <vector>
#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
#endif

// GCC 12 warns of an uninitialised variable inside its own AVX-512 intrinsics (the
// _mm512_undefined_pd they start from) wherever they are inlined, as they are here.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace diffkin {
namespace kernel {

namespace stdx = std::experimental;

/// Inlined into the batched kernel's loop, whatever the compiler's size heuristics say.
#if defined(__GNUC__)
#define DIFFKIN_KERNEL_INLINE inline __attribute__((always_inline))
#else
#define DIFFKIN_KERNEL_INLINE inline
#endif

/// The SIMD pack of the batched kernels: as many doubles as the target's widest vectors.
using Pack = stdx::native_simd<double>;
inline constexpr int kLanes = static_cast<int>(Pack::size());

// The bits of a double or of each lane of a Pack, as unsigned integers, and back.
using Bits = stdx::rebind_simd_t<std::uint64_t, Pack>;
inline std::uint64_t bits_of(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}
inline double from_bits(std::uint64_t bits) {
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}
inline Bits bits_of(const Pack& x) { return stdx::__proposed::simd_bit_cast<Bits>(x); }
inline Pack from_bits(const Bits& bits) { return stdx::__proposed::simd_bit_cast<Pack>(bits); }

/// |x| beyond which the three-part reduction below loses accuracy; such angles go to std::sin.
inline constexpr double kSincosRange = 1e5;

/// sin x and cos x for |x| <= kSincosRange, within 2 ulp: reduction by pi/2 in three parts
/// (Cody-Waite), then the minimax polynomials of fdlibm's __kernel_sin and __kernel_cos on
/// [-pi/4, pi/4]. The same arithmetic for every T, so a batch equals the single path.
template <class T>
DIFFKIN_KERNEL_INLINE void sincos(const T& x, T& s, T& c) {
  constexpr double two_over_pi = 6.36619772367581382433e-01;
  constexpr double pio2_1 = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double pio2_2 = 6.07710050650619224932e-11;  // next 33 bits
  constexpr double pio2_3 = 2.02226624879595063154e-21;  // the rest
  // x * 2/pi + 1.5 * 2^52 rounds to the integer k nearest x * 2/pi plus 1.5 * 2^52, whose
  // low mantissa bits are k's (for |k| < 2^51): bit 0 picks the polynomial, bit 1 of k
  // (of k + 1) is the sign of the sine (of the cosine).
  constexpr double shifter = 6755399441055744.0;
  const T shifted = x * two_over_pi + shifter;
  const T k = shifted - shifter;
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
  const auto quadrant = bits_of(shifted);
  const auto odd = 0 - (quadrant & 1);  // all ones where k is odd
  const auto sin_bits = bits_of(sin_r), cos_bits = bits_of(cos_r);
  s = from_bits(((cos_bits & odd) | (sin_bits & ~odd)) ^ ((quadrant & 2) << 62));
  c = from_bits(((sin_bits & odd) | (cos_bits & ~odd)) ^ (((quadrant + 1) & 2) << 62));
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

/// Whether all of x[0 .. count) are finite: x * 0 is 0 for a finite x and NaN otherwise, a
/// pack at a time.
inline bool all_finite(const double* x, std::size_t count) {
  Pack sum = 0.0;
  std::size_t i = 0;
  for (; i + kLanes <= count; i += kLanes) sum += Pack(x + i, stdx::element_aligned) * 0.0;
  double rest = 0.0;
  for (; i < count; ++i) rest += x[i] * 0.0;
  return rest == 0.0 && stdx::all_of(sum == 0.0);
}

/// The number of rows of a lane block of `rows` rows: rows rounded up to whole blocks of
/// kLanes rows, the unit transpose_lanes works in.
inline int block_rows(int rows) { return (rows + kLanes - 1) / kLanes * kLanes; }

#if defined(__AVX512F__)
/// out[l] = lane l of in[0..8): a register transpose of an 8 x 8 tile.
DIFFKIN_KERNEL_INLINE void transpose_tile(const __m512d in[8], __m512d out[8]) {
  __m512d t[8], u[8];
  for (int k = 0; k < 8; k += 2) {
    t[k] = _mm512_unpacklo_pd(in[k], in[k + 1]);      // a0 b0 a2 b2 a4 b4 a6 b6
    t[k + 1] = _mm512_unpackhi_pd(in[k], in[k + 1]);  // a1 b1 a3 b3 a5 b5 a7 b7
  }
  for (int h = 0; h < 2; ++h) {  // rows 0-3 (h = 0) and 4-7, lanes paired 0/4, 2/6, 1/5, 3/7
    u[4 * h + 0] = _mm512_shuffle_f64x2(t[4 * h + 0], t[4 * h + 2], 0x88);
    u[4 * h + 1] = _mm512_shuffle_f64x2(t[4 * h + 0], t[4 * h + 2], 0xdd);
    u[4 * h + 2] = _mm512_shuffle_f64x2(t[4 * h + 1], t[4 * h + 3], 0x88);
    u[4 * h + 3] = _mm512_shuffle_f64x2(t[4 * h + 1], t[4 * h + 3], 0xdd);
  }
  for (int k = 0; k < 4; ++k) {
    const int pair = k == 1 ? 2 : k == 2 ? 1 : k;  // u[0], u[2], u[1], u[3] hold lanes 0/4, 1/5, 2/6, 3/7
    out[k] = _mm512_shuffle_f64x2(u[pair], u[4 + pair], 0x88);
    out[k + 4] = _mm512_shuffle_f64x2(u[pair], u[4 + pair], 0xdd);
  }
}
#elif defined(__AVX2__)
/// out[l] = lane l of in[0..4): a register transpose of a 4 x 4 tile.
DIFFKIN_KERNEL_INLINE void transpose_tile(const __m256d in[4], __m256d out[4]) {
  const __m256d ab_lo = _mm256_unpacklo_pd(in[0], in[1]), ab_hi = _mm256_unpackhi_pd(in[0], in[1]);
  const __m256d cd_lo = _mm256_unpacklo_pd(in[2], in[3]), cd_hi = _mm256_unpackhi_pd(in[2], in[3]);
  out[0] = _mm256_permute2f128_pd(ab_lo, cd_lo, 0x20);
  out[1] = _mm256_permute2f128_pd(ab_hi, cd_hi, 0x20);
  out[2] = _mm256_permute2f128_pd(ab_lo, cd_lo, 0x31);
  out[3] = _mm256_permute2f128_pd(ab_hi, cd_hi, 0x31);
}
#endif

#if defined(__AVX512F__)
/// The mask of the first count lanes of a register (all of them from 8 on).
inline __mmask8 first_lanes(std::ptrdiff_t count) { return static_cast<__mmask8>(count >= 8 ? 0xff : (1u << count) - 1); }
#elif defined(__AVX2__)
/// The mask of the first count lanes of a register (all of them from 4 on).
inline __m256i first_lanes(std::ptrdiff_t count) {
  return _mm256_cmpgt_epi64(_mm256_set1_epi64x(count), _mm256_setr_epi64x(0, 1, 2, 3));
}
#endif

/// Turns a block of packs into one contiguous run per lane: dst[l * rows + r] = src[r * kLanes + l]
/// for each lane l < kLanes and row r < rows. src holds block_rows(rows) packs, 64-byte
/// aligned (the padding rows are read, never written out); dst needs no alignment. This is
/// how the batched kernels store kLanes configurations' results, configuration after
/// configuration: with AVX-512 or AVX2, a register transpose of kLanes x kLanes tiles.
inline void transpose_lanes(const double* src, int rows, double* dst) {
#if defined(__AVX512F__)
  if constexpr (kLanes == 8) {
    for (int r0 = 0; r0 < rows; r0 += 8) {
      __m512d in[8], lane[8];
      for (int k = 0; k < 8; ++k) in[k] = _mm512_load_pd(src + 8 * (r0 + k));
      transpose_tile(in, lane);
      const __mmask8 keep = first_lanes(rows - r0);
      for (int l = 0; l < 8; ++l) _mm512_mask_storeu_pd(dst + l * rows + r0, keep, lane[l]);
    }
    return;
  }
#elif defined(__AVX2__)
  if constexpr (kLanes == 4) {
    for (int r0 = 0; r0 < rows; r0 += 4) {
      __m256d in[4], lane[4];
      for (int k = 0; k < 4; ++k) in[k] = _mm256_load_pd(src + 4 * (r0 + k));
      transpose_tile(in, lane);
      const __m256i keep = first_lanes(rows - r0);
      for (int l = 0; l < 4; ++l) _mm256_maskstore_pd(dst + l * rows + r0, keep, lane[l]);
    }
    return;
  }
#endif
  for (int l = 0; l < kLanes; ++l) {
    for (int r = 0; r < rows; ++r) dst[l * rows + r] = src[r * kLanes + l];
  }
}

/// The inverse of transpose_lanes: dst[c * kLanes + l] = src[l * cols + c] for each lane
/// l < kLanes and column c < cols, so that kLanes configurations of `cols` joint values
/// become one pack per joint. dst holds block_rows(cols) packs, 64-byte aligned.
inline void gather_lanes(const double* src, int cols, double* dst) {
#if defined(__AVX512F__)
  if constexpr (kLanes == 8) {
    for (int c0 = 0; c0 < cols; c0 += 8) {
      const __mmask8 keep = first_lanes(cols - c0);
      __m512d in[8], out[8];
      for (int l = 0; l < 8; ++l) in[l] = _mm512_maskz_loadu_pd(keep, src + l * cols + c0);
      transpose_tile(in, out);
      for (int k = 0; k < 8; ++k) _mm512_store_pd(dst + 8 * (c0 + k), out[k]);
    }
    return;
  }
#elif defined(__AVX2__)
  if constexpr (kLanes == 4) {
    for (int c0 = 0; c0 < cols; c0 += 4) {
      const __m256i keep = first_lanes(cols - c0);
      __m256d in[4], out[4];
      for (int l = 0; l < 4; ++l) in[l] = _mm256_maskload_pd(src + l * cols + c0, keep);
      transpose_tile(in, out);
      for (int k = 0; k < 4; ++k) _mm256_store_pd(dst + 4 * (c0 + k), out[k]);
    }
    return;
  }
#endif
  for (int c = 0; c < cols; ++c) {
    for (int l = 0; l < kLanes; ++l) dst[c * kLanes + l] = src[l * cols + c];
  }
}

/// Whether this build writes with non-temporal stores (AVX-512 or AVX2).
#if defined(__AVX512F__) || defined(__AVX2__)
inline constexpr bool kStreams = true;
#else
inline constexpr bool kStreams = false;
#endif

/// The size of a batch's results beyond which they are written with non-temporal stores: a
/// quarter of the level-3 cache of CPU 0 as Linux gives it (8 MB where it does not). Below
/// it the results stay in the caches for the caller. Beyond it the caches cannot hold them,
/// and the transposes' stores, which jump between configurations, wait on memory line by
/// line (on the benchmark machine, 32 MB of L3: 23 ns a UR5 configuration at 6.8 MB of
/// results, 55 at 27 MB, 30 streamed).
inline std::size_t stream_threshold() {
  static const std::size_t bytes = [] {
    std::ifstream file("/sys/devices/system/cpu/cpu0/cache/index3/size");
    std::size_t size = 0;
    std::string unit;
    if (file >> size) {
      file >> unit;  // "32768K"
      size *= unit == "K" ? 1024 : unit == "M" ? 1024 * 1024 : 1;
    }
    return size > 0 ? size / 4 : std::size_t(8) << 20;
  }();
  return bytes;
}

/// Copies count < 8 doubles from src to dst, with masked moves where there are.
inline void copy_few(const double* src, std::size_t count, double* dst) {
#if defined(__AVX512F__)
  const __mmask8 keep = first_lanes(std::ptrdiff_t(count));
  _mm512_mask_storeu_pd(dst, keep, _mm512_maskz_loadu_pd(keep, src));
#elif defined(__AVX2__)
  for (std::size_t i = 0; i < count; i += 4) {
    const __m256i keep = first_lanes(std::ptrdiff_t(count - i));
    _mm256_maskstore_pd(dst + i, keep, _mm256_maskload_pd(src + i, keep));
  }
#else
  for (std::size_t i = 0; i < count; ++i) dst[i] = src[i];
#endif
}

/// Writes consecutive runs of doubles from one place on, whole cache lines with
/// non-temporal stores: the part of a line that a run leaves waits for the next run, and
/// the partial lines at the two ends get ordinary stores. finish() writes what waits and
/// orders the stores before whatever the thread does next.
class LineStream {
 public:
  explicit LineStream(double* next) : next_(next) {
    const std::uintptr_t address = reinterpret_cast<std::uintptr_t>(next);
    head_ = address % sizeof(double) != 0 ? SIZE_MAX : (64 - address % 64) % 64 / sizeof(double);
  }
  LineStream(const LineStream&) = delete;
  LineStream& operator=(const LineStream&) = delete;

  void write(const double* src, std::size_t count) {
    if (head_ > 0) {  // up to the first line boundary (all of it where next is not a double's multiple)
      const std::size_t take = std::min(count, head_);
      if (take < 8) copy_few(src, take, next_);
      else std::memcpy(next_, src, take * sizeof(double));
      next_ += take, src += take, count -= take, head_ -= take;
    }
    if (count == 0) return;
    if (waiting_ > 0) {
      const std::size_t take = std::min(count, 8 - waiting_);
      copy_few(src, take, line_ + waiting_);
      next_ += take, src += take, count -= take, waiting_ += take;
      if (waiting_ < 8) return;
      stream(next_ - 8, line_);
      waiting_ = 0;
    }
    for (; count >= 8; next_ += 8, src += 8, count -= 8) stream(next_, src);
    copy_few(src, count, line_);
    next_ += count;
    waiting_ = count;
  }

  void finish() {
    copy_few(line_, waiting_, next_ - waiting_);
    waiting_ = 0;
#if defined(__AVX512F__) || defined(__AVX2__)
    _mm_sfence();
#endif
  }

 private:
  /// One line, 64 bytes from src to the line-aligned dst.
  static void stream(double* dst, const double* src) {
#if defined(__AVX512F__)
    _mm512_stream_pd(dst, _mm512_loadu_pd(src));
#elif defined(__AVX2__)
    _mm256_stream_pd(dst, _mm256_loadu_pd(src));
    _mm256_stream_pd(dst + 4, _mm256_loadu_pd(src + 4));
#else
    std::memcpy(dst, src, 8 * sizeof(double));
#endif
  }

  double* next_;                // where the next double goes
  std::size_t head_;            // doubles before next_ reaches a line boundary, at first
  alignas(64) double line_[8];  // the waiting doubles, which go from next_ - waiting_ on
  std::size_t waiting_ = 0;
};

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

/// Stores a pack's poses, row-major 4 x 4, lane after lane: lane l's at T + 16 l. With
/// AVX-512, two register transposes, the second with the constant last row.
DIFFKIN_KERNEL_INLINE void store_poses(const Pose<Pack>& E, double* T) {
#if defined(__AVX512F__)
  if constexpr (kLanes == 8) {
    const auto entry = [&E](int row, int col) { return static_cast<__m512d>(col < 3 ? E.R[3 * col + row] : E.p[row]); };
    const __m512d top[8] = {entry(0, 0), entry(0, 1), entry(0, 2), entry(0, 3), entry(1, 0), entry(1, 1), entry(1, 2), entry(1, 3)};
    __m512d lane[8];
    transpose_tile(top, lane);  // rows 0 and 1
    for (int l = 0; l < 8; ++l) _mm512_storeu_pd(T + 16 * l, lane[l]);
    // Row 2, a 4 x 8 transpose: pairs of lanes (l, l + 2) in the two halves of a register.
    const __m512d even_01 = _mm512_unpacklo_pd(entry(2, 0), entry(2, 1)), odd_01 = _mm512_unpackhi_pd(entry(2, 0), entry(2, 1));
    const __m512d even_23 = _mm512_unpacklo_pd(entry(2, 2), entry(2, 3)), odd_23 = _mm512_unpackhi_pd(entry(2, 2), entry(2, 3));
    const __m512i first = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11), second = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
    const __m512d pairs[4] = {_mm512_permutex2var_pd(even_01, first, even_23), _mm512_permutex2var_pd(odd_01, first, odd_23),
                              _mm512_permutex2var_pd(even_01, second, even_23), _mm512_permutex2var_pd(odd_01, second, odd_23)};
    for (int k = 0; k < 4; ++k) {  // pairs[k] holds lanes l and l + 2, l = 4 (k / 2) + k % 2
      const int l = 4 * (k / 2) + k % 2;
      _mm512_mask_storeu_pd(T + 16 * l + 8, 0x0f, pairs[k]);
      _mm512_mask_storeu_pd(T + 16 * (l + 2) + 4, 0xf0, pairs[k]);
    }
    const __m256d last_row = _mm256_setr_pd(0.0, 0.0, 0.0, 1.0);
    for (int l = 0; l < 8; ++l) _mm256_storeu_pd(T + 16 * l + 12, last_row);
    return;
  }
#endif
  for (int l = 0; l < kLanes; ++l) {
    Pose<double> lane;
    for (int k = 0; k < 9; ++k) lane.R[k] = E.R[k][l];
    for (int k = 0; k < 3; ++k) lane.p[k] = E.p[k][l];
    store_pose(lane, T + 16 * l);
  }
}

/// One step of the batched walk (plan_batch_walk): the link before joint i, either
/// Tx(a) Rx(alpha) or, where that form does not hold to rounding, a general rigid G; then
/// joint i's motion Rz(theta0 + angle) Tz(d0 + shift).
struct BatchLink {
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
inline void plan_batch_walk(Chain& chain, const std::vector<Eigen::Matrix4d>& F) {
  const int n = chain.size();
  chain.batch_link.assign(n, BatchLink{});
  if (n == 0) return;
  std::vector<Eigen::Matrix4d> W(n);  // home world frames of the joints: as compiled, then moved
  for (int i = 0; i < n; ++i) W[i] = i == 0 ? F[0] : Eigen::Matrix4d(W[i - 1] * F[i]);
  std::vector<Eigen::Matrix4d> moved = W;
  for (int i = 0; i + 1 < n; ++i) {  // the last frame stays: F_end follows it
    const Eigen::Vector3d z = W[i].block<3, 1>(0, 2), o = W[i].block<3, 1>(0, 3);
    const Eigen::Vector3d z_next = W[i + 1].block<3, 1>(0, 2), d = W[i + 1].block<3, 1>(0, 3) - o;
    const Eigen::Vector3d normal = z.cross(z_next);
    Eigen::Vector3d x;
    double t = 0.0;  // the foot o + t z
    if (normal.norm() > 1e-9) {
      x = normal.normalized();
      t = d.cross(z_next).dot(normal) / normal.squaredNorm();
    } else {
      const Eigen::Vector3d across = d - z * z.dot(d);
      x = across.norm() > 1e-12 * (1.0 + d.norm()) ? Eigen::Vector3d(across.normalized())
                                                    : Eigen::Vector3d(W[i].block<3, 1>(0, 0));
    }
    if (std::abs(t) > 10.0 * (1.0 + d.norm())) continue;  // far away, the step would lose digits
    // Cancellation leaves x off the perpendicular to z by up to 1e-16 / |normal| (or / |across|):
    // taken out again, so that the moved frame is rigid whatever x's direction.
    x = (x - z * z.dot(x)).normalized();
    moved[i].block<3, 1>(0, 0) = x;
    moved[i].block<3, 1>(0, 1) = z.cross(x);
    moved[i].block<3, 1>(0, 3) = o + t * z;
  }
  chain.batch_start = moved[0];
  for (int i = 1; i < n; ++i) {
    BatchLink& link = chain.batch_link[i];
    const Eigen::Isometry3d previous(moved[i - 1]);
    const Eigen::Matrix4d D = (previous.inverse() * Eigen::Isometry3d(moved[i])).matrix();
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
}

/// out = A * F for a rigid F (column-major 4x4 constants).
template <class T>
DIFFKIN_KERNEL_INLINE void compose(const Pose<T>& A, const Eigen::Matrix4d& F_in, Pose<T>& out) {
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

/// The batched walk (plan_batch_walk) for joint values `value`; s and c are the sines and
/// cosines of theta0 + value of the revolute and screw joints. Writes joint i's world axis
/// z_i and a point o_i on it (3 per joint) and returns T_w_e.
template <class T>
DIFFKIN_KERNEL_INLINE Pose<T> forward(const Chain& chain, const T* value, const T* s, const T* c, T* axes, T* origins) {
  Pose<T> A, E;
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) A.R[3 * col + row] = chain.batch_start(row, col);
  }
  for (int k = 0; k < 3; ++k) A.p[k] = chain.batch_start(k, 3);
  for (int i = 0; i < chain.size(); ++i) {
    const BatchLink& link = chain.batch_link[i];
    if (i > 0 && link.general) {
      compose(A, link.G, E);
      A = E;
    } else if (i > 0) {
      if (link.a != 0.0) {
        for (int k = 0; k < 3; ++k) A.p[k] = A.p[k] + link.a * A.R[k];
      }
      if (link.cos_alpha == 0.0) {  // a quarter turn: y' = +-z, z' = -+y
        for (int k = 0; k < 3; ++k) {
          const T y = A.R[3 + k], z = A.R[6 + k];
          A.R[3 + k] = link.sin_alpha > 0.0 ? z : -z;
          A.R[6 + k] = link.sin_alpha > 0.0 ? -y : y;
        }
      } else if (link.cos_alpha != 1.0 || link.sin_alpha != 0.0) {
        for (int k = 0; k < 3; ++k) {
          const T y = A.R[3 + k], z = A.R[6 + k];
          A.R[3 + k] = link.cos_alpha * y + link.sin_alpha * z;
          A.R[6 + k] = link.cos_alpha * z - link.sin_alpha * y;
        }
      }
    }
    for (int k = 0; k < 3; ++k) {
      axes[3 * i + k] = A.R[6 + k];
      origins[3 * i + k] = A.p[k];
    }
    const bool prismatic = chain.kind[i] == Chain::Prismatic;
    if (!prismatic || link.theta0 != 0.0) {
      const T ci = prismatic ? T(link.cos_theta0) : c[i], si = prismatic ? T(link.sin_theta0) : s[i];
      for (int k = 0; k < 3; ++k) {
        const T x = A.R[k], y = A.R[3 + k];
        A.R[k] = ci * x + si * y;
        A.R[3 + k] = ci * y - si * x;
      }
    }
    if (chain.kind[i] == Chain::Revolute) {
      if (link.d0 != 0.0) {
        for (int k = 0; k < 3; ++k) A.p[k] = A.p[k] + link.d0 * A.R[6 + k];
      }
    } else {
      const T shift = link.d0 + (prismatic ? value[i] : chain.pitch[i] * value[i]);
      for (int k = 0; k < 3; ++k) A.p[k] = A.p[k] + shift * A.R[6 + k];
    }
  }
  compose(A, chain.F_end, E);
  return E;
}

/// Frame selector of column(): 0 space, 1 body, 2 hybrid (Frame's order).
/// Writes joint i's Jacobian column, angular half w and linear half v, from its axis z and
/// origin o and the end-effector pose E (spec/CONVENTIONS.md §4).
template <class T>
DIFFKIN_KERNEL_INLINE void column(const Chain& chain, int i, int frame, const T* z, const T* o, const Pose<T>& E, T* w, T* v) {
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

#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic pop
#endif
