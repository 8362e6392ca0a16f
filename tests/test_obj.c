/*
 * Tests of the OBJ reader (io/obj.c): the forms of face records, negative indices,
 * polygons as fans, errors with their line.
 */
#include "check.h"
#include "fixtures.h"
#include "io/io.h"

#include <string.h>

static void test_obj_forms(void) {
  const char *text =
      "# comment\nmtllib x.mtl\nv 0 0 0\nv 1 0 0 1.0\nv 1 1 0 0.5 0.5 0.5\nv 0 1 0\nvt 0 0\nvn 0 0 "
      "1\n"
      "g group\nusemtl m\ns off\nf 1 2 3\nf 1/1 3/1 4/1\nf -4//1 -2//1 -1//1\nf 1/1/1 2/1/1 3/1/1 "
      "4/1/1\nl 1 2\n";
  mco_mesh m;
  mco_error e;
  CHECK(read_text(text, MCO_FORMAT_OBJ, &m, &e) == MCO_OK);
  CHECK_EQ_U(m.vertex_count, 4);
  CHECK_EQ_U(m.face_count, 5);
  const uint32_t want[] = {0, 1, 2, 0, 2, 3, 0, 2, 3, 0, 1, 2, 0, 2, 3};
  if (m.face_count == 5) CHECK(memcmp(m.indices, want, sizeof want) == 0);
  mco_mesh_free(&m);
  CHECK(read_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", MCO_FORMAT_OBJ, &m, &e) ==
        MCO_ERROR_PARSE);
  CHECK_EQ_I(e.line, 4);
  CHECK(read_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", MCO_FORMAT_OBJ, &m, &e) ==
        MCO_ERROR_PARSE);
  CHECK_EQ_I(e.line, 4);
  CHECK(read_text("v 0 0 nan\n", MCO_FORMAT_OBJ, &m, &e) == MCO_ERROR_PARSE);
  CHECK_EQ_I(e.line, 1);
  CHECK(read_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 -5 2\n", MCO_FORMAT_OBJ, &m, &e) ==
        MCO_ERROR_PARSE);
}

int main(void) {
  RUN(test_obj_forms);
  FINISH();
}
