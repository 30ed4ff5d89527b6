// The job directory as untrusted input, through the real binary: a hand-edited job.json, a truncated or
// foreign record, a record whose EXR is gone, journals with torn or garbled lines, golden files with odd
// lines. Each ends in a message that names the file (and the line, where there is one) and the documented
// exit code of `status`, `verify` and `resume`; a record that does not match its frame never counts as done.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>

#include "base/json_doc.h"
#include "farm/journal.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;
using test::quote;

const std::string kTimeline = std::string(BULBFARM_TEST_DATA) + "/farm/small.json";

// A finished two-frame job, rendered once per test process; each test works on its own copy.
const std::string& reference_job() {
  static test::TempDir dir;
  static const std::string job = [] {
    const std::string path = dir.file("job");
    const auto r = test::bulbfarm("run " + quote(kTimeline) + " --job " + quote(path) +
                                  " --frames 0-1 --workers 1 --no-video");
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    return path;
  }();
  return job;
}

std::string copy_of_reference(const test::TempDir& dir) {
  const std::string job = dir.file("job");
  fs::copy(reference_job(), job, fs::copy_options::recursive);
  return job;
}

std::string record_path(const std::string& job, int frame) {
  return job + "/records/small.000" + std::to_string(frame) + ".json";
}
std::string exr_path(const std::string& job, int frame) {
  return job + "/frames/small.000" + std::to_string(frame) + ".exr";
}

Json read_json(const std::string& path) { return Json::parse(test::read_file(path)); }
void write_json(const std::string& path, const Json& j) { test::write_file(path, j.dump(2) + "\n"); }

std::string golden_of(const std::string& job) {
  const auto r = test::bulbfarm("hashes " + quote(job));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

// `status`, `verify` and `resume` all refuse the directory with exit 2, naming job.json and `what`.
void expect_refused_by_every_command(const std::string& job, const std::string& what) {
  for (const std::string command : {"status", "verify", "resume"}) {
    SCOPED_TRACE(command);
    const auto r = test::bulbfarm(command + " " + quote(job) + (command == "resume" ? " --no-video" : ""));
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(job + "/job.json"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("hint:"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << "a raw parser exception: " << r.err;
  }
}

// A copy of the reference job whose job.json `edit` changed is refused by every command.
void expect_edited_job_refused(const std::function<void(Json&)>& edit, const std::string& what) {
  test::TempDir dir;
  const std::string job = copy_of_reference(dir);
  Json j = read_json(job + "/job.json");
  edit(j);
  write_json(job + "/job.json", j);
  expect_refused_by_every_command(job, what);
}

TEST(JobDirJobFile, WrongTypesAreRefusedNamingTheFieldAndTheFile) {
  for (const std::string key : {"timeline_hash", "source", "settings", "format"}) {
    SCOPED_TRACE(key);
    expect_edited_job_refused([&](Json& j) { j[key] = 42; }, "\"" + key + "\"");
  }
}

TEST(JobDirJobFile, AWrongTypeInsideTheSettingsIsRefused) {
  for (const std::string key : {"frames", "display", "view"}) {
    SCOPED_TRACE(key);
    expect_edited_job_refused([&](Json& j) { j["settings"][key] = Json::array({0, 1}); }, "settings." + key);
  }
}

TEST(JobDirJobFile, WrongDeliverablesAreRefusedAndMissingOnesAreTheDefaults) {
  expect_edited_job_refused([](Json& j) { j["deliverables"] = "video"; },
                            "\"deliverables\" must be an object");
  for (const std::string key : {"video", "prores", "report"}) {
    SCOPED_TRACE(key);
    expect_edited_job_refused([&](Json& j) { j["deliverables"][key] = 1; },
                              "\"deliverables." + key + "\" must be true or false");
  }
  // A job from before the field: what a run makes by default, and status reads it as it is.
  test::TempDir dir;
  const std::string job = copy_of_reference(dir);
  Json j = read_json(job + "/job.json");
  j.erase("deliverables");
  write_json(job + "/job.json", j);
  EXPECT_EQ(test::bulbfarm("status " + quote(job)).exit_code, 0);
}

TEST(JobDirJobFile, MissingFieldsAreRefusedNamingThem) {
  for (const std::string key : {"timeline", "timeline_hash", "settings", "source"}) {
    SCOPED_TRACE(key);
    expect_edited_job_refused([&](Json& j) { j.erase(key); }, "missing \"" + key + "\"");
  }
}

TEST(JobDirJobFile, AnUnknownFormatVersionIsRefused) {
  expect_edited_job_refused([](Json& j) { j["format_version"] = 99; }, "format_version 99");
  expect_edited_job_refused([](Json& j) { j["format_version"] = "2"; }, "format_version \"2\"");
}

TEST(JobDirJobFile, AnotherTimelinesHashIsRefused) {
  // The frozen timeline edited, its recorded hash left alone.
  expect_edited_job_refused([](Json& j) { j["timeline"]["output"]["width"] = 64; }, "is not the recorded");
}

TEST(JobDirJobFile, TruncatedJobFileIsRefused) {
  test::TempDir dir;
  const std::string job = copy_of_reference(dir);
  const std::string text = test::read_file(job + "/job.json");
  test::write_file(job + "/job.json", text.substr(0, text.size() / 2));
  expect_refused_by_every_command(job, "is not valid JSON");
}

// A selection outside the frozen timeline's output.frames would render frames the timeline never had.
TEST(JobDirJobFile, FramesOutsideTheTimelineAreRefused) {
  expect_edited_job_refused([](Json& j) { j["settings"]["frames"] = "0-50"; }, "settings.frames");
  expect_edited_job_refused([](Json& j) { j["settings"]["frames"] = "5-0"; }, "settings.frames");
}

// A damaged record: `status` reports frame 1 as not done with the record's path and what is wrong (exit
// 0: status reports, it does not judge), `verify` exits 3 naming it, `resume` renders frame 1 again.
void expect_frame_one_not_done(const std::string& job, const std::string& named, const std::string& what) {
  const auto status = test::bulbfarm("status " + quote(job));
  EXPECT_EQ(status.exit_code, 0) << status.err;
  EXPECT_NE(status.out.find("1 done, 0 failed, 1 not done"), std::string::npos) << status.out;
  EXPECT_NE(status.out.find(named), std::string::npos) << status.out;
  EXPECT_NE(status.out.find(what), std::string::npos) << status.out;

  const auto verify = test::bulbfarm("verify " + quote(job));
  EXPECT_EQ(verify.exit_code, 3) << verify.out << verify.err;
  EXPECT_NE(verify.out.find(named), std::string::npos) << verify.out;
  EXPECT_NE(verify.out.find(what), std::string::npos) << verify.out;
  EXPECT_NE(verify.err.find("frame(s) 1"), std::string::npos) << verify.err;

  const std::string golden_before = golden_of(reference_job());
  const auto resume = test::bulbfarm("resume " + quote(job) + " --no-video");
  EXPECT_EQ(resume.exit_code, 0) << resume.out << resume.err;
  EXPECT_NE(resume.out.find("1 done, 1 to render"), std::string::npos) << resume.out;
  EXPECT_NE(resume.out.find("frame 1 is redone"), std::string::npos) << resume.out;
  EXPECT_NE(resume.out.find(named), std::string::npos) << resume.out;
  EXPECT_EQ(test::bulbfarm("verify " + quote(job)).exit_code, 0);
  EXPECT_EQ(golden_of(job), golden_before);
}

TEST(JobDirRecord, ATruncatedRecordIsNotDone) {
  test::TempDir dir;
  const std::string job = copy_of_reference(dir);
  const std::string text = test::read_file(record_path(job, 1));
  test::write_file(record_path(job, 1), text.substr(0, text.size() / 2));
  expect_frame_one_not_done(job, record_path(job, 1), "not valid JSON");
}

// Before: status counted any parseable record as done, so a record copied from frame 0 made frame 1 "done".
TEST(JobDirRecord, ARecordWithAnotherFramesNumberIsNotDone) {
  test::TempDir dir;
  const std::string job = copy_of_reference(dir);
  fs::copy_file(record_path(job, 0), record_path(job, 1), fs::copy_options::overwrite_existing);
  expect_frame_one_not_done(job, record_path(job, 1), "names frame 0");
}

// Frame 1's record with `key` set to `value`.
void expect_edited_record_not_done(const std::string& key, const Json& value, const std::string& what) {
  test::TempDir dir;
  const std::string job = copy_of_reference(dir);
  Json r = read_json(record_path(job, 1));
  r[key] = value;
  write_json(record_path(job, 1), r);
  expect_frame_one_not_done(job, record_path(job, 1), what);
}

// Before: status counted the frame done because its record said so, whatever the pixels hash to.
TEST(JobDirRecord, ARecordWithAWrongPixelHashIsNotDone) {
  expect_edited_record_not_done("pixel_sha1", std::string(40, 'A'), "differs from the record's");
}

TEST(JobDirRecord, AFieldOfTheWrongTypeIsNotDone) {
  expect_edited_record_not_done("frame", "1", "\"frame\"");
}

// A number that does not fit an int was converted with a float-to-int cast (undefined behaviour).
TEST(JobDirRecord, AFrameNumberOutOfRangeIsNotDone) {
  expect_edited_record_not_done("frame", 1e300, "\"frame\"");
  expect_edited_record_not_done("attempts", 4294967296.0 * 4294967296.0, "\"attempts\"");
}

TEST(JobDirRecord, ARecordWhoseExrIsMissingIsNotDone) {
  test::TempDir dir;
  const std::string job = copy_of_reference(dir);
  fs::remove(exr_path(job, 1));
  expect_frame_one_not_done(job, exr_path(job, 1), "missing");
}

std::string journal_line(const std::string& time, const std::string& event, int frame) {
  return Json{{"time", time}, {"event", event}, {"frame", frame}}.dump() + "\n";
}

// Frame 1 failed for good (its files gone, a frame_failed event), as the farm leaves it.
std::string job_with_frame_one_failed(const test::TempDir& dir) {
  const std::string job = copy_of_reference(dir);
  fs::remove(record_path(job, 1));
  fs::remove(exr_path(job, 1));
  return job;
}

// A crash while appending leaves a torn last line; nothing before it is lost, and no warning is due.
TEST(JobDirJournal, ATornLastLineIsToleratedAndTheRestIsRead) {
  test::TempDir dir;
  const std::string job = job_with_frame_one_failed(dir);
  const std::string journal = job + "/journal.jsonl";
  test::write_file(journal, test::read_file(journal) +
                                journal_line("2999-01-01T00:00:00.000Z", "frame_failed", 1) +
                                R"({"time": "2999-01-01T00:00:01.000Z", "event": "frame_do)");
  const auto status = test::bulbfarm("status " + quote(job));
  EXPECT_EQ(status.exit_code, 0) << status.err;
  EXPECT_NE(status.out.find("1 done, 1 failed, 0 not done"), std::string::npos) << status.out;
  EXPECT_EQ(status.err.find("warning"), std::string::npos) << status.err;
}

// Before: the next append went onto the end of the torn line, and the pair parsed as neither, so the
// resume's own job_resumed event was lost.
TEST(JobDirJournal, TheFirstEventAfterATornLineIsKept) {
  test::TempDir dir;
  const std::string job = job_with_frame_one_failed(dir);
  const std::string journal = job + "/journal.jsonl";
  test::write_file(journal, test::read_file(journal) + R"({"time": "2999-01-01T00:00:01.000Z", "ev)");
  const auto resume = test::bulbfarm("resume " + quote(job) + " --no-video");
  ASSERT_EQ(resume.exit_code, 0) << resume.out << resume.err;
  int resumed = 0;
  for (const Json& e : farm::read_journal(journal)) resumed += e.value("event", "") == "job_resumed";
  EXPECT_EQ(resumed, 1);
  // The torn line, now in the middle, is still what a crash leaves: status does not warn about it.
  const auto status = test::bulbfarm("status " + quote(job));
  EXPECT_EQ(status.exit_code, 0) << status.err;
  EXPECT_EQ(status.err.find("warning"), std::string::npos) << status.err;
}

// Decision: a garbled line in the middle is skipped with a warning naming path:line, and the lines after
// it are read. The journal is the job's history, not its truth (the files decide what is done), so it
// must not stop status; but a line no bulbfarm wrote means a damaged disk or a foreign writer, worth saying.
TEST(JobDirJournal, GarbageInTheMiddleIsSkippedWithAWarningNamingTheLine) {
  for (const std::string& garbage :
       {std::string("this is not json"), std::string("[1, 2, 3]"), std::string("42"),
        std::string(R"({"time": "2999-01-01T00:00:00.500Z", "event": "frame_failed", "frame": "one"})"),
        std::string(R"({"time": 7, "event": "frame_failed", "frame": 1})"),
        std::string(R"({"time": "2999-01-01T00:00:00.500Z", "event": ["frame_failed"], "frame": 1})"),
        std::string(R"({"time": "2999-01-01T00:00:00.500Z", "event": "frame_failed", "frame": 1e300})"),
        // The parser throws out_of_range, not parse_error, for a number no double holds (found by the
        // fuzzer).
        std::string(R"({"time": "2999-01-01T00:00:00.500Z", "event": "frame_failed", "frame": 1e343})")}) {
    SCOPED_TRACE(garbage);
    test::TempDir dir;
    const std::string job = job_with_frame_one_failed(dir);
    const std::string journal = job + "/journal.jsonl";
    const std::string before = test::read_file(journal);
    const int line = 1 + static_cast<int>(std::count(before.begin(), before.end(), '\n'));
    test::write_file(journal,
                     before + garbage + "\n" + journal_line("2999-01-01T00:00:01.000Z", "frame_failed", 1));
    const auto status = test::bulbfarm("status " + quote(job));
    EXPECT_EQ(status.exit_code, 0) << status.err;
    EXPECT_NE(status.out.find("1 done, 1 failed, 0 not done"), std::string::npos) << status.out;
    EXPECT_NE(status.err.find("warning: " + journal + ":" + std::to_string(line) + ":"), std::string::npos)
        << status.err;
    // verify and resume decide by the files alone and do not read the journal.
    EXPECT_EQ(test::bulbfarm("verify " + quote(job)).exit_code, 3);
    EXPECT_EQ(test::bulbfarm("resume " + quote(job) + " --no-video").exit_code, 0);
  }
}

TEST(JobDirJournal, GarbageInASlurmTaskJournalIsNamedToo) {
  test::TempDir dir;
  const std::string job = copy_of_reference(dir);
  fs::create_directories(job + "/slurm");
  const std::string task = job + "/slurm/journal-7_0.jsonl";
  test::write_file(task, journal_line("2999-01-01T00:00:00.000Z", "task_started", 0) + "\x01\x02 binary\n" +
                             journal_line("2999-01-01T00:00:01.000Z", "task_finished", 0));
  const auto status = test::bulbfarm("status " + quote(job));
  EXPECT_EQ(status.exit_code, 0) << status.err;
  EXPECT_NE(status.out.find("2 done, 0 failed, 0 not done"), std::string::npos) << status.out;
  EXPECT_NE(status.err.find("warning: " + task + ":2:"), std::string::npos) << status.err;
}

// A submission file that is not what `submit` writes (hand-edited, from another version) is skipped like
// one that does not parse. Before: status threw nlohmann's type_error on it and exited 1 (where squeue is on
// PATH, as on the project's machine: only then does status read the submissions).
TEST(JobDirSlurm, AMalformedSubmissionFileIsSkippedByStatus) {
  for (const std::string submission : {R"({"array_id": 5, "token": "submission-1", "chunks": [[0, 1]]})",
                                       R"({"array_id": "", "token": 7, "chunks": [[0, 1]]})", "[1, 2]"}) {
    SCOPED_TRACE(submission);
    test::TempDir dir;
    const std::string job = copy_of_reference(dir);
    fs::create_directories(job + "/slurm");
    test::write_file(job + "/slurm/submission-1.json", submission);
    const auto status = test::bulbfarm("status " + quote(job));
    EXPECT_EQ(status.exit_code, 0) << status.err;
    EXPECT_NE(status.out.find("2 done, 0 failed, 0 not done"), std::string::npos) << status.out;
  }
}

// `verify --golden FILE` on a copy of the reference job, FILE holding `text`.
test::CommandResult verify_with_golden(const test::TempDir& dir, const std::string& text) {
  const std::string job = copy_of_reference(dir);
  test::write_file(dir.file("golden.txt"), text);
  return test::bulbfarm("verify " + quote(job) + " --golden " + quote(dir.file("golden.txt")));
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Decision: blank and whitespace-only lines, '#' comment lines, CRLF line ends, tabs and either case of
// hex are accepted: they are what an editor, a diff tool or another platform leaves in a hand-kept file,
// and none of them makes an entry ambiguous.
TEST(JobDirGolden, BlankLinesCommentsCrlfAndCaseAreAccepted) {
  test::TempDir dir;
  std::string golden = golden_of(reference_job());
  const size_t second = golden.find('\n') + 1;
  const std::string first_line = golden.substr(0, second - 1), second_line = golden.substr(second);
  const std::string text = "# pinned by hand\r\n\r\n   \t\r\n" + lower(first_line) + "\r\n\t" +
                           second_line.substr(0, second_line.size() - 1) + " \r\n\n";
  const auto r = verify_with_golden(dir, text);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("verified: all 2 frames"), std::string::npos) << r.out;
}

void expect_bad_golden_line(const std::string& text, int line, const std::string& what) {
  test::TempDir dir;
  const auto r = verify_with_golden(dir, text);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(dir.file("golden.txt") + ":" + std::to_string(line) + ":"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

TEST(JobDirGolden, WrongHashLengthsNameTheLine) {
  const std::string golden = golden_of(reference_job());
  const size_t cut = golden.find('\n');
  expect_bad_golden_line(golden.substr(0, cut - 1) + "\n" + golden.substr(cut + 1), 1, "bad golden line");
  expect_bad_golden_line(golden.substr(0, cut) + "0\n" + golden.substr(cut + 1), 1, "bad golden line");
  expect_bad_golden_line(golden + "small.0002.exr\n", 3, "bad golden line");
  expect_bad_golden_line(golden + "small.0002.exr " + std::string(40, 'g') + "\n", 3, "bad golden line");
  expect_bad_golden_line(golden + "small.0002.exr " + std::string(40, 'a') + " extra\n", 3,
                         "bad golden line");
}

// Decision: a frame named twice is an error even with the same hash. Before: the last line silently won,
// so a merged file could pass or fail on whichever copy came later.
TEST(JobDirGolden, AFrameNamedTwiceIsRefusedNamingBothLines) {
  const std::string golden = golden_of(reference_job());
  const std::string first_line = golden.substr(0, golden.find('\n') + 1);
  expect_bad_golden_line(golden + first_line, 3, "small.0000.exr is already on line 1");
}

// Before: exit 1 (an I/O error); the path is the user's input, like a timeline that does not exist.
TEST(JobDirGolden, AMissingGoldenFileIsABadInput) {
  test::TempDir dir;
  const std::string job = copy_of_reference(dir);
  const auto r = test::bulbfarm("verify " + quote(job) + " --golden " + quote(dir.file("nope.txt")));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(dir.file("nope.txt")), std::string::npos) << r.err;
}

TEST(JobDirGolden, AnEntryForAFrameTheJobDoesNotHaveFailsVerification) {
  test::TempDir dir;
  const auto r =
      verify_with_golden(dir, golden_of(reference_job()) + "small.0009.exr " + std::string(40, 'a') + "\n");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.out.find("small.0009.exr: in the golden file but not one of the job's frames"),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace bulbfarm
