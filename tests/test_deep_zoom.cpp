// Deep zooms keep their look: frames of a log-linear zoom from 4 down to 4e-6 render a surface (coverage
// within bounds, the centre pixel on the zoom target at the zoom distance) with no blocks of identical depth
// (the artefact of running out of float precision). Automatic precision is float until the renderer's own
// rule (renders_in_double) says the zoom needs more, and then mixed (tests/test_mixed_precision.cpp) to the
// end; the frames drawn in float, the deepest of them included, must agree with a double-precision render
// of the same frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "renderer/render/renderer.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm {
namespace {

// The zoom of timelines/zoom-in.json (target and direction found by marching a double-precision ray to
// the power-8 bulb's surface), but to 1e-6 in twelve frames: frame k is at depth 10^(-k/2), fine enough
// steps that the deepest float frame is close to where float stops being enough.
const char* kDeepZoom = R"({
  "version": 1,
  "output": {"width": 64, "height": 36, "samples": 1, "fps": 30, "frames": [0, 12]},
  "camera": {"position": [3.3949, -3.0997, 1.9426], "target": [0, 0, 0], "up": [0, 0, 1], "fov": 40},
  "objects": [{"type": "mandelbulb", "power": 8, "iterations": 10}],
  "lights": [{"type": "directional", "direction": [-1, 3, -3], "intensity": 2.5, "shadows": true}],
  "render": {"max_steps": 400, "max_distance": 20, "ao_samples": 2},
  "zoom": {
    "target": [0.68461103023475256, -0.62507963630129582, 0.35183690905083287],
    "direction": [0.6775704815228546, -0.61865130921651945, 0.39770441306776261],
    "start_distance": 4, "end_distance": 4e-6
  },
  "tracks": [{"path": "/objects/0/iterations", "keys": [{"frame": 0, "value": 10}, {"frame": 12, "value": 22}]}]
})";

struct Coverage {
  double hit_fraction = 0;
  float centre_alpha = 0;
  float centre_z = 0;
  double equal_depth_neighbours = 0;  // of horizontally adjacent pixel pairs that both hit
};

Coverage measure(const Film& film) {
  Coverage c;
  size_t hits = 0, pairs = 0, equal = 0;
  for (int y = 0; y < film.height; ++y) {
    for (int x = 0; x < film.width; ++x) {
      const bool hit = film.at(Film::kA, x, y) > 0.5f;
      hits += hit;
      if (x + 1 < film.width && hit && film.at(Film::kA, x + 1, y) > 0.5f) {
        ++pairs;
        equal += film.at(Film::kZ, x, y) == film.at(Film::kZ, x + 1, y);
      }
    }
  }
  c.hit_fraction = double(hits) / (film.width * film.height);
  c.equal_depth_neighbours = pairs ? double(equal) / pairs : 0;
  c.centre_alpha = film.at(Film::kA, film.width / 2, film.height / 2);
  c.centre_z = film.at(Film::kZ, film.width / 2, film.height / 2);
  return c;
}

constexpr int kLastFrame = 12;

double depth_of(int frame) { return std::pow(10.0, -frame / 2.0); }

std::string depth_name(int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame %d, depth %.3g", frame, depth_of(frame));
  return name;
}

// Pixels that are surface in one film and not the other, and the 95th percentile of the relative depth
// difference where both are surface.
struct Agreement {
  double coverage_mismatch = 0;
  double depth_error_p95 = 0;
};

Agreement compare(const Film& film, const Film& reference) {
  size_t mismatch = 0;
  std::vector<double> depth_error;
  for (int y = 0; y < film.height; ++y) {
    for (int x = 0; x < film.width; ++x) {
      const bool a = film.at(Film::kA, x, y) > 0.5f, b = reference.at(Film::kA, x, y) > 0.5f;
      mismatch += a != b;
      if (a && b) {
        const double za = film.at(Film::kZ, x, y), zb = reference.at(Film::kZ, x, y);
        depth_error.push_back(std::fabs(za - zb) / zb);
      }
    }
  }
  Agreement g;
  g.coverage_mismatch = double(mismatch) / (film.width * film.height);
  std::sort(depth_error.begin(), depth_error.end());
  g.depth_error_p95 = depth_error.empty() ? 1.0 : depth_error[depth_error.size() * 95 / 100];
  return g;
}

// The renderer's rule, frame by frame: float from the start, double from some depth on and for every frame
// deeper than that (the rule depends on depth, so it switches once).
int deepest_float_frame(const Timeline& timeline) {
  int deepest = -1;
  for (int frame = 0; frame <= kLastFrame; ++frame) {
    const bool in_double = renders_in_double(timeline.evaluate(frame));
    if (!in_double) {
      EXPECT_EQ(deepest, frame - 1) << "float again after double at " << depth_name(frame);
      deepest = frame;
    }
  }
  return deepest;
}

TEST(DeepZoom, AutomaticPrecisionIsFloatUntilTheZoomNeedsDouble) {
  const Timeline timeline = Timeline::from_text(kDeepZoom, "deep-zoom.json");
  const int deepest = deepest_float_frame(timeline);
  // Float carries the zoom to 1e-3 at least (most of a zoom's frames render at float's speed), and a zoom
  // to 1e-6 ends in double.
  EXPECT_GE(deepest, 6);
  EXPECT_LT(deepest, kLastFrame);
  EXPECT_FALSE(renders_in_double(timeline.evaluate(0)));
  EXPECT_TRUE(renders_in_double(timeline.evaluate(kLastFrame)));
}

TEST(DeepZoom, SurfaceKeepsItsLookDownTo1e6) {
  const Timeline timeline = Timeline::from_text(kDeepZoom, "deep-zoom.json");
  const int deepest = deepest_float_frame(timeline);
  ASSERT_GT(deepest, 0);
  RenderOptions options;
  options.threads = 2;
  for (int frame : {0, deepest, kLastFrame}) {
    SCOPED_TRACE(depth_name(frame));
    Scene scene = timeline.evaluate(frame);
    const double distance = 4 * depth_of(frame);
    RenderStats stats;
    const Film film = render_frame(scene, frame, options, &stats);
    const Coverage c = measure(film);

    // A surface, and the centre pixel's hit near the zoom target: not beyond it, and not far before it (at
    // 64x36 a pixel's cone is wide enough to touch relief in front of the target).
    EXPECT_GE(c.hit_fraction, frame == 0 ? 0.05 : 0.25);
    EXPECT_LE(c.hit_fraction, frame == 0 ? 0.6 : 1.0);
    EXPECT_GT(c.centre_alpha, 0.5f);
    EXPECT_GT(c.centre_z, 0.4 * distance);
    EXPECT_LT(c.centre_z, 1.05 * distance);
    // No blocks: neighbouring pixels almost never land on exactly the same depth.
    EXPECT_LT(c.equal_depth_neighbours, 0.05);

    // Auto draws in the precision the rule names; where that is float, a double-precision render of the
    // same frame must show the same picture.
    const bool in_double = frame > deepest;
    ASSERT_EQ(stats.precision, in_double ? "mixed" : "float");
    if (in_double) continue;
    scene.render.precision = Precision::kDouble;
    RenderStats reference_stats;
    const Film reference = render_frame(scene, frame, options, &reference_stats);
    ASSERT_EQ(reference_stats.precision, "double");
    const Agreement g = compare(film, reference);
    EXPECT_NEAR(c.hit_fraction, measure(reference).hit_fraction, 0.03);
    EXPECT_LE(g.coverage_mismatch, 0.03);
    EXPECT_LT(g.depth_error_p95, 0.02);
  }
}

}  // namespace
}  // namespace bulbfarm
