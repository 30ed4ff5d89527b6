// The table of compiled kernels: one entry per SIMD target this CPU runs (best first), then the scalar
// reference. Each target's kernel is compiled in its own unit (per_target/trace.cpp, once per target);
// this unit only gathers them.
#include <hwy/highway.h>

#include <string>

#include "base/error.h"
#include "renderer/render/kernels.h"

// Each target's entries, defined in its unit of per_target/trace.cpp (in that target's namespace).
#define BULBFARM_DECLARE_TARGET(NS)        \
  namespace bulbfarm::NS {                 \
  std::vector<KernelEntry> simd_entries(); \
  }
#if HWY_TARGETS & HWY_AVX3_DL
BULBFARM_DECLARE_TARGET(N_AVX3_DL)
#endif
#if HWY_TARGETS & HWY_AVX3
BULBFARM_DECLARE_TARGET(N_AVX3)
#endif
#if HWY_TARGETS & HWY_AVX2
BULBFARM_DECLARE_TARGET(N_AVX2)
#endif
#if HWY_TARGETS & HWY_SSE4
BULBFARM_DECLARE_TARGET(N_SSE4)
#endif
#undef BULBFARM_DECLARE_TARGET
namespace bulbfarm::HWY_NAMESPACE {  // the static target's: the scalar reference
KernelEntry scalar_entry();
}

namespace bulbfarm {

const std::vector<KernelEntry>& kernel_entries() {
  static const std::vector<KernelEntry> entries = [] {
    std::vector<KernelEntry> list;
    const int64_t supported = hwy::SupportedTargets();
    // Best (lowest bit) first. Each namespace exists only if Highway compiled that target.
#define BULBFARM_ADD_TARGET(TARGET, NS) \
  if (supported & TARGET)               \
    for (KernelEntry & e : NS::simd_entries()) list.push_back(std::move(e));
#if HWY_TARGETS & HWY_AVX3_DL
    BULBFARM_ADD_TARGET(HWY_AVX3_DL, N_AVX3_DL)
#endif
#if HWY_TARGETS & HWY_AVX3
    BULBFARM_ADD_TARGET(HWY_AVX3, N_AVX3)
#endif
#if HWY_TARGETS & HWY_AVX2
    BULBFARM_ADD_TARGET(HWY_AVX2, N_AVX2)
#endif
#if HWY_TARGETS & HWY_SSE4
    BULBFARM_ADD_TARGET(HWY_SSE4, N_SSE4)
#endif
#undef BULBFARM_ADD_TARGET
    list.push_back(HWY_NAMESPACE::scalar_entry());
    return list;
  }();
  return entries;
}

const KernelEntry& find_kernel(const std::string& simd) {
  const auto& entries = kernel_entries();
  if (simd == "auto") return entries.front();
  std::string names;
  for (const auto& e : entries) {
    if (e.name == simd) return e;
    names += (names.empty() ? "" : ", ") + e.name;
  }
  throw bad_input("unknown or unsupported SIMD target '" + simd + "'", "this CPU supports: auto, " + names);
}

}  // namespace bulbfarm
