// libFuzzer target over the files of a job directory (fuzz_job_dir_entry.h). Build and run with
// fuzz/build.sh job-dir. An invariant that does not hold aborts with what it was, like a crash.
#include <cstdio>
#include <cstdlib>

#include "fuzz/fuzz_job_dir_entry.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bulbfarm::fuzz::JobDirOutcome outcome = bulbfarm::fuzz::run_job_dir_input(data, size);
  if (!outcome.violation.empty()) {
    std::fprintf(stderr, "job-dir invariant violated: %s\n", outcome.violation.c_str());
    std::abort();
  }
  return 0;
}
