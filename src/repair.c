/*
 * What keeps the dual manifold (../shared/METHOD.md section 6), checked on
 * the dual itself and repaired by moving faces between clusters, never by
 * adding or removing a vertex. The check builds the dual's triangles and
 * marks every cluster (dual vertex) that is unused, on an edge of three or
 * more triangles, on a triangle repeated, or whose triangles do not form one
 * fan (a cluster twice around a vertex, two clusters sharing two stretches
 * of boundary, a cluster with fewer than three neighbours, a diagonal that
 * repeats an edge: each shows as one of these). The repair takes the marked
 * clusters (and, in later rounds, their neighbours too) and grows them
 * again from seeds at their centroids over the faces they held, as disks
 * where possible (cluster.c's growth), then minimises again; rounds repeat
 * until the dual is manifold.
 */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

static void sort3(uint32_t *t) {
  uint32_t x;
  if (t[0] > t[1]) x = t[0], t[0] = t[1], t[1] = x;
  if (t[1] > t[2]) x = t[1], t[1] = t[2], t[2] = x;
  if (t[0] > t[1]) x = t[0], t[0] = t[1], t[1] = x;
}

static int compare_triple(const void *a, const void *b) {
  const uint32_t *x = (const uint32_t *)a, *y = (const uint32_t *)b;
  for (int k = 0; k < 3; ++k)
    if (x[k] != y[k]) return x[k] < y[k] ? -1 : 1;
  return 0;
}

mco_result mco_dual_check(const uint32_t *triangles, uint32_t triangle_count, uint32_t vertex_count,
                          uint8_t *bad, uint32_t *bad_count) {
  memset(bad, 0, vertex_count);
  size_t T = triangle_count;
  uint64_t *edges = (uint64_t *)mco_alloc_array(3 * T + 1, sizeof(uint64_t));
  uint32_t *sorted = (uint32_t *)mco_alloc_array(4 * T + 1, sizeof(uint32_t));
  uint32_t *degree = (uint32_t *)mco_calloc_array((size_t)vertex_count + 1, sizeof(uint32_t));
  uint32_t *offsets = NULL, *far = NULL, *id = NULL, *parent = NULL, *uses = NULL;
  mco_result r = MCO_ERROR_OUT_OF_MEMORY;
  if (!edges || !sorted || !degree) goto done;
  /* triangles repeated (as vertex sets), and degenerate ones */
  for (size_t i = 0; i < T; ++i) {
    uint32_t *s = sorted + 4 * i;
    memcpy(s, triangles + 3 * i, 3 * sizeof(uint32_t));
    sort3(s);
    s[3] = 0;
    if (s[0] == s[1] || s[1] == s[2]) bad[s[0]] = bad[s[1]] = bad[s[2]] = 1;
  }
  qsort(sorted, T, 4 * sizeof(uint32_t), compare_triple);
  for (size_t i = 1; i < T; ++i)
    if (compare_triple(sorted + 4 * i, sorted + 4 * (i - 1)) == 0)
      for (int k = 0; k < 3; ++k) bad[sorted[4 * i + (size_t)k]] = 1;
  /* edges of three or more triangles, and directed edges used twice (two
     triangles on one side: the orientation cannot hold) */
  for (size_t i = 0; i < T; ++i)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = triangles[3 * i + (size_t)k], b = triangles[3 * i + (size_t)(k + 1) % 3];
      edges[3 * i + (size_t)k] = ((uint64_t)a << 32) | b;
      degree[a]++;
    }
  qsort(edges, 3 * T, sizeof(uint64_t), mco_compare_u64);
  for (size_t i = 1; i < 3 * T; ++i)
    if (edges[i] == edges[i - 1]) bad[edges[i] >> 32] = bad[(uint32_t)edges[i]] = 1;
  for (size_t i = 0; i < 3 * T; ++i) {
    uint32_t a = (uint32_t)(edges[i] >> 32), b = (uint32_t)edges[i];
    uint64_t key = a < b ? ((uint64_t)a << 32) | b : ((uint64_t)b << 32) | a;
    edges[i] = key;
  }
  qsort(edges, 3 * T, sizeof(uint64_t), mco_compare_u64);
  for (size_t i = 0; i < 3 * T;) {
    size_t j = i + 1;
    while (j < 3 * T && edges[j] == edges[i]) ++j;
    if (j - i > 2) bad[edges[i] >> 32] = bad[(uint32_t)edges[i]] = 1;
    i = j;
  }
  /* one fan per vertex: the far edges (b, c) of its triangles (v, b, c)
     form one path or one cycle */
  offsets = (uint32_t *)mco_alloc_array((size_t)vertex_count + 2, sizeof(uint32_t));
  far = (uint32_t *)mco_alloc_array(6 * T + 1, sizeof(uint32_t));
  if (!offsets || !far) goto done;
  offsets[0] = 0;
  for (uint32_t v = 0; v < vertex_count; ++v) offsets[v + 1] = offsets[v] + degree[v];
  memset(degree, 0, sizeof(uint32_t) * vertex_count);
  for (size_t i = 0; i < T; ++i)
    for (int k = 0; k < 3; ++k) {
      uint32_t v = triangles[3 * i + (size_t)k];
      uint32_t p = offsets[v] + degree[v]++;
      far[2 * (size_t)p] = triangles[3 * i + (size_t)(k + 1) % 3];
      far[2 * (size_t)p + 1] = triangles[3 * i + (size_t)(k + 2) % 3];
    }
  uint32_t longest = 0;
  for (uint32_t v = 0; v < vertex_count; ++v)
    if (offsets[v + 1] - offsets[v] > longest) longest = offsets[v + 1] - offsets[v];
  id = (uint32_t *)mco_alloc_array(2 * (size_t)longest + 1, sizeof(uint32_t));
  parent = (uint32_t *)mco_alloc_array(2 * (size_t)longest + 1, sizeof(uint32_t));
  uses = (uint32_t *)mco_alloc_array(2 * (size_t)longest + 1, sizeof(uint32_t));
  if (!id || !parent || !uses) goto done;
  for (uint32_t v = 0; v < vertex_count; ++v) {
    uint32_t b = offsets[v], n = offsets[v + 1] - b;
    if (n == 0) {
      bad[v] = 1; /* unused */
      continue;
    }
    /* the link's vertices (distinct far ends), how often each is used, and
       its pieces by union-find over the far edges */
    uint32_t distinct = 0;
    const uint32_t *link = far + 2 * (size_t)b;
    for (uint32_t i = 0; i < 2 * n; ++i) {
      uint32_t j = 0;
      while (j < distinct && id[j] != link[i]) ++j;
      if (j == distinct) id[distinct] = link[i], parent[distinct] = distinct, uses[distinct++] = 0;
      uses[j]++;
    }
    uint32_t ends = 0, pieces = distinct;
    for (uint32_t j = 0; j < distinct; ++j) {
      if (uses[j] > 2) bad[v] = 1;
      ends += uses[j] == 1;
    }
    for (uint32_t i = 0; i < n; ++i) {
      uint32_t x = 0, y = 0;
      while (id[x] != link[2 * i]) ++x;
      while (id[y] != link[2 * i + 1]) ++y;
      while (parent[x] != x) x = parent[x];
      while (parent[y] != y) y = parent[y];
      if (x != y) parent[x > y ? x : y] = x < y ? x : y, --pieces;
    }
    /* one fan: one piece, a path (two ends) or a cycle (none) */
    if (pieces != 1 || (ends != 0 && ends != 2)) bad[v] = 1;
  }
  uint32_t count = 0;
  for (uint32_t v = 0; v < vertex_count; ++v) count += bad[v];
  *bad_count = count;
  r = MCO_OK;
done:
  free(id);
  free(parent);
  free(uses);
  free(offsets);
  free(far);
  free(edges);
  free(sorted);
  free(degree);
  return r;
}
