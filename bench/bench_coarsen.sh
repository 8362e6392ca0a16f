#!/usr/bin/env bash
# bench_coarsen.sh: the coarsening's quality and speed benchmark. For each case
# (mesh, n) it runs, taking turns, the whole process `meshcoarsen coarsen
# MESH OUT -n N --threads 1 --json` and `meshopt_driver MESH OUT N`
# (meshoptimizer's meshopt_simplify, target 6 n indices, error FLT_MAX, no
# options), each under /usr/bin/time (elapsed seconds, peak KB), then
# `meshcoarsen compare` on both outputs. It prints per case: meshcoarsen's
# seconds per stage (from its JSON), the median whole-process seconds and
# peak memory of both, their ratio, and the measures of both outputs.
#
#   bench/bench_coarsen.sh BUILD_DIR [CASE ...]      CASE: mesh:n, e.g. bunny:2000
#
# Default cases: bunny:2000 bunny:10000 igea:5000 armadillo_26k:5000
# dragon:20000, meshes from ../shared/meshes beside the source tree.
# BENCH_RUNS (default 3) runs of each. A case meshcoarsen fails (exit 1, a bug)
# is reported as refused, and the run goes on. Exit status 0 when every
# case ran, 1 on a setup error.
set -uo pipefail

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
[[ $# -ge 1 ]] || { echo "usage: bench/bench_coarsen.sh BUILD_DIR [mesh:n ...]" >&2; exit 2; }
build=$1
shift
cases=("$@")
[[ ${#cases[@]} -gt 0 ]] || cases=(bunny:2000 bunny:10000 igea:5000 armadillo_26k:5000 dragon:20000)
meshes=${MCO_SHARED_DIR:-$script_dir/../../shared}/meshes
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
  "$mco" compare "$meshes/$1.ply" "$2" --json 2>/dev/null | python3 -c '
import json, sys
d = json.load(sys.stdin)
t = d["topology"]["mesh"]
print("Q mean %.3f  min %.3f  <30deg %.2f%%  val6 %.1f%%  val5-7 %.1f%%  Hausdorff %.3f%%  RMS %.4f%%  selfx %d  V %d  nmE %d  genus %s" % (
  d["q_mean"], d["q_min"], d["pct_angle_below_30"], d["pct_valence6_interior"],
  d["pct_valence5to7_interior"], d["hausdorff_pct"], d["rms_pct"], d["self_intersections"],
  t["referenced_vertices"], t["nonmanifold_edges"], t.get("genus", "?")))'
}

for case in "${cases[@]}"; do
  mesh=${case%%:*} n=${case##*:}
  [[ -f $meshes/$mesh.ply ]] || { echo "bench_coarsen.sh: ERROR: *** missing $meshes/$mesh.ply ***" >&2; exit 1; }
  faces=$("$mco" info "$meshes/$mesh.ply" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["faces"])')
  echo "== $mesh -> $n vertices ($faces faces) =="
  ours_s=() ours_kb=() peer_s=() peer_kb=() state=ok
  for ((i = 0; i < runs; ++i)); do
    r=$(timed "$tmp/ours" "$mco" coarsen "$meshes/$mesh.ply" "$tmp/ours.ply" -n "$n" --threads 1 --json -q)
    if [[ $r == refused || $r == failed ]]; then state=$r; break; fi
    ours_s+=("${r% *}") ours_kb+=("${r#* }")
    r=$(timed "$tmp/peer" "$driver" "$meshes/$mesh.ply" "$tmp/peer.ply" "$n")
    [[ $r == failed ]] && { echo "  meshopt_driver failed: $(tail -n 2 "$tmp/peer.err")"; state=failed; break; }
    peer_s+=("${r% *}") peer_kb+=("${r#* }")
  done
  if [[ $state != ok ]]; then
    echo "  meshcoarsen: $state ($(tail -n 1 "$tmp/ours.err"))"
    r=$(timed "$tmp/peer" "$driver" "$meshes/$mesh.ply" "$tmp/peer.ply" "$n")
    echo "  meshopt_simplify: ${r% *} s, peak ${r#* } KB"
    echo "  meshopt_simplify: $(measures "$mesh" "$tmp/peer.ply")"
    continue
  fi
  python3 - "$tmp/ours.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
s = d["seconds"]
print("  meshcoarsen stages (s): " + "  ".join("%s %.2f" % (k, s[k]) for k in
      ["read", "clean", "refine", "init", "minimise", "repair", "dual", "write", "total"]))
print("  passes %d, repair rounds %d, topology changes %s" % (d["passes"], d["repair"]["rounds"],
      d["topology_changes"]))
PY
  os=$(median "${ours_s[@]}") ok=$(median "${ours_kb[@]}") ps=$(median "${peer_s[@]}") pk=$(median "${peer_kb[@]}")
  echo "  whole process, median of $runs: meshcoarsen $os s, peak $ok KB ($(awk -v k="$ok" -v f="$faces" 'BEGIN {printf "%.0f", k * 1024 / f}') B/face); meshopt_simplify $ps s, peak $pk KB"
  echo "  time ratio meshcoarsen / meshopt_simplify: $(awk -v a="$os" -v b="$ps" 'BEGIN {printf "%.2f", a / b}')"
  echo "  meshcoarsen:      $(measures "$mesh" "$tmp/ours.ply")"
  echo "  meshopt_simplify: $(measures "$mesh" "$tmp/peer.ply")"
done
