// The benchmark's report, from both front ends in --quick mode at a tiny size. Timings are only checked to
// be there (no timed assertions); what is pinned is what the benchmark could get wrong without any figure
// looking odd: that it measured the frame it names (its counters are those of an independent render of that
// frame at the bench size, with and without AO and shadow rays), in the precision the renderer's own rule
// picks for that frame, on SIMD paths whose pixels equal scalar's, with a march replay of the primary march's
// own iterations, and that the text report says PASS exactly where the JSON does. Figures derived from
// others by the report's own arithmetic (ceiling x 58 = flops, rate x time = count) are not re-derived here.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "bench/runner/benchmark.h"
#include "renderer/image/image_io.h"
#include "renderer/kernel/march_record.h"
#include "renderer/render/kernels.h"
#include "renderer/render/renderer.h"
#include "renderer/timeline/timeline.h"
#include "support/test_support.h"

namespace bulbfarm {
namespace {

using nlohmann::json;

const std::string kStill = std::string(BULBFARM_SOURCE_DIR) + "/timelines/still.json";
const std::string kZoomIn = std::string(BULBFARM_SOURCE_DIR) + "/timelines/zoom-in.json";

void expect_positive(const json& j, const std::string& key) {
  ASSERT_TRUE(j.contains(key)) << "missing " << key << " in " << j.dump();
  ASSERT_TRUE(j[key].is_number()) << key;
  const double v = j[key].get<double>();
  EXPECT_TRUE(std::isfinite(v) && v > 0) << key << " = " << v;
}

// The frame as the benchmark must measure it: at the bench size, one sample per pixel.
Scene bench_scene(const std::string& path, int frame) {
  Scene s = Timeline::load(path).evaluate(frame);
  s.output.width = 64;
  s.output.height = 36;
  s.output.samples = 1;
  return s;
}

// The counters are a pure function of the scene and the SIMD target (not of the thread count), so an
// independent one-thread render of the same frame must count exactly what the report says.
void expect_counters(const json& r, const Scene& scene, int frame) {
  RenderStats s;
  render_frame(scene, frame, RenderOptions{1, best_simd_target()}, &s);
  EXPECT_EQ(r["rays"].get<uint64_t>(), s.rays);
  EXPECT_EQ(r["de_evaluations"].get<uint64_t>(), s.de_evaluations);
  EXPECT_EQ(r["de_iterations"].get<uint64_t>(), s.de_iterations);
  EXPECT_EQ(r["primary_de_iterations"].get<uint64_t>(), s.primary_de_iterations);
  EXPECT_EQ(r["lane_slots"].get<uint64_t>(), s.lane_slots);
}

void check_render_block(const json& r) {
  for (const char* key :
       {"seconds", "mpix_per_s", "rays", "de_evaluations", "de_iterations", "primary_de_iterations",
        "lane_slots", "de_evaluations_per_s", "de_iterations_per_s", "de_iterations_per_evaluation",
        "primary_de_iterations_per_s", "lane_utilisation", "share_of_ceiling", "primary_march_thread_seconds",
        "marching_de_iterations_per_s_per_thread", "marching_share_of_ceiling"})
    expect_positive(r, key);
  EXPECT_EQ(r["rays"].get<int>(), 64 * 36);  // 1 spp at the bench size
  EXPECT_LE(r["primary_de_iterations"].get<double>(), r["de_iterations"].get<double>());
  EXPECT_GE(r["lane_slots"].get<double>(), r["de_evaluations"].get<double>());
}

void check_report(const json& j, const std::string& scene_path = kStill, int frame = 0) {
  EXPECT_EQ(j["scene"], scene_path);
  EXPECT_EQ(j["frame"].get<int>(), frame);
  EXPECT_EQ(j["width"].get<int>(), 64);
  EXPECT_EQ(j["height"].get<int>(), 36);
  EXPECT_EQ(j["samples"].get<int>(), 1);
  EXPECT_EQ(j["quick"].get<bool>(), true);
  EXPECT_EQ(j["simd_target"].get<std::string>(), best_simd_target());
  expect_positive(j, "threads");
  expect_positive(j, "lanes_f32");
  expect_positive(j, "lanes_f64");
  ASSERT_TRUE(j["build"].is_string());

  // The precision the renderer's own rule picks for this frame, for the render and for the ceiling (which
  // runs on the best kernel's instruction set, at that precision's width).
  const Scene scene = bench_scene(scene_path, frame);
  const std::string precision = frame_precision(scene);
  EXPECT_EQ(j["precision"], precision);
  const bool in_double = precision == "double";  // mixed frames run float lanes
  const json& c = j["ceiling"];
  EXPECT_EQ(c["precision"], in_double ? "double" : "float");
  const std::string isa = find_kernel(best_simd_target()).isa;
  EXPECT_EQ(c["target"], isa);
  for (const FmaTarget& t : fma_targets()) {
    if (t.name == isa) {
      EXPECT_EQ(c["lanes"].get<size_t>(), in_double ? t.lanes_f64 : t.lanes_f32);
    }
  }
  for (const char* key : {"lanes", "rounds", "threads", "flops_per_s_1_thread", "flops_per_s_all_threads",
                          "de_iterations_per_s_1_thread", "de_iterations_per_s_all_threads"})
    expect_positive(c, key);

  // Both render blocks measured the frame they name: full shading, and primary rays alone.
  check_render_block(j["render"]);
  check_render_block(j["primary_only"]);
  expect_counters(j["render"], scene, frame);
  Scene primary_only = scene;
  primary_only.render.ao_samples = 0;
  for (Light& l : primary_only.lights) l.shadows = false;
  expect_counters(j["primary_only"], primary_only, frame);
  // Turning off AO and shadow rays can only remove DE work, never primary-ray work.
  EXPECT_LT(j["primary_only"]["de_evaluations"].get<double>(), j["render"]["de_evaluations"].get<double>());
  EXPECT_EQ(j["primary_only"]["primary_de_iterations"], j["render"]["primary_de_iterations"]);

  const json& dk = j["de_kernel"];
  for (const char* key :
       {"iterations", "points", "ns_per_point", "iterations_per_s_1_thread", "share_of_ceiling"})
    expect_positive(dk, key);

  // The march's own points: as many iterations as the primary march counted, in the same DE.
  const json& mb = j["march_bound"];
  ASSERT_TRUE(mb.is_object()) << j.dump();
  for (const char* key : {"points", "iterations", "iterations_per_point", "ns_per_point",
                          "iterations_per_s_1_thread", "share_of_ceiling", "replays"})
    expect_positive(mb, key);
  // A whole march recorded has exactly the iterations the primary march counted; a sample, fewer.
  if (mb["all_points"].get<bool>())
    EXPECT_EQ(mb["iterations"], j["primary_only"]["primary_de_iterations"]);
  else
    EXPECT_LT(mb["iterations"].get<double>(), j["primary_only"]["primary_de_iterations"].get<double>());
  EXPECT_LE(mb["points"].get<double>(), j["primary_only"]["de_evaluations"].get<double>());

  const json& sv = j["simd_vs_scalar"];
  expect_positive(sv, "scalar_seconds");
  ASSERT_TRUE(sv["targets"].is_array());
  EXPECT_EQ(sv["targets"].size() + 1, available_simd_targets().size());  // every target but scalar itself
  for (const json& t : sv["targets"]) {
    expect_positive(t, "seconds");
    expect_positive(t, "ratio");
    expect_positive(t, "lanes_f32");
    EXPECT_TRUE(t["identical_pixels"].get<bool>()) << t["target"];  // the bitwise-identity promise
  }
  for (const char* key :
       {"seconds_1_thread", "seconds_2_threads", "ratio", "ratio_min", "ratio_max", "rounds", "fma_ratio"})
    expect_positive(j["thread_scaling"], key);

  ASSERT_TRUE(j["targets"].is_array());
  for (const json& t : j["targets"]) {
    EXPECT_TRUE(t["name"].is_string());
    EXPECT_TRUE(t["pass"].is_boolean());
    expect_positive(t, "target");
  }
}

// The line of the text report that shows the target named `name`, or "".
std::string target_line(const std::string& text, const std::string& name) {
  size_t at = text.find("\n  " + name);
  if (at == std::string::npos) return "";
  ++at;
  return text.substr(at, text.find('\n', at) - at);
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

TEST(Bench, CliQuickJsonHasEveryField) {
  const test::CommandResult r = test::bulbfarm("bench --json --quick --width 64 --height 36");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  check_report(j);
  // From the CLI the peak-RSS child is bulbfarm itself; in quick mode it renders at the bench size.
  const json& rss = j["peak_rss"];
  ASSERT_TRUE(rss.is_object()) << j.dump();
  expect_positive(rss, "megabytes");
  expect_positive(rss, "parent_peak_megabytes");
  EXPECT_EQ(rss["width"].get<int>(), 64);
  EXPECT_EQ(j["targets"].size(), 4u);
}

// Every target gets its line with a verdict (the figures differ from run to run, so no verdict is expected).
TEST(Bench, CliTextReportShowsTargets) {
  const test::CommandResult r = test::bulbfarm("bench --quick --width 64 --height 36");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* text : {"Mpix/s", "FMA ceiling", "DE kernel alone", "primary march's own points",
                           "while marching", "SIMD vs scalar", "Peak RSS", "Targets:"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text << " not in:\n" << r.out;
  for (const char* name : {"SIMD/scalar", "2 threads / 1 thread", "DE iterations/s marching primary rays",
                           "peak RSS 64x36 EXR with passes"}) {
    const std::string line = target_line(r.out, name);
    EXPECT_TRUE(ends_with(line, " PASS") || ends_with(line, " MISS")) << name << " in:\n" << r.out;
  }
}

TEST(Bench, LibraryWithoutChildSkipsRss) {
  BenchOptions o;
  o.quick = true;
  o.width = 64;
  o.height = 36;
  json j = json::parse(run_benchmark(o).dump());
  check_report(j);
  EXPECT_TRUE(j["peak_rss"].is_null());
  EXPECT_EQ(j["targets"].size(), 3u);
  EXPECT_TRUE(j["march_bound"]["all_points"].get<bool>());

  // The text shows each target's own verdict: set them both ways and read them back.
  ASSERT_GE(j["targets"].size(), 2u);
  for (const bool first_passes : {true, false}) {
    j["targets"][0]["pass"] = first_passes;
    j["targets"][1]["pass"] = !first_passes;
    const std::string text = format_benchmark(nlohmann::ordered_json::parse(j.dump()));
    const std::string first = target_line(text, j["targets"][0]["name"].get<std::string>());
    const std::string second = target_line(text, j["targets"][1]["name"].get<std::string>());
    EXPECT_TRUE(ends_with(first, first_passes ? " PASS" : " MISS")) << text;
    EXPECT_TRUE(ends_with(second, first_passes ? " MISS" : " PASS")) << text;
  }
}

// A march longer than the replay may keep: the replay says it holds a sample of the march.
TEST(Bench, CappedMarchReplaySaysSo) {
  BenchOptions o;
  o.quick = true;
  o.width = 64;
  o.height = 36;
  o.max_march_points = 500;
  const json j = json::parse(run_benchmark(o).dump());
  check_report(j);
  const json& mb = j["march_bound"];
  EXPECT_FALSE(mb["all_points"].get<bool>());
  EXPECT_GE(mb["points"].get<double>(), 200);
  EXPECT_LT(mb["points"].get<double>(), 500 + 64);
}

// A deep frame of the zoom renders mixed, in float lanes: the ceiling, the DE kernel and the march replay
// follow it (the replay in the frame's camera-relative scene).
TEST(Bench, DeepZoomFrameIsMeasuredMixed) {
  const test::CommandResult r =
      test::bulbfarm("bench --json --quick --width 64 --height 36 --scene " + kZoomIn + " --frame 299");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  check_report(j, kZoomIn, 299);
  EXPECT_EQ(j["precision"], "mixed");
  EXPECT_NE(j["peak_rss"]["command"].get<std::string>().find("--frame 299"), std::string::npos);
}

TEST(Bench, BadFrameIsBadInput) {
  const test::CommandResult r = test::bulbfarm("bench --quick --frame -3");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--frame"), std::string::npos) << r.err;
}

TEST(Bench, BadSceneIsBadInput) {
  const test::CommandResult r = test::bulbfarm("bench --quick --scene /nonexistent/scene.json");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/scene.json"), std::string::npos) << r.err;
}

// The march replay's record: every point of the primary march with its iterations, or an even sample of
// whole steps when capped; recording never changes a pixel, and needs one thread.
TEST(Bench, MarchRecordKeepsPixelsAndCountsIterations) {
  const Scene s = bench_scene(kStill, 0);
  RenderStats plain_stats;
  const std::string plain = film_pixel_hash(render_frame(s, 0, RenderOptions{1}, &plain_stats));

  MarchRecord all;
  all.capacity = size_t{1} << 30;
  RenderOptions record{1};
  record.record_primary_march = &all;
  EXPECT_EQ(film_pixel_hash(render_frame(s, 0, record)), plain);
  EXPECT_EQ(all.stride, 1u);
  EXPECT_EQ(all.iterations(), plain_stats.primary_de_iterations);
  ASSERT_GT(all.x.size(), 4000u);  // a march takes several steps per ray that enters the bound
  EXPECT_EQ(all.y.size(), all.x.size());
  EXPECT_EQ(all.z.size(), all.x.size());

  MarchRecord sample;
  sample.capacity = 1000;
  record.record_primary_march = &sample;
  EXPECT_EQ(film_pixel_hash(render_frame(s, 0, record)), plain);
  EXPECT_GT(sample.stride, 1u);
  EXPECT_GE(sample.x.size(), 400u);  // about half to all of the capacity, plus at most one step
  EXPECT_LT(sample.x.size(), 1000u + 64u);
  EXPECT_LT(sample.iterations(), all.iterations());
  // The same march order, and spread over all of it: the first point is the march's first, the last one
  // comes from its last stride of steps.
  EXPECT_EQ(sample.x.front(), all.x.front());
  size_t last = all.x.size();
  while (last-- > 0)
    if (all.x[last] == sample.x.back() && all.y[last] == sample.y.back() && all.z[last] == sample.z.back())
      break;
  ASSERT_LT(last, all.x.size());
  EXPECT_GT(last, all.x.size() * 3 / 4);

  record.threads = 2;
  EXPECT_THROW(render_frame(s, 0, record), Error);
}

// The ceiling runs the precision it is asked for, at that precision's width, on the target it names; the
// flop count it reports is its own formula (2 x 12 chains x lanes x rounds), so it is not re-derived here.
TEST(Bench, FmaCeilingRunsTheAskedPrecisionOnTheBestTarget) {
  const FmaMeasurement one = measure_fma("auto", 1, 4096);
  EXPECT_EQ(one.target, fma_targets().front().name);
  EXPECT_EQ(one.precision, "float");
  EXPECT_EQ(one.lanes, fma_targets().front().lanes_f32);
  EXPECT_GT(one.flops_per_second, 0);
  const FmaMeasurement dbl = measure_fma(fma_targets().back().name, 2, 4096, true);
  EXPECT_EQ(dbl.target, fma_targets().back().name);
  EXPECT_EQ(dbl.precision, "double");
  EXPECT_EQ(dbl.lanes, fma_targets().back().lanes_f64);
  EXPECT_EQ(dbl.threads, 2);
  EXPECT_GT(dbl.flops_per_second, 0);
  EXPECT_THROW(measure_fma("NOT_A_TARGET", 1, 16), Error);
}

}  // namespace
}  // namespace bulbfarm
