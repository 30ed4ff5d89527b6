// Child processes: the workers, the report's refreshes, and the tools (ffmpeg, ffprobe, sbatch, squeue,
// scancel). One way to start them, so that argument passing, descriptor hygiene, signals and dying with
// the farm behave the same everywhere. (`bench`'s peak-RSS child is the one exception: posix_spawn, whose
// vfork leaves the parent's peak out of the child's ru_maxrss; bench/runner/benchmark.cpp.)
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace bulbfarm::farm {

// Where a child's standard stream goes: one of our descriptors, /dev/null, or the parent's own.
inline constexpr int kDevNull = -1;
inline constexpr int kInherit = -2;

struct ChildSpec {
  std::vector<std::string> argv;  // argv[0] is the program's path (no PATH search, no shell)
  int in = kDevNull, out = kDevNull, err = kInherit;
  bool own_process_group = false;  // a Ctrl-C meant for the farm does not reach it
  int nice = 0;                    // its nice value (setpriority); 0 leaves the parent's
};

// Starts `spec` as a child that is killed when this process dies (PR_SET_PDEATHSIG), with default signal
// dispositions and no signal blocked. The descriptors of ours it gets are only in, out and err: every
// other one the farm opens is close-on-exec. Throws Error(kFailure), naming `what`, when fork fails.
pid_t spawn_child(const ChildSpec& spec, const std::string& what);

struct ProcessResult {
  int status = 0;   // the wait status (WIFEXITED / WEXITSTATUS apply)
  std::string out;  // everything the child wrote to stdout
  std::string err;  // its stderr, when no log path was given
};

// Runs `program args...` (no shell) with stdout captured and stderr appended to `log_path`, or captured
// into `err` when `log_path` is empty. Honours SIGINT/SIGTERM (the child is killed and Error(kInterrupted)
// thrown). Throws Error(kFailure) when the child cannot be started.
ProcessResult run_tool(const std::string& program, const std::vector<std::string>& args,
                       const std::string& log_path = {});

// The exit code of a wait status: WEXITSTATUS, or 128 + the signal.
int exit_code_of(int status);

// The path of the executable `name` in bulbfarm's directory: this executable's (bulbfarm-compare and
// bulbfarm-report, the parts that load OpenImageIO, sit beside bulbfarm), or the one set_tools_dir named.
// Throws Error(kFailure) if /proc/self/exe is unreadable; whether the file exists is the caller's question.
std::string executable_beside_this(const std::string& name);
// For a process that is not bulbfarm (the Python module in python3): where bulbfarm's executables are, for
// the workers, the Slurm tasks and the report a job starts. Empty: this executable's directory.
void set_tools_dir(const std::string& dir);

}  // namespace bulbfarm::farm
