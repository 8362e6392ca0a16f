/*
 * What src/coarsen offers the other folders and the tests: the face
 * clustering (its input, the budget per component, the initial clusterings,
 * the minimisation), refinement, the dual, its checks and the splits of
 * clusters, the placement of its vertices and the collapses back to n
 * (docs/method.md sections 1 to 7). The pipeline's other stages and what
 * they share, over the working mesh, are in stages.h; what the clusterings
 * alone share in moves.h. Uses common/ and mesh/.
 */
#ifndef MCO_COARSEN_H
#define MCO_COARSEN_H

#include "mesh/mesh.h"

/* ---- the options (options.c) ---- */

/* The coarsening options as a run uses them: the defaults of the option
   table (include/meshcoarsen.h) in place of 0, "none" (a negative value)
   as 0. */
typedef struct mco_options_used {
  uint32_t relax_rounds, optimize_rounds, max_passes;
  double faces_per_cluster, min_handle, adapt, sharp_angle;
  mco_placement placement;
  mco_budget budget;
} mco_options_used;
/* `options` checked against the table and resolved; MCO_ERROR_INVALID_ARGUMENT
   for a field outside the values the table gives it. */
mco_result mco_coarsen_options_use(const mco_coarsen_options *options, mco_options_used *used);
/* The name of a value of the choice option `name` ("hfc", "surface"); for 0
   or a value it does not have, its default's. */
const char *mco_coarsen_choice_name(const char *name, int value);

/* ---- changes of topology, as they are made (changes.c) ---- */
typedef struct mco_change_list {
  mco_topology_change *items;
  uint32_t count, capacity;
} mco_change_list;
/* Appends one; 0 when out of memory. */
int mco_change_add(mco_change_list *list, mco_topology_change_kind kind, const double *point,
                   uint32_t component);

/* ---- the budget per component (budget.c) ---- */

/* Clusters per component: largest remainder over areas with minima 4
   (closed) or 3 (with boundary); below the sum of the minima, the smallest
   components get 0. MCO_ERROR_INVALID_ARGUMENT when not even the largest
   component's minimum fits. */
mco_result mco_cluster_budget(const double *component_area, const uint8_t *component_closed,
                              uint32_t component_count, uint32_t n, uint32_t *budget);
/* Per component of a cleaned mesh (t its topology), the largest distance
   from points of it (some of its vertices and points spread by area) to
   the components of larger area (ties: of lower index); INFINITY for the
   largest: roughly what dropping it would cost. Exact up to `cap`, more
   than cap (or INFINITY) beyond: only the faces within cap of a smaller
   part are searched. */
mco_result mco_part_distances(const mco_mesh *mesh, const mco_topology *t, const double *area,
                              double cap, double *distance);
/* The least error at which every component's needs (as
   mco_cluster_budget_shape counts them) fit in n, INFINITY where their
   minima do not: no distance above it changes the budget by shape (a part
   farther is kept at any error the budget can choose). */
double mco_budget_error_all_kept(const double *area, const uint8_t *closed, uint32_t C, uint32_t n);
/* Clusters per component by shape: the least error e whose needs fit in n;
   a component kept where its distance (mco_part_distances) is over e, with
   its minimum or as many clusters as bring half its cluster diameter down
   to e; what is left by area. MCO_ERROR_INVALID_ARGUMENT when not even
   the largest component's minimum fits. */
mco_result mco_cluster_budget_shape(const double *area, const uint8_t *closed,
                                    const double *distance, uint32_t C, uint32_t n,
                                    uint32_t *budget);

/* ---- refinement (refine.c) ---- */

/* The limits of refinement, per group of faces (e.g. per component). */
typedef struct mco_refine_limits {
  const double *area;         /* the most area a face may have; negative: split every face once */
  const double *edge2;        /* optional: the squared length no edge may exceed ... */
  const uint32_t *edge_faces; /* ... while the group has fewer faces than this */
  uint32_t group_count;
} mco_refine_limits;

/* The edges' limit of the working mesh's refinement, as a fraction of the
   cluster diameter D (docs/method.md section 1). */
#define MCO_REFINE_EDGE_FRACTION 0.75

/* Splits the faces of `mesh` conformingly, each round the longest edge of
   every face over its group's limits, until none is: its area over
   limits->area, or (with limits->edge2) an edge longer than that while its
   group has fewer faces than limits->edge_faces. *face_group (one group
   per face) is replaced and follows the faces; so does *face_origin
   (optional: NULL, or pointing to NULL for none); new vertices are
   appended. *rounds counts the rounds of splits. */
mco_result mco_refine(mco_mesh *mesh, uint32_t **face_group, uint32_t **face_origin,
                      const mco_refine_limits *limits, uint32_t *rounds);

/* ---- the clusterings' input and the initial clusterings (init.c) ---- */

typedef struct mco_cluster_input {
  uint32_t face_count;
  const uint32_t *indices;                /* the cleaned mesh's faces */
  const mco_topology *topology;           /* its topology */
  const double *weight;                   /* per face: area, floored at a tiny positive value */
  const double *centroid;                 /* per face, 3 values, centred on the mesh */
  int keep_topology;                      /* moves keep each cluster's topology (disks stay disks),
                                             not only its connectivity */
  mco_vec_u32 *forced;                    /* optional: faces the growth had to give a cluster that
                                             could not take them as a disk (around a handle) */
  int threads;                            /* for the hierarchical clustering's first level and the
                                             steps the run's mco_work.threads serves (0: the machine's
                                             cores); the result does not depend on it */
  int (*cancel)(void *user, double done); /* optional: asked now and then during the long
                                   steps (the scan for handles, the clustering) with the share
                                   of the step's work done (0 to 1); nonzero stops them with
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

/* ---- the minimisation (minimise.c) ---- */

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

/* The energy F of a clustering, from scratch. */
double mco_cluster_energy(const mco_cluster_input *in, const uint32_t *face_cluster,
                          uint32_t cluster_count);
/* Moves faces across cluster edges while that lowers F by more than a tiny
   fraction of it, keeping every cluster connected and non-empty. */
mco_result mco_cluster_minimize(const mco_cluster_input *in, uint32_t *face_cluster,
                                uint32_t cluster_count, uint32_t max_passes,
                                mco_cluster_progress *progress);

/* ---- the dual (dual.c) ---- */

/* What the dual met. */
typedef struct mco_dual_defects {
  uint32_t repeated_cluster_vertices; /* a cluster twice around an input vertex (polygon skipped) */
  uint32_t oversized_polygons;        /* more than 64 clusters around one vertex (zigzag) */
  uint32_t polygons;                  /* m-gons (m >= 4) split into triangles */
} mco_dual_defects;
/* What the dual keeps from one build to the next. */
typedef struct mco_dual_cache mco_dual_cache;
mco_dual_cache *mco_dual_cache_new(void); /* NULL out of memory */
void mco_dual_cache_free(mco_dual_cache *cache);
/* The cache made to hold the clusters relabelled by map (each cluster a
   of the last build is now map[a] of cluster_count; cluster: the faces'
   new labels), so that the next build goes on from it; merged[b] marks
   the labels that two clusters or more went to. dirty (optional, per
   cluster) gets 1 for those and for the clusters of every triangle that
   holds one or changed. Where a cluster went to none (map[a] >= cluster_count),
   the next build is one from nothing. */
mco_result mco_dual_cache_relabel(mco_dual_cache *cache, const mco_mesh *mesh,
                                  const mco_topology *topology, const uint32_t *cluster,
                                  const uint32_t *map, uint32_t cluster_count,
                                  const uint8_t *merged, uint8_t *dirty);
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

/* ---- the checks of the dual (checks.c) and the splits of clusters (split.c) ---- */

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
   NULL: all, cluster by cluster on `threads` (the same marks for any). */
mco_result mco_cluster_check(const mco_mesh *mesh, const mco_topology *t, const uint32_t *cluster,
                             uint32_t cluster_count, const uint8_t *recheck, int threads,
                             uint8_t *bad, uint32_t *bad_count);
/* Splits each selected cluster of two faces or more in two connected
   halves: its face farthest from its centroid keeps the cluster, the face
   farthest from that one starts a new cluster (numbered from cluster_count
   on, in the order of the clusters split), and every face goes to the seed
   nearest it along paths through the cluster's faces. *new_count: the
   clusters after. */
mco_result mco_cluster_split(const mco_cluster_input *in, uint32_t *face_cluster,
                             uint32_t cluster_count, const uint8_t *selected, uint32_t *new_count);

/* ---- placement (place.c) ---- */

/* Each cluster's vertex at the point of its own faces nearest its mass
   centroid (the constrained centroid); with `only` (per cluster), the
   vertices of the clusters marked there, the others left as they are. On
   `threads` (as mco_thread_count takes them), the same result for any. */
mco_result mco_place_on_surface(const mco_mesh *mesh, const uint32_t *cluster, const double *weight,
                                uint32_t cluster_count, const uint8_t *only, int threads,
                                double *position);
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
   the nearest point of its own cluster's faces; on `threads`, the same
   result for any. */
mco_result mco_relax_on_clusters(const mco_mesh *mesh, const mco_topology *t,
                                 const uint32_t *cluster, uint32_t cluster_count,
                                 const uint32_t *triangles, uint32_t triangle_count,
                                 uint32_t rounds, int threads, double *position);
/* Each cluster's vertex: the input vertex of its faces nearest to its mass
   centroid that no earlier cluster has taken (the paper's placement);
   where others took every one, the point of its faces nearest the
   centroid; a cluster without faces is left as it is. */
mco_result mco_place_at_vertices(const mco_mesh *mesh, const uint32_t *cluster,
                                 const double *weight, uint32_t cluster_count, double *position);

/* No two vertices of a mesh at one position: each vertex at the position
   of one earlier in position order moves a tenth of the way towards the
   mean of its neighbours, rounds repeated until none shares one. */
mco_result mco_mesh_positions_apart(mco_mesh *mesh);

/* ---- the collapses back to n (collapse.c) ---- */

/* What mco_collapse_to did. */
typedef struct mco_collapse_report {
  uint32_t collapses, collapses_folding, holes_closed, holes_opened, handles_cut, necks_cut,
      components_dropped, edge_splits, flips;
  mco_change_list changes; /* each with the given vertex it happened at as its component */
} mco_collapse_report;
/* Brings a manifold, consistently oriented triangle mesh to exactly n
   vertices: edge collapses under the link condition, the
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

#endif /* MCO_COARSEN_H */
