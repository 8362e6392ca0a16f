/*
 * OFF reader and writer (Geomview's object file format): the header keyword
 * with its optional prefixes (ST, C, N, 4, n), '#' comments, the counts
 * (vertices, faces and an optional edge count, possibly on the keyword's own
 * line), one vertex per line (anything after x y z, such as colours or
 * normals, is ignored) and one polygon per line (a trailing colour is
 * ignored). Polygons are fan-triangulated. After the last face only blanks and
 * comments may follow.
 */
#include "io/io.h"

#include <math.h>
#include <string.h>

/* Skips blanks, empty lines and comment lines. */
static void skip_to_data(mco_text *t) {
  for (;;) {
    mco_text_skip_blanks(t);
    if (t->p < t->end && (*t->p == '\n' || *t->p == '#')) {
      mco_text_next_line(t);
      continue;
    }
    return;
  }
}

/* The header: the keyword [ST][C][N][4][n]OFF (*homogeneous: 4, a w per
   vertex), nOFF's dimension (3 only), and the counts, checked against the
   bytes that remain. */
static mco_result read_header(mco_text *t, int *homogeneous, int64_t *vertices, int64_t *faces) {
  skip_to_data(t);
  const char *k = t->p;
  int ndim = 0;
  *homogeneous = 0;
  if (t->end - k >= 2 && k[0] == 'S' && k[1] == 'T') k += 2;
  if (k < t->end && *k == 'C') ++k;
  if (k < t->end && *k == 'N') ++k;
  if (k < t->end && *k == '4') *homogeneous = 1, ++k;
  if (k < t->end && *k == 'n') ndim = 1, ++k;
  if (t->end - k < 3 || memcmp(k, "OFF", 3) != 0 ||
      (t->end - k > 3 &&
       !(k[3] == ' ' || k[3] == '\t' || k[3] == '\r' || k[3] == '\n' || k[3] == '#')))
    return mco_text_fail(t, "not an OFF file (no OFF keyword)");
  t->p = k + 3;
  mco_text_skip_blanks(t);
  if (t->end - t->p >= 6 && memcmp(t->p, "BINARY", 6) == 0)
    return mco_text_fail(t, "binary OFF is not supported");
  int64_t edges = 0;
  mco_result res = MCO_OK;
  if (ndim) {
    int64_t dim = 0;
    skip_to_data(t);
    if ((res = mco_text_integer(t, &dim, "the dimension")) != MCO_OK) return res;
    if (dim != 3)
      return mco_text_fail(t, "only 3-dimensional nOFF is supported, not %lld", (long long)dim);
  }
  skip_to_data(t);
  if ((res = mco_text_integer(t, vertices, "the vertex count")) != MCO_OK) return res;
  skip_to_data(t);
  if ((res = mco_text_integer(t, faces, "the face count")) != MCO_OK) return res;
  mco_text_skip_blanks(t);
  if (!mco_text_at_line_end(t) && (res = mco_text_integer(t, &edges, "the edge count")) != MCO_OK)
    return res;
  if (*vertices < 0 || *faces < 0 || edges < 0) return mco_text_fail(t, "negative count");
  size_t remaining = (size_t)(t->end - t->p);
  if ((uint64_t)*vertices > remaining / 6 || (uint64_t)*faces > remaining / 8 ||
      (uint64_t)*vertices * 6 + (uint64_t)*faces * 8 > remaining)
    return mco_text_fail(
        t, "counts of %lld vertices and %lld faces need more than the %zu bytes that remain",
        (long long)*vertices, (long long)*faces, remaining);
  if ((uint64_t)*vertices > MCO_MAX_ELEMENTS)
    return mco_fail(t->error, MCO_ERROR_TOO_LARGE, t->name, t->line, -1, "too many vertices");
  mco_text_next_line(t);
  return MCO_OK;
}

/* Vertex v of `vertices`: x y z [w] (divided by w), the rest ignored. */
static mco_result read_vertex(mco_text *t, mco_builder *b, int homogeneous, int64_t v,
                              int64_t vertices) {
  skip_to_data(t);
  if (t->p >= t->end)
    return mco_text_fail(t, "file ends after %lld of %lld vertices", (long long)v,
                         (long long)vertices);
  double *out = b->positions.data + b->positions.size;
  mco_result res = MCO_OK;
  for (int c = 0; c < 3 && res == MCO_OK; ++c) res = mco_text_real(t, 0, &out[c], "a coordinate");
  if (res == MCO_OK && homogeneous) {
    double w = 1;
    res = mco_text_real(t, 0, &w, "the homogeneous coordinate");
    if (res == MCO_OK && w == 0) res = mco_text_fail(t, "homogeneous coordinate is 0");
    if (res == MCO_OK) out[0] /= w, out[1] /= w, out[2] /= w;
    if (res == MCO_OK && !(isfinite(out[0]) && isfinite(out[1]) && isfinite(out[2])))
      res = mco_text_fail(t, "vertex %lld is not finite after the division by w", (long long)v);
  }
  b->positions.size += 3;
  mco_text_next_line(t);
  return res;
}

/* Face f of `faces`: its size, then its vertex indices (a trailing colour
   ignored), as a fan of triangles. */
static mco_result read_face(mco_text *t, mco_builder *b, int64_t f, int64_t faces,
                            int64_t vertices) {
  skip_to_data(t);
  if (t->p >= t->end)
    return mco_text_fail(t, "file ends after %lld of %lld faces", (long long)f, (long long)faces);
  int64_t n = 0;
  mco_result res = mco_text_integer(t, &n, "a polygon size");
  if (res != MCO_OK) return res;
  if (n < 3 || (uint64_t)n > (size_t)(t->end - t->p) / 2)
    return mco_text_fail(t, "face %lld has an impossible size %lld", (long long)f, (long long)n);
  b->polygon.size = 0;
  if (!mco_vec_u32_reserve(&b->polygon, (size_t)n)) return mco_text_out_of_memory(t);
  for (int64_t i = 0; i < n; ++i) {
    int64_t index = 0;
    mco_text_skip_blanks(t);
    int64_t at = mco_text_offset(t);
    if ((res = mco_text_integer(t, &index, "a vertex index")) != MCO_OK) return res;
    if (index < 0 || index >= vertices) {
      t->p = t->begin + at;
      return mco_text_fail(t, "face %lld uses vertex %lld, outside 0..%lld", (long long)f,
                           (long long)index, (long long)vertices - 1);
    }
    b->polygon.data[b->polygon.size++] = (uint32_t)index;
  }
  if (!mco_builder_emit_polygon(b)) res = mco_text_out_of_memory(t);
  mco_text_next_line(t);
  return res;
}

mco_result mco_read_off(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                        mco_error *error) {
  if (size == 0) return mco_fail(error, MCO_ERROR_PARSE, name, 0, 0, "file is empty");
  mco_text t;
  mco_text_init(&t, data, size, name, error);
  int homogeneous = 0;
  int64_t vertices = 0, faces = 0;
  mco_result res = read_header(&t, &homogeneous, &vertices, &faces);
  if (res != MCO_OK) return res;
  mco_builder b;
  memset(&b, 0, sizeof b);
  if (!mco_vec_f64_reserve(&b.positions, (size_t)vertices * 3) ||
      !mco_vec_u32_reserve(&b.indices, (size_t)faces * 3))
    return mco_text_out_of_memory(&t);
  for (int64_t v = 0; v < vertices && res == MCO_OK; ++v)
    res = read_vertex(&t, &b, homogeneous, v, vertices);
  for (int64_t f = 0; f < faces && res == MCO_OK; ++f) res = read_face(&t, &b, f, faces, vertices);
  if (res == MCO_OK) {
    skip_to_data(&t);
    if (t.p < t.end)
      res = mco_text_fail(&t,
                          "data after the last face (the face count %lld is smaller than the data)",
                          (long long)faces);
  }
  if (res != MCO_OK) {
    mco_builder_free(&b);
    return res;
  }
  return mco_builder_finish(&b, mesh, name, error);
}

mco_result mco_write_off(mco_out *out, const mco_mesh *mesh) {
  mco_out_printf(out, "OFF\n# written by meshcoarsen %s\n%u %u 0\n", MCO_VERSION_STRING,
                 mesh->vertex_count, mesh->face_count);
  mco_out_positions(out, mesh, "", 0);
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    const uint32_t *t = mesh->indices + 3 * (size_t)f;
    mco_out_printf(out, "3 %u %u %u\n", t[0], t[1], t[2]);
  }
  return MCO_OK;
}
