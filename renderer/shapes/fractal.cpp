// Parsing, rules and the catalogue of the formula library: everything here reads the formulas' parameter
// tables (formula.h), so that no formula is named outside its own file and the registry's variant.
#include "renderer/shapes/fractal.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "base/format.h"
#include "base/json_doc.h"

namespace bulbfarm {
namespace {

const FormulaInfo& info_of(const FormulaParams& f);

constexpr auto kFormulaIndices = std::make_index_sequence<std::variant_size_v<FormulaParams>>{};

// Whether any parameter of S is a V member. Only those member types are visited: the other branches are
// never taken, and GCC's bounds analysis warns about them (a Vec3d read out of a struct of two doubles).
template <class S, class V>
constexpr bool has_param_of() {
  for (const auto& p : S::params())
    if (std::holds_alternative<V S::*>(p.member)) return true;
  return false;
}

// Calls f(member) if p is a V member of S.
template <class V, class S, class Fn>
void with_member(const Param<S>& p, Fn&& f) {
  if constexpr (has_param_of<S, V>())
    if (const auto* m = std::get_if<V S::*>(&p.member)) f(*m);
}

template <class S>
const char* choice_name(const Param<S>& p, int index) {
  return index >= 0 && index < static_cast<int>(p.choices.size()) && p.choices[index] ? p.choices[index]
                                                                                      : "?";
}

// Reads every parameter of S that the object at r names; absent ones keep S's defaults.
template <class S>
S parse_formula(JsonReader& r) {
  S s;
  for (const Param<S>& p : S::params()) {
    with_member<double>(p, [&](double S::*m) { s.*m = r.number(p.name, s.*m, p.min, p.max); });
    with_member<int>(p, [&](int S::*m) {
      if (p.choices[0]) {
        std::vector<std::string> names;
        for (const char* c : p.choices)
          if (c) names.emplace_back(c);
        const std::string got = r.choice(p.name, names[static_cast<size_t>(s.*m)], names);
        s.*m = static_cast<int>(std::find(names.begin(), names.end(), got) - names.begin());
      } else {
        s.*m = r.integer(p.name, s.*m, static_cast<int>(p.min), static_cast<int>(p.max));
      }
    });
    with_member<bool>(p, [&](bool S::*m) { s.*m = r.boolean(p.name, s.*m); });
    with_member<Vec3d>(p, [&](Vec3d S::*m) {
      const Vec3d v = r.vec3(p.name, s.*m);
      for (double c : {v.x, v.y, v.z})
        if (c < p.min || c > p.max)
          throw r.error(p.name, "every component of " + std::string(p.name) + " must lie in [" +
                                    significant(p.min) + ", " + significant(p.max) + "]");
      s.*m = v;
    });
  }
  if constexpr (requires(const S& f) { f.validate(r); }) s.validate(r);
  if constexpr (requires(S & f) { f.prepare(); }) s.prepare();
  return s;
}

// The formula named `name` with its parameters read from r; false if no formula has that name.
template <size_t... I>
bool parse_named(const std::string& name, JsonReader& r, FormulaParams* out, std::index_sequence<I...>) {
  auto one = [&]<size_t K>(std::integral_constant<size_t, K>) {
    using S = std::variant_alternative_t<K, FormulaParams>;
    if (name != S::kInfo.name) return false;
    out->template emplace<K>(parse_formula<S>(r));
    return true;
  };
  return (one(std::integral_constant<size_t, I>{}) || ...);
}

template <size_t... I>
std::vector<const FormulaInfo*> infos(std::index_sequence<I...>) {
  return {&std::variant_alternative_t<I, FormulaParams>::kInfo...};
}

const FormulaInfo& info_of(const FormulaParams& f) { return *infos(kFormulaIndices)[f.index()]; }

std::vector<std::string> formula_names() {
  std::vector<std::string> names;
  for (const FormulaInfo* i : infos(kFormulaIndices)) names.emplace_back(i->name);
  return names;
}

FormulaParams read_formula(const std::string& name, JsonReader& r, const char* field) {
  FormulaParams f;
  if (!parse_named(name, r, &f, kFormulaIndices))
    throw r.error(field, "unknown formula '" + name + "'",
                  suggestion_hint(name, formula_names(), "the formulas are"));
  return f;
}

// The object-level fields every fractal has.
void parse_common(JsonReader& r, Fractal& f, int default_iterations, double default_bailout) {
  f.iterations = r.integer("iterations", default_iterations, 1, 1000);
  f.bailout = r.positive("bailout", default_bailout, 1);
  f.julia = r.boolean("julia", f.julia);
  f.c = r.vec3("c", f.c);
  if (r.has("bound_radius")) f.bound = r.positive("bound_radius", 1);
  f.interior = r.boolean("interior", false);
  f.interior_iterations = r.integer("interior_iterations", f.interior_iterations, 16, 100000);
  f.interior_wall = r.number("interior_wall", f.interior_wall, 0.05, 0.99);
  if (auto clip = r.object("clip", "a clip plane")) {
    Fractal::Clip c;
    const Vec3d n = clip->vec3("normal", c.normal);
    if (!(length(n) > 1e-12))
      throw clip->error("normal", "the clip plane's normal must not be zero",
                        "give the direction the cut faces, e.g. [0, 0, 1]");
    c.normal = normalized(n);
    c.offset = clip->number("offset", c.offset);
    clip->finish();
    f.clip = c;
  }
}

// The formula's power map exponent if it can be drawn from inside, else 0.
double interior_power_of(const FormulaParams& formula) {
  return std::visit(
      [](const auto& s) -> double {
        if constexpr (requires { s.interior_power(); })
          return s.interior_power();
        else
          return 0;
      },
      formula);
}

template <size_t... I>
std::string interior_formula_names(std::index_sequence<I...>) {
  std::string names;
  auto one = [&]<size_t K>(std::integral_constant<size_t, K>) {
    if (interior_power_of(FormulaParams{std::in_place_index<K>}) > 0)
      names +=
          (names.empty() ? "" : ", ") + std::string(std::variant_alternative_t<K, FormulaParams>::kInfo.name);
  };
  (one(std::integral_constant<size_t, I>{}), ...);
  return names;
}

// "interior" needs one power-map formula in Mandelbrot form (the estimate is built on c's derivatives).
void check_interior(const Fractal& f, const JsonReader& r) {
  if (!f.interior) return;
  const std::string with = interior_formula_names(kFormulaIndices);
  if (f.hybrid)
    throw r.error("interior", "a hybrid has no interior estimate", "use one formula of these: " + with);
  if (interior_power_of(f.sequence[0].formula) <= 0)
    throw r.error("interior",
                  std::string(info_of(f.sequence[0].formula).name) +
                      " is not a power map z^n + c, which the interior estimate needs",
                  "the formulas that have an interior: " + with);
  if (f.julia)
    throw r.error("interior", "the interior estimate is for the Mandelbrot form, not a Julia set",
                  "leave julia (and c) out of an interior object");
}

template <class S>
Json param_json(const Param<S>& p) {
  static const S defaults{};  // (static: GCC warns of a maybe-uninitialized copy of an empty struct)
  Json j;
  j["name"] = p.name;
  with_member<double>(p, [&](double S::*m) {
    j["type"] = "number";
    j["default"] = defaults.*m;
    j["min"] = p.min;
    j["max"] = p.max;
  });
  with_member<int>(p, [&](int S::*m) {
    if (p.choices[0]) {
      j["type"] = "choice";
      j["default"] = choice_name(p, defaults.*m);
      Json names = Json::array();
      for (const char* c : p.choices)
        if (c) names.push_back(c);
      j["choices"] = names;
    } else {
      j["type"] = "integer";
      j["default"] = defaults.*m;
      j["min"] = p.min;
      j["max"] = p.max;
    }
  });
  with_member<bool>(p, [&](bool S::*m) {
    j["type"] = "boolean";
    j["default"] = defaults.*m;
  });
  with_member<Vec3d>(p, [&](Vec3d S::*m) {
    j["type"] = "vec3";
    const Vec3d v = defaults.*m;
    j["default"] = {v.x, v.y, v.z};
    j["min"] = p.min;
    j["max"] = p.max;
  });
  if (p.angle) j["unit"] = "degrees";
  j["doc"] = p.doc;
  if (*p.mb2_key) j["mandelbulber2_key"] = p.mb2_key;
  return j;
}

template <size_t... I>
Json catalog(std::index_sequence<I...>) {
  Json list = Json::array();
  auto one = [&]<size_t K>(std::integral_constant<size_t, K>) {
    using S = std::variant_alternative_t<K, FormulaParams>;
    const FormulaInfo& i = S::kInfo;
    Json f;
    f["name"] = i.name;
    f["title"] = i.title;
    f["doc"] = i.doc;
    f["derivative"] = derivative_name(i.derivative);
    f["julia"] = i.adds_c;
    f["interior"] = interior_power_of(FormulaParams{S{}}) > 0;
    f["iterations"] = i.iterations;
    f["bailout"] = i.bailout;
    f["bound_radius"] = make_fractal(S{}).bound_radius();  // with its defaults: where rays start
    if (*i.mandelbulber2) {
      f["mandelbulber2"] = i.mandelbulber2;
      f["mandelbulber2_id"] = i.mb2_id;
    }
    Json params = Json::array();
    for (const Param<S>& p : S::params()) params.push_back(param_json(p));
    f["parameters"] = params;
    list.push_back(f);
  };
  (one(std::integral_constant<size_t, I>{}), ...);
  return list;
}

template <class S>
std::string params_summary(const S& s) {
  std::string out;
  for (const Param<S>& p : S::params()) {
    std::string v;
    with_member<double>(p, [&](double S::*m) { v = significant(s.*m); });
    with_member<int>(p, [&](int S::*m) { v = p.choices[0] ? choice_name(p, s.*m) : std::to_string(s.*m); });
    with_member<bool>(p, [&](bool S::*m) { v = s.*m ? "true" : "false"; });
    with_member<Vec3d>(p, [&](Vec3d S::*m) {
      const Vec3d x = s.*m;
      v = "(" + significant(x.x) + ", " + significant(x.y) + ", " + significant(x.z) + ")";
    });
    out += (out.empty() ? "" : ", ") + std::string(p.name) + " " + v;
  }
  return out;
}

double formula_bound(const FormulaParams& f, const Vec3d* julia_c) {
  return std::visit(
      [&](const auto& s) -> double {
        if constexpr (requires { s.bound_radius(julia_c); })
          return s.bound_radius(julia_c);
        else
          return 3.0;
      },
      f);
}

}  // namespace

const char* derivative_name(Derivative d) {
  switch (d) {
    case Derivative::kLog:
      return "log";
    case Derivative::kLinear:
      return "linear";
    case Derivative::kIfs:
      return "ifs";
    case Derivative::kPseudoKleinian:
      return "pseudo_kleinian";
    case Derivative::kNone:
      return "none";
  }
  return "?";
}

void Fractal::finish() {
  if (sequence.empty()) return;
  // The iteration order (Mandelbulber2's CreateSequence): each slot runs `iterations` times in a row, a
  // slot outside its [start, stop] is passed over, and after the last slot the order wraps to repeat_from.
  order.assign(static_cast<size_t>(iterations), 0);
  if (hybrid) {
    const size_t k = sequence.size();
    auto next = [&](size_t s) { return s + 1 < k ? s + 1 : static_cast<size_t>(repeat_from); };
    size_t s = 0;
    int counter = 0;
    for (int i = 0; i < iterations; ++i) {
      ++counter;
      for (size_t tries = 0; tries < k && (i < sequence[s].start || i > sequence[s].stop); ++tries)
        s = next(s);
      order[static_cast<size_t>(i)] = static_cast<uint8_t>(s);
      if (counter >= sequence[s].iterations) {
        counter = 0;
        s = next(s);
      }
    }
  }
  adds_c.clear();
  for (const FormulaSlot& slot : sequence) adds_c.push_back(info_of(slot.formula).adds_c ? 1 : 0);

  // The estimate (see the header): one formula's own, or a hybrid's by Mandelbulber2's counts.
  auto function_of = [](Derivative d, bool alone) {
    switch (d) {
      case Derivative::kLinear:
        return FractalDe::kLinear;
      case Derivative::kIfs:
        return alone ? FractalDe::kIfs : FractalDe::kLinear;
      case Derivative::kPseudoKleinian:
        return FractalDe::kPseudoKleinian;
      default:
        return FractalDe::kLog;
    }
  };
  delta = false;
  stop_at_cycles = false;
  for (const FormulaSlot& slot : sequence) {
    const Derivative d = info_of(slot.formula).derivative;
    if (d == Derivative::kNone) delta = true;
    if (const auto* pk = std::get_if<PseudoKleinian>(&slot.formula)) {
      de_cylinder = pk->de_cylinder;
      stop_at_cycles = true;
    }
  }
  if (!hybrid) {
    const FormulaInfo& i = info_of(sequence[0].formula);
    de = function_of(i.derivative, true);
    de_reason = delta ? std::string(i.name) + " carries no derivative: delta DE"
                      : std::string(i.name) + "'s own analytic estimate";
  } else {
    int count[4] = {0, 0, 0, 0};  // by FractalDe, iterations per turn of the sequence
    for (const FormulaSlot& slot : sequence)
      count[static_cast<int>(function_of(info_of(slot.formula).derivative, false))] += slot.iterations;
    // The most iterations win; ties go to linear, then log, then pseudo-Kleinian (Mandelbulber2's order).
    const FractalDe order_of_ties[] = {FractalDe::kLinear, FractalDe::kLog, FractalDe::kPseudoKleinian};
    de = FractalDe::kLinear;
    for (FractalDe candidate : order_of_ties)
      if (count[static_cast<int>(candidate)] > count[static_cast<int>(de)]) de = candidate;
    de_reason = std::string(delta ? "a formula carries no derivative: delta DE" : "analytic") +
                ", with the " +
                (de == FractalDe::kLog      ? "log"
                 : de == FractalDe::kLinear ? "linear"
                                            : "pseudo-Kleinian") +
                " estimate that most iterations carry";
  }

  interior_power = hybrid ? 0 : interior_power_of(sequence[0].formula);
  interior_reach = 2 * bound_radius();
  fast = Fast::kNone;
  if (!hybrid && !interior) {
    if (std::holds_alternative<Mandelbulb>(sequence[0].formula)) fast = Fast::kMandelbulb;
    if (const auto* box = std::get_if<Mandelbox>(&sequence[0].formula); box && box->plain())
      fast = Fast::kMandelbox;
  }
}

double Fractal::step_factor() const {
  double f = 1;
  for (const FormulaSlot& slot : sequence) f = std::min(f, info_of(slot.formula).step_factor);
  // The interior estimate overestimates by up to 1.45x in the bulb's main component (p99 1.44,
  // tests/test_interior.cpp): its steps are 0.6 of it.
  if (interior) f = std::min(f, 0.6);
  return f;
}

double Fractal::bound_radius() const {
  if (bound) return *bound;
  const Vec3d* jc = julia ? &c : nullptr;
  double r = 0;
  for (const FormulaSlot& slot : sequence) r = std::max(r, formula_bound(slot.formula, jc));
  // A hybrid's set is no formula's: measured on fuzzed hybrids, twice the largest of its formulas' bounds
  // holds it (bound_radius overrides).
  return hybrid ? 2 * r : r;
}

std::optional<Vec3d> Fractal::bound_box() const {
  if (bound) return std::nullopt;
  if (const auto* box = single<Mandelbox>()) return box->bound_box(iterations);
  return std::nullopt;
}

double Fractal::growth() const {
  double g = 2;
  for (const FormulaSlot& slot : sequence)
    std::visit(
        [&](const auto& s) {
          if constexpr (requires { s.power; })
            g = std::max(g, std::fabs(s.power));
          else if constexpr (requires { s.scale; })
            g = std::max(g, std::fabs(s.scale));
        },
        slot.formula);
  return g;
}

std::string Fractal::summary() const {
  std::string out;
  for (size_t i = 0; i < sequence.size(); ++i) {
    const FormulaSlot& slot = sequence[i];
    const std::string params = std::visit([](const auto& s) { return params_summary(s); }, slot.formula);
    if (hybrid)
      out += (i ? "; " : "") + std::string(info_of(slot.formula).name) + " x" +
             std::to_string(slot.iterations) + (params.empty() ? "" : " (" + params + ")");
    else
      out += params;
  }
  out += (out.empty() ? "" : ", ") + std::string("iterations ") + std::to_string(iterations) + ", bailout " +
         significant(bailout);
  if (hybrid) out += ", repeat_from " + std::to_string(repeat_from);
  if (julia)
    out += ", julia c (" + significant(c.x) + ", " + significant(c.y) + ", " + significant(c.z) + ")";
  if (clip)
    out += ", clipped to dot((" + significant(clip->normal.x) + ", " + significant(clip->normal.y) + ", " +
           significant(clip->normal.z) + "), p) <= " + significant(clip->offset);
  if (interior)
    out += ", interior (wall at attraction " + significant(interior_wall) + ", cycles searched for " +
           std::to_string(interior_iterations) + " iterations)";
  out += "; DE: " + (interior ? std::string("the interior estimate from the attracting cycle") : de_reason);
  return out;
}

Fractal make_fractal(FormulaParams formula, int iterations, double bailout) {
  Fractal f;
  const FormulaInfo& i = info_of(formula);
  f.sequence.push_back({std::move(formula)});
  f.iterations = iterations > 0 ? iterations : i.iterations;
  f.bailout = bailout > 0 ? bailout : i.bailout;
  f.finish();
  return f;
}

bool is_fractal_type(const std::string& type) {
  if (type == "hybrid" || type == "julia") return true;
  const auto names = formula_names();
  return std::find(names.begin(), names.end(), type) != names.end();
}

std::vector<std::string> fractal_types() {
  std::vector<std::string> types = formula_names();
  types.emplace_back("julia");
  types.emplace_back("hybrid");
  return types;
}

Fractal parse_fractal(const std::string& type, JsonReader& r) {
  Fractal f;
  if (type != "hybrid") {
    // "julia" is the polar bulb in Julia mode (the name it had before the formula library).
    const std::string formula = type == "julia" ? "mandelbulb" : type;
    FormulaSlot slot{read_formula(formula, r, "type")};
    const FormulaInfo& i = info_of(slot.formula);
    if (type == "julia") f.julia = true;
    parse_common(r, f, i.iterations, i.bailout);
    if (type == "julia" && r.has("julia") && !f.julia)
      throw r.error("julia", "an object of type julia is in Julia mode",
                    "leave julia out, or use type mandelbulb");
    if (f.julia && !i.adds_c)
      throw r.error("julia", std::string(i.name) + " adds no c, so it has no Julia mode",
                    "leave julia out for this formula");
    f.sequence.push_back(std::move(slot));
    check_interior(f, r);
    f.finish();
    return f;
  }

  f.hybrid = true;
  const std::vector<std::string> slots = r.array("sequence");
  if (slots.empty())
    throw r.error("sequence", "a hybrid needs at least one formula in its sequence",
                  "add {\"formula\": \"mandelbox\", \"iterations\": 2} and the like");
  if (slots.size() > 64) throw r.error("sequence", "a hybrid takes at most 64 formulas");
  int iterations = 0;
  double bailout = 0;
  bool any_c = false;
  for (const std::string& pointer : slots) {
    JsonReader s(r.doc(), pointer, "a hybrid's formula");
    const std::string name = s.string("formula", "");
    if (name.empty())
      throw s.error("formula", "each entry of a hybrid's sequence names its formula",
                    suggestion_hint("", formula_names(), "the formulas are"));
    FormulaSlot slot{read_formula(name, s, "formula")};
    slot.iterations = s.integer("iterations", 1, 1, 65536);
    slot.start = s.integer("start", 0, 0, 100000);
    slot.stop = s.integer("stop", slot.stop, 0, 1 << 30);
    if (slot.stop < slot.start) throw s.error("stop", "stop must not be below start");
    s.finish();
    const FormulaInfo& i = info_of(slot.formula);
    iterations = std::max(iterations, i.iterations);
    bailout = std::max(bailout, i.bailout);  // Mandelbulber2: a hybrid's bailout is its formulas' largest
    any_c = any_c || i.adds_c;
    f.sequence.push_back(std::move(slot));
  }
  f.repeat_from = r.integer("repeat_from", 0, 0, 1 << 30);
  if (f.repeat_from >= static_cast<int>(f.sequence.size()))
    throw r.error("repeat_from",
                  "repeat_from is " + std::to_string(f.repeat_from) + " but the sequence has " +
                      std::to_string(f.sequence.size()) + " formulas",
                  "use an index from 0 to " + std::to_string(f.sequence.size() - 1));
  parse_common(r, f, iterations, bailout);
  if (f.julia && !any_c)
    throw r.error("julia", "no formula of this hybrid adds c, so it has no Julia mode", "leave julia out");
  check_interior(f, r);
  f.finish();
  return f;
}

nlohmann::ordered_json formula_catalog() { return catalog(kFormulaIndices); }

std::string interior_formula_list() { return interior_formula_names(kFormulaIndices); }

namespace {

Json number_schema(const Json& p, const char* type) {
  Json s = {{"type", type}};
  if (p.contains("min") && p["min"].get<double>() > -1e300) s["minimum"] = p["min"];
  if (p.contains("max") && p["max"].get<double>() < 1e300) s["maximum"] = p["max"];
  return s;
}

// One parameter of the catalogue as a JSON Schema.
Json param_schema(const Json& p) {
  const std::string type = p["type"];
  Json s;
  if (type == "choice")
    s = {{"enum", p["choices"]}};
  else if (type == "boolean")
    s = {{"type", "boolean"}};
  else if (type == "vec3")
    s = {{"type", "array"}, {"items", number_schema(p, "number")}, {"minItems", 3}, {"maxItems", 3}};
  else
    s = number_schema(p, type == "integer" ? "integer" : "number");
  s["description"] = p["doc"];
  return s;
}

Json formula_properties(const Json& formula) {
  Json props = Json::object();
  for (const Json& p : formula["parameters"]) props[p["name"].get<std::string>()] = param_schema(p);
  return props;
}

}  // namespace

nlohmann::ordered_json fractal_schema() {
  const Json catalog = formula_catalog();
  Json types = Json::array();
  Json names = Json::array();
  for (const Json& f : catalog) names.push_back(f["name"]);
  for (const std::string& t : fractal_types()) types.push_back(t);

  const Json vec3 = {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3}};
  const Json common = {{"iterations", {{"type", "integer"}, {"minimum", 1}, {"maximum", 1000}}},
                       {"bailout", {{"type", "number"}, {"exclusiveMinimum", 1}}},
                       {"bound_radius", {{"type", "number"}, {"exclusiveMinimum", 0}}},
                       {"julia", {{"type", "boolean"}}},
                       {"c", vec3},
                       {"interior", {{"type", "boolean"}}},
                       {"interior_iterations", {{"type", "integer"}, {"minimum", 16}, {"maximum", 100000}}},
                       {"interior_wall", {{"type", "number"}, {"minimum", 0.05}, {"maximum", 0.99}}},
                       {"clip",
                        {{"type", "object"},
                         {"properties", {{"normal", vec3}, {"offset", {{"type", "number"}}}}},
                         {"additionalProperties", false}}}};
  Json all_of = Json::array();
  all_of.push_back({{"properties", common}});
  // A one-formula object: its formula's parameters (and "julia" takes the polar bulb's).
  for (const Json& f : catalog) {
    Json when = {{"properties",
                  {{"type", f["name"] == "mandelbulb" ? Json{{"enum", {"mandelbulb", "julia"}}}
                                                      : Json{{"const", f["name"]}}}}}};
    all_of.push_back({{"if", when}, {"then", {{"properties", formula_properties(f)}}}});
  }
  // A hybrid: its sequence of slots, each a formula with its parameters.
  Json slot_all_of = Json::array();
  for (const Json& f : catalog)
    slot_all_of.push_back({{"if", {{"properties", {{"formula", {{"const", f["name"]}}}}}}},
                           {"then", {{"properties", formula_properties(f)}}}});
  const Json slot = {{"type", "object"},
                     {"required", {"formula"}},
                     {"properties",
                      {{"formula", {{"enum", names}}},
                       {"iterations", {{"type", "integer"}, {"minimum", 1}, {"maximum", 65536}}},
                       {"start", {{"type", "integer"}, {"minimum", 0}}},
                       {"stop", {{"type", "integer"}, {"minimum", 0}}}}},
                     {"allOf", slot_all_of},
                     {"unevaluatedProperties", false}};
  all_of.push_back({{"if", {{"properties", {{"type", {{"const", "hybrid"}}}}}}},
                    {"then",
                     {{"required", {"sequence"}},
                      {"properties",
                       {{"sequence", {{"type", "array"}, {"minItems", 1}, {"maxItems", 64}, {"items", slot}}},
                        {"repeat_from", {{"type", "integer"}, {"minimum", 0}}}}}}}});
  Json out;
  out["fractal_types"] = {{"enum", types}};
  out["fractal"] = {
      {"description", "generated from the formula library by scripts/update-schema.py; do not edit"},
      {"allOf", all_of}};
  return out;
}

}  // namespace bulbfarm
