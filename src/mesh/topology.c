/*
 * Topology of a triangle mesh, after docs/method.md section 0.
 *
 * Edges are never stored in a table: they are walked vertex by vertex
 * through the vertex -> corner incidence, each undirected edge met once at
 * its lower vertex with every face corner that uses it. That walk pairs the
 * two half-edges of every edge used by exactly two faces (the face
 * adjacency), counts boundary and non-manifold edges, and finds duplicate
 * faces (faces with the same three vertices share their lowest edge and
 * their third vertex). The same pass finds each vertex's fans from its own
 * corners: the incidence carries each corner's two other vertices, so the
 * walk reads every vertex's faces in order and links two corners wherever
 * their edge is paired, with no second pass and no look-up elsewhere in the
 * mesh (where faces repeat an index, fans are walked through the pairing,
 * corner to corner, whatever the faces' orientation). On a cleaned mesh the pairing
 * keeps only edges whose two faces run them in opposite directions; from it
 * come the edge-connected components, the vertex fans in cyclic order, the
 * boundary loops, and Euler characteristic and genus per component.
 */
#include "mesh/mesh.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const uint32_t next3[3] = {1, 2, 0}, prev3[3] = {2, 0, 1};

/* Sorts values that are all distinct (every caller's are: each holds a
   half-edge or corner of its own). Up to 16 by rank, without branches: a
   vertex's few edge uses come in no order, and a mispredicted branch costs
   more than the comparisons. */
static void sort_u64(uint64_t *u, size_t n) {
  if (n < 2) return;
  if (n > 16) {
    qsort(u, n, sizeof *u, mco_compare_u64);
    return;
  }
  uint64_t copy[16];
  memcpy(copy, u, n * sizeof *u);
  for (size_t i = 0; i < n; ++i) {
    size_t rank = 0;
    for (size_t j = 0; j < n; ++j) rank += copy[j] < copy[i];
    u[rank] = copy[i];
  }
}

size_t mco_vertex_edges(const mco_mesh *mesh, const mco_incidence *inc, uint32_t v,
                        mco_edge_use **scratch, size_t *capacity) {
  uint32_t begin = inc->offsets[v], end = inc->offsets[v + 1];
  size_t need = 2 * (size_t)(end - begin);
  if (need > *capacity) {
    size_t grown = need < 64 ? 64 : need;
    mco_edge_use *p = (mco_edge_use *)mco_realloc_array(*scratch, grown, sizeof(mco_edge_use));
    if (!p) return SIZE_MAX;
    *scratch = p;
    *capacity = grown;
  }
  mco_edge_use *u = *scratch;
  size_t n = 0;
  const uint32_t *idx = mesh->indices;
  for (uint32_t i = begin; i < end; ++i) {
    uint32_t c = inc->corners[i], k = c % 3, f3 = c - k;
    uint32_t next = idx[f3 + next3[k]], prev = idx[f3 + prev3[k]];
    if (next > v) u[n++] = ((uint64_t)next << 32) | c;
    if (prev > v) u[n++] = ((uint64_t)prev << 32) | (f3 + prev3[k]);
  }
  sort_u64(u, n);
  return n;
}

static inline uint32_t third_vertex(const uint32_t *idx, uint32_t h) {
  uint32_t k = h % 3;
  return idx[h - k + prev3[k]];
}

static int push_u32(mco_vec_u32 *v, uint32_t x) {
  if (!mco_vec_u32_grow(v, 1)) return 0;
  v->data[v->size++] = x;
  return 1;
}

/* Faces among uses[0..n) (one edge's uses, in face order) whose third vertex
   is above the edge's: those with the same third vertex are the same face
   again. Counts every repeat after the first and appends it to `found`
   (optional). UINT32_MAX when out of memory. */
static uint32_t find_duplicates(const uint32_t *idx, const mco_edge_use *uses, size_t n, uint32_t w,
                                mco_vec_u32 *found, uint64_t **keys, size_t *key_capacity) {
  uint32_t count = 0;
  if (n <= 32) {
    for (size_t i = 1; i < n; ++i) {
      uint32_t h = MCO_USE_HALFEDGE(uses[i]), t = third_vertex(idx, h);
      if (t <= w) continue;
      for (size_t j = 0; j < i; ++j) {
        uint32_t g = MCO_USE_HALFEDGE(uses[j]);
        if (third_vertex(idx, g) == t && g / 3 != h / 3) {
          ++count;
          if (found && !push_u32(found, h / 3)) return UINT32_MAX;
          break;
        }
      }
    }
    return count;
  }
  if (n > *key_capacity) {
    uint64_t *p = (uint64_t *)mco_realloc_array(*keys, n, sizeof(uint64_t));
    if (!p) return UINT32_MAX;
    *keys = p;
    *key_capacity = n;
  }
  size_t m = 0;
  for (size_t i = 0; i < n; ++i) {
    uint32_t h = MCO_USE_HALFEDGE(uses[i]), t = third_vertex(idx, h);
    if (t > w) (*keys)[m++] = ((uint64_t)t << 32) | (h / 3);
  }
  qsort(*keys, m, sizeof(uint64_t), mco_compare_u64);
  for (size_t i = 1; i < m; ++i) {
    if ((*keys)[i] >> 32 == (*keys)[i - 1] >> 32) {
      ++count;
      if (found && !push_u32(found, (uint32_t)(*keys)[i])) return UINT32_MAX;
    }
  }
  return count;
}

/* One thread's share of the edge walk: the vertices [begin, end). What
   another thread could also touch (union-find sets, duplicate marks) is
   collected here and applied after the join. */
typedef struct walk_job {
  /* each job on cache lines of its own: the jobs' counters sit side by
     side in an array, and one thread counting beside another's counters
     would stall both on every count */
  _Alignas(128) const mco_mesh *mesh;
  mco_incidence *inc;
  uint32_t *opposite;
  const mco_pair_extras *extras;
  uint32_t begin, end;
  int fans_only; /* second pass: walk fans, pairing is done */
  int direct;    /* the only job: apply everything at once (see pair_range) */
  mco_edge_counts counts;
  mco_vec_u32 boundary;   /* pairs (v, w) of boundary edges */
  mco_vec_u32 duplicates; /* faces repeating an earlier one */
  uint32_t multi;
  mco_result result;
} walk_job;

/* Fans of v once all of v's edges are paired, through the pairing (where
   faces may repeat an index); the walker's order, flags and multi-fan count
   as the extras ask. Defined below the walks. */
static uint32_t walk_vertex(const mco_mesh *mesh, mco_incidence *inc, const uint32_t *opposite,
                            const mco_pair_extras *x, mco_fan_walker *walker, uint32_t v);

/* A vertex's edges seen from its own corners, for the walk that finds its
   fans without leaving them: every use of an edge at v, in both directions,
   as (other << 32) | (local << 1 | port), where local is the corner's place
   in v's incidence range and port 0 its edge leaving v, 1 its edge arriving.
   Two uses of an edge paired by the walk link their corners; the fans are
   the chains and cycles of these links. Needs faces without a repeated
   index (each face then has one corner at v). */
typedef struct local_fans {
  uint64_t *uses;  /* 2 per corner */
  uint32_t *link;  /* per (corner, port): (local << 1 | port) across, or MCO_NONE */
  uint32_t *order; /* corners in fan order */
  uint8_t *seen;
  mco_edge_use *group;  /* one edge's uses as (other << 32) | half-edge, for find_duplicates */
  uint32_t *own_ends;   /* ends of v's corners where the incidence has none */
  const uint32_t *ends; /* v's corners' (next, previous) vertices */
  size_t capacity;      /* corners */
} local_fans;

static void local_fans_free(local_fans *l) {
  free(l->uses);
  free(l->link);
  free(l->order);
  free(l->seen);
  free(l->group);
  free(l->own_ends);
  memset(l, 0, sizeof *l);
}

static int local_fans_reserve(local_fans *l, size_t corners) {
  if (corners <= l->capacity) return 1;
  size_t grown = corners < 64 ? 64 : corners + corners / 2;
  local_fans bigger;
  bigger.uses = (uint64_t *)mco_alloc_array(2 * grown, sizeof(uint64_t));
  bigger.link = (uint32_t *)mco_alloc_array(2 * grown, sizeof(uint32_t));
  bigger.order = (uint32_t *)mco_alloc_array(grown, sizeof(uint32_t));
  bigger.seen = (uint8_t *)mco_alloc_array(grown, 1);
  bigger.group = (mco_edge_use *)mco_alloc_array(2 * grown, sizeof(mco_edge_use));
  bigger.own_ends = (uint32_t *)mco_alloc_array(2 * grown, sizeof(uint32_t));
  bigger.capacity = grown;
  if (!bigger.uses || !bigger.link || !bigger.order || !bigger.seen || !bigger.group ||
      !bigger.own_ends) {
    local_fans_free(&bigger);
    return 0;
  }
  local_fans_free(l);
  *l = bigger;
  return 1;
}

/* The half-edge of a use: the corner's edge leaving v, or the one arriving. */
static inline uint32_t use_halfedge(const uint32_t *corners, uint64_t use) {
  uint32_t c = corners[(uint32_t)use >> 1];
  if (!(use & 1)) return c;
  uint32_t k = c % 3;
  return c - k + prev3[k];
}

/* Collects v's uses, those towards higher vertices first, then those
   towards lower ones, each part sorted (two short sorts cost less than one
   long one); *high gets the first part's length. SIZE_MAX when out of
   memory. */
static size_t local_uses(const uint32_t *idx, const mco_incidence *inc, uint32_t v, local_fans *l,
                         size_t *high) {
  const uint32_t *corners = inc->corners + inc->offsets[v];
  uint32_t count = inc->offsets[v + 1] - inc->offsets[v];
  *high = 0;
  if (count == 0) return 0; /* an unused vertex: no uses */
  if (!local_fans_reserve(l, count)) return SIZE_MAX;
  if (inc->ends) {
    l->ends = inc->ends + 2 * (size_t)inc->offsets[v];
  } else {
    for (uint32_t i = 0; i < count; ++i) {
      uint32_t c = corners[i], k = c % 3, f3 = c - k;
      l->own_ends[2 * i] = idx[f3 + next3[k]];
      l->own_ends[2 * i + 1] = idx[f3 + prev3[k]];
    }
    l->ends = l->own_ends;
  }
  const uint32_t *ends = l->ends;
  uint64_t *u = l->uses;
  size_t n = 2 * (size_t)count, hi = 0, lo = n;
  for (uint32_t i = 0; i < 2 * count; ++i) {
    uint64_t use = ((uint64_t)ends[i] << 32) | i; /* i = local << 1 | port */
    if (ends[i] > v)
      u[hi++] = use;
    else
      u[--lo] = use;
    l->link[i] = MCO_NONE;
  }
  sort_u64(u, hi);
  sort_u64(u + hi, n - hi);
  *high = hi;
  return n;
}

/* Walks the fans of v's links: how many, whether one is open, and (with
   order) v's corners fan by fan, as mco_fan_walk gives them on an oriented
   mesh: each fan from its first corner in incidence order, an open
   one from the corner whose edge leaving v is unpaired, then across the
   edges arriving at v. */
static uint32_t local_walk(const uint32_t *corners, uint32_t count, local_fans *l, int *open,
                           uint32_t *order) {
  const uint32_t *link = l->link;
  uint8_t *seen = l->seen;
  uint32_t fans = 0, ordered = 0;
  *open = 0;
  if (count == 0) return 0; /* an unused vertex: no fan */
  memset(seen, 0, count);
  for (uint32_t s = 0; s < count; ++s) {
    if (seen[s]) continue;
    ++fans;
    /* back across the edges leaving v, to the fan's first corner */
    uint32_t cur = s, out = 0;
    for (;;) {
      uint32_t across = link[2 * cur + out];
      if (across == MCO_NONE) {
        *open = 1;
        break;
      }
      uint32_t next = across >> 1;
      if (next == s) { /* closed: start at s */
        cur = s, out = 0;
        break;
      }
      cur = next, out = 1 - (across & 1);
    }
    uint32_t first = cur;
    out = 1 - out;
    do {
      seen[cur] = 1;
      if (order) order[ordered++] = corners[cur];
      uint32_t across = link[2 * cur + out];
      if (across == MCO_NONE) break;
      cur = across >> 1, out = 1 - (across & 1);
    } while (cur != first && !seen[cur]);
  }
  return fans;
}

/* One edge (v, w), w > v, with its k uses (half-edges, in face order):
   counts it, pairs it when two distinct faces use it, and notes boundary
   ends and duplicate faces. 0 when out of memory. */
static int walk_edge(walk_job *job, uint32_t v, uint32_t w, const mco_edge_use *uses, size_t k,
                     mco_vec_u32 *duplicates, uint64_t **keys, size_t *key_capacity) {
  const mco_pair_extras *x = job->extras;
  const uint32_t *idx = job->mesh->indices;
  mco_edge_counts *counts = &job->counts;
  counts->edges++;
  if (k == 1) {
    counts->boundary_edges++;
    if (!x->loop_parent) return 1;
    if (job->direct) {
      mco_uf_union(x->loop_parent, v, w);
      return 1;
    }
    return push_u32(&job->boundary, v) && push_u32(&job->boundary, w);
  }
  if (k == 2) {
    uint32_t a = MCO_USE_HALFEDGE(uses[0]), b = MCO_USE_HALFEDGE(uses[1]);
    if (a / 3 == b / 3) return 1;
    if (job->opposite) {
      job->opposite[a] = b;
      job->opposite[b] = a;
    }
    if (idx[a] == idx[b]) counts->same_direction++;
    if (x->face_parent) {
      if (job->direct)
        mco_uf_union(x->face_parent, a / 3, b / 3);
      else
        mco_uf_union_shared(x->face_parent, a / 3, b / 3);
    }
    uint32_t t = third_vertex(idx, b);
    if (t > w && t == third_vertex(idx, a)) { /* the same face twice */
      counts->duplicate_faces++;
      if (x->duplicate_mark && !push_u32(duplicates, b / 3)) return 0;
    }
    return 1;
  }
  counts->nonmanifold_edges++;
  uint32_t d =
      find_duplicates(idx, uses, k, w, x->duplicate_mark ? duplicates : NULL, keys, key_capacity);
  if (d == UINT32_MAX) return 0;
  counts->duplicate_faces += d;
  return 1;
}

/* With the local walk: v's fans found from its own corners' links, in the
   same pass as its pairing (order, flags and multi-fan count as asked). */
static int walk_local(walk_job *job, uint32_t v, local_fans *l, mco_vec_u32 *duplicates,
                      uint64_t **keys, size_t *key_capacity) {
  const mco_pair_extras *x = job->extras;
  const uint32_t *corners = job->inc->corners + job->inc->offsets[v];
  uint32_t count = job->inc->offsets[v + 1] - job->inc->offsets[v];
  size_t high, n = local_uses(job->mesh->indices, job->inc, v, l, &high);
  if (n == SIZE_MAX) return 0;
  const uint64_t *u = l->uses;
  for (size_t i = 0; i < n;) {
    uint32_t w = MCO_USE_OTHER(u[i]);
    size_t j = i + 1, end = i < high ? high : n;
    while (j < end && MCO_USE_OTHER(u[j]) == w) ++j;
    uint32_t a = (uint32_t)u[i], b = (uint32_t)u[i + 1];
    if (j - i == 2 && a >> 1 != b >> 1) {
      l->link[a] = b;
      l->link[b] = a;
      if (w > v) {
        /* the paired edge, told from v's corners alone: a use's half-edge
           starts at v on port 0, so the two run the same way when their
           ports agree, and its third vertex is the corner's other end */
        job->counts.edges++;
        uint32_t ha = use_halfedge(corners, a), hb = use_halfedge(corners, b);
        if (job->opposite) {
          job->opposite[ha] = hb;
          job->opposite[hb] = ha;
        }
        if ((a & 1) == (b & 1)) job->counts.same_direction++;
        if (x->face_parent) {
          if (job->direct)
            mco_uf_union(x->face_parent, ha / 3, hb / 3);
          else
            mco_uf_union_shared(x->face_parent, ha / 3, hb / 3);
        }
        uint32_t ta = l->ends[a ^ 1], tb = l->ends[b ^ 1];
        if (tb > w && ta == tb) { /* the same face twice */
          job->counts.duplicate_faces++;
          if (x->duplicate_mark && !push_u32(duplicates, hb / 3)) return 0;
        }
      }
    } else if (w > v) {
      for (size_t m = i; m < j; ++m)
        l->group[m - i] = ((uint64_t)w << 32) | use_halfedge(corners, u[m]);
      if (!walk_edge(job, v, w, l->group, j - i, duplicates, keys, key_capacity)) return 0;
    }
    i = j;
  }
  int open;
  uint32_t *order = x->write_order ? l->order : NULL;
  uint32_t fans = local_walk(corners, count, l, &open, order);
  if (x->vertex_flags)
    x->vertex_flags[v] =
        (uint8_t)((open ? MCO_VERTEX_BOUNDARY : 0) | (fans > 1 ? MCO_VERTEX_MULTI_FAN : 0));
  if (order) {
    uint32_t *faces = job->inc->corners + job->inc->offsets[v];
    for (uint32_t i = 0; i < count; ++i) faces[i] = order[i] / 3;
  }
  job->multi += fans > 1;
  return 1;
}

/* 1 when the walk finds each vertex's fans from its own corners, in the
   pairing pass (faces without a repeated index, no fan labels wanted). */
static int walks_locally(const mco_pair_extras *x) {
  return x->walker && !x->walker->degenerate && !x->walker->label;
}

/* The edge walk over [begin, end). With job->direct (one thread for all
   vertices) it joins union-find sets and marks duplicates at once;
   otherwise it collects what another thread could also touch. The fans are
   walked in the same pass where walks_locally() allows, else (direct) as
   soon as each vertex's edges are paired, while its faces are in cache. */
static mco_result pair_range(walk_job *job) {
  const mco_mesh *mesh = job->mesh;
  const mco_pair_extras *x = job->extras;
  mco_edge_use *uses = NULL;
  uint64_t *keys = NULL;
  size_t capacity = 0, key_capacity = 0;
  local_fans l;
  memset(&l, 0, sizeof l);
  mco_vec_u32 found;
  memset(&found, 0, sizeof found);
  mco_vec_u32 *duplicates = job->direct ? &found : &job->duplicates;
  int local = walks_locally(x), ok = 1;
  for (uint32_t v = job->begin; ok && v < job->end; ++v) {
    if (local) {
      ok = walk_local(job, v, &l, duplicates, &keys, &key_capacity);
    } else {
      size_t n = mco_vertex_edges(mesh, job->inc, v, &uses, &capacity);
      if (n == SIZE_MAX) ok = 0;
      for (size_t i = 0; ok && i < n;) {
        uint32_t w = MCO_USE_OTHER(uses[i]);
        size_t j = i + 1;
        while (j < n && MCO_USE_OTHER(uses[j]) == w) ++j;
        ok = walk_edge(job, v, w, uses + i, j - i, duplicates, &keys, &key_capacity);
        i = j;
      }
    }
    if (ok && job->direct) {
      for (size_t m = 0; m < found.size; ++m) x->duplicate_mark[found.data[m]] = 1;
      found.size = 0;
      if (x->walker && !local)
        job->multi += walk_vertex(mesh, job->inc, job->opposite, x, x->walker, v);
    }
  }
  free(uses);
  free(keys);
  free(found.data);
  local_fans_free(&l);
  return ok ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
}

static mco_result fan_range(walk_job *job) {
  const mco_pair_extras *x = job->extras;
  mco_fan_walker walker = *x->walker;
  uint32_t *order = NULL;
  if (x->walker->order) {
    order = (uint32_t *)mco_alloc_array(
        (size_t)mco_incidence_longest(job->inc, job->begin, job->end) + 1, sizeof(uint32_t));
    if (!order) return MCO_ERROR_OUT_OF_MEMORY;
    walker.order = order;
  }
  for (uint32_t v = job->begin; v < job->end; ++v)
    job->multi += walk_vertex(job->mesh, job->inc, job->opposite, x, &walker, v);
  free(order);
  return MCO_OK;
}

static uint32_t walk_vertex(const mco_mesh *mesh, mco_incidence *inc, const uint32_t *opposite,
                            const mco_pair_extras *x, mco_fan_walker *walker, uint32_t v) {
  uint32_t fans = mco_fan_walk(mesh, inc, opposite, v, walker);
  if (x->vertex_flags)
    x->vertex_flags[v] =
        (uint8_t)((walker->open ? MCO_VERTEX_BOUNDARY : 0) | (fans > 1 ? MCO_VERTEX_MULTI_FAN : 0));
  if (x->write_order && walker->order) {
    uint32_t begin = inc->offsets[v], count = inc->offsets[v + 1] - begin;
    for (uint32_t i = 0; i < count; ++i) inc->corners[begin + i] = walker->order[i] / 3;
  }
  return fans > 1;
}

/* One part of mco_parallel: job `part`'s walk. */
static void walk_part(void *ctx, int part, int parts) {
  (void)parts;
  walk_job *job = (walk_job *)ctx + part;
  job->result = job->fans_only ? fan_range(job) : pair_range(job);
}

/* Runs the jobs on threads, one each (the first on the calling thread). */
static mco_result run_jobs(walk_job *jobs, int count) {
  mco_parallel(count, walk_part, jobs);
  mco_result r = MCO_OK;
  for (int i = 0; i < count; ++i)
    if (jobs[i].result != MCO_OK) r = jobs[i].result;
  return r;
}

static mco_result pair_parallel(const mco_mesh *mesh, mco_incidence *inc, uint32_t *opposite,
                                mco_pair_extras *x, mco_edge_counts *counts, int threads) {
  walk_job jobs[MCO_MAX_THREADS];
  memset(jobs, 0, sizeof(jobs[0]) * (size_t)threads);
  /* split the vertices into ranges of about equal corner counts */
  uint64_t total = inc->offsets[mesh->vertex_count];
  uint32_t v = 0;
  for (int t = 0; t < threads; ++t) {
    jobs[t].mesh = mesh;
    jobs[t].inc = inc;
    jobs[t].opposite = opposite;
    jobs[t].extras = x;
    jobs[t].begin = v;
    uint64_t goal = total * (uint64_t)(t + 1) / (uint64_t)threads;
    while (v < mesh->vertex_count && (t == threads - 1 || inc->offsets[v] < goal)) ++v;
    jobs[t].end = v;
  }
  mco_result r = run_jobs(jobs, threads);
  for (int t = 0; r == MCO_OK && t < threads; ++t) {
    counts->edges += jobs[t].counts.edges;
    counts->boundary_edges += jobs[t].counts.boundary_edges;
    counts->nonmanifold_edges += jobs[t].counts.nonmanifold_edges;
    counts->duplicate_faces += jobs[t].counts.duplicate_faces;
    counts->same_direction += jobs[t].counts.same_direction;
    for (size_t i = 0; x->loop_parent && i < jobs[t].boundary.size; i += 2)
      mco_uf_union(x->loop_parent, jobs[t].boundary.data[i], jobs[t].boundary.data[i + 1]);
    for (size_t i = 0; x->duplicate_mark && i < jobs[t].duplicates.size; ++i)
      x->duplicate_mark[jobs[t].duplicates.data[i]] = 1;
  }
  for (int t = 0; t < threads; ++t) {
    free(jobs[t].boundary.data);
    free(jobs[t].duplicates.data);
    jobs[t].fans_only = 1;
    jobs[t].result = MCO_OK;
  }
  if (r != MCO_OK) return r;
  if (walks_locally(x)) {
    for (int t = 0; t < threads; ++t) x->multi_fan_vertices += jobs[t].multi;
    return MCO_OK;
  }
  if (!x->walker) return MCO_OK;
  r = run_jobs(jobs, threads);
  for (int t = 0; t < threads; ++t) x->multi_fan_vertices += jobs[t].multi;
  return r;
}

mco_result mco_pair_halfedges_ex(const mco_mesh *mesh, mco_incidence *inc, uint32_t *opposite,
                                 mco_pair_extras *x, mco_edge_counts *counts) {
  size_t halfedges = (size_t)mesh->face_count * 3;
  if (!opposite && !(x && walks_locally(x))) return MCO_ERROR_INVALID_ARGUMENT;
  if (opposite) memset(opposite, 0xff, halfedges * sizeof(uint32_t));
  memset(counts, 0, sizeof *counts);
  if (x) x->multi_fan_vertices = 0;
  int threads = x ? mco_thread_count(x->threads) : 1;
  /* a walk that labels fans numbers the extra ones in order: one thread */
  if (threads > 1 && mesh->face_count >= 100000 && !(x->walker && x->walker->label))
    return pair_parallel(mesh, inc, opposite, x, counts, threads);
  mco_pair_extras none;
  memset(&none, 0, sizeof none);
  walk_job job;
  memset(&job, 0, sizeof job);
  job.mesh = mesh;
  job.inc = inc;
  job.opposite = opposite;
  job.extras = x ? x : &none;
  job.begin = 0;
  job.end = mesh->vertex_count;
  job.direct = 1;
  mco_result r = pair_range(&job);
  *counts = job.counts;
  if (x) x->multi_fan_vertices = job.multi;
  return r;
}

mco_result mco_pair_halfedges(const mco_mesh *mesh, const mco_incidence *inc, uint32_t *opposite,
                              uint32_t *loop_parent, uint8_t *duplicate_mark,
                              mco_edge_counts *counts) {
  mco_pair_extras x;
  memset(&x, 0, sizeof x);
  x.loop_parent = loop_parent;
  x.duplicate_mark = duplicate_mark;
  return mco_pair_halfedges_ex(mesh, (mco_incidence *)inc, opposite, &x, counts);
}

uint64_t mco_opposite_keep_oriented(const mco_mesh *mesh, uint32_t *opposite) {
  const uint32_t *idx = mesh->indices;
  size_t halfedges = (size_t)mesh->face_count * 3;
  uint64_t removed = 0;
  for (size_t h = 0; h < halfedges; ++h) {
    uint32_t o = opposite[h];
    if (o != MCO_NONE && idx[h] == idx[o]) { /* same direction: not adjacent */
      opposite[h] = MCO_NONE;
      ++removed;
    }
  }
  return removed / 2;
}

uint32_t mco_fan_walk(const mco_mesh *mesh, const mco_incidence *inc, const uint32_t *opposite,
                      uint32_t v, mco_fan_walker *walker) {
  const uint32_t *idx = mesh->indices;
  uint8_t *visited = walker->visited;
  uint32_t fans = 0, ordered = 0, begin = inc->offsets[v], end = inc->offsets[v + 1];
  uint32_t *order = walker->order;
  walker->open = 0;
  for (uint32_t i = begin; i < end; ++i) {
    uint32_t start = inc->corners[i];
    if (visited[start]) continue;
    uint32_t id = fans == 0 ? walker->first_id : (uint32_t)walker->next_id++;
    ++fans;
    uint32_t fan_begin = ordered;
    for (int direction = 0; direction < 2; ++direction) {
      uint32_t c = start, backward_begin = ordered;
      /* forward leaves through the edge arriving at v (counter-clockwise in
         an oriented mesh), backward through the edge leaving v */
      uint32_t k = c % 3, f3 = c - k;
      uint32_t arrived = direction == 0 ? c : f3 + prev3[k];
      for (;;) {
        if (direction == 0 || c != start) {
          visited[c] = 1;
          if (walker->label) walker->label[c] = id;
          /* a degenerate face lists v twice: its corners are one face */
          if (walker->degenerate && (idx[f3 + next3[k]] == v || idx[f3 + prev3[k]] == v)) {
            for (uint32_t j = 0; j < 3; ++j) {
              if (idx[f3 + j] != v) continue;
              visited[f3 + j] = 1;
              if (walker->label) walker->label[f3 + j] = id;
            }
          }
          if (order) order[ordered++] = c;
        }
        uint32_t in = f3 + prev3[k];
        uint32_t leave = arrived == c ? in : c;
        uint32_t o = opposite[leave];
        if (o == MCO_NONE) {
          walker->open = 1;
          break;
        }
        uint32_t ko = o % 3, g3 = o - ko;
        if (idx[o] == v) { /* o leaves v: consistent orientation */
          c = o, k = ko;
        } else {
          k = next3[ko], c = g3 + k;
        }
        f3 = g3;
        if (visited[c]) break;
        arrived = o;
      }
      if (order && direction == 1 && ordered > backward_begin) {
        /* counter-clockwise order is the backward part reversed, then the
           forward part: [F B] -> [rev(B) F] by reversing F, then all */
        for (uint32_t a = fan_begin, b = backward_begin - 1; a < b; ++a, --b) {
          uint32_t x = order[a];
          order[a] = order[b];
          order[b] = x;
        }
        for (uint32_t a = fan_begin, b = ordered - 1; a < b; ++a, --b) {
          uint32_t x = order[a];
          order[a] = order[b];
          order[b] = x;
        }
      }
    }
  }
  return fans;
}

/* Labels faces by edge-connected component (through `opposite`), numbered in
   order of their lowest face. */
static mco_result face_components(const mco_mesh *mesh, const uint32_t *opposite,
                                  uint32_t *component, uint32_t *count) {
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

/* ---- topology of a cleaned mesh ---- */

void mco_topology_free(mco_topology *t) {
  if (!t) return;
  free(t->opposite);
  free(t->face_component);
  free(t->fan_offsets);
  free(t->fan_faces);
  free(t->vertex_flags);
  memset(t, 0, sizeof *t);
}

mco_result mco_incidence_order_fans(const mco_mesh *mesh, mco_incidence *inc,
                                    const uint32_t *opposite, uint8_t *vertex_flags,
                                    uint32_t *multi_fan_vertices) {
  size_t halfedges = (size_t)mesh->face_count * 3;
  uint32_t longest = mco_incidence_longest(inc, 0, mesh->vertex_count), multi = 0;
  uint8_t *visited = (uint8_t *)mco_calloc_array(halfedges + 1, 1);
  uint32_t *order = (uint32_t *)mco_alloc_array((size_t)longest + 1, sizeof(uint32_t));
  if (!visited || !order) {
    free(visited);
    free(order);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  mco_fan_walker walker;
  memset(&walker, 0, sizeof walker);
  walker.visited = visited;
  walker.order = order;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
    uint32_t fans = mco_fan_walk(mesh, inc, opposite, v, &walker);
    multi += fans > 1;
    if (vertex_flags)
      vertex_flags[v] = (uint8_t)((walker.open ? MCO_VERTEX_BOUNDARY : 0) |
                                  (fans > 1 ? MCO_VERTEX_MULTI_FAN : 0));
    uint32_t begin = inc->offsets[v], n = inc->offsets[v + 1] - begin;
    for (uint32_t i = 0; i < n; ++i) inc->corners[begin + i] = order[i] / 3;
  }
  free(visited);
  free(order);
  if (multi_fan_vertices) *multi_fan_vertices = multi;
  return MCO_OK;
}

mco_result mco_topology_finish(const mco_mesh *mesh, mco_incidence *fans, uint32_t *opposite,
                               uint8_t *vertex_flags, uint32_t *face_component,
                               uint32_t component_count, mco_topology *t) {
  memset(t, 0, sizeof *t);
  t->vertex_count = mesh->vertex_count;
  t->face_count = mesh->face_count;
  t->opposite = opposite;
  t->fan_offsets = fans->offsets;
  t->fan_faces = fans->corners;
  fans->offsets = fans->corners = NULL;
  t->vertex_flags = vertex_flags;
  t->face_component = face_component;
  t->component_count = component_count;
  mco_result r = MCO_OK;
  if (!face_component) {
    t->face_component = (uint32_t *)mco_alloc_array((size_t)mesh->face_count + 1, sizeof(uint32_t));
    r = t->face_component ? face_components(mesh, opposite, t->face_component, &t->component_count)
                          : MCO_ERROR_OUT_OF_MEMORY;
  }
  if (r != MCO_OK) mco_topology_free(t);
  return r;
}

mco_result mco_topology_build(const mco_mesh *mesh, mco_topology *t) {
  memset(t, 0, sizeof *t);
  mco_incidence inc;
  memset(&inc, 0, sizeof inc);
  mco_result r = mco_incidence_build(mesh, &inc, 1, 0);
  if (r != MCO_OK) return r;
  uint32_t *opposite =
      (uint32_t *)mco_alloc_array((size_t)mesh->face_count * 3 + 1, sizeof(uint32_t));
  uint8_t *flags = (uint8_t *)mco_calloc_array((size_t)mesh->vertex_count + 1, 1);
  mco_edge_counts counts;
  r = opposite && flags ? mco_pair_halfedges(mesh, &inc, opposite, NULL, NULL, &counts)
                        : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    mco_opposite_keep_oriented(mesh, opposite);
    r = mco_incidence_order_fans(mesh, &inc, opposite, flags, NULL);
  }
  if (r != MCO_OK) {
    free(opposite);
    free(flags);
    mco_incidence_free(&inc);
    return r;
  }
  return mco_topology_finish(mesh, &inc, opposite, flags, NULL, 0, t);
}

/* 1 when no other face uses the edge of half-edge h (in a cleaned mesh, an
   unpaired half-edge is a boundary unless its edge was cut for orientation). */
static int is_boundary_halfedge(const mco_mesh *mesh, const mco_topology *t, uint32_t h) {
  const uint32_t *idx = mesh->indices;
  uint32_t a = idx[h], b = idx[mco_halfedge_next(h)];
  for (uint32_t i = t->fan_offsets[a]; i < t->fan_offsets[a + 1]; ++i) {
    uint32_t f = t->fan_faces[i];
    if (f == h / 3) continue;
    if (idx[3 * (size_t)f] == b || idx[3 * (size_t)f + 1] == b || idx[3 * (size_t)f + 2] == b)
      return 0;
  }
  return 1;
}

mco_result mco_topology_describe(const mco_mesh *mesh, const mco_topology *t, mco_mesh_stats *stats,
                                 mco_component **components, uint32_t *component_count) {
  mco_component *list =
      (mco_component *)mco_calloc_array((size_t)t->component_count + 1, sizeof(mco_component));
  uint32_t *loop_parent =
      (uint32_t *)mco_alloc_array((size_t)mesh->vertex_count + 1, sizeof(uint32_t));
  uint8_t *on_boundary = (uint8_t *)mco_calloc_array((size_t)mesh->vertex_count + 1, 1);
  if (!list || !loop_parent || !on_boundary) {
    free(list);
    free(loop_parent);
    free(on_boundary);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  const uint32_t *idx = mesh->indices;
  const double *P = mesh->positions;
  mco_mesh_stats s;
  memset(&s, 0, sizeof s);
  s.vertices = mesh->vertex_count;
  s.faces = mesh->face_count;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) loop_parent[v] = v;
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    mco_component *c = &list[t->face_component[f]];
    c->faces++;
    const uint32_t *tri = idx + 3 * (size_t)f;
    double area =
        mco_triangle_area(P + 3 * (size_t)tri[0], P + 3 * (size_t)tri[1], P + 3 * (size_t)tri[2]);
    c->area += area;
    s.area += area;
    s.zero_area_faces += area == 0;
    const uint32_t *opp = t->opposite + 3 * (size_t)f;
    if (opp[0] != MCO_NONE && opp[1] != MCO_NONE && opp[2] != MCO_NONE) continue;
    for (uint32_t k = 0; k < 3; ++k) {
      if (opp[k] != MCO_NONE || !is_boundary_halfedge(mesh, t, 3 * f + k)) continue;
      c->boundary_edges++;
      uint32_t a = tri[k], b = tri[k == 2 ? 0 : k + 1];
      on_boundary[a] = on_boundary[b] = 1;
      mco_uf_union(loop_parent, a, b);
    }
  }
  int have_box = 0;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
    if (t->fan_offsets[v + 1] == t->fan_offsets[v]) continue;
    s.referenced_vertices++;
    list[t->face_component[t->fan_faces[t->fan_offsets[v]]]].vertices++;
    for (int k = 0; k < 3; ++k) {
      double x = P[3 * (size_t)v + (size_t)k];
      if (!have_box || x < s.bbox_min[k]) s.bbox_min[k] = x;
      if (!have_box || x > s.bbox_max[k]) s.bbox_max[k] = x;
    }
    have_box = 1;
  }
  for (uint32_t v = 0; v < mesh->vertex_count; ++v)
    if (on_boundary[v] && mco_uf_find(loop_parent, v) == v)
      list[t->face_component[t->fan_faces[t->fan_offsets[v]]]].boundary_loops++;
  for (uint32_t i = 0; i < t->component_count; ++i) {
    mco_component *c = &list[i];
    c->edges = (3 * (uint64_t)c->faces + c->boundary_edges) / 2;
    c->euler_characteristic = (int64_t)c->vertices - (int64_t)c->edges + (int64_t)c->faces;
    c->genus = (int32_t)((2 - (int64_t)c->boundary_loops - c->euler_characteristic) / 2);
    s.edges += c->edges;
    s.boundary_edges += c->boundary_edges;
    s.boundary_loops += c->boundary_loops;
  }
  s.components = s.edge_components = t->component_count;
  s.euler_characteristic = (int64_t)s.referenced_vertices - (int64_t)s.edges + (int64_t)s.faces;
  free(loop_parent);
  free(on_boundary);
  if (stats) *stats = s;
  if (components) {
    *components = list;
    *component_count = t->component_count;
  } else {
    free(list);
  }
  return MCO_OK;
}

mco_result mco_mesh_components(const mco_mesh *mesh, mco_component **components, uint32_t *count) {
  if (!mesh || !components || !count) return MCO_ERROR_INVALID_ARGUMENT;
  *components = NULL;
  *count = 0;
  for (size_t i = 0; i < (size_t)mesh->face_count * 3; ++i)
    if (mesh->indices[i] >= mesh->vertex_count) return MCO_ERROR_INVALID_ARGUMENT;
  mco_topology t;
  mco_result r = mco_topology_build(mesh, &t);
  if (r != MCO_OK) return r;
  r = mco_topology_describe(mesh, &t, NULL, components, count);
  mco_topology_free(&t);
  return r;
}
