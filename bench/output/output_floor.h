// The floor of a frame's default output: the work no implementation around OpenEXR, OpenColorIO and SHA-1
// can skip while it keeps the output's promises (every pass lossless, the PNG through the display tables,
// within a code value of the exact transform, the file proven by decoding it, the pixel hash and the seal).
// Each part is the library call alone on buffers prepared beforehand, so the sum is a lower bound of
// write_exr + write_png. Not a test.
#pragma once

#include <algorithm>
#include <chrono>
#include <string>

#include "base/measure.h"
#include "renderer/render/film.h"

namespace bulbfarm::bench {

// Best of `repetitions` runs of f, in seconds: the machine is shared, and the fastest run is the one least
// disturbed.
template <class F>
double best_of(int repetitions, F&& f) {
  double best = 1e30;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    f();
    best = std::min(best, seconds_since(start));
  }
  return best;
}

struct OutputFloor {
  double half_conversion = 0;  // float -> half of the half channels (the film is float)
  double exr_encode = 0;       // OpenEXR, the default method and layout, into memory, one thread
  double exr_decode = 0;       // the proving decode of those bytes, into the file's own types
  double sha1 = 0;             // SHA-1 of the canonical pixels and of the file's bytes
  double display = 0;          // the display tables (default display and view) on RGBA: DisplayLut::apply
  double sum() const { return half_conversion + exr_encode + exr_decode + sha1 + display; }
};

// Best of `repetitions` for each part, on one thread.
OutputFloor measure_output_floor(const Film& film, int repetitions);

}  // namespace bulbfarm::bench
