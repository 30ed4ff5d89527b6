// bulbfarm: the command-line front end. Every failure ends here as one message format and a documented
// exit code (renderer/core/error.h, README "Exit codes").
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "renderer/core/build_info.h"
#include "renderer/core/error.h"
#include "renderer/render/renderer.h"

int main(int argc, char** argv) {
  using bulbfarm::ExitCode;
  CLI::App app{"bulbfarm: renders 3D fractal animations from JSON timelines and farms frames over workers"};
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "bulbfarm: error: %s\n  hint: run 'bulbfarm --help' or 'bulbfarm COMMAND --help'\n",
                 e.what());
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const bulbfarm::Error& e) {
    std::fprintf(stderr, "bulbfarm: %s\n", e.format().c_str());
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bulbfarm: error: %s\n", e.what());
    return static_cast<int>(ExitCode::kFailure);
  }
  return static_cast<int>(ExitCode::kOk);
}
