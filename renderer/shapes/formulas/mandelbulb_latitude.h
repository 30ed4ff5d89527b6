// Mandelbulber2's Mandelbulb: z -> z^power + c in spherical coordinates with the angle theta measured from
// the equator (asin(z/r)), and offsets added to both angles before the power. An integer power with no
// offsets takes the trig-free form: with rho = |(x, y)|, (rho + i z)^n = r^n (cos n theta, sin n theta).
// Mandelbulber2: mandelbulb (id 2, MandelbulbIteration in src/fractal_formulas.cpp).
#ifndef BULBFARM_SHAPES_FORMULAS_MANDELBULB_LATITUDE_H_
#define BULBFARM_SHAPES_FORMULAS_MANDELBULB_LATITUDE_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct MandelbulbLatitude {
  static constexpr FormulaInfo kInfo{
      "mandelbulb_latitude",
      "Mandelbulb (latitude)",
      "Mandelbulber2's Mandelbulb: z -> z^power + c with theta measured from the equator.",
      "mandelbulb (id 2, MandelbulbIteration)",
      2,
      Derivative::kLog,
      true,
      12,
      10};
  double power = 9;
  double alpha = 0;
  double beta = 0;

  static constexpr auto params() {
    using S = MandelbulbLatitude;
    return std::array{
        Param<S>{"power", &S::power, 1.01, 64, "the exponent n of z^n", "power"},
        Param<S>{"alpha",
                 &S::alpha,
                 -360,
                 360,
                 "added to the azimuth before the power (degrees)",
                 "alpha_angle_offset",
                 {},
                 true},
        Param<S>{"beta",
                 &S::beta,
                 -360,
                 360,
                 "added to the latitude before the power (degrees)",
                 "beta_angle_offset",
                 {},
                 true},
    };
  }
  bool polynomial() const { return alpha == 0 && beta == 0 && power == std::floor(power) && power <= 64; }
  double bound_radius(const Vec3d*) const { return std::pow(2.0, 1.0 / (power - 1)) + 0.25; }
  double interior_power() const { return power; }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_MANDELBULB_LATITUDE_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_MANDELBULB_LATITUDE_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_MANDELBULB_LATITUDE_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_MANDELBULB_LATITUDE_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

// As the polar bulb's (mandelbulb.h), with the angle from the equator: the azimuth's stretch is
// cos(n theta + beta) / cos(theta) at most n.
template <class F>
HWY_INLINE F interior_stretch(const MandelbulbLatitude& b, const Vec3<F>& z, F r) {
  const F one = lane<F>(1);
  F s, c;
  sincos((asin(clamp(z.z / r, lane<F>(-1), one)) + lane<F>(b.beta * kDegree)) * lane<F>(b.power), &s, &c);
  const F cos_theta = sqrt(z.x * z.x + z.y * z.y) / r;
  return max(one, abs(c) / max(cos_theta, lane<F>(1e-30)));
}

template <class F>
HWY_INLINE void iterate(const MandelbulbLatitude& b, Orbit<F>& o) {
  const F rp = pow_uniform(o.r, b.power - 1);
  o.dr = rp * o.dr * lane<F>(b.power) + lane<F>(1);
  const F rn = rp * o.r;
  if (b.polynomial()) {
    // (rho + i z)^n / r^n = (cos n theta, sin n theta); ((x + i y) / rho)^n = (cos n phi, sin n phi).
    const int n = static_cast<int>(b.power);
    const F rho = sqrt(o.z.x * o.z.x + o.z.y * o.z.y);
    F ar, ai, wr, wi;
    complex_power(rho / o.r, o.z.z / o.r, n, &ar, &ai);
    const auto on_axis = rho == lane<F>(0);
    const F inv = lane<F>(1) / select(on_axis, lane<F>(1), rho);
    complex_power(select(on_axis, lane<F>(1), o.z.x * inv), o.z.y * inv, n, &wr, &wi);
    o.z = Vec3<F>(rn * ar * wr, rn * ar * wi, rn * ai);
    return;
  }
  const F th = (asin(o.z.z / o.r) + lane<F>(b.beta * kDegree)) * lane<F>(b.power);
  const F ph = (atan2(o.z.y, o.z.x) + lane<F>(b.alpha * kDegree)) * lane<F>(b.power);
  F st, ct, sp, cp;
  sincos(th, &st, &ct);
  sincos(ph, &sp, &cp);
  o.z = Vec3<F>(ct * cp * rn, ct * sp * rn, st * rn);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
