/*
 * Welding: the exact weld of bit-identical positions (-0 equal to +0; a
 * hash table in parts on threads, the same result for any thread count) and
 * the weld within a tolerance (a grid of cells of the tolerance's size).
 */
#include "mesh/mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static inline uint64_t hash_position(const double *p) {
  uint64_t h = 0;
  for (int k = 0; k < 3; ++k) {
    double x = p[k] + 0.0; /* -0 -> +0 */
    uint64_t bits;
    memcpy(&bits, &x, 8);
    h = mco_splitmix64(h ^ bits) + (uint64_t)k;
  }
  return h;
}

static size_t table_size_for(uint32_t count) {
  size_t size = 16;
  while (size < (size_t)count * 2) size <<= 1;
  return size;
}

/* Each part of the work takes the vertices whose hash falls in its share of
   the hash space, in index order, into a table of its own: the first vertex
   of each position is found whatever the number of parts. */
typedef struct weld_job {
  const double *positions;
  uint32_t count;
  const uint8_t *mask;
  uint32_t *rep;
  uint64_t *hashes;
  int phase;
  mco_result result;
} weld_job;

static void weld_part(void *ctx, int part, int parts) {
  weld_job *job = (weld_job *)ctx;
  if (job->phase == 0) {
    uint32_t begin = (uint32_t)((uint64_t)job->count * (uint64_t)part / (uint64_t)parts);
    uint32_t end = (uint32_t)((uint64_t)job->count * (uint64_t)(part + 1) / (uint64_t)parts);
    for (uint32_t v = begin; v < end; ++v)
      job->hashes[v] = hash_position(job->positions + 3 * (size_t)v);
    return;
  }
  /* how many of the vertices fall here: size the table from that */
  uint32_t mine = 0;
  for (uint32_t v = 0; v < job->count; ++v)
    mine += (!job->mask || job->mask[v]) && (int)(job->hashes[v] % (uint64_t)parts) == part;
  size_t size = table_size_for(mine);
  uint32_t *table = (uint32_t *)mco_alloc_array(size, sizeof(uint32_t));
  if (!table) {
    __atomic_store_n(&job->result, MCO_ERROR_OUT_OF_MEMORY, __ATOMIC_RELAXED);
    return;
  }
  memset(table, 0xff, size * sizeof(uint32_t));
  const double *positions = job->positions;
  for (uint32_t v = 0; v < job->count; ++v) {
    if (job->mask && !job->mask[v]) {
      if (part == 0) job->rep[v] = MCO_NONE;
      continue;
    }
    uint64_t h = job->hashes[v];
    if ((int)(h % (uint64_t)parts) != part) continue;
    const double *p = positions + 3 * (size_t)v;
    size_t slot = (size_t)(h >> 8) & (size - 1);
    for (;;) {
      uint32_t u = table[slot];
      if (u == MCO_NONE) {
        table[slot] = v;
        job->rep[v] = v;
        break;
      }
      const double *q = positions + 3 * (size_t)u;
      if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) {
        job->rep[v] = u;
        break;
      }
      slot = (slot + 1) & (size - 1);
    }
  }
  free(table);
}

mco_result mco_weld_exact(const double *positions, uint32_t count, const uint8_t *mask,
                          uint32_t *rep, int threads) {
  weld_job job = {positions, count, mask, rep, NULL, 0, MCO_OK};
  job.hashes = (uint64_t *)mco_alloc_array((size_t)count + 1, sizeof(uint64_t));
  if (!job.hashes) return MCO_ERROR_OUT_OF_MEMORY;
  int parts = count >= 100000 ? mco_thread_count(threads) : 1;
  mco_parallel(parts, weld_part, &job);
  job.phase = 1;
  mco_parallel(parts, weld_part, &job);
  free(job.hashes);
  return job.result;
}

mco_result mco_weld_tolerance(const double *positions, uint32_t count, const uint8_t *mask,
                              double distance, uint32_t *rep) {
  if (!(distance > 0)) return mco_weld_exact(positions, count, mask, rep, 0);
  /* grid of cells of side `distance`: a match lies in one of the 27 cells around */
  size_t size = table_size_for(count);
  uint32_t *table = (uint32_t *)mco_alloc_array(size, sizeof(uint32_t));
  uint32_t *next = (uint32_t *)mco_alloc_array(count, sizeof(uint32_t)); /* chain per cell */
  int64_t *cell = (int64_t *)mco_alloc_array((size_t)count * 3, sizeof(int64_t));
  if (!table || !next || !cell) {
    free(table);
    free(next);
    free(cell);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  memset(table, 0xff, size * sizeof(uint32_t));
  double d2 = distance * distance;
  for (uint32_t v = 0; v < count; ++v) {
    if (mask && !mask[v]) {
      rep[v] = MCO_NONE;
      continue;
    }
    const double *p = positions + 3 * (size_t)v;
    int64_t c[3];
    for (int k = 0; k < 3; ++k) c[k] = (int64_t)floor(p[k] / distance);
    uint32_t found = MCO_NONE;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          int64_t q[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
          uint64_t h = mco_splitmix64(
              mco_splitmix64(mco_splitmix64((uint64_t)q[0]) ^ (uint64_t)q[1]) ^ (uint64_t)q[2]);
          size_t slot = (size_t)h & (size - 1);
          while (table[slot] != MCO_NONE) {
            uint32_t head = table[slot];
            if (cell[3 * (size_t)head] == q[0] && cell[3 * (size_t)head + 1] == q[1] &&
                cell[3 * (size_t)head + 2] == q[2]) {
              for (uint32_t u = head; u != MCO_NONE; u = next[u]) {
                const double *r = positions + 3 * (size_t)u;
                double e[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
                if (e[0] * e[0] + e[1] * e[1] + e[2] * e[2] <= d2 && u < found) found = u;
              }
              break;
            }
            slot = (slot + 1) & (size - 1);
          }
        }
    if (found != MCO_NONE) {
      rep[v] = found;
      continue;
    }
    rep[v] = v;
    for (int k = 0; k < 3; ++k) cell[3 * (size_t)v + (size_t)k] = c[k];
    uint64_t h = mco_splitmix64(mco_splitmix64(mco_splitmix64((uint64_t)c[0]) ^ (uint64_t)c[1]) ^
                                (uint64_t)c[2]);
    size_t slot = (size_t)h & (size - 1);
    for (;;) {
      uint32_t head = table[slot];
      if (head == MCO_NONE) {
        table[slot] = v;
        next[v] = MCO_NONE;
        break;
      }
      if (cell[3 * (size_t)head] == c[0] && cell[3 * (size_t)head + 1] == c[1] &&
          cell[3 * (size_t)head + 2] == c[2]) {
        /* append to the chain, keeping index order */
        uint32_t u = head;
        while (next[u] != MCO_NONE) u = next[u];
        next[u] = v;
        next[v] = MCO_NONE;
        break;
      }
      slot = (slot + 1) & (size - 1);
    }
  }
  free(table);
  free(next);
  free(cell);
  return MCO_OK;
}
