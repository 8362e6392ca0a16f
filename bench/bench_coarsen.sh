#!/usr/bin/env bash
# bench_coarsen.sh: the coarsening's quality and speed benchmark. For each case
# (mesh, n) it runs, taking turns, the whole process `meshcoarsen coarsen
# MESH OUT -n N --threads 1 --json` and `meshopt_driver MESH OUT N`
# (meshoptimizer's meshopt_simplify, target 6 n indices, error FLT_MAX, no
# options), each under /usr/bin/time (elapsed seconds, peak KB), then
# `meshcoarsen compare` on both outputs. It prints per case: meshcoarsen's
# seconds per stage (from its JSON), the median whole-process seconds and
# peak memory of both (and meshcoarsen's per input face), their ratio, and
# the measures of both outputs; then meshcoarsen once with --threads 2 (its
# time) and 4, and whether the bytes are those of one thread.
#
#   bench/bench_coarsen.sh BUILD_DIR [CASE ...]      CASE: mesh:n, e.g. bunny:2000,
#                                                     or FILE:n for a file of its own
#
# Default cases: bunny:2000 bunny:10000 igea:5000 armadillo_26k:5000
# dragon:20000, meshes from BUILD_DIR/data/meshes (scripts/meshes.py assembles
# them; MCO_DATA_DIR overrides BUILD_DIR/data).
# BENCH_RUNS (default 3) runs of each. A case meshcoarsen fails (exit 1, a bug)
# is reported as refused, and the run goes on. Exit status 0 when every
# case ran, 1 on a setup error.
set -uo pipefail

[[ $# -ge 1 ]] || { echo "usage: bench/bench_coarsen.sh BUILD_DIR [mesh:n ...]" >&2; exit 2; }
build=$1
shift
cases=("$@")
[[ ${#cases[@]} -gt 0 ]] || cases=(bunny:2000 bunny:10000 igea:5000 armadillo_26k:5000 dragon:20000)
meshes=${MCO_DATA_DIR:-$build/data}/meshes
runs=${BENCH_RUNS:-3}
mco=$build/meshcoarsen
driver=$build/bench/meshopt_driver
for tool in "$mco" "$driver" /usr/bin/time; do
  [[ -x $tool ]] || { echo "bench_coarsen.sh: ERROR: missing $tool (build with -DMCO_BENCH=ON)" >&2; exit 1; }
done
tmp=$(mktemp -d "${TMPDIR:-/tmp}/bench_coarsen.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

median() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print (NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2)}'; }

# prints "SECONDS KB" of one timed run, or "refused" / "failed"
timed() {
  local out=$1
  shift
  /usr/bin/time -f "%e %M" -o "$tmp/time" "$@" >"$out.json" 2>"$out.err"
  local rc=$?
  if [[ $rc -eq 1 && $1 == "$mco" ]]; then echo refused; return; fi
  if [[ $rc -ne 0 ]]; then echo failed; return; fi
  tail -n 1 "$tmp/time"
}

measures() { # compare's figures, one line
  "$mco" compare "$1" "$2" --json 2>/dev/null | python3 -c '
import json, sys
d = json.load(sys.stdin)
t = d["topology"]["mesh"]
print("Q mean %.3f  min %.3f  <30deg %.2f%%  val6 %.1f%%  val5-7 %.1f%%  Hausdorff %.3f%%  RMS %.4f%%  selfx %d  V %d  nmE %d  genus %s" % (
  d["q_mean"], d["q_min"], d["pct_angle_below_30"], d["pct_valence6_interior"],
  d["pct_valence5to7_interior"], d["hausdorff_pct"], d["rms_pct"], d["self_intersections"],
  t["referenced_vertices"], t["nonmanifold_edges"], t.get("genus", "?")))'
}

for case in "${cases[@]}"; do
  mesh=${case%:*} n=${case##*:}
  file=$meshes/$mesh.ply
  [[ $mesh == */* ]] && file=$mesh # a file of its own (a subdivided dragon)
  [[ -f $file ]] || { echo "bench_coarsen.sh: ERROR: *** missing $file ***" >&2; exit 1; }
  faces=$("$mco" info "$file" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["faces"])')
  echo "== $mesh -> $n vertices ($faces faces) =="
  ours_s=() ours_kb=() peer_s=() peer_kb=() state=ok
  for ((i = 0; i < runs; ++i)); do
    r=$(timed "$tmp/ours" "$mco" coarsen "$file" "$tmp/ours.ply" -n "$n" --threads 1 --json -q)
    if [[ $r == refused || $r == failed ]]; then state=$r; break; fi
    ours_s+=("${r% *}") ours_kb+=("${r#* }")
    r=$(timed "$tmp/peer" "$driver" "$file" "$tmp/peer.ply" "$n")
    [[ $r == failed ]] && { echo "  meshopt_driver failed: $(tail -n 2 "$tmp/peer.err")"; state=failed; break; }
    peer_s+=("${r% *}") peer_kb+=("${r#* }")
  done
  if [[ $state != ok ]]; then
    echo "  meshcoarsen: $state ($(tail -n 1 "$tmp/ours.err"))"
    r=$(timed "$tmp/peer" "$driver" "$file" "$tmp/peer.ply" "$n")
    echo "  meshopt_simplify: ${r% *} s, peak ${r#* } KB"
    echo "  meshopt_simplify: $(measures "$file" "$tmp/peer.ply")"
    continue
  fi
  python3 - "$tmp/ours.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
s = d["seconds"]
print("  meshcoarsen stages (s): " + "  ".join("%s %.2f" % (k, s[k]) for k in
      ["read", "clean", "refine", "init", "minimise", "repair", "dual", "collapse", "place", "optimize", "write", "total"]))
changes = {k: v for k, v in d["topology_changes"].items() if k != "where"}
print("  passes %d, repair rounds %d, topology changes %s" % (d["passes"], d["repair"]["rounds"],
      changes))
PY
  os=$(median "${ours_s[@]}") ok=$(median "${ours_kb[@]}") ps=$(median "${peer_s[@]}") pk=$(median "${peer_kb[@]}")
  echo "  whole process, median of $runs: meshcoarsen $os s, peak $ok KB ($(awk -v k="$ok" -v f="$faces" 'BEGIN {printf "%.0f", k * 1024 / f}') B/face); meshopt_simplify $ps s, peak $pk KB"
  echo "  time ratio meshcoarsen / meshopt_simplify: $(awk -v a="$os" -v b="$ps" 'BEGIN {printf "%.2f", a / b}')"
  # two threads: the time, and the same bytes with 2 and 4 threads
  t2=$(timed "$tmp/two" "$mco" coarsen "$file" "$tmp/two.ply" -n "$n" --threads 2 --json -q)
  t4=$(timed "$tmp/four" "$mco" coarsen "$file" "$tmp/four.ply" -n "$n" --threads 4 --json -q)
  same=no
  cmp -s "$tmp/ours.ply" "$tmp/two.ply" && cmp -s "$tmp/ours.ply" "$tmp/four.ply" && same=yes
  echo "  --threads 2: ${t2% *} s (1 thread / 2 threads $(awk -v a="$os" -v b="${t2% *}" 'BEGIN {printf "%.2f", a / b}')); the same bytes with 1, 2 and 4 threads: $same"
  echo "  meshcoarsen:      $(measures "$file" "$tmp/ours.ply")"
  echo "  meshopt_simplify: $(measures "$file" "$tmp/peer.ply")"
done
