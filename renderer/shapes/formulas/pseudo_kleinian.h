// Knighty's pseudo-Kleinian: a box clamp fold and a sphere inversion, an IFS-like limit set seen best from
// inside. Its distance is the cylinder estimate max(rxy - size, |rxy z| / r) / dr, and its orbit also ends
// at a fixed point or a 2-cycle. Mandelbulber2: pseudo_kleinian (id 103, PseudoKleinianIteration).
#ifndef BULBFARM_SHAPES_FORMULAS_PSEUDO_KLEINIAN_H_
#define BULBFARM_SHAPES_FORMULAS_PSEUDO_KLEINIAN_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct PseudoKleinian {
  static constexpr FormulaInfo kInfo{
      "pseudo_kleinian",
      "Pseudo-Kleinian",
      "Knighty's pseudo-Kleinian limit set: a box clamp fold and a sphere inversion.",
      "pseudo_kleinian (id 103, PseudoKleinianIteration)",
      103,
      Derivative::kPseudoKleinian,
      false,
      12,
      100};
  Vec3d box_size{0.7, 0.7, 0.7};
  double min_radius2 = 0.5;
  double tweak = 0.05;
  double de_cylinder = 1;
  Vec3d offset{0, 0, 0};

  static constexpr auto params() {
    using S = PseudoKleinian;
    return std::array{
        Param<S>{"box_size", &S::box_size, 0.01, 10, "half sizes of the clamp fold's box",
                 "transf_addition_constant_0777"},
        Param<S>{"min_radius2", &S::min_radius2, 0.001, 10, "the squared radius of the sphere inversion",
                 "transf_minimum_radius_05"},
        Param<S>{"tweak", &S::tweak, 0, 1, "added to the inversion's factor in the derivative",
                 "analyticDE_tweak_005"},
        Param<S>{"de_cylinder", &S::de_cylinder, 0, 10, "the radius of the distance estimate's cylinder",
                 "analyticDE_scale_1"},
        Param<S>{"offset", &S::offset, -10, 10, "added after each iteration", "transf_addition_constant"},
    };
  }
  // An unbounded limit set, seen from inside: the bound is Mandelbulber2's default view distance.
  double bound_radius(const Vec3d*) const { return 50; }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_PSEUDO_KLEINIAN_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_PSEUDO_KLEINIAN_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_PSEUDO_KLEINIAN_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_PSEUDO_KLEINIAN_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const PseudoKleinian& f, Orbit<F>& o) {
  const Vec3<F> b = lane<F>(f.box_size);
  const Vec3<F> t(clamp(o.z.x, -b.x, b.x), clamp(o.z.y, -b.y, b.y), clamp(o.z.z, -b.z, b.z));
  const Vec3<F> z = t * lane<F>(2) - o.z;
  const F k = max(lane<F>(f.min_radius2) / dot(z, z), lane<F>(1));
  o.z = z * k + lane<F>(f.offset);
  o.dr = o.dr * (k + lane<F>(f.tweak));
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
