// A frame attempt's log, DIR/logs/NAME.####.attempt-K.log: written as "<log>.part" while the attempt runs and
// renamed to its final name when it ends; whoever ends it (the worker, or the scheduler for a worker that
// died or was stopped) appends the outcome as the last line first. That line is what tells a failed attempt
// from one stopped from outside.
#pragma once

#include <string>
#include <string_view>

namespace bulbfarm::farm {

class Job;

// The outcomes an attempt's log ends with. A worker writes kAttemptDone or kAttemptFailed + why; the
// scheduler writes kSchedulerFailed + why for a worker that died or hung, and kAttemptInterrupted or
// kAttemptStopped for one it stopped (Ctrl-C or SIGTERM; the job stopping for another reason).
inline constexpr std::string_view kAttemptDone = "attempt done";
inline constexpr std::string_view kAttemptFailed = "attempt failed: ";
inline constexpr std::string_view kSchedulerFailed = "scheduler: attempt failed: ";
inline constexpr std::string_view kAttemptInterrupted = "scheduler: interrupted";
inline constexpr std::string_view kAttemptStopped = "scheduler: job stopped";

std::string partial_log_path(const std::string& log_path);
void finish_attempt_log(const std::string& log_path, std::string_view closing_line);

// The frame's attempts numbered below `attempt` that failed: finished logs whose outcome is kAttemptFailed
// or kSchedulerFailed. Neither an interrupted attempt nor an earlier success (a frame rendered again because
// its files were deleted or damaged) is one, nor a log whose farm was killed before it could say (closed by
// clean_up_after_crashes). A frame's record counts these plus the attempt that succeeded (issue 27: an
// interrupted frame rendered on resume was recorded as a second attempt, and "retried").
int failed_attempts_before(const Job& job, int frame, int attempt);

}  // namespace bulbfarm::farm
