/*
 * Clean-up into a mesh the algorithms can trust (docs/method.md section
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
#include "mesh/mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct work_mesh {
  mco_mesh mesh;
  mco_incidence inc;
  uint32_t *opposite;
  uint8_t *flags; /* per vertex, from the fan walk */
  int threads;
  uint32_t *face_map; /* optional, per input face: its face here (MCO_NONE: dropped) */
  uint32_t face_map_count;
} work_mesh;

static void work_free(work_mesh *w) {
  mco_mesh_free(&w->mesh);
  mco_incidence_free(&w->inc);
  free(w->opposite);
  free(w->flags);
  memset(w, 0, sizeof *w);
}

/* The weld's distance: `tolerance` times the diagonal of the box of the
   vertices some face uses (used[v]). */
static double weld_distance(const mco_mesh *in, const uint8_t *used, double tolerance) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (uint32_t v = 0; v < in->vertex_count; ++v) {
    if (!used[v]) continue;
    for (int k = 0; k < 3; ++k) {
      double x = in->positions[3 * (size_t)v + (size_t)k];
      lo[k] = x < lo[k] ? x : lo[k];
      hi[k] = x > hi[k] ? x : hi[k];
    }
  }
  double d2 = 0;
  for (int k = 0; k < 3; ++k) d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  return tolerance * sqrt(d2);
}

/* map[v]: the new id of each vertex some face uses, its weld group's (with
   `weld`) or its own, numbered in input order; *kept counts them. */
static mco_result vertex_map(const mco_mesh *in, int weld, double tolerance, int threads,
                             uint32_t *map, uint32_t *kept, mco_clean_report *rep) {
  const uint32_t V = in->vertex_count;
  uint8_t *used = (uint8_t *)mco_calloc_array((size_t)V + 1, 1);
  if (!used) return MCO_ERROR_OUT_OF_MEMORY;
  for (size_t i = 0; i < (size_t)in->face_count * 3; ++i) used[in->indices[i]] = 1;
  double distance = weld && tolerance > 0 ? weld_distance(in, used, tolerance) : 0;
  mco_result r = MCO_OK;
  if (!weld) /* each vertex its own */
    for (uint32_t v = 0; v < V; ++v) map[v] = v;
  else
    r = distance > 0 ? mco_weld_tolerance(in->positions, V, used, distance, map)
                     : mco_weld_exact(in->positions, V, used, map, threads);
  /* new ids for representatives, in input order */
  *kept = 0;
  for (uint32_t v = 0; r == MCO_OK && v < V; ++v) {
    if (!used[v]) {
      rep->unreferenced_vertices++;
      continue;
    }
    if (map[v] == v)
      map[v] = (*kept)++;
    else {
      rep->welded_vertices++;
      map[v] = map[map[v]]; /* representatives come first, so already renumbered */
    }
  }
  free(used);
  return r;
}

/* The faces through `map` into faces[] (which may be in->indices itself:
   row out <= f, each index read before it is written), those left with a
   repeated vertex dropped; returns how many stay. */
static uint32_t remap_faces(const mco_mesh *in, const uint32_t *map, uint32_t *faces,
                            uint32_t *face_map, mco_clean_report *rep) {
  const uint32_t *idx = in->indices;
  uint32_t out_faces = 0;
  for (uint32_t f = 0; f < in->face_count; ++f) {
    uint32_t *t = faces + 3 * (size_t)out_faces;
    t[0] = map[idx[3 * (size_t)f]], t[1] = map[idx[3 * (size_t)f + 1]],
    t[2] = map[idx[3 * (size_t)f + 2]];
    int degenerate = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    if (face_map) face_map[f] = degenerate ? MCO_NONE : out_faces;
    if (degenerate)
      rep->degenerate_faces++;
    else
      ++out_faces;
  }
  return out_faces;
}

/* Each kept vertex's position at its new id in positions[] (which may be
   source itself): a representative is the first vertex of its group, so
   each new id is written first by its representative's own position. */
static void compact_positions(const double *source, uint32_t V, const uint32_t *map, uint32_t kept,
                              double *positions) {
  uint32_t written = 0;
  for (uint32_t v = 0; v < V && written < kept; ++v) {
    if (map[v] == written) {
      memmove(positions + 3 * (size_t)written, source + 3 * (size_t)v, 3 * sizeof(double));
      ++written;
    }
  }
}

/* Welds (with `weld`), drops bad faces, compacts vertices: the first
   working mesh. With `consume`, in's arrays become the working mesh's,
   rewritten in place (a vertex or face only ever moves to a lower place),
   and `in` is emptied. */
static mco_result weld_and_filter(mco_mesh *in, int consume, int weld, double tolerance,
                                  work_mesh *w, mco_clean_report *rep) {
  const uint32_t V = in->vertex_count, F = in->face_count;
  uint32_t *map = (uint32_t *)mco_alloc_array(V, sizeof(uint32_t));
  if (!map) return MCO_ERROR_OUT_OF_MEMORY;
  uint32_t kept = 0;
  mco_result r = vertex_map(in, weld, tolerance, w->threads, map, &kept, rep);
  uint32_t *faces = r != MCO_OK ? NULL
                    : consume && in->indices
                        ? in->indices
                        : (uint32_t *)mco_alloc_array((size_t)F * 3 + 1, sizeof(uint32_t));
  if (!faces) {
    free(map);
    return r != MCO_OK ? r : MCO_ERROR_OUT_OF_MEMORY;
  }
  uint32_t out_faces = remap_faces(in, map, faces, w->face_map, rep);
  double *positions = consume && in->positions
                          ? in->positions
                          : (double *)mco_alloc_array((size_t)kept * 3, sizeof(double));
  const double *source = consume ? positions : in->positions;
  if (consume) memset(in, 0, sizeof *in);
  if (!positions) {
    free(faces);
    free(map);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  compact_positions(source, V, map, kept, positions);
  free(map);
  uint32_t *shrunk = (uint32_t *)mco_realloc_array(faces, (size_t)out_faces * 3, sizeof(uint32_t));
  w->mesh.indices = shrunk ? shrunk : faces;
  w->mesh.positions = positions;
  w->mesh.vertex_count = kept;
  w->mesh.face_count = out_faces;
  return MCO_OK;
}

/* Orients each component by breadth-first search from its lowest face,
   keeping the orientation most of its faces have; labels the components
   (component[], by lowest face) and counts the faces flipped. */
static mco_result orient(work_mesh *w, uint32_t *component, uint32_t *component_count,
                         uint32_t *flipped) {
  uint32_t F = w->mesh.face_count;
  uint32_t *idx = w->mesh.indices;
  uint8_t *flip = (uint8_t *)mco_calloc_array((size_t)F + 1, 1);
  uint32_t *queue = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  if (!flip || !queue) {
    free(flip);
    free(queue);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  memset(component, 0xff, (size_t)F * sizeof(uint32_t));
  uint32_t tail = 0, count = 0;
  for (uint32_t seed = 0; seed < F; ++seed) {
    if (component[seed] != MCO_NONE) continue;
    uint32_t start = tail, head = tail, flips = 0;
    queue[tail++] = seed;
    component[seed] = count;
    while (head < tail) {
      uint32_t f = queue[head++];
      for (uint32_t k = 0; k < 3; ++k) {
        uint32_t h = 3 * f + k, o = w->opposite[h];
        if (o == MCO_NONE) continue;
        uint32_t g = o / 3;
        if (component[g] != MCO_NONE) continue;
        flip[g] = (uint8_t)((idx[h] == idx[o]) ^ flip[f]);
        flips += flip[g];
        component[g] = count;
        queue[tail++] = g;
      }
    }
    if (2 * (uint64_t)flips > (uint64_t)(tail - start)) {
      for (uint32_t i = start; i < tail; ++i) flip[queue[i]] ^= 1;
      flips = (tail - start) - flips;
    }
    *flipped += flips;
    ++count;
  }
  for (uint32_t f = 0; f < F; ++f) {
    if (!flip[f]) continue;
    uint32_t x = idx[3 * (size_t)f + 1];
    idx[3 * (size_t)f + 1] = idx[3 * (size_t)f + 2];
    idx[3 * (size_t)f + 2] = x;
  }
  free(flip);
  free(queue);
  *component_count = count;
  return MCO_OK;
}

/* Splits every vertex with several fans into one copy per fan (replacing
   w->mesh; the incidence is rebuilt, then holds corners of the old mesh). */
static mco_result split_fans(work_mesh *w, uint32_t *copies) {
  const uint32_t V = w->mesh.vertex_count, F = w->mesh.face_count;
  *copies = 0;
  mco_incidence_free(&w->inc);
  mco_result r = mco_incidence_build(&w->mesh, &w->inc, 1, 0);
  if (r != MCO_OK) return r;
  size_t corners = (size_t)F * 3;
  uint32_t *label = (uint32_t *)mco_alloc_array(corners + 1, sizeof(uint32_t));
  uint8_t *visited = (uint8_t *)mco_calloc_array(corners + 1, 1);
  if (!label || !visited) {
    free(label);
    free(visited);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  mco_fan_walker walker;
  memset(&walker, 0, sizeof walker);
  walker.visited = visited;
  walker.label = label;
  walker.next_id = V;
  for (uint32_t v = 0; v < V; ++v) {
    walker.first_id = v;
    mco_fan_walk(&w->mesh, &w->inc, w->opposite, v, &walker);
    if (walker.next_id > MCO_MAX_ELEMENTS) {
      free(label);
      free(visited);
      return MCO_ERROR_TOO_LARGE;
    }
  }
  free(visited);
  uint64_t next_id = walker.next_id;
  *copies = (uint32_t)(next_id - V);
  double *positions = (double *)mco_alloc_array((size_t)next_id * 3, sizeof(double));
  if (!positions) {
    free(label);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  memcpy(positions, w->mesh.positions, (size_t)V * 3 * sizeof(double));
  for (size_t c = 0; c < corners; ++c) {
    uint32_t id = label[c];
    if (id >= V)
      memcpy(positions + 3 * (size_t)id, w->mesh.positions + 3 * (size_t)w->mesh.indices[c],
             3 * sizeof(double));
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
  uint8_t *mark = (uint8_t *)mco_calloc_array((size_t)F + 1, 1);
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
      while (j < n && MCO_USE_OTHER(uses[j]) == MCO_USE_OTHER(uses[i])) ++j;
      if (j - i >= 3)
        for (size_t k = i; k < j; ++k) {
          marked += !mark[MCO_USE_HALFEDGE(uses[k]) / 3];
          mark[MCO_USE_HALFEDGE(uses[k]) / 3] = 1;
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
  double *positions =
      (double *)mco_realloc_array(w->mesh.positions, (size_t)total * 3, sizeof(double));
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

/* A face's vertex set: its indices sorted, and the face. */
typedef struct face_key {
  uint32_t v[3], face;
} face_key;

static face_key key_of(const uint32_t *t, uint32_t face) {
  uint32_t a = t[0], b = t[1], c = t[2], x;
  if (a > b) x = a, a = b, b = x;
  if (b > c) x = b, b = c, c = x;
  if (a > b) x = a, a = b, b = x;
  face_key k = {{a, b, c}, face};
  return k;
}

static int compare_face_keys(const void *a, const void *b) {
  const face_key *x = (const face_key *)a, *y = (const face_key *)b;
  for (int k = 0; k < 3; ++k)
    if (x->v[k] != y->v[k]) return x->v[k] < y->v[k] ? -1 : 1;
  return x->face < y->face ? -1 : x->face > y->face;
}

/* w->face_map through the removal of the faces marked in `duplicate`:
   each face's new index, a repeat's that of the first face with its
   vertices that stays. */
static mco_result map_duplicates(work_mesh *w, const uint8_t *duplicate) {
  const uint32_t F = w->mesh.face_count;
  size_t count = 0;
  for (uint32_t f = 0; f < F; ++f) count += duplicate[f] != 0;
  face_key *keys = (face_key *)mco_alloc_array(count + 1, sizeof(face_key));
  uint32_t *to = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  if (!keys || !to) {
    free(keys);
    free(to);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  size_t k = 0;
  for (uint32_t f = 0; f < F; ++f)
    if (duplicate[f]) keys[k++] = key_of(w->mesh.indices + 3 * (size_t)f, f);
  qsort(keys, count, sizeof(face_key), compare_face_keys);
  uint32_t kept = 0;
  for (uint32_t f = 0; f < F; ++f) to[f] = duplicate[f] ? MCO_NONE : kept++;
  for (uint32_t f = 0; f < F; ++f) {
    if (duplicate[f]) continue;
    /* the repeats of this face (the first kept one with its vertices) */
    face_key q = key_of(w->mesh.indices + 3 * (size_t)f, 0);
    size_t lo = 0, hi = count;
    while (lo < hi) {
      size_t mid = (lo + hi) / 2;
      if (compare_face_keys(&keys[mid], &q) < 0)
        lo = mid + 1;
      else
        hi = mid;
    }
    for (; lo < count && memcmp(keys[lo].v, q.v, sizeof q.v) == 0; ++lo)
      if (to[keys[lo].face] == MCO_NONE) to[keys[lo].face] = to[f];
  }
  free(keys);
  /* the input's faces: through `to` (a repeat without a kept face, which
     cannot be, has none) */
  for (size_t i = 0; i < w->face_map_count; ++i)
    if (w->face_map[i] != MCO_NONE) w->face_map[i] = to[w->face_map[i]];
  free(to);
  return MCO_OK;
}

/* Incidence and pairing of the working mesh (dropping repeated faces
   first), with each vertex's fans walked in the same pass: the incidence
   then holds every vertex's faces in fan order, w->flags the vertex flags
   and *multi the vertices with several fans. */
static mco_result rebuild(work_mesh *w, mco_edge_counts *counts, mco_clean_report *rep,
                          uint32_t *multi, uint32_t *face_parent) {
  for (;;) {
    mco_incidence_free(&w->inc);
    free(w->opposite);
    free(w->flags);
    size_t corners = (size_t)w->mesh.face_count * 3;
    w->opposite = (uint32_t *)mco_alloc_array(corners + 1, sizeof(uint32_t));
    w->flags = (uint8_t *)mco_calloc_array((size_t)w->mesh.vertex_count + 1, 1);
    uint8_t *duplicate = (uint8_t *)mco_calloc_array((size_t)w->mesh.face_count + 1, 1);
    mco_result r = w->opposite && w->flags && duplicate
                       ? mco_incidence_build(&w->mesh, &w->inc, mco_thread_count(w->threads), 1)
                       : MCO_ERROR_OUT_OF_MEMORY;
    if (r == MCO_OK) {
      /* no face repeats an index here: the walk finds the fans from each
         vertex's own corners (no visited marks, no second pass) */
      mco_fan_walker walker;
      memset(&walker, 0, sizeof walker);
      mco_pair_extras extras;
      memset(&extras, 0, sizeof extras);
      extras.duplicate_mark = duplicate;
      extras.walker = &walker;
      extras.write_order = 1;
      extras.vertex_flags = w->flags;
      extras.threads = w->threads;
      extras.face_parent = face_parent;
      for (uint32_t f = 0; face_parent && f < w->mesh.face_count; ++f) face_parent[f] = f;
      r = mco_pair_halfedges_ex(&w->mesh, &w->inc, w->opposite, &extras, counts);
      *multi = extras.multi_fan_vertices;
      free(w->inc.ends); /* only the walk reads them */
      w->inc.ends = NULL;
    }
    if (r != MCO_OK || counts->duplicate_faces == 0) {
      free(duplicate);
      return r;
    }
    /* keep the first of each set of equal faces, then pair again */
    if (w->face_map && (r = map_duplicates(w, duplicate)) != MCO_OK) {
      free(duplicate);
      return r;
    }
    uint32_t kept = 0;
    for (uint32_t f = 0; f < w->mesh.face_count; ++f) {
      if (duplicate[f]) continue;
      memmove(w->mesh.indices + 3 * (size_t)kept, w->mesh.indices + 3 * (size_t)f,
              3 * sizeof(uint32_t));
      ++kept;
    }
    rep->duplicate_faces += w->mesh.face_count - kept;
    w->mesh.face_count = kept;
    free(duplicate);
  }
}

void mco_clean_report_free(mco_clean_report *report) {
  if (!report) return;
  free(report->components);
  memset(report, 0, sizeof *report);
}

/* One round of the repairs: the mesh paired and its fans walked again,
   non-manifold edges detached (from the fourth round on), the orientation
   made consistent (its components labelled into component[], room for a
   face each), edges that cannot be oriented cut, vertices of several fans
   split; *done once nothing was non-manifold, *detached after a round
   that only detached edges. */
static mco_result repair_round(work_mesh *w, int round, uint32_t *component,
                               uint32_t *component_count, mco_clean_report *rep, int *done,
                               int *detached) {
  mco_edge_counts counts;
  uint32_t multi = 0;
  mco_result r = rebuild(w, &counts, rep, &multi, component);
  if (r != MCO_OK) return r;
  uint64_t nonmanifold = counts.nonmanifold_edges;
  if (round == 0) rep->nonmanifold_edges = nonmanifold;
  if (nonmanifold && round >= 3) {
    mco_incidence_free(&w->inc); /* the walk left faces in it: corners again */
    if ((r = mco_incidence_build(&w->mesh, &w->inc, 1, 0)) != MCO_OK) return r;
    *detached = 1;
    return detach_nonmanifold(w, &rep->vertex_copies);
  }
  if (counts.same_direction == 0) {
    /* consistently oriented already: the walk's union-find has the components */
    *component_count = mco_uf_label(component, w->mesh.face_count);
  } else {
    uint32_t flipped = 0;
    if ((r = orient(w, component, component_count, &flipped)) != MCO_OK) return r;
    rep->flipped_faces += flipped;
    /* flips move corners within faces: pair (and order the fans) again */
    if (flipped && (r = rebuild(w, &counts, rep, &multi, NULL)) != MCO_OK) return r;
  }
  /* edges that cannot be oriented are cut; later rounds only see those
     that no vertex split has separated */
  uint64_t cuts = counts.same_direction ? mco_opposite_keep_oriented(&w->mesh, w->opposite) : 0;
  if (round == 0) rep->orientation_cuts = cuts;
  if (cuts) {
    /* cuts change fans: walk them again on the oriented pairing */
    mco_incidence_free(&w->inc);
    if ((r = mco_incidence_build(&w->mesh, &w->inc, 1, 0)) != MCO_OK) return r;
    if ((r = mco_incidence_order_fans(&w->mesh, &w->inc, w->opposite, w->flags, &multi)) != MCO_OK)
      return r;
  }
  if (multi) {
    uint32_t copies = 0;
    if ((r = split_fans(w, &copies)) != MCO_OK) return r;
    rep->nonmanifold_vertices += multi;
    rep->vertex_copies += copies;
  }
  *done = !multi && !nonmanifold;
  return MCO_OK;
}

/* The topology of the repaired mesh (the last round ordered the fans and
   labelled the components: taken over) and the report's statistics of it. */
static mco_result finish(work_mesh *w, uint32_t *component, uint32_t component_count,
                         mco_clean_report *rep, mco_topology *topology) {
  mco_topology t;
  mco_result r =
      mco_topology_finish(&w->mesh, &w->inc, w->opposite, w->flags, component, component_count, &t);
  w->opposite = NULL;
  w->flags = NULL;
  if (r != MCO_OK) return r;
  r = mco_topology_describe(&w->mesh, &t, &rep->result, &rep->components, &rep->component_count);
  rep->result.duplicate_positions = rep->vertex_copies; /* welded positions are distinct */
  rep->zero_area_faces = rep->result.zero_area_faces;
  if (r == MCO_OK && topology)
    *topology = t;
  else
    mco_topology_free(&t);
  return r;
}

/* mco_clean_topology; with `consume`, input's arrays are taken over (and
   input emptied) once the checks have passed. */
static mco_result clean_run(mco_mesh *input, int consume, int weld,
                            const mco_clean_options *options, mco_mesh *output,
                            mco_clean_report *report, mco_topology *topology, uint32_t *face_map) {
  mco_clean_report local;
  mco_clean_report *rep = report ? report : &local;
  memset(rep, 0, sizeof *rep);
  if (topology) memset(topology, 0, sizeof *topology);
  if (!input || !output || (input->vertex_count && !input->positions) ||
      (input->face_count && !input->indices))
    return MCO_ERROR_INVALID_ARGUMENT;
  memset(output, 0, sizeof *output);
  double tolerance = options ? options->weld_tolerance : 0;
  int threads = options ? options->threads : 0;
  if (!(tolerance >= 0 && tolerance <= MCO_MAX_WELD_TOLERANCE) || threads < 0 ||
      threads > MCO_MAX_THREADS)
    return MCO_ERROR_INVALID_ARGUMENT;
  for (size_t i = 0; i < (size_t)input->face_count * 3; ++i)
    if (input->indices[i] >= input->vertex_count) return MCO_ERROR_INVALID_ARGUMENT;
  for (size_t i = 0; i < (size_t)input->vertex_count * 3; ++i)
    if (!isfinite(input->positions[i])) return MCO_ERROR_INVALID_ARGUMENT;
  work_mesh w;
  memset(&w, 0, sizeof w);
  uint32_t *component = NULL, component_count = 0;
  w.threads = threads;
  w.face_map = face_map;
  w.face_map_count = input->face_count;
  mco_result r = weld_and_filter(input, consume, weld, tolerance, &w, rep);
  if (r == MCO_OK && w.mesh.face_count == 0) r = MCO_ERROR_EMPTY;
  for (int round = 0, done = 0; r == MCO_OK && !done; ++round) {
    int detached = 0;
    free(component);
    component = (uint32_t *)mco_alloc_array((size_t)w.mesh.face_count + 1, sizeof(uint32_t));
    r = component ? repair_round(&w, round, component, &component_count, rep, &done, &detached)
                  : MCO_ERROR_OUT_OF_MEMORY;
    if (r == MCO_OK && !done && !detached && round > 12)
      r = MCO_ERROR_INTERNAL; /* cannot happen: each round removes non-manifoldness */
  }
  if (r == MCO_OK)
    r = finish(&w, component, component_count, rep, topology);
  else
    free(component);
  if (!report) mco_clean_report_free(&local);
  if (r != MCO_OK) {
    if (report) mco_clean_report_free(report);
    work_free(&w);
    return r;
  }
  *output = w.mesh;
  w.mesh.positions = NULL;
  w.mesh.indices = NULL;
  work_free(&w);
  return MCO_OK;
}

mco_result mco_clean_topology(const mco_mesh *input, const mco_clean_options *options,
                              mco_mesh *output, mco_clean_report *report, mco_topology *topology,
                              uint32_t *face_map) {
  return clean_run((mco_mesh *)input, 0, 1, options, output, report, topology, face_map);
}

/* mco_clean_topology_in_place, welding or not. */
static mco_result clean_in_place(mco_mesh *mesh, int weld, const mco_clean_options *options,
                                 mco_clean_report *report, mco_topology *topology) {
  if (!mesh) return MCO_ERROR_INVALID_ARGUMENT;
  mco_mesh output;
  mco_result r = clean_run(mesh, 1, weld, options, &output, report, topology, NULL);
  if (r == MCO_ERROR_INVALID_ARGUMENT) return r; /* refused before anything was taken */
  mco_mesh_free(mesh);                           /* what the clean-up did not take over */
  if (r == MCO_OK) *mesh = output;
  return r;
}

mco_result mco_clean_topology_in_place(mco_mesh *mesh, const mco_clean_options *options,
                                       mco_clean_report *report, mco_topology *topology) {
  return clean_in_place(mesh, 1, options, report, topology);
}

mco_result mco_clean_again_in_place(mco_mesh *mesh, mco_topology *topology) {
  return clean_in_place(mesh, 0, NULL, NULL, topology);
}

mco_result mco_clean(const mco_mesh *input, const mco_clean_options *options, mco_mesh *output,
                     mco_clean_report *report) {
  return mco_clean_topology(input, options, output, report, NULL, NULL);
}

mco_result mco_clean_in_place(mco_mesh *mesh, const mco_clean_options *options,
                              mco_clean_report *report) {
  return mco_clean_topology_in_place(mesh, options, report, NULL);
}
