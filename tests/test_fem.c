/* Unit tests of the finite element cross-check (src/fem.c).
 *
 * Reference values: closed forms for uniform beams (Blevins, "Formulas for
 * natural frequency and mode shape", 1979, tables 8-1 and 8-8; Timoshenko
 * simply supported beam: the exact dispersion relation of the Timoshenko
 * equations with w = sin(n pi x/L)); invariants (symmetry, definiteness,
 * residuals, nested refinement, h^4 convergence, rigid rotation of a case).
 */
#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_roots.h>

#include "testutil.h"

#include "tmfreq/case.h"
#include "fem.h"
#include "tmfreq/kinematics.h"
#include "rigid.h"

#define PI 3.14159265358979323846

/* Non-round inputs, so that no coincidence of round numbers hides an error. */
#define E_ST 2.385e11 /* Pa     */
#define RHO_ST 7833.0 /* kg/m^3 */
#define LEN 0.731     /* m      */

/* ---- helpers ------------------------------------------------------------- */

typedef struct {
    tf_model *m;
    tf_config *c;
} fx;

static fx load(const char *text)
{
    fx f = {NULL, NULL};
    tf_diag d;
    memset(&d, 0, sizeof d);
    tf_status st = tf_case_read_string(text, &f.m, &d);
    if (st != TF_OK)
        fail_msg("case did not load: line %ld: %s", d.line, d.msg);
    f.c = tf_config_alloc(f.m);
    assert_non_null(f.c);
    tf_config_reference(f.m, f.c);
    return f;
}

static void unload(fx *f)
{
    tf_config_free(f->c);
    tf_model_free(f->m);
    f->c = NULL;
    f->m = NULL;
}

/* Solve and return the result; fails the test on error. */
static tf_fem_result solve(const fx *f, size_t nel, size_t nmodes, size_t nzero, int vec)
{
    tf_fem_opts o = {.nel = nel, .nmodes = nmodes, .fmax_hz = 0.0, .nzero = nzero, .want_vectors = vec};
    tf_fem_result r;
    tf_diag d;
    memset(&r, 0, sizeof r);
    memset(&d, 0, sizeof d);
    tf_status st = tf_fem_solve(f->m, f->c, &o, &r, &d);
    if (st != TF_OK)
        fail_msg("tf_fem_solve: %s: %s", tf_status_name(st), d.msg);
    return r;
}

/* A single link O-T along angle_deg, from a CSV template. */
static fx beam_case(const char *mat, const char *sec, const char *endA, const char *endB,
                    int groundA, int groundB, double angle_deg, const char *extra)
{
    char buf[2048];
    double a = angle_deg * PI / 180.0;
    snprintf(buf, sizeof buf,
             "title, beam\n"
             "%s\n%s\n"
             "joint, O, 0.0, 0.0\n"
             "joint, T, %.17g, %.17g\n"
             "%s%s%s"
             "link, b, O, T, m1, s1, %s, %s\n"
             "%s",
             mat, sec, LEN * cos(a), LEN * sin(a), groundA ? "ground, O\n" : "",
             groundB ? "ground, T\n" : "", "", endA, endB, extra ? extra : "");
    return load(buf);
}

/* Euler-Bernoulli circular frequency (rad/s) for a root lambda = beta L. */
static double eb_omega(double lam, double L, double E, double I, double rho, double A)
{
    return lam * lam / (L * L) * sqrt(E * I / (rho * A));
}

static double hz(double omega) { return omega / (2.0 * PI); }

/* Discretisation error bound of the Euler-Bernoulli element with consistent
 * mass: observed rel. error ~ 7e-4 (beta L / nel)^4 for every boundary
 * condition tried; 2e-3 leaves margin, 1e-12 covers roundoff. */
static double eb_tol(double lam, size_t nel)
{
    return 2e-3 * pow(lam / (double)nel, 4) + 1e-12;
}

/* Steel strip 0.031 x 0.0117 m: L/r = 216, bending well below axial. */
#define SEC_A (0.031 * 0.0117)
#define SEC_I (0.031 * 0.0117 * 0.0117 * 0.0117 / 12.0)
static const char *MAT_EB = "material, m1, 2.385e11, 7833";
static char SEC_EB[128];

static void init_sections(void)
{
    snprintf(SEC_EB, sizeof SEC_EB, "section, s1, %.17g, %.17g", SEC_A, SEC_I);
}

/* Roots of a scalar function by Brent's method (GSL). */
typedef double (*scalar_fn)(double x, void *p);

static double brent_root(scalar_fn fn, void *p, double lo, double hi)
{
    gsl_function F = {fn, p};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    assert_non_null(s);
    assert_int_equal(gsl_root_fsolver_set(s, &F, lo, hi), GSL_SUCCESS);
    double x = 0.5 * (lo + hi);
    for (int it = 0; it < 200; it++) {
        gsl_root_fsolver_iterate(s);
        x = gsl_root_fsolver_root(s);
        double a = gsl_root_fsolver_x_lower(s), b = gsl_root_fsolver_x_upper(s);
        if (gsl_root_test_interval(a, b, 0.0, 1e-15) == GSL_SUCCESS)
            break;
    }
    gsl_root_fsolver_free(s);
    return x;
}

/* All roots of fn in (lo, hi), found by sign changes on a fine grid. */
static size_t roots_in(scalar_fn fn, void *p, double lo, double hi, size_t ngrid, double *out,
                       size_t max)
{
    size_t k = 0;
    double xa = lo, fa = fn(xa, p);
    for (size_t i = 1; i <= ngrid && k < max; i++) {
        double xb = lo + (hi - lo) * (double)i / (double)ngrid, fb = fn(xb, p);
        if ((fa < 0) != (fb < 0))
            out[k++] = brent_root(fn, p, xa, xb);
        xa = xb;
        fa = fb;
    }
    return k;
}

/* ---- matrices ------------------------------------------------------------ */

static const char *FOURBAR =
    "title, Four-bar linkage\n"
    "material, steel, 2.385e11, 7833\n"
    "section, rod, 1.07e-4, 8.93e-10\n"
    "joint, O2, 0.0, 0.0\n"
    "joint, A, 0.0513, 0.0117, 0.0213\n"
    "joint, B, 0.2617, 0.1031, 0.0187\n"
    "joint, O4, 0.2531, 0.0, , \n"
    "ground, O2, O4\n"
    "link, crank, O2, A, steel, rod, fixed, pin\n"
    "link, coupler, A, B, steel, rod\n"
    "link, rocker, B, O4, steel, rod\n"
    "drive, crank, O2\n";

/* Slider-crank with a slider mass, a welded arm on the coupler (rotary
 * inertia at the weld) and a support spring: every kind of DOF. */
static const char *SLIDERCRANK =
    "title, Slider-crank\n"
    "material, steel, 2.385e11, 7833\n"
    "material, alu, 7.13e10, 2713\n"
    "section, crank, 2.13e-4, 3.17e-9\n"
    "section, rod, 1.07e-4, 8.93e-10\n"
    "joint, O, 0.0, 0.0\n"
    "joint, A, 0.0371, 0.0493\n"
    "joint, C, 0.1312, 0.0281, 0.0131, 3.1e-6\n"
    "joint, D, 0.1401, 0.0713, 0.0071\n"
    "joint, B, 0.2417, 0.0, 0.1137\n"
    "ground, O\n"
    "link, crank, O, A, steel, crank, fixed, pin\n"
    "link, rod1, A, C, alu, rod, pin, fixed\n"
    "link, rod2, C, B, alu, rod, fixed, pin\n"
    "link, arm, C, D, steel, rod, fixed, pin\n"
    "drive, crank, O, 1713.0\n"
    "slider, B, 0.0\n"
    "spring, B, 2.1e4, 3.7e5\n";

static int cholesky_ok(size_t n, const double *A)
{
    gsl_matrix *g = gsl_matrix_alloc(n, n);
    assert_non_null(g);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            gsl_matrix_set(g, i, j, A[i + n * j]);
    int ok = gsl_linalg_cholesky_decomp1(g) == GSL_SUCCESS;
    gsl_matrix_free(g);
    return ok;
}

static double max_asym(size_t n, const double *A)
{
    double big = 0.0, worst = 0.0;
    for (size_t i = 0; i < n * n; i++)
        if (fabs(A[i]) > big) big = fabs(A[i]);
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < j; i++) {
            double e = fabs(A[i + n * j] - A[j + n * i]);
            if (e > worst) worst = e;
        }
    return worst / big;
}

static void test_fem_matrices_are_symmetric_and_mass_is_positive_definite(void **state)
{
    (void)state;
    const char *cases[2] = {FOURBAR, SLIDERCRANK};
    for (int k = 0; k < 2; k++) {
        fx f = load(cases[k]);
        size_t n = 0;
        double *K = NULL, *M = NULL;
        tf_diag d;
        assert_int_equal(tf_fem_matrices(f.m, f.c, 3, &n, &K, &M, &d), TF_OK);
        assert_true(n > 0);
        assert_true(max_asym(n, K) == 0.0);
        assert_true(max_asym(n, M) == 0.0);
        assert_true(cholesky_ok(n, M));
        /* both cases are held (rigid or elastic drive): K is definite too */
        assert_true(cholesky_ok(n, K));
        free(K);
        free(M);
        unload(&f);
    }
}

static void test_fem_eigenpairs_have_small_residuals_and_are_mass_orthonormal(void **state)
{
    (void)state;
    const char *cases[2] = {FOURBAR, SLIDERCRANK};
    for (int k = 0; k < 2; k++) {
        fx f = load(cases[k]);
        size_t n = 0;
        double *K = NULL, *M = NULL;
        tf_diag d;
        assert_int_equal(tf_fem_matrices(f.m, f.c, 6, &n, &K, &M, &d), TF_OK);
        tf_fem_result r = solve(&f, 6, 6, 0, 1);
        assert_int_equal(r.nfreq, 6);
        assert_int_equal(r.ndof, n);
        assert_non_null(r.vec);
        double *kv = calloc(n, sizeof *kv), *mv = calloc(n, sizeof *mv);
        assert_non_null(kv);
        assert_non_null(mv);
        for (size_t i = 0; i < r.nfreq; i++) {
            const double *v = r.vec + n * i;
            double lam = pow(2.0 * PI * r.freq_hz[i], 2);
            double rn = 0.0, kn = 0.0;
            for (size_t a = 0; a < n; a++) {
                kv[a] = mv[a] = 0.0;
                for (size_t b = 0; b < n; b++) {
                    kv[a] += K[a + n * b] * v[b];
                    mv[a] += M[a + n * b] * v[b];
                }
            }
            for (size_t a = 0; a < n; a++) {
                rn += pow(kv[a] - lam * mv[a], 2);
                kn += kv[a] * kv[a];
            }
            assert_true(sqrt(rn / kn) < 1e-9);
            for (size_t j = 0; j <= i; j++) {
                double vmv = 0.0;
                for (size_t a = 0; a < n; a++) vmv += r.vec[a + n * j] * mv[a];
                assert_close(vmv, i == j ? 1.0 : 0.0, 1e-9, 1e-9);
            }
            if (i > 0) assert_true(r.freq_hz[i] >= r.freq_hz[i - 1]);
        }
        free(kv);
        free(mv);
        free(K);
        free(M);
        tf_fem_result_clear(&r);
        unload(&f);
    }
}

/* ---- single beams against closed forms ----------------------------------- */

/* Check r.freq_hz[0..k) against exact, each from above within tol[i]. */
static void check_from_above(const tf_fem_result *r, const double *exact_hz, const double *tol,
                             size_t k)
{
    assert_true(r->nfreq >= k);
    for (size_t i = 0; i < k; i++) {
        double rel = r->freq_hz[i] / exact_hz[i] - 1.0;
        if (!(rel > -1e-12 && rel < tol[i]))
            fail_msg("mode %zu: fem %.15g Hz, exact %.15g Hz, rel %.3e (tol %.1e)", i + 1,
                     r->freq_hz[i], exact_hz[i], rel, tol[i]);
    }
}

static void test_fem_pinned_pinned_beam_matches_closed_form_first_four_modes(void **state)
{
    (void)state;
    /* a link between two ground joints with pinned ends: simply supported */
    fx f = beam_case(MAT_EB, SEC_EB, "pin", "pin", 1, 1, 23.7, NULL);
    tf_fem_result r = solve(&f, 32, 4, 0, 0);
    double ex[4], tol[4];
    for (int i = 0; i < 4; i++) {
        ex[i] = hz(eb_omega((i + 1) * PI, LEN, E_ST, SEC_I, RHO_ST, SEC_A));
        tol[i] = eb_tol((i + 1) * PI, 32);
    }
    check_from_above(&r, ex, tol, 4);
    tf_fem_result_clear(&r);
    unload(&f);
}

static void test_fem_clamped_clamped_beam_matches_closed_form_first_four_modes(void **state)
{
    (void)state;
    /* Blevins table 8-1: beta L of the clamped-clamped beam */
    static const double bl[4] = {4.730040744862704, 7.853204624095838, 10.995607838001671,
                                 14.137165491257464};
    fx f = beam_case(MAT_EB, SEC_EB, "fixed", "fixed", 1, 1, -61.3, NULL);
    tf_fem_result r = solve(&f, 32, 4, 0, 0);
    double ex[4], tol[4];
    for (int i = 0; i < 4; i++) {
        ex[i] = hz(eb_omega(bl[i], LEN, E_ST, SEC_I, RHO_ST, SEC_A));
        tol[i] = eb_tol(bl[i], 32);
    }
    check_from_above(&r, ex, tol, 4);
    tf_fem_result_clear(&r);
    unload(&f);
}

static const double CANT_BL[4] = {1.875104068711961, 4.694091132974175, 7.854757438237613,
                                  10.995540734875467};

static void test_fem_cantilever_matches_closed_form_first_four_modes(void **state)
{
    (void)state;
    fx f = beam_case(MAT_EB, SEC_EB, "fixed", "pin", 1, 0, 141.0, NULL);
    tf_fem_result r = solve(&f, 32, 4, 0, 0);
    double ex[4], tol[4];
    for (int i = 0; i < 4; i++) {
        ex[i] = hz(eb_omega(CANT_BL[i], LEN, E_ST, SEC_I, RHO_ST, SEC_A));
        tol[i] = eb_tol(CANT_BL[i], 32);
    }
    check_from_above(&r, ex, tol, 4);
    tf_fem_result_clear(&r);
    unload(&f);
}

/* Cantilever with a tip mass (ratio r) and tip rotary inertia (ratio j):
 * 1 + cos cosh + r l (cos sinh - sin cosh) - j l^3 (cosh sin + sinh cos)
 *   + r j l^4 (1 - cos cosh) = 0,  l = beta L, r = M/(mu L), j = J/(mu L^3)
 * (Blevins table 8-8; with j = 0 the tip-mass equation of the brief). */
typedef struct {
    double r, j;
} tip_par;

static double tip_eq(double l, void *p)
{
    const tip_par *t = p;
    double c = cos(l), s = sin(l), ch = cosh(l), sh = sinh(l);
    /* divided by cosh to keep it O(1) */
    return (1.0 / ch + c + t->r * l * (c * sh / ch - s) - t->j * l * l * l * (s + sh * c / ch) +
            t->r * t->j * l * l * l * l * (1.0 / ch - c));
}

static void tip_case(double r_ratio, double j_ratio, size_t nmodes)
{
    double mu = RHO_ST * SEC_A, mass = r_ratio * mu * LEN, J = j_ratio * mu * LEN * LEN * LEN;
    char tip[256], buf[2048];
    snprintf(tip, sizeof tip, "joint, T, %.17g, 0.0, %.17g, %.17g\n", LEN, mass, J);
    snprintf(buf, sizeof buf,
             "%s\n%s\njoint, O, 0.0, 0.0\n%sground, O\nlink, b, O, T, m1, s1, fixed, %s\n", MAT_EB,
             SEC_EB, tip, j_ratio > 0 ? "fixed" : "pin");
    fx f = load(buf);
    tf_fem_result r = solve(&f, 32, nmodes, 0, 0);
    tip_par p = {r_ratio, j_ratio};
    double lam[8], ex[8], tol[8];
    size_t k = roots_in(tip_eq, &p, 0.3, 14.0, 4000, lam, nmodes);
    assert_int_equal(k, nmodes);
    for (size_t i = 0; i < k; i++) {
        ex[i] = hz(eb_omega(lam[i], LEN, E_ST, SEC_I, RHO_ST, SEC_A));
        tol[i] = eb_tol(lam[i], 32);
    }
    check_from_above(&r, ex, tol, k);
    tf_fem_result_clear(&r);
    unload(&f);
}

static void test_fem_cantilever_with_tip_mass_matches_frequency_equation(void **state)
{
    (void)state;
    tip_case(0.637, 0.0, 4);
    tip_case(3.71, 0.0, 3);
}

static void test_fem_cantilever_with_tip_mass_and_rotary_inertia_matches_frequency_equation(void **state)
{
    (void)state;
    tip_case(0.637, 0.0213, 3);
}

/* Stout cantilever (L/r = 11): axial modes fixed-free omega = (2n-1) pi c/(2L)
 * lie between the bending modes; the FE list must contain them. */
static void test_fem_cantilever_axial_modes_match_fixed_free_rod(void **state)
{
    (void)state;
    double A = 0.0613 * 0.0671, I = 0.0613 * pow(0.0671, 3) / 12.0;
    char sec[128];
    snprintf(sec, sizeof sec, "section, s1, %.17g, %.17g", A, I);
    fx f = beam_case(MAT_EB, sec, "fixed", "pin", 1, 0, 17.0, NULL);
    tf_fem_result r = solve(&f, 48, 8, 0, 0);
    double c = sqrt(E_ST / RHO_ST);
    for (int n = 1; n <= 2; n++) {
        double ex = hz((2 * n - 1) * PI * c / (2.0 * LEN)), best = HUGE_VAL;
        for (size_t i = 0; i < r.nfreq; i++)
            if (fabs(r.freq_hz[i] / ex - 1.0) < fabs(best)) best = r.freq_hz[i] / ex - 1.0;
        /* linear axial elements, consistent mass: error (k h)^2/24 from above */
        double kh = (2 * n - 1) * PI / 2.0 / 48.0;
        assert_true(best > 0);
        assert_close(best, kh * kh / 24.0, 0.05, 0.0);
    }
    tf_fem_result_clear(&r);
    unload(&f);
}

static void test_fem_free_free_beam_has_three_zero_modes_then_closed_form(void **state)
{
    (void)state;
    static const double bl[3] = {4.730040744862704, 7.853204624095838, 10.995607838001671};
    fx f = beam_case(MAT_EB, SEC_EB, "pin", "pin", 0, 0, 77.7, NULL);
    size_t nzero = 99;
    tf_diag d;
    assert_int_equal(tf_rigid_zero_modes(f.m, f.c, 1e-9, &nzero, &d), TF_OK);
    assert_int_equal(nzero, 3);
    tf_fem_result r = solve(&f, 32, 3, nzero, 0);
    /* one zero mode too few: caught */
    tf_fem_opts o = {.nel = 32, .nmodes = 3, .nzero = 2};
    tf_fem_result r2;
    assert_int_equal(tf_fem_solve(f.m, f.c, &o, &r2, &d), TF_ERR_NUMERIC);
    /* one too many: the first elastic mode would be missed; caught too */
    o.nzero = 4;
    assert_int_equal(tf_fem_solve(f.m, f.c, &o, &r2, &d), TF_ERR_NUMERIC);
    assert_non_null(strstr(d.msg, "fewer zero modes"));
    double ex[3], tol[3];
    for (int i = 0; i < 3; i++) {
        ex[i] = hz(eb_omega(bl[i], LEN, E_ST, SEC_I, RHO_ST, SEC_A));
        tol[i] = eb_tol(bl[i], 32);
    }
    check_from_above(&r, ex, tol, 3);
    tf_fem_result_clear(&r);
    unload(&f);
}

/* The same on every mesh from 2 to 70 elements, for another free bar (a
 * random differential test found meshes where the rigid modes' refinement
 * was rejected by chance and the solve failed with "fewer zero modes than
 * expected": 13, 20, 32, 41, 70 elements of this bar). */
static void test_fem_free_free_bar_solves_on_every_mesh(void **state)
{
    static const char text[] =
        "material, steel, 2.06e11, 7800\n"
        "section, flat, 2.4e-4, 1.28e-9\n"
        "joint, A, 0, 0\n"
        "joint, B, 0.5, 0\n"
        "link, bar, A, B, steel, flat\n";
    static const double bl[3] = {4.730040744862704, 7.853204624095838, 10.995607838001671};
    tf_model *m = NULL;
    tf_diag d;
    (void)state;
    assert_int_equal(tf_case_read_string(text, &m, &d), TF_OK);
    tf_config *c = tf_config_alloc(m);
    assert_non_null(c);
    tf_config_reference(m, c);
    for (size_t nel = 2; nel <= 70; nel++) {
        tf_fem_opts o = {.nel = nel, .nmodes = 3, .nzero = 3};
        tf_fem_result r;
        memset(&r, 0, sizeof r);
        if (tf_fem_solve(m, c, &o, &r, &d) != TF_OK) fail_msg("%zu elements: %s", nel, d.msg);
        double ex[3], tol[3];
        for (int i = 0; i < 3; i++) {
            ex[i] = hz(eb_omega(bl[i], 0.5, 2.06e11, 1.28e-9, 7800, 2.4e-4));
            tol[i] = eb_tol(bl[i], nel);
        }
        check_from_above(&r, ex, tol, 3);
        tf_fem_result_clear(&r);
    }
    tf_config_free(c);
    tf_model_free(m);
}

/* Timoshenko simply supported beam, w = W sin(k x), psi = P cos(k x),
 * k = n pi/L:  (mu w^2 - kGA k^2)(rhoI w^2 - EI k^2 - kGA) = (kGA k)^2,
 * the lower root in w^2. */
static double timo_ss_omega(int n, double L, double E, double G, double ks, double rho, double A,
                            double I)
{
    double k = n * PI / L, mu = rho * A, rI = rho * I, kGA = ks * G * A, EI = E * I;
    double a = mu * rI, b = -(mu * (EI * k * k + kGA) + rI * kGA * k * k), c = kGA * EI * k * k * k * k;
    double x = 2.0 * c / (-b + sqrt(b * b - 4.0 * a * c));
    return sqrt(x);
}

/* The interdependent interpolation element has a constant shear strain per
 * element, so where shear matters its frequencies converge like h^2 (not
 * h^4): check the rate, and the Richardson extrapolate against the exact
 * value. */
static void test_fem_timoshenko_simply_supported_beam_matches_exact(void **state)
{
    (void)state;
    /* stout section (L/r = 21), G = E/2.6, default shear coefficient 5/6 */
    double A = 0.0413 * 0.1207, I = 0.0413 * pow(0.1207, 3) / 12.0, G = E_ST / 2.6;
    char sec[128], mat[128];
    snprintf(sec, sizeof sec, "section, s1, %.17g, %.17g", A, I);
    snprintf(mat, sizeof mat, "material, m1, 2.385e11, 7833, %.17g", G);
    fx f = beam_case(mat, sec, "pin", "pin", 1, 1, 0.0, NULL);
    tf_fem_result a = solve(&f, 32, 2, 0, 0), b = solve(&f, 64, 2, 0, 0);
    for (int n = 1; n <= 2; n++) {
        double ex = hz(timo_ss_omega(n, LEN, E_ST, G, 5.0 / 6.0, RHO_ST, A, I));
        double ea = a.freq_hz[n - 1] / ex - 1.0, eb = b.freq_hz[n - 1] / ex - 1.0;
        assert_true(eb > 0 && ea > eb);
        assert_true(eb < 1e-4 * n * n);
        double order = log2(ea / eb);
        if (!(order > 1.9 && order < 2.1))
            fail_msg("mode %d: observed order %.3f", n, order);
        assert_close((4.0 * b.freq_hz[n - 1] - a.freq_hz[n - 1]) / 3.0, ex, 1e-7 * n * n, 0.0);
    }
    /* the shear and rotary inertia effect is visible: Euler-Bernoulli is 2.5% higher */
    assert_true(hz(eb_omega(2 * PI, LEN, E_ST, I, RHO_ST, A)) > 1.02 * b.freq_hz[1]);
    tf_fem_result_clear(&a);
    tf_fem_result_clear(&b);

    /* mode shapes: w = sin(n pi s/L), also between the nodes (the
     * interdependent shape functions tend to linear ones as phi grows like
     * 1/h^2: the error between nodes falls like h^2, 3.1e-4 and 3.9e-3 here) */
    static const double shape_tol[2] = {6e-4, 8e-3};
    tf_fem_opts o = {.nel = 16, .nmodes = 2, .want_vectors = 1};
    tf_diag d;
    assert_int_equal(tf_fem_solve(f.m, f.c, &o, &a, &d), TF_OK);
    for (size_t mode = 0; mode < 2; mode++) {
        double peak = 0.0, dx, dy;
        double s_peak = LEN / (2.0 * (double)(mode + 1)); /* first antinode, a node of the mesh */
        assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &a, mode, 0, s_peak, &dx, &peak), TF_OK);
        for (int k = 0; k <= 29; k++) {
            double sk = LEN * k / 29.0;
            assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &a, mode, 0, sk, &dx, &dy), TF_OK);
            assert_close(dy / peak, sin((double)(mode + 1) * PI * sk / LEN), 0.0, shape_tol[mode]);
            assert_true(fabs(dx) < 1e-6 * fabs(peak));
        }
    }
    tf_fem_result_clear(&a);
    unload(&f);

    /* an explicit shear coefficient is used */
    snprintf(sec, sizeof sec, "section, s1, %.17g, %.17g, 0.713", A, I);
    f = beam_case(mat, sec, "pin", "pin", 1, 1, 0.0, NULL);
    a = solve(&f, 64, 1, 0, 0);
    double ex = hz(timo_ss_omega(1, LEN, E_ST, G, 0.713, RHO_ST, A, I));
    assert_true(a.freq_hz[0] / ex - 1.0 > 0 && a.freq_hz[0] / ex - 1.0 < 1e-5);
    tf_fem_result_clear(&a);
    unload(&f);
}

/* ---- refinement and convergence ------------------------------------------ */

/* Nested meshes 4, 8, 16, 32: every frequency falls (consistent mass, nested
 * subspaces), and the steps shrink at least like h^2 (axial modes of linear
 * elements; bending ones like h^4). */
static void check_nested_monotone(const fx *f, size_t nmodes, size_t nzero)
{
    size_t nels[4] = {4, 8, 16, 32};
    double prev[16], step[16];
    for (int k = 0; k < 4; k++) {
        tf_fem_result r = solve(f, nels[k], nmodes, nzero, 0);
        assert_int_equal(r.nfreq, nmodes);
        for (size_t i = 0; i < nmodes; i++) {
            if (k > 0 && !(r.freq_hz[i] <= prev[i]))
                fail_msg("mode %zu rose from %.15g to %.15g Hz at %zu elements", i + 1, prev[i],
                         r.freq_hz[i], nels[k]);
            if (k > 0) {
                double st = prev[i] - r.freq_hz[i];
                if (k > 1 && !(st * 3.5 < step[i]))
                    fail_msg("mode %zu: step %.3e Hz after %.3e Hz at %zu elements", i + 1, st,
                             step[i], nels[k]);
                step[i] = st;
            }
            prev[i] = r.freq_hz[i];
        }
        tf_fem_result_clear(&r);
    }
}

static void check_nested_text(const char *text, size_t nmodes, size_t nzero)
{
    fx f = load(text);
    check_nested_monotone(&f, nmodes, nzero);
    unload(&f);
}

static void test_fem_nested_refinement_lowers_every_frequency_monotonically(void **state)
{
    (void)state;
    char buf[1024];
    snprintf(buf, sizeof buf, "%s\n%s\njoint, O, 0, 0\njoint, T, 0.5123, 0.5345\nground, O\n"
             "link, b, O, T, m1, s1, fixed\n", MAT_EB, SEC_EB);
    check_nested_text(buf, 5, 0);
    check_nested_text(FOURBAR, 6, 0);
    check_nested_text(SLIDERCRANK, 6, 0);
}

static void test_fem_cantilever_bending_error_falls_like_h4(void **state)
{
    (void)state;
    fx f = beam_case(MAT_EB, SEC_EB, "fixed", "pin", 1, 0, 0.0, NULL);
    size_t nels[3] = {4, 8, 16};
    double err[3][3];
    for (int k = 0; k < 3; k++) {
        tf_fem_result r = solve(&f, nels[k], 3, 0, 0);
        for (int i = 0; i < 3; i++)
            err[k][i] = r.freq_hz[i] / hz(eb_omega(CANT_BL[i], LEN, E_ST, SEC_I, RHO_ST, SEC_A)) - 1.0;
        tf_fem_result_clear(&r);
    }
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 2; k++) {
            /* mode 3 on 4 elements is not yet asymptotic */
            if (i == 2 && k == 0)
                continue;
            double order = log2(err[k][i] / err[k + 1][i]);
            if (!(order > 3.5 && order < 4.5))
                fail_msg("mode %d, %zu -> %zu elements: observed order %.3f", i + 1, nels[k],
                         nels[k + 1], order);
        }
    unload(&f);
}

/* A slender, finely meshed cantilever (L/r = 12660, 256 elements): the dense
 * solver alone is off by ~1e-3 in the lowest frequency (eps times
 * lambda_max/lambda_1 ~ 1e13); refined it is at the discretisation error. */
static void test_fem_refinement_recovers_lowest_frequency_of_slender_fine_mesh(void **state)
{
    (void)state;
    double b = 0.0213, t = 2.0e-4, A = b * t, I = b * t * t * t / 12.0;
    char sec[128];
    snprintf(sec, sizeof sec, "section, s1, %.17g, %.17g", A, I);
    fx f = beam_case(MAT_EB, sec, "fixed", "pin", 1, 0, 33.0, NULL);
    tf_fem_result r = solve(&f, 256, 3, 0, 0);
    double ex[3], tol[3];
    for (int i = 0; i < 3; i++) {
        ex[i] = hz(eb_omega(CANT_BL[i], LEN, E_ST, I, RHO_ST, A));
        tol[i] = eb_tol(CANT_BL[i], 256); /* 4e-14, 1.6e-12, 1.2e-11 (+1e-12) */
    }
    check_from_above(&r, ex, tol, 3);
    tf_fem_result_clear(&r);
    unload(&f);
}

/* ---- linkages ------------------------------------------------------------- */

static void test_fem_fourbar_and_slider_crank_at_other_crank_angles_converge(void **state)
{
    (void)state;
    fx f = load(FOURBAR);
    tf_kin *k = tf_test_kin(f.m);
    tf_diag d;
    assert_non_null(k);
    assert_int_equal(tf_kin_at(k, 137.3, f.c, &d), TF_OK);
    size_t nzero = 99;
    assert_int_equal(tf_rigid_zero_modes(f.m, f.c, 1e-9, &nzero, &d), TF_OK);
    assert_int_equal(nzero, 0);
    check_nested_monotone(&f, 6, 0);
    tf_kin_free(k);
    unload(&f);

    /* the slider-crank (welded arm, slider, elastic drive) at 211.7 deg */
    f = load(SLIDERCRANK);
    k = tf_test_kin(f.m);
    assert_non_null(k);
    assert_int_equal(tf_kin_at(k, 211.7, f.c, &d), TF_OK);
    assert_int_equal(tf_rigid_zero_modes(f.m, f.c, 1e-9, &nzero, &d), TF_OK);
    assert_int_equal(nzero, 0);
    check_nested_monotone(&f, 6, 0);
    tf_kin_free(k);
    unload(&f);
}

static void test_fem_fourbar_without_drive_skips_its_one_zero_mode(void **state)
{
    (void)state;
    /* FOURBAR without the drive line and with a pinned crank */
    char buf[2048];
    snprintf(buf, sizeof buf, "%s", FOURBAR);
    char *p = strstr(buf, "drive, crank, O2\n");
    assert_non_null(p);
    *p = '\0';
    p = strstr(buf, "fixed, pin");
    assert_non_null(p);
    memcpy(p, "pin  , pin", 10);
    fx f = load(buf);
    size_t nzero = 99;
    tf_diag d;
    assert_int_equal(tf_rigid_zero_modes(f.m, f.c, 1e-9, &nzero, &d), TF_OK);
    assert_int_equal(nzero, 1);
    tf_fem_result r = solve(&f, 8, 5, 1, 0);
    assert_int_equal(r.nfreq, 5);
    /* without skipping, the mechanism mode is caught: zero to roundoff */
    tf_fem_opts o = {.nel = 8, .nmodes = 6, .nzero = 0};
    tf_fem_result r0;
    assert_int_equal(tf_fem_solve(f.m, f.c, &o, &r0, &d), TF_ERR_NUMERIC);
    assert_int_equal(r0.nfreq, 0);
    assert_null(r0.freq_hz);
    assert_non_null(strstr(d.msg, "zero"));
    o.nel = 64;
    assert_int_equal(tf_fem_solve(f.m, f.c, &o, &r0, &d), TF_ERR_NUMERIC);
    /* and the elastic ones do not depend on it */
    o.nel = 8;
    o.nzero = 1;
    o.nmodes = 4;
    assert_int_equal(tf_fem_solve(f.m, f.c, &o, &r0, &d), TF_OK);
    for (size_t i = 0; i < 4; i++)
        assert_close(r0.freq_hz[i], r.freq_hz[i], 1e-13, 0.0);
    tf_fem_result_clear(&r0);
    tf_fem_result_clear(&r);
    unload(&f);
}

static void test_fem_fmax_returns_exactly_the_frequencies_below_it(void **state)
{
    (void)state;
    fx f = load(SLIDERCRANK);
    tf_fem_result all = solve(&f, 8, 8, 0, 0);
    double fmax = 0.5 * (all.freq_hz[4] + all.freq_hz[5]);
    tf_fem_opts o = {.nel = 8, .fmax_hz = fmax, .want_vectors = 1};
    tf_fem_result r;
    tf_diag d;
    assert_int_equal(tf_fem_solve(f.m, f.c, &o, &r, &d), TF_OK);
    assert_int_equal(r.nfreq, 5);
    assert_non_null(r.vec);
    for (size_t i = 0; i < 5; i++)
        assert_close(r.freq_hz[i], all.freq_hz[i], 1e-12, 0.0);
    tf_fem_result_clear(&r);
    o.fmax_hz = 0.5 * all.freq_hz[0];
    assert_int_equal(tf_fem_solve(f.m, f.c, &o, &r, &d), TF_OK);
    assert_int_equal(r.nfreq, 0);
    tf_fem_result_clear(&r);
    tf_fem_result_clear(&all);
    unload(&f);
}

/* Rotating a whole case (positions, guide) by 37 deg leaves its frequencies
 * unchanged.  The slider's spring acts only along the guide
 * (kx cos^2 g + ky sin^2 g): the rotated case gets other kx, ky with the
 * same projection. */
static void test_fem_rotated_slider_crank_has_the_same_frequencies(void **state)
{
    (void)state;
    fx f = load(SLIDERCRANK);
    tf_fem_result a = solve(&f, 8, 6, 0, 0);
    static const char *names[5] = {"O", "A", "C", "D", "B"};
    static const double xy[5][2] = {{0.0, 0.0}, {0.0371, 0.0493}, {0.1312, 0.0281},
                                     {0.1401, 0.0713}, {0.2417, 0.0}};
    static const char *extra[5] = {"", "", ", 0.0131, 3.1e-6", ", 0.0071", ", 0.1137"};
    double al = 37.0 * PI / 180.0, ca = cos(al), sa = sin(al);
    double kg = 2.1e4, kx = 1.0e4, ky = (kg - kx * ca * ca) / (sa * sa);
    char buf[4096];
    size_t pos = (size_t)snprintf(buf, sizeof buf,
                                  "material, steel, 2.385e11, 7833\n"
                                  "material, alu, 7.13e10, 2713\n"
                                  "section, crank, 2.13e-4, 3.17e-9\n"
                                  "section, rod, 1.07e-4, 8.93e-10\n");
    for (int j = 0; j < 5; j++)
        pos += (size_t)snprintf(buf + pos, sizeof buf - pos, "joint, %s, %.17g, %.17g%s\n", names[j],
                                ca * xy[j][0] - sa * xy[j][1], sa * xy[j][0] + ca * xy[j][1], extra[j]);
    snprintf(buf + pos, sizeof buf - pos,
             "ground, O\n"
             "link, crank, O, A, steel, crank, fixed, pin\n"
             "link, rod1, A, C, alu, rod, pin, fixed\n"
             "link, rod2, C, B, alu, rod, fixed, pin\n"
             "link, arm, C, D, steel, rod, fixed, pin\n"
             "drive, crank, O, 1713.0\n"
             "slider, B, 37.0\n"
             "spring, B, %.17g, %.17g\n", kx, ky);
    fx g = load(buf);
    tf_fem_result b = solve(&g, 8, 6, 0, 0);
    for (size_t i = 0; i < 6; i++)
        assert_close(b.freq_hz[i], a.freq_hz[i], 1e-10, 0.0);
    tf_fem_result_clear(&a);
    tf_fem_result_clear(&b);
    unload(&g);
    unload(&f);
}

/* Two identical cantilevers in one case: every frequency twice (listed once
 * per multiplicity), with M-orthogonal vectors. */
static void test_fem_repeated_frequencies_are_listed_per_multiplicity(void **state)
{
    (void)state;
    char buf[1024];
    snprintf(buf, sizeof buf,
             "%s\n%s\njoint, O, 0, 0\njoint, T, %.17g, 0\njoint, P, 1, 1\njoint, Q, 1, %.17g\n"
             "ground, O, P\nlink, b1, O, T, m1, s1, fixed\nlink, b2, P, Q, m1, s1, fixed\n",
             MAT_EB, SEC_EB, LEN, 1.0 + LEN);
    fx f = load(buf);
    size_t n = 0;
    double *K = NULL, *M = NULL;
    tf_diag d;
    assert_int_equal(tf_fem_matrices(f.m, f.c, 16, &n, &K, &M, &d), TF_OK);
    tf_fem_result r = solve(&f, 16, 6, 0, 1);
    assert_int_equal(r.nfreq, 6);
    for (size_t i = 0; i < 6; i += 2) {
        assert_close(r.freq_hz[i + 1], r.freq_hz[i], 1e-12, 0.0);
        double ex = hz(eb_omega(CANT_BL[i / 2], LEN, E_ST, SEC_I, RHO_ST, SEC_A));
        assert_close(r.freq_hz[i], ex, eb_tol(CANT_BL[i / 2], 16), 0.0);
    }
    for (size_t i = 0; i < 6; i++)
        for (size_t j = 0; j < i; j++) {
            double vmv = 0.0;
            for (size_t a = 0; a < n; a++)
                for (size_t b = 0; b < n; b++)
                    vmv += r.vec[a + n * i] * M[a + n * b] * r.vec[b + n * j];
            assert_close(vmv, 0.0, 0.0, 1e-9);
        }
    free(K);
    free(M);
    tf_fem_result_clear(&r);
    unload(&f);
}

/* A very stiff torsional spring on the welded tip of a cantilever holds its
 * rotation: clamped-guided beam, tan l + tanh l = 0 (2.3650, 5.4978, 8.6394). */
static double clamped_guided_eq(double l, void *p)
{
    (void)p;
    return sin(l) * cosh(l) + cos(l) * sinh(l); /* (tan + tanh) cos cosh */
}

static void test_fem_welded_joint_spring_holds_its_rotation(void **state)
{
    (void)state;
    char buf[1024];
    double EI = E_ST * SEC_I;
    snprintf(buf, sizeof buf,
             "%s\n%s\njoint, O, 0, 0\njoint, T, 0, %.17g\nground, O\n"
             "link, b, O, T, m1, s1, fixed, fixed\nspring, T, 0, 0, %.17g\n",
             MAT_EB, SEC_EB, LEN, 1e10 * EI / LEN);
    fx f = load(buf);
    tf_fem_result r = solve(&f, 32, 3, 0, 0);
    double lam[3], ex[3], tol[3];
    assert_int_equal(roots_in(clamped_guided_eq, NULL, 1.0, 10.0, 900, lam, 3), 3);
    assert_close(lam[0], 2.365020372431352, 1e-12, 0.0);
    for (int i = 0; i < 3; i++) {
        ex[i] = hz(eb_omega(lam[i], LEN, E_ST, SEC_I, RHO_ST, SEC_A));
        tol[i] = eb_tol(lam[i], 32) + 1e-9; /* + the spring's finite stiffness */
    }
    check_from_above(&r, ex, tol, 3);
    tf_fem_result_clear(&r);
    unload(&f);
}

/* Rigid drive = clamp; a very stiff drive spring tends to it; a zero-stiffness
 * drive leaves a pinned-free beam with one zero mode (tan l = tanh l). */
static double pinned_free_eq(double l, void *p)
{
    (void)p;
    return tan(l) - tanh(l);
}

static void test_fem_drive_stiffness_interpolates_clamp_and_pin(void **state)
{
    (void)state;
    char buf[1024];
    double ex[3];
    snprintf(buf, sizeof buf, "%s\n%s\njoint, O, 0, 0\njoint, T, %.17g, 0\nground, O\n"
             "link, crank, O, T, m1, s1\ndrive, crank, O\n", MAT_EB, SEC_EB, LEN);
    fx f = load(buf);
    tf_fem_result rigid = solve(&f, 16, 3, 0, 0);
    unload(&f);
    double EI = E_ST * SEC_I;
    snprintf(buf, sizeof buf, "%s\n%s\njoint, O, 0, 0\njoint, T, %.17g, 0\nground, O\n"
             "link, crank, O, T, m1, s1\ndrive, crank, O, %.17g\n", MAT_EB, SEC_EB, LEN, 1e9 * EI / LEN);
    f = load(buf);
    tf_fem_result stiff = solve(&f, 16, 3, 0, 0);
    for (int i = 0; i < 3; i++)
        assert_close(stiff.freq_hz[i], rigid.freq_hz[i], 1e-8, 0.0);
    unload(&f);
    snprintf(buf, sizeof buf, "%s\n%s\njoint, O, 0, 0\njoint, T, %.17g, 0\nground, O\n"
             "link, crank, O, T, m1, s1\ndrive, crank, O, 0\n", MAT_EB, SEC_EB, LEN);
    f = load(buf);
    tf_fem_result free_ = solve(&f, 32, 3, 1, 0);
    /* roots of tan l = tanh l in (n pi, n pi + pi/2): 3.9266, 7.0686, 10.2102 */
    double tol[3];
    for (int i = 0; i < 3; i++) {
        double n = i + 1.0, l = brent_root(pinned_free_eq, NULL, n * PI + 0.1, n * PI + 0.5 * PI - 0.01);
        ex[i] = hz(eb_omega(l, LEN, E_ST, SEC_I, RHO_ST, SEC_A));
        tol[i] = eb_tol(l, 32);
    }
    assert_close(ex[0], hz(eb_omega(3.926602312047919, LEN, E_ST, SEC_I, RHO_ST, SEC_A)), 1e-14, 0.0);
    check_from_above(&free_, ex, tol, 3);
    unload(&f);
    tf_fem_result_clear(&rigid);
    tf_fem_result_clear(&stiff);
    tf_fem_result_clear(&free_);
}

/* ---- mode shapes ---------------------------------------------------------- */

static void test_fem_cantilever_mode_shape_matches_closed_form(void **state)
{
    (void)state;
    double ang = 0.523;
    fx f = beam_case(MAT_EB, SEC_EB, "fixed", "pin", 1, 0, ang * 180.0 / PI, NULL);
    tf_fem_opts o = {.nel = 16, .nmodes = 2, .want_vectors = 1};
    tf_fem_result r;
    tf_diag d;
    assert_int_equal(tf_fem_solve(f.m, f.c, &o, &r, &d), TF_OK);
    for (size_t mode = 0; mode < 2; mode++) {
        double bl = CANT_BL[mode];
        double sg = (cosh(bl) + cos(bl)) / (sinh(bl) + sin(bl));
        double tipx, tipy;
        assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &r, mode, 0, LEN, &tipx, &tipy), TF_OK);
        double tip = -sin(ang) * tipx + cos(ang) * tipy; /* transverse */
        double shape_tip = cosh(bl) - cos(bl) - sg * (sinh(bl) - sin(bl));
        for (int k = 0; k <= 37; k++) {
            double s = LEN * k / 37.0, dx, dy, x = bl * s / LEN;
            assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &r, mode, 0, s, &dx, &dy), TF_OK);
            double w = -sin(ang) * dx + cos(ang) * dy, u = cos(ang) * dx + sin(ang) * dy;
            double shape = cosh(x) - cos(x) - sg * (sinh(x) - sin(x));
            assert_close(w / tip, shape / shape_tip, 0.0, 1e-4 * (mode + 1));
            assert_true(fabs(u) < 1e-6 * fabs(tip)); /* bending modes have no axial part */
        }
    }
    /* error paths */
    double dx, dy;
    assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &r, 2, 0, 0.1, &dx, &dy), TF_ERR_INTERNAL);
    assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &r, 0, 1, 0.1, &dx, &dy), TF_ERR_INTERNAL);
    assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &r, 0, 0, 1.1 * LEN, &dx, &dy), TF_ERR_INTERNAL);
    tf_fem_opts o2 = o;
    o2.nel = 8;
    assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o2, &r, 0, 0, 0.1, &dx, &dy), TF_ERR_INTERNAL);
    tf_fem_result_clear(&r);
    unload(&f);
}

static void test_fem_link_displacement_is_continuous_at_joints(void **state)
{
    (void)state;
    fx f = load(SLIDERCRANK);
    tf_fem_opts o = {.nel = 4, .nmodes = 3, .want_vectors = 1};
    tf_fem_result r;
    tf_diag d;
    assert_int_equal(tf_fem_solve(f.m, f.c, &o, &r, &d), TF_OK);
    for (size_t mode = 0; mode < 3; mode++) {
        /* A: crank end B and rod1 end A; C: rod1 end B, rod2 end A, arm end A */
        double x1, y1, x2, y2, x3, y3;
        assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &r, mode, 0, f.c->len[0], &x1, &y1), TF_OK);
        assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &r, mode, 1, 0.0, &x2, &y2), TF_OK);
        assert_close(x1, x2, 1e-14, 1e-300);
        assert_close(y1, y2, 1e-14, 1e-300);
        assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &r, mode, 1, f.c->len[1], &x1, &y1), TF_OK);
        assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &r, mode, 2, 0.0, &x2, &y2), TF_OK);
        assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &r, mode, 3, 0.0, &x3, &y3), TF_OK);
        assert_close(x1, x2, 1e-14, 1e-300);
        assert_close(x1, x3, 1e-14, 1e-300);
        assert_close(y1, y3, 1e-14, 1e-300);
        /* the slider B moves along its guide (0 deg) only; O is ground */
        assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &r, mode, 2, f.c->len[2], &x1, &y1), TF_OK);
        double big = 0.0;
        for (size_t i = 0; i < r.ndof; i++)
            if (fabs(r.vec[i + r.ndof * mode]) > big) big = fabs(r.vec[i + r.ndof * mode]);
        assert_true(fabs(y1) <= 1e-14 * big);
        assert_int_equal(tf_fem_link_displacement(f.m, f.c, &o, &r, mode, 0, 0.0, &x1, &y1), TF_OK);
        assert_true(x1 == 0.0 && y1 == 0.0);
    }
    tf_fem_result_clear(&r);
    unload(&f);
}

/* ---- error paths ---------------------------------------------------------- */

static void test_fem_rejects_bad_requests(void **state)
{
    (void)state;
    fx f = load(FOURBAR);
    tf_fem_result r;
    tf_diag d;
    tf_fem_opts o = {.nel = 0, .nmodes = 3};
    /* every failure says why, in a message of its own */
#define FAILS_WITH(call, status)                                                                   \
    do {                                                                                           \
        memset(&d, 0, sizeof d);                                                                   \
        assert_int_equal((call), (status));                                                        \
        assert_true(strncmp(d.msg, "fem: ", 5) == 0 && strlen(d.msg) > 15);                        \
    } while (0)
    FAILS_WITH(tf_fem_solve(f.m, f.c, &o, &r, &d), TF_ERR_USAGE);
    assert_int_equal(r.nfreq, 0);
    assert_null(r.freq_hz);
    o.nel = 4;
    o.nmodes = 0;
    FAILS_WITH(tf_fem_solve(f.m, f.c, &o, &r, &d), TF_ERR_USAGE);
    o.fmax_hz = HUGE_VAL;
    FAILS_WITH(tf_fem_solve(f.m, f.c, &o, &r, &d), TF_ERR_USAGE);
    o.fmax_hz = 0.0;
    o.nmodes = 3;
    FAILS_WITH(tf_fem_solve(NULL, f.c, &o, &r, &d), TF_ERR_INTERNAL);
    FAILS_WITH(tf_fem_solve(f.m, NULL, &o, &r, &d), TF_ERR_INTERNAL);
    FAILS_WITH(tf_fem_solve(f.m, f.c, NULL, &r, &d), TF_ERR_INTERNAL);
    FAILS_WITH(tf_fem_solve(f.m, f.c, &o, NULL, &d), TF_ERR_INTERNAL);
    size_t n;
    double *K, *M;
    FAILS_WITH(tf_fem_matrices(f.m, f.c, 0, &n, &K, &M, &d), TF_ERR_USAGE);
    FAILS_WITH(tf_fem_matrices(f.m, f.c, 4, NULL, &K, &M, &d), TF_ERR_INTERNAL);
    /* more modes than DOFs: all there are */
    o.nel = 1;
    o.nmodes = 1000;
    assert_int_equal(tf_fem_solve(f.m, f.c, &o, &r, &d), TF_OK);
    assert_int_equal(r.nfreq, r.ndof);
    tf_fem_result_clear(&r);
    tf_fem_result_clear(&r); /* twice is harmless */
    tf_fem_result_clear(NULL);
    unload(&f);
}

/* The banded eigenproblem's memory is O(n bw): on the four-bar (a closed
 * loop, whose reverse Cuthill-McKee order keeps a half bandwidth of a few
 * nodes at any mesh) doubling the elements doubles the unknowns and the
 * bytes (within 10 %: the constant terms), and the operations grow like
 * n^2 (the banded reduction, 6 n^2 bw): 4 times per doubling. */
static void test_fem_cost_grows_like_a_band(void **state)
{
    (void)state;
    fx f = load(FOURBAR);
    tf_diag d;
    size_t n[4];
    double w[4], b[4];
    for (int k = 0; k < 4; k++) {
        assert_int_equal(tf_fem_cost(f.m, (size_t)16 << k, 0, 6, &n[k], &w[k], &b[k], &d), TF_OK);
        if (k == 0)
            continue;
        assert_close((double)n[k] / (double)n[k - 1], 2.0, 0.02, 0);
        assert_close(b[k] / b[k - 1], 2.0, 0.1, 0);
        assert_close(w[k] / w[k - 1], 4.0, 0.1, 0);
    }
    /* 128 elements a link: 1152 unknowns in 0.41 MB (dense K and M: 21 MB) */
    assert_int_equal(n[3], 1152);
    assert_true(b[3] < 1e6);
    unload(&f);
}

/* Sizes beyond size_t are refused before anything is allocated (a huge
 * calloc would abort under AddressSanitizer), each with its own cause. */
static void test_fem_refuses_sizes_that_overflow_before_allocating(void **state)
{
    (void)state;
    fx f = load(FOURBAR);
    tf_fem_result r;
    tf_diag d;
    size_t n = 7;
    double *K = NULL, *M = NULL;
    /* DOF count 3 nlink (nel - 1) + joint unknowns: overflows */
    tf_fem_opts o = {.nel = SIZE_MAX / 2, .nmodes = 3};
    FAILS_WITH(tf_fem_solve(f.m, f.c, &o, &r, &d), TF_ERR_NOMEM);
    assert_non_null(strstr(d.msg, "DOF count"));
    assert_int_equal(r.nfreq, 0);
    /* a DOF count that fits size_t, but not the eigensolver's int: 9 nel
     * DOFs, above 2^31 (refused before the system's tables, 18 nel slots,
     * are allocated) */
    o.nel = (size_t)INT_MAX / 8;
    FAILS_WITH(tf_fem_solve(f.m, f.c, &o, &r, &d), TF_ERR_NOMEM);
    assert_non_null(strstr(d.msg, "index range"));
    /* the dense matrices of tf_fem_matrices: about 3 nlink 2^31 DOFs on 64
     * bits (2^15 on 32), n x n doubles overflow */
    o.nel = (size_t)1 << (sizeof(size_t) * 4 - 1);
    FAILS_WITH(tf_fem_matrices(f.m, f.c, o.nel, &n, &K, &M, &d), TF_ERR_NOMEM);
    assert_non_null(strstr(d.msg, "dense"));
    assert_int_equal(n, 0);
    assert_null(K);
    assert_null(M);
    unload(&f);
}
#undef FAILS_WITH

/* ---- preload: geometric stiffness, buckling, static solve ----------------- */

/* FOURBAR without its drive and with a pinned crank: one rigid motion. */
static fx fourbar_mechanism(void)
{
    char buf[2048];
    snprintf(buf, sizeof buf, "%s", FOURBAR);
    char *p = strstr(buf, "drive, crank, O2\n");
    assert_non_null(p);
    *p = '\0';
    p = strstr(buf, "fixed, pin");
    assert_non_null(p);
    memcpy(p, "pin  , pin", 10);
    return load(buf);
}

/* Solve with a preload (3 per link); fails the test on error. */
static tf_fem_result solve_pre(const fx *f, size_t nel, size_t nmodes, size_t nzero,
                               const double *pre)
{
    tf_fem_opts o = {.nel = nel, .nmodes = nmodes, .nzero = nzero, .preload = pre};
    tf_fem_result r;
    tf_diag d;
    memset(&d, 0, sizeof d);
    tf_status st = tf_fem_solve(f->m, f->c, &o, &r, &d);
    if (st != TF_OK)
        fail_msg("tf_fem_solve: %s: %s", tf_status_name(st), d.msg);
    return r;
}

/* Slopes d/ds of the cubic Hermite functions on (w1, t1, w2, t2), element
 * length h, s in [0, h]. */
static void hermite_slopes(double s, double h, double dN[4])
{
    double x = s / h;
    dN[0] = (6.0 * x * x - 6.0 * x) / h;
    dN[1] = 3.0 * x * x - 4.0 * x + 1.0;
    dN[2] = -(6.0 * x * x - 6.0 * x) / h;
    dN[3] = 3.0 * x * x - 2.0 * x;
}

/* One free link (both ends pinned at free joints: DOFs X1 Y1 X2 Y2 T1 T2),
 * one element: K_g against the integral of N(s) N_i' N_j' by composite
 * Simpson (an independent quadrature; 4000 panels: error ~1e-15), rotated
 * to global axes; for constant N also the classical N/(30 h) matrix. */
static void test_fem_geometric_element_matches_integral_and_classical_matrix(void **state)
{
    (void)state;
    const double ang = 23.7 * PI / 180.0, cs = cos(ang), sn = sin(ang), h = LEN;
    const double pre[2][3] = {{1234.5, 0.0, 0.0}, {-811.0, 2345.0, -1717.0}};
    for (int k = 0; k < 2; k++) {
        fx f = beam_case(MAT_EB, SEC_EB, "pin", "pin", 0, 0, 23.7, NULL);
        size_t n = 0;
        double *G = NULL;
        tf_diag d;
        assert_int_equal(tf_fem_geometric(f.m, f.c, 1, pre[k], &n, &G, &d), TF_OK);
        assert_int_equal(n, 6);
        /* local transverse matrix on (w1 t1 w2 t2) by Simpson */
        double gl[4][4] = {{0}}, big = 0.0;
        const int np = 4000;
        for (int p = 0; p <= np; p++) {
            double s = h * p / np, wt = (p == 0 || p == np) ? 1.0 : (p % 2 ? 4.0 : 2.0);
            double N = pre[k][0] + pre[k][1] * s + pre[k][2] * s * s, dN[4];
            hermite_slopes(s, h, dN);
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 4; j++)
                    gl[i][j] += wt * h / (3.0 * np) * N * dN[i] * dN[j];
        }
        if (k == 0) {
            double P = pre[0][0], c = P / (30.0 * h);
            double cl[4][4] = {{36 * c, 3 * h * c, -36 * c, 3 * h * c},
                               {3 * h * c, 4 * h * h * c, -3 * h * c, -h * h * c},
                               {-36 * c, -3 * h * c, 36 * c, -3 * h * c},
                               {3 * h * c, -h * h * c, -3 * h * c, 4 * h * h * c}};
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 4; j++)
                    assert_close(gl[i][j], cl[i][j], 1e-12, 1e-12 * fabs(P));
        }
        /* global DOF of (w1 t1 w2 t2): w = -sn X + cs Y */
        static const size_t wx[2] = {0, 2}, wy[2] = {1, 3}, wt_[2] = {4, 5};
        double T[4][6] = {{0}};
        for (int e = 0; e < 2; e++) {
            T[2 * e][wx[e]] = -sn;
            T[2 * e][wy[e]] = cs;
            T[2 * e + 1][wt_[e]] = 1.0;
        }
        for (size_t i = 0; i < 36; i++)
            if (fabs(G[i]) > big) big = fabs(G[i]);
        for (size_t i = 0; i < 6; i++)
            for (size_t j = 0; j < 6; j++) {
                double ex = 0.0;
                for (int a = 0; a < 4; a++)
                    for (int b = 0; b < 4; b++)
                        ex += T[a][i] * gl[a][b] * T[b][j];
                assert_close(G[i + 6 * j], ex, 0.0, 1e-12 * big);
            }
        free(G);
        unload(&f);
    }
}

/* Pinned-pinned column under a constant axial force P (tension positive):
 * omega^2 = (EI k^4 + P k^2) / mu, k = pi / L (w = sin(k s) is exact).  The
 * FEM is Rayleigh-Ritz on the exact quadratic form: from above, like h^4. */
static void test_fem_preloaded_pinned_column_converges_from_above_like_h4(void **state)
{
    (void)state;
    fx f = beam_case(MAT_EB, SEC_EB, "pin", "pin", 1, 1, -17.3, NULL);
    double EI = E_ST * SEC_I, mu = RHO_ST * SEC_A, k = PI / LEN, PE = EI * k * k;
    const double ratio[2] = {0.37, -0.61};
    for (int c = 0; c < 2; c++) {
        double pre[3] = {ratio[c] * PE, 0.0, 0.0}, err[3];
        double ex = sqrt((EI * pow(k, 4) + pre[0] * k * k) / mu) / (2.0 * PI);
        size_t nels[3] = {4, 8, 16};
        for (int m = 0; m < 3; m++) {
            tf_fem_result r = solve_pre(&f, nels[m], 1, 0, pre);
            assert_int_equal(r.nbuckled, 0);
            err[m] = r.freq_hz[0] / ex - 1.0;
            print_message("P/PE %+.2f, %2zu elements: f1 %.12g Hz, exact %.12g, rel err %.3e\n",
                          ratio[c], nels[m], r.freq_hz[0], ex, err[m]);
            assert_true(err[m] > 0);
            tf_fem_result_clear(&r);
        }
        for (int m = 0; m < 2; m++) {
            double order = log2(err[m] / err[m + 1]);
            if (!(order > 3.8 && order < 4.2))
                fail_msg("P/PE %.2f: observed order %.3f", ratio[c], order);
        }
        assert_true(err[2] < 1e-5);
    }
    unload(&f);
}

/* Compression beyond the Euler load pi^2 EI / L^2 buckles the column: the
 * count of negative eigenvalues of K + K_g is 0 just below it, 1 just above
 * (and 2 above the second load 4 pi^2 EI / L^2); the frequencies returned
 * are the positive ones: above the first load the first one is the second
 * mode of the column, omega^2 = (EI (2k)^4 + P (2k)^2) / mu. */
static void test_fem_buckled_column_counts_negative_eigenvalues(void **state)
{
    (void)state;
    fx f = beam_case(MAT_EB, SEC_EB, "pin", "pin", 1, 1, 61.0, NULL);
    double EI = E_ST * SEC_I, mu = RHO_ST * SEC_A, k = PI / LEN, PE = EI * k * k;
    const double ratio[4] = {-0.999, -1.001, -3.99, -4.01};
    const size_t want[4] = {0, 1, 1, 2};
    for (int c = 0; c < 4; c++) {
        double pre[3] = {ratio[c] * PE, 0.0, 0.0};
        tf_fem_result r = solve_pre(&f, 16, 2, 0, pre);
        assert_int_equal(r.nbuckled, want[c]);
        /* the lowest positive mode: index nbuckled of the column's modes */
        double kk = (double)(want[c] + 1) * k;
        double ex = sqrt((EI * pow(kk, 4) + pre[0] * kk * kk) / mu) / (2.0 * PI);
        assert_true(r.nfreq == 2);
        double rel = r.freq_hz[0] / ex - 1.0;
        /* just below a critical load omega is small: compare omega^2
         * relative to the unloaded value */
        double w2 = pow(2.0 * PI * r.freq_hz[0], 2), w2e = pow(2.0 * PI * ex, 2);
        double w20 = EI * pow(kk, 4) / mu, tol = 2.0 * eb_tol(kk * LEN, 16);
        assert_true(w2 > w2e);
        if (!(w2 - w2e < tol * w20))
            fail_msg("P/PE %.3f: f %.9g Hz, exact %.9g (rel %.2e)", ratio[c], r.freq_hz[0], ex, rel);
        tf_fem_result_clear(&r);
    }
    unload(&f);
}

/* A free-free beam (3 zero modes) in compression: the rigid rotation takes
 * the dead compressive end loads' negative string energy (one buckled
 * mode), the two rigid translations stay zero modes, and the elastic
 * frequencies follow. */
static void test_fem_buckled_modes_come_before_the_zero_modes(void **state)
{
    (void)state;
    fx f = beam_case(MAT_EB, SEC_EB, "pin", "pin", 0, 0, 12.0, NULL);
    double EI = E_ST * SEC_I, PE = EI * PI * PI / (LEN * LEN);
    double pre[3] = {-1e-3 * PE, 0.0, 0.0};
    tf_fem_result r0 = solve(&f, 16, 2, 3, 0), r = solve_pre(&f, 16, 2, 2, pre);
    assert_int_equal(r.nbuckled, 1);
    assert_int_equal(r.nfreq, 2);
    for (int i = 0; i < 2; i++) {
        assert_true(r.freq_hz[i] < r0.freq_hz[i]); /* compression softens */
        assert_close(r.freq_hz[i], r0.freq_hz[i], 2e-3, 0.0);
    }
    tf_fem_result_clear(&r0);
    tf_fem_result_clear(&r);
    /* tension instead: nothing buckles, the rotation is no longer a zero mode */
    pre[0] = 1e-3 * PE;
    r = solve_pre(&f, 16, 3, 2, pre);
    assert_int_equal(r.nbuckled, 0);
    tf_fem_result_clear(&r);
    unload(&f);
}

/* Timoshenko pinned-pinned column in tension: the axial term on the slope of
 * the deflected axis, w = W sin(k s), psi = Psi cos(k s):
 *   [(kGA + P) k^2 - mu x, -kGA k; -kGA k, EI k^2 + kGA - rho I x] = 0. */
static double timo_ss_omega_p(double L, double E, double G, double ks, double rho, double A,
                              double I, double P)
{
    double k = PI / L, mu = rho * A, rI = rho * I, kGA = ks * G * A, EI = E * I;
    double A1 = (kGA + P) * k * k, B1 = EI * k * k + kGA;
    double a = mu * rI, b = -(mu * B1 + rI * A1), c = A1 * B1 - kGA * kGA * k * k;
    return sqrt(2.0 * c / (-b + sqrt(b * b - 4.0 * a * c)));
}

static void test_fem_preloaded_timoshenko_column_matches_exact(void **state)
{
    (void)state;
    double A = 0.0413 * 0.1207, I = 0.0413 * pow(0.1207, 3) / 12.0, G = E_ST / 2.6;
    char sec[128], mat[128];
    snprintf(sec, sizeof sec, "section, s1, %.17g, %.17g", A, I);
    snprintf(mat, sizeof mat, "material, m1, 2.385e11, 7833, %.17g", G);
    fx f = beam_case(mat, sec, "pin", "pin", 1, 1, 0.0, NULL);
    double PE = E_ST * I * PI * PI / (LEN * LEN), pre[3] = {0.43 * PE, 0.0, 0.0};
    tf_fem_result a = solve_pre(&f, 32, 1, 0, pre), b = solve_pre(&f, 64, 1, 0, pre);
    double ex = hz(timo_ss_omega_p(LEN, E_ST, G, 5.0 / 6.0, RHO_ST, A, I, pre[0]));
    double ea = a.freq_hz[0] / ex - 1.0, eb = b.freq_hz[0] / ex - 1.0;
    print_message("Timoshenko P = 0.43 PE: 32 el %.3e, 64 el %.3e, Richardson %.3e\n", ea, eb,
                  (4.0 * b.freq_hz[0] - a.freq_hz[0]) / 3.0 / ex - 1.0);
    assert_true(eb > 0 && ea > eb);
    double order = log2(ea / eb);
    if (!(order > 1.9 && order < 2.1))
        fail_msg("observed order %.3f", order);
    assert_close((4.0 * b.freq_hz[0] - a.freq_hz[0]) / 3.0, ex, 1e-7, 0.0);
    tf_fem_result_clear(&a);
    tf_fem_result_clear(&b);
    unload(&f);
}

/* The rotating cantilever with geometric stiffness only (flapwise,
 * Southwell): N(s) = rho A Omega^2 (L^2 - s^2) / 2, clamped at s = 0.
 * Non-dimensional frequencies omega sqrt(rho A L^4 / EI) at lambda = Omega
 * sqrt(rho A L^4 / EI): Wright, Smith, Thresher & Wang, J. Appl. Mech. 49
 * (1982) 197-202 (the same values as Hodges & Rutkowski, AIAA J. 19 (1981)
 * 1459-1466), to one unit of the fourth decimal (the converged value:
 * Richardson from 16 and 64 elements).  The table could not be re-read from
 * the paper when this test was written: its values are a transcription of
 * the commonly quoted ones, uncertain in the last digit (lambda = 4 mode 2
 * is 24.27335 here and 24.2733494 in the 30-digit mpmath reference of
 * scripts/refs/beamcol_ref.py; lambda = 6 mode 3 is 66.68391), hence one
 * unit.  The authority at 1e-10 is that reference (tests/test_beam.c). */
static void test_fem_rotating_cantilever_matches_published_southwell_values(void **state)
{
    (void)state;
    static const double lam[5] = {0.0, 2.0, 4.0, 6.0, 12.0};
    static const double tab[5][3] = {{3.5160, 22.0345, 61.6972},
                                     {4.1373, 22.6149, 62.2732},
                                     {5.5850, 24.2734, 63.9668},
                                     {7.3604, 26.8091, 66.6840},
                                     {13.1702, 37.6031, 79.6145}};
    fx f = beam_case(MAT_EB, SEC_EB, "fixed", "pin", 1, 0, 0.0, NULL);
    double EI = E_ST * SEC_I, mu = RHO_ST * SEC_A, L = LEN;
    double scale = sqrt(mu * pow(L, 4) / EI);
    for (int c = 0; c < 5; c++) {
        double Om = lam[c] / scale, pre[3] = {0.5 * mu * Om * Om * L * L, 0.0, -0.5 * mu * Om * Om};
        const size_t nels[4] = {4, 8, 16, 64};
        double v[4][3];
        for (int m = 0; m < 4; m++) {
            tf_fem_result r = solve_pre(&f, nels[m], 3, 0, pre);
            assert_int_equal(r.nbuckled, 0);
            for (int i = 0; i < 3; i++)
                v[m][i] = 2.0 * PI * r.freq_hz[i] * scale;
            tf_fem_result_clear(&r);
        }
        for (int i = 0; i < 3; i++) {
            /* h^4: (e8 - e16) / (e16 - e64) = 15 * 256 / 255 = 15.06 */
            double q1 = (v[1][i] - v[2][i]) / (v[2][i] - v[3][i]);
            print_message("lambda %4.1f mode %d: 4 el %.6f, 8 el %.6f, 16 el %.6f, 64 el %.8f, "
                          "table %.4f, (f8 - f16) / (f16 - f64) %.2f\n",
                          lam[c], i + 1, v[0][i], v[1][i], v[2][i], v[3][i], tab[c][i], q1);
            /* Richardson from 16 and 64 elements (h^4): the converged value */
            double rich = v[3][i] + (v[3][i] - v[2][i]) / 255.0;
            print_message("    Richardson %.7f, table - it: %+.2f units of the last digit\n", rich,
                          (tab[c][i] - rich) / 1e-4);
            if (fabs(rich - tab[c][i]) > 1e-4)
                fail_msg("lambda %.1f mode %d: fem %.6f, published %.4f", lam[c], i + 1, rich,
                         tab[c][i]);
            assert_true(v[0][i] > v[1][i] && v[1][i] > v[2][i] && v[2][i] > v[3][i]);
            if (!(q1 > 13.0 && q1 < 17.0)) /* order 3.7 .. 4.1 */
                fail_msg("lambda %.1f mode %d: difference ratio %.2f", lam[c], i + 1, q1);
        }
    }
    unload(&f);
}

/* An all-zero preload adds exact zeros: the same numbers, bit for bit, as no
 * preload (with and without zero modes, with vectors). */
static void test_fem_zero_preload_is_bit_identical_to_none(void **state)
{
    (void)state;
    const char *cases[2] = {FOURBAR, SLIDERCRANK};
    for (int k = 0; k < 3; k++) {
        fx f;
        size_t nzero = 0;
        if (k < 2) {
            f = load(cases[k]);
        } else { /* a mechanism: one zero mode */
            f = fourbar_mechanism();
            nzero = 1;
        }
        double *zeros = calloc(3 * f.m->nlink, sizeof *zeros);
        assert_non_null(zeros);
        tf_fem_result a = solve(&f, 8, 5, nzero, 1), b;
        tf_fem_opts o = {.nel = 8, .nmodes = 5, .nzero = nzero, .want_vectors = 1, .preload = zeros};
        tf_diag d;
        assert_int_equal(tf_fem_solve(f.m, f.c, &o, &b, &d), TF_OK);
        assert_int_equal(b.nbuckled, 0);
        assert_int_equal(a.nfreq, b.nfreq);
        assert_int_equal(a.ndof, b.ndof);
        assert_memory_equal(a.freq_hz, b.freq_hz, a.nfreq * sizeof *a.freq_hz);
        assert_memory_equal(a.vec, b.vec, a.nfreq * a.ndof * sizeof *a.vec);
        assert_memory_equal(&a.roundoff_rel, &b.roundoff_rel, sizeof a.roundoff_rel);
        tf_fem_result_clear(&a);
        tf_fem_result_clear(&b);
        free(zeros);
        unload(&f);
    }
}

/* Static: a cantilever (clamped at s = 0) under q_x = qx0 + qx1 s carries
 * N(s) = qx0 (L - s) + qx1 (L^2 - s^2) / 2 whatever its transverse load;
 * a bar clamped at both ends under uniform q_x: N(s) = q (L/2 - s).  Exact
 * at any mesh; the clamp takes the whole load, the free tip nothing. */
static void test_fem_static_axial_force_of_bars_is_exact(void **state)
{
    (void)state;
    const double L = LEN, ang = 37.0 * PI / 180.0, qx0 = 1713.0, qx1 = -911.0, qy0 = 523.0,
                 qy1 = 301.0;
    const size_t nels[3] = {1, 3, 8};
    fx f = beam_case(MAT_EB, SEC_EB, "fixed", "pin", 1, 0, 37.0, NULL);
    for (int m = 0; m < 3; m++) {
        double ql[4] = {qx0, qx1, qy0, qy1}, np[3], ends[6];
        tf_fem_loads q = {ql, NULL, NULL};
        tf_diag d;
        assert_int_equal(tf_fem_static(f.m, f.c, nels[m], &q, np, ends, &d), TF_OK);
        double scale = fabs(qx0) * L;
        assert_close(np[0], qx0 * L + 0.5 * qx1 * L * L, 0.0, 1e-11 * scale);
        assert_close(np[1], -qx0, 0.0, 0.0);
        assert_close(np[2], -0.5 * qx1, 0.0, 0.0);
        /* resultant of the loads, global */
        double Rx = qx0 * L + 0.5 * qx1 * L * L, Ry = qy0 * L + 0.5 * qy1 * L * L;
        double Fx = cos(ang) * Rx - sin(ang) * Ry, Fy = sin(ang) * Rx + cos(ang) * Ry;
        double Mz = qy0 * L * L / 2.0 + qy1 * L * L * L / 3.0; /* about end A */
        double big = fabs(Fx) + fabs(Fy) + fabs(Mz);
        assert_close(ends[0], -Fx, 0.0, 1e-10 * big);
        assert_close(ends[1], -Fy, 0.0, 1e-10 * big);
        assert_close(ends[2], -Mz, 0.0, 1e-10 * big);
        for (int i = 3; i < 6; i++)
            assert_close(ends[i], 0.0, 0.0, 1e-10 * big);
    }
    unload(&f);
    f = beam_case(MAT_EB, SEC_EB, "fixed", "fixed", 1, 1, -73.0, NULL);
    for (int m = 0; m < 3; m++) {
        double ql[4] = {qx0, 0.0, 0.0, 0.0}, np[3];
        tf_fem_loads q = {ql, NULL, NULL};
        tf_diag d;
        assert_int_equal(tf_fem_static(f.m, f.c, nels[m], &q, np, NULL, &d), TF_OK);
        assert_close(np[0], 0.5 * qx0 * L, 0.0, 1e-11 * fabs(qx0) * L);
    }
    unload(&f);
}

/* Load resultant (global force and moment about the origin) of link l's
 * distributed load ql = (qx0, qx1, qy0, qy1), exact for linear loads. */
static void link_load_resultant(const fx *f, size_t l, const double ql[4], double R[3])
{
    double L = f->c->len[l], cs = cos(f->c->phi[l]), sn = sin(f->c->phi[l]);
    size_t jA = f->m->link[l].joint[0];
    double pA[2] = {f->c->x[jA], f->c->y[jA]};
    double Fx0 = ql[0] * L + 0.5 * ql[1] * L * L, Fy0 = ql[2] * L + 0.5 * ql[3] * L * L;
    /* moment about end A of the transverse part (axial loads have no arm) */
    double M0 = ql[2] * L * L / 2.0 + ql[3] * L * L * L / 3.0;
    R[0] = cs * Fx0 - sn * Fy0;
    R[1] = sn * Fx0 + cs * Fy0;
    R[2] = M0 + pA[0] * R[1] - pA[1] * R[0];
}

/* The portal frame under a lateral force and moment at its corners and
 * linear member loads: the ground reactions balance the loads, every
 * corner is in equilibrium, each link's axial force at end B agrees with
 * its end force there, and the axial forces are the same at every mesh (the
 * nodal solution of consistent loads is exact for Euler-Bernoulli elements:
 * their shape functions solve the homogeneous equation). */
static void test_fem_static_portal_frame_is_in_equilibrium_and_mesh_independent(void **state)
{
    (void)state;
    tf_model *m = NULL;
    tf_diag d;
    assert_int_equal(tf_case_read_path(TF_SRC("cases/portal_frame.csv"), &m, &d), TF_OK);
    fx f = {m, tf_config_alloc(m)};
    assert_non_null(f.c);
    tf_config_reference(f.m, f.c);
    assert_int_equal(m->nlink, 3);
    /* column1 G1-T1, beam T1-T2, column2 T2-G2; joints G1 T1 T2 G2 */
    double ql[12] = {310.0, -170.0, -420.0, 95.0, /* column1: axial and wind */
                     -55.0, 80.0, -1250.0, 310.0, /* beam: axial, weight-like */
                     0.0, 140.0, 260.0, -75.0};   /* column2 */
    double jl[12] = {0, 0, 0, 1234.0, -321.0, 47.0, -211.0, 0.0, -19.0, 0, 0, 0};
    tf_fem_loads q = {ql, jl, NULL};
    const size_t nels[4] = {1, 2, 5, 16};
    double np[4][9], ends[6 * 3];
    for (int k = 0; k < 4; k++) {
        assert_int_equal(tf_fem_static(f.m, f.c, nels[k], &q, np[k], ends, &d), TF_OK);
        double tot[3] = {0, 0, 0}, big = 0.0;
        for (size_t l = 0; l < 3; l++) {
            double R[3];
            link_load_resultant(&f, l, ql + 4 * l, R);
            for (int i = 0; i < 3; i++) {
                tot[i] += R[i];
                big += fabs(R[i]);
            }
        }
        for (size_t j = 0; j < 4; j++) {
            double p[2] = {f.c->x[j], f.c->y[j]};
            tot[0] += jl[3 * j];
            tot[1] += jl[3 * j + 1];
            tot[2] += jl[3 * j + 2] + p[0] * jl[3 * j + 1] - p[1] * jl[3 * j];
        }
        /* reactions: what the links' ends at the ground joints receive */
        const double *rA = ends + 0, *rB = ends + 2 * 6 + 3;
        double pG1[2] = {f.c->x[0], f.c->y[0]}, pG2[2] = {f.c->x[3], f.c->y[3]};
        tot[0] += rA[0] + rB[0];
        tot[1] += rA[1] + rB[1];
        tot[2] += rA[2] + pG1[0] * rA[1] - pG1[1] * rA[0] + rB[2] + pG2[0] * rB[1] - pG2[1] * rB[0];
        for (int i = 0; i < 3; i++)
            assert_close(tot[i], 0.0, 0.0, 1e-10 * big);
        /* corners: the ends there receive the joint loads */
        for (int i = 0; i < 3; i++) {
            assert_close(ends[0 * 6 + 3 + i] + ends[1 * 6 + i], jl[3 * 1 + i], 0.0, 1e-10 * big);
            assert_close(ends[1 * 6 + 3 + i] + ends[2 * 6 + i], jl[3 * 2 + i], 0.0, 1e-10 * big);
        }
        /* end B: N(L) = F_B . e */
        for (size_t l = 0; l < 3; l++) {
            double L = f.c->len[l], e[2] = {cos(f.c->phi[l]), sin(f.c->phi[l])};
            double NL = np[k][3 * l] + np[k][3 * l + 1] * L + np[k][3 * l + 2] * L * L;
            assert_close(NL, ends[6 * l + 3] * e[0] + ends[6 * l + 4] * e[1], 0.0, 1e-9 * big);
        }
    }
    for (int k = 1; k < 4; k++)
        for (int i = 0; i < 9; i++) {
            print_message("portal, link %d: N(0) %.12g N (1 element) vs %.12g N (%zu elements)\n",
                          i / 3, np[0][i], np[k][i], nels[k]);
            assert_close(np[k][i], np[0][i], 1e-10, 1e-9);
            i += 2;
        }
    unload(&f);
}

/* A model with a rigid motion has no static solution: TF_ERR_CASE. */
static void test_fem_static_refuses_a_mechanism(void **state)
{
    (void)state;
    fx f = fourbar_mechanism();
    double np[9];
    tf_fem_loads q = {NULL, NULL, NULL};
    tf_diag d;
    memset(&d, 0, sizeof d);
    assert_int_equal(tf_fem_static(f.m, f.c, 4, &q, np, NULL, &d), TF_ERR_CASE);
    assert_non_null(strstr(d.msg, "the preload needs a model with no zero-frequency mode"));
    unload(&f);
}

int main(void)
{
    gsl_set_error_handler_off();
    init_sections();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fem_matrices_are_symmetric_and_mass_is_positive_definite),
        cmocka_unit_test(test_fem_eigenpairs_have_small_residuals_and_are_mass_orthonormal),
        cmocka_unit_test(test_fem_pinned_pinned_beam_matches_closed_form_first_four_modes),
        cmocka_unit_test(test_fem_clamped_clamped_beam_matches_closed_form_first_four_modes),
        cmocka_unit_test(test_fem_cantilever_matches_closed_form_first_four_modes),
        cmocka_unit_test(test_fem_cantilever_with_tip_mass_matches_frequency_equation),
        cmocka_unit_test(test_fem_cantilever_with_tip_mass_and_rotary_inertia_matches_frequency_equation),
        cmocka_unit_test(test_fem_cantilever_axial_modes_match_fixed_free_rod),
        cmocka_unit_test(test_fem_free_free_beam_has_three_zero_modes_then_closed_form),
        cmocka_unit_test(test_fem_free_free_bar_solves_on_every_mesh),
        cmocka_unit_test(test_fem_timoshenko_simply_supported_beam_matches_exact),
        cmocka_unit_test(test_fem_nested_refinement_lowers_every_frequency_monotonically),
        cmocka_unit_test(test_fem_cantilever_bending_error_falls_like_h4),
        cmocka_unit_test(test_fem_refinement_recovers_lowest_frequency_of_slender_fine_mesh),
        cmocka_unit_test(test_fem_fourbar_and_slider_crank_at_other_crank_angles_converge),
        cmocka_unit_test(test_fem_fourbar_without_drive_skips_its_one_zero_mode),
        cmocka_unit_test(test_fem_fmax_returns_exactly_the_frequencies_below_it),
        cmocka_unit_test(test_fem_rotated_slider_crank_has_the_same_frequencies),
        cmocka_unit_test(test_fem_repeated_frequencies_are_listed_per_multiplicity),
        cmocka_unit_test(test_fem_welded_joint_spring_holds_its_rotation),
        cmocka_unit_test(test_fem_drive_stiffness_interpolates_clamp_and_pin),
        cmocka_unit_test(test_fem_cantilever_mode_shape_matches_closed_form),
        cmocka_unit_test(test_fem_link_displacement_is_continuous_at_joints),
        cmocka_unit_test(test_fem_rejects_bad_requests),
        cmocka_unit_test(test_fem_cost_grows_like_a_band),
        cmocka_unit_test(test_fem_refuses_sizes_that_overflow_before_allocating),
        cmocka_unit_test(test_fem_geometric_element_matches_integral_and_classical_matrix),
        cmocka_unit_test(test_fem_preloaded_pinned_column_converges_from_above_like_h4),
        cmocka_unit_test(test_fem_buckled_column_counts_negative_eigenvalues),
        cmocka_unit_test(test_fem_buckled_modes_come_before_the_zero_modes),
        cmocka_unit_test(test_fem_preloaded_timoshenko_column_matches_exact),
        cmocka_unit_test(test_fem_rotating_cantilever_matches_published_southwell_values),
        cmocka_unit_test(test_fem_zero_preload_is_bit_identical_to_none),
        cmocka_unit_test(test_fem_static_axial_force_of_bars_is_exact),
        cmocka_unit_test(test_fem_static_portal_frame_is_in_equilibrium_and_mesh_independent),
        cmocka_unit_test(test_fem_static_refuses_a_mechanism),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
