// Assembly and golden files: the H.264 MP4 and the ProRes master (checked with ffprobe: frame count, size,
// pixel format, colour tags), ffmpeg missing from PATH, a farm stopped or killed while ffmpeg runs, and
// golden hash files through hashes/verify.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <thread>

#include "base/json_doc.h"
#include "farm/journal.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;
using test::quote;

const std::string kSmall = std::string(BULBFARM_TEST_DATA) + "/farm/small.json";  // 48x32, frames 0-5
const std::string kOdd = std::string(BULBFARM_TEST_DATA) + "/farm/odd.json";      // 45x27, frames 3-6

// ffprobe's view of the first video stream, as JSON.
Json probe(const std::string& video) {
  const auto r = test::run(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,profile,width,height,pix_fmt,color_space,color_primaries,color_transfer,"
      "color_range,nb_read_frames,r_frame_rate -of json " +
      quote(video));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return Json::parse(r.out)["streams"][0];
}

TEST(FarmVideo, Mp4HasEveryFrameEvenSizeAndBt709Tags) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  const auto r = test::bulbfarm("run " + quote(kOdd) + " --job " + quote(job) + " --workers 2 --prores");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(job + "/video/odd.mp4 (4 frames)"), std::string::npos) << r.out;

  const Json mp4 = probe(job + "/video/odd.mp4");
  EXPECT_EQ(mp4["codec_name"], "h264");
  EXPECT_EQ(mp4["nb_read_frames"], "4");
  EXPECT_EQ(mp4["width"], 46);  // padded to even
  EXPECT_EQ(mp4["height"], 28);
  EXPECT_EQ(mp4["pix_fmt"], "yuv420p");
  EXPECT_EQ(mp4["color_space"], "bt709");
  EXPECT_EQ(mp4["color_primaries"], "bt709");
  EXPECT_EQ(mp4["color_transfer"], "iec61966-2-1");
  EXPECT_EQ(mp4["color_range"], "tv");
  EXPECT_EQ(mp4["r_frame_rate"], "25/1");

  const Json mov = probe(job + "/video/odd.mov");
  EXPECT_EQ(mov["codec_name"], "prores");
  EXPECT_EQ(mov["profile"], "HQ");
  EXPECT_EQ(mov["nb_read_frames"], "4");
  EXPECT_EQ(mov["pix_fmt"], "yuv422p10le");
  EXPECT_EQ(mov["color_space"], "bt709");
  EXPECT_EQ(mov["color_primaries"], "bt709");
  EXPECT_EQ(mov["color_transfer"], "bt709");

  size_t written = 0;
  for (const Json& e : farm::read_journal(job + "/journal.jsonl"))
    if (e.value("event", "") == "video_written") ++written;
  EXPECT_EQ(written, 2u);
  for (const auto& e : fs::directory_iterator(job + "/video"))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();

  // Nothing new to render: the video is left as it is.
  const auto again = test::bulbfarm("resume " + quote(job) + " --prores");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("up to date"), std::string::npos) << again.out;
}

TEST(FarmVideo, FfmpegMissingFromPathIsAnErrorThatKeepsTheFrames) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  fs::create_directory(dir.file("empty-bin"));
  const auto r = test::run("PATH=" + quote(dir.file("empty-bin")) + " " + quote(BULBFARM_EXE) + " run " +
                           quote(kSmall) + " --job " + quote(job) + " --workers 2");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("ffmpeg not found on PATH"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("all 6 frames are kept"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(job + "/video/small.mp4"));
  EXPECT_EQ(test::bulbfarm("verify " + quote(job)).exit_code, 0);

  // With ffmpeg back, resume renders nothing and makes the video.
  const auto resume = test::bulbfarm("resume " + quote(job));
  ASSERT_EQ(resume.exit_code, 0) << resume.err;
  EXPECT_NE(resume.out.find("0 to render"), std::string::npos) << resume.out;
  EXPECT_EQ(probe(job + "/video/small.mp4")["nb_read_frames"], "6");
}

// fs::rename's filesystem_error is not an Error: it reached main as a bare "filesystem error", unjournalled,
// and left the encoded temporary file behind.
TEST(FarmVideo, VideoThatCannotBePublishedIsAnErrorThatKeepsTheFrames) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  fs::create_directories(job + "/video/small.mp4");
  test::write_file(job + "/video/small.mp4/in-the-way", "x");
  const auto r = test::bulbfarm("run " + quote(kSmall) + " --job " + quote(job) + " --workers 2");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("cannot publish"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("small.mp4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hint: "), std::string::npos) << r.err;
  int failed = 0;
  for (const Json& e : farm::read_journal(job + "/journal.jsonl"))
    if (e.value("event", "") == "video_failed") ++failed;
  EXPECT_EQ(failed, 1);
  for (const auto& e : fs::directory_iterator(job + "/video"))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  EXPECT_EQ(test::bulbfarm("verify " + quote(job)).exit_code, 0);
}

std::vector<std::string> temporaries_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) names.push_back(e.path().string());
  return names;
}

struct FrozenTool {
  pid_t farm = -1;
  pid_t tool = -1;  // stopped with SIGSTOP
};

// Renders the small job's frames, then starts `bulbfarm resume` on it, which goes straight to the video,
// and waits until one of the farm's tools (ffmpeg, or ffprobe after it) runs while the encoded temporary
// file is on disk. That tool is frozen with SIGSTOP, so that the farm waits for it in the middle of the
// video for as long as the test needs, whatever the machine's speed.
FrozenTool farm_frozen_in_video(const test::TempDir& dir) {
  const std::string job = dir.file("job");
  const auto frames =
      test::bulbfarm("run " + quote(kSmall) + " --job " + quote(job) + " --workers 2 --no-video");
  EXPECT_EQ(frames.exit_code, 0) << frames.err;
  FrozenTool f;
  // The frames were rendered --no-video, which the job remembers: the resume asks for the video.
  f.farm = test::spawn({BULBFARM_EXE, "resume", job, "--video"}, dir.file("out"), dir.file("err"));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (!temporaries_in(job + "/video").empty())
      for (const auto& [child, args] : test::children_of(f.farm)) {
        ::kill(child, SIGSTOP);
        f.tool = child;
        return f;
      }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ADD_FAILURE() << "the farm never ran ffmpeg: " << test::read_file(dir.file("err"));
  return f;
}

int wait_status(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

// SIGTERM while ffmpeg wrote the video: run_tool killed ffmpeg and threw, and the half-written
// video/.small.mp4.tmp-PID stayed behind.
TEST(FarmVideo, SigtermWhileTheVideoIsEncodedLeavesNoTemporaryFile) {
  test::TempDir dir;
  const FrozenTool f = farm_frozen_in_video(dir);
  ASSERT_GT(f.tool, 0);
  ASSERT_EQ(::kill(f.farm, SIGTERM), 0);
  const int status = wait_status(f.farm);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 130) << status << test::read_file(dir.file("err"));
  EXPECT_NE(test::read_file(dir.file("err")).find("interrupted while"), std::string::npos)
      << test::read_file(dir.file("err"));
  EXPECT_EQ(temporaries_in(dir.file("job") + "/video"), std::vector<std::string>());
  EXPECT_FALSE(fs::exists(dir.file("job") + "/video/small.mp4"));
  // The interrupted video is made by the next run.
  const auto resume = test::bulbfarm("resume " + quote(dir.file("job")));
  ASSERT_EQ(resume.exit_code, 0) << resume.err;
  EXPECT_EQ(probe(dir.file("job") + "/video/small.mp4")["nb_read_frames"], "6");
}

// A farm killed by SIGKILL while ffmpeg ran: ffmpeg went on encoding into the job directory for a farm
// that was gone (the workers died with it, the tools did not). The test process is made the subreaper of
// what it starts, so that the orphan comes back to it and its end can be seen.
TEST(FarmVideo, VideoToolsDieWithAFarmKilledBySigkill) {
  ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  test::TempDir dir;
  const FrozenTool f = farm_frozen_in_video(dir);
  ASSERT_GT(f.tool, 0);
  ASSERT_EQ(::kill(f.farm, SIGKILL), 0);
  const int farm_status = wait_status(f.farm);
  EXPECT_TRUE(WIFSIGNALED(farm_status) && WTERMSIG(farm_status) == SIGKILL) << farm_status;
  ::kill(f.tool, SIGCONT);  // an orphan would now finish its work
  const int tool_status = wait_status(f.tool);
  EXPECT_TRUE(WIFSIGNALED(tool_status) && WTERMSIG(tool_status) == SIGKILL)
      << "the tool outlived its farm and ended with status " << tool_status;
  ::prctl(PR_SET_CHILD_SUBREAPER, 0);
  // What the killed farm left is swept by the next run, which makes the video.
  const auto resume = test::bulbfarm("resume " + quote(dir.file("job")));
  ASSERT_EQ(resume.exit_code, 0) << resume.err;
  EXPECT_EQ(temporaries_in(dir.file("job") + "/video"), std::vector<std::string>());
  EXPECT_EQ(probe(dir.file("job") + "/video/small.mp4")["nb_read_frames"], "6");
}

TEST(FarmVideo, GoldenFileRoundTripsThroughHashesAndVerify) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  ASSERT_EQ(
      test::bulbfarm("run " + quote(kSmall) + " --job " + quote(job) + " --workers 2 --no-video").exit_code,
      0);
  const std::string golden = dir.file("golden.txt");
  const auto written = test::bulbfarm("hashes " + quote(job) + " --out " + quote(golden));
  ASSERT_EQ(written.exit_code, 0) << written.err;
  const std::string text = test::read_file(golden);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 6);
  EXPECT_EQ(text, test::bulbfarm("hashes " + quote(job)).out);

  const auto ok = test::bulbfarm("verify " + quote(job) + " --golden " + quote(golden));
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  EXPECT_NE(ok.out.find("all 6 frames match"), std::string::npos) << ok.out;

  // One changed hash and one missing line: verify names both frames and exits 3.
  std::string edited = text;
  const size_t line2 = edited.find("small.0002.exr ") + 15;
  edited[line2] = edited[line2] == '0' ? '1' : '0';
  const size_t line4 = edited.find("small.0004.exr");
  edited.erase(line4, edited.find('\n', line4) + 1 - line4);
  test::write_file(golden, edited);
  const auto bad = test::bulbfarm("verify " + quote(job) + " --golden " + quote(golden));
  EXPECT_EQ(bad.exit_code, 3) << bad.out << bad.err;
  EXPECT_NE(bad.out.find("small.0002.exr: pixel hash"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("small.0004.exr: not in the golden file"), std::string::npos) << bad.out;
  EXPECT_NE(bad.err.find("frame(s) 2, 4"), std::string::npos) << bad.err;

  // is_sha1 takes lower-case hex, so the comparison must too.
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  ASSERT_NE(lower, text);
  test::write_file(golden, lower);
  const auto lower_ok = test::bulbfarm("verify " + quote(job) + " --golden " + quote(golden));
  EXPECT_EQ(lower_ok.exit_code, 0) << lower_ok.out << lower_ok.err;

  test::write_file(golden, "small.0000.exr nothex\n");
  EXPECT_EQ(test::bulbfarm("verify " + quote(job) + " --golden " + quote(golden)).exit_code, 2);
}

}  // namespace
}  // namespace bulbfarm
