// Who built this binary and how: goes into EXR attributes, frame records and `bulbfarm --version`.
#pragma once

#include <string>

namespace bulbfarm {

std::string version();  // "0.1.0"
// The commit this binary was built from, 12 hex digits, or "unknown" outside git. Defined in git_commit.cpp,
// which the build generates (cmake/GitCommit.cmake).
extern const char* const kGitCommit;
// version + compiler + flags that matter to pixels + the SIMD target that ran + precision.
std::string build_fingerprint(const std::string& simd_target, const std::string& precision);

}  // namespace bulbfarm
