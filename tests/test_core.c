/*
 * Unit tests on tiny meshes built inline: statistics with the manifest's
 * definitions, clean-up (welding, degenerate and duplicate faces,
 * non-manifold edges and vertices, orientation, Möbius cuts), topology (fan
 * order, components, genus), number parsing and formatting, every reader on
 * small files (including gzip), the writers and their atomic replacement,
 * face properties read back, distances to a surface, per-triangle quality,
 * pictures in memory and the report page.
 */
#define _GNU_SOURCE
#include "check.h"
#include "report/report.h"

#include <math.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

static mco_mesh make_mesh(const double *positions, uint32_t vertex_count, const uint32_t *indices,
                          uint32_t face_count) {
  mco_mesh m;
  if (mco_mesh_alloc(&m, vertex_count, face_count) != MCO_OK) abort();
  memcpy(m.positions, positions, sizeof(double) * 3 * vertex_count);
  memcpy(m.indices, indices, sizeof(uint32_t) * 3 * face_count);
  return m;
}

static const double tet_p[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
static const uint32_t tet_f[] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};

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

/* every edge shared by two faces must run opposite ways */
static int count_same_direction_edges(const mco_mesh *m) {
  int same = 0;
  for (uint32_t f = 0; f < m->face_count; ++f)
    for (uint32_t g = f + 1; g < m->face_count; ++g)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (m->indices[3 * f + i] == m->indices[3 * g + j] &&
              m->indices[3 * f + (i + 1) % 3] == m->indices[3 * g + (j + 1) % 3])
            ++same;
  return same;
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
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < N; ++i) {
    double t = 2 * pi * i / N, c = cos(t / 2), s = sin(t / 2);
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

static mco_mesh make_torus(int n, int k) {
  mco_mesh m;
  if (mco_mesh_alloc(&m, (uint32_t)(n * k), (uint32_t)(2 * n * k)) != MCO_OK) abort();
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      double u = 2 * pi * i / n, v = 2 * pi * j / k;
      double *q = m.positions + 3 * (i * k + j);
      q[0] = (2 + cos(v)) * cos(u), q[1] = (2 + cos(v)) * sin(u), q[2] = sin(v);
      uint32_t a = (uint32_t)(i * k + j), b = (uint32_t)(((i + 1) % n) * k + j);
      uint32_t c = (uint32_t)(((i + 1) % n) * k + (j + 1) % k), d = (uint32_t)(i * k + (j + 1) % k);
      uint32_t *t = m.indices + 6 * (i * k + j);
      t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
    }
  return m;
}

static void test_torus_genus(void) {
  mco_mesh m = make_torus(24, 12);
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(rep.component_count, 1);
  CHECK_EQ_I(rep.components[0].euler_characteristic, 0);
  CHECK_EQ_I(rep.components[0].genus, 1);
  CHECK_EQ_U(rep.components[0].boundary_loops, 0);
  mco_component *list = NULL;
  uint32_t count = 0;
  CHECK(mco_mesh_components(&clean, &list, &count) == MCO_OK);
  CHECK_EQ_U(count, 1);
  if (count == 1) CHECK(memcmp(list, rep.components, sizeof *list) == 0);
  mco_free(list);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
}

static void test_klein_bottle_keeps_its_cuts(void) {
  /* a torus grid glued with a reflection: closed, not orientable */
  enum { N = 16, K = 8 };
  mco_mesh m = make_torus(N, K);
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

static void test_fans_are_ordered(void) {
  /* a hexagon fan around vertex 0 (closed) and a half fan (open) */
  double p[3 * 8];
  const double pi = 3.14159265358979323846;
  p[0] = p[1] = p[2] = 0;
  for (int i = 0; i < 6; ++i)
    p[3 * (i + 1)] = cos(pi * i / 3), p[3 * (i + 1) + 1] = sin(pi * i / 3), p[3 * (i + 1) + 2] = 0;
  uint32_t f[18];
  const int order[6] = {3, 0, 5, 1, 4, 2}; /* faces stored out of order */
  for (int i = 0; i < 6; ++i) {
    int s = order[i];
    f[3 * i] = 0, f[3 * i + 1] = (uint32_t)(1 + s), f[3 * i + 2] = (uint32_t)(1 + (s + 1) % 6);
  }
  mco_mesh m = make_mesh(p, 7, f, 6);
  mco_topology t;
  CHECK(mco_topology_build(&m, &t) == MCO_OK);
  CHECK_EQ_U(t.fan_offsets[1] - t.fan_offsets[0], 6);
  CHECK(!(t.vertex_flags[0] & MCO_VERTEX_BOUNDARY));
  for (uint32_t i = 0; i < 6; ++i) {
    /* consecutive faces: the second starts where the first ends (counter-clockwise) */
    uint32_t a = t.fan_faces[t.fan_offsets[0] + i], b = t.fan_faces[t.fan_offsets[0] + (i + 1) % 6];
    CHECK(m.indices[3 * a + 2] == m.indices[3 * b + 1]);
  }
  mco_topology_free(&t);
  mco_mesh_free(&m);
  /* keep the four sectors 0..3 (stored as faces 0, 1, 3 and 5): vertex 0
     becomes a boundary vertex with one open fan, starting at sector 0 */
  uint32_t g[12];
  const int kept[4] = {0, 1, 3, 5};
  for (int i = 0; i < 4; ++i) memcpy(g + 3 * i, f + 3 * kept[i], 3 * sizeof(uint32_t));
  m = make_mesh(p, 7, g, 4);
  CHECK(mco_topology_build(&m, &t) == MCO_OK);
  CHECK(t.vertex_flags[0] & MCO_VERTEX_BOUNDARY);
  CHECK(!(t.vertex_flags[0] & MCO_VERTEX_MULTI_FAN));
  uint32_t first = t.fan_faces[t.fan_offsets[0]];
  CHECK_EQ_U(m.indices[3 * first + 1], 1); /* sector 0 */
  /* the first face's edge leaving vertex 0 is a boundary */
  CHECK(t.opposite[3 * first] == MCO_NONE);
  mco_topology_free(&t);
  mco_mesh_free(&m);
  /* the sectors 3, 0, 5, 1 (the first four faces stored): two fans at vertex 0 */
  memcpy(g, f, sizeof g);
  m = make_mesh(p, 7, g, 4);
  CHECK(mco_topology_build(&m, &t) == MCO_OK);
  CHECK(t.vertex_flags[0] & MCO_VERTEX_MULTI_FAN);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

static uint64_t rng_state = 0x1234567;
static uint64_t rng(void) {
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return rng_state;
}

static void test_number_parsing_is_exact(void) {
  char buf[64];
  int bad = 0;
  for (int i = 0; i < 200000 && bad < 5; ++i) {
    uint64_t bits = rng();
    double d;
    memcpy(&d, &bits, 8);
    if (!isfinite(d)) continue;
    if (i % 3 == 0) d = (double)(int64_t)(rng() % 2000001 - 1000000) / 1000.0; /* short decimals */
    const char *formats[] = {"%.17g", "%.9g", "%.6f", "%g"};
    snprintf(buf, sizeof buf, formats[i % 4], d);
    double ours = 0, fl = 0;
    const char *end = mco_parse_real(buf, buf + strlen(buf), 0, &ours);
    const char *end2 = mco_parse_real(buf, buf + strlen(buf), 1, &fl);
    double want = strtod(buf, NULL);
    float wantf = strtof(buf, NULL);
    if (!end || !end2 || memcmp(&ours, &want, 8) != 0 || (float)fl != wantf ||
        fl != (double)wantf) {
      fprintf(stderr, "parse mismatch on '%s': %.17g vs %.17g\n", buf, ours, want);
      ++bad;
    }
  }
  CHECK_EQ_I(bad, 0);
  double v = 0;
  CHECK(mco_parse_real("1e", (const char *)"1e" + 2, 0, &v) == NULL);
  CHECK(mco_parse_real("1.5x", (const char *)"1.5x" + 4, 0, &v) == NULL);
  CHECK(mco_parse_real("-nan", (const char *)"-nan" + 4, 0, &v) != NULL && isnan(v));
  CHECK(mco_parse_real("inf", (const char *)"inf" + 3, 0, &v) != NULL && isinf(v));
  CHECK(mco_parse_real("-0", (const char *)"-0" + 2, 0, &v) != NULL && v == 0 && signbit(v));
}

static void test_number_formatting_round_trips(void) {
  char buf[64];
  int bad = 0;
  for (int i = 0; i < 100000 && bad < 5; ++i) {
    uint64_t bits = rng();
    double d;
    memcpy(&d, &bits, 8);
    if (!isfinite(d)) continue;
    float f = (float)((double)(int64_t)(rng() % 4000001 - 2000000) * 1e-4 *
                      pow(10, (int)(rng() % 9) - 4));
    int n = mco_format_real(buf, d, 0);
    double back = 0;
    if (!mco_parse_real(buf, buf + n, 0, &back) || memcmp(&back, &d, 8) != 0) ++bad;
    n = mco_format_real(buf, (double)f, 1);
    if (!mco_parse_real(buf, buf + n, 1, &back) || (float)back != f || n > 15) ++bad;
  }
  CHECK_EQ_I(bad, 0);
  mco_format_real(buf, 0.1, 0);
  CHECK(strcmp(buf, "0.1") == 0);
  mco_format_real(buf, (double)0.1f, 1);
  CHECK(strcmp(buf, "0.1") == 0);
  mco_format_real(buf, -0.0, 0);
  CHECK(strcmp(buf, "-0") == 0);
}

/* ---- readers on small inline files ---- */

static mco_result read_text(const char *text, mco_format format, mco_mesh *m, mco_error *e) {
  return mco_read_memory(text, strlen(text), format, 0, "test", m, e);
}

static void test_ply_ascii_with_extras(void) {
  const char *text =
      "ply\r\nformat ascii 1.0\r\ncomment hi\r\nelement vertex 4\r\nproperty float x\r\n"
      "property uchar red\r\nproperty float y\r\nproperty double z\r\nproperty list uchar int "
      "junk\r\n"
      "element face 1\r\nproperty uchar flags\r\nproperty list uchar uint vertex_index\r\n"
      "element camera 1\r\nproperty float f\r\nend_header\r\n"
      "0 255 0 0 2 7 7\r\n1 0 0 0 0\r\n1 0 1 0.5 0\r\n0 0 1 0.25 1 9\r\n3 4 0 1 2 3\r\n1.5\r\n";
  mco_mesh m;
  mco_error e;
  CHECK(read_text(text, MCO_FORMAT_PLY, &m, &e) == MCO_OK);
  CHECK_EQ_U(m.vertex_count, 4);
  CHECK_EQ_U(m.face_count, 2); /* a quad, fan-triangulated */
  CHECK(m.positions[3 * 2 + 2] == 0.5 && m.positions[3 * 3 + 1] == 1);
  const uint32_t want[] = {0, 1, 2, 0, 2, 3};
  CHECK(memcmp(m.indices, want, sizeof want) == 0);
  mco_mesh_free(&m);
}

static size_t build_binary_ply(uint8_t *out, int big_endian, int strips) {
  size_t n = (size_t)sprintf(
      (char *)out,
      "ply\nformat %s 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement %s 1\nproperty list %s int vertex_indices\nend_header\n",
      big_endian ? "binary_big_endian" : "binary_little_endian", strips ? "tristrips" : "face",
      strips ? "int" : "uchar");
  const float p[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  for (int i = 0; i < 12; ++i) {
    uint8_t b[4];
    memcpy(b, &p[i], 4);
    for (int k = 0; k < 4; ++k) out[n++] = big_endian ? b[3 - k] : b[k];
  }
  const int32_t list_face[] = {4, 0, 1, 2, 3};
  const int32_t list_strip[] = {5, 0, 1, 3, -1, 2};
  const int32_t *list = strips ? list_strip : list_face;
  for (int i = 0; i < 5 + strips; ++i) {
    if (i == 0 && !strips) {
      out[n++] = 4;
      continue;
    }
    uint8_t b[4];
    memcpy(b, &list[i], 4);
    for (int k = 0; k < 4; ++k) out[n++] = big_endian ? b[3 - k] : b[k];
  }
  return n;
}

static void test_ply_binary_endianness_and_strips(void) {
  uint8_t le[512], be[512], st[512];
  size_t nle = build_binary_ply(le, 0, 0), nbe = build_binary_ply(be, 1, 0),
         nst = build_binary_ply(st, 0, 1);
  mco_mesh a, b, c;
  mco_error e;
  CHECK(mco_read_memory(le, nle, MCO_FORMAT_PLY, 0, "le", &a, &e) == MCO_OK);
  CHECK(mco_read_memory(be, nbe, MCO_FORMAT_PLY, 0, "be", &b, &e) == MCO_OK);
  CHECK_EQ_U(a.face_count, 2);
  CHECK(a.face_count == b.face_count && memcmp(a.indices, b.indices, 6 * 4) == 0);
  CHECK(a.vertex_count == b.vertex_count && memcmp(a.positions, b.positions, 12 * 8) == 0);
  CHECK(mco_read_memory(st, nst, MCO_FORMAT_PLY, 0, "strips", &c, &e) == MCO_OK);
  /* strip 0 1 3: one triangle; the -1 restarts; the single 2 makes none */
  CHECK_EQ_U(c.face_count, 1);
  if (c.face_count == 1) CHECK(c.indices[0] == 0 && c.indices[1] == 1 && c.indices[2] == 3);
  mco_mesh_free(&a);
  mco_mesh_free(&b);
  mco_mesh_free(&c);
  /* truncations of the little-endian file all fail cleanly with an offset */
  for (size_t cut = 0; cut < nle; ++cut) {
    mco_mesh m;
    mco_result r = mco_read_memory(le, cut, MCO_FORMAT_PLY, 0, "cut", &m, &e);
    CHECK(r == MCO_ERROR_PARSE);
    if (r == MCO_OK) mco_mesh_free(&m);
  }
}

static void test_ply_strip_orientation_alternates(void) {
  const char *text =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "element tristrips 1\nproperty list int int vertex_indices\nend_header\n"
      "0 0 0\n0 1 0\n1 0 0\n1 1 0\n2 0 0\n7 0 1 2 3 4 4 4\n";
  mco_mesh m;
  mco_error e;
  CHECK(read_text(text, MCO_FORMAT_PLY, &m, &e) == MCO_OK);
  CHECK_EQ_U(m.face_count, 3);
  const uint32_t want[] = {0, 1, 2, 2, 1, 3, 2, 3, 4};
  if (m.face_count == 3) CHECK(memcmp(m.indices, want, sizeof want) == 0);
  mco_mesh_free(&m);
}

static void test_obj_forms(void) {
  const char *text =
      "# comment\nmtllib x.mtl\nv 0 0 0\nv 1 0 0 1.0\nv 1 1 0 0.5 0.5 0.5\nv 0 1 0\nvt 0 0\nvn 0 0 "
      "1\n"
      "g group\nusemtl m\ns off\nf 1 2 3\nf 1/1 3/1 4/1\nf -4//1 -2//1 -1//1\nf 1/1/1 2/1/1 3/1/1 "
      "4/1/1\nl 1 2\n";
  mco_mesh m;
  mco_error e;
  CHECK(read_text(text, MCO_FORMAT_OBJ, &m, &e) == MCO_OK);
  CHECK_EQ_U(m.vertex_count, 4);
  CHECK_EQ_U(m.face_count, 5);
  const uint32_t want[] = {0, 1, 2, 0, 2, 3, 0, 2, 3, 0, 1, 2, 0, 2, 3};
  if (m.face_count == 5) CHECK(memcmp(m.indices, want, sizeof want) == 0);
  mco_mesh_free(&m);
  CHECK(read_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", MCO_FORMAT_OBJ, &m, &e) ==
        MCO_ERROR_PARSE);
  CHECK_EQ_I(e.line, 4);
  CHECK(read_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", MCO_FORMAT_OBJ, &m, &e) ==
        MCO_ERROR_PARSE);
  CHECK_EQ_I(e.line, 4);
  CHECK(read_text("v 0 0 nan\n", MCO_FORMAT_OBJ, &m, &e) == MCO_ERROR_PARSE);
  CHECK_EQ_I(e.line, 1);
  CHECK(read_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 -5 2\n", MCO_FORMAT_OBJ, &m, &e) ==
        MCO_ERROR_PARSE);
}

static void test_off_forms(void) {
  const char *text =
      "# made by hand\nOFF 4 2 0\n\n0 0 0\n# a comment\n1 0 0 255 0 0\n1 1 0\n0 1 0\n"
      "4 0 1 2 3 0.5 0.5 0.5\n3 0 2 3\n";
  mco_mesh m;
  mco_error e;
  CHECK(read_text(text, MCO_FORMAT_OFF, &m, &e) == MCO_OK);
  CHECK_EQ_U(m.vertex_count, 4);
  CHECK_EQ_U(m.face_count, 3);
  mco_mesh_free(&m);
  CHECK(read_text("COFF\n3 1\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n",
                  MCO_FORMAT_OFF, &m, &e) == MCO_OK);
  mco_mesh_free(&m);
  CHECK(read_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", MCO_FORMAT_OFF, &m, &e) ==
        MCO_ERROR_PARSE);
  CHECK_EQ_I(e.line, 6);
  CHECK(read_text("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", MCO_FORMAT_OFF, &m, &e) ==
        MCO_ERROR_PARSE);
  CHECK(read_text("OFF\n4000000000 1 0\n0 0 0\n", MCO_FORMAT_OFF, &m, &e) == MCO_ERROR_PARSE);
}

static void test_stl_ascii_and_binary(void) {
  const char *text =
      "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 "
      "0\n"
      "  endloop\n endfacet\nendsolid t\n";
  mco_mesh a, b;
  mco_error e;
  CHECK(read_text(text, MCO_FORMAT_STL, &a, &e) == MCO_OK);
  CHECK_EQ_U(a.face_count, 1);
  CHECK_EQ_U(a.vertex_count, 3);
  /* a binary file whose header starts with "solid" */
  uint8_t bin[84 + 50];
  memset(bin, 0, sizeof bin);
  memcpy(bin, "solid but binary", 16);
  uint32_t count = 1;
  memcpy(bin + 80, &count, 4);
  float tri[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  memcpy(bin + 84, tri, 48);
  CHECK(mco_read_memory(bin, sizeof bin, MCO_FORMAT_STL, 0, "bin", &b, &e) == MCO_OK);
  CHECK(b.face_count == 1 && memcmp(a.positions, b.positions, 9 * 8) == 0);
  mco_mesh_free(&a);
  mco_mesh_free(&b);
  /* count that disagrees with the size */
  count = 2;
  memcpy(bin + 80, &count, 4);
  CHECK(mco_read_memory(bin, sizeof bin, MCO_FORMAT_STL, 0, "bin", &b, &e) == MCO_ERROR_PARSE);
  CHECK_EQ_I(e.offset, 80);
}

static void test_gzip_input(void) {
  const char *text = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  uint8_t packed[512];
  z_stream z;
  memset(&z, 0, sizeof z);
  CHECK(deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) == Z_OK);
  z.next_in = (Bytef *)text;
  z.avail_in = (uInt)strlen(text);
  z.next_out = packed;
  z.avail_out = sizeof packed;
  CHECK(deflate(&z, Z_FINISH) == Z_STREAM_END);
  size_t n = sizeof packed - z.avail_out;
  deflateEnd(&z);
  mco_mesh m;
  mco_error e;
  CHECK(mco_read_memory(packed, n, MCO_FORMAT_OFF, 1, "x.off.gz", &m, &e) == MCO_OK);
  CHECK_EQ_U(m.face_count, 1);
  mco_mesh_free(&m);
  CHECK(mco_read_memory(packed, n - 5, MCO_FORMAT_OFF, 1, "x.off.gz", &m, &e) == MCO_ERROR_PARSE);
  CHECK(mco_read_memory(text, strlen(text), MCO_FORMAT_OFF, 1, "x.off.gz", &m, &e) ==
        MCO_ERROR_PARSE);
}

static void test_format_detection(void) {
  int gz = 0;
  CHECK(mco_format_from_path("a/b.STL", &gz) == MCO_FORMAT_STL && gz == 0);
  CHECK(mco_format_from_path("b.Ply.GZ", &gz) == MCO_FORMAT_PLY && gz == 1);
  CHECK(mco_format_from_path("b.obj", NULL) == MCO_FORMAT_OBJ);
  CHECK(mco_format_from_path("b.off.gz", NULL) == MCO_FORMAT_OFF);
  CHECK(mco_format_from_path("b.xyz", NULL) == MCO_FORMAT_UNKNOWN);
  CHECK(mco_format_from_path("ply", NULL) == MCO_FORMAT_UNKNOWN);
  mco_mesh m;
  mco_error e;
  CHECK(mco_read("/nonexistent/file.ply", &m, &e) == MCO_ERROR_OPEN);
  CHECK(strstr(e.file, "file.ply") != NULL);
  CHECK(mco_read("/tmp", &m, &e) == MCO_ERROR_UNKNOWN_FORMAT);
  char text[1200];
  mco_error_format(&e, text, sizeof text);
  CHECK(strstr(text, "/tmp") != NULL);
}

static void test_writers_round_trip_and_replace_atomically(void) {
  char dir[] = "/tmp/mco-test-XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  mco_mesh m = make_torus(10, 6);
  m.positions[0] = 0.1; /* a value that is not a float: double output */
  const char *names[] = {"t.ply", "t.obj", "t.off", "t.ply.gz", "t.OBJ.gz"};
  for (int i = 0; i < 5; ++i) {
    char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    mco_error e;
    CHECK(mco_write(path, &m, NULL, &e) == MCO_OK);
    mco_mesh back;
    CHECK(mco_read(path, &back, &e) == MCO_OK);
    CHECK(back.vertex_count == m.vertex_count && back.face_count == m.face_count);
    CHECK(memcmp(back.positions, m.positions, 3 * 8 * m.vertex_count) == 0);
    CHECK(memcmp(back.indices, m.indices, 3 * 4 * m.face_count) == 0);
    mco_mesh_free(&back);
  }
  /* ascii PLY */
  char path[256];
  snprintf(path, sizeof path, "%s/a.ply", dir);
  mco_write_options opt = {MCO_FORMAT_UNKNOWN, 1, 0, NULL};
  mco_error e;
  CHECK(mco_write(path, &m, &opt, &e) == MCO_OK);
  mco_mesh back;
  CHECK(mco_read(path, &back, &e) == MCO_OK);
  CHECK(back.vertex_count == m.vertex_count &&
        memcmp(back.positions, m.positions, 3 * 8 * m.vertex_count) == 0);
  mco_mesh_free(&back);
  /* a failed write leaves the existing file as it was and no temporary */
  struct stat before, after;
  CHECK(stat(path, &before) == 0);
  m.indices[0] = 9999;
  CHECK(mco_write(path, &m, &opt, &e) == MCO_ERROR_INVALID_ARGUMENT);
  CHECK(stat(path, &after) == 0 && after.st_size == before.st_size &&
        after.st_mtime == before.st_mtime);
  m.indices[0] = 0;
  CHECK(mco_write("/nonexistent-dir/x.ply", &m, NULL, &e) == MCO_ERROR_WRITE);
  CHECK(mco_write("x.unknown", &m, NULL, &e) == MCO_ERROR_UNKNOWN_FORMAT);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "ls -A %s | grep -c tmp- >/dev/null && exit 1; rm -rf %s", dir, dir);
  CHECK(system(cmd) == 0);
  mco_mesh_free(&m);
}

/* mco_radix_sort: records of two words sorted by either word, ascending and
   stable (equal keys keep their order), the same order as qsort's for
   distinct keys, keys of all 64 bits and trivial lengths. */
static void test_radix_sort(void) {
  enum { N = 2000 };
  static uint64_t rec[2 * N], keys[N], sorted[N];
  uint64_t x = 88172645463325252ull;
  for (int key = 0; key < 2; ++key) {
    for (size_t i = 0; i < N; ++i) {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;
      /* few distinct keys (stability shows), spread over the high bytes */
      rec[2 * i + (size_t)key] = (x % 37) << 40 | (x % 5);
      rec[2 * i + 1 - (size_t)key] = i; /* the original place */
    }
    CHECK(mco_radix_sort(rec, N, 2, (size_t)key));
    for (size_t i = 1; i < N; ++i) {
      uint64_t a = rec[2 * (i - 1) + (size_t)key], b = rec[2 * i + (size_t)key];
      CHECK(a <= b);
      if (a == b) CHECK(rec[2 * (i - 1) + 1 - (size_t)key] < rec[2 * i + 1 - (size_t)key]);
    }
  }
  for (size_t i = 0; i < N; ++i) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    keys[i] = sorted[i] = x;
  }
  qsort(sorted, N, sizeof(uint64_t), mco_compare_u64);
  CHECK(mco_radix_sort(keys, N, 1, 0));
  CHECK(memcmp(keys, sorted, sizeof keys) == 0);
  uint64_t one = 7;
  CHECK(mco_radix_sort(&one, 1, 1, 0) && one == 7);
  CHECK(mco_radix_sort(NULL, 0, 1, 0));
}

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

/* The JSON reports: versioned, paths null when not given, the figures of
   the structs they describe, and valid JSON brackets. */
static int brackets_balance(const char *text) {
  int depth = 0, in_string = 0;
  for (const char *c = text; *c; ++c) {
    if (in_string) {
      if (*c == '\\' && c[1])
        ++c;
      else if (*c == '"')
        in_string = 0;
      continue;
    }
    if (*c == '"')
      in_string = 1;
    else if (*c == '{' || *c == '[')
      ++depth;
    else if (*c == '}' || *c == ']') {
      if (--depth < 0) return 0;
      if (depth == 0 && c[1]) return 0; /* one object, nothing after it */
    }
  }
  return depth == 0 && !in_string;
}

static void test_json_reports(void) {
  mco_mesh demo;
  mco_demo_options d = {24, 1};
  CHECK(mco_demo_mesh(&d, &demo) == MCO_OK);
  mco_mesh_stats as_read;
  mco_mesh cleaned;
  mco_clean_report clean;
  mco_result r = mco_mesh_stats_compute(&demo, &as_read);
  if (r == MCO_OK) r = mco_clean(&demo, NULL, &cleaned, &clean);
  char *info = r == MCO_OK ? mco_info_json(NULL, &as_read, &clean, NULL, NULL) : NULL;
  if (r == MCO_OK) {
    mco_clean_report_free(&clean);
    mco_mesh_free(&cleaned);
  }
  CHECK(r == MCO_OK && info);
  if (info) {
    CHECK(brackets_balance(info));
    CHECK(strncmp(info, "{\"json_version\":1,\"file\":null,", 30) == 0);
    CHECK(strstr(info, "\"genus\":2") != NULL);
    char faces[64];
    snprintf(faces, sizeof faces, "\"faces\":%u,", demo.face_count);
    CHECK(strstr(info, faces) != NULL);
  }
  mco_free(info);
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = 40;
  mco_mesh coarse;
  mco_coarsen_report report;
  CHECK(mco_coarsen(&demo, &o, &coarse, &report) == MCO_OK);
  mco_coarsen_json_extras extras = {"in \"x\".ply", NULL, NULL, NULL, 0.5, 0.25, 0};
  char *text = mco_coarsen_json(&report, &o, &coarse, &extras);
  CHECK(text != NULL);
  if (text) {
    CHECK(brackets_balance(text));
    CHECK(strstr(text, "\"file\":\"in \\\"x\\\".ply\",\"output_file\":null") != NULL);
    CHECK(strstr(text, "\"n\":40,") != NULL);
    CHECK(strstr(text, "\"options\":{\"n\":\"40\"") != NULL);
    CHECK(strstr(text, "\"read\":0.5,") != NULL);
  }
  mco_free(text);
  mco_compare_result c;
  CHECK(mco_compare(&demo, &coarse, 1000, 1, &c) == MCO_OK);
  text = mco_compare_json(&c, &demo, &coarse, NULL, "b.ply", 1);
  CHECK(text && brackets_balance(text));
  CHECK(text && strstr(text, "\"reference_file\":null,\"mesh_file\":\"b.ply\"") != NULL);
  CHECK(text && strstr(text, "\"referenced_vertices\":40,") != NULL);
  mco_free(text);
  mco_mesh_free(&coarse);
  mco_coarsen_report_free(&report);
  mco_mesh_free(&demo);
}

/* mco_read_face_property: the labels mco_write wrote (binary, ascii, gzip)
   come back one per triangle; a polygon's value repeats for each triangle
   of its fan; a file without the property, of another format, with a list
   or real property or a negative value fails naming the file and the
   property. */
static void test_face_property(void) {
  char dir[] = "/tmp/mco-test-XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  mco_mesh m = make_torus(10, 6);
  uint32_t *labels = (uint32_t *)malloc(sizeof(uint32_t) * m.face_count);
  if (!labels) abort();
  for (uint32_t f = 0; f < m.face_count; ++f)
    labels[f] = (f * 7919u) % 13u + (f == 3 ? 4000000000u : 0);
  const char *names[] = {"l.ply", "a.ply", "l.ply.gz"};
  char path[256];
  mco_error e;
  for (int i = 0; i < 3; ++i) {
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    mco_write_options o = {MCO_FORMAT_UNKNOWN, i == 1, 0, labels};
    CHECK(mco_write(path, &m, &o, &e) == MCO_OK);
    uint32_t *back = NULL, count = 0;
    CHECK(mco_read_face_property(path, "cluster", &back, &count, &e) == MCO_OK);
    CHECK_EQ_U(count, m.face_count);
    CHECK(back && memcmp(back, labels, sizeof(uint32_t) * m.face_count) == 0);
    mco_free(back);
    /* another property name is missing */
    CHECK(mco_read_face_property(path, "segment", &back, &count, &e) == MCO_ERROR_PARSE);
    CHECK(back == NULL && count == 0);
    CHECK(strstr(e.message, "'segment'") != NULL && strstr(e.file, names[i]) != NULL);
  }
  /* a quad and a triangle, an int property after the indices */
  snprintf(path, sizeof path, "%s/q.ply", dir);
  FILE *f = fopen(path, "w");
  CHECK(f != NULL);
  if (f) {
    fputs(
        "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
        "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
        "property int cluster\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 2 0\n"
        "4 0 1 2 3 7\n3 1 4 2 9\n",
        f);
    fclose(f);
  }
  uint32_t *back = NULL, count = 0;
  CHECK(mco_read_face_property(path, "cluster", &back, &count, &e) == MCO_OK);
  CHECK_EQ_U(count, 3);
  CHECK(back && back[0] == 7 && back[1] == 7 && back[2] == 9);
  mco_free(back);
  /* failures */
  struct {
    const char *name, *text;
  } bad[] = {
      {"neg.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
       "property int cluster\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 -1\n"},
      {"real.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
       "property float cluster\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 1.5\n"},
      {"none.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
       "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
      /* triangle strips beside labelled faces: their triangles have no value */
      {"strips.ply",
       "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
       "property int cluster\nelement tristrips 1\nproperty list int int vertex_indices\n"
       "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2 5\n4 0 1 2 3\n"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    snprintf(path, sizeof path, "%s/%s", dir, bad[i].name);
    f = fopen(path, "w");
    CHECK(f != NULL);
    if (f) {
      fputs(bad[i].text, f);
      fclose(f);
    }
    back = NULL;
    CHECK(mco_read_face_property(path, "cluster", &back, &count, &e) == MCO_ERROR_PARSE);
    CHECK(back == NULL && count == 0);
    CHECK(strstr(e.message, "cluster") != NULL && strstr(e.file, bad[i].name) != NULL);
    if (strcmp(bad[i].name, "strips.ply") == 0) CHECK(strstr(e.message, "2 of its 3") != NULL);
    /* and the mesh itself still reads */
    mco_mesh plain;
    CHECK(mco_read(path, &plain, &e) == MCO_OK);
    mco_mesh_free(&plain);
  }
  CHECK(mco_read_face_property(path, "cluster", NULL, &count, &e) == MCO_ERROR_INVALID_ARGUMENT);
  free(labels);
  mco_mesh_free(&m);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  CHECK(system(cmd) == 0);
}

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

/* mco_render_png_memory gives the bytes mco_render_png writes; face
   colours and a frame change the picture; a bad frame is refused. */
static void test_render_memory(void) {
  char dir[] = "/tmp/mco-test-XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  mco_mesh m = make_torus(12, 8);
  const mco_mesh *views[1] = {&m};
  mco_render_options o;
  memset(&o, 0, sizeof o);
  o.width = 64, o.height = 48;
  uint8_t *png = NULL;
  size_t size = 0;
  mco_error e;
  CHECK(mco_render_png_memory(views, NULL, 1, &o, &png, &size, &e) == MCO_OK);
  char path[256];
  snprintf(path, sizeof path, "%s/t.png", dir);
  CHECK(mco_render_png(path, views, NULL, 1, &o, &e) == MCO_OK);
  FILE *f = fopen(path, "rb");
  uint8_t *file = (uint8_t *)malloc(size + 1);
  size_t got = f && file ? fread(file, 1, size + 1, f) : 0;
  if (f) fclose(f);
  CHECK(png && got == size && memcmp(file, png, size) == 0 && memcmp(png + 1, "PNG", 3) == 0);
  uint8_t *colours = (uint8_t *)malloc(3 * (size_t)m.face_count);
  if (!colours || !file) abort();
  for (size_t i = 0; i < 3 * (size_t)m.face_count; ++i) colours[i] = (uint8_t)(i * 37);
  const uint8_t *colour_views[1] = {colours};
  o.face_colours = colour_views;
  uint8_t *coloured = NULL;
  size_t coloured_size = 0;
  CHECK(mco_render_png_memory(views, NULL, 1, &o, &coloured, &coloured_size, &e) == MCO_OK);
  CHECK(coloured && (coloured_size != size || memcmp(coloured, png, size) != 0));
  mco_free(coloured);
  const double frame[6] = {-10, -10, -10, 10, 10, 10}, bad[6] = {1, 0, 0, 0, 1, 1};
  o.face_colours = NULL;
  o.frame = frame;
  CHECK(mco_render_png_memory(views, NULL, 1, &o, &coloured, &coloured_size, &e) == MCO_OK);
  CHECK(coloured && (coloured_size != size || memcmp(coloured, png, size) != 0));
  mco_free(coloured);
  o.frame = bad;
  CHECK(mco_render_png_memory(views, NULL, 1, &o, &coloured, &coloured_size, &e) ==
        MCO_ERROR_INVALID_ARGUMENT);
  CHECK(coloured == NULL && coloured_size == 0);
  mco_free(png);
  free(file);
  free(colours);
  mco_mesh_free(&m);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  CHECK(system(cmd) == 0);
}

/* mco_write_report_html on a small coarsening: one page with four PNG data
   URIs and the SVG charts; without the clusters it refuses; into a missing
   folder it fails and leaves nothing. */
static void test_report_html(void) {
  char dir[] = "/tmp/mco-test-XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  mco_demo_options d = {24, 1};
  mco_mesh input, output;
  CHECK(mco_demo_mesh(&d, &input) == MCO_OK);
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = 60;
  o.keep_clusters = 1;
  mco_coarsen_report r;
  CHECK(mco_coarsen(&input, &o, &output, &r) == MCO_OK);
  char path[256];
  snprintf(path, sizeof path, "%s/r.html", dir);
  mco_coarsen_json_extras x = {"in/demo.ply", "out.ply", NULL, "60", 0.1, 0.2, 0};
  mco_error e;
  CHECK(mco_write_report_html(path, &input, &output, &r, &o, &x, &e) == MCO_OK);
  FILE *f = fopen(path, "rb");
  static char page[4 << 20];
  size_t size = f ? fread(page, 1, sizeof page - 1, f) : 0;
  if (f) fclose(f);
  page[size] = 0;
  int images = 0, svgs = 0;
  for (const char *p = page; (p = strstr(p, "data:image/png;base64,")); ++p) ++images;
  for (const char *p = page; (p = strstr(p, "<svg")); ++p) ++svgs;
  CHECK_EQ_U(images, 4);
  CHECK(svgs >= 4);
  CHECK(strstr(page, "<title>demo.ply to 60 vertices") != NULL);
  CHECK(strstr(page, "http") == NULL && strstr(page, "<script") == NULL);
  CHECK(strstr(page, "</html>") != NULL);
  snprintf(path, sizeof path, "%s/missing/r.html", dir);
  CHECK(mco_write_report_html(path, &input, &output, &r, &o, &x, &e) == MCO_ERROR_WRITE);
  CHECK(strstr(e.file, "missing/r.html") != NULL);
  mco_coarsen_report without = r;
  without.face_cluster = NULL;
  snprintf(path, sizeof path, "%s/n.html", dir);
  CHECK(mco_write_report_html(path, &input, &output, &without, &o, &x, &e) ==
        MCO_ERROR_INVALID_ARGUMENT);
  CHECK(access(path, F_OK) != 0);
  mco_coarsen_report_free(&r);
  mco_mesh_free(&input);
  mco_mesh_free(&output);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "ls -A %s | grep -c tmp- >/dev/null && exit 1; rm -rf %s", dir, dir);
  CHECK(system(cmd) == 0);
}

int main(void) {
  RUN(test_tetrahedron_stats);
  RUN(test_single_triangle);
  RUN(test_bowtie_vertex_is_split);
  RUN(test_nonmanifold_edge_is_cut);
  RUN(test_degenerate_and_duplicate_faces);
  RUN(test_zero_area_faces_are_kept);
  RUN(test_weld_exact_and_signed_zero);
  RUN(test_weld_tolerance);
  RUN(test_orientation_follows_majority);
  RUN(test_mobius_strip_is_cut);
  RUN(test_torus_genus);
  RUN(test_klein_bottle_keeps_its_cuts);
  RUN(test_fans_are_ordered);
  RUN(test_number_parsing_is_exact);
  RUN(test_number_formatting_round_trips);
  RUN(test_ply_ascii_with_extras);
  RUN(test_ply_binary_endianness_and_strips);
  RUN(test_ply_strip_orientation_alternates);
  RUN(test_obj_forms);
  RUN(test_off_forms);
  RUN(test_stl_ascii_and_binary);
  RUN(test_gzip_input);
  RUN(test_format_detection);
  RUN(test_writers_round_trip_and_replace_atomically);
  RUN(test_demo_mesh_is_a_closed_genus_two_manifold);
  RUN(test_radix_sort);
  RUN(test_json_reports);
  RUN(test_face_property);
  RUN(test_point_distances_and_quality);
  RUN(test_render_memory);
  RUN(test_report_html);
  FINISH();
}
