// bulbfarm_bench: the same benchmark as `bulbfarm bench` (bench/runner/benchmark.h), as its own program.
// The peak-RSS figure runs the bulbfarm binary as a child: by default the one next to this build
// (../app/bulbfarm), or --bulbfarm PATH.
#include <cstdio>
#include <filesystem>
#include <string>

#include "base/error.h"
#include "base/run_cli.h"
#include "bench/runner/benchmark.h"

namespace {

using namespace bulbfarm;

// The bulbfarm binary of this build tree, for the peak-RSS child.
std::string sibling_bulbfarm() {
  namespace fs = std::filesystem;
  const fs::path sibling =
      fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "app" / "bulbfarm";
  if (!fs::exists(sibling))
    throw bad_input("cannot find the bulbfarm binary at " + sibling.string() + " for the peak-RSS figure",
                    "pass --bulbfarm PATH, or --no-rss to skip that figure");
  return sibling.string();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Mpix/s, DE throughput against the FMA ceiling, SIMD and thread scaling, peak RSS (bench/README.md)",
      "bulbfarm_bench"};
  BenchOptions options;
  bool json = false, no_rss = false;
  app.add_flag("--json", json, "Print the report as JSON");
  app.add_flag("--quick", options.quick, "One repetition, short ceiling runs, RSS render at the bench size");
  app.add_option("--scene", options.scene_path, "Scene or timeline JSON (default: timelines/still.json)");
  app.add_option("--frame", options.frame, "Timeline frame to measure (default: the first frame)")
      ->check(cli::kNonNegative);
  app.add_option("--width", options.width, "Override the bench width (default: the scene's)")
      ->check(CLI::Range(1, 16384));
  app.add_option("--height", options.height, "Override the bench height (default: the scene's)")
      ->check(CLI::Range(1, 16384));
  app.add_option("--repetitions", options.repetitions, "Runs per configuration (median)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  app.add_option("--bulbfarm", options.render_exe,
                 "The bulbfarm binary for the peak-RSS child (default: this build's)");
  app.add_flag("--no-rss", no_rss, "Skip the peak-RSS figure");
  return cli::run_cli(app, argc, argv, "bulbfarm_bench --help", [&] {
    if (no_rss)
      options.render_exe.clear();
    else if (options.render_exe.empty())
      options.render_exe = sibling_bulbfarm();
    options.progress = [](const std::string& line) { std::fprintf(stderr, "bench: %s\n", line.c_str()); };
    const nlohmann::ordered_json report = run_benchmark(options);
    if (json)
      std::printf("%s\n", report.dump(2).c_str());
    else
      std::fputs(format_benchmark(report).c_str(), stdout);
  });
}
