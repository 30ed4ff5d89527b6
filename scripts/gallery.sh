#!/usr/bin/env bash
# Renders one titled tile per formula of the library (and two hybrids) and assembles docs/formulas.png.
#   scripts/gallery.sh [--bulbfarm PATH] [--out FILE] [--size WxH]
# Each tile frames its formula with its default parameters from the catalogue's bound radius
# (`bulbfarm formulas --json`), so a new formula appears here without editing this script.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bulbfarm="$here/build/app/bulbfarm"
out="$here/docs/formulas.png"
size=320x200
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bulbfarm) bulbfarm="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --size) size="$2"; shift 2 ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    *) echo "gallery.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
command -v oiiotool >/dev/null || { echo "gallery.sh: oiiotool is missing (scripts/setup.sh installs it)" >&2; exit 1; }
# OIIO finds no default font on Debian; DejaVu comes with fonts-dejavu-core (a dependency of the set-up).
font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
[[ -f "$font" ]] || { echo "gallery.sh: no font at $font (apt-get install fonts-dejavu-core)" >&2; exit 1; }

work=$(mktemp -d "${TMPDIR:-/tmp}/bulbfarm-gallery.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$bulbfarm" formulas --json >"$work/catalog.json"
/usr/bin/python3 - "$work" "$size" <<'PY'
import json, sys
work, size = sys.argv[1], sys.argv[2]
w, h = (int(v) for v in size.split("x"))
catalog = json.load(open(f"{work}/catalog.json"))
# The pseudo-Kleinian is an unbounded set, seen from inside.
radius = {"pseudo_kleinian": 1.2}
tiles = [(f["name"], f["title"], {"type": f["name"]}, radius.get(f["name"], f["bound_radius"])) for f in catalog]
tiles.append(("hybrid_box_bulb", "Hybrid: Mandelbox x2, Mandelbulb (latitude)",
              {"type": "hybrid", "iterations": 14, "sequence": [{"formula": "mandelbox", "iterations": 2},
               {"formula": "mandelbulb_latitude", "power": 8}]}, 12.0))
tiles.append(("hybrid_surf_menger", "Hybrid: Amazing Surf, Menger sponge",
              {"type": "hybrid", "iterations": 12, "sequence": [{"formula": "amazing_surf"},
               {"formula": "menger_sponge"}]}, 5.0))
with open(f"{work}/tiles.txt", "w") as index:
    for name, title, obj, r in tiles:
        scene = {"output": {"width": w, "height": h},
                 "camera": {"position": [r * 1.3, r * 0.9, -r * 1.9], "target": [0, 0, 0], "up": [0, 1, 0],
                            "fov": 45},
                 "objects": [dict(obj, material={"palette": [[0.9, 0.55, 0.3], [0.35, 0.55, 0.85],
                                                             [0.95, 0.9, 0.75]], "trap_scale": 1.5})],
                 "lights": [{"type": "directional", "direction": [-0.5, -1, 0.6], "intensity": 2.5},
                            {"type": "sky", "intensity": 0.6}],
                 "render": {"ao_samples": 4}}
        json.dump(scene, open(f"{work}/{name}.json", "w"))
        index.write(f"{name}\t{title}\n")
PY
args=()
while IFS=$'\t' read -r name title; do
  "$bulbfarm" render "$work/$name.json" --out "$work/$name.png" >/dev/null
  oiiotool "$work/$name.png" --text:x=8:y=20:size=16:color=1,1,1:font="$font" "$title" -o "$work/$name.titled.png"
  args+=("$work/$name.titled.png")
done <"$work/tiles.txt"
columns=4
rows=$(((${#args[@]} + columns - 1) / columns))
mkdir -p "$(dirname "$out")"
oiiotool "${args[@]}" --mosaic:pad=4 "${columns}x${rows}" -o "$out"
echo "gallery.sh: ${#args[@]} tiles -> $out"
