#include "farm/scheduler.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <optional>
#include <thread>

#include "farm/attempt_log.h"
#include "farm/files.h"
#include "farm/interrupt.h"
#include "farm/process.h"
#include "farm/protocol.h"
#include "farm/record.h"

namespace bulbfarm::farm {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

struct WorkerSlot {
  int index = 0;  // 1-based, stable across replacements
  pid_t pid = -1;
  int to_fd = -1;
  int from_fd = -1;
  bool ready = false;  // sent "ready": it started properly
  LineBuffer input;
  int frame = -1;  // the frame it renders; -1: it can take one
  int attempt = 0;
  // The frame it publishes while it renders the next one ("rendered N" ... "done N"); -1: none. A worker
  // publishes at most one frame at a time, so it holds at most two.
  int publishing = -1;
  int publishing_attempt = 0;
  double fraction = 0;
  Clock::time_point dispatched, last_heard, last_progress;

  bool alive() const { return pid > 0; }
  bool rendering() const { return alive() && frame >= 0; }
  bool busy() const { return alive() && (frame >= 0 || publishing >= 0); }
};

// The clock the limits are measured on (dispatch, heartbeats, progress). Test-only fault switch: with
// $BULBFARM_FAULT_CLOCK naming a file, it runs as many seconds ahead of the real one as the file says (read
// at every look; absent or unreadable: none), so a test can let a limit pass once a worker is inside the
// fault it set up, and not before, however busy the machine. It never runs backwards.
class LimitClock {
 public:
  LimitClock() {
    if (const char* path = std::getenv("BULBFARM_FAULT_CLOCK")) path_ = path;
  }
  Clock::time_point now() {
    Clock::time_point t = Clock::now();
    if (!path_.empty()) {
      double ahead = 0;
      std::ifstream(path_) >> ahead;
      t += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(ahead));
    }
    last_ = std::max(last_, t);
    return last_;
  }

 private:
  std::string path_;
  Clock::time_point last_{};
};

// Waits for `pid` up to `seconds`, then SIGKILLs it; returns the wait status.
int reap(pid_t pid, double seconds) {
  int status = 0;
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0 && errno != EINTR) return 0;
    if (Clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

class Scheduler {
 public:
  Scheduler(const Job& job, const std::vector<int>& frames, const SchedulerOptions& options,
            const Journal& journal, ProgressView& progress)
      : job_(job),
        options_(options),
        journal_(journal),
        progress_(progress),
        pending_(frames.begin(), frames.end()) {
    for (int frame : frames) next_attempt_[frame] = job.next_attempt(frame);
  }

  SchedulerResult run() {
    const int count = std::max(1, std::min<int>(options_.workers, static_cast<int>(pending_.size())));
    slots_.resize(count);
    try {
      for (int i = 0; i < count; ++i) {
        slots_[i].index = i + 1;
        spawn(slots_[i]);
        journal_.append(JournalEvent::kWorkerStarted, {{"worker", slots_[i].index}, {"pid", slots_[i].pid}});
      }
      while (!stop_error_ && !InterruptGuard::interrupted() && (!pending_.empty() || any_busy())) {
        dispatch();
        wait_and_read();
        check_timeouts();
        progress_.draw(views());
      }
    } catch (...) {
      shut_down();  // a journal that cannot be written must not leave the workers running
      throw;
    }
    result_.interrupted = InterruptGuard::interrupted() && !stop_error_;
    shut_down();
    if (stop_error_) throw *stop_error_;
    return result_;
  }

 private:
  bool any_busy() const {
    return std::any_of(slots_.begin(), slots_.end(), [](const WorkerSlot& s) { return s.busy(); });
  }

  std::vector<WorkerView> views() {
    std::vector<WorkerView> out;
    const auto now = clock_.now();
    for (const WorkerSlot& s : slots_) {
      if (!s.alive()) continue;
      WorkerView v;
      v.index = s.index;
      v.pid = s.pid;
      v.frame = s.frame;
      v.attempt = s.attempt;
      v.fraction = s.fraction;
      if (s.rendering()) v.seconds = seconds_between(s.dispatched, now);
      out.push_back(v);
    }
    return out;
  }

  void spawn(WorkerSlot& slot) {
    int to_child[2], from_child[2];
    if (::pipe2(to_child, O_CLOEXEC) != 0)
      throw failure(std::string("cannot create a pipe: ") + std::strerror(errno));
    if (::pipe2(from_child, O_CLOEXEC) != 0) {
      ::close(to_child[0]);
      ::close(to_child[1]);
      throw failure(std::string("cannot create a pipe: ") + std::strerror(errno));
    }
    // A worker must not outlive its scheduler; its stderr is the farm's.
    ChildSpec spec;
    spec.argv = {options_.worker_exe, "worker",    "--job",
                 job_.dir(),          "--threads", std::to_string(options_.threads_per_worker)};
    spec.in = to_child[0];
    spec.out = from_child[1];
    spec.err = kInherit;
    pid_t pid = -1;
    try {
      pid = spawn_child(spec, "a worker process");
    } catch (const Error&) {
      for (const int fd : {to_child[0], to_child[1], from_child[0], from_child[1]}) ::close(fd);
      throw;
    }
    ::close(to_child[0]);
    ::close(from_child[1]);
    ::fcntl(from_child[0], F_SETFL, ::fcntl(from_child[0], F_GETFL) | O_NONBLOCK);
    slot.pid = pid;
    slot.to_fd = to_child[1];
    slot.from_fd = from_child[0];
    slot.ready = false;
    slot.input = LineBuffer();
    slot.frame = -1;
    slot.publishing = -1;
    slot.last_heard = clock_.now();
  }

  void dispatch() {
    for (WorkerSlot& slot : slots_) {
      if (pending_.empty()) return;
      // Only to workers that said "ready": a frame's clock must not include the process start.
      if (!slot.alive() || slot.rendering() || !slot.ready) continue;
      const int frame = pending_.front();
      pending_.pop_front();
      slot.frame = frame;
      slot.attempt = next_attempt_[frame]++;
      slot.fraction = 0;
      slot.dispatched = slot.last_heard = slot.last_progress = clock_.now();
      Message m{Message::kFrame};
      m.frame = frame;
      m.attempt = slot.attempt;
      const std::string line = format_message(m) + "\n";
      // A failed write means the worker is dead; its EOF arrives through poll() and fails the attempt.
      [[maybe_unused]] ssize_t n = ::write(slot.to_fd, line.data(), line.size());
      journal_.append(
          JournalEvent::kFrameStarted,
          {{"frame", frame}, {"attempt", slot.attempt}, {"worker", slot.index}, {"pid", slot.pid}});
    }
  }

  void wait_and_read() {
    std::vector<pollfd> fds;
    std::vector<WorkerSlot*> owners;
    fds.push_back({InterruptGuard::wake_fd(), POLLIN, 0});
    owners.push_back(nullptr);
    for (WorkerSlot& slot : slots_) {
      if (!slot.alive()) continue;
      fds.push_back({slot.from_fd, POLLIN, 0});
      owners.push_back(&slot);
    }
    const int ready = ::poll(fds.data(), fds.size(), 200);
    if (ready <= 0) return;  // timeout or EINTR: the loop checks the interrupt flag
    for (size_t i = 1; i < fds.size(); ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      WorkerSlot& slot = *owners[i];
      char buffer[4096];
      bool closed = false;
      for (;;) {
        const ssize_t n = ::read(slot.from_fd, buffer, sizeof buffer);
        if (n > 0) {
          slot.input.append(buffer, static_cast<size_t>(n));
          continue;
        }
        if (n < 0 && errno == EINTR) continue;
        closed = n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK);
        break;
      }
      std::string line;
      while (slot.alive() && slot.input.next_line(line)) handle(slot, parse_message(line));
      if (closed && slot.alive()) worker_died(slot, std::nullopt);
    }
  }

  void handle(WorkerSlot& slot, const Message& m) {
    slot.last_heard = clock_.now();
    switch (m.kind) {
      case Message::kReady:
        slot.ready = true;
        startup_failures_ = 0;
        break;
      case Message::kProgress:
        if (m.frame == slot.frame) {
          slot.fraction = m.fraction;
          slot.last_progress = slot.last_heard;
        }
        break;
      case Message::kRendered:
        if (m.frame == slot.frame && slot.publishing < 0) {
          slot.publishing = slot.frame;
          slot.publishing_attempt = slot.attempt;
          slot.frame = -1;
        }
        break;
      case Message::kDone:
      case Message::kError:
        if (m.frame >= 0 && (m.frame == slot.frame || m.frame == slot.publishing)) {
          const bool published = m.frame == slot.publishing;
          const int frame = m.frame, attempt = published ? slot.publishing_attempt : slot.attempt;
          (published ? slot.publishing : slot.frame) = -1;
          if (m.kind == Message::kDone)
            frame_done(slot, frame, attempt);
          else
            attempt_failed(frame, attempt, m.text, /*log_finished=*/true);
        }
        break;
      case Message::kFatal:
        stop_error_ = OutputError(m.text, "free space or fix the permissions of " + job_.dir() +
                                              ", then run 'bulbfarm resume " + job_.dir() + "'");
        break;
      default:
        break;  // heartbeat, or noise: both count as a sign of life
    }
  }

  void frame_done(const WorkerSlot& slot, int frame, int attempt) {
    std::string why;
    const auto record = load_record(job_.record_path(frame), &why);
    if (!record || record->pixel_sha1.empty()) {
      attempt_failed(frame, attempt, "the worker reported the frame done but its record is not valid: " + why,
                     true);
      return;
    }
    slowest_ = std::max(slowest_, record->total_seconds);
    result_.done.push_back(frame);
    journal_.append(JournalEvent::kFrameDone, {{"frame", frame},
                                               {"attempt", attempt},
                                               {"worker", slot.index},
                                               {"pid", slot.pid},
                                               {"render_seconds", record->render_seconds},
                                               {"pixel_sha1", record->pixel_sha1}});
    progress_.frame_done(frame, slot.index, record->total_seconds);
  }

  // Stopped from outside: not the frame's failure, neither retried nor counted (attempt_log.h).
  void attempt_interrupted(int frame, int attempt, std::string_view outcome) {
    finish_attempt_log(job_.log_path(frame, attempt), outcome);
    journal_.append(JournalEvent::kAttemptInterrupted, {{"frame", frame}, {"attempt", attempt}});
  }

  // One attempt of `frame` failed: retry it (first in line) or give up after 1 + retries attempts.

  void attempt_failed(int frame, int attempt, const std::string& reason, bool log_finished) {
    const std::string log = job_.log_path(frame, attempt);
    if (!log_finished) finish_attempt_log(log, std::string(kSchedulerFailed) + reason);
    journal_.append(JournalEvent::kAttemptFailed,
                    {{"frame", frame}, {"attempt", attempt}, {"reason", reason}, {"log", log}});
    const int failures = ++failures_[frame];
    if (failures <= options_.retries) {
      journal_.append(JournalEvent::kFrameRetried, {{"frame", frame}, {"attempt", next_attempt_[frame]}});
      progress_.event("frame " + std::to_string(frame) + " attempt " + std::to_string(attempt) + " failed (" +
                      reason + "); retrying");
      pending_.push_front(frame);
    } else {
      journal_.append(JournalEvent::kFrameFailed,
                      {{"frame", frame}, {"attempts", failures}, {"reason", reason}, {"log", log}});
      progress_.event("frame " + std::to_string(frame) + " FAILED after " + std::to_string(failures) +
                      " attempts (" + reason + "); log: " + log);
      progress_.frame_failed();
      result_.failed.push_back(frame);
    }
  }

  void close_slot(WorkerSlot& slot) {
    if (slot.to_fd >= 0) ::close(slot.to_fd);
    if (slot.from_fd >= 0) ::close(slot.from_fd);
    slot.to_fd = slot.from_fd = -1;
    slot.pid = -1;
    slot.frame = -1;
    slot.publishing = -1;
  }

  // The worker's pipe closed, or we killed it (`cause` says why). Its frame attempt fails; it is replaced
  // while work remains.
  void worker_died(WorkerSlot& slot, const std::optional<std::string>& cause) {
    const pid_t pid = slot.pid;
    if (cause) ::kill(pid, SIGKILL);
    const int status = reap(pid, 1.0);
    // What it was writing when it died would otherwise stay until the next run's sweep, after a run that
    // ends well. Only its own files: the other workers are writing theirs.
    for (const std::string& dir : {job_.frames_dir(), job_.records_dir(), job_.cache_dir()})
      sweep_temp_files_of(dir, pid);
    const std::string what =
        cause ? *cause : "worker " + std::to_string(pid) + " " + describe_wait_status(status);
    // Both frames it held are lost: the one it published (first: it was dispatched first) and the one it
    // rendered.
    const std::pair<int, int> lost[] = {{slot.publishing, slot.publishing_attempt},
                                        {slot.frame, slot.attempt}};
    const bool was_ready = slot.ready;
    close_slot(slot);
    if (InterruptGuard::interrupted()) {
      for (const auto& [frame, attempt] : lost)
        if (frame >= 0) attempt_interrupted(frame, attempt, kAttemptInterrupted);
      return;
    }
    for (const auto& [frame, attempt] : lost)
      if (frame >= 0) attempt_failed(frame, attempt, what, false);
    if (!was_ready && ++startup_failures_ >= 3) {
      stop_error_ = failure("worker processes die as they start (" + what + ")",
                            "run 'bulbfarm worker --job " + job_.dir() + " --frame N' to see the error");
      return;
    }
    if (pending_.empty() || stop_error_) return;
    spawn(slot);
    journal_.append(JournalEvent::kWorkerReplaced,
                    {{"worker", slot.index}, {"old_pid", pid}, {"pid", slot.pid}, {"reason", what}});
    progress_.event("worker " + std::to_string(slot.index) + " (pid " + std::to_string(pid) + ") " +
                    (cause ? *cause : describe_wait_status(status)) + "; replaced by pid " +
                    std::to_string(slot.pid));
  }

  double frame_timeout() const {
    if (options_.frame_timeout > 0) return options_.frame_timeout;
    return result_.done.empty() ? 0 : std::max(600.0, 10 * slowest_);
  }

  // A starting process (loading libraries on a busy machine) gets longer than a running one to speak.
  double silence_limit(const WorkerSlot& slot) const {
    return slot.ready ? options_.heartbeat_timeout : std::max(options_.heartbeat_timeout, 60.0);
  }

  void check_timeouts() {
    const auto now = clock_.now();
    const double timeout = frame_timeout();
    for (WorkerSlot& slot : slots_) {
      if (!slot.alive()) continue;
      char text[160];
      // The limits are the rendered frame's; a publication has only the heartbeat's.
      if (slot.rendering() && timeout > 0 && seconds_between(slot.dispatched, now) > timeout) {
        std::snprintf(text, sizeof text, "killed: frame %d passed its timeout of %.0f s", slot.frame,
                      timeout);
        worker_died(slot, std::string(text));
      } else if (slot.rendering() && options_.stall_timeout > 0 &&
                 seconds_between(slot.last_progress, now) > options_.stall_timeout) {
        std::snprintf(text, sizeof text, "killed: frame %d made no progress for %.0f s", slot.frame,
                      options_.stall_timeout);
        worker_died(slot, std::string(text));
      } else if (seconds_between(slot.last_heard, now) > silence_limit(slot)) {
        std::snprintf(text, sizeof text, "killed: no heartbeat for %.0f s", silence_limit(slot));
        worker_died(slot, std::string(text));
      }
    }
  }

  void shut_down() {
    const bool hard = InterruptGuard::interrupted() || stop_error_;
    for (WorkerSlot& slot : slots_) {
      if (!slot.alive()) continue;
      if (hard) ::kill(slot.pid, SIGTERM);
      ::close(slot.to_fd);  // a worker between frames exits when its stdin closes
      slot.to_fd = -1;
    }
    for (WorkerSlot& slot : slots_) {
      if (!slot.alive()) continue;
      reap(slot.pid, hard ? 2.0 : 10.0);
      for (const auto& [frame, attempt] :
           {std::pair{slot.publishing, slot.publishing_attempt}, std::pair{slot.frame, slot.attempt}})
        if (frame >= 0)
          attempt_interrupted(frame, attempt,
                              InterruptGuard::interrupted() ? kAttemptInterrupted : kAttemptStopped);
      close_slot(slot);
    }
  }

  const Job& job_;
  const SchedulerOptions& options_;
  const Journal& journal_;
  ProgressView& progress_;
  std::deque<int> pending_;
  std::map<int, int> next_attempt_;
  std::map<int, int> failures_;
  std::vector<WorkerSlot> slots_;
  SchedulerResult result_;
  std::optional<Error> stop_error_;
  double slowest_ = 0;
  int startup_failures_ = 0;
  LimitClock clock_;
};

}  // namespace

std::string describe_wait_status(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = sigabbrev_np(sig);
    return "was killed by signal " + std::to_string(sig) +
           (name ? std::string(" (SIG") + name + ")" : std::string());
  }
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "ended (status " + std::to_string(status) + ")";
}

SchedulerResult schedule_frames(const Job& job, const std::vector<int>& frames,
                                const SchedulerOptions& options, const Journal& journal,
                                ProgressView& progress) {
  if (frames.empty()) return {};
  Scheduler scheduler(job, frames, options, journal, progress);
  return scheduler.run();
}

}  // namespace bulbfarm::farm
