// The benchmark behind `bulbfarm bench` and bench/bulbfarm_bench: see benchmark.h and bench/README.md.
#include "bench/runner/benchmark.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <utility>

#include "base/build_info.h"
#include "base/error.h"
#include "base/measure.h"
#include "renderer/image/image_io.h"
#include "renderer/kernel/march_record.h"
#include "renderer/render/build_fingerprint.h"
#include "renderer/render/kernels.h"
#include "renderer/render/renderer.h"
#include "renderer/timeline/timeline.h"

extern char** environ;

namespace bulbfarm {
namespace {

// The targets of issue 3.
constexpr double kTargetSimdRatio = 6.0;
constexpr double kTargetThreadRatio = 1.85;
constexpr double kTargetCeilingShare = 0.35;
constexpr double kTargetPeakRssMb = 200.0;

struct Run {
  RenderStats stats;
  std::string pixel_hash;
};

Run render_once(const Scene& scene, int frame, const std::string& simd, int threads, bool hash = false,
                bool time_march = false) {
  Run r;
  RenderOptions options{threads, simd};
  options.time_primary_march = time_march;
  const Film film = render_frame(scene, frame, options, &r.stats);
  if (hash) r.pixel_hash = film_pixel_hash(film);
  return r;
}

// The counters are a pure function of the scene and target, so one run's counts stand for all; the times
// (frame and primary-march thread time) are medians over the repetitions.
Json render_figures(const RenderStats& s, double seconds, double march_thread_seconds, double pixels,
                    double ceiling_all, double ceiling_one) {
  const double primary_per_s = s.primary_de_iterations / seconds;
  // Per thread while marching: compared with the one-thread ceiling (the march time is summed over threads).
  const double marching_per_s = march_thread_seconds > 0 ? s.primary_de_iterations / march_thread_seconds : 0;
  return {{"seconds", seconds},
          {"mpix_per_s", pixels / seconds / 1e6},
          {"rays", s.rays},
          {"de_evaluations", s.de_evaluations},
          {"de_iterations", s.de_iterations},
          {"primary_de_iterations", s.primary_de_iterations},
          {"lane_slots", s.lane_slots},
          {"de_evaluations_per_s", s.de_evaluations / seconds},
          {"de_iterations_per_s", s.de_iterations / seconds},
          {"de_iterations_per_evaluation",
           s.de_evaluations ? static_cast<double>(s.de_iterations) / s.de_evaluations : 0.0},
          {"primary_de_iterations_per_s", primary_per_s},
          {"lane_utilisation", s.lane_slots ? static_cast<double>(s.de_evaluations) / s.lane_slots : 0.0},
          {"share_of_ceiling", ceiling_all > 0 ? primary_per_s / ceiling_all : 0.0},
          {"primary_march_thread_seconds", march_thread_seconds},
          {"marching_de_iterations_per_s_per_thread", marching_per_s},
          {"marching_share_of_ceiling", ceiling_one > 0 ? marching_per_s / ceiling_one : 0.0}};
}

struct ChildResult {
  int exit_code = -1;
  double max_rss_mb = 0;
  double seconds = 0;
  std::string error_output;
};

// Runs exe with args as a child (stdout to /dev/null, stderr to a file) and reads its peak RSS from wait4:
// the child's own figure, untouched by the benchmark's allocations.
ChildResult run_child(const std::string& exe, const std::vector<std::string>& args,
                      const std::string& err_path) {
  std::vector<std::string> argv_store{exe};
  argv_store.insert(argv_store.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_store) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw failure("cannot start '" + exe + "' for the peak-RSS render: " + std::strerror(rc),
                  "pass the bulbfarm binary with --bulbfarm PATH");
  int status = 0;
  struct rusage usage {};
  while (wait4(pid, &status, 0, &usage) < 0) {
    if (errno != EINTR) throw failure(std::string("wait4 failed: ") + std::strerror(errno));
  }
  ChildResult r;
  r.seconds = seconds_since(start);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.max_rss_mb = usage.ru_maxrss / 1024.0;  // Linux reports kilobytes
  std::ifstream err(err_path);
  std::stringstream ss;
  ss << err.rdbuf();
  r.error_output = ss.str();
  return r;
}

// 6.21x, 37%, 84.2 MB
std::string shown(double v, const std::string& unit) {
  char buf[64];
  if (unit == "share")
    std::snprintf(buf, sizeof buf, "%.1f%%", 100 * v);
  else if (unit == "x")
    std::snprintf(buf, sizeof buf, "%.2fx", v);
  else
    std::snprintf(buf, sizeof buf, "%.1f %s", v, unit.c_str());
  return buf;
}

// Points for timing the DE alone, in the precision of the frame being measured.
class DePoints {
 public:
  // Takes the coordinates over: a double frame keeps them, a float frame converts them and lets them go.
  DePoints(std::vector<double> x, std::vector<double> y, std::vector<double> z, bool double_precision)
      : double_(double_precision) {
    if (double_) {
      d64_.resize(x.size());
      x64_ = std::move(x);
      y64_ = std::move(y);
      z64_ = std::move(z);
    } else {
      d32_.resize(x.size());
      x32_.assign(x.begin(), x.end());
      y32_.assign(y.begin(), y.end());
      z32_.assign(z.begin(), z.end());
    }
  }
  size_t size() const { return double_ ? x64_.size() : x32_.size(); }
  // Seconds for one evaluation of every point by the kernel's DE.
  double time(const KernelEntry& k, const KernelScene& ks) const {
    const auto t0 = std::chrono::steady_clock::now();
    if (double_)
      k.de_f64(ks, x64_.data(), y64_.data(), z64_.data(), size(), d64_.data());
    else
      k.de_f32(ks, x32_.data(), y32_.data(), z32_.data(), size(), d32_.data());
    return seconds_since(t0);
  }

 private:
  bool double_;
  std::vector<float> x32_, y32_, z32_;
  std::vector<double> x64_, y64_, z64_;
  mutable std::vector<float> d32_;
  mutable std::vector<double> d64_;
};

Json target_entry(const std::string& name, double value, const std::string& op, double target,
                  const std::string& unit) {
  const bool pass = op == ">=" ? value >= target : value <= target;
  return {{"name", name}, {"value", value}, {"op", op}, {"target", target}, {"unit", unit}, {"pass", pass}};
}

}  // namespace

namespace {

// The peak RSS of a big render with passes to EXR, in a child process. Measured before this process grows:
// Linux carries the parent's peak RSS into a posix_spawn (vfork + exec) child's ru_maxrss, so the figure
// is max(child, parent so far); the parent's own peak is reported beside it.
Json measure_peak_rss(const BenchOptions& opt, const std::string& scene_path, int frame, const Scene& scene) {
  const int w = opt.quick ? scene.output.width : opt.rss_width;
  const int h = opt.quick ? scene.output.height : opt.rss_height;
  if (opt.progress)
    opt.progress("peak RSS: child render " + std::to_string(w) + "x" + std::to_string(h) + " to EXR");
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("bulbfarm-bench-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string out = (dir / "peak_rss.exr").string();
  const std::vector<std::string> args{
      "render",          scene_path, "--frame",         std::to_string(frame), "--width",
      std::to_string(w), "--height", std::to_string(h), "--samples",           "1",
      "--out",           out};
  ChildResult child;
  try {
    child = run_child(opt.render_exe, args, (dir / "stderr.txt").string());
  } catch (...) {
    std::error_code ec;
    fs::remove_all(dir, ec);
    throw;
  }
  const bool wrote = fs::exists(out) && fs::file_size(out) > 0;
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (child.exit_code != 0 || !wrote)
    throw failure(
        "the peak-RSS render failed (exit " + std::to_string(child.exit_code) + "): " + child.error_output,
        "command: " + opt.render_exe + " render " + scene_path + " ...");
  std::string command = opt.render_exe;
  for (const auto& a : args) command += " " + a;
  struct rusage self {};
  getrusage(RUSAGE_SELF, &self);
  return {{"width", w},
          {"height", h},
          {"megabytes", child.max_rss_mb},
          {"parent_peak_megabytes", self.ru_maxrss / 1024.0},
          {"seconds", child.seconds},
          {"command", command}};
}

// Every SIMD target against scalar, one thread, same scene; rounds alternate scalar and the targets. Sets
// `scalar_seconds` to the scalar kernel's median.
Json simd_against_scalar(const Scene& scene, int frame, int reps, double* scalar_seconds) {
  const auto& entries = kernel_entries();
  std::vector<std::vector<double>> target_s(entries.size());
  std::vector<std::vector<double>> target_ratio(entries.size());
  std::vector<std::string> hashes(entries.size());
  const size_t scalar_index = entries.size() - 1;
  for (int r = 0; r < reps; ++r) {
    std::vector<double> seconds(entries.size());
    for (size_t i = entries.size(); i-- > 0;) {  // scalar first, then narrow to wide
      const Run run = render_once(scene, frame, entries[i].name, 1, r == 0);
      seconds[i] = run.stats.seconds;
      target_s[i].push_back(run.stats.seconds);
      if (r == 0) hashes[i] = run.pixel_hash;
    }
    for (size_t i = 0; i < entries.size(); ++i) target_ratio[i].push_back(seconds[scalar_index] / seconds[i]);
  }
  *scalar_seconds = median(target_s[scalar_index]);
  Json simd = Json::array();
  for (size_t i = 0; i + 1 < entries.size(); ++i)
    simd.push_back({{"target", entries[i].name},
                    {"lanes_f32", entries[i].lanes_f32},
                    {"seconds", median(target_s[i])},
                    {"ratio", median(target_ratio[i])},
                    {"identical_pixels", hashes[i] == hashes[scalar_index]}});
  return simd;
}

// The DE kernel alone: the best target's power-8 DE at points inside the set, so every lane runs all 12
// iterations; one thread. The rate marching could approach if every lane of every DE call iterated.
Json de_kernel_alone(const KernelEntry& best_kernel, bool quick, int reps, bool double_frame,
                     double ceiling_one) {
  constexpr int kIterations = 12;
  Scene bulb_only;
  Object o;
  o.type = "mandelbulb";
  o.node = ShapeParams{make_fractal(Mandelbulb{}, kIterations)};
  bulb_only.objects.push_back(o);
  const KernelScene ks = build_kernel_scene(bulb_only);
  const size_t n = quick ? 4096 : 1u << 16;
  std::vector<double> x(n), y(n), z(n);
  for (size_t i = 0; i < n; ++i) {  // a spiral over the sphere of radius 0.5: inside, never escaping
    const double u = (i + 0.5) / n, phi = 2.399963229728653 * i;
    const double zz = 1 - 2 * u, rho = std::sqrt(1 - zz * zz);
    x[i] = 0.5 * rho * std::cos(phi);
    y[i] = 0.5 * rho * std::sin(phi);
    z[i] = 0.5 * zz;
  }
  const DePoints points(std::move(x), std::move(y), std::move(z), double_frame);
  std::vector<double> seconds;
  for (int r = 0; r < std::max(3, reps); ++r) seconds.push_back(points.time(best_kernel, ks));
  const double per_s = n * kIterations / median(seconds);
  return {{"iterations", kIterations},
          {"points", n},
          {"ns_per_point", median(seconds) / n * 1e9},
          {"iterations_per_s_1_thread", per_s},
          {"share_of_ceiling", ceiling_one > 0 ? per_s / ceiling_one : 0.0}};
}

// One vs two threads on the best target, alternated. A round takes about 0.2 s and one disturbed round
// moves a median of three, so this figure gets at least nine rounds; with the spread of the rounds,
// because it moves with whether the shared machine gives a second core, and the FMA kernel's own scaling
// in the same run, its upper bound.
Json thread_scaling(const Scene& scene, int frame, const std::string& best, int rounds, double fma_scaling) {
  std::vector<double> one_s, two_s, thread_ratio;
  for (int r = 0; r < rounds; ++r) {
    const double a = render_once(scene, frame, best, 1).stats.seconds;
    const double b = render_once(scene, frame, best, 2).stats.seconds;
    one_s.push_back(a);
    two_s.push_back(b);
    thread_ratio.push_back(a / b);
  }
  const auto [ratio_min, ratio_max] = std::minmax_element(thread_ratio.begin(), thread_ratio.end());
  return {{"seconds_1_thread", median(one_s)}, {"seconds_2_threads", median(two_s)},
          {"ratio", median(thread_ratio)},     {"ratio_min", *ratio_min},
          {"ratio_max", *ratio_max},           {"rounds", rounds},
          {"fma_ratio", fma_scaling}};
}

}  // namespace

Json run_benchmark(const BenchOptions& opt) {
  auto say = [&](const std::string& line) {
    if (opt.progress) opt.progress(line);
  };
  const std::string scene_path =
      opt.scene_path.empty() ? std::string(BULBFARM_SOURCE_DIR) + "/timelines/still.json" : opt.scene_path;
  const Timeline timeline = Timeline::load(scene_path);
  const int frame = opt.frame >= 0 ? opt.frame : timeline.first_frame();
  Scene scene = timeline.evaluate(frame);
  if (opt.width > 0) scene.output.width = opt.width;
  if (opt.height > 0) scene.output.height = opt.height;
  scene.output.samples = 1;  // the figures are per primary ray
  // Deep zoom frames trace in double (or mixed, float lanes): the ceiling, the DE kernel and the march
  // replay follow the frame's lanes.
  const bool double_frame = frame_precision(scene) == "double";
  const int reps = opt.quick ? 1 : std::max(1, opt.repetitions);
  const int all_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const double pixels = static_cast<double>(scene.output.width) * scene.output.height;

  // Primary rays only: no AO, no shadow rays. Refinement and the 6 normal evaluations remain (cheap).
  Scene primary_only = scene;
  primary_only.render.ao_samples = 0;
  for (Light& l : primary_only.lights) l.shadows = false;

  // 0. Peak RSS first, before this process grows (measure_peak_rss).
  const Json rss = opt.render_exe.empty() ? Json(nullptr) : measure_peak_rss(opt, scene_path, frame, scene);

  const std::string best = best_simd_target();
  const KernelEntry& best_kernel = find_kernel(best);
  // The ceiling runs on the same instruction set ("AVX3x2" is two AVX3 vectors in lockstep).
  const std::string& isa = best_kernel.isa;

  // FMA rounds: calibrated on one thread so a ceiling run lasts about 0.1 s (quick: 5 ms).
  uint64_t rounds = 1u << 18;
  {
    const FmaMeasurement probe = measure_fma(isa, 1, rounds, double_frame);
    const double want = opt.quick ? 0.005 : 0.1;
    rounds = std::max<uint64_t>(1024, static_cast<uint64_t>(rounds * want / std::max(probe.seconds, 1e-6)));
  }

  // Warm-up, untimed: the thread pool, first-touch page faults, each target's first use.
  {
    Scene tiny = scene;
    tiny.output.width = std::min(tiny.output.width, 64);
    tiny.output.height = std::min(tiny.output.height, 36);
    for (const KernelEntry& e : kernel_entries()) render_once(tiny, frame, e.name, 1);
    if (!opt.quick) render_once(scene, frame, best, all_threads);
  }

  // The points the primary march evaluates (active lanes of its DE calls in march order: all of them, or an
  // even sample of whole calls when there are more than max_march_points), recorded from a one-thread
  // primary-only render. Replayed through the same DE in whole vectors of independent calls with no steps
  // between them, in the loop below. A march of those points does that DE work plus the steps, and must
  // wait for each distance before its next call: in practice it cannot be faster, so that replay's share
  // of the ceiling bounds what this march reaches on this frame.
  MarchRecord march;
  march.capacity = opt.max_march_points;
  for (auto* v : {&march.x, &march.y, &march.z}) v->reserve(march.capacity + 64);  // + one packet step
  {
    RenderOptions record{1, best};
    record.record_primary_march = &march;
    render_frame(primary_only, frame, record);
  }
  const KernelScene primary_kernel_scene = frame_kernel_scene(primary_only);  // the points' frame
  const bool whole_march = march.stride == 1;
  const uint64_t march_iterations = march.iterations();
  const DePoints march_points(std::move(march.x), std::move(march.y), std::move(march.z), double_frame);
  auto replay_march = [&] { return march_points.time(best_kernel, primary_kernel_scene); };

  // 1. Full shading and primary-only at all threads, with both ceilings and the march replay, alternated.
  say("render " + std::to_string(scene.output.width) + "x" + std::to_string(scene.output.height) + " on " +
      best + ", " + std::to_string(all_threads) +
      " threads, full shading and primary-only, + FMA ceiling and march replay, x" + std::to_string(reps));
  std::vector<double> full_s, primary_s, full_march_s, primary_march_s, fma_all, fma_one, replay_s;
  RenderStats full_stats, primary_stats;
  std::string fma_target;
  size_t fma_lanes = 0;
  for (int r = 0; r < reps; ++r) {
    const Run full = render_once(scene, frame, best, all_threads, false, true);
    const Run prim = render_once(primary_only, frame, best, all_threads, false, true);
    const FmaMeasurement all = measure_fma(isa, all_threads, rounds, double_frame);
    const FmaMeasurement one = measure_fma(isa, 1, rounds, double_frame);
    for (int i = 0; i < 3 && march_points.size() > 0; ++i) replay_s.push_back(replay_march());
    full_stats = full.stats;
    primary_stats = prim.stats;
    full_s.push_back(full.stats.seconds);
    primary_s.push_back(prim.stats.seconds);
    full_march_s.push_back(full.stats.primary_march_seconds);
    primary_march_s.push_back(prim.stats.primary_march_seconds);
    fma_all.push_back(all.flops_per_second);
    fma_one.push_back(one.flops_per_second);
    fma_target = all.target;
    fma_lanes = all.lanes;
  }
  const double flops_all = median(fma_all), flops_one = median(fma_one);
  // How much of a second core the machine actually gave us meanwhile (shared machine): the FMA kernel's own
  // 2-vs-1 scaling, measured in the same run, is the upper bound for the render's.
  std::vector<double> fma_ratios;
  for (size_t i = 0; i < fma_all.size(); ++i) fma_ratios.push_back(fma_all[i] / fma_one[i]);
  const double fma_scaling = median(fma_ratios);
  const double ceiling_all = flops_all / kFlopsPerBulbIteration;
  const double ceiling_one = flops_one / kFlopsPerBulbIteration;

  Json march_bound = nullptr;
  if (!replay_s.empty()) {
    // The fastest replay, not the median: this is a bound, so its best case is the one that counts.
    const double fastest = *std::min_element(replay_s.begin(), replay_s.end());
    const double per_s = march_iterations / fastest;
    const double points = static_cast<double>(march_points.size());
    march_bound = {{"points", march_points.size()},
                   {"all_points", whole_march},
                   {"iterations", march_iterations},
                   {"iterations_per_point", march_iterations / points},
                   {"ns_per_point", fastest / points * 1e9},
                   {"replays", replay_s.size()},
                   {"iterations_per_s_1_thread", per_s},
                   {"share_of_ceiling", ceiling_one > 0 ? per_s / ceiling_one : 0.0}};
  }

  // 2. Every SIMD target against scalar, one thread.
  say("SIMD vs scalar, 1 thread, x" + std::to_string(reps));
  double scalar_seconds = 0;
  const Json simd = simd_against_scalar(scene, frame, reps, &scalar_seconds);

  // 2b. The DE kernel alone.
  say("DE kernel alone on " + best + ", 1 thread");
  const Json de_kernel = de_kernel_alone(best_kernel, opt.quick, reps, double_frame, ceiling_one);

  // 3. One vs two threads on the best target.
  const int thread_rounds = opt.quick ? 1 : std::max(reps, 9);
  say("1 vs 2 threads on " + best + ", x" + std::to_string(thread_rounds));
  const Json threads = thread_scaling(scene, frame, best, thread_rounds, fma_scaling);

  Json report;
  report["version"] = version();
  report["build"] = build_fingerprint(best, full_stats.precision);
  report["scene"] = scene_path;
  report["frame"] = frame;
  report["width"] = scene.output.width;
  report["height"] = scene.output.height;
  report["samples"] = 1;
  report["simd_target"] = best;
  report["lanes_f32"] = best_kernel.lanes_f32;
  report["lanes_f64"] = best_kernel.lanes_f64;
  report["precision"] = full_stats.precision;
  report["threads"] = all_threads;
  report["repetitions"] = reps;
  report["quick"] = opt.quick;
  report["flops_per_de_iteration"] = kFlopsPerBulbIteration;
  report["render"] =
      render_figures(full_stats, median(full_s), median(full_march_s), pixels, ceiling_all, ceiling_one);
  report["primary_only"] = render_figures(primary_stats, median(primary_s), median(primary_march_s), pixels,
                                          ceiling_all, ceiling_one);
  report["ceiling"] = {{"target", fma_target},
                       {"precision", double_frame ? "double" : "float"},
                       {"lanes", fma_lanes},
                       {"rounds", rounds},
                       {"chains", 12},
                       {"threads", all_threads},
                       {"flops_per_s_1_thread", flops_one},
                       {"flops_per_s_all_threads", flops_all},
                       {"de_iterations_per_s_1_thread", ceiling_one},
                       {"de_iterations_per_s_all_threads", ceiling_all}};
  report["simd_vs_scalar"] = {{"threads", 1}, {"scalar_seconds", scalar_seconds}, {"targets", simd}};
  report["thread_scaling"] = threads;
  report["de_kernel"] = de_kernel;
  report["march_bound"] = march_bound;
  report["peak_rss"] = rss;

  Json targets = Json::array();
  if (!simd.empty())
    targets.push_back(target_entry("SIMD/scalar (" + best + ", 1 thread)", simd[0]["ratio"].get<double>(),
                                   ">=", kTargetSimdRatio, "x"));
  targets.push_back(
      target_entry("2 threads / 1 thread", threads["ratio"].get<double>(), ">=", kTargetThreadRatio, "x"));
  targets.push_back(target_entry("DE iterations/s marching primary rays / ceiling",
                                 report["primary_only"]["marching_share_of_ceiling"].get<double>(),
                                 ">=", kTargetCeilingShare, "share"));
  if (!rss.is_null())
    targets.push_back(target_entry("peak RSS " + std::to_string(rss["width"].get<int>()) + "x" +
                                       std::to_string(rss["height"].get<int>()) + " EXR with passes",
                                   rss["megabytes"].get<double>(), "<=", kTargetPeakRssMb, "MB"));
  report["targets"] = targets;
  return report;
}

std::string format_benchmark(const Json& j) {
  std::string out;
  char line[512];
  auto add = [&](const char* fmt, auto... args) {
    if constexpr (sizeof...(args) == 0) {
      out += fmt;  // no conversions: not a format at all (and Clang's -Wformat-security agrees)
    } else {
      std::snprintf(line, sizeof line, fmt, args...);
      out += line;
    }
  };
  add("bulbfarm bench %s: %s, frame %d\n", j["version"].get<std::string>().c_str(),
      j["scene"].get<std::string>().c_str(), j["frame"].get<int>());
  const std::string precision = j["precision"].get<std::string>();
  add("  %dx%d, 1 spp, %s (%d %s lanes), %d threads; times are the median of %d\n", j["width"].get<int>(),
      j["height"].get<int>(), j["simd_target"].get<std::string>().c_str(),
      j[precision == "double" ? "lanes_f64" : "lanes_f32"].get<int>(), precision.c_str(),
      j["threads"].get<int>(), j["repetitions"].get<int>());
  const Json& c = j["ceiling"];
  for (const char* which : {"render", "primary_only"}) {
    const Json& r = j[which];
    add("%s\n", std::string(which) == "render" ? "Full shading (AO, shadow rays), all threads:"
                                               : "Primary rays only (AO off, shadows off), all threads:");
    add("  %-44s %.3f s, %.2f Mpix/s\n", "time, throughput", r["seconds"].get<double>(),
        r["mpix_per_s"].get<double>());
    add("  %-44s %.3g\n", "DE evaluations/s (all rays)", r["de_evaluations_per_s"].get<double>());
    add("  %-44s %.3g (%.2f per evaluation)\n", "DE iterations/s (all rays)",
        r["de_iterations_per_s"].get<double>(), r["de_iterations_per_evaluation"].get<double>());
    add("  %-44s %.3g = %.1f%% of ceiling (over the whole frame time)\n",
        "useful primary-ray DE iterations/s", r["primary_de_iterations_per_s"].get<double>(),
        100 * r["share_of_ceiling"].get<double>());
    add("  %-44s %.3g per thread = %.1f%% of ceiling (%.3f thread-s marching)\n",
        "  while marching primary rays", r["marching_de_iterations_per_s_per_thread"].get<double>(),
        100 * r["marching_share_of_ceiling"].get<double>(), r["primary_march_thread_seconds"].get<double>());
    add("  %-44s %.1f%%\n", "SIMD lane utilisation (evaluations/slots)",
        100 * r["lane_utilisation"].get<double>());
  }
  add("FMA ceiling (%s, %d %s lanes, 12 chains): %.1f GFLOP/s on 1 thread, %.1f GFLOP/s on %d threads\n",
      c["target"].get<std::string>().c_str(), c["lanes"].get<int>(),
      c["precision"].get<std::string>().c_str(), c["flops_per_s_1_thread"].get<double>() / 1e9,
      c["flops_per_s_all_threads"].get<double>() / 1e9, c["threads"].get<int>());
  add("  = %.3g / %.3g DE iterations/s (%d flops per power-8 iteration, FMA = 2 flops)\n",
      c["de_iterations_per_s_1_thread"].get<double>(), c["de_iterations_per_s_all_threads"].get<double>(),
      j["flops_per_de_iteration"].get<int>());
  const Json& sv = j["simd_vs_scalar"];
  add("SIMD vs scalar, 1 thread (scalar %.3f s):\n", sv["scalar_seconds"].get<double>());
  for (const Json& t : sv["targets"])
    add("  %-8s %2d lanes  %.3f s  %5.2fx  pixels %s\n", t["target"].get<std::string>().c_str(),
        t["lanes_f32"].get<int>(), t["seconds"].get<double>(), t["ratio"].get<double>(),
        t["identical_pixels"].get<bool>() ? "identical to scalar" : "DIFFER from scalar");
  const Json& dk = j["de_kernel"];
  add("DE kernel alone (%s, %s, 1 thread, every lane iterating %d times): %.2f ns per point, %.3g "
      "iterations/s = %.1f%% of ceiling\n",
      j["simd_target"].get<std::string>().c_str(), j["precision"].get<std::string>().c_str(),
      dk["iterations"].get<int>(), dk["ns_per_point"].get<double>(),
      dk["iterations_per_s_1_thread"].get<double>(), 100 * dk["share_of_ceiling"].get<double>());
  const Json& mb = j["march_bound"];
  if (!mb.is_null())
    add("DE alone on the primary march's own points (%.3g points%s, %.2f iterations each, dense vectors, "
        "independent calls, 1 thread): %.2f ns per point, %.3g iterations/s = %.1f%% of ceiling: in "
        "practice the most this march can reach on this frame\n",
        mb["points"].get<double>(), mb["all_points"].get<bool>() ? "" : " sampled evenly from the march",
        mb["iterations_per_point"].get<double>(), mb["ns_per_point"].get<double>(),
        mb["iterations_per_s_1_thread"].get<double>(), 100 * mb["share_of_ceiling"].get<double>());
  const Json& ts = j["thread_scaling"];
  add("Threads: 1 thread %.3f s, 2 threads %.3f s: %.2fx (median of rounds: %d, %.2fx-%.2fx; FMA kernel, "
      "same run: %.2fx on %d threads)\n",
      ts["seconds_1_thread"].get<double>(), ts["seconds_2_threads"].get<double>(), ts["ratio"].get<double>(),
      ts["rounds"].get<int>(), ts["ratio_min"].get<double>(), ts["ratio_max"].get<double>(),
      ts["fma_ratio"].get<double>(), j["threads"].get<int>());
  if (j["peak_rss"].is_null()) {
    add("Peak RSS: skipped (no bulbfarm binary to run as a child)\n");
  } else {
    const Json& r = j["peak_rss"];
    add("Peak RSS of a %dx%d render with passes to EXR (child process): %.1f MB (this process at the "
        "time: %.1f MB)\n",
        r["width"].get<int>(), r["height"].get<int>(), r["megabytes"].get<double>(),
        r["parent_peak_megabytes"].get<double>());
  }
  add("Targets:\n");
  for (const Json& t : j["targets"]) {
    const std::string unit = t["unit"].get<std::string>();
    add("  %-52s %9s  %s %-7s %s\n", t["name"].get<std::string>().c_str(),
        shown(t["value"].get<double>(), unit).c_str(), t["op"].get<std::string>().c_str(),
        shown(t["target"].get<double>(), unit).c_str(), t["pass"].get<bool>() ? "PASS" : "MISS");
  }
  add("  (>= 25x faster than Mandelbulber2: run bench/mandelbulber2.sh)\n");
  return out;
}

}  // namespace bulbfarm
