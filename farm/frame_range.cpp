#include "farm/frame_range.h"

#include <charconv>

#include "base/error.h"
#include "renderer/scene/limits.h"

namespace bulbfarm::farm {

namespace {

// Reads a non-negative decimal integer at text[pos]; advances pos.
bool read_int(const std::string& text, size_t& pos, int& value) {
  const char* begin = text.data() + pos;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr == begin || value < 0) return false;
  pos += static_cast<size_t>(ptr - begin);
  return true;
}

}  // namespace

FrameSelection FrameSelection::parse(const std::string& text) {
  const auto bad = [&] {
    return bad_input(
        "bad frame range '" + text + "'",
        "write N, A-B or A-BxSTEP with A <= B and STEP >= 1, e.g. --frames 0-299 or --frames 0-299x10");
  };
  FrameSelection s;
  size_t pos = 0;
  if (!read_int(text, pos, s.first)) throw bad();
  s.last = s.first;
  if (pos < text.size() && text[pos] == '-') {
    ++pos;
    if (!read_int(text, pos, s.last)) throw bad();
    if (pos < text.size() && text[pos] == 'x') {
      ++pos;
      if (!read_int(text, pos, s.step) || s.step < 1) throw bad();
    }
  }
  if (pos != text.size() || s.last < s.first) throw bad();
  // With every number within the limit, frames() can step past `last` without leaving int.
  if (s.last > kMaxFrameNumber || s.step > kMaxFrameNumber)
    throw bad_input("frame range '" + text + "' goes past frame " + std::to_string(kMaxFrameNumber),
                    "frame numbers go up to " + std::to_string(kMaxFrameNumber) + ", like output.frames");
  return s;
}

std::vector<int> FrameSelection::frames() const {
  std::vector<int> out;
  for (int f = first; f <= last; f += step) out.push_back(f);
  return out;
}

std::string FrameSelection::to_string() const {
  // Appended piecewise, not as "-" + ...: GCC 12 gives a false -Wrestrict for the latter.
  std::string out = std::to_string(first);
  if (last != first || step != 1) {
    out += '-';
    out += std::to_string(last);
  }
  if (step != 1) {
    out += 'x';
    out += std::to_string(step);
  }
  return out;
}

std::string describe_frames(const std::vector<int>& frames) {
  std::string out;
  for (size_t i = 0; i < frames.size();) {
    size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += std::to_string(frames[i]);
    if (j > i) {
      out += '-';
      out += std::to_string(frames[j]);
    }
    i = j + 1;
  }
  return out.empty() ? "none" : out;
}

}  // namespace bulbfarm::farm
