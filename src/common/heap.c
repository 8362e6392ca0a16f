/*
 * A binary min-heap of (key, a, b) items, ties broken by a then b, so that
 * every pop order is deterministic.
 */
#include "common/common.h"

#include <stdlib.h>

static int heap_less(const mco_heap_item *x, const mco_heap_item *y) {
  if (x->key != y->key) return x->key < y->key;
  if (x->a != y->a) return x->a < y->a;
  return x->b < y->b; /* deterministic ties */
}

int mco_heap_reserve(mco_heap *h, size_t capacity) {
  if (capacity <= h->capacity) return 1;
  mco_heap_item *p = (mco_heap_item *)mco_realloc_array(h->items, capacity, sizeof(mco_heap_item));
  if (!p) return 0;
  h->items = p;
  h->capacity = capacity;
  return 1;
}

int mco_heap_push(mco_heap *h, mco_heap_item item) {
  if (h->size == h->capacity && !mco_heap_reserve(h, h->capacity ? 2 * h->capacity : 1024))
    return 0;
  size_t i = h->size++;
  while (i > 0) {
    size_t parent = (i - 1) / 2;
    if (!heap_less(&item, &h->items[parent])) break;
    h->items[i] = h->items[parent];
    i = parent;
  }
  h->items[i] = item;
  return 1;
}

mco_heap_item mco_heap_pop(mco_heap *h) {
  mco_heap_item top = h->items[0], last = h->items[--h->size];
  size_t i = 0;
  for (;;) {
    size_t child = 2 * i + 1;
    if (child >= h->size) break;
    if (child + 1 < h->size && heap_less(&h->items[child + 1], &h->items[child])) ++child;
    if (!heap_less(&h->items[child], &last)) break;
    h->items[i] = h->items[child];
    i = child;
  }
  if (h->size) h->items[i] = last;
  return top;
}
