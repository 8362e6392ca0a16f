/*
 * The coarse mesh as the dual of a clustering (docs/method.md section
 * 6): one vertex per cluster; for each input vertex, the clusters met
 * walking its fan counter-clockwise (consecutive repeats removed, cyclically
 * for an interior vertex) give a polygon: three clusters a triangle, m >= 4
 * an m-gon split into m - 2 triangles by the triangulation that repeats the
 * fewest edges the dual has already, then maximises the smallest angle
 * (dynamic programming over the polygon). An open fan
 * (boundary vertex) of m >= 3 clusters gives an m-gon whose closing edge is
 * an output boundary edge. Each triangle keeps the input's orientation.
 * Where it is not manifold, coarsen.c's repairs split the clusters at
 * fault (repair.c checks) and collapse.c brings the count back to n.
 * Between the repairs' rounds a cache keeps each vertex's triangle and the
 * contacts, so that a build walks only the vertices around faces whose
 * cluster changed and gives the triangles a build from nothing gives.
 */
#include "internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double corner_angle_cos(const double *a, const double *b, const double *c) {
  /* cosine of the angle at a in triangle a b c */
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
         v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2], vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (!(uu > 0) || !(vv > 0)) return 1;
  return (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / sqrt(uu * vv);
}

/* the smallest angle of a triangle, as the largest cosine (lower is better) */
static double worst_cos(const double *P, uint32_t a, uint32_t b, uint32_t c) {
  const double *pa = P + 3 * (size_t)a, *pb = P + 3 * (size_t)b, *pc = P + 3 * (size_t)c;
  double x = corner_angle_cos(pa, pb, pc), y = corner_angle_cos(pb, pc, pa),
         z = corner_angle_cos(pc, pa, pb);
  return x > y ? (x > z ? x : z) : (y > z ? y : z);
}

/* on_edge[c] = 1 for every cluster that holds an input boundary edge. */
static void mark_boundary_clusters(const mco_mesh *mesh, const mco_topology *t,
                                   const uint32_t *cluster, uint8_t *on_edge) {
  for (size_t h = 0; h < 3 * (size_t)mesh->face_count; ++h)
    if (t->opposite[h] == MCO_NONE && cluster[h / 3] != MCO_NONE) on_edge[cluster[h / 3]] = 1;
}

enum { MAX_POLYGON = 64 };

/* A set of cluster pairs (open addressing), with a count per pair where
   `count` is allocated: the dual's edges. */
typedef struct pair_set {
  uint64_t *keys; /* (low << 32 | high) + 1; 0: empty */
  uint32_t *count;
  size_t size, used;
} pair_set;

static size_t pair_slot(const pair_set *s, uint64_t key) {
  uint64_t h = key * 0x9e3779b97f4a7c15ull;
  size_t slot = (size_t)(h >> 20) & (s->size - 1);
  while (s->keys[slot] && s->keys[slot] != key) slot = (slot + 1) & (s->size - 1);
  return slot;
}

static int pair_has(const pair_set *s, uint32_t a, uint32_t b) {
  size_t slot = pair_slot(s, mco_pair_key(a, b));
  return s->keys[slot] != 0 && (!s->count || s->count[slot] > 0);
}

/* Room for `size` slots (a power of two), the pairs kept; 0 out of memory. */
static int pair_set_resize(pair_set *s, size_t size, int counted) {
  pair_set bigger = {(uint64_t *)mco_calloc_array(size, sizeof(uint64_t)),
                     counted ? (uint32_t *)mco_alloc_array(size, sizeof(uint32_t)) : NULL, size, 0};
  if (!bigger.keys || (counted && !bigger.count)) {
    free(bigger.keys);
    free(bigger.count);
    return 0;
  }
  for (size_t i = 0; i < s->size; ++i) {
    if (!s->keys[i] || (s->count && !s->count[i])) continue; /* pairs no longer in contact go */
    size_t slot = pair_slot(&bigger, s->keys[i]);
    bigger.keys[slot] = s->keys[i], bigger.used++;
    if (counted) bigger.count[slot] = s->count[i];
  }
  free(s->keys);
  free(s->count);
  *s = bigger;
  return 1;
}

/* Room for twice the pairs still in use (those of no count go). */
static int pair_set_grow(pair_set *s) {
  size_t live = 0;
  for (size_t i = 0; i < s->size; ++i) live += s->keys[i] && (!s->count || s->count[i]);
  size_t size = 1024;
  while (size < 4 * (live + 1)) size <<= 1;
  return pair_set_resize(s, size, s->count != NULL);
}

/* Adds the pair (with counts: delta to its count). */
static int pair_add_counted(pair_set *s, uint32_t a, uint32_t b, int delta) {
  if (2 * (s->used + 1) > s->size && !pair_set_grow(s)) return 0;
  uint64_t key = mco_pair_key(a, b);
  size_t slot = pair_slot(s, key);
  if (!s->keys[slot]) {
    s->keys[slot] = key, s->used++;
    if (s->count) s->count[slot] = 0;
  }
  if (s->count) s->count[slot] = (uint32_t)((int64_t)s->count[slot] + delta);
  return 1;
}

static int pair_add(pair_set *s, uint32_t a, uint32_t b) { return pair_add_counted(s, a, b, 1); }

/* The dual's edges so far: contacts (two clusters sharing an edge) and
   the diagonals of the polygons triangulated before. */
typedef struct dual_edges {
  const pair_set *contacts;
  pair_set *diagonals;
} dual_edges;

static int edge_known(const dual_edges *e, uint32_t a, uint32_t b) {
  return pair_has(e->contacts, a, b) || pair_has(e->diagonals, a, b);
}

/* Triangulates polygon p[0..m): first with the fewest diagonals that repeat
   an edge the dual has already (two clusters in contact elsewhere, or a
   diagonal of another polygon: docs/method.md section 6), then maximising the
   smallest angle; appends, and adds the diagonals to `edges`. */
static int triangulate(const double *P, const uint32_t *p, int m, dual_edges *edges,
                       mco_vec_u32 *out) {
  static const double none = 2;
  double best[MAX_POLYGON][MAX_POLYGON];
  int repeats[MAX_POLYGON][MAX_POLYGON];
  int split[MAX_POLYGON][MAX_POLYGON];
  for (int len = 1; len < m; ++len)
    for (int i = 0; i + len < m; ++i) {
      int j = i + len;
      best[i][j] = len == 1 ? -2 : none; /* an edge has no triangle: the best possible */
      repeats[i][j] = 0;
      split[i][j] = -1;
      for (int k = i + 1; k < j; ++k) {
        double w = worst_cos(P, p[i], p[k], p[j]);
        if (best[i][k] > w) w = best[i][k];
        if (best[k][j] > w) w = best[k][j];
        int rep = repeats[i][k] + repeats[k][j] + (k - i >= 2 && edge_known(edges, p[i], p[k])) +
                  (j - k >= 2 && edge_known(edges, p[k], p[j]));
        if (split[i][j] < 0 || rep < repeats[i][j] || (rep == repeats[i][j] && w < best[i][j]))
          best[i][j] = w, repeats[i][j] = rep, split[i][j] = k;
      }
    }
  /* emit by an explicit stack */
  int stack[2 * MAX_POLYGON], top = 0;
  stack[top++] = 0, stack[top++] = m - 1;
  while (top) {
    int j = stack[--top], i = stack[--top];
    if (j - i < 2) continue;
    int k = split[i][j];
    if (!mco_vec_u32_grow(out, 3)) return 0;
    out->data[out->size++] = p[i], out->data[out->size++] = p[k], out->data[out->size++] = p[j];
    if ((k - i >= 2 && !pair_add(edges->diagonals, p[i], p[k])) ||
        (j - k >= 2 && !pair_add(edges->diagonals, p[k], p[j])))
      return 0;
    stack[top++] = i, stack[top++] = k, stack[top++] = k, stack[top++] = j;
  }
  return 1;
}

/* A polygon of more than MAX_POLYGON clusters: a zigzag between its two
   ends (no dynamic programming; the clusters are distinct). */
static int triangulate_zigzag(const uint32_t *p, int m, dual_edges *edges, mco_vec_u32 *out) {
  int i = 0, j = m - 1, side = 0;
  while (j - i >= 2) {
    if (!mco_vec_u32_grow(out, 3)) return 0;
    uint32_t *tri = out->data + out->size;
    if (side == 0)
      tri[0] = p[i], tri[1] = p[i + 1], tri[2] = p[j], ++i;
    else
      tri[0] = p[i], tri[1] = p[j - 1], tri[2] = p[j], --j;
    out->size += 3;
    if (j - i >= 1 && !pair_add(edges->diagonals, p[i], p[j])) return 0;
    side ^= 1;
  }
  return 1;
}

/* What an input vertex gives the dual. */
enum { VERTEX_NOTHING = 0, VERTEX_TRIANGLE = 1, VERTEX_POLYGON = 2 };

/* What the dual keeps of each input vertex from one build to the next:
   a triangle (three clusters around it) is kept until a face around the
   vertex changes cluster; polygons (four or more, or a cluster twice)
   are few and triangulated again every build, in vertex order, since
   their triangulation depends on the edges of those before them and on
   the clusters' positions. */
struct mco_dual_cache {
  int built;
  uint8_t *kind;        /* per input vertex: VERTEX_* */
  uint32_t *triangle;   /* 3 per input vertex of kind VERTEX_TRIANGLE */
  mco_vec_u32 polygons; /* the vertices of kind VERTEX_POLYGON, ascending */
  /* the last build's polygons: their vertices, where each one's triangles
     begin (and the end), the triangles */
  mco_vec_u32 last_vertices, last_first, last_triangles;
  pair_set contacts; /* every two clusters sharing an edge, with the edges' count */
  uint32_t *fan;     /* scratch: one vertex's clusters */
  uint8_t *seen;     /* scratch per cluster, zero between calls */
  uint32_t clusters; /* the clusters at the last build */
};

mco_dual_cache *mco_dual_cache_new(void) {
  return (mco_dual_cache *)mco_calloc_array(1, sizeof(mco_dual_cache));
}

void mco_dual_cache_free(mco_dual_cache *c) {
  if (!c) return;
  free(c->kind);
  free(c->triangle);
  free(c->polygons.data);
  free(c->last_vertices.data);
  free(c->last_first.data);
  free(c->last_triangles.data);
  free(c->contacts.keys);
  free(c->contacts.count);
  free(c->fan);
  free(c->seen);
  free(c);
}

/* The clusters met walking v's fan (consecutive repeats removed,
   cyclically for an interior vertex) into c->fan; returns their count, 0
   where a face has no cluster (of the count); *repeated: a cluster twice. */
static int vertex_polygon(const mco_topology *t, const uint32_t *cluster, uint32_t cluster_count,
                          uint32_t v, mco_dual_cache *c, int *repeated) {
  uint32_t begin = t->fan_offsets[v], end = t->fan_offsets[v + 1];
  uint32_t *polygon = c->fan;
  int m = 0;
  *repeated = 0;
  for (uint32_t i = begin; i < end; ++i) {
    uint32_t k = cluster[t->fan_faces[i]];
    if (k == MCO_NONE || k >= cluster_count) return 0;
    if (m > 0 && polygon[m - 1] == k) continue;
    polygon[m++] = k;
  }
  int boundary = (t->vertex_flags[v] & MCO_VERTEX_BOUNDARY) != 0;
  if (!boundary && m > 1 && polygon[m - 1] == polygon[0]) --m;
  if (m < 3) return m;
  for (int a = 0; a < m; ++a) {
    *repeated |= c->seen[polygon[a]];
    c->seen[polygon[a]] = 1;
  }
  for (int a = 0; a < m; ++a) c->seen[polygon[a]] = 0;
  return m;
}

static void mark3(uint8_t *dirty, const uint32_t *t) {
  if (dirty) dirty[t[0]] = dirty[t[1]] = dirty[t[2]] = 1;
}

/* v's kind and triangle from its fan as the clusters are now; *became_polygon
   when it is a polygon now and was not. */
static void vertex_update(const mco_topology *t, const uint32_t *cluster, uint32_t cluster_count,
                          uint32_t v, mco_dual_cache *c, uint8_t *dirty, int *became_polygon) {
  int repeated = 0;
  uint8_t was = c->kind[v];
  if (was == VERTEX_TRIANGLE) mark3(dirty, c->triangle + 3 * (size_t)v);
  int m = vertex_polygon(t, cluster, cluster_count, v, c, &repeated);
  uint8_t kind = m < 3 ? VERTEX_NOTHING : m == 3 && !repeated ? VERTEX_TRIANGLE : VERTEX_POLYGON;
  c->kind[v] = kind;
  if (kind == VERTEX_TRIANGLE) {
    memcpy(c->triangle + 3 * (size_t)v, c->fan, 3 * sizeof(uint32_t));
    mark3(dirty, c->fan);
  }
  *became_polygon = kind == VERTEX_POLYGON && was != VERTEX_POLYGON;
}

/* The contacts' counts as face f goes from cluster p to q, the faces
   before f (in index order) whose cluster changed from `previous` having
   changed already. */
static int contacts_follow(const mco_topology *t, const uint32_t *cluster, const uint32_t *previous,
                           uint32_t f, pair_set *contacts) {
  uint32_t p = previous[f], q = cluster[f];
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = t->opposite[3 * (size_t)f + j];
    if (o == MCO_NONE) continue;
    uint32_t g = o / 3, y = g < f ? cluster[g] : previous[g];
    if (y == MCO_NONE) continue;
    if (p != MCO_NONE && y != p && !pair_add_counted(contacts, p, y, -1)) return 0;
    if (q != MCO_NONE && y != q && !pair_add_counted(contacts, q, y, 1)) return 0;
  }
  return 1;
}

static int polygon_add(mco_dual_cache *c, uint32_t v) {
  if (!mco_vec_u32_grow(&c->polygons, 1)) return 0;
  c->polygons.data[c->polygons.size++] = v;
  return 1;
}

/* Walks every vertex (a cache not built yet) or those of the faces whose
   cluster changed from `previous`, and keeps the contacts. */
static mco_result cache_update(const mco_mesh *mesh, const mco_topology *t, const uint32_t *cluster,
                               const uint32_t *previous, uint32_t cluster_count, mco_dual_cache *c,
                               uint8_t *dirty) {
  const uint32_t V = mesh->vertex_count, F = mesh->face_count;
  int full = !c->built || !previous || cluster_count < c->clusters; /* clusters only added */
  if (full) {
    free(c->kind);
    free(c->triangle);
    free(c->contacts.keys);
    free(c->contacts.count);
    free(c->fan);
    uint32_t longest = 0;
    for (uint32_t v = 0; v < V; ++v)
      if (t->fan_offsets[v + 1] - t->fan_offsets[v] > longest)
        longest = t->fan_offsets[v + 1] - t->fan_offsets[v];
    c->kind = (uint8_t *)mco_calloc_array((size_t)V + 1, 1);
    c->triangle = (uint32_t *)mco_alloc_array(3 * (size_t)V + 1, sizeof(uint32_t));
    c->fan = (uint32_t *)mco_alloc_array((size_t)longest + 1, sizeof(uint32_t));
    size_t size = 1024;
    while (size < 8 * (size_t)cluster_count) size <<= 1;
    c->contacts.keys = (uint64_t *)mco_calloc_array(size, sizeof(uint64_t));
    c->contacts.count = (uint32_t *)mco_alloc_array(size, sizeof(uint32_t));
    c->contacts.size = size, c->contacts.used = 0;
    c->polygons.size = 0;
    c->built = 0;
    if (!c->kind || !c->triangle || !c->fan || !c->contacts.keys || !c->contacts.count)
      return MCO_ERROR_OUT_OF_MEMORY;
  }
  if (full || cluster_count > c->clusters) {
    uint8_t *s = (uint8_t *)mco_realloc_array(c->seen, (size_t)cluster_count + 1, 1);
    if (!s) return MCO_ERROR_OUT_OF_MEMORY;
    c->seen = s;
    memset(c->seen, 0, (size_t)cluster_count + 1);
  }
  size_t polygons_before = c->polygons.size;
  int became = 0;
  if (full) {
    for (size_t h = 0; h < 3 * (size_t)F; ++h) {
      uint32_t o = t->opposite[h];
      if (o == MCO_NONE || o < h) continue;
      uint32_t a = cluster[h / 3], b = cluster[o / 3];
      if (a == b || a == MCO_NONE || b == MCO_NONE) continue;
      if (!pair_add_counted(&c->contacts, a, b, 1)) return MCO_ERROR_OUT_OF_MEMORY;
    }
    for (uint32_t v = 0; v < V; ++v) {
      vertex_update(t, cluster, cluster_count, v, c, NULL, &became);
      if (became && !polygon_add(c, v)) return MCO_ERROR_OUT_OF_MEMORY;
    }
    if (dirty) memset(dirty, 1, cluster_count);
  } else {
    for (uint32_t f = 0; f < F; ++f) {
      if (cluster[f] == previous[f]) continue;
      if (!contacts_follow(t, cluster, previous, f, &c->contacts)) return MCO_ERROR_OUT_OF_MEMORY;
      if (dirty) {
        if (cluster[f] < cluster_count) dirty[cluster[f]] = 1;
        if (previous[f] < cluster_count) dirty[previous[f]] = 1;
      }
      for (uint32_t k = 0; k < 3; ++k) {
        uint32_t v = mesh->indices[3 * (size_t)f + k];
        vertex_update(t, cluster, cluster_count, v, c, dirty, &became);
        if (became && !polygon_add(c, v)) return MCO_ERROR_OUT_OF_MEMORY;
      }
    }
    if (dirty)
      for (uint32_t k = c->clusters; k < cluster_count; ++k) dirty[k] = 1;
  }
  /* the polygons still polygons, ascending, once each */
  if (c->polygons.size > polygons_before)
    qsort(c->polygons.data, c->polygons.size, sizeof(uint32_t), mco_compare_u32);
  size_t kept = 0;
  for (size_t i = 0; i < c->polygons.size; ++i) {
    uint32_t v = c->polygons.data[i];
    if (c->kind[v] != VERTEX_POLYGON || (kept && c->polygons.data[kept - 1] == v)) continue;
    c->polygons.data[kept++] = v;
  }
  c->polygons.size = kept;
  c->clusters = cluster_count;
  c->built = 1;
  return MCO_OK;
}

/* The triangles of t from the first-th on (NULL where t holds none). */
static const uint32_t *triangles_from(const mco_vec_u32 *t, uint32_t first) {
  return t->data ? t->data + 3 * (size_t)first : NULL;
}

/* dirty[c] = 1 for each cluster of triangles t[0..count) */
static void mark_triangles(uint8_t *dirty, const uint32_t *t, size_t count) {
  for (size_t i = 0; i < 3 * count; ++i) dirty[t[i]] = 1;
}

/* Marks in dirty the clusters of every polygon whose triangles differ
   from the last build's (vertices, first, triangles: this build's), then
   keeps this build's as the last. */
static void polygons_compare(mco_dual_cache *c, mco_vec_u32 *vertices, mco_vec_u32 *first,
                             mco_vec_u32 *triangles, uint8_t *dirty, int compare) {
  const mco_vec_u32 *lv = &c->last_vertices, *lf = &c->last_first, *lt = &c->last_triangles;
  size_t j = 0;
  for (size_t i = 0; compare && i < vertices->size; ++i) {
    uint32_t v = vertices->data[i];
    for (; j < lv->size && lv->data[j] < v; ++j) /* polygons no more */
      mark_triangles(dirty, triangles_from(lt, lf->data[j]), lf->data[j + 1] - lf->data[j]);
    const uint32_t *now = triangles_from(triangles, first->data[i]);
    size_t count = first->data[i + 1] - first->data[i];
    if (j < lv->size && lv->data[j] == v) {
      const uint32_t *was = triangles_from(lt, lf->data[j]);
      size_t before = lf->data[j + 1] - lf->data[j];
      ++j;
      if (before == count && (!count || !memcmp(was, now, 3 * count * sizeof(uint32_t)))) continue;
      mark_triangles(dirty, was, before);
    }
    mark_triangles(dirty, now, count);
  }
  for (; compare && j < lv->size; ++j)
    mark_triangles(dirty, triangles_from(lt, lf->data[j]), lf->data[j + 1] - lf->data[j]);
  mco_vec_u32 x = c->last_vertices, y = c->last_first, z = c->last_triangles;
  c->last_vertices = *vertices, c->last_first = *first, c->last_triangles = *triangles;
  *vertices = x, *first = y, *triangles = z;
}

mco_result mco_dual_build(const mco_mesh *mesh, const mco_topology *t, const uint32_t *cluster,
                          const uint32_t *previous, const double *cluster_position,
                          uint32_t cluster_count, mco_dual_cache *cache, mco_vec_u32 *triangles,
                          mco_dual_defects *defects, uint8_t *skipped, uint8_t *dirty) {
  memset(defects, 0, sizeof *defects);
  mco_dual_cache *c = cache ? cache : mco_dual_cache_new();
  if (!c) return MCO_ERROR_OUT_OF_MEMORY;
  int incremental = c->built && previous;
  mco_result r = cache_update(mesh, t, cluster, previous, cluster_count, c, dirty);
  pair_set diagonals = {NULL, NULL, 64, 0};
  while (diagonals.size < 8 * (c->polygons.size + 1)) diagonals.size <<= 1;
  diagonals.keys = (uint64_t *)mco_calloc_array(diagonals.size, sizeof(uint64_t));
  if (r == MCO_OK && !diagonals.keys) r = MCO_ERROR_OUT_OF_MEMORY;
  dual_edges edges = {&c->contacts, &diagonals};
  /* the polygons, in vertex order, each one's triangles from first[i] to
     first[i + 1] */
  mco_vec_u32 vertices, first, made;
  memset(&vertices, 0, sizeof vertices);
  memset(&first, 0, sizeof first);
  memset(&made, 0, sizeof made);
  if (r == MCO_OK && (!mco_vec_u32_reserve(&vertices, c->polygons.size + 1) ||
                      !mco_vec_u32_reserve(&first, c->polygons.size + 1)))
    r = MCO_ERROR_OUT_OF_MEMORY;
  for (size_t i = 0; r == MCO_OK && i < c->polygons.size; ++i) {
    uint32_t v = c->polygons.data[i];
    int repeated = 0, m = vertex_polygon(t, cluster, cluster_count, v, c, &repeated);
    vertices.data[vertices.size++] = v;
    first.data[first.size++] = (uint32_t)(made.size / 3);
    if (repeated) {
      /* a cluster twice around one vertex: the dual cannot be manifold here */
      defects->repeated_cluster_vertices++;
      for (int a = 0; skipped && a < m; ++a) skipped[c->fan[a]] = 1;
      continue;
    }
    defects->polygons++;
    if (m > MAX_POLYGON) defects->oversized_polygons++;
    if (!(m > MAX_POLYGON ? triangulate_zigzag(c->fan, m, &edges, &made)
                          : triangulate(cluster_position, c->fan, m, &edges, &made)))
      r = MCO_ERROR_OUT_OF_MEMORY;
  }
  if (r == MCO_OK) first.data[first.size++] = (uint32_t)(made.size / 3);
  /* every vertex's triangles in vertex order */
  size_t next = 0;
  for (uint32_t v = 0; r == MCO_OK && v < mesh->vertex_count; ++v) {
    if (c->kind[v] == VERTEX_NOTHING) continue;
    const uint32_t *from = c->triangle + 3 * (size_t)v;
    size_t count = 3;
    if (c->kind[v] == VERTEX_POLYGON) {
      from = triangles_from(&made, first.data[next]);
      count = 3 * (size_t)(first.data[next + 1] - first.data[next]);
      ++next;
      if (!count) continue; /* a cluster twice around it: none */
    }
    if (!mco_vec_u32_grow(triangles, count)) {
      r = MCO_ERROR_OUT_OF_MEMORY;
      break;
    }
    memcpy(triangles->data + triangles->size, from, count * sizeof(uint32_t));
    triangles->size += count;
  }
  if (r == MCO_OK) polygons_compare(c, &vertices, &first, &made, dirty, incremental && dirty);
  free(vertices.data);
  free(first.data);
  free(made.data);
  free(diagonals.keys);
  if (!cache || r != MCO_OK) {
    if (cache)
      cache->built = 0; /* made again from nothing next time */
    else
      mco_dual_cache_free(c);
  }
  return r;
}

/* z[4 c .. 4 c + 2]: the mass centroid of cluster c, z[4 c + 3] its weight
   (of the clusters marked in `only`, or all). */
static void cluster_centroids(const mco_mesh *mesh, const uint32_t *cluster, const double *weight,
                              uint32_t cluster_count, const uint8_t *only, double *z) {
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    uint32_t c = cluster[f];
    if (c == MCO_NONE || (only && !only[c])) continue;
    double *a = z + 4 * (size_t)c;
    double x[3];
    mco_face_centroid(mesh, f, x);
    for (int k = 0; k < 3; ++k) a[k] += weight[f] * x[k];
    a[3] += weight[f];
  }
  for (uint32_t c = 0; c < cluster_count; ++c)
    for (int k = 0; k < 3; ++k)
      z[4 * (size_t)c + k] /= z[4 * (size_t)c + 3] > 0 ? z[4 * (size_t)c + 3] : 1;
}

mco_result mco_place_at_vertices(const mco_mesh *mesh, const uint32_t *cluster,
                                 const double *weight, uint32_t cluster_count, double *position) {
  /* z_i, then the input vertex of the cluster's faces nearest to it that no
     other cluster has taken (clusters in index order) */
  double *z = (double *)mco_calloc_array(4 * (size_t)cluster_count + 1, sizeof(double));
  uint32_t *best = (uint32_t *)mco_alloc_array((size_t)cluster_count + 1, sizeof(uint32_t));
  double *best_d = (double *)mco_alloc_array((size_t)cluster_count + 1, sizeof(double));
  uint8_t *taken = (uint8_t *)mco_calloc_array((size_t)mesh->vertex_count + 1, 1);
  if (!z || !best || !best_d || !taken) {
    free(z);
    free(best);
    free(best_d);
    free(taken);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  cluster_centroids(mesh, cluster, weight, cluster_count, NULL, z);
  mco_result r = MCO_OK;
  for (int round = 0; round < 8; ++round) {
    uint32_t unplaced = 0;
    for (uint32_t c = 0; c < cluster_count; ++c) best[c] = MCO_NONE, best_d[c] = 0;
    for (uint32_t f = 0; f < mesh->face_count; ++f) {
      uint32_t c = cluster[f];
      if (c == MCO_NONE || z[4 * (size_t)c + 3] < 0) continue; /* placed: weight marked negative */
      for (int k = 0; k < 3; ++k) {
        uint32_t u = mesh->indices[3 * (size_t)f + (size_t)k];
        if (taken[u]) continue;
        const double *p = mesh->positions + 3 * (size_t)u, *q = z + 4 * (size_t)c;
        double d = mco_distance2(p, q);
        if (best[c] == MCO_NONE || d < best_d[c] || (d == best_d[c] && u < best[c]))
          best[c] = u, best_d[c] = d;
      }
    }
    for (uint32_t c = 0; c < cluster_count; ++c) {
      if (z[4 * (size_t)c + 3] < 0) continue;
      uint32_t u = best[c];
      if (u == MCO_NONE || taken[u]) {
        ++unplaced;
        continue;
      }
      taken[u] = 1;
      memcpy(position + 3 * (size_t)c, mesh->positions + 3 * (size_t)u, 3 * sizeof(double));
      z[4 * (size_t)c + 3] = -1;
    }
    if (!unplaced) break;
    if (round == 7) r = MCO_ERROR_INVALID_ARGUMENT; /* a cluster whose every vertex others took */
  }
  free(z);
  free(best);
  free(best_d);
  free(taken);
  return r;
}

mco_result mco_place_on_surface(const mco_mesh *mesh, const uint32_t *cluster, const double *weight,
                                uint32_t cluster_count, const uint8_t *only, double *position) {
  double *z = (double *)mco_calloc_array(4 * (size_t)cluster_count + 1, sizeof(double));
  double *best = (double *)mco_alloc_array((size_t)cluster_count + 1, sizeof(double));
  if (!z || !best) {
    free(z);
    free(best);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  cluster_centroids(mesh, cluster, weight, cluster_count, only, z);
  for (uint32_t c = 0; c < cluster_count; ++c) best[c] = INFINITY;
  for (uint32_t f = 0; f < mesh->face_count; ++f) {
    uint32_t c = cluster[f];
    if (c == MCO_NONE || (only && !only[c])) continue;
    const uint32_t *t = mesh->indices + 3 * (size_t)f;
    double q[3];
    double d = mco_triangle_closest(z + 4 * (size_t)c, mesh->positions + 3 * (size_t)t[0],
                                    mesh->positions + 3 * (size_t)t[1],
                                    mesh->positions + 3 * (size_t)t[2], q);
    if (d < best[c]) {
      best[c] = d;
      memcpy(position + 3 * (size_t)c, q, sizeof q);
    }
  }
  free(z);
  free(best);
  return MCO_OK;
}

/* A vertex's position and its cluster (or vertex), ordered by position,
   then cluster. */
typedef struct placed {
  double p[3];
  uint32_t cluster;
} placed;

static int compare_placed(const void *a, const void *b) {
  const placed *x = (const placed *)a, *y = (const placed *)b;
  for (int k = 0; k < 3; ++k)
    if (x->p[k] != y->p[k]) return x->p[k] < y->p[k] ? -1 : 1;
  return x->cluster < y->cluster ? -1 : x->cluster > y->cluster;
}

mco_result mco_place_apart(const mco_mesh *mesh, const mco_topology *t, const uint32_t *cluster,
                           const double *weight, uint32_t cluster_count, double *position) {
  placed *order = (placed *)mco_alloc_array((size_t)cluster_count + 1, sizeof(placed));
  uint8_t *moving = (uint8_t *)mco_alloc_array((size_t)cluster_count + 1, 1);
  uint8_t *edge = (uint8_t *)mco_calloc_array((size_t)cluster_count + 1, 1);
  double *z = (double *)mco_alloc_array(4 * (size_t)cluster_count + 1, sizeof(double));
  double *best = (double *)mco_alloc_array((size_t)cluster_count + 1, sizeof(double));
  mco_result r = order && moving && edge && z && best ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) mark_boundary_clusters(mesh, t, cluster, edge);
  /* a few rounds: a moved vertex could (in theory) land on another */
  for (int round = 0; r == MCO_OK && round < 4; ++round) {
    for (uint32_t c = 0; c < cluster_count; ++c) {
      memcpy(order[c].p, position + 3 * (size_t)c, sizeof order[c].p);
      order[c].cluster = c;
    }
    qsort(order, cluster_count, sizeof(placed), compare_placed);
    memset(moving, 0, cluster_count);
    uint32_t count = 0;
    for (uint32_t i = 1; i < cluster_count; ++i)
      if (order[i].p[0] == order[i - 1].p[0] && order[i].p[1] == order[i - 1].p[1] &&
          order[i].p[2] == order[i - 1].p[2])
        moving[order[i].cluster] = 1, ++count;
    if (!count) break;
    memset(z, 0, sizeof(double) * 4 * cluster_count);
    cluster_centroids(mesh, cluster, weight, cluster_count, moving, z);
    for (uint32_t c = 0; c < cluster_count; ++c) best[c] = INFINITY;
    for (uint32_t f = 0; f < mesh->face_count; ++f) {
      uint32_t c = cluster[f];
      if (c == MCO_NONE || !moving[c]) continue;
      const uint32_t *v = mesh->indices + 3 * (size_t)f;
      for (uint32_t k = 0; k < (edge[c] ? 3u : 1u); ++k) {
        double q[3];
        if (edge[c]) {
          /* on the input boundary: the midpoint of one of its boundary edges */
          if (t->opposite[3 * (size_t)f + k] != MCO_NONE) continue;
          const double *a = mesh->positions + 3 * (size_t)v[k],
                       *b = mesh->positions + 3 * (size_t)v[(k + 1) % 3];
          for (int j = 0; j < 3; ++j) q[j] = 0.5 * (a[j] + b[j]);
        } else {
          mco_face_centroid(mesh, f, q);
        }
        double d = mco_distance2(q, z + 4 * (size_t)c);
        if (d < best[c]) {
          best[c] = d;
          memcpy(position + 3 * (size_t)c, q, sizeof q);
        }
      }
    }
  }
  free(order);
  free(moving);
  free(edge);
  free(z);
  free(best);
  return r;
}

mco_result mco_place_on_boundary(const mco_mesh *mesh, const mco_topology *t,
                                 const uint32_t *cluster, uint32_t cluster_count,
                                 const uint8_t *only, double *position) {
  double *best = (double *)mco_alloc_array((size_t)cluster_count + 1, sizeof(double));
  double *moved = (double *)mco_alloc_array(3 * (size_t)cluster_count + 1, sizeof(double));
  if (!best || !moved) {
    free(best);
    free(moved);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t c = 0; c < cluster_count; ++c) best[c] = INFINITY;
  const uint32_t *idx = mesh->indices;
  for (size_t h = 0; h < 3 * (size_t)mesh->face_count; ++h) {
    uint32_t c = cluster[h / 3];
    if (t->opposite[h] != MCO_NONE || c == MCO_NONE || (only && !only[c])) continue;
    const double *a = mesh->positions + 3 * (size_t)idx[h],
                 *b = mesh->positions + 3 * (size_t)idx[h - h % 3 + (h % 3 + 1) % 3];
    const double *p = position + 3 * (size_t)c;
    /* the point of segment ab nearest p */
    double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double ap[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
    double len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
    double u = len2 > 0 ? (ab[0] * ap[0] + ab[1] * ap[1] + ab[2] * ap[2]) / len2 : 0;
    u = u < 0 ? 0 : u > 1 ? 1 : u;
    double q[3] = {a[0] + u * ab[0], a[1] + u * ab[1], a[2] + u * ab[2]};
    double d = mco_distance2(q, p);
    if (d < best[c]) {
      best[c] = d;
      memcpy(moved + 3 * (size_t)c, q, sizeof q);
    }
  }
  for (uint32_t c = 0; c < cluster_count; ++c)
    if (best[c] < INFINITY)
      memcpy(position + 3 * (size_t)c, moved + 3 * (size_t)c, 3 * sizeof(double));
  free(best);
  free(moved);
  return MCO_OK;
}

/* Eigen-decomposition of a symmetric 3x3 matrix by Jacobi rotations:
   a becomes diagonal (the eigenvalues), v holds the eigenvectors as columns. */
static void jacobi3(double a[3][3], double v[3][3]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) v[i][j] = i == j;
  for (int sweep = 0; sweep < 32; ++sweep) {
    double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (off < 1e-30 * (a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2]) || off == 0)
      return;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0) continue;
        double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        double t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1));
        double c = 1 / sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) {
          double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq, a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk, a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq, v[k][q] = s * vkp + c * vkq;
        }
      }
  }
}

mco_result mco_place_qem(const mco_mesh *mesh, const uint32_t *cluster, const double *weight,
                         uint32_t cluster_count, double *position) {
  /* per cluster: A = sum w n n^T, b = sum w (n . x) n, and the mass
     centroid z; the placement x = z + A^+ (b - A z) with the singular
     values below 1e-3 of the largest dropped (docs/method.md section 7) */
  double *q = (double *)mco_calloc_array(9 * (size_t)cluster_count + 1, sizeof(double));
  double *z = (double *)mco_calloc_array(4 * (size_t)cluster_count + 1, sizeof(double));
  double *radius = (double *)mco_calloc_array((size_t)cluster_count + 1, sizeof(double));
  if (!q || !z || !radius) {
    free(q);
    free(z);
    free(radius);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  cluster_centroids(mesh, cluster, weight, cluster_count, NULL, z);
  mco_result r = mco_place_on_surface(mesh, cluster, weight, cluster_count, NULL, position);
  for (uint32_t f = 0; r == MCO_OK && f < mesh->face_count; ++f) {
    uint32_t c = cluster[f];
    if (c == MCO_NONE) continue;
    const uint32_t *t = mesh->indices + 3 * (size_t)f;
    const double *a = mesh->positions + 3 * (size_t)t[0], *b = mesh->positions + 3 * (size_t)t[1],
                 *d = mesh->positions + 3 * (size_t)t[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
           v[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    double nrm[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                     u[0] * v[1] - u[1] * v[0]};
    double len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    /* how far the cluster reaches from its centroid: for the fallback */
    for (int k = 0; k < 3; ++k) {
      double e = mco_distance2(mesh->positions + 3 * (size_t)t[k], z + 4 * (size_t)c);
      if (e > radius[c]) radius[c] = e;
    }
    if (!(len > 0)) continue;
    for (int k = 0; k < 3; ++k) nrm[k] /= len;
    double area = 0.5 * len, offset = nrm[0] * a[0] + nrm[1] * a[1] + nrm[2] * a[2];
    double *qc = q + 9 * (size_t)c;
    qc[0] += area * nrm[0] * nrm[0], qc[1] += area * nrm[0] * nrm[1],
        qc[2] += area * nrm[0] * nrm[2];
    qc[3] += area * nrm[1] * nrm[1], qc[4] += area * nrm[1] * nrm[2],
        qc[5] += area * nrm[2] * nrm[2];
    qc[6] += area * offset * nrm[0], qc[7] += area * offset * nrm[1],
        qc[8] += area * offset * nrm[2];
  }
  for (uint32_t c = 0; r == MCO_OK && c < cluster_count; ++c) {
    const double *qc = q + 9 * (size_t)c, *zc = z + 4 * (size_t)c;
    double A[3][3] = {{qc[0], qc[1], qc[2]}, {qc[1], qc[3], qc[4]}, {qc[2], qc[4], qc[5]}};
    double rhs[3];
    for (int i = 0; i < 3; ++i)
      rhs[i] = qc[6 + i] - (A[i][0] * zc[0] + A[i][1] * zc[1] + A[i][2] * zc[2]);
    double E[3][3], V[3][3];
    memcpy(E, A, sizeof E);
    jacobi3(E, V);
    double largest = fabs(E[0][0]);
    for (int i = 1; i < 3; ++i)
      if (fabs(E[i][i]) > largest) largest = fabs(E[i][i]);
    if (!(largest > 0)) continue;
    double x[3] = {zc[0], zc[1], zc[2]};
    for (int i = 0; i < 3; ++i) {
      double lambda = E[i][i];
      if (fabs(lambda) < 1e-3 * largest) continue;
      double proj = V[0][i] * rhs[0] + V[1][i] * rhs[1] + V[2][i] * rhs[2];
      for (int k = 0; k < 3; ++k) x[k] += V[k][i] * proj / lambda;
    }
    /* within half the cluster's reach of its centroid, else the constrained centroid stays */
    if (mco_distance2(x, zc) <= 0.25 * radius[c]) memcpy(position + 3 * (size_t)c, x, sizeof x);
  }
  free(q);
  free(z);
  free(radius);
  return r;
}

mco_result mco_relax_on_clusters(const mco_mesh *mesh, const mco_topology *t,
                                 const uint32_t *cluster, uint32_t cluster_count,
                                 const uint32_t *triangles, uint32_t triangle_count,
                                 uint32_t rounds, double *position) {
  const uint32_t F = mesh->face_count, n = cluster_count;
  uint32_t *face_start = (uint32_t *)mco_calloc_array((size_t)n + 2, sizeof(uint32_t));
  uint32_t *faces = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  uint32_t *nb_start = (uint32_t *)mco_calloc_array((size_t)n + 2, sizeof(uint32_t));
  uint32_t *nb = (uint32_t *)mco_alloc_array(6 * (size_t)triangle_count + 1, sizeof(uint32_t));
  uint8_t *fixed = (uint8_t *)mco_calloc_array((size_t)n + 1, 1);
  double *next = (double *)mco_alloc_array(3 * (size_t)n + 1, sizeof(double));
  mco_result r =
      face_start && faces && nb_start && nb && fixed && next ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    mco_group_items(cluster, F, n, face_start, faces);
    mark_boundary_clusters(mesh, t, cluster, fixed);
    /* neighbours: both other corners of every triangle (repeats weigh an
       edge twice, as its two triangles do) */
    for (uint32_t i = 0; i < triangle_count; ++i)
      for (int k = 0; k < 3; ++k) nb_start[triangles[3 * (size_t)i + k] + 1] += 2;
    for (uint32_t c = 0; c < n; ++c) nb_start[c + 1] += nb_start[c];
    for (uint32_t i = 0; i < triangle_count; ++i)
      for (int k = 0; k < 3; ++k) {
        uint32_t c = triangles[3 * (size_t)i + k];
        nb[nb_start[c]++] = triangles[3 * (size_t)i + (k + 1) % 3];
        nb[nb_start[c]++] = triangles[3 * (size_t)i + (k + 2) % 3];
      }
    for (uint32_t c = n; c > 0; --c) nb_start[c] = nb_start[c - 1];
    nb_start[0] = 0;
  }
  for (uint32_t round = 0; r == MCO_OK && round < rounds; ++round) {
    for (uint32_t c = 0; c < n; ++c) {
      double *p = next + 3 * (size_t)c;
      memcpy(p, position + 3 * (size_t)c, 3 * sizeof(double));
      uint32_t b = nb_start[c], e = nb_start[c + 1];
      if (fixed[c] || b == e) continue;
      double avg[3] = {0, 0, 0};
      for (uint32_t i = b; i < e; ++i)
        for (int k = 0; k < 3; ++k) avg[k] += position[3 * (size_t)nb[i] + k];
      double target[3];
      for (int k = 0; k < 3; ++k) target[k] = p[k] + 0.25 * (avg[k] / (e - b) - p[k]);
      double best = INFINITY;
      for (uint32_t i = face_start[c]; i < face_start[c + 1]; ++i) {
        const uint32_t *v = mesh->indices + 3 * (size_t)faces[i];
        double q[3];
        double d = mco_triangle_closest(target, mesh->positions + 3 * (size_t)v[0],
                                        mesh->positions + 3 * (size_t)v[1],
                                        mesh->positions + 3 * (size_t)v[2], q);
        if (d < best) best = d, memcpy(p, q, sizeof q);
      }
    }
    memcpy(position, next, 3 * sizeof(double) * n);
  }
  free(face_start);
  free(faces);
  free(nb_start);
  free(nb);
  free(fixed);
  free(next);
  return r;
}

mco_result mco_mesh_positions_apart(mco_mesh *mesh) {
  const uint32_t n = mesh->vertex_count, T = mesh->face_count;
  placed *order = (placed *)mco_alloc_array((size_t)n + 1, sizeof(placed));
  double *mean = (double *)mco_calloc_array(4 * (size_t)n + 1, sizeof(double));
  if (!order || !mean) {
    free(order);
    free(mean);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  double *P = mesh->positions;
  /* each vertex's neighbours' mean (both other corners of its triangles) */
  for (uint32_t t = 0; t < T; ++t)
    for (int k = 0; k < 3; ++k) {
      uint32_t v = mesh->indices[3 * (size_t)t + k];
      for (int j = 1; j < 3; ++j) {
        const double *q = P + 3 * (size_t)mesh->indices[3 * (size_t)t + (k + j) % 3];
        for (int c = 0; c < 3; ++c) mean[4 * (size_t)v + c] += q[c];
        mean[4 * (size_t)v + 3] += 1;
      }
    }
  for (int round = 0; round < 16; ++round) {
    for (uint32_t v = 0; v < n; ++v) {
      memcpy(order[v].p, P + 3 * (size_t)v, sizeof order[v].p);
      order[v].cluster = v;
    }
    qsort(order, n, sizeof *order, compare_placed);
    uint32_t moved = 0;
    for (uint32_t i = 1; i < n; ++i) {
      uint32_t v = order[i].cluster;
      double *p = P + 3 * (size_t)v;
      const double *q = order[i - 1].p, *m = mean + 4 * (size_t)v;
      if (p[0] != q[0] || p[1] != q[1] || p[2] != q[2] || !(m[3] > 0)) continue;
      /* a tenth of the way towards its neighbours' mean (halved each round
         it stays on another vertex) */
      double share = 0.1 / (double)(1u << (round < 8 ? 0 : round - 8));
      for (int c = 0; c < 3; ++c) p[c] += share * (m[c] / m[3] - p[c]);
      ++moved;
    }
    if (!moved) break;
  }
  free(order);
  free(mean);
  return MCO_OK;
}
