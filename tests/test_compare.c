/*
 * Tests of the measures (measure/compare.c): exact distances to a surface and
 * per-triangle quality.
 */
#include "check.h"
#include "fixtures.h"
#include "mesh/mesh.h"

#include <math.h>
#include <string.h>

/* mco_point_distances and mco_mesh_quality on a tetrahedron and an
   equilateral triangle. */
static void test_point_distances_and_quality(void) {
  mco_mesh m = make_mesh(tet_p, 4, tet_f, 4);
  const double points[] = {-1, 0, 0, 1, 1, 1, 0.25, 0.25, 0, 0, 0, 3};
  double d[4];
  CHECK(mco_point_distances(&m, points, 4, d) == MCO_OK);
  CHECK(fabs(d[0] - 1) < 1e-12 && fabs(d[1] - 2 / sqrt(3.0)) < 1e-12 && d[2] == 0 &&
        fabs(d[3] - 2) < 1e-12);
  const double nan_point[] = {NAN, 0, 0};
  CHECK(mco_point_distances(&m, nan_point, 1, d) == MCO_ERROR_INVALID_ARGUMENT);
  double q[4], angle[4];
  uint32_t valence[4];
  CHECK(mco_mesh_quality(&m, q, angle, valence) == MCO_OK);
  CHECK(fabs(q[2] - 1) < 1e-12 && fabs(angle[2] - 60) < 1e-9); /* the face (1, 2, 3) */
  CHECK(q[0] < 1 && fabs(angle[0] - 45) < 1e-9);
  for (int v = 0; v < 4; ++v) CHECK_EQ_U(valence[v], 3);
  mco_mesh empty;
  memset(&empty, 0, sizeof empty);
  CHECK(mco_point_distances(&empty, points, 1, d) == MCO_ERROR_EMPTY);
  mco_mesh_free(&m);
}

int main(void) {
  RUN(test_point_distances_and_quality);
  FINISH();
}
