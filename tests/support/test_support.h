// Helpers shared by the tests: run a command and capture its output, make scratch directories.
#pragma once

#include <string>

namespace bulbfarm::test {

struct CommandResult {
  int exit_code = -1;  // the process's exit status; 128 + N if killed by signal N
  std::string out;
  std::string err;
};

// Runs `command` through /bin/sh; stdout and stderr are captured separately.
CommandResult run(const std::string& command);

// Runs the built bulbfarm binary with `args` (already shell-quoted where needed).
CommandResult bulbfarm(const std::string& args);

std::string quote(const std::string& s);  // single-quoted for /bin/sh

// A fresh directory under $TMPDIR, removed (recursively) when the object goes away.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

void write_file(const std::string& path, const std::string& contents);
std::string read_file(const std::string& path);

}  // namespace bulbfarm::test
