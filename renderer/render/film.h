// The rendered frame: scene-linear RGBA (Linear Rec.709 primaries, premultiplied by alpha) plus passes.
// Plain row-major float planes, top row first. The image/ module turns it into files and hashes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

namespace bulbfarm {

// Film planes are big (4 bytes x pixels each) and written once per frame. Pages of this size are asked for
// as transparent huge pages: first-touch page faults on 4 KiB pages were over half the cost of writing the
// film in a VM (a 1080p frame's film is ~20,000 of them). Falls back to ordinary pages where the kernel
// has no THP. Defined in film.cpp.
void* allocate_film_memory(size_t bytes);
void free_film_memory(void* p, size_t bytes) noexcept;

// A film's channel plane: a view of `size` floats inside the film's one block (Film owns the memory).
class FilmPlane {
 public:
  float* data() { return data_; }
  const float* data() const { return data_; }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  float& operator[](size_t i) { return data_[i]; }
  float operator[](size_t i) const { return data_[i]; }
  float* begin() { return data_; }
  float* end() { return data_ + size_; }
  const float* begin() const { return data_; }
  const float* end() const { return data_ + size_; }

 private:
  friend struct Film;
  float* data_ = nullptr;
  size_t size_ = 0;
};

struct Film {
  int width = 0;
  int height = 0;
  // One plane per channel, width*height floats each. Channel order is the EXR order used everywhere.
  // R,G,B,A: filtered over the pixel's samples (alpha = coverage). Z: camera distance of the pixel's first
  // sample (infinity where it missed). N.X/N.Y/N.Z: world normal of the first sample (0 where it missed).
  // steps / iterations: sphere-tracing steps and DE iterations summed over the pixel's samples.
  // interior.period / interior.attraction (the interior pass): where the first sample lies on a cut face
  // coloured by period (docs/interior.md), the period of the cycle its orbit is attracted to and the
  // cycle's attraction rate (0 at a component's centre, toward 1 at its wall); a cut face with no cycle
  // found is period 0, attraction 1; every other pixel 0, 0. Only films of frames that colour cut faces
  // have these two planes (the others leave them empty: has(kInteriorPeriod) is false).
  static constexpr const char* kChannels[] = {"R",
                                              "G",
                                              "B",
                                              "A",
                                              "Z",
                                              "N.X",
                                              "N.Y",
                                              "N.Z",
                                              "steps",
                                              "iterations",
                                              "interior.period",
                                              "interior.attraction"};
  static constexpr int kChannelCount = 12;
  // The channels every film has (all of bulbfarm 0.2's EXRs, and the pixel hash's versions 1 and 2).
  static constexpr int kBaseChannelCount = 10;
  enum Channel {
    kR,
    kG,
    kB,
    kA,
    kZ,
    kNX,
    kNY,
    kNZ,
    kSteps,
    kIterations,
    kInteriorPeriod,
    kInteriorAttraction
  };

  // The planes lie in one block, channel after channel, plane c at c x width x height floats from the
  // first: so R, G, B, A are one width x height x 4 array with a constant channel stride, which Python
  // views without a copy (python/, Frame.rgba). A film without the interior planes has none of their memory.
  FilmPlane planes[kChannelCount];

  Film() = default;
  // All zero; the interior planes only with `interior`.
  Film(int w, int h, bool interior = false);
  // Every value undefined until written; for producers that write every pixel of every plane (zeroing
  // ~40 MB per 1080p frame first was a measurable share of a frame's time).
  static Film uninitialized(int w, int h, bool interior = false);
  Film(const Film& other);
  Film& operator=(const Film& other);
  Film(Film&& other) noexcept { swap(other); }
  Film& operator=(Film&& other) noexcept {
    Film(std::move(other)).swap(*this);
    return *this;
  }
  ~Film() { free_film_memory(block_, block_floats_ * sizeof(float)); }
  void swap(Film& other) noexcept;
  static constexpr int channel_count(bool interior) { return interior ? kChannelCount : kBaseChannelCount; }
  bool has(Channel c) const { return !planes[c].empty(); }
  float& at(Channel c, int x, int y) { return planes[c][static_cast<size_t>(y) * width + x]; }
  float at(Channel c, int x, int y) const { return planes[c][static_cast<size_t>(y) * width + x]; }

 private:
  float* block_ = nullptr;  // every plane's memory (allocate_film_memory)
  size_t block_floats_ = 0;
};

// What a frame's files say about where they came from (EXR attributes, records).
struct FrameMetadata {
  int frame = 0;
  double fps = 30;
  std::string scene_hash;         // SHA-1 of the canonical frame description
  std::string build_fingerprint;  // version, compiler, SIMD target, precision
};

}  // namespace bulbfarm
