#!/usr/bin/env bash
# The main job on the built-in default mesh: set up, build, make the demo
# surface (out/demo.ply: genus 2, 222,000 scan-like faces), coarsen it to
# 2,000 vertices (out/demo_2000.ply, with the clustering in
# out/demo_clusters.ply) and describe the result.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
mkdir -p out
build/meshcoarsen demo out/demo.ply
build/meshcoarsen coarsen out/demo.ply out/demo_2000.ply -n 2000 --clusters out/demo_clusters.ply
build/meshcoarsen info out/demo_2000.ply
