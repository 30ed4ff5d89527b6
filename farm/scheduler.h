// The local farm's scheduler: N long-lived worker processes (fork + exec of this binary as
// `bulbfarm worker --job DIR --threads T`), frames handed out one at a time over pipes, poll() for replies,
// heartbeats and timeouts, retries, replacement of dead workers, SIGINT/SIGTERM.
#pragma once

#include <string>
#include <vector>

#include "farm/job.h"
#include "farm/journal.h"
#include "farm/progress.h"

namespace bulbfarm::farm {

struct SchedulerOptions {
  int workers = 1;
  int threads_per_worker = 1;
  int retries = 2;           // a frame gets 1 + retries attempts in one run
  double frame_timeout = 0;  // seconds; 0: auto (none until a frame finished, then max(600, 10 x slowest))
  double heartbeat_timeout = 15;  // seconds of silence after which a worker is presumed hung
  // Seconds a busy worker may go without reporting progress on its frame (the render reports about every
  // 2% of its tiles) before it is presumed hung, heartbeat or not; 0: never. The heartbeat comes from its
  // own thread, so only progress shows that the render itself moves.
  double stall_timeout = 600;
  std::string worker_exe = "/proc/self/exe";
};

struct SchedulerResult {
  std::vector<int> done;    // frames finished in this run
  std::vector<int> failed;  // frames that used up their attempts
  bool interrupted = false;
};

// Renders `frames` (in order, retrying failures) and returns what happened. Interruption (InterruptGuard
// must be alive) returns with interrupted = true after the workers are gone. A worker that reports the job
// directory unusable (disk full, read-only) stops the job: the workers are stopped, then Error is thrown.
SchedulerResult schedule_frames(const Job& job, const std::vector<int>& frames,
                                const SchedulerOptions& options, const Journal& journal,
                                ProgressView& progress);

// "killed by signal 9 (SIGKILL)", "exited with status 1"
std::string describe_wait_status(int status);

}  // namespace bulbfarm::farm
