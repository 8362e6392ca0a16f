/*
 * Tests of the budget per component (coarsen/budget.c). By area: budgets
 * that sum to n with every kept component at its minimum, larger
 * components getting more, the smallest dropped first below the sum of the
 * minima, and a refusal where not even the largest component's minimum
 * fits. By shape: the parts' distances to the larger ones (a far part far,
 * a part lying on a larger one near; the same up to a cap when only the
 * faces near the small parts are searched); budgets that sum to n at every n, a
 * part at no distance never kept, a far one kept once its minimum fits, the
 * largest alone at its minimum; and the whole coarsening on three spheres,
 * the one on the big sphere dropped by shape, kept by area.
 */
#include "check.h"
#include "fixtures.h"

#include <math.h>
#include <string.h>

static void test_budget(void) {
  double area[4] = {10, 1, 5, 0.5};
  uint8_t closed[4] = {1, 0, 1, 1};
  uint32_t b[4];
  CHECK(mco_cluster_budget(area, closed, 4, 100, b) == MCO_OK);
  CHECK_EQ_U(b[0] + b[1] + b[2] + b[3], 100);
  CHECK(b[0] >= 4 && b[1] >= 3 && b[2] >= 4 && b[3] >= 4);
  CHECK(b[0] > b[2] && b[2] > b[1]);
  /* exactly the sum of minima */
  CHECK(mco_cluster_budget(area, closed, 4, 15, b) == MCO_OK);
  CHECK(b[0] == 4 && b[1] == 3 && b[2] == 4 && b[3] == 4);
  /* below it, the smallest components go first */
  CHECK(mco_cluster_budget(area, closed, 4, 9, b) == MCO_OK);
  CHECK_EQ_U(b[0] + b[1] + b[2] + b[3], 9);
  CHECK(b[3] == 0 && b[1] == 0 && b[0] >= 4 && b[2] >= 4);
  CHECK(mco_cluster_budget(area, closed, 4, 3, b) == MCO_ERROR_INVALID_ARGUMENT);
}

/* A big sphere (radius 1 at the origin), a small one (radius 0.1) far
   off at x = 10, and a small one half sunk into the big one at x = 1. */
static mco_mesh three_spheres(void) {
  mco_mesh m = make_icosphere(3, 1.0), far = make_icosphere(2, 0.1), near = make_icosphere(2, 0.1);
  const double at_far[3] = {10, 0, 0}, at_near[3] = {1, 0, 0};
  append_mesh(&m, &far, at_far);
  append_mesh(&m, &near, at_near);
  mco_mesh_free(&far);
  mco_mesh_free(&near);
  return m;
}

/* The distances: the largest's infinite, the far sphere's about 9 to 9.2
   (its points to the big sphere), the sunk one's at most its diameter. */
static void test_part_distances(void) {
  mco_mesh m = three_spheres();
  mco_topology t = make_topology(&m);
  CHECK_EQ_U(t.component_count, 3);
  double area[3] = {0, 0, 0}, distance[3];
  for (uint32_t f = 0; f < m.face_count; ++f) area[t.face_component[f]] += face_area(&m, f);
  CHECK(mco_part_distances(&m, &t, area, INFINITY, distance) == MCO_OK);
  /* components in order of their lowest face: big, far, near */
  CHECK(isinf(distance[0]));
  CHECK(distance[1] > 8.8 && distance[1] < 9.2);
  CHECK(distance[2] > 0.05 && distance[2] <= 0.2);
  /* with a cap of 1: the same below it (only faces near the small parts
     searched), more than it above */
  double capped[3];
  CHECK(mco_part_distances(&m, &t, area, 1.0, capped) == MCO_OK);
  CHECK(isinf(capped[0]) && capped[1] > 1 && capped[2] == distance[2]);
  /* the error at which all three fit: finite from their minima on, and
     then every part farther than it is kept by shape */
  const uint8_t closed[3] = {1, 1, 1};
  CHECK(isinf(mco_budget_error_all_kept(area, closed, 3, 11)));
  double e = mco_budget_error_all_kept(area, closed, 3, 60);
  CHECK(isfinite(e) && e > 0);
  uint32_t b[3];
  CHECK(mco_cluster_budget_shape(area, closed, capped, 3, 60, b) == MCO_OK);
  CHECK(b[0] + b[1] + b[2] == 60 && b[1] >= 4);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

/* Budgets by shape over made-up parts: the sum n at every n from the
   largest's minimum to 400; part 3 (at no distance) never kept; part 1
   (far) kept from 8 on; at 4 only the largest; below, a refusal; more
   clusters to the larger of the kept. */
static void test_budget_shape(void) {
  const double area[4] = {10, 0.5, 5, 0.5}, distance[4] = {INFINITY, 50, 0.8, 0};
  const uint8_t closed[4] = {1, 1, 1, 1};
  uint32_t b[4], wrong = 0;
  for (uint32_t n = 4; n <= 400; ++n) {
    CHECK(mco_cluster_budget_shape(area, closed, distance, 4, n, b) == MCO_OK);
    wrong += b[0] + b[1] + b[2] + b[3] != n;
    wrong += b[3] != 0;
    wrong += n >= 8 && b[1] < 4;
    for (int c = 0; c < 4; ++c) wrong += b[c] != 0 && b[c] < 4;
    wrong += b[0] < b[2];
  }
  CHECK_EQ_U(wrong, 0);
  CHECK(mco_cluster_budget_shape(area, closed, distance, 4, 4, b) == MCO_OK);
  CHECK(b[0] == 4 && b[1] == 0 && b[2] == 0 && b[3] == 0);
  CHECK(mco_cluster_budget_shape(area, closed, distance, 4, 3, b) == MCO_ERROR_INVALID_ARGUMENT);
  /* a distance not known (INFINITY: beyond a cap) is farther than every
     known one, not a part that must be kept: at the largest's minimum only
     the largest, still */
  const double unknown[4] = {0.3, INFINITY, 0.8, INFINITY};
  CHECK(mco_cluster_budget_shape(area, closed, unknown, 4, 4, b) == MCO_OK);
  CHECK(b[0] == 4 && b[1] == 0 && b[2] == 0 && b[3] == 0);
  CHECK(mco_cluster_budget_shape(area, closed, unknown, 4, 12, b) == MCO_OK);
  CHECK(b[0] + b[1] + b[2] + b[3] == 12 && b[0] >= 4 && b[1] >= 4 && b[3] >= 4);
  /* at 400 every part that costs something to drop is kept */
  CHECK(mco_cluster_budget_shape(area, closed, distance, 4, 400, b) == MCO_OK);
  CHECK(b[1] >= 4 && b[2] >= 4 && b[3] == 0);
}

/* The coarsening of the three spheres at 60: by shape the sunk sphere is
   dropped (one component dropped, where it was) and the far one kept; by
   area both are kept; both exactly 60 and valid. */
static void test_coarsen_by_shape_and_area(void) {
  mco_mesh m = three_spheres();
  for (int rule = 0; rule < 2; ++rule) {
    mco_coarsen_options o;
    memset(&o, 0, sizeof o);
    o.n = 60;
    o.budget = rule ? MCO_BUDGET_AREA : MCO_BUDGET_DEFAULT;
    mco_mesh out;
    mco_coarsen_report rep;
    CHECK(mco_coarsen(&m, &o, &out, &rep) == MCO_OK);
    check_output(rule ? "three spheres by area" : "three spheres by shape", &out, 60, &rep);
    CHECK_EQ_U(rep.components_kept, rule ? 3 : 2);
    CHECK_EQ_U(rep.dropped_count, rule ? 0 : 1);
    if (!rule && rep.dropped_count == 1) CHECK_EQ_U(rep.dropped[0], 2);
    mco_mesh_free(&out);
    mco_coarsen_report_free(&rep);
  }
  mco_mesh_free(&m);
}

int main(void) {
  RUN(test_budget);
  RUN(test_part_distances);
  RUN(test_budget_shape);
  RUN(test_coarsen_by_shape_and_area);
  FINISH();
}
