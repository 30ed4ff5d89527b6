// The tracing kernel of one SIMD target (BULBFARM_ONE_TARGET, set by renderer/CMakeLists.txt, which
// compiles this file once per target so that the targets' compilations run side by side), instantiated
// from the one templated kernel (kernel/trace.h); on the static target also the scalar reference.
// kernel_dispatch.cpp gathers the entries into the table render_frame chooses from.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "renderer/render/per_target/trace.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "renderer/kernel/trace.h"
#include "renderer/render/kernels.h"

// This unit's target only; the static target only in the static unit (another target's unit may name it).
#if HWY_TARGET == BULBFARM_ONE_TARGET && (defined(BULBFARM_STATIC_UNIT) || HWY_TARGET != HWY_STATIC_TARGET)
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

// The vector of points i.. of the SoA arrays, padded past n with the last point.
template <class F, class T>
Vec3<F> padded_points(const T* x, const T* y, const T* z, size_t i, size_t n) {
  constexpr size_t kLanes = LaneTraits<F>::kLanes;
  T px[kLanes], py[kLanes], pz[kLanes];
  for (size_t j = 0; j < kLanes; ++j) {
    const size_t k = i + j < n ? i + j : n - 1;
    px[j] = x[k];
    py[j] = y[k];
    pz[j] = z[k];
  }
  return {LaneTraits<F>::load(px), LaneTraits<F>::load(py), LaneTraits<F>::load(pz)};
}

template <class F, class T>
void de_with(const KernelScene& s, const T* x, const T* y, const T* z, size_t n, T* d) {
  constexpr size_t kLanes = LaneTraits<F>::kLanes;
  size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {  // whole vectors straight from the arrays
    const Vec3<F> p(LaneTraits<F>::load(x + i), LaneTraits<F>::load(y + i), LaneTraits<F>::load(z + i));
    LaneTraits<F>::store(scene_de(s, p).d, d + i);
  }
  for (; i < n; i += kLanes) {  // the rest
    T out[kLanes];
    LaneTraits<F>::store(scene_de(s, padded_points<F>(x, y, z, i, n)).d, out);
    for (size_t j = 0; j < kLanes && i + j < n; ++j) d[i + j] = out[j];
  }
  clean_upper_state();
}

template <class F, class T>
void interior_with(const Fractal& f, const T* x, const T* y, const T* z, size_t n, InteriorProbe* out) {
  constexpr size_t kLanes = LaneTraits<F>::kLanes;
  for (size_t i = 0; i < n; i += kLanes) {
    T d[kLanes], period[kLanes], rate[kLanes], iterations[kLanes];
    const InteriorSample<F> s = fractal_interior(f, padded_points<F>(x, y, z, i, n));
    LaneTraits<F>::store(s.de.d, d);
    LaneTraits<F>::store(s.period, period);
    LaneTraits<F>::store(s.rate, rate);
    LaneTraits<F>::store(s.de.iterations, iterations);
    for (size_t j = 0; j < kLanes && i + j < n; ++j)
      out[i + j] = {static_cast<double>(d[j]), static_cast<double>(period[j]), static_cast<double>(rate[j]),
                    static_cast<double>(iterations[j])};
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
  e.interior_f32 = &interior_with<W<float>, float>;
  e.interior_f64 = &interior_with<W<double>, double>;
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
  e.interior_f32 = &interior_with<float, float>;
  e.interior_f64 = &interior_with<double, double>;
  return e;
}
#endif

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif  // HWY_TARGET == BULBFARM_ONE_TARGET
