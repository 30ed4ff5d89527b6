#!/usr/bin/env bash
# Renders the bench scene (timelines/still.json) with Mandelbulber2 and with bulbfarm at matched settings,
# alternating the two ROUNDS times, and prints the wall times and the ratio (issue 3 target: >= 25x).
#
# usage: bench/mandelbulber2.sh [--bulbfarm PATH] [--scene FILE] [--rounds N] [--keep DIR]
#   --bulbfarm  the bulbfarm binary (default: build/app/bulbfarm next to this script's repository)
#   --scene     a scene whose camera, fov, size, power, iterations, bailout, detail and first light are matched
#   --rounds    alternations (default 3)
#   --keep      keep the .fract, the JSON variant and both images in DIR (to look at the framing)
#
# How the settings are matched (see bench/README.md for the reasoning):
#   formula_1 2 (Mandelbulb), [fractal_1] power P; N = iterations; use_default_bailout false, bailout B.
#   Camera: Mandelbulber renders from `camera` with `camera_rotation` = (yaw, pitch, roll) in degrees,
#     yaw = atan2(v.y, v.x) - 90, pitch = atan2(v.z, |v.xy|) for v = target - camera (its cCameraTarget);
#     `target`, `camera_distance_to_target` and `camera_top` are written consistently with them.
#   fov: 2.20 stores the three-point perspective factor, not degrees: fov = 2 tan(vfov / 2).
#   Epsilon: ours is detail x t x pixel angle = detail x t x fov / height; Mandelbulber's is
#     distance x (1/height) x fov / detail_level, so detail_level = 1 / detail.
#   DE_factor 1 = no over-relaxation (render.relaxation 1). view_distance_max = render.max_distance.
#   Hard shadows: shadows_enabled true, shadows_cone_angle 0, from the main light set in world space
#     (main_light_position_relative false) toward the scene's first light; penetrating_lights false so its
#     shadow rays are not cut short. AO off, glow off, antialiasing off (1 sample), no fog, no reflections.
#   bulbfarm renders a copy of the scene with render.ao_samples = 0 and output.samples = 1.
# Both use every core. Mandelbulber runs with HOME set to a scratch directory so it leaves no settings behind.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(dirname "$here")"
bulbfarm="$repo/build/app/bulbfarm"
scene="$repo/timelines/still.json"
rounds=3
keep=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bulbfarm) bulbfarm="$2"; shift 2 ;;
    --scene) scene="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "mandelbulber2.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done

if ! command -v mandelbulber2 >/dev/null 2>&1; then
  echo "mandelbulber2.sh: mandelbulber2 is not installed; nothing to compare (apt-get install mandelbulber2)" >&2
  exit 1
fi
[[ -x "$bulbfarm" ]] || { echo "mandelbulber2.sh: no bulbfarm binary at $bulbfarm (use --bulbfarm PATH)" >&2; exit 2; }
[[ -f "$scene" ]] || { echo "mandelbulber2.sh: no scene at $scene" >&2; exit 2; }

work="$(mktemp -d "${TMPDIR:-/tmp}/bulbfarm-mb2.XXXXXX")"
cleanup() { rm -rf "$work"; }
trap cleanup EXIT
mkdir -p "$work/home"

# The scene as bulbfarm sees it (after its timeline is evaluated) is what we match: ask bulbfarm for nothing
# but read the JSON ourselves; still.json is a plain scene. Write both settings files.
/usr/bin/python3 - "$scene" "$work" <<'PY'
import json, math, sys
scene_path, work = sys.argv[1], sys.argv[2]
s = json.load(open(scene_path))
out = s.get("output", {})
cam = s.get("camera", {})
r = s.get("render", {})
bulbs = [o for o in s.get("objects", []) if o.get("type") == "mandelbulb"]
if len(bulbs) != 1:
    sys.exit("mandelbulber2.sh: the scene must have exactly one mandelbulb object")
b = bulbs[0]
width, height = out.get("width", 1280), out.get("height", 720)
pos, tgt, up = cam.get("position", [0, 0, -3]), cam.get("target", [0, 0, 0]), cam.get("up", [0, 1, 0])
vfov = cam.get("fov", 40)
power, iterations, bailout = b.get("power", 8), b.get("iterations", 12), b.get("bailout", 2)
detail = r.get("detail", 1.0)
max_distance = r.get("max_distance", 100)

v = [t - p for t, p in zip(tgt, pos)]
dist = math.sqrt(sum(c * c for c in v))
f = [c / dist for c in v]
yaw = math.degrees(math.atan2(f[1], f[0])) - 90
pitch = math.degrees(math.atan2(f[2], math.hypot(f[0], f[1])))
# Roll: angle between the scene's up (made orthogonal to the view) and the roll-free up.
def cross(a, c): return [a[1]*c[2]-a[2]*c[1], a[2]*c[0]-a[0]*c[2], a[0]*c[1]-a[1]*c[0]]
def dot(a, c): return sum(x * y for x, y in zip(a, c))
def norm(a):
    n = math.sqrt(dot(a, a)); return [x / n for x in a]
right = norm(cross(f, up))
true_up = cross(right, f)
flat_right = norm(cross(f, [0, 0, 1]))
flat_up = cross(flat_right, f)
roll = math.degrees(math.atan2(dot(cross(flat_up, true_up), f), dot(flat_up, true_up)))

lights = s.get("lights", [])
light = lights[0] if lights else {"direction": [-0.5, -1, 0.5], "shadows": True}
to_light = norm([-c for c in light.get("direction", [-0.5, -1, 0.5])])
alpha = math.degrees(math.atan2(to_light[1], to_light[0])) + 90
beta = math.degrees(math.asin(max(-1.0, min(1.0, to_light[2]))))

def vec(a): return " ".join("%.12g" % x for x in a)
fract = f"""# Mandelbulber settings file
# version 2.20
# only modified parameters
[main_parameters]
formula_1 2;
N {iterations};
use_default_bailout false;
bailout {bailout};
image_width {width};
image_height {height};
camera {vec(pos)};
target {vec(tgt)};
camera_top {vec(true_up)};
camera_distance_to_target {dist:.12g};
camera_rotation {yaw:.12g} {pitch:.12g} {roll:.12g};
perspective_type 0;
fov {2 * math.tan(math.radians(vfov) / 2):.12g};
detail_level {1.0 / detail:.12g};
DE_factor 1;
view_distance_max {max_distance};
shadows_enabled {"true" if light.get("shadows", True) else "false"};
shadows_cone_angle 0;
penetrating_lights false;
main_light_enable true;
main_light_position_relative false;
main_light_alpha {alpha:.12g};
main_light_beta {beta:.12g};
ambient_occlusion_enabled false;
glow_enabled false;
antialiasing_enabled false;
basic_fog_enabled false;
volumetric_fog_enabled false;
iteration_fog_enable false;
raytraced_reflections false;
DOF_enabled false;
hdr false;
[fractal_1]
power {power};
"""
open(f"{work}/still.fract", "w").write(fract)

s.setdefault("output", {})["samples"] = 1
s.setdefault("render", {})["ao_samples"] = 0
json.dump(s, open(f"{work}/scene_no_ao.json", "w"), indent=2)
print(f"matched: {width}x{height}, power {power}, N {iterations}, bailout {bailout}, vfov {vfov} deg "
      f"(fov factor {2 * math.tan(math.radians(vfov) / 2):.6f}), detail_level {1.0 / detail:g}, "
      f"camera_rotation {yaw:.4f} {pitch:.4f} {roll:.4f}, main light alpha {alpha:.3f} beta {beta:.3f}")
PY

now() { date +%s.%N; }
mb_times=()
bf_times=()
for ((i = 1; i <= rounds; i++)); do
  t0=$(now)
  HOME="$work/home" mandelbulber2 -n -f png -o "$work/mandelbulber2.png" "$work/still.fract" </dev/null \
    >"$work/mb.log" 2>&1 || { echo "mandelbulber2 failed:" >&2; tail -20 "$work/mb.log" >&2; exit 1; }
  # It renders its defaults and exits 0 when it rejects a settings file: treat any "Error" line as fatal.
  if grep -qE '(^|[^A-Za-z])(Error|Critical):' "$work/mb.log"; then
    echo "mandelbulber2 did not accept the settings:" >&2; grep -E '(^|[^A-Za-z])(Error|Critical):' -A1 "$work/mb.log" >&2; exit 1
  fi
  t1=$(now)
  "$bulbfarm" render "$work/scene_no_ao.json" --out "$work/bulbfarm.png" >"$work/bf.log" 2>&1 ||
    { echo "bulbfarm failed:" >&2; cat "$work/bf.log" >&2; exit 1; }
  t2=$(now)
  mb=$(echo "$t1 - $t0" | bc -l)
  bf=$(echo "$t2 - $t1" | bc -l)
  mb_times+=("$mb")
  bf_times+=("$bf")
  printf 'round %d: mandelbulber2 %.2f s, bulbfarm %.2f s, ratio %.1fx\n' "$i" "$mb" "$bf" "$(echo "$mb / $bf" | bc -l)"
done
[[ -s "$work/mandelbulber2.png" ]] || { echo "mandelbulber2 wrote no image" >&2; exit 1; }

median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
mb_med=$(median "${mb_times[@]}")
bf_med=$(median "${bf_times[@]}")
ratio=$(echo "$mb_med / $bf_med" | bc -l)
verdict=$(echo "$ratio >= 25" | bc -l)
printf 'median wall time: mandelbulber2 %.2f s, bulbfarm %.2f s (process start to exit, %s cores)\n' \
  "$mb_med" "$bf_med" "$(nproc)"
printf 'bulbfarm / mandelbulber2 speed: %.1fx (target >= 25x) %s\n' "$ratio" "$([[ $verdict == 1 ]] && echo PASS || echo MISS)"

if [[ -n "$keep" ]]; then
  mkdir -p "$keep"
  cp "$work/still.fract" "$work/scene_no_ao.json" "$work/mandelbulber2.png" "$work/bulbfarm.png" "$keep/"
  echo "kept the settings and both images in $keep"
fi
