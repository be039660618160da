/* tmfreq: LAPACK wrappers (the one file that includes lapacke.h). */
#include "linalg.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>

#include <lapacke.h>

static int fits_int(size_t n) { return n <= (size_t)INT_MAX; }

size_t tf_la_ldlt_lwork(size_t n)
{
    return n < 1 ? 1 : 64 * n;
}

/* Inertia and log-determinant of the block-diagonal factor D of
 * A = L D L^T (dsytrf, lower): 1x1 blocks where ipiv[k] > 0, 2x2 blocks
 * (rows k, k+1) where ipiv[k] = ipiv[k+1] < 0 (LAPACK convention). */
tf_status tf_la_ldlt_inertia(size_t n, double *A, size_t lda, int *ipiv,
                              double *work, size_t lwork,
                              size_t *nneg, int *sign, double *logabs)
{
    if (!A || !ipiv || !work || !nneg || !sign || !logabs || lda < n || n == 0 ||
        !fits_int(n) || !fits_int(lda) || !fits_int(lwork) || lwork < 1)
        return TF_ERR_INTERNAL;
    lapack_int info = LAPACKE_dsytrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n, A,
                                          (lapack_int)lda, ipiv, work, (lapack_int)lwork);
    if (info < 0)
        return TF_ERR_INTERNAL;
    /* info > 0: D(info,info) exactly zero - still a valid factorisation. */
    size_t neg = 0;
    int sg = 1;
    /* log|det| = log of the product of the pivots, accumulated as a
     * mantissa in [0.5, 1) and a binary exponent (no overflow, one log) */
    double mant = 1.0;
    long ex = 0;
    for (size_t k = 0; k < n;) {
        double a = A[k + k * lda];
        if (ipiv[k] > 0) {
            if (a < 0) { neg++; sg = -sg; }
            if (a == 0) sg = 0;
            int e2;
            mant = frexp(mant * fabs(a), &e2);
            ex += e2;
            k += 1;
        } else {
            if (k + 1 >= n)
                return TF_ERR_INTERNAL;
            double b = A[k + 1 + k * lda];
            double c = A[k + 1 + (k + 1) * lda];
            /* det of [a b; b c], computed without cancellation trouble:
             * LAPACK picks 2x2 pivots with |b| large, so det < 0 almost
             * always (one negative, one positive eigenvalue). */
            double det = a * c - b * b;
            if (det < 0) {
                neg += 1;
                sg = -sg;
            } else if (det > 0) {
                if (a + c < 0) neg += 2;
            } else {
                sg = 0;
                if (a + c < 0) neg += 1;
            }
            int e2;
            mant = frexp(mant * fabs(det), &e2);
            ex += e2;
            k += 2;
        }
    }
    *nneg = neg;
    *sign = sg;
    *logabs = sg == 0 ? -HUGE_VAL : log(mant) + (double)ex * 0.69314718055994530942;
    return TF_OK;
}

tf_status tf_la_sbgv_values(size_t n, size_t kd, double *A, double *B, size_t ldab, size_t il,
                             size_t iu, double vl, double vu, double *mu, size_t *m, int *notpd)
{
    if (!A || !B || !mu || !m || !notpd || n == 0 || kd >= n || ldab < kd + 1 || !fits_int(n) ||
        !fits_int(ldab) || (il == 0 && !(vl < vu)) || (il != 0 && (iu < il || iu > n)))
        return TF_ERR_INTERNAL;
    *m = 0;
    *notpd = 0;
    lapack_int mfound = 0, info, *ifail = malloc(n * sizeof *ifail);
    double q = 0.0, z = 0.0;
    if (!ifail)
        return TF_ERR_NOMEM;
    info = LAPACKE_dsbgvx(LAPACK_COL_MAJOR, 'N', il ? 'I' : 'V', 'U', (lapack_int)n, (lapack_int)kd,
                          (lapack_int)kd, A, (lapack_int)ldab, B, (lapack_int)ldab, &q, 1, vl, vu,
                          (lapack_int)(il ? il : 1), (lapack_int)(il ? iu : 1), 2.0 * DBL_MIN, &mfound,
                          mu, &z, 1, ifail);
    free(ifail);
    if (info < 0)
        return TF_ERR_INTERNAL;
    if (info > (lapack_int)n) { /* dpbstf: B not positive definite */
        *notpd = 1;
        return TF_OK;
    }
    if (info > 0)
        return TF_ERR_NUMERIC;
    *m = (size_t)mfound;
    return TF_OK;
}

/* Solve with the factors of tf_la_ldlt_inertia (dsytrf, lower). */
tf_status tf_la_ldlt_solve(size_t n, const double *A, size_t lda, const int *ipiv,
                            double *b)
{
    if (!A || !ipiv || !b || n == 0 || lda < n || !fits_int(n) || !fits_int(lda))
        return TF_ERR_INTERNAL;
    lapack_int info = LAPACKE_dsytrs_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n, 1, A,
                                          (lapack_int)lda, ipiv, b, (lapack_int)n);
    if (info < 0)
        return TF_ERR_INTERNAL;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(b[i]))
            return TF_ERR_NUMERIC;
    return TF_OK;
}

tf_status tf_la_band_lu(size_t n, size_t kl, size_t ku, double *AB, size_t ldab, int *ipiv,
                         int *singular)
{
    if (!AB || !ipiv || !singular || n == 0 || kl >= n || ku >= n || !fits_int(n) ||
        !fits_int(ldab) || ldab < 2 * kl + ku + 1)
        return TF_ERR_INTERNAL;
    lapack_int info = LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n,
                                          (lapack_int)kl, (lapack_int)ku, AB, (lapack_int)ldab,
                                          ipiv);
    if (info < 0)
        return TF_ERR_INTERNAL;
    *singular = info > 0;
    return TF_OK;
}

tf_status tf_la_band_solve(size_t n, size_t kl, size_t ku, const double *AB, size_t ldab,
                            const int *ipiv, double *b)
{
    if (!AB || !ipiv || !b || n == 0 || kl >= n || ku >= n || !fits_int(n) ||
        !fits_int(ldab) || ldab < 2 * kl + ku + 1)
        return TF_ERR_INTERNAL;
    lapack_int info = LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)kl,
                                          (lapack_int)ku, 1, AB, (lapack_int)ldab, ipiv, b,
                                          (lapack_int)n);
    if (info < 0)
        return TF_ERR_INTERNAL;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(b[i]))
            return TF_ERR_NUMERIC;
    return TF_OK;
}

tf_status tf_la_svals(size_t m, size_t n, double *A, size_t lda, double *s)
{
    if (!A || !s || m == 0 || n == 0 || lda < m || !fits_int(m) || !fits_int(n) || !fits_int(lda))
        return TF_ERR_INTERNAL;
    size_t k = m < n ? m : n;
    double superb_stack[64];
    double *superb = k <= 64 ? superb_stack : malloc(k * sizeof *superb);
    if (!superb) return TF_ERR_NOMEM;
    lapack_int info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)m, (lapack_int)n, A,
                                     (lapack_int)lda, s, NULL, 1, NULL, 1, superb);
    if (superb != superb_stack) free(superb);
    if (info < 0) return TF_ERR_INTERNAL;
    return info == 0 ? TF_OK : TF_ERR_NUMERIC;
}

tf_status tf_la_jacobi_svd(size_t m, size_t n, double *A, size_t lda, double *sv, double *V,
                            size_t ldv)
{
    if (!A || !sv || !V || n == 0 || m < n || lda < m || ldv < n || !fits_int(m) || !fits_int(lda) ||
        !fits_int(ldv))
        return TF_ERR_INTERNAL;
    double stat[6];
    /* V is output only, but LAPACKE's NaN check reads it (jobv = 'V') */
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) V[i + ldv * j] = 0.0;
    lapack_int info = LAPACKE_dgesvj(LAPACK_COL_MAJOR, 'G', 'U', 'V', (lapack_int)m, (lapack_int)n, A,
                                     (lapack_int)lda, sv, 0, V, (lapack_int)ldv, stat);
    if (info < 0) return TF_ERR_INTERNAL;
    /* info > 0: not converged in 30 sweeps; V is still orthogonal (a valid
     * basis); stat[0] scales sv (sv * stat[0] are the singular values) */
    if (stat[0] != 1.0)
        for (size_t i = 0; i < n; i++) sv[i] *= stat[0];
    return TF_OK;
}

size_t tf_la_svd_lwork(size_t m, size_t n)
{
    size_t mn = m < n ? m : n, mx = m < n ? n : m;
    size_t need = 3 * mn + mx > 5 * mn ? 3 * mn + mx : 5 * mn;
    double q = 0.0, a = 0.0, s = 0.0, vt = 0.0;
    if (need < 1) need = 1;
    if (m < n || !fits_int(m) || !fits_int(n)) return need;
    /* workspace query (lwork = -1): dgesvd writes the optimal size to q */
    lapack_int info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'O', 'S', (lapack_int)m, (lapack_int)n,
                                          &a, (lapack_int)m, &s, NULL, 1, &vt, (lapack_int)n, &q, -1);
    if (info == 0 && q > (double)need && q < (double)INT_MAX) need = (size_t)q;
    return need;
}

tf_status tf_la_svd(size_t m, size_t n, double *A, size_t lda, double *s, double *VT, size_t ldvt,
                     double *work, size_t lwork)
{
    size_t mn = n, need = 3 * mn + m > 5 * mn ? 3 * mn + m : 5 * mn;
    if (!A || !s || !VT || !work || n == 0 || m < n || lda < m || ldvt < n || lwork < need ||
        !fits_int(m) || !fits_int(lda) || !fits_int(ldvt) || !fits_int(lwork))
        return TF_ERR_INTERNAL;
    lapack_int info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'O', 'S', (lapack_int)m, (lapack_int)n, A,
                                          (lapack_int)lda, s, NULL, 1, VT, (lapack_int)ldvt, work,
                                          (lapack_int)lwork);
    if (info < 0) return TF_ERR_INTERNAL;
    return info == 0 ? TF_OK : TF_ERR_NUMERIC; /* info > 0: dbdsqr did not converge */
}

size_t tf_la_lsq_lwork(size_t m, size_t n)
{
    size_t mn = m < n ? m : n, mx = m < n ? n : m;
    size_t need = mn + 3 * n + 1 > 2 * mn + 1 ? mn + 3 * n + 1 : 2 * mn + 1;
    double q = 0.0, a = 0.0, b = 0.0;
    lapack_int rank = 0, jpvt = 0;
    if (!fits_int(m) || !fits_int(n) || !fits_int(mx) || m == 0 || n == 0) return need;
    /* workspace query (lwork = -1) */
    lapack_int info = LAPACKE_dgelsy_work(LAPACK_COL_MAJOR, (lapack_int)m, (lapack_int)n, 1, &a,
                                          (lapack_int)m, &b, (lapack_int)mx, &jpvt, 0.0, &rank, &q, -1);
    if (info == 0 && q > (double)need && q < (double)INT_MAX) need = (size_t)q;
    return need;
}

tf_status tf_la_lsq(size_t m, size_t n, double *A, size_t lda, double *b, double rcond, int *jpvt,
                     size_t *rank, double *work, size_t lwork)
{
    size_t mn = m < n ? m : n, mx = m < n ? n : m;
    size_t need = mn + 3 * n + 1 > 2 * mn + 1 ? mn + 3 * n + 1 : 2 * mn + 1;
    lapack_int rk = 0;
    if (!A || !b || !jpvt || !rank || !work || m == 0 || n == 0 || lda < m || lwork < need ||
        !(rcond >= 0.0) || !fits_int(mx) || !fits_int(lda) || !fits_int(lwork))
        return TF_ERR_INTERNAL;
    for (size_t j = 0; j < n; j++) jpvt[j] = 0; /* every column free to pivot */
    lapack_int info = LAPACKE_dgelsy_work(LAPACK_COL_MAJOR, (lapack_int)m, (lapack_int)n, 1, A,
                                          (lapack_int)lda, b, (lapack_int)mx, jpvt, rcond, &rk, work,
                                          (lapack_int)lwork);
    if (info != 0) return TF_ERR_INTERNAL; /* dgelsy has no numerical failure */
    for (size_t i = 0; i < n; i++)
        if (!isfinite(b[i])) return TF_ERR_NUMERIC;
    *rank = (size_t)rk;
    return TF_OK;
}

/* ---- LAPACK's error reporting ------------------------------------------------
 * LAPACK's xerbla prints "Parameter N to routine X was incorrect" on stderr
 * (and the reference one stops the program); LAPACKE's LAPACKE_xerbla prints
 * "Wrong parameter N in X".  The program's own definitions take their place
 * (the linker resolves the libraries' calls to them): they only count, and
 * the caller sees the failing info < 0 as TF_ERR_INTERNAL.  Never a message
 * of a library on stderr. */
static volatile int tf_la_bad_args;

void xerbla_(const char *srname, const int *info, int len);
void xerbla_(const char *srname, const int *info, int len)
{
    (void)srname;
    (void)info;
    (void)len;
    tf_la_bad_args++;
}

void LAPACKE_xerbla(const char *name, lapack_int info);
void LAPACKE_xerbla(const char *name, lapack_int info)
{
    (void)name;
    (void)info;
    tf_la_bad_args++;
}
