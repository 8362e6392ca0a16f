#!/usr/bin/env bash
# Installs the build into a temporary prefix and builds a program against
# the installed header and library through pkg-config, static and shared;
# checks that the shared library exports exactly the header's MCO_API
# functions and carries its versioned SONAME.
set -euo pipefail
build="$1"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
test -f "$prefix/include/meshcoarsen.h"
test -x "$prefix/bin/meshcoarsen"
libdir=$(ls -d "$prefix"/lib*/ | head -n 1)
export PKG_CONFIG_PATH="$libdir/pkgconfig"
cat > "$prefix/use.c" <<'C'
#include <meshcoarsen.h>
#include <stdio.h>
#include <string.h>
int main(void) {
  mco_mesh m;
  mco_demo_options o = {24, 1};
  if (mco_demo_mesh(&o, &m) != MCO_OK) return 1;
  mco_mesh_stats s;
  if (mco_mesh_stats_compute(&m, &s) != MCO_OK || s.euler_characteristic != -2) {
    fprintf(stderr, "unexpected statistics\n");
    return 1;
  }
  printf("%s %u faces\n", mco_version(), m.face_count);
  mco_mesh_free(&m);
  return strcmp(mco_version(), MCO_VERSION_STRING) != 0;
}
C
cc -std=c11 ${MCO_TEST_CFLAGS:-} "$prefix/use.c" -o "$prefix/use_static" $(pkg-config --cflags meshcoarsen) "$libdir/libmeshcoarsen.a" $(pkg-config --libs --static meshcoarsen | sed 's/-lmeshcoarsen//')
"$prefix/use_static"
cc -std=c11 ${MCO_TEST_CFLAGS:-} "$prefix/use.c" -o "$prefix/use_shared" $(pkg-config --cflags --libs meshcoarsen)
LD_LIBRARY_PATH="$libdir" "$prefix/use_shared"
"$prefix/bin/meshcoarsen" --version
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
