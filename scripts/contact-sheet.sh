#!/usr/bin/env bash
# A contact sheet of a timeline: every Nth frame rendered small, in a grid, one PNG to look at.
#   scripts/contact-sheet.sh TIMELINE OUT.png [--every N] [--width W] [--height H] [--columns C]
# Frames are rendered with the real renderer at the given size (default every 30th, 320x180, 5 columns)
# and laid out by oiiotool (openimageio-tools), left to right, top to bottom.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bulbfarm="$here/build/app/bulbfarm"
[[ $# -ge 2 ]] || { echo "usage: $0 TIMELINE OUT.png [--every N] [--width W] [--height H] [--columns C]" >&2; exit 2; }
timeline=$1 out=$2
shift 2
every=30 width=320 height=180 columns=5
while [[ $# -gt 0 ]]; do
  case $1 in
    --every) every=$2 ;;
    --width) width=$2 ;;
    --height) height=$2 ;;
    --columns) columns=$2 ;;
    *) echo "$0: unknown option $1" >&2; exit 2 ;;
  esac
  shift 2
done
command -v oiiotool >/dev/null || { echo "$0: oiiotool not found (apt-get install openimageio-tools)" >&2; exit 1; }

frames=$("$bulbfarm" check "$timeline" | sed -n 's/^frames: \([0-9]*\)\.\.\([0-9]*\).*/\1 \2/p')
read -r first last <<<"$frames"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
images=()
for ((f = first; f <= last; f += every)); do
  png=$(printf '%s/%06d.png' "$tmp" "$f")
  "$bulbfarm" render "$timeline" --frame "$f" --width "$width" --height "$height" --out "$png" >/dev/null
  images+=("$png")
done
rows=$(((${#images[@]} + columns - 1) / columns))
oiiotool "${images[@]}" --mosaic:pad=4 "${columns}x${rows}" -o "$out"
echo "contact sheet of ${#images[@]} frames (every ${every}th of $first..$last) -> $out"
