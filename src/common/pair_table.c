/*
 * A table of unordered pairs of 32-bit indices (open addressing with linear
 * probing over a power-of-two number of slots, keyed by mco_pair_key and
 * hashed with mco_splitmix64), each pair with 0 to 2 counts: the contacts
 * between clusters of the minimisation and of the dual, the dual's
 * diagonals. The keys and the counts are separate arrays (a table of n
 * slots takes n (8 + 4 values) bytes), both zeroed when made; a slot is
 * never emptied but by making the table again, so a pair added finds its
 * counts zero.
 * Made again, when half its slots are taken, with room for four times the
 * pairs still live, dropping those whose counts are all zero. Lookups
 * depend on the pairs held only, never on where they sit.
 */
#include "common/common.h"

#include <stdlib.h>
#include <string.h>

int mco_pair_table_init(mco_pair_table *t, int values, size_t slots) {
  size_t size = 64;
  while (size < slots) size <<= 1;
  memset(t, 0, sizeof *t);
  t->values = values;
  t->keys = (uint64_t *)mco_calloc_array(size, sizeof(uint64_t));
  t->counts = values ? (uint32_t *)mco_calloc_array(size * (size_t)values, sizeof(uint32_t)) : NULL;
  if (!t->keys || (values && !t->counts)) {
    mco_pair_table_free(t);
    return 0;
  }
  t->size = size;
  return 1;
}

void mco_pair_table_free(mco_pair_table *t) {
  free(t->keys);
  free(t->counts);
  t->keys = NULL, t->counts = NULL;
  t->size = t->used = 0;
}

/* A pair that stays when the table is made again: any, in a table of no
   counts; else one with a count that is not zero. */
static int live(const mco_pair_table *t, size_t i) {
  if (!t->keys[i]) return 0;
  if (t->values == 0) return 1;
  const uint32_t *c = t->counts + i * (size_t)t->values;
  return c[0] || (t->values == 2 && c[1]);
}

int mco_pair_table_grow(mco_pair_table *t) {
  size_t alive = 0;
  for (size_t i = 0; i < t->size; ++i) alive += live(t, i);
  size_t size = t->size, values = (size_t)t->values;
  while (size < 4 * (alive + 1)) size <<= 1;
  mco_pair_table bigger;
  if (!mco_pair_table_init(&bigger, t->values, size)) return 0;
  for (size_t i = 0; i < t->size; ++i) {
    if (!live(t, i)) continue;
    size_t j = mco_pair_slot(&bigger, t->keys[i]);
    bigger.keys[j] = t->keys[i];
    if (values)
      memcpy(bigger.counts + j * values, t->counts + i * values, values * sizeof(uint32_t));
  }
  bigger.used = alive;
  mco_pair_table_free(t);
  *t = bigger;
  return 1;
}
