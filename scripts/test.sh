#!/usr/bin/env bash
# Everything the tests need, then every test: the Release build (warnings as
# errors) with unit, real-mesh, CLI, bad-input, fuzz-corpus and install
# tests, then the same suite under AddressSanitizer and
# UndefinedBehaviorSanitizer. The real-mesh tests read ../shared/meshes
# (override with MCO_SHARED_DIR=...); they fail, loudly, when it is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
shared="${MCO_SHARED_DIR:-$(cd .. && pwd)/shared}"
scripts/setup.sh --bench
cmake -S . -B build -DMCO_SHARED_DIR="$shared" >/dev/null
cmake --build build -j "$(nproc)"
(cd build && ctest --output-on-failure -j 2)

cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DMCO_SANITIZE=ON -DMCO_WERROR=ON \
  -DMCO_SHARED_DIR="$shared"
cmake --build build-sanitize -j "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build-sanitize && ctest --output-on-failure -j 2)
