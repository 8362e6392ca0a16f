/*
 * Tests of welding (mesh/weld.c): bit-identical positions joined (-0 equal to +0),
 * and positions within a tolerance, through mco_clean; and mco_weld_exact
 * itself on 150,000 vertices (split in parts on threads from 100,000), the
 * same as a brute-force weld by sorting, for 1, 2 and 4 threads.
 */
#include "check.h"
#include "fixtures.h"
#include "mesh/mesh.h"

#include <stdlib.h>
#include <string.h>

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

/* The positions being sorted by the brute-force weld. */
static const double *sort_positions;

/* By position (x, then y, then z; -0 equal to +0, as == has it), then by
   index. */
static int by_position_then_index(const void *x, const void *y) {
  uint32_t u = *(const uint32_t *)x, v = *(const uint32_t *)y;
  const double *p = sort_positions + 3 * (size_t)u, *q = sort_positions + 3 * (size_t)v;
  for (int k = 0; k < 3; ++k)
    if (p[k] != q[k]) return p[k] < q[k] ? -1 : 1;
  return (u > v) - (u < v);
}

/* The weld's contract by brute force: the vertices of the mask sorted by
   position then index; each run of one position takes its first (lowest)
   index; MCO_NONE outside the mask. */
static void brute_weld(const double *positions, uint32_t count, const uint8_t *mask,
                       uint32_t *rep) {
  uint32_t *order = (uint32_t *)checked_calloc(count, sizeof(uint32_t));
  uint32_t n = 0;
  for (uint32_t v = 0; v < count; ++v) {
    rep[v] = MCO_NONE;
    if (!mask || mask[v]) order[n++] = v;
  }
  sort_positions = positions;
  qsort(order, n, sizeof(uint32_t), by_position_then_index);
  for (uint32_t i = 0, first = 0; i < n; ++i) {
    const double *a = positions + 3 * (size_t)order[i], *b = a;
    if (i > 0) b = positions + 3 * (size_t)order[i - 1];
    if (i == 0 || a[0] != b[0] || a[1] != b[1] || a[2] != b[2]) first = order[i];
    rep[order[i]] = first;
  }
  free(order);
}

/* mco_weld_exact on 150,000 vertices, enough to be split in parts: random
   positions on a coarse lattice of values with -0 and +0 (many exact
   duplicates), copies of earlier vertices with zeros of the other sign,
   positions of their own (full-precision values, and values one ulp
   apart), and a mask leaving out a tenth (some of them a position's first
   vertex, so that a later one represents it), the first and last vertex
   of every part copies of an earlier one. With 1, 2 and 4 threads, with
   the mask and without, every entry the brute-force weld's (so the same
   result for each thread count). */
static void test_weld_exact_in_parts(void) {
  enum { N = 150000 };
  double *p = (double *)checked_calloc(3 * (size_t)N, sizeof(double));
  uint8_t *mask = (uint8_t *)checked_calloc(N, 1);
  uint32_t *want = (uint32_t *)checked_calloc(N, sizeof(uint32_t));
  uint32_t *got = (uint32_t *)checked_calloc(N, sizeof(uint32_t));
  uint64_t x = MCO_GOLDEN_GAMMA;
  for (uint32_t v = 0; v < N; ++v) {
    double *q = p + 3 * (size_t)v;
    uint64_t r = next_random(&x);
    switch (r % 8) {
      case 0:
      case 1:
      case 2: /* a lattice of 9^3 points, -0 and +0 among the values */
        for (int k = 0; k < 3; ++k) {
          int value = (int)((r >> (8 + 8 * k)) % 9) - 4;
          q[k] = value == 0 ? ((r >> (40 + k)) & 1 ? -0.0 : 0.0) : value * 0.25;
        }
        break;
      case 3:
      case 4: /* a copy of an earlier vertex, its zeros' signs flipped at random */
        if (v > 0) {
          const double *o = p + 3 * (size_t)((r >> 8) % v);
          for (int k = 0; k < 3; ++k) q[k] = o[k] == 0 && (r >> (40 + k)) & 1 ? -o[k] : o[k];
          break;
        }
        /* fall through */
      case 5: /* a position of its own, or one ulp from a lattice point */
        for (int k = 0; k < 3; ++k) q[k] = uniform_pm1(&x);
        if (r & 256) q[0] = nextafter(0.25, 1), q[1] = 0.5, q[2] = -0.0;
        break;
      default: /* a point of a finer lattice: some repeats */
        for (int k = 0; k < 3; ++k) q[k] = (double)((int)((r >> (8 + 10 * k)) % 64) - 32) / 8;
        break;
    }
    mask[v] = next_random(&x) % 10 != 0;
  }
  /* the first vertex of the lattice point (0, 0, 0) masked out: a later
     one represents the point */
  for (uint32_t v = 0, masked = 0; v < N && masked < 3; ++v)
    if (p[3 * v] == 0 && p[3 * v + 1] == 0 && p[3 * v + 2] == 0) mask[v] = 0, ++masked;
  /* the vertices at the ends of the parts of 2 and 4 threads copies of
     vertex 1 (in the mask): each part's first and last vertex welded */
  mask[1] = 1;
  for (uint32_t k = 1; k <= 4; ++k)
    for (uint32_t v = N * k / 4 - 1; v <= N * k / 4 && v < N; ++v) {
      memcpy(p + 3 * (size_t)v, p + 3, 3 * sizeof(double));
      mask[v] = 1;
    }
  for (int with_mask = 1; with_mask >= 0; --with_mask) {
    brute_weld(p, N, with_mask ? mask : NULL, want);
    uint32_t welded = 0, signed_zero = 0, outside = 0;
    for (uint32_t v = 0; v < N; ++v) {
      welded += want[v] != v && want[v] != MCO_NONE;
      outside += want[v] == MCO_NONE;
      if (want[v] != v && want[v] != MCO_NONE)
        signed_zero += memcmp(p + 3 * (size_t)v, p + 3 * (size_t)want[v], 24) != 0;
    }
    /* the input has what it is meant to: many welds, some across zeros'
       signs, the mask's tenth left out */
    CHECK(welded > N / 3);
    CHECK(signed_zero > 1000);
    CHECK(with_mask ? outside > N / 20 : outside == 0);
    const int threads[] = {1, 2, 4};
    for (int t = 0; t < 3; ++t) {
      memset(got, 0xab, N * sizeof(uint32_t));
      CHECK(mco_weld_exact(p, N, with_mask ? mask : NULL, got, threads[t]) == MCO_OK);
      uint32_t differ = 0;
      for (uint32_t v = 0; v < N; ++v) differ += got[v] != want[v];
      if (differ)
        fprintf(stderr, "  %d threads%s: %u differ\n", threads[t], with_mask ? ", mask" : "",
                differ);
      CHECK_EQ_U(differ, 0);
    }
  }
  free(p);
  free(mask);
  free(want);
  free(got);
}

int main(void) {
  RUN(test_weld_exact_and_signed_zero);
  RUN(test_weld_tolerance);
  RUN(test_weld_exact_in_parts);
  FINISH();
}
