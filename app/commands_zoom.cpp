// `bulbfarm find-zoom` (plan a zoom path that keeps detail in view, renderer/zoom/find_zoom.h) and
// `bulbfarm look` (render a timeline's frames small and say what they look like, renderer/image/look.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "base/error.h"
#include "farm/files.h"
#include "renderer/image/look.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/limits.h"
#include "renderer/timeline/timeline.h"
#include "renderer/zoom/find_zoom.h"

namespace bulbfarm::cli {
namespace {

namespace fs = std::filesystem;

struct FindZoomArgs {
  std::string scene;
  std::string out;
  ZoomPlanOptions plan;
  bool force = false;
};

void run_find_zoom(FindZoomArgs a) {
  if (a.out.empty()) throw bad_input("find-zoom needs --out TIMELINE.json");
  if (fs::exists(a.out) && !a.force)
    throw bad_input(a.out + " exists", "choose another --out, or pass --force to replace it");
  const Timeline source = Timeline::load(a.scene);
  a.plan.progress = [](int level, int levels, const std::string& line) {
    std::fprintf(stderr, "find-zoom: level %d/%d: %s\n", level, levels, line.c_str());
  };
  ZoomPlanReport report;
  a.plan.report = &report;
  const Json plan = plan_zoom(source, a.plan);
  if (report.lowered_floor > 0)
    std::fprintf(stderr,
                 "find-zoom: render.epsilon_floor %g would flatten the last frames' detail; the timeline "
                 "sets it to %g\n",
                 report.scene_floor, report.lowered_floor);
  if (!report.watchable)
    std::fprintf(stderr,
                 "find-zoom: warning: no path keeps every level's view within coverage 0.22-0.88 and "
                 "coherence below 0.62 (%d views looked at); wrote each level's best region. Check it with "
                 "'bulbfarm look %s', or try another --seed\n",
                 report.probes, a.out.c_str());
  const std::string text = pretty_json(plan);
  try {  // what `check` would say of it: anything but ok is a bug of the finder
    (void)Timeline::from_text(text, a.out);
  } catch (const Error& e) {
    throw failure("the planned timeline does not pass its own check: " + std::string(e.what()),
                  "please report this with the scene and options");
  }
  farm::publish_file(a.out, text);  // temporary name, then rename: never half a timeline
  std::printf("wrote %s: %d frames, zoom %g, seed %llu\n", a.out.c_str(), a.plan.frames, a.plan.depth,
              static_cast<unsigned long long>(a.plan.seed));
}

struct LookArgs {
  std::string file;
  int every = 0;  // 0: about ten frames spread over the timeline
  int width = 640, height = 360;
  int samples = 0;
  int threads = 0;
};

// The frames `look` renders: every Nth from the first, and the last always (a zoom's end is where it goes
// wrong). The default spreads about ten over the timeline: a fixed 30 showed a 24-frame timeline's frame 0
// alone (issue 27).
std::vector<int> frames_to_look_at(const Timeline& timeline, int every) {
  const int first = timeline.first_frame(), last = timeline.last_frame();
  if (every <= 0) every = std::max(1, static_cast<int>(std::lround((last - first) / 9.0)));
  std::vector<int> frames;
  for (long long f = first; f <= last; f += every) frames.push_back(static_cast<int>(f));
  if (frames.back() != last) frames.push_back(last);
  return frames;
}

void run_look(const LookArgs& a) {
  const Timeline timeline = Timeline::load(a.file);
  std::printf("%6s %8s %8s %10s %11s %9s %6s %9s\n", "frame", "prec", "seconds", "DE/sample", "surface",
              "coverage", "dark", "coherence");
  double seconds = 0, worst_dark = 0, worst_coherence = 0, min_cov = 1, max_cov = 0;
  for (const int f : frames_to_look_at(timeline, a.every)) {
    Scene scene = timeline.evaluate(f);
    scene.output.width = a.width;
    scene.output.height = a.height;
    if (a.samples > 0) scene.output.samples = a.samples;
    RenderStats stats;
    const Film film = render_frame(scene, f, RenderOptions{a.threads}, &stats);
    const FrameLook look = measure_look(film);
    std::printf("%6d %8s %8.3f %10.1f %11.3g %9.3f %6.3f %9.3f\n", f, stats.precision.c_str(), stats.seconds,
                static_cast<double>(stats.de_evaluations) / static_cast<double>(stats.rays),
                stats.view_distance, look.coverage, look.dark_fraction, look.coherence);
    std::fflush(stdout);
    seconds += stats.seconds;
    worst_dark = std::max(worst_dark, look.dark_fraction);
    worst_coherence = std::max(worst_coherence, look.coherence);
    min_cov = std::min(min_cov, look.coverage);
    max_cov = std::max(max_cov, look.coverage);
  }
  std::printf(
      "render %.3f s in all; dark (display luminance < %.2f) at most %.3f; coherence at most %.3f; coverage "
      "%.3f-%.3f\n"
      "surface: the camera's distance to the nearest surface (the scene's DE at the eye; relative lengths "
      "are "
      "multiples of it); coverage: share of pixels on a surface; coherence: 1 where the luminance "
      "gradients all point one way (a plain edge), near 0 for detail\n",
      seconds, kDarkLuminance, worst_dark, worst_coherence, min_cov, max_cov);
}

}  // namespace

void add_zoom_commands(CLI::App& app) {
  auto fz = std::make_shared<FindZoomArgs>();
  CLI::App* find = app.add_subcommand("find-zoom", "Plan a zoom-in that keeps fine structure in view");
  find->add_option("scene", fz->scene, "Scene or timeline JSON (its first frame is the start view)")
      ->required();
  find->add_option("--depth", fz->plan.depth, "End distance / start distance, down to 1e-12")
      ->capture_default_str();
  find->add_option("--frames", fz->plan.frames, "Frames of the zoom (>= 2)")->capture_default_str();
  find->add_option("--seed", fz->plan.seed, "Seed for the candidate regions (same seed, same path)")
      ->capture_default_str();
  find->add_option("--step", fz->plan.step, "Zoom factor per planning level")->capture_default_str();
  find->add_option("--threads", fz->plan.threads, "Render threads for the probes; 0, the default: all cores")
      ->check(cli::kNonNegative);
  find->add_option("--out", fz->out, "The timeline to write")->required();
  find->add_flag("--force", fz->force, "Replace --out if it exists");
  find->add_flag("--allow-plain", fz->plan.allow_plain,
                 "Also zoom into spheres and boxes (default: fractal surfaces only)");
  find->callback([fz] { run_find_zoom(*fz); });

  auto lk = std::make_shared<LookArgs>();
  CLI::App* look = app.add_subcommand(
      "look", "Render every Nth frame small and print coverage, dark share, gradient coherence and timing");
  look->add_option("file", lk->file, "Scene or timeline JSON")->required();
  look->add_option("--every", lk->every,
                   "Every Nth frame, and the last (default: about ten frames spread over the timeline)")
      ->check(CLI::Range(1, 1000000));
  look->add_option("--width", lk->width, "Width")->capture_default_str()->check(CLI::Range(1, kMaxImageSide));
  look->add_option("--height", lk->height, "Height")
      ->capture_default_str()
      ->check(CLI::Range(1, kMaxImageSide));
  look->add_option("--samples", lk->samples, "Override output.samples (default: the scene's)")
      ->check(CLI::Range(1, kMaxSamples));
  look->add_option("--threads", lk->threads, "Render threads; 0, the default: all cores")
      ->check(cli::kNonNegative);
  look->callback([lk] { run_look(*lk); });
}

}  // namespace bulbfarm::cli
