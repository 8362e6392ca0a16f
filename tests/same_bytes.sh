#!/usr/bin/env bash
# The same bytes whatever built or runs the coarsening: the outputs of two
# builds of meshcoarsen (gcc's and clang's) compared on meshes of
# DATA/meshes (scripts/meshes.py) and the built-in one, and those of 1, 2, 4
# and 8 threads (the dragon large enough for every stage that runs on threads
# to cut its work).
# Usage: tests/same_bytes.sh MESHCOARSEN_A MESHCOARSEN_B DATA_DIR
set -euo pipefail
a="$1" b="$2" data="$3"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
[ -f "$data/meshes/bunny.ply" ] || { echo "same_bytes: $data/meshes is missing (scripts/meshes.py assembles it)"; exit 1; }
"$a" demo "$work/demo.ply" >/dev/null 2>&1
"$b" demo "$work/demo_b.ply" >/dev/null 2>&1
cmp "$work/demo.ply" "$work/demo_b.ply"
fail=0
cases="bunny:2000 cheese:5% elephant_holes:3 hinge_cad:20% spider_dirty:4 rotor:8 igea:1% demo:300 dragon:20000"
for c in $cases; do
  name="${c%%:*}" n="${c#*:}"
  in="$data/meshes/$name.ply"
  [ "$name" = demo ] && in="$work/demo.ply"
  "$a" coarsen "$in" "$work/a.ply" -n "$n" --threads 1 >/dev/null 2>&1
  "$b" coarsen "$in" "$work/b.ply" -n "$n" --threads 1 >/dev/null 2>&1
  if cmp -s "$work/a.ply" "$work/b.ply"; then
    echo "same bytes from both builds: $name -n $n"
  else
    echo "DIFFERENT bytes from the two builds: $name -n $n"
    fail=1
  fi
  for t in 2 4 8; do
    "$a" coarsen "$in" "$work/t.ply" -n "$n" --threads "$t" >/dev/null 2>&1
    if ! cmp -s "$work/a.ply" "$work/t.ply"; then
      echo "DIFFERENT bytes with --threads $t: $name -n $n"
      fail=1
    fi
  done
done
exit "$fail"
