/*
 * The C side of bench/assimp_import.cpp: one timed Assimp import of a file,
 * Assimp::Importer::ReadFile with aiProcess_JoinIdenticalVertices |
 * aiProcess_Triangulate and nothing else, callable from bench_io.c.
 */
#ifndef MCO_BENCH_ASSIMP_IMPORT_H
#define MCO_BENCH_ASSIMP_IMPORT_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct bench_assimp_result {
  int ok;               /* 1 when ReadFile returned a scene */
  double read_seconds;  /* from ReadFile's start to the end of parsing the file */
  double total_seconds; /* the whole ReadFile: parsing and the two post-processing steps */
  uint32_t meshes;      /* meshes in the scene */
  uint64_t vertices;    /* vertices of all meshes, after JoinIdenticalVertices */
  uint64_t faces;       /* faces of all meshes */
  char error[256];      /* Assimp's error string when !ok */
} bench_assimp_result;

/* Imports `path` once with a fresh Importer (constructed and destroyed
   outside the timed part) and fills `result`. Returns result->ok. */
int bench_assimp_import(const char *path, bench_assimp_result *result);

/* "MAJOR.MINOR.PATCH" of the Assimp library linked. */
const char *bench_assimp_version(void);

#ifdef __cplusplus
}
#endif

#endif /* MCO_BENCH_ASSIMP_IMPORT_H */
