/*
 * Tests of the PLY reader and writer (io/ply.c): ASCII with extra elements and
 * properties, binary of either byte order, triangle strips and their
 * orientation, integer face properties read back.
 */
#define _GNU_SOURCE
#include "check.h"
#include "fixtures.h"
#include "io/io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static size_t build_binary_ply(uint8_t *out, int big_endian, int strips) {
  size_t n = (size_t)sprintf(
      (char *)out,
      "ply\nformat %s 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement %s 1\nproperty list %s int vertex_indices\nend_header\n",
      big_endian ? "binary_big_endian" : "binary_little_endian", strips ? "tristrips" : "face",
      strips ? "int" : "uchar");
  const float p[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  for (int i = 0; i < 12; ++i) {
    uint8_t b[4];
    memcpy(b, &p[i], 4);
    for (int k = 0; k < 4; ++k) out[n++] = big_endian ? b[3 - k] : b[k];
  }
  const int32_t list_face[] = {4, 0, 1, 2, 3};
  const int32_t list_strip[] = {5, 0, 1, 3, -1, 2};
  const int32_t *list = strips ? list_strip : list_face;
  for (int i = 0; i < 5 + strips; ++i) {
    if (i == 0 && !strips) {
      out[n++] = 4;
      continue;
    }
    uint8_t b[4];
    memcpy(b, &list[i], 4);
    for (int k = 0; k < 4; ++k) out[n++] = big_endian ? b[3 - k] : b[k];
  }
  return n;
}

static void test_ply_ascii_with_extras(void) {
  const char *text =
      "ply\r\nformat ascii 1.0\r\ncomment hi\r\nelement vertex 4\r\nproperty float x\r\n"
      "property uchar red\r\nproperty float y\r\nproperty double z\r\nproperty list uchar int "
      "junk\r\n"
      "element face 1\r\nproperty uchar flags\r\nproperty list uchar uint vertex_index\r\n"
      "element camera 1\r\nproperty float f\r\nend_header\r\n"
      "0 255 0 0 2 7 7\r\n1 0 0 0 0\r\n1 0 1 0.5 0\r\n0 0 1 0.25 1 9\r\n3 4 0 1 2 3\r\n1.5\r\n";
  mco_mesh m;
  mco_error e;
  CHECK(read_text(text, MCO_FORMAT_PLY, &m, &e) == MCO_OK);
  CHECK_EQ_U(m.vertex_count, 4);
  CHECK_EQ_U(m.face_count, 2); /* a quad, fan-triangulated */
  CHECK(m.positions[3 * 2 + 2] == 0.5 && m.positions[3 * 3 + 1] == 1);
  const uint32_t want[] = {0, 1, 2, 0, 2, 3};
  CHECK(memcmp(m.indices, want, sizeof want) == 0);
  mco_mesh_free(&m);
}

static void test_ply_binary_endianness_and_strips(void) {
  uint8_t le[512], be[512], st[512];
  size_t nle = build_binary_ply(le, 0, 0), nbe = build_binary_ply(be, 1, 0),
         nst = build_binary_ply(st, 0, 1);
  mco_mesh a, b, c;
  mco_error e;
  CHECK(mco_read_memory(le, nle, MCO_FORMAT_PLY, 0, "le", &a, &e) == MCO_OK);
  CHECK(mco_read_memory(be, nbe, MCO_FORMAT_PLY, 0, "be", &b, &e) == MCO_OK);
  CHECK_EQ_U(a.face_count, 2);
  CHECK(a.face_count == b.face_count && memcmp(a.indices, b.indices, 6 * 4) == 0);
  CHECK(a.vertex_count == b.vertex_count && memcmp(a.positions, b.positions, 12 * 8) == 0);
  CHECK(mco_read_memory(st, nst, MCO_FORMAT_PLY, 0, "strips", &c, &e) == MCO_OK);
  /* strip 0 1 3: one triangle; the -1 restarts; the single 2 makes none */
  CHECK_EQ_U(c.face_count, 1);
  if (c.face_count == 1) CHECK(c.indices[0] == 0 && c.indices[1] == 1 && c.indices[2] == 3);
  mco_mesh_free(&a);
  mco_mesh_free(&b);
  mco_mesh_free(&c);
  /* truncations of the little-endian file all fail cleanly with an offset */
  for (size_t cut = 0; cut < nle; ++cut) {
    mco_mesh m;
    mco_result r = mco_read_memory(le, cut, MCO_FORMAT_PLY, 0, "cut", &m, &e);
    CHECK(r == MCO_ERROR_PARSE);
    if (r == MCO_OK) mco_mesh_free(&m);
  }
}

static void test_ply_strip_orientation_alternates(void) {
  const char *text =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "element tristrips 1\nproperty list int int vertex_indices\nend_header\n"
      "0 0 0\n0 1 0\n1 0 0\n1 1 0\n2 0 0\n7 0 1 2 3 4 4 4\n";
  mco_mesh m;
  mco_error e;
  CHECK(read_text(text, MCO_FORMAT_PLY, &m, &e) == MCO_OK);
  CHECK_EQ_U(m.face_count, 3);
  const uint32_t want[] = {0, 1, 2, 2, 1, 3, 2, 3, 4};
  if (m.face_count == 3) CHECK(memcmp(m.indices, want, sizeof want) == 0);
  mco_mesh_free(&m);
}

/* mco_read_face_property: the labels mco_write wrote (binary, ascii, gzip)
   come back one per triangle; a polygon's value repeats for each triangle
   of its fan; a file without the property, of another format, with a list
   or real property or a negative value fails naming the file and the
   property. */
static void test_face_property(void) {
  char dir[] = "/tmp/mco-test-XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  mco_mesh m;
  make_torus_tube(2, 1, 10, 6, &m);
  uint32_t *labels = (uint32_t *)malloc(sizeof(uint32_t) * m.face_count);
  if (!labels) abort();
  for (uint32_t f = 0; f < m.face_count; ++f)
    labels[f] = (f * 7919u) % 13u + (f == 3 ? 4000000000u : 0);
  const char *names[] = {"l.ply", "a.ply", "l.ply.gz"};
  char path[256];
  mco_error e;
  for (int i = 0; i < 3; ++i) {
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    mco_write_options o = {MCO_FORMAT_UNKNOWN, i == 1, 0, labels};
    CHECK(mco_write(path, &m, &o, &e) == MCO_OK);
    uint32_t *back = NULL, count = 0;
    CHECK(mco_read_face_property(path, "cluster", &back, &count, &e) == MCO_OK);
    CHECK_EQ_U(count, m.face_count);
    CHECK(back && memcmp(back, labels, sizeof(uint32_t) * m.face_count) == 0);
    mco_free(back);
    /* another property name is missing */
    CHECK(mco_read_face_property(path, "segment", &back, &count, &e) == MCO_ERROR_PARSE);
    CHECK(back == NULL && count == 0);
    CHECK(strstr(e.message, "'segment'") != NULL && strstr(e.file, names[i]) != NULL);
  }
  /* a quad and a triangle, an int property after the indices */
  snprintf(path, sizeof path, "%s/q.ply", dir);
  FILE *f = fopen(path, "w");
  CHECK(f != NULL);
  if (f) {
    fputs(
        "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
        "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
        "property int cluster\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 2 0\n"
        "4 0 1 2 3 7\n3 1 4 2 9\n",
        f);
    fclose(f);
  }
  uint32_t *back = NULL, count = 0;
  CHECK(mco_read_face_property(path, "cluster", &back, &count, &e) == MCO_OK);
  CHECK_EQ_U(count, 3);
  CHECK(back && back[0] == 7 && back[1] == 7 && back[2] == 9);
  mco_free(back);
  /* failures */
  struct {
    const char *name, *text;
  } bad[] = {
      {"neg.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
       "property int cluster\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 -1\n"},
      {"real.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
       "property float cluster\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 1.5\n"},
      {"none.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
       "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
      /* triangle strips beside labelled faces: their triangles have no value */
      {"strips.ply",
       "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
       "property int cluster\nelement tristrips 1\nproperty list int int vertex_indices\n"
       "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2 5\n4 0 1 2 3\n"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    snprintf(path, sizeof path, "%s/%s", dir, bad[i].name);
    f = fopen(path, "w");
    CHECK(f != NULL);
    if (f) {
      fputs(bad[i].text, f);
      fclose(f);
    }
    back = NULL;
    CHECK(mco_read_face_property(path, "cluster", &back, &count, &e) == MCO_ERROR_PARSE);
    CHECK(back == NULL && count == 0);
    CHECK(strstr(e.message, "cluster") != NULL && strstr(e.file, bad[i].name) != NULL);
    if (strcmp(bad[i].name, "strips.ply") == 0) CHECK(strstr(e.message, "2 of its 3") != NULL);
    /* and the mesh itself still reads */
    mco_mesh plain;
    CHECK(mco_read(path, &plain, &e) == MCO_OK);
    mco_mesh_free(&plain);
  }
  CHECK(mco_read_face_property(path, "cluster", NULL, &count, &e) == MCO_ERROR_INVALID_ARGUMENT);
  free(labels);
  mco_mesh_free(&m);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  CHECK(system(cmd) == 0);
}

int main(void) {
  RUN(test_ply_ascii_with_extras);
  RUN(test_ply_binary_endianness_and_strips);
  RUN(test_ply_strip_orientation_alternates);
  RUN(test_face_property);
  FINISH();
}
