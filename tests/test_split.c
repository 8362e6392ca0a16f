/*
 * Tests of mco_cluster_split (coarsen/split.c), the split of the clusters at
 * fault in the dual's repair, on a jittered planar grid cut into blocks:
 * every selected cluster of two faces or more becomes two connected
 * clusters, the old id kept by the face farthest from its centroid and the
 * new one (numbered from cluster_count on, in the order of the clusters
 * split) starting at the face farthest from that one; every face goes to
 * the seed nearer along paths through the cluster's faces; unselected
 * clusters, one-face clusters and faces of no cluster stay as they are;
 * *new_count counts the clusters after; where the faces' centroids
 * coincide, each half still holds its seed.
 */
#include "check.h"
#include "fixtures.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A 6 x 6 grid of jittered cells cut into 3 x 3 blocks of 2 x 2 cells
   (cluster = block, numbered row by row: 9 clusters of 8 faces). */
enum { NX = 6, NY = 6, BLOCKS = 9 };
static mco_mesh block_grid(uint32_t *cluster) {
  mco_mesh m = make_grid(NX, NY, 6, 6);
  jitter_grid(&m, NX, NY, 0.2, MCO_GOLDEN_GAMMA);
  for (uint32_t j = 0; j < NY; ++j)
    for (uint32_t i = 0; i < NX; ++i) {
      uint32_t c = (j / 2) * 3 + i / 2, f = 2 * (j * NX + i);
      cluster[f] = cluster[f + 1] = c;
    }
  return m;
}

/* Path distances between face centroids through the faces of cluster c
   (label[f] == c) from `seed` (Dijkstra, O(F^2): the meshes are tiny);
   INFINITY where not reached. */
static void path_distances(const mco_cluster_input *in, const uint32_t *label, uint32_t c,
                           uint32_t seed, double *d) {
  const uint32_t F = in->face_count;
  uint8_t *done = (uint8_t *)checked_calloc(F, 1);
  for (uint32_t f = 0; f < F; ++f) d[f] = INFINITY;
  d[seed] = 0;
  for (;;) {
    uint32_t best = MCO_NONE;
    for (uint32_t f = 0; f < F; ++f)
      if (!done[f] && label[f] == c && d[f] < INFINITY && (best == MCO_NONE || d[f] < d[best]))
        best = f;
    if (best == MCO_NONE) break;
    done[best] = 1;
    for (int j = 0; j < 3; ++j) {
      uint32_t o = in->topology->opposite[3 * (size_t)best + j];
      if (o == MCO_NONE || label[o / 3] != c) continue;
      double e = d[best] + sqrt(mco_distance2(in->centroid + 3 * (size_t)best,
                                              in->centroid + 3 * (size_t)(o / 3)));
      if (e < d[o / 3]) d[o / 3] = e;
    }
  }
  free(done);
}

/* The two seeds of the contract: a, the face of cluster c farthest from its
   weighted centroid; b, the face farthest from a. */
static void expected_seeds(const mco_cluster_input *in, const uint32_t *label, uint32_t c,
                           uint32_t *a, uint32_t *b) {
  double z[3] = {0, 0, 0}, total = 0, da = -1, db = -1;
  for (uint32_t f = 0; f < in->face_count; ++f)
    if (label[f] == c) {
      for (int k = 0; k < 3; ++k) z[k] += in->weight[f] * in->centroid[3 * (size_t)f + k];
      total += in->weight[f];
    }
  for (int k = 0; k < 3; ++k) z[k] /= total;
  *a = *b = MCO_NONE;
  for (uint32_t f = 0; f < in->face_count; ++f) {
    double d = label[f] == c ? mco_distance2(in->centroid + 3 * (size_t)f, z) : -1;
    if (d > da) da = d, *a = f;
  }
  for (uint32_t f = 0; f < in->face_count; ++f) {
    if (label[f] != c || f == *a) continue;
    double d = mco_distance2(in->centroid + 3 * (size_t)f, in->centroid + 3 * (size_t)*a);
    if (d > db) db = d, *b = f;
  }
}

/* Checks one split of `before` into `after`: the clusters marked in
   `selected` with two faces or more split (new ids from count on, in index
   order), everything else unchanged. */
static void check_split(const mco_cluster_input *in, const uint32_t *before, const uint32_t *after,
                        uint32_t count, const uint8_t *selected, uint32_t new_count) {
  const uint32_t F = in->face_count;
  uint32_t next = count;
  double *da = (double *)checked_calloc(F, sizeof(double)),
         *db = (double *)checked_calloc(F, sizeof(double));
  for (uint32_t c = 0; c < count; ++c) {
    uint32_t size = 0;
    for (uint32_t f = 0; f < F; ++f) size += before[f] == c;
    if (!selected[c] || size < 2) {
      /* not split: the same faces */
      for (uint32_t f = 0; f < F; ++f)
        if (before[f] == c) CHECK_EQ_U(after[f], c);
      continue;
    }
    uint32_t fresh = next++, kept = 0, moved = 0;
    for (uint32_t f = 0; f < F; ++f) {
      if (before[f] != c) continue;
      CHECK(after[f] == c || after[f] == fresh);
      kept += after[f] == c, moved += after[f] == fresh;
    }
    CHECK(kept > 0 && moved > 0 && kept + moved == size);
    CHECK(cluster_connected(in->topology, after, F, c));
    CHECK(cluster_connected(in->topology, after, F, fresh));
    /* the seeds: a keeps the cluster, b starts the new one */
    uint32_t a, b;
    expected_seeds(in, before, c, &a, &b);
    CHECK_EQ_U(after[a], c);
    CHECK_EQ_U(after[b], fresh);
    /* each face with the seed nearer through the cluster's faces */
    path_distances(in, before, c, a, da);
    path_distances(in, before, c, b, db);
    for (uint32_t f = 0; f < F; ++f) {
      if (before[f] != c) continue;
      if (after[f] == c) CHECK(da[f] <= db[f] * (1 + 1e-12));
      if (after[f] == fresh) CHECK(db[f] <= da[f] * (1 + 1e-12));
    }
  }
  CHECK_EQ_U(new_count, next);
  /* no face outside the ids */
  for (uint32_t f = 0; f < F; ++f) CHECK(after[f] == MCO_NONE || after[f] < new_count);
  free(da);
  free(db);
}

/* Three blocks selected, in no particular order: each splits into two
   connected halves with the documented seeds; the others stay. */
static void test_split_selected_blocks(void) {
  uint32_t before[2 * NX * NY], after[2 * NX * NY];
  mco_mesh m = block_grid(before);
  mco_topology t = make_topology(&m);
  mco_cluster_input in = make_cluster_input(&m, &t);
  uint8_t selected[BLOCKS] = {0};
  selected[7] = selected[1] = selected[4] = 1;
  memcpy(after, before, sizeof before);
  uint32_t n = 0;
  CHECK(mco_cluster_split(&in, after, BLOCKS, selected, &n) == MCO_OK);
  CHECK_EQ_U(n, BLOCKS + 3);
  check_split(&in, before, after, BLOCKS, selected, n);
  /* numbered in the order of the clusters split: 1 -> 9, 4 -> 10, 7 -> 11 */
  for (uint32_t f = 0; f < m.face_count; ++f)
    if (after[f] >= BLOCKS) CHECK_EQ_U(before[f], 1 + 3 * (after[f] - BLOCKS));
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* A one-face cluster selected stays whole and takes no new id; a two-face
   cluster becomes two one-face clusters; faces of no cluster (MCO_NONE)
   and unselected clusters are untouched; nothing selected changes
   nothing. */
static void test_split_small_clusters_and_none(void) {
  uint32_t before[2 * NX * NY], after[2 * NX * NY];
  mco_mesh m = block_grid(before);
  mco_topology t = make_topology(&m);
  mco_cluster_input in = make_cluster_input(&m, &t);
  /* cluster 9: the corner face 0 alone (block 0 keeps its other 7 faces,
     connected); cluster 10: the two faces of cell (5, 5), taken from block
     8; the faces of cell (2, 2) (block 4) belong to no cluster */
  before[0] = 9;
  before[2 * (5 * NX + 5)] = before[2 * (5 * NX + 5) + 1] = 10;
  before[2 * (2 * NX + 2)] = before[2 * (2 * NX + 2) + 1] = MCO_NONE;
  const uint32_t count = 11;
  uint8_t selected[11] = {0};
  uint32_t n = 0;
  memcpy(after, before, sizeof before);
  CHECK(mco_cluster_split(&in, after, count, selected, &n) == MCO_OK);
  CHECK_EQ_U(n, count);
  CHECK(!memcmp(after, before, sizeof before));
  selected[9] = selected[10] = selected[4] = 1;
  CHECK(mco_cluster_split(&in, after, count, selected, &n) == MCO_OK);
  CHECK_EQ_U(n, count + 2); /* 4 -> 11, 10 -> 12; 9 has one face */
  check_split(&in, before, after, count, selected, n);
  CHECK_EQ_U(after[0], 9);
  CHECK(after[2 * (2 * NX + 2)] == MCO_NONE && after[2 * (2 * NX + 2) + 1] == MCO_NONE);
  uint32_t a = after[2 * (5 * NX + 5)], b = after[2 * (5 * NX + 5) + 1];
  CHECK((a == 10 && b == 12) || (a == 12 && b == 10));
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* Every cluster selected, twice over: 9 clusters of 8 faces become 18,
   then 36, each split as documented. */
static void test_split_everything_twice(void) {
  uint32_t before[2 * NX * NY], after[2 * NX * NY];
  mco_mesh m = block_grid(before);
  mco_topology t = make_topology(&m);
  mco_cluster_input in = make_cluster_input(&m, &t);
  uint8_t selected[4 * BLOCKS];
  memset(selected, 1, sizeof selected);
  memcpy(after, before, sizeof before);
  uint32_t n = 0, n2 = 0;
  CHECK(mco_cluster_split(&in, after, BLOCKS, selected, &n) == MCO_OK);
  CHECK_EQ_U(n, 2 * BLOCKS);
  check_split(&in, before, after, BLOCKS, selected, n);
  uint32_t middle[2 * NX * NY];
  memcpy(middle, after, sizeof after);
  CHECK(mco_cluster_split(&in, after, n, selected, &n2) == MCO_OK);
  CHECK_EQ_U(n2, 4 * BLOCKS);
  check_split(&in, middle, after, n, selected, n2);
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* Faces whose centroids coincide (a cluster of faces folded onto one
   point, as clean-up leaves them around duplicated positions): every path
   inside the cluster has length 0, and each half still holds its seed, so
   no cluster is left without faces; both halves connected. */
static void test_split_coincident_centroids(void) {
  uint32_t before[2 * NX * NY], after[2 * NX * NY];
  mco_mesh m = block_grid(before);
  mco_topology t = make_topology(&m);
  mco_cluster_input in = make_cluster_input(&m, &t);
  double *centroid = (double *)in.centroid;
  for (uint32_t f = 0; f < m.face_count; ++f)
    centroid[3 * (size_t)f] = 1, centroid[3 * (size_t)f + 1] = 2, centroid[3 * (size_t)f + 2] = 3;
  uint8_t selected[BLOCKS];
  memset(selected, 1, sizeof selected);
  memcpy(after, before, sizeof before);
  uint32_t n = 0, faces[2 * BLOCKS] = {0};
  CHECK(mco_cluster_split(&in, after, BLOCKS, selected, &n) == MCO_OK);
  CHECK_EQ_U(n, 2 * BLOCKS);
  for (uint32_t f = 0; f < m.face_count; ++f)
    if (after[f] < 2 * BLOCKS) faces[after[f]]++;
  for (uint32_t c = 0; c < 2 * BLOCKS; ++c) {
    CHECK(faces[c] >= 1);
    CHECK(cluster_connected(&t, after, m.face_count, c));
  }
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

int main(void) {
  RUN(test_split_selected_blocks);
  RUN(test_split_small_clusters_and_none);
  RUN(test_split_everything_twice);
  RUN(test_split_coincident_centroids);
  FINISH();
}
