/*
 * libFuzzer entry point for the readers: feeds the input to mco_read_memory
 * as the format given by MCO_FUZZ_FORMAT (gzip-compressed when MCO_FUZZ_GZIP
 * is 1) and aborts when a result breaks the library's promises: on success
 * every index must be below the vertex count and every coordinate finite; on
 * failure the mesh must be zeroed and the error must carry the result and a
 * message. Also built into the replay programs (see replay.c).
 */
#include "meshcoarsen.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef MCO_FUZZ_FORMAT
#error "define MCO_FUZZ_FORMAT (MCO_FORMAT_PLY, _OBJ, _OFF or _STL)"
#endif
#ifndef MCO_FUZZ_GZIP
#define MCO_FUZZ_GZIP 0
#endif

#define FUZZ_NAME "fuzz-input"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void violated(const char *what, unsigned long long a, unsigned long long b) {
  fprintf(stderr, "fuzz_reader: invariant violated: %s (%llu, %llu)\n", what, a, b);
  abort();
}

static void check_success(const mco_mesh *mesh) {
  if (mesh->vertex_count > 0xfffffffeu || mesh->face_count > 0xfffffffeu)
    violated("counts within 2^32 - 2", mesh->vertex_count, mesh->face_count);
  if ((mesh->vertex_count && !mesh->positions) || (mesh->face_count && !mesh->indices))
    violated("arrays present", mesh->vertex_count, mesh->face_count);
  size_t corners = (size_t)mesh->face_count * 3;
  for (size_t i = 0; i < corners; ++i)
    if (mesh->indices[i] >= mesh->vertex_count)
      violated("index < vertex_count", mesh->indices[i], mesh->vertex_count);
  size_t coordinates = (size_t)mesh->vertex_count * 3;
  for (size_t i = 0; i < coordinates; ++i)
    if (!isfinite(mesh->positions[i])) violated("finite coordinate", i / 3, i % 3);
}

static void check_failure(mco_result r, const mco_mesh *mesh, const mco_error *error) {
  if ((unsigned)r >= MCO_RESULT_COUNT) violated("result in range", (unsigned)r, MCO_RESULT_COUNT);
  if (mesh->vertex_count || mesh->face_count || mesh->positions || mesh->indices)
    violated("mesh zeroed on failure", mesh->vertex_count, mesh->face_count);
  if (error->code != r) violated("error.code == result", (unsigned)error->code, (unsigned)r);
  if (!error->message[0]) violated("error has a message", (unsigned)r, 0);
  if (strcmp(error->file, FUZZ_NAME) != 0) violated("error names the input", (unsigned)r, 0);
  if (error->line < 0 || error->offset < -1) violated("line >= 0, offset >= -1", 0, 0);
  char text[1200], small[16];
  int n = mco_error_format(error, text, sizeof text);
  int m = mco_error_format(error, small, sizeof small);
  if (n <= 0 || n != m || strlen(small) != (size_t)(m < 15 ? m : 15))
    violated("mco_error_format length", (unsigned)n, (unsigned)m);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  mco_mesh mesh;
  mco_error error;
  memset(&mesh, 0x5a, sizeof mesh); /* the reader must overwrite it either way */
  memset(&error, 0x5a, sizeof error);
  /* no data may come as NULL: the API allows it when size is 0 */
  mco_result r = mco_read_memory(size ? data : NULL, size, MCO_FUZZ_FORMAT, MCO_FUZZ_GZIP,
                                 FUZZ_NAME, &mesh, &error);
  if (r == MCO_OK)
    check_success(&mesh);
  else
    check_failure(r, &mesh, &error);
  mco_mesh_free(&mesh);
  return 0;
}
