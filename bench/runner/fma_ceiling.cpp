// The FMA throughput ceiling: independent float (or double) MulAdd chains compiled for every Highway target
// (foreach_target, as the kernels do), run on 1 or N std::threads. The benchmark divides its flop/s
// by the flops of one DE iteration to get the iterations/s the multiply/FMA pipes would allow.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "bench/runner/fma_ceiling.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {
namespace fma_hn = hwy::HWY_NAMESPACE;

// Twelve chains: an FMA has 4-5 cycles of latency and two pipes, so at least ten must be in flight; twelve
// accumulators plus two constants still fit in the sixteen registers of AVX2. acc = acc * m + a converges to
// a / (1 - m) and never overflows or goes subnormal.
template <class T>
HWY_INLINE T fma_chains(uint64_t rounds, T seed) {
  const fma_hn::ScalableTag<T> d;
  const auto m = fma_hn::Set(d, T(0.999999));
  const auto a = fma_hn::Set(d, T(1e-6));
  auto v0 = fma_hn::Set(d, seed), v1 = fma_hn::Set(d, seed + T(0.01)), v2 = fma_hn::Set(d, seed + T(0.02));
  auto v3 = fma_hn::Set(d, seed + T(0.03)), v4 = fma_hn::Set(d, seed + T(0.04)),
       v5 = fma_hn::Set(d, seed + T(0.05));
  auto v6 = fma_hn::Set(d, seed + T(0.06)), v7 = fma_hn::Set(d, seed + T(0.07)),
       v8 = fma_hn::Set(d, seed + T(0.08));
  auto v9 = fma_hn::Set(d, seed + T(0.09)), v10 = fma_hn::Set(d, seed + T(0.10)),
       v11 = fma_hn::Set(d, seed + T(0.11));
  for (uint64_t i = 0; i < rounds; ++i) {
    v0 = fma_hn::MulAdd(v0, m, a);
    v1 = fma_hn::MulAdd(v1, m, a);
    v2 = fma_hn::MulAdd(v2, m, a);
    v3 = fma_hn::MulAdd(v3, m, a);
    v4 = fma_hn::MulAdd(v4, m, a);
    v5 = fma_hn::MulAdd(v5, m, a);
    v6 = fma_hn::MulAdd(v6, m, a);
    v7 = fma_hn::MulAdd(v7, m, a);
    v8 = fma_hn::MulAdd(v8, m, a);
    v9 = fma_hn::MulAdd(v9, m, a);
    v10 = fma_hn::MulAdd(v10, m, a);
    v11 = fma_hn::MulAdd(v11, m, a);
  }
  const auto sum = ((v0 + v1) + (v2 + v3)) + ((v4 + v5) + (v6 + v7)) + ((v8 + v9) + (v10 + v11));
  return fma_hn::GetLane(fma_hn::SumOfLanes(d, sum));  // the result is used, so the loop cannot go away
}
// Out of line, one per precision: the ceiling of a float frame and of a double one.
HWY_NOINLINE double fma_chains_f32(uint64_t rounds, double seed) {
  return fma_chains<float>(rounds, static_cast<float>(seed));
}
HWY_NOINLINE double fma_chains_f64(uint64_t rounds, double seed) { return fma_chains<double>(rounds, seed); }

size_t fma_lanes_f32() { return fma_hn::Lanes(fma_hn::ScalableTag<float>()); }
size_t fma_lanes_f64() { return fma_hn::Lanes(fma_hn::ScalableTag<double>()); }

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <chrono>
#include <thread>
#include <vector>

#include "base/error.h"
#include "bench/runner/benchmark.h"

namespace bulbfarm {
namespace {

constexpr int kChains = 12;

struct FmaEntry {
  FmaTarget target;
  double (*run_f32)(uint64_t, double) = nullptr;
  double (*run_f64)(uint64_t, double) = nullptr;
};

const std::vector<FmaEntry>& fma_entries() {
  static const std::vector<FmaEntry> entries = [] {
    std::vector<FmaEntry> list;
    const int64_t supported = hwy::SupportedTargets();
    // Best (lowest bit) first, named like kernel_entries()' single-vector entries (an "x2" entry runs on
    // its base target's ceiling).
#define BULBFARM_ADD_FMA_TARGET(TARGET, NS)                                              \
  if (supported & TARGET)                                                                \
    list.push_back({{hwy::TargetName(TARGET), NS::fma_lanes_f32(), NS::fma_lanes_f64()}, \
                    &NS::fma_chains_f32,                                                 \
                    &NS::fma_chains_f64});
#if HWY_TARGETS & HWY_AVX3_DL
    BULBFARM_ADD_FMA_TARGET(HWY_AVX3_DL, N_AVX3_DL)
#endif
#if HWY_TARGETS & HWY_AVX3
    BULBFARM_ADD_FMA_TARGET(HWY_AVX3, N_AVX3)
#endif
#if HWY_TARGETS & HWY_AVX2
    BULBFARM_ADD_FMA_TARGET(HWY_AVX2, N_AVX2)
#endif
#if HWY_TARGETS & HWY_SSE4
    BULBFARM_ADD_FMA_TARGET(HWY_SSE4, N_SSE4)
#endif
#undef BULBFARM_ADD_FMA_TARGET
    if (list.empty())  // a CPU below the x86-64-v2 baseline never gets here; keep a defined answer anyway
      list.push_back({{hwy::TargetName(HWY_STATIC_TARGET), HWY_STATIC_DISPATCH(fma_lanes_f32)(),
                       HWY_STATIC_DISPATCH(fma_lanes_f64)()},
                      &HWY_STATIC_DISPATCH(fma_chains_f32),
                      &HWY_STATIC_DISPATCH(fma_chains_f64)});
    return list;
  }();
  return entries;
}

}  // namespace

std::vector<FmaTarget> fma_targets() {
  std::vector<FmaTarget> out;
  for (const auto& e : fma_entries()) out.push_back(e.target);
  return out;
}

FmaMeasurement measure_fma(const std::string& target, int threads, uint64_t rounds, bool double_precision) {
  const FmaEntry* entry = nullptr;
  std::string names;
  for (const auto& e : fma_entries()) {
    if (target == "auto" || e.target.name == target) {
      entry = &e;
      break;
    }
    names += (names.empty() ? "" : ", ") + e.target.name;
  }
  if (!entry)
    throw bad_input("no FMA ceiling kernel for SIMD target '" + target + "'", "available: " + names);
  if (threads < 1) threads = 1;

  std::vector<double> results(threads, 0.0);
  const auto run = double_precision ? entry->run_f64 : entry->run_f32;
  const size_t lanes = double_precision ? entry->target.lanes_f64 : entry->target.lanes_f32;
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back([&, t] { results[t] = run(rounds, 0.5 + 0.001 * t); });
  for (auto& th : pool) th.join();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  volatile double sink = 0;  // keep the chains' results observable
  for (double r : results) sink = sink + r;

  FmaMeasurement m;
  m.target = entry->target.name;
  m.precision = double_precision ? "double" : "float";
  m.lanes = lanes;
  m.threads = threads;
  m.seconds = seconds;
  m.flops = 2.0 * kChains * static_cast<double>(lanes) * static_cast<double>(rounds) * threads;
  m.flops_per_second = seconds > 0 ? m.flops / seconds : 0;
  return m;
}

}  // namespace bulbfarm
#endif  // HWY_ONCE
