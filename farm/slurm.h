// The Slurm backend: bulbfarm hands frames to Slurm and keeps its own promises there. A submission is one
// array job over exactly the frames that are not done (the resume rule), a chunk of frames per task, and a
// finishing job (afterany) that verifies every frame and assembles the video, so nobody has to keep a
// terminal open. Each array task runs the local scheduler over its chunk with one worker (retries, stall
// and crash handling as on one machine) and writes records, logs and its own journal file into the shared
// job directory:
//
//   DIR/slurm/SUB.json             the submission: chunks, Slurm job ids, options (SUB = the array job id)
//   DIR/slurm/SUB.finished.json    what the finishing job found: done, failed, timed out, video
//   DIR/slurm/journal-SUB_TASK.jsonl   one journal per task (many nodes never append to one file)
//   DIR/logs/slurm-SUB_TASK.txt    a task's Slurm output; DIR/logs/slurm-FINISH.txt the finishing job's
//
// Contract: DIR and the bulbfarm executable are reachable at the same paths from every node.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "farm/job_runner.h"

namespace bulbfarm::farm {

struct SlurmOptions {
  std::string partition;                 // empty: the cluster's default
  int max_running = 0;                   // array throttle (%K); 0: none
  std::string time_limit;                // per task, in sbatch's --time format; empty: the partition's
  std::string mem;                       // per task, sbatch's --mem; empty: the partition's default
  int chunk = 0;                         // frames per array task; 0: auto
  std::vector<std::string> sbatch_args;  // passed through to both sbatch calls
};

struct Submission {
  std::string token;      // names its files: DIR/slurm/TOKEN.json, TOKEN.finished.json
  std::string id;         // the array job's id ("" when nothing was left to render)
  std::string finish_id;  // the finishing job's id
  std::vector<std::vector<int>> chunks;
  int already_done = 0;
};

// Submits what is not done and returns at once. Throws Error: kBadInput (bad timeline, an unknown
// partition), kFailure (sbatch missing or failing, a controller that does not answer).
Submission submit_to_slurm(const RunRequest& request, const SlurmOptions& options);

// `run --backend slurm`: submit, then follow the records in DIR with the progress view until the finishing
// job reports. Ctrl-C cancels the Slurm jobs and throws Error(kInterrupted). kFramesFailed as locally.
void run_on_slurm(const RunRequest& request, const SlurmOptions& options);

// The array task (bulbfarm slurm-task): renders its chunk of submission `id`; SLURM_ARRAY_TASK_ID says which.
int run_slurm_task(const std::string& job_dir, const std::string& id, const SchedulerOptions& scheduler);

// The finishing job (bulbfarm slurm-finish): verifies every frame, writes SUB.finished.json and the video.
int run_slurm_finish(const std::string& job_dir, const std::string& id, bool video, bool prores);

// Cancels every Slurm job of the job's submissions that is still queued or running; returns how many.
int cancel_slurm_jobs(const std::string& job_dir);

// The array's chunks: frames dealt out in turn to ceil(n / chunk) tasks (chunk 0: one per slot), never more
// than max_tasks (the cluster's MaxArraySize). Exposed for tests.
std::vector<std::vector<int>> make_chunks(const std::vector<int>& frames, int chunk, int slots,
                                          int max_tasks);

// For `status`: "queued", "running on NODE" per frame of the job's live submissions (empty without any).
std::vector<std::pair<int, std::string>> slurm_frame_states(const std::string& job_dir);

}  // namespace bulbfarm::farm
