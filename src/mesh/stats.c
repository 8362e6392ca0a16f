/*
 * Statistics of a mesh as it is, with the definitions of the project's mesh
 * manifest (data/meshes/MANIFEST.md): edges, boundary edges and loops,
 * non-manifold edges and vertices, vertex-connected and edge-connected
 * components, duplicate positions, degenerate, duplicate and zero-area
 * faces, Euler characteristic, bounding box and area. Edges are walked at
 * their lower vertex through the vertex -> corner incidence, so no global
 * edge table is built.
 */
#include "mesh/mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
  mco_result r = mco_incidence_build(mesh, &inc, mco_thread_count(0), with_ends);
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
  r = mco_weld_exact(mesh->positions, V, NULL, vertex_parent, 0);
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
