// `bulbfarm bench`: the performance figures of issue 3 against their targets (bench/runner/benchmark.h).
// The peak-RSS figure comes from this same binary run as a child (/proc/self/exe).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/commands.h"
#include "bench/runner/benchmark.h"
#include "renderer/scene/limits.h"

namespace bulbfarm::cli {
namespace {

struct BenchArgs {
  bool json = false;
  bool quick = false;
  std::string scene;
  int frame = -1;
  int width = 0, height = 0;
  int repetitions = 3;
  bool proxies = false;
};

void run_bench(const BenchArgs& a) {
  BenchOptions options;
  options.scene_path = a.scene;
  options.frame = a.frame;
  options.width = a.width;
  options.height = a.height;
  options.quick = a.quick;
  options.repetitions = a.repetitions;
  options.render_exe = std::filesystem::read_symlink("/proc/self/exe").string();
  options.progress = [](const std::string& line) { std::fprintf(stderr, "bench: %s\n", line.c_str()); };
  if (a.proxies) {
    const nlohmann::ordered_json report = run_proxy_benchmark(options);
    std::fputs(a.json ? (report.dump(2) + "\n").c_str() : format_proxy_benchmark(report).c_str(), stdout);
    return;
  }
  const nlohmann::ordered_json report = run_benchmark(options);
  if (a.json)
    std::printf("%s\n", report.dump(2).c_str());
  else
    std::fputs(format_benchmark(report).c_str(), stdout);
}

}  // namespace

void add_bench_commands(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* bench = app.add_subcommand(
      "bench", "Measure Mpix/s, DE throughput against the FMA ceiling, SIMD and thread scaling, peak RSS");
  bench->add_flag("--json", args->json, "Print the report as JSON (fields: bench/README.md)");
  bench->add_option("--scene", args->scene, "Scene or timeline JSON (default: timelines/still.json)");
  bench->add_option("--frame", args->frame, "Timeline frame to measure (default: the first frame)")
      ->check(cli::kNonNegative);
  bench->add_option("--width", args->width, "Override the bench width (default: the scene's)")
      ->check(CLI::Range(1, kMaxImageSide));
  bench->add_option("--height", args->height, "Override the bench height (default: the scene's)")
      ->check(CLI::Range(1, kMaxImageSide));
  bench->add_option("--repetitions", args->repetitions, "Runs per configuration (median)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  bench->add_flag("--proxies", args->proxies,
                  "Instead: every example with render.proxies off, bounds and auto, and Embree's BVH");
  bench->add_flag("--quick", args->quick, "One repetition, short ceiling runs, RSS render at the bench size");
  bench->callback([args] { run_bench(*args); });
}

}  // namespace bulbfarm::cli
