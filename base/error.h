// One error type for everything that crosses an I/O or process boundary. The CLI catches it in one
// place and prints it in one format; the exit code tells scripts what kind of failure it was.
#pragma once

#include <stdexcept>
#include <string>

namespace bulbfarm {

// Documented in the README; scripts depend on these numbers.
enum class ExitCode : int {
  kOk = 0,
  kFailure = 1,       // anything that is not the user's input: I/O, a missing tool, a crash
  kBadInput = 2,      // bad usage, a bad scene/timeline, a refused job directory
  kFramesFailed = 3,  // the farm finished but some frames failed or do not verify
  kInterrupted = 130  // stopped by SIGINT/SIGTERM; the job can be resumed
};

// Where in a source file an error is. line/column are 1-based; 0 means unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

class Error : public std::runtime_error {
 public:
  Error(ExitCode code, std::string message, std::string hint = {})
      : std::runtime_error(message), code_(code), hint_(std::move(hint)) {}

  // An error in a JSON document: `pointer` is the RFC 6901 pointer of the offending value.
  static Error at(const SourceLocation& where, std::string pointer, std::string message,
                  std::string hint = {}) {
    Error e(ExitCode::kBadInput, std::move(message), std::move(hint));
    e.where_ = where;
    e.pointer_ = std::move(pointer);
    return e;
  }

  ExitCode code() const { return code_; }
  const SourceLocation& where() const { return where_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& hint() const { return hint_; }

  // "FILE:LINE:COL: error: at /pointer: message" plus "  hint: ..." lines; the one format the CLI prints.
  std::string format() const;

 private:
  ExitCode code_;
  SourceLocation where_;
  std::string pointer_;
  std::string hint_;
};

inline Error bad_input(std::string message, std::string hint = {}) {
  return Error(ExitCode::kBadInput, std::move(message), std::move(hint));
}
inline Error failure(std::string message, std::string hint = {}) {
  return Error(ExitCode::kFailure, std::move(message), std::move(hint));
}

}  // namespace bulbfarm
