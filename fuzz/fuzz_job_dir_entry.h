// The job directory as untrusted input: one fuzz entry point shared by the libFuzzer target
// (fuzz_job_dir.cpp, clang + sanitizers) and the corpus replay test (tests/test_fuzz_job_dir.cpp, the
// normal GCC build). An input is one file of a job directory:
//
//   byte 0     which file: 'j' job.json, 'r' / 's' the record of frame 0 / 1, 'l' journal.jsonl,
//              't' a Slurm task's journal, 'g' a golden file (any other byte: its value mod 6, same order)
//   the rest   the file's bytes, where @KEY@ is replaced by the real job's value (see JobDirTemplate::keys):
//              seeds can then hold a record that matches its frame, whatever build rendered the frames.
//
// The file is written into a scratch copy of a real two-frame job (every other file valid), then the
// readers the CLI uses run on it: Job::open (every command), check_frames (verify's and status's rule),
// print_status, verify_job with the golden file, and prepare_job (what resume renders). Invariants:
// only bulbfarm::Error escapes, and a refusal names the bad file (job.json or the golden file, exit 2);
// records and journals never make a command fail, only a frame not done or a warning naming path:line;
// a frame counts as done only if its record names it and holds the pixel hash its EXR really has (known
// from the real job, never taken from the record); and status, verify and resume agree on what is done.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/error.h"
#include "farm/files.h"
#include "farm/inspect.h"
#include "farm/job.h"
#include "farm/job_runner.h"
#include "farm/journal.h"
#include "farm/record.h"

#if !defined(BULBFARM_EXE) || !defined(BULBFARM_TEST_DATA)
#error "BULBFARM_EXE (the bulbfarm binary) and BULBFARM_TEST_DATA (tests/data) must be defined"
#endif

namespace bulbfarm::fuzz {

enum class JobFileKind { kJobJson, kRecord0, kRecord1, kJournal, kTaskJournal, kGolden };
inline constexpr char kJobFileKinds[] = "jrsltg";

inline JobFileKind job_file_kind(uint8_t first) {
  for (int i = 0; i < 6; ++i)
    if (kJobFileKinds[i] == static_cast<char>(first)) return static_cast<JobFileKind>(i);
  return static_cast<JobFileKind>(first % 6);
}

// A real job rendered once per process by the bulbfarm binary (frames 0-1 of tests/data/farm/small.json
// with every pass),
// its files kept in memory, and a scratch copy that every input starts from.
class JobDirTemplate {
 public:
  static JobDirTemplate& get() {
    static JobDirTemplate t;
    return t;
  }
  ~JobDirTemplate() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  JobDirTemplate(const JobDirTemplate&) = delete;
  JobDirTemplate& operator=(const JobDirTemplate&) = delete;

  const std::string& dir() const { return scratch_; }
  std::string golden_path() const { return root_ + "/golden.txt"; }
  std::string task_journal_path() const { return scratch_ + "/slurm/journal-1_0.jsonl"; }
  std::string path_of(JobFileKind kind) const {
    switch (kind) {
      case JobFileKind::kJobJson:
        return scratch_ + "/job.json";
      case JobFileKind::kRecord0:
        return scratch_ + "/records/small.0000.json";
      case JobFileKind::kRecord1:
        return scratch_ + "/records/small.0001.json";
      case JobFileKind::kJournal:
        return scratch_ + "/journal.jsonl";
      case JobFileKind::kTaskJournal:
        return task_journal_path();
      case JobFileKind::kGolden:
        return golden_path();
    }
    return {};
  }
  // The true pixel and scene hashes of frames 0 and 1: the oracle of "done".
  const std::string& pixel_sha1(int frame) const { return keys_.at("PIXEL_SHA1_" + std::to_string(frame)); }
  const std::string& scene_hash(int frame) const { return keys_.at("SCENE_HASH_" + std::to_string(frame)); }

  // Writes a scratch file, without publish_file's fsyncs: they took most of an input's time, and nothing
  // here needs to survive a crash.
  static void write(const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + path);
  }

  // Puts every file back as the real job has it (the EXRs and PNGs are never written to).
  void reset() const {
    for (const auto& [path, text] : pristine_) write(path, text);
    std::error_code ec;
    std::filesystem::remove_all(scratch_ + "/slurm", ec);
  }

  // `bytes` with each @KEY@ of keys_ replaced by its value; anything else is kept as it is.
  std::string substitute(const std::string& bytes) const {
    std::string out;
    for (size_t i = 0; i < bytes.size();) {
      const size_t end = bytes[i] == '@' ? bytes.find('@', i + 1) : std::string::npos;
      const auto key = end == std::string::npos ? keys_.end() : keys_.find(bytes.substr(i + 1, end - i - 1));
      if (key == keys_.end()) {
        out += bytes[i++];
        continue;
      }
      out += key->second;
      i = end + 1;
    }
    return out;
  }

 private:
  JobDirTemplate() {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/bulbfarm-fuzz-job-dir-XXXXXX";
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    root_ = tmpl;
    const std::string job = root_ + "/job";
    // Every pass, so that the seeds' records without a pixel_hash_version (version 1, defined over all ten
    // channels) can describe these files.
    Json timeline = Json::parse(farm::read_file(std::string(BULBFARM_TEST_DATA) + "/farm/small.json"));
    timeline["output"]["passes"] = "all";
    farm::publish_file(root_ + "/small.json", timeline.dump(2));
    const std::string command = std::string("'") + BULBFARM_EXE + "' run '" + root_ + "/small.json' --job '" +
                                job + "' --frames 0-1 --workers 1 --no-video >'" + root_ +
                                "/run.log' 2>&1 </dev/null";
    if (std::system(command.c_str()) != 0)
      throw std::runtime_error("could not render the template job: " + farm::read_file(root_ + "/run.log"));
    scratch_ = root_ + "/scratch";
    std::filesystem::copy(job, scratch_, std::filesystem::copy_options::recursive);
    const Json job_json = Json::parse(farm::read_file(job + "/job.json"));
    keys_["TIMELINE_HASH"] = job_json.at("timeline_hash").get<std::string>();
    keys_["TIMELINE"] = job_json.at("timeline").dump();
    keys_["DIR"] = scratch_;
    for (int frame : {0, 1}) {
      const Json record =
          Json::parse(farm::read_file(job + "/records/small.000" + std::to_string(frame) + ".json"));
      for (const char* key : {"pixel_sha1", "png_sha1", "scene_hash"}) {
        std::string name = key;
        for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        keys_[name + "_" + std::to_string(frame)] = record.at(key).get<std::string>();
      }
    }
    for (JobFileKind kind :
         {JobFileKind::kJobJson, JobFileKind::kRecord0, JobFileKind::kRecord1, JobFileKind::kJournal})
      pristine_[path_of(kind)] = farm::read_file(path_of(kind));
    pristine_[golden_path()] = farm::golden_text(scratch_);
  }

  std::string root_, scratch_;
  std::map<std::string, std::string> keys_;
  std::map<std::string, std::string> pristine_;  // path -> contents
};

struct JobDirOutcome {
  bool refused = false;   // Job::open refused the directory (exit 2 for every command)
  int done = 0;           // frames that count as done
  bool verified = false;  // verify (with the golden file) passed
  std::string violation;  // an invariant that does not hold; empty if all do
};

namespace detail {

// Whether `record_path` really holds frame `frame`'s record with the EXR's true hash, read here without
// the farm's code: a frame counted done without this is a wrong "done".
inline bool record_matches(const JobDirTemplate& t, const std::string& record_path, int frame) {
  try {
    const Json r = Json::parse(farm::read_file(record_path));
    return r.is_object() && r.value("frame", Json()) == frame &&
           r.value("pixel_sha1", Json()) == t.pixel_sha1(frame) &&
           r.value("scene_hash", Json()) == t.scene_hash(frame);
  } catch (const std::exception&) {
    return false;
  }
}

inline std::string captured(std::FILE* f) {
  std::string text;
  std::rewind(f);
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) text.append(buffer, n);
  std::fclose(f);
  return text;
}

// The number N of status's "state:    N done" line, or -1.
inline int status_done(const std::string& text) {
  const size_t at = text.find("state:");
  return at == std::string::npos ? -1 : std::atoi(text.c_str() + at + 6);
}

}  // namespace detail

inline JobDirOutcome run_job_dir_input(const uint8_t* data, size_t size) {
  JobDirOutcome outcome;
  if (size == 0) return outcome;
  const JobDirTemplate& t = JobDirTemplate::get();
  t.reset();
  const JobFileKind kind = job_file_kind(data[0]);
  const std::string file = t.path_of(kind);
  if (kind == JobFileKind::kTaskJournal) farm::ensure_directory(t.dir() + "/slurm");
  JobDirTemplate::write(file, t.substitute(std::string(reinterpret_cast<const char*>(data) + 1, size - 1)));
  const auto fail = [&](const std::string& what) {
    outcome.violation = what;
    return outcome;
  };
  // A refusal must name the file it is about, as the CLI prints it.
  const auto names_file = [&](const Error& e) { return e.format().find(file) != std::string::npos; };

  std::vector<int> frames;
  try {
    frames = farm::Job::open(t.dir()).frames();
  } catch (const Error& e) {
    outcome.refused = true;
    if (kind != JobFileKind::kJobJson) return fail("a valid job.json was refused: " + e.format());
    if (e.code() != ExitCode::kBadInput || !names_file(e))
      return fail("job.json refused badly: " + e.format());
    return outcome;
  }
  if (frames.size() > 16)
    return outcome;  // a selection the real timeline cannot have (6 frames); bounded work
  const farm::Job job = farm::Job::open(t.dir());

  // The rule itself, against the oracle.
  const std::vector<farm::FrameCheck> checks = farm::check_frames(job, frames, 1);
  std::set<int> done;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (!checks[i].done) continue;
    done.insert(frames[i]);
    if (frames[i] > 1 || !detail::record_matches(t, job.record_path(frames[i]), frames[i]))
      return fail("frame " + std::to_string(frames[i]) + " counts as done but its record does not match it");
  }
  outcome.done = static_cast<int>(done.size());

  // status: the same count, and a warning for each bad journal line naming that journal and its line.
  std::FILE* out = std::tmpfile();
  std::FILE* warnings = std::tmpfile();
  if (!out || !warnings) throw std::runtime_error("tmpfile failed");
  farm::print_status(t.dir(), out, warnings);
  const std::string status = detail::captured(out), warned = detail::captured(warnings);
  if (detail::status_done(status) != outcome.done)
    return fail("status counts other frames done than check_frames:\n" + status);
  for (size_t at = 0; at < warned.size();) {
    const size_t end = warned.find('\n', at);
    const std::string line = warned.substr(at, end - at);
    if (line.find("bulbfarm: warning: " + file + ":") != 0)
      return fail("a warning not naming path:line: " + line);
    at = end == std::string::npos ? warned.size() : end + 1;
  }
  if (!warned.empty() && kind != JobFileKind::kJournal && kind != JobFileKind::kTaskJournal)
    return fail("warnings about a journal nobody changed: " + warned);

  // verify: passes only if every frame is done; a bad golden file is refused naming its path and line.
  std::FILE* verify_out = std::tmpfile();
  if (!verify_out) throw std::runtime_error("tmpfile failed");
  try {
    farm::verify_job(t.dir(), t.golden_path(), verify_out);
    outcome.verified = true;
  } catch (const Error& e) {
    const bool golden_refused =
        kind == JobFileKind::kGolden && e.code() == ExitCode::kBadInput && e.format().find(file + ":") == 0;
    if (e.code() != ExitCode::kFramesFailed && !golden_refused) {
      std::fclose(verify_out);
      return fail("verify failed badly: " + e.format());
    }
  }
  std::fclose(verify_out);
  if (outcome.verified && done.size() != frames.size()) return fail("verify passed with frames not done");
  if (outcome.verified && kind == JobFileKind::kGolden)
    for (const auto& [name, hash] : farm::parse_golden(farm::read_file(file), file)) {
      std::string upper = hash;
      for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      if (upper != t.pixel_sha1(name == "small.0000.exr" ? 0 : 1))
        return fail("verify passed against a golden hash that is not the frame's: " + name);
    }

  // resume renders exactly what is not done.
  farm::RunRequest resume;
  resume.job_dir = t.dir();
  const farm::PreparedJob prepared = farm::prepare_job(resume);
  if (prepared.already_done != outcome.done ||
      prepared.to_render.size() + static_cast<size_t>(prepared.already_done) != frames.size())
    return fail("resume would render other frames than those not done");
  for (int frame : prepared.to_render)
    if (done.count(frame)) return fail("resume would render a done frame " + std::to_string(frame));
  return outcome;
}

}  // namespace bulbfarm::fuzz
