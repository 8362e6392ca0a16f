#!/usr/bin/env bash
# Runs tests/blender_test.py in Debian's Blender (background mode, factory
# settings) and checks that it passed and that the out-of-range request
# came out as an ERROR report with the library's message.
set -uo pipefail
source_dir="$(cd "$(dirname "$0")/.." && pwd)"
command -v blender >/dev/null || { echo "blender_test.sh: *** blender is not installed ***" >&2; exit 1; }
home=$(mktemp -d)
trap 'rm -rf "$home"' EXIT
# a user's own Blender folders, not this machine's
# with PYTHONPATH (ctest: the build's staged package), Blender's Python takes it
system_env=()
[ -n "${PYTHONPATH:-}" ] && system_env=(--python-use-system-env)
out=$(HOME="$home" blender -b --factory-startup "${system_env[@]}" --python-exit-code 1 \
  --python "$source_dir/tests/blender_test.py" -- "$source_dir" 2>&1)
rc=$?
echo "$out" | grep -E "^(ok|FAIL|reported|package)|failed$|Error" || true
[ $rc -eq 0 ] || { echo "$out" | tail -n 30 >&2; echo "blender_test.py failed (exit $rc)" >&2; exit 1; }
case "$out" in # (not grep -q: it would cut echo off, a failure under pipefail)
  *"out of range"*) ;;
  *) echo "no ERROR report with the library's message" >&2; exit 1 ;;
esac
echo "1 passed, 0 failed"
