/*
 * The monotonic clock every seconds figure of the reports is read from.
 */
#define _POSIX_C_SOURCE 200809L
#include "common/common.h"

#include <time.h>

double mco_seconds(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
