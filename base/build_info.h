// Which bulbfarm this is: its version and commit. The fingerprint that goes into EXR attributes and frame
// records (these plus the compiler, SIMD target and precision) is renderer/render/build_fingerprint.h.
#pragma once

#include <string>

namespace bulbfarm {

std::string version();  // "0.1.0"
// The commit this binary was built from, 12 hex digits, or "unknown" outside git. Defined in git_commit.cpp,
// which the build generates (cmake/GitCommit.cmake).
extern const char* const kGitCommit;

}  // namespace bulbfarm
