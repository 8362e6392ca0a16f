/*
 * The budget per component (docs/method.md section 2): n shared over the
 * edge-connected components in proportion to area, by largest remainder,
 * each kept component getting its minimum first (4 clusters when closed, 3
 * with boundary); below the sum of the minima the smallest components get
 * none. The paper leaves the number of clusters per component open; ACVD
 * clusters the whole mesh at once. Also each working piece's budget, where
 * a cut made pieces of a component (shared the same way).
 */
#include "coarsen/stages.h"

#include <stdlib.h>
#include <string.h>

/* components by a key, largest first, ties by lower index */
typedef struct keyed_index {
  double key;
  uint32_t index;
} keyed_index;

static int compare_keyed_descending(const void *a, const void *b) {
  const keyed_index *x = (const keyed_index *)a, *y = (const keyed_index *)b;
  if (x->key != y->key) return x->key > y->key ? -1 : 1;
  return x->index < y->index ? -1 : x->index > y->index;
}

mco_result mco_cluster_budget(const double *component_area, const uint8_t *component_closed,
                              uint32_t component_count, uint32_t n, uint32_t *budget) {
  for (uint32_t c = 0; c < component_count; ++c) budget[c] = 0;
  keyed_index *order =
      (keyed_index *)mco_alloc_array((size_t)component_count + 1, sizeof(keyed_index));
  if (!order) return MCO_ERROR_OUT_OF_MEMORY;
  /* components kept: the largest by area while their minima fit (the
     smallest are dropped, budget 0) */
  for (uint32_t c = 0; c < component_count; ++c)
    order[c].key = component_area[c], order[c].index = c;
  qsort(order, component_count, sizeof *order, compare_keyed_descending);
  uint32_t used = 0, kept = 0;
  double area = 0;
  for (; kept < component_count; ++kept) {
    uint32_t c = order[kept].index, need = component_closed[c] ? 4 : 3;
    if (used + need > n) break; /* this one and every smaller one are dropped */
    used += need;
    area += component_area[c];
  }
  if (used == 0) {
    free(order);
    return MCO_ERROR_INVALID_ARGUMENT; /* n below the largest component's minimum */
  }
  /* minima first, then the whole parts of the area shares, then one more
     each by largest remainder (in area order again should any be left) */
  uint32_t rest = n - used, given = 0;
  keyed_index *by_area = order,
              *by_remainder = (keyed_index *)mco_alloc_array((size_t)kept + 1, sizeof(keyed_index));
  if (!by_remainder) {
    free(order);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  /* the whole parts go in index order (they may exhaust `rest` early) */
  uint8_t *is_kept = (uint8_t *)mco_calloc_array((size_t)component_count + 1, 1);
  if (!is_kept) {
    free(by_remainder);
    free(order);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t i = 0; i < kept; ++i) is_kept[by_area[i].index] = 1;
  for (uint32_t c = 0, i = 0; c < component_count; ++c) {
    if (!is_kept[c]) continue;
    double share = area > 0 ? (double)n * component_area[c] / area : 0;
    double minimum = component_closed[c] ? 4 : 3;
    double extra = share > minimum ? share - minimum : 0;
    uint32_t whole = (uint32_t)extra;
    if (whole > rest - given) whole = rest - given;
    budget[c] = (uint32_t)minimum + whole;
    given += whole;
    by_remainder[i].key = extra - whole, by_remainder[i].index = c;
    ++i;
  }
  free(is_kept);
  qsort(by_remainder, kept, sizeof *by_remainder, compare_keyed_descending);
  for (uint32_t i = 0; given < rest && i < kept; ++i, ++given) budget[by_remainder[i].index]++;
  for (uint32_t i = 0; given < rest; i = (i + 1) % kept, ++given) budget[by_area[i].index]++;
  free(by_remainder);
  free(order);
  return MCO_OK;
}

/* ---- the working mesh's pieces ---- */

/* Each working component's budget: its cleaned component's, shared by
   area (mco_cluster_budget) where a neck cut made pieces of it. */
static mco_result split_budgets(mco_work *w, const uint32_t *budget, uint32_t C) {
  uint32_t K = w->topo.component_count;
  uint32_t *group_of = (uint32_t *)mco_alloc_array((size_t)K + 1, sizeof(uint32_t));
  uint32_t *pieces = (uint32_t *)mco_calloc_array((size_t)C + 1, sizeof(uint32_t));
  uint32_t *list = (uint32_t *)mco_alloc_array((size_t)K + 1, sizeof(uint32_t));
  double *list_area = (double *)mco_alloc_array((size_t)K + 1, sizeof(double));
  uint8_t *list_closed = (uint8_t *)mco_alloc_array((size_t)K + 1, 1);
  uint32_t *share = (uint32_t *)mco_alloc_array((size_t)K + 1, sizeof(uint32_t));
  mco_component *components = NULL; /* area and boundary of each piece */
  uint32_t component_count = 0;
  mco_result r = group_of && pieces && list && list_area && list_closed && share
                     ? MCO_OK
                     : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK)
    r = mco_topology_describe(&w->mesh, &w->topo, NULL, &components, &component_count);
  if (r == MCO_OK) {
    memset(group_of, 0xff, sizeof(uint32_t) * K);
    for (uint32_t f = 0; f < w->mesh.face_count; ++f) {
      uint32_t k = w->topo.face_component[f];
      if (group_of[k] == MCO_NONE) group_of[k] = w->group[f], pieces[w->group[f]]++;
    }
    for (uint32_t k = 0; k < K; ++k)
      w->budget[k] = pieces[group_of[k]] == 1 ? budget[group_of[k]] : 0;
  }
  for (uint32_t g = 0; r == MCO_OK && g < C; ++g) {
    if (pieces[g] < 2) continue;
    uint32_t m = 0;
    for (uint32_t k = 0; k < K; ++k)
      if (group_of[k] == g)
        list[m] = k, list_area[m] = components[k].area,
        list_closed[m] = components[k].boundary_edges == 0, ++m;
    r = mco_cluster_budget(list_area, list_closed, m, budget[g], share);
    if (r == MCO_ERROR_INVALID_ARGUMENT) r = MCO_ERROR_INTERNAL;
    for (uint32_t i = 0; r == MCO_OK && i < m; ++i) w->budget[list[i]] = share[i];
  }
  free(group_of);
  free(pieces);
  free(components);
  free(list);
  free(list_area);
  free(list_closed);
  free(share);
  return r;
}

mco_result mco_work_budgets(mco_work *w, const uint32_t *budget, uint32_t C, uint32_t n) {
  free(w->budget);
  w->budget = (uint32_t *)mco_calloc_array((size_t)w->topo.component_count + 1, sizeof(uint32_t));
  if (!w->budget) return MCO_ERROR_OUT_OF_MEMORY;
  mco_result r = split_budgets(w, budget, C);
  uint64_t sum = 0;
  for (uint32_t c = 0; r == MCO_OK && c < w->topo.component_count; ++c) sum += w->budget[c];
  if (r == MCO_OK && sum != n) r = MCO_ERROR_INTERNAL; /* cannot happen */
  return r;
}
