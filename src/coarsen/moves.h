/*
 * What the clusterings share (private to src/coarsen): the tests of a face's
 * move between two clusters that keep both topological disks holding one
 * stretch of input boundary at most (docs/method.md section 5, "What a move
 * must keep"), used by the growth from seeds (init.c), the minimisation
 * (minimise.c) and the scan for handles (split.c), inline since the
 * minimisation asks them for every move it weighs; and the contacts between
 * clusters (minimise.c), which the growth keeps too.
 */
#ifndef MCO_COARSEN_MOVES_H
#define MCO_COARSEN_MOVES_H

#include "coarsen/coarsen.h"

/* The boundary half-edges after and before boundary half-edge h along its
   loop: the first face of an open fan has the boundary edge leaving the
   vertex, the last the one arriving (mesh/topology.c). */
static inline uint32_t mco_boundary_next(const mco_cluster_input *in, uint32_t h) {
  const mco_topology *t = in->topology;
  uint32_t b = in->indices[mco_halfedge_next(h)];
  uint32_t g = t->fan_faces[t->fan_offsets[b]], k = 0;
  while (k < 2 && in->indices[3 * (size_t)g + k] != b) ++k;
  return 3 * g + k;
}

static inline uint32_t mco_boundary_prev(const mco_cluster_input *in, uint32_t h) {
  const mco_topology *t = in->topology;
  uint32_t a = in->indices[h];
  uint32_t g = t->fan_faces[t->fan_offsets[a + 1] - 1], k = 0;
  while (k < 2 && in->indices[3 * (size_t)g + (k + 1) % 3] != a) ++k;
  return 3 * g + k;
}

/* The cluster of face g once f has moved to q. */
static inline uint32_t mco_cluster_after(const uint32_t *cluster, uint32_t g, uint32_t f,
                                         uint32_t q) {
  return g == f ? q : cluster[g];
}

/* How moving f from p to q changes the boundary runs of p and of q: a run
   starts at a boundary half-edge whose face is in the cluster and whose
   predecessor's face is not; only f's boundary half-edges and their
   successors can change. */
static inline void mco_runs_change(const mco_cluster_input *in, const uint32_t *cluster, uint32_t f,
                                   uint32_t p, uint32_t q, int *dp, int *dq) {
  const uint32_t *opposite = in->topology->opposite;
  uint32_t affected[6], count = 0;
  *dp = *dq = 0;
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t h = 3 * f + j;
    if (opposite[h] != MCO_NONE) continue;
    uint32_t both[2] = {h, mco_boundary_next(in, h)};
    for (int i = 0; i < 2; ++i) {
      int seen = 0;
      for (uint32_t k = 0; k < count; ++k) seen |= affected[k] == both[i];
      if (!seen) affected[count++] = both[i];
    }
  }
  for (uint32_t k = 0; k < count; ++k) {
    uint32_t h = affected[k], g = h / 3, before = mco_boundary_prev(in, h) / 3;
    for (int side = 0; side < 2; ++side) {
      uint32_t r = side ? q : p;
      int was = cluster[g] == r && cluster[before] != r;
      int now =
          mco_cluster_after(cluster, g, f, q) == r && mco_cluster_after(cluster, before, f, q) != r;
      *(side ? dq : dp) += now - was;
    }
  }
}

/* 1 when face f meets region r (the faces of cluster r other than f) along
   one arc of its boundary, so that adding f to r, or taking it out of r,
   keeps r's closure of the same topology (a disk stays a disk: connected,
   no new hole, no vertex where r's faces form two wedges). The arc is one
   or two of f's edges, on faces of r: with one edge, f's third vertex must
   not touch r; with two, f lies between faces of r around their common
   vertex u, and taking f out keeps r one wedge at u only when r has all of
   u's faces (`removal`: f is leaving r). */
static inline int mco_meets_along_one_arc(const mco_cluster_input *in, const uint32_t *cluster,
                                          uint32_t f, uint32_t r, int removal) {
  const mco_topology *t = in->topology;
  uint32_t on_edge = 0, edges = 0;
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = t->opposite[3 * (size_t)f + j];
    if (o != MCO_NONE && cluster[o / 3] == r) on_edge |= 1u << j, ++edges;
  }
  if (edges == 0 || edges == 3) return 0;
  if (edges == 2 && !removal) return 1;
  uint32_t v;
  if (edges == 1) {
    /* edge j = (v_j, v_j+1): the third vertex must not touch r */
    uint32_t j = on_edge == 1 ? 0 : on_edge == 2 ? 1 : 2;
    v = in->indices[3 * (size_t)f + (j + 2) % 3];
  } else {
    /* edges j and j + 1 share vertex v_j+1: r must have all of its faces */
    uint32_t j = on_edge == 3 ? 0 : on_edge == 6 ? 1 : 2;
    v = in->indices[3 * (size_t)f + (j + 1) % 3];
    if (t->vertex_flags[v] & MCO_VERTEX_BOUNDARY) return 0;
  }
  for (uint32_t i = t->fan_offsets[v]; i < t->fan_offsets[v + 1]; ++i) {
    uint32_t g = t->fan_faces[i];
    if (g != f && (cluster[g] == r) == (edges == 1)) return 0;
  }
  return 1;
}

/* ---- contacts between clusters (minimise.c) ----
   How many mesh edges each pair of clusters shares and the ends of their
   stretches of common boundary (a pair table), each cluster's number of
   neighbours and of input boundary edges. The minimisation refuses a move
   that would leave a cluster fewer than three neighbours (two where it
   touches the input boundary): such a cluster makes a repeated or a folded
   dual triangle. */
typedef struct mco_contacts {
  mco_pair_table pairs;            /* per pair, two counts: the edges it shares, and the ends of its
                                      stretches (where three clusters meet: docs/method.md section 5) */
  uint32_t *neighbours, *boundary; /* per cluster (boundary: kept by the minimiser's moves only) */
  uint32_t *runs;                  /* per cluster: stretches of input boundary edges it holds */
} mco_contacts;
/* The contacts of the clusters `cluster` (faces of none: MCO_NONE). */
mco_result mco_contacts_build(const mco_cluster_input *in, const uint32_t *cluster,
                              uint32_t cluster_count, mco_contacts *ct);
void mco_contacts_free(mco_contacts *ct);
/* For the growth: face f (of no cluster) joining q. With `test`, 0 when
   the join would give a pair a second stretch; with `apply`, the join is
   recorded (edges, ends and q's stretches of input boundary; -1 when out of
   memory). 1 otherwise. */
int mco_contacts_join(const mco_cluster_input *in, const uint32_t *cluster, mco_contacts *ct,
                      uint32_t f, uint32_t q, int test, int apply);

#endif /* MCO_COARSEN_MOVES_H */
