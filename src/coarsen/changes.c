/*
 * The changes of topology the coarsening makes, listed as they are made
 * (docs/method.md sections 2 and 6): their names, the growable list, and
 * the components the budget drops.
 */
#include "coarsen/stages.h"

#include <stdlib.h>
#include <string.h>

const char *mco_topology_change_name(mco_topology_change_kind kind) {
  static const char *const names[MCO_CHANGE_KIND_COUNT] = {
      "hole_closed",       "handle_cut",      "component_dropped", "hole_closed_coarse",
      "handle_cut_coarse", "neck_cut_coarse", "hole_opened_coarse"};
  return (unsigned)kind < MCO_CHANGE_KIND_COUNT ? names[kind] : "unknown";
}

int mco_change_add(mco_change_list *list, mco_topology_change_kind kind, const double *point,
                   uint32_t component) {
  if (list->count == list->capacity) {
    uint32_t grown = list->capacity ? 2 * list->capacity : 16;
    mco_topology_change *p =
        (mco_topology_change *)mco_realloc_array(list->items, grown, sizeof *p);
    if (!p) return 0;
    list->items = p;
    list->capacity = grown;
  }
  mco_topology_change *c = &list->items[list->count++];
  c->kind = kind;
  memcpy(c->point, point, sizeof c->point);
  c->component = component;
  return 1;
}

mco_result mco_change_add_dropped(const mco_mesh *clean, const mco_topology *t,
                                  const uint32_t *budget, mco_change_list *changes) {
  uint32_t C = t->component_count;
  uint32_t *first = (uint32_t *)mco_alloc_array((size_t)C + 1, sizeof(uint32_t));
  if (!first) return MCO_ERROR_OUT_OF_MEMORY;
  memset(first, 0xff, sizeof(uint32_t) * C);
  for (uint32_t f = clean->face_count; f-- > 0;) first[t->face_component[f]] = f;
  mco_result r = MCO_OK;
  for (uint32_t c = 0; r == MCO_OK && c < C; ++c)
    if (!budget[c] && first[c] != MCO_NONE &&
        !mco_change_add(changes, MCO_CHANGE_COMPONENT_DROPPED,
                        clean->positions + 3 * (size_t)clean->indices[3 * (size_t)first[c]], c))
      r = MCO_ERROR_OUT_OF_MEMORY;
  free(first);
  return r;
}
