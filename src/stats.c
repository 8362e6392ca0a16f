/*
 * Statistics of a mesh as it is, with the definitions of the project's mesh
 * manifest (data/meshes/MANIFEST.md): edges, boundary edges and loops,
 * non-manifold edges and vertices, vertex-connected and edge-connected
 * components, duplicate positions, degenerate, duplicate and zero-area
 * faces, Euler characteristic, bounding box and area. Edges are walked at
 * their lower vertex through the vertex -> corner incidence, so no global
 * edge table is built. Also the exact and tolerant welds that find equal
 * positions.
 */
#include "internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- equal positions ---- */

static inline uint64_t mix64(uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  x ^= x >> 33;
  return x;
}

static inline uint64_t hash_position(const double *p) {
  uint64_t h = 0;
  for (int k = 0; k < 3; ++k) {
    double x = p[k] + 0.0; /* -0 -> +0 */
    uint64_t bits;
    memcpy(&bits, &x, 8);
    h = mix64(h ^ bits) + (uint64_t)k;
  }
  return h;
}

static size_t table_size_for(uint32_t count) {
  size_t size = 16;
  while (size < (size_t)count * 2) size <<= 1;
  return size;
}

/* Each part of the work takes the vertices whose hash falls in its share of
   the hash space, in index order, into a table of its own: the first vertex
   of each position is found whatever the number of parts. */
typedef struct weld_job {
  const double *positions;
  uint32_t count;
  const uint8_t *mask;
  uint32_t *rep;
  uint64_t *hashes;
  int phase;
  mco_result result;
} weld_job;

static void weld_part(void *ctx, int part, int parts) {
  weld_job *job = (weld_job *)ctx;
  if (job->phase == 0) {
    uint32_t begin = (uint32_t)((uint64_t)job->count * (uint64_t)part / (uint64_t)parts);
    uint32_t end = (uint32_t)((uint64_t)job->count * (uint64_t)(part + 1) / (uint64_t)parts);
    for (uint32_t v = begin; v < end; ++v)
      job->hashes[v] = hash_position(job->positions + 3 * (size_t)v);
    return;
  }
  /* how many of the vertices fall here: size the table from that */
  uint32_t mine = 0;
  for (uint32_t v = 0; v < job->count; ++v)
    mine += (!job->mask || job->mask[v]) && (int)(job->hashes[v] % (uint64_t)parts) == part;
  size_t size = table_size_for(mine);
  uint32_t *table = (uint32_t *)mco_alloc_array(size, sizeof(uint32_t));
  if (!table) {
    __atomic_store_n(&job->result, MCO_ERROR_OUT_OF_MEMORY, __ATOMIC_RELAXED);
    return;
  }
  memset(table, 0xff, size * sizeof(uint32_t));
  const double *positions = job->positions;
  for (uint32_t v = 0; v < job->count; ++v) {
    if (job->mask && !job->mask[v]) {
      if (part == 0) job->rep[v] = MCO_NONE;
      continue;
    }
    uint64_t h = job->hashes[v];
    if ((int)(h % (uint64_t)parts) != part) continue;
    const double *p = positions + 3 * (size_t)v;
    size_t slot = (size_t)(h >> 8) & (size - 1);
    for (;;) {
      uint32_t u = table[slot];
      if (u == MCO_NONE) {
        table[slot] = v;
        job->rep[v] = v;
        break;
      }
      const double *q = positions + 3 * (size_t)u;
      if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) {
        job->rep[v] = u;
        break;
      }
      slot = (slot + 1) & (size - 1);
    }
  }
  free(table);
}

mco_result mco_weld_exact(const double *positions, uint32_t count, const uint8_t *mask,
                          uint32_t *rep) {
  return mco_weld_exact_threads(positions, count, mask, rep, 0);
}

mco_result mco_weld_exact_threads(const double *positions, uint32_t count, const uint8_t *mask,
                                  uint32_t *rep, int threads) {
  weld_job job = {positions, count, mask, rep, NULL, 0, MCO_OK};
  job.hashes = (uint64_t *)mco_alloc_array((size_t)count + 1, sizeof(uint64_t));
  if (!job.hashes) return MCO_ERROR_OUT_OF_MEMORY;
  int parts = count >= 100000 ? mco_thread_count(threads) : 1;
  mco_parallel(parts, weld_part, &job);
  job.phase = 1;
  mco_parallel(parts, weld_part, &job);
  free(job.hashes);
  return job.result;
}

mco_result mco_weld_tolerance(const double *positions, uint32_t count, const uint8_t *mask,
                              double distance, uint32_t *rep) {
  if (!(distance > 0)) return mco_weld_exact(positions, count, mask, rep);
  /* grid of cells of side `distance`: a match lies in one of the 27 cells around */
  size_t size = table_size_for(count);
  uint32_t *table = (uint32_t *)mco_alloc_array(size, sizeof(uint32_t));
  uint32_t *next = (uint32_t *)mco_alloc_array(count, sizeof(uint32_t)); /* chain per cell */
  int64_t *cell = (int64_t *)mco_alloc_array((size_t)count * 3, sizeof(int64_t));
  if (!table || !next || !cell) {
    free(table);
    free(next);
    free(cell);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  memset(table, 0xff, size * sizeof(uint32_t));
  double d2 = distance * distance;
  for (uint32_t v = 0; v < count; ++v) {
    if (mask && !mask[v]) {
      rep[v] = MCO_NONE;
      continue;
    }
    const double *p = positions + 3 * (size_t)v;
    int64_t c[3];
    for (int k = 0; k < 3; ++k) c[k] = (int64_t)floor(p[k] / distance);
    uint32_t found = MCO_NONE;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          int64_t q[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
          uint64_t h = mix64(mix64(mix64((uint64_t)q[0]) ^ (uint64_t)q[1]) ^ (uint64_t)q[2]);
          size_t slot = (size_t)h & (size - 1);
          while (table[slot] != MCO_NONE) {
            uint32_t head = table[slot];
            if (cell[3 * (size_t)head] == q[0] && cell[3 * (size_t)head + 1] == q[1] &&
                cell[3 * (size_t)head + 2] == q[2]) {
              for (uint32_t u = head; u != MCO_NONE; u = next[u]) {
                const double *r = positions + 3 * (size_t)u;
                double e[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
                if (e[0] * e[0] + e[1] * e[1] + e[2] * e[2] <= d2 && u < found) found = u;
              }
              break;
            }
            slot = (slot + 1) & (size - 1);
          }
        }
    if (found != MCO_NONE) {
      rep[v] = found;
      continue;
    }
    rep[v] = v;
    for (int k = 0; k < 3; ++k) cell[3 * (size_t)v + (size_t)k] = c[k];
    uint64_t h = mix64(mix64(mix64((uint64_t)c[0]) ^ (uint64_t)c[1]) ^ (uint64_t)c[2]);
    size_t slot = (size_t)h & (size - 1);
    for (;;) {
      uint32_t head = table[slot];
      if (head == MCO_NONE) {
        table[slot] = v;
        next[v] = MCO_NONE;
        break;
      }
      if (cell[3 * (size_t)head] == c[0] && cell[3 * (size_t)head + 1] == c[1] &&
          cell[3 * (size_t)head + 2] == c[2]) {
        /* append to the chain, keeping index order */
        uint32_t u = head;
        while (next[u] != MCO_NONE) u = next[u];
        next[u] = v;
        next[v] = MCO_NONE;
        break;
      }
      slot = (slot + 1) & (size - 1);
    }
  }
  free(table);
  free(next);
  free(cell);
  return MCO_OK;
}

/* ---- statistics ---- */

typedef struct sorted_face {
  uint32_t v[3];
} sorted_face;

static int compare_sorted_face(const void *a, const void *b) {
  const sorted_face *x = (const sorted_face *)a, *y = (const sorted_face *)b;
  for (int k = 0; k < 3; ++k)
    if (x->v[k] != y->v[k]) return x->v[k] < y->v[k] ? -1 : 1;
  return 0;
}

mco_result mco_mesh_stats_compute(const mco_mesh *mesh, mco_mesh_stats *s) {
  if (!mesh || !s) return MCO_ERROR_INVALID_ARGUMENT;
  memset(s, 0, sizeof *s);
  const uint32_t V = mesh->vertex_count, F = mesh->face_count;
  const uint32_t *idx = mesh->indices;
  for (size_t i = 0; i < (size_t)F * 3; ++i)
    if (idx[i] >= V) return MCO_ERROR_INVALID_ARGUMENT;
  s->vertices = V;
  s->faces = F;
  mco_incidence inc;
  memset(&inc, 0, sizeof inc);
  /* ends beside the corners where the fans are found from them (no face repeats an index) */
  int with_ends = 1;
  for (size_t i = 0; with_ends && i < (size_t)F * 3; i += 3)
    with_ends = idx[i] != idx[i + 1] && idx[i + 1] != idx[i + 2] && idx[i] != idx[i + 2];
  mco_result r = mco_incidence_build_parts(mesh, &inc, mco_thread_count(0), with_ends);
  if (r != MCO_OK) return r;
  size_t halfedges = (size_t)F * 3;
  uint32_t *vertex_parent = (uint32_t *)mco_alloc_array((size_t)V + 1, sizeof(uint32_t));
  uint32_t *loop_parent = (uint32_t *)mco_alloc_array((size_t)V + 1, sizeof(uint32_t));
  /* the pairing itself is needed only where the fans are walked through it */
  uint32_t *opposite = NULL;
  uint8_t *visited = NULL; /* the fan walk's marks, where faces repeat an index */
  uint8_t *flag = (uint8_t *)mco_calloc_array((size_t)V + 1, 1);
  mco_vec_u32 degenerate;
  memset(&degenerate, 0, sizeof degenerate);
  if (!vertex_parent || !loop_parent || !flag) {
    r = MCO_ERROR_OUT_OF_MEMORY;
    goto done;
  }
  for (uint32_t v = 0; v < V; ++v) vertex_parent[v] = loop_parent[v] = v;

  for (uint32_t f = 0; f < F; ++f) {
    uint32_t a = idx[3 * (size_t)f], b = idx[3 * (size_t)f + 1], c = idx[3 * (size_t)f + 2];
    double area =
        mco_triangle_area(mesh->positions + 3 * (size_t)a, mesh->positions + 3 * (size_t)b,
                          mesh->positions + 3 * (size_t)c);
    s->area += area;
    if (a == b || b == c || a == c) {
      s->degenerate_faces++;
      if (!mco_vec_u32_grow(&degenerate, 1)) {
        r = MCO_ERROR_OUT_OF_MEMORY;
        goto done;
      }
      degenerate.data[degenerate.size++] = f;
    } else if (area == 0) {
      s->zero_area_faces++;
    }
  }
  int have_box = 0;
  for (uint32_t v = 0; v < V; ++v) {
    if (inc.offsets[v + 1] == inc.offsets[v]) continue;
    s->referenced_vertices++;
    const double *p = mesh->positions + 3 * (size_t)v;
    for (int k = 0; k < 3; ++k) {
      if (!have_box || p[k] < s->bbox_min[k]) s->bbox_min[k] = p[k];
      if (!have_box || p[k] > s->bbox_max[k]) s->bbox_max[k] = p[k];
    }
    have_box = 1;
  }
  /* equal positions: the weld's representatives (vertex_parent is free now) */
  r = mco_weld_exact(mesh->positions, V, NULL, vertex_parent);
  if (r != MCO_OK) goto done;
  for (uint32_t v = 0; v < V; ++v) s->duplicate_positions += vertex_parent[v] != v;

  /* the edge walk pairs half-edges, joins boundary loops and faces, and
     counts each vertex's fans as soon as its edges are paired */
  uint32_t *face_parent = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  if (!face_parent) {
    r = MCO_ERROR_OUT_OF_MEMORY;
    goto done;
  }
  for (uint32_t f = 0; f < F; ++f) face_parent[f] = f;
  if (s->degenerate_faces > 0 &&
      (!(visited = (uint8_t *)mco_calloc_array(halfedges + 1, 1)) ||
       !(opposite = (uint32_t *)mco_alloc_array(halfedges + 1, sizeof(uint32_t))))) {
    free(face_parent);
    r = MCO_ERROR_OUT_OF_MEMORY;
    goto done;
  }
  mco_fan_walker walker;
  memset(&walker, 0, sizeof walker);
  walker.visited = visited;
  walker.degenerate = s->degenerate_faces > 0;
  mco_pair_extras extras;
  memset(&extras, 0, sizeof extras);
  extras.loop_parent = loop_parent;
  extras.face_parent = face_parent;
  extras.walker = &walker;
  mco_edge_counts counts;
  r = mco_pair_halfedges_ex(mesh, &inc, opposite, &extras, &counts);
  if (r != MCO_OK) {
    free(face_parent);
    goto done;
  }
  s->edges = counts.edges;
  s->boundary_edges = counts.boundary_edges;
  s->nonmanifold_edges = counts.nonmanifold_edges;
  s->duplicate_faces = (uint32_t)counts.duplicate_faces;
  s->nonmanifold_vertices = extras.multi_fan_vertices;
  for (uint32_t f = 0; f < F; ++f) s->edge_components += face_parent[f] == f;
  free(face_parent);
  /* components through shared vertices: where every vertex has one fan, the
     faces around each vertex are joined through edges, and these are the
     edge-connected ones */
  if (s->nonmanifold_vertices == 0) {
    s->components = s->edge_components;
  } else {
    for (uint32_t v = 0; v < V; ++v) vertex_parent[v] = v;
    for (uint32_t f = 0; f < F; ++f) {
      mco_uf_union(vertex_parent, idx[3 * (size_t)f], idx[3 * (size_t)f + 1]);
      mco_uf_union(vertex_parent, idx[3 * (size_t)f], idx[3 * (size_t)f + 2]);
    }
    for (uint32_t v = 0; v < V; ++v)
      s->components += inc.offsets[v + 1] > inc.offsets[v] && mco_uf_find(vertex_parent, v) == v;
  }
  /* boundary loops: union-find sets of two or more vertices */
  for (uint32_t v = 0; v < V; ++v)
    if (loop_parent[v] != v) flag[mco_uf_find(loop_parent, v)] = 1;
  for (uint32_t v = 0; v < V; ++v) s->boundary_loops += flag[v];

  /* repeats among degenerate faces (the edge walk sees only the others) */
  if (degenerate.size > 1) {
    sorted_face *list = (sorted_face *)mco_alloc_array(degenerate.size, sizeof(sorted_face));
    if (!list) {
      r = MCO_ERROR_OUT_OF_MEMORY;
      goto done;
    }
    for (size_t i = 0; i < degenerate.size; ++i) {
      uint32_t *t = list[i].v;
      memcpy(t, idx + 3 * (size_t)degenerate.data[i], 3 * sizeof(uint32_t));
      uint32_t x;
      if (t[0] > t[1]) x = t[0], t[0] = t[1], t[1] = x;
      if (t[1] > t[2]) x = t[1], t[1] = t[2], t[2] = x;
      if (t[0] > t[1]) x = t[0], t[0] = t[1], t[1] = x;
    }
    qsort(list, degenerate.size, sizeof *list, compare_sorted_face);
    for (size_t i = 1; i < degenerate.size; ++i)
      s->duplicate_faces += compare_sorted_face(&list[i], &list[i - 1]) == 0;
    free(list);
  }
  s->euler_characteristic = (int64_t)s->referenced_vertices - (int64_t)s->edges + (int64_t)F;
done:
  free(vertex_parent);
  free(loop_parent);
  free(opposite);
  free(visited);
  free(flag);
  free(degenerate.data);
  mco_incidence_free(&inc);
  return r;
}
