#include "renderer/render/film.h"

#include <sys/mman.h>

#include <cstdlib>
#include <new>

namespace bulbfarm {
namespace {
constexpr size_t kHugePage = size_t{2} << 20;
// Below this a plane is small enough that ordinary pages cost nothing worth saving.
constexpr size_t kHugeThreshold = kHugePage / 2;

size_t rounded(size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }
}  // namespace

void* allocate_film_memory(size_t bytes) {
  if (bytes < kHugeThreshold) {
    if (void* p = std::malloc(bytes ? bytes : 1)) return p;
    throw std::bad_alloc();
  }
  // Aligned to and a multiple of the huge page size, so the whole range can be backed by huge pages.
  void* p = std::aligned_alloc(kHugePage, rounded(bytes));
  if (!p) throw std::bad_alloc();
  ::madvise(p, rounded(bytes), MADV_HUGEPAGE);  // advice only: without THP it fails and nothing changes
  return p;
}

void free_film_memory(void* p, size_t) noexcept { std::free(p); }

}  // namespace bulbfarm
