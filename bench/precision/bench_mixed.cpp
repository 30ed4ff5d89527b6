// bulbfarm_bench_mixed: mixed precision (render.precision "mixed", auto's choice past float) against pure
// double on every Nth frame of the main job (timelines/zoom-in.json) that needs more than float, at
// 1280x720 with the timeline's samples, and what a DE evaluation costs in each against the float frames
// before them, in one run with the frames alternated. Prints per frame: the time and DE evaluations of
// each, mean |dRGB| and the share of pixels off by more than 0.02 in display values (the PNG's, before
// 8-bit rounding), the share of pixels hit in one and not the other, and the angle between the normals
// where both hit one sheet (99.9th percentile and largest). Not a test.
//   bulbfarm_bench_mixed [--every N] [--threads N] [--repetitions N] [--out DIR]
// --out writes each compared frame's two PNGs (mixed-NNN.png, double-NNN.png) for a contact sheet.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/measure.h"
#include "base/run_cli.h"
#include "renderer/image/image_io.h"
#include "renderer/image/look.h"
#include "renderer/render/renderer.h"
#include "renderer/timeline/timeline.h"

namespace {

using namespace bulbfarm;

struct Measured {
  double seconds = 1e300;
  RenderStats stats;
  Film film;
  double per_de() const { return seconds / static_cast<double>(stats.de_evaluations); }
};

Measured measure(const Scene& scene, int frame, int threads, int repetitions) {
  Measured best;
  for (int r = 0; r < repetitions; ++r) {
    RenderStats stats;
    const auto start = std::chrono::steady_clock::now();
    Film film = render_frame(scene, frame, RenderOptions(threads), &stats);
    const double s = seconds_since(start);
    if (s < best.seconds) best = {s, stats, std::move(film)};
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  int every = 30, threads = 2, repetitions = 1;
  std::string root = ".", out;
  CLI::App app{"Mixed precision against double on the main job's deep frames", "bulbfarm_bench_mixed"};
  app.add_option("--every", every, "Every Nth frame")->capture_default_str()->check(cli::kPositive);
  app.add_option("--threads", threads, "Render threads")->capture_default_str()->check(cli::kPositive);
  app.add_option("--repetitions", repetitions, "Renders per frame and precision (best)")
      ->capture_default_str()
      ->check(cli::kPositive);
  app.add_option("--root", root, "The source tree (where timelines/ is)")->capture_default_str();
  app.add_option("--out", out, "Directory for each compared frame's two PNGs");
  return cli::run_cli(app, argc, argv, "bulbfarm_bench_mixed --help", [&] {
    const Timeline main_job = Timeline::load(root + "/timelines/zoom-in.json");
    if (!out.empty()) std::filesystem::create_directories(out);
    auto scene_of = [&](int frame) {
      Scene s = main_job.evaluate(frame);
      s.output.width = 1280;
      s.output.height = 720;
      return s;
    };
    int first_deep = main_job.first_frame();
    while (first_deep <= main_job.last_frame() && !renders_in_double(scene_of(first_deep))) ++first_deep;
    std::printf("bulbfarm_bench_mixed: 1280x720, %d threads, best of %d; float up to frame %d\n", threads,
                repetitions, first_deep - 1);
    std::vector<int> deep, shallow;
    for (int f = first_deep; f <= main_job.last_frame(); f += every) deep.push_back(f);
    if (deep.back() != main_job.last_frame()) deep.push_back(main_job.last_frame());
    for (int f = main_job.first_frame(); f < first_deep; f += every) shallow.push_back(f);

    // What float itself differs by where the rule still keeps it: the last float frame against double.
    {
      const int f = first_deep - 1;
      Scene scene = scene_of(f);
      const Measured fl = measure(scene, f, threads, 1);
      scene.render.precision = Precision::kDouble;
      const Measured dbl = measure(scene, f, threads, 1);
      const FilmDifference d = film_difference(fl.film, dbl.film, true);
      std::printf(
          "the last float frame, %d, against double: mean |dRGB| %.2e, %.4f%% off by > 0.02, "
          "coverage %.4f%%, normals p99.9 %.3f°, largest %.1f°\n",
          f, d.mean_rgb, 100 * d.over_0_02, 100 * d.coverage, d.angle_p999, d.angle_max);
    }
    std::vector<double> float_per_de, mixed_per_de, double_per_de, speedup;
    FilmDifference worst;
    std::printf("%5s %8s %8s %7s %7s %10s %10s %9s %10s %10s\n", "frame", "mixed s", "double s", "DE m/d",
                "speedup", "mean dRGB", ">0.02", "coverage", "angle p999", "angle max");
    for (size_t k = 0; k < std::max(deep.size(), shallow.size()); ++k) {
      if (k < shallow.size()) {  // alternated with the deep frames, so both see the same machine
        const Measured m = measure(scene_of(shallow[k]), shallow[k], threads, repetitions);
        float_per_de.push_back(m.per_de());
      }
      if (k >= deep.size()) continue;
      const int f = deep[k];
      Scene scene = scene_of(f);
      const Measured mixed = measure(scene, f, threads, repetitions);
      scene.render.precision = Precision::kDouble;
      const Measured dbl = measure(scene, f, threads, repetitions);
      if (mixed.stats.precision != "mixed" || dbl.stats.precision != "double")
        throw failure("frame " + std::to_string(f) + " rendered " + mixed.stats.precision + " and " +
                      dbl.stats.precision + ", not mixed and double");
      mixed_per_de.push_back(mixed.per_de());
      double_per_de.push_back(dbl.per_de());
      speedup.push_back(dbl.seconds / mixed.seconds);
      const FilmDifference d = film_difference(mixed.film, dbl.film, true);
      worst.mean_rgb = std::max(worst.mean_rgb, d.mean_rgb);
      worst.over_0_02 = std::max(worst.over_0_02, d.over_0_02);
      worst.coverage = std::max(worst.coverage, d.coverage);
      worst.angle_p999 = std::max(worst.angle_p999, d.angle_p999);
      worst.angle_max = std::max(worst.angle_max, d.angle_max);
      std::printf(
          "%5d %8.3f %8.3f %7.4f %6.2fx %10.2e %9.4f%% %8.4f%% %9.3f° %9.1f°\n", f, mixed.seconds,
          dbl.seconds,
          static_cast<double>(mixed.stats.de_evaluations) / static_cast<double>(dbl.stats.de_evaluations),
          dbl.seconds / mixed.seconds, d.mean_rgb, 100 * d.over_0_02, 100 * d.coverage, d.angle_p999,
          d.angle_max);
      if (!out.empty()) {
        char name[64];
        std::snprintf(name, sizeof name, "/mixed-%03d.png", f);
        write_png(mixed.film, {}, out + name);
        std::snprintf(name, sizeof name, "/double-%03d.png", f);
        write_png(dbl.film, {}, out + name);
      }
    }
    const double fl = median(float_per_de), mx = median(mixed_per_de), db = median(double_per_de);
    std::printf(
        "worst frame: mean |dRGB| %.2e (target <= 1e-3), %.4f%% of pixels off by > 0.02 (target <= "
        "0.1%%), coverage %.4f%%, normals p99.9 %.3f°, largest %.1f°\n",
        worst.mean_rgb, 100 * worst.over_0_02, 100 * worst.coverage, worst.angle_p999, worst.angle_max);
    std::printf(
        "time per DE evaluation (medians over frames): float %.1f ns, mixed %.1f ns, double %.1f ns\n",
        fl * 1e9, mx * 1e9, db * 1e9);
    std::printf(
        "mixed / float %.2fx (target <= 1.3x), double / float %.2fx; double / mixed frame time %.2fx\n",
        mx / fl, db / fl, median(speedup));
    return 0;
  });
}
