// `bulbfarm run` and `bulbfarm resume`: open or create the job, take its lock, find what is not done (by
// re-hashing), farm it out, report, and assemble the video once every frame verifies.
#pragma once

#include <optional>
#include <string>

#include "farm/frame_range.h"
#include "farm/scheduler.h"

namespace bulbfarm::farm {

struct RunRequest {
  std::string timeline_path;  // empty: resume the job in job_dir with its frozen timeline
  std::string job_dir;
  std::optional<FrameSelection> frames;  // empty: the job's (new job: the timeline's output.frames)
  std::optional<std::string> display, view;
  SchedulerOptions scheduler;
  bool video = true;
  bool prores = false;
  bool terminal = false;  // progress bar instead of log lines
};

// Returns when every frame is done (and the video made, if asked). Throws Error: kBadInput (bad timeline,
// refused job), kFailure (I/O, ffmpeg), kFramesFailed (some frames failed; the rest is done),
// kInterrupted (SIGINT/SIGTERM; resumable).
void run_job(const RunRequest& request);

// The default job directory for a timeline: jobs/<file stem>.
std::string default_job_dir(const std::string& timeline_path);

}  // namespace bulbfarm::farm
