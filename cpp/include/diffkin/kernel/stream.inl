// Results written past the caches, for one level of the kernel (kernel/levels.hpp includes
// this file once per level, inside that level's namespace and target): whole cache lines
// with non-temporal stores. No include guard: it is meant to be included once per level.

/// Whether this level writes large results with non-temporal stores (every SIMD level).
inline constexpr bool kStreams = DIFFKIN_KERNEL_ISA > 0;

/// Copies count < 8 doubles from src to dst: masked moves with AVX-512, plain moves of 4, 2
/// and 1 doubles otherwise (AVX2's masked stores take about six cycles each).
DIFFKIN_KERNEL_INLINE void copy_few(const double* src, std::size_t count, double* dst) {
#if DIFFKIN_KERNEL_ISA == 3
  const __mmask8 keep = first_lanes(std::ptrdiff_t(count));
  _mm512_mask_storeu_pd(dst, keep, _mm512_maskz_loadu_pd(keep, src));
#elif DIFFKIN_KERNEL_ISA == 2
  if (count >= 4) {
    _mm256_storeu_pd(dst, _mm256_loadu_pd(src));
    src += 4, dst += 4, count -= 4;
  }
  if (count >= 2) {
    _mm_storeu_pd(dst, _mm_loadu_pd(src));
    src += 2, dst += 2, count -= 2;
  }
  if (count == 1) *dst = *src;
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
      if (take < 8)
        copy_few(src, take, next_);
      else
        std::memcpy(next_, src, take * sizeof(double));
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
#if DIFFKIN_KERNEL_ISA > 0
    _mm_sfence();
#endif
  }

 private:
  /// One line, 64 bytes from src to the line-aligned dst.
  static DIFFKIN_KERNEL_INLINE void stream(double* dst, const double* src) {
#if DIFFKIN_KERNEL_ISA == 3
    _mm512_stream_pd(dst, _mm512_loadu_pd(src));
#elif DIFFKIN_KERNEL_ISA == 2
    _mm256_stream_pd(dst, _mm256_loadu_pd(src));
    _mm256_stream_pd(dst + 4, _mm256_loadu_pd(src + 4));
#elif DIFFKIN_KERNEL_ISA == 1
    for (int k = 0; k < 8; k += 2) _mm_stream_pd(dst + k, _mm_loadu_pd(src + k));
#else
    std::memcpy(dst, src, 8 * sizeof(double));
#endif
  }

  double* next_;                // where the next double goes
  std::size_t head_;            // doubles before next_ reaches a line boundary, at first
  alignas(64) double line_[8];  // the waiting doubles, which go from next_ - waiting_ on
  std::size_t waiting_ = 0;
};
