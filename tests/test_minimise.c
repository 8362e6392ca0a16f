/*
 * Tests of the minimisation of the energy (coarsen/minimise.c) on real
 * meshes (DATA_DIR/meshes), from the growth's clusters and from the
 * hierarchical clustering's: the energy it starts from is the clustering's
 * (mco_cluster_energy), it decreases strictly at every pass that moves,
 * ends at the energy of the clusters it leaves, and the clusters stay
 * connected and non-empty; the same result twice; and its contacts, kept
 * from one call to the next and followed from the clusters the last call
 * left (or not: made again), are those made from nothing, with the same
 * result as a minimisation that starts without them.
 */
#include "check.h"
#include "fixtures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *data_dir;

/* The contacts followed from the clusters the last call left, from
   clusters it did not leave (made again then), and made from nothing: 6
   rounds of random changes with a new cluster each. */
static void check_contacts(const real_clustering *r, const uint32_t *start, uint32_t n) {
  const mco_topology *t = &r->topology;
  const uint32_t F = r->mesh.face_count;
  uint32_t *now = (uint32_t *)checked_calloc(F, sizeof(uint32_t)),
           *before = (uint32_t *)checked_calloc(F, sizeof(uint32_t)),
           *fresh = (uint32_t *)checked_calloc(F, sizeof(uint32_t));
  uint64_t x = 0x2545f4914f6cdd1dull;
  mco_cluster_input kin = r->in;
  kin.keep_topology = 1; /* the contacts are what keeps the topology */
  mco_cluster_contacts *kept = mco_cluster_contacts_new();
  mco_cluster_progress p;
  memset(&p, 0, sizeof p);
  p.contacts = kept;
  memcpy(now, start, sizeof(uint32_t) * F);
  uint32_t count = n;
  CHECK(mco_cluster_minimize(&kin, now, count, 400, &p) == MCO_OK);
  uint32_t followed_same = 1;
  for (int round = 0; round < 6; ++round) {
    memcpy(before, now, sizeof(uint32_t) * F);
    change_clusters(t, F, now, &count, 20, 1, &x);
    memcpy(fresh, now, sizeof(uint32_t) * F);
    memset(&p, 0, sizeof p);
    p.contacts = kept;
    p.contacts_from = round == 3 ? start : before; /* round 3: not where the contacts are */
    CHECK(mco_cluster_minimize(&kin, now, count, 400, &p) == MCO_OK);
    mco_cluster_progress q;
    memset(&q, 0, sizeof q);
    CHECK(mco_cluster_minimize(&kin, fresh, count, 400, &q) == MCO_OK);
    followed_same &= !memcmp(now, fresh, sizeof(uint32_t) * F) && p.moves == q.moves;
    /* the contacts kept are those made from nothing for where it ended */
    mco_cluster_contacts *made = mco_cluster_contacts_new();
    memset(&q, 0, sizeof q);
    q.contacts = made;
    CHECK(mco_cluster_minimize(&kin, fresh, count, 0, &q) == MCO_OK);
    followed_same &= mco_cluster_contacts_same(kept, made, count);
    mco_cluster_contacts_free(made);
  }
  CHECK(followed_same);
  mco_cluster_contacts_free(kept);
  free(now);
  free(before);
  free(fresh);
}

static void check_mesh(const char *name, uint32_t n) {
  real_clustering r;
  CHECK(real_clustering_load(&r, data_dir, name, n) == MCO_OK);
  if (!r.mesh.face_count) return;
  uint32_t F = r.mesh.face_count, count = 0;
  uint32_t *cluster = (uint32_t *)checked_calloc(F, sizeof(uint32_t)),
           *again = (uint32_t *)checked_calloc(F, sizeof(uint32_t));
  CHECK(mco_cluster_init_grow(&r.in, r.budget, 1, cluster, &count) == MCO_OK);
  double before = mco_cluster_energy(&r.in, cluster, count);
  double per_pass[400];
  mco_cluster_progress progress;
  memset(&progress, 0, sizeof progress);
  progress.energy_per_pass = per_pass;
  progress.energy_capacity = 400;
  CHECK(mco_cluster_minimize(&r.in, cluster, count, 400, &progress) == MCO_OK);
  CHECK(progress.passes >= 1 && progress.moves > 0);
  double previous = progress.energy_initial;
  CHECK(fabs(previous - before) <= 1e-9 * before);
  int strict = 1;
  for (uint32_t p = 0; p < progress.passes; ++p) {
    int last_without_moves = p + 1 == progress.passes && progress.passes < 400;
    if (!last_without_moves && !(per_pass[p] < previous)) strict = 0;
    previous = per_pass[p];
  }
  CHECK(strict);
  CHECK(progress.energy_final < progress.energy_initial);
  double after = mco_cluster_energy(&r.in, cluster, count);
  CHECK(fabs(after - progress.energy_final) <= 1e-6 * after);
  CHECK(clusters_connected(&r.topology, cluster, F, count));
  /* deterministic */
  uint32_t again_count = 0;
  CHECK(mco_cluster_init_grow(&r.in, r.budget, 1, again, &again_count) == MCO_OK);
  mco_cluster_progress p2;
  memset(&p2, 0, sizeof p2);
  CHECK(mco_cluster_minimize(&r.in, again, again_count, 400, &p2) == MCO_OK);
  CHECK(memcmp(cluster, again, sizeof(uint32_t) * F) == 0);
  check_contacts(&r, cluster, count);
  /* from the hierarchical clustering: no higher, still connected */
  uint32_t hcount = 0;
  CHECK(mco_cluster_init_hierarchical(&r.in, r.budget, again, &hcount) == MCO_OK);
  double h0 = mco_cluster_energy(&r.in, again, hcount);
  mco_cluster_progress hp;
  memset(&hp, 0, sizeof hp);
  CHECK(mco_cluster_minimize(&r.in, again, hcount, 400, &hp) == MCO_OK);
  CHECK(hp.energy_final <= h0);
  CHECK(clusters_connected(&r.topology, again, F, hcount));
  printf(
      "  %s n=%u: energy %.6g -> %.6g in %u passes, %llu moves (hierarchical: %.6g -> "
      "%.6g in %u)\n",
      name, n, progress.energy_initial, progress.energy_final, progress.passes,
      (unsigned long long)progress.moves, h0, hp.energy_final, hp.passes);
  free(cluster);
  free(again);
  real_clustering_free(&r);
}

static void test_real_meshes(void) {
  for (int i = 0; i < REAL_CLUSTERINGS; ++i)
    check_mesh(real_clustering_names[i], real_clustering_sizes[i]);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    printf("usage: test_minimise DATA_DIR\n0 passed, 1 failed\n");
    return 1;
  }
  data_dir = argv[1];
  RUN(test_real_meshes);
  FINISH();
}
