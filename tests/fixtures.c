/*
 * The small meshes and helpers the unit tests share (fixtures.h).
 */
#include "fixtures.h"
#include "common/common.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

mco_mesh make_mesh(const double *positions, uint32_t vertex_count, const uint32_t *indices,
                   uint32_t face_count) {
  mco_mesh m;
  if (mco_mesh_alloc(&m, vertex_count, face_count) != MCO_OK) abort();
  memcpy(m.positions, positions, sizeof(double) * 3 * vertex_count);
  memcpy(m.indices, indices, sizeof(uint32_t) * 3 * face_count);
  return m;
}

const double tet_p[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};

const uint32_t tet_f[12] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};

int count_same_direction_edges(const mco_mesh *m) {
  int same = 0;
  for (uint32_t f = 0; f < m->face_count; ++f)
    for (uint32_t g = f + 1; g < m->face_count; ++g)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (m->indices[3 * f + i] == m->indices[3 * g + j] &&
              m->indices[3 * f + (i + 1) % 3] == m->indices[3 * g + (j + 1) % 3])
            ++same;
  return same;
}

mco_mesh make_torus(int n, int k) {
  mco_mesh m;
  if (mco_mesh_alloc(&m, (uint32_t)(n * k), (uint32_t)(2 * n * k)) != MCO_OK) abort();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      double u = 2 * MCO_PI * i / n, v = 2 * MCO_PI * j / k;
      double *q = m.positions + 3 * (i * k + j);
      q[0] = (2 + cos(v)) * cos(u), q[1] = (2 + cos(v)) * sin(u), q[2] = sin(v);
      uint32_t a = (uint32_t)(i * k + j), b = (uint32_t)(((i + 1) % n) * k + j);
      uint32_t c = (uint32_t)(((i + 1) % n) * k + (j + 1) % k), d = (uint32_t)(i * k + (j + 1) % k);
      uint32_t *t = m.indices + 6 * (i * k + j);
      t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
    }
  return m;
}

mco_result read_text(const char *text, mco_format format, mco_mesh *m, mco_error *e) {
  return mco_read_memory(text, strlen(text), format, 0, "test", m, e);
}

int brackets_balance(const char *text) {
  int depth = 0, in_string = 0;
  for (const char *c = text; *c; ++c) {
    if (in_string) {
      if (*c == '\\' && c[1])
        ++c;
      else if (*c == '"')
        in_string = 0;
      continue;
    }
    if (*c == '"')
      in_string = 1;
    else if (*c == '{' || *c == '[')
      ++depth;
    else if (*c == '}' || *c == ']') {
      if (--depth < 0) return 0;
      if (depth == 0 && c[1]) return 0; /* one object, nothing after it */
    }
  }
  return depth == 0 && !in_string;
}
