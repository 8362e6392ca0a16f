/*
 * Tests of the initial clusterings (coarsen/init.c) on real meshes
 * (DATA_DIR/meshes): the budget sums to n; the growth from seeds gives
 * exactly n connected, non-empty clusters, the same for the same seed; the
 * hierarchical face clustering gives exactly n connected clusters, each
 * component its budget, the same labels on three threads as on one, and
 * stops when asked to.
 */
#include "check.h"
#include "fixtures.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *data_dir;

static int always_cancel(void *user, double done) {
  (void)user, (void)done;
  return 1;
}

/* Each component holds as many of the clusters as its budget. */
static int budgets_met(const real_clustering *r, const uint32_t *cluster, uint32_t count) {
  uint32_t F = r->mesh.face_count, C = r->topology.component_count;
  uint32_t *of = (uint32_t *)checked_calloc(count, sizeof(uint32_t));
  uint32_t *per = (uint32_t *)checked_calloc(C, sizeof(uint32_t));
  memset(of, 0xff, sizeof(uint32_t) * count);
  for (uint32_t f = 0; f < F; ++f)
    if (cluster[f] != MCO_NONE && of[cluster[f]] == MCO_NONE)
      of[cluster[f]] = r->topology.face_component[f];
  for (uint32_t i = 0; i < count; ++i) per[of[i]]++;
  int met = 1;
  for (uint32_t c = 0; c < C; ++c) met &= per[c] == r->budget[c];
  free(of);
  free(per);
  return met;
}

static void check_mesh(const char *name, uint32_t n) {
  real_clustering r;
  CHECK(real_clustering_load(&r, data_dir, name, n) == MCO_OK);
  if (!r.mesh.face_count) return;
  CHECK(r.budget_result == MCO_OK);
  uint64_t sum = 0;
  for (uint32_t c = 0; c < r.topology.component_count; ++c) sum += r.budget[c];
  CHECK_EQ_U(sum, n);
  uint32_t F = r.mesh.face_count, count = 0, again_count = 0;
  uint32_t *grown = (uint32_t *)checked_calloc(F, sizeof(uint32_t)),
           *again = (uint32_t *)checked_calloc(F, sizeof(uint32_t));
  CHECK(mco_cluster_init_grow(&r.in, r.budget, 1, grown, &count) == MCO_OK);
  CHECK_EQ_U(count, n);
  CHECK(clusters_connected(&r.topology, grown, F, count));
  CHECK(mco_cluster_init_grow(&r.in, r.budget, 1, again, &again_count) == MCO_OK);
  CHECK(again_count == count && memcmp(grown, again, sizeof(uint32_t) * F) == 0);
  /* the hierarchical clustering: exactly n connected clusters, each
     component its budget, the same labels on three threads */
  uint32_t *hfc = (uint32_t *)checked_calloc(F, sizeof(uint32_t)), hcount = 0;
  CHECK(mco_cluster_init_hierarchical(&r.in, r.budget, hfc, &hcount) == MCO_OK);
  CHECK_EQ_U(hcount, n);
  CHECK(clusters_connected(&r.topology, hfc, F, hcount));
  CHECK(budgets_met(&r, hfc, hcount));
  mco_cluster_input threaded = r.in;
  threaded.threads = 3;
  uint32_t count3 = 0;
  CHECK(mco_cluster_init_hierarchical(&threaded, r.budget, again, &count3) == MCO_OK);
  CHECK(count3 == hcount && memcmp(hfc, again, sizeof(uint32_t) * F) == 0);
  /* asked to stop, it stops */
  threaded.cancel = always_cancel;
  CHECK(mco_cluster_init_hierarchical(&threaded, r.budget, again, &count3) == MCO_ERROR_CANCELLED);
  printf("  %s n=%u: grown and hierarchical clusters, %u faces\n", name, n, F);
  free(grown);
  free(again);
  free(hfc);
  real_clustering_free(&r);
}

static void test_real_meshes(void) {
  for (int i = 0; i < REAL_CLUSTERINGS; ++i)
    check_mesh(real_clustering_names[i], real_clustering_sizes[i]);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    printf("usage: test_init DATA_DIR\n0 passed, 1 failed\n");
    return 1;
  }
  data_dir = argv[1];
  RUN(test_real_meshes);
  FINISH();
}
