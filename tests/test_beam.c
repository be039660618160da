/* Unit tests for src/beam.c: field transfer matrix, dynamic stiffness,
 * clamped-clamped counts, beam-columns.  Reference values carry their source. */
#include "testutil.h"

#include "beam.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_roots.h>
#include <string.h>

#define AT(a, i, j) ((a)[(i) + 6 * (j)])
enum { IU = 0, IW = 1, IPSI = 2, IN = 3, IT = 4, IM = 5 };

/* ---------------------------------------------------------------------------
 * Members (non-round inputs).
 * ------------------------------------------------------------------------- */

/* Slender steel-like member, Euler-Bernoulli. */
static const double E_ = 2.385e11;  /* Pa    */
static const double RHO = 7.83e3;   /* kg/m^3 */
static const double AREA = 3.17e-4; /* m^2   */
static const double IB = 4.23e-8;   /* m^4   */
static const double LEN = 0.731;    /* m     */

static tf_beam eb_member(void)
{
    tf_beam b = {E_ * AREA, E_ * IB, RHO * AREA, 0.0, 0.0};
    return b;
}

/* Thick rectangular Timoshenko member: 21.3 x 37.1 mm, nu = 0.29,
 * shear coefficient 0.85, length 0.231 m (L/d = 6.2). */
static const double TW = 0.0213, TD = 0.0371, NU = 0.29, KAPPA = 0.85, TLEN = 0.231;

static tf_beam timo_member_d(double d)
{
    double A = TW * d, I = TW * d * d * d / 12.0, G = E_ / (2.0 * (1.0 + NU));
    tf_beam b = {E_ * A, E_ * I, RHO * A, KAPPA * G * A, RHO * I};
    return b;
}

static tf_beam timo_member(void) { return timo_member_d(TD); }

static double omega_c(const tf_beam *b) { return sqrt(b->kGA / b->rhoI); }

/* omega (rad/s) at which the Euler-Bernoulli beta L equals lam. */
static double omega_of_lambda(const tf_beam *b, double lam, double L)
{
    double beta = lam / L;
    return beta * beta * sqrt(b->EI / b->mu);
}

/* ---------------------------------------------------------------------------
 * Small matrix helpers (6x6 column-major).
 * ------------------------------------------------------------------------- */

static void mul6(const double *A, const double *B, double *C)
{
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0;
            for (int k = 0; k < 6; k++)
                s += AT(A, i, k) * AT(B, k, j);
            AT(C, i, j) = s;
        }
}

/* |A B| entrywise: the natural scale of the product's entries. */
static void absmul6(const double *A, const double *B, double *C)
{
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0;
            for (int k = 0; k < 6; k++)
                s += fabs(AT(A, i, k) * AT(B, k, j));
            AT(C, i, j) = s;
        }
}

static double det_n(const double *a, size_t n, size_t lda)
{
    gsl_matrix *m = gsl_matrix_alloc(n, n);
    gsl_permutation *p = gsl_permutation_alloc(n);
    int sg;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            gsl_matrix_set(m, i, j, a[i + lda * j]);
    gsl_linalg_LU_decomp(m, p, &sg);
    double d = gsl_linalg_LU_det(m, sg);
    gsl_permutation_free(p);
    gsl_matrix_free(m);
    return d;
}

/* Number of negative eigenvalues of the symmetric n x n matrix a (lda). */
static size_t neg_eigs(const double *a, size_t n, size_t lda)
{
    gsl_matrix *m = gsl_matrix_alloc(n, n);
    gsl_vector *ev = gsl_vector_alloc(n);
    gsl_eigen_symm_workspace *w = gsl_eigen_symm_alloc(n);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            gsl_matrix_set(m, i, j, a[i + lda * j]);
    gsl_eigen_symm(m, ev, w);
    size_t c = 0;
    for (size_t i = 0; i < n; i++)
        c += gsl_vector_get(ev, i) < 0;
    gsl_eigen_symm_free(w);
    gsl_vector_free(ev);
    gsl_matrix_free(m);
    return c;
}

/* Every entry of got within tol of want, relative to the entries' scale. */
static void assert_mat_close(const double *got, const double *want, const double *scale,
                             double tol, const char *what)
{
    for (int i = 0; i < 36; i++)
        if (!(fabs(got[i] - want[i]) <= tol * scale[i]))
            fail_msg("%s: entry (%d,%d) = %.17g, expected %.17g (scale %.3g, tol %.3g)", what,
                     i % 6, i / 6, got[i], want[i], scale[i], tol);
}

/* Brent root of f on [lo, hi] (sign change required), relative tolerance 1e-15. */
typedef double (*scalar_fn)(double, void *);
static double brent(scalar_fn f, void *par, double lo, double hi)
{
    gsl_function F = {f, par};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    assert_int_equal(gsl_root_fsolver_set(s, &F, lo, hi), GSL_SUCCESS);
    double r = 0.5 * (lo + hi);
    for (int it = 0; it < 200; it++) {
        gsl_root_fsolver_iterate(s);
        r = gsl_root_fsolver_root(s);
        double a = gsl_root_fsolver_x_lower(s), b = gsl_root_fsolver_x_upper(s);
        if (gsl_root_test_interval(a, b, 0.0, 1e-15) == GSL_SUCCESS)
            break;
    }
    gsl_root_fsolver_free(s);
    return r;
}

/* ---------------------------------------------------------------------------
 * Field matrix.
 * ------------------------------------------------------------------------- */

static void check_group(const tf_beam *b, double omega, double h1, double h2, double tol)
{
    double F1[36], F2[36], F12[36], P[36], S[36];
    tf_beam_field(b, omega, h1, F1);
    tf_beam_field(b, omega, h2, F2);
    tf_beam_field(b, omega, h1 + h2, F12);
    mul6(F2, F1, P);
    absmul6(F2, F1, S);
    assert_mat_close(F12, P, S, tol, "F(h1+h2) vs F(h2) F(h1)");
    mul6(F1, F2, P); /* F(h1), F(h2) commute */
    assert_mat_close(F12, P, S, tol, "F(h1+h2) vs F(h1) F(h2)");
}

static void test_beam_field_splitting_a_member_leaves_its_matrix_unchanged(void **state)
{
    (void)state;
    tf_beam b = eb_member();
    /* beta h = 3 is the series switch of (sinh x - x)/x^3; straddle it, and
     * go to large beta h (entries ~ e^40). */
    const double lam[] = {1e-3, 0.4, 2.2, 2.999, 3.0, 3.5, 6.1, 11.3, 40.0};
    for (size_t i = 0; i < sizeof lam / sizeof lam[0]; i++) {
        double w = omega_of_lambda(&b, lam[i], LEN);
        check_group(&b, w, 0.377 * LEN, 0.623 * LEN, 1e-12);
        check_group(&b, w, 0.5 * LEN, 0.5 * LEN, 1e-12);
        check_group(&b, w, 0.9 * LEN, 0.1 * LEN, 1e-12);
        check_group(&b, w, 0.7 * LEN, -0.7 * LEN, 1e-12); /* F(-h) = F(h)^-1 */
    }
    tf_beam t = timo_member();
    const double f[] = {0.0, 1e-3, 0.05, 0.3, 0.97, 1.0, 1.03, 2.7, 6.1};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        double w = f[i] * omega_c(&t);
        check_group(&t, w, 0.377 * TLEN, 0.623 * TLEN, 1e-12);
        check_group(&t, w, 0.01 * TLEN, 0.99 * TLEN, 1e-12);
        check_group(&t, w, 0.3 * TLEN, -0.3 * TLEN, 1e-12);
    }
}

/* Static transfer matrix (omega = 0), exact: Pestel & Leckie (1963). */
static void static_field(const tf_beam *b, double h, double F[36])
{
    memset(F, 0, 36 * sizeof F[0]);
    for (int i = 0; i < 6; i++)
        AT(F, i, i) = 1.0;
    double sf = b->kGA > 0 ? h / b->kGA : 0.0;
    AT(F, IU, IN) = h / b->EA;
    AT(F, IW, IPSI) = h;
    AT(F, IW, IT) = sf - h * h * h / (6.0 * b->EI);
    AT(F, IW, IM) = h * h / (2.0 * b->EI);
    AT(F, IPSI, IT) = -h * h / (2.0 * b->EI);
    AT(F, IPSI, IM) = h / b->EI;
    AT(F, IM, IT) = -h;
}

static void test_beam_field_at_zero_frequency_is_the_static_transfer_matrix(void **state)
{
    (void)state;
    tf_beam bs[2] = {eb_member(), timo_member()};
    for (int k = 0; k < 2; k++) {
        double F[36], S[36];
        tf_beam_field(&bs[k], 0.0, 0.813, F);
        static_field(&bs[k], 0.813, S);
        for (int i = 0; i < 36; i++)
            assert_close(F[i], S[i], 2e-16, 0.0);
        /* and the limit omega -> 0+ is continuous */
        tf_beam_field(&bs[k], 1e-9, 0.813, F);
        for (int i = 0; i < 36; i++)
            assert_close(F[i], S[i], 1e-15, 1e-15 * fabs(AT(S, i % 6, i % 6)));
    }
}

/* det F after the similarity D^-1 F D (same determinant) with the natural
 * units D = diag(1, 1, kr, EA k0, EI kr^3, EI kr^2) so that LU sees O(1)
 * entries; kr = max(beta, 1/h), k0 = max(k, 1/h). */
static double det_field(const tf_beam *b, double omega, double h, const double F[36])
{
    double kr = fmax(tf_beam_beta(b, omega), 1.0 / h), k0 = fmax(tf_beam_kaxial(b, omega), 1.0 / h);
    double d[6] = {1, 1, kr, b->EA * k0, b->EI * kr * kr * kr, b->EI * kr * kr}, G[36];
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            AT(G, i, j) = AT(F, i, j) * d[j] / d[i];
    return det_n(G, 6, 6);
}

static void test_beam_field_determinant_is_one(void **state)
{
    (void)state;
    /* Liouville: det exp(A h) = exp(h trace A) = 1. */
    tf_beam b = eb_member();
    const double lam[] = {0.0, 0.01, 1.0, 2.9, 3.1, 7.7};
    for (size_t i = 0; i < sizeof lam / sizeof lam[0]; i++) {
        double F[36], w = omega_of_lambda(&b, lam[i], LEN);
        tf_beam_field(&b, w, LEN, F);
        /* LU's own error grows with cond(F) ~ cosh(lambda)^2 */
        double c = cosh(lam[i]);
        assert_close(det_field(&b, w, LEN, F), 1.0, 2e-15 * c * c, 0.0);
    }
    tf_beam t = timo_member();
    const double f[] = {0.0, 0.2, 0.999999, 1.0, 1.000001, 3.3};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        double F[36], w = f[i] * omega_c(&t), h = 0.3 * TLEN; /* a h < 2.2 */
        tf_beam_field(&t, w, h, F);
        assert_close(det_field(&t, w, h, F), 1.0, 1e-13, 0.0);
    }
}

static void check_symplectic(const tf_beam *b, double omega, double h, double tol)
{
    /* J = [0 I; -I 0] for s = (d, f): virtual work N du + T dw + M dpsi;
     * F^T J F = J (reciprocity). */
    double F[36], J[36] = {0}, JF[36], R[36], S[36], aJF[36], Ft[36];
    for (int i = 0; i < 3; i++) {
        AT(J, i, i + 3) = 1.0;
        AT(J, i + 3, i) = -1.0;
    }
    tf_beam_field(b, omega, h, F);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            AT(Ft, i, j) = AT(F, j, i);
    mul6(J, F, JF);
    mul6(Ft, JF, R);
    absmul6(J, F, aJF);
    absmul6(Ft, aJF, S);
    assert_mat_close(R, J, S, tol, "F^T J F vs J");
}

static void test_beam_field_is_symplectic(void **state)
{
    (void)state;
    tf_beam b = eb_member(), t = timo_member();
    const double lam[] = {0.0, 0.3, 2.95, 3.05, 9.0, 25.0};
    for (size_t i = 0; i < sizeof lam / sizeof lam[0]; i++)
        check_symplectic(&b, omega_of_lambda(&b, lam[i], LEN), LEN, 1e-13);
    const double f[] = {0.0, 0.01, 0.5, 1.0, 1.0 + 1e-12, 1.7, 4.0};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
        check_symplectic(&t, f[i] * omega_c(&t), TLEN, 1e-13);
}

/* A of beam.h's equations of motion (s' = A s). */
static void system_matrix(const tf_beam *b, double omega, double A[36])
{
    memset(A, 0, 36 * sizeof A[0]);
    double w2 = omega * omega;
    AT(A, IU, IN) = 1.0 / b->EA;
    AT(A, IN, IU) = -b->mu * w2;
    AT(A, IW, IPSI) = 1.0;
    AT(A, IW, IT) = b->kGA > 0 ? 1.0 / b->kGA : 0.0;
    AT(A, IPSI, IM) = 1.0 / b->EI;
    AT(A, IT, IW) = -b->mu * w2;
    AT(A, IM, IPSI) = -b->rhoI * w2;
    AT(A, IM, IT) = -1.0;
}

static void check_derivative(const tf_beam *b, double omega, double h)
{
    double A[36], F[36], AF[36], S[36], D[36], Fp[4][36];
    const double st[4] = {-2, -1, 1, 2};
    double dh = 1e-3 * h;
    system_matrix(b, omega, A);
    tf_beam_field(b, omega, h, F);
    mul6(A, F, AF);
    absmul6(A, F, S);
    for (int k = 0; k < 4; k++)
        tf_beam_field(b, omega, h + st[k] * dh, Fp[k]);
    for (int i = 0; i < 36; i++) { /* 5-point stencil, error O(dh^4) */
        D[i] = (Fp[0][i] - 8.0 * Fp[1][i] + 8.0 * Fp[2][i] - Fp[3][i]) / (12.0 * dh);
        S[i] += fabs(F[i]) / h; /* the stencil's rounding is ~1e-13 |F|/h */
    }
    assert_mat_close(D, AF, S, 1e-9, "dF/dh vs A F");
}

static void test_beam_field_derivative_is_A_times_F(void **state)
{
    (void)state;
    tf_beam b = eb_member(), t = timo_member();
    const double lam[] = {0.2, 1.7, 3.0, 4.4};
    for (size_t i = 0; i < sizeof lam / sizeof lam[0]; i++)
        check_derivative(&b, omega_of_lambda(&b, lam[i], LEN), LEN);
    const double f[] = {0.05, 0.8, 1.0, 1.2};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
        check_derivative(&t, f[i] * omega_c(&t), 0.3 * TLEN);
}

/* No jump at a switch: on five points x0 (1 + k eps), k = -2..2, straddling
 * it (x = omega or h), every second difference of F stays below tol times
 * the entries' scale |F(h/2)| |F(h/2)| (a smooth F gives ~ F'' eps^2). */
static void check_no_jump(const tf_beam *b, double w0, double h0, int vary_h, double tol)
{
    double Fk[5][36], Fh[36], S[36];
    const double eps = 1e-13;
    for (int k = 0; k < 5; k++) {
        double f = 1.0 + (k - 2) * eps;
        tf_beam_field(b, vary_h ? w0 : w0 * f, vary_h ? h0 * f : h0, Fk[k]);
    }
    tf_beam_field(b, w0, 0.5 * h0, Fh);
    absmul6(Fh, Fh, S);
    for (int k = 1; k < 4; k++)
        for (int i = 0; i < 36; i++) {
            double d2 = Fk[k - 1][i] - 2.0 * Fk[k][i] + Fk[k + 1][i];
            if (!(fabs(d2) <= tol * S[i]))
                fail_msg("jump at omega = %.17g, h = %.17g: entry (%d,%d) second difference "
                         "%.3g, scale %.3g", w0, h0, i % 6, i / 6, d2, S[i]);
        }
}

static void test_beam_field_is_continuous_across_series_switches(void **state)
{
    (void)state;
    tf_beam b = eb_member();
    /* beta h = 3 (phi, chi series), beta h/2 = 1e-4 and beta h = 1e-4
     * (sinc, shc series) */
    const double sw[] = {3.0, 2e-4, 1e-4};
    for (size_t i = 0; i < sizeof sw / sizeof sw[0]; i++) {
        double w = omega_of_lambda(&b, sw[i], LEN);
        check_no_jump(&b, w, LEN, 0, 1e-14);
        check_no_jump(&b, w, LEN, 1, 1e-14);
    }
    /* Timoshenko: across omega_c (z1 changes sign: the two forms of the
     * coefficients meet) and above it where b h = 1 (switch in s1). */
    tf_beam t = timo_member();
    double wc = omega_c(&t);
    check_no_jump(&t, wc, TLEN, 0, 1e-13);
    check_no_jump(&t, wc, 0.01 * TLEN, 0, 1e-14);
    {
        double w = 1.3 * wc, m = t.mu * w * w, j = t.rhoI * w * w;
        double s = 1.0 / t.kGA, e = 1.0 / t.EI, p = s * m + j * e;
        double D = hypot(s * m - j * e, 2.0 * sqrt(m * e)), bb = sqrt(0.5 * (p + D));
        check_no_jump(&t, w, 1.0 / bb, 1, 1e-14);
    }
}

/* Cantilever (clamped at x = 0, free at x = L): s(0) = (0, 0, 0, N0, T0, M0),
 * T(L) = M(L) = 0: det [F_TT F_TM; F_MT F_MM] = 0. */
typedef struct {
    tf_beam b;
    double L;
} member_par;

static double cantilever_det(double lam, void *vp)
{
    const member_par *p = vp;
    double F[36];
    tf_beam_field(&p->b, omega_of_lambda(&p->b, lam, p->L), p->L, F);
    return AT(F, IT, IT) * AT(F, IM, IM) - AT(F, IT, IM) * AT(F, IM, IT);
}

/* Roots of cos(lambda) cosh(lambda) = 1 (clamped-clamped, free-free) and
 * = -1 (cantilever), e.g. Blevins, "Formulas for natural frequency and mode
 * shape" (1979), table 8-1; digits checked with 30-digit mpmath findroot. */
static const double CC_ROOTS[8] = {4.730040744862704, 7.853204624095838, 10.99560783800167,
                                   14.13716549125746, 17.27875965739948, 20.42035224562606,
                                   23.56194490204046, 26.70353755550819};
static const double CANT_ROOTS[6] = {1.8751040687119611, 4.6940911329741746,
                                     7.8547574382376126, 10.995540734875467,
                                     14.137168391046471, 17.278759532088234};

static void test_beam_cantilever_matches_closed_form_first_five_modes(void **state)
{
    (void)state;
    /* the single transfer product loses ~0.43 lambda digits (docs/method.md);
     * measured: 4e-16, 2e-15, 7e-15, 3e-13, 2e-11 */
    const double tol[5] = {1e-14, 1e-14, 1e-13, 1e-11, 5e-10};
    member_par p = {eb_member(), LEN};
    for (int n = 0; n < 5; n++) {
        double r = brent(cantilever_det, &p, CANT_ROOTS[n] - 0.05, CANT_ROOTS[n] + 0.05);
        assert_close(r, CANT_ROOTS[n], tol[n], 0.0);
    }
}

/* Pinned-pinned: w(0) = M(0) = 0, unknowns psi0, T0 (and axial); w(L) = M(L) = 0. */
static double pinned_det_omega(double omega, void *vp)
{
    const member_par *p = vp;
    double F[36];
    tf_beam_field(&p->b, omega, p->L, F);
    return AT(F, IW, IPSI) * AT(F, IM, IT) - AT(F, IW, IT) * AT(F, IM, IPSI);
}

static double axial_fixed_free(double omega, void *vp)
{
    const member_par *p = vp;
    double F[36];
    tf_beam_field(&p->b, omega, p->L, F);
    return AT(F, IN, IN); /* u(0) = 0, N(L) = F_NN N0 = 0 */
}

static void test_beam_pinned_bending_and_fixed_free_axial_match_closed_forms(void **state)
{
    (void)state;
    member_par p = {eb_member(), LEN};
    double c = sqrt(p.b.EA / p.b.mu);
    for (int n = 1; n <= 5; n++) {
        /* Euler-Bernoulli pinned-pinned: beta L = n pi. */
        double w = omega_of_lambda(&p.b, n * TF_PI, LEN);
        double r = brent(pinned_det_omega, &p, w * 0.99, w * 1.01);
        assert_close(r, w, 1e-10, 0.0); /* measured 7e-16 .. 2e-11 (n = 5) */
        /* rod fixed-free: omega = (2n - 1) pi c/(2L). */
        double wa = (2 * n - 1) * TF_PI * c / (2.0 * LEN);
        double ra = brent(axial_fixed_free, &p, wa * 0.99, wa * 1.01);
        assert_close(ra, wa, 1e-14, 0.0);
    }
}

/* ---------------------------------------------------------------------------
 * Dynamic stiffness.
 * ------------------------------------------------------------------------- */

/* Static stiffness, Timoshenko included (Przemieniecki, "Theory of matrix
 * structural analysis", 1968, sec. 5.6), phi = 12 EI/(kGA L^2). */
static void static_stiffness(const tf_beam *b, double L, double K[36])
{
    memset(K, 0, 36 * sizeof K[0]);
    double ph = b->kGA > 0 ? 12.0 * b->EI / (b->kGA * L * L) : 0.0;
    double c = b->EI / (1.0 + ph);
    double k11 = 12 * c / (L * L * L), k12 = 6 * c / (L * L), k22 = (4 + ph) * c / L,
           k24 = (2 - ph) * c / L;
    const int d[4] = {1, 2, 4, 5};
    const double kb[4][4] = {{k11, k12, -k11, k12},
                             {k12, k22, -k12, k24},
                             {-k11, -k12, k11, -k12},
                             {k12, k24, -k12, k22}};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            AT(K, d[i], d[j]) = kb[i][j];
    AT(K, 0, 0) = AT(K, 3, 3) = b->EA / L;
    AT(K, 0, 3) = AT(K, 3, 0) = -b->EA / L;
}

/* Scale of entry (i, j) of a stiffness matrix: sqrt(K_ii K_jj) of the static one. */
static void stiffness_scale(const tf_beam *b, double L, double S[36])
{
    double K0[36];
    static_stiffness(b, L, K0);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            AT(S, i, j) = sqrt(AT(K0, i, i) * AT(K0, j, j));
}

static void test_beam_dsm_tends_to_static_stiffness(void **state)
{
    (void)state;
    tf_beam bs[2] = {eb_member(), timo_member()};
    double Ls[2] = {LEN, TLEN};
    for (int k = 0; k < 2; k++) {
        double K[36], K0[36];
        static_stiffness(&bs[k], Ls[k], K0);
        tf_beam_dsm(&bs[k], 0.0, Ls[k], K);
        for (int i = 0; i < 36; i++)
            assert_close(K[i], K0[i], 1e-14, 0.0);
        tf_beam_dsm(&bs[k], 1e-6, Ls[k], K); /* lambda ~ 1e-5 */
        for (int i = 0; i < 36; i++)
            assert_close(K[i], K0[i], 1e-14, 0.0);
    }
}

static void test_beam_dsm_is_symmetric_and_finite_at_lambda_500(void **state)
{
    (void)state;
    tf_beam b = eb_member(), t = timo_member();
    const double lam[] = {0.3, 1.4999, 1.5, 7.2, 19.99, 20.01, 500.0, 1234.5};
    for (size_t n = 0; n < sizeof lam / sizeof lam[0]; n++) {
        double K[36], Kt[36];
        tf_beam_dsm(&b, omega_of_lambda(&b, lam[n], LEN), LEN, K);
        tf_beam_dsm(&t, omega_of_lambda(&t, lam[n], TLEN), TLEN, Kt);
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) {
                assert_true(isfinite(AT(K, i, j)));
                assert_true(isfinite(AT(Kt, i, j)));
                assert_true(AT(K, i, j) == AT(K, j, i));
                assert_true(AT(Kt, i, j) == AT(Kt, j, i));
            }
    }
    /* at lambda = 500 the EB entries are the asymptotic forms
     * (tanh = 1, sech = 0): k22 = EI b (sin - cos)/(-cos) */
    double K[36], lm = 500.0, beta = lm / LEN;
    tf_beam_dsm(&b, omega_of_lambda(&b, lm, LEN), LEN, K);
    assert_close(AT(K, 2, 2), b.EI * beta * (sin(lm) - cos(lm)) / (-cos(lm)), 1e-11, 0.0);
    assert_close(AT(K, 1, 4), -b.EI * beta * beta * beta * 1.0 / (-cos(lm)), 1e-11, 0.0);
}

/* K from the field matrix blocks (beam.h sign convention), 3x3 inverse by
 * GSL: K = [Fdf^-1 Fdd, -Fdf^-1; Ffd - Fff Fdf^-1 Fdd, Fff Fdf^-1]. */
static void dsm_from_field(const double F[36], double K[36])
{
    gsl_matrix *df = gsl_matrix_alloc(3, 3), *G = gsl_matrix_alloc(3, 3);
    gsl_permutation *p = gsl_permutation_alloc(3);
    int sg;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            gsl_matrix_set(df, i, j, AT(F, i, j + 3));
    gsl_linalg_LU_decomp(df, p, &sg);
    gsl_linalg_LU_invert(df, p, G);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double kaa = 0, kbb = 0, gfd = 0;
            for (int k = 0; k < 3; k++) {
                kaa += gsl_matrix_get(G, i, k) * AT(F, k, j);
                kbb += AT(F, i + 3, k + 3) * gsl_matrix_get(G, k, j);
            }
            for (int k = 0; k < 3; k++)
                for (int l = 0; l < 3; l++)
                    gfd += AT(F, i + 3, k + 3) * gsl_matrix_get(G, k, l) * AT(F, l, j);
            AT(K, i, j) = kaa;
            AT(K, i, j + 3) = -gsl_matrix_get(G, i, j);
            AT(K, i + 3, j) = AT(F, i + 3, j) - gfd;
            AT(K, i + 3, j + 3) = kbb;
        }
    gsl_permutation_free(p);
    gsl_matrix_free(G);
    gsl_matrix_free(df);
}

static void test_beam_dsm_matches_field_matrix_blocks(void **state)
{
    (void)state;
    tf_beam b = eb_member();
    double S[36];
    stiffness_scale(&b, LEN, S);
    const double lam[] = {0.07, 0.9, 1.49, 1.51, 2.6, 4.0, 5.9};
    for (size_t n = 0; n < sizeof lam / sizeof lam[0]; n++) {
        double F[36], K[36], KF[36], sc[36];
        double w = omega_of_lambda(&b, lam[n], LEN);
        tf_beam_field(&b, w, LEN, F);
        dsm_from_field(F, KF);
        tf_beam_dsm(&b, w, LEN, K);
        for (int i = 0; i < 36; i++)
            sc[i] = S[i] + fabs(KF[i]);
        assert_mat_close(K, KF, sc, 1e-12, "EB dsm vs field blocks");
    }
    /* Timoshenko: the exponential-basis route (a L > 1.2) and the field route */
    tf_beam t = timo_member();
    stiffness_scale(&t, TLEN, S);
    const double f[] = {1e-4, 0.004, 0.01, 0.03, 0.2, 0.7, 0.999, 1.0, 1.001, 1.4, 2.2};
    for (size_t n = 0; n < sizeof f / sizeof f[0]; n++) {
        double F[36], K[36], KF[36], sc[36];
        double w = f[n] * omega_c(&t);
        tf_beam_field(&t, w, TLEN, F);
        dsm_from_field(F, KF);
        tf_beam_dsm(&t, w, TLEN, K);
        for (int i = 0; i < 36; i++)
            sc[i] = S[i] + fabs(KF[i]);
        assert_mat_close(K, KF, sc, 1e-10, "Timoshenko dsm vs field blocks");
    }
}

/* DSM analogue of check_no_jump: second differences over omega0 (1 + k eps). */
static void check_dsm_no_jump(const tf_beam *b, double w0, double L, double tol)
{
    double Kk[5][36], S[36];
    const double eps = 1e-13;
    stiffness_scale(b, L, S);
    for (int k = 0; k < 5; k++)
        tf_beam_dsm(b, w0 * (1.0 + (k - 2) * eps), L, Kk[k]);
    for (int k = 1; k < 4; k++)
        for (int i = 0; i < 36; i++) {
            double d2 = Kk[k - 1][i] - 2.0 * Kk[k][i] + Kk[k + 1][i];
            double sc = S[i] + fabs(Kk[k][i]);
            if (!(fabs(d2) <= tol * sc))
                fail_msg("dsm jump at omega = %.17g: entry (%d,%d) second difference %.3g, "
                         "scale %.3g", w0, i % 6, i / 6, d2, sc);
        }
}

static void test_beam_dsm_is_continuous_across_its_switches(void **state)
{
    (void)state;
    /* EB: lambda = 1.5 (series / closed form), 20 (form of (sinh - sin)/cosh);
     * the axial part is made stiff so that no axial pole is near (it would
     * make the second differences sensitive to the rounding of omega) */
    tf_beam b = eb_member();
    b.EA *= 1e6;
    check_dsm_no_jump(&b, omega_of_lambda(&b, 1.5, LEN), LEN, 1e-14);
    /* at lambda = 20 the entries' sensitivity to the rounding of beta
     * (~20 ulp per ulp) sets the noise floor */
    check_dsm_no_jump(&b, omega_of_lambda(&b, 20.0, LEN), LEN, 2e-13);
    /* Timoshenko: hyperbolic wave number a L = 1.2 (field-block route /
     * exponential route), found by bisection on omega */
    tf_beam t = timo_member();
    t.EA *= 1e6;
    double lo = 1e-4, hi = 0.5;
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi), w = mid * omega_c(&t);
        double m = t.mu * w * w, j = t.rhoI * w * w, s = 1 / t.kGA, e = 1 / t.EI;
        double p = s * m + j * e, D = hypot(s * m - j * e, 2 * sqrt(m * e));
        double a = sqrt(m * e * (1 - s * j) / (0.5 * (p + D)));
        if (a * TLEN > 1.2) hi = mid; else lo = mid;
    }
    check_dsm_no_jump(&t, lo * omega_c(&t), TLEN, 1e-14);
    /* and across omega_c (field-block route on both sides) */
    check_dsm_no_jump(&t, omega_c(&t), TLEN, 1e-13);
}

/* W-W count J = J0 + s{K} for a member clamped at A (dofs at B free) and for
 * a free-free member (all six dofs). */
static size_t ww_cantilever(const tf_beam *b, double w, double L)
{
    double K[36];
    tf_beam_dsm(b, w, L, K);
    return tf_beam_cc_count(b, w, L) + neg_eigs(&AT(K, 3, 3), 3, 6);
}

static size_t ww_free_free(const tf_beam *b, double w, double L)
{
    double K[36];
    tf_beam_dsm(b, w, L, K);
    return tf_beam_cc_count(b, w, L) + neg_eigs(K, 6, 6);
}

static size_t count_below(const double *v, size_t n, double x)
{
    size_t c = 0;
    for (size_t i = 0; i < n; i++)
        c += v[i] < x;
    return c;
}

static void test_beam_dsm_cantilever_and_free_free_counts_match_closed_forms(void **state)
{
    (void)state;
    /* cantilever: bending cos cosh = -1, axial omega = (2n-1) pi c/(2L);
     * free-free: 3 rigid-body modes, bending cos cosh = 1 (elastic),
     * axial n pi c/L (Blevins, tables 8-1 and 8-16). */
    tf_beam b = eb_member();
    double c = sqrt(b.EA / b.mu);
    double ax_cant[40], ax_ff[40];
    for (int n = 0; n < 40; n++) {
        ax_cant[n] = (2 * n + 1) * TF_PI * c / (2 * LEN);
        ax_ff[n] = (n + 1) * TF_PI * c / LEN;
    }
    double cant_w[6], ff_w[8];
    for (int n = 0; n < 6; n++)
        cant_w[n] = omega_of_lambda(&b, CANT_ROOTS[n], LEN);
    for (int n = 0; n < 8; n++)
        ff_w[n] = omega_of_lambda(&b, CC_ROOTS[n], LEN);
    for (int n = 0; n < 6; n++)
        for (int sd = -1; sd <= 1; sd += 2) {
            double w = cant_w[n] * (1 + sd * 1e-9);
            size_t want = count_below(cant_w, 6, w) + count_below(ax_cant, 40, w);
            assert_int_equal(ww_cantilever(&b, w, LEN), want);
        }
    for (int n = 0; n < 7; n++)
        for (int sd = -1; sd <= 1; sd += 2) {
            /* the free-free frequencies coincide with clamped-clamped ones
             * (poles of K): a zero eigenvalue next to a huge one is resolved
             * only some 1e-8 away */
            double w = ff_w[n] * (1 + sd * 1e-6);
            size_t want = 3 + count_below(ff_w, 8, w) + count_below(ax_ff, 40, w);
            assert_int_equal(ww_free_free(&b, w, LEN), want);
        }
    /* and the cantilever roots of det K_BB (bending block) by bisection */
    for (int n = 0; n < 2; n++) {
        double lo = CANT_ROOTS[n] - 0.01, hi = CANT_ROOTS[n] + 0.01, K[36];
        tf_beam_dsm(&b, omega_of_lambda(&b, lo, LEN), LEN, K);
        int slo = AT(K, 4, 4) * AT(K, 5, 5) - AT(K, 4, 5) * AT(K, 5, 4) < 0;
        for (int it = 0; it < 100; it++) {
            double mid = 0.5 * (lo + hi);
            tf_beam_dsm(&b, omega_of_lambda(&b, mid, LEN), LEN, K);
            int sm = AT(K, 4, 4) * AT(K, 5, 5) - AT(K, 4, 5) * AT(K, 5, 4) < 0;
            if (sm == slo) lo = mid; else hi = mid;
        }
        assert_close(0.5 * (lo + hi), CANT_ROOTS[n], 1e-13, 0.0);
    }
}

/* ---------------------------------------------------------------------------
 * Clamped-clamped counts.
 * ------------------------------------------------------------------------- */

static void test_beam_cc_count_matches_closed_forms_below_and_above_each(void **state)
{
    (void)state;
    /* bending roots of cos cosh = 1 (Blevins table 8-1); axial n pi c/L */
    tf_beam b = eb_member();
    double c = sqrt(b.EA / b.mu);
    double ax[60], bw[8];
    for (int n = 0; n < 60; n++)
        ax[n] = (n + 1) * TF_PI * c / LEN;
    for (int n = 0; n < 8; n++)
        bw[n] = omega_of_lambda(&b, CC_ROOTS[n], LEN);
    assert_int_equal(tf_beam_cc_count(&b, 0.0, LEN), 0);
    assert_int_equal(tf_beam_cc_count(&b, 1e-3, LEN), 0);
    for (int n = 0; n < 8; n++)
        for (int sd = -1; sd <= 1; sd += 2) {
            double w = bw[n] * (1 + sd * 1e-12);
            assert_int_equal(tf_beam_cc_count(&b, w, LEN),
                             count_below(bw, 8, w) + count_below(ax, 60, w));
        }
    for (int n = 0; n < 3; n++)
        for (int sd = -1; sd <= 1; sd += 2) {
            double w = ax[n] * (1 + sd * 1e-13);
            tf_beam rod = b; /* make bending irrelevant: very stiff */
            rod.EI = b.EI * 1e12;
            assert_int_equal(tf_beam_cc_count(&rod, w, LEN), count_below(ax, 60, w));
        }
    /* at the pinned-pinned frequencies lambda = n pi, where i jumps, the
     * count does not move */
    for (int n = 1; n <= 8; n++) {
        double w = omega_of_lambda(&b, n * TF_PI, LEN);
        size_t c0 = tf_beam_cc_count(&b, w * (1 - 1e-15), LEN);
        assert_int_equal(tf_beam_cc_count(&b, w, LEN), c0);
        assert_int_equal(tf_beam_cc_count(&b, w * (1 + 1e-15), LEN), c0);
    }
    /* large lambda: i - (1 - (-1)^i sgn)/2 stays right (roots ~ (n + 1/2) pi) */
    double lam = 1000.3;
    size_t want = (size_t)floor(lam / TF_PI - 0.5); /* (n+1/2) pi < lam, n >= 1 */
    tf_beam rodless = b;
    rodless.EA = b.EA * 1e12;
    assert_int_equal(tf_beam_cc_count(&rodless, omega_of_lambda(&b, lam, LEN), LEN), want);
}

/* Timoshenko pinned-pinned, mode n, a = n pi/L (Timoshenko 1921; e.g. Han,
 * Benaroya & Wei 1999, J. Sound Vib. 225(5) 935-988, eq. for the hinged
 * beam): with W = omega^2,
 *   mu rhoI W^2 - W (mu EI a^2 + mu kGA + rhoI kGA a^2) + kGA EI a^4 = 0.
 * Derivation: w = sin(ax), psi = Psi cos(ax) in kGA(w'' - psi') + mu W w = 0,
 * EI psi'' + kGA(w' - psi) + rhoI W psi = 0.  Returns the two roots. */
static void timo_pinned(const tf_beam *b, double a, double L, double *w1, double *w2)
{
    (void)L;
    double A = b->mu * b->rhoI, B = b->mu * b->EI * a * a + b->mu * b->kGA + b->rhoI * b->kGA * a * a;
    double C = b->kGA * b->EI * a * a * a * a;
    double sq = sqrt(B * B - 4 * A * C);
    *w1 = sqrt(2 * C / (B + sq));
    *w2 = sqrt((B + sq) / (2 * A));
}

static void test_beam_timoshenko_pinned_matches_two_spectrum_closed_form(void **state)
{
    (void)state;
    member_par p = {timo_member(), TLEN};
    double wc = omega_c(&p.b);
    for (int n = 0; n <= 5; n++) {
        double w1, w2;
        timo_pinned(&p.b, n * TF_PI / TLEN, TLEN, &w1, &w2);
        if (n > 0) {
            double r = brent(pinned_det_omega, &p, w1 * (1 - 1e-4), w1 * (1 + 1e-4));
            assert_close(r, w1, 1e-10, 0.0);
        }
        if (n == 0)
            assert_close(w2, wc, 1e-15, 0.0); /* the uniform-rotation shear mode */
        double r2 = brent(pinned_det_omega, &p, w2 * (1 - 1e-4), w2 * (1 + 1e-4));
        assert_close(r2, w2, 1e-10, 0.0);
    }
}

static void test_beam_timoshenko_tends_to_euler_bernoulli_when_slender(void **state)
{
    (void)state;
    /* pinned-pinned fundamental from the field matrix vs EB pi^2 sqrt(EI/mu)/L^2;
     * first-order correction -(pi r/L)^2 (1 + E/(kG))/2 (Timoshenko 1921) */
    double G = E_ / (2 * (1 + NU));
    double prev = 1.0;
    for (int k = 0; k < 4; k++) {
        double d = TD / pow(10.0, k); /* L/r = 21.6, 216, 2157, 21570 */
        member_par p = {timo_member_d(d), TLEN};
        double web = omega_of_lambda(&p.b, TF_PI, TLEN);
        double r = brent(pinned_det_omega, &p, web * 0.8, web * 1.01);
        double rr = d / sqrt(12.0), x = TF_PI * rr / TLEN;
        double pred = -0.5 * x * x * (1 + E_ / (KAPPA * G));
        double dev = r / web - 1.0;
        assert_close(dev, pred, 0.02 + 5.0 * x * x, 1e-13); /* + O(x^4) */
        assert_true(fabs(dev) < prev);
        prev = fabs(dev);
        /* and the DSM approaches the EB one */
        tf_beam eb = p.b;
        eb.kGA = 0;
        eb.rhoI = 0;
        double K[36], Ke[36], S[36];
        double w = 0.77 * web;
        tf_beam_dsm(&p.b, w, TLEN, K);
        tf_beam_dsm(&eb, w, TLEN, Ke);
        stiffness_scale(&eb, TLEN, S);
        assert_mat_close(K, Ke, S, 200.0 * x * x + 1e-13, "Timoshenko -> EB dsm");
    }
}

static void test_beam_timoshenko_field_is_continuous_at_cutoff(void **state)
{
    (void)state;
    tf_beam t = timo_member();
    double wc = omega_c(&t);
    double Fm[36], F0[36], Fp[36], S[36];
    tf_beam_field(&t, wc * (1 - 1e-9), TLEN, Fm);
    tf_beam_field(&t, wc, TLEN, F0);
    tf_beam_field(&t, wc * (1 + 1e-9), TLEN, Fp);
    double A[36];
    system_matrix(&t, wc, A);
    absmul6(A, F0, S); /* slope scale: dF/domega ~ (2/omega) |A F| h */
    for (int i = 0; i < 36; i++) {
        double sc = fabs(F0[i]) + S[i] * TLEN;
        assert_close(Fm[i], F0[i], 0.0, 1e-7 * sc);
        assert_close(Fp[i], F0[i], 0.0, 1e-7 * sc);
    }
    assert_close(det_field(&t, wc, TLEN, F0), 1.0, 1e-12, 0.0);
    check_group(&t, wc, 0.41 * TLEN, 0.59 * TLEN, 1e-12);
    check_symplectic(&t, wc, TLEN, 1e-13);
}

/* clamped-clamped frequency equation det [F_wT F_wM; F_psiT F_psiM] = 0 */
static double cc_det(const tf_beam *b, double w, double L)
{
    double F[36];
    tf_beam_field(b, w, L, F);
    return AT(F, IW, IT) * AT(F, IPSI, IM) - AT(F, IW, IM) * AT(F, IPSI, IT);
}

static void check_timo_cc_count(const tf_beam *t, double L, double wmax, int npts)
{
    /* scan the entire function cc_det for sign changes; at every grid point
     * the bending part of J0 must equal the number found so far */
    tf_beam rodless = *t;
    rodless.EA = t->EA * 1e12; /* push the axial cc frequencies away */
    double prev = cc_det(t, wmax / npts * 0.5, L);
    size_t found = 0, checked = 0;
    for (int k = 1; k <= npts; k++) {
        double w = wmax * (k - 0.5) / npts;
        double d = cc_det(t, w, L);
        if ((d < 0) != (prev < 0))
            found++;
        prev = d;
        size_t J = tf_beam_cc_count(&rodless, w, L);
        if (J != found)
            fail_msg("cc count at omega = %.10g: %zu, scan finds %zu", w, J, found);
        checked++;
    }
    assert_true(found >= 5);
    assert_int_equal(checked, npts);
}

static void test_beam_timoshenko_cc_count_matches_frequency_equation(void **state)
{
    (void)state;
    tf_beam t = timo_member();
    double wc = omega_c(&t);
    check_timo_cc_count(&t, TLEN, 2.5 * wc, 6000);
    check_timo_cc_count(&t, 3.1 * TLEN, 1.3 * wc, 6000);
    /* just below and above omega_c and the pinned-pinned frequencies, where
     * J_pp and s{K_psipsi} jump together */
    tf_beam rodless = t;
    rodless.EA = t.EA * 1e12;
    size_t a = tf_beam_cc_count(&rodless, wc * (1 - 1e-9), TLEN);
    assert_int_equal(tf_beam_cc_count(&rodless, wc * (1 + 1e-9), TLEN), a);
    for (int n = 1; n <= 4; n++) {
        double w1, w2;
        timo_pinned(&t, n * TF_PI / TLEN, TLEN, &w1, &w2);
        size_t c1 = tf_beam_cc_count(&rodless, w1 * (1 - 1e-9), TLEN);
        assert_int_equal(tf_beam_cc_count(&rodless, w1 * (1 + 1e-9), TLEN), c1);
        size_t c2 = tf_beam_cc_count(&rodless, w2 * (1 - 1e-9), TLEN);
        assert_int_equal(tf_beam_cc_count(&rodless, w2 * (1 + 1e-9), TLEN), c2);
    }
    /* near Euler-Bernoulli, the Timoshenko count equals the EB formula */
    tf_beam s = timo_member_d(TD / 100.0), e = s;
    e.kGA = 0;
    e.rhoI = 0;
    s.EA = e.EA = s.EA * 1e12;
    for (int n = 0; n < 6; n++)
        for (int sd = -1; sd <= 1; sd += 2) {
            double w = omega_of_lambda(&e, CC_ROOTS[n] * (1 + sd * 0.02), TLEN);
            assert_int_equal(tf_beam_cc_count(&s, w, TLEN), tf_beam_cc_count(&e, w, TLEN));
        }
}

static void test_beam_rayleigh_and_shear_beams_match_pinned_closed_forms(void **state)
{
    (void)state;
    /* Rayleigh beam (rotary inertia only, kGA = 0 means rigid in shear):
     *   omega^2 = EI a^4/(mu + rhoI a^2);
     * shear beam (no rotary inertia): omega^2 = EI a^4/(mu (1 + EI a^2/kGA)),
     * a = n pi/L (both from the Timoshenko 1921 equation in the limits). */
    tf_beam t = timo_member(), ray = t, shr = t;
    ray.kGA = 0;
    shr.rhoI = 0;
    member_par pr = {ray, TLEN}, ps = {shr, TLEN};
    for (int n = 1; n <= 5; n++) {
        double a = n * TF_PI / TLEN, a2 = a * a;
        double wr = sqrt(t.EI * a2 * a2 / (t.mu + t.rhoI * a2));
        double ws = sqrt(t.EI * a2 * a2 / (t.mu * (1 + t.EI * a2 / t.kGA)));
        assert_close(brent(pinned_det_omega, &pr, wr * (1 - 1e-4), wr * (1 + 1e-4)), wr, 1e-10, 0);
        assert_close(brent(pinned_det_omega, &ps, ws * (1 - 1e-4), ws * (1 + 1e-4)), ws, 1e-10, 0);
    }
    /* their clamped-clamped counts against the frequency equation */
    double wmax = 2.0 * omega_c(&t);
    check_timo_cc_count(&ray, TLEN, wmax, 4000);
    check_timo_cc_count(&shr, TLEN, wmax, 4000);
}

static void test_beam_timoshenko_cantilever_count_matches_field_matrix(void **state)
{
    (void)state;
    /* W-W with the Timoshenko DSM against sign changes of the cantilever
     * frequency equation from the field matrix, through omega_c */
    tf_beam t = timo_member();
    t.EA *= 1e12;
    double wmax = 2.2 * omega_c(&t);
    int npts = 4000;
    double F[36];
    tf_beam_field(&t, 0.5 * wmax / npts, TLEN, F);
    double prev = AT(F, IT, IT) * AT(F, IM, IM) - AT(F, IT, IM) * AT(F, IM, IT);
    size_t found = 0;
    for (int k = 1; k <= npts; k++) {
        double w = wmax * (k - 0.5) / npts;
        tf_beam_field(&t, w, TLEN, F);
        double d = AT(F, IT, IT) * AT(F, IM, IM) - AT(F, IT, IM) * AT(F, IM, IT);
        if ((d < 0) != (prev < 0))
            found++;
        prev = d;
        assert_int_equal(ww_cantilever(&t, w, TLEN), found);
    }
    assert_true(found >= 4);
}

static void test_beam_wave_numbers(void **state)
{
    (void)state;
    tf_beam b = eb_member();
    double w = 1234.5;
    double beta = tf_beam_beta(&b, w);
    assert_close(beta * beta * beta * beta, b.mu * w * w / b.EI, 1e-15, 0.0);
    assert_close(tf_beam_kaxial(&b, w), w * sqrt(b.mu / b.EA), 1e-15, 0.0);
    assert_close(tf_beam_beta(&b, -w), beta, 0.0, 0.0);
    assert_close(tf_beam_beta(&b, 0.0), 0.0, 0.0, 0.0);
}

/* ---------------------------------------------------------------------------
 * Beam-columns (tf_beam_field_pre, tf_beam_pre_no_cc_below, tf_beam_pre_seglen).
 * ------------------------------------------------------------------------- */

static void eye6(double *F)
{
    memset(F, 0, 36 * sizeof F[0]);
    for (int i = 0; i < 6; i++)
        AT(F, i, i) = 1.0;
}

/* Field matrix of [0, L] carrying n, as the product of ns segments of
 * lengths proportional to the weights wt (beam.h: x from each segment's
 * start, so every segment gets n shifted to it); S = |F_ns| ... |F_1|. */
static void pre_product(const tf_beam *b, const double n[3], double omega, double L, size_t ns,
                        const double *wt, double P[36], double S[36])
{
    double tot = 0, a = 0;
    for (size_t k = 0; k < ns; k++)
        tot += wt[k];
    eye6(P);
    eye6(S);
    for (size_t k = 0; k < ns; k++) {
        double h = L * wt[k] / tot, nk[3], F[36], T[36];
        tf_beam_pre_shift(n, a, nk);
        tf_beam_field_pre(b, nk, omega, h, F);
        mul6(F, P, T);
        memcpy(P, T, sizeof T);
        absmul6(F, S, T); /* |F| S, S >= 0 */
        memcpy(S, T, sizeof T);
        a += h;
    }
}

static void test_beam_pre_without_preload_is_bit_identical_to_field(void **state)
{
    (void)state;
    tf_beam bs[2] = {eb_member(), timo_member()};
    const double zero[3] = {0.0, 0.0, 0.0};
    const double om[4] = {0.0, 17.3, 2345.6, 4.1e5};
    const double h[3] = {LEN, -0.37 * LEN, 0.013};
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 3; j++) {
                double F[36], G[36];
                tf_beam_field(&bs[k], om[i], h[j], F);
                tf_beam_field_pre(&bs[k], zero, om[i], h[j], G);
                assert_memory_equal(F, G, sizeof F);
            }
}

/* exp(A h) for a constant preload N, Euler-Bernoulli, from the two roots
 * z = N/(2EI) +- sqrt(N^2/(4EI^2) + mu omega^2/EI) of EI z^2 - N z - mu
 * omega^2 = 0 (z = k^2, k^4 - (N/EI) k^2 - mu omega^2/EI = 0):
 * exp(A h) = c0 I + s0 A + c1 A^2 + s1 A^3 (Lagrange-Sylvester, as for
 * the plain beam), C(z) = cosh(sqrt(z) h), S(z) = sinh(sqrt(z) h)/sqrt(z). */
static void constant_pre_field(const tf_beam *b, double N, double omega, double h, double F[36])
{
    double e = 1.0 / b->EI, m = b->mu * omega * omega;
    double hs = 0.5 * N * e, dsc = sqrt(hs * hs + m * e);
    double z1 = hs + dsc, z2 = hs - dsc; /* z1 > 0 > z2 */
    double a = sqrt(z1), bb = sqrt(-z2);
    double C1 = cosh(a * h), C2 = cos(bb * h), S1 = sinh(a * h) / a, S2 = sin(bb * h) / bb;
    double D = z1 - z2;
    double c1 = (C1 - C2) / D, c0 = (z1 * C2 - z2 * C1) / D;
    double s1 = (S1 - S2) / D, s0 = (z1 * S2 - z2 * S1) / D;
    double A[36], A2[36], A3[36];
    memset(A, 0, sizeof A);
    AT(A, IU, IN) = 1.0 / b->EA;
    AT(A, IN, IU) = -m;
    AT(A, IW, IPSI) = 1.0;
    AT(A, IPSI, IM) = e;
    AT(A, IT, IW) = -m;
    AT(A, IM, IPSI) = N;
    AT(A, IM, IT) = -1.0;
    mul6(A, A, A2);
    mul6(A2, A, A3);
    const int bi[4] = {IW, IPSI, IT, IM};
    tf_beam_field(b, omega, h, F); /* the axial part; the bending part below */
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            int r = bi[i], c = bi[j];
            AT(F, r, c) = (r == c ? c0 : 0.0) + s0 * AT(A, r, c) + c1 * AT(A2, r, c) +
                          s1 * AT(A3, r, c);
        }
}

typedef struct {
    tf_beam b;
    double L, N;
    size_t ns;
} pre_member;

/* Pinned-pinned (w = M = 0 at both ends) frequency determinant of a member
 * of ns unequal segments with a constant preload. */
static double pre_pinned_det(double omega, void *vp)
{
    const pre_member *p = vp;
    const double wt[4] = {0.31, 0.27, 0.23, 0.19}, n[3] = {p->N, 0.0, 0.0};
    double P[36], S[36];
    pre_product(&p->b, n, omega, p->L, p->ns, wt, P, S);
    return AT(P, IW, IPSI) * AT(P, IM, IT) - AT(P, IW, IT) * AT(P, IM, IPSI);
}

static void test_beam_pre_constant_preload_matches_closed_forms(void **state)
{
    (void)state;
    tf_beam b = eb_member();
    double pe = TF_PI * TF_PI * b.EI / (LEN * LEN); /* pinned-pinned Euler load */
    /* the field matrix: tension and compression, low and high frequency */
    const double Nr[4] = {-0.83, -0.21, 0.37, 2.9};
    const double lam[3] = {0.3, 1.9, 3.7};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 3; j++) {
            double n[3] = {Nr[i] * pe, 0.0, 0.0}, F[36], G[36], H[36], S[36];
            double w = omega_of_lambda(&b, lam[j], LEN);
            tf_beam_field_pre(&b, n, w, LEN, F);
            constant_pre_field(&b, n[0], w, LEN, G);
            tf_beam_field_pre(&b, n, w, 0.5 * LEN, H);
            absmul6(H, H, S);
            assert_mat_close(F, G, S, 1e-13, "constant preload vs closed form");
        }
    /* pinned-pinned: omega_n^2 = (EI (n pi/L)^4 + N (n pi/L)^2)/mu */
    const double Np[4] = {-0.6, -0.95, 0.45, 3.3};
    for (int i = 0; i < 4; i++)
        for (int md = 1; md <= 3; md++) {
            pre_member p = {b, LEN, Np[i] * pe, 3};
            double k = md * TF_PI / LEN, w2 = (b.EI * k * k * k * k + p.N * k * k) / b.mu;
            if (!(w2 > 0))
                continue;
            double w = sqrt(w2);
            double r = brent(pre_pinned_det, &p, 0.99 * w, 1.01 * w);
            assert_close(r, w, 1e-12, 0.0);
        }
}

static void check_pre_split(const tf_beam *b, const double n[3], double omega, double h1, double h2,
                            double tol)
{
    double F1[36], F2[36], F12[36], P[36], S[36], n2[3];
    tf_beam_field_pre(b, n, omega, h1, F1);
    tf_beam_pre_shift(n, h1, n2);
    tf_beam_field_pre(b, n2, omega, h2, F2);
    tf_beam_field_pre(b, n, omega, h1 + h2, F12);
    mul6(F2, F1, P);
    absmul6(F2, F1, S);
    assert_mat_close(F12, P, S, tol, "F(h1+h2; n) vs F(h2; n shifted by h1) F(h1; n)");
}

static void test_beam_pre_varying_preload_splits_exactly(void **state)
{
    (void)state;
    tf_beam b = eb_member(), t = timo_member();
    const double nb[3][3] = {{-1.37e4, 6.3e4, -4.9e4}, {3.9e4, -2.2e4, 1.1e5}, {-5.1e4, 0.0, 8.7e4}};
    const double lam[4] = {0.0, 0.8, 2.6, 3.9};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++) {
            double w = omega_of_lambda(&b, lam[j], LEN);
            check_pre_split(&b, nb[i], w, 0.377 * LEN, 0.623 * LEN, 1e-13);
            check_pre_split(&b, nb[i], w, 0.9 * LEN, 0.1 * LEN, 1e-13);
            check_pre_split(&b, nb[i], w, 0.6 * LEN, -0.6 * LEN, 1e-13); /* F(-h) F(h) = I */
        }
    const double nt[2][3] = {{-3.3e5, 5.1e6, -7.7e6}, {2.9e5, -1.9e6, 8.3e6}};
    const double f[4] = {0.0, 0.01, 0.045, 1.3};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 4; j++) {
            double w = f[j] * omega_c(&t), h = j == 3 ? 0.08 * TLEN : TLEN;
            check_pre_split(&t, nt[i], w, 0.377 * h, 0.623 * h, 1e-13);
            check_pre_split(&t, nt[i], w, 0.5 * h, -0.5 * h, 1e-13);
        }
}

/* det F = 1: the system matrix of beam.h's beam-column has zero trace
 * (every diagonal entry is 0), so det exp = exp(int trace) = 1 (Liouville);
 * and F^T J F = J since J A is symmetric (A_dd, A_ff blocks as for the
 * plain member, the preload only in the symmetric A_fd block). */
static void test_beam_pre_determinant_is_one_and_field_is_symplectic(void **state)
{
    (void)state;
    tf_beam b = eb_member(), t = timo_member();
    struct {
        const tf_beam *b;
        double n[3], omega, h;
    } cs[4] = {{&b, {-1.37e4, 6.3e4, -4.9e4}, omega_of_lambda(&b, 3.1, LEN), LEN},
               {&b, {3.9e4, -2.2e4, 1.1e5}, 0.0, LEN},
               {&t, {-3.3e5, 5.1e6, -7.7e6}, 0.045 * omega_c(&t), TLEN},
               {&t, {2.9e6, -3.1e8, 4.3e9}, 1.3 * omega_c(&t), 0.08 * TLEN}};
    for (int k = 0; k < 4; k++) {
        double F[36], J[36] = {0}, JF[36], R[36], S[36], aJF[36], Ft[36];
        tf_beam_field_pre(cs[k].b, cs[k].n, cs[k].omega, cs[k].h, F);
        assert_close(det_field(cs[k].b, cs[k].omega, cs[k].h, F), 1.0, 1e-13, 0.0);
        for (int i = 0; i < 3; i++) {
            AT(J, i, i + 3) = 1.0;
            AT(J, i + 3, i) = -1.0;
        }
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++)
                AT(Ft, i, j) = AT(F, j, i);
        mul6(J, F, JF);
        mul6(Ft, JF, R);
        absmul6(J, F, aJF);
        absmul6(Ft, aJF, S);
        assert_mat_close(R, J, S, 1e-14, "beam-column F^T J F vs J");
    }
}

/* 40-digit references: python3 scripts/refs/beamcol_ref.py field
 * (mpmath 1.3, mp.dps = 40: mp.odefun integration of beam.h's state
 * equations from the identity).  Column-major like F. */
/* eb_mixed: omega = 1146.5486755650317364 rad/s, h = 0.731 m, h^2 Z = 9.97967 */
static const double REF_EB_MIXED[36] = {
    9.884912452282887e-1, 0.0, 0.0, -2.3760350435748591e+6, 0.0, 0.0,
    0.0, 5.0839953421380323, 2.3662207944877203e+1, 0.0, -4.2820503455162829e+6, 1.1231191499518563e+6,
    0.0, 1.2765263380455513, 4.9676337369579232, 0.0, -1.074305375460647e+6, 2.356017693234108e+5,
    9.6316164060423739e-9, 0.0, 0.0, 9.884912452282887e-1, 0.0, 0.0,
    0.0, -7.2038261090878701e-6, -3.3833893124497988e-5, 0.0, 5.0642101538547098, -1.3480892448500632,
    0.0, 3.3338733115498445e-5, 1.3095502540691971e-4, 0.0, -2.3278215314280535e+1, 5.1840598171352594,
};
/* eb_tension: omega = 344.79975779218956484 rad/s, h = 0.731 m, h^2 Z = 5.77383 */
static const double REF_EB_TENSION[36] = {
    9.9895735477776016e-1, 0.0, 0.0, -2.1563603134880338e+5, 0.0, 0.0,
    0.0, 1.3825743448768938, 2.2279391880978462, 0.0, -2.3169578567818034e+5, 1.0591583342027351e+5,
    0.0, 1.0859727472128421, 2.8340862926806471, 0.0, -9.576664957714152e+4, 8.1224755393052729e+4,
    9.665376061614227e-9, 0.0, 0.0, 9.9895735477776016e-1, 0.0, 0.0,
    0.0, -7.3899998458746251e-6, -3.3920722002895205e-5, 0.0, 1.378543827537231, -1.2506845181545862,
    0.0, 3.2788781656975343e-5, 1.1359372204190119e-4, 0.0, -2.1490219508587548, 3.3239389429174222,
};
/* timo_below: omega = 14789.368775283070915 rad/s, h = 0.231 m, h^2 Z = 14.895 */
static const double REF_TIMO_BELOW[36] = {
    8.1445275119313739e-1, 0.0, 0.0, -2.9304095125838666e+8, 0.0, 0.0,
    0.0, 8.0873274624760195, 1.4961269931441351e+2, 0.0, -7.193388660891257e+8, 5.1667853602736644e+7,
    0.0, 5.0538254307919876e-1, 8.5881614595480538, 0.0, -4.8262510586357823e+7, 3.1448218831549928e+6,
    1.1488725880400112e-9, 0.0, 0.0, 8.1445275119313739e-1, 0.0, 0.0,
    0.0, -1.0042004599145386e-7, -1.7384632651851673e-6, 0.0, 8.0557024132702927, -5.4631543441254751e-1,
    0.0, 1.6908486155519333e-6, 2.6824607736535123e-5, 0.0, -1.4546933121262871e+2, 8.9974641395756496,
};
/* timo_above: omega = 384523.58815735984378 rad/s, h = 0.01848 m, h^2 Z = 8.65249 */
static const double REF_TIMO_ABOVE[36] = {
    2.7948109144765883e-1, 0.0, 0.0, -1.2607854822110049e+10, 0.0, 0.0,
    0.0, -4.9561673240006381e-1, 3.1495700385002747e+1, 0.0, -6.472342900909571e+9, 8.5901413378076048e+7,
    0.0, 3.4205873538215724e-3, 4.3754752711874101e-1, 0.0, -8.3998955386527074e+7, -8.3136906785612355e+5,
    7.3120315274136215e-11, 0.0, 0.0, 2.7948109144765883e-1, 0.0, 0.0,
    0.0, 7.9162707538991805e-11, -4.2563270761203834e-9, 0.0, -4.6633433334957843e-1, -3.464466481511446e-3,
    0.0, 4.335190289700302e-9, 6.6673631039433812e-7, 0.0, -3.1469081552276111e+1, 4.3238123873053231e-1,
};

/* The four beam-column cases of the 40-digit references above: member,
 * preload (n0, n1, n2), omega, segment length, reference matrix. */
typedef struct {
    tf_beam b;
    double n[3], omega, h;
    const double *ref;
} pre_ref_case;

static void pre_ref_cases(pre_ref_case cs[4])
{
    const tf_beam b = eb_member(), t = timo_member();
    const pre_ref_case c[4] = {{b, {-1.37e4, 6.3e4, -4.9e4}, 1146.5486755650317364, 0.731, REF_EB_MIXED},
                               {b, {3.9e4, -2.2e4, 1.1e5}, 344.79975779218956484, 0.731, REF_EB_TENSION},
                               {t, {-3.3e5, 5.1e6, -7.7e6}, 14789.368775283070915, 0.231, REF_TIMO_BELOW},
                               {t, {2.9e6, -3.1e8, 4.3e9}, 384523.58815735984378, 0.01848, REF_TIMO_ABOVE}};
    memcpy(cs, c, sizeof c);
}

static void test_beam_pre_matches_40_digit_references(void **state)
{
    (void)state;
    pre_ref_case cs[4];
    pre_ref_cases(cs);
    for (int k = 0; k < 4; k++) {
        double F[36], F1[36], F2[36], S[36], n2[3];
        tf_beam_field_pre(&cs[k].b, cs[k].n, cs[k].omega, cs[k].h, F);
        /* the entries' scale |F(h/2; n shifted)| |F(h/2; n)| */
        tf_beam_field_pre(&cs[k].b, cs[k].n, cs[k].omega, 0.5 * cs[k].h, F1);
        tf_beam_pre_shift(cs[k].n, 0.5 * cs[k].h, n2);
        tf_beam_field_pre(&cs[k].b, n2, cs[k].omega, 0.5 * cs[k].h, F2);
        absmul6(F2, F1, S);
        /* measured: every entry within 1.2e-15 of itself, 9.6e-16 of the scale */
        assert_mat_close(F, cs[k].ref, S, 1e-13, "beam-column vs 40-digit reference");
    }
}

/* tf_beam_field_pre2 (two segments from one series about their common
 * end) against the same references: the first of the pair [0, h] with n,
 * and the second of the pair started at -h, so that it is [0, h] with n. */
static void test_beam_pre_pair_matches_40_digit_references(void **state)
{
    (void)state;
    pre_ref_case cs[4];
    pre_ref_cases(cs);
    for (int k = 0; k < 4; k++) {
        double F[36], G[36], X[36], F1[36], F2[36], S[36], n2[3], nb[3];
        tf_beam_field_pre(&cs[k].b, cs[k].n, cs[k].omega, 0.5 * cs[k].h, F1);
        tf_beam_pre_shift(cs[k].n, 0.5 * cs[k].h, n2);
        tf_beam_field_pre(&cs[k].b, n2, cs[k].omega, 0.5 * cs[k].h, F2);
        absmul6(F2, F1, S);
        tf_beam_field_pre2(&cs[k].b, cs[k].n, cs[k].omega, cs[k].h, F, X);
        assert_mat_close(F, cs[k].ref, S, 1e-13, "first of a pair vs 40-digit reference");
        tf_beam_pre_shift(cs[k].n, -cs[k].h, nb);
        tf_beam_field_pre2(&cs[k].b, nb, cs[k].omega, cs[k].h, X, G);
        assert_mat_close(G, cs[k].ref, S, 1e-13, "second of a pair vs 40-digit reference");
    }
}

/* The rotating cantilever (clamped root x = 0, free tip, spin Omega about
 * the root, geometric stiffness only): N0(x) = mu Omega^2 (L^2 - x^2)/2.
 * Frequency determinant: the (T, M) rows of the 8-segment product over its
 * (T, M) columns (w = psi = 0 at the root, T = M = 0 at the tip). */
typedef struct {
    tf_beam b;
    double L, Om;
} spin_member;

static double spin_det(double omega, void *vp)
{
    const spin_member *p = vp;
    const double wt[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    double n[3] = {0.5 * p->b.mu * p->Om * p->Om * p->L * p->L, 0.0, -0.5 * p->b.mu * p->Om * p->Om};
    double P[36], S[36];
    pre_product(&p->b, n, omega, p->L, 8, wt, P, S);
    return AT(P, IT, IT) * AT(P, IM, IM) - AT(P, IT, IM) * AT(P, IM, IT);
}

/* lambda = Omega sqrt(mu L^4/EI) and omega sqrt(mu L^4/EI) of the first three
 * modes.  REF: python3 scripts/refs/beamcol_ref.py cantilever (mpmath,
 * 30 digits, mp.odefun + secant on the same determinant).  PUB: the
 * 4-decimal values of Wright, Smith, Thresher & Wang (1982), J. Appl. Mech.
 * 49, 197-202, Table 1 (also in Hodges & Rutkowski 1981, AIAA J. 19,
 * 1459-1466), hub radius 0, as they are commonly quoted in the later
 * literature: the paper itself could not be consulted when this test was
 * written, so PUB is a transcription, checked only in that it equals REF
 * rounded to 4 decimals (REF is the authority here). */
static const double SPIN_LAM[8] = {0, 1, 2, 3, 4, 5, 10, 12};
static const double SPIN_REF[8][3] = {
    {3.5160152685001511834, 22.034491564666769905, 61.697214413549101966},
    {3.6816468139579564143, 22.18101115058283174, 61.841762587159877658},
    {4.1373195730253577942, 22.614921956504050119, 62.273184105671616562},
    {4.7972785323630774928, 23.320263674295943453, 62.984967480682777692},
    {5.5850014208848151189, 24.273349394448702698, 63.966760493114902231},
    {6.4495447485686512342, 25.446080358048940773, 65.205040521861505591},
    {11.202327762221333321, 33.640365854213439534, 74.649294596978190732},
    {13.170150487506176804, 37.603112331191865581, 79.614478489457206781},
};
static const double SPIN_PUB[8][3] = {
    {3.5160, 22.0345, 61.6972}, {3.6816, 22.1810, 61.8418}, {4.1373, 22.6149, 62.2732},
    {4.7973, 23.3203, 62.9850}, {5.5850, 24.2733, 63.9668}, {6.4495, 25.4461, 65.2050},
    {11.2023, 33.6404, 74.6493}, {13.1702, 37.6031, 79.6145}};

static void test_beam_pre_rotating_cantilever_matches_southwell_table(void **state)
{
    (void)state;
    spin_member p = {eb_member(), LEN, 0.0};
    double sc = sqrt(p.b.EI / (p.b.mu * LEN * LEN * LEN * LEN)); /* rad/s per unit */
    for (int i = 0; i < 8; i++) {
        p.Om = SPIN_LAM[i] * sc;
        for (int md = 0; md < 3; md++) {
            double ref = SPIN_REF[i][md] * sc;
            double r = brent(spin_det, &p, 0.997 * ref, 1.003 * ref) / sc;
            assert_close(r, SPIN_REF[i][md], 1e-12, 0.0); /* measured <= 3e-14 */
            assert_close(r, SPIN_PUB[i][md], 0.0, 0.5e-4);
        }
    }
}

/* Clamped-clamped determinant of [0, h] (the (w, psi) rows over the (T, M)
 * columns of a 4-segment product) with the preload n. */
typedef struct {
    tf_beam b;
    double n[3], h, omega;
} cc_seg;

static double cc_det_omega(double omega, void *vp)
{
    const cc_seg *p = vp;
    const double wt[4] = {1, 1, 1, 1};
    double P[36], S[36];
    pre_product(&p->b, p->n, omega, p->h, 4, wt, P, S);
    return AT(P, IW, IT) * AT(P, IPSI, IM) - AT(P, IW, IM) * AT(P, IPSI, IT);
}

/* First root of cc_det_omega above 0: the first sign change on a 0.5 %
 * grid from lo, refined. */
static double first_cc_root(cc_seg *p, double lo)
{
    double a = lo, fa = cc_det_omega(a, p);
    for (int it = 0; it < 2000; it++) {
        double b2 = a * 1.005, fb = cc_det_omega(b2, p);
        if ((fa < 0) != (fb < 0))
            return brent(cc_det_omega, p, a, b2);
        a = b2;
        fa = fb;
    }
    fail_msg("no clamped-clamped root found");
    return 0;
}

static void test_beam_pre_certificate_bounds_the_first_clamped_clamped_frequency(void **state)
{
    (void)state;
    tf_beam bs[2] = {eb_member(), timo_member()};
    const double hs[2] = {0.5 * LEN, TLEN};
    for (int k = 0; k < 2; k++) {
        const tf_beam *b = &bs[k];
        double h = hs[k], pe = 4.0 * TF_PI * TF_PI * b->EI / (h * h);
        double pcr = b->kGA > 0 ? 1.0 / (1.0 / pe + 1.0 / b->kGA) : pe;
        cc_seg s0 = {*b, {0, 0, 0}, h, 0};
        double x2 = 4.7300407448627040 * 4.7300407448627040 / (h * h);
        double w10 = first_cc_root(&s0, 0.02 * x2 * sqrt(b->EI / b->mu));
        if (k == 0)
            assert_close(w10, x2 * sqrt(b->EI / b->mu), 1e-12, 0.0);
        const double r[6] = {-0.9, -0.5, -0.1, 0.3, 2.0, -0.3};
        for (int i = 0; i < 6; i++) {
            /* uniform, or the last one varying between r Pcr and +0.4 Pcr */
            cc_seg s = {*b, {r[i] * pcr, 0, 0}, h, 0};
            if (i == 5) {
                s.n[1] = 2.8 * pcr / h;
                s.n[2] = -2.8 * pcr / (h * h) * 0.5;
            }
            double w1 = first_cc_root(&s, 0.02 * w10);
            /* never certified at or above the true first root */
            assert_int_equal(tf_beam_pre_no_cc_below(b, s.n, w1 * (1.0 + 1e-9), h), 0);
            /* certified up to the documented bound lambda_1(0) (1 - |Pmin|/Pcr) */
            double keep = r[i] < 0 ? 1.0 + r[i] : 1.0, wb = w10 * sqrt(keep);
            if (k == 0 && r[i] > 0) /* Euler-Bernoulli tension credit */
                wb = sqrt(w10 * w10 + r[i] * pcr * TF_PI * TF_PI / (b->mu * h * h));
            assert_true(wb <= w1 * (1.0 + 1e-12));
            assert_int_equal(tf_beam_pre_no_cc_below(b, s.n, wb * (1.0 - 1e-6), h), 1);
            if (k == 0)
                assert_int_equal(tf_beam_pre_no_cc_below(b, s.n, wb * (1.0 + 1e-6), h), 0);
        }
        /* static: the clamped-clamped buckling load is Pcr (Timoshenko: the
         * Engesser form for T = Q + N0 w'); the static determinant changes
         * sign there, and the certificate holds just below it only */
        cc_seg lo = {*b, {-0.999 * pcr, 0, 0}, h, 0}, hi = {*b, {-1.001 * pcr, 0, 0}, h, 0};
        assert_true((cc_det_omega(0.0, &lo) < 0) != (cc_det_omega(0.0, &hi) < 0));
        assert_int_equal(tf_beam_pre_no_cc_below(b, lo.n, 0.0, h), 1);
        assert_int_equal(tf_beam_pre_no_cc_below(b, hi.n, 0.0, h), 0);
    }
}

static void test_beam_pre_seglen_gives_certified_segments(void **state)
{
    (void)state;
    tf_beam bs[2] = {eb_member(), timo_member()};
    const double Ls[2] = {3.7 * LEN, 4.1 * TLEN};
    /* no preload: the accuracy domain binds, h = 4/beta (beta h = 4.73 would certify) */
    double w = omega_of_lambda(&bs[0], 17.0, LEN);
    const double zero[3] = {0, 0, 0};
    assert_close(tf_beam_pre_seglen(&bs[0], zero, LEN, w), 4.0 / tf_beam_beta(&bs[0], w), 1e-14,
                 0.0);
    for (int k = 0; k < 2; k++) {
        const tf_beam *b = &bs[k];
        double L = Ls[k], pe = TF_PI * TF_PI * b->EI / (L * L);
        const double n[3][3] = {{-3.1 * pe, 0.0, 0.0},
                                {-7.0 * pe, 9.0 * pe / L, 2.0 * pe / (L * L)},
                                {25.0 * pe, -41.0 * pe / L, 0.0}};
        const double om[3] = {0.0, omega_of_lambda(b, 9.0, L), omega_of_lambda(b, 31.0, L)};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double h = tf_beam_pre_seglen(b, n[i], L, om[j]);
                assert_true(h > 0 && h < L);
                size_t ns = (size_t)ceil(L / h);
                for (size_t s = 0; s < ns; s++) {
                    double ns_[3], a = L * (double)s / (double)ns;
                    tf_beam_pre_shift(n[i], a, ns_);
                    assert_int_equal(tf_beam_pre_no_cc_below(b, ns_, om[j], L / (double)ns), 1);
                    /* and the longest allowed segment from there, too */
                    if (a + h <= L)
                        assert_int_equal(tf_beam_pre_no_cc_below(b, ns_, om[j], h), 1);
                }
            }
    }
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_beam_field_splitting_a_member_leaves_its_matrix_unchanged),
        cmocka_unit_test(test_beam_field_at_zero_frequency_is_the_static_transfer_matrix),
        cmocka_unit_test(test_beam_field_determinant_is_one),
        cmocka_unit_test(test_beam_field_is_symplectic),
        cmocka_unit_test(test_beam_field_derivative_is_A_times_F),
        cmocka_unit_test(test_beam_field_is_continuous_across_series_switches),
        cmocka_unit_test(test_beam_cantilever_matches_closed_form_first_five_modes),
        cmocka_unit_test(test_beam_pinned_bending_and_fixed_free_axial_match_closed_forms),
        cmocka_unit_test(test_beam_dsm_tends_to_static_stiffness),
        cmocka_unit_test(test_beam_dsm_is_symmetric_and_finite_at_lambda_500),
        cmocka_unit_test(test_beam_dsm_matches_field_matrix_blocks),
        cmocka_unit_test(test_beam_dsm_is_continuous_across_its_switches),
        cmocka_unit_test(test_beam_dsm_cantilever_and_free_free_counts_match_closed_forms),
        cmocka_unit_test(test_beam_cc_count_matches_closed_forms_below_and_above_each),
        cmocka_unit_test(test_beam_timoshenko_pinned_matches_two_spectrum_closed_form),
        cmocka_unit_test(test_beam_timoshenko_tends_to_euler_bernoulli_when_slender),
        cmocka_unit_test(test_beam_timoshenko_field_is_continuous_at_cutoff),
        cmocka_unit_test(test_beam_timoshenko_cc_count_matches_frequency_equation),
        cmocka_unit_test(test_beam_rayleigh_and_shear_beams_match_pinned_closed_forms),
        cmocka_unit_test(test_beam_timoshenko_cantilever_count_matches_field_matrix),
        cmocka_unit_test(test_beam_wave_numbers),
        cmocka_unit_test(test_beam_pre_without_preload_is_bit_identical_to_field),
        cmocka_unit_test(test_beam_pre_constant_preload_matches_closed_forms),
        cmocka_unit_test(test_beam_pre_varying_preload_splits_exactly),
        cmocka_unit_test(test_beam_pre_determinant_is_one_and_field_is_symplectic),
        cmocka_unit_test(test_beam_pre_matches_40_digit_references),
        cmocka_unit_test(test_beam_pre_pair_matches_40_digit_references),
        cmocka_unit_test(test_beam_pre_rotating_cantilever_matches_southwell_table),
        cmocka_unit_test(test_beam_pre_certificate_bounds_the_first_clamped_clamped_frequency),
        cmocka_unit_test(test_beam_pre_seglen_gives_certified_segments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
