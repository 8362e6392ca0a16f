/*
 * Sorting and ordering: qsort comparisons of 32- and 64-bit values, a stable
 * radix sort of 64-bit keyed records, Morton codes of points, and the
 * counting sort of items by group.
 */
#include "common/common.h"

#include <stdlib.h>
#include <string.h>

int mco_compare_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : x > y;
}

int mco_compare_u32(const void *a, const void *b) {
  uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
  return x < y ? -1 : x > y;
}

uint64_t mco_morton_code(const double point[3], const double lo[3], double extent) {
  double scale = extent > 0 ? 1023.0 / extent : 0;
  uint64_t code = 0;
  for (int k = 0; k < 3; ++k) {
    double x = (point[k] - lo[k]) * scale;
    uint64_t v = x > 0 ? (uint64_t)(x < 1023.0 ? x : 1023.0) : 0;
    for (int bit = 0; bit < 10; ++bit) code |= ((v >> bit) & 1u) << (3 * bit + k);
  }
  return code;
}

int mco_radix_sort(uint64_t *records, size_t n, size_t words, size_t key) {
  if (n < 2) return 1;
  uint64_t *scratch = (uint64_t *)mco_alloc_array(n * words, sizeof(uint64_t));
  if (!scratch) return 0;
  uint64_t any = 0, all = ~(uint64_t)0;
  for (size_t i = 0; i < n; ++i) any |= records[i * words + key], all &= records[i * words + key];
  uint64_t *from = records, *to = scratch;
  for (unsigned shift = 0; shift < 64; shift += 8) {
    if ((((any ^ all) >> shift) & 0xff) == 0) continue; /* the same byte in every key */
    size_t start[256] = {0};
    for (size_t i = 0; i < n; ++i) start[(from[i * words + key] >> shift) & 0xff]++;
    size_t sum = 0;
    for (int b = 0; b < 256; ++b) {
      size_t c = start[b];
      start[b] = sum;
      sum += c;
    }
    for (size_t i = 0; i < n; ++i) {
      size_t at = start[(from[i * words + key] >> shift) & 0xff]++;
      memcpy(to + at * words, from + i * words, words * sizeof(uint64_t));
    }
    uint64_t *t = from;
    from = to, to = t;
  }
  if (from != records) memcpy(records, from, n * words * sizeof(uint64_t));
  free(scratch);
  return 1;
}

void mco_group_items(const uint32_t *group, uint32_t count, uint32_t groups, uint32_t *start,
                     uint32_t *items) {
  for (uint32_t i = 0; i < count; ++i)
    if (group[i] < groups) ++start[group[i] + 1];
  for (uint32_t g = 0; g < groups; ++g) start[g + 1] += start[g];
  for (uint32_t i = 0; i < count; ++i)
    if (group[i] < groups) items[start[group[i]]++] = i;
  for (uint32_t g = groups; g > 0; --g) start[g] = start[g - 1];
  start[0] = 0;
}

/* What mco_group_items_on's parts share: per part, a count (then a
   cursor) per group. */
typedef struct group_job {
  const uint32_t *group;
  uint32_t count, groups;
  uint32_t *counts, *items;
  int phase; /* 0: count, 1: place */
} group_job;

static void group_part(void *ctx, int part, int parts) {
  group_job *j = (group_job *)ctx;
  uint32_t begin = mco_part_start(j->count, part, parts),
           end = mco_part_start(j->count, part + 1, parts);
  uint32_t *mine = j->counts + (size_t)part * j->groups;
  for (uint32_t i = begin; i < end; ++i) {
    uint32_t g = j->group[i];
    if (g >= j->groups) continue;
    if (j->phase == 0)
      mine[g]++;
    else
      j->items[mine[g]++] = i;
  }
}

void mco_part_cursors(uint32_t *counts, int parts, uint32_t groups, size_t stride,
                      uint32_t *start) {
  uint32_t total = 0;
  for (uint32_t g = 0; g < groups; ++g) {
    start[g] = total;
    for (int p = 0; p < parts; ++p) {
      uint32_t n = counts[(size_t)p * stride + g];
      counts[(size_t)p * stride + g] = total;
      total += n;
    }
  }
  start[groups] = total;
}

/* Items a thread takes at least. */
enum { GROUP_GRAIN = 65536 };

int mco_group_items_on(const uint32_t *group, uint32_t count, uint32_t groups, int threads,
                       uint32_t *start, uint32_t *items) {
  int parts = mco_parallel_parts(threads, count, GROUP_GRAIN);
  if (parts == 1) {
    mco_group_items(group, count, groups, start, items);
    return 1;
  }
  uint32_t *counts =
      (uint32_t *)mco_calloc_array((size_t)groups * (size_t)parts + 1, sizeof(uint32_t));
  if (!counts) return 0;
  group_job job = {group, count, groups, counts, items, 0};
  mco_parallel(parts, group_part, &job);
  mco_part_cursors(counts, parts, groups, groups, start);
  job.phase = 1;
  mco_parallel(parts, group_part, &job);
  free(counts);
  return 1;
}
