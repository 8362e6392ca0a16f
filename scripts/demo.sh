#!/usr/bin/env bash
# The main job on the built-in default mesh: set up, build, make the demo
# surface (out/demo.ply) and describe it. Until the coarsening exists, the
# main job is `meshcoarsen info`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
mkdir -p out
build/meshcoarsen demo out/demo.ply
build/meshcoarsen info out/demo.ply
