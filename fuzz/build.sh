#!/bin/sh
# Builds the fuzzers with clang's libFuzzer plus AddressSanitizer and UBSan, and optionally runs one.
#   fuzz/build.sh                         build build-fuzz/fuzz_timeline and build-fuzz/fuzz_job_dir
#   fuzz/build.sh run [SECONDS]           build, then fuzz timelines for SECONDS (default 300) from a scratch
#                                         copy of the corpus
#   fuzz/build.sh run-job-dir [SECONDS]   the same for the job-directory files (fuzz/corpus-jobdir/)
# New interesting inputs land in build-fuzz/corpus (corpus-jobdir); copy the ones worth keeping (and every
# crash, once fixed) into fuzz/corpus/ (corpus-jobdir/), which tests/test_fuzz_corpus.cpp
# (test_fuzz_job_dir.cpp) replays under the normal build.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out=${BULBFARM_FUZZ_DIR:-$root/build-fuzz}
cxx=${CXX_FUZZ:-clang++-14}
mkdir -p "$out"

# The sources a timeline needs: errors, the JSON document, the scene parser, the timeline itself.
sources="base/error.cpp base/sha1.cpp base/json_doc.cpp base/format.cpp renderer/scene/scene_json.cpp
         renderer/timeline/timeline.cpp renderer/timeline/interpolate.cpp fuzz/fuzz_timeline.cpp"
# Compiles each source of $1 (with coverage and the sanitizers) unless its object is newer than it and every
# header; sets $objects to the list.
compile() {
  objects=""
  for s in $1; do
    o="$out/$(echo "$s" | tr / _).o"
    if [ ! -f "$o" ] || [ "$root/$s" -nt "$o" ] ||
      [ -n "$(find "$root/base" "$root/renderer" "$root/farm" "$root/fuzz" -name '*.h' -newer "$o")" ]; then
      echo "compiling $s"
      # shellcheck disable=SC2046
      "$cxx" -std=c++20 -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined \
        -fno-sanitize-recover=undefined -ffp-contract=off -DHWY_DISABLED_TARGETS=HWY_SSSE3 \
        -DBULBFARM_EXE="\"$root/build/app/bulbfarm\"" -DBULBFARM_TEST_DATA="\"$root/tests/data\"" \
        -I"$root" $(pkg-config --cflags libcrypto) -c "$root/$s" -o "$o"
    fi
    objects="$objects $o"
  done
}
# The normal build's libraries, for what the fuzzed sources reach beyond themselves (zoom.target_pixel casts a
# ray through the renderer; the job directory's readers reach the EXR hash, Slurm and the scheduler).
build="$root/build"
normal_build_libs=""
if [ -x "$build/app/bulbfarm" ] && [ -f "$build/farm/libbulbfarm_farm.a" ]; then
  # The layers from the top down, as the linker wants static libraries.
  normal_build_libs="$build/farm/libbulbfarm_farm.a $build/renderer/libbulbfarm_timeline.a
    $build/renderer/libbulbfarm_image.a $build/renderer/libbulbfarm_render.a $build/renderer/libbulbfarm_scene.a
    $build/renderer/libbulbfarm_shapes.a $build/renderer/libbulbfarm_proxies.a $build/base/libbulbfarm_base.a
    $(pkg-config --libs OpenColorIO OpenEXR libpng) -lembree3 -ltbb -lpthread"
fi

compile "$sources"
# shellcheck disable=SC2046,SC2086
"$cxx" -fsanitize=fuzzer,address,undefined $objects -o "$out/fuzz_timeline" $normal_build_libs \
  $(pkg-config --libs libcrypto) -lhwy
echo "built $out/fuzz_timeline"

# The job-directory fuzzer: the readers of job.json, records, journals and golden files are compiled here
# with coverage and the sanitizers; what they reach beyond that (the EXR hash, the Slurm and scheduler code
# prepare_job and status link to, the build fingerprint) comes from the normal build's libraries, and the
# template job is rendered by its binary. So the normal build comes first.
if [ -n "$normal_build_libs" ]; then
  compile "base/error.cpp base/json_doc.cpp renderer/scene/scene_json.cpp
           renderer/timeline/timeline.cpp renderer/timeline/interpolate.cpp farm/files.cpp farm/frame_range.cpp
           farm/job.cpp farm/record.cpp farm/journal.cpp farm/inspect.cpp fuzz/fuzz_job_dir.cpp"
  # shellcheck disable=SC2086
  "$cxx" -fsanitize=fuzzer,address,undefined $objects -o "$out/fuzz_job_dir" $normal_build_libs \
    $(pkg-config --libs libcrypto) -lhwy
  echo "built $out/fuzz_job_dir"
else
  echo "fuzz/build.sh: no fuzz_job_dir: it links the normal build; build it first with" >&2
  echo "  cmake -S $root -B $build -DCMAKE_BUILD_TYPE=Release && cmake --build $build --target bulbfarm" >&2
  [ "${1:-}" != run-job-dir ] || exit 1
fi

if [ "${1:-}" = run ]; then
  seconds=${2:-300}
  mkdir -p "$out/corpus" "$out/artifacts"
  cp -n "$root"/fuzz/corpus/* "$out/corpus/" 2>/dev/null || true
  "$out/fuzz_timeline" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
    -dict="$root/fuzz/timeline.dict" -artifact_prefix="$out/artifacts/" "$out/corpus"
fi
if [ "${1:-}" = run-job-dir ]; then
  seconds=${2:-300}
  mkdir -p "$out/corpus-jobdir" "$out/artifacts-jobdir"
  cp -n "$root"/fuzz/corpus-jobdir/* "$out/corpus-jobdir/" 2>/dev/null || true
  # The scratch job directory on tmpfs where there is one: every input rewrites a few of its files.
  if [ -w /dev/shm ]; then TMPDIR=/dev/shm; export TMPDIR; fi
  "$out/fuzz_job_dir" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
    -dict="$root/fuzz/job_dir.dict" -artifact_prefix="$out/artifacts-jobdir/" \
    "$out/corpus-jobdir"
fi
