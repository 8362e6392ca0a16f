/*
 * Tests of statistics of a mesh as read (mesh/stats.c), with the definitions of the
 * meshes' manifest: counts, components, boundary, Euler characteristic, area.
 */
#include "check.h"
#include "fixtures.h"
#include "mesh/mesh.h"

#include <math.h>
#include <string.h>

static void test_tetrahedron_stats(void) {
  mco_mesh m = make_mesh(tet_p, 4, tet_f, 4);
  mco_mesh_stats s;
  CHECK(mco_mesh_stats_compute(&m, &s) == MCO_OK);
  CHECK_EQ_U(s.edges, 6);
  CHECK_EQ_U(s.boundary_edges, 0);
  CHECK_EQ_U(s.boundary_loops, 0);
  CHECK_EQ_I(s.euler_characteristic, 2);
  CHECK_EQ_U(s.components, 1);
  CHECK_EQ_U(s.edge_components, 1);
  CHECK_EQ_U(s.nonmanifold_edges, 0);
  CHECK_EQ_U(s.nonmanifold_vertices, 0);
  CHECK(fabs(s.area - (1.5 + sqrt(3) / 2)) < 1e-12);
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(rep.flipped_faces, 0);
  CHECK_EQ_U(rep.component_count, 1);
  CHECK_EQ_I(rep.components[0].genus, 0);
  CHECK_EQ_I(rep.components[0].euler_characteristic, 2);
  CHECK(memcmp(clean.indices, tet_f, sizeof tet_f) == 0);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
}

static void test_single_triangle(void) {
  const double p[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5};
  const uint32_t f[] = {0, 1, 2};
  mco_mesh m = make_mesh(p, 4, f, 1);
  mco_mesh_stats s;
  CHECK(mco_mesh_stats_compute(&m, &s) == MCO_OK);
  CHECK_EQ_U(s.vertices, 4);
  CHECK_EQ_U(s.referenced_vertices, 3);
  CHECK_EQ_U(s.boundary_edges, 3);
  CHECK_EQ_U(s.boundary_loops, 1);
  CHECK_EQ_I(s.euler_characteristic, 1);
  CHECK(s.bbox_max[0] == 1 && s.bbox_max[2] == 0); /* unreferenced vertex ignored */
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(rep.unreferenced_vertices, 1);
  CHECK_EQ_U(clean.vertex_count, 3);
  CHECK_EQ_U(rep.result.boundary_loops, 1);
  CHECK_EQ_I(rep.components[0].genus, 0);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
}

int main(void) {
  RUN(test_tetrahedron_stats);
  RUN(test_single_triangle);
  FINISH();
}
