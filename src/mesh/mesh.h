/*
 * The mesh and what the coarsening reads off it: the vertex -> corner
 * incidence, welding, the edge walk (half-edge pairing, fans, components),
 * the topology of a cleaned mesh, the clean-up that hands it over, the
 * working scale of far-scaled coordinates, and a bounding-volume hierarchy
 * over its triangles. Uses common/ only.
 */
#ifndef MCO_MESH_H
#define MCO_MESH_H

#include "common/common.h"

/* The power of two by which the pipeline works on a mesh's coordinates:
   0 unless its largest coordinate or its extent lies outside 2^-40 ..
   2^40 (their squares and fourth powers would overflow or underflow), then
   one that brings its extent near 1 (scale.c). */
int mco_working_scale(const mco_mesh *mesh);
/* x[i] *= 2^scale for count values (exact within the range of doubles). */
void mco_scale_positions(double *x, size_t count, int scale);

/* ---- vertex -> corner incidence (counting sort), used by stats, clean-up
   and topology. Corner c = 3 * face + k. ---- */

typedef struct mco_incidence {
  uint32_t *offsets; /* vertex_count + 1 */
  uint32_t *corners; /* 3 * face_count, grouped by vertex, in face order */
  uint32_t *ends;    /* optional, 2 per corner beside corners[]: the corner's next and
                        previous vertex, so that a walk over the vertices reads its
                        faces' indices in order instead of from all over the mesh */
} mco_incidence;
/* Builds the incidence on `parts` threads (the same result for any
   number); with_ends: also ends[]. */
mco_result mco_incidence_build(const mco_mesh *mesh, mco_incidence *inc, int parts, int with_ends);
void mco_incidence_free(mco_incidence *inc);
/* The most corners any vertex of [begin, end) has. */
uint32_t mco_incidence_longest(const mco_incidence *inc, uint32_t begin, uint32_t end);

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
  int threads; /* 0: as many as cores (up to MCO_DEFAULT_THREADS_CAP); results do not depend on it
                */
} mco_pair_extras;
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

/* mco_clean that also hands over the cleaned mesh's topology (optional)
   and, with face_map (optional, input->face_count entries), each input
   face's face in the output: MCO_NONE for a degenerate one, a repeat's
   that of the face it repeats. */
mco_result mco_clean_topology(const mco_mesh *input, const mco_clean_options *options,
                              mco_mesh *output, mco_clean_report *report, mco_topology *topology,
                              uint32_t *face_map);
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
                          uint32_t *rep, int threads); /* 0: the machine's cores */
/* The same with a tolerance: each vertex joins the first earlier
   representative within `distance` of it, or becomes one. */
mco_result mco_weld_tolerance(const double *positions, uint32_t count, const uint8_t *mask,
                              double distance, uint32_t *rep);

/* ---- the bounding-volume hierarchy over a mesh's triangles (bvh.c):
   compare's distances and self-intersections, the budget's distances
   between parts ---- */

typedef struct mco_bvh_node {
  double lo[3], hi[3];
  uint32_t first, count; /* leaf: triangles order[first .. first + count); inner: count 0 */
  uint32_t left, right;
} mco_bvh_node;

typedef struct mco_bvh {
  const mco_mesh *mesh;
  mco_bvh_node *nodes;
  uint32_t node_count;
  uint32_t *order;
  double *centre; /* per triangle */
} mco_bvh;

/* The hierarchy of mesh m's triangles (m must outlive it). */
mco_result mco_bvh_build(const mco_mesh *m, mco_bvh *b);
void mco_bvh_free(mco_bvh *b);
/* The squared distance from p to the nearest triangle; stack: room for
   2 node_count + 64 values. */
double mco_bvh_distance2(const mco_bvh *b, const double *p, uint32_t *stack);
/* node_rank[i]: the least face_rank over node i's triangles (room for
   b->node_count). */
void mco_bvh_node_min(const mco_bvh *b, const uint32_t *face_rank, uint32_t *node_rank);
/* mco_bvh_distance2 over the triangles whose face_rank is below `below`
   only (node_rank from mco_bvh_node_min); INFINITY where none is. */
double mco_bvh_distance2_below(const mco_bvh *b, const double *p, uint32_t *stack,
                               const uint32_t *face_rank, const uint32_t *node_rank,
                               uint32_t below);

#endif /* MCO_MESH_H */
