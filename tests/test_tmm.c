/* Transfer matrix engine + certified root search: closed forms of single
 * beams (bending and axial interleaved, 20 modes), invariants (mirror,
 * rotation, E scaling, geometric similarity), repeated roots of a symmetric
 * frame, the Wittrick-Williams count, and agreement with the FEM model. */
#include "testutil.h"
#include "const.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "tmfreq/case.h"
#include "tmfreq/kinematics.h"
#include "tmfreq/shape.h"
#include "tmfreq/limits.h"
#include "tmfreq/solver.h"
#include "roots.h"
#include "tmm.h"
#include "tmfreq/limits.h"

/* Material and section of the single-beam tests (non-round on purpose). */
#define E_ 2.385e11   /* Pa */
#define RHO_ 7833.0   /* kg/m^3 */
#define A_ 3.1e-4     /* m^2 */
#define I_ 2.2e-9     /* m^4 */
#define L_ 0.731      /* m */

static tf_model *read_case(const char *text)
{
    tf_model *m = NULL;
    tf_diag d;
    tf_status st = tf_case_read_string(text, &m, &d);
    if (st != TF_OK) fail_msg("case: line %ld: %s", d.line, d.msg);
    return m;
}

/* A transfer matrix workspace for m (fails the test with its cause). */
static tf_tmm *tmm_for(const tf_model *m)
{
    tf_tmm *w = NULL;
    tf_diag d;
    if (tf_tmm_alloc(m, &w, &d) != TF_OK) fail_msg("tmm: %s", d.msg);
    return w;
}

/* Frequencies (Hz) at the reference configuration. */
static size_t solve(const tf_model *m, tf_method meth, size_t nmodes, double tol, size_t nel,
                    double *f, size_t *nzero)
{
    tf_solver_opts o = { meth, nmodes, 0.0, tol, nel };
    tf_solver *s = tf_test_solver(m, &o);
    assert_non_null(s);
    tf_config *c = tf_config_alloc(m);
    assert_non_null(c);
    tf_config_reference(m, c);
    size_t n = 0, nz = 0;
    tf_diag d;
    tf_status st = tf_solver_run(s, c, NULL, 0, f, nmodes, &n, &nz, &d);
    if (st != TF_OK) fail_msg("solver: %s", d.msg);
    if (nzero) *nzero = nz;
    tf_config_free(c);
    tf_solver_free(s);
    return n;
}

/* ---- closed forms, solved here with GSL (an independent evaluation) ------ */
typedef double (*chareq)(double lam, void *p);

static double root_near(chareq fn, void *p, double lo, double hi)
{
    gsl_function F = { fn, p };
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_root_fsolver_set(s, &F, lo, hi);
    double r = 0;
    for (int i = 0; i < 200; i++) {
        gsl_root_fsolver_iterate(s);
        r = gsl_root_fsolver_root(s);
        if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0,
                                   1e-15) == GSL_SUCCESS)
            break;
    }
    gsl_root_fsolver_free(s);
    return r;
}

/* clamped-free: 1 + cos cosh = 0, divided by cosh */
static double eq_cf(double x, void *p) { (void)p; return cos(x) + 1.0 / cosh(x); }
/* clamped-clamped: 1 - cos cosh = 0 */
static double eq_cc(double x, void *p) { (void)p; return cos(x) - 1.0 / cosh(x); }
/* clamped-free with tip mass ratio r = M/(rho A L) (e.g. Blevins, Formulas
 * for natural frequency and mode shape, table 8-8):
 * 1 + cos cosh + r x (cos sinh - sin cosh) = 0, divided by cosh */
static double eq_cf_tip(double x, void *p)
{
    double r = *(const double *)p;
    return 1.0 / cosh(x) + cos(x) + r * x * (cos(x) * tanh(x) - sin(x));
}
/* axial fixed-mass: kL tan(kL) = 1/r, written without poles */
static double eq_ax_tip(double x, void *p)
{
    double r = *(const double *)p;
    return x * sin(x) - cos(x) / r;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* f = (lam/L)^2 sqrt(EI/(rho A)) / (2 pi) */
static double f_bend(double lam) { return lam * lam / (L_ * L_) * sqrt(E_ * I_ / (RHO_ * A_)) / (2 * TF_PI); }
/* f = (kL) c / (2 pi L) */
static double f_axial(double kl) { return kl * sqrt(E_ / RHO_) / (2 * TF_PI * L_); }

static char *beam_case(char *buf, size_t n, double angle_deg, const char *endA, const char *endB,
                       int ground_b, double tipmass)
{
    double a = angle_deg * TF_PI / 180.0;
    snprintf(buf, n,
             "material, st, %.17g, %.17g\n"
             "section, s, %.17g, %.17g\n"
             "joint, A, 0.1234, -0.05\n"
             "joint, B, %.17g, %.17g, %.17g\n"
             "ground, A%s\n"
             "link, beam, A, B, st, s, %s, %s\n",
             E_, RHO_, A_, I_, 0.1234 + L_ * cos(a), -0.05 + L_ * sin(a), tipmass,
             ground_b ? ", B" : "", endA, endB);
    return buf;
}

static void check_against(const double *f, const double *ref, size_t n, double rtol)
{
    for (size_t i = 0; i < n; i++) {
        if (!(fabs(f[i] - ref[i]) <= rtol * ref[i]))
            fail_msg("mode %zu: %.15g Hz, closed form %.15g Hz (rel %.3g)", i + 1, f[i], ref[i],
                     fabs(f[i] - ref[i]) / ref[i]);
    }
}

#define NM 20

static void test_tmm_cantilever_matches_closed_form_first_20_modes(void **state)
{
    (void)state;
    char buf[1024];
    tf_model *m = read_case(beam_case(buf, sizeof buf, 33.3, "fixed", "pin", 0, 0.0));
    double ref[64];
    size_t nr = 0;
    for (int i = 1; i <= 30; i++) ref[nr++] = f_bend(root_near(eq_cf, NULL, (i - 0.5) * TF_PI - 1.2, (i - 0.5) * TF_PI + 1.2));
    for (int k = 1; k <= 10; k++) ref[nr++] = f_axial((2 * k - 1) * TF_PI / 2);
    qsort(ref, nr, sizeof *ref, cmp_double);
    double f[NM];
    size_t nz;
    assert_int_equal(solve(m, TF_METHOD_TMM, NM, 1e-13, 0, f, &nz), NM);
    assert_int_equal(nz, 0);
    check_against(f, ref, NM, 1e-10);
    tf_model_free(m);
}

static void test_tmm_clamped_clamped_matches_closed_form_first_20_modes(void **state)
{
    (void)state;
    char buf[1024];
    tf_model *m = read_case(beam_case(buf, sizeof buf, -71.0, "fixed", "fixed", 1, 0.0));
    double ref[64];
    size_t nr = 0;
    for (int i = 1; i <= 30; i++) ref[nr++] = f_bend(root_near(eq_cc, NULL, (i + 0.5) * TF_PI - 1.2, (i + 0.5) * TF_PI + 1.2));
    for (int k = 1; k <= 10; k++) ref[nr++] = f_axial(k * TF_PI);
    qsort(ref, nr, sizeof *ref, cmp_double);
    double f[NM];
    assert_int_equal(solve(m, TF_METHOD_TMM, NM, 1e-13, 0, f, NULL), NM);
    check_against(f, ref, NM, 1e-10);
    tf_model_free(m);
}

static void test_tmm_pinned_pinned_matches_closed_form_first_20_modes(void **state)
{
    (void)state;
    char buf[1024];
    tf_model *m = read_case(beam_case(buf, sizeof buf, 90.0, "pin", "pin", 1, 0.0));
    double ref[64];
    size_t nr = 0;
    for (int i = 1; i <= 30; i++) ref[nr++] = f_bend(i * TF_PI);
    for (int k = 1; k <= 10; k++) ref[nr++] = f_axial(k * TF_PI);
    qsort(ref, nr, sizeof *ref, cmp_double);
    double f[NM];
    assert_int_equal(solve(m, TF_METHOD_TMM, NM, 1e-13, 0, f, NULL), NM);
    check_against(f, ref, NM, 1e-10);
    tf_model_free(m);
}

static void test_tmm_cantilever_with_tip_mass_matches_closed_form(void **state)
{
    (void)state;
    char buf[1024];
    double beam_mass = RHO_ * A_ * L_, M = 0.37 * beam_mass, r = M / beam_mass;
    tf_model *m = read_case(beam_case(buf, sizeof buf, 12.5, "fixed", "pin", 0, M));
    double ref[64];
    size_t nr = 0;
    /* roots of the tip-mass equation: one in each ((i-1) pi, i pi), i >= 1 */
    for (int i = 1; i <= 24; i++) {
        double lo = (i - 1) * TF_PI + 1e-9, hi = i * TF_PI - 1e-9;
        if (eq_cf_tip(lo, &r) * eq_cf_tip(hi, &r) < 0) ref[nr++] = f_bend(root_near(eq_cf_tip, &r, lo, hi));
    }
    for (int k = 0; k < 8; k++) ref[nr++] = f_axial(root_near(eq_ax_tip, &r, k * TF_PI + 1e-12, k * TF_PI + TF_PI / 2));
    qsort(ref, nr, sizeof *ref, cmp_double);
    assert_true(nr >= 16);
    double f[16];
    assert_int_equal(solve(m, TF_METHOD_TMM, 16, 1e-13, 0, f, NULL), 16);
    check_against(f, ref, 16, 1e-10);
    tf_model_free(m);
}

/* A pinned-pinned Timoshenko beam (the case gives G): both spectra of the
 * simply supported beam (Timoshenko 1921; e.g. Han, Benaroya & Wei, J. Sound
 * Vib. 225 (1999) 935): for a = n pi / L, Omega = omega^2 solves
 *   mu rhoI Omega^2 - Omega (mu EI a^2 + mu kGA + rhoI kGA a^2) + kGA EI a^4 = 0,
 * interleaved with the axial modes n pi c / L (both ends are ground). */
static void test_tmm_pinned_pinned_timoshenko_matches_two_spectrum_closed_form(void **state)
{
    (void)state;
    const double E = 2.07e11, G = 7.93e10, rho = 7861.0, A = 2.9e-3, I = 2.3e-6, kap = 0.853;
    const double L = 0.913;
    char buf[1024];
    snprintf(buf, sizeof buf,
             "material, st, %.17g, %.17g, %.17g\nsection, s, %.17g, %.17g, %.17g\n"
             "joint, A, 0, 0\njoint, B, %.17g, 0\nground, A, B\nlink, beam, A, B, st, s, pin, pin\n",
             E, rho, G, A, I, kap, L);
    tf_model *m = read_case(buf);
    double mu = rho * A, rI = rho * I, EI = E * I, kGA = kap * G * A;
    double ref[200];
    size_t nr = 0;
    for (int n = 1; n <= 40; n++) {
        double a = n * TF_PI / L;
        double qa = mu * rI, qb = -(mu * EI * a * a + mu * kGA + rI * kGA * a * a), qc = kGA * EI * a * a * a * a;
        double disc = sqrt(qb * qb - 4 * qa * qc);
        /* the smaller root without cancellation: c / (q * a) form */
        double big = (-qb + disc) / (2 * qa), small = qc / (qa * big);
        ref[nr++] = sqrt(small) / (2 * TF_PI);
        ref[nr++] = sqrt(big) / (2 * TF_PI);
        ref[nr++] = n * sqrt(E / rho) / (2 * L);
    }
    /* n = 0 of the second spectrum: the pure shear mode at omega_c =
     * sqrt(kGA / rhoI), w = 0, psi uniform (free to turn at pinned ends) */
    ref[nr++] = sqrt(kGA / rI) / (2 * TF_PI);
    qsort(ref, nr, sizeof *ref, cmp_double);
    enum { N = 24 };
    double f[N];
    assert_int_equal(solve(m, TF_METHOD_TMM, N, 1e-13, 0, f, NULL), N);
    check_against(f, ref, N, 1e-9);
    tf_model_free(m);
}

/* Slender limit: a Timoshenko beam tends to Euler-Bernoulli; the first-order
 * correction of mode n is -(n pi r / L)^2 (1 + E / (k G)) / 2 (r^2 = I / A). */
static void test_tmm_slender_timoshenko_tends_to_euler_bernoulli(void **state)
{
    (void)state;
    const double E = 2.07e11, G = 7.93e10, rho = 7861.0, A = 1.3e-4, I = 1.4e-9, kap = 0.85;
    const double L = 2.713;
    char buf[1024];
    double ft[3], fe[3];
    for (int timo = 0; timo < 2; timo++) {
        snprintf(buf, sizeof buf,
                 "material, st, %.17g, %.17g%s\nsection, s, %.17g, %.17g, %.17g\n"
                 "joint, A, 0, 0\njoint, B, %.17g, 0\nground, A, B\nlink, beam, A, B, st, s, pin, pin\n",
                 E, rho, timo ? ", 7.93e10" : "", A, I, kap, L);
        tf_model *m = read_case(buf);
        assert_int_equal(solve(m, TF_METHOD_TMM, 3, 1e-13, 0, timo ? ft : fe, NULL), 3);
        tf_model_free(m);
    }
    for (int n = 1; n <= 3; n++) {
        double x = n * TF_PI * sqrt(I / A) / L;
        double pred = -0.5 * x * x * (1 + E / (kap * G));
        double rel = ft[n - 1] / fe[n - 1] - 1;
        assert_true(rel < 0);
        assert_close(rel, pred, 0.01, 0); /* first order: next term is O(x^4) */
        (void)G;
    }
}

/* ---- invariants ------------------------------------------------------------ */
/* A four-bar with a welded arm and a slider-free set of features: lumped
 * masses, a rotary inertia, a spring, a drive with stiffness. */
static char *fourbar_case(char *buf, size_t n, double sx, double s, double escale, double rot_deg)
{
    /* positions transformed: mirror x by sx (+1/-1), rotate, scale by s */
    static const double P[5][2] = { { 0, 0 }, { 0.051, 0.012 }, { 0.262, 0.104 }, { 0.251, -0.003 },
                                    { 0.33, 0.21 } };
    double q[5][2], a = rot_deg * TF_PI / 180.0;
    for (int i = 0; i < 5; i++) {
        double x = sx * P[i][0], y = P[i][1];
        q[i][0] = s * (cos(a) * x - sin(a) * y);
        q[i][1] = s * (sin(a) * x + cos(a) * y);
    }
    double s2 = s * s, s3 = s2 * s, s4 = s2 * s2, s5 = s4 * s;
    snprintf(buf, n,
             "material, steel, %.17g, 7812\n"
             "section, rod, %.17g, %.17g\n"
             "section, arm, %.17g, %.17g\n"
             "joint, O2, %.17g, %.17g\n"
             "joint, A, %.17g, %.17g, %.17g\n"
             "joint, B, %.17g, %.17g, %.17g, %.17g\n"
             "joint, O4, %.17g, %.17g\n"
             "joint, C, %.17g, %.17g, %.17g\n"
             "ground, O2, O4\n"
             "link, crank, O2, A, steel, rod, fixed, pin\n"
             "link, coupler, A, B, steel, rod, pin, fixed\n"
             "link, rocker, B, O4, steel, rod\n"
             "link, arm, B, C, steel, arm, fixed, pin\n"
             "drive, crank, O2, %.17g\n"
             "spring, C, %.17g, %.17g\n",
             2.06e11 * escale, 1.03e-4 * s2, 8.41e-10 * s4, 0.6e-4 * s2, 3.1e-10 * s4,
             q[0][0], q[0][1], q[1][0], q[1][1], 0.021 * s3, q[2][0], q[2][1], 0.017 * s3,
             2.3e-6 * s5, q[3][0], q[3][1], q[4][0], q[4][1], 0.011 * s3,
             /* torsional spring: N m/rad ~ E s^3 ; translational N/m ~ E s */
             5.2e4 * escale * s3, 3.1e5 * escale * s, 3.1e5 * escale * s);
    return buf;
}

static void fourbar_freqs(double sx, double s, double escale, double rot, double *f, size_t n)
{
    char buf[4096];
    tf_model *m = read_case(fourbar_case(buf, sizeof buf, sx, s, escale, rot));
    assert_int_equal(solve(m, TF_METHOD_TMM, n, 1e-13, 0, f, NULL), n);
    tf_model_free(m);
}

static void test_tmm_invariants_mirror_rotation_scaling_similarity(void **state)
{
    (void)state;
    enum { N = 8 };
    double f0[N], fm[N], fr[N], fe[N], fs[N];
    fourbar_freqs(1, 1, 1, 0, f0, N);
    fourbar_freqs(-1, 1, 1, 0, fm, N);
    fourbar_freqs(1, 1, 1, 117.0, fr, N);
    fourbar_freqs(1, 1, 2.25, 0, fe, N);
    fourbar_freqs(1, 1.7, 1, 0, fs, N);
    for (size_t i = 0; i < N; i++) {
        assert_close(fm[i], f0[i], 1e-11, 0);
        assert_close(fr[i], f0[i], 1e-11, 0);
        assert_close(fe[i], f0[i] * 1.5, 1e-11, 0);          /* sqrt(2.25) */
        assert_close(fs[i], f0[i] / 1.7, 1e-11, 0);
    }
}

/* ---- repeated roots -------------------------------------------------------- */
/* Three identical arms welded at a free hub at 120 deg, each pinned to ground
 * at its tip: the C3v symmetry gives double frequencies (E modes) exactly. */
static char *star3(char *buf, size_t n)
{
    double r = 0.3271, c = cos(2 * TF_PI / 3), sn = sin(2 * TF_PI / 3);
    snprintf(buf, n,
             "material, st, 2.11e11, 7850\n"
             "section, s, 1.7e-4, 1.9e-9\n"
             "joint, H, 0, 0, 0.13\n"
             "joint, T1, %.17g, 0\n"
             "joint, T2, %.17g, %.17g\n"
             "joint, T3, %.17g, %.17g\n"
             "ground, T1, T2, T3\n"
             "link, a1, H, T1, st, s, fixed, pin\n"
             "link, a2, H, T2, st, s, fixed, pin\n"
             "link, a3, H, T3, st, s, fixed, pin\n",
             r, r * c, r * sn, r * c, -r * sn);
    return buf;
}

static void test_tmm_symmetric_star_gives_double_roots_with_multiplicity(void **state)
{
    (void)state;
    char buf[2048];
    tf_model *m = read_case(star3(buf, sizeof buf));
    enum { N = 12 };
    double f[N], g[N];
    assert_int_equal(solve(m, TF_METHOD_TMM, N, 1e-13, 0, f, NULL), N);
    /* the FEM must see the same spectrum, doubles included */
    assert_int_equal(solve(m, TF_METHOD_FEM, N, 0, 32, g, NULL), N);
    size_t ndouble = 0;
    for (size_t i = 0; i + 1 < N; i++)
        if (fabs(f[i + 1] - f[i]) <= 1e-11 * f[i]) ndouble++;
    assert_true(ndouble >= 3);
    for (size_t i = 0; i < N; i++) assert_close(g[i], f[i], 1e-4, 0);
    /* the count sees the multiplicity: between a double root and its
     * neighbours the count jumps by two */
    tf_tmm *w = tmm_for(m);
    tf_config *c = tf_config_alloc(m);
    tf_config_reference(m, c);
    tf_tmm_set_config(w, c);
    for (size_t i = 0; i + 1 < N; i++) {
        if (!(fabs(f[i + 1] - f[i]) <= 1e-11 * f[i])) continue;
        size_t lo = 0, hi = 0;
        double om = 2 * TF_PI * f[i];
        assert_int_equal(tf_tmm_plan(w, om * 1.01), TF_OK);
        assert_int_equal(tf_tmm_eval(w, om * (1 - 1e-7), &lo, NULL, NULL), TF_OK);
        assert_int_equal(tf_tmm_eval(w, om * (1 + 1e-7), &hi, NULL, NULL), TF_OK);
        assert_int_equal(hi - lo, 2);
        i++;
    }
    tf_config_free(c);
    tf_tmm_free(w);
    tf_model_free(m);
}

/* ---- the count --------------------------------------------------------------- */
static void test_tmm_count_is_monotone_and_matches_the_roots(void **state)
{
    (void)state;
    char buf[4096];
    tf_model *m = read_case(fourbar_case(buf, sizeof buf, 1, 1, 1, 0));
    enum { N = 10 };
    double f[N];
    assert_int_equal(solve(m, TF_METHOD_TMM, N, 1e-12, 0, f, NULL), N);
    tf_tmm *w = tmm_for(m);
    tf_config *c = tf_config_alloc(m);
    tf_config_reference(m, c);
    tf_tmm_set_config(w, c);
    double top = 2 * TF_PI * f[N - 1] * 1.05;
    size_t prev = 0;
    for (int i = 1; i <= 400; i++) {
        double om = top * i / 400.0;
        size_t cnt;
        assert_int_equal(tf_tmm_plan(w, om), TF_OK);
        assert_int_equal(tf_tmm_eval(w, om, &cnt, NULL, NULL), TF_OK);
        assert_true(cnt >= prev);
        size_t below = 0;
        for (size_t j = 0; j < N; j++)
            if (2 * TF_PI * f[j] < om) below++;
        if (om < 2 * TF_PI * f[N - 1]) assert_int_equal(cnt, below);
        prev = cnt;
    }
    tf_config_free(c);
    tf_tmm_free(w);
    tf_model_free(m);
}

static tf_status plan_cb(void *ctx, double om) { return tf_tmm_plan(ctx, om); }
static tf_status eval_cb(void *ctx, double om, size_t *c, int *s, double *l) { return tf_tmm_eval(ctx, om, c, s, l); }

/* The work limit: the dense factorisations' n^3 / 3 summed, each counted
 * before it is made; one that would pass the limit is refused
 * (TF_ERR_LIMIT) and not counted, and the root search says so. */
static void test_tmm_work_limit_refuses_the_factorisation_that_would_pass_it(void **state)
{
    (void)state;
    char buf[4096];
    tf_model *m = read_case(fourbar_case(buf, sizeof buf, 1, 1, 1, 0));
    tf_tmm *w = tmm_for(m);
    tf_config *c = tf_config_alloc(m);
    tf_config_reference(m, c);
    tf_tmm_set_config(w, c);
    double om = 2 * TF_PI * 2000.0; /* rad/s, a few modes of this four-bar */
    size_t cnt, ref;
    assert_int_equal(tf_tmm_plan(w, om), TF_OK);
    assert_true(tf_tmm_work(w) == 0.0);
    assert_int_equal(tf_tmm_eval(w, 0.5 * om, &ref, NULL, NULL), TF_OK);
    double w1 = tf_tmm_work(w);
    assert_true(w1 >= 1.0 / 3.0); /* at least one unknown left to factor */
    double n1 = cbrt(3 * w1);
    assert_close(n1, round(n1), 1e-12, 0); /* the cost of one n x n system */
    tf_tmm_set_work_limit(w, w1 + 1e-3);
    cnt = 12345;
    assert_int_equal(tf_tmm_eval(w, 0.5 * om, &cnt, NULL, NULL), TF_ERR_LIMIT);
    assert_int_equal(cnt, 12345); /* nothing written */
    assert_true(tf_tmm_work(w) == w1);
    assert_int_equal(tf_tmm_buckled(w, &cnt), TF_ERR_LIMIT);
    tf_tmm_set_work_limit(w, 2 * w1);
    assert_int_equal(tf_tmm_eval(w, 0.5 * om, &cnt, NULL, NULL), TF_OK);
    assert_int_equal(cnt, ref);
    assert_true(tf_tmm_work(w) == 2 * w1);

    /* through the root search: a few evaluations' worth */
    tf_tmm_set_work_limit(w, 8 * w1);
    tf_freqfun f = { w, plan_cb, eval_cb };
    tf_roots_opts o = { 6, 0.0, 1e-10, 0, 0.0, NULL, 0, 0.0, 0 };
    double r[6];
    size_t nf = 0;
    tf_diag d;
    assert_int_equal(tf_roots_find(&f, &o, r, 6, &nf, NULL, &d), TF_ERR_LIMIT);
    assert_non_null(strstr(d.msg, "work limit"));
    tf_config_free(c);
    tf_tmm_free(w);
    tf_model_free(m);
}

/* The determinant's sign changes at each simple root under one plan. */
static void test_tmm_determinant_changes_sign_at_simple_roots(void **state)
{
    (void)state;
    char buf[4096];
    tf_model *m = read_case(fourbar_case(buf, sizeof buf, 1, 1, 1, 0));
    enum { N = 6 };
    double f[N];
    assert_int_equal(solve(m, TF_METHOD_TMM, N, 1e-13, 0, f, NULL), N);
    tf_tmm *w = tmm_for(m);
    tf_config *c = tf_config_alloc(m);
    tf_config_reference(m, c);
    tf_tmm_set_config(w, c);
    assert_int_equal(tf_tmm_plan(w, 2 * TF_PI * f[N - 1] * 1.1), TF_OK);
    for (size_t i = 0; i < N; i++) {
        int s1, s2;
        double om = 2 * TF_PI * f[i];
        assert_int_equal(tf_tmm_eval(w, om * (1 - 1e-9), NULL, &s1, NULL), TF_OK);
        assert_int_equal(tf_tmm_eval(w, om * (1 + 1e-9), NULL, &s2, NULL), TF_OK);
        assert_int_equal(s1 * s2, -1);
    }
    tf_config_free(c);
    tf_tmm_free(w);
    tf_model_free(m);
}

/* Zero-frequency modes are counted apart: a free-free beam has three. */
static void test_tmm_free_free_beam_has_three_zero_modes_and_closed_form(void **state)
{
    (void)state;
    char buf[1024];
    snprintf(buf, sizeof buf,
             "material, st, %.17g, %.17g\nsection, s, %.17g, %.17g\n"
             "joint, A, 0, 0\njoint, B, %.17g, 0\nlink, beam, A, B, st, s, fixed, fixed\n",
             E_, RHO_, A_, I_, L_);
    tf_model *m = read_case(buf);
    double f[4];
    size_t nz;
    assert_int_equal(solve(m, TF_METHOD_TMM, 4, 1e-13, 0, f, &nz), 4);
    assert_int_equal(nz, 3);
    /* free-free bending has the clamped-clamped lambdas (cos cosh = 1) */
    for (int i = 0; i < 4; i++) {
        double ref = f_bend(root_near(eq_cc, NULL, (i + 1.5) * TF_PI - 1.2, (i + 1.5) * TF_PI + 1.2));
        assert_close(f[i], ref, 1e-10, 0);
    }
    tf_model_free(m);
}

/* ---- against the finite element model ------------------------------------- */
static void test_tmm_agrees_with_fem_on_a_branched_linkage(void **state)
{
    (void)state;
    char buf[4096];
    tf_model *m = read_case(fourbar_case(buf, sizeof buf, 1, 1, 1, 0));
    enum { N = 6 };
    double f[N], g32[N];
    assert_int_equal(solve(m, TF_METHOD_TMM, N, 1e-12, 0, f, NULL), N);
    assert_int_equal(solve(m, TF_METHOD_FEM, N, 0, 32, g32, NULL), N);
    for (size_t i = 0; i < N; i++) {
        assert_true(g32[i] >= f[i] * (1 - 1e-12)); /* consistent mass: from above */
        assert_close(g32[i], f[i], 1e-4, 0);
    }
    tf_model_free(m);
}

/* A configuration's frequencies must not depend on what the solver did
 * before (the chunks of a parallel sweep go to whichever thread is free):
 * the same configuration, solved fresh and after other solves (another
 * angle, whose plan differs by less than the factor 16 at which the basis
 * is remade anyway; and mode 30 elsewhere, a much higher plan), bit for bit.  The case
 * has joint masses, so the stiff/soft translation basis weighs them at the
 * plan's top frequency (found by a random differential test: the sweep's
 * last digits changed with the thread schedule). */
static void test_tmm_result_does_not_depend_on_the_previous_solve(void **state)
{
    static const char text[] =
        "material, m0, 69787157580.36311, 2720.136414979415\n"
        "section, s0, 2.6185002679318e-05, 2.374874221981829e-11, 0.8333333333333334\n"
        "section, s1, 6.4679335538771e-05, 1.3519595725510373e-09\n"
        "section, s2, 0.00020419774052835525, 3.0292461238987274e-09\n"
        "section, s3, 2.250424359636746e-05, 1.6878182697275595e-11, 0.8333333333333334\n"
        "joint, O2, 0.6312533088982528, -0.7128554097687991\n"
        "joint, A, 0.6831176087913705, -0.5675772918700579, 0.018850866817607677\n"
        "joint, B, 0.59524591885652, -1.0261138625823112\n"
        "joint, O4, 1.029585315506593, -1.0457196969448823\n"
        "joint, C, 0.34961401844239504, -1.1052551784268847, 0.0, 0.0007394646942901477\n"
        "ground, O2, O4\n"
        "link, crank, O2, A, m0, s0, fixed, pin\n"
        "link, coupler, A, B, m0, s1, pin, fixed\n"
        "link, rocker, B, O4, m0, s2, pin, pin\n"
        "link, arm, B, C, m0, s3, fixed, fixed\n"
        "drive, crank, O2\n";
    enum { N = 4, MODE = 30, NPTS = 3 };
    (void)state;
    tf_model *m = read_case(text);
    tf_kin *k = tf_test_kin(m);
    tf_config *c16 = tf_config_alloc(m), *c200 = tf_config_alloc(m);
    tf_diag d;
    assert_true(k && c16 && c200);
    assert_int_equal(tf_kin_at(k, 16.0L, c16, &d), TF_OK);
    assert_int_equal(tf_kin_at(k, 200.0L, c200, &d), TF_OK);
    tf_solver_opts o = { TF_METHOD_TMM, N, 0.0, 1e-10, 0 };
    tf_solver *fresh = tf_test_solver(m, &o), *used = tf_test_solver(m, &o);
    tf_shape_point *pts = calloc(m->nlink * NPTS, sizeof *pts);
    assert_true(fresh && used && pts);
    double f1[N], f2[N], f3[N], fs;
    size_t n1 = 0, n2 = 0, nz = 0;
    assert_int_equal(tf_solver_run(fresh, c16, NULL, 0, f1, N, &n1, &nz, &d), TF_OK);
    assert_int_equal(n1, N);
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 0) /* another angle */
            assert_int_equal(tf_solver_run(used, c200, NULL, 0, f3, N, &n2, &nz, &d), TF_OK);
        else { /* mode 30 elsewhere: the solver's last plan is far above mode 4's */
            assert_int_equal(tf_solver_shape(used, c200, MODE, NPTS, pts, &fs, &d), TF_OK);
            assert_true(fs > 16 * f1[N - 1]);
        }
        assert_int_equal(tf_solver_run(used, c16, NULL, 0, f2, N, &n2, &nz, &d), TF_OK);
        assert_int_equal(n2, N);
        for (size_t i = 0; i < N; i++)
            if (memcmp(&f1[i], &f2[i], sizeof f1[i]) != 0)
                fail_msg("pass %d, mode %zu: %.17g fresh, %.17g after another solve", pass, i + 1, f1[i],
                         f2[i]);
    }
    free(pts);
    tf_config_free(c200);
    tf_config_free(c16);
    tf_solver_free(used);
    tf_solver_free(fresh);
    tf_kin_free(k);
    tf_model_free(m);
}

/* A slider-crank with a free crank (drive stiffness 0) held by a 1000 N/m
 * spring on the slider, 0.1 deg from its toggle: its mechanism mode (0.043
 * Hz) has a stiffness 1e-12 of the links' axial ones.  A zero-stiffness
 * drive without a flywheel is a pin, so the crank gets the pinned-pinned
 * closed form of the stiff/soft basis (it did not: 1.4e-7 off, found by a
 * random differential test).  Reference: the FEM at 16 elements; its 8, 16
 * and 32 element meshes agree on this mode to 2e-11 (its bending strain is
 * tiny), so 1e-9 is the TMM's error, not the FEM's. */
static void test_tmm_free_drive_spring_held_mechanism_mode(void **state)
{
    static const char text[] =
        "material, steel, 2.06e11, 7800\n"
        "section, rod, 1.0e-4, 8.33e-10\n"
        "joint, O2, 0.0, 0.0\n"
        "joint, A, 0.05, 0.0\n"
        "joint, B, 0.25, 0, 0.35\n"
        "ground, O2\n"
        "slider, B, 0\n"
        "spring, B, 1000, 1000\n"
        "link, crank, O2, A, steel, rod\n"
        "link, rod, A, B, steel, rod\n"
        "drive, crank, O2, 0\n";
    (void)state;
    tf_model *m = read_case(text);
    tf_kin *k = tf_test_kin(m);
    tf_config *c = tf_config_alloc(m);
    tf_diag d;
    assert_true(k && c);
    assert_int_equal(tf_kin_at(k, 0.1L, c, &d), TF_OK);
    double ft[2], ff[2];
    size_t n = 0, nz = 0;
    tf_solver_opts ot = { TF_METHOD_TMM, 2, 0.0, 1e-12, 0 }, of = { TF_METHOD_FEM, 2, 0.0, 0, 16 };
    tf_solver *st = tf_test_solver(m, &ot), *sf = tf_test_solver(m, &of);
    assert_true(st && sf);
    assert_int_equal(tf_solver_run(st, c, NULL, 0, ft, 2, &n, &nz, &d), TF_OK);
    assert_int_equal(nz, 0);
    assert_int_equal(tf_solver_run(sf, c, NULL, 0, ff, 2, &n, &nz, &d), TF_OK);
    assert_true(ft[0] > 0.043 && ft[0] < 0.044);
    assert_close(ft[0], ff[0], 1e-9, 0);
    tf_solver_free(st);
    tf_solver_free(sf);
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

/* ---- mode shapes through the condensed system ----------------------------- */

/* A pinned-pinned beam between two ground pins: at mode k (several segments
 * per link from k = 3 on, interior sections and both pinned rotations
 * condensed) the shape is sin(k pi s / L), with no axial motion, at and
 * between the segment boundaries. */
/* The plan's size limit (tmfreq/limits.h): a single pinned-pinned link
 * whose axial wave sets its segments (k h <= 2.5, tmm.h: k L = omega L
 * sqrt(rho/E) here is about 9 times beta L / 4 * 2.5), planned where the rule
 * asks 601 segments (ndof + 3 * 600 unknowns, within 2000) and 701 (beyond):
 * the second is refused as a case error naming the link, its segments, the
 * plan's size and omega, and the first plan stays in force. */
static void test_tmm_plan_beyond_the_size_limit_is_refused_and_named(void **state)
{
    (void)state;
    char buf[1024];
    tf_model *m = read_case(beam_case(buf, sizeof buf, 0.0, "pin", "pin", 1, 0.0));
    tf_tmm *w = tmm_for(m);
    size_t ndof = tf_tmm_joint_dofs(w);
    double c = sqrt(E_ / RHO_), r = sqrt(I_ / A_);
    /* segments of a plan just within the limit and of one 100 beyond it */
    size_t nok = (TF_LIMIT_PLAN_UNKNOWNS - ndof) / 3 - 50, nbig = nok + 100;
    double om_ok = 2.5 * ((double)nok + 0.5) * c / L_, om_big = 2.5 * ((double)nbig + 0.5) * c / L_;
    /* bending asks fewer: beta L / 4 = sqrt(k L * L / r) / 4 */
    assert_true(sqrt(2.5 * ((double)nbig + 0.5) * L_ / r) / 4 < (double)nok);
    assert_true(ndof + 3 * nok <= TF_LIMIT_PLAN_UNKNOWNS && ndof + 3 * nbig > TF_LIMIT_PLAN_UNKNOWNS);
    assert_int_equal(tf_tmm_plan(w, om_ok), TF_OK);
    assert_int_equal(tf_tmm_plan(w, om_big), TF_ERR_CASE);
    tf_tmm_refusal rf = tf_tmm_plan_refusal(w);
    assert_int_equal(rf.link, 0);
    assert_int_equal(rf.nseg, nbig + 1);
    assert_int_equal(rf.n, ndof + 3 * nbig);
    assert_true(fabs(rf.omega - om_big) <= 1e-12 * om_big);
    /* the previous plan is in force: evaluations up to it, none beyond */
    assert_true(fabs(tf_tmm_plan_max(w) - om_ok) <= 1e-12 * om_ok);
    size_t cnt = 0;
    assert_int_equal(tf_tmm_eval(w, 0.5 * om_ok, &cnt, NULL, NULL), TF_OK);
    assert_int_equal(tf_tmm_eval(w, 0.5 * (om_ok + om_big), &cnt, NULL, NULL), TF_ERR_INTERNAL);
    tf_tmm_free(w);
    tf_model_free(m);
}

static void test_tmm_mode_of_condensed_pinned_beam_is_its_sine(void **state)
{
    (void)state;
    char buf[1024];
    tf_model *m = read_case(beam_case(buf, sizeof buf, 33.0, "pin", "pin", 1, 0.0));
    tf_tmm *w = tmm_for(m);
    tf_config *c = tf_config_alloc(m);
    tf_config_reference(m, c);
    tf_tmm_set_config(w, c);
    double ca = cos(33.0 * TF_PI / 180.0), sa = sin(33.0 * TF_PI / 180.0);
    enum { NP = 173 };
    static const int ks[] = { 1, 3, 7, 12 };
    for (size_t t = 0; t < sizeof ks / sizeof ks[0]; t++) {
        int k = ks[t];
        double om = 2 * TF_PI * f_bend(k * TF_PI); /* closed form, not the engine's root */
        assert_int_equal(tf_tmm_plan(w, om), TF_OK);
        assert_int_equal(tf_tmm_mode(w, om), TF_OK);
        double wt[NP], ax[NP], ref[NP], wr = 0, rr = 0;
        for (int i = 0; i < NP; i++) {
            double sv = L_ * i / (NP - 1), dx, dy;
            assert_int_equal(tf_tmm_mode_displacement(w, 0, sv, &dx, &dy), TF_OK);
            ax[i] = ca * dx + sa * dy;
            wt[i] = -sa * dx + ca * dy;
            ref[i] = sin(k * TF_PI * sv / L_);
            wr += wt[i] * ref[i];
            rr += ref[i] * ref[i];
        }
        double sc = wr / rr; /* least-squares amplitude of the sine */
        assert_true(fabs(sc) > 0);
        for (int i = 0; i < NP; i++) {
            assert_close(wt[i] / sc, ref[i], 0, 1e-10);
            assert_close(ax[i] / sc, 0, 0, 1e-10);
        }
    }
    tf_config_free(c);
    tf_tmm_free(w);
    tf_model_free(m);
}

/* Largest difference of the normalised shapes of one mode by the TMM (a)
 * and the FEM on nel elements per link (b); *rel = the FEM frequency's
 * relative error. */
static double fem_shape_gap(const tf_model *m, const tf_config *c, size_t mode, size_t nel,
                            const tf_shape_point *a, double fa, tf_shape_point *b, size_t np, double *rel)
{
    tf_solver_opts of = { TF_METHOD_FEM, mode, 0.0, 0, nel };
    tf_solver *sf = tf_test_solver(m, &of);
    assert_non_null(sf);
    double fb;
    tf_diag d;
    if (tf_solver_shape(sf, c, mode, np, b, &fb, &d) != TF_OK) fail_msg("fem: %s", d.msg);
    tf_solver_free(sf);
    *rel = fabs(fb / fa - 1);
    double worst = 0;
    for (size_t i = 0; i < m->nlink * np; i++) {
        double e = fmax(fabs(a[i].dx - b[i].dx), fabs(a[i].dy - b[i].dy));
        if (e > worst) worst = e;
    }
    return worst;
}

/* The test four-bar (crank, coupler, rocker, arm; pins, a welded end, a
 * spring, a joint mass, rotary inertias): the finite element shapes of its
 * first six modes converge to the transfer matrix shapes as the mesh is
 * refined (at least like h^2, the axial rate) and are within 1e-5 of them
 * on 64 elements per link. */
static void test_tmm_mode_shapes_match_fine_fem_on_a_fourbar(void **state)
{
    (void)state;
    char buf[4096];
    tf_model *m = read_case(fourbar_case(buf, sizeof buf, 1, 1, 1, 0));
    tf_config *c = tf_config_alloc(m);
    tf_config_reference(m, c);
    enum { NP = 41 };
    size_t n = m->nlink * NP;
    tf_shape_point *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    assert_non_null(a);
    assert_non_null(b);
    tf_solver_opts ot = { TF_METHOD_TMM, 6, 0.0, 1e-13, 0 };
    tf_solver *st = tf_test_solver(m, &ot);
    assert_non_null(st);
    for (size_t mode = 1; mode <= 6; mode++) {
        double fa, r1, r2;
        tf_diag d;
        if (tf_solver_shape(st, c, mode, NP, a, &fa, &d) != TF_OK) fail_msg("tmm: %s", d.msg);
        double g1 = fem_shape_gap(m, c, mode, 16, a, fa, b, NP, &r1);
        double g2 = fem_shape_gap(m, c, mode, 64, a, fa, b, NP, &r2);
        assert_true(r2 < 1e-6 && r2 < r1);
        if (!(g2 < 1e-5 && g2 < g1 / 10))
            fail_msg("mode %zu: shapes differ by %.3g on 16 elements, %.3g on 64", mode, g1, g2);
    }
    tf_solver_free(st);
    free(a);
    free(b);
    tf_config_free(c);
    tf_model_free(m);
}

/* ---- long welded chains: a 12 m steel cantilever cut into n links ---------- */
#define CH_E 2.06e11
#define CH_RHO 7800.0
#define CH_A 1.0e-3
#define CH_I 8.33e-7
#define CH_L 12.0

/* The chain's case (scripts/gen-scaling.py): n welded links along x, the
 * root clamped; joint k at x = 12 k / n; with a lumped mass mid_mass on the
 * middle joint and, when bend is non-zero, the second half turned by bend
 * radians (a kink at the middle joint).  Returns a malloc'ed text. */
static char *chain_case(size_t n, double mid_mass, double bend)
{
    size_t cap = 200 + 160 * (n + 1), p = 0;
    char *buf = malloc(cap);
    assert_non_null(buf);
    p += (size_t)snprintf(buf + p, cap - p, "material, steel, %.17g, %.17g\nsection, bar, %.17g, %.17g\n", CH_E,
                          CH_RHO, CH_A, CH_I);
    double x = 0, y = 0, h = CH_L / (double)n;
    for (size_t k = 0; k <= n; k++) {
        if (k == n / 2 && mid_mass > 0)
            p += (size_t)snprintf(buf + p, cap - p, "joint, J%zu, %.17g, %.17g, %.17g\n", k, x, y, mid_mass);
        else
            p += (size_t)snprintf(buf + p, cap - p, "joint, J%zu, %.17g, %.17g\n", k, x, y);
        double a = k >= n / 2 ? bend : 0.0;
        x += h * cos(a);
        y += h * sin(a);
    }
    p += (size_t)snprintf(buf + p, cap - p, "ground, J0\n");
    for (size_t k = 0; k < n; k++)
        p += (size_t)snprintf(buf + p, cap - p, "link, l%zu, J%zu, J%zu, steel, bar, fixed, fixed\n", k, k, k + 1);
    assert_true(p < cap);
    return buf;
}

/* Closed form of the uniform cantilever: mode i (1-based) in Hz. */
static double chain_f(int i)
{
    double lam = root_near(eq_cf, NULL, (i - 0.5) * TF_PI - 1.0, (i - 0.5) * TF_PI + 1.0);
    return lam * lam / (2 * TF_PI * CH_L * CH_L) * sqrt(CH_E * CH_I / (CH_RHO * CH_A));
}

/* Every one of the first six modes of chains of 64, 128 and 200 links
 * within 1e-10 of the uniform cantilever's closed form: the
 * links through joints that only continue the beam are one member (was
 * 6.7e-10, 1.1e-8 and 1.8e-7 for mode 1: each short link's rounding acted
 * like a spring of eps EI/h^3 at every joint). */
static void test_tmm_long_welded_chain_keeps_its_digits(void **state)
{
    (void)state;
    static const size_t ns[3] = { 64, 128, 200 };
    for (int c = 0; c < 3; c++) {
        char *txt = chain_case(ns[c], 0, 0);
        tf_model *m = read_case(txt);
        free(txt);
        double f[6];
        size_t nz = 9;
        assert_int_equal(solve(m, TF_METHOD_TMM, 6, 1e-13, 0, f, &nz), 6);
        assert_int_equal(nz, 0);
        for (int i = 0; i < 6; i++)
            if (!(fabs(f[i] - chain_f(i + 1)) <= 1e-10 * chain_f(i + 1)))
                fail_msg("%zu links, mode %d: %.15g Hz, closed form %.15g (rel %.3g)", ns[c], i + 1, f[i],
                         chain_f(i + 1), fabs(f[i] - chain_f(i + 1)) / chain_f(i + 1));
        tf_model_free(m);
    }
}

/* The finite elements of the 16-link chain converge to the same closed
 * form like h^4: each halving of the elements divides every error by more
 * than 10, and 4 elements per link are within 1e-9 at mode 1. */
static void test_fem_welded_chain_converges_to_the_closed_form(void **state)
{
    (void)state;
    char *txt = chain_case(16, 0, 0);
    tf_model *m = read_case(txt);
    free(txt);
    double prev[6];
    for (size_t nel = 1; nel <= 4; nel *= 2) {
        double f[6];
        assert_int_equal(solve(m, TF_METHOD_FEM, 6, 1e-13, nel, f, NULL), 6);
        for (int i = 0; i < 6; i++) {
            double e = fabs(f[i] - chain_f(i + 1)) / chain_f(i + 1);
            if (nel > 1 && !(e < prev[i] / 10)) fail_msg("%zu elements, mode %d: error %.3g, was %.3g", nel, i + 1, e, prev[i]);
            prev[i] = e;
        }
    }
    assert_true(prev[0] < 1e-9);
    tf_model_free(m);
}

/* Mode 1 of the 64-link chain at its joints (shape sampled at the link
 * ends, the run's interior joints from the merged member) is the
 * cantilever's cosh - cos - sigma (sinh - sin), normalised at the tip. */
static void test_tmm_welded_chain_mode_shape_is_the_cantilevers(void **state)
{
    (void)state;
    const size_t n = 64;
    char *txt = chain_case(n, 0, 0);
    tf_model *m = read_case(txt);
    free(txt);
    tf_solver_opts o = { TF_METHOD_TMM, 1, 0.0, 1e-13, 0 };
    tf_solver *s = tf_test_solver(m, &o);
    tf_config *c = tf_config_alloc(m);
    tf_config_reference(m, c);
    tf_shape_point *pts = malloc(2 * n * sizeof *pts);
    assert_non_null(pts);
    double fs;
    tf_diag d;
    if (tf_solver_shape(s, c, 1, 2, pts, &fs, &d) != TF_OK) fail_msg("shape: %s", d.msg);
    double lam = root_near(eq_cf, NULL, 0.5 * TF_PI - 1.0, 0.5 * TF_PI + 1.0);
    double sg = (cosh(lam) + cos(lam)) / (sinh(lam) + sin(lam));
#define PHI(x) (cosh(lam * (x) / CH_L) - cos(lam * (x) / CH_L) - sg * (sinh(lam * (x) / CH_L) - sin(lam * (x) / CH_L)))
    for (size_t i = 0; i < 2 * n; i++) {
        double x = pts[i].x;
        assert_close(pts[i].dy, PHI(x) / PHI(CH_L), 0, 1e-9);
        assert_close(pts[i].dx, 0.0, 0, 1e-9);
    }
#undef PHI
    free(pts);
    tf_config_free(c);
    tf_solver_free(s);
    tf_model_free(m);
}

/* Runs broken by a lumped mass, or by a kink, at the middle joint: the
 * finite elements converge to the transfer matrices' first six modes (from
 * 4 to 8 elements per link their distance falls at least like h^2, the
 * order of their axial shape functions, and like h^4 on the bending modes
 * of the straight chain; to below 5e-8, or to the 1e-11 floor). */
static void test_tmm_broken_runs_agree_with_fem(void **state)
{
    (void)state;
    static const double mass[2] = { 3.7, 0.0 }, bend[2] = { 0.0, 0.6 };
    for (int c = 0; c < 2; c++) {
        char *txt = chain_case(32, mass[c], bend[c]);
        tf_model *m = read_case(txt);
        free(txt);
        double ft[6], f4[6], f8[6];
        assert_int_equal(solve(m, TF_METHOD_TMM, 6, 1e-13, 0, ft, NULL), 6);
        assert_int_equal(solve(m, TF_METHOD_FEM, 6, 1e-13, 4, f4, NULL), 6);
        assert_int_equal(solve(m, TF_METHOD_FEM, 6, 1e-13, 8, f8, NULL), 6);
        for (int i = 0; i < 6; i++) {
            double e4 = fabs(f4[i] - ft[i]) / ft[i], e8 = fabs(f8[i] - ft[i]) / ft[i];
            if (!((e8 < e4 / 3.5 || e8 < 1e-11) && e8 < 5e-8)) fail_msg("case %d, mode %d: FEM 4 el. %.3g, 8 el. %.3g from the TMM", c, i + 1, e4, e8);
        }
        tf_model_free(m);
    }
}

/* The shape of mode 12 of the 12 m cantilever as one link and as two
 * welded links (the second written from B to A): the same at every point
 * (within 1e-12 of the largest displacement), inside the links too, where
 * each link of the run takes the member's state. */
static void test_tmm_run_shape_inside_its_links_is_the_members(void **state)
{
    (void)state;
    const char *one = "material, steel, 2.06e11, 7800\nsection, bar, 1.0e-3, 8.33e-7\n"
                      "joint, J0, 0, 0\njoint, J1, 12, 0\nground, J0\n"
                      "link, l0, J0, J1, steel, bar, fixed, fixed\n";
    const char *two = "material, steel, 2.06e11, 7800\nsection, bar, 1.0e-3, 8.33e-7\n"
                      "joint, J0, 0, 0\njoint, J1, 6, 0\njoint, J2, 12, 0\nground, J0\n"
                      "link, l0, J0, J1, steel, bar, fixed, fixed\nlink, l1, J2, J1, steel, bar, fixed, fixed\n";
    enum { NP = 21 };
    tf_shape_point a[2 * NP - 1], b[2 * NP];
    const char *txt[2] = { one, two };
    tf_shape_point *out[2] = { a, b };
    size_t np[2] = { 2 * NP - 1, NP };
    for (int c = 0; c < 2; c++) {
        tf_model *m = read_case(txt[c]);
        tf_solver_opts o = { TF_METHOD_TMM, 12, 0.0, 1e-13, 0 };
        tf_solver *s = tf_test_solver(m, &o);
        tf_config *cf = tf_config_alloc(m);
        tf_config_reference(m, cf);
        double fs;
        tf_diag d;
        if (tf_solver_shape(s, cf, 12, np[c], out[c], &fs, &d) != TF_OK) fail_msg("shape: %s", d.msg);
        tf_config_free(cf);
        tf_solver_free(s);
        tf_model_free(m);
    }
    for (size_t i = 0; i < 2 * NP; i++) { /* l0 from x = 0, l1 from x = 12 */
        size_t ia = i < NP ? i : 2 * (NP - 1) - (i - NP);
        assert_close(b[i].x, a[ia].x, 0, 1e-12);
        assert_close(b[i].dy, a[ia].dy, 0, 1e-12);
    }
}

/* A four-bar whose coupler is two welded links in line: the frequencies of
 * the four-bar at every 45 degrees (the run turns with the coupler). */
static void test_tmm_split_coupler_is_the_fourbar(void **state)
{
    (void)state;
    char split[2048];
    snprintf(split, sizeof split, "%s",
             "material, steel, 2.06e11, 7800\nsection, rod, 1.0e-4, 8.33e-10\n"
             "joint, O2, 0.0, 0.0\njoint, A, 0.05, 0.0, 0.02\njoint, M, 0.155, 0.05\n"
             "joint, B, 0.26, 0.10, 0.02\njoint, O4, 0.25, 0.0\nground, O2, O4\n"
             "link, crank, O2, A, steel, rod, fixed, pin\nlink, c1, A, M, steel, rod, pin, fixed\n"
             "link, c2, M, B, steel, rod, fixed, pin\nlink, rocker, B, O4, steel, rod\n"
             "drive, crank, O2\nmodes, 5\n");
    tf_model *m4 = read_case(TF_TEST_FOURBAR), *ms = read_case(split);
    tf_solver_opts o = { TF_METHOD_TMM, 5, 0.0, 1e-13, 0 };
    tf_solver *s4 = tf_test_solver(m4, &o), *ss = tf_test_solver(ms, &o);
    tf_kin *k4 = tf_test_kin(m4), *ks = tf_test_kin(ms);
    tf_config *c4 = tf_config_alloc(m4), *cs = tf_config_alloc(ms);
    for (int i = 0; i < 8; i++) {
        tf_diag d;
        double f4[5], fs[5];
        size_t n4, ns, z4, zs;
        if (tf_kin_at(k4, 45.0L * i, c4, &d) != TF_OK || tf_kin_at(ks, 45.0L * i, cs, &d) != TF_OK)
            fail_msg("kin: %s", d.msg);
        assert_int_equal(tf_solver_run(s4, c4, NULL, 0, f4, 5, &n4, &z4, &d), TF_OK);
        assert_int_equal(tf_solver_run(ss, cs, NULL, 0, fs, 5, &ns, &zs, &d), TF_OK);
        assert_int_equal(n4, ns);
        assert_int_equal(z4, zs);
        for (size_t j = 0; j < n4; j++) assert_close(fs[j], f4[j], 1e-11, 0);
    }
    tf_config_free(c4);
    tf_config_free(cs);
    tf_kin_free(k4);
    tf_kin_free(ks);
    tf_solver_free(s4);
    tf_solver_free(ss);
    tf_model_free(m4);
    tf_model_free(ms);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tmm_cantilever_matches_closed_form_first_20_modes),
        cmocka_unit_test(test_tmm_clamped_clamped_matches_closed_form_first_20_modes),
        cmocka_unit_test(test_tmm_pinned_pinned_matches_closed_form_first_20_modes),
        cmocka_unit_test(test_tmm_cantilever_with_tip_mass_matches_closed_form),
        cmocka_unit_test(test_tmm_pinned_pinned_timoshenko_matches_two_spectrum_closed_form),
        cmocka_unit_test(test_tmm_slender_timoshenko_tends_to_euler_bernoulli),
        cmocka_unit_test(test_tmm_invariants_mirror_rotation_scaling_similarity),
        cmocka_unit_test(test_tmm_symmetric_star_gives_double_roots_with_multiplicity),
        cmocka_unit_test(test_tmm_count_is_monotone_and_matches_the_roots),
        cmocka_unit_test(test_tmm_work_limit_refuses_the_factorisation_that_would_pass_it),
        cmocka_unit_test(test_tmm_determinant_changes_sign_at_simple_roots),
        cmocka_unit_test(test_tmm_free_free_beam_has_three_zero_modes_and_closed_form),
        cmocka_unit_test(test_tmm_agrees_with_fem_on_a_branched_linkage),
        cmocka_unit_test(test_tmm_result_does_not_depend_on_the_previous_solve),
        cmocka_unit_test(test_tmm_free_drive_spring_held_mechanism_mode),
        cmocka_unit_test(test_tmm_plan_beyond_the_size_limit_is_refused_and_named),
        cmocka_unit_test(test_tmm_mode_of_condensed_pinned_beam_is_its_sine),
        cmocka_unit_test(test_tmm_mode_shapes_match_fine_fem_on_a_fourbar),
        cmocka_unit_test(test_tmm_long_welded_chain_keeps_its_digits),
        cmocka_unit_test(test_fem_welded_chain_converges_to_the_closed_form),
        cmocka_unit_test(test_tmm_welded_chain_mode_shape_is_the_cantilevers),
        cmocka_unit_test(test_tmm_broken_runs_agree_with_fem),
        cmocka_unit_test(test_tmm_run_shape_inside_its_links_is_the_members),
        cmocka_unit_test(test_tmm_split_coupler_is_the_fourbar),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
