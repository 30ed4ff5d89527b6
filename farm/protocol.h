// The line protocol between the scheduler and a `bulbfarm worker` over its stdin/stdout pipes. One message
// per '\n'-terminated line, each shorter than PIPE_BUF so that a write is atomic.
//   scheduler -> worker:  "frame N attempt K"   "quit"
//   worker -> scheduler:  "ready PID"  "heartbeat"  "progress N FRACTION"  "done N"
//                         "rendered N" (N is rendered and being published: the worker takes the next
//                         frame while it writes N; "done N" or "error N" follows)
//                         "error N MESSAGE" (the attempt failed; retry)
//                         "fatal N MESSAGE" (the job directory cannot take files; stop the job; N may be -1)
#pragma once

#include <string>
#include <string_view>

namespace bulbfarm::farm {

struct Message {
  enum Kind { kInvalid, kFrame, kQuit, kReady, kHeartbeat, kProgress, kDone, kError, kFatal, kRendered };
  Message() = default;
  explicit Message(Kind k) : kind(k) {}
  Kind kind = kInvalid;
  int frame = -1;
  int attempt = 0;      // kFrame
  int pid = 0;          // kReady
  double fraction = 0;  // kProgress
  std::string text;     // kError, kFatal
};

Message parse_message(std::string_view line);        // kInvalid for anything malformed
std::string format_message(const Message& message);  // without the trailing '\n'; text is cut to one line

// Splits a byte stream into lines: append what read() returned, then take complete lines.
class LineBuffer {
 public:
  void append(const char* data, size_t size) { buffer_.append(data, size); }
  bool next_line(std::string& line);

 private:
  std::string buffer_;
};

}  // namespace bulbfarm::farm
