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
