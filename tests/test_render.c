/*
 * Tests of pictures (report/render.c): PNG in memory, colours per face and per
 * label, a fixed frame shared by pictures made apart.
 */
#define _GNU_SOURCE
#include "check.h"
#include "fixtures.h"
#include "report/report.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* mco_render_png_memory gives the bytes mco_render_png writes; face
   colours and a frame change the picture; a bad frame is refused. */
static void test_render_memory(void) {
  char dir[] = "/tmp/mco-test-XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  mco_mesh m;
  make_torus_tube(2, 1, 12, 8, &m);
  const mco_mesh *views[1] = {&m};
  mco_render_options o;
  memset(&o, 0, sizeof o);
  o.width = 64, o.height = 48;
  uint8_t *png = NULL;
  size_t size = 0;
  mco_error e;
  CHECK(mco_render_png_memory(views, NULL, 1, &o, &png, &size, &e) == MCO_OK);
  char path[256];
  snprintf(path, sizeof path, "%s/t.png", dir);
  CHECK(mco_render_png(path, views, NULL, 1, &o, &e) == MCO_OK);
  FILE *f = fopen(path, "rb");
  uint8_t *file = (uint8_t *)malloc(size + 1);
  size_t got = f && file ? fread(file, 1, size + 1, f) : 0;
  if (f) fclose(f);
  CHECK(png && got == size && memcmp(file, png, size) == 0 && memcmp(png + 1, "PNG", 3) == 0);
  uint8_t *colours = (uint8_t *)malloc(3 * (size_t)m.face_count);
  if (!colours || !file) abort();
  for (size_t i = 0; i < 3 * (size_t)m.face_count; ++i) colours[i] = (uint8_t)(i * 37);
  const uint8_t *colour_views[1] = {colours};
  o.face_colours = colour_views;
  uint8_t *coloured = NULL;
  size_t coloured_size = 0;
  CHECK(mco_render_png_memory(views, NULL, 1, &o, &coloured, &coloured_size, &e) == MCO_OK);
  CHECK(coloured && (coloured_size != size || memcmp(coloured, png, size) != 0));
  mco_free(coloured);
  const double frame[6] = {-10, -10, -10, 10, 10, 10}, bad[6] = {1, 0, 0, 0, 1, 1};
  o.face_colours = NULL;
  o.frame = frame;
  CHECK(mco_render_png_memory(views, NULL, 1, &o, &coloured, &coloured_size, &e) == MCO_OK);
  CHECK(coloured && (coloured_size != size || memcmp(coloured, png, size) != 0));
  mco_free(coloured);
  o.frame = bad;
  CHECK(mco_render_png_memory(views, NULL, 1, &o, &coloured, &coloured_size, &e) ==
        MCO_ERROR_INVALID_ARGUMENT);
  CHECK(coloured == NULL && coloured_size == 0);
  mco_free(png);
  free(file);
  free(colours);
  mco_mesh_free(&m);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  CHECK(system(cmd) == 0);
}

int main(void) {
  RUN(test_render_memory);
  FINISH();
}
