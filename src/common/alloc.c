/*
 * Checked allocation: every size overflow-checked, large arrays marked for
 * transparent huge pages, an allocation made to fail on request (the
 * out-of-memory tests); the growable arrays; the public mesh's arrays; the
 * process's allocator tuned for the pipeline (mco_tune_allocator).
 */
#define _GNU_SOURCE
#include "common/common.h"

#include <malloc.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

/* Large arrays ask for transparent huge pages: on virtual machines the first
   touch of each 4 KiB page costs microseconds, and the pipeline's arrays are
   touched once, in order. Only a hint: nothing depends on it. */
static void advise_huge(void *p, size_t bytes) {
#ifdef MADV_HUGEPAGE
  const size_t huge = (size_t)2 << 20;
  if (!p || bytes < huge) return;
  uintptr_t begin = ((uintptr_t)p + huge - 1) & ~(uintptr_t)(huge - 1);
  uintptr_t end = ((uintptr_t)p + bytes) & ~(uintptr_t)(huge - 1);
  if (end > begin) (void)madvise((void *)begin, end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

/* Allocations counted, and the k-th from the start made to fail (tests). */
static uint64_t allocations_made = 0, allocation_to_fail = 0;

void mco_alloc_failure_after(uint64_t k) {
  __atomic_store_n(&allocations_made, 0, __ATOMIC_SEQ_CST);
  __atomic_store_n(&allocation_to_fail, k, __ATOMIC_SEQ_CST);
}

uint64_t mco_alloc_count(void) { return __atomic_load_n(&allocations_made, __ATOMIC_SEQ_CST); }

static int allocation_fails(void) {
  uint64_t made = __atomic_add_fetch(&allocations_made, 1, __ATOMIC_SEQ_CST);
  return made == __atomic_load_n(&allocation_to_fail, __ATOMIC_SEQ_CST);
}

void *mco_alloc_array(size_t count, size_t size) {
  if (allocation_fails()) return NULL;
  if (size && count > SIZE_MAX / size) return NULL;
  size_t bytes = count * size;
  const size_t huge = (size_t)2 << 20;
  if (bytes >= huge) {
    /* start on a huge-page boundary, so that every whole 2 MiB of the array
       can be one huge page (no padding: the tail keeps small pages) */
    void *p = NULL;
    if (posix_memalign(&p, huge, bytes) != 0) return NULL;
    advise_huge(p, bytes);
    return p;
  }
  return malloc(bytes ? bytes : 1);
}

void *mco_calloc_array(size_t count, size_t size) {
  void *p = mco_alloc_array(count, size);
  if (p) memset(p, 0, count * size);
  return p;
}

void *mco_realloc_array(void *p, size_t count, size_t size) {
  if (!p) return mco_alloc_array(count, size); /* a first reservation: huge-page aligned too */
  if (allocation_fails()) return NULL;
  if (size && count > SIZE_MAX / size) return NULL;
  size_t bytes = count * size;
  void *q = realloc(p, bytes ? bytes : 1);
  advise_huge(q, bytes);
  return q;
}

void mco_free(void *pointer) { free(pointer); }

#define MCO_VEC_IMPL(NAME, TYPE)                                             \
  int NAME##_reserve(NAME *v, size_t capacity) {                             \
    if (capacity <= v->capacity) return 1;                                   \
    TYPE *data = (TYPE *)mco_realloc_array(v->data, capacity, sizeof(TYPE)); \
    if (!data) return 0;                                                     \
    v->data = data;                                                          \
    v->capacity = capacity;                                                  \
    return 1;                                                                \
  }                                                                          \
  int NAME##_grow(NAME *v, size_t extra) {                                   \
    if (v->size + extra <= v->capacity) return 1;                            \
    size_t want = v->capacity < 1024 ? 1024 : v->capacity + v->capacity / 2; \
    if (want < v->size + extra) want = v->size + extra;                      \
    return NAME##_reserve(v, want);                                          \
  }
MCO_VEC_IMPL(mco_vec_u32, uint32_t)
MCO_VEC_IMPL(mco_vec_f64, double)

/* ---- meshes ---- */

mco_result mco_mesh_alloc(mco_mesh *mesh, uint32_t vertex_count, uint32_t face_count) {
  if (!mesh) return MCO_ERROR_INVALID_ARGUMENT;
  memset(mesh, 0, sizeof *mesh);
  if (vertex_count > MCO_MAX_ELEMENTS || face_count > MCO_MAX_ELEMENTS) return MCO_ERROR_TOO_LARGE;
  mesh->positions = (double *)mco_alloc_array((size_t)vertex_count * 3, sizeof(double));
  mesh->indices = (uint32_t *)mco_alloc_array((size_t)face_count * 3, sizeof(uint32_t));
  if (!mesh->positions || !mesh->indices) {
    mco_mesh_free(mesh);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  mesh->vertex_count = vertex_count;
  mesh->face_count = face_count;
  return MCO_OK;
}

void mco_mesh_free(mco_mesh *mesh) {
  if (!mesh) return;
  free(mesh->positions);
  free(mesh->indices);
  memset(mesh, 0, sizeof *mesh);
}

/* Big blocks from the heap, not mmap, and free memory kept: the pipeline
   frees and allocates arrays of the same sizes stage after stage. */
int mco_tune_allocator(void) {
#if defined(__GLIBC__) && defined(M_MMAP_THRESHOLD) && defined(M_TRIM_THRESHOLD)
  int tuned = mallopt(M_MMAP_THRESHOLD, 4 * 1024 * 1024);
  tuned = mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024) && tuned;
  return tuned ? 1 : 0;
#else
  return 0;
#endif
}
