/*
 * Small damaged meshes the coarsening's fuzz target found breaking the
 * repairs (their inputs are in fuzz/corpus/coarsen, named regression-*):
 * coarsened at every n of their range, with handles cut (the default) and
 * every handle kept, each output exactly n and valid. They broke the
 * split of a cluster where faces' centroids coincide: the new half's seed
 * taken by the other half at distance 0, an empty cluster that no split
 * could mend (split.c settles both seeds first).
 */
#include "check.h"
#include "fixtures.h"

#include <stdio.h>
#include <string.h>

/* a damaged coarse torus: a duplicate position and a duplicate face */
static const char fuzz_torus[] =
    "ply\n"
    "format ascii 1.0\n"
    "element vertex 9\n"
    "property double x\n"
    "property double y\n"
    "property double z\n"
    "element face 17\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "3.25 0 0\n"
    "2.875 0 0.21650635094610968\n"
    "2.875 0 -0.2165063509461096\n"
    "-1.6249999999999993 2.814582562299426 0\n"
    "-1.4374999999999993 2.4898230358802613 0.21650635094610968\n"
    "-1.4374999999999993 2.4898230358802613 -0.2165063509461096\n"
    "-1.4375000000000013 -2.4898230358802604 0.21650635094610968\n"
    "-1.4375000000000013 -2.4898230358802604 0.21650635094610968\n"
    "-1.4375000000000013 -2.4898230358802604 -0.2165063509461096\n"
    "3 0 4 1\n"
    "3 1 4 5\n"
    "3 1 5 2\n"
    "3 2 3 0\n"
    "3 3 6 7\n"
    "3 3 7 4\n"
    "3 4 7 8\n"
    "3 4 8 5\n"
    "3 5 8 6\n"
    "3 5 6 3\n"
    "3 6 0 1\n"
    "3 6 1 7\n"
    "3 7 1 2\n"
    "3 7 2 8\n"
    "3 8 2 0\n"
    "3 8 0 6\n"
    "3 8 0 2\n";

/* 18 used vertices of 23, non-manifold edges, zero-area and duplicate faces */
static const char fuzz_pieces[] =
    "ply\n"
    "format ascii 1.0\n"
    "element vertex 23\n"
    "property double x\n"
    "property double y\n"
    "property double z\n"
    "element face 20\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "4.875 0 0.21650635094610968\n"
    "4.875 0 0.21650635094610968\n"
    "4.875 0 -0.2165063509461096\n"
    "1.6223392204684741 4.993046710549556 0\n"
    "1.506457847577869 4.636400516938873 0.21650635094610968\n"
    "1.506457847577869 4.636400516938873 -0.2165063509461096\n"
    "-4.247339220468474 3.0858725745354847 0\n"
    "-4.247339220468475 -3.0858725745354834 0.012\n"
    "-4.247339220468475 -3.0858725745354834 0.012\n"
    "-4.247339220468475 -3.0858725745354834 0.024\n"
    "-3.9439578475778694 -2.865453104925806 0.21650635094610968\n"
    "-3.9439578475778694 -2.865453104925806 -0.2165063509461096\n"
    "1.4963392204684731 -4.993046710549557 0\n"
    "1.5064578475778678 -4.636400516938874 0.21650635094610968\n"
    "1.5064578475778678 -4.636400516938874 -0.2165063509461096\n"
    "5.25 0.01 0\n"
    "5.251 -0.1937 0\n"
    "5.45 0.01 0.001\n"
    "5.45 0.01 0.001\n"
    "5.25 0.02 0.04\n"
    "5.265 0.02 0.04\n"
    "5.25 0.035 0.04\n"
    "5.25 0.02 0.055\n"
    "3 2 5 3\n"
    "3 2 3 0\n"
    "3 3 7 4\n"
    "3 4 8 7\n"
    "3 4 8 5\n"
    "3 5 8 6\n"
    "3 5 6 3\n"
    "3 6 9 10\n"
    "3 7 10 11\n"
    "3 7 11 8\n"
    "3 8 9 6\n"
    "3 11 12 9\n"
    "3 12 1 0\n"
    "3 12 1 13\n"
    "3 13 1 2\n"
    "3 13 2 14\n"
    "3 14 2 0\n"
    "3 14 0 12\n"
    "3 13 2 1\n"
    "3 19 21 20\n";

/* 12 vertices, 18 degenerate and 2 duplicate faces */
static const char fuzz_degenerate[] =
    "ply\n"
    "format ascii 1.0\n"
    "element vertex 12\n"
    "property float x\n"
    "property float y\n"
    "property float z\n"
    "element face 41\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "14 0 6\n"
    "4 13 10\n"
    "13 5 14\n"
    "8 9 15\n"
    "13 5 14\n"
    "13 4 7\n"
    "13 6 10\n"
    "13 5 7\n"
    "15 2 11\n"
    "13 11 3\n"
    "15 13 14\n"
    "0 10 12\n"
    "3 1 1 5\n"
    "3 0 2 11\n"
    "3 5 4 3\n"
    "3 0 0 6\n"
    "3 3 11 3\n"
    "3 4 7 4\n"
    "3 0 7 0\n"
    "3 6 6 4\n"
    "3 9 0 4\n"
    "3 5 9 7\n"
    "3 9 5 8\n"
    "3 0 6 9\n"
    "3 8 0 4\n"
    "3 8 8 4\n"
    "3 5 10 5\n"
    "3 3 0 8\n"
    "3 0 9 9\n"
    "3 7 1 10\n"
    "3 4 10 0\n"
    "3 9 11 1\n"
    "3 4 9 11\n"
    "3 8 3 6\n"
    "3 6 8 7\n"
    "3 2 4 1\n"
    "3 0 10 0\n"
    "3 0 0 0\n"
    "3 0 0 5\n"
    "3 7 7 4\n"
    "3 8 4 0\n"
    "3 6 8 9\n"
    "3 8 3 8\n"
    "3 9 10 0\n"
    "3 9 9 3\n"
    "3 1 6 7\n"
    "3 8 2 3\n"
    "3 2 1 9\n"
    "3 10 4 0\n"
    "3 8 10 10\n"
    "3 2 4 6\n"
    "3 11 5 11\n"
    "3 3 0 0\n";

/* Every n of the mesh's range, at two --min-handle values: exactly n,
   valid (check_output); the range as mco_coarsen_range gives it. */
static void check_every_n(const char *what, const char *text) {
  mco_mesh m;
  mco_error e;
  CHECK(read_text(text, MCO_FORMAT_PLY, &m, &e) == MCO_OK);
  uint32_t n_min = 0, n_max = 0;
  CHECK(mco_coarsen_range(&m, NULL, &n_min, &n_max) == MCO_OK);
  CHECK(n_min >= 3 && n_max > n_min);
  uint32_t failed = 0;
  const double min_handle[2] = {0, MCO_DEFAULT_MIN_HANDLE};
  for (int i = 0; i < 2; ++i)
    for (uint32_t n = n_min; n <= n_max; ++n) {
      mco_coarsen_options o;
      memset(&o, 0, sizeof o);
      o.n = n;
      o.min_handle = min_handle[i];
      mco_mesh out;
      mco_coarsen_report rep;
      mco_result r = mco_coarsen(&m, &o, &out, &rep);
      char name[96];
      snprintf(name, sizeof name, "%s at %u, min handle %g", what, n, min_handle[i]);
      if (r != MCO_OK) {
        fprintf(stderr, "%s: %s\n", name, mco_result_string(r));
        ++failed;
      } else {
        check_output(name, &out, n, &rep);
      }
      mco_mesh_free(&out);
      mco_coarsen_report_free(&rep);
    }
  printf("  %s: n %u to %u, %u failed\n", what, n_min, n_max, failed);
  CHECK_EQ_U(failed, 0);
  mco_mesh_free(&m);
}

static void test_damaged_torus(void) { check_every_n("damaged torus", fuzz_torus); }
static void test_damaged_pieces(void) { check_every_n("damaged pieces", fuzz_pieces); }
static void test_degenerate(void) { check_every_n("degenerate faces", fuzz_degenerate); }

int main(void) {
  RUN(test_damaged_torus);
  RUN(test_damaged_pieces);
  RUN(test_degenerate);
  FINISH();
}
