/* tmfreq: status codes and the caller-owned diagnostic.
 *
 * Every fallible function returns a tf_status and, on failure, fills a
 * caller-owned tf_diag (no global "last error").  Only case.c knows file
 * names and lines; kernels leave `line` at 0 and only write `msg`.
 * Only cli.c prints and turns a status into an exit code:
 *   TF_ERR_USAGE -> 1, TF_ERR_CASE -> 2, TF_ERR_NUMERIC and TF_ERR_LIMIT
 *   -> 3, TF_ERR_NOMEM and TF_ERR_INTERNAL -> 4, TF_ERR_BUCKLED -> 5.
 */
#ifndef TMFREQ_STATUS_H
#define TMFREQ_STATUS_H

#include <stddef.h>

typedef enum {
    TF_OK = 0,
    TF_ERR_USAGE,   /* bad command line or request (exit 1)                 */
    TF_ERR_CASE,    /* bad case file or unreachable configuration (exit 2)  */
    TF_ERR_NUMERIC, /* no convergence, numerical failure (exit 3)           */
    TF_ERR_NOMEM,   /* allocation failed (exit 4)                           */
    TF_ERR_INTERNAL, /* a bug of ours: bad argument to a kernel (exit 4)    */
    TF_ERR_BUCKLED, /* the configuration buckles under its preload: a
                       physical result, not a failure (exit 5)              */
    TF_ERR_LIMIT    /* a run's work limit was reached before it finished
                       (tmfreq/limits.h TF_LIMIT_WORK; exit 3)              */
} tf_status;

#define TF_DIAG_MSG 512


typedef struct {
    long line;             /* 1-based line of the offending record, 0 = whole file
                              or no line (the CLI then prints line 1)             */
    char msg[TF_DIAG_MSG]; /* human readable, no trailing newline, no file name     */
} tf_diag;

/* Fill d (if not NULL) with printf-style text; returns st so callers can write
 * `return tf_diag_set(d, TF_ERR_CASE, line, "...", ...)`. */
tf_status tf_diag_set(tf_diag *d, tf_status st, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* Name of a status, for messages ("numerical failure", ...). */
const char *tf_status_name(tf_status st);

#endif
