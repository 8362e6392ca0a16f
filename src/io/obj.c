/*
 * Wavefront OBJ reader and writer: `v` and `f` statements only. Face corners
 * may be written i, i/j, i//k or i/j/k; negative indices count back from the
 * last vertex defined so far. Polygons are fan-triangulated; every other
 * statement (vt, vn, g, o, s, usemtl, l, ...) is ignored. An empty file or
 * one with a NUL byte (not text) is refused.
 */
#include "io/io.h"

#include <string.h>

/* The reader's state: the text, the mesh so far, and the largest positive
   index (it may refer to a vertex defined later: checked at the end,
   against the line where it appeared). */
typedef struct obj_reader {
  mco_text t;
  mco_builder b;
  int64_t max_index, max_line, max_offset;
} obj_reader;

/* "v x y z [w] [colours]": the vertex (what follows z is ignored). */
static mco_result read_vertex(obj_reader *r) {
  mco_builder *b = &r->b;
  r->t.p += 1;
  if (!mco_vec_f64_grow(&b->positions, 3)) return mco_text_out_of_memory(&r->t);
  double *out = b->positions.data + b->positions.size;
  mco_result res = MCO_OK;
  for (int k = 0; k < 3 && res == MCO_OK; ++k)
    res = mco_text_real(&r->t, 0, &out[k], k == 0 ? "vertex x" : k == 1 ? "vertex y" : "vertex z");
  if (res != MCO_OK) return res;
  if (b->positions.size / 3 >= MCO_MAX_ELEMENTS)
    return mco_fail(r->t.error, MCO_ERROR_TOO_LARGE, r->t.name, r->t.line, -1,
                    "more than 2^32 - 2 vertices");
  b->positions.size += 3;
  return MCO_OK;
}

/* One corner of a face, i, i/j, i//k or i/j/k, as a vertex index from 0
   into *index (negative i counts back from the `defined` vertices). */
static mco_result read_corner(obj_reader *r, uint64_t defined, int64_t *index) {
  mco_text *t = &r->t;
  int64_t at = mco_text_offset(t);
  mco_result res = mco_text_integer(t, index, "a vertex index");
  if (res != MCO_OK) return res;
  if (*index == 0) {
    t->p = t->begin + at;
    return mco_text_fail(t, "vertex index 0 (OBJ indices start at 1)");
  }
  if (*index < 0) {
    if ((uint64_t)(-*index) > defined) {
      t->p = t->begin + at;
      return mco_text_fail(t,
                           "relative vertex index %lld reaches before the first vertex (%llu "
                           "defined)",
                           (long long)*index, (unsigned long long)defined);
    }
    *index = (int64_t)defined + *index;
  } else {
    *index -= 1;
    if ((uint64_t)*index >= MCO_MAX_ELEMENTS) {
      t->p = t->begin + at;
      return mco_text_fail(t, "vertex index %lld is too large", (long long)*index + 1);
    }
    if (*index > r->max_index) r->max_index = *index, r->max_line = t->line, r->max_offset = at;
  }
  /* skip /texture/normal parts */
  for (int part = 0; part < 2 && t->p < t->end && *t->p == '/'; ++part) {
    ++t->p;
    if (t->p < t->end && *t->p == '/') continue;
    int64_t ignored;
    if (t->p < t->end && (*t->p == '-' || *t->p == '+' || (*t->p >= '0' && *t->p <= '9'))) {
      res = mco_text_integer(t, &ignored, "a texture or normal index");
      if (res != MCO_OK) return res;
    }
  }
  if (t->p < t->end &&
      !(*t->p == ' ' || *t->p == '\t' || *t->p == '\r' || *t->p == '\n' || *t->p == '#'))
    return mco_text_fail(t, "unexpected character '%c' in a face corner", *t->p);
  return MCO_OK;
}

/* "f c1 c2 c3 ...": the polygon, as a fan of triangles. */
static mco_result read_face(obj_reader *r) {
  mco_builder *b = &r->b;
  r->t.p += 1;
  b->polygon.size = 0;
  uint64_t defined = b->positions.size / 3;
  for (;;) {
    mco_text_skip_blanks(&r->t);
    if (mco_text_at_line_end(&r->t)) break;
    int64_t index = 0;
    mco_result res = read_corner(r, defined, &index);
    if (res != MCO_OK) return res;
    if (!mco_vec_u32_grow(&b->polygon, 1)) return mco_text_out_of_memory(&r->t);
    b->polygon.data[b->polygon.size++] = (uint32_t)index;
  }
  if (b->polygon.size < 3)
    return mco_text_fail(&r->t, "face has %zu vertices (at least 3 needed)", b->polygon.size);
  if (!mco_builder_emit_polygon(b)) return mco_text_out_of_memory(&r->t);
  if (b->indices.size / 3 > MCO_MAX_ELEMENTS)
    return mco_fail(r->t.error, MCO_ERROR_TOO_LARGE, r->t.name, r->t.line, -1,
                    "more than 2^32 - 2 faces");
  return MCO_OK;
}

mco_result mco_read_obj(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                        mco_error *error) {
  if (size == 0) return mco_fail(error, MCO_ERROR_PARSE, name, 0, 0, "file is empty");
  const uint8_t *nul = (const uint8_t *)memchr(data, 0, size);
  if (nul) {
    int64_t line = 1;
    for (const uint8_t *q = data; q < nul; ++q) line += *q == '\n';
    return mco_fail(error, MCO_ERROR_PARSE, name, line, (int64_t)(nul - data),
                    "NUL byte: not a text file");
  }
  obj_reader r;
  memset(&r, 0, sizeof r);
  mco_text_init(&r.t, data, size, name, error);
  r.max_index = -1;
  /* a vertex line takes at least 8 bytes, a face line at least 8 */
  if (!mco_vec_f64_reserve(&r.b.positions, size / 8 * 3 / 4 + 16))
    return mco_text_out_of_memory(&r.t);
  mco_result res = MCO_OK;
  while (res == MCO_OK && r.t.p < r.t.end) {
    mco_text_skip_blanks(&r.t);
    if (mco_text_word(&r.t, "v"))
      res = read_vertex(&r);
    else if (mco_text_word(&r.t, "f"))
      res = read_face(&r);
    if (res == MCO_OK) mco_text_next_line(&r.t);
  }
  if (res == MCO_OK && r.max_index >= (int64_t)(r.b.positions.size / 3))
    res = mco_fail(error, MCO_ERROR_PARSE, name, r.max_line, r.max_offset,
                   "face uses vertex %lld, but the file defines only %zu vertices",
                   (long long)r.max_index + 1, r.b.positions.size / 3);
  if (res != MCO_OK) {
    mco_builder_free(&r.b);
    return res;
  }
  return mco_builder_finish(&r.b, mesh, name, error);
}

mco_result mco_write_obj(mco_out *out, const mco_mesh *mesh) {
  mco_out_printf(out, "# written by meshcoarsen %s\n# %u vertices, %u faces\n", MCO_VERSION_STRING,
                 mesh->vertex_count, mesh->face_count);
  mco_out_positions(out, mesh, "v ", 0);
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    const uint32_t *t = mesh->indices + 3 * (size_t)f;
    mco_out_printf(out, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
  }
  return MCO_OK;
}
