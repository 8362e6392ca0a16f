/*
 * The small meshes and helpers the unit tests share (fixtures.c): meshes
 * built from literal arrays or by a generator, and checks that several
 * modules' tests make.
 */
#ifndef MCO_TESTS_FIXTURES_H
#define MCO_TESTS_FIXTURES_H

#include "meshcoarsen.h"

/* A mesh holding copies of the arrays (aborts when out of memory). */
mco_mesh make_mesh(const double *positions, uint32_t vertex_count, const uint32_t *indices,
                   uint32_t face_count);
/* A tetrahedron, outward-facing: 4 vertices, 4 faces. */
extern const double tet_p[12];
extern const uint32_t tet_f[12];
/* A torus of n x k quads, each split in two (closed, genus 1). */
mco_mesh make_torus(int n, int k);
/* The number of pairs of faces that run an edge they share the same way
   (0 in an oriented mesh). */
int count_same_direction_edges(const mco_mesh *m);
/* mco_read_memory of a NUL-terminated text in `format`. */
mco_result read_text(const char *text, mco_format format, mco_mesh *m, mco_error *e);
/* 1 when `text` is one JSON object or array with balanced brackets,
   strings closed and nothing after it. */
int brackets_balance(const char *text);

#endif
