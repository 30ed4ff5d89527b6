// Instantiates fractal_de (renderer/shapes/fractal_orbit.h) for the lane types the tracer of one SIMD
// target uses (per_target/trace.cpp): the target's one- and two-vector types, and on the static target
// float and double for the scalar reference. Compiled once per target, like the tracer, and beside it.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "renderer/render/per_target/fractal.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "renderer/shapes/fractal_orbit.h"

// This unit's target only; the static target only in the static unit (another target's unit may name it).
#if HWY_TARGET == BULBFARM_ONE_TARGET && (defined(BULBFARM_STATIC_UNIT) || HWY_TARGET != HWY_STATIC_TARGET)
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR && HWY_TARGET != HWY_EMU128
template DeSample<Simd<hn::ScalableTag<float>>> fractal_de(const Fractal&,
                                                           const Vec3<Simd<hn::ScalableTag<float>>>&);
template InteriorSample<Simd<hn::ScalableTag<float>>> fractal_interior(
    const Fractal&, const Vec3<Simd<hn::ScalableTag<float>>>&);
template DeSample<Simd<hn::ScalableTag<double>>> fractal_de(const Fractal&,
                                                            const Vec3<Simd<hn::ScalableTag<double>>>&);
template InteriorSample<Simd<hn::ScalableTag<double>>> fractal_interior(
    const Fractal&, const Vec3<Simd<hn::ScalableTag<double>>>&);
#if HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
template DeSample<Simd2<hn::ScalableTag<float>>> fractal_de(const Fractal&,
                                                            const Vec3<Simd2<hn::ScalableTag<float>>>&);
template InteriorSample<Simd2<hn::ScalableTag<float>>> fractal_interior(
    const Fractal&, const Vec3<Simd2<hn::ScalableTag<float>>>&);
template DeSample<Simd2<hn::ScalableTag<double>>> fractal_de(const Fractal&,
                                                             const Vec3<Simd2<hn::ScalableTag<double>>>&);
template InteriorSample<Simd2<hn::ScalableTag<double>>> fractal_interior(
    const Fractal&, const Vec3<Simd2<hn::ScalableTag<double>>>&);
#endif
#endif
#if HWY_TARGET == HWY_STATIC_TARGET
template DeSample<float> fractal_de(const Fractal&, const Vec3<float>&);
template InteriorSample<float> fractal_interior(const Fractal&, const Vec3<float>&);
template DeSample<double> fractal_de(const Fractal&, const Vec3<double>&);
template InteriorSample<double> fractal_interior(const Fractal&, const Vec3<double>&);
#endif

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif  // HWY_TARGET == BULBFARM_ONE_TARGET
