// The farm's building blocks without processes: frame ranges, the line protocol, records, the journal,
// atomic publication, SHA-1, the fault switch, timeline change descriptions, golden-file parsing.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>

#include <filesystem>

#include "farm/files.h"
#include "farm/frame_range.h"
#include "farm/frame_task.h"
#include "farm/inspect.h"
#include "farm/interrupt.h"
#include "farm/job.h"
#include "farm/journal.h"
#include "farm/protocol.h"
#include "farm/record.h"
#include "farm/scheduler.h"
#include "farm/slurm.h"
#include "farm/video.h"
#include "tests/support/test_support.h"

namespace bulbfarm::farm {
namespace {

namespace fs = std::filesystem;

TEST(FrameSelection, ParsesRangesAndSteps) {
  EXPECT_EQ(FrameSelection::parse("7").frames(), std::vector<int>({7}));
  EXPECT_EQ(FrameSelection::parse("0-3").frames(), std::vector<int>({0, 1, 2, 3}));
  EXPECT_EQ(FrameSelection::parse("2-9x3").frames(), std::vector<int>({2, 5, 8}));
  EXPECT_EQ(FrameSelection::parse("2-9x3").to_string(), "2-9x3");
  EXPECT_EQ(FrameSelection::parse("4-4").to_string(), "4");
  EXPECT_EQ(FrameSelection::parse("0-299x10").count(), 30);
}

TEST(FrameSelection, RejectsMalformedRanges) {
  for (const char* bad : {"", "a", "5-2", "1-", "-3", "1-5x0", "1-5x", "1-5y2", "1 - 5", "1-5x2x3"}) {
    try {
      FrameSelection::parse(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput) << bad;
      EXPECT_NE(std::string(e.what()).find("bad frame range"), std::string::npos);
    }
  }
}

// "2147483640-2147483647" once looped forever: f += step passed INT_MAX. Frame numbers stop at 9999999.
TEST(FrameSelection, RefusesFrameNumbersPastTheLimit) {
  for (const char* big : {"2147483640-2147483647", "10000000", "0-10000000", "0-2147483647x1000000000"}) {
    try {
      FrameSelection::parse(big);
      ADD_FAILURE() << "accepted '" << big << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput) << big;
      EXPECT_NE(std::string(e.what()).find("9999999"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(FrameSelection::parse("9999990-9999999x5").frames(), std::vector<int>({9999990, 9999995}));
  EXPECT_EQ(FrameSelection::parse("9999999-9999999x9999999").frames(), std::vector<int>({9999999}));
}

TEST(FrameSelection, DescribesFrameListsCompactly) {
  EXPECT_EQ(describe_frames({0, 1, 2, 5, 7, 8, 9}), "0-2, 5, 7-9");
  EXPECT_EQ(describe_frames({}), "none");
}

TEST(Protocol, RoundTripsEveryMessage) {
  Message frame(Message::kFrame);
  frame.frame = 12;
  frame.attempt = 3;
  EXPECT_EQ(format_message(frame), "frame 12 attempt 3");
  const Message parsed = parse_message("frame 12 attempt 3");
  EXPECT_EQ(parsed.kind, Message::kFrame);
  EXPECT_EQ(parsed.frame, 12);
  EXPECT_EQ(parsed.attempt, 3);

  Message error(Message::kError);
  error.frame = 4;
  error.text = "cannot open\nfile";
  EXPECT_EQ(format_message(error), "error 4 cannot open file");
  const Message e = parse_message(format_message(error));
  EXPECT_EQ(e.kind, Message::kError);
  EXPECT_EQ(e.frame, 4);
  EXPECT_EQ(e.text, "cannot open file");

  EXPECT_EQ(parse_message("progress 5 0.900").fraction, 0.9);
  EXPECT_EQ(parse_message("ready 1234").pid, 1234);
  EXPECT_EQ(parse_message("heartbeat").kind, Message::kHeartbeat);
  EXPECT_EQ(parse_message("done 8").frame, 8);
  EXPECT_EQ(parse_message("fatal -1 disk full").kind, Message::kFatal);
}

// A message is cut to fit a pipe write; a cut through a UTF-8 character made the journal's JSON throw.
TEST(Protocol, LongTextIsCutAtACharacterBoundary) {
  Message error(Message::kError);
  error.frame = 1;
  const auto cut = [&](const std::string& text) {
    error.text = text;
    return parse_message(format_message(error)).text;
  };
  EXPECT_EQ(cut(std::string(399, 'a') + "\xc3\xa9tail"), std::string(399, 'a'));
  EXPECT_EQ(cut(std::string(398, 'a') + "\xe2\x82\xac"), std::string(398, 'a'));
  EXPECT_EQ(cut(std::string(397, 'a') + "\xf0\x9f\x8e\xa8"), std::string(397, 'a'));
  EXPECT_EQ(cut(std::string(398, 'a') + "\xc3\xa9z"), std::string(398, 'a') + "\xc3\xa9");
  EXPECT_EQ(cut(std::string(500, 'a')), std::string(400, 'a'));
}

TEST(Protocol, RejectsMalformedLines) {
  for (const char* bad : {"", "frame", "frame x attempt 1", "frame 1 try 2", "done", "done 1 2",
                          "progress 1 abc", "hello world", "ready"})
    EXPECT_EQ(parse_message(bad).kind, Message::kInvalid) << bad;
}

TEST(Protocol, LineBufferSplitsPartialReads) {
  LineBuffer b;
  std::string line;
  b.append("heart", 5);
  EXPECT_FALSE(b.next_line(line));
  b.append("beat\ndone 3\nprog", 16);
  ASSERT_TRUE(b.next_line(line));
  EXPECT_EQ(line, "heartbeat");
  ASSERT_TRUE(b.next_line(line));
  EXPECT_EQ(line, "done 3");
  EXPECT_FALSE(b.next_line(line));
}

TEST(Files, Sha1MatchesTheStandardVectors) {
  EXPECT_EQ(sha1_hex(""), "da39a3ee5e6b4b0d3255bfef95601890afd80709");
  EXPECT_EQ(sha1_hex("abc"), "a9993e364706816aba3e25717850c26c9cd0d89d");
  EXPECT_EQ(sha1_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "84983e441c3bd26ebaae4aa1f95129e5e54670f1");
  EXPECT_EQ(sha1_hex(std::string(1000000, 'a')), "34aa973cd4c4daa4f61eeb2bdbad27316534016f");
}

TEST(Files, PublishReplacesAtomicallyAndLeavesNoTemp) {
  test::TempDir dir;
  const std::string path = dir.file("a.json");
  publish_file(path, "one");
  publish_file(path, "two");
  EXPECT_EQ(read_file(path), "two");
  EXPECT_EQ(file_sha1(path), sha1_hex("two"));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) {
    ++entries;
    EXPECT_FALSE(is_temp_name(e.path().filename().string()));
  }
  EXPECT_EQ(entries, 1);
}

TEST(Files, SweepRemovesOnlyTemporaryFiles) {
  test::TempDir dir;
  test::write_file(dir.file(".frame.0001.exr.tmp-123"), "partial");
  test::write_file(dir.file("frame.0001.exr"), "final");
  test::write_file(dir.file(".hidden"), "not ours");
  EXPECT_EQ(sweep_temp_files(dir.path()), std::vector<std::string>({".frame.0001.exr.tmp-123"}));
  EXPECT_TRUE(file_exists(dir.file("frame.0001.exr")));
  EXPECT_TRUE(file_exists(dir.file(".hidden")));
}

TEST(Files, UnwritableDirectoryIsAnOutputError) {
  test::TempDir dir;
  test::write_file(dir.file("plain"), "x");
  EXPECT_THROW(ensure_directory(dir.file("plain") + "/job"), OutputError);
  EXPECT_THROW(publish_file(dir.file("missing") + "/x.json", "x"), OutputError);
  EXPECT_THROW(check_writable(dir.path(), ~uint64_t{0} / 2), OutputError);  // no disk is that large
  EXPECT_NO_THROW(check_writable(dir.path(), 1));
}

TEST(Journal, AppendsOneParsableLinePerEventAndSkipsATornLine) {
  test::TempDir dir;
  const Journal journal(dir.file("journal.jsonl"));
  journal.append(JournalEvent::kJobStarted, {{"to_render", {1, 2}}});
  journal.append(JournalEvent::kFrameDone, {{"frame", 1}});
  {
    std::FILE* f = std::fopen(journal.path().c_str(), "a");
    std::fputs("{\"event\": \"frame_do", f);  // a crash in the middle of a line
    std::fclose(f);
  }
  const auto events = read_journal(journal.path());
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0]["event"], "job_started");
  EXPECT_EQ(events[0]["to_render"], Json::array({1, 2}));
  EXPECT_EQ(events[1]["frame"], 1);
  EXPECT_TRUE(events[1].contains("time"));
}

// Log paths and worker messages are bytes, not necessarily UTF-8; nlohmann's dump() threw type_error.316 on
// them, out of the scheduler's loop and past the workers' shut-down.
TEST(Journal, NonUtf8TextIsWrittenWithReplacementCharacters) {
  test::TempDir dir;
  const Journal journal(dir.file("journal.jsonl"));
  EXPECT_NO_THROW(journal.append(JournalEvent::kAttemptFailed,
                                 {{"frame", 3}, {"log", "logs/caf\xe9.log"}, {"reason", "x\xc3"}}));
  const auto events = read_journal(journal.path());
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0]["log"], "logs/caf\xef\xbf\xbd.log");
  EXPECT_EQ(events[0]["reason"], "x\xef\xbf\xbd");
  EXPECT_EQ(events[0]["frame"], 3);
}

// The signal's byte stayed in the self-pipe: the next guard's poll() returned at once, forever.
TEST(Interrupt, AGuardAfterASignalStartsClean) {
  {
    InterruptGuard guard;
    ::raise(SIGTERM);
    EXPECT_TRUE(InterruptGuard::interrupted());
    pollfd p{InterruptGuard::wake_fd(), POLLIN, 0};
    EXPECT_EQ(::poll(&p, 1, 0), 1);
  }
  InterruptGuard again;
  EXPECT_FALSE(InterruptGuard::interrupted());
  pollfd p{InterruptGuard::wake_fd(), POLLIN, 0};
  EXPECT_EQ(::poll(&p, 1, 0), 0) << "the wake pipe still holds the old signal";
}

TEST(Record, RoundTripsThroughJson) {
  FrameRecord r;
  r.frame = 3;
  r.exr = "x.0003.exr";
  r.png = "x.0003.png";
  r.pixel_sha1 = std::string(40, 'a');
  r.png_sha1 = std::string(40, 'b');
  r.scene_hash = "c";
  r.build = "bulbfarm-0.1.0";
  r.render_seconds = 1.25;
  r.de_evaluations = 123456789012ull;
  r.peak_rss_kb = 4096;
  r.attempts = 2;
  const FrameRecord back = FrameRecord::from_json(Json::parse(r.to_json().dump()));
  EXPECT_EQ(back.to_json(), r.to_json());
  Json broken = r.to_json();
  broken.erase("pixel_sha1");
  EXPECT_THROW(FrameRecord::from_json(broken), Error);
}

TEST(Record, MissingOrGarbledRecordIsNotLoaded) {
  test::TempDir dir;
  std::string why;
  EXPECT_FALSE(load_record(dir.file("none.json"), &why));
  EXPECT_EQ(why, "no record");
  test::write_file(dir.file("bad.json"), "{\"frame\": 1,");
  EXPECT_FALSE(load_record(dir.file("bad.json"), &why));
  EXPECT_NE(why.find("unreadable"), std::string::npos);
}

TEST(Fault, SelectsFrameAndAttempt) {
  EXPECT_EQ(fault_for("fail-frame=3", 3, 1).kind, Fault::kFail);
  EXPECT_EQ(fault_for("fail-frame=3", 3, 5).kind, Fault::kFail);
  EXPECT_EQ(fault_for("fail-frame=3", 2, 1).kind, Fault::kNone);
  EXPECT_EQ(fault_for("crash-frame=2:attempt=1", 2, 1).kind, Fault::kCrash);
  EXPECT_EQ(fault_for("crash-frame=2:attempt=1", 2, 2).kind, Fault::kNone);
  const Fault slow = fault_for("fail-frame=9,slow-frame=4:seconds=2.5", 4, 1);
  EXPECT_EQ(slow.kind, Fault::kSlow);
  EXPECT_EQ(slow.seconds, 2.5);
  EXPECT_EQ(fault_for("hang-frame=0:attempt=2", 0, 2).kind, Fault::kHang);
  EXPECT_THROW(fault_for("explode-frame=1", 1, 1), Error);
  EXPECT_THROW(fault_for("fail-frame=1:when=now", 1, 1), Error);
}

TEST(TimelineChanges, NameTheChangedValuesAndTracks) {
  const Json before = Json::parse(R"({"output": {"width": 48, "frames": [0, 5]},
      "tracks": [{"path": "/camera/position", "keys": [{"frame": 0, "value": [0, 0, -3]}]}]})");
  Json after = before;
  after["output"]["width"] = 64;
  after["tracks"][0]["keys"][0]["value"] = Json::array({0, 0, -4});
  after["fog"] = {{"density", 0.1}};
  const auto lines = describe_timeline_changes(before, after);
  std::string all;
  for (const auto& l : lines) all += l + "\n";
  EXPECT_NE(all.find("/output/width: 48 -> 64"), std::string::npos) << all;
  EXPECT_NE(all.find("track /camera/position: /keys/0/value: [0,0,-3] -> [0,0,-4]"), std::string::npos)
      << all;
  EXPECT_EQ(lines.size(), 3u) << all;
  EXPECT_NE(all.find("/fog: added"), std::string::npos) << all;
  EXPECT_TRUE(describe_timeline_changes(before, before).empty());
}

// A bulbfarm 0.1 job directory holds records with the older, block-wise pixel hash: it is refused with
// what to do, not re-verified into a pile of "corrupt" frames.
TEST(JobFile, FormatVersionOneIsRefusedWithAWayOut) {
  const Json old_job = {{"format", "bulbfarm-job"},   {"format_version", 1},
                        {"timeline", Json::object()}, {"timeline_hash", "x"},
                        {"settings", Json::object()}, {"source", "t.json"}};
  const test::TempDir dir;
  test::write_file(dir.file("job.json"), old_job.dump());
  try {
    Job::open(dir.path());
    ADD_FAILURE() << "accepted a version 1 job";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    const std::string text = e.format();
    EXPECT_NE(text.find("bulbfarm 0.1"), std::string::npos) << text;
    EXPECT_NE(text.find("--job NEWDIR"), std::string::npos) << text;
  }
}

TEST(Golden, ParsesLinesAndRejectsBadOnesWithTheirLine) {
  const std::string sha = "0123456789abcdef0123456789abcdef01234567";
  const auto entries = parse_golden("# comment\nx.0000.exr " + sha + "\n\nx.0001.exr " + sha + "\n", "g.txt");
  EXPECT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries.at("x.0001.exr"), sha);
  try {
    parse_golden("x.0000.exr " + sha + "\nx.0001.exr nothex\n", "g.txt");
    ADD_FAILURE() << "accepted a bad line";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().file, "g.txt");
  }
}

TEST(Video, FfmpegArgumentsCarryTheColourTagsAndTheFrameCount) {
  const auto args = h264_arguments("f/x.%04d.png", 7, 30, 12, "out.mp4");
  const auto after = [&](const std::string& flag) {
    for (size_t i = 0; i + 1 < args.size(); ++i)
      if (args[i] == flag) return args[i + 1];
    return std::string("(absent)");
  };
  EXPECT_EQ(after("-start_number"), "7");
  EXPECT_EQ(after("-framerate"), "30");
  EXPECT_EQ(after("-frames:v"), "12");
  EXPECT_EQ(after("-c:v"), "libx264");
  EXPECT_EQ(after("-pix_fmt"), "yuv420p");
  EXPECT_EQ(after("-colorspace"), "bt709");
  EXPECT_EQ(after("-color_primaries"), "bt709");
  EXPECT_EQ(after("-color_trc"), "iec61966-2-1");
  EXPECT_NE(after("-vf").find("out_color_matrix=bt709"), std::string::npos);
  EXPECT_NE(after("-vf").find("pad=ceil(iw/2)*2:ceil(ih/2)*2"), std::string::npos);
  const auto prores = prores_arguments("p", 0, 24, 3, "m.mov");
  EXPECT_NE(std::find(prores.begin(), prores.end(), "prores_ks"), prores.end());
  EXPECT_NE(std::find(prores.begin(), prores.end(),
                      "prores_metadata=color_primaries=bt709:color_trc=bt709:colorspace=bt709"),
            prores.end());
}

TEST(Scheduler, DescribesWaitStatuses) {
  EXPECT_EQ(describe_wait_status(9), "was killed by signal 9 (SIGKILL)");
  EXPECT_EQ(describe_wait_status(3 << 8), "exited with status 3");
}

TEST(SlurmChunks, FramesAreDealtOutInTurnAndTheArrayFitsTheCluster) {
  const std::vector<int> frames = {0, 1, 2, 3, 4, 5, 6};
  EXPECT_EQ(make_chunks(frames, 0, 3, 1001), (std::vector<std::vector<int>>{{0, 3, 6}, {1, 4}, {2, 5}}));
  EXPECT_EQ(make_chunks(frames, 2, 1, 1001).size(), 4u);  // ceil(7 / 2) tasks
  EXPECT_EQ(make_chunks(frames, 1, 1, 3).size(), 3u) << "never more tasks than MaxArraySize";
  EXPECT_EQ(make_chunks(frames, 0, 100, 1001).size(), 7u) << "no empty tasks";
  EXPECT_TRUE(make_chunks({}, 0, 4, 1001).empty());
  size_t total = 0;
  for (const auto& c : make_chunks(frames, 1, 1, 3)) total += c.size();
  EXPECT_EQ(total, frames.size());
}

}  // namespace
}  // namespace bulbfarm::farm
