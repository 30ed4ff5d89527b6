// The record of a finished frame (records/NAME.####.json) and the one rule that says whether a frame is
// done: its record exists and parses, the EXR's recomputed pixel hash equals the record's, the PNG's bytes
// are the ones the record names, and the record belongs to this timeline's frame (scene hash).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "farm/job.h"

namespace bulbfarm::farm {

struct FrameRecord {
  int frame = 0;
  std::string exr;  // file names inside frames/
  std::string png;
  std::string pixel_sha1;  // film_pixel_hash == exr_pixel_hash of the EXR
  std::string png_sha1;    // SHA-1 of the PNG file's bytes (integrity, not identity across builds)
  std::string scene_hash;  // json_sha1 of the frame's evaluated scene JSON
  std::string build;       // build_fingerprint of the binary and SIMD path that rendered it
  std::string simd_target;
  std::string precision;
  double render_seconds = 0;  // render_frame alone
  double total_seconds = 0;   // the whole attempt: evaluate, render, write, hash
  uint64_t de_evaluations = 0;
  uint64_t peak_rss_kb = 0;  // the worker's peak resident set during this frame
  int attempts = 1;          // the attempt number that succeeded (counts over resumes)
  int threads = 0;
  int worker_pid = 0;
  std::string host;
  std::string finished;  // UTC timestamp

  Json to_json() const;
  // Throws Error(kFailure) if a field is missing or has the wrong type.
  static FrameRecord from_json(const Json& j);
};

// Reads and parses a record file; nullopt (with `why` set) if it is missing or unreadable.
std::optional<FrameRecord> load_record(const std::string& path, std::string* why = nullptr);

struct FrameCheck {
  bool done = false;
  std::string reason;  // why not done, for the journal and messages
  std::optional<FrameRecord> record;
  std::string exr_hash;  // recomputed, when the EXR could be read
};

// The full check (re-hashes the EXR and the PNG). `scene_hash` of the frame, if known, is compared too.
FrameCheck check_frame(const Job& job, int frame, const std::string& scene_hash = {});

// check_frame for each of `frames` (with their scene hashes), spread over `threads` threads (0: all cores):
// re-hashing a long job's EXRs is I/O and hashing, not rendering, and is worth doing in parallel.
// `stop` (may be null) is polled between frames; frames not checked when it says stop stay not done.
std::vector<FrameCheck> check_frames(const Job& job, const std::vector<int>& frames, int threads = 0,
                                     const std::function<bool()>& stop = nullptr);

}  // namespace bulbfarm::farm
