#!/usr/bin/env bash
# The long chaos run (docs/testing.md, "Chaos test"): the real bulbfarm interrupted at random moments by
# SIGKILL of a worker, SIGKILL of the farm and SIGTERM, each followed by a rerun; it must end with the clean
# run's hashes, nothing partial left, no orphan. The same driver as ctest's short Chaos test, with 200 rounds
# by default.
#   scripts/chaos.sh [--count N] [--seed S] [--work DIR] [--workers N] [--timeline FILE]
# A failure names its seed; the same --seed replays the same actions and delays.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BULBFARM_BUILD:-$here/build}
[ -d "$build" ] || "$here/scripts/setup.sh"
cmake --build "$build" --target bulbfarm bulbfarm_chaos >/dev/null
exec "$build/tests/chaos/bulbfarm_chaos" --count 200 "$@"
