// The scene's distance estimator: runs the KernelScene's postfix CSG program for a vector of points.
// CSG as in the paper (section 3.2): union = min, intersection = max, difference = max(a, -b), plus a
// polynomial smooth union. Each leaf is evaluated in its local frame and its distance scaled back to world.
#if defined(BULBFARM_KERNEL_SCENE_DE_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_KERNEL_SCENE_DE_H_
#undef BULBFARM_KERNEL_SCENE_DE_H_
#else
#define BULBFARM_KERNEL_SCENE_DE_H_
#endif

#include <variant>

#include "renderer/kernel/kernel_scene.h"
#include "renderer/kernel/types.h"
// Every shape's kernel section (registry.h includes them all; re-included here per SIMD target).
#include "renderer/shapes/box.h"
#include "renderer/shapes/mandelbox.h"
#include "renderer/shapes/mandelbulb.h"
#include "renderer/shapes/sphere.h"

HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

// Calls de_shape on the alternative the variant holds, without std::visit (whose instantiation would live
// outside this target's attributes).
template <class F, size_t I = 0>
HWY_INLINE DeSample<F> de_any_shape(const ShapeParams& s, const Vec3<F>& p) {
  if constexpr (I + 1 < std::variant_size_v<ShapeParams>) {
    if (s.index() != I) return de_any_shape<F, I + 1>(s, p);
  }
  return de_shape(*std::get_if<I>(&s), p);
}

template <class F>
HWY_INLINE DeSample<F> de_leaf(const KernelNode& node, const Vec3<F>& p) {
  using T = Elem<F>;
  const Affine<T>& a = node.xf<T>();
  DeSample<F> s;
  if (a.identity) {
    s = de_any_shape(node.shape, p);
  } else {
    const F x = p.x - F(a.t[0]), y = p.y - F(a.t[1]), z = p.z - F(a.t[2]);
    const Vec3<F> q(F(a.m[0]) * x + F(a.m[1]) * y + F(a.m[2]) * z,
                    F(a.m[3]) * x + F(a.m[4]) * y + F(a.m[5]) * z,
                    F(a.m[6]) * x + F(a.m[7]) * y + F(a.m[8]) * z);
    s = de_any_shape(node.shape, q);
    s.d = s.d * F(a.scale);
  }
  s.object = F(sizeof(T) == 4 ? static_cast<T>(node.object_f) : static_cast<T>(node.object_d));
  return s;
}

template <class F>
HWY_INLINE DeSample<F> csg_union(const DeSample<F>& a, const DeSample<F>& b) {
  return select(b.d < a.d, b, a);
}

template <class F>
HWY_INLINE DeSample<F> scene_de(const KernelScene& scene, const Vec3<F>& p) {
  using T = Elem<F>;
  DeSample<F> stack[kMaxCsgNesting];
  stack[0] = {F(T(1e30)), F(T(0)), F(T(0)), F(T(0))};  // (the program is never empty)
  int top = 0;
  F iterations(T(0));
  for (const KernelNode& node : scene.program) {
    if (node.kind == KernelNode::kShape) {
      stack[top] = de_leaf(node, p);
      iterations = iterations + stack[top].iterations;
      ++top;
      continue;
    }
    const int first = top - node.child_count;
    DeSample<F> acc = stack[first];
    for (int i = first + 1; i < top; ++i) {
      const DeSample<F>& b = stack[i];
      switch (node.kind) {
        case KernelNode::kUnion:
          acc = csg_union(acc, b);
          break;
        case KernelNode::kIntersection:
          acc = select(b.d > acc.d, b, acc);
          break;
        case KernelNode::kDifference: {
          const F cut = -b.d;
          acc.d = max(acc.d, cut);
          break;
        }
        case KernelNode::kSmoothUnion: {
          // Quadratic smooth minimum (blend radius k): min(a, b) - h^2 k / 4, h = max(k - |a - b|, 0) / k.
          const F k(sizeof(T) == 4 ? static_cast<T>(node.smooth_f) : static_cast<T>(node.smooth_d));
          const F h = max(k - abs(acc.d - b.d), F(T(0))) / k;
          DeSample<F> nearer = csg_union(acc, b);
          nearer.d = nearer.d - h * h * k * F(T(0.25));
          acc = nearer;
          break;
        }
        case KernelNode::kShape:
          break;
      }
    }
    top = first + 1;
    stack[first] = acc;
  }
  DeSample<F> result = stack[0];
  for (int i = 1; i < top; ++i) result = csg_union(result, stack[i]);
  result.iterations = iterations;
  return result;
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // toggle guard
