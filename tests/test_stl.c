/*
 * Tests of the STL reader (io/stl.c): ASCII and binary, told apart by content.
 */
#include "check.h"
#include "fixtures.h"
#include "io/io.h"

#include <string.h>

static void test_stl_ascii_and_binary(void) {
  const char *text =
      "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 "
      "0\n"
      "  endloop\n endfacet\nendsolid t\n";
  mco_mesh a, b;
  mco_error e;
  CHECK(read_text(text, MCO_FORMAT_STL, &a, &e) == MCO_OK);
  CHECK_EQ_U(a.face_count, 1);
  CHECK_EQ_U(a.vertex_count, 3);
  /* a binary file whose header starts with "solid" */
  uint8_t bin[84 + 50];
  memset(bin, 0, sizeof bin);
  memcpy(bin, "solid but binary", 16);
  uint32_t count = 1;
  memcpy(bin + 80, &count, 4);
  float tri[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  memcpy(bin + 84, tri, 48);
  CHECK(mco_read_memory(bin, sizeof bin, MCO_FORMAT_STL, 0, "bin", &b, &e) == MCO_OK);
  CHECK(b.face_count == 1 && memcmp(a.positions, b.positions, 9 * 8) == 0);
  mco_mesh_free(&a);
  mco_mesh_free(&b);
  /* count that disagrees with the size */
  count = 2;
  memcpy(bin + 80, &count, 4);
  CHECK(mco_read_memory(bin, sizeof bin, MCO_FORMAT_STL, 0, "bin", &b, &e) == MCO_ERROR_PARSE);
  CHECK_EQ_I(e.offset, 80);
}

int main(void) {
  RUN(test_stl_ascii_and_binary);
  FINISH();
}
