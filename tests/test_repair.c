/*
 * Tests of the checks the repairs split clusters for (coarsen/repair.c):
 * mco_cluster_check marks a cluster that is no disk and one that touches
 * itself at a vertex, not two halves, and checked again where the clusters
 * changed it marks what the whole check marks.
 */
#include "check.h"
#include "fixtures.h"

#include <string.h>

/* mco_cluster_check on a 6 x 6 grid of squares (two triangles each): a ring
   cluster A around a 2 x 2 block held by B1 and B2, with C and D outside,
   is no disk (an annulus: V - E + F = 0) and is marked; so is a cluster
   that touches itself at a vertex only; two halves are not. Checked
   again where it changed, it marks what the whole check marks. */
static void test_cluster_check(void) {
  enum { W = 6 };
  mco_mesh m;
  CHECK(mco_mesh_alloc(&m, (W + 1) * (W + 1), 2 * W * W) == MCO_OK);
  for (uint32_t i = 0; i <= W; ++i)
    for (uint32_t j = 0; j <= W; ++j) {
      double *p = m.positions + 3 * (size_t)(i * (W + 1) + j);
      p[0] = j, p[1] = i, p[2] = 0;
    }
  uint32_t cluster[2 * W * W], pinch[2 * W * W];
  for (uint32_t i = 0; i < W; ++i)
    for (uint32_t j = 0; j < W; ++j) {
      uint32_t a = i * (W + 1) + j, b = a + 1, c = a + W + 1, d = c + 1, f = 2 * (i * W + j);
      uint32_t tri[6] = {a, b, d, a, d, c};
      memcpy(m.indices + 3 * (size_t)f, tri, sizeof tri);
      int inner = i >= 2 && i <= 3 && j >= 2 && j <= 3, ring = i >= 1 && i <= 4 && j >= 1 && j <= 4;
      uint32_t k = inner ? (i == 2 ? 1u : 2u) : ring ? 0u : i < 3 ? 3u : 4u;
      cluster[f] = cluster[f + 1] = k;
      /* two squares of cluster 1 meeting at one corner only, in cluster 0 */
      pinch[f] = pinch[f + 1] = (i == 1 && j == 1) || (i == 2 && j == 2) ? 1u : 0u;
    }
  mco_topology t;
  CHECK(mco_topology_build(&m, &t) == MCO_OK);
  uint8_t bad[5] = {0, 0, 0, 0, 0};
  uint32_t count = 0;
  CHECK(mco_cluster_check(&m, &t, cluster, 5, NULL, bad, &count) == MCO_OK);
  CHECK(bad[0] == 1); /* the annulus */
  CHECK(count >= 1);
  uint8_t bad2[2] = {0, 0};
  count = 0;
  CHECK(mco_cluster_check(&m, &t, pinch, 2, NULL, bad2, &count) == MCO_OK);
  CHECK(bad2[1] == 1); /* touches itself at a vertex */
  /* a clustering of disks, one stretch per pair: nothing marked */
  uint32_t halves[2 * W * W];
  for (uint32_t f = 0; f < 2 * W * W; ++f) halves[f] = (f / 2) % W < W / 2 ? 0u : 1u;
  uint8_t bad3[2] = {0, 0};
  count = 0;
  CHECK(mco_cluster_check(&m, &t, halves, 2, NULL, bad3, &count) == MCO_OK);
  CHECK_EQ_U(count, 0);
  /* checking again only the clusters of the faces that changed (old and
     new label) and of their neighbours gives what the whole check gives:
     random faces take a neighbour's cluster, 300 times over */
  uint32_t now[2 * W * W], before[2 * W * W];
  for (uint32_t f = 0; f < 2 * W * W; ++f) now[f] = ((f / 2) % W) / 3 + 2 * ((f / 2) / W / 3);
  uint8_t own[4] = {0, 0, 0, 0}, full[4], recheck[4];
  count = 0;
  CHECK(mco_cluster_check(&m, &t, now, 4, NULL, own, &count) == MCO_OK);
  uint64_t x = 0x9e3779b97f4a7c15ull;
  uint32_t differ = 0, marked = 0;
  for (int round = 0; round < 300; ++round) {
    memcpy(before, now, sizeof now);
    for (int k = 0; k < 3; ++k) {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;
      uint32_t f = (uint32_t)(x % (2 * W * W)), o = t.opposite[3 * f + (uint32_t)(x >> 40) % 3];
      if (o != MCO_NONE) now[f] = now[o / 3];
    }
    memset(recheck, 0, sizeof recheck);
    for (uint32_t f = 0; f < 2 * W * W; ++f) {
      if (now[f] == before[f]) continue;
      recheck[now[f]] = recheck[before[f]] = 1;
      for (uint32_t j = 0; j < 3; ++j)
        if (t.opposite[3 * f + j] != MCO_NONE) recheck[now[t.opposite[3 * f + j] / 3]] = 1;
    }
    for (int c = 0; c < 4; ++c)
      if (recheck[c]) own[c] = 0;
    count = 0;
    CHECK(mco_cluster_check(&m, &t, now, 4, recheck, own, &count) == MCO_OK);
    memset(full, 0, sizeof full);
    count = 0;
    CHECK(mco_cluster_check(&m, &t, now, 4, NULL, full, &count) == MCO_OK);
    for (int c = 0; c < 4; ++c) differ += own[c] != full[c], marked += full[c];
  }
  CHECK_EQ_U(differ, 0);
  CHECK(marked > 0); /* the changes made bad clusters too */
  /* faces of no cluster beside checked ones (a dropped component's): the
     same marks as the whole check */
  for (uint32_t f = 0; f < 2 * W * W; ++f)
    now[f] = (f / 2) % W < 2 ? MCO_NONE : ((f / 2) % W < 4 ? 0u : 1u) + 2 * ((f / 2) / W / 3);
  memset(recheck, 1, sizeof recheck);
  memset(own, 0, sizeof own);
  memset(full, 0, sizeof full);
  count = 0;
  CHECK(mco_cluster_check(&m, &t, now, 4, recheck, own, &count) == MCO_OK);
  count = 0;
  CHECK(mco_cluster_check(&m, &t, now, 4, NULL, full, &count) == MCO_OK);
  CHECK(memcmp(own, full, sizeof own) == 0);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

int main(void) {
  RUN(test_cluster_check);
  FINISH();
}
