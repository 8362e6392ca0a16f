/*
 * The coarsening as a whole (mco_coarsen, coarsen/coarsen.c) on real and
 * made meshes: the closed meshes at n = 80 (and 200) keep their genus and
 * components, with the default and with every handle kept; cheese keeps its
 * handles; on the bunny every cluster has one outer curve, and
 * mco_coarsen_consume gives the same mesh; a torus thinner than the clusters
 * has its handle cut once, a thick one keeps it; the dragon at 20,000 is
 * valid; coordinates far from unit size give the same mesh scaled; --adapt
 * grades the sizes by the curvature; the sharp edges of a cube are followed;
 * the output vertex of each input face (keep_face_vertex, --face-vertex
 * alone) on the demo mesh, real, dirty and multi-component meshes, a dropped
 * component and a cut handle: see check_face_vertex.
 */
#include "check.h"
#include "fixtures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *data_dir;

/* Every cluster has one outer curve: the edges between its faces and other
   clusters' (or the input boundary) form one connected curve, counted as
   the pieces of the graph of those edges, cluster by cluster. */
static void check_one_outer_curve(const char *what, const mco_coarsen_report *rep, uint32_t n) {
  const mco_mesh *m = &rep->clusters;
  const uint32_t *cluster = rep->face_cluster;
  CHECK(m->face_count > 0 && cluster != NULL);
  if (!m->face_count || !cluster) return;
  mco_topology t;
  CHECK(mco_topology_build(m, &t) == MCO_OK);
  /* the ends of every boundary edge of a cluster, keyed (cluster, vertex) */
  size_t count = 0;
  uint64_t *keys = (uint64_t *)malloc(sizeof(uint64_t) * 6 * (size_t)m->face_count);
  CHECK(keys != NULL);
  for (size_t h = 0; keys && h < 3 * (size_t)m->face_count; ++h) {
    uint32_t c = cluster[h / 3], o = t.opposite[h];
    if (c == MCO_NONE || (o != MCO_NONE && cluster[o / 3] == c)) continue;
    uint32_t a = m->indices[h], b = m->indices[h - h % 3 + (h % 3 + 1) % 3];
    keys[count++] = ((uint64_t)c << 32) | a;
    keys[count++] = ((uint64_t)c << 32) | b;
  }
  size_t edges = count / 2;
  if (keys) {
    uint64_t *sorted = (uint64_t *)malloc(sizeof(uint64_t) * (count + 1));
    CHECK(sorted != NULL);
    if (sorted) {
      memcpy(sorted, keys, sizeof(uint64_t) * count);
      qsort(sorted, count, sizeof(uint64_t), mco_compare_u64);
      size_t unique = 0;
      for (size_t i = 0; i < count; ++i)
        if (i == 0 || sorted[i] != sorted[i - 1]) sorted[unique++] = sorted[i];
      uint32_t *parent = (uint32_t *)malloc(sizeof(uint32_t) * (unique + 1));
      CHECK(parent != NULL);
      for (size_t i = 0; parent && i < unique; ++i) parent[i] = (uint32_t)i;
      for (size_t e = 0; parent && e < edges; ++e) {
        uint64_t *x = (uint64_t *)bsearch(&keys[2 * e], sorted, unique, 8, mco_compare_u64),
                 *y = (uint64_t *)bsearch(&keys[2 * e + 1], sorted, unique, 8, mco_compare_u64);
        uint32_t a = mco_uf_find(parent, (uint32_t)(x - sorted)),
                 b = mco_uf_find(parent, (uint32_t)(y - sorted));
        if (a != b) parent[a > b ? a : b] = a < b ? a : b;
      }
      /* pieces per cluster */
      uint32_t *pieces = (uint32_t *)calloc((size_t)n + 1, sizeof(uint32_t));
      CHECK(pieces != NULL);
      for (size_t i = 0; parent && pieces && i < unique; ++i)
        if (mco_uf_find(parent, (uint32_t)i) == i) pieces[sorted[i] >> 32]++;
      uint32_t wrong = 0;
      for (uint32_t c = 0; pieces && c < n; ++c) wrong += pieces[c] != 1;
      if (wrong) fprintf(stderr, "%s: %u clusters without exactly one outer curve\n", what, wrong);
      CHECK_EQ_U(wrong, 0);
      free(pieces);
      free(parent);
      free(sorted);
    }
  }
  free(keys);
  mco_topology_free(&t);
}

/* the bunny at the sizes the issue names */
static void test_bunny_sizes(void) {
  mco_mesh m;
  if (!read_data_mesh(data_dir, "bunny", &m)) return;
  static const uint32_t sizes[] = {100, 2000, 10000};
  for (int i = 0; i < 3; ++i) {
    mco_coarsen_options o;
    memset(&o, 0, sizeof o);
    o.n = sizes[i];
    o.keep_clusters = 1;
    mco_mesh out;
    mco_coarsen_report rep;
    mco_result r = mco_coarsen(&m, &o, &out, &rep);
    char what[64];
    snprintf(what, sizeof what, "bunny at %u", sizes[i]);
    printf("  %s: %s\n", what, mco_result_string(r));
    CHECK(r == MCO_OK);
    if (r == MCO_OK) check_output(what, &out, sizes[i], &rep);
    if (r == MCO_OK) check_one_outer_curve(what, &rep, sizes[i]);
    mco_mesh_free(&out);
    mco_coarsen_report_free(&rep);
  }
  /* mco_coarsen_consume: the same mesh, the input freed (left empty) */
  mco_mesh copy, a, b;
  CHECK(mco_mesh_alloc(&copy, m.vertex_count, m.face_count) == MCO_OK);
  memcpy(copy.positions, m.positions, 24 * (size_t)m.vertex_count);
  memcpy(copy.indices, m.indices, 12 * (size_t)m.face_count);
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = 500;
  CHECK(mco_coarsen(&m, &o, &a, NULL) == MCO_OK);
  CHECK(mco_coarsen_consume(&copy, &o, &b, NULL) == MCO_OK);
  CHECK(copy.positions == NULL && copy.indices == NULL && copy.face_count == 0);
  CHECK(same_mesh(&a, &b));
  mco_mesh_free(&a);
  mco_mesh_free(&b);
  mco_mesh_free(&m);
}

/* Topology kept where the resolution allows: on the
   closed manifold meshes at n = 80 (eight and rotor at 80 and 200 too), the
   output has the cleaned input's genus and component count, component by
   component in sum, and no change is reported. */
static void test_topology_kept(void) {
  static const struct {
    const char *name;
    uint32_t n;
  } cases[] = {{"igea", 80},    {"nefertiti", 80}, {"armadillo_26k", 80},
               {"fandisk", 80}, {"eight", 80},     {"eight", 200},
               {"rotor", 80},   {"rotor", 200},    {"bunny_lowpoly", 80}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    mco_mesh m;
    if (!read_data_mesh(data_dir, cases[i].name, &m)) continue;
    mco_coarsen_options o;
    memset(&o, 0, sizeof o);
    o.n = cases[i].n;
    mco_mesh out;
    mco_coarsen_report rep;
    mco_result r = mco_coarsen(&m, &o, &out, &rep);
    CHECK(r == MCO_OK);
    if (r == MCO_OK) {
      int64_t genus_in = 0, genus_out = 0;
      for (uint32_t c = 0; c < rep.clean.component_count; ++c) {
        genus_in += rep.clean.components[c].genus;
        CHECK_EQ_U(rep.clean.components[c].boundary_loops, 0); /* the meshes are closed */
      }
      mco_component *comps = NULL;
      uint32_t count = 0;
      CHECK(mco_mesh_components(&out, &comps, &count) == MCO_OK);
      for (uint32_t c = 0; c < count; ++c) {
        genus_out += comps[c].genus;
        CHECK_EQ_U(comps[c].boundary_loops, 0);
      }
      printf("  %-14s n=%-4u genus %lld -> %lld, components %u -> %u\n", cases[i].name, cases[i].n,
             (long long)genus_in, (long long)genus_out, rep.clean.component_count, count);
      CHECK(genus_out == genus_in);
      CHECK_EQ_U(count, rep.clean.component_count);
      CHECK_EQ_U(rep.handles_cut, 0);
      CHECK_EQ_U(rep.components_dropped, 0);
      check_output(cases[i].name, &out, cases[i].n, &rep);
      free(comps);
    }
    mco_mesh_free(&out);
    mco_coarsen_report_free(&rep);
    mco_mesh_free(&m);
  }
}

/* The genus of the output (all components). */
static int64_t output_genus(const mco_mesh *out) {
  mco_component *comps = NULL;
  uint32_t count = 0;
  int64_t genus = 0;
  CHECK(mco_mesh_components(out, &comps, &count) == MCO_OK);
  for (uint32_t c = 0; c < count; ++c) genus += comps[c].genus;
  free(comps);
  return genus;
}

/* With --min-handle 0, every closed one-component mesh of genus 11 at most
   keeps its genus at n = 80; cheese (genus 133) keeps 90% of its handles
   at 5% with it, and all of them at 20% with the default. */
static void test_topology_min_handle(void) {
  static const char *const names[] = {
      "armadillo_26k", "blobby_3cc", "bunny",     "bunny_lowpoly", "eight", "fandisk",
      "hinge_cad",     "igea",       "nefertiti", "pig_stl",       "rotor", "suzanne_lowpoly"};
  int tried = 0;
  for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
    mco_mesh m;
    if (!read_data_mesh(data_dir, names[i], &m)) continue;
    mco_mesh cleaned;
    mco_clean_report cr;
    CHECK(mco_clean(&m, NULL, &cleaned, &cr) == MCO_OK);
    int eligible = cr.component_count == 1 && cr.components[0].boundary_loops == 0 &&
                   cr.components[0].genus <= 11;
    int64_t genus_in = cr.component_count ? cr.components[0].genus : 0;
    mco_clean_report_free(&cr);
    mco_mesh_free(&cleaned);
    if (eligible) {
      mco_coarsen_options o;
      memset(&o, 0, sizeof o);
      o.n = 80;
      o.min_handle = -1;
      mco_mesh out;
      mco_coarsen_report rep;
      mco_result r = mco_coarsen(&m, &o, &out, &rep);
      CHECK(r == MCO_OK);
      if (r == MCO_OK) {
        int64_t genus_out = output_genus(&out);
        printf("  %-14s n=80 --min-handle 0: genus %lld -> %lld\n", names[i], (long long)genus_in,
               (long long)genus_out);
        CHECK_EQ_I(genus_out, genus_in);
        CHECK_EQ_U(rep.handles_cut_before, 0);
        check_output(names[i], &out, 80, &rep);
        mco_mesh_free(&out);
      }
      mco_coarsen_report_free(&rep);
      ++tried;
    }
    mco_mesh_free(&m);
  }
  CHECK(tried >= 8); /* the closed meshes of DATA_DIR/meshes */
  mco_mesh cheese;
  if (!read_data_mesh(data_dir, "cheese", &cheese)) return;
  static const struct {
    double share, min_handle;
    int64_t at_least;
  } cases[] = {{0.05, -1, 120}, {0.2, 0, 133}};
  for (int i = 0; i < 2; ++i) {
    mco_coarsen_options o;
    memset(&o, 0, sizeof o);
    o.share = cases[i].share;
    o.min_handle = cases[i].min_handle;
    mco_mesh out;
    mco_coarsen_report rep;
    mco_result r = mco_coarsen(&cheese, &o, &out, &rep);
    CHECK(r == MCO_OK);
    if (r == MCO_OK) {
      int64_t genus_out = output_genus(&out);
      printf("  cheese at %g%% --min-handle %g: genus 133 -> %lld\n", 100 * cases[i].share,
             cases[i].min_handle < 0 ? 0
             : cases[i].min_handle   ? cases[i].min_handle
                                     : 1,
             (long long)genus_out);
      CHECK(genus_out >= cases[i].at_least);
      check_output("cheese", &out, rep.n, &rep);
      mco_mesh_free(&out);
    }
    mco_coarsen_report_free(&rep);
  }
  mco_mesh_free(&cheese);
}

/* The cuts of thin handles: with --min-handle 3 (disks of perimeter 3 D,
   which close around loops up to about 3 D / pi), a torus whose tube is
   0.8 D around has it cut once (the scan finds rings all along the tube;
   any two of them would cut it in pieces), so the output is one sphere; a
   thick torus keeps its handle, and so does the thin one with every
   handle kept. */
static void test_handle_cuts(void) {
  static const struct {
    double r, min_handle;
    uint32_t nu, nv, cut;
    int64_t genus;
  } cases[] = {{0.04, 3, 1600, 12, 1, 0}, {0.35, 3, 64, 24, 0, 1}, {0.04, -1, 1600, 12, 0, 1}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    mco_mesh m, out;
    make_torus_tube(1, cases[i].r, cases[i].nu, cases[i].nv, &m);
    mco_coarsen_options o;
    memset(&o, 0, sizeof o);
    o.n = 20;
    o.min_handle = cases[i].min_handle;
    mco_coarsen_report rep;
    mco_result r = mco_coarsen(&m, &o, &out, &rep);
    CHECK(r == MCO_OK);
    if (r == MCO_OK) {
      mco_component *comps = NULL;
      uint32_t count = 0;
      CHECK(mco_mesh_components(&out, &comps, &count) == MCO_OK);
      printf("  torus r=%g at 20: %u rings cut, %u components, genus %lld\n", cases[i].r,
             rep.handles_cut_before, count, count ? (long long)comps[0].genus : -1LL);
      CHECK_EQ_U(rep.handles_cut_before, cases[i].cut);
      CHECK_EQ_U(count, 1);
      if (count == 1) CHECK_EQ_I(comps[0].genus, cases[i].genus);
      free(comps);
      check_output("torus", &out, 20, &rep);
      mco_mesh_free(&out);
    }
    mco_coarsen_report_free(&rep);
    mco_mesh_free(&m);
  }
}

/* the dragon at 20,000 (the benchmark's largest case) */
static void test_dragon(void) {
  mco_mesh m;
  if (!read_data_mesh(data_dir, "dragon", &m)) return;
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = 20000;
  mco_mesh out;
  mco_coarsen_report rep;
  mco_result r = mco_coarsen(&m, &o, &out, &rep);
  printf("  dragon at 20000: %s, %u handles cut, %u thin parts cut off\n", mco_result_string(r),
         rep.handles_cut, rep.necks_cut);
  CHECK(r == MCO_OK);
  if (r == MCO_OK) check_output("dragon at 20000", &out, 20000, &rep);
  mco_mesh_free(&out);
  mco_coarsen_report_free(&rep);
  mco_mesh_free(&m);
}

/* The largest ratios to D met by the map's checks, over every case (printed
   at the end). */
static double face_vertex_worst_face, face_vertex_worst_pool;

/* Measured over the cases below: an input face's centroid lies up to
   2.12 D from its vertex, the area-weighted centroid of a vertex's faces up
   to 1.18 D (both on spider_dirty at 300, whose faces are larger than the
   clusters; 1.42 D and 0.71 D on the others). The bounds leave about 65%
   more. */
#define FACE_VERTEX_FACE_BOUND 3.5
#define FACE_VERTEX_POOL_BOUND 2.0

/* A triangle by its corners' positions, sorted, and its face. */
typedef struct corner_key {
  double p[9];
  uint32_t face;
} corner_key;

static corner_key corner_key_of(const mco_mesh *m, uint32_t f) {
  corner_key k;
  const uint32_t *t = m->indices + 3 * (size_t)f;
  for (int c = 0; c < 3; ++c) memcpy(k.p + 3 * c, m->positions + 3 * (size_t)t[c], 24);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2 - i; ++j) {
      double *a = k.p + 3 * j, *b = a + 3, x;
      int swap = a[0] != b[0] ? a[0] > b[0] : a[1] != b[1] ? a[1] > b[1] : a[2] > b[2];
      for (int c = 0; swap && c < 3; ++c) x = a[c], a[c] = b[c], b[c] = x;
    }
  k.face = f;
  return k;
}

static int compare_corner_keys(const void *a, const void *b) {
  const corner_key *x = (const corner_key *)a, *y = (const corner_key *)b;
  for (int i = 0; i < 9; ++i)
    if (x->p[i] != y->p[i]) return x->p[i] < y->p[i] ? -1 : 1;
  return 0;
}

static int compare_u32_quads(const void *a, const void *b) {
  const uint32_t *x = (const uint32_t *)a, *y = (const uint32_t *)b;
  for (int k = 0; k < 4; ++k)
    if (x[k] != y[k]) return x[k] < y[k] ? -1 : 1;
  return 0;
}

/* mco_coarsen with keep_face_vertex: the same bytes as without it; one
   value per input face, each an output vertex or none; none exactly where
   the clean-up dropped the face (degenerate) or its component was dropped
   (counted against the report's figures); repeats of a face map like it;
   a face that refinement left whole maps to its own cluster; every output
   vertex of a cluster has a face unless its cluster holds only caps and
   lesser pieces of split faces; each face near its vertex, and each vertex
   near the area-weighted centroid of its faces; mco_coarsen_consume gives
   the same map. */
static void check_face_vertex(const char *what, const mco_mesh *m,
                              const mco_coarsen_options *given) {
  mco_coarsen_options o = *given;
  mco_mesh plain, out;
  mco_coarsen_report rp, rep;
  o.keep_face_vertex = 0;
  mco_result r0 = mco_coarsen(m, &o, &plain, &rp);
  CHECK(r0 == MCO_OK);
  CHECK(rp.face_vertex == NULL && rp.face_vertex_count == 0);
  o.keep_face_vertex = 1;
  o.keep_clusters = 1; /* for the vertices without a face, below */
  mco_result r = mco_coarsen(m, &o, &out, &rep);
  CHECK(r == MCO_OK);
  if (r != MCO_OK || r0 != MCO_OK) {
    mco_mesh_free(&plain);
    mco_mesh_free(&out);
    mco_coarsen_report_free(&rp);
    mco_coarsen_report_free(&rep);
    return;
  }
  CHECK(same_mesh(&plain, &out));
  const uint32_t n = rep.n, F = m->face_count;
  CHECK_EQ_U(n, out.vertex_count);
  CHECK(rep.face_vertex != NULL);
  CHECK_EQ_U(rep.face_vertex_count, F);
  /* the faces with none: those the clean-up or the budget dropped */
  mco_mesh cleaned;
  mco_clean_report cr;
  mco_topology t;
  uint32_t *clean_face = (uint32_t *)malloc(sizeof(uint32_t) * ((size_t)F + 1));
  CHECK(mco_clean_topology(m, &o.clean, &cleaned, &cr, &t, clean_face) == MCO_OK);
  uint8_t *dropped = (uint8_t *)calloc((size_t)t.component_count + 1, 1);
  uint64_t dropped_faces = 0; /* of the cleaned mesh */
  for (uint32_t i = 0; i < rep.dropped_count; ++i) {
    dropped[rep.dropped[i]] = 1;
    dropped_faces += rep.clean.components[rep.dropped[i]].faces;
  }
  uint64_t none = 0, none_expected = 0, out_of_range = 0, wrong_none = 0;
  for (uint32_t f = 0; f < F; ++f) {
    uint32_t v = rep.face_vertex[f], c = clean_face[f];
    int expected = c == MCO_NONE || dropped[t.face_component[c]];
    none += v == 0xffffffffu;
    none_expected += expected;
    out_of_range += v != 0xffffffffu && v >= n;
    /* a component the collapse stage dropped may take faces too */
    wrong_none += v == 0xffffffffu && !expected && rep.components_dropped == rep.dropped_count;
  }
  CHECK_EQ_U(out_of_range, 0);
  CHECK_EQ_U(wrong_none, 0);
  if (rep.components_dropped == rep.dropped_count) CHECK_EQ_U(none, none_expected);
  CHECK(none >= none_expected);
  /* against the report's counts: the degenerate faces, the faces of the
     dropped components and their repeats */
  CHECK(none >= rep.clean.degenerate_faces + dropped_faces);
  if (rep.components_dropped == rep.dropped_count)
    CHECK(none <= rep.clean.degenerate_faces + dropped_faces + rep.clean.duplicate_faces);
  if (rep.dropped_count == 0 && rep.components_dropped == 0)
    CHECK_EQ_U(none, rep.clean.degenerate_faces);
  /* repeats (the same vertex set) map alike */
  uint32_t *keys = (uint32_t *)malloc(16 * ((size_t)F + 1));
  for (uint32_t f = 0; f < F; ++f) {
    uint32_t a = m->indices[3 * (size_t)f], b = m->indices[3 * (size_t)f + 1],
             c = m->indices[3 * (size_t)f + 2], x;
    if (a > b) x = a, a = b, b = x;
    if (b > c) x = b, b = c, c = x;
    if (a > b) x = a, a = b, b = x;
    keys[4 * (size_t)f] = a, keys[4 * (size_t)f + 1] = b, keys[4 * (size_t)f + 2] = c,
             keys[4 * (size_t)f + 3] = f;
  }
  qsort(keys, F, 16, compare_u32_quads);
  uint32_t repeats = 0, unlike = 0;
  for (uint32_t i = 1; i < F; ++i)
    if (memcmp(keys + 4 * (size_t)i, keys + 4 * (size_t)(i - 1), 12) == 0 &&
        keys[4 * (size_t)i] != keys[4 * (size_t)i + 1] &&
        keys[4 * (size_t)i + 1] != keys[4 * (size_t)i + 2]) {
      ++repeats;
      unlike +=
          rep.face_vertex[keys[4 * (size_t)i + 3]] != rep.face_vertex[keys[4 * (size_t)i - 1]];
    }
  CHECK_EQ_U(unlike, 0);
  free(keys);
  /* every vertex of a cluster has a face: only edge splits and cuts of the
     coarse mesh make vertices without */
  uint32_t *faces = (uint32_t *)calloc((size_t)n + 1, sizeof(uint32_t));
  double *pool = (double *)calloc(4 * (size_t)n + 1, sizeof(double));
  double D = mco_cluster_diameter(rep.clean.result.area, n), worst = 0;
  for (uint32_t f = 0; f < F; ++f) {
    uint32_t v = rep.face_vertex[f];
    if (v >= n) continue;
    const uint32_t *x = m->indices + 3 * (size_t)f;
    const double *a = m->positions + 3 * (size_t)x[0], *b = m->positions + 3 * (size_t)x[1],
                 *c = m->positions + 3 * (size_t)x[2], *p = out.positions + 3 * (size_t)v;
    double centroid[3], d2 = 0, area = mco_triangle_area(a, b, c);
    for (int k = 0; k < 3; ++k) {
      centroid[k] = (a[k] + b[k] + c[k]) / 3;
      d2 += (centroid[k] - p[k]) * (centroid[k] - p[k]);
      pool[4 * (size_t)v + (size_t)k] += area * centroid[k];
    }
    pool[4 * (size_t)v + 3] += area;
    faces[v]++;
    if (sqrt(d2) / D > worst) worst = sqrt(d2) / D;
  }
  uint32_t without = 0;
  double worst_pool = 0;
  for (uint32_t v = 0; v < n; ++v) {
    without += faces[v] == 0;
    if (!(pool[4 * (size_t)v + 3] > 0)) continue;
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      double x = pool[4 * (size_t)v + (size_t)k] / pool[4 * (size_t)v + 3] -
                 out.positions[3 * (size_t)v + (size_t)k];
      d2 += x * x;
    }
    if (sqrt(d2) / D > worst_pool) worst_pool = sqrt(d2) / D;
  }
  /* the faces that refinement left whole (the same corners in the
     clustered mesh): each maps exactly to its own cluster */
  corner_key *ck = (corner_key *)malloc(sizeof(corner_key) * ((size_t)F + 1));
  for (uint32_t f = 0; f < F; ++f) ck[f] = corner_key_of(m, f);
  qsort(ck, F, sizeof(corner_key), compare_corner_keys);
  uint32_t whole_faces = 0, whole_wrong = 0;
  for (uint32_t g = 0; g < rep.clusters.face_count; ++g) {
    corner_key k = corner_key_of(&rep.clusters, g);
    const corner_key *at =
        (const corner_key *)bsearch(&k, ck, F, sizeof(corner_key), compare_corner_keys);
    if (!at) continue;
    ++whole_faces;
    whole_wrong += rep.face_vertex[at->face] != rep.face_cluster[g];
  }
  free(ck);
  CHECK_EQ_U(whole_wrong, 0);
  /* vertices of clusters: none without a face unless each face of its
     cluster is a cap (off the input surface) or a piece of an input face
     that refinement split (which maps to its largest piece's cluster, where
     the piece is not the largest); the others were made by the collapse
     stage and hold no face of the refined mesh either */
  uint32_t minor = 0, empty = 0, whole = 0;
  for (uint32_t v = 0; v < n; ++v) {
    if (faces[v]) continue;
    uint32_t held = 0;
    for (uint32_t g = 0; g < rep.clusters.face_count; ++g) {
      if (rep.face_cluster[g] != v) continue;
      ++held;
      double p[3], q[3], nearest = INFINITY, piece = 0;
      uint32_t at = 0;
      mco_face_centroid(&rep.clusters, g, p);
      for (uint32_t f = 0; f < F; ++f) {
        const uint32_t *x = m->indices + 3 * (size_t)f;
        double d2 = mco_triangle_closest(p, m->positions + 3 * (size_t)x[0],
                                         m->positions + 3 * (size_t)x[1],
                                         m->positions + 3 * (size_t)x[2], q);
        if (d2 < nearest) nearest = d2, at = f;
      }
      const uint32_t *x = m->indices + 3 * (size_t)at, *y = rep.clusters.indices + 3 * (size_t)g;
      piece = mco_triangle_area(rep.clusters.positions + 3 * (size_t)y[0],
                                rep.clusters.positions + 3 * (size_t)y[1],
                                rep.clusters.positions + 3 * (size_t)y[2]);
      double a = mco_triangle_area(m->positions + 3 * (size_t)x[0], m->positions + 3 * (size_t)x[1],
                                   m->positions + 3 * (size_t)x[2]);
      whole += sqrt(nearest) <= 1e-6 * D && !(piece < a * (1 - 1e-9));
    }
    minor += held > 0;
    empty += held == 0;
  }
  uint32_t made = rep.edge_splits + 3 * (rep.necks_cut + rep.handles_cut_coarse) +
                  rep.holes_closed_coarse + rep.holes_opened_coarse;
  CHECK_EQ_U(whole, 0);
  CHECK(empty <= made);
  printf(
      "  %-26s n=%-5u %u faces (%u whole), %llu none (%u degenerate, %llu dropped, %u repeats), %u "
      "vertices "
      "without a face (%u of pieces, %u made), face %.2f D, pool %.2f D\n",
      what, n, F, whole_faces, (unsigned long long)none, rep.clean.degenerate_faces,
      (unsigned long long)dropped_faces, repeats, without, minor, empty, worst, worst_pool);
  CHECK(worst <= FACE_VERTEX_FACE_BOUND);
  CHECK(worst_pool <= FACE_VERTEX_POOL_BOUND);
  if (worst > face_vertex_worst_face) face_vertex_worst_face = worst;
  if (worst_pool > face_vertex_worst_pool) face_vertex_worst_pool = worst_pool;
  /* mco_coarsen_consume: the same map */
  mco_mesh copy, again;
  mco_coarsen_report ra;
  CHECK(mco_mesh_alloc(&copy, m->vertex_count, F) == MCO_OK);
  memcpy(copy.positions, m->positions, 24 * (size_t)m->vertex_count);
  memcpy(copy.indices, m->indices, 12 * (size_t)F);
  CHECK(mco_coarsen_consume(&copy, &o, &again, &ra) == MCO_OK);
  CHECK(same_mesh(&again, &out));
  CHECK(ra.face_vertex_count == F && memcmp(ra.face_vertex, rep.face_vertex, 4 * (size_t)F) == 0);
  mco_coarsen_report_free(&ra);
  mco_mesh_free(&again);
  free(faces);
  free(pool);
  free(dropped);
  free(clean_face);
  mco_topology_free(&t);
  mco_clean_report_free(&cr);
  mco_mesh_free(&cleaned);
  mco_mesh_free(&plain);
  mco_mesh_free(&out);
  mco_coarsen_report_free(&rp);
  mco_coarsen_report_free(&rep);
}

/* A unit sphere (an icosphere of 5,120 faces) and, far from it, a sphere
   of a hundredth of its radius: at a small n the little one has no budget
   and is dropped. */
static void sphere_and_speck(mco_mesh *m) {
  mco_mesh big = make_icosphere(4, 1), small = make_icosphere(1, 0.01);
  CHECK(mco_mesh_alloc(m, big.vertex_count + small.vertex_count,
                       big.face_count + small.face_count) == MCO_OK);
  memcpy(m->positions, big.positions, 24 * (size_t)big.vertex_count);
  for (uint32_t v = 0; v < small.vertex_count; ++v)
    for (int k = 0; k < 3; ++k)
      m->positions[3 * ((size_t)big.vertex_count + v) + (size_t)k] =
          small.positions[3 * (size_t)v + (size_t)k] + (k == 0 ? 5 : 0);
  memcpy(m->indices, big.indices, 12 * (size_t)big.face_count);
  for (uint32_t i = 0; i < 3 * small.face_count; ++i)
    m->indices[3 * (size_t)big.face_count + i] = small.indices[i] + big.vertex_count;
  mco_mesh_free(&big);
  mco_mesh_free(&small);
}

/* A sphere (an icosphere of 1,280 faces) made dirty: every 7th face
   repeated (reversed or turned), some faces degenerate, and every 11th
   face also as a copy on copies of its vertices (welded back onto them);
   source[f] is the sphere's face that face f is (MCO_NONE: degenerate). */
static void dirty_sphere(mco_mesh *m, uint32_t *source) {
  mco_mesh s = make_icosphere(3, 1);
  uint32_t F = s.face_count, V = s.vertex_count, repeats = 0, copies = 0;
  for (uint32_t f = 0; f < F; ++f) repeats += f % 7 == 0, copies += f % 11 == 0;
  uint32_t degenerate = 12;
  CHECK(mco_mesh_alloc(m, V + 3 * copies, F + repeats + copies + degenerate) == MCO_OK);
  memcpy(m->positions, s.positions, 24 * (size_t)V);
  memcpy(m->indices, s.indices, 12 * (size_t)F);
  uint32_t nf = F, nv = V;
  for (uint32_t f = 0; f < F; ++f) source[f] = f;
  for (uint32_t f = 0; f < F; f += 7, ++nf) {
    const uint32_t *t = s.indices + 3 * (size_t)f;
    uint32_t *u = m->indices + 3 * (size_t)nf;
    if (f % 2)
      u[0] = t[0], u[1] = t[2], u[2] = t[1];
    else
      u[0] = t[1], u[1] = t[2], u[2] = t[0];
    source[nf] = f;
  }
  for (uint32_t f = 0; f < F; f += 11, ++nf) {
    for (int k = 0; k < 3; ++k) {
      memcpy(m->positions + 3 * (size_t)nv,
             s.positions + 3 * (size_t)s.indices[3 * (size_t)f + (size_t)k], 24);
      m->indices[3 * (size_t)nf + (size_t)k] = nv++;
    }
    source[nf] = f;
  }
  for (uint32_t i = 0; i < degenerate; ++i, ++nf) {
    uint32_t *u = m->indices + 3 * (size_t)nf;
    u[0] = u[1] = s.indices[9 * (size_t)i], u[2] = s.indices[9 * (size_t)i + 1];
    source[nf] = MCO_NONE;
  }
  /* the faces mixed: a repeat may come before its first face */
  for (uint32_t i = 0; i < 40; ++i) {
    uint32_t a = (i * 97) % nf, b = nf - 1 - (i * 31) % 200, x;
    for (int k = 0; k < 3; ++k)
      x = m->indices[3 * (size_t)a + (size_t)k],
      m->indices[3 * (size_t)a + (size_t)k] = m->indices[3 * (size_t)b + (size_t)k],
      m->indices[3 * (size_t)b + (size_t)k] = x;
    x = source[a], source[a] = source[b], source[b] = x;
  }
  mco_mesh_free(&s);
}

static void test_face_vertex(void) {
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  mco_mesh m;
  mco_demo_options d = {60, 0};
  CHECK(mco_demo_mesh(&d, &m) == MCO_OK);
  o.n = 400;
  check_face_vertex("demo at 400", &m, &o);
  o.n = 12; /* handles cut before clustering */
  check_face_vertex("demo at 12", &m, &o);
  mco_mesh_free(&m);
  static const struct {
    const char *name;
    uint32_t n;
    double min_handle;
  } cases[] = {{"bunny", 1000, 0},       {"bunny", 20, 0},       {"spider_dirty", 300, 0},
               {"spider_dirty", 40, 0},  {"blobby_3cc", 150, 0}, {"blobby_3cc", 9, 0},
               {"eight", 30, -1},        {"eight", 6, 0},        {"rotor", 8, 0},
               {"suzanne_lowpoly", 3, 0}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    if (!read_data_mesh(data_dir, cases[i].name, &m)) continue;
    char what[64];
    snprintf(what, sizeof what, "%s at %u", cases[i].name, cases[i].n);
    o.n = cases[i].n;
    o.min_handle = cases[i].min_handle;
    check_face_vertex(what, &m, &o);
    mco_mesh_free(&m);
  }
  /* repeats map like the face they repeat, degenerate faces to none */
  static uint32_t source[4096], first[4096];
  dirty_sphere(&m, source);
  o.n = 50;
  o.min_handle = 0;
  check_face_vertex("dirty sphere at 50", &m, &o);
  {
    mco_mesh out;
    mco_coarsen_report rep;
    o.keep_face_vertex = 1;
    CHECK(mco_coarsen(&m, &o, &out, &rep) == MCO_OK);
    uint32_t unlike = 0, none = 0;
    for (uint32_t f = 0; f < m.face_count; ++f) first[f] = MCO_NONE;
    for (uint32_t f = 0; f < m.face_count; ++f)
      if (source[f] != MCO_NONE && first[source[f]] == MCO_NONE) first[source[f]] = f;
    for (uint32_t f = 0; f < m.face_count && rep.face_vertex; ++f) {
      none += rep.face_vertex[f] == 0xffffffffu;
      unlike += source[f] != MCO_NONE && rep.face_vertex[f] != rep.face_vertex[first[source[f]]];
      if (source[f] == MCO_NONE) CHECK_EQ_U(rep.face_vertex[f], 0xffffffffu);
    }
    CHECK_EQ_U(none, 12);
    CHECK_EQ_U(unlike, 0);
    CHECK_EQ_U(rep.clean.degenerate_faces, 12);
    CHECK(rep.clean.duplicate_faces > 0 && rep.clean.welded_vertices > 0);
    o.keep_face_vertex = 0;
    mco_mesh_free(&out);
    mco_coarsen_report_free(&rep);
  }
  mco_mesh_free(&m);
  sphere_and_speck(&m);
  o.n = 5;
  check_face_vertex("sphere and speck at 5", &m, &o);
  mco_mesh_free(&m);
  /* a torus thinner than the clusters: a ring cut out, its faces mapped
     like their neighbours' */
  make_torus_tube(1, 0.04, 1600, 12, &m);
  o.n = 60;
  o.min_handle = 3;
  check_face_vertex("thin torus at 60", &m, &o);
  mco_mesh_free(&m);
  printf("  largest: face %.2f D (bound %.2f), pool %.2f D (bound %.2f)\n", face_vertex_worst_face,
         FACE_VERTEX_FACE_BOUND, face_vertex_worst_pool, FACE_VERTEX_POOL_BOUND);
}

/* Sharp edges on a cube: its 8 corners are found and are vertices of the
   output, which is far closer to the cube than without them (its edges
   cut across otherwise), at exactly n, valid, with good triangles. */
static void test_sharp_edges(void) {
  mco_mesh m = make_box(24);
  const uint32_t n = 200;
  double hausdorff[2] = {0, 0};
  for (int sharp = 0; sharp < 2; ++sharp) {
    mco_coarsen_options o;
    memset(&o, 0, sizeof o);
    o.n = n;
    o.sharp_angle = sharp ? 0 : -1; /* the default, or none */
    mco_mesh out;
    mco_coarsen_report rep;
    CHECK(mco_coarsen(&m, &o, &out, &rep) == MCO_OK);
    check_output(sharp ? "cube" : "cube, no sharp edges", &out, n, &rep);
    shape s = shape_of(&out);
    CHECK(s.components == 1 && s.genus == 0 && s.loops == 0 && s.volume > 0);
    mco_compare_result c;
    CHECK(mco_compare(&m, &out, 200000, 1, &c) == MCO_OK);
    hausdorff[sharp] = c.hausdorff_pct;
    uint32_t corners = 0;
    for (uint32_t v = 0; v < out.vertex_count; ++v) {
      const double *x = out.positions + 3 * (size_t)v;
      corners += fabs(fabs(x[0]) - 1) < 1e-12 && fabs(fabs(x[1]) - 1) < 1e-12 &&
                 fabs(fabs(x[2]) - 1) < 1e-12;
    }
    printf(
        "  cube at %u, sharp %s: %llu sharp edges, %u corners, %u + %u vertices on them, "
        "%u output vertices at the cube's corners, Hausdorff %.4f%%, Q %.3f\n",
        n, sharp ? "on" : "off", (unsigned long long)rep.sharp_edges, rep.sharp_corners,
        rep.vertices_on_corners, rep.vertices_on_sharp_edges, corners, c.hausdorff_pct, c.q_mean);
    if (sharp) {
      CHECK(rep.sharp_angle == MCO_DEFAULT_SHARP_ANGLE);
      CHECK_EQ_U(rep.sharp_edges, 12 * 24);
      CHECK_EQ_U(rep.sharp_corners, 8);
      CHECK_EQ_U(rep.vertices_on_corners, 8);
      CHECK_EQ_U(corners, 8);
      CHECK(c.q_mean >= 0.8);
    } else {
      CHECK(rep.sharp_angle == 0 && rep.sharp_edges == 0);
    }
    mco_mesh_free(&out);
    mco_coarsen_report_free(&rep);
  }
  CHECK(hausdorff[1] < 0.5 * hausdorff[0]);
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = n;
  o.sharp_angle = 181;
  mco_mesh out;
  mco_coarsen_report rep;
  CHECK(mco_coarsen(&m, &o, &out, &rep) == MCO_ERROR_INVALID_ARGUMENT);
  mco_coarsen_report_free(&rep);
  mco_mesh_free(&m);
}

/* Mean edge length of the triangles whose centroid has |x| in [lo, hi). */
static double mean_edge_where(const mco_mesh *m, double lo, double hi) {
  double total = 0;
  uint32_t count = 0;
  for (uint32_t f = 0; f < m->face_count; ++f) {
    const uint32_t *t = m->indices + 3 * (size_t)f;
    double x = fabs(m->positions[3 * (size_t)t[0]] + m->positions[3 * (size_t)t[1]] +
                    m->positions[3 * (size_t)t[2]]) /
               3;
    if (x < lo || x >= hi) continue;
    for (int k = 0; k < 3; ++k) {
      const double *a = m->positions + 3 * (size_t)t[k],
                   *b = m->positions + 3 * (size_t)t[(k + 1) % 3];
      total += sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                    (a[2] - b[2]) * (a[2] - b[2]));
    }
    count += 3;
  }
  return count ? total / count : 0;
}

/* --adapt on an ellipsoid of semi-axes 4, 1, 1 (curvature 4 at the tips,
   1 and 1/16 at the waist): exactly n vertices and a valid mesh as
   without it; triangles smaller at the tips than at the waist, where the
   uniform mesh's are of one size; and closer to the surface. */
static void test_adapt(void) {
  mco_mesh m = make_icosphere(5, 1);
  for (uint32_t v = 0; v < m.vertex_count; ++v) m.positions[3 * (size_t)v] *= 4;
  const uint32_t n = 500;
  double ratio[2] = {0, 0}, hausdorff[2] = {0, 0};
  for (int adaptive = 0; adaptive < 2; ++adaptive) {
    mco_coarsen_options o;
    memset(&o, 0, sizeof o);
    o.n = n;
    o.adapt = adaptive ? 2 : 0;
    mco_mesh out;
    mco_coarsen_report rep;
    CHECK(mco_coarsen(&m, &o, &out, &rep) == MCO_OK);
    check_output(adaptive ? "ellipsoid, adapt 2" : "ellipsoid", &out, n, &rep);
    CHECK(rep.adapt == (adaptive ? 2 : 1));
    shape s = shape_of(&out);
    CHECK_EQ_U(s.components, 1);
    CHECK(s.genus == 0 && s.loops == 0);
    CHECK(s.volume > 0);
    ratio[adaptive] = mean_edge_where(&out, 0, 1) / mean_edge_where(&out, 3.6, 5);
    mco_compare_result c;
    CHECK(mco_compare(&m, &out, 200000, 1, &c) == MCO_OK);
    hausdorff[adaptive] = c.hausdorff_pct;
    printf("  ellipsoid at %u, adapt %d: waist/tip edge ratio %.3f, Hausdorff %.4f%%, Q %.3f\n", n,
           adaptive ? 2 : 1, ratio[adaptive], c.hausdorff_pct, c.q_mean);
    mco_mesh_free(&out);
    mco_coarsen_report_free(&rep);
  }
  CHECK(ratio[0] > 0.8 && ratio[0] < 1.25);
  CHECK(ratio[1] > 1.4);
  CHECK(hausdorff[1] < 0.8 * hausdorff[0]);
  /* out of range */
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = n;
  mco_mesh out;
  mco_coarsen_report rep;
  o.adapt = 0.5;
  CHECK(mco_coarsen(&m, &o, &out, &rep) == MCO_ERROR_INVALID_ARGUMENT);
  mco_coarsen_report_free(&rep);
  o.adapt = 11;
  CHECK(mco_coarsen(&m, &o, &out, &rep) == MCO_ERROR_INVALID_ARGUMENT);
  mco_coarsen_report_free(&rep);
  mco_mesh_free(&m);
}

/* Coordinates far from unit size (a mesh in the wrong units): the bunny
   scaled by 1e100, 1e300, 1e-200 and 1e-300 coarsens as at its own size
   (exact n, the same measures within rounding), and compare measures each
   pair as at its own size. Scaled by 2^600 and by 2^200 (or 2^-600 and
   2^-200), the pipeline works on both at one scale: the same output but
   for the factor between them. */
static void test_far_scales(void) {
  mco_mesh m, out;
  if (!read_data_mesh(data_dir, "bunny_lowpoly", &m)) return;
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = 100;
  mco_coarsen_report rep;
  CHECK(mco_coarsen(&m, &o, &out, &rep) == MCO_OK);
  mco_compare_result base;
  CHECK(mco_compare(&m, &out, 20000, 1, &base) == MCO_OK);
  mco_coarsen_report_free(&rep);
  const double factors[] = {1e100, 1e300, 1e-200, 1e-300};
  for (int i = 0; i < 4; ++i) {
    mco_mesh s = m, o2;
    size_t values = 3 * (size_t)m.vertex_count;
    s.positions = (double *)malloc(values * sizeof(double));
    for (size_t k = 0; k < values; ++k) s.positions[k] = m.positions[k] * factors[i];
    CHECK(mco_coarsen(&s, &o, &o2, &rep) == MCO_OK);
    CHECK_EQ_U(o2.vertex_count, 100);
    int finite = 1;
    for (size_t k = 0; k < 3 * (size_t)o2.vertex_count; ++k) finite &= isfinite(o2.positions[k]);
    CHECK(finite);
    mco_compare_result c;
    CHECK(mco_compare(&s, &o2, 20000, 1, &c) == MCO_OK);
    printf("  bunny_lowpoly x %g: Q %.4f (%.4f at its size), Hausdorff %.4f%% (%.4f%%)\n",
           factors[i], c.q_mean, base.q_mean, c.hausdorff_pct, base.hausdorff_pct);
    CHECK(fabs(c.q_mean - base.q_mean) < 0.02);
    CHECK(fabs(c.hausdorff_pct - base.hausdorff_pct) < 1);
    CHECK(fabs(c.diagonal / (base.diagonal * factors[i]) - 1) < 1e-9);
    /* the measures of the pair at its own size, scaled back */
    mco_mesh back = o2;
    back.positions = (double *)malloc(3 * (size_t)o2.vertex_count * sizeof(double));
    for (size_t k = 0; k < 3 * (size_t)o2.vertex_count; ++k)
      back.positions[k] = o2.positions[k] / factors[i];
    mco_compare_result d;
    CHECK(mco_compare(&m, &back, 20000, 1, &d) == MCO_OK);
    CHECK(fabs(c.q_mean - d.q_mean) < 1e-6 && fabs(c.hausdorff_pct - d.hausdorff_pct) < 1e-3);
    free(back.positions);
    mco_mesh_free(&o2);
    mco_coarsen_report_free(&rep);
    free(s.positions);
  }
  for (int e = -600; e <= 600; e += 1200) {
    mco_mesh s = m, o2;
    size_t values = 3 * (size_t)m.vertex_count;
    s.positions = (double *)malloc(values * sizeof(double));
    for (size_t k = 0; k < values; ++k) s.positions[k] = ldexp(m.positions[k], e);
    mco_mesh t = m, o3;
    t.positions = (double *)malloc(values * sizeof(double));
    for (size_t k = 0; k < values; ++k) t.positions[k] = ldexp(m.positions[k], e > 0 ? 200 : -200);
    CHECK(mco_coarsen(&s, &o, &o2, &rep) == MCO_OK);
    mco_coarsen_report_free(&rep);
    CHECK(mco_coarsen(&t, &o, &o3, &rep) == MCO_OK);
    mco_coarsen_report_free(&rep);
    /* both worked on at the same scale: the same mesh but for the factor */
    int same = o2.vertex_count == o3.vertex_count && o2.face_count == o3.face_count &&
               !memcmp(o2.indices, o3.indices, 3 * sizeof(uint32_t) * o2.face_count);
    for (size_t k = 0; same && k < 3 * (size_t)o2.vertex_count; ++k)
      same = o2.positions[k] == ldexp(o3.positions[k], e > 0 ? 400 : -400);
    CHECK(same);
    mco_mesh_free(&o2);
    mco_mesh_free(&o3);
    free(s.positions);
    free(t.positions);
  }
  /* a stray unused vertex far away changes nothing: the mesh is not
     shrunk for it (the clean-up drops it) */
  {
    mco_mesh s = m, o2;
    s.vertex_count = m.vertex_count + 1;
    s.positions = (double *)malloc(3 * (size_t)s.vertex_count * sizeof(double));
    memcpy(s.positions, m.positions, 3 * (size_t)m.vertex_count * sizeof(double));
    double *far = s.positions + 3 * (size_t)m.vertex_count;
    far[0] = 1e300, far[1] = far[2] = 0;
    CHECK(mco_coarsen(&s, &o, &o2, &rep) == MCO_OK);
    CHECK(same_mesh(&o2, &out));
    mco_coarsen_report_free(&rep);
    mco_mesh_free(&o2);
    free(s.positions);
  }
  mco_mesh_free(&out);
  mco_mesh_free(&m);
}

/* The progress callback's stages come in the order of the header's list,
   each once in a row, with shares that never go back, from 0 to at most
   1; "adapt" only with --adapt; a cancellation at a stage stops the run
   there, with that stage in the report. */
typedef struct progress_log {
  const char *names[64];
  uint32_t count;
  double last;
  int backwards;
  const char *cancel_at;
} progress_log;

static int log_progress(void *user, const char *stage, double done) {
  progress_log *l = (progress_log *)user;
  if (done < l->last || done < 0 || done > 1) l->backwards = 1;
  l->last = done;
  if ((!l->count || strcmp(l->names[l->count - 1], stage) != 0) && l->count < 64)
    l->names[l->count++] = stage;
  return l->cancel_at && strcmp(stage, l->cancel_at) == 0;
}

static int stages_in_order(const progress_log *l) {
  static const char *const order[] = {"clean", "budget", "refine",   "init",  "minimise",
                                      "adapt", "repair", "collapse", "place", "optimize"};
  int at = -1;
  for (uint32_t i = 0; i < l->count; ++i) {
    int k = 0;
    while (k < 10 && strcmp(order[k], l->names[i]) != 0) ++k;
    if (k == 10 || k <= at) return 0; /* unknown, repeated or out of order */
    at = k;
  }
  return 1;
}

static int logged(const progress_log *l, const char *stage) {
  for (uint32_t i = 0; i < l->count; ++i)
    if (strcmp(l->names[i], stage) == 0) return 1;
  return 0;
}

/* One run of the progress test: stages in order, shares never back,
   adapt only with adapt; then a cancellation at each stage it saw stops
   there, with that stage in the report and no output. */
static void check_progress(const char *what, const mco_mesh *m, uint32_t n, double adapt) {
  progress_log l;
  memset(&l, 0, sizeof l);
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = n;
  o.adapt = adapt;
  o.progress = log_progress;
  o.progress_user = &l;
  mco_mesh out;
  mco_coarsen_report rep;
  CHECK(mco_coarsen(m, &o, &out, &rep) == MCO_OK);
  if (l.backwards || !stages_in_order(&l)) {
    fprintf(stderr, "%s: stages", what);
    for (uint32_t i = 0; i < l.count; ++i) fprintf(stderr, " %s", l.names[i]);
    fprintf(stderr, "%s\n", l.backwards ? " (a share went back)" : "");
  }
  CHECK(!l.backwards);
  CHECK(stages_in_order(&l));
  CHECK(logged(&l, "clean") && logged(&l, "minimise") && logged(&l, "optimize"));
  CHECK(logged(&l, "adapt") == (adapt > 1));
  mco_mesh_free(&out);
  mco_coarsen_report_free(&rep);
  for (uint32_t i = 0; i < l.count; ++i) {
    progress_log c;
    memset(&c, 0, sizeof c);
    c.cancel_at = l.names[i];
    o.progress_user = &c;
    CHECK(mco_coarsen(m, &o, &out, &rep) == MCO_ERROR_CANCELLED);
    CHECK(out.vertex_count == 0 && out.positions == NULL);
    if (!rep.stage || strcmp(rep.stage, l.names[i]) != 0)
      fprintf(stderr, "%s: cancelled at %s, the report says %s\n", what, l.names[i],
              rep.stage ? rep.stage : "(none)");
    CHECK(rep.stage && strcmp(rep.stage, l.names[i]) == 0);
    mco_coarsen_report_free(&rep);
  }
}

static void test_progress(void) {
  mco_mesh m = make_icosphere(4, 1);
  check_progress("icosphere at 300", &m, 300, 0);
  check_progress("icosphere at 300, adapt 2", &m, 300, 2);
  mco_mesh_free(&m);
  /* with repair rounds and collapses, and the rounds after them */
  if (!read_data_mesh(data_dir, "bunny", &m)) return;
  check_progress("bunny at 2000", &m, 2000, 0);
  check_progress("bunny at 2000, adapt 2", &m, 2000, 2);
  mco_mesh_free(&m);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    printf("usage: test_coarsen DATA_DIR [--face-vertex]\n0 passed, 1 failed\n");
    return 1;
  }
  data_dir = argv[1];
  if (argc > 2 && strcmp(argv[2], "--face-vertex") == 0) {
    RUN(test_face_vertex);
    FINISH();
  }
  RUN(test_progress);
  RUN(test_far_scales);
  RUN(test_adapt);
  RUN(test_sharp_edges);
  RUN(test_bunny_sizes);
  RUN(test_topology_kept);
  RUN(test_topology_min_handle);
  RUN(test_handle_cuts);
  RUN(test_face_vertex);
  RUN(test_dragon);
  FINISH();
}
