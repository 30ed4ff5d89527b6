// The chaos test: the real bulbfarm binary interrupted at random moments, again and again, each interruption
// followed by a rerun, and at the end the clean run's hashes, nothing partial or temporary left, no process
// of the job left running and no lock held.
//
// One program for both uses: ctest runs a short round count with a fresh seed each time (printed, so that a
// failure can be replayed with --seed), scripts/chaos.sh runs it long and keeps its summary. A seed fixes
// the sequence of actions and delays, not what they hit: on a busy machine the same delay lands in a
// different part of a frame, which is the point.
//
// A round is one `bulbfarm run` or `bulbfarm resume` of the job. After a random delay the driver applies a
// random action: SIGKILL a worker (the farm must replace it and go on, so another action follows), SIGKILL
// the farm (its workers must die with it), SIGTERM the farm (exit 130), or nothing (the run must finish).
// When a run finishes (exit 0) the job is checked against the clean run and started afresh, so that later
// rounds interrupt real work again. A final uninterrupted run ends the test.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "base/json_doc.h"
#include "tests/support/test_support.h"

namespace bulbfarm::chaos {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using test::quote;

// A broken promise of the farm: the driver stops and keeps the work directory for inspection.
struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Options {
  int count = 10;
  std::optional<uint64_t> seed;
  std::string work;  // empty: a fresh directory under $TMPDIR, removed when the test passes
  std::string timeline = std::string(BULBFARM_TEST_DATA) + "/farm/chaos.json";
  int workers = 2;
};

void usage_error(const std::string& text) {
  std::fprintf(stderr,
               "bulbfarm_chaos: %s\n"
               "usage: bulbfarm_chaos [--count N] [--seed S] [--work DIR] [--timeline FILE] [--workers N]\n",
               text.c_str());
  std::exit(2);
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) usage_error("missing value or unknown option: " + arg);
    const std::string value = argv[++i];
    char* end = nullptr;
    const unsigned long long number = std::strtoull(value.c_str(), &end, 10);
    const bool numeric = !value.empty() && *end == '\0';
    if (arg == "--count" && numeric && number >= 1)
      o.count = static_cast<int>(number);
    else if (arg == "--seed" && numeric)
      o.seed = number;
    else if (arg == "--workers" && numeric && number >= 1)
      o.workers = static_cast<int>(number);
    else if (arg == "--work")
      o.work = value;
    else if (arg == "--timeline")
      o.timeline = value;
    else
      usage_error("bad option: " + arg + " " + value);
  }
  return o;
}

// ---- processes -------------------------------------------------------------------------------------------

// The wait status of `pid` once it ends, if it ends before `deadline`.
std::optional<int> wait_until(pid_t pid, Clock::time_point deadline) {
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0 && errno != EINTR)
      throw Failure("waitpid " + std::to_string(pid) + ": " + std::strerror(errno));
    if (Clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::optional<int> wait_for(pid_t pid, double seconds) {
  return wait_until(pid, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(seconds)));
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const char* name = sigabbrev_np(WTERMSIG(status));
    return std::string("killed by SIG") + (name ? name : std::to_string(WTERMSIG(status)).c_str());
  }
  return "status " + std::to_string(status);
}

bool exited_with(int status, int code) { return WIFEXITED(status) && WEXITSTATUS(status) == code; }
bool killed_by(int status, int sig) { return WIFSIGNALED(status) && WTERMSIG(status) == sig; }

std::string joined(const std::vector<std::string>& args) {
  std::string text;
  for (const std::string& a : args) text += (text.empty() ? "" : " ") + a;
  return text;
}

bool is_worker(const std::vector<std::string>& args) { return args.size() > 1 && args[1] == "worker"; }

// A process that has ended and waits for its parent to collect its status.
bool is_zombie(pid_t pid) {
  const std::string stat = test::read_file("/proc/" + std::to_string(pid) + "/stat");
  const size_t comm_end = stat.rfind(')');  // "PID (COMM) STATE ...", COMM may hold anything
  return comm_end != std::string::npos && stat.compare(comm_end, 3, ") Z") == 0;
}

std::vector<pid_t> workers_of(pid_t farm) {
  std::vector<pid_t> workers;
  for (const auto& [pid, args] : test::children_of(farm))
    if (is_worker(args)) workers.push_back(pid);
  return workers;
}

// Every live process whose arguments name the job directory (workers, ffmpeg, a farm), whoever its parent.
std::map<pid_t, std::string> processes_of(const std::string& job_dir) {
  std::map<pid_t, std::string> found;
  std::error_code ec;
  for (fs::directory_iterator it("/proc", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(name));
    if (pid == ::getpid()) continue;
    const std::vector<std::string> args = test::process_args(pid);
    for (const std::string& a : args)
      if (a.find(job_dir) != std::string::npos) {
        found[pid] = joined(args);
        break;
      }
  }
  return found;
}

// ---- the job directory -----------------------------------------------------------------------------------

// Files that must not survive a run that ended by itself: temporaries of a rename (".NAME.tmp-PID", the
// video's ".sequence.tmp-PID" directory) and attempt logs still being written (".part"). Checked by name,
// independently of the farm's own sweep.
std::vector<std::string> leftovers(const std::string& job_dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(job_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const bool partial = name.size() > 5 && name.compare(name.size() - 5, 5, ".part") == 0;
    if (name.find(".tmp-") != std::string::npos || partial)
      found.push_back(fs::relative(it->path(), job_dir).string());
  }
  return found;
}

// Nobody may hold the job's lock once no process of the job is left: a held lock would refuse every rerun.
void expect_lock_free(const std::string& job_dir) {
  const std::string path = job_dir + "/job.lock";
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // never taken (the farm died before it got that far)
  const bool taken = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);
  if (!taken) throw Failure(path + " is still locked after every process of the job ended");
}

// Every frame's pixel hash, as `bulbfarm hashes` prints it (one "NAME.####.exr SHA1" line per frame).
std::string frame_hashes(const std::string& job_dir) {
  const auto r = test::bulbfarm("hashes " + quote(job_dir));
  if (r.exit_code != 0)
    throw Failure("bulbfarm hashes " + job_dir + ": exit " + std::to_string(r.exit_code) + "\n" + r.err);
  return r.out;
}

std::string tail(const std::string& path, size_t lines = 15) {
  const std::string text = test::read_file(path);
  size_t pos = text.size();
  for (size_t n = 0; pos > 0 && n <= lines; --pos)
    if (text[pos - 1] == '\n') ++n;
  return text.substr(pos);
}

// ---- the driver ------------------------------------------------------------------------------------------

enum class Action { kKillWorker, kKillFarm, kTermFarm, kLetFinish };
const char* const kActionNames[] = {"kill-worker", "kill-farm", "term-farm", "let-finish"};

struct Figures {
  int rounds = 0, runs = 0, resumes = 0;
  std::map<std::string, int> actions;   // by kind, as applied
  std::map<std::string, int> outcomes;  // how each round's run ended
  int term_before_handler = 0;          // SIGTERMs that came while bulbfarm was still being loaded
  int cycles = 0;                       // jobs rendered to the end and checked against the clean run
  int lost_attempts = 0;                // frame attempts begun and lost (from the records' attempt numbers)
  int redone = 0;                       // frames a rerun found with a trace but not done, and redid
  int leftovers_after_kill = 0;         // temporary and partial files a killed farm left for the next run
  int outlived_farm = 0;                // children of a dead farm that came back to us, each judged
};

class Chaos {
 public:
  Chaos(const Options& options, uint64_t seed) : o_(options), rng_(seed) {}

  void run() {
    const auto start = Clock::now();
    // Orphans of the farm are reparented to this process rather than to init, so that they can be judged.
    if (::prctl(PR_SET_CHILD_SUBREAPER, 1) != 0) throw Failure("cannot become a subreaper");
    fs::create_directories(o_.work + "/runs");
    job_ = fs::absolute(o_.work + "/job").string();
    reference();
    for (round_ = 1; round_ <= o_.count; ++round_) one_round();
    final_run();
    print_figures(seconds_since(start));
  }

 private:
  std::vector<std::string> farm_command(bool resume) const {
    std::vector<std::string> args = {BULBFARM_EXE};
    if (resume)
      args.insert(args.end(), {"resume", job_});
    else
      args.insert(args.end(), {"run", o_.timeline, "--job", job_});
    // Enough retries that three worker kills in one run cannot fail a frame: exit 3 would be a defect here.
    args.insert(args.end(), {"--workers", std::to_string(o_.workers), "--retries", "5"});
    return args;
  }

  std::string run_file(const std::string& what) const {
    return o_.work + "/runs/round-" + std::to_string(round_) + "." + what;
  }

  // The clean, uninterrupted run every interrupted job must end up equal to.
  void reference() {
    const std::string clean = fs::absolute(o_.work + "/clean").string();
    const auto t = Clock::now();
    const pid_t pid = test::spawn(
        {BULBFARM_EXE, "run", o_.timeline, "--job", clean, "--workers", std::to_string(o_.workers)},
        o_.work + "/runs/clean.out", o_.work + "/runs/clean.err");
    const auto status = wait_for(pid, 600);
    if (!status || !exited_with(*status, 0))
      throw Failure("the clean run did not succeed (" + (status ? describe(*status) : "still running") +
                    "):\n" + tail(o_.work + "/runs/clean.err"));
    clean_seconds_ = seconds_since(t);
    reference_hashes_ = frame_hashes(clean);
    golden_ = o_.work + "/clean.sha1";
    test::write_file(golden_, reference_hashes_);
    frames_ = static_cast<int>(std::count(reference_hashes_.begin(), reference_hashes_.end(), '\n'));
    std::printf("clean run: %d frames in %.2f s with %d workers\n", frames_, clean_seconds_, o_.workers);
  }

  Action pick_action(int worker_kills) {
    // Weights 3:3:3:1; at most three worker kills per run, then the run is let finish.
    const int roll = std::uniform_int_distribution<int>(0, 9)(rng_);
    if (roll < 3) return worker_kills < 3 ? Action::kKillWorker : Action::kLetFinish;
    if (roll < 6) return Action::kKillFarm;
    if (roll < 9) return Action::kTermFarm;
    return Action::kLetFinish;
  }

  // A fifth of the moments fall in the first quarter second (start-up: the lock, the sweep, the check of
  // the frames), the rest anywhere in the time of a whole clean run.
  double pick_delay() {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    return unit(rng_) < 0.2 ? 0.25 * unit(rng_) : clean_seconds_ * unit(rng_);
  }

  void one_round() {
    const bool resume = fs::exists(job_ + "/job.json") && std::uniform_int_distribution<int>(0, 1)(rng_);
    ++figures_.rounds;
    ++(resume ? figures_.resumes : figures_.runs);
    std::string line = "round " + std::to_string(round_) + ": " + (resume ? "resume" : "run");
    const auto started = Clock::now();
    farm_args_ = farm_command(resume);
    const pid_t farm = test::spawn(farm_args_, run_file("out"), run_file("err"));
    std::optional<int> status;
    int worker_kills = 0;
    Action last = Action::kLetFinish;
    char text[128];
    while (!status) {
      last = pick_action(worker_kills);
      if (last == Action::kLetFinish) {
        line += ", let finish";
        status = wait_for(farm, finish_limit());
        if (!status) fail_stuck(farm, "did not finish within " + std::to_string(finish_limit()) + " s");
        break;
      }
      const double delay = pick_delay();
      status = wait_for(farm, delay);
      // A worker kill takes the first worker alive from that moment on: there is none while the farm
      // starts them, and none once it makes the video (then the run ends first).
      std::vector<pid_t> workers;
      const auto give_up = Clock::now() + std::chrono::seconds(60);
      while (!status && last == Action::kKillWorker && (workers = workers_of(farm)).empty()) {
        if (Clock::now() > give_up) fail_stuck(farm, "had no worker and did not end for 60 s");
        status = wait_for(farm, 0.01);
      }
      if (status) {
        std::snprintf(text, sizeof text, ", ended before %s at +%.2f s", kActionNames[int(last)], delay);
        line += text;
        last = Action::kLetFinish;
        break;
      }
      const double at = seconds_since(started);
      ++figures_.actions[kActionNames[int(last)]];
      if (last == Action::kKillWorker) {
        const pid_t victim = workers[std::uniform_int_distribution<size_t>(0, workers.size() - 1)(rng_)];
        ::kill(victim, SIGKILL);
        ++worker_kills;
        std::snprintf(text, sizeof text, ", SIGKILL worker %d at %.2f s", int(victim), at);
        line += text;
        continue;  // the farm replaces the worker and goes on: another action follows
      }
      // Who the farm's children are, to judge them when they end after it (they are reparented to us).
      children_ = test::children_of(farm);
      ::kill(farm, last == Action::kKillFarm ? SIGKILL : SIGTERM);
      std::snprintf(text, sizeof text, ", %s farm at %.2f s",
                    last == Action::kKillFarm ? "SIGKILL" : "SIGTERM", at);
      line += text;
      // SIGTERM must stop the farm promptly; 60 s is a hang, not a slow machine.
      status = wait_for(farm, 60);
      if (!status) fail_stuck(farm, "did not stop within 60 s of " + std::string(kActionNames[int(last)]));
      ended_before_farm_.clear();
      for (const auto& [child, args] : children_)
        if (is_zombie(child)) ended_before_farm_.insert(child);
    }
    const std::string how = describe(*status);
    line += " -> " + how;
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
    ++figures_.outcomes[how];
    check_round_end(farm, *status, last);
  }

  // The dynamic loader runs before any code of bulbfarm can install a handler, and a SIGTERM then ends the
  // process by the signal (about 50 ms on a busy machine). That is harmless only if the farm had touched
  // nothing: it takes the job's lock (and writes its pid into it) after its handler is in place, so a farm
  // that got that far must have answered SIGTERM with exit 130.
  bool term_before_handler(pid_t farm, int status) {
    if (!killed_by(status, SIGTERM)) return false;
    const std::string holder = test::read_file(job_ + "/job.lock");
    if (std::atoi(holder.c_str()) == farm)
      throw Failure(
          "the farm took the job's lock, then SIGTERM killed it instead of ending it with exit 130");
    ++figures_.term_before_handler;
    return true;
  }

  double finish_limit() const { return 60 + 20 * clean_seconds_; }

  [[noreturn]] void fail_stuck(pid_t farm, const std::string& what) {
    ::kill(farm, SIGKILL);
    wait_for(farm, 10);
    throw Failure("the farm (pid " + std::to_string(farm) + ") " + what + "\n" + tail(run_file("err")));
  }

  // What each way of ending allows, then what every end requires: no process of the job left, no lock held.
  void check_round_end(pid_t farm, int status, Action last) {
    const bool finished = exited_with(status, 0);
    bool expected = finished;
    if (last == Action::kKillFarm) expected |= killed_by(status, SIGKILL);
    if (last == Action::kTermFarm) expected |= exited_with(status, 130) || term_before_handler(farm, status);
    if (!expected)
      throw Failure("the farm ended with " + describe(status) + " after " + kActionNames[int(last)] + "\n" +
                    tail(run_file("err")));
    expect_no_processes();
    expect_lock_free(job_);
    const std::vector<std::string> left = leftovers(job_);
    if (killed_by(status, SIGKILL)) {
      figures_.leftovers_after_kill += static_cast<int>(left.size());
    } else if (WIFEXITED(status) && !left.empty()) {
      // A farm that exited (done, or stopped by SIGTERM) swept what killed farms left and cleaned up after
      // itself. One that a SIGTERM ended while it was being loaded touched nothing, not even the sweep.
      throw Failure("after " + describe(status) + ", left in the job directory: " + joined(left));
    }
    if (finished) {
      expect_complete("round " + std::to_string(round_));
      fs::remove_all(job_);  // the next round starts a fresh job, so that there is work to interrupt
    }
  }

  // Workers die with their farm; a process of the job still there after a few seconds is an orphan. This
  // driver is the subreaper of everything the farm started, so a child that outlived the farm comes back to
  // it and says how it ended: killed (the kernel's parent-death signal), a worker that saw its pipe close,
  // or something else (an ffmpeg) that finished its work for a farm that was gone: an orphan too.
  void expect_no_processes() {
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    for (;;) {
      int status = 0;
      const pid_t child = ::waitpid(-1, &status, WNOHANG);
      if (child > 0) {
        ++figures_.outlived_farm;
        // Excused from dying by the signal: a child born after the snapshot (a worker replacing one); one
        // that had ended before its farm: a zombie when the farm was gone (an ffmpeg that the farm had not
        // yet waited for), or already exiting at the snapshot, when /proc shows no arguments for a process
        // that has let go of its memory (a report refresh in its last instant as the farm is killed); and
        // those that run bulbfarm's own code, which checks for its parent: a worker, and a fork not yet
        // exec'd (the farm's own arguments).
        const auto known = children_.find(child);
        const bool excused = known == children_.end() || ended_before_farm_.count(child) ||
                             known->second.empty() || is_worker(known->second) || known->second == farm_args_;
        if (!WIFSIGNALED(status) && !excused)
          throw Failure("pid " + std::to_string(child) + " (" + joined(known->second) +
                        ") outlived its farm and ended by itself (" + describe(status) + ")");
        continue;
      }
      const std::map<pid_t, std::string> left = processes_of(job_);
      if (left.empty() && child < 0) break;  // ECHILD: nothing of the farm's is left to come back
      if (Clock::now() >= deadline) {
        std::string names;
        for (const auto& [pid, args] : left) {
          names += "\n  pid " + std::to_string(pid) + ": " + args;
          ::kill(pid, SIGKILL);
        }
        throw Failure("processes of the job outlived the farm by 10 s:" + names);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    children_.clear();
  }

  // A finished job: every frame's hash is the clean run's, `verify` passes against the clean run's golden
  // file, the video is there. Also gathers what the interruptions cost.
  void expect_complete(const std::string& when) {
    const std::string hashes = frame_hashes(job_);
    if (hashes != reference_hashes_)
      throw Failure(when + ": the hashes differ from the clean run's:\n" + hashes + "clean:\n" +
                    reference_hashes_);
    const auto verify = test::bulbfarm("verify " + quote(job_) + " --golden " + quote(golden_));
    if (verify.exit_code != 0)
      throw Failure(when + ": bulbfarm verify: exit " + std::to_string(verify.exit_code) + "\n" + verify.out +
                    verify.err);
    bool video = false;
    for (const auto& entry : fs::directory_iterator(job_ + "/video"))
      video |= entry.path().extension() == ".mp4";
    if (!video) throw Failure(when + ": no video in " + job_ + "/video");
    ++figures_.cycles;
    for (const auto& entry : fs::directory_iterator(job_ + "/records"))
      figures_.lost_attempts += Json::parse(test::read_file(entry.path().string()))["attempt"].get<int>() - 1;
    std::istringstream journal(test::read_file(job_ + "/journal.jsonl"));
    std::string event;
    while (std::getline(journal, event)) {
      // A farm killed in the middle of an append leaves a torn line; the farm skips those, and so do we.
      const Json e = Json::parse(event, nullptr, /*allow_exceptions=*/false);
      if (!e.is_discarded() && e.value("event", "") == "job_resumed" && e.contains("redo"))
        figures_.redone += static_cast<int>(e["redo"].size());
    }
  }

  void final_run() {
    round_ = o_.count + 1;
    const pid_t farm =
        test::spawn(farm_command(fs::exists(job_ + "/job.json")), run_file("out"), run_file("err"));
    const auto status = wait_for(farm, finish_limit());
    if (!status)
      fail_stuck(farm, "did not finish the final run within " + std::to_string(finish_limit()) + " s");
    if (!exited_with(*status, 0))
      throw Failure("the final run ended with " + describe(*status) + "\n" + tail(run_file("err")));
    expect_no_processes();
    expect_lock_free(job_);
    const std::vector<std::string> left = leftovers(job_);
    if (!left.empty()) throw Failure("after the final run, left in the job directory: " + joined(left));
    expect_complete("the final run");
    std::printf("final run: exit 0, %d frames equal to the clean run's, verify passes, nothing left\n",
                frames_);
  }

  void print_figures(double seconds) const {
    const Figures& f = figures_;
    std::printf("chaos: %d rounds (%d run, %d resume) + a final run in %.0f s; %d frames, %d workers\n",
                f.rounds, f.runs, f.resumes, seconds, frames_, o_.workers);
    std::string actions;
    for (const auto& [kind, n] : f.actions)
      actions += (actions.empty() ? "" : ", ") + kind + " " + std::to_string(n);
    std::printf("  actions: %s\n", actions.c_str());
    std::string outcomes;
    for (const auto& [how, n] : f.outcomes)
      outcomes += (outcomes.empty() ? "" : ", ") + how + " " + std::to_string(n);
    std::printf("  runs ended: %s\n", outcomes.c_str());
    if (f.term_before_handler > 0)
      std::printf(
          "  (%d SIGTERM(s) came while bulbfarm was still being loaded, before it could handle one)\n",
          f.term_before_handler);
    std::printf("  %d jobs rendered to the end, each with the clean run's hashes and verified\n", f.cycles);
    std::printf("  cost: %d frame attempts lost and rendered again, %d frames found half-done and redone\n",
                f.lost_attempts, f.redone);
    std::printf(
        "  left behind by killed farms: %d temporary or partial files (swept by the next run), %d "
        "processes (each died with its farm)\n",
        f.leftovers_after_kill, f.outlived_farm);
    std::printf("  result: PASS\n");
  }

  const Options& o_;
  std::mt19937_64 rng_;
  std::string job_, golden_, reference_hashes_;
  double clean_seconds_ = 0;
  int frames_ = 0;
  int round_ = 0;
  std::vector<std::string> farm_args_;                  // the round's farm command
  std::map<pid_t, std::vector<std::string>> children_;  // the farm's, just before it was signalled
  std::set<pid_t> ended_before_farm_;                   // of those, the zombies when the farm was gone
  Figures figures_;
};

}  // namespace
}  // namespace bulbfarm::chaos

int main(int argc, char** argv) {
  using namespace bulbfarm::chaos;
  Options options = parse_options(argc, argv);
  const uint64_t seed = options.seed ? *options.seed : std::random_device{}();
  const bool own_work = options.work.empty();
  if (own_work) {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/bulbfarm-chaos-XXXXXX";
    if (!::mkdtemp(tmpl.data())) usage_error("cannot create a work directory under " + tmpl);
    options.work = tmpl;
  }
  std::printf("chaos: seed %llu, %d rounds, work directory %s\n", static_cast<unsigned long long>(seed),
              options.count, options.work.c_str());
  std::fflush(stdout);
  try {
    Chaos(options, seed).run();
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "chaos: FAILED (seed %llu; replay with --seed %llu): %s\n  kept %s\n",
                 static_cast<unsigned long long>(seed), static_cast<unsigned long long>(seed), e.what(),
                 options.work.c_str());
    return 1;
  }
  if (own_work) std::filesystem::remove_all(options.work);
  return 0;
}
