// What the user sees while a job runs. On a terminal: a bar redrawn in place (frames done/total, frames per
// minute, ETA) with one line per worker (its frame, attempt, time on it, phase); events print above it.
// Otherwise (a pipe, a log file, CI): plain timestamped lines, one per event, nothing redrawn.
#pragma once

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace bulbfarm::farm {

struct WorkerView {
  int index = 0;
  int pid = 0;
  int frame = -1;  // -1: idle
  int attempt = 0;
  double seconds = 0;   // on this frame so far
  double fraction = 0;  // the worker's reported phase (0 rendering, 0.9 writing files)
};

class ProgressView {
 public:
  ProgressView(std::FILE* out, bool terminal, int total_frames, int already_done);

  void event(const std::string& line);  // always shown
  void frame_done(int frame, int worker, double seconds);
  void frame_failed() {
    ++failed_;
    changed_ = true;
  }
  // Called from every draw() (the run loop draws after each wait) with whether a frame finished, failed or
  // an event was shown since the last call: the hook that keeps the job's page current (report_refresh.h).
  void on_tick(std::function<void(bool changed)> tick) { tick_ = std::move(tick); }
  // Redraws the bar on a terminal (at most ~5 times a second unless `force`); does nothing otherwise.
  void draw(const std::vector<WorkerView>& workers, bool force = false);
  void finish();  // removes the bar

  double frames_per_minute() const;
  std::string eta_text() const;
  int done() const { return done_; }
  int failed() const { return failed_; }
  int total() const { return total_; }

 private:
  void clear_bar();
  std::string summary_text() const;

  std::FILE* out_;
  bool terminal_;
  int total_, done_, failed_ = 0, done_this_run_ = 0;
  double seconds_this_run_ = 0;
  int drawn_lines_ = 0;
  std::vector<WorkerView> last_workers_;
  std::chrono::steady_clock::time_point start_, last_draw_{};
  std::function<void(bool)> tick_;
  bool changed_ = false, in_tick_ = false;
};

std::string format_duration(double seconds);  // "42s", "3m07s", "1h02m"

}  // namespace bulbfarm::farm
