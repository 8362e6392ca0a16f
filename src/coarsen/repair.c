/*
 * The dual made a manifold of exactly n vertices (docs/method.md section 6,
 * "When the dual is a manifold" to "Evening out after the collapses"):
 * - the checks: the dual's triangles mark every cluster (dual vertex) that
 *   is unused, on an edge of three or more triangles, on a triangle
 *   repeated, or whose triangles do not form one fan (a cluster twice around
 *   a vertex, two clusters sharing two stretches of boundary, a cluster with
 *   fewer than three neighbours, a diagonal that repeats an edge: each shows
 *   as one of these); the clusters themselves mark every cluster that is not
 *   a topological disk (its faces' Euler characteristic is not 1) and every
 *   two clusters that share more than one stretch of boundary (or a cluster
 *   with more than one stretch of input boundary), whose dual can be a
 *   manifold of lower genus;
 * - the repairs these checks drive (mco_repair): every marked cluster split
 *   in two (split.c) and the minimisation run again around the splits,
 *   round after round, only the clusters a round touched placed and checked
 *   again, until the dual passes (ACVD, Valette, Chassery and Prost 2008,
 *   also splits the clusters of a non-manifold dual, but stops above n);
 *   then the edge collapses back to n (collapse.c, under the link condition
 *   of Dey, Edelsbrunner, Guha and Nekhayev 1999), and where they merged
 *   clusters, the minimisation again and its dual taken where it passes.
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

/* ---- the repairs (docs/method.md section 6, "Repairs by splitting" to
   "Evening out after the collapses") ---- */

/* Rounds of repair after which the splits are no longer followed by the
   minimisation: from then on clusters only halve, so the repairs end within
   a few rounds more. */
enum { REPAIR_MINIMISE_ROUNDS = 3 };

/* Rounds of the minimisation after the collapses (each followed, where
   its dual does not pass, by the repair and the collapses again, as long
   as each round needs fewer collapses than the one before). */
enum { EVEN_ROUNDS = 4 };

/* What the rounds of mco_repair share (its arguments). */
typedef struct repair_job {
  const mco_cluster_input *in;
  mco_work *w;
  uint32_t n, max_passes;
  mco_placement placement;
  mco_stage_progress *repair, *collapse;
  mco_cluster_contacts *contacts;
  mco_coarsen_report *rep;
} repair_job;

/* A clustering's dual and what dual_and_checks marked in it; also handed
   from the minimisation after the collapses (where its dual does not
   pass) to the repair that starts from the same clusters. clusters == 0:
   none. */
typedef struct checked_dual {
  double *position; /* the dual's vertices */
  double *raw;      /* each from its cluster's own faces (see mco_place_clusters) */
  mco_vec_u32 triangles;
  uint8_t *bad, *skipped, *cluster_bad;
  uint8_t *dual_bad; /* the dual's own defects (mco_dual_check) */
  uint8_t *dirty;    /* scratch: clusters whose triangles changed */
  mco_dual_cache *cache;
  uint32_t clusters, bad_count;
} checked_dual;

static void checked_dual_free(checked_dual *d) {
  free(d->position);
  free(d->raw);
  free(d->triangles.data);
  free(d->bad);
  free(d->skipped);
  free(d->cluster_bad);
  free(d->dual_bad);
  free(d->dirty);
  mco_dual_cache_free(d->cache);
  memset(d, 0, sizeof *d);
}

/* Room for `clusters` in each per-cluster array (kept: what is there); 0
   out of memory. */
static int checked_dual_reserve(checked_dual *d, uint32_t clusters) {
  size_t n = (size_t)clusters + 1;
  double *p = (double *)mco_realloc_array(d->position, 3 * n, sizeof(double));
  if (p) d->position = p;
  double *q = (double *)mco_realloc_array(d->raw, 3 * n, sizeof(double));
  if (q) d->raw = q;
  uint8_t *b = (uint8_t *)mco_realloc_array(d->bad, n, 1);
  if (b) d->bad = b;
  uint8_t *k = (uint8_t *)mco_realloc_array(d->skipped, n, 1);
  if (k) d->skipped = k;
  uint8_t *o = (uint8_t *)mco_realloc_array(d->cluster_bad, n, 1);
  if (o) d->cluster_bad = o;
  uint8_t *u = (uint8_t *)mco_realloc_array(d->dual_bad, n, 1);
  if (u) d->dual_bad = u;
  uint8_t *y = (uint8_t *)mco_realloc_array(d->dirty, n, 1);
  if (y) d->dirty = y;
  return p && q && b && k && o && u && y;
}

/* The dual's own defects (mco_dual_check) into d->dual_bad: of the
   clusters marked in d->dirty only, from the triangles that hold one of
   them (a cluster's defects are those of its own triangles), the others'
   kept; all where dirty is NULL. */
static mco_result dual_defects(checked_dual *d, const uint8_t *dirty) {
  const uint32_t *all = d->triangles.data;
  uint32_t T = (uint32_t)(d->triangles.size / 3);
  if (!dirty) {
    uint32_t count = 0;
    return mco_dual_check(all, T, d->clusters, d->dual_bad, &count);
  }
  mco_vec_u32 near;
  memset(&near, 0, sizeof near);
  for (uint32_t i = 0; i < T; ++i) {
    const uint32_t *t = all + 3 * (size_t)i;
    if (!dirty[t[0]] && !dirty[t[1]] && !dirty[t[2]]) continue;
    if (!mco_vec_u32_grow(&near, 3)) {
      free(near.data);
      return MCO_ERROR_OUT_OF_MEMORY;
    }
    memcpy(near.data + near.size, t, 3 * sizeof(uint32_t));
    near.size += 3;
  }
  uint8_t *bad = (uint8_t *)mco_alloc_array((size_t)d->clusters + 1, 1);
  uint32_t count = 0;
  mco_result r =
      bad ? mco_dual_check(near.data, (uint32_t)(near.size / 3), d->clusters, bad, &count)
          : MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t c = 0; r == MCO_OK && c < d->clusters; ++c)
    if (dirty[c]) d->dual_bad[c] = bad[c];
  free(bad);
  free(near.data);
  return r;
}

/* The dual of the working clustering into d (room for `clusters`), its
   vertices placed (with recheck: those of the clusters marked there
   placed again, see mco_place_clusters), and what the checks mark in it: d->bad gets
   every cluster of the dual's defects (mco_dual_check), of the clusters'
   own (mco_cluster_check, kept in d->cluster_bad) and of a polygon the
   dual had to leave out (d->skipped); d->bad_count counts them. With
   previous (the clusters of the last call on d, of which recheck marks
   every cluster with a face changed since, or beside one), the dual is
   built again only around the faces that changed, the clusters' own
   defects looked at again only for those marked in recheck (the others
   have the same faces and neighbours) and the dual's defects only for
   the clusters whose triangles changed; NULL: all. */
static mco_result dual_and_checks(const mco_work *w, uint32_t clusters, mco_placement placement,
                                  const uint32_t *previous, const uint8_t *recheck, checked_dual *d,
                                  mco_coarsen_report *rep) {
  memset(d->skipped, 0, clusters);
  d->clusters = clusters;
  d->bad_count = 0;
  d->triangles.size = 0;
  double t0 = mco_seconds();
  mco_result r = mco_place_clusters(w, clusters, placement, recheck, d->raw, d->position);
  double t1 = mco_seconds();
  mco_dual_defects defects;
  if (r == MCO_OK && !d->cache && !(d->cache = mco_dual_cache_new())) r = MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    memset(d->dirty, 0, clusters);
    r = mco_dual_build(&w->mesh, &w->topo, w->cluster, previous, d->position, clusters, d->cache,
                       &d->triangles, &defects, d->skipped, d->dirty);
  }
  rep->seconds_place += t1 - t0;
  rep->seconds_dual += mco_seconds() - t1;
  if (r == MCO_OK) r = dual_defects(d, previous ? d->dirty : NULL);
  for (uint32_t c = 0; r == MCO_OK && c < clusters; ++c)
    if ((d->bad[c] = d->dual_bad[c]) != 0) d->bad_count++;
  for (uint32_t c = 0; c < clusters; ++c)
    if (!recheck || recheck[c]) d->cluster_bad[c] = 0;
  uint32_t own = 0;
  if (r == MCO_OK)
    r = mco_cluster_check(&w->mesh, &w->topo, w->cluster, clusters, recheck, w->threads,
                          d->cluster_bad, &own);
  for (uint32_t c = 0; r == MCO_OK && c < clusters; ++c)
    if ((d->skipped[c] || d->cluster_bad[c]) && !d->bad[c]) d->bad[c] = 1, ++d->bad_count;
  return r;
}

/* recheck[c] = 1 for every cluster that has a face whose cluster changed
   from `previous` (under its old label or its new one), or a face beside
   one: those whose own defects may have changed. */
static void mark_recheck(const mco_work *w, const uint32_t *previous, uint32_t clusters,
                         uint8_t *recheck) {
  memset(recheck, 0, clusters);
  for (uint32_t f = 0; f < w->mesh.face_count; ++f) {
    uint32_t c = w->cluster[f];
    if (c == previous[f]) continue;
    if (c < clusters) recheck[c] = 1;
    if (previous[f] < clusters) recheck[previous[f]] = 1;
    for (uint32_t k = 0; k < 3; ++k) {
      uint32_t o = w->topo.opposite[3 * (size_t)f + k];
      if (o != MCO_NONE && w->cluster[o / 3] < clusters) recheck[w->cluster[o / 3]] = 1;
    }
  }
}

/* After a repair changed some faces' clusters (previous: the clusters
   before it): the minimisation again, from those faces and their
   neighbours only; the report counts it. */
static mco_result repair_minimise(const repair_job *job, uint32_t n, const uint32_t *previous,
                                  uint8_t *active, uint32_t round) {
  const mco_work *w = job->w;
  const uint32_t F = w->mesh.face_count;
  memset(active, 0, F);
  for (uint32_t f = 0; f < F; ++f) {
    if (w->cluster[f] == previous[f]) continue;
    active[f] = 1;
    for (uint32_t k = 0; k < 3; ++k) {
      uint32_t o = w->topo.opposite[3 * (size_t)f + k];
      if (o != MCO_NONE) active[o / 3] = 1;
    }
  }
  mco_cluster_progress again;
  memset(&again, 0, sizeof again);
  again.start_active = active;
  again.contacts = job->contacts; /* as the last minimisation left them */
  again.contacts_from = previous;
  again.tick = mco_stage_pass;
  again.tick_user = job->repair;
  mco_result r = mco_cluster_minimize(job->in, w->cluster, n, job->max_passes, &again);
  job->rep->repair_rounds = round + 1;
  job->rep->repair_moves += again.moves;
  job->rep->energy_repaired = again.energy_final;
  return r;
}

/* The clusters to split this round: the bad ones of two faces or more;
   where every bad one is a single face, those of two faces or more that
   share an input vertex with one, ring after ring (a dual whose clusters
   are all single faces is manifold: the refined input's own dual).
   Returns how many were selected. */
static mco_result select_splits(const mco_work *w, uint32_t count, uint8_t *bad, uint8_t *selected,
                                uint32_t *selected_count) {
  const uint32_t F = w->mesh.face_count;
  uint32_t *faces = (uint32_t *)mco_calloc_array((size_t)count + 1, sizeof(uint32_t));
  if (!faces) return MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t f = 0; f < F; ++f)
    if (w->cluster[f] != MCO_NONE) faces[w->cluster[f]]++;
  uint32_t chosen = 0;
  for (;;) {
    uint32_t grew = 0;
    for (uint32_t c = 0; c < count; ++c) {
      selected[c] = bad[c] && faces[c] > 1;
      chosen += selected[c];
    }
    if (chosen) break;
    /* one ring more: clusters sharing an input vertex with a bad one */
    const mco_topology *t = &w->topo;
    for (uint32_t v = 0; v < w->mesh.vertex_count; ++v) {
      uint32_t b = t->fan_offsets[v], e = t->fan_offsets[v + 1], touches = 0;
      for (uint32_t i = b; i < e && !touches; ++i) {
        uint32_t c = w->cluster[t->fan_faces[i]];
        touches = c != MCO_NONE && bad[c] == 1;
      }
      if (!touches) continue;
      for (uint32_t i = b; i < e; ++i) {
        uint32_t c = w->cluster[t->fan_faces[i]];
        if (c != MCO_NONE && !bad[c]) bad[c] = 2, ++grew;
      }
    }
    for (uint32_t c = 0; c < count; ++c) bad[c] = bad[c] ? 1 : 0;
    if (!grew) break; /* nothing left to split: cannot happen (see above) */
  }
  free(faces);
  *selected_count = chosen;
  return MCO_OK;
}

/* The dual of the clustering, and where it is not manifold (mco_dual_check,
   or a polygon the dual had to leave out) the clusters involved split in
   two and the minimisation run again around them, until it is; *count: the
   clusters then, *position and *triangles the dual (replaced). Starts from
   `checked` (taken over) where it holds these clusters. */
static mco_result repair_by_splits(const repair_job *job, checked_dual *checked, double **position,
                                   mco_vec_u32 *triangles, uint32_t *count) {
  mco_work *w = job->w;
  const uint32_t F = w->mesh.face_count, n = job->n;
  checked_dual d;
  memset(&d, 0, sizeof d);
  uint8_t *recheck = NULL;
  uint32_t *previous = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  uint8_t *active = (uint8_t *)mco_alloc_array((size_t)F + 1, 1);
  mco_result r = previous && active ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  uint32_t clusters = n;
  for (uint32_t round = 0; r == MCO_OK; ++round) {
    if (mco_stage_start(job->repair)) {
      r = MCO_ERROR_CANCELLED;
      break;
    }
    if (round == 0 && checked->clusters == clusters) {
      d = *checked; /* these clusters checked already */
      memset(checked, 0, sizeof *checked);
    } else {
      uint8_t *e = (uint8_t *)mco_realloc_array(recheck, (size_t)clusters + 1, 1);
      if (e) recheck = e;
      if (!e || !checked_dual_reserve(&d, clusters)) {
        r = MCO_ERROR_OUT_OF_MEMORY;
        break;
      }
      /* after the first round, only the clusters the splits (and their
         minimisation) touched are placed and checked again */
      if (round > 0) mark_recheck(w, previous, clusters, recheck);
      r = dual_and_checks(w, clusters, job->placement, round > 0 ? previous : NULL,
                          round > 0 ? recheck : NULL, &d, job->rep);
    }
    if (r != MCO_OK || d.bad_count == 0) break;
    uint32_t chosen = 0, after = clusters;
    r = select_splits(w, clusters, d.bad, d.skipped, &chosen);
    if (r == MCO_OK && chosen == 0) r = MCO_ERROR_INTERNAL; /* a bug: see select_splits */
    if (r == MCO_OK) {
      memcpy(previous, w->cluster, sizeof(uint32_t) * F);
      r = mco_cluster_split(job->in, w->cluster, clusters, d.skipped, &after);
    }
    clusters = after;
    if (r == MCO_OK && round < REPAIR_MINIMISE_ROUNDS)
      r = repair_minimise(job, clusters, previous, active, round);
    job->rep->repair_rounds = round + 1;
  }
  free(*position);
  free(triangles->data);
  *position = d.position, *triangles = d.triangles;
  d.position = NULL, d.triangles.data = NULL;
  checked_dual_free(&d);
  free(recheck);
  free(active);
  free(previous);
  *count = clusters;
  return r;
}

/* The collapse stage's changes, their clusters turned into the cleaned
   input's components (before w->cluster is relabelled). */
static mco_result record_collapse_changes(const mco_work *w, uint32_t clusters,
                                          const mco_change_list *made, mco_change_list *changes) {
  uint32_t *group = (uint32_t *)mco_alloc_array((size_t)clusters + 1, sizeof(uint32_t));
  if (!group) return MCO_ERROR_OUT_OF_MEMORY;
  memset(group, 0xff, sizeof(uint32_t) * clusters);
  for (uint32_t f = 0; f < w->mesh.face_count; ++f)
    if (w->cluster[f] != MCO_NONE) group[w->cluster[f]] = w->group[f];
  mco_result r = MCO_OK;
  for (uint32_t i = 0; r == MCO_OK && i < made->count; ++i) {
    const mco_topology_change *c = &made->items[i];
    uint32_t component = c->component < clusters ? group[c->component] : MCO_NONE;
    if (!mco_change_add(changes, c->kind, c->point, component)) r = MCO_ERROR_OUT_OF_MEMORY;
  }
  free(group);
  return r;
}

/* The repair by splits, then the collapses back to n: *coarse (replaced)
   is the mesh, w->cluster relabelled to its vertices, *made what the
   collapse stage did (its changes' components those of the cleaned input;
   the caller frees made->changes.items). */
static mco_result repair_and_collapse(const repair_job *job, checked_dual *checked,
                                      mco_mesh *coarse, mco_collapse_report *made) {
  mco_coarsen_report *rep = job->rep;
  mco_work *w = job->w;
  const uint32_t n = job->n;
  double t0 = mco_seconds();
  double *position = NULL;
  mco_vec_u32 triangles;
  memset(&triangles, 0, sizeof triangles);
  uint32_t count = n;
  mco_result r = repair_by_splits(job, checked, &position, &triangles, &count);
  rep->clusters_added += count - n;
  rep->seconds_repair += mco_seconds() - t0;
  t0 = mco_seconds();
  mco_mesh_free(coarse);
  coarse->vertex_count = count;
  coarse->face_count = (uint32_t)(triangles.size / 3);
  coarse->positions = position;
  coarse->indices = triangles.data;
  uint32_t *vertex_map = NULL, *origin = NULL;
  double *cluster_area = NULL;
  if (r == MCO_OK) {
    vertex_map = (uint32_t *)mco_alloc_array((size_t)count + 1, sizeof(uint32_t));
    cluster_area = (double *)mco_calloc_array((size_t)count + 1, sizeof(double));
    if (!vertex_map || !cluster_area) r = MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t f = 0; r == MCO_OK && f < w->mesh.face_count; ++f)
    if (w->cluster[f] != MCO_NONE) cluster_area[w->cluster[f]] += w->weight[f];
  mco_collapse_report collapsed;
  memset(&collapsed, 0, sizeof collapsed);
  if (r == MCO_OK && mco_stage_start(job->collapse)) r = MCO_ERROR_CANCELLED;
  if (r == MCO_OK) r = mco_collapse_to(coarse, cluster_area, n, vertex_map, &origin, &collapsed);
  *made = collapsed;
  memset(&made->changes, 0, sizeof made->changes);
  if (r == MCO_OK) r = record_collapse_changes(w, count, &collapsed.changes, &made->changes);
  if (r == MCO_OK)
    for (uint32_t f = 0; f < w->mesh.face_count; ++f)
      if (w->cluster[f] != MCO_NONE) w->cluster[f] = vertex_map[w->cluster[f]];
  free(collapsed.changes.items);
  free(cluster_area);
  free(vertex_map);
  free(origin);
  rep->seconds_collapse += mco_seconds() - t0;
  return r;
}

/* After the collapses, which merge clusters: the minimisation again over
   the n clusters, and where the dual of its result passes every check,
   that dual in place of the collapsed mesh (*taken; its clusters even in
   size); else w->cluster is the minimised clustering, for the repair to
   start from, and `checked` its dual and checks. */
static mco_result minimise_merged(const repair_job *job, mco_mesh *coarse, int *taken,
                                  checked_dual *checked) {
  mco_work *w = job->w;
  const uint32_t n = job->n;
  checked_dual d;
  memset(&d, 0, sizeof d);
  *taken = 0;
  if (mco_stage_start(job->repair)) return MCO_ERROR_CANCELLED;
  mco_result r = checked_dual_reserve(&d, n) ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    mco_cluster_progress again;
    memset(&again, 0, sizeof again);
    again.tick = mco_stage_pass;
    again.tick_user = job->repair;
    again.contacts = job->contacts; /* made again: the collapses relabelled the clusters */
    r = mco_cluster_minimize(job->in, w->cluster, n, job->max_passes, &again);
  }
  if (r == MCO_OK) r = dual_and_checks(w, n, job->placement, NULL, NULL, &d, job->rep);
  if (r == MCO_OK && d.bad_count == 0) {
    *taken = 1;
    free(coarse->positions);
    free(coarse->indices);
    coarse->positions = d.position;
    coarse->indices = d.triangles.data;
    coarse->face_count = (uint32_t)(d.triangles.size / 3);
    d.position = NULL, d.triangles.data = NULL;
  } else if (r == MCO_OK) {
    /* for the repair, which starts from these clusters */
    checked_dual_free(checked);
    *checked = d;
    memset(&d, 0, sizeof d);
  }
  checked_dual_free(&d);
  return r;
}

/* *all: whether each of the n clusters holds a face. */
static mco_result every_vertex_has_faces(const mco_work *w, uint32_t n, int *all) {
  uint8_t *has = (uint8_t *)mco_calloc_array((size_t)n + 1, 1);
  if (!has) return MCO_ERROR_OUT_OF_MEMORY;
  mco_clusters_with_faces(w, n, has);
  uint32_t c = 0;
  while (c < n && has[c]) ++c;
  free(has);
  *all = c == n;
  return MCO_OK;
}

/* The collapse stage as it made the output into the report (none of its
   changes of topology where the minimised clusters' dual was taken), its
   changes appended to `changes`. */
static mco_result report_collapses(const mco_collapse_report *made, int taken,
                                   mco_change_list *changes, mco_coarsen_report *rep) {
  rep->collapses = made->collapses + made->collapses_folding;
  rep->collapses_folding = made->collapses_folding;
  rep->edge_splits = made->edge_splits;
  if (taken) return MCO_OK;
  rep->necks_cut = made->necks_cut;
  rep->handles_cut_coarse = made->handles_cut;
  rep->holes_closed_coarse = made->holes_closed;
  rep->holes_opened_coarse = made->holes_opened;
  for (uint32_t i = 0; i < made->changes.count; ++i) {
    const mco_topology_change *c = &made->changes.items[i];
    if (!mco_change_add(changes, c->kind, c->point, c->component)) return MCO_ERROR_OUT_OF_MEMORY;
  }
  return MCO_OK;
}

mco_result mco_repair(const mco_cluster_input *in, mco_work *w, uint32_t n, uint32_t max_passes,
                      mco_placement placement, mco_stage_progress *repair,
                      mco_stage_progress *collapse, mco_cluster_contacts *contacts,
                      mco_mesh *coarse, mco_change_list *changes, mco_coarsen_report *rep) {
  repair_job job = {in, w, n, max_passes, placement, repair, collapse, contacts, rep};
  mco_collapse_report made; /* of the last round: the one whose mesh stays */
  memset(&made, 0, sizeof made);
  mco_result r = MCO_OK;
  int taken = 0;
  uint32_t merges_before = UINT32_MAX;
  checked_dual checked; /* from one round's minimisation to the next round's repair */
  memset(&checked, 0, sizeof checked);
  for (uint32_t round = 0; r == MCO_OK; ++round) {
    int all = 0;
    free(made.changes.items);
    memset(&made, 0, sizeof made);
    r = repair_and_collapse(&job, &checked, coarse, &made);
    uint32_t merges = made.collapses + made.collapses_folding;
    /* not converging: the rounds would cost as much as the first for nothing */
    if (r == MCO_OK && merges && round < EVEN_ROUNDS && merges < merges_before)
      r = every_vertex_has_faces(w, n, &all);
    if (r != MCO_OK || !all) break; /* or vertices the collapse stage made have no cluster */
    merges_before = merges;
    double t1 = mco_seconds();
    r = minimise_merged(&job, coarse, &taken, &checked);
    rep->seconds_repair += mco_seconds() - t1;
    if (taken) break;
  }
  if (r == MCO_OK) r = report_collapses(&made, taken, changes, rep);
  free(made.changes.items);
  checked_dual_free(&checked);
  return r;
}
