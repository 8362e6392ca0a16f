#!/usr/bin/env bash
# Installs what meshcoarsen needs from Debian's packages (when they are
# missing) and builds it in build/ (Release, warnings as errors).
# Usage: scripts/setup.sh [--bench]   (--bench also builds the benchmarks)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config zlib1g-dev python3 clang libclang-rt-14-dev)
for arg in "$@"; do
  [ "$arg" = "--bench" ] && packages+=(g++ libassimp-dev assimp-utils libmeshoptimizer-dev)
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
for arg in "$@"; do [ "$arg" = "--bench" ] && bench=ON; done
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMCO_WERROR=ON -DMCO_BENCH=$bench
cmake --build build -j "$(nproc)"
