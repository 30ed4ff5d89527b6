// `bulbfarm compare` and `bulbfarm report`: each hands its arguments to its own executable beside this
// one (bulbfarm-compare, bulbfarm-report). Both load OpenImageIO, whose ~250 shared libraries would
// otherwise load into every process of this executable, render workers included (docs/regression.md,
// docs/report.md).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "app/commands.h"
#include "base/error.h"
#include "farm/process.h"

namespace bulbfarm::cli {

namespace {

// A subcommand whose every argument, --help included, belongs to executable `exe_name`, which replaces
// this process.
void add_exec_command(CLI::App& app, const std::string& name, const std::string& description,
                      const std::string& exe_name) {
  CLI::App* cmd = app.add_subcommand(name, description);
  cmd->prefix_command();
  cmd->allow_extras();
  cmd->set_help_flag();
  cmd->callback([cmd, exe_name] {
    const std::string exe = farm::executable_beside_this(exe_name);
    std::vector<std::string> args = cmd->remaining();
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    throw failure("cannot run " + exe + ": " + std::strerror(errno),
                  "it is built with bulbfarm (the " + exe_name + " target) and must sit beside it");
  });
}

}  // namespace

void add_compare_commands(CLI::App& app) {
  add_exec_command(
      app, "compare",
      "Regression-test a job's frames against a golden (job, hash file or image directory): exact hashes, "
      "then image differences with thresholds, diff images, JSON and JUnit reports (--help for options)",
      "bulbfarm-compare");
  add_exec_command(
      app, "report",
      "Write a job's HTML page, DIR/report/index.html: contact sheet, plots, video, failed frames "
      "with their logs, verify and compare results (--help for options)",
      "bulbfarm-report");
}

}  // namespace bulbfarm::cli
