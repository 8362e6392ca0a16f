/*
 * Tests of mco_optimize (coarsen/optimize.c), the optimisation of the coarse
 * mesh at fixed n, each on a surface and a coarse mesh made for it (the
 * coarse vertices' clusters: the surface faces nearest each vertex):
 * - a coarse icosphere (42 vertices) with bad diagonals and jittered
 *   vertices on an icosphere of 1280 faces: vertex, face and edge counts
 *   kept, a consistently oriented manifold still, no triangle turned over
 *   against the surface of its clusters, every vertex on the surface, mean
 *   Q and the share of valence 6 raised;
 * - a coarse grid with bad diagonals and jittered vertices on a flat grid:
 *   the same (mean Q not lower), and the vertices of the output boundary
 *   still on the input's boundary;
 * - a coarse box (26 vertices) with its vertices pushed off the edges and
 *   corners, on a box of 6 x 6 cells a side, with the box's sharp edges:
 *   every corner's vertex goes exactly onto its corner and every edge's
 *   vertex onto its edge, and further rounds move them only along the edge
 *   (corners not at all); the same on a low three-sided pyramid, whose
 *   apex and ridges relaxation alone would not keep;
 * - a vertex whose neighbours' mean lies where its triangles would turn
 *   over (and half-way, where one would flatten) goes a quarter of the way:
 *   its move halved twice; none turns over;
 * - crowded vertices (one moved to a tenth of its edge from a neighbour, on
 *   a sphere; a boundary vertex moved next to a corner of a grid): the short
 *   edge collapsed and a long one split, n and the counts kept, the boundary
 *   on the boundary, no triangle below Q 0.5, the collapsed vertex's faces handed
 *   to another;
 * - zero rounds change nothing, not even with features; a cancel before the
 *   first round stops with MCO_ERROR_CANCELLED.
 */
#include "check.h"
#include "fixtures.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* face_vertex[f]: the coarse vertex nearest the centroid of surface face f
   (the first in index order on a tie). */
static uint32_t *nearest_vertices(const mco_mesh *surface, const mco_mesh *coarse) {
  uint32_t *fv = (uint32_t *)checked_calloc(surface->face_count, sizeof(uint32_t));
  for (uint32_t f = 0; f < surface->face_count; ++f) {
    double x[3], best = INFINITY;
    mco_face_centroid(surface, f, x);
    for (uint32_t v = 0; v < coarse->vertex_count; ++v) {
      double d = mco_distance2(x, coarse->positions + 3 * (size_t)v);
      if (d < best) best = d, fv[f] = v;
    }
  }
  return fv;
}

/* Each coarse vertex onto the nearest point of the surface. */
static void project_all(mco_mesh *coarse, const mco_mesh *surface) {
  for (uint32_t v = 0; v < coarse->vertex_count; ++v) {
    double q[3];
    distance2_to_faces(surface, NULL, 0, coarse->positions + 3 * (size_t)v, q);
    memcpy(coarse->positions + 3 * (size_t)v, q, sizeof q);
  }
}

/* The coarse triangles turned over against the surface: whose normal
   points against the area-weighted normal of the surface faces of its
   three vertices' clusters. */
static uint32_t turned_over(const mco_mesh *coarse, const mco_mesh *surface,
                            const uint32_t *face_vertex) {
  uint32_t count = 0;
  for (uint32_t t = 0; t < coarse->face_count; ++t) {
    const uint32_t *c = coarse->indices + 3 * (size_t)t;
    double n[3], sum[3] = {0, 0, 0};
    mco_triangle_normal(coarse->positions + 3 * (size_t)c[0], coarse->positions + 3 * (size_t)c[1],
                        coarse->positions + 3 * (size_t)c[2], n);
    for (uint32_t f = 0; f < surface->face_count; ++f) {
      if (face_vertex[f] != c[0] && face_vertex[f] != c[1] && face_vertex[f] != c[2]) continue;
      const uint32_t *s = surface->indices + 3 * (size_t)f;
      double m[3];
      mco_triangle_normal(surface->positions + 3 * (size_t)s[0],
                          surface->positions + 3 * (size_t)s[1],
                          surface->positions + 3 * (size_t)s[2], m);
      for (int k = 0; k < 3; ++k) sum[k] += m[k];
    }
    count += !(mco_dot3(n, sum) > 0);
  }
  return count;
}

/* The largest distance of a coarse vertex from the surface. */
static double farthest_from_surface(const mco_mesh *coarse, const mco_mesh *surface) {
  double worst = 0;
  for (uint32_t v = 0; v < coarse->vertex_count; ++v) {
    double d = distance2_to_faces(surface, NULL, 0, coarse->positions + 3 * (size_t)v, NULL);
    worst = d > worst ? d : worst;
  }
  return sqrt(worst);
}

/* Per vertex of m: 1 where it lies on an edge of one triangle. */
static uint8_t *boundary_of(const mco_mesh *m) {
  uint8_t *on = (uint8_t *)checked_calloc(m->vertex_count, 1);
  for (uint32_t t = 0; t < m->face_count; ++t)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = m->indices[3 * t + k], b = m->indices[3 * t + (k + 1) % 3], uses = 0;
      for (uint32_t s = 0; s < m->face_count; ++s)
        for (int j = 0; j < 3; ++j)
          uses += m->indices[3 * s + j] == b && m->indices[3 * s + (j + 1) % 3] == a;
      if (!uses) on[a] = on[b] = 1;
    }
  return on;
}

/* What every run keeps: the vertex count, the Euler characteristic and the
   vertices on the boundary (a collapse and a split move one vertex, off or
   onto the boundary: the faces' count may change by one with it), a
   consistently oriented manifold, no triangle turned over, the vertices
   on the surface. With no moves, the faces and edges as they were. */
static void check_kept(const mco_mesh *before, const mco_mesh *after, const mco_mesh *surface,
                       const uint32_t *face_vertex, uint32_t moves) {
  CHECK_EQ_U(after->vertex_count, before->vertex_count);
  uint32_t e_before = 0, e_after = 0;
  CHECK(edges_manifold(before, &e_before));
  CHECK(edges_manifold(after, &e_after));
  CHECK_EQ_I((int64_t)after->vertex_count - e_after + after->face_count,
             (int64_t)before->vertex_count - e_before + before->face_count);
  if (!moves) CHECK_EQ_U(after->face_count, before->face_count);
  uint8_t *on_before = boundary_of(before), *on_after = boundary_of(after);
  uint32_t count_before = 0, count_after = 0;
  for (uint32_t v = 0; v < before->vertex_count; ++v)
    count_before += on_before[v], count_after += on_after[v];
  CHECK_EQ_I((int64_t)count_before - count_after, (int64_t)after->face_count - before->face_count);
  free(on_before), free(on_after);
  CHECK_EQ_U(turned_over(after, surface, face_vertex), 0);
  CHECK(farthest_from_surface(after, surface) < 1e-12);
}

/* ---- a sphere ---- */

/* The coarse icosphere of 42 vertices on the icosphere of 1280 faces, with
   six edges flipped (valences 4 to 7 around them) and every vertex moved
   along the surface by up to 0.12 (edges are about 0.6 long). */
static mco_mesh bad_sphere(const mco_mesh *surface) {
  mco_mesh c = make_icosphere(1, 1);
  /* flip six edges that share no vertex */
  uint8_t *used = (uint8_t *)checked_calloc(c.vertex_count, 1);
  uint32_t flipped = 0;
  for (uint32_t t = 0; t < c.face_count && flipped < 6; t += 7) {
    uint32_t a = c.indices[3 * t], b = c.indices[3 * t + 1];
    uint32_t x = c.indices[3 * t + 2], y = MCO_NONE;
    for (uint32_t g = 0; g < c.face_count; ++g)
      for (int k = 0; k < 3; ++k)
        if (c.indices[3 * g + k] == b && c.indices[3 * g + (k + 1) % 3] == a)
          y = c.indices[3 * g + (k + 2) % 3];
    if (used[a] || used[b] || used[x] || y == MCO_NONE || used[y]) continue;
    if (flip_edge(&c, a, b)) used[a] = used[b] = used[x] = used[y] = 1, ++flipped;
  }
  free(used);
  uint64_t r = 0xa0761d6478bd642full;
  for (uint32_t v = 0; v < c.vertex_count; ++v)
    for (int k = 0; k < 3; ++k) c.positions[3 * v + k] += 0.07 * uniform_pm1(&r);
  project_all(&c, surface);
  return c;
}

static void test_sphere_quality_raised(void) {
  mco_mesh surface = make_icosphere(3, 1);
  mco_topology t = make_topology(&surface);
  mco_mesh coarse = bad_sphere(&surface), given = copy_mesh(&coarse);
  uint32_t *fv = nearest_vertices(&surface, &coarse);
  CHECK_EQ_U(turned_over(&coarse, &surface, fv), 0); /* the start is valid */
  double q_before = mean_q(&coarse), six_before = valence6_share(&coarse);
  CHECK(six_before < 0.6); /* 30 of 42 in the icosphere, fewer after the flips */
  uint32_t flips = 0, moves = 0, on[2] = {9, 9};
  CHECK(mco_optimize(&coarse, &surface, &t, fv, NULL, NULL, NULL, 3, NULL, NULL, &flips, &moves, on,
                     NULL) == MCO_OK);
  CHECK(flips >= 6);
  CHECK(on[0] == 0 && on[1] == 0);
  check_kept(&given, &coarse, &surface, fv, moves);
  CHECK(mean_q(&coarse) > q_before + 0.02);
  CHECK(valence6_share(&coarse) > six_before);
  free(fv);
  mco_mesh_free(&given);
  mco_mesh_free(&coarse);
  mco_topology_free(&t);
  mco_mesh_free(&surface);
}

/* ---- a flat grid with a boundary ---- */

/* Whether p lies on the boundary of [0, 6]^2 (in z = 0). */
static int on_square_boundary(const double *p) {
  return p[2] == 0 && (p[0] == 0 || p[0] == 6 || p[1] == 0 || p[1] == 6) && p[0] >= 0 &&
         p[0] <= 6 && p[1] >= 0 && p[1] <= 6;
}

/* A coarse grid of 4 x 4 cells over [0, 6]^2 on a jittered grid of 12 x 12
   cells: its inner vertices jittered by up to 0.35, its boundary vertices
   (not the corners) slid along the boundary by up to 0.3, three diagonals
   flipped. After 3 rounds: everything check_kept says, the boundary
   vertices still on the square's boundary, mean Q not lower. */
static void test_grid_boundary_stays(void) {
  mco_mesh surface = make_grid(12, 12, 6, 6);
  jitter_grid(&surface, 12, 12, 0.1, 21);
  mco_topology t = make_topology(&surface);
  mco_mesh coarse = make_grid(4, 4, 6, 6);
  uint64_t r = 77;
  for (uint32_t j = 0; j <= 4; ++j)
    for (uint32_t i = 0; i <= 4; ++i) {
      double *p = coarse.positions + 3 * (j * 5 + i);
      int bx = i == 0 || i == 4, by = j == 0 || j == 4;
      if (!bx && !by) p[0] += 0.35 * uniform_pm1(&r), p[1] += 0.35 * uniform_pm1(&r);
      if (bx && !by) p[1] += 0.3 * uniform_pm1(&r);
      if (by && !bx) p[0] += 0.3 * uniform_pm1(&r);
    }
  CHECK(flip_edge(&coarse, 6, 12));
  CHECK(flip_edge(&coarse, 8, 14));
  CHECK(flip_edge(&coarse, 16, 22));
  mco_mesh given = copy_mesh(&coarse);
  uint32_t *fv = nearest_vertices(&surface, &coarse);
  CHECK_EQ_U(turned_over(&coarse, &surface, fv), 0);
  uint8_t *boundary = (uint8_t *)checked_calloc(coarse.vertex_count, 1);
  for (uint32_t v = 0; v < coarse.vertex_count; ++v) {
    boundary[v] = on_square_boundary(coarse.positions + 3 * v);
    CHECK_EQ_I(boundary[v], v % 5 == 0 || v % 5 == 4 || v < 5 || v >= 20);
  }
  double q_before = mean_q(&coarse);
  uint32_t flips = 0, moves = 0, on[2];
  CHECK(mco_optimize(&coarse, &surface, &t, fv, NULL, NULL, NULL, 3, NULL, NULL, &flips, &moves, on,
                     NULL) == MCO_OK);
  check_kept(&given, &coarse, &surface, fv, moves);
  uint8_t *on_boundary = boundary_of(&coarse);
  for (uint32_t v = 0; v < coarse.vertex_count; ++v)
    if (on_boundary[v]) CHECK(on_square_boundary(coarse.positions + 3 * v));
  CHECK(mean_q(&coarse) >= q_before);
  free(on_boundary);
  free(boundary);
  free(fv);
  mco_mesh_free(&given);
  mco_mesh_free(&coarse);
  mco_topology_free(&t);
  mco_mesh_free(&surface);
}

/* ---- crowded vertices: collapses paired with splits ---- */

/* The coarse vertices that hold a face of the surface. */
static uint32_t vertices_holding_faces(const mco_mesh *surface, const mco_mesh *coarse,
                                       const uint32_t *face_vertex) {
  uint8_t *holds = (uint8_t *)checked_calloc(coarse->vertex_count, 1);
  uint32_t count = 0;
  for (uint32_t f = 0; f < surface->face_count; ++f) {
    CHECK(face_vertex[f] < coarse->vertex_count);
    if (face_vertex[f] < coarse->vertex_count && !holds[face_vertex[f]])
      holds[face_vertex[f]] = 1, ++count;
  }
  free(holds);
  return count;
}

/* A coarse icosphere of 162 vertices whose clusters are those of its
   vertices as made, with one vertex then moved to a tenth of its edge from
   a neighbour (the crowding of a crumpled input): one round collapses that
   edge and splits the longest one elsewhere; everything check_kept says,
   no triangle below Q 0.5, the collapsed vertex's faces handed on. */
static void test_crowded_vertex_moved(void) {
  mco_mesh surface = make_icosphere(4, 1);
  mco_topology t = make_topology(&surface);
  mco_mesh coarse = make_icosphere(2, 1);
  uint32_t *fv = nearest_vertices(&surface, &coarse);
  uint32_t a = coarse.indices[0], b = coarse.indices[1];
  double *pa = coarse.positions + 3 * (size_t)a, *pb = coarse.positions + 3 * (size_t)b;
  for (int k = 0; k < 3; ++k) pa[k] = pb[k] + 0.1 * (pa[k] - pb[k]);
  project_all(&coarse, &surface);
  mco_mesh given = copy_mesh(&coarse);
  CHECK_EQ_U(turned_over(&coarse, &surface, fv), 0);
  CHECK(smallest_q(&coarse) < 0.2);
  CHECK_EQ_U(vertices_holding_faces(&surface, &coarse, fv), coarse.vertex_count);
  uint32_t flips = 0, moves = 0, on[2], V = coarse.vertex_count;
  uint32_t *cluster_vertex = (uint32_t *)checked_calloc(V, sizeof(uint32_t));
  CHECK(mco_optimize(&coarse, &surface, &t, fv, NULL, NULL, NULL, 1, NULL, NULL, &flips, &moves, on,
                     cluster_vertex) == MCO_OK);
  CHECK(moves >= 1);
  check_kept(&given, &coarse, &surface, fv, moves);
  CHECK(smallest_q(&coarse) >= 0.5);
  /* each vertex's faces now with the vertex standing for them: a collapsed
     one's with a neighbour, the others' with themselves */
  uint32_t handed = 0;
  for (uint32_t v = 0; v < V; ++v) {
    CHECK(cluster_vertex[v] < V);
    handed += cluster_vertex[v] != v;
  }
  CHECK(handed >= 1 && handed <= moves);
  for (uint32_t f = 0; f < surface.face_count; ++f) fv[f] = cluster_vertex[fv[f]];
  uint32_t holding = vertices_holding_faces(&surface, &coarse, fv);
  CHECK(holding < V && holding + moves >= V);
  free(cluster_vertex);
  free(fv);
  mco_mesh_free(&given);
  mco_mesh_free(&coarse);
  mco_topology_free(&t);
  mco_mesh_free(&surface);
}

/* A coarse grid of 4 x 4 cells over [0, 6]^2 whose second boundary vertex
   is moved to 0.2 from the corner, and two on the far side apart (their
   edges to the middle one 2.1 long): the short boundary edge collapses into
   the corner and a long boundary edge of the far side splits; every
   boundary vertex on the square's boundary still, the worst Q raised above
   0.5. */
static void test_crowded_boundary_vertex(void) {
  mco_mesh surface = make_grid(12, 12, 6, 6);
  mco_topology t = make_topology(&surface);
  mco_mesh coarse = make_grid(4, 4, 6, 6);
  uint32_t *fv = nearest_vertices(&surface, &coarse);
  CHECK(coarse.positions[3] == 1.5 && coarse.positions[4] == 0);
  coarse.positions[3] = 0.2;
  CHECK(coarse.positions[3 * 21] == 1.5 && coarse.positions[3 * 23] == 4.5);
  coarse.positions[3 * 21] = 0.9, coarse.positions[3 * 23] = 5.1;
  mco_mesh given = copy_mesh(&coarse);
  CHECK_EQ_U(turned_over(&coarse, &surface, fv), 0);
  CHECK(smallest_q(&coarse) < 0.2);
  uint32_t flips = 0, moves = 0, on[2];
  CHECK(mco_optimize(&coarse, &surface, &t, fv, NULL, NULL, NULL, 1, NULL, NULL, &flips, &moves, on,
                     NULL) == MCO_OK);
  CHECK(moves >= 1);
  check_kept(&given, &coarse, &surface, fv, moves);
  uint8_t *on_boundary = boundary_of(&coarse);
  for (uint32_t v = 0; v < coarse.vertex_count; ++v)
    if (on_boundary[v]) CHECK(on_square_boundary(coarse.positions + 3 * v));
  free(on_boundary);
  CHECK(smallest_q(&coarse) >= 0.5);
  free(fv);
  mco_mesh_free(&given);
  mco_mesh_free(&coarse);
  mco_topology_free(&t);
  mco_mesh_free(&surface);
}

/* ---- a box with its sharp edges ---- */

/* How many coordinates of p are +-1 (exactly). */
static int unit_coordinates(const double *p) {
  return (fabs(p[0]) == 1) + (fabs(p[1]) == 1) + (fabs(p[2]) == 1);
}

/* The box of 2 x 2 cells a side (8 corner, 12 edge and 6 face vertices),
   each vertex pushed onto one of its sides, off its edge or corner:
   (x, y, z) with x = +-1 kept, the next coordinate that is +-1 scaled by
   0.85 (corner) or 0.8 (edge), a 0 made 0.1. */
static void push_off(mco_mesh *c) {
  for (uint32_t v = 0; v < c->vertex_count; ++v) {
    double *p = c->positions + 3 * v;
    int kept = -1;
    int corner = unit_coordinates(p) == 3;
    for (int k = 0; k < 3; ++k) {
      if (fabs(p[k]) == 1 && kept < 0) {
        kept = k;
        continue;
      }
      if (fabs(p[k]) == 1)
        p[k] *= corner ? 0.85 : 0.8;
      else
        p[k] = 0.1;
    }
  }
}

typedef struct box_case {
  mco_mesh surface, given, coarse;
  mco_topology t;
  uint32_t *fv;
  mco_features features;
  mco_feature_segments_of segments;
} box_case;

static void make_box_case(box_case *b) {
  b->surface = make_box(6);
  b->t = make_topology(&b->surface);
  b->given = make_box(2);
  /* the clusters of the vertices where they belong: corners, edges, sides */
  b->fv = nearest_vertices(&b->surface, &b->given);
  push_off(&b->given);
  b->coarse = copy_mesh(&b->given);
  CHECK(mco_features_find(&b->surface, &b->t, 40, 0.1, 0.5, 0, &b->features) == MCO_OK);
  CHECK_EQ_U(b->features.sharp_edges, 12 * 6);
  CHECK_EQ_U(b->features.corners, 8);
  CHECK(mco_feature_segments(&b->surface, &b->t, &b->features, b->fv, b->given.vertex_count,
                             &b->segments) == MCO_OK);
}

static void free_box_case(box_case *b) {
  mco_feature_segments_free(&b->segments);
  mco_features_free(&b->features);
  free(b->fv);
  mco_mesh_free(&b->coarse);
  mco_mesh_free(&b->given);
  mco_topology_free(&b->t);
  mco_mesh_free(&b->surface);
}

/* The original (unpushed) box vertex v of make_box(2), into p. */
static void box_vertex(uint32_t v, double *p) {
  mco_mesh m = make_box(2);
  memcpy(p, m.positions + 3 * v, 3 * sizeof(double));
  mco_mesh_free(&m);
}

/* Corners exactly on their corners, edge vertices on their own edge (the
   two coordinates +-1 of the original, the third within its cluster's
   stretch, |t| <= 0.5), side vertices on their side. */
static void check_on_features(const mco_mesh *coarse) {
  for (uint32_t v = 0; v < coarse->vertex_count; ++v) {
    double o[3];
    box_vertex(v, o);
    const double *p = coarse->positions + 3 * v;
    int kind = unit_coordinates(o);
    if (kind == 3) CHECK(!memcmp(p, o, sizeof o));
    for (int k = 0; k < 3; ++k) {
      if (fabs(o[k]) == 1) CHECK(p[k] == o[k]);
      if (kind == 2 && o[k] == 0) CHECK(fabs(p[k]) <= 0.5);
    }
  }
}

static void test_box_vertices_onto_features(void) {
  box_case b;
  make_box_case(&b);
  CHECK_EQ_U(turned_over(&b.coarse, &b.surface, b.fv), 0);
  uint32_t flips = 0, moves = 0, on[2] = {0, 0};
  CHECK(mco_optimize(&b.coarse, &b.surface, &b.t, b.fv, NULL, &b.features, &b.segments, 1, NULL,
                     NULL, &flips, &moves, on, NULL) == MCO_OK);
  CHECK_EQ_U(on[0], 12); /* edge vertices onto their edges */
  CHECK_EQ_U(on[1], 8);  /* corners onto their corners */
  check_kept(&b.given, &b.coarse, &b.surface, b.fv, moves);
  check_on_features(&b.coarse);
  /* two rounds more: still on them, edge vertices moved along their edge
     only, corners not at all */
  mco_mesh one = copy_mesh(&b.coarse);
  CHECK(mco_optimize(&b.coarse, &b.surface, &b.t, b.fv, NULL, &b.features, &b.segments, 2, NULL,
                     NULL, &flips, &moves, on, NULL) == MCO_OK);
  check_kept(&one, &b.coarse, &b.surface, b.fv, moves);
  check_on_features(&b.coarse);
  for (uint32_t v = 0; v < b.coarse.vertex_count; ++v) {
    const double *p = b.coarse.positions + 3 * v, *q = one.positions + 3 * v;
    int kind = unit_coordinates(q);
    if (kind == 3) CHECK(!memcmp(p, q, 3 * sizeof(double)));
    if (kind == 2)
      for (int k = 0; k < 3; ++k)
        if (fabs(q[k]) == 1) CHECK(p[k] == q[k]);
  }
  mco_mesh_free(&one);
  free_box_case(&b);
}

/* ---- a low three-sided pyramid: a corner and ridges not steep enough
   to hold a vertex without the features ---- */

/* The height of the pyramid at (x, y): -tan(30 degrees) times the largest
   of d . (x, y) over the directions d at 0, 120 and 240 degrees. Its three
   facets tilt 30 degrees from +z (51 degrees between their normals); its
   ridges run from the apex at the origin along 60, 180 and 300 degrees. */
static double pyramid_z(double x, double y) {
  double best = -INFINITY;
  for (int k = 0; k < 3; ++k) {
    double a = 2 * MCO_PI * k / 3, d = cos(a) * x + sin(a) * y;
    best = d > best ? d : best;
  }
  return -tan(MCO_PI / 6) * best;
}

static void set_polar(double *p, double r, double degrees) {
  p[0] = r * cos(degrees * MCO_PI / 180), p[1] = r * sin(degrees * MCO_PI / 180);
  p[2] = pyramid_z(p[0], p[1]);
}

/* Appends triangle a b c, turned to face +z. */
static void add_up(mco_mesh *m, uint32_t *count, uint32_t a, uint32_t b, uint32_t c) {
  double n[3];
  mco_triangle_normal(m->positions + 3 * (size_t)a, m->positions + 3 * (size_t)b,
                      m->positions + 3 * (size_t)c, n);
  uint32_t *t = m->indices + 3 * (size_t)(*count)++;
  t[0] = a, t[1] = n[2] > 0 ? b : c, t[2] = n[2] > 0 ? c : b;
}

/* A polar mesh of the pyramid: the apex, `rings` rings of `steps` vertices
   (radius 3 k / rings, angles 360 / steps apart, starting at 0), fans
   between them. With steps a multiple of 6 its edges follow the ridges. */
static mco_mesh polar_pyramid(uint32_t rings, uint32_t steps, double turn) {
  mco_mesh m;
  if (mco_mesh_alloc(&m, 1 + rings * steps, steps * (2 * rings - 1)) != MCO_OK) abort();
  set_polar(m.positions, 0, 0);
  for (uint32_t k = 1; k <= rings; ++k)
    for (uint32_t i = 0; i < steps; ++i)
      set_polar(m.positions + 3 * (1 + (k - 1) * steps + i), 3.0 * k / rings,
                360.0 * i / steps + (k < rings ? turn : 0));
  uint32_t count = 0;
  for (uint32_t i = 0; i < steps; ++i) add_up(&m, &count, 0, 1 + i, 1 + (i + 1) % steps);
  for (uint32_t k = 1; k < rings; ++k)
    for (uint32_t i = 0; i < steps; ++i) {
      uint32_t a = 1 + (k - 1) * steps + i, b = 1 + (k - 1) * steps + (i + 1) % steps;
      add_up(&m, &count, a, a + steps, b + steps);
      add_up(&m, &count, a, b + steps, b);
    }
  return m;
}

/* The surface: 12 rings of 24 (ridges on its edges). The coarse mesh: the
   apex and 2 rings of 6 (the inner ring's vertices at 0, 60, ..., 300
   degrees: on a facet's middle or on a ridge), its clusters the surface
   faces nearest; then the apex moved onto a facet and the inner ring turned
   by 10 degrees (off the ridges). With the features, the apex's vertex goes
   back onto the corner and stays there, the ridge vertices (inner, and
   outer on the boundary) go onto their ridges and stay on them. Without the features relaxation
   would move them (the facets are within 32 degrees of their mean normal). */
static void test_pyramid_corner_and_ridges(void) {
  mco_mesh surface = polar_pyramid(12, 24, 0);
  mco_topology t = make_topology(&surface);
  mco_features features;
  CHECK(mco_features_find(&surface, &t, 40, 0.1, 0.5, 0, &features) == MCO_OK);
  CHECK_EQ_U(features.sharp_edges, 3 * 12);
  CHECK(features.corners == 1 && features.corner[0]);
  mco_mesh coarse = polar_pyramid(2, 6, 0);
  uint32_t *fv = nearest_vertices(&surface, &coarse);
  mco_mesh_free(&coarse);
  coarse = polar_pyramid(2, 6, 10);
  set_polar(coarse.positions, 0.3, 20); /* the apex off its corner */
  mco_feature_segments_of segments;
  CHECK(mco_feature_segments(&surface, &t, &features, fv, coarse.vertex_count, &segments) ==
        MCO_OK);
  CHECK_EQ_U(turned_over(&coarse, &surface, fv), 0);
  mco_mesh given = copy_mesh(&coarse);
  uint32_t flips = 0, moves = 0, on[2] = {0, 0};
  for (int pass = 0; pass < 2; ++pass) {
    CHECK(mco_optimize(&coarse, &surface, &t, fv, NULL, &features, &segments, 3, NULL, NULL, &flips,
                       &moves, on, NULL) == MCO_OK);
    /* onto the sharp edges: the 3 inner and the 3 outer ridge vertices */
    if (pass == 0) CHECK(on[0] == 6 && on[1] == 1);
    check_kept(&given, &coarse, &surface, fv, moves);
    CHECK(!memcmp(coarse.positions, surface.positions, 3 * sizeof(double))); /* the apex */
    for (uint32_t i = 1; i < 12; i += 2) { /* 60, 180, 300 degrees: on their ridges */
      const double *p = coarse.positions + 3 * (1 + i);
      double a = MCO_PI / 3 * (i % 6);
      CHECK(fabs(p[0] * sin(a) - p[1] * cos(a)) < 1e-12);
      CHECK(p[0] * cos(a) + p[1] * sin(a) > 0);
    }
  }
  mco_feature_segments_free(&segments);
  mco_features_free(&features);
  free(fv);
  mco_mesh_free(&given);
  mco_mesh_free(&coarse);
  mco_topology_free(&t);
  mco_mesh_free(&surface);
}

/* ---- a move that would turn triangles over ---- */

/* A fan of 5 triangles around v = (0, 0) on a flat grid: its neighbours
   (0.1, -0.2), (0.1, 0.2), (0.5, 3), (-0.2, 0), (0.5, -3) have their mean
   at (0.2, 0), beyond the edge from the first to the second: moving v there
   would turn two triangles over, half-way (0.1, 0) would flatten one to
   nothing. v (the first vertex relaxed) goes a quarter of the way at most
   (the move halved twice), and not where the worst Q of its needles would
   drop (here it stays). Nothing turns over (the fan's boundary vertices
   then move onto the grid's boundary). */
static void test_no_fold_from_relaxation(void) {
  mco_mesh surface = make_grid(6, 14, 3, 7);
  for (uint32_t v = 0; v < surface.vertex_count; ++v)
    surface.positions[3 * v] -= 1.5, surface.positions[3 * v + 1] -= 3.5;
  mco_topology t = make_topology(&surface);
  const double P[] = {0, 0, 0, 0.1, -0.2, 0, 0.1, 0.2, 0, 0.5, 3, 0, -0.2, 0, 0, 0.5, -3, 0};
  const uint32_t T[] = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5, 0, 5, 1};
  mco_mesh coarse = make_mesh(P, 6, T, 5), given = copy_mesh(&coarse);
  uint32_t *fv = nearest_vertices(&surface, &coarse);
  CHECK_EQ_U(turned_over(&coarse, &surface, fv), 0);
  uint32_t flips = 0, moves = 0, on[2];
  CHECK(mco_optimize(&coarse, &surface, &t, fv, NULL, NULL, NULL, 1, NULL, NULL, &flips, &moves, on,
                     NULL) == MCO_OK);
  check_kept(&given, &coarse, &surface, fv, moves);
  const double origin[3] = {0, 0, 0};
  CHECK(mco_distance2(coarse.positions, origin) <= 0.05 * 0.05 * (1 + 1e-9));
  CHECK(smallest_q(&coarse) >= smallest_q(&given));
  free(fv);
  mco_mesh_free(&given);
  mco_mesh_free(&coarse);
  mco_topology_free(&t);
  mco_mesh_free(&surface);
}

/* ---- zero rounds, cancel ---- */

static int cancel_now(void *user, double done) {
  ++*(int *)user;
  return done == 0; /* before the first round */
}

/* Zero rounds: the same bytes, no flip, nothing put on the features (with
   features given). A cancel asked before the first round: cancelled, and
   (without features) nothing changed. */
static void test_zero_rounds_and_cancel(void) {
  box_case b;
  make_box_case(&b);
  uint32_t flips = 9, moves = 0, on[2] = {9, 9};
  CHECK(mco_optimize(&b.coarse, &b.surface, &b.t, b.fv, NULL, &b.features, &b.segments, 0, NULL,
                     NULL, &flips, &moves, on, NULL) == MCO_OK);
  CHECK(flips == 0 && on[0] == 0 && on[1] == 0);
  CHECK(!memcmp(b.coarse.positions, b.given.positions, 24 * b.given.vertex_count));
  CHECK(!memcmp(b.coarse.indices, b.given.indices, 12 * b.given.face_count));
  int asked = 0;
  CHECK(mco_optimize(&b.coarse, &b.surface, &b.t, b.fv, NULL, NULL, NULL, 3, cancel_now, &asked,
                     &flips, &moves, on, NULL) == MCO_ERROR_CANCELLED);
  CHECK_EQ_I(asked, 1);
  CHECK(!memcmp(b.coarse.positions, b.given.positions, 24 * b.given.vertex_count));
  CHECK(!memcmp(b.coarse.indices, b.given.indices, 12 * b.given.face_count));
  free_box_case(&b);
}

int main(void) {
  RUN(test_sphere_quality_raised);
  RUN(test_grid_boundary_stays);
  RUN(test_crowded_vertex_moved);
  RUN(test_crowded_boundary_vertex);
  RUN(test_box_vertices_onto_features);
  RUN(test_pyramid_corner_and_ridges);
  RUN(test_no_fold_from_relaxation);
  RUN(test_zero_rounds_and_cancel);
  FINISH();
}
