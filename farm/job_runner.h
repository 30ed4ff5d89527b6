// `bulbfarm run` and `bulbfarm resume`: open or create the job, take its lock, find what is not done (by
// re-hashing), farm it out, report, and assemble the video once every frame verifies.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "farm/frame_range.h"
#include "farm/job.h"
#include "farm/job_lock.h"
#include "farm/scheduler.h"

namespace bulbfarm::farm {

struct RunRequest {
  std::string timeline_path;  // empty: resume the job in job_dir with its frozen timeline
  std::string job_dir;
  std::optional<FrameSelection> frames;  // empty: the job's (new job: the timeline's output.frames)
  std::optional<std::string> display, view;
  SchedulerOptions scheduler;
  // Unset: what the job remembers (job.h, JobDeliverables; a new job's defaults). Set: remembered from now
  // on.
  std::optional<bool> video, prores;
  std::optional<bool> report;  // keep DIR/report/index.html current (report_refresh.h)
  bool terminal = false;       // progress bar instead of log lines
  // Called on the run's thread when frames finished or failed: (frames done, failed, in the job; on Slurm
  // failed is 0: the finishing job judges). It must not throw (the workers would be left running); to stop
  // the run it raises SIGINT, as Ctrl-C does.
  std::function<void(int done, int failed, int total)> on_progress;
};

// The part of a run before any frame is rendered, shared by every backend: the timeline loaded (bad input
// fails before anything is created), the job opened or created under its lock, what crashed processes
// left swept away, and the frames that are not done (the files alone decide: record + matching pixel hash).
struct PreparedJob {
  std::unique_ptr<JobLock> lock;
  std::unique_ptr<Job> job;
  bool resumed = false;
  std::vector<int> to_render;
  int already_done = 0;
  Json redo = Json::object();  // frame -> why a frame that left a trace is redone
};
PreparedJob prepare_job(const RunRequest& request);

// Removes what killed processes left behind: temporary files, and attempt logs that never got their
// closing line (renamed to their final name with a note).
void clean_up_after_crashes(const Job& job);

// Returns when every frame is done (and the video made, if asked). Throws Error: kBadInput (bad timeline,
// refused job), kFailure (I/O, ffmpeg), kFramesFailed (some frames failed; the rest is done),
// kInterrupted (SIGINT/SIGTERM; resumable).
void run_job(const RunRequest& request);

// The default job directory for a timeline: jobs/<file stem>.
std::string default_job_dir(const std::string& timeline_path);

}  // namespace bulbfarm::farm
