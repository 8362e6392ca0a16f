/*
 * Topology of a triangle mesh, after ../shared/METHOD.md section 0: the
 * edges walked vertex by vertex (each undirected edge is met once, at its
 * lower vertex, with every face corner that uses it), the pairing of the two
 * half-edges of every edge that exactly two faces use, the face adjacency
 * of a cleaned mesh (only across edges whose two faces run them in opposite
 * directions), its edge-connected components, vertex fans in cyclic order,
 * boundary loops, Euler characteristic and genus per component.
 */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

/* ---- edges met at their lower vertex ---- */


static int compare_use(const void *a, const void *b) {
  const mco_edge_use *x = (const mco_edge_use *)a, *y = (const mco_edge_use *)b;
  if (x->other != y->other) return x->other < y->other ? -1 : 1;
  return x->halfedge < y->halfedge ? -1 : x->halfedge > y->halfedge;
}

size_t mco_vertex_edges(const mco_mesh *mesh, const mco_incidence *inc, uint32_t v,
                        mco_edge_use **scratch, size_t *capacity) {
  uint32_t begin = inc->offsets[v], end = inc->offsets[v + 1];
  size_t need = 2 * (size_t)(end - begin);
  if (need > *capacity) {
    mco_edge_use *grown = (mco_edge_use *)mco_realloc_array(*scratch, need, sizeof(mco_edge_use));
    if (!grown) return SIZE_MAX;
    *scratch = grown;
    *capacity = need;
  }
  mco_edge_use *u = *scratch;
  size_t n = 0;
  const uint32_t *idx = mesh->indices;
  for (uint32_t i = begin; i < end; ++i) {
    uint32_t c = inc->corners[i], f3 = c - c % 3, k = c % 3;
    uint32_t next = idx[f3 + (k + 1) % 3], prev = idx[f3 + (k + 2) % 3];
    if (next > v) u[n].other = next, u[n].halfedge = c, ++n;
    if (prev > v) u[n].other = prev, u[n].halfedge = f3 + (k + 2) % 3, ++n;
  }
  if (n > 24) {
    qsort(u, n, sizeof *u, compare_use);
  } else {
    for (size_t i = 1; i < n; ++i) {
      mco_edge_use x = u[i];
      size_t j = i;
      while (j > 0 && compare_use(&u[j - 1], &x) > 0) u[j] = u[j - 1], --j;
      u[j] = x;
    }
  }
  return n;
}

mco_result mco_opposite_build_counted(const mco_mesh *mesh, const mco_incidence *inc,
                                      uint32_t *opposite, uint64_t *nonmanifold_edges) {
  size_t halfedges = (size_t)mesh->face_count * 3;
  memset(opposite, 0xff, halfedges * sizeof(uint32_t));
  mco_edge_use *scratch = NULL;
  size_t capacity = 0;
  uint64_t nonmanifold = 0;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
    size_t n = mco_vertex_edges(mesh, inc, v, &scratch, &capacity);
    if (n == SIZE_MAX) {
      free(scratch);
      return MCO_ERROR_OUT_OF_MEMORY;
    }
    for (size_t i = 0; i < n;) {
      size_t j = i + 1;
      while (j < n && scratch[j].other == scratch[i].other) ++j;
      if (j - i == 2 && scratch[i].halfedge / 3 != scratch[i + 1].halfedge / 3) {
        opposite[scratch[i].halfedge] = scratch[i + 1].halfedge;
        opposite[scratch[i + 1].halfedge] = scratch[i].halfedge;
      } else if (j - i >= 3) {
        ++nonmanifold;
      }
      i = j;
    }
  }
  free(scratch);
  if (nonmanifold_edges) *nonmanifold_edges = nonmanifold;
  return MCO_OK;
}

mco_result mco_opposite_build(const mco_mesh *mesh, const mco_incidence *inc, uint32_t *opposite) {
  return mco_opposite_build_counted(mesh, inc, opposite, NULL);
}

void mco_opposite_keep_oriented(const mco_mesh *mesh, uint32_t *opposite) {
  const uint32_t *idx = mesh->indices;
  size_t halfedges = (size_t)mesh->face_count * 3;
  for (size_t h = 0; h < halfedges; ++h) {
    uint32_t o = opposite[h];
    if (o == MCO_NONE) continue;
    uint32_t from = idx[h], o_from = idx[o];
    if (from == o_from) opposite[h] = MCO_NONE; /* same direction: not adjacent */
  }
}

/* ---- components ---- */

mco_result mco_face_components(const mco_mesh *mesh, const uint32_t *opposite, uint32_t *component,
                               uint32_t *count) {
  uint32_t faces = mesh->face_count;
  uint32_t *queue = (uint32_t *)mco_alloc_array(faces, sizeof(uint32_t));
  if (!queue) return MCO_ERROR_OUT_OF_MEMORY;
  memset(component, 0xff, (size_t)faces * sizeof(uint32_t));
  uint32_t next_id = 0;
  for (uint32_t seed = 0; seed < faces; ++seed) {
    if (component[seed] != MCO_NONE) continue;
    uint32_t head = 0, tail = 0;
    queue[tail++] = seed;
    component[seed] = next_id;
    while (head < tail) {
      uint32_t f = queue[head++];
      for (uint32_t k = 0; k < 3; ++k) {
        uint32_t o = opposite[3 * (size_t)f + k];
        if (o == MCO_NONE) continue;
        uint32_t g = o / 3;
        if (component[g] == MCO_NONE) {
          component[g] = next_id;
          queue[tail++] = g;
        }
      }
    }
    ++next_id;
  }
  free(queue);
  *count = next_id;
  return MCO_OK;
}

/* ---- full topology of a cleaned mesh ---- */

void mco_topology_free(mco_topology *t) {
  if (!t) return;
  free(t->opposite);
  free(t->face_component);
  free(t->fan_offsets);
  free(t->fan_faces);
  free(t->vertex_flags);
  memset(t, 0, sizeof *t);
}


mco_result mco_topology_build(const mco_mesh *mesh, mco_topology *t) {
  memset(t, 0, sizeof *t);
  t->vertex_count = mesh->vertex_count;
  t->face_count = mesh->face_count;
  size_t halfedges = (size_t)mesh->face_count * 3;
  mco_incidence inc;
  memset(&inc, 0, sizeof inc);
  mco_result r = mco_incidence_build(mesh, &inc);
  if (r != MCO_OK) return r;
  t->opposite = (uint32_t *)mco_alloc_array(halfedges, sizeof(uint32_t));
  t->face_component = (uint32_t *)mco_alloc_array(mesh->face_count, sizeof(uint32_t));
  t->vertex_flags = (uint8_t *)calloc((size_t)mesh->vertex_count + 1, 1);
  if (!t->opposite || !t->face_component || !t->vertex_flags) r = MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) r = mco_opposite_build(mesh, &inc, t->opposite);
  if (r == MCO_OK) {
    mco_opposite_keep_oriented(mesh, t->opposite);
    r = mco_face_components(mesh, t->opposite, t->face_component, &t->component_count);
  }
  if (r != MCO_OK) {
    mco_incidence_free(&inc);
    mco_topology_free(t);
    return r;
  }
  /* ordered fans: reuse the incidence arrays (same sizes), rewriting each
     vertex's corner range in cyclic order */
  uint8_t *done = (uint8_t *)calloc(halfedges + 1, 1);
  uint32_t *order = (uint32_t *)mco_alloc_array(halfedges, sizeof(uint32_t));
  if (!done || !order) {
    free(done);
    free(order);
    mco_incidence_free(&inc);
    mco_topology_free(t);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  const uint32_t *opp = t->opposite;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
    uint32_t begin = inc.offsets[v], end = inc.offsets[v + 1], out = begin;
    int fans = 0, boundary = 0;
    /* first the open fans (from their first face), then the closed ones */
    for (int pass = 0; pass < 2; ++pass) {
      for (uint32_t i = begin; i < end; ++i) {
        uint32_t c = inc.corners[i];
        if (done[c]) continue;
        int opens = opp[c] == MCO_NONE; /* edge leaving v is a boundary */
        if (pass == 0 && !opens) continue;
        if (opens) boundary = 1;
        ++fans;
        uint32_t cur = c;
        for (;;) {
          done[cur] = 1;
          order[out++] = cur / 3;
          uint32_t back = cur - cur % 3 + (cur % 3 + 2) % 3; /* edge arriving at v */
          uint32_t o = opp[back];
          if (o == MCO_NONE) break;
          uint32_t nc = o; /* o runs v -> prev, so its start corner is at v */
          if (done[nc]) break;
          cur = nc;
        }
      }
    }
    t->vertex_flags[v] = (uint8_t)((boundary ? MCO_VERTEX_BOUNDARY : 0) | (fans > 1 ? MCO_VERTEX_MULTI_FAN : 0));
    memcpy(inc.corners + begin, order + begin, (size_t)(out - begin) * sizeof(uint32_t));
  }
  free(done);
  free(order);
  t->fan_offsets = inc.offsets;
  t->fan_faces = inc.corners;
  return MCO_OK;
}

mco_result mco_mesh_components(const mco_mesh *mesh, mco_component **components, uint32_t *count) {
  if (!mesh || !components || !count) return MCO_ERROR_INVALID_ARGUMENT;
  *components = NULL;
  *count = 0;
  mco_topology t;
  mco_result r = mco_topology_build(mesh, &t);
  if (r != MCO_OK) return r;
  mco_component *list = (mco_component *)calloc((size_t)t.component_count + 1, sizeof(mco_component));
  uint32_t *loop_parent = (uint32_t *)mco_alloc_array(mesh->vertex_count, sizeof(uint32_t));
  uint8_t *on_boundary = (uint8_t *)calloc((size_t)mesh->vertex_count + 1, 1);
  mco_incidence inc;
  memset(&inc, 0, sizeof inc);
  if (!list || !loop_parent || !on_boundary || mco_incidence_build(mesh, &inc) != MCO_OK) {
    free(list);
    free(loop_parent);
    free(on_boundary);
    mco_topology_free(&t);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  const uint32_t *idx = mesh->indices;
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    mco_component *c = &list[t.face_component[f]];
    c->faces++;
    c->area += mco_triangle_area(mesh->positions + 3 * (size_t)idx[3 * (size_t)f],
                                 mesh->positions + 3 * (size_t)idx[3 * (size_t)f + 1],
                                 mesh->positions + 3 * (size_t)idx[3 * (size_t)f + 2]);
  }
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
    loop_parent[v] = v;
    if (t.fan_offsets[v + 1] > t.fan_offsets[v]) list[t.face_component[t.fan_faces[t.fan_offsets[v]]]].vertices++;
  }
  mco_edge_use *scratch = NULL;
  size_t capacity = 0;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
    size_t n = mco_vertex_edges(mesh, &inc, v, &scratch, &capacity);
    if (n == SIZE_MAX) {
      r = MCO_ERROR_OUT_OF_MEMORY;
      break;
    }
    for (size_t i = 0; i < n;) {
      size_t j = i + 1;
      while (j < n && scratch[j].other == scratch[i].other) ++j;
      mco_component *c = &list[t.face_component[scratch[i].halfedge / 3]];
      c->edges++;
      if (j - i == 1) {
        c->boundary_edges++;
        mco_uf_union(loop_parent, v, scratch[i].other);
        on_boundary[v] = on_boundary[scratch[i].other] = 1;
      }
      i = j;
    }
  }
  free(scratch);
  for (uint32_t v = 0; r == MCO_OK && v < mesh->vertex_count; ++v) {
    if (on_boundary[v] && mco_uf_find(loop_parent, v) == v)
      list[t.face_component[t.fan_faces[t.fan_offsets[v]]]].boundary_loops++;
  }
  for (uint32_t i = 0; i < t.component_count; ++i) {
    mco_component *c = &list[i];
    c->euler_characteristic = (int64_t)c->vertices - (int64_t)c->edges + (int64_t)c->faces;
    c->genus = (int32_t)((2 - (int64_t)c->boundary_loops - c->euler_characteristic) / 2);
  }
  uint32_t n = t.component_count;
  free(loop_parent);
  free(on_boundary);
  mco_incidence_free(&inc);
  mco_topology_free(&t);
  if (r != MCO_OK) {
    free(list);
    return r;
  }
  *components = list;
  *count = n;
  return MCO_OK;
}
