// Running a tool (ffmpeg, ffprobe, sbatch, squeue, scancel) as a child process: one helper for every
// caller, so that argument passing, descriptor hygiene and interruption behave the same everywhere.
#pragma once

#include <string>
#include <vector>

namespace bulbfarm::farm {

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

// The path of the executable `name` in this executable's directory (bulbfarm-compare and bulbfarm-report,
// the parts that load OpenImageIO, sit beside bulbfarm). Throws Error(kFailure) if /proc/self/exe is
// unreadable; whether the file exists is the caller's question.
std::string executable_beside_this(const std::string& name);

}  // namespace bulbfarm::farm
