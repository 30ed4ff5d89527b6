// The one place where a command line's failures become bulbfarm's message format and exit codes
// (renderer/core/error.h, README "Exit codes"), shared by bulbfarm and bulbfarm-compare.
#pragma once

#include <cstdio>
#include <exception>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "renderer/core/error.h"

namespace bulbfarm::cli {

// Parses the command line, then calls `then` (if set); returns the process's exit code. `usage_hint` is
// the hint printed under a usage error.
inline int run_cli(CLI::App& app, int argc, char** argv, const std::string& usage_hint,
                   const std::function<void()>& then = nullptr) {
  try {
    app.parse(argc, argv);
    if (then) then();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "bulbfarm: error: %s\n  hint: %s\n", e.what(), usage_hint.c_str());
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const Error& e) {
    std::fprintf(stderr, "bulbfarm: %s\n", e.format().c_str());
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bulbfarm: error: %s\n", e.what());
    return static_cast<int>(ExitCode::kFailure);
  }
  return static_cast<int>(ExitCode::kOk);
}

}  // namespace bulbfarm::cli
