/*
 * What keeps the dual manifold and of the input's topology
 * (docs/method.md section 6), checked for the repairs of src/coarsen.c, which
 * split every cluster marked here. The check builds the dual's triangles
 * and marks every cluster (dual vertex) that is unused, on an edge of three
 * or more triangles, on a triangle repeated, or whose triangles do not form
 * one fan (a cluster twice around a vertex, two clusters sharing two
 * stretches of boundary, a cluster with fewer than three neighbours, a
 * diagonal that repeats an edge: each shows as one of these); and, on the
 * clusters themselves, every cluster that is not a topological disk (its
 * faces' Euler characteristic is not 1) and every two clusters that share
 * more than one stretch of boundary (or a cluster with more than one
 * stretch of input boundary), whose dual can be a manifold of lower genus.
 */
#include "coarsen/coarsen.h"

#include <stdlib.h>
#include <string.h>

static void sort3(uint32_t *t) {
  uint32_t x;
  if (t[0] > t[1]) x = t[0], t[0] = t[1], t[1] = x;
  if (t[1] > t[2]) x = t[1], t[1] = t[2], t[2] = x;
  if (t[0] > t[1]) x = t[0], t[0] = t[1], t[1] = x;
}

mco_result mco_dual_check(const uint32_t *triangles, uint32_t triangle_count, uint32_t vertex_count,
                          uint8_t *bad, uint32_t *bad_count) {
  memset(bad, 0, vertex_count);
  size_t T = triangle_count;
  uint64_t *edges = (uint64_t *)mco_alloc_array(3 * T + 1, sizeof(uint64_t));
  uint64_t *sorted = (uint64_t *)mco_alloc_array(2 * T + 1, sizeof(uint64_t));
  uint32_t *degree = (uint32_t *)mco_calloc_array((size_t)vertex_count + 1, sizeof(uint32_t));
  uint32_t *offsets = NULL, *far = NULL, *id = NULL, *parent = NULL, *uses = NULL;
  mco_result r = MCO_ERROR_OUT_OF_MEMORY;
  if (!edges || !sorted || !degree) goto done;
  /* triangles repeated (as vertex sets), and degenerate ones: each as its
     sorted indices in two words, sorted by the second then the first */
  for (size_t i = 0; i < T; ++i) {
    uint32_t t[3];
    memcpy(t, triangles + 3 * i, sizeof t);
    sort3(t);
    sorted[2 * i] = (uint64_t)t[0] << 32 | t[1];
    sorted[2 * i + 1] = t[2];
    if (t[0] == t[1] || t[1] == t[2]) bad[t[0]] = bad[t[1]] = bad[t[2]] = 1;
  }
  if (!mco_radix_sort(sorted, T, 2, 1) || !mco_radix_sort(sorted, T, 2, 0)) goto done;
  for (size_t i = 1; i < T; ++i)
    if (sorted[2 * i] == sorted[2 * i - 2] && sorted[2 * i + 1] == sorted[2 * i - 1]) {
      bad[sorted[2 * i] >> 32] = bad[(uint32_t)sorted[2 * i]] = 1;
      bad[sorted[2 * i + 1]] = 1;
    }
  /* edges of three or more triangles, and directed edges used twice (two
     triangles on one side: the orientation cannot hold) */
  for (size_t i = 0; i < T; ++i)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = triangles[3 * i + (size_t)k], b = triangles[3 * i + (size_t)(k + 1) % 3];
      edges[3 * i + (size_t)k] = ((uint64_t)a << 32) | b;
      degree[a]++;
    }
  if (!mco_radix_sort(edges, 3 * T, 1, 0)) goto done;
  for (size_t i = 1; i < 3 * T; ++i)
    if (edges[i] == edges[i - 1]) bad[edges[i] >> 32] = bad[(uint32_t)edges[i]] = 1;
  for (size_t i = 0; i < 3 * T; ++i) {
    uint32_t a = (uint32_t)(edges[i] >> 32), b = (uint32_t)edges[i];
    uint64_t key = a < b ? ((uint64_t)a << 32) | b : ((uint64_t)b << 32) | a;
    edges[i] = key;
  }
  if (!mco_radix_sort(edges, 3 * T, 1, 0)) goto done;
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

/* The stretches of each pair of clusters (and of each cluster with the
   input boundary, as a pair with MCO_NONE): the edges between them, joined
   where they share a vertex; more than one marks both. */
/* The half-edge h of cluster c (in range) stands for its stretch edge:
   on the input boundary, or toward another cluster taken once (from the
   higher half-edge where both clusters are checked, else from the checked
   one's side); the other cluster in *d (MCO_NONE: the input boundary). */
static int stretch_edge(const mco_topology *t, const uint32_t *cluster, uint32_t cluster_count,
                        const uint8_t *recheck, size_t h, uint32_t c, uint32_t *d) {
  uint32_t o = t->opposite[h];
  if (o == MCO_NONE) {
    *d = MCO_NONE;
    return 1;
  }
  *d = cluster[o / 3];
  if (*d == c) return 0;
  /* (a face of no cluster is never looked from: its side counts as checked) */
  return o > h || (recheck && *d < cluster_count && !recheck[*d]);
}

/* The faces to look at: faces[0..count) (ascending), or all where faces
   is NULL. */
typedef struct face_list {
  const uint32_t *faces;
  uint32_t count;
} face_list;

static uint32_t face_at(const face_list *l, uint32_t i) { return l->faces ? l->faces[i] : i; }

static mco_result mark_split_stretches(const mco_mesh *mesh, const mco_topology *t,
                                       const uint32_t *cluster, uint32_t cluster_count,
                                       const uint8_t *recheck, const face_list *look, uint8_t *bad,
                                       uint32_t *bad_count) {
  size_t count = 0;
  for (uint32_t i = 0; i < look->count; ++i)
    for (uint32_t k = 0; k < 3; ++k) {
      size_t h = 3 * (size_t)face_at(look, i) + k;
      uint32_t c = cluster[h / 3], d;
      if (c >= cluster_count || (recheck && !recheck[c])) continue;
      count += (size_t)stretch_edge(t, cluster, cluster_count, recheck, h, c, &d);
    }
  /* (pair key, edge index) sorted by pair; ends per edge */
  uint64_t *pairs = (uint64_t *)mco_alloc_array(2 * count + 1, sizeof(uint64_t));
  uint32_t *ends = (uint32_t *)mco_alloc_array(2 * count + 1, sizeof(uint32_t));
  uint32_t *parent = (uint32_t *)mco_alloc_array(2 * count + 1, sizeof(uint32_t));
  uint32_t *degree = (uint32_t *)mco_alloc_array(2 * count + 1, sizeof(uint32_t));
  uint32_t *vertex_at =
      (uint32_t *)mco_alloc_array((size_t)mesh->vertex_count + 1, sizeof(uint32_t));
  uint32_t *stamp = (uint32_t *)mco_calloc_array((size_t)mesh->vertex_count + 1, sizeof(uint32_t));
  mco_result r =
      pairs && ends && parent && degree && vertex_at && stamp ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    size_t e = 0;
    for (size_t i = 0; i < 3 * (size_t)look->count; ++i) {
      size_t h = 3 * (size_t)face_at(look, (uint32_t)(i / 3)) + i % 3;
      uint32_t c = cluster[h / 3], d;
      if (c >= cluster_count || (recheck && !recheck[c])) continue;
      if (!stretch_edge(t, cluster, cluster_count, recheck, h, c, &d)) continue;
      uint32_t lo = c < d ? c : d, hi = c < d ? d : c;
      pairs[2 * e] = ((uint64_t)lo << 32 | hi);
      pairs[2 * e + 1] = e;
      ends[2 * e] = mesh->indices[h];
      ends[2 * e + 1] = mesh->indices[h - h % 3 + (h % 3 + 1) % 3];
      ++e;
    }
    /* sort (key, edge) pairs: keys in the even slots, edges in the odd ones */
    if (!mco_radix_sort(pairs, count, 2, 0)) r = MCO_ERROR_OUT_OF_MEMORY;
    uint32_t clock = 0;
    for (size_t i = 0; r == MCO_OK && i < count;) {
      size_t j = i;
      while (j < count && pairs[2 * j] == pairs[2 * i]) ++j;
      /* union-find over the ends of the edges i..j: their vertices, numbered */
      ++clock;
      uint32_t nodes = 0;
      for (size_t k = i; k < j; ++k)
        for (int s = 0; s < 2; ++s) {
          uint32_t v = ends[2 * pairs[2 * k + 1] + (size_t)s];
          if (stamp[v] != clock)
            stamp[v] = clock, vertex_at[v] = nodes, parent[nodes] = nodes, ++nodes;
        }
      uint32_t pieces = nodes;
      for (size_t k = i; k < j; ++k) {
        uint32_t x = mco_uf_find(parent, vertex_at[ends[2 * pairs[2 * k + 1]]]),
                 y = mco_uf_find(parent, vertex_at[ends[2 * pairs[2 * k + 1] + 1]]);
        if (x != y) parent[x > y ? x : y] = x < y ? x : y, --pieces;
      }
      /* one stretch is a path (its ends: vertices of one of its edges); a
         closed one meets no third cluster, and the dual has no edge for it */
      uint32_t path_ends = 0;
      for (uint32_t k = 0; k < nodes; ++k) degree[k] = 0;
      for (size_t k = i; k < j; ++k)
        for (int s = 0; s < 2; ++s) degree[vertex_at[ends[2 * pairs[2 * k + 1] + (size_t)s]]]++;
      for (uint32_t k = 0; k < nodes; ++k) path_ends += degree[k] == 1;
      if (pieces > 1 || path_ends == 0) {
        uint32_t lo = (uint32_t)(pairs[2 * i] >> 32), hi = (uint32_t)pairs[2 * i];
        if (lo < cluster_count && !bad[lo]) bad[lo] = 1, ++*bad_count;
        if (hi < cluster_count && !bad[hi]) bad[hi] = 1, ++*bad_count;
      }
      i = j;
    }
  }
  free(pairs);
  free(ends);
  free(parent);
  free(degree);
  free(vertex_at);
  free(stamp);
  return r;
}

/* The runs of each cluster's faces around vertex v (those with recheck
   set, or all): each adds v to the cluster's V (chi += 2, doubled), a
   second one marks the cluster bad (a pinch); the clusters newly marked. */
static uint32_t vertex_runs(const mco_topology *t, const uint32_t *cluster, uint32_t cluster_count,
                            const uint8_t *recheck, uint32_t v, int64_t *chi, uint32_t *seen_at,
                            uint8_t *bad) {
  uint32_t b = t->fan_offsets[v], m = t->fan_offsets[v + 1] - b, start = 0, count = 0;
  if (m == 0) return 0;
  const uint32_t *fan = t->fan_faces + b;
  if (!(t->vertex_flags[v] & MCO_VERTEX_BOUNDARY)) /* a closed fan: from a change of cluster */
    while (start < m && cluster[fan[start]] == cluster[fan[start ? start - 1 : m - 1]]) ++start;
  if (start == m) start = 0; /* one cluster all around */
  uint32_t before = cluster[fan[start ? start - 1 : m - 1]];
  for (uint32_t k = 0, i = start; k < m; ++k, i = i + 1 < m ? i + 1 : 0) {
    uint32_t c = cluster[fan[i]], same = k > 0 && before == c;
    before = c;
    if (c >= cluster_count || same) continue;
    if (recheck && !recheck[c]) continue;
    if (seen_at[c] == v + 1) {
      if (!bad[c]) bad[c] = 1, ++count;
      continue;
    }
    seen_at[c] = v + 1;
    chi[c] += 2;
  }
  return count;
}

mco_result mco_cluster_check(const mco_mesh *mesh, const mco_topology *t, const uint32_t *cluster,
                             uint32_t cluster_count, const uint8_t *recheck, uint8_t *bad,
                             uint32_t *bad_count) {
  /* chi = V - E + F of each cluster's faces: 1 exactly for a disk (a
     cluster is never a whole closed component) */
  int64_t *chi = (int64_t *)mco_calloc_array((size_t)cluster_count + 1, sizeof(int64_t));
  uint32_t *seen_at = (uint32_t *)mco_calloc_array((size_t)cluster_count + 1, sizeof(uint32_t));
  uint8_t *used = (uint8_t *)mco_calloc_array((size_t)cluster_count + 1, 1);
  /* with recheck: the vertices of the checked clusters' faces, each once,
     and those faces */
  uint8_t *vertex_seen =
      recheck ? (uint8_t *)mco_calloc_array((size_t)mesh->vertex_count + 1, 1) : NULL;
  mco_vec_u32 faces;
  memset(&faces, 0, sizeof faces);
  int ok = chi && seen_at && used && (!recheck || vertex_seen);
  for (uint32_t f = 0; ok && recheck && f < mesh->face_count; ++f) {
    uint32_t c = cluster[f];
    if (c >= cluster_count || !recheck[c]) continue;
    if (!(ok = mco_vec_u32_grow(&faces, 1))) break;
    faces.data[faces.size++] = f;
  }
  if (!ok) {
    free(chi);
    free(seen_at);
    free(used);
    free(vertex_seen);
    free(faces.data);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  face_list look = {recheck ? faces.data : NULL, recheck ? (uint32_t)faces.size : mesh->face_count};
  for (uint32_t i = 0; i < look.count; ++i) {
    uint32_t f = face_at(&look, i), c = cluster[f];
    if (c >= cluster_count) continue;
    used[c] = 1;
    chi[c] += 2; /* F, doubled: E is counted by half-edges below */
    for (uint32_t k = 0; k < 3; ++k) {
      uint32_t o = t->opposite[3 * (size_t)f + k];
      chi[c] -= o != MCO_NONE && cluster[o / 3] == c ? 1 : 2; /* inner edges twice, once each */
    }
  }
  /* each cluster's runs of faces around each vertex: one run adds the
     vertex to its V; a second run is a pinch (a cluster touching itself at
     a point, which V - E + F does not see): not a disk. Every vertex, or
     with recheck each vertex of the checked clusters' faces once. */
  uint32_t count = 0;
  if (!recheck)
    for (uint32_t v = 0; v < mesh->vertex_count; ++v)
      count += vertex_runs(t, cluster, cluster_count, NULL, v, chi, seen_at, bad);
  else
    for (uint32_t i = 0; i < look.count; ++i) {
      uint32_t f = look.faces[i];
      for (uint32_t k = 0; k < 3; ++k) {
        uint32_t v = mesh->indices[3 * (size_t)f + k];
        if (vertex_seen[v]) continue;
        vertex_seen[v] = 1;
        count += vertex_runs(t, cluster, cluster_count, recheck, v, chi, seen_at, bad);
      }
    }
  for (uint32_t c = 0; c < cluster_count; ++c)
    if (used[c] && chi[c] != 2 && !bad[c])
      bad[c] = 1, ++count; /* (an empty one: the dual's check) */
  *bad_count += count;
  free(chi);
  free(seen_at);
  free(used);
  free(vertex_seen);
  mco_result r =
      mark_split_stretches(mesh, t, cluster, cluster_count, recheck, &look, bad, bad_count);
  free(faces.data);
  return r;
}
