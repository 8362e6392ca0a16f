/*
 * Union-find over 32-bit ids (path compression, the smaller root kept), its
 * union that threads may share (compare-and-swap), and the labelling of its
 * sets in order of their lowest element.
 */
#include "common/common.h"

uint32_t mco_uf_find(uint32_t *parent, uint32_t x) {
  uint32_t root = x;
  while (parent[root] != root) root = parent[root];
  while (parent[x] != root) {
    uint32_t next = parent[x];
    parent[x] = root;
    x = next;
  }
  return root;
}

void mco_uf_union(uint32_t *parent, uint32_t a, uint32_t b) {
  a = mco_uf_find(parent, a);
  b = mco_uf_find(parent, b);
  if (a < b)
    parent[b] = a;
  else if (b < a)
    parent[a] = b;
}

/* The shared union: a root is linked under a smaller one by compare-and-swap,
   and paths are halved; parents only ever decrease, so a set's root is its
   lowest element whatever the interleaving. */
static uint32_t find_shared(uint32_t *parent, uint32_t x) {
  for (;;) {
    uint32_t p = __atomic_load_n(&parent[x], __ATOMIC_RELAXED);
    if (p == x) return x;
    uint32_t g = __atomic_load_n(&parent[p], __ATOMIC_RELAXED);
    if (g == p) return p;
    __atomic_compare_exchange_n(&parent[x], &p, g, 0, __ATOMIC_RELAXED, __ATOMIC_RELAXED);
    x = g;
  }
}

void mco_uf_union_shared(uint32_t *parent, uint32_t a, uint32_t b) {
  for (;;) {
    a = find_shared(parent, a);
    b = find_shared(parent, b);
    if (a == b) return;
    if (a < b) {
      uint32_t t = a;
      a = b;
      b = t;
    }
    uint32_t expected = a;
    if (__atomic_compare_exchange_n(&parent[a], &expected, b, 0, __ATOMIC_RELAXED,
                                    __ATOMIC_RELAXED))
      return;
  }
}

uint32_t mco_uf_label(uint32_t *parent, uint32_t count) {
  uint32_t labels = 0;
  for (uint32_t i = 0; i < count; ++i) parent[i] = mco_uf_find(parent, i);
  /* roots are the lowest members: label them in order, in place */
  for (uint32_t i = 0; i < count; ++i) parent[i] = parent[i] == i ? labels++ : parent[parent[i]];
  return labels;
}
