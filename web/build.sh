#!/bin/sh
# Builds the WebAssembly module, meshcoarsen.wasm, beside this script (or
# into the folder given) with Debian's emscripten: the library's sources
# (CMakeLists.txt's MCO_SOURCES, less the PNG and HTML reports, which need
# zlib) and binding.c, as one standalone module that imports only a few WASI
# functions and env.progress (meshcoarsen.js gives them), single-threaded.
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
  -sMAXIMUM_MEMORY=4294967296 -sTOTAL_STACK=8388608 -sERROR_ON_UNDEFINED_SYMBOLS=0 \
  "${EMCC_FLAGS:-}"
echo "$out/meshcoarsen.wasm: $(wc -c < "$out/meshcoarsen.wasm") bytes"
