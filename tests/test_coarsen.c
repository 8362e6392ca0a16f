/*
 * The coarsening as a whole (mco_coarsen, coarsen/coarsen.c) on real and
 * made meshes: the closed meshes at n = 80 (and 200) keep their genus and
 * components, with the default and with every handle kept; cheese keeps its
 * handles; on the bunny every cluster has one outer curve, and
 * mco_coarsen_consume gives the same mesh; a torus thinner than the clusters
 * has its handle cut once, a thick one keeps it; the dragon at 20,000 is
 * valid; coordinates far from unit size give the same mesh scaled; --adapt
 * grades the sizes by the curvature; the sharp edges of a cube are followed;
 * progress reported in order with every stage cancellable; a coordinate
 * that is not finite or an index out of range refused. The output
 * vertex of each input face: test_face_vertex.c.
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

/* bunny_lowpoly, and options for 100 vertices; 0 when the mesh is missing */
static int lowpoly_at_100(mco_mesh *m, mco_coarsen_options *o) {
  memset(o, 0, sizeof *o);
  o->n = 100;
  return read_data_mesh(data_dir, "bunny_lowpoly", m);
}

/* a coordinate that is not finite or an index out of range: refused by the
   clean-up, MCO_ERROR_INVALID_ARGUMENT at stage clean, whatever n */
static void test_invalid_meshes(void) {
  mco_mesh m, out;
  mco_coarsen_options o;
  if (!lowpoly_at_100(&m, &o)) return;
  mco_coarsen_report rep;
  const double bad[] = {NAN, INFINITY, -INFINITY};
  for (int i = 0; i < 4; ++i) {
    uint32_t where = m.vertex_count / 2 + (uint32_t)i, index = m.indices[7];
    double saved = m.positions[3 * (size_t)where + 1];
    if (i < 3)
      m.positions[3 * (size_t)where + 1] = bad[i];
    else
      m.indices[7] = m.vertex_count;
    mco_mesh cleaned;
    CHECK(mco_clean(&m, NULL, &cleaned, NULL) == MCO_ERROR_INVALID_ARGUMENT);
    CHECK(mco_coarsen(&m, &o, &out, &rep) == MCO_ERROR_INVALID_ARGUMENT);
    CHECK(rep.stage && strcmp(rep.stage, "clean") == 0 && !out.positions);
    mco_coarsen_report_free(&rep);
    m.positions[3 * (size_t)where + 1] = saved;
    m.indices[7] = index;
  }
  CHECK(mco_coarsen(&m, &o, &out, &rep) == MCO_OK);
  mco_coarsen_report_free(&rep);
  mco_mesh_free(&out);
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
  mco_coarsen_options o;
  if (!lowpoly_at_100(&m, &o)) return;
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
   each once in a row, with shares that never go back, from 0 to 1 at the
   end; the clustering's share moves inside its stage (its steps report
   their work: the stage is a third of the run); "adapt" only with
   --adapt; a cancellation at a stage stops the run there, with that stage
   in the report. */
typedef struct progress_log {
  const char *names[64];
  uint32_t count;
  double last;
  int backwards;
  uint32_t init_moves; /* reports of "init" above the one before */
  const char *cancel_at;
} progress_log;

static int log_progress(void *user, const char *stage, double done) {
  progress_log *l = (progress_log *)user;
  if (done < l->last || done < 0 || done > 1) l->backwards = 1;
  if (strcmp(stage, "init") == 0 && done > l->last && l->count &&
      strcmp(l->names[l->count - 1], "init") == 0)
    l->init_moves++;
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
  CHECK(l.last == 1.0);
  CHECK(l.init_moves >= 2);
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
    printf("usage: test_coarsen DATA_DIR\n0 passed, 1 failed\n");
    return 1;
  }
  data_dir = argv[1];
  RUN(test_progress);
  RUN(test_invalid_meshes);
  RUN(test_far_scales);
  RUN(test_adapt);
  RUN(test_sharp_edges);
  RUN(test_bunny_sizes);
  RUN(test_topology_kept);
  RUN(test_topology_min_handle);
  RUN(test_handle_cuts);
  RUN(test_dragon);
  FINISH();
}
