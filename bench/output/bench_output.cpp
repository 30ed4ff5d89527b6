// bulbfarm_bench_output: what each EXR compression and pass selection costs on one rendered frame, in one
// run, as ratios to bulbfarm 0.2's output (ZIP, every pass float). The measurements behind the defaults of
// output.exr and output.passes (README, "Output options"). Not a test.
//   bulbfarm_bench_output [--scene FILE] [--frame N] [--threads N] [--repetitions N] [--dir DIR]
// Defaults: timelines/zoom-in.json, frame 150, 2 threads (the render's and OpenEXR's), best of 3, $TMPDIR.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "renderer/core/error.h"
#include "renderer/image/image_io.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene_json.h"
#include "renderer/scene/timeline.h"

namespace {

using namespace bulbfarm;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Best of `repetitions`: the machine is shared, and the fastest run is the one least disturbed.
template <class F>
double best_of(int repetitions, F&& f) {
  double best = 1e30;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = Clock::now();
    f();
    best = std::min(best, seconds_since(start));
  }
  return best;
}

struct Selection {
  const char* label;
  PassStorage storage[kPassCount];
};

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string scene_path = BULBFARM_SOURCE_DIR "/timelines/zoom-in.json";
    std::string dir = std::filesystem::temp_directory_path().string();
    int frame = 150, threads = 2, repetitions = 3;
    for (int i = 1; i + 1 < argc; i += 2) {
      const std::string flag = argv[i], value = argv[i + 1];
      if (flag == "--scene")
        scene_path = value;
      else if (flag == "--frame")
        frame = std::atoi(value.c_str());
      else if (flag == "--threads")
        threads = std::max(1, std::atoi(value.c_str()));
      else if (flag == "--repetitions")
        repetitions = std::max(1, std::atoi(value.c_str()));
      else if (flag == "--dir")
        dir = value;
      else
        throw bad_input("unknown option " + flag,
                        "bulbfarm_bench_output [--scene FILE] [--frame N] [--threads N] [--repetitions N] "
                        "[--dir DIR]");
    }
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
    const Selection selections[] = {{"every pass float", {kFloat, kFloat, kFloat, kFloat}},
                                    {"every pass auto", {kAuto, kAuto, kAuto, kAuto}},
                                    {"Z only", {kFloat, kOff, kOff, kOff}}};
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
        std::copy(std::begin(selection.storage), std::end(selection.storage), settings.passes);
        const double write = best_of(repetitions, [&] { write_exr(film, meta, exr, settings); });
        const double check = best_of(repetitions, [&] { exr_pixel_hash(exr); });
        std::printf("  %-5s write %.3f s (%.2f of ZIP float, %.2f of the render)  check %.3f s  %6.1f MB%s\n",
                    compression_name(method), write, write / legacy, write / render, check,
                    static_cast<double>(std::filesystem::file_size(exr)) / 1e6,
                    is_lossy(method) ? "  (lossy)" : "");
      }
    }
    std::filesystem::remove(exr);
    std::filesystem::remove(png);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bulbfarm_bench_output: %s\n", e.what());
    return 2;
  }
}
