/*
 * The sweep: every mesh of DATA_DIR/meshes named on the command line (all of
 * them and the demo mesh when none is) at its minimum, 1%, 5%, 20%, 200, 1000
 * and 3000 vertices (those in range) gives a mesh of exactly n vertices,
 * every one used, without non-manifold edge or vertex, degenerate or
 * duplicate face, consistently oriented (a clean-up flips and welds nothing),
 * no vertex farther from the input than one cluster diameter, with an energy
 * that fell strictly at every pass that moved; no case may fail; n out of
 * range is MCO_ERROR_RANGE. At 5%: the same run twice gives the same bytes,
 * the optimisation at fixed n changes neither counts (but faces where it
 * moved vertices off or onto the boundary) nor topology nor orientation and lowers no quality, and
 * --adapt 2 is exactly n and valid too.
 */
#include "check.h"
#include "fixtures.h"

#include <stdio.h>
#include <string.h>

static const char *data_dir;

static int successes = 0;

/* The optimisation at fixed n against the dual as placed (--optimize 0):
   the same vertex count, components, genus, boundary loops, and
   orientation (the signed volume of a closed mesh keeps its sign), the same
   face count but where a collapse and a split moved a vertex off or onto
   the boundary (one face for each at most: `moves` of them); and its
   triangles no worse (Q mean). */
static void check_optimize_keeps(const char *what, const mco_mesh *m, const mco_coarsen_options *o,
                                 const mco_mesh *optimized, uint32_t moves) {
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
  if (a.loops == 0) CHECK_EQ_U(a.faces, b.faces);
  CHECK((a.faces > b.faces ? a.faces - b.faces : b.faces - a.faces) <= moves);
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
      check_optimize_keeps(what, m, &o, &out, rep.optimize_moves);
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
  if (!read_data_mesh(data_dir, name, &m)) return;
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

int main(int argc, char **argv) {
  if (argc < 2) {
    printf("usage: test_sweep DATA_DIR [MESH...]\n0 passed, 1 failed\n");
    return 1;
  }
  data_dir = argv[1];
  sweep_names = (const char *const *)(argv + 2);
  sweep_count = argc - 2;
  RUN(test_sweep);
  FINISH();
}
