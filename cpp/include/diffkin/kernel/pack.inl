// The SIMD pack of one level of the kernel (kernel/levels.hpp includes this file once per
// level, inside that level's namespace and target): kLanes doubles, one configuration per
// lane, with the arithmetic the walk is written in. At the scalar level a pack is a double.
// No include guard: it is meant to be included once per level.

/// The number of configurations a pack holds.
inline constexpr int kLanes = DIFFKIN_KERNEL_LANES;

#if DIFFKIN_KERNEL_ISA == 0

using Pack = double;

inline double load_pack(const double* p) { return *p; }
inline void store_pack(double x, double* p) { *p = x; }
inline double loadu_pack(const double* p) { return *p; }
inline void storeu_pack(double x, double* p) { *p = x; }
inline double lane(double x, int) { return x; }
inline void set_lane(double& x, int, double value) { x = value; }
inline double abs_of(double x) { return std::abs(x); }
inline double max_of(double a, double b) { return a < b ? b : a; }
inline bool any_above(double x, double bound) { return x > bound; }
inline bool all_at_most(double x, double bound) { return x <= bound; }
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

#else

#if DIFFKIN_KERNEL_ISA == 1
using Native = __m128d;
#elif DIFFKIN_KERNEL_ISA == 2
using Native = __m256d;
#elif DIFFKIN_KERNEL_ISA == 3
using Native = __m512d;
#endif

/// The lanes' bits as unsigned integers, for the sign and quadrant logic of sincos.
typedef std::uint64_t Bits __attribute__((vector_size(8 * DIFFKIN_KERNEL_LANES), __may_alias__));

/// kLanes doubles in one register, with the arithmetic of GCC and Clang vector types: the
/// walk, written for a double, reads the same for a Pack. May alias doubles, so that the
/// batch buffers (rows of doubles, 64-byte aligned) can be read as packs.
struct __attribute__((__may_alias__)) Pack {
  Native v;
  Pack() = default;
#if DIFFKIN_KERNEL_ISA == 1
  Pack(double x) : v(_mm_set1_pd(x)) {}
#elif DIFFKIN_KERNEL_ISA == 2
  Pack(double x) : v(_mm256_set1_pd(x)) {}
#elif DIFFKIN_KERNEL_ISA == 3
  Pack(double x) : v(_mm512_set1_pd(x)) {}
#endif
  explicit Pack(Native x) : v(x) {}
  friend DIFFKIN_KERNEL_INLINE Pack operator+(const Pack& a, const Pack& b) { return Pack(a.v + b.v); }
  friend DIFFKIN_KERNEL_INLINE Pack operator-(const Pack& a, const Pack& b) { return Pack(a.v - b.v); }
  friend DIFFKIN_KERNEL_INLINE Pack operator*(const Pack& a, const Pack& b) { return Pack(a.v * b.v); }
  friend DIFFKIN_KERNEL_INLINE Pack operator-(const Pack& a) { return Pack(-a.v); }
  DIFFKIN_KERNEL_INLINE Pack& operator+=(const Pack& b) {
    v += b.v;
    return *this;
  }
};

/// The pack at p, 64-byte aligned (a whole pack's size where that is less).
DIFFKIN_KERNEL_INLINE Pack load_pack(const double* p) { return *reinterpret_cast<const Pack*>(p); }
DIFFKIN_KERNEL_INLINE void store_pack(const Pack& x, double* p) { *reinterpret_cast<Pack*>(p) = x; }
/// The pack at p, any alignment.
DIFFKIN_KERNEL_INLINE Pack loadu_pack(const double* p) {
  Pack x;
  std::memcpy(&x, p, sizeof x);
  return x;
}
DIFFKIN_KERNEL_INLINE void storeu_pack(const Pack& x, double* p) { std::memcpy(p, &x, sizeof x); }
inline double lane(const Pack& x, int i) { return x.v[i]; }
inline void set_lane(Pack& x, int i, double value) { x.v[i] = value; }
DIFFKIN_KERNEL_INLINE Bits bits_of(const Pack& x) { return reinterpret_cast<const Bits&>(x.v); }
DIFFKIN_KERNEL_INLINE Pack from_bits(const Bits& bits) { return Pack(reinterpret_cast<const Native&>(bits)); }
DIFFKIN_KERNEL_INLINE Pack abs_of(const Pack& x) { return from_bits(bits_of(x) & ~(std::uint64_t(1) << 63)); }

#if DIFFKIN_KERNEL_ISA == 1
DIFFKIN_KERNEL_INLINE Pack max_of(const Pack& a, const Pack& b) { return Pack(_mm_max_pd(a.v, b.v)); }
inline bool any_above(const Pack& x, double bound) {
  return _mm_movemask_pd(_mm_cmpgt_pd(x.v, _mm_set1_pd(bound))) != 0;
}
inline bool all_at_most(const Pack& x, double bound) {
  return _mm_movemask_pd(_mm_cmple_pd(x.v, _mm_set1_pd(bound))) == 3;
}
#elif DIFFKIN_KERNEL_ISA == 2
DIFFKIN_KERNEL_INLINE Pack max_of(const Pack& a, const Pack& b) { return Pack(_mm256_max_pd(a.v, b.v)); }
inline bool any_above(const Pack& x, double bound) {
  return _mm256_movemask_pd(_mm256_cmp_pd(x.v, _mm256_set1_pd(bound), _CMP_GT_OQ)) != 0;
}
inline bool all_at_most(const Pack& x, double bound) {
  return _mm256_movemask_pd(_mm256_cmp_pd(x.v, _mm256_set1_pd(bound), _CMP_LE_OQ)) == 15;
}
#elif DIFFKIN_KERNEL_ISA == 3
DIFFKIN_KERNEL_INLINE Pack max_of(const Pack& a, const Pack& b) { return Pack(_mm512_max_pd(a.v, b.v)); }
inline bool any_above(const Pack& x, double bound) {
  return _mm512_cmp_pd_mask(x.v, _mm512_set1_pd(bound), _CMP_GT_OQ) != 0;
}
inline bool all_at_most(const Pack& x, double bound) {
  return _mm512_cmp_pd_mask(x.v, _mm512_set1_pd(bound), _CMP_LE_OQ) == 0xff;
}
#endif

#endif
