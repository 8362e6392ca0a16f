/*
 * Tests of the geometry kernels (common/geometry.c and the geometry inlines
 * of common/common.h): mco_triangle_closest in each of the seven Voronoi
 * regions of a triangle (its vertices, its edges, its inside), its corners
 * in every order, and on random points and random triangles, against a
 * brute-force search of the triangle and a reference computed another way
 * (the foot on the plane, else the nearest edge); mco_segment_closest
 * (inside, beyond either end, a segment of no length); mco_triangle_shape's
 * Q (1 for an equilateral triangle, known values for right ones, 0 for
 * degenerate ones) and smallest angle, and mco_triangle_smallest_angle;
 * mco_flip_geometry (a convex quad flips with its angles and normals'
 * cosines before and after, a flip that would turn a triangle over is
 * refused); mco_corner_cosine and mco_corner_angle, with the edges of no
 * length the header documents; and the small inlines (area, normal,
 * distances, centroid, half-edge length, cluster diameter); mco_log and
 * mco_exp against the C library's.
 */
#include "check.h"
#include "fixtures.h"
#include "common/common.h"

#include <math.h>
#include <string.h>

static int near(double a, double b, double tolerance) { return fabs(a - b) <= tolerance; }

/* The squared distance from p to triangle abc by brute force: the smallest
   over a barycentric lattice of the triangle (step 1/L), then refined
   around the best lattice point; the nearest point into q. */
static double brute_closest(const double *p, const double *a, const double *b, const double *c,
                            double *q) {
  enum { L = 200 };
  double best = INFINITY, bu = 0, bv = 0;
  for (int i = 0; i <= L; ++i)
    for (int j = 0; i + j <= L; ++j) {
      double u = (double)i / L, v = (double)j / L, x[3];
      for (int k = 0; k < 3; ++k) x[k] = a[k] + u * (b[k] - a[k]) + v * (c[k] - a[k]);
      double d = mco_distance2(p, x);
      if (d < best) best = d, bu = u, bv = v;
    }
  /* refine: ever smaller steps around the best point, kept in the triangle */
  for (double step = 1.0 / L; step > 1e-12; step *= 0.5)
    for (int again = 1; again;) {
      again = 0;
      for (int s = 0; s < 8; ++s) {
        const double du[8] = {1, -1, 0, 0, 1, -1, 1, -1}, dv[8] = {0, 0, 1, -1, -1, 1, 1, -1};
        double u = bu + step * du[s], v = bv + step * dv[s], x[3];
        if (u < 0) u = 0;
        if (v < 0) v = 0;
        if (u + v > 1) {
          double over = (u + v - 1) / 2;
          u -= over, v -= over;
          if (u < 0) v += u, u = 0;
          if (v < 0) u += v, v = 0;
        }
        for (int k = 0; k < 3; ++k) x[k] = a[k] + u * (b[k] - a[k]) + v * (c[k] - a[k]);
        double d = mco_distance2(p, x);
        if (d < best) best = d, bu = u, bv = v, again = 1;
      }
    }
  for (int k = 0; k < 3; ++k) q[k] = a[k] + bu * (b[k] - a[k]) + bv * (c[k] - a[k]);
  return best;
}

/* The squared distance from p to triangle abc computed another way: the
   foot of p on the plane where its barycentric coordinates are all >= 0,
   else the nearest of the three edges (each clamped by hand); the nearest
   point into q. */
static double exact_closest(const double *p, const double *a, const double *b, const double *c,
                            double *q) {
  double n[3], f[3];
  mco_triangle_normal(a, b, c, n);
  double nn = mco_dot3(n, n), ap[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  double h = mco_dot3(ap, n) / nn;
  for (int k = 0; k < 3; ++k) f[k] = p[k] - h * n[k];
  double na[3], nb[3];
  mco_triangle_normal(b, c, f, na); /* a's weight: the area of b c f */
  mco_triangle_normal(c, a, f, nb);
  double u = mco_dot3(na, n) / nn, v = mco_dot3(nb, n) / nn;
  if (u >= 0 && v >= 0 && 1 - u - v >= 0) {
    memcpy(q, f, sizeof f);
    return mco_distance2(p, q);
  }
  const double *corner[3] = {a, b, c};
  double best = INFINITY;
  for (int e = 0; e < 3; ++e) {
    const double *x = corner[e], *y = corner[(e + 1) % 3];
    double d[3] = {y[0] - x[0], y[1] - x[1], y[2] - x[2]},
           w[3] = {p[0] - x[0], p[1] - x[1], p[2] - x[2]};
    double t = mco_dot3(w, d) / mco_dot3(d, d), z[3];
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    for (int k = 0; k < 3; ++k) z[k] = x[k] + t * d[k];
    double e2 = mco_distance2(p, z);
    if (e2 < best) best = e2, memcpy(q, z, sizeof z);
  }
  return best;
}

/* The unit vector in the plane of x y z, across edge x y away from z. */
static void edge_out(const double *x, const double *y, const double *z, double *out) {
  double along[3] = {y[0] - x[0], y[1] - x[1], y[2] - x[2]};
  for (int k = 0; k < 3; ++k) out[k] = x[k] - z[k];
  double s = mco_dot3(out, along) / mco_dot3(along, along);
  for (int k = 0; k < 3; ++k) out[k] -= s * along[k];
  double length = sqrt(mco_dot3(out, out));
  for (int k = 0; k < 3; ++k) out[k] /= length;
}

/* 1 when x lies on segment a b (within 1e-12 of it). */
static int on_segment(const double *x, const double *a, const double *b) {
  double q[3];
  return mco_segment_closest(x, a, b, q) < 1e-24;
}

/* mco_triangle_closest in each Voronoi region of an acute and an obtuse
   triangle off the plane z = 0, their corners in each of the six orders
   (the obtuse corner at a, b and c, either orientation): the vertex itself
   (exactly), the edge's midpoint, the foot of p inside; every answer as
   near as the brute force's, the returned value |p - q|^2. Then 1,000
   random points around each, every region hit, as near as the brute
   force (every 20th) and the exact reference. */
static void test_triangle_closest(void) {
  const double tri[2][3][3] = {{{0, 0, 0.5}, {4, 0, 0.5}, {1, 3, 0.5}},
                               {{0, 0, -1}, {6, 0, -1}, {5, 1, -1}}};
  for (int t = 0; t < 12; ++t) {
    int turn = t % 3, reverse = (t / 3) % 2;
    const double *base = tri[t / 6][0];
    const double *a = base + 3 * turn, *b = base + 3 * ((turn + (reverse ? 2 : 1)) % 3),
                 *c = base + 3 * ((turn + (reverse ? 1 : 2)) % 3);
    const double *corner[3] = {a, b, c};
    double centroid[3];
    for (int k = 0; k < 3; ++k) centroid[k] = (a[k] + b[k] + c[k]) / 3;
    /* a vertex region: out from the vertex between its edges' outward
       directions, and off the plane */
    for (int v = 0; v < 3; ++v) {
      const double *x = corner[v], *y = corner[(v + 1) % 3], *z = corner[(v + 2) % 3];
      double p[3], q[3], r[3], o1[3], o2[3];
      edge_out(x, y, z, o1);
      edge_out(z, x, y, o2);
      for (int k = 0; k < 3; ++k) p[k] = x[k] + 0.6 * (o1[k] + o2[k]);
      p[2] += 0.3;
      double d = mco_triangle_closest(p, a, b, c, q);
      CHECK(memcmp(q, corner[v], sizeof q) == 0);
      CHECK(d == mco_distance2(p, q));
      CHECK(near(d, brute_closest(p, a, b, c, r), 1e-9));
    }
    /* an edge region: out from the edge's midpoint, in the plane and
       across it, for each of the three edges */
    for (int e = 0; e < 3; ++e) {
      const double *x = corner[e], *y = corner[(e + 1) % 3], *z = corner[(e + 2) % 3];
      double m[3], out[3], p[3], q[3], r[3];
      edge_out(x, y, z, out);
      for (int k = 0; k < 3; ++k) m[k] = (x[k] + y[k]) / 2, p[k] = m[k] + 0.5 * out[k];
      p[2] -= 0.8;
      double d = mco_triangle_closest(p, a, b, c, q);
      CHECK(on_segment(q, x, y));
      CHECK(mco_distance2(q, m) < 1e-24); /* the edge's midpoint */
      CHECK(near(d, mco_distance2(p, q), 1e-12));
      CHECK(near(d, brute_closest(p, a, b, c, r), 1e-9));
      CHECK(mco_distance2(q, r) < 1e-8);
    }
    /* inside: the foot of p, straight below it */
    for (int side = -1; side <= 1; side += 2) {
      double p[3] = {centroid[0] + 0.1, centroid[1] - 0.05, centroid[2] + side * 2.0}, q[3], r[3];
      double d = mco_triangle_closest(p, a, b, c, q);
      CHECK(near(q[0], p[0], 1e-12) && near(q[1], p[1], 1e-12) && near(q[2], a[2], 1e-12));
      CHECK(near(d, 4.0, 1e-12));
      CHECK(near(d, brute_closest(p, a, b, c, r), 1e-9));
    }
    /* a point of the triangle is its own nearest point */
    double q[3];
    CHECK(mco_triangle_closest(centroid, a, b, c, q) < 1e-24);
    CHECK(mco_triangle_closest(b, a, b, c, q) == 0 && memcmp(q, b, sizeof q) == 0);
    /* random points: the brute force agrees, and every region is hit */
    uint64_t x = MCO_GOLDEN_GAMMA + (uint64_t)t;
    int hit[7] = {0, 0, 0, 0, 0, 0, 0}, wrong = 0;
    for (int i = 0; i < 1000; ++i) {
      double p[3], r[3];
      for (int k = 0; k < 3; ++k) p[k] = centroid[k] + 5 * uniform_pm1(&x);
      double d = mco_triangle_closest(p, a, b, c, q);
      int fine = i % 20 == 0; /* the costly brute force on every 20th */
      if (fine && !near(d, brute_closest(p, a, b, c, r), 1e-9)) ++wrong;
      if (!near(d, exact_closest(p, a, b, c, r), 1e-9) || mco_distance2(q, r) > 1e-12) ++wrong;
      if (!near(d, mco_distance2(p, q), 1e-12)) ++wrong;
      /* q in the triangle's plane, inside it */
      double n[3], w[3] = {q[0] - a[0], q[1] - a[1], q[2] - a[2]};
      mco_triangle_normal(a, b, c, n);
      if (fabs(mco_dot3(n, w)) > 1e-9) ++wrong;
      int region = 6;
      for (int v = 0; v < 3; ++v)
        if (memcmp(q, corner[v], sizeof q) == 0) region = v;
      for (int e = 0; region == 6 && e < 3; ++e)
        if (on_segment(q, corner[e], corner[(e + 1) % 3])) region = 3 + e;
      /* no corner nearer */
      for (int v = 0; v < 3; ++v)
        if (mco_distance2(p, corner[v]) < d - 1e-12) ++wrong;
      hit[region]++;
    }
    CHECK_EQ_I(wrong, 0);
    for (int region = 0; region < 7; ++region) CHECK(hit[region] > 0);
  }
}

/* mco_triangle_closest on 500 random triangles (many obtuse) and 100
   random points each: as near as the exact reference, at its point. */
static void test_triangle_closest_random(void) {
  uint64_t x = 4242;
  int wrong = 0;
  for (int t = 0; t < 500; ++t) {
    double a[3], b[3], c[3], p[3], q[3], r[3];
    for (int k = 0; k < 3; ++k)
      a[k] = uniform_pm1(&x), b[k] = uniform_pm1(&x), c[k] = uniform_pm1(&x);
    if (mco_triangle_area(a, b, c) < 1e-3) continue;
    for (int i = 0; i < 100; ++i) {
      for (int k = 0; k < 3; ++k) p[k] = 2 * uniform_pm1(&x);
      double d = mco_triangle_closest(p, a, b, c, q), e = exact_closest(p, a, b, c, r);
      if (!near(d, e, 1e-12) || mco_distance2(q, r) > 1e-12 || !near(d, mco_distance2(p, q), 1e-12))
        ++wrong;
    }
  }
  CHECK_EQ_I(wrong, 0);
}

/* mco_segment_closest: the foot inside, either end beyond it, the start of
   a segment of no length; the squared distance returned. */
static void test_segment_closest(void) {
  const double a[3] = {1, 1, 1}, b[3] = {5, 1, 1};
  double q[3];
  const double inside[3] = {2, 4, 1};
  CHECK(mco_segment_closest(inside, a, b, q) == 9);
  CHECK(q[0] == 2 && q[1] == 1 && q[2] == 1);
  const double before[3] = {-2, 1, 5};
  CHECK(mco_segment_closest(before, a, b, q) == 25);
  CHECK(memcmp(q, a, sizeof q) == 0);
  const double after[3] = {8, 5, 1};
  CHECK(mco_segment_closest(after, a, b, q) == 25);
  CHECK(memcmp(q, b, sizeof q) == 0);
  CHECK(mco_segment_closest(b, a, b, q) == 0 && memcmp(q, b, sizeof q) == 0);
  /* no length: its one point */
  const double p[3] = {1, 4, 5};
  CHECK(mco_segment_closest(p, a, a, q) == 25);
  CHECK(memcmp(q, a, sizeof q) == 0);
  /* random points against a fine sampling of a slanted segment */
  const double c[3] = {-1, 2, 0.5}, d[3] = {3, -1, 2.5};
  uint64_t x = 12345;
  int wrong = 0;
  for (int i = 0; i < 500; ++i) {
    double r[3] = {4 * uniform_pm1(&x), 4 * uniform_pm1(&x), 4 * uniform_pm1(&x)};
    double e = mco_segment_closest(r, c, d, q), best = INFINITY;
    for (int s = 0; s <= 100000; ++s) {
      double t = s / 100000.0, y[3];
      for (int k = 0; k < 3; ++k) y[k] = c[k] + t * (d[k] - c[k]);
      double f = mco_distance2(r, y);
      if (f < best) best = f;
    }
    if (!(e <= best + 1e-12 && e >= best - 1e-8)) ++wrong;
    if (!near(e, mco_distance2(r, q), 1e-12) || !on_segment(q, c, d)) ++wrong;
  }
  CHECK_EQ_I(wrong, 0);
}

/* mco_triangle_shape and mco_triangle_smallest_angle: Q = 1 and 60 degrees
   for an equilateral triangle (in any orientation), sqrt(3) (sqrt(2) - 1)
   and 45 degrees for the right isosceles one, 2 sqrt(3) / 5 and
   atan(3/4) for 3-4-5; 0 and 0 for collinear corners, an edge of no length
   and a point; the two smallest angles agree (degrees and radians) on
   random triangles, whichever corner comes first. */
static void test_triangle_shape(void) {
  double q, angle;
  const double e0[3] = {0, 0, 0}, e1[3] = {2, 0, 0}, e2[3] = {1, sqrt(3.0), 0};
  mco_triangle_shape(e0, e1, e2, &q, &angle);
  CHECK(near(q, 1, 1e-12) && near(angle, 60, 1e-9));
  CHECK(near(mco_triangle_smallest_angle(e0, e1, e2), MCO_PI / 3, 1e-12));
  /* equilateral, tilted in space */
  const double t0[3] = {1, 0, 0}, t1[3] = {0, 1, 0}, t2[3] = {0, 0, 1};
  mco_triangle_shape(t0, t1, t2, &q, &angle);
  CHECK(near(q, 1, 1e-12) && near(angle, 60, 1e-9));
  const double r0[3] = {0, 0, 0}, r1[3] = {1, 0, 0}, r2[3] = {0, 1, 0};
  mco_triangle_shape(r0, r1, r2, &q, &angle);
  CHECK(near(q, sqrt(3.0) * (sqrt(2.0) - 1), 1e-12));
  CHECK(near(angle, 45, 1e-9));
  CHECK(near(mco_triangle_smallest_angle(r0, r1, r2), MCO_PI / 4, 1e-12));
  const double k0[3] = {0, 0, 0}, k1[3] = {4, 0, 0}, k2[3] = {4, 3, 0};
  mco_triangle_shape(k0, k1, k2, &q, &angle);
  CHECK(near(q, 2 * sqrt(3.0) / 5, 1e-12));
  CHECK(near(angle, atan(0.75) * 180 / MCO_PI, 1e-9));
  CHECK(near(mco_triangle_smallest_angle(k0, k1, k2), atan(0.75), 1e-12));
  CHECK(near(mco_triangle_smallest_angle(k2, k0, k1), atan(0.75), 1e-12));
  /* degenerate: collinear, an edge of no length, one point */
  const double c0[3] = {0, 0, 0}, c1[3] = {1, 0, 0}, c2[3] = {3, 0, 0};
  mco_triangle_shape(c0, c1, c2, &q, &angle);
  CHECK(q == 0 && angle == 0);
  CHECK(mco_triangle_smallest_angle(c0, c1, c2) == 0);
  CHECK(mco_triangle_smallest_angle(c1, c0, c2) == 0);
  mco_triangle_shape(c0, c0, c2, &q, &angle);
  CHECK(q == 0 && angle == 0);
  CHECK(mco_triangle_smallest_angle(c0, c0, c2) == 0);
  CHECK(mco_triangle_smallest_angle(c2, c0, c0) == 0);
  mco_triangle_shape(c1, c1, c1, &q, &angle);
  CHECK(q == 0 && angle == 0);
  CHECK(mco_triangle_smallest_angle(c1, c1, c1) == 0);
  /* random triangles: Q in (0, 1], the two smallest angles the same and
     the smallest of the three corner angles; Q the same for any order */
  uint64_t x = 99;
  int wrong = 0;
  for (int i = 0; i < 1000; ++i) {
    double p[3][3];
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) p[v][k] = uniform_pm1(&x);
    double q2, angle2;
    mco_triangle_shape(p[0], p[1], p[2], &q, &angle);
    mco_triangle_shape(p[1], p[2], p[0], &q2, &angle2);
    double radians = mco_triangle_smallest_angle(p[0], p[1], p[2]);
    double corners =
        fmin(mco_corner_angle(p[0], p[1], p[2]),
             fmin(mco_corner_angle(p[1], p[2], p[0]), mco_corner_angle(p[2], p[0], p[1])));
    if (!(q > 0 && q <= 1 + 1e-12) || !near(q, q2, 1e-12) || !near(angle, angle2, 1e-9)) ++wrong;
    if (!near(angle, radians * 180 / MCO_PI, 1e-6) || radians != corners) ++wrong;
    if (!(radians > 0 && radians <= MCO_PI / 3 + 1e-12)) ++wrong;
  }
  CHECK_EQ_I(wrong, 0);
}

/* mco_flip_geometry: a flat diamond flips (smallest angle atan(1/2)
   before, 2 atan(1/2) after, normals' cosines 1 and 1); a folded quad
   flips with the cosines 1/sqrt(2) before and 2/3 after (and its
   angles, 45 degrees and acos(3 / sqrt(15))); a quad whose
   corner u or v is reflex is refused (a new triangle would turn over),
   flat or tilted in space. */
static void test_flip_geometry(void) {
  const double u[3] = {0, 0, 0}, v[3] = {4, 0, 0}, x[3] = {2, 1, 0}, y[3] = {2, -1, 0};
  double before = -1, after = -1, cosines[2] = {0, 0};
  CHECK(mco_flip_geometry(u, v, x, y, &before, &after, cosines) == 1);
  CHECK(near(before, atan(0.5), 1e-12));
  CHECK(near(after, 2 * atan(0.5), 1e-12));
  CHECK(near(cosines[0], 1, 1e-12) && near(cosines[1], 1, 1e-12));
  /* cosines optional */
  before = after = -1;
  CHECK(mco_flip_geometry(u, v, x, y, &before, &after, NULL) == 1);
  CHECK(near(before, atan(0.5), 1e-12) && near(after, 2 * atan(0.5), 1e-12));
  /* the flipped diamond flipped back: the same angles the other way */
  CHECK(mco_flip_geometry(y, x, u, v, &before, &after, cosines) == 1);
  CHECK(near(before, 2 * atan(0.5), 1e-12) && near(after, atan(0.5), 1e-12));
  /* folded: y lifted out of the plane */
  const double fu[3] = {0, 0, 0}, fv[3] = {2, 0, 0}, fx[3] = {1, 1, 0}, fy[3] = {1, -1, 1};
  CHECK(mco_flip_geometry(fu, fv, fx, fy, &before, &after, cosines) == 1);
  CHECK(near(cosines[0], 1 / sqrt(2.0), 1e-12));
  CHECK(near(cosines[1], 2.0 / 3, 1e-12));
  /* before: the right isosceles u v x (45 degrees); after: u y x and
     y v x, both with sides sqrt(2), sqrt(3), sqrt(5) */
  CHECK(near(before, MCO_PI / 4, 1e-12));
  CHECK(near(after, acos(3 / sqrt(15.0)), 1e-12));
  /* reflex at u: u y x would face down */
  const double ru[3] = {0, 0, 0}, rv[3] = {4, 0, 0}, rx[3] = {-1, 2, 0}, ry[3] = {-1, -2, 0};
  before = after = -7;
  CHECK(mco_flip_geometry(ru, rv, rx, ry, &before, &after, cosines) == 0);
  /* reflex at v: y v x would face down */
  const double su[3] = {0, 0, 0}, sv[3] = {4, 0, 0}, sx[3] = {5, 2, 0}, sy[3] = {5, -2, 0};
  CHECK(mco_flip_geometry(su, sv, sx, sy, &before, &after, cosines) == 0);
  /* the same reflex quad in space (tilted): still refused */
  const double tu[3] = {0, 0, 0}, tv[3] = {4, 0, 4}, tx[3] = {-1, 2, -1}, ty[3] = {-1, -2, -1};
  CHECK(mco_flip_geometry(tu, tv, tx, ty, &before, &after, cosines) == 0);
}

/* mco_corner_cosine and mco_corner_angle: right, 60-degree, straight and
   zero angles; an edge of no length at a gives the cosine 1 and the angle
   exactly +0, whichever edge (or both); the cosine is that of the angle. */
static void test_corner_cosine_and_angle(void) {
  const double a[3] = {1, 1, 1}, b[3] = {3, 1, 1}, c[3] = {1, 4, 1};
  CHECK(near(mco_corner_cosine(a, b, c), 0, 1e-15));
  CHECK(near(mco_corner_angle(a, b, c), MCO_PI / 2, 1e-15));
  const double d[3] = {2, 1 + sqrt(3.0), 1};
  CHECK(near(mco_corner_cosine(a, b, d), 0.5, 1e-15));
  CHECK(near(mco_corner_angle(a, b, d), MCO_PI / 3, 1e-12));
  const double e[3] = {-5, 1, 1};
  CHECK(near(mco_corner_cosine(a, b, e), -1, 1e-15));
  CHECK(near(mco_corner_angle(a, b, e), MCO_PI, 1e-7));
  const double f[3] = {7, 1, 1};
  CHECK(near(mco_corner_cosine(a, b, f), 1, 1e-15));
  CHECK(mco_corner_angle(a, b, f) < 1e-7);
  /* no length */
  CHECK(mco_corner_cosine(a, a, c) == 1);
  CHECK(mco_corner_cosine(a, b, a) == 1);
  CHECK(mco_corner_cosine(a, a, a) == 1);
  double zero = mco_corner_angle(a, a, c);
  CHECK(zero == 0 && !signbit(zero));
  zero = mco_corner_angle(a, b, a);
  CHECK(zero == 0 && !signbit(zero));
  /* a tiny edge still has an angle */
  const double o[3] = {0, 0, 0}, g[3] = {1e-150, 0, 0}, h[3] = {0, 3, 0};
  CHECK(near(mco_corner_cosine(o, g, h), 0, 1e-15));
  CHECK(near(mco_corner_angle(o, g, h), MCO_PI / 2, 1e-12));
}

/* The inlines: the area and normal of a triangle, dot products and
   squared distances, a face's centroid and corners, a half-edge's length,
   the cluster diameter (0 for no clusters). */
static void test_inlines(void) {
  const double a[3] = {1, 2, 3}, b[3] = {4, 2, 3}, c[3] = {1, 6, 3};
  CHECK(mco_triangle_area(a, b, c) == 6);
  double n[3];
  mco_triangle_normal(a, b, c, n);
  CHECK(n[0] == 0 && n[1] == 0 && n[2] == 12);
  mco_triangle_normal(a, c, b, n);
  CHECK(n[0] == 0 && n[1] == 0 && n[2] == -12);
  CHECK(mco_dot3(a, b) == 4 + 4 + 9);
  CHECK(mco_distance2(b, c) == 25);
  const double p[] = {1, 2, 3, 4, 2, 3, 1, 6, 3, 0, 0, 0};
  const uint32_t f[] = {3, 0, 1, 0, 1, 2};
  mco_mesh m = make_mesh(p, 4, f, 2);
  double z[3];
  mco_face_centroid(&m, 1, z);
  CHECK(z[0] == 2 && z[1] == 10.0 / 3 && z[2] == 3);
  CHECK(mco_face_vertex(&m, 1, 2) == m.positions + 6);
  CHECK(mco_face_vertex(&m, 0, 0) == m.positions + 9);
  CHECK(mco_halfedge_length(&m, 3) == 3);                  /* 0 to 1 */
  CHECK(mco_halfedge_length(&m, 4) == 5);                  /* 1 to 2 */
  CHECK(mco_halfedge_length(&m, 5) == 4);                  /* 2 to 0 */
  CHECK(mco_halfedge_length(&m, 0) == sqrt(1.0 + 4 + 9));  /* 3 to 0 */
  CHECK(mco_halfedge_length(&m, 2) == sqrt(16.0 + 4 + 9)); /* 1 to 3 */
  mco_mesh_free(&m);
  CHECK(near(mco_cluster_diameter(MCO_PI * 100, 4), 10, 1e-12));
  CHECK(mco_cluster_diameter(5, 0) == 0);
}

/* mco_log and mco_exp: within 5 units in the last place of the C
   library's over the whole normal range, exact where they must be, the C
   library's at the edges (0, negative, infinite, NaN, underflow) */
static void test_log_exp(void) {
  uint64_t state = 12345;
  double worst_log = 0, worst_exp = 0;
  for (int i = 0; i < 200000; ++i) {
    double u = (double)(mco_splitmix_next(&state) >> 11) / 9007199254740992.0;
    double x = exp((u - 0.5) * 1400), y = (u - 0.5) * 1410;
    double l = log(x), ml = mco_log(x);
    if (l != 0)
      worst_log = fmax(worst_log, fabs(ml - l) / (nextafter(fabs(l), INFINITY) - fabs(l)));
    double ex = exp(y), me = mco_exp(y);
    if (ex > 0 && isfinite(ex))
      worst_exp = fmax(worst_exp, fabs(me - ex) / (nextafter(ex, INFINITY) - ex));
  }
  CHECK(worst_log <= 5 && worst_exp <= 5);
  CHECK(mco_log(1) == 0 && mco_exp(0) == 1 && mco_log(2) == log(2) && mco_log(0.5) == -log(2));
  CHECK(mco_log(0) == -INFINITY && isnan(mco_log(-1)) && mco_log(INFINITY) == INFINITY);
  CHECK(isnan(mco_log(NAN)) && isnan(mco_exp(NAN)));
  CHECK(mco_exp(-INFINITY) == 0 && mco_exp(INFINITY) == INFINITY && mco_exp(1000) == INFINITY);
  CHECK(mco_exp(-800) == exp(-800));
}

int main(void) {
  RUN(test_log_exp);
  RUN(test_triangle_closest);
  RUN(test_triangle_closest_random);
  RUN(test_segment_closest);
  RUN(test_triangle_shape);
  RUN(test_flip_geometry);
  RUN(test_corner_cosine_and_angle);
  RUN(test_inlines);
  FINISH();
}
