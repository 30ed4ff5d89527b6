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

// Floating-point operations in one power-8 iteration of the polynomial Mandelbulb DE, as written in
// renderer/shapes/mandelbulb.h (bulb_de loop + bulb_step), one op = one flop, counted per lane:
//   r = sqrt(r2)                                   1 (sqrt)
//   rho2 = x*x + y*y, rho = sqrt(rho2)             3 + 1 (sqrt)
//   complex_powi(z, rho, 8): 3 squarings x 5 + final multiply by (1, 0) x 6      21
//   complex_powi(x, y, 8): the same                                              21
//   wmag = sqrt(wr*wr + wi*wi)                     3 + 1 (sqrt)
//   inv = 1 / wmag                                 1 (div)
//   cphi = wr*inv, sphi = wi*inv                   2
//   powi(r, 7): 1*r, r^2, r^3, r^4, r^7            5
//   z' = (ai*cphi + cx, ai*sphi + cy, ar + cz)     5
//   dr = n * r^7 * dr + 1                          3
//   r2 = dot(z, z)                                 5
//   iteration counter + 1                          1
// = 73 (3 sqrt, 1 div, 69 mul/add/sub). Compares, selects, min/max are not counted. The ceiling counts an
// FMA as 2 flops, so "iterations/s ceiling" = FMA flop/s / 73 assumes every mul/add pair fuses and that
// sqrt/div cost one slot: an upper bound the kernel cannot reach, not an estimate of what it should.
constexpr int kFlopsPerBulbIteration = 73;

// ---- FMA throughput ceiling (fma_ceiling.cpp) ----
struct FmaTarget {
  std::string name;  // Highway target name, as in kernel_entries()
  size_t lanes_f32 = 0;
};
// SIMD targets the ceiling kernel was compiled for and this CPU runs, best first (no scalar entry).
std::vector<FmaTarget> fma_targets();

struct FmaMeasurement {
  std::string target;
  size_t lanes_f32 = 0;
  int threads = 1;
  double seconds = 0;
  double flops = 0;  // flops executed (an FMA = 2)
  double flops_per_second = 0;
};
// Runs `rounds` rounds of 12 independent float MulAdd chains on each of `threads` std::threads, on `target`
// ("auto": the best). Throws Error(kBadInput) for a target this CPU cannot run.
FmaMeasurement measure_fma(const std::string& target, int threads, uint64_t rounds);

// ---- the benchmark ----
struct BenchOptions {
  std::string scene_path;     // empty: timelines/still.json of the source tree
  int width = 0, height = 0;  // 0: the scene's own size (1280x720 for still.json)
  bool quick = false;         // one repetition, tiny ceiling runs, RSS render at the bench size: a smoke test
  int repetitions = 3;        // per configuration (median); quick forces 1
  std::string render_exe;     // bulbfarm binary run as the peak-RSS child; empty: the figure is skipped
  int rss_width = 1920, rss_height = 1080;
  std::function<void(const std::string&)> progress;  // one line per step, for a terminal; may be empty
};

// Runs everything and returns the report as JSON (schema: bench/README.md). Throws Error on bad input.
nlohmann::ordered_json run_benchmark(const BenchOptions& options);

// Human-readable report of run_benchmark's JSON: one line per figure, targets with PASS/MISS.
std::string format_benchmark(const nlohmann::ordered_json& report);

}  // namespace bulbfarm
