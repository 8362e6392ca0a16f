/*
 * Statistics of a mesh as it is, with the definitions of the project's mesh
 * manifest (../shared/meshes/MANIFEST.md): edges, boundary edges and loops,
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

mco_result mco_weld_exact(const double *positions, uint32_t count, const uint8_t *mask, uint32_t *rep) {
  size_t size = table_size_for(count);
  uint32_t *table = (uint32_t *)mco_alloc_array(size, sizeof(uint32_t));
  if (!table) return MCO_ERROR_OUT_OF_MEMORY;
  memset(table, 0xff, size * sizeof(uint32_t));
  for (uint32_t v = 0; v < count; ++v) {
    if (mask && !mask[v]) {
      rep[v] = MCO_NONE;
      continue;
    }
    const double *p = positions + 3 * (size_t)v;
    size_t slot = (size_t)hash_position(p) & (size - 1);
    for (;;) {
      uint32_t u = table[slot];
      if (u == MCO_NONE) {
        table[slot] = v;
        rep[v] = v;
        break;
      }
      const double *q = positions + 3 * (size_t)u;
      if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) {
        rep[v] = u;
        break;
      }
      slot = (slot + 1) & (size - 1);
    }
  }
  free(table);
  return MCO_OK;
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

static int compare_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : x > y;
}

typedef struct fan_item {
  uint32_t other; /* neighbour vertex across the corner's edge */
  uint32_t slot;  /* position of the corner in the vertex's list */
} fan_item;

static int compare_fan_item(const void *a, const void *b) {
  const fan_item *x = (const fan_item *)a, *y = (const fan_item *)b;
  if (x->other != y->other) return x->other < y->other ? -1 : 1;
  return x->slot < y->slot ? -1 : x->slot > y->slot;
}

/* Number of fans (groups of faces joined through edges at v) around v. */
static uint32_t count_fans(const mco_mesh *mesh, const mco_incidence *inc, uint32_t v,
                           fan_item *items, uint32_t *parent) {
  uint32_t begin = inc->offsets[v], n = inc->offsets[v + 1] - begin;
  const uint32_t *idx = mesh->indices;
  size_t m = 0;
  for (uint32_t i = 0; i < n; ++i) {
    uint32_t c = inc->corners[begin + i], f3 = c - c % 3, k = c % 3;
    parent[i] = i;
    uint32_t next = idx[f3 + (k + 1) % 3], prev = idx[f3 + (k + 2) % 3];
    if (next != v) items[m].other = next, items[m].slot = i, ++m;
    if (prev != v) items[m].other = prev, items[m].slot = i, ++m;
    /* a degenerate face lists v twice: its corners are one face */
    if (i > 0 && inc->corners[begin + i - 1] / 3 == c / 3) mco_uf_union(parent, i - 1, i);
  }
  if (m > 32) {
    qsort(items, m, sizeof *items, compare_fan_item);
  } else {
    for (size_t i = 1; i < m; ++i) {
      fan_item x = items[i];
      size_t j = i;
      while (j > 0 && compare_fan_item(&items[j - 1], &x) > 0) items[j] = items[j - 1], --j;
      items[j] = x;
    }
  }
  for (size_t i = 1; i < m; ++i)
    if (items[i].other == items[i - 1].other) mco_uf_union(parent, items[i - 1].slot, items[i].slot);
  uint32_t fans = 0;
  for (uint32_t i = 0; i < n; ++i) fans += parent[i] == i;
  return fans;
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
  mco_result r = mco_incidence_build(mesh, &inc);
  if (r != MCO_OK) return r;
  uint32_t *vertex_parent = (uint32_t *)mco_alloc_array(V, sizeof(uint32_t));
  uint32_t *loop_parent = (uint32_t *)mco_alloc_array(V, sizeof(uint32_t));
  uint32_t *face_parent = (uint32_t *)mco_alloc_array(F, sizeof(uint32_t));
  uint8_t *on_boundary = (uint8_t *)calloc((size_t)V + 1, 1);
  uint32_t *rep = (uint32_t *)mco_alloc_array(V, sizeof(uint32_t));
  mco_edge_use *uses = NULL;
  size_t use_capacity = 0, local_capacity = 0;
  fan_item *items = NULL;
  uint32_t *local_parent = NULL;
  uint64_t *keys = NULL;
  if (!vertex_parent || !loop_parent || !face_parent || !on_boundary || !rep) {
    r = MCO_ERROR_OUT_OF_MEMORY;
    goto done;
  }
  for (uint32_t v = 0; v < V; ++v) vertex_parent[v] = loop_parent[v] = v;
  for (uint32_t f = 0; f < F; ++f) face_parent[f] = f;

  int have_box = 0;
  for (uint32_t f = 0; f < F; ++f) {
    uint32_t a = idx[3 * (size_t)f], b = idx[3 * (size_t)f + 1], c = idx[3 * (size_t)f + 2];
    mco_uf_union(vertex_parent, a, b);
    mco_uf_union(vertex_parent, a, c);
    const double *pa = mesh->positions + 3 * (size_t)a, *pb = mesh->positions + 3 * (size_t)b,
                 *pc = mesh->positions + 3 * (size_t)c;
    double area = mco_triangle_area(pa, pb, pc);
    s->area += area;
    if (a == b || b == c || a == c) s->degenerate_faces++;
    else if (area == 0) s->zero_area_faces++;
  }
  for (uint32_t v = 0; v < V; ++v) {
    uint32_t n = inc.offsets[v + 1] - inc.offsets[v];
    if (!n) continue;
    s->referenced_vertices++;
    const double *p = mesh->positions + 3 * (size_t)v;
    for (int k = 0; k < 3; ++k) {
      if (!have_box || p[k] < s->bbox_min[k]) s->bbox_min[k] = p[k];
      if (!have_box || p[k] > s->bbox_max[k]) s->bbox_max[k] = p[k];
    }
    have_box = 1;
    if (mco_uf_find(vertex_parent, v) == v) s->components++;
  }
  r = mco_weld_exact(mesh->positions, V, NULL, rep);
  if (r != MCO_OK) goto done;
  for (uint32_t v = 0; v < V; ++v) s->duplicate_positions += rep[v] != v;

  for (uint32_t v = 0; v < V; ++v) {
    size_t n = mco_vertex_edges(mesh, &inc, v, &uses, &use_capacity);
    if (n == SIZE_MAX) {
      r = MCO_ERROR_OUT_OF_MEMORY;
      goto done;
    }
    for (size_t i = 0; i < n;) {
      size_t j = i + 1;
      while (j < n && uses[j].other == uses[i].other) ++j;
      s->edges++;
      if (j - i == 1) {
        s->boundary_edges++;
        mco_uf_union(loop_parent, v, uses[i].other);
        on_boundary[v] = on_boundary[uses[i].other] = 1;
      } else if (j - i == 2) {
        if (uses[i].halfedge / 3 != uses[i + 1].halfedge / 3)
          mco_uf_union(face_parent, uses[i].halfedge / 3, uses[i + 1].halfedge / 3);
      } else {
        s->nonmanifold_edges++;
      }
      i = j;
    }
    /* fans and duplicate faces, on v's corners */
    uint32_t count = inc.offsets[v + 1] - inc.offsets[v];
    if (count > local_capacity) {
      fan_item *gi = (fan_item *)mco_realloc_array(items, 2 * (size_t)count, sizeof(fan_item));
      if (gi) items = gi;
      uint32_t *gp = (uint32_t *)mco_realloc_array(local_parent, count, sizeof(uint32_t));
      if (gp) local_parent = gp;
      uint64_t *gk = (uint64_t *)mco_realloc_array(keys, count, sizeof(uint64_t));
      if (gk) keys = gk;
      if (!gi || !gp || !gk) {
        r = MCO_ERROR_OUT_OF_MEMORY;
        goto done;
      }
      local_capacity = count;
    }
    if (count && count_fans(mesh, &inc, v, items, local_parent) > 1) s->nonmanifold_vertices++;
    size_t key_count = 0;
    for (uint32_t i = inc.offsets[v]; i < inc.offsets[v + 1]; ++i) {
      uint32_t c = inc.corners[i], f3 = c - c % 3;
      uint32_t t[3] = {idx[f3], idx[f3 + 1], idx[f3 + 2]};
      if (i > inc.offsets[v] && inc.corners[i - 1] / 3 == c / 3) continue; /* face listed twice */
      uint32_t lo = t[0] < t[1] ? t[0] : t[1];
      lo = lo < t[2] ? lo : t[2];
      if (lo != v) continue;
      uint32_t hi = t[0] > t[1] ? t[0] : t[1];
      hi = hi > t[2] ? hi : t[2];
      uint32_t mid = (uint32_t)((uint64_t)t[0] + t[1] + t[2] - lo - hi);
      keys[key_count++] = ((uint64_t)mid << 32) | hi;
    }
    if (key_count > 1) {
      if (key_count > 32) {
        qsort(keys, key_count, sizeof *keys, compare_u64);
      } else {
        for (size_t i = 1; i < key_count; ++i) {
          uint64_t x = keys[i];
          size_t j = i;
          while (j > 0 && keys[j - 1] > x) keys[j] = keys[j - 1], --j;
          keys[j] = x;
        }
      }
      for (size_t i = 1; i < key_count; ++i) s->duplicate_faces += keys[i] == keys[i - 1];
    }
  }
  for (uint32_t v = 0; v < V; ++v)
    if (on_boundary[v] && mco_uf_find(loop_parent, v) == v) s->boundary_loops++;
  for (uint32_t f = 0; f < F; ++f) s->edge_components += mco_uf_find(face_parent, f) == f;
  s->euler_characteristic = (int64_t)s->referenced_vertices - (int64_t)s->edges + (int64_t)F;
done:
  free(vertex_parent);
  free(loop_parent);
  free(face_parent);
  free(on_boundary);
  free(rep);
  free(uses);
  free(items);
  free(local_parent);
  free(keys);
  mco_incidence_free(&inc);
  return r;
}
