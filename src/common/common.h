/*
 * The foundations every other folder of src/ builds on (and nothing else of
 * src/): results and errors, checked allocation and growable arrays, the
 * public mesh's arrays, the mesh builder, geometry kernels, mixing
 * (SplitMix64), sorting, a table of unordered pairs, a heap, union-find,
 * threads, the clock and the labels' palette. Every module of the library includes this header.
 */
#ifndef MCO_COMMON_H
#define MCO_COMMON_H

#include "meshcoarsen.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#define MCO_NONE 0xffffffffu
#define MCO_MAX_ELEMENTS 0xfffffffeu

#if defined(__GNUC__)
#define MCO_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define MCO_PRINTF(a, b)
#endif

/* ---- errors ---- */

/* Fills `error` (if not NULL) and returns `code`. line 0 / offset -1: unknown. */
mco_result mco_fail(mco_error *error, mco_result code, const char *file, int64_t line,
                    int64_t offset, const char *format, ...) MCO_PRINTF(6, 7);
void mco_error_clear(mco_error *error, const char *file);
/* The text of errno value e (strerror's, without its shared buffer), in
   buf (size bytes) or a constant string. */
const char *mco_error_text(int e, char *buf, size_t size);

/* ---- allocation: every size is overflow-checked ---- */

void *mco_alloc_array(size_t count, size_t size);            /* NULL on overflow or failure */
void *mco_calloc_array(size_t count, size_t size);           /* zeroed */
void *mco_realloc_array(void *p, size_t count, size_t size); /* NULL on failure, p kept */

/* A growable array of 32-bit values or doubles that grows as data arrives,
   never from a count read in a file. */
typedef struct mco_vec_u32 {
  uint32_t *data;
  size_t size, capacity;
} mco_vec_u32;
typedef struct mco_vec_f64 {
  double *data;
  size_t size, capacity;
} mco_vec_f64;
int mco_vec_u32_reserve(mco_vec_u32 *v, size_t capacity); /* 0 on failure */
int mco_vec_f64_reserve(mco_vec_f64 *v, size_t capacity);
int mco_vec_u32_grow(mco_vec_u32 *v, size_t extra); /* room for `extra` more */
int mco_vec_f64_grow(mco_vec_f64 *v, size_t extra);

/* ---- the mesh builder (readers, the demo surface) ---- */

typedef struct mco_builder {
  mco_vec_f64 positions;
  mco_vec_u32 indices;
  mco_vec_u32 polygon; /* scratch for one polygon */
  int indices_checked; /* the reader checked every index against the vertex count */
} mco_builder;
void mco_builder_free(mco_builder *b);
/* Appends the fan triangulation of b->polygon (n >= 3). 0 on out of memory. */
int mco_builder_emit_polygon(mco_builder *b);
/* Moves the arrays into `mesh` (after checking every index < vertex count). */
mco_result mco_builder_finish(mco_builder *b, mco_mesh *mesh, const char *name, mco_error *error);

/* ---- geometry ---- */

static inline double mco_triangle_area(const double *a, const double *b, const double *c) {
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

static inline double mco_dot3(const double *a, const double *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* |a - b|^2 */
static inline double mco_distance2(const double *a, const double *b) {
  double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  return mco_dot3(d, d);
}

#define MCO_PI 3.14159265358979323846

/* D, the diameter of a disk of area / clusters: a cluster's size (0 for no
   clusters). */
static inline double mco_cluster_diameter(double area, uint32_t clusters) {
  return clusters ? 2 * sqrt(area / (MCO_PI * clusters)) : 0;
}

/* Half-edge (or corner) h = 3 f + k of a triangle mesh: the next and the
   previous of its face, counter-clockwise. */
static inline size_t mco_halfedge_next(size_t h) { return h - h % 3 + (h % 3 + 1) % 3; }
static inline size_t mco_halfedge_prev(size_t h) { return h - h % 3 + (h % 3 + 2) % 3; }

/* The length of half-edge h's edge (corner h % 3 to the next of face h / 3). */
static inline double mco_halfedge_length(const mco_mesh *m, size_t h) {
  const uint32_t *t = m->indices + h - h % 3;
  return sqrt(mco_distance2(m->positions + 3 * (size_t)t[h % 3],
                            m->positions + 3 * (size_t)t[(h + 1) % 3]));
}

/* The cosine of the angle at a of triangle a b c (not clamped), or 1, the
   cosine of no angle, when an edge at a has no length. */
static inline double mco_corner_cosine(const double *a, const double *b, const double *c) {
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double uu = mco_dot3(u, u), ww = mco_dot3(w, w);
  if (!(uu > 0) || !(ww > 0)) return 1;
  return mco_dot3(u, w) / sqrt(uu * ww);
}

/* The angle at a of triangle a b c, in radians (0 when an edge at a has no
   length: acos(1) is exactly +0, IEEE 754 and C11 Annex F). */
static inline double mco_corner_angle(const double *a, const double *b, const double *c) {
  double cosine = mco_corner_cosine(a, b, c);
  return acos(cosine < -1 ? -1 : cosine > 1 ? 1 : cosine);
}

/* n = (b - a) x (c - a): twice the area, along the normal. */
static inline void mco_triangle_normal(const double *a, const double *b, const double *c,
                                       double *n) {
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  n[0] = u[1] * v[2] - u[2] * v[1];
  n[1] = u[2] * v[0] - u[0] * v[2];
  n[2] = u[0] * v[1] - u[1] * v[0];
}

/* Q = 6 / sqrt(3) * area / (half-perimeter * longest edge) of triangle
   a b c, and its smallest angle in degrees (geometry.c). */
void mco_triangle_shape(const double *a, const double *b, const double *c, double *q,
                        double *smallest_angle_degrees);
/* The smallest angle of triangle a b c in radians, 0 when an edge has no
   length (geometry.c). */
double mco_triangle_smallest_angle(const double *a, const double *b, const double *c);
/* The flip of edge u v, between triangles u v x and v u y, into u y x and
   y v x: 0 when a new triangle turns over against the pair's normal, else
   1 with the pair's smallest angle before and after, and (when `cosines`
   is not NULL) the cosines between the two triangles' normals before and
   after (geometry.c). */
int mco_flip_geometry(const double *u, const double *v, const double *x, const double *y,
                      double *old_angle, double *new_angle, double *cosines);

/* The point of segment a b nearest p, into q; returns the squared distance
   (geometry.c). */
double mco_segment_closest(const double *p, const double *a, const double *b, double *q);

/* log x and e^x to within 5 units in the last place, by additions,
   multiplications and divisions only: the same bits on every machine and C
   library (glibc picks its own variants by processor, and the WebAssembly
   build has musl's), where the stages' decisions depend on them. */
double mco_log(double x);
double mco_exp(double x);

/* The position of corner k of face f of mesh m. */
static inline const double *mco_face_vertex(const mco_mesh *m, uint32_t f, int k) {
  return m->positions + 3 * (size_t)m->indices[3 * (size_t)f + (size_t)k];
}

/* The centroid of face f of mesh, the mean of its corners. */
static inline void mco_face_centroid(const mco_mesh *mesh, uint32_t f, double *x) {
  const uint32_t *t = mesh->indices + 3 * (size_t)f;
  const double *a = mesh->positions + 3 * (size_t)t[0], *b = mesh->positions + 3 * (size_t)t[1],
               *c = mesh->positions + 3 * (size_t)t[2];
  for (int k = 0; k < 3; ++k) x[k] = (a[k] + b[k] + c[k]) / 3;
}

/* The point q of triangle abc closest to p (Ericson, Real-Time Collision
   Detection, 5.1.5); returns |p - q|^2. */
double mco_triangle_closest(const double *p, const double *a, const double *b, const double *c,
                            double *q);

/* ---- pictures ---- */

/* The colour of cluster (or label) `label`, the same in every output that
   shows clusters (palette.c). */
void mco_label_colour(uint32_t label, uint8_t rgb[3]);

/* ---- mixing ---- */

/* SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number
   generators", 2014): x advanced by the golden-ratio increment, then mixed;
   the seeds, samples and hashes of the library all come from it. */
#define MCO_GOLDEN_GAMMA 0x9e3779b97f4a7c15ull
static inline uint64_t mco_splitmix64(uint64_t x) {
  x += MCO_GOLDEN_GAMMA;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
/* The next value of the SplitMix64 sequence at *state (advanced). */
static inline uint64_t mco_splitmix_next(uint64_t *state) {
  uint64_t x = mco_splitmix64(*state);
  *state += MCO_GOLDEN_GAMMA;
  return x;
}

/* ---- sorting ---- */

/* qsort's comparison of uint64_t values, and of uint32_t ones. */
int mco_compare_u64(const void *a, const void *b);
int mco_compare_u32(const void *a, const void *b);
/* Sorts n records of `words` uint64_t each by their word `key`, ascending
   and stable (radix sort, one pass per byte in which the keys differ); 0
   out of memory (records unchanged). */
int mco_radix_sort(uint64_t *records, size_t n, size_t words, size_t key);
/* Morton order of points on a grid of 1024 cells an axis over the box
   [lo, lo + extent]: the 30-bit code of `point` (clamped into the box). */
uint64_t mco_morton_code(const double point[3], const double lo[3], double extent);

/* An unordered pair of indices as one value, low << 32 | high: pairs sort
   by their lower index, then their higher; mco_pair_low and mco_pair_high
   give them back. */
static inline uint64_t mco_pair_ordered(uint32_t a, uint32_t b) {
  return a < b ? ((uint64_t)a << 32) | b : ((uint64_t)b << 32) | a;
}
static inline uint32_t mco_pair_low(uint64_t pair) { return (uint32_t)(pair >> 32); }
static inline uint32_t mco_pair_high(uint64_t pair) { return (uint32_t)pair; }

/* The same as the key of a pair table, never 0 (which marks an empty
   slot): mco_pair_ordered + 1, in the same order. */
static inline uint64_t mco_pair_key(uint32_t a, uint32_t b) { return mco_pair_ordered(a, b) + 1; }

/* ---- a table of unordered pairs (pair_table.c) ----
   Open addressing keyed by mco_pair_key, hashed with mco_splitmix64; each
   pair holds `values` counts (0 to 2), zero when it is added (a slot's
   counts are zero until a pair takes it). When half
   the slots are taken it is made again with room for four times the pairs
   still live, and those whose counts are all zero go (in a table of no
   counts every pair stays). */
typedef struct mco_pair_table {
  uint64_t *keys;   /* per slot: 0 where empty */
  uint32_t *counts; /* per slot, `values` of them (NULL for none) */
  size_t size;      /* slots, a power of two */
  size_t used;      /* slots with a key */
  int values;       /* counts per pair, 0 to 2 */
} mco_pair_table;
/* An empty table of `slots` slots at least (64 at least); 0 out of memory
   (then size 0). */
int mco_pair_table_init(mco_pair_table *t, int values, size_t slots);
void mco_pair_table_free(mco_pair_table *t);
/* The table made again (see above); 0 out of memory (the table kept). */
int mco_pair_table_grow(mco_pair_table *t);

/* The slot that holds `key`, or the empty one where it would go. */
static inline size_t mco_pair_slot(const mco_pair_table *t, uint64_t key) {
  size_t mask = t->size - 1, i = (size_t)mco_splitmix64(key) & mask;
  while (t->keys[i] && t->keys[i] != key) i = (i + 1) & mask;
  return i;
}

/* 1 when the pair is in the table. */
static inline int mco_pair_has(const mco_pair_table *t, uint64_t key) {
  return t->keys[mco_pair_slot(t, key)] != 0;
}

/* The pair's counts (in a table with counts), or NULL when it is not in
   the table. */
static inline uint32_t *mco_pair_find(const mco_pair_table *t, uint64_t key) {
  size_t i = mco_pair_slot(t, key);
  return t->keys[i] ? t->counts + i * (size_t)t->values : NULL;
}

/* The slot of the pair, added first where it is not in the table (its
   counts are zero: they are until a pair takes the slot); (size_t)-1 out
   of memory. */
static inline size_t mco_pair_insert(mco_pair_table *t, uint64_t key) {
  if (2 * (t->used + 1) > t->size && !mco_pair_table_grow(t)) return (size_t)-1;
  size_t i = mco_pair_slot(t, key);
  if (!t->keys[i]) t->keys[i] = key, t->used++;
  return i;
}

/* The pair's counts (in a table with counts), the pair added first where
   it is not in the table; NULL out of memory. */
static inline uint32_t *mco_pair_counts(mco_pair_table *t, uint64_t key) {
  size_t i = mco_pair_insert(t, key);
  return i == (size_t)-1 ? NULL : t->counts + i * (size_t)t->values;
}

/* Adds delta to the pair's count `value` (in a table of no counts, only
   the pair), the pair added first where it is not in the table; 0 out of
   memory. */
static inline int mco_pair_add(mco_pair_table *t, uint64_t key, int value, int delta) {
  size_t i = mco_pair_insert(t, key);
  if (i == (size_t)-1) return 0;
  if (t->values) {
    uint32_t *c = t->counts + i * (size_t)t->values + (size_t)value;
    *c = (uint32_t)((int64_t)*c + delta);
  }
  return 1;
}

/* For tests: counts the library's allocations from now on and makes the
   k-th fail (0: none fails); mco_alloc_count() tells how many were made.
   Process-wide (atomic counters: the allocations of every thread count),
   so a test that uses them runs the library on one thread at a time. */
void mco_alloc_failure_after(uint64_t k);
uint64_t mco_alloc_count(void);

/* ---- a binary min-heap of (key, a, b), ties by a then b ---- */
typedef struct mco_heap_item {
  double key;
  uint32_t a, b;
} mco_heap_item;
typedef struct mco_heap {
  mco_heap_item *items;
  size_t size, capacity;
} mco_heap;
int mco_heap_push(mco_heap *h, mco_heap_item item); /* 0 when out of memory */
int mco_heap_reserve(mco_heap *h, size_t capacity); /* room for that many; 0 out of memory */
mco_heap_item mco_heap_pop(mco_heap *h);            /* h->size > 0 */

/* Items 0 .. count - 1 by their group (counting sort, in item order):
   group g's are items[start[g] .. start[g + 1]); those whose group is not
   below `groups` (MCO_NONE) are left out. `start` holds groups + 1 values
   (room for groups + 2), zeroed by the caller. */
void mco_group_items(const uint32_t *group, uint32_t count, uint32_t groups, uint32_t *start,
                     uint32_t *items);
/* mco_group_items on threads (mco_thread_count(threads)), the same result;
   0 out of memory. */
int mco_group_items_on(const uint32_t *group, uint32_t count, uint32_t groups, int threads,
                       uint32_t *start, uint32_t *items);
/* A counting sort in parts, between counting and placing: counts[p *
   stride + g] (part p's items of group g) becomes where part p's first
   item of group g goes (after the earlier groups' items, then the earlier
   parts'); start[g] where group g begins, start[groups] the total. */
void mco_part_cursors(uint32_t *counts, int parts, uint32_t groups, size_t stride, uint32_t *start);

/* ---- union-find over 32-bit ids ---- */
uint32_t mco_uf_find(uint32_t *parent, uint32_t x);
void mco_uf_union(uint32_t *parent, uint32_t a, uint32_t b); /* keeps the smaller root */
/* mco_uf_union that threads may run on the same sets at once (the same sets
   and roots whatever the interleaving); only with other shared unions. */
void mco_uf_union_shared(uint32_t *parent, uint32_t a, uint32_t b);
/* Replaces each element's parent by its set's label, sets numbered in
   order of their lowest element; returns the number of sets. */
uint32_t mco_uf_label(uint32_t *parent, uint32_t count);

/* ---- threads ---- */

/* Runs fn(ctx, part, parts) for every part, on `parts` threads (this one
   included); returns when all are done. */
void mco_parallel(int parts, void (*fn)(void *ctx, int part, int parts), void *ctx);
/* The number of threads to use for a request (0: the machine's cores, at most
   MCO_DEFAULT_THREADS_CAP). */
int mco_thread_count(int requested);
/* Runs fn(ctx, begin, end) over [0, count) cut into contiguous ranges in
   order, one per thread of mco_thread_count(threads), each of `grain`
   items at least (one range: this thread alone). For work whose every item
   writes only its own results, so that they do not depend on the cut. */
void mco_parallel_for(int threads, uint32_t count, uint32_t grain,
                      void (*fn)(void *ctx, uint32_t begin, uint32_t end), void *ctx);
/* The parts to cut `count` items into: mco_thread_count(threads), fewer
   where a part would hold under `grain` items, 1 at least. */
int mco_parallel_parts(int threads, uint32_t count, uint32_t grain);
/* The first of part `part`'s items when `count` are cut into `parts`
   contiguous parts in order (part `parts`: count). */
uint32_t mco_part_start(uint32_t count, int part, int parts);

#endif /* MCO_COMMON_H */
