#!/usr/bin/env bash
# bench_web.sh: the WebAssembly module against the native program. It builds
# the module (web/build.sh, Debian's emscripten) into a temporary package,
# then for each case (mesh, n) runs, taking turns, the whole process
# `meshcoarsen coarsen MESH OUT -n N --threads 1 --json` and `node
# bench/bench_wasm.mjs` (read, coarsen in a fresh process, write), each
# under /usr/bin/time (elapsed seconds, peak KB), and bench_wasm.mjs
# --again (a second coarsening in the same process, once V8 has compiled
# the module). It prints per case the medians: the whole processes, the
# coarsening alone (the program's JSON seconds less read and write; the
# module's first call, and its second), their ratios, the peak memory of
# both and the module's memory at the end, and whether the module wrote the
# program's bytes; then the same calls in headless Chromium
# (bench/bench_wasm_browser.mjs: a new browser each run, the module imported
# by a page and run on its thread, twice; the page opened again; the browser
# started again on its profile), and the module's size, as built and
# gzip-compressed.
#
#   bench/bench_web.sh BUILD_DIR [CASE ...]      CASE: mesh:n (default bunny:2000 dragon:20000)
#
# Meshes from BUILD_DIR/data/meshes (MCO_DATA_DIR overrides BUILD_DIR/data);
# BENCH_RUNS (default 3) runs of each.
set -euo pipefail
[[ $# -ge 1 ]] || { echo "usage: bench/bench_web.sh BUILD_DIR [mesh:n ...]" >&2; exit 2; }
build=$(cd "$1" && pwd)
shift
cases=("$@")
[[ ${#cases[@]} -gt 0 ]] || cases=(bunny:2000 dragon:20000)
repo=$(cd "$(dirname "$0")/.." && pwd)
meshes=${MCO_DATA_DIR:-$build/data}/meshes
runs=${BENCH_RUNS:-3}
mco=$build/meshcoarsen
for tool in "$mco" /usr/bin/time; do
  [[ -x $tool ]] || { echo "bench_web.sh: ERROR: missing $tool" >&2; exit 1; }
done
tmp=$(mktemp -d "${TMPDIR:-/tmp}/bench_web.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/pkg"
cp "$repo/web/meshcoarsen.js" "$tmp/pkg/"
sh "$repo/web/build.sh" "$tmp/pkg" > /dev/null 2> "$tmp/build.log" || { cat "$tmp/build.log" >&2; exit 1; }
wasm=$tmp/pkg/meshcoarsen.wasm

median() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print (NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2)}'; }
field() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {}, d))" "$@"; }

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); node $(node --version); $(/usr/bin/chromium --version 2>/dev/null); emscripten $(emcc --version | head -n 1 | grep -o "[0-9]*\.[0-9]*\.[0-9]*")"
for c in "${cases[@]}"; do
  name=${c%%:*} n=${c##*:}
  mesh=$meshes/$name.ply
  [[ -f $mesh ]] || mesh=$name
  [[ -f $mesh ]] || { echo "bench_web.sh: ERROR: no mesh $name" >&2; exit 1; }
  np=() nc=() nk=() wp=() wc=() ww=() wk=()
  for ((i = 0; i < runs; ++i)); do
    /usr/bin/time -f "%e %M" -o "$tmp/time" "$mco" coarsen "$mesh" "$tmp/native.ply" -n "$n" --threads 1 --json > "$tmp/native.json" 2> /dev/null
    read -r s kb < <(tail -n 1 "$tmp/time")
    np+=("$s") nk+=("$kb")
    nc+=("$(field "$tmp/native.json" 'seconds["total"] - seconds["read"] - seconds["write"]')")
    /usr/bin/time -f "%e %M" -o "$tmp/time" node "$repo/bench/bench_wasm.mjs" "$tmp/pkg" "$mesh" "$n" "$tmp/wasm.ply" > "$tmp/wasm.json"
    read -r s kb < <(tail -n 1 "$tmp/time")
    wp+=("$s") wk+=("$kb")
    wc+=("$(field "$tmp/wasm.json" 'coarsen')")
    node "$repo/bench/bench_wasm.mjs" "$tmp/pkg" "$mesh" "$n" "$tmp/wasm2.ply" --again > "$tmp/wasm2.json"
    ww+=("$(field "$tmp/wasm2.json" 'warm')")
  done
  same=no
  cmp -s "$tmp/native.ply" "$tmp/wasm.ply" && same=yes
  memory=$(field "$tmp/wasm.json" 'memory // 1048576')
  node "$repo/bench/bench_wasm_browser.mjs" "$tmp/pkg" "$mesh" "$n" "$tmp/browser.ply" "$runs" > "$tmp/browser.jsonl"
  bf=() bs=() br=() bl=()
  while read -r line; do
    read -r f s r l < <(echo "$line" | python3 -c 'import json,sys; d=json.load(sys.stdin); print(d["first"], d["second"], d["returning"], d["restarted"])')
    bf+=("$f") bs+=("$s") br+=("$r") bl+=("$l")
  done < "$tmp/browser.jsonl"
  browser_same=no
  cmp -s "$tmp/native.ply" "$tmp/browser.ply" && browser_same=yes
  python3 - "$name" "$n" "$(median "${np[@]}")" "$(median "${nc[@]}")" "$(median "${nk[@]}")" \
    "$(median "${wp[@]}")" "$(median "${wc[@]}")" "$(median "${ww[@]}")" "$(median "${wk[@]}")" "$memory" "$same" \
    "$(median "${bf[@]}")" "$(median "${bs[@]}")" "$browser_same" "$(median "${br[@]}")" "$(median "${bl[@]}")" <<'PY'
import sys
name, n, np_, nc, nk, wp, wc, ww, wk, memory, same, bf, bs, bsame, br, bl = sys.argv[1:]
np_, nc, nk, wp, wc, ww, wk, bf, bs, br, bl = map(float, (np_, nc, nk, wp, wc, ww, wk, bf, bs, br, bl))
print(f"{name} -> {n}:")
print(f"  native program, one thread: process {np_:.2f} s, coarsening {nc:.2f} s, peak {nk / 1024:.0f} MiB")
print(f"  WebAssembly in node:        process {wp:.2f} s, coarsening {wc:.2f} s first call, {ww:.2f} s second, "
      f"peak {wk / 1024:.0f} MiB (module memory {memory} MiB)")
print(f"  ratio: process {wp / np_:.2f}x, coarsening {wc / nc:.2f}x first call, {ww / nc:.2f}x second; "
      f"the program's bytes: {same}")
print(f"  WebAssembly in Chromium:    coarsening {bf:.2f} s first call, {bs:.2f} s second, "
      f"{br:.2f} s the page opened again, {bl:.2f} s after a restart of the browser; "
      f"ratio {bf / nc:.2f}x, {bs / nc:.2f}x, {br / nc:.2f}x, {bl / nc:.2f}x; the program's bytes: {bsame}")
PY
done
echo "module: $(wc -c < "$wasm") bytes, $(gzip -9 -c "$wasm" | wc -c) gzip-compressed; meshcoarsen.js $(wc -c < "$repo/web/meshcoarsen.js") bytes"
