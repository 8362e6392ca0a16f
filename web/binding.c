/*
 * The WebAssembly module's functions, which web/meshcoarsen.js calls: a
 * mesh made in the module's memory for JavaScript to fill, the coarsening of
 * it (docs/method.md, through the public header only), the readers and
 * writers over bytes, and one result record per call holding a mesh, bytes,
 * the report's JSON or the error's message. Progress goes out through the
 * one function the module imports of its own, env.progress.
 */
#include "meshcoarsen.h"

#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define WEB_EXPORT __attribute__((used, visibility("default")))

/* JavaScript's progress function: nonzero cancels. */
__attribute__((import_module("env"), import_name("progress"))) int web_progress(const char *stage,
                                                                                double done);

typedef struct web_result {
  mco_result code;
  char message[1600]; /* on failure: what went wrong, as the program says it */
  mco_mesh mesh;      /* web_read, web_coarsen */
  void *bytes;        /* web_write */
  size_t size;
  char *report; /* web_coarsen: the report's JSON (also on failure, when known) */
} web_result;

WEB_EXPORT void *web_alloc(size_t size) { return malloc(size ? size : 1); }
WEB_EXPORT void web_free(void *pointer) { free(pointer); }
WEB_EXPORT const char *web_version(void) { return mco_version(); }
/* The bytes of the module's heap in use: what the tests compare after failures. */
WEB_EXPORT size_t web_heap_used(void) { return mallinfo().uordblks; }

/* A mesh of the given size, its arrays for the caller to fill; NULL when out
   of memory. */
WEB_EXPORT mco_mesh *web_mesh_new(uint32_t vertex_count, uint32_t face_count) {
  mco_mesh *mesh = (mco_mesh *)calloc(1, sizeof *mesh);
  if (mesh && mco_mesh_alloc(mesh, vertex_count, face_count) != MCO_OK) {
    free(mesh);
    return NULL;
  }
  return mesh;
}
WEB_EXPORT void web_mesh_free(mco_mesh *mesh) {
  if (!mesh) return;
  mco_mesh_free(mesh);
  free(mesh);
}
WEB_EXPORT double *web_mesh_positions(mco_mesh *mesh) { return mesh->positions; }
WEB_EXPORT uint32_t *web_mesh_indices(mco_mesh *mesh) { return mesh->indices; }
WEB_EXPORT uint32_t web_mesh_vertex_count(const mco_mesh *mesh) { return mesh->vertex_count; }
WEB_EXPORT uint32_t web_mesh_face_count(const mco_mesh *mesh) { return mesh->face_count; }

WEB_EXPORT mco_result web_result_code(const web_result *r) { return r->code; }
WEB_EXPORT const char *web_result_name(const web_result *r) { return mco_result_name(r->code); }
WEB_EXPORT const char *web_result_message(const web_result *r) { return r->message; }
WEB_EXPORT mco_mesh *web_result_mesh(web_result *r) { return &r->mesh; }
WEB_EXPORT const void *web_result_bytes(const web_result *r) { return r->bytes; }
WEB_EXPORT size_t web_result_size(const web_result *r) { return r->size; }
WEB_EXPORT const char *web_result_report(const web_result *r) { return r->report; }
WEB_EXPORT void web_result_free(web_result *r) {
  if (!r) return;
  mco_mesh_free(&r->mesh);
  free(r->bytes);
  mco_free(r->report);
  free(r);
}

static web_result *result_new(void) { return (web_result *)calloc(1, sizeof(web_result)); }

static web_result *failed_with_error(web_result *r, mco_result code, const mco_error *error) {
  r->code = code;
  mco_error_format(error, r->message, sizeof r->message);
  return r;
}

/* The mesh in `data` (PLY, OBJ, OFF or STL, told by `name`'s extension). */
WEB_EXPORT web_result *web_read(const void *data, size_t size, const char *name) {
  web_result *r = result_new();
  if (!r) return NULL;
  mco_error error;
  int gzipped = 0;
  mco_format format = mco_format_from_path(name, &gzipped);
  mco_result code = mco_read_memory(data, size, format, gzipped, name, &r->mesh, &error);
  return code == MCO_OK ? r : failed_with_error(r, code, &error);
}

/* `mesh` as the bytes of a file of `format` ("ply", "obj", "off", "stl"). */
WEB_EXPORT web_result *web_write(const mco_mesh *mesh, const char *format, int ascii) {
  web_result *r = result_new();
  if (!r) return NULL;
  mco_write_options options;
  memset(&options, 0, sizeof options);
  for (int f = MCO_FORMAT_PLY; f <= MCO_FORMAT_STL; ++f)
    if (!strcmp(format, mco_format_name((mco_format)f))) options.format = (mco_format)f;
  if (!options.format) {
    r->code = MCO_ERROR_UNKNOWN_FORMAT;
    snprintf(r->message, sizeof r->message, "unknown format '%.200s' (ply, obj, off or stl)",
             format);
    return r;
  }
  options.ascii = ascii;
  mco_error error;
  mco_result code = mco_write_memory(mesh, &options, &r->bytes, &r->size, &error);
  return code == MCO_OK ? r : failed_with_error(r, code, &error);
}

/* What the library would refuse in a mesh, said as the Python package says
   it: a coordinate that is not finite, an index out of range. */
static int mesh_refused(const mco_mesh *mesh, web_result *r) {
  for (size_t i = 0; i < 3 * (size_t)mesh->vertex_count; ++i)
    if (!isfinite(mesh->positions[i])) {
      snprintf(r->message, sizeof r->message,
               "coarsen: vertex %zu has a coordinate that is not finite (%g in column %zu)", i / 3,
               mesh->positions[i], i % 3);
      return 1;
    }
  for (size_t i = 0; i < 3 * (size_t)mesh->face_count; ++i)
    if (mesh->indices[i] >= mesh->vertex_count) {
      snprintf(r->message, sizeof r->message,
               "coarsen: face %zu refers to vertex %u, but the vertices are 0 to %d", i / 3,
               mesh->indices[i], (int)mesh->vertex_count - 1);
      return 1;
    }
  return 0;
}

static int report_progress(void *user, const char *stage, double done) {
  (void)user;
  return web_progress(stage, done);
}

/* Coarsens `input`, which it takes over (freed whatever happens), with the
   options in `options`: names and values one after the other, each ended
   by a NUL, the list by an empty name ("n\0" "2000\0" "seed\0" "7\0" "\0"),
   as the program takes them (mco_coarsen_option_parse). */
WEB_EXPORT web_result *web_coarsen(mco_mesh *input, const char *options, int progress) {
  web_result *r = result_new();
  if (!r) {
    web_mesh_free(input);
    return NULL;
  }
  if (mesh_refused(input, r)) {
    r->code = MCO_ERROR_INVALID_ARGUMENT;
    web_mesh_free(input);
    return r;
  }
  mco_coarsen_options opts;
  memset(&opts, 0, sizeof opts);
  const char *n_text = "";
  for (const char *p = options; *p;) {
    const char *value = p + strlen(p) + 1;
    if (mco_coarsen_option_parse(&opts, p, value, r->message, sizeof r->message) != MCO_OK) {
      r->code = MCO_ERROR_INVALID_ARGUMENT;
      web_mesh_free(input);
      return r;
    }
    if (!strcmp(p, "n")) n_text = value;
    p = value + strlen(value) + 1;
  }
  if (progress) opts.progress = report_progress;
  mco_coarsen_report report;
  memset(&report, 0, sizeof report);
  r->code = mco_coarsen_consume(input, &opts, &r->mesh, &report);
  web_mesh_free(input);
  if (r->code == MCO_OK) {
    mco_coarsen_json_extras extras;
    memset(&extras, 0, sizeof extras);
    extras.n_text = n_text;
    r->report = mco_coarsen_json(&report, &opts, &r->mesh, &extras);
    if (!r->report) r->code = MCO_ERROR_OUT_OF_MEMORY;
  }
  if (r->code == MCO_ERROR_RANGE)
    snprintf(r->message, sizeof r->message,
             "n=%s is out of range: this mesh takes %u to %u vertices", n_text, report.n_min,
             report.n_max);
  else if (r->code == MCO_ERROR_CANCELLED)
    snprintf(r->message, sizeof r->message, "cancelled");
  else if (r->code != MCO_OK)
    snprintf(r->message, sizeof r->message, "coarsen: %s (stage %s)", mco_result_string(r->code),
             report.stage ? report.stage : "coarsen");
  if (r->code != MCO_OK) {
    mco_mesh_free(&r->mesh);
    r->report = mco_coarsen_failure_json(NULL, r->code, 0, report.stage, r->message, &report);
  }
  mco_coarsen_report_free(&report);
  return r;
}
