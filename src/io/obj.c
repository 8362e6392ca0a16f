/*
 * Wavefront OBJ reader and writer: `v` and `f` statements only. Face corners
 * may be written i, i/j, i//k or i/j/k; negative indices count back from the
 * last vertex defined so far. Polygons are fan-triangulated; every other
 * statement (vt, vn, g, o, s, usemtl, l, ...) is ignored. An empty file or
 * one with a NUL byte (not text) is refused.
 */
#include "io/io.h"

#include <string.h>

static int is_word(const mco_text *t, const char *word) {
  size_t n = strlen(word);
  if ((size_t)(t->end - t->p) < n || memcmp(t->p, word, n) != 0) return 0;
  if ((size_t)(t->end - t->p) == n) return 1;
  char c = t->p[n];
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

mco_result mco_read_obj(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                        mco_error *error) {
  if (size == 0) return mco_fail(error, MCO_ERROR_PARSE, name, 0, 0, "file is empty");
  mco_text t;
  mco_text_init(&t, data, size, name, error);
  const uint8_t *nul = (const uint8_t *)memchr(data, 0, size);
  if (nul) {
    int64_t line = 1;
    for (const uint8_t *q = data; q < nul; ++q) line += *q == '\n';
    return mco_fail(error, MCO_ERROR_PARSE, name, line, (int64_t)(nul - data),
                    "NUL byte: not a text file");
  }
  mco_builder b;
  memset(&b, 0, sizeof b);
  /* a vertex line takes at least 8 bytes, a face line at least 8 */
  if (!mco_vec_f64_reserve(&b.positions, size / 8 * 3 / 4 + 16)) return mco_text_out_of_memory(&t);
  mco_result res = MCO_OK;
  /* positive indices may refer to vertices defined later; the largest one is
     checked at the end, against the line where it appeared */
  int64_t max_index = -1, max_line = 0, max_offset = 0;
  while (t.p < t.end) {
    mco_text_skip_blanks(&t);
    if (is_word(&t, "v")) {
      t.p += 1;
      if (!mco_vec_f64_grow(&b.positions, 3)) {
        res = mco_text_out_of_memory(&t);
        break;
      }
      double *out = b.positions.data + b.positions.size;
      for (int k = 0; k < 3 && res == MCO_OK; ++k)
        res = mco_text_real(&t, 0, &out[k], k == 0 ? "vertex x" : k == 1 ? "vertex y" : "vertex z");
      if (res != MCO_OK) break;
      if (b.positions.size / 3 >= MCO_MAX_ELEMENTS) {
        res = mco_fail(error, MCO_ERROR_TOO_LARGE, name, t.line, -1, "more than 2^32 - 2 vertices");
        break;
      }
      b.positions.size += 3;
      /* an optional w and colours may follow; they are ignored */
    } else if (is_word(&t, "f")) {
      t.p += 1;
      b.polygon.size = 0;
      uint64_t defined = b.positions.size / 3;
      for (;;) {
        mco_text_skip_blanks(&t);
        if (mco_text_at_line_end(&t)) break;
        int64_t index = 0;
        int64_t at = mco_text_offset(&t);
        res = mco_text_integer(&t, &index, "a vertex index");
        if (res != MCO_OK) break;
        if (index == 0) {
          t.p = t.begin + at;
          res = mco_text_fail(&t, "vertex index 0 (OBJ indices start at 1)");
          break;
        }
        if (index < 0) {
          if ((uint64_t)(-index) > defined) {
            t.p = t.begin + at;
            res = mco_text_fail(
                &t, "relative vertex index %lld reaches before the first vertex (%llu defined)",
                (long long)index, (unsigned long long)defined);
            break;
          }
          index = (int64_t)defined + index;
        } else {
          index -= 1;
          if ((uint64_t)index >= MCO_MAX_ELEMENTS) {
            t.p = t.begin + at;
            res = mco_text_fail(&t, "vertex index %lld is too large", (long long)index + 1);
            break;
          }
          if (index > max_index) max_index = index, max_line = t.line, max_offset = at;
        }
        /* skip /texture/normal parts */
        for (int part = 0; part < 2 && t.p < t.end && *t.p == '/'; ++part) {
          ++t.p;
          if (t.p < t.end && *t.p == '/') continue;
          int64_t ignored;
          if (t.p < t.end && (*t.p == '-' || *t.p == '+' || (*t.p >= '0' && *t.p <= '9'))) {
            res = mco_text_integer(&t, &ignored, "a texture or normal index");
            if (res != MCO_OK) break;
          }
        }
        if (res != MCO_OK) break;
        if (t.p < t.end &&
            !(*t.p == ' ' || *t.p == '\t' || *t.p == '\r' || *t.p == '\n' || *t.p == '#')) {
          res = mco_text_fail(&t, "unexpected character '%c' in a face corner", *t.p);
          break;
        }
        if (!mco_vec_u32_grow(&b.polygon, 1)) {
          res = mco_text_out_of_memory(&t);
          break;
        }
        b.polygon.data[b.polygon.size++] = (uint32_t)index;
      }
      if (res != MCO_OK) break;
      if (b.polygon.size < 3) {
        res = mco_text_fail(&t, "face has %zu vertices (at least 3 needed)", b.polygon.size);
        break;
      }
      if (!mco_builder_emit_polygon(&b)) {
        res = mco_text_out_of_memory(&t);
        break;
      }
      if (b.indices.size / 3 > MCO_MAX_ELEMENTS) {
        res = mco_fail(error, MCO_ERROR_TOO_LARGE, name, t.line, -1, "more than 2^32 - 2 faces");
        break;
      }
    }
    mco_text_next_line(&t);
  }
  if (res == MCO_OK && max_index >= (int64_t)(b.positions.size / 3))
    res = mco_fail(error, MCO_ERROR_PARSE, name, max_line, max_offset,
                   "face uses vertex %lld, but the file defines only %zu vertices",
                   (long long)max_index + 1, b.positions.size / 3);
  if (res != MCO_OK) {
    mco_builder_free(&b);
    return res;
  }
  return mco_builder_finish(&b, mesh, name, error);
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
