/*
 * What the pipeline (coarsen.c) and the stages' modules share, private to
 * src/coarsen, in the order the stages run: the progress of a stage; the
 * working mesh, its surgery and its budgets; its refinement and the
 * clusterings' input made from it; the handles too thin for the clusters;
 * sharp edges; adaptive density; the repairs; the placement over the
 * working mesh; the optimisation.
 */
#ifndef MCO_COARSEN_STAGES_H
#define MCO_COARSEN_STAGES_H

#include "coarsen/coarsen.h"

/* ---- a stage's progress (coarsen.c) ----
   The pipeline's stages have their names and shares of the run in one
   table (coarsen.c); a stage gets its row as a mco_stage_progress, through
   which it reports progress and learns of a cancellation (every report is
   a point where the callback may cancel) without knowing the pipeline.
   What the run has reported so far is shared by all its stages, so that
   the callback never sees a stage before one it has seen, nor a share
   lower than one it has seen (a stage that runs again after a later one,
   such as the repairs after the collapses, reports as that later one). */
typedef struct mco_run_progress {
  int stage;        /* the latest stage reported (its index in the table), -1: none */
  const char *name; /* its name */
  double done;      /* the highest share reported */
} mco_run_progress;
typedef struct mco_stage_progress {
  mco_progress_callback callback; /* the options' (optional) */
  void *user;
  const char **report_stage; /* gets the name reported when the stage starts (the report's) */
  mco_run_progress *run;     /* the run's progress so far */
  int index;                 /* the stage's row in the table */
  const char *name;
  double begin, end; /* the share of the run done when the stage starts, and ends */
} mco_stage_progress;
/* The stage starts (or starts again): its name into *report_stage, the
   callback at its start share; nonzero when the callback asks to stop. */
int mco_stage_start(const mco_stage_progress *s);
/* `done` (0 to 1) of the stage's work done, with the stage as a callback's
   user (for mco_cluster_input.cancel and mco_optimize's cancel): the share
   between its begin and end; nonzero when the callback asks to stop. */
int mco_stage_at(void *stage, double done);
/* The part of stage s from `from` to `to` (shares of the stage, 0 to 1) as
   a stage of its own: its reports fall in that part of s's. */
mco_stage_progress mco_stage_part(const mco_stage_progress *s, double from, double to);
/* After pass `pass` of a minimisation (for mco_cluster_progress.tick, with
   the stage as user): the share moves towards the stage's end as passes
   go; nonzero to stop. */
int mco_stage_pass(void *stage, uint32_t pass);

/* ---- the working mesh and its surgery (surgery.c, budget.c, changes.c) ---- */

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
  int threads; /* the threads the run may use, as mco_thread_count takes them */
} mco_work;
void mco_work_free(mco_work *w);
/* Lists the boundary loops of a cleaned mesh: *halfedges holds each loop's
   half-edges in order, loop after loop. */
mco_result mco_find_loops(const mco_mesh *mesh, const mco_topology *t, mco_vec_u32 *halfedges,
                          mco_boundary_loop **loops, uint32_t *loop_count);
/* Marks the loops that stay (keep): per component, the longest of at
   least 2 D (area: per component), floor(n_c / 3) at most, and one at least
   where the budget is 3 (docs/method.md section 2, "Short boundary loops"). */
mco_result mco_choose_loops(mco_boundary_loop *loops, uint32_t loop_count, const uint32_t *budget,
                            const double *area, uint32_t component_count);
/* w->mesh and w->group: the faces of the components with a budget, and a
   fan over every loop not kept (*capped counts them). */
mco_result mco_build_work_mesh(const mco_mesh *clean, const mco_topology *t, const uint32_t *budget,
                               const mco_boundary_loop *loops, uint32_t loop_count,
                               const mco_vec_u32 *loop_halfedges, mco_work *w, uint32_t *capped);
/* face_map (per input face, its face in the cleaned mesh of clean_faces;
   MCO_NONE: none) turned into each input face's cluster: a cleaned face's
   is the cluster of its piece of largest area (the lowest piece on a tie),
   or where a cut removed every piece, its heir's. */
mco_result mco_work_face_vertices(const mco_work *w, uint32_t clean_faces, uint32_t *face_map,
                                  uint32_t input_faces);

/* The components without a budget (`component_dropped`), each at its
   first face's first vertex. */
mco_result mco_change_add_dropped(const mco_mesh *clean, const mco_topology *t,
                                  const uint32_t *budget, mco_change_list *changes);

/* w->budget: each working component's budget, its cleaned component's
   (budget, C of them), shared by area where a cut made pieces of it; they
   add up to n. */
mco_result mco_work_budgets(mco_work *w, const uint32_t *budget, uint32_t C, uint32_t n);

/* ---- the working mesh refined, and the clusterings' input from it (refine.c, init.c) ---- */

/* The working mesh refined for its budget (budget per cleaned component,
   C of them): no face above limit[c] = area[c] / (s budget[c]), area[c]
   the component's area on the mesh as it is. */
mco_result mco_refine_work(mco_work *w, const uint32_t *budget, uint32_t C, double s, double *area,
                           double *limit, uint32_t *rounds);
/* Every face of each cleaned component one of whose working pieces has
   fewer faces than its budget, split once; *refined says whether any was. */
mco_result mco_refine_short_pieces(mco_work *w, uint32_t C, int *refined);

/* w->weight (face areas, floored at 1e-9 of the mean) and w->centroid
   (centred on their bounding box) made again, and `in` set to the working
   mesh with them (keep_topology on); the optional fields are left. */
mco_result mco_cluster_input_make(mco_work *w, int threads, mco_cluster_input *in);

/* ---- handles too thin for the clusters (surgery.c; the scan: split.c) ---- */

/* Cuts the handles that the forced faces (growth wrapped a cluster around
   them) sit on; *cut counts the rings removed. */
mco_result mco_cut_handles(mco_work *w, const mco_vec_u32 *forced, uint32_t *cut);
/* Cuts the handles found by disks of `clusters` clusters' area that meet
   themselves (on components of genus above 0); *cut counts them. */
mco_result mco_cut_thin_handles(mco_work *w, const mco_cluster_input *in, double clusters,
                                uint32_t *cut);

/* Grows disks of faces of at most area_limit[c] (per component; 0: none)
   from seeds spread over the mesh and offers each face where a disk's front
   met itself to `candidate` with the disk's faces (region[g] == id); a
   candidate returning nonzero ends that disk (negative: out of memory). */
mco_result mco_cluster_scan_handles(const mco_cluster_input *in, const double *area_limit,
                                    int (*candidate)(void *user, uint32_t f, const uint32_t *region,
                                                     uint32_t id),
                                    void *user);

/* ---- sharp edges (features.c) ---- */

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

/* The working mesh's sharp edges for n clusters (w->budget per component),
   at the clusters' scale, dropped on components too coarse for them
   (docs/method.md section 7); *penalty (per component, always made) the
   minimisation's penalty per unit of length of one between two clusters,
   *list the sharp half-edges h < opposite (*count of them; made when there
   are any). */
mco_result mco_features_for_clusters(const mco_work *w, uint32_t n, double angle_degrees,
                                     mco_features *features, double **penalty, uint32_t **list,
                                     uint32_t *count);

/* ---- adaptive density (density.c) ---- */

/* Multiplies each face's weight (its area) by a density under which the
   clusters' sizes follow the curvature that the clusters `cluster` (a
   uniform clustering of cluster_count clusters) show, graded so that sizes
   grow by at most (gradation - 1) times the distance; each component's
   weights keep their sum. budget: the clusters per component of topology. */
mco_result mco_adapt_weights(const mco_mesh *mesh, const mco_topology *topology,
                             const uint32_t *cluster, uint32_t cluster_count,
                             const uint32_t *budget, double gradation, double *weight);

/* ---- the repairs (repair.c) ---- */

/* The dual of the clustering w->cluster repaired and brought back to n
   vertices (docs/method.md section 6): clusters split until the dual is a
   manifold, edge collapses back to n, then, where the collapses merged
   clusters, the minimisation again and its dual taken where it passes every
   check (else the repairs again, at most four rounds). *coarse (replaced)
   is the mesh, w->cluster relabelled to its vertices; the collapse stage's
   changes of topology are appended to `changes` and its figures, seconds
   and rounds go into `rep`; `contacts`: the minimisation's, kept between
   its calls. */
mco_result mco_repair(const mco_cluster_input *in, mco_work *w, uint32_t n, uint32_t max_passes,
                      mco_placement placement, mco_stage_progress *repair,
                      mco_stage_progress *collapse, mco_cluster_contacts *contacts,
                      mco_mesh *coarse, mco_change_list *changes, mco_coarsen_report *rep);

/* ---- the placement over the working mesh (place.c) ---- */

/* has[c] = 1 for each of the n clusters that holds a face (n bytes, zeroed
   by the caller). */
void mco_clusters_with_faces(const mco_work *w, uint32_t n, uint8_t *has);
/* Each cluster's vertex by the placement asked for, on the input boundary
   and apart (docs/method.md section 7). With raw (the default placement
   only), raw holds each cluster's vertex from its own faces (before
   mco_place_apart), made again for the clusters marked in `only` (all where
   NULL) and kept for the others. */
mco_result mco_place_clusters(const mco_work *w, uint32_t n, mco_placement placement,
                              const uint8_t *only, double *raw, double *position);
/* After the collapses (w->cluster relabelled to the n vertices): each
   vertex that stands for clusters placed again on their faces; the others
   keep their position in `coarse`. */
mco_result mco_place_merged(const mco_work *w, uint32_t n, mco_placement placement,
                            mco_mesh *coarse);

/* ---- the optimisation at fixed n (optimize.c) ---- */

/* `rounds` of optimisation of the coarse mesh at fixed n: valence and
   quality flips, edge collapses each paired with a split elsewhere,
   tangential relaxation, projection onto `surface`, whose face f belongs to
   coarse vertex face_vertex[f] (MCO_NONE: to none) and weighs weight[f]
   (its area, times the density with adaptive sizes; NULL: its area).
   *flips counts the flips, *moves the collapse-split pairs; on_features[0]
   and [1] the vertices put on sharp edges and on corners. With
   cluster_vertex (optional, coarse->vertex_count values): for each vertex
   as given, the vertex that stands for its faces after (itself, or the one
   its edge collapsed into). `cancel` (optional), asked before each round,
   stops it with MCO_ERROR_CANCELLED when it returns nonzero. The faces'
   count changes by one for each pair of which one edge, not both, is on the
   boundary. */
mco_result mco_optimize(mco_mesh *coarse, const mco_mesh *surface,
                        const mco_topology *surface_topology, const uint32_t *face_vertex,
                        const double *weight, const mco_features *features,
                        const mco_feature_segments_of *segments, uint32_t rounds,
                        int (*cancel)(void *user, double done), void *cancel_user, uint32_t *flips,
                        uint32_t *moves, uint32_t on_features[2], uint32_t *cluster_vertex);

#endif /* MCO_COARSEN_STAGES_H */
