// Ides: a quadratic map with damped coordinates inside |x|, |z| < 2.5. It carries no derivative, so its
// distance is the delta DE. Mandelbulber2: ides (id 39, IdesIteration).
#ifndef BULBFARM_SHAPES_FORMULAS_IDES_H_
#define BULBFARM_SHAPES_FORMULAS_IDES_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct Ides {
  static constexpr FormulaInfo kInfo{"ides",
                                     "Ides",
                                     "A damped quadratic map; distance by the delta DE (no derivative).",
                                     "ides (id 39, IdesIteration)",
                                     39,
                                     Derivative::kNone,
                                     true,
                                     16,
                                     10};
  Vec3d multiplier{1, 2, 1};
  Vec3d addition{0.5, 0.5, 0.5};

  static constexpr auto params() {
    using S = Ides;
    return std::array{
        Param<S>{"multiplier", &S::multiplier, -10, 10, "scales x^2, xyz and z^2 in the new x, y and z",
                 "transf_constant_multiplier_121"},
        Param<S>{"addition", &S::addition, -10, 10,
                 "weights of the subtracted squares in the new x (x) and z (z); y is unused",
                 "transf_addition_constant_0555"},
    };
  }
  double bound_radius(const Vec3d* c) const { return quadratic_bound(c) + 1; }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_IDES_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_IDES_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_IDES_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_IDES_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const Ides& f, Orbit<F>& o) {
  const F limit = lane<F>(2.5), damp = lane<F>(0.9);
  const F x = select(abs(o.z.x) < limit, o.z.x * damp, o.z.x);
  const F y = o.z.y;
  const F z = select(abs(o.z.z) < limit, o.z.z * damp, o.z.z);
  const F x2 = x * x, y2 = y * y, z2 = z * z;
  o.z = Vec3<F>(lane<F>(f.multiplier.x) * x2 - lane<F>(f.addition.x) * (y2 + z2),
                lane<F>(f.multiplier.y) * x * y * z,
                lane<F>(f.multiplier.z) * z2 - lane<F>(f.addition.z) * (x2 + y2));
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
