// The job report (`bulbfarm report`, and the pages `bulbfarm run` keeps current): escaping and plots as
// units, then the real binary on real jobs: thumbnails made once, nothing written outside DIR/report/, bad
// input, a thumbnail that cannot be made, verify, golden and compare results on the page, and a report that
// cannot be written never failing the render. The page in a real browser: tests/browser/.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "base/markup.h"
#include "report/plot.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;
using test::quote;

const std::string kTimeline = std::string(BULBFARM_TEST_DATA) + "/farm/small.json";  // frames 0-5, 48x32

size_t count_of(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// Every regular file under `dir` with its modification time.
std::map<std::string, fs::file_time_type> snapshot(const std::string& dir) {
  std::map<std::string, fs::file_time_type> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[e.path().string()] = e.last_write_time();
  return files;
}

test::CommandResult run_small(const std::string& job, const std::string& extra = "",
                              const std::string& env = "") {
  return test::run(env + (env.empty() ? "" : " ") + quote(BULBFARM_EXE) + " run " + quote(kTimeline) +
                   " --job " + quote(job) + " --no-video --workers 2 " + extra);
}

TEST(ReportMarkup, EscapesEveryCharacterThatCouldBecomeMarkup) {
  EXPECT_EQ(markup::escape("<script>alert(\"x\" & 'y')</script>"),
            "&lt;script&gt;alert(&quot;x&quot; &amp; &#39;y&#39;)&lt;/script&gt;");
  EXPECT_EQ(markup::escape(std::string("a\x01"
                                       "b\x7f"
                                       "c\td\n",
                                       8)),
            "a\xEF\xBF\xBD"
            "b\xEF\xBF\xBD"
            "c\td\n");
  EXPECT_EQ(markup::escape("caf\xC3\xA9"), "caf\xC3\xA9");  // UTF-8 is kept
}

TEST(ReportMarkup, FilePathsBecomeUrlPathsThatCannotEndAnAttribute) {
  EXPECT_EQ(markup::url_path("../job #1/a b?c%d\"e'f<g>&.png"),
            "../job%20%231/a%20b%3Fc%25d%22e%27f%3Cg%3E%26.png");
  EXPECT_EQ(markup::url_path("frames/small.0001.png"), "frames/small.0001.png");
}

TEST(ReportPlot, EveryFrameHasOneMarkWithOrWithoutAValue) {
  using report::FrameMark;
  const std::vector<report::PlotPoint> points = {{0, true, 1.5, FrameMark::kDone},
                                                 {10, true, 2.5, FrameMark::kRetried},
                                                 {20, false, 0, FrameMark::kFailed},
                                                 {30, true, 0.5, FrameMark::kTimedOut},
                                                 {40, false, 0, FrameMark::kPending}};
  const std::string svg = report::svg_plot("p<1>", "time <s>", "s\"", points);
  EXPECT_EQ(count_of(svg, "data-frame=\""), 5u);
  EXPECT_EQ(count_of(svg, "<circle class=\"pt "), 3u);
  EXPECT_EQ(count_of(svg, "<path class=\"pt failed\" data-frame=\"20\""), 1u);
  EXPECT_EQ(count_of(svg, "class=\"pt retried\" data-frame=\"10\""), 1u);
  EXPECT_EQ(count_of(svg, "class=\"pt timed-out\" data-frame=\"30\""), 1u);
  EXPECT_EQ(svg.find("<1>"), std::string::npos);
  EXPECT_EQ(svg.find("<s>"), std::string::npos);
  EXPECT_NE(svg.find("id=\"p&lt;1&gt;\""), std::string::npos);
  // An empty job still draws an axis.
  EXPECT_NE(report::svg_plot("e", "empty", "s", {}).find("</svg>"), std::string::npos);
}

TEST(ReportCommand, RunWritesThePageThumbnailsAreMadeOnceAndNothingOutsideReportChanges) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  const auto r = run_small(job);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("bulbfarm: report " + job + "/report/index.html"), std::string::npos) << r.out;
  const std::string page = test::read_file(job + "/report/index.html");
  EXPECT_EQ(count_of(page, "<figure class=\"frame done\""), 6u);
  EXPECT_EQ(count_of(page, "<img src=\"thumbs/small."), 6u);
  EXPECT_EQ(page.find("http-equiv=\"refresh\""), std::string::npos);  // finished: no reload
  EXPECT_NE(page.find("id=\"state\">Finished<"), std::string::npos);

  const auto before = snapshot(job);
  const auto again = test::bulbfarm("report " + quote(job) + " --verify");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("6 of 6 frames done, 0 failed; 0 new thumbnails"), std::string::npos) << again.out;
  const auto after = snapshot(job);
  for (const auto& [path, time] : after) {
    const auto old = before.find(path);
    if (old != before.end() && old->second == time) continue;
    EXPECT_EQ(path.rfind(job + "/report/", 0), 0u) << path << " was written outside DIR/report/";
    EXPECT_EQ(path.find("/thumbs/"), std::string::npos) << path << ": a thumbnail was made again";
  }
  for (const auto& [path, time] : before) EXPECT_TRUE(after.count(path)) << path << " disappeared";
  EXPECT_NE(test::read_file(job + "/report/index.html").find("all 6 frames re-hashed"), std::string::npos);
}

TEST(ReportCommand, BadInputExitsTwoNamingIt) {
  test::TempDir dir;
  const auto missing = test::bulbfarm("report " + quote(dir.file("nope")));
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  EXPECT_NE(missing.err.find(dir.file("nope")), std::string::npos) << missing.err;
  ASSERT_EQ(run_small(dir.file("job"), "--no-report").exit_code, 0);
  EXPECT_FALSE(fs::exists(dir.file("job/report"))) << "--no-report wrote a report";
  const auto out_dir = test::bulbfarm("report " + quote(dir.file("job")) + " --out " + quote(dir.path()));
  EXPECT_EQ(out_dir.exit_code, 2) << out_dir.err;
  EXPECT_NE(out_dir.err.find("is a directory"), std::string::npos) << out_dir.err;
  const auto golden =
      test::bulbfarm("report " + quote(dir.file("job")) + " --golden " + quote(dir.file("g.txt")));
  EXPECT_EQ(golden.exit_code, 2) << golden.err;
  EXPECT_NE(golden.err.find("g.txt does not exist"), std::string::npos) << golden.err;
  const auto option = test::bulbfarm("report " + quote(dir.file("job")) + " --bogus");
  EXPECT_EQ(option.exit_code, 2) << option.err;
}

TEST(ReportCommand, AThumbnailThatCannotBeMadeIsShownAndDoesNotFailThePage) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  ASSERT_EQ(run_small(job, "--no-report").exit_code, 0);
  test::write_file(job + "/frames/small.0002.png", "not a PNG any more");
  const auto r = test::bulbfarm("report " + quote(job));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("frame 2: no thumbnail: cannot read"), std::string::npos) << r.err;
  const std::string page = test::read_file(job + "/report/index.html");
  EXPECT_EQ(count_of(page, "<img src=\"thumbs/small."), 5u);
  EXPECT_NE(page.find("no thumbnail: cannot read"), std::string::npos);
  // --verify sees the PNG differs from its record.
  const auto v = test::bulbfarm("report " + quote(job) + " --verify");
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(test::read_file(job + "/report/index.html").find("1 of 6 frames do not verify"),
            std::string::npos);
}

TEST(ReportCommand, GoldenAndCompareResultsAreOnThePage) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  ASSERT_EQ(run_small(job, "--no-report").exit_code, 0);
  // A golden hash file with frame 4 changed, and a golden image set whose frame 1 is another render of
  // frame 1 (fov 41 instead of 40).
  std::string golden = test::bulbfarm("hashes " + quote(job)).out;
  const size_t at = golden.find("small.0004.exr ");
  ASSERT_NE(at, std::string::npos);
  golden[at + 15] = golden[at + 15] == '0' ? '1' : '0';
  test::write_file(dir.file("golden.txt"), golden);
  test::small_timeline(dir, Json{{"camera", {{"fov", 41}}}}, "wider.json");
  ASSERT_EQ(test::run(quote(BULBFARM_EXE) + " run " + quote(dir.file("wider.json")) + " --job " +
                      quote(dir.file("wider")) + " --frames 1-1 --no-video --no-report")
                .exit_code,
            0);
  fs::create_directory(dir.file("images"));
  for (int f = 0; f < 6; ++f) {
    const std::string name = "small.000" + std::to_string(f) + ".exr";
    fs::copy_file((f == 1 ? dir.file("wider") : job) + "/frames/" + name, dir.file("images/" + name));
  }
  const auto cmp = test::run(quote(BULBFARM_EXE) + " compare " + quote(job) + " " +
                             quote(dir.file("images")) + " --json --diff-dir " + quote(dir.file("diff")));
  ASSERT_EQ(cmp.exit_code, 3) << cmp.err;
  test::write_file(job + "/compare.json", cmp.out);  // where the report looks for compare's results
  const auto r = test::bulbfarm("report " + quote(job) + " --golden " + quote(dir.file("golden.txt")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = test::read_file(job + "/report/index.html");
  EXPECT_NE(page.find("1 frame(s) differ or are missing"), std::string::npos);
  EXPECT_NE(page.find("<tr><th>frame 4</th><td class=\"bad\">pixel hash differs from the golden"),
            std::string::npos);
  EXPECT_NE(page.find("6 frames, 5 pass (5 identical), 0 warn, 1 fail"), std::string::npos) << page;
  EXPECT_NE(page.find("<tr><th>small.0001.exr</th><td class=\"bad\">fail: R,G,B,A: max error"),
            std::string::npos);
  EXPECT_NE(page.find("small.0001.diff.png\">diff image</a>"), std::string::npos);
  EXPECT_EQ(count_of(page, "compare fail</span>"), 1u);
}

TEST(ReportCommand, AReportThatCannotBeWrittenNeverFailsTheRender) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  fs::create_directories(job);
  test::write_file(job + "/report", "a file where the report's directory would go");
  const auto r = run_small(job);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("bulbfarm: all 6 frames done"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bulbfarm: warning: the report could not be"), std::string::npos) << r.out;
  EXPECT_EQ(test::bulbfarm("verify " + quote(job)).exit_code, 0);
}

}  // namespace
}  // namespace bulbfarm
