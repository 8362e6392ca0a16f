/*
 * The changes of topology the coarsening makes, listed as they are made:
 * their names and the growable list.
 */
#include "coarsen/coarsen.h"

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
