// bulbfarm_bench_output: what each EXR compression and pass selection costs on one rendered frame, in one
// run, as ratios to bulbfarm 0.2's output (ZIP, every pass float). The measurements behind the defaults of
// output.exr and output.passes (docs/farm.md, "Output options"). Not a test.
//   bulbfarm_bench_output [--scene FILE] [--frame N] [--threads N] [--repetitions N] [--dir DIR]
//                        [--floor-frames A,B,...]
// Defaults: timelines/zoom-in.json, frame 150, 2 threads (the render's and OpenEXR's), best of 3, $TMPDIR,
// floor frames 0,30,...,270 (every third frame of the main preview). Then, for the floor frames, the
// default output's cost against the render's and against its floor (output_floor.h): with --threads 1,
// what one of the farm's default workers (one thread each) spends per frame.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/measure.h"
#include "bench/output/bench_args.h"
#include "bench/output/output_floor.h"
#include "renderer/image/image_io.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene_json.h"
#include "renderer/timeline/timeline.h"

namespace {

using namespace bulbfarm;
using Clock = std::chrono::steady_clock;
using bench::best_of;

struct Selection {
  const char* label;
  PassSet storage;
};

}  // namespace

int main(int argc, char** argv) {
  int frame = 150;
  std::vector<int> floor_frames;
  for (int f = 0; f < 300; f += 30) floor_frames.push_back(f);
  CLI::App app{"What each EXR compression and pass selection costs on one frame (docs/farm.md)",
               "bulbfarm_bench_output"};
  bench::OutputBenchArgs args;
  bench::add_output_bench_options(app, args);
  app.add_option("--frame", frame, "Its frame to measure")->capture_default_str()->check(cli::kNonNegative);
  app.add_option("--floor-frames", floor_frames, "Frames of the floor measurement")->delimiter(',');
  return cli::run_cli(app, argc, argv, "bulbfarm_bench_output --help", [&] {
    const std::string& scene_path = args.scene_path;
    const std::string& dir = args.dir;
    const int threads = args.threads, repetitions = args.repetitions;
    set_image_threads(threads);
    const Timeline timeline = Timeline::load(scene_path);
    const auto render_start = Clock::now();
    const Film film = render_frame(timeline.evaluate(frame), frame, RenderOptions{threads}, nullptr);
    const double render = seconds_since(render_start);
    const DisplayOptions display;
    const std::string exr = dir + "/bench-output.exr", png = dir + "/bench-output.png";
    const double png_seconds = best_of(repetitions, [&] { write_png(film, display, png); });
    std::printf(
        "bulbfarm_bench_output: %s frame %d, %dx%d, %d threads; render %.3f s; PNG %.3f s (%.2f of "
        "the render)\n",
        scene_path.c_str(), frame, film.width, film.height, threads, render, png_seconds,
        png_seconds / render);

    constexpr PassStorage kOff = PassStorage::kOff, kAuto = PassStorage::kAuto, kFloat = PassStorage::kFloat;
    const Selection selections[] = {{"every pass float", {kFloat, kFloat, kFloat, kFloat, kFloat}},
                                    {"every pass auto", {kAuto, kAuto, kAuto, kAuto, kAuto}},
                                    {"Z only (the default)", {kFloat, kOff, kOff, kOff, kOff}}};
    const ExrCompression methods[] = {ExrCompression::kNone, ExrCompression::kRle, ExrCompression::kZips,
                                      ExrCompression::kZip,  ExrCompression::kPiz, ExrCompression::kB44a,
                                      ExrCompression::kDwaa, ExrCompression::kDwab};
    FrameMetadata meta;
    meta.frame = frame;
    const double legacy = best_of(repetitions, [&] { write_exr(film, meta, exr, legacy_exr_settings()); });
    std::printf(
        "write: encode, decode and hash, seal, publish (write_exr); check: decode and re-hash from "
        "the file (verify --deep); ratios to ZIP with every pass float (%.3f s)\n",
        legacy);
    for (const Selection& selection : selections) {
      std::printf("%s:\n", selection.label);
      for (const ExrCompression method : methods) {
        ExrSettings settings;
        settings.compression = method;
        // zlib at OpenEXR's level 4 (the figures in docs/farm.md); the default's level 1 is in the table
        // below.
        if (method == ExrCompression::kZip || method == ExrCompression::kZips) settings.level = 4;
        settings.passes = selection.storage;
        const double write = best_of(repetitions, [&] { write_exr(film, meta, exr, settings); });
        const double check = best_of(repetitions, [&] { exr_pixel_hash(exr); });
        std::printf("  %-5s write %.3f s (%.2f of ZIP float, %.2f of the render)  check %.3f s  %6.1f MB%s\n",
                    compression_name(method), write, write / legacy, write / render, check,
                    static_cast<double>(std::filesystem::file_size(exr)) / 1e6,
                    is_lossy(method) ? "  (lossy)" : "");
      }
    }

    // The default output per frame (write_exr with the defaults, then write_png: what a default attempt
    // publishes) against the render and against the floor's parts.
    std::printf(
        "default output (the default EXR, then the PNG) against its floor, %d threads, best of %d; floor "
        "parts: "
        "float->half, EXR encode, proving decode, SHA-1s, display tables\n",
        threads, repetitions);
    double render_sum = 0, output_sum = 0, floor_sum = 0, png_bytes = 0;
    // The lossless methods on every floor frame with the default passes: what the default method is chosen
    // by.
    struct Method {
      ExrCompression compression;
      int level;  // 0: the method has none
    };
    const Method lossless[] = {{ExrCompression::kNone, 0}, {ExrCompression::kRle, 0},
                               {ExrCompression::kZips, 4}, {ExrCompression::kZip, 1},
                               {ExrCompression::kZip, 4},  {ExrCompression::kZip, 9},
                               {ExrCompression::kPiz, 0}};
    struct MethodSums {
      double write = 0, check = 0, bytes = 0;
    };
    MethodSums sums[std::size(lossless)];
    for (const int f : floor_frames) {
      const auto start = Clock::now();
      const Film frame_film = render_frame(timeline.evaluate(f), f, RenderOptions{threads}, nullptr);
      const double frame_render = seconds_since(start);
      meta.frame = f;
      const double output = best_of(repetitions, [&] {
        write_exr(frame_film, meta, exr, ExrSettings{});
        write_png(frame_film, display, png);
      });
      const bench::OutputFloor floor = bench::measure_output_floor(frame_film, repetitions);
      std::printf(
          "  frame %3d  render %.3f s  output %.3f s (%4.1f%%)  floor %.3f s (%4.1f%%) = %.3f + %.3f + %.3f "
          "+ "
          "%.3f + %.3f\n",
          f, frame_render, output, 100 * output / frame_render, floor.sum(), 100 * floor.sum() / frame_render,
          floor.half_conversion, floor.exr_encode, floor.exr_decode, floor.sha1, floor.display);
      render_sum += frame_render;
      output_sum += output;
      floor_sum += floor.sum();
      png_bytes += static_cast<double>(std::filesystem::file_size(png));
      for (size_t m = 0; m < std::size(lossless); ++m) {
        ExrSettings settings;
        settings.compression = lossless[m].compression;
        settings.level = lossless[m].level;
        sums[m].write += best_of(repetitions, [&] { write_exr(frame_film, meta, exr, settings); });
        sums[m].check += best_of(repetitions, [&] { exr_pixel_hash(exr); });
        sums[m].bytes += static_cast<double>(std::filesystem::file_size(exr));
      }
    }
    const double n = static_cast<double>(floor_frames.size());
    std::printf("  all %zu frames: output %.1f%% of the render, its floor %.1f%%; output / floor %.2f\n",
                floor_frames.size(), 100 * output_sum / render_sum, 100 * floor_sum / render_sum,
                output_sum / floor_sum);
    std::printf(
        "lossless methods with the default passes, means over the %zu frames (write: encode, proving decode, "
        "hash, seal, publish; check: verify --deep's decode and hash); PNG %.2f MB a frame\n",
        floor_frames.size(), png_bytes / n / 1e6);
    for (size_t m = 0; m < std::size(lossless); ++m)
      std::printf(
          "  %-5s %-8s write %.3f s  check %.3f s  write + check %.3f s  %5.2f MB  (%.2f of RLE's size)\n",
          compression_name(lossless[m].compression),
          lossless[m].level > 0 ? ("level " + std::to_string(lossless[m].level)).c_str() : "",
          sums[m].write / n, sums[m].check / n, (sums[m].write + sums[m].check) / n, sums[m].bytes / n / 1e6,
          sums[m].bytes / sums[1].bytes);
    std::filesystem::remove(exr);
    std::filesystem::remove(png);
  });
}
