/*
 * Exactly n vertices from a manifold, consistently oriented coarse mesh with
 * more (docs/method.md section 6, "Back to exactly n" and "When topology has
 * to change"): the repairs of the dual (repair.c) add clusters where it is not
 * manifold, and this stage removes as many vertices again by edge
 * collapses that pass the link condition (Dey, Edelsbrunner, Guha and
 * Nekhayev, "Topology preserving edge contraction", 1999): with the input
 * boundary closed by a virtual vertex, an edge ab may collapse when the
 * vertices adjacent to both a and b are exactly those opposite ab, which
 * keeps the mesh a manifold of the same topology. The edge whose two
 * vertices stand for the least area goes first (the two smallest clusters
 * merge, so sizes even out; the shortest edge where neither stands for any),
 * at first only when no triangle around it turns over, then without that
 * test. A closed component keeps 4
 * vertices at least and one with boundary 3 (the tetrahedron and the
 * triangle admit no collapse).
 *
 * Where no collapse is legal and the mesh still has too many vertices, the
 * topology gives, one change at a time, each counted: a boundary loop of
 * three edges is closed by a triangle; else the mesh is cut along a cycle
 * of three edges through inner vertices that bounds no triangle (a handle
 * whose shortest loop is three edges long; where only separating cycles
 * are left, a neck), each side closed by a triangle; else the shortest
 * boundary loop is closed by a fan; else the component of fewest vertices
 * is dropped, and the longest edges are split until n is reached again;
 * else the last component, closed, is opened by removing a triangle.
 */
#include "coarsen/coarsen.h"

#include <stdlib.h>
#include <string.h>

/* the coarse mesh being collapsed: triangles, and for each vertex a list
   of its corners (3 t + k), dead triangles skipped and unlinked lazily */
typedef struct coarse {
  uint32_t V, T, vertex_capacity, triangle_capacity;
  uint32_t *tri;
  uint8_t *dead;  /* per triangle */
  uint8_t *alive; /* per vertex */
  uint32_t *head, *next;
  double *pos;
  double *area;        /* per vertex: the area it stands for (0 for the vertices made here) */
  uint32_t *origin;    /* per vertex: the input vertex it stands for, MCO_NONE if made here */
  uint32_t *merged;    /* per vertex: itself while alive, else the vertex it went to
                          (MCO_NONE: dropped) */
  uint32_t *component; /* per vertex */
  uint32_t *comp_vertices, comp_count;
  uint8_t *comp_boundary;
  uint32_t *queue;  /* scratch, per vertex */
  uint8_t *touched; /* per vertex: kept by a collapse, or beside one */
  uint32_t live;    /* vertices alive */
  uint32_t at;      /* the vertex where the last change of topology was made */
  /* scratch: stamps and counts per vertex */
  uint32_t *stamp, *count, clock;
} coarse;

/* The order of the collapses: the pair that stands for the least area
   first (the two smallest clusters merge: sizes even out), then the
   shortest edge. */
static double collapse_key(const coarse *m, uint32_t a, uint32_t b);

static double length2(const coarse *m, uint32_t a, uint32_t b) {
  return mco_distance2(m->pos + 3 * (size_t)a, m->pos + 3 * (size_t)b);
}

static void coarse_free(coarse *m) {
  free(m->tri);
  free(m->dead);
  free(m->alive);
  free(m->head);
  free(m->next);
  free(m->pos);
  free(m->area);
  free(m->origin);
  free(m->merged);
  free(m->queue);
  free(m->touched);
  free(m->component);
  free(m->comp_vertices);
  free(m->comp_boundary);
  free(m->stamp);
  free(m->count);
  memset(m, 0, sizeof *m);
}

/* Room for `vertices` more vertices and `triangles` more triangles. */
static int coarse_reserve(coarse *m, uint32_t vertices, uint32_t triangles) {
  if (m->V + vertices > m->vertex_capacity) {
    size_t cap = 2 * (size_t)(m->V + vertices) + 16;
    if (cap > MCO_MAX_ELEMENTS) cap = MCO_MAX_ELEMENTS;
    if (m->V + vertices > cap) return 0;
    uint32_t *head = (uint32_t *)mco_realloc_array(m->head, cap, sizeof(uint32_t));
    if (head) m->head = head;
    uint8_t *alive = (uint8_t *)mco_realloc_array(m->alive, cap, 1);
    if (alive) m->alive = alive;
    double *pos = (double *)mco_realloc_array(m->pos, 3 * cap, sizeof(double));
    if (pos) m->pos = pos;
    double *area = (double *)mco_realloc_array(m->area, cap, sizeof(double));
    if (area) m->area = area;
    uint32_t *origin = (uint32_t *)mco_realloc_array(m->origin, cap, sizeof(uint32_t));
    if (origin) m->origin = origin;
    uint32_t *component = (uint32_t *)mco_realloc_array(m->component, cap, sizeof(uint32_t));
    if (component) m->component = component;
    uint32_t *merged = (uint32_t *)mco_realloc_array(m->merged, cap, sizeof(uint32_t));
    if (merged) m->merged = merged;
    uint32_t *queue = (uint32_t *)mco_realloc_array(m->queue, cap, sizeof(uint32_t));
    if (queue) m->queue = queue;
    uint8_t *touched = (uint8_t *)mco_realloc_array(m->touched, cap, 1);
    if (touched) m->touched = touched;
    uint32_t *stamp = (uint32_t *)mco_realloc_array(m->stamp, cap, sizeof(uint32_t));
    if (stamp) m->stamp = stamp;
    uint32_t *count = (uint32_t *)mco_realloc_array(m->count, cap, sizeof(uint32_t));
    if (count) m->count = count;
    if (!head || !alive || !pos || !area || !origin || !component || !merged || !queue ||
        !touched || !stamp || !count)
      return 0;
    for (size_t v = m->vertex_capacity; v < cap; ++v) m->stamp[v] = 0, m->count[v] = 0;
    m->vertex_capacity = (uint32_t)cap;
  }
  if (m->T + triangles > m->triangle_capacity) {
    size_t cap = 2 * (size_t)(m->T + triangles) + 16;
    if (cap > MCO_MAX_ELEMENTS) cap = MCO_MAX_ELEMENTS;
    if (m->T + triangles > cap) return 0;
    uint32_t *tri = (uint32_t *)mco_realloc_array(m->tri, 3 * cap, sizeof(uint32_t));
    if (tri) m->tri = tri;
    uint32_t *next = (uint32_t *)mco_realloc_array(m->next, 3 * cap, sizeof(uint32_t));
    if (next) m->next = next;
    uint8_t *dead = (uint8_t *)mco_realloc_array(m->dead, cap, 1);
    if (dead) m->dead = dead;
    if (!tri || !next || !dead) return 0;
    m->triangle_capacity = (uint32_t)cap;
  }
  return 1;
}

static void link_corner(coarse *m, uint32_t corner) {
  uint32_t v = m->tri[corner];
  m->next[corner] = m->head[v];
  m->head[v] = corner;
}

static uint32_t add_triangle(coarse *m, uint32_t a, uint32_t b, uint32_t c) {
  uint32_t t = m->T++;
  m->tri[3 * (size_t)t] = a, m->tri[3 * (size_t)t + 1] = b, m->tri[3 * (size_t)t + 2] = c;
  m->dead[t] = 0;
  for (uint32_t k = 0; k < 3; ++k) link_corner(m, 3 * t + k);
  return t;
}

static uint32_t add_vertex(coarse *m, const double *p, uint32_t origin, uint32_t component) {
  uint32_t v = m->V++;
  memcpy(m->pos + 3 * (size_t)v, p, 3 * sizeof(double));
  m->area[v] = 0;
  m->head[v] = MCO_NONE;
  m->alive[v] = 1;
  m->origin[v] = origin;
  m->merged[v] = v;
  m->touched[v] = 0;
  m->component[v] = component;
  m->live++;
  return v;
}

/* The first live corner of v's list after `corner` (MCO_NONE: the start),
   dead ones unlinked on the way. */
static uint32_t next_corner(coarse *m, uint32_t v, uint32_t corner) {
  uint32_t *link = corner == MCO_NONE ? &m->head[v] : &m->next[corner];
  while (*link != MCO_NONE && m->dead[*link / 3]) *link = m->next[*link];
  return *link;
}

#define FOR_CORNERS(m, v, c) \
  for (uint32_t c = next_corner(m, v, MCO_NONE); c != MCO_NONE; c = next_corner(m, v, c))

static uint32_t corner_next(const coarse *m, uint32_t c) { return m->tri[mco_halfedge_next(c)]; }
static uint32_t corner_prev(const coarse *m, uint32_t c) { return m->tri[mco_halfedge_prev(c)]; }

/* Stamps v's neighbours (stamp == clock) with the triangles of each edge in
   count; returns whether v is on the boundary (an edge of one triangle). */
static int stamp_ring(coarse *m, uint32_t v) {
  ++m->clock;
  if (m->clock == 0) {
    memset(m->stamp, 0, sizeof(uint32_t) * m->vertex_capacity);
    m->clock = 1;
  }
  FOR_CORNERS(m, v, c) {
    uint32_t x = corner_next(m, c), y = corner_prev(m, c);
    if (m->stamp[x] != m->clock) m->stamp[x] = m->clock, m->count[x] = 0;
    if (m->stamp[y] != m->clock) m->stamp[y] = m->clock, m->count[y] = 0;
    m->count[x]++, m->count[y]++;
  }
  int boundary = 0;
  FOR_CORNERS(m, v, c) {
    boundary |= m->count[corner_next(m, c)] == 1 || m->count[corner_prev(m, c)] == 1;
  }
  return boundary;
}

static int is_boundary(coarse *m, uint32_t v) { return stamp_ring(m, v); }

/* No triangle of v other than those on edge v o turns over when v moves to p. */
static int keeps_orientation(coarse *m, uint32_t v, uint32_t o, const double *p) {
  FOR_CORNERS(m, v, c) {
    uint32_t x = corner_next(m, c), y = corner_prev(m, c);
    if (x == o || y == o) continue;
    double before[3], after[3];
    const double *px = m->pos + 3 * (size_t)x, *py = m->pos + 3 * (size_t)y;
    mco_triangle_normal(m->pos + 3 * (size_t)v, px, py, before);
    mco_triangle_normal(p, px, py, after);
    if (!(before[0] * after[0] + before[1] * after[1] + before[2] * after[2] > 0)) return 0;
  }
  return 1;
}

/* Whether edge ab may collapse (link condition, boundary, size), with the
   position the merged vertex takes in p and the vertex kept in *keep. */
static int can_collapse(coarse *m, uint32_t a, uint32_t b, int check_orientation, double *p,
                        uint32_t *keep) {
  if (a == b || !m->alive[a] || !m->alive[b]) return 0;
  uint32_t comp = m->component[a];
  if (m->comp_vertices[comp] <= (m->comp_boundary[comp] ? 3u : 4u)) return 0;
  int boundary_b = stamp_ring(m, b);
  /* the vertices opposite ab, and whether ab is an edge at all */
  uint32_t opposite[2], sides = 0, too_many = 0;
  FOR_CORNERS(m, a, c) {
    uint32_t x = corner_next(m, c), y = corner_prev(m, c);
    if (x == b || y == b) {
      if (sides < 2)
        opposite[sides++] = x == b ? y : x;
      else
        too_many = 1;
    }
  }
  if (!sides || too_many) return 0;
  /* every common neighbour is opposite ab */
  FOR_CORNERS(m, a, c) {
    uint32_t xs[2] = {corner_next(m, c), corner_prev(m, c)};
    for (int i = 0; i < 2; ++i) {
      uint32_t x = xs[i];
      if (x == b || m->stamp[x] != m->clock) continue;
      if (x != opposite[0] && (sides < 2 || x != opposite[1])) return 0;
    }
  }
  int boundary_a = is_boundary(m, a);
  if (boundary_a && boundary_b && sides == 2)
    return 0; /* an inner edge between two boundary points */
  /* the merged vertex: where the boundary one is, else the midpoint */
  const double *pa = m->pos + 3 * (size_t)a, *pb = m->pos + 3 * (size_t)b;
  if (boundary_a != boundary_b)
    memcpy(p, boundary_a ? pa : pb, 3 * sizeof(double));
  else
    for (int k = 0; k < 3; ++k) p[k] = 0.5 * (pa[k] + pb[k]);
  *keep = boundary_b && !boundary_a ? b : a;
  if (check_orientation && (!keeps_orientation(m, a, b, p) || !keeps_orientation(m, b, a, p)))
    return 0;
  return 1;
}

/* Collapses b into a at p: the triangles on ab die, b's become a's. */
static void collapse(coarse *m, uint32_t a, uint32_t b, const double *p) {
  FOR_CORNERS(m, a, c) {
    if (corner_next(m, c) == b || corner_prev(m, c) == b) m->dead[c / 3] = 1;
  }
  uint32_t c = next_corner(m, b, MCO_NONE);
  while (c != MCO_NONE) {
    uint32_t after = next_corner(m, b, c);
    m->tri[c] = a;
    link_corner(m, c);
    c = after;
  }
  m->head[b] = MCO_NONE;
  m->alive[b] = 0;
  m->merged[b] = a;
  m->area[a] += m->area[b];
  memcpy(m->pos + 3 * (size_t)a, p, 3 * sizeof(double));
  m->comp_vertices[m->component[a]]--;
  m->live--;
}

static double collapse_key(const coarse *m, uint32_t a, uint32_t b) {
  double area = m->area[a] + m->area[b];
  return area > 0 ? area : length2(m, a, b);
}

static int push_edges(coarse *m, mco_heap *h, uint32_t v) {
  FOR_CORNERS(m, v, c) {
    uint32_t x = corner_next(m, c);
    mco_heap_item e = {collapse_key(m, v, x), v < x ? v : x, v < x ? x : v};
    if (!mco_heap_push(h, e)) return 0;
  }
  return 1;
}

/* Collapses edges in the order of collapse_key until `target` vertices are left or no
   legal collapse remains. */
static mco_result collapse_shortest(coarse *m, uint32_t target, int check_orientation,
                                    uint32_t *collapses) {
  mco_heap h = {NULL, 0, 0};
  for (uint32_t v = 0; v < m->V; ++v)
    if (m->alive[v] && !push_edges(m, &h, v)) {
      free(h.items);
      return MCO_ERROR_OUT_OF_MEMORY;
    }
  mco_result r = MCO_OK;
  while (m->live > target && h.size) {
    mco_heap_item e = mco_heap_pop(&h);
    if (!m->alive[e.a] || !m->alive[e.b] || collapse_key(m, e.a, e.b) != e.key) continue;
    double p[3];
    uint32_t keep;
    if (!can_collapse(m, e.a, e.b, check_orientation, p, &keep)) continue;
    uint32_t gone = keep == e.a ? e.b : e.a;
    collapse(m, keep, gone, p);
    ++*collapses;
    m->touched[keep] = 1;
    FOR_CORNERS(m, keep, c) { m->touched[corner_next(m, c)] = 1; }
    if (!push_edges(m, &h, keep)) {
      r = MCO_ERROR_OUT_OF_MEMORY;
      break;
    }
  }
  free(h.items);
  return r;
}

/* ---- valence flips around the collapses ---- */

/* Live triangles at v, and whether v is on the boundary. */
static uint32_t valence(coarse *m, uint32_t v, int *boundary) {
  *boundary = stamp_ring(m, v);
  uint32_t count = 0;
  FOR_CORNERS(m, v, c) { ++count; }
  return count + (uint32_t)*boundary; /* edges at v: triangles, one more on the boundary */
}

/* Flips the edges at touched vertices that lower the valence excess
   (sum of (valence - 6)^2, 4 on the boundary), where the flip makes no
   edge twice, turns no triangle over and keeps the smallest angle of the
   two triangles above VALENCE_FLIP_ANGLE of what it was; rounds until none
   flips (VALENCE_FLIP_ROUNDS at most). *flips counts them. */
enum { VALENCE_FLIP_ROUNDS = 8 };
static const double VALENCE_FLIP_ANGLE = 0.6;

/* angles: 0 flips for valence (above), 1 for angles: an edge of a
   triangle with an angle below SMALL_ANGLE flips where the smallest angle
   of its two triangles grows and no vertex falls below valence 4. */
static const double SMALL_ANGLE = MCO_PI / 6; /* 30 degrees */

static mco_result flip_edges(coarse *m, int angles, uint32_t *flips) {
  for (int round = 0; round < VALENCE_FLIP_ROUNDS; ++round) {
    uint32_t flipped = 0;
    for (uint32_t t = 0; t < m->T; ++t) {
      if (angles && !m->dead[t] &&
          !(mco_triangle_smallest_angle(m->pos + 3 * (size_t)m->tri[3 * (size_t)t],
                                        m->pos + 3 * (size_t)m->tri[3 * (size_t)t + 1],
                                        m->pos + 3 * (size_t)m->tri[3 * (size_t)t + 2]) <
            SMALL_ANGLE))
        continue;
      for (uint32_t k = 0; k < 3 && !m->dead[t]; ++k) {
        uint32_t u = m->tri[3 * (size_t)t + k], v = m->tri[3 * (size_t)t + (k + 1) % 3],
                 x = m->tri[3 * (size_t)t + (k + 2) % 3];
        if (!angles && !m->touched[u] && !m->touched[v]) continue;
        /* the other triangle on u v: v -> u in it */
        uint32_t other = MCO_NONE, y = MCO_NONE;
        FOR_CORNERS(m, v, c) {
          if (corner_next(m, c) == u) other = c / 3, y = corner_prev(m, c);
        }
        if (other == MCO_NONE || y == x) continue;
        int bu, bv, bx, by, exists = 0;
        uint32_t du = valence(m, u, &bu), dv = valence(m, v, &bv), dx = valence(m, x, &bx),
                 dy = valence(m, y, &by);
        FOR_CORNERS(m, x, c) { exists |= corner_next(m, c) == y || corner_prev(m, c) == y; }
        if (exists || du <= (angles ? 4u : 3u) || dv <= (angles ? 4u : 3u)) continue;
        int tu = bu ? 4 : 6, tv = bv ? 4 : 6, tx = bx ? 4 : 6, ty = by ? 4 : 6;
#define SQ(a) ((a) * (a))
        int before = SQ((int)du - tu) + SQ((int)dv - tv) + SQ((int)dx - tx) + SQ((int)dy - ty);
        int after = SQ((int)du - 1 - tu) + SQ((int)dv - 1 - tv) + SQ((int)dx + 1 - tx) +
                    SQ((int)dy + 1 - ty);
#undef SQ
        if (!angles && after >= before) continue;
        const double *pu = m->pos + 3 * (size_t)u, *pv = m->pos + 3 * (size_t)v,
                     *px = m->pos + 3 * (size_t)x, *py = m->pos + 3 * (size_t)y;
        double old_angle, new_angle;
        if (!mco_flip_geometry(pu, pv, px, py, &old_angle, &new_angle, NULL)) continue;
        if (angles ? !(new_angle > old_angle) : !(new_angle >= VALENCE_FLIP_ANGLE * old_angle))
          continue;
        /* (u, v, x) and (v, u, y) become (u, y, x) and (y, v, x) */
        if (!coarse_reserve(m, 0, 2)) return MCO_ERROR_OUT_OF_MEMORY;
        m->dead[t] = m->dead[other] = 1;
        add_triangle(m, u, y, x);
        add_triangle(m, y, v, x);
        m->touched[x] = m->touched[y] = 1;
        ++flipped;
      }
    }
    *flips += flipped;
    if (!flipped) break;
  }
  return MCO_OK;
}

/* ---- changes of topology, where no collapse is legal ---- */

/* The vertex after v along its boundary loop (the edge v -> x of one
   triangle whose edge x -> v is in none), MCO_NONE inside. */
static uint32_t boundary_after(coarse *m, uint32_t v) {
  if (!stamp_ring(m, v)) return MCO_NONE;
  FOR_CORNERS(m, v, c) {
    uint32_t x = corner_next(m, c);
    if (m->count[x] == 1) return x;
  }
  return MCO_NONE;
}

/* Closes a boundary loop of three edges by a triangle: 1 if one was, -1
   out of memory. */
static int close_triangle_hole(coarse *m) {
  for (uint32_t a = 0; a < m->V; ++a) {
    if (!m->alive[a] || m->comp_vertices[m->component[a]] <= 3) continue; /* a lone triangle */
    uint32_t b = boundary_after(m, a);
    if (b == MCO_NONE) continue;
    uint32_t x = boundary_after(m, b);
    if (x == MCO_NONE || x == a || boundary_after(m, x) != a) continue;
    /* the loop a -> b -> x -> a has the triangles on its left: against it */
    if (!coarse_reserve(m, 0, 1)) return -1;
    add_triangle(m, a, x, b);
    m->at = a;
    return 1;
  }
  return 0;
}

static mco_result recount_components(coarse *m);

/* Closes the shortest boundary loop by a fan around a new vertex at the
   mean of its vertices (a hole whose edges all refuse to collapse: the
   vertices around it become inner ones, which the cuts can then reach).
   1 if one was closed, -1 out of memory. */
static int close_shortest_loop(coarse *m) {
  uint32_t best = MCO_NONE, best_length = 0;
  for (uint32_t a = 0; a < m->V; ++a) {
    if (!m->alive[a] || m->comp_vertices[m->component[a]] <= 3) continue;
    uint32_t length = 0, v = a, lowest = a;
    do {
      v = boundary_after(m, v);
      ++length;
      if (v != MCO_NONE && v < lowest) lowest = v;
    } while (v != MCO_NONE && v != a && length <= m->V);
    if (v != a || lowest != a) continue; /* inside, or met from its lowest vertex */
    if (best == MCO_NONE || length < best_length) best = a, best_length = length;
  }
  if (best == MCO_NONE) return 0;
  if (!coarse_reserve(m, 1, best_length)) return -1;
  m->at = best;
  double centre[3] = {0, 0, 0};
  uint32_t v = best;
  do {
    for (int k = 0; k < 3; ++k) centre[k] += m->pos[3 * (size_t)v + k] / best_length;
    v = boundary_after(m, v);
  } while (v != best);
  uint32_t c = add_vertex(m, centre, MCO_NONE, m->component[best]);
  /* each boundary edge a -> b lies in a triangle: the fan takes b -> a */
  uint32_t a = best;
  do {
    uint32_t b = boundary_after(m, a);
    add_triangle(m, b, a, c);
    a = b;
  } while (a != best);
  return recount_components(m) == MCO_OK ? 1 : -1;
}

/* Components (by vertices joined through triangles) and whether each has a
   boundary, from scratch. */
static mco_result recount_components(coarse *m) {
  uint32_t count = 0;
  for (uint32_t v = 0; v < m->V; ++v) m->component[v] = MCO_NONE;
  for (uint32_t s = 0; s < m->V; ++s) {
    if (!m->alive[s] || m->component[s] != MCO_NONE) continue;
    size_t head = 0, tail = 0;
    m->queue[tail++] = s;
    m->component[s] = count;
    while (head < tail) {
      uint32_t v = m->queue[head++];
      FOR_CORNERS(m, v, c) {
        uint32_t xs[2] = {corner_next(m, c), corner_prev(m, c)};
        for (int i = 0; i < 2; ++i)
          if (m->component[xs[i]] == MCO_NONE)
            m->component[xs[i]] = count, m->queue[tail++] = xs[i];
      }
    }
    ++count;
  }
  free(m->comp_vertices);
  free(m->comp_boundary);
  m->comp_count = count;
  m->comp_vertices = (uint32_t *)mco_calloc_array((size_t)count + 1, sizeof(uint32_t));
  m->comp_boundary = (uint8_t *)mco_calloc_array((size_t)count + 1, 1);
  if (!m->comp_vertices || !m->comp_boundary) return MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t v = 0; v < m->V; ++v) {
    if (!m->alive[v]) continue;
    m->comp_vertices[m->component[v]]++;
    if (is_boundary(m, v)) m->comp_boundary[m->component[v]] = 1;
  }
  return MCO_OK;
}

/* The triangles around interior vertex v from its corner's edge v -> from,
   turning until the edge v -> to: marks them in `side`. */
static int mark_sector(coarse *m, uint32_t v, uint32_t from, uint32_t to, uint8_t *side) {
  uint32_t x = from;
  for (uint32_t steps = 0; x != to; ++steps) {
    uint32_t found = MCO_NONE;
    FOR_CORNERS(m, v, c) {
      if (corner_next(m, c) == x) {
        found = c;
        break;
      }
    }
    if (found == MCO_NONE || steps > m->T) return 0;
    side[found / 3] = 1;
    x = corner_prev(m, found);
  }
  return 1;
}

/* Whether the triangles of a's component stay connected across edges
   other than those of the cycle a b c. */
static int cycle_separates(coarse *m, uint32_t a, uint32_t b, uint32_t c, uint32_t *queue,
                           uint8_t *seen) {
  uint32_t start = MCO_NONE;
  FOR_CORNERS(m, a, k) {
    start = k / 3;
    break;
  }
  memset(seen, 0, m->T);
  size_t head = 0, tail = 0, reached = 0, total = 0;
  for (uint32_t t = 0; t < m->T; ++t)
    total += !m->dead[t] && m->component[m->tri[3 * (size_t)t]] == m->component[a];
  queue[tail++] = start;
  seen[start] = 1;
  while (head < tail) {
    uint32_t t = queue[head++];
    ++reached;
    for (uint32_t k = 0; k < 3; ++k) {
      uint32_t u = m->tri[3 * (size_t)t + k], v = m->tri[3 * (size_t)t + (k + 1) % 3];
      int on_cycle = (u == a || u == b || u == c) && (v == a || v == b || v == c);
      if (on_cycle) continue;
      FOR_CORNERS(m, u, e) {
        uint32_t s = e / 3;
        if (!seen[s] && corner_prev(m, e) == v) seen[s] = 1, queue[tail++] = s;
      }
    }
  }
  return reached < total;
}

/* Cuts the mesh along a cycle a b c of edges that bounds no triangle, all
   three vertices inside: the triangles left of the directed cycle take
   copies of its vertices, and both sides are closed by a triangle.
   separating: 0 only cycles that leave the component connected (a
   handle), 1 any. Returns 1 when cut (*was_handle says which), 0 when no
   cycle, -1 out of memory. */
static int cut_three_cycle(coarse *m, int separating, int *was_handle) {
  uint32_t *queue = (uint32_t *)mco_alloc_array((size_t)m->T + 1, sizeof(uint32_t));
  uint8_t *seen = (uint8_t *)mco_alloc_array((size_t)m->T + 1, 1);
  uint8_t *side = (uint8_t *)mco_calloc_array((size_t)m->T + 1, 1);
  uint8_t *inside = (uint8_t *)mco_alloc_array((size_t)m->V + 1, 1);
  mco_vec_u32 ring_a, ring_b;
  memset(&ring_a, 0, sizeof ring_a);
  memset(&ring_b, 0, sizeof ring_b);
  int result = queue && seen && side && inside ? 0 : -1;
  for (uint32_t v = 0; result == 0 && v < m->V; ++v) inside[v] = m->alive[v] && !is_boundary(m, v);
  uint32_t cyc[3] = {MCO_NONE, MCO_NONE, MCO_NONE};
  for (uint32_t a = 0; result == 0 && cyc[0] == MCO_NONE && a < m->V; ++a) {
    if (!inside[a]) continue;
    ring_a.size = 0;
    FOR_CORNERS(m, a, k) {
      if (!mco_vec_u32_grow(&ring_a, 1))
        result = -1;
      else
        ring_a.data[ring_a.size++] = corner_next(m, k);
    }
    for (size_t i = 0; result == 0 && cyc[0] == MCO_NONE && i < ring_a.size; ++i) {
      uint32_t b = ring_a.data[i];
      if (b < a || !inside[b]) continue;
      ring_b.size = 0;
      FOR_CORNERS(m, b, k) {
        if (!mco_vec_u32_grow(&ring_b, 1))
          result = -1;
        else
          ring_b.data[ring_b.size++] = corner_next(m, k);
      }
      for (size_t j = 0; result == 0 && j < ring_b.size; ++j) {
        uint32_t c = ring_b.data[j];
        if (c < b || !inside[c]) continue;
        int adjacent = 0, triangle = 0;
        for (size_t l = 0; l < ring_a.size; ++l) adjacent |= ring_a.data[l] == c;
        if (!adjacent) continue;
        FOR_CORNERS(m, a, g) {
          uint32_t x = corner_next(m, g), y = corner_prev(m, g);
          triangle |= (x == b && y == c) || (x == c && y == b);
        }
        if (triangle) continue;
        int sep = cycle_separates(m, a, b, c, queue, seen);
        if (sep && !separating) continue;
        *was_handle = !sep;
        cyc[0] = a, cyc[1] = b, cyc[2] = c;
        break;
      }
    }
  }
  if (result == 0 && cyc[0] != MCO_NONE) {
    /* the triangles left of the directed cycle, around each of its vertices
       from its edge to the next one until its edge to the one before */
    for (int i = 0; i < 3 && result == 0; ++i)
      if (!mark_sector(m, cyc[i], cyc[(i + 1) % 3], cyc[(i + 2) % 3], side)) result = -2;
    if (result == 0 && !coarse_reserve(m, 3, 2)) result = -1;
  }
  if (result == 0 && cyc[0] != MCO_NONE) {
    uint32_t copy[3];
    for (int i = 0; i < 3; ++i)
      copy[i] = add_vertex(m, m->pos + 3 * (size_t)cyc[i], m->origin[cyc[i]], m->component[cyc[i]]);
    /* the left triangles' corners at the cycle's vertices move to the copies */
    for (int i = 0; i < 3; ++i) {
      uint32_t v = cyc[i], corner = next_corner(m, v, MCO_NONE), kept = MCO_NONE;
      while (corner != MCO_NONE) {
        uint32_t after = m->next[corner];
        if (!m->dead[corner / 3]) {
          if (side[corner / 3]) {
            m->tri[corner] = copy[i];
            link_corner(m, corner);
          } else {
            m->next[corner] = kept;
            kept = corner;
          }
        }
        corner = after;
      }
      m->head[v] = kept;
    }
    /* the left side has edges a' -> b' in its triangles: closed by
       a' c' b'; the right one b -> a: closed by a b c */
    add_triangle(m, copy[0], copy[2], copy[1]);
    add_triangle(m, cyc[0], cyc[1], cyc[2]);
    m->at = cyc[0];
    result = recount_components(m) == MCO_OK ? 1 : -1;
  }
  free(queue);
  free(seen);
  free(side);
  free(inside);
  free(ring_a.data);
  free(ring_b.data);
  return result == -2 ? 0 : result;
}

/* Drops the component of fewest vertices (of more than one). */
static int drop_smallest_component(coarse *m) {
  uint32_t alive_components = 0, smallest = MCO_NONE;
  for (uint32_t k = 0; k < m->comp_count; ++k) {
    if (!m->comp_vertices[k]) continue;
    ++alive_components;
    if (smallest == MCO_NONE || m->comp_vertices[k] < m->comp_vertices[smallest]) smallest = k;
  }
  if (alive_components < 2) return 0;
  for (uint32_t t = 0; t < m->T; ++t)
    if (m->component[m->tri[3 * (size_t)t]] == smallest) m->dead[t] = 1;
  m->at = MCO_NONE;
  for (uint32_t v = 0; v < m->V; ++v)
    if (m->alive[v] && m->component[v] == smallest) {
      if (m->at == MCO_NONE || (m->origin[m->at] == MCO_NONE && m->origin[v] != MCO_NONE))
        m->at = v;
      m->alive[v] = 0, m->head[v] = MCO_NONE, m->merged[v] = MCO_NONE, m->live--;
    }
  m->comp_vertices[smallest] = 0;
  return 1;
}

/* Opens the closed component of the fewest vertices, when it is the last
   one, by removing one triangle (the tetrahedron admits no collapse; a
   triangle is the smallest mesh). */
static int open_closed_component(coarse *m) {
  uint32_t alive_components = 0, closed = MCO_NONE;
  for (uint32_t k = 0; k < m->comp_count; ++k) {
    if (!m->comp_vertices[k]) continue;
    ++alive_components;
    if (!m->comp_boundary[k]) closed = k;
  }
  if (alive_components != 1 || closed == MCO_NONE) return 0;
  for (uint32_t t = 0; t < m->T; ++t)
    if (!m->dead[t] && m->component[m->tri[3 * (size_t)t]] == closed) {
      m->dead[t] = 1;
      m->comp_boundary[closed] = 1;
      m->at = m->tri[3 * (size_t)t];
      return 1;
    }
  return 0;
}

/* Splits the longest edge at its midpoint (a manifold stays one). */
static int split_longest(coarse *m) {
  uint32_t best_a = MCO_NONE, best_b = MCO_NONE;
  double best = -1;
  for (uint32_t t = 0; t < m->T; ++t) {
    if (m->dead[t]) continue;
    for (uint32_t k = 0; k < 3; ++k) {
      uint32_t a = m->tri[3 * (size_t)t + k], b = m->tri[3 * (size_t)t + (k + 1) % 3];
      double d = length2(m, a, b);
      if (d > best) best = d, best_a = a, best_b = b;
    }
  }
  if (best_a == MCO_NONE) return 0;
  if (!coarse_reserve(m, 1, 4)) return -1; /* two triangles for each of the two on the edge */
  double mid[3];
  for (int k = 0; k < 3; ++k)
    mid[k] = 0.5 * (m->pos[3 * (size_t)best_a + k] + m->pos[3 * (size_t)best_b + k]);
  uint32_t v = add_vertex(m, mid, MCO_NONE, m->component[best_a]);
  m->comp_vertices[m->component[v]]++;
  /* each triangle on the edge: (a, b, x) -> (a, v, x) and (v, b, x) */
  uint32_t on_edge[2], count = 0;
  FOR_CORNERS(m, best_a, c) {
    if ((corner_next(m, c) == best_b || corner_prev(m, c) == best_b) && count < 2)
      on_edge[count++] = c / 3;
  }
  for (uint32_t i = 0; i < count; ++i) {
    uint32_t t = on_edge[i], tri[3];
    memcpy(tri, m->tri + 3 * (size_t)t, sizeof tri);
    m->dead[t] = 1;
    uint32_t k = 0;
    while (!((tri[k] == best_a && tri[(k + 1) % 3] == best_b) ||
             (tri[k] == best_b && tri[(k + 1) % 3] == best_a)))
      ++k;
    uint32_t p = tri[k], q = tri[(k + 1) % 3], x = tri[(k + 2) % 3];
    add_triangle(m, p, v, x);
    add_triangle(m, v, q, x);
  }
  return 1;
}

/* The coarse structure of a mesh (each vertex its own origin; area per
   vertex optional); m is freed by coarse_free, also on failure. */
static mco_result coarse_from_mesh(coarse *m, const mco_mesh *mesh, const double *area) {
  memset(m, 0, sizeof *m);
  if (!coarse_reserve(m, mesh->vertex_count, mesh->face_count)) return MCO_ERROR_OUT_OF_MEMORY;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
    add_vertex(m, mesh->positions + 3 * (size_t)v, v, 0);
    m->area[v] = area ? area[v] : 0;
  }
  for (uint32_t t = 0; t < mesh->face_count; ++t)
    add_triangle(m, mesh->indices[3 * (size_t)t], mesh->indices[3 * (size_t)t + 1],
                 mesh->indices[3 * (size_t)t + 2]);
  return MCO_OK;
}

/* The last change of topology, at m->at: its position, and the given
   vertex it stands for in place of a component (mapped by the caller). */
static mco_result record(const coarse *m, mco_topology_change_kind kind, mco_change_list *list) {
  uint32_t v = m->at;
  return mco_change_add(list, kind, m->pos + 3 * (size_t)v, m->origin[v]) ? MCO_OK
                                                                          : MCO_ERROR_OUT_OF_MEMORY;
}

/* Where no collapse is legal and there are still too many vertices: the
   first change of topology that applies (docs/method.md section 6, "When
   topology has to change"), counted and recorded. */
static mco_result change_topology(coarse *m, mco_collapse_report *report) {
  int done = close_triangle_hole(m), handle = 0;
  if (done > 0) {
    report->holes_closed++;
    mco_result r = recount_components(m);
    return r == MCO_OK ? record(m, MCO_CHANGE_HOLE_CLOSED_COARSE, &report->changes) : r;
  }
  if (done == 0) done = cut_three_cycle(m, 0, &handle);
  if (done == 0) done = cut_three_cycle(m, 1, &handle);
  if (done > 0) {
    if (handle)
      report->handles_cut++;
    else
      report->necks_cut++;
    return record(m, handle ? MCO_CHANGE_HANDLE_CUT_COARSE : MCO_CHANGE_NECK_CUT_COARSE,
                  &report->changes);
  }
  if (done == 0) done = close_shortest_loop(m);
  if (done > 0) {
    report->holes_closed++;
    return record(m, MCO_CHANGE_HOLE_CLOSED_COARSE, &report->changes);
  }
  if (done < 0) return MCO_ERROR_OUT_OF_MEMORY;
  if (drop_smallest_component(m)) {
    report->components_dropped++;
    return record(m, MCO_CHANGE_COMPONENT_DROPPED, &report->changes);
  }
  if (open_closed_component(m)) {
    report->holes_opened++;
    return record(m, MCO_CHANGE_HOLE_OPENED_COARSE, &report->changes);
  }
  return MCO_ERROR_INTERNAL; /* a manifold with no legal collapse and no such cycle: a bug */
}

/* The n live vertices of m (in index order) and its live triangles into
   *mesh (replaced); vertex_map[v] for the V0 vertices given, *origin the
   given vertex each stands for. */
static mco_result compact(coarse *m, uint32_t n, uint32_t V0, mco_mesh *mesh, uint32_t *vertex_map,
                          uint32_t **origin) {
  uint32_t live_triangles = 0;
  for (uint32_t t = 0; t < m->T; ++t) live_triangles += !m->dead[t];
  uint32_t *new_id = (uint32_t *)mco_alloc_array((size_t)m->V + 1, sizeof(uint32_t));
  double *positions = (double *)mco_alloc_array(3 * (size_t)n + 1, sizeof(double));
  uint32_t *indices = (uint32_t *)mco_alloc_array(3 * (size_t)live_triangles + 1, sizeof(uint32_t));
  uint32_t *from = (uint32_t *)mco_alloc_array((size_t)n + 1, sizeof(uint32_t));
  mco_result r = new_id && positions && indices && from ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    uint32_t count = 0, out = 0;
    for (uint32_t v = 0; v < m->V; ++v) {
      new_id[v] = MCO_NONE;
      if (!m->alive[v]) continue;
      memcpy(positions + 3 * (size_t)count, m->pos + 3 * (size_t)v, 3 * sizeof(double));
      from[count] = m->origin[v];
      new_id[v] = count++;
    }
    for (uint32_t t = 0; t < m->T; ++t) {
      if (m->dead[t]) continue;
      for (uint32_t k = 0; k < 3; ++k)
        indices[3 * (size_t)out + k] = new_id[m->tri[3 * (size_t)t + k]];
      ++out;
    }
    /* each given vertex goes where its chain of collapses ends (halved
       on the way) */
    for (uint32_t v = 0; v < V0; ++v) {
      uint32_t x = v;
      while (x != MCO_NONE && m->merged[x] != x) {
        uint32_t up = m->merged[x];
        if (up != MCO_NONE && m->merged[up] != up) m->merged[x] = m->merged[up];
        x = up;
      }
      vertex_map[v] = x == MCO_NONE ? MCO_NONE : new_id[x];
    }
    mco_mesh_free(mesh);
    mesh->positions = positions;
    mesh->vertex_count = count;
    mesh->indices = indices;
    mesh->face_count = out;
    *origin = from;
    positions = NULL, indices = NULL, from = NULL;
  }
  free(new_id);
  free(positions);
  free(indices);
  free(from);
  return r;
}

mco_result mco_collapse_to(mco_mesh *mesh, const double *area, uint32_t n, uint32_t *vertex_map,
                           uint32_t **origin, mco_collapse_report *report) {
  memset(report, 0, sizeof *report); /* report->changes: the caller frees it, also on failure */
  *origin = NULL;
  coarse m;
  const uint32_t V0 = mesh->vertex_count;
  mco_result r = coarse_from_mesh(&m, mesh, area);
  if (r == MCO_OK) r = recount_components(&m);
  /* collapses; where none is legal, one change of topology, then again */
  while (r == MCO_OK && m.live != n) {
    if (m.live < n) {
      int s = split_longest(&m);
      if (s < 0) r = MCO_ERROR_OUT_OF_MEMORY;
      if (s == 0) r = MCO_ERROR_INTERNAL;
      report->edge_splits += s > 0;
      continue;
    }
    r = collapse_shortest(&m, n, 1, &report->collapses);
    if (r == MCO_OK && m.live > n) r = collapse_shortest(&m, n, 0, &report->collapses_folding);
    if (r == MCO_OK && m.live > n) r = change_topology(&m, report);
  }
  /* the collapses' neighbourhoods: valences evened by flips */
  if (r == MCO_OK && report->collapses + report->collapses_folding > 0)
    r = flip_edges(&m, 0, &report->flips);
  if (r == MCO_OK) r = compact(&m, n, V0, mesh, vertex_map, origin);
  coarse_free(&m);
  return r;
}

mco_result mco_flip_small_angles(mco_mesh *mesh, uint32_t *flips) {
  coarse m;
  *flips = 0;
  const uint32_t T = mesh->face_count;
  mco_result r = coarse_from_mesh(&m, mesh, NULL);
  if (r == MCO_OK) r = flip_edges(&m, 1, flips);
  if (r == MCO_OK && *flips) {
    /* the live triangles back, in order (as many as before) */
    uint32_t out = 0;
    for (uint32_t t = 0; t < m.T; ++t)
      if (!m.dead[t]) memcpy(mesh->indices + 3 * (size_t)out++, m.tri + 3 * (size_t)t, 12);
    if (out != T) r = MCO_ERROR_INTERNAL; /* a flip keeps the count */
  }
  coarse_free(&m);
  return r;
}
