/*
 * Collapses paired with splits, at fixed n (docs/method.md section 7): where
 * the input is crumpled, folded or needled, the dual's vertices crowd
 * (triangles of no area, needles of one short side); an edge there is
 * collapsed and, to keep n, the longest edge elsewhere split at its middle
 * on the surface, as isotropic remeshing does (Botsch and Kobbelt, "A
 * remeshing approach to multiresolution modeling", 2004), one for one. A
 * collapse keeps the mesh a manifold of the same topology (the link
 * condition), turns nothing over, makes no triangle bad and leaves both
 * ends near the triangles left; a split makes no bad triangle either.
 */
#include "coarsen/optimize.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The edge length each vertex asks for: that of the two equilateral
   triangles (a vertex stands for about two) of the area its part's
   clusters would have here, its part's weight over its vertices at the
   density of the vertex's clusters (weight over area: 1 unless the sizes
   adapt); a vertex without clusters takes its neighbours' mean. 0 out of
   memory. */
int mco_opt_set_sizes(mco_opt *o, const double *weight) {
  const mco_mesh *s = o->surface;
  const uint32_t V = o->V;
  uint32_t *part = (uint32_t *)mco_alloc_array((size_t)V + 1, sizeof(uint32_t));
  double *part_weight = (double *)mco_calloc_array((size_t)V + 1, sizeof(double));
  double *density = (double *)mco_calloc_array((size_t)V + 1, sizeof(double));
  uint32_t *part_vertices = (uint32_t *)mco_calloc_array((size_t)V + 1, sizeof(uint32_t));
  if (!part || !part_weight || !density || !part_vertices) {
    free(part), free(part_weight), free(density), free(part_vertices);
    return 0;
  }
  for (uint32_t v = 0; v < V; ++v) part[v] = v;
  for (size_t t = 0; t < o->T; ++t)
    for (int k = 1; k < 3; ++k) mco_uf_union(part, o->tri[3 * t], o->tri[3 * t + (size_t)k]);
  for (uint32_t c = 0; c < V; ++c) {
    double area = 0, sum = 0;
    for (uint32_t j = o->cluster_start[c]; j < o->cluster_start[c + 1]; ++j) {
      uint32_t f = o->cluster_faces[j];
      const uint32_t *corner = s->indices + 3 * (size_t)f;
      double a = mco_triangle_area(s->positions + 3 * (size_t)corner[0],
                                   s->positions + 3 * (size_t)corner[1],
                                   s->positions + 3 * (size_t)corner[2]);
      area += a, sum += weight ? weight[f] : a;
    }
    uint32_t root = mco_uf_find(part, c);
    part_weight[root] += sum;
    ++part_vertices[root];
    density[c] = area > 0 ? sum / area : 0;
  }
  for (uint32_t v = 0; v < V; ++v) {
    if (o->out[v] == MCO_NONE) continue;
    if (!(density[v] > 0)) {
      uint32_t count = mco_opt_ring(o, v), with = 0;
      double sum = 0;
      for (uint32_t i = 0; i < count; ++i)
        if (density[o->ring[i]] > 0) sum += density[o->ring[i]], ++with;
      density[v] = with ? sum / with : 1;
    }
    uint32_t root = mco_uf_find(part, v);
    double area = part_weight[root] / part_vertices[root] / density[v];
    o->size[v] = sqrt(2 * area / sqrt(3.0));
  }
  free(part), free(part_weight), free(density), free(part_vertices);
  return 1;
}

/* An edge shorter than COLLAPSE_RATIO of the length its ends' clusters ask
   for is collapsed, and to keep n the longest edge elsewhere, longer than
   SPLIT_RATIO of its length, split at its middle: where the input is
   crumpled (a scan's noise, a fold) its clusters' vertices crowd into a
   small patch of the output, of triangles of no area. The halves of a split
   edge are longer than an edge collapsed, so that no pair undoes another. */
static const double COLLAPSE_RATIO = 0.5;
static const double SPLIT_RATIO = 1.0;
static const double COLLAPSE_OFF = 0.2;

static double edge_ratio(const mco_opt *o, uint32_t h) {
  uint32_t a = o->tri[h], b = o->tri[mco_halfedge_next(h)];
  double size = 0.5 * (o->size[a] + o->size[b]);
  double length = sqrt(mco_distance2(mco_opt_position(o, a), mco_opt_position(o, b)));
  return size > 0 ? length / size : INFINITY;
}

/* The middle of the edge four[0] four[1] on the surface: of the clusters
   of its ends and apexes four[2], four[3] (MCO_NONE: none), or, on the
   boundary, of its ends' input boundary edges; into at. 0 where they
   stand for no face. */
static int middle_on_surface(const mco_opt *o, const uint32_t four[4], int boundary, double at[3]) {
  const double *a = mco_opt_position(o, four[0]), *b = mco_opt_position(o, four[1]);
  double mid[3], best = INFINITY;
  for (int k = 0; k < 3; ++k) mid[k] = 0.5 * (a[k] + b[k]);
  for (int i = 0; i < (boundary ? 2 : 4); ++i)
    mco_opt_closest_of_vertex(o, four[i], boundary, mid, &best, at);
  return best < INFINITY;
}

/* Whether the boundary turns at boundary vertex v by more than 60 degrees
   (a corner of a plate, which a collapse must not move; a small hole's
   loop of six vertices or more turns less at each). */
static int boundary_turns(mco_opt *o, uint32_t v) {
  uint32_t count = mco_opt_ring(o, v);
  const double *p = mco_opt_position(o, v), *next = mco_opt_position(o, o->ring[0]),
               *previous = mco_opt_position(o, o->ring[count - 1]);
  double in[3], out[3];
  for (int k = 0; k < 3; ++k) in[k] = p[k] - previous[k], out[k] = next[k] - p[k];
  return !(mco_dot3(in, out) > 0.5 * sqrt(mco_dot3(in, in) * mco_dot3(out, out)));
}

/* The vertices of the boundary loop through boundary half-edge h, up to
   `most`. */
static uint32_t loop_length(const mco_opt *o, uint32_t h, uint32_t most) {
  uint32_t start = o->tri[h], count = 0, v = start;
  do {
    ++count;
    v = o->tri[mco_halfedge_next(o->out[v])];
  } while (v != start && count < most);
  return count;
}

/* Whether the collapse of half-edge h (u -> v in u v x; inside, v -> u in
   v u y as well) keeps the mesh a manifold of the same topology and turns
   nothing over, nor makes a triangle bad (or a bad one worse): into *kept
   the vertex that stays (the one on sharp edges or inside the boundary,
   if one is; never both), into p where it goes (its own place, or the
   middle of the edge on the surface, on the input's boundary for a
   boundary edge). A boundary edge collapses only where its loop keeps 3
   vertices, and no corner or sharp vertex moves. */
static int collapse_allowed(mco_opt *o, uint32_t h, uint32_t *kept, double p[3]) {
  uint32_t g = o->opp[h], four[4];
  mco_opt_quad(o, h, four);
  uint32_t u = four[0], v = four[1], x = four[2], y = four[3];
  if (x == y || o->degree[x] <= 3 || (y != MCO_NONE && o->degree[y] <= 3)) return 0;
  const uint8_t fixed = OPT_BOUNDARY | OPT_SHARP | OPT_CORNER;
  const uint8_t feature = OPT_SHARP | OPT_CORNER;
  uint32_t gone, stay;
  if (g == MCO_NONE) { /* both on the boundary: a corner of it stays */
    if (o->degree[u] < 3 || o->degree[v] < 3 || loop_length(o, h, 4) < 4) return 0;
    int stays_u = (o->flags[u] & feature) || boundary_turns(o, u),
        stays_v = (o->flags[v] & feature) || boundary_turns(o, v);
    if (stays_u && stays_v) return 0;
    gone = stays_v ? u : v;
  } else {
    if (o->degree[u] + o->degree[v] < 7) return 0; /* the kept one keeps 3 edges */
    if ((o->flags[u] & fixed) && (o->flags[v] & fixed)) return 0;
    gone = (o->flags[v] & fixed) ? u : v;
  }
  stay = gone == u ? v : u;
  if (g == MCO_NONE ? (o->flags[stay] & feature) || boundary_turns(o, stay)
                    : (o->flags[stay] & fixed) != 0) {
    memcpy(p, mco_opt_position(o, stay), 3 * sizeof(double));
  } else if (!middle_on_surface(o, four, g == MCO_NONE, p)) {
    return 0;
  }
  /* the link: u and v share no neighbour but x (and y) */
  uint32_t count = mco_opt_ring(o, u);
  for (uint32_t i = 0; i < count; ++i) o->touched[o->ring[i]] |= 2;
  uint32_t shared = 0, count_v = mco_opt_ring(o, v);
  for (uint32_t i = 0; i < count_v; ++i) shared += (o->touched[o->ring[i]] & 2) != 0;
  count = mco_opt_ring(o, u);
  for (uint32_t i = 0; i < count; ++i) o->touched[o->ring[i]] &= (uint8_t)~2;
  if (shared != (g == MCO_NONE ? 1u : 2u)) return 0;
  /* the triangles left at u and v, with both at p */
  double worst_before = 1, worst_after = 1, off[2] = {INFINITY, INFINITY}, q[3];
  const double *pu = mco_opt_position(o, u), *pv = mco_opt_position(o, v);
  for (int end = 0; end < 2; ++end) {
    uint32_t w = end ? v : u, e = o->out[w], first = e;
    do {
      const double *a = mco_opt_position(o, o->tri[mco_halfedge_next(e)]),
                   *b = mco_opt_position(o, o->tri[mco_halfedge_prev(e)]);
      double q_before = mco_opt_triangle_q(mco_opt_position(o, w), a, b);
      worst_before = fmin(worst_before, q_before);
      if (e / 3 != h / 3 && (g == MCO_NONE || e / 3 != g / 3)) {
        double before[3], after[3];
        mco_triangle_normal(mco_opt_position(o, w), a, b, before);
        mco_triangle_normal(p, a, b, after);
        if (!(mco_dot3(before, after) > 0.1 * mco_dot3(before, before))) return 0;
        worst_after = fmin(worst_after, mco_opt_triangle_q(p, a, b));
        off[0] = fmin(off[0], mco_triangle_closest(pu, p, a, b, q));
        off[1] = fmin(off[1], mco_triangle_closest(pv, p, a, b, q));
      }
      uint32_t back = o->opp[mco_halfedge_prev(e)];
      if (back == MCO_NONE) break;
      e = back;
    } while (e != first);
  }
  if (!(worst_after >= fmin(worst_before, MCO_OPT_Q_FLOOR))) return 0;
  /* the surface stays: both ends lie near the triangles left (a tip or a
     crest of short edges is not cut off) */
  double size = 0.5 * (o->size[u] + o->size[v]), near = COLLAPSE_OFF * size;
  if (!(off[0] <= near * near) || !(off[1] <= near * near)) return 0;
  *kept = stay;
  return 1;
}

/* Room for a pair's changes: two slots to free and two to take, beyond
   those free now (tri and opp grown where needed). 0 out of memory. */
static int reserve_slots(mco_opt *o) {
  if (!mco_vec_u32_reserve(&o->free_slots, o->free_slots.size + 2)) return 0;
  if (o->free_slots.size + (o->capacity - o->T) >= 2) return 1;
  size_t capacity = (size_t)o->capacity + o->capacity / 2 + 8;
  if (capacity > UINT32_MAX / 3) return 0;
  uint32_t *tri = (uint32_t *)mco_realloc_array(o->tri, 3 * capacity, sizeof(uint32_t));
  if (!tri) return 0;
  o->tri = o->coarse->indices = tri;
  uint32_t *opp = (uint32_t *)mco_realloc_array(o->opp, 3 * capacity, sizeof(uint32_t));
  if (!opp) return 0;
  o->opp = opp;
  o->capacity = (uint32_t)capacity;
  return 1;
}

/* A triangle slot to fill: one a collapse emptied, or the next one. */
static uint32_t take_slot(mco_opt *o) {
  if (o->free_slots.size) return o->free_slots.data[--o->free_slots.size];
  return o->T++;
}

/* Sets the half-edges a and b (either MCO_NONE) opposite each other. */
static void pair_opposites(mco_opt *o, uint32_t a, uint32_t b) {
  if (a != MCO_NONE) o->opp[a] = b;
  if (b != MCO_NONE) o->opp[b] = a;
}

/* The collapse of half-edge h into vertex `kept` at p (allowed by
   collapse_allowed); the other vertex, now unused, into *gone; the slots
   of the triangles removed (one on the boundary, two inside) onto
   free_slots (room for them made by reserve_slots). */
static void apply_collapse(mco_opt *o, uint32_t h, uint32_t kept, const double *p, uint32_t *gone) {
  uint32_t g = o->opp[h], four[4];
  mco_opt_quad(o, h, four);
  uint32_t u = four[0], v = four[1], x = four[2], y = four[3];
  uint32_t other = kept == u ? v : u;
  /* the outer half-edges of u v x and v u y: x -> v, u -> x, y -> u, v -> y */
  uint32_t xv = o->opp[mco_halfedge_next(h)], ux = o->opp[mco_halfedge_prev(h)];
  uint32_t yu = g == MCO_NONE ? MCO_NONE : o->opp[mco_halfedge_next(g)],
           vy = g == MCO_NONE ? MCO_NONE : o->opp[mco_halfedge_prev(g)];
  /* the other's corners become the kept one's */
  uint32_t e = o->out[other], first = e;
  do {
    uint32_t back = o->opp[mco_halfedge_prev(e)];
    o->tri[e] = kept;
    if (back == MCO_NONE) break;
    e = back;
  } while (e != first);
  pair_opposites(o, xv, ux);
  pair_opposites(o, yu, vy);
  uint32_t slots[2] = {h / 3, g == MCO_NONE ? MCO_NONE : g / 3};
  for (int i = 0; i < 2 && slots[i] != MCO_NONE; ++i) {
    for (int k = 0; k < 3; ++k) o->tri[3 * slots[i] + k] = o->opp[3 * slots[i] + k] = MCO_NONE;
    o->free_slots.data[o->free_slots.size++] = slots[i];
  }
  o->degree[kept] = o->degree[u] + o->degree[v] - (g == MCO_NONE ? 3 : 4);
  --o->degree[x];
  o->out[x] = mco_opt_fan_start(o, xv != MCO_NONE ? xv : mco_halfedge_next(ux));
  if (y != MCO_NONE) {
    --o->degree[y];
    o->out[y] = mco_opt_fan_start(o, yu != MCO_NONE ? yu : mco_halfedge_next(vy));
  }
  /* u -> x exists: inside, u or v is off the boundary; on it, u has two
     triangles */
  o->out[kept] = mco_opt_fan_start(o, ux != MCO_NONE ? ux : vy);
  o->degree[other] = 0;
  o->out[other] = MCO_NONE;
  o->flags[kept] |= o->flags[other];
  o->flags[other] = 0;
  memcpy(o->pos + 3 * (size_t)kept, p, 3 * sizeof(double));
  /* the other's clusters join the kept one's, and its size their area */
  uint32_t *link = &o->cluster_head[kept];
  while (*link != MCO_NONE) link = &o->cluster_next[*link];
  *link = o->cluster_head[other];
  o->cluster_head[other] = MCO_NONE;
  o->size[kept] = sqrt(o->size[kept] * o->size[kept] + o->size[other] * o->size[other]);
  *gone = other;
}

/* The middle of half-edge e on the surface (of the clusters of its ends
   and apexes; on the boundary, on the input's boundary near its ends) into
   at; 0 where there is none. */
static int split_point(const mco_opt *o, uint32_t e, double at[3]) {
  uint32_t f = o->opp[e], four[4];
  mco_opt_quad(o, e, four);
  if (!middle_on_surface(o, four, f == MCO_NONE, at)) return 0;
  /* the halves of each triangle turned like it, and none bad (nor worse
     than it) */
  for (int side = 0; side < (f == MCO_NONE ? 1 : 2); ++side) {
    const double *a = mco_opt_position(o, four[side]), *b = mco_opt_position(o, four[1 - side]),
                 *apex = mco_opt_position(o, four[2 + side]);
    double whole[3], half[3];
    mco_triangle_normal(a, b, apex, whole);
    double floor_q = fmin(mco_opt_triangle_q(a, b, apex), MCO_OPT_Q_FLOOR);
    for (int k = 0; k < 2; ++k) {
      if (k == 0)
        mco_triangle_normal(a, at, apex, half);
      else
        mco_triangle_normal(at, b, apex, half);
      if (!(mco_dot3(whole, half) > 0.1 * mco_dot3(whole, whole) * 0.25)) return 0;
      if (!(mco_opt_triangle_q(k ? at : a, k ? b : at, apex) >= floor_q)) return 0;
    }
  }
  return 1;
}

/* The split of half-edge e (a -> b in a b p; inside, b -> a in b a q too)
   into vertex w at `at`, a w p, w b p (and
   b w q, w a q). */
static void apply_split(mco_opt *o, uint32_t e, uint32_t w, const double at[3]) {
  uint32_t f = o->opp[e], four[4];
  mco_opt_quad(o, e, four);
  uint32_t a = four[0], b = four[1], p = four[2], q = four[3];
  uint32_t bp = o->opp[mco_halfedge_next(e)], pa = o->opp[mco_halfedge_prev(e)];
  uint32_t aq = f == MCO_NONE ? MCO_NONE : o->opp[mco_halfedge_next(f)],
           qb = f == MCO_NONE ? MCO_NONE : o->opp[mco_halfedge_prev(f)];
  uint32_t i1 = e / 3, t = take_slot(o);
  const uint32_t first[2][3] = {{a, w, p}, {w, b, p}};
  for (int k = 0; k < 3; ++k) o->tri[3 * i1 + k] = first[0][k], o->tri[3 * t + k] = first[1][k];
  o->opp[3 * i1] = o->opp[3 * t] = MCO_NONE; /* a w, w b: the boundary, unless paired below */
  pair_opposites(o, 3 * i1 + 1, 3 * t + 2);  /* w p, p w */
  pair_opposites(o, 3 * i1 + 2, pa);         /* p a */
  pair_opposites(o, 3 * t + 1, bp);          /* b p */
  o->degree[w] = 3, ++o->degree[p];
  o->flags[w] = OPT_BOUNDARY;
  if (f != MCO_NONE) {
    uint32_t i2 = f / 3, s = take_slot(o);
    const uint32_t second[2][3] = {{b, w, q}, {w, a, q}};
    for (int k = 0; k < 3; ++k) o->tri[3 * i2 + k] = second[0][k], o->tri[3 * s + k] = second[1][k];
    pair_opposites(o, 3 * i1, 3 * s);         /* a w, w a */
    pair_opposites(o, 3 * t, 3 * i2);         /* w b, b w */
    pair_opposites(o, 3 * i2 + 1, 3 * s + 2); /* w q, q w */
    pair_opposites(o, 3 * i2 + 2, qb);        /* q b */
    pair_opposites(o, 3 * s + 1, aq);         /* a q */
    o->degree[w] = 4, ++o->degree[q];
    o->flags[w] = 0;
    o->out[q] = mco_opt_fan_start(o, 3 * i2 + 2);
  }
  memcpy(o->pos + 3 * (size_t)w, at, 3 * sizeof(double));
  o->size[w] = 0.5 * (o->size[a] + o->size[b]);
  o->out[w] = 3 * t; /* w -> b: on the boundary, where w's fan starts */
  o->out[a] = mco_opt_fan_start(o, 3 * i1);
  o->out[b] = mco_opt_fan_start(o, 3 * t + 1);
  o->out[p] = mco_opt_fan_start(o, 3 * i1 + 2);
}

static int any_touched(const mco_opt *o, const uint32_t *v, int count) {
  for (int i = 0; i < count; ++i)
    if (v[i] != MCO_NONE && o->touched[v[i]]) return 1;
  return 0;
}

static void touch_fan(mco_opt *o, uint32_t v) {
  o->touched[v] = 1;
  uint32_t count = mco_opt_ring(o, v);
  for (uint32_t i = 0; i < count; ++i) o->touched[o->ring[i]] = 1;
}

/* The longest of the edges split[0 .. *count) (ascending by length over
   the length asked for; taken from the end) whose ends and apexes no pair
   has touched and none of them in `near`, and its middle on the surface
   into at; MCO_NONE when there is none. */
static uint32_t next_split(mco_opt *o, const mco_heap_item *split, size_t *count,
                           const uint32_t near[4], double at[3]) {
  while (*count) {
    uint32_t c = split[--*count].a, ends[4];
    if (o->tri[c] == MCO_NONE) continue; /* its triangle collapsed, its slot not yet taken */
    mco_opt_quad(o, c, ends);
    if (any_touched(o, ends, 4)) continue;
    int shared = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) shared |= ends[i] != MCO_NONE && ends[i] == near[j];
    if (!shared && split_point(o, c, at)) return c;
  }
  return MCO_NONE;
}

/* Into `collapses` the edges worth collapsing: the sides of bad triangles
   that are short, below COLLAPSE_RATIO of their length, or the shortest of
   their triangle and below half its longest (a needle's); 0 out of
   memory. */
static int find_collapses(const mco_opt *o, mco_heap *collapses) {
  for (size_t t = 0; t < o->T; ++t) {
    const uint32_t *c = o->tri + 3 * t;
    if (c[0] == MCO_NONE) continue;
    const double *p[3] = {mco_opt_position(o, c[0]), mco_opt_position(o, c[1]),
                          mco_opt_position(o, c[2])};
    if (!(mco_opt_triangle_q(p[0], p[1], p[2]) < MCO_OPT_Q_FLOOR)) continue;
    double side[3]; /* side k: corner k to k + 1 */
    for (int k = 0; k < 3; ++k) side[k] = mco_distance2(p[k], p[(k + 1) % 3]);
    for (int k = 0; k < 3; ++k) {
      uint32_t h = (uint32_t)(3 * t + (size_t)k);
      double ratio = edge_ratio(o, h), others = fmax(side[(k + 1) % 3], side[(k + 2) % 3]);
      int needle = side[k] < 0.25 * others && side[k] <= fmin(side[(k + 1) % 3], side[(k + 2) % 3]);
      mco_heap_item item = {ratio, h, 0};
      if ((ratio < COLLAPSE_RATIO || needle) && !mco_heap_push(collapses, item)) return 0;
    }
  }
  return 1;
}

/* The `most` longest edges worth splitting (longer than SPLIT_RATIO of
   their length, not along a crease), ascending, into *split (count in
   *count); 0 out of memory. */
static int find_splits(const mco_opt *o, size_t most, mco_heap_item **split, size_t *count) {
  mco_heap longest = {0}; /* the longest met so far, the shortest of them on top */
  int ok = mco_heap_reserve(&longest, most + 1);
  for (size_t h = 0; ok && h < 3 * (size_t)o->T; ++h) {
    uint32_t g = o->opp[h];
    if (o->tri[h] == MCO_NONE || (g != MCO_NONE && g < h)) continue;
    double ratio = edge_ratio(o, (uint32_t)h);
    if (!(ratio > SPLIT_RATIO) || (longest.size == most && !(ratio > longest.items[0].key)))
      continue;
    if (mco_opt_follows_feature(o, (uint32_t)h)) continue;
    mco_heap_item item = {ratio, (uint32_t)h, 0};
    ok = mco_heap_push(&longest, item);
    if (longest.size > most) mco_heap_pop(&longest);
  }
  *count = 0;
  *split = longest.items;
  if (!ok) return 0;
  /* popped in ascending order into the heap's own array, from the back */
  size_t n = longest.size;
  mco_heap_item *sorted = (mco_heap_item *)mco_alloc_array(n + 1, sizeof(mco_heap_item));
  if (!sorted) return 0;
  for (size_t i = 0; i < n; ++i) sorted[i] = mco_heap_pop(&longest);
  free(longest.items);
  *split = sorted, *count = n;
  return 1;
}

/* One pass: the edges to collapse, shortest first, each with the longest
   edge to split (inside or on the boundary: the faces' count changes by
   one where one of the two is on it), no two pairs touching one vertex's
   fan. Into *pairs the pairs made; 0 out of memory. */
int mco_opt_pairs_pass(mco_opt *o, uint32_t *pairs) {
  mco_heap collapses = {0};
  mco_heap_item *split = NULL;
  size_t splits = 0;
  int ok = find_collapses(o, &collapses);
  /* room for every collapse to pass over a few splits its pairs touched */
  if (ok && collapses.size) ok = find_splits(o, 4 * collapses.size + 16, &split, &splits);
  memset(o->touched, 0, o->V);
  while (ok && collapses.size && splits) {
    uint32_t h = mco_heap_pop(&collapses).a, four[4];
    if (o->tri[h] == MCO_NONE) continue;
    mco_opt_quad(o, h, four);
    if (any_touched(o, four, 4)) continue;
    uint32_t kept, gone;
    double p[3], at[3];
    if (!collapse_allowed(o, h, &kept, p)) continue;
    uint32_t e = next_split(o, split, &splits, four, at);
    if (e == MCO_NONE) continue;
    touch_fan(o, four[0]), touch_fan(o, four[1]);
    touch_fan(o, o->tri[e]), touch_fan(o, o->tri[mco_halfedge_next(e)]);
    if (!reserve_slots(o)) {
      ok = 0;
      break;
    }
    apply_collapse(o, h, kept, p, &gone);
    apply_split(o, e, gone, at);
    ++*pairs;
  }
  free(collapses.items);
  free(split);
  return ok;
}
