#!/bin/sh
# Builds the timeline fuzzer with clang's libFuzzer plus AddressSanitizer and UBSan, and optionally runs it.
#   fuzz/build.sh                 build build-fuzz/fuzz_timeline
#   fuzz/build.sh run [SECONDS]   build, then fuzz for SECONDS (default 300) from a scratch copy of the corpus
# New interesting inputs land in build-fuzz/corpus; copy the ones worth keeping (and every crash, once fixed)
# into fuzz/corpus/, which tests/test_fuzz_corpus.cpp replays under the normal build.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out=${BULBFARM_FUZZ_DIR:-$root/build-fuzz}
cxx=${CXX_FUZZ:-clang++-14}
mkdir -p "$out"

# The sources a timeline needs: errors, the JSON document, the scene parser, the timeline itself.
sources="renderer/core/error.cpp renderer/core/sha1.cpp renderer/scene/json_doc.cpp renderer/scene/scene_json.cpp
         renderer/scene/timeline.cpp renderer/scene/interpolate.cpp fuzz/fuzz_timeline.cpp"
objects=""
for s in $sources; do
  o="$out/$(echo "$s" | tr / _).o"
  if [ ! -f "$o" ] || [ "$root/$s" -nt "$o" ] || [ -n "$(find "$root/renderer" "$root/fuzz" -name '*.h' -newer "$o")" ]; then
    echo "compiling $s"
    # shellcheck disable=SC2046
    "$cxx" -std=c++20 -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined \
      -fno-sanitize-recover=undefined -ffp-contract=off -DHWY_DISABLED_TARGETS=HWY_SSSE3 \
      -I"$root" $(pkg-config --cflags libcrypto) -c "$root/$s" -o "$o"
  fi
  objects="$objects $o"
done
# shellcheck disable=SC2046,SC2086
"$cxx" -fsanitize=fuzzer,address,undefined $objects -o "$out/fuzz_timeline" $(pkg-config --libs libcrypto) -lhwy
echo "built $out/fuzz_timeline"

if [ "${1:-}" = run ]; then
  seconds=${2:-300}
  mkdir -p "$out/corpus" "$out/artifacts"
  cp -n "$root"/fuzz/corpus/* "$out/corpus/" 2>/dev/null || true
  "$out/fuzz_timeline" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
    -dict="$root/fuzz/timeline.dict" -artifact_prefix="$out/artifacts/" "$out/corpus"
fi
