/*
 * The small meshes and helpers the unit tests share (fixtures.h).
 */
#include "fixtures.h"
#include "check.h"
#include "common/common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

mco_mesh make_mesh(const double *positions, uint32_t vertex_count, const uint32_t *indices,
                   uint32_t face_count) {
  mco_mesh m;
  if (mco_mesh_alloc(&m, vertex_count, face_count) != MCO_OK) abort();
  memcpy(m.positions, positions, sizeof(double) * 3 * vertex_count);
  memcpy(m.indices, indices, sizeof(uint32_t) * 3 * face_count);
  return m;
}

const double tet_p[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};

const uint32_t tet_f[12] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};

int count_same_direction_edges(const mco_mesh *m) {
  int same = 0;
  for (uint32_t f = 0; f < m->face_count; ++f)
    for (uint32_t g = f + 1; g < m->face_count; ++g)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (m->indices[3 * f + i] == m->indices[3 * g + j] &&
              m->indices[3 * f + (i + 1) % 3] == m->indices[3 * g + (j + 1) % 3])
            ++same;
  return same;
}

mco_result read_text(const char *text, mco_format format, mco_mesh *m, mco_error *e) {
  return mco_read_memory(text, strlen(text), format, 0, "test", m, e);
}

int brackets_balance(const char *text) {
  int depth = 0, in_string = 0;
  for (const char *c = text; *c; ++c) {
    if (in_string) {
      if (*c == '\\' && c[1])
        ++c;
      else if (*c == '"')
        in_string = 0;
      continue;
    }
    if (*c == '"')
      in_string = 1;
    else if (*c == '{' || *c == '[')
      ++depth;
    else if (*c == '}' || *c == ']') {
      if (--depth < 0) return 0;
      if (depth == 0 && c[1]) return 0; /* one object, nothing after it */
    }
  }
  return depth == 0 && !in_string;
}

int check_failures_in_test = 0, tests_passed = 0, tests_failed = 0;

/* ---- the coarsening's output ---- */

int read_data_mesh(const char *data_dir, const char *name, mco_mesh *m) {
  char path[1024];
  snprintf(path, sizeof path, "%s/meshes/%s.ply", data_dir, name);
  mco_error e;
  if (mco_read(path, m, &e) == MCO_OK) return 1;
  fprintf(stderr, "*** missing mesh %s ***\n", path);
  CHECK(0);
  return 0;
}

void check_output(const char *what, const mco_mesh *out, uint32_t n,
                  const mco_coarsen_report *rep) {
  mco_mesh_stats s;
  CHECK(mco_mesh_stats_compute(out, &s) == MCO_OK);
  if (s.vertices != n || s.referenced_vertices != n || s.nonmanifold_edges ||
      s.nonmanifold_vertices || s.degenerate_faces || s.duplicate_faces)
    fprintf(stderr, "%s: V=%u used=%u nmE=%llu nmV=%u deg=%u dup=%u\n", what, s.vertices,
            s.referenced_vertices, (unsigned long long)s.nonmanifold_edges, s.nonmanifold_vertices,
            s.degenerate_faces, s.duplicate_faces);
  CHECK_EQ_U(s.vertices, n);
  CHECK_EQ_U(s.referenced_vertices, n);
  CHECK_EQ_U(s.nonmanifold_edges, 0);
  CHECK_EQ_U(s.nonmanifold_vertices, 0);
  CHECK_EQ_U(s.degenerate_faces, 0);
  CHECK_EQ_U(s.duplicate_faces, 0);
  mco_mesh again;
  mco_clean_report cr;
  CHECK(mco_clean(out, NULL, &again, &cr) == MCO_OK);
  CHECK_EQ_U(cr.flipped_faces, 0);
  CHECK_EQ_U(cr.orientation_cuts, 0);
  CHECK_EQ_U(again.vertex_count, n);
  mco_clean_report_free(&cr);
  mco_mesh_free(&again);
  /* strictly falling energy at every pass that moved (the last may not) */
  for (uint32_t i = 1; i < rep->passes; ++i)
    if (i + 1 < rep->passes || rep->energy_per_pass[i] != rep->energy_per_pass[i - 1])
      CHECK(rep->energy_per_pass[i] < rep->energy_per_pass[i - 1]);
  CHECK(rep->energy_final <= rep->energy_initial);
}

int same_mesh(const mco_mesh *a, const mco_mesh *b) {
  return a->vertex_count == b->vertex_count && a->face_count == b->face_count &&
         (!a->vertex_count ||
          memcmp(a->positions, b->positions, 24 * (size_t)a->vertex_count) == 0) &&
         (!a->face_count || memcmp(a->indices, b->indices, 12 * (size_t)a->face_count) == 0);
}

void check_near_input(const char *what, const mco_mesh *input, const mco_mesh *out, uint32_t n,
                      double area) {
  mco_compare_result c;
  CHECK(mco_compare(input, out, 0, 1, &c) == MCO_OK); /* the vertices only */
  double D = mco_cluster_diameter(area, n);
  double far = c.hausdorff_mesh_to_reference_pct / 100 * c.diagonal;
  if (!(far <= D)) fprintf(stderr, "%s: a vertex %g from the input, D = %g\n", what, far, D);
  CHECK(far <= D);
}

shape shape_of(const mco_mesh *m) {
  shape s = {0, m->face_count, m->vertex_count, 0, 0, 0};
  mco_component *c = NULL;
  CHECK(mco_mesh_components(m, &c, &s.components) == MCO_OK);
  for (uint32_t i = 0; c && i < s.components; ++i)
    s.genus += c[i].genus, s.loops += c[i].boundary_loops;
  mco_free(c);
  for (uint32_t f = 0; f < m->face_count; ++f) {
    const double *a = m->positions + 3 * (size_t)m->indices[3 * (size_t)f],
                 *b = m->positions + 3 * (size_t)m->indices[3 * (size_t)f + 1],
                 *d = m->positions + 3 * (size_t)m->indices[3 * (size_t)f + 2];
    s.volume += (a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) +
                 a[2] * (b[0] * d[1] - b[1] * d[0])) /
                6;
  }
  return s;
}

void make_torus_tube(double R, double r, uint32_t nu, uint32_t nv, mco_mesh *m) {
  CHECK(mco_mesh_alloc(m, nu * nv, 2 * nu * nv) == MCO_OK);
  for (uint32_t i = 0; i < nu; ++i)
    for (uint32_t j = 0; j < nv; ++j) {
      double u = 2 * MCO_PI * i / nu, v = 2 * MCO_PI * j / nv;
      double *p = m->positions + 3 * (size_t)(i * nv + j);
      p[0] = (R + r * cos(v)) * cos(u), p[1] = (R + r * cos(v)) * sin(u), p[2] = r * sin(v);
    }
  for (uint32_t i = 0; i < nu; ++i)
    for (uint32_t j = 0; j < nv; ++j) {
      uint32_t a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv,
               d = i * nv + (j + 1) % nv, *t = m->indices + 6 * (size_t)a;
      t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
    }
}

/* ---- meshes for the stages' tests ---- */

void *checked_calloc(size_t count, size_t size) {
  void *p = calloc(count ? count : 1, size);
  if (!p) abort();
  return p;
}

mco_mesh copy_mesh(const mco_mesh *a) {
  return make_mesh(a->positions, a->vertex_count, a->indices, a->face_count);
}

uint64_t next_random(uint64_t *x) {
  *x ^= *x << 13, *x ^= *x >> 7, *x ^= *x << 17;
  return *x;
}

double uniform_pm1(uint64_t *x) {
  return (double)(next_random(x) >> 11) / 4503599627370496.0 - 1.0;
}

mco_mesh make_grid(uint32_t nx, uint32_t ny, double w, double h) {
  mco_mesh m;
  if (mco_mesh_alloc(&m, (nx + 1) * (ny + 1), 2 * nx * ny) != MCO_OK) abort();
  for (uint32_t j = 0; j <= ny; ++j)
    for (uint32_t i = 0; i <= nx; ++i) {
      double *p = m.positions + 3 * (size_t)(j * (nx + 1) + i);
      p[0] = w * i / nx, p[1] = h * j / ny, p[2] = 0;
    }
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) {
      uint32_t a = j * (nx + 1) + i, b = a + 1, c = a + nx + 2, d = a + nx + 1;
      uint32_t *t = m.indices + 6 * (size_t)(j * nx + i);
      t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
    }
  return m;
}

void jitter_grid(mco_mesh *m, uint32_t nx, uint32_t ny, double amount, uint64_t seed) {
  uint64_t x = seed;
  for (uint32_t j = 1; j < ny; ++j)
    for (uint32_t i = 1; i < nx; ++i) {
      double *p = m->positions + 3 * (size_t)(j * (nx + 1) + i);
      p[0] += amount * uniform_pm1(&x);
      p[1] += amount * uniform_pm1(&x);
    }
}

mco_mesh make_box(uint32_t n) {
  const uint32_t side = n + 1;
  uint32_t *id = (uint32_t *)checked_calloc((size_t)side * side * side, sizeof(uint32_t));
  for (size_t i = 0; i < (size_t)side * side * side; ++i) id[i] = MCO_NONE;
  mco_mesh m;
  uint32_t V = side * side * side - (n > 1 ? (n - 1) * (n - 1) * (n - 1) : 0);
  if (mco_mesh_alloc(&m, V, 12 * n * n) != MCO_OK) abort();
  uint32_t count = 0, faces = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = 0; sign < 2; ++sign) {
      int u = (axis + 1) % 3, v = (axis + 2) % 3; /* (u, v, axis) right-handed */
      for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n; ++i) {
          uint32_t corner[4];
          for (int k = 0; k < 4; ++k) {
            uint32_t c[3];
            c[axis] = sign ? n : 0;
            c[u] = i + (k == 1 || k == 2);
            c[v] = j + (k >= 2);
            size_t key = ((size_t)c[0] * side + c[1]) * side + c[2];
            if (id[key] == MCO_NONE) {
              id[key] = count;
              for (int a = 0; a < 3; ++a) m.positions[3 * (size_t)count + a] = 2.0 * c[a] / n - 1;
              ++count;
            }
            corner[k] = id[key];
          }
          /* corners 0 (i, j), 1 (i + 1, j), 2 (i + 1, j + 1), 3 (i, j + 1):
             counter-clockwise seen from +axis */
          uint32_t *t = m.indices + 3 * (size_t)faces;
          if (sign)
            t[0] = corner[0], t[1] = corner[1], t[2] = corner[2], t[3] = corner[0],
            t[4] = corner[2], t[5] = corner[3];
          else
            t[0] = corner[0], t[1] = corner[2], t[2] = corner[1], t[3] = corner[0],
            t[4] = corner[3], t[5] = corner[2];
          faces += 2;
        }
    }
  free(id);
  if (count != V) abort();
  return m;
}

mco_mesh make_icosphere(int subdivisions, double radius) {
  const double t = (1 + sqrt(5.0)) / 2;
  const double p[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                           {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                           {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  static const uint32_t f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  mco_mesh m;
  if (mco_mesh_alloc(&m, 12, 20) != MCO_OK) abort();
  memcpy(m.indices, f, sizeof f);
  for (int i = 0; i < 12; ++i)
    for (int k = 0; k < 3; ++k) m.positions[3 * i + k] = p[i][k];
  for (int s = 0; s < subdivisions; ++s) {
    /* 1-to-4, the midpoint of each edge shared through a table of edges */
    const uint32_t V = m.vertex_count, F = m.face_count;
    uint64_t *key = (uint64_t *)checked_calloc(3 * (size_t)F, sizeof(uint64_t));
    uint32_t *mid = (uint32_t *)checked_calloc(3 * (size_t)F, sizeof(uint32_t));
    mco_mesh next;
    if (mco_mesh_alloc(&next, V + 3 * F / 2, 4 * F) != MCO_OK) abort();
    memcpy(next.positions, m.positions, sizeof(double) * 3 * V);
    uint32_t count = V, used = 0;
    for (uint32_t i = 0; i < F; ++i) {
      uint32_t c[3], e[3];
      memcpy(c, m.indices + 3 * i, sizeof c);
      for (int k = 0; k < 3; ++k) {
        uint64_t want = mco_pair_key(c[k], c[(k + 1) % 3]);
        uint32_t found = MCO_NONE;
        for (uint32_t j = 0; j < used; ++j)
          if (key[j] == want) found = mid[j];
        if (found == MCO_NONE) {
          found = count++;
          for (int a = 0; a < 3; ++a)
            next.positions[3 * (size_t)found + a] =
                0.5 * (m.positions[3 * c[k] + a] + m.positions[3 * c[(k + 1) % 3] + a]);
          key[used] = want, mid[used] = found, ++used;
        }
        e[k] = found;
      }
      uint32_t t4[12] = {c[0], e[0], e[2], e[0], c[1], e[1], e[2], e[1], c[2], e[0], e[1], e[2]};
      memcpy(next.indices + 12 * (size_t)i, t4, sizeof t4);
    }
    free(key);
    free(mid);
    if (count != next.vertex_count) abort();
    mco_mesh_free(&m);
    m = next;
  }
  for (uint32_t v = 0; v < m.vertex_count; ++v) {
    double *q = m.positions + 3 * (size_t)v, r = sqrt(mco_dot3(q, q));
    for (int k = 0; k < 3; ++k) q[k] *= radius / r;
  }
  return m;
}

mco_mesh make_cylinder(uint32_t segments, uint32_t rings, double r, double height) {
  mco_mesh m;
  if (mco_mesh_alloc(&m, segments * (rings + 1), 2 * segments * rings) != MCO_OK) abort();
  for (uint32_t j = 0; j <= rings; ++j)
    for (uint32_t i = 0; i < segments; ++i) {
      double a = 2 * MCO_PI * i / segments, *p = m.positions + 3 * (size_t)(j * segments + i);
      p[0] = r * cos(a), p[1] = r * sin(a), p[2] = height * j / rings;
    }
  for (uint32_t j = 0; j < rings; ++j)
    for (uint32_t i = 0; i < segments; ++i) {
      uint32_t a = j * segments + i, b = j * segments + (i + 1) % segments, c = b + segments,
               d = a + segments;
      uint32_t *t = m.indices + 6 * (size_t)(j * segments + i);
      t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
    }
  return m;
}

void append_mesh(mco_mesh *a, const mco_mesh *b, const double *shift) {
  mco_mesh both;
  if (mco_mesh_alloc(&both, a->vertex_count + b->vertex_count, a->face_count + b->face_count) !=
      MCO_OK)
    abort();
  if (a->vertex_count) memcpy(both.positions, a->positions, sizeof(double) * 3 * a->vertex_count);
  if (a->face_count) memcpy(both.indices, a->indices, sizeof(uint32_t) * 3 * a->face_count);
  for (uint32_t v = 0; v < b->vertex_count; ++v)
    for (int k = 0; k < 3; ++k)
      both.positions[3 * ((size_t)a->vertex_count + v) + k] =
          b->positions[3 * (size_t)v + k] + shift[k];
  for (size_t i = 0; i < 3 * (size_t)b->face_count; ++i)
    both.indices[3 * (size_t)a->face_count + i] = b->indices[i] + a->vertex_count;
  mco_mesh_free(a);
  *a = both;
}

int flip_edge(mco_mesh *m, uint32_t a, uint32_t b) {
  uint32_t first = MCO_NONE, second = MCO_NONE, x = 0, y = 0;
  for (uint32_t f = 0; f < m->face_count; ++f)
    for (uint32_t k = 0; k < 3; ++k) {
      uint32_t *t = m->indices + 3 * (size_t)f;
      if (t[k] == a && t[(k + 1) % 3] == b) first = f, x = t[(k + 2) % 3];
      if (t[k] == b && t[(k + 1) % 3] == a) second = f, y = t[(k + 2) % 3];
    }
  if (first == MCO_NONE || second == MCO_NONE) return 0;
  uint32_t *p = m->indices + 3 * (size_t)first, *q = m->indices + 3 * (size_t)second;
  p[0] = a, p[1] = y, p[2] = x;
  q[0] = y, q[1] = b, q[2] = x;
  return 1;
}

mco_topology make_topology(const mco_mesh *m) {
  mco_topology t;
  if (mco_topology_build(m, &t) != MCO_OK) abort();
  return t;
}

double face_area(const mco_mesh *m, uint32_t f) {
  const uint32_t *t = m->indices + 3 * (size_t)f;
  return mco_triangle_area(m->positions + 3 * (size_t)t[0], m->positions + 3 * (size_t)t[1],
                           m->positions + 3 * (size_t)t[2]);
}

mco_cluster_input make_cluster_input(const mco_mesh *m, const mco_topology *t) {
  mco_cluster_input in;
  memset(&in, 0, sizeof in);
  double *w = (double *)checked_calloc(m->face_count, sizeof(double));
  double *x = (double *)checked_calloc(3 * (size_t)m->face_count, sizeof(double));
  for (uint32_t f = 0; f < m->face_count; ++f) {
    w[f] = face_area(m, f);
    mco_face_centroid(m, f, x + 3 * (size_t)f);
  }
  in.face_count = m->face_count;
  in.indices = m->indices;
  in.topology = t;
  in.weight = w;
  in.centroid = x;
  in.threads = 1;
  return in;
}

void free_cluster_input(mco_cluster_input *in) {
  free((void *)in->weight);
  free((void *)in->centroid);
}

uint32_t *cluster_hierarchically(const mco_cluster_input *in, const uint32_t *budget,
                                 uint32_t *count) {
  uint32_t *cluster = (uint32_t *)checked_calloc(in->face_count, sizeof(uint32_t));
  if (mco_cluster_init_hierarchical(in, budget, cluster, count) != MCO_OK) abort();
  mco_cluster_progress progress;
  memset(&progress, 0, sizeof progress);
  if (mco_cluster_minimize(in, cluster, *count, 100, &progress) != MCO_OK) abort();
  return cluster;
}

int cluster_connected(const mco_topology *t, const uint32_t *cluster, uint32_t F, uint32_t c) {
  uint32_t *queue = (uint32_t *)checked_calloc(F, sizeof(uint32_t));
  uint8_t *seen = (uint8_t *)checked_calloc(F, 1);
  uint32_t first = MCO_NONE, members = 0, head = 0, tail = 0;
  for (uint32_t f = 0; f < F; ++f)
    if (cluster[f] == c) members++, first = first == MCO_NONE ? f : first;
  if (first != MCO_NONE) queue[tail++] = first, seen[first] = 1;
  while (head < tail) {
    uint32_t g = queue[head++];
    for (int j = 0; j < 3; ++j) {
      uint32_t o = t->opposite[3 * (size_t)g + j];
      if (o == MCO_NONE || seen[o / 3] || cluster[o / 3] != c) continue;
      seen[o / 3] = 1;
      queue[tail++] = o / 3;
    }
  }
  free(queue);
  free(seen);
  return members > 0 && tail == members;
}

/* The sum and the least of the faces' Q. */
static void q_over_faces(const mco_mesh *m, double *sum, double *least) {
  *sum = 0, *least = 1;
  for (uint32_t f = 0; f < m->face_count; ++f) {
    const uint32_t *t = m->indices + 3 * (size_t)f;
    double q, angle;
    mco_triangle_shape(m->positions + 3 * (size_t)t[0], m->positions + 3 * (size_t)t[1],
                       m->positions + 3 * (size_t)t[2], &q, &angle);
    *sum += q;
    *least = q < *least ? q : *least;
  }
}

double smallest_q(const mco_mesh *m) {
  double sum, least;
  q_over_faces(m, &sum, &least);
  return least;
}

double mean_q(const mco_mesh *m) {
  double sum, least;
  q_over_faces(m, &sum, &least);
  return m->face_count ? sum / m->face_count : 0;
}

double smallest_angle(const mco_mesh *m) {
  double least = INFINITY;
  for (uint32_t f = 0; f < m->face_count; ++f) {
    const uint32_t *t = m->indices + 3 * (size_t)f;
    double a = mco_triangle_smallest_angle(m->positions + 3 * (size_t)t[0],
                                           m->positions + 3 * (size_t)t[1],
                                           m->positions + 3 * (size_t)t[2]);
    least = a < least ? a : least;
  }
  return least;
}

double valence6_share(const mco_mesh *m) {
  mco_topology t = make_topology(m);
  uint32_t interior = 0, six = 0;
  for (uint32_t v = 0; v < m->vertex_count; ++v) {
    uint32_t k = t.fan_offsets[v + 1] - t.fan_offsets[v];
    if (!k || (t.vertex_flags[v] & (MCO_VERTEX_BOUNDARY | MCO_VERTEX_MULTI_FAN))) continue;
    ++interior;
    six += k == 6;
  }
  mco_topology_free(&t);
  return interior ? (double)six / interior : 0;
}

int edges_manifold(const mco_mesh *m, uint32_t *edge_count) {
  size_t H = 3 * (size_t)m->face_count;
  uint64_t *d = (uint64_t *)checked_calloc(H, sizeof(uint64_t));
  uint64_t *u = (uint64_t *)checked_calloc(H, sizeof(uint64_t));
  for (size_t h = 0; h < H; ++h) {
    uint32_t a = m->indices[h], b = m->indices[h - h % 3 + (h % 3 + 1) % 3];
    d[h] = ((uint64_t)a << 32) | b;
    u[h] = mco_pair_key(a, b);
  }
  qsort(d, H, sizeof(uint64_t), mco_compare_u64);
  qsort(u, H, sizeof(uint64_t), mco_compare_u64);
  int ok = 1;
  uint32_t edges = 0;
  for (size_t h = 0; h < H; ++h) {
    if (h && d[h] == d[h - 1]) ok = 0;
    if (h > 1 && u[h] == u[h - 2]) ok = 0;
    edges += !h || u[h] != u[h - 1];
  }
  free(d);
  free(u);
  if (edge_count) *edge_count = edges;
  return ok;
}

void valences(const mco_mesh *m, uint32_t *valence) {
  size_t H = 3 * (size_t)m->face_count;
  uint64_t *u = (uint64_t *)checked_calloc(H, sizeof(uint64_t));
  for (size_t h = 0; h < H; ++h)
    u[h] = mco_pair_key(m->indices[h], m->indices[h - h % 3 + (h % 3 + 1) % 3]) - 1;
  qsort(u, H, sizeof(uint64_t), mco_compare_u64);
  memset(valence, 0, sizeof(uint32_t) * m->vertex_count);
  for (size_t h = 0; h < H; ++h)
    if (!h || u[h] != u[h - 1]) valence[u[h] >> 32]++, valence[(uint32_t)u[h]]++;
  free(u);
}

double distance2_to_faces(const mco_mesh *surface, const uint32_t *cluster, uint32_t c,
                          const double *p, double *q) {
  double best = INFINITY, x[3];
  for (uint32_t f = 0; f < surface->face_count; ++f) {
    if (cluster && cluster[f] != c) continue;
    const uint32_t *t = surface->indices + 3 * (size_t)f;
    double d = mco_triangle_closest(p, surface->positions + 3 * (size_t)t[0],
                                    surface->positions + 3 * (size_t)t[1],
                                    surface->positions + 3 * (size_t)t[2], x);
    if (d < best) {
      best = d;
      if (q) memcpy(q, x, sizeof x);
    }
  }
  return best;
}

void cluster_centroid(const mco_mesh *m, const uint32_t *cluster, const double *weight, uint32_t c,
                      double *z) {
  double total = 0;
  z[0] = z[1] = z[2] = 0;
  for (uint32_t f = 0; f < m->face_count; ++f) {
    if (cluster[f] != c) continue;
    double x[3];
    mco_face_centroid(m, f, x);
    for (int k = 0; k < 3; ++k) z[k] += weight[f] * x[k];
    total += weight[f];
  }
  for (int k = 0; k < 3; ++k) z[k] /= total > 0 ? total : 1;
}

/* ---- real meshes for the clusterings' tests ---- */

int clusters_connected(const mco_topology *t, const uint32_t *cluster, uint32_t F, uint32_t n) {
  uint32_t *seen = (uint32_t *)calloc(n + 1, sizeof(uint32_t));
  uint32_t *queue = (uint32_t *)malloc(sizeof(uint32_t) * (F + 1));
  uint8_t *done = (uint8_t *)calloc(F + 1, 1);
  int ok = 1;
  for (uint32_t f = 0; f < F && ok; ++f) {
    uint32_t c = cluster[f];
    if (c == MCO_NONE || done[f]) continue;
    if (seen[c]) ok = 0; /* a second piece of the same cluster */
    seen[c] = 1;
    uint32_t head = 0, tail = 0;
    queue[tail++] = f;
    done[f] = 1;
    while (head < tail) {
      uint32_t g = queue[head++];
      for (int j = 0; j < 3; ++j) {
        uint32_t o = t->opposite[3 * g + j];
        if (o == MCO_NONE || done[o / 3] || cluster[o / 3] != c) continue;
        done[o / 3] = 1;
        queue[tail++] = o / 3;
      }
    }
  }
  for (uint32_t c = 0; c < n && ok; ++c) ok = seen[c] != 0; /* none empty */
  free(seen);
  free(queue);
  free(done);
  return ok;
}

void change_clusters(const mco_topology *t, uint32_t F, uint32_t *cluster, uint32_t *count,
                     int changes, int split, uint64_t *x) {
  for (int k = 0; k < changes; ++k) {
    uint64_t r = next_random(x);
    uint32_t f = (uint32_t)(r % F), o = t->opposite[3 * f + (uint32_t)(r >> 40) % 3];
    if (o != MCO_NONE && cluster[f] != MCO_NONE && cluster[o / 3] != MCO_NONE)
      cluster[f] = cluster[o / 3];
  }
  if (!split) return;
  uint32_t f = (uint32_t)(next_random(x) % F);
  if (cluster[f] == MCO_NONE) return;
  cluster[f] = *count;
  for (uint32_t j = 0; j < 3; ++j) {
    uint32_t o = t->opposite[3 * f + j];
    if (o != MCO_NONE && cluster[o / 3] != MCO_NONE) cluster[o / 3] = *count;
  }
  ++*count;
}

const char *const real_clustering_names[REAL_CLUSTERINGS] = {
    "bunny_lowpoly", "fandisk", "eight", "blobby_3cc", "bunny", "spider_dirty"};
const uint32_t real_clustering_sizes[REAL_CLUSTERINGS] = {200, 1000, 80, 100, 2000, 60};

mco_result real_clustering_load(real_clustering *r, const char *data_dir, const char *name,
                                uint32_t n) {
  memset(r, 0, sizeof *r);
  char path[1024];
  snprintf(path, sizeof path, "%s/meshes/%s.ply", data_dir, name);
  mco_error e;
  mco_result res = mco_read(path, &r->raw, &e);
  if (res == MCO_OK)
    res = mco_clean_topology(&r->raw, NULL, &r->mesh, &r->report, &r->topology, NULL);
  if (res != MCO_OK) {
    fprintf(stderr, "%s: cannot be read and cleaned (%s)\n", path, mco_result_string(res));
    return res;
  }
  const mco_mesh *m = &r->mesh;
  uint32_t F = m->face_count, C = r->topology.component_count;
  r->weight = (double *)checked_calloc(F, sizeof(double));
  r->centroid = (double *)checked_calloc(3 * (size_t)F, sizeof(double));
  r->area = (double *)checked_calloc(C, sizeof(double));
  r->closed = (uint8_t *)checked_calloc(C, 1);
  r->budget = (uint32_t *)checked_calloc(C, sizeof(uint32_t));
  double centre[3], mean = r->report.result.area / F;
  for (int k = 0; k < 3; ++k)
    centre[k] = 0.5 * (r->report.result.bbox_min[k] + r->report.result.bbox_max[k]);
  for (uint32_t f = 0; f < F; ++f) {
    const double *a = mco_face_vertex(m, f, 0), *b = mco_face_vertex(m, f, 1),
                 *c = mco_face_vertex(m, f, 2);
    double w = mco_triangle_area(a, b, c);
    r->weight[f] = w > 1e-9 * mean ? w : 1e-9 * mean;
    for (int k = 0; k < 3; ++k) r->centroid[3 * f + k] = (a[k] + b[k] + c[k]) / 3 - centre[k];
    r->area[r->topology.face_component[f]] += w;
  }
  for (uint32_t c = 0; c < C; ++c) r->closed[c] = r->report.components[c].boundary_loops == 0;
  r->n = n;
  r->budget_result = mco_cluster_budget(r->area, r->closed, C, n, r->budget);
  mco_cluster_input in = {F,    m->indices, &r->topology, r->weight, r->centroid, 0,    NULL, 1,
                          NULL, NULL,       NULL,         NULL,      NULL,        NULL, 0};
  r->in = in;
  return MCO_OK;
}

void real_clustering_free(real_clustering *r) {
  free(r->weight);
  free(r->centroid);
  free(r->area);
  free(r->closed);
  free(r->budget);
  mco_topology_free(&r->topology);
  mco_clean_report_free(&r->report);
  mco_mesh_free(&r->mesh);
  mco_mesh_free(&r->raw);
  memset(r, 0, sizeof *r);
}
