// The formula library (renderer/shapes/formulas.h): every registered formula is in the catalogue with its
// parameters, parses from JSON with its defaults, draws a picture whose pixels are the same on every SIMD
// path and thread count, and has a distance estimate that overestimates by no more than its stated factor.
// Hybrids: the iteration order of Mandelbulber2's slots, the rule that picks the estimate, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>

#include "base/error.h"
#include "renderer/image/image_io.h"
#include "renderer/render/kernels.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene_json.h"
#include "renderer/timeline/timeline.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

std::vector<std::string> formula_names() {
  std::vector<std::string> names;
  for (const auto& f : formula_catalog()) names.push_back(f["name"].get<std::string>());
  return names;
}

Scene scene_text(const std::string& objects, int width = 48, int height = 27) {
  const std::string text = R"({"output": {"width": )" + std::to_string(width) + R"(, "height": )" +
                           std::to_string(height) + R"(}, "objects": [)" + objects + "]}";
  return parse_scene(JsonDoc::parse_text(text, "formula.json"));
}

const Fractal& fractal_of(const Scene& s) {
  return std::get<Fractal>(std::get<ShapeParams>(s.objects[0].node));
}

// A camera on a diagonal, far enough out that the whole bound is in view.
void frame_the_fractal(Scene& s) {
  const double r = fractal_of(s).bound_radius();
  s.camera.position = {r * 1.3, r * 0.9, -r * 1.9};
  s.camera.target = {0, 0, 0};
  s.camera.up = {0, 1, 0};
  s.camera.fov = 45;
  s.render.ao_samples = 0;
}

double coverage(const Film& film) {
  int covered = 0;
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x) covered += film.at(Film::kA, x, y) > 0.5f;
  return static_cast<double>(covered) / (film.width * film.height);
}

TEST(FormulaLibrary, TheCatalogueListsEveryFormulaWithDocumentedParameters) {
  const auto catalog = formula_catalog();
  EXPECT_EQ(catalog.size(), std::variant_size_v<FormulaParams>);
  EXPECT_GE(catalog.size(), 16u);
  std::set<std::string> names;
  int matched = 0;
  for (const auto& f : catalog) {
    const std::string name = f["name"];
    EXPECT_TRUE(names.insert(name).second) << name << " is registered twice";
    EXPECT_FALSE(f["doc"].get<std::string>().empty()) << name;
    if (f.contains("mandelbulber2")) ++matched;
    for (const auto& p : f["parameters"]) {
      EXPECT_FALSE(p["doc"].get<std::string>().empty()) << name << "." << p["name"];
      EXPECT_TRUE(p.contains("default")) << name << "." << p["name"];
    }
  }
  EXPECT_GE(matched, 10) << "formulas with the same mathematics as a Mandelbulber2 formula";
}

TEST(FormulaLibrary, EveryFormulaParsesWithItsDefaultsAndDrawsAPicture) {
  for (const std::string& name : formula_names()) {
    SCOPED_TRACE(name);
    Scene s = scene_text(R"({"type": ")" + name + R"("})");
    const Fractal& f = fractal_of(s);
    ASSERT_EQ(f.sequence.size(), 1u);
    EXPECT_FALSE(f.hybrid);
    EXPECT_NE(f.summary().find("DE: "), std::string::npos);
    frame_the_fractal(s);
    const Film film = render_frame(s, 0, RenderOptions{1});
    const double cover = coverage(film);
    EXPECT_GT(cover, 0.01) << "nothing drawn";
    EXPECT_LT(cover, 0.95) << "the fractal fills the frame: its bound is too small or its DE never escapes";
    for (int y = 0; y < film.height; ++y)
      for (int x = 0; x < film.width; ++x)
        for (Film::Channel c : {Film::kR, Film::kG, Film::kB})
          ASSERT_TRUE(std::isfinite(film.at(c, x, y))) << "at (" << x << ", " << y << ")";
  }
}

// One kernel for every width: each SIMD target, in float and in double, and two threads give the scalar
// path's pixel hash, for every formula and for a hybrid.
TEST(FormulaLibrary, EverySimdPathAndThreadCountGivesTheScalarHash) {
  std::vector<std::string> objects;
  for (const std::string& name : formula_names())
    objects.push_back(R"({"type": ")" + name + R"(", "iterations": 8})");
  objects.push_back(R"({"type": "hybrid", "sequence": [{"formula": "mandelbox", "iterations": 2},
                        {"formula": "mandelbulb_latitude", "power": 8}], "iterations": 9})");
  for (const std::string& object : objects) {
    SCOPED_TRACE(object);
    for (Precision precision : {Precision::kFloat, Precision::kDouble}) {
      Scene s = scene_text(object, 24, 14);
      frame_the_fractal(s);
      s.render.precision = precision;
      const std::string reference = film_pixel_hash(render_frame(s, 0, RenderOptions{1, "scalar"}));
      for (const std::string& target : available_simd_targets())
        EXPECT_EQ(film_pixel_hash(render_frame(s, 0, RenderOptions{2, target})), reference) << target;
    }
  }
}

// Overestimate factors, measured along rays (DE / distance to the first surface point found by fine
// stepping, at distances above 0.02) and stated with a margin. Estimates of folds and of non-conformal maps
// are heuristics (Mandelbulber2's, whose surface we match); the marcher's step factor
// (render.relaxation) below 1 is the remedy for those above 1.5.
const std::map<std::string, double> kOverestimate = {{"mandelbulb", 1.05},       {"mandelbulb_latitude", 1.1},
                                                     {"mandelbulb_power2", 1.8}, {"mandelbulb_multi", 1.1},
                                                     {"xenodreambuie", 1.1},     {"quaternion", 1.05},
                                                     {"bristorbrot", 1.6},       {"benesi", 2.0},
                                                     {"quick_dudley", 2.2},      {"lkmitch", 1.6},
                                                     {"makin3d2", 1.6},          {"ides", 3.0},
                                                     {"riemann_sphere", 3.0},    {"mandelbox", 1.05},
                                                     {"amazing_surf", 1.6},      {"menger_sponge", 1.05},
                                                     {"sierpinski3d", 1.05},     {"kaleidoscopic_ifs", 1.05},
                                                     {"pseudo_kleinian", 1.6}};

double de_at(const KernelScene& ks, double x, double y, double z) {
  double d;
  kernel_entries().back().de_f64(ks, &x, &y, &z, 1, &d);
  return d;
}

TEST(FormulaLibrary, EveryDistanceEstimateOverestimatesByAtMostItsStatedFactor) {
  for (const std::string& name : formula_names()) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(kOverestimate.count(name)) << "state this formula's overestimate factor";
    Scene s = scene_text(R"({"type": ")" + name + R"(", "iterations": 10})");
    const KernelScene ks = build_kernel_scene(s);
    const double bound = ks.bounds[0].radius;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    int rays_hit = 0;
    double worst = 0;
    for (int ray = 0; ray < 24; ++ray) {
      double o[3] = {u(rng), u(rng), u(rng)};
      const double on = std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) + 1e-9;
      for (double& c : o) c = c / on * bound;
      double d[3] = {-o[0] + 0.3 * bound * u(rng), -o[1] + 0.3 * bound * u(rng),
                     -o[2] + 0.3 * bound * u(rng)};
      const double dn = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (double& c : d) c /= dn;
      const double step = bound * 2e-4, threshold = bound * 1e-4;
      std::vector<std::pair<double, double>> samples;
      double hit_t = -1;
      for (double t = 0; t < 2 * bound; t += step) {
        const double de = de_at(ks, o[0] + d[0] * t, o[1] + d[1] * t, o[2] + d[2] * t);
        if (static_cast<int>(t / step) % 40 == 0) samples.emplace_back(t, de);
        if (de < threshold) {
          hit_t = t;
          break;
        }
      }
      if (hit_t < 0) continue;
      ++rays_hit;
      for (const auto& [t, de] : samples)
        if (hit_t - t > 0.02 * bound) worst = std::max(worst, de / (hit_t - t));
    }
    EXPECT_GE(rays_hit, 3) << "too few rays hit to measure anything";
    EXPECT_LE(worst, kOverestimate.at(name)) << "worst DE / distance " << worst;
    std::printf("%-20s rays hit %2d, worst DE / distance %.3f (stated %.2f)\n", name.c_str(), rays_hit, worst,
                kOverestimate.at(name));
    RecordProperty(name + "_worst_overestimate", std::to_string(worst));
  }
}

// Mandelbulber2's CreateSequence, on its own examples (slot counts 2 and 3).
TEST(Hybrid, IteratesItsSlotsInMandelbulber2sOrder) {
  auto order = [](const std::string& extra) {
    const Scene s = scene_text(R"({"type": "hybrid", "iterations": 10, "sequence": [
        {"formula": "mandelbulb_latitude", "iterations": 2}, {"formula": "mandelbox", "iterations": 3}])" +
                               extra + "}");
    const Fractal& f = fractal_of(s);
    return std::vector<int>(f.order.begin(), f.order.end());
  };
  EXPECT_EQ(order(""), (std::vector<int>{0, 0, 1, 1, 1, 0, 0, 1, 1, 1}));
  EXPECT_EQ(order(R"(, "repeat_from": 1)"), (std::vector<int>{0, 0, 1, 1, 1, 1, 1, 1, 1, 1}));
  const Scene s = scene_text(R"({"type": "hybrid", "iterations": 5, "repeat_from": 1, "sequence": [
      {"formula": "amazing_surf", "stop": 2}, {"formula": "mandelbulb"}]})");
  EXPECT_EQ(std::vector<int>(fractal_of(s).order.begin(), fractal_of(s).order.end()),
            (std::vector<int>{0, 1, 1, 1, 1}));
}

TEST(Hybrid, TheEstimateFollowsTheFormulasDerivatives) {
  auto hybrid = [](const std::string& sequence) {
    return fractal_of(scene_text(R"({"type": "hybrid", "sequence": [)" + sequence + "]}"));
  };
  const Fractal log_wins = hybrid(R"({"formula": "mandelbulb", "iterations": 3}, {"formula": "mandelbox"})");
  EXPECT_EQ(log_wins.de, FractalDe::kLog);
  EXPECT_FALSE(log_wins.delta);
  const Fractal tie = hybrid(R"({"formula": "mandelbulb"}, {"formula": "menger_sponge"})");
  EXPECT_EQ(tie.de, FractalDe::kLinear) << "ties go to linear, and IFS counts as linear in a hybrid";
  const Fractal delta = hybrid(R"({"formula": "mandelbulb"}, {"formula": "ides"})");
  EXPECT_TRUE(delta.delta);
  EXPECT_NE(delta.summary().find("delta DE"), std::string::npos) << delta.summary();
  // The bailout of a hybrid is the largest of its formulas' (Mandelbulber2's).
  EXPECT_EQ(log_wins.bailout, 100);
}

TEST(Hybrid, EveryParameterOfEverySlotCanBeKeyed) {
  const Timeline t =
      Timeline::from_text(R"({"version": 1, "output": {"width": 32, "height": 18, "frames": [0, 10]},
      "objects": [{"type": "hybrid", "sequence": [{"formula": "mandelbox", "scale": 2},
                                                 {"formula": "mandelbulb_latitude", "power": 8}]}],
      "tracks": [{"path": "/objects/0/sequence/0/scale", "keys": [{"frame": 0, "value": 2}, {"frame": 10, "value": 3}]},
                 {"path": "/objects/0/sequence/1/power", "keys": [{"frame": 0, "value": 8}, {"frame": 10, "value": 4}]}]})",
                          "hybrid.json");
  const Scene last = t.evaluate(10);
  const Fractal& f = fractal_of(last);
  EXPECT_EQ(std::get<Mandelbox>(f.sequence[0].formula).scale, 3);
  EXPECT_EQ(std::get<MandelbulbLatitude>(f.sequence[1].formula).power, 4);
}

// The polar bulb in Julia mode is what "type": "julia" always drew.
TEST(FormulaLibrary, JuliaTypeIsTheBulbInJuliaMode) {
  Scene a = scene_text(R"({"type": "julia", "c": [-0.2, 0.6, 0.2]})");
  Scene b = scene_text(R"({"type": "mandelbulb", "julia": true, "c": [-0.2, 0.6, 0.2]})");
  frame_the_fractal(a);
  frame_the_fractal(b);
  EXPECT_EQ(film_pixel_hash(render_frame(a, 0, RenderOptions{1})),
            film_pixel_hash(render_frame(b, 0, RenderOptions{1})));
}

void expect_bad_object(const std::string& object, const std::string& pointer, const std::string& message,
                       const std::string& hint = "") {
  try {
    scene_text(object);
    ADD_FAILURE() << "accepted: " << object;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_EQ(e.pointer(), pointer) << e.format();
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    if (!hint.empty()) {
      EXPECT_NE(e.hint().find(hint), std::string::npos) << e.hint();
    }
  }
}

TEST(FormulaLibrary, BadInputNamesTheField) {
  expect_bad_object(R"({"type": "mandelbulb_lattitude"})", "/objects/0/type", "unknown object type",
                    "did you mean 'mandelbulb_latitude'?");
  expect_bad_object(R"({"type": "hybrid", "sequence": [{"formula": "mandlebox"}]})",
                    "/objects/0/sequence/0/formula", "unknown formula 'mandlebox'",
                    "did you mean 'mandelbox'?");
  expect_bad_object(R"({"type": "menger_sponge", "scale": 40})", "/objects/0/scale", "must be between");
  expect_bad_object(R"({"type": "hybrid", "sequence": []})", "/objects/0/sequence", "at least one formula");
  expect_bad_object(R"({"type": "hybrid", "sequence": [{"formula": "mandelbox"}], "repeat_from": 1})",
                    "/objects/0/repeat_from", "repeat_from is 1 but the sequence has 1 formulas");
  expect_bad_object(R"({"type": "menger_sponge", "julia": true})", "/objects/0/julia", "has no Julia mode");
  expect_bad_object(R"({"type": "hybrid", "sequence": [{"formula": "mandelbox", "scael": 2}]})",
                    "/objects/0/sequence/0/scael", "unknown field");
  expect_bad_object(R"({"type": "kaleidoscopic_ifs", "planes": "cubic"})", "/objects/0/planes",
                    "'cubic' is not one of octahedral, menger, icosahedral, dodecahedral");
}

}  // namespace
}  // namespace bulbfarm
