// The rendered frame: scene-linear RGBA (Linear Rec.709 primaries, premultiplied by alpha) plus passes.
// Plain row-major float planes, top row first. The image/ module turns it into files and hashes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace bulbfarm {

// Film planes are big (4 bytes x pixels each) and written once per frame. Pages of this size are asked for
// as transparent huge pages: first-touch page faults on 4 KiB pages were over half the cost of writing the
// film in a VM (a 1080p frame's film is ~20,000 of them). Falls back to ordinary pages where the kernel
// has no THP. Defined in film.cpp.
void* allocate_film_memory(size_t bytes);
void free_film_memory(void* p, size_t bytes) noexcept;

// The film's allocator: resize() leaves floats uninitialised, because the renderer writes every pixel and
// zeroing ~40 MB per 1080p frame first was a measurable share of a frame's time.
template <class T>
struct FilmAllocator {
  using value_type = T;
  FilmAllocator() = default;
  template <class U>
  FilmAllocator(const FilmAllocator<U>&) noexcept {}
  T* allocate(size_t n) { return static_cast<T*>(allocate_film_memory(n * sizeof(T))); }
  void deallocate(T* p, size_t n) noexcept { free_film_memory(p, n * sizeof(T)); }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (sizeof...(Args) > 0)
      ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    else
      ::new (static_cast<void*>(p)) U;
  }
  template <class U>
  bool operator==(const FilmAllocator<U>&) const noexcept {
    return true;
  }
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

  std::vector<float, FilmAllocator<float>> planes[kChannelCount];

  Film() = default;
  // All zero; the interior planes only with `interior`.
  Film(int w, int h, bool interior = false) : width(w), height(h) {
    for (int c = 0; c < channel_count(interior); ++c) planes[c].assign(static_cast<size_t>(w) * h, 0.0f);
  }
  // Every value undefined until written; for producers that write every pixel of every plane.
  static Film uninitialized(int w, int h, bool interior = false) {
    Film f;
    f.width = w;
    f.height = h;
    for (int c = 0; c < channel_count(interior); ++c) f.planes[c].resize(static_cast<size_t>(w) * h);
    return f;
  }
  static constexpr int channel_count(bool interior) { return interior ? kChannelCount : kBaseChannelCount; }
  bool has(Channel c) const { return !planes[c].empty(); }
  float& at(Channel c, int x, int y) { return planes[c][static_cast<size_t>(y) * width + x]; }
  float at(Channel c, int x, int y) const { return planes[c][static_cast<size_t>(y) * width + x]; }
};

// What a frame's files say about where they came from (EXR attributes, records).
struct FrameMetadata {
  int frame = 0;
  double fps = 30;
  std::string scene_hash;         // SHA-1 of the canonical frame description
  std::string build_fingerprint;  // version, compiler, SIMD target, precision
};

}  // namespace bulbfarm
