/* The JSON writer of the reports and the program (its functions in report.h). */
#include "report/report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mco_json_init(mco_json_writer *j, FILE *out) {
  memset(j, 0, sizeof *j);
  j->out = out;
}

static void before_value(mco_json_writer *j) {
  if (j->after_key) {
    j->after_key = 0;
    return;
  }
  if (j->need_comma[j->depth]) fputc(',', j->out);
  j->need_comma[j->depth] = 1;
}

void mco_json_begin_object(mco_json_writer *j) {
  before_value(j);
  fputc('{', j->out);
  if (j->depth < 31) j->need_comma[++j->depth] = 0;
}

void mco_json_end_object(mco_json_writer *j) {
  fputc('}', j->out);
  if (j->depth > 0) --j->depth;
}

void mco_json_begin_array(mco_json_writer *j) {
  before_value(j);
  fputc('[', j->out);
  if (j->depth < 31) j->need_comma[++j->depth] = 0;
}

void mco_json_end_array(mco_json_writer *j) {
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

void mco_json_key(mco_json_writer *j, const char *key) {
  before_value(j);
  write_string(j->out, key);
  fputc(':', j->out);
  j->after_key = 1;
}

void mco_json_string(mco_json_writer *j, const char *value) {
  before_value(j);
  write_string(j->out, value);
}

void mco_json_int(mco_json_writer *j, int64_t value) {
  before_value(j);
  fprintf(j->out, "%lld", (long long)value);
}

void mco_json_uint(mco_json_writer *j, uint64_t value) {
  before_value(j);
  fprintf(j->out, "%llu", (unsigned long long)value);
}

void mco_json_double(mco_json_writer *j, double value) {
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

void mco_json_bool(mco_json_writer *j, int value) {
  before_value(j);
  fputs(value ? "true" : "false", j->out);
}

void mco_json_null(mco_json_writer *j) {
  before_value(j);
  fputs("null", j->out);
}

void mco_json_kint(mco_json_writer *j, const char *key, int64_t value) {
  mco_json_key(j, key);
  mco_json_int(j, value);
}
void mco_json_kuint(mco_json_writer *j, const char *key, uint64_t value) {
  mco_json_key(j, key);
  mco_json_uint(j, value);
}
void mco_json_kdouble(mco_json_writer *j, const char *key, double value) {
  mco_json_key(j, key);
  mco_json_double(j, value);
}
void mco_json_kstring(mco_json_writer *j, const char *key, const char *value) {
  mco_json_key(j, key);
  mco_json_string(j, value);
}
void mco_json_kbool(mco_json_writer *j, const char *key, int value) {
  mco_json_key(j, key);
  mco_json_bool(j, value);
}
