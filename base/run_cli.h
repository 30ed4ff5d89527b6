// The one place where a command line's failures become bulbfarm's message format and exit codes
// (base/error.h, README "Exit codes"), shared by bulbfarm and bulbfarm-compare.
#pragma once

#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "base/error.h"

namespace bulbfarm::cli {

// CLI11's help without its parser's notation: "--video,--no-video{false}" becomes "--video,--no-video",
// "INT:INT in [1 - 16384]=640" becomes "N" with "(default: 640)" in the description, and the usage line
// names the command as the user types it (issue 27).
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_name(const CLI::Option* opt, bool positional) const override {
    std::string name = CLI::Formatter::make_option_name(opt, positional);
    for (size_t open; (open = name.find('{')) != std::string::npos;) {
      const size_t close = name.find('}', open);
      name.erase(open, close == std::string::npos ? std::string::npos : close - open + 1);
    }
    return name;
  }

  std::string make_option_opts(const CLI::Option* opt) const override {
    // A flag has no value (CLI11 gives it a type size, but no type name).
    if (opt->get_type_size() == 0 || (opt->get_type_name().empty() && opt->get_option_text().empty()))
      return opt->get_required() ? " REQUIRED" : "";
    std::string out = " " + metavar(opt);
    if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) out += " ...";
    if (opt->get_required()) out += " REQUIRED";
    return out;
  }

  std::string make_option_desc(const CLI::Option* opt) const override {
    std::string desc = opt->get_description();
    const std::string& def = opt->get_default_str();
    if (!def.empty() && desc.find("default") == std::string::npos) desc += " (default: " + def + ")";
    return desc;
  }

 private:
  // "TEXT:{local,slurm}" -> "{local,slurm}"; "INT:POSITIVE", "INT:INT in [1 - 16384]" -> "N"; "FLOAT" -> "X".
  static std::string metavar(const CLI::Option* opt) {
    if (!opt->get_option_text().empty()) return opt->get_option_text();
    const std::string type = opt->get_type_name();
    if (const size_t open = type.find('{'); open != std::string::npos) return type.substr(open);
    const std::string base = type.substr(0, type.find(':'));
    if (base == "INT" || base == "UINT") return "N";
    if (base == "FLOAT") return "X";
    return base.empty() ? "VALUE" : base;
  }
};

// Checks of a number option that name the bound plainly: CLI11 2.1's PositiveNumber and NonNegativeNumber
// print their range as "0.000000 to" a 309-digit number.
inline CLI::Validator number_check(bool zero_allowed) {
  return CLI::Validator(
      [zero_allowed](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v)) return "'" + text + "' is not a number";
        if (zero_allowed ? v >= 0 : v > 0) return {};
        return std::string(zero_allowed ? "must be 0 or more" : "must be greater than 0") + ", got " + text;
      },
      "");
}
inline const CLI::Validator kPositive = number_check(false);
inline const CLI::Validator kNonNegative = number_check(true);

// Gives `app` and every subcommand under it the HelpFormatter (a subcommand copies its parent's formatter
// when it is added, so one set at the end must be handed down).
inline void use_help_formatter(CLI::App& app, const std::shared_ptr<HelpFormatter>& formatter) {
  app.formatter(formatter);
  for (CLI::App* sub : app.get_subcommands({})) use_help_formatter(*sub, formatter);
}

// Parses the command line, then calls `then` (if set); returns the process's exit code. `usage_hint` is
// the hint printed under a usage error.
inline int run_cli(CLI::App& app, int argc, char** argv, const std::string& usage_hint,
                   const std::function<void()>& then = nullptr) {
  use_help_formatter(app, std::make_shared<HelpFormatter>());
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
