// Instantiates fractal_de (renderer/shapes/fractal_orbit.h) for every lane type the tracer uses
// (kernel_dispatch.cpp): each SIMD target's one- and two-vector types, and float and double for the scalar
// reference on the static target. A unit of its own so that it compiles beside the tracer's.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "renderer/render/fractal_dispatch.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "renderer/shapes/fractal_orbit.h"

HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR && HWY_TARGET != HWY_EMU128
template DeSample<Simd<hn::ScalableTag<float>>> fractal_de(const Fractal&,
                                                           const Vec3<Simd<hn::ScalableTag<float>>>&);
template DeSample<Simd<hn::ScalableTag<double>>> fractal_de(const Fractal&,
                                                            const Vec3<Simd<hn::ScalableTag<double>>>&);
#if HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
template DeSample<Simd2<hn::ScalableTag<float>>> fractal_de(const Fractal&,
                                                            const Vec3<Simd2<hn::ScalableTag<float>>>&);
template DeSample<Simd2<hn::ScalableTag<double>>> fractal_de(const Fractal&,
                                                             const Vec3<Simd2<hn::ScalableTag<double>>>&);
#endif
#endif
#if HWY_TARGET == HWY_STATIC_TARGET
template DeSample<float> fractal_de(const Fractal&, const Vec3<float>&);
template DeSample<double> fractal_de(const Fractal&, const Vec3<double>&);
#endif

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
