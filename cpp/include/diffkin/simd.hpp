// diffkin: which SIMD level of the kernel runs (spec/CONVENTIONS.md §14). One build carries
// several (kernel/levels.hpp); the best that the processor runs is chosen at first use, the
// environment variable DIFFKIN_SIMD may name a lower one, and set_simd_level changes it.
#pragma once

#include <atomic>
#include <cstdlib>
#include <string>
#include <vector>

#include "error.hpp"
#include "kernel/levels.hpp"
#include "types.hpp"

namespace diffkin {

inline constexpr Names<SimdLevel, 4> simd_level_names{errc::unknown_simd_level,
                                                      {{{SimdLevel::Scalar, "scalar"},
                                                        {SimdLevel::SSE2, "sse2"},
                                                        {SimdLevel::AVX2, "avx2"},
                                                        {SimdLevel::AVX512, "avx512"}}}};

/// The id of a level: "scalar", "sse2", "avx2" or "avx512".
inline const char* simd_level_id(SimdLevel level) { return simd_level_names.id(level); }

/// The level of the given id; `where` names its source in the error. Throws
/// Error(unknown_simd_level): "<where>: expected one of scalar, sse2, avx2, avx512, got "x"".
inline SimdLevel simd_level_of(const std::string& id, const std::string& where = "simd level") {
  std::string ids;
  for (const Named<SimdLevel>& entry : simd_level_names.entries) {
    if (id == entry.id) return entry.value;
    ids += (ids.empty() ? "" : ", ") + std::string(entry.id);
  }
  throw Error(errc::unknown_simd_level, where + ": expected one of " + ids + ", got " + names_detail::quoted(id));
}

/// Whether this processor runs the level's instructions (and the system saves their registers).
inline bool processor_runs(SimdLevel level) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  switch (level) {
    case SimdLevel::Scalar:
    case SimdLevel::SSE2:
      return true;
    case SimdLevel::AVX2:
      return avx2;
    case SimdLevel::AVX512:
      return avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl");
  }
  return false;
#else
  return level == SimdLevel::Scalar;
#endif
}

/// The levels that this build carries and this processor runs, lowest first: the last is the
/// one used unless DIFFKIN_SIMD or set_simd_level says otherwise.
inline std::vector<SimdLevel> simd_levels() {
  std::vector<SimdLevel> out;
  for (const Named<SimdLevel>& entry : simd_level_names.entries) {
    if (kernel::compiled_level(entry.value) && processor_runs(entry.value)) out.push_back(entry.value);
  }
  return out;
}

namespace kernel {

/// The ids of the levels, "scalar, sse2, avx2", for messages.
inline std::string level_list(const std::vector<SimdLevel>& levels) {
  std::string out;
  for (SimdLevel level : levels) out += (out.empty() ? "" : ", ") + std::string(simd_level_id(level));
  return out;
}

/// The level's table, where this build carries it and this processor runs it. Throws
/// Error(unsupported_simd_level) naming `where`.
inline const Level& usable_level(SimdLevel level, const std::string& where) {
  const Level* table = compiled_level(level);
  if (!table || !processor_runs(level)) {
    throw Error(errc::unsupported_simd_level, where + ": " + simd_level_id(level) + " is not among the levels that " +
                                                  (table ? "this processor runs" : "this build carries") + " (" +
                                                  level_list(simd_levels()) + ")");
  }
  return *table;
}

/// The level in use: null until first chosen.
inline std::atomic<const Level*>& chosen_level() {
  static std::atomic<const Level*> chosen{nullptr};
  return chosen;
}

/// The table of the level in use, chosen on first use: DIFFKIN_SIMD where set, else the best
/// level. Throws Error(unknown_simd_level, unsupported_simd_level) while DIFFKIN_SIMD names
/// one it cannot use.
inline const Level& active() {
  const Level* table = chosen_level().load(std::memory_order_acquire);
  if (table) return *table;
  const char* requested = std::getenv("DIFFKIN_SIMD");
  if (requested && *requested) {
    table = &usable_level(simd_level_of(requested, "DIFFKIN_SIMD"), std::string("DIFFKIN_SIMD=") + requested);
  } else {
    for (SimdLevel level : {SimdLevel::AVX512, SimdLevel::AVX2, SimdLevel::SSE2, SimdLevel::Scalar}) {
      table = compiled_level(level);
      if (table && processor_runs(level)) break;
    }
  }
  const Level* expected = nullptr;
  if (!chosen_level().compare_exchange_strong(expected, table, std::memory_order_acq_rel)) table = expected;
  return *table;
}

}  // namespace kernel

/// The SIMD level that batches and single evaluations use. Throws
/// Error(unknown_simd_level, unsupported_simd_level) while DIFFKIN_SIMD names one it cannot use.
inline SimdLevel simd_level() { return kernel::active().id; }

/// Makes every later evaluation, on any thread, use the given level. Throws
/// Error(unsupported_simd_level) for a level this build does not carry or this processor does
/// not run.
inline void set_simd_level(SimdLevel level) {
  kernel::chosen_level().store(&kernel::usable_level(level, "set_simd_level"), std::memory_order_release);
}

}  // namespace diffkin
