// The zoom finder: plans a zoom-in path that keeps fine structure in view, scale by scale, and writes it
// as an ordinary timeline (per-frame camera keys, iterations ramping with depth) that `check` accepts and
// a person can edit.
//
// Each level renders a small probe of the current view with the real renderer, scores candidate
// sub-regions one zoom step smaller (coverage near one half, so the fractal's edge stays in view; spread of
// depth and of normals; a penalty where the luminance gradients all point one way, which is what the
// bulb's stretched regions look like), and moves toward the best whose next view is watchable, backing up a
// level where none is (find_zoom.cpp: the search): the next target is where the ray through
// that region's centre meets the surface, the next camera lies on that same ray (so it is in free space,
// the ray having reached the surface unobstructed). The path between levels is a Catmull-Rom curve in log
// distance, so the zoom runs at a constant apparent speed.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "base/json_doc.h"  // Json

namespace bulbfarm {

// What the search found (plan_zoom fills it when ZoomPlanOptions::report is set).
struct ZoomPlanReport {
  bool watchable = false;  // every level's view within the coverage and coherence bounds (find_zoom.cpp)
  int probes = 0;          // views rendered to look ahead
  // The scene's render.epsilon_floor, where it would have held the last frames' epsilon up (flattening
  // their detail) and the plan lowered it (to lowered_floor, in the timeline written); 0 if not.
  double scene_floor = 0, lowered_floor = 0;
};

struct ZoomPlanOptions {
  double depth = 1e-5;  // end distance / start distance, in [kMinZoomDepth, 1)
  int frames = 300;     // >= 2
  uint64_t seed = 1;    // jitters the candidate regions: another seed, another path; the same, the same
  double step = 4;      // zoom factor per level (each level probes a region 1/step of the view)
  int probe_width = 192, probe_height = 108;  // the probes' resolution
  int threads = 0;                            // render threads for the probes (0: all cores)
  // Zoom into any surface; by default only a fractal's (a sphere's or a box's edge is no zoom to watch).
  bool allow_plain = false;
  // Called for each level of the planned path, once it is planned, with (level, levels, a line describing
  // it).
  std::function<void(int, int, const std::string&)> progress;
  ZoomPlanReport* report = nullptr;
};

inline constexpr double kMinZoomDepth = 1e-12;  // double precision holds about 16 digits of a coordinate

class Timeline;

// Plans the zoom into `source` as at its first frame (a plain scene is a timeline too) and returns the new
// timeline's JSON: that scene with "version": 1, output.frames [0, frames - 1], render.shadow_reach
// relative unless set, per-frame camera keys and the iteration tracks. Bad options, or a scene with no
// surface (no fractal surface, unless allow_plain) in view: Error(kBadInput) naming them.
Json plan_zoom(const Timeline& source, const ZoomPlanOptions& options);

}  // namespace bulbfarm
