// Instantiates the tracing kernel once per SIMD target (Highway foreach_target) and once for plain
// float/double (the scalar reference), and builds the table render_frame chooses from.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "renderer/render/kernel_dispatch.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "renderer/kernel/trace.h"
#include "renderer/render/kernels.h"

HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

// Leaves the AVX upper register state clean for the scalar code the kernels return to, whatever the
// compiler concluded about the calls inside (see Tracer::shade_packet for how that once failed).
HWY_INLINE void clean_upper_state() {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2
  _mm256_zeroupper();
#endif
}

template <class F, class T>
void trace_with(const KernelScene& s, const RayBatch<T>& r, GBuffer<T>& g, KernelCounters& c) {
  Tracer<F>(s, c).trace_batch(r, g);
  clean_upper_state();
}

template <class F, class T>
void de_with(const KernelScene& s, const T* x, const T* y, const T* z, size_t n, T* d) {
  constexpr size_t kLanes = LaneTraits<F>::kLanes;
  size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {  // whole vectors straight from the arrays
    const Vec3<F> p(LaneTraits<F>::load(x + i), LaneTraits<F>::load(y + i), LaneTraits<F>::load(z + i));
    LaneTraits<F>::store(scene_de(s, p).d, d + i);
  }
  for (; i < n; i += kLanes) {  // the rest, padded with the last point
    T px[kLanes], py[kLanes], pz[kLanes], out[kLanes];
    for (size_t j = 0; j < kLanes; ++j) {
      const size_t k = i + j < n ? i + j : n - 1;
      px[j] = x[k];
      py[j] = y[k];
      pz[j] = z[k];
    }
    const Vec3<F> p(LaneTraits<F>::load(px), LaneTraits<F>::load(py), LaneTraits<F>::load(pz));
    LaneTraits<F>::store(scene_de(s, p).d, out);
    for (size_t j = 0; j < kLanes && i + j < n; ++j) d[i + j] = out[j];
  }
  clean_upper_state();
}

#if HWY_TARGET != HWY_SCALAR && HWY_TARGET != HWY_EMU128  // one-lane Highway adds nothing to "scalar"
template <class T>
using Wide = Simd<hn::ScalableTag<T>>;
template <class T>
using Wide2 = Simd2<hn::ScalableTag<T>>;

template <template <class> class W>
KernelEntry entry_for(const std::string& name) {
  KernelEntry e;
  e.name = name;
  e.isa = hwy::TargetName(HWY_TARGET);
  e.lanes_f32 = LaneTraits<W<float>>::kLanes;
  e.lanes_f64 = LaneTraits<W<double>>::kLanes;
  e.trace_f32 = &trace_with<W<float>, float>;
  e.trace_f64 = &trace_with<W<double>, double>;
  e.de_f32 = &de_with<W<float>, float>;
  e.de_f64 = &de_with<W<double>, double>;
  return e;
}

// One entry per vector width, best first, preceded on AVX2 and AVX3 by a two-vector ("x2") entry, the
// default there. Measured on the AVX-512 machine, one thread: the DE alone 1.86x faster per point
// (11.1 vs 20.7 ns, all lanes iterating); whole 1920x1080 frames 1.1-1.3x, because a 32-ray packet steps
// until its slowest ray is done.
std::vector<KernelEntry> simd_entries() {
  std::vector<KernelEntry> list;
#if HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  list.push_back(entry_for<Wide2>(std::string(hwy::TargetName(HWY_TARGET)) + "x2"));
#endif
  list.push_back(entry_for<Wide>(hwy::TargetName(HWY_TARGET)));
  return list;
}
#endif

#if HWY_TARGET == HWY_STATIC_TARGET
// The scalar reference: the same templates with one ray per "vector".
KernelEntry scalar_entry() {
  KernelEntry e;
  e.name = "scalar";
  e.isa = "scalar";
  e.trace_f32 = &trace_with<float, float>;
  e.trace_f64 = &trace_with<double, double>;
  e.de_f32 = &de_with<float, float>;
  e.de_f64 = &de_with<double, double>;
  return e;
}
#endif

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <string>

#include "renderer/core/error.h"

namespace bulbfarm {

const std::vector<KernelEntry>& kernel_entries() {
  static const std::vector<KernelEntry> entries = [] {
    std::vector<KernelEntry> list;
    const int64_t supported = hwy::SupportedTargets();
    // Best (lowest bit) first. Each namespace exists only if Highway compiled that target.
#define BULBFARM_ADD_TARGET(TARGET, NS) \
  if (supported & TARGET)               \
    for (KernelEntry & e : NS::simd_entries()) list.push_back(std::move(e));
#if HWY_TARGETS & HWY_AVX3_DL
    BULBFARM_ADD_TARGET(HWY_AVX3_DL, N_AVX3_DL)
#endif
#if HWY_TARGETS & HWY_AVX3
    BULBFARM_ADD_TARGET(HWY_AVX3, N_AVX3)
#endif
#if HWY_TARGETS & HWY_AVX2
    BULBFARM_ADD_TARGET(HWY_AVX2, N_AVX2)
#endif
#if HWY_TARGETS & HWY_SSE4
    BULBFARM_ADD_TARGET(HWY_SSE4, N_SSE4)
#endif
#undef BULBFARM_ADD_TARGET
    list.push_back(HWY_STATIC_DISPATCH(scalar_entry)());
    return list;
  }();
  return entries;
}

const KernelEntry& find_kernel(const std::string& simd) {
  const auto& entries = kernel_entries();
  if (simd == "auto") return entries.front();
  std::string names;
  for (const auto& e : entries) {
    if (e.name == simd) return e;
    names += (names.empty() ? "" : ", ") + e.name;
  }
  throw bad_input("unknown or unsupported SIMD target '" + simd + "'", "this CPU supports: auto, " + names);
}

}  // namespace bulbfarm
#endif  // HWY_ONCE
