// The Sierpinski tetrahedron as a folding IFS: sort, fold across the planes x + y = 0 (and x + z, y + z),
// scale about the vertex. Distance (|z| - 2) / dr. Mandelbulber2: sierpinski3d (id 110,
// Sierpinski3dIteration).
#ifndef BULBFARM_SHAPES_FORMULAS_SIERPINSKI3D_H_
#define BULBFARM_SHAPES_FORMULAS_SIERPINSKI3D_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct Sierpinski3d {
  static constexpr FormulaInfo kInfo{"sierpinski3d",
                                     "Sierpinski tetrahedron",
                                     "The Sierpinski tetrahedron as a folding IFS.",
                                     "sierpinski3d (id 110, Sierpinski3dIteration)",
                                     110,
                                     Derivative::kIfs,
                                     false,
                                     12,
                                     10};
  double scale = 2;
  Vec3d offset{1, 1, 1};

  static constexpr auto params() {
    using S = Sierpinski3d;
    return std::array{
        Param<S>{"scale", &S::scale, 1.01, 10, "the IFS scale about the vertex", "transf_scaleA_2"},
        Param<S>{"offset", &S::offset, -10, 10, "the vertex the scale is taken about", "transf_offset_111"},
    };
  }
  double bound_radius(const Vec3d*) const {
    return std::sqrt(offset.x * offset.x + offset.y * offset.y + offset.z * offset.z) + 1.0;
  }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_SIERPINSKI3D_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_SIERPINSKI3D_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_SIERPINSKI3D_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_SIERPINSKI3D_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const Sierpinski3d& f, Orbit<F>& o) {
  F x = o.z.x, y = o.z.y, z = o.z.z;
  sort_descending(x, y, z);
  // Folds across x + y = 0 etc.: (a, b) -> (-b, -a) where a + b < 0.
  const F zero = lane<F>(0);
  auto fold = [&](F& a, F& b) {
    const auto m = a + b < zero;
    const F na = select(m, -b, a);
    b = select(m, -a, b);
    a = na;
  };
  fold(x, y);
  fold(x, z);
  fold(y, z);
  const F s = lane<F>(f.scale);
  o.z = Vec3<F>(x * s, y * s, z * s) - lane<F>(f.offset);
  o.dr = o.dr * abs(s);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
