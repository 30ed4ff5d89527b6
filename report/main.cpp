// bulbfarm-report: `bulbfarm report` in its own executable, because its thumbnails come from OpenImageIO
// and the bulbfarm executable (and so every render worker) must not load it. `bulbfarm report ARGS` execs
// this with ARGS, and `bulbfarm run` starts it (niced, in the background) to refresh a running job's page.
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "base/build_info.h"
#include "base/run_cli.h"
#include "report/job_report.h"

int main(int argc, char** argv) {
  using namespace bulbfarm;
  CLI::App app{
      "bulbfarm report: write a job's page, DIR/report/index.html: a contact sheet of the frames, plots of "
      "render time, DE evaluations, memory and attempts, the video, failed frames with their logs, checks",
      "bulbfarm report"};
  app.set_version_flag("--version", [] { return "bulbfarm report " + version(); });
  report::ReportOptions options;
  bool quiet = false;
  app.add_option("DIR", options.job_dir, "the job directory")->required();
  app.add_option("--out", options.out,
                 "write the page here (default: DIR/report/index.html; the thumbnails stay in DIR/report/)");
  app.add_flag("--verify", options.verify,
               "re-hash every frame against its record, as 'bulbfarm verify' does");
  app.add_option("--golden", options.golden,
                 "also check every frame's pixel hash against this golden file (default: none)");
  app.add_option("--compare", options.compare_json,
                 "show this 'bulbfarm compare --json' output (default: DIR/compare.json if it exists)");
  app.add_option("--thumbnail-width", options.thumbnail_width, "thumbnail width in pixels")
      ->check(CLI::Range(16, 2048))
      ->capture_default_str();
  // Set by `bulbfarm run`, which holds the job's lock and so knows how the job stands.
  app.add_option("--run-state", options.run_state)
      ->check(CLI::IsMember({"running", "finished", "failed", "interrupted", "stopped"}))
      ->group("");
  app.add_flag("--quiet", quiet, "print nothing on success")->group("");
  return cli::run_cli(app, argc, argv, "run 'bulbfarm report --help'", [&] {
    // A report is background work beside a render: one thread, and no OIIO pool of its own.
    OIIO::attribute("threads", 1);
    const report::ReportSummary s = report::write_report(options);
    for (const std::string& problem : s.problems)
      std::fprintf(stderr, "bulbfarm: warning: %s\n", problem.c_str());
    if (!quiet)
      std::printf("bulbfarm: wrote %s (%d of %d frames done, %d failed; %d new thumbnails)\n", s.page.c_str(),
                  s.done, s.frames, s.failed, s.thumbnails_made);
  });
}
