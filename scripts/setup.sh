#!/usr/bin/env bash
# Installs what meshcoarsen needs from Debian's packages (when they are
# missing), builds it in build/ (Release, warnings as errors) and installs
# it under /usr/local: the program on PATH, the library, its header and
# pkg-config file, and the Python package where Debian's /usr/bin/python3
# imports it from any directory (found through pkg-config).
# Usage: scripts/setup.sh [--test]   (--test also installs what the tests
# and the benchmarks need: clang for the fuzz targets, pytest, Chromium for
# the report's and the web page's tests, Blender, emscripten, Node.js, npm
# and TypeScript for the npm package, the benchmarks' peers; and builds the
# benchmarks)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config zlib1g-dev python3
  python3-numpy python3-cffi python3-meshio python3-distributed)
for arg in "$@"; do
  [ "$arg" = "--test" ] && packages+=(clang libclang-rt-14-dev python3-pytest chromium
    python3-venv python3-pip python3-setuptools python3-wheel python3-tqdm blender
    g++ libassimp-dev assimp-utils libmeshoptimizer-dev libcgal-dev emscripten node-typescript)
  # npm comes with Debian's nodejs as its own package, inside other builds of nodejs
  [ "$arg" = "--test" ] && ! command -v npm > /dev/null && packages+=(npm)
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ] || [ "${CI:-}" = "true" ]; then
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update
  $sudo apt-get install -y --no-install-recommends "${packages[@]}"
fi

bench=OFF
for arg in "$@"; do [ "$arg" = "--test" ] && bench=ON; done
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMCO_WERROR=ON -DMCO_BENCH=$bench
cmake --build build -j "$(nproc)"

sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
$sudo cmake --install build --prefix /usr/local >/dev/null
$sudo ldconfig
site=$(/usr/bin/python3 -c 'import sysconfig; print(sysconfig.get_path("purelib", "posix_local"))')
$sudo mkdir -p "$site"
$sudo /usr/bin/python3 python/stage.py "$site" --pkg-config
