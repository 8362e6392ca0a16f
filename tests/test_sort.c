/*
 * Tests of sorting (common/sort.c): the stable radix sort of keyed records;
 * the counting sort of items by group on threads, the same as on one; and
 * the range loop of common/parallel.c covering every item once.
 */
#include "check.h"
#include "fixtures.h"
#include "common/common.h"

#include <string.h>

/* mco_radix_sort: records of two words sorted by either word, ascending and
   stable (equal keys keep their order), the same order as qsort's for
   distinct keys, keys of all 64 bits and trivial lengths. */
static void test_radix_sort(void) {
  enum { N = 2000 };
  static uint64_t rec[2 * N], keys[N], sorted[N];
  uint64_t x = 88172645463325252ull;
  for (int key = 0; key < 2; ++key) {
    for (size_t i = 0; i < N; ++i) {
      uint64_t r = next_random(&x);
      /* few distinct keys (stability shows), spread over the high bytes */
      rec[2 * i + (size_t)key] = (r % 37) << 40 | (r % 5);
      rec[2 * i + 1 - (size_t)key] = i; /* the original place */
    }
    CHECK(mco_radix_sort(rec, N, 2, (size_t)key));
    for (size_t i = 1; i < N; ++i) {
      uint64_t a = rec[2 * (i - 1) + (size_t)key], b = rec[2 * i + (size_t)key];
      CHECK(a <= b);
      if (a == b) CHECK(rec[2 * (i - 1) + 1 - (size_t)key] < rec[2 * i + 1 - (size_t)key]);
    }
  }
  for (size_t i = 0; i < N; ++i) {
    keys[i] = sorted[i] = next_random(&x);
  }
  qsort(sorted, N, sizeof(uint64_t), mco_compare_u64);
  CHECK(mco_radix_sort(keys, N, 1, 0));
  CHECK(memcmp(keys, sorted, sizeof keys) == 0);
  uint64_t one = 7;
  CHECK(mco_radix_sort(&one, 1, 1, 0) && one == 7);
  CHECK(mco_radix_sort(NULL, 0, 1, 0));
}

/* mco_group_items_on: on 1, 2, 3 and 8 threads, over more items than one
   thread takes, the same starts and items as mco_group_items (items of a
   group in ascending order, those of no group left out). */
static void test_group_items_on(void) {
  enum { N = 300000, G = 1000 };
  static uint32_t group[N], items[N], want[N], start[G + 2], want_start[G + 2];
  uint64_t x = 7;
  for (uint32_t i = 0; i < N; ++i) {
    uint64_t r = next_random(&x);
    group[i] = r % 50 == 0 ? MCO_NONE : (uint32_t)(r % G);
  }
  memset(want_start, 0, sizeof want_start);
  mco_group_items(group, N, G, want_start, want);
  uint32_t kept = want_start[G];
  CHECK(kept < N && kept > N / 2);
  for (uint32_t g = 0; g < G; ++g)
    for (uint32_t i = want_start[g]; i < want_start[g + 1]; ++i) {
      CHECK_EQ_U(group[want[i]], g);
      if (i > want_start[g]) CHECK(want[i - 1] < want[i]);
    }
  const int threads[] = {1, 2, 3, 8};
  for (int k = 0; k < 4; ++k) {
    memset(start, 0, sizeof start);
    memset(items, 0xff, sizeof items);
    CHECK(mco_group_items_on(group, N, G, threads[k], start, items));
    CHECK(memcmp(start, want_start, sizeof(uint32_t) * (G + 1)) == 0);
    CHECK(memcmp(items, want, sizeof(uint32_t) * kept) == 0);
  }
}

/* mco_parallel_for: every item of [0, count) in exactly one range, ranges
   of `grain` items at least, whatever the threads. */
typedef struct count_job {
  uint8_t *hits;
  uint32_t grain, shortest;
} count_job;

static void count_range(void *ctx, uint32_t begin, uint32_t end) {
  count_job *j = (count_job *)ctx;
  for (uint32_t i = begin; i < end; ++i) j->hits[i]++;
  if (end - begin < j->grain) j->shortest = end - begin; /* only a range too short writes */
}

static void test_parallel_for(void) {
  enum { N = 10007 };
  static uint8_t hits[N];
  const int threads[] = {1, 2, 5, 64};
  const uint32_t grains[] = {1, 1000, 6000, 20000};
  for (int k = 0; k < 4; ++k)
    for (int g = 0; g < 4; ++g) {
      memset(hits, 0, sizeof hits);
      count_job job = {hits, grains[g], 0};
      mco_parallel_for(threads[k], N, grains[g], count_range, &job);
      for (uint32_t i = 0; i < N; ++i) CHECK_EQ_U(hits[i], 1);
      /* one range shorter than the grain only where the whole is */
      CHECK(job.shortest == 0 || grains[g] > N);
    }
}

int main(void) {
  RUN(test_radix_sort);
  RUN(test_group_items_on);
  RUN(test_parallel_for);
  FINISH();
}
