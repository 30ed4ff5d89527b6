// Looking at a job without rendering: `bulbfarm status`, `verify`, `hashes`.
#pragma once

#include <cstdio>
#include <map>
#include <string>

namespace bulbfarm::farm {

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
