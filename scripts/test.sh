#!/usr/bin/env bash
# The project's test command (README, CI): set up (idempotent), build, run every test through ctest.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/setup.sh"
jobs=$(nproc 2>/dev/null || echo 2)
cd "$here/build"
ctest --output-on-failure -j "$jobs" "$@"
