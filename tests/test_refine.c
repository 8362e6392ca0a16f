/*
 * Tests of the conforming refinement (coarsen/refine.c) on real meshes
 * (DATA_DIR/meshes): every face under its limit afterwards, the area the
 * same, manifold, of the same topology and orientation.
 */
#include "check.h"
#include "fixtures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *data_dir;

/* Reads and cleans a mesh, keeping its topology. */
static void load_clean(const char *path, mco_mesh *raw, mco_mesh *m, mco_clean_report *rep,
                       mco_topology *t) {
  mco_error e;
  CHECK(mco_read(path, raw, &e) == MCO_OK);
  CHECK(mco_clean_topology(raw, NULL, m, rep, t, NULL) == MCO_OK);
}

/* refinement: conforming, exact, same topology and orientation, every face under its limit */
static void check_refine(const char *name, uint32_t n, double s_factor) {
  char path[1024];
  snprintf(path, sizeof path, "%s/meshes/%s.ply", data_dir, name);
  mco_mesh raw, m;
  mco_clean_report rep;
  mco_topology t;
  load_clean(path, &raw, &m, &rep, &t);
  uint32_t C = t.component_count;
  double *limit = (double *)calloc(C, sizeof(double)), *area = (double *)calloc(C, sizeof(double));
  uint8_t *closed = (uint8_t *)calloc(C, 1);
  uint32_t *budget = (uint32_t *)calloc(C, sizeof(uint32_t));
  for (uint32_t c = 0; c < C; ++c)
    area[c] = rep.components[c].area, closed[c] = rep.components[c].boundary_loops == 0;
  CHECK(mco_cluster_budget(area, closed, C, n, budget) == MCO_OK);
  for (uint32_t c = 0; c < C; ++c) limit[c] = budget[c] ? area[c] / (s_factor * budget[c]) : 1e300;
  uint32_t *group = (uint32_t *)malloc(sizeof(uint32_t) * m.face_count);
  memcpy(group, t.face_component, sizeof(uint32_t) * m.face_count);
  uint32_t rounds = 0, faces_before = m.face_count;
  CHECK(mco_refine(&m, &group, NULL, limit, &rounds) == MCO_OK);
  CHECK(m.face_count > faces_before);
  double total = 0;
  uint32_t over = 0;
  for (uint32_t f = 0; f < m.face_count; ++f) {
    const uint32_t *x = m.indices + 3 * f;
    double a =
        mco_triangle_area(m.positions + 3 * x[0], m.positions + 3 * x[1], m.positions + 3 * x[2]);
    total += a;
    over += a > limit[group[f]];
  }
  CHECK_EQ_U(over, 0);
  CHECK(fabs(total - rep.result.area) <= 1e-9 * rep.result.area);
  mco_mesh_stats s;
  CHECK(mco_mesh_stats_compute(&m, &s) == MCO_OK);
  CHECK_EQ_U(s.nonmanifold_edges, 0);
  CHECK_EQ_U(s.nonmanifold_vertices, 0);
  CHECK_EQ_U(s.duplicate_positions, rep.result.duplicate_positions);
  CHECK_EQ_I(s.euler_characteristic, rep.result.euler_characteristic);
  CHECK_EQ_U(s.boundary_loops, rep.result.boundary_loops);
  CHECK_EQ_U(s.components, rep.result.components);
  mco_mesh again;
  mco_clean_report rep2;
  CHECK(mco_clean(&m, NULL, &again, &rep2) == MCO_OK);
  CHECK_EQ_U(rep2.flipped_faces, 0);
  CHECK_EQ_U(rep2.degenerate_faces + rep2.duplicate_faces, 0);
  printf("  refine %s n=%u s=%g: %u -> %u faces in %u rounds\n", name, n, s_factor, faces_before,
         m.face_count, rounds);
  mco_clean_report_free(&rep2);
  mco_mesh_free(&again);
  free(limit);
  free(area);
  free(closed);
  free(budget);
  free(group);
  mco_topology_free(&t);
  mco_clean_report_free(&rep);
  mco_mesh_free(&m);
  mco_mesh_free(&raw);
}

static void test_refine(void) {
  check_refine("hinge_cad", 500, 10);
  check_refine("fandisk", 2000, 10);
  check_refine("rotor", 200, 10);
  check_refine("eight", 200, 10);
  check_refine("suzanne_lowpoly", 300, 10);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    printf("usage: test_refine DATA_DIR\n0 passed, 1 failed\n");
    return 1;
  }
  data_dir = argv[1];
  RUN(test_refine);
  FINISH();
}
