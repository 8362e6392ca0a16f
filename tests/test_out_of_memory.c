/*
 * Out of memory (common/alloc.c's failure on request): every allocation of a
 * coarsening made to fail in turn gives MCO_ERROR_OUT_OF_MEMORY, or, where
 * the failure costs nothing, the same bytes, and never a crash or a leak.
 */
#include "check.h"
#include "fixtures.h"

#include <stdio.h>
#include <string.h>

static const char *data_dir;

/* Out of memory at any allocation: MCO_ERROR_OUT_OF_MEMORY, no output, and
   nothing leaked (LeakSanitizer says so in the sanitizer build). The k-th
   allocation of a run fails, for every k up to the run's count; where a
   failure costs nothing (a shrinking reallocation kept at its old size) the
   run succeeds with the same bytes as without it, else it must report
   the lack of memory. */
static void out_of_memory_mesh(const char *name, mco_mesh *given, uint32_t n, double min_handle,
                               int keep_face_vertex) {
  mco_mesh m = *given;
  mco_coarsen_options o;
  memset(&o, 0, sizeof o);
  o.n = n;
  o.min_handle = min_handle;
  o.keep_face_vertex = keep_face_vertex;
  o.clean.threads = 1;
  mco_mesh base, out;
  mco_coarsen_report rep;
  mco_alloc_failure_after(0);
  CHECK(mco_coarsen(&m, &o, &base, &rep) == MCO_OK);
  uint64_t total = mco_alloc_count();
  mco_coarsen_report_free(&rep);
  uint64_t wrong = 0, harmless = 0;
  for (uint64_t k = 1; k <= total; ++k) {
    mco_alloc_failure_after(k);
    mco_result r = mco_coarsen(&m, &o, &out, &rep);
    int ok = r == MCO_ERROR_OUT_OF_MEMORY && !out.positions && !out.indices;
    if (r == MCO_OK) {
      ok = same_mesh(&out, &base);
      harmless += ok;
      mco_mesh_free(&out);
    }
    if (!ok && !wrong)
      fprintf(stderr, "%s: allocation %llu of %llu failed: %s\n", name, (unsigned long long)k,
              (unsigned long long)total, mco_result_string(r));
    wrong += !ok;
    mco_coarsen_report_free(&rep);
  }
  mco_alloc_failure_after(0);
  printf(
      "  %s at %u: %llu allocations failed in turn: %llu out of memory, %llu harmless, "
      "%llu wrong\n",
      name, n, (unsigned long long)total, (unsigned long long)(total - harmless - wrong),
      (unsigned long long)harmless, (unsigned long long)wrong);
  CHECK_EQ_U(wrong, 0);
  CHECK(harmless < total / 4);
  mco_mesh_free(&base);
}

static void out_of_memory_case(const char *name, uint32_t n, double min_handle,
                               int keep_face_vertex) {
  mco_mesh m;
  if (!read_data_mesh(data_dir, name, &m)) return;
  out_of_memory_mesh(name, &m, n, min_handle, keep_face_vertex);
  mco_mesh_free(&m);
}

static void test_out_of_memory(void) {
  out_of_memory_case("eight", 30, -1, 0);         /* splits and collapses, every handle kept */
  out_of_memory_case("eight", 6, 0, 0);           /* handles cut before clustering */
  out_of_memory_case("rotor", 8, 0, 0);           /* a handle cut on the coarse mesh */
  out_of_memory_case("suzanne_lowpoly", 3, 0, 0); /* components dropped, the last one opened */
  /* the map of faces too: through cuts, and a repeated face */
  out_of_memory_case("eight", 6, 0, 1);
  out_of_memory_case("suzanne_lowpoly", 3, 0, 1);
  mco_mesh m;
  make_torus_tube(1, 0.08, 30, 6, &m); /* a ring cut out before clustering */
  out_of_memory_mesh("thin torus", &m, 8, 3, 1);
  mco_mesh_free(&m);
}

/* mco_write_memory out of memory at its first buffer and at each time it
   grows: MCO_ERROR_OUT_OF_MEMORY and no bytes (nothing leaked), else the
   same bytes */
static void test_write_memory_out_of_memory(void) {
  mco_mesh m;
  make_torus_tube(2, 1, 200, 100, &m); /* about 1.4 MB of OBJ: eight doublings */
  mco_write_options obj = {MCO_FORMAT_OBJ, 0, 0, NULL};
  void *base = NULL, *data = NULL;
  size_t base_size = 0, size = 0;
  mco_error e;
  mco_alloc_failure_after(0);
  CHECK(mco_write_memory(&m, &obj, &base, &base_size, &e) == MCO_OK);
  uint64_t total = mco_alloc_count(), wrong = 0;
  CHECK(total >= 5);
  for (uint64_t k = 1; k <= total; ++k) {
    mco_alloc_failure_after(k);
    mco_result r = mco_write_memory(&m, &obj, &data, &size, &e);
    mco_alloc_failure_after(0);
    if (r == MCO_OK)
      wrong += size != base_size || memcmp(data, base, size) != 0;
    else
      wrong += r != MCO_ERROR_OUT_OF_MEMORY || data || size;
    mco_free(data);
    data = NULL;
  }
  printf("  mco_write_memory: %llu allocations failed in turn, %llu wrong\n",
         (unsigned long long)total, (unsigned long long)wrong);
  CHECK_EQ_U(wrong, 0);
  mco_free(base);
  mco_mesh_free(&m);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    printf("usage: test_out_of_memory DATA_DIR\n0 passed, 1 failed\n");
    return 1;
  }
  data_dir = argv[1];
  RUN(test_write_memory_out_of_memory);
  RUN(test_out_of_memory);
  FINISH();
}
