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
# Usage: scripts/bench-farm.sh [path/to/bulbfarm]   (default: build/app/bulbfarm)
# Env:   BENCH_FRAMES (default 60), BENCH_WIDTH/BENCH_HEIGHT (default 320x180), BENCH_SAMPLES (default 4).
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
