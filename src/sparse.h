/* tmfreq: sparse symmetric indefinite factorisation (MUMPS, sequential).
 *
 * A = L D L^T of a symmetric n x n matrix given by its lower-triangle
 * entries as triplets (row, column, value), rows and columns 1-based,
 * row >= column, duplicates summed: a fill-reducing ordering (AMD) and
 * threshold pivoting with 1x1 and 2x2 pivots (MUMPS SYM = 2).  It reports
 * the inertia's negative count (the number of negative eigenvalues of A:
 * the negative pivots, a 2x2 pivot counted by its eigenvalues) and the
 * determinant as a sign and log|det A|.  The pattern is analysed again
 * only when it differs from the last one analysed.  MUMPS prints nothing.
 * MUMPS allocates its own memory (not through this module).
 */
#ifndef TMFREQ_SPARSE_H
#define TMFREQ_SPARSE_H

#include <stddef.h>

#include "tmfreq/status.h"

typedef struct tf_sp tf_sp;

/* A new solver instance (TF_ERR_NOMEM; *out NULL on failure). */
tf_status tf_sp_alloc(tf_sp **out);
void tf_sp_free(tf_sp *s); /* NULL is harmless */

/* Room for patterns of nnz triplets (so that tf_sp_factor allocates
 * nothing of its own up to that size; TF_ERR_NOMEM). */
tf_status tf_sp_reserve(tf_sp *s, size_t nnz);

/* Factor the n x n matrix of the nnz triplets (irn, jcn, a; a is
 * not changed).  *nneg = negative eigenvalues, *sign (-1, +1; 0 when MUMPS finds
 * the matrix numerically singular, then *logabs = -inf and *nneg the
 * negative pivots of the part factored) and *logabs = log|det|;
 * *flops = the factorisation's operations (MUMPS's own count).
 * TF_ERR_NOMEM when MUMPS runs out of memory, TF_ERR_NUMERIC for its other
 * failures, TF_ERR_INTERNAL for sizes beyond its integers. */
tf_status tf_sp_factor(tf_sp *s, size_t n, size_t nnz, const int *irn, const int *jcn,
                       double *a, size_t *nneg, int *sign, double *logabs, double *flops);

/* Solve A x = b with the last factorisation (one that reported sign != 0);
 * b (n doubles) is overwritten by x.  TF_ERR_NUMERIC when x is not finite. */
tf_status tf_sp_solve(tf_sp *s, double *b);

#endif
