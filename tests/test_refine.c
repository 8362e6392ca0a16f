/*
 * Tests of the conforming refinement (coarsen/refine.c) on real meshes
 * (DATA_DIR/meshes): every face under its limit afterwards (of area, and
 * with the edges' limit of length), the area the same, manifold, of the
 * same topology and orientation; on a fan of needles, the edges' limit met,
 * and the faces it may make bounded by its group's cap.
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
static double longest_edge2(const mco_mesh *m, uint32_t f) {
  const uint32_t *x = m->indices + 3 * (size_t)f;
  const double *a = m->positions + 3 * (size_t)x[0], *b = m->positions + 3 * (size_t)x[1],
               *c = m->positions + 3 * (size_t)x[2];
  return fmax(mco_distance2(a, b), fmax(mco_distance2(b, c), mco_distance2(c, a)));
}

/* edge_fraction: 0, or the edges' limit as a fraction of each component's
   cluster diameter (no cap on the faces it makes). */
static void check_refine(const char *name, uint32_t n, double s_factor, double edge_fraction) {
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
  double *edge2 = (double *)calloc(C, sizeof(double));
  uint32_t *edge_faces = (uint32_t *)calloc(C, sizeof(uint32_t));
  for (uint32_t c = 0; c < C; ++c) {
    double d = edge_fraction * mco_cluster_diameter(area[c], budget[c]);
    edge2[c] = budget[c] ? d * d : 1e300;
    edge_faces[c] = MCO_MAX_ELEMENTS / 8;
  }
  mco_refine_limits limits = {limit, edge_fraction > 0 ? edge2 : NULL, edge_faces, C};
  CHECK(mco_refine(&m, &group, NULL, &limits, &rounds) == MCO_OK);
  CHECK(m.face_count > faces_before);
  double total = 0;
  uint32_t over = 0;
  for (uint32_t f = 0; f < m.face_count; ++f) {
    const uint32_t *x = m.indices + 3 * f;
    double a =
        mco_triangle_area(m.positions + 3 * x[0], m.positions + 3 * x[1], m.positions + 3 * x[2]);
    total += a;
    over += a > limit[group[f]];
    if (edge_fraction > 0) over += longest_edge2(&m, f) > edge2[group[f]];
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
  printf("  refine %s n=%u s=%g edges %g D: %u -> %u faces in %u rounds\n", name, n, s_factor,
         edge_fraction, faces_before, m.face_count, rounds);
  mco_clean_report_free(&rep2);
  mco_mesh_free(&again);
  free(limit);
  free(edge2);
  free(edge_faces);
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
  check_refine("hinge_cad", 500, 10, 0);
  check_refine("fandisk", 2000, 10, 0);
  check_refine("rotor", 200, 10, 0);
  check_refine("eight", 200, 10, 0);
  check_refine("suzanne_lowpoly", 300, 10, 0);
  check_refine("hinge_cad", 500, 8, MCO_REFINE_EDGE_FRACTION);
  check_refine("rotor", 200, 8, MCO_REFINE_EDGE_FRACTION);
  check_refine("fandisk", 300, 8, 0.25);
}

/* A disk of radius 1 as a fan of k needles around its centre (the CAD
   tessellation of a flat face), one group. */
static mco_mesh needle_fan(uint32_t k) {
  mco_mesh m;
  CHECK(mco_mesh_alloc(&m, k + 1, k) == MCO_OK);
  memset(m.positions, 0, 3 * sizeof(double));
  for (uint32_t i = 0; i < k; ++i) {
    double u = 2 * MCO_PI * i / k;
    m.positions[3 * (i + 1)] = cos(u), m.positions[3 * (i + 1) + 1] = sin(u);
    m.positions[3 * (i + 1) + 2] = 0;
    uint32_t *t = m.indices + 3 * i;
    t[0] = 0, t[1] = i + 1, t[2] = (i + 1) % k + 1;
  }
  return m;
}

/* The fan of 200 needles (each of area 0.016, under the area limit): with
   the edges' limit 0.1 and no cap, every edge at most 0.1 after, the area
   the same, manifold; with a cap of 400 faces, the rounds stop once the
   group has that many: at most 4 times the cap (a round at most
   quadruples the faces), fewer faces than without. */
static void test_needle_fan(void) {
  const double area_limit[1] = {1.0}, edge2[1] = {0.01};
  uint32_t faces[2] = {0, 0};
  const uint32_t caps[2] = {MCO_MAX_ELEMENTS / 8, 400};
  for (int capped = 0; capped < 2; ++capped) {
    mco_mesh m = needle_fan(200);
    uint32_t *group = (uint32_t *)checked_calloc(m.face_count, sizeof(uint32_t));
    double before = 0, after = 0;
    for (uint32_t f = 0; f < m.face_count; ++f) before += face_area(&m, f);
    mco_refine_limits limits = {area_limit, edge2, &caps[capped], 1};
    uint32_t rounds = 0;
    CHECK(mco_refine(&m, &group, NULL, &limits, &rounds) == MCO_OK);
    uint32_t over = 0;
    for (uint32_t f = 0; f < m.face_count; ++f) {
      after += face_area(&m, f);
      over += longest_edge2(&m, f) > edge2[0];
      CHECK_EQ_U(group[f], 0);
    }
    CHECK(fabs(after - before) <= 1e-12 * before);
    uint32_t edges = 0;
    CHECK(edges_manifold(&m, &edges));
    faces[capped] = m.face_count;
    if (!capped) CHECK_EQ_U(over, 0);
    if (capped) CHECK(m.face_count >= caps[1] && m.face_count <= 4 * caps[1]);
    printf("  needle fan, cap %u: 200 -> %u faces in %u rounds, %u over the edges' limit\n",
           caps[capped], m.face_count, rounds, over);
    free(group);
    mco_mesh_free(&m);
  }
  CHECK(faces[1] < faces[0]);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    printf("usage: test_refine DATA_DIR\n0 passed, 1 failed\n");
    return 1;
  }
  data_dir = argv[1];
  RUN(test_refine);
  RUN(test_needle_fan);
  FINISH();
}
