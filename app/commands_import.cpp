// `bulbfarm import-fract`: a Mandelbulber2 settings file to a bulbfarm timeline
// (renderer/timeline/import_fract.h).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/commands.h"
#include "base/error.h"
#include "farm/files.h"
#include "renderer/timeline/import_fract.h"

namespace bulbfarm::cli {
namespace {

struct ImportArgs {
  std::string fract;
  std::string out;
  bool force = false;
};

void run_import_fract(const ImportArgs& a) {
  if (std::filesystem::exists(a.out) && !a.force)
    throw bad_input(a.out + " exists", "choose another --out, or pass --force to replace it");
  const FractImport imported = import_fract_file(a.fract);    // checked as `bulbfarm check` would
  farm::publish_file(a.out, pretty_json(imported.timeline));  // temporary name, then rename
  std::printf("wrote %s from %s: %s\n", a.out.c_str(), a.fract.c_str(), imported.summary.c_str());
  std::fflush(stdout);  // the summary, then the warnings, in that order on a terminal
  if (!imported.warnings.empty()) {
    std::fprintf(stderr, "bulbfarm: import-fract: %zu warning%s:\n", imported.warnings.size(),
                 imported.warnings.size() == 1 ? "" : "s");
    for (const std::string& w : imported.warnings) std::fprintf(stderr, "  %s\n", w.c_str());
  }
}

}  // namespace

void add_import_commands(CLI::App& app) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "import-fract", "Translate a Mandelbulber2 settings file (.fract, 2.20) into a bulbfarm timeline");
  cmd->add_option("fract", args->fract, "The Mandelbulber2 settings file")->required();
  cmd->add_option("--out", args->out, "The timeline JSON to write")->required();
  cmd->add_flag("--force", args->force, "Replace --out if it exists");
  cmd->callback([args] { run_import_fract(*args); });
}

}  // namespace bulbfarm::cli
