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
 * Where it is not manifold, the repairs (repair.c) split the clusters at
 * fault (split.c) and collapse.c brings the count back to n. Between the
 * repairs' rounds a cache keeps each vertex's triangle and the contacts (a
 * pair table), so that a build walks only the vertices around faces whose
 * cluster changed and gives the triangles a build from nothing gives.
 */
#include "coarsen/coarsen.h"

#include <stdlib.h>
#include <string.h>

/* the smallest angle of a triangle, as the largest cosine (lower is better) */
static double worst_cos(const double *P, uint32_t a, uint32_t b, uint32_t c) {
  const double *pa = P + 3 * (size_t)a, *pb = P + 3 * (size_t)b, *pc = P + 3 * (size_t)c;
  double x = mco_corner_cosine(pa, pb, pc), y = mco_corner_cosine(pb, pc, pa),
         z = mco_corner_cosine(pc, pa, pb);
  return x > y ? (x > z ? x : z) : (y > z ? y : z);
}

enum { MAX_POLYGON = 64 };

/* Adds pair a b to `pairs` (the contacts: delta to its count); 0 out of
   memory. */
static int pair_add(mco_pair_table *pairs, uint32_t a, uint32_t b, int delta) {
  return mco_pair_add(pairs, mco_pair_key(a, b), 0, delta);
}

/* The dual's edges so far: contacts (two clusters sharing an edge) and
   the diagonals of the polygons triangulated before. */
typedef struct dual_edges {
  const mco_pair_table *contacts; /* with the edges' count */
  mco_pair_table *diagonals;      /* no counts */
} dual_edges;

static int edge_known(const dual_edges *e, uint32_t a, uint32_t b) {
  uint64_t key = mco_pair_key(a, b);
  const uint32_t *edges = mco_pair_find(e->contacts, key);
  return (edges && *edges > 0) || mco_pair_has(e->diagonals, key);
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
    if ((k - i >= 2 && !pair_add(edges->diagonals, p[i], p[k], 1)) ||
        (j - k >= 2 && !pair_add(edges->diagonals, p[k], p[j], 1)))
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
    if (j - i >= 1 && !pair_add(edges->diagonals, p[i], p[j], 1)) return 0;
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
  mco_pair_table contacts; /* every two clusters sharing an edge, with the edges' count */
  uint32_t *fan;           /* scratch: one vertex's clusters */
  uint8_t *seen;           /* scratch per cluster, zero between calls */
  uint32_t clusters;       /* the clusters at the last build */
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
  mco_pair_table_free(&c->contacts);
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
                           uint32_t f, mco_pair_table *contacts) {
  uint32_t p = previous[f], q = cluster[f];
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = t->opposite[3 * (size_t)f + j];
    if (o == MCO_NONE) continue;
    uint32_t g = o / 3, y = g < f ? cluster[g] : previous[g];
    if (y == MCO_NONE) continue;
    if (p != MCO_NONE && y != p && !pair_add(contacts, p, y, -1)) return 0;
    if (q != MCO_NONE && y != q && !pair_add(contacts, q, y, 1)) return 0;
  }
  return 1;
}

static int polygon_add(mco_dual_cache *c, uint32_t v) {
  if (!mco_vec_u32_grow(&c->polygons, 1)) return 0;
  c->polygons.data[c->polygons.size++] = v;
  return 1;
}

/* An empty table of contacts sized for `clusters`; 0 out of memory. */
static int contacts_init(mco_pair_table *contacts, uint32_t clusters) {
  size_t slots = 8 * (size_t)clusters;
  return mco_pair_table_init(contacts, 1, slots > 1024 ? slots : 1024);
}

/* c->seen with room for `clusters`, all zero; 0 out of memory. */
static int seen_reserve(mco_dual_cache *c, uint32_t clusters) {
  uint8_t *s = (uint8_t *)mco_realloc_array(c->seen, (size_t)clusters + 1, 1);
  if (!s) return 0;
  c->seen = s;
  memset(c->seen, 0, (size_t)clusters + 1);
  return 1;
}

/* The polygons (those added since the first `before` unsorted) still
   polygons, ascending, once each. */
static void polygons_tidy(mco_dual_cache *c, size_t before) {
  if (c->polygons.size > before)
    qsort(c->polygons.data, c->polygons.size, sizeof(uint32_t), mco_compare_u32);
  size_t kept = 0;
  for (size_t i = 0; i < c->polygons.size; ++i) {
    uint32_t v = c->polygons.data[i];
    if (c->kind[v] != VERTEX_POLYGON || (kept && c->polygons.data[kept - 1] == v)) continue;
    c->polygons.data[kept++] = v;
  }
  c->polygons.size = kept;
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
    mco_pair_table_free(&c->contacts);
    free(c->fan);
    uint32_t longest = 0;
    for (uint32_t v = 0; v < V; ++v)
      if (t->fan_offsets[v + 1] - t->fan_offsets[v] > longest)
        longest = t->fan_offsets[v + 1] - t->fan_offsets[v];
    c->kind = (uint8_t *)mco_calloc_array((size_t)V + 1, 1);
    c->triangle = (uint32_t *)mco_alloc_array(3 * (size_t)V + 1, sizeof(uint32_t));
    c->fan = (uint32_t *)mco_alloc_array((size_t)longest + 1, sizeof(uint32_t));
    int have_contacts = contacts_init(&c->contacts, cluster_count);
    c->polygons.size = 0;
    c->built = 0;
    if (!c->kind || !c->triangle || !c->fan || !have_contacts) return MCO_ERROR_OUT_OF_MEMORY;
  }
  if ((full || cluster_count > c->clusters) && !seen_reserve(c, cluster_count))
    return MCO_ERROR_OUT_OF_MEMORY;
  size_t polygons_before = c->polygons.size;
  int became = 0;
  if (full) {
    for (size_t h = 0; h < 3 * (size_t)F; ++h) {
      uint32_t o = t->opposite[h];
      if (o == MCO_NONE || o < h) continue;
      uint32_t a = cluster[h / 3], b = cluster[o / 3];
      if (a == b || a == MCO_NONE || b == MCO_NONE) continue;
      if (!pair_add(&c->contacts, a, b, 1)) return MCO_ERROR_OUT_OF_MEMORY;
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
  polygons_tidy(c, polygons_before);
  c->clusters = cluster_count;
  c->built = 1;
  return MCO_OK;
}

/* The contacts of `from` relabelled by map (each label a to map[a]) into
   a new table: two clusters that merged are no longer in contact, and
   pairs that became one add their edges. */
static int contacts_relabel(const mco_pair_table *from, const uint32_t *map, uint32_t count,
                            mco_pair_table *to) {
  if (!contacts_init(to, count)) return 0;
  for (size_t i = 0; i < from->size; ++i) {
    if (!from->keys[i] || !from->counts[i]) continue;
    uint64_t pair = from->keys[i] - 1;
    uint32_t a = map[mco_pair_low(pair)], b = map[mco_pair_high(pair)];
    if (a != b && !pair_add(to, a, b, (int)from->counts[i])) {
      mco_pair_table_free(to);
      return 0;
    }
  }
  return 1;
}

/* Whether a triangle holds a label that `merged` marks. */
static int holds_merged(const uint32_t *t, const uint8_t *merged) {
  return merged[t[0]] || merged[t[1]] || merged[t[2]];
}

mco_result mco_dual_cache_relabel(mco_dual_cache *c, const mco_mesh *mesh, const mco_topology *t,
                                  const uint32_t *cluster, const uint32_t *map,
                                  uint32_t cluster_count, const uint8_t *merged, uint8_t *dirty) {
  if (!c->built) return MCO_OK;
  c->built = 0; /* until it holds the new labels */
  for (uint32_t a = 0; a < c->clusters; ++a)
    if (map[a] >= cluster_count) return MCO_OK; /* a label dropped: built from nothing next time */
  mco_pair_table contacts;
  if (!contacts_relabel(&c->contacts, map, cluster_count, &contacts))
    return MCO_ERROR_OUT_OF_MEMORY;
  mco_pair_table_free(&c->contacts);
  c->contacts = contacts;
  if (cluster_count > c->clusters && !seen_reserve(c, cluster_count))
    return MCO_ERROR_OUT_OF_MEMORY;
  size_t polygons_before = c->polygons.size;
  int became = 0;
  for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
    if (c->kind[v] != VERTEX_TRIANGLE) continue;
    uint32_t *x = c->triangle + 3 * (size_t)v;
    x[0] = map[x[0]], x[1] = map[x[1]], x[2] = map[x[2]];
    if (holds_merged(x, merged)) mark3(dirty, x);
    if (x[0] != x[1] && x[1] != x[2] && x[2] != x[0]) continue;
    /* two of its clusters merged: walked again */
    vertex_update(t, cluster, cluster_count, v, c, dirty, &became);
    if (became && !polygon_add(c, v)) return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (size_t i = 0; i < polygons_before; ++i)
    vertex_update(t, cluster, cluster_count, c->polygons.data[i], c, dirty, &became);
  mco_vec_u32 *last = &c->last_triangles;
  for (size_t i = 0; i + 3 <= last->size; i += 3) {
    uint32_t *x = last->data + i;
    x[0] = map[x[0]], x[1] = map[x[1]], x[2] = map[x[2]];
    if (holds_merged(x, merged)) mark3(dirty, x);
  }
  polygons_tidy(c, polygons_before);
  for (uint32_t b = 0; dirty && b < cluster_count; ++b) dirty[b] |= merged[b];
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
  mco_pair_table diagonals;
  if (!mco_pair_table_init(&diagonals, 0, 8 * (c->polygons.size + 1)) && r == MCO_OK)
    r = MCO_ERROR_OUT_OF_MEMORY;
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
  mco_pair_table_free(&diagonals);
  if (!cache || r != MCO_OK) {
    if (cache)
      cache->built = 0; /* made again from nothing next time */
    else
      mco_dual_cache_free(c);
  }
  return r;
}
