/*
 * The checks the repairs (repair.c) split clusters for (docs/method.md
 * section 6, "When the dual is a manifold"):
 * - the dual's: its triangles mark every cluster (dual vertex) that is
 *   unused, on an edge of three or more triangles, on a triangle repeated,
 *   or whose triangles do not form one fan (a cluster twice around a
 *   vertex, two clusters sharing two stretches of boundary, a cluster with
 *   fewer than three neighbours, a diagonal that repeats an edge: each
 *   shows as one of these);
 * - the clusters' own: every cluster that is not a topological disk (its
 *   faces' Euler characteristic is not 1, or it touches itself at a
 *   vertex) and every two clusters that share more than one stretch of
 *   boundary (or a cluster with more than one stretch of input boundary),
 *   whose dual can be a manifold of lower genus. On threads, the same
 *   marks for any count.
 */
#include "coarsen/stages.h"

#include <stdlib.h>
#include <string.h>

static void sort3(uint32_t *t) {
  uint32_t x;
  if (t[0] > t[1]) x = t[0], t[0] = t[1], t[1] = x;
  if (t[1] > t[2]) x = t[1], t[1] = t[2], t[2] = x;
  if (t[0] > t[1]) x = t[0], t[0] = t[1], t[1] = x;
}

/* Marks the vertices of repeated (as vertex sets) and of degenerate
   triangles: each as its sorted indices in two words (scratch: 2 T),
   sorted by the second then the first. 0 out of memory. */
static int mark_repeated_triangles(const uint32_t *triangles, size_t T, uint64_t *sorted,
                                   uint8_t *bad) {
  for (size_t i = 0; i < T; ++i) {
    uint32_t t[3];
    memcpy(t, triangles + 3 * i, sizeof t);
    sort3(t);
    sorted[2 * i] = (uint64_t)t[0] << 32 | t[1];
    sorted[2 * i + 1] = t[2];
    if (t[0] == t[1] || t[1] == t[2]) bad[t[0]] = bad[t[1]] = bad[t[2]] = 1;
  }
  if (!mco_radix_sort(sorted, T, 2, 1) || !mco_radix_sort(sorted, T, 2, 0)) return 0;
  for (size_t i = 1; i < T; ++i)
    if (sorted[2 * i] == sorted[2 * i - 2] && sorted[2 * i + 1] == sorted[2 * i - 1]) {
      bad[sorted[2 * i] >> 32] = bad[(uint32_t)sorted[2 * i]] = 1;
      bad[sorted[2 * i + 1]] = 1;
    }
  return 1;
}

/* Marks the ends of edges of three or more triangles, and of directed
   edges used twice (two triangles on one side: the orientation cannot
   hold); degree[v] (zeroed by the caller) counts the triangles at v.
   Scratch: edges, 3 T. 0 out of memory. */
static int mark_bad_edges(const uint32_t *triangles, size_t T, uint64_t *edges, uint32_t *degree,
                          uint8_t *bad) {
  for (size_t i = 0; i < T; ++i)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = triangles[3 * i + (size_t)k], b = triangles[3 * i + (size_t)(k + 1) % 3];
      edges[3 * i + (size_t)k] = ((uint64_t)a << 32) | b;
      degree[a]++;
    }
  if (!mco_radix_sort(edges, 3 * T, 1, 0)) return 0;
  for (size_t i = 1; i < 3 * T; ++i)
    if (edges[i] == edges[i - 1]) bad[edges[i] >> 32] = bad[(uint32_t)edges[i]] = 1;
  for (size_t i = 0; i < 3 * T; ++i) {
    edges[i] = mco_pair_ordered((uint32_t)(edges[i] >> 32), (uint32_t)edges[i]);
  }
  if (!mco_radix_sort(edges, 3 * T, 1, 0)) return 0;
  for (size_t i = 0; i < 3 * T;) {
    size_t j = i + 1;
    while (j < 3 * T && edges[j] == edges[i]) ++j;
    if (j - i > 2) bad[mco_pair_low(edges[i])] = bad[mco_pair_high(edges[i])] = 1;
    i = j;
  }
  return 1;
}

/* 1 when the n far edges link[0 .. 2n) of a vertex's triangles form one
   fan: one piece, a path (two ends) or a cycle (none), no far vertex used
   more than twice. id, parent, uses: scratch of 2 n. */
static int one_fan(const uint32_t *link, uint32_t n, uint32_t *id, uint32_t *parent,
                   uint32_t *uses) {
  /* the link's vertices (distinct far ends), how often each is used, and
     its pieces by union-find over the far edges */
  uint32_t distinct = 0;
  int ok = 1;
  for (uint32_t i = 0; i < 2 * n; ++i) {
    uint32_t j = 0;
    while (j < distinct && id[j] != link[i]) ++j;
    if (j == distinct) id[distinct] = link[i], parent[distinct] = distinct, uses[distinct++] = 0;
    uses[j]++;
  }
  uint32_t ends = 0, pieces = distinct;
  for (uint32_t j = 0; j < distinct; ++j) {
    if (uses[j] > 2) ok = 0;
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
  return ok && pieces == 1 && (ends == 0 || ends == 2);
}

/* Marks every vertex that no triangle uses, and every vertex whose
   triangles (v, b, c) do not form one fan by their far edges (b, c);
   degree[v]: the triangles at v (reset here). */
static mco_result mark_bad_fans(const uint32_t *triangles, size_t T, uint32_t vertex_count,
                                uint32_t *degree, uint8_t *bad) {
  uint32_t *offsets = (uint32_t *)mco_alloc_array((size_t)vertex_count + 2, sizeof(uint32_t));
  uint32_t *far = (uint32_t *)mco_alloc_array(6 * T + 1, sizeof(uint32_t));
  uint32_t *id = NULL, *parent = NULL, *uses = NULL;
  mco_result r = MCO_ERROR_OUT_OF_MEMORY;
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
    if (n == 0 || !one_fan(far + 2 * (size_t)b, n, id, parent, uses)) bad[v] = 1; /* or unused */
  }
  r = MCO_OK;
done:
  free(id);
  free(parent);
  free(uses);
  free(offsets);
  free(far);
  return r;
}

mco_result mco_dual_check(const uint32_t *triangles, uint32_t triangle_count, uint32_t vertex_count,
                          uint8_t *bad, uint32_t *bad_count) {
  memset(bad, 0, vertex_count);
  size_t T = triangle_count;
  uint64_t *edges = (uint64_t *)mco_alloc_array(3 * T + 1, sizeof(uint64_t));
  uint64_t *sorted = (uint64_t *)mco_alloc_array(2 * T + 1, sizeof(uint64_t));
  uint32_t *degree = (uint32_t *)mco_calloc_array((size_t)vertex_count + 1, sizeof(uint32_t));
  mco_result r = edges && sorted && degree && mark_repeated_triangles(triangles, T, sorted, bad) &&
                         mark_bad_edges(triangles, T, edges, degree, bad)
                     ? mark_bad_fans(triangles, T, vertex_count, degree, bad)
                     : MCO_ERROR_OUT_OF_MEMORY;
  uint32_t count = 0;
  for (uint32_t v = 0; r == MCO_OK && v < vertex_count; ++v) count += bad[v];
  if (r == MCO_OK) *bad_count = count;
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
      pairs[2 * e] = mco_pair_ordered(c, d);
      pairs[2 * e + 1] = e;
      ends[2 * e] = mesh->indices[h];
      ends[2 * e + 1] = mesh->indices[mco_halfedge_next(h)];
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
        uint32_t lo = mco_pair_low(pairs[2 * i]), hi = mco_pair_high(pairs[2 * i]);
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

/* What the parts of mark_non_disks share: per part, each cluster's chi
   (V - E + F, doubled), the vertex it was last seen at and its mark. */
typedef struct disk_job {
  const mco_mesh *mesh;
  const mco_topology *t;
  const uint32_t *cluster;
  uint32_t clusters;
  int64_t *chi;
  uint32_t *seen_at;
  uint8_t *pinch, *used;
} disk_job;

/* One part: the faces and the vertices of its share of each, into its own
   sums (integers: the same totals for any cut). */
static void disk_part(void *ctx, int part, int parts) {
  const disk_job *j = (const disk_job *)ctx;
  const mco_topology *t = j->t;
  const uint32_t F = j->mesh->face_count, V = j->mesh->vertex_count;
  size_t at = (size_t)part * j->clusters;
  int64_t *chi = j->chi + at;
  uint32_t *seen_at = j->seen_at + at;
  uint8_t *pinch = j->pinch + at, *used = j->used + at;
  uint32_t fb = mco_part_start(F, part, parts), fe = mco_part_start(F, part + 1, parts);
  for (uint32_t f = fb; f < fe; ++f) {
    uint32_t c = j->cluster[f];
    if (c >= j->clusters) continue;
    used[c] = 1;
    chi[c] += 2; /* F, doubled: E is counted by half-edges below */
    for (uint32_t k = 0; k < 3; ++k) {
      uint32_t o = t->opposite[3 * (size_t)f + k];
      chi[c] -= o != MCO_NONE && j->cluster[o / 3] == c ? 1 : 2; /* inner edges twice */
    }
  }
  uint32_t vb = mco_part_start(V, part, parts), ve = mco_part_start(V, part + 1, parts);
  for (uint32_t v = vb; v < ve; ++v)
    vertex_runs(t, j->cluster, j->clusters, NULL, v, chi, seen_at, pinch);
}

/* Faces a thread takes at least. */
enum { DISK_GRAIN = 65536 };

/* Every cluster whose faces are not a disk (chi != 1, or a pinch: see
   vertex_runs) marked, on threads (the same marks for any); the clusters
   newly marked into *bad_count. */
static mco_result mark_non_disks(const mco_mesh *mesh, const mco_topology *t,
                                 const uint32_t *cluster, uint32_t cluster_count, int threads,
                                 uint8_t *bad, uint32_t *bad_count) {
  int parts = mco_parallel_parts(threads, mesh->face_count, DISK_GRAIN);
  size_t n = (size_t)cluster_count * (size_t)parts + 1;
  disk_job job = {mesh,
                  t,
                  cluster,
                  cluster_count,
                  (int64_t *)mco_calloc_array(n, sizeof(int64_t)),
                  (uint32_t *)mco_calloc_array(n, sizeof(uint32_t)),
                  (uint8_t *)mco_calloc_array(n, 1),
                  (uint8_t *)mco_calloc_array(n, 1)};
  int ok = job.chi && job.seen_at && job.pinch && job.used;
  if (ok) {
    mco_parallel(parts, disk_part, &job);
    for (uint32_t c = 0; c < cluster_count; ++c) {
      int64_t chi = 0;
      uint8_t pinch = 0, used = 0;
      for (int p = 0; p < parts; ++p) {
        size_t at = (size_t)p * cluster_count + c;
        chi += job.chi[at], pinch |= job.pinch[at], used |= job.used[at];
      }
      /* (an empty one: the dual's check) */
      if ((pinch || (used && chi != 2)) && !bad[c]) bad[c] = 1, ++*bad_count;
    }
  }
  free(job.chi);
  free(job.seen_at);
  free(job.pinch);
  free(job.used);
  return ok ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
}

mco_result mco_cluster_check(const mco_mesh *mesh, const mco_topology *t, const uint32_t *cluster,
                             uint32_t cluster_count, const uint8_t *recheck, int threads,
                             uint8_t *bad, uint32_t *bad_count) {
  if (!recheck) {
    face_list all = {NULL, mesh->face_count};
    mco_result r = mark_non_disks(mesh, t, cluster, cluster_count, threads, bad, bad_count);
    if (r == MCO_OK)
      r = mark_split_stretches(mesh, t, cluster, cluster_count, NULL, &all, bad, bad_count);
    return r;
  }
  /* chi = V - E + F of each cluster's faces: 1 exactly for a disk (a
     cluster is never a whole closed component) */
  int64_t *chi = (int64_t *)mco_calloc_array((size_t)cluster_count + 1, sizeof(int64_t));
  uint32_t *seen_at = (uint32_t *)mco_calloc_array((size_t)cluster_count + 1, sizeof(uint32_t));
  uint8_t *used = (uint8_t *)mco_calloc_array((size_t)cluster_count + 1, 1);
  /* the vertices of the checked clusters' faces, each once, and those faces */
  uint8_t *vertex_seen = (uint8_t *)mco_calloc_array((size_t)mesh->vertex_count + 1, 1);
  mco_vec_u32 faces;
  memset(&faces, 0, sizeof faces);
  int ok = chi && seen_at && used && vertex_seen;
  for (uint32_t f = 0; ok && f < mesh->face_count; ++f) {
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
  face_list look = {faces.data, (uint32_t)faces.size};
  for (uint32_t i = 0; i < look.count; ++i) {
    uint32_t f = look.faces[i], c = cluster[f];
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
