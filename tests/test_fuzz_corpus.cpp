// Replays the committed fuzz corpus (fuzz/corpus/) under the normal build. Each file's name says what the
// front end must do with it (fuzz/README.md, "Naming"): `bad-*` is refused with bulbfarm::Error, `good-*`
// and `example-*` load, as `bulbfarm check` loads a file (every frame validated). Every file also goes
// through the fuzzer's own entry function, from which nothing but bulbfarm::Error may escape, and which must
// take the good files. A file named otherwise fails the test, so an input cannot join the corpus without a
// stated meaning.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "base/error.h"
#include "fuzz/fuzz_timeline_entry.h"
#include "renderer/timeline/timeline.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;

enum class Expect { kRefused, kLoads, kUnnamed };

Expect expectation_of(const std::string& name) {
  if (name.rfind("bad-", 0) == 0) return Expect::kRefused;
  if (name.rfind("good-", 0) == 0 || name.rfind("example-", 0) == 0) return Expect::kLoads;
  return Expect::kUnnamed;
}

TEST(FuzzCorpus, BadInputsAreRefusedWithAnErrorAndTheOthersLoad) {
  const std::string dir = std::string(BULBFARM_SOURCE_DIR) + "/fuzz/corpus";
  std::vector<fs::path> inputs;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) inputs.push_back(entry.path());
  std::sort(inputs.begin(), inputs.end());
  size_t refused_count = 0, loaded_count = 0;
  for (const fs::path& input : inputs) {
    const std::string name = input.filename().string();
    SCOPED_TRACE(name);
    const Expect expect = expectation_of(name);
    ASSERT_NE(expect, Expect::kUnnamed)
        << "name it bad-* (must be refused) or good-* (must load), see fuzz/README.md";
    const std::string bytes = test::read_file(input.string());
    const auto refused_by_check = [&] {
      try {
        Timeline::from_text(bytes, name);
        return false;
      } catch (const Error&) {
        return true;
      }
    };
    bool refused = false;
    ASSERT_NO_THROW(refused = refused_by_check());
    // The fuzz entry validates only 8 frames (for speed), so it may take a bad file whose fault lies between
    // them (bad-semantic-camera-flip.json); it must still take every good one.
    fuzz::Outcome outcome = fuzz::Outcome::kRejected;
    EXPECT_NO_THROW(
        outcome = fuzz::run_timeline_input(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
    if (expect == Expect::kRefused) {
      EXPECT_TRUE(refused) << "a bad input was accepted";
      ++refused_count;
    } else {
      EXPECT_FALSE(refused) << "a good input was refused";
      EXPECT_EQ(outcome, fuzz::Outcome::kAccepted) << "the fuzz entry refused a good input";
      ++loaded_count;
    }
  }
  // Both halves of the front end stay exercised (the corpus was seeded with 31 bad and 7 good inputs).
  EXPECT_GE(refused_count, 20u);
  EXPECT_GE(loaded_count, 5u);
}

}  // namespace
}  // namespace bulbfarm
