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

/* What the statistics work with: the incidence, union-find over vertices
   (positions, then vertex components) and over boundary loops, the
   degenerate faces. */
typedef struct stats_work {
  mco_incidence inc;
  uint32_t *vertex_parent, *loop_parent;
  mco_vec_u32 degenerate;
} stats_work;

static void stats_work_free(stats_work *w) {
  mco_incidence_free(&w->inc);
  free(w->vertex_parent);
  free(w->loop_parent);
  free(w->degenerate.data);
}

/* Area, degenerate faces (listed) and faces of zero area. */
static mco_result count_faces(const mco_mesh *mesh, mco_mesh_stats *s, mco_vec_u32 *degenerate) {
  const uint32_t *idx = mesh->indices;
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    uint32_t a = idx[3 * (size_t)f], b = idx[3 * (size_t)f + 1], c = idx[3 * (size_t)f + 2];
    double area =
        mco_triangle_area(mesh->positions + 3 * (size_t)a, mesh->positions + 3 * (size_t)b,
                          mesh->positions + 3 * (size_t)c);
    s->area += area;
    if (a == b || b == c || a == c) {
      s->degenerate_faces++;
      if (!mco_vec_u32_grow(degenerate, 1)) return MCO_ERROR_OUT_OF_MEMORY;
      degenerate->data[degenerate->size++] = f;
    } else if (area == 0) {
      s->zero_area_faces++;
    }
  }
  return MCO_OK;
}

/* The vertices some face uses, and their bounding box. */
static void count_referenced(const mco_mesh *mesh, const mco_incidence *inc, mco_mesh_stats *s) {
  int have_box = 0;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
    if (inc->offsets[v + 1] == inc->offsets[v]) continue;
    s->referenced_vertices++;
    const double *p = mesh->positions + 3 * (size_t)v;
    for (int k = 0; k < 3; ++k) {
      if (!have_box || p[k] < s->bbox_min[k]) s->bbox_min[k] = p[k];
      if (!have_box || p[k] > s->bbox_max[k]) s->bbox_max[k] = p[k];
    }
    have_box = 1;
  }
}

/* The edge walk: pairs half-edges, joins boundary loops (w->loop_parent)
   and faces, and counts each vertex's fans as soon as its edges are
   paired; edges, boundary and non-manifold edges and vertices, duplicate
   faces and edge-connected components. */
static mco_result walk_edges(const mco_mesh *mesh, stats_work *w, mco_mesh_stats *s) {
  const uint32_t F = mesh->face_count;
  uint32_t *face_parent = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  /* the pairing itself, and the walk's marks, only where faces repeat an
     index (the fans are then walked through the pairing) */
  uint8_t *visited = NULL;
  uint32_t *opposite = NULL;
  mco_result r = face_parent ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK && s->degenerate_faces > 0 &&
      (!(visited = (uint8_t *)mco_calloc_array(3 * (size_t)F + 1, 1)) ||
       !(opposite = (uint32_t *)mco_alloc_array(3 * (size_t)F + 1, sizeof(uint32_t)))))
    r = MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t f = 0; r == MCO_OK && f < F; ++f) face_parent[f] = f;
  mco_fan_walker walker;
  memset(&walker, 0, sizeof walker);
  walker.visited = visited;
  walker.degenerate = s->degenerate_faces > 0;
  mco_pair_extras extras;
  memset(&extras, 0, sizeof extras);
  extras.loop_parent = w->loop_parent;
  extras.face_parent = face_parent;
  extras.walker = &walker;
  mco_edge_counts counts;
  if (r == MCO_OK) r = mco_pair_halfedges_ex(mesh, &w->inc, opposite, &extras, &counts);
  if (r == MCO_OK) {
    s->edges = counts.edges;
    s->boundary_edges = counts.boundary_edges;
    s->nonmanifold_edges = counts.nonmanifold_edges;
    s->duplicate_faces = (uint32_t)counts.duplicate_faces;
    s->nonmanifold_vertices = extras.multi_fan_vertices;
    for (uint32_t f = 0; f < F; ++f) s->edge_components += face_parent[f] == f;
  }
  free(face_parent);
  free(visited);
  free(opposite);
  return r;
}

/* Components through shared vertices: where every vertex has one fan, the
   faces around each vertex are joined through edges, and these are the
   edge-connected ones. */
static void count_components(const mco_mesh *mesh, stats_work *w, mco_mesh_stats *s) {
  if (s->nonmanifold_vertices == 0) {
    s->components = s->edge_components;
    return;
  }
  const uint32_t *idx = mesh->indices;
  uint32_t *parent = w->vertex_parent;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) parent[v] = v;
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    mco_uf_union(parent, idx[3 * (size_t)f], idx[3 * (size_t)f + 1]);
    mco_uf_union(parent, idx[3 * (size_t)f], idx[3 * (size_t)f + 2]);
  }
  for (uint32_t v = 0; v < mesh->vertex_count; ++v)
    s->components += w->inc.offsets[v + 1] > w->inc.offsets[v] && mco_uf_find(parent, v) == v;
}

/* Boundary loops: the union-find sets of two or more vertices. */
static mco_result count_loops(const mco_mesh *mesh, stats_work *w, mco_mesh_stats *s) {
  uint8_t *flag = (uint8_t *)mco_calloc_array((size_t)mesh->vertex_count + 1, 1);
  if (!flag) return MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v)
    if (w->loop_parent[v] != v) flag[mco_uf_find(w->loop_parent, v)] = 1;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) s->boundary_loops += flag[v];
  free(flag);
  return MCO_OK;
}

/* Repeats among degenerate faces (the edge walk sees only the others). */
static mco_result count_degenerate_repeats(const mco_mesh *mesh, const mco_vec_u32 *degenerate,
                                           mco_mesh_stats *s) {
  if (degenerate->size < 2) return MCO_OK;
  sorted_face *list = (sorted_face *)mco_alloc_array(degenerate->size, sizeof(sorted_face));
  if (!list) return MCO_ERROR_OUT_OF_MEMORY;
  for (size_t i = 0; i < degenerate->size; ++i) {
    uint32_t *t = list[i].v;
    memcpy(t, mesh->indices + 3 * (size_t)degenerate->data[i], 3 * sizeof(uint32_t));
    uint32_t x;
    if (t[0] > t[1]) x = t[0], t[0] = t[1], t[1] = x;
    if (t[1] > t[2]) x = t[1], t[1] = t[2], t[2] = x;
    if (t[0] > t[1]) x = t[0], t[0] = t[1], t[1] = x;
  }
  qsort(list, degenerate->size, sizeof *list, compare_sorted_face);
  for (size_t i = 1; i < degenerate->size; ++i)
    s->duplicate_faces += compare_sorted_face(&list[i], &list[i - 1]) == 0;
  free(list);
  return MCO_OK;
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
  stats_work w;
  memset(&w, 0, sizeof w);
  /* ends beside the corners where the fans are found from them (no face
     repeats an index) */
  int with_ends = 1;
  for (size_t i = 0; with_ends && i < (size_t)F * 3; i += 3)
    with_ends = idx[i] != idx[i + 1] && idx[i + 1] != idx[i + 2] && idx[i] != idx[i + 2];
  mco_result r = mco_incidence_build(mesh, &w.inc, mco_thread_count(0), with_ends);
  w.vertex_parent = (uint32_t *)mco_alloc_array((size_t)V + 1, sizeof(uint32_t));
  w.loop_parent = (uint32_t *)mco_alloc_array((size_t)V + 1, sizeof(uint32_t));
  if (r == MCO_OK && (!w.vertex_parent || !w.loop_parent)) r = MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t v = 0; r == MCO_OK && v < V; ++v) w.vertex_parent[v] = w.loop_parent[v] = v;
  if (r == MCO_OK) r = count_faces(mesh, s, &w.degenerate);
  if (r == MCO_OK) count_referenced(mesh, &w.inc, s);
  /* equal positions: the weld's representatives */
  if (r == MCO_OK) r = mco_weld_exact(mesh->positions, V, NULL, w.vertex_parent, 0);
  for (uint32_t v = 0; r == MCO_OK && v < V; ++v) s->duplicate_positions += w.vertex_parent[v] != v;
  if (r == MCO_OK) r = walk_edges(mesh, &w, s);
  if (r == MCO_OK) count_components(mesh, &w, s);
  if (r == MCO_OK) r = count_loops(mesh, &w, s);
  if (r == MCO_OK) r = count_degenerate_repeats(mesh, &w.degenerate, s);
  s->euler_characteristic = (int64_t)s->referenced_vertices - (int64_t)s->edges + (int64_t)F;
  stats_work_free(&w);
  return r;
}
