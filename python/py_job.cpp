// bulbfarm.Job: a job directory driven through farm/ (run_job, run_on_slurm, job_status, verify_job,
// golden_text), the code `bulbfarm run`, `resume`, `status`, `verify` and `hashes` run.
#include <signal.h>
#include <stdio.h>

#include <filesystem>
#include <optional>
#include <thread>

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "farm/frame_range.h"
#include "farm/inspect.h"
#include "farm/job_runner.h"
#include "farm/process.h"
#include "farm/slurm.h"
#include "python/bindings.h"
#include "renderer/scene/scene_json.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm::python {
namespace {

struct JobHandle {
  std::string dir;
};

// What a FILE* receives, as a string (verify_job prints its report).
class Capture {
 public:
  Capture() : file_(::open_memstream(&text_, &size_)) {
    if (!file_) throw failure("cannot capture a report: open_memstream failed");
  }
  ~Capture() {
    if (file_) std::fclose(file_);
    std::free(text_);
  }
  std::FILE* file() { return file_; }
  std::string text() {
    std::fflush(file_);
    return std::string(text_, size_);
  }

 private:
  char* text_ = nullptr;
  size_t size_ = 0;
  std::FILE* file_;
};

farm::SlurmOptions slurm_options(const py::object& options) {
  farm::SlurmOptions s;
  if (options.is_none()) return s;
  for (const auto& [key, value] : options.cast<py::dict>()) {
    const std::string name = key.cast<std::string>();
    if (name == "partition")
      s.partition = value.cast<std::string>();
    else if (name == "max_running")
      s.max_running = value.cast<int>();
    else if (name == "time_limit")
      s.time_limit = value.cast<std::string>();
    else if (name == "mem")
      s.mem = value.cast<std::string>();
    else if (name == "chunk")
      s.chunk = value.cast<int>();
    else if (name == "sbatch_args")
      s.sbatch_args = value.cast<std::vector<std::string>>();
    else
      throw bad_input("unknown Slurm option '" + name + "'",
                      "the options are partition, max_running, time_limit, mem, chunk and sbatch_args");
  }
  if (s.max_running < 0 || s.chunk < 0)
    throw bad_input("max_running and chunk must be 0 (no limit, auto) or more");
  return s;
}

struct RunArgs {
  std::optional<int> workers;
  int threads_per_worker = 1;
  int retries = 2;
  double frame_timeout = 0, stall_timeout = 600;
  std::optional<bool> video, prores, report;
  std::string backend = "local";
  py::object slurm = py::none();
  py::object progress = py::none();
};

// One run (or resume) of the farm with the GIL released. `progress(done, failed, total)` is called with the
// GIL; an exception from it stops the run as Ctrl-C does (SIGINT, which the farm catches while it runs:
// workers stopped, temporary files swept), and is raised here once the farm has stopped.
void run_farm(farm::RunRequest request, const RunArgs& a) {
  if (a.threads_per_worker < 1)
    throw bad_input("threads_per_worker must be 1 or more, got " + std::to_string(a.threads_per_worker));
  if (a.workers && *a.workers < 1)
    throw bad_input("workers must be 1 or more, got " + std::to_string(*a.workers));
  if (a.retries < 0) throw bad_input("retries must be 0 or more, got " + std::to_string(a.retries));
  if (!(a.frame_timeout >= 0) || !(a.stall_timeout >= 0))
    throw bad_input("frame_timeout and stall_timeout must be 0 (automatic, never) or more seconds");
  if (a.backend != "local" && a.backend != "slurm")
    throw bad_input("backend must be local or slurm, got '" + a.backend + "'");
  const farm::SlurmOptions slurm = slurm_options(a.slurm);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  request.scheduler.threads_per_worker = a.threads_per_worker;
  request.scheduler.workers = a.workers.value_or(std::max(1, cores / a.threads_per_worker));
  request.scheduler.retries = a.retries;
  request.scheduler.frame_timeout = a.frame_timeout;
  request.scheduler.stall_timeout = a.stall_timeout;
  request.video = a.video;
  request.prores = a.prores;
  request.report = a.report;
  const std::string exe = farm::executable_beside_this("bulbfarm");
  if (!std::filesystem::exists(exe))
    throw failure("bulbfarm's executable is not at " + exe,
                  "build it (scripts/setup.sh) before running a job");
  request.scheduler.worker_exe = exe;

  // The farm's InterruptGuard owns SIGINT and SIGTERM while it runs, process-wide: two runs at once would
  // restore each other's handlers out of order and stop each other.
  static std::atomic<bool> running{false};
  if (running.exchange(true))
    throw bad_input("another job runs in this process", "run one job at a time per Python process");
  struct Done {
    ~Done() { running = false; }
  } done;

  PyObject *type = nullptr, *value = nullptr, *traceback = nullptr;  // the callback's exception
  if (!a.progress.is_none()) {
    const py::object callback = a.progress;
    request.on_progress = [callback, &type, &value, &traceback](int done, int failed, int total) {
      py::gil_scoped_acquire acquire;
      if (type) return;
      try {
        callback(done, failed, total);
      } catch (py::error_already_set& e) {
        e.restore();
        PyErr_Fetch(&type, &value, &traceback);
        ::raise(SIGINT);
      }
    };
  }
  // The callback's exception is the one raised, however the farm then ended: it is why the run stopped.
  auto raise_callbacks = [&] {
    if (!type) return;
    PyErr_Restore(type, value, traceback);
    throw py::error_already_set();
  };
  try {
    py::gil_scoped_release release;
    if (a.backend == "slurm")
      farm::run_on_slurm(request, slurm);
    else
      farm::run_job(request);
  } catch (const Error&) {
    raise_callbacks();
    throw;
  }
  raise_callbacks();
}

py::dict status_of(const std::string& dir) {
  std::vector<std::string> warnings;
  farm::JobStatus st;
  {
    py::gil_scoped_release release;
    st = farm::job_status(dir, &warnings);
  }
  py::dict d;
  d["dir"] = st.dir;
  d["timeline"] = st.timeline;
  d["frames"] = st.frames;
  d["frame_count"] = st.frame_count;
  d["width"] = st.width;
  d["height"] = st.height;
  d["fps"] = st.fps;
  d["files"] = st.files;
  d["output"] = st.output;
  d["done"] = st.done;
  py::list failed;
  for (const auto& f : st.failed) {
    py::dict one;
    one["frame"] = f.frame;
    one["attempts"] = f.attempts;
    one["last_log"] = f.last_log.empty() ? py::object(py::none()) : py::str(f.last_log);
    failed.append(one);
  }
  d["failed"] = failed;
  d["not_done"] = st.not_done;
  d["why_not_done"] = st.why_not_done;
  d["slurm"] = st.slurm;
  d["render_seconds"] = st.render_seconds;
  d["slowest_seconds"] = st.slowest_seconds;
  d["peak_rss_kb"] = st.peak_rss_kb;
  d["running_pid"] = st.farm_pid ? py::object(py::int_(st.farm_pid)) : py::object(py::none());
  d["videos"] = st.videos;
  d["warnings"] = warnings;
  return d;
}

constexpr const char* kRunDoc =
    "Renders the timeline's frames that are not done into the job directory, over worker processes "
    "(backend 'local') or Slurm array tasks (backend 'slurm', with slurm={'partition', 'max_running', "
    "'time_limit', 'mem', 'chunk', 'sbatch_args'}), then makes the video, as `bulbfarm run` does. "
    "workers None: cores / threads_per_worker. frames: 'A-B' or 'A-BxSTEP' (None: output.frames). video, "
    "prores, report None: what the job remembers. progress(done, failed, total) is called as frames "
    "finish or fail; an exception from it stops the run as Ctrl-C does (workers stopped, the job resumes) "
    "and is raised once the farm has stopped. Ctrl-C raises KeyboardInterrupt. Raises FramesFailed when "
    "frames failed (the rest is done). One job runs at a time in a process.";

}  // namespace

void bind_job(py::module_& m) {
  py::class_<JobHandle>(m, "Job", "A job directory: the frames, records, journal and video of a timeline.")
      .def(py::init([](const py::object& dir) { return JobHandle{path_of(dir)}; }), py::arg("dir"))
      .def_property_readonly(
          "dir", [](const JobHandle& j) { return j.dir; }, "The job directory.")
      .def(
          "run",
          [](const JobHandle& j, const py::object& timeline, std::optional<int> workers,
             int threads_per_worker, std::optional<std::string> frames, int retries, double frame_timeout,
             double stall_timeout, std::optional<bool> video, std::optional<bool> prores,
             std::optional<bool> report, std::optional<std::string> display, std::optional<std::string> view,
             const std::string& backend, const py::object& slurm, const py::object& progress) {
            farm::RunRequest request;
            if (py::isinstance<Timeline>(timeline)) {
              // A job freezes its timeline's file, so the Timeline must still be what its file holds.
              const Timeline& t = timeline.cast<const Timeline&>();
              request.timeline_path = t.file();
              if (!std::filesystem::is_regular_file(t.file()) ||
                  json_sha1(JsonDoc::parse_file(t.file()).root()) != t.content_hash())
                throw bad_input(
                    "this Timeline is not what a file holds (made from a dict or text, or its file "
                    "changed since), and a job keeps its timeline's file",
                    "write it out (json.dump(timeline.to_dict(), f)) and pass the path");
            } else {
              request.timeline_path = path_of(timeline);
            }
            request.job_dir = j.dir;
            if (frames) request.frames = farm::FrameSelection::parse(*frames);
            request.display = display;
            request.view = view;
            run_farm(request, RunArgs{workers, threads_per_worker, retries, frame_timeout, stall_timeout,
                                      video, prores, report, backend, slurm, progress});
          },
          py::arg("timeline"), py::kw_only(), py::arg("workers") = py::none(),
          py::arg("threads_per_worker") = 1, py::arg("frames") = py::none(), py::arg("retries") = 2,
          py::arg("frame_timeout") = 0.0, py::arg("stall_timeout") = 600.0, py::arg("video") = py::none(),
          py::arg("prores") = py::none(), py::arg("report") = py::none(), py::arg("display") = py::none(),
          py::arg("view") = py::none(), py::arg("backend") = "local", py::arg("slurm") = py::none(),
          py::arg("progress") = py::none(), kRunDoc)
      .def(
          "resume",
          [](const JobHandle& j, std::optional<int> workers, int threads_per_worker, int retries,
             double frame_timeout, double stall_timeout, std::optional<bool> video,
             std::optional<bool> prores, std::optional<bool> report, const std::string& backend,
             const py::object& slurm, const py::object& progress) {
            farm::RunRequest request;
            request.job_dir = j.dir;  // no timeline: the job's frozen one
            run_farm(request, RunArgs{workers, threads_per_worker, retries, frame_timeout, stall_timeout,
                                      video, prores, report, backend, slurm, progress});
          },
          py::kw_only(), py::arg("workers") = py::none(), py::arg("threads_per_worker") = 1,
          py::arg("retries") = 2, py::arg("frame_timeout") = 0.0, py::arg("stall_timeout") = 600.0,
          py::arg("video") = py::none(), py::arg("prores") = py::none(), py::arg("report") = py::none(),
          py::arg("backend") = "local", py::arg("slurm") = py::none(), py::arg("progress") = py::none(),
          "Continues the job with its frozen timeline, as `bulbfarm resume` does (the options as run's).")
      .def(
          "status", [](const JobHandle& j) { return status_of(j.dir); },
          "How the job stands, as `bulbfarm status` prints it: done (each EXR checked against its "
          "record), failed (with attempts and last log), not_done and why_not_done, running_pid, videos.")
      .def(
          "verify",
          [](const JobHandle& j, const py::object& golden, bool deep) {
            const std::string golden_path = golden.is_none() ? std::string() : path_of(golden);
            Capture out;
            try {
              py::gil_scoped_release release;
              farm::verify_job(j.dir, golden_path, out.file(), deep);
            } catch (const Error& e) {
              // The report's lines, then the CLI's summary: what `bulbfarm verify` shows before exit 3.
              if (e.code() != ExitCode::kFramesFailed) throw;
              throw Error(e.code(), out.text() + e.what(), e.hint());
            }
            return out.text();
          },
          py::arg("golden") = py::none(), py::arg("deep") = false,
          "Checks every frame's EXR against its record (and a golden hash file), as `bulbfarm verify` "
          "does; returns its report, or raises FramesFailed listing the frames that differ.")
      .def(
          "hashes",
          [](const JobHandle& j) {
            std::string text;
            {
              py::gil_scoped_release release;
              text = farm::golden_text(j.dir);
            }
            return farm::parse_golden(text, j.dir + " (hashes)");
          },
          "The job's pixel hashes, re-hashed from its EXRs: {'NAME.####.exr': SHA-1}, what `bulbfarm "
          "hashes` writes. Raises FramesFailed if a frame is not done.")
      .def("__repr__", [](const JobHandle& j) { return "<bulbfarm.Job '" + j.dir + "'>"; });
}

}  // namespace bulbfarm::python
