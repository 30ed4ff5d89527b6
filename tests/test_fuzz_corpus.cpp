// Replays the committed fuzz corpus (fuzz/corpus/) through the fuzzer's own entry function under the normal
// build: every input either loads or is refused with bulbfarm::Error; nothing else escapes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz/fuzz_timeline_entry.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;

TEST(FuzzCorpus, EveryInputLoadsOrIsRefusedWithAnError) {
  const std::string dir = std::string(BULBFARM_SOURCE_DIR) + "/fuzz/corpus";
  std::vector<fs::path> inputs;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) inputs.push_back(entry.path());
  std::sort(inputs.begin(), inputs.end());
  ASSERT_GE(inputs.size(), 20u) << dir;
  size_t accepted = 0, rejected = 0;
  for (const fs::path& input : inputs) {
    SCOPED_TRACE(input.string());
    const std::string bytes = test::read_file(input.string());
    fuzz::Outcome outcome = fuzz::Outcome::kRejected;
    EXPECT_NO_THROW(
        outcome = fuzz::run_timeline_input(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
    (outcome == fuzz::Outcome::kAccepted ? accepted : rejected) += 1;
  }
  // The corpus exercises both the evaluation of valid timelines and the refusal of broken ones.
  EXPECT_GE(accepted, 5u);
  EXPECT_GE(rejected, 5u);
}

}  // namespace
}  // namespace bulbfarm
