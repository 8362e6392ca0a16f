/*
 * Tests of file access (io/file.c, io/output.c): gzip input, the format from the
 * extension, every writer round-tripped and replacing a file atomically.
 */
#define _GNU_SOURCE
#include "check.h"
#include "fixtures.h"
#include "io/io.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zlib.h>

static void test_gzip_input(void) {
  const char *text = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  uint8_t packed[512];
  z_stream z;
  memset(&z, 0, sizeof z);
  CHECK(deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) == Z_OK);
  z.next_in = (Bytef *)text;
  z.avail_in = (uInt)strlen(text);
  z.next_out = packed;
  z.avail_out = sizeof packed;
  CHECK(deflate(&z, Z_FINISH) == Z_STREAM_END);
  size_t n = sizeof packed - z.avail_out;
  deflateEnd(&z);
  mco_mesh m;
  mco_error e;
  CHECK(mco_read_memory(packed, n, MCO_FORMAT_OFF, 1, "x.off.gz", &m, &e) == MCO_OK);
  CHECK_EQ_U(m.face_count, 1);
  mco_mesh_free(&m);
  CHECK(mco_read_memory(packed, n - 5, MCO_FORMAT_OFF, 1, "x.off.gz", &m, &e) == MCO_ERROR_PARSE);
  CHECK(mco_read_memory(text, strlen(text), MCO_FORMAT_OFF, 1, "x.off.gz", &m, &e) ==
        MCO_ERROR_PARSE);
}

static void test_format_detection(void) {
  int gz = 0;
  CHECK(mco_format_from_path("a/b.STL", &gz) == MCO_FORMAT_STL && gz == 0);
  CHECK(mco_format_from_path("b.Ply.GZ", &gz) == MCO_FORMAT_PLY && gz == 1);
  CHECK(mco_format_from_path("b.obj", NULL) == MCO_FORMAT_OBJ);
  CHECK(mco_format_from_path("b.off.gz", NULL) == MCO_FORMAT_OFF);
  CHECK(mco_format_from_path("b.xyz", NULL) == MCO_FORMAT_UNKNOWN);
  CHECK(mco_format_from_path("ply", NULL) == MCO_FORMAT_UNKNOWN);
  mco_mesh m;
  mco_error e;
  CHECK(mco_read("/nonexistent/file.ply", &m, &e) == MCO_ERROR_OPEN);
  CHECK(strstr(e.file, "file.ply") != NULL);
  CHECK(mco_read("/tmp", &m, &e) == MCO_ERROR_UNKNOWN_FORMAT);
  char text[1200];
  mco_error_format(&e, text, sizeof text);
  CHECK(strstr(text, "/tmp") != NULL);
}

static void test_writers_round_trip_and_replace_atomically(void) {
  char dir[] = "/tmp/mco-test-XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  mco_mesh m;
  make_torus_tube(2, 1, 10, 6, &m);
  m.positions[0] = 0.1; /* a value that is not a float: double output */
  const char *names[] = {"t.ply", "t.obj", "t.off", "t.ply.gz", "t.OBJ.gz"};
  for (int i = 0; i < 5; ++i) {
    char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    mco_error e;
    CHECK(mco_write(path, &m, NULL, &e) == MCO_OK);
    mco_mesh back;
    CHECK(mco_read(path, &back, &e) == MCO_OK);
    CHECK(back.vertex_count == m.vertex_count && back.face_count == m.face_count);
    CHECK(memcmp(back.positions, m.positions, 3 * 8 * m.vertex_count) == 0);
    CHECK(memcmp(back.indices, m.indices, 3 * 4 * m.face_count) == 0);
    mco_mesh_free(&back);
  }
  /* ascii PLY */
  char path[256];
  snprintf(path, sizeof path, "%s/a.ply", dir);
  mco_write_options opt = {MCO_FORMAT_UNKNOWN, 1, 0, NULL};
  mco_error e;
  CHECK(mco_write(path, &m, &opt, &e) == MCO_OK);
  mco_mesh back;
  CHECK(mco_read(path, &back, &e) == MCO_OK);
  CHECK(back.vertex_count == m.vertex_count &&
        memcmp(back.positions, m.positions, 3 * 8 * m.vertex_count) == 0);
  mco_mesh_free(&back);
  /* a failed write leaves the existing file as it was and no temporary */
  struct stat before, after;
  CHECK(stat(path, &before) == 0);
  m.indices[0] = 9999;
  CHECK(mco_write(path, &m, &opt, &e) == MCO_ERROR_INVALID_ARGUMENT);
  CHECK(stat(path, &after) == 0 && after.st_size == before.st_size &&
        after.st_mtime == before.st_mtime);
  m.indices[0] = 0;
  CHECK(mco_write("/nonexistent-dir/x.ply", &m, NULL, &e) == MCO_ERROR_WRITE);
  CHECK(mco_write("x.unknown", &m, NULL, &e) == MCO_ERROR_UNKNOWN_FORMAT);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "ls -A %s | grep -c tmp- >/dev/null && exit 1; rm -rf %s", dir, dir);
  CHECK(system(cmd) == 0);
  mco_mesh_free(&m);
}

int main(void) {
  RUN(test_gzip_input);
  RUN(test_format_detection);
  RUN(test_writers_round_trip_and_replace_atomically);
  FINISH();
}
