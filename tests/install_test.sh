#!/usr/bin/env bash
# Installs the build into a temporary prefix and builds a program against
# the installed header and library through pkg-config, static and shared.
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
echo "1 passed, 0 failed"
