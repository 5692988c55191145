// diffkin::kernel: the kernel compiled once per SIMD level, each level in a namespace of its
// own (scalar, sse2, avx2, avx512) with the compiler's target attributes for its
// instructions, and the table of the levels that this build carries. Which one runs is
// chosen at run time (diffkin/simd.hpp), so that one build serves every x86-64 processor.
//
// Which levels a build carries: on x86-64 with GCC or Clang all four (DIFFKIN_SIMD_DISPATCH,
// on by default); with DIFFKIN_SIMD_DISPATCH=0 the scalar level and the one the compiler's
// flags target (-march=native: the direct path, no other code); elsewhere the scalar level.
//
// Header-only, every translation unit that evaluates a Robot compiles every level (about 20 s
// of compiler time each with GCC). A project of several translation units may compile them
// once instead: define DIFFKIN_SEPARATE_KERNEL in all of them, and DIFFKIN_KERNEL_IMPLEMENTATION
// as well in exactly one, which then defines kernel::compiled_level for the others.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>

#include "../types.hpp"
#include "buffers.hpp"
#include "chain.hpp"

#if !defined(DIFFKIN_SIMD_DISPATCH)
#if (defined(__x86_64__) || defined(_M_X64)) && (defined(__GNUC__) || defined(__clang__))
#define DIFFKIN_SIMD_DISPATCH 1
#else
#define DIFFKIN_SIMD_DISPATCH 0
#endif
#endif

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define DIFFKIN_KERNEL_HAS_SSE2 1
#if DIFFKIN_SIMD_DISPATCH || (defined(__AVX2__) && defined(__FMA__))
#define DIFFKIN_KERNEL_HAS_AVX2 1
#endif
#if DIFFKIN_SIMD_DISPATCH || (defined(__AVX512F__) && defined(__AVX512DQ__) && defined(__AVX512VL__))
#define DIFFKIN_KERNEL_HAS_AVX512 1
#endif
#include <immintrin.h>
#endif

/// Inlined into the batched kernel's loop, whatever the compiler's size heuristics say.
#if defined(__GNUC__)
#define DIFFKIN_KERNEL_INLINE inline __attribute__((always_inline))
#else
#define DIFFKIN_KERNEL_INLINE inline
#endif

/// Unrolls a loop over the joints whose count is known when compiled (evaluate_packs' kJoints).
#if defined(__clang__)
#define DIFFKIN_KERNEL_UNROLL _Pragma("clang loop unroll_count(8)")
#elif defined(__GNUC__)
#define DIFFKIN_KERNEL_UNROLL _Pragma("GCC unroll 8")
#else
#define DIFFKIN_KERNEL_UNROLL
#endif

#if !defined(DIFFKIN_SEPARATE_KERNEL) || defined(DIFFKIN_KERNEL_IMPLEMENTATION)
#define DIFFKIN_KERNEL_DEFINED 1
#endif

#if defined(DIFFKIN_KERNEL_DEFINED)
#if defined(__GNUC__)
#pragma GCC diagnostic push
// Packs go by value between the kernel's functions, all of one target, all inlined: the
// note that 32- and 64-byte vector arguments changed ABI in GCC 4.6 concerns none of them.
#pragma GCC diagnostic ignored "-Wpsabi"
#if !defined(__clang__) && __GNUC__ < 13
// GCC 12 warns of an uninitialised variable inside its own AVX-512 intrinsics (the
// _mm512_undefined_pd they start from) wherever they are inlined, as they are here.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#endif

namespace diffkin {
namespace kernel {
namespace scalar {
#define DIFFKIN_KERNEL_ISA 0
#define DIFFKIN_KERNEL_LANES 1
#include "level.inl"
#undef DIFFKIN_KERNEL_LANES
#undef DIFFKIN_KERNEL_ISA
}  // namespace scalar
}  // namespace kernel
}  // namespace diffkin

#if defined(DIFFKIN_KERNEL_HAS_SSE2)
namespace diffkin {
namespace kernel {
namespace sse2 {
#define DIFFKIN_KERNEL_ISA 1
#define DIFFKIN_KERNEL_LANES 2
#include "level.inl"
#undef DIFFKIN_KERNEL_LANES
#undef DIFFKIN_KERNEL_ISA
}  // namespace sse2
}  // namespace kernel
}  // namespace diffkin
#endif

#if defined(DIFFKIN_KERNEL_HAS_AVX2)
#if DIFFKIN_SIMD_DISPATCH && defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2,fma"))), apply_to = function)
#elif DIFFKIN_SIMD_DISPATCH
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#endif
namespace diffkin {
namespace kernel {
namespace avx2 {
#define DIFFKIN_KERNEL_ISA 2
#define DIFFKIN_KERNEL_LANES 4
#include "level.inl"
#undef DIFFKIN_KERNEL_LANES
#undef DIFFKIN_KERNEL_ISA
}  // namespace avx2
}  // namespace kernel
}  // namespace diffkin
#if DIFFKIN_SIMD_DISPATCH && defined(__clang__)
#pragma clang attribute pop
#elif DIFFKIN_SIMD_DISPATCH
#pragma GCC pop_options
#endif
#endif

#if defined(DIFFKIN_KERNEL_HAS_AVX512)
#if DIFFKIN_SIMD_DISPATCH && defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2,fma,avx512f,avx512dq,avx512vl"))), apply_to = function)
#elif DIFFKIN_SIMD_DISPATCH
#pragma GCC push_options
#pragma GCC target("avx2,fma,avx512f,avx512dq,avx512vl")
#endif
namespace diffkin {
namespace kernel {
namespace avx512 {
#define DIFFKIN_KERNEL_ISA 3
#define DIFFKIN_KERNEL_LANES 8
#include "level.inl"
#undef DIFFKIN_KERNEL_LANES
#undef DIFFKIN_KERNEL_ISA
}  // namespace avx512
}  // namespace kernel
}  // namespace diffkin
#if DIFFKIN_SIMD_DISPATCH && defined(__clang__)
#pragma clang attribute pop
#elif DIFFKIN_SIMD_DISPATCH
#pragma GCC pop_options
#endif
#endif

#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
#endif  // DIFFKIN_KERNEL_DEFINED

namespace diffkin {
namespace kernel {

/// One level's evaluations (kernel/evaluate.inl).
struct Level {
  SimdLevel id;
  int lanes;  // configurations a pack holds
  void (*evaluate_one)(const Chain&, const double* q, const Frame* frame, SingleBuffers&);
  void (*evaluate_batch)(const Chain&, Frame, const BatchJob&, std::size_t first_pack, std::size_t last_pack,
                         BatchBuffers&);
  void (*sincos)(const double* x, double* s, double* c, int n);
  bool (*all_within)(const double* x, std::size_t count, double bound);
};

/// The level's table, or null where this build does not carry it.
#if !defined(DIFFKIN_KERNEL_DEFINED)
const Level* compiled_level(SimdLevel id);  // in the translation unit that defines DIFFKIN_KERNEL_IMPLEMENTATION
#else
#if defined(DIFFKIN_SEPARATE_KERNEL)
const Level* compiled_level(SimdLevel id) {
#else
inline const Level* compiled_level(SimdLevel id) {
#endif
  static const Level scalar_level{
      SimdLevel::Scalar, 1, scalar::evaluate_one, scalar::evaluate_batch, scalar::sincos_padded, scalar::all_within};
#if defined(DIFFKIN_KERNEL_HAS_SSE2)
  static const Level sse2_level{SimdLevel::SSE2, 2, sse2::evaluate_one, sse2::evaluate_batch, sse2::sincos_padded,
                                sse2::all_within};
#endif
#if defined(DIFFKIN_KERNEL_HAS_AVX2)
  static const Level avx2_level{SimdLevel::AVX2, 4, avx2::evaluate_one, avx2::evaluate_batch, avx2::sincos_padded,
                                avx2::all_within};
#endif
#if defined(DIFFKIN_KERNEL_HAS_AVX512)
  static const Level avx512_level{
      SimdLevel::AVX512, 8, avx512::evaluate_one, avx512::evaluate_batch, avx512::sincos_padded, avx512::all_within};
#endif
  switch (id) {
    case SimdLevel::Scalar:
      return &scalar_level;
#if defined(DIFFKIN_KERNEL_HAS_SSE2)
    case SimdLevel::SSE2:
      return &sse2_level;
#endif
#if defined(DIFFKIN_KERNEL_HAS_AVX2)
    case SimdLevel::AVX2:
      return &avx2_level;
#endif
#if defined(DIFFKIN_KERNEL_HAS_AVX512)
    case SimdLevel::AVX512:
      return &avx512_level;
#endif
    default:
      return nullptr;
  }
}
#endif

}  // namespace kernel
}  // namespace diffkin
