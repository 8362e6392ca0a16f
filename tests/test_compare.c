/*
 * Tests of the measures (measure/compare.c): exact distances to a surface and
 * per-triangle quality.
 */
#include "check.h"
#include "fixtures.h"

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

static void test_compare(void) {
  mco_compare_result c;
  mco_mesh ico = make_icosphere(0, 1);
  CHECK(mco_compare(&ico, &ico, 200000, 1, &c) == MCO_OK);
  CHECK(c.hausdorff_pct < 1e-9 && c.rms_pct < 1e-9); /* rounding only */
  CHECK(fabs(c.q_min - 1) < 1e-12 && fabs(c.q_mean - 1) < 1e-12);
  CHECK(fabs(c.min_angle_min - 60) < 1e-9);
  CHECK_EQ_U(c.self_intersections, 0);
  CHECK_EQ_U(c.interior_vertices, 12);
  CHECK(c.pct_valence6_interior == 0 && c.pct_valence5to7_interior == 100); /* valence 5 */
  /* the histograms: 20 triangles of 60 degrees, 12 vertices of valence 5 */
  for (int b = 0; b < MCO_ANGLE_BINS; ++b) CHECK_EQ_U(c.angle_histogram[b], b == 5 ? 20 : 0);
  for (int b = 0; b < MCO_VALENCE_BINS; ++b) CHECK_EQ_U(c.valence_histogram[b], b == 2 ? 12 : 0);
  mco_mesh_free(&ico);
  /* a fine sphere against one scaled by 1.1: 10% of the radius; the
     diagonal of the unit sphere's box is 2 sqrt(3) */
  mco_mesh a = make_icosphere(5, 1), b = make_icosphere(5, 1.1);
  CHECK(mco_compare(&a, &b, 200000, 1, &c) == MCO_OK);
  double expected = 0.1 / (2 * sqrt(3.0)) * 100;
  printf("  sphere x1.1: Hausdorff %.4f%% (expected %.4f%%), RMS %.4f%%\n", c.hausdorff_pct,
         expected, c.rms_pct);
  CHECK(fabs(c.hausdorff_pct - expected) < 0.02 * expected);
  CHECK(c.rms_pct <= c.hausdorff_pct && c.rms_pct > 0.9 * expected);
  /* every triangle and interior vertex in one bin: valences 5 and 6 only */
  uint64_t triangles = 0, vertices = 0;
  for (int k = 0; k < MCO_ANGLE_BINS; ++k) triangles += c.angle_histogram[k];
  for (int k = 0; k < MCO_VALENCE_BINS; ++k) vertices += c.valence_histogram[k];
  CHECK_EQ_U(triangles, b.face_count);
  CHECK_EQ_U(vertices, c.interior_vertices);
  CHECK_EQ_U(c.valence_histogram[2], 12);
  CHECK_EQ_U(c.valence_histogram[3], b.vertex_count - 12);
  mco_mesh_free(&a);
  mco_mesh_free(&b);
  /* two triangles that cross, and two that do not */
  double p[] = {0, 0, 0, 2, 0, 0, 0, 2, 0, 0.5, 0.5, -1, 0.5, 0.5, 1, 1.5, 1.5, 0};
  uint32_t f[] = {0, 1, 2, 3, 4, 5};
  mco_mesh x = {6, 2, p, f};
  CHECK(mco_compare(&x, &x, 1000, 1, &c) == MCO_OK);
  CHECK_EQ_U(c.self_intersections, 1);
  double q[] = {0, 0, 0, 2, 0, 0, 0, 2, 0, 0.5, 0.5, 1, 0.5, 0.5, 2, 1.5, 1.5, 1};
  mco_mesh y = {6, 2, q, f};
  CHECK(mco_compare(&y, &y, 1000, 1, &c) == MCO_OK);
  CHECK_EQ_U(c.self_intersections, 0);
}

int main(void) {
  RUN(test_point_distances_and_quality);
  RUN(test_compare);
  FINISH();
}
