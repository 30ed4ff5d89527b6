// `bulbfarm compare`: hands its arguments to bulbfarm-compare, the executable beside this one. The
// comparison links OpenImageIO, whose ~250 shared libraries would otherwise load into every process of
// this executable, render workers included (README: Regression testing a renderer change).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "app/commands.h"
#include "renderer/core/error.h"

namespace bulbfarm::cli {

namespace {

std::string sibling_executable(const char* name) {
  std::vector<char> buf(4096);
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) throw failure(std::string("cannot find this executable's directory: ") + std::strerror(errno));
  std::string self(buf.data(), static_cast<size_t>(n));
  return self.substr(0, self.rfind('/') + 1) + name;
}

}  // namespace

void add_compare_commands(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Regression-test a job's frames against a golden (job, hash file or image directory): exact hashes, "
      "then image differences with thresholds, diff images, JSON and JUnit reports (--help for options)");
  // Every argument, --help included, is bulbfarm-compare's to parse.
  cmd->prefix_command();
  cmd->allow_extras();
  cmd->set_help_flag();
  cmd->callback([cmd] {
    const std::string exe = sibling_executable("bulbfarm-compare");
    std::vector<std::string> args = cmd->remaining();
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    throw failure("cannot run " + exe + ": " + std::strerror(errno),
                  "it is built with bulbfarm (the bulbfarm-compare target) and must sit beside it");
  });
}

}  // namespace bulbfarm::cli
