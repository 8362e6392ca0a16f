/*
 * The built-in default mesh: a closed genus-2 surface (two tori blended
 * into a thick figure eight, with small bumps), extracted by
 * marching tetrahedra (each grid cube split into the six Kuhn tetrahedra,
 * which match across cube faces) over a jittered grid whose spacing varies
 * sevenfold along x and y. The result looks like a scan: triangles of very
 * different sizes and shapes, slivers included, irregular valences, one
 * consistently oriented closed manifold component of genus 2.
 */
#include "mesh/mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Two tori of tube radius 0.35 around rings of radius 1 centred at x = -1
   and x = +1, which touch at the origin, blended by a smooth minimum: a
   thick figure eight, genus 2, with small bumps. Negative inside. */
static double torus(double x, double y, double z) {
  double q = sqrt(x * x + y * y) - 1.0;
  return sqrt(q * q + z * z) - 0.35;
}

static double field(double x, double y, double z) {
  double a = torus(x + 1, y, z), b = torus(x - 1, y, z);
  const double k = 0.25; /* polynomial smooth minimum */
  double h = 0.5 + 0.5 * (b - a) / k;
  h = h < 0 ? 0 : h > 1 ? 1 : h;
  double d = b + (a - b) * h - k * h * (1 - h);
  return d - 0.012 * sin(9 * x) * sin(8 * y + 1) * cos(11 * z);
}

static double unit_random(uint64_t seed, uint64_t key) {
  return (double)(mco_splitmix64(seed ^ mco_splitmix64(key)) >> 11) * (1.0 / 9007199254740992.0);
}

/* warped coordinate: spacing proportional to 1 + 0.75 cos(2 pi u + phase) */
static double warp(double u, double phase) {
  return u + 0.75 * (sin(2 * MCO_PI * u + phase) - sin(phase)) / (2 * MCO_PI);
}

typedef struct demo_state {
  mco_pair_table edge_vertices; /* per grid edge with a vertex: that vertex + 1 */
  mco_builder b;
  const double *node_pos; /* 3 per grid node */
  const double *node_val;
} demo_state;

/* The vertex on grid edge (i, j), created on first use. MCO_NONE on no memory. */
static uint32_t edge_vertex(demo_state *s, uint32_t i, uint32_t j) {
  uint32_t *known = mco_pair_counts(&s->edge_vertices, mco_pair_key(i, j));
  if (!known) return MCO_NONE;
  if (*known) return *known - 1;
  if (!mco_vec_f64_grow(&s->b.positions, 3)) return MCO_NONE;
  double a = s->node_val[i], c = s->node_val[j];
  double t = a / (a - c);
  const double *p = s->node_pos + 3 * (size_t)i, *q = s->node_pos + 3 * (size_t)j;
  double *out = s->b.positions.data + s->b.positions.size;
  for (int k = 0; k < 3; ++k) out[k] = p[k] + t * (q[k] - p[k]);
  uint32_t id = (uint32_t)(s->b.positions.size / 3);
  s->b.positions.size += 3;
  *known = id + 1;
  return id;
}

/* Emits triangle (a, b, c), turned so that its normal points from node
   `inside` towards node `outside`. */
static int emit(demo_state *s, uint32_t a, uint32_t b, uint32_t c, uint32_t inside,
                uint32_t outside) {
  if (a == MCO_NONE || b == MCO_NONE || c == MCO_NONE) return 0;
  if (!mco_vec_u32_grow(&s->b.indices, 3)) return 0;
  const double *P = s->b.positions.data;
  const double *pa = P + 3 * (size_t)a, *pb = P + 3 * (size_t)b, *pc = P + 3 * (size_t)c;
  double u[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
  double v[3] = {pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]};
  double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double *pi = s->node_pos + 3 * (size_t)inside, *po = s->node_pos + 3 * (size_t)outside;
  double d = n[0] * (po[0] - pi[0]) + n[1] * (po[1] - pi[1]) + n[2] * (po[2] - pi[2]);
  uint32_t *out = s->b.indices.data + s->b.indices.size;
  out[0] = a;
  out[1] = d >= 0 ? b : c;
  out[2] = d >= 0 ? c : b;
  s->b.indices.size += 3;
  return 1;
}

static int march_tet(demo_state *s, const uint32_t *node) {
  uint32_t in[4], out[4];
  int ni = 0, no = 0;
  for (int k = 0; k < 4; ++k) {
    if (s->node_val[node[k]] < 0)
      in[ni++] = node[k];
    else
      out[no++] = node[k];
  }
  if (ni == 0 || no == 0) return 1;
  if (ni == 1 || no == 1) {
    uint32_t apex = ni == 1 ? in[0] : out[0];
    const uint32_t *others = ni == 1 ? out : in;
    uint32_t inside = ni == 1 ? apex : others[0], outside = ni == 1 ? others[0] : apex;
    /* one after the other (the order of a call's arguments is the
       compiler's): the vertices numbered the same by every build */
    uint32_t c = edge_vertex(s, apex, others[2]), b = edge_vertex(s, apex, others[1]);
    uint32_t a = edge_vertex(s, apex, others[0]);
    return emit(s, a, b, c, inside, outside);
  }
  /* two inside, two outside: the quad ac, ad, bd, bc */
  uint32_t ac = edge_vertex(s, in[0], out[0]), ad = edge_vertex(s, in[0], out[1]);
  uint32_t bd = edge_vertex(s, in[1], out[1]), bc = edge_vertex(s, in[1], out[0]);
  return emit(s, ac, ad, bd, in[0], out[0]) && emit(s, ac, bd, bc, in[0], out[0]);
}

mco_result mco_demo_mesh(const mco_demo_options *options, mco_mesh *mesh) {
  if (!mesh) return MCO_ERROR_INVALID_ARGUMENT;
  memset(mesh, 0, sizeof *mesh);
  uint32_t res = options && options->resolution ? options->resolution : MCO_DEFAULT_DEMO_RESOLUTION;
  uint64_t seed = options ? options->seed : 0;
  if (res < MCO_MIN_DEMO_RESOLUTION || res > MCO_MAX_DEMO_RESOLUTION)
    return MCO_ERROR_INVALID_ARGUMENT;
  const double x0 = -2.5, x1 = 2.5, y0 = -1.5, y1 = 1.5, z0 = -0.5, z1 = 0.5;
  uint32_t nx = res, ny = (uint32_t)ceil(res * (y1 - y0) / (x1 - x0)) + 1;
  uint32_t nz = (uint32_t)ceil(res * (z1 - z0) / (x1 - x0)) + 2;
  size_t nodes = (size_t)(nx + 1) * (ny + 1) * (nz + 1);
  double *pos = (double *)mco_alloc_array(nodes * 3, sizeof(double));
  double *val = (double *)mco_alloc_array(nodes, sizeof(double));
  demo_state s;
  memset(&s, 0, sizeof s);
  if (!pos || !val || !mco_pair_table_init(&s.edge_vertices, 1, (size_t)1 << 16)) {
    free(pos);
    free(val);
    mco_pair_table_free(&s.edge_vertices);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  double hx = (x1 - x0) / nx, hy = (y1 - y0) / ny, hz = (z1 - z0) / nz;
  for (uint32_t k = 0; k <= nz; ++k)
    for (uint32_t j = 0; j <= ny; ++j)
      for (uint32_t i = 0; i <= nx; ++i) {
        size_t n = ((size_t)k * (ny + 1) + j) * (nx + 1) + i;
        int border = i == 0 || j == 0 || k == 0 || i == nx || j == ny || k == nz;
        double jit[3] = {0, 0, 0};
        if (!border)
          for (int c = 0; c < 3; ++c)
            jit[c] = 0.3 * (unit_random(seed, 3 * (uint64_t)n + (uint64_t)c) - 0.5);
        double u = ((double)i + jit[0]) / nx, w = ((double)j + jit[1]) / ny;
        double x = x0 + (x1 - x0) * warp(u, 0.7), y = y0 + (y1 - y0) * warp(w, 2.1);
        double z = z0 + hz * ((double)k + jit[2]);
        pos[3 * n] = x, pos[3 * n + 1] = y, pos[3 * n + 2] = z;
        double f = field(x, y, z);
        val[n] = f == 0 ? 1e-300 : f;
      }
  (void)hx;
  (void)hy;
  s.node_pos = pos;
  s.node_val = val;
  static const int kuhn[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  int ok = 1;
  for (uint32_t k = 0; k < nz && ok; ++k)
    for (uint32_t j = 0; j < ny && ok; ++j)
      for (uint32_t i = 0; i < nx && ok; ++i) {
        uint32_t corner[8];
        for (int c = 0; c < 8; ++c)
          corner[c] =
              (uint32_t)((((size_t)k + ((c >> 2) & 1)) * (ny + 1) + j + ((c >> 1) & 1)) * (nx + 1) +
                         i + (c & 1));
        for (int t = 0; t < 6 && ok; ++t) {
          int a = kuhn[t][0], b = a | kuhn[t][1];
          uint32_t tet[4] = {corner[0], corner[a], corner[b], corner[7]};
          ok = march_tet(&s, tet);
        }
      }
  free(pos);
  free(val);
  mco_pair_table_free(&s.edge_vertices);
  if (!ok) {
    mco_builder_free(&s.b);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  return mco_builder_finish(&s.b, mesh, "demo", NULL);
}
