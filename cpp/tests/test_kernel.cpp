// The kernel's SIMD levels compiled once for the test programs (kernel/levels.hpp: every test
// file defines DIFFKIN_SEPARATE_KERNEL, this one DIFFKIN_KERNEL_IMPLEMENTATION as well), and the
// test of what only this file sees: each level's LineStream, the non-temporal writer of
// results larger than the caches. Alone in its file so that a build may compile it apart:
// make test-cpp-clang compiles it at -O0 under the sanitizers (DIFFKIN_KERNEL_TEST_OPTIONS).
#include <algorithm>
#include <iterator>

#include "support.hpp"

namespace diffkin::test {
namespace {

/// From every start within a cache line, runs of lengths that end inside lines, on their
/// boundaries and past several of them, and runs of none, through one level's LineStream.
template <class LineStream>
void expect_line_stream_writes_every_double_once() {
  alignas(64) double src[64];
  for (int i = 0; i < 64; ++i) src[i] = i + 1.0;
  alignas(64) double memory[160];
  const std::vector<std::vector<std::size_t>> runs = {
      {}, {0}, {3}, {8}, {5, 3}, {5, 13, 0, 8, 36}, {1, 1, 1, 1, 1, 1, 1, 1, 1}, {64, 7, 9}};
  for (int start = 0; start < 8; ++start) {
    for (const std::vector<std::size_t>& lengths : runs) {
      std::fill(std::begin(memory), std::end(memory), -1.0);
      std::vector<double> expected(std::begin(memory), std::end(memory));
      LineStream stream(memory + start);
      std::size_t at = start;
      for (std::size_t length : lengths) {
        stream.write(src, length);
        std::copy(src, src + length, expected.begin() + at);
        at += length;
      }
      stream.finish();
      for (int i = 0; i < 160; ++i)
        EXPECT_EQ(memory[i], expected[i]) << "start " << start << ", " << lengths.size() << " runs, at " << i;
    }
  }
}

TEST(Kernel, LineStreamWritesEveryDoubleOnce) {
  // The LineStream of the level in use (each level's test run sets DIFFKIN_SIMD).
  switch (simd_level()) {
    case SimdLevel::Scalar:
      expect_line_stream_writes_every_double_once<kernel::scalar::LineStream>();
      break;
#if defined(DIFFKIN_KERNEL_HAS_SSE2)
    case SimdLevel::SSE2:
      expect_line_stream_writes_every_double_once<kernel::sse2::LineStream>();
      break;
#endif
#if defined(DIFFKIN_KERNEL_HAS_AVX2)
    case SimdLevel::AVX2:
      expect_line_stream_writes_every_double_once<kernel::avx2::LineStream>();
      break;
#endif
#if defined(DIFFKIN_KERNEL_HAS_AVX512)
    case SimdLevel::AVX512:
      expect_line_stream_writes_every_double_once<kernel::avx512::LineStream>();
      break;
#endif
    default:
      FAIL() << "no LineStream for the level in use";
  }
}

}  // namespace
}  // namespace diffkin::test
