/*
 * Tests of union-find (common/union_find.c): mco_uf_union keeps the smaller
 * root, so mco_uf_find gives every element its set's lowest element; and
 * mco_uf_label numbers the sets in order of their lowest element and
 * returns their count; both against a brute-force labelling of random
 * unions; mco_uf_union_shared on 1, 2 and 4 threads at once gives every
 * element the root the sequential unions give.
 */
#include "check.h"
#include "fixtures.h"
#include "common/common.h"

#include <stdlib.h>
#include <string.h>

/* The smaller root kept, spelled out on singletons and small sets; a
   union of a set with itself changes nothing. */
static void test_smaller_root_kept(void) {
  uint32_t parent[8];
  for (uint32_t i = 0; i < 8; ++i) parent[i] = i;
  mco_uf_union(parent, 5, 3);
  CHECK(parent[5] == 3 && parent[3] == 3);
  mco_uf_union(parent, 2, 6);
  CHECK(parent[6] == 2 && parent[2] == 2);
  /* the sets {3, 5} and {2, 6} joined through their larger members */
  mco_uf_union(parent, 5, 6);
  CHECK_EQ_U(mco_uf_find(parent, 5), 2);
  CHECK_EQ_U(mco_uf_find(parent, 3), 2);
  CHECK_EQ_U(mco_uf_find(parent, 6), 2);
  CHECK(parent[2] == 2);
  uint32_t before[8];
  memcpy(before, parent, sizeof parent);
  mco_uf_union(parent, 6, 3);
  mco_uf_union(parent, 7, 7);
  for (uint32_t i = 0; i < 8; ++i) CHECK_EQ_U(mco_uf_find(parent, i), mco_uf_find(before, i));
  CHECK(parent[7] == 7 && parent[2] == 2);
  /* 0 joins last: it becomes the root */
  mco_uf_union(parent, 6, 0);
  for (uint32_t i = 0; i < 8; ++i)
    CHECK_EQ_U(mco_uf_find(parent, i), i == 0 || i == 2 || i == 3 || i == 5 || i == 6 ? 0 : i);
  /* labels: {0, 2, 3, 5, 6} 0, {1} 1, {4} 2, {7} 3 */
  const uint32_t want[8] = {0, 1, 0, 0, 2, 0, 0, 3};
  CHECK_EQ_U(mco_uf_label(parent, 8), 4);
  CHECK(memcmp(parent, want, sizeof want) == 0);
}

/* Random unions over 3,000 elements, in rounds of growing size: after
   each, find gives the lowest element of each set of a brute-force
   labelling (sets as the least fixed point of min over the pairs joined),
   and the labels number them in order of their lowest element. */
static void test_against_brute_force(void) {
  enum { N = 3000, ROUNDS = 6 };
  uint32_t *parent = (uint32_t *)checked_calloc(N, sizeof(uint32_t));
  uint32_t *low = (uint32_t *)checked_calloc(N, sizeof(uint32_t));
  uint32_t *label = (uint32_t *)checked_calloc(N, sizeof(uint32_t));
  uint32_t *pairs = (uint32_t *)checked_calloc(2 * N, sizeof(uint32_t));
  uint64_t x = MCO_GOLDEN_GAMMA;
  for (int round = 0; round < ROUNDS; ++round) {
    uint32_t unions = (uint32_t)(round + 1) * N / (2 * ROUNDS) + (round == ROUNDS - 1) * N / 2;
    for (uint32_t i = 0; i < N; ++i) parent[i] = low[i] = i;
    for (uint32_t k = 0; k < unions; ++k) {
      uint64_t r = next_random(&x);
      uint32_t a = (uint32_t)(r % N), b = (uint32_t)((r >> 32) % N);
      if (k % 7 == 0) b = (a + 1 + (uint32_t)(r >> 50) % 5) % N; /* neighbours: long chains */
      pairs[2 * k] = a, pairs[2 * k + 1] = b;
      mco_uf_union(parent, a, b);
    }
    /* brute force: every element takes the lowest of its pairs' until none changes */
    for (int changed = 1; changed;) {
      changed = 0;
      for (uint32_t k = 0; k < unions; ++k) {
        uint32_t a = pairs[2 * k], b = pairs[2 * k + 1], m = low[a] < low[b] ? low[a] : low[b];
        if (low[a] != m || low[b] != m) low[a] = low[b] = m, changed = 1;
      }
      for (uint32_t i = 0; i < N; ++i)
        if (low[low[i]] < low[i]) low[i] = low[low[i]], changed = 1;
    }
    uint32_t sets = 0, wrong = 0;
    for (uint32_t i = 0; i < N; ++i) {
      label[i] = low[i] == i ? sets++ : label[low[i]];
      wrong += mco_uf_find(parent, i) != low[i];
      wrong += parent[low[i]] != low[i]; /* the lowest is its set's root */
    }
    CHECK_EQ_U(wrong, 0);
    CHECK(sets > 1 && sets < N);
    CHECK_EQ_U(mco_uf_label(parent, N), sets);
    CHECK(memcmp(parent, label, N * sizeof(uint32_t)) == 0);
  }
  /* no unions: every element its own set, labelled by itself */
  for (uint32_t i = 0; i < N; ++i) parent[i] = i;
  CHECK_EQ_U(mco_uf_label(parent, N), N);
  for (uint32_t i = 0; i < N; ++i) CHECK(parent[i] == i);
  /* one set: all labelled 0 */
  for (uint32_t i = 0; i < N; ++i) parent[i] = i;
  for (uint32_t i = N - 1; i > 0; --i) mco_uf_union(parent, i, i - 1);
  CHECK_EQ_U(mco_uf_find(parent, N - 1), 0);
  CHECK_EQ_U(mco_uf_label(parent, N), 1);
  uint32_t nonzero = 0;
  for (uint32_t i = 0; i < N; ++i) nonzero += parent[i] != 0;
  CHECK_EQ_U(nonzero, 0);
  CHECK_EQ_U(mco_uf_label(parent, 0), 0);
  free(parent);
  free(low);
  free(label);
  free(pairs);
}

/* The pairs of the shared unions, cut into parts by mco_parallel. */
typedef struct shared_unions {
  uint32_t *parent;
  const uint32_t *pairs;
  size_t pair_count;
} shared_unions;

static void union_part(void *ctx, int part, int parts) {
  shared_unions *u = (shared_unions *)ctx;
  size_t begin = u->pair_count * (size_t)part / (size_t)parts;
  size_t end = u->pair_count * (size_t)(part + 1) / (size_t)parts;
  for (size_t i = begin; i < end; ++i)
    mco_uf_union_shared(u->parent, u->pairs[2 * i], u->pairs[2 * i + 1]);
}

/* 200,000 random unions over 100,000 elements (in runs of near neighbours,
   as the edges of a mesh, and far ones), made on 1, 2 and 4 threads at
   once: every element's root the one of the same unions made in turn. */
static void test_shared_unions(void) {
  enum { N = 100000, PAIRS = 200000 };
  uint32_t *pairs = (uint32_t *)checked_calloc(2 * (size_t)PAIRS, sizeof(uint32_t));
  uint32_t *want = (uint32_t *)checked_calloc(N, sizeof(uint32_t));
  uint32_t *got = (uint32_t *)checked_calloc(N, sizeof(uint32_t));
  uint64_t x = MCO_GOLDEN_GAMMA;
  for (size_t i = 0; i < PAIRS; ++i) {
    uint32_t a = (uint32_t)(next_random(&x) % N), r = (uint32_t)next_random(&x);
    uint32_t b = r % 4 ? (a + 1 + r % 7) % N : r % N;
    pairs[2 * i] = a, pairs[2 * i + 1] = b;
  }
  for (uint32_t i = 0; i < N; ++i) want[i] = i;
  for (size_t i = 0; i < PAIRS; ++i) mco_uf_union(want, pairs[2 * i], pairs[2 * i + 1]);
  for (uint32_t i = 0; i < N; ++i) want[i] = mco_uf_find(want, i);
  for (int threads = 1; threads <= 4; threads *= 2) {
    for (uint32_t i = 0; i < N; ++i) got[i] = i;
    shared_unions u = {got, pairs, PAIRS};
    mco_parallel(threads, union_part, &u);
    uint32_t wrong = 0;
    for (uint32_t i = 0; i < N; ++i) wrong += mco_uf_find(got, i) != want[i];
    CHECK_EQ_U(wrong, 0);
  }
  free(pairs);
  free(want);
  free(got);
}

int main(void) {
  RUN(test_smaller_root_kept);
  RUN(test_against_brute_force);
  RUN(test_shared_unions);
  FINISH();
}
