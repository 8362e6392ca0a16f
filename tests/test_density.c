/*
 * Tests of mco_adapt_weights (coarsen/density.c), the face weights of the
 * adaptive density, on a mesh of three components: a strip flat for 3 units
 * then bent into a half-cylinder of radius 1, a flat plate, an icosphere,
 * clustered uniformly by the library (40, 6 and 10 clusters). Each
 * component's weights keep their sum; all are positive and finite; the
 * strip's curved part gets a higher density than its flat part; the flat
 * plate stays uniform (its weights unchanged) and the sphere nearly so; the
 * sizes the weights imply (h ~ density^(-1/4), scaled so that the strip's
 * clusters add up to its budget) grow by at most (G - 1) times the distance
 * between neighbouring clusters' centroids (with 15% of room for the
 * smoothing and the scale's estimate); the same call twice gives the same
 * weights.
 */
#include "check.h"
#include "fixtures.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { NX = 40, NY = 12 };
static const double FLAT = 3, RADIUS = 1;

typedef struct adapt_case {
  mco_mesh m;
  mco_topology t;
  mco_cluster_input in;
  uint32_t *cluster, count, strip_faces, plate_faces;
  uint32_t budget[3];
} adapt_case;

/* The strip over [0, FLAT + pi RADIUS] x [0, 2] (its curved part rises
   into z > 0), the plate 20 away, the sphere 10 away on the other side. */
static void make_case(adapt_case *a) {
  memset(a, 0, sizeof *a);
  a->m = make_grid(NX, NY, FLAT + MCO_PI * RADIUS, 2);
  for (uint32_t v = 0; v < a->m.vertex_count; ++v) {
    double *p = a->m.positions + 3 * v, s = p[0];
    if (s <= FLAT) continue;
    double angle = (s - FLAT) / RADIUS;
    p[0] = FLAT + RADIUS * sin(angle), p[2] = RADIUS * (1 - cos(angle));
  }
  a->strip_faces = a->m.face_count;
  mco_mesh plate = make_grid(8, 8, 2, 2), ball = make_icosphere(2, 1);
  const double to_plate[3] = {20, 0, 0}, to_ball[3] = {-10, 0, 0};
  a->plate_faces = plate.face_count;
  append_mesh(&a->m, &plate, to_plate);
  append_mesh(&a->m, &ball, to_ball);
  mco_mesh_free(&plate);
  mco_mesh_free(&ball);
  a->t = make_topology(&a->m);
  a->in = make_cluster_input(&a->m, &a->t);
  a->budget[0] = 40, a->budget[1] = 6, a->budget[2] = 10;
  a->cluster = cluster_hierarchically(&a->in, a->budget, &a->count);
}

static void free_case(adapt_case *a) {
  free(a->cluster);
  free_cluster_input(&a->in);
  mco_topology_free(&a->t);
  mco_mesh_free(&a->m);
}

/* The weights after mco_adapt_weights with gradation G (from the areas). */
static double *adapted(const adapt_case *a, double G) {
  double *w = (double *)checked_calloc(a->m.face_count, sizeof(double));
  memcpy(w, a->in.weight, sizeof(double) * a->m.face_count);
  CHECK(mco_adapt_weights(&a->m, &a->t, a->cluster, a->count, a->budget, G, w) == MCO_OK);
  return w;
}

/* Each component's sum kept (to rounding), every weight positive and
   finite, for a few gradations; the same twice. */
static void test_adapt_keeps_sums(void) {
  adapt_case a;
  make_case(&a);
  CHECK_EQ_U(a.t.component_count, 3);
  CHECK_EQ_U(a.count, 56);
  const double gradations[3] = {1.2, 2, 10};
  for (int i = 0; i < 3; ++i) {
    double *w = adapted(&a, gradations[i]);
    double before[3] = {0, 0, 0}, after[3] = {0, 0, 0};
    for (uint32_t f = 0; f < a.m.face_count; ++f) {
      uint32_t k = a.t.face_component[f];
      before[k] += a.in.weight[f], after[k] += w[f];
      CHECK(isfinite(w[f]) && w[f] > 0);
    }
    for (int k = 0; k < 3; ++k) CHECK(fabs(after[k] - before[k]) <= 1e-12 * before[k]);
    double *again = adapted(&a, gradations[i]);
    CHECK(!memcmp(w, again, sizeof(double) * a.m.face_count));
    free(again);
    free(w);
  }
  free_case(&a);
}

/* At G = 2: the strip's curved faces (z > 0.5) weigh more per area than its
   flat ones (away from the bend) by a factor above 4; the plate's density
   is uniform (weights as they were, to rounding); the sphere's within a
   factor 2. */
static void test_adapt_follows_curvature(void) {
  adapt_case a;
  make_case(&a);
  double *w = adapted(&a, 2);
  double flat = 0, curved = 0;
  uint32_t flat_count = 0, curved_count = 0;
  for (uint32_t f = 0; f < a.strip_faces; ++f) {
    double x[3];
    mco_face_centroid(&a.m, f, x);
    double density = w[f] / a.in.weight[f];
    if (x[2] == 0 && x[0] < FLAT - 0.5) flat += density, ++flat_count;
    if (x[2] > 0.5) curved += density, ++curved_count;
  }
  CHECK(flat_count > 0 && curved_count > 0);
  CHECK(curved / curved_count > 4 * (flat / flat_count));
  for (uint32_t f = a.strip_faces; f < a.strip_faces + a.plate_faces; ++f)
    CHECK(fabs(w[f] - a.in.weight[f]) <= 1e-12 * a.in.weight[f]);
  double low = INFINITY, high = 0;
  for (uint32_t f = a.strip_faces + a.plate_faces; f < a.m.face_count; ++f) {
    double density = w[f] / a.in.weight[f];
    low = density < low ? density : low, high = density > high ? density : high;
  }
  CHECK(high < 2 * low);
  free(w);
  free_case(&a);
}

/* The strip's cluster sizes the weights imply: per cluster the
   area-weighted geometric mean of density^(-1/4) over its faces, scaled so
   that the sum of A_i / h_i^2 is the strip's budget (the count the sizes
   were scaled to). Returns the largest (h_i - h_j) / ((G - 1) |z_i - z_j|)
   over neighbouring clusters i, j, and the largest h_i / h_j. */
static double worst_grading(const adapt_case *a, const double *w, double G, double *ratio) {
  const uint32_t n = a->count;
  double *h = (double *)checked_calloc(n, sizeof(double)),
         *area = (double *)checked_calloc(n, sizeof(double));
  for (uint32_t f = 0; f < a->strip_faces; ++f) {
    uint32_t c = a->cluster[f];
    h[c] += -0.25 * log(w[f] / a->in.weight[f]) * a->in.weight[f];
    area[c] += a->in.weight[f];
  }
  double sum = 0;
  for (uint32_t c = 0; c < n; ++c)
    if (area[c] > 0) h[c] = exp(h[c] / area[c]), sum += area[c] / (h[c] * h[c]);
  double scale = sqrt(sum / a->budget[0]), worst = -INFINITY;
  *ratio = 0;
  for (uint32_t e = 0; e < 3 * a->strip_faces; ++e) {
    uint32_t o = a->t.opposite[e];
    if (o == MCO_NONE) continue;
    uint32_t i = a->cluster[e / 3], j = a->cluster[o / 3];
    if (i == j) continue;
    double zi[3], zj[3];
    cluster_centroid(&a->m, a->cluster, a->in.weight, i, zi);
    cluster_centroid(&a->m, a->cluster, a->in.weight, j, zj);
    double slack = scale * (h[i] - h[j]) / ((G - 1) * sqrt(mco_distance2(zi, zj)));
    worst = slack > worst ? slack : worst;
    *ratio = h[i] / h[j] > *ratio ? h[i] / h[j] : *ratio;
  }
  free(h);
  free(area);
  return worst;
}

/* G = 1.2 and 1.5: the sizes graded (slack at most 1.15), neighbours
   within about G of each other; G = 10, where grading hardly binds: sizes
   jump by more than 3 between neighbours (so the grading is what held
   them). */
static void test_adapt_graded(void) {
  adapt_case a;
  make_case(&a);
  const double gradations[2] = {1.2, 1.5};
  for (int i = 0; i < 2; ++i) {
    double *w = adapted(&a, gradations[i]), ratio = 0;
    CHECK(worst_grading(&a, w, gradations[i], &ratio) <= 1.15);
    CHECK(ratio <= 1.15 * gradations[i]);
    free(w);
  }
  double *w = adapted(&a, 10), ratio = 0;
  worst_grading(&a, w, 10, &ratio);
  CHECK(ratio > 3);
  free(w);
  free_case(&a);
}

int main(void) {
  RUN(test_adapt_keeps_sums);
  RUN(test_adapt_follows_curvature);
  RUN(test_adapt_graded);
  FINISH();
}
