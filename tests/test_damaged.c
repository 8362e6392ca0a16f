/*
 * Small damaged meshes the coarsening's fuzz target found breaking the
 * repairs (their inputs are in fuzz/corpus/coarsen, named regression-*):
 * coarsened at every n of their range, with handles cut (the default) and
 * every handle kept, each output exactly n and valid. They broke the
 * split of a cluster where faces' centroids coincide: the new half's seed
 * taken by the other half at distance 0, an empty cluster that no split
 * could mend (split.c settles both seeds first). One broke the
 * optimisation's collapses paired with splits: a split candidate in the
 * slot of a triangle a collapse had removed (pairs.c skips empty slots).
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
/* pieces of tori whose optimisation once read a triangle a collapse had
   removed: an edge of it was still a candidate to split, its slot left
   empty since the collapse's split went to the boundary (one slot taken of
   two freed) */
static const char fuzz_empty_slot[] =
    "ply\n"
    "format ascii 1.0\n"
    "element vertex 53\n"
    "property double x\n"
    "property double y\n"
    "property double z\n"
    "element face 81\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "2.25 0.0 0.0\n"
    "2.22838636441065 0.0 0.10168416076895004\n"
    "2.167282651589715 0.0 0.18578620636934853\n"
    "2.0772542485937366 0.0 0.23776412907378838\n"
    "1.9738678841830866 0.0 0.24863047384206835\n"
    "1.875 0.0 0.21650635094610968\n"
    "1.7977457514062631 0.0 0.1469463130731183\n"
    "1.7554630998165486 0.0 0.05197792270443983\n"
    "1.7554630998165486 0.0 -0.051977922704439766\n"
    "1.723445751406263 0.0 -0.14694631307311826\n"
    "1.875 0.0 -0.2165063509461096\n"
    "1.9738678841830863 0.0 -0.24863047384206832\n"
    "2.0772542485937366 0.0 -0.2377641290737884\n"
    "2.167282651589715 0.0 -0.1857862063693485\n"
    "2.22838636441065 0.0 -0.10168416076895004\n"
    "-1.1249999999999996 1.948557158514987 0.0\n"
    "-1.1141931822053246 1.9298392010264707 0.10168416076895004\n"
    "-1.083641325794857 1.8769218334579918 0.18578620636934853\n"
    "-1.0386271242968679 1.7989549494013315 0.23776412907378838\n"
    "-0.9869339420915428 1.7094197314167932 0.24863047384206835\n"
    "-0.9374999999999996 1.6237976320958225 0.21650635094610968\n"
    "-0.8988728757031311 1.5568934902633682 0.1469463130731183\n"
    "-0.8777315499082738 1.520275639847309 0.05197792270443983\n"
    "-0.8777315499082738 1.520275639847309 -0.051977922704439766\n"
    "-0.8988728757031311 1.5568934902633682 -0.14694631307311826\n"
    "-0.9374999999999996 1.6237976320958225 -0.2165063509461096\n"
    "-0.9869339420915427 1.7094197314167932 -0.24863047384206832\n"
    "-1.0386271242968679 1.7989549494013315 -0.2377641290737884\n"
    "-1.083641325794857 1.8769218334579918 -0.1857862063693485\n"
    "-1.1141931822053246 1.9298392010264707 -0.12948416076895003\n"
    "-1.1250000000000009 -1.9485571585149863 0.0\n"
    "-1.114193182205326 -1.9298392010264698 0.10168416076895004\n"
    "-1.0836413257948583 -1.876921833457991 0.18578620636934853\n"
    "-1.0386271242968692 -1.7989549494013308 0.23776412907378838\n"
    "-0.9869339420915442 -1.7094197314167925 0.24863047384206835\n"
    "-0.9375000000000009 -1.623797632095822 0.21650635094610968\n"
    "-0.8988728757031323 -1.5568934902633675 0.1469463130731183\n"
    "-0.8777315499082751 -1.5202756398473083 0.05197792270443983\n"
    "-0.8777315499082751 -1.5202756398473083 -0.051977922704439766\n"
    "-0.8988728757031323 -1.5568934902633675 -0.14694631307311826\n"
    "-0.9375000000000009 -1.623797632095822 -0.2165063509461096\n"
    "-0.9869339420915441 -1.7094197314167925 -0.24863047384206832\n"
    "-1.0386271242968692 -1.7989549494013308 -0.2377641290737884\n"
    "-1.1259413257948583 -1.876921833457991 -0.1857862063693485\n"
    "-1.114193182205326 -1.9298392010264698 -0.10168416076895004\n"
    "2.25 0.01 0.0\n"
    "2.251 0.01 0.0\n"
    "2.25 0.011 0.0\n"
    "2.25 0.01 0.001\n"
    "2.1272542485937365 0.01 -0.21776412907378842\n"
    "2.1402542485937364 0.01 -0.21776412907378842\n"
    "2.1272542485937365 0.023 -0.21776412907378842\n"
    "2.1272542485937365 0.01 -0.2047641290737884\n"
    "3 2 17 18\n"
    "3 2 18 3\n"
    "3 3 19 4\n"
    "3 4 19 20\n"
    "3 4 20 5\n"
    "3 5 20 21\n"
    "3 5 21 6\n"
    "3 6 21 22\n"
    "3 6 22 7\n"
    "3 7 22 23\n"
    "3 7 23 8\n"
    "3 8 24 23\n"
    "3 8 24 9\n"
    "3 9 25 10\n"
    "3 10 25 26\n"
    "3 10 26 11\n"
    "3 11 26 27\n"
    "3 11 27 12\n"
    "3 12 27 28\n"
    "3 12 28 13\n"
    "3 13 28 29\n"
    "3 13 29 14\n"
    "3 14 29 15\n"
    "3 14 15 0\n"
    "3 15 30 31\n"
    "3 16 31 32\n"
    "3 17 32 33\n"
    "3 17 33 18\n"
    "3 18 33 34\n"
    "3 18 34 19\n"
    "3 19 34 35\n"
    "3 19 35 20\n"
    "3 20 35 36\n"
    "3 20 36 21\n"
    "3 21 36 37\n"
    "3 21 37 22\n"
    "3 22 37 38\n"
    "3 22 38 23\n"
    "3 23 38 39\n"
    "3 23 39 24\n"
    "3 24 39 40\n"
    "3 25 40 41\n"
    "3 25 41 26\n"
    "3 26 41 42\n"
    "3 26 42 27\n"
    "3 27 42 43\n"
    "3 28 43 44\n"
    "3 28 44 29\n"
    "3 29 44 30\n"
    "3 29 30 15\n"
    "3 30 0 1\n"
    "3 30 1 31\n"
    "3 31 1 2\n"
    "3 31 2 32\n"
    "3 32 2 3\n"
    "3 32 3 33\n"
    "3 33 3 4\n"
    "3 33 4 34\n"
    "3 34 4 5\n"
    "3 34 5 35\n"
    "3 35 5 6\n"
    "3 35 6 36\n"
    "3 36 6 7\n"
    "3 36 7 37\n"
    "3 37 7 8\n"
    "3 37 8 38\n"
    "3 38 8 9\n"
    "3 38 9 39\n"
    "3 39 9 10\n"
    "3 40 10 11\n"
    "3 40 11 41\n"
    "3 41 11 12\n"
    "3 41 12 42\n"
    "3 42 12 13\n"
    "3 42 13 43\n"
    "3 43 13 14\n"
    "3 43 14 44\n"
    "3 44 14 0\n"
    "3 44 0 30\n"
    "3 45 47 46\n"
    "3 49 51 50\n";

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
static void test_empty_slot(void) { check_every_n("an emptied slot", fuzz_empty_slot); }

int main(void) {
  RUN(test_damaged_torus);
  RUN(test_damaged_pieces);
  RUN(test_degenerate);
  RUN(test_empty_slot);
  FINISH();
}
