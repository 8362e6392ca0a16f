/*
 * The JSON reports of a coarsening, of a mesh (info) and of a comparison:
 * one object each, in the layout of docs/json.md (version MCO_JSON_VERSION),
 * written through the JSON writer of json.c into a string.
 */
#define _POSIX_C_SOURCE 200809L
#include "report/report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A writer into a growing string (open_memstream). */
typedef struct json_text {
  FILE *file;
  char *data;
  size_t size;
  mco_json_writer j;
} json_text;

static int text_open(json_text *t) {
  memset(t, 0, sizeof *t);
  t->file = open_memstream(&t->data, &t->size);
  if (!t->file) return 0;
  mco_json_init(&t->j, t->file);
  mco_json_begin_object(&t->j);
  mco_json_kuint(&t->j, "json_version", MCO_JSON_VERSION);
  return 1;
}

/* Ends the object; the string, or NULL (out of memory) */
static char *text_close(json_text *t) {
  mco_json_end_object(&t->j);
  int failed = ferror(t->file) != 0;
  if (fclose(t->file) != 0) failed = 1;
  if (failed) {
    free(t->data);
    return NULL;
  }
  return t->data;
}

static void json_path(mco_json_writer *j, const char *key, const char *path) {
  mco_json_key(j, key);
  if (path)
    mco_json_string(j, path);
  else
    mco_json_null(j);
}

static void json_stats(mco_json_writer *j, const mco_mesh_stats *s) {
  mco_json_kuint(j, "vertices", s->vertices);
  mco_json_kuint(j, "faces", s->faces);
  mco_json_kuint(j, "referenced_vertices", s->referenced_vertices);
  mco_json_kuint(j, "components", s->components);
  mco_json_kuint(j, "edge_components", s->edge_components);
  mco_json_kuint(j, "edges", s->edges);
  mco_json_kuint(j, "boundary_edges", s->boundary_edges);
  mco_json_kuint(j, "boundary_loops", s->boundary_loops);
  mco_json_kuint(j, "nonmanifold_edges", s->nonmanifold_edges);
  mco_json_kuint(j, "nonmanifold_vertices", s->nonmanifold_vertices);
  mco_json_kuint(j, "duplicate_positions", s->duplicate_positions);
  mco_json_kuint(j, "degenerate_faces", s->degenerate_faces);
  mco_json_kuint(j, "duplicate_faces", s->duplicate_faces);
  mco_json_kuint(j, "zero_area_faces", s->zero_area_faces);
  mco_json_kint(j, "euler_characteristic", s->euler_characteristic);
  mco_json_key(j, "bounding_box");
  mco_json_begin_object(j);
  mco_json_key(j, "min");
  mco_json_begin_array(j);
  for (int k = 0; k < 3; ++k) mco_json_double(j, s->bbox_min[k]);
  mco_json_end_array(j);
  mco_json_key(j, "max");
  mco_json_begin_array(j);
  for (int k = 0; k < 3; ++k) mco_json_double(j, s->bbox_max[k]);
  mco_json_end_array(j);
  double d2 = 0, largest = 0;
  for (int k = 0; k < 3; ++k) {
    double e = s->bbox_max[k] - s->bbox_min[k];
    d2 += e * e;
    if (fabs(e) > largest) largest = fabs(e);
  }
  double diagonal = sqrt(d2);
  if ((!isfinite(diagonal) || !(diagonal > 0)) && largest > 0 && isfinite(largest)) {
    /* squares out of range (extents near 1e200 or 1e-200): in units of the largest */
    double u2 = 0;
    for (int k = 0; k < 3; ++k) {
      double e = (s->bbox_max[k] - s->bbox_min[k]) / largest;
      u2 += e * e;
    }
    diagonal = largest * sqrt(u2);
  }
  mco_json_kdouble(j, "diagonal", diagonal);
  mco_json_end_object(j);
  mco_json_kdouble(j, "area", s->area);
}

double mco_coarsen_stage_seconds(const mco_coarsen_report *r) {
  return r->seconds_clean + r->seconds_refine + r->seconds_init + r->seconds_minimise +
         r->seconds_repair + r->seconds_dual + r->seconds_place + r->seconds_collapse +
         r->seconds_optimize;
}

static void json_options(mco_json_writer *j, const mco_coarsen_options *o, const char *n_text,
                         const mco_coarsen_report *report) {
  mco_json_key(j, "options");
  mco_json_begin_object(j);
  mco_json_kstring(j, "n", n_text);
  mco_json_kuint(j, "seed", o->seed);
  mco_json_kstring(j, "init", mco_coarsen_choice_name("init", (int)o->init));
  mco_json_kstring(j, "place", mco_coarsen_choice_name("place", (int)o->placement));
  mco_json_kstring(j, "budget", mco_coarsen_choice_name("budget", (int)o->budget));
  /* as run: the report's, the option table's defaults filled in */
  mco_json_kuint(j, "relax", report->relax_rounds);
  mco_json_kuint(j, "optimize", report->optimize_rounds);
  mco_json_kdouble(j, "faces_per_cluster", report->faces_per_cluster);
  mco_json_kdouble(j, "min_handle", report->min_handle);
  mco_json_kdouble(j, "adapt", report->adapt);
  mco_json_kdouble(j, "sharp", report->sharp_angle);
  mco_json_kdouble(j, "weld_tolerance", o->clean.weld_tolerance);
  mco_json_end_object(j);
}

int64_t mco_total_genus(const mco_clean_report *clean) {
  int64_t genus = 0;
  for (uint32_t i = 0; i < clean->component_count; ++i) genus += clean->components[i].genus;
  return genus;
}

/* Statistics, and genus after clean-up, of one side of a comparison. */
static void json_side(mco_json_writer *j, const char *key, const mco_mesh *m) {
  mco_mesh_stats s;
  mco_mesh cleaned;
  mco_clean_report report;
  mco_json_key(j, key);
  mco_json_begin_object(j);
  if (mco_mesh_stats_compute(m, &s) == MCO_OK) json_stats(j, &s);
  if (mco_clean(m, NULL, &cleaned, &report) == MCO_OK) {
    mco_json_kint(j, "genus", mco_total_genus(&report));
    mco_json_kuint(j, "clean_components", report.component_count);
    mco_clean_report_free(&report);
    mco_mesh_free(&cleaned);
  }
  mco_json_end_object(j);
}

/* The input (as read, and cleaned) and the output, each's statistics. */
static void json_meshes(mco_json_writer *j, const mco_mesh_stats *input,
                        const mco_mesh_stats *clean, const mco_mesh_stats *output) {
  mco_json_key(j, "input");
  mco_json_begin_object(j);
  json_stats(j, input);
  mco_json_key(j, "clean");
  mco_json_begin_object(j);
  json_stats(j, clean);
  mco_json_end_object(j);
  mco_json_end_object(j);
  mco_json_key(j, "output");
  mco_json_begin_object(j);
  json_stats(j, output);
  mco_json_end_object(j);
}

/* The components kept and dropped (each dropped one's faces and area). */
static void json_components(mco_json_writer *j, const mco_coarsen_report *report) {
  mco_json_kuint(j, "components", report->clean.component_count);
  mco_json_kuint(j, "vertex_components", report->clean.result.components);
  mco_json_kuint(j, "components_kept", report->components_kept);
  mco_json_kuint(j, "components_at_minimum", report->components_at_minimum);
  mco_json_key(j, "components_dropped_list");
  mco_json_begin_array(j);
  for (uint32_t i = 0; i < report->dropped_count; ++i) {
    const mco_component *c = &report->clean.components[report->dropped[i]];
    mco_json_begin_object(j);
    mco_json_kuint(j, "component", report->dropped[i]);
    mco_json_kuint(j, "faces", c->faces);
    mco_json_kdouble(j, "area", c->area);
    mco_json_end_object(j);
  }
  mco_json_end_array(j);
}

/* The stages' figures: refinement, the minimisation's energy, the
   repairs, the optimisation, the sharp edges. */
static void json_stages(mco_json_writer *j, const mco_coarsen_report *report) {
  mco_json_kuint(j, "refined_faces", report->refined_faces);
  mco_json_kuint(j, "refine_rounds", report->refine_rounds);
  mco_json_kuint(j, "loops_closed_before_clustering", report->loops_capped);
  mco_json_kdouble(j, "energy_initial", report->energy_initial);
  mco_json_kdouble(j, "energy_final", report->energy_final);
  mco_json_key(j, "energy_per_pass");
  mco_json_begin_array(j);
  for (uint32_t i = 0; i < report->passes; ++i) mco_json_double(j, report->energy_per_pass[i]);
  mco_json_end_array(j);
  mco_json_kuint(j, "passes", report->passes);
  mco_json_kuint(j, "moves", report->moves);
  mco_json_key(j, "repair");
  mco_json_begin_object(j);
  mco_json_kuint(j, "rounds", report->repair_rounds);
  mco_json_kuint(j, "clusters_added", report->clusters_added);
  mco_json_kuint(j, "moves", report->repair_moves);
  mco_json_kdouble(j, "energy", report->energy_repaired);
  mco_json_kuint(j, "collapses", report->collapses);
  mco_json_kuint(j, "collapses_folding", report->collapses_folding);
  mco_json_kuint(j, "edge_splits", report->edge_splits);
  mco_json_kuint(j, "angle_flips", report->angle_flips);
  mco_json_end_object(j);
  mco_json_key(j, "optimize");
  mco_json_begin_object(j);
  mco_json_kuint(j, "rounds", report->optimize_rounds);
  mco_json_kuint(j, "flips", report->optimize_flips);
  mco_json_kuint(j, "moves", report->optimize_moves);
  mco_json_end_object(j);
  mco_json_key(j, "sharp");
  mco_json_begin_object(j);
  mco_json_kuint(j, "edges", report->sharp_edges);
  mco_json_kuint(j, "corners", report->sharp_corners);
  mco_json_kuint(j, "vertices_on_edges", report->vertices_on_sharp_edges);
  mco_json_kuint(j, "vertices_on_corners", report->vertices_on_corners);
  mco_json_end_object(j);
}

/* What changed of the topology, counted and where. */
static void json_topology_changes(mco_json_writer *j, const mco_coarsen_report *report) {
  mco_json_key(j, "topology_changes");
  mco_json_begin_object(j);
  mco_json_kuint(j, "holes_closed", report->holes_closed);
  mco_json_kuint(j, "handles_cut", report->handles_cut);
  mco_json_kuint(j, "components_dropped", report->components_dropped);
  mco_json_kuint(j, "handles_cut_before_clustering", report->handles_cut_before);
  mco_json_kuint(j, "handles_cut_on_coarse_mesh", report->handles_cut_coarse);
  mco_json_kuint(j, "holes_closed_on_coarse_mesh", report->holes_closed_coarse);
  mco_json_kuint(j, "holes_opened_on_coarse_mesh", report->holes_opened_coarse);
  mco_json_kuint(j, "necks_cut_on_coarse_mesh", report->necks_cut);
  mco_json_key(j, "where");
  mco_json_begin_array(j);
  for (uint32_t i = 0; i < report->change_count; ++i) {
    const mco_topology_change *c = &report->changes[i];
    mco_json_begin_object(j);
    mco_json_kstring(j, "kind", mco_topology_change_name(c->kind));
    mco_json_key(j, "point");
    mco_json_begin_array(j);
    for (int k = 0; k < 3; ++k) mco_json_double(j, c->point[k]);
    mco_json_end_array(j);
    if (c->component != 0xffffffffu) mco_json_kuint(j, "component", c->component);
    mco_json_end_object(j);
  }
  mco_json_end_array(j);
  mco_json_end_object(j);
}

/* The seconds of each stage, and of reading and writing. */
static void json_seconds(mco_json_writer *j, const mco_coarsen_report *report,
                         const mco_coarsen_json_extras *x) {
  double stages = mco_coarsen_stage_seconds(report);
  mco_json_key(j, "seconds");
  mco_json_begin_object(j);
  mco_json_kdouble(j, "read", x->seconds_read);
  mco_json_kdouble(j, "clean", report->seconds_clean);
  mco_json_kdouble(j, "refine", report->seconds_refine);
  mco_json_kdouble(j, "init", report->seconds_init);
  mco_json_kdouble(j, "minimise", report->seconds_minimise);
  mco_json_kdouble(j, "repair", report->seconds_repair);
  mco_json_kdouble(j, "dual", report->seconds_dual);
  mco_json_kdouble(j, "place", report->seconds_place);
  mco_json_kdouble(j, "collapse", report->seconds_collapse);
  mco_json_kdouble(j, "optimize", report->seconds_optimize);
  mco_json_kdouble(j, "write", x->seconds_write);
  mco_json_kdouble(
      j, "total",
      x->seconds_total > 0 ? x->seconds_total : x->seconds_read + stages + x->seconds_write);
  mco_json_end_object(j);
}

char *mco_coarsen_json(const mco_coarsen_report *report, const mco_coarsen_options *o,
                       const mco_mesh *output, const mco_coarsen_json_extras *extras) {
  mco_coarsen_json_extras none;
  memset(&none, 0, sizeof none);
  const mco_coarsen_json_extras *x = extras ? extras : &none;
  mco_mesh_stats output_stats;
  if (mco_mesh_stats_compute(output, &output_stats) != MCO_OK) return NULL;
  char n_text[32];
  if (!x->n_text) snprintf(n_text, sizeof n_text, "%u", report->n);
  json_text t;
  if (!text_open(&t)) return NULL;
  mco_json_writer *j = &t.j;
  json_path(j, "file", x->input_path);
  json_path(j, "output_file", x->output_path);
  json_meshes(j, x->input_stats ? x->input_stats : &report->clean.result, &report->clean.result,
              &output_stats);
  mco_json_kuint(j, "n", report->n);
  mco_json_kuint(j, "n_min", report->n_min);
  mco_json_kuint(j, "n_max", report->n_max);
  json_options(j, o, x->n_text ? x->n_text : n_text, report);
  json_components(j, report);
  json_stages(j, report);
  json_topology_changes(j, report);
  json_seconds(j, report, x);
  return text_close(&t);
}

char *mco_coarsen_failure_json(const char *path, mco_result result, int exit_code,
                               const char *stage, const char *message,
                               const mco_coarsen_report *report) {
  json_text t;
  if (!text_open(&t)) return NULL;
  mco_json_writer *j = &t.j;
  json_path(j, "file", path);
  mco_json_key(j, "error");
  mco_json_begin_object(j);
  mco_json_kstring(j, "code", mco_result_name(result));
  mco_json_kuint(j, "exit_code", (uint64_t)exit_code);
  mco_json_kstring(j, "message", message ? message : "");
  mco_json_kstring(j, "stage", stage ? stage : "coarsen");
  mco_json_end_object(j);
  if (report && report->n_max) {
    mco_json_kuint(j, "n_asked", report->n_asked);
    mco_json_kuint(j, "n_min", report->n_min);
    mco_json_kuint(j, "n_max", report->n_max);
  }
  return text_close(&t);
}

char *mco_info_json(const char *path, const mco_mesh_stats *as_read, const mco_clean_report *clean,
                    const mco_clean_options *options, const mco_info_seconds *seconds) {
  mco_info_seconds none = {0, 0, 0};
  const mco_info_seconds *sec = seconds ? seconds : &none;
  json_text t;
  if (!text_open(&t)) return NULL;
  mco_json_writer *j = &t.j;
  int gzipped = 0;
  mco_format format = path ? mco_format_from_path(path, &gzipped) : MCO_FORMAT_UNKNOWN;
  json_path(j, "file", path);
  json_path(j, "format", path ? mco_format_name(format) : NULL);
  mco_json_kbool(j, "gzip", gzipped);
  json_stats(j, as_read);
  mco_json_key(j, "clean");
  mco_json_begin_object(j);
  json_stats(j, &clean->result);
  mco_json_kint(j, "genus", mco_total_genus(clean));
  mco_json_kbool(j, "orientable", clean->orientation_cuts == 0);
  mco_json_key(j, "component_list");
  mco_json_begin_array(j);
  for (uint32_t i = 0; i < clean->component_count; ++i) {
    const mco_component *c = &clean->components[i];
    mco_json_begin_object(j);
    mco_json_kuint(j, "faces", c->faces);
    mco_json_kuint(j, "vertices", c->vertices);
    mco_json_kuint(j, "edges", c->edges);
    mco_json_kuint(j, "boundary_edges", c->boundary_edges);
    mco_json_kuint(j, "boundary_loops", c->boundary_loops);
    mco_json_kint(j, "euler_characteristic", c->euler_characteristic);
    mco_json_kint(j, "genus", c->genus);
    mco_json_kdouble(j, "area", c->area);
    mco_json_end_object(j);
  }
  mco_json_end_array(j);
  mco_json_end_object(j);
  mco_json_key(j, "cleanup");
  mco_json_begin_object(j);
  mco_json_kuint(j, "welded_vertices", clean->welded_vertices);
  mco_json_kuint(j, "unreferenced_vertices", clean->unreferenced_vertices);
  mco_json_kuint(j, "degenerate_faces_removed", clean->degenerate_faces);
  mco_json_kuint(j, "duplicate_faces_removed", clean->duplicate_faces);
  mco_json_kuint(j, "zero_area_faces_kept", clean->zero_area_faces);
  mco_json_kuint(j, "nonmanifold_edges_cut", clean->nonmanifold_edges);
  mco_json_kuint(j, "nonmanifold_vertices_split", clean->nonmanifold_vertices);
  mco_json_kuint(j, "vertex_copies_added", clean->vertex_copies);
  mco_json_kuint(j, "faces_flipped", clean->flipped_faces);
  mco_json_kuint(j, "orientation_cuts", clean->orientation_cuts);
  mco_json_kdouble(j, "weld_tolerance", options ? options->weld_tolerance : 0);
  mco_json_end_object(j);
  mco_json_key(j, "seconds");
  mco_json_begin_object(j);
  mco_json_kdouble(j, "read", sec->read);
  mco_json_kdouble(j, "stats", sec->stats);
  mco_json_kdouble(j, "clean", sec->clean);
  mco_json_kdouble(j, "total", sec->read + sec->stats + sec->clean);
  mco_json_end_object(j);
  return text_close(&t);
}

char *mco_compare_json(const mco_compare_result *c, const mco_mesh *reference, const mco_mesh *mesh,
                       const char *reference_path, const char *mesh_path, double seconds) {
  json_text t;
  if (!text_open(&t)) return NULL;
  mco_json_writer *j = &t.j;
  json_path(j, "reference_file", reference_path);
  json_path(j, "mesh_file", mesh_path);
  mco_json_kdouble(j, "q_min", c->q_min);
  mco_json_kdouble(j, "q_mean", c->q_mean);
  mco_json_kdouble(j, "min_angle_min", c->min_angle_min);
  mco_json_kdouble(j, "min_angle_mean", c->min_angle_mean);
  mco_json_kdouble(j, "pct_angle_below_30", c->pct_angle_below_30);
  mco_json_kuint(j, "interior_vertices", c->interior_vertices);
  mco_json_kdouble(j, "pct_valence6_interior", c->pct_valence6_interior);
  mco_json_kdouble(j, "pct_valence5to7_interior", c->pct_valence5to7_interior);
  mco_json_key(j, "angle_histogram");
  mco_json_begin_array(j);
  for (int b = 0; b < MCO_ANGLE_BINS; ++b) mco_json_uint(j, c->angle_histogram[b]);
  mco_json_end_array(j);
  mco_json_key(j, "valence_histogram");
  mco_json_begin_array(j);
  for (int b = 0; b < MCO_VALENCE_BINS; ++b) mco_json_uint(j, c->valence_histogram[b]);
  mco_json_end_array(j);
  mco_json_kdouble(j, "hausdorff_pct", c->hausdorff_pct);
  mco_json_kdouble(j, "hausdorff_mesh_to_reference_pct", c->hausdorff_mesh_to_reference_pct);
  mco_json_kdouble(j, "hausdorff_reference_to_mesh_pct", c->hausdorff_reference_to_mesh_pct);
  mco_json_kdouble(j, "rms_pct", c->rms_pct);
  mco_json_kdouble(j, "reference_diagonal", c->diagonal);
  mco_json_kuint(j, "samples_per_side", c->samples_per_side);
  mco_json_kuint(j, "self_intersections", c->self_intersections);
  mco_json_key(j, "topology");
  mco_json_begin_object(j);
  json_side(j, "reference", reference);
  json_side(j, "mesh", mesh);
  mco_json_end_object(j);
  mco_json_kdouble(j, "seconds", seconds);
  return text_close(&t);
}
