/* Shared helpers and fixtures of the cmocka unit tests: one closeness
 * assertion, the long double skip, the paths of the source tree's files, and
 * reading a case that must be valid. */
#ifndef TMFREQ_TESTUTIL_H
#define TMFREQ_TESTUTIL_H

#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tmfreq/case.h"
#include "const.h" /* TF_PI */
#include "tmfreq/solver.h"

/* The top of the source tree, so that a test finds cases/ and tests/ from
 * any working directory (the Makefile defines it; "." otherwise). */
#ifndef TF_SOURCE_DIR
#define TF_SOURCE_DIR "."
#endif
/* TF_SRC("cases/fourbar.csv"): a file of the source tree (a string literal). */
#define TF_SRC(rel) TF_SOURCE_DIR "/" rel

/* The four-bar of docs/case-format.md ("A four-bar") and cases/fourbar.csv,
 * without that file's comments. */
#define TF_TEST_FOURBAR                                                                            \
    "title, Four-bar linkage (steel crank, coupler, rocker)\n"                                     \
    "material, steel, 2.06e11, 7800\n"                                                             \
    "section, rod, 1.0e-4, 8.33e-10\n"                                                             \
    "joint, O2, 0.0, 0.0\n"                                                                        \
    "joint, A, 0.05, 0.0, 0.02\n"                                                                  \
    "joint, B, 0.26, 0.10, 0.02\n"                                                                 \
    "joint, O4, 0.25, 0.0\n"                                                                       \
    "ground, O2, O4\n"                                                                             \
    "link, crank, O2, A, steel, rod, fixed, pin\n"                                                 \
    "link, coupler, A, B, steel, rod\n"                                                            \
    "link, rocker, B, O4, steel, rod\n"                                                            \
    "drive, crank, O2\n"                                                                           \
    "modes, 5\n"                                                                                   \
    "sweep, 0, 360, 5\n"

/* |actual - expected| <= atol + rtol*|expected|, else fail with both values. */
#define assert_close(actual, expected, rtol, atol) \
    tf_assert_close_((actual), (expected), (rtol), (atol), #actual, __FILE__, __LINE__)

/* 1 when long double arithmetic is wider than double here (not under
 * valgrind, which computes x87 long doubles in double precision). */
static inline int tf_long_double_is_wider(void)
{
    volatile long double one = 1.0L, x = one + LDBL_EPSILON;
    return LDBL_MANT_DIG > DBL_MANT_DIG && x != one;
}

/* Skip the running cmocka test where long double is no wider than double. */
#define TF_SKIP_UNLESS_WIDE_LONG_DOUBLE()                                                   \
    do {                                                                                   \
        if (!tf_long_double_is_wider()) {                                                  \
            print_message("long double arithmetic is not wider than double here: skipped\n"); \
            skip();                                                                        \
        }                                                                                  \
    } while (0)

static inline void tf_assert_close_(double a, double e, double rtol, double atol,
                                    const char *what, const char *file, int line)
{
    if (!(fabs(a - e) <= atol + rtol * fabs(e))) {
        fail_msg("%s:%d: %s = %.17g, expected %.17g (rel diff %.3g, rtol %.3g, atol %.3g)",
                 file, line, what, a, e, e != 0 ? fabs(a - e) / fabs(e) : fabs(a - e), rtol, atol);
    }
}

/* The model of a case text that must be valid (the test fails otherwise);
 * the caller frees it with tf_model_free. */
/* A position solver that must be created (fails the test otherwise). */
static inline tf_kin *tf_test_kin(const tf_model *m)
{
    tf_kin *k = NULL;
    tf_diag d = { 0, "" };
    if (tf_kin_alloc(m, &k, &d) != TF_OK)
        fail_msg("tf_kin_alloc: %s", d.msg);
    return k;
}

/* A solver that must be created (fails the test otherwise). */
static inline tf_solver *tf_test_solver(const tf_model *m, const tf_solver_opts *o)
{
    tf_solver *s = NULL;
    tf_diag d = { 0, "" };
    if (tf_solver_alloc(m, o, &s, &d) != TF_OK)
        fail_msg("tf_solver_alloc: %s", d.msg);
    return s;
}

static inline tf_model *tf_test_read_string(const char *text)
{
    tf_model *m = NULL;
    tf_diag d;
    memset(&d, 0, sizeof d);
    if (tf_case_read_string(text, &m, &d) != TF_OK)
        fail_msg("unexpected error at line %ld: %s", d.line, d.msg);
    assert_non_null(m);
    return m;
}

/* The case text of a straight cantilever of n welded links of length
 * L / n along x (joints J0 .. Jn, J0 ground; links l0 .. l(n-1), `steel`,
 * `bar`, fixed, fixed) after the lines head, which define that material
 * and section.  The caller frees it. */
static inline char *tf_test_welded_chain(size_t n, double L, const char *head)
{
    size_t cap = strlen(head) + 100 + 120 * (2 * n + 2), p = 0;
    char *buf = malloc(cap);
    assert_non_null(buf);
    p += (size_t)snprintf(buf + p, cap - p, "%s", head);
    for (size_t k = 0; k <= n; k++)
        p += (size_t)snprintf(buf + p, cap - p, "joint, J%zu, %.17g, 0\n", k, L * (double)k / (double)n);
    p += (size_t)snprintf(buf + p, cap - p, "ground, J0\n");
    for (size_t k = 0; k < n; k++)
        p += (size_t)snprintf(buf + p, cap - p, "link, l%zu, J%zu, J%zu, steel, bar, fixed, fixed\n", k, k, k + 1);
    assert_true(p < cap);
    return buf;
}

/* The model of a case file that must be valid (a path, e.g. TF_SRC(...)). */
static inline tf_model *tf_test_read_path(const char *path)
{
    tf_model *m = NULL;
    tf_diag d;
    memset(&d, 0, sizeof d);
    if (tf_case_read_path(path, &m, &d) != TF_OK) fail_msg("%s:%ld: %s", path, d.line, d.msg);
    assert_non_null(m);
    return m;
}

#endif
