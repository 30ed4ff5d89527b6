#include "renderer/render/film.h"

#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <new>
#include <utility>
#include <vector>

namespace bulbfarm {
namespace {
constexpr size_t kHugePage = size_t{2} << 20;
// Below this a plane is small enough that ordinary pages cost nothing worth saving.
constexpr size_t kHugeThreshold = kHugePage / 2;

size_t rounded(size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }

// Blocks of the last films freed, kept mapped for the next frame of the same size: a worker renders frame
// after frame, and each new mapping's first touch costs a page fault and the kernel's zeroing (about 5%
// of a 720p frame here). Bounded, so at most two films' worth of memory stays resident unused.
struct PlaneCache {
  static constexpr size_t kMaxPlanes = 2;
  std::mutex mutex;
  std::vector<std::pair<void*, size_t>> planes;  // (memory, rounded size)

  void* take(size_t size) {
    std::lock_guard<std::mutex> lock(mutex);
    for (auto it = planes.begin(); it != planes.end(); ++it)
      if (it->second == size) {
        void* p = it->first;
        planes.erase(it);
        return p;
      }
    return nullptr;
  }
  bool keep(void* p, size_t size) {
    std::lock_guard<std::mutex> lock(mutex);
    if (planes.size() >= kMaxPlanes) return false;
    planes.emplace_back(p, size);
    return true;
  }
};
// Never destroyed: film memory may be freed during static destruction.
PlaneCache& plane_cache() {
  static PlaneCache* cache = new PlaneCache;
  return *cache;
}
}  // namespace

void* allocate_film_memory(size_t bytes) {
  if (bytes < kHugeThreshold) {
    if (void* p = std::malloc(bytes ? bytes : 1)) return p;
    throw std::bad_alloc();
  }
  if (void* p = plane_cache().take(rounded(bytes))) return p;
  // Aligned to and a multiple of the huge page size, so the whole range can be backed by huge pages.
  void* p = std::aligned_alloc(kHugePage, rounded(bytes));
  if (!p) throw std::bad_alloc();
  ::madvise(p, rounded(bytes), MADV_HUGEPAGE);  // advice only: without THP it fails and nothing changes
  return p;
}

void free_film_memory(void* p, size_t bytes) noexcept {
  if (p && bytes >= kHugeThreshold && plane_cache().keep(p, rounded(bytes))) return;
  std::free(p);
}

Film Film::uninitialized(int w, int h, bool interior) {
  Film f;
  f.width = w;
  f.height = h;
  const size_t plane = static_cast<size_t>(w) * h;
  f.block_floats_ = plane * channel_count(interior);
  f.block_ = static_cast<float*>(allocate_film_memory(f.block_floats_ * sizeof(float)));
  for (int c = 0; c < channel_count(interior); ++c) {
    f.planes[c].data_ = f.block_ + c * plane;
    f.planes[c].size_ = plane;
  }
  return f;
}

Film::Film(int w, int h, bool interior) : Film(uninitialized(w, h, interior)) {
  std::fill(block_, block_ + block_floats_, 0.0f);
}

// A copy keeps each plane at its offset in the block (a test swaps two planes' views to fake a file).
Film::Film(const Film& other) : width(other.width), height(other.height), block_floats_(other.block_floats_) {
  block_ = static_cast<float*>(allocate_film_memory(block_floats_ * sizeof(float)));
  std::copy(other.block_, other.block_ + block_floats_, block_);
  for (int c = 0; c < kChannelCount; ++c) {
    if (other.planes[c].empty()) continue;
    planes[c].data_ = block_ + (other.planes[c].data_ - other.block_);
    planes[c].size_ = other.planes[c].size_;
  }
}

Film& Film::operator=(const Film& other) {
  if (this != &other) Film(other).swap(*this);
  return *this;
}

void Film::swap(Film& other) noexcept {
  std::swap(width, other.width);
  std::swap(height, other.height);
  std::swap(planes, other.planes);
  std::swap(block_, other.block_);
  std::swap(block_floats_, other.block_floats_);
}

}  // namespace bulbfarm
