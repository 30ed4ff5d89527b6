// The one fuzz entry point, shared by the libFuzzer target (fuzz_timeline.cpp, clang + sanitizers) and the
// corpus replay test (tests/test_fuzz_corpus.cpp, the normal GCC build): parse + validate + evaluate a
// timeline from arbitrary bytes. A bulbfarm::Error is the expected way to refuse input; any other exception,
// a crash or a sanitizer report is a bug.
#pragma once

#include <climits>
#include <cstddef>
#include <cstdint>
#include <string>

#include "base/error.h"
#include "renderer/scene/scene_json.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm::fuzz {

enum class Outcome { kAccepted, kRejected };

inline Outcome run_timeline_input(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    TimelineOptions options;
    options.max_validated_frames = 8;  // keeps one input fast whatever output.frames says
    const Timeline t = Timeline::from_text(text, "fuzz.json", options);
    const int first = t.first_frame(), last = t.last_frame();
    const int middle = first + (last - first) / 2;
    for (int frame : {first, middle, last, last < INT_MAX ? last + 1 : last}) {
      t.evaluate(frame);
      json_sha1(t.evaluate_json(frame));
    }
    t.describe();
    t.content_hash();
    return Outcome::kAccepted;
  } catch (const Error&) {
    return Outcome::kRejected;
  }
}

}  // namespace bulbfarm::fuzz
