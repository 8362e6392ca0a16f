/*
 * The meshcoarsen program: argument parsing, display on stderr, data (and
 * JSON) on stdout, and the exit codes documented in the README and --help.
 * It uses the public header only: the coarsening options (their parsing
 * and help) come from the library's option table.
 *
 *   meshcoarsen info FILE [--json] [--weld-tolerance T]
 *   meshcoarsen convert IN OUT [--ascii] [--clean] [--weld-tolerance T]
 *   meshcoarsen demo OUT [--resolution R] [--seed S]
 *   meshcoarsen coarsen IN OUT -n N|P% [the options of the library's table]
 *                       [--clusters C.ply] [--report R.html] [--json]
 *   meshcoarsen compare REFERENCE MESH [--json] [--samples N]
 *   meshcoarsen render MESH OUT.png [--compare OTHER] [--size WxH] [--no-edges]
 *                      [--clusters]
 */
#define _GNU_SOURCE
#include "meshcoarsen.h"

#include <errno.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

enum {
  EXIT_OK = 0,
  EXIT_INTERNAL = 1,
  EXIT_USAGE = 2,
  EXIT_INPUT = 3,
  EXIT_OUTPUT = 4,
  EXIT_RANGE = 5,
  EXIT_MEMORY = 6,
  EXIT_INTERRUPTED = 130
};

/* The help, in two parts around the coarsening options, which the
   library's option table gives (print_usage). */
/* A macro's value as text, for the usage text. */
#define TEXT_OF(x) #x
#define TEXT(x) TEXT_OF(x)

static const char usage_head[] =
    "usage: meshcoarsen COMMAND [ARGS]\n"
    "\n"
    "commands:\n"
    "  info FILE [--json] [--weld-tolerance T]\n"
    "      counts of the mesh as read and after clean-up: vertices, faces, components,\n"
    "      boundary edges and loops, non-manifold edges and vertices, duplicates,\n"
    "      degenerate faces, Euler characteristic, genus, bounding box, area\n"
    "  convert IN OUT [--ascii] [--clean] [--weld-tolerance T]\n"
    "      rewrite IN in the format of OUT's extension (--clean: the cleaned mesh)\n"
    "  demo OUT [--resolution R] [--seed S]\n"
    "      write the built-in test surface (genus 2, scan-like triangulation)\n"
    "  coarsen IN OUT -n N|P% [OPTIONS] [--clusters CLUSTERS.ply] [--report REPORT.html]\n"
    "          [--json] [--progress-lines]\n"
    "      a mesh of exactly N vertices (or P% of the cleaned input's), manifold,\n"
    "      oriented like the input; --clusters also writes the clustered input with\n"
    "      each face's cluster and a colour per cluster; --report writes one\n"
    "      self-contained web page about the run: pictures of the input, the\n"
    "      clusters, the output and its distance to the input, histograms of angles,\n"
    "      Q and valence, compare's measures and the run's figures; --progress-lines\n"
    "      writes \"progress DONE STAGE\" lines on stderr as the run goes (DONE from 0\n"
    "      to 1, only forward: for a program that runs this one). OPTIONS:\n";
static const char usage_tail[] =
    "  compare REFERENCE MESH [--json] [--samples N]\n"
    "      quality (Q, angles, valence), two-sided Hausdorff and RMS distance in % of\n"
    "      the reference's diagonal, self-intersections, topology of both\n"
    "  render MESH OUT.png [--compare OTHER] [--size WxH] [--no-edges] [--clusters]\n"
    "      a flat-shaded picture with the edges drawn, the camera fitted to the mesh\n"
    "      (with --compare: both side by side, at one scale; --size is each view's,\n"
    "      default " TEXT(MCO_DEFAULT_RENDER_WIDTH) "x" TEXT(MCO_DEFAULT_RENDER_HEIGHT)
    "); --clusters colours\n"
    "      each face by its cluster, the PLY face property `cluster` that coarsen\n"
    "      --clusters writes (with --compare, each side that has it)\n"
    "  batch IN... -o OUTDIR -n N|P% [--jobs J] [--timeout S] [coarsen's options]\n"
    "      every IN to OUTDIR/<its name> on J processes (default: all cores), a\n"
    "      JSON line per file in OUTDIR/batch.jsonl, files done before skipped, a\n"
    "      file stopped after S seconds; exit code 0 only when all succeeded\n"
    "      (needs the Python package)\n"
    "\n"
    "formats: .ply (ascii, binary; --ascii writes ascii), .obj, .off, .stl;\n"
    "         any of them gzip-compressed as .gz\n"
    "options:\n"
    "  --json               one JSON object on stdout, messages on stderr\n";
static const char usage_end[] =
    "  -q, --quiet          no messages but errors\n"
    "  -h, --help           this text;  --version  the version\n"
    "exit codes: 0 success, 1 internal error (a bug; nothing written), 2 usage error,\n"
    "            3 unreadable or invalid input (or nothing left after clean-up),\n"
    "            4 output not written, 5 n out of range, 6 out of memory,\n"
    "            130 interrupted (nothing written)\n";

static int quiet = 0;

static int usage_error(const char *format, ...) __attribute__((format(printf, 1, 2)));
static int usage_error(const char *format, ...) {
  va_list args;
  va_start(args, format);
  fprintf(stderr, "meshcoarsen: ");
  vfprintf(stderr, format, args);
  fprintf(stderr, "\nTry 'meshcoarsen --help'.\n");
  va_end(args);
  return EXIT_USAGE;
}

/* ---- the coarsening options, from the library's table ---- */

/* The table's option that `arg` is, spelled as this program spells it
   ("--min-handle", "-n"), or NULL. */
static const mco_coarsen_option_info *coarsen_option(const char *arg) {
  const char *name = arg[0] != '-' ? NULL : arg[1] == '-' ? arg + 2 : arg + 1;
  const mco_coarsen_option_info *o = name ? mco_coarsen_option_find(name) : NULL;
  if (!o || strcmp(o->name, name) != 0 || (name - arg == 1) != (o->name[1] == 0)) return NULL;
  return o;
}

/* `text` from column `column` on, broken into lines before column 80 that
   go on at column `indent`. */
static void print_wrapped(FILE *f, const char *text, int column, int indent) {
  while (*text) {
    int room = 80 - column, len = (int)strlen(text), cut = len;
    if (len > room) {
      for (cut = room; cut > 0 && text[cut] != ' '; --cut) {
      }
      if (cut == 0) cut = len; /* a word longer than the line */
    }
    fprintf(f, "%.*s\n", cut, text);
    text += cut;
    while (*text == ' ') ++text;
    if (*text) fprintf(f, "%*s", indent, "");
    column = indent;
  }
}

/* One option of the table in the help: its spelling and value, what it
   does, the values it takes and its default. */
static void print_option(FILE *f, const mco_coarsen_option_info *o, int indent, int width) {
  char flag[80], text[800], range[200] = "";
  snprintf(flag, sizeof flag, "%s%s %s", o->name[1] ? "--" : "-", o->name, o->value_name);
  if (o->kind == MCO_OPTION_COUNT || o->kind == MCO_OPTION_REAL)
    snprintf(range, sizeof range, "; %g%s%s%s to %g, default %g", o->min,
             o->min_meaning ? " (" : "", o->min_meaning ? o->min_meaning : "",
             o->min_meaning ? ")" : "", o->max, o->default_value);
  else if (o->kind == MCO_OPTION_SEED)
    snprintf(range, sizeof range, "; %s, default %g", o->what, o->default_value);
  else if (o->kind == MCO_OPTION_CHOICE)
    snprintf(range, sizeof range, "; default %s", o->choices[0]);
  snprintf(text, sizeof text, "%s%s", o->help, range);
  int column = indent + (int)strlen(flag);
  fprintf(f, "%*s%s", indent, "", flag);
  if (column + 1 < indent + width) {
    fprintf(f, "%*s", indent + width - column, "");
  } else {
    fprintf(f, "\n%*s", indent + width, "");
  }
  print_wrapped(f, text, indent + width, indent + width);
}

static void print_usage(FILE *f) {
  fputs(usage_head, f);
  for (uint32_t i = 0; i < mco_coarsen_option_count(); ++i)
    print_option(f, mco_coarsen_option_at(i), 6, 23);
  fputs(usage_tail, f);
  print_option(f, mco_coarsen_option_find("weld-tolerance"), 2, 21);
  fputs(usage_end, f);
}

/* Sets --weld-tolerance of info and convert as coarsen takes it; the exit
   code. */
static int set_weld_tolerance(const char *flag, const char *value, mco_clean_options *clean) {
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.clean = *clean;
  char message[1200];
  if (mco_coarsen_option_parse(&o, flag, value, message, sizeof message) != MCO_OK)
    return usage_error("%s", message);
  *clean = o.clean;
  return EXIT_OK;
}

static int exit_code_for(mco_result r, int reading) {
  switch (r) {
    case MCO_OK: return EXIT_OK;
    case MCO_ERROR_OUT_OF_MEMORY: return EXIT_MEMORY;
    case MCO_ERROR_WRITE: return EXIT_OUTPUT;
    case MCO_ERROR_UNKNOWN_FORMAT: return reading ? EXIT_INPUT : EXIT_USAGE;
    default: return reading ? EXIT_INPUT : EXIT_OUTPUT;
  }
}

static void print_error(const mco_error *e) {
  char text[1200];
  mco_error_format(e, text, sizeof text);
  fprintf(stderr, "meshcoarsen: %s\n", text);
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

/* Reads `path`; on failure prints the located error and gives the exit
   code (else 0). */
static int read_or_report(const char *path, mco_mesh *mesh) {
  mco_error error;
  mco_result r = mco_read(path, mesh, &error);
  if (r == MCO_OK) return EXIT_OK;
  print_error(&error);
  return exit_code_for(r, 1);
}

/* ---- info ---- */

static void print_stats(const char *title, const mco_mesh_stats *s) {
  printf("%s\n", title);
  printf("  vertices              %u (%u referenced)\n", s->vertices, s->referenced_vertices);
  printf("  faces                 %u\n", s->faces);
  printf("  components            %u by vertex, %u by edge\n", s->components, s->edge_components);
  printf("  edges                 %llu\n", (unsigned long long)s->edges);
  printf("  boundary edges        %llu in %u loops\n", (unsigned long long)s->boundary_edges,
         s->boundary_loops);
  printf("  non-manifold          %llu edges, %u vertices\n",
         (unsigned long long)s->nonmanifold_edges, s->nonmanifold_vertices);
  printf("  duplicate positions   %u\n", s->duplicate_positions);
  printf("  degenerate faces      %u (repeated index), %u zero-area\n", s->degenerate_faces,
         s->zero_area_faces);
  printf("  duplicate faces       %u\n", s->duplicate_faces);
  printf("  Euler characteristic  %lld\n", (long long)s->euler_characteristic);
  printf("  bounding box          [%g %g %g] - [%g %g %g]\n", s->bbox_min[0], s->bbox_min[1],
         s->bbox_min[2], s->bbox_max[0], s->bbox_max[1], s->bbox_max[2]);
  printf("  area                  %g\n", s->area);
}

static int command_info(int argc, char **argv) {
  const char *path = NULL;
  int json = 0;
  mco_clean_options clean_options;
  memset(&clean_options, 0, sizeof clean_options);
  for (int i = 0; i < argc; ++i) {
    if (strcmp(argv[i], "--json") == 0) {
      json = 1;
    } else if (strcmp(argv[i], "--weld-tolerance") == 0) {
      const char *flag = argv[i], *value = i + 1 < argc ? argv[++i] : NULL;
      int code = set_weld_tolerance(flag, value, &clean_options);
      if (code != EXIT_OK) return code;
    } else if (argv[i][0] == '-' && argv[i][1])
      return usage_error("info: unknown option '%s'", argv[i]);
    else if (!path)
      path = argv[i];
    else
      return usage_error("info: unexpected argument '%s'", argv[i]);
  }
  if (!path) return usage_error("info: no input file");
  double t0 = mco_seconds();
  mco_mesh mesh;
  int code = read_or_report(path, &mesh);
  if (code != EXIT_OK) return code;
  double t1 = mco_seconds();
  mco_mesh_stats raw, clean;
  memset(&clean, 0, sizeof clean);
  mco_result r = mco_mesh_stats_compute(&mesh, &raw);
  double t2 = mco_seconds();
  mco_clean_report report;
  memset(&report, 0, sizeof report);
  if (r == MCO_OK) r = mco_clean_in_place(&mesh, &clean_options, &report);
  int empty = r == MCO_ERROR_EMPTY;
  if (empty) r = MCO_OK;
  mco_mesh_free(&mesh);
  double t3 = mco_seconds();
  if (r != MCO_OK) {
    fprintf(stderr, "meshcoarsen: %s: %s\n", path, mco_result_string(r));
    return exit_code_for(r, 1);
  }
  if (json) {
    mco_info_seconds seconds = {t1 - t0, t2 - t1, t3 - t2};
    char *text = mco_info_json(path, &raw, &report, &clean_options, &seconds);
    mco_clean_report_free(&report);
    if (!text) {
      fprintf(stderr, "meshcoarsen: %s: out of memory\n", path);
      return EXIT_MEMORY;
    }
    printf("%s\n", text);
    mco_free(text);
    if (fflush(stdout) != 0 || ferror(stdout)) {
      fprintf(stderr, "meshcoarsen: cannot write to standard output\n");
      return EXIT_OUTPUT;
    }
    return EXIT_OK;
  }
  /* the report describes the cleaned mesh: its statistics and components */
  clean = report.result;
  const mco_component *components = report.components;
  uint32_t component_count = report.component_count;
  int gzipped = 0;
  mco_format format = mco_format_from_path(path, &gzipped);
  int64_t total_genus = 0;
  for (uint32_t i = 0; i < component_count; ++i) total_genus += components[i].genus;
  printf("%s (%s%s)\n", path, mco_format_name(format), gzipped ? ", gzip" : "");
  print_stats("as read:", &raw);
  print_stats("after clean-up:", &clean);
  printf("  genus                 %lld (sum over components)%s\n", (long long)total_genus,
         report.orientation_cuts ? ", not orientable" : "");
  printf(
      "clean-up: %u vertices welded, %u unreferenced, %u degenerate and %u duplicate faces "
      "dropped,\n"
      "  %u zero-area faces kept, %llu non-manifold edges cut, %u vertices split (%u copies),\n"
      "  %u faces flipped, %llu orientation cuts\n",
      report.welded_vertices, report.unreferenced_vertices, report.degenerate_faces,
      report.duplicate_faces, report.zero_area_faces, (unsigned long long)report.nonmanifold_edges,
      report.nonmanifold_vertices, report.vertex_copies, report.flipped_faces,
      (unsigned long long)report.orientation_cuts);
  uint32_t shown = component_count < 20 ? component_count : 20;
  printf("components (edge-connected, after clean-up): %u\n", component_count);
  for (uint32_t i = 0; i < shown; ++i)
    printf("  #%u: %u faces, %u vertices, %u boundary loops, chi %lld, genus %d, area %g\n", i,
           components[i].faces, components[i].vertices, components[i].boundary_loops,
           (long long)components[i].euler_characteristic, components[i].genus, components[i].area);
  if (shown < component_count) printf("  ... %u more\n", component_count - shown);
  mco_clean_report_free(&report);
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "meshcoarsen: cannot write to standard output\n");
    return EXIT_OUTPUT;
  }
  return EXIT_OK;
}

/* Writes `mesh` to `out`, says so, releases the mesh; the exit code. */
static int write_and_free(const char *out, mco_mesh *mesh, const mco_write_options *options) {
  mco_error error;
  mco_result r = mco_write(out, mesh, options, &error);
  if (r != MCO_OK) {
    print_error(&error);
  } else if (!quiet) {
    fprintf(stderr, "meshcoarsen: wrote %s: %u vertices, %u faces\n", out, mesh->vertex_count,
            mesh->face_count);
  }
  mco_mesh_free(mesh);
  return exit_code_for(r, 0);
}

/* ---- convert ---- */

static int command_convert(int argc, char **argv) {
  const char *in = NULL, *out = NULL;
  int clean = 0;
  mco_write_options write_options;
  memset(&write_options, 0, sizeof write_options);
  mco_clean_options clean_options;
  memset(&clean_options, 0, sizeof clean_options);
  for (int i = 0; i < argc; ++i) {
    if (strcmp(argv[i], "--ascii") == 0)
      write_options.ascii = 1;
    else if (strcmp(argv[i], "--clean") == 0)
      clean = 1;
    else if (strcmp(argv[i], "--weld-tolerance") == 0) {
      const char *flag = argv[i], *value = i + 1 < argc ? argv[++i] : NULL;
      int code = set_weld_tolerance(flag, value, &clean_options);
      if (code != EXIT_OK) return code;
      clean = 1;
    } else if (argv[i][0] == '-' && argv[i][1])
      return usage_error("convert: unknown option '%s'", argv[i]);
    else if (!in)
      in = argv[i];
    else if (!out)
      out = argv[i];
    else
      return usage_error("convert: unexpected argument '%s'", argv[i]);
  }
  if (!in || !out) return usage_error("convert: needs an input and an output file");
  if (mco_format_from_path(out, NULL) == MCO_FORMAT_UNKNOWN)
    return usage_error(
        "convert: unknown output format '%s' (use .ply, .obj, .off or .stl, optionally .gz)", out);
  mco_mesh mesh;
  int code = read_or_report(in, &mesh);
  if (code != EXIT_OK) return code;
  if (clean) {
    mco_result r = mco_clean_in_place(&mesh, &clean_options, NULL);
    if (r != MCO_OK) {
      mco_mesh_free(&mesh);
      fprintf(stderr, "meshcoarsen: %s: clean-up failed: %s\n", in, mco_result_string(r));
      return exit_code_for(r, 1);
    }
  }
  return write_and_free(out, &mesh, &write_options);
}

/* ---- demo ---- */

static int command_demo(int argc, char **argv) {
  const char *out = NULL;
  mco_demo_options options;
  memset(&options, 0, sizeof options);
  for (int i = 0; i < argc; ++i) {
    uint64_t v = 0;
    if (strcmp(argv[i], "--resolution") == 0) {
      if (i + 1 >= argc || !parse_u64(argv[++i], &v) || v < MCO_MIN_DEMO_RESOLUTION ||
          v > MCO_MAX_DEMO_RESOLUTION)
        return usage_error("--resolution takes a whole number from %d to %d",
                           MCO_MIN_DEMO_RESOLUTION, MCO_MAX_DEMO_RESOLUTION);
      options.resolution = (uint32_t)v;
    } else if (strcmp(argv[i], "--seed") == 0) {
      if (i + 1 >= argc || !parse_u64(argv[++i], &v))
        return usage_error("--seed takes a whole number");
      options.seed = v;
    } else if (argv[i][0] == '-' && argv[i][1])
      return usage_error("demo: unknown option '%s'", argv[i]);
    else if (!out)
      out = argv[i];
    else
      return usage_error("demo: unexpected argument '%s'", argv[i]);
  }
  if (!out) return usage_error("demo: no output file");
  if (mco_format_from_path(out, NULL) == MCO_FORMAT_UNKNOWN)
    return usage_error(
        "demo: unknown output format '%s' (use .ply, .obj, .off or .stl, optionally .gz)", out);
  mco_mesh mesh;
  mco_result r = mco_demo_mesh(&options, &mesh);
  if (r != MCO_OK) {
    fprintf(stderr, "meshcoarsen: demo: %s\n", mco_result_string(r));
    return r == MCO_ERROR_OUT_OF_MEMORY ? EXIT_MEMORY : EXIT_USAGE;
  }
  return write_and_free(out, &mesh, NULL);
}

/* ---- coarsen ---- */

static volatile sig_atomic_t interrupted = 0;

static void on_interrupt(int signal_number) {
  (void)signal_number;
  interrupted = 1;
}

typedef struct progress_state {
  int show;  /* stderr is a terminal and not quiet */
  int lines; /* --progress-lines: "progress DONE STAGE" lines instead, for a program */
  int shown;
  double start;      /* when the run began (mco_seconds) */
  double last_shown; /* when the line was last written */
  int last_percent;  /* what it said */
  const char *last_stage;
} progress_state;

/* Seconds as m:ss (or h:mm:ss). */
static void format_duration(double seconds, char *out, size_t size) {
  long s = seconds > 0 ? (long)(seconds + 0.5) : 0;
  if (s >= 3600)
    snprintf(out, size, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    snprintf(out, size, "%ld:%02ld", s / 60, s % 60);
}

/* One line on the terminal, written again in place: the stage, the share
   of the run done (which only moves forward), the time since the start
   and, once there is enough to go by, an estimate of what is left (at
   most ten times a second, or when the stage or percentage changes). */
static int show_progress(void *user, const char *stage, double done) {
  progress_state *p = (progress_state *)user;
  int percent = (int)(100 * done);
  int same = p->shown && percent == p->last_percent && stage == p->last_stage;
  if (p->lines && !same) {
    fprintf(stderr, "progress %.4f %s\n", done, stage);
    fflush(stderr);
    p->shown = 1, p->last_percent = percent, p->last_stage = stage;
  }
  if (!p->show) return interrupted != 0;
  double now = mco_seconds(), elapsed = now - p->start;
  if (same && now - p->last_shown < 0.1) return interrupted != 0;
  char spent[32], left[48] = "";
  format_duration(elapsed, spent, sizeof spent);
  if (done >= 0.05 && done < 1 && elapsed >= 0.25) {
    char rest[24];
    format_duration(elapsed * (1 - done) / done, rest, sizeof rest);
    snprintf(left, sizeof left, ", about %s left", rest);
  }
  fprintf(stderr, "\rmeshcoarsen: %-9s %3d%%  %s%-22s", stage, percent, spent, left);
  fflush(stderr);
  p->shown = 1;
  p->last_shown = now;
  p->last_percent = percent;
  p->last_stage = stage;
  return interrupted != 0;
}

/* A coarsening: what the command line asks, then what the run holds. */
typedef struct coarsen_run {
  const char *in, *out, *clusters_path, *report_path, *n_text;
  int json;
  mco_coarsen_options options;
  progress_state progress;
  mco_mesh mesh;   /* the input as read (kept until the --report page is written) */
  mco_mesh coarse; /* the output */
  mco_mesh_stats input_stats;
  mco_coarsen_report report;
  double t0, t1, t2, t3; /* before reading, read, coarsened, written */
} coarsen_run;

/* A failed coarsening: the message on stderr and, with --json, one object
   on stdout that says what failed, where and with which exit code. */
static int coarsen_failure(const coarsen_run *run, mco_result r, int code, const char *stage,
                           const char *message) {
  fprintf(stderr, "meshcoarsen: %s\n", message);
  if (run->json) {
    char *text = mco_coarsen_failure_json(run->in, r, code, stage, message, &run->report);
    if (text) printf("%s\n", text);
    mco_free(text);
  }
  return code;
}

/* The command line: the options of the library's table, the program's own
   and the two files; a usage error's exit code, else 0. */
static int parse_coarsen(int argc, char **argv, coarsen_run *run) {
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i];
    const mco_coarsen_option_info *option = coarsen_option(a);
    if (option) {
      const char *value = i + 1 < argc ? argv[++i] : NULL;
      char message[1200];
      if (mco_coarsen_option_parse(&run->options, a, value, message, sizeof message) != MCO_OK)
        return usage_error("%s", message);
      if (option->kind == MCO_OPTION_VERTICES) run->n_text = value;
    } else if (strcmp(a, "--json") == 0) {
      run->json = 1;
    } else if (strcmp(a, "--progress-lines") == 0) {
      run->progress.lines = 1;
    } else if (strcmp(a, "--clusters") == 0) {
      if (i + 1 >= argc) return usage_error("--clusters takes a .ply file");
      run->clusters_path = argv[++i];
    } else if (strcmp(a, "--report") == 0) {
      if (i + 1 >= argc) return usage_error("--report takes an .html file");
      run->report_path = argv[++i];
    } else if (a[0] == '-' && a[1]) {
      return usage_error("coarsen: unknown option '%s'", a);
    } else if (!run->in) {
      run->in = a;
    } else if (!run->out) {
      run->out = a;
    } else {
      return usage_error("coarsen: unexpected argument '%s'", a);
    }
  }
  if (!run->in || !run->out) return usage_error("coarsen: needs an input and an output file");
  if (!run->n_text)
    return usage_error("coarsen: -n is required (a vertex count or a share like 5%%)");
  return EXIT_OK;
}

/* The outputs' formats, and the --report page's folder, before the run. */
static int check_outputs(const coarsen_run *run) {
  if (mco_format_from_path(run->out, NULL) == MCO_FORMAT_UNKNOWN)
    return usage_error(
        "coarsen: unknown output format '%s' (use .ply, .obj, .off or .stl, optionally .gz)",
        run->out);
  if (run->clusters_path && mco_format_from_path(run->clusters_path, NULL) != MCO_FORMAT_PLY)
    return usage_error("--clusters writes a .ply file, not '%s'", run->clusters_path);
  const char *page = run->report_path;
  if (!page) return EXIT_OK;
  size_t len = strlen(page);
  if (!((len > 5 && strcasecmp(page + len - 5, ".html") == 0) ||
        (len > 4 && strcasecmp(page + len - 4, ".htm") == 0)))
    return usage_error("--report writes an .html file, not '%s'", page);
  /* a folder that is not there fails now, not after the run */
  char folder[4096];
  snprintf(folder, sizeof folder, "%s", page);
  char *slash = strrchr(folder, '/');
  if (!slash)
    snprintf(folder, sizeof folder, ".");
  else
    slash[slash == folder] = 0; /* "/x.html": the root */
  if (access(folder, W_OK | X_OK) == 0) return EXIT_OK;
  char message[1400];
  snprintf(message, sizeof message, "%.600s: cannot write: %s (in folder %.600s)", page,
           strerror(errno), folder);
  return coarsen_failure(run, MCO_ERROR_WRITE, EXIT_OUTPUT, "report", message);
}

static int read_input(coarsen_run *run) {
  run->options.keep_clusters = run->clusters_path != NULL || run->report_path != NULL;
  run->progress.show = !quiet && !run->progress.lines && isatty(2);
  run->options.progress = show_progress;
  run->options.progress_user = &run->progress;
  signal(SIGINT, on_interrupt);
  run->t0 = mco_seconds();
  mco_error error;
  mco_result r = mco_read(run->in, &run->mesh, &error);
  run->t1 = mco_seconds();
  if (r == MCO_OK) return EXIT_OK;
  char message[1400];
  mco_error_format(&error, message, sizeof message);
  return coarsen_failure(run, r, exit_code_for(r, 1), "read", message);
}

/* The coarsening; on failure what went wrong, and the exit code. */
static int coarsen_input(coarsen_run *run) {
  mco_result r = MCO_OK;
  if (run->json) r = mco_mesh_stats_compute(&run->mesh, &run->input_stats);
  /* the report needs the input as read: only then is it kept */
  run->progress.start = mco_seconds(); /* the shares are of the coarsening alone */
  if (r == MCO_OK)
    r = run->report_path
            ? mco_coarsen(&run->mesh, &run->options, &run->coarse, &run->report)
            : mco_coarsen_consume(&run->mesh, &run->options, &run->coarse, &run->report);
  if (!run->report_path) mco_mesh_free(&run->mesh);
  if (run->progress.shown && run->progress.show) fputc('\n', stderr);
  run->t2 = mco_seconds();
  if (r == MCO_OK) return EXIT_OK;
  const mco_coarsen_report *report = &run->report;
  char message[1400];
  int code = exit_code_for(r, 1);
  if (r == MCO_ERROR_RANGE) {
    snprintf(message, sizeof message,
             "%s: -n %u is out of range: this mesh takes %u to %u vertices", run->in,
             report->n_asked, report->n_min, report->n_max);
    code = EXIT_RANGE;
  } else if (r == MCO_ERROR_CANCELLED) {
    snprintf(message, sizeof message, "interrupted, nothing written");
    code = EXIT_INTERRUPTED;
  } else if (r == MCO_ERROR_INTERNAL) {
    snprintf(message, sizeof message,
             "%s: internal error in stage %s making %u vertices (a bug: please report it)", run->in,
             report->stage ? report->stage : "coarsen", report->n_asked);
    code = EXIT_INTERNAL;
  } else {
    snprintf(message, sizeof message, "%s: %s", run->in, mco_result_string(r));
  }
  return coarsen_failure(run, r, code, report->stage, message);
}

/* What the JSON and the page say beyond the library's report. */
static mco_coarsen_json_extras extras_of(const coarsen_run *run) {
  mco_coarsen_json_extras extras = {run->in,          run->out,          &run->input_stats,
                                    run->n_text,      run->t1 - run->t0, run->t3 - run->t2,
                                    run->t3 - run->t0};
  return extras;
}

/* The output, the clusters and the --report page. */
static int write_outputs(coarsen_run *run) {
  mco_error error;
  char message[1400];
  mco_write_options write_options;
  memset(&write_options, 0, sizeof write_options);
  mco_result r = mco_write(run->out, &run->coarse, &write_options, &error);
  if (r == MCO_OK && run->clusters_path) {
    mco_write_options labelled;
    memset(&labelled, 0, sizeof labelled);
    labelled.face_labels = run->report.face_cluster;
    r = mco_write(run->clusters_path, &run->report.clusters, &labelled, &error);
  }
  run->t3 = mco_seconds();
  if (r != MCO_OK) {
    mco_error_format(&error, message, sizeof message);
    return coarsen_failure(run, r, exit_code_for(r, 0), "write", message);
  }
  if (!quiet)
    fprintf(stderr, "meshcoarsen: wrote %s: %u vertices, %u faces (%.2f s)\n", run->out,
            run->coarse.vertex_count, run->coarse.face_count, run->t3 - run->t0);
  if (!run->report_path) return EXIT_OK;
  mco_coarsen_json_extras extras = extras_of(run);
  r = mco_write_report_html(run->report_path, &run->mesh, &run->coarse, &run->report, &run->options,
                            &extras, &error);
  mco_mesh_free(&run->mesh);
  if (r != MCO_OK) {
    mco_error_format(&error, message, sizeof message);
    return coarsen_failure(run, r, exit_code_for(r, 0), "report", message);
  }
  if (!quiet)
    fprintf(stderr, "meshcoarsen: wrote %s (%.2f s)\n", run->report_path, mco_seconds() - run->t3);
  return EXIT_OK;
}

/* With --json, the run's object on stdout; stdout flushed. */
static int print_json(const coarsen_run *run) {
  if (run->json) {
    mco_coarsen_json_extras extras = extras_of(run);
    char *text = mco_coarsen_json(&run->report, &run->options, &run->coarse, &extras);
    if (!text) return exit_code_for(MCO_ERROR_OUT_OF_MEMORY, 1);
    printf("%s\n", text);
    mco_free(text);
  }
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "meshcoarsen: cannot write to standard output\n");
    return EXIT_OUTPUT;
  }
  return EXIT_OK;
}

static int command_coarsen(int argc, char **argv) {
  coarsen_run run;
  memset(&run, 0, sizeof run);
  int code = parse_coarsen(argc, argv, &run);
  if (code == EXIT_OK) code = check_outputs(&run);
  if (code == EXIT_OK) code = read_input(&run);
  if (code == EXIT_OK) code = coarsen_input(&run);
  if (code == EXIT_OK) code = write_outputs(&run);
  if (code == EXIT_OK) code = print_json(&run);
  mco_mesh_free(&run.mesh);
  mco_mesh_free(&run.coarse);
  mco_coarsen_report_free(&run.report);
  return code;
}

/* ---- compare ---- */

static int command_compare(int argc, char **argv) {
  const char *paths[2] = {NULL, NULL};
  int json = 0;
  uint64_t samples = MCO_DEFAULT_COMPARE_SAMPLES;
  for (int i = 0; i < argc; ++i) {
    if (strcmp(argv[i], "--json") == 0) {
      json = 1;
    } else if (strcmp(argv[i], "--samples") == 0) {
      if (i + 1 >= argc || !parse_u64(argv[++i], &samples) || samples < MCO_MIN_COMPARE_SAMPLES ||
          samples > MCO_MAX_COMPARE_SAMPLES)
        return usage_error("--samples takes a whole number from %d to %d", MCO_MIN_COMPARE_SAMPLES,
                           MCO_MAX_COMPARE_SAMPLES);
    } else if (argv[i][0] == '-' && argv[i][1]) {
      return usage_error("compare: unknown option '%s'", argv[i]);
    } else if (!paths[0]) {
      paths[0] = argv[i];
    } else if (!paths[1]) {
      paths[1] = argv[i];
    } else {
      return usage_error("compare: unexpected argument '%s'", argv[i]);
    }
  }
  if (!paths[1]) return usage_error("compare: needs a reference and a mesh");
  mco_mesh meshes[2];
  for (int k = 0; k < 2; ++k) {
    int code = read_or_report(paths[k], &meshes[k]);
    if (code != EXIT_OK) {
      if (k) mco_mesh_free(&meshes[0]);
      return code;
    }
  }
  double t0 = mco_seconds();
  mco_compare_result c;
  mco_result r =
      mco_compare(&meshes[0], &meshes[1], (uint32_t)samples, MCO_DEFAULT_COMPARE_SEED, &c);
  double t1 = mco_seconds();
  if (r != MCO_OK) {
    fprintf(stderr, "meshcoarsen: compare: %s\n", mco_result_string(r));
    mco_mesh_free(&meshes[0]);
    mco_mesh_free(&meshes[1]);
    return exit_code_for(r, 1);
  }
  if (json) {
    char *text = mco_compare_json(&c, &meshes[0], &meshes[1], paths[0], paths[1], t1 - t0);
    if (text)
      printf("%s\n", text);
    else
      r = MCO_ERROR_OUT_OF_MEMORY;
    mco_free(text);
  } else {
    printf("%s against %s\n", paths[1], paths[0]);
    printf("  quality Q            min %.4f  mean %.4f\n", c.q_min, c.q_mean);
    printf("  smallest angle       min %.2f  mean %.2f deg, %.3f%% of triangles below 30\n",
           c.min_angle_min, c.min_angle_mean, c.pct_angle_below_30);
    printf("  valence (interior)   %.2f%% six, %.2f%% five to seven, of %llu\n",
           c.pct_valence6_interior, c.pct_valence5to7_interior,
           (unsigned long long)c.interior_vertices);
    printf("  smallest angles      ");
    for (int b = 0; b < MCO_ANGLE_BINS; ++b)
      printf("%s%d-%d: %llu", b ? ", " : "", 10 * b, 10 * b + 10,
             (unsigned long long)c.angle_histogram[b]);
    printf(" triangles\n  valences             ");
    for (int b = 0; b < MCO_VALENCE_BINS; ++b)
      printf("%s%s%d: %llu", b ? ", " : "",
             b == 0                      ? "<="
             : b == MCO_VALENCE_BINS - 1 ? ">="
                                         : "",
             b + 3, (unsigned long long)c.valence_histogram[b]);
    printf(" interior vertices\n");
    printf("  Hausdorff            %.4f%% of the diagonal (mesh->ref %.4f%%, ref->mesh %.4f%%)\n",
           c.hausdorff_pct, c.hausdorff_mesh_to_reference_pct, c.hausdorff_reference_to_mesh_pct);
    printf("  RMS                  %.4f%%\n", c.rms_pct);
    printf("  self-intersections   %llu\n", (unsigned long long)c.self_intersections);
  }
  mco_mesh_free(&meshes[0]);
  mco_mesh_free(&meshes[1]);
  if (fflush(stdout) != 0 || ferror(stdout)) return EXIT_OUTPUT;
  return EXIT_OK;
}

/* ---- render ---- */

/* What `render` was asked: one mesh or two (--compare), the picture's
   path, the renderer's options, whether faces are coloured by cluster. */
typedef struct render_request {
  const char *paths[2], *out;
  mco_render_options options;
  int clusters;
} render_request;

static int parse_render(int argc, char **argv, render_request *q) {
  memset(q, 0, sizeof *q);
  for (int i = 0; i < argc; ++i) {
    if (strcmp(argv[i], "--compare") == 0) {
      if (i + 1 >= argc) return usage_error("--compare takes a mesh file");
      q->paths[1] = argv[++i];
    } else if (strcmp(argv[i], "--no-edges") == 0) {
      q->options.no_edges = 1;
    } else if (strcmp(argv[i], "--clusters") == 0) {
      q->clusters = 1;
    } else if (strcmp(argv[i], "--size") == 0) {
      unsigned w = 0, h = 0;
      char tail = 0;
      if (i + 1 >= argc || sscanf(argv[++i], "%ux%u%c", &w, &h, &tail) != 2 || w < 16 || h < 16 ||
          w > MCO_MAX_RENDER_SIZE || h > MCO_MAX_RENDER_SIZE)
        return usage_error("--size takes WIDTHxHEIGHT, each from %d to %d", MCO_MIN_RENDER_SIZE,
                           MCO_MAX_RENDER_SIZE);
      q->options.width = w, q->options.height = h;
    } else if (argv[i][0] == '-' && argv[i][1]) {
      return usage_error("render: unknown option '%s'", argv[i]);
    } else if (!q->paths[0]) {
      q->paths[0] = argv[i];
    } else if (!q->out) {
      q->out = argv[i];
    } else {
      return usage_error("render: unexpected argument '%s'", argv[i]);
    }
  }
  if (!q->paths[0] || !q->out) return usage_error("render: needs a mesh and an output .png");
  size_t len = strlen(q->out);
  if (len < 4 || strcasecmp(q->out + len - 4, ".png") != 0)
    return usage_error("render: the output is a .png file, not '%s'", q->out);
  return EXIT_OK;
}

/* The face property `cluster` of each of the `count` meshes into
   labels[k]: each side its own clusters; with --compare a side without
   them is drawn plain, but one side at least has them (else the error,
   and EXIT_INPUT). */
static int read_clusters(const render_request *q, const mco_mesh *meshes, uint32_t count,
                         uint32_t **labels) {
  mco_error error, first, other;
  int found = 0, missing = 0;
  for (uint32_t k = 0; k < count; ++k) {
    uint32_t n = 0;
    mco_result lr = mco_read_face_property(q->paths[k], "cluster", &labels[k], &n, &error);
    if (lr == MCO_OK && n != meshes[k].face_count) {
      mco_free(labels[k]);
      labels[k] = NULL;
      /* the library gives one value per face; a file changed between the reads */
      lr = error.code = MCO_ERROR_PARSE;
      snprintf(error.file, sizeof error.file, "%s", q->paths[k]);
      error.line = 0, error.offset = -1;
      snprintf(error.message, sizeof error.message, "%u 'cluster' values for %u faces", n,
               meshes[k].face_count);
    }
    if (lr == MCO_OK) {
      ++found;
      continue;
    }
    if (!missing++) first = error;
    other = error;
  }
  char text[1200];
  if (found && missing && !quiet) {
    mco_error_format(&other, text, sizeof text);
    fprintf(stderr, "meshcoarsen: %s; drawn without clusters\n", text);
  }
  if (found) return EXIT_OK;
  mco_error_format(&first, text, sizeof text);
  if (count == 1)
    fprintf(stderr, "meshcoarsen: %s (meshcoarsen coarsen --clusters writes it)\n", text);
  else
    fprintf(stderr,
            "meshcoarsen: render --clusters: neither %s nor %s has a face property "
            "'cluster' (meshcoarsen coarsen --clusters writes it)\n",
            q->paths[0], q->paths[1]);
  return EXIT_INPUT;
}

static int command_render(int argc, char **argv) {
  render_request q;
  int code = parse_render(argc, argv, &q);
  if (code != EXIT_OK) return code;
  mco_mesh meshes[2];
  memset(meshes, 0, sizeof meshes);
  const mco_mesh *views[2] = {&meshes[0], &meshes[1]};
  uint32_t *labels[2] = {NULL, NULL};
  uint32_t count = q.paths[1] ? 2 : 1;
  for (uint32_t k = 0; k < count && code == EXIT_OK; ++k)
    code = read_or_report(q.paths[k], &meshes[k]);
  if (code == EXIT_OK && q.clusters) code = read_clusters(&q, meshes, count, labels);
  mco_error error;
  const uint32_t *label_views[2] = {labels[0], labels[1]};
  mco_result r = code == EXIT_OK ? mco_render_png(q.out, views, q.clusters ? label_views : NULL,
                                                  count, &q.options, &error)
                                 : MCO_OK;
  for (uint32_t k = 0; k < count; ++k) {
    mco_mesh_free(&meshes[k]);
    mco_free(labels[k]);
  }
  if (code != EXIT_OK) return code;
  if (r != MCO_OK) {
    print_error(&error);
    return exit_code_for(r, 0);
  }
  if (!quiet) fprintf(stderr, "meshcoarsen: wrote %s\n", q.out);
  return EXIT_OK;
}

/* ---- batch: the Python package's, run with this program as the worker ---- */

static int command_batch(int argc, char **argv) {
  static char self[4096];
  ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
  if (len > 0) {
    self[len] = 0;
    setenv("MESHCOARSEN_PROGRAM", self, 1);
  }
  const char *python = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  char **args = (char **)calloc((size_t)argc + 6, sizeof(char *));
  if (!args) {
    fprintf(stderr, "meshcoarsen: out of memory\n");
    return EXIT_MEMORY;
  }
  args[0] = (char *)python;
  args[1] = (char *)"-m";
  args[2] = (char *)"meshcoarsen";
  args[3] = (char *)"batch";
  for (int i = 0; i < argc; ++i) args[4 + i] = argv[i];
  if (quiet) args[4 + argc++] = (char *)"-q";
  execvp(python, args);
  fprintf(stderr,
          "meshcoarsen: batch needs Python 3 and the meshcoarsen package (scripts/setup.sh "
          "installs both): %s\n",
          strerror(errno));
  free(args);
  return EXIT_USAGE;
}

int main(int argc, char **argv) {
  /* the lower peak of memory of big runs (meshcoarsen.h says how) */
  mco_tune_allocator();
  int first = 1;
  while (first < argc && argv[first][0] == '-') {
    const char *a = argv[first];
    if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
      print_usage(stdout);
      return EXIT_OK;
    }
    if (strcmp(a, "--version") == 0) {
      printf("meshcoarsen %s\n", mco_version());
      return EXIT_OK;
    }
    if (strcmp(a, "-q") == 0 || strcmp(a, "--quiet") == 0) {
      quiet = 1;
      ++first;
      continue;
    }
    return usage_error("unknown option '%s'", a);
  }
  if (first >= argc) {
    print_usage(stderr);
    return EXIT_USAGE;
  }
  const char *command = argv[first];
  int rest = argc - first - 1;
  char **args = argv + first + 1;
  for (int i = 0; i < rest; ++i) {
    if (strcmp(args[i], "-q") == 0 || strcmp(args[i], "--quiet") == 0) quiet = 1;
    if (strcmp(args[i], "-h") == 0 || strcmp(args[i], "--help") == 0) {
      print_usage(stdout);
      return EXIT_OK;
    }
  }
  /* drop -q from the command's arguments */
  int kept = 0;
  for (int i = 0; i < rest; ++i)
    if (strcmp(args[i], "-q") != 0 && strcmp(args[i], "--quiet") != 0) args[kept++] = args[i];
  rest = kept;
  if (strcmp(command, "info") == 0) return command_info(rest, args);
  if (strcmp(command, "convert") == 0) return command_convert(rest, args);
  if (strcmp(command, "demo") == 0) return command_demo(rest, args);
  if (strcmp(command, "coarsen") == 0) return command_coarsen(rest, args);
  if (strcmp(command, "compare") == 0) return command_compare(rest, args);
  if (strcmp(command, "batch") == 0) return command_batch(rest, args);
  if (strcmp(command, "render") == 0) return command_render(rest, args);
  return usage_error("unknown command '%s'", command);
}
