#!/usr/bin/env bash
# The README's main job in one command: install and build (scripts/setup.sh), then render
# timelines/zoom-in.json over local workers into jobs/zoom-in/ and assemble jobs/zoom-in/video/zoom-in.mp4.
# Run it again after an interruption: it resumes (only frames without a valid record are rendered).
# Extra arguments go to `bulbfarm run`, e.g. a quick preview of every 10th frame: scripts/main-job.sh --frames 0-299x10
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
bulbfarm="$here/build/app/bulbfarm"
[[ -x "$bulbfarm" ]] || bulbfarm="$here/build/bulbfarm"
cd "$here"
exec "$bulbfarm" run timelines/zoom-in.json --job "${BULBFARM_JOB:-jobs/zoom-in}" "$@"
