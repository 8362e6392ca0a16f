/*
 * Refinement before clustering (docs/method.md section 1): split faces
 * until none has more area than the limit of its component (A_c / (s n_c))
 * nor, while the component has not made too many faces, an edge longer than
 * a fraction of its cluster diameter; conformingly: each round marks the
 * longest edge of every face over its limits, splits every marked edge at
 * its midpoint in all the faces that use it (a midpoint is shared, keyed by
 * the edge's two vertices, so no T-junction can appear), and replaces each
 * face by 2, 3 or 4 faces of the same orientation. Splitting keeps the
 * surface exactly. Rounds repeat until no face is over its limits. Also
 * the working mesh's refinement for its budget, and that of its pieces
 * with fewer faces than clusters (every face split once).
 */
#include "coarsen/stages.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* |P[a] - P[b]|^2 */
static double length2(const double *P, uint32_t a, uint32_t b) {
  return mco_distance2(P + 3 * (size_t)a, P + 3 * (size_t)b);
}

/* index of key in the sorted list, or MCO_NONE */
static uint32_t find_key(const uint64_t *keys, size_t n, uint64_t key) {
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = (lo + hi) / 2;
    if (keys[mid] < key)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < n && keys[lo] == key ? (uint32_t)lo : MCO_NONE;
}

/* Whether face t is over its group's limits: its area over `limit` (a
   negative limit: every face, in the first round only), or (with
   `edge_limit2`) its longest edge longer than the square root of it. */
static int over_limits(const double *P, const uint32_t *t, double limit, double edge_limit2,
                       uint32_t round) {
  if (limit < 0) return round == 0; /* negative: once */
  const double *a = P + 3 * (size_t)t[0], *b = P + 3 * (size_t)t[1], *c = P + 3 * (size_t)t[2];
  if (mco_triangle_area(a, b, c) > limit) return 1;
  return mco_distance2(a, b) > edge_limit2 || mco_distance2(b, c) > edge_limit2 ||
         mco_distance2(c, a) > edge_limit2;
}

/* A round's edges to split: the longest edge of every face over its
   group's limits (over_limits; edge_limit2 NULL: area only; a group's
   edge limit no longer applies once it has edge_faces[group] faces), as
   the sorted distinct keys *split (*count of them; none: NULL and 0).
   group_faces: scratch per group. */
static mco_result edges_to_split(const mco_mesh *mesh, const uint32_t *group,
                                 const mco_refine_limits *limits, uint32_t round,
                                 uint32_t *group_faces, uint64_t **split, size_t *count) {
  const uint32_t F = mesh->face_count;
  const double *P = mesh->positions;
  const uint32_t *idx = mesh->indices;
  *split = NULL, *count = 0;
  if (limits->edge2) {
    memset(group_faces, 0, sizeof(uint32_t) * limits->group_count);
    for (uint32_t f = 0; f < F; ++f) group_faces[group[f]]++;
  }
  mco_vec_u32 marked;
  memset(&marked, 0, sizeof marked);
  size_t key_count = 0;
  for (uint32_t f = 0; f < F; ++f) {
    const uint32_t *t = idx + 3 * (size_t)f, g = group[f];
    double edge2 =
        limits->edge2 && group_faces[g] < limits->edge_faces[g] ? limits->edge2[g] : INFINITY;
    if (!over_limits(P, t, limits->area[g], edge2, round)) continue;
    if (!mco_vec_u32_grow(&marked, 1)) {
      free(marked.data);
      return MCO_ERROR_OUT_OF_MEMORY;
    }
    marked.data[marked.size++] = f;
  }
  if (marked.size == 0) {
    free(marked.data);
    return MCO_OK;
  }
  uint64_t *keys = (uint64_t *)mco_alloc_array(marked.size + 1, sizeof(uint64_t));
  if (!keys) {
    free(marked.data);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (size_t i = 0; i < marked.size; ++i) {
    const uint32_t *t = idx + 3 * (size_t)marked.data[i];
    int best = 0;
    double l[3] = {length2(P, t[0], t[1]), length2(P, t[1], t[2]), length2(P, t[2], t[0])};
    if (l[1] > l[best]) best = 1;
    if (l[2] > l[best]) best = 2;
    keys[key_count++] = mco_pair_ordered(t[best], t[(best + 1) % 3]);
  }
  free(marked.data);
  qsort(keys, key_count, sizeof(uint64_t), mco_compare_u64);
  size_t unique = 0;
  for (size_t i = 0; i < key_count; ++i)
    if (i == 0 || keys[i] != keys[i - 1]) keys[unique++] = keys[i];
  *split = keys, *count = unique;
  return MCO_OK;
}

/* The mesh with each edge of keys[0 .. unique) split at its midpoint in
   every face that uses it (new vertices appended), each face replaced by
   2 to 4 faces of its orientation; *face_group and *face_origin (optional)
   follow the faces. */
static mco_result split_edges(mco_mesh *mesh, uint32_t **face_group, uint32_t **face_origin,
                              const uint64_t *keys, size_t unique) {
  const uint32_t F = mesh->face_count, V = mesh->vertex_count;
  const uint32_t *group = *face_group, *origin = face_origin ? *face_origin : NULL;
  const double *P = mesh->positions;
  const uint32_t *idx = mesh->indices;
  uint64_t new_v = (uint64_t)V + unique, new_f_max = (uint64_t)F + 3 * (uint64_t)unique * 2;
  if (new_v > MCO_MAX_ELEMENTS || new_f_max > MCO_MAX_ELEMENTS) return MCO_ERROR_TOO_LARGE;
  double *positions = (double *)mco_alloc_array((size_t)new_v * 3, sizeof(double));
  uint32_t *indices = (uint32_t *)mco_alloc_array((size_t)new_f_max * 3, sizeof(uint32_t));
  uint32_t *groups = (uint32_t *)mco_alloc_array((size_t)new_f_max + 1, sizeof(uint32_t));
  uint32_t *origins =
      origin ? (uint32_t *)mco_alloc_array((size_t)new_f_max + 1, sizeof(uint32_t)) : NULL;
  if (!positions || !indices || !groups || (origin && !origins)) {
    free(positions);
    free(indices);
    free(groups);
    free(origins);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  memcpy(positions, P, (size_t)V * 3 * sizeof(double));
  for (size_t e = 0; e < unique; ++e) {
    uint32_t a = mco_pair_low(keys[e]), b = mco_pair_high(keys[e]);
    for (int k = 0; k < 3; ++k)
      positions[3 * ((size_t)V + e) + (size_t)k] =
          0.5 * (P[3 * (size_t)a + (size_t)k] + P[3 * (size_t)b + (size_t)k]);
  }
  uint32_t out = 0;
#define EMIT(x, y, z)                                                   \
  do {                                                                  \
    indices[3 * (size_t)out] = (x), indices[3 * (size_t)out + 1] = (y), \
                indices[3 * (size_t)out + 2] = (z);                     \
    if (origins) origins[out] = origin[f];                              \
    groups[out++] = group[f];                                           \
  } while (0)
  for (uint32_t f = 0; f < F; ++f) {
    const uint32_t *t = idx + 3 * (size_t)f;
    uint32_t m[3]; /* midpoint of edge k (t[k], t[k+1]) or MCO_NONE */
    int splits = 0;
    for (int k = 0; k < 3; ++k) {
      uint32_t e = find_key(keys, unique, mco_pair_ordered(t[k], t[(k + 1) % 3]));
      m[k] = e == MCO_NONE ? MCO_NONE : V + e;
      splits += e != MCO_NONE;
    }
    if (splits == 0) {
      EMIT(t[0], t[1], t[2]);
    } else if (splits == 3) {
      EMIT(t[0], m[0], m[2]);
      EMIT(m[0], t[1], m[1]);
      EMIT(m[2], m[1], t[2]);
      EMIT(m[0], m[1], m[2]);
    } else if (splits == 1) {
      int k = m[0] != MCO_NONE ? 0 : m[1] != MCO_NONE ? 1 : 2;
      uint32_t a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3], s = m[k];
      EMIT(a, s, c);
      EMIT(s, b, c);
    } else {
      /* two split edges: k is the one left whole, the corner c opposite it
         meets both splits */
      int k = m[0] == MCO_NONE ? 0 : m[1] == MCO_NONE ? 1 : 2;
      uint32_t a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      uint32_t mbc = m[(k + 1) % 3], mca = m[(k + 2) % 3];
      EMIT(mca, mbc, c);
      /* the quad a, b, mbc, mca: cut along its shorter diagonal */
      if (length2(positions, a, mbc) <= length2(positions, b, mca)) {
        EMIT(a, b, mbc);
        EMIT(a, mbc, mca);
      } else {
        EMIT(a, b, mca);
        EMIT(b, mbc, mca);
      }
    }
  }
#undef EMIT
  free(mesh->positions);
  free(mesh->indices);
  free(*face_group);
  mesh->positions = positions;
  mesh->indices = indices;
  mesh->vertex_count = (uint32_t)new_v;
  mesh->face_count = out;
  *face_group = groups;
  if (origins) {
    free(*face_origin);
    *face_origin = origins;
  }
  return MCO_OK;
}

mco_result mco_refine(mco_mesh *mesh, uint32_t **face_group, uint32_t **face_origin,
                      const mco_refine_limits *limits, uint32_t *rounds) {
  *rounds = 0;
  if (face_origin && !*face_origin) face_origin = NULL;
  uint32_t *group_faces = NULL;
  if (limits->edge2 && !(group_faces = (uint32_t *)mco_alloc_array((size_t)limits->group_count + 1,
                                                                   sizeof(uint32_t))))
    return MCO_ERROR_OUT_OF_MEMORY;
  mco_result r = MCO_OK;
  for (;;) {
    uint64_t *keys = NULL;
    size_t unique = 0;
    r = edges_to_split(mesh, *face_group, limits, *rounds, group_faces, &keys, &unique);
    if (r == MCO_OK && unique) r = split_edges(mesh, face_group, face_origin, keys, unique);
    free(keys);
    if (r != MCO_OK || unique == 0) break;
    ++*rounds;
    if (*rounds > 200) {
      r = MCO_ERROR_INTERNAL; /* cannot happen: areas halve, the edges' rule stops */
      break;
    }
  }
  free(group_faces);
  return r;
}

/* ---- the working mesh's refinement (docs/method.md section 1) ---- */

mco_result mco_refine_work(mco_work *w, const uint32_t *budget, uint32_t C, double s, double *area,
                           double *limit, uint32_t *rounds) {
  /* each group's area on the mesh as it is, caps included: refinement then
     makes about s n_c faces of a component, however large its caps are
     against what it had */
  for (uint32_t c = 0; c < C; ++c) area[c] = 0;
  for (uint32_t f = 0; f < w->mesh.face_count; ++f) {
    const uint32_t *t = w->mesh.indices + 3 * (size_t)f;
    area[w->group[f]] += mco_triangle_area(w->mesh.positions + 3 * (size_t)t[0],
                                           w->mesh.positions + 3 * (size_t)t[1],
                                           w->mesh.positions + 3 * (size_t)t[2]);
  }
  for (uint32_t c = 0; c < C; ++c) limit[c] = budget[c] ? area[c] / (s * budget[c]) : INFINITY;
  /* the edges' limit: a fraction of the cluster diameter, for as long as
     the group has fewer faces than it had plus what the area's limit aims
     at, twice over (so that no sliver of a part, long but of no area, is
     cut into more faces than that) */
  double *edge2 = (double *)mco_alloc_array((size_t)C + 1, sizeof(double));
  uint32_t *edge_faces = (uint32_t *)mco_calloc_array((size_t)C + 1, sizeof(uint32_t));
  mco_result r = edge2 && edge_faces ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    for (uint32_t f = 0; f < w->mesh.face_count; ++f) edge_faces[w->group[f]]++;
    for (uint32_t c = 0; c < C; ++c) {
      double d = MCO_REFINE_EDGE_FRACTION * mco_cluster_diameter(area[c], budget[c]);
      edge2[c] = budget[c] && d > 0 ? d * d : INFINITY;
      double aim = 2 * s * (double)budget[c], most = (double)edge_faces[c] + aim;
      edge_faces[c] = most < (double)MCO_MAX_ELEMENTS / 8 ? (uint32_t)most : MCO_MAX_ELEMENTS / 8;
    }
    mco_refine_limits limits = {limit, edge2, edge_faces, C};
    r = mco_refine(&w->mesh, &w->group, &w->origin, &limits, rounds);
  }
  free(edge2);
  free(edge_faces);
  return r;
}

mco_result mco_refine_short_pieces(mco_work *w, uint32_t C, int *refined) {
  uint32_t K = w->topo.component_count;
  uint32_t *faces = (uint32_t *)mco_calloc_array((size_t)K + 1, sizeof(uint32_t));
  double *limit = (double *)mco_alloc_array((size_t)C + 1, sizeof(double));
  mco_result r = faces && limit ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  *refined = 0;
  if (r == MCO_OK) {
    for (uint32_t c = 0; c < C; ++c) limit[c] = INFINITY;
    for (uint32_t f = 0; f < w->mesh.face_count; ++f) faces[w->topo.face_component[f]]++;
    for (uint32_t f = 0; f < w->mesh.face_count; ++f) {
      uint32_t k = w->topo.face_component[f];
      if (faces[k] < w->budget[k]) limit[w->group[f]] = -1, *refined = 1; /* every face */
    }
    uint32_t rounds = 0;
    mco_refine_limits limits = {limit, NULL, NULL, C};
    if (*refined) r = mco_refine(&w->mesh, &w->group, &w->origin, &limits, &rounds);
  }
  free(faces);
  free(limit);
  return r;
}
