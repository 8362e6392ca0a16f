/*
 * The measures of docs/method.md section 9: triangle quality
 * Q = 6 / sqrt(3) * A / (p h) (p the half-perimeter, h the longest edge),
 * smallest angles, valence of interior vertices, two-sided Hausdorff and RMS
 * distance (each side sampled uniformly by area with a fixed seed, plus all
 * its vertices, each sample's exact closest point on the other surface
 * found through a bounding-volume hierarchy), in % of the reference's
 * bounding-box diagonal (the convention of the Metro tool), and
 * self-intersections (pairs of triangles without a shared vertex that
 * intersect, found through the same hierarchy). Also each triangle's Q and
 * smallest angle and each interior vertex's valence (mco_mesh_quality), and
 * the exact distance from any points to a surface (mco_point_distances).
 */
#include "mesh/mesh.h"

#include <stdlib.h>
#include <string.h>

static double uniform01(uint64_t *state) {
  return (double)(mco_splitmix_next(state) >> 11) * 0x1p-53;
}

/* The largest and the sum of squared distances from samples of `from`
   (`samples` spread uniformly by area, then all its vertices) to `to`. */
static mco_result one_side(const mco_mesh *from, const mco_bvh *to, uint32_t samples, uint64_t seed,
                           double *max_d, double *sum2, uint64_t *count) {
  uint32_t F = from->face_count;
  double *cumulative = (double *)mco_alloc_array((size_t)F + 1, sizeof(double));
  uint32_t *stack = (uint32_t *)mco_alloc_array(2 * (size_t)to->node_count + 64, sizeof(uint32_t));
  if (!cumulative || !stack) {
    free(cumulative);
    free(stack);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  double total = 0;
  for (uint32_t f = 0; f < F; ++f) {
    total += mco_triangle_area(mco_face_vertex(from, f, 0), mco_face_vertex(from, f, 1),
                               mco_face_vertex(from, f, 2));
    cumulative[f] = total;
  }
  double worst = 0, acc = 0;
  uint64_t n = 0;
  uint64_t state = seed;
  for (uint32_t i = 0; F && total > 0 && i < samples; ++i) {
    double t = uniform01(&state) * total;
    uint32_t lo = 0, hi = F - 1;
    while (lo < hi) {
      uint32_t mid = (lo + hi) / 2;
      if (cumulative[mid] < t)
        lo = mid + 1;
      else
        hi = mid;
    }
    double u = uniform01(&state), v = uniform01(&state);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const double *a = mco_face_vertex(from, lo, 0), *b = mco_face_vertex(from, lo, 1),
                 *c = mco_face_vertex(from, lo, 2);
    double p[3];
    for (int k = 0; k < 3; ++k) p[k] = a[k] + u * (b[k] - a[k]) + v * (c[k] - a[k]);
    double d = mco_bvh_distance2(to, p, stack);
    acc += d;
    if (d > worst) worst = d;
    ++n;
  }
  /* and every vertex used by a face */
  uint8_t *used = (uint8_t *)mco_calloc_array((size_t)from->vertex_count + 1, 1);
  if (!used) {
    free(cumulative);
    free(stack);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (size_t i = 0; i < 3 * (size_t)F; ++i) used[from->indices[i]] = 1;
  for (uint32_t v = 0; v < from->vertex_count; ++v) {
    if (!used[v]) continue;
    double d = mco_bvh_distance2(to, from->positions + 3 * (size_t)v, stack);
    acc += d;
    if (d > worst) worst = d;
    ++n;
  }
  free(used);
  free(cumulative);
  free(stack);
  *max_d = sqrt(worst);
  *sum2 = acc;
  *count = n;
  return MCO_OK;
}

/* ---- self-intersections ---- */

/* 1 when segment pq crosses triangle abc (Moller-Trumbore, strictly inside
   the segment). */
static int segment_crosses(const double *p, const double *q, const double *a, const double *b,
                           const double *c) {
  double dir[3], e1[3], e2[3], s[3], h[3], r[3];
  for (int k = 0; k < 3; ++k) dir[k] = q[k] - p[k], e1[k] = b[k] - a[k], e2[k] = c[k] - a[k];
  h[0] = dir[1] * e2[2] - dir[2] * e2[1];
  h[1] = dir[2] * e2[0] - dir[0] * e2[2];
  h[2] = dir[0] * e2[1] - dir[1] * e2[0];
  double det = mco_dot3(e1, h);
  double scale = sqrt(mco_dot3(e1, e1) * mco_dot3(e2, e2) * mco_dot3(dir, dir));
  if (!(fabs(det) > 1e-12 * scale)) return 0; /* parallel or degenerate */
  double inv = 1 / det;
  for (int k = 0; k < 3; ++k) s[k] = p[k] - a[k];
  double u = inv * mco_dot3(s, h);
  if (u < 0 || u > 1) return 0;
  r[0] = s[1] * e1[2] - s[2] * e1[1];
  r[1] = s[2] * e1[0] - s[0] * e1[2];
  r[2] = s[0] * e1[1] - s[1] * e1[0];
  double v = inv * mco_dot3(dir, r);
  if (v < 0 || u + v > 1) return 0;
  double t = inv * mco_dot3(e2, r);
  return t > 0 && t < 1;
}

static int triangles_cross(const mco_mesh *m, uint32_t f, uint32_t g) {
  for (int pass = 0; pass < 2; ++pass) {
    uint32_t x = pass ? g : f, y = pass ? f : g;
    for (int k = 0; k < 3; ++k)
      if (segment_crosses(mco_face_vertex(m, x, k), mco_face_vertex(m, x, (k + 1) % 3),
                          mco_face_vertex(m, y, 0), mco_face_vertex(m, y, 1),
                          mco_face_vertex(m, y, 2)))
        return 1;
  }
  return 0;
}

static mco_result count_self_intersections(const mco_mesh *m, const mco_bvh *b, uint64_t *count) {
  uint32_t *stack = (uint32_t *)mco_alloc_array(2 * (size_t)b->node_count + 64, sizeof(uint32_t));
  if (!stack) return MCO_ERROR_OUT_OF_MEMORY;
  uint64_t found = 0;
  for (uint32_t f = 0; f < m->face_count; ++f) {
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = hi[k] = mco_face_vertex(m, f, 0)[k];
      for (int c = 1; c < 3; ++c) {
        double x = mco_face_vertex(m, f, c)[k];
        lo[k] = x < lo[k] ? x : lo[k];
        hi[k] = x > hi[k] ? x : hi[k];
      }
    }
    const uint32_t *tf = m->indices + 3 * (size_t)f;
    uint32_t top = 0;
    stack[top++] = 0;
    while (top) {
      const mco_bvh_node *n = &b->nodes[stack[--top]];
      int apart = 0;
      for (int k = 0; k < 3; ++k) apart |= n->lo[k] > hi[k] || n->hi[k] < lo[k];
      if (apart) continue;
      if (!n->count) {
        stack[top++] = n->left;
        stack[top++] = n->right;
        continue;
      }
      for (uint32_t i = n->first; i < n->first + n->count; ++i) {
        uint32_t g = b->order[i];
        if (g <= f) continue;
        const uint32_t *tg = m->indices + 3 * (size_t)g;
        int shared = 0;
        for (int a = 0; a < 3; ++a)
          for (int c = 0; c < 3; ++c) shared |= tf[a] == tg[c];
        if (!shared && triangles_cross(m, f, g)) ++found;
      }
    }
  }
  free(stack);
  *count = found;
  return MCO_OK;
}

/* ---- quality ---- */

/* The valence of vertex v when it is interior (used, one closed fan, off
   any boundary), else 0. */
static uint32_t interior_valence(const mco_topology *t, uint32_t v) {
  uint32_t valence = t->fan_offsets[v + 1] - t->fan_offsets[v];
  if (!valence || (t->vertex_flags[v] & (MCO_VERTEX_BOUNDARY | MCO_VERTEX_MULTI_FAN))) return 0;
  return valence;
}

static void quality(const mco_mesh *m, const mco_topology *t, mco_compare_result *r) {
  double q_sum = 0, angle_sum = 0;
  uint64_t below = 0, counted = 0;
  r->q_min = r->min_angle_min = INFINITY;
  for (uint32_t f = 0; f < m->face_count; ++f) {
    double q, smallest;
    mco_triangle_shape(mco_face_vertex(m, f, 0), mco_face_vertex(m, f, 1), mco_face_vertex(m, f, 2),
                       &q, &smallest);
    q_sum += q;
    angle_sum += smallest;
    below += smallest < 30;
    int bin = (int)(smallest / 10);
    r->angle_histogram[bin < 0 ? 0 : bin >= MCO_ANGLE_BINS ? MCO_ANGLE_BINS - 1 : bin]++;
    ++counted;
    if (q < r->q_min) r->q_min = q;
    if (smallest < r->min_angle_min) r->min_angle_min = smallest;
  }
  r->q_mean = counted ? q_sum / counted : 0;
  r->min_angle_mean = counted ? angle_sum / counted : 0;
  r->pct_angle_below_30 = counted ? 100.0 * below / counted : 0;
  if (!counted) r->q_min = r->min_angle_min = 0;
  uint64_t interior = 0, six = 0, five_to_seven = 0;
  for (uint32_t v = 0; v < m->vertex_count; ++v) {
    uint32_t valence = interior_valence(t, v);
    if (!valence) continue;
    ++interior;
    six += valence == 6;
    five_to_seven += valence >= 5 && valence <= 7;
    r->valence_histogram[valence <= 3                          ? 0
                         : valence >= 3 + MCO_VALENCE_BINS - 1 ? MCO_VALENCE_BINS - 1
                                                               : valence - 3]++;
  }
  r->interior_vertices = interior;
  r->pct_valence6_interior = interior ? 100.0 * six / interior : 0;
  r->pct_valence5to7_interior = interior ? 100.0 * five_to_seven / interior : 0;
}

static int indices_valid(const mco_mesh *m) {
  if (m->face_count && (!m->indices || !m->positions)) return 0;
  for (size_t i = 0; i < 3 * (size_t)m->face_count; ++i)
    if (m->indices[i] >= m->vertex_count) return 0;
  return 1;
}

mco_result mco_mesh_quality(const mco_mesh *mesh, double *q, double *min_angle, uint32_t *valence) {
  if (!mesh || !indices_valid(mesh)) return MCO_ERROR_INVALID_ARGUMENT;
  for (uint32_t f = 0; (q || min_angle) && f < mesh->face_count; ++f) {
    double qf, angle;
    mco_triangle_shape(mco_face_vertex(mesh, f, 0), mco_face_vertex(mesh, f, 1),
                       mco_face_vertex(mesh, f, 2), &qf, &angle);
    if (q) q[f] = qf;
    if (min_angle) min_angle[f] = angle;
  }
  if (!valence) return MCO_OK;
  mco_topology t;
  mco_result r = mco_topology_build(mesh, &t);
  if (r != MCO_OK) return r;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) valence[v] = interior_valence(&t, v);
  mco_topology_free(&t);
  return MCO_OK;
}

mco_result mco_point_distances(const mco_mesh *surface, const double *points, size_t count,
                               double *distances) {
  if (!surface || (count && (!points || !distances)) || !indices_valid(surface))
    return MCO_ERROR_INVALID_ARGUMENT;
  if (!surface->face_count) return MCO_ERROR_EMPTY;
  for (size_t i = 0; i < 3 * count; ++i)
    if (!isfinite(points[i])) return MCO_ERROR_INVALID_ARGUMENT;
  mco_bvh b;
  mco_result r = mco_bvh_build(surface, &b);
  if (r != MCO_OK) return r;
  uint32_t *stack = (uint32_t *)mco_alloc_array(2 * (size_t)b.node_count + 64, sizeof(uint32_t));
  if (!stack) {
    mco_bvh_free(&b);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (size_t i = 0; i < count; ++i)
    distances[i] = sqrt(mco_bvh_distance2(&b, points + 3 * i, stack));
  free(stack);
  mco_bvh_free(&b);
  return MCO_OK;
}

static mco_result compare(const mco_mesh *reference, const mco_mesh *mesh, uint32_t samples,
                          uint64_t seed, mco_compare_result *result);

mco_result mco_compare(const mco_mesh *reference, const mco_mesh *mesh, uint32_t samples,
                       uint64_t seed, mco_compare_result *result) {
  if (!reference || !mesh || !result) return MCO_ERROR_INVALID_ARGUMENT;
  memset(result, 0, sizeof *result);
  for (int pass = 0; pass < 2; ++pass) {
    const mco_mesh *m = pass ? mesh : reference;
    if (!m->face_count) return MCO_ERROR_EMPTY;
    for (size_t i = 0; i < 3 * (size_t)m->face_count; ++i)
      if (m->indices[i] >= m->vertex_count) return MCO_ERROR_INVALID_ARGUMENT;
  }
  /* far from unit size: both measured scaled by one power of two (every
     measure but the diagonal is relative) */
  int scale = mco_working_scale(reference);
  if (!scale) return compare(reference, mesh, samples, seed, result);
  mco_mesh copies[2] = {*reference, *mesh};
  mco_result r = MCO_OK;
  for (int k = 0; k < 2; ++k) {
    size_t values = 3 * (size_t)copies[k].vertex_count;
    double *x = (double *)mco_alloc_array(values + 1, sizeof(double));
    if (x)
      memcpy(x, copies[k].positions, values * sizeof(double)),
          mco_scale_positions(x, values, scale);
    if (!x) r = MCO_ERROR_OUT_OF_MEMORY;
    copies[k].positions = x;
  }
  if (r == MCO_OK) r = compare(&copies[0], &copies[1], samples, seed, result);
  result->diagonal = ldexp(result->diagonal, -scale);
  free(copies[0].positions);
  free(copies[1].positions);
  return r;
}

static mco_result compare(const mco_mesh *reference, const mco_mesh *mesh, uint32_t samples,
                          uint64_t seed, mco_compare_result *result) {
  mco_topology t;
  mco_result r = mco_topology_build(mesh, &t);
  if (r != MCO_OK) return r;
  quality(mesh, &t, result);
  mco_topology_free(&t);
  mco_mesh_stats s;
  if ((r = mco_mesh_stats_compute(reference, &s)) != MCO_OK) return r;
  double diagonal = 0;
  for (int k = 0; k < 3; ++k)
    diagonal += (s.bbox_max[k] - s.bbox_min[k]) * (s.bbox_max[k] - s.bbox_min[k]);
  diagonal = sqrt(diagonal);
  result->diagonal = diagonal;
  mco_bvh to_reference, to_mesh;
  if ((r = mco_bvh_build(reference, &to_reference)) != MCO_OK) return r;
  if ((r = mco_bvh_build(mesh, &to_mesh)) != MCO_OK) {
    mco_bvh_free(&to_reference);
    return r;
  }
  double max_ab = 0, max_ba = 0, sum_ab = 0, sum_ba = 0;
  uint64_t n_ab = 0, n_ba = 0;
  r = one_side(mesh, &to_reference, samples, seed, &max_ab, &sum_ab, &n_ab);
  if (r == MCO_OK)
    r = one_side(reference, &to_mesh, samples, seed ^ 0x5bd1e995u, &max_ba, &sum_ba, &n_ba);
  if (r == MCO_OK) r = count_self_intersections(mesh, &to_mesh, &result->self_intersections);
  mco_bvh_free(&to_reference);
  mco_bvh_free(&to_mesh);
  if (r != MCO_OK) return r;
  double scale = diagonal > 0 ? 100 / diagonal : 0;
  result->hausdorff_mesh_to_reference_pct = max_ab * scale;
  result->hausdorff_reference_to_mesh_pct = max_ba * scale;
  result->hausdorff_pct = (max_ab > max_ba ? max_ab : max_ba) * scale;
  result->rms_pct = n_ab + n_ba ? sqrt((sum_ab + sum_ba) / (double)(n_ab + n_ba)) * scale : 0;
  result->samples_per_side = samples;
  return MCO_OK;
}
