/*
 * Tests of sorting (common/sort.c): the stable radix sort of keyed records.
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

int main(void) {
  RUN(test_radix_sort);
  FINISH();
}
