/* tmfreq: the one module that talks to LAPACK (through LAPACKE).
 *
 * Dense matrices are column-major with leading dimension lda >= n.
 * Arguments are checked before LAPACK is called (LAPACKE's own complaints
 * go to stdout and would corrupt the CSV).  Info codes are mapped to
 * statuses: negative -> TF_ERR_INTERNAL (our bug), positive -> TF_ERR_NUMERIC.
 * Kernel: no stdio, never exits.
 */
#ifndef TMFREQ_EIG_H
#define TMFREQ_EIG_H

#include <stddef.h>

#include "tmfreq/status.h"

/* Symmetric indefinite LDL^T (dsytrf, lower) of A (overwritten).  Returns
 * the inertia: *nneg negative eigenvalues, and the determinant as
 * *sign (+1, -1, or 0 when a pivot block is exactly singular) and
 * *logabs = log|det A|.  ipiv: n ints; work: lwork doubles (lwork >= n*64
 * is plenty; tf_la_ldlt_lwork(n) says what is best). */
tf_status tf_la_ldlt_inertia(size_t n, double *A, size_t lda, int *ipiv,
                              double *work, size_t lwork,
                              size_t *nneg, int *sign, double *logabs);
size_t tf_la_ldlt_lwork(size_t n);

/* Singular values (descending) of the m x n matrix A (overwritten), dgesvd
 * without vectors; s has min(m, n) entries.  Allocates its workspace. */
tf_status tf_la_svals(size_t m, size_t n, double *A, size_t lda, double *s);

/* Thin SVD A = U diag(s) V^T of the m x n matrix A, m >= n, by dgesvd
 * (Householder bidiagonalisation and implicit QR): on return the first n
 * columns of A hold U, s (n) the singular values descending, VT (n x n,
 * ldvt >= n) holds V^T.  work: lwork doubles, lwork >= tf_la_svd_lwork(m, n)
 * (the size LAPACK finds best, at least its minimum max(3n + m, 5n)); no
 * allocation.  TF_ERR_NUMERIC when the QR iteration does not converge. */
tf_status tf_la_svd(size_t m, size_t n, double *A, size_t lda, double *s, double *VT, size_t ldvt,
                     double *work, size_t lwork);
size_t tf_la_svd_lwork(size_t m, size_t n);

/* Minimum-norm least-squares solution of A x = b, one right-hand side, by
 * a complete orthogonal factorisation (dgelsy: QR with column pivoting; the
 * rank is the largest leading block of R with estimated condition number
 * below 1 / rcond, rcond >= 0).  A (m x n) is overwritten; b has max(m, n)
 * entries, x is returned in its first n; jpvt: n ints of scratch; *rank the
 * rank used.  work: lwork doubles, lwork >= tf_la_lsq_lwork(m, n); no
 * allocation.  TF_ERR_NUMERIC when x is not finite. */
tf_status tf_la_lsq(size_t m, size_t n, double *A, size_t lda, double *b, double rcond, int *jpvt,
                     size_t *rank, double *work, size_t lwork);
size_t tf_la_lsq_lwork(size_t m, size_t n);

/* Singular values and right singular vectors of the m x n matrix A (m >= n;
 * A overwritten) by one-sided Jacobi (LAPACK dgesvj: accurate small singular
 * vectors for graded rows, Demmel and Veselic 1992): sv (n) descending,
 * V (n x n, ldv) orthogonal. */
tf_status tf_la_jacobi_svd(size_t m, size_t n, double *A, size_t lda, double *sv, double *V,
                            size_t ldv);

/* Eigenvalues of the banded generalized symmetric-definite problem
 * A x = mu B x (LAPACK dsbgvx, no eigenvectors: O(n kd) memory; the
 * reduction costs about 6 n^2 kd operations, its split Cholesky factor
 * n kd^2), A and B n x n with kd superdiagonals in LAPACK upper band
 * storage: entry (i, j), i <= j <= i + kd, at AB[kd + i - j + ldab j],
 * ldab >= kd + 1.  The eigenvalues with indices il..iu (1-based,
 * ascending), or all in (vl, vu] when il == 0, into mu (n doubles,
 * ascending); *m = number found.  A and B are overwritten.  *notpd = 1
 * (and TF_OK, *m = 0) when B is not positive definite; TF_ERR_NUMERIC
 * when the tridiagonal eigenvalue solver fails. */
tf_status tf_la_sbgv_values(size_t n, size_t kd, double *A, double *B, size_t ldab, size_t il,
                             size_t iu, double vl, double vu, double *mu, size_t *m, int *notpd);

/* Solve A x = b with the LDL^T factors that tf_la_ldlt_inertia left in A
 * and ipiv (dsytrs, same uplo); b (n doubles) is overwritten by x.  Only
 * call it when that factorisation reported sign != 0 (non-singular). */
tf_status tf_la_ldlt_solve(size_t n, const double *A, size_t lda, const int *ipiv,
                            double *b);

/* Banded LU with partial pivoting (dgbtrf) of a general n x n band matrix
 * with kl sub- and ku super-diagonals, in LAPACK band storage with the kl
 * extra rows for fill-in: AB is ldab x n, ldab >= 2*kl + ku + 1, and
 * A(i, j) is AB[kl + ku + i - j + ldab*j] for max(0, j-ku) <= i <= min(n-1, j+kl).
 * AB is overwritten by the factors; ipiv: n ints.  *singular = 1 when a
 * pivot is exactly zero (do not solve then). */
tf_status tf_la_band_lu(size_t n, size_t kl, size_t ku, double *AB, size_t ldab, int *ipiv,
                         int *singular);

/* Solve A x = b with the factors of tf_la_band_lu (dgbtrs); b (n doubles)
 * is overwritten by x.  TF_ERR_NUMERIC when x is not finite. */
tf_status tf_la_band_solve(size_t n, size_t kl, size_t ku, const double *AB, size_t ldab,
                            const int *ipiv, double *b);

#endif
