/* The command-line tool's JSON writer (see json.h). */
#include "json.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void json_init(json_writer *j, FILE *out) {
  memset(j, 0, sizeof *j);
  j->out = out;
}

static void before_value(json_writer *j) {
  if (j->after_key) {
    j->after_key = 0;
    return;
  }
  if (j->need_comma[j->depth]) fputc(',', j->out);
  j->need_comma[j->depth] = 1;
}

void json_begin_object(json_writer *j) {
  before_value(j);
  fputc('{', j->out);
  if (j->depth < 31) j->need_comma[++j->depth] = 0;
}

void json_end_object(json_writer *j) {
  fputc('}', j->out);
  if (j->depth > 0) --j->depth;
}

void json_begin_array(json_writer *j) {
  before_value(j);
  fputc('[', j->out);
  if (j->depth < 31) j->need_comma[++j->depth] = 0;
}

void json_end_array(json_writer *j) {
  fputc(']', j->out);
  if (j->depth > 0) --j->depth;
}

static void write_string(FILE *out, const char *s) {
  fputc('"', out);
  for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
    if (*p == '"' || *p == '\\')
      fprintf(out, "\\%c", *p);
    else if (*p == '\n')
      fputs("\\n", out);
    else if (*p == '\t')
      fputs("\\t", out);
    else if (*p < 0x20)
      fprintf(out, "\\u%04x", *p);
    else
      fputc(*p, out);
  }
  fputc('"', out);
}

void json_key(json_writer *j, const char *key) {
  before_value(j);
  write_string(j->out, key);
  fputc(':', j->out);
  j->after_key = 1;
}

void json_string(json_writer *j, const char *value) {
  before_value(j);
  write_string(j->out, value);
}

void json_int(json_writer *j, int64_t value) {
  before_value(j);
  fprintf(j->out, "%lld", (long long)value);
}

void json_uint(json_writer *j, uint64_t value) {
  before_value(j);
  fprintf(j->out, "%llu", (unsigned long long)value);
}

void json_double(json_writer *j, double value) {
  before_value(j);
  if (!isfinite(value)) {
    fputs("null", j->out);
    return;
  }
  char buf[40];
  for (int precision = 15; precision <= 17; ++precision) {
    snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (strtod(buf, NULL) == value) break;
  }
  fputs(buf, j->out);
}

void json_bool(json_writer *j, int value) {
  before_value(j);
  fputs(value ? "true" : "false", j->out);
}

void json_null(json_writer *j) {
  before_value(j);
  fputs("null", j->out);
}

void json_kint(json_writer *j, const char *key, int64_t value) {
  json_key(j, key);
  json_int(j, value);
}
void json_kuint(json_writer *j, const char *key, uint64_t value) {
  json_key(j, key);
  json_uint(j, value);
}
void json_kdouble(json_writer *j, const char *key, double value) {
  json_key(j, key);
  json_double(j, value);
}
void json_kstring(json_writer *j, const char *key, const char *value) {
  json_key(j, key);
  json_string(j, value);
}
void json_kbool(json_writer *j, const char *key, int value) {
  json_key(j, key);
  json_bool(j, value);
}
