#include "farm/worker.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "farm/attempt_log.h"
#include "farm/files.h"
#include "farm/frame_task.h"
#include "farm/journal.h"
#include "farm/protocol.h"

namespace bulbfarm::farm {

namespace {

// Replies to the scheduler, from the main thread and the heartbeat thread; one write() per line.
class ReplyChannel {
 public:
  explicit ReplyChannel(int fd) : fd_(fd) {}
  void send(const Message& m) {
    const std::string line = format_message(m) + "\n";
    std::lock_guard<std::mutex> lock(mutex_);
    ssize_t n;
    do n = ::write(fd_, line.data(), line.size());
    while (n < 0 && errno == EINTR);
    // The scheduler is gone (EPIPE, or SIGPIPE already ended us): nothing left to work for.
    if (n < 0) _exit(1);
  }

 private:
  int fd_;
  std::mutex mutex_;
};

class Heartbeat {
 public:
  explicit Heartbeat(ReplyChannel& channel) : channel_(channel), thread_([this] { loop(); }) {}
  ~Heartbeat() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  void stop() { stopped_ = true; }  // test-only "hang" fault

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!quit_) {
      wake_.wait_for(lock, std::chrono::seconds(1));
      if (!quit_ && !stopped_) channel_.send(Message{Message::kHeartbeat});
    }
  }
  ReplyChannel& channel_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool quit_ = false;
  std::atomic<bool> stopped_{false};
  std::thread thread_;
};

// The attempt's log file, also installed as stdout/stderr so that library messages land in it too. With
// the overlap two attempts' logs are open at once (one publishing, one rendering): stdout/stderr belong
// to the newest, and closing an older one leaves them alone.
class AttemptLog {
 public:
  AttemptLog(const std::string& log_path, int quiet_fd) : path_(log_path), quiet_fd_(quiet_fd) {
    const int fd =
        ::open(partial_log_path(log_path).c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd >= 0) {
      std::lock_guard lock(descriptors_mutex());
      file_ = ::fdopen(fd, "a");
      std::fflush(stdout);
      std::fflush(stderr);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      descriptors_owner() = this;
    }
  }
  ~AttemptLog() { close(""); }
  AttemptLog(const AttemptLog&) = delete;
  AttemptLog& operator=(const AttemptLog&) = delete;
  std::FILE* file() const { return file_ ? file_ : stderr; }
  void close(const std::string& closing_line) {
    {
      std::lock_guard lock(descriptors_mutex());
      if (!file_) return;
      std::fflush(stdout);
      std::fflush(stderr);
      std::fclose(file_);
      file_ = nullptr;
      if (quiet_fd_ >= 0 && descriptors_owner() == this) {
        ::dup2(quiet_fd_, 1);
        ::dup2(quiet_fd_, 2);
        descriptors_owner() = nullptr;
      }
    }
    finish_attempt_log(path_, closing_line);
  }

 private:
  static std::mutex& descriptors_mutex() {
    static std::mutex mutex;
    return mutex;
  }
  static const AttemptLog*& descriptors_owner() {
    static const AttemptLog* owner = nullptr;
    return owner;
  }
  std::string path_;
  int quiet_fd_;
  std::FILE* file_ = nullptr;
};

// Runs `step` of an attempt and returns the reply it earns: `success` if it returns (the attempt's log is
// closed if that is kDone, the end of the attempt), else the failure, with the log closed.
Message attempt_outcome(int frame, AttemptLog& log, const std::function<void()>& step,
                        Message::Kind success = Message::kDone) {
  Message reply;
  reply.frame = frame;
  try {
    step();
    reply.kind = success;
    if (success == Message::kDone) log.close(std::string(kAttemptDone));
  } catch (const OutputError& e) {
    reply.kind = Message::kFatal;
    reply.text = e.what();
    log.close(std::string(kAttemptFailed) + e.format());
  } catch (const Error& e) {
    reply.kind = Message::kError;
    reply.text = e.what();
    log.close(std::string(kAttemptFailed) + e.format());
  } catch (const std::exception& e) {
    reply.kind = Message::kError;
    reply.text = e.what();
    log.close(std::string(kAttemptFailed) + e.what());
  }
  return reply;
}

// Whether this worker publishes frame N while it renders frame N+1: only with more than one render thread
// (one thread's worker is meant to leave the other cores to other workers). $BULBFARM_OVERLAP=0 turns it
// off, to measure the difference (scripts/bench-farm.sh).
bool overlap_publishing(int threads) {
  const char* setting = std::getenv("BULBFARM_OVERLAP");
  if (setting && std::string(setting) == "0") return false;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return threads > 1 || (threads == 0 && cores > 1);
}

}  // namespace

int run_worker_loop(const std::string& job_dir, int threads) {
  // Keep the pipes on private descriptors; 0/1/2 become /dev/null (between frames) or the attempt log.
  const int command_fd = ::fcntl(0, F_DUPFD_CLOEXEC, 3);
  const int reply_fd = ::fcntl(1, F_DUPFD_CLOEXEC, 3);
  const int quiet_fd = ::open("/dev/null", O_RDWR | O_CLOEXEC);
  if (command_fd < 0 || reply_fd < 0 || quiet_fd < 0) return 1;
  ::dup2(quiet_fd, 0);
  ::dup2(quiet_fd, 1);
  ReplyChannel channel(reply_fd);
  Heartbeat heartbeat(channel);

  std::optional<Job> job;
  try {
    job = Job::open(job_dir);
  } catch (const std::exception& e) {
    Message fatal{Message::kFatal};
    fatal.text = std::string("worker cannot open the job: ") + e.what();
    channel.send(fatal);
    return 1;
  }
  ::dup2(quiet_fd, 2);
  Message ready{Message::kReady};
  ready.pid = static_cast<int>(::getpid());
  channel.send(ready);

  // With the overlap: the frame being published, on its own thread, which sends its own reply. It is
  // joined before the next publication starts (so at most two films are held) and before the worker ends
  // (so a frame that was rendered is published before "quit" or the end of stdin is obeyed).
  const bool overlap = overlap_publishing(threads);
  std::thread publisher;
  const auto finish_publishing = [&] {
    if (publisher.joinable()) publisher.join();
  };

  LineBuffer input;
  std::string line;
  char buffer[4096];
  for (;;) {
    if (!input.next_line(line)) {
      const ssize_t n = ::read(command_fd, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {  // the scheduler closed our stdin: done
        finish_publishing();
        return 0;
      }
      input.append(buffer, static_cast<size_t>(n));
      continue;
    }
    const Message command = parse_message(line);
    if (command.kind == Message::kQuit) {
      finish_publishing();
      return 0;
    }
    if (command.kind != Message::kFrame) continue;

    const int frame = command.frame;
    auto log = std::make_shared<AttemptLog>(job->log_path(frame, command.attempt), quiet_fd);
    FrameTaskOptions options;
    options.threads = threads;
    options.log = log->file();
    options.progress = [&channel, frame](double fraction) {
      Message progress{Message::kProgress};
      progress.frame = frame;
      progress.fraction = fraction;
      channel.send(progress);
    };
    options.stop_heartbeat = [&] { heartbeat.stop(); };
    if (!overlap) {
      channel.send(attempt_outcome(frame, *log,
                                   [&] { render_and_publish_frame(*job, frame, command.attempt, options); }));
      continue;
    }
    auto rendered = std::make_shared<std::optional<RenderedFrame>>();
    const Message render_outcome = attempt_outcome(
        frame, *log, [&] { *rendered = render_frame_attempt(*job, frame, command.attempt, options); },
        Message::kRendered);
    if (render_outcome.kind != Message::kRendered) {  // the attempt failed before it published anything
      channel.send(render_outcome);
      continue;
    }
    finish_publishing();
    channel.send(render_outcome);
    publisher = std::thread([&channel, &job, frame, log, options, rendered] {
      channel.send(attempt_outcome(frame, *log, [&] { publish_rendered_frame(*job, **rendered, options); }));
    });
  }
}

FrameRecord run_worker_once(const std::string& job_dir, int frame, int threads, int attempt, bool* rendered) {
  const Job job = Job::open(job_dir);
  job.make_directories();  // it writes: a frames/ or logs/ deleted since the run is made again
  const auto frames = job.frames();
  if (std::find(frames.begin(), frames.end(), frame) == frames.end())
    throw bad_input("frame " + std::to_string(frame) + " is not one of the job's frames (" +
                    job.settings().frames.to_string() + ")");
  const FrameCheck check = check_frame(job, frame);
  if (check.done) {
    if (rendered) *rendered = false;
    return *check.record;
  }
  if (attempt <= 0) attempt = job.next_attempt(frame);
  const Journal journal(job.journal_path());
  const std::string log_path = job.log_path(frame, attempt);
  journal.append(JournalEvent::kFrameStarted,
                 {{"frame", frame}, {"attempt", attempt}, {"pid", ::getpid()}, {"mode", "one-shot"}});
  std::FILE* log = std::fopen(partial_log_path(log_path).c_str(), "ae");
  FrameTaskOptions options;
  options.threads = threads;
  options.log = log ? log : stderr;
  try {
    FrameRecord record = render_and_publish_frame(job, frame, attempt, options);
    if (log) std::fclose(log);
    finish_attempt_log(log_path, kAttemptDone);
    journal.append(JournalEvent::kFrameDone, {{"frame", frame},
                                              {"attempt", attempt},
                                              {"pid", ::getpid()},
                                              {"render_seconds", record.render_seconds},
                                              {"pixel_sha1", record.pixel_sha1}});
    if (rendered) *rendered = true;
    return record;
  } catch (const std::exception& e) {
    if (log) std::fclose(log);
    finish_attempt_log(log_path, std::string(kAttemptFailed) + e.what());
    journal.append(JournalEvent::kAttemptFailed,
                   {{"frame", frame}, {"attempt", attempt}, {"reason", e.what()}, {"log", log_path}});
    throw;
  }
}

}  // namespace bulbfarm::farm
