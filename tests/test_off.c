/*
 * Tests of the OFF reader (io/off.c): its header forms, comments, polygons, errors
 * with their line.
 */
#include "check.h"
#include "fixtures.h"
#include "io/io.h"

static void test_off_forms(void) {
  const char *text =
      "# made by hand\nOFF 4 2 0\n\n0 0 0\n# a comment\n1 0 0 255 0 0\n1 1 0\n0 1 0\n"
      "4 0 1 2 3 0.5 0.5 0.5\n3 0 2 3\n";
  mco_mesh m;
  mco_error e;
  CHECK(read_text(text, MCO_FORMAT_OFF, &m, &e) == MCO_OK);
  CHECK_EQ_U(m.vertex_count, 4);
  CHECK_EQ_U(m.face_count, 3);
  mco_mesh_free(&m);
  CHECK(read_text("COFF\n3 1\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n",
                  MCO_FORMAT_OFF, &m, &e) == MCO_OK);
  mco_mesh_free(&m);
  CHECK(read_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", MCO_FORMAT_OFF, &m, &e) ==
        MCO_ERROR_PARSE);
  CHECK_EQ_I(e.line, 6);
  CHECK(read_text("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", MCO_FORMAT_OFF, &m, &e) ==
        MCO_ERROR_PARSE);
  CHECK(read_text("OFF\n4000000000 1 0\n0 0 0\n", MCO_FORMAT_OFF, &m, &e) == MCO_ERROR_PARSE);
}

int main(void) {
  RUN(test_off_forms);
  FINISH();
}
