/*
 * Regions grown inside the mesh by shortest paths over the face centroids
 * (Dijkstra over the dual graph): the repairs' split of a cluster in two
 * connected halves (docs/method.md section 6, "Repairs by splitting", as
 * ACVD splits the clusters of a non-manifold dual), and the scan for
 * handles too thin for the clusters, disks whose front meets itself around
 * a tube (section 2, "Thin handles").
 */
#include "coarsen/moves.h"
#include "coarsen/stages.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- splitting clusters (the local repair of the dual) ---- */

/* The faces of cluster c beside face f (at distance `key` from its seed)
   not settled yet, onto the heap for the half `label`; 0 out of memory. */
static int push_neighbours(const mco_cluster_input *in, const uint32_t *face_cluster,
                           const uint8_t *settled, uint32_t c, uint32_t f, double key,
                           uint32_t label, mco_heap *h) {
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = in->topology->opposite[3 * (size_t)f + j];
    if (o == MCO_NONE || settled[o / 3] || face_cluster[o / 3] != c) continue;
    const double *x = in->centroid + 3 * (size_t)f, *y = in->centroid + 3 * (size_t)(o / 3);
    mco_heap_item next = {key + sqrt(mco_distance2(x, y)), o / 3, label};
    if (!mco_heap_push(h, next)) return 0;
  }
  return 1;
}

mco_result mco_cluster_split(const mco_cluster_input *in, uint32_t *face_cluster,
                             uint32_t cluster_count, const uint8_t *selected, uint32_t *new_count) {
  const uint32_t F = in->face_count;
  uint32_t *offsets = (uint32_t *)mco_calloc_array((size_t)cluster_count + 2, sizeof(uint32_t));
  uint32_t *faces = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  uint8_t *settled = (uint8_t *)mco_calloc_array((size_t)F + 1, 1);
  mco_heap h;
  memset(&h, 0, sizeof h);
  mco_result r = offsets && faces && settled ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  uint32_t count = cluster_count;
  if (r == MCO_OK) {
    /* the faces of each selected cluster, in face order */
    for (uint32_t f = 0; f < F; ++f) {
      uint32_t c = face_cluster[f];
      if (c != MCO_NONE && selected[c]) offsets[c + 1]++;
    }
    for (uint32_t c = 0; c < cluster_count; ++c) offsets[c + 1] += offsets[c];
    for (uint32_t f = 0; f < F; ++f) {
      uint32_t c = face_cluster[f];
      if (c != MCO_NONE && selected[c]) faces[offsets[c]++] = f;
    }
    for (uint32_t c = cluster_count; c > 0; --c) offsets[c] = offsets[c - 1];
    offsets[0] = 0;
  }
  for (uint32_t c = 0; r == MCO_OK && c < cluster_count; ++c) {
    uint32_t begin = offsets[c], end = offsets[c + 1];
    if (!selected[c] || end - begin < 2) continue;
    if (count == MCO_MAX_ELEMENTS) {
      r = MCO_ERROR_TOO_LARGE;
      break;
    }
    /* two seeds far apart: the face farthest from the centroid, and the
       face farthest from that one */
    double z[3] = {0, 0, 0}, total = 0;
    for (uint32_t i = begin; i < end; ++i) {
      const double *x = in->centroid + 3 * (size_t)faces[i];
      double w = in->weight[faces[i]];
      for (int k = 0; k < 3; ++k) z[k] += w * x[k];
      total += w;
    }
    for (int k = 0; k < 3; ++k) z[k] /= total;
    uint32_t a = faces[begin], b = MCO_NONE;
    double da = -1, db = -1;
    for (uint32_t i = begin; i < end; ++i) {
      double d = mco_distance2(in->centroid + 3 * (size_t)faces[i], z);
      if (d > da) a = faces[i], da = d;
    }
    for (uint32_t i = begin; i < end; ++i) {
      if (faces[i] == a) continue;
      double d = mco_distance2(in->centroid + 3 * (size_t)faces[i], in->centroid + 3 * (size_t)a);
      if (d > db) b = faces[i], db = d;
    }
    /* the two halves grown together by shortest paths inside the cluster:
       each face joins the seed it is nearest through the cluster's own
       faces, so both halves are connected; the seeds are settled first, so
       that each half holds its seed even where faces' centroids coincide
       (a path of length 0 from the other seed) */
    uint32_t fresh = count++;
    h.size = 0;
    settled[a] = settled[b] = 1;
    face_cluster[a] = c, face_cluster[b] = fresh;
    if (!push_neighbours(in, face_cluster, settled, c, a, 0.0, c, &h) ||
        !push_neighbours(in, face_cluster, settled, c, b, 0.0, fresh, &h))
      r = MCO_ERROR_OUT_OF_MEMORY;
    while (r == MCO_OK && h.size) {
      mco_heap_item top = mco_heap_pop(&h);
      uint32_t f = top.a;
      if (settled[f]) continue;
      settled[f] = 1;
      face_cluster[f] = top.b;
      if (!push_neighbours(in, face_cluster, settled, c, f, top.key, top.b, &h))
        r = MCO_ERROR_OUT_OF_MEMORY;
    }
    for (uint32_t i = begin; i < end; ++i) settled[faces[i]] = 0;
  }
  free(h.items);
  free(offsets);
  free(faces);
  free(settled);
  *new_count = count;
  return r;
}

/* ---- handles thinner than the clusters, found before clustering ----
   A disk of faces grown from a seed (nearest first, each face joining only
   along one arc of its edges, the disk test of moves.h) cannot take a face
   where its front meets itself around a tube: the face is offered to
   `candidate`, which looks for a ring through it (surgery.c). Seeds are
   spread so that every face lies within half the radius of a disk. */
/* Faces offered per disk of the scan for handles. */
enum { SCAN_CANDIDATES = 4 };

mco_result mco_cluster_scan_handles(const mco_cluster_input *in, const double *area_limit,
                                    int (*candidate)(void *user, uint32_t f, const uint32_t *region,
                                                     uint32_t id),
                                    void *user) {
  const uint32_t F = in->face_count;
  const mco_topology *t = in->topology;
  uint32_t *region = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  uint8_t *covered = (uint8_t *)mco_calloc_array((size_t)F + 1, 1);
  mco_vec_u32 refused;
  memset(&refused, 0, sizeof refused);
  mco_heap h;
  memset(&h, 0, sizeof h);
  mco_result r = region && covered ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) memset(region, 0xff, sizeof(uint32_t) * F);
  uint32_t id = 0;
  for (uint32_t seed = 0; r == MCO_OK && seed < F; ++seed) {
    double limit = area_limit[t->face_component[seed]];
    if (covered[seed] || !(limit > 0)) continue;
    if ((id & 1023) == 1023 && in->cancel && in->cancel(in->cancel_user, (double)seed / F)) {
      r = MCO_ERROR_CANCELLED;
      break;
    }
    double inner = 0.5 * sqrt(limit / MCO_PI), area = 0;
    h.size = refused.size = 0;
    mco_heap_item first = {0.0, seed, 0};
    if (!mco_heap_push(&h, first)) r = MCO_ERROR_OUT_OF_MEMORY;
    while (r == MCO_OK && h.size && area < limit) {
      mco_heap_item item = mco_heap_pop(&h);
      uint32_t f = item.a;
      if (region[f] == id) continue;
      if (f != seed && !mco_meets_along_one_arc(in, region, f, id, 0)) {
        if (!mco_vec_u32_grow(&refused, 1)) r = MCO_ERROR_OUT_OF_MEMORY;
        if (r == MCO_OK) refused.data[refused.size++] = f;
        continue;
      }
      region[f] = id;
      area += in->weight[f];
      if (item.key < inner) covered[f] = 1;
      for (uint32_t j = 0; j < 3 && r == MCO_OK; ++j) {
        uint32_t o = t->opposite[3 * (size_t)f + j];
        if (o == MCO_NONE || region[o / 3] == id) continue;
        mco_heap_item push = {item.key + sqrt(mco_distance2(in->centroid + 3 * (size_t)f,
                                                            in->centroid + 3 * (size_t)(o / 3))),
                              o / 3, 0};
        if (!mco_heap_push(&h, push)) r = MCO_ERROR_OUT_OF_MEMORY;
      }
    }
    /* faces refused and never taken since: where the front met itself
       (the first few: the shortest loops; later ones around the same
       handle would cost a search each for nothing) */
    uint32_t offered = 0;
    for (size_t i = 0; r == MCO_OK && i < refused.size && offered < SCAN_CANDIDATES; ++i) {
      uint32_t f = refused.data[i];
      if (region[f] == id) continue;
      ++offered;
      int res = candidate(user, f, region, id);
      if (res < 0) r = MCO_ERROR_OUT_OF_MEMORY;
      if (res) break;
    }
    ++id;
  }
  free(h.items);
  free(refused.data);
  free(region);
  free(covered);
  return r;
}
