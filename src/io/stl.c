/*
 * STL reader and writer. Binary and ascii are told apart by content and
 * size, not by the word "solid" alone (binary files often start with it): a
 * file whose size is exactly 84 + 50 * (its triangle count) is binary;
 * otherwise one that starts with "solid" and has no NUL byte in its first
 * kilobyte is ascii; anything else is a binary file whose size and count
 * disagree. STL stores every triangle separately: the reader emits three
 * vertices per triangle and leaves welding to clean-up. Facets of more than
 * three vertices are fan-triangulated. The writer writes binary STL.
 */
#include "io/io.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static mco_result expect(mco_text *t, const char *word) {
  mco_text_skip_space(t);
  if (!mco_text_word(t, word)) return mco_text_fail(t, "expected '%s'", word);
  t->p += strlen(word);
  return MCO_OK;
}

static mco_result read_ascii(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                             mco_error *error) {
  mco_text t;
  mco_text_init(&t, data, size, name, error);
  mco_builder b;
  memset(&b, 0, sizeof b);
  mco_result res = MCO_OK;
  int solids = 0;
  for (;;) {
    mco_text_skip_space(&t);
    if (t.p >= t.end) break;
    if (!mco_text_word(&t, "solid")) {
      res = mco_text_fail(&t, solids ? "expected 'solid' or end of file" : "expected 'solid'");
      break;
    }
    ++solids;
    mco_text_next_line(&t); /* the solid's name */
    for (;;) {
      mco_text_skip_space(&t);
      if (mco_text_word(&t, "endsolid")) {
        mco_text_next_line(&t);
        break;
      }
      if (t.p >= t.end) {
        res = mco_text_fail(&t, "file ends inside a solid (no 'endsolid')");
        break;
      }
      if ((res = expect(&t, "facet")) != MCO_OK) break;
      mco_text_next_line(&t); /* normal: recomputed from the vertices, so ignored */
      if ((res = expect(&t, "outer")) != MCO_OK || (res = expect(&t, "loop")) != MCO_OK) break;
      b.polygon.size = 0;
      for (;;) {
        mco_text_skip_space(&t);
        if (mco_text_word(&t, "endloop")) {
          t.p += 7;
          break;
        }
        if ((res = expect(&t, "vertex")) != MCO_OK) break;
        if (!mco_vec_f64_grow(&b.positions, 3) || !mco_vec_u32_grow(&b.polygon, 1)) {
          res = mco_fail(error, MCO_ERROR_OUT_OF_MEMORY, name, t.line, -1, "out of memory");
          break;
        }
        double *out = b.positions.data + b.positions.size;
        for (int c = 0; c < 3 && res == MCO_OK; ++c)
          res = mco_text_real(&t, 0, &out[c], "a coordinate");
        if (res != MCO_OK) break;
        if (b.positions.size / 3 >= MCO_MAX_ELEMENTS) {
          res = mco_fail(error, MCO_ERROR_TOO_LARGE, name, t.line, -1, "too many vertices");
          break;
        }
        b.polygon.data[b.polygon.size++] = (uint32_t)(b.positions.size / 3);
        b.positions.size += 3;
      }
      if (res != MCO_OK) break;
      if (b.polygon.size < 3) {
        res = mco_text_fail(&t, "facet has %zu vertices (at least 3 needed)", b.polygon.size);
        break;
      }
      if (!mco_builder_emit_polygon(&b)) {
        res = mco_fail(error, MCO_ERROR_OUT_OF_MEMORY, name, t.line, -1, "out of memory");
        break;
      }
      if ((res = expect(&t, "endfacet")) != MCO_OK) break;
    }
    if (res != MCO_OK) break;
  }
  if (res != MCO_OK) {
    mco_builder_free(&b);
    return res;
  }
  return mco_builder_finish(&b, mesh, name, error);
}

static mco_result read_binary(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                              mco_error *error) {
  uint32_t count;
  memcpy(&count, data + 80, 4);
  uint64_t need = 84 + 50 * (uint64_t)count;
  if (need != size)
    return mco_fail(error, MCO_ERROR_PARSE, name, 0, 80,
                    "binary STL declares %u triangles (%llu bytes) but the file has %zu bytes",
                    count, (unsigned long long)need, size);
  if ((uint64_t)count * 3 > MCO_MAX_ELEMENTS)
    return mco_fail(error, MCO_ERROR_TOO_LARGE, name, 0, 80, "too many triangles");
  mco_result res = mco_mesh_alloc(mesh, count * 3, count);
  if (res != MCO_OK) return mco_fail(error, res, name, 0, -1, "out of memory");
  for (uint32_t f = 0; f < count; ++f) {
    const uint8_t *rec = data + 84 + 50 * (size_t)f + 12;
    float xyz[9];
    memcpy(xyz, rec, 36);
    for (int k = 0; k < 9; ++k) {
      if (!isfinite(xyz[k])) {
        mco_mesh_free(mesh);
        return mco_fail(error, MCO_ERROR_PARSE, name, 0, (int64_t)(rec - data) + 4 * k,
                        "triangle %u has a coordinate that is not finite", f);
      }
      mesh->positions[9 * (size_t)f + (size_t)k] = (double)xyz[k];
    }
    for (int k = 0; k < 3; ++k) mesh->indices[3 * (size_t)f + (size_t)k] = 3 * f + (uint32_t)k;
  }
  return MCO_OK;
}

mco_result mco_read_stl(const uint8_t *data, size_t size, const char *name, mco_mesh *mesh,
                        mco_error *error) {
  if (size == 0) return mco_fail(error, MCO_ERROR_PARSE, name, 0, 0, "file is empty");
  if (size >= 84) {
    uint32_t count;
    memcpy(&count, data + 80, 4);
    if (84 + 50 * (uint64_t)count == size) return read_binary(data, size, name, mesh, error);
  }
  size_t lead = 0;
  while (lead < size &&
         (data[lead] == ' ' || data[lead] == '\t' || data[lead] == '\r' || data[lead] == '\n'))
    ++lead;
  size_t probe = size < 1024 ? size : 1024;
  int textual = size - lead >= 5 && memcmp(data + lead, "solid", 5) == 0 && !memchr(data, 0, probe);
  if (textual) {
    mco_result r = read_ascii(data, size, name, mesh, error);
    if (r != MCO_ERROR_PARSE || size < 84 || !error) return r;
    /* it may be a binary file whose header starts with "solid" and whose
       triangle count disagrees with its size: say both */
    uint32_t count;
    memcpy(&count, data + 80, 4);
    char ascii_message[sizeof error->message];
    snprintf(ascii_message, sizeof ascii_message, "%s", error->message);
    int64_t line = error->line;
    return mco_fail(
        error, MCO_ERROR_PARSE, name, line, error->offset,
        "%s (read as ascii STL; as binary STL its count of %u triangles needs %llu bytes, "
        "the file has %zu)",
        ascii_message, count, (unsigned long long)(84 + 50 * (uint64_t)count), size);
  }
  if (size < 84)
    return mco_fail(
        error, MCO_ERROR_PARSE, name, 0, (int64_t)size,
        "neither ascii STL (no 'solid') nor binary STL (%zu bytes, the header alone takes 84)",
        size);
  return read_binary(data, size, name, mesh, error);
}

mco_result mco_write_stl(mco_out *out, const mco_mesh *mesh) {
  uint8_t header[84];
  memset(header, 0, sizeof header);
  snprintf((char *)header, 80, "binary STL written by meshcoarsen %s", MCO_VERSION_STRING);
  memcpy(header + 80, &mesh->face_count, 4);
  mco_out_write(out, header, 84);
  uint8_t rec[50];
  memset(rec, 0, sizeof rec);
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    const double *p[3];
    for (int k = 0; k < 3; ++k)
      p[k] = mesh->positions + 3 * (size_t)mesh->indices[3 * (size_t)f + (size_t)k];
    double u[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    double v[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    float values[12];
    for (int k = 0; k < 3; ++k) values[k] = len > 0 ? (float)(n[k] / len) : 0.0f;
    for (int k = 0; k < 9; ++k) values[3 + k] = (float)p[k / 3][k % 3];
    memcpy(rec, values, 48);
    mco_out_write(out, rec, 50);
  }
  return MCO_OK;
}
