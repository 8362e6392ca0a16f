/*
 * bench_io: read, clean-up and topology throughput of meshcoarsen beside the
 * same figures for Assimp, measured in one run.
 *
 *   bench_io [--repeat N] [--verbose] [FILE...]
 *
 * Default files: MCO_DATA_DIR/meshes/dragon.ply and
 * MCO_DATA_DIR/meshes/orig/dragon_vrip.ply.gz.
 *
 * How it measures, for each file:
 * - Time: N rounds (default 5), each one meshcoarsen run then one Assimp run,
 *   so that machine noise hits both alike. A meshcoarsen run times, with
 *   CLOCK_MONOTONIC, mco_read, then mco_mesh_stats_compute (the "as read"
 *   statistics of `meshcoarsen info`), then mco_clean_topology with a
 *   topology (weld, drop degenerate and duplicate faces, orient, split
 *   non-manifold vertices, adjacency, components, ordered fans); "read+clean+
 *   topology" is read + clean+topology of the same run (stats excluded). An
 *   Assimp run times Assimp::Importer::ReadFile with the flags
 *   aiProcess_JoinIdenticalVertices | aiProcess_Triangulate (see
 *   assimp_import.cpp), split at the end of parsing. Freeing is not timed
 *   on either side. The median and the best of the N runs are printed, and
 *   throughput as file bytes on disk and as input faces per second of the
 *   median. There is no warm-up round: the first round pays first-touch page
 *   faults on both sides, as a fresh process would; --verbose prints every
 *   run.
 * - Peak memory: each step runs once in a forked child, which resets its
 *   peak RSS to its current RSS (writing 5 to /proc/self/clear_refs), reads
 *   getrusage(RUSAGE_SELF).ru_maxrss (the start), does the step, reads
 *   ru_maxrss again (the peak) and sends both to the parent through a pipe.
 *   "step" = peak - start is the memory of that step alone; the bytes per
 *   input face target uses it. The whole-process peak is printed too. A
 *   forked child's RSS counts the parent's resident pages that it shares
 *   copy-on-write, so all of this runs before any timed run, while the
 *   parent is still small (and has no freed heap to hide allocations).
 * - Assimp cannot read gzip files: for a .gz file it reads a gunzipped
 *   temporary copy (made once, untimed, which favours Assimp).
 *
 * Exit status: 0 whether the targets pass or fail; 1 on an error (a file
 * missing or unreadable, a failed import, a child that died); 2 on bad usage.
 */
#define _GNU_SOURCE
#include "meshcoarsen.h"
#include "mesh/mesh.h"
#include "assimp_import.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <zlib.h>

#ifndef MCO_DATA_DIR
#define MCO_DATA_DIR "build/data"
#endif
#ifndef MCO_BENCH_BUILD_TYPE
#define MCO_BENCH_BUILD_TYPE "unknown"
#endif

#define TARGET_SPEEDUP 5.0
#define TARGET_BYTES_PER_FACE 120.0

/* the timed series of one file */
enum {
  S_OURS_READ,
  S_OURS_STATS,
  S_OURS_CLEAN,
  S_OURS_TOTAL,
  S_ASSIMP_READ,
  S_ASSIMP_POST,
  S_ASSIMP_TOTAL,
  S_COUNT
};

/* the steps measured for peak memory */
enum { M_OURS_READ, M_OURS_STATS, M_OURS_CLEAN, M_ASSIMP, M_COUNT };

typedef struct mem_report {
  int ok;
  int reset; /* the peak could be reset at the child's start */
  long start_kb, peak_kb;
  char error[512];
} mem_report;

typedef struct bench_file {
  const char *path;
  const char *assimp_path; /* path, or the gunzipped temporary copy */
  int gzipped;
  long long bytes, assimp_bytes;
  uint32_t vertices, faces;                         /* as read by meshcoarsen */
  uint32_t clean_vertices, clean_faces, components; /* after clean-up */
  uint64_t assimp_vertices, assimp_faces;
  uint32_t assimp_meshes;
  double *series[S_COUNT];
  mem_report mem[M_COUNT];
} bench_file;

/* ---- temporary files, removed at exit and on SIGINT / SIGTERM ---- */

#define MAX_TEMPS 64
static char g_temps[MAX_TEMPS][4096];
static volatile sig_atomic_t g_temp_count;
static pid_t g_main_pid;

static void remove_temps(void) {
  if (getpid() != g_main_pid) return;
  for (int i = 0; i < g_temp_count; ++i) unlink(g_temps[i]);
  g_temp_count = 0;
}

static void on_signal(int sig) {
  if (getpid() == g_main_pid)
    for (int i = 0; i < g_temp_count; ++i) unlink(g_temps[i]);
  signal(sig, SIG_DFL);
  raise(sig);
}

/* ---- small helpers ---- */

static double now_seconds(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

static const char *base_name(const char *path) {
  const char *slash = strrchr(path, '/');
  return slash ? slash + 1 : path;
}

static int compare_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median_of(const double *values, int n) {
  double *sorted = malloc((size_t)n * sizeof *sorted);
  if (!sorted) return values[0];
  memcpy(sorted, values, (size_t)n * sizeof *sorted);
  qsort(sorted, (size_t)n, sizeof *sorted, compare_double);
  double m = (n % 2) ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  free(sorted);
  return m;
}

static double best_of(const double *values, int n) {
  double b = values[0];
  for (int i = 1; i < n; ++i)
    if (values[i] < b) b = values[i];
  return b;
}

static int write_all(int fd, const void *data, size_t size) {
  const char *p = data;
  while (size) {
    ssize_t w = write(fd, p, size);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return 0;
    p += w;
    size -= (size_t)w;
  }
  return 1;
}

static size_t read_all(int fd, void *data, size_t size) {
  char *p = data;
  size_t done = 0;
  while (done < size) {
    ssize_t r = read(fd, p + done, size - done);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    done += (size_t)r;
  }
  return done;
}

/* Copies the gzip file `path` to a new temporary file with the inner
   extension (dragon.ply.gz -> /tmp/bench_io_XXXXXX.ply), so that Assimp can
   read it. Returns 0 and prints why on failure. */
static int gunzip_to_temp(const char *path, char *temp, size_t temp_size) {
  char inner[4096];
  snprintf(inner, sizeof inner, "%s", base_name(path));
  size_t len = strlen(inner);
  if (len > 3 && strcmp(inner + len - 3, ".gz") == 0) inner[len - 3] = '\0';
  const char *ext = strrchr(inner, '.');
  if (!ext || strlen(ext) > 16) ext = "";
  const char *dir = getenv("TMPDIR");
  if (!dir || !*dir) dir = "/tmp";
  if (snprintf(temp, temp_size, "%s/bench_io_XXXXXX%s", dir, ext) >= (int)temp_size) {
    fprintf(stderr, "bench_io: ERROR: temporary path too long\n");
    return 0;
  }
  int fd = mkstemps(temp, (int)strlen(ext));
  if (fd < 0) {
    fprintf(stderr, "bench_io: ERROR: cannot create %s: %s\n", temp, strerror(errno));
    return 0;
  }
  if (g_temp_count < MAX_TEMPS) {
    snprintf(g_temps[g_temp_count], sizeof g_temps[0], "%s", temp);
    g_temp_count = g_temp_count + 1;
  }
  gzFile in = gzopen(path, "rb");
  if (!in) {
    fprintf(stderr, "bench_io: ERROR: cannot open %s with zlib\n", path);
    close(fd);
    return 0;
  }
  enum { CHUNK = 1 << 20 };
  char *buf = malloc(CHUNK);
  int ok = buf != NULL;
  while (ok) {
    int n = gzread(in, buf, CHUNK);
    if (n < 0) {
      int code;
      fprintf(stderr, "bench_io: ERROR: gunzip of %s failed: %s\n", path, gzerror(in, &code));
      ok = 0;
    } else if (n == 0) {
      break;
    } else if (!write_all(fd, buf, (size_t)n)) {
      fprintf(stderr, "bench_io: ERROR: cannot write %s: %s\n", temp, strerror(errno));
      ok = 0;
    }
  }
  free(buf);
  if (gzclose(in) != Z_OK && ok) {
    fprintf(stderr, "bench_io: ERROR: gunzip of %s failed at its end\n", path);
    ok = 0;
  }
  if (close(fd) != 0 && ok) {
    fprintf(stderr, "bench_io: ERROR: cannot write %s: %s\n", temp, strerror(errno));
    ok = 0;
  }
  return ok;
}

/* ---- one meshcoarsen run ---- */

typedef struct ours_run {
  double read, stats, clean;
  uint32_t vertices, faces, clean_vertices, clean_faces, components;
} ours_run;

/* mco_read, then (optionally) mco_mesh_stats_compute, then (optionally)
   mco_clean_topology with a topology, each timed. Returns 0 and fills
   `error` on failure. */
static int ours_once(const char *path, int do_stats, int do_clean, ours_run *run, char *error,
                     size_t error_size) {
  memset(run, 0, sizeof *run);
  mco_mesh mesh, clean;
  mco_error err;
  mco_mesh_stats stats;
  mco_clean_report report;
  mco_topology topology;
  memset(&mesh, 0, sizeof mesh);
  memset(&clean, 0, sizeof clean);
  memset(&report, 0, sizeof report);
  memset(&topology, 0, sizeof topology);

  double t0 = now_seconds();
  mco_result r = mco_read(path, &mesh, &err);
  double t1 = now_seconds();
  run->read = t1 - t0;
  if (r != MCO_OK) {
    char text[400];
    mco_error_format(&err, text, sizeof text);
    snprintf(error, error_size, "mco_read: %s (%s)", text, mco_result_string(r));
    return 0;
  }
  run->vertices = mesh.vertex_count;
  run->faces = mesh.face_count;
  int ok = 1;
  if (do_stats) {
    t0 = now_seconds();
    r = mco_mesh_stats_compute(&mesh, &stats);
    run->stats = now_seconds() - t0;
    if (r != MCO_OK) {
      snprintf(error, error_size, "mco_mesh_stats_compute: %s", mco_result_string(r));
      ok = 0;
    }
  }
  if (ok && do_clean) {
    t0 = now_seconds();
    r = mco_clean_topology_in_place(&mesh, NULL, &report, &topology); /* as the CLI does */
    clean = mesh;
    memset(&mesh, 0, sizeof mesh);
    run->clean = now_seconds() - t0;
    if (r != MCO_OK) {
      snprintf(error, error_size, "mco_clean_topology_in_place: %s", mco_result_string(r));
      ok = 0;
    } else if (topology.face_count != clean.face_count || !topology.opposite ||
               !topology.fan_offsets || !topology.face_component) {
      snprintf(error, error_size,
               "mco_clean_topology_in_place returned no or an inconsistent topology");
      ok = 0;
    }
    run->clean_vertices = clean.vertex_count;
    run->clean_faces = clean.face_count;
    run->components = topology.component_count;
  }
  mco_topology_free(&topology);
  mco_clean_report_free(&report);
  mco_mesh_free(&clean);
  mco_mesh_free(&mesh);
  return ok;
}

/* ---- peak memory of one step, in a forked child ---- */

/* Resets the peak RSS of this process to its current RSS. 1 on success. */
static int reset_peak_rss(void) {
  int fd = open("/proc/self/clear_refs", O_WRONLY);
  if (fd < 0) return 0;
  int ok = write(fd, "5", 1) == 1;
  close(fd);
  return ok;
}

static long current_rss_kb(void) {
  FILE *f = fopen("/proc/self/statm", "r");
  long size = 0, resident = 0;
  if (!f) return 0;
  if (fscanf(f, "%ld %ld", &size, &resident) != 2) resident = 0;
  fclose(f);
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

static void run_step(int step, const bench_file *f, mem_report *rep) {
  ours_run run;
  bench_assimp_result ar;
  switch (step) {
    case M_OURS_READ:
      rep->ok = ours_once(f->path, 0, 0, &run, rep->error, sizeof rep->error);
      break;
    case M_OURS_STATS:
      rep->ok = ours_once(f->path, 1, 0, &run, rep->error, sizeof rep->error);
      break;
    case M_OURS_CLEAN:
      rep->ok = ours_once(f->path, 0, 1, &run, rep->error, sizeof rep->error);
      break;
    default:
      rep->ok = bench_assimp_import(f->assimp_path, &ar);
      if (!rep->ok) snprintf(rep->error, sizeof rep->error, "Assimp: %s", ar.error);
      break;
  }
}

static int measure_peak(int step, const bench_file *f, mem_report *out) {
  memset(out, 0, sizeof *out);
  int fds[2];
  if (pipe(fds) != 0) {
    fprintf(stderr, "bench_io: ERROR: pipe: %s\n", strerror(errno));
    return 0;
  }
  fflush(stdout);
  fflush(stderr);
  pid_t pid = fork();
  if (pid < 0) {
    fprintf(stderr, "bench_io: ERROR: fork: %s\n", strerror(errno));
    close(fds[0]);
    close(fds[1]);
    return 0;
  }
  if (pid == 0) {
    close(fds[0]);
    mem_report rep;
    memset(&rep, 0, sizeof rep);
    struct rusage ru;
    rep.reset = reset_peak_rss();
    getrusage(RUSAGE_SELF, &ru);
    rep.start_kb = rep.reset ? ru.ru_maxrss : current_rss_kb();
    run_step(step, f, &rep);
    getrusage(RUSAGE_SELF, &ru);
    rep.peak_kb = ru.ru_maxrss;
    _exit(write_all(fds[1], &rep, sizeof rep) ? 0 : 3);
  }
  close(fds[1]);
  size_t got = read_all(fds[0], out, sizeof *out);
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (got != sizeof *out || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (WIFSIGNALED(status))
      fprintf(stderr, "bench_io: ERROR: the measuring child for %s died of signal %d\n", f->path,
              WTERMSIG(status));
    else
      fprintf(stderr, "bench_io: ERROR: the measuring child for %s failed\n", f->path);
    return 0;
  }
  if (!out->ok) {
    fprintf(stderr, "bench_io: ERROR: %s: %s\n", f->path, out->error);
    return 0;
  }
  return 1;
}

/* ---- printing ---- */

static void print_time_row(const char *label, const double *values, int n, double bytes,
                           double faces) {
  double med = median_of(values, n), best = best_of(values, n);
  char mbs[32] = "-", fps[32] = "-";
  if (bytes > 0 && med > 0) snprintf(mbs, sizeof mbs, "%.1f", bytes / med / 1e6);
  if (faces > 0 && med > 0) snprintf(fps, sizeof fps, "%.2f", faces / med / 1e6);
  printf("  %-46s %9.4f %9.4f %9s %9s\n", label, med, best, mbs, fps);
}

static void print_mem_row(const char *label, const mem_report *m, double faces) {
  long step_kb = m->peak_kb - m->start_kb;
  if (step_kb < 0) step_kb = 0;
  printf("  %-46s %9.1f %9.1f %9.1f %9.1f %9.1f\n", label, m->peak_kb / 1024.0,
         m->start_kb / 1024.0, step_kb / 1024.0, step_kb * 1024.0 / faces,
         m->peak_kb * 1024.0 / faces);
}

static double step_bytes_per_face(const mem_report *m, double faces) {
  long step_kb = m->peak_kb - m->start_kb;
  return (step_kb < 0 ? 0 : step_kb) * 1024.0 / faces;
}

static void print_file(const bench_file *f, int n) {
  double faces = f->faces;
  printf("\n== %s ==\n", base_name(f->path));
  printf("  path     %s\n", f->path);
  printf("  input    %.2f MB on disk%s, %u vertices, %u faces\n", f->bytes / 1e6,
         f->gzipped ? " (gzip)" : "", f->vertices, f->faces);
  if (f->gzipped)
    printf(
        "  note     Assimp reads no gzip: it reads a gunzipped copy (%.2f MB), made once,\n"
        "           untimed (in Assimp's favour); its MB/s are of that copy\n",
        f->assimp_bytes / 1e6);
  printf(
      "  result   meshcoarsen clean: %u vertices, %u faces, %u component(s); "
      "Assimp: %llu vertices, %llu faces in %u mesh(es)\n",
      f->clean_vertices, f->clean_faces, f->components, (unsigned long long)f->assimp_vertices,
      (unsigned long long)f->assimp_faces, f->assimp_meshes);
  printf("  runs     %d of each, alternating meshcoarsen / Assimp\n\n", n);

  printf("  %-46s %9s %9s %9s %9s\n", "time", "median s", "best s", "MB/s", "Mfaces/s");
  double b = (double)f->bytes, ab = (double)f->assimp_bytes;
  print_time_row("meshcoarsen read (mco_read)", f->series[S_OURS_READ], n, b, faces);
  print_time_row("meshcoarsen stats as read (mco_mesh_stats)", f->series[S_OURS_STATS], n, 0,
                 faces);
  print_time_row("meshcoarsen clean+topology", f->series[S_OURS_CLEAN], n, 0, faces);
  print_time_row("meshcoarsen read+clean+topology", f->series[S_OURS_TOTAL], n, b, faces);
  print_time_row("Assimp read (ReadFile until file parsed)", f->series[S_ASSIMP_READ], n, ab,
                 faces);
  print_time_row("Assimp JoinIdenticalVertices+Triangulate", f->series[S_ASSIMP_POST], n, 0, faces);
  print_time_row("Assimp ReadFile (read+weld)", f->series[S_ASSIMP_TOTAL], n, ab, faces);

  double r_read = median_of(f->series[S_ASSIMP_READ], n) / median_of(f->series[S_OURS_READ], n);
  double r_read_best = best_of(f->series[S_ASSIMP_READ], n) / best_of(f->series[S_OURS_READ], n);
  double r_total = median_of(f->series[S_ASSIMP_TOTAL], n) / median_of(f->series[S_OURS_TOTAL], n);
  double r_total_best = best_of(f->series[S_ASSIMP_TOTAL], n) / best_of(f->series[S_OURS_TOTAL], n);
  printf("  %-46s %8.2fx %8.2fx\n", "ratio Assimp / ours: read", r_read, r_read_best);
  printf("  %-46s %8.2fx %8.2fx\n", "ratio Assimp / ours: read+weld+topology", r_total,
         r_total_best);

  printf("\n  %-46s %9s %9s %9s %9s %9s\n", "peak memory (one run in a forked child)", "peak MB",
         "start MB", "step MB", "B/f step", "B/f peak");
  print_mem_row("meshcoarsen read", &f->mem[M_OURS_READ], faces);
  print_mem_row("meshcoarsen read+stats", &f->mem[M_OURS_STATS], faces);
  print_mem_row("meshcoarsen read+clean+topology", &f->mem[M_OURS_CLEAN], faces);
  print_mem_row("Assimp ReadFile (read+weld)", &f->mem[M_ASSIMP], faces);
  if (!f->mem[M_OURS_CLEAN].reset)
    printf(
        "  warning: could not reset the peak RSS in the child (/proc/self/clear_refs): the\n"
        "           peaks include what the child inherited\n");
  printf("  (MB = 2^20 bytes; step = peak - start, the step alone; B/f = bytes per input face)\n");
}

static void usage(FILE *out) {
  fprintf(out,
          "usage: bench_io [--repeat N] [--verbose] [FILE...]\n"
          "Times meshcoarsen's read, stats and clean+topology beside Assimp's ReadFile\n"
          "(JoinIdenticalVertices | Triangulate), alternating runs, and measures peak memory\n"
          "in forked children. N runs of each (default 5); --verbose prints every run.\n"
          "Default files: %s/meshes/dragon.ply %s/meshes/orig/dragon_vrip.ply.gz\n",
          MCO_DATA_DIR, MCO_DATA_DIR);
}

int main(int argc, char **argv) {
  int repeat = 5, verbose = 0;
  const char **paths = calloc((size_t)argc + 2, sizeof *paths);
  int count = 0;
  if (!paths) return 1;
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--repeat") == 0 || strcmp(argv[i], "-n") == 0) {
      char *end = NULL;
      long v = i + 1 < argc ? strtol(argv[i + 1], &end, 10) : 0;
      if (i + 1 >= argc || *end || v < 1 || v > 1000) {
        fprintf(stderr, "bench_io: --repeat needs a count from 1 to 1000\n");
        return 2;
      }
      repeat = (int)v;
      ++i;
    } else if (strncmp(argv[i], "--repeat=", 9) == 0) {
      char *end = NULL;
      long v = strtol(argv[i] + 9, &end, 10);
      if (*end || v < 1 || v > 1000) {
        fprintf(stderr, "bench_io: --repeat needs a count from 1 to 1000\n");
        return 2;
      }
      repeat = (int)v;
    } else if (strcmp(argv[i], "--verbose") == 0 || strcmp(argv[i], "-v") == 0) {
      verbose = 1;
    } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (argv[i][0] == '-' && argv[i][1]) {
      fprintf(stderr, "bench_io: unknown option %s\n", argv[i]);
      usage(stderr);
      return 2;
    } else {
      paths[count++] = argv[i];
    }
  }
  int defaults = count == 0;
  if (defaults) {
    paths[count++] = MCO_DATA_DIR "/meshes/dragon.ply";
    paths[count++] = MCO_DATA_DIR "/meshes/orig/dragon_vrip.ply.gz";
  }

  /* every file must be there before anything is measured */
  int missing = 0;
  for (int i = 0; i < count; ++i) {
    struct stat st;
    const char *why = NULL;
    if (stat(paths[i], &st) != 0)
      why = strerror(errno);
    else if (!S_ISREG(st.st_mode))
      why = "not a regular file";
    else if (access(paths[i], R_OK) != 0)
      why = strerror(errno);
    if (why) {
      fprintf(stderr, "bench_io: ERROR: *** mesh file missing or unreadable: %s (%s) ***\n",
              paths[i], why);
      missing = 1;
    }
  }
  if (missing) {
    fprintf(stderr, "bench_io: ERROR: nothing measured\n");
    if (defaults)
      fprintf(stderr, "bench_io: (the default files come from MCO_DATA_DIR=%s)\n", MCO_DATA_DIR);
    return 1;
  }

  g_main_pid = getpid();
  atexit(remove_temps);
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);

  bench_file *files = calloc((size_t)count, sizeof *files);
  char(*temps)[4096] = calloc((size_t)count, sizeof *temps);
  if (!files || !temps) return 1;
  for (int i = 0; i < count; ++i) {
    bench_file *f = &files[i];
    struct stat st;
    f->path = paths[i];
    stat(f->path, &st);
    f->bytes = (long long)st.st_size;
    mco_format_from_path(f->path, &f->gzipped);
    f->assimp_path = f->path;
    f->assimp_bytes = f->bytes;
    if (f->gzipped) {
      if (!gunzip_to_temp(f->path, temps[i], sizeof temps[i])) return 1;
      f->assimp_path = temps[i];
      if (stat(f->assimp_path, &st) == 0) f->assimp_bytes = (long long)st.st_size;
    }
    for (int s = 0; s < S_COUNT; ++s) {
      f->series[s] = calloc((size_t)repeat, sizeof(double));
      if (!f->series[s]) return 1;
    }
  }

  double load[3] = {0, 0, 0};
  int have_load = getloadavg(load, 3) == 3;
  printf("bench_io: meshcoarsen %s (%s build) vs Assimp %s; %d runs of each per file\n",
         mco_version(), MCO_BENCH_BUILD_TYPE, bench_assimp_version(), repeat);
  if (have_load)
    printf("bench_io: load average at start %.2f %.2f %.2f on %ld CPUs\n", load[0], load[1],
           load[2], sysconf(_SC_NPROCESSORS_ONLN));
  fflush(stdout);

  /* peak memory first, while this process is small: a forked child counts the
     parent's resident pages in its own RSS, and would reuse its freed heap */
  for (int i = 0; i < count; ++i)
    for (int m = 0; m < M_COUNT; ++m)
      if (!measure_peak(m, &files[i], &files[i].mem[m])) return 1;

  for (int i = 0; i < count; ++i) {
    bench_file *f = &files[i];
    for (int r = 0; r < repeat; ++r) {
      ours_run run;
      char error[1024];
      if (!ours_once(f->path, 1, 1, &run, error, sizeof error)) {
        fprintf(stderr, "bench_io: ERROR: %s: %s\n", f->path, error);
        return 1;
      }
      f->series[S_OURS_READ][r] = run.read;
      f->series[S_OURS_STATS][r] = run.stats;
      f->series[S_OURS_CLEAN][r] = run.clean;
      f->series[S_OURS_TOTAL][r] = run.read + run.clean;
      f->vertices = run.vertices;
      f->faces = run.faces;
      f->clean_vertices = run.clean_vertices;
      f->clean_faces = run.clean_faces;
      f->components = run.components;

      bench_assimp_result ar;
      if (!bench_assimp_import(f->assimp_path, &ar)) {
        fprintf(stderr, "bench_io: ERROR: Assimp could not read %s: %s\n", f->assimp_path,
                ar.error);
        return 1;
      }
      f->series[S_ASSIMP_READ][r] = ar.read_seconds;
      f->series[S_ASSIMP_POST][r] = ar.total_seconds - ar.read_seconds;
      f->series[S_ASSIMP_TOTAL][r] = ar.total_seconds;
      f->assimp_vertices = ar.vertices;
      f->assimp_faces = ar.faces;
      f->assimp_meshes = ar.meshes;
      if (verbose)
        printf(
            "bench_io: %s run %d: ours read %.4f stats %.4f clean+topology %.4f; "
            "Assimp read %.4f ReadFile %.4f\n",
            base_name(f->path), r + 1, run.read, run.stats, run.clean, ar.read_seconds,
            ar.total_seconds);
    }
    if (f->faces == 0) {
      fprintf(stderr, "bench_io: ERROR: %s has no faces\n", f->path);
      return 1;
    }
    print_file(f, repeat);
    fflush(stdout);
  }

  if (getloadavg(load, 3) == 3)
    printf("\nbench_io: load average at end %.2f %.2f %.2f\n", load[0], load[1], load[2]);
  printf("\n== targets (medians; memory: the read+clean+topology step alone) ==\n");
  for (int i = 0; i < count; ++i) {
    const bench_file *f = &files[i];
    double ratio =
        median_of(f->series[S_ASSIMP_TOTAL], repeat) / median_of(f->series[S_OURS_TOTAL], repeat);
    double bpf = step_bytes_per_face(&f->mem[M_OURS_CLEAN], f->faces);
    int gzipped = 0;
    mco_format_from_path(f->path, &gzipped);
    if (gzipped) /* the targets are for the binary PLY; this one is reported */
      printf("%s: read+weld+topology %.2fx faster than Assimp on the gunzipped copy (no target)\n",
             base_name(f->path), ratio);
    else
      printf("%s: target: read+weld+topology >= %gx faster than Assimp: %s (ratio %.2f)\n",
             base_name(f->path), TARGET_SPEEDUP, ratio >= TARGET_SPEEDUP ? "PASS" : "FAIL", ratio);
    printf("%s: target: peak < %g bytes/face: %s (%.1f bytes/face)\n", base_name(f->path),
           TARGET_BYTES_PER_FACE, bpf < TARGET_BYTES_PER_FACE ? "PASS" : "FAIL", bpf);
  }

  for (int i = 0; i < count; ++i)
    for (int s = 0; s < S_COUNT; ++s) free(files[i].series[s]);
  free(files);
  free(temps);
  free(paths);
  return 0;
}
