/*
 * Tests of the checks the repairs split clusters for (coarsen/checks.c):
 * mco_cluster_check marks a cluster that is no disk and one that touches
 * itself at a vertex, not two halves, and checked again where the clusters
 * changed it marks what the whole check marks; mco_dual_check marks
 * exactly the vertices of each defect of a triangle soup (unused, on a
 * repeated or degenerate triangle, on an edge of three triangles or a
 * directed edge used twice, not one fan) and nothing of a tetrahedron.
 */
#include "check.h"
#include "fixtures.h"
#include "common/common.h"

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
  CHECK(mco_cluster_check(&m, &t, cluster, 5, NULL, 1, bad, &count) == MCO_OK);
  CHECK(bad[0] == 1); /* the annulus */
  CHECK(count >= 1);
  uint8_t bad2[2] = {0, 0};
  count = 0;
  CHECK(mco_cluster_check(&m, &t, pinch, 2, NULL, 1, bad2, &count) == MCO_OK);
  CHECK(bad2[1] == 1); /* touches itself at a vertex */
  /* a clustering of disks, one stretch per pair: nothing marked */
  uint32_t halves[2 * W * W];
  for (uint32_t f = 0; f < 2 * W * W; ++f) halves[f] = (f / 2) % W < W / 2 ? 0u : 1u;
  uint8_t bad3[2] = {0, 0};
  count = 0;
  CHECK(mco_cluster_check(&m, &t, halves, 2, NULL, 1, bad3, &count) == MCO_OK);
  CHECK_EQ_U(count, 0);
  /* checking again only the clusters of the faces that changed (old and
     new label) and of their neighbours gives what the whole check gives:
     random faces take a neighbour's cluster, 300 times over */
  uint32_t now[2 * W * W], before[2 * W * W];
  for (uint32_t f = 0; f < 2 * W * W; ++f) now[f] = ((f / 2) % W) / 3 + 2 * ((f / 2) / W / 3);
  uint8_t own[4] = {0, 0, 0, 0}, full[4], recheck[4];
  count = 0;
  CHECK(mco_cluster_check(&m, &t, now, 4, NULL, 1, own, &count) == MCO_OK);
  uint64_t x = MCO_GOLDEN_GAMMA;
  uint32_t differ = 0, marked = 0;
  for (int round = 0; round < 300; ++round) {
    memcpy(before, now, sizeof now);
    for (int k = 0; k < 3; ++k) {
      uint64_t r = next_random(&x);
      uint32_t f = (uint32_t)(r % (2 * W * W)), o = t.opposite[3 * f + (uint32_t)(r >> 40) % 3];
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
    CHECK(mco_cluster_check(&m, &t, now, 4, recheck, 1, own, &count) == MCO_OK);
    memset(full, 0, sizeof full);
    count = 0;
    CHECK(mco_cluster_check(&m, &t, now, 4, NULL, 1, full, &count) == MCO_OK);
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
  CHECK(mco_cluster_check(&m, &t, now, 4, recheck, 1, own, &count) == MCO_OK);
  count = 0;
  CHECK(mco_cluster_check(&m, &t, now, 4, NULL, 1, full, &count) == MCO_OK);
  CHECK(memcmp(own, full, sizeof own) == 0);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* mco_dual_check of a soup of `count` triangles over `vertices` vertices
   marks exactly the vertices of `want` (a string of 0 and 1 per vertex),
   *bad_count their number; bad[] is cleared first (filled with 1 before). */
static int dual_marks(const uint32_t *triangles, uint32_t count, uint32_t vertices,
                      const char *want) {
  uint8_t bad[16];
  memset(bad, 1, sizeof bad);
  uint32_t marked = 12345, expect = 0;
  int ok = mco_dual_check(triangles, count, vertices, bad, &marked) == MCO_OK;
  for (uint32_t v = 0; v < vertices; ++v) {
    ok = ok && bad[v] == (want[v] == '1');
    expect += want[v] == '1';
  }
  ok = ok && marked == expect;
  if (!ok) {
    fprintf(stderr, "  marked %u:", marked);
    for (uint32_t v = 0; v < vertices; ++v) fprintf(stderr, " %u", bad[v]);
    fprintf(stderr, " (want %s)\n", want);
  }
  return ok;
}

/* mco_dual_check on literal soups, one per defect, each beside a
   tetrahedron (0 to 3) that stays unmarked: a closed tetrahedron marks
   nothing; an unused vertex; a triangle and its reverse (a closed surface
   of two triangles, every edge used once each way, every link a cycle:
   only repetition marks them); a degenerate triangle (4, 4, 5); three
   triangles on one edge (a book of three pages); two triangles on the
   same side of an edge (the directed edge 4 -> 5 twice, every link a
   path); two tetrahedra sharing one vertex (its triangles two fans); and
   the repeated triangle of a tetrahedron. */
static void test_dual_check(void) {
  CHECK(dual_marks(tet_f, 4, 4, "0000"));
  /* an unused vertex (4) */
  CHECK(dual_marks(tet_f, 4, 5, "00001"));
  uint32_t soup[3 * 12];
  memcpy(soup, tet_f, sizeof tet_f);
  /* a triangle and its reverse */
  const uint32_t twice[] = {4, 5, 6, 4, 6, 5};
  memcpy(soup + 12, twice, sizeof twice);
  CHECK(dual_marks(soup, 6, 7, "0000111"));
  /* degenerate: (4, 4, 5) alone passes the edge and fan checks */
  const uint32_t degenerate[] = {4, 4, 5};
  memcpy(soup + 12, degenerate, sizeof degenerate);
  CHECK(dual_marks(soup, 5, 6, "000011"));
  /* a book of three pages on edge 4 5 */
  const uint32_t book[] = {4, 5, 6, 5, 4, 7, 4, 5, 8};
  memcpy(soup + 12, book, sizeof book);
  CHECK(dual_marks(soup, 7, 9, "000011000"));
  /* two triangles on one side of edge 4 5: 4 -> 5 twice */
  const uint32_t same_side[] = {4, 5, 6, 4, 5, 7};
  memcpy(soup + 12, same_side, sizeof same_side);
  CHECK(dual_marks(soup, 6, 8, "00001100"));
  /* two tetrahedra sharing vertex 0: two fans at 0 */
  const uint32_t pinched[] = {0, 5, 4, 0, 4, 6, 4, 5, 6, 0, 6, 5};
  memcpy(soup + 12, pinched, sizeof pinched);
  CHECK(dual_marks(soup, 8, 7, "1000000"));
  /* the tetrahedron with a face repeated (the same way): its three
     vertices, not the fourth (whose link is still one cycle) */
  memcpy(soup + 12, tet_f + 3, 3 * sizeof(uint32_t));
  CHECK(dual_marks(soup, 5, 4, "1101"));
  /* no triangles: every vertex unused */
  CHECK(dual_marks(NULL, 0, 3, "111"));
}

int main(void) {
  RUN(test_cluster_check);
  RUN(test_dual_check);
  FINISH();
}
