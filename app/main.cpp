// bulbfarm: the command-line front end. Every failure ends in run_cli as one message format and a
// documented exit code (base/error.h, README "Exit codes").
#include <string>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "base/build_info.h"
#include "base/run_cli.h"
#include "renderer/render/build_fingerprint.h"
#include "renderer/render/renderer.h"

int main(int argc, char** argv) {
  CLI::App app{"bulbfarm: renders 3D fractal animations from JSON timelines and farms frames over workers",
               "bulbfarm"};
  app.require_subcommand(1);
  app.set_version_flag("--version", [] {
    std::string targets;
    for (const auto& t : bulbfarm::available_simd_targets()) targets += (targets.empty() ? "" : " ") + t;
    return "bulbfarm " + bulbfarm::version() + "\nsimd: " + bulbfarm::best_simd_target() +
           " (available: " + targets +
           ")\nbuild: " + bulbfarm::build_fingerprint(bulbfarm::best_simd_target(), "auto");
  });
  bulbfarm::cli::add_render_commands(app);
  bulbfarm::cli::add_farm_commands(app);
  bulbfarm::cli::add_bench_commands(app);
  bulbfarm::cli::add_zoom_commands(app);
  bulbfarm::cli::add_import_commands(app);
  bulbfarm::cli::add_compare_commands(app);

  return bulbfarm::cli::run_cli(app, argc, argv, "run 'bulbfarm --help' or 'bulbfarm COMMAND --help'");
}
