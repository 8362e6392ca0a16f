/*
 * Tests of numbers in text (io/text.c): parsing correctly rounded to double and to
 * float, and the shortest text that reads back to the same value.
 */
#include "check.h"
#include "fixtures.h"
#include "io/io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng_state = 0x1234567;

static uint64_t rng(void) { return next_random(&rng_state); }

static void test_number_parsing_is_exact(void) {
  char buf[64];
  int bad = 0;
  for (int i = 0; i < 200000 && bad < 5; ++i) {
    uint64_t bits = rng();
    double d;
    memcpy(&d, &bits, 8);
    if (!isfinite(d)) continue;
    if (i % 3 == 0) d = (double)(int64_t)(rng() % 2000001 - 1000000) / 1000.0; /* short decimals */
    const char *formats[] = {"%.17g", "%.9g", "%.6f", "%g"};
    snprintf(buf, sizeof buf, formats[i % 4], d);
    double ours = 0, fl = 0;
    const char *end = mco_parse_real(buf, buf + strlen(buf), 0, &ours);
    const char *end2 = mco_parse_real(buf, buf + strlen(buf), 1, &fl);
    double want = strtod(buf, NULL);
    float wantf = strtof(buf, NULL);
    if (!end || !end2 || memcmp(&ours, &want, 8) != 0 || (float)fl != wantf ||
        fl != (double)wantf) {
      fprintf(stderr, "parse mismatch on '%s': %.17g vs %.17g\n", buf, ours, want);
      ++bad;
    }
  }
  CHECK_EQ_I(bad, 0);
  double v = 0;
  CHECK(mco_parse_real("1e", (const char *)"1e" + 2, 0, &v) == NULL);
  CHECK(mco_parse_real("1.5x", (const char *)"1.5x" + 4, 0, &v) == NULL);
  CHECK(mco_parse_real("-nan", (const char *)"-nan" + 4, 0, &v) != NULL && isnan(v));
  CHECK(mco_parse_real("inf", (const char *)"inf" + 3, 0, &v) != NULL && isinf(v));
  CHECK(mco_parse_real("-0", (const char *)"-0" + 2, 0, &v) != NULL && v == 0 && signbit(v));
}

static void test_number_formatting_round_trips(void) {
  char buf[64];
  int bad = 0;
  for (int i = 0; i < 100000 && bad < 5; ++i) {
    uint64_t bits = rng();
    double d;
    memcpy(&d, &bits, 8);
    if (!isfinite(d)) continue;
    float f = (float)((double)(int64_t)(rng() % 4000001 - 2000000) * 1e-4 *
                      pow(10, (int)(rng() % 9) - 4));
    int n = mco_format_real(buf, d, 0);
    double back = 0;
    if (!mco_parse_real(buf, buf + n, 0, &back) || memcmp(&back, &d, 8) != 0) ++bad;
    n = mco_format_real(buf, (double)f, 1);
    if (!mco_parse_real(buf, buf + n, 1, &back) || (float)back != f || n > 15) ++bad;
  }
  CHECK_EQ_I(bad, 0);
  mco_format_real(buf, 0.1, 0);
  CHECK(strcmp(buf, "0.1") == 0);
  mco_format_real(buf, (double)0.1f, 1);
  CHECK(strcmp(buf, "0.1") == 0);
  mco_format_real(buf, -0.0, 0);
  CHECK(strcmp(buf, "-0") == 0);
}

int main(void) {
  RUN(test_number_parsing_is_exact);
  RUN(test_number_formatting_round_trips);
  FINISH();
}
