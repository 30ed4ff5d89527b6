// The farm's commands: run, resume, status, verify, hashes, and the hidden worker the scheduler spawns.
// Thin: every decision lives in farm/; a command returns on success and throws bulbfarm::Error otherwise.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include "app/commands.h"
#include "base/error.h"
#include "farm/files.h"
#include "farm/frame_range.h"
#include "farm/inspect.h"
#include "farm/job_runner.h"
#include "farm/slurm.h"
#include "farm/worker.h"
#include "renderer/image/image_io.h"

namespace bulbfarm::cli {

namespace {

int machine_cores() { return std::max(1u, std::thread::hardware_concurrency()); }

struct RunArgs {
  std::string timeline;
  std::string job;
  int workers = 0;  // 0: cores / threads
  int threads = 1;
  std::string frames;
  int retries = 2;
  double frame_timeout = 0;
  double heartbeat_timeout = 15;
  double stall_timeout = 600;
  std::string display, view;
  bool video = true;
  bool prores = false;
  bool report = true;
  std::string backend = "local";
  farm::SlurmOptions slurm;
  std::string chunk = "auto";
};

// Options that mean something to one backend only: given with the other, they are refused (exit 2) rather
// than silently ignored.
constexpr const char* kLocalOnly[] = {"--workers", "--heartbeat-timeout"};
constexpr const char* kSlurmOnly[] = {"--partition", "--max-running", "--time-limit",
                                      "--mem",       "--chunk",       "--sbatch-arg"};

void add_backend_options(CLI::App* cmd, RunArgs& a) {
  cmd->add_option("--backend", a.backend, "where the frames render: local (worker processes here) or slurm")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  auto slurm = [&](CLI::Option* o) { o->group("Slurm (--backend slurm)"); };
  slurm(
      cmd->add_option("--partition", a.slurm.partition, "Slurm partition (default: the cluster's default)"));
  slurm(cmd->add_option("--max-running", a.slurm.max_running,
                        "array tasks running at once (sbatch --array=...%K; default: no limit)")
            ->check(cli::kPositive));
  slurm(cmd->add_option("--time-limit", a.slurm.time_limit,
                        "per array task, sbatch --time format (e.g. 30, 1:30:00; default: the partition's)"));
  slurm(cmd->add_option("--mem", a.slurm.mem,
                        "memory per task, sbatch --mem (e.g. 2G; default: the partition's)"));
  slurm(cmd->add_option(
      "--chunk", a.chunk,
      "frames per array task, or auto: one task per CPU slot of the partition (default: auto)"));
  slurm(cmd->add_option(
      "--sbatch-arg", a.slurm.sbatch_args,
      "an argument passed to sbatch as is (repeatable; default: none), e.g. --sbatch-arg=--qos=low"));
}

// Refuses options of the other backend (exit 2) and resolves --chunk.
void check_backend_options(CLI::App* cmd, RunArgs& a) {
  const bool slurm = a.backend == "slurm";
  auto refuse = [&](const char* option) {
    if (cmd->count(option))
      throw bad_input(
          std::string(option) + " is " + (slurm ? "for --backend local" : "for --backend slurm") + " only",
          slurm ? "on Slurm, the array tasks are the workers: use --max-running and --chunk"
                : "add --backend slurm, or leave it out to render here");
  };
  if (slurm)
    for (const char* o : kLocalOnly) refuse(o);
  else
    for (const char* o : kSlurmOnly) refuse(o);
  if (a.chunk == "auto") {
    a.slurm.chunk = 0;
  } else {
    char* end = nullptr;
    const long v = std::strtol(a.chunk.c_str(), &end, 10);
    if (a.chunk.empty() || *end || v < 1 || v > 1000000)
      throw bad_input("--chunk must be a number of frames (1 or more) or auto, got '" + a.chunk + "'");
    a.slurm.chunk = static_cast<int>(v);
  }
}

// Options shared by run and resume (how the frames are computed; never what they contain).
void add_execution_options(CLI::App* cmd, RunArgs& a) {
  const int cores = machine_cores();
  cmd->add_option(
         "--workers", a.workers,
         "worker processes (default: cores / threads-per-worker, here " + std::to_string(cores) + ")")
      ->check(cli::kPositive);
  cmd->add_option("--threads-per-worker", a.threads, "render threads in each worker (default: 1)")
      ->check(cli::kPositive);
  cmd->add_option("--retries", a.retries,
                  "extra attempts for a frame that fails before it counts as failed (default: 2)")
      ->check(cli::kNonNegative);
  cmd->add_option(
         "--frame-timeout", a.frame_timeout,
         "seconds a frame attempt may take before its worker is killed and the frame retried (default 0: "
         "automatic, no limit until a frame finished, then max(600, 10 x the slowest frame))")
      ->check(cli::kNonNegative);
  cmd->add_option("--heartbeat-timeout", a.heartbeat_timeout,
                  "seconds of worker silence before it is presumed hung")
      ->check(cli::kPositive)
      ->group("");  // for tests; the default suits every machine
  cmd->add_option("--stall-timeout", a.stall_timeout,
                  "seconds a frame may go without progress (about every 2% of its tiles) before its worker "
                  "is killed and the frame retried, heartbeat or not (default: 600; 0: never)")
      ->check(cli::kNonNegative);
  // The job remembers these three: a resume makes what the run asked for unless told otherwise.
  cmd->add_flag("--video,!--no-video", a.video,
                "assemble video/NAME.mp4 (H.264) when every frame is done (default: on, or the job's last "
                "choice)");
  cmd->add_flag("--prores,!--no-prores", a.prores,
                "also write a ProRes 422 HQ master, video/NAME.mov (default: off, or the job's last choice)");
  cmd->add_flag("--report,!--no-report", a.report,
                "keep the job's page, DIR/report/index.html, current while it renders (local backend; "
                "default: on, or the job's last choice)");
}

// The deliverables are set only where the command line names them: otherwise the job's own (job.h).
farm::RunRequest to_request(const CLI::App* cmd, const RunArgs& a) {
  farm::RunRequest r;
  r.timeline_path = a.timeline;
  r.job_dir = a.job;
  r.scheduler.threads_per_worker = a.threads;
  r.scheduler.workers = a.workers > 0 ? a.workers : std::max(1, machine_cores() / a.threads);
  // Oversubscribing is allowed (a user may know better), but never silently: 1000 workers of 1000 threads on
  // 2 cores once ran 80 times slower per frame without a word (issue 27).
  if (a.backend != "slurm" && static_cast<long>(r.scheduler.workers) * a.threads > machine_cores())
    std::fprintf(
        stderr,
        "bulbfarm: warning: up to %d workers x %d threads = %ld render threads on %d cores; frames will "
        "share the cores and each take longer (the default is cores / --threads-per-worker "
        "workers)\n",
        r.scheduler.workers, a.threads, static_cast<long>(r.scheduler.workers) * a.threads, machine_cores());
  r.scheduler.retries = a.retries;
  r.scheduler.frame_timeout = a.frame_timeout;
  r.scheduler.heartbeat_timeout = a.heartbeat_timeout;
  r.scheduler.stall_timeout = a.stall_timeout;
  if (cmd->count("--video")) r.video = a.video;
  if (cmd->count("--prores")) r.prores = a.prores;
  if (cmd->count("--report")) r.report = a.report;
  r.terminal = ::isatty(1);
  return r;
}

// run: a job on this machine's worker processes (or on Slurm with --backend slurm).
void add_run_command(CLI::App& app) {
  auto run_args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand(
      "run",
      "Render a timeline's frames over local worker processes into a job directory, then make the video; "
      "run again to resume (only frames that are not done are rendered)");
  run->add_option("timeline", run_args->timeline, "timeline JSON file")->required();
  run->add_option("--job", run_args->job, "job directory (default: jobs/<timeline file stem>)");
  run->add_option("--frames", run_args->frames,
                  "frames to render: A-B or A-BxSTEP (default: the timeline's output.frames)");
  run->add_option("--display", run_args->display, "OCIO display for the PNGs (default: the config's, sRGB)");
  run->add_option("--view", run_args->view, "OCIO view for the PNGs (default: the display's, ACES SDR)");
  add_execution_options(run, *run_args);
  add_backend_options(run, *run_args);
  run->callback([run, run_args] {
    RunArgs& a = *run_args;
    check_backend_options(run, a);
    if (a.job.empty()) a.job = farm::default_job_dir(a.timeline);
    farm::RunRequest request = to_request(run, a);
    if (!a.frames.empty()) request.frames = farm::FrameSelection::parse(a.frames);
    if (run->count("--display")) request.display = a.display;
    if (run->count("--view")) request.view = a.view;
    if (a.backend == "slurm")
      farm::run_on_slurm(request, a.slurm);
    else
      farm::run_job(request);
  });
}

// submit: a job to a batch system, returning at once.
void add_submit_command(CLI::App& app) {
  auto submit_args = std::make_shared<RunArgs>();
  CLI::App* submit = app.add_subcommand(
      "submit",
      "Submit a timeline's frames that are not done to a batch system and return (prints the job ids)");
  submit->add_option("timeline", submit_args->timeline, "timeline JSON file")->required();
  submit->add_option("--job", submit_args->job, "job directory (default: jobs/<timeline file stem>)");
  submit->add_option("--frames", submit_args->frames,
                     "frames to render: A-B or A-BxSTEP (default: the timeline's output.frames)");
  add_execution_options(submit, *submit_args);
  add_backend_options(submit, *submit_args);
  submit->callback([submit, submit_args] {
    RunArgs& a = *submit_args;
    if (a.backend != "slurm")
      throw bad_input("submit hands frames to a batch system: give --backend slurm",
                      "to render on this machine, use 'bulbfarm run'");
    check_backend_options(submit, a);
    if (a.job.empty()) a.job = farm::default_job_dir(a.timeline);
    farm::RunRequest request = to_request(submit, a);
    if (!a.frames.empty()) request.frames = farm::FrameSelection::parse(a.frames);
    const farm::Submission s = farm::submit_to_slurm(request, a.slurm);
    std::printf("bulbfarm: submitted %s: array job %s (%zu task(s)), finishing job %s\n", a.job.c_str(),
                s.id.empty() ? "(none: every frame is done)" : s.id.c_str(), s.chunks.size(),
                s.finish_id.c_str());
    std::printf("  follow it with 'bulbfarm status %s'; cancel it with 'bulbfarm cancel %s'\n", a.job.c_str(),
                a.job.c_str());
  });
}

// cancel: a job's Slurm jobs.
void add_cancel_command(CLI::App& app) {
  auto cancel_dir = std::make_shared<std::string>();
  CLI::App* cancel = app.add_subcommand("cancel", "Cancel a job's Slurm jobs; finished frames are kept");
  cancel->add_option("dir", *cancel_dir, "job directory")->required();
  cancel->callback([cancel_dir] {
    const int n = farm::cancel_slurm_jobs(*cancel_dir);
    std::printf("bulbfarm: cancelled %d Slurm job(s) of %s\n", n, cancel_dir->c_str());
  });
}

// resume: a job directory's frames that are not done.
void add_resume_command(CLI::App& app) {
  auto resume_args = std::make_shared<RunArgs>();
  CLI::App* resume = app.add_subcommand(
      "resume",
      "Continue a job with its frozen timeline: render the frames that are not done, then the video");
  resume->add_option("dir", resume_args->job, "job directory")->required();
  add_execution_options(resume, *resume_args);
  add_backend_options(resume, *resume_args);
  resume->callback([resume, resume_args] {
    check_backend_options(resume, *resume_args);
    farm::RunRequest request = to_request(resume, *resume_args);
    request.timeline_path.clear();
    if (resume_args->backend == "slurm")
      farm::run_on_slurm(request, resume_args->slurm);
    else
      farm::run_job(request);
  });
}

// status: a job's progress.
void add_status_command(CLI::App& app) {
  auto status_dir = std::make_shared<std::string>();
  CLI::App* status =
      app.add_subcommand("status", "Show a job's progress: frames done, failed (with logs), not done");
  status->add_option("dir", *status_dir, "job directory")->required();
  status->callback([status_dir] { farm::print_status(*status_dir, stdout); });
}

// verify: every frame re-proven, optionally against a golden file.
void add_verify_command(CLI::App& app) {
  auto verify_dir = std::make_shared<std::string>();
  auto verify_golden = std::make_shared<std::string>();
  auto verify_deep = std::make_shared<bool>(false);
  CLI::App* verify = app.add_subcommand("verify",
                                        "Check every frame's EXR against its record (and a golden file); "
                                        "exit 3 lists the frames that differ");
  verify->add_option("dir", *verify_dir, "job directory")->required();
  verify->add_option(
      "--golden", *verify_golden,
      "golden hash file ('NAME.####.exr SHA1' lines, from 'bulbfarm hashes'; default: none, the records "
      "alone)");
  verify->add_flag("--deep", *verify_deep,
                   "decode and re-hash every EXR, even where its bytes are the ones its record names");
  verify->callback([verify_dir, verify_golden, verify_deep] {
    farm::verify_job(*verify_dir, *verify_golden, stdout, *verify_deep);
  });
}

// hashes: a job's pixel hashes as a golden file.
void add_hashes_command(CLI::App& app) {
  auto hashes_dir = std::make_shared<std::string>();
  auto hashes_out = std::make_shared<std::string>();
  CLI::App* hashes = app.add_subcommand(
      "hashes", "Write a job's golden hash file (re-hashed EXR pixels, one line per frame)");
  hashes->add_option("dir", *hashes_dir, "job directory")->required();
  hashes->add_option("--out", *hashes_out, "output file (default: standard output)");
  hashes->callback([hashes_dir, hashes_out] {
    const std::string text = farm::golden_text(*hashes_dir);
    if (hashes_out->empty()) {
      std::fputs(text.c_str(), stdout);
    } else {
      farm::publish_file(*hashes_out, text);
      std::printf("bulbfarm: wrote %s\n", hashes_out->c_str());
    }
  });
}

// slurm-task and slurm-finish (hidden): what the Slurm submission's jobs run.
void add_slurm_internal_commands(CLI::App& app) {
  struct SlurmTaskArgs {
    std::string job, submission;
    int threads = 1;
    int retries = 2;
    double frame_timeout = 0;
    bool video = true, prores = false;
  };
  auto task_args = std::make_shared<SlurmTaskArgs>();
  CLI::App* task = app.add_subcommand("slurm-task", "Render one Slurm array task's frames (internal)");
  task->group("");
  task->add_option("--job", task_args->job)->required();
  task->add_option("--submission", task_args->submission)->required();
  task->add_option("--threads", task_args->threads);
  task->add_option("--retries", task_args->retries);
  task->add_option("--frame-timeout", task_args->frame_timeout);
  task->callback([task_args] {
    farm::SchedulerOptions sched;
    sched.threads_per_worker = task_args->threads;
    sched.retries = task_args->retries;
    sched.frame_timeout = task_args->frame_timeout;
    const int status = farm::run_slurm_task(task_args->job, task_args->submission, sched);
    if (status != 0) std::exit(status);
  });
  CLI::App* finish =
      app.add_subcommand("slurm-finish", "Verify a Slurm submission's frames, make the video (internal)");
  finish->group("");
  finish->add_option("--job", task_args->job)->required();
  finish->add_option("--submission", task_args->submission)->required();
  finish->add_flag("--video,!--no-video", task_args->video);
  finish->add_flag("--prores", task_args->prores);
  finish->callback([task_args] {
    const int status =
        farm::run_slurm_finish(task_args->job, task_args->submission, task_args->video, task_args->prores);
    if (status != 0) std::exit(status);
  });
}

// worker (hidden): what the scheduler spawns, and the one-shot form a batch system can call.
void add_worker_command(CLI::App& app) {
  struct WorkerArgs {
    std::string job;
    int threads = 1;
    int frame = -1;
    int attempt = 0;
  };
  auto worker_args = std::make_shared<WorkerArgs>();
  CLI::App* worker = app.add_subcommand("worker", "Render frames for the scheduler (internal)");
  worker->group("");
  worker->add_option("--job", worker_args->job, "job directory")->required();
  worker->add_option("--threads", worker_args->threads, "render threads")->check(cli::kNonNegative);
  worker->add_option("--frame", worker_args->frame, "render this one frame and exit (one-shot mode)");
  worker->add_option("--attempt", worker_args->attempt,
                     "attempt number for the one-shot mode (default: the next)");
  worker->callback([worker_args] {
    const WorkerArgs& a = *worker_args;
    set_image_threads(a.threads);  // the scheduler sized workers x threads to the cores
    if (a.frame < 0) {
      const int status = farm::run_worker_loop(a.job, a.threads);
      if (status != 0) throw failure("worker ended with status " + std::to_string(status));
      return;
    }
    bool rendered = false;
    const farm::FrameRecord record = farm::run_worker_once(a.job, a.frame, a.threads, a.attempt, &rendered);
    if (!rendered) std::fprintf(stderr, "bulbfarm: frame %d is already done\n", a.frame);
    std::printf("%s\n", record.to_json().dump(2).c_str());
  });
}

}  // namespace

void add_farm_commands(CLI::App& app) {
  add_run_command(app);
  add_submit_command(app);
  add_cancel_command(app);
  add_resume_command(app);
  add_status_command(app);
  add_verify_command(app);
  add_hashes_command(app);
  add_slurm_internal_commands(app);
  add_worker_command(app);
}

}  // namespace bulbfarm::cli
