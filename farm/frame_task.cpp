#include "farm/frame_task.h"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "base/measure.h"
#include "farm/attempt_log.h"
#include "farm/files.h"
#include "renderer/image/image_io.h"
#include "renderer/render/build_fingerprint.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene_json.h"

namespace bulbfarm::farm {

namespace {

using Clock = std::chrono::steady_clock;

// The kernel keeps the highest RSS since the last reset of /proc/self/clear_refs ("5"), so a long-lived
// worker can report the peak of each frame rather than of its whole life.
void reset_peak_rss() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
}

uint64_t peak_rss_kb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::strtoull(line.c_str() + 6, nullptr, 10);
  return 0;
}

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

void log_line(std::FILE* log, const std::string& text) {
  if (!log) return;
  std::fprintf(log, "[%s] %s\n", utc_timestamp().c_str(), text.c_str());
  std::fflush(log);
}

void apply_fault(const Fault& fault, const FrameTaskOptions& options, std::FILE* log) {
  switch (fault.kind) {
    case Fault::kFail:
      log_line(log, "BULBFARM_FAULT: failing this attempt");
      throw failure("injected failure (BULBFARM_FAULT)");
    case Fault::kSlow:
      log_line(log, "BULBFARM_FAULT: sleeping " + std::to_string(fault.seconds) + " s");
      std::this_thread::sleep_for(std::chrono::duration<double>(fault.seconds));
      return;
    case Fault::kHang:
      log_line(log, "BULBFARM_FAULT: hanging without heartbeat");
      if (options.stop_heartbeat) options.stop_heartbeat();
      for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
    case Fault::kStall:
      log_line(log, "BULBFARM_FAULT: stalling with the heartbeat going");
      for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
    default:
      return;
  }
}

}  // namespace

Fault fault_for(const std::string& spec, int frame, int attempt) {
  std::istringstream items(spec);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item.empty()) continue;
    Fault fault;
    int fault_frame = -1, fault_attempt = 0;
    std::istringstream parts(item);
    std::string part;
    bool first = true;
    while (std::getline(parts, part, ':')) {
      const size_t eq = part.find('=');
      if (eq == std::string::npos) throw bad_input("bad BULBFARM_FAULT item '" + item + "'");
      const std::string key = part.substr(0, eq), value = part.substr(eq + 1);
      if (first) {
        if (key == "fail-frame")
          fault.kind = Fault::kFail;
        else if (key == "crash-frame")
          fault.kind = Fault::kCrash;
        else if (key == "slow-frame")
          fault.kind = Fault::kSlow;
        else if (key == "hang-frame")
          fault.kind = Fault::kHang;
        else if (key == "stall-frame")
          fault.kind = Fault::kStall;
        else
          throw bad_input("unknown BULBFARM_FAULT kind '" + key + "'",
                          "use fail-frame, crash-frame, slow-frame, hang-frame or stall-frame");
        fault_frame = std::atoi(value.c_str());
        first = false;
      } else if (key == "attempt") {
        fault_attempt = std::atoi(value.c_str());
      } else if (key == "seconds") {
        fault.seconds = std::atof(value.c_str());
      } else {
        throw bad_input("unknown BULBFARM_FAULT option '" + key + "' in '" + item + "'");
      }
    }
    if (fault_frame == frame && (fault_attempt == 0 || fault_attempt == attempt)) return fault;
  }
  return {};
}

RenderedFrame render_frame_attempt(const Job& job, int frame, int attempt, const FrameTaskOptions& options) {
  const auto start = Clock::now();
  std::FILE* log = options.log;
  const auto progress = [&](double f) {
    if (options.progress) options.progress(f);
  };
  log_line(log, "frame " + std::to_string(frame) + " attempt " + std::to_string(attempt) + " of job " +
                    job.dir() + " on " + host_name() + " pid " + std::to_string(::getpid()) + ", " +
                    std::to_string(options.threads) + " render threads");
  progress(0.0);

  const char* fault_spec = std::getenv("BULBFARM_FAULT");
  const Fault fault = fault_spec ? fault_for(fault_spec, frame, attempt) : Fault{};
  apply_fault(fault, options, log);

  check_writable(job.frames_dir(), job.frame_bytes_estimate());
  check_writable(job.records_dir(), 4096);

  reset_peak_rss();
  const std::string scene_hash = json_sha1(job.timeline().evaluate_json(frame));
  const Scene scene = job.timeline().evaluate(frame);
  log_line(log, "scene hash " + scene_hash + ", " + std::to_string(scene.output.width) + "x" +
                    std::to_string(scene.output.height) + ", " + std::to_string(scene.output.samples) +
                    " spp");

  RenderOptions render_options;
  render_options.threads = options.threads;
  render_options.progress = [&](double f) { progress(0.9 * f); };  // rendering is the first 90% of an attempt
  RenderStats stats;
  const auto render_start = Clock::now();
  Film film = render_frame(scene, frame, render_options, &stats);
  const double render_wall = seconds_since(render_start);
  log_line(log, "rendered in " + std::to_string(render_wall) + " s, " + std::to_string(stats.de_evaluations) +
                    " DE evaluations, simd " + stats.simd_target + ", precision " + stats.precision);
  progress(0.9);

  FrameRecord record;
  record.frame = frame;
  record.exr = job.exr_name(frame);
  record.png = job.png_name(frame);
  record.scene_hash = scene_hash;
  record.build = build_fingerprint(stats.simd_target, stats.precision);
  record.simd_target = stats.simd_target;
  record.precision = stats.precision;
  record.render_seconds = stats.seconds > 0 ? stats.seconds : render_wall;
  record.de_evaluations = stats.de_evaluations;
  record.attempt = attempt;
  record.attempts = failed_attempts_before(job, frame, attempt) + 1;
  record.threads = options.threads;
  record.worker_pid = static_cast<int>(::getpid());
  record.host = host_name();

  RenderedFrame rendered{std::move(film),
                         std::move(record),
                         {},
                         fault.kind == Fault::kCrash,
                         start,
                         "render " + std::to_string(render_wall)};
  rendered.meta.frame = frame;
  rendered.meta.fps = job.fps();
  rendered.meta.scene_hash = scene_hash;
  rendered.meta.build_fingerprint = rendered.record.build;
  return rendered;
}

FrameRecord publish_rendered_frame(const Job& job, RenderedFrame& rendered, const FrameTaskOptions& options) {
  std::FILE* log = options.log;
  const Film& film = rendered.film;
  FrameRecord& record = rendered.record;
  const FrameMetadata& meta = rendered.meta;
  const int frame = record.frame;
  const auto publish_start = Clock::now();
  // A failed write is an OutputError if the directory is the cause (full, read-only): the farm stops then.
  const auto publish = [&](const auto& write) {
    try {
      write();
    } catch (const OutputError&) {
      throw;
    } catch (const Error&) {
      check_writable(job.frames_dir(), job.frame_bytes_estimate());
      throw;
    }
  };
  // Where an attempt's time goes besides rendering, for the log (and the farm's overhead figures).
  std::string& timings = rendered.timings;
  auto lap_start = Clock::now();
  const auto lap = [&](const char* what) {
    timings += std::string(", ") + what + " " + std::to_string(seconds_since(lap_start));
    lap_start = Clock::now();
  };
  const ExrSettings& exr_settings = job.output().exr;
  WrittenExr written;
  publish([&] { written = write_exr(film, meta, job.exr_path(frame), exr_settings); });
  lap("exr");
  record.pixel_sha1 = written.pixel_sha1;
  record.pixel_hash_version = kPixelHashVersion;
  record.exr_seal = written.seal;
  // write_exr hashed the file's own decoded bytes, so the record describes the file, not the intention;
  // with a lossless method it also checked them against the rendered film.
  log_line(log, "published " + job.exr_path(frame) + " (pixel SHA-1 " + record.pixel_sha1 + ")");
  if (rendered.crash_before_record) {
    log_line(log, "BULBFARM_FAULT: killing this worker before the record is written");
    ::raise(SIGKILL);
  }

  record.png_written = job.output().png;
  if (record.png_written) {
    DisplayOptions display;
    display.display = job.settings().display;
    display.view = job.settings().view;
    display.exact = !uses_display_tables(job.output());
    display.lut_cache = job.cache_dir();
    publish([&] { write_png(film, display, job.png_path(frame)); });
    record.png_sha1 = file_sha1(job.png_path(frame));
    lap("png");
  } else {
    record.png.clear();
  }
  if (options.progress) options.progress(0.95);

  record.peak_rss_kb = peak_rss_kb();
  record.publish_seconds = seconds_since(publish_start);
  record.total_seconds = seconds_since(rendered.start);
  record.finished = utc_timestamp();
  publish_file(job.record_path(frame), record.to_json().dump(2) + "\n");
  lap("record");
  log_line(log, "seconds: " + timings);
  log_line(log, "published " + job.record_path(frame) + "; frame done in " +
                    std::to_string(record.total_seconds) + " s, peak RSS " +
                    std::to_string(record.peak_rss_kb) + " KiB");
  if (options.progress) options.progress(1.0);
  return record;
}

FrameRecord render_and_publish_frame(const Job& job, int frame, int attempt,
                                     const FrameTaskOptions& options) {
  RenderedFrame rendered = render_frame_attempt(job, frame, attempt, options);
  return publish_rendered_frame(job, rendered, options);
}

}  // namespace bulbfarm::farm
