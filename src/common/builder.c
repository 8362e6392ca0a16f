/*
 * The mesh builder the readers share: positions and triangles appended as
 * they are read (polygons as fans), every index checked against the vertex
 * count before the mesh is handed over.
 */
#include "common/common.h"

#include <stdlib.h>
#include <string.h>

void mco_builder_free(mco_builder *b) {
  free(b->positions.data);
  free(b->indices.data);
  free(b->polygon.data);
  memset(b, 0, sizeof *b);
}

int mco_builder_emit_polygon(mco_builder *b) {
  size_t n = b->polygon.size;
  if (n < 3) return 1;
  if (!mco_vec_u32_grow(&b->indices, 3 * (n - 2))) return 0;
  const uint32_t *p = b->polygon.data;
  uint32_t *out = b->indices.data + b->indices.size;
  for (size_t i = 1; i + 1 < n; ++i) {
    *out++ = p[0];
    *out++ = p[i];
    *out++ = p[i + 1];
  }
  b->indices.size += 3 * (n - 2);
  return 1;
}

mco_result mco_builder_finish(mco_builder *b, mco_mesh *mesh, const char *name, mco_error *error) {
  size_t vertices = b->positions.size / 3, faces = b->indices.size / 3;
  if (vertices > MCO_MAX_ELEMENTS || faces > MCO_MAX_ELEMENTS) {
    mco_builder_free(b);
    return mco_fail(error, MCO_ERROR_TOO_LARGE, name, 0, -1,
                    "%zu vertices and %zu faces exceed the limit of 2^32 - 2", vertices, faces);
  }
  for (size_t i = 0; !b->indices_checked && i < b->indices.size; ++i) {
    if (b->indices.data[i] >= vertices) {
      uint32_t bad = b->indices.data[i];
      mco_builder_free(b);
      return mco_fail(error, MCO_ERROR_PARSE, name, 0, -1,
                      "face %zu uses vertex %u, but the file has only %zu vertices", i / 3, bad,
                      vertices);
    }
  }
  memset(mesh, 0, sizeof *mesh);
  mesh->vertex_count = (uint32_t)vertices;
  mesh->face_count = (uint32_t)faces;
  mesh->positions = b->positions.data ? b->positions.data : (double *)malloc(sizeof(double));
  mesh->indices = b->indices.data ? b->indices.data : (uint32_t *)malloc(sizeof(uint32_t));
  b->positions.data = NULL;
  b->indices.data = NULL;
  mco_builder_free(b);
  if (!mesh->positions || !mesh->indices) {
    mco_mesh_free(mesh);
    return mco_fail(error, MCO_ERROR_OUT_OF_MEMORY, name, 0, -1, "out of memory");
  }
  return MCO_OK;
}
