#include "farm/report_refresh.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <thread>
#include <vector>

#include "base/measure.h"
#include "farm/files.h"
#include "farm/process.h"

namespace bulbfarm::farm {

namespace {
using Clock = std::chrono::steady_clock;
}

ReportRefresher::ReportRefresher(std::string job_dir, bool enabled)
    : job_dir_(std::move(job_dir)), enabled_(enabled) {
  if (!enabled_) return;
  try {
    exe_ = executable_beside_this("bulbfarm-report");
  } catch (const Error&) {
    exe_.clear();
  }
  if (exe_.empty() || ::access(exe_.c_str(), X_OK) != 0) exe_.clear();
}

ReportRefresher::~ReportRefresher() { stop_child(); }

void ReportRefresher::stop_child() {
  if (child_ <= 0) return;
  ::kill(child_, SIGKILL);
  while (::waitpid(child_, nullptr, 0) < 0 && errno == EINTR) {
  }
  for (const std::string& dir : {job_dir_ + "/report", job_dir_ + "/report/thumbs"})
    sweep_temp_files_of(dir, child_);
  child_ = -1;
}

bool ReportRefresher::start(const std::string& state) {
  const std::string log = job_dir_ + "/report/refresh.log";
  try {
    ensure_directory(job_dir_ + "/report");
  } catch (const Error&) {
    return false;  // the refresh itself says why, below, when it cannot write either
  }
  // Dies with the farm; its own process group, so that a Ctrl-C meant for the farm does not cut a page
  // short (the farm ends it); below the workers' priority.
  ChildSpec spec;
  spec.argv = {exe_, job_dir_, "--run-state", state, "--quiet"};
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  spec.err = log_fd >= 0 ? log_fd : kDevNull;
  spec.own_process_group = true;
  spec.nice = 10;
  pid_t pid = -1;
  try {
    pid = spawn_child(spec, "the report's refresh");
  } catch (const Error&) {
    if (log_fd >= 0) ::close(log_fd);
    return false;
  }
  if (log_fd >= 0) ::close(log_fd);
  child_ = pid;
  last_start_ = Clock::now();
  return true;
}

std::string ReportRefresher::reap(bool wait, double seconds) {
  if (child_ <= 0) return {};
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(child_, &status, WNOHANG);
    if (r == child_) break;
    if (r < 0 && errno != EINTR) {
      child_ = -1;
      return {};
    }
    if (!wait) return {};
    if (Clock::now() >= deadline) {
      stop_child();
      return "the report took longer than " + std::to_string(static_cast<int>(seconds)) +
             " s and was stopped; 'bulbfarm report " + job_dir_ + "' writes it";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  child_ = -1;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {};
  return "the report could not be written (bulbfarm-report " +
         std::string(WIFEXITED(status) ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                       : "was killed") +
         "; see " + job_dir_ + "/report/refresh.log); the render is not affected";
}

std::string ReportRefresher::poll(bool changed) {
  if (!enabled_ || exe_.empty()) return {};
  pending_ = pending_ || changed;
  std::string warning = reap(false, 0);
  if (child_ <= 0 && pending_ && seconds_since(last_start_) >= kIntervalSeconds) {
    pending_ = false;
    start("running");
  }
  // One warning per run: a report that cannot be written will not be written on the next try either.
  if (warning.empty() || warned_) return {};
  warned_ = true;
  return warning;
}

std::string ReportRefresher::finish(const std::string& state, double seconds, bool* ok) {
  *ok = false;
  if (!enabled_) return {};
  if (exe_.empty())
    return "no report: " + executable_beside_this("bulbfarm-report") +
           " is missing (it is built with bulbfarm and must sit beside it)";
  // A refresh in flight shows the running state and is about to be superseded: stop it, so that the last
  // page gets the whole time (its thumbnails half made are made again; its temporary files are swept).
  stop_child();
  if (!start(state)) return "the report could not be started; the render is not affected";
  std::string warning = reap(true, seconds);
  *ok = warning.empty();
  return *ok ? job_dir_ + "/report/index.html" : warning;
}

}  // namespace bulbfarm::farm
