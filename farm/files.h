// File-system primitives of the job directory: publication, temp-file sweeping, free-space checks, SHA-1
// of file bytes. Every file the farm publishes goes through publish_file, and the renderer's write_exr and
// write_png through the same base/publish.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/temp_path.h"  // temp_path_for, is_temp_name: the farm publishes under the same names

namespace bulbfarm::farm {

// An output directory that cannot take more files (unwritable, full). The scheduler stops the whole job
// on it instead of retrying frames that cannot succeed.
class OutputError : public Error {
 public:
  OutputError(std::string message, std::string hint)
      : Error(ExitCode::kFailure, std::move(message), std::move(hint)) {}
};

// publish_bytes with Durability::kSynced (the file, then its directory, fsync'd). Throws OutputError
// naming the path.
void publish_file(const std::string& path, const std::string& contents);

// Whole file; throws Error(kFailure) naming the file if it cannot be read.
std::string read_file(const std::string& path);
bool file_exists(const std::string& path);

// mkdir -p; throws OutputError with the reason (not a directory, permission denied, ...).
void ensure_directory(const std::string& path);

// Throws OutputError if `dir` is not writable or has less than `bytes_needed` available.
void check_writable(const std::string& dir, uint64_t bytes_needed);

// Removes temporary files ("." prefix, ".tmp-" inside) left in `dir` by a killed process; returns their
// names.
std::vector<std::string> sweep_temp_files(const std::string& dir);
// The same for the files of one process that is known to be dead, leaving those of live writers alone.
std::vector<std::string> sweep_temp_files_of(const std::string& dir, int pid);

// SHA-1 (hex) of a byte string / of a file's bytes (throws Error if unreadable).
std::string sha1_hex(const std::string& bytes);
std::string file_sha1(const std::string& path);

// "2024-05-01T12:34:56.789Z"
std::string utc_timestamp();

}  // namespace bulbfarm::farm
