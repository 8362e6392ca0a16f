/*
 * Tests of the dual of a clustering (coarsen/dual.c) on real meshes
 * (DATA_DIR/meshes), from minimised clusters: its triangles use only
 * clusters, none twice, and where it is a manifold using every cluster,
 * its Euler characteristic is the input's; the vertices at input vertices
 * (mco_place_at_vertices) are distinct; and built again around the faces
 * whose cluster changed (with its cache), the dual is the one built from
 * nothing, every cluster whose triangles changed marked dirty (40 rounds of
 * random changes, with new clusters now and then).
 */
#include "check.h"
#include "fixtures.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *data_dir;

/* Per cluster, a hash of the multiset of its dual triangles (as written,
   orientation included). */
static void incident_hashes(const mco_vec_u32 *tris, uint32_t count, uint64_t *hash) {
  memset(hash, 0, sizeof(uint64_t) * count);
  for (size_t i = 0; i < tris->size; i += 3) {
    const uint32_t *t = tris->data + i;
    uint32_t low = t[0] < t[1] ? (t[0] < t[2] ? 0 : 2) : (t[1] < t[2] ? 1 : 2);
    uint64_t key = MCO_GOLDEN_GAMMA;
    for (uint32_t k = 0; k < 3; ++k) {
      key ^= t[(low + k) % 3];
      next_random(&key);
    }
    for (uint32_t k = 0; k < 3; ++k) hash[t[k]] += key;
  }
}

/* The dual built again around the faces that changed is the one built from
   nothing, and marks dirty every cluster whose triangles changed. */
static void check_incremental(const real_clustering *r, const uint32_t *start, uint32_t n) {
  const mco_mesh *m = &r->mesh;
  const mco_topology *t = &r->topology;
  const uint32_t F = m->face_count, most = n + 64;
  uint32_t *now = (uint32_t *)checked_calloc(F, sizeof(uint32_t)),
           *before = (uint32_t *)checked_calloc(F, sizeof(uint32_t));
  double *position = (double *)checked_calloc(3 * (size_t)most, sizeof(double));
  uint8_t *dirty = (uint8_t *)checked_calloc(most, 1), *skip_a = (uint8_t *)checked_calloc(most, 1),
          *skip_b = (uint8_t *)checked_calloc(most, 1);
  uint64_t *hash_before = (uint64_t *)checked_calloc(most, sizeof(uint64_t)),
           *hash_now = (uint64_t *)checked_calloc(most, sizeof(uint64_t));
  memcpy(now, start, sizeof(uint32_t) * F);
  uint32_t count = n;
  mco_dual_cache *cache = mco_dual_cache_new();
  mco_vec_u32 a, b;
  memset(&a, 0, sizeof a);
  memset(&b, 0, sizeof b);
  mco_dual_defects da, db;
  CHECK(mco_place_on_surface(m, now, r->weight, count, NULL, 1, position) == MCO_OK);
  CHECK(mco_dual_build(m, t, now, NULL, position, count, cache, &a, &da, NULL, NULL) == MCO_OK);
  incident_hashes(&a, count, hash_before);
  uint64_t x = 0x2545f4914f6cdd1dull;
  uint32_t same = 1, missed = 0, changed = 0, clean = 0;
  for (int round = 0; round < 40; ++round) {
    memcpy(before, now, sizeof(uint32_t) * F);
    change_clusters(t, F, now, &count, 20, round % 4 == 0, &x);
    CHECK(mco_place_on_surface(m, now, r->weight, count, NULL, 1, position) == MCO_OK);
    a.size = b.size = 0;
    memset(dirty, 0, most);
    memset(skip_a, 0, most);
    memset(skip_b, 0, most);
    CHECK(mco_dual_build(m, t, now, before, position, count, cache, &a, &da, skip_a, dirty) ==
          MCO_OK);
    CHECK(mco_dual_build(m, t, now, NULL, position, count, NULL, &b, &db, skip_b, NULL) == MCO_OK);
    same &= a.size == b.size && !memcmp(a.data, b.data, a.size * sizeof(uint32_t)) &&
            !memcmp(&da, &db, sizeof da) && !memcmp(skip_a, skip_b, count);
    incident_hashes(&b, count, hash_now);
    for (uint32_t c = 0; c < count; ++c) {
      int differs = hash_now[c] != hash_before[c];
      changed += differs;
      missed += differs && !dirty[c];
      clean += !dirty[c];
    }
    memcpy(hash_before, hash_now, sizeof(uint64_t) * count);
  }
  CHECK(same);
  CHECK_EQ_U(missed, 0);
  CHECK(changed > 0 && clean > 0); /* neither nothing changed nor everything marked */
  printf("    incremental dual: 40 rounds, %u cluster changes seen, all marked\n", changed);
  mco_dual_cache_free(cache);
  free(a.data);
  free(b.data);
  free(now);
  free(before);
  free(position);
  free(dirty);
  free(skip_a);
  free(skip_b);
  free(hash_before);
  free(hash_now);
}

/* The dual of the clusters, as the clustering leaves it (before repairs):
   valid triangles, distinct vertices, the input's Euler characteristic
   where it is a manifold that uses every cluster. */
static void check_dual(const real_clustering *r, const uint32_t *cluster, uint32_t n) {
  const mco_mesh *m = &r->mesh;
  double *position = (double *)checked_calloc(3 * (size_t)n, sizeof(double));
  CHECK(mco_place_at_vertices(m, cluster, r->weight, n, position) == MCO_OK);
  mco_vec_u32 tris;
  memset(&tris, 0, sizeof tris);
  mco_dual_defects defects;
  CHECK(mco_dual_build(m, &r->topology, cluster, NULL, position, n, NULL, &tris, &defects, NULL,
                       NULL) == MCO_OK);
  uint32_t bad_index = 0, repeated = 0;
  for (size_t i = 0; i < tris.size; i += 3) {
    bad_index += tris.data[i] >= n || tris.data[i + 1] >= n || tris.data[i + 2] >= n;
    repeated += tris.data[i] == tris.data[i + 1] || tris.data[i + 1] == tris.data[i + 2] ||
                tris.data[i] == tris.data[i + 2];
  }
  CHECK_EQ_U(bad_index, 0);
  CHECK_EQ_U(repeated, 0);
  mco_mesh dual = make_mesh(position, n, tris.data, (uint32_t)(tris.size / 3));
  mco_mesh_stats ds;
  CHECK(mco_mesh_stats_compute(&dual, &ds) == MCO_OK);
  /* distinct positions: each cluster took an input vertex no other took */
  CHECK_EQ_U(ds.duplicate_positions, 0);
  printf(
      "    dual: %u of %u vertices used, %u faces, %llu non-manifold edges, %u duplicate faces, "
      "chi %lld (input %lld), %u repeated-cluster vertices, %u polygons\n",
      ds.referenced_vertices, n, ds.faces, (unsigned long long)ds.nonmanifold_edges,
      ds.duplicate_faces, (long long)ds.euler_characteristic,
      (long long)r->report.result.euler_characteristic, defects.repeated_cluster_vertices,
      defects.polygons);
  if (defects.repeated_cluster_vertices == 0 && ds.nonmanifold_edges == 0 &&
      ds.duplicate_faces == 0 && ds.referenced_vertices == n)
    CHECK_EQ_I(ds.euler_characteristic, r->report.result.euler_characteristic);
  mco_mesh_free(&dual);
  free(tris.data);
  free(position);
}

static void check_mesh(const char *name, uint32_t n) {
  real_clustering r;
  CHECK(real_clustering_load(&r, data_dir, name, n) == MCO_OK);
  if (!r.mesh.face_count) return;
  uint32_t F = r.mesh.face_count, count = 0;
  uint32_t *cluster = (uint32_t *)checked_calloc(F, sizeof(uint32_t));
  CHECK(mco_cluster_init_grow(&r.in, r.budget, 1, cluster, &count) == MCO_OK);
  mco_cluster_progress progress;
  memset(&progress, 0, sizeof progress);
  CHECK(mco_cluster_minimize(&r.in, cluster, count, 400, &progress) == MCO_OK);
  printf("  %s n=%u\n", name, n);
  check_incremental(&r, cluster, count);
  check_dual(&r, cluster, count);
  free(cluster);
  real_clustering_free(&r);
}

static void test_real_meshes(void) {
  for (int i = 0; i < REAL_CLUSTERINGS; ++i)
    check_mesh(real_clustering_names[i], real_clustering_sizes[i]);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    printf("usage: test_dual DATA_DIR\n0 passed, 1 failed\n");
    return 1;
  }
  data_dir = argv[1];
  RUN(test_real_meshes);
  FINISH();
}
