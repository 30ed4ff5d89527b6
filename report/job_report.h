// The job as a page: DIR/report/index.html with its thumbnails beside it (`bulbfarm report`, and the
// refreshes `bulbfarm run` starts while it renders). The page reads the job directory only through the
// farm's own readers (Job, load_record/check_frames, read_job_journals) and writes only under
// DIR/report/ (and the page itself to --out, when the user names another place).
#pragma once

#include <string>
#include <vector>

namespace bulbfarm::report {

struct ReportOptions {
  std::string job_dir;
  std::string out;  // the page; empty: DIR/report/index.html
  // A farm run passes how the job stands ("running", "finished", "failed", "interrupted", "stopped"),
  // since it holds the job's lock itself; empty: the lock says whether a farm runs the job.
  std::string run_state;
  bool verify = false;  // re-hash every frame against its record, as `bulbfarm verify` does
  std::string golden;   // a golden hash file (bulbfarm hashes) to check the frames against; implies verify
  std::string compare_json;  // `bulbfarm compare --json` output; empty: DIR/compare.json if it exists
  int thumbnail_width = 256;
};

struct ReportSummary {
  std::string page;  // the path written
  int frames = 0, done = 0, failed = 0;
  int thumbnails_made = 0;
  std::vector<std::string> problems;  // shown on the page too: thumbnails that failed, unreadable inputs
};

// Writes the page (atomically: a temporary file, then a rename, so a reloading browser never reads half a
// page) and any thumbnails it lacks. Throws Error: kBadInput (DIR holds no job, a bad golden file, an --out
// that is a directory), kFailure (the page cannot be written).
ReportSummary write_report(const ReportOptions& options);

}  // namespace bulbfarm::report
