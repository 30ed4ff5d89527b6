// The interior estimate ("interior": true; renderer/shapes/fractal_orbit.h), tested as the exterior DE is:
// the period it finds against a long orbit's, its distance against a brute-force distance to the first
// escaping point along many directions, probe rays marched with it, and every SIMD path against the
// scalar reference. Figures are printed for the notes; the thresholds are the ones docs/interior.md states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "base/error.h"
#include "base/json_doc.h"
#include "renderer/image/image_io.h"
#include "renderer/render/kernels.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene.h"
#include "renderer/scene/scene_json.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm {
namespace {

Fractal interior_bulb(double wall = 0.9, int iterations = 256) {
  Mandelbulb b;
  Fractal f = make_fractal(b);
  f.interior = true;
  f.interior_wall = wall;
  f.interior_iterations = iterations;
  f.finish();
  return f;
}

// The polar bulb's step in spherical coordinates with std:: functions: independent of the kernel's.
Vec3d bulb_step(const Vec3d& z, const Vec3d& c) {
  const double r = length(z);
  if (r == 0) return c;
  const double theta = std::acos(std::clamp(z.z / r, -1.0, 1.0)) * 8, phi = std::atan2(z.y, z.x) * 8;
  const double rn = std::pow(r, 8);
  return Vec3d{rn * std::sin(theta) * std::cos(phi), rn * std::sin(theta) * std::sin(phi),
               rn * std::cos(theta)} +
         c;
}

// The period of c's attracting cycle from a long orbit: after 20000 iterations, the smallest p <= 64 that
// returns within 1e-9; 0 if the orbit escapes or has not settled.
int brute_period(const Vec3d& c) {
  Vec3d z = c;
  for (int i = 0; i < 20000; ++i) {
    z = bulb_step(z, c);
    if (dot(z, z) > 4) return 0;
  }
  Vec3d w = z;
  for (int p = 1; p <= 64; ++p) {
    w = bulb_step(w, c);
    if (length(w - z) < 1e-9) return p;
  }
  return 0;
}

const KernelEntry& scalar() { return kernel_entries().back(); }

InteriorProbe probe(const Fractal& f, const Vec3d& p, const KernelEntry& k = scalar()) {
  InteriorProbe out;
  k.interior_f64(f, &p.x, &p.y, &p.z, 1, &out);
  return out;
}

// Which of the points escape within 256 iterations: the kernel's exterior bulb DE is positive there.
class EscapeTest {
 public:
  EscapeTest() {
    Scene s;
    Object o;
    o.type = "mandelbulb";
    o.node = make_fractal(Mandelbulb{}, 256);
    s.objects.push_back(std::move(o));
    scene_ = build_kernel_scene(s);
  }
  std::vector<bool> escapes(const std::vector<Vec3d>& points) const {
    std::vector<double> x, y, z, d(points.size());
    for (const Vec3d& p : points) {
      x.push_back(p.x);
      y.push_back(p.y);
      z.push_back(p.z);
    }
    kernel_entries().front().de_f64(scene_, x.data(), y.data(), z.data(), points.size(), d.data());
    std::vector<bool> out;
    for (double v : d) out.push_back(v > 0);
    return out;
  }

 private:
  KernelScene scene_;
};

std::vector<Vec3d> directions(int n) {  // a Fibonacci sphere
  std::vector<Vec3d> out;
  const double golden = 3.14159265358979323846 * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - y * y), a = golden * i;
    out.push_back({r * std::cos(a), y, r * std::sin(a)});
  }
  return out;
}

// Interior points with a cycle found, uniformly drawn from the bulb's bounding cube (seeded).
std::vector<Vec3d> interior_points(const Fractal& f, size_t count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  std::vector<Vec3d> out;
  while (out.size() < count) {
    const Vec3d p{u(rng), u(rng), u(rng)};
    if (const InteriorProbe q = probe(f, p); q.period > 0 && q.distance > 0) out.push_back(p);
  }
  return out;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

TEST(Interior, PeriodAgreesWithALongOrbit) {
  const Fractal f = interior_bulb(0.9, 4096);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int with_period = 0, agree = 0, found_default = 0, by_period[5] = {0, 0, 0, 0, 0};
  const Fractal rendered = interior_bulb();
  for (int i = 0; i < 6000; ++i) {
    const Vec3d c{u(rng), u(rng), u(rng)};
    const int brute = brute_period(c);
    if (brute == 0) continue;
    ++with_period;
    ++by_period[std::min(brute, 4)];
    if (static_cast<int>(probe(f, c).period) == brute) ++agree;
    if (static_cast<int>(probe(rendered, c).period) == brute) ++found_default;
  }
  std::printf(
      "periods: %d points with a cycle (period 1: %d, 2: %d, 3: %d, 4+: %d); the estimate's period "
      "agrees on %d (%.2f%%) with 4096 iterations, %d (%.2f%%) with the default 256\n",
      with_period, by_period[1], by_period[2], by_period[3], by_period[4], agree, 100.0 * agree / with_period,
      found_default, 100.0 * found_default / with_period);
  ASSERT_GT(with_period, 100);
  EXPECT_GE(agree, 0.99 * with_period);
}

// The estimate at the wall 0.99 (the set's boundary, as near as the cycle search reaches) against the
// distance to the first escaping point along 96 directions (steps of 0.002), by the period of the point's
// component. The bound is asserted in the main component (period 1), where a camera inside the bulb is.
TEST(Interior, DistanceNeverOverestimatesMuch) {
  const Fractal f = interior_bulb(0.99, 4096);
  const EscapeTest escape;
  const std::vector<Vec3d> dirs = directions(96);
  std::vector<double> main_ratio, other_ratio, main_step;
  for (const Vec3d& c : interior_points(f, 300, 11)) {
    const InteriorProbe q = probe(f, c);
    // Along every direction, the first escaping point within reach (8 d, at most 1.5).
    const double reach = std::min(1.5, 8 * q.distance + 0.01), step = 0.002;
    double brute = reach;
    for (double t = step; t <= brute; t += step) {
      std::vector<Vec3d> ring;
      for (const Vec3d& dir : dirs) ring.push_back(c + dir * t);
      const std::vector<bool> out = escape.escapes(ring);
      if (std::find(out.begin(), out.end(), true) != out.end()) {
        brute = t;
        break;
      }
    }
    if (brute < reach) (q.period == 1 ? main_ratio : other_ratio).push_back(q.distance / brute);
    if (brute < reach && q.period == 1) main_step.push_back(f.step_factor() * q.distance / brute);
  }
  for (const auto* r : {&main_ratio, &other_ratio})
    std::printf(
        "interior DE / brute-force distance, %s: %zu points, median %.3f, p90 %.3f, p99 %.3f, max %.3f\n",
        r == &main_ratio ? "period 1" : "period 2+", r->size(), quantile(*r, 0.5), quantile(*r, 0.9),
        quantile(*r, 0.99), *std::max_element(r->begin(), r->end()));
  std::printf("a march's step (%.2f of the estimate) / brute-force distance, period 1: p99 %.3f, max %.3f\n",
              f.step_factor(), quantile(main_step, 0.99),
              *std::max_element(main_step.begin(), main_step.end()));
  ASSERT_GT(main_ratio.size(), 100u);
  EXPECT_LE(quantile(main_ratio, 0.99), 1.5) << "the estimate itself";
  EXPECT_LE(quantile(main_step, 0.99), 1.0) << "the march's step";
}

// Rays marched with the estimate from inside the main component, as the renderer marches, never step
// over an escaping point: every segment they cross is checked at steps of 0.001.
TEST(Interior, ProbeRaysNeverPassTheBoundary) {
  const EscapeTest escape;
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (double wall : {0.9, 0.99}) {
    const Fractal f = interior_bulb(wall);
    int passed = 0, rays = 0;
    double travelled = 0;
    for (const Vec3d& c : interior_points(f, 300, 13)) {
      if (probe(f, c).period != 1) continue;
      const Vec3d dir = normalized(Vec3d{g(rng), g(rng), g(rng)});
      double t = 0;
      for (int i = 0; i < 400; ++i) {
        const double d = probe(f, c + dir * t).distance;
        if (d < 1e-5) break;
        t += f.step_factor() * d;
      }
      std::vector<Vec3d> along;
      for (double s = 0; s < t; s += 0.001) along.push_back(c + dir * s);
      const std::vector<bool> out = escape.escapes(along);
      passed += std::count(out.begin(), out.end(), true) > 0;
      ++rays;
      travelled += t;
    }
    std::printf(
        "wall %.2f: %d probe rays from the main component, mean length %.3f, %d passed an escaping "
        "point\n",
        wall, rays, travelled / rays, passed);
    ASSERT_GT(rays, 100);
    EXPECT_EQ(passed, 0) << "wall " << wall;
  }
}

// Every SIMD path finds what the scalar reference finds, bit for bit, in both precisions.
TEST(Interior, EverySimdPathMatchesTheScalarReference) {
  const Fractal f = interior_bulb();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  std::vector<double> x, y, z;
  for (int i = 0; i < 509; ++i) {  // not a multiple of any vector width
    x.push_back(u(rng));
    y.push_back(u(rng));
    z.push_back(u(rng));
  }
  const size_t n = x.size();
  std::vector<float> xf(x.begin(), x.end()), yf(y.begin(), y.end()), zf(z.begin(), z.end());
  std::vector<InteriorProbe> ref64(n), ref32(n);
  scalar().interior_f64(f, x.data(), y.data(), z.data(), n, ref64.data());
  scalar().interior_f32(f, xf.data(), yf.data(), zf.data(), n, ref32.data());
  for (const KernelEntry& k : kernel_entries()) {
    std::vector<InteriorProbe> got64(n), got32(n);
    k.interior_f64(f, x.data(), y.data(), z.data(), n, got64.data());
    k.interior_f32(f, xf.data(), yf.data(), zf.data(), n, got32.data());
    for (size_t i = 0; i < n; ++i) {
      ASSERT_EQ(got64[i].distance, ref64[i].distance) << k.name << " double, point " << i;
      ASSERT_EQ(got64[i].period, ref64[i].period) << k.name << " double, point " << i;
      ASSERT_EQ(got32[i].distance, ref32[i].distance) << k.name << " float, point " << i;
      ASSERT_EQ(got32[i].period, ref32[i].period) << k.name << " float, point " << i;
    }
  }
}

Scene small(Scene s, int width, int height) {
  s.output.width = width;
  s.output.height = height;
  return s;
}

// The example timelines on every SIMD path: the scalar reference's pixels. The flight sees a wall in every
// pixel; the cut-away's face shows the main component and bulbs of other periods, in their palette colours.
TEST(Interior, ExamplesRenderTheSameOnEveryPathAndShowTheirStructure) {
  const Timeline flight = Timeline::load(std::string(BULBFARM_SOURCE_DIR) + "/timelines/inside-flight.json");
  Timeline cut = Timeline::load(std::string(BULBFARM_SOURCE_DIR) + "/timelines/cutaway.json");
  Scene cutaway = small(cut.evaluate(0), 160, 90);
  // One pure colour per period, so that a pixel's hue says its period.
  cutaway.objects[0].material.interior_palette = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const Scene& s : {small(flight.evaluate(120), 96, 54), cutaway}) {
    const Film film = render_frame(s, 0, RenderOptions{2, "scalar"});
    const std::string ref = film_pixel_hash(film);
    for (const std::string& target : available_simd_targets())
      EXPECT_EQ(film_pixel_hash(render_frame(s, 0, RenderOptions{2, target})), ref) << target;
  }
  const Film inside = render_frame(small(flight.evaluate(120), 96, 54), 0, RenderOptions{2});
  int covered = 0;
  for (float a : inside.planes[Film::kA]) covered += a > 0.99f;
  EXPECT_EQ(covered, 96 * 54) << "inside the bulb every ray meets the wall";
  const Film face = render_frame(cutaway, 0, RenderOptions{2});
  int by_period[3] = {0, 0, 0};
  for (size_t i = 0; i < face.planes[Film::kR].size(); ++i) {
    const float rgb[3] = {face.planes[Film::kR][i], face.planes[Film::kG][i], face.planes[Film::kB][i]};
    for (int k = 0; k < 3; ++k)
      if (rgb[k] > 4 * rgb[(k + 1) % 3] && rgb[k] > 4 * rgb[(k + 2) % 3]) ++by_period[k];
  }
  std::printf("cut face at 160x90: %d pixels of period 1, %d of period 2, %d of period 3\n", by_period[0],
              by_period[1], by_period[2]);
  EXPECT_GT(by_period[0], 1000) << "the main component fills the middle of the face";
  EXPECT_GT(by_period[1], 100) << "period-2 bulbs sit on it";
  EXPECT_GT(by_period[2], 10);
}

// The interior pass: where cut faces are coloured by period, the film carries each pixel's period and
// attraction rate, the same on every path, and the default EXR stores them; the hue a pixel is shaded with
// is its period's. A frame that colours no cut face has no such planes, and its EXR no such channels.
TEST(Interior, TheInteriorPassHoldsEachPixelsPeriodAndAttraction) {
  Timeline cut = Timeline::load(std::string(BULBFARM_SOURCE_DIR) + "/timelines/cutaway.json");
  Scene cutaway = small(cut.evaluate(0), 160, 90);
  cutaway.objects[0].material.interior_palette = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const Film film = render_frame(cutaway, 0, RenderOptions{2, "scalar"});
  ASSERT_TRUE(film.has(Film::kInteriorPeriod));
  ExrSettings every_pass;
  every_pass.passes = kAllPasses;
  const ExrLayout layout = exr_layout(film, every_pass);
  const std::string ref = film_pixel_hash(film, layout);
  for (const std::string& target : available_simd_targets())
    EXPECT_EQ(film_pixel_hash(render_frame(cutaway, 0, RenderOptions{2, target}), layout), ref) << target;

  int by_period[4] = {0, 0, 0, 0}, hue_agrees = 0, hue_judged = 0, outside_face = 0;
  for (size_t i = 0; i < film.planes[Film::kR].size(); ++i) {
    const float period = film.planes[Film::kInteriorPeriod][i];
    const float attraction = film.planes[Film::kInteriorAttraction][i];
    ASSERT_EQ(period, std::floor(period));
    ASSERT_GE(attraction, 0.0f);
    ASSERT_LE(attraction, 1.0f);
    if (period == 0) {
      outside_face += attraction == 0;
      continue;
    }
    ++by_period[std::min(3, static_cast<int>(period))];
    if (period > 3 || film.planes[Film::kA][i] < 1) continue;
    const float rgb[3] = {film.planes[Film::kR][i], film.planes[Film::kG][i], film.planes[Film::kB][i]};
    const int k = static_cast<int>(period) - 1;
    const int strongest = static_cast<int>(std::max_element(rgb, rgb + 3) - rgb);
    ++hue_judged;
    hue_agrees += strongest == k;
  }
  std::printf(
      "interior pass at 160x90: %d pixels of period 1, %d of 2, %d of 3 or more, %d off the face; "
      "hue agrees with the period on %d of %d\n",
      by_period[1], by_period[2], by_period[3], outside_face, hue_agrees, hue_judged);
  EXPECT_GT(by_period[1], 1000);
  EXPECT_GT(by_period[2], 100);
  EXPECT_GT(outside_face, 1000) << "sky and the bulb's outside are 0, 0";
  EXPECT_GE(hue_agrees, 0.98 * hue_judged);

  // The default EXR (R, G, B, A, Z and the interior pass where there is one).
  const ExrLayout defaults = exr_layout(film, ExrSettings{});
  EXPECT_EQ(defaults[Film::kNX], ChannelType::kOmitted);
  EXPECT_EQ(defaults[Film::kInteriorPeriod], ChannelType::kFloat);  // the attraction is not exact in half
  EXPECT_EQ(defaults[Film::kInteriorAttraction], ChannelType::kFloat);
  cutaway.objects[0].material.interior_palette.clear();
  const Film plain = render_frame(cutaway, 0, RenderOptions{2});
  EXPECT_FALSE(plain.has(Film::kInteriorPeriod));
  EXPECT_EQ(exr_layout(plain, every_pass)[Film::kInteriorPeriod], ChannelType::kOmitted);
}

// The face a difference cuts into a bulb that has an interior palette shows its cycles as a clip's does,
// on every path; with a palette only on the cutter, the face takes the bulb's palette.
TEST(Interior, ADifferencesCutFaceShowsTheCycles) {
  auto scene = [](bool palette) {
    const std::string material =
        palette ? R"(, "material": {"interior_palette": [[1, 0, 0], [0, 1, 0]]})" : "";
    return small(
        parse_scene(JsonDoc::parse_text(R"({"camera": {"position": [0, -3.2, 0.6], "target": [0, 0, 0]},
      "lights": [{"type": "directional", "direction": [0, 1, 0]}],
      "objects": [{"type": "difference", "objects": [{"type": "mandelbulb", "iterations": 10)" +
                                            material + R"(},
        {"type": "box", "half_size": [2, 1, 2], "transform": {"position": [0, -1, 0]}}]}]})",
                                        "cut.json")),
        120, 68);
  };
  int red[2] = {0, 0};
  for (bool palette : {false, true}) {
    const Scene s = scene(palette);
    const Film film = render_frame(s, 0, RenderOptions{2, "scalar"});
    const std::string ref = film_pixel_hash(film);
    for (const std::string& target : available_simd_targets())
      EXPECT_EQ(film_pixel_hash(render_frame(s, 0, RenderOptions{2, target})), ref) << target;
    for (size_t i = 0; i < film.planes[Film::kR].size(); ++i)
      red[palette] += film.planes[Film::kR][i] > 2 * film.planes[Film::kG][i] &&
                      film.planes[Film::kR][i] > 2 * film.planes[Film::kB][i];
  }
  std::printf("difference's cut face at 120x68: %d period-1 (red) pixels with the palette, %d without\n",
              red[1], red[0]);
  EXPECT_GT(red[1], 800);
  EXPECT_EQ(red[0], 0);
}

// A palette a CSG node passes down reaches only the fractals with cycles: a clipped Mandelbox below it
// keeps its own colours, on every path.
TEST(Interior, AnInheritedPaletteLeavesFormulasWithoutCyclesAlone) {
  auto scene = [](const char* material) {
    return small(parse_scene(JsonDoc::parse_text(
                     std::string(R"({"camera": {"position": [0, -9, 2], "target": [0, 0, 0]},
      "objects": [{"type": "union", )") +
                         material + R"("objects": [
        {"type": "mandelbox", "iterations": 8, "clip": {"normal": [0, -1, 0]}}]}]})",
                     "inherit.json")),
                 96, 54);
  };
  const std::string plain = film_pixel_hash(render_frame(scene(""), 0, RenderOptions{2}));
  const Scene inherited = scene(R"("material": {"interior_palette": [[1, 0, 0]]}, )");
  EXPECT_EQ(film_pixel_hash(render_frame(inherited, 0, RenderOptions{2})), plain);
  EXPECT_EQ(film_pixel_hash(render_frame(inherited, 0, RenderOptions{2, "scalar"})), plain);
}

// What has no interior is refused, naming the field.
TEST(Interior, RefusesWhatHasNoInterior) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"type": "sphere", "interior": true})", "/objects/0/interior"},
      {R"({"type": "mandelbox", "interior": true})", "/objects/0/interior"},
      {R"({"type": "julia", "interior": true})", "/objects/0/interior"},
      {R"({"type": "hybrid", "sequence": [{"formula": "mandelbulb"}], "interior": true})",
       "/objects/0/interior"},
      {R"({"type": "mandelbulb", "interior": true, "interior_wall": 1})", "/objects/0/interior_wall"},
      {R"({"type": "mandelbulb", "clip": {"normal": [0, 0, 0]}})", "/objects/0/clip/normal"},
      {R"({"type": "mandelbulb", "material": {"interior_palette": [[1, 0]]}})",
       "/objects/0/material/interior_palette/0"},
      {R"({"type": "mandelbulb", "material": {"interior_palette": []}})",
       "/objects/0/material/interior_palette"},
      {R"({"type": "box", "material": {"interior_palette": [[1, 0, 0]]}})",
       "/objects/0/material/interior_palette"},
  };
  for (const auto& [object, pointer] : cases) {
    const std::string text = std::string(R"({"objects": [)") + object + "]}";
    try {
      parse_scene(JsonDoc::parse_text(text, "case.json"));
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput) << e.format();
      EXPECT_EQ(e.pointer(), pointer) << e.format();
    }
  }
}

}  // namespace
}  // namespace bulbfarm
