/*
 * Tests of the face clustering (src/cluster.c) on tiny
 * inputs and on real meshes (path from the command line): budgets that sum
 * to n with every kept component at its minimum, exactly n connected
 * non-empty clusters after the initial growth, an energy that decreases
 * strictly at every minimisation pass that moves, clusters still connected
 * and non-empty after it, the same result twice.
 */
#include "check.h"
#include "report/report.h"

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

/* every cluster connected through face adjacency */
static int clusters_connected(const mco_topology *t, const uint32_t *cluster, uint32_t F,
                              uint32_t n) {
  uint32_t *seen = (uint32_t *)calloc(n + 1, sizeof(uint32_t));
  uint32_t *queue = (uint32_t *)malloc(sizeof(uint32_t) * (F + 1));
  uint8_t *done = (uint8_t *)calloc(F + 1, 1);
  int ok = 1;
  for (uint32_t f = 0; f < F && ok; ++f) {
    uint32_t c = cluster[f];
    if (c == MCO_NONE || done[f]) continue;
    if (seen[c]) ok = 0; /* a second piece of the same cluster */
    seen[c] = 1;
    uint32_t head = 0, tail = 0;
    queue[tail++] = f;
    done[f] = 1;
    while (head < tail) {
      uint32_t g = queue[head++];
      for (int j = 0; j < 3; ++j) {
        uint32_t o = t->opposite[3 * g + j];
        if (o == MCO_NONE || done[o / 3] || cluster[o / 3] != c) continue;
        done[o / 3] = 1;
        queue[tail++] = o / 3;
      }
    }
  }
  for (uint32_t c = 0; c < n && ok; ++c) ok = seen[c] != 0; /* none empty */
  free(seen);
  free(queue);
  free(done);
  return ok;
}

/* Reads and cleans a mesh, keeping its topology. */
static void load_clean(const char *path, mco_mesh *raw, mco_mesh *m, mco_clean_report *rep,
                       mco_topology *t) {
  mco_error e;
  CHECK(mco_read(path, raw, &e) == MCO_OK);
  CHECK(mco_clean_topology(raw, NULL, m, rep, t, NULL) == MCO_OK);
}

static int always_cancel(void *user) {
  (void)user;
  return 1;
}

/* xorshift: the tests' random numbers */
static uint64_t next_random(uint64_t *x) {
  *x ^= *x << 13, *x ^= *x >> 7, *x ^= *x << 17;
  return *x;
}

/* Random faces take a neighbour's cluster; with split, a face and its
   neighbours also go to a new cluster (*count grows). */
static void change_clusters(const mco_topology *t, uint32_t F, uint32_t *cluster, uint32_t *count,
                            int changes, int split, uint64_t *x) {
  for (int k = 0; k < changes; ++k) {
    uint64_t r = next_random(x);
    uint32_t f = (uint32_t)(r % F), o = t->opposite[3 * f + (uint32_t)(r >> 40) % 3];
    if (o != MCO_NONE && cluster[f] != MCO_NONE && cluster[o / 3] != MCO_NONE)
      cluster[f] = cluster[o / 3];
  }
  if (!split) return;
  uint32_t f = (uint32_t)(next_random(x) % F);
  if (cluster[f] == MCO_NONE) return;
  cluster[f] = *count;
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = t->opposite[3 * f + j];
    if (o != MCO_NONE && cluster[o / 3] != MCO_NONE) cluster[o / 3] = *count;
  }
  ++*count;
}

/* Per cluster, a hash of the multiset of its dual triangles (as written,
   orientation included). */
static void incident_hashes(const mco_vec_u32 *tris, uint32_t count, uint64_t *hash) {
  memset(hash, 0, sizeof(uint64_t) * count);
  for (size_t i = 0; i < tris->size; i += 3) {
    const uint32_t *t = tris->data + i;
    uint32_t low = t[0] < t[1] ? (t[0] < t[2] ? 0 : 2) : (t[1] < t[2] ? 1 : 2);
    uint64_t key = 0x9e3779b97f4a7c15ull;
    for (uint32_t k = 0; k < 3; ++k) {
      key ^= t[(low + k) % 3];
      next_random(&key);
    }
    for (uint32_t k = 0; k < 3; ++k) hash[t[k]] += key;
  }
}

/* The dual built again around the faces that changed (with its cache) is
   the one built from nothing, and marks dirty every cluster whose triangles
   changed; the minimisation's contacts followed from the clusters the last
   call left give what contacts made from nothing give. Random changes of
   the clusters, with new clusters now and then, 40 rounds. */
static void check_incremental(const mco_mesh *m, const mco_topology *t, const mco_cluster_input *in,
                              const uint32_t *start, uint32_t n) {
  const uint32_t F = m->face_count, most = n + 64;
  uint32_t *now = (uint32_t *)malloc(sizeof(uint32_t) * F),
           *before = (uint32_t *)malloc(sizeof(uint32_t) * F);
  double *position = (double *)malloc(sizeof(double) * 3 * most);
  uint8_t *dirty = (uint8_t *)calloc(most, 1), *skip_a = (uint8_t *)calloc(most, 1),
          *skip_b = (uint8_t *)calloc(most, 1);
  uint64_t *hash_before = (uint64_t *)calloc(most, sizeof(uint64_t)),
           *hash_now = (uint64_t *)calloc(most, sizeof(uint64_t));
  memcpy(now, start, sizeof(uint32_t) * F);
  uint32_t count = n;
  mco_dual_cache *cache = mco_dual_cache_new();
  mco_vec_u32 a, b;
  memset(&a, 0, sizeof a);
  memset(&b, 0, sizeof b);
  mco_dual_defects da, db;
  CHECK(mco_place_on_surface(m, now, in->weight, count, NULL, position) == MCO_OK);
  CHECK(mco_dual_build(m, t, now, NULL, position, count, cache, &a, &da, NULL, NULL) == MCO_OK);
  incident_hashes(&a, count, hash_before);
  uint64_t x = 0x2545f4914f6cdd1dull;
  uint32_t same = 1, missed = 0, changed = 0, clean = 0;
  for (int round = 0; round < 40; ++round) {
    memcpy(before, now, sizeof(uint32_t) * F);
    change_clusters(t, F, now, &count, 20, round % 4 == 0, &x);
    CHECK(mco_place_on_surface(m, now, in->weight, count, NULL, position) == MCO_OK);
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
  mco_dual_cache_free(cache);
  /* the contacts: followed from the clusters the last call left, from
     clusters it did not leave (made again then), and made from nothing */
  mco_cluster_input kin = *in;
  kin.keep_topology = 1; /* the contacts are what keeps the topology */
  mco_cluster_contacts *kept = mco_cluster_contacts_new();
  mco_cluster_progress p;
  memset(&p, 0, sizeof p);
  p.contacts = kept;
  memcpy(now, start, sizeof(uint32_t) * F);
  count = n;
  CHECK(mco_cluster_minimize(&kin, now, count, 400, &p) == MCO_OK);
  uint32_t *fresh = (uint32_t *)malloc(sizeof(uint32_t) * F);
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
  printf(
      "    incremental dual: 40 rounds, %u cluster changes seen, all marked; contacts followed\n",
      changed);
  mco_cluster_contacts_free(kept);
  free(fresh);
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

static void check_mesh(const char *path, uint32_t n) {
  mco_mesh raw, m;
  mco_clean_report rep;
  mco_topology t;
  load_clean(path, &raw, &m, &rep, &t);
  uint32_t F = m.face_count, C = t.component_count;
  double *weight = (double *)malloc(sizeof(double) * F),
         *centroid = (double *)malloc(sizeof(double) * 3 * F);
  double *area = (double *)calloc(C, sizeof(double));
  uint8_t *closed = (uint8_t *)calloc(C, 1);
  uint32_t *budget = (uint32_t *)calloc(C, sizeof(uint32_t));
  double centre[3] = {0, 0, 0}, mean = rep.result.area / F;
  for (int k = 0; k < 3; ++k) centre[k] = 0.5 * (rep.result.bbox_min[k] + rep.result.bbox_max[k]);
  for (uint32_t f = 0; f < F; ++f) {
    const double *a = m.positions + 3 * m.indices[3 * f],
                 *b = m.positions + 3 * m.indices[3 * f + 1],
                 *c = m.positions + 3 * m.indices[3 * f + 2];
    double w = mco_triangle_area(a, b, c);
    weight[f] = w > 1e-9 * mean ? w : 1e-9 * mean;
    for (int k = 0; k < 3; ++k) centroid[3 * f + k] = (a[k] + b[k] + c[k]) / 3 - centre[k];
    area[t.face_component[f]] += w;
  }
  for (uint32_t c = 0; c < C; ++c) closed[c] = rep.components[c].boundary_loops == 0;
  CHECK(mco_cluster_budget(area, closed, C, n, budget) == MCO_OK);
  uint64_t sum = 0;
  for (uint32_t c = 0; c < C; ++c) sum += budget[c];
  CHECK_EQ_U(sum, n);
  mco_cluster_input in = {F,    m.indices, &t,   weight, centroid, 0,    NULL, 1,
                          NULL, NULL,      NULL, NULL,   NULL,     NULL, 0};
  uint32_t *cluster = (uint32_t *)malloc(sizeof(uint32_t) * F),
           *again = (uint32_t *)malloc(sizeof(uint32_t) * F);
  uint32_t count = 0;
  CHECK(mco_cluster_init_grow(&in, budget, 1, cluster, &count) == MCO_OK);
  CHECK_EQ_U(count, n);
  CHECK(clusters_connected(&t, cluster, F, count));
  double before = mco_cluster_energy(&in, cluster, count);
  double per_pass[400];
  mco_cluster_progress progress;
  memset(&progress, 0, sizeof progress);
  progress.energy_per_pass = per_pass;
  progress.energy_capacity = 400;
  CHECK(mco_cluster_minimize(&in, cluster, count, 400, &progress) == MCO_OK);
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
  double after = mco_cluster_energy(&in, cluster, count);
  CHECK(fabs(after - progress.energy_final) <= 1e-6 * after);
  CHECK(clusters_connected(&t, cluster, F, count));
  check_incremental(&m, &t, &in, cluster, count);
  /* the hierarchical initialisation: exactly n connected clusters too */
  {
    uint32_t *hfc = (uint32_t *)malloc(sizeof(uint32_t) * F), hcount = 0;
    CHECK(mco_cluster_init_hierarchical(&in, budget, hfc, &hcount) == MCO_OK);
    CHECK_EQ_U(hcount, n);
    CHECK(clusters_connected(&t, hfc, F, hcount));
    /* each component its budget, and the same labels on three threads */
    uint32_t *of = (uint32_t *)malloc(sizeof(uint32_t) * hcount), *per = (uint32_t *)calloc(C, 4);
    memset(of, 0xff, sizeof(uint32_t) * hcount);
    for (uint32_t f = 0; f < F; ++f)
      if (hfc[f] != MCO_NONE && of[hfc[f]] == MCO_NONE) of[hfc[f]] = t.face_component[f];
    for (uint32_t i = 0; i < hcount; ++i) per[of[i]]++;
    int budgets_met = 1;
    for (uint32_t c = 0; c < C; ++c) budgets_met &= per[c] == budget[c];
    CHECK(budgets_met);
    free(of);
    free(per);
    mco_cluster_input threaded = in;
    threaded.threads = 3;
    uint32_t *hfc3 = (uint32_t *)malloc(sizeof(uint32_t) * F), count3 = 0;
    CHECK(mco_cluster_init_hierarchical(&threaded, budget, hfc3, &count3) == MCO_OK);
    CHECK(count3 == hcount && memcmp(hfc, hfc3, sizeof(uint32_t) * F) == 0);
    /* asked to stop, it stops */
    threaded.cancel = always_cancel;
    CHECK(mco_cluster_init_hierarchical(&threaded, budget, hfc3, &count3) == MCO_ERROR_CANCELLED);
    free(hfc3);
    double h0 = mco_cluster_energy(&in, hfc, hcount);
    mco_cluster_progress hp;
    memset(&hp, 0, sizeof hp);
    CHECK(mco_cluster_minimize(&in, hfc, hcount, 400, &hp) == MCO_OK);
    CHECK(hp.energy_final <= h0);
    CHECK(clusters_connected(&t, hfc, F, hcount));
    printf("    hierarchical init: energy %.6g -> %.6g in %u passes (growth: %.6g -> %.6g in %u)\n",
           h0, hp.energy_final, hp.passes, progress.energy_initial, progress.energy_final,
           progress.passes);
    free(hfc);
  }
  /* deterministic */
  CHECK(mco_cluster_init_grow(&in, budget, 1, again, &count) == MCO_OK);
  mco_cluster_progress p2;
  memset(&p2, 0, sizeof p2);
  CHECK(mco_cluster_minimize(&in, again, count, 400, &p2) == MCO_OK);
  CHECK(memcmp(cluster, again, sizeof(uint32_t) * F) == 0);
  printf("  %s n=%u: energy %.6g -> %.6g in %u passes, %llu moves\n", path, n,
         progress.energy_initial, progress.energy_final, progress.passes,
         (unsigned long long)progress.moves);
  /* the dual, as far as it goes (section 6 repairs are still to come) */
  double *position = (double *)malloc(sizeof(double) * 3 * n);
  CHECK(mco_place_at_vertices(&m, cluster, weight, count, position) == MCO_OK);
  mco_vec_u32 tris;
  memset(&tris, 0, sizeof tris);
  mco_dual_defects defects;
  CHECK(mco_dual_build(&m, &t, cluster, NULL, position, count, NULL, &tris, &defects, NULL, NULL) ==
        MCO_OK);
  uint32_t bad_index = 0, repeated = 0;
  for (size_t i = 0; i < tris.size; i += 3) {
    bad_index += tris.data[i] >= n || tris.data[i + 1] >= n || tris.data[i + 2] >= n;
    repeated += tris.data[i] == tris.data[i + 1] || tris.data[i + 1] == tris.data[i + 2] ||
                tris.data[i] == tris.data[i + 2];
  }
  CHECK_EQ_U(bad_index, 0);
  CHECK_EQ_U(repeated, 0);
  mco_mesh dual;
  CHECK(mco_mesh_alloc(&dual, n, (uint32_t)(tris.size / 3)) == MCO_OK);
  memcpy(dual.positions, position, sizeof(double) * 3 * n);
  memcpy(dual.indices, tris.data, sizeof(uint32_t) * tris.size);
  mco_mesh_stats ds;
  CHECK(mco_mesh_stats_compute(&dual, &ds) == MCO_OK);
  /* distinct positions: each cluster took an input vertex no other took */
  CHECK_EQ_U(ds.duplicate_positions, 0);
  printf(
      "    dual: %u of %u vertices used, %u faces, %llu non-manifold edges, %u duplicate faces, "
      "chi %lld (input %lld), %u repeated-cluster vertices, %u polygons\n",
      ds.referenced_vertices, n, ds.faces, (unsigned long long)ds.nonmanifold_edges,
      ds.duplicate_faces, (long long)ds.euler_characteristic,
      (long long)rep.result.euler_characteristic, defects.repeated_cluster_vertices,
      defects.polygons);
  if (defects.repeated_cluster_vertices == 0 && ds.nonmanifold_edges == 0 &&
      ds.duplicate_faces == 0 && ds.referenced_vertices == n)
    CHECK_EQ_I(ds.euler_characteristic, rep.result.euler_characteristic);
  mco_mesh_free(&dual);
  free(tris.data);
  free(position);
  free(weight);
  free(centroid);
  free(area);
  free(closed);
  free(budget);
  free(cluster);
  free(again);
  mco_topology_free(&t);
  mco_clean_report_free(&rep);
  mco_mesh_free(&m);
  mco_mesh_free(&raw);
}

static const char *data_dir;

/* refinement: conforming, exact, same topology and orientation, every face under its limit */
static void check_refine(const char *name, uint32_t n, double s_factor) {
  char path[1024];
  snprintf(path, sizeof path, "%s/meshes/%s.ply", data_dir, name);
  mco_mesh raw, m;
  mco_clean_report rep;
  mco_topology t;
  load_clean(path, &raw, &m, &rep, &t);
  uint32_t C = t.component_count;
  double *limit = (double *)calloc(C, sizeof(double)), *area = (double *)calloc(C, sizeof(double));
  uint8_t *closed = (uint8_t *)calloc(C, 1);
  uint32_t *budget = (uint32_t *)calloc(C, sizeof(uint32_t));
  for (uint32_t c = 0; c < C; ++c)
    area[c] = rep.components[c].area, closed[c] = rep.components[c].boundary_loops == 0;
  CHECK(mco_cluster_budget(area, closed, C, n, budget) == MCO_OK);
  for (uint32_t c = 0; c < C; ++c) limit[c] = budget[c] ? area[c] / (s_factor * budget[c]) : 1e300;
  uint32_t *group = (uint32_t *)malloc(sizeof(uint32_t) * m.face_count);
  memcpy(group, t.face_component, sizeof(uint32_t) * m.face_count);
  uint32_t rounds = 0, faces_before = m.face_count;
  CHECK(mco_refine(&m, &group, NULL, limit, &rounds) == MCO_OK);
  CHECK(m.face_count > faces_before);
  double total = 0;
  uint32_t over = 0;
  for (uint32_t f = 0; f < m.face_count; ++f) {
    const uint32_t *x = m.indices + 3 * f;
    double a =
        mco_triangle_area(m.positions + 3 * x[0], m.positions + 3 * x[1], m.positions + 3 * x[2]);
    total += a;
    over += a > limit[group[f]];
  }
  CHECK_EQ_U(over, 0);
  CHECK(fabs(total - rep.result.area) <= 1e-9 * rep.result.area);
  mco_mesh_stats s;
  CHECK(mco_mesh_stats_compute(&m, &s) == MCO_OK);
  CHECK_EQ_U(s.nonmanifold_edges, 0);
  CHECK_EQ_U(s.nonmanifold_vertices, 0);
  CHECK_EQ_U(s.duplicate_positions, rep.result.duplicate_positions);
  CHECK_EQ_I(s.euler_characteristic, rep.result.euler_characteristic);
  CHECK_EQ_U(s.boundary_loops, rep.result.boundary_loops);
  CHECK_EQ_U(s.components, rep.result.components);
  mco_mesh again;
  mco_clean_report rep2;
  CHECK(mco_clean(&m, NULL, &again, &rep2) == MCO_OK);
  CHECK_EQ_U(rep2.flipped_faces, 0);
  CHECK_EQ_U(rep2.degenerate_faces + rep2.duplicate_faces, 0);
  printf("  refine %s n=%u s=%g: %u -> %u faces in %u rounds\n", name, n, s_factor, faces_before,
         m.face_count, rounds);
  mco_clean_report_free(&rep2);
  mco_mesh_free(&again);
  free(limit);
  free(area);
  free(closed);
  free(budget);
  free(group);
  mco_topology_free(&t);
  mco_clean_report_free(&rep);
  mco_mesh_free(&m);
  mco_mesh_free(&raw);
}

/* mco_cluster_check on a 6 x 6 grid of squares (two triangles each): a ring
   cluster A around a 2 x 2 block held by B1 and B2, with C and D outside,
   is no disk (an annulus: V - E + F = 0) and is marked; so is a cluster
   that touches itself at a vertex only; two halves are not. Checked
   again where it changed, it marks what the whole check marks. */
static void test_cluster_check(void) {
  enum { W = 6 };
  mco_mesh m;
  CHECK(mco_mesh_alloc(&m, (W + 1) * (W + 1), 2 * W * W) == MCO_OK);
  for (uint32_t i = 0; i <= W; ++i)
    for (uint32_t j = 0; j <= W; ++j) {
      double *p = m.positions + 3 * (size_t)(i * (W + 1) + j);
      p[0] = j, p[1] = i, p[2] = 0;
    }
  uint32_t cluster[2 * W * W], pinch[2 * W * W];
  for (uint32_t i = 0; i < W; ++i)
    for (uint32_t j = 0; j < W; ++j) {
      uint32_t a = i * (W + 1) + j, b = a + 1, c = a + W + 1, d = c + 1, f = 2 * (i * W + j);
      uint32_t tri[6] = {a, b, d, a, d, c};
      memcpy(m.indices + 3 * (size_t)f, tri, sizeof tri);
      int inner = i >= 2 && i <= 3 && j >= 2 && j <= 3, ring = i >= 1 && i <= 4 && j >= 1 && j <= 4;
      uint32_t k = inner ? (i == 2 ? 1u : 2u) : ring ? 0u : i < 3 ? 3u : 4u;
      cluster[f] = cluster[f + 1] = k;
      /* two squares of cluster 1 meeting at one corner only, in cluster 0 */
      pinch[f] = pinch[f + 1] = (i == 1 && j == 1) || (i == 2 && j == 2) ? 1u : 0u;
    }
  mco_topology t;
  CHECK(mco_topology_build(&m, &t) == MCO_OK);
  uint8_t bad[5] = {0, 0, 0, 0, 0};
  uint32_t count = 0;
  CHECK(mco_cluster_check(&m, &t, cluster, 5, NULL, bad, &count) == MCO_OK);
  CHECK(bad[0] == 1); /* the annulus */
  CHECK(count >= 1);
  uint8_t bad2[2] = {0, 0};
  count = 0;
  CHECK(mco_cluster_check(&m, &t, pinch, 2, NULL, bad2, &count) == MCO_OK);
  CHECK(bad2[1] == 1); /* touches itself at a vertex */
  /* a clustering of disks, one stretch per pair: nothing marked */
  uint32_t halves[2 * W * W];
  for (uint32_t f = 0; f < 2 * W * W; ++f) halves[f] = (f / 2) % W < W / 2 ? 0u : 1u;
  uint8_t bad3[2] = {0, 0};
  count = 0;
  CHECK(mco_cluster_check(&m, &t, halves, 2, NULL, bad3, &count) == MCO_OK);
  CHECK_EQ_U(count, 0);
  /* checking again only the clusters of the faces that changed (old and
     new label) and of their neighbours gives what the whole check gives:
     random faces take a neighbour's cluster, 300 times over */
  uint32_t now[2 * W * W], before[2 * W * W];
  for (uint32_t f = 0; f < 2 * W * W; ++f) now[f] = ((f / 2) % W) / 3 + 2 * ((f / 2) / W / 3);
  uint8_t own[4] = {0, 0, 0, 0}, full[4], recheck[4];
  count = 0;
  CHECK(mco_cluster_check(&m, &t, now, 4, NULL, own, &count) == MCO_OK);
  uint64_t x = 0x9e3779b97f4a7c15ull;
  uint32_t differ = 0, marked = 0;
  for (int round = 0; round < 300; ++round) {
    memcpy(before, now, sizeof now);
    for (int k = 0; k < 3; ++k) {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;
      uint32_t f = (uint32_t)(x % (2 * W * W)), o = t.opposite[3 * f + (uint32_t)(x >> 40) % 3];
      if (o != MCO_NONE) now[f] = now[o / 3];
    }
    memset(recheck, 0, sizeof recheck);
    for (uint32_t f = 0; f < 2 * W * W; ++f) {
      if (now[f] == before[f]) continue;
      recheck[now[f]] = recheck[before[f]] = 1;
      for (uint32_t j = 0; j < 3; ++j)
        if (t.opposite[3 * f + j] != MCO_NONE) recheck[now[t.opposite[3 * f + j] / 3]] = 1;
    }
    for (int c = 0; c < 4; ++c)
      if (recheck[c]) own[c] = 0;
    count = 0;
    CHECK(mco_cluster_check(&m, &t, now, 4, recheck, own, &count) == MCO_OK);
    memset(full, 0, sizeof full);
    count = 0;
    CHECK(mco_cluster_check(&m, &t, now, 4, NULL, full, &count) == MCO_OK);
    for (int c = 0; c < 4; ++c) differ += own[c] != full[c], marked += full[c];
  }
  CHECK_EQ_U(differ, 0);
  CHECK(marked > 0); /* the changes made bad clusters too */
  /* faces of no cluster beside checked ones (a dropped component's): the
     same marks as the whole check */
  for (uint32_t f = 0; f < 2 * W * W; ++f)
    now[f] = (f / 2) % W < 2 ? MCO_NONE : ((f / 2) % W < 4 ? 0u : 1u) + 2 * ((f / 2) / W / 3);
  memset(recheck, 1, sizeof recheck);
  memset(own, 0, sizeof own);
  memset(full, 0, sizeof full);
  count = 0;
  CHECK(mco_cluster_check(&m, &t, now, 4, recheck, own, &count) == MCO_OK);
  count = 0;
  CHECK(mco_cluster_check(&m, &t, now, 4, NULL, full, &count) == MCO_OK);
  CHECK(memcmp(own, full, sizeof own) == 0);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

static void test_refine(void) {
  check_refine("hinge_cad", 500, 10);
  check_refine("fandisk", 2000, 10);
  check_refine("rotor", 200, 10);
  check_refine("eight", 200, 10);
  check_refine("suzanne_lowpoly", 300, 10);
}

static void test_real_meshes(void) {
  const char *names[] = {"bunny_lowpoly", "fandisk", "eight",
                         "blobby_3cc",    "bunny",   "spider_dirty"};
  const uint32_t sizes[] = {200, 1000, 80, 100, 2000, 60};
  for (int i = 0; i < 6; ++i) {
    char path[1024];
    snprintf(path, sizeof path, "%s/meshes/%s.ply", data_dir, names[i]);
    check_mesh(path, sizes[i]);
  }
}

int main(int argc, char **argv) {
  if (argc < 2) {
    printf("usage: test_cluster DATA_DIR\n0 passed, 1 failed\n");
    return 1;
  }
  data_dir = argv[1];
  RUN(test_budget);
  RUN(test_real_meshes);
  RUN(test_refine);
  RUN(test_cluster_check);
  FINISH();
}
