/* Unit tests of the SVD and least-squares wrappers of src/linalg.c against
 * matrices built from known factors: A = Q1 diag(sigma) W with Q1, W
 * products of plane rotations, so the singular values are sigma and the
 * minimum-norm solutions have closed forms. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "linalg.h"

/* Apply the rotation by angle t in the plane (i, j) to the rows of the
 * column-major m x n matrix A (from the left). */
static void rot_rows(double *A, size_t m, size_t n, size_t i, size_t j, double t)
{
    double c = cos(t), s = sin(t);
    for (size_t q = 0; q < n; q++) {
        double a = A[i + q * m], b = A[j + q * m];
        A[i + q * m] = c * a - s * b;
        A[j + q * m] = s * a + c * b;
    }
}

/* A = Q1 diag(sv) W, m x n (m >= n), Q1 and W fixed products of plane
 * rotations; W (n x n, = V^T) is returned too. */
static void build(size_t m, size_t n, const double *sv, double *A, double *W)
{
    memset(A, 0, m * n * sizeof *A);
    memset(W, 0, n * n * sizeof *W);
    for (size_t q = 0; q < n; q++) {
        A[q + q * m] = sv[q];
        W[q + q * n] = 1.0;
    }
    for (size_t i = 0; i + 1 < m; i++) rot_rows(A, m, n, i, i + 1, 0.37 + 0.21 * (double)i);
    /* times W: rotate the columns of A, and of W (from the identity) */
    for (size_t i = 0; i + 1 < n; i++) {
        double t = -0.53 + 0.17 * (double)i, c = cos(t), s = sin(t);
        for (size_t r = 0; r < m; r++) {
            double a = A[r + i * m], b = A[r + (i + 1) * m];
            A[r + i * m] = c * a - s * b;
            A[r + (i + 1) * m] = s * a + c * b;
        }
        for (size_t r = 0; r < n; r++) {
            double a = W[r + i * n], b = W[r + (i + 1) * n];
            W[r + i * n] = c * a - s * b;
            W[r + (i + 1) * n] = s * a + c * b;
        }
    }
}

static void test_svd_gives_the_factors(void **state)
{
    enum { M = 7, N = 5 };
    const double sv[N] = { 3.1, 1.7, 0.9, 0.23, 1.3e-9 };
    double A[M * N], A0[M * N], W[N * N], s[N], VT[N * N];
    (void)state;
    build(M, N, sv, A, W);
    memcpy(A0, A, sizeof A);
    size_t lw = tf_la_svd_lwork(M, N);
    double *work = malloc(lw * sizeof *work);
    assert_non_null(work);
    assert_int_equal(tf_la_svd(M, N, A, M, s, VT, N, work, lw), TF_OK);
    for (size_t q = 0; q < N; q++) assert_close(s[q], sv[q], 1e-14, 3.1 * 1e-15);
    /* U (in A) and V orthonormal, A0 = U S V^T */
    for (size_t p = 0; p < N; p++)
        for (size_t q = 0; q < N; q++) {
            double uu = 0, vv = 0;
            for (size_t i = 0; i < M; i++) uu += A[i + p * M] * A[i + q * M];
            for (size_t i = 0; i < N; i++) vv += VT[p + i * N] * VT[q + i * N];
            assert_close(uu, p == q ? 1.0 : 0.0, 0.0, 1e-14);
            assert_close(vv, p == q ? 1.0 : 0.0, 0.0, 1e-14);
        }
    for (size_t i = 0; i < M; i++)
        for (size_t j = 0; j < N; j++) {
            double a = 0;
            for (size_t q = 0; q < N; q++) a += A[i + q * M] * s[q] * VT[q + j * N];
            assert_close(a, A0[i + j * M], 0.0, 1e-14);
        }
    /* the right singular vectors are the rows of W, up to sign */
    for (size_t q = 0; q < N; q++) {
        double d = 0;
        for (size_t i = 0; i < N; i++) d += VT[q + i * N] * W[q + i * N];
        assert_close(fabs(d), 1.0, 1e-12, 0.0);
    }
    /* bad arguments are refused before LAPACK sees them */
    assert_int_equal(tf_la_svd(N, M, A, N, s, VT, N, work, lw), TF_ERR_INTERNAL);
    assert_int_equal(tf_la_svd(M, N, A, M - 1, s, VT, N, work, lw), TF_ERR_INTERNAL);
    assert_int_equal(tf_la_svd(M, N, A, M, s, VT, N, work, 1), TF_ERR_INTERNAL);
    free(work);
}

/* Rank-deficient least squares: with sigma_5 below rcond * sigma_1 the
 * solution is the truncated pseudo-inverse's, x = sum_{q<4} v_q (u_q . b) /
 * sigma_q; b = u_1 + u_4 + u_5 gives x = v_1 / sigma_1 + v_4 / sigma_4. */
static void test_lsq_is_the_truncated_minimum_norm_solution(void **state)
{
    enum { M = 7, N = 5 };
    const double sv[N] = { 3.1, 1.7, 0.9, 0.23, 1e-15 };
    double A[M * N], W[N * N], b[M], x[N];
    int jpvt[N];
    size_t rank = 0;
    (void)state;
    build(M, N, sv, A, W);
    /* b = u_1 + u_4 + u_5, the left singular vectors being the first
     * columns of Q1: E W^T with E = Q1[:, :N] W (unit singular values) */
    {
        double E[M * N], I2[N * N];
        const double one[N] = { 1, 1, 1, 1, 1 };
        build(M, N, one, E, I2);
        for (size_t i = 0; i < M; i++) {
            b[i] = 0;
            for (size_t q = 0; q < N; q++) {
                double u = 0;
                for (size_t r = 0; r < N; r++) u += E[i + r * M] * W[q + r * N];
                if (q == 0 || q == 3 || q == 4) b[i] += u;
            }
        }
    }
    size_t lw = tf_la_lsq_lwork(M, N);
    double *work = malloc(lw * sizeof *work);
    assert_non_null(work);
    assert_int_equal(tf_la_lsq(M, N, A, M, b, 1e-12, jpvt, &rank, work, lw), TF_OK);
    assert_int_equal(rank, 4);
    for (size_t i = 0; i < N; i++) x[i] = W[0 + i * N] / sv[0] + W[3 + i * N] / sv[3];
    for (size_t i = 0; i < N; i++) assert_close(b[i], x[i], 0.0, 1e-13);
    assert_int_equal(tf_la_lsq(M, N, A, M, b, -1.0, jpvt, &rank, work, lw), TF_ERR_INTERNAL);
    assert_int_equal(tf_la_lsq(M, N, A, M, b, 1e-12, jpvt, &rank, work, 1), TF_ERR_INTERNAL);
    free(work);
}

/* The banded generalized eigenvalues (tf_la_sbgv_values): A the n x n
 * second-difference matrix tridiag(-1, 2, -1), B = diag(b) with b_i = 2:
 * A x = mu B x has mu_k = (2 - 2 cos(k pi / (n + 1))) / 2, k = 1..n (the
 * eigenvectors of A are those of any multiple of I); the 3 largest by
 * index, every one in (0.5, 1], and an indefinite B is reported. */
static void test_sbgv_values_of_the_second_difference(void **state)
{
    (void)state;
    enum { N = 40, KD = 1, LD = KD + 1 };
    double A[LD * N], B[LD * N], mu[N];
    size_t m = 0;
    int notpd = 1;
    for (int pass = 0; pass < 3; pass++) {
        for (size_t j = 0; j < N; j++) {
            A[KD + LD * j] = 2.0;            /* diagonal */
            A[0 + LD * j] = j > 0 ? -1.0 : 0.0; /* superdiagonal (j-1, j) */
            B[KD + LD * j] = 2.0;
            B[0 + LD * j] = 0.0;
        }
        if (pass == 2)
            B[KD + LD * 7] = -1.0;
        tf_status st = pass == 0 ? tf_la_sbgv_values(N, KD, A, B, LD, N - 2, N, 0.0, 0.0, mu, &m, &notpd)
                                 : tf_la_sbgv_values(N, KD, A, B, LD, 0, 0, 0.5, 1.0, mu, &m, &notpd);
        assert_int_equal(st, TF_OK);
        if (pass == 2) {
            assert_int_equal(notpd, 1);
            assert_int_equal(m, 0);
            continue;
        }
        assert_int_equal(notpd, 0);
        size_t k0 = pass == 0 ? N - 2 : 0, want = 0;
        for (size_t k = 1; k <= N; k++) {
            double e = 1.0 - cos((double)k * TF_PI / (N + 1));
            if (pass == 1 && e > 0.5 && e <= 1.0) {
                if (want == 0) k0 = k;
                want++;
            }
        }
        assert_int_equal(m, pass == 0 ? 3 : want);
        for (size_t i = 0; i < m; i++)
            assert_close(mu[i], 1.0 - cos((double)(k0 + i) * TF_PI / (N + 1)), 1e-14, 1e-15);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_svd_gives_the_factors),
        cmocka_unit_test(test_lsq_is_the_truncated_minimum_norm_solution),
        cmocka_unit_test(test_sbgv_values_of_the_second_difference),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
