// The bulbfarm binary as a user meets it: render and check, the bad-input matrix end to end (exit code 2,
// file:line:col, the field), EXR headers, and nothing already rendered is lost on bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "base/json_doc.h"
#include "renderer/scene/scene_json.h"
#include "renderer/timeline/timeline.h"
#include "tests/support/test_support.h"

namespace bulbfarm::test {
namespace {

const std::string kScenes = std::string(BULBFARM_TEST_DATA) + "/scenes";
const std::string kTimelines = std::string(BULBFARM_SOURCE_DIR) + "/timelines";

struct BadCase {
  const char* file;
  const char* where;  // "line:col" expected right after the file name
  const char* field;  // JSON pointer, or "" for syntax errors
  const char* words;  // part of the message
};

TEST(Cli, BadScenesExitTwoNamingFileLineColumnAndField) {
  const BadCase cases[] = {
      {"not_json.json", "1:1", "", "expected a value"},
      {"truncated.json", "4:38", "/objects/0", "unexpected end of file"},
      {"unknown_field.json", "3:28", "/objects/0/powr", "did you mean 'power'?"},
      {"wrong_type.json", "2:23", "/output/width", "expected an integer"},
      {"zero_width.json", "2:23", "/output/width", "got 0"},
      {"negative_height.json", "2:37", "/output/height", "got -36"},
      {"nan.json", "2:47", "/objects/0/power", "NaN"},
      {"power_low.json", "3:37", "/objects/0/power", "got 1.5"},
      {"empty_objects.json", "3:14", "/objects", "must not be empty"},
      {"unknown_type.json", "3:14", "/objects/0/type", "did you mean 'mandelbulb'?"},
      // check once accepted these and only render refused them (or, for the frames, looped forever).
      {"csg_too_deep.json", "19:5",
       "/objects/0/objects/0/objects/0/objects/0/objects/0/objects/0/objects/0/objects/0/objects/0/objects/0/"
       "objects/0/objects/0/objects/0/objects/0/objects/0/objects/0/objects/0",
       "at most 16 are supported"},
      {"too_many_lights.json", "12:5", "/lights/8", "at most 8 are supported"},
      {"frames_too_large.json", "2:25", "/output/frames/0", "frame numbers go up to 9999999"},
  };
  TempDir dir;
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = kScenes + "/bad/" + c.file;
    for (const std::string& cmd :
         {"check " + quote(path), "render " + quote(path) + " --out " + quote(dir.file("x.png"))}) {
      const CommandResult r = bulbfarm(cmd);
      EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
      EXPECT_NE(r.err.find(path + ":" + c.where + ": error: "), std::string::npos) << r.err;
      if (*c.field) {
        EXPECT_NE(r.err.find(std::string("at ") + c.field + ":"), std::string::npos) << r.err;
      }
      EXPECT_NE(r.err.find(c.words), std::string::npos) << r.err;
      EXPECT_EQ(r.err.find("terminate"), std::string::npos) << "no crash: " << r.err;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png"))) << "bad input wrote nothing";
}

TEST(Cli, AJsonFileOverTheSizeLimitIsRefusedBeforeItIsRead) {
  // A 50 MB array took 5 s and 943 MB of memory before check refused it (issue 27, defect 7). The file here
  // is 17 MB of NUL bytes, sparse: had it been read, the error would be the parser's, at 1:1.
  TempDir dir;
  const std::string path = dir.file("huge.json");
  write_file(path, "");
  std::filesystem::resize_file(path, 17u << 20);
  const CommandResult r = bulbfarm("check " + quote(path));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("huge.json is 17.0 MB, past the 16 MB a scene or timeline may be"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("BULBFARM_MAX_JSON_MB=N"), std::string::npos) << r.err;
  // The limit is the user's to raise; then the file is read (and refused for what it holds).
  const std::string exe = quote(BULBFARM_EXE);
  const CommandResult raised = run("BULBFARM_MAX_JSON_MB=32 " + exe + " check " + quote(path));
  EXPECT_EQ(raised.exit_code, 2) << raised.err;
  EXPECT_NE(raised.err.find(path + ":1:1: error: "), std::string::npos) << raised.err;
  const CommandResult junk = run("BULBFARM_MAX_JSON_MB=lots " + exe + " check " + quote(path));
  EXPECT_EQ(junk.exit_code, 2) << junk.err;
  EXPECT_NE(junk.err.find("BULBFARM_MAX_JSON_MB='lots' is not a size in MB"), std::string::npos) << junk.err;
}

TEST(Cli, HelpStatesEveryDefaultInOneFormatWithoutParserNotation) {
  // Issue 27: help showed "--video,--no-video{false}" and "INT:INT in [1 - 16384]", left defaults unstated,
  // and `compare` and `report` said "Usage: bulbfarm ..." while the others gave the binary's path.
  const std::vector<std::string> commands = {
      "render", "check",  "formulas", "import-fract", "run",       "submit", "cancel",  "resume",
      "status", "verify", "hashes",   "bench",        "find-zoom", "look",   "compare", "report"};
  for (const std::string& command : commands) {
    SCOPED_TRACE(command);
    const CommandResult r = bulbfarm(command + " --help");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("Usage: bulbfarm " + command + " "), std::string::npos) << r.out;
    for (const char* noise : {"{false}", "{true}", "INT:", "FLOAT:", "TEXT:", " in [", "UINT"})
      EXPECT_EQ(r.out.find(noise), std::string::npos) << noise << "\n" << r.out;
    // Every option that takes a value says its default, or that it is required. An option's text runs
    // from its line to the next option's.
    std::istringstream lines(r.out);
    std::vector<std::string> options;
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("  -", 0) == 0)
        options.push_back(line);
      else if (!options.empty() && line.rfind("      ", 0) == 0)
        options.back() += line;
      else if (line.empty() || line.back() == ':')
        options.emplace_back();  // a section ends the option before it
    }
    for (const std::string& option : options) {
      if (option.empty() || option.find("--help") != std::string::npos) continue;
      const std::string names = option.substr(0, option.find("  ", 2));
      const bool takes_value = names.find(' ', 2) != std::string::npos;  // "--out TEXT", not "--force"
      if (!takes_value) continue;
      EXPECT_TRUE(option.find("default") != std::string::npos || option.find("REQUIRED") != std::string::npos)
          << option;
    }
  }
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(bulbfarm("").exit_code, 2);
  EXPECT_EQ(bulbfarm("render").exit_code, 2);
  EXPECT_EQ(bulbfarm("frobnicate").exit_code, 2);
  const CommandResult missing = bulbfarm("check /nonexistent/scene.json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/scene.json"), std::string::npos) << missing.err;
}

// Every bad value comes with a valid scene or timeline and a writable output, so the exit code can only come
// from the option, and the message must name it. (A missing scene file once stood in for the option's own
// check: `render x.json --threads -3` exited 2 for the file.)
TEST(Cli, BadOptionValuesExitTwoNamingTheOption) {
  TempDir dir;
  const std::string still = quote(kTimelines + "/still.json");
  const std::string small = quote(std::string(BULBFARM_TEST_DATA) + "/farm/small.json");
  // Small enough that a render slipping through costs little; the test still fails on its exit code.
  const std::string render = "render " + still + " --out " + quote(dir.file("x.png")) + " ";
  const std::string tiny = " --width 16 --height 8";
  const std::string run = "run " + small + " --job " + quote(dir.file("job")) + " --no-video ";
  const std::pair<std::string, std::string> cases[] = {
      {render + "--threads -3" + tiny, "--threads"},
      {render + "--frame -1" + tiny, "--frame"},
      // Issue 27: past the timeline's frames (still.json has one, frame 0) once rendered with exit 0.
      {render + "--frame 99" + tiny, "--frame within 0-0"},
      {render + "--frame 10000000" + tiny, "--frame within 0-0"},
      {render + "--width 0 --height 8", "--width"},
      {render + "--samples 0" + tiny, "--samples"},
      {run + "--workers 0", "--workers: must be greater than 0, got 0"},
      {run + "--threads-per-worker 0", "--threads-per-worker: must be greater than 0"},
      {run + "--retries -1", "--retries: must be 0 or more, got -1"},
      {run + "--frame-timeout -5", "--frame-timeout: must be 0 or more"},
      {run + "--workers two", "--workers: 'two' is not a number"},
      {run + "--stall-timeout -1", "--stall-timeout"},
      {run + "--frames 0-1x0", "--frames"},
      {"bench --quick --width 16 --height 8 --repetitions 0", "--repetitions"},
  };
  for (const auto& [args, option] : cases) {
    SCOPED_TRACE(args);
    const CommandResult r = bulbfarm(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
    // CLI11's own range checks printed the largest double in 309 digits.
    EXPECT_EQ(r.err.find("179769313"), std::string::npos) << r.err;
  }
  // Issue 27: a bad --view was ignored where the output is an EXR.
  const CommandResult view =
      bulbfarm("render " + still + " --out " + quote(dir.file("x.exr")) + tiny + " --view bogus");
  EXPECT_EQ(view.exit_code, 2) << view.err;
  EXPECT_NE(view.err.find("unknown view 'bogus'"), std::string::npos) << view.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.exr")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png"))) << "a bad option rendered nothing";
  EXPECT_FALSE(std::filesystem::exists(dir.file("job"))) << "a bad option started no job";
}

TEST(Cli, RenderWritesPngAndExrWithPasses) {
  TempDir dir;
  const std::string scene = kTimelines + "/still.json";
  const CommandResult png = bulbfarm("render " + quote(scene) + " --width 64 --height 36 --samples 2 --out " +
                                     quote(dir.file("b.png")));
  ASSERT_EQ(png.exit_code, 0) << png.err;
  EXPECT_TRUE(std::filesystem::file_size(dir.file("b.png")) > 100);
  const CommandResult exr =
      bulbfarm("render " + quote(scene) + " --width 64 --height 36 --out " + quote(dir.file("b.exr")));
  ASSERT_EQ(exr.exit_code, 0) << exr.err;
  const CommandResult header = run("exrheader " + quote(dir.file("b.exr")));
  ASSERT_EQ(header.exit_code, 0) << header.err;
  // The default passes: R, G, B, A and Z (N, steps and iterations on request).
  for (const char* needle :
       {"R, 16-bit floating-point", "G, 16-bit", "B, 16-bit", "A, 16-bit", "Z, 32-bit floating-point",
        "chromaticities", "framesPerSecond", "bulbfarm:build", "simd="})
    EXPECT_NE(header.out.find(needle), std::string::npos) << needle << "\n" << header.out;
  for (const char* absent : {"N.X", "steps", "iterations", "interior"})
    EXPECT_EQ(header.out.find(absent), std::string::npos) << absent << "\n" << header.out;
}

std::string exr_scene_hash(const std::string& exr) {
  const CommandResult header = run("exrheader " + quote(exr));
  EXPECT_EQ(header.exit_code, 0) << header.err;
  std::smatch m;
  if (!std::regex_search(header.out, m,
                         std::regex(R"(bulbfarm:sceneHash \(type string\): \"([0-9A-F]{40})\")")))
    ADD_FAILURE() << header.out;
  return m.size() > 1 ? m[1].str() : "";
}

// --width/--height/--samples change the scene: the EXR's scene hash must be the one of what was rendered,
// i.e. the same as for a file that asks for that size itself.
TEST(Cli, RenderWritesThroughASymbolicLink) {
  // Issue 27: --out LINK replaced the link with a regular file; it writes the file the link names.
  TempDir dir;
  std::filesystem::create_directory(dir.file("shots"));
  test::write_file(dir.file("shots/frame.png"), "old");
  std::filesystem::create_symlink("shots/frame.png", dir.file("latest.png"));
  const CommandResult r = bulbfarm("render " + quote(kTimelines + "/still.json") +
                                   " --width 16 --height 8 --out " + quote(dir.file("latest.png")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_symlink(dir.file("latest.png")));
  EXPECT_EQ(test::read_file(dir.file("shots/frame.png")).substr(1, 3), "PNG");
}

TEST(Cli, SceneHashDescribesTheOverriddenScene) {
  TempDir dir;
  const std::string still = kTimelines + "/still.json";
  Json j = Json::parse(read_file(still));
  const std::string original_hash = json_sha1(Timeline::load(still).evaluate_json(0));
  j["output"]["width"] = 40;
  j["output"]["height"] = 24;
  j["output"]["samples"] = 2;
  write_file(dir.file("small.json"), j.dump(2));
  const CommandResult a =
      bulbfarm("render " + quote(dir.file("small.json")) + " --out " + quote(dir.file("a.exr")));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const CommandResult b = bulbfarm("render " + quote(still) + " --width 40 --height 24 --samples 2 --out " +
                                   quote(dir.file("b.exr")));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string hash_a = exr_scene_hash(dir.file("a.exr")), hash_b = exr_scene_hash(dir.file("b.exr"));
  EXPECT_EQ(hash_b, hash_a);
  EXPECT_NE(hash_b, original_hash);
  // The same pixels, in the render and in the file (whose name the line gives).
  const auto hashes = [](std::string out) {
    out = out.substr(out.find("pixel sha1"));
    return out.substr(0, out.find(" ("));
  };
  EXPECT_EQ(hashes(b.out), hashes(a.out));
}

TEST(Cli, OutputExtensionMustBeKnownAndExistingFilesSurviveBadInput) {
  TempDir dir;
  const std::string keep = dir.file("keep.png");
  write_file(keep, "precious");
  const CommandResult r =
      bulbfarm("render " + quote(kScenes + "/bad/power_low.json") + " --out " + quote(keep));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(read_file(keep), "precious") << "a failed render must not touch an existing file";
  const CommandResult tiff = bulbfarm("render " + quote(kTimelines + "/still.json") +
                                      " --width 8 --height 8 --out " + quote(dir.file("x.tiff")));
  EXPECT_EQ(tiff.exit_code, 2) << tiff.err;
  EXPECT_NE(tiff.err.find(".tiff"), std::string::npos) << tiff.err;
}

TEST(Cli, SimdChoiceIsValidatedAndRecorded) {
  TempDir dir;
  const CommandResult bad = bulbfarm("render " + quote(kTimelines + "/still.json") +
                                     " --simd NEON9000 --out " + quote(dir.file("x.png")));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("scalar"), std::string::npos) << "lists what exists: " << bad.err;
  const CommandResult version = bulbfarm("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("simd: "), std::string::npos) << version.out;
  const CommandResult scalar =
      bulbfarm("render " + quote(kTimelines + "/still.json") + " --width 16 --height 8 --simd scalar --out " +
               quote(dir.file("s.png")));
  EXPECT_EQ(scalar.exit_code, 0) << scalar.err;
  EXPECT_NE(scalar.out.find("[scalar, float, proxies off]"), std::string::npos) << scalar.out;
}

// The build fingerprint names the commit (generated at build time by cmake/GitCommit.cmake).
TEST(Cli, VersionNamesTheCommit) {
  const CommandResult version = bulbfarm("--version");
  ASSERT_EQ(version.exit_code, 0);
  EXPECT_TRUE(std::regex_search(version.out, std::regex("commit=([0-9a-f]{12}|unknown) "))) << version.out;
}

TEST(Cli, CheckSummarisesAValidScene) {
  const CommandResult r = bulbfarm("check " + quote(kTimelines + "/still.json"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1280"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace bulbfarm::test
