/*
 * The coarse mesh as the optimisation at fixed n edits it (private to
 * src/coarsen): its half-edges, its vertices' flags, the clusters each
 * vertex stands for and the edge length it asks for; shared by the rounds,
 * flips and relaxation (optimize.c) and the collapses paired with splits
 * (pairs.c). docs/method.md section 7.
 */
#ifndef MCO_COARSEN_OPTIMIZE_H
#define MCO_COARSEN_OPTIMIZE_H

#include "coarsen/stages.h"

enum { OPT_BOUNDARY = 1, OPT_SHARP = 2, OPT_CORNER = 4 };

/* The Q below which a triangle is bad: no flip or move makes one (nor a
   worse one where there is one already), and a pair with one flips where
   that raises the worse of its two Q. */
#define MCO_OPT_Q_FLOOR 0.5

typedef struct mco_opt {
  uint32_t V, T;
  uint32_t *tri;          /* the output's indices, changed in place by flips */
  mco_mesh *coarse;       /* whose indices tri is (moved when more room is needed) */
  uint32_t capacity;      /* triangle slots of tri and opp; T of them used so far */
  mco_vec_u32 free_slots; /* slots of T that a collapse emptied (all MCO_NONE) */
  double *pos;            /* the output's positions, moved in place */
  uint32_t *opp;          /* per half-edge 3 t + k (corner k to k + 1): the opposite one */
  uint32_t *out;    /* per vertex: a half-edge leaving it; on the boundary, the boundary one */
  uint32_t *degree; /* per vertex: its edges */
  uint8_t *flags;   /* per vertex: OPT_BOUNDARY */
  /* the input surface: faces by the output vertex whose cluster holds them */
  const mco_mesh *surface;
  const uint32_t *surface_opposite;
  uint32_t *cluster_start, *cluster_faces;
  /* per output vertex, the clusters whose faces it stands for: a list from
     cluster_head[v] through cluster_next[c] (a vertex of a collapsed edge
     hands its clusters to the one kept; one made by a split has none) */
  uint32_t *cluster_head, *cluster_next;
  /* per output vertex: the edge length its clusters' area asks for */
  double *size;
  uint8_t *touched; /* scratch: the vertices a pass of collapses and splits changed */
  /* per output vertex: the farthest any point of one of its cluster's faces
     lies from that face's first corner (a bound for skipping faces) */
  double *cluster_reach;
  uint32_t *ring; /* scratch: one vertex's neighbours */
  /* optional: the input's sharp edges, those inside each vertex's cluster */
  const mco_features *features;
  const mco_feature_segments_of *segments;
} mco_opt;

static inline const double *mco_opt_position(const mco_opt *o, uint32_t v) {
  return o->pos + 3 * (size_t)v;
}

/* Half-edge h's ends and apexes: u -> v in u v x, and y of v u y across
   it (MCO_NONE on the boundary). */
static inline void mco_opt_quad(const mco_opt *o, uint32_t h, uint32_t four[4]) {
  uint32_t g = o->opp[h];
  four[0] = o->tri[h], four[1] = o->tri[mco_halfedge_next(h)];
  four[2] = o->tri[mco_halfedge_prev(h)];
  four[3] = g == MCO_NONE ? MCO_NONE : o->tri[mco_halfedge_prev(g)];
}

/* The half-edge leaving the start of h that starts its fan: on the
   boundary, the one with no opposite. */
uint32_t mco_opt_fan_start(const mco_opt *o, uint32_t h);
/* v's neighbours in counter-clockwise order into o->ring; their count. */
uint32_t mco_opt_ring(const mco_opt *o, uint32_t v);
/* A triangle's Q (2 sqrt(3) inradius over its longest edge). */
double mco_opt_triangle_q(const double *a, const double *b, const double *c);
/* Whether interior half-edge h runs along the input's sharp edges. */
int mco_opt_follows_feature(const mco_opt *o, uint32_t h);
/* The point nearest p of the surface faces of the clusters vertex v
   stands for (with `boundary`, of their boundary edges only) into q, where
   nearer than *best (the squared distance, updated). */
void mco_opt_closest_of_vertex(const mco_opt *o, uint32_t v, int boundary, const double *p,
                               double *best, double *q);
/* The same over the vertices c[0 .. count), from no bound: the squared
   distance (INFINITY: they stand for no face). */
double mco_opt_closest_of_vertices(const mco_opt *o, const uint32_t *c, int count, const double *p,
                                   double *q);

/* ---- pairs.c ---- */

/* o->size, from the clusters' face weights (NULL: their areas); 0 out of
   memory. */
int mco_opt_set_sizes(mco_opt *o, const double *weight);
/* One pass of collapses each paired with a split; into *pairs the pairs
   made; 0 out of memory. */
int mco_opt_pairs_pass(mco_opt *o, uint32_t *pairs);

#endif /* MCO_COARSEN_OPTIMIZE_H */
