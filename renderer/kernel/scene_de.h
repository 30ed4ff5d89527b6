// The scene's distance estimator: runs the KernelScene's postfix CSG program for a vector of points.
// CSG as in the paper (section 3.2): union = min, intersection = max, difference = max(a, -b), plus a
// polynomial smooth union. Each leaf is evaluated in its local frame and its distance scaled back to world.
#if defined(BULBFARM_KERNEL_SCENE_DE_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_KERNEL_SCENE_DE_H_
#undef BULBFARM_KERNEL_SCENE_DE_H_
#else
#define BULBFARM_KERNEL_SCENE_DE_H_
#endif

#include <limits>
#include <variant>

#include "renderer/kernel/kernel_scene.h"
#include "renderer/lanes/types.h"
// Every shape's kernel section (registry.h includes them all; re-included here per SIMD target).
#include "renderer/shapes/box.h"
#include "renderer/shapes/fractal.h"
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

// p in the leaf's own frame.
template <class F>
HWY_INLINE Vec3<F> to_leaf(const KernelNode& node, const Vec3<F>& p) {
  using T = Elem<F>;
  const Affine<T>& a = node.xf<T>();
  if (a.identity) return p;
  const F x = p.x - F(a.t[0]), y = p.y - F(a.t[1]), z = p.z - F(a.t[2]);
  return {F(a.m[0]) * x + F(a.m[1]) * y + F(a.m[2]) * z, F(a.m[3]) * x + F(a.m[4]) * y + F(a.m[5]) * z,
          F(a.m[6]) * x + F(a.m[7]) * y + F(a.m[8]) * z};
}

template <class F>
HWY_INLINE DeSample<F> de_leaf(const KernelNode& node, const Vec3<F>& p) {
  using T = Elem<F>;
  const Affine<T>& a = node.xf<T>();
  DeSample<F> s;
  if (a.identity) {
    s = de_any_shape(node.shape, p);
  } else {
    s = de_any_shape(node.shape, to_leaf(node, p));
    s.d = s.d * F(a.scale);
  }
  s.object = F(sizeof(T) == 4 ? static_cast<T>(node.object_f) : static_cast<T>(node.object_d));
  return s;
}

template <class F>
HWY_INLINE DeSample<F> csg_union(const DeSample<F>& a, const DeSample<F>& b) {
  return select(b.d < a.d, b, a);
}

// Joins `b` into the running value `acc` as `node.fold` says.
template <class F>
HWY_INLINE void csg_fold(DeSample<F>& acc, const DeSample<F>& b, const KernelNode& node) {
  using T = Elem<F>;
  switch (node.fold) {
    case KernelNode::kFirst:
      acc = b;
      break;
    case KernelNode::kUnion:
      acc = csg_union(acc, b);
      break;
    case KernelNode::kIntersection:
      acc = select(b.d > acc.d, b, acc);
      break;
    case KernelNode::kDifference: {
      const F cut = -b.d;
      if (node.marks_cut) acc.trap = select(cut > acc.d, F(T(kCutFaceTrap)), acc.trap);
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
  }
}

// The value "nothing here": an operand that a union of operands ignores.
template <class F>
HWY_INLINE DeSample<F> nothing() {
  using T = Elem<F>;
  const F zero(T(0));
  return {F(std::numeric_limits<T>::infinity()), zero, zero, zero};
}

// Runs the program slice [begin, end), the union of its top-level operands. iterations: the sum over
// every leaf evaluated.
template <class F>
HWY_INLINE DeSample<F> program_de(const KernelNode* begin, const KernelNode* end, const Vec3<F>& p) {
  using T = Elem<F>;
  // [0]: the union of the top-level operands so far; [i]: the running value of the i-th open CSG node.
  // Sized by the nesting limit, which build_kernel_scene enforces. A slice's first operand may join [0]
  // by union (a root other than the scene's first), so [0] starts as nothing.
  DeSample<F> open[kMaxCsgNesting];
  open[0] = nothing<F>();
  int top = 0;
  F iterations(T(0));
  for (const KernelNode* node = begin; node != end; ++node) {
    if (node->kind == KernelNode::kShape) {
      const DeSample<F> s = de_leaf(*node, p);
      iterations = iterations + s.iterations;
      csg_fold(open[top], s, *node);
    } else if (node->kind == KernelNode::kOpen) {
      ++top;
    } else {
      --top;
      csg_fold(open[top], open[top + 1], *node);
    }
  }
  DeSample<F> result = open[0];
  result.iterations = iterations;
  return result;
}

template <class F>
HWY_INLINE DeSample<F> scene_de(const KernelScene& scene, const Vec3<F>& p) {
  return program_de(scene.program.data(), scene.program.data() + scene.program.size(), p);
}

template <class F>
HWY_INLINE DeSample<F> root_de(const KernelScene& scene, const KernelRoot& root, const Vec3<F>& p) {
  return program_de(scene.program.data() + root.begin, scene.program.data() + root.end, p);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // toggle guard
