/*
 * Tests of the table of unordered pairs (common/pair_table.c and the inline
 * functions of common/common.h): mco_pair_key is one nonzero key for (a, b)
 * and (b, a); a table holds 0, 1 or 2 counts per pair, zero when the pair
 * is added; 100,000 random additions agree with a sorted reference; when
 * half its slots are taken the table is made again with room for four times
 * its live pairs, keeping every pair with a count and dropping those whose
 * counts are all zero (all kept in a table of no counts); an allocation
 * that fails (mco_alloc_failure_after) makes init fail with size 0, and
 * growth, insertion and addition fail with the table kept as it was.
 */
#include "check.h"
#include "fixtures.h"
#include "common/common.h"

#include <stdlib.h>
#include <string.h>

/* The pairs held: slots with a key, counted and checked against t->used. */
static size_t keys_held(const mco_pair_table *t) {
  size_t held = 0;
  for (size_t i = 0; i < t->size; ++i) held += t->keys[i] != 0;
  return held;
}

static int power_of_two(size_t x) { return x && (x & (x - 1)) == 0; }

/* mco_pair_key: unordered, nonzero, (low << 32 | high) + 1, distinct for
   distinct pairs (including the largest ids and MCO_NONE beside one). */
static void test_pair_key(void) {
  CHECK(mco_pair_key(3, 7) == mco_pair_key(7, 3));
  CHECK(mco_pair_key(3, 7) == ((uint64_t)3 << 32 | 7) + 1);
  CHECK(mco_pair_key(0, 0) == 1);
  CHECK(mco_pair_key(5, 5) == ((uint64_t)5 << 32 | 5) + 1);
  CHECK(mco_pair_key(MCO_NONE, 0) == mco_pair_key(0, MCO_NONE));
  CHECK(mco_pair_key(MCO_NONE, 0) != 0);
  CHECK(mco_pair_key(MCO_MAX_ELEMENTS, MCO_NONE) != 0);
  CHECK(mco_pair_key(MCO_MAX_ELEMENTS, MCO_MAX_ELEMENTS) != 0);
  CHECK(mco_pair_key(1, 2) != mco_pair_key(1, 3));
  CHECK(mco_pair_key(1, 2) != mco_pair_key(2, 2));
  CHECK(mco_pair_key(0, 1) != mco_pair_key(1, 1));
  /* every pair of a small range has its own key, the same both ways */
  enum { R = 40 };
  static uint64_t keys[R * (R + 1) / 2];
  size_t n = 0;
  for (uint32_t a = 0; a < R; ++a)
    for (uint32_t b = a; b < R; ++b) {
      CHECK(mco_pair_key(a, b) == mco_pair_key(b, a));
      keys[n++] = mco_pair_key(a, b);
    }
  qsort(keys, n, sizeof(uint64_t), mco_compare_u64);
  for (size_t i = 1; i < n; ++i) CHECK(keys[i] != keys[i - 1]);
  CHECK(keys[0] != 0);
}

/* init: at least the slots asked for and 64, a power of two, empty, its
   counts zero; free leaves size 0. */
static void test_init(void) {
  const size_t asked[] = {0, 1, 64, 65, 100, 1000};
  const size_t expect[] = {64, 64, 64, 128, 128, 1024};
  for (int values = 0; values <= 2; ++values)
    for (int i = 0; i < 6; ++i) {
      mco_pair_table t;
      CHECK(mco_pair_table_init(&t, values, asked[i]));
      CHECK_EQ_U(t.size, expect[i]);
      CHECK(power_of_two(t.size) && t.size >= asked[i] && t.size >= 64);
      CHECK_EQ_U(t.used, 0);
      CHECK_EQ_I(t.values, values);
      CHECK_EQ_U(keys_held(&t), 0);
      CHECK((t.counts == NULL) == (values == 0));
      for (size_t s = 0; values && s < t.size * (size_t)values; ++s) CHECK(t.counts[s] == 0);
      mco_pair_table_free(&t);
      CHECK(t.size == 0 && t.used == 0 && t.keys == NULL && t.counts == NULL);
    }
}

/* Counts per pair: a pair added finds its counts zero, (a, b) and (b, a)
   reach the same counts, add changes only the count named, find and has
   see only the pairs added. */
static void test_counts(void) {
  for (int values = 1; values <= 2; ++values) {
    mco_pair_table t;
    CHECK(mco_pair_table_init(&t, values, 0));
    CHECK(!mco_pair_has(&t, mco_pair_key(1, 2)));
    CHECK(mco_pair_find(&t, mco_pair_key(1, 2)) == NULL);
    uint32_t *c = mco_pair_counts(&t, mco_pair_key(2, 1));
    CHECK(c != NULL);
    if (!c) continue;
    CHECK(c[0] == 0 && (values == 1 || c[1] == 0));
    CHECK_EQ_U(t.used, 1);
    CHECK(mco_pair_has(&t, mco_pair_key(1, 2)));
    CHECK(mco_pair_find(&t, mco_pair_key(1, 2)) == c);
    CHECK(mco_pair_add(&t, mco_pair_key(1, 2), 0, 3));
    CHECK(mco_pair_add(&t, mco_pair_key(2, 1), values - 1, 4));
    CHECK(mco_pair_add(&t, mco_pair_key(2, 1), 0, -1));
    if (values == 1) {
      CHECK_EQ_U(c[0], 6);
    } else {
      CHECK_EQ_U(c[0], 2);
      CHECK_EQ_U(c[1], 4);
    }
    CHECK_EQ_U(t.used, 1); /* the same pair each time */
    /* mco_pair_insert of a pair held: its slot, nothing added */
    size_t slot = mco_pair_insert(&t, mco_pair_key(1, 2));
    CHECK(slot < t.size && t.counts + slot * (size_t)values == c);
    CHECK_EQ_U(t.used, 1);
    /* a new pair: its own slot, its counts zero, the first pair's kept */
    size_t other = mco_pair_insert(&t, mco_pair_key(2, 3));
    CHECK(other < t.size && other != slot);
    CHECK(t.keys[other] == mco_pair_key(3, 2));
    CHECK(t.counts[other * (size_t)values] == 0);
    CHECK_EQ_U(t.used, 2);
    CHECK(mco_pair_find(&t, mco_pair_key(3, 2)) == t.counts + other * (size_t)values);
    CHECK(mco_pair_find(&t, mco_pair_key(1, 2)) == c);
    /* the key (a, a) and pairs that share an index are pairs of their own */
    CHECK(!mco_pair_has(&t, mco_pair_key(2, 2)) && !mco_pair_has(&t, mco_pair_key(1, 3)));
    mco_pair_table_free(&t);
  }
  /* a table of no counts holds pairs only */
  mco_pair_table t;
  CHECK(mco_pair_table_init(&t, 0, 0));
  CHECK(mco_pair_add(&t, mco_pair_key(9, 4), 0, 1));
  CHECK(mco_pair_add(&t, mco_pair_key(4, 9), 0, 1));
  CHECK(mco_pair_has(&t, mco_pair_key(9, 4)) && !mco_pair_has(&t, mco_pair_key(9, 5)));
  CHECK_EQ_U(t.used, 1);
  mco_pair_table_free(&t);
}

/* One addition of the random run: the pair, which count, by how much. */
typedef struct addition {
  uint64_t key;
  uint32_t a, b, value, delta;
} addition;

static int by_key(const void *x, const void *y) {
  uint64_t a = ((const addition *)x)->key, b = ((const addition *)y)->key;
  return a < b ? -1 : a > b;
}

/* 100,000 random additions (two counts, every delta positive, so that no
   pair is ever dropped) checked at ten points against the additions so far
   sorted by key and summed: every pair held with the summed counts, as
   many pairs held as distinct keys, pairs never added absent, and never
   more than half the slots taken. */
static void test_many_random_pairs(void) {
  enum { N = 100000, IDS = 3000, CHECKS = 10 };
  addition *all = (addition *)checked_calloc(N, sizeof(addition));
  addition *sorted = (addition *)checked_calloc(N, sizeof(addition));
  uint64_t x = MCO_GOLDEN_GAMMA;
  for (size_t i = 0; i < N; ++i) {
    uint64_t r = next_random(&x);
    /* a few ids often (pairs repeat), the rest spread */
    uint32_t a = (uint32_t)(r % IDS), b = (uint32_t)((r >> 20) % (r % 3 ? 60 : IDS));
    all[i].key = mco_pair_key(a, b);
    all[i].a = a, all[i].b = b;
    all[i].value = (uint32_t)(r >> 40) & 1;
    all[i].delta = 1 + (uint32_t)(r >> 50) % 3;
  }
  mco_pair_table t;
  CHECK(mco_pair_table_init(&t, 2, 0));
  size_t done = 0, grew = 0, last_size = t.size, bad_counts = 0, missing = 0, extra = 0;
  for (int point = 1; point <= CHECKS; ++point) {
    size_t until = (size_t)N * (size_t)point / CHECKS;
    for (; done < until; ++done) {
      /* half the additions spelled (b, a) */
      uint64_t key = done & 1 ? mco_pair_key(all[done].b, all[done].a) : all[done].key;
      if (!mco_pair_add(&t, key, (int)all[done].value, (int)all[done].delta)) {
        CHECK(0);
        break;
      }
      if (t.size != last_size) ++grew, last_size = t.size;
      if (2 * t.used > t.size) CHECK(2 * t.used <= t.size);
    }
    memcpy(sorted, all, done * sizeof(addition));
    qsort(sorted, done, sizeof(addition), by_key);
    size_t distinct = 0;
    for (size_t i = 0; i < done;) {
      uint32_t sum[2] = {0, 0};
      size_t j = i;
      for (; j < done && sorted[j].key == sorted[i].key; ++j)
        sum[sorted[j].value] += sorted[j].delta;
      const uint32_t *c = mco_pair_find(&t, sorted[i].key);
      if (!c)
        ++missing;
      else if (c[0] != sum[0] || c[1] != sum[1])
        ++bad_counts;
      ++distinct;
      i = j;
    }
    CHECK_EQ_U(t.used, distinct);
    CHECK_EQ_U(keys_held(&t), distinct);
    /* pairs never added: ids beyond the run's */
    for (uint32_t k = 0; k < 1000; ++k) {
      uint64_t key = mco_pair_key(IDS + k, k);
      extra += mco_pair_has(&t, key) || mco_pair_find(&t, key) != NULL;
    }
  }
  CHECK_EQ_U(missing, 0);
  CHECK_EQ_U(bad_counts, 0);
  CHECK_EQ_U(extra, 0);
  CHECK(grew >= 5); /* the run went through many growths */
  mco_pair_table_free(&t);
  free(all);
  free(sorted);
}

/* Growth by hand: the pairs with a count stay with their counts (either
   count of two), those whose counts are all zero go, the size is a power
   of two with room for four times the live pairs, and used counts the
   pairs kept; in a table of no counts every pair stays. */
static void test_grow_by_hand(void) {
  for (int values = 1; values <= 2; ++values) {
    mco_pair_table t;
    CHECK(mco_pair_table_init(&t, values, 0));
    enum { P = 30 };
    for (uint32_t i = 0; i < P; ++i) {
      uint32_t *c = mco_pair_counts(&t, mco_pair_key(i, i + 100));
      CHECK(c != NULL);
      if (!c) continue;
      /* i % 3 == 0: zero counts; 1: the first count; 2: the last count */
      if (i % 3 == 1) c[0] = i;
      if (i % 3 == 2) c[values - 1] = 1000 + i;
    }
    CHECK_EQ_U(t.used, P);
    CHECK(mco_pair_table_grow(&t));
    CHECK_EQ_U(t.used, 2 * P / 3);
    CHECK_EQ_U(keys_held(&t), 2 * P / 3);
    CHECK(power_of_two(t.size) && t.size >= 4 * t.used);
    for (uint32_t i = 0; i < P; ++i) {
      const uint32_t *c = mco_pair_find(&t, mco_pair_key(i + 100, i));
      if (i % 3 == 0) {
        CHECK(c == NULL);
      } else {
        CHECK(c != NULL);
        if (!c) continue;
        if (i % 3 == 1) CHECK(c[0] == i && (values == 1 || c[1] == 0));
        if (i % 3 == 2) CHECK(c[values - 1] == 1000 + i && (values == 1 || c[0] == 0));
      }
    }
    /* a pair dropped comes back with its counts zero */
    uint32_t *c = mco_pair_counts(&t, mco_pair_key(0, 100));
    CHECK(c != NULL && c[0] == 0 && (values == 1 || c[1] == 0));
    mco_pair_table_free(&t);
  }
  /* no counts: every pair stays */
  mco_pair_table t;
  CHECK(mco_pair_table_init(&t, 0, 0));
  for (uint32_t i = 0; i < 30; ++i) CHECK(mco_pair_add(&t, mco_pair_key(i, 2 * i + 1), 0, 0));
  CHECK(mco_pair_table_grow(&t));
  CHECK_EQ_U(t.used, 30);
  CHECK(t.size >= 4 * 30 && power_of_two(t.size));
  for (uint32_t i = 0; i < 30; ++i) CHECK(mco_pair_has(&t, mco_pair_key(2 * i + 1, i)));
  mco_pair_table_free(&t);
}

/* Growth as pairs are added: the addition that would take more than half
   the slots makes the table again first, dropping the pairs whose counts
   are zero (and keeping the others and their counts), then adds its pair
   with zero counts; in a table of no counts every pair stays through many
   growths. */
static void test_grow_on_insert(void) {
  mco_pair_table t;
  CHECK(mco_pair_table_init(&t, 1, 64));
  for (uint32_t i = 0; i < 32; ++i) {
    uint32_t *c = mco_pair_counts(&t, mco_pair_key(i, 1000));
    CHECK(c != NULL);
    if (c && i % 2) *c = i; /* the odd ones live */
  }
  CHECK_EQ_U(t.size, 64); /* exactly half taken: not yet made again */
  CHECK_EQ_U(t.used, 32);
  uint32_t *c = mco_pair_counts(&t, mco_pair_key(1000, 5000));
  CHECK(c != NULL && *c == 0);
  CHECK(t.size >= 4 * 16 && power_of_two(t.size));
  CHECK_EQ_U(t.used, 16 + 1);
  CHECK_EQ_U(keys_held(&t), 16 + 1);
  for (uint32_t i = 0; i < 32; ++i) {
    const uint32_t *d = mco_pair_find(&t, mco_pair_key(1000, i));
    if (i % 2)
      CHECK(d != NULL && *d == i);
    else
      CHECK(d == NULL);
  }
  mco_pair_table_free(&t);
  /* no counts: 20,000 pairs through many growths, all kept */
  CHECK(mco_pair_table_init(&t, 0, 0));
  enum { M = 20000 };
  for (uint32_t i = 0; i < M; ++i) {
    CHECK(mco_pair_add(&t, mco_pair_key(i, i / 2), 0, 0));
    if (2 * t.used > t.size) CHECK(2 * t.used <= t.size);
  }
  CHECK_EQ_U(t.used, M);
  CHECK_EQ_U(keys_held(&t), M);
  size_t absent = 0;
  for (uint32_t i = 0; i < M; ++i) absent += !mco_pair_has(&t, mco_pair_key(i / 2, i));
  CHECK_EQ_U(absent, 0);
  CHECK(!mco_pair_has(&t, mco_pair_key(M, 0)));
  mco_pair_table_free(&t);
}

/* Out of memory: init fails (either array) with size 0; a growth that
   fails keeps the table (the same arrays, size, pairs and counts), and the
   insertion, counts and addition that needed it fail; once allocations
   succeed again the same addition goes through. */
static void test_out_of_memory(void) {
  mco_pair_table t;
  for (uint64_t k = 1; k <= 2; ++k) {
    mco_alloc_failure_after(k);
    CHECK(!mco_pair_table_init(&t, 2, 0));
    CHECK(t.size == 0 && t.keys == NULL && t.counts == NULL);
    mco_alloc_failure_after(0);
  }
  mco_alloc_failure_after(1);
  CHECK(!mco_pair_table_init(&t, 0, 0));
  CHECK_EQ_U(t.size, 0);
  mco_alloc_failure_after(0);
  for (int values = 0; values <= 2; ++values) {
    CHECK(mco_pair_table_init(&t, values, 64));
    for (uint32_t i = 0; i < 32; ++i)
      CHECK(mco_pair_add(&t, mco_pair_key(i, 7), 0, values ? 1 : 0));
    uint64_t *keys = t.keys;
    uint32_t *counts = t.counts;
    size_t size = t.size;
    for (uint64_t k = 1; k <= (values ? 2u : 1u); ++k) {
      mco_alloc_failure_after(k);
      CHECK(!mco_pair_table_grow(&t));
      mco_alloc_failure_after(k);
      CHECK(mco_pair_insert(&t, mco_pair_key(100, 200)) == (size_t)-1);
      mco_alloc_failure_after(k);
      CHECK(!mco_pair_add(&t, mco_pair_key(100, 200), 0, 1));
      if (values) {
        mco_alloc_failure_after(k);
        CHECK(mco_pair_counts(&t, mco_pair_key(100, 200)) == NULL);
      }
      mco_alloc_failure_after(0);
      CHECK(t.keys == keys && t.counts == counts && t.size == size);
      CHECK_EQ_U(t.used, 32);
      CHECK(!mco_pair_has(&t, mco_pair_key(100, 200)));
      for (uint32_t i = 0; i < 32; ++i) {
        CHECK(mco_pair_has(&t, mco_pair_key(7, i)));
        if (values)
          CHECK(mco_pair_find(&t, mco_pair_key(7, i)) &&
                mco_pair_find(&t, mco_pair_key(7, i))[0] == 1);
      }
    }
    CHECK(mco_pair_add(&t, mco_pair_key(100, 200), 0, values ? 1 : 0));
    CHECK(mco_pair_has(&t, mco_pair_key(100, 200)));
    CHECK_EQ_U(t.used, 33);
    for (uint32_t i = 0; i < 32; ++i) {
      CHECK(mco_pair_has(&t, mco_pair_key(7, i)));
      if (values)
        CHECK(mco_pair_find(&t, mco_pair_key(7, i)) &&
              mco_pair_find(&t, mco_pair_key(7, i))[0] == 1);
    }
    mco_pair_table_free(&t);
  }
}

int main(void) {
  RUN(test_pair_key);
  RUN(test_init);
  RUN(test_counts);
  RUN(test_many_random_pairs);
  RUN(test_grow_by_hand);
  RUN(test_grow_on_insert);
  RUN(test_out_of_memory);
  FINISH();
}
