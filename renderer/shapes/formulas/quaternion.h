// The quaternion square on (x, y, z) with w = 0: z -> (x^2 - y^2 - z^2, 2xy, 2xz) + c; its Julia sets are
// the classic quaternion Julias. Mandelbulber2: quaternion (id 5, QuaternionIteration).
#ifndef BULBFARM_SHAPES_FORMULAS_QUATERNION_H_
#define BULBFARM_SHAPES_FORMULAS_QUATERNION_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct Quaternion {
  static constexpr FormulaInfo kInfo{
      "quaternion",
      "Quaternion",
      "The quaternion square z -> z^2 + c (three components); best in Julia mode.",
      "quaternion (id 5, QuaternionIteration)",
      5,
      Derivative::kLog,
      true,
      16,
      10};
  static constexpr auto params() { return std::array<Param<Quaternion>, 0>{}; }
  double bound_radius(const Vec3d* c) const { return quadratic_bound(c); }
  double interior_power() const { return 2; }  // |d(z^2)| <= 2 |z| |dz|
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_QUATERNION_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_QUATERNION_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_QUATERNION_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_QUATERNION_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const Quaternion&, Orbit<F>& o) {
  o.dr = o.dr * lane<F>(2) * o.r;
  const Vec3<F> z = o.z;
  const F x2 = z.x + z.x;
  o.z = Vec3<F>(z.x * z.x - z.y * z.y - z.z * z.z, x2 * z.y, x2 * z.z);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
