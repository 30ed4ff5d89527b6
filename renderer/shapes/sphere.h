// Analytic shapes: exact signed distance fields. Useful on their own (CSG with fractals) and as test
// oracles: their normals and hit distances are known in closed form.
#ifndef BULBFARM_SHAPES_SPHERE_H_
#define BULBFARM_SHAPES_SPHERE_H_

#include "base/json_doc.h"

namespace bulbfarm {

struct Sphere {
  static constexpr const char* kType = "sphere";
  double radius = 1;

  static Sphere parse(JsonReader& r) {
    Sphere s;
    s.radius = r.positive("radius", s.radius);
    return s;
  }
  double bound_radius() const { return radius; }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_SPHERE_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_SPHERE_KERNEL_
#undef BULBFARM_SHAPES_SPHERE_KERNEL_
#else
#define BULBFARM_SHAPES_SPHERE_KERNEL_
#endif
#include "renderer/lanes/types.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE DeSample<F> de_shape(const Sphere& s, const Vec3<F>& p) {
  using T = Elem<F>;
  const F r = length(p);
  return {r - F(static_cast<T>(s.radius)), r, F(T(0)), F(T(0))};
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
