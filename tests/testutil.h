/* Shared helpers for the cmocka unit tests. */
#ifndef TMFREQ_TESTUTIL_H
#define TMFREQ_TESTUTIL_H

#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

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

#endif
