/*
 * Tests of the coarsening's option table (coarsen/options.c):
 * mco_coarsen_option_count/at list every option with a name, help and a
 * default within its range (the MCO_DEFAULT_* of include/meshcoarsen.h);
 * mco_coarsen_option_find takes the program's spelling, the Python
 * package's and leading dashes, and nothing else; mco_coarsen_option_parse
 * takes each number option's range ends and refuses just beyond them (and
 * a missing value) with a message that names the option as spelled and the
 * value, changes only that option's field and only on success, stores a
 * minimum that means none as -1, parses choices to their enum values and n
 * as a count or a share ("5%"), and refuses an unknown name listing the
 * known ones; mco_coarsen_choice_name names the choices' values (the
 * default's for 0 and unknown values); mco_coarsen_options_use turns 0
 * into the defaults and negatives into none where the header says so, and
 * refuses fields out of range.
 */
#include "check.h"
#include "fixtures.h"
#include "coarsen/coarsen.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

/* Each option of the header's list: its field in mco_coarsen_options, the
   field's type, whether its minimum means none (stored as -1) and its
   default (MCO_DEFAULT_*). */
enum { F_U32, F_U64, F_INT, F_DOUBLE, F_INIT, F_PLACE, F_BUDGET };
static const struct expected {
  const char *name;
  mco_option_kind kind;
  size_t offset;
  int type, none;
  double default_value;
} expected[] = {
    {"n", MCO_OPTION_VERTICES, offsetof(mco_coarsen_options, n), F_U32, 0, 0},
    {"seed", MCO_OPTION_SEED, offsetof(mco_coarsen_options, seed), F_U64, 0, 0},
    {"init", MCO_OPTION_CHOICE, offsetof(mco_coarsen_options, init), F_INIT, 0, 0},
    {"place", MCO_OPTION_CHOICE, offsetof(mco_coarsen_options, placement), F_PLACE, 0, 0},
    {"relax", MCO_OPTION_COUNT, offsetof(mco_coarsen_options, relax_rounds), F_INT, 1,
     MCO_DEFAULT_RELAX_ROUNDS},
    {"optimize", MCO_OPTION_COUNT, offsetof(mco_coarsen_options, optimize_rounds), F_INT, 1,
     MCO_DEFAULT_OPTIMIZE_ROUNDS},
    {"min-handle", MCO_OPTION_REAL, offsetof(mco_coarsen_options, min_handle), F_DOUBLE, 1,
     MCO_DEFAULT_MIN_HANDLE},
    {"adapt", MCO_OPTION_REAL, offsetof(mco_coarsen_options, adapt), F_DOUBLE, 0,
     MCO_DEFAULT_ADAPT},
    {"sharp", MCO_OPTION_REAL, offsetof(mco_coarsen_options, sharp_angle), F_DOUBLE, 1,
     MCO_DEFAULT_SHARP_ANGLE},
    {"faces-per-cluster", MCO_OPTION_REAL, offsetof(mco_coarsen_options, faces_per_cluster),
     F_DOUBLE, 0, MCO_DEFAULT_FACES_PER_CLUSTER},
    {"budget", MCO_OPTION_CHOICE, offsetof(mco_coarsen_options, budget), F_BUDGET, 0, 0},
    {"threads", MCO_OPTION_COUNT, offsetof(mco_coarsen_options, clean.threads), F_INT, 0, 0},
    {"weld-tolerance", MCO_OPTION_REAL, offsetof(mco_coarsen_options, clean.weld_tolerance),
     F_DOUBLE, 0, 0},
};
enum { EXPECTED = sizeof expected / sizeof expected[0] };

static size_t field_size(int type) { return type == F_U64 || type == F_DOUBLE ? 8 : 4; }

/* The field of option i as a double. */
static double field_value(const mco_coarsen_options *o, int i) {
  const char *p = (const char *)o + expected[i].offset;
  switch (expected[i].type) {
    case F_U32: {
      uint32_t v;
      memcpy(&v, p, 4);
      return v;
    }
    case F_U64: {
      uint64_t v;
      memcpy(&v, p, 8);
      return (double)v;
    }
    case F_DOUBLE: {
      double v;
      memcpy(&v, p, 8);
      return v;
    }
    default: {
      int v;
      memcpy(&v, p, sizeof v);
      return v;
    }
  }
}

/* Options filled with a pattern, so that any byte written shows. */
static void pattern(mco_coarsen_options *o) { memset(o, 0x5a, sizeof *o); }

/* 1 when a and b differ at most in the bytes of option i's field (for n:
   n and share). */
static int only_field_changed(const mco_coarsen_options *a, const mco_coarsen_options *b, int i) {
  const unsigned char *x = (const unsigned char *)a, *y = (const unsigned char *)b;
  size_t begin = expected[i].offset, end = begin + field_size(expected[i].type);
  size_t share = offsetof(mco_coarsen_options, share);
  for (size_t k = 0; k < sizeof *a; ++k) {
    int mine = (k >= begin && k < end) || (i == 0 && k >= share && k < share + sizeof(double));
    if (!mine && x[k] != y[k]) return 0;
  }
  return 1;
}

/* A parse that must succeed: MCO_OK, an empty message, only the field
   changed. */
static int parse_ok(mco_coarsen_options *o, int i, const char *name, const char *value) {
  mco_coarsen_options before = *o;
  char message[300] = "x";
  mco_result r = mco_coarsen_option_parse(o, name, value, message, sizeof message);
  if (r != MCO_OK || message[0] || !only_field_changed(&before, o, i)) {
    fprintf(stderr, "  %s %s: %d '%s'\n", name, value ? value : "(none)", (int)r, message);
    return 0;
  }
  return 1;
}

/* A parse that must fail: MCO_ERROR_INVALID_ARGUMENT, the options as they
   were, the message naming the option as spelled and (when given) the
   value. */
static int parse_refused(mco_coarsen_options *o, const char *name, const char *value) {
  mco_coarsen_options before = *o;
  char message[300] = "";
  mco_result r = mco_coarsen_option_parse(o, name, value, message, sizeof message);
  char quoted[120];
  snprintf(quoted, sizeof quoted, "'%s'", value ? value : "");
  int ok = r == MCO_ERROR_INVALID_ARGUMENT && memcmp(&before, o, sizeof before) == 0 &&
           strstr(message, name) != NULL && (!value || strstr(message, quoted) != NULL);
  if (!ok) fprintf(stderr, "  %s %s: %d '%s'\n", name, value ? value : "(none)", (int)r, message);
  return ok;
}

/* The table: as many options as the header lists, in its order, each with
   a name, a value name, help, the kind and default the header gives, a
   default within its range, ranges and choices only where they belong;
   NULL past the end. */
static void test_table(void) {
  CHECK_EQ_U(mco_coarsen_option_count(), EXPECTED);
  CHECK(mco_coarsen_option_at(mco_coarsen_option_count()) == NULL);
  CHECK(mco_coarsen_option_at(1000) == NULL);
  for (uint32_t i = 0; i < mco_coarsen_option_count() && i < EXPECTED; ++i) {
    const mco_coarsen_option_info *o = mco_coarsen_option_at(i);
    CHECK(o != NULL);
    if (!o) continue;
    CHECK(o->name && strcmp(o->name, expected[i].name) == 0);
    CHECK(o->help && strlen(o->help) > 10);
    CHECK(o->value_name && o->value_name[0]);
    CHECK(o->kind == expected[i].kind);
    CHECK(o->default_value == expected[i].default_value);
    if (o->kind == MCO_OPTION_COUNT || o->kind == MCO_OPTION_REAL ||
        o->kind == MCO_OPTION_VERTICES) {
      CHECK(o->what && o->what[0]);
      CHECK(o->min < o->max);
      CHECK(o->choices == NULL);
    }
    if (o->kind == MCO_OPTION_COUNT || o->kind == MCO_OPTION_REAL)
      CHECK(o->default_value >= o->min && o->default_value <= o->max);
    if (o->kind == MCO_OPTION_COUNT)
      CHECK(o->min == floor(o->min) && o->max == floor(o->max) && o->min >= 0);
    if (expected[i].none) CHECK(o->min_meaning && o->min_meaning[0] && o->min == 0);
    if (o->kind == MCO_OPTION_SEED) CHECK(o->what && o->min == 0 && o->max == 0 && !o->choices);
    if (o->kind == MCO_OPTION_CHOICE) {
      CHECK(o->choices && o->choices[0] && o->choices[1]);
      CHECK(o->min == 0 && o->max == 0);
    }
    /* names are distinct */
    for (uint32_t j = 0; j < i; ++j) CHECK(strcmp(mco_coarsen_option_at(j)->name, o->name) != 0);
  }
  /* the vertex count's range: 1 to the largest element count */
  const mco_coarsen_option_info *n = mco_coarsen_option_find("n");
  CHECK(n && n->min == 1 && n->max == 4294967294.0);
  CHECK(mco_coarsen_option_find("threads")->max == MCO_MAX_THREADS);
  CHECK(mco_coarsen_option_find("weld-tolerance")->max == MCO_MAX_WELD_TOLERANCE);
}

/* find: the program's spelling, "_" for "-", leading dashes; nothing for
   a prefix, a longer name, another case or an empty name. */
static void test_find(void) {
  for (uint32_t i = 0; i < mco_coarsen_option_count(); ++i) {
    const mco_coarsen_option_info *o = mco_coarsen_option_at(i);
    char spelled[64], dashed[64];
    size_t k = 0;
    for (; o->name[k] && k + 1 < sizeof spelled; ++k)
      spelled[k] = o->name[k] == '-' ? '_' : o->name[k];
    spelled[k] = 0;
    snprintf(dashed, sizeof dashed, "%s%s", o->name[1] ? "--" : "-", o->name);
    CHECK(mco_coarsen_option_find(o->name) == o);
    CHECK(mco_coarsen_option_find(spelled) == o);
    CHECK(mco_coarsen_option_find(dashed) == o);
  }
  const mco_coarsen_option_info *h = mco_coarsen_option_at(6);
  CHECK(h && strcmp(h->name, "min-handle") == 0);
  CHECK(mco_coarsen_option_find("min-handle") == h);
  CHECK(mco_coarsen_option_find("min_handle") == h);
  CHECK(mco_coarsen_option_find("--min-handle") == h);
  CHECK(mco_coarsen_option_find("--min_handle") == h);
  CHECK(mco_coarsen_option_find("-n") == mco_coarsen_option_at(0));
  CHECK(mco_coarsen_option_find("--n") == mco_coarsen_option_at(0));
  const char *none[] = {"min", "min-handles", "minhandle", "Min-handle", "nn", "", "--", "colour"};
  for (int i = 0; i < 8; ++i) CHECK(mco_coarsen_option_find(none[i]) == NULL);
  CHECK(mco_coarsen_option_find(NULL) == NULL);
}

/* The number options: both ends of the range taken (the minimum that
   means none stored as -1), the values just beyond either end refused,
   and so are text that is no number and a missing value; whole numbers
   for counts. */
static void test_parse_ranges(void) {
  for (int i = 0; i < EXPECTED; ++i) {
    const mco_coarsen_option_info *o = mco_coarsen_option_at((uint32_t)i);
    if (o->kind != MCO_OPTION_COUNT && o->kind != MCO_OPTION_REAL) continue;
    char name[64], text[64];
    snprintf(name, sizeof name, "--%s", o->name);
    mco_coarsen_options opt;
    pattern(&opt);
    /* the minimum */
    snprintf(text, sizeof text, "%.17g", o->min);
    CHECK(parse_ok(&opt, i, name, text));
    CHECK(field_value(&opt, i) == (expected[i].none ? -1 : o->min));
    /* the maximum */
    pattern(&opt);
    snprintf(text, sizeof text, "%.17g", o->max);
    CHECK(parse_ok(&opt, i, name, text));
    CHECK(field_value(&opt, i) == o->max);
    /* a value inside */
    pattern(&opt);
    double inside =
        o->kind == MCO_OPTION_COUNT ? floor((o->min + o->max) / 2) : (o->min + o->max) / 3;
    snprintf(text, sizeof text, "%.17g", inside);
    CHECK(parse_ok(&opt, i, o->name, text));
    CHECK(field_value(&opt, i) == inside);
    /* just beyond */
    pattern(&opt);
    if (o->kind == MCO_OPTION_COUNT) {
      snprintf(text, sizeof text, "%.0f", o->max + 1);
      CHECK(parse_refused(&opt, name, text));
      snprintf(text, sizeof text, "%.0f", o->min - 1);
      CHECK(parse_refused(&opt, name, text));
      CHECK(parse_refused(&opt, name, "1.5"));
      CHECK(parse_refused(&opt, name, "99999999999999999999999"));
    } else {
      snprintf(text, sizeof text, "%.17g", nextafter(o->max, INFINITY));
      CHECK(parse_refused(&opt, name, text));
      snprintf(text, sizeof text, "%.17g", o->max + 1e-6);
      CHECK(parse_refused(&opt, name, text));
      snprintf(text, sizeof text, "%.17g", o->min > 0 ? nextafter(o->min, -INFINITY) : -1e-300);
      CHECK(parse_refused(&opt, name, text));
      snprintf(text, sizeof text, "%.17g", o->min - 1e-6);
      CHECK(parse_refused(&opt, name, text));
      CHECK(parse_refused(&opt, name, "inf"));
      CHECK(parse_refused(&opt, name, "nan"));
    }
    CHECK(parse_refused(&opt, name, "x"));
    CHECK(parse_refused(&opt, name, "1x"));
    CHECK(parse_refused(&opt, name, ""));
    CHECK(parse_refused(&opt, o->name, "x")); /* named as spelled */
    CHECK(parse_refused(&opt, name, NULL));
  }
  /* the header's example, word for word */
  mco_coarsen_options opt;
  pattern(&opt);
  char message[300];
  CHECK(mco_coarsen_option_parse(&opt, "--relax", "101", message, sizeof message) ==
        MCO_ERROR_INVALID_ARGUMENT);
  CHECK(strcmp(message, "--relax takes a whole number of rounds from 0 (none) to 100, not '101'") ==
        0);
  /* a short message buffer: cut, NUL-terminated; no buffer at all */
  char small[12];
  memset(small, 'x', sizeof small);
  CHECK(mco_coarsen_option_parse(&opt, "--relax", "101", small, sizeof small) ==
        MCO_ERROR_INVALID_ARGUMENT);
  CHECK(memchr(small, 0, sizeof small) != NULL);
  CHECK(mco_coarsen_option_parse(&opt, "--relax", "101", NULL, 0) == MCO_ERROR_INVALID_ARGUMENT);
  CHECK(mco_coarsen_option_parse(&opt, "--relax", "5", NULL, 0) == MCO_OK);
  CHECK(opt.relax_rounds == 5);
}

/* n: a count from 1 to 4294967294, or a share P% with
   0 < P <= 100 (n set to 0); anything else refused, naming n and the
   value; the seed: every 64-bit value and nothing else. */
static void test_parse_n_and_seed(void) {
  mco_coarsen_options opt;
  pattern(&opt);
  CHECK(parse_ok(&opt, 0, "-n", "1"));
  CHECK(opt.n == 1);
  CHECK(parse_ok(&opt, 0, "n", "4294967294"));
  CHECK(opt.n == 4294967294u);
  CHECK(parse_ok(&opt, 0, "-n", "2000"));
  CHECK(opt.n == 2000);
  CHECK(parse_ok(&opt, 0, "-n", "5%"));
  CHECK(opt.n == 0 && opt.share == 0.05);
  CHECK(parse_ok(&opt, 0, "-n", "100%"));
  CHECK(opt.n == 0 && opt.share == 1);
  CHECK(parse_ok(&opt, 0, "-n", "0.5%"));
  CHECK(opt.n == 0 && opt.share == 0.005);
  const char *refused[] = {"0",  "4294967295", "-5",     "1.5", "x",   "",    "%",
                           "0%", "-1%",        "100.5%", "x%",  "5%%", "nan%"};
  for (int i = 0; i < 13; ++i) CHECK(parse_refused(&opt, "-n", refused[i]));
  CHECK(parse_refused(&opt, "-n", NULL));
  pattern(&opt);
  CHECK(parse_ok(&opt, 1, "--seed", "0"));
  CHECK(opt.seed == 0);
  CHECK(parse_ok(&opt, 1, "seed", "18446744073709551615"));
  CHECK(opt.seed == UINT64_MAX);
  CHECK(parse_ok(&opt, 1, "--seed", "12345678901234567"));
  CHECK(opt.seed == 12345678901234567ull);
  const char *bad_seeds[] = {"18446744073709551616", "-1", "1.0", "x", "", "7 "};
  for (int i = 0; i < 6; ++i) CHECK(parse_refused(&opt, "--seed", bad_seeds[i]));
  CHECK(parse_refused(&opt, "--seed", NULL));
}

/* Choices: each name to its enum value, only the exact names; the names
   back from the values (the default's for 0 and values it does not
   have). */
static void test_choices(void) {
  static const struct {
    const char *option, *value;
    int index, enum_value;
  } cases[] = {
      {"init", "hfc", 2, MCO_INIT_HIERARCHICAL},  {"init", "grow", 2, MCO_INIT_GROW},
      {"place", "surface", 3, MCO_PLACE_SURFACE}, {"place", "qem", 3, MCO_PLACE_QEM},
      {"place", "vertex", 3, MCO_PLACE_VERTEX},   {"budget", "shape", 10, MCO_BUDGET_SHAPE},
      {"budget", "area", 10, MCO_BUDGET_AREA}};
  for (int i = 0; i < 7; ++i) {
    mco_coarsen_options opt;
    pattern(&opt);
    char name[32];
    snprintf(name, sizeof name, "--%s", cases[i].option);
    CHECK(parse_ok(&opt, cases[i].index, name, cases[i].value));
    CHECK_EQ_I(field_value(&opt, cases[i].index), cases[i].enum_value);
    CHECK(strcmp(mco_coarsen_choice_name(cases[i].option, cases[i].enum_value), cases[i].value) ==
          0);
    CHECK(strcmp(mco_coarsen_choice_name(name, cases[i].enum_value), cases[i].value) == 0);
  }
  mco_coarsen_options opt;
  pattern(&opt);
  const char *bad[] = {"HFC", "fast", "", "qem"};
  for (int i = 0; i < 4; ++i) CHECK(parse_refused(&opt, "--init", bad[i]));
  CHECK(parse_refused(&opt, "place", "grow"));
  CHECK(parse_refused(&opt, "--place", NULL));
  /* the refusal says what it takes */
  char message[300];
  mco_coarsen_option_parse(&opt, "--init", "fast", message, sizeof message);
  CHECK(strstr(message, "hfc") && strstr(message, "grow"));
  mco_coarsen_option_parse(&opt, "--place", "fast", message, sizeof message);
  CHECK(strstr(message, "surface") && strstr(message, "qem") && strstr(message, "vertex"));
  /* the default's name for 0 and for values the option does not have */
  CHECK(strcmp(mco_coarsen_choice_name("init", 0), "hfc") == 0);
  CHECK(strcmp(mco_coarsen_choice_name("init", 77), "hfc") == 0);
  CHECK(strcmp(mco_coarsen_choice_name("place", 0), "surface") == 0);
  CHECK(strcmp(mco_coarsen_choice_name("place", -3), "surface") == 0);
  CHECK(strcmp(mco_coarsen_option_find("init")->choices[0], "hfc") == 0);
  CHECK(strcmp(mco_coarsen_option_find("place")->choices[0], "surface") == 0);
  CHECK(strcmp(mco_coarsen_choice_name("budget", 0), "shape") == 0);
  CHECK(parse_refused(&opt, "--budget", "every"));
}

/* An unknown name: refused, the options untouched, the message naming it
   and listing every known option, spelled as the name was (the program's
   "--min-handle" and "-n" after dashes, the Python package's "min_handle"
   without). */
static void test_unknown(void) {
  for (int dashes = 0; dashes < 2; ++dashes) {
    const char *name = dashes ? "--colour" : "colour";
    mco_coarsen_options opt, before;
    pattern(&opt);
    before = opt;
    char message[600] = "";
    CHECK(mco_coarsen_option_parse(&opt, name, "1", message, sizeof message) ==
          MCO_ERROR_INVALID_ARGUMENT);
    CHECK(memcmp(&opt, &before, sizeof opt) == 0);
    char quoted[40];
    snprintf(quoted, sizeof quoted, "unknown option '%s'", name);
    CHECK(strstr(message, quoted) == message);
    for (uint32_t i = 0; i < mco_coarsen_option_count(); ++i) {
      const char *known = mco_coarsen_option_at(i)->name;
      char spelled[64];
      if (dashes) {
        snprintf(spelled, sizeof spelled, "%s%s", known[1] ? "--" : "-", known);
      } else {
        size_t k = 0;
        for (; known[k] && k + 1 < sizeof spelled; ++k)
          spelled[k] = known[k] == '-' ? '_' : known[k];
        spelled[k] = 0;
      }
      /* as a whole item of the list: after "known: " or ", ", before ", " or ")" */
      char item[80], last[80], first[80];
      snprintf(item, sizeof item, ", %s,", spelled);
      snprintf(last, sizeof last, ", %s)", spelled);
      snprintf(first, sizeof first, "known: %s,", spelled);
      if (!strstr(message, item) && !strstr(message, last) && !strstr(message, first)) {
        fprintf(stderr, "  '%s' not listed in '%s'\n", spelled, message);
        CHECK(0);
      }
    }
  }
  char message[100];
  CHECK(mco_coarsen_option_parse(NULL, "colour", "1", message, sizeof message) ==
        MCO_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(message, "colour") != NULL);
}

/* mco_coarsen_options_use: zeroed options (and n) give every default; the
   values a run may set pass through; negatives mean none (0) for relax,
   optimize, min_handle and sharp_angle, and are refused where no none
   exists; every field out of its range is refused; a parsed "none"
   resolves to 0. */
static void test_options_use(void) {
  mco_coarsen_options o;
  mco_options_used u;
  memset(&o, 0, sizeof o);
  o.n = 10;
  CHECK(mco_coarsen_options_use(&o, &u) == MCO_OK);
  CHECK_EQ_U(u.relax_rounds, MCO_DEFAULT_RELAX_ROUNDS);
  CHECK_EQ_U(u.optimize_rounds, MCO_DEFAULT_OPTIMIZE_ROUNDS);
  CHECK_EQ_U(u.max_passes, MCO_DEFAULT_MAX_PASSES);
  CHECK(u.faces_per_cluster == MCO_DEFAULT_FACES_PER_CLUSTER);
  CHECK(u.min_handle == MCO_DEFAULT_MIN_HANDLE);
  CHECK(u.adapt == MCO_DEFAULT_ADAPT);
  CHECK(u.sharp_angle == MCO_DEFAULT_SHARP_ANGLE);
  CHECK(u.placement == MCO_PLACE_SURFACE);
  /* values given pass through */
  mco_coarsen_options set = o;
  set.relax_rounds = 7, set.optimize_rounds = 100, set.max_passes = 50;
  set.faces_per_cluster = 1000, set.min_handle = 2.5, set.adapt = 10, set.sharp_angle = 180;
  set.placement = MCO_PLACE_QEM, set.init = MCO_INIT_GROW, set.clean.threads = MCO_MAX_THREADS;
  set.clean.weld_tolerance = MCO_MAX_WELD_TOLERANCE;
  CHECK(mco_coarsen_options_use(&set, &u) == MCO_OK);
  CHECK(u.relax_rounds == 7 && u.optimize_rounds == 100 && u.max_passes == 50);
  CHECK(u.faces_per_cluster == 1000 && u.min_handle == 2.5 && u.adapt == 10);
  CHECK(u.sharp_angle == 180 && u.placement == MCO_PLACE_QEM);
  set.faces_per_cluster = 1, set.adapt = 1, set.min_handle = 100, set.sharp_angle = 0.5;
  set.placement = MCO_PLACE_VERTEX;
  CHECK(mco_coarsen_options_use(&set, &u) == MCO_OK);
  CHECK(u.faces_per_cluster == 1 && u.adapt == 1 && u.min_handle == 100);
  CHECK(u.sharp_angle == 0.5 && u.placement == MCO_PLACE_VERTEX);
  /* negatives: none */
  set = o;
  set.relax_rounds = -1, set.optimize_rounds = -5, set.min_handle = -0.5, set.sharp_angle = -90;
  CHECK(mco_coarsen_options_use(&set, &u) == MCO_OK);
  CHECK(u.relax_rounds == 0 && u.optimize_rounds == 0 && u.min_handle == 0 && u.sharp_angle == 0);
  /* a share instead of n */
  set = o;
  set.n = 0, set.share = 1;
  CHECK(mco_coarsen_options_use(&set, &u) == MCO_OK);
  set.share = 0.001;
  CHECK(mco_coarsen_options_use(&set, &u) == MCO_OK);
  /* out of range, one field at a time */
  for (int k = 0; k < 22; ++k) {
    set = o;
    switch (k) {
      case 0: set.relax_rounds = 101; break;
      case 1: set.optimize_rounds = 101; break;
      case 2: set.min_handle = 100.5; break;
      case 3: set.adapt = 10.5; break;
      case 4: set.adapt = 0.5; break;
      case 5: set.adapt = -1; break; /* no none */
      case 6: set.sharp_angle = 180.5; break;
      case 7: set.faces_per_cluster = 0.5; break;
      case 8: set.faces_per_cluster = 1000.5; break;
      case 9: set.faces_per_cluster = -1; break; /* no none */
      case 10: set.clean.threads = MCO_MAX_THREADS + 1; break;
      case 11: set.clean.threads = -1; break;
      case 12: set.clean.weld_tolerance = 0.2; break;
      case 13: set.clean.weld_tolerance = -0.1; break;
      case 14: set.init = (mco_init)99; break;
      case 15: set.placement = (mco_placement)99; break;
      case 16: set.n = 0, set.share = 0; break;
      case 17: set.n = 0, set.share = 1.5; break;
      case 18: set.n = 0, set.share = -0.5; break;
      case 19: set.min_handle = NAN; break;
      case 20: set.sharp_angle = INFINITY; break;
      default: set.adapt = NAN; break;
    }
    if (mco_coarsen_options_use(&set, &u) != MCO_ERROR_INVALID_ARGUMENT) {
      fprintf(stderr, "  case %d taken\n", k);
      CHECK(0);
    }
  }
  /* what parse stores for none resolves to none */
  set = o;
  CHECK(mco_coarsen_option_parse(&set, "--relax", "0", NULL, 0) == MCO_OK);
  CHECK(mco_coarsen_option_parse(&set, "--sharp", "0", NULL, 0) == MCO_OK);
  CHECK(mco_coarsen_option_parse(&set, "--min-handle", "0", NULL, 0) == MCO_OK);
  CHECK(mco_coarsen_option_parse(&set, "--optimize", "0", NULL, 0) == MCO_OK);
  CHECK(mco_coarsen_option_parse(&set, "--adapt", "1", NULL, 0) == MCO_OK);
  CHECK(mco_coarsen_options_use(&set, &u) == MCO_OK);
  CHECK(u.relax_rounds == 0 && u.sharp_angle == 0 && u.min_handle == 0 && u.optimize_rounds == 0);
  CHECK(u.adapt == 1);
}

int main(void) {
  RUN(test_table);
  RUN(test_find);
  RUN(test_parse_ranges);
  RUN(test_parse_n_and_seed);
  RUN(test_choices);
  RUN(test_unknown);
  RUN(test_options_use);
  FINISH();
}
