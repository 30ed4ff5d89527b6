// Tracing a batch of rays, packet by packet: bounds -> sphere tracing (the paper's Algorithm 2 with a
// pixel-footprint epsilon and optional over-relaxation) -> refinement -> normal (central differences) ->
// ambient occlusion -> shadow rays. One template for every lane type: F = float/double traces one ray at a
// time (the reference); F = Simd<D> traces Lanes(D) rays with active-lane masks.
#if defined(BULBFARM_KERNEL_TRACE_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_KERNEL_TRACE_H_
#undef BULBFARM_KERNEL_TRACE_H_
#else
#define BULBFARM_KERNEL_TRACE_H_
#endif

#include <algorithm>
#include <chrono>
#include <cmath>

#include "renderer/kernel/kernel_scene.h"
#include "renderer/kernel/march_record.h"
#include "renderer/kernel/scene_de.h"
#include "renderer/proxies/cells.h"
#include "renderer/proxies/proxy_bvh.h"

HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
struct Tracer {
  using T = Elem<F>;
  using M = MaskOf<F>;
  static constexpr size_t kLanes = LaneTraits<F>::kLanes;

  const KernelScene& scene;
  KernelCounters& counters;
  const F eps_per_t, eps_floor;

  // Whether steps and shading points evaluate root by root (proxies on, several roots). With a single
  // root, proxies only narrow where its rays start and end, and every step is the whole scene's, which
  // is the same value without the bookkeeping.
  const bool per_root;
  // A single root with cells: its steps are the whole scene's, and the march jumps the gaps between the
  // runs of cells along each ray.
  const bool gaps;

  Tracer(const KernelScene& s, KernelCounters& c)
      : scene(s),
        counters(c),
        eps_per_t(static_cast<T>(s.settings.eps_per_t)),
        eps_floor(static_cast<T>(s.settings.eps_floor)),
        per_root(s.proxies != KernelProxies::kOff && s.roots.size() > 1),
        gaps(s.proxies == KernelProxies::kCells && s.roots.size() == 1 && s.roots[0].cells &&
             s.roots[0].cells->count != 1) {}

  static F k(double v) { return F(static_cast<T>(v)); }

  HWY_INLINE F epsilon(F t) const { return max(eps_per_t * t, eps_floor); }

  // The scene DE at p, counted for the active lanes. Sphere tracing inlines it (march_step): a call passes
  // p and the sample through memory and spills the marcher's live vectors around it, and inlined the
  // still's primary march is 4-8% faster (whole frame 3-5%, AVX3x2, one thread). Shading's one-off
  // evaluations call the out-of-line copy (de), so that not every call site carries every formula.
  HWY_INLINE DeSample<F> de_inline(const Vec3<F>& p, M active) {
    const DeSample<F> s = scene_de(scene, p);
    counters.de_evaluations += count_true(active);
    counters.object_evaluations += count_true(active) * scene.roots.size();
    counters.lane_slots += kLanes;
    last_iterations = select(active, s.iterations, k(0));
    iterations_pending = iterations_pending + last_iterations;
    return s;
  }
  HWY_NOINLINE DeSample<F> de(const Vec3<F>& p, M active) {
    return per_root ? de_near(p, active) : de_inline(p, active);
  }
  static HWY_INLINE uint64_t lane_sum(F v) {  // of integer-valued lanes
    T lanes[kLanes];
    LaneTraits<F>::store(v, lanes);
    uint64_t sum = 0;
    for (size_t i = 0; i < kLanes; ++i) sum += static_cast<uint64_t>(lanes[i]);
    return sum;
  }
  // Iterations are summed per lane in a vector (exact: far below 2^24 per packet) and moved into the
  // integer counters once per phase, not once per DE call.
  HWY_INLINE void flush_iterations() {
    counters.de_iterations += lane_sum(iterations_pending);
    iterations_pending = k(0);
  }
  F iterations_pending = k(0);
  F last_iterations = k(0);

  // Where the ray meets the sphere b: [t0, t1], clipped to t >= 0, in the lanes of `useful`.
  HWY_INLINE void sphere_interval(const BoundSphere& b, const Vec3<F>& o, const Vec3<F>& d, F* t0, F* t1,
                                  M* useful) const {
    const Vec3<F> oc = o - Vec3<F>(k(b.center[0]), k(b.center[1]), k(b.center[2]));
    const F half_b = dot(oc, d);
    const F c = dot(oc, oc) - k(b.radius * b.radius);
    const F disc = half_b * half_b - c;
    const M hit = disc >= k(0);
    const F root = sqrt(max(disc, k(0)));
    *t0 = max(-half_b - root, k(0));
    *t1 = -half_b + root;
    *useful = hit & (*t1 > k(0));
  }

  // sphere_interval for proxies, from the ray's closest approach to the centre: its discriminant, R^2 minus
  // the squared distance of that approach, keeps its precision for a small sphere far away, where
  // |oc|^2 - R^2 cancels (interval() keeps the old form: the bound is where rays start, to the last bit).
  HWY_INLINE void proxy_interval(const BoundSphere& b, const Vec3<F>& o, const Vec3<F>& d, F* t0, F* t1,
                                 M* useful) const {
    const Vec3<F> oc = o - Vec3<F>(k(b.center[0]), k(b.center[1]), k(b.center[2]));
    const F half_b = dot(oc, d);
    const Vec3<F> miss = oc - d * half_b;  // from the centre to the ray's closest point
    const F disc = k(b.radius * b.radius) - dot(miss, miss);
    const M hit = disc >= k(0);
    const F root = sqrt(max(disc, k(0)));
    *t0 = max(-half_b - root, k(0));
    *t1 = -half_b + root;
    *useful = hit & (*t1 > k(0));
  }

  // Narrows [t0, t1] to where the ray also crosses the root's box (in its leaf's frame; the ray's
  // parameter stays the world distance, since the frame's map is affine).
  HWY_INLINE void box_interval(const KernelRoot& root, const Vec3<F>& o, const Vec3<F>& d, F* t0, F* t1,
                               M* useful) const {
    const Affine<T>& a = scene.program[root.begin].xf<T>();
    const T* half = root.box_half<T>();
    const Vec3<F> q = o - Vec3<F>(F(a.t[0]), F(a.t[1]), F(a.t[2]));
    F enter = *t0, exit = *t1;
    for (int i = 0; i < 3; ++i) {
      const F from = F(a.m[3 * i]) * q.x + F(a.m[3 * i + 1]) * q.y + F(a.m[3 * i + 2]) * q.z;
      const F along_axis = F(a.m[3 * i]) * d.x + F(a.m[3 * i + 1]) * d.y + F(a.m[3 * i + 2]) * d.z;
      // Parallel to the slab: inside it for every t, or outside for every t.
      const M parallel = abs(along_axis) < k(1e-30);
      const F inv = k(1) / select(parallel, k(1), along_axis);
      const F ta = (-F(half[i]) - from) * inv, tb = (F(half[i]) - from) * inv;
      const M outside = parallel & (abs(from) > F(half[i]));
      enter = select(parallel, enter, max(enter, min(ta, tb)));
      exit = select(parallel, exit, min(exit, max(ta, tb)));
      exit = select(outside, k(-1e30), exit);
    }
    *t0 = enter;
    *t1 = exit;
    *useful = *useful & (enter <= exit) & (exit > k(0));
  }

  // [t_enter, t_exit] of the ray against the union of the scene's bounds; empty where missed.
  HWY_INLINE void interval(const Vec3<F>& o, const Vec3<F>& d, F* t_enter, F* t_exit) const {
    F enter = k(1e30), exit = k(-1e30);
    for (const BoundSphere& b : scene.bounds) {
      F t0, t1;
      M useful;
      sphere_interval(b, o, d, &t0, &t1, &useful);
      enter = select(useful, min(enter, t0), enter);
      exit = select(useful, max(exit, t1), exit);
    }
    *t_enter = enter;
    *t_exit = min(exit, k(scene.settings.max_distance));
  }

  // ---- Proxies (KernelProxies::kBounds, kCells) ----
  // A root that some lane of a packet's rays meets, with each lane's interval on it (empty, enter > exit,
  // where the lane misses it). A packet's candidates are a slice of `candidates`, in root order.
  struct Candidate {
    uint32_t root;
    T enter[kLanes], exit[kLanes];
  };
  std::vector<Candidate> candidates;

  // Appends the candidates of the rays (o, d) in the lanes of `active`; [t_enter, t_exit]: from the first
  // entry to the last exit of each lane, as interval() gives for the union. With a BVH only the roots it
  // returns are tested, in root order as without it: its boxes are grown past every error of this test
  // (proxy_bvh.cpp), so it returns every root the test would find, and the result is the same.
  HWY_INLINE void gather(const Vec3<F>& o, const Vec3<F>& d, M active, F* t_enter, F* t_exit) {
    F enter = k(1e30), exit = k(-1e30);
    const auto consider = [&](size_t j) HWY_ATTR {
      const KernelRoot& root = scene.roots[j];
      F t0, t1;
      M useful;
      proxy_interval(root.proxy, o, d, &t0, &t1, &useful);
      if (root.box) box_interval(root, o, d, &t0, &t1, &useful);
      useful = useful & active;
      if (!any(useful)) return;
      // A shell of one cell is its root's cube, which holds the box and sphere: their interval is the cells'.
      if (root.cells && root.cells->count != 1) {
        cell_candidates(static_cast<uint32_t>(j), root, o, d, useful, t0, t1, &enter, &exit);
        return;
      }
      Candidate& c = candidates.emplace_back();
      c.root = static_cast<uint32_t>(j);
      LaneTraits<F>::store(select(useful, t0, k(1e30)), c.enter);
      LaneTraits<F>::store(select(useful, t1, k(-1e30)), c.exit);
      enter = select(useful, min(enter, t0), enter);
      exit = select(useful, max(exit, t1), exit);
    };
    if (scene.bvh) {
      query_bvh(o, d, active);
      for (const uint32_t j : met) consider(j);
    } else {
      for (size_t j = 0; j < scene.roots.size(); ++j) consider(j);
    }
    *t_enter = enter;
    *t_exit = min(exit, k(scene.settings.max_distance));
  }

  // The lanes' rays as rows v[0..5] (origin x y z, direction x y z), for work done lane by lane.
  static HWY_INLINE void store_rays(const Vec3<F>& o, const Vec3<F>& d, T (*v)[kLanes]) {
    LaneTraits<F>::store(o.x, v[0]);
    LaneTraits<F>::store(o.y, v[1]);
    LaneTraits<F>::store(o.z, v[2]);
    LaneTraits<F>::store(d.x, v[3]);
    LaneTraits<F>::store(d.y, v[4]);
    LaneTraits<F>::store(d.z, v[5]);
  }

  // ---- Cells (KernelProxies::kCells) ----
  // A root with cells gets one candidate per interval of the lane with the most: the k-th holds each
  // lane's k-th run of cells along its ray (empty for a lane with fewer), clipped to [t0, t1], the sphere
  // and box interval. Each lane's runs come from the cells Embree finds its ray crosses (a superset:
  // cells.cpp grows its boxes), each tested exactly here in the frame's precision, sorted and merged where
  // they touch. Lane by lane in scalar arithmetic, so every SIMD path computes the same intervals.
  struct Span {
    T enter, exit;
  };
  // Past this many runs a lane's last one reaches to its last exit, which only keeps more of the ray.
  static constexpr size_t kMaxSpans = 16;
  std::vector<uint32_t> cell_hits;
  std::vector<Span> spans, lane_spans;
  HWY_NOINLINE void cell_candidates(uint32_t j, const KernelRoot& root, const Vec3<F>& o, const Vec3<F>& d,
                                    M useful, F t0, F t1, F* enter, F* exit) {
    T v[9][kLanes];
    store_rays(o, d, v);
    LaneTraits<F>::store(t0, v[6]);
    LaneTraits<F>::store(t1, v[7]);
    LaneTraits<F>::store(ones_where<F>(useful), v[8]);
    const Affine<T>& a = scene.program[root.begin].xf<T>();
    const CellShell& shell = *root.cells;
    const T* boxes = shell.boxes<T>();
    const float t_max = std::nextafter(static_cast<float>(scene.settings.max_distance), 1e38f);
    if (lane_spans.size() < kLanes * kMaxSpans) lane_spans.resize(kLanes * kMaxSpans);
    size_t count[kLanes];
    size_t most = 0;
    for (size_t i = 0; i < kLanes; ++i) {
      count[i] = 0;
      if (!(v[8][i] > T(0)) || !shell.bvh) continue;
      // The ray in the leaf's frame; its parameter stays the world distance (the direction is not unit).
      const T rel[3] = {v[0][i] - a.t[0], v[1][i] - a.t[1], v[2][i] - a.t[2]};
      T q[3], w[3];
      for (int r = 0; r < 3; ++r) {
        q[r] = a.m[3 * r] * rel[0] + a.m[3 * r + 1] * rel[1] + a.m[3 * r + 2] * rel[2];
        w[r] = a.m[3 * r] * v[3][i] + a.m[3 * r + 1] * v[4][i] + a.m[3 * r + 2] * v[5][i];
      }
      const float qf[3] = {static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2])};
      const float wf[3] = {static_cast<float>(w[0]), static_cast<float>(w[1]), static_cast<float>(w[2])};
      cell_hits.clear();
      shell.bvh->query(qf, wf, t_max, &cell_hits);
      spans.clear();
      for (const uint32_t id : cell_hits) {
        const T* b = boxes + 6 * size_t{id};
        T e = v[6][i], x = v[7][i];
        for (int r = 0; r < 3 && e <= x; ++r) {
          if (std::abs(w[r]) < T(1e-30)) {  // parallel to the slab: inside it for every t, or never
            if (q[r] < b[r] || q[r] > b[3 + r]) x = T(-1);
            continue;
          }
          const T inv = T(1) / w[r];
          const T ta = (b[r] - q[r]) * inv, tb = (b[3 + r] - q[r]) * inv;
          e = std::max(e, std::min(ta, tb));
          x = std::min(x, std::max(ta, tb));
        }
        if (e <= x) spans.push_back({e, x});
      }
      std::sort(spans.begin(), spans.end(), [](const Span& p, const Span& q2) {
        return p.enter < q2.enter || (p.enter == q2.enter && p.exit < q2.exit);
      });
      Span* out = &lane_spans[i * kMaxSpans];
      size_t n = 0;
      for (const Span& sp : spans) {
        // Touching cells' faces meet within rounding: a relative 1e-5 joins them.
        if (n > 0 && (sp.enter <= out[n - 1].exit + std::abs(out[n - 1].exit) * T(1e-5) || n == kMaxSpans))
          out[n - 1].exit = std::max(out[n - 1].exit, sp.exit);
        else
          out[n++] = sp;
      }
      count[i] = n;
      most = std::max(most, n);
    }
    T first[kLanes], last[kLanes];
    for (size_t i = 0; i < kLanes; ++i) {
      first[i] = count[i] ? lane_spans[i * kMaxSpans].enter : T(1e30);
      last[i] = count[i] ? lane_spans[i * kMaxSpans + count[i] - 1].exit : T(-1e30);
    }
    for (size_t kk = 0; kk < most; ++kk) {
      Candidate& c = candidates.emplace_back();
      c.root = j;
      for (size_t i = 0; i < kLanes; ++i) {
        c.enter[i] = kk < count[i] ? lane_spans[i * kMaxSpans + kk].enter : T(1e30);
        c.exit[i] = kk < count[i] ? lane_spans[i * kMaxSpans + kk].exit : T(-1e30);
      }
    }
    const M met_some = LaneTraits<F>::load(first) <= LaneTraits<F>::load(last);
    *enter = select(met_some, min(*enter, LaneTraits<F>::load(first)), *enter);
    *exit = select(met_some, max(*exit, LaneTraits<F>::load(last)), *exit);
  }

  // The roots whose boxes the BVH says some lane's ray crosses, sorted and unique, in `met`.
  std::vector<uint32_t> met;
  HWY_NOINLINE void query_bvh(const Vec3<F>& o, const Vec3<F>& d, M active) {
    T v[7][kLanes];
    store_rays(o, d, v);
    LaneTraits<F>::store(ones_where<F>(active), v[6]);
    met.clear();
    const float t_max = std::nextafter(static_cast<float>(scene.settings.max_distance), 1e38f);
    for (size_t i = 0; i < kLanes; ++i) {
      if (!(v[6][i] > T(0))) continue;
      const float origin[3] = {static_cast<float>(v[0][i]), static_cast<float>(v[1][i]),
                               static_cast<float>(v[2][i])};
      const float dir[3] = {static_cast<float>(v[3][i]), static_cast<float>(v[4][i]),
                            static_cast<float>(v[5][i])};
      scene.bvh->query(origin, dir, t_max, &met);
    }
    std::sort(met.begin(), met.end());
    met.erase(std::unique(met.begin(), met.end()), met.end());
  }

  // Folds root j's value into `acc` in the lanes of `in` (a union: the nearer wins, the earlier on a tie).
  HWY_INLINE void fold_root(DeSample<F>& acc, F& iterations, size_t j, const Vec3<F>& p, M in) {
    DeSample<F> s = root_de(scene, scene.roots[j], p);
    counters.object_evaluations += count_true(in);
    s.d = select(in, s.d, k(std::numeric_limits<double>::infinity()));
    iterations = iterations + select(in, s.iterations, k(0));
    acc = csg_union(acc, s);
  }

  // The scene DE at shading points (normals, refinement, AO, soft shadows): the union of the roots whose
  // proxy holds the point, then of those whose proxy is nearer than that value. A root left out has its
  // surface farther than the value returned, so this is a lower bound of the distance as the scene DE
  // is; where a left-out root's own DE underestimates below it, the two differ. Compared as squared
  // distances, kept from the first pass for the second: a root costs a few operations, which in a scene
  // of many roots is what the call costs.
  std::vector<T> squared_distance;  // de_near's scratch: per root, kLanes lanes
  HWY_INLINE DeSample<F> de_near(const Vec3<F>& p, M active) {
    DeSample<F> acc = nothing<F>();
    F iterations = k(0);
    const size_t n = scene.roots.size();
    if (squared_distance.size() < n * kLanes) squared_distance.resize(n * kLanes);
    for (size_t j = 0; j < n; ++j) {
      const BoundSphere& b = scene.roots[j].proxy;
      const Vec3<F> to = p - Vec3<F>(k(b.center[0]), k(b.center[1]), k(b.center[2]));
      const F d2 = dot(to, to);
      LaneTraits<F>::store(d2, &squared_distance[j * kLanes]);
      const M in = active & (d2 <= k(b.radius * b.radius));
      if (any(in)) fold_root(acc, iterations, j, p, in);
    }
    for (size_t j = 0; j < n; ++j) {
      const BoundSphere& b = scene.roots[j].proxy;
      const F d2 = LaneTraits<F>::load(&squared_distance[j * kLanes]);
      const F reach = k(b.radius) + acc.d;  // inside this, the root may be nearer than acc
      const M near = active & (d2 > k(b.radius * b.radius)) & (d2 < reach * reach) & (reach > k(0));
      if (any(near)) fold_root(acc, iterations, j, p, near);
    }
    acc.iterations = iterations;
    counters.de_evaluations += count_true(active);
    counters.lane_slots += kLanes;
    last_iterations = select(active, iterations, k(0));
    iterations_pending = iterations_pending + last_iterations;
    return acc;
  }

  struct March {
    F t;
    M hit;
    F steps;
    F iterations;
    DeSample<F> last;
    F t_before;  // where the step that reached t started: outside the epsilon surface
  };

  // One packet's sphere trace in progress (see march). Stepping several of them in turn keeps independent
  // DE calls in flight: a step cannot start before the previous DE's value is known, and one call's
  // dependency chain leaves most of the machine idle.
  struct Marcher {
    Vec3<F> o, d;
    F t_exit, fixed_eps;
    March r;
    M done;
    F omega, prev_radius, step;
    size_t first_candidate = 0, end_candidate = 0;  // with proxies: this packet's slice of `candidates`
    size_t live_candidate = 0;                      // with gaps: the first some live lane has not passed

    // Declared (not compiler-generated) so that the Vec3 constructors run inside this target's attributes.
    HWY_INLINE Marcher() : Marcher(Vec3<F>(), Vec3<F>(), k(0), k(0), k(0) > k(0), k(0), 1) {}
    HWY_INLINE Marcher(const Vec3<F>& o_, const Vec3<F>& d_, F t_enter, F t_exit_, M active, F fixed,
                       double relaxation)
        : o(o_),
          d(d_),
          t_exit(t_exit_),
          fixed_eps(fixed),
          r{t_enter, k(0) > k(0), k(0), k(0), {}, t_enter},  // hit starts all-false
          done(!active | (t_enter >= t_exit_)),
          omega(k(relaxation)),
          prev_radius(k(0)),
          step(k(0)) {}
  };

  // A lane of a single root with cells that is between the root's intervals moves to the next entry, or
  // is done if none is left. Candidates that every live lane has passed are not looked at again: a lane's
  // intervals come in order, and t only grows.
  HWY_INLINE void jump_gaps(Marcher& m) {
    March& r = m.r;
    const Candidate* c = candidates.data() + m.live_candidate;
    const Candidate* const end = candidates.data() + m.end_candidate;
    while (c != end && all(m.done | (LaneTraits<F>::load(c->exit) < r.t))) {
      ++c;
      ++m.live_candidate;
    }
    jump_gap(m, c, end);
  }

  // A lane of m that no interval of [c, end) holds moves to the next entry, or is done if none is left.
  HWY_INLINE void jump_gap(Marcher& m, const Candidate* c, const Candidate* const end) {
    March& r = m.r;
    F next = k(1e30);
    M inside = k(0) > k(0);
    for (; c != end; ++c) {
      const F e = LaneTraits<F>::load(c->enter), x = LaneTraits<F>::load(c->exit);
      inside = inside | ((e <= r.t) & (r.t <= x));
      next = select(e > r.t, min(next, e), next);
    }
    const M gap = !m.done & !inside;
    r.t = select(gap, next, r.t);
    m.done = m.done | (gap & (r.t > m.t_exit));
  }

  // One step of every lane of m that is still marching.
  HWY_INLINE void march_step(Marcher& m) {
    if (per_root) {
      march_step_proxied(m);
      return;
    }
    if (gaps) {
      jump_gaps(m);
      if (all(m.done)) {
        last_iterations = k(0);
        return;
      }
    }
    march_step_whole(m);
  }

  // With proxies: a lane between intervals first moves to the next entry (or is done if none is left);
  // then the roots whose interval holds t are evaluated, and the step goes no farther than the next entry,
  // so that no root's surface is passed before its value counts. Over-relaxation is not used here
  // (build_kernel_scene turns proxies off for it).
  HWY_INLINE void march_step_proxied(Marcher& m) {
    March& r = m.r;
    const Candidate* const first = candidates.data() + m.first_candidate;
    const Candidate* const end = candidates.data() + m.end_candidate;
    jump_gap(m, first, end);
    const M live = !m.done;
    if (!any(live)) {
      last_iterations = k(0);
      return;
    }

    const Vec3<F> p = along(m.o, m.d, r.t);
    DeSample<F> acc = nothing<F>();
    F iterations = k(0);
    F next = k(1e30);
    // A root with cells has several candidates in a row: it is evaluated once, in the lanes of any of them.
    uint32_t root_now = UINT32_MAX;
    M in_root = k(0) > k(0);
    for (const Candidate* c = first; c != end; ++c) {
      const F e = LaneTraits<F>::load(c->enter), x = LaneTraits<F>::load(c->exit);
      const M in = live & (e <= r.t) & (r.t <= x);
      next = select(e > r.t, min(next, e), next);
      if (c->root != root_now) {
        if (any(in_root)) fold_root(acc, iterations, root_now, p, in_root);
        root_now = c->root;
        in_root = in;
      } else {
        in_root = in_root | in;
      }
    }
    if (any(in_root)) fold_root(acc, iterations, root_now, p, in_root);
    acc.iterations = iterations;
    counters.de_evaluations += count_true(live);
    counters.lane_slots += kLanes;
    last_iterations = iterations;
    iterations_pending = iterations_pending + iterations;
    r.steps = r.steps + ones_where<F>(live);
    r.iterations = r.iterations + iterations;
    const F eps = select(m.fixed_eps > k(0), m.fixed_eps, epsilon(r.t));
    const M now_hit = live & (acc.d < eps);
    r.hit = r.hit | now_hit;
    r.last = select(now_hit, acc, r.last);
    m.done = m.done | now_hit;
    r.t_before = select(m.done, r.t_before, r.t);
    r.t = select(m.done, r.t, min(r.t + (scene.settings.relaxation < 1 ? acc.d * m.omega : acc.d), next));
    m.done = m.done | (r.t > m.t_exit);
  }

  // One DE step of the whole scene, for every lane of m that is still marching.
  HWY_INLINE void march_step_whole(Marcher& m) {
    March& r = m.r;
    const M live = !m.done;
    const DeSample<F> s = de_inline(along(m.o, m.d, r.t), live);
    r.steps = r.steps + ones_where<F>(live);
    r.iterations = r.iterations + last_iterations;
    const F eps = select(m.fixed_eps > k(0), m.fixed_eps, epsilon(r.t));
    if (scene.settings.relaxation > 1) {
      const F radius = abs(s.d);
      const M fail = live & (m.omega > k(1)) & (radius + m.prev_radius < m.step);
      // On failure go back to where the last step started and continue unrelaxed.
      m.step = select(fail, m.step - m.omega * m.step, s.d * m.omega);
      m.omega = select(fail, k(1), m.omega);
      m.prev_radius = select(fail, m.prev_radius, radius);
      const M now_hit = live & !fail & (s.d < eps);
      r.hit = r.hit | now_hit;
      r.last = select(now_hit, s, r.last);
      m.done = m.done | now_hit;
      r.t_before = select(m.done | fail, r.t_before, r.t);
      r.t = select(m.done, r.t, r.t + m.step);
      m.done = m.done | (!fail & (r.t > m.t_exit));
    } else {
      const M now_hit = live & (s.d < eps);
      r.hit = r.hit | now_hit;
      r.last = select(now_hit, s, r.last);
      m.done = m.done | now_hit;
      r.t_before = select(m.done, r.t_before, r.t);
      // Under-relaxation (Mandelbulber2's DE factor below 1) for estimates that overestimate.
      r.t = select(m.done, r.t, r.t + (scene.settings.relaxation < 1 ? s.d * m.omega : s.d));
      m.done = m.done | (r.t > m.t_exit);
    }
  }

  // Sphere tracing from t_enter while t < t_exit, at most max_steps DE steps per lane. Over-relaxed
  // (Keinert et al. 2014) when relaxation > 1: a step of omega*d is taken and, if the unbounding spheres of
  // two steps do not overlap, taken back and replaced by a plain step. fixed_eps > 0 uses that epsilon
  // everywhere (shadow rays).
  // With proxies, the rays meet only the roots' proxies inside [t_enter, t_exit].
  HWY_NOINLINE March march(const Vec3<F>& o, const Vec3<F>& d, F t_enter, F t_exit, M active, int max_steps,
                           F fixed_eps) {
    const size_t mark = candidates.size();
    if (scene.proxies != KernelProxies::kOff) {
      F first_entry, last_exit;
      gather(o, d, active, &first_entry, &last_exit);
      t_enter = max(t_enter, first_entry);
      t_exit = min(t_exit, last_exit);
    }
    Marcher m(o, d, t_enter, t_exit, active, fixed_eps, scene.settings.relaxation);
    m.first_candidate = m.live_candidate = mark;
    m.end_candidate = candidates.size();
    for (int i = 0; i < max_steps && !all(m.done); ++i) march_step(m);
    candidates.resize(mark);
    return m.r;
  }
  // march() for n packets at once, stepped in turn; each gets exactly what march() alone would give.
  HWY_NOINLINE void march_together(Marcher* m, int n, int max_steps) {
    MarchRecord* const record = scene.settings.record_primary_march;
    for (int i = 0; i < max_steps; ++i) {
      bool stepped = false;
      for (int j = 0; j < n; ++j) {
        if (all(m[j].done)) continue;
        const bool recorded = record && record->wants_step();
        if (recorded) record_points(m[j], *record);
        march_step(m[j]);
        if (recorded) record->end_step(lane_sum(last_iterations));
        stepped = true;
      }
      if (!stepped) break;
    }
  }

  // Appends the point of every lane of m that is about to take a DE step (the benchmark's replay).
  HWY_NOINLINE void record_points(const Marcher& m, MarchRecord& out) const {
    const Vec3<F> p = along(m.o, m.d, m.r.t);
    T x[kLanes], y[kLanes], z[kLanes], live[kLanes];
    LaneTraits<F>::store(p.x, x);
    LaneTraits<F>::store(p.y, y);
    LaneTraits<F>::store(p.z, z);
    LaneTraits<F>::store(ones_where<F>(!m.done), live);
    for (size_t i = 0; i < kLanes; ++i)
      if (live[i] > T(0)) {
        // Explicit: the record is double for both precisions, and the kernel is built to refuse silent
        // promotions (Clang's -Wdouble-promotion counts this argument conversion; GCC's does not).
        out.x.push_back(static_cast<double>(x[i]));
        out.y.push_back(static_cast<double>(y[i]));
        out.z.push_back(static_cast<double>(z[i]));
      }
  }

  // The primary march of the packet of rays from `first` (at most kLanes; missing lanes repeat the last ray
  // and are inactive), not yet stepped: its rays and their interval against the scene's bounds.
  HWY_INLINE Marcher load_packet(const RayBatch<T>& rays, size_t first) {
    T buf[6][kLanes];
    T active_f[kLanes];
    for (size_t i = 0; i < kLanes; ++i) {
      const size_t j = first + i < rays.count ? first + i : rays.count - 1;
      buf[0][i] = rays.ox[j];
      buf[1][i] = rays.oy[j];
      buf[2][i] = rays.oz[j];
      buf[3][i] = rays.dx[j];
      buf[4][i] = rays.dy[j];
      buf[5][i] = rays.dz[j];
      active_f[i] = first + i < rays.count ? T(1) : T(0);
    }
    const Vec3<F> o(LaneTraits<F>::load(buf[0]), LaneTraits<F>::load(buf[1]), LaneTraits<F>::load(buf[2]));
    const Vec3<F> d(LaneTraits<F>::load(buf[3]), LaneTraits<F>::load(buf[4]), LaneTraits<F>::load(buf[5]));
    const M active = LaneTraits<F>::load(active_f) > k(0);
    F t_enter, t_exit;
    const size_t mark = candidates.size();
    if (scene.proxies == KernelProxies::kOff)
      interval(o, d, &t_enter, &t_exit);
    else
      gather(o, d, active, &t_enter, &t_exit);
    Marcher m(o, d, t_enter, t_exit, active, k(-1), scene.settings.relaxation);
    m.first_candidate = m.live_candidate = mark;
    m.end_candidate = candidates.size();
    return m;
  }

  // How many packets march together (see Marcher). On the AVX-512 machine, primary march of the still,
  // one thread: 1 packet 24.8 ms, 2 packets 21.8 ms, 4 packets 20.6 ms (AVX3x2).
  static constexpr int kInFlight = 4;

  // Primary rays of up to kInFlight packets from `first`: the marches together, then each packet's shading.
  HWY_NOINLINE void trace_packets(const RayBatch<T>& rays, size_t first, GBuffer<T>& g) {
    const KernelSettings& set = scene.settings;
    Marcher m[kInFlight];
    candidates.clear();
    int n = 0;
    for (; n < kInFlight && first + n * kLanes < rays.count; ++n)
      m[n] = load_packet(rays, first + n * kLanes);
    flush_iterations();
    const uint64_t iterations_before = counters.de_iterations;
    // Timed on its own when asked: the benchmark's "iterations/s while marching primary rays".
    const auto march_start =
        set.time_primary_march ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    march_together(m, n, set.max_steps);
    if (set.time_primary_march)
      counters.primary_march_ns += static_cast<uint64_t>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - march_start)
              .count());
    flush_iterations();
    counters.primary_de_iterations += counters.de_iterations - iterations_before;
    for (int i = 0; i < n; ++i) shade_packet(rays, first + i * kLanes, m[i], g);
  }

  // Everything after the primary march for the packet from `first`, and its G-buffer rows. The march comes
  // by reference: by value, GCC's IPA-SRA clone took it in vector registers and returned without
  // vzeroupper, and the scalar compose code after the kernel then ran 4x slower on the dirty upper state.
  HWY_NOINLINE void shade_packet(const RayBatch<T>& rays, size_t first, const Marcher& primary,
                                 GBuffer<T>& g) {
    March m = primary.r;
    const KernelSettings& set = scene.settings;
    const Vec3<F>& o = primary.o;
    const Vec3<F>& d = primary.d;
    const M hit = m.hit;

    // A step that a DE's overestimate carried deep inside (below -epsilon: a fold's or a non-conformal
    // map's estimate, where a lower bound would have stopped at the surface) is bisected back to the
    // epsilon surface between where it started, outside, and where it landed (Mandelbulber2's binary
    // search, which is what draws its surfaces): shading a point deep inside gives black pixels.
    M deep = hit & (m.last.d < -epsilon(m.t)) & (m.t_before < m.t);
    F outside = m.t_before;
    for (int i = 0; i < 40 && any(deep); ++i) {
      const F mid = (outside + m.t) * k(0.5);
      const DeSample<F> s = de(along(o, d, mid), deep);
      const M in = s.d < epsilon(mid);
      m.t = select(deep & in, mid, m.t);
      m.last = select(deep & in, s, m.last);
      outside = select(deep & !in, mid, outside);
      deep = deep & (m.t - outside > epsilon(outside));
    }

    // Refinement: a few steps onto the epsilon surface, so hits do not band at step boundaries. Never
    // behind the camera: from a camera inside a surface (DE < 0 at t = 0) the steps would walk backwards.
    for (int i = 0; i < set.refine_steps && any(hit); ++i) {
      const DeSample<F> s = de(along(o, d, m.t), hit);
      const F eps = epsilon(m.t);
      m.t = select(hit, max(max(m.t + (s.d - eps), m.t - eps), k(0)), m.t);
      m.last = select(hit, s, m.last);
    }

    Vec3<F> n(k(0), k(0), k(0));
    F ao = k(1);
    F vis[kMaxLights];
    for (auto& v : vis) v = k(1);
    F colour = m.last.trap;
    if (any(hit)) {
      const Vec3<F> p = along(o, d, m.t);
      const F eps_hit = epsilon(m.t);
      if (scene.colours_cut_faces) colour = cut_face_code(p, hit, m.last);
      // Normal = gradient of the DE by central differences, offset tied to epsilon (paper 3.3).
      const F h = eps_hit * k(set.normal_offset);
      const F gx = de(Vec3<F>(p.x + h, p.y, p.z), hit).d - de(Vec3<F>(p.x - h, p.y, p.z), hit).d;
      const F gy = de(Vec3<F>(p.x, p.y + h, p.z), hit).d - de(Vec3<F>(p.x, p.y - h, p.z), hit).d;
      const F gz = de(Vec3<F>(p.x, p.y, p.z + h), hit).d - de(Vec3<F>(p.x, p.y, p.z - h), hit).d;
      const F glen = sqrt(gx * gx + gy * gy + gz * gz);
      const M flat = glen == k(0);
      const F inv = k(1) / select(flat, k(1), glen);
      // A degenerate gradient (deep inside a flat region) falls back to facing the camera.
      n = select(flat, -d, Vec3<F>(gx * inv, gy * inv, gz * inv));
      // Facing: a normal pointing away from the viewer is a sampling artefact; flip it.
      n = select(dot(n, d) > k(0), -n, n);
      // Lanes that missed keep the defaults, as they do when traced alone.
      n = select(hit, n, Vec3<F>(k(0), k(0), k(0)));

      // Ambient occlusion from DE samples along the normal (paper figure 3). Each term is clamped to
      // [0, 1], so a DE that overestimates (the paper's white splotches) cannot brighten.
      if (set.ao_samples > 0) {
        F occlusion = k(0), weight_sum = k(0), w = k(1);
        const F reach = m.t * k(set.ao_per_t) + k(set.ao_world);
        for (int i = 1; i <= set.ao_samples; ++i) {
          const F hi = reach * k(static_cast<double>(i) / set.ao_samples) + eps_hit;
          const F di = de(along(p, n, hi), hit).d;
          occlusion = occlusion + w * clamp((hi - di) / hi, k(0), k(1));
          weight_sum = weight_sum + w;
          w = w * k(0.5);
        }
        ao = select(hit, clamp(k(1) - k(set.ao_strength) * occlusion / weight_sum, k(0), k(1)), k(1));
      }

      // Shadow rays: march from just above the surface toward each light.
      const Vec3<F> start = along(p, n, eps_hit * k(2));
      const F shadow_reach = m.t * k(set.shadow_per_t) + k(set.shadow_world);
      for (size_t li = 0; li < scene.lights.size() && li < static_cast<size_t>(kMaxLights); ++li) {
        const KernelLight& light = scene.lights[li];
        if (!light.shadows) continue;
        Vec3<F> to;
        F t_light;
        if (light.directional) {
          to = Vec3<F>(k(light.to_light[0]), k(light.to_light[1]), k(light.to_light[2]));
          t_light = k(1e30);
        } else {
          const Vec3<F> delta =
              Vec3<F>(k(light.position[0]), k(light.position[1]), k(light.position[2])) - start;
          t_light = length(delta);
          const F inv_len = k(1) / max(t_light, k(1e-30));
          to = delta * inv_len;
        }
        // With proxies, a hard shadow's march gathers its own intervals; a soft shadow's steps take the
        // proxies' first entry and last exit. A shadow ray keeps its hit's epsilon, while each proxy's
        // halo is sized for primary rays at its own distance: from a far hit, a ray that passes a near
        // root by less than that epsilon may count as a miss where proxies off count it as a hit.
        F s_enter, s_exit;
        if (scene.proxies != KernelProxies::kOff && light.softness > 0) {
          const size_t mark = candidates.size();
          gather(start, to, hit, &s_enter, &s_exit);
          candidates.resize(mark);
        } else {
          interval(start, to, &s_enter, &s_exit);
        }
        s_exit = min(min(s_exit, t_light), shadow_reach);
        F v;
        if (light.softness > 0) {
          v = soft_visibility(start, to, s_enter, s_exit, hit, light.softness, eps_hit);
        } else {
          const March sm = march(start, to, s_enter, s_exit, hit, set.shadow_steps, eps_hit);
          v = select(sm.hit, k(0), k(1));
        }
        vis[li] = select(hit, v, k(1));
      }
    }

    flush_iterations();
    // Store lanes that exist.
    T out[14][kLanes];
    LaneTraits<F>::store(ones_where<F>(hit), out[0]);
    LaneTraits<F>::store(m.t, out[1]);
    LaneTraits<F>::store(n.x, out[2]);
    LaneTraits<F>::store(n.y, out[3]);
    LaneTraits<F>::store(n.z, out[4]);
    LaneTraits<F>::store(colour, out[5]);
    LaneTraits<F>::store(m.last.object, out[6]);
    LaneTraits<F>::store(ao, out[7]);
    LaneTraits<F>::store(m.steps, out[8]);
    LaneTraits<F>::store(m.iterations, out[9]);
    const size_t n_out = rays.count - first < kLanes ? rays.count - first : kLanes;
    for (size_t i = 0; i < n_out; ++i) {
      const size_t j = first + i;
      g.hit[j] = out[0][i];
      g.t[j] = out[1][i];
      g.nx[j] = out[2][i];
      g.ny[j] = out[3][i];
      g.nz[j] = out[4][i];
      g.trap[j] = out[5][i];
      g.object[j] = out[6][i];
      g.ao[j] = out[7][i];
      g.steps[j] = out[8][i];
      g.iterations[j] = out[9][i];
    }
    for (size_t li = 0; li < scene.lights.size() && li < static_cast<size_t>(kMaxLights); ++li) {
      T v[kLanes];
      LaneTraits<F>::store(vis[li], v);
      for (size_t i = 0; i < n_out; ++i) g.visibility[li][first + i] = v[i];
    }
  }

  // Where a hit lies on a clipped fractal's cut face (its trap is kCutFaceTrap), the code
  // -(1 + period + rate) of the cycle the point is attracted to, which compose decodes into the
  // material's interior palette; other lanes keep their trap. One interior estimate per such hit.
  HWY_NOINLINE F cut_face_code(const Vec3<F>& p, M hit, const DeSample<F>& last) {
    F code = last.trap;
    const M cut = hit & (last.trap == k(kCutFaceTrap));
    if (!any(cut)) return code;
    for (const KernelNode& node : scene.program) {
      const auto* f = node.kind == KernelNode::kShape ? std::get_if<Fractal>(&node.shape) : nullptr;
      if (!f || !f->colour_cut) continue;
      const M mine = cut & (last.object == F(sizeof(T) == 4 ? static_cast<T>(node.object_f)
                                                            : static_cast<T>(node.object_d)));
      if (!any(mine)) continue;
      const InteriorSample<F> s = fractal_interior(*f, to_leaf(node, p));
      code = select(mine, k(-1) - s.period - min(s.rate, k(0.999)), code);
    }
    return code;
  }

  // Soft shadow: min over the shadow ray's steps of d / (softness * s), i.e. how close it passed to the
  // surface relative to how far it had gone; a hit (d < eps) makes it 0.
  HWY_NOINLINE F soft_visibility(const Vec3<F>& o, const Vec3<F>& d, F s_enter, F s_exit, M active,
                                 double softness, F eps) {
    F s = s_enter, res = k(1);
    M done = !active | (s >= s_exit);
    const F inv_soft = k(1.0 / softness);
    for (int i = 0; i < scene.settings.shadow_steps && !all(done); ++i) {
      const DeSample<F> e = de(along(o, d, s), !done);
      res = select(done, res, select(e.d < eps, k(0), min(res, e.d * inv_soft / max(s, eps))));
      s = select(done, s, s + max(e.d, eps));
      done = done | (s > s_exit) | (res < k(0.001));
    }
    return clamp(res, k(0), k(1));
  }

  void trace_batch(const RayBatch<T>& rays, GBuffer<T>& g) {
    for (size_t first = 0; first < rays.count; first += kInFlight * kLanes) trace_packets(rays, first, g);
  }
};

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // toggle guard
