/*
 * The coarsening pipeline: "3D Mesh Coarsening via Uniform Clustering" in
 * the steps of docs/method.md, each stage a function below, in the order
 * they run (the section numbers follow topics, not the order):
 *  1. clean-up (section 0), the range of n;
 *  2. the budget per edge-connected component (section 2);
 *  3. boundary loops too short for the clusters capped (section 2);
 *  4. refinement until no face has more than A_c / (s n_c) of area nor an
 *     edge longer than 0.75 D (section 1);
 *  5. the initial clusters (section 4), thin handles cut first (section 2);
 *  6. sharp edges (section 7), for the energy's penalty;
 *  7. the minimisation of the energy (sections 3 and 5);
 *  8. with --adapt, the clustering and minimisation again with a density
 *     (section 8);
 *  9. the dual, its repairs and the collapses back to n (section 6);
 * 10. placement and relaxation (section 7);
 * 11. the optimisation at fixed n (section 7);
 * 12. the report: what changed, the clusters, the faces' vertices.
 * The stages' names and shares of the run come from one table (STAGES),
 * which the progress callback, its cancellations and report->stage use.
 */
#define _POSIX_C_SOURCE 200809L
#include "coarsen/stages.h"

#include <stdlib.h>
#include <string.h>

void mco_coarsen_report_free(mco_coarsen_report *report) {
  if (!report) return;
  mco_clean_report_free(&report->clean);
  free(report->dropped);
  free(report->changes);
  free(report->energy_per_pass);
  mco_mesh_free(&report->clusters);
  free(report->face_cluster);
  free(report->face_vertex);
  memset(report, 0, sizeof *report);
}

/* The range of n from a cleaned mesh's components. */
static void range_of(const mco_clean_report *clean, uint32_t *n_min, uint32_t *n_max) {
  uint32_t largest = MCO_NONE;
  for (uint32_t c = 0; c < clean->component_count; ++c)
    if (largest == MCO_NONE || clean->components[c].area > clean->components[largest].area)
      largest = c;
  *n_min = largest == MCO_NONE ? 0 : clean->components[largest].boundary_loops ? 3 : 4;
  uint64_t limit = 2 * (uint64_t)clean->result.referenced_vertices;
  *n_max = limit > MCO_MAX_ELEMENTS / 8 ? MCO_MAX_ELEMENTS / 8 : (uint32_t)limit;
}

mco_result mco_coarsen_range(const mco_mesh *input, const mco_clean_options *clean, uint32_t *n_min,
                             uint32_t *n_max) {
  if (!input || !n_min || !n_max) return MCO_ERROR_INVALID_ARGUMENT;
  mco_mesh cleaned;
  mco_clean_report report;
  mco_result r = mco_clean(input, clean, &cleaned, &report);
  if (r != MCO_OK) return r;
  range_of(&report, n_min, n_max);
  mco_clean_report_free(&report);
  mco_mesh_free(&cleaned);
  return MCO_OK;
}

/* ---- the stages: names and shares of the run ---- */

/* The stages as they run. The loops (3) are part of the budget's stage,
   the sharp edges (6) of the initial clusters'. */
typedef enum stage_id {
  STAGE_CLEAN,
  STAGE_BUDGET,
  STAGE_REFINE,
  STAGE_INIT,
  STAGE_MINIMISE,
  STAGE_ADAPT,
  STAGE_REPAIR,
  STAGE_COLLAPSE,
  STAGE_PLACE,
  STAGE_OPTIMIZE,
  STAGE_COUNT
} stage_id;

/* Each stage's name (for the progress callback and report->stage) and the
   share of the run done when it starts and when it ends, from what each
   takes of the run on scans and on large meshes (--threads 1: the dragon
   to 20,000, the dragon x4 to 200,000 and x64 to 1,000,000: the clustering
   35-38%, the repairs 30-39% with their collapses, the optimisation
   6-12%); inside a stage its steps' work done (mco_stage_at) or its
   passes move the share from one towards the other. Every report is a
   cancellation point. The collapses run inside the repairs' rounds: they
   share the repairs' part of the run. */
typedef struct stage_row {
  const char *name;
  double begin, end;
} stage_row;

static const stage_row STAGES[STAGE_COUNT] = {
    [STAGE_CLEAN] = {"clean", 0.00, 0.05},       [STAGE_BUDGET] = {"budget", 0.05, 0.05},
    [STAGE_REFINE] = {"refine", 0.05, 0.09},     [STAGE_INIT] = {"init", 0.09, 0.45},
    [STAGE_MINIMISE] = {"minimise", 0.45, 0.52}, [STAGE_ADAPT] = {"adapt", 0.52, 0.56},
    [STAGE_REPAIR] = {"repair", 0.56, 0.89},     [STAGE_COLLAPSE] = {"collapse", 0.56, 0.89},
    [STAGE_PLACE] = {"place", 0.89, 0.91},       [STAGE_OPTIMIZE] = {"optimize", 0.91, 1.00},
};

/* Reports `share` of the run done in stage s, never going back: a stage
   that runs again after a later one reports as that one, a share below
   the highest reported as that. Returns the callback's answer. */
static int report(const mco_stage_progress *s, double share) {
  mco_run_progress *run = s->run;
  const char *name = s->name;
  if (s->index >= run->stage)
    run->stage = s->index, run->name = s->name;
  else
    name = run->name;
  if (share < run->done) share = run->done;
  run->done = share;
  if (s->report_stage) *s->report_stage = name;
  return s->callback && s->callback(s->user, name, share);
}

int mco_stage_start(const mco_stage_progress *s) { return report(s, s->begin); }

int mco_stage_at(void *stage, double done) {
  const mco_stage_progress *s = (const mco_stage_progress *)stage;
  if (!(done > 0)) done = 0; /* (and not a number) */
  if (done > 1) done = 1;
  return report(s, s->begin + done * (s->end - s->begin));
}

mco_stage_progress mco_stage_part(const mco_stage_progress *s, double from, double to) {
  mco_stage_progress part = *s;
  part.begin = s->begin + from * (s->end - s->begin);
  part.end = s->begin + to * (s->end - s->begin);
  return part;
}

/* progress through the passes, as far as they can be foreseen (the share
   grows towards the stage's end) */
int mco_stage_pass(void *stage, uint32_t pass) {
  const mco_stage_progress *s = (const mco_stage_progress *)stage;
  double share = 1.0 - 1.0 / (1.0 + 0.1 * (pass + 1));
  return report(s, s->begin + share * (s->end - s->begin));
}

/* Rounds of cuts of the handles the growth had to wrap a cluster around. */
enum { MAX_FORCED_CUTS = 8 };

static const mco_coarsen_options default_options;

/* The state the stages hand on: options as used, the cleaned input (until
   the working mesh replaces it), the budget, the working mesh and its
   clusters, the changes of topology, the coarse mesh. */
typedef struct pipeline {
  const mco_coarsen_options *o;
  mco_coarsen_report *rep;
  /* the minimisation's contacts, from one call to the next (each call
     checks they are of the clusters it starts from) */
  mco_cluster_contacts *contacts;
  double s, scan_area, adapt, sharp_angle;
  mco_features features;            /* of the working mesh, with sharp_angle > 0 */
  mco_feature_segments_of segments; /* those inside each final cluster */
  double *sharp_penalty;            /* per component of the working mesh */
  uint32_t *sharp_list;             /* the sharp half-edges h < opposite */
  uint32_t n, C, max_passes, relax_rounds, optimize_rounds;
  mco_placement placement;
  mco_budget budget_rule; /* how n is shared over the components */
  mco_mesh clean;
  mco_topology topo;
  double *area, *limit; /* per cleaned component */
  uint8_t *closed;
  uint32_t *budget;
  mco_work w;
  mco_change_list changes;
  mco_cluster_input in;
  mco_mesh coarse;
  /* with keep_face_vertex: per input face, its face in the cleaned mesh
     (then its output vertex) */
  uint32_t *face_map;
  /* with face_map: per cluster, its output vertex after the optimisation */
  uint32_t *cluster_vertex;
  uint32_t input_faces, clean_faces;
  int scale;                 /* the working coordinates are the input's times 2^scale */
  mco_run_progress progress; /* what the stages have reported */
} pipeline;

static void pipeline_free(pipeline *p) {
  mco_cluster_contacts_free(p->contacts);
  mco_mesh_free(&p->clean);
  mco_topology_free(&p->topo);
  free(p->area);
  free(p->limit);
  free(p->closed);
  free(p->budget);
  mco_work_free(&p->w);
  mco_features_free(&p->features);
  mco_feature_segments_free(&p->segments);
  free(p->sharp_penalty);
  free(p->sharp_list);
  free(p->changes.items);
  mco_mesh_free(&p->coarse);
  free(p->face_map);
  free(p->cluster_vertex);
}

/* Options as used (their defaults filled in), or MCO_ERROR_INVALID_ARGUMENT. */
static mco_result stage_options(pipeline *p, const mco_coarsen_options *options) {
  const mco_coarsen_options *o = options ? options : &default_options;
  p->o = o;
  /* the defaults and ranges of the option table (options.c) */
  mco_options_used u;
  if (mco_coarsen_options_use(o, &u) != MCO_OK) return MCO_ERROR_INVALID_ARGUMENT;
  p->s = p->rep->faces_per_cluster = u.faces_per_cluster;
  p->max_passes = u.max_passes;
  p->relax_rounds = u.relax_rounds;
  p->optimize_rounds = u.optimize_rounds;
  /* handles whose shortest loop is shorter than X D: a loop around a handle
     meets itself in a disk whose perimeter is as long, of diameter X D / pi
     and so (X / pi)^2 clusters' area */
  p->scan_area = (u.min_handle / MCO_PI) * (u.min_handle / MCO_PI);
  p->rep->min_handle = u.min_handle;
  p->adapt = p->rep->adapt = u.adapt;
  p->sharp_angle = p->rep->sharp_angle = u.sharp_angle;
  p->placement = u.placement;
  p->budget_rule = u.budget;
  /* vertex placement keeps the output's vertices on input vertices */
  if (p->placement == MCO_PLACE_VERTEX) p->relax_rounds = 0, p->optimize_rounds = 0;
  p->rep->relax_rounds = p->relax_rounds;
  p->rep->optimize_rounds = p->optimize_rounds;
  return MCO_OK;
}

/* Stage `id` of this run, for the stages' modules. */
static mco_stage_progress stage_progress(pipeline *p, stage_id id) {
  mco_stage_progress s = {p->o->progress, p->o->progress_user, &p->rep->stage,   &p->progress,
                          (int)id,        STAGES[id].name,     STAGES[id].begin, STAGES[id].end};
  return s;
}

/* Stage `id` starts (report->stage, the progress callback):
   MCO_ERROR_CANCELLED when the callback asks to stop. */
static mco_result stage_start(pipeline *p, stage_id id) {
  mco_stage_progress s = stage_progress(p, id);
  return mco_stage_start(&s) ? MCO_ERROR_CANCELLED : MCO_OK;
}

/* What the report measured on the working coordinates, in the input's. */
static void report_unscaled(mco_coarsen_report *rep, int scale) {
  if (!scale) return;
  mco_mesh_stats *st = &rep->clean.result;
  mco_scale_positions(st->bbox_min, 3, -scale);
  mco_scale_positions(st->bbox_max, 3, -scale);
  st->area = ldexp(st->area, -2 * scale);
  for (uint32_t c = 0; c < rep->clean.component_count; ++c)
    rep->clean.components[c].area = ldexp(rep->clean.components[c].area, -2 * scale);
  rep->energy_initial = ldexp(rep->energy_initial, -4 * scale);
  rep->energy_final = ldexp(rep->energy_final, -4 * scale);
  rep->energy_repaired = ldexp(rep->energy_repaired, -4 * scale);
  for (uint32_t i = 0; rep->energy_per_pass && i < rep->passes; ++i)
    rep->energy_per_pass[i] = ldexp(rep->energy_per_pass[i], -4 * scale);
  for (uint32_t i = 0; i < rep->change_count; ++i)
    mco_scale_positions(rep->changes[i].point, 3, -scale);
  if (rep->clusters.positions)
    mco_scale_positions(rep->clusters.positions, 3 * (size_t)rep->clusters.vertex_count, -scale);
}

/* 1. clean-up (section 0), the range of n and n as a count */
static mco_result stage_clean(pipeline *p, const mco_mesh *input, mco_mesh *owned) {
  mco_coarsen_report *rep = p->rep;
  double t0 = mco_seconds();
  mco_result r = stage_start(p, STAGE_CLEAN);
  if (r != MCO_OK) return r;
  if (p->o->keep_face_vertex) {
    p->input_faces = input->face_count;
    p->face_map = (uint32_t *)mco_alloc_array((size_t)input->face_count + 1, sizeof(uint32_t));
    if (!p->face_map) r = MCO_ERROR_OUT_OF_MEMORY;
  }
  /* far from unit size: a scaled copy (or the owned input scaled) */
  mco_mesh scaled;
  memset(&scaled, 0, sizeof scaled);
  p->scale = r == MCO_OK && input->positions ? mco_working_scale(input) : 0;
  if (p->scale) {
    size_t values = 3 * (size_t)input->vertex_count;
    if (owned) {
      mco_scale_positions(owned->positions, values, p->scale);
    } else {
      scaled = *input;
      scaled.positions = (double *)mco_alloc_array(values + 1, sizeof(double));
      if (!scaled.positions) r = MCO_ERROR_OUT_OF_MEMORY;
      if (r == MCO_OK) {
        memcpy(scaled.positions, input->positions, values * sizeof(double));
        mco_scale_positions(scaled.positions, values, p->scale);
        input = &scaled;
      }
    }
  }
  if (r == MCO_OK)
    r = mco_clean_topology(input, &p->o->clean, &p->clean, &rep->clean, &p->topo, p->face_map);
  free(scaled.positions);
  if (owned) mco_mesh_free(owned); /* the cleaned copy is all that is used from here */
  if (r != MCO_OK) return r;
  rep->seconds_clean = mco_seconds() - t0;
  range_of(&rep->clean, &rep->n_min, &rep->n_max);
  uint32_t n = p->o->n;
  if (n == 0) {
    double want = p->o->share * rep->clean.result.referenced_vertices + 0.5;
    n = want >= 4294967295.0 ? MCO_NONE : (uint32_t)want;
  }
  p->n = rep->n_asked = n;
  return MCO_OK;
}

/* 2. the budget per component (section 2); components without one are
   dropped */
static mco_result stage_budget(pipeline *p) {
  mco_coarsen_report *rep = p->rep;
  uint32_t C = p->C = p->topo.component_count;
  if (stage_start(p, STAGE_BUDGET) != MCO_OK) return MCO_ERROR_CANCELLED;
  p->area = (double *)mco_alloc_array((size_t)C + 1, sizeof(double));
  p->closed = (uint8_t *)mco_alloc_array((size_t)C + 1, 1);
  p->budget = (uint32_t *)mco_alloc_array((size_t)C + 1, sizeof(uint32_t));
  p->limit = (double *)mco_alloc_array((size_t)C + 1, sizeof(double));
  if (!p->area || !p->closed || !p->budget || !p->limit) return MCO_ERROR_OUT_OF_MEMORY;
  if (p->n < rep->n_min || p->n > rep->n_max) return MCO_ERROR_RANGE;
  for (uint32_t c = 0; c < C; ++c) {
    p->area[c] = rep->clean.components[c].area;
    p->closed[c] = rep->clean.components[c].boundary_loops == 0;
  }
  mco_result r = MCO_OK;
  if (p->budget_rule == MCO_BUDGET_AREA) {
    r = mco_cluster_budget(p->area, p->closed, C, p->n, p->budget);
  } else {
    double *distance = (double *)mco_alloc_array((size_t)C + 1, sizeof(double));
    double cap = mco_budget_error_all_kept(p->area, p->closed, C, p->n);
    r = distance ? mco_part_distances(&p->clean, &p->topo, p->area, cap, distance)
                 : MCO_ERROR_OUT_OF_MEMORY;
    if (r == MCO_OK) r = mco_cluster_budget_shape(p->area, p->closed, distance, C, p->n, p->budget);
    free(distance);
  }
  if (r == MCO_ERROR_INVALID_ARGUMENT) r = MCO_ERROR_RANGE;
  for (uint32_t c = 0; r == MCO_OK && c < C; ++c) {
    if (p->budget[c]) {
      rep->components_kept++;
      rep->components_at_minimum += p->budget[c] == (p->closed[c] ? 4u : 3u);
      continue;
    }
    uint32_t *d = (uint32_t *)mco_realloc_array(rep->dropped, (size_t)rep->dropped_count + 1,
                                                sizeof(uint32_t));
    if (!d) return MCO_ERROR_OUT_OF_MEMORY;
    rep->dropped = d;
    rep->dropped[rep->dropped_count++] = c;
  }
  rep->components_dropped = rep->dropped_count;
  if (r == MCO_OK && rep->dropped_count)
    r = mco_change_add_dropped(&p->clean, &p->topo, p->budget, &p->changes);
  return r;
}

/* 3. boundary loops (section 2): the longest of at least 2 D stay,
   floor(n_c / 3) at most (one at least where the budget cannot close the
   component: 3 clusters); the others are capped in the working mesh, which
   replaces the cleaned input */
static mco_result stage_loops(pipeline *p) {
  mco_vec_u32 halfedges;
  memset(&halfedges, 0, sizeof halfedges);
  mco_boundary_loop *loops = NULL;
  uint32_t loop_count = 0, capped = 0;
  mco_result r = mco_find_loops(&p->clean, &p->topo, &halfedges, &loops, &loop_count);
  if (r == MCO_OK) r = mco_choose_loops(loops, loop_count, p->budget, p->area, p->C);
  p->w.changes = &p->changes;
  p->w.threads = p->o->clean.threads;
  if (r == MCO_OK && p->face_map) {
    /* the faces' origins are followed from here (mco_work) */
    p->clean_faces = p->clean.face_count;
    p->w.heir = (uint32_t *)mco_alloc_array((size_t)p->clean_faces + 1, sizeof(uint32_t));
    if (!p->w.heir) r = MCO_ERROR_OUT_OF_MEMORY;
    if (r == MCO_OK) memset(p->w.heir, 0xff, sizeof(uint32_t) * p->clean_faces);
  }
  if (r == MCO_OK)
    r = mco_build_work_mesh(&p->clean, &p->topo, p->budget, loops, loop_count, &halfedges, &p->w,
                            &capped);
  p->rep->loops_capped = capped;
  mco_topology_free(&p->topo);
  mco_mesh_free(&p->clean);
  free(loops);
  free(halfedges.data);
  return r;
}

/* Refinement of the working mesh until no face has more than A_c / (s n_c)
   of area (p->area and p->limit per cleaned component); *rounds counts its
   rounds. */
static mco_result refine_work(pipeline *p, uint32_t *rounds) {
  return mco_refine_work(&p->w, p->budget, p->C, p->s, p->area, p->limit, rounds);
}

/* 4. refinement (section 1) */
static mco_result stage_refine(pipeline *p) {
  mco_coarsen_report *rep = p->rep;
  double t0 = mco_seconds();
  if (stage_start(p, STAGE_REFINE) != MCO_OK) return MCO_ERROR_CANCELLED;
  mco_result r = refine_work(p, &rep->refine_rounds);
  rep->refined_faces = p->w.mesh.face_count;
  rep->seconds_refine = mco_seconds() - t0;
  return r;
}

/* The working mesh's topology and each piece's budget (its cleaned
   component's, shared by area where a cut made pieces of it); where a
   piece has fewer faces than clusters (faces of no area, which refinement
   by area leaves, or a piece a cut left small), every face of its group
   split once (*refined: then again). */
static mco_result working_pieces(pipeline *p, int *refined) {
  mco_work *w = &p->w;
  *refined = 0;
  mco_topology_free(&w->topo);
  mco_result r = mco_topology_build(&w->mesh, &w->topo);
  if (r == MCO_OK) r = mco_work_budgets(w, p->budget, p->C, p->n);
  if (r == MCO_OK) r = mco_refine_short_pieces(w, p->C, refined);
  return r;
}

/* A cluster per face of the working mesh, to be set. */
static mco_result cluster_array(mco_work *w) {
  free(w->cluster);
  w->cluster = (uint32_t *)mco_alloc_array((size_t)w->mesh.face_count + 1, sizeof(uint32_t));
  return w->cluster ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
}

/* The initial clustering of the working mesh into p->w.cluster, as the
   options ask: hierarchical by default (measured: lower energy, better
   triangles; README), growth from seeds when asked; n clusters (every
   piece has as many faces as clusters at least: see working_pieces). */
static mco_result initial_clusters(pipeline *p) {
  mco_work *w = &p->w;
  uint32_t clusters = 0;
  mco_result r = p->o->init != MCO_INIT_GROW
                     ? mco_cluster_init_hierarchical(&p->in, w->budget, w->cluster, &clusters)
                     : mco_cluster_init_grow(&p->in, w->budget, p->o->seed, w->cluster, &clusters);
  if (r == MCO_ERROR_INVALID_ARGUMENT) r = MCO_ERROR_INTERNAL; /* enough faces: see above */
  if (r == MCO_OK && clusters != p->n) r = MCO_ERROR_INTERNAL; /* cannot happen */
  return r;
}

/* 5. initial clusters (section 4), on the working mesh with its thin
   handles cut (section 2) and those the growth had to wrap a cluster
   around, every piece with as many faces as clusters at least */
static mco_result stage_init(pipeline *p) {
  mco_coarsen_report *rep = p->rep;
  mco_work *w = &p->w;
  mco_cluster_input *in = &p->in;
  double t0 = mco_seconds();
  mco_stage_progress init = stage_progress(p, STAGE_INIT);
  if (mco_stage_start(&init)) return MCO_ERROR_CANCELLED;
  /* its steps' parts of the stage (the dragon's: the pieces and the
     clustering's input 13%, the scan for thin handles 34%, the clustering
     53%) */
  mco_stage_progress pieces = mco_stage_part(&init, 0, 0.13),
                     scan = mco_stage_part(&init, 0.13, 0.47),
                     clustering = mco_stage_part(&init, 0.47, 1);
  mco_vec_u32 forced;
  memset(&forced, 0, sizeof forced);
  int scanned = 0;
  mco_result r = MCO_OK;
  for (uint32_t attempt = 0; r == MCO_OK; ++attempt) {
    int refined = 0;
    uint32_t cut = 0, rounds = 0;
    r = working_pieces(p, &refined);
    if (r == MCO_OK && refined) continue;
    if (r == MCO_OK && mco_stage_at(&pieces, 0.6)) r = MCO_ERROR_CANCELLED;
    if (r == MCO_OK) r = mco_cluster_input_make(w, p->o->clean.threads, in);
    in->forced = &forced;
    in->cancel = mco_stage_at;
    in->cancel_user = &scan;
    forced.size = 0;
    if (r == MCO_OK && !scanned && p->scan_area > 0) {
      /* handles too thin for the clusters go first (then the mesh again) */
      scanned = 1;
      r = mco_cut_thin_handles(w, in, p->scan_area, &cut);
      if (r == MCO_OK && cut) {
        rep->handles_cut_before += cut;
        r = refine_work(p, &rounds);
        continue;
      }
    }
    in->cancel_user = &clustering;
    if (r == MCO_OK) r = cluster_array(w);
    if (r == MCO_OK) r = initial_clusters(p);
    if (r != MCO_OK || forced.size == 0 || attempt == MAX_FORCED_CUTS || p->scan_area == 0) break;
    r = mco_cut_handles(w, &forced, &cut);
    if (r != MCO_OK || cut == 0) break;
    r = refine_work(p, &rounds); /* the caps of the cuts */
    rep->handles_cut_before += cut;
  }
  in->forced = NULL;
  in->cancel = NULL;
  free(forced.data);
  rep->seconds_init += mco_seconds() - t0;
  return r;
}

/* 6. with --sharp: the working mesh's sharp edges (section 7), their
   penalty in the minimisation's energy (section 5) */
static mco_result stage_features(pipeline *p) {
  if (!(p->sharp_angle > 0)) return MCO_OK;
  uint32_t count = 0;
  mco_result r = mco_features_for_clusters(&p->w, p->n, p->sharp_angle, &p->features,
                                           &p->sharp_penalty, &p->sharp_list, &count);
  p->rep->sharp_edges = p->features.sharp_edges;
  p->rep->sharp_corners = p->features.corners;
  if (r == MCO_OK && p->features.sharp_edges) {
    p->in.sharp_list = p->sharp_list;
    p->in.sharp_count = count;
    p->in.sharp = p->features.sharp;
    p->in.sharp_penalty = p->sharp_penalty;
    p->in.positions = p->w.mesh.positions;
  }
  return r;
}

/* The minimisation over all faces, its passes the progress of `stage`;
   its energies into the report (in place of an earlier one's). */
static mco_result minimise(pipeline *p, mco_stage_progress *stage) {
  mco_coarsen_report *rep = p->rep;
  double t0 = mco_seconds();
  if (!p->contacts && !(p->contacts = mco_cluster_contacts_new())) return MCO_ERROR_OUT_OF_MEMORY;
  mco_cluster_progress progress;
  memset(&progress, 0, sizeof progress);
  progress.energy_per_pass = (double *)mco_alloc_array(p->max_passes + 1, sizeof(double));
  progress.energy_capacity = p->max_passes;
  if (!progress.energy_per_pass) return MCO_ERROR_OUT_OF_MEMORY;
  progress.tick = mco_stage_pass;
  progress.tick_user = stage;
  progress.contacts = p->contacts; /* kept for the repairs' minimisations */
  mco_result r = mco_cluster_minimize(&p->in, p->w.cluster, p->n, p->max_passes, &progress);
  free(rep->energy_per_pass);
  rep->energy_initial = progress.energy_initial;
  rep->energy_final = rep->energy_repaired = progress.energy_final;
  rep->energy_per_pass = progress.energy_per_pass; /* the report's now */
  rep->passes = progress.passes;
  rep->moves = progress.moves;
  rep->seconds_minimise += mco_seconds() - t0;
  return r;
}

/* 7. the minimisation of the energy (sections 3 and 5) */
static mco_result stage_minimise(pipeline *p) {
  mco_stage_progress stage = stage_progress(p, STAGE_MINIMISE);
  if (mco_stage_start(&stage)) return MCO_ERROR_CANCELLED;
  return minimise(p, &stage);
}

/* 8. with --adapt G: face weights whose clusters follow the curvature the
   uniform clusters show (section 8, density.c), then the clustering and
   its minimisation again with them */
static mco_result stage_adapt(pipeline *p) {
  if (!(p->adapt > 1)) return MCO_OK;
  mco_work *w = &p->w;
  mco_stage_progress stage = stage_progress(p, STAGE_ADAPT);
  if (mco_stage_start(&stage)) return MCO_ERROR_CANCELLED;
  double t0 = mco_seconds();
  mco_result r =
      mco_adapt_weights(&w->mesh, &w->topo, w->cluster, p->n, w->budget, p->adapt, w->weight);
  mco_stage_progress clustering = mco_stage_part(&stage, 0, 0.6);
  p->in.cancel = mco_stage_at;
  p->in.cancel_user = &clustering;
  if (r == MCO_OK) r = initial_clusters(p); /* the same faces and budgets as the first time */
  p->in.cancel = NULL;
  p->rep->seconds_init += mco_seconds() - t0;
  if (r != MCO_OK) return r;
  return minimise(p, &stage);
}

/* 9. the dual (section 6); where it is not manifold, clusters are split
   until it is, then collapses bring it back to n vertices; where they
   merged clusters, the minimisation runs again over the n clusters and
   their dual is taken when it passes every check, else the repair and the
   collapses run once more from there (repair.c; valid either way) */
static mco_result stage_repair(pipeline *p) {
  mco_stage_progress repair = stage_progress(p, STAGE_REPAIR),
                     collapse = stage_progress(p, STAGE_COLLAPSE);
  mco_result r = mco_repair(&p->in, &p->w, p->n, p->max_passes, p->placement, &repair, &collapse,
                            p->contacts, &p->coarse, &p->changes, p->rep);
  mco_cluster_contacts_free(p->contacts);
  p->contacts = NULL;
  return r;
}

/* 10. placement (section 7): the merged clusters' vertices placed again
   (those the collapse stage made keep where it put them), relaxed on their
   clusters' faces (README, Quality), apart; small angles flipped away; the
   output */
static mco_result stage_place(pipeline *p, mco_mesh *output) {
  mco_coarsen_report *rep = p->rep;
  mco_work *w = &p->w;
  if (stage_start(p, STAGE_PLACE) != MCO_OK) return MCO_ERROR_CANCELLED;
  double t0 = mco_seconds();
  mco_result r = mco_place_merged(w, p->n, p->placement, &p->coarse);
  if (r == MCO_OK && p->relax_rounds) {
    r = mco_relax_on_clusters(&w->mesh, &w->topo, w->cluster, p->n, p->coarse.indices,
                              p->coarse.face_count, p->relax_rounds, w->threads,
                              p->coarse.positions);
    if (r == MCO_OK)
      r = mco_place_apart(&w->mesh, &w->topo, w->cluster, w->weight, p->n, p->coarse.positions);
  }
  rep->seconds_place += mco_seconds() - t0;
  if (r != MCO_OK) return r;
  *output = p->coarse;
  memset(&p->coarse, 0, sizeof p->coarse);
  rep->n = p->n;
  /* vertices the collapse stage made (copies along a cut, fan centres)
     may sit on another: moved apart */
  r = mco_mesh_positions_apart(output);
  /* triangles with a small angle: their edges flipped where that helps */
  if (r == MCO_OK) r = mco_flip_small_angles(output, &rep->angle_flips);
  /* the sharp edges inside each cluster, for the optimisation */
  if (r == MCO_OK && p->features.sharp_edges)
    r = mco_feature_segments(&w->mesh, &w->topo, &p->features, w->cluster, p->n, &p->segments);
  return r;
}

/* 11. the coarse mesh optimised at fixed n on the working mesh (section 7) */
static mco_result stage_optimize(pipeline *p, mco_mesh *output) {
  mco_coarsen_report *rep = p->rep;
  mco_stage_progress stage = stage_progress(p, STAGE_OPTIMIZE);
  if (mco_stage_start(&stage)) return MCO_ERROR_CANCELLED;
  double t0 = mco_seconds();
  int sharp = p->features.sharp_edges && p->segments.start;
  uint32_t on_features[2] = {0, 0};
  if (p->face_map) {
    /* each input face's vertex comes from its cluster's */
    p->cluster_vertex =
        (uint32_t *)mco_alloc_array((size_t)output->vertex_count + 1, sizeof(uint32_t));
    if (!p->cluster_vertex) return MCO_ERROR_OUT_OF_MEMORY;
    for (uint32_t v = 0; v < output->vertex_count; ++v) p->cluster_vertex[v] = v;
  }
  mco_result r = mco_optimize(output, &p->w.mesh, &p->w.topo, p->w.cluster, p->w.weight,
                              sharp ? &p->features : NULL, sharp ? &p->segments : NULL,
                              p->optimize_rounds, mco_stage_at, &stage, &rep->optimize_flips,
                              &rep->optimize_moves, on_features, p->cluster_vertex);
  rep->vertices_on_corners = on_features[1];
  rep->vertices_on_sharp_edges = on_features[0];
  /* two vertices projected onto one point: moved apart */
  if (r == MCO_OK && p->optimize_rounds) r = mco_mesh_positions_apart(output);
  rep->seconds_optimize = mco_seconds() - t0;
  if (r == MCO_OK && mco_stage_at(&stage, 1)) r = MCO_ERROR_CANCELLED; /* the whole run done */
  return r;
}

/* 12. what changed: handles cut, holes closed, components lost, counted on
   the kept components of the cleaned input against the output (section
   6); and the list of changes, the clusters and each input face's vertex,
   into the report */
static mco_result stage_report(pipeline *p, const mco_mesh *output) {
  mco_coarsen_report *rep = p->rep;
  mco_component *out_components = NULL;
  uint32_t out_count = 0;
  mco_result r = mco_mesh_components(output, &out_components, &out_count);
  if (r == MCO_OK) {
    int64_t genus_in = 0, genus_out = 0, loops_in = 0, loops_out = 0;
    for (uint32_t c = 0; c < rep->clean.component_count; ++c) {
      if (!p->budget[c]) continue; /* dropped */
      genus_in += rep->clean.components[c].genus;
      loops_in += rep->clean.components[c].boundary_loops;
    }
    for (uint32_t c = 0; c < out_count; ++c) {
      genus_out += out_components[c].genus;
      loops_out += out_components[c].boundary_loops;
    }
    rep->handles_cut = genus_in > genus_out ? (uint32_t)(genus_in - genus_out) : 0;
    rep->holes_closed = loops_in > loops_out ? (uint32_t)(loops_in - loops_out) : 0;
    rep->components_dropped =
        rep->dropped_count +
        (rep->components_kept > out_count ? rep->components_kept - out_count : 0);
    rep->output_components = out_count;
  }
  free(out_components);
  if (r == MCO_OK && p->face_map) {
    r = mco_work_face_vertices(&p->w, p->clean_faces, p->face_map, p->input_faces);
    for (uint32_t f = 0; r == MCO_OK && p->cluster_vertex && f < p->input_faces; ++f)
      if (p->face_map[f] != MCO_NONE) p->face_map[f] = p->cluster_vertex[p->face_map[f]];
    rep->face_vertex = p->face_map; /* the report's now */
    rep->face_vertex_count = p->input_faces;
    p->face_map = NULL;
  }
  if (r == MCO_OK && p->o->keep_clusters) {
    rep->clusters = p->w.mesh;
    rep->face_cluster = p->w.cluster;
    memset(&p->w.mesh, 0, sizeof p->w.mesh);
    p->w.cluster = NULL;
  }
  if (r == MCO_OK) {
    rep->changes = p->changes.items;
    rep->change_count = p->changes.count;
    p->changes.items = NULL;
  }
  return r;
}

/* mco_coarsen, and with `owned` (the input) that mesh freed once cleaned. */
static mco_result coarsen(const mco_mesh *input, mco_mesh *owned,
                          const mco_coarsen_options *options, mco_mesh *output,
                          mco_coarsen_report *report) {
  mco_coarsen_report local;
  mco_coarsen_report *rep = report ? report : &local;
  memset(rep, 0, sizeof *rep);
  if (!input || !output) return MCO_ERROR_INVALID_ARGUMENT;
  memset(output, 0, sizeof *output);
  pipeline p;
  memset(&p, 0, sizeof p);
  p.rep = rep;
  p.progress.stage = -1;
  mco_result r = stage_options(&p, options);
  if (r == MCO_OK) r = stage_clean(&p, input, owned);
  if (r == MCO_OK) r = stage_budget(&p);
  if (r == MCO_OK) r = stage_loops(&p);
  if (r == MCO_OK) r = stage_refine(&p);
  if (r == MCO_OK) r = stage_init(&p);
  if (r == MCO_OK) r = stage_features(&p);
  if (r == MCO_OK) r = stage_minimise(&p);
  if (r == MCO_OK) r = stage_adapt(&p);
  if (r == MCO_OK) r = stage_repair(&p);
  if (r == MCO_OK) r = stage_place(&p, output);
  if (r == MCO_OK) r = stage_optimize(&p, output);
  if (r == MCO_OK) r = stage_report(&p, output);
  if (r == MCO_OK && p.scale)
    mco_scale_positions(output->positions, 3 * (size_t)output->vertex_count, -p.scale);
  report_unscaled(rep, p.scale);
  pipeline_free(&p);
  if (r != MCO_OK) {
    mco_mesh_free(output);
    /* keep what tells why: the clean-up, the range and the stage */
    uint32_t n_min = rep->n_min, n_max = rep->n_max, n_asked = rep->n_asked;
    const char *stage = rep->stage;
    mco_clean_report clean_report = rep->clean;
    memset(&rep->clean, 0, sizeof rep->clean);
    mco_coarsen_report_free(rep);
    rep->clean = clean_report;
    rep->n_min = n_min, rep->n_max = n_max, rep->n_asked = n_asked, rep->stage = stage;
  }
  if (!report) mco_coarsen_report_free(&local);
  return r;
}

mco_result mco_coarsen(const mco_mesh *input, const mco_coarsen_options *options, mco_mesh *output,
                       mco_coarsen_report *report) {
  return coarsen(input, NULL, options, output, report);
}

mco_result mco_coarsen_consume(mco_mesh *input, const mco_coarsen_options *options,
                               mco_mesh *output, mco_coarsen_report *report) {
  mco_result r = coarsen(input, input, options, output, report);
  mco_mesh_free(input);
  return r;
}