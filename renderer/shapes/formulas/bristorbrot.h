// Doug Bristor's quadratic map z -> (x^2 - y^2 - z^2, y (2x - z), z (2x + y)) + c.
// Mandelbulber2: bristorbrot (id 21, BristorbrotIteration).
#ifndef BULBFARM_SHAPES_FORMULAS_BRISTORBROT_H_
#define BULBFARM_SHAPES_FORMULAS_BRISTORBROT_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct Bristorbrot {
  static constexpr FormulaInfo kInfo{
      "bristorbrot",
      "Bristorbrot",
      "Doug Bristor's quadratic map (x^2 - y^2 - z^2, y (2x - z), z (2x + y)) + c.",
      "bristorbrot (id 21, BristorbrotIteration)",
      21,
      Derivative::kLog,
      true,
      16,
      10,
      0.7};  // its estimate overestimates up to 1.4x (test_formulas): full steps left self-shadowed patches
  static constexpr auto params() { return std::array<Param<Bristorbrot>, 0>{}; }
  double bound_radius(const Vec3d* c) const { return quadratic_bound(c); }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_BRISTORBROT_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_BRISTORBROT_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_BRISTORBROT_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_BRISTORBROT_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const Bristorbrot&, Orbit<F>& o) {
  o.dr = o.dr * lane<F>(2) * o.r;
  const Vec3<F> z = o.z;
  const F x2 = z.x + z.x;
  o.z = Vec3<F>(z.x * z.x - z.y * z.y - z.z * z.z, z.y * (x2 - z.z), z.z * (x2 + z.y));
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
