/*
 * The dual made a manifold of exactly n vertices (docs/method.md section 6,
 * "Repairs by splitting" to "Evening out after the collapses"): every
 * cluster the checks (checks.c) mark split in two (split.c) and the
 * minimisation run again around the splits, round after round, only the
 * clusters a round touched placed and checked again, until the dual passes
 * (ACVD, Valette, Chassery and Prost 2008, also splits the clusters of a
 * non-manifold dual, but stops above n); then the edge collapses back to n
 * (collapse.c, under the link condition of Dey, Edelsbrunner, Guha and
 * Nekhayev 1999), and where they merged clusters, the minimisation again
 * and its dual taken where it passes, checked again only where the merges
 * and the minimisation changed clusters.
 */
#include "coarsen/stages.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
  /* after a relabelling (checked_dual_relabel), until the next check: the
     clusters that merged, and those whose dual defects to look at again */
  uint8_t *merged, *stale;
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
  free(d->merged);
  free(d->stale);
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
  for (uint32_t c = 0; previous && d->stale && c < clusters; ++c) d->dirty[c] |= d->stale[c];
  free(d->stale);
  d->stale = NULL;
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

#ifdef MCO_CHECK_INCREMENTAL
/* In a build for the tests (-DMCO_CHECK_INCREMENTAL=ON): the incremental
   check d against one from nothing of the same clusters, placement,
   triangles and every mark; MCO_ERROR_INTERNAL (a bug) where they differ. */
static mco_result check_against_full(const mco_work *w, uint32_t n, mco_placement placement,
                                     const checked_dual *d) {
  checked_dual e;
  memset(&e, 0, sizeof e);
  mco_coarsen_report scratch;
  memset(&scratch, 0, sizeof scratch);
  mco_result r = checked_dual_reserve(&e, n) ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) r = dual_and_checks(w, n, placement, NULL, NULL, &e, &scratch);
  if (r == MCO_OK && (e.bad_count != d->bad_count || e.triangles.size != d->triangles.size ||
                      (e.triangles.size && memcmp(e.triangles.data, d->triangles.data,
                                                  sizeof(uint32_t) * e.triangles.size)) ||
                      memcmp(e.position, d->position, 3 * sizeof(double) * n) ||
                      memcmp(e.bad, d->bad, n) || memcmp(e.cluster_bad, d->cluster_bad, n) ||
                      memcmp(e.dual_bad, d->dual_bad, n) || memcmp(e.skipped, d->skipped, n)))
    r = MCO_ERROR_INTERNAL;
  checked_dual_free(&e);
  return r;
}
#endif

/* recheck[c] = 1 for every cluster that has a face whose cluster changed
   from `previous` (under its old label or its new one) or was one of
   those `merged` marks (optional), or a face beside one: those whose own
   defects may have changed. */
static void mark_recheck(const mco_work *w, const uint32_t *previous, uint32_t clusters,
                         const uint8_t *merged, uint8_t *recheck) {
  memset(recheck, 0, clusters);
  for (uint32_t f = 0; f < w->mesh.face_count; ++f) {
    uint32_t c = w->cluster[f], p = previous[f];
    if (c == p && !(merged && p < clusters && merged[p])) continue;
    if (c < clusters) recheck[c] = 1;
    if (p < clusters) recheck[p] = 1;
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
      if (round > 0) mark_recheck(w, previous, clusters, NULL, recheck);
      r = dual_and_checks(w, clusters, job->placement, round > 0 ? previous : NULL,
                          round > 0 ? recheck : NULL, &d, job->rep);
#ifdef MCO_CHECK_INCREMENTAL
      if (r == MCO_OK && round > 0) r = check_against_full(w, clusters, job->placement, &d);
#endif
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
  d.position = NULL;
  memset(&d.triangles, 0, sizeof d.triangles);
  checked_dual_free(checked);
  if (r == MCO_OK)
    *checked = d; /* the checks of these clusters, for the collapses' relabelling */
  else
    checked_dual_free(&d);
  free(recheck);
  free(active);
  free(previous);
  *count = clusters;
  return r;
}

/* What `d` checked, for the clusters relabelled by map (each of its
   clusters c is now map[c] of n): each cluster's own placement and
   defects kept where one cluster alone went to its label, the dual's
   cache made to follow; those that merged marked in d->merged, to be
   placed and checked again. Where it cannot follow (a cluster dropped), d
   is emptied and the next check is a full one. */
static mco_result checked_dual_relabel(checked_dual *d, const mco_work *w, const uint32_t *map,
                                       uint32_t n) {
  uint32_t old = d->clusters;
  int follow = old > 0 && d->cache && d->raw;
  for (uint32_t c = 0; follow && c < old; ++c) follow = map[c] < n;
  if (!follow) {
    checked_dual_free(d);
    return MCO_OK;
  }
  uint32_t *sources = (uint32_t *)mco_calloc_array((size_t)n + 1, sizeof(uint32_t));
  double *raw = (double *)mco_calloc_array(3 * (size_t)n + 1, sizeof(double));
  uint8_t *cluster_bad = (uint8_t *)mco_calloc_array((size_t)n + 1, 1);
  uint8_t *dual_bad = (uint8_t *)mco_calloc_array((size_t)n + 1, 1);
  free(d->merged);
  free(d->stale);
  d->merged = (uint8_t *)mco_calloc_array((size_t)n + 1, 1);
  d->stale = (uint8_t *)mco_calloc_array((size_t)n + 1, 1);
  mco_result r = sources && raw && cluster_bad && dual_bad && d->merged && d->stale
                     ? MCO_OK
                     : MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t c = 0; r == MCO_OK && c < old; ++c) sources[map[c]]++;
  for (uint32_t x = 0; r == MCO_OK && x < n; ++x) d->merged[x] = sources[x] != 1;
  for (uint32_t c = 0; r == MCO_OK && c < old; ++c) {
    uint32_t x = map[c];
    if (d->merged[x]) continue;
    memcpy(raw + 3 * (size_t)x, d->raw + 3 * (size_t)c, 3 * sizeof(double));
    cluster_bad[x] = d->cluster_bad[c];
    dual_bad[x] = d->dual_bad[c];
  }
  if (r == MCO_OK)
    r = mco_dual_cache_relabel(d->cache, &w->mesh, &w->topo, w->cluster, map, n, d->merged,
                               d->stale);
  if (r == MCO_OK) {
    free(d->raw), free(d->cluster_bad), free(d->dual_bad);
    d->raw = raw, d->cluster_bad = cluster_bad, d->dual_bad = dual_bad;
    raw = NULL, cluster_bad = dual_bad = NULL;
    d->clusters = n;
    if (!checked_dual_reserve(d, n)) r = MCO_ERROR_OUT_OF_MEMORY;
  }
  free(sources);
  free(raw);
  free(cluster_bad);
  free(dual_bad);
  if (r != MCO_OK) checked_dual_free(d);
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
  if (r == MCO_OK) r = checked_dual_relabel(checked, w, vertex_map, n);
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
   start from. `checked`: on entry what the repair checked, relabelled
   (checked_dual_relabel), so that only the clusters the minimisation and
   the merges changed are checked again (else all); on return the dual
   and checks of the minimised clustering. */
static mco_result minimise_merged(const repair_job *job, mco_mesh *coarse, int *taken,
                                  checked_dual *checked) {
  mco_work *w = job->w;
  const uint32_t n = job->n;
  checked_dual d = *checked;
  memset(checked, 0, sizeof *checked);
  *taken = 0;
  int follow = d.clusters == n && d.merged;
  if (!follow) checked_dual_free(&d);
  uint32_t *previous = NULL;
  uint8_t *recheck = NULL;
  if (follow) {
    previous = (uint32_t *)mco_alloc_array((size_t)w->mesh.face_count + 1, sizeof(uint32_t));
    recheck = (uint8_t *)mco_alloc_array((size_t)n + 1, 1);
    if (previous) memcpy(previous, w->cluster, sizeof(uint32_t) * w->mesh.face_count);
  }
  mco_result r = mco_stage_start(job->repair) ? MCO_ERROR_CANCELLED : MCO_OK;
  if (r == MCO_OK && (!checked_dual_reserve(&d, n) || (follow && (!previous || !recheck))))
    r = MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    mco_cluster_progress again;
    memset(&again, 0, sizeof again);
    again.tick = mco_stage_pass;
    again.tick_user = job->repair;
    again.contacts = job->contacts; /* made again: the collapses relabelled the clusters */
    r = mco_cluster_minimize(job->in, w->cluster, n, job->max_passes, &again);
  }
  if (r == MCO_OK && follow) mark_recheck(w, previous, n, d.merged, recheck);
  free(d.merged);
  d.merged = NULL;
  if (r == MCO_OK) r = dual_and_checks(w, n, job->placement, previous, recheck, &d, job->rep);
#ifdef MCO_CHECK_INCREMENTAL
  if (r == MCO_OK && follow) r = check_against_full(w, n, job->placement, &d);
#endif
  free(previous);
  free(recheck);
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
    /* the progress: each round in half of what the rounds before left of
       the stage, its collapses from 60% of its part on */
    double from = 1 - ldexp(1, -(int)round), to = 1 - ldexp(1, -(int)round - 1);
    mco_stage_progress repair_part = mco_stage_part(repair, from, to),
                       collapse_part = mco_stage_part(collapse, from + 0.6 * (to - from), to);
    job.repair = &repair_part;
    job.collapse = &collapse_part;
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
