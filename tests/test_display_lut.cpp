// The display tables (renderer/image/display_lut.h) against the exact OCIO processor: on the main job's own
// frames, on every shade of grey the shaper distinguishes, on saturated colours and on inputs outside the
// tables. The product's promise (issue 25): at most 1 code value off on 99.9% of pixels, at most 2 anywhere.
#include "renderer/image/display_lut.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>
#include <vector>

#include "renderer/image/image_io.h"
#include "renderer/render/renderer.h"
#include "renderer/timeline/timeline.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

const bool kOcioUnset = (unsetenv("OCIO"), true);  // the project's config, whatever the caller's $OCIO

struct CodeDiff {
  int max = 0;
  size_t over_one = 0, count = 0;
};

// Exact and tabled codes of the same film, under `display` (with its `exact` flag set either way).
CodeDiff compare(const Film& film, DisplayOptions display) {
  display.exact = true;
  const std::vector<uint8_t> exact = display_codes(film, display);
  display.exact = false;
  const std::vector<uint8_t> tabled = display_codes(film, display);
  CodeDiff d;
  for (size_t i = 0; i < exact.size(); ++i) {
    if (i % 4 == 3) {
      EXPECT_EQ(exact[i], tabled[i]) << "alpha is the film's, whatever the transform";
      continue;
    }
    const int diff = std::abs(int{exact[i]} - int{tabled[i]});
    d.max = std::max(d.max, diff);
    d.over_one += diff > 1;
    ++d.count;
  }
  return d;
}

Film film_of(const std::vector<float>& rgb) {
  Film film(static_cast<int>(rgb.size() / 3), 1);
  for (int x = 0; x < film.width; ++x) {
    for (int c = 0; c < 3; ++c) film.at(Film::Channel(c), x, 0) = rgb[x * 3 + c];
    film.at(Film::kA, x, 0) = 1.0f;
  }
  return film;
}

TEST(DisplayLut, MainJobFramesAreWithinACodeValue) {
  // Every 30th frame of the main job, small, from the bright first frames to the deep last ones.
  const Timeline timeline = Timeline::load(BULBFARM_SOURCE_DIR "/timelines/zoom-in.json");
  CodeDiff all;
  for (int frame = 0; frame < 300; frame += 30) {
    Json json;
    const Scene scene = timeline.evaluate_edited(
        frame, [](Json& j) { j["output"]["width"] = 160, j["output"]["height"] = 90; }, &json);
    const CodeDiff d = compare(render_frame(scene, frame, RenderOptions{2}, nullptr), {});
    // (A comparison of the processor with itself would pass too: the tables must be in use.)
    ASSERT_EQ(display_lut_description({}).find("none"), std::string::npos) << display_lut_description({});
    EXPECT_LE(d.max, 2) << "frame " << frame;
    all.max = std::max(all.max, d.max);
    all.over_one += d.over_one;
    all.count += d.count;
  }
  EXPECT_LE(static_cast<double>(all.over_one), 0.001 * static_cast<double>(all.count));
  std::printf("main job, every 30th frame at 160x90: at most %d code values off; %zu of %zu values over 1\n",
              all.max, all.over_one, all.count);
}

TEST(DisplayLut, GreysAndColoursAreWithinACodeValueSaturatedOnesWithinTheSelfCheck) {
  // Greys at every 64th float from 0 to 64 (past the tables' top, where the processor takes over), and
  // colours log-uniform in brightness over 2^-14..2^5 with a saturation up to 0.8 (what lit surfaces,
  // fog and sky are): within a code value but on 0.1%, at most 2. Colours of any saturation (every channel
  // on its own over 2^-16..2^6, mostly near-primaries beyond what a display shows): within the self-check's
  // bound, which is what bake() measures and write_png relies on.
  std::vector<float> greys_and_colours, saturated;
  for (uint32_t bits = 0; std::bit_cast<float>(bits) <= 64.0f; bits += 64 * 1024)
    for (int c = 0; c < 3; ++c) greys_and_colours.push_back(std::bit_cast<float>(bits));
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> stops(-14.0f, 5.0f), wide(-16.0f, 6.0f), unit(0.0f, 1.0f);
  for (int i = 0; i < 200000; ++i) {
    const float brightness = std::exp2(stops(rng)), saturation = 0.8f * unit(rng);
    for (int c = 0; c < 3; ++c)
      greys_and_colours.push_back(brightness * (1.0f - saturation * (c == i % 3 ? 0.0f : unit(rng))));
    for (int c = 0; c < 3; ++c) saturated.push_back(unit(rng) < 0.125f ? 0.0f : std::exp2(wide(rng)));
  }
  for (const char* view : {"ACES SDR", "Un-tone-mapped", "Raw"}) {
    const CodeDiff d = compare(film_of(greys_and_colours), {"sRGB", view});
    EXPECT_LE(d.max, 2) << view;
    EXPECT_LE(static_cast<double>(d.over_one), 0.001 * static_cast<double>(d.count)) << view;
    const CodeDiff s = compare(film_of(saturated), {"sRGB", view});
    EXPECT_LE(s.max, DisplayLut::kMaxCheckedError) << view;
    std::printf(
        "%s: %zu values up to saturation 0.8 at most %d code values off (%zu over 1); %zu of any "
        "saturation at most %d off (%zu over 1)\n",
        view, d.count, d.max, d.over_one, s.count, s.max, s.over_one);
  }
}

TEST(DisplayLut, InputsOutsideTheTablesTakeTheExactProcessor) {
  // Negative, non-finite and very bright values: the same codes as the processor, exactly.
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const std::vector<float> odd = {-1.0f,         0.5f, 0.5f, 0.2f, -1e-6f, 0.1f, kInf,   1.0f, 1.0f,
                                  std::nanf(""), 0.3f, 0.3f, 1e6f, 1e6f,   1e6f, 300.0f, 2.0f, 0.01f};
  DisplayOptions display;
  display.exact = true;
  const std::vector<uint8_t> exact = display_codes(film_of(odd), display);
  display.exact = false;
  EXPECT_EQ(display_codes(film_of(odd), display), exact);
}

TEST(DisplayLut, BakingIsDeterministicAndSaysHowItSplitTheChain) {
  const OCIO_NAMESPACE::ConstConfigRcPtr config =
      OCIO_NAMESPACE::Config::CreateFromFile(BULBFARM_SOURCE_DIR "/config/ocio/config.ocio");
  auto transform = OCIO_NAMESPACE::DisplayViewTransform::Create();
  transform->setSrc(OCIO_NAMESPACE::ROLE_SCENE_LINEAR);
  transform->setDisplay("sRGB");
  transform->setView("ACES SDR");
  const auto processor = config->getProcessor(transform);
  const DisplayLut a = DisplayLut::bake(processor), b = DisplayLut::bake(processor);
  std::vector<float> rgba;
  for (int i = 0; i < 4096; ++i) rgba.insert(rgba.end(), {i / 512.0f, i / 4096.0f, (i % 64) / 16.0f, 1.0f});
  std::vector<uint8_t> codes_a(rgba.size()), codes_b(rgba.size());
  a.apply(rgba.data(), 4096, codes_a.data());
  b.apply(rgba.data(), 4096, codes_b.data());
  EXPECT_EQ(codes_a, codes_b);
  EXPECT_LE(a.checked_error(), DisplayLut::kMaxCheckedError) << a.describe();
  EXPECT_NE(display_lut_description({}).find("97^3"), std::string::npos)
      << "write_png must use the tables: " << display_lut_description({});
  // The sRGB encoding curve is the exact tail; the ACES tone scale the middle.
  EXPECT_NE(a.describe().find("tail 1 per-channel ops"), std::string::npos) << a.describe();
  std::printf("%s\n", a.describe().c_str());
}

TEST(DisplayLut, TheCacheFileIsNamedCheckedAndRebuilt) {
  // `bulbfarm render` keeps the tables in $XDG_CACHE_HOME/bulbfarm; a damaged file is not trusted: the next
  // render bakes again, writes the same picture and puts an intact file back.
  test::TempDir dir;
  // small.json asking for the tables: a job its size would take the exact processor by default.
  const std::string timeline =
      test::small_timeline(dir, Json{{"output", {{"display_transform", "lut"}}}}, "small-lut.json");
  const std::string render = "XDG_CACHE_HOME=" + test::quote(dir.path()) + " " + BULBFARM_EXE + " render " +
                             test::quote(timeline) + " --out ";
  ASSERT_EQ(test::run(render + test::quote(dir.file("a.png"))).exit_code, 0);
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path() + "/bulbfarm"))
    files.push_back(entry);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].extension(), ".lut");
  const std::string intact = test::read_file(files[0].string());
  std::string damaged = intact;
  damaged[damaged.size() / 2] ^= 0x40;
  test::write_file(files[0].string(), damaged);
  ASSERT_EQ(test::run(render + test::quote(dir.file("b.png"))).exit_code, 0);
  EXPECT_EQ(test::read_file(dir.file("a.png")), test::read_file(dir.file("b.png")));
  EXPECT_EQ(test::read_file(files[0].string()), intact);
  // A cache directory that cannot be written costs a bake, not the frame.
  test::write_file(dir.file("not-a-dir"), "x");
  const auto r = test::run("XDG_CACHE_HOME=" + test::quote(dir.file("not-a-dir")) + " " + BULBFARM_EXE +
                           " render " + test::quote(timeline) + " --out " + test::quote(dir.file("c.png")));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::read_file(dir.file("a.png")), test::read_file(dir.file("c.png")));
}

}  // namespace
}  // namespace bulbfarm
