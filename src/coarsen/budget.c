/*
 * The budget per component (docs/method.md section 2). By shape (the
 * default): the components kept are those whose dropping would move the
 * surface farther than the error the kept ones are left with, as small an
 * error as n allows; each kept one gets what that error needs, the rest in
 * proportion to area. By area: every component whose minimum fits, largest
 * first, in proportion to area, by largest remainder, each kept component
 * getting its minimum first (4 clusters when closed, 3 with boundary). The
 * paper leaves the number of clusters per component open; ACVD clusters
 * the whole mesh at once. Also each working piece's budget, where a cut
 * made pieces of a component (shared by area).
 */
#include "coarsen/stages.h"

#include <math.h>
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

/* ---- by shape ---- */

/* The error of a kept component, as a share of its cluster diameter D:
   measured, the two-sided Hausdorff distance of the output is 0.38 to 0.71
   D on the scans and CAD parts (bunny at 500 and 2,000, igea at 5,000,
   fandisk at 500). */
#define ERROR_PER_DIAMETER 0.5
/* Points of a component whose distance to the larger ones is looked up:
   so many of its vertices (spread in the order met: its extremes are
   vertices), and so many points spread by area (the inside of large
   faces, far from their corners). */
enum { VERTEX_SAMPLES = 256, AREA_SAMPLES = 256 };

/* The component of largest area, the first of equals (as the range of n
   has it). */
static uint32_t largest_component(const double *area, uint32_t C) {
  uint32_t largest = 0;
  for (uint32_t c = 1; c < C; ++c)
    if (area[c] > area[largest]) largest = c;
  return largest;
}

/* component -> its place in the order by area, largest first */
static mco_result area_ranks(const double *area, uint32_t C, uint32_t *rank) {
  keyed_index *order = (keyed_index *)mco_alloc_array((size_t)C + 1, sizeof(keyed_index));
  if (!order) return MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t c = 0; c < C; ++c) order[c].key = area[c], order[c].index = c;
  qsort(order, C, sizeof *order, compare_keyed_descending);
  for (uint32_t i = 0; i < C; ++i) rank[order[i].index] = i;
  free(order);
  return MCO_OK;
}

/* What the search of the distances shares. */
typedef struct part_search {
  const mco_mesh *mesh;
  const mco_topology *t;
  mco_bvh bvh;
  uint32_t *rank;      /* per component: its place by area, largest first */
  uint32_t *face_rank; /* per face: its component's */
  uint32_t *node_rank, *stack;
  double *distance2; /* per component: the largest squared distance found */
} part_search;

/* Point q of component c: its distance to the larger components. */
static void farther(part_search *s, uint32_t c, const double *q) {
  double d = mco_bvh_distance2_below(&s->bvh, q, s->stack, s->face_rank, s->node_rank, s->rank[c]);
  if (d > s->distance2[c]) s->distance2[c] = d;
}

/* Every stride-th vertex of each component, VERTEX_SAMPLES at most. */
static mco_result sample_vertices(part_search *s) {
  const mco_mesh *mesh = s->mesh;
  const uint32_t V = mesh->vertex_count, F = mesh->face_count, C = s->t->component_count;
  uint32_t *component = (uint32_t *)mco_alloc_array((size_t)V + 1, sizeof(uint32_t));
  uint32_t *count = (uint32_t *)mco_calloc_array((size_t)C + 1, sizeof(uint32_t));
  uint32_t *met = (uint32_t *)mco_calloc_array((size_t)C + 1, sizeof(uint32_t));
  mco_result r = component && count && met ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    memset(component, 0xff, sizeof(uint32_t) * V);
    for (uint32_t f = 0; f < F; ++f)
      for (int k = 0; k < 3; ++k) {
        uint32_t v = mesh->indices[3 * (size_t)f + (size_t)k], c = s->t->face_component[f];
        if (component[v] == MCO_NONE) component[v] = c, count[c]++;
      }
    for (uint32_t v = 0; v < V; ++v) {
      uint32_t c = component[v];
      if (c == MCO_NONE || s->rank[c] == 0) continue;
      uint32_t stride = (count[c] + VERTEX_SAMPLES - 1) / VERTEX_SAMPLES;
      if (met[c]++ % stride == 0) farther(s, c, mesh->positions + 3 * (size_t)v);
    }
  }
  free(component);
  free(count);
  free(met);
  return r;
}

/* Points of each component spread by area, as many as it has faces,
   AREA_SAMPLES at most: a face's points at the steps of area it covers,
   each at the next point of a low-discrepancy sequence over the face. */
static mco_result sample_area(part_search *s, const double *area) {
  const uint32_t F = s->mesh->face_count, C = s->t->component_count;
  uint32_t *taken = (uint32_t *)mco_calloc_array((size_t)C + 1, sizeof(uint32_t));
  uint32_t *samples = (uint32_t *)mco_calloc_array((size_t)C + 1, sizeof(uint32_t));
  double *swept = (double *)mco_calloc_array((size_t)C + 1, sizeof(double));
  mco_result r = taken && samples && swept ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t f = 0; r == MCO_OK && f < F; ++f)
    if (samples[s->t->face_component[f]] < AREA_SAMPLES) samples[s->t->face_component[f]]++;
  for (uint32_t f = 0; r == MCO_OK && f < F; ++f) {
    uint32_t c = s->t->face_component[f];
    if (s->rank[c] == 0 || !(area[c] > 0)) continue;
    const double *a = mco_face_vertex(s->mesh, f, 0), *b = mco_face_vertex(s->mesh, f, 1),
                 *e = mco_face_vertex(s->mesh, f, 2);
    double step = area[c] / samples[c];
    swept[c] += mco_triangle_area(a, b, e);
    for (uint32_t i = 0; taken[c] < samples[c] && (taken[c] + 0.5) * step <= swept[c];
         ++i, ++taken[c]) {
      double u = fmod(0.5 + i * 0.6180339887498949, 1), w = fmod(0.5 + i * 0.7548776662466927, 1);
      if (u + w > 1) u = 1 - u, w = 1 - w;
      double q[3];
      for (int k = 0; k < 3; ++k) q[k] = a[k] + u * (b[k] - a[k]) + w * (e[k] - a[k]);
      farther(s, c, q);
    }
  }
  free(taken);
  free(samples);
  free(swept);
  return r;
}

/* Cells a side of the grid that tells which faces lie near a smaller part,
   and the most cells the smaller parts' boxes may cover before every face
   is taken as near. */
enum { NEAR_GRID = 64, NEAR_CELLS_MOST = 8 * NEAR_GRID * NEAR_GRID * NEAR_GRID };

/* The cells of box lo..hi (clamped to the grid at `origin`, cells `cell`
   wide) into the range i0..i1 per axis. */
static void cells_of(const double *lo, const double *hi, const double *origin, double cell, int *i0,
                     int *i1) {
  for (int k = 0; k < 3; ++k) {
    double a = (lo[k] - origin[k]) / cell, b = (hi[k] - origin[k]) / cell;
    i0[k] = a < 0 ? 0 : a >= NEAR_GRID ? NEAR_GRID - 1 : (int)a;
    i1[k] = b < 0 ? 0 : b >= NEAR_GRID ? NEAR_GRID - 1 : (int)b;
  }
}

/* near[f] = 1 for the faces the distances can need: those of every part
   but the largest, and those within `cap` of one (their boxes meeting a
   cell that a smaller part's box, grown by cap, covers); all where cap is
   not finite or the boxes cover too much. */
static mco_result near_faces(const mco_mesh *mesh, const mco_topology *t, const uint32_t *rank,
                             double cap, uint8_t *near) {
  const uint32_t F = mesh->face_count, C = t->component_count;
  memset(near, 1, F);
  if (!isfinite(cap)) return MCO_OK;
  double *box = (double *)mco_alloc_array(6 * (size_t)C + 6, sizeof(double));
  uint8_t *grid = (uint8_t *)mco_calloc_array((size_t)NEAR_GRID * NEAR_GRID * NEAR_GRID, 1);
  mco_result r = box && grid ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  double origin[3] = {INFINITY, INFINITY, INFINITY}, top[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (uint32_t c = 0; r == MCO_OK && c <= C; ++c)
    for (int k = 0; k < 3; ++k)
      box[6 * (size_t)c + k] = INFINITY, box[6 * (size_t)c + 3 + k] = -INFINITY;
  for (uint32_t f = 0; r == MCO_OK && f < F; ++f)
    for (int j = 0; j < 3; ++j) {
      const double *p = mco_face_vertex(mesh, f, j);
      double *b = box + 6 * (size_t)t->face_component[f];
      for (int k = 0; k < 3; ++k) {
        if (p[k] < b[k]) b[k] = p[k];
        if (p[k] > b[3 + k]) b[3 + k] = p[k];
        if (p[k] < origin[k]) origin[k] = p[k];
        if (p[k] > top[k]) top[k] = p[k];
      }
    }
  double extent = 0;
  for (int k = 0; k < 3; ++k)
    if (top[k] - origin[k] > extent) extent = top[k] - origin[k];
  double cell = extent > 0 ? extent / (NEAR_GRID - 1) : 1;
  uint64_t covered = 0;
  for (uint32_t c = 0; r == MCO_OK && c < C && covered <= NEAR_CELLS_MOST; ++c) {
    if (rank[c] == 0) continue;
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k)
      lo[k] = box[6 * (size_t)c + k] - cap, hi[k] = box[6 * (size_t)c + 3 + k] + cap;
    int i0[3], i1[3];
    cells_of(lo, hi, origin, cell, i0, i1);
    covered += (uint64_t)(i1[0] - i0[0] + 1) * (uint64_t)(i1[1] - i0[1] + 1) *
               (uint64_t)(i1[2] - i0[2] + 1);
    if (covered > NEAR_CELLS_MOST) break;
    for (int z = i0[2]; z <= i1[2]; ++z)
      for (int y = i0[1]; y <= i1[1]; ++y)
        memset(grid + ((size_t)z * NEAR_GRID + (size_t)y) * NEAR_GRID + (size_t)i0[0], 1,
               (size_t)(i1[0] - i0[0] + 1));
  }
  for (uint32_t f = 0; r == MCO_OK && covered <= NEAR_CELLS_MOST && f < F; ++f) {
    if (rank[t->face_component[f]] != 0) continue;
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) lo[k] = INFINITY, hi[k] = -INFINITY;
    for (int j = 0; j < 3; ++j) {
      const double *p = mco_face_vertex(mesh, f, j);
      for (int k = 0; k < 3; ++k)
        lo[k] = p[k] < lo[k] ? p[k] : lo[k], hi[k] = p[k] > hi[k] ? p[k] : hi[k];
    }
    int i0[3], i1[3], hit = 0;
    cells_of(lo, hi, origin, cell, i0, i1);
    for (int z = i0[2]; z <= i1[2] && !hit; ++z)
      for (int y = i0[1]; y <= i1[1] && !hit; ++y)
        for (int x = i0[0]; x <= i1[0] && !hit; ++x)
          hit = grid[((size_t)z * NEAR_GRID + (size_t)y) * NEAR_GRID + (size_t)x];
    near[f] = (uint8_t)hit;
  }
  free(box);
  free(grid);
  return r;
}

mco_result mco_part_distances(const mco_mesh *mesh, const mco_topology *t, const double *area,
                              double cap, double *distance) {
  const uint32_t C = t->component_count, F = mesh->face_count;
  for (uint32_t c = 0; c < C; ++c) distance[c] = 0;
  part_search s;
  memset(&s, 0, sizeof s);
  s.t = t, s.distance2 = distance;
  s.rank = (uint32_t *)mco_alloc_array((size_t)C + 1, sizeof(uint32_t));
  mco_result r = s.rank ? area_ranks(area, C, s.rank) : MCO_ERROR_OUT_OF_MEMORY;
  /* the hierarchy over the faces near the smaller parts only (a scan with
     a few specks: a few of its faces), a mesh of those on the same
     positions */
  mco_mesh near_mesh;
  memset(&near_mesh, 0, sizeof near_mesh);
  uint8_t *near = NULL;
  if (r == MCO_OK && C > 1) {
    near = (uint8_t *)mco_alloc_array((size_t)F + 1, 1);
    r = near ? near_faces(mesh, t, s.rank, cap, near) : MCO_ERROR_OUT_OF_MEMORY;
  }
  if (r == MCO_OK && near) {
    uint32_t kept = 0;
    for (uint32_t f = 0; f < F; ++f) kept += near[f];
    near_mesh.positions = mesh->positions;
    near_mesh.vertex_count = mesh->vertex_count;
    near_mesh.indices = (uint32_t *)mco_alloc_array(3 * (size_t)kept + 1, sizeof(uint32_t));
    s.face_rank = (uint32_t *)mco_alloc_array((size_t)kept + 1, sizeof(uint32_t));
    r = near_mesh.indices && s.face_rank ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
    for (uint32_t f = 0; r == MCO_OK && f < F; ++f) {
      if (!near[f]) continue;
      memcpy(near_mesh.indices + 3 * (size_t)near_mesh.face_count, mesh->indices + 3 * (size_t)f,
             3 * sizeof(uint32_t));
      s.face_rank[near_mesh.face_count++] = s.rank[t->face_component[f]];
    }
    s.mesh = mesh;
    if (r == MCO_OK) r = mco_bvh_build(&near_mesh, &s.bvh);
    if (r == MCO_OK) {
      s.node_rank = (uint32_t *)mco_alloc_array((size_t)s.bvh.node_count + 1, sizeof(uint32_t));
      s.stack = (uint32_t *)mco_alloc_array(2 * (size_t)s.bvh.node_count + 64, sizeof(uint32_t));
      if (!s.node_rank || !s.stack) r = MCO_ERROR_OUT_OF_MEMORY;
    }
    if (r == MCO_OK) {
      mco_bvh_node_min(&s.bvh, s.face_rank, s.node_rank);
      r = sample_vertices(&s);
    }
    if (r == MCO_OK) r = sample_area(&s, area);
  }
  for (uint32_t c = 0; r == MCO_OK && c < C; ++c)
    distance[c] = s.rank[c] == 0 ? INFINITY : sqrt(distance[c]);
  mco_bvh_free(&s.bvh);
  free(near);
  free(near_mesh.indices);
  free(s.rank);
  free(s.face_rank);
  free(s.node_rank);
  free(s.stack);
  return r;
}

/* The clusters component c needs for an error of at most e: its minimum,
   or as many as bring ERROR_PER_DIAMETER D_c down to e (D_c = 2 sqrt(A_c /
   (pi n_c))); n + 1 at most. */
static uint32_t clusters_for(double area, uint8_t closed, double e, uint32_t n) {
  uint32_t minimum = closed ? 4 : 3;
  double need = 4 * ERROR_PER_DIAMETER * ERROR_PER_DIAMETER * area / (MCO_PI * e * e);
  if (!(need < (double)n)) return n + 1 > minimum ? n + 1 : minimum;
  uint32_t k = (uint32_t)ceil(need);
  return k > minimum ? k : minimum;
}

/* The clusters the components need for an error of e: those whose
   distance to the larger ones is more than e (the others are dropped). */
static uint64_t clusters_needed(const double *area, const uint8_t *closed, const double *distance,
                                uint32_t C, uint32_t n, double e) {
  uint64_t sum = 0;
  for (uint32_t c = 0; c < C; ++c)
    if (distance[c] > e) sum += clusters_for(area[c], closed[c], e, n);
  return sum;
}

double mco_budget_error_all_kept(const double *area, const uint8_t *closed, uint32_t C,
                                 uint32_t n) {
  uint64_t minima = 0;
  for (uint32_t c = 0; c < C; ++c) minima += closed[c] ? 4 : 3;
  if (minima > n || C == 0) return INFINITY;
  double largest = area[largest_component(area, C)];
  /* by bisection over the logarithm, from an error each minimum meets */
  double high = 2 * ERROR_PER_DIAMETER * mco_cluster_diameter(largest, 3) + 1e-300;
  double low = high * 1e-12;
  for (int i = 0; i < 80 && high > low * (1 + 1e-9); ++i) {
    double mid = sqrt(low * high);
    uint64_t sum = 0;
    for (uint32_t c = 0; c < C; ++c) sum += clusters_for(area[c], closed[c], mid, n);
    if (sum <= n)
      high = mid;
    else
      low = mid;
  }
  return high;
}

mco_result mco_cluster_budget_shape(const double *area, const uint8_t *closed,
                                    const double *distance, uint32_t C, uint32_t n,
                                    uint32_t *budget) {
  /* the component of largest area (the first of equals, as the range of n
     has it) is kept whatever its distance; a distance not known (beyond a
     cap) counts as farther than every known one */
  const uint32_t largest = largest_component(area, C);
  double far = ERROR_PER_DIAMETER * mco_cluster_diameter(area[largest], 3);
  for (uint32_t c = 0; c < C; ++c)
    if (c != largest && isfinite(distance[c]) && distance[c] > far) far = distance[c];
  far = far > 0 ? 2 * far : 1;
  double *d = (double *)mco_alloc_array((size_t)C + 1, sizeof(double));
  if (!d) return MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t c = 0; c < C; ++c)
    d[c] = c == largest ? INFINITY : isfinite(distance[c]) ? distance[c] : far;
  /* the least error whose needs fit in n, by bisection over its logarithm
     (the needs only fall as the error grows): at `high` only the largest
     component is needed, at its minimum */
  double high = 2 * far;
  if (clusters_needed(area, closed, d, C, n, high) > n) {
    free(d);
    return MCO_ERROR_INVALID_ARGUMENT; /* n below the largest component's minimum */
  }
  double low = high * 1e-9;
  if (clusters_needed(area, closed, d, C, n, low) <= n) high = low;
  for (int i = 0; i < 100 && high > low * (1 + 1e-12); ++i) {
    double mid = sqrt(low * high);
    if (clusters_needed(area, closed, d, C, n, mid) <= n)
      high = mid;
    else
      low = mid;
  }
  /* each kept component what the error needs, then the rest by area
     (whole parts, then by largest remainder, ties by index) */
  uint64_t given = 0;
  double kept_area = 0;
  for (uint32_t c = 0; c < C; ++c) {
    budget[c] = d[c] > high ? clusters_for(area[c], closed[c], high, n) : 0;
    given += budget[c];
    if (budget[c]) kept_area += area[c];
  }
  free(d);
  uint32_t rest = (uint32_t)(n - given), kept = 0;
  keyed_index *by_remainder = (keyed_index *)mco_alloc_array((size_t)C + 1, sizeof(keyed_index));
  if (!by_remainder) return MCO_ERROR_OUT_OF_MEMORY;
  uint32_t spread = 0;
  for (uint32_t c = 0; c < C; ++c) {
    if (!budget[c]) continue;
    double share = kept_area > 0 ? rest * area[c] / kept_area : 0;
    uint32_t whole = (uint32_t)share;
    if (whole > rest - spread) whole = rest - spread;
    budget[c] += whole, spread += whole;
    by_remainder[kept].key = share - whole, by_remainder[kept].index = c, ++kept;
  }
  qsort(by_remainder, kept, sizeof *by_remainder, compare_keyed_descending);
  for (uint32_t i = 0; spread < rest; i = (i + 1) % kept, ++spread) budget[by_remainder[i].index]++;
  free(by_remainder);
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
