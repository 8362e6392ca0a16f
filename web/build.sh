#!/bin/sh
# Builds the WebAssembly module, meshcoarsen.wasm, beside this script (or
# into the folder given) with Debian's emscripten: the library's sources
# (CMakeLists.txt's MCO_SOURCES, less the PNG and HTML reports, which need
# zlib) and binding.c, as one standalone module that imports only a few WASI
# functions and env.progress (meshcoarsen.js gives them; imports.js declares
# the last for the link), single-threaded.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
out=${1:-$here}
mkdir -p "$out"
# Debian's emscripten runs its JavaScript tools with the machine's node, which
# finds Debian's node modules (acorn) only through NODE_PATH when it is not
# Debian's own node
export NODE_PATH="${NODE_PATH:+$NODE_PATH:}/usr/share/nodejs"
command -v emcc > /dev/null || {
  echo "web/build.sh: emcc not found (apt-get install emscripten)" >&2
  exit 1
}
sources=$(sed -n '/^set(MCO_SOURCES/,/)/p' "$root/CMakeLists.txt" | tr -s ' ()\n' '\n' |
  grep '\.c$' | grep -v -e 'src/report/render.c' -e 'src/report/html_report.c')
cd "$root"
# shellcheck disable=SC2086
emcc -O3 -std=c11 -DNDEBUG -DMCO_NO_ZLIB -Iinclude -Isrc -Wall -Wextra -Werror \
  -Wno-unused-command-line-argument \
  $sources web/binding.c -o "$out/meshcoarsen.wasm" \
  --no-entry -sSTANDALONE_WASM=1 -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=33554432 \
  -sMAXIMUM_MEMORY=4294967296 -sTOTAL_STACK=8388608 -sERROR_ON_UNDEFINED_SYMBOLS=1 --js-library web/imports.js \
  "${EMCC_FLAGS:-}"
# what the module imports is what meshcoarsen.js gives it, nothing else
node -e '
const fs = require("fs");
const wanted = ["env.progress", "env.emscripten_notify_memory_growth", "wasi_snapshot_preview1.clock_time_get",
  "wasi_snapshot_preview1.environ_sizes_get", "wasi_snapshot_preview1.environ_get", "wasi_snapshot_preview1.fd_write"];
const module = new WebAssembly.Module(fs.readFileSync(process.argv[1]));
const extra = WebAssembly.Module.imports(module).map((i) => i.module + "." + i.name).filter((i) => !wanted.includes(i));
if (extra.length) {
  console.error("web/build.sh: the module imports what meshcoarsen.js does not give: " + extra.join(", "));
  process.exit(1);
}' "$out/meshcoarsen.wasm"
echo "$out/meshcoarsen.wasm: $(wc -c < "$out/meshcoarsen.wasm") bytes"
