// `bulbfarm bench --proxies` (issue 13): every example timeline rendered with render.proxies off, bounds and
// auto in one process, alternated (off bounds auto, off bounds auto, ...) and reduced by the median, so that
// the ratios do not drift with the shared machine; then Embree's query time per ray, and the BVH against
// testing every root for scenes of 16 to 1024 spheres, which is where RenderOptions::proxy_bvh_min_roots
// comes from.
#include <algorithm>
#include <array>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "base/error.h"
#include "base/measure.h"
#include "bench/runner/benchmark.h"
#include "renderer/proxies/proxy_bvh.h"
#include "renderer/render/kernels.h"
#include "renderer/render/renderer.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kTargetManyObjects = 4.0;      // julia-field: auto / off
constexpr double kTargetMandelboxFlight = 1.3;  // mandelbox-flight: auto / off

// (max - min) / median: how far one run of a configuration strays from another.
double spread_of(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return (*hi - *lo) / median(v);
}

struct Measured {
  std::vector<double> seconds;
  RenderStats stats;              // of the last run: counters are a pure function of the scene
  double cell_build_seconds = 0;  // of the run that built the shells (later runs find them cached)
  size_t cell_shells_built = 0;
};

Json figures_of(const Measured& m) {
  const double samples = static_cast<double>(m.stats.rays);
  return {{"proxies", m.stats.proxies},
          {"seconds", median(m.seconds)},
          {"spread", spread_of(m.seconds)},
          {"de_calls_per_sample", m.stats.de_evaluations / samples},
          {"object_evaluations_per_sample", m.stats.object_evaluations / samples},
          {"bvh", m.stats.proxy_bvh},
          {"bvh_build_seconds", m.stats.proxy_build_seconds},
          {"cell_roots", m.stats.cell_roots},
          {"cells", m.stats.cells},
          {"cell_bytes", m.stats.cell_bytes},
          {"cell_shells_built", m.cell_shells_built},
          {"cell_build_seconds", m.cell_build_seconds}};
}

// The four modes' figures (measure_modes' order) and each mode's speed-up over off, added to `entry`.
Json with_modes(Json entry, const std::array<Measured, 4>& m) {
  const double off = median(m[0].seconds);
  entry["off"] = figures_of(m[0]);
  entry["bounds"] = figures_of(m[1]);
  entry["cells"] = figures_of(m[2]);
  entry["auto"] = figures_of(m[3]);
  entry["bounds_speedup"] = off / median(m[1].seconds);
  entry["cells_speedup"] = off / median(m[2].seconds);
  entry["auto_speedup"] = off / median(m[3].seconds);
  return entry;
}

// The scene with render.proxies off, bounds, cells and auto (in that order), alternated for `reps` rounds.
std::array<Measured, 4> measure_modes(Scene scene, int reps, int threads) {
  const Proxies modes[] = {Proxies::kOff, Proxies::kBounds, Proxies::kCells, Proxies::kAuto};
  std::array<Measured, 4> m;
  for (int rep = 0; rep < reps; ++rep)
    for (int i = 0; i < 4; ++i) {
      scene.render.proxies = modes[i];
      RenderStats stats;
      render_frame(scene, 0, RenderOptions{threads}, &stats);
      m[i].seconds.push_back(stats.seconds);
      m[i].stats = stats;
      m[i].cell_shells_built += stats.cell_shells_built;
      m[i].cell_build_seconds += stats.cell_build_seconds;
    }
  return m;
}

// Seconds per ray of Embree's query for the frame's primary rays through pixel centres (one thread), and
// the BVH's build time and memory.
Json embree_query_figures(Scene scene) {
  scene.render.proxies = Proxies::kBounds;  // the proxies as a frame with them has them
  const KernelScene ks = build_kernel_scene(scene);
  const Vec3d& eye = scene.camera.position;
  const size_t before = embree_bytes_in_use();
  const auto build_start = std::chrono::steady_clock::now();
  const ProxyBvh bvh(root_proxies(ks),
                     std::sqrt(eye.x * eye.x + eye.y * eye.y + eye.z * eye.z) + ks.settings.max_distance);
  const double build = seconds_since(build_start);
  const size_t bytes = embree_bytes_in_use() - before;
  std::vector<uint32_t> met;
  const float origin[3] = {static_cast<float>(scene.camera.position.x),
                           static_cast<float>(scene.camera.position.y),
                           static_cast<float>(scene.camera.position.z)};
  // Directions first: pixel_direction builds the frame's camera each call.
  std::vector<float> dirs;
  for (int y = 0; y < scene.output.height; y += 2)
    for (int x = 0; x < scene.output.width; x += 2) {
      const Vec3d d = pixel_direction(scene, x + 0.5, y + 0.5);
      dirs.insert(dirs.end(), {static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z)});
    }
  const size_t rays = dirs.size() / 3;
  size_t found = 0;
  const auto start = std::chrono::steady_clock::now();
  for (size_t i = 0; i < rays; ++i) {
    met.clear();
    bvh.query(origin, &dirs[3 * i], static_cast<float>(ks.settings.max_distance), &met);
    found += met.size();
  }
  const double query = seconds_since(start);
  return {{"roots", ks.roots.size()},
          {"bvh_build_seconds", build},
          {"bvh_bytes", bytes},
          {"query_ns_per_ray", 1e9 * query / rays},
          {"roots_per_ray", static_cast<double>(found) / rays}};
}

Scene spheres(size_t n, int width, int height) {
  Scene s;
  s.source = "spheres-" + std::to_string(n);
  s.output.width = width;
  s.output.height = height;
  s.camera.position = {0, -3.2, 1.6};
  s.camera.target = {0, 0, 0};
  s.camera.up = {0, 0, 1};
  s.render.max_distance = Length::world(20);
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double pitch = 2.4 / side;
  for (size_t i = 0; i < n; ++i) {
    Object o;
    o.type = "sphere";
    Sphere sphere;
    sphere.radius = pitch * (0.25 + 0.05 * static_cast<double>(i % 4));
    o.node = ShapeParams(sphere);
    const int gx = static_cast<int>(i) % side, gy = static_cast<int>(i) / side;
    o.transform.position = {(gx - (side - 1) / 2.0) * pitch, (gy - (side - 1) / 2.0) * pitch,
                            0.15 * std::sin(static_cast<double>(i))};
    s.objects.push_back(o);
  }
  return s;
}

}  // namespace

Json run_proxy_benchmark(const BenchOptions& opt) {
  const int reps = opt.quick ? 1 : std::max(1, opt.repetitions);
  const int width = opt.width > 0 ? opt.width : 640, height = opt.height > 0 ? opt.height : 360;
  const auto say = [&](const std::string& line) {
    if (opt.progress) opt.progress(line);
  };
  const std::filesystem::path dir = std::filesystem::path(BULBFARM_SOURCE_DIR) / "timelines";
  const std::vector<std::string> names = {"julia-field",    "csg",       "mandelbox-flight",
                                          "mandelbox-view", "still",     "orbit",
                                          "power-morph",    "bulb-view", "zoom-in"};
  Json report;
  report["kind"] = "proxies";
  report["width"] = width;
  report["height"] = height;
  report["repetitions"] = reps;
  report["simd"] = best_simd_target();
  Json examples = Json::array();
  Json targets = Json::array();
  for (const std::string& name : names) {
    const Timeline timeline = Timeline::load((dir / (name + ".json")).string());
    const int frame = (timeline.first_frame() + timeline.last_frame()) / 2;
    Scene scene = timeline.evaluate(name == "zoom-in" ? timeline.first_frame() : frame);
    scene.output.width = width;
    scene.output.height = height;
    say(name + ": off, bounds, cells, auto x" + std::to_string(reps));
    const std::array<Measured, 4> m = measure_modes(scene, reps, 0);
    Json e = with_modes({{"name", name},
                         {"frame", name == "zoom-in" ? timeline.first_frame() : frame},
                         {"roots", build_kernel_scene(scene).roots.size()}},
                        m);
    if (e["roots"].get<size_t>() >= 2) e["embree"] = embree_query_figures(scene);
    // "Never slower": within the larger of the two configurations' run-to-run spreads.
    const double spread = std::max(spread_of(m[0].seconds), spread_of(m[3].seconds));
    const double speedup = e["auto_speedup"].get<double>();
    e["not_slower"] = speedup >= 1 / (1 + spread);
    if (name == "julia-field")
      targets.push_back(
          {{"name", "julia-field (" + std::to_string(e["roots"].get<size_t>()) + " roots): auto / off"},
           {"value", speedup},
           {"target", kTargetManyObjects},
           {"pass", speedup >= kTargetManyObjects}});
    if (name == "mandelbox-flight")
      targets.push_back({{"name", "mandelbox-flight: auto / off"},
                         {"value", speedup},
                         {"target", kTargetMandelboxFlight},
                         {"pass", speedup >= kTargetMandelboxFlight}});
    examples.push_back(e);
  }
  bool none_slower = true;
  for (const Json& e : examples) none_slower = none_slower && e["not_slower"].get<bool>();
  targets.push_back({{"name", "no example slower with auto than off (beyond the spread)"},
                     {"value", none_slower ? 1 : 0},
                     {"target", 1},
                     {"pass", none_slower}});
  report["examples"] = examples;

  // The Mandelbox flight across its frames, one thread (the camera flies into the cube: what a proxy
  // saves changes along the way).
  Json flight = Json::array();
  {
    const Timeline timeline = Timeline::load((dir / "mandelbox-flight.json").string());
    for (const int f : {0, 119, 200}) {
      say("mandelbox-flight frame " + std::to_string(f) + ": off, bounds, cells, auto, one thread x" +
          std::to_string(reps));
      Scene scene = timeline.evaluate(f);
      scene.output.width = width;
      scene.output.height = height;
      flight.push_back(with_modes({{"frame", f}}, measure_modes(scene, reps, 1)));
    }
  }
  report["flight_one_thread"] = flight;

  // The BVH against testing every root, per packet, as the roots grow (the BVH threshold's evidence).
  Json scaling = Json::array();
  for (const size_t n : {size_t{16}, size_t{64}, size_t{256}, size_t{1024}}) {
    say("spheres-" + std::to_string(n) + ": every root vs BVH x" + std::to_string(reps));
    Scene scene = spheres(n, width, height);
    scene.render.proxies = Proxies::kBounds;
    std::vector<double> brute, bvh;
    for (int rep = 0; rep < reps; ++rep)
      for (const size_t min_roots : {size_t{SIZE_MAX}, size_t{1}}) {
        RenderOptions o{0};
        o.proxy_bvh_min_roots = min_roots;
        RenderStats stats;
        render_frame(scene, 0, o, &stats);
        (min_roots == 1 ? bvh : brute).push_back(stats.seconds);
      }
    scaling.push_back({{"roots", n},
                       {"every_root_seconds", median(brute)},
                       {"bvh_seconds", median(bvh)},
                       {"bvh_speedup", median(brute) / median(bvh)}});
  }
  report["bvh_scaling"] = scaling;
  report["bvh_min_roots"] = RenderOptions{}.proxy_bvh_min_roots;
  report["targets"] = targets;
  return report;
}

std::string format_proxy_benchmark(const Json& r) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "bulbfarm bench --proxies: %dx%d, %d repetitions (median), %s\n",
                r["width"].get<int>(), r["height"].get<int>(), r["repetitions"].get<int>(),
                r["simd"].get<std::string>().c_str());
  out += line;
  out +=
      "  example            roots  auto is  off s   bounds s cells s auto s  auto/off  spread  "
      "obj/sample off -> auto  DE/sample off -> cells  bvh query\n";
  for (const Json& e : r["examples"]) {
    const Json &off = e["off"], &bounds = e["bounds"], &cells = e["cells"], &aut = e["auto"];
    char query[64] = "-";
    if (e.contains("embree"))
      std::snprintf(query, sizeof query, "%.0f ns/ray", e["embree"]["query_ns_per_ray"].get<double>());
    std::snprintf(line, sizeof line,
                  "  %-18s %5zu  %-7s %6.3f  %7.3f  %6.3f  %6.3f  %5.2fx  %5.1f%%  %8.1f -> %-8.1f  %6.1f -> "
                  "%-6.1f  %s\n",
                  e["name"].get<std::string>().c_str(), e["roots"].get<size_t>(),
                  aut["proxies"].get<std::string>().c_str(), off["seconds"].get<double>(),
                  bounds["seconds"].get<double>(), cells["seconds"].get<double>(),
                  aut["seconds"].get<double>(), e["auto_speedup"].get<double>(),
                  100 * std::max(off["spread"].get<double>(), aut["spread"].get<double>()),
                  off["object_evaluations_per_sample"].get<double>(),
                  aut["object_evaluations_per_sample"].get<double>(),
                  off["de_calls_per_sample"].get<double>(), cells["de_calls_per_sample"].get<double>(),
                  query);
    out += line;
    if (cells["cell_roots"].get<size_t>() > 0) {
      std::snprintf(line, sizeof line,
                    "  %-18s cells: %zu roots, %zu cells, %.1f MB, built in %.3f s (%zu shells; later frames "
                    "from the cache)\n",
                    "", cells["cell_roots"].get<size_t>(), cells["cells"].get<size_t>(),
                    cells["cell_bytes"].get<size_t>() / 1e6, cells["cell_build_seconds"].get<double>(),
                    cells["cell_shells_built"].get<size_t>());
      out += line;
    }
  }
  out +=
      "  mandelbox-flight, one thread: frame  off s   speedup: bounds  cells  auto    DE/sample off -> "
      "cells\n";
  for (const Json& f : r["flight_one_thread"]) {
    std::snprintf(line, sizeof line, "  %35d  %6.3f  %13.2fx  %5.2fx  %5.2fx  %6.1f -> %.1f\n",
                  f["frame"].get<int>(), f["off"]["seconds"].get<double>(), f["bounds_speedup"].get<double>(),
                  f["cells_speedup"].get<double>(), f["auto_speedup"].get<double>(),
                  f["off"]["de_calls_per_sample"].get<double>(),
                  f["cells"]["de_calls_per_sample"].get<double>());
    out += line;
  }
  out += "  spheres (bounds)   every root s  bvh s   bvh speedup\n";
  for (const Json& s : r["bvh_scaling"]) {
    std::snprintf(line, sizeof line, "  %-18zu %12.3f  %6.3f  %.2fx\n", s["roots"].get<size_t>(),
                  s["every_root_seconds"].get<double>(), s["bvh_seconds"].get<double>(),
                  s["bvh_speedup"].get<double>());
    out += line;
  }
  std::snprintf(line, sizeof line, "  (the BVH is used from %zu roots)\n", r["bvh_min_roots"].get<size_t>());
  out += line;
  for (const Json& t : r["targets"]) {
    std::snprintf(line, sizeof line, "  %-58s %.2f (target %.2f) %s\n", t["name"].get<std::string>().c_str(),
                  t["value"].get<double>(), t["target"].get<double>(),
                  t["pass"].get<bool>() ? "PASS" : "MISS");
    out += line;
  }
  return out;
}

}  // namespace bulbfarm
