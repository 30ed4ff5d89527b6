// Xenodreambuie's bulb: the power map in spherical coordinates with the polar angle folded into [0, pi/2]
// (mirror-symmetric in z). Mandelbulber2: xenodreambuie (id 11, XenodreambuieIteration).
#ifndef BULBFARM_SHAPES_FORMULAS_XENODREAMBUIE_H_
#define BULBFARM_SHAPES_FORMULAS_XENODREAMBUIE_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct Xenodreambuie {
  static constexpr FormulaInfo kInfo{
      "xenodreambuie",
      "Xenodreambuie",
      "A power map whose polar angle is folded into the upper hemisphere before the power.",
      "xenodreambuie (id 11, XenodreambuieIteration)",
      11,
      Derivative::kLog,
      true,
      12,
      10};
  double power = 9;
  double alpha = 0;
  double beta = 0;

  static constexpr auto params() {
    using S = Xenodreambuie;
    return std::array{
        Param<S>{"power", &S::power, 1.01, 64, "the exponent of the map", "power"},
        Param<S>{"alpha",
                 &S::alpha,
                 -360,
                 360,
                 "added to the polar angle (degrees)",
                 "alpha_angle_offset",
                 {},
                 true},
        Param<S>{
            "beta", &S::beta, -360, 360, "added to the azimuth (degrees)", "beta_angle_offset", {}, true},
    };
  }
  double bound_radius(const Vec3d*) const { return std::pow(2.0, 1.0 / (power - 1)) + 0.25; }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_XENODREAMBUIE_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_XENODREAMBUIE_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_XENODREAMBUIE_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_XENODREAMBUIE_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const Xenodreambuie& f, Orbit<F>& o) {
  const F p = lane<F>(f.power);
  const F rp = pow_uniform(o.r, f.power - 1);
  o.dr = rp * o.dr * p + lane<F>(1);
  const F rn = rp * o.r;
  const F th = atan2(o.z.y, o.z.x) + lane<F>(f.beta * kDegree);
  F ph = acos(clamp(o.z.z / o.r, lane<F>(-1), lane<F>(1))) + lane<F>(f.alpha * kDegree);
  const F half_pi = lane<F>(kPi / 2);
  ph = select(abs(ph) > half_pi, sign_of(ph) * lane<F>(kPi) - ph, ph);
  F st, ct, sp, cp;
  sincos(th * p, &st, &ct);
  sincos(ph * p, &sp, &cp);
  o.z = Vec3<F>(rn * ct * sp, rn * st * sp, rn * cp);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
