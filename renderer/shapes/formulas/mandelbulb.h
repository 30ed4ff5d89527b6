// The Mandelbulb of any power >= 2 (White/Nylander) in the paper's polar angles (theta = acos(z/r)).
// Distance estimate: 0.5 |z| log|z| / |dz| (the paper's Algorithm 1). Two forms of one iteration:
//  - trig: spherical coordinates with acos/atan2/sin/cos/pow, any real power (the paper's reference form);
//  - polynomial: for integer powers, no trig at all. With rho = |(x, y)|, (z + i rho)^n gives
//    r^n (cos n theta, sin n theta) and ((x + i y)/rho)^n gives (cos n phi, sin n phi), by repeated squaring.
// "auto" picks the polynomial form when the power is an integer. Mandelbulber2's "Mandelbulb" measures
// theta from the equator instead (asin): a different surface, formulas/mandelbulb_latitude.h.
#ifndef BULBFARM_SHAPES_MANDELBULB_H_
#define BULBFARM_SHAPES_MANDELBULB_H_

#include <cmath>
#include <string>

#include "base/json_doc.h"
#include "renderer/shapes/formula.h"

namespace bulbfarm {

enum BulbForm : int { kAuto, kTrig, kPolynomial };

struct Mandelbulb {
  static constexpr FormulaInfo kInfo{
      "mandelbulb",
      "Mandelbulb (polar)",
      "The paper's Mandelbulb: z -> z^power + c in spherical coordinates with theta measured from the pole.",
      "",
      -1,
      Derivative::kLog,
      true,
      12,
      2};
  double power = 8;
  int form = BulbForm::kAuto;

  static constexpr auto params() {
    using S = Mandelbulb;
    return std::array{
        Param<S>{"power", &S::power, 2, 64, "the exponent n of z^n"},
        Param<S>{"form",
                 &S::form,
                 0,
                 2,
                 "how an iteration is computed: trig (any power), polynomial (integer powers, no trig) or "
                 "auto (polynomial where the power is an integer); the shapes agree to rounding",
                 "",
                 {"auto", "trig", "polynomial"}},
    };
  }
  void validate(const JsonReader& r) const {
    if (form == BulbForm::kPolynomial && !integer_power())
      throw r.error("form",
                    "the polynomial form needs an integer power (power is " + std::to_string(power) + ")",
                    "use \"form\": \"trig\" or \"auto\" for fractional powers");
  }

  bool integer_power() const { return power == std::floor(power) && power <= 64; }
  double interior_power() const { return power; }
  bool polynomial() const {
    return form == BulbForm::kPolynomial || (form == BulbForm::kAuto && integer_power());
  }
  // Outside radius R with R^(n-1) > 2 every orbit grows without bound, so the set lies inside it; for a
  // Julia set, |z|^n - |c| > |z| once |z| >= 1 and |z|^(n-1) >= 1 + |c|. The margin covers the fattening
  // that a finite iteration count gives the surface.
  double bound_radius(const Vec3d* julia_c) const {
    if (!julia_c) return std::pow(2.0, 1.0 / (power - 1)) + 0.25;
    const Vec3d& c = *julia_c;
    const double cn = std::sqrt(c.x * c.x + c.y * c.y + c.z * c.z);
    return std::fmax(1.0, std::pow(1.0 + cn, 1.0 / (power - 1))) + 0.25;
  }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_MANDELBULB_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_MANDELBULB_KERNEL_
#undef BULBFARM_SHAPES_MANDELBULB_KERNEL_
#else
#define BULBFARM_SHAPES_MANDELBULB_KERNEL_
#endif
#include <limits>

#include "renderer/lanes/lane_math.h"
#include "renderer/lanes/types.h"
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

namespace bulb_detail {

// The distance bound 0.5 |z| ln|z| / |dz| from |z|^2 and |dz|, as ln(|z|^2) |z| / (4 |dz|): a march step
// waits for this value, and in this form neither the square root nor the division is on its critical
// path (the log starts from |z|^2 at once).
template <class F>
HWY_INLINE F bulb_distance(F r2, F dr) {
  using T = Elem<F>;
  // The escaping iterate is |z|^power of one below the bailout: at high powers (or large bailouts) its
  // square overflows, to inf or, through inf * 0 in the step, NaN. Taken as the largest finite value, the
  // bound stays finite and shrinks (a shorter, safe step); finite values pass bit for bit.
  r2 = select(r2 <= F(std::numeric_limits<T>::max()), r2, F(std::numeric_limits<T>::max()));
  // (At |z| = 0, the origin, the floors keep the bound negative: a point inside.)
  const F r = max(sqrt(r2), F(T(1e-30)));
  return log(max(r2, F(std::numeric_limits<T>::min()))) * (r / (F(T(4)) * dr));
}

// z -> z^n. Returns the new z; r = |z| (> 0) and r^(n-1) come back for the derivative.
template <class F>
HWY_INLINE Vec3<F> bulb_power(const Mandelbulb& b, const Vec3<F>& z, F r, F* r_pow_n1) {
  using T = Elem<F>;
  if (b.polynomial()) {
    const int n = static_cast<int>(b.power);
    const F rho2 = z.x * z.x + z.y * z.y;
    const F rho = sqrt(rho2);
    // (x + iy)^n is normalised by its magnitude rho^n, whose square underflows float near the axis (below
    // rho ~ 0.008 at power 9). (x, y) are first scaled by 2^-ceil(e/2), e = rho^2's exponent, so that the
    // scaled rho^2 lies in [0.5, 2) and |w|^2 in [2^-n, 2^n]: exact, so away from the axis no bit changes.
    F e;
    split_exponent(max(rho2, F(std::numeric_limits<T>::min())), &e);
    const F s = pow2i(-floor((e + F(T(1))) * F(T(0.5))));
    F ar, ai, wr, wi;
    complex_power(z.z, rho, n, &ar, &ai);
    complex_power(z.x * s, z.y * s, n, &wr, &wi);
    const F wmag = sqrt(wr * wr + wi * wi);
    const auto on_axis = wmag == F(T(0));
    const F inv = F(T(1)) / select(on_axis, F(T(1)), wmag);
    const F cphi = select(on_axis, F(T(1)), wr * inv);
    const F sphi = select(on_axis, F(T(0)), wi * inv);
    *r_pow_n1 = powi(r, n - 1);
    return {ai * cphi, ai * sphi, ar};
  }
  const F n(static_cast<T>(b.power));
  const F theta = acos(clamp(z.z / r, F(T(-1)), F(T(1)))) * n;
  const F phi = atan2(z.y, z.x) * n;
  const F rn1 = pow(r, n - F(T(1)));
  F st, ct, sp, cp;
  sincos(theta, &st, &ct);
  sincos(phi, &sp, &cp);
  const F rn = rn1 * r;
  *r_pow_n1 = rn1;
  return {rn * st * cp, rn * st * sp, rn * ct};
}

// Power 8 in closed form, the common case, with no trig and two square roots. With A = z^2 and
// B = x^2 + y^2 = rho^2 (so r^2 = A + B), S = A^2 + B^2 and P = AB:
//   (z + i rho)^8 = (S (S - 28 P) + 68 P^2,  rho * 8 z (A - B)(S - 6 P))       = r^8 (cos 8theta, sin 8theta)
//   (cos 8phi, sin 8phi) = (x + i y)^8 / B^4,
// the latter on (x, y) scaled by 2^-e, 2^e <= max(|x|, |y|) < 2^(e+1), so neither (x + iy)^8 nor B^4
// leaves the normal range near the axis (the scaling is exact and cancels). The iteration is a dependency
// chain, so its length is what one vector's speed depends on: the scale comes straight from the exponent
// bits (two integer ops; deriving it from B through a float exponent cost a third of the iteration), the
// division runs alongside the square root, and doublings are additions (the multiply pipes are the busy
// ones). On the axis (B not a normal number) the azimuthal term is taken as 0, which is its limit.
// Bounds and semantics are those of bulb_de below; the flop count is in benchmark.h.
template <class F>
HWY_INLINE Vec3<F> bulb8_power(const Vec3<F>& z, F x2, F y2, F z2) {
  using T = Elem<F>;
  const F min_normal(std::numeric_limits<T>::min());
  const F k6(T(6)), k8(T(8)), k28(T(28)), k68(T(68));
  const F A = z2, B = x2 + y2;
  const F rho = sqrt(B);
  // Polar part.
  const F A2 = A * A, B2 = B * B, P = A * B;
  const F S = A2 + B2;
  const F re = S * (S - k28 * P) + k68 * (P * P);
  const F q = (k8 * z.z) * ((A - B) * (S - k6 * P));
  // Azimuthal part: (x + iy)^8 on the scaled (xs, ys), by three squarings.
  const F s = inverse_pow2_floor(max(abs(z.x), abs(z.y)));
  const F xs = z.x * s, ys = z.y * s;
  const F xs2 = xs * xs, ys2 = ys * ys, xys = xs * ys;
  const F u1 = xs2 - ys2, v1 = xys + xys;
  const F u1v1 = u1 * v1;
  const F u2 = u1 * u1 - v1 * v1, v2 = u1v1 + u1v1;
  const F u2v2 = u2 * v2;
  const F u4 = u2 * u2 - v2 * v2, v4 = u2v2 + u2v2;
  const F bs = xs2 + ys2, bs2 = bs * bs;
  const F scale = select(B >= min_normal, rho * (q / (bs2 * bs2)), F(T(0)));
  return {scale * u4, scale * v4, re};
}

template <class F>
HWY_INLINE DeSample<F> bulb8_de(int max_iterations, double bailout, const Vec3<F>& p, const Vec3<F>& c) {
  using T = Elem<F>;
  const F bail2(static_cast<T>(bailout * bailout));
  const F tiny(T(1e-30));
  const F k8(T(8)), one(T(1));
  Vec3<F> z = p;
  F dr(T(1));
  F x2 = z.x * z.x, y2 = z.y * z.y, z2 = z.z * z.z;
  F r2 = x2 + y2 + z2;
  F trap = r2;
  F iterations(T(0));
  auto alive = r2 <= bail2;
  for (int i = 0; i < max_iterations && any(alive); ++i) {
    const F r = max(sqrt(r2), tiny);
    const Vec3<F> zp = bulb8_power(z, x2, y2, z2);
    const Vec3<F> zn(zp.x + c.x, zp.y + c.y, zp.z + c.z);
    const F r6 = (r2 * r2) * r2;
    z = select(alive, zn, z);
    dr = select(alive, k8 * (r6 * r) * dr + one, dr);
    x2 = z.x * z.x, y2 = z.y * z.y, z2 = z.z * z.z;
    r2 = x2 + y2 + z2;
    trap = select(alive & (r2 < trap), r2, trap);  // min, but an overflowed (NaN) iterate is never it
    iterations = iterations + ones_where<F>(alive);
    alive = alive & (r2 <= bail2);
  }
  return {bulb_distance(r2, dr), sqrt(trap), iterations, F(T(0))};
}

// ---- Mixed precision: the power-8 orbit in double while float would lose the point, then in float ----
// Float's rounding of z_k and c at iteration k enters the distance divided by the running derivative:
// about 2^-24 (|z_k| + |c|) / dr_k, and later iterations add less (dr grows about 8 |z|^7 per iteration).
// Each lane iterates in double until that bound is at most its `tolerance` (a fraction of the ray's
// epsilon: scene_de.h), then goes on in float. The switch is per lane, on its own values only, so a lane's
// result never depends on the other lanes of its vector: every SIMD width gives the same bits.
template <class F>
struct Bulb8Orbit {  // an orbit in flight: its iterate, c, derivative, trap, iterations done, alive (1/0)
  Vec3<F> z, c;
  F dr, trap, iterations, alive;
  // Declared, so that the Vec3 constructors run inside this target's attributes.
  HWY_INLINE Bulb8Orbit() : dr(), trap(), iterations(), alive() {}
  HWY_INLINE Bulb8Orbit(const Vec3<F>& z_, const Vec3<F>& c_, F dr_, F trap_, F iterations_, F alive_)
      : z(z_), c(c_), dr(dr_), trap(trap_), iterations(iterations_), alive(alive_) {}
};

// Iterates in double (W) while a lane's bound is above its tolerance; the rest of the orbit is
// bulb8_float_iterations'. |c| is bounded by |cx| + |cy| + |cz| (no square root on the way).
template <class W>
HWY_INLINE Bulb8Orbit<W> bulb8_double_iterations(int max_iterations, double bailout, const Vec3<W>& p,
                                                 const Vec3<W>& c, W tolerance) {
  using T = Elem<W>;
  const W bail2(static_cast<T>(bailout * bailout));
  const W tiny(T(1e-30)), k8(T(8)), one(T(1));
  const W unit_roundoff(T(0x1p-24));
  const W c_rounding = (abs(c.x) + abs(c.y) + abs(c.z)) * unit_roundoff;
  Vec3<W> z = p;
  W dr = one;
  W x2 = z.x * z.x, y2 = z.y * z.y, z2 = z.z * z.z;
  W r2 = x2 + y2 + z2;
  W trap = r2, iterations(T(0));
  auto alive = r2 <= bail2;
  auto in_float = !alive;
  for (int i = 0; i < max_iterations; ++i) {
    const W r = max(sqrt(r2), tiny);
    in_float = in_float | (r * unit_roundoff + c_rounding <= tolerance * dr);
    const auto step = alive & !in_float;
    if (!any(step)) break;
    const Vec3<W> zp = bulb8_power(z, x2, y2, z2);
    const W r6 = (r2 * r2) * r2;
    z = select(step, Vec3<W>(zp.x + c.x, zp.y + c.y, zp.z + c.z), z);
    dr = select(step, k8 * (r6 * r) * dr + one, dr);
    x2 = z.x * z.x, y2 = z.y * z.y, z2 = z.z * z.z;
    r2 = x2 + y2 + z2;
    trap = select(step & (r2 < trap), r2, trap);
    iterations = iterations + ones_where<W>(step);
    alive = alive & (r2 <= bail2);
  }
  return Bulb8Orbit<W>(z, c, dr, trap, iterations, ones_where<W>(alive));
}

// The orbit's remaining iterations in float, and its distance: bulb8_de's loop from where each lane's
// double iterations left it.
template <class F>
HWY_INLINE DeSample<F> bulb8_float_iterations(int max_iterations, double bailout, const Bulb8Orbit<F>& o) {
  using T = Elem<F>;
  const F bail2(static_cast<T>(bailout * bailout));
  const F tiny(T(1e-30)), k8(T(8)), one(T(1)), limit(static_cast<T>(max_iterations));
  Vec3<F> z = o.z;
  F dr = o.dr, trap = o.trap, iterations = o.iterations;
  F x2 = z.x * z.x, y2 = z.y * z.y, z2 = z.z * z.z;
  F r2 = x2 + y2 + z2;
  auto alive = (o.alive > F(T(0))) & (iterations < limit);
  while (any(alive)) {
    const F r = max(sqrt(r2), tiny);
    const Vec3<F> zp = bulb8_power(z, x2, y2, z2);
    const F r6 = (r2 * r2) * r2;
    z = select(alive, Vec3<F>(zp.x + o.c.x, zp.y + o.c.y, zp.z + o.c.z), z);
    dr = select(alive, k8 * (r6 * r) * dr + one, dr);
    x2 = z.x * z.x, y2 = z.y * z.y, z2 = z.z * z.z;
    r2 = x2 + y2 + z2;
    trap = select(alive & (r2 < trap), r2, trap);
    iterations = iterations + ones_where<F>(alive);
    alive = alive & (r2 <= bail2) & (iterations < limit);
  }
  return {bulb_distance(r2, dr), sqrt(trap), iterations, F(T(0))};
}

template <class F>
HWY_INLINE DeSample<F> bulb_de(const Mandelbulb& b, int max_iterations, double bailout, const Vec3<F>& p,
                               const Vec3<F>& c) {
  using T = Elem<F>;
  if (b.power == 8 && b.polynomial()) return bulb8_de(max_iterations, bailout, p, c);
  const F bail2(static_cast<T>(bailout * bailout));
  const F n(static_cast<T>(b.power));
  const F tiny(T(1e-30));
  Vec3<F> z = p;
  F dr(T(1));
  F r2 = dot(z, z);
  F trap = r2;
  F iterations(T(0));
  auto alive = r2 <= bail2;
  for (int i = 0; i < max_iterations && any(alive); ++i) {
    const F r = max(sqrt(r2), tiny);
    F r_pow_n1;
    const Vec3<F> zp = bulb_power(b, z, r, &r_pow_n1);
    const Vec3<F> zn(zp.x + c.x, zp.y + c.y, zp.z + c.z);
    z = select(alive, zn, z);
    dr = select(alive, n * r_pow_n1 * dr + F(T(1)), dr);
    r2 = dot(z, z);
    trap = select(alive & (r2 < trap), r2, trap);  // min, but an overflowed (NaN) iterate is never it
    iterations = iterations + ones_where<F>(alive);
    alive = alive & (r2 <= bail2);
  }
  return {bulb_distance(r2, dr), sqrt(trap), iterations, F(T(0))};
}

}  // namespace bulb_detail

// One object of this formula alone: the dedicated loop above (power 8's closed form, the main job's).
template <class F>
HWY_INLINE DeSample<F> de_single(const Mandelbulb& b, int max_iterations, double bailout, const Vec3<F>& p,
                                 const Vec3<F>& c) {
  return bulb_detail::bulb_de(b, max_iterations, bailout, p, c);
}

// In the orthonormal spherical frames at z and z^n, the iterate's Jacobian is n r^(n-1) diag(1, 1,
// sin(n theta) / sin(theta)): the azimuth stretches up to n times more near the poles.
template <class F>
HWY_INLINE F interior_stretch(const Mandelbulb& b, const Vec3<F>& z, F r) {
  const F one = lane<F>(1);
  F s, c;
  sincos(acos(clamp(z.z / r, lane<F>(-1), one)) * lane<F>(b.power), &s, &c);
  const F sin_theta = sqrt(z.x * z.x + z.y * z.y) / r;
  return max(one, abs(s) / max(sin_theta, lane<F>(1e-30)));
}

// One iteration of the interior estimate's orbit: power 8 in the closed form of the main job's loop.
template <class F>
HWY_INLINE void interior_iterate(const Mandelbulb& b, Orbit<F>& o) {
  if (b.power != 8 || !b.polynomial()) return iterate(b, o);
  const F r2 = o.r * o.r, r6 = r2 * r2 * r2;
  o.dr = lane<F>(8) * (r6 * o.r) * o.dr + lane<F>(1);
  o.z = bulb_detail::bulb8_power(o.z, o.z.x * o.z.x, o.z.y * o.z.y, o.z.z * o.z.z);
}

// One iteration of a hybrid: z -> z^n, dr -> n r^(n-1) dr + 1.
template <class F>
HWY_INLINE void iterate(const Mandelbulb& b, Orbit<F>& o) {
  F r_pow_n1;
  o.z = bulb_detail::bulb_power(b, o.z, o.r, &r_pow_n1);
  o.dr = lane<F>(b.power) * r_pow_n1 * o.dr + lane<F>(1);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
