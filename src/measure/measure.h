/*
 * The measures' own tools (measure/): the bounding-volume hierarchy over a
 * mesh's triangles that compare's distances and self-intersections search.
 * The measures themselves are public (mco_compare, mco_point_distances,
 * mco_mesh_quality). Uses common/ and mesh/.
 */
#ifndef MCO_MEASURE_H
#define MCO_MEASURE_H

#include "mesh/mesh.h"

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

#endif /* MCO_MEASURE_H */
