// Helpers shared by the tests: run a command and capture its output, make scratch directories, start a
// process in the background and see what it has started.
#pragma once

#include <sys/types.h>

#include <map>
#include <string>
#include <vector>

#include "base/json_doc.h"  // Json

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

// tests/data/farm/small.json (frames 0-5, 48x32) with `changes` merged in (an object's members into the
// timeline's object of that name, anything else replacing it), written to dir/name; returns its path.
std::string small_timeline(const TempDir& dir, const Json& changes, const std::string& name = "small.json");

// Starts `args` (args[0] is the executable's path) in the background with stdin from /dev/null and stdout
// and stderr to the files named, for a test that signals it while it runs. The process is killed if the
// test process dies first, so that a killed test leaves no farm behind. Returns its pid.
pid_t spawn(const std::vector<std::string>& args, const std::string& out, const std::string& err);

// A process's arguments from /proc; empty once it has ended (or while it is a zombie).
std::vector<std::string> process_args(pid_t pid);

// The live children of `pid` (those of any of its threads), each with its arguments.
std::map<pid_t, std::vector<std::string>> children_of(pid_t pid);

}  // namespace bulbfarm::test
