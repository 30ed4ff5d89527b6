// libFuzzer target over timeline parse + validate + evaluate. Build and run with fuzz/build.sh.
#include "fuzz/fuzz_timeline_entry.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  bulbfarm::fuzz::run_timeline_input(data, size);
  return 0;
}
