/*
 * Tests of the built-in test surface (mesh/demo.c): a closed, oriented genus-2
 * manifold, the same bytes for a seed.
 */
#include "check.h"
#include "fixtures.h"

#include <string.h>

static void test_demo_mesh_is_a_closed_genus_two_manifold(void) {
  mco_demo_options opt = {48, 7};
  mco_mesh m;
  CHECK(mco_demo_mesh(&opt, &m) == MCO_OK);
  mco_mesh_stats s;
  CHECK(mco_mesh_stats_compute(&m, &s) == MCO_OK);
  CHECK_EQ_U(s.components, 1);
  CHECK_EQ_U(s.boundary_edges, 0);
  CHECK_EQ_U(s.nonmanifold_edges, 0);
  CHECK_EQ_U(s.nonmanifold_vertices, 0);
  CHECK_EQ_U(s.duplicate_faces, 0);
  CHECK_EQ_U(s.degenerate_faces, 0);
  CHECK_EQ_I(s.euler_characteristic, -2);
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(rep.flipped_faces, 0);
  CHECK_EQ_U(rep.component_count, 1);
  if (rep.component_count) CHECK_EQ_I(rep.components[0].genus, 2);
  /* same seed, same mesh; another seed, another one */
  mco_mesh again, other;
  CHECK(mco_demo_mesh(&opt, &again) == MCO_OK);
  CHECK(again.face_count == m.face_count &&
        memcmp(again.positions, m.positions, 24 * (size_t)m.vertex_count) == 0);
  opt.seed = 8;
  CHECK(mco_demo_mesh(&opt, &other) == MCO_OK);
  CHECK(other.vertex_count != m.vertex_count ||
        memcmp(other.positions, m.positions, 24 * (size_t)m.vertex_count) != 0);
  mco_mesh_free(&again);
  mco_mesh_free(&other);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
}

int main(void) {
  RUN(test_demo_mesh_is_a_closed_genus_two_manifold);
  FINISH();
}
