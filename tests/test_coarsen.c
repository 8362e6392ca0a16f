/*
 * Tests of the coarsening (mco_coarsen) and of the measures (mco_compare).
 * The sweep (--sweep MESH...): every mesh of DATA_DIR/meshes and the demo mesh
 * at its minimum, 1%, 5%, 20%, 200, 1000 and 3000 vertices (those in
 * range) gives a mesh of exactly n vertices, every one used, without
 * non-manifold edge or vertex, degenerate or duplicate face, consistently
 * oriented, no two vertices at one position (a clean-up flips and welds
 * nothing), no vertex farther from the input than one cluster diameter,
 * with an energy that fell strictly at every pass that moved; no case may
 * fail. The same run twice gives the same bytes; n out of range is
 * MCO_ERROR_RANGE. --out-of-memory: every allocation of a run failed in
 * turn gives MCO_ERROR_OUT_OF_MEMORY (or, where the failure costs nothing,
 * the same bytes). compare: an icosahedron against itself (distance 0,
 * Q = 1), a sphere against a copy scaled by 1.1 (about 10% of the radius),
 * two crossing triangles (one self-intersection). The closed meshes at
 * n = 80 (and 200) keep their genus and components, with the default and
 * with every handle kept; cheese keeps its handles; on the bunny every
 * cluster has one outer curve, and mco_coarsen_consume gives the same
 * mesh; a torus thinner than the clusters has its handle cut once, a
 * thick one keeps it; the dragon at 20,000 is valid.
 */
#include "check.h"
#include "../src/internal.h"

#include <string.h>

static const char *data_dir;
static int successes = 0;

/* The output is what mco_coarsen promises. */
static void check_output(const char *what, const mco_mesh *out, uint32_t n,
                         const mco_coarsen_report *rep) {
  mco_mesh_stats s;
  CHECK(mco_mesh_stats_compute(out, &s) == MCO_OK);
  if (s.vertices != n || s.referenced_vertices != n || s.nonmanifold_edges ||
      s.nonmanifold_vertices || s.degenerate_faces || s.duplicate_faces)
    fprintf(stderr, "%s: V=%u used=%u nmE=%llu nmV=%u deg=%u dup=%u\n", what, s.vertices,
            s.referenced_vertices, (unsigned long long)s.nonmanifold_edges, s.nonmanifold_vertices,
            s.degenerate_faces, s.duplicate_faces);
  CHECK_EQ_U(s.vertices, n);
  CHECK_EQ_U(s.referenced_vertices, n);
  CHECK_EQ_U(s.nonmanifold_edges, 0);
  CHECK_EQ_U(s.nonmanifold_vertices, 0);
  CHECK_EQ_U(s.degenerate_faces, 0);
  CHECK_EQ_U(s.duplicate_faces, 0);
  mco_mesh again;
  mco_clean_report cr;
  CHECK(mco_clean(out, NULL, &again, &cr) == MCO_OK);
  CHECK_EQ_U(cr.flipped_faces, 0);
  CHECK_EQ_U(cr.orientation_cuts, 0);
  CHECK_EQ_U(again.vertex_count, n);
  mco_clean_report_free(&cr);
  mco_mesh_free(&again);
  /* strictly falling energy at every pass that moved (the last may not) */
  for (uint32_t i = 1; i < rep->passes; ++i)
    if (i + 1 < rep->passes || rep->energy_per_pass[i] != rep->energy_per_pass[i - 1])
      CHECK(rep->energy_per_pass[i] < rep->energy_per_pass[i - 1]);
  CHECK(rep->energy_final <= rep->energy_initial);
}

/* 1 when a and b are the same mesh, bit for bit. */
static int same_mesh(const mco_mesh *a, const mco_mesh *b) {
  return a->vertex_count == b->vertex_count && a->face_count == b->face_count &&
         memcmp(a->positions, b->positions, 24 * (size_t)a->vertex_count) == 0 &&
         memcmp(a->indices, b->indices, 12 * (size_t)a->face_count) == 0;
}

/* Reads DATA_DIR/meshes/NAME.ply; a missing mesh fails loudly. */
static int read_mesh(const char *name, mco_mesh *m) {
  char path[1024];
  snprintf(path, sizeof path, "%s/meshes/%s.ply", data_dir, name);
  mco_error e;
  if (mco_read(path, m, &e) == MCO_OK) return 1;
  fprintf(stderr, "*** missing mesh %s ***\n", path);
  CHECK(0);
  return 0;
}

/* No output vertex farther from the input surface than one cluster
   diameter D = 2 sqrt(A / (pi n)) (the input's area shared by the n
   vertices). */
static void check_near_input(const char *what, const mco_mesh *input, const mco_mesh *out,
                             uint32_t n, double area) {
  mco_compare_result c;
  CHECK(mco_compare(input, out, 0, 1, &c) == MCO_OK); /* the vertices only */
  double D = 2 * sqrt(area / (3.14159265358979323846 * n));
  double far = c.hausdorff_mesh_to_reference_pct / 100 * c.diagonal;
  if (!(far <= D)) fprintf(stderr, "%s: a vertex %g from the input, D = %g\n", what, far, D);
  CHECK(far <= D);
}

/* One mesh of the sweep at its minimum, 1%, 5%, 20%, 200, 1000 and 3000
   vertices (those in range): every case valid, none refused. */
static void coarsen_sweep(const char *name, const mco_mesh *m) {
  uint32_t n_min = 0, n_max = 0;
  CHECK(mco_coarsen_range(m, NULL, &n_min, &n_max) == MCO_OK);
  /* out of range: refused, with the range in the report */
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  mco_mesh out;
  mco_coarsen_report rep;
  o.n = n_min - 1;
  CHECK(mco_coarsen(m, &o, &out, &rep) == MCO_ERROR_RANGE);
  CHECK_EQ_U(rep.n_min, n_min);
  mco_coarsen_report_free(&rep);
  o.n = n_max + 1;
  CHECK(mco_coarsen(m, &o, &out, &rep) == MCO_ERROR_RANGE);
  mco_coarsen_report_free(&rep);
  mco_mesh cleaned;
  mco_clean_report cr;
  CHECK(mco_clean(m, NULL, &cleaned, &cr) == MCO_OK);
  uint32_t referenced = cr.result.referenced_vertices;
  double area = cr.result.area;
  mco_clean_report_free(&cr);
  mco_mesh_free(&cleaned);
  static const char *const levels[] = {"min", "1%", "5%", "20%", "200", "1000", "3000"};
  static const double shares[] = {0, 0.01, 0.05, 0.2, 0, 0, 0};
  static const uint32_t counts[] = {0, 0, 0, 0, 200, 1000, 3000};
  for (int l = 0; l < 7; ++l) {
    memset(&o, 0, sizeof o);
    uint32_t n = l == 0 ? n_min : counts[l] ? counts[l] : (uint32_t)(shares[l] * referenced + 0.5);
    if (counts[l] && n > n_max) continue;
    if (n < n_min) n = n_min; /* a share below the minimum: the minimum */
    if (shares[l] > 0 && n > n_min)
      o.share = shares[l]; /* as mco_coarsen rounds it */
    else
      o.n = n;
    char what[256];
    snprintf(what, sizeof what, "%s at %s", name, levels[l]);
    mco_result r = mco_coarsen(m, &o, &out, &rep);
    if (r != MCO_OK) printf("  %-28s %s\n", what, mco_result_string(r));
    CHECK(r == MCO_OK);
    if (r != MCO_OK) {
      CHECK(out.vertex_count == 0 && out.positions == NULL);
      mco_coarsen_report_free(&rep);
      continue;
    }
    ++successes;
    CHECK_EQ_U(rep.n, n);
    printf(
        "  %-28s n=%u faces=%u passes=%u repair rounds=%u clusters added=%u genus cut=%u "
        "holes closed=%u\n",
        what, rep.n, out.face_count, rep.passes, rep.repair_rounds, rep.clusters_added,
        rep.handles_cut, rep.holes_closed);
    check_output(what, &out, n, &rep);
    check_near_input(what, m, &out, n, area);
    if (l == 2) {
      /* the same run again: the same mesh, bit for bit */
      mco_mesh twice;
      mco_coarsen_report rep2;
      CHECK(mco_coarsen(m, &o, &twice, &rep2) == MCO_OK);
      CHECK(same_mesh(&twice, &out));
      mco_mesh_free(&twice);
      mco_coarsen_report_free(&rep2);
    }
    mco_mesh_free(&out);
    mco_coarsen_report_free(&rep);
  }
}

static void coarsen_mesh(const char *name) {
  mco_mesh m;
  if (!read_mesh(name, &m)) return;
  coarsen_sweep(name, &m);
  mco_mesh_free(&m);
}

/* the sweep on the meshes named on the command line (all of DATA_DIR/meshes
   and the demo mesh when none is) */
static const char *const *sweep_names;
static int sweep_count;

static void test_sweep(void) {
  static const char *const all[] = {"armadillo_26k",
                                    "blobby_3cc",
                                    "bunny",
                                    "bunny_lowpoly",
                                    "cheese",
                                    "dragon",
                                    "eight",
                                    "elephant_holes",
                                    "fandisk",
                                    "hinge_cad",
                                    "igea",
                                    "nefertiti",
                                    "ogre",
                                    "pig_stl",
                                    "rotor",
                                    "spider_dirty",
                                    "suzanne_lowpoly",
                                    "demo"};
  const char *const *names = sweep_count ? sweep_names : all;
  int count = sweep_count ? sweep_count : (int)(sizeof all / sizeof all[0]);
  for (int i = 0; i < count; ++i) {
    if (strcmp(names[i], "demo") == 0) {
      mco_mesh demo;
      CHECK(mco_demo_mesh(NULL, &demo) == MCO_OK);
      coarsen_sweep("demo", &demo);
      mco_mesh_free(&demo);
    } else {
      coarsen_mesh(names[i]);
    }
  }
  printf("  %d coarsened\n", successes);
}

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
  if (!read_mesh("bunny", &m)) return;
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
    if (!read_mesh(cases[i].name, &m)) continue;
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
    if (!read_mesh(names[i], &m)) continue;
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
  if (!read_mesh("cheese", &cheese)) return;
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

/* A torus of radii R and r, nu by nv vertices, faces outward. */
static void torus(double R, double r, uint32_t nu, uint32_t nv, mco_mesh *m) {
  CHECK(mco_mesh_alloc(m, nu * nv, 2 * nu * nv) == MCO_OK);
  for (uint32_t i = 0; i < nu; ++i)
    for (uint32_t j = 0; j < nv; ++j) {
      double u = 6.283185307179586 * i / nu, v = 6.283185307179586 * j / nv;
      double *p = m->positions + 3 * (size_t)(i * nv + j);
      p[0] = (R + r * cos(v)) * cos(u), p[1] = (R + r * cos(v)) * sin(u), p[2] = r * sin(v);
    }
  for (uint32_t i = 0; i < nu; ++i)
    for (uint32_t j = 0; j < nv; ++j) {
      uint32_t a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv,
               d = i * nv + (j + 1) % nv, *t = m->indices + 6 * (size_t)a;
      t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
    }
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
    torus(1, cases[i].r, cases[i].nu, cases[i].nv, &m);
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
  if (!read_mesh("dragon", &m)) return;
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

/* Out of memory at any allocation: MCO_ERROR_OUT_OF_MEMORY, no output, and
   nothing leaked (LeakSanitizer says so in the sanitizer build). The k-th
   allocation of a run fails, for every k up to the run's count; where a
   failure costs nothing (a shrinking reallocation kept at its old size) the
   run succeeds with the same bytes as without it, else it must report
   the lack of memory. */
static void out_of_memory_case(const char *name, uint32_t n, double min_handle) {
  mco_mesh m;
  if (!read_mesh(name, &m)) return;
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = n;
  o.min_handle = min_handle;
  o.clean.threads = 1;
  mco_mesh base, out;
  mco_coarsen_report rep;
  mco_alloc_failure_after(0);
  CHECK(mco_coarsen(&m, &o, &base, &rep) == MCO_OK);
  uint64_t total = mco_alloc_count();
  mco_coarsen_report_free(&rep);
  uint64_t wrong = 0, harmless = 0;
  for (uint64_t k = 1; k <= total; ++k) {
    mco_alloc_failure_after(k);
    mco_result r = mco_coarsen(&m, &o, &out, &rep);
    int ok = r == MCO_ERROR_OUT_OF_MEMORY && !out.positions && !out.indices;
    if (r == MCO_OK) {
      ok = same_mesh(&out, &base);
      harmless += ok;
      mco_mesh_free(&out);
    }
    if (!ok && !wrong)
      fprintf(stderr, "%s: allocation %llu of %llu failed: %s\n", name, (unsigned long long)k,
              (unsigned long long)total, mco_result_string(r));
    wrong += !ok;
    mco_coarsen_report_free(&rep);
  }
  mco_alloc_failure_after(0);
  printf(
      "  %s at %u: %llu allocations failed in turn: %llu out of memory, %llu harmless, "
      "%llu wrong\n",
      name, n, (unsigned long long)total, (unsigned long long)(total - harmless - wrong),
      (unsigned long long)harmless, (unsigned long long)wrong);
  CHECK_EQ_U(wrong, 0);
  CHECK(harmless < total / 4);
  mco_mesh_free(&base);
  mco_mesh_free(&m);
}

static void test_out_of_memory(void) {
  out_of_memory_case("eight", 30, -1);         /* splits and collapses, every handle kept */
  out_of_memory_case("eight", 6, 0);           /* handles cut before clustering */
  out_of_memory_case("rotor", 8, 0);           /* a handle cut on the coarse mesh */
  out_of_memory_case("suzanne_lowpoly", 3, 0); /* components dropped, the last one opened */
}

/* ---- the collapse stage on its own ---- */

typedef struct soup {
  double p[3 * 256];
  uint32_t t[3 * 512];
  uint32_t V, T;
} soup;

static uint32_t soup_vertex(soup *s, double x, double y, double z) {
  s->p[3 * s->V] = x, s->p[3 * s->V + 1] = y, s->p[3 * s->V + 2] = z;
  return s->V++;
}

static void soup_face(soup *s, uint32_t a, uint32_t b, uint32_t c) {
  s->t[3 * s->T] = a, s->t[3 * s->T + 1] = b, s->t[3 * s->T + 2] = c, s->T++;
}

/* the 7-vertex torus (no edge of it can collapse) */
static void soup_k7(soup *s, double ox) {
  uint32_t b = s->V;
  for (int i = 0; i < 7; ++i)
    soup_vertex(s, ox + cos(6.283185307179586 * i / 7) * (1 + 0.3 * (i % 2)),
                sin(6.283185307179586 * i / 7), 0.2 * (i % 3));
  for (uint32_t i = 0; i < 7; ++i) {
    soup_face(s, b + i, b + (i + 1) % 7, b + (i + 3) % 7);
    soup_face(s, b + i, b + (i + 3) % 7, b + (i + 2) % 7);
  }
}

/* an open tube of u rings of v vertices (an annulus) */
static void soup_tube(soup *s, double ox, uint32_t u, uint32_t v) {
  uint32_t b = s->V;
  for (uint32_t i = 0; i < u; ++i)
    for (uint32_t j = 0; j < v; ++j)
      soup_vertex(s, ox + cos(6.283185307179586 * j / v), sin(6.283185307179586 * j / v), 0.5 * i);
  for (uint32_t i = 0; i + 1 < u; ++i)
    for (uint32_t j = 0; j < v; ++j) {
      uint32_t a = b + i * v + j, c = b + i * v + (j + 1) % v, d = c + v, e = a + v;
      soup_face(s, a, c, d);
      soup_face(s, a, d, e);
    }
}

static void soup_tetra(soup *s, double ox) {
  uint32_t a = soup_vertex(s, ox, 0, 0), b = soup_vertex(s, ox + 1, 0, 0),
           c = soup_vertex(s, ox, 1, 0), d = soup_vertex(s, ox, 0, 1);
  soup_face(s, a, c, b), soup_face(s, a, b, d), soup_face(s, a, d, c), soup_face(s, b, c, d);
}

/* mco_collapse_to on meshes whose collapses run out: the torus of 7
   vertices (below 7 a handle must be cut; above, edges split), a tube
   (3 needs its holes closed), several components (dropped); every result
   has exactly n vertices and passes the dual's check (manifold, one fan
   per vertex, no triangle twice), and the vertex map stays in range. */
static void test_collapse(void) {
  static const struct {
    int shape; /* 0: k7, 1: tube, 2: k7 + tube + tetrahedron */
    uint32_t n;
  } cases[] = {{0, 7}, {0, 4}, {0, 16}, {0, 30}, {1, 3}, {1, 8}, {2, 4}, {2, 9}, {2, 40}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    static soup s;
    s.V = s.T = 0;
    if (cases[i].shape != 1) soup_k7(&s, 0);
    if (cases[i].shape != 0) soup_tube(&s, 10, 4, 6);
    if (cases[i].shape == 2) soup_tetra(&s, 20);
    mco_mesh m;
    CHECK(mco_mesh_alloc(&m, s.V, s.T) == MCO_OK);
    memcpy(m.positions, s.p, 24 * (size_t)s.V);
    memcpy(m.indices, s.t, 12 * (size_t)s.T);
    uint32_t map[256], *origin = NULL, V0 = s.V;
    mco_collapse_report rep;
    mco_result r = mco_collapse_to(&m, NULL, cases[i].n, map, &origin, &rep);
    CHECK(r == MCO_OK);
    if (r == MCO_OK) {
      uint8_t bad[512];
      uint32_t count = 0;
      CHECK_EQ_U(m.vertex_count, cases[i].n);
      CHECK(mco_dual_check(m.indices, m.face_count, m.vertex_count, bad, &count) == MCO_OK);
      CHECK_EQ_U(count, 0);
      for (uint32_t v = 0; v < V0; ++v) CHECK(map[v] == MCO_NONE || map[v] < cases[i].n);
      printf(
          "  shape %d to %u: %u faces, %u collapses, %u handles cut, %u holes closed, %u opened, "
          "%u dropped, %u splits\n",
          cases[i].shape, cases[i].n, m.face_count, rep.collapses + rep.collapses_folding,
          rep.handles_cut, rep.holes_closed, rep.holes_opened, rep.components_dropped,
          rep.edge_splits);
    }
    free(rep.changes.items);
    free(origin);
    mco_mesh_free(&m);
  }
}

/* ---- compare ---- */

static mco_mesh icosphere(int subdivisions, double scale) {
  const double t = (1 + sqrt(5.0)) / 2;
  double p[12][3] = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                     {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  static const uint32_t f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  mco_mesh m;
  m.vertex_count = 12;
  m.face_count = 20;
  m.positions = (double *)malloc(sizeof p);
  m.indices = (uint32_t *)malloc(sizeof f);
  memcpy(m.indices, f, sizeof f);
  for (int i = 0; i < 12; ++i)
    for (int k = 0; k < 3; ++k) m.positions[3 * i + k] = p[i][k];
  for (int s = 0; s < subdivisions; ++s) {
    /* 1-to-4 split; midpoints are duplicated per face, welded below */
    mco_mesh next;
    next.face_count = m.face_count * 4;
    next.vertex_count = m.vertex_count + 3 * m.face_count;
    next.positions = (double *)malloc(24 * (size_t)next.vertex_count);
    next.indices = (uint32_t *)malloc(12 * (size_t)next.face_count);
    memcpy(next.positions, m.positions, 24 * (size_t)m.vertex_count);
    uint32_t nv = m.vertex_count;
    for (uint32_t i = 0; i < m.face_count; ++i) {
      uint32_t a = m.indices[3 * i], b = m.indices[3 * i + 1], c = m.indices[3 * i + 2];
      uint32_t ab = nv++, bc = nv++, ca = nv++;
      for (int k = 0; k < 3; ++k) {
        next.positions[3 * ab + k] = (m.positions[3 * a + k] + m.positions[3 * b + k]) / 2;
        next.positions[3 * bc + k] = (m.positions[3 * b + k] + m.positions[3 * c + k]) / 2;
        next.positions[3 * ca + k] = (m.positions[3 * c + k] + m.positions[3 * a + k]) / 2;
      }
      uint32_t t4[12] = {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca};
      memcpy(next.indices + 12 * i, t4, sizeof t4);
    }
    mco_mesh_free(&m);
    CHECK(mco_clean(&next, NULL, &m, NULL) == MCO_OK);
    mco_mesh_free(&next);
  }
  for (uint32_t v = 0; v < m.vertex_count; ++v) {
    double *q = m.positions + 3 * v, r = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    for (int k = 0; k < 3; ++k) q[k] *= scale / r;
  }
  return m;
}

static void test_compare(void) {
  mco_compare_result c;
  mco_mesh ico = icosphere(0, 1);
  CHECK(mco_compare(&ico, &ico, 200000, 1, &c) == MCO_OK);
  CHECK(c.hausdorff_pct < 1e-9 && c.rms_pct < 1e-9); /* rounding only */
  CHECK(fabs(c.q_min - 1) < 1e-12 && fabs(c.q_mean - 1) < 1e-12);
  CHECK(fabs(c.min_angle_min - 60) < 1e-9);
  CHECK_EQ_U(c.self_intersections, 0);
  CHECK_EQ_U(c.interior_vertices, 12);
  CHECK(c.pct_valence6_interior == 0 && c.pct_valence5to7_interior == 100); /* valence 5 */
  mco_mesh_free(&ico);
  /* a fine sphere against one scaled by 1.1: 10% of the radius; the
     diagonal of the unit sphere's box is 2 sqrt(3) */
  mco_mesh a = icosphere(5, 1), b = icosphere(5, 1.1);
  CHECK(mco_compare(&a, &b, 200000, 1, &c) == MCO_OK);
  double expected = 0.1 / (2 * sqrt(3.0)) * 100;
  printf("  sphere x1.1: Hausdorff %.4f%% (expected %.4f%%), RMS %.4f%%\n", c.hausdorff_pct,
         expected, c.rms_pct);
  CHECK(fabs(c.hausdorff_pct - expected) < 0.02 * expected);
  CHECK(c.rms_pct <= c.hausdorff_pct && c.rms_pct > 0.9 * expected);
  mco_mesh_free(&a);
  mco_mesh_free(&b);
  /* two triangles that cross, and two that do not */
  double p[] = {0, 0, 0, 2, 0, 0, 0, 2, 0, 0.5, 0.5, -1, 0.5, 0.5, 1, 1.5, 1.5, 0};
  uint32_t f[] = {0, 1, 2, 3, 4, 5};
  mco_mesh x = {6, 2, p, f};
  CHECK(mco_compare(&x, &x, 1000, 1, &c) == MCO_OK);
  CHECK_EQ_U(c.self_intersections, 1);
  double q[] = {0, 0, 0, 2, 0, 0, 0, 2, 0, 0.5, 0.5, 1, 0.5, 0.5, 2, 1.5, 1.5, 1};
  mco_mesh y = {6, 2, q, f};
  CHECK(mco_compare(&y, &y, 1000, 1, &c) == MCO_OK);
  CHECK_EQ_U(c.self_intersections, 0);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    printf("usage: test_coarsen DATA_DIR [--sweep MESH...]\n0 passed, 1 failed\n");
    return 1;
  }
  data_dir = argv[1];
  if (argc > 2 && strcmp(argv[2], "--sweep") == 0) {
    /* only the sweep, on the meshes named */
    sweep_names = (const char *const *)(argv + 3);
    sweep_count = argc - 3;
    RUN(test_sweep);
    FINISH();
  }
  if (argc > 2 && strcmp(argv[2], "--out-of-memory") == 0) {
    RUN(test_out_of_memory);
    FINISH();
  }
  RUN(test_compare);
  RUN(test_collapse);
  RUN(test_bunny_sizes);
  RUN(test_topology_kept);
  RUN(test_topology_min_handle);
  RUN(test_handle_cuts);
  RUN(test_dragon);
  FINISH();
}
