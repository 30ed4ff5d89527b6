// The compiled kernels: one entry per SIMD target this CPU can run (best first), then "scalar".
// per_target/trace.cpp instantiates the one templated kernel (kernel/trace.h) for each of them.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "renderer/kernel/kernel_scene.h"
#include "renderer/scene/scene.h"

namespace bulbfarm {

// What an interior object's estimate finds at a point (fractal.h's InteriorSample, for tests and tools).
struct InteriorProbe {
  double distance = 0, period = 0, rate = 0, iterations = 0;
};

struct KernelEntry {
  std::string name;  // "AVX3x2", "AVX3", "AVX2x2", "AVX2", "SSE4", ... or "scalar"
  std::string isa;   // the Highway target it runs on ("AVX3" for "AVX3x2"); "scalar" for scalar
  size_t lanes_f32 = 1, lanes_f64 = 1;
  void (*trace_f32)(const KernelScene&, const RayBatch<float>&, GBuffer<float>&, KernelCounters&) = nullptr;
  void (*trace_f64)(const KernelScene&, const RayBatch<double>&, GBuffer<double>&, KernelCounters&) = nullptr;
  // The scene DE at n points (SoA x, y, z): for the shells of cells, the tests and the benchmark.
  void (*de_f32)(const KernelScene&, const float* x, const float* y, const float* z, size_t n,
                 float* d) = nullptr;
  void (*de_f64)(const KernelScene&, const double* x, const double* y, const double* z, size_t n,
                 double* d) = nullptr;
  // An interior fractal's estimate at n points, in each precision.
  void (*interior_f32)(const Fractal&, const float* x, const float* y, const float* z, size_t n,
                       InteriorProbe* out) = nullptr;
  void (*interior_f64)(const Fractal&, const double* x, const double* y, const double* z, size_t n,
                       InteriorProbe* out) = nullptr;
};

// The kernel's view of a scene: the CSG program with world transforms and bounds, lights, settings.
// `materials` (optional) receives each leaf's material, indexed by the leaf's object id.
KernelScene build_kernel_scene(const Scene& scene, std::vector<const Material*>* materials = nullptr);
// The kernel scene render_frame traces for this scene (before proxies' BVH): build_kernel_scene's, made
// camera-relative where the frame is mixed, so the points its DE takes are relative to the camera.
KernelScene frame_kernel_scene(const Scene& scene);

// Entries this CPU supports, best first; the last is always "scalar".
const std::vector<KernelEntry>& kernel_entries();
// "auto" = the first entry; else the entry of that name. Throws Error(kBadInput) listing what exists.
const KernelEntry& find_kernel(const std::string& simd);

}  // namespace bulbfarm
