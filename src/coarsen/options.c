/*
 * The coarsening's options, each written once: its name, the values it
 * takes, its default and what it does, in one table (after Geogram's
 * declare_arg). The program parses its command line with it, prints its
 * help from it; the Python package and the batch set the options through
 * it by name; the pipeline (coarsen.c's stage_options) checks and resolves
 * the fields of mco_coarsen_options against it.
 */
#include "coarsen/coarsen.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Where an option's value goes in mco_coarsen_options. */
typedef enum field_type {
  FIELD_VERTICES, /* n, or share with n = 0 */
  FIELD_U64,
  FIELD_INT,
  FIELD_DOUBLE,
  FIELD_INIT,
  FIELD_PLACEMENT,
  FIELD_BUDGET
} field_type;

typedef struct option {
  mco_coarsen_option_info info;
  size_t offset; /* of its field in mco_coarsen_options */
  field_type type;
  int min_is_none;   /* the minimum given means none: stored as -1, 0 being the default there */
  const int *values; /* CHOICE: the enum value of each of info.choices */
} option;

/* the choices, the default first (the placement's by measurement: README,
   Quality) */
static const char *const init_names[] = {"hfc", "grow", NULL};
static const int init_values[] = {MCO_INIT_HIERARCHICAL, MCO_INIT_GROW};
static const char *const placement_names[] = {"surface", "qem", "vertex", NULL};
static const int placement_values[] = {MCO_PLACE_SURFACE, MCO_PLACE_QEM, MCO_PLACE_VERTEX};
static const char *const budget_names[] = {"shape", "area", NULL};
static const int budget_values[] = {MCO_BUDGET_SHAPE, MCO_BUDGET_AREA};

#define FIELD(member) offsetof(mco_coarsen_options, member)

/* In the order of the program's help; the indices below name them. */
enum {
  OPTION_N,
  OPTION_SEED,
  OPTION_INIT,
  OPTION_PLACE,
  OPTION_RELAX,
  OPTION_OPTIMIZE,
  OPTION_MIN_HANDLE,
  OPTION_ADAPT,
  OPTION_SHARP,
  OPTION_FACES_PER_CLUSTER,
  OPTION_BUDGET,
  OPTION_THREADS,
  OPTION_WELD_TOLERANCE,
  OPTION_COUNT
};

static const option table[OPTION_COUNT] = {
    [OPTION_N] = {{.name = "n",
                   .kind = MCO_OPTION_VERTICES,
                   .value_name = "N|P%",
                   .what = "a vertex count or a share like 5%",
                   .min = 1,
                   .max = 4294967294.0,
                   .help = "exactly N vertices, or P% of the cleaned input's (required)"},
                  FIELD(n),
                  FIELD_VERTICES,
                  0,
                  NULL},
    [OPTION_SEED] = {{.name = "seed",
                      .kind = MCO_OPTION_SEED,
                      .value_name = "S",
                      .what = "a whole number from 0 to 2^64 - 1",
                      .help = "the seed of --init grow's seeds"},
                     FIELD(seed),
                     FIELD_U64,
                     0,
                     NULL},
    [OPTION_INIT] = {{.name = "init",
                      .kind = MCO_OPTION_CHOICE,
                      .value_name = "hfc|grow",
                      .choices = init_names,
                      .help = "how the clusters start: hierarchical face clustering by Ward's "
                              "cost, or regions grown from seeds spread by area"},
                     FIELD(init),
                     FIELD_INIT,
                     0,
                     init_values},
    [OPTION_PLACE] = {{.name = "place",
                       .kind = MCO_OPTION_CHOICE,
                       .value_name = "surface|qem|vertex",
                       .choices = placement_names,
                       .help = "where each cluster's vertex goes: the point of the input surface "
                               "nearest its centroid, the point minimising its faces' quadrics, "
                               "or the input vertex nearest its centroid"},
                      FIELD(placement),
                      FIELD_PLACEMENT,
                      0,
                      placement_values},
    [OPTION_RELAX] = {{.name = "relax",
                       .kind = MCO_OPTION_COUNT,
                       .value_name = "R",
                       .what = "a whole number of rounds",
                       .min = 0,
                       .max = MCO_MAX_RELAX_ROUNDS,
                       .min_meaning = "none",
                       .default_value = MCO_DEFAULT_RELAX_ROUNDS,
                       .help = "rounds of relaxation of the vertices on their clusters' faces"},
                      FIELD(relax_rounds),
                      FIELD_INT,
                      1,
                      NULL},
    [OPTION_OPTIMIZE] = {{.name = "optimize",
                          .kind = MCO_OPTION_COUNT,
                          .value_name = "R",
                          .what = "a whole number of rounds",
                          .min = 0,
                          .max = MCO_MAX_OPTIMIZE_ROUNDS,
                          .min_meaning = "the dual as placed",
                          .default_value = MCO_DEFAULT_OPTIMIZE_ROUNDS,
                          .help = "rounds of valence flips and tangential relaxation on the input "
                                  "surface at fixed N"},
                         FIELD(optimize_rounds),
                         FIELD_INT,
                         1,
                         NULL},
    [OPTION_MIN_HANDLE] = {{.name = "min-handle",
                            .kind = MCO_OPTION_REAL,
                            .value_name = "X",
                            .what = "a number of cluster diameters",
                            .min = 0,
                            .max = MCO_MAX_MIN_HANDLE,
                            .min_meaning = "keep every handle",
                            .default_value = MCO_DEFAULT_MIN_HANDLE,
                            .help = "handles around which a disk of perimeter X cluster diameters "
                                    "closes (tubes less than about X/pi diameters around) are cut "
                                    "before clustering"},
                           FIELD(min_handle),
                           FIELD_DOUBLE,
                           1,
                           NULL},
    [OPTION_ADAPT] = {{.name = "adapt",
                       .kind = MCO_OPTION_REAL,
                       .value_name = "G",
                       .what = "the largest ratio of sizes between neighbouring triangles,",
                       .min = 1,
                       .max = MCO_MAX_ADAPT,
                       .min_meaning = "uniform",
                       .default_value = MCO_DEFAULT_ADAPT,
                       .help = "cluster sizes follow the curvature, neighbouring triangles' sizes "
                               "in a ratio of about G at most"},
                      FIELD(adapt),
                      FIELD_DOUBLE,
                      0,
                      NULL},
    [OPTION_SHARP] = {{.name = "sharp",
                       .kind = MCO_OPTION_REAL,
                       .value_name = "DEG",
                       .what = "an angle in degrees",
                       .min = 0,
                       .max = MCO_MAX_SHARP_ANGLE,
                       .min_meaning = "none",
                       .default_value = MCO_DEFAULT_SHARP_ANGLE,
                       .help = "input edges whose faces meet at more than DEG degrees are sharp, "
                               "and the output's vertices and edges follow them where N allows"},
                      FIELD(sharp_angle),
                      FIELD_DOUBLE,
                      1,
                      NULL},
    [OPTION_FACES_PER_CLUSTER] = {{.name = "faces-per-cluster",
                                   .kind = MCO_OPTION_REAL,
                                   .value_name = "S",
                                   .what = "a number",
                                   .min = MCO_MIN_FACES_PER_CLUSTER,
                                   .max = MCO_MAX_FACES_PER_CLUSTER,
                                   .default_value = MCO_DEFAULT_FACES_PER_CLUSTER,
                                   .help = "faces are split until none has more than 1/S of its "
                                           "component's area per cluster"},
                                  FIELD(faces_per_cluster),
                                  FIELD_DOUBLE,
                                  0,
                                  NULL},
    [OPTION_BUDGET] = {{.name = "budget",
                        .kind = MCO_OPTION_CHOICE,
                        .value_name = "shape|area",
                        .choices = budget_names,
                        .help = "how n is shared over the input's parts: as close to the input "
                                "as n allows (a part kept where dropping it would move the "
                                "surface more than its vertices would give the others), or every "
                                "part whose minimum fits, largest first, by area"},
                       FIELD(budget),
                       FIELD_BUDGET,
                       0,
                       budget_values},
    [OPTION_THREADS] = {{.name = "threads",
                         .kind = MCO_OPTION_COUNT,
                         .value_name = "T",
                         .what = "a whole number",
                         .min = 0,
                         .max = MCO_MAX_THREADS,
                         .min_meaning = "all cores",
                         .default_value = 0,
                         .help = "threads of the clean-up, the clustering's first level, the "
                                 "placement, its relaxation and the clusters' check (the result "
                                 "does not depend on them)"},
                        FIELD(clean.threads),
                        FIELD_INT,
                        0,
                        NULL},
    [OPTION_WELD_TOLERANCE] = {{.name = "weld-tolerance",
                                .kind = MCO_OPTION_REAL,
                                .value_name = "T",
                                .what = "a number",
                                .min = 0,
                                .max = MCO_MAX_WELD_TOLERANCE,
                                .default_value = 0,
                                .help = "also weld vertices closer than T times the bounding-box "
                                        "diagonal (0: bit-identical positions only)"},
                               FIELD(clean.weld_tolerance),
                               FIELD_DOUBLE,
                               0,
                               NULL},
};

uint32_t mco_coarsen_option_count(void) { return OPTION_COUNT; }

const mco_coarsen_option_info *mco_coarsen_option_at(uint32_t index) {
  return index < OPTION_COUNT ? &table[index].info : NULL;
}

/* The name without its leading dashes equals `spelled` with "_" for "-". */
static int same_name(const char *name, const char *spelled) {
  for (; *name && *spelled; ++name, ++spelled)
    if (*name != *spelled && !(*name == '_' && *spelled == '-')) return 0;
  return *name == 0 && *spelled == 0;
}

static const option *find(const char *name) {
  if (!name) return NULL;
  while (*name == '-') ++name;
  for (uint32_t i = 0; i < OPTION_COUNT; ++i)
    if (same_name(name, table[i].info.name)) return &table[i];
  return NULL;
}

const mco_coarsen_option_info *mco_coarsen_option_find(const char *name) {
  const option *x = find(name);
  return x ? &x->info : NULL;
}

/* ---- text to values, as the program has always read them ---- */

static int parse_double(const char *s, double *out) {
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  if (errno || end == s || *end || !isfinite(v)) return 0;
  *out = v;
  return 1;
}

static int parse_u64(const char *s, uint64_t *out) {
  char *end = NULL;
  errno = 0;
  if (*s == '-') return 0;
  unsigned long long v = strtoull(s, &end, 10);
  if (errno || end == s || *end) return 0;
  *out = v;
  return 1;
}

/* ---- messages ---- */

/* What the option takes: "a whole number of rounds from 0 (none) to 100",
   "hfc or grow". */
static void takes_text(const option *x, char *text, size_t size) {
  const mco_coarsen_option_info *o = &x->info;
  if (o->kind == MCO_OPTION_CHOICE) {
    size_t used = 0;
    text[0] = 0;
    for (uint32_t i = 0; o->choices[i] && used < size; ++i) {
      const char *glue = i == 0 ? "" : o->choices[i + 1] ? ", " : " or ";
      used += (size_t)snprintf(text + used, size - used, "%s%s", glue, o->choices[i]);
    }
  } else if (o->kind == MCO_OPTION_COUNT || o->kind == MCO_OPTION_REAL) {
    snprintf(text, size, "%s from %g%s%s%s to %g", o->what, o->min, o->min_meaning ? " (" : "",
             o->min_meaning ? o->min_meaning : "", o->min_meaning ? ")" : "", o->max);
  } else {
    snprintf(text, size, "%s", o->what);
  }
}

/* MCO_ERROR_INVALID_ARGUMENT, and the message: `format`'s text, then
   ", not 'VALUE'" when a value was given. */
static mco_result refuse(char *message, size_t size, const char *value, const char *format, ...)
    __attribute__((format(printf, 4, 5)));
static mco_result refuse(char *message, size_t size, const char *value, const char *format, ...) {
  if (!message || !size) return MCO_ERROR_INVALID_ARGUMENT;
  va_list args;
  va_start(args, format);
  int used = vsnprintf(message, size, format, args);
  va_end(args);
  if (value && used >= 0 && (size_t)used < size)
    snprintf(message + used, size - (size_t)used, ", not '%s'", value);
  return MCO_ERROR_INVALID_ARGUMENT;
}

static mco_result unknown(const char *name, char *message, size_t size) {
  /* the known names spelled as this one: the program's (--min-handle) or
     the Python package's keywords (min_handle) */
  int dashes = name && name[0] == '-';
  char known[400] = "";
  size_t used = 0;
  for (uint32_t i = 0; i < OPTION_COUNT && used < sizeof known; ++i) {
    const char *spelled = table[i].info.name;
    used += (size_t)snprintf(known + used, sizeof known - used, "%s%s", i ? ", " : "",
                             !dashes      ? ""
                             : spelled[1] ? "--"
                                          : "-");
    for (; *spelled && used + 1 < sizeof known; ++spelled)
      known[used++] = *spelled == '-' && !dashes ? '_' : *spelled;
    known[used] = 0;
  }
  return refuse(message, size, NULL, "unknown option '%s' (known: %s)", name ? name : "", known);
}

/* n: a count, or a share "P%" */
static mco_result parse_vertices(mco_coarsen_options *options, const char *name, const char *value,
                                 char *message, size_t size) {
  if (!value) return refuse(message, size, NULL, "%s takes %s", name, table[OPTION_N].info.what);
  size_t len = strlen(value);
  if (len > 1 && value[len - 1] == '%') {
    char number[64];
    double share = 0;
    if (len >= sizeof number)
      return refuse(message, size, NULL, "%s: '%s' is not a share", name, value);
    memcpy(number, value, len - 1);
    number[len - 1] = 0;
    if (!parse_double(number, &share) || !(share > 0) || share > 100)
      return refuse(message, size, NULL, "%s: '%s' is not a share in (0%%, 100%%]", name, value);
    options->share = share / 100;
    options->n = 0;
    return MCO_OK;
  }
  uint64_t v = 0;
  if (!parse_u64(value, &v) || v < table[OPTION_N].info.min || v > table[OPTION_N].info.max)
    return refuse(message, size, NULL,
                  "%s takes a positive whole number or a share like 5%%, not '%s'", name, value);
  options->n = (uint32_t)v;
  return MCO_OK;
}

mco_result mco_coarsen_option_parse(mco_coarsen_options *options, const char *name,
                                    const char *value, char *message, size_t size) {
  if (message && size) message[0] = 0;
  const option *x = find(name);
  if (!x) return unknown(name, message, size);
  if (!options) return refuse(message, size, NULL, "%s: no options to set", name);
  const mco_coarsen_option_info *o = &x->info;
  if (o->kind == MCO_OPTION_VERTICES) return parse_vertices(options, name, value, message, size);
  char takes[200];
  takes_text(x, takes, sizeof takes);
  char *field = (char *)options + x->offset;
  if (o->kind == MCO_OPTION_CHOICE) {
    for (uint32_t i = 0; value && o->choices[i]; ++i) {
      if (strcmp(value, o->choices[i]) != 0) continue;
      if (x->type == FIELD_INIT)
        options->init = (mco_init)x->values[i];
      else if (x->type == FIELD_BUDGET)
        options->budget = (mco_budget)x->values[i];
      else
        options->placement = (mco_placement)x->values[i];
      return MCO_OK;
    }
    return refuse(message, size, value, "%s takes %s", name, takes);
  }
  if (o->kind == MCO_OPTION_SEED) {
    uint64_t v = 0;
    if (!value || !parse_u64(value, &v))
      return refuse(message, size, value, "%s takes %s", name, takes);
    memcpy(field, &v, sizeof v);
    return MCO_OK;
  }
  double v = 0;
  int whole = o->kind == MCO_OPTION_COUNT;
  uint64_t count = 0;
  int read = value && (whole ? parse_u64(value, &count) : parse_double(value, &v));
  if (whole) v = count <= (uint64_t)o->max ? (double)count : o->max + 1;
  if (!read || !(v >= o->min && v <= o->max))
    return refuse(message, size, value, "%s takes %s", name, takes);
  if (x->min_is_none && v == o->min) v = -1;
  if (x->type == FIELD_INT) {
    int stored = (int)v;
    memcpy(field, &stored, sizeof stored);
  } else {
    memcpy(field, &v, sizeof v);
  }
  return MCO_OK;
}

/* ---- the options as a run uses them ---- */

/* The value of a numeric field as used: 0 the default, negative none (the
   minimum) where the option has it, else within the range; 0 when it is
   not taken. */
static int resolve(const mco_coarsen_options *options, int index, double *used) {
  const option *x = &table[index];
  const char *field = (const char *)options + x->offset;
  double v;
  if (x->type == FIELD_INT) {
    int stored;
    memcpy(&stored, field, sizeof stored);
    v = stored;
  } else {
    memcpy(&v, field, sizeof v);
  }
  if (v == 0)
    *used = x->info.default_value;
  else if (v < 0 && x->min_is_none)
    *used = x->info.min;
  else if (v >= x->info.min && v <= x->info.max)
    *used = v;
  else
    return 0;
  return 1;
}

static int choice_taken(int index, int value) {
  if (value == 0) return 1;
  for (uint32_t i = 0; table[index].info.choices[i]; ++i)
    if (table[index].values[i] == value) return 1;
  return 0;
}

mco_result mco_coarsen_options_use(const mco_coarsen_options *o, mco_options_used *used) {
  memset(used, 0, sizeof *used);
  double relax = 0, optimize = 0, ignored = 0;
  int ok =
      resolve(o, OPTION_RELAX, &relax) && resolve(o, OPTION_OPTIMIZE, &optimize) &&
      resolve(o, OPTION_MIN_HANDLE, &used->min_handle) && resolve(o, OPTION_ADAPT, &used->adapt) &&
      resolve(o, OPTION_SHARP, &used->sharp_angle) &&
      resolve(o, OPTION_FACES_PER_CLUSTER, &used->faces_per_cluster) &&
      resolve(o, OPTION_THREADS, &ignored) && resolve(o, OPTION_WELD_TOLERANCE, &ignored) &&
      choice_taken(OPTION_INIT, (int)o->init) && choice_taken(OPTION_PLACE, (int)o->placement) &&
      choice_taken(OPTION_BUDGET, (int)o->budget) && (o->n != 0 || (o->share > 0 && o->share <= 1));
  if (!ok) return MCO_ERROR_INVALID_ARGUMENT;
  used->relax_rounds = (uint32_t)relax;
  used->optimize_rounds = (uint32_t)optimize;
  used->max_passes = o->max_passes ? o->max_passes : MCO_DEFAULT_MAX_PASSES;
  used->placement = o->placement ? o->placement : (mco_placement)table[OPTION_PLACE].values[0];
  used->budget = o->budget ? o->budget : (mco_budget)table[OPTION_BUDGET].values[0];
  return MCO_OK;
}

const char *mco_coarsen_choice_name(const char *name, int value) {
  const option *x = find(name);
  if (!x || x->info.kind != MCO_OPTION_CHOICE) return "";
  for (uint32_t i = 0; x->info.choices[i]; ++i)
    if (x->values[i] == value) return x->info.choices[i];
  return x->info.choices[0];
}
