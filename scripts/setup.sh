#!/usr/bin/env bash
# Installs everything bulbfarm needs on Debian 12 and builds it into build/.
# Idempotent: packages already present are skipped by apt, and the build is incremental.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

packages=(
  build-essential cmake ninja-build pkg-config git
  libopenimageio-dev openimageio-tools  # bulbfarm-compare and bulbfarm-report, and the tests' independent reader (bulbfarm does not link it)
  libopencolorio-dev opencolorio-tools
  libopenexr-dev openexr libpng-dev libssl-dev
  libembree-dev libhwy-dev libtbb-dev
  nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev
  ffmpeg python3 python3-jsonschema
  python3-dev pybind11-dev python3-numpy python3-pytest  # the Python module (python/) and its tests
  clang
  chromium chromium-driver  # the job report's browser tests: headless Chromium driven over WebDriver
  slurm-wlm munge iproute2  # iproute2: ss, for scripts/slurm-cluster.sh's free ports
  mandelbulber2  # the peer: test_mandelbulber2_match and the benchmarks render the same .fract with it
  fonts-dejavu-core  # scripts/gallery.sh's tile titles (OpenImageIO finds no font of its own)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "setup: installing ${missing[*]}"
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc 2>/dev/null || echo 2)
# Ninja overlaps the layers' compiles (Make builds one library at a time); a build directory configured
# before keeps its generator.
generator=(-G Ninja)
[ -f "$here/build/CMakeCache.txt" ] && generator=()
cmake -S "$here" -B "$here/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release
cmake --build "$here/build" -j "$jobs"
# `import bulbfarm` from any directory: a .pth file in the user site of Debian's python3 (the interpreter
# whose NumPy was installed above) names this checkout's build/python.
site=$(/usr/bin/python3 -m site --user-site)
mkdir -p "$site"
echo "$here/build/python" > "$site/bulbfarm.pth"
echo "setup: built $here/build/app/bulbfarm; python3 imports bulbfarm from $here/build/python"
