#include "farm/protocol.h"

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace bulbfarm::farm {

namespace {

constexpr size_t kMaxText = 400;  // keeps every line far below PIPE_BUF (4096)

bool to_int(std::string_view s, int& out) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

// First `count` space-separated words; `rest` gets what follows them.
std::vector<std::string_view> words(std::string_view line, size_t count, std::string_view* rest) {
  std::vector<std::string_view> out;
  size_t pos = 0;
  while (out.size() < count && pos < line.size()) {
    const size_t end = line.find(' ', pos);
    out.push_back(line.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos));
    pos = end == std::string_view::npos ? line.size() : end + 1;
  }
  if (rest) *rest = pos < line.size() ? line.substr(pos) : std::string_view();
  return out;
}

}  // namespace

Message parse_message(std::string_view line) {
  Message m;
  std::string_view rest;
  const auto w = words(line, 4, nullptr);
  if (w.empty()) return m;
  const std::string_view verb = w[0];
  if (verb == "frame" && w.size() == 4 && w[2] == "attempt" && to_int(w[1], m.frame) &&
      to_int(w[3], m.attempt)) {
    m.kind = Message::kFrame;
  } else if (verb == "quit" && w.size() == 1) {
    m.kind = Message::kQuit;
  } else if (verb == "ready" && w.size() == 2 && to_int(w[1], m.pid)) {
    m.kind = Message::kReady;
  } else if (verb == "heartbeat" && w.size() == 1) {
    m.kind = Message::kHeartbeat;
  } else if (verb == "progress" && w.size() == 3 && to_int(w[1], m.frame)) {
    char* end = nullptr;
    const std::string fraction(w[2]);
    m.fraction = std::strtod(fraction.c_str(), &end);
    if (end && *end == '\0') m.kind = Message::kProgress;
  } else if (verb == "done" && w.size() == 2 && to_int(w[1], m.frame)) {
    m.kind = Message::kDone;
  } else if (verb == "rendered" && w.size() == 2 && to_int(w[1], m.frame)) {
    m.kind = Message::kRendered;
  } else if ((verb == "error" || verb == "fatal") && w.size() >= 2) {
    const auto head = words(line, 2, &rest);
    if (to_int(head[1], m.frame)) {
      m.kind = verb == "error" ? Message::kError : Message::kFatal;
      m.text = std::string(rest);
    }
  }
  return m;
}

std::string format_message(const Message& m) {
  switch (m.kind) {
    case Message::kFrame:
      return "frame " + std::to_string(m.frame) + " attempt " + std::to_string(m.attempt);
    case Message::kQuit:
      return "quit";
    case Message::kReady:
      return "ready " + std::to_string(m.pid);
    case Message::kHeartbeat:
      return "heartbeat";
    case Message::kProgress: {
      char fraction[32];
      std::snprintf(fraction, sizeof fraction, "%.3f", m.fraction);
      return "progress " + std::to_string(m.frame) + " " + fraction;
    }
    case Message::kDone:
      return "done " + std::to_string(m.frame);
    case Message::kRendered:
      return "rendered " + std::to_string(m.frame);
    case Message::kError:
    case Message::kFatal: {
      std::string text = m.text;
      if (text.size() > kMaxText) {
        // Back off to the start of the UTF-8 sequence that straddles the cut (continuation bytes are
        // 10xxxxxx): half a character is invalid UTF-8, which the journal's JSON cannot hold.
        size_t end = kMaxText;
        while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
        text.resize(end);
      }
      for (char& c : text)
        if (c == '\n' || c == '\r') c = ' ';
      return std::string(m.kind == Message::kError ? "error " : "fatal ") + std::to_string(m.frame) + " " +
             text;
    }
    default:
      return "invalid";
  }
}

bool LineBuffer::next_line(std::string& line) {
  const size_t end = buffer_.find('\n');
  if (end == std::string::npos) return false;
  line = buffer_.substr(0, end);
  buffer_.erase(0, end + 1);
  return true;
}

}  // namespace bulbfarm::farm
