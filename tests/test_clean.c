/*
 * Tests of the clean-up into a manifold, oriented mesh (mesh/clean.c): bow-tie
 * vertices split, non-manifold edges cut, degenerate and duplicate faces
 * dropped, zero-area faces kept, orientation by majority, Möbius strips and
 * Klein bottles cut.
 */
#include "check.h"
#include "fixtures.h"
#include "mesh/mesh.h"

#include <math.h>
#include <string.h>

static void test_bowtie_vertex_is_split(void) {
  const double p[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0};
  const uint32_t f[] = {0, 1, 2, 0, 3, 4};
  mco_mesh m = make_mesh(p, 5, f, 2);
  mco_mesh_stats s;
  CHECK(mco_mesh_stats_compute(&m, &s) == MCO_OK);
  CHECK_EQ_U(s.nonmanifold_vertices, 1);
  CHECK_EQ_U(s.components, 1);
  CHECK_EQ_U(s.edge_components, 2);
  CHECK_EQ_U(s.boundary_loops, 1); /* the boundary edges form one connected graph */
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(rep.nonmanifold_vertices, 1);
  CHECK_EQ_U(rep.vertex_copies, 1);
  CHECK_EQ_U(clean.vertex_count, 6);
  CHECK_EQ_U(rep.result.components, 2);
  CHECK_EQ_U(rep.result.boundary_loops, 2);
  CHECK_EQ_U(rep.result.duplicate_positions, 1);
  mco_mesh_stats again;
  CHECK(mco_mesh_stats_compute(&clean, &again) == MCO_OK);
  CHECK_EQ_U(again.nonmanifold_vertices, 0);
  CHECK_EQ_U(again.components, 2);
  CHECK_EQ_U(again.duplicate_positions, 1);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
}

static void test_nonmanifold_edge_is_cut(void) {
  /* three triangles on edge 0-1 (a book), plus a fourth fin */
  const double p[] = {0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1, 0.5, 0, -1};
  const uint32_t f[] = {0, 1, 2, 1, 0, 3, 0, 1, 4, 1, 0, 5};
  mco_mesh m = make_mesh(p, 6, f, 4);
  mco_mesh_stats s;
  CHECK(mco_mesh_stats_compute(&m, &s) == MCO_OK);
  CHECK_EQ_U(s.nonmanifold_edges, 1);
  CHECK_EQ_U(s.edges, 9);
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(rep.nonmanifold_edges, 1);
  CHECK_EQ_U(clean.face_count, 4);
  mco_mesh_stats again;
  CHECK(mco_mesh_stats_compute(&clean, &again) == MCO_OK);
  CHECK_EQ_U(again.nonmanifold_edges, 0);
  CHECK_EQ_U(again.nonmanifold_vertices, 0);
  CHECK_EQ_U(again.edge_components, rep.result.components);
  CHECK_EQ_U(again.edges, rep.result.edges);
  CHECK_EQ_U(again.boundary_edges, rep.result.boundary_edges);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
}

static void test_degenerate_and_duplicate_faces(void) {
  const double p[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint32_t f[] = {0, 1, 2, 2, 1, 0, 0, 1, 2, 0, 0, 1, 1, 0, 0, 2, 2, 2};
  mco_mesh m = make_mesh(p, 3, f, 6);
  mco_mesh_stats s;
  CHECK(mco_mesh_stats_compute(&m, &s) == MCO_OK);
  CHECK_EQ_U(s.degenerate_faces, 3);
  CHECK_EQ_U(s.duplicate_faces, 3); /* two repeats of 012, one of 001 */
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(rep.degenerate_faces, 3);
  CHECK_EQ_U(rep.duplicate_faces, 2);
  CHECK_EQ_U(clean.face_count, 1);
  CHECK(clean.indices[0] == 0 && clean.indices[1] == 1 &&
        clean.indices[2] == 2); /* the first kept */
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
  /* only degenerate faces: nothing left */
  const uint32_t g[] = {0, 0, 1};
  m = make_mesh(p, 3, g, 1);
  CHECK(mco_clean(&m, NULL, &clean, NULL) == MCO_ERROR_EMPTY);
  mco_mesh_free(&m);
}

static void test_zero_area_faces_are_kept(void) {
  const double p[] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 1, 1, 0};
  const uint32_t f[] = {0, 1, 3, 1, 2, 3, 0, 2, 1};
  mco_mesh m = make_mesh(p, 4, f, 3);
  mco_mesh_stats s;
  CHECK(mco_mesh_stats_compute(&m, &s) == MCO_OK);
  CHECK_EQ_U(s.zero_area_faces, 1);
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(clean.face_count, 3);
  CHECK_EQ_U(rep.zero_area_faces, 1);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
}

static void test_orientation_follows_majority(void) {
  /* a fan of four triangles around vertex 0; the first is reversed */
  const double p[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0};
  const uint32_t f[] = {0, 2, 1, 0, 2, 3, 0, 3, 4, 0, 4, 1};
  mco_mesh m = make_mesh(p, 5, f, 4);
  CHECK(count_same_direction_edges(&m) > 0);
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(rep.flipped_faces, 1);
  CHECK_EQ_U(rep.orientation_cuts, 0);
  CHECK_EQ_I(count_same_direction_edges(&clean), 0);
  CHECK(clean.indices[0] == 0 && clean.indices[1] == 1 &&
        clean.indices[2] == 2); /* face 0 turned */
  CHECK(memcmp(clean.indices + 3, f + 3, 9 * sizeof(uint32_t)) == 0);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
}

static void test_mobius_strip_is_cut(void) {
  /* a strip of n quads whose ends are glued with a half twist */
  enum { N = 12 };
  double p[2 * N * 3];
  uint32_t f[2 * N * 3];
  for (int i = 0; i < N; ++i) {
    double t = 2 * MCO_PI * i / N, c = cos(t / 2), s = sin(t / 2);
    for (int side = 0; side < 2; ++side) {
      double w = side ? 0.3 : -0.3;
      double *q = p + 3 * (2 * i + side);
      q[0] = (1 + w * c) * cos(t), q[1] = (1 + w * c) * sin(t), q[2] = w * s;
    }
  }
  for (int i = 0; i < N; ++i) {
    uint32_t a = 2 * i, b = 2 * i + 1, c, d;
    if (i + 1 < N)
      c = 2 * (i + 1), d = 2 * (i + 1) + 1;
    else
      c = 1, d = 0; /* the twist swaps the sides */
    uint32_t *q = f + 6 * i;
    q[0] = a, q[1] = c, q[2] = b, q[3] = b, q[4] = c, q[5] = d;
  }
  mco_mesh m = make_mesh(p, 2 * N, f, 2 * N);
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(rep.orientation_cuts, 1);
  /* the cut edge joins two boundary vertices: splitting them opens the
     strip into a disk, consistently oriented */
  CHECK_EQ_U(rep.vertex_copies, 2);
  CHECK_EQ_U(rep.result.nonmanifold_edges, 0);
  CHECK_EQ_U(rep.result.components, 1);
  CHECK_EQ_I(rep.result.euler_characteristic, 1);
  CHECK_EQ_U(rep.result.boundary_loops, 1);
  mco_mesh_stats again;
  CHECK(mco_mesh_stats_compute(&clean, &again) == MCO_OK);
  CHECK_EQ_U(again.edges, rep.result.edges);
  CHECK_EQ_U(again.boundary_edges, rep.result.boundary_edges);
  CHECK_EQ_I(again.euler_characteristic, 1);
  CHECK_EQ_I(count_same_direction_edges(&clean), 0);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
}

static void test_klein_bottle_keeps_its_cuts(void) {
  /* a torus grid glued with a reflection: closed, not orientable */
  enum { N = 16, K = 8 };
  mco_mesh m;
  make_torus_tube(2, 1, N, K, &m);
  for (int j = 0; j < K; ++j) {
    uint32_t *t = m.indices + 6 * ((N - 1) * K + j);
    uint32_t b = (uint32_t)((K - j) % K), c = (uint32_t)((K - j - 1 + K) % K);
    t[1] = b, t[2] = c, t[4] = c;
  }
  mco_mesh_stats raw;
  CHECK(mco_mesh_stats_compute(&m, &raw) == MCO_OK);
  CHECK_EQ_U(raw.boundary_edges, 0);
  CHECK_EQ_U(raw.nonmanifold_edges, 0);
  CHECK_EQ_I(raw.euler_characteristic, 0);
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK(rep.orientation_cuts >= 1);
  mco_mesh_stats again;
  CHECK(mco_mesh_stats_compute(&clean, &again) == MCO_OK);
  CHECK_EQ_U(again.edges, rep.result.edges);
  CHECK_EQ_U(again.boundary_edges, rep.result.boundary_edges);
  CHECK_EQ_I(again.euler_characteristic, rep.result.euler_characteristic);
  CHECK_EQ_U(again.nonmanifold_vertices, 0);
  CHECK_EQ_U(again.nonmanifold_edges, 0);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
}

int main(void) {
  RUN(test_bowtie_vertex_is_split);
  RUN(test_nonmanifold_edge_is_cut);
  RUN(test_degenerate_and_duplicate_faces);
  RUN(test_zero_area_faces_are_kept);
  RUN(test_orientation_follows_majority);
  RUN(test_mobius_strip_is_cut);
  RUN(test_klein_bottle_keeps_its_cuts);
  FINISH();
}
