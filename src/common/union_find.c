/*
 * Union-find over 32-bit ids (path compression, the smaller root kept) and
 * the labelling of its sets in order of their lowest element.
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

uint32_t mco_uf_label(uint32_t *parent, uint32_t count) {
  uint32_t labels = 0;
  for (uint32_t i = 0; i < count; ++i) parent[i] = mco_uf_find(parent, i);
  /* roots are the lowest members: label them in order, in place */
  for (uint32_t i = 0; i < count; ++i) parent[i] = parent[i] == i ? labels++ : parent[parent[i]];
  return labels;
}
