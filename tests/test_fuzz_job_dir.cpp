// Replays the job-directory fuzz corpus (fuzz/corpus-jobdir/) through the fuzzer's own entry function
// under the normal build: only bulbfarm::Error escapes, and no invariant of fuzz_job_dir_entry.h breaks.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz/fuzz_job_dir_entry.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;

fuzz::JobDirOutcome replay(const std::string& bytes) {
  return fuzz::run_job_dir_input(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

std::vector<fs::path> corpus() {
  std::vector<fs::path> inputs;
  for (const auto& entry : fs::directory_iterator(std::string(BULBFARM_SOURCE_DIR) + "/fuzz/corpus-jobdir"))
    if (entry.is_regular_file()) inputs.push_back(entry.path());
  std::sort(inputs.begin(), inputs.end());
  return inputs;
}

TEST(FuzzJobDir, EveryCorpusInputKeepsTheInvariants) {
  const std::vector<fs::path> inputs = corpus();
  ASSERT_GE(inputs.size(), 30u);
  std::vector<int> seen_kinds(6, 0);
  int refused = 0, both_done = 0, verified = 0, not_all_done = 0;
  for (const fs::path& input : inputs) {
    SCOPED_TRACE(input.string());
    const std::string bytes = test::read_file(input.string());
    ASSERT_FALSE(bytes.empty());
    fuzz::JobDirOutcome outcome;
    EXPECT_NO_THROW(outcome = replay(bytes));
    EXPECT_EQ(outcome.violation, "");
    ++seen_kinds[static_cast<int>(fuzz::job_file_kind(static_cast<uint8_t>(bytes[0])))];
    refused += outcome.refused;
    both_done += outcome.done == 2;
    verified += outcome.verified;
    not_all_done += !outcome.refused && outcome.done < 2;
  }
  // The corpus reaches every kind of file and every way out: refused, partly done, all done and verified.
  for (int kind = 0; kind < 6; ++kind) EXPECT_GE(seen_kinds[kind], 2) << "kind " << fuzz::kJobFileKinds[kind];
  EXPECT_GE(refused, 5);
  EXPECT_GE(not_all_done, 5);
  EXPECT_GE(both_done, 5);
  EXPECT_GE(verified, 3);
}

// The seeds hold records that match only through @KEY@ substitution of the real job's hashes; if the
// pristine files did not verify, the corpus would test only the ways of not being done.
TEST(FuzzJobDir, ThePristineFilesVerifyAndAForeignHashDoesNot) {
  const fuzz::JobDirOutcome pristine =
      replay("r" + test::read_file(fuzz::JobDirTemplate::get().path_of(fuzz::JobFileKind::kRecord0)));
  EXPECT_EQ(pristine.violation, "");
  EXPECT_EQ(pristine.done, 2);
  EXPECT_TRUE(pristine.verified);
  const fuzz::JobDirOutcome keyed = replay(
      R"(s{"frame": 1, "exr": "small.0001.exr", "png": "small.0001.png", "pixel_sha1": "@PIXEL_SHA1_1@",
          "png_sha1": "@PNG_SHA1_1@", "scene_hash": "@SCENE_HASH_1@", "build": "b", "render_seconds": 1,
          "attempts": 1})");
  EXPECT_EQ(keyed.done, 2);
  const fuzz::JobDirOutcome foreign = replay(
      R"(s{"frame": 1, "exr": "small.0001.exr", "png": "small.0001.png", "pixel_sha1": "@PIXEL_SHA1_0@",
          "png_sha1": "@PNG_SHA1_1@", "scene_hash": "@SCENE_HASH_1@", "build": "b", "render_seconds": 1,
          "attempts": 1})");
  EXPECT_EQ(foreign.violation, "");
  EXPECT_EQ(foreign.done, 1);
  EXPECT_FALSE(foreign.verified);
}

}  // namespace
}  // namespace bulbfarm
