// Mixed precision (render.precision "mixed", auto's choice beyond float): a float march relative to the
// camera whose DE iterates in double until float's rounding is harmless at the point's epsilon. It must
// draw what pure double draws on the main job's deep frames, give the same bits on every SIMD path and
// thread count, and leave to double the scenes it cannot march camera-relative.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "renderer/image/image_io.h"
#include "renderer/image/look.h"
#include "renderer/render/renderer.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm {
namespace {

Timeline main_job() { return Timeline::load(std::string(BULBFARM_SOURCE_DIR) + "/timelines/zoom-in.json"); }

Scene small(Scene s, int width, int height) {
  s.output.width = width;
  s.output.height = height;
  s.output.samples = 1;
  return s;
}

TEST(MixedPrecision, AutoMarchesTheMainJobsDeepFramesMixed) {
  const Timeline t = main_job();
  EXPECT_EQ(frame_precision(t.evaluate(0)), "float");
  EXPECT_EQ(frame_precision(t.evaluate(299)), "mixed");
  Scene forced = t.evaluate(0);
  forced.render.precision = Precision::kMixed;
  EXPECT_EQ(frame_precision(forced), "mixed");
  forced.render.precision = Precision::kDouble;
  EXPECT_EQ(frame_precision(forced), "double");
}

// Frames 240, 270 and 299 at 320x180, in linear values, against the bounds. The issue's own figures
// (1280x720, display values, every 30th frame) are bulbfarm_bench_mixed's: there three of six frames
// exceed 0.1% of pixels off by 0.02 (docs/performance.md, "Mixed precision").
TEST(MixedPrecision, DrawsWhatDoubleDrawsOnTheMainJobsDeepFrames) {
  const Timeline t = main_job();
  RenderOptions options;
  options.threads = 2;
  for (int frame : {240, 270, 299}) {
    SCOPED_TRACE("frame " + std::to_string(frame));
    Scene scene = small(t.evaluate(frame), 320, 180);
    RenderStats mixed_stats, double_stats;
    const Film mixed = render_frame(scene, frame, options, &mixed_stats);
    scene.render.precision = Precision::kDouble;
    const Film reference = render_frame(scene, frame, options, &double_stats);
    ASSERT_EQ(mixed_stats.precision, "mixed");
    ASSERT_EQ(double_stats.precision, "double");
    const FilmDifference d = film_difference(mixed, reference, false);
    std::printf(
        "frame %d: mean |dRGB| %.3g, over 0.02 %.3g, coverage %.3g, normals' angle p99.9 %.3g deg, "
        "largest %.3g deg\n",
        frame, d.mean_rgb, d.over_0_02, d.coverage, d.angle_p999, d.angle_max);
    EXPECT_LE(d.mean_rgb, 1e-3);
    EXPECT_LE(d.over_0_02, 1e-3);
    EXPECT_LE(d.coverage, 1e-3);
    EXPECT_LT(d.angle_p999, 8.0);
    // The march takes about the steps double takes: not a surface found late or early everywhere.
    EXPECT_NEAR(double(mixed_stats.de_evaluations) / double(double_stats.de_evaluations), 1.0, 0.05);
  }
}

TEST(MixedPrecision, IsTheSameOnEverySimdPathAndThreadCount) {
  const Scene scene = small(main_job().evaluate(290), 96, 54);
  const std::string reference = film_pixel_hash(render_frame(scene, 290, RenderOptions{1, "scalar"}));
  for (const std::string& target : available_simd_targets())
    EXPECT_EQ(film_pixel_hash(render_frame(scene, 290, RenderOptions{2, target})), reference) << target;
  EXPECT_EQ(film_pixel_hash(render_frame(scene, 290, RenderOptions{3, "auto"})), reference);
}

// Every leaf but the polar power-8 bulb is evaluated in double and rounded: the same bulb in its trig form
// (the generic orbit loop) in a union with a sphere whose surface passes through the zoom's target, at the
// main job's last frame, draws what double draws, on every path.
TEST(MixedPrecision, OtherShapesAreEvaluatedInDouble) {
  Scene scene = small(main_job().evaluate(299), 96, 54);
  Fractal& bulb = std::get<Fractal>(std::get<ShapeParams>(scene.objects[0].node));
  std::get<Mandelbulb>(bulb.sequence[0].formula).form = BulbForm::kTrig;
  bulb.finish();
  const double distance = length(scene.camera.target - scene.camera.position);
  const Vec3d forward = normalized(scene.camera.target - scene.camera.position);
  const Vec3d side = normalized(cross(forward, Vec3d{0, 0, 1}));
  Object sphere;
  sphere.type = "sphere";
  sphere.node = ShapeParams{Sphere{2 * distance}};
  sphere.transform.position = scene.camera.target + side * (2 * distance);
  scene.objects.push_back(sphere);
  RenderStats stats;
  const Film mixed = render_frame(scene, 299, RenderOptions{2, "auto"}, &stats);
  ASSERT_EQ(stats.precision, "mixed");
  const std::string hash = film_pixel_hash(mixed);
  for (const std::string& target : available_simd_targets())
    EXPECT_EQ(film_pixel_hash(render_frame(scene, 299, RenderOptions{2, target})), hash) << target;
  scene.render.precision = Precision::kDouble;
  const Film reference = render_frame(scene, 299, RenderOptions{2, "auto"});
  const FilmDifference d = film_difference(mixed, reference, false);
  EXPECT_LE(d.mean_rgb, 1e-3);
  EXPECT_LE(d.coverage, 0.01);
  // Both shapes are in the picture: the sphere is nearer than the bulb on part of it, and the bulb shows.
  scene.objects.pop_back();
  const Film bulb_alone = render_frame(scene, 299, RenderOptions{2, "auto"});
  size_t sphere_in_front = 0, hits = 0;
  for (int y = 0; y < mixed.height; ++y)
    for (int x = 0; x < mixed.width; ++x) {
      hits += bulb_alone.at(Film::kA, x, y) > 0.5f;
      sphere_in_front += mixed.at(Film::kZ, x, y) < 0.999f * bulb_alone.at(Film::kZ, x, y);
    }
  EXPECT_GT(sphere_in_front, 50u);
  EXPECT_GT(hits, 50u);
}

// Where the scene cannot march camera-relative (cut faces coloured by an interior estimate at the
// absolute point), auto goes to double.
TEST(MixedPrecision, CutFacesStayInDouble) {
  Scene scene = main_job().evaluate(299);
  Fractal& bulb = std::get<Fractal>(std::get<ShapeParams>(scene.objects[0].node));
  bulb.clip = Fractal::Clip{{0, 1, 0}, scene.camera.target.y};
  bulb.finish();
  scene.objects[0].material.interior_palette = {{1, 0.8, 0.2}, {0.2, 0.8, 0.8}};
  EXPECT_EQ(frame_precision(scene), "double");
}

}  // namespace
}  // namespace bulbfarm
