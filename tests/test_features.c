/*
 * Tests of mco_features_find (coarsen/features.c), the sharp edges and corners
 * of the input: on a box of 3 x 3 cells a side exactly the half-edges of
 * its 12 edges are sharp (both of each pair) and its 8 corners marked,
 * also at a scale; a flat grid, a cylinder and an icosphere have none at 40
 * degrees; a fold of 60 degrees is sharp at 55 and not at 65 (so is a
 * cylinder's 15 degrees at 10 and 20); a network of sharp edges shorter
 * than min_length is dropped and a longer one kept whole, whatever the
 * length of its single chains; a bump smaller than `scale` has no sharp
 * edge at that scale; a closed crease (a plate's rim above a sloping
 * skirt) has a corner at each of its four 90-degree turns and nowhere else,
 * also where the walk along it starts at one of them.
 */
#include "check.h"
#include "fixtures.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The half-edges of m, its two ends. */
static void ends_of(const mco_mesh *m, uint32_t h, const double **a, const double **b) {
  *a = m->positions + 3 * (size_t)m->indices[h];
  *b = m->positions + 3 * (size_t)m->indices[h - h % 3 + (h % 3 + 1) % 3];
}

/* How many coordinates of p are +-1 (a box vertex on 3, an edge point 2). */
static int on_box_faces(const double *p) {
  int k = 0;
  for (int i = 0; i < 3; ++i) k += fabs(fabs(p[i]) - 1) < 1e-12;
  return k;
}

/* The box: sharp exactly where both ends of a half-edge lie on one edge of
   the box (two coordinates +-1 shared), corners where three are +-1. */
static void check_box(const mco_mesh *m, const mco_topology *t, const mco_features *f) {
  uint32_t sharp_halfedges = 0;
  for (uint32_t h = 0; h < 3 * m->face_count; ++h) {
    const double *a, *b;
    ends_of(m, h, &a, &b);
    int shared = 0;
    for (int i = 0; i < 3; ++i) shared += fabs(fabs(a[i]) - 1) < 1e-12 && a[i] == b[i];
    int on_edge = shared >= 2;
    CHECK_EQ_I(f->sharp[h], on_edge);
    CHECK(t->opposite[h] != MCO_NONE && f->sharp[h] == f->sharp[t->opposite[h]]);
    sharp_halfedges += f->sharp[h];
  }
  CHECK_EQ_U(sharp_halfedges, 2 * 12 * 3);
  CHECK_EQ_U(f->sharp_edges, 12 * 3);
  uint32_t corners = 0;
  for (uint32_t v = 0; v < m->vertex_count; ++v) {
    int corner = on_box_faces(m->positions + 3 * (size_t)v) == 3;
    CHECK_EQ_I(f->corner[v], corner);
    corners += corner;
  }
  CHECK_EQ_U(corners, 8);
  CHECK_EQ_U(f->corners, 8);
}

/* The box's 12 edges and 8 corners, without and with a scale (the faces
   within 0.5 of an edge on each side still meet at 90 degrees). */
static void test_box_edges_and_corners(void) {
  mco_mesh m = make_box(3);
  mco_topology t = make_topology(&m);
  mco_features f;
  CHECK(mco_features_find(&m, &t, 40, 1, 0.5, 0, &f) == MCO_OK);
  check_box(&m, &t, &f);
  mco_features_free(&f);
  CHECK(mco_features_find(&m, &t, 40, 1, 0.5, 0.5, &f) == MCO_OK);
  check_box(&m, &t, &f);
  mco_features_free(&f);
  /* 89 degrees: still all of them; 91: none (the box's faces meet at 90) */
  CHECK(mco_features_find(&m, &t, 89, 1, 0.5, 0, &f) == MCO_OK);
  check_box(&m, &t, &f);
  mco_features_free(&f);
  CHECK(mco_features_find(&m, &t, 91, 1, 0.5, 0, &f) == MCO_OK);
  CHECK_EQ_U(f.sharp_edges, 0);
  CHECK_EQ_U(f.corners, 0);
  mco_features_free(&f);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

static uint32_t count_sharp(const mco_mesh *m, const mco_features *f) {
  uint32_t n = 0;
  for (uint32_t h = 0; h < 3 * m->face_count; ++h) n += f->sharp[h];
  return n;
}
static uint32_t count_corners(const mco_mesh *m, const mco_features *f) {
  uint32_t n = 0;
  for (uint32_t v = 0; v < m->vertex_count; ++v) n += f->corner[v];
  return n;
}

/* Nothing sharp at 40 degrees on a flat grid, an open cylinder of 24
   segments (15 degrees between neighbouring normals) and an icosphere. */
static void test_flat_and_smooth_have_none(void) {
  mco_mesh meshes[3] = {make_grid(6, 6, 3, 3), make_cylinder(24, 6, 1, 2), make_icosphere(2, 1)};
  for (int i = 0; i < 3; ++i) {
    mco_topology t = make_topology(&meshes[i]);
    mco_features f;
    CHECK(mco_features_find(&meshes[i], &t, 40, 0, 0.5, 0, &f) == MCO_OK);
    CHECK_EQ_U(count_sharp(&meshes[i], &f), 0);
    CHECK_EQ_U(count_corners(&meshes[i], &f), 0);
    CHECK(f.sharp_edges == 0 && f.corners == 0);
    mco_features_free(&f);
    mco_topology_free(&t);
    mco_mesh_free(&meshes[i]);
  }
}

/* The cylinder's 15 degrees: at 10 every vertical edge between two rings
   (24 x 6) is sharp, and none of the others; at 20 none. */
static void test_cylinder_threshold(void) {
  mco_mesh m = make_cylinder(24, 6, 1, 2);
  mco_topology t = make_topology(&m);
  mco_features f;
  CHECK(mco_features_find(&m, &t, 10, 0, 0.5, 0, &f) == MCO_OK);
  CHECK_EQ_U(f.sharp_edges, 24 * 6);
  for (uint32_t h = 0; h < 3 * m.face_count; ++h) {
    const double *a, *b;
    ends_of(&m, h, &a, &b);
    int vertical = a[0] == b[0] && a[1] == b[1];
    CHECK_EQ_I(f.sharp[h], vertical);
  }
  mco_features_free(&f);
  CHECK(mco_features_find(&m, &t, 20, 0, 0.5, 0, &f) == MCO_OK);
  CHECK_EQ_U(f.sharp_edges, 0);
  mco_features_free(&f);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* A grid of 8 x ny cells over [-1, 1] x [0, length], folded along x = 0
   so that the normals of its two halves differ by `degrees`, moved by dx
   along x. The fold's edges are the ny grid edges at x = 0. */
static void add_fold(mco_mesh *out, uint32_t ny, double length, double degrees, double dx) {
  mco_mesh m = make_grid(8, ny, 2, length);
  double s = tan(degrees * MCO_PI / 360);
  for (uint32_t v = 0; v < m.vertex_count; ++v) {
    double *p = m.positions + 3 * (size_t)v;
    p[0] -= 1;
    p[2] = -s * fabs(p[0]);
  }
  const double shift[3] = {dx, 0, 0};
  append_mesh(out, &m, shift); /* a component of its own */
  mco_mesh_free(&m);
}

/* The half-edges on the fold of the component moved by dx: both ends at
   x = dx. */
static int on_fold(const mco_mesh *m, uint32_t h, double dx) {
  const double *a, *b;
  ends_of(m, h, &a, &b);
  return fabs(a[0] - dx) < 1e-12 && fabs(b[0] - dx) < 1e-12;
}

/* A fold of 60 degrees: sharp at 55 (exactly its 6 edges, no corner), not
   at 65. */
static void test_fold_threshold(void) {
  mco_mesh m;
  memset(&m, 0, sizeof m);
  add_fold(&m, 6, 3, 60, 0);
  mco_topology t = make_topology(&m);
  mco_features f;
  CHECK(mco_features_find(&m, &t, 55, 0, 0.5, 0, &f) == MCO_OK);
  CHECK_EQ_U(f.sharp_edges, 6);
  for (uint32_t h = 0; h < 3 * m.face_count; ++h) CHECK_EQ_I(f.sharp[h], on_fold(&m, h, 0));
  CHECK_EQ_U(f.corners, 0);
  mco_features_free(&f);
  CHECK(mco_features_find(&m, &t, 65, 0, 0.5, 0, &f) == MCO_OK);
  CHECK_EQ_U(f.sharp_edges, 0);
  CHECK_EQ_U(count_sharp(&m, &f), 0);
  mco_features_free(&f);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* Two folds in two components, 1 and 3 long: with min_length 2 the short
   one is dropped and the long one kept; with 0.5 both stay; with 4 none. */
static void test_short_networks_dropped(void) {
  mco_mesh m;
  memset(&m, 0, sizeof m);
  add_fold(&m, 2, 1, 60, 0);
  add_fold(&m, 6, 3, 60, 5);
  mco_topology t = make_topology(&m);
  CHECK_EQ_U(t.component_count, 2);
  const double limits[3] = {2, 0.5, 4};
  for (int i = 0; i < 3; ++i) {
    mco_features f;
    CHECK(mco_features_find(&m, &t, 40, limits[i], 0.5, 0, &f) == MCO_OK);
    int keep_short = limits[i] < 1, keep_long = limits[i] < 3;
    CHECK_EQ_U(f.sharp_edges, 2 * keep_short + 6 * keep_long);
    for (uint32_t h = 0; h < 3 * m.face_count; ++h)
      CHECK_EQ_I(f.sharp[h], (keep_short && on_fold(&m, h, 0)) || (keep_long && on_fold(&m, h, 5)));
    mco_features_free(&f);
  }
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* The box's edges form one network 24 long, of chains 2 long (corner to
   corner): min_length 3 keeps them all (the length is the network's, as
   docs/method.md says, not each chain's), 25 drops them all, corners
   included. */
static void test_box_network_length(void) {
  mco_mesh m = make_box(3);
  mco_topology t = make_topology(&m);
  mco_features f;
  CHECK(mco_features_find(&m, &t, 40, 3, 0.5, 0, &f) == MCO_OK);
  check_box(&m, &t, &f);
  mco_features_free(&f);
  CHECK(mco_features_find(&m, &t, 40, 25, 0.5, 0, &f) == MCO_OK);
  CHECK_EQ_U(f.sharp_edges, 0);
  CHECK_EQ_U(count_sharp(&m, &f), 0);
  CHECK_EQ_U(f.corners, 0);
  CHECK_EQ_U(count_corners(&m, &f), 0);
  mco_features_free(&f);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* A flat grid of 8 x 8 cells 0.5 wide with its middle vertex raised by
   0.5: the edges around the bump meet at more than 40 degrees (sharp
   without a scale); at scale 1.5 the faces on either side of each are
   mostly flat, and none stays. */
static void test_bump_below_scale(void) {
  mco_mesh m = make_grid(8, 8, 4, 4);
  m.positions[3 * (4 * 9 + 4) + 2] = 0.5;
  mco_topology t = make_topology(&m);
  mco_features f;
  CHECK(mco_features_find(&m, &t, 40, 0, 0.5, 0, &f) == MCO_OK);
  CHECK(f.sharp_edges > 0);
  for (uint32_t h = 0; h < 3 * m.face_count; ++h) {
    /* only edges of the bump's faces (a corner or both ends near it) */
    const double *a, *b;
    ends_of(&m, h, &a, &b);
    if (f.sharp[h])
      CHECK(fabs(a[0] - 2) <= 0.5 && fabs(a[1] - 2) <= 0.5 && fabs(b[0] - 2) <= 0.5 &&
            fabs(b[1] - 2) <= 0.5);
  }
  mco_features_free(&f);
  CHECK(mco_features_find(&m, &t, 40, 0, 0.5, 1.5, &f) == MCO_OK);
  CHECK_EQ_U(f.sharp_edges, 0);
  CHECK_EQ_U(count_sharp(&m, &f), 0);
  CHECK_EQ_U(f.corners, 0);
  mco_features_free(&f);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* Appends triangle a b c to m (room made by the caller), turned so that
   its normal has a positive component along `up`. */
static void add_facing(mco_mesh *m, uint32_t *count, uint32_t a, uint32_t b, uint32_t c,
                       const double *up) {
  double n[3];
  mco_triangle_normal(m->positions + 3 * (size_t)a, m->positions + 3 * (size_t)b,
                      m->positions + 3 * (size_t)c, n);
  uint32_t *t = m->indices + 3 * (size_t)(*count)++;
  t[0] = a, t[1] = mco_dot3(n, up) > 0 ? b : c, t[2] = mco_dot3(n, up) > 0 ? c : b;
}

/* A square plate [-1, 1]^2 in z = 0 of 4 x 4 cells with a skirt sloping
   down at 45 degrees, 0.5 out: a strip along each side and a fan of 6
   triangles (a quarter cone around the plate's corner) at each corner.
   The plate's rim is one closed crease of 45 degrees; all other edges bend
   by 11 degrees at most. The crease turns by 90 degrees at the plate's
   four corners, and runs straight between them. */
static mco_mesh plate_with_skirt(void) {
  enum { N = 4, K = 6 };
  mco_mesh m;
  uint32_t V = (N + 1) * (N + 1) + 4 * (N + 1) + 4 * (K - 1), F = 2 * N * N + 4 * 2 * N + 4 * K;
  if (mco_mesh_alloc(&m, V, F) != MCO_OK) abort();
  mco_mesh plate = make_grid(N, N, 2, 2);
  for (uint32_t v = 0; v < plate.vertex_count; ++v)
    for (int k = 0; k < 3; ++k) m.positions[3 * v + k] = plate.positions[3 * v + k] - (k < 2);
  memcpy(m.indices, plate.indices, sizeof(uint32_t) * 3 * plate.face_count);
  uint32_t count = plate.face_count, next = plate.vertex_count;
  mco_mesh_free(&plate);
  /* the rim counter-clockwise from (-1, -1): side s runs from start[s] by
     step[s] with the outside towards out[s] */
  const double out[4][2] = {{0, -1}, {1, 0}, {0, 1}, {-1, 0}};
  const uint32_t start[4] = {0, N, (N + 1) * (N + 1) - 1, N * (N + 1)};
  const int32_t step[4] = {1, N + 1, -1, -(int32_t)(N + 1)};
  uint32_t outer[4][N + 1];
  for (int s = 0; s < 4; ++s) {
    const double up[3] = {out[s][0], out[s][1], 1};
    for (uint32_t i = 0; i <= N; ++i) {
      uint32_t b = (uint32_t)((int32_t)start[s] + step[s] * (int32_t)i);
      double *p = m.positions + 3 * (size_t)next;
      const double *q = m.positions + 3 * (size_t)b;
      p[0] = q[0] + 0.5 * out[s][0], p[1] = q[1] + 0.5 * out[s][1], p[2] = -0.5;
      outer[s][i] = next++;
    }
    for (uint32_t i = 0; i < N; ++i) {
      uint32_t b0 = (uint32_t)((int32_t)start[s] + step[s] * (int32_t)i),
               b1 = (uint32_t)((int32_t)b0 + step[s]);
      add_facing(&m, &count, b0, outer[s][i], outer[s][i + 1], up);
      add_facing(&m, &count, b0, outer[s][i + 1], b1, up);
    }
  }
  for (int s = 0; s < 4; ++s) {
    /* the corner at the end of side s, between out[s] and out[s + 1] */
    int t = (s + 1) % 4;
    uint32_t corner = start[t];
    const double *q = m.positions + 3 * (size_t)corner;
    uint32_t arc[K + 1];
    arc[0] = outer[s][N], arc[K] = outer[t][0];
    for (int k = 1; k < K; ++k) {
      double a = MCO_PI / 2 * k / K, *p = m.positions + 3 * (size_t)next;
      for (int j = 0; j < 2; ++j) p[j] = q[j] + 0.5 * (cos(a) * out[s][j] + sin(a) * out[t][j]);
      p[2] = -0.5;
      arc[k] = next++;
    }
    for (int k = 0; k < K; ++k) {
      double a = MCO_PI / 2 * (k + 0.5) / K;
      const double up[3] = {cos(a) * out[s][0] + sin(a) * out[t][0],
                            cos(a) * out[s][1] + sin(a) * out[t][1], 1};
      add_facing(&m, &count, corner, arc[k], arc[k + 1], up);
    }
  }
  if (count != F || next != V) abort();
  return m;
}

/* Swaps the numbers of vertices a and b (positions and faces). */
static void swap_vertices(mco_mesh *m, uint32_t a, uint32_t b) {
  for (int k = 0; k < 3; ++k) {
    double x = m->positions[3 * (size_t)a + k];
    m->positions[3 * (size_t)a + k] = m->positions[3 * (size_t)b + k];
    m->positions[3 * (size_t)b + k] = x;
  }
  for (uint32_t i = 0; i < 3 * m->face_count; ++i)
    m->indices[i] = m->indices[i] == a ? b : m->indices[i] == b ? a : m->indices[i];
}

/* The plate's rim found: its 16 edges sharp at 30 degrees and nothing
   else; the number of its vertices marked as corners, and whether those
   are plate corners only. */
static uint32_t rim_corners(const mco_mesh *m, int *only_plate_corners) {
  mco_topology t = make_topology(m);
  CHECK_EQ_U(t.component_count, 1);
  mco_features f;
  CHECK(mco_features_find(m, &t, 30, 1, 0.5, 0, &f) == MCO_OK);
  CHECK_EQ_U(f.sharp_edges, 16);
  for (uint32_t h = 0; h < 3 * m->face_count; ++h) {
    const double *a, *b;
    ends_of(m, h, &a, &b);
    int rim = a[2] == 0 && b[2] == 0 &&
              ((a[0] == b[0] && fabs(a[0]) == 1) || (a[1] == b[1] && fabs(a[1]) == 1));
    CHECK_EQ_I(f.sharp[h], rim);
  }
  uint32_t corners = 0;
  *only_plate_corners = 1;
  for (uint32_t v = 0; v < m->vertex_count; ++v) {
    const double *p = m->positions + 3 * (size_t)v;
    int plate_corner = p[2] == 0 && fabs(p[0]) == 1 && fabs(p[1]) == 1;
    if (f.corner[v] && !plate_corner) *only_plate_corners = 0;
    corners += f.corner[v];
  }
  CHECK_EQ_U(f.corners, corners);
  mco_features_free(&f);
  mco_topology_free(&t);
  return corners;
}

/* The rim turns by 90 degrees at the plate's corners over a window of 0.5
   on either side (no three sharp edges meet there): each is a corner, and
   nothing else is. Numbered so that the walk along the closed rim starts
   at a vertex in the middle of a side (vertex 0, swapped with (0, -1)). */
static void test_turning_crease_corners(void) {
  mco_mesh m = plate_with_skirt();
  swap_vertices(&m, 0, 2);
  int only = 0;
  CHECK_EQ_U(rim_corners(&m, &only), 4);
  CHECK(only);
  mco_mesh_free(&m);
}

/* The same rim numbered as built: the walk along the closed rim starts at
   vertex 0, (-1, -1, 0), a corner; that first vertex is looked at like the
   others (a closed chain is walked three times round, its middle round
   marked): the 4 corners, and nothing else, whatever the numbering. */
static void test_corner_where_closed_crease_walk_starts(void) {
  mco_mesh m = plate_with_skirt();
  int only = 0;
  CHECK_EQ_U(rim_corners(&m, &only), 4);
  CHECK(only);
  mco_mesh_free(&m);
}

int main(void) {
  RUN(test_box_edges_and_corners);
  RUN(test_corner_where_closed_crease_walk_starts);
  RUN(test_flat_and_smooth_have_none);
  RUN(test_cylinder_threshold);
  RUN(test_fold_threshold);
  RUN(test_short_networks_dropped);
  RUN(test_box_network_length);
  RUN(test_bump_below_scale);
  RUN(test_turning_crease_corners);
  FINISH();
}
