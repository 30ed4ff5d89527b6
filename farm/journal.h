// journal.jsonl: an append-only log of what happened to a job, one JSON object per line, each line written
// with one write() on an O_APPEND descriptor and fsync'd, so a crash loses at most the line being written
// and never garbles an earlier one. Events: job_started, job_resumed, worker_started, worker_replaced,
// frame_started, frame_done, attempt_failed, frame_retried, frame_failed, job_interrupted, job_stopped,
// job_finished, video_written, video_failed.
#pragma once

#include <string>
#include <vector>

#include "renderer/scene/json_doc.h"

namespace bulbfarm::farm {

class Journal {
 public:
  explicit Journal(std::string path) : path_(std::move(path)) {}
  // Adds "time" and "event" to `fields` and appends the line. Throws OutputError if it cannot be written.
  void append(const std::string& event, Json fields = Json::object()) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Every line that is an event (a JSON object with a string "event" and "time", and an integer "frame"
// where it has one). A line only cut short (a crash while writing it) is skipped silently; any other bad
// line is skipped and, with `problems`, reported there as "PATH:LINE: what is wrong; line skipped".
std::vector<Json> read_journal(const std::string& path, std::vector<std::string>* problems = nullptr);

// A job's whole story: DIR/journal.jsonl and the journals of its Slurm tasks (DIR/slurm/journal-*.jsonl,
// one per task so that nodes never append to one file), merged in time order (stable for equal times).
std::vector<Json> read_job_journals(const std::string& job_dir, std::vector<std::string>* problems = nullptr);

}  // namespace bulbfarm::farm
