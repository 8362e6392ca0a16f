/*
 * The meshcoarsen program: argument parsing, display on stderr, data (and
 * JSON) on stdout, and the exit codes documented in the README and --help.
 *
 *   meshcoarsen info FILE [--json] [--weld-tolerance T]
 *   meshcoarsen convert IN OUT [--ascii] [--clean] [--weld-tolerance T]
 *   meshcoarsen demo OUT [--resolution R] [--seed S]
 */
#define _GNU_SOURCE
#include "meshcoarsen.h"
#include "json.h"

#include <errno.h>
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { EXIT_OK = 0, EXIT_USAGE = 2, EXIT_INPUT = 3, EXIT_OUTPUT = 4, EXIT_MEMORY = 6 };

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
    "\n"
    "formats: .ply (ascii, binary; --ascii writes ascii), .obj, .off, .stl;\n"
    "         any of them gzip-compressed as .gz\n"
    "options:\n"
    "  --json               one JSON object on stdout, messages on stderr\n"
    "  --weld-tolerance T   also weld vertices closer than T times the bounding-box\n"
    "                       diagonal (default 0: bit-identical positions only)\n"
    "  -q, --quiet          no messages but errors\n"
    "  -h, --help           this text;  --version  the version\n"
    "exit codes: 0 success, 2 usage error, 3 unreadable or invalid input,\n"
    "            4 output not written, 6 out of memory\n";

static int quiet = 0;

static double now_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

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

static void json_stats(json_writer *j, const mco_mesh_stats *s) {
  json_kuint(j, "vertices", s->vertices);
  json_kuint(j, "faces", s->faces);
  json_kuint(j, "referenced_vertices", s->referenced_vertices);
  json_kuint(j, "components", s->components);
  json_kuint(j, "edge_components", s->edge_components);
  json_kuint(j, "edges", s->edges);
  json_kuint(j, "boundary_edges", s->boundary_edges);
  json_kuint(j, "boundary_loops", s->boundary_loops);
  json_kuint(j, "nonmanifold_edges", s->nonmanifold_edges);
  json_kuint(j, "nonmanifold_vertices", s->nonmanifold_vertices);
  json_kuint(j, "duplicate_positions", s->duplicate_positions);
  json_kuint(j, "degenerate_faces", s->degenerate_faces);
  json_kuint(j, "duplicate_faces", s->duplicate_faces);
  json_kuint(j, "zero_area_faces", s->zero_area_faces);
  json_kint(j, "euler_characteristic", s->euler_characteristic);
  json_key(j, "bounding_box");
  json_begin_object(j);
  json_key(j, "min");
  json_begin_array(j);
  for (int k = 0; k < 3; ++k) json_double(j, s->bbox_min[k]);
  json_end_array(j);
  json_key(j, "max");
  json_begin_array(j);
  for (int k = 0; k < 3; ++k) json_double(j, s->bbox_max[k]);
  json_end_array(j);
  double d2 = 0;
  for (int k = 0; k < 3; ++k)
    d2 += (s->bbox_max[k] - s->bbox_min[k]) * (s->bbox_max[k] - s->bbox_min[k]);
  json_kdouble(j, "diagonal", sqrt(d2));
  json_end_object(j);
  json_kdouble(j, "area", s->area);
}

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
  double t0 = now_seconds();
  mco_mesh mesh;
  mco_error error;
  mco_result r = mco_read(path, &mesh, &error);
  if (r != MCO_OK) {
    report_error(&error);
    return exit_code_for(r, 1);
  }
  double t1 = now_seconds();
  mco_mesh_stats raw, clean;
  memset(&clean, 0, sizeof clean);
  r = mco_mesh_stats_compute(&mesh, &raw);
  double t2 = now_seconds();
  mco_clean_report report;
  memset(&report, 0, sizeof report);
  if (r == MCO_OK) r = mco_clean_in_place(&mesh, &clean_options, &report);
  int empty = r == MCO_ERROR_EMPTY;
  if (empty) r = MCO_OK;
  mco_mesh_free(&mesh);
  double t3 = now_seconds();
  if (r != MCO_OK) {
    fprintf(stderr, "meshcoarsen: %s: %s\n", path, mco_result_string(r));
    return exit_code_for(r, 1);
  }
  /* the report describes the cleaned mesh: its statistics and components */
  clean = report.result;
  const mco_component *components = report.components;
  uint32_t component_count = report.component_count;
  int gzipped = 0;
  mco_format format = mco_format_from_path(path, &gzipped);
  int64_t total_genus = 0;
  for (uint32_t i = 0; i < component_count; ++i) total_genus += components[i].genus;
  if (json) {
    json_writer j;
    json_init(&j, stdout);
    json_begin_object(&j);
    json_kstring(&j, "file", path);
    json_kstring(&j, "format", mco_format_name(format));
    json_kbool(&j, "gzip", gzipped);
    json_stats(&j, &raw);
    json_key(&j, "clean");
    json_begin_object(&j);
    json_stats(&j, &clean);
    json_kint(&j, "genus", total_genus);
    json_kbool(&j, "orientable", report.orientation_cuts == 0);
    json_key(&j, "component_list");
    json_begin_array(&j);
    for (uint32_t i = 0; i < component_count; ++i) {
      const mco_component *c = &components[i];
      json_begin_object(&j);
      json_kuint(&j, "faces", c->faces);
      json_kuint(&j, "vertices", c->vertices);
      json_kuint(&j, "edges", c->edges);
      json_kuint(&j, "boundary_edges", c->boundary_edges);
      json_kuint(&j, "boundary_loops", c->boundary_loops);
      json_kint(&j, "euler_characteristic", c->euler_characteristic);
      json_kint(&j, "genus", c->genus);
      json_kdouble(&j, "area", c->area);
      json_end_object(&j);
    }
    json_end_array(&j);
    json_end_object(&j);
    json_key(&j, "cleanup");
    json_begin_object(&j);
    json_kuint(&j, "welded_vertices", report.welded_vertices);
    json_kuint(&j, "unreferenced_vertices", report.unreferenced_vertices);
    json_kuint(&j, "degenerate_faces_removed", report.degenerate_faces);
    json_kuint(&j, "duplicate_faces_removed", report.duplicate_faces);
    json_kuint(&j, "zero_area_faces_kept", report.zero_area_faces);
    json_kuint(&j, "nonmanifold_edges_cut", report.nonmanifold_edges);
    json_kuint(&j, "nonmanifold_vertices_split", report.nonmanifold_vertices);
    json_kuint(&j, "vertex_copies_added", report.vertex_copies);
    json_kuint(&j, "faces_flipped", report.flipped_faces);
    json_kuint(&j, "orientation_cuts", report.orientation_cuts);
    json_kdouble(&j, "weld_tolerance", clean_options.weld_tolerance);
    json_end_object(&j);
    json_key(&j, "seconds");
    json_begin_object(&j);
    json_kdouble(&j, "read", t1 - t0);
    json_kdouble(&j, "stats", t2 - t1);
    json_kdouble(&j, "clean", t3 - t2);
    json_kdouble(&j, "total", t3 - t0);
    json_end_object(&j);
    json_end_object(&j);
    fputc('\n', stdout);
  } else {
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
        report.duplicate_faces, report.zero_area_faces,
        (unsigned long long)report.nonmanifold_edges, report.nonmanifold_vertices,
        report.vertex_copies, report.flipped_faces, (unsigned long long)report.orientation_cuts);
    uint32_t shown = component_count < 20 ? component_count : 20;
    printf("components (edge-connected, after clean-up): %u\n", component_count);
    for (uint32_t i = 0; i < shown; ++i)
      printf("  #%u: %u faces, %u vertices, %u boundary loops, chi %lld, genus %d, area %g\n", i,
             components[i].faces, components[i].vertices, components[i].boundary_loops,
             (long long)components[i].euler_characteristic, components[i].genus,
             components[i].area);
    if (shown < component_count) printf("  ... %u more\n", component_count - shown);
  }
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

int main(int argc, char **argv) {
  /* Keep freed memory in the heap for the next stage: on virtual machines a
     page touched for the first time costs far more than reused memory. */
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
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
  return usage_error("unknown command '%s'", command);
}
