// Moving a pack's configurations between rows and lanes, for one level of the kernel
// (kernel/levels.hpp includes this file once per level, inside that level's namespace and
// target): register transposes of kLanes x kLanes tiles where the level has them.
// No include guard: it is meant to be included once per level.

/// The number of rows of a lane block of `rows` rows: rows rounded up to whole blocks of
/// kLanes rows, the unit transpose_lanes works in.
inline int block_rows(int rows) { return (rows + kLanes - 1) / kLanes * kLanes; }

#if DIFFKIN_KERNEL_ISA == 3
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

/// The mask of the first count lanes of a register (all of them from 8 on).
inline __mmask8 first_lanes(std::ptrdiff_t count) {
  return static_cast<__mmask8>(count >= 8 ? 0xff : (1u << count) - 1);
}
#elif DIFFKIN_KERNEL_ISA == 2
/// out[l] = lane l of in[0..4): a register transpose of a 4 x 4 tile.
DIFFKIN_KERNEL_INLINE void transpose_tile(const __m256d in[4], __m256d out[4]) {
  const __m256d ab_lo = _mm256_unpacklo_pd(in[0], in[1]), ab_hi = _mm256_unpackhi_pd(in[0], in[1]);
  const __m256d cd_lo = _mm256_unpacklo_pd(in[2], in[3]), cd_hi = _mm256_unpackhi_pd(in[2], in[3]);
  out[0] = _mm256_permute2f128_pd(ab_lo, cd_lo, 0x20);
  out[1] = _mm256_permute2f128_pd(ab_hi, cd_hi, 0x20);
  out[2] = _mm256_permute2f128_pd(ab_lo, cd_lo, 0x31);
  out[3] = _mm256_permute2f128_pd(ab_hi, cd_hi, 0x31);
}

/// The mask of the first count lanes of a register (all of them from 4 on).
inline __m256i first_lanes(std::ptrdiff_t count) {
  return _mm256_cmpgt_epi64(_mm256_set1_epi64x(count), _mm256_setr_epi64x(0, 1, 2, 3));
}

/// Stores the first count < 4 doubles of x at p, without masked stores (which take about
/// six cycles each on AVX2 processors, against one for a plain store).
DIFFKIN_KERNEL_INLINE void store_first(double* p, __m256d x, std::ptrdiff_t count) {
  const __m128d low = _mm256_castpd256_pd128(x);
  if (count >= 2) {
    _mm_storeu_pd(p, low);
    if (count == 3) _mm_store_sd(p + 2, _mm256_extractf128_pd(x, 1));
  } else if (count == 1) {
    _mm_store_sd(p, low);
  }
}
#elif DIFFKIN_KERNEL_ISA == 1
/// out[l] = lane l of in[0..2): a register transpose of a 2 x 2 tile.
DIFFKIN_KERNEL_INLINE void transpose_tile(const __m128d in[2], __m128d out[2]) {
  out[0] = _mm_unpacklo_pd(in[0], in[1]);
  out[1] = _mm_unpackhi_pd(in[0], in[1]);
}
#endif

/// Turns a block of packs into one contiguous run per lane: dst[l * rows + r] = src[r * kLanes + l]
/// for each lane l < kLanes and row r < rows. src holds block_rows(rows) packs, 64-byte
/// aligned (the padding rows are read, never written out); dst needs no alignment. This is
/// how the batched kernels store kLanes configurations' results, configuration after
/// configuration: a register transpose of kLanes x kLanes tiles.
DIFFKIN_KERNEL_INLINE void transpose_lanes(const double* src, int rows, double* dst) {
#if DIFFKIN_KERNEL_ISA == 3
  for (int r0 = 0; r0 < rows; r0 += 8) {
    __m512d in[8], lane[8];
    for (int k = 0; k < 8; ++k) in[k] = _mm512_load_pd(src + 8 * (r0 + k));
    transpose_tile(in, lane);
    const __mmask8 keep = first_lanes(rows - r0);
    for (int l = 0; l < 8; ++l) _mm512_mask_storeu_pd(dst + l * rows + r0, keep, lane[l]);
  }
#elif DIFFKIN_KERNEL_ISA == 2
  const int whole = rows / 4 * 4;
  for (int r0 = 0; r0 < whole; r0 += 4) {
    __m256d in[4], lane[4];
    for (int k = 0; k < 4; ++k) in[k] = _mm256_load_pd(src + 4 * (r0 + k));
    transpose_tile(in, lane);
    for (int l = 0; l < 4; ++l) _mm256_storeu_pd(dst + l * rows + r0, lane[l]);
  }
  if (whole < rows) {
    __m256d in[4], lane[4];
    for (int k = 0; k < 4; ++k) in[k] = _mm256_load_pd(src + 4 * (whole + k));
    transpose_tile(in, lane);
    for (int l = 0; l < 4; ++l) store_first(dst + l * rows + whole, lane[l], rows - whole);
  }
#elif DIFFKIN_KERNEL_ISA == 1
  const int whole = rows / 2 * 2;
  for (int r0 = 0; r0 < whole; r0 += 2) {
    const __m128d in[2] = {_mm_load_pd(src + 2 * r0), _mm_load_pd(src + 2 * r0 + 2)};
    __m128d lane[2];
    transpose_tile(in, lane);
    _mm_storeu_pd(dst + r0, lane[0]);
    _mm_storeu_pd(dst + rows + r0, lane[1]);
  }
  if (whole < rows) {
    dst[whole] = src[2 * whole];
    dst[rows + whole] = src[2 * whole + 1];
  }
#else
  for (int r = 0; r < rows; ++r) dst[r] = src[r];
#endif
}

/// The inverse of transpose_lanes: dst[c * kLanes + l] = src[l * cols + c] for each lane
/// l < kLanes and column c < cols, so that kLanes configurations of `cols` joint values
/// become one pack per joint. dst holds block_rows(cols) packs, 64-byte aligned.
DIFFKIN_KERNEL_INLINE void gather_lanes(const double* src, int cols, double* dst) {
#if DIFFKIN_KERNEL_ISA == 3
  for (int c0 = 0; c0 < cols; c0 += 8) {
    const __mmask8 keep = first_lanes(cols - c0);
    __m512d in[8], out[8];
    for (int l = 0; l < 8; ++l) in[l] = _mm512_maskz_loadu_pd(keep, src + l * cols + c0);
    transpose_tile(in, out);
    for (int k = 0; k < 8; ++k) _mm512_store_pd(dst + 8 * (c0 + k), out[k]);
  }
#elif DIFFKIN_KERNEL_ISA == 2
  for (int c0 = 0; c0 < cols; c0 += 4) {
    __m256d in[4], out[4];
    if (cols - c0 >= 4) {
      for (int l = 0; l < 4; ++l) in[l] = _mm256_loadu_pd(src + l * cols + c0);
    } else {
      const __m256i keep = first_lanes(cols - c0);
      for (int l = 0; l < 4; ++l) in[l] = _mm256_maskload_pd(src + l * cols + c0, keep);
    }
    transpose_tile(in, out);
    for (int k = 0; k < 4; ++k) _mm256_store_pd(dst + 4 * (c0 + k), out[k]);
  }
#else
  for (int c = 0; c < cols; ++c) {
    for (int l = 0; l < kLanes; ++l) dst[c * kLanes + l] = src[l * cols + c];
  }
#endif
}
