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
 * thick one keeps it; the dragon at 20,000 is valid. The output vertex of
 * each input face (keep_face_vertex, --face-vertex alone) on the demo mesh,
 * real, dirty and multi-component meshes, a dropped component and a cut
 * handle: see check_face_vertex.
 */
#include "check.h"
#include "report/report.h"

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
/* Components, their genus and boundary loops summed, and the signed
   volume: what the optimisation at fixed n must not change. */
typedef struct shape {
  uint32_t components, faces, vertices;
  int64_t genus, loops;
  double volume;
} shape;

static shape shape_of(const mco_mesh *m) {
  shape s = {0, m->face_count, m->vertex_count, 0, 0, 0};
  mco_component *c = NULL;
  CHECK(mco_mesh_components(m, &c, &s.components) == MCO_OK);
  for (uint32_t i = 0; c && i < s.components; ++i)
    s.genus += c[i].genus, s.loops += c[i].boundary_loops;
  mco_free(c);
  for (uint32_t f = 0; f < m->face_count; ++f) {
    const double *a = m->positions + 3 * (size_t)m->indices[3 * (size_t)f],
                 *b = m->positions + 3 * (size_t)m->indices[3 * (size_t)f + 1],
                 *d = m->positions + 3 * (size_t)m->indices[3 * (size_t)f + 2];
    s.volume += (a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) +
                 a[2] * (b[0] * d[1] - b[1] * d[0])) /
                6;
  }
  return s;
}

/* The optimisation at fixed n against the dual as placed (--optimize 0):
   the same vertex and face counts, components, genus, boundary loops, and
   orientation (the signed volume of a closed mesh keeps its sign); and its
   triangles no worse (Q mean). */
static void check_optimize_keeps(const char *what, const mco_mesh *m, const mco_coarsen_options *o,
                                 const mco_mesh *optimized) {
  mco_coarsen_options dual_options = *o;
  dual_options.optimize_rounds = -1;
  mco_mesh dual;
  mco_coarsen_report rep;
  CHECK(mco_coarsen(m, &dual_options, &dual, &rep) == MCO_OK);
  CHECK_EQ_U(rep.optimize_rounds, 0);
  shape a = shape_of(&dual), b = shape_of(optimized);
  if (a.components != b.components || a.genus != b.genus || a.loops != b.loops ||
      a.faces != b.faces)
    fprintf(stderr,
            "%s: optimisation changed the mesh: %u/%u components, genus %lld/%lld, loops "
            "%lld/%lld, faces %u/%u\n",
            what, a.components, b.components, (long long)a.genus, (long long)b.genus,
            (long long)a.loops, (long long)b.loops, a.faces, b.faces);
  CHECK_EQ_U(a.vertices, b.vertices);
  CHECK_EQ_U(a.faces, b.faces);
  CHECK_EQ_U(a.components, b.components);
  CHECK(a.genus == b.genus);
  CHECK(a.loops == b.loops);
  if (a.loops == 0) CHECK((a.volume > 0) == (b.volume > 0));
  mco_compare_result qa, qb;
  CHECK(mco_compare(m, &dual, 1000, 1, &qa) == MCO_OK);
  CHECK(mco_compare(m, optimized, 1000, 1, &qb) == MCO_OK);
  if (!(qb.q_mean >= qa.q_mean - 0.005))
    fprintf(stderr, "%s: Q mean %.4f after the optimisation, %.4f before\n", what, qb.q_mean,
            qa.q_mean);
  CHECK(qb.q_mean >= qa.q_mean - 0.005);
  mco_mesh_free(&dual);
  mco_coarsen_report_free(&rep);
}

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
      check_optimize_keeps(what, m, &o, &out);
      /* the same run again: the same mesh, bit for bit */
      mco_mesh twice;
      mco_coarsen_report rep2;
      CHECK(mco_coarsen(m, &o, &twice, &rep2) == MCO_OK);
      CHECK(same_mesh(&twice, &out));
      mco_mesh_free(&twice);
      mco_coarsen_report_free(&rep2);
      /* adaptive density: exactly n and valid too */
      mco_coarsen_options adaptive = o;
      adaptive.adapt = 2;
      snprintf(what, sizeof what, "%s at %s, adapt 2", name, levels[l]);
      CHECK(mco_coarsen(m, &adaptive, &twice, &rep2) == MCO_OK);
      check_output(what, &twice, n, &rep2);
      check_near_input(what, m, &twice, n, area);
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
static void out_of_memory_mesh(const char *name, mco_mesh *given, uint32_t n, double min_handle,
                               int keep_face_vertex) {
  mco_mesh m = *given;
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = n;
  o.min_handle = min_handle;
  o.keep_face_vertex = keep_face_vertex;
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
}

static void out_of_memory_case(const char *name, uint32_t n, double min_handle,
                               int keep_face_vertex) {
  mco_mesh m;
  if (!read_mesh(name, &m)) return;
  out_of_memory_mesh(name, &m, n, min_handle, keep_face_vertex);
  mco_mesh_free(&m);
}

static void test_out_of_memory(void) {
  out_of_memory_case("eight", 30, -1, 0);         /* splits and collapses, every handle kept */
  out_of_memory_case("eight", 6, 0, 0);           /* handles cut before clustering */
  out_of_memory_case("rotor", 8, 0, 0);           /* a handle cut on the coarse mesh */
  out_of_memory_case("suzanne_lowpoly", 3, 0, 0); /* components dropped, the last one opened */
  /* the map of faces too: through cuts, and a repeated face */
  out_of_memory_case("eight", 6, 0, 1);
  out_of_memory_case("suzanne_lowpoly", 3, 0, 1);
  mco_mesh m;
  torus(1, 0.08, 30, 6, &m); /* a ring cut out before clustering */
  out_of_memory_mesh("thin torus", &m, 8, 3, 1);
  mco_mesh_free(&m);
}

/* ---- the output vertex of each input face ---- */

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
  double D = 2 * sqrt(rep.clean.result.area / (3.14159265358979323846 * n)), worst = 0;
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
static mco_mesh icosphere(int subdivisions, double scale);
static void sphere_and_speck(mco_mesh *m) {
  mco_mesh big = icosphere(4, 1), small = icosphere(1, 0.01);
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
  mco_mesh s = icosphere(3, 1);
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
    if (!read_mesh(cases[i].name, &m)) continue;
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
  torus(1, 0.04, 1600, 12, &m);
  o.n = 60;
  o.min_handle = 3;
  check_face_vertex("thin torus at 60", &m, &o);
  mco_mesh_free(&m);
  printf("  largest: face %.2f D (bound %.2f), pool %.2f D (bound %.2f)\n", face_vertex_worst_face,
         FACE_VERTEX_FACE_BOUND, face_vertex_worst_pool, FACE_VERTEX_POOL_BOUND);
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

/* A cube of side 2 about the origin, each face a k by k grid of squares cut
   in two, outwards. */
static mco_mesh cube(uint32_t k) {
  mco_mesh grid;
  grid.vertex_count = 6 * 6 * k * k;
  grid.face_count = 6 * 2 * k * k;
  grid.positions = (double *)malloc(24 * (size_t)grid.vertex_count);
  grid.indices = (uint32_t *)malloc(12 * (size_t)grid.face_count);
  uint32_t v = 0, t = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      int u = (axis + 1) % 3, w = (axis + 2) % 3; /* e_u x e_w = e_axis */
      if (sign < 0) u = (axis + 2) % 3, w = (axis + 1) % 3;
      for (uint32_t i = 0; i < k; ++i)
        for (uint32_t j = 0; j < k; ++j) {
          double corner[4][2] = {{(double)i, (double)j},
                                 {i + 1.0, (double)j},
                                 {i + 1.0, j + 1.0},
                                 {(double)i, j + 1.0}};
          uint32_t first = v;
          for (int c = 0; c < 4; ++c) {
            double *x = grid.positions + 3 * (size_t)v++;
            x[axis] = sign;
            x[u] = -1 + 2 * corner[c][0] / k;
            x[w] = -1 + 2 * corner[c][1] / k;
          }
          uint32_t quad[6] = {first, first + 1, first + 2, first, first + 2, first + 3};
          memcpy(grid.indices + 3 * (size_t)t, quad, sizeof quad);
          t += 2;
        }
    }
  grid.vertex_count = v;
  mco_mesh m;
  CHECK(mco_clean(&grid, NULL, &m, NULL) == MCO_OK);
  mco_mesh_free(&grid);
  return m;
}

/* Sharp edges on a cube: its 8 corners are found and are vertices of the
   output, which is far closer to the cube than without them (its edges
   cut across otherwise), at exactly n, valid, with good triangles. */
static void test_sharp_edges(void) {
  mco_mesh m = cube(24);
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
  mco_mesh m = icosphere(5, 1);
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
  /* the histograms: 20 triangles of 60 degrees, 12 vertices of valence 5 */
  for (int b = 0; b < MCO_ANGLE_BINS; ++b) CHECK_EQ_U(c.angle_histogram[b], b == 5 ? 20 : 0);
  for (int b = 0; b < MCO_VALENCE_BINS; ++b) CHECK_EQ_U(c.valence_histogram[b], b == 2 ? 12 : 0);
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
  /* every triangle and interior vertex in one bin: valences 5 and 6 only */
  uint64_t triangles = 0, vertices = 0;
  for (int k = 0; k < MCO_ANGLE_BINS; ++k) triangles += c.angle_histogram[k];
  for (int k = 0; k < MCO_VALENCE_BINS; ++k) vertices += c.valence_histogram[k];
  CHECK_EQ_U(triangles, b.face_count);
  CHECK_EQ_U(vertices, c.interior_vertices);
  CHECK_EQ_U(c.valence_histogram[2], 12);
  CHECK_EQ_U(c.valence_histogram[3], b.vertex_count - 12);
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

/* Coordinates far from unit size (a mesh in the wrong units): the bunny
   scaled by 1e100, 1e300, 1e-200 and 1e-300 coarsens as at its own size
   (exact n, the same measures within rounding), and compare measures each
   pair as at its own size. Scaled by 2^600 and by 2^200 (or 2^-600 and
   2^-200), the pipeline works on both at one scale: the same output but
   for the factor between them. */
static void test_far_scales(void) {
  mco_mesh m, out;
  if (!read_mesh("bunny_lowpoly", &m)) return;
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
  if (argc > 2 && strcmp(argv[2], "--face-vertex") == 0) {
    RUN(test_face_vertex);
    FINISH();
  }
  if (argc > 2 && strcmp(argv[2], "--out-of-memory") == 0) {
    RUN(test_out_of_memory);
    FINISH();
  }
  RUN(test_compare);
  RUN(test_far_scales);
  RUN(test_adapt);
  RUN(test_sharp_edges);
  RUN(test_collapse);
  RUN(test_bunny_sizes);
  RUN(test_topology_kept);
  RUN(test_topology_min_handle);
  RUN(test_handle_cuts);
  RUN(test_face_vertex);
  RUN(test_dragon);
  FINISH();
}
