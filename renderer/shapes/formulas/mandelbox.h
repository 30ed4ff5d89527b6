// The Mandelbox (Tom Lowe): per iteration a box fold, a sphere fold, then z = scale * z + c.
// Distance estimate |z| / |dr| where dr follows the folds' scaling. Mandelbulber2's "mandelbox" (id 8,
// MandelboxIteration in src/fractal_formulas.cpp) with its folding value, sphere-fold offset and main
// rotation; its per-axis fold rotations are not carried.
#ifndef BULBFARM_SHAPES_MANDELBOX_H_
#define BULBFARM_SHAPES_MANDELBOX_H_

#include <cmath>
#include <optional>

#include "base/json_doc.h"
#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct Mandelbox {
  static constexpr FormulaInfo kInfo{
      "mandelbox",
      "Mandelbox",
      "Tom Lowe's Mandelbox: a box fold, a sphere fold, then z -> scale z + c.",
      "mandelbox (id 8, MandelboxIteration in src/fractal_formulas.cpp)",
      8,
      Derivative::kLinear,
      true,
      12,
      100};
  double scale = 2;
  double fold_limit = 1;
  double folding_value = 0;  // 0: twice the fold limit, a reflection about the limit
  double min_radius = 0.5;
  double fixed_radius = 1;
  Vec3d offset{0, 0, 0};
  Vec3d rotation{0, 0, 0};
  Rotation3 rotation_matrix;  // from rotation, by prepare()

  static constexpr auto params() {
    using S = Mandelbox;
    return std::array{
        Param<S>{"scale", &S::scale, -20, 20, "the scale applied after the folds; |scale| > 1",
                 "mandelbox_scale"},
        Param<S>{"fold_limit", &S::fold_limit, 1e-12, 1e12,
                 "the box fold reflects each coordinate whose magnitude passes this limit",
                 "mandelbox_folding_limit"},
        Param<S>{"folding_value", &S::folding_value, 0, 1e12,
                 "a folded coordinate becomes sign(z) folding_value - z; 0 means twice fold_limit (a "
                 "reflection)",
                 "mandelbox_folding_value"},
        Param<S>{"min_radius", &S::min_radius, 1e-12, 1e12,
                 "inside this radius the sphere fold scales linearly", "mandelbox_folding_min_radius"},
        Param<S>{"fixed_radius", &S::fixed_radius, 1e-12, 1e12,
                 "between min_radius and this radius the sphere fold inverts",
                 "mandelbox_folding_fixed_radius"},
        Param<S>{"offset", &S::offset, -10, 10, "the centre of the sphere fold", "mandelbox_offset"},
        Param<S>{"rotation",
                 &S::rotation,
                 -360,
                 360,
                 "a rotation after the folds (degrees, about x then y then z)",
                 "mandelbox_rotation_main",
                 {},
                 true},
    };
  }
  void validate(const JsonReader& r) const {
    if (std::fabs(scale) <= 1) throw r.error("scale", "the Mandelbox scale must satisfy |scale| > 1");
    if (min_radius > fixed_radius) throw r.error("min_radius", "min_radius must not exceed fixed_radius");
  }
  void prepare() { rotation_matrix = Rotation3::xyz_degrees(rotation); }
  double fold_value() const { return folding_value == 0 ? 2 * fold_limit : folding_value; }
  // The plain box: a reflecting fold, no offset, no rotation (the dedicated loop below, and cells).
  bool plain() const { return folding_value == 0 && offset == Vec3d{} && rotation == Vec3d{}; }

  // The set fits in the cube of half-size 2(|s|+1)/(|s|-1) (times the fold limit): the box proxy; the
  // bound is the sphere around that cube. Only once |s|^iterations >= 1000: before, points outside the
  // cube have not escaped yet and the DE's epsilon surface reaches past it (seen by test_proxies' probes
  // of fuzzed Mandelboxes: 1-5 iterations, or scale 1.3 with 13-15).
  std::optional<Vec3d> bound_box(int iterations) const {
    if (!plain() || iterations * std::log10(std::fabs(scale)) < 3) return std::nullopt;
    const double s = std::fabs(scale);
    const double h = 2 * (s + 1) / (s - 1) * fold_limit;
    return Vec3d{h, h, h};
  }
  double bound_radius(const Vec3d*) const {  // as before the box proxy, to the last bit: rays start there
    const double s = std::fabs(scale);
    return std::sqrt(3.0) * 2 * (s + 1) / (s - 1) * std::fmax(fold_limit, 0.5 * fold_value()) +
           (plain() ? 0 : std::sqrt(offset.x * offset.x + offset.y * offset.y + offset.z * offset.z));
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
#include "renderer/lanes/types.h"
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE DeSample<F> de_single(const Mandelbox& m, int max_iterations, double bailout, const Vec3<F>& p,
                                 const Vec3<F>& c) {
  using T = Elem<F>;
  const F limit(static_cast<T>(m.fold_limit));
  const F two(T(2)), one(T(1));
  const F scale(static_cast<T>(m.scale));
  const F abs_scale(static_cast<T>(std::fabs(m.scale)));
  const F min_r2(static_cast<T>(m.min_radius * m.min_radius));
  const F fixed_r2(static_cast<T>(m.fixed_radius * m.fixed_radius));
  const F inner_factor(static_cast<T>((m.fixed_radius * m.fixed_radius) / (m.min_radius * m.min_radius)));
  const F bail2(static_cast<T>(bailout * bailout));
  Vec3<F> z = p;
  F dr = one;
  F r2 = dot(z, z);
  F trap = r2;
  F iterations(T(0));
  auto alive = r2 <= bail2;
  for (int i = 0; i < max_iterations && any(alive); ++i) {
    // Box fold: reflect each coordinate that passes the limit back inside.
    Vec3<F> zn(clamp(z.x, -limit, limit) * two - z.x, clamp(z.y, -limit, limit) * two - z.y,
               clamp(z.z, -limit, limit) * two - z.z);
    // Sphere fold: invert the shell between min and fixed radius, scale up the core linearly.
    const F fr2 = dot(zn, zn);
    const F f = select(fr2 < min_r2, inner_factor, select(fr2 < fixed_r2, fixed_r2 / fr2, one));
    zn = Vec3<F>(zn.x * f * scale + c.x, zn.y * f * scale + c.y, zn.z * f * scale + c.z);
    z = select(alive, zn, z);
    dr = select(alive, dr * f * abs_scale + one, dr);
    r2 = dot(z, z);
    trap = select(alive, min(trap, r2), trap);
    iterations = iterations + ones_where<F>(alive);
    alive = alive & (r2 <= bail2);
  }
  return {sqrt(r2) / dr, sqrt(trap), iterations, F(T(0))};
}

// One iteration in Mandelbulber2's order: the box fold to sign(z) folding_value - z, the sphere fold
// (decided by |z|^2 before the offset is applied, as there) about the offset, the rotation, the scale.
template <class F>
HWY_INLINE void iterate(const Mandelbox& m, Orbit<F>& o) {
  const F limit = lane<F>(m.fold_limit), value = lane<F>(m.fold_value());
  Vec3<F> z = o.z;
  z.x = select(abs(z.x) > limit, sign_of(z.x) * value - z.x, z.x);
  z.y = select(abs(z.y) > limit, sign_of(z.y) * value - z.y, z.y);
  z.z = select(abs(z.z) > limit, sign_of(z.z) * value - z.z, z.z);
  const F r2 = dot(z, z);
  const Vec3<F> offset = lane<F>(m.offset);
  const F min_r2 = lane<F>(m.min_radius * m.min_radius), fixed_r2 = lane<F>(m.fixed_radius * m.fixed_radius);
  const F f = select(r2 < min_r2, lane<F>(m.fixed_radius * m.fixed_radius / (m.min_radius * m.min_radius)),
                     select(r2 < fixed_r2, fixed_r2 / r2, lane<F>(1)));
  z = (z + offset) * f - offset;
  z = rotate(m.rotation_matrix, z);
  o.z = z * lane<F>(m.scale);
  o.dr = o.dr * f * lane<F>(std::fabs(m.scale)) + lane<F>(1);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
