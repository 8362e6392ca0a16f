/*
 * Clean-up into a mesh the algorithms can trust (../shared/METHOD.md section
 * 0): weld bit-identical positions (or, as an option, positions within a
 * tolerance), drop faces with a repeated index and duplicate faces, keep
 * zero-area faces, drop unreferenced vertices, orient every edge-connected
 * component consistently by breadth-first search (keeping the orientation
 * most of its faces already had), cut the edges where no consistent
 * orientation exists, and split every vertex whose faces form several fans
 * into one vertex per fan. Non-manifold edges are cut by that split: their
 * faces no longer share both end vertices. The split is repeated until the
 * mesh is manifold; in a pathological case the faces of a remaining
 * non-manifold edge are detached.
 */
#include "internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct work_mesh {
  mco_mesh mesh;
  mco_incidence inc;
  uint32_t *opposite;
} work_mesh;

static void work_free(work_mesh *w) {
  mco_mesh_free(&w->mesh);
  mco_incidence_free(&w->inc);
  free(w->opposite);
  memset(w, 0, sizeof *w);
}

static inline uint64_t face_hash(uint32_t a, uint32_t b, uint32_t c) {
  uint64_t h = (uint64_t)a * 0x9e3779b97f4a7c15ull;
  h ^= (uint64_t)b * 0xc2b2ae3d27d4eb4full + (h << 6) + (h >> 2);
  h ^= (uint64_t)c * 0x165667b19e3779f9ull + (h << 6) + (h >> 2);
  return h ^ (h >> 29);
}

static void sort3(uint32_t *t) {
  uint32_t x;
  if (t[0] > t[1]) x = t[0], t[0] = t[1], t[1] = x;
  if (t[1] > t[2]) x = t[1], t[1] = t[2], t[2] = x;
  if (t[0] > t[1]) x = t[0], t[0] = t[1], t[1] = x;
}

/* Welds, drops bad faces, compacts vertices: the first working mesh. */
static mco_result weld_and_filter(const mco_mesh *in, double tolerance, work_mesh *w,
                                  mco_clean_report *rep) {
  const uint32_t V = in->vertex_count, F = in->face_count;
  const uint32_t *idx = in->indices;
  uint8_t *used = (uint8_t *)calloc((size_t)V + 1, 1);
  uint32_t *map = (uint32_t *)mco_alloc_array(V, sizeof(uint32_t));
  if (!used || !map) {
    free(used);
    free(map);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (size_t i = 0; i < (size_t)F * 3; ++i) used[idx[i]] = 1;
  double distance = 0;
  if (tolerance > 0) {
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t v = 0; v < V; ++v) {
      if (!used[v]) continue;
      for (int k = 0; k < 3; ++k) {
        double x = in->positions[3 * (size_t)v + (size_t)k];
        lo[k] = x < lo[k] ? x : lo[k];
        hi[k] = x > hi[k] ? x : hi[k];
      }
    }
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    distance = tolerance * sqrt(d2);
  }
  mco_result r = mco_weld_tolerance(in->positions, V, used, distance, map);
  if (r != MCO_OK) {
    free(used);
    free(map);
    return r;
  }
  /* new ids for representatives, in input order */
  uint32_t kept = 0;
  for (uint32_t v = 0; v < V; ++v) {
    if (!used[v]) {
      rep->unreferenced_vertices++;
      continue;
    }
    if (map[v] == v) map[v] = kept++;
    else {
      rep->welded_vertices++;
      map[v] = map[map[v]]; /* representatives come first, so already renumbered */
    }
  }
  free(used);
  uint32_t *faces = (uint32_t *)mco_alloc_array((size_t)F * 3, sizeof(uint32_t));
  size_t table_size = 16;
  while (table_size < (size_t)F * 2) table_size <<= 1;
  uint32_t *table = (uint32_t *)mco_alloc_array(table_size, sizeof(uint32_t));
  if (!faces || !table) {
    free(faces);
    free(table);
    free(map);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  memset(table, 0xff, table_size * sizeof(uint32_t));
  uint32_t out_faces = 0;
  for (uint32_t f = 0; f < F; ++f) {
    uint32_t t[3] = {map[idx[3 * (size_t)f]], map[idx[3 * (size_t)f + 1]], map[idx[3 * (size_t)f + 2]]};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      rep->degenerate_faces++;
      continue;
    }
    uint32_t s[3] = {t[0], t[1], t[2]};
    sort3(s);
    size_t slot = (size_t)face_hash(s[0], s[1], s[2]) & (table_size - 1);
    int duplicate = 0;
    for (;;) {
      uint32_t g = table[slot];
      if (g == MCO_NONE) break;
      uint32_t u[3] = {faces[3 * (size_t)g], faces[3 * (size_t)g + 1], faces[3 * (size_t)g + 2]};
      sort3(u);
      if (u[0] == s[0] && u[1] == s[1] && u[2] == s[2]) {
        duplicate = 1;
        break;
      }
      slot = (slot + 1) & (table_size - 1);
    }
    if (duplicate) {
      rep->duplicate_faces++;
      continue;
    }
    table[slot] = out_faces;
    memcpy(faces + 3 * (size_t)out_faces, t, sizeof t);
    ++out_faces;
  }
  free(table);
  double *positions = (double *)mco_alloc_array((size_t)kept * 3, sizeof(double));
  if (!positions) {
    free(faces);
    free(map);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  /* a representative is the first vertex of its group, so each new id is
     written first by its representative's own position */
  uint32_t written = 0;
  for (uint32_t v = 0; v < V && written < kept; ++v) {
    if (map[v] == written) {
      memcpy(positions + 3 * (size_t)written, in->positions + 3 * (size_t)v, 3 * sizeof(double));
      ++written;
    }
  }
  free(map);
  uint32_t *shrunk = (uint32_t *)mco_realloc_array(faces, (size_t)out_faces * 3, sizeof(uint32_t));
  w->mesh.indices = shrunk ? shrunk : faces;
  w->mesh.positions = positions;
  w->mesh.vertex_count = kept;
  w->mesh.face_count = out_faces;
  return MCO_OK;
}

/* Orients each component by BFS; returns the number of faces flipped. */
static mco_result orient(work_mesh *w, uint32_t *flipped) {
  uint32_t F = w->mesh.face_count;
  uint32_t *idx = w->mesh.indices;
  uint8_t *flip = (uint8_t *)calloc((size_t)F + 1, 1);
  uint8_t *seen = (uint8_t *)calloc((size_t)F + 1, 1);
  uint32_t *queue = (uint32_t *)mco_alloc_array(F, sizeof(uint32_t));
  if (!flip || !seen || !queue) {
    free(flip);
    free(seen);
    free(queue);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  uint32_t tail = 0;
  for (uint32_t seed = 0; seed < F; ++seed) {
    if (seen[seed]) continue;
    uint32_t start = tail, head = tail, flips = 0;
    queue[tail++] = seed;
    seen[seed] = 1;
    while (head < tail) {
      uint32_t f = queue[head++];
      for (uint32_t k = 0; k < 3; ++k) {
        uint32_t h = 3 * f + k, o = w->opposite[h];
        if (o == MCO_NONE) continue;
        uint32_t g = o / 3;
        if (seen[g]) continue;
        uint8_t same = idx[h] == idx[o];
        flip[g] = same ^ flip[f];
        flips += flip[g];
        seen[g] = 1;
        queue[tail++] = g;
      }
    }
    /* keep the orientation most faces of the component already have */
    if (2 * (uint64_t)flips > (uint64_t)(tail - start)) {
      for (uint32_t i = start; i < tail; ++i) flip[queue[i]] ^= 1;
      flips = (tail - start) - flips;
    }
    *flipped += flips;
  }
  for (uint32_t f = 0; f < F; ++f) {
    if (!flip[f]) continue;
    uint32_t x = idx[3 * (size_t)f + 1];
    idx[3 * (size_t)f + 1] = idx[3 * (size_t)f + 2];
    idx[3 * (size_t)f + 2] = x;
  }
  free(flip);
  free(seen);
  free(queue);
  return MCO_OK;
}

/* Splits vertices into one copy per fan. Sets *split_vertices and
   *copies; replaces w->mesh when anything was split. */
static mco_result split_fans(work_mesh *w, uint32_t *split_vertices, uint32_t *copies) {
  const uint32_t V = w->mesh.vertex_count, F = w->mesh.face_count;
  size_t corners = (size_t)F * 3;
  uint32_t *label = (uint32_t *)mco_alloc_array(corners, sizeof(uint32_t));
  if (!label) return MCO_ERROR_OUT_OF_MEMORY;
  memset(label, 0xff, corners * sizeof(uint32_t));
  const uint32_t *opp = w->opposite;
  uint64_t next_id = V;
  uint32_t split = 0;
  for (uint32_t v = 0; v < V; ++v) {
    int fans = 0;
    for (uint32_t i = w->inc.offsets[v]; i < w->inc.offsets[v + 1]; ++i) {
      uint32_t c = w->inc.corners[i];
      if (label[c] != MCO_NONE) continue;
      uint64_t id = fans == 0 ? v : next_id++;
      if (id > MCO_MAX_ELEMENTS) {
        free(label);
        return MCO_ERROR_TOO_LARGE;
      }
      ++fans;
      /* forward: across the edge arriving at v */
      for (uint32_t cur = c; label[cur] == MCO_NONE;) {
        label[cur] = (uint32_t)id;
        uint32_t o = opp[cur - cur % 3 + (cur % 3 + 2) % 3];
        if (o == MCO_NONE) break;
        cur = o;
      }
      /* backward: across the edge leaving v */
      for (uint32_t cur = c;;) {
        uint32_t o = opp[cur];
        if (o == MCO_NONE) break;
        uint32_t nc = o - o % 3 + (o % 3 + 1) % 3;
        if (label[nc] != MCO_NONE) break;
        label[nc] = (uint32_t)id;
        cur = nc;
      }
    }
    if (fans > 1) ++split;
  }
  *split_vertices = split;
  *copies = (uint32_t)(next_id - V);
  if (next_id == V) {
    free(label);
    return MCO_OK;
  }
  double *positions = (double *)mco_alloc_array((size_t)next_id * 3, sizeof(double));
  if (!positions) {
    free(label);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  memcpy(positions, w->mesh.positions, (size_t)V * 3 * sizeof(double));
  for (size_t c = 0; c < corners; ++c) {
    uint32_t id = label[c];
    if (id >= V) memcpy(positions + 3 * (size_t)id, w->mesh.positions + 3 * (size_t)w->mesh.indices[c], 3 * sizeof(double));
  }
  free(w->mesh.positions);
  free(w->mesh.indices);
  w->mesh.positions = positions;
  w->mesh.indices = label;
  w->mesh.vertex_count = (uint32_t)next_id;
  return MCO_OK;
}

/* Gives every face on an edge of 3+ faces its own three vertices. */
static mco_result detach_nonmanifold(work_mesh *w, uint32_t *copies) {
  const uint32_t F = w->mesh.face_count;
  uint8_t *mark = (uint8_t *)calloc((size_t)F + 1, 1);
  if (!mark) return MCO_ERROR_OUT_OF_MEMORY;
  mco_edge_use *uses = NULL;
  size_t capacity = 0;
  uint32_t marked = 0;
  for (uint32_t v = 0; v < w->mesh.vertex_count; ++v) {
    size_t n = mco_vertex_edges(&w->mesh, &w->inc, v, &uses, &capacity);
    if (n == SIZE_MAX) {
      free(mark);
      free(uses);
      return MCO_ERROR_OUT_OF_MEMORY;
    }
    for (size_t i = 0; i < n;) {
      size_t j = i + 1;
      while (j < n && uses[j].other == uses[i].other) ++j;
      if (j - i >= 3)
        for (size_t k = i; k < j; ++k) {
          marked += !mark[uses[k].halfedge / 3];
          mark[uses[k].halfedge / 3] = 1;
        }
      i = j;
    }
  }
  free(uses);
  uint64_t total = (uint64_t)w->mesh.vertex_count + 3 * (uint64_t)marked;
  if (total > MCO_MAX_ELEMENTS) {
    free(mark);
    return MCO_ERROR_TOO_LARGE;
  }
  double *positions = (double *)mco_realloc_array(w->mesh.positions, (size_t)total * 3, sizeof(double));
  if (!positions) {
    free(mark);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  w->mesh.positions = positions;
  uint32_t next = w->mesh.vertex_count;
  for (uint32_t f = 0; f < F; ++f) {
    if (!mark[f]) continue;
    for (int k = 0; k < 3; ++k) {
      uint32_t *c = &w->mesh.indices[3 * (size_t)f + (size_t)k];
      memcpy(positions + 3 * (size_t)next, positions + 3 * (size_t)*c, 3 * sizeof(double));
      *c = next++;
    }
  }
  *copies += 3 * marked;
  w->mesh.vertex_count = next;
  free(mark);
  return MCO_OK;
}

static mco_result rebuild(work_mesh *w, uint64_t *nonmanifold) {
  mco_incidence_free(&w->inc);
  free(w->opposite);
  w->opposite = (uint32_t *)mco_alloc_array((size_t)w->mesh.face_count * 3, sizeof(uint32_t));
  if (!w->opposite) return MCO_ERROR_OUT_OF_MEMORY;
  mco_result r = mco_incidence_build(&w->mesh, &w->inc);
  if (r != MCO_OK) return r;
  return mco_opposite_build_counted(&w->mesh, &w->inc, w->opposite, nonmanifold);
}

mco_result mco_clean(const mco_mesh *input, const mco_clean_options *options, mco_mesh *output,
                     mco_clean_report *report) {
  mco_clean_report local;
  mco_clean_report *rep = report ? report : &local;
  memset(rep, 0, sizeof *rep);
  if (!input || !output) return MCO_ERROR_INVALID_ARGUMENT;
  memset(output, 0, sizeof *output);
  double tolerance = options ? options->weld_tolerance : 0;
  if (!(tolerance >= 0 && tolerance <= 0.1)) return MCO_ERROR_INVALID_ARGUMENT;
  for (size_t i = 0; i < (size_t)input->face_count * 3; ++i)
    if (input->indices[i] >= input->vertex_count) return MCO_ERROR_INVALID_ARGUMENT;
  work_mesh w;
  memset(&w, 0, sizeof w);
  mco_result r = weld_and_filter(input, tolerance, &w, rep);
  if (r == MCO_OK && w.mesh.face_count == 0) r = MCO_ERROR_EMPTY;
  for (int round = 0; r == MCO_OK; ++round) {
    uint64_t nonmanifold = 0;
    if ((r = rebuild(&w, &nonmanifold)) != MCO_OK) break;
    if (round == 0) rep->nonmanifold_edges = nonmanifold;
    if (nonmanifold && round >= 3) {
      if ((r = detach_nonmanifold(&w, &rep->vertex_copies)) != MCO_OK) break;
      continue;
    }
    uint32_t flipped = 0;
    if ((r = orient(&w, &flipped)) != MCO_OK) break;
    rep->flipped_faces += flipped;
    if (flipped) {
      /* flips move corners within faces: rebuild incidence and pairing */
      if ((r = rebuild(&w, NULL)) != MCO_OK) break;
    }
    size_t halfedges = (size_t)w.mesh.face_count * 3;
    uint64_t paired = 0;
    for (size_t h = 0; h < halfedges; ++h) paired += w.opposite[h] != MCO_NONE;
    mco_opposite_keep_oriented(&w.mesh, w.opposite);
    for (size_t h = 0; h < halfedges; ++h) paired -= w.opposite[h] != MCO_NONE;
    rep->orientation_cuts = paired / 2; /* of the latest round: cuts persist */
    uint32_t split = 0, copies = 0;
    if ((r = split_fans(&w, &split, &copies)) != MCO_OK) break;
    rep->nonmanifold_vertices += split;
    rep->vertex_copies += copies;
    if (!split && !nonmanifold) break;
    if (round > 12) {
      r = MCO_ERROR_INVALID_ARGUMENT; /* cannot happen: every round removes non-manifoldness */
      break;
    }
  }
  if (r != MCO_OK) {
    work_free(&w);
    return r;
  }
  for (uint32_t f = 0; f < w.mesh.face_count; ++f) {
    const uint32_t *t = w.mesh.indices + 3 * (size_t)f;
    if (mco_triangle_area(w.mesh.positions + 3 * (size_t)t[0], w.mesh.positions + 3 * (size_t)t[1],
                          w.mesh.positions + 3 * (size_t)t[2]) == 0)
      rep->zero_area_faces++;
  }
  *output = w.mesh;
  w.mesh.positions = NULL;
  w.mesh.indices = NULL;
  work_free(&w);
  return MCO_OK;
}
