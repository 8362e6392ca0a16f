/*
 * Geometry kernels every stage uses: the closest point of a triangle and of
 * a segment, a triangle's shape (Q and smallest angle), the geometry of
 * an edge flip, and log and exp by plain arithmetic.
 */
#include "common/common.h"

#include <math.h>
#include <string.h>

double mco_triangle_closest(const double *p, const double *a, const double *b, const double *c,
                            double *q) {
  double ab[3], ac[3], ap[3];
  for (int k = 0; k < 3; ++k) ab[k] = b[k] - a[k], ac[k] = c[k] - a[k], ap[k] = p[k] - a[k];
  double d1 = mco_dot3(ab, ap), d2 = mco_dot3(ac, ap);
  if (d1 <= 0 && d2 <= 0) {
    memcpy(q, a, 3 * sizeof(double));
  } else {
    double bp[3], cp[3];
    for (int k = 0; k < 3; ++k) bp[k] = p[k] - b[k], cp[k] = p[k] - c[k];
    double d3 = mco_dot3(ab, bp), d4 = mco_dot3(ac, bp), d5 = mco_dot3(ab, cp),
           d6 = mco_dot3(ac, cp);
    double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
    if (d3 >= 0 && d4 <= d3) {
      memcpy(q, b, 3 * sizeof(double));
    } else if (d6 >= 0 && d5 <= d6) {
      memcpy(q, c, 3 * sizeof(double));
    } else if (vc <= 0 && d1 >= 0 && d3 <= 0) {
      double v = d1 / (d1 - d3);
      for (int k = 0; k < 3; ++k) q[k] = a[k] + v * ab[k];
    } else if (vb <= 0 && d2 >= 0 && d6 <= 0) {
      double w = d2 / (d2 - d6);
      for (int k = 0; k < 3; ++k) q[k] = a[k] + w * ac[k];
    } else if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
      double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
      for (int k = 0; k < 3; ++k) q[k] = b[k] + w * (c[k] - b[k]);
    } else {
      double sum = va + vb + vc;
      double v = sum != 0 ? vb / sum : 0, w = sum != 0 ? vc / sum : 0;
      for (int k = 0; k < 3; ++k) q[k] = a[k] + ab[k] * v + ac[k] * w;
    }
  }
  double e[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
  return mco_dot3(e, e);
}

int mco_flip_geometry(const double *u, const double *v, const double *x, const double *y,
                      double *old_angle, double *new_angle, double *cosines) {
  double n1[3], n2[3], n3[3], n4[3];
  mco_triangle_normal(u, v, x, n1);
  mco_triangle_normal(v, u, y, n2);
  mco_triangle_normal(u, y, x, n3);
  mco_triangle_normal(y, v, x, n4);
  double quad[3] = {n1[0] + n2[0], n1[1] + n2[1], n1[2] + n2[2]};
  if (!(mco_dot3(n3, quad) > 0) || !(mco_dot3(n4, quad) > 0)) return 0;
  *old_angle = fmin(mco_triangle_smallest_angle(u, v, x), mco_triangle_smallest_angle(v, u, y));
  *new_angle = fmin(mco_triangle_smallest_angle(u, y, x), mco_triangle_smallest_angle(y, v, x));
  if (cosines) {
    cosines[0] = mco_dot3(n1, n2) / sqrt(mco_dot3(n1, n1) * mco_dot3(n2, n2));
    cosines[1] = mco_dot3(n3, n4) / sqrt(mco_dot3(n3, n3) * mco_dot3(n4, n4));
  }
  return 1;
}

void mco_triangle_shape(const double *a, const double *b, const double *c, double *q_out,
                        double *angle_out) {
  const double *p[3] = {a, b, c};
  double len[3];
  for (int k = 0; k < 3; ++k) {
    const double *x = p[k], *y = p[(k + 1) % 3];
    double e[3] = {y[0] - x[0], y[1] - x[1], y[2] - x[2]};
    len[k] = sqrt(mco_dot3(e, e));
  }
  double area = mco_triangle_area(a, b, c);
  double half = (len[0] + len[1] + len[2]) / 2;
  double longest =
      len[0] > len[1] ? (len[0] > len[2] ? len[0] : len[2]) : (len[1] > len[2] ? len[1] : len[2]);
  *q_out = half > 0 && longest > 0 ? 6 / sqrt(3.0) * area / (half * longest) : 0;
  /* the smallest angle, opposite the shortest edge (law of cosines) */
  double smallest = INFINITY;
  for (int k = 0; k < 3; ++k) {
    double x = len[k], y = len[(k + 1) % 3], z = len[(k + 2) % 3];
    double cosine = y > 0 && z > 0 ? (y * y + z * z - x * x) / (2 * y * z) : 1;
    cosine = cosine > 1 ? 1 : cosine < -1 ? -1 : cosine;
    double angle = acos(cosine) * 180 / MCO_PI;
    if (angle < smallest) smallest = angle;
  }
  *angle_out = smallest;
}

double mco_triangle_smallest_angle(const double *a, const double *b, const double *c) {
  double x = mco_corner_angle(a, b, c), y = mco_corner_angle(b, c, a),
         z = mco_corner_angle(c, a, b);
  /* an edge without length makes the triangle's smallest angle 0 */
  return fmin(x, fmin(y, z));
}

double mco_segment_closest(const double *p, const double *a, const double *b, double *q) {
  double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
         u[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  double dd = mco_dot3(d, d), s = dd > 0 ? mco_dot3(u, d) / dd : 0;
  s = s < 0 ? 0 : s > 1 ? 1 : s;
  double e = 0;
  for (int k = 0; k < 3; ++k) q[k] = a[k] + s * d[k], e += (p[k] - q[k]) * (p[k] - q[k]);
  return e;
}

/* ln 2 in two parts, the first with its low bits zero, so that e ln 2 is
   exact in its first part (fdlibm's split) */
#define LN2_HI 6.93147180369123816490e-01
#define LN2_LO 1.90821492927058770002e-10

double mco_log(double x) {
  if (!(x > 0) || isinf(x)) return log(x); /* 0, negative, infinite, NaN: as the C library */
  int e;
  double m = frexp(x, &e); /* exact: x = m 2^e, m in [1/2, 1) */
  if (m < 0.70710678118654752440) m *= 2, --e;
  /* log m = 2 atanh s, s = (m - 1) / (m + 1), |s| < 0.172: s^29 / 29 < 1e-23 */
  double s = (m - 1) / (m + 1), s2 = s * s, term = s, sum = 0;
  for (int k = 1; k <= 27; k += 2, term *= s2) sum += term / k;
  return e * LN2_HI + (e * LN2_LO + 2 * sum);
}

double mco_exp(double x) {
  if (!(x > -708 && x < 709)) return exp(x); /* below the normal range, overflow, NaN */
  double k = floor(x / (LN2_HI + LN2_LO) + 0.5);
  double r = (x - k * LN2_HI) - k * LN2_LO; /* |r| < 0.347: r^18 / 18! < 1e-23 */
  double term = 1, sum = 1;
  for (int i = 1; i <= 17; ++i) term *= r / i, sum += term;
  return ldexp(sum, (int)k); /* exact */
}
