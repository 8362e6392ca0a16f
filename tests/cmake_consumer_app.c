/*
 * A program built against meshcoarsen from outside the project (through
 * pkg-config or CMake's package, tests/install_test.sh): it makes the demo
 * mesh, checks its statistics, and that the library's version is the
 * header's (and the package's, where EXPECTED_VERSION is not empty).
 */
#include <meshcoarsen.h>

#include <stdio.h>
#include <string.h>

#ifndef EXPECTED_VERSION
#define EXPECTED_VERSION ""
#endif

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
  if (strcmp(mco_version(), MCO_VERSION_STRING) != 0) return 1;
  if (EXPECTED_VERSION[0] && strcmp(mco_version(), EXPECTED_VERSION) != 0) {
    fprintf(stderr, "version %s, the package says %s\n", mco_version(), EXPECTED_VERSION);
    return 1;
  }
  return 0;
}
