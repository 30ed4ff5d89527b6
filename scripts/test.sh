#!/usr/bin/env bash
# The project's test command (README, CI): set up (idempotent), build, run every test through ctest.
#   scripts/test.sh [CTEST ARGS]             GCC release build in build/, every test
#   scripts/test.sh --sanitize [CTEST ARGS]  Clang with AddressSanitizer + UBSan in build-sanitize/, every
#                                            test but the Slurm ones (a cluster's daemons run the workers),
#                                            the Python module's (python3 is not built with ASan) and three
#                                            whose checks do not depend on the compiler, which the GCC
#                                            suite runs (Mandelbulber2's silhouettes, the page in Chromium,
#                                            the scene reference's freshness: 108 s of the 397 s here);
#                                            fails on any sanitizer report from any process, workers included
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/setup.sh"
jobs=$(nproc 2>/dev/null || echo 2)

if [ "${1:-}" != --sanitize ]; then
  cd "$here/build"
  exec ctest --output-on-failure -j "$jobs" "$@"
fi
shift

# The second compiler and the sanitizers in one build: the pinned golden hashes are checked from Clang's
# pixels too, and every test runs under ASan + UBSan.
build="$here/build-sanitize"
# The SSE4 baseline only (see CMakeLists.txt: BULBFARM_SIMD): the release build checks the other targets.
generator=(-G Ninja)
[ -f "$build/CMakeCache.txt" ] && generator=()
cmake -S "$here" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DBULBFARM_SANITIZE=address,undefined -DBULBFARM_BENCH=OFF -DBULBFARM_SIMD=baseline -DBULBFARM_PYTHON=OFF
cmake --build "$build" -j "$jobs"

# Reports go to files, one per process, because a worker's report would otherwise reach only its log and
# the farm would retry the frame: any file here fails the run.
logs="$build/sanitizer-reports"
rm -rf "$logs" && mkdir -p "$logs"
export ASAN_OPTIONS="log_path=$logs/report:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1"
export UBSAN_OPTIONS="log_path=$logs/report:print_stacktrace=1:halt_on_error=1"
cd "$build"
status=0
ctest --output-on-failure -j "$jobs" -LE '^(test_slurm|test_mandelbulber2_match|test_report_browser|test_scene_reference)$' \
  "$@" || status=$?
if compgen -G "$logs/*" >/dev/null; then
  echo "test.sh: sanitizer reports in $logs:" >&2
  for report in "$logs"/*; do
    echo "== $report" >&2
    head -n 40 "$report" >&2
  done
  exit 1
fi
echo "test.sh: no sanitizer report"
exit "$status"
