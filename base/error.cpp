#include "base/error.h"

#include <string>
#include <vector>

namespace bulbfarm {

namespace {

// A pointer into deeply nested input can be thousands of characters (100,000 nested '[' gave a 604-character
// line): past kMostSegments, keep the first and last kKept segments and say how many are left out; a
// segment past kLongestSegment (a key of any length is valid JSON) keeps its start.
std::string shortened_pointer(const std::string& pointer) {
  constexpr size_t kMostSegments = 40, kKept = 10, kLongestSegment = 40;
  std::vector<std::string> segments;
  for (size_t at = 0; at < pointer.size();) {
    const size_t next = pointer.find('/', at + 1);
    segments.push_back(pointer.substr(at, next == std::string::npos ? std::string::npos : next - at));
    at = next == std::string::npos ? pointer.size() : next;
  }
  std::string out;
  for (size_t i = 0; i < segments.size(); ++i) {
    if (segments.size() > kMostSegments && i == kKept) {
      out += "/...(" + std::to_string(segments.size() - 2 * kKept) + " more)...";
      i = segments.size() - kKept - 1;
      continue;
    }
    const std::string& s = segments[i];
    if (s.size() <= kLongestSegment) {
      out += s;
      continue;
    }
    // Cut before a UTF-8 continuation byte never, and never inside a "~0"/"~1" escape.
    size_t cut = kLongestSegment - 3;
    while (cut > 1 && ((static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80 || s[cut - 1] == '~')) --cut;
    out += s.substr(0, cut) + "...";
  }
  return out;
}

}  // namespace

std::string Error::format() const {
  // Built with append() only: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string chains here.
  std::string out;
  if (!where_.file.empty()) {
    out.append(where_.file);
    if (where_.line > 0) {
      out.append(":").append(std::to_string(where_.line));
      out.append(":").append(std::to_string(where_.column));
    }
    out.append(": ");
  }
  out.append("error: ");
  if (!pointer_.empty()) out.append("at ").append(shortened_pointer(pointer_)).append(": ");
  out.append(what());
  if (!hint_.empty()) out.append("\n  hint: ").append(hint_);
  return out;
}

}  // namespace bulbfarm
