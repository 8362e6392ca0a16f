#!/bin/sh
# Runs one fuzzer on one core: run_fuzz.sh BUILD_DIR FMT|coarsen SECONDS [WORK_DIR]
# The fuzzer grows a working corpus in WORK_DIR/FMT (seeded from
# fuzz/corpus/FMT), writes crash/leak/timeout inputs to WORK_DIR/artifacts-FMT/
# and its log to WORK_DIR/FMT.log; nothing is written into the repository.
# Afterwards, `-merge=1` folds the new inputs into fuzz/corpus/FMT (see README.md).
set -eu
build=$1 fmt=$2 seconds=$3 work=${4:-/tmp/mco-fuzz}
here=$(cd "$(dirname "$0")" && pwd)
dict=-dict=$here/$fmt.dict
[ "$fmt" = gz ] && dict=-dict=$here/ply.dict
[ "$fmt" = coarsen ] && dict=-use_value_profile=0
mkdir -p "$work/$fmt" "$work/artifacts-$fmt"
exec "$build/fuzz/fuzz_$fmt" -max_total_time="$seconds" -max_len=4096 -rss_limit_mb=2048 \
  -timeout=30 -print_final_stats=1 "$dict" \
  -artifact_prefix="$work/artifacts-$fmt/" "$work/$fmt" "$here/corpus/$fmt" >"$work/$fmt.log" 2>&1
