// bulbfarm_bench_display_lut: the PNG's display tables (renderer/image/display_lut.h) against the exact
// OCIO processor on a timeline's frames: code values off per frame, and write_png's time both ways. The
// figures behind output.display_transform's default (docs/performance.md, "What a frame's bookkeeping
// costs"). Not a test.
//   bulbfarm_bench_display_lut [--scene FILE] [--every N] [--threads N] [--repetitions N] [--dir DIR]
// Defaults: timelines/zoom-in.json at its own size, every 10th frame, 2 threads, best of 3, $TMPDIR.
#include <OpenColorIO/OpenColorIO.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "base/error.h"
#include "bench/output/bench_args.h"
#include "bench/output/output_floor.h"
#include "renderer/image/display_lut.h"
#include "renderer/image/image_io.h"
#include "renderer/render/renderer.h"
#include "renderer/timeline/timeline.h"

namespace {

using namespace bulbfarm;
namespace OCIO = OCIO_NAMESPACE;

}  // namespace

int main(int argc, char** argv) {
  int every = 10;
  CLI::App app{"The PNG's display tables against the exact OCIO processor (docs/performance.md)",
               "bulbfarm_bench_display_lut"};
  bench::OutputBenchArgs args;
  bench::add_output_bench_options(app, args);
  app.add_option("--every", every, "Every Nth frame")->capture_default_str()->check(cli::kPositive);
  return cli::run_cli(app, argc, argv, "bulbfarm_bench_display_lut --help", [&] {
    const std::string& scene_path = args.scene_path;
    const std::string& dir = args.dir;
    const int threads = args.threads, repetitions = args.repetitions;
    set_image_threads(threads);

    // Baking and loading the tables (what a process pays once, without and with the cache file).
    const OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(ocio_config_path().c_str());
    auto transform = OCIO::DisplayViewTransform::Create();
    transform->setSrc(OCIO::ROLE_SCENE_LINEAR);
    transform->setDisplay(config->getDefaultDisplay());
    transform->setView(config->getDefaultView(config->getDefaultDisplay()));
    const OCIO::ConstProcessorRcPtr processor = config->getProcessor(transform);
    std::string bytes;
    const double bake = bench::best_of(repetitions, [&] { bytes = DisplayLut::bake(processor).serialize(); });
    const double load = bench::best_of(repetitions, [&] { DisplayLut::deserialize(bytes, processor); });
    std::printf("bulbfarm_bench_display_lut: %s, every %d frames, %d threads, best of %d\n%s\n",
                scene_path.c_str(), every, threads, repetitions, display_lut_description().c_str());
    std::printf("bake and serialize %.3f s, load %.3f s (%.1f MB)\n", bake, load,
                static_cast<double>(bytes.size()) / 1e6);

    const Timeline timeline = Timeline::load(scene_path);
    const std::string png = dir + "/bench-display-lut.png";
    DisplayOptions exact, tabled;
    exact.exact = true;
    std::printf("frame  max off  over 1 (%%)  any (%%)  write_png exact  tables  ratio\n");
    size_t values = 0, over_one = 0, any = 0;
    int worst = 0;
    double exact_sum = 0, tabled_sum = 0;
    for (int f = timeline.first_frame(); f <= timeline.last_frame(); f += every) {
      const Film film = render_frame(timeline.evaluate(f), f, RenderOptions{threads}, nullptr);
      const std::vector<uint8_t> want = display_codes(film, exact), got = display_codes(film, tabled);
      int frame_max = 0;
      size_t frame_over = 0, frame_any = 0, frame_values = 0;
      for (size_t i = 0; i < want.size(); ++i) {
        if (i % 4 == 3) continue;
        const int diff = std::abs(int{want[i]} - int{got[i]});
        frame_max = std::max(frame_max, diff);
        frame_over += diff > 1;
        frame_any += diff > 0;
        ++frame_values;
      }
      const double t_exact = bench::best_of(repetitions, [&] { write_png(film, exact, png); });
      const double t_tabled = bench::best_of(repetitions, [&] { write_png(film, tabled, png); });
      std::printf("%5d  %7d  %10.4f  %7.3f  %13.3f s  %.3f s  %.2f\n", f, frame_max,
                  100.0 * frame_over / frame_values, 100.0 * frame_any / frame_values, t_exact, t_tabled,
                  t_tabled / t_exact);
      worst = std::max(worst, frame_max);
      over_one += frame_over;
      any += frame_any;
      values += frame_values;
      exact_sum += t_exact;
      tabled_sum += t_tabled;
    }
    std::printf(
        "all: %zu values, at most %d code values off; %.4f%% more than 1 off, %.3f%% off at all; write_png "
        "with the tables %.2f of exact\n",
        values, worst, 100.0 * over_one / values, 100.0 * any / values, tabled_sum / exact_sum);
    std::filesystem::remove(png);
  });
}
