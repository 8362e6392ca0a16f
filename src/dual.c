/*
 * The coarse mesh as the dual of a clustering (../shared/METHOD.md section
 * 6): one vertex per cluster; for each input vertex, the clusters met
 * walking its fan counter-clockwise (consecutive repeats removed, cyclically
 * for an interior vertex) give a polygon: three clusters a triangle, m >= 4
 * an m-gon split into m - 2 triangles by the triangulation that maximises
 * the smallest angle (dynamic programming over the polygon). An open fan
 * (boundary vertex) of m >= 3 clusters gives an m-gon whose closing edge is
 * an output boundary edge. Each triangle keeps the input's orientation.
 *
 * In progress (issue 3): the conditions under which this dual is manifold
 * are not enforced yet; mco_dual_build counts what breaks them.
 */
#include "internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double corner_angle_cos(const double *a, const double *b, const double *c) {
  /* cosine of the angle at a in triangle a b c */
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
         v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2], vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (!(uu > 0) || !(vv > 0)) return 1;
  return (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / sqrt(uu * vv);
}

/* the smallest angle of a triangle, as the largest cosine (lower is better) */
static double worst_cos(const double *P, uint32_t a, uint32_t b, uint32_t c) {
  const double *pa = P + 3 * (size_t)a, *pb = P + 3 * (size_t)b, *pc = P + 3 * (size_t)c;
  double x = corner_angle_cos(pa, pb, pc), y = corner_angle_cos(pb, pc, pa),
         z = corner_angle_cos(pc, pa, pb);
  return x > y ? (x > z ? x : z) : (y > z ? y : z);
}

enum { MAX_POLYGON = 64 };

/* Triangulates polygon p[0..m) maximising the smallest angle; appends. */
static int triangulate(const double *P, const uint32_t *p, int m, mco_vec_u32 *out) {
  static const double none = 2;
  double best[MAX_POLYGON][MAX_POLYGON];
  int split[MAX_POLYGON][MAX_POLYGON];
  for (int len = 1; len < m; ++len)
    for (int i = 0; i + len < m; ++i) {
      int j = i + len;
      best[i][j] = len == 1 ? -2 : none; /* an edge has no triangle: the best possible */
      split[i][j] = -1;
      for (int k = i + 1; k < j; ++k) {
        double w = worst_cos(P, p[i], p[k], p[j]);
        if (best[i][k] > w) w = best[i][k];
        if (best[k][j] > w) w = best[k][j];
        if (w < best[i][j] || split[i][j] < 0) best[i][j] = w, split[i][j] = k;
      }
    }
  /* emit by an explicit stack */
  int stack[2 * MAX_POLYGON], top = 0;
  stack[top++] = 0, stack[top++] = m - 1;
  while (top) {
    int j = stack[--top], i = stack[--top];
    if (j - i < 2) continue;
    int k = split[i][j];
    if (!mco_vec_u32_grow(out, 3)) return 0;
    out->data[out->size++] = p[i], out->data[out->size++] = p[k], out->data[out->size++] = p[j];
    stack[top++] = i, stack[top++] = k, stack[top++] = k, stack[top++] = j;
  }
  return 1;
}

mco_result mco_dual_build(const mco_mesh *mesh, const mco_topology *t, const uint32_t *cluster,
                          const double *cluster_position, uint32_t cluster_count,
                          mco_vec_u32 *triangles, mco_dual_defects *defects, uint8_t *skipped) {
  memset(defects, 0, sizeof *defects);
  uint32_t polygon[MAX_POLYGON];
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
    uint32_t begin = t->fan_offsets[v], end = t->fan_offsets[v + 1];
    if (begin == end) continue;
    int m = 0, skip = 0;
    for (uint32_t i = begin; i < end; ++i) {
      uint32_t c = cluster[t->fan_faces[i]];
      if (c == MCO_NONE || c >= cluster_count) {
        skip = 1;
        break;
      }
      if (m > 0 && polygon[m - 1] == c) continue;
      if (m == MAX_POLYGON) {
        skip = 1;
        defects->oversized_polygons++;
        for (int a = 0; skipped && a < m; ++a) skipped[polygon[a]] = 1;
        break;
      }
      polygon[m++] = c;
    }
    if (skip) continue;
    int boundary = (t->vertex_flags[v] & MCO_VERTEX_BOUNDARY) != 0;
    if (!boundary && m > 1 && polygon[m - 1] == polygon[0]) --m;
    if (m < 3) continue;
    /* a cluster twice around one vertex: the dual cannot be manifold here */
    int repeated = 0;
    for (int a = 0; a < m && !repeated; ++a)
      for (int b = a + 1; b < m; ++b) repeated |= polygon[a] == polygon[b];
    if (repeated) {
      defects->repeated_cluster_vertices++;
      for (int a = 0; skipped && a < m; ++a) skipped[polygon[a]] = 1;
      continue;
    }
    if (m > 3) defects->polygons++;
    if (!triangulate(cluster_position, polygon, m, triangles)) return MCO_ERROR_OUT_OF_MEMORY;
  }
  return MCO_OK;
}

/* z[4 c .. 4 c + 2]: the mass centroid of cluster c, z[4 c + 3] its weight. */
static void cluster_centroids(const mco_mesh *mesh, const uint32_t *cluster, const double *weight,
                              const double *centroid, uint32_t cluster_count, double *z) {
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    uint32_t c = cluster[f];
    if (c == MCO_NONE) continue;
    double *a = z + 4 * (size_t)c;
    for (int k = 0; k < 3; ++k) a[k] += weight[f] * centroid[3 * (size_t)f + k];
    a[3] += weight[f];
  }
  for (uint32_t c = 0; c < cluster_count; ++c)
    for (int k = 0; k < 3; ++k)
      z[4 * (size_t)c + k] /= z[4 * (size_t)c + 3] > 0 ? z[4 * (size_t)c + 3] : 1;
}

mco_result mco_place_at_vertices(const mco_mesh *mesh, const uint32_t *cluster,
                                 const double *weight, const double *centroid_uncentred,
                                 uint32_t cluster_count, double *position) {
  /* z_i, then the input vertex of the cluster's faces nearest to it that no
     other cluster has taken (clusters in index order) */
  double *z = (double *)mco_calloc_array(4 * (size_t)cluster_count + 1, sizeof(double));
  uint32_t *best = (uint32_t *)mco_alloc_array((size_t)cluster_count + 1, sizeof(uint32_t));
  double *best_d = (double *)mco_alloc_array((size_t)cluster_count + 1, sizeof(double));
  uint8_t *taken = (uint8_t *)mco_calloc_array((size_t)mesh->vertex_count + 1, 1);
  if (!z || !best || !best_d || !taken) {
    free(z);
    free(best);
    free(best_d);
    free(taken);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  cluster_centroids(mesh, cluster, weight, centroid_uncentred, cluster_count, z);
  mco_result r = MCO_OK;
  for (int round = 0; round < 8; ++round) {
    uint32_t unplaced = 0;
    for (uint32_t c = 0; c < cluster_count; ++c) best[c] = MCO_NONE, best_d[c] = 0;
    for (uint32_t f = 0; f < mesh->face_count; ++f) {
      uint32_t c = cluster[f];
      if (c == MCO_NONE || z[4 * (size_t)c + 3] < 0) continue; /* placed: weight marked negative */
      for (int k = 0; k < 3; ++k) {
        uint32_t u = mesh->indices[3 * (size_t)f + (size_t)k];
        if (taken[u]) continue;
        const double *p = mesh->positions + 3 * (size_t)u, *q = z + 4 * (size_t)c;
        double d = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                   (p[2] - q[2]) * (p[2] - q[2]);
        if (best[c] == MCO_NONE || d < best_d[c] || (d == best_d[c] && u < best[c]))
          best[c] = u, best_d[c] = d;
      }
    }
    for (uint32_t c = 0; c < cluster_count; ++c) {
      if (z[4 * (size_t)c + 3] < 0) continue;
      uint32_t u = best[c];
      if (u == MCO_NONE || taken[u]) {
        ++unplaced;
        continue;
      }
      taken[u] = 1;
      memcpy(position + 3 * (size_t)c, mesh->positions + 3 * (size_t)u, 3 * sizeof(double));
      z[4 * (size_t)c + 3] = -1;
    }
    if (!unplaced) break;
    if (round == 7) r = MCO_ERROR_INVALID_ARGUMENT; /* a cluster whose every vertex others took */
  }
  free(z);
  free(best);
  free(best_d);
  free(taken);
  return r;
}

mco_result mco_place_on_surface(const mco_mesh *mesh, const uint32_t *cluster, const double *weight,
                                const double *centroid_uncentred, uint32_t cluster_count,
                                double *position) {
  double *z = (double *)mco_calloc_array(4 * (size_t)cluster_count + 1, sizeof(double));
  double *best = (double *)mco_alloc_array((size_t)cluster_count + 1, sizeof(double));
  if (!z || !best) {
    free(z);
    free(best);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  cluster_centroids(mesh, cluster, weight, centroid_uncentred, cluster_count, z);
  for (uint32_t c = 0; c < cluster_count; ++c) best[c] = INFINITY;
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    uint32_t c = cluster[f];
    if (c == MCO_NONE) continue;
    const uint32_t *t = mesh->indices + 3 * (size_t)f;
    double q[3];
    double d = mco_triangle_closest(z + 4 * (size_t)c, mesh->positions + 3 * (size_t)t[0],
                                    mesh->positions + 3 * (size_t)t[1],
                                    mesh->positions + 3 * (size_t)t[2], q);
    if (d < best[c]) {
      best[c] = d;
      memcpy(position + 3 * (size_t)c, q, sizeof q);
    }
  }
  free(z);
  free(best);
  return MCO_OK;
}

mco_result mco_place_on_boundary(const mco_mesh *mesh, const mco_topology *t,
                                 const uint32_t *cluster, uint32_t cluster_count,
                                 double *position) {
  double *best = (double *)mco_alloc_array((size_t)cluster_count + 1, sizeof(double));
  double *moved = (double *)mco_alloc_array(3 * (size_t)cluster_count + 1, sizeof(double));
  if (!best || !moved) {
    free(best);
    free(moved);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t c = 0; c < cluster_count; ++c) best[c] = INFINITY;
  const uint32_t *idx = mesh->indices;
  for (size_t h = 0; h < 3 * (size_t)mesh->face_count; ++h) {
    uint32_t c = cluster[h / 3];
    if (t->opposite[h] != MCO_NONE || c == MCO_NONE) continue;
    const double *a = mesh->positions + 3 * (size_t)idx[h],
                 *b = mesh->positions + 3 * (size_t)idx[h - h % 3 + (h % 3 + 1) % 3];
    const double *p = position + 3 * (size_t)c;
    /* the point of segment ab nearest p */
    double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double ap[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
    double len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
    double u = len2 > 0 ? (ab[0] * ap[0] + ab[1] * ap[1] + ab[2] * ap[2]) / len2 : 0;
    u = u < 0 ? 0 : u > 1 ? 1 : u;
    double q[3] = {a[0] + u * ab[0], a[1] + u * ab[1], a[2] + u * ab[2]};
    double d = (q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) +
               (q[2] - p[2]) * (q[2] - p[2]);
    if (d < best[c]) {
      best[c] = d;
      memcpy(moved + 3 * (size_t)c, q, sizeof q);
    }
  }
  for (uint32_t c = 0; c < cluster_count; ++c)
    if (best[c] < INFINITY)
      memcpy(position + 3 * (size_t)c, moved + 3 * (size_t)c, 3 * sizeof(double));
  free(best);
  free(moved);
  return MCO_OK;
}

/* Eigen-decomposition of a symmetric 3x3 matrix by Jacobi rotations:
   a becomes diagonal (the eigenvalues), v holds the eigenvectors as columns. */
static void jacobi3(double a[3][3], double v[3][3]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) v[i][j] = i == j;
  for (int sweep = 0; sweep < 32; ++sweep) {
    double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (off < 1e-30 * (a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2]) || off == 0)
      return;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0) continue;
        double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        double t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1));
        double c = 1 / sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) {
          double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq, a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk, a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq, v[k][q] = s * vkp + c * vkq;
        }
      }
  }
}

mco_result mco_place_qem(const mco_mesh *mesh, const uint32_t *cluster, const double *weight,
                         const double *centroid_uncentred, uint32_t cluster_count,
                         double *position) {
  /* per cluster: A = sum w n n^T, b = sum w (n . x) n, and the mass
     centroid z; the placement x = z + A^+ (b - A z) with the singular
     values below 1e-3 of the largest dropped (METHOD.md section 7) */
  double *q = (double *)mco_calloc_array(9 * (size_t)cluster_count + 1, sizeof(double));
  double *z = (double *)mco_calloc_array(4 * (size_t)cluster_count + 1, sizeof(double));
  double *radius = (double *)mco_calloc_array((size_t)cluster_count + 1, sizeof(double));
  if (!q || !z || !radius) {
    free(q);
    free(z);
    free(radius);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  cluster_centroids(mesh, cluster, weight, centroid_uncentred, cluster_count, z);
  mco_result r =
      mco_place_on_surface(mesh, cluster, weight, centroid_uncentred, cluster_count, position);
  for (uint32_t f = 0; r == MCO_OK && f < mesh->face_count; ++f) {
    uint32_t c = cluster[f];
    if (c == MCO_NONE) continue;
    const uint32_t *t = mesh->indices + 3 * (size_t)f;
    const double *a = mesh->positions + 3 * (size_t)t[0], *b = mesh->positions + 3 * (size_t)t[1],
                 *d = mesh->positions + 3 * (size_t)t[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
           v[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    double nrm[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                     u[0] * v[1] - u[1] * v[0]};
    double len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    /* how far the cluster reaches from its centroid: for the fallback */
    for (int k = 0; k < 3; ++k) {
      const double *p = mesh->positions + 3 * (size_t)t[k], *zc = z + 4 * (size_t)c;
      double e = (p[0] - zc[0]) * (p[0] - zc[0]) + (p[1] - zc[1]) * (p[1] - zc[1]) +
                 (p[2] - zc[2]) * (p[2] - zc[2]);
      if (e > radius[c]) radius[c] = e;
    }
    if (!(len > 0)) continue;
    for (int k = 0; k < 3; ++k) nrm[k] /= len;
    double area = 0.5 * len, offset = nrm[0] * a[0] + nrm[1] * a[1] + nrm[2] * a[2];
    double *qc = q + 9 * (size_t)c;
    qc[0] += area * nrm[0] * nrm[0], qc[1] += area * nrm[0] * nrm[1],
        qc[2] += area * nrm[0] * nrm[2];
    qc[3] += area * nrm[1] * nrm[1], qc[4] += area * nrm[1] * nrm[2],
        qc[5] += area * nrm[2] * nrm[2];
    qc[6] += area * offset * nrm[0], qc[7] += area * offset * nrm[1],
        qc[8] += area * offset * nrm[2];
  }
  for (uint32_t c = 0; r == MCO_OK && c < cluster_count; ++c) {
    const double *qc = q + 9 * (size_t)c, *zc = z + 4 * (size_t)c;
    double A[3][3] = {{qc[0], qc[1], qc[2]}, {qc[1], qc[3], qc[4]}, {qc[2], qc[4], qc[5]}};
    double rhs[3];
    for (int i = 0; i < 3; ++i)
      rhs[i] = qc[6 + i] - (A[i][0] * zc[0] + A[i][1] * zc[1] + A[i][2] * zc[2]);
    double E[3][3], V[3][3];
    memcpy(E, A, sizeof E);
    jacobi3(E, V);
    double largest = fabs(E[0][0]);
    for (int i = 1; i < 3; ++i)
      if (fabs(E[i][i]) > largest) largest = fabs(E[i][i]);
    if (!(largest > 0)) continue;
    double x[3] = {zc[0], zc[1], zc[2]};
    for (int i = 0; i < 3; ++i) {
      double lambda = E[i][i];
      if (fabs(lambda) < 1e-3 * largest) continue;
      double proj = V[0][i] * rhs[0] + V[1][i] * rhs[1] + V[2][i] * rhs[2];
      for (int k = 0; k < 3; ++k) x[k] += V[k][i] * proj / lambda;
    }
    /* within half the cluster's reach of its centroid, else the constrained centroid stays */
    double dx[3] = {x[0] - zc[0], x[1] - zc[1], x[2] - zc[2]};
    if (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2] <= 0.25 * radius[c])
      memcpy(position + 3 * (size_t)c, x, sizeof x);
  }
  free(q);
  free(z);
  free(radius);
  return r;
}
