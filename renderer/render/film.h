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
  static constexpr const char* kChannels[] = {"R",   "G",   "B",   "A",     "Z",
                                              "N.X", "N.Y", "N.Z", "steps", "iterations"};
  static constexpr int kChannelCount = 10;
  enum Channel { kR, kG, kB, kA, kZ, kNX, kNY, kNZ, kSteps, kIterations };

  std::vector<float, FilmAllocator<float>> planes[kChannelCount];

  Film() = default;
  Film(int w, int h) : width(w), height(h) {  // all zero
    for (auto& p : planes) p.assign(static_cast<size_t>(w) * h, 0.0f);
  }
  // Every value undefined until written; for producers that write every pixel of every plane.
  static Film uninitialized(int w, int h) {
    Film f;
    f.width = w;
    f.height = h;
    for (auto& p : f.planes) p.resize(static_cast<size_t>(w) * h);
    return f;
  }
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
