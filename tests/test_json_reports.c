/*
 * Tests of the JSON reports (report/json_reports.c): versioned, paths null when not
 * given, the figures of the structs they describe, valid JSON.
 */
#include "check.h"
#include "fixtures.h"
#include "report/report.h"

#include <stdio.h>
#include <string.h>

static void test_json_reports(void) {
  mco_mesh demo;
  mco_demo_options d = {24, 1};
  CHECK(mco_demo_mesh(&d, &demo) == MCO_OK);
  mco_mesh_stats as_read;
  mco_mesh cleaned;
  mco_clean_report clean;
  mco_result r = mco_mesh_stats_compute(&demo, &as_read);
  if (r == MCO_OK) r = mco_clean(&demo, NULL, &cleaned, &clean);
  char *info = r == MCO_OK ? mco_info_json(NULL, &as_read, &clean, NULL, NULL) : NULL;
  if (r == MCO_OK) {
    mco_clean_report_free(&clean);
    mco_mesh_free(&cleaned);
  }
  CHECK(r == MCO_OK && info);
  if (info) {
    CHECK(brackets_balance(info));
    CHECK(strncmp(info, "{\"json_version\":1,\"file\":null,", 30) == 0);
    CHECK(strstr(info, "\"genus\":2") != NULL);
    char faces[64];
    snprintf(faces, sizeof faces, "\"faces\":%u,", demo.face_count);
    CHECK(strstr(info, faces) != NULL);
  }
  mco_free(info);
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = 40;
  mco_mesh coarse;
  mco_coarsen_report report;
  CHECK(mco_coarsen(&demo, &o, &coarse, &report) == MCO_OK);
  mco_coarsen_json_extras extras = {"in \"x\".ply", NULL, NULL, NULL, 0.5, 0.25, 0};
  char *text = mco_coarsen_json(&report, &o, &coarse, &extras);
  CHECK(text != NULL);
  if (text) {
    CHECK(brackets_balance(text));
    CHECK(strstr(text, "\"file\":\"in \\\"x\\\".ply\",\"output_file\":null") != NULL);
    CHECK(strstr(text, "\"n\":40,") != NULL);
    CHECK(strstr(text, "\"options\":{\"n\":\"40\"") != NULL);
    CHECK(strstr(text, "\"read\":0.5,") != NULL);
  }
  mco_free(text);
  mco_compare_result c;
  CHECK(mco_compare(&demo, &coarse, 1000, 1, &c) == MCO_OK);
  text = mco_compare_json(&c, &demo, &coarse, NULL, "b.ply", 1);
  CHECK(text && brackets_balance(text));
  CHECK(text && strstr(text, "\"reference_file\":null,\"mesh_file\":\"b.ply\"") != NULL);
  CHECK(text && strstr(text, "\"referenced_vertices\":40,") != NULL);
  mco_free(text);
  mco_mesh_free(&coarse);
  mco_coarsen_report_free(&report);
  mco_mesh_free(&demo);
}

int main(void) {
  RUN(test_json_reports);
  FINISH();
}
