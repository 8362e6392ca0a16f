/*
 * Tests of the dual of a clustering (coarsen/dual.c) on real meshes
 * (DATA_DIR/meshes), from minimised clusters: its triangles use only
 * clusters, none twice, and where it is a manifold using every cluster,
 * its Euler characteristic is the input's; the vertices at input vertices
 * (mco_place_at_vertices) are distinct; and built again around the faces
 * whose cluster changed (with its cache), the dual is the one built from
 * nothing, every cluster whose triangles changed marked dirty (40 rounds of
 * random changes, with new clusters now and then, and clusters merged and
 * relabelled now and then, the cache following by mco_dual_cache_relabel).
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

/* Merges up to 12 pairs of clusters (in contact or near) and relabels them all,
   those kept in reverse order: map[c] (room for *count) is c's new label,
   merged[] marks the labels two went to, *count becomes the new count;
   the faces' clusters and the triangles `tris` are relabelled. */
static void merge_clusters(const mco_topology *t, uint32_t F, uint32_t *cluster, uint32_t *count,
                           uint64_t *x, uint32_t *map, uint8_t *merged, mco_vec_u32 *tris) {
  const uint32_t old = *count;
  uint8_t *involved = (uint8_t *)checked_calloc(old, 1);
  for (uint32_t c = 0; c < old; ++c) map[c] = c;
  for (int k = 0; k < 12; ++k) {
    uint64_t r = next_random(x);
    uint32_t f = (uint32_t)(r % F), o = t->opposite[3 * f + (uint32_t)(r >> 40) % 3];
    if (o == MCO_NONE) continue;
    if (k % 2) {
      /* a face one step further: two clusters that meet a third, not
         always each other (the third's defects change, not its triangles) */
      uint32_t g = o / 3, h = t->opposite[3 * g + (uint32_t)(r >> 50) % 3];
      for (int step = 0; step < 8 && h != MCO_NONE && cluster[h / 3] == cluster[g]; ++step) {
        uint32_t j = t->opposite[3 * (h / 3) + (uint32_t)(r >> 56) % 3];
        if (j == MCO_NONE || j / 3 == g) break;
        g = h / 3, h = j;
      }
      if (h == MCO_NONE) continue;
      o = h;
    }
    uint32_t a = cluster[f], b = cluster[o / 3];
    if (a == MCO_NONE || b == MCO_NONE || a == b || involved[a] || involved[b]) continue;
    involved[a] = involved[b] = 1;
    map[b] = a;
  }
  uint32_t kept = 0;
  for (uint32_t c = 0; c < old; ++c) kept += map[c] == c;
  uint32_t *label = (uint32_t *)checked_calloc(old, sizeof(uint32_t));
  for (uint32_t c = 0, rank = 0; c < old; ++c)
    if (map[c] == c) label[c] = kept - 1 - rank++;
  memset(merged, 0, kept);
  for (uint32_t c = 0; c < old; ++c) {
    if (map[c] != c) merged[label[map[c]]] = 1;
    map[c] = label[map[c]];
  }
  for (uint32_t f = 0; f < F; ++f)
    if (cluster[f] != MCO_NONE) cluster[f] = map[cluster[f]];
  for (size_t i = 0; i < tris->size; ++i) tris->data[i] = map[tris->data[i]];
  *count = kept;
  free(label);
  free(involved);
}

/* The dual built again around the faces that changed is the one built from
   nothing, and marks dirty every cluster whose triangles changed, also
   after its clusters were merged and relabelled (mco_dual_cache_relabel). */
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
  uint32_t *map = (uint32_t *)checked_calloc(most, sizeof(uint32_t));
  uint8_t *merged = (uint8_t *)checked_calloc(most, 1),
          *relabel_dirty = (uint8_t *)checked_calloc(most, 1),
          *bad_before = (uint8_t *)checked_calloc(most, 1),
          *bad_now = (uint8_t *)checked_calloc(most, 1),
          *bad_old = (uint8_t *)checked_calloc(most, 1);
  uint32_t bad_count = 0;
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
  CHECK(mco_dual_check(a.data, (uint32_t)(a.size / 3), count, bad_before, &bad_count) == MCO_OK);
  uint64_t x = 0x2545f4914f6cdd1dull;
  uint32_t same = 1, missed = 0, changed = 0, clean = 0, relabels = 0;
  for (int round = 0; round < 40; ++round) {
    memset(relabel_dirty, 0, most);
    if (round % 5 == 2) {
      /* the last build's triangles relabelled are what the cache now holds */
      uint32_t old = count;
      merge_clusters(t, F, now, &count, &x, map, merged, &a);
      CHECK(mco_dual_cache_relabel(cache, m, t, now, map, count, merged, relabel_dirty) == MCO_OK);
      incident_hashes(&a, count, hash_before);
      /* the defects as they were, relabelled; a merged cluster's are new */
      memcpy(bad_old, bad_before, old);
      for (uint32_t c = 0; c < old; ++c) bad_before[map[c]] = merged[map[c]] ? 2 : bad_old[c];
      ++relabels;
    }
    memcpy(before, now, sizeof(uint32_t) * F);
    uint32_t count_before = count;
    change_clusters(t, F, now, &count, 20, round % 4 == 0, &x);
    CHECK(mco_place_on_surface(m, now, r->weight, count, NULL, 1, position) == MCO_OK);
    a.size = b.size = 0;
    memset(dirty, 0, most);
    memset(skip_a, 0, most);
    memset(skip_b, 0, most);
    CHECK(mco_dual_build(m, t, now, before, position, count, cache, &a, &da, skip_a, dirty) ==
          MCO_OK);
    for (uint32_t c = 0; c < count; ++c) dirty[c] |= relabel_dirty[c];
    CHECK(mco_dual_build(m, t, now, NULL, position, count, NULL, &b, &db, skip_b, NULL) == MCO_OK);
    same &= a.size == b.size && !memcmp(a.data, b.data, a.size * sizeof(uint32_t)) &&
            !memcmp(&da, &db, sizeof da) && !memcmp(skip_a, skip_b, count);
    incident_hashes(&b, count, hash_now);
    CHECK(mco_dual_check(b.data, (uint32_t)(b.size / 3), count, bad_now, &bad_count) == MCO_OK);
    for (uint32_t c = 0; c < count; ++c) {
      /* what the repairs look at again: the triangles, and the defects */
      int differs =
          hash_now[c] != hash_before[c] || (c < count_before && bad_now[c] != bad_before[c]);
      changed += differs;
      missed += differs && !dirty[c];
      clean += !dirty[c];
    }
    memcpy(hash_before, hash_now, sizeof(uint64_t) * count);
    memcpy(bad_before, bad_now, count);
  }
  CHECK(same);
  CHECK_EQ_U(missed, 0);
  CHECK(changed > 0 && clean > 0); /* neither nothing changed nor everything marked */
  printf("    incremental dual: 40 rounds (%u relabelled), %u cluster changes seen, all marked\n",
         relabels, changed);
  mco_dual_cache_free(cache);
  free(map);
  free(merged);
  free(relabel_dirty);
  free(bad_before);
  free(bad_now);
  free(bad_old);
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
