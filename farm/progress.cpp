#include "farm/progress.h"

#include <algorithm>
#include <cmath>

#include "base/measure.h"
#include "farm/files.h"

namespace bulbfarm::farm {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kBarWidth = 30;

}  // namespace

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char text[32];
  if (s < 60)
    std::snprintf(text, sizeof text, "%lds", s);
  else if (s < 3600)
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  return text;
}

ProgressView::ProgressView(std::FILE* out, bool terminal, int total_frames, int already_done)
    : out_(out), terminal_(terminal), total_(total_frames), done_(already_done), start_(Clock::now()) {}

double ProgressView::frames_per_minute() const {
  const double minutes = seconds_since(start_) / 60;
  return minutes > 0 && done_this_run_ > 0 ? done_this_run_ / minutes : 0;
}

std::string ProgressView::eta_text() const {
  const double rate = frames_per_minute();
  const int remaining = total_ - done_ - failed_;
  if (remaining <= 0) return "0s";
  return rate > 0 ? format_duration(remaining / rate * 60) : "?";
}

std::string ProgressView::summary_text() const {
  char text[160];
  std::snprintf(text, sizeof text, "%d/%d frames, %.1f frames/min, ETA %s%s", done_, total_,
                frames_per_minute(), eta_text().c_str(),
                failed_ ? (", " + std::to_string(failed_) + " failed").c_str() : "");
  return text;
}

void ProgressView::clear_bar() {
  if (!terminal_) return;
  for (int i = 0; i < drawn_lines_; ++i) std::fputs("\033[A\033[2K", out_);
  std::fputs("\r", out_);
  drawn_lines_ = 0;
}

void ProgressView::event(const std::string& line) {
  changed_ = true;
  clear_bar();
  if (terminal_)
    std::fprintf(out_, "%s\n", line.c_str());
  else
    std::fprintf(out_, "[%s] %s\n", utc_timestamp().substr(11, 8).c_str(), line.c_str());
  std::fflush(out_);
  if (terminal_) draw(last_workers_, true);
}

void ProgressView::frame_done(int frame, int worker, double seconds) {
  changed_ = true;
  ++done_;
  ++done_this_run_;
  seconds_this_run_ += seconds;
  char text[200];
  std::snprintf(text, sizeof text, "frame %d done in %.2f s by worker %d (%s)", frame, seconds, worker,
                summary_text().c_str());
  if (terminal_)
    draw(last_workers_, true);
  else
    event(text);
}

void ProgressView::draw(const std::vector<WorkerView>& workers, bool force) {
  last_workers_ = workers;
  if (tick_ && !in_tick_) {  // the tick may show an event, which draws again
    in_tick_ = true;
    const bool changed = changed_;
    changed_ = false;
    tick_(changed);
    in_tick_ = false;
  }
  if (!terminal_) return;
  const auto now = Clock::now();
  if (!force && now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  clear_bar();
  const int filled = std::clamp(total_ > 0 ? done_ * kBarWidth / total_ : kBarWidth, 0, kBarWidth);
  std::string bar(kBarWidth, '.');
  std::fill_n(bar.begin(), filled, '#');
  std::fprintf(out_, "[%s] %s\n", bar.c_str(), summary_text().c_str());
  ++drawn_lines_;
  for (const WorkerView& w : workers) {
    if (w.frame < 0) {
      std::fprintf(out_, "  worker %d (pid %d): idle\n", w.index, w.pid);
    } else {
      // Rendering is the first 90% of an attempt (the renderer reports tiles done); then files are written.
      std::string phase = "writing files";
      if (w.fraction < 0.9)
        phase = "rendering " + std::to_string(static_cast<int>(w.fraction / 0.9 * 100)) + "%";
      std::fprintf(out_, "  worker %d (pid %d): frame %d, attempt %d, %s, %s\n", w.index, w.pid, w.frame,
                   w.attempt, format_duration(w.seconds).c_str(), phase.c_str());
    }
    ++drawn_lines_;
  }
  std::fflush(out_);
}

void ProgressView::finish() {
  clear_bar();
  std::fflush(out_);
}

}  // namespace bulbfarm::farm
