// The power-2 Mandelbulb in closed form (White's original squaring):
// z -> ((x^2 - y^2) f, 2xy f, -2 z rho) + c with rho^2 = x^2 + y^2 and f = 1 - z^2 / rho^2.
// Mandelbulber2: mandelbulb_power2 (id 3, MandelbulbPower2Iteration).
#ifndef BULBFARM_SHAPES_FORMULAS_MANDELBULB_POWER2_H_
#define BULBFARM_SHAPES_FORMULAS_MANDELBULB_POWER2_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct MandelbulbPower2 {
  static constexpr FormulaInfo kInfo{"mandelbulb_power2",
                                     "Mandelbulb power 2",
                                     "White's power-2 bulb in closed form, no trig.",
                                     "mandelbulb_power2 (id 3, MandelbulbPower2Iteration)",
                                     3,
                                     Derivative::kLog,
                                     true,
                                     16,
                                     10};
  static constexpr auto params() { return std::array<Param<MandelbulbPower2>, 0>{}; }
  double bound_radius(const Vec3d* c) const { return quadratic_bound(c); }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_MANDELBULB_POWER2_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_MANDELBULB_POWER2_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_MANDELBULB_POWER2_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_MANDELBULB_POWER2_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const MandelbulbPower2&, Orbit<F>& o) {
  o.dr = o.dr * lane<F>(2) * o.r;
  const Vec3<F> z = o.z;
  const F rho2 = z.x * z.x + z.y * z.y;
  // On the z axis the map has no limit; Mandelbulber2's orbit ends there (its NaN rule), as ours does.
  const F f = lane<F>(1) - z.z * z.z / rho2;
  o.z = Vec3<F>((z.x * z.x - z.y * z.y) * f, lane<F>(2) * z.x * z.y * f, lane<F>(-2) * z.z * sqrt(rho2));
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
