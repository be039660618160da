/* Transfer matrix engine with an axial preload (beam-columns): closed forms
 * of the pinned-pinned column under a constant preload (Euler-Bernoulli and
 * Timoshenko, tension and compression), the buckled-mode count against the
 * Euler loads, the rotating cantilever against 30-digit references,
 * convergence of a four-bar with quadratic preloads as the segments are
 * refined, mode shapes, and the unloaded engine's bit-identical results. */
#include "testutil.h"
#include "const.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tmfreq/case.h"
#include "tmfreq/kinematics.h"
#include "preload.h"
#include "tmm.h"

/* Material and section of the single-beam tests (non-round on purpose). */
#define E_ 2.385e11 /* Pa */
#define RHO_ 7833.0 /* kg/m^3 */
#define A_ 3.1e-4   /* m^2 */
#define I_ 2.2e-9   /* m^4 */
#define L_ 0.731    /* m */

static tf_model *read_case(const char *text) { return tf_test_read_string(text); }

/* A workspace for m set to its reference configuration. */
static tf_tmm *tmm_ref(const tf_model *m)
{
    tf_tmm *w = NULL;
    tf_diag d;
    if (tf_tmm_alloc(m, &w, &d) != TF_OK) fail_msg("tmm: %s", d.msg);
    tf_config *c = tf_config_alloc(m);
    assert_non_null(c);
    tf_config_reference(m, c);
    tf_tmm_set_config(w, c);
    tf_config_free(c);
    return w;
}

static size_t count_at(tf_tmm *w, double om)
{
    size_t c = 0;
    assert_int_equal(tf_tmm_eval(w, om, &c, NULL, NULL), TF_OK);
    return c;
}

/* The k-th natural frequency (rad/s, k >= 1, negative eigenvalues
 * included in the count) in (lo, hi), count(lo) < k <= count(hi), by
 * bisection on the Wittrick-Williams count alone under the plan for hi,
 * to the width of the count's own rounding; then certified: the count is
 * k - 1 just below it and k just above (the root is simple). */
static double kth_root(tf_tmm *w, size_t k, double lo, double hi)
{
    assert_int_equal(tf_tmm_plan(w, hi), TF_OK);
    assert_true(count_at(w, lo) < k && count_at(w, hi) >= k);
    for (int it = 0; it < 200 && hi - lo > 4e-16 * hi; it++) {
        double mid = 0.5 * (lo + hi);
        if (count_at(w, mid) >= k) hi = mid;
        else lo = mid;
    }
    double r = 0.5 * (lo + hi);
    assert_int_equal(tf_tmm_plan(w, r * (1 + 1e-9)), TF_OK);
    if (count_at(w, r * (1 - 1e-9)) != k - 1 || count_at(w, r * (1 + 1e-9)) != k)
        fail_msg("root %zu at %.17g rad/s: counts %zu and %zu on its two sides", k, r,
                 count_at(w, r * (1 - 1e-9)), count_at(w, r * (1 + 1e-9)));
    return r;
}

/* The first n natural frequencies (rad/s) of w above the count at 0+:
 * out[i] is root number nneg + i + 1 (nneg buckled modes below). */
static void first_roots(tf_tmm *w, size_t nneg, double guess_top, size_t n, double *out)
{
    double top = guess_top;
    assert_int_equal(tf_tmm_plan(w, top), TF_OK);
    while (count_at(w, top) < nneg + n) {
        top *= 2;
        assert_int_equal(tf_tmm_plan(w, top), TF_OK);
    }
    double lo = 0;
    for (size_t i = 0; i < n; i++) {
        out[i] = kth_root(w, nneg + i + 1, lo, top);
        lo = out[i] * (1 + 1e-9);
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void check_roots(const double *f, const double *ref, size_t n, double rtol, const char *what)
{
    for (size_t i = 0; i < n; i++)
        if (!(fabs(f[i] - ref[i]) <= rtol * ref[i]))
            fail_msg("%s, root %zu: %.15g rad/s, closed form %.15g (rel %.3g)", what, i + 1, f[i], ref[i],
                     fabs(f[i] - ref[i]) / ref[i]);
}

/* A single link between two ground pins along a 27 deg line; Timoshenko
 * when G > 0 (shear coefficient kap). */
static tf_model *column_case(double G, double kap)
{
    char buf[1024];
    double a = 27.0 * TF_PI / 180.0;
    char mat[128];
    if (G > 0) snprintf(mat, sizeof mat, "material, st, %.17g, %.17g, %.17g\n", E_, RHO_, G);
    else snprintf(mat, sizeof mat, "material, st, %.17g, %.17g\n", E_, RHO_);
    snprintf(buf, sizeof buf,
             "%ssection, s, %.17g, %.17g, %.17g\n"
             "joint, A, 0.1, 0.2\njoint, B, %.17g, %.17g\nground, A, B\n"
             "link, col, A, B, st, s, pin, pin\n",
             mat, A_, I_, kap, 0.1 + L_ * cos(a), 0.2 + L_ * sin(a));
    return read_case(buf);
}

static void set_constant(tf_tmm *w, double P)
{
    double n[3] = { P, 0.0, 0.0 };
    assert_int_equal(tf_tmm_set_preload(w, n), TF_OK);
}

/* ---- the pinned-pinned column ---------------------------------------------- */

/* Euler-Bernoulli, constant preload P (tension positive): w = sin(a s),
 * a = n pi / L, gives omega_n^2 = (EI a^4 + P a^2)/(rho A); the axial
 * modes n pi c / L (both ends on the ground) interleave. */
static void test_tmm_pre_pinned_column_constant_preload_closed_form(void **state)
{
    (void)state;
    tf_model *m = column_case(0, 0.85);
    tf_tmm *w = tmm_ref(m);
    double EI = E_ * I_, mu = RHO_ * A_, pe = TF_PI * TF_PI * EI / (L_ * L_);
    static const double ratio[] = { 3.7, 0.45, -0.6, -0.97 };
    enum { N = 8 };
    for (size_t t = 0; t < sizeof ratio / sizeof ratio[0]; t++) {
        double P = ratio[t] * pe, ref[3 * N];
        size_t nr = 0;
        for (int n = 1; n <= 2 * N; n++) {
            double a = n * TF_PI / L_;
            ref[nr++] = sqrt((EI * a * a * a * a + P * a * a) / mu);
            if (n <= N) ref[nr++] = n * TF_PI / L_ * sqrt(E_ / RHO_);
        }
        qsort(ref, nr, sizeof *ref, cmp_double);
        set_constant(w, P);
        size_t nneg = 99;
        assert_int_equal(tf_tmm_buckled(w, &nneg), TF_OK);
        assert_int_equal(nneg, 0);
        double f[N];
        first_roots(w, 0, ref[0] * 0.5, N, f);
        check_roots(f, ref, N, 1e-10, "Euler-Bernoulli column");
    }
    tf_tmm_free(w);
    tf_model_free(m);
}

/* Timoshenko, constant preload P, T = Q + P w' (beam.h): w = W sin(a s),
 * psi = Psi cos(a s) in T' = -mu Omega w, M' = -Q - rhoI Omega psi give
 *   mu rhoI Omega^2 - Omega (mu EI a^2 + mu kGA + rhoI a^2 (kGA + P))
 *     + kGA EI a^4 + P a^2 (kGA + EI a^2) = 0,    Omega = omega^2
 * (P = 0: the two spectra of Timoshenko's simply supported beam), with the
 * shear mode w = 0, psi uniform at kGA/rhoI (P does not enter) and the
 * axial modes.  A stocky section so that the shear terms are large. */
static void test_tmm_pre_pinned_timoshenko_column_closed_form(void **state)
{
    (void)state;
    const double G = 7.93e10, kap = 0.853, A = 2.9e-3, I = 2.3e-6, L = 0.913, E = 2.07e11, rho = 7861.0;
    char buf[1024];
    snprintf(buf, sizeof buf,
             "material, st, %.17g, %.17g, %.17g\nsection, s, %.17g, %.17g, %.17g\n"
             "joint, A, 0, 0\njoint, B, %.17g, 0\nground, A, B\nlink, beam, A, B, st, s, pin, pin\n",
             E, rho, G, A, I, kap, L);
    tf_model *m = read_case(buf);
    tf_tmm *w = tmm_ref(m);
    double mu = rho * A, rI = rho * I, EI = E * I, kGA = kap * G * A;
    double pcr = 1.0 / (L * L / (TF_PI * TF_PI * EI) + 1.0 / kGA); /* Engesser, n = 1 */
    static const double ratio[] = { 2.5, -0.8 };
    enum { N = 16 };
    for (size_t t = 0; t < 2; t++) {
        double P = ratio[t] * pcr, ref[200];
        size_t nr = 0;
        for (int n = 1; n <= 30; n++) {
            double a = n * TF_PI / L;
            double qa = mu * rI, qb = -(mu * EI * a * a + mu * kGA + rI * a * a * (kGA + P));
            double qc = kGA * EI * a * a * a * a + P * a * a * (kGA + EI * a * a);
            double big = (-qb + sqrt(qb * qb - 4 * qa * qc)) / (2 * qa), small = qc / (qa * big);
            ref[nr++] = sqrt(small);
            ref[nr++] = sqrt(big);
            ref[nr++] = n * TF_PI / L * sqrt(E / rho);
        }
        ref[nr++] = sqrt(kGA / rI);
        qsort(ref, nr, sizeof *ref, cmp_double);
        set_constant(w, P);
        size_t nneg = 99;
        assert_int_equal(tf_tmm_buckled(w, &nneg), TF_OK);
        assert_int_equal(nneg, 0);
        double f[N];
        first_roots(w, 0, ref[0] * 0.5, N, f);
        check_roots(f, ref, N, 1e-10, "Timoshenko column");
    }
    /* buckling at Engesser's load (the closed form at Omega = 0) */
    static const struct { double r; size_t nneg; } bk[] = { { 0.999, 0 }, { 1.001, 1 } };
    for (size_t t = 0; t < 2; t++) {
        set_constant(w, -bk[t].r * pcr);
        size_t nneg = 99;
        assert_int_equal(tf_tmm_buckled(w, &nneg), TF_OK);
        assert_int_equal(nneg, bk[t].nneg);
    }
    tf_tmm_free(w);
    tf_model_free(m);
}

/* ---- buckling ---------------------------------------------------------------- */

/* Compression P = -r P_E, P_E = pi^2 EI / L^2: the mode sin(n pi s / L)
 * has omega^2 = (EI a^4 - r P_E a^2)/(rho A) < 0 for n^2 < r, so the
 * count at omega = 0 is the number of n with n^2 < r: 0 just below the
 * Euler load, 1 just above, 2 at 4.1 times it.  The frequencies above
 * (certified by the count on both sides) are the closed form's positive
 * ones. */
static void test_tmm_pre_buckled_modes_counted_at_the_euler_loads(void **state)
{
    (void)state;
    tf_model *m = column_case(0, 0.85);
    tf_tmm *w = tmm_ref(m);
    double EI = E_ * I_, mu = RHO_ * A_, pe = TF_PI * TF_PI * EI / (L_ * L_);
    static const struct { double r; size_t nneg; } cs[] = {
        { 0.999, 0 }, { 1.001, 1 }, { 3.999, 1 }, { 4.1, 2 }, { 9.2, 3 } };
    enum { N = 5 };
    for (size_t t = 0; t < sizeof cs / sizeof cs[0]; t++) {
        set_constant(w, -cs[t].r * pe);
        size_t nneg = 99;
        assert_int_equal(tf_tmm_buckled(w, &nneg), TF_OK);
        if (nneg != cs[t].nneg) fail_msg("P = -%g P_E: %zu buckled modes, expected %zu", cs[t].r, nneg, cs[t].nneg);
        double ref[N], f[N];
        for (size_t i = 0; i < N; i++) {
            double a = (double)(nneg + i + 1) * TF_PI / L_;
            ref[i] = sqrt((EI * a * a * a * a - cs[t].r * pe * a * a) / mu);
        }
        first_roots(w, nneg, ref[0] * 0.5, N, f);
        check_roots(f, ref, N, 1e-9, "buckled column");
        /* and the count is the same under a much higher plan */
        assert_int_equal(tf_tmm_plan(w, 50 * ref[N - 1]), TF_OK);
        assert_int_equal(count_at(w, 0.0), nneg);
        assert_int_equal(tf_tmm_buckled(w, &nneg), TF_OK);
        assert_int_equal(nneg, cs[t].nneg);
    }
    tf_tmm_free(w);
    tf_model_free(m);
}

/* ---- the rotating cantilever ----------------------------------------------- */

/* A crank alone, clamped at its drive, free tip, turning at Omega about the
 * root with geometric stiffness only: N(s) = rho A Omega^2 (L^2 - s^2)/2.
 * lambda = Omega sqrt(mu L^4/EI) and omega sqrt(mu L^4/EI) of the first
 * three modes: the 30-digit references of tests/test_beam.c (python3
 * scripts/refs/beamcol_ref.py cantilever: mpmath ODE integration of the
 * beam-column equations, independent of the C kernels). */
static const double SPIN_LAM[8] = { 0, 1, 2, 3, 4, 5, 10, 12 };
static const double SPIN_REF[8][3] = {
    { 3.5160152685001511834, 22.034491564666769905, 61.697214413549101966 },
    { 3.6816468139579564143, 22.18101115058283174, 61.841762587159877658 },
    { 4.1373195730253577942, 22.614921956504050119, 62.273184105671616562 },
    { 4.7972785323630774928, 23.320263674295943453, 62.984967480682777692 },
    { 5.5850014208848151189, 24.273349394448702698, 63.966760493114902231 },
    { 6.4495447485686512342, 25.446080358048940773, 65.205040521861505591 },
    { 11.202327762221333321, 33.640365854213439534, 74.649294596978190732 },
    { 13.170150487506176804, 37.603112331191865581, 79.614478489457206781 },
};

static tf_model *crank_case(void)
{
    char buf[1024];
    double a = -38.0 * TF_PI / 180.0;
    snprintf(buf, sizeof buf,
             "material, st, %.17g, %.17g\nsection, s, %.17g, %.17g\n"
             "joint, O, 0.3, -0.1\njoint, T, %.17g, %.17g\nground, O\n"
             "link, crank, O, T, st, s, fixed, pin\ndrive, crank, O\n",
             E_, RHO_, A_, I_, 0.3 + L_ * cos(a), -0.1 + L_ * sin(a));
    return read_case(buf);
}

static void spin_preload(tf_tmm *w, double lam)
{
    double EI = E_ * I_, mu = RHO_ * A_;
    double Om = lam * sqrt(EI / (mu * L_ * L_ * L_ * L_));
    double n[3] = { 0.5 * mu * Om * Om * L_ * L_, 0.0, -0.5 * mu * Om * Om };
    assert_int_equal(tf_tmm_set_preload(w, n), TF_OK);
}

static void test_tmm_pre_rotating_cantilever_matches_references(void **state)
{
    (void)state;
    tf_model *m = crank_case();
    tf_tmm *w = tmm_ref(m);
    double sc = sqrt(E_ * I_ / (RHO_ * A_ * L_ * L_ * L_ * L_)); /* rad/s per unit */
    for (int i = 0; i < 8; i++) {
        spin_preload(w, SPIN_LAM[i]);
        double f[3];
        first_roots(w, 0, 2.0 * sc, 3, f);
        for (int md = 0; md < 3; md++) assert_close(f[md] / sc, SPIN_REF[i][md], 1e-10, 0.0);
    }
    tf_tmm_free(w);
    tf_model_free(m);
}

/* Mode shapes with per-segment impedances: the rotating cantilever's
 * first and third modes at lambda = 10, each under two plans (2 and 4,
 * 4 and 12 segments: condensed interiors and interiors kept in the joint
 * system by the growth guard): the shapes normalised at the tip agree, and
 * the clamped root does not move. */
static void test_tmm_pre_mode_shape_does_not_depend_on_the_segments(void **state)
{
    (void)state;
    tf_model *m = crank_case();
    tf_tmm *w = tmm_ref(m);
    double sc = sqrt(E_ * I_ / (RHO_ * A_ * L_ * L_ * L_ * L_));
    spin_preload(w, 10.0);
    static const struct { int mode; double up[2]; } cs[2] = { { 0, { 1.0, 20.0 } }, { 2, { 2.0, 30.0 } } };
    enum { NP = 57 };
    for (int t = 0; t < 2; t++) {
        double om = SPIN_REF[6][cs[t].mode] * sc, sh[2][NP][2];
        for (int p = 0; p < 2; p++) {
            assert_int_equal(tf_tmm_plan(w, om * cs[t].up[p]), TF_OK);
            assert_int_equal(tf_tmm_mode(w, om), TF_OK);
            for (int i = 0; i < NP; i++)
                assert_int_equal(tf_tmm_mode_displacement(w, 0, L_ * i / (NP - 1), &sh[p][i][0], &sh[p][i][1]),
                                 TF_OK);
            double tx = sh[p][NP - 1][0], ty = sh[p][NP - 1][1], t2 = tx * tx + ty * ty;
            assert_true(t2 > 0);
            for (int i = 0; i < NP; i++) { /* divide by the tip displacement (a complex ratio) */
                double x = sh[p][i][0], y = sh[p][i][1];
                sh[p][i][0] = (x * tx + y * ty) / t2;
                sh[p][i][1] = (y * tx - x * ty) / t2;
            }
            assert_close(sh[p][0][0], 0, 0, 1e-14);
            assert_close(sh[p][0][1], 0, 0, 1e-14);
        }
        for (int i = 0; i < NP; i++) {
            assert_close(sh[1][i][0], sh[0][i][0], 0, 1e-8);
            assert_close(sh[1][i][1], sh[0][i][1], 0, 1e-8);
        }
    }
    tf_tmm_free(w);
    tf_model_free(m);
}

/* ---- a four-bar with quadratic preloads ----------------------------------- */

/* The test four-bar of tests/test_tmm.c (crank, coupler, rocker, welded
 * arm; pins, a joint mass, rotary inertias, a spring, an elastic drive). */
static const char FOURBAR[] =
    "material, steel, 2.06e11, 7812\n"
    "section, rod, 1.03e-4, 8.41e-10\n"
    "section, arm, 0.6e-4, 3.1e-10\n"
    "joint, O2, 0, 0\n"
    "joint, A, 0.051, 0.012, 0.021\n"
    "joint, B, 0.262, 0.104, 0.017, 2.3e-6\n"
    "joint, O4, 0.251, -0.003\n"
    "joint, C, 0.33, 0.21, 0.011\n"
    "ground, O2, O4\n"
    "link, crank, O2, A, steel, rod, fixed, pin\n"
    "link, coupler, A, B, steel, rod, pin, fixed\n"
    "link, rocker, B, O4, steel, rod\n"
    "link, arm, B, C, steel, arm, fixed, pin\n"
    "drive, crank, O2, 5.2e4\n"
    "spring, C, 3.1e5, 3.1e5\n";

/* Quadratic preloads on the coupler (compression, 0.4 to 0.7 of its Euler
 * load) and the rocker (tension rising along it). */
static void fourbar_preload(const tf_model *m, double *n)
{
    memset(n, 0, 3 * m->nlink * sizeof *n);
    double EI = 2.06e11 * 8.41e-10;
    double Lc = tf_model_link_length(m, 1), Lr = tf_model_link_length(m, 2);
    double pc = TF_PI * TF_PI * EI / (Lc * Lc), pr = TF_PI * TF_PI * EI / (Lr * Lr);
    n[3] = -0.4 * pc;
    n[4] = -0.9 * pc / Lc;
    n[5] = 0.6 * pc / (Lc * Lc);
    n[6] = 0.2 * pr;
    n[7] = 1.1 * pr / Lr;
    n[8] = 2.3 * pr / (Lr * Lr);
}

static void test_tmm_pre_fourbar_quadratic_preload_converges_with_the_segments(void **state)
{
    (void)state;
    tf_model *m = read_case(FOURBAR);
    tf_tmm *w = tmm_ref(m);
    double n[12];
    assert_int_equal(m->nlink, 4);
    fourbar_preload(m, n);
    assert_int_equal(tf_tmm_set_preload(w, n), TF_OK);
    size_t nneg = 99;
    assert_int_equal(tf_tmm_buckled(w, &nneg), TF_OK);
    assert_int_equal(nneg, 0);
    enum { N = 10 };
    double f1[N], f2[N], f0[N];
    first_roots(w, 0, 200.0, N, f1);
    /* the same roots under plans 8 and 40 times higher (many more,
     * shorter segments: another segmentation of every link) */
    static const double up[2] = { 8.0, 40.0 };
    for (int p = 0; p < 2; p++) {
        double top = f1[N - 1] * up[p];
        for (size_t i = 0; i < N; i++) {
            assert_int_equal(tf_tmm_plan(w, top), TF_OK);
            double lo = f1[i] * (1 - 1e-6), hi = f1[i] * (1 + 1e-6);
            assert_int_equal(count_at(w, lo), i);
            assert_int_equal(count_at(w, hi), i + 1);
            for (int it = 0; it < 200 && hi - lo > 4e-16 * hi; it++) {
                double mid = 0.5 * (lo + hi);
                if (count_at(w, mid) > i) hi = mid;
                else lo = mid;
            }
            f2[i] = 0.5 * (lo + hi);
        }
        for (size_t i = 0; i < N; i++) assert_close(f2[i], f1[i], 1e-11, 0);
    }
    /* the preload moves the frequencies (against the unloaded linkage) */
    assert_int_equal(tf_tmm_set_preload(w, NULL), TF_OK);
    first_roots(w, 0, 200.0, N, f0);
    double moved = 0;
    for (size_t i = 0; i < N; i++) moved = fmax(moved, fabs(f1[i] / f0[i] - 1));
    assert_true(moved > 1e-3);
    tf_tmm_free(w);
    tf_model_free(m);
}

/* The static solve is of the structure without the preload, which stays
 * set: under a load set, its results with a preload set are those of a
 * workspace with none, bit for bit, and the buckled-mode count is the
 * preload's before and after. */
static void test_tmm_pre_static_solve_ignores_and_keeps_the_preload(void **state)
{
    (void)state;
    tf_model *m = read_case(FOURBAR);
    tf_tmm *a = tmm_ref(m), *b = tmm_ref(m);
    tf_config *c = tf_config_alloc(m);
    tf_loadset *q = tf_loadset_alloc(m);
    tf_static_result *ra = tf_static_alloc(m), *rb = tf_static_alloc(m);
    assert_true(c && q && ra && rb);
    tf_config_reference(m, c);
    for (size_t l = 0; l < m->nlink; l++) {
        q->qy[l][0] = -9.81 * 7812 * 1.03e-4 * (1.0 + 0.1 * (double)l);
        q->qx[l][1] = 37.0 * (double)(l + 1);
    }
    q->fx[2] = 3.5;
    double n[12];
    fourbar_preload(m, n);
    for (int i = 0; i < 12; i++) n[i] *= 3.0; /* the coupler buckles */
    assert_int_equal(tf_tmm_set_preload(b, n), TF_OK);
    size_t nb0 = 0, nb1 = 0;
    assert_int_equal(tf_tmm_buckled(b, &nb0), TF_OK);
    assert_true(nb0 >= 1);
    tf_diag d;
    assert_int_equal(tf_tmm_static(a, c, 0, q, ra, &d), TF_OK);
    assert_int_equal(tf_tmm_static(b, c, 0, q, rb, &d), TF_OK);
    for (size_t l = 0; l < m->nlink; l++)
        assert_memory_equal(&ra->link[l], &rb->link[l], sizeof ra->link[l]);
    assert_memory_equal(ra->ux, rb->ux, m->njoint * sizeof *ra->ux);
    assert_memory_equal(ra->uy, rb->uy, m->njoint * sizeof *ra->uy);
    assert_int_equal(tf_tmm_buckled(b, &nb1), TF_OK);
    assert_int_equal(nb1, nb0);
    tf_static_free(ra);
    tf_static_free(rb);
    tf_loadset_free(q);
    tf_config_free(c);
    tf_tmm_free(a);
    tf_tmm_free(b);
    tf_model_free(m);
}

/* ---- no preload: today's engine, bit for bit --------------------------------- */

static void eval_all(tf_tmm *w, const double *om, size_t n, size_t *cnt, int *sg, double *lg)
{
    for (size_t i = 0; i < n; i++) {
        assert_int_equal(tf_tmm_plan(w, om[i] * 1.3), TF_OK);
        assert_int_equal(tf_tmm_eval(w, om[i], &cnt[i], &sg[i], &lg[i]), TF_OK);
    }
}

/* A workspace that had a preload and had it removed (NULL, or all zeros)
 * evaluates exactly as one that never saw tf_tmm_set_preload: count, sign
 * and log|Delta| equal bit for bit, at frequencies from below the first
 * mode to far above (several segments per link, condensed interiors). */
static void test_tmm_pre_no_preload_is_bit_identical(void **state)
{
    (void)state;
    tf_model *m = read_case(FOURBAR);
    tf_tmm *a = tmm_ref(m), *b = tmm_ref(m);
    enum { NOM = 40 };
    double om[NOM], n[12], lga[NOM], lgb[NOM];
    size_t ca[NOM], cb[NOM];
    int sa[NOM], sb[NOM];
    for (size_t i = 0; i < NOM; i++) om[i] = 37.0 * pow(1.31, (double)i);
    eval_all(a, om, NOM, ca, sa, lga);
    fourbar_preload(m, n);
    for (int pass = 0; pass < 2; pass++) {
        assert_int_equal(tf_tmm_set_preload(b, n), TF_OK);
        eval_all(b, om, NOM, cb, sb, lgb); /* something else in between */
        if (pass == 0) {
            assert_int_equal(tf_tmm_set_preload(b, NULL), TF_OK);
        } else {
            double z[12] = { 0 };
            assert_int_equal(tf_tmm_set_preload(b, z), TF_OK);
        }
        eval_all(b, om, NOM, cb, sb, lgb);
        for (size_t i = 0; i < NOM; i++) {
            assert_int_equal(cb[i], ca[i]);
            assert_int_equal(sb[i], sa[i]);
            if (memcmp(&lga[i], &lgb[i], sizeof lga[i]) != 0)
                fail_msg("pass %d, omega %.17g: log|Delta| %.17g, never preloaded %.17g", pass, om[i], lgb[i],
                         lga[i]);
        }
    }
    /* a preload far beyond what a segment can carry is refused as beyond
     * the plan limit (link 1 would need more than 100000 segments), and the
     * workspace evaluates nothing until it is planned again */
    double big[12] = { 0 };
    big[3] = -1e30;
    assert_int_equal(tf_tmm_set_preload(b, big), TF_ERR_CASE);
    assert_int_equal(tf_tmm_plan_refusal(b).link, 1);
    assert_int_equal(tf_tmm_plan_refusal(b).nseg, 100001);
    assert_int_equal(tf_tmm_eval(b, 0.0, NULL, NULL, NULL), TF_ERR_INTERNAL);
    assert_int_equal(tf_tmm_set_preload(b, NULL), TF_OK);
    assert_int_equal(tf_tmm_eval(b, 0.0, NULL, NULL, NULL), TF_OK);
    tf_tmm_free(a);
    tf_tmm_free(b);
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tmm_pre_pinned_column_constant_preload_closed_form),
        cmocka_unit_test(test_tmm_pre_pinned_timoshenko_column_closed_form),
        cmocka_unit_test(test_tmm_pre_buckled_modes_counted_at_the_euler_loads),
        cmocka_unit_test(test_tmm_pre_rotating_cantilever_matches_references),
        cmocka_unit_test(test_tmm_pre_mode_shape_does_not_depend_on_the_segments),
        cmocka_unit_test(test_tmm_pre_fourbar_quadratic_preload_converges_with_the_segments),
        cmocka_unit_test(test_tmm_pre_static_solve_ignores_and_keeps_the_preload),
        cmocka_unit_test(test_tmm_pre_no_preload_is_bit_identical),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
