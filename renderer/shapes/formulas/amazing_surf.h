// Kali's Amazing Surf: a box fold in x and y only, a sphere fold on min(|z|^2, 1), a scale; c is added
// with x and y swapped. Mandelbulber2: amazing_surf (id 73, AmazingSurfIteration).
#ifndef BULBFARM_SHAPES_FORMULAS_AMAZING_SURF_H_
#define BULBFARM_SHAPES_FORMULAS_AMAZING_SURF_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct AmazingSurf {
  static constexpr FormulaInfo kInfo{
      "amazing_surf",
      "Amazing Surf",
      "Kali's Amazing Surf: a Mandelbox-like fold in two axes that gives surfaces and tunnels.",
      "amazing_surf (id 73, AmazingSurfIteration)",
      73,
      Derivative::kLinear,
      true,
      12,
      100};
  double scale = 2;
  Vec3d fold{1, 1, 1};
  double min_radius = 0.5;
  double fold_strength = 1;
  bool cylinder = false;
  Vec3d rotation{0, 0, 0};
  Rotation3 rotation_matrix;  // from rotation, by prepare()

  static constexpr auto params() {
    using S = AmazingSurf;
    return std::array{
        Param<S>{"scale", &S::scale, -10, 10, "the scale of each iteration", "mandelbox_scale"},
        Param<S>{"fold", &S::fold, 0, 10, "the box fold's limits in x and y (z is unused)",
                 "transf_addition_constant_111"},
        Param<S>{"min_radius", &S::min_radius, 1e-6, 10,
                 "the sphere fold's inner limit: |z|^2 is compared with its square root",
                 "transf_minimum_radius_05"},
        Param<S>{"fold_strength", &S::fold_strength, -10, 10, "blends the sphere fold's factor with 1",
                 "transf_scale_1"},
        Param<S>{"cylinder", &S::cylinder, 0, 1, "fold on the distance from the z axis instead of the origin",
                 "transf_function_enabled_false"},
        Param<S>{"rotation",
                 &S::rotation,
                 -360,
                 360,
                 "a rotation after each iteration (degrees)",
                 "transf_rotation",
                 {},
                 true},
    };
  }
  void prepare() { rotation_matrix = Rotation3::xyz_degrees(rotation); }
  double bound_radius(const Vec3d*) const {
    const double s = std::fabs(scale);
    return s > 1 ? std::sqrt(3.0) * 2 * (s + 1) / (s - 1) * std::fmax(fold.x, fold.y) : 8;
  }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_AMAZING_SURF_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_AMAZING_SURF_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_AMAZING_SURF_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_AMAZING_SURF_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const AmazingSurf& f, Orbit<F>& o) {
  Vec3<F> z = o.z;
  const F fx = lane<F>(f.fold.x), fy = lane<F>(f.fold.y);
  z.x = abs(z.x + fx) - abs(z.x - fx) - z.x;
  z.y = abs(z.y + fy) - abs(z.y - fy) - z.y;
  F rr = dot(z, z);
  if (f.cylinder) rr = rr - z.z * z.z;
  const F q = lane<F>(std::sqrt(f.min_radius));
  const F dividend = select(rr < q, q, min(rr, lane<F>(1)));
  const F m = lane<F>(f.scale) / dividend;
  z = z * ((m - lane<F>(1)) * lane<F>(f.fold_strength) + lane<F>(1));
  o.dr = o.dr * abs(m) + lane<F>(1);
  o.z = rotate(f.rotation_matrix, z);
}

// Mandelbulber2 adds this formula's c with x and y swapped.
template <class F>
HWY_INLINE void add_c(const AmazingSurf&, Orbit<F>& o) {
  o.z = o.z + Vec3<F>(o.c.y, o.c.x, o.c.z);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
