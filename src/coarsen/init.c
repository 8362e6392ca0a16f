/*
 * The initial clusterings (docs/method.md section 4), n_c connected clusters
 * in each component c, deterministic:
 * - hierarchical face clustering (the default; Garland, Willmott and
 *   Heckbert, "Hierarchical face clustering on polygonal surfaces", 2001,
 *   with Ward's cost as the paper proposes): every face a cluster, the
 *   adjacent pair of least cost merged until each component has its budget,
 *   in two levels (patches within chunks of nearby faces, on threads, then
 *   the patches);
 * - regions grown from seeds spread by area, nearest first, each staying a
 *   disk (moves.h), the faces left over handed to a neighbour (ACVD, after
 *   Valette and Chassery 2004, also starts from regions grown from seeds).
 * And the clusterings' input: each face's weight and centroid.
 */
#include "coarsen/moves.h"
#include "coarsen/stages.h"

#include <stdlib.h>
#include <string.h>

/* ---- the clusterings' input ---- */

mco_result mco_cluster_input_make(mco_work *w, int threads, mco_cluster_input *in) {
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
  in->face_count = F;
  in->indices = m->indices;
  in->topology = &w->topo;
  in->weight = w->weight;
  in->centroid = w->centroid;
  in->keep_topology = 1;
  in->threads = threads;
  return MCO_OK;
}

/* ---- growth from seeds ---- */

/* 1 when face f (of no cluster) may join cluster q: q stays a disk and
   holds one stretch of input boundary at most; *delta gets the change of
   q's stretches. */
static int joins_cleanly(const mco_cluster_input *in, const uint32_t *cluster, const uint32_t *runs,
                         uint32_t f, uint32_t q, int *delta) {
  if (!mco_meets_along_one_arc(in, cluster, f, q, 0)) return 0;
  int dp;
  mco_runs_change(in, cluster, f, MCO_NONE, q, &dp, delta);
  return !(*delta > 0 && (int64_t)runs[q] + *delta > 1);
}

/* Faces that no region could take as a disk (around a handle or a hole,
   or where regions met badly): each joins a neighbouring cluster, one that
   meets it along one arc where there is one, the nearest by centroid among
   those (then among all neighbours, should none), until none is left. */
static mco_result assign_leftovers(const mco_cluster_input *in, const uint32_t *budget,
                                   uint32_t *face_cluster, mco_contacts *ct) {
  const mco_topology *t = in->topology;
  mco_vec_u32 left;
  memset(&left, 0, sizeof left);
  /* without budgets: the components that hold a cluster at all */
  uint8_t *held = NULL;
  if (!budget) {
    held = (uint8_t *)mco_calloc_array((size_t)t->component_count + 1, 1);
    if (!held) return MCO_ERROR_OUT_OF_MEMORY;
    for (uint32_t f = 0; f < in->face_count; ++f)
      if (face_cluster[f] != MCO_NONE) held[t->face_component[f]] = 1;
  }
  for (uint32_t f = 0; f < in->face_count; ++f) {
    if (face_cluster[f] != MCO_NONE) continue;
    if (budget ? budget[t->face_component[f]] == 0 : !held[t->face_component[f]]) continue;
    if (!mco_vec_u32_grow(&left, 1)) {
      free(left.data);
      free(held);
      return MCO_ERROR_OUT_OF_MEMORY;
    }
    left.data[left.size++] = f;
  }
  free(held);
  mco_result r = MCO_OK;
  uint32_t *runs = ct ? ct->runs : NULL;
  /* force 0: a join that keeps every pair of clusters to one stretch; 1:
     one that keeps the cluster a disk; 2: any (recorded as forced) */
  int force = 0;
  while (left.size) {
    size_t kept = 0, taken = 0;
    for (size_t i = 0; i < left.size; ++i) {
      uint32_t f = left.data[i], best = MCO_NONE;
      double best_d = 0;
      for (uint32_t j = 0; j < 3; ++j) {
        uint32_t o = t->opposite[3 * (size_t)f + j];
        if (o == MCO_NONE) continue;
        uint32_t q = face_cluster[o / 3];
        if (q == MCO_NONE) continue;
        int delta = 0;
        if (force < 2 && in->keep_topology && !joins_cleanly(in, face_cluster, runs, f, q, &delta))
          continue;
        if (force < 1 && ct && !mco_contacts_join(in, face_cluster, ct, f, q, 1, 0)) continue;
        double d = mco_distance2(in->centroid + 3 * (size_t)f, in->centroid + 3 * (size_t)(o / 3));
        if (best == MCO_NONE || d < best_d) best = q, best_d = d;
      }
      if (best == MCO_NONE) {
        left.data[kept++] = f;
      } else {
        if (ct && mco_contacts_join(in, face_cluster, ct, f, best, 0, 1) < 0) {
          r = MCO_ERROR_OUT_OF_MEMORY;
          break;
        }
        face_cluster[f] = best;
        ++taken;
        if (force == 2 && in->forced && mco_vec_u32_grow(in->forced, 1))
          in->forced->data[in->forced->size++] = f;
        force = 0; /* one face forced at a time: it may let others join cleanly */
      }
    }
    if (r != MCO_OK) break;
    left.size = kept;
    if (taken == 0 && force == 2) break; /* cannot happen: every component has seeds */
    if (taken == 0) ++force; /* no face could join cleanly: let the next one join anyway */
  }
  if (r == MCO_OK && left.size) r = MCO_ERROR_INVALID_ARGUMENT;
  free(left.data);
  return r;
}

/* Grows the regions whose seeds are in the heap, all together, nearest
   first (Dijkstra over the dual graph, by centroid distance) over the faces
   of no cluster: a face joins the first region to reach it from a neighbour
   (every region stays connected), and with keep_topology only when the
   region meets it along one arc (it stays a disk; a face refused now is
   offered again by the region's next faces). */
static mco_result grow_regions(const mco_cluster_input *in, uint32_t *face_cluster, mco_heap *h,
                               mco_contacts *ct) {
  const mco_topology *t = in->topology;
  uint8_t *done = (uint8_t *)mco_calloc_array((size_t)in->face_count + 1, 1);
  mco_result r = done ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  uint32_t *runs = ct ? ct->runs : NULL;
  while (r == MCO_OK && h->size) {
    mco_heap_item item = mco_heap_pop(h);
    uint32_t f = item.a;
    if (done[f]) continue;
    if (face_cluster[f] == MCO_NONE) {
      int delta = 0;
      if (in->keep_topology) {
        if (!joins_cleanly(in, face_cluster, runs, f, item.b, &delta)) continue;
        int joined = mco_contacts_join(in, face_cluster, ct, f, item.b, 1, 1);
        if (joined < 0) {
          r = MCO_ERROR_OUT_OF_MEMORY;
          break;
        }
        if (!joined) continue;
      }
      face_cluster[f] = item.b;
    }
    if (face_cluster[f] != item.b) continue;
    done[f] = 1;
    for (uint32_t j = 0; j < 3; ++j) {
      uint32_t o = t->opposite[3 * (size_t)f + j];
      if (o == MCO_NONE) continue;
      uint32_t g = o / 3;
      if (face_cluster[g] != MCO_NONE) continue;
      mco_heap_item push = {item.key + sqrt(mco_distance2(in->centroid + 3 * (size_t)f,
                                                          in->centroid + 3 * (size_t)g)),
                            g, item.b};
      if (!mco_heap_push(h, push)) r = MCO_ERROR_OUT_OF_MEMORY;
    }
  }
  free(done);
  return r;
}

/* grow_regions, then assign_leftovers (budget: as there), over one table
   of contacts built here when topology is kept. */
static mco_result grow_and_finish(const mco_cluster_input *in, const uint32_t *budget,
                                  uint32_t *face_cluster, uint32_t cluster_count, mco_heap *h) {
  mco_contacts table, *ct = in->keep_topology ? &table : NULL;
  memset(&table, 0, sizeof table);
  mco_result r = ct ? mco_contacts_build(in, face_cluster, cluster_count, ct) : MCO_OK;
  if (r == MCO_OK) r = grow_regions(in, face_cluster, h, ct);
  if (r == MCO_OK) r = assign_leftovers(in, budget, face_cluster, ct);
  if (ct) mco_contacts_free(ct);
  return r;
}

mco_result mco_cluster_init_grow(const mco_cluster_input *in, const uint32_t *budget, uint64_t seed,
                                 uint32_t *face_cluster, uint32_t *cluster_count) {
  const uint32_t F = in->face_count;
  const mco_topology *t = in->topology;
  /* faces of each component in order; seeds at weight quantiles of a seeded
     random order, so that they spread over the component */
  uint32_t C = t->component_count;
  uint32_t *start = (uint32_t *)mco_calloc_array((size_t)C + 2, sizeof(uint32_t));
  uint32_t *faces = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  uint64_t *keys = (uint64_t *)mco_alloc_array((size_t)F + 1, sizeof(uint64_t));
  mco_heap h;
  memset(&h, 0, sizeof h);
  if (!start || !faces || !keys) {
    free(start);
    free(faces);
    free(keys);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t f = 0; f < F; ++f) start[t->face_component[f] + 1]++;
  for (uint32_t c = 0; c < C; ++c) start[c + 1] += start[c];
  for (uint32_t f = 0; f < F; ++f)
    keys[f] = ((uint64_t)t->face_component[f] << 32) | (mco_splitmix64(seed ^ f) >> 32);
  /* order faces by (component, random key): counting by component, then sort each range */
  uint32_t *cursor = (uint32_t *)mco_alloc_array((size_t)C + 1, sizeof(uint32_t));
  if (!cursor) {
    free(start);
    free(faces);
    free(keys);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  memcpy(cursor, start, sizeof(uint32_t) * C);
  for (uint32_t f = 0; f < F; ++f) faces[cursor[t->face_component[f]]++] = f;
  free(cursor);
  for (uint32_t c = 0; c < C; ++c) {
    /* insertion-free: sort the range by key with a simple merge via qsort on pairs */
    uint32_t b = start[c], e = start[c + 1];
    for (uint32_t i = b + 1; i < e && e - b <= 64; ++i) {
      uint32_t x = faces[i], j = i;
      while (j > b && (keys[faces[j - 1]] & 0xffffffffu) > (keys[x] & 0xffffffffu))
        faces[j] = faces[j - 1], --j;
      faces[j] = x;
    }
    if (e - b > 64) {
      /* a shuffle is enough for larger components (Fisher-Yates, seeded) */
      for (uint32_t i = e - 1; i > b; --i) {
        uint32_t j = b + (uint32_t)(mco_splitmix64(seed + i) % (uint64_t)(i - b + 1));
        uint32_t x = faces[i];
        faces[i] = faces[j];
        faces[j] = x;
      }
    }
  }
  free(keys);
  memset(face_cluster, 0xff, sizeof(uint32_t) * F);
  uint32_t next = 0;
  mco_result r = MCO_OK;
  for (uint32_t c = 0; c < C && r == MCO_OK; ++c) {
    uint32_t b = start[c], e = start[c + 1], n = budget[c];
    if (n == 0) continue; /* dropped component */
    if (n > e - b) {
      r = MCO_ERROR_INVALID_ARGUMENT; /* more clusters than faces: refine first */
      break;
    }
    double total = 0;
    for (uint32_t i = b; i < e; ++i) total += in->weight[faces[i]];
    /* seed k: the face where the shuffled cumulative weight passes (k + 1/2) / n */
    double acc = 0;
    uint32_t k = 0;
    for (uint32_t i = b; i < e && k < n; ++i) {
      acc += in->weight[faces[i]];
      /* take a face when it crosses the quantile, or when the faces left are
         exactly the seeds still needed */
      if (acc >= total * ((double)k + 0.5) / n || e - i <= n - k) {
        uint32_t f = faces[i];
        face_cluster[f] = next + k;
        mco_heap_item item = {0.0, f, next + k};
        if (!mco_heap_push(&h, item)) r = MCO_ERROR_OUT_OF_MEMORY;
        ++k;
      }
    }
    next += n;
  }
  if (r == MCO_OK) r = grow_and_finish(in, budget, face_cluster, next, &h);
  free(h.items);
  free(start);
  free(faces);
  if (r != MCO_OK) return r;
  *cluster_count = next;
  return MCO_OK;
}

/* ---- hierarchical face clustering (Garland, Willmott, Heckbert 2001) ----

   Greedy merging of the adjacent pair of least Ward cost, in two levels so
   that the work stays in
   the cache and runs on threads: the faces are put in Morton order of their
   centroids and cut into chunks of HFC_CHUNK; within each chunk, on its own,
   pairs merge while the merged cluster weighs at most an eighth of its
   component's weight per cluster (a quarter measured the same speed with
   slightly worse distances), each chunk keeping its share of each
   component's budget; then all the patches together, adjacent pairs of patches in one
   heap, merge until each component has its budget. Everything is indexed by
   the faces' Morton positions. */

#define HFC_CHUNK 4096u

static double ward_cost(const double *w, const double *s, uint32_t a, uint32_t b) {
  const double *sa = s + 3 * (size_t)a, *sb = s + 3 * (size_t)b;
  double za[3] = {sa[0] / w[a], sa[1] / w[a], sa[2] / w[a]},
         zb[3] = {sb[0] / w[b], sb[1] / w[b], sb[2] / w[b]};
  return w[a] * w[b] / (w[a] + w[b]) * mco_distance2(za, zb);
}

typedef struct hfc_state {
  uint32_t F, C;
  const uint32_t *budget, *faces; /* per component: its clusters, its faces */
  const uint32_t *nb;             /* 3 per position: the positions across its edges (MCO_NONE) */
  const uint32_t *component;      /* per position; MCO_NONE where its component has no budget */
  const double *cap;              /* per component: the heaviest cluster of the first level */
  uint32_t *parent;               /* union-find over positions; a root is its cluster's lowest */
  double *w, *s;                  /* per root: weight, and weight times centroid */
  mco_result *part_result;
} hfc_state;

static void hfc_merge(hfc_state *h, uint32_t a, uint32_t b) {
  uint32_t root = a < b ? a : b, other = a < b ? b : a;
  h->parent[other] = root;
  h->w[root] += h->w[other];
  for (int k = 0; k < 3; ++k)
    h->s[3 * (size_t)root + (size_t)k] += h->s[3 * (size_t)other + (size_t)k];
}

/* Pops q until the cheapest current pair of clusters that admit() takes:
   1 with its roots in *a, *b, 0 when q is empty (or out of memory: *r).
   Entries of merged clusters and those admit() refuses are dropped (for
   good: clusters only grow); an entry whose clusters have grown goes back
   at its current cost, which is higher (Ward's cost is reducible, so the
   cheapest current pair is still found). */
static int hfc_next_pair(mco_heap *q, hfc_state *h,
                         int (*admit)(const void *ctx, uint32_t a, uint32_t b), const void *ctx,
                         uint32_t *a, uint32_t *b, mco_result *r) {
  while (q->size) {
    mco_heap_item item = mco_heap_pop(q);
    *a = mco_uf_find(h->parent, item.a), *b = mco_uf_find(h->parent, item.b);
    if (*a == *b || !admit(ctx, *a, *b)) continue;
    double cost = ward_cost(h->w, h->s, *a, *b);
    if (cost <= item.key) return 1;
    item.key = cost;
    if (!mco_heap_push(q, item)) {
      *r = MCO_ERROR_OUT_OF_MEMORY;
      return 0;
    }
  }
  return 0;
}

/* What the first level lets merge: within a chunk's share of the budget
   and the weight cap. */
typedef struct chunk_rule {
  const hfc_state *h;
  const uint32_t *merges;
} chunk_rule;

static int chunk_admits(const void *ctx, uint32_t a, uint32_t b) {
  const chunk_rule *c = (const chunk_rule *)ctx;
  uint32_t k = c->h->component[a];
  return c->merges[k] > 0 && c->h->w[a] + c->h->w[b] <= c->h->cap[k];
}

/* What the second level lets merge: a component above its budget. */
typedef struct budget_rule {
  const uint32_t *component, *left, *budget;
} budget_rule;

static int budget_admits(const void *ctx, uint32_t a, uint32_t b) {
  const budget_rule *c = (const budget_rule *)ctx;
  (void)b;
  uint32_t k = c->component[a];
  return c->left[k] > c->budget[k];
}

/* The first level on the chunks part, part + parts, ...: each chunk alone.
   A chunk holding n of the F faces of a component of budget b keeps at
   least ceil(n b / F) of its clusters there (merges[] counts down what is
   left), so that no component falls below its budget. */
static void hfc_chunks(void *ctx, int part, int parts) {
  hfc_state *h = (hfc_state *)ctx;
  mco_heap q;
  memset(&q, 0, sizeof q);
  uint32_t *merges = (uint32_t *)mco_alloc_array((size_t)h->C + 1, sizeof(uint32_t));
  uint32_t *stamp = (uint32_t *)mco_calloc_array((size_t)h->C + 1, sizeof(uint32_t));
  mco_result r = merges && stamp ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  uint32_t chunks = (h->F + HFC_CHUNK - 1) / HFC_CHUNK;
  for (uint32_t c = (uint32_t)part; r == MCO_OK && c < chunks; c += (uint32_t)parts) {
    uint32_t begin = c * HFC_CHUNK, end = h->F - begin < HFC_CHUNK ? h->F : begin + HFC_CHUNK;
    uint32_t counting = 2 * c + 1, counted = 2 * c + 2;
    for (uint32_t p = begin; p < end; ++p) {
      uint32_t k = h->component[p];
      if (k == MCO_NONE) continue;
      if (stamp[k] != counting) stamp[k] = counting, merges[k] = 0;
      merges[k]++;
    }
    for (uint32_t p = begin; p < end; ++p) {
      uint32_t k = h->component[p];
      if (k == MCO_NONE || stamp[k] != counting) continue;
      uint64_t keep = ((uint64_t)merges[k] * h->budget[k] + h->faces[k] - 1) / h->faces[k];
      merges[k] -= (uint32_t)keep;
      stamp[k] = counted;
    }
    q.size = 0;
    for (uint32_t p = begin; r == MCO_OK && p < end; ++p) {
      if (h->component[p] == MCO_NONE) continue;
      for (int k = 0; k < 3; ++k) {
        uint32_t o = h->nb[3 * (size_t)p + (size_t)k];
        if (o == MCO_NONE || o <= p || o >= end) continue;
        mco_heap_item item = {ward_cost(h->w, h->s, p, o), p, o};
        if (!mco_heap_push(&q, item)) r = MCO_ERROR_OUT_OF_MEMORY;
      }
    }
    chunk_rule rule = {h, merges};
    uint32_t a, b;
    while (r == MCO_OK && hfc_next_pair(&q, h, chunk_admits, &rule, &a, &b, &r)) {
      merges[h->component[a]]--;
      hfc_merge(h, a, b);
    }
  }
  free(q.items);
  free(merges);
  free(stamp);
  h->part_result[part] = r;
}

/* Positions in Morton order of the centroids on a grid of 1024 cells an
   axis, ties by face (records of one word: code, face); 0 when out of
   memory. */
static int morton_order(const mco_cluster_input *in, uint32_t *order) {
  const uint32_t F = in->face_count;
  uint64_t *rec = (uint64_t *)mco_alloc_array((size_t)F + 1, sizeof(uint64_t));
  if (!rec) return 0;
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (uint32_t f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) {
      double x = in->centroid[3 * (size_t)f + (size_t)k];
      if (x < lo[k]) lo[k] = x;
      if (x > hi[k]) hi[k] = x;
    }
  double extent = 0;
  for (int k = 0; k < 3; ++k)
    if (hi[k] - lo[k] > extent) extent = hi[k] - lo[k];
  for (uint32_t f = 0; f < F; ++f)
    rec[f] = mco_morton_code(in->centroid + 3 * (size_t)f, lo, extent) << 32 | f;
  int ok = mco_radix_sort(rec, F, 1, 0);
  for (uint32_t p = 0; ok && p < F; ++p) order[p] = (uint32_t)rec[p];
  free(rec);
  return ok;
}

/* What the hierarchical clustering works on, by position (a face's place
   in Morton order) in the first level, by patch in the second. */
/* The share of the clustering's work done after its steps, for the
   progress (the dragon's: the positions 16%, the first level 40%, the
   patches' pairs 9%, the second level the rest). */
#define HFC_POSITIONS_DONE 0.16
#define HFC_FIRST_DONE 0.56
#define HFC_PAIRS_DONE 0.65

typedef struct hfc_arrays {
  uint32_t *nb;           /* 3 per position: the positions across its edges (MCO_NONE) */
  uint32_t *component;    /* per position, then per patch: MCO_NONE where it has no budget */
  uint32_t *parent;       /* per position: the first level's union-find, then its patch */
  double *w, *s;          /* per position, then per patch: weight, and weight times centroid */
  double *cap;            /* per component: the heaviest cluster of the first level */
  uint32_t *faces, *left; /* per component: its faces; its clusters left */
  uint32_t *patch_parent; /* per patch: the second level's union-find */
  uint32_t patches;
} hfc_arrays;

static void hfc_arrays_free(hfc_arrays *a) {
  free(a->nb);
  free(a->component);
  free(a->parent);
  free(a->w);
  free(a->s);
  free(a->cap);
  free(a->faces);
  free(a->left);
  free(a->patch_parent);
  memset(a, 0, sizeof *a);
}

/* Every face a cluster at its position in Morton order (face_cluster
   holds each face's position until the labels), with its neighbours and
   sums; per component its faces and the first level's cap, an eighth of
   its weight per cluster. MCO_ERROR_INVALID_ARGUMENT where a component
   has more clusters than faces. */
static mco_result hfc_positions(const mco_cluster_input *in, const uint32_t *budget,
                                uint32_t *face_cluster, hfc_arrays *a) {
  const uint32_t F = in->face_count;
  const mco_topology *t = in->topology;
  const uint32_t C = t->component_count;
  /* the order first, so that its sort's records are gone before the rest */
  uint32_t *order = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  if (!order || !morton_order(in, order)) {
    free(order);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  a->nb = (uint32_t *)mco_alloc_array(3 * (size_t)F + 1, sizeof(uint32_t));
  a->component = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  a->parent = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  a->w = (double *)mco_alloc_array((size_t)F + 1, sizeof(double));
  a->s = (double *)mco_alloc_array(3 * (size_t)F + 1, sizeof(double));
  a->cap = (double *)mco_calloc_array((size_t)C + 1, sizeof(double));
  a->left = (uint32_t *)mco_calloc_array((size_t)C + 1, sizeof(uint32_t));
  a->faces = (uint32_t *)mco_alloc_array((size_t)C + 1, sizeof(uint32_t));
  mco_result r = a->nb && a->component && a->parent && a->w && a->s && a->cap && a->left && a->faces
                     ? MCO_OK
                     : MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t p = 0; r == MCO_OK && p < F; ++p) face_cluster[order[p]] = p;
  for (uint32_t p = 0; r == MCO_OK && p < F; ++p) {
    uint32_t f = order[p], c = t->face_component[f];
    a->parent[p] = p;
    a->w[p] = in->weight[f];
    for (int k = 0; k < 3; ++k)
      a->s[3 * (size_t)p + (size_t)k] = in->weight[f] * in->centroid[3 * (size_t)f + (size_t)k];
    a->component[p] = budget[c] ? c : MCO_NONE;
    a->left[c]++;
    a->cap[c] += in->weight[f];
    for (int k = 0; k < 3; ++k) {
      uint32_t o = t->opposite[3 * (size_t)f + (size_t)k];
      a->nb[3 * (size_t)p + (size_t)k] = o == MCO_NONE ? MCO_NONE : face_cluster[o / 3];
    }
  }
  free(order);
  for (uint32_t c = 0; r == MCO_OK && c < C; ++c) {
    if (budget[c] > a->left[c]) r = MCO_ERROR_INVALID_ARGUMENT; /* more clusters than faces */
    a->cap[c] = budget[c] ? a->cap[c] / (8.0 * budget[c]) : 0;
  }
  if (r == MCO_OK) memcpy(a->faces, a->left, sizeof(uint32_t) * (size_t)C);
  return r;
}

/* The first level: patches within each chunk, the chunks on threads. */
static mco_result hfc_first_level(const mco_cluster_input *in, const uint32_t *budget,
                                  hfc_arrays *a) {
  const uint32_t F = in->face_count, C = in->topology->component_count;
  mco_result part_result[64], r = MCO_OK;
  hfc_state h = {F,      C,         budget, a->faces, a->nb,      a->component,
                 a->cap, a->parent, a->w,   a->s,     part_result};
  uint32_t chunks = (F + HFC_CHUNK - 1) / HFC_CHUNK;
  int parts = mco_thread_count(in->threads);
  if (parts > (int)chunks) parts = (int)chunks;
  if (parts > 64) parts = 64;
  if (parts < 1) parts = 1;
  mco_parallel(parts, hfc_chunks, &h);
  for (int i = 0; i < parts; ++i)
    if (part_result[i] != MCO_OK) r = part_result[i];
  free(a->cap);
  free(a->faces);
  a->cap = NULL, a->faces = NULL;
  return r;
}

/* The patches, numbered in order of their roots (their lowest positions,
   so the ties fall as in one level): their sums moved to the front of the
   per-position arrays (the k-th root is at position k or later), which
   are then shrunk, and their clusters left per component; the union-find
   then maps each position to its patch. */
static mco_result hfc_patches(uint32_t F, uint32_t C, hfc_arrays *a) {
  uint32_t R = 0;
  memset(a->left, 0, sizeof(uint32_t) * ((size_t)C + 1));
  for (uint32_t p = 0; p < F; ++p) {
    if (mco_uf_find(a->parent, p) != p) continue;
    a->w[R] = a->w[p];
    memmove(a->s + 3 * (size_t)R, a->s + 3 * (size_t)p, 3 * sizeof(double));
    a->component[R] = a->component[p];
    if (a->component[p] != MCO_NONE) a->left[a->component[p]]++;
    ++R;
  }
  mco_uf_label(a->parent, F); /* each position's patch */
  a->patches = R;
  double *w = (double *)mco_realloc_array(a->w, (size_t)R + 1, sizeof(double));
  if (w) a->w = w;
  double *s = (double *)mco_realloc_array(a->s, 3 * (size_t)R + 1, sizeof(double));
  if (s) a->s = s;
  uint32_t *component =
      (uint32_t *)mco_realloc_array(a->component, (size_t)R + 1, sizeof(uint32_t));
  if (component) a->component = component;
  a->patch_parent = (uint32_t *)mco_alloc_array((size_t)R + 1, sizeof(uint32_t));
  if (!w || !s || !component || !a->patch_parent) return MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t k = 0; k < R; ++k) a->patch_parent[k] = k;
  return MCO_OK;
}

/* Every two adjacent patches of a component with a budget, once, into q at
   their Ward cost (the positions' neighbours are freed). */
static mco_result hfc_patch_pairs(uint32_t F, hfc_arrays *a, mco_heap *q) {
  const uint32_t *nb = a->nb, *patch = a->parent;
  size_t pair_count = 0;
  for (uint32_t p = 0; p < F; ++p)
    for (int k = 0; k < 3; ++k) {
      uint32_t o = nb[3 * (size_t)p + (size_t)k];
      pair_count += o != MCO_NONE && o > p && patch[o] != patch[p];
    }
  uint64_t *pairs = (uint64_t *)mco_alloc_array(pair_count + 1, sizeof(uint64_t));
  mco_result r = pairs ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  size_t n = 0;
  for (uint32_t p = 0; r == MCO_OK && p < F; ++p) {
    uint32_t x = patch[p];
    if (a->component[x] == MCO_NONE) continue;
    for (int k = 0; k < 3; ++k) {
      uint32_t o = nb[3 * (size_t)p + (size_t)k];
      if (o == MCO_NONE || o <= p || patch[o] == x) continue;
      uint32_t y = patch[o];
      pairs[n++] = mco_pair_ordered(x, y);
    }
  }
  free(a->nb);
  a->nb = NULL;
  if (r == MCO_OK && !mco_radix_sort(pairs, n, 1, 0)) r = MCO_ERROR_OUT_OF_MEMORY;
  size_t unique = 0;
  for (size_t i = 0; r == MCO_OK && i < n; ++i)
    if (i == 0 || pairs[i] != pairs[i - 1]) pairs[unique++] = pairs[i];
  if (r == MCO_OK && !mco_heap_reserve(q, unique + 1)) r = MCO_ERROR_OUT_OF_MEMORY;
  for (size_t i = 0; r == MCO_OK && i < unique; ++i) {
    uint32_t x = mco_pair_low(pairs[i]), y = mco_pair_high(pairs[i]);
    mco_heap_item item = {ward_cost(a->w, a->s, x, y), x, y};
    mco_heap_push(q, item); /* reserved */
  }
  free(pairs);
  return r;
}

/* The second level: the cheapest pair of patches merges until each
   component has its budget (the patches' sums are freed). */
static mco_result hfc_second_level(const mco_cluster_input *in, const uint32_t *budget,
                                   hfc_arrays *a, mco_heap *q) {
  const uint32_t C = in->topology->component_count;
  hfc_state h = {a->patches,      C,    budget, NULL, NULL, a->component, NULL,
                 a->patch_parent, a->w, a->s,   NULL};
  budget_rule rule = {a->component, a->left, budget};
  mco_result r = MCO_OK;
  uint32_t x, y;
  /* the merges to come, about: the patches less the clusters */
  uint64_t clusters = 0;
  for (uint32_t c = 0; c < C; ++c) clusters += budget[c];
  double merges_left = a->patches > clusters ? (double)(a->patches - clusters) : 1;
  for (uint64_t merges = 1; r == MCO_OK && hfc_next_pair(q, &h, budget_admits, &rule, &x, &y, &r);
       ++merges) {
    a->left[a->component[x]]--;
    hfc_merge(&h, x, y);
    if ((merges & 0xffff) == 0 && in->cancel &&
        in->cancel(in->cancel_user, HFC_PAIRS_DONE + (1 - HFC_PAIRS_DONE) * (merges / merges_left)))
      r = MCO_ERROR_CANCELLED;
  }
  free(a->w);
  free(a->s);
  free(a->left);
  a->w = a->s = NULL, a->left = NULL;
  return r;
}

/* The clusters, numbered in order of their lowest face, into face_cluster
   (which held each face's position); faces of dropped components none. */
static mco_result hfc_labels(uint32_t F, const hfc_arrays *a, uint32_t *face_cluster,
                             uint32_t *cluster_count) {
  uint32_t *remap = (uint32_t *)mco_alloc_array((size_t)a->patches + 1, sizeof(uint32_t));
  if (!remap) return MCO_ERROR_OUT_OF_MEMORY;
  memset(remap, 0xff, sizeof(uint32_t) * ((size_t)a->patches + 1));
  uint32_t next = 0;
  for (uint32_t f = 0; f < F; ++f) {
    uint32_t patch = a->parent[face_cluster[f]];
    if (a->component[patch] == MCO_NONE) {
      face_cluster[f] = MCO_NONE;
      continue;
    }
    uint32_t root = mco_uf_find(a->patch_parent, patch);
    if (remap[root] == MCO_NONE) remap[root] = next++;
    face_cluster[f] = remap[root];
  }
  free(remap);
  *cluster_count = next;
  return MCO_OK;
}

mco_result mco_cluster_init_hierarchical(const mco_cluster_input *in, const uint32_t *budget,
                                         uint32_t *face_cluster, uint32_t *cluster_count) {
  const uint32_t F = in->face_count, C = in->topology->component_count;
  hfc_arrays a;
  memset(&a, 0, sizeof a);
  mco_heap q;
  memset(&q, 0, sizeof q);
  mco_result r = hfc_positions(in, budget, face_cluster, &a);
  if (r == MCO_OK && in->cancel && in->cancel(in->cancel_user, HFC_POSITIONS_DONE))
    r = MCO_ERROR_CANCELLED;
  if (r == MCO_OK) r = hfc_first_level(in, budget, &a);
  if (r == MCO_OK && in->cancel && in->cancel(in->cancel_user, HFC_FIRST_DONE))
    r = MCO_ERROR_CANCELLED;
  if (r == MCO_OK) r = hfc_patches(F, C, &a);
  if (r == MCO_OK) r = hfc_patch_pairs(F, &a, &q);
  if (r == MCO_OK && in->cancel && in->cancel(in->cancel_user, HFC_PAIRS_DONE))
    r = MCO_ERROR_CANCELLED;
  if (r == MCO_OK) r = hfc_second_level(in, budget, &a, &q);
  free(q.items);
  if (r == MCO_OK) r = hfc_labels(F, &a, face_cluster, cluster_count);
  hfc_arrays_free(&a);
  return r;
}
