// find-zoom on random scenes from the render fuzzer's generator (issue 27: "find-zoom on any scene"): of the
// first N seeds whose scene has a fractal in view, how many get a plan, whether each plan passes `check`,
// and the coverage and coherence of every 10th frame of it (the aim: coverage 0.2-0.9, coherence below
// 0.65, as `look` measures them). A measurement, not a test: it prints what it finds.
//
//   bulbfarm_bench_find_zoom [--scenes 20] [--frames 60] [--depth 1e-4] [--threads 0]
//   bulbfarm_bench_find_zoom --print SEED     (the seed's scene, to look at or to run find-zoom on)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "base/error.h"
#include "base/measure.h"
#include "base/run_cli.h"
#include "fuzz/random_scene.h"
#include "renderer/image/look.h"
#include "renderer/render/renderer.h"
#include "renderer/timeline/timeline.h"
#include "renderer/zoom/find_zoom.h"

using namespace bulbfarm;

namespace {

struct Args {
  int scenes = 20;
  int frames = 60;
  double depth = 1e-4;
  int threads = 0;
  long long print = -1;
};

void add_options(CLI::App& app, Args& a) {
  app.add_option("--scenes", a.scenes, "Scenes with a fractal in view to try")
      ->capture_default_str()
      ->check(cli::kPositive);
  app.add_option("--frames", a.frames, "Frames of each zoom")->capture_default_str()->check(cli::kPositive);
  app.add_option("--depth", a.depth, "How deep each zoom goes (find-zoom --depth)")->capture_default_str();
  app.add_option("--threads", a.threads, "Render threads (0: all cores)")
      ->capture_default_str()
      ->check(cli::kNonNegative);
  app.add_option("--print", a.print, "Print the scene of this seed instead, to look at")
      ->check(cli::kNonNegative);
}

bool not_in_view(const std::string& message) {
  for (const char* m : {"no fractal in view", "no surface in view", "has no fractal", "inside a surface"})
    if (message.find(m) != std::string::npos) return true;
  return false;
}

void measure(const Args& a) {
  if (a.print >= 0) {
    fuzz::Choices choices(static_cast<uint64_t>(a.print));
    std::printf("%s\n", fuzz::random_timeline(choices).text.c_str());
    return;
  }
  std::printf("find-zoom on the render fuzzer's scenes: %d with a fractal in view, %d frames, depth %g\n",
              a.scenes, a.frames, a.depth);
  std::printf("%6s %8s %6s %14s %14s  %s\n", "seed", "plan s", "check", "coverage", "coherence max",
              "verdict");
  int counted = 0, planned = 0, checked = 0, within = 0, within_after_start = 0, skipped = 0, invalid = 0;
  double cov_lo = 1, cov_hi = 0, coh_hi = 0;
  for (uint64_t seed = 1; counted < a.scenes && seed < 100000; ++seed) {
    fuzz::Choices choices(seed);
    const fuzz::RandomTimeline input = fuzz::random_timeline(choices);
    if (!input.valid) {
      ++invalid;
      continue;
    }
    std::optional<Timeline> source;
    try {
      source = Timeline::from_text(input.text, "seed-" + std::to_string(seed) + ".json");
    } catch (const Error&) {
      ++invalid;
      continue;
    }
    ZoomPlanOptions o;
    o.frames = a.frames;
    o.depth = a.depth;
    o.threads = a.threads;
    ZoomPlanReport report;
    o.report = &report;
    const auto start = std::chrono::steady_clock::now();
    Json plan;
    try {
      plan = plan_zoom(*source, o);
    } catch (const Error& e) {
      if (not_in_view(e.what())) {
        ++skipped;
        continue;
      }
      ++counted;
      std::printf("%6llu %8.1f %6s %14s %14s  no plan: %s\n", static_cast<unsigned long long>(seed),
                  seconds_since(start), "-", "-", "-", e.what());
      continue;
    }
    ++counted;
    ++planned;
    const double plan_seconds = seconds_since(start);
    std::optional<Timeline> zoom;
    try {
      zoom = Timeline::from_text(plan.dump(), "plan.json");
      ++checked;
    } catch (const Error& e) {
      std::printf("%6llu %8.1f %6s %14s %14s  refused: %s\n", static_cast<unsigned long long>(seed),
                  plan_seconds, "no", "-", "-", e.what());
      continue;
    }
    double lo = 1, hi = 0, coh = 0, frame0 = 0;
    bool later_ok = true;  // frames 10, 20, ...: past the scene's own view
    for (int f = 0; f < a.frames; f += 10) {
      Scene s = zoom->evaluate(f);
      s.output.width = 160;
      s.output.height = 90;
      s.output.samples = 1;
      const FrameLook look = measure_look(render_frame(s, f, RenderOptions{a.threads}));
      if (f == 0) frame0 = look.coverage;
      if (f > 0) later_ok = later_ok && look.coverage >= 0.2 && look.coverage <= 0.9 && look.coherence < 0.65;
      lo = std::min(lo, look.coverage);
      hi = std::max(hi, look.coverage);
      coh = std::max(coh, look.coherence);
    }
    const bool ok = lo >= 0.2 && hi <= 0.9 && coh < 0.65;
    within += ok;
    within_after_start += later_ok;
    cov_lo = std::min(cov_lo, lo);
    cov_hi = std::max(cov_hi, hi);
    coh_hi = std::max(coh_hi, coh);
    char coverage[32];
    std::snprintf(coverage, sizeof coverage, "%.2f-%.2f", lo, hi);
    std::printf("%6llu %8.1f %6s %14s %14.2f  %s (search: %s, %d probes; frame 0: coverage %.2f%s)\n",
                static_cast<unsigned long long>(seed), plan_seconds, "ok", coverage, coh,
                ok ? "within" : "outside", report.watchable ? "watchable path" : "greedy fallback",
                report.probes, frame0, !ok && later_ok ? ", frames 10 on within" : "");
    std::fflush(stdout);
  }
  std::printf(
      "%d scenes with a fractal in view (%d seeds skipped: no fractal in view, or the camera inside a "
      "surface; %d invalid on purpose): %d "
      "planned, %d pass check, %d keep coverage in 0.2-0.9 and coherence below 0.65 on every 10th frame "
      "(%d on every 10th frame after frame 0, the scene's own view); coverage %.2f-%.2f, coherence at most "
      "%.2f\n",
      counted, skipped, invalid, planned, checked, within, within_after_start, cov_lo, cov_hi, coh_hi);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"find-zoom on the render fuzzer's random scenes (docs/zooms.md)", "bulbfarm_bench_find_zoom"};
  Args a;
  add_options(app, a);
  return cli::run_cli(app, argc, argv, "bulbfarm_bench_find_zoom --help", [&] { measure(a); });
}
