/* A minimal assertion harness for the test programs: failed checks are
 * printed with their location (the first 50) and the program exits non-zero
 * at the end. */
#ifndef ROLLCD_TESTS_CHECK_H
#define ROLLCD_TESTS_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* The one Python interpreter (scripts/python.sh), which CMake hands the
 * tests as ROLLCD_PYTHON; "python3" on PATH when a test runs outside ctest. */
static inline const char *check_python(void) {
    const char *python = getenv("ROLLCD_PYTHON");
    return python && *python ? python : "python3";
}

static int check_failures = 0;
static int check_count = 0;

#define CHECK(cond)                                                              \
    do {                                                                         \
        check_count++;                                                           \
        if (!(cond)) {                                                           \
            if (check_failures++ < 50)                                           \
                fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                        \
    } while (0)

/* |a - b| <= tol * max(|b|, floor) */
#define CHECK_REL(a, b, tol, floor_)                                             \
    do {                                                                         \
        double check_a_ = (a), check_b_ = (b);                                   \
        double check_scale_ = fmax(fabs(check_b_), (floor_));                    \
        check_count++;                                                           \
        if (!(fabs(check_a_ - check_b_) <= (tol) * check_scale_)) {              \
            if (check_failures++ < 50)                                           \
                fprintf(stderr, "%s:%d: CHECK_REL failed: %s = %.17g, %s = %.17g (tol %g)\n", \
                    __FILE__, __LINE__, #a, check_a_, #b, check_b_, (double)(tol)); \
        }                                                                        \
    } while (0)

#define CHECK_OK(expr)                                                           \
    do {                                                                         \
        int check_status_ = (int)(expr);                                         \
        check_count++;                                                           \
        if (check_status_ != 0) {                                                \
            if (check_failures++ < 50)                                           \
                fprintf(stderr, "%s:%d: %s returned %d\n", __FILE__, __LINE__, #expr, check_status_); \
        }                                                                        \
    } while (0)

static inline int check_report(const char *name) {
    printf("%s: %d checks, %d failed\n", name, check_count, check_failures);
    return check_failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

#endif
