/*
 * What the library shows of a run: the JSON writer and the JSON reports,
 * the pictures (render.c) and the web page of a coarsening (html_report.c).
 * Uses every folder below it.
 */
#ifndef MCO_REPORT_H
#define MCO_REPORT_H

#include "coarsen/coarsen.h"
#include "io/io.h"

#include <stdio.h>

/* ---- JSON ---- */

/* A minimal streaming JSON writer: objects, arrays, keys, strings
   (escaped), integers and doubles (shortest text that reads back exactly;
   non-finite values become null). */
typedef struct mco_json_writer {
  FILE *out;
  int depth;
  int need_comma[32];
  int after_key;
} mco_json_writer;

void mco_json_init(mco_json_writer *j, FILE *out);
void mco_json_begin_object(mco_json_writer *j);
void mco_json_end_object(mco_json_writer *j);
void mco_json_begin_array(mco_json_writer *j);
void mco_json_end_array(mco_json_writer *j);
void mco_json_key(mco_json_writer *j, const char *key);
void mco_json_string(mco_json_writer *j, const char *value);
void mco_json_int(mco_json_writer *j, int64_t value);
void mco_json_uint(mco_json_writer *j, uint64_t value);
void mco_json_double(mco_json_writer *j, double value);
void mco_json_bool(mco_json_writer *j, int value);
void mco_json_null(mco_json_writer *j);
/* key + value shorthands */
void mco_json_kint(mco_json_writer *j, const char *key, int64_t value);
void mco_json_kuint(mco_json_writer *j, const char *key, uint64_t value);
void mco_json_kdouble(mco_json_writer *j, const char *key, double value);
void mco_json_kstring(mco_json_writer *j, const char *key, const char *value);
void mco_json_kbool(mco_json_writer *j, const char *key, int value);

/* For the reports (json_reports.c): the sum of the components' genus, and
   the seconds of the coarsening's stages, summed. */
int64_t mco_total_genus(const mco_clean_report *clean);
double mco_coarsen_stage_seconds(const mco_coarsen_report *report);

/* ---- pictures ---- */

/* A frame (mco_render_options.frame) in which the meshes' projection fills
   a view of width x height pixels (but the renderer's margin). */
void mco_render_tight_frame(const mco_mesh *const *meshes, uint32_t count, uint32_t width,
                            uint32_t height, double frame[6]);

#endif /* MCO_REPORT_H */
