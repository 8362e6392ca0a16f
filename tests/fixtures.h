/*
 * The small meshes and helpers the unit tests share (fixtures.c): meshes
 * built from literal arrays or by a generator (grids, boxes, icospheres,
 * cylinders, tori), the clustering's input for them, and the measures
 * several modules' tests check (Q, angles, valences, edges, distances).
 * Everything aborts when out of memory.
 */
#ifndef MCO_TESTS_FIXTURES_H
#define MCO_TESTS_FIXTURES_H

#include "coarsen/stages.h"

#include <stddef.h>
#include <stdint.h>

/* calloc that aborts when out of memory. */
void *checked_calloc(size_t count, size_t size);
/* A mesh holding copies of the arrays (aborts when out of memory). */
mco_mesh make_mesh(const double *positions, uint32_t vertex_count, const uint32_t *indices,
                   uint32_t face_count);
/* A tetrahedron, outward-facing: 4 vertices, 4 faces. */
extern const double tet_p[12];
extern const uint32_t tet_f[12];
/* The number of pairs of faces that run an edge they share the same way
   (0 in an oriented mesh). */
int count_same_direction_edges(const mco_mesh *m);
/* mco_read_memory of a NUL-terminated text in `format`. */
mco_result read_text(const char *text, mco_format format, mco_mesh *m, mco_error *e);
/* 1 when `text` is one JSON object or array with balanced brackets,
   strings closed and nothing after it. */
int brackets_balance(const char *text);

/* ---- the coarsening's output (checks that count in check.h) ---- */

/* Reads DATA_DIR/meshes/NAME.ply; a missing mesh fails loudly (0). */
int read_data_mesh(const char *data_dir, const char *name, mco_mesh *m);
/* The output is what mco_coarsen promises: exactly n vertices, all used,
   manifold, no degenerate or duplicate face, oriented (a clean-up flips
   nothing), and the report's energy fell strictly at every pass that
   moved. */
void check_output(const char *what, const mco_mesh *out, uint32_t n, const mco_coarsen_report *rep);
/* A torus of radii R (ring) and r (tube), nu by nv vertices, faces
   outward, into *m. */
void make_torus_tube(double R, double r, uint32_t nu, uint32_t nv, mco_mesh *m);
/* 1 when a and b are the same mesh, bit for bit. */
int same_mesh(const mco_mesh *a, const mco_mesh *b);
/* No output vertex farther from the input surface than one cluster
   diameter D = 2 sqrt(A / (pi n)) (the input's area shared by the n
   vertices). */
void check_near_input(const char *what, const mco_mesh *input, const mco_mesh *out, uint32_t n,
                      double area);
/* Components, their genus and boundary loops summed, and the signed
   volume: what the optimisation at fixed n must not change. */
typedef struct shape {
  uint32_t components, faces, vertices;
  int64_t genus, loops;
  double volume;
} shape;
shape shape_of(const mco_mesh *m);

/* ---- meshes for the stages' tests ---- */

/* A copy of a mesh. */
mco_mesh copy_mesh(const mco_mesh *a);
/* xorshift64: the tests' random numbers, and a value in [-1, 1). */
uint64_t next_random(uint64_t *x);
double uniform_pm1(uint64_t *x);
/* A planar grid in z = 0 of nx x ny cells over [0, w] x [0, h]: vertex
   (i, j) is j (nx + 1) + i; cell (i, j) holds faces 2 (j nx + i) and
   2 (j nx + i) + 1, split along its diagonal from (i, j) to (i + 1, j + 1)
   (counter-clockwise seen from +z). */
mco_mesh make_grid(uint32_t nx, uint32_t ny, double w, double h);
/* Moves every vertex of a planar grid (make_grid) off the boundary by up to
   `amount` in x and y (deterministic); boundary vertices stay. */
void jitter_grid(mco_mesh *m, uint32_t nx, uint32_t ny, double amount, uint64_t seed);
/* The closed box [-1, 1]^3 with n x n cells on each side (6 * 2 n^2
   faces), oriented outwards; the vertices of the cell lattice are shared. */
mco_mesh make_box(uint32_t n);
/* An icosphere: the icosahedron split 1-to-4 `subdivisions` times, every
   vertex then at distance `radius` from the origin. */
mco_mesh make_icosphere(int subdivisions, double radius);
/* An open cylinder of radius r around the z axis, z from 0 to height:
   `segments` around, `rings` rows of quads, each split in two, oriented
   outwards. */
mco_mesh make_cylinder(uint32_t segments, uint32_t rings, double r, double height);
/* Appends b to *a (its vertices moved by `shift`): a second component. */
void append_mesh(mco_mesh *a, const mco_mesh *b, const double *shift);
/* Flips edge a b of m by hand: (a, b, x) and (b, a, y) become (a, y, x)
   and (y, b, x). 1 when the edge has two triangles (in those directions). */
int flip_edge(mco_mesh *m, uint32_t a, uint32_t b);
mco_topology make_topology(const mco_mesh *m);
double face_area(const mco_mesh *m, uint32_t f);
/* The clustering's input for a mesh: weights the faces' areas, centroids
   the faces' (not centred: the tests' meshes lie near the origin). The
   arrays are the caller's (free_cluster_input). */
mco_cluster_input make_cluster_input(const mco_mesh *m, const mco_topology *t);
void free_cluster_input(mco_cluster_input *in);
/* Clusters by the library's hierarchical face clustering then its
   minimisation: budget[c] clusters in component c of in->topology. Returns
   the labels (free), their count in *count. */
uint32_t *cluster_hierarchically(const mco_cluster_input *in, const uint32_t *budget,
                                 uint32_t *count);
/* Whether the faces of cluster c form one piece through the topology
   (and there is at least one). */
int cluster_connected(const mco_topology *t, const uint32_t *cluster, uint32_t F, uint32_t c);
/* Mesh measures: mean Q and the smallest angle (radians) of its triangles;
   the share of its interior vertices (one closed fan) of valence 6. */
double mean_q(const mco_mesh *m);
double smallest_q(const mco_mesh *m); /* the least Q of a face (1 with none) */
double smallest_angle(const mco_mesh *m);
double valence6_share(const mco_mesh *m);
/* The number of distinct undirected edges, and whether every directed edge
   is used once at most and every undirected one by two faces at most (a
   consistently oriented manifold, no edge twice). */
int edges_manifold(const mco_mesh *m, uint32_t *edge_count);
/* The edges at each vertex (distinct neighbours), into valence[]. */
void valences(const mco_mesh *m, uint32_t *valence);
/* The squared distance from p to the faces f of `surface` with
   (cluster == NULL || cluster[f] == c), and the nearest point into q
   (optional). */
double distance2_to_faces(const mco_mesh *surface, const uint32_t *cluster, uint32_t c,
                          const double *p, double *q);
/* The weighted mass centroid of cluster c (weights per face). */
void cluster_centroid(const mco_mesh *m, const uint32_t *cluster, const double *weight, uint32_t c,
                      double *z);

/* ---- real meshes for the clusterings' tests ---- */

/* Every cluster of 0 .. n - 1 one piece through face adjacency, and none
   empty. */
int clusters_connected(const mco_topology *t, const uint32_t *cluster, uint32_t F, uint32_t n);
/* Random faces take a neighbour's cluster (`changes` times); with split,
   a face and its neighbours also go to a new cluster (*count grows). */
void change_clusters(const mco_topology *t, uint32_t F, uint32_t *cluster, uint32_t *count,
                     int changes, int split, uint64_t *x);
/* A real mesh read and cleaned, with its topology, and the clusterings'
   input for n clusters: each face's weight (its area, floored at 1e-9 of
   the mean), its centroid (centred on the box), and the budget per
   component (of which `budget_result` is mco_cluster_budget's result). */
typedef struct real_clustering {
  mco_mesh raw, mesh;
  mco_clean_report report;
  mco_topology topology;
  double *weight, *centroid, *area;
  uint8_t *closed;
  uint32_t *budget, n;
  mco_result budget_result;
  mco_cluster_input in;
} real_clustering;
/* Loads DATA_DIR/meshes/NAME.ply (data_dir and name); MCO_OK, or the
   reader's or clean-up's result (the caller's CHECK fails loudly). */
mco_result real_clustering_load(real_clustering *r, const char *data_dir, const char *name,
                                uint32_t n);
void real_clustering_free(real_clustering *r);
/* The meshes and sizes the clusterings' tests run on. */
enum { REAL_CLUSTERINGS = 6 };
extern const char *const real_clustering_names[REAL_CLUSTERINGS];
extern const uint32_t real_clustering_sizes[REAL_CLUSTERINGS];

#endif
