// Quick Dudley: the quadratic map z -> (x^2 - 2yz, z^2 + 2xy, y^2 + 2xz) + c, one of the "holy grail"
// search's finds. Mandelbulber2: quick_dudley (id 48, QuickDudleyIteration).
#ifndef BULBFARM_SHAPES_FORMULAS_QUICK_DUDLEY_H_
#define BULBFARM_SHAPES_FORMULAS_QUICK_DUDLEY_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct QuickDudley {
  static constexpr FormulaInfo kInfo{"quick_dudley",
                                     "Quick Dudley",
                                     "The quadratic map z -> (x^2 - 2yz, z^2 + 2xy, y^2 + 2xz) + c.",
                                     "quick_dudley (id 48, QuickDudleyIteration)",
                                     48,
                                     Derivative::kLog,
                                     true,
                                     16,
                                     10,
                                     0.7};  // its estimate overestimates up to 1.9x (test_formulas)
  double de_scale = 1;
  double de_offset = 1;

  static constexpr auto params() {
    using S = QuickDudley;
    return std::array{
        Param<S>{"de_scale", &S::de_scale, 0, 100, "scales the derivative: dr -> 2 r dr de_scale + de_offset",
                 "analyticDE_scale_1"},
        Param<S>{"de_offset", &S::de_offset, -100, 100, "added to the derivative after the scale",
                 "analyticDE_offset_1"},
    };
  }
  double bound_radius(const Vec3d* c) const { return quadratic_bound(c); }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_QUICK_DUDLEY_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_QUICK_DUDLEY_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_QUICK_DUDLEY_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_QUICK_DUDLEY_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const QuickDudley& f, Orbit<F>& o) {
  o.dr = o.dr * lane<F>(2) * o.r * lane<F>(f.de_scale) + lane<F>(f.de_offset);
  const Vec3<F> z = o.z;
  const F two = lane<F>(2);
  o.z = Vec3<F>(z.x * z.x - two * z.y * z.z, z.z * z.z + two * z.x * z.y, z.y * z.y + two * z.x * z.z);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
