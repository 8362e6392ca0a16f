/*
 * The library on several threads at once (include/meshcoarsen.h: any of
 * its functions may run at the same time on different data). Four threads,
 * released together by a barrier for each of three rounds, each on one of
 * four real meshes (bunny, fandisk, cheese, armadillo_26k of
 * DATA_DIR/meshes, a different one in each round), run: mco_compare of the
 * mesh against a coarse version of it, mco_point_distances from the coarse
 * mesh's vertices to the mesh, mco_coarsen with a report (keep_clusters,
 * as the program's --report), mco_coarsen_json and mco_write_report_html to
 * a temporary file (the seconds zeroed before both are formatted; the
 * progress callback must be called on the job's own thread); and all
 * four mco_clean (4 threads of its own each) and mco_mesh_stats_compute of
 * one shared demo mesh of more than 100,000 faces, so that the library's
 * own threads run inside the test's. Every result must equal, bit for bit,
 * that of the same calls made one after the other on one thread before:
 * the result structs' numbers, the distances, the output mesh's arrays, the
 * report's arrays, the JSON text and the HTML file's bytes (and its mode,
 * 0666 less the umask, which must not change). A missing mesh fails the
 * test. Also run under ThreadSanitizer (-DMCO_TSAN=ON,
 * scripts/test.sh).
 */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "fixtures.h"
#include "meshcoarsen.h"

#include <pthread.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define THREADS 4
#define ROUNDS 3
#define MESHES 4
/* the coarse mesh compared against, and the coarsening's n */
#define COARSE_N 200
#define N 500
#define SAMPLES 20000
/* 8.7 * 112^2: above the 100,000 faces from which the clean-up uses threads */
#define DEMO_RESOLUTION 112

static const char *const mesh_names[MESHES] = {"bunny", "fandisk", "cheese", "armadillo_26k"};

/* A mesh and what every job on it shares (read only). */
typedef struct subject {
  char path[1024];
  mco_mesh mesh, coarse;
} subject;

/* What one job made. */
typedef struct outcome {
  mco_result compare_r, distances_r, stats_r, coarsen_r, html_r, demo_r;
  mco_compare_result compare;
  double *distances; /* one per vertex of the coarse mesh */
  mco_mesh_stats input_stats;
  mco_mesh output;
  mco_coarsen_report report; /* its seconds zeroed */
  char *json;
  unsigned char *html;
  size_t html_size;
  unsigned html_mode; /* its permissions */
  mco_mesh demo_clean;
  mco_mesh_stats demo_stats;
  char *demo_json;                             /* mco_info_json of the demo mesh's clean-up */
  pthread_t thread;                            /* that ran the job */
  unsigned progress_calls, progress_elsewhere; /* the calls on another thread */
} outcome;

static const char *data_dir;
static char temp_dir[1024]; /* "" until made */
static subject subjects[MESHES];
static mco_mesh demo;

static void fail_now(const char *what) {
  if (temp_dir[0]) rmdir(temp_dir);
  fprintf(stderr, "*** %s ***\n0 passed, 1 failed\n", what);
  exit(1);
}

/* The whole file, or NULL. */
static unsigned char *read_file(const char *path, size_t *size) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t capacity = 1 << 20, used = 0;
  unsigned char *data = (unsigned char *)malloc(capacity);
  while (data) {
    used += fread(data + used, 1, capacity - used, f);
    if (used < capacity) break;
    unsigned char *grown = (unsigned char *)realloc(data, capacity *= 2);
    if (!grown) free(data);
    data = grown;
  }
  if (ferror(f)) free(data), data = NULL;
  fclose(f);
  *size = used;
  return data;
}

static void zero_seconds(mco_coarsen_report *r) {
  r->seconds_clean = r->seconds_refine = r->seconds_init = r->seconds_minimise = 0;
  r->seconds_repair = r->seconds_dual = r->seconds_place = r->seconds_collapse = 0;
  r->seconds_optimize = 0;
}

static mco_coarsen_options coarsen_options(void) {
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = N;
  o.keep_clusters = 1; /* as the program's --report */
  return o;
}

static mco_clean_options demo_options(void) {
  mco_clean_options o;
  memset(&o, 0, sizeof o);
  o.threads = 4;
  return o;
}

/* The progress callback: it must run on the thread that called mco_coarsen. */
static int progress(void *user, const char *stage, double done) {
  outcome *o = (outcome *)user;
  (void)stage;
  (void)done;
  o->progress_calls++;
  if (!pthread_equal(pthread_self(), o->thread)) o->progress_elsewhere++;
  return 0;
}

/* The calls of one job, on subject s; the report page goes to html_path. */
static void run_job(const subject *s, const char *html_path, outcome *o) {
  memset(o, 0, sizeof *o);
  o->thread = pthread_self();
  o->compare_r = mco_compare(&s->mesh, &s->coarse, SAMPLES, 1, &o->compare);
  o->distances = (double *)calloc((size_t)s->coarse.vertex_count + 1, sizeof(double));
  o->distances_r = o->distances ? mco_point_distances(&s->mesh, s->coarse.positions,
                                                      s->coarse.vertex_count, o->distances)
                                : MCO_ERROR_OUT_OF_MEMORY;
  o->stats_r = mco_mesh_stats_compute(&s->mesh, &o->input_stats);
  mco_coarsen_options options = coarsen_options();
  options.progress = progress;
  options.progress_user = o;
  o->coarsen_r = mco_coarsen(&s->mesh, &options, &o->output, &o->report);
  if (o->coarsen_r == MCO_OK) {
    zero_seconds(&o->report);
    mco_coarsen_json_extras extras = {s->path, "coarse.ply", &o->input_stats, NULL, 0, 0, 0};
    o->json = mco_coarsen_json(&o->report, &options, &o->output, &extras);
    mco_error error;
    o->html_r = mco_write_report_html(html_path, &s->mesh, &o->output, &o->report, &options,
                                      &extras, &error);
    struct stat st;
    if (o->html_r == MCO_OK && stat(html_path, &st) == 0) {
      o->html_mode = (unsigned)st.st_mode & 0777;
      o->html = read_file(html_path, &o->html_size);
      unlink(html_path);
    }
  }
  mco_clean_options clean = demo_options();
  mco_clean_report clean_report;
  memset(&clean_report, 0, sizeof clean_report);
  o->demo_r = mco_clean(&demo, &clean, &o->demo_clean, &clean_report);
  if (o->demo_r == MCO_OK) o->demo_r = mco_mesh_stats_compute(&demo, &o->demo_stats);
  if (o->demo_r == MCO_OK)
    o->demo_json = mco_info_json(NULL, &o->demo_stats, &clean_report, &clean, NULL);
  mco_clean_report_free(&clean_report);
}

static void outcome_free(outcome *o) {
  free(o->distances);
  mco_mesh_free(&o->output);
  mco_coarsen_report_free(&o->report);
  mco_free(o->json);
  free(o->html);
  mco_mesh_free(&o->demo_clean);
  mco_free(o->demo_json);
  memset(o, 0, sizeof *o);
}

static int same_bytes(const void *a, const void *b, size_t size) {
  return !size || (a && b && memcmp(a, b, size) == 0);
}

/* The report's numbers: a copy without its pointers. */
static mco_coarsen_report report_numbers(const mco_coarsen_report *r) {
  mco_coarsen_report c = *r;
  c.clean.components = NULL;
  c.dropped = NULL;
  c.energy_per_pass = NULL;
  c.stage = NULL;
  c.changes = NULL;
  memset(&c.clusters, 0, sizeof c.clusters);
  c.face_cluster = NULL;
  c.face_vertex = NULL;
  return c;
}

static int same_components(const mco_coarsen_report *a, const mco_coarsen_report *b) {
  if (a->clean.component_count != b->clean.component_count) return 0;
  for (uint32_t i = 0; i < a->clean.component_count; ++i) {
    const mco_component *x = &a->clean.components[i], *y = &b->clean.components[i];
    if (x->faces != y->faces || x->vertices != y->vertices || x->edges != y->edges ||
        x->boundary_edges != y->boundary_edges || x->boundary_loops != y->boundary_loops ||
        x->euler_characteristic != y->euler_characteristic || x->genus != y->genus ||
        memcmp(&x->area, &y->area, sizeof x->area) != 0)
      return 0;
  }
  return 1;
}

static int same_changes(const mco_coarsen_report *a, const mco_coarsen_report *b) {
  if (a->change_count != b->change_count) return 0;
  for (uint32_t i = 0; i < a->change_count; ++i) {
    const mco_topology_change *x = &a->changes[i], *y = &b->changes[i];
    if (x->kind != y->kind || x->component != y->component ||
        memcmp(x->point, y->point, sizeof x->point) != 0)
      return 0;
  }
  return 1;
}

/* got equals expected bit for bit; `what` names the job on failure. */
static void check_same(const outcome *got, const outcome *expected, const char *what) {
  int failures = check_failures_in_test;
  CHECK_EQ_I(got->compare_r, expected->compare_r);
  CHECK(memcmp(&got->compare, &expected->compare, sizeof got->compare) == 0);
  CHECK_EQ_I(got->distances_r, expected->distances_r);
  if (expected->distances_r == MCO_OK)
    CHECK(same_bytes(got->distances, expected->distances, sizeof(double) * COARSE_N));
  CHECK_EQ_I(got->stats_r, expected->stats_r);
  CHECK(memcmp(&got->input_stats, &expected->input_stats, sizeof got->input_stats) == 0);
  CHECK_EQ_I(got->coarsen_r, expected->coarsen_r);
  CHECK_EQ_U(got->progress_calls, expected->progress_calls);
  CHECK_EQ_U(got->progress_elsewhere, 0);
  CHECK(same_mesh(&got->output, &expected->output));
  mco_coarsen_report a = report_numbers(&got->report), b = report_numbers(&expected->report);
  CHECK(memcmp(&a, &b, sizeof a) == 0);
  CHECK(same_components(&got->report, &expected->report));
  CHECK(same_bytes(got->report.dropped, expected->report.dropped,
                   sizeof(uint32_t) * expected->report.dropped_count));
  CHECK(same_bytes(got->report.energy_per_pass, expected->report.energy_per_pass,
                   sizeof(double) * expected->report.passes));
  CHECK(same_changes(&got->report, &expected->report));
  CHECK(same_mesh(&got->report.clusters, &expected->report.clusters));
  CHECK(same_bytes(got->report.face_cluster, expected->report.face_cluster,
                   sizeof(uint32_t) * expected->report.clusters.face_count));
  CHECK(got->json && expected->json && strcmp(got->json, expected->json) == 0);
  CHECK_EQ_I(got->html_r, expected->html_r);
  CHECK(got->html && expected->html && got->html_size == expected->html_size &&
        memcmp(got->html, expected->html, got->html_size) == 0);
  CHECK_EQ_U(got->html_mode, 0640); /* 0666 less the umask, which no thread changed */
  CHECK_EQ_I(got->demo_r, expected->demo_r);
  CHECK(same_mesh(&got->demo_clean, &expected->demo_clean));
  CHECK(memcmp(&got->demo_stats, &expected->demo_stats, sizeof got->demo_stats) == 0);
  CHECK(got->demo_json && expected->demo_json && strcmp(got->demo_json, expected->demo_json) == 0);
  if (check_failures_in_test != failures) fprintf(stderr, "  (in %s)\n", what);
}

static void load_subjects(void) {
  for (int i = 0; i < MESHES; ++i) {
    subject *s = &subjects[i];
    snprintf(s->path, sizeof s->path, "%s/meshes/%s.ply", data_dir, mesh_names[i]);
    mco_error error;
    if (mco_read(s->path, &s->mesh, &error) != MCO_OK) {
      char message[1400];
      mco_error_format(&error, message, sizeof message);
      fprintf(stderr, "%s\n", message);
      fail_now("a mesh of the test cannot be read (missing? run the `meshes` fixture)");
    }
    mco_coarsen_options o;
    memset(&o, 0, sizeof o);
    o.n = COARSE_N;
    if (mco_coarsen(&s->mesh, &o, &s->coarse, NULL) != MCO_OK) fail_now("cannot coarsen a mesh");
    if (s->coarse.vertex_count != COARSE_N) fail_now("the coarse mesh has not COARSE_N vertices");
  }
  mco_demo_options d = {DEMO_RESOLUTION, 1};
  if (mco_demo_mesh(&d, &demo) != MCO_OK || demo.face_count < 100000)
    fail_now("cannot make the demo mesh of more than 100,000 faces");
}

/* ---- the threads ---- */

static pthread_barrier_t barrier;
static outcome expected[MESHES];
static outcome got[ROUNDS][THREADS];

static int mesh_of(int round, int thread) { return (thread + round) % MESHES; }

static void *thread_main(void *arg) {
  int t = (int)(intptr_t)arg;
  for (int round = 0; round < ROUNDS; ++round) {
    pthread_barrier_wait(&barrier); /* all four start each round together */
    char path[1200];
    snprintf(path, sizeof path, "%s/thread%d-round%d.html", temp_dir, t, round);
    run_job(&subjects[mesh_of(round, t)], path, &got[round][t]);
  }
  return NULL;
}

static void test_threads(void) {
  /* one after the other, on this thread */
  double t0 = mco_seconds();
  for (int i = 0; i < MESHES; ++i) {
    char path[1200];
    snprintf(path, sizeof path, "%s/alone-%d.html", temp_dir, i);
    run_job(&subjects[i], path, &expected[i]);
    CHECK_EQ_I(expected[i].compare_r, MCO_OK);
    CHECK_EQ_I(expected[i].distances_r, MCO_OK);
    CHECK_EQ_I(expected[i].coarsen_r, MCO_OK);
    CHECK_EQ_U(expected[i].output.vertex_count, N);
    CHECK(expected[i].progress_calls > 0);
    CHECK_EQ_U(expected[i].progress_elsewhere, 0);
    CHECK(expected[i].json != NULL);
    CHECK_EQ_I(expected[i].html_r, MCO_OK);
    CHECK(expected[i].html != NULL && expected[i].html_size > 1000);
    CHECK_EQ_U(expected[i].html_mode, 0640);
    CHECK_EQ_I(expected[i].demo_r, MCO_OK);
    CHECK(expected[i].compare.hausdorff_pct > 0);
  }
  /* then on four threads at once */
  double t1 = mco_seconds();
  pthread_t threads[THREADS];
  CHECK(pthread_barrier_init(&barrier, NULL, THREADS) == 0);
  for (int t = 0; t < THREADS; ++t)
    if (pthread_create(&threads[t], NULL, thread_main, (void *)(intptr_t)t) != 0)
      fail_now("cannot start a thread");
  for (int t = 0; t < THREADS; ++t) pthread_join(threads[t], NULL);
  pthread_barrier_destroy(&barrier);
  CHECK_EQ_U(umask(027), 027);
  printf("one after the other: %.1f s; %d rounds on %d threads: %.1f s\n", t1 - t0, ROUNDS, THREADS,
         mco_seconds() - t1);
  for (int round = 0; round < ROUNDS; ++round)
    for (int t = 0; t < THREADS; ++t) {
      char what[200];
      snprintf(what, sizeof what, "round %d, thread %d, %s", round, t,
               mesh_names[mesh_of(round, t)]);
      check_same(&got[round][t], &expected[mesh_of(round, t)], what);
      outcome_free(&got[round][t]);
    }
  for (int i = 0; i < MESHES; ++i) outcome_free(&expected[i]);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    printf("usage: test_threads DATA_DIR\n0 passed, 1 failed\n");
    return 1;
  }
  data_dir = argv[1];
  umask(027); /* the files written must be 0640 */
  load_subjects();
  const char *tmp = getenv("TMPDIR");
  snprintf(temp_dir, sizeof temp_dir, "%s/mco-threads-XXXXXX", tmp && *tmp ? tmp : "/tmp");
  if (!mkdtemp(temp_dir)) {
    temp_dir[0] = '\0';
    fail_now("cannot make a temporary folder");
  }
  RUN(test_threads);
  rmdir(temp_dir);
  for (int i = 0; i < MESHES; ++i) {
    mco_mesh_free(&subjects[i].mesh);
    mco_mesh_free(&subjects[i].coarse);
  }
  mco_mesh_free(&demo);
  FINISH();
}
