// The render fuzzer in ctest (fuzz/render_input.h has its invariants): a range of seeds of the seeded
// generator, and the committed inputs of fuzz/corpus-render/ (libFuzzer's finds, each kept once fixed).
// Under `scripts/test.sh --sanitize` this is the render fuzzer under ASan + UBSan. BULBFARM_FUZZ_SEEDS=A-B
// replays another range (fuzz/render.sh seeds A B).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "base/json_doc.h"
#include "fuzz/random_scene.h"
#include "fuzz/render_input.h"
#include "renderer/shapes/fractal.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;

struct SeedRange {
  uint64_t first = 0, last = 199;
};

SeedRange seed_range() {
  SeedRange r;
  if (const char* env = std::getenv("BULBFARM_FUZZ_SEEDS")) {
    const std::string s = env;
    const size_t dash = s.find('-');
    r.first = std::stoull(s.substr(0, dash));
    r.last = dash == std::string::npos ? r.first : std::stoull(s.substr(dash + 1));
  }
  return r;
}

TEST(RenderFuzz, SeededTimelinesRenderOnEveryPathWithTheirInvariants) {
  const SeedRange range = seed_range();
  int rendered = 0, refused = 0;
  for (uint64_t seed = range.first; seed <= range.last; ++seed) {
    fuzz::Choices choices(seed);
    const fuzz::RandomTimeline input = fuzz::random_timeline(choices);
    const fuzz::RenderVerdict verdict = fuzz::check_and_render(input);
    EXPECT_EQ(verdict.failure, "") << "seed " << seed << ", frame " << input.frame << ":\n" << input.text;
    (verdict.rendered ? rendered : refused) += 1;
  }
  // Most inputs are valid: a generator that produced mostly refusals would test nothing.
  EXPECT_GE(rendered, static_cast<int>(range.last - range.first + 1) * 3 / 4);
}

TEST(RenderFuzz, CommittedInputsStillHoldTheInvariants) {
  const fs::path dir = fs::path(BULBFARM_SOURCE_DIR) / "fuzz" / "corpus-render";
  std::vector<fs::path> inputs;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) inputs.push_back(entry.path());
  std::sort(inputs.begin(), inputs.end());
  ASSERT_FALSE(inputs.empty()) << dir;
  for (const fs::path& input : inputs) {
    const std::string bytes = test::read_file(input.string());
    const fuzz::RenderVerdict verdict =
        fuzz::run_render_input(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    EXPECT_EQ(verdict.failure, "") << input;
  }
}

// What the generator makes, counted over a few hundred seeds (generation only, no rendering): every part of
// the grammar must come up, or the fuzzer silently stops testing it.
TEST(RenderFuzz, TheGeneratorReachesEveryPartOfTheGrammar) {
  std::map<std::string, int> seen;
  std::function<void(const Json&, int)> walk = [&](const Json& object, int depth) {
    seen["type " + object["type"].get<std::string>()] += 1;
    if (depth + 1 >= 16) seen["nesting at the limit"] += 1;
    if (object.contains("transform")) seen["transform"] += 1;
    if (object.value("interior", false)) seen["interior"] += 1;
    if (object.contains("clip")) seen["clip"] += 1;
    if (object.contains("objects"))
      for (const Json& child : object["objects"]) walk(child, depth + 1);
  };
  for (uint64_t seed = 0; seed < 600; ++seed) {
    fuzz::Choices choices(seed);
    const fuzz::RandomTimeline input = fuzz::random_timeline(choices);
    const Json root = Json::parse(input.text);
    if (!input.valid) seen["refused on purpose"] += 1;
    if (root["objects"].size() > 100) seen["over 100 objects"] += 1;
    for (const Json& o : root["objects"]) walk(o, 0);
    for (const Json& l : root.value("lights", Json::array()))
      seen["light " + l["type"].get<std::string>()] += 1;
    for (const char* key : {"tracks", "zoom", "orbit", "fog", "background"})
      if (root.contains(key)) seen[key] += 1;
    for (const Json& track : root.value("tracks", Json::array())) {
      const std::string path = track["path"];
      seen["track of " + path.substr(path.rfind('/') + 1)] += 1;
    }
    const Json& render = root["render"];
    seen["precision " + render.value("precision", std::string("unset"))] += 1;
    for (const char* key : {"max_distance", "ao_radius", "shadow_reach"})
      if (render.contains(key) && render[key].is_object()) seen[std::string(key) + " with a unit"] += 1;
    if (render.value("max_steps", 0) == 100000) seen["max_steps at its limit"] += 1;
    const Json& output = root["output"];
    if (output["width"].get<int>() * output["height"].get<int>() * output.value("samples", 1) >= 1024)
      seen["1024+ samples per frame"] += 1;
  }
  for (const Json& f : formula_catalog())
    EXPECT_GT(seen["type " + f["name"].get<std::string>()], 0)
        << "formula " << f["name"] << " never generated";
  EXPECT_GT(seen["type hybrid"], 0);
  for (const char* part : {"type sphere",
                           "type box",
                           "type mandelbulb",
                           "type julia",
                           "type mandelbox",
                           "type union",
                           "type intersection",
                           "type difference",
                           "type smooth_union",
                           "nesting at the limit",
                           "transform",
                           "interior",
                           "clip",
                           "refused on purpose",
                           "over 100 objects",
                           "light directional",
                           "light point",
                           "light sky",
                           "tracks",
                           "zoom",
                           "orbit",
                           "fog",
                           "background",
                           "track of power",
                           "track of c",
                           "track of scale",
                           "track of exposure",
                           "track of fov",
                           "track of intensity",
                           "precision float",
                           "precision double",
                           "precision mixed",
                           "precision auto",
                           "max_distance with a unit",
                           "ao_radius with a unit",
                           "shadow_reach with a unit",
                           "max_steps at its limit",
                           "1024+ samples per frame"})
    EXPECT_GT(seen[part], 0) << part;
}

}  // namespace
}  // namespace bulbfarm
