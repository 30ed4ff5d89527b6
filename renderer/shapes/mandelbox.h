// The Mandelbox (Tom Lowe): per iteration a box fold, a sphere fold, then z = scale * z + c.
// Distance estimate |z| / |dr| where dr follows the folds' scaling.
#ifndef BULBFARM_SHAPES_MANDELBOX_H_
#define BULBFARM_SHAPES_MANDELBOX_H_

#include <cmath>
#include <optional>

#include "renderer/core/vec3d.h"
#include "renderer/scene/json_doc.h"

namespace bulbfarm {

struct Mandelbox {
  static constexpr const char* kType = "mandelbox";
  double scale = 2;
  double fold_limit = 1;
  double min_radius = 0.5;
  double fixed_radius = 1;
  int iterations = 12;
  double bailout = 100;

  static Mandelbox parse(JsonReader& r) {
    Mandelbox m;
    m.scale = r.number("scale", m.scale, -20, 20);
    if (std::fabs(m.scale) <= 1) throw r.error("scale", "the Mandelbox scale must satisfy |scale| > 1");
    m.fold_limit = r.positive("fold_limit", m.fold_limit);
    m.min_radius = r.positive("min_radius", m.min_radius);
    m.fixed_radius = r.positive("fixed_radius", m.fixed_radius);
    if (m.min_radius > m.fixed_radius) throw r.error("min_radius", "min_radius must not exceed fixed_radius");
    m.iterations = r.integer("iterations", m.iterations, 1, 1000);
    m.bailout = r.positive("bailout", m.bailout, 1);
    return m;
  }
  // The set fits in the cube of half-size 2(|s|+1)/(|s|-1) (times the fold limit): the box proxy; the
  // bound is the sphere around that cube. Only once |s|^iterations >= 1000: before, points outside the
  // cube have not escaped yet and the DE's epsilon surface reaches past it (seen by test_proxies' probes
  // of fuzzed Mandelboxes: 1-5 iterations, or scale 1.3 with 13-15).
  std::optional<Vec3d> bound_box() const {
    if (iterations * std::log10(std::fabs(scale)) < 3) return std::nullopt;
    const double s = std::fabs(scale);
    const double h = 2 * (s + 1) / (s - 1) * fold_limit;
    return Vec3d{h, h, h};
  }
  double bound_radius() const {  // as before the box proxy, to the last bit: the bound is where rays start
    const double s = std::fabs(scale);
    return std::sqrt(3.0) * 2 * (s + 1) / (s - 1) * fold_limit;
  }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_MANDELBOX_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_MANDELBOX_KERNEL_
#undef BULBFARM_SHAPES_MANDELBOX_KERNEL_
#else
#define BULBFARM_SHAPES_MANDELBOX_KERNEL_
#endif
#include "renderer/kernel/types.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE DeSample<F> de_shape(const Mandelbox& m, const Vec3<F>& p) {
  using T = Elem<F>;
  const F limit(static_cast<T>(m.fold_limit));
  const F two(T(2)), one(T(1));
  const F scale(static_cast<T>(m.scale));
  const F abs_scale(static_cast<T>(std::fabs(m.scale)));
  const F min_r2(static_cast<T>(m.min_radius * m.min_radius));
  const F fixed_r2(static_cast<T>(m.fixed_radius * m.fixed_radius));
  const F inner_factor(static_cast<T>((m.fixed_radius * m.fixed_radius) / (m.min_radius * m.min_radius)));
  const F bail2(static_cast<T>(m.bailout * m.bailout));
  Vec3<F> z = p;
  F dr = one;
  F r2 = dot(z, z);
  F trap = r2;
  F iterations(T(0));
  auto alive = r2 <= bail2;
  for (int i = 0; i < m.iterations && any(alive); ++i) {
    // Box fold: reflect each coordinate that passes the limit back inside.
    Vec3<F> zn(clamp(z.x, -limit, limit) * two - z.x, clamp(z.y, -limit, limit) * two - z.y,
               clamp(z.z, -limit, limit) * two - z.z);
    // Sphere fold: invert the shell between min and fixed radius, scale up the core linearly.
    const F fr2 = dot(zn, zn);
    const F f = select(fr2 < min_r2, inner_factor, select(fr2 < fixed_r2, fixed_r2 / fr2, one));
    zn = Vec3<F>(zn.x * f * scale + p.x, zn.y * f * scale + p.y, zn.z * f * scale + p.z);
    z = select(alive, zn, z);
    dr = select(alive, dr * f * abs_scale + one, dr);
    r2 = dot(z, z);
    trap = select(alive, min(trap, r2), trap);
    iterations = iterations + ones_where<F>(alive);
    alive = alive & (r2 <= bail2);
  }
  return {sqrt(r2) / dr, sqrt(trap), iterations, F(T(0))};
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
