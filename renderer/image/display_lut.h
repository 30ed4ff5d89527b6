// The display transform for 8-bit output, baked once from an OCIO processor into tables, so that a PNG
// costs a table lookup per pixel instead of the exact transform (OCIO's ACES output transform is most of
// write_png's time on a 720p frame; the tables a fraction of it: `bulbfarm_bench_output`).
//
// How it stays within a code value of the exact transform: the processor's optimized chain is split into
//   lead:   its leading matrices (a change of primaries), composed and applied exactly;
//   middle: everything up to the trailing per-channel operations, baked into a 3D table over a shaper
//           domain and interpolated tetrahedrally;
//   tail:   the trailing per-channel operations (for sRGB, the display encoding curve) together with the
//           rounding to 8 bits, kept exact: for each channel, the 255 values at which the code steps up.
// A whole-cube table fails where the encoding is steep (near black the sRGB curve's slope is 12.92, so a
// small error in display-linear light is several code values; the first attempt, the whole transform in one
// 65^3 table over a log2 shaper, was 8 code values off); with the curve exact, only the middle's smooth tone
// scale is interpolated.
// The shaper is the float's bit pattern read as an integer, offset so that 0 is 0: piecewise linear in the
// value within each octave, so the grid is even in stops (light's own scale) and the same for every channel,
// which puts the max/min switches of the ACES glow and red modifier (r = g, g = b, ...) on the tetrahedra's
// faces. It is continuous and monotone, which is all a shaper must be; baking and lookup use the same one.
// Pixels outside the table's domain (after the lead: a negative value, a non-finite one, or one brighter
// than the top of the table) take the exact processor, so no input is ever far off.
#pragma once

#include <OpenColorIO/OpenColorIO.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bulbfarm {

// The 8-bit code of a display-encoded value: 0 below 0 (and NaN), 255 from 1, else the nearest code.
uint8_t to_8bit(float v);

class DisplayLut {
 public:
  // The grid: `per_octave` cells in each octave of x + eps from eps = 2^eps_exponent up, `octaves` of them,
  // so the table covers x in [0, 2^(eps_exponent + octaves) - eps] with octaves x per_octave + 1 nodes a
  // side. Every power of two is a node: the shaper bends there (its slope in value halves from one octave
  // to the next), and a bend inside a cell is interpolated across (a grid of 81 nodes over 12 octaves, not
  // aligned to them, was up to 8 code values off on colours of saturation below 0.8). per_octave: a power
  // of two.
  struct Shape {
    int eps_exponent = -8;  // 0.0039: below it the grid is even in value (8 cells from 0 to eps)
    int octaves = 12;    // up to 16 - eps; brighter pixels (rare: the tone curve is white by then) go exact
    int per_octave = 8;  // 4 was up to 13 code values off on saturated colours, 3 below saturation 0.8
    int size() const { return octaves * per_octave + 1; }
  };

  // Bakes `processor` (scene-linear RGB in, display-encoded RGB out) into tables. Deterministic: the same
  // processor and shape give the same tables. Throws OCIO::Exception if OCIO cannot evaluate the parts.
  static DisplayLut bake(const OCIO_NAMESPACE::ConstProcessorRcPtr& processor, const Shape& shape);
  static DisplayLut bake(const OCIO_NAMESPACE::ConstProcessorRcPtr& processor) { return bake(processor, {}); }

  // `n` pixels of interleaved RGBA floats in; their R, G, B codes out, into bytes 0-2 of each 4-byte pixel
  // of `out` (byte 3, alpha, is not touched). What to_8bit(exact(rgb)) gives, to within a code value.
  void apply(const float* rgba, size_t n, uint8_t* out) const;

  // The largest code difference from the exact processor that bake() measured on 32768 points spread over
  // the table's domain (write_png uses the tables only if it is at most kMaxCheckedError). The probes are
  // mostly saturated colours, the table's hardest case: for the project's ACES view they find 4 (600000
  // of them 5, tests/test_display_lut.cpp), where colours up to saturation 0.8 and the main job's frames
  // are at most 1 off. A view with steps (a coarse 3D LUT file, say) fails the check and keeps the exact
  // processor.
  int checked_error() const { return checked_error_; }
  static constexpr int kMaxCheckedError = 6;

  // The tables as bytes (a cache file: DisplayOptions::lut_cache) and back. `processor` must be the one the
  // tables were baked from (the cache file is named by its cache ID); bytes that are not a whole, intact
  // table for it (a truncated or altered file: a SHA-1 trailer covers them) give nullopt.
  std::string serialize() const;
  static std::optional<DisplayLut> deserialize(std::string_view bytes,
                                               const OCIO_NAMESPACE::ConstProcessorRcPtr& processor);

  // The split, the grid and the self-check, e.g. "lead 1 matrices | middle 13 ops in a 97^3 grid (8 cells an
  // octave from 0.00390625 to 15.9961) | tail 1 per-channel ops, exact; self-check: at most 4 code values off".
  const std::string& describe() const { return description_; }

 private:
  // Tail: per channel, code k (1..255) starts at threshold[k]; a bin table over the values' ordered bits
  // gives the code at each bin's start, from which a lookup steps up (at most a step or two).
  struct Channel {
    std::array<float, 257> threshold{};  // threshold[0] = -inf, threshold[256] = +inf
    uint32_t key0 = 0;                   // ordered key of threshold[1]
    int shift = 0;                       // bin = (key - key0) >> shift
    std::vector<uint8_t> bin_code;
    uint8_t code(float m) const;
    void index();  // key0, shift and bin_code from the thresholds
  };
  void self_check();
  bool set_shape(const Shape& shape);  // false if out of range

  Shape shape_;
  int size_ = 0;
  float eps_ = 0.0f, top_ = 0.0f;
  float lead_[12] = {};  // 3x4 row-major: composed leading matrices and offsets (identity if none)
  uint32_t base_bits_ = 0;
  float inv_step_ = 0.0f;  // grid coordinate = (bits(x + eps) - base_bits_) * inv_step_
  // Elements left uninitialised on resize: the grid is 11 MB, always written in full (by OCIO or from a
  // file).
  template <class T>
  struct Uninitialised : std::allocator<T> {
    template <class U>
    struct rebind {
      using other = Uninitialised<U>;
    };
    template <class U>
    void construct(U* p) noexcept {
      ::new (static_cast<void*>(p)) U;
    }
  };
  std::vector<float, Uninitialised<float>> grid_;  // size^3 nodes x 3 middle outputs, red index fastest
  std::array<Channel, 3> tail_{};
  int checked_error_ = 0;
  std::string description_;
  OCIO_NAMESPACE::ConstCPUProcessorRcPtr exact_;  // for pixels outside the domain
};

}  // namespace bulbfarm
