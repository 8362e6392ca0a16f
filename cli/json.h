/*
 * A minimal streaming JSON writer for the command-line tool: objects,
 * arrays, keys, strings (escaped), integers and doubles (shortest text that
 * reads back exactly; non-finite values become null).
 */
#ifndef MCO_CLI_JSON_H
#define MCO_CLI_JSON_H

#include <stdint.h>
#include <stdio.h>

typedef struct json_writer {
  FILE *out;
  int depth;
  int need_comma[32];
  int after_key;
} json_writer;

void json_init(json_writer *j, FILE *out);
void json_begin_object(json_writer *j);
void json_end_object(json_writer *j);
void json_begin_array(json_writer *j);
void json_end_array(json_writer *j);
void json_key(json_writer *j, const char *key);
void json_string(json_writer *j, const char *value);
void json_int(json_writer *j, int64_t value);
void json_uint(json_writer *j, uint64_t value);
void json_double(json_writer *j, double value);
void json_bool(json_writer *j, int value);
void json_null(json_writer *j);
/* key + value shorthands */
void json_kint(json_writer *j, const char *key, int64_t value);
void json_kuint(json_writer *j, const char *key, uint64_t value);
void json_kdouble(json_writer *j, const char *key, double value);
void json_kstring(json_writer *j, const char *key, const char *value);
void json_kbool(json_writer *j, const char *key, int value);

#endif
