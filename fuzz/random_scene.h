// Random *valid* timelines from the grammar, for the render fuzzer (fuzz_render.cpp, render_input.h): any
// object type, CSG nesting to the limit, hundreds of objects, transforms, extreme but legal values, every
// render option, lights, tracks, zoom and orbit. Inputs that break a limit on purpose (deeper nesting, more
// lights) are marked, so the fuzzer can check that `check` refuses exactly those.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace bulbfarm::fuzz {

// Where a generator's decisions come from: libFuzzer's bytes (a mutation of the input is a mutation of the
// scene; past the end every choice is 0, the simplest scene) or a seeded PRNG (the ctest replay, scripts).
class Choices {
 public:
  Choices(const uint8_t* data, size_t size) : bytes_(data, data + size) {}
  explicit Choices(uint64_t seed);

  uint32_t below(uint32_t n);  // uniform in [0, n), n >= 1
  bool percent(uint32_t p);    // true with probability p / 100
  double uniform(double lo, double hi);
  double log_uniform(double lo, double hi);  // lo, hi > 0: every decade alike

 private:
  uint32_t next32();

  std::vector<uint8_t> bytes_;
  size_t used_ = 0;
  bool seeded_ = false;
  uint64_t state_ = 0;
};

struct RandomTimeline {
  std::string text;    // the timeline's JSON
  int frame = 0;       // the frame to render, inside output.frames
  bool valid = true;   // false: it breaks a documented limit on purpose, and check must refuse it
  std::string breaks;  // which limit, for messages
};

RandomTimeline random_timeline(Choices& choices);

}  // namespace bulbfarm::fuzz
