// The performance benchmark shared by `bulbfarm bench` and the bench/ program: renders one scene in a few
// configurations, measures the machine's FMA ceiling in the same process, and reports each figure next to
// its target (issue 3). Ratios come from runs in one process, alternated (A B A B) and reduced by the median,
// because the machine is shared and absolute figures drift from minute to minute.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bulbfarm {

// Floating-point operations in one power-8 iteration of the Mandelbulb DE as written in
// renderer/shapes/mandelbulb.h (bulb8_de's loop, the closed form), one op = one flop, counted per lane:
//   B = x2 + y2                                         1
//   r = sqrt(r2), rho = sqrt(B)                         2 (sqrt)
//   A2, B2, P = A*B, S = A2 + B2                        4
//   re = S*(S - 28P) + 68*(P*P)                         6
//   q = (8z) * ((A - B) * (S - 6P))                     6
//   s = 2^-e from the exponent bits of max(|x|, |y|)   0 (integer ops)
//   xs = x s, ys = y s; xs2, ys2, xys = xs*ys           5
//   u1 = xs2 - ys2, v1 = xys + xys                      2
//   (u1 + i v1)^2, then ^2 again: 5 each                10
//   bs = xs2 + ys2, bs2 = bs*bs                         2
//   scale = (rho q) / (bs2 bs2)                         3 (1 div)
//   z' = (scale u4 + cx, scale v4 + cy, re + cz)        5
//   dr = 8 (r2 r2 r2 r) dr + 1                          6
//   x2, y2, z2 and r2 of the new z                      5
//   iteration counter + 1                               1
// = 58 (2 sqrt, 1 div, 55 mul/add/sub). Compares, selects, min/max and integer ops are not counted. The
// ceiling counts an FMA as 2 flops, so "iterations/s ceiling" = FMA flop/s / 58 assumes every mul/add pair
// fuses (the kernel fuses none: that would break scalar/SIMD identity on SSE4) and that sqrt/div cost one
// slot each: an upper bound the kernel cannot reach, not an estimate of what it should.
constexpr int kFlopsPerBulbIteration = 58;

// ---- FMA throughput ceiling (fma_ceiling.cpp) ----
struct FmaTarget {
  std::string name;  // Highway target name, as kernel_entries() names its single-vector entries
  size_t lanes_f32 = 0, lanes_f64 = 0;
};
// SIMD targets the ceiling kernel was compiled for and this CPU runs, best first (no scalar entry).
std::vector<FmaTarget> fma_targets();

struct FmaMeasurement {
  std::string target;
  std::string precision;  // "float" or "double"
  size_t lanes = 0;       // of that precision
  int threads = 1;
  double seconds = 0;
  double flops = 0;  // flops executed (an FMA = 2)
  double flops_per_second = 0;
};
// Runs `rounds` rounds of 12 independent float (or double) MulAdd chains on each of `threads` std::threads,
// on `target` ("auto": the best). Throws Error(kBadInput) for a target this CPU cannot run.
FmaMeasurement measure_fma(const std::string& target, int threads, uint64_t rounds,
                           bool double_precision = false);

// ---- the benchmark ----
struct BenchOptions {
  std::string scene_path;     // empty: timelines/still.json of the source tree
  int frame = -1;             // the timeline frame to measure; -1: its first
  int width = 0, height = 0;  // 0: the scene's own size (1280x720 for still.json)
  bool quick = false;         // one repetition, tiny ceiling runs, RSS render at the bench size: a smoke test
  int repetitions = 3;        // per configuration (median); quick forces 1
  std::string render_exe;     // bulbfarm binary run as the peak-RSS child; empty: the figure is skipped
  int rss_width = 1920, rss_height = 1080;
  // The march replay samples whole DE calls evenly once the march has more points than this (3 doubles
  // each, plus one call's): a zoom frame's march is several times the still's 6.3 million points.
  size_t max_march_points = size_t{8} << 20;
  std::function<void(const std::string&)> progress;  // one line per step, for a terminal; may be empty
};

// Runs everything and returns the report as JSON (schema: bench/README.md). Throws Error on bad input.
nlohmann::ordered_json run_benchmark(const BenchOptions& options);

// Human-readable report of run_benchmark's JSON: one line per figure, targets with PASS/MISS.
std::string format_benchmark(const nlohmann::ordered_json& report);

// `bench --proxies` (benchmark_proxies.cpp): each example timeline with render.proxies off, bounds and auto,
// Embree's query time per ray, and the BVH against testing every root as the roots grow. Uses width,
// height (default 640x360), repetitions, quick and progress of the options.
nlohmann::ordered_json run_proxy_benchmark(const BenchOptions& options);
std::string format_proxy_benchmark(const nlohmann::ordered_json& report);

}  // namespace bulbfarm
