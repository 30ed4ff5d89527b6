// Knighty's Menger sponge IFS: fold into the sorted octant, scale, move the corner to the origin.
// Distance (|z| - 2) / dr (Mandelbulber2's IFS estimate). Mandelbulber2: menger_sponge (id 7,
// MengerSpongeIteration).
#ifndef BULBFARM_SHAPES_FORMULAS_MENGER_SPONGE_H_
#define BULBFARM_SHAPES_FORMULAS_MENGER_SPONGE_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct MengerSponge {
  static constexpr FormulaInfo kInfo{"menger_sponge",
                                     "Menger sponge",
                                     "The Menger sponge as a folding IFS (scale 3 is the classic sponge).",
                                     "menger_sponge (id 7, MengerSpongeIteration)",
                                     7,
                                     Derivative::kIfs,
                                     false,
                                     12,
                                     10};
  double scale = 3;

  static constexpr auto params() {
    using S = MengerSponge;
    return std::array{Param<S>{"scale", &S::scale, 1.01, 10,
                               "the IFS scale; the offsets stay those of scale 3", "transf_scale_3"}};
  }
  double bound_radius(const Vec3d*) const { return 2.0; }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_MENGER_SPONGE_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_MENGER_SPONGE_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_MENGER_SPONGE_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_MENGER_SPONGE_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const MengerSponge& m, Orbit<F>& o) {
  F x = abs(o.z.x), y = abs(o.z.y), z = abs(o.z.z);
  sort_descending(x, y, z);
  const F s = lane<F>(m.scale), two = lane<F>(2);
  x = x * s - two;
  y = y * s - two;
  z = z * s;
  z = select(z > lane<F>(1), z - two, z);
  o.z = Vec3<F>(x, y, z);
  o.dr = o.dr * s;
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
