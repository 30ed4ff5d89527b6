// An axis-aligned box centred on the origin (before the object's transform), exact SDF.
#ifndef BULBFARM_SHAPES_BOX_H_
#define BULBFARM_SHAPES_BOX_H_

#include <cmath>
#include <optional>

#include "base/json_doc.h"
#include "base/vec3d.h"

namespace bulbfarm {

struct Box {
  static constexpr const char* kType = "box";
  Vec3d half_size{0.5, 0.5, 0.5};

  static Box parse(JsonReader& r) {
    Box b;
    b.half_size = r.vec3("half_size", b.half_size);
    if (!(b.half_size.x > 0 && b.half_size.y > 0 && b.half_size.z > 0))
      throw r.error("half_size", "every half_size component must be > 0");
    return b;
  }
  std::optional<Vec3d> bound_box() const { return half_size; }  // the box proxy: the box itself
  double bound_radius() const {
    return std::sqrt(half_size.x * half_size.x + half_size.y * half_size.y + half_size.z * half_size.z);
  }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_BOX_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_BOX_KERNEL_
#undef BULBFARM_SHAPES_BOX_KERNEL_
#else
#define BULBFARM_SHAPES_BOX_KERNEL_
#endif
#include "renderer/lanes/types.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE DeSample<F> de_shape(const Box& b, const Vec3<F>& p) {
  using T = Elem<F>;
  const F zero(T(0));
  const F qx = abs(p.x) - F(T(b.half_size.x));
  const F qy = abs(p.y) - F(T(b.half_size.y));
  const F qz = abs(p.z) - F(T(b.half_size.z));
  const Vec3<F> outside(max(qx, zero), max(qy, zero), max(qz, zero));
  const F inside = min(max(qx, max(qy, qz)), zero);
  return {length(outside) + inside, length(p), zero, zero};
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
