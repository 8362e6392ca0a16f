/*
 * Tests of the placements of the coarse vertices (coarsen/place.c):
 * - mco_place_qem: a flat cluster's vertex stays at its mass centroid (off
 *   its faces, for a U-shaped cluster); a
 *   cluster across a fold goes onto the fold line; a cluster that holds the
 *   three edges at a corner of a box goes to the corner (the quadric's
 *   minimum); an octant of the box, whose corner lies farther from its
 *   centroid than half its reach, falls back to the constrained centroid;
 *   on an icosphere every vertex keeps the documented bound or falls back;
 * - mco_place_apart: of vertices at one position the first by index stays,
 *   each other one moves to the centroid of its own face nearest its mass
 *   centroid (with input boundary: the midpoint of its own boundary edge
 *   nearest), all positions distinct after, the rest unchanged; 0 and -0
 *   are one position;
 * - mco_place_at_vertices: each cluster at an input vertex of its own faces
 *   nearest its centroid, none taken twice; a cluster whose every vertex
 *   others took at the point of its faces nearest its centroid; a cluster
 *   without faces left as it was (it used to fail the whole placement);
 * - mco_relax_on_clusters: one round moves each vertex off the input
 *   boundary a quarter of the way to the mean of its neighbours in the
 *   dual, then onto the nearest point of its own cluster's faces (also where
 *   that aim lies over another cluster); boundary
 *   clusters' vertices stay; 0 rounds change nothing; the spread of the
 *   dual's edge lengths falls on a jittered grid; on an icosphere every
 *   vertex stays on its own cluster's faces.
 */
#include "check.h"
#include "fixtures.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- QEM ---- */

/* The largest distance from the mass centroid of cluster c to a corner of
   one of its faces (its reach). */
static double reach_of(const mco_mesh *m, const uint32_t *cluster, const double *weight,
                       uint32_t c) {
  double z[3], r = 0;
  cluster_centroid(m, cluster, weight, c, z);
  for (uint32_t f = 0; f < m->face_count; ++f)
    if (cluster[f] == c)
      for (int k = 0; k < 3; ++k) {
        double d = sqrt(mco_distance2(m->positions + 3 * (size_t)m->indices[3 * f + k], z));
        r = d > r ? d : r;
      }
  return r;
}

/* A jittered flat grid of 6 x 6 cells in the plane z = 1; cluster 0 a U
   (the two lower rows and the two columns at either side), cluster 1 the
   cells inside the U. Cluster 0's mass centroid lies in the U's gap, off
   its faces: the plane's quadric leaves both directions in it at the
   centroid, so the vertex stays there exactly, not on the nearest point of
   its faces (where mco_place_on_surface puts it). Cluster 1's vertex is at
   its centroid too. */
static void test_qem_flat_cluster_at_centroid(void) {
  mco_mesh m = make_grid(6, 6, 6, 6);
  jitter_grid(&m, 6, 6, 0.2, 7);
  for (uint32_t v = 0; v < m.vertex_count; ++v) m.positions[3 * v + 2] = 1;
  uint32_t cluster[72];
  for (uint32_t f = 0; f < 72; ++f) {
    uint32_t i = f / 2 % 6, j = f / 2 / 6;
    cluster[f] = j < 2 || i < 2 || i > 3 ? 0 : 1;
  }
  mco_topology t = make_topology(&m);
  mco_cluster_input in = make_cluster_input(&m, &t);
  double position[2 * 3];
  CHECK(mco_place_qem(&m, cluster, in.weight, 2, position) == MCO_OK);
  for (uint32_t c = 0; c < 2; ++c) {
    double z[3];
    cluster_centroid(&m, cluster, in.weight, c, z);
    CHECK(mco_distance2(position + 3 * c, z) < 1e-24);
    CHECK(fabs(position[3 * c + 2] - 1) < 1e-12);
  }
  CHECK(distance2_to_faces(&m, cluster, 0, position, NULL) > 0.1); /* off its faces */
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* A grid of 8 x 6 cells over [-1, 1] x [0, 3] folded along x = 0 (z = -|x|,
   the normals 90 degrees apart); the cluster of the faces with |x| < 0.5
   and y < 1.5 straddles the fold: its vertex lies on the fold line
   (x = z = 0) at the centroid's y (the direction along the fold is flat). */
static void test_qem_cluster_across_fold(void) {
  mco_mesh m = make_grid(8, 6, 2, 3);
  for (uint32_t v = 0; v < m.vertex_count; ++v) {
    double *p = m.positions + 3 * v;
    p[0] -= 1, p[2] = -fabs(p[0]);
  }
  uint32_t cluster[96];
  for (uint32_t f = 0; f < 96; ++f) {
    double x[3];
    mco_face_centroid(&m, f, x);
    cluster[f] = fabs(x[0]) < 0.5 && x[1] < 1.5 ? 0 : x[1] < 1.5 ? 1 : 2;
  }
  mco_topology t = make_topology(&m);
  mco_cluster_input in = make_cluster_input(&m, &t);
  double position[3 * 3], z[3];
  CHECK(mco_place_qem(&m, cluster, in.weight, 3, position) == MCO_OK);
  cluster_centroid(&m, cluster, in.weight, 0, z);
  CHECK(fabs(position[0]) < 1e-9 && fabs(position[2]) < 1e-9);
  CHECK(fabs(position[1] - z[1]) < 1e-9);
  CHECK(sqrt(mco_distance2(position, z)) <= 0.5 * reach_of(&m, cluster, in.weight, 0));
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* The box [-1, 1]^3 of 4 x 4 cells a side. Cluster 0: the faces on the
   sides x, y, z = +1 whose centroid has two coordinates above 0.5 (bands
   along the three edges that meet at (1, 1, 1)), the rest cluster 1. Its
   quadric's minimum is the corner, within half its reach of its centroid:
   the vertex goes there. */
static void test_qem_box_corner(void) {
  mco_mesh m = make_box(4);
  uint32_t *cluster = (uint32_t *)checked_calloc(m.face_count, sizeof(uint32_t));
  for (uint32_t f = 0; f < m.face_count; ++f) {
    double x[3];
    mco_face_centroid(&m, f, x);
    int high = (x[0] > 0.5) + (x[1] > 0.5) + (x[2] > 0.5);
    int low = x[0] < -0.99 || x[1] < -0.99 || x[2] < -0.99;
    cluster[f] = high >= 2 && !low ? 0 : 1;
  }
  mco_topology t = make_topology(&m);
  mco_cluster_input in = make_cluster_input(&m, &t);
  double position[2 * 3], z[3];
  const double corner[3] = {1, 1, 1};
  CHECK(mco_place_qem(&m, cluster, in.weight, 2, position) == MCO_OK);
  CHECK(mco_distance2(position, corner) < 1e-18);
  cluster_centroid(&m, cluster, in.weight, 0, z);
  CHECK(sqrt(mco_distance2(corner, z)) <= 0.5 * reach_of(&m, cluster, in.weight, 0));
  free(cluster);
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* Cluster 0: the octant of the box at (1, 1, 1) (faces whose centroid has
   no coordinate below 0). Its quadric's minimum is the corner too, but the
   corner lies sqrt(3) / 3 from its centroid and its reach is 1: the vertex
   stays at the constrained centroid (mco_place_on_surface's point). */
static void test_qem_falls_back_beyond_half_reach(void) {
  mco_mesh m = make_box(4);
  uint32_t *cluster = (uint32_t *)checked_calloc(m.face_count, sizeof(uint32_t));
  for (uint32_t f = 0; f < m.face_count; ++f) {
    double x[3];
    mco_face_centroid(&m, f, x);
    cluster[f] = x[0] > 0 && x[1] > 0 && x[2] > 0 ? 0 : 1;
  }
  mco_topology t = make_topology(&m);
  mco_cluster_input in = make_cluster_input(&m, &t);
  double position[2 * 3], surface[2 * 3], z[3];
  const double corner[3] = {1, 1, 1};
  cluster_centroid(&m, cluster, in.weight, 0, z);
  CHECK(fabs(sqrt(mco_distance2(corner, z)) - sqrt(3.0) / 3) < 1e-12);
  CHECK(fabs(reach_of(&m, cluster, in.weight, 0) - 1) < 1e-12);
  CHECK(mco_place_qem(&m, cluster, in.weight, 2, position) == MCO_OK);
  CHECK(mco_place_on_surface(&m, cluster, in.weight, 2, NULL, 1, surface) == MCO_OK);
  CHECK(!memcmp(position, surface, 3 * sizeof(double)));
  CHECK(mco_distance2(position, corner) > 0.1);
  free(cluster);
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* An icosphere of 320 faces in 12 clusters: every vertex within half its
   cluster's reach of the cluster's centroid, or at the constrained
   centroid. */
static void test_qem_bound_on_sphere(void) {
  mco_mesh m = make_icosphere(2, 1);
  mco_topology t = make_topology(&m);
  mco_cluster_input in = make_cluster_input(&m, &t);
  uint32_t budget = 12, n = 0;
  uint32_t *cluster = cluster_hierarchically(&in, &budget, &n);
  CHECK_EQ_U(n, 12);
  double position[12 * 3], surface[12 * 3];
  CHECK(mco_place_qem(&m, cluster, in.weight, n, position) == MCO_OK);
  CHECK(mco_place_on_surface(&m, cluster, in.weight, n, NULL, 1, surface) == MCO_OK);
  uint32_t solved = 0;
  for (uint32_t c = 0; c < n; ++c) {
    double z[3];
    cluster_centroid(&m, cluster, in.weight, c, z);
    int fell_back = !memcmp(position + 3 * c, surface + 3 * c, 3 * sizeof(double));
    CHECK(fell_back || sqrt(mco_distance2(position + 3 * c, z)) <=
                           0.5 * reach_of(&m, cluster, in.weight, c) * (1 + 1e-12));
    solved += !fell_back;
  }
  CHECK(solved > 0);
  free(cluster);
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* ---- apart ---- */

/* A jittered grid of 6 x 6 cells in blocks of 2 x 2 (9 clusters; 4, the
   middle one, is the only one off the boundary), cluster[] filled. */
static mco_mesh blocks_6(uint32_t *cluster) {
  mco_mesh m = make_grid(6, 6, 6, 6);
  jitter_grid(&m, 6, 6, 0.2, 11);
  for (uint32_t f = 0; f < 72; ++f) cluster[f] = (f / 2 / 6 / 2) * 3 + (f / 2 % 6) / 2;
  return m;
}

/* Of cluster c's faces, the centroid nearest its mass centroid (with
   boundary: of its boundary edges, the midpoint), into q. */
static void nearest_own_point(const mco_mesh *m, const mco_topology *t, const uint32_t *cluster,
                              const double *weight, uint32_t c, int boundary, double *q) {
  double z[3], best = INFINITY;
  cluster_centroid(m, cluster, weight, c, z);
  for (uint32_t f = 0; f < m->face_count; ++f) {
    if (cluster[f] != c) continue;
    for (uint32_t k = 0; k < 3; ++k) {
      double x[3];
      if (boundary) {
        if (t->opposite[3 * f + k] != MCO_NONE) continue;
        const double *a = m->positions + 3 * (size_t)m->indices[3 * f + k],
                     *b = m->positions + 3 * (size_t)m->indices[3 * f + (k + 1) % 3];
        for (int j = 0; j < 3; ++j) x[j] = 0.5 * (a[j] + b[j]);
      } else {
        if (k) break;
        mco_face_centroid(m, f, x);
      }
      double d = mco_distance2(x, z);
      if (d < best) best = d, memcpy(q, x, sizeof x);
    }
  }
}

/* The 9 clusters of blocks_6, each vertex placed on its own faces, for the
   tests of mco_place_apart. */
typedef struct apart_case {
  uint32_t cluster[72];
  mco_mesh m;
  mco_topology t;
  mco_cluster_input in;
  double position[27];
} apart_case;

static void make_apart_case(apart_case *a) {
  a->m = blocks_6(a->cluster);
  a->t = make_topology(&a->m);
  a->in = make_cluster_input(&a->m, &a->t);
  CHECK(mco_place_on_surface(&a->m, a->cluster, a->in.weight, 9, NULL, 1, a->position) == MCO_OK);
}

static mco_result apart(apart_case *a) {
  return mco_place_apart(&a->m, &a->t, a->cluster, a->in.weight, 9, a->position);
}

static void free_apart_case(apart_case *a) {
  free_cluster_input(&a->in);
  mco_topology_free(&a->t);
  mco_mesh_free(&a->m);
}

/* Clusters 1 and 4 at one point (1 stays, 4 moves to a face centroid),
   clusters 0, 2 and 8 at 8's point (0 stays there, 2 and 8 move to
   boundary edge midpoints); 3, 5, 6, 7 untouched. */
static void test_apart_first_stays_others_move(void) {
  apart_case ac;
  make_apart_case(&ac);
  double *position = ac.position, given[27];
  memcpy(position + 3 * 4, position + 3 * 1, 3 * sizeof(double));
  memcpy(position + 3 * 0, position + 3 * 8, 3 * sizeof(double));
  memcpy(position + 3 * 2, position + 3 * 8, 3 * sizeof(double));
  memcpy(given, position, sizeof given);
  CHECK(apart(&ac) == MCO_OK);
  /* all apart */
  for (uint32_t a = 0; a < 9; ++a)
    for (uint32_t b = a + 1; b < 9; ++b)
      CHECK(memcmp(position + 3 * a, position + 3 * b, 3 * sizeof(double)) != 0);
  /* the first by index of each group, and the others, stay */
  const uint32_t stay[] = {0, 1, 3, 5, 6, 7};
  for (int i = 0; i < 6; ++i)
    CHECK(!memcmp(position + 3 * stay[i], given + 3 * stay[i], 3 * sizeof(double)));
  /* the moved: 4 (interior) to its face centroid nearest its centroid, 2 and
     8 (on the boundary) to their boundary edge midpoint nearest */
  const uint32_t moved[] = {4, 2, 8};
  for (int i = 0; i < 3; ++i) {
    uint32_t c = moved[i];
    double q[3] = {INFINITY, INFINITY, INFINITY};
    nearest_own_point(&ac.m, &ac.t, ac.cluster, ac.in.weight, c, c != 4, q);
    CHECK(mco_distance2(position + 3 * c, q) < 1e-24);
    CHECK(distance2_to_faces(&ac.m, ac.cluster, c, position + 3 * c, NULL) < 1e-24);
  }
  free_apart_case(&ac);
}

/* Positions all apart already: nothing moves. */
static void test_apart_nothing_to_do(void) {
  apart_case ac;
  make_apart_case(&ac);
  double *position = ac.position, given[27];
  memcpy(given, position, sizeof given);
  CHECK(apart(&ac) == MCO_OK);
  CHECK(!memcmp(position, given, sizeof given));
  free_apart_case(&ac);
}

/* Points equal as numbers though not as bits (0 and -0) are one point:
   cluster 6 at cluster 3's point with its zero coordinates negated moves,
   3 stays. */
static void test_apart_signed_zero(void) {
  apart_case ac;
  make_apart_case(&ac);
  double *position = ac.position, given[27];
  int zeros = 0;
  for (int k = 0; k < 3; ++k) {
    double x = position[3 * 3 + k];
    position[3 * 6 + k] = x == 0 ? -0.0 : x;
    zeros += x == 0;
  }
  CHECK(zeros > 0); /* the grid lies in z = 0 */
  memcpy(given, position, sizeof given);
  CHECK(apart(&ac) == MCO_OK);
  CHECK(!memcmp(position + 3 * 3, given + 3 * 3, 3 * sizeof(double)));
  CHECK(memcmp(position + 3 * 6, given + 3 * 6, 3 * sizeof(double)) != 0);
  CHECK(distance2_to_faces(&ac.m, ac.cluster, 6, position + 3 * 6, NULL) < 1e-24);
  free_apart_case(&ac);
}

/* ---- relaxation on the clusters ---- */

/* A grid of 12 x 12 cells jittered, in blocks of 2 x 2 cells: 36 clusters,
   the 16 inner ones off the boundary; its dual's triangles into *tris. */
enum { G = 12, B = G / 2, BLOCK_CLUSTERS = B * B };
static mco_mesh blocks_12(uint32_t *cluster, mco_vec_u32 *tris, mco_topology *t,
                          mco_cluster_input *in, double *position) {
  mco_mesh m = make_grid(G, G, G, G);
  jitter_grid(&m, G, G, 0.2, 5);
  for (uint32_t f = 0; f < 2 * G * G; ++f) {
    uint32_t cell = f / 2, i = cell % G, j = cell / G;
    cluster[f] = (j / 2) * B + i / 2;
  }
  *t = make_topology(&m);
  *in = make_cluster_input(&m, t);
  if (mco_place_on_surface(&m, cluster, in->weight, BLOCK_CLUSTERS, NULL, 1, position) != MCO_OK)
    abort();
  memset(tris, 0, sizeof *tris);
  mco_dual_defects d;
  if (mco_dual_build(&m, t, cluster, NULL, position, BLOCK_CLUSTERS, NULL, tris, &d, NULL, NULL) !=
      MCO_OK)
    abort();
  return m;
}

static int is_inner_block(uint32_t c) {
  uint32_t i = c % B, j = c / B;
  return i > 0 && j > 0 && i + 1 < B && j + 1 < B;
}

/* Each inner cluster's vertex put at the centroid of one of its faces
   (chosen by a fixed sequence): an irregular start on the clusters. */
static void scatter(const mco_mesh *m, const uint32_t *cluster, double *position) {
  uint64_t x = 3;
  for (uint32_t c = 0; c < BLOCK_CLUSTERS; ++c) {
    if (!is_inner_block(c)) continue;
    uint32_t pick = (uint32_t)(next_random(&x) % 8), seen = 0;
    for (uint32_t f = 0; f < m->face_count; ++f)
      if (cluster[f] == c && seen++ == pick) mco_face_centroid(m, f, position + 3 * c);
  }
}

/* The spread of the dual's edge lengths: their standard deviation over
   their mean (each edge once per triangle side). */
static double length_spread(const mco_vec_u32 *tris, const double *position) {
  double sum = 0, sum2 = 0;
  size_t n = 0;
  for (size_t i = 0; i < tris->size; i += 3)
    for (int k = 0; k < 3; ++k) {
      double l = sqrt(mco_distance2(position + 3 * (size_t)tris->data[i + k],
                                    position + 3 * (size_t)tris->data[i + (k + 1) % 3]));
      sum += l, sum2 += l * l, ++n;
    }
  double mean = sum / n;
  return sqrt(sum2 / n - mean * mean) / mean;
}

/* One round from `given` to `position`, exactly: an inner vertex p is at
   the point of its own cluster's faces nearest p + (mean - p) / 4, the
   mean over both other corners of each of its dual triangles; the boundary
   clusters' vertices are where they were. Returns how many inner vertices
   moved. */
static uint32_t check_one_round(const mco_mesh *m, const uint32_t *cluster, const mco_vec_u32 *tris,
                                const double *given, const double *position) {
  uint32_t moved = 0;
  for (uint32_t c = 0; c < BLOCK_CLUSTERS; ++c) {
    if (!is_inner_block(c)) {
      CHECK(!memcmp(position + 3 * c, given + 3 * c, 3 * sizeof(double)));
      continue;
    }
    double mean[3] = {0, 0, 0}, target[3], q[3] = {INFINITY, INFINITY, INFINITY};
    uint32_t count = 0;
    for (size_t i = 0; i < tris->size; i += 3)
      for (int k = 0; k < 3; ++k) {
        if (tris->data[i + k] != c) continue;
        for (int j = 1; j < 3; ++j) {
          const double *p = given + 3 * (size_t)tris->data[i + (k + j) % 3];
          for (int a = 0; a < 3; ++a) mean[a] += p[a];
          ++count;
        }
      }
    CHECK(count > 0);
    for (int a = 0; a < 3; ++a)
      target[a] = given[3 * c + a] + 0.25 * (mean[a] / count - given[3 * c + a]);
    distance2_to_faces(m, cluster, c, target, q);
    CHECK(mco_distance2(position + 3 * c, q) < 1e-24);
    CHECK(distance2_to_faces(m, cluster, c, position + 3 * c, NULL) < 1e-24);
    moved += mco_distance2(position + 3 * c, given + 3 * c) > 1e-6;
  }
  return moved;
}

/* One round from the scattered start: as check_one_round says, all 16 inner
   vertices moved. */
static void test_relax_one_round(void) {
  uint32_t cluster[2 * G * G];
  mco_vec_u32 tris;
  mco_topology t;
  mco_cluster_input in;
  double position[3 * BLOCK_CLUSTERS], given[3 * BLOCK_CLUSTERS];
  mco_mesh m = blocks_12(cluster, &tris, &t, &in, position);
  CHECK(tris.size > 0);
  scatter(&m, cluster, position);
  memcpy(given, position, sizeof given);
  CHECK(mco_relax_on_clusters(&m, &t, cluster, BLOCK_CLUSTERS, tris.data, (uint32_t)(tris.size / 3),
                              1, 1, position) == MCO_OK);
  CHECK_EQ_U(check_one_round(&m, cluster, &tris, given, position), 16);
  free(tris.data);
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* The boundary clusters' vertices put far out (4 times as far from the
   grid's middle): the inner ring's targets fall outside their own
   clusters, over their neighbours' faces; each still goes to the nearest
   point of its own cluster's faces, and the far vertices stay. */
static void test_relax_target_outside_cluster(void) {
  uint32_t cluster[2 * G * G];
  mco_vec_u32 tris;
  mco_topology t;
  mco_cluster_input in;
  double position[3 * BLOCK_CLUSTERS], given[3 * BLOCK_CLUSTERS];
  mco_mesh m = blocks_12(cluster, &tris, &t, &in, position);
  for (uint32_t c = 0; c < BLOCK_CLUSTERS; ++c)
    if (!is_inner_block(c))
      for (int k = 0; k < 2; ++k) position[3 * c + k] = G / 2 + 4 * (position[3 * c + k] - G / 2);
  memcpy(given, position, sizeof given);
  CHECK(mco_relax_on_clusters(&m, &t, cluster, BLOCK_CLUSTERS, tris.data, (uint32_t)(tris.size / 3),
                              1, 1, position) == MCO_OK);
  CHECK(check_one_round(&m, cluster, &tris, given, position) >= 12);
  free(tris.data);
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* No round: the same bytes. */
static void test_relax_zero_rounds(void) {
  uint32_t cluster[2 * G * G];
  mco_vec_u32 tris;
  mco_topology t;
  mco_cluster_input in;
  double position[3 * BLOCK_CLUSTERS], given[3 * BLOCK_CLUSTERS];
  mco_mesh m = blocks_12(cluster, &tris, &t, &in, position);
  scatter(&m, cluster, position);
  memcpy(given, position, sizeof given);
  CHECK(mco_relax_on_clusters(&m, &t, cluster, BLOCK_CLUSTERS, tris.data, (uint32_t)(tris.size / 3),
                              0, 1, position) == MCO_OK);
  CHECK(!memcmp(position, given, sizeof given));
  free(tris.data);
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* Five rounds from the scattered start: the spread of the edge lengths
   falls, every vertex on its own cluster's faces, the boundary ones where
   they were. */
static void test_relax_evens_lengths(void) {
  uint32_t cluster[2 * G * G];
  mco_vec_u32 tris;
  mco_topology t;
  mco_cluster_input in;
  double position[3 * BLOCK_CLUSTERS], given[3 * BLOCK_CLUSTERS];
  mco_mesh m = blocks_12(cluster, &tris, &t, &in, position);
  scatter(&m, cluster, position);
  memcpy(given, position, sizeof given);
  double before = length_spread(&tris, position);
  CHECK(mco_relax_on_clusters(&m, &t, cluster, BLOCK_CLUSTERS, tris.data, (uint32_t)(tris.size / 3),
                              5, 1, position) == MCO_OK);
  double after = length_spread(&tris, position);
  CHECK(after < 0.8 * before);
  for (uint32_t c = 0; c < BLOCK_CLUSTERS; ++c) {
    CHECK(distance2_to_faces(&m, cluster, c, position + 3 * c, NULL) < 1e-24);
    if (!is_inner_block(c)) CHECK(!memcmp(position + 3 * c, given + 3 * c, 3 * sizeof(double)));
  }
  free(tris.data);
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* An icosphere of 1280 faces in 40 clusters, its dual, 3 rounds: each
   vertex on its own cluster's faces (the nearest face of the whole surface
   may be another cluster's), and moved. */
static void test_relax_on_sphere_stays_on_own_faces(void) {
  mco_mesh m = make_icosphere(3, 1);
  mco_topology t = make_topology(&m);
  mco_cluster_input in = make_cluster_input(&m, &t);
  uint32_t budget = 40, n = 0;
  uint32_t *cluster = cluster_hierarchically(&in, &budget, &n);
  double position[40 * 3], given[40 * 3];
  CHECK(mco_place_on_surface(&m, cluster, in.weight, n, NULL, 1, position) == MCO_OK);
  mco_vec_u32 tris;
  memset(&tris, 0, sizeof tris);
  mco_dual_defects d;
  CHECK(mco_dual_build(&m, &t, cluster, NULL, position, n, NULL, &tris, &d, NULL, NULL) == MCO_OK);
  memcpy(given, position, sizeof given);
  CHECK(mco_relax_on_clusters(&m, &t, cluster, n, tris.data, (uint32_t)(tris.size / 3), 3, 1,
                              position) == MCO_OK);
  uint32_t moved = 0;
  for (uint32_t c = 0; c < n; ++c) {
    CHECK(distance2_to_faces(&m, cluster, c, position + 3 * c, NULL) < 1e-24);
    moved += mco_distance2(position + 3 * c, given + 3 * c) > 1e-8;
  }
  CHECK(moved > n / 2);
  free(tris.data);
  free(cluster);
  free_cluster_input(&in);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* A triangle T and, at each of its corners, a long flat triangle whose
   centroid lies nearest that corner: clusters 0, 1 and 2 those three (they
   take T's corners), cluster 3 T (every vertex taken: it goes to the point
   of T nearest its centroid, the centroid), cluster 4 without faces (left
   as it was); all at distinct points. */
static void test_vertices_taken_and_empty(void) {
  const double p[] = {0,  0,  0, 1, 0,  0, 0, 1, 0, /* T */
                      -5, -1, 0, 5, -1, 0,          /* at corner 0 */
                      6,  -5, 0, 6, 5,  0,          /* at corner 1 */
                      -5, 2,  0, 5, 2,  0};         /* at corner 2 */
  const uint32_t f[] = {3, 0, 4, 1, 5, 6, 2, 8, 7, 0, 1, 2};
  mco_mesh m = make_mesh(p, 9, f, 4);
  const uint32_t cluster[4] = {0, 1, 2, 3};
  double weight[4], position[15];
  for (uint32_t k = 0; k < 4; ++k) weight[k] = face_area(&m, k);
  for (int k = 0; k < 15; ++k) position[k] = 99;
  CHECK(mco_place_at_vertices(&m, cluster, weight, 5, position) == MCO_OK);
  for (uint32_t c = 0; c < 3; ++c) /* cluster c at corner c of T */
    CHECK(mco_distance2(position + 3 * c, p + 3 * c) == 0);
  const double centroid[3] = {1.0 / 3, 1.0 / 3, 0};
  CHECK(mco_distance2(position + 9, centroid) < 1e-24);
  for (int k = 0; k < 3; ++k) CHECK(position[12 + k] == 99);
  mco_mesh_free(&m);
}

int main(void) {
  RUN(test_qem_flat_cluster_at_centroid);
  RUN(test_vertices_taken_and_empty);
  RUN(test_qem_cluster_across_fold);
  RUN(test_qem_box_corner);
  RUN(test_qem_falls_back_beyond_half_reach);
  RUN(test_qem_bound_on_sphere);
  RUN(test_apart_first_stays_others_move);
  RUN(test_apart_nothing_to_do);
  RUN(test_apart_signed_zero);
  RUN(test_relax_one_round);
  RUN(test_relax_target_outside_cluster);
  RUN(test_relax_zero_rounds);
  RUN(test_relax_evens_lengths);
  RUN(test_relax_on_sphere_stays_on_own_faces);
  FINISH();
}
