// What a frame looks like, in numbers: how much of it is surface, how much is crushed to black on the
// display, and whether its detail runs every way or all one way (the stretched "whipped cream" regions of
// the bulb, which read as parallel streaks). The zoom finder scores candidate regions with these, and
// `bulbfarm look` reports them for a timeline's frames.
#pragma once

#include <vector>

#include "renderer/image/image_io.h"
#include "renderer/render/film.h"

namespace bulbfarm {

// A display luminance plane: relative luminance (Rec.709 weights) of the displayed colour, after the sRGB
// decoding a display applies, so 0.02 is what a viewer sees as near black. Row-major, top row first.
struct LumaPlane {
  int width = 0, height = 0;
  std::vector<float> y;
  float at(int px, int py) const { return y[static_cast<size_t>(py) * width + px]; }
};
LumaPlane display_luminance(const Film& film, const DisplayOptions& display = {});

// A rectangle of pixels [x0, x1) x [y0, y1).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// Energy-weighted structure-tensor coherence of the luminance gradients inside `r`: the central-difference
// gradients' outer products summed (so strong edges weigh more), then (l1 - l2) / (l1 + l2) of the sum's
// eigenvalues. 0: gradients point every way; 1: all along one direction. 0 for a flat region.
double gradient_coherence(const LumaPlane& luma, const PixelRect& r);

struct FrameLook {
  double coverage = 0;       // mean alpha: the share of the frame that is surface
  double dark_fraction = 0;  // share of pixels with display luminance below kDarkLuminance
  double coherence = 0;      // gradient_coherence over the whole frame
};
inline constexpr double kDarkLuminance = 0.02;

FrameLook measure_look(const Film& film, const DisplayOptions& display = {});

// How far two renders of one frame are apart (mixed precision against double: its test and its benchmark).
struct FilmDifference {
  double mean_rgb = 0;   // mean |dR| + |dG| + |dB| over 3
  double over_0_02 = 0;  // share of pixels with a channel off by more than 0.02
  // Angles between normals where both hit the same sheet (depths within 0.1%), degrees: the 99.9th
  // percentile and the largest (a pixel where the DE's gradient nearly vanishes, a cusp: either is noise).
  double angle_p999 = 0, angle_max = 0;
  double coverage = 0;  // share of pixels covered (alpha > 0.5) in one and not the other
};
// RGB compared as scene-linear values, or (`display`) as write_png shows them, display-encoded in [0, 1].
FilmDifference film_difference(const Film& a, const Film& b, bool display);

}  // namespace bulbfarm
