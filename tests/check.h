/*
 * A minimal test harness shared by the C test programs: CHECK counts a
 * failure (with file and line) without stopping; each test is a static
 * function run by RUN; the runner ends with the line "N passed, M failed"
 * and a non-zero exit status when anything failed. Every test program
 * links fixtures.c, which holds the counters.
 */
#ifndef MCO_TESTS_CHECK_H
#define MCO_TESTS_CHECK_H

#include <stdio.h>
#include <stdlib.h>

/* The counters, in fixtures.c (so that the shared checks count too). */
extern int check_failures_in_test, tests_passed, tests_failed;

#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      ++check_failures_in_test;                                                \
    }                                                                          \
  } while (0)

#define CHECK_EQ_U(a, b)                                                                        \
  do {                                                                                          \
    unsigned long long check_a_ = (unsigned long long)(a), check_b_ = (unsigned long long)(b);  \
    if (check_a_ != check_b_) {                                                                 \
      fprintf(stderr, "%s:%d: check failed: %s == %s (%llu != %llu)\n", __FILE__, __LINE__, #a, \
              #b, check_a_, check_b_);                                                          \
      ++check_failures_in_test;                                                                 \
    }                                                                                           \
  } while (0)

#define CHECK_EQ_I(a, b)                                                                        \
  do {                                                                                          \
    long long check_a_ = (long long)(a), check_b_ = (long long)(b);                             \
    if (check_a_ != check_b_) {                                                                 \
      fprintf(stderr, "%s:%d: check failed: %s == %s (%lld != %lld)\n", __FILE__, __LINE__, #a, \
              #b, check_a_, check_b_);                                                          \
      ++check_failures_in_test;                                                                 \
    }                                                                                           \
  } while (0)

#define RUN(test)                          \
  do {                                     \
    check_failures_in_test = 0;            \
    test();                                \
    if (check_failures_in_test) {          \
      ++tests_failed;                      \
      fprintf(stderr, "FAIL %s\n", #test); \
    } else {                               \
      ++tests_passed;                      \
      printf("ok %s\n", #test);            \
    }                                      \
  } while (0)

#define FINISH()                                                  \
  do {                                                            \
    printf("%d passed, %d failed\n", tests_passed, tests_failed); \
    return tests_failed ? 1 : 0;                                  \
  } while (0)

#endif
