// The local farm end to end, through the real bulbfarm binary and real worker processes: identical hashes
// for any worker count, killed and hung workers, SIGTERM and resume, corruption found by hash, a frame
// that always fails, a changed timeline refused, status and the one-shot worker.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <thread>

#include "base/json_doc.h"
#include "farm/journal.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;
using test::quote;

const std::string kTimeline = std::string(BULBFARM_TEST_DATA) + "/farm/small.json";  // frames 0-5, 48x32

// `bulbfarm run` on the small timeline into `job`, without video (video has its own tests).
test::CommandResult run_farm(const std::string& job, const std::string& extra = "",
                             const std::string& env = "") {
  return test::run(env + (env.empty() ? "" : " ") + quote(BULBFARM_EXE) + " run " + quote(kTimeline) +
                   " --job " + quote(job) + " --no-video " + extra);
}

std::string hashes(const std::string& job) {
  const auto r = test::bulbfarm("hashes " + quote(job));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

std::vector<Json> events(const std::string& job, const std::string& name) {
  std::vector<Json> out;
  for (const Json& e : farm::read_journal(job + "/journal.jsonl"))
    if (e.value("event", "") == name) out.push_back(e);
  return out;
}

// Frames that reached frame_done after the last job_started/job_resumed.
std::vector<int> frames_done_in_last_run(const std::string& job) {
  std::vector<int> done;
  for (const Json& e : farm::read_journal(job + "/journal.jsonl")) {
    const std::string name = e.value("event", "");
    if (name == "job_started" || name == "job_resumed") done.clear();
    if (name == "frame_done") done.push_back(e["frame"].get<int>());
  }
  std::sort(done.begin(), done.end());
  return done;
}

// A clean reference run, once per test process.
const std::string& clean_hashes() {
  static const std::string text = [] {
    test::TempDir dir;
    const auto r = run_farm(dir.file("job"), "--workers 1");
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    return hashes(dir.file("job"));
  }();
  return text;
}

// The farm in the background (to signal it while it runs); stdout/stderr go to files in `dir`.
pid_t spawn_farm(const std::string& job, const std::string& extra, const std::string& env,
                 const std::string& dir) {
  const std::string command = "exec env " + env + " " + quote(BULBFARM_EXE) + " run " + quote(kTimeline) +
                              " --job " + quote(job) + " --no-video " + extra + " >" + quote(dir + "/out") +
                              " 2>" + quote(dir + "/err") + " </dev/null";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Polls until `ready` holds (true) or 60 s pass (false).
bool wait_until(const std::function<bool()>& ready) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// The pid of the worker that started `frame` (attempt), from the journal; 0 if not yet.
int worker_on(const std::string& job, int frame, int attempt) {
  for (const Json& e : events(job, "frame_started"))
    if (e["frame"] == frame && e["attempt"] == attempt) return e["pid"].get<int>();
  return 0;
}

// The attempt's log, while it runs (.part) or once closed.
std::string attempt_log(const std::string& job, int frame, int attempt) {
  char name[96];
  std::snprintf(name, sizeof name, "/logs/small.%04d.attempt-%d.log", frame, attempt);
  const std::string path = job + name;
  if (fs::exists(path + ".part")) return test::read_file(path + ".part");
  return fs::exists(path) ? test::read_file(path) : "";
}

bool attempt_failed(const std::string& job, int frame, int attempt) {
  for (const Json& e : events(job, "attempt_failed"))
    if (e["frame"] == frame && e["attempt"] == attempt) return true;
  return false;
}

TEST(Farm, OneAndTwoWorkersGiveIdenticalHashes) {
  test::TempDir dir;
  const auto two = run_farm(dir.file("two"), "--workers 2");
  ASSERT_EQ(two.exit_code, 0) << two.out << two.err;
  const std::string h = hashes(dir.file("two"));
  EXPECT_EQ(std::count(h.begin(), h.end(), '\n'), 6);
  EXPECT_NE(h.find("small.0000.exr "), std::string::npos) << h;
  EXPECT_NE(h.find("small.0005.exr "), std::string::npos) << h;
  EXPECT_EQ(h, clean_hashes());
  // Two workers really ran.
  EXPECT_EQ(events(dir.file("two"), "worker_started").size(), 2u);
  for (int f = 0; f <= 5; ++f) {
    char name[64];
    std::snprintf(name, sizeof name, "/small.%04d", f);
    EXPECT_TRUE(fs::exists(dir.file("two") + "/frames" + name + ".exr"));
    EXPECT_TRUE(fs::exists(dir.file("two") + "/frames" + name + ".png"));
    EXPECT_TRUE(fs::exists(dir.file("two") + "/records" + name + ".json"));
    EXPECT_TRUE(fs::exists(dir.file("two") + "/logs" + name + ".attempt-1.log"));
  }
  const Json record = Json::parse(test::read_file(dir.file("two") + "/records/small.0003.json"));
  EXPECT_EQ(record["attempts"], 1);
  EXPECT_GT(record["de_evaluations"].get<uint64_t>(), 0u);
  EXPECT_GT(record["peak_rss_kb"].get<uint64_t>(), 0u);
  EXPECT_FALSE(record["build"].get<std::string>().empty());
  // Running it again renders nothing.
  const auto again = run_farm(dir.file("two"), "--workers 2");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(frames_done_in_last_run(dir.file("two")).empty());
  EXPECT_NE(again.out.find("6 done, 0 to render"), std::string::npos) << again.out;
}

TEST(Farm, WorkerThatKillsItselfMidFrameIsReplacedAndTheFrameRetried) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  const auto r = run_farm(job, "--workers 2", "BULBFARM_FAULT=crash-frame=2:attempt=1");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(hashes(job), clean_hashes());
  const auto failed = events(job, "attempt_failed");
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0]["frame"], 2);
  EXPECT_NE(failed[0]["reason"].get<std::string>().find("SIGKILL"), std::string::npos) << failed[0].dump();
  EXPECT_EQ(events(job, "worker_replaced").size(), 1u);
  EXPECT_EQ(Json::parse(test::read_file(job + "/records/small.0002.json"))["attempts"], 2);
  // The dead attempt's log was closed by the scheduler with the cause.
  EXPECT_NE(test::read_file(job + "/logs/small.0002.attempt-1.log").find("SIGKILL"), std::string::npos);
}

// A worker with two threads publishes frame N while it renders N+1 ("rendered N" before "done N"). The
// frames are the same as a one-thread worker's, every attempt's log ends with its own outcome, and the
// worker's stdout/stderr stay with the newest attempt.
TEST(Farm, PublishingWhileRenderingTheNextFrameChangesNoFrame) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  const auto r = run_farm(job, "--workers 1 --threads-per-worker 2");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(hashes(job), clean_hashes());
  EXPECT_EQ(frames_done_in_last_run(job), (std::vector<int>{0, 1, 2, 3, 4, 5}));
  for (int frame = 0; frame <= 5; ++frame) {
    const std::string log =
        test::read_file(job + "/logs/small.000" + std::to_string(frame) + ".attempt-1.log");
    EXPECT_NE(log.find("attempt done"), std::string::npos) << log;
    const Json record =
        Json::parse(test::read_file(job + "/records/small.000" + std::to_string(frame) + ".json"));
    EXPECT_GT(record["publish_seconds"].get<double>(), 0.0);
  }
  // The same run without the overlap: identical frames.
  const auto serial =
      run_farm(dir.file("serial"), "--workers 1 --threads-per-worker 2", "BULBFARM_OVERLAP=0");
  ASSERT_EQ(serial.exit_code, 0) << serial.out << serial.err;
  EXPECT_EQ(hashes(dir.file("serial")), clean_hashes());
}

// A worker killed while it publishes one frame and renders the next loses both attempts, and both frames
// are rendered again.
TEST(Farm, AWorkerKilledWhilePublishingLosesThePublishedAndTheRenderedFrame) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  const auto r =
      run_farm(job, "--workers 1 --threads-per-worker 2", "BULBFARM_FAULT=crash-frame=2:attempt=1");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(hashes(job), clean_hashes());
  std::vector<int> lost;
  for (const Json& e : events(job, "attempt_failed")) lost.push_back(e["frame"].get<int>());
  ASSERT_FALSE(lost.empty());
  EXPECT_EQ(lost[0], 2);  // the frame being published is named first
  EXPECT_LE(lost.size(), 2u);
  if (lost.size() == 2) {
    EXPECT_EQ(lost[1], 3);  // the frame it was rendering, if it had begun
  }
  EXPECT_EQ(Json::parse(test::read_file(job + "/records/small.0002.json"))["attempts"], 2);
}

// A worker killed mid-frame costs that attempt and nothing else, and what it was writing goes with it (its
// temporary files used to stay behind a run that then ended well, until the next run's sweep). The files of
// writers that are alive stay.
TEST(Farm, WorkerKilledFromOutsideWithSigkillLosesOnlyItsAttempt) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  const pid_t farm =
      spawn_farm(job, "--workers 2", "BULBFARM_FAULT=slow-frame=1:attempt=1:seconds=60", dir.path());
  int worker = 0;
  ASSERT_TRUE(wait_until([&] { return (worker = worker_on(job, 1, 1)) > 0; }))
      << test::read_file(dir.file("err"));
  // Once it is inside the frame (it sleeps inside the attempt), kill it like a crash would, with what a
  // worker killed in the middle of writing frame 1 leaves, beside a file that this test is writing.
  ASSERT_TRUE(wait_until([&] {
    return attempt_log(job, 1, 1).find("BULBFARM_FAULT: sleeping") != std::string::npos;
  })) << test::read_file(dir.file("err"));
  const std::string dead_exr = job + "/frames/.small.0001.exr.tmp-" + std::to_string(worker);
  const std::string dead_record = job + "/records/.small.0001.json.tmp-" + std::to_string(worker);
  const std::string live = job + "/frames/.small.0001.png.tmp-" + std::to_string(::getpid());
  for (const std::string& path : {dead_exr, dead_record, live}) test::write_file(path, "half written");
  ASSERT_EQ(::kill(worker, SIGKILL), 0);
  ASSERT_EQ(wait_exit(farm), 0) << test::read_file(dir.file("err"));
  EXPECT_EQ(hashes(job), clean_hashes());
  const auto failed = events(job, "attempt_failed");
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0]["frame"], 1);
  const auto replaced = events(job, "worker_replaced");
  ASSERT_EQ(replaced.size(), 1u);
  EXPECT_EQ(replaced[0]["old_pid"], worker);
  EXPECT_FALSE(fs::exists(dead_exr));
  EXPECT_FALSE(fs::exists(dead_record));
  EXPECT_TRUE(fs::exists(live));
}

TEST(Farm, SigtermThenRunAgainRendersOnlyTheMissingFrames) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  // One worker takes frames in order; frame 3 is slow, so frames 0-2 are done when the farm is stopped.
  const pid_t farm = spawn_farm(job, "--workers 1", "BULBFARM_FAULT=slow-frame=3:seconds=60", dir.path());
  ASSERT_TRUE(wait_until([&] {
    return attempt_log(job, 3, 1).find("BULBFARM_FAULT: sleeping") != std::string::npos;
  })) << test::read_file(dir.file("err"));
  ASSERT_EQ(::kill(farm, SIGTERM), 0);
  EXPECT_EQ(wait_exit(farm), 130);
  EXPECT_NE(test::read_file(dir.file("err")).find("interrupted by SIGTERM"), std::string::npos)
      << test::read_file(dir.file("err"));
  const auto interrupted = events(job, "job_interrupted");
  ASSERT_EQ(interrupted.size(), 1u);
  EXPECT_EQ(interrupted[0]["not_done"], Json::array({3, 4, 5}));
  // Nothing partial under a final name, no temporary files left.
  EXPECT_FALSE(fs::exists(job + "/frames/small.0003.exr"));
  EXPECT_FALSE(fs::exists(job + "/records/small.0003.json"));
  for (const char* sub : {"/frames", "/records", "/logs"})
    for (const auto& e : fs::directory_iterator(job + sub)) {
      const std::string name = e.path().filename().string();
      EXPECT_EQ(name.find(".tmp-"), std::string::npos) << name;
      EXPECT_EQ(name.find(".part"), std::string::npos) << name;
    }

  const auto again = run_farm(job, "--workers 2");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto resumed = events(job, "job_resumed");
  ASSERT_EQ(resumed.size(), 1u);
  EXPECT_EQ(resumed[0]["to_render"], Json::array({3, 4, 5}));
  EXPECT_EQ(frames_done_in_last_run(job), std::vector<int>({3, 4, 5}));
  EXPECT_EQ(hashes(job), clean_hashes());
  // The interrupted attempt keeps its log; the rerun used the next attempt number. An interrupt is not a
  // try: the record counts one attempt and the page says interrupted, not retried (issue 27, defect 5).
  EXPECT_TRUE(fs::exists(job + "/logs/small.0003.attempt-1.log"));
  const Json record = Json::parse(test::read_file(job + "/records/small.0003.json"));
  EXPECT_EQ(record["attempt"], 2);
  EXPECT_EQ(record["attempts"], 1);
  const auto stopped = events(job, "attempt_interrupted");
  ASSERT_EQ(stopped.size(), 1u);
  EXPECT_EQ(stopped[0]["frame"], 3);
  EXPECT_EQ(stopped[0]["attempt"], 1);
  ASSERT_EQ(test::bulbfarm("report " + quote(job)).exit_code, 0);
  const std::string page = test::read_file(job + "/report/index.html");
  EXPECT_NE(page.find("interrupted 1x"), std::string::npos);
  EXPECT_EQ(page.find(" tries"), std::string::npos);
}

TEST(Farm, ReadOnlyCommandsCreateNothing) {
  // Issue 27, defect 4: status, verify, report and compare on a job whose records/ was a file said "cannot
  // create directory .../records" with a hint about permissions, and status recreated a deleted logs/.
  test::TempDir dir;
  const std::string job = dir.file("job");
  ASSERT_EQ(run_farm(job, "--no-report").exit_code, 0);
  test::write_file(dir.file("golden.txt"), hashes(job));
  fs::remove_all(job + "/logs");
  fs::remove_all(job + "/video");
  fs::rename(job + "/records", dir.file("records"));
  test::write_file(job + "/records", "not a directory");
  for (const std::string& command :
       {"status " + quote(job), "verify " + quote(job), "hashes " + quote(job),
        "compare " + quote(job) + " " + quote(dir.file("golden.txt")), "report " + quote(job)}) {
    const auto r = test::bulbfarm(command);
    EXPECT_EQ(r.err.find("cannot create"), std::string::npos) << command << "\n" << r.err;
    EXPECT_EQ(r.err.find("terminate"), std::string::npos) << command << "\n" << r.err;
    EXPECT_FALSE(fs::exists(job + "/logs")) << command;
    EXPECT_FALSE(fs::exists(job + "/video")) << command;
    EXPECT_TRUE(fs::is_regular_file(job + "/records")) << command;
  }
  // Run (a writer) puts them back; with the records restored, nothing needs rendering.
  fs::remove(job + "/records");
  fs::rename(dir.file("records"), job + "/records");
  ASSERT_EQ(run_farm(job, "--no-report").exit_code, 0);
  EXPECT_TRUE(fs::is_directory(job + "/logs"));
  EXPECT_TRUE(fs::is_directory(job + "/video"));
  const auto resumed = events(job, "job_resumed");
  ASSERT_FALSE(resumed.empty());
  EXPECT_EQ(resumed.back()["to_render"], Json::array());
  // The one-shot worker (what the scheduler's hint suggests, and a Slurm task) is a writer too.
  fs::remove_all(job + "/logs");
  fs::remove(job + "/records/small.0001.json");
  const auto one = test::bulbfarm("worker --job " + quote(job) + " --frame 1");
  EXPECT_EQ(one.exit_code, 0) << one.err;
  EXPECT_TRUE(fs::exists(job + "/records/small.0001.json"));
  EXPECT_TRUE(fs::is_directory(job + "/logs"));
}

TEST(Farm, ResumeRemembersWhatTheRunMade) {
  // Issue 27, defect 10: `run --no-video --no-report`, interrupted, then `resume` made a video and a report.
  test::TempDir dir;
  const std::string job = dir.file("job");
  const pid_t farm =
      spawn_farm(job, "--workers 1 --no-report", "BULBFARM_FAULT=slow-frame=3:seconds=60", dir.path());
  ASSERT_TRUE(wait_until([&] {
    return attempt_log(job, 3, 1).find("BULBFARM_FAULT: sleeping") != std::string::npos;
  })) << test::read_file(dir.file("err"));
  ASSERT_EQ(::kill(farm, SIGINT), 0);
  EXPECT_EQ(wait_exit(farm), 130);
  const Json remembered = Json::parse(test::read_file(job + "/job.json"))["deliverables"];
  EXPECT_EQ(remembered, (Json{{"video", false}, {"prores", false}, {"report", false}}));
  const auto resume = test::bulbfarm("resume " + quote(job));
  ASSERT_EQ(resume.exit_code, 0) << resume.err;
  EXPECT_FALSE(fs::exists(job + "/report")) << resume.out;
  EXPECT_TRUE(fs::is_empty(job + "/video")) << resume.out;
  // Told otherwise, it makes the video, and remembers that.
  const auto video = test::bulbfarm("resume " + quote(job) + " --video");
  ASSERT_EQ(video.exit_code, 0) << video.err;
  EXPECT_TRUE(fs::exists(job + "/video/small.mp4")) << video.out;
  EXPECT_EQ(Json::parse(test::read_file(job + "/job.json"))["deliverables"]["video"], true);
  EXPECT_FALSE(fs::exists(job + "/report"));
}

TEST(Farm, CorruptedFrameIsFoundByVerifyAndOnlyItIsRerendered) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  ASSERT_EQ(run_farm(job, "--workers 2").exit_code, 0);
  ASSERT_EQ(test::bulbfarm("verify " + quote(job)).exit_code, 0);

  // Flip bytes at the end of frame 2's EXR (pixel data), truncate frame 4's, delete frame 5's PNG.
  const std::string exr2 = job + "/frames/small.0002.exr";
  std::string bytes = test::read_file(exr2);
  for (size_t i = bytes.size() - 40; i < bytes.size() - 8; ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
  test::write_file(exr2, bytes);
  const std::string exr4 = job + "/frames/small.0004.exr";
  fs::resize_file(exr4, fs::file_size(exr4) / 2);
  fs::remove(job + "/frames/small.0005.png");

  const auto verify = test::bulbfarm("verify " + quote(job));
  EXPECT_EQ(verify.exit_code, 3) << verify.out << verify.err;
  EXPECT_NE(verify.out.find("small.0002.exr"), std::string::npos) << verify.out;
  EXPECT_NE(verify.out.find("small.0004.exr"), std::string::npos) << verify.out;
  EXPECT_NE(verify.out.find("small.0005.exr: PNG missing"), std::string::npos) << verify.out;
  EXPECT_EQ(verify.out.find("small.0003.exr"), std::string::npos) << verify.out;
  EXPECT_NE(verify.err.find("frame(s) 2, 4-5"), std::string::npos) << verify.err;

  const auto resume = test::bulbfarm("resume " + quote(job) + " --no-video");
  ASSERT_EQ(resume.exit_code, 0) << resume.err;
  const auto resumed = events(job, "job_resumed");
  ASSERT_EQ(resumed.size(), 1u);
  EXPECT_EQ(resumed[0]["to_render"], Json::array({2, 4, 5}));
  EXPECT_EQ(resumed[0]["redo"].size(), 3u);
  EXPECT_EQ(frames_done_in_last_run(job), std::vector<int>({2, 4, 5}));
  EXPECT_EQ(test::bulbfarm("verify " + quote(job)).exit_code, 0);
  EXPECT_EQ(hashes(job), clean_hashes());
  // Rendered again, but after a success, not a failure: the second attempt is the frame's first try.
  for (const char* record : {"/records/small.0002.json", "/records/small.0004.json"}) {
    const Json r = Json::parse(test::read_file(job + record));
    EXPECT_EQ(r["attempt"], 2) << record;
    EXPECT_EQ(r["attempts"], 1) << record;
  }
}

TEST(Farm, FrameThatAlwaysFailsIsReportedAfterItsAttemptsWhileTheRestCompletes) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  const auto r = run_farm(job, "--workers 2 --retries 2", "BULBFARM_FAULT=fail-frame=3");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("1 frame(s) failed after 3 attempt(s)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("frame 3: log " + job + "/logs/small.0003.attempt-3.log"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no video"), std::string::npos) << r.err;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    const std::string log =
        test::read_file(job + "/logs/small.0003.attempt-" + std::to_string(attempt) + ".log");
    EXPECT_NE(log.find("injected failure"), std::string::npos) << log;
  }
  EXPECT_FALSE(fs::exists(job + "/logs/small.0003.attempt-4.log"));
  for (int f : {0, 1, 2, 4, 5})
    EXPECT_TRUE(fs::exists(job + "/records/small.000" + std::to_string(f) + ".json"));
  EXPECT_FALSE(fs::exists(job + "/records/small.0003.json"));
  const auto failed = events(job, "frame_failed");
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0]["frame"], 3);
  EXPECT_EQ(failed[0]["attempts"], 3);

  const auto status = test::bulbfarm("status " + quote(job));
  EXPECT_EQ(status.exit_code, 0) << status.err;
  EXPECT_NE(status.out.find("5 done, 1 failed, 0 not done"), std::string::npos) << status.out;
  EXPECT_NE(status.out.find("frame 3 after 3 attempt(s)"), std::string::npos) << status.out;

  // Without the fault, resume retries only frame 3 (attempt numbers continue).
  const auto resume = test::bulbfarm("resume " + quote(job) + " --no-video");
  ASSERT_EQ(resume.exit_code, 0) << resume.err;
  EXPECT_EQ(frames_done_in_last_run(job), std::vector<int>({3}));
  EXPECT_EQ(Json::parse(test::read_file(job + "/records/small.0003.json"))["attempts"], 4);
  EXPECT_EQ(hashes(job), clean_hashes());
}

// The limits below (frame timeout, heartbeat, stall) are measured on the scheduler's clock, which a test can
// run ahead through $BULBFARM_FAULT_CLOCK. Each test sets its limit far above what a healthy frame takes on a
// loaded machine, waits until the faulted attempt's log says it is inside the fault, and only then runs the
// clock ahead a step every 50 ms until that attempt has failed. With one worker, no other frame is in flight
// while the clock jumps, and a step is far below every other limit, so only the fault can be what trips the
// limit. (With real 2-second limits, any healthy frame or heartbeat that took 2 s on two busy cores tripped
// them too.)

// Runs the farm on the small timeline with one worker, `options` and the fault `fault` on attempt 1 of
// `frame`; once that attempt's log shows `inside` (the fault's own log line), runs the clock ahead `step`
// seconds at a time until the attempt has failed. Returns why it failed, from the journal ("" if it never got
// there), once the farm has finished the job.
std::string run_into_fault(const test::TempDir& dir, const std::string& job, const std::string& options,
                           const std::string& fault, int frame, const std::string& inside, double step = 20) {
  const std::string clock = dir.file("clock");
  const pid_t farm =
      spawn_farm(job, "--workers 1 " + options,
                 "BULBFARM_FAULT=" + fault + " BULBFARM_FAULT_CLOCK=" + quote(clock), dir.path());
  const bool entered =
      wait_until([&] { return attempt_log(job, frame, 1).find(inside) != std::string::npos; });
  double ahead = 0;
  const bool failed = entered && wait_until([&] {
                        if (attempt_failed(job, frame, 1)) return true;
                        ahead += step;
                        // Whole by rename, so the farm never reads a half-written number.
                        test::write_file(clock + ".tmp", std::to_string(ahead));
                        fs::rename(clock + ".tmp", clock);
                        return false;
                      });
  if (!failed) ::kill(farm, SIGTERM);  // the fault would hold the farm for good
  const int exit_code = wait_exit(farm);
  EXPECT_TRUE(entered) << "attempt 1 of frame " << frame << " never showed '" << inside << "'\n"
                       << test::read_file(dir.file("err"));
  EXPECT_TRUE(failed) << "attempt 1 of frame " << frame << " still ran with the clock " << ahead
                      << " s ahead\n"
                      << test::read_file(dir.file("err"));
  EXPECT_EQ(exit_code, 0) << test::read_file(dir.file("err"));
  const auto failures = events(job, "attempt_failed");
  EXPECT_EQ(failures.size(), 1u) << "only the faulted attempt fails";
  for (const Json& e : failures)
    if (e["frame"] == frame && e["attempt"] == 1) return e["reason"].get<std::string>();
  return "";
}

TEST(Farm, FramePastItsTimeoutIsKilledAndRetried) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  const std::string reason =
      run_into_fault(dir, job, "--frame-timeout 100 --stall-timeout 0 --heartbeat-timeout 10000",
                     "slow-frame=1:attempt=1:seconds=600", 1, "BULBFARM_FAULT: sleeping");
  EXPECT_NE(reason.find("frame 1 passed its timeout of 100 s"), std::string::npos) << reason;
  EXPECT_EQ(Json::parse(test::read_file(job + "/records/small.0001.json"))["attempts"], 2);
  EXPECT_EQ(hashes(job), clean_hashes());
}

// Where heartbeats matter, the clock goes 25 s per second of real time, so that a worker whose heartbeat
// (once a second) flows never looks silent for a limit of 100 s. At 20 s a step, a worker in stall-frame,
// heartbeat going, was killed for silence as if it had hung.
constexpr double kHeartbeatSafeStep = 1.25;

TEST(Farm, WorkerWhoseHeartbeatStopsIsKilledAndTheFrameRetried) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  const std::string reason = run_into_fault(
      dir, job, "--heartbeat-timeout 100 --frame-timeout 10000 --stall-timeout 0", "hang-frame=4:attempt=1",
      4, "BULBFARM_FAULT: hanging without heartbeat", kHeartbeatSafeStep);
  EXPECT_NE(reason.find("no heartbeat for 100 s"), std::string::npos) << reason;
  EXPECT_EQ(events(job, "worker_replaced").size(), 1u);
  EXPECT_EQ(hashes(job), clean_hashes());
}

// A render that never returns while the worker's heartbeat thread keeps talking: only the stall limit can
// see it (the heartbeat limit is higher than anything the clock is run ahead by), and in slow steps, so that
// it trips for want of progress and could not for want of heartbeats. Before the stall timeout
// existed there was no frame timeout at all until a frame had finished, and the job waited forever.
TEST(Farm, RenderThatNeverReturnsIsTimedOutAndRetried) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  const std::string reason = run_into_fault(
      dir, job, "--stall-timeout 100 --frame-timeout 10000 --heartbeat-timeout 10000",
      "stall-frame=0:attempt=1", 0, "BULBFARM_FAULT: stalling with the heartbeat going", kHeartbeatSafeStep);
  EXPECT_NE(reason.find("frame 0 made no progress for 100 s"), std::string::npos) << reason;
  EXPECT_EQ(hashes(job), clean_hashes());
}

}  // namespace
}  // namespace bulbfarm
