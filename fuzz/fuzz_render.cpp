// libFuzzer target: random valid timelines rendered on every path (render_input.h has the invariants).
// Built by fuzz/render.sh; a broken invariant prints the timeline and aborts, so libFuzzer keeps the input.
#include <cstdio>
#include <cstdlib>

#include "fuzz/render_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace bulbfarm::fuzz;
  const RenderVerdict verdict = run_render_input(data, size);
  if (!verdict.failure.empty()) {
    Choices again(data, size);
    std::fprintf(stderr, "render fuzzer: %s\ntimeline:\n%s\n", verdict.failure.c_str(),
                 random_timeline(again).text.c_str());
    std::abort();
  }
  return 0;
}
