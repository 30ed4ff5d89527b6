// bulbfarm-compare: the `bulbfarm compare` command in its own executable, because it links OpenImageIO and
// the bulbfarm executable (and so every render worker) must not load it. `bulbfarm compare ARGS` execs
// this with ARGS; errors and exit codes are bulbfarm's (base/error.h, README "Exit codes").
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "base/build_info.h"
#include "base/error.h"
#include "base/run_cli.h"
#include "compare/compare.h"
#include "farm/files.h"
#include "renderer/image/image_io.h"

namespace {

using namespace bulbfarm;

struct Args {
  std::string a, b;
  std::string channels = "R,G,B,A";
  compare::Thresholds thresholds;
  std::string diff_dir;
  bool json = false;
  std::string junit;
  bool update = false;
  int threads = 0;
};

void run(const Args& args) {
  compare::check_thresholds(args.thresholds);
  compare::Options options;
  options.channels = compare::parse_channels(args.channels);
  options.thresholds = args.thresholds;
  options.diff_dir = args.diff_dir;
  options.threads = args.threads;
  const compare::Side a = compare::open_side(args.a);
  const compare::Side b = compare::open_side(args.b);
  if (a.kind == compare::Side::Kind::kHashFile)
    throw bad_input(
        a.path + " is a golden hash file: it has no frames to compare",
        "the first argument is the job to check, the second the golden: bulbfarm compare JOB " + a.path);
  if (args.update && b.kind == compare::Side::Kind::kJob)
    throw bad_input(
        "--update replaces a golden hash file or image directory; " + b.path + " is a job directory",
        "make a golden with 'bulbfarm hashes " + a.path + " --out FILE' or copy its frames");
  // Frames run in parallel, one per thread: the libraries' own pools would only oversubscribe the cores.
  set_image_threads(1);
  OIIO::attribute("threads", 1);
  OIIO::attribute("exr_threads", 1);

  const auto results = compare::compare_sides(a, b, options);
  // With --json, standard output is the JSON document alone; messages go to standard error.
  std::FILE* notes = args.json ? stderr : stdout;
  if (args.json)
    std::fputs(compare::to_json(results, a, b, options).c_str(), stdout);
  else
    compare::print_text(results, a, b, stdout);
  if (!args.junit.empty()) {
    farm::publish_file(args.junit, compare::to_junit(results, a, b));
    std::fprintf(notes, "bulbfarm: wrote %s\n", args.junit.c_str());
  }
  if (args.update) {
    const std::string previous = compare::update_golden(a, b, results);
    std::fprintf(notes, "bulbfarm: updated %s from %s; the previous golden is kept as %s\n", b.path.c_str(),
                 a.path.c_str(), previous.c_str());
    return;  // the user accepted the change shown: the comparison's failures are the new golden
  }
  compare::check_verdicts(results, a, b);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bulbfarm compare: regression-test frames: exact pixel hashes first, then, where they differ, an "
      "OpenImageIO comparison with idiff's thresholds",
      "bulbfarm compare"};
  app.set_version_flag("--version", [] { return "bulbfarm compare " + version(); });
  Args args;
  compare::Thresholds& t = args.thresholds;
  app.add_option("A", args.a, "the job directory to check")->required();
  app.add_option("B", args.b,
                 "the golden: a job directory, a golden hash file (bulbfarm hashes) or a directory of "
                 "golden frames (NAME.####.exr or .png)")
      ->required();
  app.add_option("--channels", args.channels, "channels compared, by name (Z, N.X, ... too)")
      ->capture_default_str();
  app.add_option("--fail", t.fail, "a pixel fails where a channel differs by more than this")
      ->capture_default_str();
  app.add_option("--fail-percent", t.fail_percent, "a frame fails when more than this % of its pixels fail")
      ->capture_default_str();
  app.add_option("--warn", t.warn, "a pixel warns where a channel differs by more than this")
      ->capture_default_str();
  app.add_option("--warn-percent", t.warn_percent, "a frame warns when more than this % of its pixels warn")
      ->capture_default_str();
  app.add_option("--hard-fail", t.hard_fail, "a frame fails when any channel differs by more than this")
      ->capture_default_str();
  app.add_option("--diff-dir", args.diff_dir,
                 "write a heat map of the error of each warning or failing frame here, NAME.####.diff.png "
                 "(default: none)");
  app.add_flag("--json", args.json, "print the results as JSON instead of text");
  app.add_option("--junit", args.junit,
                 "write a JUnit XML report here, one test case per frame (default: none)");
  app.add_flag("--update", args.update,
               "after the comparison, replace golden B with A's frames, keeping the old one as "
               "B.previous-TIMESTAMP (exit 0 once updated)");
  app.add_option("--threads", args.threads, "frames compared at once (default: all cores)")
      ->check(cli::kPositive);
  return cli::run_cli(app, argc, argv, "run 'bulbfarm compare --help'", [&] { run(args); });
}
