/* tmfreq: sparse symmetric indefinite factorisation by MUMPS (see sparse.h;
 * the one file that includes dmumps_c.h). */
#include "sparse.h"

#include <limits.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <dmumps_c.h>

#define ICNTL(I) icntl[(I) - 1]
#define INFOG(I) infog[(I) - 1]
#define RINFOG(I) rinfog[(I) - 1]

_Static_assert(sizeof(MUMPS_INT) == sizeof(int), "MUMPS_INT is an int (the 32-bit integer build)");

/* Every call of MUMPS, one thread at a time: its sequential build is not
 * safe for instances used by concurrent threads (a threaded sweep crashed
 * in it).  OpenMP is how the project runs threads. */
static void call_mumps(DMUMPS_STRUC_C *id)
{
#pragma omp critical(tf_mumps)
    dmumps_c(id);
}

struct tf_sp {
    DMUMPS_STRUC_C id;
    int *irn, *jcn;     /* the pattern analysed (1-based), room for cap */
    size_t n, nnz, cap;
    int analysed;       /* the pattern is MUMPS's current analysis       */
    int factored;       /* the last factorisation succeeded, non-singular */
};

/* MUMPS quiet: no error, diagnostic, global or statistics output. */
static void quiet(DMUMPS_STRUC_C *id)
{
    id->ICNTL(1) = -1;
    id->ICNTL(2) = -1;
    id->ICNTL(3) = -1;
    id->ICNTL(4) = 0;
}

tf_status tf_sp_alloc(tf_sp **out)
{
    *out = NULL;
    tf_sp *s = calloc(1, sizeof *s);
    if (!s) return TF_ERR_NOMEM;
    s->id.comm_fortran = -987654; /* MUMPS's USE_COMM_WORLD, the sequential stub */
    s->id.par = 1;
    s->id.sym = 2;
    s->id.job = -1;
    call_mumps(&s->id);
    if (s->id.INFOG(1) < 0) {
        free(s);
        return TF_ERR_NOMEM;
    }
    quiet(&s->id);
    s->id.ICNTL(7) = 0;  /* AMD ordering */
    s->id.ICNTL(33) = 1; /* the determinant */
    /* ICNTL(8) stays MUMPS's automatic scaling: without it the segment
     * chains' threshold pivoting delays pivots and the fronts grow (30
     * times the operations on a pinned beam of 333 segments) */
    *out = s;
    return TF_OK;
}

void tf_sp_free(tf_sp *s)
{
    if (!s) return;
    s->id.job = -2;
    quiet(&s->id);
    call_mumps(&s->id);
    free(s->irn);
    free(s->jcn);
    free(s);
}

tf_status tf_sp_reserve(tf_sp *s, size_t nnz)
{
    if (nnz > s->cap) {
        size_t c = nnz > 2 * s->cap ? nnz : 2 * s->cap;
        if (c > SIZE_MAX / sizeof(int)) return TF_ERR_NOMEM;
        int *a = realloc(s->irn, c * sizeof *a);
        if (!a) return TF_ERR_NOMEM;
        s->irn = a;
        a = realloc(s->jcn, c * sizeof *a);
        if (!a) return TF_ERR_NOMEM;
        s->jcn = a;
        s->cap = c;
    }
    return TF_OK;
}

/* Keep the pattern (irn, jcn) as the one to analyse. */
static tf_status keep_pattern(tf_sp *s, size_t n, size_t nnz, const int *irn, const int *jcn)
{
    tf_status st = tf_sp_reserve(s, nnz);
    if (st != TF_OK) return st;
    memcpy(s->irn, irn, nnz * sizeof *irn);
    memcpy(s->jcn, jcn, nnz * sizeof *jcn);
    s->n = n;
    s->nnz = nnz;
    return TF_OK;
}

/* MUMPS's errors that a larger working space (ICNTL(14), percent over its
 * estimate) can cure. */
static int short_of_space(int e)
{
    return e == -8 || e == -9 || e == -11 || e == -12 || e == -14 || e == -15 || e == -17 || e == -20;
}

static tf_status run(tf_sp *s, int job)
{
    s->id.ICNTL(14) = 20;
    for (int attempt = 0;; attempt++) {
        s->id.job = job;
        call_mumps(&s->id);
        int e = s->id.INFOG(1);
        if (e >= 0 || e == -10) return TF_OK;
        if (e == -13 || e == -19 || (short_of_space(e) && attempt >= 4)) return TF_ERR_NOMEM;
        if (!short_of_space(e)) return TF_ERR_NUMERIC;
        s->id.ICNTL(14) *= 4;
    }
}

tf_status tf_sp_factor(tf_sp *s, size_t n, size_t nnz, const int *irn, const int *jcn,
                       double *a, size_t *nneg, int *sign, double *logabs, double *flops)
{
    s->factored = 0;
    if (n == 0 || n > INT_MAX || nnz == 0) return TF_ERR_INTERNAL;
    int same = s->analysed && n == s->n && nnz == s->nnz && !memcmp(irn, s->irn, nnz * sizeof *irn) &&
               !memcmp(jcn, s->jcn, nnz * sizeof *jcn);
    if (!same) {
        s->analysed = 0;
        tf_status st = keep_pattern(s, n, nnz, irn, jcn);
        if (st != TF_OK) return st;
    }
    s->id.n = (MUMPS_INT)n;
    s->id.nnz = (MUMPS_INT8)nnz;
    s->id.irn = s->irn;
    s->id.jcn = s->jcn;
    s->id.a = a;
    tf_status st = run(s, same ? 2 : 4);
    if (st != TF_OK) {
        s->analysed = 0;
        return st;
    }
    s->analysed = 1;
    *flops = s->id.RINFOG(3);
    *nneg = s->id.INFOG(12) > 0 ? (size_t)s->id.INFOG(12) : 0;
    double mant = s->id.RINFOG(12);
    if (s->id.INFOG(1) == -10 || mant == 0) {
        *sign = 0;
        *logabs = -HUGE_VAL;
        return TF_OK;
    }
    *sign = mant < 0 ? -1 : 1;
    *logabs = log(fabs(mant)) + (double)s->id.INFOG(34) * 0.69314718055994530942;
    s->factored = 1;
    return TF_OK;
}

tf_status tf_sp_solve(tf_sp *s, double *b)
{
    if (!s->factored) return TF_ERR_INTERNAL;
    s->id.rhs = b;
    s->id.nrhs = 1;
    s->id.lrhs = (MUMPS_INT)s->n;
    s->id.ICNTL(20) = 0; /* dense right-hand side */
    s->id.ICNTL(21) = 0; /* centralised solution, in rhs */
    s->id.job = 3;
    call_mumps(&s->id);
    if (s->id.INFOG(1) < 0) return s->id.INFOG(1) == -13 ? TF_ERR_NOMEM : TF_ERR_NUMERIC;
    for (size_t i = 0; i < s->n; i++)
        if (!isfinite(b[i])) return TF_ERR_NUMERIC;
    return TF_OK;
}
