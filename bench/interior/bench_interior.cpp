// bulbfarm_bench_interior: what a frame inside the bulb costs (timelines/inside-flight.json, "interior":
// true) against the main job's float frames (timelines/zoom-in.json before its switch to double), at the
// same size and in one run, frames alternated. Prints each frame's time, DE evaluations per sample and
// iterations per evaluation, and the ratio of the medians. Not a test.
//   bulbfarm_bench_interior [--every N] [--threads N] [--samples N] [--repetitions N]
// Defaults: every 30th frame, 2 threads, each timeline's own samples, best of 1.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "base/measure.h"
#include "base/run_cli.h"
#include "renderer/render/renderer.h"
#include "renderer/timeline/timeline.h"

namespace {

using namespace bulbfarm;

struct Measured {
  double seconds = 1e300;
  RenderStats stats;
};

Measured measure(const Scene& scene, int frame, int threads, int repetitions) {
  Measured best;
  for (int r = 0; r < repetitions; ++r) {
    RenderStats stats;
    const auto start = std::chrono::steady_clock::now();
    render_frame(scene, frame, RenderOptions(threads), &stats);
    const double s = seconds_since(start);
    if (s < best.seconds) best = {s, stats};
  }
  return best;
}

void print(const char* what, int frame, const Measured& m) {
  const double rays = static_cast<double>(m.stats.rays);
  std::printf("  %-13s frame %3d  %6.3f s  %-6s  %6.1f DE per sample  %5.1f iterations per DE\n", what, frame,
              m.seconds, m.stats.precision.c_str(), static_cast<double>(m.stats.de_evaluations) / rays,
              static_cast<double>(m.stats.de_iterations) / static_cast<double>(m.stats.de_evaluations));
}

}  // namespace

int main(int argc, char** argv) {
  int every = 30, threads = 2, samples = 0, repetitions = 1;
  std::string root = ".";
  CLI::App app{"A frame inside the bulb against the main job's float frames", "bulbfarm_bench_interior"};
  app.add_option("--every", every, "Every Nth frame of each timeline")
      ->capture_default_str()
      ->check(cli::kPositive);
  app.add_option("--threads", threads, "Render threads")->capture_default_str()->check(cli::kPositive);
  app.add_option("--samples", samples, "Samples per pixel for both (0: each timeline's own)")
      ->capture_default_str()
      ->check(cli::kNonNegative);
  app.add_option("--repetitions", repetitions, "Renders per frame (best)")
      ->capture_default_str()
      ->check(cli::kPositive);
  app.add_option("--root", root, "The source tree (where timelines/ is)")->capture_default_str();
  return cli::run_cli(app, argc, argv, "bulbfarm_bench_interior --help", [&] {
    const Timeline flight = Timeline::load(root + "/timelines/inside-flight.json");
    const Timeline main_job = Timeline::load(root + "/timelines/zoom-in.json");
    auto scene_of = [&](const Timeline& t, int frame) {
      Scene s = t.evaluate(frame);
      s.output.width = 1280;
      s.output.height = 720;
      if (samples > 0) s.output.samples = samples;
      return s;
    };
    std::printf("bulbfarm_bench_interior: 1280x720, %d threads, every %d frames, %s samples, best of %d\n",
                threads, every, samples > 0 ? std::to_string(samples).c_str() : "each timeline's",
                repetitions);
    std::vector<double> inside, outside;
    for (int k = 0;; ++k) {
      const int f_in = flight.first_frame() + k * every, f_out = main_job.first_frame() + k * every;
      const bool more_in = f_in <= flight.last_frame();
      const Scene out_scene = scene_of(main_job, std::min(f_out, main_job.last_frame()));
      const bool more_out = f_out <= main_job.last_frame() && !renders_in_double(out_scene);
      if (!more_in && !more_out) break;
      if (more_in) {
        const Measured m = measure(scene_of(flight, f_in), f_in, threads, repetitions);
        inside.push_back(m.seconds);
        print("inside-flight", f_in, m);
      }
      if (more_out) {
        const Measured m = measure(out_scene, f_out, threads, repetitions);
        outside.push_back(m.seconds);
        print("zoom-in", f_out, m);
      }
    }
    const double a = median(inside), b = median(outside);
    std::printf(
        "median inside-flight frame %.3f s, median float frame of the main job %.3f s: %.2fx (target <= "
        "3x)\n",
        a, b, a / b);
    return 0;
  });
}
