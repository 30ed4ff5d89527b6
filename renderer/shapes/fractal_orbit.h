// The orbit loop of every formula and hybrid (fractal.h explains the rules), written once on the lane
// type: the definition of fractal_de, instantiated for every lane type by
// renderer/render/per_target/fractal.cpp.
#if defined(BULBFARM_SHAPES_FRACTAL_ORBIT_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FRACTAL_ORBIT_H_
#undef BULBFARM_SHAPES_FRACTAL_ORBIT_H_
#else
#define BULBFARM_SHAPES_FRACTAL_ORBIT_H_
#endif
#include <limits>
#include <utility>

#include "renderer/lanes/lane_math.h"
#include "renderer/lanes/types.h"
#include "renderer/shapes/formula.h"
#include "renderer/shapes/formulas.h"  // every formula's kernel section, for this target
#include "renderer/shapes/fractal.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

namespace fractal_detail {

template <class F, class S>
HWY_INLINE void step_formula(const S& formula, bool adds_c, Orbit<F>& o) {
  iterate(formula, o);
  if (adds_c) add_c(formula, o);
}

template <class F, size_t... I>
HWY_INLINE void step_any(const FormulaParams& f, bool adds_c, Orbit<F>& o, std::index_sequence<I...>) {
  (void)((f.index() == I ? (step_formula(*std::get_if<I>(&f), adds_c, o), true) : false) || ...);
}

template <class F>
struct OrbitEnd {
  Vec3<F> z;
  F dr;
  F r2;
  F trap;
  F iterations;
};

// The orbit of p, Mandelbulber2's loop: at least one iteration; after each, c is added where the slot's
// formula adds it, an iterate that is no longer finite is undone and ends the orbit, and |z| > bailout
// ends it. A lane stops after `limit` iterations (the delta DE's neighbours stop where the centre did).
// One is a template on the formula (a one-formula object: no dispatch, parameters hoisted), the other
// dispatches per iteration (a hybrid).
template <class F, class Step>
HWY_INLINE OrbitEnd<F> run_orbit(const Fractal& f, const Vec3<F>& p, F limit, Step step) {
  using T = Elem<F>;
  const F bail2 = lane<F>(f.bailout * f.bailout);
  const F finite = lane<F>(std::numeric_limits<T>::max());
  Orbit<F> o{p, lane<F>(1), lane<F>(0), f.julia ? lane<F>(f.c) : p, p};
  F r2 = dot(p, p);
  F trap = r2;
  F iterations = lane<F>(0);
  auto alive = lane<F>(0) < limit;
  // Mandelbulber2's extra bailout for the pseudo-Kleinian family: an orbit that has settled on a fixed
  // point or a 2-cycle (|z - z_1| or |z - z_2| below 0.1 |z| / bailout) ends there.
  Vec3<F> before_last = p;
  const F settled = lane<F>(0.1 / f.bailout);
  for (int i = 0; i < f.iterations && any(alive); ++i) {
    const size_t slot = f.order[static_cast<size_t>(i)];
    const Vec3<F> last = o.z;
    Orbit<F> n = o;
    n.r = max(sqrt(r2), lane<F>(1e-30));
    step(slot, n);  // the formula's iteration, and c added where it adds c
    const F n2 = dot(n.z, n.z);
    const auto ok = n2 <= finite;  // false for inf and NaN
    o.z = select(alive & ok, n.z, o.z);
    o.dr = select(alive, n.dr, o.dr);
    r2 = select(alive & ok, n2, r2);
    trap = select(alive & ok & (r2 < trap), r2, trap);
    iterations = iterations + ones_where<F>(alive);
    const auto bounded = r2 <= bail2, within = iterations < limit;  // named: see lane_math.h's sincos
    if (f.stop_at_cycles) {
      const F limit_distance = sqrt(n2) * settled;
      const auto fixed = length(n.z - last) < limit_distance;
      const auto cycle = length(n.z - before_last) < limit_distance;
      before_last = select(alive, last, before_last);
      alive = alive & !(fixed | cycle);
    }
    alive = alive & ok & bounded & within;
  }
  return {o.z, o.dr, r2, trap, iterations};
}

template <class F, class S>
HWY_INLINE OrbitEnd<F> orbit_of(const Fractal& f, const S& formula, const Vec3<F>& p, F limit) {
  const bool adds_c = f.adds_c[0];
  return run_orbit(f, p, limit, [&](size_t, Orbit<F>& o) { step_formula(formula, adds_c, o); });
}

template <class F>
HWY_INLINE OrbitEnd<F> orbit_hybrid(const Fractal& f, const Vec3<F>& p, F limit) {
  constexpr auto kIndices = std::make_index_sequence<std::variant_size_v<FormulaParams>>{};
  return run_orbit(f, p, limit, [&](size_t slot, Orbit<F>& o) {
    step_any(f.sequence[slot].formula, f.adds_c[slot] != 0, o, kIndices);
  });
}

template <class F>
HWY_INLINE F analytic_distance(const Fractal& f, const OrbitEnd<F>& e) {
  using T = Elem<F>;
  const F r2 = min(e.r2, lane<F>(std::numeric_limits<T>::max()));
  const F r = sqrt(r2);
  const auto positive = e.dr > lane<F>(0);
  const F dr = select(positive, e.dr, lane<F>(1));
  F d;
  switch (f.de) {
    case FractalDe::kLog:
      d = log(max(r2, lane<F>(std::numeric_limits<T>::min()))) * (r / (lane<F>(4) * dr));
      break;
    case FractalDe::kIfs:
      d = (r - lane<F>(2)) / dr;
      break;
    case FractalDe::kPseudoKleinian: {
      const F rxy = sqrt(e.z.x * e.z.x + e.z.y * e.z.y);
      d = max(rxy - lane<F>(f.de_cylinder), abs(rxy * e.z.z) / max(r, lane<F>(1e-30))) / dr;
      break;
    }
    default:
      d = r / dr;
  }
  return select(positive, d, r);
}

// Forward differences of |z| over the centre's iteration count; h is relative to |p| and to the precision
// (a step far below float's resolution would measure rounding, not the gradient).
template <class F, class Orbiter>
HWY_INLINE F delta_distance(const Fractal& f, const Vec3<F>& p, const OrbitEnd<F>& centre, Orbiter orbiter) {
  using T = Elem<F>;
  const F h = max(length(p), lane<F>(1)) * lane<F>(sizeof(T) == 4 ? 1e-4 : 1e-8);
  const F r = sqrt(min(centre.r2, lane<F>(std::numeric_limits<T>::max())));
  const F rx = sqrt(orbiter(Vec3<F>(p.x + h, p.y, p.z), centre.iterations).r2);
  const F ry = sqrt(orbiter(Vec3<F>(p.x, p.y + h, p.z), centre.iterations).r2);
  const F rz = sqrt(orbiter(Vec3<F>(p.x, p.y, p.z + h), centre.iterations).r2);
  const F gx = (rx - r) / h, gy = (ry - r) / h, gz = (rz - r) / h;
  const F g = sqrt(gx * gx + gy * gy + gz * gz);
  const auto positive = g > lane<F>(0);
  const F gs = select(positive, g, lane<F>(1));
  // Mandelbulber2's delta estimates: 0.5 r ln r / |grad r|, or 0.5 r / |grad r| for the linear ones.
  const F d = f.de == FractalDe::kLog
                  ? log(max(r * r, lane<F>(std::numeric_limits<T>::min()))) * (r / (lane<F>(4) * gs))
                  : lane<F>(0.5) * r / gs;
  return select(positive, d, r);
}

template <class F, class Orbiter>
HWY_INLINE DeSample<F> finish_de(const Fractal& f, const Vec3<F>& p, Orbiter orbiter) {
  using T = Elem<F>;
  const OrbitEnd<F> e = orbiter(p, lane<F>(static_cast<T>(f.iterations)));
  const F d = f.delta ? delta_distance(f, p, e, orbiter) : analytic_distance(f, e);
  return {d, sqrt(e.trap), e.iterations, lane<F>(0)};
}

template <class F, size_t... I>
HWY_INLINE DeSample<F> single_de(const Fractal& f, const Vec3<F>& p, std::index_sequence<I...>) {
  DeSample<F> out;
  const FormulaParams& formula = f.sequence[0].formula;
  (void)((formula.index() == I ? (out = finish_de(f, p,
                                                  [&](const Vec3<F>& q, F limit) {
                                                    return orbit_of(f, *std::get_if<I>(&formula), q, limit);
                                                  }),
                                  true)
                               : false) ||
         ...);
  return out;
}

}  // namespace fractal_detail

template <class F>
HWY_NOINLINE DeSample<F> fractal_de(const Fractal& f, const Vec3<F>& p) {
  if (!f.hybrid)
    return fractal_detail::single_de(f, p, std::make_index_sequence<std::variant_size_v<FormulaParams>>{});
  return fractal_detail::finish_de(
      f, p, [&](const Vec3<F>& q, F limit) { return fractal_detail::orbit_hybrid(f, q, limit); });
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif  // toggle guard
