#!/usr/bin/env bash
# The Python package as pip builds it: a copy of the repository (no build
# folders, no .git) installed with `pip install --no-build-isolation
# --no-index` into a fresh virtual environment (--system-site-packages:
# numpy and cffi from Debian), and its wheel (`pip wheel`) installed into a
# second one; from another directory, each imports the package from its
# environment with the library inside it, coarsens to exactly n with the
# same bytes as the program (BUILD/meshcoarsen), from Python and from
# `python -m meshcoarsen`, has the library's version and raises ValueError
# for an n out of range.
#   tests/pip_test.sh BUILD DATA_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
mesh="$(cd "$2" && pwd)/meshes/bunny.ply"
source_dir="$(cd "$(dirname "$0")/.." && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
test -f "$mesh" || { echo "pip_test.sh: *** missing $mesh ***" >&2; exit 1; }
mkdir "$tmp/src"
(cd "$source_dir" && tar --exclude='./build*' --exclude=./.git --exclude='*/__pycache__' \
  --exclude='*.egg-info' -cf - .) | (cd "$tmp/src" && tar -xf -)
"$build/meshcoarsen" coarsen "$mesh" "$tmp/program.ply" -n 2000 -q
version=$("$build/meshcoarsen" --version | awk '{print $2}')

check() { # VENV: the package of VENV, as a user has it
  local venv=$1
  (
    cd /
    unset PYTHONPATH
    "$venv/bin/python" - "$venv" "$mesh" "$tmp" "$version" <<'PY'
import filecmp, os, sys
venv, mesh, tmp, version = sys.argv[1:]
import meshcoarsen as mc
from meshcoarsen import _config
assert mc.__file__.startswith(venv + "/"), mc.__file__
assert _config.LIBRARY.startswith(venv + "/") and os.path.isfile(_config.LIBRARY), _config.LIBRARY
assert mc.__version__ == version, (mc.__version__, version)
v, f = mc.read(mesh)
v2, f2, report = mc.coarsen(v, f, 2000)
assert len(v2) == 2000, len(v2)
out = os.path.join(tmp, "python.ply")
mc.write(out, v2, f2)
assert filecmp.cmp(out, os.path.join(tmp, "program.ply"), shallow=False), "bytes differ"
try:
    mc.coarsen(v, f, 10**9)
    raise SystemExit("n=10**9 was not refused")
except ValueError as e:
    assert "out of range" in str(e), e
print("pip package in", os.path.dirname(mc.__file__), mc.__version__)
PY
    "$venv/bin/python" -m meshcoarsen coarsen "$mesh" "$tmp/module.ply" -n 2000 -q
    cmp "$tmp/module.ply" "$tmp/program.ply"
    [ "$("$venv/bin/meshcoarsen" --version)" = "meshcoarsen $version" ]
  )
}

/usr/bin/python3 -m venv --system-site-packages "$tmp/venv"
"$tmp/venv/bin/pip" install -q --no-build-isolation --no-index "$tmp/src"
check "$tmp/venv"
"$tmp/venv/bin/pip" wheel -q --no-build-isolation --no-index --no-deps -w "$tmp/wheels" "$tmp/src"
wheel=$(ls "$tmp"/wheels/meshcoarsen-"$version"-*.whl)
/usr/bin/python3 -m venv --system-site-packages "$tmp/wheel_venv"
"$tmp/wheel_venv/bin/pip" install -q --no-index "$wheel"
check "$tmp/wheel_venv"
echo "wheel $(basename "$wheel")"
echo "2 passed, 0 failed"
