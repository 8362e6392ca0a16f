/*
 * libFuzzer entry point for the coarsening: the input's bytes make a small
 * mesh and a vertex count n in its range, and mco_coarsen must either give
 * exactly n vertices, every one used, no non-manifold edge or vertex, no
 * degenerate or duplicate face and one consistent orientation (a clean-up
 * of the output flips nothing), or one of the documented refusals of the
 * input itself (nothing left after clean-up). MCO_ERROR_INTERNAL, a broken
 * promise, a crash, a leak or undefined behaviour is a finding.
 *
 * The first byte picks the mesh: a triangle soup straight from the bytes
 * (positions on a coarse grid, so that welding, duplicates and zero-area
 * faces are frequent), a torus of a size the bytes give, or the built-in
 * demo surface at a low resolution; the last two are then damaged by the
 * following bytes, one operation per byte pair: faces deleted, flipped or
 * duplicated, vertices welded or jittered, tiny components added. Two
 * bytes give n within the range, at most 160.
 */
#include "meshcoarsen.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { MAX_VERTICES = 4096, MAX_FACES = 8192, MAX_N = 160 };

typedef struct reader {
  const uint8_t *data;
  size_t size, at;
} reader;

static unsigned next_byte(reader *r) { return r->at < r->size ? r->data[r->at++] : 0; }
static int more(const reader *r) { return r->at < r->size; }

static void violated(const char *what, unsigned long long a, unsigned long long b) {
  fprintf(stderr, "fuzz_coarsen: invariant violated: %s (%llu, %llu)\n", what, a, b);
  abort();
}

typedef struct soup {
  double positions[3 * MAX_VERTICES];
  uint32_t indices[3 * MAX_FACES];
  uint32_t vertex_count, face_count;
} soup;

static int add_vertex(soup *s, double x, double y, double z) {
  if (s->vertex_count == MAX_VERTICES) return -1;
  double *p = s->positions + 3 * (size_t)s->vertex_count;
  p[0] = x, p[1] = y, p[2] = z;
  return (int)s->vertex_count++;
}

static void add_face(soup *s, uint32_t a, uint32_t b, uint32_t c) {
  if (s->face_count == MAX_FACES) return;
  uint32_t *t = s->indices + 3 * (size_t)s->face_count++;
  t[0] = a, t[1] = b, t[2] = c;
}

static void make_raw(soup *s, reader *r) {
  uint32_t V = 4 + next_byte(r) % 60;
  for (uint32_t v = 0; v < V; ++v)
    add_vertex(s, next_byte(r) % 16, next_byte(r) % 16, next_byte(r) % 16);
  while (more(r) && s->face_count < 400)
    add_face(s, next_byte(r) % V, next_byte(r) % V, next_byte(r) % V);
}

static void make_torus(soup *s, reader *r) {
  uint32_t u = 3 + next_byte(r) % 14, v = 3 + next_byte(r) % 14;
  double R = 2 + next_byte(r) % 4, t = 0.25 + 0.25 * (next_byte(r) % 4);
  for (uint32_t i = 0; i < u; ++i)
    for (uint32_t j = 0; j < v; ++j) {
      double a = 6.283185307179586 * i / u, b = 6.283185307179586 * j / v;
      add_vertex(s, (R + t * cos(b)) * cos(a), (R + t * cos(b)) * sin(a), t * sin(b));
    }
  for (uint32_t i = 0; i < u; ++i)
    for (uint32_t j = 0; j < v; ++j) {
      uint32_t p = i * v + j, q = ((i + 1) % u) * v + j, w = i * v + (j + 1) % v,
               x = ((i + 1) % u) * v + (j + 1) % v;
      add_face(s, p, q, x);
      add_face(s, p, x, w);
    }
}

static void make_demo(soup *s, reader *r) {
  mco_demo_options o = {16 + next_byte(r) % 5, next_byte(r)};
  mco_mesh m;
  if (mco_demo_mesh(&o, &m) != MCO_OK) return;
  if (m.vertex_count <= MAX_VERTICES && m.face_count <= MAX_FACES) {
    memcpy(s->positions, m.positions, 24 * (size_t)m.vertex_count);
    memcpy(s->indices, m.indices, 12 * (size_t)m.face_count);
    s->vertex_count = m.vertex_count;
    s->face_count = m.face_count;
  }
  mco_mesh_free(&m);
}

/* One damage per byte pair: the first says what, the second where. */
static void damage(soup *s, reader *r) {
  while (more(r) && s->face_count && s->vertex_count) {
    unsigned what = next_byte(r) % 6, where = next_byte(r) | next_byte(r) << 8;
    uint32_t f = where % s->face_count, v = where % s->vertex_count;
    uint32_t *t = s->indices + 3 * (size_t)f;
    double *p = s->positions + 3 * (size_t)v;
    switch (what) {
      case 0: /* delete a face */
        memmove(t, t + 3, 12 * (size_t)(s->face_count - f - 1));
        s->face_count--;
        break;
      case 1: { /* flip a face */
        uint32_t x = t[1];
        t[1] = t[2], t[2] = x;
        break;
      }
      case 2: /* duplicate a face */ add_face(s, t[0], t[2], t[1]); break;
      case 3: /* weld a vertex onto the next one's position */
        memcpy(p, s->positions + 3 * (size_t)((v + 1) % s->vertex_count), 3 * sizeof(double));
        break;
      case 4: /* jitter a vertex */ p[where % 3] += ((double)(where >> 4) - 2048) * 1e-4; break;
      default: { /* a tiny component: a triangle or a tetrahedron somewhere */
        double x = p[0] + 0.01 * (where % 7), y = p[1] + 0.01, z = p[2] + 0.01 * (where % 5);
        double e = 1e-3 * (1 + where % 50);
        int a = add_vertex(s, x, y, z), b = add_vertex(s, x + e, y, z),
            c = add_vertex(s, x, y + e, z), d = add_vertex(s, x, y, z + e);
        if (a < 0 || b < 0 || c < 0 || d < 0) return;
        add_face(s, (uint32_t)a, (uint32_t)c, (uint32_t)b);
        if (where & 1) {
          add_face(s, (uint32_t)a, (uint32_t)b, (uint32_t)d);
          add_face(s, (uint32_t)b, (uint32_t)c, (uint32_t)d);
          add_face(s, (uint32_t)c, (uint32_t)a, (uint32_t)d);
        }
      }
    }
  }
}

static void check_output(const mco_mesh *out, uint32_t n) {
  mco_mesh_stats s;
  if (mco_mesh_stats_compute(out, &s) != MCO_OK) violated("stats of the output", 0, 0);
  if (s.vertices != n || s.referenced_vertices != n)
    violated("exactly n vertices, every one used", s.referenced_vertices, n);
  if (s.nonmanifold_edges || s.nonmanifold_vertices)
    violated("manifold", s.nonmanifold_edges, s.nonmanifold_vertices);
  if (s.degenerate_faces || s.duplicate_faces)
    violated("no degenerate or duplicate face", s.degenerate_faces, s.duplicate_faces);
  for (size_t i = 0; i < 3 * (size_t)out->vertex_count; ++i)
    if (!isfinite(out->positions[i])) violated("finite positions", i / 3, i % 3);
  mco_mesh again;
  mco_clean_report cr;
  if (mco_clean(out, NULL, &again, &cr) != MCO_OK) violated("the output cleans", 0, 0);
  if (cr.flipped_faces || cr.orientation_cuts)
    violated("one orientation", cr.flipped_faces, cr.orientation_cuts);
  if (again.vertex_count != n) violated("clean-up keeps every vertex", again.vertex_count, n);
  mco_clean_report_free(&cr);
  mco_mesh_free(&again);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static soup s;
  reader r = {data, size, 0};
  s.vertex_count = s.face_count = 0;
  unsigned kind = next_byte(&r) % 3;
  unsigned pick = next_byte(&r) | next_byte(&r) << 8;
  if (kind == 0)
    make_raw(&s, &r);
  else if (kind == 1)
    make_torus(&s, &r);
  else
    make_demo(&s, &r);
  if (kind) damage(&s, &r);
  mco_mesh mesh = {s.vertex_count, s.face_count, s.positions, s.indices};
  uint32_t n_min = 0, n_max = 0;
  mco_result r0 = mco_coarsen_range(&mesh, NULL, &n_min, &n_max);
  if (r0 == MCO_ERROR_EMPTY) return 0; /* nothing left after clean-up: documented */
  if (r0 != MCO_OK) violated("the range of a mesh in memory", (unsigned)r0, 0);
  if (n_min > n_max) violated("n_min <= n_max", n_min, n_max);
  uint32_t top = n_max < MAX_N ? n_max : MAX_N;
  if (top < n_min) return 0;
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = n_min + pick % (top - n_min + 1);
  o.min_handle = (pick >> 12) % 3 == 0 ? -1 : 0; /* every handle kept, or the default */
  const char *dump = getenv("MCO_FUZZ_DUMP");    /* to look at a failing input with the program */
  if (dump) {
    fprintf(stderr, "fuzz_coarsen: n %u, min_handle %g, mesh in %s\n", o.n, o.min_handle, dump);
    mco_write(dump, &mesh, NULL, NULL);
  }
  mco_mesh out;
  mco_coarsen_report report;
  mco_result res = mco_coarsen(&mesh, &o, &out, &report);
  if (res == MCO_OK) {
    if (report.n != o.n) violated("report.n", report.n, o.n);
    check_output(&out, o.n);
    mco_mesh_free(&out);
  } else {
    violated(mco_result_name(res), (unsigned)res, o.n);
  }
  mco_coarsen_report_free(&report);
  return 0;
}
