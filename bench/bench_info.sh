#!/usr/bin/env bash
# bench_info.sh: whole-process cost of `meshcoarsen info MESH --json` beside
# `assimp info MESH -r` (Debian's assimp-utils; -r: a raw import without
# post-processing).
#
#   bench/bench_info.sh BUILD_DIR [MESH]
#
# How it measures: both commands run 5 times (BENCH_RUNS overrides), taking
# turns (meshcoarsen, assimp, meshcoarsen, ...) so that machine noise hits
# both alike, each under /usr/bin/time -f "%e %M" (elapsed seconds, peak
# resident KB of the whole process). It prints the median seconds and the
# median peak KB of each, their ratio, and meshcoarsen's peak bytes per input
# face, with F taken from the "faces" key of meshcoarsen's JSON (the input
# faces, the first "faces" key in it). Default MESH: the dragon,
# BUILD_DIR/data/meshes/dragon.ply (scripts/meshes.py; MCO_DATA_DIR overrides
# BUILD_DIR/data).
# Exit status: 0 after a complete measurement, 1 on an error, 2 on bad usage.
set -euo pipefail

die() {
  echo "bench_info.sh: ERROR: $*" >&2
  exit 1
}

if [[ $# -lt 1 || $# -gt 2 || $1 == -h || $1 == --help ]]; then
  echo "usage: bench/bench_info.sh BUILD_DIR [MESH]" >&2
  exit 2
fi

build_dir=$1
mesh=${2:-${MCO_DATA_DIR:-$build_dir/data}/meshes/dragon.ply}
runs=${BENCH_RUNS:-5}
mco=$build_dir/meshcoarsen

[[ $runs =~ ^[1-9][0-9]*$ ]] || die "BENCH_RUNS must be a positive count, not '$runs'"
[[ -x $mco ]] || die "no meshcoarsen program at $mco (build it first)"
[[ -x /usr/bin/time ]] || die "/usr/bin/time is missing (apt-get install time)"
command -v assimp >/dev/null || die "the assimp command is missing (apt-get install assimp-utils)"
[[ -f $mesh && -r $mesh ]] || die "*** mesh file missing or unreadable: $mesh ***"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/bench_info.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# runs "$@" under /usr/bin/time, stdout and stderr to $tmp/out; prints "SECONDS KB"
timed() {
  if ! /usr/bin/time -f "%e %M" -o "$tmp/time" "$@" >"$tmp/out" 2>&1; then
    echo "bench_info.sh: ERROR: failed: $*" >&2
    tail -n 20 "$tmp/out" >&2
    return 1
  fi
  tail -n 1 "$tmp/time"
}

median() {
  printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 }
    END { if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

mco_s=() mco_kb=() as_s=() as_kb=()
faces=
for ((i = 1; i <= runs; ++i)); do
  read -r s kb < <(timed "$mco" info "$mesh" --json) || die "meshcoarsen info failed on $mesh"
  mco_s+=("$s") mco_kb+=("$kb")
  if [[ -z $faces ]]; then
    faces=$(grep -o '"faces":[0-9]*' "$tmp/out" | head -n 1 | cut -d: -f2 || true)
  fi
  read -r s kb < <(timed assimp info "$mesh" -r) || die "assimp info failed on $mesh"
  as_s+=("$s") as_kb+=("$kb")
done
[[ $faces =~ ^[0-9]+$ && $faces -gt 0 ]] || die "no \"faces\" count in meshcoarsen's JSON output"

m_s=$(median "${mco_s[@]}") m_kb=$(median "${mco_kb[@]}")
a_s=$(median "${as_s[@]}") a_kb=$(median "${as_kb[@]}")

echo "bench_info.sh: $(basename "$mesh"), $faces faces, $runs runs of each, alternating"
printf '  %-34s %10s %12s %14s\n' "command" "median s" "peak KB" "peak B/face"
awk -v s="$m_s" -v kb="$m_kb" -v f="$faces" -v label="meshcoarsen info --json" \
  'BEGIN { printf "  %-34s %10.2f %12d %14.1f\n", label, s, kb, kb * 1024 / f }'
awk -v s="$a_s" -v kb="$a_kb" -v f="$faces" -v label="assimp info -r" \
  'BEGIN { printf "  %-34s %10.2f %12d %14.1f\n", label, s, kb, kb * 1024 / f }'
awk -v m="$m_s" -v a="$a_s" -v mk="$m_kb" -v ak="$a_kb" 'BEGIN {
  if (m > 0) printf "  time ratio assimp / meshcoarsen: %.2fx\n", a / m
  else print "  time ratio assimp / meshcoarsen: n/a (meshcoarsen under 0.01 s)"
  printf "  peak ratio assimp / meshcoarsen: %.2fx\n", ak / mk }'
echo "  all runs (s KB): meshcoarsen: $(paste -d' ' <(printf '%s\n' "${mco_s[@]}") \
<(printf '%s\n' "${mco_kb[@]}") | paste -sd, -)"
echo "                   assimp:      $(paste -d' ' <(printf '%s\n' "${as_s[@]}") \
<(printf '%s\n' "${as_kb[@]}") | paste -sd, -)"
awk -v kb="$m_kb" -v f="$faces" 'BEGIN {
  bpf = kb * 1024 / f
  printf "meshcoarsen info peak: %.1f bytes/face (whole process, includes stats and clean-up)\n", bpf }'
