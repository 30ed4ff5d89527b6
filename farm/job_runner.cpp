#include "farm/job_runner.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include "base/build_info.h"
#include "base/measure.h"
#include "farm/attempt_log.h"
#include "farm/files.h"
#include "farm/interrupt.h"
#include "farm/job_lock.h"
#include "farm/journal.h"
#include "farm/record.h"
#include "farm/report_refresh.h"
#include "farm/video.h"

namespace bulbfarm::farm {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

Error interrupted_error(const Job& job, int done, int total) {
  const char* name = sigabbrev_np(InterruptGuard::signal_number());
  return Error(
      ExitCode::kInterrupted,
      std::string("interrupted by SIG") + (name ? name : "?") + ": " + std::to_string(done) + " of " +
          std::to_string(total) + " frames are done and kept",
      "run 'bulbfarm resume " + job.dir() + "' (or the same 'bulbfarm run' again) to render the rest");
}

// The video is current if it exists and is newer than every frame record.
bool video_is_current(const Job& job, bool prores) {
  std::vector<std::string> videos = {job.video_dir() + "/" + job.name() + ".mp4"};
  if (prores) videos.push_back(job.video_dir() + "/" + job.name() + ".mov");
  struct stat st;
  struct timespec oldest_video {};
  bool first = true;
  for (const std::string& v : videos) {
    if (::stat(v.c_str(), &st) != 0) return false;
    if (first || st.st_mtim.tv_sec < oldest_video.tv_sec) oldest_video = st.st_mtim;
    first = false;
  }
  for (int frame : job.frames()) {
    if (::stat(job.record_path(frame).c_str(), &st) != 0) return false;
    if (st.st_mtim.tv_sec > oldest_video.tv_sec ||
        (st.st_mtim.tv_sec == oldest_video.tv_sec && st.st_mtim.tv_nsec > oldest_video.tv_nsec))
      return false;
  }
  return true;
}

// resume: the job as it is; its frames may not change.
Job open_to_resume(const RunRequest& request, bool* resumed, std::unique_ptr<JobLock>* lock) {
  Job::open(request.job_dir);  // throws if DIR holds no job
  *lock = std::make_unique<JobLock>(request.job_dir + "/job.lock");
  Job job = Job::open(request.job_dir);
  if (request.frames && !(*request.frames == job.settings().frames))
    throw bad_input("resume keeps the job's frames (" + job.settings().frames.to_string() + ")",
                    "to change them, run 'bulbfarm run TIMELINE --job " + request.job_dir + " --frames ...'");
  job.make_directories();
  *resumed = true;
  return job;
}

// run: a new job, or the same timeline's job reopened with the settings the run gives.
Job create_or_reopen(const RunRequest& request, bool* resumed, std::unique_ptr<JobLock>* lock) {
  const Timeline timeline = Timeline::load(request.timeline_path);
  ensure_directory(request.job_dir);
  *lock = std::make_unique<JobLock>(request.job_dir + "/job.lock");
  JobSettings settings;
  settings.frames = {timeline.first_frame(), timeline.last_frame(), 1};
  if (file_exists(request.job_dir + "/job.json")) {
    // Unspecified settings of an existing job are the job's own.
    const Job existing = Job::open(request.job_dir);
    settings = existing.settings();
  }
  if (request.frames) settings.frames = *request.frames;
  if (request.display) settings.display = *request.display;
  if (request.view) settings.view = *request.view;
  return Job::create_or_open(request.job_dir, timeline, request.timeline_path, settings, resumed);
}

// Loads the timeline (bad input fails before anything is created), takes the job's lock, then opens or
// creates the job, so that job.json is never rewritten under a running farm.
Job open_or_create(const RunRequest& request, bool* resumed, std::unique_ptr<JobLock>* lock) {
  Job job = [&] {
    if (request.timeline_path.empty()) return open_to_resume(request, resumed, lock);
    return create_or_reopen(request, resumed, lock);
  }();
  JobDeliverables d = job.deliverables();
  if (request.video) d.video = *request.video;
  if (request.prores) d.prores = *request.prores;
  if (request.report) d.report = *request.report;
  job.set_deliverables(d);
  return job;
}

std::string failed_summary(const Job& job, const std::vector<int>& failed, int attempts) {
  std::string text = std::to_string(failed.size()) + " frame(s) failed after " + std::to_string(attempts) +
                     " attempt(s) each; every other frame is done:";
  for (int frame : failed) {
    const auto logs = job.attempt_logs(frame);
    text += "\n    frame " + std::to_string(frame) + ": log " + (logs.empty() ? "(none)" : logs.back());
    if (logs.size() > 1) text += " (and " + std::to_string(logs.size() - 1) + " earlier)";
  }
  return text;
}

// The job's last page, with how the run ended. Nothing here may fail the run: the frames are what matter.
void finish_report(ReportRefresher& report, const std::string& state, std::FILE* out) {
  // A finished job's page waits for its last thumbnails; an interrupted run should exit promptly.
  const double seconds = state == "interrupted" || state == "stopped" ? 10 : 60;
  try {
    bool ok = false;
    const std::string text = report.finish(state, seconds, &ok);
    if (ok)
      std::fprintf(out, "bulbfarm: report %s\n", text.c_str());
    else if (!text.empty())
      std::fprintf(out, "bulbfarm: warning: %s\n", text.c_str());
    std::fflush(out);
  } catch (const std::exception& e) {
    std::fprintf(out, "bulbfarm: warning: no report: %s\n", e.what());
  }
}

}  // namespace

void clean_up_after_crashes(const Job& job) {
  for (const std::string& dir :
       {job.dir(), job.frames_dir(), job.records_dir(), job.video_dir(), job.logs_dir(), job.cache_dir()})
    sweep_temp_files(dir);
  std::error_code ec;
  for (fs::directory_iterator it(job.video_dir(), ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename().string().rfind(".sequence.tmp-", 0) == 0) fs::remove_all(it->path(), ec);
  std::vector<std::string> partial;
  for (fs::directory_iterator it(job.logs_dir(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string path = it->path().string();
    if (path.size() > 5 && path.compare(path.size() - 5, 5, ".part") == 0) partial.push_back(path);
  }
  for (const std::string& path : partial)
    finish_attempt_log(path.substr(0, path.size() - 5),
                       "(the process writing this log ended without finishing it)");
}

std::string default_job_dir(const std::string& timeline_path) {
  return "jobs/" + fs::path(timeline_path).stem().string();
}

PreparedJob prepare_job(const RunRequest& request) {
  PreparedJob p;
  p.job = std::make_unique<Job>(open_or_create(request, &p.resumed, &p.lock));
  const Job& job = *p.job;
  clean_up_after_crashes(job);
  check_writable(job.frames_dir(), job.frame_bytes_estimate());

  // What is done is decided by the files alone: record + matching pixel hash + PNG.
  const std::vector<int> frames = job.frames();
  const std::vector<FrameCheck> checks =
      check_frames(job, frames, 0, [] { return InterruptGuard::interrupted(); });
  if (InterruptGuard::interrupted()) throw interrupted_error(job, 0, static_cast<int>(frames.size()));
  for (size_t i = 0; i < frames.size(); ++i) {
    const int frame = frames[i];
    const FrameCheck& check = checks[i];
    if (check.done) {
      ++p.already_done;
      continue;
    }
    p.to_render.push_back(frame);
    // Frames that left some trace but are not done are worth naming: deleted, truncated, corrupted.
    if (check.reason != "no record" || file_exists(job.exr_path(frame)))
      p.redo[std::to_string(frame)] = check.reason;
  }
  return p;
}

void run_job(const RunRequest& request) {
  InterruptGuard interrupt_guard;
  const auto start = Clock::now();
  PreparedJob prepared = prepare_job(request);
  const Job& job = *prepared.job;
  const Journal journal(job.journal_path());
  const bool resumed = prepared.resumed;
  const std::vector<int> frames = job.frames();
  const std::vector<int>& to_render = prepared.to_render;
  const Json& redo = prepared.redo;
  const int already_done = prepared.already_done;

  const SchedulerOptions& sched = request.scheduler;
  const Json run_settings = {{"frames", job.settings().frames.to_string()},
                             {"to_render", to_render},
                             {"already_done", already_done},
                             {"workers", std::min<int>(sched.workers, std::max<int>(1, to_render.size()))},
                             {"threads_per_worker", sched.threads_per_worker},
                             {"retries", sched.retries},
                             {"frame_timeout", sched.frame_timeout},
                             {"pid", ::getpid()},
                             {"bulbfarm_version", version()}};
  Json started = run_settings;
  if (resumed) started["redo"] = redo;
  journal.append(resumed ? JournalEvent::kJobResumed : JournalEvent::kJobStarted, started);

  std::FILE* out = stdout;
  std::fprintf(out, "bulbfarm: %s job %s: %zu frames (%s), %d done, %zu to render",
               resumed ? "resuming" : "new", job.dir().c_str(), frames.size(),
               job.settings().frames.to_string().c_str(), already_done, to_render.size());
  if (!to_render.empty())
    std::fprintf(out, " with %d worker(s) x %d thread(s)", run_settings["workers"].get<int>(),
                 sched.threads_per_worker);
  std::fprintf(out, "\n");
  for (auto& [frame, reason] : redo.items())
    std::fprintf(out, "  frame %s is redone: %s\n", frame.c_str(), reason.get<std::string>().c_str());
  std::fflush(out);

  // The job's page: written now (in the background) and refreshed from the run loop as frames finish.
  ReportRefresher report(job.dir(), job.deliverables().report);
  SchedulerResult result;
  if (!to_render.empty()) {
    ProgressView progress(out, request.terminal, static_cast<int>(frames.size()), already_done);
    std::pair<int, int> told{progress.done(), 0};  // (done, failed) as on_progress last heard it
    progress.on_tick([&report, &progress, &request, &told](bool changed) {
      const std::string warning = report.poll(changed);
      if (!warning.empty()) progress.event("warning: " + warning);
      if (request.on_progress && std::pair{progress.done(), progress.failed()} != told) {
        told = {progress.done(), progress.failed()};
        request.on_progress(told.first, told.second, progress.total());
      }
    });
    progress.draw({});  // the first tick: the page at the start
    try {
      result = schedule_frames(job, to_render, sched, journal, progress);
    } catch (const Error& e) {
      progress.finish();
      journal.append(JournalEvent::kJobStopped, {{"reason", e.what()}});
      clean_up_after_crashes(job);
      finish_report(report, "stopped", out);
      throw;
    }
    progress.finish();
  }
  const int done = already_done + static_cast<int>(result.done.size());
  const double seconds = seconds_since(start);

  if (result.interrupted) {
    clean_up_after_crashes(job);
    std::vector<int> not_done;
    for (int frame : to_render)
      if (std::find(result.done.begin(), result.done.end(), frame) == result.done.end())
        not_done.push_back(frame);
    const char* name = sigabbrev_np(InterruptGuard::signal_number());
    journal.append(JournalEvent::kJobInterrupted, {{"signal", std::string("SIG") + (name ? name : "?")},
                                                   {"rendered", result.done},
                                                   {"not_done", not_done},
                                                   {"seconds", seconds}});
    finish_report(report, "interrupted", out);
    throw interrupted_error(job, done, static_cast<int>(frames.size()));
  }

  journal.append(
      JournalEvent::kJobFinished,
      {{"done", done}, {"rendered", result.done}, {"failed", result.failed}, {"seconds", seconds}});
  if (!result.failed.empty()) {
    journal.append(JournalEvent::kVideoFailed, {{"reason", "frames failed"}, {"missing", result.failed}});
    finish_report(report, "failed", out);
    throw Error(ExitCode::kFramesFailed,
                failed_summary(job, result.failed, 1 + sched.retries) + "\n  no video was made: frame(s) " +
                    describe_frames(result.failed) + " missing",
                "fix the cause (see the logs), then run 'bulbfarm resume " + job.dir() +
                    "' to retry only the failed frames");
  }
  std::fprintf(out, "bulbfarm: all %zu frames done in %s (%s)\n", frames.size(), job.frames_dir().c_str(),
               format_duration(seconds).c_str());

  if (job.deliverables().video) {
    if (result.done.empty() && video_is_current(job, job.deliverables().prores)) {
      std::fprintf(out, "bulbfarm: video %s/%s.mp4 is up to date\n", job.video_dir().c_str(),
                   job.name().c_str());
    } else {
      try {
        for (const VideoResult& v : make_videos(job, job.deliverables().prores, journal))
          std::fprintf(out, "bulbfarm: video %s (%d frames)\n", v.path.c_str(), v.frames);
      } catch (const Error&) {
        finish_report(report, "finished", out);  // every frame is done; the page must not say rendering
        throw;
      }
    }
  }
  finish_report(report, "finished", out);
  std::fflush(out);
}

}  // namespace bulbfarm::farm
