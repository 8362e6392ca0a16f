/*
 * meshopt_driver: the peer of the coarsening's quality and speed benchmark
 * (bench_coarsen.sh). Reads a mesh (meshcoarsen's reader: PLY, OBJ, OFF,
 * STL), calls meshoptimizer's meshopt_simplify with a target index count of
 * 6 n, a target error of FLT_MAX and no options, drops the vertices no
 * triangle uses any more, and writes a binary PLY (meshcoarsen's writer).
 *
 *   meshopt_driver IN OUT N
 *
 * Exit status 0 on success, 1 on a failure (message on stderr), 2 on usage.
 */
#include "meshcoarsen.h"

#include <float.h>
#include <meshoptimizer.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: meshopt_driver IN OUT N\n");
    return 2;
  }
  char *end = NULL;
  unsigned long n = strtoul(argv[3], &end, 10);
  if (!end || *end || n == 0 || n > 0x2aaaaaaaul) {
    fprintf(stderr, "meshopt_driver: N must be a positive whole number\n");
    return 2;
  }
  mco_mesh mesh;
  mco_error error;
  if (mco_read(argv[1], &mesh, &error) != MCO_OK) {
    char text[1200];
    mco_error_format(&error, text, sizeof text);
    fprintf(stderr, "meshopt_driver: %s\n", text);
    return 1;
  }
  size_t V = mesh.vertex_count, I = 3 * (size_t)mesh.face_count;
  float *positions = (float *)malloc(3 * V * sizeof(float) + 1);
  unsigned int *indices = (unsigned int *)malloc(I * sizeof(unsigned int) + 1);
  unsigned int *remap = (unsigned int *)malloc(V * sizeof(unsigned int) + 1);
  if (!positions || !indices || !remap) {
    fprintf(stderr, "meshopt_driver: out of memory\n");
    return 1;
  }
  for (size_t i = 0; i < 3 * V; ++i) positions[i] = (float)mesh.positions[i];
  float result_error = 0;
  size_t kept = meshopt_simplify(indices, mesh.indices, I, positions, V, 3 * sizeof(float),
                                 6 * (size_t)n, FLT_MAX, 0, &result_error);
  /* the vertices still used, in their order */
  memset(remap, 0xff, V * sizeof(unsigned int));
  uint32_t used = 0;
  for (size_t i = 0; i < kept; ++i)
    if (remap[indices[i]] == 0xffffffffu) remap[indices[i]] = used++;
  mco_mesh out;
  out.vertex_count = used;
  out.face_count = (uint32_t)(kept / 3);
  out.positions = (double *)malloc(3 * (size_t)used * sizeof(double) + 1);
  out.indices = (uint32_t *)malloc(kept * sizeof(uint32_t) + 1);
  if (!out.positions || !out.indices) {
    fprintf(stderr, "meshopt_driver: out of memory\n");
    return 1;
  }
  for (size_t v = 0; v < V; ++v)
    if (remap[v] != 0xffffffffu)
      for (int k = 0; k < 3; ++k)
        out.positions[3 * (size_t)remap[v] + k] = mesh.positions[3 * v + k];
  for (size_t i = 0; i < kept; ++i) out.indices[i] = remap[indices[i]];
  if (mco_write(argv[2], &out, NULL, &error) != MCO_OK) {
    char text[1200];
    mco_error_format(&error, text, sizeof text);
    fprintf(stderr, "meshopt_driver: %s\n", text);
    return 1;
  }
  fprintf(stderr, "meshopt_driver: %u vertices, %u faces (asked %lu vertices)\n", out.vertex_count,
          out.face_count, n);
  mco_mesh_free(&out);
  mco_mesh_free(&mesh);
  free(positions);
  free(indices);
  free(remap);
  return 0;
}
