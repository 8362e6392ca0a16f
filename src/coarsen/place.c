/*
 * The placement of the dual's vertices (docs/method.md section 7): at the
 * point of each cluster's own faces nearest its mass centroid (the
 * constrained centroid), at the minimum of its faces' quadrics (ACVD's QEM
 * placement) or at an input vertex (the paper's); onto the input boundary
 * for clusters that hold boundary edges; no two at one position; and the
 * relaxation of the vertices on their clusters' faces. Last, the placement
 * the options ask for over the working mesh, which the repairs and the
 * pipeline use, and its redo for the clusters the collapses merged.
 */
#include "coarsen/stages.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* on_edge[c] = 1 for every cluster that holds an input boundary edge. */
static void mark_boundary_clusters(const mco_mesh *mesh, const mco_topology *t,
                                   const uint32_t *cluster, uint8_t *on_edge) {
  for (size_t h = 0; h < 3 * (size_t)mesh->face_count; ++h)
    if (t->opposite[h] == MCO_NONE && cluster[h / 3] != MCO_NONE) on_edge[cluster[h / 3]] = 1;
}

/* z[4 c .. 4 c + 2]: the mass centroid of cluster c, z[4 c + 3] its weight
   (of the clusters marked in `only`, or all). */
static void cluster_centroids(const mco_mesh *mesh, const uint32_t *cluster, const double *weight,
                              uint32_t cluster_count, const uint8_t *only, double *z) {
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    uint32_t c = cluster[f];
    if (c == MCO_NONE || (only && !only[c])) continue;
    double *a = z + 4 * (size_t)c;
    double x[3];
    mco_face_centroid(mesh, f, x);
    for (int k = 0; k < 3; ++k) a[k] += weight[f] * x[k];
    a[3] += weight[f];
  }
  for (uint32_t c = 0; c < cluster_count; ++c)
    for (int k = 0; k < 3; ++k)
      z[4 * (size_t)c + k] /= z[4 * (size_t)c + 3] > 0 ? z[4 * (size_t)c + 3] : 1;
}

mco_result mco_place_at_vertices(const mco_mesh *mesh, const uint32_t *cluster,
                                 const double *weight, uint32_t cluster_count, double *position) {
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
  cluster_centroids(mesh, cluster, weight, cluster_count, NULL, z);
  /* a cluster without faces (merged away) has no vertex to take: left as
     it is, marked placed */
  for (uint32_t c = 0; c < cluster_count; ++c) best[c] = MCO_NONE;
  for (uint32_t f = 0; f < mesh->face_count; ++f)
    if (cluster[f] != MCO_NONE) best[cluster[f]] = 0;
  for (uint32_t c = 0; c < cluster_count; ++c)
    if (best[c] == MCO_NONE) z[4 * (size_t)c + 3] = -1;
  uint32_t unplaced = 1;
  for (int round = 0; round < 8 && unplaced; ++round) {
    unplaced = 0;
    for (uint32_t c = 0; c < cluster_count; ++c) best[c] = MCO_NONE, best_d[c] = 0;
    for (uint32_t f = 0; f < mesh->face_count; ++f) {
      uint32_t c = cluster[f];
      if (c == MCO_NONE || z[4 * (size_t)c + 3] < 0) continue; /* placed: weight marked negative */
      for (int k = 0; k < 3; ++k) {
        uint32_t u = mesh->indices[3 * (size_t)f + (size_t)k];
        if (taken[u]) continue;
        const double *p = mesh->positions + 3 * (size_t)u, *q = z + 4 * (size_t)c;
        double d = mco_distance2(p, q);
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
  }
  /* a cluster whose every vertex others took: the point of its faces
     nearest its centroid */
  for (uint32_t c = 0; unplaced && c < cluster_count; ++c) best_d[c] = INFINITY;
  for (uint32_t f = 0; unplaced && f < mesh->face_count; ++f) {
    uint32_t c = cluster[f];
    if (c == MCO_NONE || z[4 * (size_t)c + 3] < 0) continue;
    double q[3],
        d = mco_triangle_closest(z + 4 * (size_t)c, mco_face_vertex(mesh, f, 0),
                                 mco_face_vertex(mesh, f, 1), mco_face_vertex(mesh, f, 2), q);
    if (d < best_d[c]) best_d[c] = d, memcpy(position + 3 * (size_t)c, q, sizeof q);
  }
  mco_result r = MCO_OK;
  free(z);
  free(best);
  free(best_d);
  free(taken);
  return r;
}

/* What mco_place_on_surface's ranges of clusters share. */
typedef struct surface_job {
  const mco_mesh *mesh;
  const double *weight;
  const uint8_t *only;
  const uint32_t *start, *faces; /* each cluster's faces, in order */
  double *position;
} surface_job;

/* The point of faces[b .. e) nearest `target` into out (the first face's
   on a tie; out as it was where there is none). */
static void nearest_on_faces(const mco_mesh *m, const uint32_t *faces, uint32_t b, uint32_t e,
                             const double *target, double *out) {
  double best = INFINITY;
  for (uint32_t i = b; i < e; ++i) {
    double q[3], d = mco_triangle_closest(target, mco_face_vertex(m, faces[i], 0),
                                          mco_face_vertex(m, faces[i], 1),
                                          mco_face_vertex(m, faces[i], 2), q);
    if (d < best) best = d, memcpy(out, q, sizeof q);
  }
}

/* Clusters [begin, end): the mass centroid of each one's faces, summed in
   face order, then the point of those faces nearest it (the first face's
   on a tie). */
static void surface_range(void *ctx, uint32_t begin, uint32_t end) {
  const surface_job *j = (const surface_job *)ctx;
  const mco_mesh *m = j->mesh;
  for (uint32_t c = begin; c < end; ++c) {
    uint32_t b = j->start[c], e = j->start[c + 1];
    if ((j->only && !j->only[c]) || b == e) continue;
    double z[3] = {0, 0, 0}, w = 0;
    for (uint32_t i = b; i < e; ++i) {
      uint32_t f = j->faces[i];
      double x[3];
      mco_face_centroid(m, f, x);
      for (int k = 0; k < 3; ++k) z[k] += j->weight[f] * x[k];
      w += j->weight[f];
    }
    for (int k = 0; k < 3; ++k) z[k] /= w > 0 ? w : 1;
    nearest_on_faces(m, j->faces, b, e, z, j->position + 3 * (size_t)c);
  }
}

/* Clusters a thread takes at least. */
enum { CLUSTER_GRAIN = 512 };

/* mco_place_on_surface on this thread: the same sums and ties, face by
   face. */
static mco_result surface_serial(const mco_mesh *mesh, const uint32_t *cluster,
                                 const double *weight, uint32_t cluster_count, const uint8_t *only,
                                 double *position) {
  double *z = (double *)mco_calloc_array(4 * (size_t)cluster_count + 1, sizeof(double));
  double *best = (double *)mco_alloc_array((size_t)cluster_count + 1, sizeof(double));
  if (!z || !best) {
    free(z);
    free(best);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  cluster_centroids(mesh, cluster, weight, cluster_count, only, z);
  for (uint32_t c = 0; c < cluster_count; ++c) best[c] = INFINITY;
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    uint32_t c = cluster[f];
    if (c == MCO_NONE || (only && !only[c])) continue;
    const uint32_t *t = mesh->indices + 3 * (size_t)f;
    double q[3];
    double d = mco_triangle_closest(z + 4 * (size_t)c, mesh->positions + 3 * (size_t)t[0],
                                    mesh->positions + 3 * (size_t)t[1],
                                    mesh->positions + 3 * (size_t)t[2], q);
    if (d < best[c]) best[c] = d, memcpy(position + 3 * (size_t)c, q, sizeof q);
  }
  free(z);
  free(best);
  return MCO_OK;
}

mco_result mco_place_on_surface(const mco_mesh *mesh, const uint32_t *cluster, const double *weight,
                                uint32_t cluster_count, const uint8_t *only, int threads,
                                double *position) {
  /* on threads: each cluster's faces listed, then the clusters in ranges
     (the grouping costs more than it saves on one) */
  if (mco_parallel_parts(threads, cluster_count, CLUSTER_GRAIN) == 1)
    return surface_serial(mesh, cluster, weight, cluster_count, only, position);
  uint32_t *start = (uint32_t *)mco_calloc_array((size_t)cluster_count + 2, sizeof(uint32_t));
  uint32_t *faces = (uint32_t *)mco_alloc_array((size_t)mesh->face_count + 1, sizeof(uint32_t));
  int ok = start && faces &&
           mco_group_items_on(cluster, mesh->face_count, cluster_count, threads, start, faces);
  if (ok) {
    surface_job job = {mesh, weight, only, start, faces, position};
    mco_parallel_for(threads, cluster_count, CLUSTER_GRAIN, surface_range, &job);
  }
  free(start);
  free(faces);
  return ok ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
}

/* The bits of a coordinate, the same for 0 and -0 (which compare equal). */
static uint64_t coordinate_bits(double x) {
  uint64_t bits;
  if (x == 0) x = 0;
  memcpy(&bits, &x, sizeof bits);
  return bits;
}

/* moving[c] = 1 for every point c of position[0 .. 3 count) that equals a
   point of lower index (so one of each group of equal points stays),
   *marked their count: by a hash of the points, sorted (a radix sort, in
   index order among equal hashes), the points of one hash compared. scratch
   holds 2 count values. 0 out of memory. */
static int mark_coincident(const double *position, uint32_t count, uint64_t *scratch,
                           uint8_t *moving, uint32_t *marked) {
  memset(moving, 0, count);
  *marked = 0;
  for (uint32_t c = 0; c < count; ++c) {
    const double *p = position + 3 * (size_t)c;
    uint64_t hash = 0;
    for (int k = 0; k < 3; ++k) hash = mco_splitmix64(hash ^ coordinate_bits(p[k]));
    scratch[2 * (size_t)c] = hash, scratch[2 * (size_t)c + 1] = c;
  }
  if (!mco_radix_sort(scratch, count, 2, 0)) return 0;
  for (uint32_t i = 0, j; i < count; i = j) {
    for (j = i + 1; j < count && scratch[2 * (size_t)j] == scratch[2 * (size_t)i]; ++j) {
    }
    for (uint32_t b = i + 1; b < j; ++b) {
      const double *q = position + 3 * (size_t)scratch[2 * (size_t)b + 1];
      for (uint32_t a = i; a < b; ++a) {
        const double *p = position + 3 * (size_t)scratch[2 * (size_t)a + 1];
        if (p[0] == q[0] && p[1] == q[1] && p[2] == q[2]) {
          moving[scratch[2 * (size_t)b + 1]] = 1, ++*marked;
          break;
        }
      }
    }
  }
  return 1;
}

mco_result mco_place_apart(const mco_mesh *mesh, const mco_topology *t, const uint32_t *cluster,
                           const double *weight, uint32_t cluster_count, double *position) {
  uint64_t *order = (uint64_t *)mco_alloc_array(2 * (size_t)cluster_count + 1, sizeof(uint64_t));
  uint8_t *moving = (uint8_t *)mco_alloc_array((size_t)cluster_count + 1, 1);
  uint8_t *edge = (uint8_t *)mco_calloc_array((size_t)cluster_count + 1, 1);
  double *z = (double *)mco_alloc_array(4 * (size_t)cluster_count + 1, sizeof(double));
  double *best = (double *)mco_alloc_array((size_t)cluster_count + 1, sizeof(double));
  mco_result r = order && moving && edge && z && best ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) mark_boundary_clusters(mesh, t, cluster, edge);
  /* a few rounds: a moved vertex could (in theory) land on another */
  for (int round = 0; r == MCO_OK && round < 4; ++round) {
    uint32_t count = 0;
    if (!mark_coincident(position, cluster_count, order, moving, &count)) {
      r = MCO_ERROR_OUT_OF_MEMORY;
      break;
    }
    if (!count) break;
    memset(z, 0, sizeof(double) * 4 * cluster_count);
    cluster_centroids(mesh, cluster, weight, cluster_count, moving, z);
    for (uint32_t c = 0; c < cluster_count; ++c) best[c] = INFINITY;
    for (uint32_t f = 0; f < mesh->face_count; ++f) {
      uint32_t c = cluster[f];
      if (c == MCO_NONE || !moving[c]) continue;
      const uint32_t *v = mesh->indices + 3 * (size_t)f;
      for (uint32_t k = 0; k < (edge[c] ? 3u : 1u); ++k) {
        double q[3];
        if (edge[c]) {
          /* on the input boundary: the midpoint of one of its boundary edges */
          if (t->opposite[3 * (size_t)f + k] != MCO_NONE) continue;
          const double *a = mesh->positions + 3 * (size_t)v[k],
                       *b = mesh->positions + 3 * (size_t)v[(k + 1) % 3];
          for (int j = 0; j < 3; ++j) q[j] = 0.5 * (a[j] + b[j]);
        } else {
          mco_face_centroid(mesh, f, q);
        }
        double d = mco_distance2(q, z + 4 * (size_t)c);
        if (d < best[c]) {
          best[c] = d;
          memcpy(position + 3 * (size_t)c, q, sizeof q);
        }
      }
    }
  }
  free(order);
  free(moving);
  free(edge);
  free(z);
  free(best);
  return r;
}

/* Moves the vertex of each cluster that holds input boundary edges onto
   them: the point of its boundary edges nearest where it was placed
   (docs/method.md section 7: the output boundary follows the input's); with
   `only`, those of the clusters marked there. */
static mco_result place_on_boundary(const mco_mesh *mesh, const mco_topology *t,
                                    const uint32_t *cluster, uint32_t cluster_count,
                                    const uint8_t *only, double *position) {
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
    if (t->opposite[h] != MCO_NONE || c == MCO_NONE || (only && !only[c])) continue;
    const double *a = mesh->positions + 3 * (size_t)idx[h],
                 *b = mesh->positions + 3 * (size_t)idx[mco_halfedge_next(h)];
    const double *p = position + 3 * (size_t)c;
    /* the point of segment ab nearest p */
    double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double ap[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
    double len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
    double u = len2 > 0 ? (ab[0] * ap[0] + ab[1] * ap[1] + ab[2] * ap[2]) / len2 : 0;
    u = u < 0 ? 0 : u > 1 ? 1 : u;
    double q[3] = {a[0] + u * ab[0], a[1] + u * ab[1], a[2] + u * ab[2]};
    double d = mco_distance2(q, p);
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
                         uint32_t cluster_count, double *position) {
  /* per cluster: A = sum w n n^T, b = sum w (n . x) n, and the mass
     centroid z; the placement x = z + A^+ (b - A z) with the singular
     values below 1e-3 of the largest dropped (docs/method.md section 7) */
  double *q = (double *)mco_calloc_array(9 * (size_t)cluster_count + 1, sizeof(double));
  double *z = (double *)mco_calloc_array(4 * (size_t)cluster_count + 1, sizeof(double));
  double *radius = (double *)mco_calloc_array((size_t)cluster_count + 1, sizeof(double));
  if (!q || !z || !radius) {
    free(q);
    free(z);
    free(radius);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  cluster_centroids(mesh, cluster, weight, cluster_count, NULL, z);
  mco_result r = mco_place_on_surface(mesh, cluster, weight, cluster_count, NULL, 1, position);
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
      double e = mco_distance2(mesh->positions + 3 * (size_t)t[k], z + 4 * (size_t)c);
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
    if (mco_distance2(x, zc) <= 0.25 * radius[c]) memcpy(position + 3 * (size_t)c, x, sizeof x);
  }
  free(q);
  free(z);
  free(radius);
  return r;
}

/* What mco_relax_on_clusters' ranges of clusters share. */
typedef struct relax_job {
  const mco_mesh *mesh;
  const uint32_t *face_start, *faces, *nb_start, *nb;
  const uint8_t *fixed;
  const double *position;
  double *next;
} relax_job;

/* One round for clusters [begin, end): each vertex a quarter of the way
   towards its neighbours' mean, onto the nearest point of its cluster's
   faces, into next (from position: the same for any order). */
static void relax_range(void *ctx, uint32_t begin, uint32_t end) {
  const relax_job *j = (const relax_job *)ctx;
  for (uint32_t c = begin; c < end; ++c) {
    double *p = j->next + 3 * (size_t)c;
    memcpy(p, j->position + 3 * (size_t)c, 3 * sizeof(double));
    uint32_t b = j->nb_start[c], e = j->nb_start[c + 1];
    if (j->fixed[c] || b == e) continue;
    double avg[3] = {0, 0, 0};
    for (uint32_t i = b; i < e; ++i)
      for (int k = 0; k < 3; ++k) avg[k] += j->position[3 * (size_t)j->nb[i] + k];
    double target[3];
    for (int k = 0; k < 3; ++k) target[k] = p[k] + 0.25 * (avg[k] / (e - b) - p[k]);
    nearest_on_faces(j->mesh, j->faces, j->face_start[c], j->face_start[c + 1], target, p);
  }
}

mco_result mco_relax_on_clusters(const mco_mesh *mesh, const mco_topology *t,
                                 const uint32_t *cluster, uint32_t cluster_count,
                                 const uint32_t *triangles, uint32_t triangle_count,
                                 uint32_t rounds, int threads, double *position) {
  const uint32_t F = mesh->face_count, n = cluster_count;
  uint32_t *face_start = (uint32_t *)mco_calloc_array((size_t)n + 2, sizeof(uint32_t));
  uint32_t *faces = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  uint32_t *nb_start = (uint32_t *)mco_calloc_array((size_t)n + 2, sizeof(uint32_t));
  uint32_t *nb = (uint32_t *)mco_alloc_array(6 * (size_t)triangle_count + 1, sizeof(uint32_t));
  uint8_t *fixed = (uint8_t *)mco_calloc_array((size_t)n + 1, 1);
  double *next = (double *)mco_alloc_array(3 * (size_t)n + 1, sizeof(double));
  mco_result r =
      face_start && faces && nb_start && nb && fixed && next ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    mco_group_items(cluster, F, n, face_start, faces);
    mark_boundary_clusters(mesh, t, cluster, fixed);
    /* neighbours: both other corners of every triangle (repeats weigh an
       edge twice, as its two triangles do) */
    for (uint32_t i = 0; i < triangle_count; ++i)
      for (int k = 0; k < 3; ++k) nb_start[triangles[3 * (size_t)i + k] + 1] += 2;
    for (uint32_t c = 0; c < n; ++c) nb_start[c + 1] += nb_start[c];
    for (uint32_t i = 0; i < triangle_count; ++i)
      for (int k = 0; k < 3; ++k) {
        uint32_t c = triangles[3 * (size_t)i + k];
        nb[nb_start[c]++] = triangles[3 * (size_t)i + (k + 1) % 3];
        nb[nb_start[c]++] = triangles[3 * (size_t)i + (k + 2) % 3];
      }
    for (uint32_t c = n; c > 0; --c) nb_start[c] = nb_start[c - 1];
    nb_start[0] = 0;
  }
  relax_job job = {mesh, face_start, faces, nb_start, nb, fixed, position, next};
  for (uint32_t round = 0; r == MCO_OK && round < rounds; ++round) {
    mco_parallel_for(threads, n, CLUSTER_GRAIN, relax_range, &job);
    memcpy(position, next, 3 * sizeof(double) * n);
  }
  free(face_start);
  free(faces);
  free(nb_start);
  free(nb);
  free(fixed);
  free(next);
  return r;
}

mco_result mco_mesh_positions_apart(mco_mesh *mesh) {
  const uint32_t n = mesh->vertex_count, T = mesh->face_count;
  uint64_t *scratch = (uint64_t *)mco_alloc_array(2 * (size_t)n + 1, sizeof(uint64_t));
  uint8_t *moving = (uint8_t *)mco_alloc_array((size_t)n + 1, 1);
  double *mean = (double *)mco_calloc_array(4 * (size_t)n + 1, sizeof(double));
  mco_result r = scratch && moving && mean ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  double *P = mesh->positions;
  /* each vertex's neighbours' mean (both other corners of its triangles) */
  for (uint32_t t = 0; r == MCO_OK && t < T; ++t)
    for (int k = 0; k < 3; ++k) {
      uint32_t v = mesh->indices[3 * (size_t)t + k];
      for (int j = 1; j < 3; ++j) {
        const double *q = P + 3 * (size_t)mesh->indices[3 * (size_t)t + (k + j) % 3];
        for (int c = 0; c < 3; ++c) mean[4 * (size_t)v + c] += q[c];
        mean[4 * (size_t)v + 3] += 1;
      }
    }
  for (int round = 0; r == MCO_OK && round < 16; ++round) {
    uint32_t count = 0;
    if (!mark_coincident(P, n, scratch, moving, &count)) {
      r = MCO_ERROR_OUT_OF_MEMORY;
      break;
    }
    uint32_t moved = 0;
    for (uint32_t v = 0; v < n; ++v) {
      double *p = P + 3 * (size_t)v;
      const double *m = mean + 4 * (size_t)v;
      if (!moving[v] || !(m[3] > 0)) continue;
      /* a tenth of the way towards its neighbours' mean (halved each round
         it stays on another vertex) */
      double share = 0.1 / (double)(1u << (round < 8 ? 0 : round - 8));
      for (int c = 0; c < 3; ++c) p[c] += share * (m[c] / m[3] - p[c]);
      ++moved;
    }
    if (!moved) break;
  }
  free(scratch);
  free(moving);
  free(mean);
  return r;
}

/* ---- the placement the options ask for (the pipeline's and the repairs') ---- */

void mco_clusters_with_faces(const mco_work *w, uint32_t n, uint8_t *has) {
  for (uint32_t f = 0; f < w->mesh.face_count; ++f)
    if (w->cluster[f] < n) has[w->cluster[f]] = 1;
}

mco_result mco_place_clusters(const mco_work *w, uint32_t n, mco_placement placement,
                              const uint8_t *only, double *raw, double *position) {
  /* where the vertices from the clusters' own faces go, and which */
  double *own = placement == MCO_PLACE_SURFACE && raw ? raw : position;
  const uint8_t *which = own == raw ? only : NULL;
  mco_result r =
      placement == MCO_PLACE_VERTEX
          ? mco_place_at_vertices(&w->mesh, w->cluster, w->weight, n, position)
      : placement == MCO_PLACE_QEM
          ? mco_place_qem(&w->mesh, w->cluster, w->weight, n, position)
          : mco_place_on_surface(&w->mesh, w->cluster, w->weight, n, which, w->threads, own);
  if (placement == MCO_PLACE_VERTEX) return r;
  if (r == MCO_OK) r = place_on_boundary(&w->mesh, &w->topo, w->cluster, n, which, own);
  if (r == MCO_OK && own != position) memcpy(position, own, 3 * sizeof(double) * n);
  if (r == MCO_OK) r = mco_place_apart(&w->mesh, &w->topo, w->cluster, w->weight, n, position);
  return r;
}

mco_result mco_place_merged(const mco_work *w, uint32_t n, mco_placement placement,
                            mco_mesh *coarse) {
  double *position = (double *)mco_alloc_array(3 * (size_t)n + 1, sizeof(double));
  uint8_t *has_faces = (uint8_t *)mco_calloc_array((size_t)n + 1, 1);
  mco_result r = position && has_faces ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    mco_clusters_with_faces(w, n, has_faces);
    r = mco_place_clusters(w, n, placement, NULL, NULL, position);
  }
  if (r == MCO_OK) {
    for (uint32_t v = 0; v < n; ++v)
      if (has_faces[v])
        memcpy(coarse->positions + 3 * (size_t)v, position + 3 * (size_t)v, 3 * sizeof(double));
  }
  free(position);
  free(has_faces);
  return r;
}
