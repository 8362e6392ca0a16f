/*
 * Tests of the topology of a cleaned mesh (mesh/topology.c): genus per component,
 * vertex fans in counter-clockwise order.
 */
#include "check.h"
#include "fixtures.h"
#include "mesh/mesh.h"

#include <math.h>
#include <string.h>

static void test_torus_genus(void) {
  mco_mesh m;
  make_torus_tube(2, 1, 24, 12, &m);
  mco_mesh clean;
  mco_clean_report rep;
  CHECK(mco_clean(&m, NULL, &clean, &rep) == MCO_OK);
  CHECK_EQ_U(rep.component_count, 1);
  CHECK_EQ_I(rep.components[0].euler_characteristic, 0);
  CHECK_EQ_I(rep.components[0].genus, 1);
  CHECK_EQ_U(rep.components[0].boundary_loops, 0);
  mco_component *list = NULL;
  uint32_t count = 0;
  CHECK(mco_mesh_components(&clean, &list, &count) == MCO_OK);
  CHECK_EQ_U(count, 1);
  if (count == 1) CHECK(memcmp(list, rep.components, sizeof *list) == 0);
  mco_free(list);
  mco_clean_report_free(&rep);
  mco_mesh_free(&clean);
  mco_mesh_free(&m);
}

static void test_fans_are_ordered(void) {
  /* a hexagon fan around vertex 0 (closed) and a half fan (open) */
  double p[3 * 8];
  p[0] = p[1] = p[2] = 0;
  for (int i = 0; i < 6; ++i)
    p[3 * (i + 1)] = cos(MCO_PI * i / 3), p[3 * (i + 1) + 1] = sin(MCO_PI * i / 3),
               p[3 * (i + 1) + 2] = 0;
  uint32_t f[18];
  const int order[6] = {3, 0, 5, 1, 4, 2}; /* faces stored out of order */
  for (int i = 0; i < 6; ++i) {
    int s = order[i];
    f[3 * i] = 0, f[3 * i + 1] = (uint32_t)(1 + s), f[3 * i + 2] = (uint32_t)(1 + (s + 1) % 6);
  }
  mco_mesh m = make_mesh(p, 7, f, 6);
  mco_topology t;
  CHECK(mco_topology_build(&m, &t) == MCO_OK);
  CHECK_EQ_U(t.fan_offsets[1] - t.fan_offsets[0], 6);
  CHECK(!(t.vertex_flags[0] & MCO_VERTEX_BOUNDARY));
  for (uint32_t i = 0; i < 6; ++i) {
    /* consecutive faces: the second starts where the first ends (counter-clockwise) */
    uint32_t a = t.fan_faces[t.fan_offsets[0] + i], b = t.fan_faces[t.fan_offsets[0] + (i + 1) % 6];
    CHECK(m.indices[3 * a + 2] == m.indices[3 * b + 1]);
  }
  mco_topology_free(&t);
  mco_mesh_free(&m);
  /* keep the four sectors 0..3 (stored as faces 0, 1, 3 and 5): vertex 0
     becomes a boundary vertex with one open fan, starting at sector 0 */
  uint32_t g[12];
  const int kept[4] = {0, 1, 3, 5};
  for (int i = 0; i < 4; ++i) memcpy(g + 3 * i, f + 3 * kept[i], 3 * sizeof(uint32_t));
  m = make_mesh(p, 7, g, 4);
  CHECK(mco_topology_build(&m, &t) == MCO_OK);
  CHECK(t.vertex_flags[0] & MCO_VERTEX_BOUNDARY);
  CHECK(!(t.vertex_flags[0] & MCO_VERTEX_MULTI_FAN));
  uint32_t first = t.fan_faces[t.fan_offsets[0]];
  CHECK_EQ_U(m.indices[3 * first + 1], 1); /* sector 0 */
  /* the first face's edge leaving vertex 0 is a boundary */
  CHECK(t.opposite[3 * first] == MCO_NONE);
  mco_topology_free(&t);
  mco_mesh_free(&m);
  /* the sectors 3, 0, 5, 1 (the first four faces stored): two fans at vertex 0 */
  memcpy(g, f, sizeof g);
  m = make_mesh(p, 7, g, 4);
  CHECK(mco_topology_build(&m, &t) == MCO_OK);
  CHECK(t.vertex_flags[0] & MCO_VERTEX_MULTI_FAN);
  mco_topology_free(&t);
  mco_mesh_free(&m);
}

int main(void) {
  RUN(test_torus_genus);
  RUN(test_fans_are_ordered);
  FINISH();
}
