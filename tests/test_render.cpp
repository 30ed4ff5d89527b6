// Whole frames: normals on an analytic sphere, thread-count and SIMD-path invariance, and a pinned golden
// pixel hash that catches any change to what a frame looks like.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "renderer/image/image_io.h"
#include "renderer/render/kernels.h"
#include "renderer/render/renderer.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm {
namespace {

Scene small(Scene s, int w = 64, int h = 36) {
  s.output.width = w;
  s.output.height = h;
  return s;
}

Scene sphere_scene() {
  Scene s;
  Object o;
  o.type = "sphere";
  o.node = ShapeParams{Sphere{1}};
  o.transform.position = {0.2, -0.1, 0.3};
  s.objects.push_back(o);
  s.camera.position = {0.5, 0.4, -3};
  s.camera.target = {0.2, -0.1, 0.3};
  s.lights.push_back(Light{});
  return small(s, 96, 64);
}

Scene bulb_scene() {
  const Timeline t = Timeline::load(std::string(BULBFARM_SOURCE_DIR) + "/timelines/still.json");
  return t.evaluate(t.first_frame());
}

TEST(Render, NormalsAreExactOnAnAnalyticSphere) {
  const Scene s = sphere_scene();
  const Film film = render_frame(s, 0, RenderOptions{});
  int hits = 0;
  const double cx = 0.2, cy = -0.1, cz = 0.3;
  const double tan_half = std::tan(s.camera.fov * M_PI / 360);
  // Reconstruct each hit point from Z along the pixel-centre ray and compare the normal pass with the
  // analytic normal (p - c) / r.
  const double fx = cx - 0.5, fy = cy - 0.4, fz = cz + 3;
  const double fl = std::sqrt(fx * fx + fy * fy + fz * fz);
  const double f[3] = {fx / fl, fy / fl, fz / fl};
  const double up[3] = {0, 1, 0};
  double r[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
  const double rl = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  for (double& v : r) v /= rl;
  const double u[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
  double worst = 0;
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x) {
      const float z = film.at(Film::kZ, x, y);
      if (!std::isfinite(z)) continue;
      ++hits;
      const double px = (2 * (x + 0.5) / film.width - 1) * tan_half * film.width / film.height;
      const double py = (1 - 2 * (y + 0.5) / film.height) * tan_half;
      double d[3];
      for (int i = 0; i < 3; ++i) d[i] = f[i] + r[i] * px + u[i] * py;
      const double dl = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double p[3] = {0.5 + d[0] / dl * z, 0.4 + d[1] / dl * z, -3 + d[2] / dl * z};
      const double n[3] = {p[0] - cx, p[1] - cy, p[2] - cz};
      const double nl = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      // Hits stop on the epsilon surface: at most epsilon (one pixel footprint at detail 1) outside.
      const double eps = s.render.detail * z * 2 * tan_half / film.height;
      EXPECT_GE(nl, 1.0 - 1e-4) << "hit point inside the sphere at " << x << "," << y;
      EXPECT_LE(nl, 1.0 + 1.05 * eps) << "hit point beyond epsilon at " << x << "," << y;
      const double dotn = (n[0] * film.at(Film::kNX, x, y) + n[1] * film.at(Film::kNY, x, y) +
                           n[2] * film.at(Film::kNZ, x, y)) /
                          nl;
      worst = std::max(worst, 1 - dotn);
    }
  EXPECT_GT(hits, film.width * film.height / 5);
  EXPECT_LT(worst, 1e-4) << "normal pass deviates from the analytic normal";
}

TEST(Render, PixelsDoNotDependOnThreadCount) {
  Scene s = small(bulb_scene(), 80, 48);
  s.output.samples = 2;
  const std::string h1 = film_pixel_hash(render_frame(s, 3, RenderOptions{1, "auto"}));
  EXPECT_EQ(film_pixel_hash(render_frame(s, 3, RenderOptions{2, "auto"})), h1);
  EXPECT_EQ(film_pixel_hash(render_frame(s, 3, RenderOptions{7, "auto"})), h1);
}

TEST(Render, EverySimdPathGivesTheScalarPixels) {
  // 37x23: tiles, packets and groups of packets marching together all end part-full.
  std::vector<Scene> scenes = {small(bulb_scene(), 48, 32), sphere_scene(), small(bulb_scene(), 37, 23)};
  Scene dbl = small(bulb_scene(), 40, 24);
  dbl.render.precision = Precision::kDouble;
  scenes.push_back(dbl);
  Scene relaxed = small(bulb_scene(), 48, 32);  // the over-relaxed march's take-back path
  relaxed.render.relaxation = 1.3;
  scenes.push_back(relaxed);
  for (const Scene& s : scenes) {
    const std::string ref = film_pixel_hash(render_frame(s, 0, RenderOptions{2, "scalar"}));
    for (const std::string& target : available_simd_targets())
      EXPECT_EQ(film_pixel_hash(render_frame(s, 0, RenderOptions{2, target})), ref) << target;
  }
}

// Over-relaxation (Keinert et al.) takes longer steps and takes them back where the unbounding spheres do not
// overlap: fewer DE calls, the same silhouette up to pixels that graze the surface.
TEST(Render, OverRelaxationSavesStepsAndKeepsTheHits) {
  Scene plain = small(bulb_scene(), 128, 72);
  plain.output.samples = 1;
  Scene relaxed = plain;
  relaxed.render.relaxation = 1.3;
  RenderStats ps, rs;
  const Film a = render_frame(plain, 0, RenderOptions{2, "auto"}, &ps);
  const Film b = render_frame(relaxed, 0, RenderOptions{2, "auto"}, &rs);
  int hits = 0, changed = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const bool ha = std::isfinite(a.at(Film::kZ, x, y)), hb = std::isfinite(b.at(Film::kZ, x, y));
      hits += ha;
      changed += ha != hb;
    }
  EXPECT_GT(hits, a.width * a.height / 10);
  EXPECT_LE(changed, hits / 200) << "relaxation changed whether " << changed << " of " << hits
                                 << " pixels hit";
  EXPECT_LT(rs.de_evaluations, ps.de_evaluations) << "relaxed steps should need fewer DE calls";
}

TEST(Render, SamplesDependOnTheFrameNumberOnly) {
  Scene s = small(bulb_scene(), 32, 24);
  s.output.samples = 3;
  const std::string a = film_pixel_hash(render_frame(s, 1, RenderOptions{}));
  EXPECT_EQ(film_pixel_hash(render_frame(s, 1, RenderOptions{})), a) << "same frame, same pixels";
  EXPECT_NE(film_pixel_hash(render_frame(s, 2, RenderOptions{})), a) << "another frame draws other samples";
}

struct Ball {
  Vec3d c;
  double r;
};

// Spheres on a grid in the z = 0 plane, seen head-on; `grouped` puts them all under one union instead of
// side by side at the top level.
Scene balls_scene(const std::vector<Ball>& balls, bool grouped) {
  Scene s;
  std::vector<Object> objects;
  for (const Ball& b : balls) {
    Object o;
    o.type = "sphere";
    o.node = ShapeParams{Sphere{b.r}};
    o.transform.position = b.c;
    objects.push_back(o);
  }
  if (grouped) {
    Object u;
    u.type = "union";
    Csg c;
    c.children = std::move(objects);
    u.node = std::move(c);
    s.objects = {u};
  } else {
    s.objects = std::move(objects);
  }
  s.camera.position = {0, 0, -5};
  s.camera.target = {0, 0, 0};
  Light l;
  l.shadows = false;
  s.lights.push_back(l);
  s.render.ao_samples = 0;
  return small(s, 120, 80);
}

std::vector<Ball> ball_grid(int columns, int rows, double spacing, double r) {
  std::vector<Ball> out;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i)
      out.push_back({{(i - (columns - 1) / 2.0) * spacing, (j - (rows - 1) / 2.0) * spacing, 0}, r});
  return out;
}

// Every pixel-centre ray that enters a sphere hits, on the epsilon surface of the nearest sphere (as in
// NormalsAreExactOnAnAnalyticSphere); every ray that stays clear of all of them by more than epsilon misses.
// Rays that pass within epsilon of a sphere without entering it may go either way and are only checked if
// they hit.
void expect_analytic_balls(const Scene& s, const Film& film, const std::vector<Ball>& balls) {
  const double tan_half = std::tan(s.camera.fov * M_PI / 360);
  const double aspect = static_cast<double>(film.width) / film.height;
  const double pixel_angle = 2 * tan_half / film.height;
  int hits = 0, misses = 0, wrong = 0;
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x) {
      // The camera looks down +z from (0, 0, -5) with y up, so right is -x (cross(forward, up)).
      const double u = (2 * (x + 0.5) / film.width - 1) * tan_half * aspect;
      const double v = (1 - 2 * (y + 0.5) / film.height) * tan_half;
      const double len = std::sqrt(u * u + v * v + 1);
      const Vec3d d{-u / len, v / len, 1 / len}, o = s.camera.position;
      bool enters = false, near = false;
      for (const Ball& b : balls) {
        const Vec3d oc{o.x - b.c.x, o.y - b.c.y, o.z - b.c.z};
        const double along = -(oc.x * d.x + oc.y * d.y + oc.z * d.z);
        const double gap = std::sqrt(std::max(oc.x * oc.x + oc.y * oc.y + oc.z * oc.z - along * along, 0.0));
        enters = enters || gap < b.r;
        near = near || gap < b.r + 1.5 * s.render.detail * along * pixel_angle;
      }
      const float z = film.at(Film::kZ, x, y);
      if (!std::isfinite(z)) {
        if (enters) ++wrong;
        continue;
      }
      if (!near) ++wrong;
      if (enters) ++hits;
      double surface = std::numeric_limits<double>::infinity();
      const Vec3d p{o.x + d.x * z, o.y + d.y * z, o.z + d.z * z};
      for (const Ball& b : balls)
        surface = std::min(surface, std::hypot(p.x - b.c.x, p.y - b.c.y, p.z - b.c.z) - b.r);
      const double eps = s.render.detail * z * pixel_angle;
      if (surface < -1e-4 || surface > 1.05 * eps) ++wrong;
    }
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x) misses += !std::isfinite(film.at(Film::kZ, x, y));
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 1000);
  EXPECT_EQ(wrong, 0) << "of " << hits << " rays that enter a sphere and " << misses << " misses";
}

// 17 objects side by side once overran the CSG evaluation's 16 entries, and crashed the renderer; any count
// and fan-out that fits in memory must render what the spheres analytically look like, on every SIMD path.
TEST(Render, ManyObjectsRenderTheirAnalyticSilhouettesOnEveryPath) {
  const std::vector<Ball> seventeen = ball_grid(17, 1, 0.22, 0.1);
  const std::vector<Ball> two_hundred = ball_grid(20, 10, 0.2, 0.08);
  const std::vector<Ball> forty = ball_grid(8, 5, 0.4, 0.15);
  for (const auto& [balls, grouped] : {std::pair{seventeen, false}, std::pair{two_hundred, false},
                                       std::pair{forty, true}, std::pair{two_hundred, true}}) {
    const Scene s = balls_scene(balls, grouped);
    const Film film = render_frame(s, 0, RenderOptions{2, "scalar"});
    SCOPED_TRACE(std::to_string(balls.size()) + (grouped ? " in one union" : " side by side"));
    expect_analytic_balls(s, film, balls);
    const std::string ref = film_pixel_hash(film);
    for (const std::string& target : available_simd_targets())
      EXPECT_EQ(film_pixel_hash(render_frame(s, 0, RenderOptions{2, target})), ref) << target;
  }
}

// Found by the render fuzzer (fuzz/render_input.h). Every pass of every pixel must be a value: no NaN, Z a
// distance >= 0 or +inf, colour >= 0, on every path.
void expect_a_picture(const Scene& s) {
  for (const std::string& target : available_simd_targets()) {
    const Film film = render_frame(s, 0, RenderOptions{1, target});
    for (int c = 0; c < Film::kChannelCount; ++c)
      for (int y = 0; y < film.height && film.has(static_cast<Film::Channel>(c)); ++y)
        for (int x = 0; x < film.width; ++x) {
          const float v = film.at(static_cast<Film::Channel>(c), x, y);
          ASSERT_TRUE(c == Film::kZ ? v >= 0 : std::isfinite(v) && (c > Film::kB || v >= 0))
              << Film::kChannels[c] << " = " << v << " at (" << x << ", " << y << ") on " << target;
        }
  }
}

// At power 33.7 the escaping iterate, (just under the bailout 4.2)^33.7, squares past float's range: the DE
// was inf / inf = NaN there, and the normals and colours of the pixels around it NaN too.
TEST(Render, HighPowerBulbsWhoseLastIterateOverflowsStayFinite) {
  for (const auto& [power, bailout, form] :
       {std::tuple{33.7, 4.2, BulbForm::kTrig}, std::tuple{64.0, 2.0, BulbForm::kPolynomial},
        std::tuple{8.0, 1e6, BulbForm::kPolynomial}, std::tuple{12.5, 1e3, BulbForm::kTrig}}) {
    Scene s = small(sphere_scene(), 24, 16);
    Mandelbulb b;
    b.power = power;
    b.form = form;
    s.objects[0].node = ShapeParams{make_fractal(b, 6, bailout)};
    s.render.precision = Precision::kFloat;
    SCOPED_TRACE("power " + std::to_string(power) + ", bailout " + std::to_string(bailout));
    expect_a_picture(s);
  }
}

// From a camera inside a surface the march hits at t = 0 and the refinement stepped backwards: Z was < 0.
TEST(Render, ACameraInsideASurfaceSeesItAtDistanceZeroNotBehindIt) {
  Scene s = small(sphere_scene(), 16, 12);
  s.camera.position = s.camera.target;  // the centre of the sphere
  s.camera.position.z -= 0.01;
  expect_a_picture(s);
}

// The golden frame. If a deliberate change to rendering alters it, re-pin the hash in the same commit and
// say why in the message; an accidental change is a regression.
TEST(Render, GoldenFrameHashIsPinned) {
  Scene s = small(bulb_scene(), 64, 36);
  s.output.samples = 2;
  const Film film = render_frame(s, 0, RenderOptions{2, "scalar"});
  EXPECT_EQ(film_pixel_hash(film), "91E51616960A829A442521391E8197ACA240CBDB");
  // What the default EXR stores of it (R, G, B, A and Z since pixel hash version 3): the hash a job's
  // record holds.
  EXPECT_EQ(film_pixel_hash(film, exr_layout(film, ExrSettings{})),
            "F8E990C65EEF9C27857EBF66D5AED4D2909DA92C");
}

}  // namespace
}  // namespace bulbfarm
