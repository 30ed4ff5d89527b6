// The render fuzzer's one entry point, shared by the libFuzzer target (fuzz_render.cpp, clang + sanitizers)
// and its ctest replay (tests/test_fuzz_render.cpp, every build): a random valid timeline (random_scene.h)
// is checked the way `bulbfarm check` does and rendered the way `bulbfarm render` does, on the scalar path
// and on every SIMD path of this CPU. The invariants:
//   - check accepts exactly the inputs the grammar allows (and refuses those that break a limit on purpose);
//   - what check accepts renders: no exception, no crash, no sanitizer report;
//   - the film is a picture: no NaN; Z is a distance or +inf (a miss); RGB >= 0, alpha in [0, 1], normals,
//     steps and iterations finite;
//   - every SIMD path gives the scalar path's pixel hash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/random_scene.h"

namespace bulbfarm::fuzz {

struct RenderVerdict {
  bool rendered = false;  // accepted and rendered on every path (false: refused as intended)
  std::string failure;    // the broken invariant, empty when all held
};

RenderVerdict check_and_render(const RandomTimeline& input);

// libFuzzer's bytes -> random_timeline -> check_and_render.
RenderVerdict run_render_input(const uint8_t* data, size_t size);

}  // namespace bulbfarm::fuzz
