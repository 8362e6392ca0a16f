/*
 * A bounding-volume hierarchy over a mesh's triangles (median splits of
 * the triangles' centres along each box's longest axis, four triangles a
 * leaf) and the squared distance from a point to the nearest triangle,
 * searched nearer child first and pruned by the boxes; also to the nearest
 * of the triangles ranked below a given rank (the budget's distances
 * between parts), pruned by each node's least rank too.
 */
#include "mesh/mesh.h"

#include <stdlib.h>
#include <string.h>

void mco_bvh_free(mco_bvh *b) {
  free(b->nodes);
  free(b->order);
  free(b->centre);
  memset(b, 0, sizeof *b);
}

/* The nodes' triangles are sorted without shared state (any number of
   threads build at once) in the order of their centres' coordinates on the
   node's axis, ties by triangle index: a total order, so the permutation
   is unique. Each triangle is a record of two words, an unsigned key in
   the order of its coordinate, then its index. */

/* x's bits as an unsigned key in the order of the doubles (-0 as +0). */
static uint64_t order_key(double x) {
  if (x == 0) x = 0;
  uint64_t u;
  memcpy(&u, &x, sizeof u);
  return u >> 63 ? ~u : u | (1ull << 63);
}

/* By key, then by index. */
static int compare_records(const void *a, const void *b) {
  const uint64_t *x = (const uint64_t *)a, *y = (const uint64_t *)b;
  if (x[0] != y[0]) return x[0] < y[0] ? -1 : 1;
  return x[1] < y[1] ? -1 : x[1] > y[1];
}

/* Sorts order[0 .. count) by their centres on `axis` through records
   (room for 2 count words): many by a stable radix sort of the keys, then
   each run of equal keys by index; few by qsort. 0 when out of memory. */
static int sort_by_centre(uint32_t *order, uint32_t count, const double *centre, int axis,
                          uint64_t *records) {
  for (uint32_t i = 0; i < count; ++i) {
    records[2 * (size_t)i] = order_key(centre[3 * (size_t)order[i] + (size_t)axis]);
    records[2 * (size_t)i + 1] = order[i];
  }
  if (count < 512) {
    qsort(records, count, 2 * sizeof(uint64_t), compare_records);
  } else {
    if (!mco_radix_sort(records, count, 2, 0)) return 0;
    for (uint32_t i = 0, j; i < count; i = j) {
      for (j = i + 1; j < count && records[2 * (size_t)j] == records[2 * (size_t)i];) ++j;
      if (j - i > 1) qsort(records + 2 * (size_t)i, j - i, 2 * sizeof(uint64_t), compare_records);
    }
  }
  for (uint32_t i = 0; i < count; ++i) order[i] = (uint32_t)records[2 * (size_t)i + 1];
  return 1;
}

mco_result mco_bvh_build(const mco_mesh *m, mco_bvh *b) {
  memset(b, 0, sizeof *b);
  b->mesh = m;
  uint32_t F = m->face_count;
  b->nodes = (mco_bvh_node *)mco_alloc_array(2 * (size_t)F + 1, sizeof(mco_bvh_node));
  b->order = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  b->centre = (double *)mco_alloc_array(3 * (size_t)F + 1, sizeof(double));
  uint32_t *stack = (uint32_t *)mco_alloc_array(2 * (size_t)F + 64, sizeof(uint32_t));
  uint64_t *records = (uint64_t *)mco_alloc_array(2 * (size_t)F + 1, sizeof(uint64_t));
  if (!b->nodes || !b->order || !b->centre || !stack || !records) {
    free(stack);
    free(records);
    mco_bvh_free(b);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t f = 0; f < F; ++f) {
    b->order[f] = f;
    mco_face_centroid(m, f, b->centre + 3 * (size_t)f);
  }
  b->node_count = 1;
  b->nodes[0].first = 0;
  b->nodes[0].count = F;
  uint32_t top = 0;
  stack[top++] = 0;
  while (top) {
    mco_bvh_node *node = &b->nodes[stack[--top]];
    for (int k = 0; k < 3; ++k) node->lo[k] = INFINITY, node->hi[k] = -INFINITY;
    for (uint32_t i = node->first; i < node->first + node->count; ++i)
      for (int c = 0; c < 3; ++c) {
        const double *p = mco_face_vertex(m, b->order[i], c);
        for (int k = 0; k < 3; ++k) {
          if (p[k] < node->lo[k]) node->lo[k] = p[k];
          if (p[k] > node->hi[k]) node->hi[k] = p[k];
        }
      }
    if (node->count <= 4) continue;
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (node->hi[k] - node->lo[k] > node->hi[axis] - node->lo[axis]) axis = k;
    if (!sort_by_centre(b->order + node->first, node->count, b->centre, axis, records)) {
      free(stack);
      free(records);
      mco_bvh_free(b);
      return MCO_ERROR_OUT_OF_MEMORY;
    }
    uint32_t half = node->count / 2;
    uint32_t l = b->node_count++, r = b->node_count++;
    b->nodes[l].first = node->first, b->nodes[l].count = half;
    b->nodes[r].first = node->first + half, b->nodes[r].count = node->count - half;
    node->left = l, node->right = r, node->count = 0;
    stack[top++] = l;
    stack[top++] = r;
  }
  free(stack);
  free(records);
  return MCO_OK;
}

static double box_distance2(const mco_bvh_node *n, const double *p) {
  double d = 0;
  for (int k = 0; k < 3; ++k) {
    double e = p[k] < n->lo[k] ? n->lo[k] - p[k] : p[k] > n->hi[k] ? p[k] - n->hi[k] : 0;
    d += e * e;
  }
  return d;
}

void mco_bvh_node_min(const mco_bvh *b, const uint32_t *face_rank, uint32_t *node_rank) {
  /* children come after their parent: from the last node back */
  for (uint32_t i = b->node_count; i-- > 0;) {
    const mco_bvh_node *n = &b->nodes[i];
    uint32_t least = MCO_NONE;
    if (n->count)
      for (uint32_t k = n->first; k < n->first + n->count; ++k) {
        uint32_t r = face_rank[b->order[k]];
        if (r < least) least = r;
      }
    else
      least = node_rank[n->left] < node_rank[n->right] ? node_rank[n->left] : node_rank[n->right];
    node_rank[i] = least;
  }
}

/* The search of both queries: with face_rank, the triangles ranked below
   `below` only. */
static double nearest2(const mco_bvh *b, const double *p, uint32_t *stack,
                       const uint32_t *face_rank, const uint32_t *node_rank, uint32_t below) {
  double best = INFINITY, q[3];
  uint32_t top = 0;
  stack[top++] = 0;
  while (top) {
    uint32_t at = stack[--top];
    const mco_bvh_node *n = &b->nodes[at];
    if (box_distance2(n, p) >= best || (node_rank && node_rank[at] >= below)) continue;
    if (n->count) {
      for (uint32_t i = n->first; i < n->first + n->count; ++i) {
        uint32_t f = b->order[i];
        if (face_rank && face_rank[f] >= below) continue;
        double d =
            mco_triangle_closest(p, mco_face_vertex(b->mesh, f, 0), mco_face_vertex(b->mesh, f, 1),
                                 mco_face_vertex(b->mesh, f, 2), q);
        if (d < best) best = d;
      }
      continue;
    }
    /* the nearer child last, so that it is searched first */
    const mco_bvh_node *l = &b->nodes[n->left], *r = &b->nodes[n->right];
    if (box_distance2(l, p) < box_distance2(r, p)) {
      stack[top++] = n->right;
      stack[top++] = n->left;
    } else {
      stack[top++] = n->left;
      stack[top++] = n->right;
    }
  }
  return best;
}

/* The squared distance from p to the nearest triangle of the hierarchy. */
double mco_bvh_distance2(const mco_bvh *b, const double *p, uint32_t *stack) {
  return nearest2(b, p, stack, NULL, NULL, 0);
}

double mco_bvh_distance2_below(const mco_bvh *b, const double *p, uint32_t *stack,
                               const uint32_t *face_rank, const uint32_t *node_rank,
                               uint32_t below) {
  return nearest2(b, p, stack, face_rank, node_rank, below);
}
