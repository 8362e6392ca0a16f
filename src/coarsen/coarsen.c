/*
 * The coarsening pipeline: "3D Mesh Coarsening via Uniform Clustering"
 * in the steps of docs/method.md. Clean-up
 * (section 0), the budget per edge-connected component (section 2), boundary
 * loops shorter than two cluster diameters closed by a fan (they may close;
 * the longest loops of at least 2 D stay, as many as the budget allows),
 * refinement until no face has more than A_c / (s n_c) of area (section 1),
 * the initial clustering and the minimisation (sections 3 to 5, in
 * init.c and minimise.c), the repairs that keep the dual manifold (section
 * 6: checks in repair.c, splits in split.c, collapses back to n in
 * collapse.c; after
 * the first round of splits only the clusters that changed are placed and
 * checked again), the dual and the placement of its vertices (sections 6
 * and 7, in dual.c).
 */
#define _POSIX_C_SOURCE 200809L
#include "coarsen/coarsen.h"

#include <stdlib.h>
#include <string.h>

void mco_coarsen_report_free(mco_coarsen_report *report) {
  if (!report) return;
  mco_clean_report_free(&report->clean);
  free(report->dropped);
  free(report->changes);
  free(report->energy_per_pass);
  mco_mesh_free(&report->clusters);
  free(report->face_cluster);
  free(report->face_vertex);
  memset(report, 0, sizeof *report);
}

/* The range of n from a cleaned mesh's components. */
static void range_of(const mco_clean_report *clean, uint32_t *n_min, uint32_t *n_max) {
  uint32_t largest = MCO_NONE;
  for (uint32_t c = 0; c < clean->component_count; ++c)
    if (largest == MCO_NONE || clean->components[c].area > clean->components[largest].area)
      largest = c;
  *n_min = largest == MCO_NONE ? 0 : clean->components[largest].boundary_loops ? 3 : 4;
  uint64_t limit = 2 * (uint64_t)clean->result.referenced_vertices;
  *n_max = limit > MCO_MAX_ELEMENTS / 8 ? MCO_MAX_ELEMENTS / 8 : (uint32_t)limit;
}

mco_result mco_coarsen_range(const mco_mesh *input, const mco_clean_options *clean, uint32_t *n_min,
                             uint32_t *n_max) {
  if (!input || !n_min || !n_max) return MCO_ERROR_INVALID_ARGUMENT;
  mco_mesh cleaned;
  mco_clean_report report;
  mco_result r = mco_clean(input, clean, &cleaned, &report);
  if (r != MCO_OK) return r;
  range_of(&report, n_min, n_max);
  mco_clean_report_free(&report);
  mco_mesh_free(&cleaned);
  return MCO_OK;
}

/* Each working component's budget: its cleaned component's, shared by
   area (mco_cluster_budget) where a neck cut made pieces of it. */
static mco_result split_budgets(mco_work *w, const uint32_t *budget, uint32_t C) {
  uint32_t K = w->topo.component_count;
  uint32_t *group_of = (uint32_t *)mco_alloc_array((size_t)K + 1, sizeof(uint32_t));
  uint32_t *pieces = (uint32_t *)mco_calloc_array((size_t)C + 1, sizeof(uint32_t));
  uint32_t *list = (uint32_t *)mco_alloc_array((size_t)K + 1, sizeof(uint32_t));
  double *list_area = (double *)mco_alloc_array((size_t)K + 1, sizeof(double));
  uint8_t *list_closed = (uint8_t *)mco_alloc_array((size_t)K + 1, 1);
  uint32_t *share = (uint32_t *)mco_alloc_array((size_t)K + 1, sizeof(uint32_t));
  mco_component *components = NULL; /* area and boundary of each piece */
  uint32_t component_count = 0;
  mco_result r = group_of && pieces && list && list_area && list_closed && share
                     ? MCO_OK
                     : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK)
    r = mco_topology_describe(&w->mesh, &w->topo, NULL, &components, &component_count);
  if (r == MCO_OK) {
    memset(group_of, 0xff, sizeof(uint32_t) * K);
    for (uint32_t f = 0; f < w->mesh.face_count; ++f) {
      uint32_t k = w->topo.face_component[f];
      if (group_of[k] == MCO_NONE) group_of[k] = w->group[f], pieces[w->group[f]]++;
    }
    for (uint32_t k = 0; k < K; ++k)
      w->budget[k] = pieces[group_of[k]] == 1 ? budget[group_of[k]] : 0;
  }
  for (uint32_t g = 0; r == MCO_OK && g < C; ++g) {
    if (pieces[g] < 2) continue;
    uint32_t m = 0;
    for (uint32_t k = 0; k < K; ++k)
      if (group_of[k] == g)
        list[m] = k, list_area[m] = components[k].area,
        list_closed[m] = components[k].boundary_edges == 0, ++m;
    r = mco_cluster_budget(list_area, list_closed, m, budget[g], share);
    if (r == MCO_ERROR_INVALID_ARGUMENT) r = MCO_ERROR_INTERNAL;
    for (uint32_t i = 0; r == MCO_OK && i < m; ++i) w->budget[list[i]] = share[i];
  }
  free(group_of);
  free(pieces);
  free(components);
  free(list);
  free(list_area);
  free(list_closed);
  free(share);
  return r;
}

/* Splits every face of each group (cleaned component) one of whose
   working pieces has fewer faces than its budget, once; *refined says
   whether any was. */
static mco_result refine_short_pieces(mco_work *w, uint32_t C, int *refined) {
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
    if (*refined) r = mco_refine(&w->mesh, &w->group, &w->origin, limit, &rounds);
  }
  free(faces);
  free(limit);
  return r;
}

/* The components without a budget, each at its first face's first vertex. */
static mco_result record_dropped(const mco_mesh *clean, const mco_topology *t,
                                 const uint32_t *budget, mco_change_list *changes) {
  uint32_t C = t->component_count;
  uint32_t *first = (uint32_t *)mco_alloc_array((size_t)C + 1, sizeof(uint32_t));
  if (!first) return MCO_ERROR_OUT_OF_MEMORY;
  memset(first, 0xff, sizeof(uint32_t) * C);
  for (uint32_t f = clean->face_count; f-- > 0;) first[t->face_component[f]] = f;
  mco_result r = MCO_OK;
  for (uint32_t c = 0; r == MCO_OK && c < C; ++c)
    if (!budget[c] && first[c] != MCO_NONE &&
        !mco_change_add(changes, MCO_CHANGE_COMPONENT_DROPPED,
                        clean->positions + 3 * (size_t)clean->indices[3 * (size_t)first[c]], c))
      r = MCO_ERROR_OUT_OF_MEMORY;
  free(first);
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

/* Weights (area, floored) and centroids (centred on the bounding box). */
static mco_result face_data(mco_work *w) {
  const mco_mesh *m = &w->mesh;
  uint32_t F = m->face_count;
  free(w->weight);
  free(w->centroid);
  w->weight = (double *)mco_alloc_array((size_t)F + 1, sizeof(double));
  w->centroid = (double *)mco_alloc_array(3 * (size_t)F + 1, sizeof(double));
  if (!w->weight || !w->centroid) return MCO_ERROR_OUT_OF_MEMORY;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  double total = 0;
  for (uint32_t f = 0; f < F; ++f) {
    const uint32_t *t = m->indices + 3 * (size_t)f;
    const double *a = m->positions + 3 * (size_t)t[0], *b = m->positions + 3 * (size_t)t[1],
                 *c = m->positions + 3 * (size_t)t[2];
    w->weight[f] = mco_triangle_area(a, b, c);
    total += w->weight[f];
    for (int k = 0; k < 3; ++k) {
      double x = (a[k] + b[k] + c[k]) / 3;
      w->centroid[3 * (size_t)f + (size_t)k] = x;
      lo[k] = x < lo[k] ? x : lo[k];
      hi[k] = x > hi[k] ? x : hi[k];
    }
  }
  double floor_weight = 1e-9 * (F ? total / F : 1);
  if (!(floor_weight > 0)) floor_weight = 1e-300;
  for (uint32_t f = 0; f < F; ++f) {
    if (!(w->weight[f] > floor_weight)) w->weight[f] = floor_weight;
    for (int k = 0; k < 3; ++k) w->centroid[3 * (size_t)f + (size_t)k] -= 0.5 * (lo[k] + hi[k]);
  }
  return MCO_OK;
}

typedef struct run {
  const mco_coarsen_options *options;
  mco_coarsen_report *report;
  double start;
  const char *stage; /* for pass_tick */
  double stage_begin, stage_end;
  /* the minimisation's contacts, from one call to the next (each call
     checks they are of the clusters it starts from) */
  mco_cluster_contacts *contacts;
} run;

static int cancelled(run *r, const char *stage, double done) {
  return r->options->progress && r->options->progress(r->options->progress_user, stage, done);
}

/* Between the optimisation's rounds. */
static int optimize_tick(void *user) { return cancelled((run *)user, "optimize", 0.97); }

/* During the initial clustering's long steps. */
static int init_tick(void *user) { return cancelled((run *)user, "init", 0.15); }

/* After each minimisation pass: progress through the passes, as far as
   they can be foreseen (the share grows towards the stage's end). */
static int pass_tick(void *user, uint32_t pass) {
  run *r = (run *)user;
  double share = 1.0 - 1.0 / (1.0 + 0.1 * (pass + 1));
  return cancelled(r, r->stage, r->stage_begin + share * (r->stage_end - r->stage_begin));
}

/* After a repair changed some faces' clusters (previous: the clusters
   before it): the minimisation again, from those faces and their
   neighbours only; the report counts it. */
static mco_result repair_minimise(const mco_cluster_input *in, mco_work *w, uint32_t n,
                                  uint32_t max_passes, const uint32_t *previous, uint8_t *active,
                                  run *state, uint32_t round) {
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
  again.contacts = state->contacts; /* as the last minimisation left them */
  again.contacts_from = previous;
  again.tick = pass_tick;
  again.tick_user = state;
  state->stage = "repair", state->stage_begin = 0.8, state->stage_end = 0.9;
  mco_result r = mco_cluster_minimize(in, w->cluster, n, max_passes, &again);
  state->report->repair_rounds = round + 1;
  state->report->repair_moves += again.moves;
  state->report->energy_repaired = again.energy_final;
  return r;
}

/* Each cluster's vertex by the placement asked for. With raw (the default
   placement only), raw holds each cluster's vertex from its own faces
   (before mco_place_apart), made again for the clusters marked in `only`
   (all where NULL) and kept for the others. */
static mco_result place(const mco_work *w, uint32_t n, mco_placement placement, const uint8_t *only,
                        double *raw, double *position) {
  /* where the vertices from the clusters' own faces go, and which */
  double *own = placement == MCO_PLACE_SURFACE && raw ? raw : position;
  const uint8_t *which = own == raw ? only : NULL;
  mco_result r = placement == MCO_PLACE_VERTEX
                     ? mco_place_at_vertices(&w->mesh, w->cluster, w->weight, n, position)
                 : placement == MCO_PLACE_QEM
                     ? mco_place_qem(&w->mesh, w->cluster, w->weight, n, position)
                     : mco_place_on_surface(&w->mesh, w->cluster, w->weight, n, which, own);
  if (placement == MCO_PLACE_VERTEX) return r;
  if (r == MCO_OK) r = mco_place_on_boundary(&w->mesh, &w->topo, w->cluster, n, which, own);
  if (r == MCO_OK && own != position) memcpy(position, own, 3 * sizeof(double) * n);
  if (r == MCO_OK) r = mco_place_apart(&w->mesh, &w->topo, w->cluster, w->weight, n, position);
  return r;
}

/* A clustering's dual and what dual_and_checks marked in it; also handed
   from the minimisation after the collapses (where its dual does not
   pass) to the repair that starts from the same clusters. clusters == 0:
   none. */
typedef struct checked_dual {
  double *position; /* the dual's vertices */
  double *raw;      /* each from its cluster's own faces (see place) */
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
   placed again, see place), and what the checks mark in it: d->bad gets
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
  mco_result r = place(w, clusters, placement, recheck, d->raw, d->position);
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
    r = mco_cluster_check(&w->mesh, &w->topo, w->cluster, clusters, recheck, d->cluster_bad, &own);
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

/* has[c] = 1 for each of the n clusters that holds a face (has: n bytes,
   zeroed by the caller). */
static void mark_clusters_with_faces(const mco_work *w, uint32_t n, uint8_t *has) {
  for (uint32_t f = 0; f < w->mesh.face_count; ++f)
    if (w->cluster[f] < n) has[w->cluster[f]] = 1;
}

/* Rounds of repair after which the splits are no longer followed by the
   minimisation: from then on clusters only halve, so the repairs end within
   a few rounds more. */
enum { REPAIR_MINIMISE_ROUNDS = 3 };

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
static mco_result repair_by_splits(const mco_cluster_input *in, mco_work *w, uint32_t n,
                                   uint32_t max_passes, mco_placement placement, run *state,
                                   checked_dual *checked, double **position, mco_vec_u32 *triangles,
                                   uint32_t *count) {
  const uint32_t F = w->mesh.face_count;
  checked_dual d;
  memset(&d, 0, sizeof d);
  uint8_t *recheck = NULL;
  uint32_t *previous = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  uint8_t *active = (uint8_t *)mco_alloc_array((size_t)F + 1, 1);
  mco_result r = previous && active ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  uint32_t clusters = n;
  for (uint32_t round = 0; r == MCO_OK; ++round) {
    if (cancelled(state, "repair", 0.8)) {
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
      r = dual_and_checks(w, clusters, placement, round > 0 ? previous : NULL,
                          round > 0 ? recheck : NULL, &d, state->report);
    }
    if (r != MCO_OK || d.bad_count == 0) break;
    uint32_t chosen = 0, after = clusters;
    r = select_splits(w, clusters, d.bad, d.skipped, &chosen);
    if (r == MCO_OK && chosen == 0) r = MCO_ERROR_INTERNAL; /* a bug: see select_splits */
    if (r == MCO_OK) {
      memcpy(previous, w->cluster, sizeof(uint32_t) * F);
      r = mco_cluster_split(in, w->cluster, clusters, d.skipped, &after);
    }
    clusters = after;
    if (r == MCO_OK && round < REPAIR_MINIMISE_ROUNDS)
      r = repair_minimise(in, w, clusters, max_passes, previous, active, state, round);
    state->report->repair_rounds = round + 1;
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

/* After the collapses, which merge clusters: the minimisation again over
   the n clusters, and where the dual of its result passes every check,
   that dual in place of the collapsed mesh (*taken; its clusters even in
   size); else w->cluster is the minimised clustering, for the repair to
   start from, and `checked` its dual and checks. */
static mco_result minimise_merged(const mco_cluster_input *in, mco_work *w, uint32_t n,
                                  uint32_t max_passes, mco_placement placement, run *state,
                                  mco_mesh *coarse, int *taken, checked_dual *checked) {
  checked_dual d;
  memset(&d, 0, sizeof d);
  mco_result r = checked_dual_reserve(&d, n) ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  *taken = 0;
  if (r == MCO_OK) {
    mco_cluster_progress again;
    memset(&again, 0, sizeof again);
    again.tick = pass_tick;
    again.tick_user = state;
    again.contacts = state->contacts; /* made again: the collapses relabelled the clusters */
    r = mco_cluster_minimize(in, w->cluster, n, max_passes, &again);
  }
  if (r == MCO_OK) r = dual_and_checks(w, n, placement, NULL, NULL, &d, state->report);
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
  mark_clusters_with_faces(w, n, has);
  uint32_t c = 0;
  while (c < n && has[c]) ++c;
  free(has);
  *all = c == n;
  return MCO_OK;
}

/* Rounds of cuts of the handles the growth had to wrap a cluster around. */
enum { MAX_FORCED_CUTS = 8 };

/* Rounds of the minimisation after the collapses (each followed, where
   its dual does not pass, by the repair and the collapses again, as long
   as each round needs fewer collapses than the one before). */
enum { EVEN_ROUNDS = 4 };

/* The repair by splits, then the collapses back to n: *coarse (replaced)
   is the mesh, w->cluster relabelled to its vertices, *made what the
   collapse stage did (its changes' components those of the cleaned input;
   the caller frees made->changes.items). */
static mco_result repair_and_collapse(const mco_cluster_input *in, mco_work *w, uint32_t n,
                                      uint32_t max_passes, mco_placement placement, run *state,
                                      checked_dual *checked, mco_mesh *coarse,
                                      mco_collapse_report *made) {
  mco_coarsen_report *rep = state->report;
  double t0 = mco_seconds();
  double *position = NULL;
  mco_vec_u32 triangles;
  memset(&triangles, 0, sizeof triangles);
  uint32_t count = n;
  rep->stage = "repair";
  mco_result r = repair_by_splits(in, w, n, max_passes, placement, state, checked, &position,
                                  &triangles, &count);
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
  if (r == MCO_OK) rep->stage = "collapse";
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

/* After the collapses (w->cluster relabelled to the n vertices): each
   vertex that stands for clusters placed again on their faces; the others
   keep their position in `coarse`. */
static mco_result place_merged(const mco_work *w, uint32_t n, mco_placement placement,
                               mco_mesh *coarse, mco_coarsen_report *rep) {
  double *position = (double *)mco_alloc_array(3 * (size_t)n + 1, sizeof(double));
  uint8_t *has_faces = (uint8_t *)mco_calloc_array((size_t)n + 1, 1);
  mco_result r = position && has_faces ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  double t0 = mco_seconds();
  if (r == MCO_OK) {
    mark_clusters_with_faces(w, n, has_faces);
    r = place(w, n, placement, NULL, NULL, position);
  }
  if (r == MCO_OK) {
    for (uint32_t v = 0; v < n; ++v)
      if (has_faces[v])
        memcpy(coarse->positions + 3 * (size_t)v, position + 3 * (size_t)v, 3 * sizeof(double));
  }
  rep->seconds_place += mco_seconds() - t0;
  free(position);
  free(has_faces);
  return r;
}

static const mco_coarsen_options default_options;

/* The state the stages hand on: options as used, the cleaned input (until
   the working mesh replaces it), the budget, the working mesh and its
   clusters, the changes of topology, the coarse mesh. */
typedef struct pipeline {
  const mco_coarsen_options *o;
  mco_coarsen_report *rep;
  run state;
  double s, scan_area, adapt, sharp_angle;
  mco_features features;            /* of the working mesh, with sharp_angle > 0 */
  mco_feature_segments_of segments; /* those inside each final cluster */
  double *sharp_penalty;            /* per component of the working mesh */
  uint32_t *sharp_list;             /* the sharp half-edges h < opposite */
  uint32_t n, C, max_passes, relax_rounds, optimize_rounds;
  mco_placement placement;
  mco_mesh clean;
  mco_topology topo;
  double *area, *limit; /* per cleaned component */
  uint8_t *closed;
  uint32_t *budget;
  mco_work w;
  mco_change_list changes;
  mco_cluster_input in;
  mco_mesh coarse;
  /* with keep_face_vertex: per input face, its face in the cleaned mesh
     (then its output vertex) */
  uint32_t *face_map;
  uint32_t input_faces, clean_faces;
  int scale; /* the working coordinates are the input's times 2^scale */
} pipeline;

static void pipeline_free(pipeline *p) {
  mco_cluster_contacts_free(p->state.contacts);
  mco_mesh_free(&p->clean);
  mco_topology_free(&p->topo);
  free(p->area);
  free(p->limit);
  free(p->closed);
  free(p->budget);
  mco_work_free(&p->w);
  mco_features_free(&p->features);
  mco_feature_segments_free(&p->segments);
  free(p->sharp_penalty);
  free(p->sharp_list);
  free(p->changes.items);
  mco_mesh_free(&p->coarse);
  free(p->face_map);
}

/* Options as used (their defaults filled in), or MCO_ERROR_INVALID_ARGUMENT. */
static mco_result stage_options(pipeline *p, const mco_coarsen_options *options) {
  const mco_coarsen_options *o = options ? options : &default_options;
  p->o = o;
  p->s = o->faces_per_cluster > 0 ? o->faces_per_cluster : 8;
  p->max_passes = o->max_passes ? o->max_passes : 200;
  p->relax_rounds = o->relax_rounds == 0 ? 1 : o->relax_rounds < 0 ? 0 : (uint32_t)o->relax_rounds;
  p->optimize_rounds = o->optimize_rounds == 0  ? MCO_DEFAULT_OPTIMIZE_ROUNDS
                       : o->optimize_rounds < 0 ? 0
                                                : (uint32_t)o->optimize_rounds;
  if (o->init > MCO_INIT_HIERARCHICAL || o->placement > MCO_PLACE_QEM || !(p->s <= 1000) ||
      o->relax_rounds > 100 || o->optimize_rounds > 100 ||
      (o->n == 0 && !(o->share > 0 && o->share <= 1)) || o->faces_per_cluster < 0)
    return MCO_ERROR_INVALID_ARGUMENT;
  /* handles whose shortest loop is shorter than X D: a loop around a handle
     meets itself in a disk whose perimeter is as long, of diameter X D / pi
     and so (X / pi)^2 clusters' area */
  double min_handle = o->min_handle == 0 ? 1 : o->min_handle < 0 ? 0 : o->min_handle;
  if (!(min_handle <= 100)) return MCO_ERROR_INVALID_ARGUMENT;
  p->scan_area = (min_handle / MCO_PI) * (min_handle / MCO_PI);
  p->rep->min_handle = min_handle;
  if (!(o->adapt == 0 || (o->adapt >= 1 && o->adapt <= 10))) return MCO_ERROR_INVALID_ARGUMENT;
  p->adapt = p->rep->adapt = o->adapt > 1 ? o->adapt : 1;
  if (!(o->sharp_angle <= 180)) return MCO_ERROR_INVALID_ARGUMENT;
  p->sharp_angle = p->rep->sharp_angle = o->sharp_angle == 0  ? MCO_DEFAULT_SHARP_ANGLE
                                         : o->sharp_angle < 0 ? 0
                                                              : o->sharp_angle;
  p->rep->faces_per_cluster = p->s;
  /* the default placement, by measurement (README, Quality) */
  p->placement = o->placement ? o->placement : MCO_PLACE_SURFACE;
  /* vertex placement keeps the output's vertices on input vertices */
  if (p->placement == MCO_PLACE_VERTEX) p->relax_rounds = 0, p->optimize_rounds = 0;
  p->rep->relax_rounds = p->relax_rounds;
  p->rep->optimize_rounds = p->optimize_rounds;
  return MCO_OK;
}

/* What the report measured on the working coordinates, in the input's. */
static void report_unscaled(mco_coarsen_report *rep, int scale) {
  if (!scale) return;
  mco_mesh_stats *st = &rep->clean.result;
  mco_scale_positions(st->bbox_min, 3, -scale);
  mco_scale_positions(st->bbox_max, 3, -scale);
  st->area = ldexp(st->area, -2 * scale);
  for (uint32_t c = 0; c < rep->clean.component_count; ++c)
    rep->clean.components[c].area = ldexp(rep->clean.components[c].area, -2 * scale);
  rep->energy_initial = ldexp(rep->energy_initial, -4 * scale);
  rep->energy_final = ldexp(rep->energy_final, -4 * scale);
  rep->energy_repaired = ldexp(rep->energy_repaired, -4 * scale);
  for (uint32_t i = 0; rep->energy_per_pass && i < rep->passes; ++i)
    rep->energy_per_pass[i] = ldexp(rep->energy_per_pass[i], -4 * scale);
  for (uint32_t i = 0; i < rep->change_count; ++i)
    mco_scale_positions(rep->changes[i].point, 3, -scale);
  if (rep->clusters.positions)
    mco_scale_positions(rep->clusters.positions, 3 * (size_t)rep->clusters.vertex_count, -scale);
}

/* 0. clean-up, the range and n as a count */
static mco_result stage_clean(pipeline *p, const mco_mesh *input, mco_mesh *owned) {
  mco_coarsen_report *rep = p->rep;
  double t0 = mco_seconds();
  if (cancelled(&p->state, "clean", 0)) return MCO_ERROR_CANCELLED;
  rep->stage = "clean";
  mco_result r = MCO_OK;
  if (p->o->keep_face_vertex) {
    p->input_faces = input->face_count;
    p->face_map = (uint32_t *)mco_alloc_array((size_t)input->face_count + 1, sizeof(uint32_t));
    if (!p->face_map) r = MCO_ERROR_OUT_OF_MEMORY;
  }
  /* far from unit size: a scaled copy (or the owned input scaled) */
  mco_mesh scaled;
  memset(&scaled, 0, sizeof scaled);
  p->scale = r == MCO_OK && input->positions ? mco_working_scale(input) : 0;
  if (p->scale) {
    size_t values = 3 * (size_t)input->vertex_count;
    if (owned) {
      mco_scale_positions(owned->positions, values, p->scale);
    } else {
      scaled = *input;
      scaled.positions = (double *)mco_alloc_array(values + 1, sizeof(double));
      if (!scaled.positions) r = MCO_ERROR_OUT_OF_MEMORY;
      if (r == MCO_OK) {
        memcpy(scaled.positions, input->positions, values * sizeof(double));
        mco_scale_positions(scaled.positions, values, p->scale);
        input = &scaled;
      }
    }
  }
  if (r == MCO_OK)
    r = mco_clean_topology_map(input, &p->o->clean, &p->clean, &rep->clean, &p->topo, p->face_map);
  free(scaled.positions);
  if (owned) mco_mesh_free(owned); /* the cleaned copy is all that is used from here */
  if (r != MCO_OK) return r;
  rep->seconds_clean = mco_seconds() - t0;
  range_of(&rep->clean, &rep->n_min, &rep->n_max);
  uint32_t n = p->o->n;
  if (n == 0) {
    double want = p->o->share * rep->clean.result.referenced_vertices + 0.5;
    n = want >= 4294967295.0 ? MCO_NONE : (uint32_t)want;
  }
  p->n = rep->n_asked = n;
  return MCO_OK;
}

/* 2. the budget per component; components without one are dropped */
static mco_result stage_budget(pipeline *p) {
  mco_coarsen_report *rep = p->rep;
  uint32_t C = p->C = p->topo.component_count;
  rep->stage = "budget";
  p->area = (double *)mco_alloc_array((size_t)C + 1, sizeof(double));
  p->closed = (uint8_t *)mco_alloc_array((size_t)C + 1, 1);
  p->budget = (uint32_t *)mco_alloc_array((size_t)C + 1, sizeof(uint32_t));
  p->limit = (double *)mco_alloc_array((size_t)C + 1, sizeof(double));
  if (!p->area || !p->closed || !p->budget || !p->limit) return MCO_ERROR_OUT_OF_MEMORY;
  if (p->n < rep->n_min || p->n > rep->n_max) return MCO_ERROR_RANGE;
  for (uint32_t c = 0; c < C; ++c) {
    p->area[c] = rep->clean.components[c].area;
    p->closed[c] = rep->clean.components[c].boundary_loops == 0;
  }
  mco_result r = mco_cluster_budget(p->area, p->closed, C, p->n, p->budget);
  if (r == MCO_ERROR_INVALID_ARGUMENT) r = MCO_ERROR_RANGE;
  for (uint32_t c = 0; r == MCO_OK && c < C; ++c) {
    if (p->budget[c]) {
      rep->components_kept++;
      continue;
    }
    uint32_t *d = (uint32_t *)mco_realloc_array(rep->dropped, (size_t)rep->dropped_count + 1,
                                                sizeof(uint32_t));
    if (!d) return MCO_ERROR_OUT_OF_MEMORY;
    rep->dropped = d;
    rep->dropped[rep->dropped_count++] = c;
  }
  rep->components_dropped = rep->dropped_count;
  if (r == MCO_OK && rep->dropped_count)
    r = record_dropped(&p->clean, &p->topo, p->budget, &p->changes);
  return r;
}

/* Boundary loops: the longest of at least 2 D stay, floor(n_c / 3) at most
   (one at least where the budget cannot close the component: 3 clusters);
   the others are capped in the working mesh, which replaces the cleaned
   input. */
static mco_result stage_loops(pipeline *p) {
  mco_vec_u32 halfedges;
  memset(&halfedges, 0, sizeof halfedges);
  mco_boundary_loop *loops = NULL, **by_length = NULL;
  uint32_t loop_count = 0, capped = 0;
  uint32_t *kept = (uint32_t *)mco_calloc_array((size_t)p->C + 1, sizeof(uint32_t));
  mco_result r = kept ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) r = mco_find_loops(&p->clean, &p->topo, &halfedges, &loops, &loop_count);
  if (r == MCO_OK && loop_count) {
    by_length = (mco_boundary_loop **)mco_alloc_array(loop_count, sizeof(mco_boundary_loop *));
    if (!by_length) r = MCO_ERROR_OUT_OF_MEMORY;
  }
  if (r == MCO_OK && loop_count) {
    for (uint32_t i = 0; i < loop_count; ++i) by_length[i] = &loops[i];
    qsort(by_length, loop_count, sizeof *by_length, mco_compare_loops_longest_first);
    for (uint32_t i = 0; i < loop_count; ++i) {
      mco_boundary_loop *loop = by_length[i];
      uint32_t c = loop->component, b = p->budget[c];
      if (!b) continue;
      double D = mco_cluster_diameter(p->area[c], b);
      int room = kept[c] < b / 3;
      if ((loop->length >= 2 * D && room) || (kept[c] == 0 && b < 4)) loop->keep = 1, kept[c]++;
    }
  }
  p->w.changes = &p->changes;
  if (r == MCO_OK && p->face_map) {
    /* the faces' origins are followed from here (mco_work) */
    p->clean_faces = p->clean.face_count;
    p->w.heir = (uint32_t *)mco_alloc_array((size_t)p->clean_faces + 1, sizeof(uint32_t));
    if (!p->w.heir) r = MCO_ERROR_OUT_OF_MEMORY;
    if (r == MCO_OK) memset(p->w.heir, 0xff, sizeof(uint32_t) * p->clean_faces);
  }
  if (r == MCO_OK)
    r = mco_build_work_mesh(&p->clean, &p->topo, p->budget, loops, loop_count, &halfedges, &p->w,
                            &capped);
  p->rep->loops_capped = capped;
  mco_topology_free(&p->topo);
  mco_mesh_free(&p->clean);
  free(loops);
  free(by_length);
  free(halfedges.data);
  free(kept);
  return r;
}

/* Each component's area on the working mesh as it is (caps included) and
   its faces' limit A_c / (s n_c): refinement then makes about s n_c faces
   of a component, however large its caps are against what it had. */
static void refine_limits(pipeline *p) {
  const mco_work *w = &p->w;
  for (uint32_t c = 0; c < p->C; ++c) p->area[c] = 0;
  for (uint32_t f = 0; f < w->mesh.face_count; ++f) {
    const uint32_t *t = w->mesh.indices + 3 * (size_t)f;
    p->area[w->group[f]] += mco_triangle_area(w->mesh.positions + 3 * (size_t)t[0],
                                              w->mesh.positions + 3 * (size_t)t[1],
                                              w->mesh.positions + 3 * (size_t)t[2]);
  }
  for (uint32_t c = 0; c < p->C; ++c)
    p->limit[c] = p->budget[c] ? p->area[c] / (p->s * p->budget[c]) : INFINITY;
}

/* 1. refinement until no face has more than A_c / (s n_c) of area */
static mco_result stage_refine(pipeline *p) {
  mco_coarsen_report *rep = p->rep;
  mco_work *w = &p->w;
  double t0 = mco_seconds();
  rep->stage = "refine";
  if (cancelled(&p->state, "refine", 0.05)) return MCO_ERROR_CANCELLED;
  refine_limits(p);
  mco_result r = mco_refine(&w->mesh, &w->group, &w->origin, p->limit, &rep->refine_rounds);
  rep->refined_faces = w->mesh.face_count;
  rep->seconds_refine = mco_seconds() - t0;
  return r;
}

/* The initial clustering of the working mesh into p->w.cluster, as the
   options ask: hierarchical by default (measured: lower energy, better
   triangles; README), growth from seeds when asked. */
static mco_result initial_clusters(pipeline *p, uint32_t *clusters) {
  mco_work *w = &p->w;
  return p->o->init != MCO_INIT_GROW
             ? mco_cluster_init_hierarchical(&p->in, w->budget, w->cluster, clusters)
             : mco_cluster_init_grow(&p->in, w->budget, p->o->seed, w->cluster, clusters);
}

/* 4. initial clusters, on the working mesh with its thin handles cut (and
   those the growth had to wrap a cluster around), every piece with as many
   faces as clusters at least */
static mco_result stage_init(pipeline *p) {
  mco_coarsen_report *rep = p->rep;
  mco_work *w = &p->w;
  mco_cluster_input *in = &p->in;
  double t0 = mco_seconds();
  rep->stage = "init";
  if (cancelled(&p->state, "init", 0.15)) return MCO_ERROR_CANCELLED;
  mco_vec_u32 forced;
  memset(&forced, 0, sizeof forced);
  int scanned = 0;
  mco_result r = MCO_OK;
  for (uint32_t attempt = 0; r == MCO_OK; ++attempt) {
    mco_topology_free(&w->topo);
    r = mco_topology_build(&w->mesh, &w->topo);
    if (r == MCO_OK) {
      /* each working component carries its cleaned component's budget */
      free(w->budget);
      w->budget =
          (uint32_t *)mco_calloc_array((size_t)w->topo.component_count + 1, sizeof(uint32_t));
      if (!w->budget) r = MCO_ERROR_OUT_OF_MEMORY;
      if (r == MCO_OK) r = split_budgets(w, p->budget, p->C);
      uint64_t sum = 0;
      for (uint32_t c = 0; r == MCO_OK && c < w->topo.component_count; ++c) sum += w->budget[c];
      if (r == MCO_OK && sum != p->n) r = MCO_ERROR_INTERNAL; /* cannot happen */
    }
    if (r == MCO_OK) {
      /* a piece with fewer faces than clusters (faces of no area, which
         refinement by area leaves, or a piece a cut left small): every face
         of its group split until there are enough */
      int refined = 0;
      r = refine_short_pieces(w, p->C, &refined);
      if (r == MCO_OK && refined) continue;
    }
    if (r == MCO_OK) r = face_data(w);
    in->face_count = w->mesh.face_count;
    in->indices = w->mesh.indices;
    in->topology = &w->topo;
    in->weight = w->weight;
    in->centroid = w->centroid;
    in->keep_topology = 1;
    in->threads = p->o->clean.threads;
    in->forced = &forced;
    in->cancel = init_tick;
    in->cancel_user = &p->state;
    forced.size = 0;
    uint32_t clusters = 0;
    if (r == MCO_OK && !scanned && p->scan_area > 0) {
      /* handles too thin for the clusters go first (then the mesh again) */
      uint32_t cut = 0, rounds = 0;
      scanned = 1;
      r = mco_cut_thin_handles(w, in, p->scan_area, &cut);
      if (r == MCO_OK && cut) {
        rep->handles_cut_before += cut;
        refine_limits(p);
        r = mco_refine(&w->mesh, &w->group, &w->origin, p->limit, &rounds);
        continue;
      }
    }
    if (r == MCO_OK) {
      free(w->cluster);
      w->cluster = (uint32_t *)mco_alloc_array((size_t)w->mesh.face_count + 1, sizeof(uint32_t));
      if (!w->cluster) r = MCO_ERROR_OUT_OF_MEMORY;
    }
    if (r == MCO_OK) r = initial_clusters(p, &clusters);
    if (r == MCO_ERROR_INVALID_ARGUMENT) r = MCO_ERROR_INTERNAL; /* enough faces: see above */
    if (r == MCO_OK && clusters != p->n) r = MCO_ERROR_INTERNAL; /* cannot happen */
    if (r != MCO_OK || forced.size == 0 || attempt == MAX_FORCED_CUTS || p->scan_area == 0) break;
    uint32_t cut = 0, rounds = 0;
    r = mco_cut_handles(w, &forced, &cut);
    if (r != MCO_OK || cut == 0) break;
    refine_limits(p);
    r = mco_refine(&w->mesh, &w->group, &w->origin, p->limit, &rounds); /* the caps of the cuts */
    rep->handles_cut_before += cut;
  }
  in->forced = NULL;
  in->cancel = NULL;
  free(forced.data);
  rep->seconds_init += mco_seconds() - t0;
  return r;
}

/* A component whose sharp edges, in cluster diameters, come to more than
   UNRESOLVED_FEATURES per cluster is too coarse for its vertices to follow
   them (they would need most of its vertices): its sharp edges are
   dropped. area: per component. */
static const double UNRESOLVED_FEATURES = 0.4;
static mco_result drop_unresolved_features(const mco_work *w, mco_features *f, const double *area) {
  const mco_mesh *m = &w->mesh;
  uint32_t C = w->topo.component_count;
  double *length = (double *)mco_calloc_array((size_t)C + 1, sizeof(double));
  if (!length) return MCO_ERROR_OUT_OF_MEMORY;
  for (size_t h = 0; h < 3 * (size_t)m->face_count; ++h) {
    uint32_t o = w->topo.opposite[h];
    if (!f->sharp[h] || o == MCO_NONE || o < h) continue;
    length[w->topo.face_component[h / 3]] += mco_halfedge_length(m, h);
  }
  for (uint32_t c = 0; c < C; ++c) {
    uint32_t b = w->budget[c];
    double diameter = mco_cluster_diameter(area[c], b);
    length[c] = b && length[c] > UNRESOLVED_FEATURES * b * diameter ? -1 : 0; /* -1: drop */
  }
  f->sharp_edges = 0;
  for (size_t h = 0; h < 3 * (size_t)m->face_count; ++h) {
    if (!f->sharp[h]) continue;
    if (length[w->topo.face_component[h / 3]] < 0)
      f->sharp[h] = 0;
    else if (w->topo.opposite[h] > h)
      f->sharp_edges++;
  }
  f->corners = 0;
  for (uint32_t f0 = 0; f0 < m->face_count; ++f0)
    if (length[w->topo.face_component[f0]] < 0)
      for (int k = 0; k < 3; ++k) f->corner[m->indices[3 * (size_t)f0 + (size_t)k]] = 0;
  for (uint32_t v = 0; v < m->vertex_count; ++v) f->corners += f->corner[v];
  free(length);
  return MCO_OK;
}

/* The working mesh's sharp edges (chains shorter than half a cluster's
   diameter left out), and the penalty of one between two clusters per unit
   of length: SHARP_PENALTY times a cluster's energy (the normalised second
   moment of a hexagon, 0.0802, times its weight and area) over its
   diameter, per component. */
static const double SHARP_PENALTY = 2;
static const double SHARP_NETWORK = 2, SHARP_WINDOW = 0.5, SHARP_SCALE = 0.5;
static mco_result find_sharp_edges(pipeline *p) {
  mco_work *w = &p->w;
  uint32_t C = w->topo.component_count;
  double *area = (double *)mco_calloc_array(2 * (size_t)C + 1, sizeof(double)), *mass = area + C;
  p->sharp_penalty = (double *)mco_calloc_array((size_t)C + 1, sizeof(double));
  if (!area || !p->sharp_penalty) {
    free(area);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  double total = 0;
  for (uint32_t f = 0; f < w->mesh.face_count; ++f) {
    const uint32_t *t = w->mesh.indices + 3 * (size_t)f;
    double a = mco_triangle_area(w->mesh.positions + 3 * (size_t)t[0],
                                 w->mesh.positions + 3 * (size_t)t[1],
                                 w->mesh.positions + 3 * (size_t)t[2]);
    area[w->topo.face_component[f]] += a;
    mass[w->topo.face_component[f]] += w->weight[f];
    total += a;
  }
  for (uint32_t c = 0; c < C; ++c) {
    uint32_t b = w->budget[c];
    double a = b ? area[c] / b : 0;
    p->sharp_penalty[c] = b ? SHARP_PENALTY * 0.0802 * (mass[c] / b) * sqrt(a) : 0;
  }
  double diameter = mco_cluster_diameter(total, p->n);
  mco_result r = mco_features_find(&w->mesh, &w->topo, p->sharp_angle, SHARP_NETWORK * diameter,
                                   SHARP_WINDOW * diameter, SHARP_SCALE * diameter, &p->features);
  if (r == MCO_OK) r = drop_unresolved_features(w, &p->features, area);
  p->rep->sharp_edges = p->features.sharp_edges;
  p->rep->sharp_corners = p->features.corners;
  free(area);
  if (r == MCO_OK && p->features.sharp_edges) {
    p->sharp_list = (uint32_t *)mco_alloc_array(p->features.sharp_edges + 1, sizeof(uint32_t));
    if (!p->sharp_list) return MCO_ERROR_OUT_OF_MEMORY;
    uint32_t count = 0;
    for (size_t h = 0; h < 3 * (size_t)w->mesh.face_count; ++h)
      if (p->features.sharp[h] && w->topo.opposite[h] != MCO_NONE && w->topo.opposite[h] > h)
        p->sharp_list[count++] = (uint32_t)h;
    p->in.sharp_list = p->sharp_list;
    p->in.sharp_count = count;
    p->in.sharp = p->features.sharp;
    p->in.sharp_penalty = p->sharp_penalty;
    p->in.positions = w->mesh.positions;
  }
  return r;
}

/* 5. the minimisation of the energy */
static mco_result stage_minimise(pipeline *p) {
  mco_coarsen_report *rep = p->rep;
  double t0 = mco_seconds();
  rep->stage = "minimise";
  if (cancelled(&p->state, "minimise", 0.3)) return MCO_ERROR_CANCELLED;
  if (!p->state.contacts && !(p->state.contacts = mco_cluster_contacts_new()))
    return MCO_ERROR_OUT_OF_MEMORY;
  mco_cluster_progress progress;
  memset(&progress, 0, sizeof progress);
  progress.energy_per_pass = (double *)mco_alloc_array(p->max_passes + 1, sizeof(double));
  progress.energy_capacity = p->max_passes;
  if (!progress.energy_per_pass) return MCO_ERROR_OUT_OF_MEMORY;
  progress.tick = pass_tick;
  progress.tick_user = &p->state;
  progress.contacts = p->state.contacts; /* kept for the repairs' minimisations */
  mco_result r = mco_cluster_minimize(&p->in, p->w.cluster, p->n, p->max_passes, &progress);
  rep->energy_initial = progress.energy_initial;
  rep->energy_final = rep->energy_repaired = progress.energy_final;
  rep->energy_per_pass = progress.energy_per_pass; /* the report's now */
  rep->passes = progress.passes;
  rep->moves = progress.moves;
  rep->seconds_minimise += mco_seconds() - t0;
  return r;
}

/* 5b. with --adapt G: face weights whose clusters follow the curvature the
   uniform clusters show (density.c), then the clustering and its
   minimisation again with them */
static mco_result stage_adapt(pipeline *p) {
  if (!(p->adapt > 1)) return MCO_OK;
  mco_coarsen_report *rep = p->rep;
  mco_work *w = &p->w;
  double t0 = mco_seconds();
  rep->stage = "init";
  mco_result r =
      mco_adapt_weights(&w->mesh, &w->topo, w->cluster, p->n, w->budget, p->adapt, w->weight);
  uint32_t clusters = 0;
  if (r == MCO_OK) r = initial_clusters(p, &clusters);
  if (r == MCO_ERROR_INVALID_ARGUMENT || (r == MCO_OK && clusters != p->n))
    r = MCO_ERROR_INTERNAL; /* the same faces and budgets as the first time */
  rep->seconds_init += mco_seconds() - t0;
  if (r != MCO_OK) return r;
  free(rep->energy_per_pass);
  rep->energy_per_pass = NULL;
  return stage_minimise(p);
}

/* 6. the dual; where it is not manifold, clusters are split (repair.c)
   until it is, then collapses bring it back to n vertices; where they
   merged clusters, the minimisation runs again over the n clusters and
   their dual is taken when it passes every check, else the repair and the
   collapses run once more from there (valid either way) */
static mco_result stage_repair(pipeline *p) {
  mco_coarsen_report *rep = p->rep;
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
    r = repair_and_collapse(&p->in, &p->w, p->n, p->max_passes, p->placement, &p->state, &checked,
                            &p->coarse, &made);
    uint32_t merges = made.collapses + made.collapses_folding;
    /* not converging: the rounds would cost as much as the first for nothing */
    if (r == MCO_OK && merges && round < EVEN_ROUNDS && merges < merges_before)
      r = every_vertex_has_faces(&p->w, p->n, &all);
    if (r != MCO_OK || !all) break; /* or vertices the collapse stage made have no cluster */
    merges_before = merges;
    double t1 = mco_seconds();
    r = minimise_merged(&p->in, &p->w, p->n, p->max_passes, p->placement, &p->state, &p->coarse,
                        &taken, &checked);
    rep->seconds_repair += mco_seconds() - t1;
    if (taken) break;
  }
  /* the collapse stage as it made the output (none of its changes of
     topology where the minimised clusters' dual was taken) */
  rep->collapses = made.collapses + made.collapses_folding;
  rep->collapses_folding = made.collapses_folding;
  rep->edge_splits = made.edge_splits;
  if (r == MCO_OK && !taken) {
    rep->necks_cut = made.necks_cut;
    rep->handles_cut_coarse = made.handles_cut;
    rep->holes_closed_coarse = made.holes_closed;
    rep->holes_opened_coarse = made.holes_opened;
    for (uint32_t i = 0; r == MCO_OK && i < made.changes.count; ++i) {
      const mco_topology_change *c = &made.changes.items[i];
      if (!mco_change_add(&p->changes, c->kind, c->point, c->component))
        r = MCO_ERROR_OUT_OF_MEMORY;
    }
  }
  free(made.changes.items);
  checked_dual_free(&checked);
  mco_cluster_contacts_free(p->state.contacts);
  p->state.contacts = NULL;
  return r;
}

/* 7. placement: the merged clusters' vertices placed again (those the
   collapse stage made keep where it put them), relaxed on their clusters'
   faces (README, Quality), apart; small angles flipped away; the output */
static mco_result stage_place(pipeline *p, mco_mesh *output) {
  mco_coarsen_report *rep = p->rep;
  mco_work *w = &p->w;
  rep->stage = "place";
  mco_result r = place_merged(w, p->n, p->placement, &p->coarse, rep);
  double t1 = mco_seconds();
  if (r == MCO_OK && p->relax_rounds) {
    r = mco_relax_on_clusters(&w->mesh, &w->topo, w->cluster, p->n, p->coarse.indices,
                              p->coarse.face_count, p->relax_rounds, p->coarse.positions);
    if (r == MCO_OK)
      r = mco_place_apart(&w->mesh, &w->topo, w->cluster, w->weight, p->n, p->coarse.positions);
  }
  rep->seconds_place += mco_seconds() - t1;
  if (r != MCO_OK) return r;
  *output = p->coarse;
  memset(&p->coarse, 0, sizeof p->coarse);
  rep->n = p->n;
  /* vertices the collapse stage made (copies along a cut, fan centres)
     may sit on another: moved apart */
  r = mco_mesh_positions_apart(output);
  /* triangles with a small angle: their edges flipped where that helps */
  if (r == MCO_OK) r = mco_flip_small_angles(output, &rep->angle_flips);
  /* the sharp edges inside each cluster, for the optimisation */
  if (r == MCO_OK && p->features.sharp_edges)
    r = mco_feature_segments(&w->mesh, &w->topo, &p->features, w->cluster, p->n, &p->segments);
  return r;
}

/* report->face_vertex from p->face_map (taken over): each cleaned face's
   vertex is the cluster of its piece of largest area (the lowest piece on
   a tie), or where a cut removed every piece, its heir's (the chain of
   heirs ends at a face that kept a piece: each was chosen while it still
   had one, and lost it later); each input face's that of its cleaned face. */
static mco_result face_vertices(pipeline *p) {
  const mco_work *w = &p->w;
  const uint32_t C = p->clean_faces;
  uint32_t *vertex = (uint32_t *)mco_alloc_array((size_t)C + 1, sizeof(uint32_t));
  double *largest = (double *)mco_alloc_array((size_t)C + 1, sizeof(double));
  if (!vertex || !largest) {
    free(vertex);
    free(largest);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t c = 0; c < C; ++c) vertex[c] = MCO_NONE, largest[c] = -1;
  for (uint32_t f = 0; f < w->mesh.face_count; ++f) {
    uint32_t c = w->origin[f];
    if (c == MCO_NONE) continue;
    const uint32_t *t = w->mesh.indices + 3 * (size_t)f;
    double a = mco_triangle_area(w->mesh.positions + 3 * (size_t)t[0],
                                 w->mesh.positions + 3 * (size_t)t[1],
                                 w->mesh.positions + 3 * (size_t)t[2]);
    if (a > largest[c]) largest[c] = a, vertex[c] = w->cluster[f];
  }
  for (uint32_t c = 0; c < C; ++c) {
    if (largest[c] >= 0) continue;
    uint32_t x = w->heir[c];
    for (uint32_t steps = 0; x != MCO_NONE && largest[x] < 0 && steps < C; ++steps) x = w->heir[x];
    vertex[c] = x != MCO_NONE && largest[x] >= 0 ? vertex[x] : MCO_NONE;
  }
  for (uint32_t i = 0; i < p->input_faces; ++i)
    if (p->face_map[i] != MCO_NONE) p->face_map[i] = vertex[p->face_map[i]];
  free(vertex);
  free(largest);
  p->rep->face_vertex = p->face_map;
  p->rep->face_vertex_count = p->input_faces;
  p->face_map = NULL;
  return MCO_OK;
}

/* 7. the coarse mesh optimised at fixed n on the working mesh */
static mco_result stage_optimize(pipeline *p, mco_mesh *output) {
  mco_coarsen_report *rep = p->rep;
  rep->stage = "optimize";
  double t0 = mco_seconds();
  int sharp = p->features.sharp_edges && p->segments.start;
  uint32_t on_features[2] = {0, 0};
  mco_result r =
      mco_optimize(output, &p->w.mesh, &p->w.topo, p->w.cluster, sharp ? &p->features : NULL,
                   sharp ? &p->segments : NULL, p->optimize_rounds, optimize_tick, &p->state,
                   &rep->optimize_flips, on_features);
  rep->vertices_on_corners = on_features[1];
  rep->vertices_on_sharp_edges = on_features[0];
  /* two vertices projected onto one point: moved apart */
  if (r == MCO_OK && p->optimize_rounds) r = mco_mesh_positions_apart(output);
  rep->seconds_optimize = mco_seconds() - t0;
  return r;
}

/* What changed: handles cut, holes closed, components lost, counted on the
   kept components of the cleaned input against the output; and the list
   of changes, the clusters, into the report. */
static mco_result stage_report(pipeline *p, const mco_mesh *output) {
  mco_coarsen_report *rep = p->rep;
  mco_component *out_components = NULL;
  uint32_t out_count = 0;
  mco_result r = mco_mesh_components(output, &out_components, &out_count);
  if (r == MCO_OK) {
    int64_t genus_in = 0, genus_out = 0, loops_in = 0, loops_out = 0;
    for (uint32_t c = 0; c < rep->clean.component_count; ++c) {
      if (!p->budget[c]) continue; /* dropped */
      genus_in += rep->clean.components[c].genus;
      loops_in += rep->clean.components[c].boundary_loops;
    }
    for (uint32_t c = 0; c < out_count; ++c) {
      genus_out += out_components[c].genus;
      loops_out += out_components[c].boundary_loops;
    }
    rep->handles_cut = genus_in > genus_out ? (uint32_t)(genus_in - genus_out) : 0;
    rep->holes_closed = loops_in > loops_out ? (uint32_t)(loops_in - loops_out) : 0;
    rep->components_dropped =
        rep->dropped_count +
        (rep->components_kept > out_count ? rep->components_kept - out_count : 0);
    rep->output_components = out_count;
  }
  free(out_components);
  if (r == MCO_OK && p->face_map) r = face_vertices(p);
  if (r == MCO_OK && p->o->keep_clusters) {
    rep->clusters = p->w.mesh;
    rep->face_cluster = p->w.cluster;
    memset(&p->w.mesh, 0, sizeof p->w.mesh);
    p->w.cluster = NULL;
  }
  if (r == MCO_OK) {
    rep->changes = p->changes.items;
    rep->change_count = p->changes.count;
    p->changes.items = NULL;
  }
  return r;
}

/* mco_coarsen, and with `owned` (the input) that mesh freed once cleaned. */
static mco_result coarsen(const mco_mesh *input, mco_mesh *owned,
                          const mco_coarsen_options *options, mco_mesh *output,
                          mco_coarsen_report *report) {
  mco_coarsen_report local;
  mco_coarsen_report *rep = report ? report : &local;
  memset(rep, 0, sizeof *rep);
  if (!input || !output) return MCO_ERROR_INVALID_ARGUMENT;
  memset(output, 0, sizeof *output);
  pipeline p;
  memset(&p, 0, sizeof p);
  p.rep = rep;
  mco_result r = stage_options(&p, options);
  run state = {p.o, rep, mco_seconds(), "minimise", 0.3, 0.8, NULL};
  p.state = state;
  if (r == MCO_OK) r = stage_clean(&p, input, owned);
  if (r == MCO_OK) r = stage_budget(&p);
  if (r == MCO_OK) r = stage_loops(&p);
  if (r == MCO_OK) r = stage_refine(&p);
  if (r == MCO_OK) r = stage_init(&p);
  if (r == MCO_OK && p.sharp_angle > 0) r = find_sharp_edges(&p);
  if (r == MCO_OK) r = stage_minimise(&p);
  if (r == MCO_OK) r = stage_adapt(&p);
  if (r == MCO_OK) r = stage_repair(&p);
  if (r == MCO_OK) r = stage_place(&p, output);
  if (r == MCO_OK) r = stage_optimize(&p, output);
  if (r == MCO_OK) r = stage_report(&p, output);
  if (r == MCO_OK && p.scale)
    mco_scale_positions(output->positions, 3 * (size_t)output->vertex_count, -p.scale);
  report_unscaled(rep, p.scale);
  pipeline_free(&p);
  if (r != MCO_OK) {
    mco_mesh_free(output);
    /* keep what tells why: the clean-up, the range and the stage */
    uint32_t n_min = rep->n_min, n_max = rep->n_max, n_asked = rep->n_asked;
    const char *stage = rep->stage;
    mco_clean_report clean_report = rep->clean;
    memset(&rep->clean, 0, sizeof rep->clean);
    mco_coarsen_report_free(rep);
    rep->clean = clean_report;
    rep->n_min = n_min, rep->n_max = n_max, rep->n_asked = n_asked, rep->stage = stage;
  }
  if (!report) mco_coarsen_report_free(&local);
  return r;
}

mco_result mco_coarsen(const mco_mesh *input, const mco_coarsen_options *options, mco_mesh *output,
                       mco_coarsen_report *report) {
  return coarsen(input, NULL, options, output, report);
}

mco_result mco_coarsen_consume(mco_mesh *input, const mco_coarsen_options *options,
                               mco_mesh *output, mco_coarsen_report *report) {
  mco_result r = coarsen(input, input, options, output, report);
  mco_mesh_free(input);
  return r;
}
