// The scene as the kernels see it: a flat CSG program with baked world transforms, world bounds per root,
// and the lights' geometry. Plain data, built once per frame by render/renderer.cpp (build_kernel_scene);
// every value is kept in both precisions so a kernel never converts a double in its inner loop.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "renderer/proxies/cells.h"
#include "renderer/proxies/proxy_bvh.h"
#include "renderer/scene/limits.h"
#include "renderer/shapes/registry.h"

namespace bulbfarm {

template <class T>
struct Affine {  // p_local = m * (p_world - t); distances scale back by `scale`
  T m[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  T t[3] = {0, 0, 0};
  T scale = 1;
  bool identity = true;
};

// The program walks the object tree in order: kOpen where a CSG node starts, its children, kClose where it
// ends. A leaf's value, and a node's once closed, folds at once into the running value of the innermost open
// node (at the top level: the scene's union). So the evaluation holds one value per open node, whatever
// the number of operands or roots.
struct KernelNode {
  enum Kind : uint8_t { kShape, kOpen, kClose };
  // How the value joins its parent's running value; a first operand starts it.
  enum Fold : uint8_t { kFirst, kUnion, kIntersection, kDifference, kSmoothUnion };
  Kind kind = kShape;
  Fold fold = kFirst;  // kShape, kClose
  ShapeParams shape;   // kShape only
  Affine<float> xf_f;
  Affine<double> xf_d;
  float smooth_f = 0;  // fold kSmoothUnion: the parent's blend radius in world units
  double smooth_d = 0;
  float object_f = 0;  // kShape: index of the leaf (material lookup), as the float the kernel carries
  double object_d = 0;
  // fold kDifference: the running value is a fractal that colours its cut faces (Fractal::colour_cut), so
  // where this operand cuts it, the face is marked for the tracer (kCutFaceTrap).
  bool marks_cut = false;

  template <class T>
  const Affine<T>& xf() const {
    if constexpr (sizeof(T) == 4)
      return xf_f;
    else
      return xf_d;
  }
};

// One operand of the scene's top-level union: a top-level object, or a child of a top-level union (unions
// are flattened, which leaves every distance as it was), with its slice of the program and its proxy, a
// sphere that holds its surface.
struct KernelRoot {
  uint32_t begin = 0, end = 0;  // program[begin, end)
  BoundSphere proxy;
  // A leaf whose shape has a bounding box (a box, a Mandelbox: its sphere holds 2.7 times the cube's
  // volume): rays meet the proxy only where they cross both the sphere and this box, in the leaf's frame
  // (program[begin].xf), of these half sizes.
  bool box = false;
  float box_half_f[3] = {0, 0, 0};
  double box_half_d[3] = {0, 0, 0};

  // render.proxies "cells", a fractal leaf: the cells of its own frame (program[begin].xf) that may hold
  // surface. Rays meet the root only where they cross a cell, inside the sphere (and box) as above.
  std::shared_ptr<const CellShell> cells;

  template <class T>
  const T* box_half() const {
    if constexpr (sizeof(T) == 4)
      return box_half_f;
    else
      return box_half_d;
  }
};

// How rays meet the roots (render.proxies, resolved for the frame by build_kernel_scene).
//   kOff:    every step evaluates the whole program, inside the union of the bounds.
//   kBounds: a ray marches only inside the intervals where it crosses roots' proxies and jumps the gaps; a
//            step evaluates only the roots whose interval holds it; a shading point evaluates the roots
//            whose proxy holds it, and those nearer than the nearest value found so far.
//   kCells:  as kBounds, and a root with cells (KernelRoot::cells) has one interval per run of cells a ray
//            crosses: the march jumps the empty cells too.
enum class KernelProxies : uint8_t { kOff, kBounds, kCells };

struct KernelLight {
  bool directional = true;
  double to_light[3] = {0, 1, 0};  // directional: unit vector toward the light
  double position[3] = {0, 0, 0};  // point
  bool shadows = true;
  double softness = 0;
};

struct MarchRecord;  // renderer/kernel/march_record.h

struct KernelSettings {
  double eps_per_t = 1e-3;  // epsilon = max(eps_per_t * t, eps_floor): detail x pixel angle
  double eps_floor = 1e-12;
  int max_steps = 300;
  double max_distance = 100;  // world units (scene.h's Lengths are resolved by build_kernel_scene)
  int refine_steps = 4;
  double relaxation = 1;
  double normal_offset = 0.5;
  int ao_samples = 5;
  // AO reach and shadow reach at a hit t: world + per_t * t (a Length's units resolved for this frame).
  double ao_world = 0, ao_per_t = 0.02;
  double ao_strength = 1;
  int shadow_steps = 160;
  double shadow_world = 1e30, shadow_per_t = 0;  // unset: the scene's bounds end every shadow ray first
  // Mixed precision (KernelScene::camera_relative): the distance error the DE's float iterations may add,
  // as a fraction of the epsilon at the point (scene_de.h). Normals are differences of the DE half an
  // epsilon apart, so they see this error doubled per epsilon: at 1/64 the main job's last frame (at
  // 320x180) had 0.4% of its pixels off double's by over 0.02, at 1/1024 0.06%, for 7% more time.
  double mixed_tolerance = 1.0 / 1024;
  double view_distance = 1;         // the scene DE at the camera, what relative lengths are multiples of
  bool time_primary_march = false;  // KernelCounters::primary_march_ns (see RenderOptions)
  // The benchmark's record of the primary march (see RenderOptions); written by one thread only.
  MarchRecord* record_primary_march = nullptr;
};

struct KernelScene {
  std::vector<KernelNode> program;  // at most kMaxCsgNesting - 1 nodes open at once (see KernelNode)
  std::vector<KernelRoot> roots;    // the program's top-level operands, in program order
  std::vector<BoundSphere> bounds;  // world bounding spheres whose union holds the scene (rays start there)
  KernelProxies proxies = KernelProxies::kOff;
  // With proxies in a scene of many roots: which roots a ray can meet (built by render_frame; may be null).
  std::shared_ptr<const ProxyBvh> bvh;
  // kCells: what the roots' shells of cells took to build for this frame (0 when all came from the cache).
  size_t cell_shells_built = 0;
  double cell_build_seconds = 0;
  std::vector<KernelLight> lights;
  KernelSettings settings;
  bool colours_cut_faces = false;  // a leaf's Fractal::colour_cut is set
  // Mixed precision (render.precision "mixed"; build_frame): the march runs in float on positions relative
  // to `origin` (the camera). Every position the tracer reads (rays, bounds, proxies, point lights) is
  // then relative to it, and the DE adds it back in double (scene_de.h). The program keeps world frames.
  bool camera_relative = false;
  double origin[3] = {0, 0, 0};
};

// Structure-of-arrays batch of rays in one precision. Rays in a batch are ordered so that consecutive
// runs of lanes are neighbouring pixels (coherent packets).
template <class T>
struct RayBatch {
  size_t count = 0;
  std::vector<T> ox, oy, oz, dx, dy, dz;
  // Grows only and does not clear: every ray is written before it is traced (buffers are reused per thread).
  void resize(size_t n) {
    count = n;
    for (auto* v : {&ox, &oy, &oz, &dx, &dy, &dz})
      if (v->size() < n) v->resize(n);
  }
};

// What tracing leaves per ray, for the shared scalar compose step.
template <class T>
struct GBuffer {
  std::vector<T> hit, t, nx, ny, nz, trap, object, ao, steps, iterations;
  std::array<std::vector<T>, kMaxLights> visibility;
  // Grows only: tracing writes every field of every ray (visibility for each light of the scene).
  void resize(size_t n, size_t lights) {
    for (auto* v : {&hit, &t, &nx, &ny, &nz, &trap, &object, &ao, &steps, &iterations})
      if (v->size() < n) v->resize(n);
    for (size_t i = 0; i < lights && i < visibility.size(); ++i)
      if (visibility[i].size() < n) visibility[i].resize(n);
  }
};

struct KernelCounters {
  uint64_t de_evaluations = 0;      // active lanes per DE call (a march step, a shading sample)
  uint64_t object_evaluations = 0;  // active lanes per root evaluated (with proxies off, all of them)
  uint64_t de_iterations = 0;
  uint64_t primary_de_iterations = 0;
  uint64_t lane_slots = 0;        // lanes per DE call, active or not
  uint64_t primary_march_ns = 0;  // thread time inside the primary-ray march, summed over threads
  void add(const KernelCounters& o) {
    de_evaluations += o.de_evaluations;
    object_evaluations += o.object_evaluations;
    de_iterations += o.de_iterations;
    primary_de_iterations += o.primary_de_iterations;
    lane_slots += o.lane_slots;
    primary_march_ns += o.primary_march_ns;
  }
};

// The roots' proxy spheres, in root order: what ProxyBvh is built over.
inline std::vector<BoundSphere> root_proxies(const KernelScene& scene) {
  std::vector<BoundSphere> out;
  out.reserve(scene.roots.size());
  for (const KernelRoot& root : scene.roots) out.push_back(root.proxy);
  return out;
}

}  // namespace bulbfarm
