// Looking at a job without rendering: `bulbfarm status`, `verify`, `hashes`.
#pragma once

#include <cstdio>
#include <map>
#include <string>

namespace bulbfarm::farm {

// Counts (from the records; no re-hashing), failed frames with their logs, whether a farm runs it, the video.
void print_status(const std::string& job_dir, std::FILE* out);

// Re-hashes every frame against its record and, if `golden_path` is set, against the golden file.
// Prints one line per problem and a summary; throws Error(kFramesFailed) listing the frames that differ.
void verify_job(const std::string& job_dir, const std::string& golden_path, std::FILE* out);

// The golden file of a job: one line per frame, "NAME.####.exr SHA1", in frame order, from re-hashed EXRs.
// Throws Error(kFramesFailed) if a frame is not done (a golden file of a partial job would lie).
std::string golden_text(const std::string& job_dir);

// Parses a golden file: file name -> SHA-1. Throws Error(kBadInput) naming file:line for a bad line.
std::map<std::string, std::string> parse_golden(const std::string& text, const std::string& file_name);

}  // namespace bulbfarm::farm
