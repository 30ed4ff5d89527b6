// journal.jsonl: an append-only log of what happened to a job, one JSON object per line, each line written
// with one write() on an O_APPEND descriptor and fsync'd, so a crash loses at most the line being written
// and never garbles an earlier one. The events are JournalEvent's; docs/farm.md describes each.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/json_doc.h"

namespace bulbfarm::farm {

// Every event a journal line can name. Its name in the file ("frame_done") is journal_event_name's: the
// one place the names are spelled, for writers and readers alike.
enum class JournalEvent {
  kJobStarted,
  kJobResumed,
  kWorkerStarted,
  kWorkerReplaced,
  kFrameStarted,
  kFrameDone,
  kAttemptFailed,
  kAttemptInterrupted,
  kFrameRetried,
  kFrameFailed,
  kJobInterrupted,
  kJobStopped,
  kJobFinished,
  kVideoWritten,
  kVideoFailed,
  kSlurmSubmitted,
  kSlurmCancelled,
  kSlurmFinished,
  kTaskStarted,
  kTaskFinished,
};
const char* journal_event_name(JournalEvent event);
// The event a journal line names; nullopt for one this build does not know (a newer bulbfarm's).
std::optional<JournalEvent> journal_event_of(const Json& line);

class Journal {
 public:
  explicit Journal(std::string path) : path_(std::move(path)) {}
  // Adds "time" and "event" to `fields` and appends the line. Throws OutputError if it cannot be written.
  void append(JournalEvent event, Json fields = Json::object()) const;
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
