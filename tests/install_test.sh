#!/usr/bin/env bash
# Installs the build into a temporary prefix and builds a program
# (tests/cmake_consumer_app.c) against the installed header and library
# through pkg-config, static and shared, and through CMake's package
# (tests/cmake_consumer: find_package, shared and static), and, in a build
# without sanitizers, from the repository as a subdirectory; checks that the
# shared library exports exactly the header's MCO_API functions and carries
# its versioned SONAME.
set -euo pipefail
build="$1"
source_dir="$(cd "$(dirname "$0")/.." && pwd)"
app="$source_dir/tests/cmake_consumer_app.c"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
test -f "$prefix/include/meshcoarsen.h"
test -x "$prefix/bin/meshcoarsen"
libdir=$(ls -d "$prefix"/lib*/ | head -n 1)
export PKG_CONFIG_PATH="$libdir/pkgconfig"
cc -std=c11 ${MCO_TEST_CFLAGS:-} "$app" -o "$prefix/use_static" $(pkg-config --cflags meshcoarsen) "$libdir/libmeshcoarsen.a" $(pkg-config --libs --static meshcoarsen | sed 's/-lmeshcoarsen//')
"$prefix/use_static"
cc -std=c11 ${MCO_TEST_CFLAGS:-} "$app" -o "$prefix/use_shared" $(pkg-config --cflags --libs meshcoarsen)
LD_LIBRARY_PATH="$libdir" "$prefix/use_shared"
"$prefix/bin/meshcoarsen" --version
# CMake: the installed package, shared then static, and the repository as a subdirectory
flags="${MCO_TEST_CFLAGS:-}"
consumer() { # NAME CMAKE_ARGS...: configure, build and run tests/cmake_consumer
  local name=$1
  shift
  cmake -S "$source_dir/tests/cmake_consumer" -B "$prefix/$name" -DCMAKE_C_FLAGS="$flags" \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" "$@" >"$prefix/$name.log" 2>&1 &&
    cmake --build "$prefix/$name" -j2 >>"$prefix/$name.log" 2>&1 ||
    { cat "$prefix/$name.log" >&2; echo "CMake consumer $name does not build" >&2; exit 1; }
  "$prefix/$name/app"
  "$prefix/$name/app_cxx"
}
consumer package_shared -DCMAKE_PREFIX_PATH="$prefix"
needs=$(ldd "$prefix/package_shared/app") # (whole: grep -q would cut ldd off, a failure under pipefail)
case "$needs" in
  *libmeshcoarsen.so*) ;;
  *) echo "meshcoarsen::meshcoarsen is not the shared library: $needs" >&2; exit 1 ;;
esac
consumer package_static -DCMAKE_PREFIX_PATH="$prefix" -Dmeshcoarsen_STATIC=ON
needs=$(ldd "$prefix/package_static/app")
case "$needs" in
  *libmeshcoarsen*) echo "meshcoarsen_STATIC: the program still needs the shared library" >&2; exit 1 ;;
esac
if [ -z "$flags" ]; then
  consumer subdirectory -DMCO_SOURCE="$source_dir"
fi
# exports: the functions the header marks MCO_API, nothing more, nothing less
so=$(ls "$libdir"/libmeshcoarsen.so.*.*.* | head -n 1)
declared=$(sed -n 's/^MCO_API [^(]*[ *]\(mco_[a-z0-9_]*\)(.*/\1/p' "$prefix/include/meshcoarsen.h" | sort)
exported=$(nm -D --defined-only "$so" | awk '$2 == "T" {print $3}' | sort)
if [ "$declared" != "$exported" ] || [ -z "$declared" ]; then
  echo "exports differ from the header's MCO_API functions:" >&2
  diff <(echo "$declared") <(echo "$exported") >&2 || true
  exit 1
fi
unmarked=$(grep -E '^(const |unsigned )?[a-z_0-9]+ \**mco_[a-z0-9_]*\(' "$prefix/include/meshcoarsen.h" || true)
[ -z "$unmarked" ] || { echo "public functions without MCO_API: $unmarked" >&2; exit 1; }
soname=$(objdump -p "$so" | awk '$1 == "SONAME" {print $2}')
major=$(sed -n 's/^#define MCO_VERSION_MAJOR \([0-9]*\)/\1/p' "$prefix/include/meshcoarsen.h")
[ "$soname" = "libmeshcoarsen.so.$major" ] || { echo "SONAME $soname, expected libmeshcoarsen.so.$major" >&2; exit 1; }
echo "$(echo "$declared" | wc -l) functions exported, SONAME $soname"
echo "1 passed, 0 failed"
