/*
 * Property tests on the real meshes of DATA_DIR/meshes (the path comes
 * from the command line; a missing folder fails loudly). For every mesh:
 * its original in orig/ reads to the same triangles (as triples of
 * positions, at the float precision of the converted twin); clean-up
 * gives a manifold, consistently oriented mesh whose report agrees with the
 * statistics recomputed from scratch, keeps the input's orientation where it
 * flips nothing, and is idempotent; writing in every format and reading
 * back gives the same cleaned counts and the same triangles.
 */
#define _GNU_SOURCE
#include "check.h"
#include "report/report.h"

#include <dirent.h>
#include <string.h>
#include <unistd.h>

static const char *data_dir;
static char temp_dir[64];

typedef struct tri {
  double p[9];
} tri;

static int compare_doubles(const double *x, const double *y, int n) {
  for (int i = 0; i < n; ++i)
    if (x[i] != y[i]) return x[i] < y[i] ? -1 : 1;
  return 0;
}

static int compare_tri(const void *a, const void *b) {
  return compare_doubles(((const tri *)a)->p, ((const tri *)b)->p, 9);
}

/* Each face as its three positions, rotated to start at the smallest;
   `as_float` rounds coordinates to float first. Sorted. */
static tri *triangle_set(const mco_mesh *m, int as_float) {
  tri *list = (tri *)malloc(sizeof(tri) * ((size_t)m->face_count + 1));
  if (!list) abort();
  for (uint32_t f = 0; f < m->face_count; ++f) {
    double q[3][3];
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) {
        double x = m->positions[3 * (size_t)m->indices[3 * (size_t)f + k] + j];
        q[k][j] = as_float ? (double)(float)x : x;
      }
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if (compare_doubles(q[k], q[best], 3) < 0) best = k;
    for (int k = 0; k < 3; ++k) memcpy(list[f].p + 3 * k, q[(best + k) % 3], 24);
  }
  qsort(list, m->face_count, sizeof(tri), compare_tri);
  return list;
}

static int same_triangles(const mco_mesh *a, const mco_mesh *b, int as_float) {
  if (a->face_count != b->face_count) return 0;
  tri *x = triangle_set(a, as_float), *y = triangle_set(b, as_float);
  int same = 1;
  for (uint32_t f = 0; f < a->face_count && same; ++f) same = compare_tri(&x[f], &y[f]) == 0;
  free(x);
  free(y);
  return same;
}

/* faces of `m` whose oriented triple is not among those of `ref` */
static uint32_t faces_not_in(const mco_mesh *m, const mco_mesh *ref) {
  tri *x = triangle_set(m, 0), *y = triangle_set(ref, 0);
  uint32_t missing = 0;
  for (uint32_t f = 0; f < m->face_count; ++f)
    if (!bsearch(&x[f], y, ref->face_count, sizeof(tri), compare_tri)) ++missing;
  free(x);
  free(y);
  return missing;
}

/* 1 when some face of `m` has its reverse among m's faces too (a face and
   its flip both kept by the input: which one clean-up keeps is then not
   told by orientation). */
static int has_reversed_pair(const mco_mesh *m) {
  mco_mesh r;
  if (mco_mesh_alloc(&r, m->vertex_count, m->face_count) != MCO_OK) abort();
  memcpy(r.positions, m->positions, sizeof(double) * 3 * (size_t)m->vertex_count);
  memcpy(r.indices, m->indices, sizeof(uint32_t) * 3 * (size_t)m->face_count);
  for (uint32_t f = 0; f < r.face_count; ++f) {
    uint32_t *t = r.indices + 3 * (size_t)f, x = t[1];
    t[1] = t[2], t[2] = x;
  }
  uint32_t missing = faces_not_in(&r, m);
  uint32_t degenerate = 0; /* a face with a repeated position is its own reverse */
  tri *x = triangle_set(m, 0);
  for (uint32_t f = 0; f < m->face_count; ++f)
    degenerate += !compare_doubles(x[f].p, x[f].p + 3, 3) ||
                  !compare_doubles(x[f].p + 3, x[f].p + 6, 3) ||
                  !compare_doubles(x[f].p, x[f].p + 6, 3);
  free(x);
  mco_mesh_free(&r);
  return missing + degenerate < m->face_count;
}

static int same_stats(const mco_mesh_stats *a, const mco_mesh_stats *b) {
  return a->vertices == b->vertices && a->faces == b->faces &&
         a->referenced_vertices == b->referenced_vertices && a->components == b->components &&
         a->edge_components == b->edge_components && a->edges == b->edges &&
         a->boundary_edges == b->boundary_edges && a->boundary_loops == b->boundary_loops &&
         a->nonmanifold_edges == b->nonmanifold_edges &&
         a->nonmanifold_vertices == b->nonmanifold_vertices &&
         a->duplicate_positions == b->duplicate_positions &&
         a->degenerate_faces == b->degenerate_faces && a->duplicate_faces == b->duplicate_faces &&
         a->zero_area_faces == b->zero_area_faces &&
         a->euler_characteristic == b->euler_characteristic &&
         memcmp(a->bbox_min, b->bbox_min, 24) == 0 && memcmp(a->bbox_max, b->bbox_max, 24) == 0 &&
         a->area == b->area;
}

static int same_way_edges(const mco_mesh *m) {
  mco_incidence inc;
  uint32_t *opp = (uint32_t *)malloc(sizeof(uint32_t) * 3 * ((size_t)m->face_count + 1));
  mco_edge_counts counts;
  if (!opp || mco_incidence_build(m, &inc, 1, 0) != MCO_OK ||
      mco_pair_halfedges(m, &inc, opp, NULL, NULL, &counts) != MCO_OK)
    abort();
  int same = 0;
  for (size_t h = 0; h < (size_t)m->face_count * 3; ++h)
    if (opp[h] != MCO_NONE && m->indices[h] == m->indices[opp[h]]) ++same;
  mco_incidence_free(&inc);
  free(opp);
  return same / 2;
}

static void check_mesh(const char *name, const char *original) {
  char path[1024];
  snprintf(path, sizeof path, "%s/meshes/%s.ply", data_dir, name);
  mco_mesh m;
  mco_error e;
  if (mco_read(path, &m, &e) != MCO_OK) {
    char text[1200];
    mco_error_format(&e, text, sizeof text);
    fprintf(stderr, "%s\n", text);
    CHECK(0);
    return;
  }
  int big = m.face_count > 500000;
  /* the original reads to the same triangles */
  if (original && original[0]) {
    char opath[1024];
    snprintf(opath, sizeof opath, "%s/meshes/%s", data_dir, original);
    mco_mesh o;
    CHECK(mco_read(opath, &o, &e) == MCO_OK);
    if (o.face_count) {
      CHECK_EQ_U(o.face_count, m.face_count);
      CHECK(same_triangles(&o, &m, 1));
      mco_mesh_free(&o);
    }
  }
  /* clean-up */
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  mco_mesh_stats s;
  CHECK(mco_mesh_stats_compute(&clean, &s) == MCO_OK);
  CHECK(same_stats(&s, &rep.result));
  CHECK_EQ_U(s.nonmanifold_edges, 0);
  CHECK_EQ_U(s.nonmanifold_vertices, 0);
  CHECK_EQ_U(s.degenerate_faces, 0);
  CHECK_EQ_U(s.duplicate_faces, 0);
  CHECK_EQ_U(s.referenced_vertices, s.vertices);
  CHECK_EQ_U(s.components, rep.component_count);
  CHECK_EQ_I(same_way_edges(&clean), 0);
  /* every face as in the input, or flipped (where the input has a face and
     its reverse, a flipped one may be the reverse's: at most) */
  if (has_reversed_pair(&m))
    CHECK(faces_not_in(&clean, &m) <= rep.flipped_faces);
  else
    CHECK_EQ_U(faces_not_in(&clean, &m), rep.flipped_faces);
  int64_t chi = 0;
  for (uint32_t i = 0; i < rep.component_count; ++i) {
    const mco_component *c = &rep.components[i];
    chi += c->euler_characteristic;
    CHECK(c->genus >= 0);
    CHECK_EQ_I(2 - 2 * (int64_t)c->genus - (int64_t)c->boundary_loops, c->euler_characteristic);
  }
  CHECK_EQ_I(chi, s.euler_characteristic);
  /* the same result on one thread as on several (the walks split above
     100,000 faces) */
  {
    mco_clean_options one = {0, 1}, four = {0, 4};
    mco_mesh a, b;
    mco_clean_report ra, rb;
    mco_topology ta, tb;
    CHECK(mco_clean_topology(&m, &one, &a, &ra, &ta, NULL) == MCO_OK);
    CHECK(mco_clean_topology(&m, &four, &b, &rb, &tb, NULL) == MCO_OK);
    size_t H = 3 * (size_t)a.face_count;
    CHECK(ta.component_count == tb.component_count);
    CHECK(memcmp(ta.opposite, tb.opposite, 4 * H) == 0);
    CHECK(memcmp(ta.face_component, tb.face_component, 4 * (size_t)a.face_count) == 0);
    CHECK(memcmp(ta.fan_offsets, tb.fan_offsets, 4 * ((size_t)a.vertex_count + 1)) == 0);
    CHECK(memcmp(ta.fan_faces, tb.fan_faces, 4 * H) == 0);
    CHECK(memcmp(ta.vertex_flags, tb.vertex_flags, a.vertex_count) == 0);
    /* consecutive faces of a fan share the edge between them */
    uint32_t bad_fans = 0;
    for (uint32_t v = 0; v < a.vertex_count; ++v)
      for (uint32_t i = ta.fan_offsets[v]; i + 1 < ta.fan_offsets[v + 1]; ++i) {
        uint32_t f = ta.fan_faces[i], g = ta.fan_faces[i + 1], k = 0;
        while (k < 3 && a.indices[3 * f + k] != v) ++k;
        uint32_t o = k < 3 ? ta.opposite[3 * f + (k + 2) % 3] : MCO_NONE;
        bad_fans += o == MCO_NONE || o / 3 != g;
      }
    CHECK_EQ_U(bad_fans, 0);
    /* the clean-up's walk (fans found from each vertex's own corners, in the
       pairing pass) gives what the reference walk through the pairing gives */
    mco_topology ref;
    CHECK(mco_topology_build(&a, &ref) == MCO_OK);
    CHECK(memcmp(ta.opposite, ref.opposite, 4 * H) == 0);
    CHECK(memcmp(ta.fan_offsets, ref.fan_offsets, 4 * ((size_t)a.vertex_count + 1)) == 0);
    CHECK(memcmp(ta.fan_faces, ref.fan_faces, 4 * H) == 0);
    CHECK(memcmp(ta.vertex_flags, ref.vertex_flags, a.vertex_count) == 0);
    CHECK(ta.component_count == ref.component_count);
    CHECK(memcmp(ta.face_component, ref.face_component, 4 * (size_t)a.face_count) == 0);
    mco_topology_free(&ref);
    mco_topology_free(&ta);
    mco_topology_free(&tb);
    CHECK(a.vertex_count == clean.vertex_count && b.vertex_count == clean.vertex_count);
    CHECK(a.face_count == clean.face_count && b.face_count == clean.face_count);
    CHECK(memcmp(a.indices, clean.indices, 12 * (size_t)clean.face_count) == 0);
    CHECK(memcmp(b.indices, clean.indices, 12 * (size_t)clean.face_count) == 0);
    CHECK(same_stats(&ra.result, &rb.result) && ra.component_count == rb.component_count);
    CHECK(memcmp(ra.components, rb.components, sizeof(mco_component) * ra.component_count) == 0);
    mco_clean_report_free(&ra);
    mco_clean_report_free(&rb);
    mco_mesh_free(&a);
    mco_mesh_free(&b);
  }
  /* in place: the same mesh and report as the copying clean-up */
  {
    mco_mesh copy;
    memset(&copy, 0, sizeof copy);
    copy.vertex_count = m.vertex_count;
    copy.face_count = m.face_count;
    copy.positions = (double *)malloc(24 * (size_t)m.vertex_count + 1);
    copy.indices = (uint32_t *)malloc(12 * (size_t)m.face_count + 1);
    CHECK(copy.positions && copy.indices);
    if (copy.positions && copy.indices) {
      memcpy(copy.positions, m.positions, 24 * (size_t)m.vertex_count);
      memcpy(copy.indices, m.indices, 12 * (size_t)m.face_count);
      mco_clean_report rc;
      CHECK(mco_clean_in_place(&copy, NULL, &rc) == MCO_OK);
      CHECK(copy.vertex_count == clean.vertex_count && copy.face_count == clean.face_count);
      CHECK(memcmp(copy.indices, clean.indices, 12 * (size_t)clean.face_count) == 0);
      CHECK(memcmp(copy.positions, clean.positions, 24 * (size_t)clean.vertex_count) == 0);
      CHECK(same_stats(&rc.result, &rep.result) && rc.welded_vertices == rep.welded_vertices &&
            rc.flipped_faces == rep.flipped_faces && rc.vertex_copies == rep.vertex_copies);
      mco_clean_report_free(&rc);
    }
    mco_mesh_free(&copy);
  }
  /* idempotent */
  mco_mesh twice;
  mco_clean_report rep2;
  CHECK(mco_clean(&clean, NULL, &twice, &rep2) == MCO_OK);
  CHECK(twice.vertex_count == clean.vertex_count && twice.face_count == clean.face_count);
  CHECK(memcmp(twice.indices, clean.indices, 12 * (size_t)clean.face_count) == 0);
  CHECK(memcmp(twice.positions, clean.positions, 24 * (size_t)clean.vertex_count) == 0);
  CHECK_EQ_U(rep2.degenerate_faces + rep2.duplicate_faces + rep2.flipped_faces +
                 rep2.unreferenced_vertices,
             0);
  /* the copies made by splits share positions: they weld and split again */
  CHECK_EQ_U(rep2.welded_vertices, rep.vertex_copies);
  CHECK_EQ_U(rep2.vertex_copies, rep.vertex_copies);
  mco_clean_report_free(&rep2);
  mco_mesh_free(&twice);
  /* round trips */
  const char *formats[] = {"ply", "ascii.ply", "obj", "off", "stl", "ply.gz"};
  for (int i = 0; i < 6; ++i) {
    if (big && i != 0 && i != 4 && i != 5) continue;
    char out[1200];
    int failures_before = check_failures_in_test;
    snprintf(out, sizeof out, "%s/%s.%s", temp_dir, name, formats[i]);
    mco_write_options opt = {MCO_FORMAT_UNKNOWN, i == 1, 0, NULL};
    CHECK(mco_write(out, &m, &opt, &e) == MCO_OK);
    mco_mesh back, back_clean;
    mco_clean_report back_rep;
    CHECK(mco_read(out, &back, &e) == MCO_OK);
    if (i != 4) { /* STL keeps no vertex sharing; the others keep the mesh as it is */
      CHECK(back.vertex_count == m.vertex_count && back.face_count == m.face_count);
      CHECK(memcmp(back.positions, m.positions, 24 * (size_t)m.vertex_count) == 0);
      CHECK(memcmp(back.indices, m.indices, 12 * (size_t)m.face_count) == 0);
    }
    CHECK(mco_clean(&back, NULL, &back_clean, &back_rep) == MCO_OK);
    mco_mesh_stats a = back_rep.result, b = rep.result;
    CHECK(a.vertices == b.vertices && a.faces == b.faces && a.edges == b.edges &&
          a.boundary_loops == b.boundary_loops && a.components == b.components &&
          a.euler_characteristic == b.euler_characteristic);
    CHECK(same_triangles(&back_clean, &clean, 0));
    if (check_failures_in_test > failures_before)
      fprintf(stderr, "  after the %s round trip of %s\n", formats[i], name);
    mco_clean_report_free(&back_rep);
    mco_mesh_free(&back_clean);
    mco_mesh_free(&back);
    unlink(out);
  }
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: test_meshes DATA_DIR [NAME...]\n");
    return 2;
  }
  data_dir = argv[1];
  char manifest[1024];
  snprintf(manifest, sizeof manifest, "%s/meshes/MANIFEST.md", data_dir);
  FILE *f = fopen(manifest, "r");
  if (!f) {
    printf(
        "FAIL: %s is missing: the real-mesh tests need the meshes of scripts/meshes.py\n0 passed, "
        "1 failed\n",
        manifest);
    return 1;
  }
  snprintf(temp_dir, sizeof temp_dir, "/tmp/mco-meshes-XXXXXX");
  if (!mkdtemp(temp_dir)) return 1;
  char line[4096];
  int rows = 0;
  while (fgets(line, sizeof line, f)) {
    char name[256], original[512];
    if (sscanf(line, "| %255[^ |] | %511[^ |] |", name, original) != 2) continue;
    if (strcmp(name, "name") == 0 || name[0] == '-') continue;
    int wanted = argc == 2;
    for (int i = 2; i < argc; ++i) wanted |= strcmp(argv[i], name) == 0;
    if (!wanted) continue;
    ++rows;
    check_failures_in_test = 0;
    check_mesh(name, original);
    if (check_failures_in_test) {
      ++tests_failed;
      fprintf(stderr, "FAIL %s\n", name);
    } else {
      ++tests_passed;
      printf("ok %s\n", name);
    }
    fflush(stdout);
  }
  fclose(f);
  rmdir(temp_dir);
  if (rows < (argc == 2 ? 10 : argc - 2)) {
    printf("FAIL: only %d meshes found in %s\n", rows, manifest);
    ++tests_failed;
  }
  FINISH();
}
