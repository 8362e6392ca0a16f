#!/usr/bin/env bash
# bench_peers.sh: the coarsening's output quality beside its peers. For each
# case (mesh, n) it runs once, each under /usr/bin/time (elapsed seconds,
# peak KB):
#   - the dual:      meshcoarsen coarsen MESH OUT -n N --optimize 0 --threads 1
#   - meshcoarsen:   meshcoarsen coarsen MESH OUT -n N --threads 1 (default options)
#   - adaptive:      the same with --adapt 2
#   - CGAL:          cgal_remesh MESH OUT N (isotropic_remeshing, 5 iterations,
#                    border edges constrained, no feature edges, the edge length
#                    aimed at N over at most 4 remeshes from the input; its
#                    seconds are those of all of them, the kept one's in the notes)
#   - meshoptimizer: meshopt_driver MESH OUT N (meshopt_simplify, target 6 N
#                    indices, error FLT_MAX, no options)
# then `meshcoarsen compare MESH OUT --json` on every output, and prints one
# markdown table, a row per case and tool: the output's vertices (= N when
# exactly N), Q mean and min, % valence 6 of the interior vertices, % triangles
# with an angle below 30 degrees, two-sided Hausdorff distance and RMS distance
# in % of the input's diagonal, self-intersecting triangle pairs, genus and edge components
# of the output, seconds and peak MB; each case's first row is the cleaned
# input's vertices, genus, edge components and boundary loops. A second table
# gives compare's histograms of each output: triangles by smallest angle (bins
# of 10 degrees) and interior vertices by valence. A
# tool that fails on a case gets a row saying so (with its last message) and
# the run goes on.
#
#   bench/bench_peers.sh BUILD_DIR [CASE ...]     CASE: mesh:n or mesh:P% (P% of the
#                                                  cleaned input's vertices, as
#                                                  meshcoarsen's -n P%), or FILE:n,
#                                                  or a group: cad (the CAD parts)
#                                                  or parts (the models of many
#                                                  parts), each at 500 and 2,000
#                                                  where the mesh takes it
#
# Default cases: bunny:2000 igea:5000 dragon:20000 fandisk:1000 hinge_cad:20%
# hinge_cad:5%, meshes from BUILD_DIR/data/meshes (scripts/meshes.py
# assembles them; MCO_DATA_DIR overrides BUILD_DIR/data). For a P% case N is
# the vertex count meshcoarsen resolves P% to (its JSON's n), given to the
# peers. BENCH_KEEP=DIR keeps every output as DIR/<mesh>_<n>_<tool>.ply.
# BENCH_TOOLS (default "dual meshcoarsen adaptive cgal meshopt") chooses the rows.
# Exit status 0 when every case ran (whatever the tools did), 1 on a setup
# error.
set -uo pipefail

[[ $# -ge 1 ]] || { echo "usage: bench/bench_peers.sh BUILD_DIR [mesh:n ...]" >&2; exit 2; }
build=$1
shift
asked=("$@")
[[ ${#asked[@]} -gt 0 ]] || asked=(bunny:2000 igea:5000 dragon:20000 fandisk:1000 hinge_cad:20% hinge_cad:5%)
meshes=${MCO_DATA_DIR:-$build/data}/meshes
mco=$build/meshcoarsen
tools=${BENCH_TOOLS:-dual meshcoarsen adaptive cgal meshopt}
declare -A group=([cad]="fandisk hinge_cad rotor sl1_bed_cad hex_nut_cad asterion_bed_cad gmax_bed_cad koonovo_bed_cad"
  [parts]="ford_focus_artist piano_artist table_football_dirty teddy_artist pine_leaves wheelchair_dirty bicycle_thin")
cases=()
for a in "${asked[@]}"; do
  if [[ -n ${group[$a]:-} ]]; then
    for mesh in ${group[$a]}; do
      [[ -f $meshes/$mesh.ply ]] || { echo "bench_peers.sh: ERROR: *** missing $meshes/$mesh.ply ***" >&2; exit 1; }
      # n_max: twice the cleaned input's vertices
      most=$("$mco" info "$meshes/$mesh.ply" --json |
        python3 -c 'import json,sys; print(2 * json.load(sys.stdin)["clean"]["referenced_vertices"])') ||
        { echo "bench_peers.sh: ERROR: info failed on $meshes/$mesh.ply" >&2; exit 1; }
      for n in 500 2000; do [[ $n -le $most ]] && cases+=("$mesh:$n"); done
    done
  else
    cases+=("$a")
  fi
done
cgal=$build/bench/cgal_remesh
meshopt=$build/bench/meshopt_driver
for tool in "$mco" "$cgal" "$meshopt" /usr/bin/time; do
  [[ -x $tool ]] || { echo "bench_peers.sh: ERROR: missing $tool (build with -DMCO_BENCH=ON)" >&2; exit 1; }
done
keep=${BENCH_KEEP:-}
[[ -z $keep ]] || mkdir -p "$keep" || exit 1
tmp=$(mktemp -d "${TMPDIR:-/tmp}/bench_peers.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# runs a tool under /usr/bin/time; prints "SECONDS KB", or "failed RC"
timed() {
  local out=$1
  shift
  /usr/bin/time -f "%e %M" -o "$tmp/time" "$@" >"$out.stdout" 2>"$out.err"
  local rc=$?
  if [[ $rc -ne 0 ]]; then echo "failed $rc"; return; fi
  tail -n 1 "$tmp/time"
}

# one table row from compare's JSON: row CASE TOOL N SECONDS KB NOTES INPUT OUTPUT
row() {
  local case=$1 tool=$2 n=$3 s=$4 kb=$5 notes=$6 input=$7 output=$8
  "$mco" compare "$input" "$output" --json 2>"$tmp/compare.err" >"$tmp/compare.json" ||
    { echo "| $case | $tool | compare failed: $(tail -n 1 "$tmp/compare.err") | | | | | | | | | | | |"; return; }
  python3 - "$tmp/compare.json" "$case" "$tool" "$n" "$s" "$kb" "$notes" "$tmp/histograms" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
case, tool, n, s, kb, notes = sys.argv[2:8]
t = d["topology"]["mesh"]
v = t["referenced_vertices"]
verts = "%d = N" % v if v == int(n) else "%d (%+d)" % (v, v - int(n))
print("| %s | %s | %s | %.3f | %.3f | %.1f | %.2f | %.3f | %.3f | %d | %s / %d | %.2f | %.0f | %s |" % (
  case, tool, verts, d["q_mean"], d["q_min"], d["pct_valence6_interior"],
  d["pct_angle_below_30"], d["hausdorff_pct"], d["rms_pct"], d["self_intersections"],
  t.get("genus", "?"), t["edge_components"], float(s), float(kb) / 1024, notes))
with open(sys.argv[8], "a") as h:
    h.write("| %s | %s | %s | %s |\n" % (case, tool, " / ".join(map(str, d["angle_histogram"])),
                                         " / ".join(map(str, d["valence_histogram"]))))
PY
}

declare -A shown=([dual]="meshcoarsen --optimize 0 (the dual)" [meshcoarsen]="meshcoarsen"
  [adaptive]="meshcoarsen --adapt 2"
  [cgal]="CGAL isotropic_remeshing" [meshopt]="meshopt_simplify")
echo "| case | tool | vertices | Q mean | Q min | valence 6 % | < 30 deg % | Hausdorff % | RMS % | self-x | genus / comp. | s | peak MB | notes |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for case in "${cases[@]}"; do
  mesh=${case%:*} n=${case##*:}
  file=$meshes/$mesh.ply
  [[ $mesh == */* ]] && file=$mesh
  [[ -f $file ]] || { echo "bench_peers.sh: ERROR: *** missing $file ***" >&2; exit 1; }
  name=$(basename "$mesh" .ply)
  label="$name $n"
  "$mco" info "$file" --json 2>/dev/null | python3 -c '
import json, sys
c = json.load(sys.stdin)["clean"]
print("| %s | input (cleaned) | %d | | | | | | | | %s / %d | | | %d boundary loops |" % (
  sys.argv[1], c["referenced_vertices"], c.get("genus", "?"), c["edge_components"], c["boundary_loops"]))' "$name $n"
  # the dual first: for a P% case its JSON says which N that is
  N=
  [[ $n == *% ]] || N=$n
  for tool in $tools; do
    out=$tmp/$tool.ply
    rm -f "$out"
    case $tool in
      dual) r=$(timed "$tmp/$tool" "$mco" coarsen "$file" "$out" -n "$n" --optimize 0 --threads 1 --json -q) ;;
      meshcoarsen) r=$(timed "$tmp/$tool" "$mco" coarsen "$file" "$out" -n "${N:-$n}" --threads 1 --json -q) ;;
      adaptive) r=$(timed "$tmp/$tool" "$mco" coarsen "$file" "$out" -n "${N:-$n}" --adapt 2 --threads 1 --json -q) ;;
      cgal | meshopt)
        if [[ -z $N ]]; then
          echo "| $label | ${shown[$tool]} | not run: N unknown (meshcoarsen failed to resolve $n) | | | | | | | | | | | |"
          continue
        fi
        bin=$cgal
        [[ $tool == meshopt ]] && bin=$meshopt
        r=$(timed "$tmp/$tool" "$bin" "$file" "$out" "$N") ;;
    esac
    if [[ $tool == dual || $tool == meshcoarsen ]] && [[ -z $N && $r != failed* ]]; then
      N=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["n"])' "$tmp/$tool.stdout")
      label="$name $n (N $N)"
    fi
    if [[ $r == failed* ]]; then
      msg=$(tail -n 1 "$tmp/$tool.err" | tr '|' '/')
      echo "| $label | ${shown[$tool]} | failed (exit ${r#failed }): $msg | | | | | | | | | | | |"
      continue
    fi
    notes=
    if [[ $tool == cgal ]]; then # "..., edge length L, K remeshes, S s for the kept one, ..."
      notes=$(sed -n 's/.*edge length \([^,]*\), \([0-9]*\) remeshes, \([0-9.]*\) s for the kept one.*/L \1, \2 remeshes, kept one \3 s/p' "$tmp/$tool.stdout")
    fi
    row "$label" "${shown[$tool]}" "$N" "${r% *}" "${r#* }" "$notes" "$file" "$out"
    [[ -z $keep ]] || cp "$out" "$keep/${name}_${N}_$tool.ply"
  done
done
echo
echo "| case | tool | triangles by smallest angle, 0-10 / 10-20 / 20-30 / 30-40 / 40-50 / 50-60 deg | interior vertices by valence, <=3 / 4 / 5 / 6 / 7 / 8 / 9 / >=10 |"
echo "|---|---|---|---|"
[[ -f $tmp/histograms ]] && cat "$tmp/histograms"
exit 0
