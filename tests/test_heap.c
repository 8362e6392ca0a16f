/*
 * Tests of the binary min-heap (common/heap.c): items pop in key order,
 * ties by a then b, against a sorted reference over random items (with
 * pushes and pops interleaved too); mco_heap_reserve makes room and never
 * shrinks; out of memory (mco_alloc_failure_after), a reserve or a push
 * fails with the heap kept as it was.
 */
#include "check.h"
#include "fixtures.h"
#include "common/common.h"

#include <stdlib.h>
#include <string.h>

static int item_order(const void *x, const void *y) {
  const mco_heap_item *p = (const mco_heap_item *)x, *q = (const mco_heap_item *)y;
  if (p->key != q->key) return p->key < q->key ? -1 : 1;
  if (p->a != q->a) return p->a < q->a ? -1 : 1;
  return (p->b > q->b) - (p->b < q->b);
}

static int same_item(mco_heap_item x, mco_heap_item y) {
  return x.key == y.key && x.a == y.a && x.b == y.b;
}

/* A random item: few keys (ties), few a's (ties by a), some negative keys. */
static mco_heap_item random_item(uint64_t *x) {
  uint64_t r = next_random(x);
  mco_heap_item item = {(double)(int)(r % 23) - 5.5, (uint32_t)(r >> 20) % 7,
                        (uint32_t)(r >> 40) % 1000};
  if (r % 11 == 0) item.key = uniform_pm1(x) * 1e6; /* a key of its own */
  return item;
}

/* 20,000 random items pushed then popped: exactly the reference sorted by
   key, a, b; the heap empty after. Then the same items pushed in reverse
   order: the same pops. */
static void test_pops_in_order(void) {
  enum { N = 20000 };
  mco_heap_item *items = (mco_heap_item *)checked_calloc(N, sizeof(mco_heap_item));
  mco_heap_item *sorted = (mco_heap_item *)checked_calloc(N, sizeof(mco_heap_item));
  uint64_t x = MCO_GOLDEN_GAMMA;
  for (size_t i = 0; i < N; ++i) items[i] = sorted[i] = random_item(&x);
  qsort(sorted, N, sizeof(mco_heap_item), item_order);
  for (int reverse = 0; reverse < 2; ++reverse) {
    mco_heap h = {NULL, 0, 0};
    for (size_t i = 0; i < N; ++i) CHECK(mco_heap_push(&h, items[reverse ? N - 1 - i : i]));
    CHECK_EQ_U(h.size, N);
    size_t wrong = 0;
    for (size_t i = 0; i < N; ++i) wrong += !same_item(mco_heap_pop(&h), sorted[i]);
    CHECK_EQ_U(wrong, 0);
    CHECK_EQ_U(h.size, 0);
    free(h.items);
  }
  /* ties by a, then by b, spelled out */
  mco_heap h = {NULL, 0, 0};
  const mco_heap_item tie[] = {{1, 2, 0}, {1, 1, 9}, {0.5, 9, 9}, {1, 1, 3}, {1, 2, 1}, {1, 1, 3}};
  for (int i = 0; i < 6; ++i) CHECK(mco_heap_push(&h, tie[i]));
  const mco_heap_item want[] = {{0.5, 9, 9}, {1, 1, 3}, {1, 1, 3}, {1, 1, 9}, {1, 2, 0}, {1, 2, 1}};
  for (int i = 0; i < 6; ++i) CHECK(same_item(mco_heap_pop(&h), want[i]));
  CHECK_EQ_U(h.size, 0);
  free(h.items);
  free(items);
  free(sorted);
}

/* Pushes and pops interleaved at random: every pop is the least item of a
   reference multiset (a sorted array kept by hand). */
static void test_interleaved(void) {
  enum { N = 6000 };
  mco_heap_item *ref = (mco_heap_item *)checked_calloc(N, sizeof(mco_heap_item));
  size_t count = 0, wrong = 0, pops = 0;
  mco_heap h = {NULL, 0, 0};
  uint64_t x = 777;
  for (int step = 0; step < N; ++step) {
    if (count > 0 && next_random(&x) % 3 == 0) {
      mco_heap_item top = mco_heap_pop(&h);
      wrong += !same_item(top, ref[0]);
      memmove(ref, ref + 1, (count - 1) * sizeof(mco_heap_item));
      --count, ++pops;
    } else {
      mco_heap_item item = random_item(&x);
      CHECK(mco_heap_push(&h, item));
      size_t at = count;
      while (at > 0 && item_order(&ref[at - 1], &item) > 0) --at;
      memmove(ref + at + 1, ref + at, (count - at) * sizeof(mco_heap_item));
      ref[at] = item, ++count;
    }
    if (h.size != count) ++wrong;
  }
  while (count > 0) {
    wrong += !same_item(mco_heap_pop(&h), ref[0]);
    memmove(ref, ref + 1, (count - 1) * sizeof(mco_heap_item));
    --count, ++pops;
  }
  CHECK_EQ_U(wrong, 0);
  CHECK(pops > N / 4);
  CHECK_EQ_U(h.size, 0);
  free(h.items);
  free(ref);
}

/* mco_heap_reserve: room for that many (pushes up to it allocate nothing),
   a smaller reserve keeps the room; out of memory a reserve and a push
   that needs room fail and leave the heap (items, size, capacity) as it
   was, still popping in order; a push with room left needs no allocation. */
static void test_reserve_and_out_of_memory(void) {
  mco_heap h = {NULL, 0, 0};
  CHECK(mco_heap_reserve(&h, 10));
  CHECK(h.capacity >= 10 && h.items != NULL && h.size == 0);
  mco_heap_item *items = h.items;
  size_t capacity = h.capacity;
  CHECK(mco_heap_reserve(&h, 5));
  CHECK(h.items == items && h.capacity == capacity);
  /* the room reserved is used: no allocation until it is full */
  mco_alloc_failure_after(1);
  for (uint32_t i = 0; i < capacity; ++i)
    CHECK(mco_heap_push(&h, (mco_heap_item){(double)(capacity - i), i, 0}));
  CHECK(mco_alloc_count() == 0);
  /* full: the next push needs room, and it fails */
  CHECK(!mco_heap_push(&h, (mco_heap_item){-1, 0, 0}));
  CHECK(h.items == items && h.capacity == capacity && h.size == capacity);
  mco_alloc_failure_after(1);
  CHECK(!mco_heap_reserve(&h, 4 * capacity));
  CHECK(h.items == items && h.capacity == capacity && h.size == capacity);
  mco_alloc_failure_after(0);
  /* the heap as it was: its items pop in order */
  for (uint32_t i = 0; i < capacity; ++i) {
    mco_heap_item top = mco_heap_pop(&h);
    CHECK(top.key == (double)(i + 1) && top.a == capacity - 1 - i);
  }
  /* allocations succeed again: push grows the heap */
  for (uint32_t i = 0; i < 3 * capacity; ++i)
    CHECK(mco_heap_push(&h, (mco_heap_item){(double)(i % 5), i, 0}));
  CHECK(h.capacity >= 3 * capacity && h.size == 3 * capacity);
  double last = -1;
  for (uint32_t i = 0; i < 3 * capacity; ++i) {
    mco_heap_item top = mco_heap_pop(&h);
    CHECK(top.key >= last);
    last = top.key;
  }
  free(h.items);
  /* the first push of an empty heap fails out of memory, leaving it empty */
  mco_heap e = {NULL, 0, 0};
  mco_alloc_failure_after(1);
  CHECK(!mco_heap_push(&e, (mco_heap_item){1, 1, 1}));
  CHECK(e.items == NULL && e.size == 0 && e.capacity == 0);
  mco_alloc_failure_after(1);
  CHECK(!mco_heap_reserve(&e, 100));
  CHECK(e.items == NULL && e.capacity == 0);
  mco_alloc_failure_after(0);
  CHECK(mco_heap_push(&e, (mco_heap_item){1, 1, 1}));
  CHECK(e.size == 1 && same_item(mco_heap_pop(&e), (mco_heap_item){1, 1, 1}));
  free(e.items);
}

int main(void) {
  RUN(test_pops_in_order);
  RUN(test_interleaved);
  RUN(test_reserve_and_out_of_memory);
  FINISH();
}
