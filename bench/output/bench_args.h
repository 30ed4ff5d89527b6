// The command-line options both output benchmarks take (bulbfarm_bench_output, bulbfarm_bench_display_lut).
#pragma once

#include <filesystem>
#include <string>

#include "base/run_cli.h"

namespace bulbfarm::bench {

struct OutputBenchArgs {
  std::string scene_path = BULBFARM_SOURCE_DIR "/timelines/zoom-in.json";
  std::string dir = std::filesystem::temp_directory_path().string();
  int threads = 2;  // the render's and OpenEXR's
  int repetitions = 3;
};

inline void add_output_bench_options(CLI::App& app, OutputBenchArgs& a) {
  app.add_option("--scene", a.scene_path, "Timeline to render")->capture_default_str();
  app.add_option("--threads", a.threads, "Render and OpenEXR threads")
      ->capture_default_str()
      ->check(cli::kPositive);
  app.add_option("--repetitions", a.repetitions, "Best of N")->capture_default_str()->check(cli::kPositive);
  app.add_option("--dir", a.dir, "Where the files go while measured")->capture_default_str();
}

}  // namespace bulbfarm::bench
