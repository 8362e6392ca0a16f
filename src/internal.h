/*
 * Private declarations shared by the library's modules: error helpers,
 * checked allocation, byte-buffer reading, number parsing, the readers and
 * writers of each format, and the topology of a cleaned mesh that the
 * clustering stages walk (flat arrays, 32-bit indices).
 */
#ifndef MCO_INTERNAL_H
#define MCO_INTERNAL_H

#include "meshcoarsen.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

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

/* The power of two by which the pipeline works on a mesh's coordinates:
   0 unless its largest coordinate or its extent lies outside 2^-40 ..
   2^40 (their squares and fourth powers would overflow or underflow), then
   one that brings its extent near 1 (src/util.c). */
int mco_working_scale(const mco_mesh *mesh);
/* x[i] *= 2^scale for count values (exact within the range of doubles). */
void mco_scale_positions(double *x, size_t count, int scale);

/* ---- text scanning ---- */

/* Parses a decimal number (optional sign, digits, '.', exponent; also "inf"
   and "nan", which the callers reject) starting exactly at p, correctly
   rounded to double (as_float 0) or to float (as_float 1). Returns the
   position after it, or NULL when p does not start a number that ends at a
   delimiter (space, tab, CR, LF, '/', '#' or end). */
const char *mco_parse_real(const char *p, const char *end, int as_float, double *out);
/* Parses an optional sign and decimal digits into a 64-bit integer (saturating
   beyond +-2^62). Returns the position after it or NULL. */
const char *mco_parse_integer(const char *p, const char *end, int64_t *out);

/* A cursor over a text buffer that counts lines. */
typedef struct mco_text {
  const char *begin, *p, *end;
  int64_t line;
  const char *name;
  mco_error *error;
} mco_text;
void mco_text_init(mco_text *t, const void *data, size_t size, const char *name, mco_error *error);
void mco_text_skip_blanks(mco_text *t);      /* spaces, tabs, CR on the current line */
void mco_text_skip_space(mco_text *t);       /* blanks and line ends, counting lines */
void mco_text_next_line(mco_text *t);        /* past the next LF */
int mco_text_at_line_end(const mco_text *t); /* LF, end, or '#' comment */
int64_t mco_text_offset(const mco_text *t);
/* Error at the cursor: "file:line: message". */
mco_result mco_text_fail(mco_text *t, const char *format, ...) MCO_PRINTF(2, 3);
/* Reads a finite real on the current line after blanks; on failure reports
   "expected WHAT". */
mco_result mco_text_real(mco_text *t, int as_float, double *out, const char *what);
mco_result mco_text_integer(mco_text *t, int64_t *out, const char *what);

/* Text of a double with the fewest significant digits that read back to
   exactly the same value (as a float when as_float). Returns the length. */
int mco_format_real(char *buf, double value, int as_float);

/* ---- mesh building helpers for readers ---- */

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

/* ---- formats: read from a complete, decompressed buffer ---- */

mco_result mco_read_ply(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                        mco_error *error);
/* mco_read_ply that also gives, with `labels` not NULL, the face property
   `label_name` (a scalar of an integer type, 0 to 2^32 - 1) of each
   triangle (a polygon's value repeated for each triangle of its fan); a
   file without it fails (MCO_ERROR_PARSE). *labels is released with free. */
mco_result mco_read_ply_labelled(const uint8_t *data, size_t size, const char *name,
                                 const char *label_name, mco_mesh *mesh, uint32_t **labels,
                                 mco_error *error);
mco_result mco_read_obj(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                        mco_error *error);
mco_result mco_read_off(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                        mco_error *error);
mco_result mco_read_stl(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                        mco_error *error);

/* An output stream: buffered, optionally gzip-compressing, reporting the
   first failure. */
typedef struct mco_out mco_out;
void mco_out_write(mco_out *out, const void *data, size_t size);
void mco_out_printf(mco_out *out, const char *format, ...) MCO_PRINTF(2, 3);
void mco_out_real(mco_out *out, double value, int as_float); /* mco_format_real's text */
/* Writes each vertex as `prefix` x y z on a line (text formats). */
void mco_out_positions(mco_out *out, const mco_mesh *mesh, const char *prefix, int as_float);

/* Writes `path` through a temporary file beside it, renamed into place only
   when body() succeeded and everything reached the disk (gzip-compressed
   when gzipped); on failure no file is left and `error` says why. */
mco_result mco_write_atomically(const char *path, int gzipped,
                                mco_result (*body)(mco_out *out, void *ctx), void *ctx,
                                mco_error *error);
/* mco_write_atomically of `size` bytes as they are. */
mco_result mco_write_bytes_atomically(const char *path, const void *data, size_t size,
                                      mco_error *error);
mco_result mco_write_ply(mco_out *out, const mco_mesh *mesh, int ascii, const uint32_t *labels);
mco_result mco_write_obj(mco_out *out, const mco_mesh *mesh);
mco_result mco_write_off(mco_out *out, const mco_mesh *mesh);
mco_result mco_write_stl(mco_out *out, const mco_mesh *mesh);

/* 1 when every coordinate is exactly representable as a float. */
int mco_positions_are_float(const mco_mesh *mesh);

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

/* The length of half-edge h's edge (corner h % 3 to the next of face h / 3). */
static inline double mco_halfedge_length(const mco_mesh *m, size_t h) {
  const uint32_t *t = m->indices + h - h % 3;
  return sqrt(mco_distance2(m->positions + 3 * (size_t)t[h % 3],
                            m->positions + 3 * (size_t)t[(h + 1) % 3]));
}

/* The angle at a of triangle a b c, in radians (0 when an edge at a has no
   length). */
static inline double mco_corner_angle(const double *a, const double *b, const double *c) {
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double uu = mco_dot3(u, u), ww = mco_dot3(w, w);
  if (!(uu > 0) || !(ww > 0)) return 0;
  double cosine = mco_dot3(u, w) / sqrt(uu * ww);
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
   a b c, and its smallest angle in degrees (compare.c). */
void mco_triangle_shape(const double *a, const double *b, const double *c, double *q,
                        double *smallest_angle_degrees);
/* The smallest angle of triangle a b c in radians, 0 when an edge has no
   length (compare.c). */
double mco_triangle_smallest_angle(const double *a, const double *b, const double *c);
/* The flip of edge u v, between triangles u v x and v u y, into u y x and
   y v x: 0 when a new triangle turns over against the pair's normal, else
   1 with the pair's smallest angle before and after, and (when `cosines`
   is not NULL) the cosines between the two triangles' normals before and
   after (compare.c). */
int mco_flip_geometry(const double *u, const double *v, const double *x, const double *y,
                      double *old_angle, double *new_angle, double *cosines);

/* The point of segment a b nearest p, into q; returns the squared distance
   (features.c). */
double mco_segment_closest(const double *p, const double *a, const double *b, double *q);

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

/* A frame (mco_render_options.frame) in which the meshes' projection fills
   a view of width x height pixels (but the renderer's margin). */
void mco_render_tight_frame(const mco_mesh *const *meshes, uint32_t count, uint32_t width,
                            uint32_t height, double frame[6]);

/* ---- vertex -> corner incidence (counting sort), used by stats, clean-up
   and topology. Corner c = 3 * face + k. ---- */

typedef struct mco_incidence {
  uint32_t *offsets; /* vertex_count + 1 */
  uint32_t *corners; /* 3 * face_count, grouped by vertex, in face order */
  uint32_t *ends;    /* optional, 2 per corner beside corners[]: the corner's next and
                        previous vertex, so that a walk over the vertices reads its
                        faces' indices in order instead of from all over the mesh */
} mco_incidence;
mco_result mco_incidence_build(const mco_mesh *mesh, mco_incidence *inc);
/* The same on `parts` threads (the same result); with_ends: also ends[]. */
mco_result mco_incidence_build_parts(const mco_mesh *mesh, mco_incidence *inc, int parts,
                                     int with_ends);

/* Runs fn(ctx, part, parts) for every part, on `parts` threads (this one
   included); returns when all are done. */
void mco_parallel(int parts, void (*fn)(void *ctx, int part, int parts), void *ctx);
void mco_incidence_free(mco_incidence *inc);
/* The most corners any vertex of [begin, end) has. */
uint32_t mco_incidence_longest(const mco_incidence *inc, uint32_t begin, uint32_t end);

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

/* An unordered pair of indices as one nonzero key: (low << 32 | high) + 1
   (0 marks an empty slot in the pair tables of cluster.c and dual.c). */
static inline uint64_t mco_pair_key(uint32_t a, uint32_t b) {
  return (a < b ? ((uint64_t)a << 32) | b : ((uint64_t)b << 32) | a) + 1;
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

/* ---- union-find over 32-bit ids ---- */
uint32_t mco_uf_find(uint32_t *parent, uint32_t x);
void mco_uf_union(uint32_t *parent, uint32_t a, uint32_t b); /* keeps the smaller root */
/* Replaces each element's parent by its set's label, sets numbered in
   order of their lowest element; returns the number of sets. */
uint32_t mco_uf_label(uint32_t *parent, uint32_t count);

/* ---- topology of a cleaned mesh ---- */

/* Face adjacency across edges used by exactly two faces in opposite
   directions: opposite[3 * f + k] is the corner (3 * g + j) of the face g
   across the edge from corner k to corner k + 1 of f, where that edge runs
   from corner j + 1 to corner j of g; MCO_NONE on a boundary or cut edge. */
typedef struct mco_topology {
  uint32_t vertex_count, face_count;
  uint32_t *opposite;       /* 3 * face_count */
  uint32_t *face_component; /* face_count: component id, ordered by lowest face */
  uint32_t component_count;
  /* vertex fans in cyclic order: the faces around vertex v are
     fan_faces[fan_offsets[v] .. fan_offsets[v + 1]), counter-clockwise, and
     an open fan (boundary vertex) starts at the face whose edge leaving v is
     a boundary. */
  uint32_t *fan_offsets; /* vertex_count + 1 */
  uint32_t *fan_faces;   /* 3 * face_count */
  uint8_t *vertex_flags; /* MCO_VERTEX_BOUNDARY | MCO_VERTEX_MULTI_FAN */
} mco_topology;

#define MCO_VERTEX_BOUNDARY 1u
#define MCO_VERTEX_MULTI_FAN 2u

/* One use of an undirected edge, met at its lower vertex: the edge's higher
   vertex in the upper 32 bits, the half-edge (3 * face + k: the edge from
   corner k to corner k + 1) in the lower, so that sorting the keys groups
   an edge's uses in face order. */
typedef uint64_t mco_edge_use;
#define MCO_USE_OTHER(u) ((uint32_t)((u) >> 32))
#define MCO_USE_HALFEDGE(u) ((uint32_t)(u))

/* Lists the uses of the edges (v, w), w > v, sorted. `scratch` grows as
   needed; returns the count, or SIZE_MAX on no memory. */
size_t mco_vertex_edges(const mco_mesh *mesh, const mco_incidence *inc, uint32_t v,
                        mco_edge_use **scratch, size_t *capacity);

/* What the edge walk counted. */
typedef struct mco_edge_counts {
  uint64_t edges, boundary_edges, nonmanifold_edges;
  uint64_t duplicate_faces; /* non-degenerate faces repeating an earlier face's vertices */
  uint64_t same_direction;  /* paired edges whose two faces run them the same way */
} mco_edge_counts;

/* The edge walk: pairs the two half-edges of every edge used by exactly two
   distinct faces, in either direction (opposite[h], MCO_NONE elsewhere);
   unions the ends of boundary edges in loop_parent (optional); marks faces
   that repeat an earlier face in duplicate_mark (optional, zeroed by the
   caller); counts. */
mco_result mco_pair_halfedges(const mco_mesh *mesh, const mco_incidence *inc, uint32_t *opposite,
                              uint32_t *loop_parent, uint8_t *duplicate_mark,
                              mco_edge_counts *counts);
/* What the edge walk may do besides pairing (every field optional). */
typedef struct mco_fan_walker mco_fan_walker;
typedef struct mco_pair_extras {
  uint32_t *loop_parent;       /* union-find over vertices: ends of boundary edges joined */
  uint8_t *duplicate_mark;     /* per face, zeroed: set on faces repeating an earlier one */
  uint32_t *face_parent;       /* union-find over faces: faces of paired half-edges joined */
  mco_fan_walker *walker;      /* walk each vertex's fans as soon as its edges are paired;
                                  its visited marks are needed only with degenerate (faces
                                  repeating an index) or label: else each vertex's fans are
                                  found from its own corners, in the pairing pass */
  int write_order;             /* rewrite each vertex's incidence range as its faces in fan
                                  order (the incidence then holds faces); walker->order must
                                  have room for it where faces may repeat an index */
  uint8_t *vertex_flags;       /* with walker: MCO_VERTEX_BOUNDARY / MCO_VERTEX_MULTI_FAN */
  uint32_t multi_fan_vertices; /* out, with walker */
  int threads;                 /* 0: as many as cores (up to 8); results do not depend on it */
} mco_pair_extras;
/* The number of threads to use for a request (0: the machine's cores, at most 8). */
int mco_thread_count(int requested);
/* opposite may be NULL where the walk finds fans locally (see walker): the
   counts, sets and fans are then had without the pairing. */
mco_result mco_pair_halfedges_ex(const mco_mesh *mesh, mco_incidence *inc, uint32_t *opposite,
                                 mco_pair_extras *extras, mco_edge_counts *counts);

/* Removes the pairings whose two half-edges run the same way; returns how
   many edges that cut. */
uint64_t mco_opposite_keep_oriented(const mco_mesh *mesh, uint32_t *opposite);
/* Walks the fans around v: faces joined through paired edges, whatever
   their orientation. visited[] (per corner, required) must be 0 for v's
   corners; label[] (optional) gets the fan's id per corner: first_id for
   the first fan, next_id++ for each further one; order[] (optional, room for
   v's corners) gets v's corners fan by fan, counter-clockwise in an oriented
   mesh, an open fan starting at the face whose edge leaving v is a boundary.
   Returns the number of fans. */
struct mco_fan_walker {
  int open;       /* set by the walk: some fan of v is open (v is on a boundary) */
  int degenerate; /* the mesh may have faces with a repeated index */
  uint8_t *visited;
  uint32_t *label;
  uint32_t first_id;
  uint64_t next_id;
  uint32_t *order;
};
uint32_t mco_fan_walk(const mco_mesh *mesh, const mco_incidence *inc, const uint32_t *opposite,
                      uint32_t v, mco_fan_walker *walker);
/* Labels faces by edge-connected component (through `opposite`), numbered in
   order of their lowest face. */
mco_result mco_face_components(const mco_mesh *mesh, const uint32_t *opposite, uint32_t *component,
                               uint32_t *count);

/* Rewrites each vertex's range of the incidence as its faces (no longer
   corners), fan by fan, counter-clockwise (see mco_fan_walk); counts the
   vertices with more than one fan. */
mco_result mco_incidence_order_fans(const mco_mesh *mesh, mco_incidence *inc,
                                    const uint32_t *opposite, uint8_t *vertex_flags,
                                    uint32_t *multi_fan_vertices);
/* Assembles the topology of a cleaned mesh, taking over `fans` (ordered by
   mco_incidence_order_fans), `opposite` (an oriented pairing), vertex_flags
   (from the same call) and face_component (NULL: computed here); all are
   owned by the topology, or freed, whatever the result. */
mco_result mco_topology_finish(const mco_mesh *mesh, mco_incidence *fans, uint32_t *opposite,
                               uint8_t *vertex_flags, uint32_t *face_component,
                               uint32_t component_count, mco_topology *topology);
/* Statistics and components of a cleaned mesh from its topology (no new
   walk). duplicate_positions is left 0. Either output may be NULL. */
mco_result mco_topology_describe(const mco_mesh *mesh, const mco_topology *topology,
                                 mco_mesh_stats *stats, mco_component **components,
                                 uint32_t *component_count);
mco_result mco_topology_build(const mco_mesh *mesh, mco_topology *topology);
void mco_topology_free(mco_topology *topology);

/* ---- clustering (src/cluster.c) ---- */

typedef struct mco_cluster_input {
  uint32_t face_count;
  const uint32_t *indices;      /* the cleaned mesh's faces */
  const mco_topology *topology; /* its topology */
  const double *weight;         /* per face: area, floored at a tiny positive value */
  const double *centroid;       /* per face, 3 values, centred on the mesh */
  int keep_topology;            /* moves keep each cluster's topology (disks stay disks),
                                   not only its connectivity */
  mco_vec_u32 *forced;          /* optional: faces the growth had to give a cluster that
                                   could not take them as a disk (around a handle) */
  int threads;                  /* for the hierarchical clustering's first level (0: the
                                   machine's cores); the result does not depend on it */
  int (*cancel)(void *user);    /* optional: asked now and then during the long steps (the
                                   scan for handles, the clustering); nonzero stops them with
                                   MCO_ERROR_CANCELLED */
  void *cancel_user;
  /* optional, for sharp edges: per half-edge 3 f + k, 1 on a sharp edge;
     with it the minimisation adds sharp_penalty[component] per unit of
     length of sharp edge between two clusters (positions: the mesh's) */
  const uint8_t *sharp;
  const double *sharp_penalty;
  const double *positions;
  const uint32_t *sharp_list; /* the sharp half-edges h with h < opposite[h] */
  uint32_t sharp_count;
} mco_cluster_input;

typedef struct mco_cluster_progress {
  double energy_initial, energy_final;
  double *energy_per_pass; /* optional, energy_capacity entries */
  uint32_t energy_capacity;
  uint32_t passes;
  uint64_t moves;
  const uint8_t *start_active; /* optional, per face: the first pass visits only these (faces
                                  whose cluster changed, and their neighbours); NULL: all */
  int (*tick)(void *user, uint32_t pass); /* optional, after each pass: nonzero cancels */
  void *tick_user;
  /* optional: what the minimisation knows of the clusters' contacts, kept
     from one call to the next (mco_cluster_contacts_new); contacts_from:
     the clusters as the last call on it left them, from which the labels
     have changed (clusters only added); NULL: made from nothing */
  struct mco_cluster_contacts *contacts;
  const uint32_t *contacts_from;
} mco_cluster_progress;

typedef struct mco_cluster_contacts mco_cluster_contacts;
mco_cluster_contacts *mco_cluster_contacts_new(void); /* NULL out of memory */
void mco_cluster_contacts_free(mco_cluster_contacts *contacts);
/* 1 when both hold the same contacts of clusters 0..cluster_count (tests). */
int mco_cluster_contacts_same(const mco_cluster_contacts *a, const mco_cluster_contacts *b,
                              uint32_t cluster_count);

/* Clusters per component: largest remainder over areas with minima 4
   (closed) or 3 (with boundary); below the sum of the minima, the smallest
   components get 0. MCO_ERROR_INVALID_ARGUMENT when not even the largest
   component's minimum fits. */
mco_result mco_cluster_budget(const double *component_area, const uint8_t *component_closed,
                              uint32_t component_count, uint32_t n, uint32_t *budget);
/* Exactly budget[c] connected clusters in each component c, grown from
   seeds (seeded). Faces of dropped components get MCO_NONE. */
mco_result mco_cluster_init_grow(const mco_cluster_input *in, const uint32_t *budget, uint64_t seed,
                                 uint32_t *face_cluster, uint32_t *cluster_count);
/* The same by hierarchical face clustering: every face a cluster, then the
   adjacent pair of least Ward cost merged until each component has its
   budget; in two levels (patches of at most an eighth of a cluster's
   weight within chunks of nearby faces, then the patches). Deterministic for any thread
   count; no seed. */
mco_result mco_cluster_init_hierarchical(const mco_cluster_input *in, const uint32_t *budget,
                                         uint32_t *face_cluster, uint32_t *cluster_count);
/* ---- sharp edges (src/features.c) ---- */

/* The input's sharp edges and corners. */
typedef struct mco_features {
  uint8_t *sharp;  /* per half-edge 3 f + k of the surface: 1 on a sharp edge (both of a pair) */
  uint8_t *corner; /* per vertex of the surface: 1 on a corner */
  uint64_t sharp_edges;
  uint32_t corners;
} mco_features;
/* Edges whose faces' normals differ by more than `angle_degrees`, in chains
   of at least `min_length` (shorter ones dropped), and their corners: where
   three or more meet, and where a chain turns by more than the angle over
   `window` of length on either side. With `scale` > 0, only the edges
   whose sides' normals, over the faces within `scale` of them that are
   reached without crossing another, still differ by more than the angle. */
mco_result mco_features_find(const mco_mesh *surface, const mco_topology *topology,
                             double angle_degrees, double min_length, double window, double scale,
                             mco_features *features);
void mco_features_free(mco_features *features);
/* The sharp edges inside each cluster (both faces in it): cluster c's are
   the half-edges half_edges[start[c] .. start[c + 1]); each corner's owner,
   the one cluster whose vertex may go there (MCO_NONE: none). */
typedef struct mco_feature_segments_of {
  uint32_t *start, *half_edges, *corner_owner;
  uint8_t *mixed; /* per cluster: its sharp edges form more than one piece (it stays off them) */
} mco_feature_segments_of;
mco_result mco_feature_segments(const mco_mesh *surface, const mco_topology *topology,
                                const mco_features *features, const uint32_t *cluster,
                                uint32_t cluster_count, mco_feature_segments_of *segments);
void mco_feature_segments_free(mco_feature_segments_of *segments);
/* Where cluster c's vertex, at p, goes on its features, into q: 2 on the
   nearest corner it owns, else 1 on the nearest point of its sharp edges
   (not on a corner another owns), else 0 (q unset). */
int mco_feature_point(const mco_mesh *surface, const mco_features *features,
                      const mco_feature_segments_of *segments, uint32_t c, const double *p,
                      double *q);

/* ---- adaptive density (src/density.c) ---- */

/* Multiplies each face's weight (its area) by a density under which the
   clusters' sizes follow the curvature that the clusters `cluster` (a
   uniform clustering of cluster_count clusters) show, graded so that sizes
   grow by at most (gradation - 1) times the distance; each component's
   weights keep their sum. budget: the clusters per component of topology. */
mco_result mco_adapt_weights(const mco_mesh *mesh, const mco_topology *topology,
                             const uint32_t *cluster, uint32_t cluster_count,
                             const uint32_t *budget, double gradation, double *weight);

/* ---- changes of topology, as they are made ---- */
typedef struct mco_change_list {
  mco_topology_change *items;
  uint32_t count, capacity;
} mco_change_list;
/* Appends one; 0 when out of memory. */
int mco_change_add(mco_change_list *list, mco_topology_change_kind kind, const double *point,
                   uint32_t component);

/* ---- surgery on the working mesh (src/surgery.c) ---- */

/* A boundary loop of a cleaned mesh. */
typedef struct mco_boundary_loop {
  uint32_t first;     /* index of its first half-edge in the list of loop half-edges */
  uint32_t count;     /* half-edges */
  uint32_t component; /* of the cleaned mesh */
  double length;
  int keep; /* stays a boundary loop (else it is closed by a fan) */
} mco_boundary_loop;

/* The mesh the coarsening works on, with what each stage adds. */
typedef struct mco_work {
  mco_mesh mesh;     /* kept components, short loops closed, refined */
  uint32_t *group;   /* per face: its component in the cleaned mesh */
  mco_topology topo; /* of mesh */
  uint32_t *budget;  /* per component of topo */
  double *weight, *centroid;
  uint32_t *cluster;
  mco_change_list *changes; /* optional: where the surgery records what it changed */
  /* with keep_face_vertex (heir not NULL), what follows the input's faces:
     origin, per face, its face in the cleaned mesh (MCO_NONE: a cap);
     heir, per face of the cleaned mesh, for one whose every piece a cut
     removed, the cleaned face it maps like (else MCO_NONE) */
  uint32_t *origin, *heir;
} mco_work;
void mco_work_free(mco_work *w);
/* Lists the boundary loops of a cleaned mesh: *halfedges holds each loop's
   half-edges in order, loop after loop. */
mco_result mco_find_loops(const mco_mesh *mesh, const mco_topology *t, mco_vec_u32 *halfedges,
                          mco_boundary_loop **loops, uint32_t *loop_count);
/* qsort order of loop pointers: longest first, then by first half-edge. */
int mco_compare_loops_longest_first(const void *a, const void *b);
/* w->mesh and w->group: the faces of the components with a budget, and a
   fan over every loop not kept (*capped counts them). */
mco_result mco_build_work_mesh(const mco_mesh *clean, const mco_topology *t, const uint32_t *budget,
                               const mco_boundary_loop *loops, uint32_t loop_count,
                               const mco_vec_u32 *loop_halfedges, mco_work *w, uint32_t *capped);
/* Cuts the handles that the forced faces (growth wrapped a cluster around
   them) sit on; *cut counts the rings removed. */
mco_result mco_cut_handles(mco_work *w, const mco_vec_u32 *forced, uint32_t *cut);
/* Cuts the handles found by disks of `clusters` clusters' area that meet
   themselves (on components of genus above 0); *cut counts them. */
mco_result mco_cut_thin_handles(mco_work *w, const mco_cluster_input *in, double clusters,
                                uint32_t *cut);

/* What mco_collapse_to did. */
typedef struct mco_collapse_report {
  uint32_t collapses, collapses_folding, holes_closed, holes_opened, handles_cut, necks_cut,
      components_dropped, edge_splits, flips;
  mco_change_list changes; /* each with the given vertex it happened at as its component */
} mco_collapse_report;
/* Brings a manifold, consistently oriented triangle mesh to exactly n
   vertices (src/collapse.c): edge collapses under the link condition, the
   pair of least area (area[v] per vertex, optional) first, then the
   shortest; where none is legal, a hole of three edges closed, a
   handle or neck of three edges cut, the smallest component dropped (then
   edges split), or the last component, closed, opened by one triangle. *mesh is replaced by the
   result; vertex_map[v] (one per vertex given) is the vertex v went to (MCO_NONE: dropped); *origin
   (n entries, release with free) the given vertex each vertex of the result stands for (MCO_NONE:
   made by a split). */
mco_result mco_collapse_to(mco_mesh *mesh, const double *area, uint32_t n, uint32_t *vertex_map,
                           uint32_t **origin, mco_collapse_report *report);

/* Flips the edges of triangles with an angle below 30 degrees where that
   raises the smallest angle of the two triangles (no edge made twice, no
   triangle turned over, no vertex below valence 4): vertices and counts
   stay. */
mco_result mco_flip_small_angles(mco_mesh *mesh, uint32_t *flips);

/* Splits each selected cluster of two faces or more in two connected
   halves: its face farthest from its centroid keeps the cluster, the face
   farthest from that one starts a new cluster (numbered from cluster_count
   on, in the order of the clusters split), and every face goes to the seed
   nearest it along paths through the cluster's faces. *new_count: the
   clusters after. */
mco_result mco_cluster_split(const mco_cluster_input *in, uint32_t *face_cluster,
                             uint32_t cluster_count, const uint8_t *selected, uint32_t *new_count);
/* Grows disks of faces of at most area_limit[c] (per component; 0: none)
   from seeds spread over the mesh and offers each face where a disk's front
   met itself to `candidate` with the disk's faces (region[g] == id); a
   candidate returning nonzero ends that disk (negative: out of memory). */
mco_result mco_cluster_scan_handles(const mco_cluster_input *in, const double *area_limit,
                                    int (*candidate)(void *user, uint32_t f, const uint32_t *region,
                                                     uint32_t id),
                                    void *user);
/* Marks (bad[v] = 1) every vertex of a triangle soup that is unused, on a
   repeated or degenerate triangle, on an edge of three or more triangles
   or a directed edge used twice, or whose triangles do not form one fan;
   *bad_count counts them. */
mco_result mco_dual_check(const uint32_t *triangles, uint32_t triangle_count, uint32_t vertex_count,
                          uint8_t *bad, uint32_t *bad_count);
/* Marks (bad[c] = 1, counted into *bad_count) every cluster whose faces
   are not a topological disk (V - E + F != 1), that shares more than one
   stretch of boundary with another, or that has more than one stretch of
   input boundary. With recheck (per cluster), only the clusters marked
   there are looked at (a pair with one of them may still mark the other);
   NULL: all. */
mco_result mco_cluster_check(const mco_mesh *mesh, const mco_topology *t, const uint32_t *cluster,
                             uint32_t cluster_count, const uint8_t *recheck, uint8_t *bad,
                             uint32_t *bad_count);
/* The energy F of a clustering, from scratch. */
double mco_cluster_energy(const mco_cluster_input *in, const uint32_t *face_cluster,
                          uint32_t cluster_count);
/* Moves faces across cluster edges while that lowers F by more than a tiny
   fraction of it, keeping every cluster connected and non-empty. */
mco_result mco_cluster_minimize(const mco_cluster_input *in, uint32_t *face_cluster,
                                uint32_t cluster_count, uint32_t max_passes,
                                mco_cluster_progress *progress);

/* Splits the faces of `mesh` conformingly until no face has more area than
   group_limit[(*face_group)[f]] (src/refine.c); a negative limit splits
   every face of its group once. *face_group (one group per
   face, e.g. its component) is replaced and follows the faces; so does
   *face_origin (optional: NULL, or pointing to NULL for none); new vertices
   are appended. *rounds counts the rounds of splits. */
mco_result mco_refine(mco_mesh *mesh, uint32_t **face_group, uint32_t **face_origin,
                      const double *group_limit, uint32_t *rounds);

/* What the dual met (src/dual.c). */
typedef struct mco_dual_defects {
  uint32_t repeated_cluster_vertices; /* a cluster twice around an input vertex (polygon skipped) */
  uint32_t oversized_polygons;        /* more than 64 clusters around one vertex (zigzag) */
  uint32_t polygons;                  /* m-gons (m >= 4) split into triangles */
} mco_dual_defects;
/* What the dual keeps from one build to the next (src/dual.c). */
typedef struct mco_dual_cache mco_dual_cache;
mco_dual_cache *mco_dual_cache_new(void); /* NULL out of memory */
void mco_dual_cache_free(mco_dual_cache *cache);
/* Appends the dual's triangles (3 cluster indices each) to `triangles`;
   skipped (optional, per cluster) marks the clusters of polygons it had to
   leave out. With a cache (optional) built before on the same mesh for
   the clusters `previous` (their count only grown since), only the input
   vertices around the faces whose cluster changed are walked again (NULL
   previous: all); the triangles are those a build from nothing gives.
   dirty (optional, per cluster, zeroed by the caller) gets 1 for every
   cluster whose triangles may differ from the last build's (all the first
   time). */
mco_result mco_dual_build(const mco_mesh *mesh, const mco_topology *topology,
                          const uint32_t *cluster, const uint32_t *previous,
                          const double *cluster_position, uint32_t cluster_count,
                          mco_dual_cache *cache, mco_vec_u32 *triangles, mco_dual_defects *defects,
                          uint8_t *skipped, uint8_t *dirty);
/* Each cluster's vertex at the point of its own faces nearest its mass
   centroid (the constrained centroid); with `only` (per cluster), the
   vertices of the clusters marked there, the others left as they are. */
mco_result mco_place_on_surface(const mco_mesh *mesh, const uint32_t *cluster, const double *weight,
                                uint32_t cluster_count, const uint8_t *only, double *position);
/* Each cluster's vertex where the sum of its faces' plane quadrics is least
   (ACVD's QEM placement: singular values below 1e-3 of the largest
   dropped), kept within half the cluster's reach of its centroid, else at
   the constrained centroid. */
mco_result mco_place_qem(const mco_mesh *mesh, const uint32_t *cluster, const double *weight,
                         uint32_t cluster_count, double *position);
/* No two clusters' vertices at one position (two clusters whose faces meet
   at the point nearest both centroids): each but the first by index moves
   to the centroid of its own face nearest its mass centroid (on the input
   boundary: the midpoint of its own boundary edge nearest), points no other
   cluster has (docs/method.md section 7). */
mco_result mco_place_apart(const mco_mesh *mesh, const mco_topology *t, const uint32_t *cluster,
                           const double *weight, uint32_t cluster_count, double *position);
/* `rounds` of relaxation of the dual's vertices: each vertex of a cluster
   off the input boundary moves a quarter of the way to the mean of its
   neighbours in the dual's triangles (measured: README, Quality), then to
   the nearest point of its own cluster's faces. */
mco_result mco_relax_on_clusters(const mco_mesh *mesh, const mco_topology *t,
                                 const uint32_t *cluster, uint32_t cluster_count,
                                 const uint32_t *triangles, uint32_t triangle_count,
                                 uint32_t rounds, double *position);
/* For the reports (report.c): the sum of the components' genus; the names
   of the options' values ("hfc", "grow"; "surface", "qem", "vertex"). */
int64_t mco_total_genus(const mco_clean_report *clean);
const char *mco_init_name(mco_init init);
const char *mco_placement_name(mco_placement placement);
/* The seconds of the coarsening's stages, summed (report.c). */
double mco_coarsen_stage_seconds(const mco_coarsen_report *report);

/* `rounds` of optimisation of the coarse mesh at fixed n (optimize.c):
   valence flips, tangential relaxation, projection onto `surface`, whose
   face f belongs to coarse vertex face_vertex[f] (MCO_NONE: to none).
   *flips counts the flips. `cancel` (optional), asked before each round,
   stops it with MCO_ERROR_CANCELLED when it returns nonzero. */
mco_result mco_optimize(mco_mesh *coarse, const mco_mesh *surface,
                        const mco_topology *surface_topology, const uint32_t *face_vertex,
                        const mco_features *features, const mco_feature_segments_of *segments,
                        uint32_t rounds, int (*cancel)(void *user), void *cancel_user,
                        uint32_t *flips, uint32_t on_features[2]);
/* No two vertices of a mesh at one position: each vertex at the position
   of one earlier in position order moves a tenth of the way towards the
   mean of its neighbours, rounds repeated until none shares one. */
mco_result mco_mesh_positions_apart(mco_mesh *mesh);
/* Moves the vertex of each cluster that holds input boundary edges onto
   them: the point of its boundary edges nearest where it was placed
   (docs/method.md section 7: the output boundary follows the input's); with
   `only`, those of the clusters marked there. */
mco_result mco_place_on_boundary(const mco_mesh *mesh, const mco_topology *topology,
                                 const uint32_t *cluster, uint32_t cluster_count,
                                 const uint8_t *only, double *position);
/* Each cluster's vertex: the input vertex of its faces nearest to its mass
   centroid that no earlier cluster has taken (the paper's placement). */
mco_result mco_place_at_vertices(const mco_mesh *mesh, const uint32_t *cluster,
                                 const double *weight, uint32_t cluster_count, double *position);

/* mco_clean that also hands over the cleaned mesh's topology (optional). */
mco_result mco_clean_topology(const mco_mesh *input, const mco_clean_options *options,
                              mco_mesh *output, mco_clean_report *report, mco_topology *topology);
/* The same, and face_map (input->face_count entries) gets each input
   face's face in the output: MCO_NONE for a degenerate one, a repeat's
   that of the face it repeats. */
mco_result mco_clean_topology_map(const mco_mesh *input, const mco_clean_options *options,
                                  mco_mesh *output, mco_clean_report *report,
                                  mco_topology *topology, uint32_t *face_map);
/* The same in place, as mco_clean_in_place. */
mco_result mco_clean_topology_in_place(mco_mesh *mesh, const mco_clean_options *options,
                                       mco_clean_report *report, mco_topology *topology);
/* The clean-up again of a cleaned mesh whose faces changed, without the
   welding (vertices at one position stay apart, as the first clean-up made
   them): no face is dropped, faces keep their order. */
mco_result mco_clean_again_in_place(mco_mesh *mesh, mco_topology *topology);

/* ---- welding ---- */

/* rep[v] = the first vertex (in index order) with exactly v's position
   (-0 equal to +0), among the vertices with mask[v] != 0 (all when mask is
   NULL); rep[v] = v for the first one and MCO_NONE outside the mask. */
mco_result mco_weld_exact(const double *positions, uint32_t count, const uint8_t *mask,
                          uint32_t *rep);
mco_result mco_weld_exact_threads(const double *positions, uint32_t count, const uint8_t *mask,
                                  uint32_t *rep, int threads); /* 0: the machine's cores */
/* The same with a tolerance: each vertex joins the first earlier
   representative within `distance` of it, or becomes one. */
mco_result mco_weld_tolerance(const double *positions, uint32_t count, const uint8_t *mask,
                              double distance, uint32_t *rep);

#endif /* MCO_INTERNAL_H */
