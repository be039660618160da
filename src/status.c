#include "tmfreq/status.h"

#include <stdarg.h>
#include <stdio.h>

tf_status tf_diag_set(tf_diag *d, tf_status st, long line, const char *fmt, ...)
{
    if (d) {
        va_list ap;
        d->line = line;
        va_start(ap, fmt);
        vsnprintf(d->msg, sizeof d->msg, fmt, ap);
        va_end(ap);
    }
    return st;
}

const char *tf_status_name(tf_status st)
{
    switch (st) {
    case TF_OK: return "ok";
    case TF_ERR_USAGE: return "usage error";
    case TF_ERR_CASE: return "bad case";
    case TF_ERR_NUMERIC: return "numerical failure";
    case TF_ERR_NOMEM: return "out of memory";
    case TF_ERR_INTERNAL: return "internal error";
    case TF_ERR_BUCKLED: return "buckled under its preload";
    case TF_ERR_LIMIT: return "work limit reached";
    }
    return "unknown status";
}
