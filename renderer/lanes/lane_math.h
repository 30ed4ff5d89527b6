// Transcendental functions written once for every lane type, so that the scalar reference and every SIMD
// width share one implementation (libm and Highway's contrib math would each round differently). Range
// reduction plus truncated series, evaluated by Horner's rule (Estrin's scheme in log); term counts are
// chosen per precision so the truncation error is below the type's rounding (a few ulp overall, checked
// against libm by test_lane_math). Inputs are finite.
#if defined(BULBFARM_KERNEL_LANE_MATH_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_KERNEL_LANE_MATH_H_
#undef BULBFARM_KERNEL_LANE_MATH_H_
#else
#define BULBFARM_KERNEL_LANE_MATH_H_
#endif

#include "renderer/lanes/lanes.h"

HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

namespace detail {
template <class F>
constexpr bool kIsDouble = sizeof(Elem<F>) == 8;
template <class F>
HWY_INLINE F c(double v) {
  return F(static_cast<Elem<F>>(v));
}
}  // namespace detail

// sum c[k] x^k by Estrin's scheme: pairs (c[2j] + c[2j+1] x) combined with x^2, then x^4, ... The
// dependency chain is log2(N) multiply-adds deep instead of Horner's N - 1, which matters where a series
// sits on a march step's critical path (the DE's log).
template <class F, int N>
HWY_INLINE F estrin(F x, const double (&c)[N]) {
  F t[N];
  for (int k = 0; k < N; ++k) t[k] = F(static_cast<Elem<F>>(c[k]));
  int n = N;
  for (F p = x;; p = p * p) {
    const int half = (n + 1) / 2;
    for (int j = 0; j < half; ++j) t[j] = 2 * j + 1 < n ? t[2 * j] + t[2 * j + 1] * p : t[2 * j];
    n = half;
    if (n == 1) return t[0];
  }
}

// Natural log for x > 0 (normal numbers). log x = e ln2 + 2 atanh(s), s = (m-1)/(m+1), m in [sqrt.5, sqrt2).
template <class F>
HWY_INLINE F log(F x) {
  using detail::c;
  F e;
  F m = split_exponent(x, &e);
  const auto big = m > c<F>(1.41421356237309504880);
  m = select(big, m * c<F>(0.5), m);
  e = select(big, e + c<F>(1), e);
  const F s = (m - c<F>(1)) / (m + c<F>(1));
  const F s2 = s * s;
  // atanh(s) / s = sum s^2k / (2k + 1); |s| <= 0.1716
  static constexpr double kFloatTerms[] = {1, 1.0 / 3, 1.0 / 5, 1.0 / 7, 1.0 / 9, 1.0 / 11};
  static constexpr double kDoubleTerms[] = {1,        1.0 / 3,  1.0 / 5,  1.0 / 7,  1.0 / 9, 1.0 / 11,
                                            1.0 / 13, 1.0 / 15, 1.0 / 17, 1.0 / 19, 1.0 / 21};
  F p;
  if constexpr (detail::kIsDouble<F>)
    p = estrin(s2, kDoubleTerms);
  else
    p = estrin(s2, kFloatTerms);
  // ln2 split in two so e*ln2 stays exact for the exponents we meet.
  return e * c<F>(0.693145751953125) + (e * c<F>(1.428606820309417232e-06) + c<F>(2) * s * p);
}

// e^x, clamped to the normal range. x = k ln2 + r, |r| <= ln2/2, e^r by its series.
template <class F>
HWY_INLINE F exp(F x) {
  using detail::c;
  constexpr double kMax = detail::kIsDouble<F> ? 709.0 : 88.0;
  x = clamp(x, c<F>(-kMax), c<F>(kMax));
  const F k = floor(x * c<F>(1.44269504088896340736) + c<F>(0.5));
  const F r = (x - k * c<F>(0.693145751953125)) - k * c<F>(1.428606820309417232e-06);
  constexpr int kTerms = detail::kIsDouble<F> ? 14 : 9;  // r^n / n! for n < kTerms
  double fact = 1;
  for (int n = 1; n < kTerms; ++n) fact *= n;
  F p = c<F>(1.0 / fact);
  for (int n = kTerms - 1; n >= 1; --n) {
    fact /= n;
    p = p * r + c<F>(1.0 / fact);
  }
  // Split 2^k so that k = -126 .. 127 (float) never leaves the normal range of pow2i.
  const F k1 = floor(k * c<F>(0.5));
  return p * pow2i(k1) * pow2i(k - k1);
}

// x^y for x > 0.
template <class F>
HWY_INLINE F pow(F x, F y) {
  return exp(y * log(x));
}

// x^n for a small integer n >= 0 by repeated squaring; n is the same for every lane.
template <class F>
HWY_INLINE F powi(F x, int n) {
  F result = detail::c<F>(1);
  while (n > 0) {
    if (n & 1) result = result * x;
    n >>= 1;
    if (n) x = x * x;
  }
  return result;
}

// x^y for x > 0 and an exponent the same for every lane (a formula's parameter): by repeated squaring where y
// is a whole number up to 64 (a power-9 bulb's r^8 in three multiplications instead of a log and an exp),
// else pow.
template <class F>
HWY_INLINE F pow_uniform(F x, double y) {
  if (y >= 0 && y <= 64 && y == static_cast<double>(static_cast<int>(y))) return powi(x, static_cast<int>(y));
  return pow(x, detail::c<F>(y));
}

// sin and cos of x together (the DE always wants both). Reduce by pi/2 (Cody-Waite, three parts).
template <class F>
HWY_INLINE void sincos(F x, F* s_out, F* c_out) {
  using detail::c;
  const F q = floor(x * c<F>(0.63661977236758134308) + c<F>(0.5));
  F r = x - q * c<F>(1.5703125);
  r = r - q * c<F>(4.8375129699707031250e-04);
  r = r - q * c<F>(7.5497899548918821e-08);
  const F r2 = r * r;
  constexpr int kTerms = detail::kIsDouble<F> ? 11 : 7;  // |r| <= pi/4
  // sin r = r (1 - r2/3! + ...), cos r = 1 - r2/2! + ...
  F ps = c<F>(0), pc = c<F>(0);
  for (int k = kTerms - 1; k >= 0; --k) {
    double f_odd = 1, f_even = 1;
    for (int n = 2; n <= 2 * k + 1; ++n) f_odd *= n;
    for (int n = 2; n <= 2 * k; ++n) f_even *= n;
    const double sign = (k % 2) ? -1.0 : 1.0;
    ps = ps * r2 + c<F>(sign / f_odd);
    pc = pc * r2 + c<F>(sign / f_even);
  }
  const F sr = r * ps, cr = pc;
  // Quadrant q mod 4: 0 (s, c), 1 (c, -s), 2 (-s, -c), 3 (-c, s).
  const F qm = q - c<F>(4) * floor(q * c<F>(0.25));
  // Named first: on the scalar path these are bools, and Clang warns about '|' on a call's result.
  const auto q1 = qm == c<F>(1), q2 = qm == c<F>(2), q3 = qm == c<F>(3);
  const auto odd = q1 | q3;
  const auto neg_s = q2 | q3;
  const auto neg_c = q1 | q2;
  const F s = select(odd, cr, sr);
  const F co = select(odd, sr, cr);
  *s_out = select(neg_s, -s, s);
  *c_out = select(neg_c, -co, co);
}

// atan for x >= 0: reduce to |u| <= tan(pi/8) via atan x = pi/2 - atan(1/x) and pi/4 + atan((t-1)/(t+1)).
template <class F>
HWY_INLINE F atan_nonneg(F x) {
  using detail::c;
  const auto inv = x > c<F>(1);
  const F t = select(inv, c<F>(1) / x, x);
  const auto shift = t > c<F>(0.41421356237309504880);
  const F u = select(shift, (t - c<F>(1)) / (t + c<F>(1)), t);
  const F u2 = u * u;
  constexpr int kTerms = detail::kIsDouble<F> ? 22 : 11;
  F p = c<F>(((kTerms - 1) % 2 ? -1.0 : 1.0) / (2 * kTerms - 1));
  for (int k = kTerms - 2; k >= 0; --k) p = p * u2 + c<F>((k % 2 ? -1.0 : 1.0) / (2 * k + 1));
  F a = u * p;
  a = select(shift, a + c<F>(0.78539816339744830962), a);
  return select(inv, c<F>(1.57079632679489661923) - a, a);
}

// atan2(y, x) in (-pi, pi]; atan2(0, 0) = 0.
template <class F>
HWY_INLINE F atan2(F y, F x) {
  using detail::c;
  const F ax = abs(x), ay = abs(y);
  const auto x_zero = ax == c<F>(0), y_zero = ay == c<F>(0);  // named: see sincos
  const auto zero = x_zero & y_zero;
  const F ratio = select(ax == c<F>(0), c<F>(1e30), ay / select(ax == c<F>(0), c<F>(1), ax));
  F a = atan_nonneg(ratio);
  a = select(x < c<F>(0), c<F>(3.14159265358979323846) - a, a);
  a = select(y < c<F>(0), -a, a);
  return select(zero, c<F>(0), a);
}

// acos(x) for x in [-1, 1], as atan2(sqrt((1-x)(1+x)), x).
template <class F>
HWY_INLINE F acos(F x) {
  using detail::c;
  const F s = sqrt(max((c<F>(1) - x) * (c<F>(1) + x), c<F>(0)));
  return atan2(s, x);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // toggle guard
