/*
 * Tests of the budget per component (coarsen/budget.c): budgets that sum to n
 * with every kept component at its minimum, larger components getting more,
 * the smallest dropped first below the sum of the minima, and a refusal
 * where not even the largest component's minimum fits.
 */
#include "check.h"
#include "fixtures.h"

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

int main(void) {
  RUN(test_budget);
  FINISH();
}
