/*
 * Text for the readers and writers: correctly rounded number parsing
 * (Clinger's fast path, else strtod_l in the C locale), shortest round-trip
 * number formatting, and a cursor over a text buffer that counts lines and
 * reports errors at its position.
 */
#define _GNU_SOURCE
#include "io/io.h"

#include <locale.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- numbers ---- */

static pthread_once_t c_locale_once = PTHREAD_ONCE_INIT;
static locale_t c_locale;
static void c_locale_init(void) { c_locale = newlocale(LC_ALL_MASK, "C", (locale_t)0); }
static locale_t get_c_locale(void) {
  pthread_once(&c_locale_once, c_locale_init);
  return c_locale;
}

static int is_delimiter(const char *p, const char *end) {
  if (p >= end) return 1;
  char c = *p;
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v' || c == '/' ||
         c == '#' || c == '\0';
}

static int starts_word(const char *p, const char *end, const char *word) {
  size_t n = strlen(word);
  if ((size_t)(end - p) < n) return 0;
  for (size_t i = 0; i < n; ++i)
    if ((p[i] | 0x20) != word[i]) return 0;
  return 1;
}

const char *mco_parse_real(const char *p, const char *end, int as_float, double *out) {
  static const double pow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                   1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                   1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char *start = p;
  int negative = 0;
  if (p < end && (*p == '-' || *p == '+')) negative = *p++ == '-';
  if (p < end && (*p == 'n' || *p == 'N' || *p == 'i' || *p == 'I')) {
    size_t len = 0;
    double v = 0;
    if (starts_word(p, end, "nan"))
      len = 3, v = NAN;
    else if (starts_word(p, end, "infinity"))
      len = 8, v = INFINITY;
    else if (starts_word(p, end, "inf"))
      len = 3, v = INFINITY;
    if (!len || !is_delimiter(p + len, end)) return NULL;
    *out = negative ? -v : v;
    return p + len;
  }
  uint64_t mantissa = 0;
  int digits = 0, any = 0, exp10 = 0, overflow = 0;
  while (p < end && *p >= '0' && *p <= '9') {
    any = 1;
    if (digits < 19) {
      mantissa = mantissa * 10 + (uint64_t)(*p - '0');
      if (mantissa) ++digits;
    } else {
      ++exp10;
      if (*p != '0') overflow = 1;
    }
    ++p;
  }
  if (p < end && *p == '.') {
    ++p;
    while (p < end && *p >= '0' && *p <= '9') {
      any = 1;
      if (digits < 19) {
        mantissa = mantissa * 10 + (uint64_t)(*p - '0');
        if (mantissa) ++digits;
        --exp10;
      } else if (*p != '0') {
        overflow = 1;
      }
      ++p;
    }
  }
  if (!any) return NULL;
  if (p < end && (*p == 'e' || *p == 'E')) {
    const char *q = p + 1;
    int eneg = 0;
    if (q < end && (*q == '-' || *q == '+')) eneg = *q++ == '-';
    if (q >= end || *q < '0' || *q > '9') return NULL;
    int e = 0;
    while (q < end && *q >= '0' && *q <= '9') {
      if (e < 100000) e = e * 10 + (*q - '0');
      ++q;
    }
    exp10 += eneg ? -e : e;
    p = q;
  }
  if (!is_delimiter(p, end)) return NULL;
  if (!overflow) {
    if (mantissa == 0) {
      *out = negative ? -0.0 : 0.0;
      return p;
    }
    if (!as_float && mantissa <= (1ull << 53) && exp10 >= -22 && exp10 <= 22) {
      double v = (double)mantissa;
      v = exp10 < 0 ? v / pow10[-exp10] : v * pow10[exp10];
      *out = negative ? -v : v;
      return p;
    }
    if (as_float && mantissa <= (1ull << 24) && exp10 >= -10 && exp10 <= 10) {
      float v = (float)mantissa;
      v = exp10 < 0 ? v / (float)pow10[-exp10] : v * (float)pow10[exp10];
      *out = negative ? -(double)v : (double)v;
      return p;
    }
  }
  /* slow path: the C library's correctly rounded conversion */
  char buf[512];
  size_t len = (size_t)(p - start);
  if (len >= sizeof buf) return NULL;
  memcpy(buf, start, len);
  buf[len] = '\0';
  if (as_float)
    *out = (double)strtof_l(buf, NULL, get_c_locale());
  else
    *out = strtod_l(buf, NULL, get_c_locale());
  return p;
}

const char *mco_parse_integer(const char *p, const char *end, int64_t *out) {
  int negative = 0;
  if (p < end && (*p == '-' || *p == '+')) negative = *p++ == '-';
  if (p >= end || *p < '0' || *p > '9') return NULL;
  const int64_t limit = (int64_t)1 << 62;
  int64_t v = 0;
  while (p < end && *p >= '0' && *p <= '9') {
    int digit = *p - '0';
    v = v > (limit - digit) / 10 ? limit : v * 10 + digit; /* saturate without overflowing */
    ++p;
  }
  *out = negative ? -v : v;
  return p;
}

int mco_format_real(char *buf, double value, int as_float) {
  locale_t old = uselocale(get_c_locale());
  int len = 0;
  if (value == 0) {
    len = snprintf(buf, 32, signbit(value) ? "-0" : "0");
  } else {
    for (int precision = as_float ? 6 : 15; precision <= (as_float ? 9 : 17); ++precision) {
      len = snprintf(buf, 32, "%.*g", precision, value);
      double back = as_float ? (double)strtof(buf, NULL) : strtod(buf, NULL);
      if (back == value) break;
    }
  }
  uselocale(old);
  return len;
}

/* ---- text cursor ---- */

void mco_text_init(mco_text *t, const void *data, size_t size, const char *name, mco_error *error) {
  t->begin = t->p = (const char *)data;
  t->end = t->begin + size;
  t->line = 1;
  t->name = name;
  t->error = error;
}

void mco_text_skip_blanks(mco_text *t) {
  while (t->p < t->end &&
         (*t->p == ' ' || *t->p == '\t' || *t->p == '\r' || *t->p == '\f' || *t->p == '\v'))
    ++t->p;
}

void mco_text_skip_space(mco_text *t) {
  for (;;) {
    mco_text_skip_blanks(t);
    if (t->p < t->end && *t->p == '\n') {
      ++t->p;
      ++t->line;
      continue;
    }
    return;
  }
}

void mco_text_next_line(mco_text *t) {
  const char *nl = (const char *)memchr(t->p, '\n', (size_t)(t->end - t->p));
  if (nl) {
    t->p = nl + 1;
    ++t->line;
  } else {
    t->p = t->end;
  }
}

int mco_text_at_line_end(const mco_text *t) {
  return t->p >= t->end || *t->p == '\n' || *t->p == '#';
}

int64_t mco_text_offset(const mco_text *t) { return (int64_t)(t->p - t->begin); }

mco_result mco_text_fail(mco_text *t, const char *format, ...) {
  if (!t->error) return MCO_ERROR_PARSE;
  char message[400];
  va_list args;
  va_start(args, format);
  vsnprintf(message, sizeof message, format, args);
  va_end(args);
  return mco_fail(t->error, MCO_ERROR_PARSE, t->name, t->line, mco_text_offset(t), "%s", message);
}

mco_result mco_text_out_of_memory(mco_text *t) {
  return mco_fail(t->error, MCO_ERROR_OUT_OF_MEMORY, t->name, t->line, -1, "out of memory");
}

static void describe_token(const mco_text *t, char *buf, size_t size) {
  if (t->p >= t->end) {
    snprintf(buf, size, "end of file");
    return;
  }
  if (*t->p == '\n' || *t->p == '#') {
    snprintf(buf, size, "end of line");
    return;
  }
  size_t n = 0;
  const char *q = t->p;
  while (q < t->end && n < 24 && *q != ' ' && *q != '\t' && *q != '\r' && *q != '\n') {
    unsigned char c = (unsigned char)*q++;
    buf[n++] = (c >= 32 && c < 127) ? (char)c : '?';
  }
  buf[n] = '\0';
  if (n == 0) snprintf(buf, size, "a blank");
}

int mco_text_word(const mco_text *t, const char *word) {
  size_t n = strlen(word);
  if ((size_t)(t->end - t->p) < n || memcmp(t->p, word, n) != 0) return 0;
  if ((size_t)(t->end - t->p) == n) return 1;
  char c = t->p[n];
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

mco_result mco_text_real(mco_text *t, int as_float, double *out, const char *what) {
  mco_text_skip_blanks(t);
  const char *q = mco_parse_real(t->p, t->end, as_float, out);
  char token[32];
  if (!q) {
    describe_token(t, token, sizeof token);
    return mco_text_fail(t, "expected %s, found '%s'", what, token);
  }
  if (!isfinite(*out)) {
    describe_token(t, token, sizeof token);
    return mco_text_fail(t, "%s is not a finite number: '%s'", what, token);
  }
  t->p = q;
  return MCO_OK;
}

mco_result mco_text_integer(mco_text *t, int64_t *out, const char *what) {
  mco_text_skip_blanks(t);
  const char *q = mco_parse_integer(t->p, t->end, out);
  if (!q || !is_delimiter(q, t->end)) {
    char token[32];
    describe_token(t, token, sizeof token);
    return mco_text_fail(t, "expected %s, found '%s'", what, token);
  }
  t->p = q;
  return MCO_OK;
}
