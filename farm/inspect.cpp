#include "farm/inspect.h"

#include <algorithm>
#include <cctype>
#include <sstream>

#include "farm/files.h"
#include "farm/job.h"
#include "farm/job_lock.h"
#include "farm/journal.h"
#include "farm/progress.h"
#include "farm/record.h"
#include "farm/slurm.h"
#include "renderer/scene/scene_json.h"

namespace bulbfarm::farm {

namespace {

bool is_sha1(const std::string& s) {
  return s.size() == 40 &&
         std::all_of(s.begin(), s.end(), [](char c) { return std::isxdigit(static_cast<unsigned char>(c)); });
}

// Golden files may be written in either case (is_sha1 takes both); the records are upper case.
bool same_hex(const std::string& a, const std::string& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::toupper(static_cast<unsigned char>(x)) == std::toupper(static_cast<unsigned char>(y));
         });
}

}  // namespace

JobStatus job_status(const std::string& job_dir, std::vector<std::string>* warnings) {
  const Job job = Job::open(job_dir);
  JobStatus st;
  st.dir = job.dir();
  st.timeline = job.source();
  st.frames = job.settings().frames.to_string();
  st.width = job.width();
  st.height = job.height();
  st.fps = job.fps();
  st.files = job.frames_dir() + "/" + job.name() + ".####.{exr,png}";
  st.output = describe_output_files(job.output());
  const std::vector<int> frames = job.frames();
  st.frame_count = static_cast<int>(frames.size());

  // The journal says which frames ran out of attempts; the files say which are done.
  std::map<int, JournalEvent> last_outcome;
  for (const Json& e : read_job_journals(job.dir(), warnings)) {
    const std::optional<JournalEvent> event = journal_event_of(e);
    if ((event == JournalEvent::kFrameDone || event == JournalEvent::kFrameFailed) && e.contains("frame"))
      last_outcome[e.at("frame").get<int>()] = *event;
  }

  // Done means what it means for verify and resume: the EXR proven to hold the record's pixels (by its
  // byte digest, or decoded and re-hashed; record.h). A record alone proves nothing (it may be truncated,
  // edited, or another frame's).
  const std::vector<FrameCheck> checks = check_frames(job, frames);
  for (size_t i = 0; i < frames.size(); ++i) {
    const int frame = frames[i];
    const FrameCheck& check = checks[i];
    if (check.done) {
      st.done.push_back(frame);
      st.render_seconds += check.record->render_seconds;
      st.slowest_seconds = std::max(st.slowest_seconds, check.record->render_seconds);
      st.peak_rss_kb = std::max(st.peak_rss_kb, check.record->peak_rss_kb);
      continue;
    }
    if (last_outcome.count(frame) && last_outcome.at(frame) == JournalEvent::kFrameFailed) {
      const auto logs = job.attempt_logs(frame);
      st.failed.push_back({frame, static_cast<int>(logs.size()), logs.empty() ? std::string() : logs.back()});
    } else {
      st.not_done.push_back(frame);
    }
    if (check.reason != "no record") st.why_not_done[frame] = check.reason;
  }
  // Frames on Slurm: what squeue says of the tasks of live submissions (frames done are left out).
  for (const auto& [frame, state] : slurm_frame_states(job.dir()))
    if (std::find(st.done.begin(), st.done.end(), frame) == st.done.end())
      st.slurm.emplace_back(frame, state);
  st.farm_pid = lock_holder(job.lock_path());
  for (const char* ext : {".mp4", ".mov"}) {
    const std::string video = job.video_dir() + "/" + job.name() + ext;
    if (file_exists(video)) st.videos.push_back(video);
  }
  return st;
}

void print_status(const std::string& job_dir, std::FILE* out, std::FILE* warnings) {
  std::vector<std::string> problems;
  const JobStatus st = job_status(job_dir, &problems);
  for (const std::string& problem : problems)
    std::fprintf(warnings, "bulbfarm: warning: %s\n", problem.c_str());

  std::fprintf(out, "job:      %s\n", st.dir.c_str());
  std::fprintf(out, "timeline: %s\n", st.timeline.c_str());
  std::fprintf(out, "frames:   %s (%d), %dx%d at %g fps, files %s\n", st.frames.c_str(), st.frame_count,
               st.width, st.height, st.fps, st.files.c_str());
  std::fprintf(out, "files:    %s\n", st.output.c_str());
  std::fprintf(out, "state:    %zu done, %zu failed, %zu not done (each EXR checked against its record)\n",
               st.done.size(), st.failed.size(), st.not_done.size());
  for (const JobStatus::Failed& f : st.failed)
    std::fprintf(out, "failed:   frame %d after %d attempt(s), last log %s\n", f.frame, f.attempts,
                 f.last_log.empty() ? "(none)" : f.last_log.c_str());
  if (!st.not_done.empty()) std::fprintf(out, "not done: %s\n", describe_frames(st.not_done).c_str());
  for (const auto& [frame, why] : st.why_not_done)
    std::fprintf(out, "          frame %d: %s\n", frame, why.c_str());
  if (!st.done.empty())
    std::fprintf(out, "render:   %.2f s in all, %.3f s mean, %.3f s slowest; peak RSS up to %.1f MiB\n",
                 st.render_seconds, st.render_seconds / st.done.size(), st.slowest_seconds,
                 st.peak_rss_kb / 1024.0);
  for (const auto& [frame, state] : st.slurm)
    std::fprintf(out, "slurm:    frame %d %s\n", frame, state.c_str());
  if (st.farm_pid)
    std::fprintf(out, "farm:     running (pid %d)\n", st.farm_pid);
  else
    std::fprintf(out, "farm:     not running%s\n",
                 static_cast<int>(st.done.size()) == st.frame_count ? "" : " ('bulbfarm resume' continues)");
  for (const std::string& video : st.videos) std::fprintf(out, "video:    %s\n", video.c_str());
}

std::map<std::string, std::string> parse_golden(const std::string& text, const std::string& file_name) {
  std::map<std::string, std::string> entries;
  std::map<std::string, int> line_of;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    // Blank, whitespace-only and '#' lines, CRLF ends and tabs are what editors and other platforms leave
    // in a hand-kept file; none of them makes an entry ambiguous.
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string name, hash, extra;
    words >> name >> hash;
    if (name.empty() || name[0] == '#') continue;
    const auto bad = [&](const std::string& what) {
      const std::string shown = line.size() > 100 ? line.substr(0, 97) + "..." : line;
      return Error::at({file_name, number, 1}, "", what + " '" + shown + "'",
                       "each line is 'NAME.####.exr SHA1' (as written by 'bulbfarm hashes')");
    };
    if (!is_sha1(hash) || (words >> extra)) throw bad("bad golden line");
    // A frame named twice (a merged or hand-edited file) would pass or fail on whichever line came last.
    const auto [seen, first] = line_of.emplace(name, number);
    if (!first) throw bad(name + " is already on line " + std::to_string(seen->second) + ":");
    entries[name] = hash;
  }
  return entries;
}

void verify_job(const std::string& job_dir, const std::string& golden_path, std::FILE* out, bool deep) {
  const Job job = Job::open(job_dir);
  std::map<std::string, std::string> golden;
  if (!golden_path.empty()) {
    // The golden file is the user's input, like a timeline: a wrong path is a usage error, not an I/O one.
    if (!file_exists(golden_path))
      throw bad_input("golden file " + golden_path + " does not exist",
                      "write one with 'bulbfarm hashes DIR --out FILE' from a job you trust");
    golden = parse_golden(read_file(golden_path), golden_path);
  }

  std::vector<int> bad;
  std::vector<std::string> golden_seen;
  const std::vector<int> frames = job.frames();
  const std::vector<FrameCheck> checks =
      check_frames(job, frames, 0, nullptr, deep ? CheckDepth::kDeep : CheckDepth::kFast);
  size_t decoded = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const int frame = frames[i];
    const FrameCheck& check = checks[i];
    bool ok = check.done;
    if (check.decoded) ++decoded;
    if (!ok) std::fprintf(out, "%s: %s\n", job.exr_name(frame).c_str(), check.reason.c_str());
    if (!golden_path.empty()) {
      const auto it = golden.find(job.exr_name(frame));
      if (it == golden.end()) {
        std::fprintf(out, "%s: not in the golden file %s\n", job.exr_name(frame).c_str(),
                     golden_path.c_str());
        ok = false;
      } else {
        golden_seen.push_back(it->first);
        if (!check.exr_hash.empty() && !same_hex(check.exr_hash, it->second)) {
          std::fprintf(out, "%s: pixel hash %s differs from the golden %s\n", job.exr_name(frame).c_str(),
                       check.exr_hash.c_str(), it->second.c_str());
          ok = false;
        }
      }
    }
    if (!ok) bad.push_back(frame);
  }
  int extra = 0;
  for (const auto& [name, hash] : golden)
    if (std::find(golden_seen.begin(), golden_seen.end(), name) == golden_seen.end()) {
      std::fprintf(out, "%s: in the golden file but not one of the job's frames\n", name.c_str());
      ++extra;
    }
  std::fflush(out);
  const std::string against = golden_path.empty() ? "their records" : "their records and " + golden_path;
  if (!bad.empty() || extra) {
    std::string message = std::to_string(bad.size()) + " of " + std::to_string(frames.size()) +
                          " frames do not verify against " + against;
    if (!bad.empty()) message += ": frame(s) " + describe_frames(bad);
    if (extra) message += "; " + std::to_string(extra) + " golden entries match no frame of the job";
    throw Error(
        ExitCode::kFramesFailed, message,
        "'bulbfarm resume " + job.dir() + "' re-renders frames whose files do not match their records");
  }
  std::fprintf(
      out, "verified: all %zu frames match %s (%zu EXRs decoded and re-hashed, %zu proven by their bytes)\n",
      frames.size(), against.c_str(), decoded, frames.size() - decoded);
}

std::string golden_text(const std::string& job_dir) {
  const Job job = Job::open(job_dir);
  std::string text;
  std::vector<int> bad;
  const std::vector<int> frames = job.frames();
  const std::vector<FrameCheck> checks = check_frames(job, frames);
  for (size_t i = 0; i < frames.size(); ++i) {
    const int frame = frames[i];
    const FrameCheck& check = checks[i];
    if (!check.done) {
      bad.push_back(frame);
      continue;
    }
    text += job.exr_name(frame) + " " + check.exr_hash + "\n";
  }
  if (!bad.empty())
    throw Error(ExitCode::kFramesFailed,
                "frame(s) " + describe_frames(bad) + " not done; no golden file written",
                "run 'bulbfarm resume " + job.dir() + "' first");
  return text;
}

}  // namespace bulbfarm::farm
