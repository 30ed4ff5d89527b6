// Who built this binary and how: goes into EXR attributes, frame records and `bulbfarm --version`.
#pragma once

#include <string>

namespace bulbfarm {

// version + commit + compiler + flags that matter to pixels + the SIMD target that ran + precision + Embree.
std::string build_fingerprint(const std::string& simd_target, const std::string& precision);

}  // namespace bulbfarm
