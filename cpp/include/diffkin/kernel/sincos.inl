// sin and cos for one level of the kernel (kernel/levels.hpp includes this file once per
// level, inside that level's namespace and target), on doubles or packs alike.
// No include guard: it is meant to be included once per level.

/// |x| beyond which the three-part reduction below loses accuracy; such angles go to std::sin.
inline constexpr double kSincosRange = 1e5;

/// sin x[g] and cos x[g] of G angles, for |x| <= kSincosRange within 2 ulp: reduction by
/// pi/2 in three parts (Cody-Waite), then the minimax polynomials of fdlibm's __kernel_sin and
/// __kernel_cos on [-pi/4, pi/4]. The same code for every T, so that a batch and the single path agree to
/// rounding (the compiler may fuse a multiply and an add in one and not the other).
template <int G, class T>
DIFFKIN_KERNEL_INLINE void sincos_group(const T* x, T* s, T* c) {
  constexpr double two_over_pi = 6.36619772367581382433e-01;
  constexpr double pio2_1 = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double pio2_2 = 6.07710050650619224932e-11;  // next 33 bits
  constexpr double pio2_3 = 2.02226624879595063154e-21;  // the rest
  // x * 2/pi + 1.5 * 2^52 rounds to the integer k nearest x * 2/pi plus 1.5 * 2^52, whose
  // low mantissa bits are k's (for |k| < 2^51): bit 0 picks the polynomial, bit 1 of k
  // (of k + 1) is the sign of the sine (of the cosine).
  constexpr double shifter = 6755399441055744.0;
  // Each step for all G angles in turn, so that a pack level loads each constant once for G.
  T shifted[G], r[G], z[G], sin_r[G], cos_r[G];
  for (int g = 0; g < G; ++g) shifted[g] = x[g] * two_over_pi + shifter;
  for (int g = 0; g < G; ++g) {
    const T k = shifted[g] - shifter;
    r[g] = ((x[g] - k * pio2_1) - k * pio2_2) - k * pio2_3;
    z[g] = r[g] * r[g];
  }
  constexpr double S[6] = {-1.66666666666666324348e-01, 8.33333333332248946124e-03,  -1.98412698298579493134e-04,
                           2.75573137070700676789e-06,  -2.50507602534068634195e-08, 1.58969099521155010221e-10};
  constexpr double C[6] = {4.16666666666666019037e-02,  -1.38888888888741095749e-03, 2.48015872894767294178e-05,
                           -2.75573143513906633035e-07, 2.08757232129817482790e-09,  -1.13596475577881948265e-11};
  T sin_poly[G], cos_poly[G];
  for (int g = 0; g < G; ++g) sin_poly[g] = S[4] + z[g] * S[5];
  for (int g = 0; g < G; ++g) cos_poly[g] = C[4] + z[g] * C[5];
  for (int j = 3; j >= 0; --j) {
    for (int g = 0; g < G; ++g) sin_poly[g] = S[j] + z[g] * sin_poly[g];
    for (int g = 0; g < G; ++g) cos_poly[g] = C[j] + z[g] * cos_poly[g];
  }
  for (int g = 0; g < G; ++g) {
    sin_r[g] = r[g] + r[g] * z[g] * sin_poly[g];
    cos_r[g] = 1.0 - 0.5 * z[g] + z[g] * z[g] * cos_poly[g];
  }
  for (int g = 0; g < G; ++g) {
    const auto quadrant = bits_of(shifted[g]);
    const auto odd = 0 - (quadrant & 1);  // all ones where k is odd
    const auto sin_bits = bits_of(sin_r[g]), cos_bits = bits_of(cos_r[g]);
    s[g] = from_bits(((cos_bits & odd) | (sin_bits & ~odd)) ^ ((quadrant & 2) << 62));
    c[g] = from_bits(((sin_bits & odd) | (cos_bits & ~odd)) ^ (((quadrant + 1) & 2) << 62));
  }
}

/// sincos of one angle.
template <class T>
DIFFKIN_KERNEL_INLINE void sincos(const T& x, T& s, T& c) {
  sincos_group<1>(&x, &s, &c);
}

/// sin and cos of the angles x[0 .. n) (any alignment), a pack at a time, so that a robot's
/// joints take one or two vector calls; angles beyond kSincosRange use std::sin. The buffers
/// hold n rounded up to whole packs; x's padding must be finite (zero, say).
inline void sincos_padded(const double* x, double* s, double* c, int n) {
  bool in_range = true;
  for (int i = 0; i < n; i += kLanes) {
    const Pack xv = loadu_pack(x + i);
    Pack sv, cv;
    sincos(xv, sv, cv);
    storeu_pack(sv, s + i);
    storeu_pack(cv, c + i);
    in_range = in_range && all_at_most(abs_of(xv), kSincosRange);
  }
  if (in_range) return;
  for (int i = 0; i < n; ++i) {
    if (!(std::abs(x[i]) <= kSincosRange)) {
      s[i] = std::sin(x[i]);
      c[i] = std::cos(x[i]);
    }
  }
}
