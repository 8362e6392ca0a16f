/*
 * The output vertex of each input face (mco_coarsen_options.keep_face_vertex,
 * coarsen/coarsen.c): on the demo mesh, real, dirty and multi-component
 * meshes, a dropped component and a cut handle, every face maps to a vertex
 * of its own part near it, repeats like the face they repeat, degenerate
 * faces to none: see check_face_vertex.
 */
#include "check.h"
#include "fixtures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *data_dir;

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
     coarse mesh, and the optimisation's splits, make vertices without */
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
     clustered mesh): each maps to its own cluster's vertex, the same for
     all of a cluster's (the one it went into, for a vertex the
     optimisation collapsed) */
  corner_key *ck = (corner_key *)malloc(sizeof(corner_key) * ((size_t)F + 1));
  for (uint32_t f = 0; f < F; ++f) ck[f] = corner_key_of(m, f);
  qsort(ck, F, sizeof(corner_key), compare_corner_keys);
  uint32_t whole_faces = 0, whole_wrong = 0, handed = 0;
  uint32_t *vertex_of = (uint32_t *)malloc(sizeof(uint32_t) * ((size_t)n + 1));
  for (uint32_t c = 0; c < n; ++c) vertex_of[c] = MCO_NONE;
  for (uint32_t g = 0; g < rep.clusters.face_count; ++g) {
    corner_key k = corner_key_of(&rep.clusters, g);
    const corner_key *at =
        (const corner_key *)bsearch(&k, ck, F, sizeof(corner_key), compare_corner_keys);
    if (!at) continue;
    ++whole_faces;
    /* a cluster's faces all with one vertex: its own, or (where the
       optimisation collapsed its vertex's edge) the one it went into */
    uint32_t c = rep.face_cluster[g], v = rep.face_vertex[at->face];
    if (c >= n) {
      ++whole_wrong;
      continue;
    }
    if (vertex_of[c] == MCO_NONE) vertex_of[c] = v, handed += v != c;
    whole_wrong += v != vertex_of[c];
  }
  free(ck);
  CHECK_EQ_U(whole_wrong, 0);
  CHECK(handed <= rep.optimize_moves);
  /* vertices of clusters: none without a face unless each face of its
     cluster is a cap (off the input surface) or a piece of an input face
     that refinement split (which maps to its largest piece's cluster, where
     the piece is not the largest); the others were made by the collapse
     stage and hold no face of the refined mesh either */
  uint32_t minor = 0, empty = 0, whole = 0;
  for (uint32_t v = 0; v < n; ++v) {
    if (faces[v]) continue;
    if (vertex_of[v] != MCO_NONE && vertex_of[v] != v) {
      ++empty; /* its cluster went to another vertex: a split made it */
      continue;
    }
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
                  rep.holes_closed_coarse + rep.holes_opened_coarse + rep.optimize_moves;
  free(vertex_of);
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

int main(int argc, char **argv) {
  if (argc < 2) {
    printf("usage: test_face_vertex DATA_DIR\n0 passed, 1 failed\n");
    return 1;
  }
  data_dir = argv[1];
  RUN(test_face_vertex);
  FINISH();
}
