// Deep zooms keep their look: frames of a log-linear zoom at depths 1, 1e-3 and 1e-6 of the start distance
// render a surface (coverage within bounds, the centre pixel on the zoom target at the zoom distance), agree
// with a double-precision reference render, and show no blocks of identical depth (the artefact of running
// out of float precision).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "renderer/render/renderer.h"
#include "renderer/scene/timeline.h"

namespace bulbfarm {
namespace {

// The zoom of timelines/zoom-in.json (target and direction found by marching a double-precision ray to
// the power-8 bulb's surface), but to 1e-6 in six frames: frame k is at depth 10^-k.
const char* kDeepZoom = R"({
  "version": 1,
  "output": {"width": 64, "height": 36, "samples": 1, "fps": 30, "frames": [0, 6]},
  "camera": {"position": [3.3949, -3.0997, 1.9426], "target": [0, 0, 0], "up": [0, 0, 1], "fov": 40},
  "objects": [{"type": "mandelbulb", "power": 8, "iterations": 10}],
  "lights": [{"type": "directional", "direction": [-1, 3, -3], "intensity": 2.5, "shadows": true}],
  "render": {"max_steps": 400, "max_distance": 20, "ao_samples": 2},
  "zoom": {
    "target": [0.68461103023475256, -0.62507963630129582, 0.35183690905083287],
    "direction": [0.6775704815228546, -0.61865130921651945, 0.39770441306776261],
    "start_distance": 4, "end_distance": 4e-6
  },
  "tracks": [{"path": "/objects/0/iterations", "keys": [{"frame": 0, "value": 10}, {"frame": 6, "value": 22}]}]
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

TEST(DeepZoom, SurfaceKeepsItsLookDownTo1e6) {
  const Timeline timeline = Timeline::from_text(kDeepZoom, "deep-zoom.json");
  RenderOptions options;
  options.threads = 2;
  for (int frame : {0, 3, 6}) {
    SCOPED_TRACE("depth 1e-" + std::to_string(frame));
    Scene scene = timeline.evaluate(frame);
    const double distance = 4 * std::pow(10.0, -frame);
    const Film film = render_frame(scene, frame, options);
    scene.render.precision = Precision::kDouble;
    const Film reference = render_frame(scene, frame, options);
    const Coverage c = measure(film), r = measure(reference);

    // A surface, and the centre pixel's hit near the zoom target: not beyond it, and not far before it (at
    // 64x36 a pixel's cone is wide enough to touch relief in front of the target).
    EXPECT_GE(c.hit_fraction, frame == 0 ? 0.05 : 0.25);
    EXPECT_LE(c.hit_fraction, frame == 0 ? 0.6 : 1.0);
    EXPECT_GT(c.centre_alpha, 0.5f);
    EXPECT_GT(c.centre_z, 0.4 * distance);
    EXPECT_LT(c.centre_z, 1.05 * distance);

    // The same picture as the double-precision reference.
    EXPECT_NEAR(c.hit_fraction, r.hit_fraction, 0.03);
    size_t coverage_mismatch = 0, compared = 0;
    std::vector<double> depth_error;
    for (int y = 0; y < film.height; ++y) {
      for (int x = 0; x < film.width; ++x) {
        const bool a = film.at(Film::kA, x, y) > 0.5f, b = reference.at(Film::kA, x, y) > 0.5f;
        ++compared;
        coverage_mismatch += a != b;
        if (a && b) {
          const double za = film.at(Film::kZ, x, y), zb = reference.at(Film::kZ, x, y);
          depth_error.push_back(std::fabs(za - zb) / zb);
        }
      }
    }
    EXPECT_LE(double(coverage_mismatch) / compared, 0.03);
    ASSERT_FALSE(depth_error.empty());
    std::sort(depth_error.begin(), depth_error.end());
    EXPECT_LT(depth_error[depth_error.size() * 95 / 100], 0.02);

    // No blocks: neighbouring pixels almost never land on exactly the same depth.
    EXPECT_LT(c.equal_depth_neighbours, 0.05);
  }
}

}  // namespace
}  // namespace bulbfarm
