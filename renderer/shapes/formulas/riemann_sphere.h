// Msltoe's Riemann sphere map: project z/|z| stereographically to the plane, fold it with |sin|, project
// back and scale by |z|^(2p) - 1/4. No derivative: the delta DE. Mandelbulber2: riemann_sphere_msltoe
// (id 72, RiemannSphereMsltoeIteration).
#ifndef BULBFARM_SHAPES_FORMULAS_RIEMANN_SPHERE_H_
#define BULBFARM_SHAPES_FORMULAS_RIEMANN_SPHERE_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct RiemannSphere {
  static constexpr FormulaInfo kInfo{
      "riemann_sphere",
      "Riemann sphere (Msltoe)",
      "A stereographic fold of the sphere of directions; distance by the delta DE.",
      "riemann_sphere_msltoe (id 72, RiemannSphereMsltoeIteration)",
      72,
      Derivative::kNone,
      false,
      12,
      1.5};
  double scale = 1;
  double offset_a = 0;
  double offset_b = 0;
  Vec3d addition{0, 0, 0};
  Vec3d rotation{0, 0, 0};
  Rotation3 rotation_matrix;  // from rotation, by prepare()

  static constexpr auto params() {
    using S = RiemannSphere;
    return std::array{
        Param<S>{"scale", &S::scale, 0.01, 10, "z is scaled to this length before the projection",
                 "transf_scale"},
        Param<S>{"offset_a", &S::offset_a, -10, 10,
                 "phase of the fold along the plane's first axis (radians)", "transf_offsetA_0"},
        Param<S>{"offset_b", &S::offset_b, -10, 10,
                 "phase of the fold along the plane's second axis (radians)", "transf_offsetB_0"},
        Param<S>{"addition", &S::addition, -10, 10, "added after each iteration", "transf_addition_constant"},
        Param<S>{"rotation",
                 &S::rotation,
                 -360,
                 360,
                 "a rotation before each iteration (degrees)",
                 "transf_rotation",
                 {},
                 true},
    };
  }
  void prepare() { rotation_matrix = Rotation3::xyz_degrees(rotation); }
  double bound_radius(const Vec3d*) const { return 1.6; }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_RIEMANN_SPHERE_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_RIEMANN_SPHERE_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_RIEMANN_SPHERE_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_RIEMANN_SPHERE_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const RiemannSphere& f, Orbit<F>& o) {
  const F one = lane<F>(1);
  Vec3<F> z = rotate(f.rotation_matrix, o.z) * (lane<F>(f.scale) / o.r);
  const F q = one / (one - z.z);
  F s = z.x * q, t = z.y * q;
  F p = one + s * s + t * t;
  F ss, cs;
  sincos(lane<F>(kPi) * s + lane<F>(f.offset_a), &ss, &cs);
  s = abs(ss);
  sincos(lane<F>(kPi) * t + lane<F>(f.offset_b), &ss, &cs);
  t = abs(ss);
  p = min(p, lane<F>(36));
  const F rho = pow(o.r * o.r, p) - lane<F>(0.25);
  const F k = rho / (one + s * s + t * t);
  o.z = Vec3<F>(lane<F>(2) * s * k, lane<F>(2) * t * k, (s * s + t * t - one) * k) + lane<F>(f.addition);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
