// Looking at a job without rendering: `bulbfarm status`, `verify`, `hashes`.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace bulbfarm::farm {

// How a job stands, as `bulbfarm status` prints it (and Python's Job.status() returns it).
struct JobStatus {
  std::string dir, timeline;
  std::string frames;  // the job's frame selection, "A-B" or "A-BxSTEP"
  int frame_count = 0, width = 0, height = 0;
  double fps = 0;
  std::string files;   // "DIR/frames/NAME.####.{exr,png}"
  std::string output;  // what each frame's files hold (passes, compression)
  std::vector<int> done, not_done;
  struct Failed {
    int frame = 0;
    int attempts = 0;
    std::string last_log;  // empty: none
  };
  std::vector<Failed> failed;                      // frames whose last attempt in the journal failed
  std::map<int, std::string> why_not_done;         // frames that left a trace: why they do not count as done
  std::vector<std::pair<int, std::string>> slurm;  // frames not done, squeue's state of their task
  double render_seconds = 0, slowest_seconds = 0;  // of the frames done, from their records
  uint64_t peak_rss_kb = 0;
  int farm_pid = 0;  // the process holding the job's lock; 0: no farm runs it
  std::vector<std::string> videos;
};
// Journal lines that are not events are skipped, each with a line naming PATH:LINE on `warnings`.
JobStatus job_status(const std::string& job_dir, std::vector<std::string>* warnings);

// Counts (done: the EXR proven to hold the record's pixels, as verify and resume decide), failed frames with
// their logs, why frames that left a trace are not done, whether a farm runs it, the video. Journal lines
// that are not events are skipped with a warning on `warnings` naming PATH:LINE (the journal is history, not
// truth).
void print_status(const std::string& job_dir, std::FILE* out, std::FILE* warnings = stderr);

// Checks every frame against its record (record.h: by the EXR's byte digest, decoding where that differs;
// `deep`: always decoding and re-hashing) and, if `golden_path` is set, against the golden file.
// Prints one line per problem and a summary; throws Error(kFramesFailed) listing the frames that differ.
void verify_job(const std::string& job_dir, const std::string& golden_path, std::FILE* out,
                bool deep = false);

// The golden file of a job: one line per frame, "NAME.####.exr SHA1", in frame order, from re-hashed EXRs.
// Throws Error(kFramesFailed) if a frame is not done (a golden file of a partial job would lie).
std::string golden_text(const std::string& job_dir);

// Parses a golden file: file name -> SHA-1. Blank and whitespace-only lines, lines starting with '#',
// CRLF ends and tabs are accepted. Throws Error(kBadInput) naming file:line for a bad line (not two
// words, not a 40-digit hex hash) and for a name already on an earlier line.
std::map<std::string, std::string> parse_golden(const std::string& text, const std::string& file_name);

}  // namespace bulbfarm::farm
