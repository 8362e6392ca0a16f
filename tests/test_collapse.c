/*
 * Tests of coarsen/collapse.c: mco_flip_small_angles, the last touch on the
 * output, and mco_collapse_to, the edge collapses back to n.
 * mco_flip_small_angles: edges of triangles with an angle below 30 degrees flip where that
 * raises the smallest angle of their two triangles. On a lattice of tall
 * triangles (smallest angle 53 degrees) with bad diagonals put in by hand,
 * exactly those flip back (the count is right, the lattice is restored, the
 * smallest angle of the mesh rises strictly); a lattice with no angle
 * below 30 degrees (even one where a flip would raise the smallest angle),
 * and a grid of rectangles whose other diagonals would give the same
 * angles, are left as they are; a flip that would take a vertex below 4 edges, turn a triangle
 * over or make an edge that exists elsewhere is refused; on a jittered lattice the vertex and face
 * counts and the positions stay, no edge appears twice, no triangle turns over, the boundary stays,
 * no vertex falls below valence 4 and the smallest angle does not fall.
 * mco_collapse_to, on meshes whose collapses run out (the 7-vertex torus taken below and above
 * 7, a tube taken down to 3, several components): every result has exactly n vertices and passes
 * the dual's check (mco_dual_check), and the vertex map stays in range.
 */
#include "check.h"
#include "fixtures.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A lattice of (C + 1) x (R + 1) vertices, every other row shifted by half
   a cell, rows 1 apart: isosceles triangles of base 1 and height 1
   (angles 63.4, 63.4, 53.1 degrees), counter-clockwise seen from +z.
   Vertex (i, j) is j (C + 1) + i. */
enum { C = 6, R = 6 };
static uint32_t lattice_vertex(uint32_t i, uint32_t j) { return j * (C + 1) + i; }

static void add_ccw(const double *P, uint32_t *t, uint32_t a, uint32_t b, uint32_t c) {
  double n[3];
  mco_triangle_normal(P + 3 * a, P + 3 * b, P + 3 * c, n);
  t[0] = a, t[1] = n[2] > 0 ? b : c, t[2] = n[2] > 0 ? c : b;
}

static mco_mesh lattice_of_height(double height) {
  mco_mesh m;
  if (mco_mesh_alloc(&m, (C + 1) * (R + 1), 2 * C * R) != MCO_OK) abort();
  for (uint32_t j = 0; j <= R; ++j)
    for (uint32_t i = 0; i <= C; ++i) {
      double *p = m.positions + 3 * lattice_vertex(i, j);
      p[0] = i + 0.5 * (j % 2), p[1] = height * j, p[2] = 0;
    }
  uint32_t f = 0;
  for (uint32_t j = 0; j < R; ++j)
    for (uint32_t i = 0; i < C; ++i) {
      uint32_t b0 = lattice_vertex(i, j), b1 = lattice_vertex(i + 1, j),
               t0 = lattice_vertex(i, j + 1), t1 = lattice_vertex(i + 1, j + 1);
      if (j % 2 == 0) { /* the upper row lies half a cell to the right */
        add_ccw(m.positions, m.indices + 3 * f++, b0, b1, t0);
        add_ccw(m.positions, m.indices + 3 * f++, b1, t1, t0);
      } else {
        add_ccw(m.positions, m.indices + 3 * f++, b0, t1, t0);
        add_ccw(m.positions, m.indices + 3 * f++, b0, b1, t1);
      }
    }
  return m;
}

static mco_mesh lattice(void) { return lattice_of_height(1); }

/* Each triangle as its vertices rotated to start at the lowest, sorted:
   two meshes with the same triangles (orientation included) compare
   equal. */
static int compare_triangles(const void *a, const void *b) {
  const uint32_t *x = (const uint32_t *)a, *y = (const uint32_t *)b;
  for (int k = 0; k < 3; ++k)
    if (x[k] != y[k]) return x[k] < y[k] ? -1 : 1;
  return 0;
}
static int same_triangles(const mco_mesh *a, const mco_mesh *b) {
  if (a->face_count != b->face_count) return 0;
  size_t n = 3 * (size_t)a->face_count;
  uint32_t *x = (uint32_t *)checked_calloc(n, sizeof(uint32_t)),
           *y = (uint32_t *)checked_calloc(n, sizeof(uint32_t));
  for (int pass = 0; pass < 2; ++pass) {
    const mco_mesh *m = pass ? b : a;
    uint32_t *out = pass ? y : x;
    for (uint32_t f = 0; f < m->face_count; ++f) {
      const uint32_t *t = m->indices + 3 * f;
      uint32_t low = t[0] < t[1] ? (t[0] < t[2] ? 0 : 2) : (t[1] < t[2] ? 1 : 2);
      for (int k = 0; k < 3; ++k) out[3 * f + k] = t[(low + k) % 3];
    }
    qsort(out, m->face_count, 3 * sizeof(uint32_t), compare_triangles);
  }
  int same = !memcmp(x, y, n * sizeof(uint32_t));
  free(x);
  free(y);
  return same;
}

/* What every call must keep, between `before` and `after` (planar meshes in
   z = 0, counter-clockwise seen from +z). */
static void check_invariants(const mco_mesh *before, const mco_mesh *after) {
  CHECK_EQ_U(after->vertex_count, before->vertex_count);
  CHECK_EQ_U(after->face_count, before->face_count);
  CHECK(!memcmp(after->positions, before->positions, sizeof(double) * 3 * before->vertex_count));
  uint32_t edges_before = 0, edges_after = 0;
  CHECK(edges_manifold(after, &edges_after)); /* no edge twice, oriented */
  CHECK(edges_manifold(before, &edges_before));
  CHECK_EQ_U(edges_after, edges_before);
  for (uint32_t f = 0; f < after->face_count; ++f) {
    const uint32_t *t = after->indices + 3 * f;
    double n[3];
    mco_triangle_normal(after->positions + 3 * t[0], after->positions + 3 * t[1],
                        after->positions + 3 * t[2], n);
    CHECK(n[2] > 0); /* not turned over */
  }
  uint32_t *vb = (uint32_t *)checked_calloc(before->vertex_count, sizeof(uint32_t));
  uint32_t *va = (uint32_t *)checked_calloc(before->vertex_count, sizeof(uint32_t));
  valences(before, vb);
  valences(after, va);
  for (uint32_t v = 0; v < before->vertex_count; ++v)
    CHECK(va[v] >= vb[v] || va[v] >= 4); /* none brought below 4 edges */
  free(vb);
  free(va);
  CHECK(smallest_angle(after) >= smallest_angle(before));
}

/* One bad diagonal (the 26.6-degree pair across a horizontal edge) flips
   back: one flip, the lattice as it was, the smallest angle 26.6 -> 53.1
   degrees. */
static void test_one_bad_diagonal_flips_back(void) {
  mco_mesh good = lattice(), m = copy_mesh(&good);
  CHECK(flip_edge(&m, lattice_vertex(2, 2), lattice_vertex(3, 2)));
  mco_mesh given = copy_mesh(&m);
  double worst = smallest_angle(&m);
  CHECK(fabs(worst - atan(0.5)) < 1e-12);
  uint32_t flips = 99;
  CHECK(mco_flip_small_angles(&m, &flips) == MCO_OK);
  CHECK_EQ_U(flips, 1);
  CHECK(same_triangles(&m, &good));
  check_invariants(&given, &m);
  CHECK(smallest_angle(&m) > worst + 0.4); /* strictly raised: 53.1 degrees */
  mco_mesh_free(&good);
  mco_mesh_free(&given);
  mco_mesh_free(&m);
}

/* Three bad diagonals apart from each other: three flips, all back. */
static void test_three_bad_diagonals(void) {
  mco_mesh good = lattice(), m = copy_mesh(&good);
  CHECK(flip_edge(&m, lattice_vertex(1, 2), lattice_vertex(2, 2)));
  CHECK(flip_edge(&m, lattice_vertex(4, 2), lattice_vertex(5, 2)));
  CHECK(flip_edge(&m, lattice_vertex(2, 4), lattice_vertex(3, 4)));
  mco_mesh given = copy_mesh(&m);
  uint32_t flips = 0;
  CHECK(mco_flip_small_angles(&m, &flips) == MCO_OK);
  CHECK_EQ_U(flips, 3);
  CHECK(same_triangles(&m, &good));
  check_invariants(&given, &m);
  mco_mesh_free(&good);
  mco_mesh_free(&given);
  mco_mesh_free(&m);
}

/* A lattice without an angle below 30 degrees: no flip, the same bytes.
   Also one of rows 0.7 apart with a bad diagonal whose triangles' smallest
   angle is 35.5 degrees: flipping it back would raise that to 54.5, but
   only triangles with an angle below 30 degrees are looked at. */
static void test_no_angle_below_30_unchanged(void) {
  for (int k = 0; k < 2; ++k) {
    mco_mesh m = lattice_of_height(k ? 0.7 : 1);
    if (k) CHECK(flip_edge(&m, lattice_vertex(2, 2), lattice_vertex(3, 2)));
    mco_mesh given = copy_mesh(&m);
    CHECK(smallest_angle(&m) > MCO_PI / 6);
    if (k) CHECK(fabs(smallest_angle(&m) - atan(0.5 / 0.7)) < 1e-12);
    uint32_t flips = 99;
    CHECK(mco_flip_small_angles(&m, &flips) == MCO_OK);
    CHECK_EQ_U(flips, 0);
    CHECK(!memcmp(m.indices, given.indices, sizeof(uint32_t) * 3 * given.face_count));
    mco_mesh_free(&given);
    mco_mesh_free(&m);
  }
}

/* A grid of 1 x 0.4 rectangles cut by their diagonals (angles 21.8, 68.2
   and 90 degrees): the other diagonal of each rectangle gives the same
   angles, so nothing is raised and nothing flips. */
static void test_cocircular_grid_unchanged(void) {
  mco_mesh m = make_grid(6, 6, 6, 2.4), given = copy_mesh(&m);
  CHECK(smallest_angle(&m) < MCO_PI / 6);
  uint32_t flips = 99;
  CHECK(mco_flip_small_angles(&m, &flips) == MCO_OK);
  CHECK_EQ_U(flips, 0);
  CHECK(!memcmp(m.indices, given.indices, sizeof(uint32_t) * 3 * m.face_count));
  mco_mesh_free(&m);
  mco_mesh_free(&given);
}

/* The pair P L Q, Q R P across diagonal P Q (P = (0, 1), Q = (0, -1),
   L = (-0.5, 0), R = (0.5, 0): smallest angle 26.6 degrees at P and Q,
   53.1 after the flip to L R), with a fan of `at_p` and `at_q` more
   triangles at P and at Q (0 to 2 each, Q's the half-turn of P's); q_y:
   Q's height. P has 3 + at_p edges (it is on the boundary), Q 3 + at_q. */
static mco_mesh kite(int at_p, int at_q, double q_y) {
  const double P[] = {0,   1,   0, 0,   q_y, 0, -0.5, 0,    0, 0.5,  0,    0,
                      0.9, 0.8, 0, 0.6, 1.7, 0, -0.9, -0.8, 0, -0.6, -1.7, 0};
  enum { p_, q_, l_, r_, t1, t2, s1, s2 };
  uint32_t t[8 * 3], count = 0;
  const uint32_t base[] = {p_, l_, q_, q_, r_, p_};
  memcpy(t, base, sizeof base);
  count = 2;
  const uint32_t fan_p[] = {p_, r_, t1, p_, t1, t2}, fan_q[] = {q_, l_, s1, q_, s1, s2};
  for (int k = 0; k < at_p; ++k) memcpy(t + 3 * count++, fan_p + 3 * k, 3 * sizeof(uint32_t));
  for (int k = 0; k < at_q; ++k) memcpy(t + 3 * count++, fan_q + 3 * k, 3 * sizeof(uint32_t));
  return make_mesh(P, 8, t, count);
}

/* The flip of P Q leaves P and Q with one edge less: with 5 edges each it
   flips; with P at 4 it would leave P at 3 and is refused (also with Q at
   5); with both at 3 too. */
static void test_valence_four_kept(void) {
  const int cases[4][3] = {{2, 2, 1}, {1, 2, 0}, {2, 1, 0}, {0, 0, 0}};
  for (int i = 0; i < 4; ++i) {
    mco_mesh m = kite(cases[i][0], cases[i][1], -1), given = copy_mesh(&m);
    uint32_t flips = 99;
    CHECK(mco_flip_small_angles(&m, &flips) == MCO_OK);
    CHECK_EQ_U(flips, (uint32_t)cases[i][2]);
    check_invariants(&given, &m);
    if (!cases[i][2])
      CHECK(!memcmp(m.indices, given.indices, sizeof(uint32_t) * 3 * m.face_count));
    else
      CHECK(smallest_angle(&m) > smallest_angle(&given) + 0.4);
    mco_mesh_free(&m);
    mco_mesh_free(&given);
  }
}

/* With Q raised to (0, 0.5) the quad P L Q R is not convex (Q lies above
   L R): the flip to L R would turn R L Q over (its angles, 45 degrees at
   least, would beat the 18.4 of P L Q). Refused, though P and Q have 5
   edges. */
static void test_no_triangle_turned_over(void) {
  mco_mesh m = kite(2, 2, 0.5), given = copy_mesh(&m);
  CHECK(smallest_angle(&m) < MCO_PI / 6);
  uint32_t flips = 99;
  CHECK(mco_flip_small_angles(&m, &flips) == MCO_OK);
  CHECK_EQ_U(flips, 0);
  CHECK(!memcmp(m.indices, given.indices, sizeof(uint32_t) * 3 * m.face_count));
  check_invariants(&given, &m);
  mco_mesh_free(&m);
  mco_mesh_free(&given);
}

/* A closed "pillow" over an hourglass-shaped polygon x A B y C D (waist
   x y, 0.6 wide): on its front (normal +z) the long edge u v crosses the
   waist between triangles u v x and v u y (smallest angle 16.7 degrees;
   33.4 after a flip to x y), and u and v have 5 edges each; but its back
   (the same polygon, reversed) holds the edge x y already. The flip would
   make x y twice: refused. */
static void test_no_edge_made_twice(void) {
  const double P[] = {-0.3, 0,  0, 0.3, 0,  0, 0, -1, 0, 0,  1, 0,
                      -1,   -2, 0, 1,   -2, 0, 1, 2,  0, -1, 2, 0};
  enum { x_, y_, u_, v_, a_, b_, c_, d_ };
  const uint32_t T[] = {/* front */ u_,
                        v_,
                        x_,
                        v_,
                        u_,
                        y_,
                        x_,
                        a_,
                        u_,
                        a_,
                        b_,
                        u_,
                        b_,
                        y_,
                        u_,
                        y_,
                        c_,
                        v_,
                        c_,
                        d_,
                        v_,
                        d_,
                        x_,
                        v_,
                        /* back */ x_,
                        b_,
                        a_,
                        x_,
                        y_,
                        b_,
                        y_,
                        x_,
                        d_,
                        y_,
                        d_,
                        c_};
  mco_mesh m = make_mesh(P, 8, T, 12), given = copy_mesh(&m);
  CHECK(edges_manifold(&m, NULL));
  for (uint32_t f = 0; f < 8; ++f) { /* the front faces +z */
    const uint32_t *t = m.indices + 3 * f;
    double n[3];
    mco_triangle_normal(P + 3 * t[0], P + 3 * t[1], P + 3 * t[2], n);
    CHECK(n[2] > 0);
  }
  uint32_t flips = 99, valence[8];
  valences(&m, valence);
  CHECK(valence[u_] == 5 && valence[v_] == 5);
  CHECK(mco_flip_small_angles(&m, &flips) == MCO_OK);
  CHECK(edges_manifold(&m, NULL)); /* no edge twice */
  uint32_t uv = 0;
  for (uint32_t h = 0; h < 3 * m.face_count; ++h)
    uv +=
        mco_pair_key(m.indices[h], m.indices[h - h % 3 + (h % 3 + 1) % 3]) == mco_pair_key(u_, v_);
  CHECK_EQ_U(uv, 2); /* u v stays */
  CHECK_EQ_U(m.face_count, given.face_count);
  mco_mesh_free(&m);
  mco_mesh_free(&given);
}

/* The triangles with an angle below 30 degrees. */
static uint32_t small_angles(const mco_mesh *m) {
  uint32_t count = 0;
  for (uint32_t f = 0; f < m->face_count; ++f) {
    const uint32_t *t = m->indices + 3 * f;
    count += mco_triangle_smallest_angle(m->positions + 3 * t[0], m->positions + 3 * t[1],
                                         m->positions + 3 * t[2]) < MCO_PI / 6;
  }
  return count;
}

/* A lattice with its inner vertices jittered by up to 0.4 (many angles
   below 30 degrees): the invariants hold, some edges flip, fewer
   triangles have an angle below 30 degrees, the boundary edges stay, and
   a second call finds less to do. */
static void test_jittered_lattice(void) {
  mco_mesh m = lattice();
  uint64_t x = 0x5851f42d4c957f2dull;
  for (uint32_t j = 1; j < R; ++j)
    for (uint32_t i = 1; i < C; ++i) {
      double *p = m.positions + 3 * lattice_vertex(i, j);
      p[0] += 0.4 * uniform_pm1(&x), p[1] += 0.4 * uniform_pm1(&x);
    }
  for (uint32_t f = 0; f < m.face_count; ++f) { /* the jitter turned nothing over */
    const uint32_t *t = m.indices + 3 * f;
    double n[3];
    mco_triangle_normal(m.positions + 3 * t[0], m.positions + 3 * t[1], m.positions + 3 * t[2], n);
    CHECK(n[2] > 0);
  }
  mco_mesh given = copy_mesh(&m);
  uint32_t flips = 0;
  CHECK(mco_flip_small_angles(&m, &flips) == MCO_OK);
  CHECK(flips > 0);
  check_invariants(&given, &m);
  /* fewer angles below 30 degrees */
  CHECK(small_angles(&m) < small_angles(&given));
  /* the boundary edges (used once) are those of before */
  mco_topology tb = make_topology(&given), ta = make_topology(&m);
  uint32_t boundary_before = 0, boundary_after = 0;
  for (uint32_t h = 0; h < 3 * m.face_count; ++h) {
    boundary_before += tb.opposite[h] == MCO_NONE, boundary_after += ta.opposite[h] == MCO_NONE;
    if (ta.opposite[h] != MCO_NONE) continue;
    uint32_t a = m.indices[h], b = m.indices[h - h % 3 + (h % 3 + 1) % 3], found = 0;
    for (uint32_t g = 0; g < 3 * m.face_count; ++g)
      found += tb.opposite[g] == MCO_NONE && given.indices[g] == a &&
               given.indices[g - g % 3 + (g % 3 + 1) % 3] == b;
    CHECK_EQ_U(found, 1);
  }
  CHECK_EQ_U(boundary_after, boundary_before);
  mco_topology_free(&tb);
  mco_topology_free(&ta);
  uint32_t again = 0;
  mco_mesh second = copy_mesh(&m);
  CHECK(mco_flip_small_angles(&second, &again) == MCO_OK);
  CHECK(again < flips);
  check_invariants(&m, &second);
  mco_mesh_free(&second);
  mco_mesh_free(&given);
  mco_mesh_free(&m);
}

typedef struct soup {
  double p[3 * 256];
  uint32_t t[3 * 512];
  uint32_t V, T;
} soup;

static uint32_t soup_vertex(soup *s, double x, double y, double z) {
  s->p[3 * s->V] = x, s->p[3 * s->V + 1] = y, s->p[3 * s->V + 2] = z;
  return s->V++;
}

static void soup_face(soup *s, uint32_t a, uint32_t b, uint32_t c) {
  s->t[3 * s->T] = a, s->t[3 * s->T + 1] = b, s->t[3 * s->T + 2] = c, s->T++;
}

/* the 7-vertex torus (no edge of it can collapse) */
static void soup_k7(soup *s, double ox) {
  uint32_t b = s->V;
  for (int i = 0; i < 7; ++i)
    soup_vertex(s, ox + cos(2 * MCO_PI * i / 7) * (1 + 0.3 * (i % 2)), sin(2 * MCO_PI * i / 7),
                0.2 * (i % 3));
  for (uint32_t i = 0; i < 7; ++i) {
    soup_face(s, b + i, b + (i + 1) % 7, b + (i + 3) % 7);
    soup_face(s, b + i, b + (i + 3) % 7, b + (i + 2) % 7);
  }
}

/* an open tube of u rings of v vertices (an annulus) */
static void soup_tube(soup *s, double ox, uint32_t u, uint32_t v) {
  uint32_t b = s->V;
  for (uint32_t i = 0; i < u; ++i)
    for (uint32_t j = 0; j < v; ++j)
      soup_vertex(s, ox + cos(2 * MCO_PI * j / v), sin(2 * MCO_PI * j / v), 0.5 * i);
  for (uint32_t i = 0; i + 1 < u; ++i)
    for (uint32_t j = 0; j < v; ++j) {
      uint32_t a = b + i * v + j, c = b + i * v + (j + 1) % v, d = c + v, e = a + v;
      soup_face(s, a, c, d);
      soup_face(s, a, d, e);
    }
}

static void soup_tetra(soup *s, double ox) {
  uint32_t a = soup_vertex(s, ox, 0, 0), b = soup_vertex(s, ox + 1, 0, 0),
           c = soup_vertex(s, ox, 1, 0), d = soup_vertex(s, ox, 0, 1);
  soup_face(s, a, c, b), soup_face(s, a, b, d), soup_face(s, a, d, c), soup_face(s, b, c, d);
}

/* mco_collapse_to on meshes whose collapses run out: the torus of 7
   vertices (below 7 a handle must be cut; above, edges split), a tube
   (3 needs its holes closed), several components (dropped); every result
   has exactly n vertices and passes the dual's check (manifold, one fan
   per vertex, no triangle twice), and the vertex map stays in range. */
static void test_collapse_to_n(void) {
  static const struct {
    int shape; /* 0: k7, 1: tube, 2: k7 + tube + tetrahedron */
    uint32_t n;
  } cases[] = {{0, 7}, {0, 4}, {0, 16}, {0, 30}, {1, 3}, {1, 8}, {2, 4}, {2, 9}, {2, 40}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    static soup s;
    s.V = s.T = 0;
    if (cases[i].shape != 1) soup_k7(&s, 0);
    if (cases[i].shape != 0) soup_tube(&s, 10, 4, 6);
    if (cases[i].shape == 2) soup_tetra(&s, 20);
    mco_mesh m;
    CHECK(mco_mesh_alloc(&m, s.V, s.T) == MCO_OK);
    memcpy(m.positions, s.p, 24 * (size_t)s.V);
    memcpy(m.indices, s.t, 12 * (size_t)s.T);
    uint32_t map[256], *origin = NULL, V0 = s.V;
    mco_collapse_report rep;
    mco_result r = mco_collapse_to(&m, NULL, cases[i].n, map, &origin, &rep);
    CHECK(r == MCO_OK);
    if (r == MCO_OK) {
      uint8_t bad[512];
      uint32_t count = 0;
      CHECK_EQ_U(m.vertex_count, cases[i].n);
      CHECK(mco_dual_check(m.indices, m.face_count, m.vertex_count, bad, &count) == MCO_OK);
      CHECK_EQ_U(count, 0);
      for (uint32_t v = 0; v < V0; ++v) CHECK(map[v] == MCO_NONE || map[v] < cases[i].n);
      printf(
          "  shape %d to %u: %u faces, %u collapses, %u handles cut, %u holes closed, %u opened, "
          "%u dropped, %u splits\n",
          cases[i].shape, cases[i].n, m.face_count, rep.collapses + rep.collapses_folding,
          rep.handles_cut, rep.holes_closed, rep.holes_opened, rep.components_dropped,
          rep.edge_splits);
    }
    free(rep.changes.items);
    free(origin);
    mco_mesh_free(&m);
  }
}

int main(void) {
  RUN(test_one_bad_diagonal_flips_back);
  RUN(test_three_bad_diagonals);
  RUN(test_no_angle_below_30_unchanged);
  RUN(test_cocircular_grid_unchanged);
  RUN(test_valence_four_kept);
  RUN(test_no_triangle_turned_over);
  RUN(test_no_edge_made_twice);
  RUN(test_jittered_lattice);
  RUN(test_collapse_to_n);
  FINISH();
}
