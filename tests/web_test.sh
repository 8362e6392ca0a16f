#!/usr/bin/env bash
# The npm package as a web developer gets it: web/ copied out of the
# repository, its WebAssembly module built there (web/build.sh, Debian's
# emscripten), packed with npm pack, and installed from the tarball into a
# fresh project (no network: it has no dependencies). Then, in that project:
# tests/web_test.mjs from Node, tests/web_types.ts through Debian's tsc
# (--strict; a file with a wrong type must fail it), and the page (the
# installed package's demo/) in headless Chromium (tests/web_page_test.mjs).
#
#   tests/web_test.sh BUILD_DIR DATA_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
data=$(cd "$2" && pwd)
repo=$(cd "$(dirname "$0")/.." && pwd)
meshes=$data/meshes
[ -f "$meshes/bunny.ply" ] || { echo "web_test.sh: no meshes in $meshes" >&2; exit 1; }
for tool in node npm emcc tsc; do
  command -v $tool > /dev/null || { echo "web_test.sh: $tool not found (scripts/setup.sh --test installs it)" >&2; exit 1; }
done
echo "node $(node --version), $(emcc --version | head -n 1), tsc $(tsc --version)"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/web_test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# the package: the sources of web/ and the library, built outside the repository
mkdir -p "$tmp/src"
cp -r "$repo/web" "$repo/include" "$repo/src" "$repo/CMakeLists.txt" "$tmp/src/"
rm -f "$tmp/src/web/meshcoarsen.wasm"
sh "$tmp/src/web/build.sh"
(cd "$tmp/src/web" && npm pack --ignore-scripts --silent --pack-destination "$tmp" > "$tmp/packed")
tarball="$tmp/$(tail -n 1 "$tmp/packed")"
listing=$(tar -tzf "$tarball")
for f in package.json meshcoarsen.js meshcoarsen.d.ts worker.js meshcoarsen.wasm demo/index.html demo/app.js demo/view.js; do
  [[ $listing == *"package/$f"* ]] || { echo "web_test.sh: the tarball has no $f" >&2; exit 1; }
done
echo "packed $(basename "$tarball"): $(wc -c < "$tarball") bytes"

# a project that installs it
mkdir -p "$tmp/app"
cd "$tmp/app"
echo '{"name": "app", "private": true, "type": "module"}' > package.json
npm install --offline --no-audit --no-fund --silent "$tarball"
cp "$repo/tests/web_test.mjs" "$repo/tests/web_types.ts" .
mkdir -p out
node web_test.mjs "$meshes" "$build/meshcoarsen" out

# the declarations, as TypeScript checks a project's use of them
tsconfig='{"compilerOptions": {"strict": true, "noEmit": true, "target": "es2020", "module": "node16",
  "moduleResolution": "node16", "lib": ["es2020", "dom"], "skipLibCheck": false}, "files": ["FILE"]}'
echo "${tsconfig/FILE/web_types.ts}" > tsconfig.json
tsc -p tsconfig.json
echo "ok   the declarations type-check a project's use"
sed 's/const single: Float32Array = f32.positions;/const single: Float64Array = f32.positions;/' web_types.ts > web_wrong.ts
echo "${tsconfig/FILE/web_wrong.ts}" > tsconfig.json
if tsc -p tsconfig.json > out/tsc_wrong.txt 2>&1; then
  echo "FAIL a wrong type (Float32Array positions taken as Float64Array) passes tsc" >&2
  exit 1
fi
echo "ok   a wrong type fails tsc: $(grep -o 'error TS[0-9]*' out/tsc_wrong.txt | head -n 1)"

# the page, served from the installed package's folder, on the dragon (a run
# of seconds, so that a page it blocked would show)
node "$repo/tests/web_page_test.mjs" node_modules/meshcoarsen "$meshes/dragon.ply" 20000 "$build/meshcoarsen" out
