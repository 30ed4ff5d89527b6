// The record of a finished frame (records/NAME.####.json) and the one rule that says whether a frame is
// done: its record exists and parses, the EXR on disk holds the record's pixels, the PNG's bytes are the
// ones the record names (when the job writes PNGs), and the record belongs to this timeline's frame (scene
// hash).
//
// "Holds the record's pixels" is proven one of two ways, and both prove the same thing:
//   - fast: the record's exr_seal equals exr_seal(EXR, pixel_sha1) (image_io.h: SHA-1 of the file's bytes
//     followed by the pixel hash). write_exr computed the seal and the pixel hash from the same bytes in
//     memory, the hash by decoding them; decoding is a pure function of the bytes, so a file with those
//     bytes decodes to those pixels. A truncated or altered file, or an edited pixel_sha1, changes the seal
//     (no accidental change collides under SHA-1), and then:
//   - deep: decode the EXR and recompute its pixel hash (of the record's pixel_hash_version). `verify
//     --deep` always does this, and every check falls back to it when the seal differs or the record has
//     none (version-1 records): a file re-written with the same pixels still counts as done.
// The fast path trusts nothing the deep path does not: both take the record's pixel hash as the claim to
// prove, and a record forged to pass the first (file and seal rewritten together) could as well have been
// forged to pass the second.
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
  std::string pixel_sha1;  // exr_pixel_hash of the EXR (image_io.h), of version pixel_hash_version
  // 1: all ten channels (records without the field: bulbfarm 0.2); 2: the ten base channels the file
  // stores; 3: every channel it stores, the interior pass's too.
  int pixel_hash_version = 1;
  std::string exr_seal;     // exr_seal (image_io.h) of the EXR at publication; empty in version-1 records
  std::string png_sha1;     // SHA-1 of the PNG file's bytes (integrity, not identity across builds)
  bool png_written = true;  // false: output.png is off, and png/png_sha1 are empty
  std::string scene_hash;   // json_sha1 of the frame's evaluated scene JSON
  std::string build;        // build_fingerprint of the binary and SIMD path that rendered it
  std::string simd_target;
  std::string precision;
  double render_seconds = 0;  // render_frame alone
  double total_seconds = 0;   // the whole attempt: evaluate, render, write, hash
  // The attempt's time beyond rendering (EXR, hashes, PNG, record), as the worker measured it. With the
  // overlap of writing and the next render (worker.cpp) it runs beside another frame's render.
  double publish_seconds = 0;
  uint64_t de_evaluations = 0;
  uint64_t peak_rss_kb = 0;  // the worker's peak resident set during this frame
  int attempt = 0;   // the number of the attempt that succeeded, its log's (over resumes; 0: not recorded)
  int attempts = 1;  // the failed attempts before it, plus it: interrupted ones do not count (attempt_log.h)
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
  std::string exr_hash;  // the EXR's pixel hash, when it was proven (fast) or recomputed (deep)
  bool decoded = false;  // the EXR was decoded and re-hashed (deep), rather than proven by its bytes
};

// kFast proves the EXR by its byte digest where the record has one, decoding only where that fails; kDeep
// always decodes and re-hashes (see the top of this file for why both prove the same).
enum class CheckDepth { kFast, kDeep };

// Checks one frame (the EXR as `depth` says, and the PNG's bytes). `scene_hash` of the frame, if known, is
// compared too.
FrameCheck check_frame(const Job& job, int frame, const std::string& scene_hash = {},
                       CheckDepth depth = CheckDepth::kFast);

// check_frame for each of `frames` (with their scene hashes), spread over `threads` threads (0: all cores):
// checking a long job's files is I/O and hashing, not rendering, and is worth doing in parallel.
// `stop` (may be null) is polled between frames; frames not checked when it says stop stay not done.
std::vector<FrameCheck> check_frames(const Job& job, const std::vector<int>& frames, int threads = 0,
                                     const std::function<bool()>& stop = nullptr,
                                     CheckDepth depth = CheckDepth::kFast);

}  // namespace bulbfarm::farm
