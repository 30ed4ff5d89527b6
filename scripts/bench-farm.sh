#!/usr/bin/env bash
# Farm overhead and worker/thread trade-off, measured in one go on 60 small frames.
#   1. overhead: wall time of `bulbfarm run` with 1 worker x 1 thread against the sum of the frames' own render
#      times (records/*.json render_seconds) and against the sum of whole attempts (total_seconds: evaluate,
#      render, write EXR+PNG, hash). Everything else is the farm: process start, pipes, journal, re-hash on resume.
#   2. throughput: 2 workers x 1 thread against 1 worker x 2 threads (frames per minute, same frames).
#   3. assembly: the time `resume` takes to make the H.264 video of the finished job.
#   4. Slurm: a 60-frame job with --backend slurm --chunk auto on a private single-node cluster
#      (scripts/slurm-cluster.sh; root and slurm-wlm needed, else skipped) against the local farm with as many
#      workers as cores, both at BENCH_SLURM_WIDTH x BENCH_SLURM_HEIGHT (default 640x360, frames of about half
#      a second: Slurm's fixed cost of ~2 s, a second to start the tasks and the finishing job's scheduling,
#      would be half of a 320x180 job's wall time) and at the 320x180 of 1-3.
#   5. bookkeeping: everything an attempt does besides rendering (EXR, hashes, PNG, record), before and after
#      the output options and the overlap of writing frame N with rendering frame N+1, on the main job's
#      preview (timelines/zoom-in.json --frames 0-299x10, 1280x720) and on the 60 small frames of 1-3.
#      "before" is today's build with the old behaviour selected: output.exr ZIP, every pass float, PNG on
#      (the output bulbfarm 0.2 wrote) and BULBFARM_OVERLAP=0; "after" is the defaults. Each is run as
#      2 workers x 1 thread (the default on 2 cores) and 1 worker x 2 threads (where the overlap acts).
#      Printed: wall x workers / sum of render times, the attempts' own bookkeeping (sum of total - render
#      over sum of render), the after/before wall ratio, and the after wall against the before run's render
#      times (renders that no publication ran beside: with the overlap, publishing slows the next render,
#      which the after run's own render times include). Then `status` (seals) against `verify --deep`
#      (decode and re-hash every EXR, what status did before) on the main preview job.
# Usage: scripts/bench-farm.sh [path/to/bulbfarm]   (default: build/app/bulbfarm)
# Env:   BENCH_FRAMES (default 60), BENCH_WIDTH/BENCH_HEIGHT (default 320x180), BENCH_SAMPLES (default 4),
#        BENCH_MAIN_FRAMES (default 0-299x10), BENCH_BOOKKEEPING=0 skips 5, BENCH_ONLY_BOOKKEEPING=1 runs only 5.
set -euo pipefail

here="$(cd "$(dirname "$0")/.." && pwd)"
bulbfarm="${1:-$here/build/app/bulbfarm}"
[[ -n "${1:-}" || -x "$bulbfarm" ]] || bulbfarm="$here/build/bulbfarm"
[[ -x "$bulbfarm" ]] || { echo "bench-farm: no bulbfarm binary at $bulbfarm (build first, or pass its path)" >&2; exit 2; }
frames="${BENCH_FRAMES:-60}"
width="${BENCH_WIDTH:-320}"
height="${BENCH_HEIGHT:-180}"
samples="${BENCH_SAMPLES:-4}"
last=$((frames - 1))

work="$(mktemp -d "${TMPDIR:-/tmp}/bench-farm-XXXXXX")"
trap 'rm -rf "$work"' EXIT

# write_timeline FILE WIDTH HEIGHT
write_timeline() {
cat >"$1" <<EOF
{
  "version": 1,
  "output": {"width": $2, "height": $3, "samples": $samples, "fps": 30, "frames": [0, $last], "name": "bench"},
  "camera": {"position": [0, 0.4, -2.8], "target": [0, 0, 0], "up": [0, 1, 0], "fov": 40},
  "objects": [{"type": "mandelbulb", "power": 8, "iterations": 12}],
  "lights": [{"type": "directional", "direction": [-0.5, -1, 0.5], "intensity": 2, "shadows": true}],
  "tracks": [
    {"path": "/camera/position", "keys": [{"frame": 0, "value": [0, 0.4, -2.8]}, {"frame": $last, "value": [1.6, 0.8, -2.0]}]}
  ]
}
EOF
}
write_timeline "$work/bench.json" "$width" "$height"

now() { date +%s.%N; }
sum_field() { grep -h "\"$2\"" "$1"/records/*.json | sed 's/.*: *//; s/,$//' | awk '{s += $1} END {printf "%.3f", s}'; }

# run NAME WORKERS THREADS -> prints the wall seconds
run_job() {
  local start end
  start=$(now)
  "$bulbfarm" run "$work/bench.json" --job "$work/$1" --workers "$2" --threads-per-worker "$3" --no-video \
    >"$work/$1.out" 2>&1 || { cat "$work/$1.out" >&2; exit 1; }
  end=$(now)
  awk -v a="$start" -v b="$end" 'BEGIN {printf "%.3f", b - a}'
}

# The output bulbfarm 0.2 wrote, as output options: the "before" of section 5.
legacy_output='"exr": {"compression": "zip", "level": 4}, "passes": {"Z": "float", "N": "float", "steps": "float", "iterations": "float"}, "png": true, '
with_legacy_output() { sed "s/\"output\": {/\"output\": {$legacy_output/" "$1" >"$2"; }

# bookkeeping LABEL TIMELINE FRAMES WORKERS THREADS -> one line: before and after, wall x workers / render
bookkeeping() {
  local label=$1 timeline=$2 frames=$3 workers=$4 threads=$5 line=""
  local legacy="$work/$label-legacy.json"
  with_legacy_output "$timeline" "$legacy"
  for mode in before after; do
    local job="$work/bk-$label-$mode-${workers}x$threads" t=$timeline overlap=1 start wall
    [[ $mode == before ]] && t=$legacy overlap=0
    start=$(now)
    BULBFARM_OVERLAP=$overlap "$bulbfarm" run "$t" --job "$job" --frames "$frames" --workers "$workers" \
      --threads-per-worker "$threads" --no-video >"$job.out" 2>&1 || { cat "$job.out" >&2; exit 1; }
    wall=$(awk -v a="$start" -v b="$(now)" 'BEGIN {printf "%.3f", b - a}')
    line+=" $wall $(sum_field "$job" render_seconds) $(sum_field "$job" total_seconds)"
    last_job=$job
  done
  # shellcheck disable=SC2086
  set -- $line
  awk -v l="$label" -v w="$workers" -v t="$threads" -v bw="$1" -v br="$2" -v bt="$3" -v aw="$4" -v ar="$5" \
      -v at="$6" 'BEGIN {
    printf "%-10s %dx%d: before wall %7.2f s, wall x %d / render %.3f, bookkeeping %5.1f%% of render | ", l, w, t, bw, w, bw * w / br, (bt - br) * 100 / br
    printf "after wall %7.2f s, wall x %d / render %.3f, bookkeeping %5.1f%% | after / before wall %.3f", aw, w, aw * w / ar, (at - ar) * 100 / ar, aw / bw
    printf " | after wall x %d / before render %.3f\n", w, aw * w / br }'
}

if [[ "${BENCH_BOOKKEEPING:-1}" != 0 ]]; then
  echo "bench-farm: bookkeeping before/after (main preview ${BENCH_MAIN_FRAMES:-0-299x10} of timelines/zoom-in.json; $frames small frames)"
  for config in "2 1" "1 2"; do
    # shellcheck disable=SC2086
    bookkeeping main "$here/timelines/zoom-in.json" "${BENCH_MAIN_FRAMES:-0-299x10}" $config
    main_job=$last_job
    # shellcheck disable=SC2086
    bookkeeping small "$work/bench.json" "0-$last" $config
  done
  timed() { local start; start=$(now); "$@" >/dev/null 2>&1 || true; awk -v a="$start" -v b="$(now)" 'BEGIN {printf "%.3f", b - a}'; }
  status_s=$(timed "$bulbfarm" status "$main_job")
  verify_s=$(timed "$bulbfarm" verify "$main_job")
  deep_s=$(timed "$bulbfarm" verify "$main_job" --deep)
  frames_checked=$(ls "$main_job"/records/*.json | wc -l)
  awk -v s="$status_s" -v v="$verify_s" -v d="$deep_s" -v n="$frames_checked" 'BEGIN {
    printf "checking %d main frames: status %.2f s, verify %.2f s (seals), verify --deep %.2f s (decode and re-hash, as status did before): deep / status %.1f\n", n, s, v, d, d / s }'
fi
[[ "${BENCH_ONLY_BOOKKEEPING:-0}" == 1 ]] && exit 0

echo "bench-farm: $frames frames of ${width}x${height}, $samples spp, on $(nproc) cores ($bulbfarm)"
wall_1x1=$(run_job w1t1 1 1)
wall_2x1=$(run_job w2t1 2 1)
wall_1x2=$(run_job w1t2 1 2)
render_1x1=$(sum_field "$work/w1t1" render_seconds)
attempt_1x1=$(sum_field "$work/w1t1" total_seconds)
render_2x1=$(sum_field "$work/w2t1" render_seconds)

start=$(now)
"$bulbfarm" resume "$work/w1t1" >"$work/video.out" 2>&1 || { cat "$work/video.out" >&2; exit 1; }
video=$(awk -v a="$start" -v b="$(now)" 'BEGIN {printf "%.3f", b - a}')

# run_timed NAME TIMELINE ARGS... -> prints the wall seconds of `bulbfarm run TIMELINE --job $work/NAME ARGS`
run_timed() {
  local name=$1 timeline=$2 start
  shift 2
  start=$(now)
  "$bulbfarm" run "$timeline" --job "$work/$name" --no-video "$@" >"$work/$name.out" 2>&1 ||
    { cat "$work/$name.out" >&2; exit 1; }
  awk -v a="$start" -v b="$(now)" 'BEGIN {printf "%.3f", b - a}'
}

slurm_lines=()
if [[ $(id -u) -eq 0 ]] && command -v slurmctld >/dev/null && [[ "${BENCH_SLURM:-1}" != 0 ]]; then
  cluster="$(mktemp -d /tmp/bench-slurm-XXXXXX)"
  trap '"$here/scripts/slurm-cluster.sh" stop "$cluster" >/dev/null 2>&1 || true; rm -rf "$work" "$cluster"' EXIT
  eval "$("$here/scripts/slurm-cluster.sh" start "$cluster")"
  big="${BENCH_SLURM_WIDTH:-640}x${BENCH_SLURM_HEIGHT:-360}"
  write_timeline "$work/bench-big.json" "${BENCH_SLURM_WIDTH:-640}" "${BENCH_SLURM_HEIGHT:-360}"
  cores=$(nproc)
  for size in big small; do
    timeline="$work/bench-$size.json" label=$big
    [[ $size == small ]] && timeline="$work/bench.json" label="${width}x${height}"
    local_wall=$(run_timed "local-$size" "$timeline" --workers "$cores")
    slurm_wall=$(run_timed "slurm-$size" "$timeline" --backend slurm --chunk auto)
    # run returns on the records; the finishing job then verifies every frame again. Let it end before the
    # next measurement, which it would otherwise slow down.
    for _ in $(seq 600); do compgen -G "$work/slurm-$size/slurm/*.finished.json" >/dev/null && break; sleep 0.1; done
    slurm_lines+=("$(awk -v l="$local_wall" -v s="$slurm_wall" -v n="$frames" -v c="$cores" -v z="$label" 'BEGIN {
      printf "Slurm, one node, --chunk auto, %d frames at %s: wall %6.2f s, local (%d workers) %6.2f s: %.3f x (target <= 1.3)", n, z, s, c, l, s / l }')")
  done
  "$here/scripts/slurm-cluster.sh" stop "$cluster" >/dev/null
fi

awk -v n="$frames" -v w11="$wall_1x1" -v w21="$wall_2x1" -v w12="$wall_1x2" -v r11="$render_1x1" \
    -v a11="$attempt_1x1" -v r21="$render_2x1" -v v="$video" 'BEGIN {
  printf "1 worker x 1 thread : wall %7.2f s, sum of render times %7.2f s, sum of whole attempts %7.2f s\n", w11, r11, a11
  printf "  farm overhead     : wall / render = %.3f, wall / attempts = %.3f, %.1f ms per frame beyond rendering\n", \
         w11 / r11, w11 / a11, (w11 - r11) * 1000 / n
  printf "2 workers x 1 thread: wall %7.2f s (%.1f frames/min), sum of render times %.2f s\n", w21, n * 60 / w21, r21
  printf "1 worker x 2 threads: wall %7.2f s (%.1f frames/min)\n", w12, n * 60 / w12
  printf "  throughput ratio (2x1 over 1x2): %.3f\n", w12 / w21
  printf "  2 workers: wall x 2 / render = %.3f\n", w21 * 2 / r21
  printf "video assembly (resume, H.264, %d frames): %.2f s\n", n, v
}'
for line in "${slurm_lines[@]}"; do echo "$line"; done
