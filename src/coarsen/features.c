/*
 * Sharp edges and corners of the input (--sharp DEG, docs/method.md
 * section 7), found on the working mesh:
 * - an interior edge is a candidate where its two faces' normals differ by
 *   more than DEG (both faces with a normal to trust: not a speck, not a
 *   small sliver);
 * - it stays sharp at the output's scale: the area-weighted normals of the
 *   faces within `scale` of its midpoint, split by the side of the edge
 *   they lie on, still differ by more than DEG (a scan's noise does not);
 * - sharp edges joined at their vertices form networks; a network shorter
 *   than `min_length` in all is dropped (a scratch, a bevel finer than the
 *   coarse mesh can show);
 * - a corner is a vertex where three or more sharp edges meet, or where a
 *   chain (between such vertices) turns by more than CORNER_TURN_DEGREES
 *   between the points a `window` before and after it (the vertex that turns
 *   most in each stretch), so that a rounded bend gets one too.
 * Then, for a clustering, the sharp edges inside each cluster (both faces
 * in it), the one cluster that owns each corner, and where a cluster's
 * vertex goes on them: its corner, else the nearest point of its sharp
 * edges; a cluster whose sharp edges form two pieces or more stays off
 * them. And for the pipeline, the working mesh's sharp edges at the scale
 * of its clusters, dropped where a component is too coarse for them, with
 * their penalty in the minimisation's energy (section 5).
 */
#include "coarsen/stages.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void mco_features_free(mco_features *f) {
  free(f->sharp);
  free(f->corner);
  memset(f, 0, sizeof *f);
}

static double edge_length(const mco_mesh *m, uint32_t a, uint32_t b) {
  return sqrt(mco_distance2(m->positions + 3 * (size_t)a, m->positions + 3 * (size_t)b));
}

/* Corners along one chain of vertices seq[0 .. count): where the chain
   turns by more than the threshold (cosine) between the points a `window`
   of length before and after (or its ends), the vertex that turns most
   within a window of each other; marked where it lies in seq[mark_begin ..
   mark_end). s: scratch, count values. */
static void chain_corners(const mco_mesh *m, const uint32_t *seq, uint32_t count, double window,
                          double cosine, double *s, uint32_t mark_begin, uint32_t mark_end,
                          uint8_t *corner) {
  s[0] = 0;
  for (uint32_t i = 1; i < count; ++i) s[i] = s[i - 1] + edge_length(m, seq[i - 1], seq[i]);
  uint32_t best = MCO_NONE;
  double best_turn = 2;
  for (uint32_t i = 1, back = 0, ahead = 1; i + 1 < count; ++i) {
    while (back + 1 < i && s[i] - s[back + 1] >= window) ++back;
    if (ahead <= i) ahead = i + 1;
    while (ahead + 1 < count && s[ahead] - s[i] < window) ++ahead;
    const double *p = m->positions + 3 * (size_t)seq[i], *x = m->positions + 3 * (size_t)seq[back],
                 *y = m->positions + 3 * (size_t)seq[ahead];
    double u[3] = {p[0] - x[0], p[1] - x[1], p[2] - x[2]},
           w[3] = {y[0] - p[0], y[1] - p[1], y[2] - p[2]};
    double uu = mco_dot3(u, u), ww = mco_dot3(w, w);
    double turn = uu > 0 && ww > 0 ? mco_dot3(u, w) / sqrt(uu * ww) : 1; /* its cosine */
    /* a run of turning vertices ends where one turns less or a window passed */
    if (best != MCO_NONE && (turn >= cosine || s[i] - s[best] >= window)) {
      if (best >= mark_begin && best < mark_end) corner[seq[best]] = 1;
      best = MCO_NONE, best_turn = 2;
    }
    if (turn < cosine && turn < best_turn) best = i, best_turn = turn;
  }
  if (best != MCO_NONE && best >= mark_begin && best < mark_end) corner[seq[best]] = 1;
}

/* The corners of the chain in g->seq, `edges` long: an open one as it is;
   a closed one (back at its first vertex) three times round, the corners
   of the middle round only, so that every vertex of it, the first too, is
   looked at with a whole window on either side. */
static void corners_of_chain(const mco_mesh *m, uint32_t *seq, uint32_t edges, double window,
                             double cosine, double *s, uint8_t *corner) {
  if (seq[edges] != seq[0]) {
    chain_corners(m, seq, edges + 1, window, cosine, s, 0, edges + 1, corner);
    return;
  }
  for (uint32_t j = edges + 1; j <= 3 * edges; ++j) seq[j] = seq[j % edges];
  chain_corners(m, seq, 3 * edges + 1, window, cosine, s, edges, 2 * edges, corner);
}

/* The area-weighted normals n1, n2 of the faces within `scale` of the
   midpoint c of half-edge h (reached from its face over edges, at most
   FLOOD_FACES of them), split by the side of the edge their centroid lies
   on: the sign of (x - c) . (d1 - d2), d1 and d2 the directions from the
   edge into its two faces, square to it. stamp, queue: scratch (stamp per
   face, set to `mark` where reached). */
enum { FLOOD_FACES = 4096 };
static void side_normals(const mco_mesh *m, const mco_topology *t, uint32_t h, double scale,
                         uint32_t *stamp, uint32_t mark, uint32_t *queue, double *n1, double *n2) {
  const uint32_t *v = m->indices + h - h % 3;
  uint32_t g = t->opposite[h];
  const double *a = m->positions + 3 * (size_t)v[h % 3],
               *b = m->positions + 3 * (size_t)v[(h + 1) % 3];
  double c[3], e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, split[3] = {0, 0, 0};
  double ee = mco_dot3(e, e);
  for (int k = 0; k < 3; ++k) c[k] = 0.5 * (a[k] + b[k]), n1[k] = n2[k] = 0;
  for (int side = 0; side < 2; ++side) {
    uint32_t f = side ? g / 3 : h / 3;
    double x[3];
    mco_face_centroid(m, f, x);
    double d[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
    double along = ee > 0 ? mco_dot3(d, e) / ee : 0;
    for (int k = 0; k < 3; ++k) d[k] -= along * e[k];
    double dd = sqrt(mco_dot3(d, d));
    for (int k = 0; k < 3; ++k) split[k] += (side ? -1 : 1) * (dd > 0 ? d[k] / dd : 0);
  }
  uint32_t head = 0, tail = 0;
  queue[tail++] = h / 3;
  stamp[h / 3] = mark;
  while (head < tail) {
    uint32_t f = queue[head++];
    const uint32_t *w = m->indices + 3 * (size_t)f;
    double n[3], x[3];
    mco_triangle_normal(m->positions + 3 * (size_t)w[0], m->positions + 3 * (size_t)w[1],
                        m->positions + 3 * (size_t)w[2], n);
    mco_face_centroid(m, f, x);
    double d[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
    double *into = mco_dot3(d, split) > 0 ? n1 : n2;
    for (int k = 0; k < 3; ++k) into[k] += n[k];
    for (uint32_t j = 0; j < 3; ++j) {
      uint32_t o = t->opposite[3 * (size_t)f + j];
      if (o == MCO_NONE || stamp[o / 3] == mark || tail == FLOOD_FACES) continue;
      mco_face_centroid(m, o / 3, x);
      double u[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
      if (mco_dot3(u, u) > scale * scale && o / 3 != g / 3) continue;
      stamp[o / 3] = mark;
      queue[tail++] = o / 3;
    }
  }
}

/* Marks 2 (in sharp) the candidates (marked 1) whose sides' normals at
   `scale` differ by no more than the threshold. */
static mco_result keep_at_scale(const mco_mesh *m, const mco_topology *t, double cosine,
                                double scale, uint8_t *sharp) {
  const uint32_t F = m->face_count;
  uint32_t *stamp = (uint32_t *)mco_calloc_array((size_t)F + 1, sizeof(uint32_t));
  uint32_t *queue = (uint32_t *)mco_alloc_array(FLOOD_FACES + 1, sizeof(uint32_t));
  if (!stamp || !queue) {
    free(stamp);
    free(queue);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  uint32_t mark = 0;
  for (uint32_t h = 0; h < 3 * F; ++h) {
    uint32_t g = t->opposite[h];
    if (g == MCO_NONE || g < h || !sharp[h]) continue;
    double n1[3], n2[3];
    side_normals(m, t, h, scale, stamp, ++mark, queue, n1, n2);
    double l1 = mco_dot3(n1, n1), l2 = mco_dot3(n2, n2);
    if (!(l1 > 0 && l2 > 0 && mco_dot3(n1, n2) < cosine * sqrt(l1 * l2))) sharp[h] = sharp[g] = 2;
  }
  free(stamp);
  free(queue);
  return MCO_OK;
}

/* A chain turning by more than this over a window on either side has a
   corner there. */
static const double CORNER_TURN_DEGREES = 40;

/* Face f has a normal to trust: a hundredth of the mean area at least, and
   Q of a tenth at least unless it is larger than the mean (a CAD part's
   long triangles; a scan's slivers are small). */
static int well_shaped(const mco_mesh *m, uint32_t f, double mean_area) {
  const uint32_t *v = m->indices + 3 * (size_t)f;
  const double *a = m->positions + 3 * (size_t)v[0], *b = m->positions + 3 * (size_t)v[1],
               *c = m->positions + 3 * (size_t)v[2];
  double q, angle;
  mco_triangle_shape(a, b, c, &q, &angle);
  double area = mco_triangle_area(a, b, c);
  return area >= 0.01 * mean_area && (q >= 0.1 || area >= mean_area);
}

/* The candidates (both half-edges of each pair): interior edges whose two
   faces' normals differ by more than the angle of `cosine`, both faces
   having a normal to trust. */
static void mark_candidates(const mco_mesh *surface, const mco_topology *t, double cosine,
                            uint8_t *sharp) {
  const uint32_t F = surface->face_count;
  double mean_area = 0;
  for (uint32_t k = 0; k < F; ++k) {
    const uint32_t *v = surface->indices + 3 * (size_t)k;
    mean_area += mco_triangle_area(surface->positions + 3 * (size_t)v[0],
                                   surface->positions + 3 * (size_t)v[1],
                                   surface->positions + 3 * (size_t)v[2]);
  }
  mean_area = F ? mean_area / F : 0;
  for (uint32_t h = 0; h < 3 * F; ++h) {
    uint32_t g = t->opposite[h];
    if (g == MCO_NONE || g < h) continue;
    const uint32_t *a = surface->indices + 3 * (size_t)(h / 3),
                   *b = surface->indices + 3 * (size_t)(g / 3);
    double n[3], m[3];
    mco_triangle_normal(surface->positions + 3 * (size_t)a[0],
                        surface->positions + 3 * (size_t)a[1],
                        surface->positions + 3 * (size_t)a[2], n);
    mco_triangle_normal(surface->positions + 3 * (size_t)b[0],
                        surface->positions + 3 * (size_t)b[1],
                        surface->positions + 3 * (size_t)b[2], m);
    double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2],
           mm = m[0] * m[0] + m[1] * m[1] + m[2] * m[2];
    if (!(nn > 0) || !(mm > 0)) continue;
    /* (slivers and specks have no normal to trust) */
    if (n[0] * m[0] + n[1] * m[1] + n[2] * m[2] < cosine * sqrt(nn * mm) &&
        well_shaped(surface, h / 3, mean_area) && well_shaped(surface, g / 3, mean_area))
      sharp[h] = sharp[g] = 1;
  }
}

/* The sharp edges at each vertex, and the scratch of the chains along
   them. */
typedef struct sharp_graph {
  uint32_t *start;        /* vertex v's sharp edges (each as its half-edge h < opposite): */
  uint32_t *edges;        /* edges[start[v] .. start[v + 1]) */
  uint8_t *seen;          /* per slot of edges: walked */
  uint32_t *chain, *seq;  /* one chain: its edges, its vertices */
  double *arc;            /* scratch of corners_of_chain */
  uint32_t *network;      /* union-find over the vertices, joined by sharp edges */
  double *network_length; /* per network (its root): the length of its edges */
} sharp_graph;

static void sharp_graph_free(sharp_graph *g) {
  free(g->start);
  free(g->edges);
  free(g->seen);
  free(g->chain);
  free(g->seq);
  free(g->arc);
  free(g->network);
  free(g->network_length);
}

/* g->start counted (its room made by the caller, zeroed), g->edges and the
   networks of the sharp edges (f->sharp's 2, refused at scale, cleared);
   the chains' scratch. */
static mco_result sharp_graph_build(const mco_mesh *surface, const mco_topology *t, uint8_t *sharp,
                                    sharp_graph *g) {
  const uint32_t F = surface->face_count, V = surface->vertex_count;
  uint64_t pairs = 0;
  for (uint32_t h = 0; h < 3 * F; ++h) {
    uint32_t o = t->opposite[h];
    if (sharp[h] == 2) sharp[h] = 0;
    if (o == MCO_NONE || o < h || sharp[h] != 1) continue;
    ++g->start[surface->indices[h] + 1], ++g->start[surface->indices[mco_halfedge_next(h)] + 1];
    ++pairs;
  }
  for (uint32_t v = 0; v < V; ++v) g->start[v + 1] += g->start[v];
  g->edges = (uint32_t *)mco_alloc_array(2 * (size_t)pairs + 1, sizeof(uint32_t));
  uint32_t *fill = (uint32_t *)mco_alloc_array((size_t)V + 1, sizeof(uint32_t));
  g->seen = (uint8_t *)mco_calloc_array(2 * (size_t)pairs + 1, 1);
  g->chain = (uint32_t *)mco_alloc_array((size_t)pairs + 1, sizeof(uint32_t));
  /* room for a closed chain three times round (corners_of_chain) */
  g->seq = (uint32_t *)mco_alloc_array(3 * (size_t)pairs + 2, sizeof(uint32_t));
  g->arc = (double *)mco_alloc_array(3 * (size_t)pairs + 2, sizeof(double));
  g->network = (uint32_t *)mco_alloc_array((size_t)V + 1, sizeof(uint32_t));
  g->network_length = (double *)mco_calloc_array((size_t)V + 1, sizeof(double));
  if (!g->edges || !fill || !g->seen || !g->chain || !g->seq || !g->arc || !g->network ||
      !g->network_length) {
    free(fill);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t v = 0; v < V; ++v) g->network[v] = v;
  for (uint32_t h = 0; h < 3 * F; ++h)
    if (sharp[h] && t->opposite[h] > h)
      mco_uf_union(g->network, surface->indices[h], surface->indices[mco_halfedge_next(h)]);
  for (uint32_t h = 0; h < 3 * F; ++h)
    if (sharp[h] && t->opposite[h] > h)
      g->network_length[mco_uf_find(g->network, surface->indices[h])] +=
          mco_halfedge_length(surface, h);
  memcpy(fill, g->start, sizeof(uint32_t) * V);
  for (uint32_t h = 0; h < 3 * F; ++h)
    if (sharp[h] && t->opposite[h] > h) {
      g->edges[fill[surface->indices[h]]++] = h;
      g->edges[fill[surface->indices[mco_halfedge_next(h)]]++] = h;
    }
  free(fill);
  return MCO_OK;
}

/* The chain that leaves vertex v by the sharp edge in slot i, along
   vertices where two sharp edges meet, into g->chain (its edges) and
   g->seq (its vertices, one more); returns its edge count. */
static uint32_t walk_chain(const mco_mesh *surface, sharp_graph *g, uint32_t v, uint32_t i) {
  const uint32_t *start = g->start, *edges = g->edges;
  uint32_t count = 0, at = v, slot = i;
  g->seq[0] = v;
  for (;;) {
    uint32_t h = edges[slot];
    uint32_t a = surface->indices[h], b = surface->indices[mco_halfedge_next(h)];
    uint32_t other = a == at ? b : a;
    g->seen[slot] = 1;
    /* the same edge in the other vertex's list */
    for (uint32_t j = start[other]; j < start[other + 1]; ++j)
      if (edges[j] == h) g->seen[j] = 1;
    g->chain[count++] = h;
    g->seq[count] = other;
    at = other;
    if (start[at + 1] - start[at] != 2) break;
    uint32_t next = MCO_NONE;
    for (uint32_t j = start[at]; j < start[at + 1]; ++j)
      if (!g->seen[j]) next = j;
    if (next == MCO_NONE) break; /* a loop closed */
    slot = next;
  }
  return count;
}

mco_result mco_features_find(const mco_mesh *surface, const mco_topology *t, double angle_degrees,
                             double min_length, double window, double scale, mco_features *f) {
  memset(f, 0, sizeof *f);
  const uint32_t F = surface->face_count, V = surface->vertex_count;
  const double cosine = cos(angle_degrees * MCO_PI / 180);
  const double turn_cosine = cos(CORNER_TURN_DEGREES * MCO_PI / 180);
  sharp_graph g;
  memset(&g, 0, sizeof g);
  f->sharp = (uint8_t *)mco_calloc_array(3 * (size_t)F + 1, 1);
  f->corner = (uint8_t *)mco_calloc_array((size_t)V + 1, 1);
  g.start = (uint32_t *)mco_calloc_array((size_t)V + 2, sizeof(uint32_t));
  mco_result r = f->sharp && f->corner && g.start ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) mark_candidates(surface, t, cosine, f->sharp);
  /* at the scale of the output: the normals of each side, over the faces
     within `scale`, still differ by more than the threshold (a scan's
     noise: they do not) */
  if (r == MCO_OK && scale > 0) r = keep_at_scale(surface, t, cosine, scale, f->sharp);
  if (r == MCO_OK) r = sharp_graph_build(surface, t, f->sharp, &g);
  /* chains: from each vertex where other than two meet (then the loops
     left), along vertices where two do; those of a network shorter than
     min_length dropped, the others' corners marked */
  for (int loops = 0; r == MCO_OK && loops < 2; ++loops)
    for (uint32_t v = 0; v < V; ++v) {
      uint32_t degree = g.start[v + 1] - g.start[v];
      if (!degree || (degree == 2) != loops) continue;
      for (uint32_t i = g.start[v]; i < g.start[v + 1]; ++i) {
        if (g.seen[i]) continue;
        uint32_t count = walk_chain(surface, &g, v, i);
        if (g.network_length[mco_uf_find(g.network, v)] < min_length)
          for (uint32_t k = 0; k < count; ++k)
            f->sharp[g.chain[k]] = f->sharp[t->opposite[g.chain[k]]] = 0;
        else
          corners_of_chain(surface, g.seq, count, window, turn_cosine, g.arc, f->corner);
      }
    }
  /* corners also where three or more kept edges meet (a chain that ends,
     where a crease fades out, has none) */
  for (uint32_t v = 0; r == MCO_OK && v < V; ++v) {
    uint32_t kept = 0;
    for (uint32_t i = g.start[v]; i < g.start[v + 1]; ++i) kept += f->sharp[g.edges[i]];
    if (kept > 2) f->corner[v] = 1;
  }
  for (uint32_t v = 0; r == MCO_OK && v < V; ++v) f->corners += f->corner[v];
  for (uint32_t h = 0; r == MCO_OK && h < 3 * F; ++h)
    f->sharp_edges += f->sharp[h] && t->opposite[h] > h;
  sharp_graph_free(&g);
  if (r != MCO_OK) mco_features_free(f);
  return r;
}

/* Clusters with more sharp edges inside them than this count as mixed. */
enum { MAX_PIECE_SEGMENTS = 1024 };

mco_result mco_feature_segments(const mco_mesh *surface, const mco_topology *t,
                                const mco_features *features, const uint32_t *cluster,
                                uint32_t cluster_count, mco_feature_segments_of *out) {
  memset(out, 0, sizeof *out);
  const uint32_t F = surface->face_count, V = surface->vertex_count;
  out->start = (uint32_t *)mco_calloc_array((size_t)cluster_count + 2, sizeof(uint32_t));
  out->corner_owner = (uint32_t *)mco_alloc_array((size_t)V + 1, sizeof(uint32_t));
  if (!out->start || !out->corner_owner) {
    mco_feature_segments_free(out);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  /* each corner goes to the cluster of its first face in its fan that holds
     one of the corner's sharp edges inside it */
  for (uint32_t v = 0; v < V; ++v) out->corner_owner[v] = MCO_NONE;
  size_t count = 0;
  for (size_t h = 0; h < 3 * (size_t)F; ++h) {
    uint32_t o = t->opposite[h];
    if (!features->sharp[h] || o == MCO_NONE || o < h) continue;
    uint32_t c = cluster[h / 3];
    if (c >= cluster_count || cluster[o / 3] != c) continue;
    out->start[c + 1]++;
    ++count;
    const uint32_t *tri = surface->indices + h - h % 3;
    uint32_t ends[2] = {tri[h % 3], tri[(h + 1) % 3]};
    for (int k = 0; k < 2; ++k)
      if (features->corner[ends[k]] && out->corner_owner[ends[k]] == MCO_NONE)
        out->corner_owner[ends[k]] = c;
  }
  for (uint32_t c = 0; c < cluster_count; ++c) out->start[c + 1] += out->start[c];
  out->half_edges = (uint32_t *)mco_alloc_array(count + 1, sizeof(uint32_t));
  uint32_t *fill = (uint32_t *)mco_alloc_array((size_t)cluster_count + 1, sizeof(uint32_t));
  if (!out->half_edges || !fill) {
    free(fill);
    mco_feature_segments_free(out);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  memcpy(fill, out->start, sizeof(uint32_t) * cluster_count);
  for (size_t h = 0; h < 3 * (size_t)F; ++h) {
    uint32_t o = t->opposite[h];
    if (!features->sharp[h] || o == MCO_NONE || o < h) continue;
    uint32_t c = cluster[h / 3];
    if (c < cluster_count && cluster[o / 3] == c) out->half_edges[fill[c]++] = (uint32_t)h;
  }
  free(fill);
  /* a cluster whose sharp edges form two pieces or more (two creases, or
     one it crosses twice) cannot follow them with one vertex */
  out->mixed = (uint8_t *)mco_calloc_array((size_t)cluster_count + 1, 1);
  uint32_t *ends =
      (uint32_t *)mco_alloc_array(3 * (size_t)MAX_PIECE_SEGMENTS + 1, sizeof(uint32_t));
  uint32_t *piece_roots = ends ? ends + 2 * MAX_PIECE_SEGMENTS : NULL;
  if (!out->mixed || !ends) {
    free(ends);
    mco_feature_segments_free(out);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t c = 0; c < cluster_count; ++c) {
    uint32_t b = out->start[c], k = out->start[c + 1] - b;
    if (k > MAX_PIECE_SEGMENTS) {
      out->mixed[c] = 1;
      continue;
    }
    /* union-find over the segments, joined where they share an end */
    for (uint32_t i = 0; i < k; ++i) {
      uint32_t h = out->half_edges[b + i];
      const uint32_t *tri = surface->indices + h - h % 3;
      ends[2 * i] = tri[h % 3], ends[2 * i + 1] = tri[(h + 1) % 3];
    }
    uint32_t pieces = k;
    uint32_t *root = piece_roots;
    for (uint32_t i = 0; i < k; ++i) root[i] = i;
    for (uint32_t i = 0; i < k; ++i)
      for (uint32_t j = i + 1; j < k; ++j) {
        if (ends[2 * i] != ends[2 * j] && ends[2 * i] != ends[2 * j + 1] &&
            ends[2 * i + 1] != ends[2 * j] && ends[2 * i + 1] != ends[2 * j + 1])
          continue;
        uint32_t x = i, y = j;
        while (root[x] != x) x = root[x];
        while (root[y] != y) y = root[y];
        if (x != y) root[x > y ? x : y] = x < y ? x : y, --pieces;
      }
    out->mixed[c] = pieces > 1;
  }
  free(ends);
  return MCO_OK;
}

void mco_feature_segments_free(mco_feature_segments_of *s) {
  free(s->mixed);
  free(s->start);
  free(s->half_edges);
  free(s->corner_owner);
  memset(s, 0, sizeof *s);
}

int mco_feature_point(const mco_mesh *surface, const mco_features *features,
                      const mco_feature_segments_of *s, uint32_t c, const double *p, double *q) {
  int kind = 0;
  double best = INFINITY, best_corner = INFINITY;
  if (s->mixed[c]) return 0;
  for (uint32_t i = s->start[c]; i < s->start[c + 1]; ++i) {
    uint32_t h = s->half_edges[i];
    const uint32_t *tri = surface->indices + h - h % 3;
    uint32_t ends[2] = {tri[h % 3], tri[(h + 1) % 3]};
    for (int k = 0; k < 2; ++k) {
      uint32_t v = ends[k];
      if (!features->corner[v] || s->corner_owner[v] != c) continue;
      const double *x = surface->positions + 3 * (size_t)v;
      double e = (x[0] - p[0]) * (x[0] - p[0]) + (x[1] - p[1]) * (x[1] - p[1]) +
                 (x[2] - p[2]) * (x[2] - p[2]);
      if (e < best_corner) best_corner = e, memcpy(q, x, 3 * sizeof(double)), kind = 2;
    }
  }
  if (kind == 2) return 2;
  for (uint32_t i = s->start[c]; i < s->start[c + 1]; ++i) {
    uint32_t h = s->half_edges[i];
    const uint32_t *tri = surface->indices + h - h % 3;
    const double *a = surface->positions + 3 * (size_t)tri[h % 3],
                 *b = surface->positions + 3 * (size_t)tri[(h + 1) % 3];
    double x[3], e = mco_segment_closest(p, a, b, x);
    /* short of a corner another cluster holds */
    uint32_t va = tri[h % 3], vb = tri[(h + 1) % 3];
    int at_a = features->corner[va] && s->corner_owner[va] != c,
        at_b = features->corner[vb] && s->corner_owner[vb] != c;
    if ((at_a || at_b) &&
        (x[0] == (at_a ? a : b)[0] && x[1] == (at_a ? a : b)[1] && x[2] == (at_a ? a : b)[2]))
      for (int k = 0; k < 3; ++k) x[k] = 0.5 * (a[k] + b[k]);
    if (e < best) best = e, memcpy(q, x, sizeof x), kind = 1;
  }
  return kind;
}

/* ---- the sharp edges of the working mesh, for its clusters ---- */

/* A component whose sharp edges, in cluster diameters, come to more than
   UNRESOLVED_FEATURES per cluster is too coarse for its vertices to follow
   them (they would need most of its vertices): its sharp edges are
   dropped. area: per component. */
static const double UNRESOLVED_FEATURES = 0.4;
static mco_result drop_unresolved_features(const mco_work *w, mco_features *f, const double *area) {
  const mco_mesh *m = &w->mesh;
  uint32_t C = w->topo.component_count;
  double *length = (double *)mco_calloc_array((size_t)C + 1, sizeof(double));
  if (!length) return MCO_ERROR_OUT_OF_MEMORY;
  for (size_t h = 0; h < 3 * (size_t)m->face_count; ++h) {
    uint32_t o = w->topo.opposite[h];
    if (!f->sharp[h] || o == MCO_NONE || o < h) continue;
    length[w->topo.face_component[h / 3]] += mco_halfedge_length(m, h);
  }
  for (uint32_t c = 0; c < C; ++c) {
    uint32_t b = w->budget[c];
    double diameter = mco_cluster_diameter(area[c], b);
    length[c] = b && length[c] > UNRESOLVED_FEATURES * b * diameter ? -1 : 0; /* -1: drop */
  }
  f->sharp_edges = 0;
  for (size_t h = 0; h < 3 * (size_t)m->face_count; ++h) {
    if (!f->sharp[h]) continue;
    if (length[w->topo.face_component[h / 3]] < 0)
      f->sharp[h] = 0;
    else if (w->topo.opposite[h] > h)
      f->sharp_edges++;
  }
  f->corners = 0;
  for (uint32_t f0 = 0; f0 < m->face_count; ++f0)
    if (length[w->topo.face_component[f0]] < 0)
      for (int k = 0; k < 3; ++k) f->corner[m->indices[3 * (size_t)f0 + (size_t)k]] = 0;
  for (uint32_t v = 0; v < m->vertex_count; ++v) f->corners += f->corner[v];
  free(length);
  return MCO_OK;
}

/* The penalty of a sharp edge between two clusters per unit of length:
   SHARP_PENALTY times a cluster's energy (the normalised second moment of a
   hexagon, 0.0802, times its weight and area) over its diameter (docs/method.md
   section 5, "Sharp edges in the energy"). Networks of sharp edges shorter
   than SHARP_NETWORK cluster diameters are dropped; corners are looked for
   over SHARP_WINDOW of one on either side, and edges kept where they are
   sharp over SHARP_SCALE of one. */
static const double SHARP_PENALTY = 2;
static const double SHARP_NETWORK = 2, SHARP_WINDOW = 0.5, SHARP_SCALE = 0.5;

mco_result mco_features_for_clusters(const mco_work *w, uint32_t n, double angle_degrees,
                                     mco_features *features, double **penalty, uint32_t **list,
                                     uint32_t *count) {
  uint32_t C = w->topo.component_count;
  double *area = (double *)mco_calloc_array(2 * (size_t)C + 1, sizeof(double)), *mass = area + C;
  double *sharp_penalty = *penalty = (double *)mco_calloc_array((size_t)C + 1, sizeof(double));
  *count = 0;
  if (!area || !sharp_penalty) {
    free(area);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  double total = 0;
  for (uint32_t f = 0; f < w->mesh.face_count; ++f) {
    const uint32_t *t = w->mesh.indices + 3 * (size_t)f;
    double a = mco_triangle_area(w->mesh.positions + 3 * (size_t)t[0],
                                 w->mesh.positions + 3 * (size_t)t[1],
                                 w->mesh.positions + 3 * (size_t)t[2]);
    area[w->topo.face_component[f]] += a;
    mass[w->topo.face_component[f]] += w->weight[f];
    total += a;
  }
  for (uint32_t c = 0; c < C; ++c) {
    uint32_t b = w->budget[c];
    double a = b ? area[c] / b : 0;
    sharp_penalty[c] = b ? SHARP_PENALTY * 0.0802 * (mass[c] / b) * sqrt(a) : 0;
  }
  double diameter = mco_cluster_diameter(total, n);
  mco_result r = mco_features_find(&w->mesh, &w->topo, angle_degrees, SHARP_NETWORK * diameter,
                                   SHARP_WINDOW * diameter, SHARP_SCALE * diameter, features);
  if (r == MCO_OK) r = drop_unresolved_features(w, features, area);
  free(area);
  if (r == MCO_OK && features->sharp_edges) {
    uint32_t *sharp_list = *list =
        (uint32_t *)mco_alloc_array(features->sharp_edges + 1, sizeof(uint32_t));
    if (!sharp_list) return MCO_ERROR_OUT_OF_MEMORY;
    uint32_t listed = 0;
    for (size_t h = 0; h < 3 * (size_t)w->mesh.face_count; ++h)
      if (features->sharp[h] && w->topo.opposite[h] != MCO_NONE && w->topo.opposite[h] > h)
        sharp_list[listed++] = (uint32_t)h;
    *count = listed;
  }
  return r;
}
