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

/* mco_write_memory gives the bytes mco_write puts in the file, for each
   format; refuses gzip, a missing format and a bad index */
static void test_write_memory(void) {
  char dir[] = "/tmp/mco-test-XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  mco_mesh m;
  make_torus_tube(2, 1, 10, 6, &m);
  m.positions[0] = 0.1;
  const char *names[] = {"t.ply", "t.obj", "t.off", "t.stl"};
  for (int i = 0; i < 4; ++i) {
    char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    mco_error e;
    mco_write_options opt = {(mco_format)(MCO_FORMAT_PLY + i), 0, 0, NULL};
    CHECK(mco_write(path, &m, &opt, &e) == MCO_OK);
    void *data = NULL;
    size_t size = 0;
    CHECK(mco_write_memory(&m, &opt, &data, &size, &e) == MCO_OK);
    FILE *f = fopen(path, "rb");
    CHECK(f != NULL);
    char *file = (char *)malloc(size + 1);
    size_t got = f ? fread(file, 1, size + 1, f) : 0;
    if (f) fclose(f);
    CHECK(got == size && memcmp(file, data, size) == 0);
    free(file);
    mco_free(data);
  }
  mco_error e;
  void *data = (void *)1;
  size_t size = 7;
  mco_write_options gz = {MCO_FORMAT_PLY, 0, 1, NULL};
  CHECK(mco_write_memory(&m, &gz, &data, &size, &e) == MCO_ERROR_INVALID_ARGUMENT);
  CHECK(data == NULL && size == 0);
  CHECK(mco_write_memory(&m, NULL, &data, &size, &e) == MCO_ERROR_UNKNOWN_FORMAT);
  mco_write_options ply = {MCO_FORMAT_PLY, 0, 0, NULL};
  m.indices[4] = m.vertex_count;
  CHECK(mco_write_memory(&m, &ply, &data, &size, &e) == MCO_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(e.message, "face 1 uses vertex") != NULL);
  m.indices[4] = 0;
  /* bigger than the first buffer (64 KiB): the buffer grows */
  mco_mesh big;
  make_torus_tube(2, 1, 200, 100, &big);
  mco_write_options obj = {MCO_FORMAT_OBJ, 0, 0, NULL};
  CHECK(mco_write_memory(&big, &obj, &data, &size, &e) == MCO_OK);
  mco_mesh back;
  CHECK(size > 1000000 &&
        mco_read_memory(data, size, MCO_FORMAT_OBJ, 0, "big", &back, &e) == MCO_OK);
  CHECK(back.vertex_count == big.vertex_count &&
        memcmp(back.positions, big.positions, 3 * 8 * (size_t)big.vertex_count) == 0 &&
        memcmp(back.indices, big.indices, 3 * 4 * (size_t)big.face_count) == 0);
  mco_free(data);
  mco_mesh_free(&back);
  mco_mesh_free(&big);
  mco_mesh_free(&m);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  CHECK(system(cmd) == 0);
}

int main(void) {
  RUN(test_write_memory);
  RUN(test_gzip_input);
  RUN(test_format_detection);
  RUN(test_writers_round_trip_and_replace_atomically);
  FINISH();
}
