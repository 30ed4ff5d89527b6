// Which frames a job renders: "A-B" or "A-B xSTEP" (inclusive), or a single frame "N".
#pragma once

#include <string>
#include <vector>

namespace bulbfarm::farm {

struct FrameSelection {
  int first = 0;
  int last = 0;
  int step = 1;

  // Throws Error(kBadInput) for anything but "N", "A-B" or "A-BxSTEP" with A <= B, STEP >= 1, and for
  // numbers past kMaxFrameNumber.
  static FrameSelection parse(const std::string& text);
  std::vector<int> frames() const;
  int count() const { return (last - first) / step + 1; }
  std::string to_string() const;  // the form parse() reads
  bool operator==(const FrameSelection&) const = default;
};

// "0-2, 5, 7-9": compact list of frame numbers for messages.
std::string describe_frames(const std::vector<int>& frames);

}  // namespace bulbfarm::farm
