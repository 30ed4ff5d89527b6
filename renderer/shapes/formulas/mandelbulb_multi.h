// Mandelbulber2's "Mandelbulb - Multi": the power map with a choice of which axis is polar (the order of
// x, y, z), acos or asin for the polar angle and atan or atan2 for the azimuth; its default is x polar
// with acos and atan(y / z), a bulb turned on its side. Mandelbulber2: mandelbulb_multi (id 65,
// MandelbulbMultiIteration).
#ifndef BULBFARM_SHAPES_FORMULAS_MANDELBULB_MULTI_H_
#define BULBFARM_SHAPES_FORMULAS_MANDELBULB_MULTI_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct MandelbulbMulti {
  static constexpr FormulaInfo kInfo{
      "mandelbulb_multi",
      "Mandelbulb multi",
      "The power map with a choice of polar axis and of inverse trig functions.",
      "mandelbulb_multi (id 65, MandelbulbMultiIteration)",
      65,
      Derivative::kLog,
      true,
      12,
      10};
  enum Order : int { kXyz, kXzy, kYxz, kYzx, kZxy, kZyx };
  double power = 9;
  double alpha = 0;
  double beta = 0;
  int polar = 0;    // 0 acos, 1 asin
  int azimuth = 0;  // 0 atan, 1 atan2
  int order = kXyz;

  static constexpr auto params() {
    using S = MandelbulbMulti;
    return std::array{
        Param<S>{"power", &S::power, 1.01, 64, "the exponent of the map", "power"},
        Param<S>{
            "alpha", &S::alpha, -360, 360, "added to the azimuth (degrees)", "alpha_angle_offset", {}, true},
        Param<S>{
            "beta", &S::beta, -360, 360, "added to the polar angle (degrees)", "beta_angle_offset", {}, true},
        Param<S>{"polar",
                 &S::polar,
                 0,
                 1,
                 "the polar angle's function",
                 "mandelbulbMulti_acos_or_asin",
                 {"acos", "asin"}},
        Param<S>{"azimuth",
                 &S::azimuth,
                 0,
                 1,
                 "the azimuth's function",
                 "mandelbulbMulti_atan_or_atan2",
                 {"atan", "atan2"}},
        Param<S>{"order",
                 &S::order,
                 0,
                 5,
                 "which coordinates play (polar, azimuth numerator, azimuth denominator)",
                 "mandelbulbMulti_order_of_xyz",
                 {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"}},
    };
  }
  double bound_radius(const Vec3d*) const { return std::pow(2.0, 1.0 / (power - 1)) + 0.25; }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_MANDELBULB_MULTI_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_MANDELBULB_MULTI_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_MANDELBULB_MULTI_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_MANDELBULB_MULTI_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const MandelbulbMulti& f, Orbit<F>& o) {
  const Vec3<F>& z = o.z;
  F a, b, c;  // the order's permutation of (x, y, z)
  switch (f.order) {
    case MandelbulbMulti::kXzy:
      a = z.x, b = z.z, c = z.y;
      break;
    case MandelbulbMulti::kYxz:
      a = z.y, b = z.x, c = z.z;
      break;
    case MandelbulbMulti::kYzx:
      a = z.y, b = z.z, c = z.x;
      break;
    case MandelbulbMulti::kZxy:
      a = z.z, b = z.x, c = z.y;
      break;
    case MandelbulbMulti::kZyx:
      a = z.z, b = z.y, c = z.x;
      break;
    default:
      a = z.x, b = z.y, c = z.z;
  }
  const F u = clamp(a / o.r, lane<F>(-1), lane<F>(1));
  const F th0 = lane<F>(f.beta * kDegree) + (f.polar == 0 ? acos(u) : asin(u));
  // atan(b / c) is atan2 folded into (-pi/2, pi/2]; b = c = 0 has no angle (Mandelbulber2's orbit ends).
  F ph0 = atan2(b, c);
  if (f.azimuth == 0) {
    const F pi = lane<F>(kPi), half = lane<F>(kPi / 2);
    ph0 = select(ph0 > half, ph0 - pi, select(ph0 < -half, ph0 + pi, ph0));
    const auto b_zero = b == lane<F>(0), c_zero = c == lane<F>(0);  // named: see lane_math.h's sincos
    ph0 = select(b_zero & c_zero, lane<F>(std::numeric_limits<Elem<F>>::quiet_NaN()), ph0);
  }
  ph0 = ph0 + lane<F>(f.alpha * kDegree);
  const F p = lane<F>(f.power);
  const F rp = pow_uniform(o.r, f.power - 1);
  o.dr = rp * o.dr * p + lane<F>(1);
  const F rn = rp * o.r;
  F st, ct, sp, cp;
  sincos(th0 * p, &st, &ct);
  sincos(ph0 * p, &sp, &cp);
  o.z = Vec3<F>(rn * ct * cp, rn * sp * ct, rn * st);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
