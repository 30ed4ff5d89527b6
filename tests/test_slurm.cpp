// The Slurm backend against a real single-node cluster (scripts/slurm-cluster.sh: munge, slurmctld and
// slurmd of Slurm 22.05 on 127.0.0.1, private to this test process): the same pixel hashes as the local
// farm, a worker killed mid-frame retried inside its task, a job cancelled half way and resumed, the
// finishing job's video, status from squeue, and the bad inputs.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "base/json_doc.h"
#include "farm/journal.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;
using test::quote;

const std::string kSource = BULBFARM_SOURCE_DIR;
const std::string kTimeline = std::string(BULBFARM_TEST_DATA) + "/farm/small.json";  // frames 0-5, 48x32

// Why the cluster did not start ("" when it did). A failure in a gtest Environment's SetUp marks the tests
// skipped, which ctest counts as passed: each test asserts on this instead, so a cluster that cannot start
// fails every test here.
std::string& cluster_error() {
  static std::string error = "the cluster was not started";
  return error;
}

// One private cluster per test process, torn down at its end (the script leaves no daemon behind), and
// owned by it: a test process killed by ctest's timeout, which runs no TearDown, still leaves none.
class SlurmCluster : public ::testing::Environment {
 public:
  void SetUp() override {
    char dir[] = "/tmp/bf-slurm-XXXXXX";
    if (!::mkdtemp(dir)) return;
    dir_ = dir;
    const auto r = test::run(quote(kSource + "/scripts/slurm-cluster.sh") + " start " + quote(dir_) +
                             " --owner " + std::to_string(::getpid()));
    if (r.exit_code != 0) {
      cluster_error() = "scripts/slurm-cluster.sh start failed:\n" + r.err;
      return;
    }
    cluster_error().clear();
    ::setenv("SLURM_CONF", (dir_ + "/slurm.conf").c_str(), 1);
  }
  void TearDown() override {
    if (dir_.empty()) return;
    const auto r = test::run(quote(kSource + "/scripts/slurm-cluster.sh") + " stop " + quote(dir_));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

 private:
  std::string dir_;
};
const auto* const kCluster = ::testing::AddGlobalTestEnvironment(new SlurmCluster);

class Slurm : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(cluster_error(), "") << "no Slurm cluster to test against"; }
};

std::string hashes(const std::string& job) {
  const auto r = test::bulbfarm("hashes " + quote(job));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

const std::string& local_hashes() {
  static const std::string text = [] {
    test::TempDir dir;
    const auto r =
        test::bulbfarm("run " + quote(kTimeline) + " --job " + quote(dir.file("job")) + " --no-video");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return hashes(dir.file("job"));
  }();
  return text;
}

std::vector<Json> events(const std::string& job, const std::string& name) {
  std::vector<Json> out;
  for (const Json& e : farm::read_job_journals(job))
    if (e.value("event", "") == name) out.push_back(e);
  return out;
}

int records(const std::string& job) {
  int n = 0;
  std::error_code ec;
  for (fs::directory_iterator it(job + "/records", ec), end; !ec && it != end; it.increment(ec)) ++n;
  return n;
}

// What squeue lists of the small timeline's jobs once it lists nothing, or after `seconds`: a cancelled
// task leaves the queue only once slurmd has stopped it, which takes longer on a busy machine than the
// fixed 2-3 s these tests once waited.
std::string queue_once_drained(int seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  std::string queue;
  while (!(queue = test::run("squeue -h -n bulbfarm:small").out).empty() &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return queue;
}

TEST_F(Slurm, ARunGivesTheLocalHashesAndTheVideo) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  const auto r =
      test::bulbfarm("run " + quote(kTimeline) + " --job " + quote(job) + " --backend slurm --chunk 2");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(hashes(job), local_hashes());
  // Three array tasks of two frames, each with its own journal; the finishing job made the video.
  ASSERT_EQ(events(job, "slurm_submitted").size(), 1u);
  EXPECT_EQ(events(job, "slurm_submitted")[0]["tasks"], 3);
  EXPECT_EQ(events(job, "task_finished").size(), 3u);
  const auto probe = test::run(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of default=nokey=1:noprint_wrappers=1 " +
      quote(job + "/video/small.mp4"));
  EXPECT_EQ(probe.out, "6\n") << probe.err;
  EXPECT_NE(r.out.find("video"), std::string::npos) << r.out;
}

TEST_F(Slurm, AWorkerKilledMidFrameIsRetriedInsideItsTask) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  // The first attempt of frame 2 SIGKILLs its worker after the EXR is written, before the record.
  const auto r = test::run("BULBFARM_FAULT=crash-frame=2:attempt=1 " + quote(BULBFARM_EXE) + " run " +
                           quote(kTimeline) + " --job " + quote(job) + " --backend slurm --no-video");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(hashes(job), local_hashes());
  EXPECT_TRUE(fs::exists(job + "/logs/small.0002.attempt-2.log")) << "a second attempt rendered frame 2";
}

TEST_F(Slurm, ACancelledJobResumesRenderingOnlyWhatIsMissing) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  // One frame per task, one task at a time, frame 3 slow: cancel while it renders.
  const auto submitted = test::run("BULBFARM_FAULT=slow-frame=3:seconds=60 " + quote(BULBFARM_EXE) +
                                   " submit " + quote(kTimeline) + " --job " + quote(job) +
                                   " --backend slurm --chunk 1 --max-running 1 --no-video");
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err;
  EXPECT_NE(submitted.out.find("array job"), std::string::npos) << submitted.out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(90);
  while (records(job) < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(records(job), 3);
  // Frame 3's task is running once its attempt is inside the fault (not after a guessed 2 s).
  const std::string log3 = job + "/logs/small.0003.attempt-1.log.part";
  while (!(fs::exists(log3) && test::read_file(log3).find("BULBFARM_FAULT: sleeping") != std::string::npos) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto status = test::bulbfarm("status " + quote(job));
  EXPECT_NE(status.out.find("slurm:    frame 3 running on"), std::string::npos) << status.out;
  const auto cancelled = test::bulbfarm("cancel " + quote(job));
  ASSERT_EQ(cancelled.exit_code, 0) << cancelled.err;
  EXPECT_NE(cancelled.out.find("cancelled"), std::string::npos);
  // Frame 3 sleeps 60 s in its task: a task still queued or running 30 s on was not cancelled.
  EXPECT_EQ(queue_once_drained(30), "") << "no task of the job is left queued or running";
  EXPECT_EQ(records(job), 3) << "nothing is rendered after the cancel";

  const auto resumed = test::bulbfarm("resume " + quote(job) + " --backend slurm --no-video");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_EQ(hashes(job), local_hashes());
  const auto subs = events(job, "slurm_submitted");
  ASSERT_EQ(subs.size(), 2u);
  EXPECT_EQ(subs[1]["to_render"], Json::parse("[3, 4, 5]")) << "only the missing frames";
  EXPECT_EQ(subs[1]["already_done"], 3);
}

// Slurm counts time limits in minutes and checks them every 30 s or so: this test takes one to two minutes.
TEST_F(Slurm, ATaskStoppedAtItsTimeLimitReportsItsFramesTimedOutWithTheLog) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  const auto r = test::run("BULBFARM_FAULT=slow-frame=1:seconds=600 " + quote(BULBFARM_EXE) + " run " +
                           quote(kTimeline) + " --job " + quote(job) +
                           " --backend slurm --chunk 6 --time-limit 1 --no-video");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("frame 1: timed out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/logs/slurm-submission-"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(job + "/records/small.0000.json")) << "the frame before is kept";
  EXPECT_FALSE(fs::exists(job + "/records/small.0001.json"));
  // The next run renders only the missing frames.
  const auto resumed = test::bulbfarm("resume " + quote(job) + " --backend slurm --no-video");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(hashes(job), local_hashes());
}

TEST_F(Slurm, CtrlCCancelsTheSlurmJobsAndExits130) {
  test::TempDir dir;
  const std::string job = dir.file("job");
  const std::string script = "BULBFARM_FAULT=slow-frame=4:seconds=120 " + quote(BULBFARM_EXE) + " run " +
                             quote(kTimeline) + " --job " + quote(job) +
                             " --backend slurm --chunk 1 --max-running 1 --no-video >/dev/null 2>" +
                             quote(dir.file("err")) + " & pid=$!; " + "for i in $(seq 600); do [ -e " +
                             quote(job + "/records/small.0003.json") + " ] && break; sleep 0.2; done; " +
                             "sleep 1; " + "kill -INT $pid; wait $pid; echo $?";
  const auto r = test::run("bash -c " + quote(script));
  EXPECT_EQ(r.out, "130\n") << r.err << test::read_file(dir.file("err"));
  // Frame 4 sleeps 120 s in its task: a task still queued or running 30 s on was not cancelled.
  EXPECT_EQ(queue_once_drained(30), "") << "no task of the job is left queued or running\n"
                                        << test::read_file(dir.file("err"));
  EXPECT_EQ(records(job), 4) << "frames 0-3 kept, nothing after";
}

TEST_F(Slurm, AJobDirectoryOnTmpfsGetsAWarning) {
  ASSERT_EQ(test::run("stat -f -c %T /dev/shm").out, "tmpfs\n")
      << "the test needs /dev/shm on tmpfs, as Debian has it";
  char dir[] = "/dev/shm/bf-slurm-job-XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  const std::string job = std::string(dir) + "/job";
  const auto r =
      test::bulbfarm("submit " + quote(kTimeline) + " --job " + quote(job) + " --backend slurm --no-video");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("is on tmpfs"), std::string::npos) << r.err;
  test::bulbfarm("cancel " + quote(job));
  std::error_code ec;
  fs::remove_all(dir, ec);
}

// What the fixture relies on: a second private cluster, owned by a process that is then killed, stops
// itself: none of its daemons outlives the owner by more than the watcher's poll and stop's timeouts.
TEST_F(Slurm, AClusterWhoseOwnerIsKilledStopsItself) {
  char made[] = "/tmp/bf-slurm-XXXXXX";  // in /tmp itself, as the fixture's: munged must reach its socket
  ASSERT_NE(::mkdtemp(made), nullptr);
  const std::string dir = made;
  const auto owner = test::run("sleep 600 >/dev/null 2>&1 & echo $!");
  ASSERT_EQ(owner.exit_code, 0);
  const int pid = std::stoi(owner.out);
  const std::string script = quote(kSource + "/scripts/slurm-cluster.sh");
  const auto start = test::run(script + " start " + quote(dir) + " --owner " + std::to_string(pid));
  ASSERT_EQ(start.exit_code, 0) << start.err;
  EXPECT_NE(start.err.find("stops itself when process " + std::to_string(pid) + " ends"), std::string::npos)
      << start.err;
  ASSERT_EQ(test::run(script + " status " + quote(dir)).exit_code, 0) << "the owned cluster did not start";

  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  std::string status;
  for (int i = 0; i < 60; ++i) {  // up to 30 s: 1 s of polling, then stop's SIGTERM and SIGKILL rounds
    status = test::run(script + " status " + quote(dir)).out;
    if (status.find("processes: none") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  EXPECT_NE(status.find("processes: none"), std::string::npos) << status;
  test::run(script + " stop " + quote(dir));  // in case it did not: leave nothing behind either way
  std::error_code ec;
  fs::remove_all(dir, ec);
}

TEST_F(Slurm, BadInputsExitWithTheirCodesAndMessages) {
  test::TempDir dir;
  const std::string job = " --job " + quote(dir.file("job"));
  auto expect = [&](const std::string& command, int code, const std::string& says) {
    const auto r = test::run(command);
    EXPECT_EQ(r.exit_code, code) << command << "\n" << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << command << "\n" << r.err;
  };
  const std::string run = quote(BULBFARM_EXE) + " run " + quote(kTimeline) + job;
  expect(run + " --backend slurm --workers 2", 2, "--workers is for --backend local only");
  expect(run + " --partition debug", 2, "--partition is for --backend slurm only");
  expect(run + " --backend slurm --chunk 0", 2, "--chunk");
  expect(run + " --backend slurm --partition nosuch", 2, "nosuch");
  expect(quote(BULBFARM_EXE) + " submit " + quote(kTimeline) + job, 2, "--backend slurm");
  // No Slurm on PATH: exit 1, naming the package.
  expect("PATH=/usr/local/nonexistent " + run + " --backend slurm", 1, "slurm-client");
  // A controller that does not answer.
  const std::string conf = dir.file("dead.conf");
  test::write_file(conf, test::read_file(std::getenv("SLURM_CONF")));
  test::run("sed -i 's/^SlurmctldPort=.*/SlurmctldPort=9/' " + quote(conf));
  expect("SLURM_CONF=" + quote(conf) + " " + run + " --backend slurm", 1, "does not answer");
  EXPECT_FALSE(fs::exists(dir.file("job") + "/slurm")) << "nothing was submitted";
}

}  // namespace
}  // namespace bulbfarm
