#include "renderer/render/build_fingerprint.h"

#include <embree3/rtcore_config.h>

#include "base/build_info.h"

namespace bulbfarm {

std::string build_fingerprint(const std::string& simd_target, const std::string& precision) {
  std::string compiler = "unknown";
#if defined(__clang__)
  compiler = "clang-" + std::to_string(__clang_major__) + "." + std::to_string(__clang_minor__);
#elif defined(__GNUC__)
  compiler = "gcc-" + std::to_string(__GNUC__) + "." + std::to_string(__GNUC_MINOR__);
#endif
  return "bulbfarm-" + version() + " commit=" + kGitCommit + " " + compiler +
         " fp-contract=off simd=" + simd_target + " precision=" + precision + " embree=" RTC_VERSION_STRING;
}

}  // namespace bulbfarm
