/*
 * Tests of the report page (report/html_report.c): one self-contained file of the
 * run, written atomically, refused without the clusters.
 */
#define _GNU_SOURCE
#include "check.h"
#include "fixtures.h"
#include "report/report.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* mco_write_report_html on a small coarsening: one page with four PNG data
   URIs and the SVG charts; without the clusters it refuses; into a missing
   folder it fails and leaves nothing. */
static void test_report_html(void) {
  char dir[] = "/tmp/mco-test-XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  mco_demo_options d = {24, 1};
  mco_mesh input, output;
  CHECK(mco_demo_mesh(&d, &input) == MCO_OK);
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = 60;
  o.keep_clusters = 1;
  mco_coarsen_report r;
  CHECK(mco_coarsen(&input, &o, &output, &r) == MCO_OK);
  char path[256];
  snprintf(path, sizeof path, "%s/r.html", dir);
  mco_coarsen_json_extras x = {"in/demo.ply", "out.ply", NULL, "60", 0.1, 0.2, 0};
  mco_error e;
  CHECK(mco_write_report_html(path, &input, &output, &r, &o, &x, &e) == MCO_OK);
  FILE *f = fopen(path, "rb");
  static char page[4 << 20];
  size_t size = f ? fread(page, 1, sizeof page - 1, f) : 0;
  if (f) fclose(f);
  page[size] = 0;
  int images = 0, svgs = 0;
  for (const char *p = page; (p = strstr(p, "data:image/png;base64,")); ++p) ++images;
  for (const char *p = page; (p = strstr(p, "<svg")); ++p) ++svgs;
  CHECK_EQ_U(images, 4);
  CHECK(svgs >= 4);
  CHECK(strstr(page, "<title>demo.ply to 60 vertices") != NULL);
  CHECK(strstr(page, "http") == NULL && strstr(page, "<script") == NULL);
  CHECK(strstr(page, "</html>") != NULL);
  snprintf(path, sizeof path, "%s/missing/r.html", dir);
  CHECK(mco_write_report_html(path, &input, &output, &r, &o, &x, &e) == MCO_ERROR_WRITE);
  CHECK(strstr(e.file, "missing/r.html") != NULL);
  mco_coarsen_report without = r;
  without.face_cluster = NULL;
  snprintf(path, sizeof path, "%s/n.html", dir);
  CHECK(mco_write_report_html(path, &input, &output, &without, &o, &x, &e) ==
        MCO_ERROR_INVALID_ARGUMENT);
  CHECK(access(path, F_OK) != 0);
  mco_coarsen_report_free(&r);
  mco_mesh_free(&input);
  mco_mesh_free(&output);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "ls -A %s | grep -c tmp- >/dev/null && exit 1; rm -rf %s", dir, dir);
  CHECK(system(cmd) == 0);
}

int main(void) {
  RUN(test_report_html);
  FINISH();
}
