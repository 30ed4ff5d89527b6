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

// ---- Mixed precision (KernelScene::camera_relative) ----
// The march runs in float lanes on points relative to the camera; each leaf is evaluated from the absolute
// point in double (origin + rel: the float offset is exact in double), so that no digit of a deep zoom's
// coordinates is lost. The polar power-8 bulb (the main job's) then iterates in double only until float's
// rounding is harmless at the point's epsilon, and in float after (mandelbulb.h's bulb8_*_iterations);
// other leaves are evaluated in double and their sample rounded to float.

// A leaf's sample in double lanes W. A two-vector W runs its halves apart for formulas out of line: each
// target compiles fractal_de for its one-vector double type, and only AVX2/AVX3 for two.
template <class W>
HWY_INLINE DeSample<W> de_shape_in_double(const ShapeParams& s, const Vec3<W>& p) {
  return de_any_shape(s, p);
}
template <class D>
HWY_INLINE DeSample<Simd2<D>> de_shape_in_double(const ShapeParams& s, const Vec3<Simd2<D>>& p) {
  using V = Simd<D>;
  const DeSample<V> a = de_any_shape(s, Vec3<V>(V{p.x.a}, V{p.y.a}, V{p.z.a}));
  const DeSample<V> b = de_any_shape(s, Vec3<V>(V{p.x.b}, V{p.y.b}, V{p.z.b}));
  return {{a.d.v, b.d.v}, {a.trap.v, b.trap.v}, {a.iterations.v, b.iterations.v}, {a.object.v, b.object.v}};
}

// The polar power-8 bulb alone, unclipped: the leaf mixed precision iterates partly in float.
inline const Fractal* mixed_bulb8(const KernelNode& node) {
  const auto* f = std::get_if<Fractal>(&node.shape);
  if (!f || f->fast != Fractal::Fast::kMandelbulb || f->clip) return nullptr;
  const Mandelbulb& b = *std::get_if<Mandelbulb>(&f->sequence[0].formula);
  return b.power == 8 && b.polynomial() ? f : nullptr;
}

template <class F>
HWY_INLINE DeSample<F> de_leaf_mixed(const KernelScene& scene, const KernelNode& node, const Vec3<F>& rel) {
  using DL = DoubleLanes<F>;
  using W = typename DL::W;
  using T = Elem<F>;
  const Affine<double>& a = node.xf_d;
  // The absolute point in the leaf's frame, in double, part by part.
  const Vec3<W> origin(W(scene.origin[0]), W(scene.origin[1]), W(scene.origin[2]));
  Vec3<W> p[DL::kParts];
  for (size_t i = 0; i < DL::kParts; ++i)
    p[i] = to_leaf(node, origin + Vec3<W>(DL::part(rel.x, i), DL::part(rel.y, i), DL::part(rel.z, i)));
  // One field of every part's double result, joined into F.
  W field[DL::kParts];
  const auto join = [&](auto&& get) HWY_ATTR {
    for (size_t i = 0; i < DL::kParts; ++i) field[i] = get(i);
    return DL::join(field);
  };
  DeSample<F> s;
  if (const Fractal* f = mixed_bulb8(node)) {
    // The tolerance in the leaf's units (its distances scale to the world's by a.scale).
    const KernelSettings& ks = scene.settings;
    const F eps = max(F(static_cast<T>(ks.eps_per_t)) * length(rel), F(static_cast<T>(ks.eps_floor)));
    const F tolerance = eps * F(static_cast<T>(ks.mixed_tolerance / a.scale));
    bulb_detail::Bulb8Orbit<W> o[DL::kParts];
    for (size_t i = 0; i < DL::kParts; ++i)
      o[i] = bulb_detail::bulb8_double_iterations(f->iterations, f->bailout, p[i],
                                                  f->julia ? lane<W>(f->c) : p[i], DL::part(tolerance, i));
    const Vec3<F> z(join([&](size_t i) HWY_ATTR { return o[i].z.x; }),
                    join([&](size_t i) HWY_ATTR { return o[i].z.y; }),
                    join([&](size_t i) HWY_ATTR { return o[i].z.z; }));
    const Vec3<F> c(join([&](size_t i) HWY_ATTR { return o[i].c.x; }),
                    join([&](size_t i) HWY_ATTR { return o[i].c.y; }),
                    join([&](size_t i) HWY_ATTR { return o[i].c.z; }));
    const bulb_detail::Bulb8Orbit<F> in_float(z, c, join([&](size_t i) HWY_ATTR { return o[i].dr; }),
                                              join([&](size_t i) HWY_ATTR { return o[i].trap; }),
                                              join([&](size_t i) HWY_ATTR { return o[i].iterations; }),
                                              join([&](size_t i) HWY_ATTR { return o[i].alive; }));
    s = bulb_detail::bulb8_float_iterations(f->iterations, f->bailout, in_float);
  } else {
    DeSample<W> d[DL::kParts];
    for (size_t i = 0; i < DL::kParts; ++i) d[i] = de_shape_in_double(node.shape, p[i]);
    s = {join([&](size_t i) HWY_ATTR { return d[i].d; }), join([&](size_t i) HWY_ATTR { return d[i].trap; }),
         join([&](size_t i) HWY_ATTR { return d[i].iterations; }), F(T(0))};
  }
  if (!a.identity) s.d = s.d * F(node.xf_f.scale);
  s.object = F(node.object_f);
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
template <bool kMixed, class F>
HWY_INLINE DeSample<F> program_de(const KernelScene& scene, const KernelNode* begin, const KernelNode* end,
                                  const Vec3<F>& p) {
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
      DeSample<F> s;
      if constexpr (kMixed)
        s = de_leaf_mixed(scene, *node, p);
      else
        s = de_leaf(*node, p);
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

// A camera-relative scene's program, out of line: the march inlines the float program, and this one
// beside it would share its registers (mixed frames measured as fast either way).
template <class F>
HWY_NOINLINE DeSample<F> program_de_mixed(const KernelScene& scene, const KernelNode* begin,
                                          const KernelNode* end, const Vec3<F>& p) {
  return program_de<true>(scene, begin, end, p);
}

// The program slice [begin, end) of the scene at p. In a camera-relative scene p is relative to
// scene.origin (float lanes only: build_frame makes a scene camera-relative only for a float march).
template <class F>
HWY_INLINE DeSample<F> slice_de(const KernelScene& scene, uint32_t begin, uint32_t end, const Vec3<F>& p) {
  const KernelNode* nodes = scene.program.data();
  if constexpr (sizeof(Elem<F>) == 4)
    if (scene.camera_relative) return program_de_mixed(scene, nodes + begin, nodes + end, p);
  return program_de<false>(scene, nodes + begin, nodes + end, p);
}

template <class F>
HWY_INLINE DeSample<F> scene_de(const KernelScene& scene, const Vec3<F>& p) {
  return slice_de(scene, 0, static_cast<uint32_t>(scene.program.size()), p);
}

template <class F>
HWY_INLINE DeSample<F> root_de(const KernelScene& scene, const KernelRoot& root, const Vec3<F>& p) {
  return slice_de(scene, root.begin, root.end, p);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // toggle guard
