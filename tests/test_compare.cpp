// `bulbfarm compare` (issue 17): the comparison library on images the test writes, and the command through
// the real binary on a real job whose frames the test changes by known amounts with OpenImageIO.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <Imath/half.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "base/error.h"
#include "base/json_doc.h"
#include "compare/compare.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;
using test::quote;

const std::string kTimeline = std::string(BULBFARM_TEST_DATA) + "/farm/small.json";  // frames 0-5, 48x32
constexpr int kWidth = 48, kHeight = 32;
constexpr int kBlockX = 20, kBlockY = 10;  // the changed 10x10 block's top-left pixel

// The change the tests make: a block of R, G, B at 0.5 in one image and 0.5 + 0.01 in the other, both as
// the EXR stores them (half). Uniform, so that the largest error is the block's first pixel in scan order.
const float kBase = 0.5f;
const float kChanged = static_cast<float>(half(kBase + 0.01f));
const double kDelta = static_cast<double>(kChanged) - kBase;  // 0.009765625: half's step near 0.5 is 2^-11

// Reads every channel as float, lets `edit` change them, writes the file back in its own channel formats
// (half RGBA, float passes), under a temporary name then renamed, as the farm publishes files.
void edit_image(const std::string& path, const std::function<void(const OIIO::ImageSpec&, float*)>& edit) {
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec spec = in->spec();
  std::vector<float> px(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
  in->close();
  edit(spec, px.data());
  const std::string tmp =
      fs::path(path).parent_path().string() + "/edit-tmp" + fs::path(path).extension().string();
  auto out = OIIO::ImageOutput::create(tmp);
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(tmp, spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
  ASSERT_TRUE(out->close());
  fs::rename(tmp, path);
}

// Sets R, G, B of the 10x10 block to `value`.
void set_block(const std::string& path, float value) {
  edit_image(path, [&](const OIIO::ImageSpec& spec, float* px) {
    for (const char* name : {"R", "G", "B"}) {
      const int c = spec.channelindex(name);
      for (int y = kBlockY; y < kBlockY + 10; ++y)
        for (int x = kBlockX; x < kBlockX + 10; ++x)
          px[(size_t(y) * spec.width + x) * spec.nchannels + c] = value;
    }
  });
}

// An RGBA half EXR of one colour.
void write_flat(const std::string& path, int width, int height, float value) {
  OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::HALF);
  std::vector<float> px(size_t(width) * height * 4, value);
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(path, spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
  ASSERT_TRUE(out->close());
}

// The small job, rendered once per test process; each test works on its own copy.
const std::string& reference_job() {
  static test::TempDir dir;
  static const std::string job = dir.file("job");
  static const bool rendered = [] {
    const auto r =
        test::run(quote(BULBFARM_EXE) + " run " + quote(kTimeline) + " --job " + quote(job) + " --no-video");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0;
  }();
  EXPECT_TRUE(rendered);
  return job;
}

std::string frame_exr(const std::string& dir, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "/small.%04d", frame);
  return dir + (fs::exists(dir + "/frames") ? "/frames" : "") + name + ".exr";
}

// A copy of the job, and a golden image directory of its EXRs (or PNGs).
struct Fixture {
  test::TempDir dir;
  std::string job = dir.file("job");
  std::string golden = dir.file("golden");
  explicit Fixture(const std::string& ext = ".exr") {
    fs::copy(reference_job(), job, fs::copy_options::recursive);
    fs::create_directory(golden);
    for (const auto& e : fs::directory_iterator(job + "/frames"))
      if (e.path().extension() == ext) fs::copy_file(e.path(), golden + "/" + e.path().filename().string());
  }
  // Frame 2 changed by kDelta in the block: the golden's block at kBase, the job's at kChanged.
  void change_frame_2() {
    set_block(frame_exr(golden, 2), kBase);
    set_block(frame_exr(job, 2), kChanged);
  }
};

Json parse_json(const std::string& text) { return Json::parse(text); }

const Json& frame_of(const Json& doc, int frame) {
  for (const Json& f : doc["frames"])
    if (f["frame"].get<int>() == frame) return f;
  static const Json none;
  ADD_FAILURE() << "no frame " << frame << " in the report";
  return none;
}

// ---- the library ----

TEST(CompareImages, KnownChangeGivesItsLargestErrorShareAndPosition) {
  test::TempDir dir;
  const std::string a = dir.file("a.exr"), b = dir.file("b.exr"), diff = dir.file("d.png");
  write_flat(a, kWidth, kHeight, 0.25f);
  write_flat(b, kWidth, kHeight, 0.25f);
  set_block(a, kChanged);
  set_block(b, kBase);
  const auto c = compare::compare_images(a, b, {"R", "G", "B", "A"}, {}, diff, "a.0001.exr");
  ASSERT_FALSE(c.size_mismatch);
  const compare::ImageStats& s = c.stats;
  EXPECT_EQ(s.max_error, kDelta);
  EXPECT_EQ(s.max_x, kBlockX);
  EXPECT_EQ(s.max_y, kBlockY);
  EXPECT_EQ(s.max_channel, "R");
  EXPECT_EQ(s.pixels, uint64_t(kWidth * kHeight));
  EXPECT_EQ(s.over_fail, 100u);
  EXPECT_EQ(s.over_warn, 100u);
  // 300 of the 48 x 32 x 4 channel values differ, each by kDelta.
  const double values = kWidth * kHeight * 4.0;
  EXPECT_NEAR(s.mean_error, 300 * kDelta / values, 1e-12);
  EXPECT_NEAR(s.psnr, 20 * std::log10(1 / std::sqrt(300 * kDelta * kDelta / values)), 1e-6);
  EXPECT_EQ(s.verdict, compare::Verdict::kFail);  // idiff's defaults: any pixel over 1e-6 fails

  // The heat map: the frame's size, dark where nothing changed, bright in the block.
  auto in = OIIO::ImageInput::open(diff);
  ASSERT_TRUE(in) << OIIO::geterror();
  EXPECT_EQ(in->spec().width, kWidth);
  EXPECT_EQ(in->spec().height, kHeight);
  EXPECT_EQ(in->spec().get_string_attribute("ImageDescription"),
            "a.0001.exr  (top of the map: error 0.00977)");
  std::vector<float> heat(size_t(kWidth) * kHeight * in->spec().nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeDesc::FLOAT, heat.data()));
  const int n = in->spec().nchannels;
  const float inside = heat[(size_t(kBlockY + 5) * kWidth + kBlockX + 5) * n];
  const float outside = heat[0];
  EXPECT_GT(inside, 0.9f);
  EXPECT_LT(outside, 0.1f);
}

TEST(CompareImages, BelowFailAboveWarnWarns) {
  test::TempDir dir;
  const std::string a = dir.file("a.exr"), b = dir.file("b.exr");
  write_flat(a, kWidth, kHeight, 0.25f);
  write_flat(b, kWidth, kHeight, 0.25f);
  set_block(a, kChanged);
  set_block(b, kBase);
  compare::Thresholds t;
  t.fail = 0.02;
  t.warn = 0.001;
  EXPECT_EQ(compare::compare_images(a, b, {"R", "G", "B", "A"}, t).stats.verdict, compare::Verdict::kWarn);
  // 100 of 1536 pixels is 6.5%: a 7% allowance passes, a 6% one warns; --hard-fail below the error fails.
  t.warn_percent = 7;
  EXPECT_EQ(compare::compare_images(a, b, {"R"}, t).stats.verdict, compare::Verdict::kPass);
  t.warn_percent = 6;
  EXPECT_EQ(compare::compare_images(a, b, {"R"}, t).stats.verdict, compare::Verdict::kWarn);
  t.hard_fail = 0.005;
  EXPECT_EQ(compare::compare_images(a, b, {"R"}, t).stats.verdict, compare::Verdict::kFail);
  // The alpha channel alone did not change.
  EXPECT_EQ(compare::compare_images(a, b, {"A"}, {}).stats.max_error, 0.0);
}

TEST(CompareImages, SizesThatDifferAreReportedWithBoth) {
  test::TempDir dir;
  write_flat(dir.file("a.exr"), kWidth, kHeight, 0.25f);
  write_flat(dir.file("b.exr"), 24, 16, 0.25f);
  const auto c = compare::compare_images(dir.file("a.exr"), dir.file("b.exr"), {"R"}, {});
  EXPECT_TRUE(c.size_mismatch);
  EXPECT_EQ(c.a_size, "48x32");
  EXPECT_EQ(c.b_size, "24x16");
  EXPECT_EQ(c.stats.verdict, compare::Verdict::kFail);
}

TEST(CompareImages, UnknownChannelIsBadInputNamingIt) {
  test::TempDir dir;
  write_flat(dir.file("a.exr"), 8, 8, 0.25f);
  try {
    compare::compare_images(dir.file("a.exr"), dir.file("a.exr"), {"R", "Q"}, {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find("'Q'"), std::string::npos) << e.what();
  }
}

TEST(CompareOptions, ThresholdsAndChannelsAreChecked) {
  compare::Thresholds t;
  EXPECT_NO_THROW(compare::check_thresholds(t));
  t.warn = -0.1;
  EXPECT_THROW(compare::check_thresholds(t), Error);
  t = {};
  t.fail_percent = 101;
  EXPECT_THROW(compare::check_thresholds(t), Error);
  EXPECT_EQ(compare::parse_channels("R,G,N.X"), (std::vector<std::string>{"R", "G", "N.X"}));
  EXPECT_THROW(compare::parse_channels("R,,G"), Error);
  EXPECT_THROW(compare::parse_channels("R,R"), Error);
}

// ---- the command ----

TEST(CompareCommand, UntouchedFramesPassOnHashesAndTheChangedOneFailsWithItsNumbers) {
  Fixture f;
  f.change_frame_2();
  const auto r = test::bulbfarm("compare " + quote(f.job) + " " + quote(f.golden) + " --json");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("frame(s) 2"), std::string::npos) << r.err;
  const Json doc = parse_json(r.out);
  ASSERT_EQ(doc["frames"].size(), 6u);
  for (int frame : {0, 1, 3, 4, 5}) {
    EXPECT_EQ(frame_of(doc, frame)["verdict"], "pass");
    EXPECT_EQ(frame_of(doc, frame)["tier"], "hash");
  }
  const Json& changed = frame_of(doc, 2);
  EXPECT_EQ(changed["verdict"], "fail");
  EXPECT_EQ(changed["tier"], "image");
  EXPECT_EQ(changed["max_error"].get<double>(), kDelta);
  EXPECT_EQ(changed["max_x"].get<int>(), kBlockX);
  EXPECT_EQ(changed["max_y"].get<int>(), kBlockY);
  EXPECT_EQ(changed["pixels_over_fail"].get<int>(), 100);
  EXPECT_DOUBLE_EQ(changed["percent_over_fail"].get<double>(), 100.0 * 100 / (kWidth * kHeight));
  EXPECT_EQ(doc["summary"]["fail"].get<int>(), 1);

  // The text form says the same for people.
  const auto text = test::bulbfarm("compare " + quote(f.job) + " " + quote(f.golden));
  EXPECT_EQ(text.exit_code, 3);
  EXPECT_NE(
      text.out.find("small.0002.exr: FAIL: R,G,B,A: max error 0.00976562 at (20, 10) R, mean 0.000476837, "
                    "6.51042% of pixels over --fail 1e-06 (100 of 1536), 6.51042% over --warn 1e-06, "
                    "PSNR 58.8199 dB\n"),
      std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("small.0001.exr: pass (identical pixel hash)"), std::string::npos) << text.out;
}

TEST(CompareCommand, ChangeBelowFailPassesWithAWarningAndADiffImage) {
  Fixture f;
  f.change_frame_2();
  const std::string diffs = f.dir.file("diffs");
  const auto r = test::bulbfarm("compare " + quote(f.job) + " " + quote(f.golden) +
                                " --fail 0.02 --warn 0.001 --json --diff-dir " + quote(diffs));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const Json doc = parse_json(r.out);
  EXPECT_EQ(frame_of(doc, 2)["verdict"], "warn");
  EXPECT_EQ(frame_of(doc, 2)["diff_image"], diffs + "/small.0002.diff.png");
  EXPECT_EQ(doc["summary"]["warn"].get<int>(), 1);
  // A heat map for the warning frame only.
  std::vector<std::string> written;
  for (const auto& e : fs::directory_iterator(diffs)) written.push_back(e.path().filename().string());
  EXPECT_EQ(written, std::vector<std::string>{"small.0002.diff.png"});
}

TEST(CompareCommand, JUnitHasOneCasePerFrameAndTheFailure) {
  Fixture f;
  f.change_frame_2();
  const std::string junit = f.dir.file("report.xml");
  const auto r =
      test::bulbfarm("compare " + quote(f.job) + " " + quote(f.golden) + " --junit " + quote(junit));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  // Parsed by Python's own XML parser: cases, failures, and the numbers in the failure.
  const auto py =
      test::run("python3 -c " +
                quote("import sys, xml.etree.ElementTree as ET\n"
                      "root = ET.parse(sys.argv[1]).getroot()\n"
                      "cases = root.findall('.//testcase')\n"
                      "print(len(cases), root.get('failures'))\n"
                      "for c in cases:\n"
                      "  for x in c.findall('failure'): print(c.get('name'), x.get('message'))\n") +
                " " + quote(junit));
  ASSERT_EQ(py.exit_code, 0) << py.err;
  EXPECT_EQ(py.out.substr(0, py.out.find('\n')), "6 1");
  EXPECT_NE(py.out.find("small.0002.exr R,G,B,A: max error 0.00976562 at (20, 10) R"), std::string::npos)
      << py.out;
}

TEST(CompareCommand, UpdateKeepsThePreviousGoldenHashFile) {
  Fixture f;
  const std::string golden = f.dir.file("golden.txt");
  ASSERT_EQ(test::bulbfarm("hashes " + quote(f.job) + " --out " + quote(golden)).exit_code, 0);
  const std::string before = test::read_file(golden);
  set_block(frame_exr(f.job, 2), kChanged);
  const auto r = test::bulbfarm("compare " + quote(f.job) + " " + quote(golden) + " --update");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("small.0002.exr: FAIL: pixel hash"), std::string::npos) << r.out;  // shown first
  std::vector<std::string> previous;
  for (const auto& e : fs::directory_iterator(f.dir.path()))
    if (e.path().filename().string().rfind("golden.txt.previous-", 0) == 0) previous.push_back(e.path());
  ASSERT_EQ(previous.size(), 1u) << r.out;
  EXPECT_EQ(test::read_file(previous[0]), before);
  const std::string after = test::read_file(golden);
  EXPECT_NE(after, before);
  // The new golden passes, and a second update keeps a second previous file instead of replacing one.
  EXPECT_EQ(test::bulbfarm("compare " + quote(f.job) + " " + quote(golden)).exit_code, 0);
  EXPECT_EQ(test::bulbfarm("compare " + quote(f.job) + " " + quote(golden) + " --update").exit_code, 0);
  int kept = 0;
  for (const auto& e : fs::directory_iterator(f.dir.path()))
    kept += e.path().filename().string().rfind("golden.txt.previous-", 0) == 0;
  EXPECT_EQ(kept, 2);
}

TEST(CompareCommand, UpdateKeepsThePreviousGoldenImages) {
  Fixture f;
  f.change_frame_2();
  const std::string old_frame = test::read_file(frame_exr(f.golden, 2));
  const auto r = test::bulbfarm("compare " + quote(f.job) + " " + quote(f.golden + "/") + " --update");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::string previous;
  for (const auto& e : fs::directory_iterator(f.dir.path()))
    if (e.path().filename().string().rfind("golden.previous-", 0) == 0) previous = e.path();
  ASSERT_FALSE(previous.empty()) << r.out << r.err;
  EXPECT_EQ(test::read_file(frame_exr(previous, 2)), old_frame);
  EXPECT_EQ(test::read_file(frame_exr(f.golden, 2)), test::read_file(frame_exr(f.job, 2)));
  EXPECT_EQ(test::bulbfarm("compare " + quote(f.job) + " " + quote(f.golden)).exit_code, 0);
}

TEST(CompareCommand, MissingFramesAndSizesFailNamingThem) {
  Fixture f;
  fs::remove(frame_exr(f.golden, 3));
  fs::remove(frame_exr(f.golden, 4));
  write_flat(frame_exr(f.golden, 4), 24, 16, 0.5f);
  const auto r = test::bulbfarm("compare " + quote(f.job) + " " + quote(f.golden) + " --json");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const Json doc = parse_json(r.out);
  EXPECT_EQ(frame_of(doc, 3)["tier"], "missing");
  EXPECT_NE(
      frame_of(doc, 3)["message"].get<std::string>().find("frame 3 is missing in golden image directory"),
      std::string::npos);
  EXPECT_EQ(frame_of(doc, 4)["tier"], "size");
  EXPECT_NE(frame_of(doc, 4)["message"].get<std::string>().find("48x32"), std::string::npos);
  EXPECT_NE(frame_of(doc, 4)["message"].get<std::string>().find("24x16"), std::string::npos);
  EXPECT_NE(r.err.find("frame(s) 3-4"), std::string::npos) << r.err;
}

TEST(CompareCommand, WhatThePixelsAloneDoNotShowFailsFrameByFrame) {
  // Issue 27, defects 3 and 12: a junk first golden EXR ended the run (exit 1, no table); a deleted or
  // altered PNG passed; an EXR that is another frame's passed on its pixels' merits; and a frame missing
  // from A got the hint to --update, which would only refuse.
  Fixture f;
  test::write_file(frame_exr(f.golden, 0), "not an EXR");
  fs::remove(f.job + "/frames/small.0001.png");
  test::write_file(f.job + "/frames/small.0002.png",
                   test::read_file(f.job + "/frames/small.0002.png") + "tampered");
  fs::copy_file(frame_exr(f.job, 4), frame_exr(f.golden, 5), fs::copy_options::overwrite_existing);
  const auto r = test::bulbfarm("compare " + quote(f.job) + " " + quote(f.golden) + " --json");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const Json doc = parse_json(r.out);
  ASSERT_EQ(doc["frames"].size(), 6u) << r.out;
  EXPECT_EQ(frame_of(doc, 0)["tier"], "error");
  EXPECT_EQ(frame_of(doc, 1)["tier"], "missing");
  EXPECT_NE(frame_of(doc, 1)["message"].get<std::string>().find("its PNG"), std::string::npos);
  EXPECT_EQ(frame_of(doc, 2)["tier"], "png");
  EXPECT_EQ(frame_of(doc, 3)["verdict"], "pass");
  EXPECT_EQ(frame_of(doc, 4)["verdict"], "pass");
  EXPECT_EQ(frame_of(doc, 5)["tier"], "frame");
  EXPECT_NE(frame_of(doc, 5)["message"].get<std::string>().find("holds frame 4's pixels"), std::string::npos)
      << frame_of(doc, 5)["message"];
  EXPECT_NE(r.err.find("frame(s) 1 are missing in job"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("--update"), std::string::npos) << r.err;
}

TEST(CompareCommand, AJobWithoutPngsAgainstPngsSaysToCompareExrs) {
  // The PNG path was empty: "is missing in job ...: no " and a hint to resume, which renders nothing.
  Fixture f(".png");
  test::small_timeline(f.dir, Json{{"output", {{"png", false}}}}, "nopng.json");
  const std::string job = f.dir.file("nopng");
  ASSERT_EQ(test::run(quote(BULBFARM_EXE) + " run " + quote(f.dir.file("nopng.json")) + " --job " +
                      quote(job) + " --no-video --no-report")
                .exit_code,
            0);
  const auto r = test::bulbfarm("compare " + quote(job) + " " + quote(f.golden));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.out.find("writes no PNGs (output.png is false)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("compares against EXRs"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("resume"), std::string::npos) << r.err;
}

TEST(CompareCommand, JobsAndPngSequencesCompare) {
  Fixture f(".png");
  const auto png = test::bulbfarm("compare " + quote(f.job) + " " + quote(f.golden) + " --json");
  EXPECT_EQ(png.exit_code, 0) << png.err;
  EXPECT_EQ(frame_of(parse_json(png.out), 0)["tier"], "image");  // PNGs have no bulbfarm pixel hash
  EXPECT_EQ(frame_of(parse_json(png.out), 0)["max_error"].get<double>(), 0.0);
  const auto jobs = test::bulbfarm("compare " + quote(f.job) + " " + quote(reference_job()));
  EXPECT_EQ(jobs.exit_code, 0) << jobs.err;
  EXPECT_NE(jobs.out.find("6 pass (6 with identical hashes)"), std::string::npos) << jobs.out;
}

// The reason bulbfarm-compare is an executable of its own: the bulbfarm executable, which every render
// worker runs, must not load OpenImageIO, while the comparison does.
TEST(CompareCommand, OnlyTheCompareExecutableLoadsOpenImageIO) {
  const std::string compare_exe = fs::path(BULBFARM_EXE).parent_path().string() + "/bulbfarm-compare";
  const auto bulbfarm_libs = test::run("ldd " + quote(BULBFARM_EXE));
  const auto compare_libs = test::run("ldd " + quote(compare_exe));
  ASSERT_EQ(bulbfarm_libs.exit_code, 0) << bulbfarm_libs.err;
  ASSERT_EQ(compare_libs.exit_code, 0) << compare_libs.err;
  EXPECT_EQ(bulbfarm_libs.out.find("libOpenImageIO"), std::string::npos) << bulbfarm_libs.out;
  EXPECT_NE(compare_libs.out.find("libOpenImageIO"), std::string::npos) << compare_libs.out;
}

TEST(CompareCommand, BadInputsExit2NamingThem) {
  Fixture f;
  test::TempDir empty;
  const std::string sides = quote(f.job) + " " + quote(f.golden);
  struct Case {
    std::string args, names;
  } cases[] = {
      {sides + " --channels R,G,Q", "unknown channel 'Q' in --channels"},
      {sides + " --fail -1", "--fail must be 0 or more, got -1"},
      {sides + " --warn-percent 150", "--warn-percent is a percentage"},
      {quote(f.job) + " " + quote(empty.path()), empty.path() + ": no frames"},
      {quote(f.job) + " " + quote(f.dir.file("nowhere")), "nowhere does not exist"},
      {quote(f.job) + " " + quote(reference_job()) + " --update", "is a job directory"},
  };
  for (const Case& c : cases) {
    const auto r = test::bulbfarm("compare " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << c.args << "\n" << r.err;
  }
}

}  // namespace
}  // namespace bulbfarm
