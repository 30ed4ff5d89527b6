#!/usr/bin/env bash
# The render fuzzer (fuzz/render_input.h has its invariants), two ways:
#   fuzz/render.sh run [SECONDS] [JOBS]  libFuzzer + ASan + UBSan (clang, build-fuzz/), coverage-guided, from
#                                        fuzz/corpus-render/; finds land in build-fuzz/render-artifacts/
#   fuzz/render.sh seeds FIRST LAST      the seeded generator over seeds FIRST..LAST under ASan + UBSan
#                                        (the build of scripts/test.sh --sanitize)
# A find, once fixed, goes into fuzz/corpus-render/ (libFuzzer inputs), which tests/test_fuzz_render.cpp
# replays in every build.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=$(nproc 2>/dev/null || echo 2)
case "${1:-}" in
  run)
    seconds=${2:-300}
    out=${BULBFARM_FUZZ_DIR:-$root/build-fuzz}
    cmake -S "$root" -B "$out" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
      -DBULBFARM_SANITIZE=address,undefined -DBULBFARM_FUZZ=ON -DBULBFARM_TESTS=OFF -DBULBFARM_BENCH=OFF >/dev/null
    cmake --build "$out" -j "$jobs" --target fuzz_render
    mkdir -p "$out/render-corpus" "$out/render-artifacts"
    cp -n "$root"/fuzz/corpus-render/* "$out/render-corpus/" 2>/dev/null || true
    # One input renders up to a few hundred objects on every SIMD path: allow it seconds, not milliseconds.
    exec "$out/fuzz/fuzz_render" -max_total_time="$seconds" -max_len=4096 -timeout=60 -rss_limit_mb=4096 \
      -print_final_stats=1 -artifact_prefix="$out/render-artifacts/" "$out/render-corpus"
    ;;
  seeds)
    first=${2:?first seed}
    last=${3:?last seed}
    "$root/scripts/test.sh" --sanitize -R '^RenderFuzz\.' >/dev/null  # builds build-sanitize, runs the replay
    export ASAN_OPTIONS=detect_leaks=1:detect_stack_use_after_return=1 UBSAN_OPTIONS=print_stacktrace=1
    start=$(date +%s)
    BULBFARM_FUZZ_SEEDS="$first-$last" "$root/build-sanitize/tests/test_fuzz_render" \
      --gtest_filter='RenderFuzz.SeededTimelines*'
    echo "render fuzzer: seeds $first..$last under ASan + UBSan in $(($(date +%s) - start)) s"
    ;;
  *)
    sed -n '2,8p' "$0" >&2
    exit 2
    ;;
esac
