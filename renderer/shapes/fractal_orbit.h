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

// The interior estimate: the distance from a point c inside the set to the wall of its hyperbolic
// component, the region around c whose orbits are attracted to a cycle of the same period.
//
// 1. The cycle. The orbit of c runs until it escapes, settles on a fixed point (tested on every step),
//    returns to a reference iterate within kTolerance, or reaches interior_iterations. The reference is
//    the iterate at 1, 2, 4, 8, ... (Brent's cycle finding): once the orbit has settled, the first return
//    comes after exactly one period p, and it is found by at most twice the iterations the orbit took to
//    settle. A return must also be far nearer than the iterates between (see closest2). Every lane runs
//    the same schedule.
// 2. Its multiplier. From the return point z_0, p more iterations walk the cycle and carry, in the
//    conformal approximation the exterior log DE makes (|f'(z)| = n |z|^(n-1), |f''(z)| = n (n-1)
//    |z|^(n-2) for z -> z^n + c), the magnitudes of the p-fold map w's derivatives at the cycle:
//      Z = |dw/dz|, C = |dw/dc|, ZZ = |d2w/dz2|, CZ = |d2w/dz dc|  (each a triangle-inequality bound).
//    lambda = Z is the attraction rate (0 at the component's centre, 1 on its wall). As in the 2D
//    interior DE, lambda's derivative along c is bounded by G = CZ + ZZ C / (1 - lambda) (the cycle moves
//    with c by dz/dc = (dw/dc) / (1 - dw/dz)). Where the map stretches some directions more than the
//    conformal n |z|^(n-1) (the bulb's azimuth near the poles), C, ZZ and CZ take the formula's
//    interior_stretch (formula.h), so that G still bounds how fast lambda can change.
// 3. The distance. Near a component's centre, where the critical point 0 lies on the cycle, lambda grows
//    like |c - centre|^(n-1); its root h = lambda^(1/(n-1)) grows linearly, so a Newton step on h to the
//    wall h_w = interior_wall^(1/(n-1)) is the estimate:  d = (h_w - h) (n - 1) lambda / (h G).
//    It is exact on the period-1 model lambda = n |c|^(n-1), and negative beyond the wall.
// A point whose orbit escapes is in the solid: -(its exterior estimate). A bounded orbit with no cycle
// found (near the set's boundary, or slowly attracted) is taken as on the wall: 0. The figures of how
// far it overestimates, and of rays that never pass an escaping point, are tests/test_interior.cpp's.
template <class F, class Step, class Stretch>
HWY_INLINE InteriorSample<F> interior_sample(const Fractal& f, const Vec3<F>& p, Step step, Stretch stretch) {
  using T = Elem<F>;
  constexpr double kTolerance = 1e-4;  // return distance; far above float's rounding of a settled orbit
  const F zero = lane<F>(0), one = lane<F>(1), tiny = lane<F>(1e-30);
  const F bail2 = lane<F>(f.bailout * f.bailout);
  const F finite = lane<F>(std::numeric_limits<T>::max());
  const F tolerance2 = lane<F>(kTolerance * kTolerance);
  Orbit<F> o{p, one, zero, p, p};
  F r2 = dot(p, p);
  F trap = r2;
  F iterations = zero, period = zero;
  auto searching = r2 <= bail2;
  auto escaped = !searching;
  Vec3<F> reference = p;
  int reference_at = 0, next_reference = 1;
  // A return counts only if it is 256 times nearer than every iterate since the reference: an orbit that
  // spirals (or swings) into a fixed point comes back near the reference after a few turns, and that is
  // no cycle (the 256 tells them apart up to an attraction rate of 0.996).
  F closest2 = finite;
  F moved2_before = finite;
  for (int i = 1; i <= f.interior_iterations && any(searching); ++i) {
    Orbit<F> n = o;
    n.r = max(sqrt(r2), tiny);
    step(n);
    const F n2 = dot(n.z, n.z);
    const auto ok = n2 <= finite;  // false for inf and NaN
    const Vec3<F> last = o.z;
    o.z = select(searching & ok, n.z, o.z);
    o.dr = select(searching, n.dr, o.dr);
    r2 = select(searching & ok, n2, r2);
    trap = select(searching & ok & (r2 < trap), r2, trap);
    iterations = iterations + ones_where<F>(searching);
    const auto bounded = ok & (r2 <= bail2);  // named: see lane_math.h's sincos
    escaped = escaped | (searching & !bounded);
    searching = searching & bounded;
    // Most points of a bulb are attracted to a fixed point: a period of 1 is tested on every step, so
    // that it is found as soon as the orbit settles, not at the next reference. It has settled when the
    // fixed point is within the tolerance, |moved| q / (1 - q) < kTolerance with q the ratio of the
    // last two moves (a rate near 1 settles slowly, and needs a smaller move; q / (1 - q) is taken as
    // 1 / (1 - q), the safe side).
    const Vec3<F> moved = o.z - last;
    const F moved2 = dot(moved, moved);
    const F q = sqrt(moved2 / max(moved2_before, lane<F>(std::numeric_limits<T>::min())));
    const F margin = max(one - q, zero);
    const auto settled = searching & (moved2 < tolerance2 * margin * margin);
    moved2_before = moved2;
    period = select(settled, one, period);
    searching = searching & !settled;
    const Vec3<F> back = o.z - reference;
    const F away2 = dot(back, back);
    const auto returned = searching & (away2 < tolerance2) & (away2 * lane<F>(65536) < closest2);
    period = select(returned, lane<F>(i - reference_at), period);
    searching = searching & !returned;
    closest2 = min(closest2, away2);
    if (i == next_reference) {
      reference = o.z;
      reference_at = i;
      next_reference *= 2;
      closest2 = finite;
    }
  }

  // The cycle's derivatives, lane by lane for its own period.
  const auto found = period > zero;
  const double n = f.interior_power;
  const F kn = lane<F>(n), kn1 = lane<F>(n * (n - 1));
  F Z = one, C = zero, ZZ = zero, CZ = zero;
  Orbit<F> w = o;
  for (int k = 0; k <= f.interior_iterations; ++k) {
    const auto walking = found & (lane<F>(k) < period);
    if (!any(walking)) break;
    const F r = max(sqrt(dot(w.z, w.z)), tiny);
    const F a = kn * pow_uniform(r, n - 1);
    const F b = n == 2 ? kn1 : kn1 * pow_uniform(r, n - 2);
    const F s = stretch(w.z, r);  // the non-conformal part of |f'| bounds c's derivatives
    const F as = a * s, bs = b * s * s;
    ZZ = select(walking, bs * Z * Z + as * ZZ, ZZ);
    CZ = select(walking, bs * C * Z + as * CZ, CZ);
    Z = select(walking, as * Z, Z);
    C = select(walking, as * C + one, C);
    Orbit<F> next = w;
    next.r = r;
    step(next);
    w.z = select(walking, next.z, w.z);
    iterations = iterations + ones_where<F>(walking);
  }
  const F lambda = Z;
  const F G = CZ + ZZ * C / max(one - lambda, lane<F>(1e-6));
  const double root = 1 / (n - 1);
  const F h = pow(max(lambda, tiny), lane<F>(root));
  const F h_wall = lane<F>(std::pow(f.interior_wall, root));
  F inside = (h_wall - h) * lane<F>(n - 1) * lambda / (h * max(G, tiny));
  inside = min(select(inside == inside, inside, zero), lane<F>(f.interior_reach));  // NaN (0/0): a wall

  const OrbitEnd<F> end{o.z, o.dr, r2, trap, iterations};
  const F outside = -analytic_distance(f, end);
  const F d = select(found, inside, select(escaped, outside, zero));
  return {{d, sqrt(trap), iterations, zero}, period, select(found, lambda, zero)};
}

template <class F, size_t... I>
HWY_INLINE InteriorSample<F> single_interior(const Fractal& f, const Vec3<F>& p, std::index_sequence<I...>) {
  InteriorSample<F> out;
  const FormulaParams& formula = f.sequence[0].formula;
  const bool adds_c = f.adds_c[0];
  (void)((formula.index() == I ? (out = interior_sample(
                                      f, p,
                                      [&](Orbit<F>& o) {
                                        interior_iterate(*std::get_if<I>(&formula), o);
                                        if (adds_c) add_c(*std::get_if<I>(&formula), o);
                                      },
                                      [&](const Vec3<F>& z, F r) {
                                        return interior_stretch(*std::get_if<I>(&formula), z, r);
                                      }),
                                  true)
                               : false) ||
         ...);
  return out;
}

}  // namespace fractal_detail

template <class F>
HWY_NOINLINE InteriorSample<F> fractal_interior(const Fractal& f, const Vec3<F>& p) {
  return fractal_detail::single_interior(f, p,
                                         std::make_index_sequence<std::variant_size_v<FormulaParams>>{});
}

template <class F>
HWY_NOINLINE DeSample<F> fractal_de(const Fractal& f, const Vec3<F>& p) {
  if (f.interior) return fractal_interior(f, p).de;
  if (!f.hybrid)
    return fractal_detail::single_de(f, p, std::make_index_sequence<std::variant_size_v<FormulaParams>>{});
  return fractal_detail::finish_de(
      f, p, [&](const Vec3<F>& q, F limit) { return fractal_detail::orbit_hybrid(f, q, limit); });
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif  // toggle guard
