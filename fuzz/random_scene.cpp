#include "fuzz/random_scene.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/json_doc.h"
#include "renderer/scene/limits.h"
#include "renderer/shapes/fractal.h"

namespace bulbfarm::fuzz {

namespace {
uint64_t mix64(uint64_t z) {  // splitmix64's finaliser
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
}  // namespace

// The seed is mixed first: splitmix64 from seed s and s + 1 would otherwise be one sequence shifted by one.
Choices::Choices(uint64_t seed) : seeded_(true), state_(mix64(seed ^ 0x5DEECE66Dull)) {}

uint32_t Choices::next32() {
  if (seeded_) return static_cast<uint32_t>(mix64(state_ += 0x9E3779B97F4A7C15ull) >> 32);  // splitmix64
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | (used_ < bytes_.size() ? bytes_[used_++] : 0);
  return v;
}

uint32_t Choices::below(uint32_t n) { return n <= 1 ? 0 : next32() % n; }
bool Choices::percent(uint32_t p) { return below(100) < p; }
double Choices::uniform(double lo, double hi) { return lo + (hi - lo) * (next32() / 4294967296.0); }
double Choices::log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }

namespace {

// Builds one timeline. Cost is tracked as DE iterations per march step (`de_cost`), so that the image size
// can be chosen last to keep the worst case of one render (every ray marching every step) bounded: the
// fuzzer must spend its time on many scenes, not on one slow one.
class Generator {
 public:
  explicit Generator(Choices& c) : c_(c) {}

  RandomTimeline make() {
    Json root = Json::object();
    root["version"] = 1;
    const int first = c_.percent(80) ? 0 : static_cast<int>(c_.below(kMaxFrameNumber - 40));
    const int last = first + static_cast<int>(c_.percent(50) ? 0 : 1 + c_.below(30));
    root["camera"] = camera();
    const int count = object_count();
    Json objects = Json::array();
    for (int i = 0; i < count; ++i) objects.push_back(object(0));
    root["objects"] = objects;
    if (c_.percent(75)) root["lights"] = lights();
    if (c_.percent(30)) root["background"] = {{"top", color(2)}, {"bottom", color(2)}};
    if (c_.percent(25)) root["fog"] = fog();
    root["render"] = render();
    if (last > first) add_animation(root, first, last);
    root["output"] = output(root["render"], first, last);
    RandomTimeline out;
    out.text = root.dump(c_.percent(50) ? 1 : -1);
    out.frame = first + static_cast<int>(c_.below(static_cast<uint32_t>(last - first + 1)));
    out.valid = breaks_.empty();
    out.breaks = breaks_;
    return out;
  }

 private:
  Json vec(double lo, double hi) {
    return Json::array({c_.uniform(lo, hi), c_.uniform(lo, hi), c_.uniform(lo, hi)});
  }
  Json color(double max) { return Json::array({c_.uniform(0, max), c_.uniform(0, max), c_.uniform(0, max)}); }
  // A positive value from a typical range, or now and then from anywhere in the legal (0, inf).
  double positive(double lo, double hi) {
    return c_.percent(8) ? c_.log_uniform(1e-6, 1e6) : c_.uniform(lo, hi);
  }

  Json camera() {
    Json cam = Json::object();
    // Mostly a view of the unit-scale objects; sometimes very close (double precision) or very far.
    const double distance = c_.percent(10) ? c_.log_uniform(1e-7, 1e4) : c_.uniform(1.5, 6);
    const double az = c_.uniform(0, 6.283), el = c_.uniform(-1.4, 1.4);
    const double tx = c_.uniform(-0.5, 0.5), ty = c_.uniform(-0.5, 0.5), tz = c_.uniform(-0.5, 0.5);
    cam["target"] = Json::array({tx, ty, tz});
    cam["position"] = Json::array({tx + distance * std::cos(el) * std::sin(az), ty + distance * std::sin(el),
                                   tz + distance * std::cos(el) * std::cos(az)});
    // Up is world y unless the view is nearly vertical, where z keeps it off the view direction.
    cam["up"] = std::fabs(el) < 1.2 ? Json::array({0, 1, 0}) : Json::array({0, 0, 1});
    if (c_.percent(50)) cam["fov"] = c_.percent(10) ? c_.uniform(0.01, 178.9) : c_.uniform(15, 90);
    if (c_.percent(20)) cam["exposure"] = c_.percent(20) ? c_.uniform(-30, 30) : c_.uniform(-3, 3);
    return cam;
  }

  int object_count() {
    const uint32_t r = c_.below(100);
    if (r < 60) return 1 + static_cast<int>(c_.below(3));
    if (r < 90) return 1 + static_cast<int>(c_.below(20));
    return 1 + static_cast<int>(c_.below(300));  // a field of objects: the 17-objects crash lived here
  }

  Json transform() {
    Json t = Json::object();
    if (c_.percent(60)) t["position"] = c_.percent(5) ? vec(-1e3, 1e3) : vec(-1.5, 1.5);
    if (c_.percent(40)) t["rotation"] = c_.percent(10) ? vec(-1e5, 1e5) : vec(-180, 180);
    if (c_.percent(40)) t["scale"] = positive(0.1, 2);
    return t;
  }

  Json material() {
    Json m = Json::object();
    if (c_.percent(50)) m["color"] = color(c_.percent(10) ? 100 : 1);
    if (c_.percent(30)) {
      Json palette = Json::array();
      const uint32_t n = 1 + c_.below(c_.percent(10) ? 64 : 4);
      for (uint32_t i = 0; i < n; ++i) palette.push_back(color(1));
      m["palette"] = palette;
    }
    if (c_.percent(20)) m["trap_scale"] = positive(0.2, 4);
    if (c_.percent(20)) m["diffuse"] = c_.uniform(0, c_.percent(10) ? 50 : 1);
    if (c_.percent(20)) m["ks"] = c_.uniform(0, c_.percent(10) ? 50 : 1);
    if (c_.percent(20)) m["shininess"] = positive(1, 200);
    return m;
  }

  // Iterations: mostly what a user sets, sometimes the legal extreme (its cost is bounded by the image size).
  int iterations(int typical) {
    if (c_.percent(5)) return 1000;
    if (c_.percent(10)) return 1;
    return 1 + static_cast<int>(c_.below(static_cast<uint32_t>(typical)));
  }

  // A formula of the library with parameters drawn from their catalogue ranges (clamped to +-10, where
  // they stay meaningful), into `o` (a one-formula object or a hybrid's slot). The polar bulb and the
  // Mandelbox keep their defaults here: their own cases above draw them within their cross-field rules.
  void formula_parameters(const Json& f, Json& o) {
    const std::string name = f["name"];
    if (name == "mandelbulb" || name == "mandelbox") return;
    for (const Json& p : f["parameters"]) {
      if (!c_.percent(50)) continue;
      const std::string type = p["type"];
      const std::string key = p["name"];
      if (type == "choice") {
        o[key] = p["choices"][c_.below(static_cast<uint32_t>(p["choices"].size()))];
      } else if (type == "boolean") {
        o[key] = c_.percent(50);
      } else {
        // Mostly near the default (a formula's bound is its own heuristic, measured over the ranges people
        // use), sometimes anywhere in its legal range.
        const double d = type == "vec3" ? p["default"][0].get<double>() : p["default"].get<double>();
        const bool wide = c_.percent(10);
        const double lo = std::max(p["min"].get<double>(), wide ? -10.0 : d - 0.25 * std::fabs(d) - 0.1);
        const double hi = std::min(p["max"].get<double>(), wide ? 10.0 : d + 0.25 * std::fabs(d) + 0.1);
        if (type == "vec3")
          o[key] = Json::array({c_.uniform(lo, hi), c_.uniform(lo, hi), c_.uniform(lo, hi)});
        else if (type == "integer")
          o[key] = static_cast<int>(c_.uniform(lo, hi));
        else
          o[key] = c_.uniform(lo, hi);
      }
    }
  }

  Json library_formula() {
    static const Json catalog = formula_catalog();
    Json o = Json::object();
    const int n = iterations(16);
    bool delta = false, julia_ok = false, interior_ok = false;
    if (c_.percent(30)) {  // a hybrid of two or three formulas
      o["type"] = "hybrid";
      const uint32_t slots = 2 + c_.below(2);
      Json sequence = Json::array();
      for (uint32_t k = 0; k < slots; ++k) {
        const Json& f = catalog[c_.below(static_cast<uint32_t>(catalog.size()))];
        Json slot = {{"formula", f["name"]}};
        if (c_.percent(50)) slot["iterations"] = 1 + c_.below(3);
        formula_parameters(f, slot);
        delta = delta || f["derivative"] == "none";
        julia_ok = julia_ok || f["julia"].get<bool>();
        sequence.push_back(slot);
      }
      o["sequence"] = sequence;
      if (c_.percent(40)) o["repeat_from"] = c_.below(slots);
    } else {
      const Json& f = catalog[c_.below(static_cast<uint32_t>(catalog.size()))];
      o["type"] = f["name"];
      formula_parameters(f, o);
      delta = f["derivative"] == "none";
      julia_ok = f["julia"].get<bool>();
      interior_ok = f["interior"].get<bool>();
    }
    o["iterations"] = n;
    if (julia_ok && c_.percent(30)) {
      o["julia"] = true;
      o["c"] = vec(-1, 1);
      interior_ok = false;
    }
    if (interior_ok && c_.percent(25)) {  // drawn from inside, or cut open with its cycles coloured
      if (c_.percent(50)) {
        o["interior"] = true;
        const int search = 16 + static_cast<int>(c_.below(48));
        o["interior_iterations"] = search;
        if (c_.percent(50)) o["interior_wall"] = c_.uniform(0.05, 0.99);
        de_cost_ += search;
      } else {
        o["clip"] = {{"normal", vec(-1, 1)}, {"offset", c_.uniform(-0.5, 0.5)}};
        o["material"] = {{"interior_palette", Json::array({color(1), color(1)})}};
        o["interior_iterations"] = 16 + static_cast<int>(c_.below(48));
      }
    }
    if (c_.percent(20)) o["bailout"] = c_.log_uniform(1.5, 1e4);
    de_cost_ += n * (delta ? 4 : 1);
    return o;
  }

  Json leaf() {
    ++leaves_;
    Json o = Json::object();
    if (c_.percent(25)) {
      o = library_formula();
      return o;
    }
    switch (c_.below(5)) {
      case 0:
        o["type"] = "sphere";
        if (c_.percent(70)) o["radius"] = positive(0.1, 1.2);
        de_cost_ += 1;
        break;
      case 1:
        o["type"] = "box";
        if (c_.percent(70))
          o["half_size"] = Json::array({positive(0.05, 1), positive(0.05, 1), positive(0.05, 1)});
        de_cost_ += 1;
        break;
      case 2:
      case 3: {
        const bool julia = c_.percent(40);
        o["type"] = julia ? "julia" : "mandelbulb";
        const bool integer = c_.percent(60);
        const double power = integer ? 2 + c_.below(63) : c_.uniform(2, 64);
        if (c_.percent(80)) o["power"] = power;
        const int n = iterations(20);
        o["iterations"] = n;
        if (c_.percent(30))
          o["bailout"] = c_.percent(20) ? c_.log_uniform(1.000001, 1e6) : c_.uniform(1.5, 8);
        if (c_.percent(30)) {
          // polynomial needs an integer power; the default power (8) is one.
          const bool may_polynomial = integer || !o.contains("power");
          const uint32_t pick = c_.below(may_polynomial ? 3 : 2);
          o["form"] = pick == 0 ? "auto" : pick == 1 ? "trig" : "polynomial";
        }
        if (julia && c_.percent(80)) o["c"] = vec(-1, 1);
        de_cost_ += n;
        break;
      }
      default: {
        o["type"] = "mandelbox";
        double scale = c_.percent(80) ? c_.uniform(1.1, 3.5) : c_.uniform(1.0001, 20);
        if (c_.percent(40)) scale = -scale;
        o["scale"] = scale;
        if (c_.percent(30)) o["fold_limit"] = positive(0.5, 1.5);
        const double fixed = positive(0.5, 1.5);
        if (c_.percent(40)) {
          o["fixed_radius"] = fixed;
          o["min_radius"] = fixed * c_.uniform(0.01, 1);  // min_radius <= fixed_radius
        }
        const int n = iterations(20);
        o["iterations"] = n;
        if (c_.percent(20)) o["bailout"] = c_.log_uniform(1.5, 1e6);
        de_cost_ += n;
        break;
      }
    }
    return o;
  }

  // `depth`: levels above this node (0 at the top). Most inputs stay within kMaxCsgNesting; a few go past it
  // on purpose and must be refused by check.
  Json object(int depth) {
    const bool beyond = depth + 1 > kMaxCsgNesting;
    if (beyond && breaks_.empty()) breaks_ = "CSG nesting deeper than " + std::to_string(kMaxCsgNesting);
    const bool deep_chain = depth > 0 && chain_;
    const bool csg =
        deep_chain ? depth < chain_target_ : (depth < 4 && leaves_ < 250 && c_.percent(depth == 0 ? 25 : 20));
    Json o;
    if (!csg) {
      o = leaf();
    } else {
      if (depth == 0 && c_.percent(10)) {  // a chain to the nesting limit, now and then one past it
        chain_ = true;
        chain_target_ = c_.percent(80) ? kMaxCsgNesting - 1 : kMaxCsgNesting;
      }
      o = Json::object();
      // A chain is single-operand unions, one per level: nesting without a tree that doubles per level.
      const uint32_t op = chain_ ? 3 * c_.below(2) : c_.below(4);
      const char* ops[] = {"union", "intersection", "difference", "smooth_union"};
      o["type"] = ops[op];
      if (op == 3 && c_.percent(60)) o["smoothness"] = positive(0.01, 0.5);
      const uint32_t min_children = (op == 1 || op == 2) ? 2 : 1;
      const uint32_t fan = chain_ ? min_children : min_children + c_.below(c_.percent(10) ? 40 : 4);
      Json children = Json::array();
      for (uint32_t i = 0; i < fan; ++i) children.push_back(object(depth + 1));
      o["objects"] = children;
      if (depth == 0) chain_ = false;
    }
    if (c_.percent(50)) o["transform"] = transform();
    if (c_.percent(40)) o["material"] = material();
    return o;
  }

  Json length(bool per_frame, double lo, double hi) {
    const uint32_t unit = c_.below(per_frame ? 3 : 5);
    if (unit == 0) return positive(lo, hi);
    const char* names[] = {"", "world", "relative", "pixels", "hit"};
    const double v = unit == 2   ? positive(0.2, 8)
                     : unit == 3 ? positive(0.5, 50)
                     : unit == 4 ? positive(0.005, 0.1)
                                 : positive(lo, hi);
    return Json{{names[unit], v}};
  }

  Json lights() {
    Json list = Json::array();
    uint32_t n = c_.below(4);
    if (c_.percent(10)) n = kMaxLights;
    if (c_.percent(3)) {
      n = kMaxLights + 1 + c_.below(3);
      if (breaks_.empty()) breaks_ = "more than " + std::to_string(kMaxLights) + " lights";
    }
    for (uint32_t i = 0; i < n; ++i) {
      Json l = Json::object();
      const uint32_t type = c_.below(3);
      if (type == 0) {
        l["type"] = "directional";
        if (c_.percent(40)) l["space"] = c_.percent(50) ? "camera" : "world";
        Json d = vec(-1, 1);
        if (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0) d[1] = -1;
        l["direction"] = d;
      } else if (type == 1) {
        l["type"] = "point";
        l["position"] = vec(-4, 4);
        if (c_.percent(40)) l["falloff_distance"] = length(true, 0.5, 4);
      } else {
        l["type"] = "sky";
      }
      if (c_.percent(50)) l["color"] = color(1);
      if (c_.percent(60)) l["intensity"] = c_.percent(10) ? c_.uniform(0, 1e4) : c_.uniform(0, 3);
      if (type != 2) {
        if (c_.percent(50)) l["shadows"] = c_.percent(50);
        if (c_.percent(30)) l["softness"] = c_.percent(10) ? c_.uniform(0, 1e3) : c_.uniform(0, 0.2);
        shadowed_lights_ += l.value("shadows", true) ? 1 : 0;
      }
      list.push_back(l);
    }
    return list;
  }

  Json fog() {
    Json f = Json::object();
    if (c_.percent(50))
      f["density"] = c_.uniform(0, c_.percent(10) ? 1e3 : 0.3);
    else if (c_.percent(70))
      f["distance"] = length(true, 1, 30);
    if (c_.percent(50)) f["color"] = color(1);
    return f;
  }

  Json render() {
    Json r = Json::object();
    if (c_.percent(30)) r["detail"] = positive(0.3, 4);
    if (c_.percent(20)) r["epsilon_floor"] = c_.log_uniform(1e-15, 1e-3);
    if (c_.percent(30)) r["max_steps"] = c_.percent(10) ? 100000 : 1 + static_cast<int>(c_.below(600));
    if (c_.percent(25)) r["max_distance"] = length(true, 5, 200);
    if (c_.percent(20)) r["refine_steps"] = static_cast<int>(c_.below(65));
    if (c_.percent(25)) r["relaxation"] = c_.percent(20) ? c_.uniform(1, 1.9999) : c_.uniform(1, 1.6);
    if (c_.percent(20)) r["normal_offset"] = positive(0.1, 2);
    if (c_.percent(30)) r["ao_samples"] = static_cast<int>(c_.below(65));
    if (c_.percent(25)) r["ao_radius"] = length(false, 0.005, 0.1);
    if (c_.percent(20)) r["ao_strength"] = c_.uniform(0, c_.percent(10) ? 100 : 2);
    if (c_.percent(20)) r["ambient"] = color(1);
    if (c_.percent(25)) r["shadow_steps"] = c_.percent(10) ? 100000 : 1 + static_cast<int>(c_.below(300));
    if (c_.percent(25)) r["shadow_reach"] = length(false, 0.5, 20);
    if (c_.percent(40)) {
      const uint32_t p = c_.below(4);
      r["precision"] = p == 0 ? "auto" : p == 1 ? "float" : p == 2 ? "double" : "mixed";
    }
    return r;
  }

  // Tracks on fields whose every in-between value is legal (step, linear and smooth_clamped stay between
  // their keys), plus now and then a zoom or an orbit of the camera.
  void add_animation(Json& root, int first, int last) {
    Json tracks = Json::array();
    auto key = [&](int frame, Json value) { return Json{{"frame", frame}, {"value", std::move(value)}}; };
    auto interp = [&]() {
      const uint32_t i = c_.below(3);
      return i == 0 ? "step" : i == 1 ? "linear" : "smooth_clamped";
    };
    if (c_.percent(50))
      tracks.push_back(
          {{"path", "/camera/fov"},
           {"interp", interp()},
           {"keys", Json::array({key(first, c_.uniform(20, 80)), key(last, c_.uniform(20, 80))})}});
    const Json& objects = root["objects"];
    const uint32_t scale_tracks = c_.below(3);
    for (uint32_t i = 0; i < scale_tracks; ++i) {
      const size_t o = c_.below(static_cast<uint32_t>(objects.size()));
      const std::string path = "/objects/" + std::to_string(o) + "/transform/scale";
      // A track's path must exist in the file, and one value takes one track.
      if (!objects[o].contains("transform") || objects[o]["transform"].contains("scale")) continue;
      const bool exponential = c_.percent(30);
      tracks.push_back({{"path", path},
                        {"interp", exponential ? "exponential" : interp()},
                        {"keys", Json::array({key(first, positive(0.2, 2)), key(last, positive(0.2, 2))})}});
      root["objects"][o]["transform"]["scale"] = 1;
    }
    if (c_.percent(40) && root.contains("lights") && !root["lights"].empty()) {
      const size_t l = c_.below(static_cast<uint32_t>(root["lights"].size()));
      tracks.push_back({{"path", "/lights/" + std::to_string(l) + "/intensity"},
                        {"interp", interp()},
                        {"keys", Json::array({key(first, c_.uniform(0, 3)), key(last, c_.uniform(0, 3))})}});
    }
    // Shape parameters, the morphs a film animates: a top-level fractal's power, Julia constant or Mandelbox
    // scale, keyed within their legal ranges (a Mandelbox scale keeps its sign, so |scale| > 1 between keys).
    for (size_t o = 0; o < objects.size() && tracks.size() < 6; ++o) {
      if (!c_.percent(15)) continue;
      const Json& object = objects[o];
      const std::string at = "/objects/" + std::to_string(o) + "/";
      const std::string type = object["type"];
      if ((type == "mandelbulb" || type == "julia") && object.value("form", "auto") != "polynomial") {
        tracks.push_back(
            {{"path", at + "power"},
             {"interp", interp()},
             {"keys", Json::array({key(first, c_.uniform(2, 64)), key(last, c_.uniform(2, 64))})}});
        root["objects"][o]["power"] = 8;
      } else if (type == "julia") {
        tracks.push_back({{"path", at + "c"},
                          {"interp", interp()},
                          {"keys", Json::array({key(first, vec(-1, 1)), key(last, vec(-1, 1))})}});
        root["objects"][o]["c"] = Json::array({0, 0, 0});
      } else if (type == "mandelbox") {
        const double sign = object.value("scale", 2.0) < 0 ? -1 : 1;
        if (!object.contains("scale")) root["objects"][o]["scale"] = 2.0;  // a track's path must exist
        tracks.push_back({{"path", at + "scale"},
                          {"interp", interp()},
                          {"keys", Json::array({key(first, sign * c_.uniform(1.1, 4)),
                                                key(last, sign * c_.uniform(1.1, 4))})}});
      }
    }
    if (c_.percent(20))
      tracks.push_back(
          {{"path", "/camera/exposure"},
           {"interp", interp()},
           {"keys", Json::array({key(first, c_.uniform(-4, 4)), key(last, c_.uniform(-4, 4))})}});
    // A track's value replaces the file's, but the path must exist: give the tracked fields a base value.
    for (const Json& t : tracks) {
      const std::string path = t["path"];
      if (path == "/camera/fov") root["camera"]["fov"] = 40;
      if (path == "/camera/exposure") root["camera"]["exposure"] = 0;
      if (path.rfind("/lights/", 0) == 0) root[Json::json_pointer(path)] = 1;
    }
    if (!tracks.empty()) root["tracks"] = tracks;
    if (c_.percent(25)) {
      const Json& cam = root["camera"];
      Json zoom = {{"target", cam["target"]}, {"end_distance", c_.log_uniform(1e-6, 1)}};
      if (c_.percent(50)) zoom["start_distance"] = c_.uniform(1.5, 5);
      if (c_.percent(30)) zoom["ease"] = c_.percent(50) ? "ease-in-out" : "linear";
      root["zoom"] = zoom;
    }
    if (c_.percent(25)) {
      Json orbit = {{"end_angle", c_.uniform(-720, 720)}};
      if (c_.percent(50)) orbit["axis"] = root["camera"]["up"];
      root["orbit"] = orbit;
    }
  }

  // The image is chosen last, from the scene's cost: pixels x samples x (the longest march a ray can take) x
  // DE iterations per step stays under a budget that a tiny render at -O1 with sanitizers does in a second.
  Json output(const Json& render, int first, int last) {
    constexpr double kBudget = 4e7;
    const double march = render.value("max_steps", 300) + render.value("refine_steps", 4) + 7 +
                         render.value("ao_samples", 5) +
                         std::min(shadowed_lights_, kMaxLights) * double(render.value("shadow_steps", 160));
    const double per_sample = march * std::max(1.0, de_cost_);
    int width = 1 + static_cast<int>(c_.below(24)), height = 1 + static_cast<int>(c_.below(16));
    int samples = c_.percent(80) ? 1 : 1 + static_cast<int>(c_.below(4));
    if (c_.percent(4)) {  // the legal extremes of the output itself
      const uint32_t which = c_.below(3);
      if (which == 0) width = 16384, height = 1;
      if (which == 1) width = 1, height = 16384;
      if (which == 2) width = 1, height = 1, samples = 1024;
    }
    while (width * double(height) * samples * per_sample > kBudget &&
           (width > 1 || height > 1 || samples > 1)) {
      if (samples > 1)
        samples = std::max(1, samples / 4);
      else if (width >= height)
        width = std::max(1, width / 2);
      else
        height = std::max(1, height / 2);
    }
    Json o = {{"width", width}, {"height", height}, {"frames", Json::array({first, last})}};
    if (samples > 1 || c_.percent(20)) o["samples"] = samples;
    if (c_.percent(20)) o["fps"] = positive(12, 60);
    if (c_.percent(20)) o["name"] = "fuzz_" + std::to_string(c_.below(1000));
    return o;
  }

  Choices& c_;
  double de_cost_ = 0;  // DE iterations of one step through every leaf (CSG evaluates them all)
  int leaves_ = 0;
  int shadowed_lights_ = 0;
  bool chain_ = false;  // building a chain of single-child nodes down to chain_target_ levels
  int chain_target_ = 0;
  std::string breaks_;
};

}  // namespace

RandomTimeline random_timeline(Choices& choices) { return Generator(choices).make(); }

}  // namespace bulbfarm::fuzz
