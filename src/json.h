/*
 * A minimal streaming JSON writer for the reports (report.c) and the
 * program: objects,
 * arrays, keys, strings (escaped), integers and doubles (shortest text that
 * reads back exactly; non-finite values become null).
 */
#ifndef MCO_JSON_H
#define MCO_JSON_H

#include <stdint.h>
#include <stdio.h>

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

#endif
