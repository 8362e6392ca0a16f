/*
 * The vertex -> corner incidence by counting sort (in parts on threads, the
 * same result for any number of parts), optionally with each corner's two
 * other vertices beside it.
 */
#include "mesh/mesh.h"

#include <stdlib.h>
#include <string.h>

/* ---- incidence ---- */

/* The counting sort in parts: part t counts and places the corners of its
   own range of faces; ranges are in face order, so the result is the same
   for any number of parts. */
typedef struct incidence_job {
  const mco_mesh *mesh;
  mco_incidence *inc;
  uint32_t *counts; /* parts * (vertex_count + 1): per part, then cursors */
  int phase;
} incidence_job;

static void incidence_part(void *ctx, int part, int parts) {
  incidence_job *job = (incidence_job *)ctx;
  uint32_t faces = job->mesh->face_count;
  size_t begin = 3 * (size_t)mco_part_start(faces, part, parts),
         end = 3 * (size_t)mco_part_start(faces, part + 1, parts);
  const uint32_t *idx = job->mesh->indices;
  uint32_t *cursor = job->counts + (size_t)part * ((size_t)job->mesh->vertex_count + 1);
  if (job->phase == 0) {
    for (size_t c = begin; c < end; ++c) cursor[idx[c]]++;
  } else if (!job->inc->ends) {
    for (size_t c = begin; c < end; ++c) job->inc->corners[cursor[idx[c]]++] = (uint32_t)c;
  } else {
    uint32_t *out = job->inc->corners, *ends = job->inc->ends;
    for (size_t c = begin; c < end; c += 3) {
      uint32_t a = idx[c], b = idx[c + 1], d = idx[c + 2];
      size_t pa = cursor[a]++, pb = cursor[b]++, pd = cursor[d]++;
      out[pa] = (uint32_t)c, ends[2 * pa] = b, ends[2 * pa + 1] = d;
      out[pb] = (uint32_t)c + 1, ends[2 * pb] = d, ends[2 * pb + 1] = a;
      out[pd] = (uint32_t)c + 2, ends[2 * pd] = a, ends[2 * pd + 1] = b;
    }
  }
}

mco_result mco_incidence_build(const mco_mesh *mesh, mco_incidence *inc, int parts, int with_ends) {
  size_t corners = (size_t)mesh->face_count * 3;
  if (parts < 1 || mesh->face_count < 100000) parts = 1;
  size_t stride = (size_t)mesh->vertex_count + 1;
  inc->offsets = (uint32_t *)mco_alloc_array(stride, sizeof(uint32_t));
  inc->corners = (uint32_t *)mco_alloc_array(corners + 1, sizeof(uint32_t));
  inc->ends = with_ends ? (uint32_t *)mco_alloc_array(2 * corners + 1, sizeof(uint32_t)) : NULL;
  uint32_t *counts = (uint32_t *)mco_calloc_array(stride * (size_t)parts, sizeof(uint32_t));
  if (!inc->offsets || !inc->corners || (with_ends && !inc->ends) || !counts) {
    free(counts);
    mco_incidence_free(inc);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  incidence_job job = {mesh, inc, counts, 0};
  mco_parallel(parts, incidence_part, &job);
  /* offsets, and each part's cursor: after the earlier parts' corners of v */
  mco_part_cursors(counts, parts, mesh->vertex_count, stride, inc->offsets);
  job.phase = 1;
  mco_parallel(parts, incidence_part, &job);
  free(counts);
  return MCO_OK;
}

uint32_t mco_incidence_longest(const mco_incidence *inc, uint32_t begin, uint32_t end) {
  uint32_t longest = 0;
  for (uint32_t v = begin; v < end; ++v) {
    uint32_t n = inc->offsets[v + 1] - inc->offsets[v];
    longest = n > longest ? n : longest;
  }
  return longest;
}

void mco_incidence_free(mco_incidence *inc) {
  free(inc->offsets);
  free(inc->corners);
  free(inc->ends);
  inc->offsets = inc->corners = inc->ends = NULL;
}
