/*
 * The meshcoarsen program: argument parsing, display on stderr, data (and
 * JSON) on stdout, and the exit codes documented in the README and --help.
 *
 *   meshcoarsen info FILE [--json] [--weld-tolerance T]
 *   meshcoarsen convert IN OUT [--ascii] [--clean] [--weld-tolerance T]
 *   meshcoarsen demo OUT [--resolution R] [--seed S]
 *   meshcoarsen coarsen IN OUT -n N|P% [--seed S] [--init hfc|grow]
 *                       [--place vertex|surface|qem] [--clusters C.ply]
 *                       [--report R.html] [--json]
 *   meshcoarsen compare REFERENCE MESH [--json] [--samples N]
 *   meshcoarsen render MESH OUT.png [--compare OTHER] [--size WxH] [--no-edges]
 *                      [--clusters]
 */
#define _GNU_SOURCE
#include "meshcoarsen.h"
#include "report/report.h" /* the library's writer, for the failure objects */

#include <errno.h>
#include <malloc.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>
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

static const char usage_text[] =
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
    "  coarsen IN OUT -n N|P% [--seed S] [--init hfc|grow] [--place surface|qem|vertex]\n"
    "          [--relax R] [--optimize R] [--min-handle X] [--adapt G] [--sharp DEG]\n"
    "          [--clusters CLUSTERS.ply]\n"
    "          [--report REPORT.html] [--faces-per-cluster S] [--threads T] [--json]\n"
    "      a mesh of exactly N vertices (or P% of the cleaned input's), manifold,\n"
    "      oriented like the input; --relax: rounds of relaxation of the vertices on\n"
    "      their clusters' faces (default 1, 0 none); --optimize: rounds of valence\n"
    "      flips and tangential relaxation on the input surface at fixed N (default 3,\n"
    "      0: the dual as placed); --min-handle: handles around\n"
    "      which a disk of perimeter X cluster diameters closes (tubes less than\n"
    "      about X/pi diameters around) are cut before clustering (default 1; 0\n"
    "      keeps every handle the vertex count allows); --adapt: cluster sizes follow\n"
    "      the curvature, neighbouring triangles' sizes in a ratio of about G at most\n"
    "      (default 1: uniform; at most 10); --sharp: input edges whose faces meet\n"
    "      at more than DEG degrees are sharp, and the output's vertices and edges\n"
    "      follow them where n allows (default 40, 0 none);\n"
    "      --clusters also writes the clustered input with each face's cluster and a\n"
    "      colour per cluster; --report writes one self-contained web page about the\n"
    "      run: pictures of the input, the clusters, the output and its distance to\n"
    "      the input, histograms of angles, Q and valence, compare's measures and the\n"
    "      run's figures\n"
    "  compare REFERENCE MESH [--json] [--samples N]\n"
    "      quality (Q, angles, valence), two-sided Hausdorff and RMS distance in % of\n"
    "      the reference's diagonal, self-intersections, topology of both\n"
    "  render MESH OUT.png [--compare OTHER] [--size WxH] [--no-edges] [--clusters]\n"
    "      a flat-shaded picture with the edges drawn, the camera fitted to the mesh\n"
    "      (with --compare: both side by side, at one scale; --size is each view's,\n"
    "      default 800x600); --clusters colours\n"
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
    "  --json               one JSON object on stdout, messages on stderr\n"
    "  --weld-tolerance T   also weld vertices closer than T times the bounding-box\n"
    "                       diagonal (default 0: bit-identical positions only)\n"
    "  -q, --quiet          no messages but errors\n"
    "  -h, --help           this text;  --version  the version\n"
    "exit codes: 0 success, 1 internal error (a bug; nothing written), 2 usage error,\n"
    "            3 unreadable or invalid input (or nothing left after clean-up),\n"
    "            4 output not written, 5 n out of range, 6 out of memory,\n"
    "            130 interrupted (nothing written)\n";

static int quiet = 0;

static int usage_error(const char *format, const char *arg) {
  fprintf(stderr, "meshcoarsen: ");
  fprintf(stderr, format, arg);
  fprintf(stderr, "\nTry 'meshcoarsen --help'.\n");
  return EXIT_USAGE;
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

static int report_error(const mco_error *e) {
  char text[1200];
  mco_error_format(e, text, sizeof text);
  fprintf(stderr, "meshcoarsen: %s\n", text);
  return 0;
}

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
    if (strcmp(argv[i], "--json") == 0)
      json = 1;
    else if (strcmp(argv[i], "--weld-tolerance") == 0) {
      if (i + 1 >= argc || !parse_double(argv[++i], &clean_options.weld_tolerance) ||
          clean_options.weld_tolerance < 0 || clean_options.weld_tolerance > 0.1)
        return usage_error("--weld-tolerance takes a number from 0 to 0.1%s", "");
    } else if (argv[i][0] == '-' && argv[i][1])
      return usage_error("info: unknown option '%s'", argv[i]);
    else if (!path)
      path = argv[i];
    else
      return usage_error("info: unexpected argument '%s'", argv[i]);
  }
  if (!path) return usage_error("info: no input file%s", "");
  double t0 = mco_seconds();
  mco_mesh mesh;
  mco_error error;
  mco_result r = mco_read(path, &mesh, &error);
  if (r != MCO_OK) {
    report_error(&error);
    return exit_code_for(r, 1);
  }
  double t1 = mco_seconds();
  mco_mesh_stats raw, clean;
  memset(&clean, 0, sizeof clean);
  r = mco_mesh_stats_compute(&mesh, &raw);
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

/* Reads `path`; on failure prints the located error and gives the exit
   code (else 0). */
static int read_or_report(const char *path, mco_mesh *mesh) {
  mco_error error;
  mco_result r = mco_read(path, mesh, &error);
  if (r == MCO_OK) return EXIT_OK;
  report_error(&error);
  return exit_code_for(r, 1);
}

/* Writes `mesh` to `out`, says so, releases the mesh; the exit code. */
static int write_and_free(const char *out, mco_mesh *mesh, const mco_write_options *options) {
  mco_error error;
  mco_result r = mco_write(out, mesh, options, &error);
  if (r != MCO_OK) {
    report_error(&error);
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
      if (i + 1 >= argc || !parse_double(argv[++i], &clean_options.weld_tolerance) ||
          clean_options.weld_tolerance < 0 || clean_options.weld_tolerance > 0.1)
        return usage_error("--weld-tolerance takes a number from 0 to 0.1%s", "");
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
  if (!in || !out) return usage_error("convert: needs an input and an output file%s", "");
  if (mco_format_from_path(out, NULL) == MCO_FORMAT_UNKNOWN)
    return usage_error(
        "convert: unknown output format '%s' (use .ply, .obj, .off or .stl, optionally .gz)", out);
  mco_mesh mesh;
  mco_error error;
  mco_result r = mco_read(in, &mesh, &error);
  if (r != MCO_OK) {
    report_error(&error);
    return exit_code_for(r, 1);
  }
  if (clean) {
    r = mco_clean_in_place(&mesh, &clean_options, NULL);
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
      if (i + 1 >= argc || !parse_u64(argv[++i], &v) || v < 16 || v > 800)
        return usage_error("--resolution takes a whole number from 16 to 800%s", "");
      options.resolution = (uint32_t)v;
    } else if (strcmp(argv[i], "--seed") == 0) {
      if (i + 1 >= argc || !parse_u64(argv[++i], &v))
        return usage_error("--seed takes a whole number%s", "");
      options.seed = v;
    } else if (argv[i][0] == '-' && argv[i][1])
      return usage_error("demo: unknown option '%s'", argv[i]);
    else if (!out)
      out = argv[i];
    else
      return usage_error("demo: unexpected argument '%s'", argv[i]);
  }
  if (!out) return usage_error("demo: no output file%s", "");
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
  int show; /* stderr is a terminal and not quiet */
  int shown;
} progress_state;

static int show_progress(void *user, const char *stage, double done) {
  progress_state *p = (progress_state *)user;
  if (p->show) {
    fprintf(stderr, "\rmeshcoarsen: %-9s %3d%%", stage, (int)(100 * done + 0.5));
    fflush(stderr);
    p->shown = 1;
  }
  return interrupted != 0;
}

/* A failed coarsening: the message on stderr and, with --json, one object
   on stdout that says what failed, where and with which exit code. */
static int coarsen_failure(int json, const char *in, mco_result r, int code, const char *stage,
                           const char *message, const mco_coarsen_report *report) {
  fprintf(stderr, "meshcoarsen: %s\n", message);
  if (json) {
    mco_json_writer j;
    mco_json_init(&j, stdout);
    mco_json_begin_object(&j);
    mco_json_kuint(&j, "json_version", MCO_JSON_VERSION);
    mco_json_kstring(&j, "file", in);
    mco_json_key(&j, "error");
    mco_json_begin_object(&j);
    mco_json_kstring(&j, "code", mco_result_name(r));
    mco_json_kuint(&j, "exit_code", (uint64_t)code);
    mco_json_kstring(&j, "message", message);
    mco_json_kstring(&j, "stage", stage ? stage : "coarsen");
    mco_json_end_object(&j);
    if (report && report->n_max) {
      mco_json_kuint(&j, "n_asked", report->n_asked);
      mco_json_kuint(&j, "n_min", report->n_min);
      mco_json_kuint(&j, "n_max", report->n_max);
    }
    mco_json_end_object(&j);
    fputc('\n', stdout);
  }
  return code;
}

static int command_coarsen(int argc, char **argv) {
  const char *in = NULL, *out = NULL, *clusters_path = NULL, *n_text = NULL, *report_path = NULL;
  int json = 0;
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i];
    uint64_t v = 0;
    if (strcmp(a, "--json") == 0) {
      json = 1;
    } else if (strcmp(a, "-n") == 0) {
      if (i + 1 >= argc) return usage_error("-n takes a vertex count or a share like 5%%%s", "");
      n_text = argv[++i];
      size_t len = strlen(n_text);
      double share = 0;
      if (len > 1 && n_text[len - 1] == '%') {
        char number[64];
        if (len >= sizeof number) return usage_error("-n: '%s' is not a share", n_text);
        memcpy(number, n_text, len - 1);
        number[len - 1] = 0;
        if (!parse_double(number, &share) || !(share > 0) || share > 100)
          return usage_error("-n: '%s' is not a share in (0%%, 100%%]", n_text);
        o.share = share / 100;
        o.n = 0;
      } else if (!parse_u64(n_text, &v) || v == 0 || v > 0xfffffffeu) {
        return usage_error("-n takes a positive whole number or a share like 5%%, not '%s'",
                           n_text);
      } else {
        o.n = (uint32_t)v;
      }
    } else if (strcmp(a, "--seed") == 0) {
      if (i + 1 >= argc || !parse_u64(argv[++i], &v))
        return usage_error("--seed takes a whole number%s", "");
      o.seed = v;
    } else if (strcmp(a, "--init") == 0) {
      const char *x = i + 1 < argc ? argv[++i] : "";
      if (strcmp(x, "hfc") == 0)
        o.init = MCO_INIT_HIERARCHICAL;
      else if (strcmp(x, "grow") == 0)
        o.init = MCO_INIT_GROW;
      else
        return usage_error("--init takes hfc or grow, not '%s'", x);
    } else if (strcmp(a, "--place") == 0) {
      const char *x = i + 1 < argc ? argv[++i] : "";
      if (strcmp(x, "vertex") == 0)
        o.placement = MCO_PLACE_VERTEX;
      else if (strcmp(x, "surface") == 0)
        o.placement = MCO_PLACE_SURFACE;
      else if (strcmp(x, "qem") == 0)
        o.placement = MCO_PLACE_QEM;
      else
        return usage_error("--place takes surface, qem or vertex, not '%s'", x);
    } else if (strcmp(a, "--clusters") == 0) {
      if (i + 1 >= argc) return usage_error("--clusters takes a .ply file%s", "");
      clusters_path = argv[++i];
    } else if (strcmp(a, "--report") == 0) {
      if (i + 1 >= argc) return usage_error("--report takes an .html file%s", "");
      report_path = argv[++i];
    } else if (strcmp(a, "--relax") == 0) {
      if (i + 1 >= argc || !parse_u64(argv[++i], &v) || v > 100)
        return usage_error("--relax takes a whole number of rounds from 0 (none) to 100%s", "");
      o.relax_rounds = v == 0 ? -1 : (int)v;
    } else if (strcmp(a, "--optimize") == 0) {
      if (i + 1 >= argc || !parse_u64(argv[++i], &v) || v > 100)
        return usage_error(
            "--optimize takes a whole number of rounds from 0 (the dual as placed) to 100%s", "");
      o.optimize_rounds = v == 0 ? -1 : (int)v;
    } else if (strcmp(a, "--min-handle") == 0) {
      double x = -1;
      if (i + 1 >= argc || !parse_double(argv[++i], &x) || !(x >= 0 && x <= 100))
        return usage_error(
            "--min-handle takes a number of cluster diameters from 0 (keep every "
            "handle) to 100%s",
            "");
      o.min_handle = x == 0 ? -1 : x;
    } else if (strcmp(a, "--sharp") == 0) {
      double x = -1;
      if (i + 1 >= argc || !parse_double(argv[++i], &x) || !(x >= 0 && x <= 180))
        return usage_error("--sharp takes an angle in degrees from 0 (none) to 180%s", "");
      o.sharp_angle = x == 0 ? -1 : x;
    } else if (strcmp(a, "--adapt") == 0) {
      if (i + 1 >= argc || !parse_double(argv[++i], &o.adapt) || !(o.adapt >= 1 && o.adapt <= 10))
        return usage_error(
            "--adapt takes the largest ratio of sizes between neighbouring triangles, from 1 "
            "(uniform) to 10%s",
            "");
    } else if (strcmp(a, "--faces-per-cluster") == 0) {
      if (i + 1 >= argc || !parse_double(argv[++i], &o.faces_per_cluster) ||
          !(o.faces_per_cluster >= 1 && o.faces_per_cluster <= 1000))
        return usage_error("--faces-per-cluster takes a number from 1 to 1000%s", "");
    } else if (strcmp(a, "--weld-tolerance") == 0) {
      if (i + 1 >= argc || !parse_double(argv[++i], &o.clean.weld_tolerance) ||
          o.clean.weld_tolerance < 0 || o.clean.weld_tolerance > 0.1)
        return usage_error("--weld-tolerance takes a number from 0 to 0.1%s", "");
    } else if (strcmp(a, "--threads") == 0) {
      if (i + 1 >= argc || !parse_u64(argv[++i], &v) || v > 64)
        return usage_error("--threads takes a whole number from 0 (all cores) to 64%s", "");
      o.clean.threads = (int)v;
    } else if (a[0] == '-' && a[1]) {
      return usage_error("coarsen: unknown option '%s'", a);
    } else if (!in) {
      in = a;
    } else if (!out) {
      out = a;
    } else {
      return usage_error("coarsen: unexpected argument '%s'", a);
    }
  }
  if (!in || !out) return usage_error("coarsen: needs an input and an output file%s", "");
  if (!n_text)
    return usage_error("coarsen: -n is required (a vertex count or a share like 5%%)%s", "");
  if (mco_format_from_path(out, NULL) == MCO_FORMAT_UNKNOWN)
    return usage_error(
        "coarsen: unknown output format '%s' (use .ply, .obj, .off or .stl, optionally .gz)", out);
  if (clusters_path && mco_format_from_path(clusters_path, NULL) != MCO_FORMAT_PLY)
    return usage_error("--clusters writes a .ply file, not '%s'", clusters_path);
  if (report_path) {
    size_t len = strlen(report_path);
    if (!((len > 5 && strcasecmp(report_path + len - 5, ".html") == 0) ||
          (len > 4 && strcasecmp(report_path + len - 4, ".htm") == 0)))
      return usage_error("--report writes an .html file, not '%s'", report_path);
    /* a folder that is not there fails now, not after the run */
    char folder[4096];
    snprintf(folder, sizeof folder, "%s", report_path);
    char *slash = strrchr(folder, '/');
    if (!slash)
      snprintf(folder, sizeof folder, ".");
    else
      slash[slash == folder] = 0; /* "/x.html": the root */
    if (access(folder, W_OK | X_OK) != 0) {
      char message[1400];
      snprintf(message, sizeof message, "%.600s: cannot write: %s (in folder %.600s)", report_path,
               strerror(errno), folder);
      return coarsen_failure(json, in, MCO_ERROR_WRITE, EXIT_OUTPUT, "report", message, NULL);
    }
  }
  o.keep_clusters = clusters_path != NULL || report_path != NULL;
  progress_state progress = {!quiet && isatty(2), 0};
  o.progress = show_progress;
  o.progress_user = &progress;
  signal(SIGINT, on_interrupt);

  double t0 = mco_seconds();
  mco_mesh mesh;
  mco_error error;
  char message[1400];
  mco_result r = mco_read(in, &mesh, &error);
  if (r != MCO_OK) {
    mco_error_format(&error, message, sizeof message);
    return coarsen_failure(json, in, r, exit_code_for(r, 1), "read", message, NULL);
  }
  int code = EXIT_OK;
  double t1 = mco_seconds();
  mco_mesh_stats input_stats;
  memset(&input_stats, 0, sizeof input_stats);
  if (json) r = mco_mesh_stats_compute(&mesh, &input_stats);
  mco_mesh coarse;
  mco_coarsen_report report;
  memset(&report, 0, sizeof report);
  /* the report needs the input as read: only then is it kept */
  if (r == MCO_OK)
    r = report_path ? mco_coarsen(&mesh, &o, &coarse, &report)
                    : mco_coarsen_consume(&mesh, &o, &coarse, &report);
  if (!report_path) mco_mesh_free(&mesh);
  if (progress.shown) fputc('\n', stderr);
  double t2 = mco_seconds();
  if (r != MCO_OK) {
    code = exit_code_for(r, 1);
    if (r == MCO_ERROR_RANGE) {
      snprintf(message, sizeof message,
               "%s: -n %u is out of range: this mesh takes %u to %u vertices", in, report.n_asked,
               report.n_min, report.n_max);
      code = EXIT_RANGE;
    } else if (r == MCO_ERROR_CANCELLED) {
      snprintf(message, sizeof message, "interrupted, nothing written");
      code = EXIT_INTERRUPTED;
    } else if (r == MCO_ERROR_INTERNAL) {
      snprintf(message, sizeof message,
               "%s: internal error in stage %s making %u vertices (a bug: please report it)", in,
               report.stage ? report.stage : "coarsen", report.n_asked);
      code = EXIT_INTERNAL;
    } else {
      snprintf(message, sizeof message, "%s: %s", in, mco_result_string(r));
    }
    code = coarsen_failure(json, in, r, code, report.stage, message, &report);
    mco_coarsen_report_free(&report);
    mco_mesh_free(&mesh);
    return code;
  }
  mco_write_options write_options;
  memset(&write_options, 0, sizeof write_options);
  r = mco_write(out, &coarse, &write_options, &error);
  if (r == MCO_OK && clusters_path) {
    mco_write_options labelled;
    memset(&labelled, 0, sizeof labelled);
    labelled.face_labels = report.face_cluster;
    r = mco_write(clusters_path, &report.clusters, &labelled, &error);
  }
  double t3 = mco_seconds();
  if (r != MCO_OK) {
    mco_error_format(&error, message, sizeof message);
    code = coarsen_failure(json, in, r, exit_code_for(r, 0), "write", message, &report);
    mco_mesh_free(&coarse);
    mco_coarsen_report_free(&report);
    mco_mesh_free(&mesh);
    return code;
  }
  mco_coarsen_json_extras extras = {in, out, &input_stats, n_text, t1 - t0, t3 - t2, t3 - t0};
  if (!quiet)
    fprintf(stderr, "meshcoarsen: wrote %s: %u vertices, %u faces (%.2f s)\n", out,
            coarse.vertex_count, coarse.face_count, t3 - t0);
  if (report_path) {
    r = mco_write_report_html(report_path, &mesh, &coarse, &report, &o, &extras, &error);
    mco_mesh_free(&mesh);
    if (r != MCO_OK) {
      mco_error_format(&error, message, sizeof message);
      code = coarsen_failure(json, in, r, exit_code_for(r, 0), "report", message, &report);
      mco_mesh_free(&coarse);
      mco_coarsen_report_free(&report);
      return code;
    }
    if (!quiet)
      fprintf(stderr, "meshcoarsen: wrote %s (%.2f s)\n", report_path, mco_seconds() - t3);
  }
  if (json) {
    char *text = mco_coarsen_json(&report, &o, &coarse, &extras);
    if (text)
      printf("%s\n", text);
    else
      r = MCO_ERROR_OUT_OF_MEMORY;
    mco_free(text);
  }
  mco_mesh_free(&coarse);
  mco_coarsen_report_free(&report);
  if (r != MCO_OK) return exit_code_for(r, 1);
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "meshcoarsen: cannot write to standard output\n");
    return EXIT_OUTPUT;
  }
  return EXIT_OK;
}

/* ---- compare ---- */

static int command_compare(int argc, char **argv) {
  const char *paths[2] = {NULL, NULL};
  int json = 0;
  uint64_t samples = 200000;
  for (int i = 0; i < argc; ++i) {
    if (strcmp(argv[i], "--json") == 0) {
      json = 1;
    } else if (strcmp(argv[i], "--samples") == 0) {
      if (i + 1 >= argc || !parse_u64(argv[++i], &samples) || samples < 1000 || samples > 100000000)
        return usage_error("--samples takes a whole number from 1000 to 100000000%s", "");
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
  if (!paths[1]) return usage_error("compare: needs a reference and a mesh%s", "");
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
  mco_result r = mco_compare(&meshes[0], &meshes[1], (uint32_t)samples, 1, &c);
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

static int command_render(int argc, char **argv) {
  const char *paths[2] = {NULL, NULL}, *out = NULL;
  int clusters = 0;
  mco_render_options o;
  memset(&o, 0, sizeof o);
  for (int i = 0; i < argc; ++i) {
    if (strcmp(argv[i], "--compare") == 0) {
      if (i + 1 >= argc) return usage_error("--compare takes a mesh file%s", "");
      paths[1] = argv[++i];
    } else if (strcmp(argv[i], "--no-edges") == 0) {
      o.no_edges = 1;
    } else if (strcmp(argv[i], "--clusters") == 0) {
      clusters = 1;
    } else if (strcmp(argv[i], "--size") == 0) {
      unsigned w = 0, h = 0;
      char tail = 0;
      if (i + 1 >= argc || sscanf(argv[++i], "%ux%u%c", &w, &h, &tail) != 2 || w < 16 || h < 16 ||
          w > 8192 || h > 8192)
        return usage_error("--size takes WIDTHxHEIGHT, each from 16 to 8192%s", "");
      o.width = w, o.height = h;
    } else if (argv[i][0] == '-' && argv[i][1]) {
      return usage_error("render: unknown option '%s'", argv[i]);
    } else if (!paths[0]) {
      paths[0] = argv[i];
    } else if (!out) {
      out = argv[i];
    } else {
      return usage_error("render: unexpected argument '%s'", argv[i]);
    }
  }
  if (!paths[0] || !out) return usage_error("render: needs a mesh and an output .png%s", "");
  size_t len = strlen(out);
  if (len < 4 || strcasecmp(out + len - 4, ".png") != 0)
    return usage_error("render: the output is a .png file, not '%s'", out);
  mco_mesh meshes[2];
  const mco_mesh *views[2] = {&meshes[0], &meshes[1]};
  uint32_t count = paths[1] ? 2 : 1;
  for (uint32_t k = 0; k < count; ++k) {
    int code = read_or_report(paths[k], &meshes[k]);
    if (code != EXIT_OK) {
      if (k) mco_mesh_free(&meshes[0]);
      return code;
    }
  }
  mco_error error;
  uint32_t *labels[2] = {NULL, NULL};
  if (clusters) {
    /* each side its own clusters; with --compare a side without them is
       drawn plain, but one side at least has them */
    mco_error first, other;
    int found = 0, missing = 0;
    for (uint32_t k = 0; k < count; ++k) {
      uint32_t n = 0;
      mco_result lr = mco_read_face_property(paths[k], "cluster", &labels[k], &n, &error);
      if (lr == MCO_OK && n != meshes[k].face_count) {
        mco_free(labels[k]);
        labels[k] = NULL;
        /* the library gives one value per face; a file changed between the reads */
        lr = error.code = MCO_ERROR_PARSE;
        snprintf(error.file, sizeof error.file, "%s", paths[k]);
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
    if (found && missing && !quiet) {
      char text[1200];
      mco_error_format(&other, text, sizeof text);
      fprintf(stderr, "meshcoarsen: %s; drawn without clusters\n", text);
    }
    if (!found) {
      char text[1200];
      mco_error_format(&first, text, sizeof text);
      if (count == 1)
        fprintf(stderr, "meshcoarsen: %s (meshcoarsen coarsen --clusters writes it)\n", text);
      else
        fprintf(stderr,
                "meshcoarsen: render --clusters: neither %s nor %s has a face property "
                "'cluster' (meshcoarsen coarsen --clusters writes it)\n",
                paths[0], paths[1]);
      for (uint32_t k = 0; k < count; ++k) mco_mesh_free(&meshes[k]);
      return EXIT_INPUT;
    }
  }
  const uint32_t *label_views[2] = {labels[0], labels[1]};
  mco_result r = mco_render_png(out, views, clusters ? label_views : NULL, count, &o, &error);
  for (uint32_t k = 0; k < count; ++k) {
    mco_mesh_free(&meshes[k]);
    mco_free(labels[k]);
  }
  if (r != MCO_OK) {
    report_error(&error);
    return exit_code_for(r, 0);
  }
  if (!quiet) fprintf(stderr, "meshcoarsen: wrote %s\n", out);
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
  /* Keep freed memory of small blocks in the heap for the next stage (on
     virtual machines a page touched for the first time costs far more than
     reused memory), but give arrays of 4 MiB and more their own mappings,
     returned when freed: kept in the heap, they fragment it, and the peak
     grows by a sixth on the dragon (measured: 139 against 156-181 MiB, for
     4% more time). */
  mallopt(M_MMAP_THRESHOLD, 4 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  int first = 1;
  while (first < argc && argv[first][0] == '-') {
    const char *a = argv[first];
    if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
      fputs(usage_text, stdout);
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
    fputs(usage_text, stderr);
    return EXIT_USAGE;
  }
  const char *command = argv[first];
  int rest = argc - first - 1;
  char **args = argv + first + 1;
  for (int i = 0; i < rest; ++i) {
    if (strcmp(args[i], "-q") == 0 || strcmp(args[i], "--quiet") == 0) quiet = 1;
    if (strcmp(args[i], "-h") == 0 || strcmp(args[i], "--help") == 0) {
      fputs(usage_text, stdout);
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
