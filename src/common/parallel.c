/*
 * Threads: the number of threads for a request, a parallel loop that runs
 * one function over a fixed number of parts (the calling thread takes part
 * 0), each part's result independent of the others' timing, and a loop over
 * contiguous ranges of items built on it.
 */
#include "common/common.h"

#include <pthread.h>
#include <unistd.h>

typedef struct parallel_task {
  void (*fn)(void *ctx, int part, int parts);
  void *ctx;
  int part, parts;
} parallel_task;

static void *parallel_main(void *arg) {
  parallel_task *t = (parallel_task *)arg;
  t->fn(t->ctx, t->part, t->parts);
  return NULL;
}

void mco_parallel(int parts, void (*fn)(void *ctx, int part, int parts), void *ctx) {
  if (parts > MCO_MAX_THREADS) parts = MCO_MAX_THREADS;
  if (parts <= 1) {
    fn(ctx, 0, 1);
    return;
  }
  pthread_t threads[MCO_MAX_THREADS];
  parallel_task tasks[MCO_MAX_THREADS];
  int started[MCO_MAX_THREADS];
  for (int i = 0; i < parts; ++i) {
    tasks[i].fn = fn, tasks[i].ctx = ctx, tasks[i].part = i, tasks[i].parts = parts;
    started[i] = i > 0 && pthread_create(&threads[i], NULL, parallel_main, &tasks[i]) == 0;
  }
  for (int i = 0; i < parts; ++i)
    if (!started[i]) fn(ctx, i, parts); /* this thread's part, or one no thread could take */
  for (int i = 1; i < parts; ++i)
    if (started[i]) pthread_join(threads[i], NULL);
}

int mco_thread_count(int requested) {
  if (requested > 0) return requested > MCO_MAX_THREADS ? MCO_MAX_THREADS : requested;
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n < 1 ? 1 : n > MCO_DEFAULT_THREADS_CAP ? MCO_DEFAULT_THREADS_CAP : (int)n;
}

int mco_parallel_parts(int threads, uint32_t count, uint32_t grain) {
  uint32_t most = grain ? count / grain : count;
  int parts = mco_thread_count(threads);
  if ((uint32_t)parts > most) parts = most ? (int)most : 1;
  return parts;
}

uint32_t mco_part_start(uint32_t count, int part, int parts) {
  return (uint32_t)((uint64_t)count * (uint64_t)part / (uint64_t)parts);
}

typedef struct range_task {
  void (*fn)(void *ctx, uint32_t begin, uint32_t end);
  void *ctx;
  uint32_t count;
} range_task;

static void range_part(void *ctx, int part, int parts) {
  const range_task *t = (const range_task *)ctx;
  uint32_t begin = mco_part_start(t->count, part, parts),
           end = mco_part_start(t->count, part + 1, parts);
  if (begin < end) t->fn(t->ctx, begin, end);
}

void mco_parallel_for(int threads, uint32_t count, uint32_t grain,
                      void (*fn)(void *ctx, uint32_t begin, uint32_t end), void *ctx) {
  range_task t = {fn, ctx, count};
  mco_parallel(mco_parallel_parts(threads, count, grain), range_part, &t);
}
