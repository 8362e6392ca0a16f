/*
 * Face clustering by discrete constrained centroidal Voronoi tessellation:
 * "3D Mesh Coarsening via Uniform Clustering", as docs/method.md describes
 * it, sections 2 to 6. Per edge-connected component: the
 * budget of clusters (largest remainder over areas, 4 for a closed
 * component and 3 with boundary at least); an initial clustering, either
 * hierarchical (Garland, Willmott and Heckbert's face clustering with
 * Ward's cost, in two levels: patches within chunks of nearby faces, on
 * threads, then the patches) or regions grown from seeds; the minimisation of
 * F = sum_i sum_{k in V_i} |T_k| |x_k - z_i|^2 by moving faces across
 * cluster edges, each move accepted only when its exact energy change is
 * below -eps and it keeps what makes the dual manifold (section 6): both
 * clusters topological disks, three neighbours at least, one stretch of
 * input boundary per cluster, one stretch of common boundary per pair
 * (stretch ends counted at the vertices where three clusters meet), sums
 * updated at once so that F decreases strictly at every pass that moves.
 * Also the repairs' split of a cluster in two connected halves, and the
 * scan for handles too thin for the clusters (disks that close on
 * themselves).
 */
#include "coarsen/coarsen.h"

#include <stdlib.h>
#include <string.h>

/* components by a key, largest first, ties by lower index */
typedef struct keyed_index {
  double key;
  uint32_t index;
} keyed_index;

static int compare_keyed_descending(const void *a, const void *b) {
  const keyed_index *x = (const keyed_index *)a, *y = (const keyed_index *)b;
  if (x->key != y->key) return x->key > y->key ? -1 : 1;
  return x->index < y->index ? -1 : x->index > y->index;
}

mco_result mco_cluster_budget(const double *component_area, const uint8_t *component_closed,
                              uint32_t component_count, uint32_t n, uint32_t *budget) {
  for (uint32_t c = 0; c < component_count; ++c) budget[c] = 0;
  keyed_index *order =
      (keyed_index *)mco_alloc_array((size_t)component_count + 1, sizeof(keyed_index));
  if (!order) return MCO_ERROR_OUT_OF_MEMORY;
  /* components kept: the largest by area while their minima fit (the
     smallest are dropped, budget 0) */
  for (uint32_t c = 0; c < component_count; ++c)
    order[c].key = component_area[c], order[c].index = c;
  qsort(order, component_count, sizeof *order, compare_keyed_descending);
  uint32_t used = 0, kept = 0;
  double area = 0;
  for (; kept < component_count; ++kept) {
    uint32_t c = order[kept].index, need = component_closed[c] ? 4 : 3;
    if (used + need > n) break; /* this one and every smaller one are dropped */
    used += need;
    area += component_area[c];
  }
  if (used == 0) {
    free(order);
    return MCO_ERROR_INVALID_ARGUMENT; /* n below the largest component's minimum */
  }
  /* minima first, then the whole parts of the area shares, then one more
     each by largest remainder (in area order again should any be left) */
  uint32_t rest = n - used, given = 0;
  keyed_index *by_area = order,
              *by_remainder = (keyed_index *)mco_alloc_array((size_t)kept + 1, sizeof(keyed_index));
  if (!by_remainder) {
    free(order);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  /* the whole parts go in index order (they may exhaust `rest` early) */
  uint8_t *is_kept = (uint8_t *)mco_calloc_array((size_t)component_count + 1, 1);
  if (!is_kept) {
    free(by_remainder);
    free(order);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t i = 0; i < kept; ++i) is_kept[by_area[i].index] = 1;
  for (uint32_t c = 0, i = 0; c < component_count; ++c) {
    if (!is_kept[c]) continue;
    double share = area > 0 ? (double)n * component_area[c] / area : 0;
    double minimum = component_closed[c] ? 4 : 3;
    double extra = share > minimum ? share - minimum : 0;
    uint32_t whole = (uint32_t)extra;
    if (whole > rest - given) whole = rest - given;
    budget[c] = (uint32_t)minimum + whole;
    given += whole;
    by_remainder[i].key = extra - whole, by_remainder[i].index = c;
    ++i;
  }
  free(is_kept);
  qsort(by_remainder, kept, sizeof *by_remainder, compare_keyed_descending);
  for (uint32_t i = 0; given < rest && i < kept; ++i, ++given) budget[by_remainder[i].index]++;
  for (uint32_t i = 0; given < rest; i = (i + 1) % kept, ++given) budget[by_area[i].index]++;
  free(by_remainder);
  free(order);
  return MCO_OK;
}

/* the region growing's heap: key, face, cluster (ties by face) */
typedef mco_heap_item heap_item;
typedef mco_heap heap;
#define heap_push mco_heap_push
#define heap_pop mco_heap_pop

/* The boundary half-edges after and before boundary half-edge h along its
   loop: the first face of an open fan has the boundary edge leaving the
   vertex, the last the one arriving (topology.c). */
static uint32_t boundary_next(const mco_cluster_input *in, uint32_t h) {
  const mco_topology *t = in->topology;
  uint32_t b = in->indices[h - h % 3 + (h % 3 + 1) % 3];
  uint32_t g = t->fan_faces[t->fan_offsets[b]], k = 0;
  while (k < 2 && in->indices[3 * (size_t)g + k] != b) ++k;
  return 3 * g + k;
}

static uint32_t boundary_prev(const mco_cluster_input *in, uint32_t h) {
  const mco_topology *t = in->topology;
  uint32_t a = in->indices[h];
  uint32_t g = t->fan_faces[t->fan_offsets[a + 1] - 1], k = 0;
  while (k < 2 && in->indices[3 * (size_t)g + (k + 1) % 3] != a) ++k;
  return 3 * g + k;
}

/* The cluster of face g once f has moved to q. */
static inline uint32_t cluster_after(const uint32_t *cluster, uint32_t g, uint32_t f, uint32_t q) {
  return g == f ? q : cluster[g];
}

/* How moving f from p to q changes the boundary runs of p and of q: a run
   starts at a boundary half-edge whose face is in the cluster and whose
   predecessor's face is not; only f's boundary half-edges and their
   successors can change. */
static void runs_change(const mco_cluster_input *in, const uint32_t *cluster, uint32_t f,
                        uint32_t p, uint32_t q, int *dp, int *dq) {
  const uint32_t *opposite = in->topology->opposite;
  uint32_t affected[6], count = 0;
  *dp = *dq = 0;
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t h = 3 * f + j;
    if (opposite[h] != MCO_NONE) continue;
    uint32_t both[2] = {h, boundary_next(in, h)};
    for (int i = 0; i < 2; ++i) {
      int seen = 0;
      for (uint32_t k = 0; k < count; ++k) seen |= affected[k] == both[i];
      if (!seen) affected[count++] = both[i];
    }
  }
  for (uint32_t k = 0; k < count; ++k) {
    uint32_t h = affected[k], g = h / 3, before = boundary_prev(in, h) / 3;
    for (int side = 0; side < 2; ++side) {
      uint32_t r = side ? q : p;
      int was = cluster[g] == r && cluster[before] != r;
      int now = cluster_after(cluster, g, f, q) == r && cluster_after(cluster, before, f, q) != r;
      *(side ? dq : dp) += now - was;
    }
  }
}

/* 1 when face f meets region r (the faces of cluster r other than f) along
   one arc of its boundary, so that adding f to r, or taking it out of r,
   keeps r's closure of the same topology (a disk stays a disk: connected,
   no new hole, no vertex where r's faces form two wedges). The arc is one
   or two of f's edges, on faces of r: with one edge, f's third vertex must
   not touch r; with two, f lies between faces of r around their common
   vertex u, and taking f out keeps r one wedge at u only when r has all of
   u's faces (`removal`: f is leaving r). */
static int meets_along_one_arc(const mco_cluster_input *in, const uint32_t *cluster, uint32_t f,
                               uint32_t r, int removal) {
  const mco_topology *t = in->topology;
  uint32_t on_edge = 0, edges = 0;
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = t->opposite[3 * (size_t)f + j];
    if (o != MCO_NONE && cluster[o / 3] == r) on_edge |= 1u << j, ++edges;
  }
  if (edges == 0 || edges == 3) return 0;
  if (edges == 2 && !removal) return 1;
  uint32_t v;
  if (edges == 1) {
    /* edge j = (v_j, v_j+1): the third vertex must not touch r */
    uint32_t j = on_edge == 1 ? 0 : on_edge == 2 ? 1 : 2;
    v = in->indices[3 * (size_t)f + (j + 2) % 3];
  } else {
    /* edges j and j + 1 share vertex v_j+1: r must have all of its faces */
    uint32_t j = on_edge == 3 ? 0 : on_edge == 6 ? 1 : 2;
    v = in->indices[3 * (size_t)f + (j + 1) % 3];
    if (t->vertex_flags[v] & MCO_VERTEX_BOUNDARY) return 0;
  }
  for (uint32_t i = t->fan_offsets[v]; i < t->fan_offsets[v + 1]; ++i) {
    uint32_t g = t->fan_faces[i];
    if (g != f && (cluster[g] == r) == (edges == 1)) return 0;
  }
  return 1;
}

/* Moving face f from cluster p to cluster q keeps both of the same
   topology (docs/method.md section 6: clusters stay topological disks). */
static int keeps_topology(const mco_cluster_input *in, const uint32_t *cluster, uint32_t f,
                          uint32_t p, uint32_t q) {
  return meets_along_one_arc(in, cluster, f, q, 0) && meets_along_one_arc(in, cluster, f, p, 1);
}

/* 1 when face f (of no cluster) may join cluster q: q stays a disk and
   holds one stretch of input boundary at most; *delta gets the change of
   q's stretches. */
static int joins_cleanly(const mco_cluster_input *in, const uint32_t *cluster, const uint32_t *runs,
                         uint32_t f, uint32_t q, int *delta) {
  if (!meets_along_one_arc(in, cluster, f, q, 0)) return 0;
  int dp;
  runs_change(in, cluster, f, MCO_NONE, q, &dp, delta);
  return !(*delta > 0 && (int64_t)runs[q] + *delta > 1);
}

/* ---- contacts between clusters ----
   How many mesh edges each pair of clusters shares and the ends of their
   stretches of common boundary (a pair table), each cluster's number of
   neighbours and of input boundary edges. The minimisation refuses a move that would leave a
   cluster fewer than three neighbours (two where it touches the input
   boundary): such a cluster makes a repeated or a folded dual triangle. */
typedef struct contacts contacts;
struct contacts {
  mco_pair_table pairs; /* per pair: value[0] the edges it shares, value[1] its stretch ends
                           (see vertex_ends) */
  uint32_t *neighbours, *boundary; /* per cluster (boundary: kept by the minimiser's moves only) */
  uint32_t *runs;                  /* per cluster: stretches of input boundary edges it holds */
};
typedef struct end_changes end_changes;
static mco_result contacts_build(const mco_cluster_input *in, const uint32_t *cluster,
                                 uint32_t cluster_count, contacts *ct);
static void contacts_free(contacts *ct);
static int join_stretches(const mco_cluster_input *in, const uint32_t *cluster, contacts *ct,
                          uint32_t f, uint32_t q, int test, int apply);
static contacts *contacts_new(void);

/* Faces that no region could take as a disk (around a handle or a hole,
   or where regions met badly): each joins a neighbouring cluster, one that
   meets it along one arc where there is one, the nearest by centroid among
   those (then among all neighbours, should none), until none is left. */
static mco_result assign_leftovers(const mco_cluster_input *in, const uint32_t *budget,
                                   uint32_t *face_cluster, contacts *ct) {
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
        if (force < 1 && ct && !join_stretches(in, face_cluster, ct, f, q, 1, 0)) continue;
        double d = mco_distance2(in->centroid + 3 * (size_t)f, in->centroid + 3 * (size_t)(o / 3));
        if (best == MCO_NONE || d < best_d) best = q, best_d = d;
      }
      if (best == MCO_NONE) {
        left.data[kept++] = f;
      } else {
        if (ct && join_stretches(in, face_cluster, ct, f, best, 0, 1) < 0) {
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
static mco_result grow_regions(const mco_cluster_input *in, uint32_t *face_cluster, heap *h,
                               contacts *ct) {
  const mco_topology *t = in->topology;
  uint8_t *done = (uint8_t *)mco_calloc_array((size_t)in->face_count + 1, 1);
  mco_result r = done ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  uint32_t *runs = ct ? ct->runs : NULL;
  while (r == MCO_OK && h->size) {
    heap_item item = heap_pop(h);
    uint32_t f = item.a;
    if (done[f]) continue;
    if (face_cluster[f] == MCO_NONE) {
      int delta = 0;
      if (in->keep_topology) {
        if (!joins_cleanly(in, face_cluster, runs, f, item.b, &delta)) continue;
        int joined = join_stretches(in, face_cluster, ct, f, item.b, 1, 1);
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
      heap_item push = {item.key + sqrt(mco_distance2(in->centroid + 3 * (size_t)f,
                                                      in->centroid + 3 * (size_t)g)),
                        g, item.b};
      if (!heap_push(h, push)) r = MCO_ERROR_OUT_OF_MEMORY;
    }
  }
  free(done);
  return r;
}

/* grow_regions, then assign_leftovers (budget: as there), over one table
   of contacts built here when topology is kept. */
static mco_result grow_and_finish(const mco_cluster_input *in, const uint32_t *budget,
                                  uint32_t *face_cluster, uint32_t cluster_count, heap *h) {
  contacts *ct = in->keep_topology ? contacts_new() : NULL;
  mco_result r = ct || !in->keep_topology ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK && ct) r = contacts_build(in, face_cluster, cluster_count, ct);
  if (r == MCO_OK) r = grow_regions(in, face_cluster, h, ct);
  if (r == MCO_OK) r = assign_leftovers(in, budget, face_cluster, ct);
  if (ct) contacts_free(ct);
  free(ct);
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
  heap h;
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
        heap_item item = {0.0, f, next + k};
        if (!heap_push(&h, item)) r = MCO_ERROR_OUT_OF_MEMORY;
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

/* ---- handles thinner than the clusters, found before clustering ----
   A disk of faces grown from a seed (nearest first, each face joining only
   along one arc of its edges, cluster.c's disk test) cannot take a face
   where its front meets itself around a tube: the face is offered to
   `candidate`, which looks for a ring through it (coarsen.c). Seeds are
   spread so that every face lies within half the radius of a disk. */
/* Faces offered per disk of the scan for handles. */
enum { SCAN_CANDIDATES = 4 };

mco_result mco_cluster_scan_handles(const mco_cluster_input *in, const double *area_limit,
                                    int (*candidate)(void *user, uint32_t f, const uint32_t *region,
                                                     uint32_t id),
                                    void *user) {
  const uint32_t F = in->face_count;
  const mco_topology *t = in->topology;
  uint32_t *region = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  uint8_t *covered = (uint8_t *)mco_calloc_array((size_t)F + 1, 1);
  mco_vec_u32 refused;
  memset(&refused, 0, sizeof refused);
  heap h;
  memset(&h, 0, sizeof h);
  mco_result r = region && covered ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) memset(region, 0xff, sizeof(uint32_t) * F);
  uint32_t id = 0;
  for (uint32_t seed = 0; r == MCO_OK && seed < F; ++seed) {
    double limit = area_limit[t->face_component[seed]];
    if (covered[seed] || !(limit > 0)) continue;
    if ((id & 1023) == 1023 && in->cancel && in->cancel(in->cancel_user)) {
      r = MCO_ERROR_CANCELLED;
      break;
    }
    double inner = 0.5 * sqrt(limit / MCO_PI), area = 0;
    h.size = refused.size = 0;
    heap_item first = {0.0, seed, 0};
    if (!heap_push(&h, first)) r = MCO_ERROR_OUT_OF_MEMORY;
    while (r == MCO_OK && h.size && area < limit) {
      heap_item item = heap_pop(&h);
      uint32_t f = item.a;
      if (region[f] == id) continue;
      if (f != seed && !meets_along_one_arc(in, region, f, id, 0)) {
        if (!mco_vec_u32_grow(&refused, 1)) r = MCO_ERROR_OUT_OF_MEMORY;
        if (r == MCO_OK) refused.data[refused.size++] = f;
        continue;
      }
      region[f] = id;
      area += in->weight[f];
      if (item.key < inner) covered[f] = 1;
      for (uint32_t j = 0; j < 3 && r == MCO_OK; ++j) {
        uint32_t o = t->opposite[3 * (size_t)f + j];
        if (o == MCO_NONE || region[o / 3] == id) continue;
        heap_item push = {item.key + sqrt(mco_distance2(in->centroid + 3 * (size_t)f,
                                                        in->centroid + 3 * (size_t)(o / 3))),
                          o / 3, 0};
        if (!heap_push(&h, push)) r = MCO_ERROR_OUT_OF_MEMORY;
      }
    }
    /* faces refused and never taken since: where the front met itself
       (the first few: the shortest loops; later ones around the same
       handle would cost a search each for nothing) */
    uint32_t offered = 0;
    for (size_t i = 0; r == MCO_OK && i < refused.size && offered < SCAN_CANDIDATES; ++i) {
      uint32_t f = refused.data[i];
      if (region[f] == id) continue;
      ++offered;
      int res = candidate(user, f, region, id);
      if (res < 0) r = MCO_ERROR_OUT_OF_MEMORY;
      if (res) break;
    }
    ++id;
  }
  free(h.items);
  free(refused.data);
  free(region);
  free(covered);
  return r;
}

/* ---- minimisation ---- */

typedef struct cluster_sums {
  double *w;       /* W_i */
  double *s;       /* S_i, 3 per cluster */
  double *q;       /* Q_i */
  uint32_t *faces; /* faces per cluster */
} cluster_sums;

static double cluster_energy(const cluster_sums *c, uint32_t i) {
  const double *s = c->s + 3 * (size_t)i;
  return c->q[i] - (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) / c->w[i];
}

/* Zeroed sums for cluster_count clusters; 0 when out of memory (then
   sums_free still releases what was had). */
static int sums_alloc(cluster_sums *c, uint32_t cluster_count) {
  c->w = (double *)mco_calloc_array((size_t)cluster_count + 1, sizeof(double));
  c->s = (double *)mco_calloc_array(3 * (size_t)cluster_count + 1, sizeof(double));
  c->q = (double *)mco_calloc_array((size_t)cluster_count + 1, sizeof(double));
  c->faces = (uint32_t *)mco_calloc_array((size_t)cluster_count + 1, sizeof(uint32_t));
  return c->w && c->s && c->q && c->faces;
}

static void sums_free(cluster_sums *c) {
  free(c->w);
  free(c->s);
  free(c->q);
  free(c->faces);
}

/* Adds every face to its cluster's sums. */
static void sums_add_all(const mco_cluster_input *in, const uint32_t *cluster, cluster_sums *c) {
  for (uint32_t f = 0; f < in->face_count; ++f) {
    uint32_t i = cluster[f];
    if (i == MCO_NONE) continue;
    const double *x = in->centroid + 3 * (size_t)f;
    double w = in->weight[f];
    c->w[i] += w;
    c->s[3 * (size_t)i] += w * x[0], c->s[3 * (size_t)i + 1] += w * x[1],
        c->s[3 * (size_t)i + 2] += w * x[2];
    c->q[i] += w * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    c->faces[i]++;
  }
}

/* The penalty of the sharp edge on half-edge h when it lies between two
   clusters. */
static double sharp_cost(const mco_cluster_input *in, size_t h) {
  const uint32_t *t = in->indices + h - h % 3;
  return in->sharp_penalty[in->topology->face_component[h / 3]] *
         sqrt(mco_distance2(in->positions + 3 * (size_t)t[h % 3],
                            in->positions + 3 * (size_t)t[(h + 1) % 3]));
}

/* The change of the sharp edges' penalty when face f moves from p to q. */
static double sharp_change(const mco_cluster_input *in, const uint32_t *cluster, uint32_t f,
                           uint32_t p, uint32_t q) {
  double change = 0;
  for (uint32_t j = 0; j < 3; ++j) {
    size_t h = 3 * (size_t)f + j;
    uint32_t o = in->topology->opposite[h];
    if (!in->sharp[h] || o == MCO_NONE) continue;
    uint32_t y = cluster[o / 3];
    change += sharp_cost(in, h) * ((double)(y != q) - (double)(y != p));
  }
  return change;
}

/* The sum of the penalties of the sharp edges between clusters (each once). */
static double sharp_total(const mco_cluster_input *in, const uint32_t *cluster) {
  double total = 0;
  if (!in->sharp) return 0;
  for (uint32_t i = 0; i < in->sharp_count; ++i) {
    uint32_t h = in->sharp_list[i], o = in->topology->opposite[h];
    if (cluster[h / 3] != cluster[o / 3] && cluster[h / 3] != MCO_NONE &&
        cluster[o / 3] != MCO_NONE)
      total += sharp_cost(in, h);
  }
  return total;
}

double mco_cluster_energy(const mco_cluster_input *in, const uint32_t *face_cluster,
                          uint32_t cluster_count) {
  double *acc = (double *)mco_calloc_array((size_t)cluster_count * 5 + 1, sizeof(double));
  if (!acc) return -1;
  for (uint32_t f = 0; f < in->face_count; ++f) {
    uint32_t i = face_cluster[f];
    if (i == MCO_NONE) continue;
    const double *x = in->centroid + 3 * (size_t)f;
    double w = in->weight[f];
    double *a = acc + 5 * (size_t)i;
    a[0] += w, a[1] += w * x[0], a[2] += w * x[1], a[3] += w * x[2];
    a[4] += w * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  }
  double e = sharp_total(in, face_cluster);
  for (uint32_t i = 0; i < cluster_count; ++i) {
    const double *a = acc + 5 * (size_t)i;
    if (a[0] > 0) e += a[4] - (a[1] * a[1] + a[2] * a[2] + a[3] * a[3]) / a[0];
  }
  free(acc);
  return e;
}

/* Moving face f out of cluster p (towards the neighbour across its edge j)
   keeps p connected: see docs/method.md section 5. */
static int keeps_connected(const mco_cluster_input *in, const uint32_t *cluster, uint32_t f,
                           uint32_t j, uint32_t p) {
  const mco_topology *t = in->topology;
  uint32_t oa = t->opposite[3 * (size_t)f + (j + 1) % 3],
           ob = t->opposite[3 * (size_t)f + (j + 2) % 3];
  int a = oa != MCO_NONE && cluster[oa / 3] == p, b = ob != MCO_NONE && cluster[ob / 3] == p;
  if (!(a && b)) return 1;
  uint32_t v = in->indices[3 * (size_t)f + (j + 2) % 3];
  if (t->vertex_flags[v] & MCO_VERTEX_BOUNDARY) return 0;
  for (uint32_t i = t->fan_offsets[v]; i < t->fan_offsets[v + 1]; ++i) {
    uint32_t g = t->fan_faces[i];
    if (g != f && cluster[g] != p) return 0;
  }
  return 1;
}

static void contacts_free(contacts *ct) {
  mco_pair_table_free(&ct->pairs);
  free(ct->neighbours);
  free(ct->boundary);
  free(ct->runs);
  memset(ct, 0, sizeof *ct);
}

static uint32_t contact_count(const contacts *ct, uint32_t a, uint32_t b) {
  const uint32_t *v = mco_pair_find(&ct->pairs, mco_pair_key(a, b));
  return v ? v[0] : 0;
}

/* Adds delta (+-1) to the pair's edge count, keeping the neighbour counts. */
static int contact_add(contacts *ct, uint32_t a, uint32_t b, int delta) {
  uint32_t *v = mco_pair_counts(&ct->pairs, mco_pair_key(a, b));
  if (!v) return 0;
  uint32_t before = v[0];
  v[0] = (uint32_t)((int64_t)before + delta);
  if (before == 0 && v[0] > 0) ct->neighbours[a]++, ct->neighbours[b]++;
  if (before > 0 && v[0] == 0) ct->neighbours[a]--, ct->neighbours[b]--;
  return 1;
}

/* Adds delta to the stretch ends of the pair with key `key`. */
static int ends_add(contacts *ct, uint64_t key, int delta) {
  return mco_pair_add(&ct->pairs, key, 1, delta);
}

static uint32_t ends_count(const contacts *ct, uint64_t key) {
  const uint32_t *v = mco_pair_find(&ct->pairs, key);
  return v ? v[1] : 0;
}

/* The stretch ends at vertex v once face f has gone to cluster q (f =
   MCO_NONE: as things are). Where three or more clusters meet around v (two
   where v is on the input boundary), every two clusters next to each other
   around v share an edge there that ends a stretch of their common
   boundary; one stretch per pair means two ends per pair (docs/method.md section
   6). Writes the pairs' keys and returns their count, or MAX_ENDS + 1 when
   more than MAX_ENDS clusters meet at v (too many to follow: the caller
   refuses the move). */
#define MAX_ENDS 32
static uint32_t vertex_ends(const mco_cluster_input *in, const uint32_t *cluster, uint32_t v,
                            uint32_t f, uint32_t q, uint64_t *keys) {
  const mco_topology *t = in->topology;
  uint32_t run[MAX_ENDS], m = 0;
  for (uint32_t i = t->fan_offsets[v]; i < t->fan_offsets[v + 1]; ++i) {
    uint32_t c = cluster_after(cluster, t->fan_faces[i], f, q);
    if (m && run[m - 1] == c) continue;
    if (m == MAX_ENDS) return MAX_ENDS + 1;
    run[m++] = c;
  }
  int open = (t->vertex_flags[v] & MCO_VERTEX_BOUNDARY) != 0;
  if (!open && m > 1 && run[m - 1] == run[0]) --m;
  if (m < (open ? 2u : 3u)) return 0;
  uint32_t count = 0;
  for (uint32_t i = 0; i < (open ? m - 1 : m); ++i) {
    uint32_t a = run[i], b = run[(i + 1) % m];
    if (a != MCO_NONE && b != MCO_NONE && a != b) keys[count++] = mco_pair_key(a, b);
  }
  return count;
}

/* How moving f to q changes the stretch ends of each pair (only f's
   vertices can change): keys[i] gains delta[i]. 0 when a vertex has too
   many clusters around it to follow (it counts for nothing, as in
   contacts_build: the change is still right to apply, not to trust). */
struct end_changes {
  uint64_t keys[6 * MAX_ENDS];
  int delta[6 * MAX_ENDS];
  uint32_t count;
};

static int stretch_ends_change(const mco_cluster_input *in, const uint32_t *cluster, uint32_t f,
                               uint32_t q, end_changes *ch) {
  uint64_t keys[MAX_ENDS];
  int followed = 1;
  ch->count = 0;
  if (cluster[f] == MCO_NONE) {
    /* a face joining where only q and unassigned faces meet: no pair of
       clusters changes (pairs with unassigned faces are not counted) */
    const mco_topology *t = in->topology;
    int other = 0;
    for (uint32_t k = 0; k < 3 && !other; ++k) {
      uint32_t v = in->indices[3 * (size_t)f + k];
      for (uint32_t i = t->fan_offsets[v]; i < t->fan_offsets[v + 1] && !other; ++i) {
        uint32_t c = cluster[t->fan_faces[i]];
        other = c != MCO_NONE && c != q;
      }
    }
    if (!other) return 1;
  }
  for (uint32_t k = 0; k < 3; ++k) {
    uint32_t v = in->indices[3 * (size_t)f + k];
    for (int after = 0; after < 2; ++after) {
      uint32_t n = vertex_ends(in, cluster, v, after ? f : MCO_NONE, q, keys);
      if (n > MAX_ENDS) {
        n = 0; /* as contacts_build counts it: nothing */
        followed = 0;
      }
      for (uint32_t i = 0; i < n; ++i) {
        uint32_t j = 0;
        while (j < ch->count && ch->keys[j] != keys[i]) ++j;
        if (j == ch->count) ch->keys[ch->count] = keys[i], ch->delta[ch->count++] = 0;
        ch->delta[j] += after ? 1 : -1;
      }
    }
  }
  return followed;
}

/* 1 when no pair gains a stretch end beyond two (a pair that has more, from
   the initial clusters, may lose them). */
static int keeps_stretches(const contacts *ct, const end_changes *ch) {
  for (uint32_t i = 0; i < ch->count; ++i)
    if (ch->delta[i] > 0 && ends_count(ct, ch->keys[i]) + (uint32_t)ch->delta[i] > 2) return 0;
  return 1;
}

static int apply_stretch_ends(contacts *ct, const end_changes *ch) {
  for (uint32_t i = 0; i < ch->count; ++i)
    if (ch->delta[i] && !ends_add(ct, ch->keys[i], ch->delta[i])) return 0;
  return 1;
}

static contacts *contacts_new(void) { return (contacts *)mco_calloc_array(1, sizeof(contacts)); }

/* For the growth: face f (of no cluster) joining q. With `test`, 0 when
   the join would give a pair a second stretch; with `apply`, the join is
   recorded (edges, ends and q's stretches of input boundary; -1 when out of
   memory). 1 otherwise. */
static int join_stretches(const mco_cluster_input *in, const uint32_t *cluster, contacts *ct,
                          uint32_t f, uint32_t q, int test, int apply) {
  end_changes ch;
  int followed = stretch_ends_change(in, cluster, f, q, &ch);
  if (test && !(followed && keeps_stretches(ct, &ch))) return 0;
  if (!apply) return 1;
  int dp, dq;
  runs_change(in, cluster, f, MCO_NONE, q, &dp, &dq);
  ct->runs[q] = (uint32_t)((int64_t)ct->runs[q] + dq);
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = in->topology->opposite[3 * (size_t)f + j];
    if (o == MCO_NONE) continue;
    uint32_t y = cluster[o / 3];
    if (y != MCO_NONE && y != q && !contact_add(ct, q, y, 1)) return -1;
  }
  return apply_stretch_ends(ct, &ch) ? 1 : -1;
}

static int contacts_move(contacts *ct, const mco_cluster_input *in, const uint32_t *cluster,
                         uint32_t f, uint32_t p, uint32_t q);

/* The minimisation's contacts kept between calls. */
struct mco_cluster_contacts {
  contacts ct;
  uint32_t clusters; /* the per-cluster arrays' room */
  int built;
  uint64_t fingerprint; /* of the clusters they are of (labels_fingerprint) */
};

/* A hash of every face's cluster: the contacts are followed from the
   clusters given only where they are the ones the contacts were left at. */
static uint64_t labels_fingerprint(const uint32_t *cluster, uint32_t face_count) {
  uint64_t h = face_count;
  for (uint32_t f = 0; f < face_count; ++f) h = mco_splitmix64(h ^ cluster[f]);
  return h;
}

mco_cluster_contacts *mco_cluster_contacts_new(void) {
  return (mco_cluster_contacts *)mco_calloc_array(1, sizeof(mco_cluster_contacts));
}

void mco_cluster_contacts_free(mco_cluster_contacts *k) {
  if (!k) return;
  contacts_free(&k->ct);
  free(k);
}

int mco_cluster_contacts_same(const mco_cluster_contacts *a, const mco_cluster_contacts *b,
                              uint32_t cluster_count) {
  if (!a->built || !b->built) return 0;
  for (int side = 0; side < 2; ++side) {
    const mco_pair_table *x = side ? &b->ct.pairs : &a->ct.pairs,
                         *y = side ? &a->ct.pairs : &b->ct.pairs;
    for (size_t i = 0; i < x->size; ++i) {
      const uint32_t *c = x->counts + 2 * i;
      if (!x->keys[i] || (!c[0] && !c[1])) continue;
      const uint32_t *v = mco_pair_find(y, x->keys[i]);
      if (!v || v[0] != c[0] || v[1] != c[1]) return 0;
    }
  }
  size_t bytes = sizeof(uint32_t) * cluster_count;
  return !memcmp(a->ct.neighbours, b->ct.neighbours, bytes) &&
         !memcmp(a->ct.boundary, b->ct.boundary, bytes) && !memcmp(a->ct.runs, b->ct.runs, bytes);
}

/* Room in the per-cluster counts for `clusters` (the new ones zero). */
static int contacts_room(mco_cluster_contacts *k, uint32_t clusters) {
  if (clusters <= k->clusters) return 1;
  uint32_t **arrays[3] = {&k->ct.neighbours, &k->ct.boundary, &k->ct.runs};
  for (int i = 0; i < 3; ++i) {
    uint32_t *a = (uint32_t *)mco_realloc_array(*arrays[i], (size_t)clusters + 1, sizeof(uint32_t));
    if (!a) return 0;
    memset(a + k->clusters, 0, sizeof(uint32_t) * ((size_t)clusters + 1 - k->clusters));
    *arrays[i] = a;
  }
  k->clusters = clusters;
  return 1;
}

/* The contacts of the clusters `from` brought to those of `cluster`, each
   face whose cluster differs moved in index order as the minimisation
   moves one (exact: every count is local to the moved face). */
static mco_result contacts_follow(const mco_cluster_input *in, const uint32_t *from,
                                  const uint32_t *cluster, uint32_t cluster_count,
                                  mco_cluster_contacts *k) {
  const uint32_t F = in->face_count;
  uint32_t *now = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  if (!now || !contacts_room(k, cluster_count)) {
    free(now);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  memcpy(now, from, sizeof(uint32_t) * F);
  end_changes ch;
  mco_result r = MCO_OK;
  for (uint32_t f = 0; r == MCO_OK && f < F; ++f) {
    uint32_t p = now[f], q = cluster[f];
    if (p == q) continue;
    if (p == MCO_NONE || q == MCO_NONE) {
      r = MCO_ERROR_INVALID_ARGUMENT; /* not a move: made from nothing instead */
      break;
    }
    stretch_ends_change(in, now, f, q, &ch);
    if (!contacts_move(&k->ct, in, now, f, p, q) || !apply_stretch_ends(&k->ct, &ch))
      r = MCO_ERROR_OUT_OF_MEMORY;
    now[f] = q;
  }
  free(now);
  return r;
}

static mco_result contacts_build(const mco_cluster_input *in, const uint32_t *cluster,
                                 uint32_t cluster_count, contacts *ct) {
  memset(ct, 0, sizeof *ct);
  int have_pairs = mco_pair_table_init(&ct->pairs, 2, 16 * (size_t)cluster_count);
  ct->neighbours = (uint32_t *)mco_calloc_array((size_t)cluster_count + 1, sizeof(uint32_t));
  ct->boundary = (uint32_t *)mco_calloc_array((size_t)cluster_count + 1, sizeof(uint32_t));
  ct->runs = (uint32_t *)mco_calloc_array((size_t)cluster_count + 1, sizeof(uint32_t));
  if (!have_pairs || !ct->neighbours || !ct->boundary || !ct->runs) {
    contacts_free(ct);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  const uint32_t *opposite = in->topology->opposite;
  for (size_t h = 0; h < 3 * (size_t)in->face_count; ++h) {
    uint32_t p = cluster[h / 3];
    if (p == MCO_NONE) continue;
    uint32_t o = opposite[h];
    if (o == MCO_NONE) {
      ct->boundary[p]++;
      ct->runs[p] += cluster[boundary_prev(in, (uint32_t)h) / 3] != p;
      continue;
    }
    uint32_t q = cluster[o / 3];
    if (o < h || q == p || q == MCO_NONE) continue;
    if (!contact_add(ct, p, q, 1)) {
      contacts_free(ct);
      return MCO_ERROR_OUT_OF_MEMORY;
    }
  }
  uint64_t keys[MAX_ENDS];
  for (uint32_t v = 0; v < in->topology->vertex_count; ++v) {
    uint32_t n = vertex_ends(in, cluster, v, MCO_NONE, 0, keys);
    for (uint32_t i = 0; i < n && n <= MAX_ENDS; ++i)
      if (!ends_add(ct, keys[i], 1)) {
        contacts_free(ct);
        return MCO_ERROR_OUT_OF_MEMORY;
      }
  }
  return MCO_OK;
}

/* 1 when moving face f from p to q leaves every cluster that loses a
   neighbour at least three (two when it touches the input boundary). */
static int keeps_neighbours(const mco_cluster_input *in, const uint32_t *cluster,
                            const contacts *ct, uint32_t f, uint32_t p, uint32_t q) {
  const uint32_t *opposite = in->topology->opposite;
  uint32_t x[3], p_boundary = ct->boundary[p];
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = opposite[3 * (size_t)f + j];
    x[j] = o == MCO_NONE ? MCO_NONE : cluster[o / 3];
    if (o == MCO_NONE) p_boundary--;
  }
  uint32_t p_neighbours = ct->neighbours[p];
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t y = x[j];
    if (y == MCO_NONE || y == p) continue;
    int seen = 0;
    for (uint32_t i = 0; i < j; ++i) seen |= x[i] == y;
    if (seen) continue;
    uint32_t edges = 0;
    for (uint32_t i = 0; i < 3; ++i) edges += x[i] == y;
    /* p and y share `edges` of f's edges; after the move f is y's when y == q */
    uint32_t now = contact_count(ct, p, y), gained = 0;
    if (y == q)
      for (uint32_t i = 0; i < 3; ++i) gained += x[i] == p;
    if (now - edges + gained > 0) continue;
    /* p and y lose their contact */
    p_neighbours--;
    uint32_t need = ct->boundary[y] ? 2 : 3;
    if (ct->neighbours[y] - 1 < need) return 0;
  }
  /* p may also meet q anew (no loss then); its own count after the losses */
  uint32_t need = p_boundary ? 2 : 3;
  if (p_neighbours < need && p_neighbours < ct->neighbours[p]) return 0;
  /* no cluster may come to hold two stretches of the input boundary */
  int dp, dq;
  runs_change(in, cluster, f, p, q, &dp, &dq);
  if (dp > 0 && (int64_t)ct->runs[p] + dp > 1) return 0;
  if (dq > 0 && (int64_t)ct->runs[q] + dq > 1) return 0;
  return 1;
}

/* Applies the move of f from p to q to the contacts. */
static int contacts_move(contacts *ct, const mco_cluster_input *in, const uint32_t *cluster,
                         uint32_t f, uint32_t p, uint32_t q) {
  const uint32_t *opposite = in->topology->opposite;
  int dp, dq;
  runs_change(in, cluster, f, p, q, &dp, &dq);
  ct->runs[p] = (uint32_t)((int64_t)ct->runs[p] + dp);
  ct->runs[q] = (uint32_t)((int64_t)ct->runs[q] + dq);
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = opposite[3 * (size_t)f + j];
    if (o == MCO_NONE) {
      ct->boundary[p]--, ct->boundary[q]++;
      continue;
    }
    uint32_t y = cluster[o / 3];
    if (y == MCO_NONE) continue;
    if (y != p && !contact_add(ct, p, y, -1)) return 0;
    if (y != q && !contact_add(ct, q, y, 1)) return 0;
  }
  return 1;
}

mco_result mco_cluster_minimize(const mco_cluster_input *in, uint32_t *cluster,
                                uint32_t cluster_count, uint32_t max_passes,
                                mco_cluster_progress *progress) {
  const uint32_t F = in->face_count;
  const mco_topology *t = in->topology;
  cluster_sums c;
  int have_sums = sums_alloc(&c, cluster_count);
  uint8_t *active = (uint8_t *)mco_alloc_array((size_t)F + 1, 1),
          *next = (uint8_t *)mco_calloc_array((size_t)F + 1, 1);
  mco_result r = have_sums && active && next ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  contacts own;
  memset(&own, 0, sizeof own);
  mco_cluster_contacts *kept = progress->contacts;
  contacts *ctp = kept ? &kept->ct : &own;
  end_changes changes;
  if (r == MCO_OK && in->keep_topology) {
    if (kept && kept->built && progress->contacts_from &&
        labels_fingerprint(progress->contacts_from, F) == kept->fingerprint) {
      kept->built = 0;
      r = contacts_follow(in, progress->contacts_from, cluster, cluster_count, kept);
    } else
      r = MCO_ERROR_INVALID_ARGUMENT;
    if (r == MCO_ERROR_INVALID_ARGUMENT) {
      if (kept) contacts_free(&kept->ct), kept->clusters = 0;
      r = contacts_build(in, cluster, cluster_count, ctp);
      if (kept && r == MCO_OK) kept->clusters = cluster_count;
    }
  }
  if (r == MCO_OK) {
    if (progress->start_active)
      memcpy(active, progress->start_active, F);
    else
      memset(active, 1, F);
    sums_add_all(in, cluster, &c);
    double energy = sharp_total(in, cluster);
    for (uint32_t i = 0; i < cluster_count; ++i)
      if (c.faces[i]) energy += cluster_energy(&c, i);
    progress->energy_initial = energy;
    progress->passes = 0;
    progress->moves = 0;
    double eps = 1e-12 * (energy > 0 ? energy : 1);
    for (uint32_t pass = 0; pass < max_passes; ++pass) {
      uint64_t moves = 0;
      for (uint32_t f = 0; f < F; ++f) {
        uint64_t word;
        if (!(f & 7) && f + 8 <= F && (memcpy(&word, active + f, 8), !word)) {
          f += 7; /* eight faces not to visit */
          continue;
        }
        if (!active[f]) continue;
        uint32_t p = cluster[f];
        if (p == MCO_NONE || c.faces[p] <= 1) continue;
        const double *x = in->centroid + 3 * (size_t)f;
        double w = in->weight[f];
        const double *sp = c.s + 3 * (size_t)p;
        double zp[3] = {sp[0] / c.w[p], sp[1] / c.w[p], sp[2] / c.w[p]};
        double wp = c.w[p] - w;
        if (!(wp > 0)) continue;
        double leave = w * c.w[p] / wp * mco_distance2(x, zp);
        double best = -eps;
        uint32_t best_q = MCO_NONE, best_j = 0;
        for (uint32_t j = 0; j < 3; ++j) {
          uint32_t o = t->opposite[3 * (size_t)f + j];
          if (o == MCO_NONE) continue;
          uint32_t q = cluster[o / 3];
          if (q == p || q == MCO_NONE) continue;
          const double *sq = c.s + 3 * (size_t)q;
          double zq[3] = {sq[0] / c.w[q], sq[1] / c.w[q], sq[2] / c.w[q]};
          double de = w * c.w[q] / (c.w[q] + w) * mco_distance2(x, zq) - leave;
          if (in->sharp) de += sharp_change(in, cluster, f, p, q);
          if (de < best) best = de, best_q = q, best_j = j;
        }
        if (best_q == MCO_NONE) continue;
        if (in->keep_topology ? !keeps_topology(in, cluster, f, p, best_q) ||
                                    !keeps_neighbours(in, cluster, ctp, f, p, best_q) ||
                                    !stretch_ends_change(in, cluster, f, best_q, &changes) ||
                                    !keeps_stretches(ctp, &changes)
                              : !keeps_connected(in, cluster, f, best_j, p))
          continue;
        if (in->keep_topology && (!contacts_move(ctp, in, cluster, f, p, best_q) ||
                                  !apply_stretch_ends(ctp, &changes))) {
          r = MCO_ERROR_OUT_OF_MEMORY;
          break;
        }
        uint32_t q = best_q;
        double wx[3] = {w * x[0], w * x[1], w * x[2]},
               wxx = w * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        c.w[p] -= w, c.w[q] += w;
        for (int k = 0; k < 3; ++k)
          c.s[3 * (size_t)p + k] -= wx[k], c.s[3 * (size_t)q + k] += wx[k];
        c.q[p] -= wxx, c.q[q] += wxx;
        c.faces[p]--, c.faces[q]++;
        cluster[f] = q;
        ++moves;
        next[f] = 1;
        for (uint32_t j = 0; j < 3; ++j) {
          uint32_t o = t->opposite[3 * (size_t)f + j];
          if (o != MCO_NONE) next[o / 3] = 1;
        }
      }
      if (r != MCO_OK) break;
      energy = sharp_total(in, cluster);
      for (uint32_t i = 0; i < cluster_count; ++i)
        if (c.faces[i]) energy += cluster_energy(&c, i);
      if (progress->energy_per_pass && pass < progress->energy_capacity)
        progress->energy_per_pass[pass] = energy;
      progress->passes = pass + 1;
      progress->moves += moves;
      progress->energy_final = energy;
      if (progress->tick && progress->tick(progress->tick_user, pass)) {
        r = MCO_ERROR_CANCELLED;
        break;
      }
      if (!moves) break;
      uint8_t *swap = active;
      active = next;
      next = swap;
      memset(next, 0, F);
    }
  }
  sums_free(&c);
  free(active);
  free(next);
  if (kept) {
    kept->built = r == MCO_OK && in->keep_topology;
    if (kept->built) kept->fingerprint = labels_fingerprint(cluster, F);
  } else
    contacts_free(&own);
  return r;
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
static int hfc_next_pair(heap *q, hfc_state *h,
                         int (*admit)(const void *ctx, uint32_t a, uint32_t b), const void *ctx,
                         uint32_t *a, uint32_t *b, mco_result *r) {
  while (q->size) {
    heap_item item = heap_pop(q);
    *a = mco_uf_find(h->parent, item.a), *b = mco_uf_find(h->parent, item.b);
    if (*a == *b || !admit(ctx, *a, *b)) continue;
    double cost = ward_cost(h->w, h->s, *a, *b);
    if (cost <= item.key) return 1;
    item.key = cost;
    if (!heap_push(q, item)) {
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
  heap q;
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
        heap_item item = {ward_cost(h->w, h->s, p, o), p, o};
        if (!heap_push(&q, item)) r = MCO_ERROR_OUT_OF_MEMORY;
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

mco_result mco_cluster_init_hierarchical(const mco_cluster_input *in, const uint32_t *budget,
                                         uint32_t *face_cluster, uint32_t *cluster_count) {
  const uint32_t F = in->face_count;
  const mco_topology *t = in->topology;
  const uint32_t C = t->component_count;
  /* the order first, so that its sort's records are gone before the rest */
  uint32_t *order = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  if (!order || !morton_order(in, order)) {
    free(order);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  uint32_t *nb = (uint32_t *)mco_alloc_array(3 * (size_t)F + 1, sizeof(uint32_t));
  uint32_t *component = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  uint32_t *parent = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  double *w = (double *)mco_alloc_array((size_t)F + 1, sizeof(double));
  double *s = (double *)mco_alloc_array(3 * (size_t)F + 1, sizeof(double));
  double *cap = (double *)mco_calloc_array((size_t)C + 1, sizeof(double));
  uint32_t *left = (uint32_t *)mco_calloc_array((size_t)C + 1, sizeof(uint32_t));
  uint32_t *faces = (uint32_t *)mco_alloc_array((size_t)C + 1, sizeof(uint32_t));
  uint64_t *pairs = NULL;
  heap q;
  memset(&q, 0, sizeof q);
  mco_result part_result[64];
  mco_result r = nb && component && parent && w && s && cap && left && faces
                     ? MCO_OK
                     : MCO_ERROR_OUT_OF_MEMORY;
  /* face_cluster holds each face's position until the labels */
  for (uint32_t p = 0; r == MCO_OK && p < F; ++p) face_cluster[order[p]] = p;
  for (uint32_t p = 0; r == MCO_OK && p < F; ++p) {
    uint32_t f = order[p], c = t->face_component[f];
    parent[p] = p;
    w[p] = in->weight[f];
    for (int k = 0; k < 3; ++k)
      s[3 * (size_t)p + (size_t)k] = in->weight[f] * in->centroid[3 * (size_t)f + (size_t)k];
    component[p] = budget[c] ? c : MCO_NONE;
    left[c]++;
    cap[c] += in->weight[f];
    for (int k = 0; k < 3; ++k) {
      uint32_t o = t->opposite[3 * (size_t)f + (size_t)k];
      nb[3 * (size_t)p + (size_t)k] = o == MCO_NONE ? MCO_NONE : face_cluster[o / 3];
    }
  }
  free(order);
  for (uint32_t c = 0; r == MCO_OK && c < C; ++c) {
    if (budget[c] > left[c]) r = MCO_ERROR_INVALID_ARGUMENT; /* more clusters than faces */
    cap[c] = budget[c] ? cap[c] / (8.0 * budget[c]) : 0;
  }
  if (r == MCO_OK) {
    memcpy(faces, left, sizeof(uint32_t) * (size_t)C);
    hfc_state h = {F, C, budget, faces, nb, component, cap, parent, w, s, part_result};
    uint32_t chunks = (F + HFC_CHUNK - 1) / HFC_CHUNK;
    int parts = mco_thread_count(in->threads);
    if (parts > (int)chunks) parts = (int)chunks;
    if (parts > 64) parts = 64;
    if (parts < 1) parts = 1;
    mco_parallel(parts, hfc_chunks, &h);
    for (int i = 0; i < parts; ++i)
      if (part_result[i] != MCO_OK) r = part_result[i];
  }
  free(cap);
  free(faces);
  if (r == MCO_OK && in->cancel && in->cancel(in->cancel_user)) r = MCO_ERROR_CANCELLED;
  /* the second level on the patches alone, numbered in order of their
     roots (their lowest positions, so the ties fall as before): their
     sums copied out, the per-position arrays freed but the union-find,
     which then maps each position to its patch */
  uint32_t R = 0;
  double *w2 = NULL, *s2 = NULL;
  uint32_t *component2 = NULL, *parent2 = NULL;
  if (r == MCO_OK) {
    /* in place (the k-th root is at position k or later), then shrunk */
    memset(left, 0, sizeof(uint32_t) * ((size_t)C + 1));
    for (uint32_t p = 0; p < F; ++p) {
      if (mco_uf_find(parent, p) != p) continue;
      w[R] = w[p];
      memmove(s + 3 * (size_t)R, s + 3 * (size_t)p, 3 * sizeof(double));
      component[R] = component[p];
      if (component[p] != MCO_NONE) left[component[p]]++;
      ++R;
    }
    mco_uf_label(parent, F); /* each position's patch */
    w2 = (double *)mco_realloc_array(w, (size_t)R + 1, sizeof(double));
    s2 = (double *)mco_realloc_array(s, 3 * (size_t)R + 1, sizeof(double));
    component2 = (uint32_t *)mco_realloc_array(component, (size_t)R + 1, sizeof(uint32_t));
    if (w2) w = NULL;
    if (s2) s = NULL;
    if (component2) component = NULL;
    parent2 = (uint32_t *)mco_alloc_array((size_t)R + 1, sizeof(uint32_t));
    if (!w2 || !s2 || !component2 || !parent2) r = MCO_ERROR_OUT_OF_MEMORY;
    for (uint32_t k = 0; r == MCO_OK && k < R; ++k) parent2[k] = k;
  }
  free(w);
  free(s);
  free(component);
  w = s = NULL;
  component = NULL;
  size_t pair_count = 0;
  for (uint32_t p = 0; r == MCO_OK && p < F; ++p)
    for (int k = 0; k < 3; ++k) {
      uint32_t o = nb[3 * (size_t)p + (size_t)k];
      pair_count += o != MCO_NONE && o > p && parent[o] != parent[p];
    }
  if (r == MCO_OK) {
    pairs = (uint64_t *)mco_alloc_array(pair_count + 1, sizeof(uint64_t));
    if (!pairs) r = MCO_ERROR_OUT_OF_MEMORY;
  }
  size_t n = 0;
  for (uint32_t p = 0; r == MCO_OK && p < F; ++p) {
    uint32_t a = parent[p];
    if (component2[a] == MCO_NONE) continue;
    for (int k = 0; k < 3; ++k) {
      uint32_t o = nb[3 * (size_t)p + (size_t)k];
      if (o == MCO_NONE || o <= p || parent[o] == a) continue;
      uint32_t b = parent[o];
      pairs[n++] = a < b ? ((uint64_t)a << 32) | b : ((uint64_t)b << 32) | a;
    }
  }
  free(nb);
  nb = NULL;
  if (r == MCO_OK && !mco_radix_sort(pairs, n, 1, 0)) r = MCO_ERROR_OUT_OF_MEMORY;
  size_t unique = 0;
  for (size_t i = 0; r == MCO_OK && i < n; ++i)
    if (i == 0 || pairs[i] != pairs[i - 1]) pairs[unique++] = pairs[i];
  if (r == MCO_OK && !mco_heap_reserve(&q, unique + 1)) r = MCO_ERROR_OUT_OF_MEMORY;
  for (size_t i = 0; r == MCO_OK && i < unique; ++i) {
    uint32_t a = (uint32_t)(pairs[i] >> 32), b = (uint32_t)pairs[i];
    heap_item item = {ward_cost(w2, s2, a, b), a, b};
    heap_push(&q, item); /* reserved */
  }
  free(pairs);
  /* the cheapest pair of patches merges until each component has its budget */
  hfc_state h = {R, C, budget, NULL, NULL, component2, NULL, parent2, w2, s2, NULL};
  budget_rule rule = {component2, left, budget};
  uint32_t a, b;
  for (uint64_t merges = 1; r == MCO_OK && hfc_next_pair(&q, &h, budget_admits, &rule, &a, &b, &r);
       ++merges) {
    left[component2[a]]--;
    hfc_merge(&h, a, b);
    if ((merges & 0xffff) == 0 && in->cancel && in->cancel(in->cancel_user))
      r = MCO_ERROR_CANCELLED;
  }
  free(q.items);
  free(w2);
  free(s2);
  free(left);
  /* clusters numbered in order of their lowest face; dropped components none */
  uint32_t *remap =
      r == MCO_OK ? (uint32_t *)mco_alloc_array((size_t)R + 1, sizeof(uint32_t)) : NULL;
  if (r == MCO_OK && !remap) r = MCO_ERROR_OUT_OF_MEMORY;
  if (r != MCO_OK) {
    free(component2);
    free(parent2);
    free(parent);
    return r;
  }
  memset(remap, 0xff, sizeof(uint32_t) * ((size_t)R + 1));
  uint32_t next = 0;
  for (uint32_t f = 0; f < F; ++f) {
    uint32_t patch = parent[face_cluster[f]];
    if (component2[patch] == MCO_NONE) {
      face_cluster[f] = MCO_NONE;
      continue;
    }
    uint32_t root = mco_uf_find(parent2, patch);
    if (remap[root] == MCO_NONE) remap[root] = next++;
    face_cluster[f] = remap[root];
  }
  free(remap);
  free(component2);
  free(parent2);
  free(parent);
  *cluster_count = next;
  return MCO_OK;
}

/* ---- splitting clusters (the local repair of the dual) ---- */

mco_result mco_cluster_split(const mco_cluster_input *in, uint32_t *face_cluster,
                             uint32_t cluster_count, const uint8_t *selected, uint32_t *new_count) {
  const uint32_t F = in->face_count;
  const mco_topology *t = in->topology;
  uint32_t *offsets = (uint32_t *)mco_calloc_array((size_t)cluster_count + 2, sizeof(uint32_t));
  uint32_t *faces = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  uint8_t *settled = (uint8_t *)mco_calloc_array((size_t)F + 1, 1);
  heap h;
  memset(&h, 0, sizeof h);
  mco_result r = offsets && faces && settled ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  uint32_t count = cluster_count;
  if (r == MCO_OK) {
    /* the faces of each selected cluster, in face order */
    for (uint32_t f = 0; f < F; ++f) {
      uint32_t c = face_cluster[f];
      if (c != MCO_NONE && selected[c]) offsets[c + 1]++;
    }
    for (uint32_t c = 0; c < cluster_count; ++c) offsets[c + 1] += offsets[c];
    for (uint32_t f = 0; f < F; ++f) {
      uint32_t c = face_cluster[f];
      if (c != MCO_NONE && selected[c]) faces[offsets[c]++] = f;
    }
    for (uint32_t c = cluster_count; c > 0; --c) offsets[c] = offsets[c - 1];
    offsets[0] = 0;
  }
  for (uint32_t c = 0; r == MCO_OK && c < cluster_count; ++c) {
    uint32_t begin = offsets[c], end = offsets[c + 1];
    if (!selected[c] || end - begin < 2) continue;
    if (count == MCO_MAX_ELEMENTS) {
      r = MCO_ERROR_TOO_LARGE;
      break;
    }
    /* two seeds far apart: the face farthest from the centroid, and the
       face farthest from that one */
    double z[3] = {0, 0, 0}, total = 0;
    for (uint32_t i = begin; i < end; ++i) {
      const double *x = in->centroid + 3 * (size_t)faces[i];
      double w = in->weight[faces[i]];
      for (int k = 0; k < 3; ++k) z[k] += w * x[k];
      total += w;
    }
    for (int k = 0; k < 3; ++k) z[k] /= total;
    uint32_t a = faces[begin], b = MCO_NONE;
    double da = -1, db = -1;
    for (uint32_t i = begin; i < end; ++i) {
      double d = mco_distance2(in->centroid + 3 * (size_t)faces[i], z);
      if (d > da) a = faces[i], da = d;
    }
    for (uint32_t i = begin; i < end; ++i) {
      if (faces[i] == a) continue;
      double d = mco_distance2(in->centroid + 3 * (size_t)faces[i], in->centroid + 3 * (size_t)a);
      if (d > db) b = faces[i], db = d;
    }
    /* the two halves grown together by shortest paths inside the cluster:
       each face joins the seed it is nearest through the cluster's own
       faces, so both halves are connected */
    uint32_t fresh = count++;
    h.size = 0;
    heap_item ia = {0.0, a, c}, ib = {0.0, b, fresh};
    if (!heap_push(&h, ia) || !heap_push(&h, ib)) r = MCO_ERROR_OUT_OF_MEMORY;
    while (r == MCO_OK && h.size) {
      heap_item top = heap_pop(&h);
      uint32_t f = top.a;
      if (settled[f]) continue;
      settled[f] = 1;
      face_cluster[f] = top.b;
      for (uint32_t j = 0; j < 3; ++j) {
        uint32_t o = t->opposite[3 * (size_t)f + j];
        if (o == MCO_NONE || settled[o / 3] || face_cluster[o / 3] != c) continue;
        heap_item next = {top.key + sqrt(mco_distance2(in->centroid + 3 * (size_t)f,
                                                       in->centroid + 3 * (size_t)(o / 3))),
                          o / 3, top.b};
        if (!heap_push(&h, next)) r = MCO_ERROR_OUT_OF_MEMORY;
      }
    }
    for (uint32_t i = begin; i < end; ++i) settled[faces[i]] = 0;
  }
  free(h.items);
  free(offsets);
  free(faces);
  free(settled);
  *new_count = count;
  return r;
}
