// The job's page, kept current while `bulbfarm run` renders: bulbfarm-report (the executable beside this
// one, the one that loads OpenImageIO) is started in the background at the start, again after frames
// finish (at most once every few seconds, never two at once) and once at the end. A refresh runs niced in
// its own process, so a report that fails or is slow never fails, blocks or slows the render: its failure
// is one warning line, and the page it did not write stays the previous one (pages are published by
// rename, so a browser never reads half of one).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>

namespace bulbfarm::farm {

class ReportRefresher {
 public:
  // `enabled` false (run --no-report) makes every call a no-op.
  ReportRefresher(std::string job_dir, bool enabled);
  // Kills and reaps a refresh still running (an interrupted or failed run) and sweeps its temporary files.
  ~ReportRefresher();
  ReportRefresher(const ReportRefresher&) = delete;
  ReportRefresher& operator=(const ReportRefresher&) = delete;

  // From the run loop, often: reaps a finished refresh and, if `changed` was seen since the last one
  // started and the interval has passed, starts the next. Returns a warning to show, or empty.
  std::string poll(bool changed);
  // The last page, with `state` ("finished", "failed", "interrupted", "stopped"): stops a refresh in
  // flight, then runs one and waits for it up to `seconds`. Returns the page path written, or a warning.
  std::string finish(const std::string& state, double seconds, bool* ok);

  static constexpr double kIntervalSeconds = 3;

 private:
  bool start(const std::string& state);
  std::string reap(bool wait, double seconds);
  void stop_child();  // kills and reaps the refresh in flight, if any, and sweeps its temporary files

  std::string job_dir_;
  std::string exe_;
  bool enabled_;
  pid_t child_ = -1;
  bool pending_ = true;  // a change the page does not show yet (the first page: the job itself)
  bool warned_ = false;
  std::chrono::steady_clock::time_point last_start_{};
};

}  // namespace bulbfarm::farm
