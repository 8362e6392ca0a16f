/*
 * The coarse mesh optimised at fixed n (docs/method.md section 7): a few
 * rounds of the steps of isotropic remeshing (Botsch and Kobbelt, "A
 * remeshing approach to multiresolution modeling", 2004), every collapse
 * paired with a split so that n stays:
 * - edge flips that lower the valence excess, the sum of (valence - target)^2
 *   over the edge's four vertices: the target is 6 inside and, on the
 *   boundary, one more than the vertex's angle in sixths of a turn (4 where
 *   the boundary runs straight). A flip never makes an edge that exists,
 *   never turns a triangle over and never takes a vertex below 3 edges; it
 *   keeps the smallest angle of the two triangles above 0.6 of what it was
 *   (beside the boundary, and where the two triangles are bent, it must
 *   raise it, and a bent pair must come out flatter), and makes no bad
 *   triangle (Q below 0.5); then a flat pair with a bad triangle flips where
 *   that raises its worse Q;
 * - collapses of short edges of bad triangles, each with a split of the
 *   longest edge elsewhere (pairs.c), and the flips again;
 * - tangential relaxation: each vertex moves towards the mean of its
 *   neighbours within its tangent plane (normal to its triangles' area
 *   sum), then onto the input surface: the exact closest point among the
 *   faces of its own and its neighbours' clusters, so that it cannot jump to
 *   another sheet of a thin part. A vertex of the output boundary moves
 *   towards the midpoint of its two boundary neighbours, onto its own
 *   cluster's input boundary edges. A vertex where the surface bends
 *   sharply stays (a tip, a crest, and the input's detail there); one where
 *   it bends less, and a boundary vertex, move only where that lowers
 *   neither the worst nor the mean Q of their triangles; no move makes a bad
 *   triangle. A move that would turn a triangle over is halved, twice, then
 *   dropped.
 * The mean of the neighbours gives better triangles than the area-weighted
 * centroid of the vertex's triangles (Q 0.911 against 0.900 on the bunny at
 * 2,000, 0.922 against 0.910 on igea at 5,000). The vertex count,
 * manifoldness, orientation and topology stay as they are; the faces' count
 * too, but where a pair moves a vertex onto or off the boundary.
 */
#include "coarsen/optimize.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Where the surface bends, by the cosine of the angle between a triangle's
   normal and a sum of normals: a quad whose two triangles meet at more
   than about 26 degrees flips only where that raises its smallest angle
   and flattens it; a vertex one of whose triangles is more than about 32
   degrees from their sum moves only where that lowers neither the worst
   nor the mean Q of its triangles (as a boundary vertex), and one more than
   45 degrees from it stays (a tip, a crest). */
static const double BENT_QUAD_COSINE = 0.9;
static const double GUARDED_COSINE = 0.85;
static const double STAYS_COSINE = 0.7071067811865476;

static void opt_free(mco_opt *o) {
  free(o->opp);
  free(o->free_slots.data);
  free(o->out);
  free(o->degree);
  free(o->flags);
  free(o->cluster_start);
  free(o->cluster_faces);
  free(o->cluster_reach);
  free(o->cluster_head);
  free(o->cluster_next);
  free(o->size);
  free(o->touched);
  free(o->ring);
}

/* The half-edge leaving v that starts its fan: on the boundary, the one
   with no opposite (rotating backwards from any until none). */
uint32_t mco_opt_fan_start(const mco_opt *o, uint32_t h) {
  uint32_t first = h;
  while (o->opp[h] != MCO_NONE) {
    h = mco_halfedge_next(o->opp[h]);
    if (h == first) return h; /* interior: any */
  }
  return h;
}

/* v's neighbours in counter-clockwise order into o->ring; their count. */
uint32_t mco_opt_ring(const mco_opt *o, uint32_t v) {
  uint32_t count = 0, h = o->out[v], first = h;
  do {
    o->ring[count++] = o->tri[mco_halfedge_next(h)];
    uint32_t back = o->opp[mco_halfedge_prev(h)];
    if (back == MCO_NONE) {
      o->ring[count++] = o->tri[mco_halfedge_prev(h)];
      break;
    }
    h = back;
  } while (h != first);
  return count;
}

static mco_result opt_build(mco_opt *o, mco_mesh *coarse, const mco_mesh *surface,
                            const mco_topology *surface_topology, const uint32_t *face_vertex,
                            const double *weight) {
  memset(o, 0, sizeof *o);
  o->V = coarse->vertex_count, o->T = o->capacity = coarse->face_count;
  o->coarse = coarse;
  o->tri = coarse->indices, o->pos = coarse->positions;
  o->surface = surface, o->surface_opposite = surface_topology->opposite;
  mco_topology t;
  mco_result r = mco_topology_build(coarse, &t);
  if (r != MCO_OK) return r;
  o->opp = t.opposite;
  t.opposite = NULL;
  mco_topology_free(&t);
  const uint32_t V = o->V, F = surface->face_count;
  o->out = (uint32_t *)mco_alloc_array((size_t)V + 1, sizeof(uint32_t));
  o->degree = (uint32_t *)mco_calloc_array((size_t)V + 1, sizeof(uint32_t));
  o->flags = (uint8_t *)mco_calloc_array((size_t)V + 1, 1);
  o->cluster_start = (uint32_t *)mco_calloc_array((size_t)V + 2, sizeof(uint32_t));
  o->cluster_faces = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  if (!o->out || !o->degree || !o->flags || !o->cluster_start || !o->cluster_faces)
    return MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t v = 0; v < V; ++v) o->out[v] = MCO_NONE;
  for (size_t h = 0; h < 3 * (size_t)o->T; ++h) {
    uint32_t v = o->tri[h];
    ++o->degree[v]; /* a triangle at v: one edge each, one more on the boundary */
    if (o->opp[h] == MCO_NONE) o->flags[v] |= OPT_BOUNDARY, o->out[v] = (uint32_t)h;
    if (o->out[v] == MCO_NONE) o->out[v] = (uint32_t)h;
  }
  for (uint32_t v = 0; v < V; ++v)
    if (o->flags[v] & OPT_BOUNDARY) ++o->degree[v];
  /* flips raise degrees: a vertex has V - 1 neighbours at most */
  o->ring = (uint32_t *)mco_alloc_array((size_t)V + 2, sizeof(uint32_t));
  if (!o->ring) return MCO_ERROR_OUT_OF_MEMORY;
  /* the surface's faces by output vertex */
  mco_group_items(face_vertex, F, V, o->cluster_start, o->cluster_faces);
  o->cluster_reach = (double *)mco_calloc_array((size_t)V + 1, sizeof(double));
  if (!o->cluster_reach) return MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t c = 0; c < V; ++c)
    for (uint32_t j = o->cluster_start[c]; j < o->cluster_start[c + 1]; ++j) {
      const uint32_t *corner = surface->indices + 3 * (size_t)o->cluster_faces[j];
      const double *a = surface->positions + 3 * (size_t)corner[0];
      for (int k = 1; k < 3; ++k) {
        double d = sqrt(mco_distance2(a, surface->positions + 3 * (size_t)corner[k]));
        if (d > o->cluster_reach[c]) o->cluster_reach[c] = d;
      }
    }
  o->cluster_head = (uint32_t *)mco_alloc_array((size_t)V + 1, sizeof(uint32_t));
  o->cluster_next = (uint32_t *)mco_alloc_array((size_t)V + 1, sizeof(uint32_t));
  o->size = (double *)mco_calloc_array((size_t)V + 1, sizeof(double));
  o->touched = (uint8_t *)mco_calloc_array((size_t)V + 1, 1);
  if (!o->cluster_head || !o->cluster_next || !o->size || !o->touched)
    return MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t v = 0; v < V; ++v) o->cluster_head[v] = v, o->cluster_next[v] = MCO_NONE;
  if (!mco_opt_set_sizes(o, weight)) return MCO_ERROR_OUT_OF_MEMORY;
  return MCO_OK;
}

/* ---- flips ---- */

double mco_opt_triangle_q(const double *a, const double *b, const double *c) {
  double q, angle;
  mco_triangle_shape(a, b, c, &q, &angle);
  return q;
}

/* The worse Q of the pair u v x, v u y before (q[0]) and after the flip
   to u y x, y v x (q[1]). */
static void pair_q(const double *u, const double *v, const double *x, const double *y,
                   double q[2]) {
  q[0] = fmin(mco_opt_triangle_q(u, v, x), mco_opt_triangle_q(v, u, y));
  q[1] = fmin(mco_opt_triangle_q(u, y, x), mco_opt_triangle_q(y, v, x));
}

static int has_edge(const mco_opt *o, uint32_t a, uint32_t b) {
  uint32_t count = mco_opt_ring(o, a);
  for (uint32_t i = 0; i < count; ++i)
    if (o->ring[i] == b) return 1;
  return 0;
}

/* The edges v asks for: 6 inside; on the boundary one more than its angle
   (the sum of its triangles' angles) in sixths of a turn, 2 at least. */
static int valence_target(const mco_opt *o, uint32_t v) {
  if (!(o->flags[v] & OPT_BOUNDARY)) return 6;
  double sum = 0;
  uint32_t h = o->out[v];
  for (;;) {
    sum +=
        mco_corner_angle(mco_opt_position(o, v), mco_opt_position(o, o->tri[mco_halfedge_next(h)]),
                         mco_opt_position(o, o->tri[mco_halfedge_prev(h)]));
    h = o->opp[mco_halfedge_prev(h)];
    if (h == MCO_NONE) break;
  }
  int target = (int)floor(sum / (MCO_PI / 3) + 0.5) + 1;
  return target < 2 ? 2 : target;
}

static int excess(const mco_opt *o, uint32_t v, int change) {
  int target = valence_target(o, v);
  int d = (int)o->degree[v] + change - target;
  return d * d;
}

/* Whether interior half-edge h may flip at all (two distinct apexes, both
   ends above 3 edges), its ends and apexes into four (mco_opt_quad). */
static int flippable(const mco_opt *o, uint32_t h, uint32_t four[4]) {
  if (o->opp[h] == MCO_NONE) return 0;
  mco_opt_quad(o, h, four);
  return four[2] != four[3] && o->degree[four[0]] > 3 && o->degree[four[1]] > 3;
}

static void apply_flip(mco_opt *o, uint32_t h);

/* Interior half-edge h (u -> v, apexes x and y) runs along the input's
   sharp edges: both ends on them, its midpoint within a tenth of its length
   of the sharp edges of their clusters, and no apex on them beside it (a
   sliver along a crease, whose long edge the two short ones already
   follow). Such an edge does not flip. */
int mco_opt_follows_feature(const mco_opt *o, uint32_t h) {
  const uint32_t on = OPT_SHARP | OPT_CORNER;
  if (!o->features) return 0;
  uint32_t g = o->opp[h];
  uint32_t u = o->tri[h], v = o->tri[mco_halfedge_next(h)];
  if (!(o->flags[u] & on) || !(o->flags[v] & on)) return 0;
  const double *pu = mco_opt_position(o, u), *pv = mco_opt_position(o, v);
  double mid[3], q[3], length2 = mco_distance2(pu, pv);
  for (int k = 0; k < 3; ++k) mid[k] = 0.5 * (pu[k] + pv[k]);
  double off = INFINITY;
  for (int end = 0; end < 2; ++end)
    if (mco_feature_point(o->surface, o->features, o->segments, end ? v : u, mid, q)) {
      double e2 = mco_distance2(q, mid);
      off = e2 < off ? e2 : off;
    }
  if (!(off <= 0.01 * length2)) return 0;
  uint32_t apex[2] = {o->tri[mco_halfedge_prev(h)],
                      g == MCO_NONE ? MCO_NONE : o->tri[mco_halfedge_prev(g)]};
  for (int k = 0; k < 2; ++k)
    if (apex[k] != MCO_NONE && (o->flags[apex[k]] & on) &&
        mco_segment_closest(mco_opt_position(o, apex[k]), pu, pv, q) < 0.0625 * length2)
      return 0;
  return 1;
}

/* The flip of interior half-edge h (u -> v in triangle u v x, v -> u in
   v u y) into u y x and y v x, when it lowers the valence excess and
   is legal. 1 when flipped. */
static int try_flip(mco_opt *o, uint32_t h) {
  uint32_t quad[4];
  if (!flippable(o, h, quad)) return 0;
  uint32_t u = quad[0], v = quad[1], x = quad[2], y = quad[3];
  if (mco_opt_follows_feature(o, h)) return 0;
  int before = excess(o, u, 0) + excess(o, v, 0) + excess(o, x, 0) + excess(o, y, 0);
  int after = excess(o, u, -1) + excess(o, v, -1) + excess(o, x, 1) + excess(o, y, 1);
  if (after >= before) return 0;
  const double *pu = mco_opt_position(o, u), *pv = mco_opt_position(o, v),
               *px = mco_opt_position(o, x), *py = mco_opt_position(o, y);
  double old_angle, new_angle, cosines[2]; /* of the pair's normals, before and after */
  if (!mco_flip_geometry(pu, pv, px, py, &old_angle, &new_angle, cosines)) return 0;
  if (!(cosines[0] > BENT_QUAD_COSINE) && !(new_angle > old_angle && cosines[1] >= cosines[0]))
    return 0;
  /* beside the boundary, where relaxation moves little, no smaller angle */
  int near_boundary = (o->flags[u] | o->flags[v] | o->flags[x] | o->flags[y]) & OPT_BOUNDARY;
  if (!(new_angle >= (near_boundary ? 1.0 : 0.6) * old_angle)) return 0;
  double q[2];
  pair_q(pu, pv, px, py, q);
  if (!(q[1] >= fmin(q[0], MCO_OPT_Q_FLOOR))) return 0;
  if (has_edge(o, x, y)) return 0;
  apply_flip(o, h);
  return 1;
}

/* The flip of interior half-edge h (see try_flip) where one of its
   triangles is bad and the flip raises the worse Q of the two, whatever
   it does to the valences (a bent pair must come out flatter). 1 when
   flipped. */
static int try_quality_flip(mco_opt *o, uint32_t h) {
  uint32_t quad[4];
  if (!flippable(o, h, quad)) return 0;
  uint32_t u = quad[0], v = quad[1], x = quad[2], y = quad[3];
  const double *pu = mco_opt_position(o, u), *pv = mco_opt_position(o, v),
               *px = mco_opt_position(o, x), *py = mco_opt_position(o, y);
  double old_q = fmin(mco_opt_triangle_q(pu, pv, px), mco_opt_triangle_q(pv, pu, py));
  if (!(old_q < MCO_OPT_Q_FLOOR)) return 0;
  double new_q = fmin(mco_opt_triangle_q(pu, py, px), mco_opt_triangle_q(py, pv, px));
  if (!(new_q > old_q)) return 0;
  double old_angle, new_angle, cosines[2];
  if (!mco_flip_geometry(pu, pv, px, py, &old_angle, &new_angle, cosines)) return 0;
  if (!(cosines[0] > BENT_QUAD_COSINE) || !(cosines[1] > BENT_QUAD_COSINE)) return 0;
  if (mco_opt_follows_feature(o, h) || has_edge(o, x, y)) return 0;
  apply_flip(o, h);
  return 1;
}

/* The flip of interior half-edge h (see try_flip), done. */
static void apply_flip(mco_opt *o, uint32_t h) {
  uint32_t g = o->opp[h];
  uint32_t u = o->tri[h], v = o->tri[mco_halfedge_next(h)], x = o->tri[mco_halfedge_prev(h)],
           y = o->tri[mco_halfedge_prev(g)];
  /* t = (x, u, y), s = (y, v, x): their outer half-edges keep their opposites */
  uint32_t t = h / 3, s = g / 3;
  uint32_t vx = o->opp[mco_halfedge_next(h)], xu = o->opp[mco_halfedge_prev(h)],
           uy = o->opp[mco_halfedge_next(g)], yv = o->opp[mco_halfedge_prev(g)];
  uint32_t *a = o->tri + 3 * (size_t)t, *b = o->tri + 3 * (size_t)s;
  a[0] = x, a[1] = u, a[2] = y;
  b[0] = y, b[1] = v, b[2] = x;
  uint32_t *oa = o->opp + 3 * (size_t)t, *ob = o->opp + 3 * (size_t)s;
  oa[0] = xu, oa[1] = uy, oa[2] = 3 * s + 2;
  ob[0] = yv, ob[1] = vx, ob[2] = 3 * t + 2;
  if (xu != MCO_NONE) o->opp[xu] = 3 * t;
  if (uy != MCO_NONE) o->opp[uy] = 3 * t + 1;
  if (yv != MCO_NONE) o->opp[yv] = 3 * s;
  if (vx != MCO_NONE) o->opp[vx] = 3 * s + 1;
  o->out[x] = mco_opt_fan_start(o, 3 * t);
  o->out[u] = mco_opt_fan_start(o, 3 * t + 1);
  o->out[y] = mco_opt_fan_start(o, 3 * s);
  o->out[v] = mco_opt_fan_start(o, 3 * s + 1);
  --o->degree[u], --o->degree[v], ++o->degree[x], ++o->degree[y];
}

/* The point nearest p of the surface faces of vertex c's cluster (with
   `boundary`, of their boundary edges only) into q, where nearer than
   *best (the squared distance, updated). */
static void closest_in_cluster(const mco_opt *o, uint32_t c, int boundary, const double *p,
                               double *best, double *q) {
  const mco_mesh *s = o->surface;
  /* a face whose first corner lies farther than the best distance plus the
     reach (with room for rounding) cannot be nearer: skipped, which changes
     nothing found */
  double size = fabs(p[0]) + fabs(p[1]) + fabs(p[2]);
  double reach = o->cluster_reach[c] * (1 + 1e-6) + 1e-9 * size, root = sqrt(*best);
  for (uint32_t j = o->cluster_start[c]; j < o->cluster_start[c + 1]; ++j) {
    uint32_t f = o->cluster_faces[j];
    const uint32_t *corner = s->indices + 3 * (size_t)f;
    double x[3], d;
    if (!boundary) {
      double far = root + reach, u = mco_distance2(p, s->positions + 3 * (size_t)corner[0]);
      if (u > far * far) continue;
      d = mco_triangle_closest(p, s->positions + 3 * (size_t)corner[0],
                               s->positions + 3 * (size_t)corner[1],
                               s->positions + 3 * (size_t)corner[2], x);
      if (d < *best) *best = d, root = sqrt(d), memcpy(q, x, sizeof x);
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      if (o->surface_opposite[3 * (size_t)f + (size_t)k] != MCO_NONE) continue;
      const double *e0 = s->positions + 3 * (size_t)corner[k],
                   *e1 = s->positions + 3 * (size_t)corner[(k + 1) % 3];
      /* a segment: the triangle e0 e1 e1 */
      d = mco_triangle_closest(p, e0, e1, e1, x);
      if (d < *best) *best = d, memcpy(q, x, sizeof x);
    }
  }
}

/* closest_in_cluster over the clusters output vertex v stands for. */
void mco_opt_closest_of_vertex(const mco_opt *o, uint32_t v, int boundary, const double *p,
                               double *best, double *q) {
  for (uint32_t c = o->cluster_head[v]; c != MCO_NONE; c = o->cluster_next[c])
    closest_in_cluster(o, c, boundary, p, best, q);
}

/* The squared distance from p to the surface faces of the clusters of
   vertices c[0 .. count), the nearest point into q. */
double mco_opt_closest_of_vertices(const mco_opt *o, const uint32_t *c, int count, const double *p,
                                   double *q) {
  double best = INFINITY;
  for (int i = 0; i < count; ++i) mco_opt_closest_of_vertex(o, c[i], 0, p, &best, q);
  return best;
}

/* The flip of h where its two triangles are bent and its midpoint lies
   off the input surface while the other diagonal's lies at most a quarter
   as far: an edge across a crease (or across a hollow) becomes the one along
   it. 1 when flipped. */
static int try_fitting_flip(mco_opt *o, uint32_t h) {
  uint32_t quad[4];
  if (!flippable(o, h, quad)) return 0;
  uint32_t u = quad[0], v = quad[1], x = quad[2], y = quad[3];
  if (!((o->flags[x] | o->flags[y]) & (OPT_SHARP | OPT_CORNER))) return 0;
  const double *pu = mco_opt_position(o, u), *pv = mco_opt_position(o, v),
               *px = mco_opt_position(o, x), *py = mco_opt_position(o, y);
  double old_angle, new_angle, cosines[2];
  if (!mco_flip_geometry(pu, pv, px, py, &old_angle, &new_angle, cosines)) return 0;
  if (cosines[0] > BENT_QUAD_COSINE || !(new_angle >= 0.5 * old_angle)) return 0;
  double m_old[3], m_new[3];
  for (int k = 0; k < 3; ++k) m_old[k] = 0.5 * (pu[k] + pv[k]), m_new[k] = 0.5 * (px[k] + py[k]);
  double q[3], before = mco_opt_closest_of_vertices(o, quad, 4, m_old, q);
  if (!(before > 1e-4 * mco_distance2(pu, pv))) return 0; /* on the surface already */
  if (!(mco_opt_closest_of_vertices(o, quad, 4, m_new, q) <= 0.25 * before)) return 0;
  if (has_edge(o, x, y)) return 0;
  apply_flip(o, h);
  return 1;
}

static uint32_t flip_round(mco_opt *o) {
  uint32_t flips = 0;
  for (size_t h = 0; h < 3 * (size_t)o->T; ++h) {
    uint32_t g = o->opp[h];
    if (g != MCO_NONE && g > h) flips += (uint32_t)try_fitting_flip(o, (uint32_t)h);
  }

  for (size_t h = 0; h < 3 * (size_t)o->T; ++h) {
    uint32_t g = o->opp[h];
    if (g != MCO_NONE && g > h) flips += (uint32_t)try_flip(o, (uint32_t)h);
  }
  /* the bad triangles' sides */
  for (size_t t = 0; t < o->T; ++t) {
    const uint32_t *c = o->tri + 3 * t;
    if (c[0] == MCO_NONE ||
        !(mco_opt_triangle_q(mco_opt_position(o, c[0]), mco_opt_position(o, c[1]),
                             mco_opt_position(o, c[2])) < MCO_OPT_Q_FLOOR))
      continue;
    for (size_t k = 0; k < 3; ++k)
      if (o->opp[3 * t + k] != MCO_NONE && try_quality_flip(o, (uint32_t)(3 * t + k))) {
        ++flips;
        break;
      }
  }
  return flips;
}

/* ---- relaxation and projection ---- */

/* The closest point to p on the surface faces of the clusters of v and of
   its `count` neighbours in o->ring; with `boundary`, on the boundary edges
   of v's own cluster only (so that it stays on its own loop). 0 when there
   is none. */
static int project(const mco_opt *o, uint32_t v, uint32_t count, int boundary, const double *p,
                   double *q) {
  double best = INFINITY;
  for (uint32_t i = boundary ? count : 0; i <= count; ++i)
    mco_opt_closest_of_vertex(o, i < count ? o->ring[i] : v, boundary, p, &best, q);
  return best < INFINITY;
}

/* How a move of a vertex is judged: it turns none of its triangles over
   (nor flattens one to a tenth of its area); with FAN_FLOOR it also makes
   no triangle bad (nor a bad one worse); with FAN_GUARDED it lowers
   neither the worst nor the sum of their Q. */
enum { FAN_ORIENTED = 0, FAN_FLOOR = 1, FAN_GUARDED = 2 };

/* Whether moving v to p passes the test `mode` (above). */
static int keeps_fan(const mco_opt *o, uint32_t v, const double *p, int mode) {
  uint32_t h = o->out[v], first = h;
  double worst_before = 1, worst_after = 1, sum_before = 0, sum_after = 0;
  do {
    const double *a = mco_opt_position(o, o->tri[mco_halfedge_next(h)]),
                 *b = mco_opt_position(o, o->tri[mco_halfedge_prev(h)]);
    double before[3], after[3];
    mco_triangle_normal(mco_opt_position(o, v), a, b, before);
    mco_triangle_normal(p, a, b, after);
    if (!(mco_dot3(before, after) > 0.1 * mco_dot3(before, before))) return 0;
    if (mode != FAN_ORIENTED) {
      double qb = mco_opt_triangle_q(mco_opt_position(o, v), a, b),
             qa = mco_opt_triangle_q(p, a, b);
      worst_before = fmin(worst_before, qb);
      worst_after = fmin(worst_after, qa);
      sum_before += qb, sum_after += qa;
    }
    uint32_t back = o->opp[mco_halfedge_prev(h)];
    if (back == MCO_NONE) break;
    h = back;
  } while (h != first);
  if (mode == FAN_ORIENTED) return 1;
  if (!(worst_after >= fmin(worst_before, MCO_OPT_Q_FLOOR))) return 0;
  return mode != FAN_GUARDED || (worst_after >= worst_before && sum_after >= sum_before);
}

/* Where v's relaxation aims: inside, the mean of its neighbours in the
   plane through v normal to its triangles' area sum; on the boundary, the
   midpoint of its two boundary neighbours. 0 where v stays. */
static int relaxation_target(const mco_opt *o, uint32_t v, uint32_t count, double *target) {
  const double *p = mco_opt_position(o, v);
  if (o->flags[v] & OPT_BOUNDARY) {
    /* the fan runs from one boundary neighbour to the other */
    const double *a = mco_opt_position(o, o->ring[0]), *b = mco_opt_position(o, o->ring[count - 1]);
    for (int k = 0; k < 3; ++k) target[k] = 0.5 * (a[k] + b[k]);
    return 2;
  }
  double mean[3] = {0, 0, 0}, n[3] = {0, 0, 0};
  for (uint32_t i = 0; i < count; ++i) {
    const double *a = mco_opt_position(o, o->ring[i]),
                 *b = mco_opt_position(o, o->ring[(i + 1) % count]);
    double m[3];
    mco_triangle_normal(p, a, b, m);
    for (int k = 0; k < 3; ++k) mean[k] += a[k], n[k] += m[k];
  }
  double nn = mco_dot3(n, n);
  if (!(nn > 0)) return 0;
  int guarded = 0;
  for (uint32_t i = 0; i < count; ++i) {
    double m[3];
    mco_triangle_normal(p, mco_opt_position(o, o->ring[i]),
                        mco_opt_position(o, o->ring[(i + 1) % count]), m);
    double mm = mco_dot3(m, m);
    if (mm > 0 && mco_dot3(m, n) < STAYS_COSINE * sqrt(mm * nn)) return 0;
    if (mm > 0 && mco_dot3(m, n) < GUARDED_COSINE * sqrt(mm * nn)) guarded = 1;
  }
  double d[3];
  for (int k = 0; k < 3; ++k) d[k] = mean[k] / count - p[k];
  double along = mco_dot3(d, n) / nn;
  for (int k = 0; k < 3; ++k) target[k] = p[k] + d[k] - along * n[k];
  return guarded ? 2 : 1;
}

static int same_point(const double *a, const double *b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

/* A vertex on sharp edges moves towards the mean of its neighbours on sharp
   edges, then onto its own cluster's sharp edges, where that lowers neither
   the worst nor the mean Q of its triangles. */
static void relax_on_sharp_edges(mco_opt *o, uint32_t v, uint32_t count) {
  double mean[3] = {0, 0, 0};
  uint32_t on = 0;
  for (uint32_t i = 0; i < count; ++i) {
    uint32_t u = o->ring[i];
    if (!(o->flags[u] & (OPT_SHARP | OPT_CORNER))) continue;
    const double *a = mco_opt_position(o, u);
    for (int k = 0; k < 3; ++k) mean[k] += a[k];
    ++on;
  }
  const double *p = mco_opt_position(o, v);
  double target[3], q[3];
  /* not on its sharp edges yet (that would have turned a triangle over):
     onto them where that turns none over now */
  if (mco_feature_point(o->surface, o->features, o->segments, v, p, q) != 1) return;
  if (!same_point(p, q)) {
    if (keeps_fan(o, v, q, FAN_ORIENTED)) memcpy(o->pos + 3 * (size_t)v, q, sizeof q);
    return;
  }
  if (on < 2) return;
  for (int k = 0; k < 3; ++k) target[k] = mean[k] / on;
  for (int halving = 0; halving < 3; ++halving) {
    if (mco_feature_point(o->surface, o->features, o->segments, v, target, q) != 1) return;
    if (keeps_fan(o, v, q, FAN_GUARDED)) {
      memcpy(o->pos + 3 * (size_t)v, q, sizeof q);
      return;
    }
    for (int k = 0; k < 3; ++k) target[k] = 0.5 * (target[k] + p[k]);
  }
}

/* v relaxed and projected, where that turns none of its triangles over
   (the step halved twice before it gives up). */
static void relax_vertex(mco_opt *o, uint32_t v) {
  if (o->out[v] == MCO_NONE) return;
  if (o->flags[v] & OPT_CORNER) {
    /* onto its corner, if it could not go there before */
    double q[3];
    const double *p = mco_opt_position(o, v);
    if (mco_feature_point(o->surface, o->features, o->segments, v, p, q) == 2 &&
        !same_point(p, q) && keeps_fan(o, v, q, FAN_ORIENTED))
      memcpy(o->pos + 3 * (size_t)v, q, sizeof q);
    return;
  }
  uint32_t count = mco_opt_ring(o, v);
  if (o->flags[v] & OPT_SHARP) {
    relax_on_sharp_edges(o, v, count);
    return;
  }
  int boundary = o->flags[v] & OPT_BOUNDARY;
  double target[3], q[3];
  int kind = relaxation_target(o, v, count, target);
  if (!kind) return;
  const double *p = mco_opt_position(o, v);
  for (int halving = 0; halving < 3; ++halving) {
    if (!project(o, v, count, boundary, target, q)) return;
    if (keeps_fan(o, v, q, kind == 2 ? FAN_GUARDED : FAN_FLOOR)) {
      memcpy(o->pos + 3 * (size_t)v, q, sizeof q);
      return;
    }
    for (int k = 0; k < 3; ++k) target[k] = 0.5 * (target[k] + p[k]);
  }
}

/* Passes of collapses with splits in a round, until none: at most. */
enum { PAIR_PASSES = 8 };

/* Rounds of flips until none, FLIP_PASSES at most; the flips made. */
enum { FLIP_PASSES = 4 };
static uint32_t flip_rounds(mco_opt *o) {
  uint32_t total = 0;
  for (int pass = 0; pass < FLIP_PASSES; ++pass) {
    uint32_t flipped = flip_round(o);
    total += flipped;
    if (!flipped) break;
  }
  return total;
}

mco_result mco_optimize(mco_mesh *coarse, const mco_mesh *surface,
                        const mco_topology *surface_topology, const uint32_t *face_vertex,
                        const double *weight, const mco_features *features,
                        const mco_feature_segments_of *segments, uint32_t rounds,
                        int (*cancel)(void *user, double done), void *cancel_user, uint32_t *flips,
                        uint32_t *moves, uint32_t on_features[2], uint32_t *cluster_vertex) {
  *flips = *moves = 0;
  on_features[0] = on_features[1] = 0;
  if (!rounds || !coarse->face_count) return MCO_OK;
  mco_opt o;
  mco_result r = opt_build(&o, coarse, surface, surface_topology, face_vertex, weight);
  if (r == MCO_OK && features && segments) {
    o.features = features, o.segments = segments;
    /* the vertices of clusters that hold sharp edges onto them, where that
       turns none of their triangles over (the others on later rounds) */
    for (uint32_t v = 0; v < o.V; ++v) {
      double q[3];
      int kind = mco_feature_point(surface, features, segments, v, mco_opt_position(&o, v), q);
      if (!kind || o.out[v] == MCO_NONE) continue;
      o.flags[v] |= kind == 2 ? OPT_CORNER : OPT_SHARP;
      if (keeps_fan(&o, v, q, FAN_ORIENTED)) {
        memcpy(o.pos + 3 * (size_t)v, q, sizeof q);
        on_features[kind - 1]++;
      }
    }
  }
  for (uint32_t round = 0; r == MCO_OK && round < rounds; ++round) {
    if (cancel && cancel(cancel_user, (double)round / rounds)) {
      r = MCO_ERROR_CANCELLED;
      break;
    }
    /* flips, then collapses with splits where short edges are left, then
       flips again around them */
    uint32_t made = 0;
    *flips += flip_rounds(&o);
    for (int pass = 0; pass < PAIR_PASSES; ++pass) {
      uint32_t pairs = 0;
      if (!mco_opt_pairs_pass(&o, &pairs)) {
        r = MCO_ERROR_OUT_OF_MEMORY;
        break;
      }
      made += pairs;
      if (!pairs) break;
    }
    *moves += made;
    if (made) *flips += flip_rounds(&o);
    for (uint32_t v = 0; v < o.V; ++v) relax_vertex(&o, v);
  }
  if (o.free_slots.size || o.T != coarse->face_count) {
    /* the triangles in the slots used, in order */
    uint32_t faces = 0;
    for (uint32_t t = 0; t < o.T; ++t)
      if (o.tri[3 * (size_t)t] != MCO_NONE) {
        memmove(o.tri + 3 * (size_t)faces, o.tri + 3 * (size_t)t, 3 * sizeof(uint32_t));
        ++faces;
      }
    coarse->face_count = faces;
  }
  if (r == MCO_OK && cluster_vertex) {
    /* each cluster to the vertex that now stands for it */
    for (uint32_t v = 0; v < o.V; ++v)
      for (uint32_t c = o.cluster_head[v]; c != MCO_NONE; c = o.cluster_next[c])
        cluster_vertex[c] = v;
  }
  opt_free(&o);
  return r;
}
