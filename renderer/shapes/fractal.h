// A fractal object: one formula, or a hybrid that runs several formulas in turn (Mandelbulber2's formula
// slots), with an optional Julia constant. Every formula and hybrid goes through the orbit loop here,
// which adds c, tests the bailout, keeps the orbit trap and applies the distance estimate chosen by
// Mandelbulber2's rules, so that both draw the same surface:
//   - one formula: its own estimate (formula.h, Derivative), analytic, or the delta DE where it carries
//     no derivative;
//   - a hybrid: the delta DE if any formula carries no derivative, else analytic; the estimate's function
//     is the one most iterations carry (log or linear; ties go to linear), and IFS formulas count as linear.
// The delta DE takes |z| and its gradient by forward differences: four orbits instead of one.
// `check` prints which estimate an object uses and why (summary()).
#ifndef BULBFARM_SHAPES_FRACTAL_H_
#define BULBFARM_SHAPES_FRACTAL_H_

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/vec3d.h"
#include "renderer/shapes/formulas.h"

namespace bulbfarm {

class JsonReader;

// One slot of a hybrid: a formula with its parameters, run for `iterations` consecutive iterations each
// time the sequence comes round to it.
struct FormulaSlot {
  FormulaParams formula;
  int iterations = 1;
  int start = 0;       // the slot takes part from this iteration on
  int stop = 1 << 30;  // and up to this iteration, inclusive
};

// The estimate's function (chosen by Fractal::finish from the formulas); `delta` says how dr is found.
enum class FractalDe : uint8_t { kLog, kLinear, kIfs, kPseudoKleinian };

struct Fractal {
  std::vector<FormulaSlot> sequence;  // one slot unless hybrid
  bool hybrid = false;
  int repeat_from = 0;  // after the last slot, the sequence continues from this slot
  int iterations = 12;  // the orbit's length at most
  double bailout = 2;
  bool julia = false;
  Vec3d c{-0.2, 0.6, 0.2};      // the Julia constant
  std::optional<double> bound;  // "bound_radius": overrides the formulas' own bound
  // "interior": the solid is the set's complement, seen from inside the set (a cave). Its surface is the
  // wall where an interior point's attracting cycle weakens to `interior_wall` (fractal_orbit.h's
  // interior estimate); an orbit runs up to `interior_iterations` to find its cycle.
  bool interior = false;
  int interior_iterations = 256;
  double interior_wall = 0.7;
  // "clip": the object keeps the half space dot(normal, p) <= offset of its own frame; the face the plane
  // cuts through the set shows the inside. normal is a unit vector.
  struct Clip {
    Vec3d normal{0, 0, 1};
    double offset = 0;
  };
  std::optional<Clip> clip;
  // Set by build_kernel_scene where the object's material has an interior_palette: its cut faces (the
  // clip's, and those a difference cuts into it) are coloured by the period and attraction rate of the
  // cycle their points are attracted to.
  bool colour_cut = false;

  // Derived by finish():
  std::vector<uint8_t> order;  // the slot of every iteration, [0, iterations)
  FractalDe de = FractalDe::kLog;
  bool delta = false;           // dr from forward differences of |z| (no formula's derivative)
  double de_cylinder = 1;       // kPseudoKleinian: the estimate's cylinder radius
  bool stop_at_cycles = false;  // a pseudo-Kleinian formula: orbits end at fixed points and 2-cycles
  std::string de_reason;
  // A one-formula object with a dedicated loop (the polar bulb, the plain Mandelbox): the kernel calls it
  // inline, and its pixels are those it has always had.
  enum class Fast : uint8_t { kNone, kMandelbulb, kMandelbox };
  Fast fast = Fast::kNone;
  std::vector<uint8_t> adds_c;  // per slot: whether c is added after its iterations
  double interior_power = 0;    // the formula's interior_power() (formula.h); 0 if it has none
  double interior_reach = 0;    // the longest interior step: the bound's diameter

  // Builds the derived fields; the parser calls it, and so must code that edits a Fractal's fields.
  void finish();

  // The one formula of a one-formula object if it is an S (for proxies, find-zoom and tests).
  template <class S>
  const S* single() const {
    return !hybrid && sequence.size() == 1 ? std::get_if<S>(&sequence[0].formula) : nullptr;
  }
  template <class S>
  S* single() {
    return !hybrid && sequence.size() == 1 ? std::get_if<S>(&sequence[0].formula) : nullptr;
  }

  double bound_radius() const;
  double step_factor() const;  // the smallest of its formulas' (FormulaInfo::step_factor)
  std::optional<Vec3d> bound_box() const;
  // How fast detail shrinks per iteration (|scale| or the power), for find-zoom's iteration ramp.
  double growth() const;
  std::string summary() const;  // for `check`
};

// A trap of this value marks a point of a clipped object's cut face, for the tracer to colour (trace.h's
// cut_face_code replaces it by -(1 + period + rate)); every other trap is >= 0.
constexpr double kCutFaceTrap = -1;

// A one-formula object, the polar Mandelbulb by default (what tests and benchmarks build by hand).
Fractal make_fractal(FormulaParams formula, int iterations = -1, double bailout = -1);

// The JSON "type" names a fractal: a formula's name, "hybrid", or "julia" (the polar bulb in Julia mode).
bool is_fractal_type(const std::string& type);
std::vector<std::string> fractal_types();
// Parses the object at r (its "type" already read) into a Fractal; throws Error(kBadInput) naming the field.
Fractal parse_fractal(const std::string& type, JsonReader& r);
// The formulas that can be drawn from inside (interior_power()), for messages: "mandelbulb, ...".
std::string interior_formula_list();

// The formula library for people and tools: name, title, doc, Mandelbulber2 counterpart, derivative, and
// every parameter with its type, default, range and doc (`bulbfarm formulas --json`, the scene reference).
nlohmann::ordered_json formula_catalog();
// The JSON Schema of every fractal object, from the catalogue: {"fractal_types": {enum}, "fractal": {...}},
// the two $defs that timelines/schema/timeline.schema.json holds (scripts/update-schema.py writes them).
nlohmann::ordered_json fractal_schema();
const char* derivative_name(Derivative d);

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FRACTAL_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FRACTAL_KERNEL_
#undef BULBFARM_SHAPES_FRACTAL_KERNEL_
#else
#define BULBFARM_SHAPES_FRACTAL_KERNEL_
#endif
#include "renderer/lanes/types.h"
#include "renderer/shapes/formulas/mandelbox.h"
#include "renderer/shapes/formulas/mandelbulb.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

// The distance estimate of any fractal object: defined in fractal_orbit.h and compiled for every lane
// type in units of its own (renderer/render/per_target/fractal.cpp), beside the tracer's, so that a
// build's largest compilations run side by side; out of line, so one copy serves every call site.
template <class F>
HWY_NOINLINE DeSample<F> fractal_de(const Fractal& f, const Vec3<F>& p);

// An "interior" object's estimate at p, with what it found of p's orbit (fractal_orbit.h).
template <class F>
struct InteriorSample {
  DeSample<F> de;  // the distance as the scene sees it: > 0 inside the wall, <= 0 in the solid
  F period;        // the attracting cycle's period; 0 if none was found (escaped, or not settled)
  F rate;          // its attraction rate: |multiplier| of the period-fold map, in [0, 1) inside
};
template <class F>
HWY_NOINLINE InteriorSample<F> fractal_interior(const Fractal& f, const Vec3<F>& p);

// The dedicated bulb and box loops are inlined (the main job's march); everything else calls fractal_de.
template <class F>
HWY_INLINE DeSample<F> de_unclipped(const Fractal& f, const Vec3<F>& p) {
  const Vec3<F> c = f.julia ? lane<F>(f.c) : p;
  switch (f.fast) {
    case Fractal::Fast::kMandelbulb:
      return de_single(*std::get_if<Mandelbulb>(&f.sequence[0].formula), f.iterations, f.bailout, p, c);
    case Fractal::Fast::kMandelbox:
      return de_single(*std::get_if<Mandelbox>(&f.sequence[0].formula), f.iterations, f.bailout, p, c);
    default:
      return fractal_de(f, p);
  }
}

template <class F>
HWY_INLINE DeSample<F> de_shape(const Fractal& f, const Vec3<F>& p) {
  DeSample<F> s = de_unclipped(f, p);
  if (f.clip) {  // the intersection with the half space: the plane's side wins on the cut face
    const Fractal::Clip& c = *f.clip;
    const F plane =
        lane<F>(c.normal.x) * p.x + lane<F>(c.normal.y) * p.y + lane<F>(c.normal.z) * p.z - lane<F>(c.offset);
    if (f.colour_cut) s.trap = select(plane > s.d, lane<F>(kCutFaceTrap), s.trap);
    s.d = max(s.d, plane);
  }
  return s;
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
