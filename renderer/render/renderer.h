// Renders one frame: Scene (plain values) -> Film. A pure function of (scene, frame number, build):
// threads, tile order and the SIMD path never change a pixel.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "renderer/render/film.h"
#include "renderer/scene/scene.h"

namespace bulbfarm {

struct MarchRecord;  // renderer/kernel/march_record.h

struct RenderOptions {
  RenderOptions() = default;
  RenderOptions(int threads_, std::string simd_ = "auto") : threads(threads_), simd(std::move(simd_)) {}

  int threads = 0;            // 0: all cores
  std::string simd = "auto";  // "auto", "scalar", or a Highway target name ("SSE4", "AVX2", "AVX3", ...)
  // Called with the fraction of tiles done (about every 2%), from whichever render thread finished the
  // tile: it must be thread-safe. Never affects pixels.
  std::function<void(double)> progress;
  // If set, checked before each tile (a tile takes milliseconds): once true, the remaining tiles are skipped
  // and render_frame throws Error(kInterrupted). Python's KeyboardInterrupt sets it (python/).
  const std::atomic<bool>* cancel = nullptr;
  // Measure the thread time spent marching primary rays (RenderStats::primary_march_seconds), for the
  // benchmark: two clock reads per packet, about 3% of a scalar frame, so off unless asked for.
  bool time_primary_march = false;
  // If set, receives the points of the primary march's DE calls (see MarchRecord), for the benchmark's
  // replay of them through the DE alone. Needs threads == 1.
  MarchRecord* record_primary_march = nullptr;
  // With proxies, scenes of at least this many roots get Embree's BVH over them (proxies/proxy_bvh.h);
  // below it a packet tests every root, which is cheaper than a query per ray (`bench --proxies` measures
  // the crossover between 64 and 256 spheres). Never affects pixels: tests and the benchmark move it to
  // compare the two ways.
  size_t proxy_bvh_min_roots = 128;
};

struct RenderStats {
  uint64_t rays = 0;                   // primary samples traced
  uint64_t de_evaluations = 0;         // calls of the scene distance estimator, all ray kinds, per lane
  uint64_t object_evaluations = 0;     // roots evaluated by those calls, per lane (all of them, proxies off)
  uint64_t de_iterations = 0;          // fractal iterations inside those calls, per lane
  uint64_t primary_de_iterations = 0;  // of which spent marching primary rays
  uint64_t lane_slots = 0;  // lanes offered to SIMD DE calls (active or not): utilisation = evals / slots
  double primary_march_seconds = 0;  // thread time marching primary rays, summed (0 unless timed)
  double seconds = 0;
  std::string simd_target;   // what actually ran: "scalar", "AVX2", ...
  std::string precision;     // "float", "mixed" or "double" (render.precision)
  double view_distance = 0;  // what relative lengths multiplied (scene.h: Length)
  std::string proxies;       // what render.proxies resolved to: "off", "bounds" or "cells"
  size_t proxy_roots = 0;    // roots with a proxy (0: proxies off)
  bool proxy_bvh = false;    // whether rays found their roots through Embree's BVH
  double proxy_build_seconds = 0;
  // render.proxies "cells": the roots' shells of cells (proxies/cells.h), cached across frames.
  size_t cell_roots = 0;          // roots with a shell
  size_t cells = 0;               // their cells
  size_t cell_bytes = 0;          // the shells' boxes and BVHs
  size_t cell_shells_built = 0;   // shells this frame built (not from the cache)
  double cell_build_seconds = 0;  // what building them took
};

// Throws Error(kBadInput) for an unknown --simd name or one this CPU cannot run, Error(kInterrupted) when
// options.cancel stops it.
Film render_frame(const Scene& scene, int frame, const RenderOptions& options, RenderStats* stats = nullptr);

// Whether render_frame needs more than float's coordinates for this scene (render.precision, or auto's
// deep-zoom rule): it traces in double, or mixed (a float march relative to the camera, the DE's first
// iterations in double). frame_precision says which: "float", "mixed" or "double", as RenderStats does.
bool renders_in_double(const Scene& scene);
std::string frame_precision(const Scene& scene);

// The frame's view distance: the scene DE at the camera, what relative lengths multiply (scene.h: Length).
double view_distance(const Scene& scene);

// The unit direction of the primary ray through image point (x, y) in pixels from the top left corner
// ((x + 0.5, y + 0.5) is the centre of pixel (x, y)), exactly as render_frame traces it.
Vec3d pixel_direction(const Scene& scene, double x, double y);

// The distance along the ray (origin, dir) at which the renderer's march first meets a surface (scalar,
// double precision), or nothing. `epsilon` (world units, the same all along the ray) is the surface's
// resolution: a fractal DE at finite iterations has no surface of its own (a Mandelbox's interior stays a
// little above 0), so aim with the epsilon of the frame that will look at the point: for a zoom, the
// pixel footprint at its end distance.
std::optional<double> cast_ray(const Scene& scene, const Vec3d& origin, const Vec3d& dir, double epsilon);

// The renderer's epsilon for a frame of this scene at distance t: detail x t x pixel angle.
double epsilon_at(const Scene& scene, double t);

// SIMD paths available on this CPU, best first, plus "scalar".
std::vector<std::string> available_simd_targets();
// The target "auto" picks on this CPU.
std::string best_simd_target();

}  // namespace bulbfarm
