// Benesi's power-2 bulb: a quadratic map whose sign flips on the cone x = |(y, z)| and on the point's
// own half space x < 0. Mandelbulber2: benesi (id 20, BenesiIteration).
#ifndef BULBFARM_SHAPES_FORMULAS_BENESI_H_
#define BULBFARM_SHAPES_FORMULAS_BENESI_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct Benesi {
  static constexpr FormulaInfo kInfo{"benesi",
                                     "Benesi power 2",
                                     "Benesi's quadratic bulb with its sign folds on the cone x = |(y, z)|.",
                                     "benesi (id 20, BenesiIteration)",
                                     20,
                                     Derivative::kLog,
                                     true,
                                     16,
                                     100};
  static constexpr auto params() { return std::array<Param<Benesi>, 0>{}; }
  double bound_radius(const Vec3d* c) const { return quadratic_bound(c); }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_BENESI_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_BENESI_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_BENESI_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_BENESI_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const Benesi&, Orbit<F>& o) {
  o.dr = o.dr * lane<F>(2) * o.r;
  const Vec3<F> z = o.z;
  const F q = z.y * z.y + z.z * z.z;
  const F rq = sqrt(q);
  const F x2 = z.x * z.x;
  // The sign test reads the point itself, not the Julia constant.
  const auto left = o.point.x < lane<F>(0), inside_cone = z.x < rq;  // named: see lane_math.h's sincos
  const F nx = select(left | inside_cone, x2 - q, q - x2);
  const F s = (lane<F>(-1) / rq) * lane<F>(2) * abs(z.x);
  o.z = Vec3<F>(nx, s * (z.y * z.y - z.z * z.z), s * lane<F>(2) * z.y * z.z);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
