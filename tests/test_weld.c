/*
 * Tests of welding (mesh/weld.c): bit-identical positions joined (-0 equal to +0),
 * and positions within a tolerance.
 */
#include "check.h"
#include "fixtures.h"
#include "mesh/mesh.h"

static void test_weld_exact_and_signed_zero(void) {
  /* two triangles of a square, stored as soup; -0 must weld with +0 */
  const double p[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, -0.0, 0, 0, 1, 1, 0, 0, 1, 0};
  const uint32_t f[] = {0, 1, 2, 3, 4, 5};
  mco_mesh m = make_mesh(p, 6, f, 2);
  mco_mesh_stats s;
  CHECK(mco_mesh_stats_compute(&m, &s) == MCO_OK);
  CHECK_EQ_U(s.duplicate_positions, 2);
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(rep.welded_vertices, 2);
  CHECK_EQ_U(clean.vertex_count, 4);
  CHECK_EQ_U(rep.result.boundary_edges, 4);
  CHECK_EQ_U(rep.result.edges, 5);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
}

static void test_weld_tolerance(void) {
  const double p[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 1e-9, 0, 0, 1, 1, 1e-9, 0, 1, 0};
  const uint32_t f[] = {0, 1, 2, 3, 4, 5};
  mco_mesh m = make_mesh(p, 6, f, 2);
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(rep.welded_vertices, 0);
  CHECK_EQ_U(rep.result.components, 2);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_clean_options opt = {1e-6, 0};
  CHECK(mco_clean(&m, &opt, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(rep.welded_vertices, 2);
  CHECK_EQ_U(rep.result.components, 1);
  CHECK_EQ_U(clean.vertex_count, 4);
  /* the representative keeps its own position */
  CHECK(clean.positions[0] == 0 && clean.positions[6 + 2] == 0);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_clean_options bad = {0.5, 0};
  CHECK(mco_clean(&m, &bad, &clean, NULL) == MCO_ERROR_INVALID_ARGUMENT);
  /* in place: a refusal leaves the mesh as it was; a success replaces it */
  uint32_t vertices = m.vertex_count, faces = m.face_count;
  double *positions = m.positions;
  CHECK(mco_clean_in_place(&m, &bad, NULL) == MCO_ERROR_INVALID_ARGUMENT);
  CHECK(m.vertex_count == vertices && m.face_count == faces && m.positions == positions);
  CHECK(mco_clean_in_place(&m, &opt, NULL) == MCO_OK);
  CHECK_EQ_U(m.vertex_count, 4);
  CHECK_EQ_U(m.face_count, faces);
  mco_mesh_free(&m);
  /* in place with nothing left: the mesh is released */
  const uint32_t g[] = {0, 0, 1};
  m = make_mesh(p, 3, g, 1);
  CHECK(mco_clean_in_place(&m, NULL, NULL) == MCO_ERROR_EMPTY);
  CHECK(m.positions == NULL && m.indices == NULL && m.face_count == 0);
}

int main(void) {
  RUN(test_weld_exact_and_signed_zero);
  RUN(test_weld_tolerance);
  FINISH();
}
