// Each group of subcommands registers itself on the CLI11 app; main.cpp owns parsing and the one place
// where errors become messages and exit codes.
#pragma once

#include "base/run_cli.h"  // CLI11, and the checks every command uses

namespace bulbfarm::cli {

void add_render_commands(CLI::App& app);   // render, check, formulas (commands_render.cpp)
void add_farm_commands(CLI::App& app);     // run, resume, status, verify, hashes, worker (commands_farm.cpp)
void add_bench_commands(CLI::App& app);    // bench (commands_bench.cpp)
void add_zoom_commands(CLI::App& app);     // find-zoom, look (commands_zoom.cpp)
void add_import_commands(CLI::App& app);   // import-fract (commands_import.cpp)
void add_compare_commands(CLI::App& app);  // compare, report: run by bulbfarm-compare, bulbfarm-report

}  // namespace bulbfarm::cli
