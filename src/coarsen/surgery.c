/*
 * Surgery on the working mesh before clustering (docs/method.md
 * sections 1 and 2): its boundary loops, the mesh of the kept components
 * with the loops to close capped by fans, and the cuts of handles too thin
 * for the clusters: a ring of faces around such a handle (found where a
 * disk grown over the surface meets itself, or where the growth of a
 * cluster had to wrap around one) is removed when it is an annulus whose
 * removal leaves its component connected, the mesh is cleaned again and
 * the two loops are closed by fans. Each face keeps a group (its cleaned
 * component), which the cuts and caps carry along, and with
 * keep_face_vertex its origin (its face in the cleaned mesh; none on a cap),
 * from which each input face's output vertex follows at the end.
 */
#include "coarsen/stages.h"

#include <stdlib.h>
#include <string.h>

/* ---- boundary loops ---- */

mco_result mco_find_loops(const mco_mesh *mesh, const mco_topology *t, mco_vec_u32 *halfedges,
                          mco_boundary_loop **loops, uint32_t *loop_count) {
  size_t H = 3 * (size_t)mesh->face_count;
  uint8_t *seen = (uint8_t *)mco_calloc_array(H + 1, 1);
  if (!seen) return MCO_ERROR_OUT_OF_MEMORY;
  mco_boundary_loop *list = NULL;
  uint32_t count = 0, capacity = 0;
  const uint32_t *idx = mesh->indices;
  for (size_t h0 = 0; h0 < H; ++h0) {
    if (t->opposite[h0] != MCO_NONE || seen[h0]) continue;
    if (count == capacity) {
      uint32_t grown = capacity ? 2 * capacity : 16;
      mco_boundary_loop *p =
          (mco_boundary_loop *)mco_realloc_array(list, grown, sizeof(mco_boundary_loop));
      if (!p) goto oom;
      list = p;
      capacity = grown;
    }
    mco_boundary_loop *loop = &list[count++];
    loop->first = (uint32_t)halfedges->size;
    loop->count = 0;
    loop->component = t->face_component[h0 / 3];
    loop->length = 0;
    loop->keep = 0;
    uint32_t h = (uint32_t)h0;
    while (!seen[h]) {
      seen[h] = 1;
      if (!mco_vec_u32_grow(halfedges, 1)) goto oom;
      halfedges->data[halfedges->size++] = h;
      loop->count++;
      uint32_t a = idx[h], b = idx[mco_halfedge_next(h)];
      const double *pa = mesh->positions + 3 * (size_t)a, *pb = mesh->positions + 3 * (size_t)b;
      double d[3] = {pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]};
      loop->length += sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      /* the next half-edge leaves b: b's open fan starts at its face */
      uint32_t g = t->fan_faces[t->fan_offsets[b]], k = 0;
      while (k < 3 && idx[3 * (size_t)g + k] != b) ++k;
      uint32_t next = 3 * g + k;
      if (k == 3 || t->opposite[next] != MCO_NONE) break; /* cannot happen on a cleaned mesh */
      h = next;
    }
  }
  free(seen);
  *loops = list;
  *loop_count = count;
  return MCO_OK;
oom:
  free(seen);
  free(list);
  return MCO_ERROR_OUT_OF_MEMORY;
}

/* qsort order of loop pointers: longest first, then by first half-edge. */
static int compare_loops_longest_first(const void *a, const void *b) {
  const mco_boundary_loop *x = *(const mco_boundary_loop *const *)a,
                          *y = *(const mco_boundary_loop *const *)b;
  if (x->length != y->length) return x->length > y->length ? -1 : 1;
  return x->first < y->first ? -1 : x->first > y->first;
}

mco_result mco_choose_loops(mco_boundary_loop *loops, uint32_t loop_count, const uint32_t *budget,
                            const double *area, uint32_t component_count) {
  if (!loop_count) return MCO_OK;
  uint32_t *kept = (uint32_t *)mco_calloc_array((size_t)component_count + 1, sizeof(uint32_t));
  mco_boundary_loop **by_length =
      (mco_boundary_loop **)mco_alloc_array(loop_count, sizeof(mco_boundary_loop *));
  if (!kept || !by_length) {
    free(kept);
    free(by_length);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t i = 0; i < loop_count; ++i) by_length[i] = &loops[i];
  qsort(by_length, loop_count, sizeof *by_length, compare_loops_longest_first);
  for (uint32_t i = 0; i < loop_count; ++i) {
    mco_boundary_loop *loop = by_length[i];
    uint32_t c = loop->component, b = budget[c];
    if (!b) continue;
    double D = mco_cluster_diameter(area[c], b);
    int room = kept[c] < b / 3;
    if ((loop->length >= 2 * D && room) || (kept[c] == 0 && b < 4)) loop->keep = 1, kept[c]++;
  }
  free(kept);
  free(by_length);
  return MCO_OK;
}

/* ---- the working mesh ---- */

void mco_work_free(mco_work *w) {
  mco_mesh_free(&w->mesh);
  free(w->group);
  mco_topology_free(&w->topo);
  free(w->budget);
  free(w->weight);
  free(w->centroid);
  free(w->cluster);
  free(w->origin);
  free(w->heir);
  memset(w, 0, sizeof *w);
}

mco_result mco_build_work_mesh(const mco_mesh *clean, const mco_topology *t, const uint32_t *budget,
                               const mco_boundary_loop *loops, uint32_t loop_count,
                               const mco_vec_u32 *loop_halfedges, mco_work *w, uint32_t *capped) {
  uint32_t faces = 0, extra_vertices = 0;
  size_t extra_faces = 0;
  *capped = 0;
  for (uint32_t f = 0; f < clean->face_count; ++f) faces += budget[t->face_component[f]] > 0;
  for (uint32_t i = 0; i < loop_count; ++i)
    if (!loops[i].keep && budget[loops[i].component] > 0)
      extra_vertices++, extra_faces += loops[i].count;
  uint64_t V = (uint64_t)clean->vertex_count + extra_vertices, F = (uint64_t)faces + extra_faces;
  if (V > MCO_MAX_ELEMENTS || F > MCO_MAX_ELEMENTS) return MCO_ERROR_TOO_LARGE;
  w->mesh.positions = (double *)mco_alloc_array((size_t)V * 3 + 1, sizeof(double));
  w->mesh.indices = (uint32_t *)mco_alloc_array((size_t)F * 3 + 1, sizeof(uint32_t));
  w->group = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  if (w->heir) w->origin = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  if (!w->mesh.positions || !w->mesh.indices || !w->group || (w->heir && !w->origin))
    return MCO_ERROR_OUT_OF_MEMORY;
  memcpy(w->mesh.positions, clean->positions, (size_t)clean->vertex_count * 3 * sizeof(double));
  uint32_t nf = 0, nv = clean->vertex_count;
  for (uint32_t f = 0; f < clean->face_count; ++f) {
    uint32_t c = t->face_component[f];
    if (!budget[c]) continue;
    memcpy(w->mesh.indices + 3 * (size_t)nf, clean->indices + 3 * (size_t)f, 3 * sizeof(uint32_t));
    if (w->origin) w->origin[nf] = f;
    w->group[nf++] = c;
  }
  const uint32_t *idx = clean->indices;
  for (uint32_t i = 0; i < loop_count; ++i) {
    const mco_boundary_loop *loop = &loops[i];
    if (loop->keep || !budget[loop->component]) continue;
    /* the centre: the mean of the loop's vertices */
    double centre[3] = {0, 0, 0};
    for (uint32_t j = 0; j < loop->count; ++j) {
      uint32_t h = loop_halfedges->data[loop->first + j];
      for (int k = 0; k < 3; ++k) centre[k] += clean->positions[3 * (size_t)idx[h] + (size_t)k];
    }
    for (int k = 0; k < 3; ++k)
      w->mesh.positions[3 * (size_t)nv + (size_t)k] = centre[k] / loop->count;
    for (uint32_t j = 0; j < loop->count; ++j) {
      uint32_t h = loop_halfedges->data[loop->first + j];
      uint32_t a = idx[h], b = idx[mco_halfedge_next(h)];
      uint32_t *tri = w->mesh.indices + 3 * (size_t)nf;
      tri[0] = b, tri[1] = a, tri[2] = nv; /* against the loop: the face's orientation */
      if (w->origin) w->origin[nf] = MCO_NONE;
      w->group[nf++] = loop->component;
    }
    if (w->changes && !mco_change_add(w->changes, MCO_CHANGE_HOLE_CLOSED,
                                      w->mesh.positions + 3 * (size_t)nv, loop->component))
      return MCO_ERROR_OUT_OF_MEMORY;
    ++nv;
    ++*capped;
  }
  w->mesh.vertex_count = nv;
  w->mesh.face_count = nf;
  return MCO_OK;
}

/* ---- cutting handles thinner than the clusters ---- */

/* A ring of faces through face f: f and a shortest path, through the faces
   of cluster a (cluster[g] == a) that wraps around it, from one of f's neighbours in
   that cluster to another face of it beside f (across an edge, or around
   the vertex of f that the cluster also touches). Appended to `ring`; 0 when
   there is none, -1 out of memory. `mark` (per face, zero) and `queue`,
   `from` are scratch. */
static int find_ring(const mco_work *w, const uint32_t *cluster, uint32_t a, uint32_t f,
                     mco_vec_u32 *ring, uint8_t *mark, uint32_t *queue, uint32_t *from) {
  const mco_topology *t = &w->topo;
  uint32_t start = MCO_NONE;
  for (uint32_t j = 0; j < 3 && start == MCO_NONE; ++j) {
    uint32_t o = t->opposite[3 * (size_t)f + j];
    if (o != MCO_NONE && cluster[o / 3] == a) start = o / 3;
  }
  if (start == MCO_NONE) return 0;
  /* targets: a's faces beside f, other than start and its own neighbours
     around f's vertices that start shares */
  for (uint32_t k = 0; k < 3; ++k) {
    uint32_t v = w->mesh.indices[3 * (size_t)f + k];
    int shared = 0;
    for (uint32_t i = 0; i < 3; ++i) shared |= w->mesh.indices[3 * (size_t)start + i] == v;
    if (shared) continue;
    for (uint32_t i = t->fan_offsets[v]; i < t->fan_offsets[v + 1]; ++i) {
      uint32_t g = t->fan_faces[i];
      if (g != f && cluster[g] == a) mark[g] = 2;
    }
  }
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = t->opposite[3 * (size_t)f + j];
    if (o != MCO_NONE && o / 3 != start && cluster[o / 3] == a) mark[o / 3] = 2;
  }
  uint32_t head = 0, tail = 0, found = MCO_NONE;
  queue[tail++] = start;
  from[start] = MCO_NONE;
  mark[start] = 1;
  mark[f] = 1;
  while (head < tail && found == MCO_NONE) {
    uint32_t g = queue[head++];
    for (uint32_t j = 0; j < 3; ++j) {
      uint32_t o = t->opposite[3 * (size_t)g + j];
      if (o == MCO_NONE) continue;
      uint32_t h = o / 3;
      if (cluster[h] != a || mark[h] == 1) continue;
      from[h] = g;
      if (mark[h] == 2) {
        found = h;
        break;
      }
      mark[h] = 1;
      queue[tail++] = h;
    }
  }
  int ok = found != MCO_NONE;
  if (ok) {
    if (!mco_vec_u32_grow(ring, 1))
      ok = -1;
    else
      ring->data[ring->size++] = f;
    for (uint32_t g = found; ok > 0 && g != MCO_NONE; g = from[g]) {
      if (!mco_vec_u32_grow(ring, 1))
        ok = -1;
      else
        ring->data[ring->size++] = g;
    }
  }
  /* clear the scratch marks: what the search touched and the targets */
  for (uint32_t i = 0; i < tail; ++i) mark[queue[i]] = 0;
  mark[f] = 0;
  if (found != MCO_NONE) mark[found] = 0;
  for (uint32_t k = 0; k < 3; ++k) {
    uint32_t v = w->mesh.indices[3 * (size_t)f + k];
    for (uint32_t i = t->fan_offsets[v]; i < t->fan_offsets[v + 1]; ++i) mark[t->fan_faces[i]] = 0;
  }
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = t->opposite[3 * (size_t)f + j];
    if (o != MCO_NONE) mark[o / 3] = 0;
  }
  return ok;
}

/* 1 when taking the faces with removed[] != 0 (ring[0..count) among them)
   out of the mesh cuts a piece off the ring's component, found within
   `budget` faces searched: a search from all the ring's neighbours at
   once, each with its own label joined where two meet, ends when one label
   is left (connected) or when a label runs out of faces while others
   remain (a piece cut off), so it costs about the smaller side; 0 when
   connected or undecided, -1 out of memory. A ring around a thin spike is
   thrown out here for the cost of the spike; what stays undecided is left
   to select_cuts. `label` (per face, MCO_NONE) and `queue` are scratch,
   restored. */
static int ring_separates(const mco_work *w, const uint32_t *ring, size_t count,
                          const uint8_t *removed, uint32_t *label, uint32_t *queue,
                          uint32_t budget) {
  const mco_topology *t = &w->topo;
  uint32_t *parent = (uint32_t *)mco_alloc_array(3 * count + 1, sizeof(uint32_t));
  uint32_t *pending = (uint32_t *)mco_alloc_array(3 * count + 1, sizeof(uint32_t));
  if (!parent || !pending) {
    free(parent);
    free(pending);
    return -1;
  }
  uint32_t head = 0, tail = 0, groups = 0, labels = 0;
  for (size_t k = 0; k < count; ++k)
    for (uint32_t j = 0; j < 3; ++j) {
      uint32_t o = t->opposite[3 * (size_t)ring[k] + j];
      if (o == MCO_NONE || removed[o / 3] || label[o / 3] != MCO_NONE) continue;
      label[o / 3] = labels;
      parent[labels] = labels;
      pending[labels++] = 1;
      ++groups;
      queue[tail++] = o / 3;
    }
  int separates = 0;
  while (head < tail && groups > 1 && tail < budget) {
    uint32_t g = queue[head++];
    uint32_t root = mco_uf_find(parent, label[g]);
    pending[root]--;
    for (uint32_t j = 0; j < 3; ++j) {
      uint32_t o = t->opposite[3 * (size_t)g + j];
      if (o == MCO_NONE || removed[o / 3]) continue;
      uint32_t h = o / 3;
      if (label[h] == MCO_NONE) {
        label[h] = root;
        pending[root]++;
        queue[tail++] = h;
        continue;
      }
      uint32_t other = mco_uf_find(parent, label[h]);
      if (other == root) continue;
      uint32_t low = root < other ? root : other, high = root < other ? other : root;
      parent[high] = low;
      pending[low] += pending[high];
      root = low;
      --groups;
    }
    if (groups > 1 && pending[mco_uf_find(parent, root)] == 0) {
      separates = 1; /* a piece with no way out */
      break;
    }
  }
  for (uint32_t i = 0; i < tail; ++i) label[queue[i]] = MCO_NONE;
  free(parent);
  free(pending);
  return separates;
}

/* F + 1 labels, all MCO_NONE (ring_separates' scratch); NULL when out of memory. */
static uint32_t *alloc_labels(uint32_t F) {
  uint32_t *label = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  if (label) memset(label, 0xff, sizeof(uint32_t) * ((size_t)F + 1));
  return label;
}

static int compare_positions(const void *a, const void *b) {
  const double *x = (const double *)a, *y = (const double *)b;
  for (int k = 0; k < 3; ++k)
    if (x[k] != y[k]) return x[k] < y[k] ? -1 : 1;
  return 0;
}

static mco_result remove_rings(mco_work *w, const uint8_t *removed);

/* 1 when none of the faces of ring[0..count) is removed already or touches
   the input boundary (a cluster around a hole is not around a handle). */
static int ring_is_free(const mco_work *w, const uint32_t *ring, size_t count,
                        const uint8_t *removed) {
  for (size_t k = 0; k < count; ++k) {
    const uint32_t *t = w->mesh.indices + 3 * (size_t)ring[k];
    if (removed[ring[k]]) return 0;
    for (int j = 0; j < 3; ++j) {
      uint32_t o = w->topo.opposite[3 * (size_t)ring[k] + (size_t)j];
      if (o != MCO_NONE && removed[o / 3]) return 0; /* beside another ring: the same handle */
    }
    for (int c = 0; c < 3; ++c)
      if (w->topo.vertex_flags[t[c]] & MCO_VERTEX_BOUNDARY) return 0;
  }
  return 1;
}

/* 1 when the faces ring[0..count) form an annulus: V - E + F = 0 over their
   closure (a ring around a vertex is a disk: 1); -1 out of memory. */
static int ring_is_annulus(const mco_work *w, const uint32_t *ring, size_t count) {
  uint64_t *edges = (uint64_t *)mco_alloc_array(3 * count + 1, sizeof(uint64_t));
  uint32_t *vertices = (uint32_t *)mco_alloc_array(3 * count + 1, sizeof(uint32_t));
  int annulus = -1;
  if (edges && vertices) {
    for (size_t k = 0; k < count; ++k) {
      const uint32_t *t = w->mesh.indices + 3 * (size_t)ring[k];
      for (int c = 0; c < 3; ++c) {
        uint32_t a = t[c], b = t[(c + 1) % 3];
        vertices[3 * k + (size_t)c] = a;
        edges[3 * k + (size_t)c] = mco_pair_ordered(a, b);
      }
    }
    qsort(vertices, 3 * count, sizeof(uint32_t), mco_compare_u32);
    qsort(edges, 3 * count, sizeof(uint64_t), mco_compare_u64);
    size_t V = 0, E = 0;
    for (size_t i = 0; i < 3 * count; ++i) {
      V += i == 0 || vertices[i] != vertices[i - 1];
      E += i == 0 || edges[i] != edges[i - 1];
    }
    annulus = (int64_t)V - (int64_t)E + (int64_t)count == 0;
  }
  free(edges);
  free(vertices);
  return annulus;
}

/* The rings offered for a cut, one after another: their faces, and where
   each starts. */
typedef struct ring_list {
  mco_vec_u32 faces, start;
} ring_list;

/* Marks ring[0..count) removed and appends it to `rings` when it is free,
   an annulus and not found to cut a piece off; 1 when it did, -1 out of
   memory. */
enum { SEPARATES_SEARCH = 16 };
static int offer_ring(const mco_work *w, const uint32_t *ring, size_t count, uint8_t *removed,
                      ring_list *rings, uint32_t *label, uint32_t *queue) {
  if (!count || !ring_is_free(w, ring, count, removed)) return 0;
  int annulus = ring_is_annulus(w, ring, count);
  if (annulus <= 0) return annulus;
  for (size_t k = 0; k < count; ++k) removed[ring[k]] = 1;
  /* a search of SEPARATES_SEARCH times the ring's faces squared: a piece
     about as long as the ring goes around it */
  uint64_t budget = SEPARATES_SEARCH * (uint64_t)count * count;
  int separates = ring_separates(w, ring, count, removed, label, queue,
                                 budget < UINT32_MAX ? (uint32_t)budget : UINT32_MAX);
  if (separates == 0) {
    if (!mco_vec_u32_grow(&rings->start, 1) || !mco_vec_u32_grow(&rings->faces, count)) return -1;
    rings->start.data[rings->start.size++] = (uint32_t)rings->faces.size;
    memcpy(rings->faces.data + rings->faces.size, ring, count * sizeof(uint32_t));
    rings->faces.size += count;
    return 1;
  }
  for (size_t k = 0; k < count; ++k) removed[ring[k]] = 0;
  return separates < 0 ? -1 : 0;
}

/* Of the offered rings (all marked removed), the ones cut: taken in the
   order offered, each when its removal, with the ones taken before it,
   leaves its component connected; the others are put back (removed
   cleared). That greedy choice is the complement of a spanning forest
   grown over the rest of the mesh with the rings added last one first
   (the cut sets of a graph form a matroid, whose greedy bases are the
   complements of the greedy bases of its dual), so one union-find over
   the faces decides them all: a ring is cut where every face beside it is
   already joined to the others, else it joins them. The cuts are recorded
   as changes; *cut counts them. */
static mco_result select_cuts(mco_work *w, const ring_list *rings, uint8_t *removed,
                              uint32_t *cut) {
  const uint32_t F = w->mesh.face_count, count = (uint32_t)rings->start.size;
  const uint32_t *opposite = w->topo.opposite;
  *cut = 0;
  if (!count) return MCO_OK;
  uint32_t *parent = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  uint8_t *taken = (uint8_t *)mco_calloc_array((size_t)count + 1, 1);
  mco_result r = parent && taken ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    for (uint32_t f = 0; f < F; ++f) parent[f] = f;
    for (uint32_t f = 0; f < F; ++f)
      for (uint32_t j = 0; j < 3 && !removed[f]; ++j) {
        uint32_t o = opposite[3 * (size_t)f + j];
        if (o != MCO_NONE && o / 3 > f && !removed[o / 3]) mco_uf_union(parent, f, o / 3);
      }
  }
  for (uint32_t i = count; r == MCO_OK && i-- > 0;) {
    uint32_t b = rings->start.data[i];
    uint32_t e = i + 1 < count ? rings->start.data[i + 1] : (uint32_t)rings->faces.size;
    /* the faces beside the ring (none is on another ring: ring_is_free) */
    uint32_t first = MCO_NONE;
    int joined = 1;
    for (uint32_t k = b; k < e; ++k)
      for (uint32_t j = 0; j < 3; ++j) {
        uint32_t o = opposite[3 * (size_t)rings->faces.data[k] + j];
        if (o == MCO_NONE || removed[o / 3]) continue;
        uint32_t root = mco_uf_find(parent, o / 3);
        if (first == MCO_NONE) first = root;
        joined &= root == first;
      }
    if (first != MCO_NONE && joined) {
      taken[i] = 1;
      continue;
    }
    for (uint32_t k = b; k < e; ++k) removed[rings->faces.data[k]] = 0;
    for (uint32_t k = b; k < e; ++k)
      for (uint32_t j = 0; j < 3; ++j) {
        uint32_t f = rings->faces.data[k], o = opposite[3 * (size_t)f + j];
        if (o != MCO_NONE && !removed[o / 3]) mco_uf_union(parent, f, o / 3);
      }
  }
  for (uint32_t i = 0; r == MCO_OK && i < count; ++i) {
    if (!taken[i]) continue;
    ++*cut;
    /* where: the centroid of the ring's first face */
    uint32_t f = rings->faces.data[rings->start.data[i]];
    double at[3];
    mco_face_centroid(&w->mesh, f, at);
    if (w->changes && !mco_change_add(w->changes, MCO_CHANGE_HANDLE_CUT, at, w->group[f]))
      r = MCO_ERROR_OUT_OF_MEMORY;
  }
  free(parent);
  free(taken);
  return r;
}

/* A round of cuts: the faces taken out so far, the rings offered, and the
   searches' scratch. */
typedef struct cut_state {
  mco_work *w;
  uint8_t *removed, *mark;
  uint32_t *label, *queue, *from;
  mco_vec_u32 ring;
  ring_list rings;
} cut_state;

/* 0 out of memory (cut_finish frees what was made). */
static int cut_begin(cut_state *st, mco_work *w) {
  uint32_t F = w->mesh.face_count;
  memset(st, 0, sizeof *st);
  st->w = w;
  st->removed = (uint8_t *)mco_calloc_array((size_t)F + 1, 1);
  st->mark = (uint8_t *)mco_calloc_array((size_t)F + 1, 1);
  st->label = alloc_labels(F);
  st->queue = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  st->from = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  return st->removed && st->mark && st->label && st->queue && st->from;
}

/* The ring through face f around the faces of `cluster` labelled id,
   offered for a cut: 1 when it was, 0 when there is none or it is not to
   cut, -1 out of memory. */
static int cut_offer(cut_state *st, const uint32_t *cluster, uint32_t id, uint32_t f) {
  if (st->removed[f]) return 0;
  st->ring.size = 0;
  int found = find_ring(st->w, cluster, id, f, &st->ring, st->mark, st->queue, st->from);
  if (found <= 0) return found;
  return offer_ring(st->w, st->ring.data, st->ring.size, st->removed, &st->rings, st->label,
                    st->queue);
}

/* Ends the round (r: how it went so far): the rings that select_cuts takes
   are removed (remove_rings); *cut counts them. */
static mco_result cut_finish(cut_state *st, mco_result r, uint32_t *cut) {
  free(st->mark);
  free(st->label);
  free(st->queue);
  free(st->from);
  free(st->ring.data);
  *cut = 0;
  if (r == MCO_OK) r = select_cuts(st->w, &st->rings, st->removed, cut);
  if (r == MCO_OK && *cut) r = remove_rings(st->w, st->removed);
  free(st->rings.faces.data);
  free(st->rings.start.data);
  free(st->removed);
  memset(st, 0, sizeof *st);
  return r;
}

/* Cuts the handles that the forced faces sit on: of the rings found
   through them, those that select_cuts takes are removed, the mesh is
   cleaned again (vertices where two rings met are split) and every
   boundary loop all of whose vertices were on removed faces is closed by a
   fan. *cut counts the rings. */
mco_result mco_cut_handles(mco_work *w, const mco_vec_u32 *forced, uint32_t *cut) {
  cut_state st;
  mco_result r = cut_begin(&st, w) ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  for (size_t i = 0; r == MCO_OK && i < forced->size; ++i) {
    uint32_t f = forced->data[i];
    if (cut_offer(&st, w->cluster, w->cluster[f], f) < 0) r = MCO_ERROR_OUT_OF_MEMORY;
  }
  return cut_finish(&st, r, cut);
}

static int scan_candidate(void *user, uint32_t f, const uint32_t *region, uint32_t id) {
  return cut_offer((cut_state *)user, region, id, f);
}

/* Cuts, before clustering, the handles around which a disk of `clusters`
   clusters' area closes on itself (thinner than the clusters could go
   around as disks): see mco_cluster_scan_handles; of the rings found
   there, those that select_cuts takes. */
mco_result mco_cut_thin_handles(mco_work *w, const mco_cluster_input *in, double clusters,
                                uint32_t *cut) {
  uint32_t F = w->mesh.face_count, K = w->topo.component_count;
  cut_state st;
  int ready = cut_begin(&st, w);
  double *limit = (double *)mco_calloc_array((size_t)K + 1, sizeof(double));
  mco_component *components = NULL; /* for their genus */
  uint32_t component_count = 0;
  mco_result r = ready && limit ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK)
    r = mco_topology_describe(&w->mesh, &w->topo, NULL, &components, &component_count);
  if (r == MCO_OK) {
    int any = 0;
    for (uint32_t f = 0; f < F; ++f) limit[w->topo.face_component[f]] += w->weight[f];
    for (uint32_t c = 0; c < K; ++c) {
      /* none where there is no handle to find */
      limit[c] = w->budget[c] && components[c].genus > 0 ? clusters * limit[c] / w->budget[c] : 0;
      any |= limit[c] > 0;
    }
    if (any) r = mco_cluster_scan_handles(in, limit, scan_candidate, &st);
  }
  free(components);
  free(limit);
  return cut_finish(&st, r, cut);
}

/* Before the faces with removed[] != 0 go: each cleaned face with a piece
   among them gets as heir the origin of the face left nearest to that
   piece, across faces removed or of no origin (a breadth-first search from
   the faces left beside them; the last piece in face order decides). A
   face that keeps other pieces never uses it; one that keeps none maps
   like its heir, which still had a piece then. */
static mco_result inherit_removed(mco_work *w, const uint8_t *removed) {
  const uint32_t F = w->mesh.face_count;
  const uint32_t *opposite = w->topo.opposite, *origin = w->origin;
  uint32_t *from = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  uint32_t *queue = (uint32_t *)mco_alloc_array((size_t)F + 1, sizeof(uint32_t));
  if (!from || !queue) {
    free(from);
    free(queue);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t f = 0; f < F; ++f) from[f] = removed[f] ? MCO_NONE : origin[f];
  uint32_t head = 0, tail = 0;
  for (uint32_t f = 0; f < F; ++f) {
    if (from[f] == MCO_NONE) continue;
    int beside = 0;
    for (uint32_t j = 0; j < 3; ++j) {
      uint32_t o = opposite[3 * (size_t)f + j];
      beside |= o != MCO_NONE && from[o / 3] == MCO_NONE;
    }
    if (beside) queue[tail++] = f;
  }
  while (head < tail) {
    uint32_t f = queue[head++];
    for (uint32_t j = 0; j < 3; ++j) {
      uint32_t o = opposite[3 * (size_t)f + j];
      if (o == MCO_NONE || from[o / 3] != MCO_NONE) continue; /* or left with an origin */
      from[o / 3] = from[f];
      queue[tail++] = o / 3;
    }
  }
  for (uint32_t f = 0; f < F; ++f)
    if (removed[f] && origin[f] != MCO_NONE) w->heir[origin[f]] = from[f];
  free(from);
  free(queue);
  return MCO_OK;
}

/* The removed faces taken out of w's mesh, which goes into *kept (with
   w->group and w->origin into *group and *origin), the kept faces moved up
   over the removed ones with their groups and origins; the corners of the
   removed faces, sorted, into *cut (3 values each, *cut_count of them). */
static mco_result take_out_rings(mco_work *w, const uint8_t *removed, mco_mesh *kept,
                                 uint32_t **group, uint32_t **origin, double **cut,
                                 size_t *cut_count) {
  uint32_t F = w->mesh.face_count;
  size_t removed_count = 0;
  for (uint32_t f = 0; f < F; ++f) removed_count += removed[f] != 0;
  double *cut_positions = *cut = (double *)mco_alloc_array(9 * removed_count + 1, sizeof(double));
  *kept = w->mesh, *group = w->group, *origin = w->origin;
  memset(&w->mesh, 0, sizeof w->mesh);
  w->group = NULL;
  w->origin = NULL;
  *cut_count = 0;
  if (!cut_positions) return MCO_ERROR_OUT_OF_MEMORY;
  size_t count = 0;
  kept->face_count = 0;
  for (uint32_t f = 0; f < F; ++f) {
    const uint32_t *t = kept->indices + 3 * (size_t)f;
    if (removed[f]) {
      for (int k = 0; k < 3; ++k)
        memcpy(cut_positions + 3 * count++, kept->positions + 3 * (size_t)t[k], 3 * sizeof(double));
      continue;
    }
    memmove(kept->indices + 3 * (size_t)kept->face_count, t, 3 * sizeof(uint32_t));
    if (*origin) (*origin)[kept->face_count] = (*origin)[f];
    (*group)[kept->face_count++] = (*group)[f];
  }
  qsort(cut_positions, count, 3 * sizeof(double), compare_positions);
  *cut_count = count;
  return MCO_OK;
}

/* The boundary loops of the kept mesh (topo: its topology) into *loops,
   all of component 0, each to be closed (keep 0) where every vertex of it
   is a corner of a removed face (cut: those corners, sorted). */
static mco_result loops_to_close(const mco_mesh *kept, const mco_topology *topo, const double *cut,
                                 size_t cut_count, mco_vec_u32 *halfedges,
                                 mco_boundary_loop **loops, uint32_t *loop_count) {
  mco_result r = mco_find_loops(kept, topo, halfedges, loops, loop_count);
  for (uint32_t i = 0; r == MCO_OK && i < *loop_count; ++i) {
    mco_boundary_loop *loop = &(*loops)[i];
    int all = 1;
    for (uint32_t j = 0; j < loop->count && all; ++j) {
      uint32_t h = halfedges->data[loop->first + j];
      all = bsearch(kept->positions + 3 * (size_t)kept->indices[h], cut, cut_count,
                    3 * sizeof(double), compare_positions) != NULL;
    }
    loop->keep = !all;
    loop->component = 0;
  }
  return r;
}

/* The kept mesh with the loops to close closed by fans, as
   mco_build_work_mesh closes them, into w->mesh; w->group: the kept faces'
   groups, and each fan its loop's face's; w->origin (where there are
   origins): the kept faces', the fans none (they are no input face). */
static mco_result close_loops(mco_work *w, const mco_mesh *kept, mco_topology *topo,
                              const mco_boundary_loop *loops, uint32_t loop_count,
                              const mco_vec_u32 *halfedges, const uint32_t *group,
                              const uint32_t *origin) {
  uint32_t one = 1, capped = 0;
  mco_work closed;
  memset(&closed, 0, sizeof closed);
  /* every face in component 0 of a budget of one: mco_build_work_mesh keeps them all */
  uint32_t *zero = (uint32_t *)mco_calloc_array((size_t)kept->face_count + 1, sizeof(uint32_t));
  uint32_t *saved = topo->face_component;
  mco_result r = zero ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    topo->face_component = zero;
    r = mco_build_work_mesh(kept, topo, &one, loops, loop_count, halfedges, &closed, &capped);
    topo->face_component = saved;
  }
  free(zero);
  if (r == MCO_OK) {
    uint32_t *g = (uint32_t *)mco_alloc_array((size_t)closed.mesh.face_count + 1, sizeof(uint32_t));
    uint32_t *o =
        origin ? (uint32_t *)mco_alloc_array((size_t)closed.mesh.face_count + 1, sizeof(uint32_t))
               : NULL;
    if (!g || (origin && !o)) r = MCO_ERROR_OUT_OF_MEMORY;
    for (uint32_t f = 0; r == MCO_OK && f < kept->face_count; ++f) g[f] = group[f];
    for (uint32_t f = 0; r == MCO_OK && o && f < closed.mesh.face_count; ++f)
      o[f] = f < kept->face_count ? origin[f] : MCO_NONE;
    uint32_t next = kept->face_count;
    for (uint32_t i = 0; r == MCO_OK && i < loop_count; ++i) {
      if (loops[i].keep) continue;
      uint32_t face = halfedges->data[loops[i].first] / 3;
      for (uint32_t j = 0; j < loops[i].count; ++j) g[next++] = group[face];
    }
    if (r == MCO_OK) {
      w->mesh = closed.mesh;
      w->group = g;
      w->origin = o;
      memset(&closed.mesh, 0, sizeof closed.mesh);
    } else {
      free(g);
      free(o);
    }
  }
  mco_work_free(&closed);
  return r;
}

/* Removes the faces with removed[] != 0, cleans the mesh again (the order of
   faces stays; vertices where two rings met are split) and closes by a fan
   every boundary loop all of whose vertices were on removed faces. The
   working mesh's topology, face data and clusters are freed (they are the
   old mesh's); on failure the mesh too. */
static mco_result remove_rings(mco_work *w, const uint8_t *removed) {
  mco_result r = w->origin ? inherit_removed(w, removed) : MCO_OK;
  /* what was built on the mesh goes now (the caller builds it again for the
     new one): one mesh's worth of memory at a time */
  mco_topology_free(&w->topo);
  free(w->weight);
  free(w->centroid);
  free(w->cluster);
  w->weight = w->centroid = NULL;
  w->cluster = NULL;
  mco_mesh kept;
  uint32_t *group = NULL, *origin = NULL;
  double *cut = NULL;
  size_t cut_count = 0;
  mco_result taken = take_out_rings(w, removed, &kept, &group, &origin, &cut, &cut_count);
  if (r == MCO_OK) r = taken;
  /* clean again: the order of faces stays, vertices where rings met split */
  mco_topology topo;
  memset(&topo, 0, sizeof topo);
  uint32_t faces_kept = kept.face_count;
  if (r == MCO_OK) r = mco_clean_again_in_place(&kept, &topo);
  /* the groups follow the faces: the clean-up must have kept them all, in order */
  if (r == MCO_OK && kept.face_count != faces_kept) r = MCO_ERROR_INTERNAL;
  mco_vec_u32 halfedges;
  memset(&halfedges, 0, sizeof halfedges);
  mco_boundary_loop *loops = NULL;
  uint32_t loop_count = 0;
  if (r == MCO_OK)
    r = loops_to_close(&kept, &topo, cut, cut_count, &halfedges, &loops, &loop_count);
  if (r == MCO_OK) r = close_loops(w, &kept, &topo, loops, loop_count, &halfedges, group, origin);
  free(loops);
  free(halfedges.data);
  mco_topology_free(&topo);
  mco_mesh_free(&kept);
  free(group);
  free(origin);
  free(cut);
  return r;
}

/* ---- what follows the input's faces ---- */

mco_result mco_work_face_vertices(const mco_work *w, uint32_t clean_faces, uint32_t *face_map,
                                  uint32_t input_faces) {
  const uint32_t C = clean_faces;
  uint32_t *vertex = (uint32_t *)mco_alloc_array((size_t)C + 1, sizeof(uint32_t));
  double *largest = (double *)mco_alloc_array((size_t)C + 1, sizeof(double));
  if (!vertex || !largest) {
    free(vertex);
    free(largest);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t c = 0; c < C; ++c) vertex[c] = MCO_NONE, largest[c] = -1;
  for (uint32_t f = 0; f < w->mesh.face_count; ++f) {
    uint32_t c = w->origin[f];
    if (c == MCO_NONE) continue;
    const uint32_t *t = w->mesh.indices + 3 * (size_t)f;
    double a = mco_triangle_area(w->mesh.positions + 3 * (size_t)t[0],
                                 w->mesh.positions + 3 * (size_t)t[1],
                                 w->mesh.positions + 3 * (size_t)t[2]);
    if (a > largest[c]) largest[c] = a, vertex[c] = w->cluster[f];
  }
  for (uint32_t c = 0; c < C; ++c) {
    if (largest[c] >= 0) continue;
    uint32_t x = w->heir[c];
    for (uint32_t steps = 0; x != MCO_NONE && largest[x] < 0 && steps < C; ++steps) x = w->heir[x];
    vertex[c] = x != MCO_NONE && largest[x] >= 0 ? vertex[x] : MCO_NONE;
  }
  for (uint32_t i = 0; i < input_faces; ++i)
    if (face_map[i] != MCO_NONE) face_map[i] = vertex[face_map[i]];
  free(vertex);
  free(largest);
  return MCO_OK;
}
