#include "farm/slurm.h"

#include <sys/statfs.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "base/measure.h"
#include "farm/files.h"
#include "farm/frame_range.h"
#include "farm/interrupt.h"
#include "farm/journal.h"
#include "farm/process.h"
#include "farm/progress.h"
#include "farm/record.h"
#include "farm/video.h"
#include "renderer/scene/limits.h"

namespace bulbfarm::farm {

namespace fs = std::filesystem;

namespace {

constexpr long kTmpfsMagic = 0x01021994;

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  return s;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// A Slurm client command, or Error(kFailure) saying how to get it.
std::string slurm_tool(const std::string& name) {
  const std::string path = find_on_path(name);
  if (path.empty())
    throw failure(
        name + " not found on PATH: --backend slurm needs Slurm's client commands",
        "install them (Debian: apt-get install slurm-client; slurm-wlm for a whole node) or put them on "
        "PATH; without Slurm, use --backend local");
  return path;
}

// What a failed Slurm command means for the user: their partition, an unreachable controller, or other.
Error slurm_error(const std::string& what, const ProcessResult& r, const SlurmOptions& options) {
  const std::string err = trim(r.err.empty() ? r.out : r.err);
  if (contains(err, "invalid partition") || contains(err, "Invalid partition"))
    return bad_input("Slurm has no partition '" + options.partition + "': " + err,
                     "list the partitions with 'sinfo -s', or leave --partition out for the default");
  if (contains(err, "Could not establish a configuration source"))
    return failure("Slurm has no configuration here: " + err,
                   "set $SLURM_CONF to the cluster's slurm.conf, or install it as /etc/slurm/slurm.conf");
  if (contains(err, "Unable to contact slurm controller") || contains(err, "Connection refused") ||
      contains(err, "Zero Bytes were transmitted") || contains(err, "Socket timed out"))
    return failure(
        "the Slurm controller does not answer: " + err,
        "check it with 'scontrol ping' (and $SLURM_CONF if this is not the cluster's default config)");
  return failure(what + " failed (status " + std::to_string(exit_code_of(r.status)) + "): " + err);
}

ProcessResult slurm(const std::string& tool, const std::vector<std::string>& args,
                    const SlurmOptions& options, const std::string& what) {
  const ProcessResult r = run_tool(slurm_tool(tool), args);
  if (exit_code_of(r.status) != 0) throw slurm_error(what, r, options);
  return r;
}

// The cluster's MaxArraySize (array indices run 0 .. MaxArraySize - 1); Slurm's default if unreadable.
int max_array_size(const SlurmOptions& options) {
  const ProcessResult r = slurm("scontrol", {"show", "config"}, options, "scontrol show config");
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line))
    if (line.rfind("MaxArraySize", 0) == 0) {
      const size_t eq = line.find('=');
      if (eq != std::string::npos) return std::max(1, std::atoi(line.c_str() + eq + 1));
    }
  return 1001;
}

// CPUs of the partition (sinfo's %C is allocated/idle/other/total).
int partition_cpus(const SlurmOptions& options) {
  std::vector<std::string> args = {"-h", "-o", "%C"};
  if (!options.partition.empty()) args.insert(args.end(), {"-p", options.partition});
  const ProcessResult r = slurm("sinfo", args, options, "sinfo");
  const std::string text = trim(r.out);
  if (text.empty())
    throw bad_input("Slurm has no partition '" + options.partition + "'",
                    "list the partitions with 'sinfo -s', or leave --partition out for the default");
  const size_t slash = text.rfind('/');
  return std::max(1, std::atoi(text.c_str() + (slash == std::string::npos ? 0 : slash + 1)));
}

std::string slurm_dir(const std::string& job_dir) { return job_dir + "/slurm"; }
std::string submission_path(const std::string& job_dir, const std::string& token) {
  return slurm_dir(job_dir) + "/" + token + ".json";
}
std::string finished_path(const std::string& job_dir, const std::string& token) {
  return slurm_dir(job_dir) + "/" + token + ".finished.json";
}

std::string parsable_id(const std::string& out) {
  const std::string line = trim(out);
  return line.substr(0, line.find(';'));
}

std::string self_exe() { return executable_beside_this("bulbfarm"); }

// Every submission of a job, oldest first.
std::vector<Json> submissions(const std::string& job_dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::directory_iterator it(slurm_dir(job_dir), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind("submission-", 0) == 0 && name.size() > 5 &&
        name.compare(name.size() - 5, 5, ".json") == 0 && !contains(name, ".finished"))
      files.push_back(it->path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<Json> out;
  for (const std::string& f : files) {
    try {
      out.push_back(Json::parse(read_file(f)));
    } catch (const std::exception&) {  // a torn or foreign file: not ours to act on
    }
  }
  return out;
}

// Whether a parsed submission file has what status reads from it (a string array_id and token, chunks of
// frame numbers). A hand-edited or foreign one threw nlohmann's type_error out of status: skip it, like a
// file that does not parse.
bool is_submission(const Json& sub) {
  const auto is_text = [&](const char* key) { return sub.contains(key) && sub.at(key).is_string(); };
  if (!sub.is_object() || !is_text("array_id") || !is_text("token") || !sub.contains("chunks") ||
      !sub.at("chunks").is_array())
    return false;
  for (const Json& chunk : sub.at("chunks")) {
    if (!chunk.is_array()) return false;
    for (const Json& f : chunk)
      if (!f.is_number_integer() || f.get<int64_t>() < 0 || f.get<int64_t>() > kMaxFrameNumber) return false;
  }
  return true;
}

// Job ids among `ids` that Slurm still has queued or running.
std::set<std::string> live_ids(const std::vector<std::string>& ids) {
  std::set<std::string> live;
  if (ids.empty() || find_on_path("squeue").empty()) return live;
  std::string list;
  for (const std::string& id : ids) list += (list.empty() ? "" : ",") + id;
  // %F: an array task answers with its array's id (%A would give each task an id of its own).
  const ProcessResult r = run_tool(find_on_path("squeue"), {"-h", "-j", list, "-o", "%F"});
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line))
    if (!trim(line).empty()) live.insert(trim(line));
  return live;
}

}  // namespace

// The array's tasks: frames dealt out in turn (task k gets frames k, k + T, k + 2T, ...), so that each task
// holds cheap and dear frames alike (a zoom's deep frames cost ten times its first) and the tasks end
// together. auto: one task per CPU slot of the partition, as many frames each as that takes (a task start
// costs about a second of Slurm scheduling). Never more tasks than the cluster's MaxArraySize.
std::vector<std::vector<int>> make_chunks(const std::vector<int>& frames, int chunk, int slots,
                                          int max_tasks) {
  const int n = static_cast<int>(frames.size());
  if (n == 0) return {};
  int tasks = chunk > 0 ? (n + chunk - 1) / chunk : std::min(n, slots);
  tasks = std::clamp(tasks, 1, max_tasks);
  std::vector<std::vector<int>> chunks(static_cast<size_t>(tasks));
  for (int i = 0; i < n; ++i)
    chunks[static_cast<size_t>(i % tasks)].push_back(frames[static_cast<size_t>(i)]);
  return chunks;
}

Submission submit_to_slurm(const RunRequest& request, const SlurmOptions& options) {
  slurm_tool("sbatch");  // fail before anything is created
  const int max_tasks = max_array_size(options);
  const int slots = std::max(1, partition_cpus(options) / std::max(1, request.scheduler.threads_per_worker));
  PreparedJob prepared = prepare_job(request);  // the lock is held until the submission is recorded
  const Job& job = *prepared.job;
  const std::string dir = fs::absolute(job.dir()).lexically_normal().string();
  ensure_directory(slurm_dir(dir));
  struct statfs fs_info {};
  if (::statfs(dir.c_str(), &fs_info) == 0 && static_cast<long>(fs_info.f_type) == kTmpfsMagic)
    std::fprintf(stderr,
                 "bulbfarm: warning: %s is on tmpfs, which other nodes cannot see; a cluster needs the job "
                 "directory on a shared file system\n",
                 dir.c_str());

  Submission s;
  s.already_done = prepared.already_done;
  s.chunks = make_chunks(prepared.to_render, options.chunk, slots, max_tasks);
  // A name for files and Slurm's --output: the UTC time without separators, and the pid.
  std::string stamp;
  for (const char c : utc_timestamp().substr(0, 19))
    if (c != '-' && c != ':') stamp += c;
  const std::string token = "submission-" + stamp + "Z-" + std::to_string(::getpid());
  s.token = token;
  const std::string exe = self_exe();
  const SchedulerOptions& sched = request.scheduler;

  Json record = {{"token", token},
                 {"chunks", s.chunks},
                 {"exe", exe},
                 {"threads_per_worker", sched.threads_per_worker},
                 {"retries", sched.retries},
                 {"partition", options.partition},
                 {"time_limit", options.time_limit},
                 {"submitted", utc_timestamp()}};
  publish_file(submission_path(dir, token), record.dump(2) + "\n");

  std::vector<std::string> common = {"--parsable"};
  if (!options.partition.empty()) common.push_back("--partition=" + options.partition);
  if (!options.mem.empty()) common.push_back("--mem=" + options.mem);
  common.insert(common.end(), options.sbatch_args.begin(), options.sbatch_args.end());

  std::string dependency;
  if (!s.chunks.empty()) {
    std::vector<std::string> args = common;
    // Appended piecewise: "literal" + std::string trips GCC 12's false -Wrestrict (PR 105329).
    std::string array = "--array=0-";
    array += std::to_string(s.chunks.size() - 1);
    if (options.max_running > 0) {
      array += "%";
      array += std::to_string(options.max_running);
    }
    args.insert(args.end(), {array, "--job-name=bulbfarm:" + job.name(),
                             "--cpus-per-task=" + std::to_string(sched.threads_per_worker),
                             "--output=" + dir + "/logs/slurm-" + token + "_%a.txt"});
    if (!options.time_limit.empty()) args.push_back("--time=" + options.time_limit);
    std::string task = shell_quote(exe) + " slurm-task --job " + shell_quote(dir) + " --submission " + token +
                       " --threads " + std::to_string(sched.threads_per_worker) + " --retries " +
                       std::to_string(sched.retries);
    if (sched.frame_timeout > 0) task += " --frame-timeout " + std::to_string(sched.frame_timeout);
    args.push_back("--wrap=" + task);
    s.id = parsable_id(slurm("sbatch", args, options, "sbatch (the frames' array job)").out);
    dependency = "--dependency=afterany:" + s.id;
  }
  std::vector<std::string> args = common;
  args.insert(args.end(), {"--job-name=bulbfarm-finish:" + job.name(), "--cpus-per-task=1",
                           "--output=" + dir + "/logs/slurm-" + token + "_finish.txt"});
  if (!dependency.empty()) args.push_back(dependency);
  std::string finish =
      shell_quote(exe) + " slurm-finish --job " + shell_quote(dir) + " --submission " + token;
  if (!job.deliverables().video) finish += " --no-video";
  if (job.deliverables().prores) finish += " --prores";
  args.push_back("--wrap=" + finish);
  try {
    s.finish_id = parsable_id(slurm("sbatch", args, options, "sbatch (the finishing job)").out);
  } catch (const Error&) {
    if (!s.id.empty()) run_tool(slurm_tool("scancel"), {s.id});  // no array without its finishing job
    throw;
  }
  record["array_id"] = s.id;
  record["finish_id"] = s.finish_id;
  publish_file(submission_path(dir, token), record.dump(2) + "\n");
  const Journal journal(job.journal_path());
  journal.append(JournalEvent::kSlurmSubmitted, {{"submission", token},
                                                 {"array_id", s.id},
                                                 {"finish_id", s.finish_id},
                                                 {"tasks", s.chunks.size()},
                                                 {"to_render", prepared.to_render},
                                                 {"already_done", prepared.already_done}});
  return s;
}

void run_on_slurm(const RunRequest& request, const SlurmOptions& options) {
  InterruptGuard interrupt_guard;
  const auto start = std::chrono::steady_clock::now();
  const Submission s = submit_to_slurm(request, options);
  const Job job = Job::open(request.job_dir);
  const std::vector<int> frames = job.frames();
  const std::string& token = s.token;
  std::fprintf(stdout,
               "bulbfarm: submitted %s to Slurm: array job %s (%zu task(s)), finishing job %s; %d of %zu "
               "frames already done\n",
               job.dir().c_str(), s.id.empty() ? "(none)" : s.id.c_str(), s.chunks.size(),
               s.finish_id.c_str(), s.already_done, frames.size());
  std::fflush(stdout);

  // Follow the shared directory: a frame is done when its record appears (the finishing job verifies).
  ProgressView progress(stdout, request.terminal, static_cast<int>(frames.size()), s.already_done);
  std::set<int> seen;
  for (int frame : frames)
    if (file_exists(job.record_path(frame))) seen.insert(frame);
  int polls = 0;
  bool finished_here = false;
  while (!file_exists(finished_path(job.dir(), token))) {
    // Without a video to wait for, every frame's record is the answer, as in the local farm: a worker
    // publishes the record only after reading its EXR back and hashing it. The finishing job verifies
    // them all again; its scheduling latency and that second pass need not be the user's wait.
    if (!job.deliverables().video && seen.size() == frames.size()) {
      finished_here = true;
      break;
    }
    if (InterruptGuard::interrupted()) {
      progress.finish();
      std::vector<std::string> ids;
      if (!s.id.empty()) ids.push_back(s.id);
      ids.push_back(s.finish_id);
      run_tool(slurm_tool("scancel"), ids);
      Journal(job.journal_path())
          .append(JournalEvent::kSlurmCancelled, {{"submission", token}, {"ids", ids}});
      throw Error(ExitCode::kInterrupted,
                  "interrupted: the job's Slurm jobs are cancelled; finished frames are kept",
                  "run 'bulbfarm resume " + job.dir() + " --backend slurm' to render the rest");
    }
    for (int frame : frames)
      if (!seen.count(frame) && file_exists(job.record_path(frame))) {
        seen.insert(frame);
        double seconds = 0;
        try {
          seconds = Json::parse(read_file(job.record_path(frame))).value("render_seconds", 0.0);
        } catch (const std::exception&) {
        }
        progress.frame_done(frame, 0, seconds);
        if (request.on_progress) request.on_progress(progress.done(), 0, progress.total());
      }
    progress.draw({});
    // The finishing job can vanish without a report (scancel from elsewhere, a node lost): ask Slurm now
    // and then, and read the directory once more before believing it.
    if (++polls % 10 == 0 && !live_ids({s.finish_id}).count(s.finish_id) &&
        !file_exists(finished_path(job.dir(), token))) {
      std::this_thread::sleep_for(std::chrono::seconds(2));
      if (!file_exists(finished_path(job.dir(), token))) {
        progress.finish();
        throw failure("the finishing job " + s.finish_id + " ended without a report",
                      "see " + job.dir() + "/logs/slurm-" + token + "_finish.txt; 'bulbfarm resume " +
                          job.dir() + " --backend slurm' submits what is missing");
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  progress.finish();
  const double seconds = seconds_since(start);
  if (finished_here) {
    std::fprintf(
        stdout, "bulbfarm: all %zu frames done in %s (%s); the finishing job %s verifies them again\n",
        frames.size(), job.frames_dir().c_str(), format_duration(seconds).c_str(), s.finish_id.c_str());
    return;
  }
  const Json report = Json::parse(read_file(finished_path(job.dir(), token)));
  const std::vector<int> missing = report["not_done"].get<std::vector<int>>();
  if (!missing.empty()) {
    std::string text = std::to_string(missing.size()) + " frame(s) are not done after the Slurm run:";
    for (const auto& [frame, why] : report["why"].items())
      text += "\n    frame " + frame + ": " + why.get<std::string>();
    throw Error(ExitCode::kFramesFailed, text + "\n  no video was made",
                "fix the cause (see the logs), then run 'bulbfarm resume " + job.dir() +
                    " --backend slurm' to render only those frames");
  }
  std::fprintf(stdout, "bulbfarm: all %zu frames done in %s (%s)\n", frames.size(), job.frames_dir().c_str(),
               format_duration(seconds).c_str());
  if (report.contains("video") && report["video"].is_string())
    std::fprintf(stdout, "bulbfarm: video %s (%zu frames)\n", report["video"].get<std::string>().c_str(),
                 frames.size());
  std::fflush(stdout);
}

int run_slurm_task(const std::string& job_dir, const std::string& token, const SchedulerOptions& scheduler) {
  InterruptGuard interrupt_guard;
  const char* task_env = std::getenv("SLURM_ARRAY_TASK_ID");
  if (!task_env)
    throw bad_input("slurm-task runs inside a Slurm array task ($SLURM_ARRAY_TASK_ID is not set)");
  const int task = std::atoi(task_env);
  const Job job = Job::open(job_dir);
  job.make_directories();  // a task writes frames, records and logs
  const Json sub = Json::parse(read_file(submission_path(job_dir, token)));
  const Json& chunks = sub.at("chunks");
  if (task < 0 || static_cast<size_t>(task) >= chunks.size())
    throw bad_input("array task " + std::to_string(task) + " is not in submission " + token);
  const std::vector<int> frames = chunks[static_cast<size_t>(task)].get<std::vector<int>>();
  const Journal journal(slurm_dir(job_dir) + "/journal-" + token + "_" + std::to_string(task) + ".jsonl");

  // A requeued task, or a chunk finished by a local run meanwhile: only what is not done.
  std::vector<int> to_render;
  const std::vector<FrameCheck> checks = check_frames(job, frames, scheduler.threads_per_worker);
  for (size_t i = 0; i < frames.size(); ++i)
    if (!checks[i].done) to_render.push_back(frames[i]);
  const char* host = std::getenv("SLURMD_NODENAME");
  journal.append(JournalEvent::kTaskStarted, {{"submission", token},
                                              {"task", task},
                                              {"frames", frames},
                                              {"to_render", to_render},
                                              {"node", host ? host : ""},
                                              {"pid", ::getpid()}});
  std::printf("bulbfarm: task %d of %s on %s: frames %s, %zu to render\n", task, token.c_str(),
              host ? host : "?", describe_frames(frames).c_str(), to_render.size());
  std::fflush(stdout);
  SchedulerOptions sched = scheduler;
  sched.workers = 1;
  ProgressView progress(stdout, false, static_cast<int>(frames.size()),
                        static_cast<int>(frames.size() - to_render.size()));
  SchedulerResult result;
  if (!to_render.empty()) result = schedule_frames(job, to_render, sched, journal, progress);
  progress.finish();
  journal.append(JournalEvent::kTaskFinished, {{"submission", token},
                                               {"task", task},
                                               {"rendered", result.done},
                                               {"failed", result.failed},
                                               {"interrupted", result.interrupted}});
  if (result.interrupted) return static_cast<int>(ExitCode::kInterrupted);
  return result.failed.empty() ? 0 : static_cast<int>(ExitCode::kFramesFailed);
}

int run_slurm_finish(const std::string& job_dir, const std::string& token, bool video, bool prores) {
  const Job job = Job::open(job_dir);
  const Json sub = Json::parse(read_file(submission_path(job_dir, token)));
  const Journal journal(job.journal_path());
  clean_up_after_crashes(job);
  const std::vector<int> frames = job.frames();
  const std::vector<FrameCheck> checks = check_frames(job, frames, 0);

  // Tasks that Slurm stopped at their time limit say so in their output.
  std::map<int, int> task_of;
  const Json& chunks = sub.at("chunks");
  for (size_t t = 0; t < chunks.size(); ++t)
    for (const Json& f : chunks[t]) task_of[f.get<int>()] = static_cast<int>(t);
  std::set<int> timed_out_tasks;
  for (size_t t = 0; t < chunks.size(); ++t) {
    const std::string log = job.logs_dir() + "/slurm-" + token + "_" + std::to_string(t) + ".txt";
    if (file_exists(log) && contains(read_file(log), "DUE TO TIME LIMIT"))
      timed_out_tasks.insert(static_cast<int>(t));
  }

  Json report = {{"submission", token}, {"done", 0}, {"not_done", Json::array()}, {"why", Json::object()}};
  int done = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (checks[i].done) {
      ++done;
      continue;
    }
    const int frame = frames[i];
    report["not_done"].push_back(frame);
    const auto logs = job.attempt_logs(frame);
    std::string why = checks[i].reason;
    const auto task = task_of.find(frame);
    if (task != task_of.end() && timed_out_tasks.count(task->second))
      why = "timed out: its task reached the Slurm time limit (" + sub.value("time_limit", std::string()) +
            "), see " + job.logs_dir() + "/slurm-" + token + "_" + std::to_string(task->second) + ".txt";
    if (!logs.empty()) why += "; log " + logs.back();
    report["why"][std::to_string(frame)] = why;
  }
  report["done"] = done;
  report["timed_out_tasks"] = timed_out_tasks;
  std::printf("bulbfarm: %d of %zu frames done\n", done, frames.size());
  for (const auto& [frame, why] : report["why"].items())
    std::printf("  frame %s not done: %s\n", frame.c_str(), why.get<std::string>().c_str());
  int status = 0;
  if (report["not_done"].empty() && video) {
    try {
      const std::vector<VideoResult> videos = make_videos(job, prores, journal);
      if (!videos.empty()) report["video"] = videos.front().path;
      for (const VideoResult& v : videos)
        std::printf("bulbfarm: video %s (%d frames)\n", v.path.c_str(), v.frames);
    } catch (const Error& e) {
      report["video_error"] = e.what();
      std::printf("bulbfarm: %s\n", e.format().c_str());
      status = static_cast<int>(e.code());
    }
  }
  if (!report["not_done"].empty()) status = static_cast<int>(ExitCode::kFramesFailed);
  journal.append(JournalEvent::kSlurmFinished, report);
  publish_file(finished_path(job_dir, token), report.dump(2) + "\n");
  std::fflush(stdout);
  return status;
}

int cancel_slurm_jobs(const std::string& job_dir) {
  Job::open(job_dir);  // a clear error when DIR holds no job
  std::vector<std::string> ids;
  for (const Json& sub : submissions(job_dir))
    for (const char* key : {"array_id", "finish_id"})
      if (sub.contains(key) && sub[key].is_string() && !sub[key].get<std::string>().empty())
        ids.push_back(sub[key].get<std::string>());
  const std::set<std::string> live = live_ids(ids);
  if (live.empty()) return 0;
  std::vector<std::string> args(live.begin(), live.end());
  const ProcessResult r = run_tool(slurm_tool("scancel"), args);
  if (exit_code_of(r.status) != 0) throw slurm_error("scancel", r, SlurmOptions{});
  Journal(job_dir + "/journal.jsonl").append(JournalEvent::kSlurmCancelled, {{"ids", args}});
  return static_cast<int>(live.size());
}

std::vector<std::pair<int, std::string>> slurm_frame_states(const std::string& job_dir) {
  std::vector<std::pair<int, std::string>> out;
  if (find_on_path("squeue").empty()) return out;
  for (const Json& sub : submissions(job_dir)) {
    if (!is_submission(sub)) continue;
    const std::string id = sub.at("array_id").get<std::string>();
    if (id.empty() || file_exists(finished_path(job_dir, sub.at("token").get<std::string>()))) continue;
    const ProcessResult r = run_tool(find_on_path("squeue"), {"-h", "-r", "-j", id, "-o", "%K %T %N"});
    std::istringstream lines(r.out);
    std::string line;
    while (std::getline(lines, line)) {
      std::istringstream fields(line);
      std::string task, state, node;
      fields >> task >> state >> node;
      const int t = std::atoi(task.c_str());
      if (task.empty() || t < 0 || static_cast<size_t>(t) >= sub["chunks"].size()) continue;
      const std::string what = state == "RUNNING" ? "running on " + node : "queued (" + state + ")";
      for (const Json& f : sub["chunks"][static_cast<size_t>(t)])
        out.emplace_back(f.get<int>(), what + ", Slurm job " + id + "_" + task);
    }
  }
  return out;
}

}  // namespace bulbfarm::farm
