/*
 * Adaptive density (--adapt G, docs/method.md section 8): the face weights
 * of the energy for clusters whose size follows the curvature.
 *
 * The curvature is read off a uniform clustering, at the scale of the
 * output, where the input's noise has averaged out: for each cluster, the
 * area-weighted RMS distance d of its faces' centroids from its mean plane
 * (through its centroid, normal to its area vector); d grows as k A for a
 * patch of area A on a surface of curvature k, so k = d / A. A triangle of
 * size h deviates from a surface of curvature k by about k h^2 / 8: the
 * error is the same everywhere for h proportional to k^(-1/2), that is a
 * cluster area proportional to 1 / k. The target areas are scaled so that
 * each component keeps its count of clusters, kept within a factor of
 * MAX_AREA_RATIO of the uniform area (and 4 faces of the cluster's own), and
 * their sizes h = sqrt(area) graded on the graph of adjacent clusters so
 * that h grows by at most (G - 1) times the distance between centroids
 * (Persson's gradient-limited size functions, "Mesh size functions for
 * implicit geometries and PDE-based gradient limiting", 2006): neighbouring
 * triangles differ in size by a factor of about G at most.
 *
 * A centroidal tessellation of density rho has cells of diameter
 * proportional to rho^(-1/4) (Gersho's conjecture, proved in the plane), so
 * the weight of face f becomes its area times h_f^-4, where h_f, the size at
 * the face, is the clusters' size interpolated to the input's vertices
 * (area-weighted, in logarithms) and smoothed over a few rings of faces. The
 * weights of each component keep their sum.
 */
#include "coarsen/stages.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Target cluster areas within this factor of the uniform one, both ways:
   sizes within a factor 4 (a cluster needs enough faces to be one). */
static const double MAX_AREA_RATIO = 16.0;
/* Faces a cluster of the adaptive clustering is given at least. */
static const double MIN_FACES = 4.0;
/* Rounds of scaling to the count, bounds and grading. */
enum { SIZE_ROUNDS = 6, SMOOTHING_PASSES = 3 };

typedef struct cluster_shape {
  double area, faces;
  double centroid[3], normal[3];
  double deviation; /* sum of area * distance^2 from the mean plane */
  uint32_t component;
} cluster_shape;

static mco_result measure_clusters(const mco_mesh *m, const mco_topology *t,
                                   const uint32_t *cluster, uint32_t count, cluster_shape *s) {
  for (uint32_t f = 0; f < m->face_count; ++f) {
    uint32_t c = cluster[f];
    if (c >= count) continue;
    const uint32_t *v = m->indices + 3 * (size_t)f;
    const double *a = m->positions + 3 * (size_t)v[0], *b = m->positions + 3 * (size_t)v[1],
                 *d = m->positions + 3 * (size_t)v[2];
    double n[3], x[3];
    mco_triangle_normal(a, b, d, n);
    mco_face_centroid(m, f, x);
    double area = mco_triangle_area(a, b, d);
    s[c].area += area;
    s[c].faces += 1;
    s[c].component = t->face_component[f];
    for (int k = 0; k < 3; ++k) s[c].centroid[k] += area * x[k], s[c].normal[k] += n[k];
  }
  for (uint32_t c = 0; c < count; ++c) {
    double len = sqrt(mco_dot3(s[c].normal, s[c].normal));
    for (int k = 0; k < 3; ++k) {
      s[c].centroid[k] = s[c].area > 0 ? s[c].centroid[k] / s[c].area : 0;
      s[c].normal[k] = len > 0 ? s[c].normal[k] / len : 0;
    }
  }
  for (uint32_t f = 0; f < m->face_count; ++f) {
    uint32_t c = cluster[f];
    if (c >= count) continue;
    const uint32_t *v = m->indices + 3 * (size_t)f;
    double x[3],
        area = mco_triangle_area(m->positions + 3 * (size_t)v[0], m->positions + 3 * (size_t)v[1],
                                 m->positions + 3 * (size_t)v[2]);
    mco_face_centroid(m, f, x);
    double u[3] = {x[0] - s[c].centroid[0], x[1] - s[c].centroid[1], x[2] - s[c].centroid[2]};
    double h = mco_dot3(u, s[c].normal);
    s[c].deviation += area * h * h;
  }
  return MCO_OK;
}

/* Half-edge h between two clusters: 1 + (its cluster << 32 | the other's),
   else 0. */
static uint64_t across(const mco_topology *t, const uint32_t *cluster, uint32_t count, size_t h) {
  uint32_t o = t->opposite[h];
  if (o == MCO_NONE) return 0;
  uint32_t a = cluster[h / 3], b = cluster[o / 3];
  return a < count && b < count && a != b ? (((uint64_t)a << 32) | b) + 1 : 0;
}

/* The pairs of adjacent clusters as a graph: cluster c's neighbours are
   next[start[c] .. start[c + 1]). */
static mco_result cluster_graph(const mco_mesh *m, const mco_topology *t, const uint32_t *cluster,
                                uint32_t count, uint32_t **start_out, uint32_t **next_out) {
  size_t pairs = 0;
  for (size_t h = 0; h < 3 * (size_t)m->face_count; ++h) pairs += across(t, cluster, count, h) != 0;
  uint64_t *keys = (uint64_t *)mco_alloc_array(pairs + 1, sizeof(uint64_t));
  uint32_t *start = (uint32_t *)mco_calloc_array((size_t)count + 2, sizeof(uint32_t));
  if (!keys || !start) {
    free(keys);
    free(start);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  size_t p = 0;
  for (size_t h = 0; h < 3 * (size_t)m->face_count; ++h) {
    uint64_t key = across(t, cluster, count, h);
    if (key) keys[p++] = key - 1;
  }
  if (!mco_radix_sort(keys, pairs, 1, 0)) {
    free(keys);
    free(start);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  size_t unique = 0;
  for (size_t i = 0; i < pairs; ++i)
    if (i == 0 || keys[i] != keys[i - 1]) keys[unique++] = keys[i];
  uint32_t *next = (uint32_t *)mco_alloc_array(unique + 1, sizeof(uint32_t));
  if (!next) {
    free(keys);
    free(start);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (size_t i = 0; i < unique; ++i) {
    start[(keys[i] >> 32) + 1]++;
    next[i] = (uint32_t)keys[i];
  }
  for (uint32_t c = 0; c < count; ++c) start[c + 1] += start[c];
  free(keys);
  *start_out = start;
  *next_out = next;
  return MCO_OK;
}

/* h[c] = min(h[c], h[d] + slope |z_c - z_d|) over paths of adjacent
   clusters (Dijkstra from the smallest). */
static mco_result grade(const cluster_shape *s, const uint32_t *start, const uint32_t *next,
                        uint32_t count, double slope, double *h) {
  mco_heap heap;
  memset(&heap, 0, sizeof heap);
  uint8_t *done = (uint8_t *)mco_calloc_array((size_t)count + 1, 1);
  if (!done || !mco_heap_reserve(&heap, (size_t)count + 1)) {
    free(done);
    free(heap.items);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  mco_result r = MCO_OK;
  for (uint32_t c = 0; c < count && r == MCO_OK; ++c)
    if (s[c].area > 0 && !mco_heap_push(&heap, (mco_heap_item){h[c], c, 0}))
      r = MCO_ERROR_OUT_OF_MEMORY;
  while (r == MCO_OK && heap.size) {
    mco_heap_item it = mco_heap_pop(&heap);
    uint32_t c = it.a;
    if (done[c] || it.key > h[c]) continue;
    done[c] = 1;
    for (uint32_t i = start[c]; i < start[c + 1]; ++i) {
      uint32_t d = next[i];
      if (done[d] || !(s[d].area > 0)) continue;
      double u[3] = {s[c].centroid[0] - s[d].centroid[0], s[c].centroid[1] - s[d].centroid[1],
                     s[c].centroid[2] - s[d].centroid[2]};
      double bound = h[c] + slope * sqrt(mco_dot3(u, u));
      if (bound < h[d]) {
        h[d] = bound;
        if (!mco_heap_push(&heap, (mco_heap_item){bound, d, 0})) r = MCO_ERROR_OUT_OF_MEMORY;
      }
    }
  }
  free(done);
  free(heap.items);
  return r;
}

/* Target cluster sizes (square roots of areas), per cluster. */
static mco_result target_sizes(const cluster_shape *s, const uint32_t *start, const uint32_t *next,
                               uint32_t count, const mco_topology *t, const uint32_t *budget,
                               double gradation, double *h) {
  uint32_t C = t->component_count;
  double *area = (double *)mco_calloc_array((size_t)C + 1, sizeof(double));
  double *sum = (double *)mco_calloc_array((size_t)C + 1, sizeof(double));
  double *low = (double *)mco_alloc_array((size_t)count + 1, sizeof(double));
  if (!area || !sum || !low) {
    free(area);
    free(sum);
    free(low);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  /* k = d / A, and the area 1 / k (the flattest take the largest area the
     bounds allow) */
  for (uint32_t c = 0; c < count; ++c) {
    double a = s[c].area;
    double k = a > 0 ? sqrt(s[c].deviation / a) / a : 0;
    h[c] = k > 0 ? 1 / k : INFINITY;
    area[s[c].component] += a;
  }
  for (uint32_t c = 0; c < count; ++c) {
    uint32_t k = s[c].component;
    double uniform = budget[k] ? area[k] / budget[k] : 0;
    double by_faces = s[c].faces > 0 ? MIN_FACES * s[c].area / s[c].faces : 0;
    low[c] = by_faces > uniform / MAX_AREA_RATIO ? by_faces : uniform / MAX_AREA_RATIO;
    if (low[c] > uniform) low[c] = uniform;
  }
  mco_result r = MCO_OK;
  for (uint32_t round = 0; round < SIZE_ROUNDS && r == MCO_OK; ++round) {
    /* scaled so that each component's count, the sum of A / a, is its
       budget (one with no curvature at all stays uniform), then bounded */
    for (uint32_t k = 0; k < C; ++k) sum[k] = 0;
    for (uint32_t c = 0; c < count; ++c)
      if (s[c].area > 0) sum[s[c].component] += s[c].area / h[c];
    for (uint32_t c = 0; c < count; ++c) {
      if (!(s[c].area > 0)) continue;
      uint32_t k = s[c].component;
      double uniform = budget[k] ? area[k] / budget[k] : 0, high = uniform * MAX_AREA_RATIO;
      double a = sum[k] > 0 ? h[c] * sum[k] / budget[k] : uniform;
      h[c] = sqrt(a > high ? high : a < low[c] ? low[c] : a);
    }
    if (gradation > 1) r = grade(s, start, next, count, gradation - 1, h);
    for (uint32_t c = 0; c < count; ++c) h[c] *= h[c]; /* areas again */
  }
  for (uint32_t c = 0; c < count; ++c) h[c] = sqrt(h[c]);
  free(area);
  free(sum);
  free(low);
  return r;
}

mco_result mco_adapt_weights(const mco_mesh *mesh, const mco_topology *topology,
                             const uint32_t *cluster, uint32_t cluster_count,
                             const uint32_t *budget, double gradation, double *weight) {
  uint32_t F = mesh->face_count, V = mesh->vertex_count;
  cluster_shape *s = (cluster_shape *)mco_calloc_array((size_t)cluster_count + 1, sizeof *s);
  double *h = (double *)mco_alloc_array((size_t)cluster_count + 1, sizeof(double));
  double *vertex_log = (double *)mco_calloc_array((size_t)V + 1, sizeof(double));
  double *vertex_area = (double *)mco_calloc_array((size_t)V + 1, sizeof(double));
  double *face_log = (double *)mco_alloc_array((size_t)F + 1, sizeof(double));
  double *smoothed = (double *)mco_alloc_array((size_t)F + 1, sizeof(double));
  double *before =
      (double *)mco_calloc_array((size_t)topology->component_count + 1, sizeof(double));
  double *after = (double *)mco_calloc_array((size_t)topology->component_count + 1, sizeof(double));
  uint32_t *start = NULL, *next = NULL;
  mco_result r = s && h && vertex_log && vertex_area && face_log && smoothed && before && after
                     ? MCO_OK
                     : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) r = measure_clusters(mesh, topology, cluster, cluster_count, s);
  if (r == MCO_OK) r = cluster_graph(mesh, topology, cluster, cluster_count, &start, &next);
  if (r == MCO_OK) r = target_sizes(s, start, next, cluster_count, topology, budget, gradation, h);
  if (r == MCO_OK) {
    /* log h at the input's vertices (area-weighted over their faces), then
       at the faces, smoothed over a few rings */
    for (uint32_t f = 0; f < F; ++f) {
      uint32_t c = cluster[f];
      if (c >= cluster_count || !(h[c] > 0) || !isfinite(h[c])) continue;
      double lh = mco_log(h[c]), a = weight[f];
      for (int k = 0; k < 3; ++k) {
        uint32_t v = mesh->indices[3 * (size_t)f + (size_t)k];
        vertex_log[v] += a * lh;
        vertex_area[v] += a;
      }
    }
    for (uint32_t v = 0; v < V; ++v)
      if (vertex_area[v] > 0) vertex_log[v] /= vertex_area[v];
    for (uint32_t f = 0; f < F; ++f) {
      const uint32_t *t = mesh->indices + 3 * (size_t)f;
      face_log[f] = (vertex_log[t[0]] + vertex_log[t[1]] + vertex_log[t[2]]) / 3;
    }
    for (int pass = 0; pass < SMOOTHING_PASSES; ++pass) {
      for (uint32_t f = 0; f < F; ++f) {
        double total = face_log[f];
        int n = 1;
        for (int k = 0; k < 3; ++k) {
          uint32_t o = topology->opposite[3 * (size_t)f + (size_t)k];
          if (o != MCO_NONE) total += face_log[o / 3], ++n;
        }
        smoothed[f] = total / n;
      }
      memcpy(face_log, smoothed, (size_t)F * sizeof(double));
    }
    for (uint32_t f = 0; f < F; ++f) {
      if (cluster[f] >= cluster_count) continue;
      uint32_t k = topology->face_component[f];
      before[k] += weight[f];
      weight[f] *= mco_exp(-4 * face_log[f]);
      after[k] += weight[f];
    }
    for (uint32_t f = 0; f < F; ++f) {
      uint32_t k = topology->face_component[f];
      if (cluster[f] < cluster_count && after[k] > 0) weight[f] *= before[k] / after[k];
    }
  }
  free(s);
  free(h);
  free(vertex_log);
  free(vertex_area);
  free(face_log);
  free(smoothed);
  free(before);
  free(after);
  free(start);
  free(next);
  return r;
}
