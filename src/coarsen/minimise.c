/*
 * The minimisation of the energy (docs/method.md sections 3 and 5):
 * F = sum_i sum_{k in C_i} |T_k| |x_k - z_i|^2, the discrete CCVT energy of
 * "3D Mesh Coarsening via Uniform Clustering" (its eq. 2; the energy of
 * Valette and Chassery's approximated centroidal Voronoi diagrams, 2004),
 * lowered by moving single faces across cluster edges, the paper's four
 * cases made exact (docs/method.md section 5) as ACVD does.
 * Each move is accepted only when its exact energy change (counting the
 * shift of both centroids, and the sharp edges' penalty) is below -eps, and
 * when it keeps what makes the dual manifold (section 6): both clusters
 * topological disks (moves.h), three neighbours at least, one stretch of
 * input boundary per cluster, one stretch of common boundary per pair
 * (stretch ends counted at the vertices where three clusters meet, in the
 * contacts kept here); the sums are updated at once (the paper updates the
 * centroids after a pass), so that F decreases strictly at every pass that
 * moves.
 */
#include "coarsen/moves.h"

#include <stdlib.h>
#include <string.h>

/* Moving face f from cluster p to cluster q keeps both of the same
   topology (docs/method.md section 6: clusters stay topological disks). */
static int keeps_topology(const mco_cluster_input *in, const uint32_t *cluster, uint32_t f,
                          uint32_t p, uint32_t q) {
  return mco_meets_along_one_arc(in, cluster, f, q, 0) &&
         mco_meets_along_one_arc(in, cluster, f, p, 1);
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

void mco_contacts_free(mco_contacts *ct) {
  mco_pair_table_free(&ct->pairs);
  free(ct->neighbours);
  free(ct->boundary);
  free(ct->runs);
  memset(ct, 0, sizeof *ct);
}

static uint32_t contact_count(const mco_contacts *ct, uint32_t a, uint32_t b) {
  const uint32_t *v = mco_pair_find(&ct->pairs, mco_pair_key(a, b));
  return v ? v[0] : 0;
}

/* Adds delta (+-1) to the pair's edge count, keeping the neighbour counts. */
static int contact_add(mco_contacts *ct, uint32_t a, uint32_t b, int delta) {
  uint32_t *v = mco_pair_counts(&ct->pairs, mco_pair_key(a, b));
  if (!v) return 0;
  uint32_t before = v[0];
  v[0] = (uint32_t)((int64_t)before + delta);
  if (before == 0 && v[0] > 0) ct->neighbours[a]++, ct->neighbours[b]++;
  if (before > 0 && v[0] == 0) ct->neighbours[a]--, ct->neighbours[b]--;
  return 1;
}

/* Adds delta to the stretch ends of the pair with key `key`. */
static int ends_add(mco_contacts *ct, uint64_t key, int delta) {
  return mco_pair_add(&ct->pairs, key, 1, delta);
}

static uint32_t ends_count(const mco_contacts *ct, uint64_t key) {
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
    uint32_t c = mco_cluster_after(cluster, t->fan_faces[i], f, q);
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
   mco_contacts_build: the change is still right to apply, not to trust). */
typedef struct end_changes {
  uint64_t keys[6 * MAX_ENDS];
  int delta[6 * MAX_ENDS];
  uint32_t count;
} end_changes;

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
        n = 0; /* as mco_contacts_build counts it: nothing */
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
static int keeps_stretches(const mco_contacts *ct, const end_changes *ch) {
  for (uint32_t i = 0; i < ch->count; ++i)
    if (ch->delta[i] > 0 && ends_count(ct, ch->keys[i]) + (uint32_t)ch->delta[i] > 2) return 0;
  return 1;
}

static int apply_stretch_ends(mco_contacts *ct, const end_changes *ch) {
  for (uint32_t i = 0; i < ch->count; ++i)
    if (ch->delta[i] && !ends_add(ct, ch->keys[i], ch->delta[i])) return 0;
  return 1;
}

int mco_contacts_join(const mco_cluster_input *in, const uint32_t *cluster, mco_contacts *ct,
                      uint32_t f, uint32_t q, int test, int apply) {
  end_changes ch;
  int followed = stretch_ends_change(in, cluster, f, q, &ch);
  if (test && !(followed && keeps_stretches(ct, &ch))) return 0;
  if (!apply) return 1;
  int dp, dq;
  mco_runs_change(in, cluster, f, MCO_NONE, q, &dp, &dq);
  ct->runs[q] = (uint32_t)((int64_t)ct->runs[q] + dq);
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = in->topology->opposite[3 * (size_t)f + j];
    if (o == MCO_NONE) continue;
    uint32_t y = cluster[o / 3];
    if (y != MCO_NONE && y != q && !contact_add(ct, q, y, 1)) return -1;
  }
  return apply_stretch_ends(ct, &ch) ? 1 : -1;
}

/* Applies the move of f from p to q to the contacts. */
static int contacts_move(mco_contacts *ct, const mco_cluster_input *in, const uint32_t *cluster,
                         uint32_t f, uint32_t p, uint32_t q) {
  const uint32_t *opposite = in->topology->opposite;
  int dp, dq;
  mco_runs_change(in, cluster, f, p, q, &dp, &dq);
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

mco_result mco_contacts_build(const mco_cluster_input *in, const uint32_t *cluster,
                              uint32_t cluster_count, mco_contacts *ct) {
  memset(ct, 0, sizeof *ct);
  int have_pairs = mco_pair_table_init(&ct->pairs, 2, 16 * (size_t)cluster_count);
  ct->neighbours = (uint32_t *)mco_calloc_array((size_t)cluster_count + 1, sizeof(uint32_t));
  ct->boundary = (uint32_t *)mco_calloc_array((size_t)cluster_count + 1, sizeof(uint32_t));
  ct->runs = (uint32_t *)mco_calloc_array((size_t)cluster_count + 1, sizeof(uint32_t));
  if (!have_pairs || !ct->neighbours || !ct->boundary || !ct->runs) {
    mco_contacts_free(ct);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  const uint32_t *opposite = in->topology->opposite;
  for (size_t h = 0; h < 3 * (size_t)in->face_count; ++h) {
    uint32_t p = cluster[h / 3];
    if (p == MCO_NONE) continue;
    uint32_t o = opposite[h];
    if (o == MCO_NONE) {
      ct->boundary[p]++;
      ct->runs[p] += cluster[mco_boundary_prev(in, (uint32_t)h) / 3] != p;
      continue;
    }
    uint32_t q = cluster[o / 3];
    if (o < h || q == p || q == MCO_NONE) continue;
    if (!contact_add(ct, p, q, 1)) {
      mco_contacts_free(ct);
      return MCO_ERROR_OUT_OF_MEMORY;
    }
  }
  uint64_t keys[MAX_ENDS];
  for (uint32_t v = 0; v < in->topology->vertex_count; ++v) {
    uint32_t n = vertex_ends(in, cluster, v, MCO_NONE, 0, keys);
    for (uint32_t i = 0; i < n && n <= MAX_ENDS; ++i)
      if (!ends_add(ct, keys[i], 1)) {
        mco_contacts_free(ct);
        return MCO_ERROR_OUT_OF_MEMORY;
      }
  }
  return MCO_OK;
}

/* 1 when moving face f from p to q leaves every cluster that loses a
   neighbour at least three (two when it touches the input boundary). */
static int keeps_neighbours(const mco_cluster_input *in, const uint32_t *cluster,
                            const mco_contacts *ct, uint32_t f, uint32_t p, uint32_t q) {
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
  mco_runs_change(in, cluster, f, p, q, &dp, &dq);
  if (dp > 0 && (int64_t)ct->runs[p] + dp > 1) return 0;
  if (dq > 0 && (int64_t)ct->runs[q] + dq > 1) return 0;
  return 1;
}

/* The minimisation's contacts kept between calls. */
struct mco_cluster_contacts {
  mco_contacts ct;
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
  mco_contacts_free(&k->ct);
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

/* F as the sums give it: every cluster's energy and the sharp edges'
   penalty. */
static double total_energy(const mco_cluster_input *in, const uint32_t *cluster,
                           const cluster_sums *c, uint32_t cluster_count) {
  double energy = sharp_total(in, cluster);
  for (uint32_t i = 0; i < cluster_count; ++i)
    if (c->faces[i]) energy += cluster_energy(c, i);
  return energy;
}

/* The contacts the minimisation starts from, into the kept ones
   (progress->contacts) or else `own`: those kept, followed from the
   clusters they were left at where those are progress->contacts_from;
   else made from nothing. */
static mco_result start_contacts(const mco_cluster_input *in, const uint32_t *cluster,
                                 uint32_t cluster_count, const mco_cluster_progress *progress,
                                 mco_contacts *own) {
  mco_cluster_contacts *kept = progress->contacts;
  mco_result r = MCO_ERROR_INVALID_ARGUMENT;
  if (kept && kept->built && progress->contacts_from &&
      labels_fingerprint(progress->contacts_from, in->face_count) == kept->fingerprint) {
    kept->built = 0;
    r = contacts_follow(in, progress->contacts_from, cluster, cluster_count, kept);
  }
  if (r != MCO_ERROR_INVALID_ARGUMENT) return r;
  if (kept) mco_contacts_free(&kept->ct), kept->clusters = 0;
  r = mco_contacts_build(in, cluster, cluster_count, kept ? &kept->ct : own);
  if (kept && r == MCO_OK) kept->clusters = cluster_count;
  return r;
}

/* The cluster across one of face f's edges to which moving f from its
   cluster p lowers F most, by more than eps (dF of docs/method.md section
   3, with the sharp edges' penalty), that edge in *edge; MCO_NONE where no
   move does. */
static uint32_t best_move(const mco_cluster_input *in, const uint32_t *opposite,
                          const uint32_t *cluster, cluster_sums c, uint32_t f, uint32_t p,
                          double eps, uint32_t *edge) {
  const double *x = in->centroid + 3 * (size_t)f;
  double w = in->weight[f];
  const double *sp = c.s + 3 * (size_t)p;
  double zp[3] = {sp[0] / c.w[p], sp[1] / c.w[p], sp[2] / c.w[p]};
  double wp = c.w[p] - w;
  if (!(wp > 0)) return MCO_NONE;
  double leave = w * c.w[p] / wp * mco_distance2(x, zp);
  double best = -eps;
  uint32_t best_q = MCO_NONE;
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = opposite[3 * (size_t)f + j];
    if (o == MCO_NONE) continue;
    uint32_t q = cluster[o / 3];
    if (q == p || q == MCO_NONE) continue;
    const double *sq = c.s + 3 * (size_t)q;
    double zq[3] = {sq[0] / c.w[q], sq[1] / c.w[q], sq[2] / c.w[q]};
    double de = w * c.w[q] / (c.w[q] + w) * mco_distance2(x, zq) - leave;
    if (in->sharp) de += sharp_change(in, cluster, f, p, q);
    if (de < best) best = de, best_q = q, *edge = j;
  }
  return best_q;
}

/* Whether moving face f from p to q (across f's edge j) keeps what a move
   must keep (docs/method.md section 5): with keep_topology, both clusters
   disks, every cluster's neighbours and stretches of boundary (the
   stretch ends the move changes into *changes); else p connected. */
static int may_move(const mco_cluster_input *in, const uint32_t *cluster, const mco_contacts *ct,
                    uint32_t f, uint32_t p, uint32_t q, uint32_t j, end_changes *changes) {
  if (!in->keep_topology) return keeps_connected(in, cluster, f, j, p);
  return keeps_topology(in, cluster, f, p, q) && keeps_neighbours(in, cluster, ct, f, p, q) &&
         stretch_ends_change(in, cluster, f, q, changes) && keeps_stretches(ct, changes);
}

/* Face f moved from p to q: the sums at once, its label, and f and its
   neighbours marked for the next pass. */
static void move_face(const mco_cluster_input *in, const uint32_t *opposite, uint32_t *cluster,
                      cluster_sums c, uint32_t f, uint32_t p, uint32_t q, uint8_t *next) {
  const double *x = in->centroid + 3 * (size_t)f;
  double w = in->weight[f];
  double wx[3] = {w * x[0], w * x[1], w * x[2]},
         wxx = w * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  c.w[p] -= w, c.w[q] += w;
  for (int k = 0; k < 3; ++k) c.s[3 * (size_t)p + k] -= wx[k], c.s[3 * (size_t)q + k] += wx[k];
  c.q[p] -= wxx, c.q[q] += wxx;
  c.faces[p]--, c.faces[q]++;
  cluster[f] = q;
  next[f] = 1;
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = opposite[3 * (size_t)f + j];
    if (o != MCO_NONE) next[o / 3] = 1;
  }
}

/* One pass over the active faces, in index order, each moved where that
   lowers F and keeps the clusters valid; *moves counts the moves. The sums'
   arrays and the opposites come as values, which the pass's stores to its
   marks (bytes, which may alias anything) cannot change: they are not
   loaded again for every face. */
static mco_result minimise_pass(const mco_cluster_input *in, uint32_t *cluster, cluster_sums c,
                                mco_contacts *ct, const uint8_t *active, uint8_t *next, double eps,
                                uint64_t *moves) {
  const uint32_t F = in->face_count, *opposite = in->topology->opposite;
  end_changes changes;
  uint64_t moved = 0;
  for (uint32_t f = 0; f < F; ++f) {
    uint64_t word;
    if (!(f & 7) && f + 8 <= F && (memcpy(&word, active + f, 8), !word)) {
      f += 7; /* eight faces not to visit */
      continue;
    }
    if (!active[f]) continue;
    uint32_t p = cluster[f], j = 0;
    if (p == MCO_NONE || c.faces[p] <= 1) continue;
    uint32_t q = best_move(in, opposite, cluster, c, f, p, eps, &j);
    if (q == MCO_NONE || !may_move(in, cluster, ct, f, p, q, j, &changes)) continue;
    if (in->keep_topology &&
        (!contacts_move(ct, in, cluster, f, p, q) || !apply_stretch_ends(ct, &changes))) {
      *moves = moved;
      return MCO_ERROR_OUT_OF_MEMORY;
    }
    move_face(in, opposite, cluster, c, f, p, q, next);
    ++moved;
  }
  *moves = moved;
  return MCO_OK;
}

mco_result mco_cluster_minimize(const mco_cluster_input *in, uint32_t *cluster,
                                uint32_t cluster_count, uint32_t max_passes,
                                mco_cluster_progress *progress) {
  const uint32_t F = in->face_count;
  cluster_sums c;
  int have_sums = sums_alloc(&c, cluster_count);
  uint8_t *active = (uint8_t *)mco_alloc_array((size_t)F + 1, 1),
          *next = (uint8_t *)mco_calloc_array((size_t)F + 1, 1);
  mco_result r = have_sums && active && next ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  mco_contacts own;
  memset(&own, 0, sizeof own);
  mco_cluster_contacts *kept = progress->contacts;
  mco_contacts *ct = kept ? &kept->ct : &own;
  if (r == MCO_OK && in->keep_topology)
    r = start_contacts(in, cluster, cluster_count, progress, &own);
  if (r == MCO_OK) {
    if (progress->start_active)
      memcpy(active, progress->start_active, F);
    else
      memset(active, 1, F);
    sums_add_all(in, cluster, &c);
    double energy = total_energy(in, cluster, &c, cluster_count);
    progress->energy_initial = energy;
    progress->passes = 0;
    progress->moves = 0;
    double eps = 1e-12 * (energy > 0 ? energy : 1);
    for (uint32_t pass = 0; pass < max_passes; ++pass) {
      uint64_t moves = 0;
      r = minimise_pass(in, cluster, c, ct, active, next, eps, &moves);
      if (r != MCO_OK) break;
      energy = total_energy(in, cluster, &c, cluster_count);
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
    mco_contacts_free(&own);
  return r;
}
