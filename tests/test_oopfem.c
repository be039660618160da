/* The finite element cross-check of the out-of-plane problem
 * (tf_fem_solve_plane, plane 1): closed forms of a cantilever (bending
 * with E Iy converging like h^4, torsion (2n - 1)/(4 L) sqrt(G J/(rho Ip))
 * like h^2: linear torsion elements), the L-shaped grillage against the
 * 30-digit roots of scripts/refs/oop_ref.py lgrid, and linkages with
 * rectangular sections, tilt springs, a crosshead and Timoshenko links
 * converging from above onto the certified out-of-plane transfer matrix
 * roots (tf_oop_freqs).  The preload out of plane: the rotating
 * cantilever crank against the 30-digit Southwell references (with E Iy),
 * torsion unchanged; the clamped-clamped buckling load; a four-bar at
 * speed, the FEM's geometric stiffness converging onto the TMM. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fem.h"
#include "oop.h"
#include "tmfreq/case.h"
#include "tmfreq/config.h"
#include "tmfreq/kinematics.h"
#include "tmfreq/solver.h"

#define TPI 3.14159265358979323846

static tf_model *read_case(const char *text)
{
    tf_model *m = NULL;
    tf_diag d;
    if (tf_case_read_string(text, &m, &d) != TF_OK) fail_msg("case: line %ld: %s", d.line, d.msg);
    return m;
}

/* The configuration of m at crank angle deg (a structure: its reference). */
static tf_config *config_at(const tf_model *m, double deg)
{
    tf_config *c = tf_config_alloc(m);
    assert_non_null(c);
    if (!m->drive.present) {
        tf_config_reference(m, c);
        return c;
    }
    tf_kin *k = NULL;
    tf_diag d;
    if (tf_kin_alloc(m, &k, &d) != TF_OK || tf_kin_at(k, deg, c, &d) != TF_OK) fail_msg("kin: %s", d.msg);
    tf_kin_free(k);
    return c;
}

/* The n lowest out-of-plane frequencies by the finite elements (nel per
 * link) and by the transfer matrix (tolerance 1e-13). */
static void fem_oop(const tf_model *m, const tf_config *c, size_t nel, size_t n, double *f)
{
    tf_fem_opts o;
    tf_fem_result r;
    tf_diag d;
    memset(&o, 0, sizeof o);
    o.nel = nel;
    o.nmodes = n;
    o.nzero = tf_oop_zero_modes(m);
    if (tf_fem_solve_plane(m, c, &o, 1, &r, &d) != TF_OK) fail_msg("fem: %s", d.msg);
    assert_int_equal(r.nfreq, n);
    memcpy(f, r.freq_hz, n * sizeof *f);
    tf_fem_result_clear(&r);
}

static void tmm_oop(const tf_model *m, const tf_config *c, size_t n, double *f)
{
    size_t nf = 0, nz = 0;
    tf_diag d;
    if (tf_oop_freqs(m, c, n, 0.0, 1e-13, f, n, &nf, &nz, &d) != TF_OK) fail_msg("tmm: %s", d.msg);
    assert_int_equal(nf, n);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The FEM's relative errors against ref at 8, 16 and 32 elements per link:
 * every one positive (consistent mass bounds from above), below tol at
 * 32, and falling by at least `rate` from 16 to 32 elements (4: h^2, 16:
 * h^4) where it is above roundoff, for the first mode by at least rate1
 * (a bending mode: h^4 for Euler-Bernoulli links). */
static void converges(const tf_model *m, const tf_config *c, size_t n, const double *ref, double rate,
                      double rate1, double tol)
{
    double f[3][16], e[3][16];
    assert_true(n <= 16);
    for (int k = 0; k < 3; k++) {
        fem_oop(m, c, (size_t)8 << k, n, f[k]);
        for (size_t i = 0; i < n; i++) e[k][i] = (f[k][i] - ref[i]) / ref[i];
    }
    for (size_t i = 0; i < n; i++) {
        if (!(e[2][i] > -1e-12 && e[2][i] < tol && e[1][i] > 0 && e[0][i] > e[1][i]))
            fail_msg("mode %zu: errors %.3g %.3g %.3g (tol %.3g)", i + 1, e[0][i], e[1][i], e[2][i], tol);
        if (e[2][i] > 1e-10 && !(e[1][i] / e[2][i] >= (i == 0 ? rate1 : rate)))
            fail_msg("mode %zu: error ratio %.3g from 16 to 32 elements, expected >= %.3g", i + 1,
                     e[1][i] / e[2][i], rate);
    }
}

#define E_ 2.06e11
#define RHO_ 7800.0
#define A_ 2.0e-4
#define IY_ 3.1e-9
#define J_ 4.4e-9
#define IP_ 9.7e-9
#define L_ 0.7

/* A cantilever along 30 deg out of its plane: bending with E Iy (beta L
 * roots of 1 + cos cosh = 0) converging like h^4, torsion f = (2n - 1)/(4 L)
 * sqrt(G J/(rho Ip)) (G = E/2.6) like h^2. */
static void test_oopfem_cantilever_closed_forms(void **state)
{
    (void)state;
    static const double cant[6] = { 1.8751040687119611, 4.6940911329741746, 7.8547574382376126,
                                    10.995540734875467, 14.137168391046470, 17.278759532088236 };
    tf_model *m = read_case("material, steel, 2.06e11, 7800\n"
                            "section, s, 2.0e-4, 1.7e-9, , 3.1e-9, 4.4e-9, 9.7e-9\n"
                            "joint, A, 0.1, 0.2\njoint, B, 0.706217782649107, 0.55\n"
                            "ground, A\nlink, l, A, B, steel, s\n");
    tf_config *c = config_at(m, 0);
    double cb = sqrt(E_ * IY_ / (RHO_ * A_)) / (2 * TPI * L_ * L_);
    double ct = sqrt(E_ / 2.6 * J_ / (RHO_ * IP_)) / (2 * TPI * L_);
    double bend[6], all[12];
    for (int i = 0; i < 6; i++) {
        all[i] = bend[i] = cant[i] * cant[i] * cb;
        all[6 + i] = (i + 0.5) * TPI * ct;
    }
    qsort(all, 12, sizeof all[0], cmp_double); /* the lowest 7: both families interleaved */
    double f[7];
    fem_oop(m, c, 64, 7, f);
    for (int i = 0; i < 7; i++) assert_close(f[i], all[i], 2e-4, 0);
    /* rates: bending h^4, torsion h^2 (the modes matched by value) */
    double fk[2][7];
    fem_oop(m, c, 16, 7, fk[0]);
    fem_oop(m, c, 32, 7, fk[1]);
    for (int i = 0; i < 7; i++) {
        int b = 0;
        for (int j = 0; j < 6; j++) b |= all[i] == bend[j];
        double e1 = (fk[0][i] - all[i]) / all[i], e2 = (fk[1][i] - all[i]) / all[i];
        assert_true(e2 > 0 && e1 > e2);
        if (b && e2 > 1e-11) assert_true(e1 / e2 > 14.0);
        if (!b) assert_close(e1 / e2, 4.0, 0.02, 0);
    }
    tf_config_free(c);
    tf_model_free(m);
}

/* The L-shaped welded grillage (test_oop.c, oop_ref.py lgrid): the corner's
 * bending of one arm twists the other. */
static void test_oopfem_l_grillage_against_the_reference(void **state)
{
    (void)state;
    static const double ref[6] = { 119.19061695515171219, 468.47394159727635286, 992.68090946750857566,
                                   1387.8378059354859388, 2781.9647896627826943, 3016.0183275478420123 };
    tf_model *m = read_case("material, steel, 2.06e11, 7800\n"
                            "rect, bar, 0.01, 0.01\n"
                            "joint, C, 0, 0, 0.1\n"
                            "joint, Ga, 0.3, 0\n"
                            "joint, Gb, 0, 0.2\n"
                            "ground, Ga, Gb\n"
                            "link, a, C, Ga, steel, bar, fixed, pin\n"
                            "link, b, C, Gb, steel, bar, fixed, pin\n");
    tf_config *c = config_at(m, 0);
    double t[6];
    tmm_oop(m, c, 6, t);
    for (int i = 0; i < 6; i++) assert_close(t[i], ref[i], 1e-11, 0);
    converges(m, c, 6, ref, 3.8, 14.0, 2e-4);
    tf_config_free(c);
    tf_model_free(m);
}

/* The bundled four-bar's geometry with 10 x 6 mm bars (Iy != I), 20 g
 * pins at A and B: welded out of plane, then with tilt springs (k at A,
 * (k, k2) at B, a compliant drive bearing at O2), at two crank angles. */
#define FOURBAR(extra)                                                                             \
    "material, steel, 2.06e11, 7800\n"                                                             \
    "rect, bar, 0.01, 0.006\n"                                                                     \
    "joint, O2, 0.0, 0.0\njoint, A, 0.05, 0.0, 0.02\njoint, B, 0.26, 0.10, 0.02\n"                 \
    "joint, O4, 0.25, 0.0\nground, O2, O4\n"                                                       \
    "link, crank, O2, A, steel, bar, fixed, pin\nlink, coupler, A, B, steel, bar\n"                \
    "link, rocker, B, O4, steel, bar\ndrive, crank, O2\n" extra

static void fourbar_case(const char *text, double rate1)
{
    tf_model *m = read_case(text);
    for (int a = 0; a < 2; a++) {
        tf_config *c = config_at(m, a ? 70.0 : 0.0);
        double t[8];
        tmm_oop(m, c, 8, t);
        converges(m, c, 8, t, 3.8, rate1, 1e-3);
        tf_config_free(c);
    }
    tf_model_free(m);
}

static void test_oopfem_fourbar_welded(void **state)
{
    (void)state;
    fourbar_case(FOURBAR(""), 14.0);
}

static void test_oopfem_fourbar_with_tilt(void **state)
{
    (void)state;
    fourbar_case(FOURBAR("tilt, A, 2e3\ntilt, B, 1.5e3, 4e3\ntilt, O2, 1e3\ntilt, O4, 3e3\n"), 14.0);
}

/* Timoshenko links (the material gives G): bending with k G A and rho Iy,
 * torsion with the material's G. */
static void test_oopfem_fourbar_timoshenko(void **state)
{
    (void)state;
    fourbar_case("material, steel, 2.06e11, 7800, 7.9e10\n"
                 "rect, bar, 0.01, 0.006\n"
                 "joint, O2, 0.0, 0.0\njoint, A, 0.05, 0.0, 0.02\njoint, B, 0.26, 0.10, 0.02\n"
                 "joint, O4, 0.25, 0.0\nground, O2, O4\n"
                 "link, crank, O2, A, steel, bar, fixed, pin\nlink, coupler, A, B, steel, bar\n"
                 "link, rocker, B, O4, steel, bar\ndrive, crank, O2\ntilt, B, 2e3\n",
                 4.5);
}

/* A slider-crank with a crosshead (the slider holds w and the tilts) and
 * a compliant crank bearing; and a free body (no ground, no slider: 3
 * zero modes out of plane) that the count must skip. */
static void test_oopfem_slider_crank_and_free_body(void **state)
{
    (void)state;
    fourbar_case("material, steel, 2.06e11, 7800\n"
                 "rect, bar, 0.01, 0.01\nrect, crankbar, 0.02, 0.01\n"
                 "joint, O2, 0.0, 0.0\njoint, A, 0.0389097221037271, 0.0272448807266747, 0.015\n"
                 "joint, B, 0.219364609746565, 0, 0.35\nground, O2\nslider, B, 0\n"
                 "link, crank, O2, A, steel, crankbar, fixed, pin\nlink, rod, A, B, steel, bar, pin, pin\n"
                 "drive, crank, O2\ntilt, O2, 1e3\ntilt, B, 5e2\n",
                 10.0);
    tf_model *m = read_case("material, steel, 2.06e11, 7800\nrect, bar, 0.01, 0.008\n"
                            "joint, A, 0, 0, 0.05\njoint, B, 0.3, 0\njoint, C, 0.3, 0.25, 0.02\n"
                            "link, a, A, B, steel, bar\nlink, b, B, C, steel, bar, pin, fixed\ntilt, B, 800\n");
    assert_int_equal(tf_oop_zero_modes(m), 3);
    tf_config *c = config_at(m, 0);
    double t[6];
    tmm_oop(m, c, 6, t);
    converges(m, c, 6, t, 3.8, 14.0, 1e-3);
    tf_config_free(c);
    tf_model_free(m);
}

/* The out-of-plane TMM frequencies under the preload npoly (rpm: for the
 * messages): the n lowest into f; the status of the run. */
static tf_status tmm_oop_pre(const tf_model *m, const tf_config *c, const double *npoly, size_t n, double *f,
                             tf_diag *d)
{
    tf_oop *w = NULL;
    size_t nf = 0, nz = 0;
    if (tf_oop_alloc(m, 0, &w, d) != TF_OK) fail_msg("oop: %s", d->msg);
    tf_status st = tf_oop_set_preload(w, npoly, 0.0, d);
    if (st == TF_OK) st = tf_oop_run(w, c, n, 0.0, 1e-13, NULL, 0, f, n, &nf, &nz, d);
    if (st == TF_OK) assert_int_equal(nf, n);
    tf_oop_free(w);
    return st;
}

/* The rotating cantilever crank (clamped at its drive, free tip, turning
 * at Omega: N(s) = rho A Omega^2 (L^2 - s^2)/2) out of its plane: its
 * bending is the Southwell problem with E Iy in place of E I, so
 * omega sqrt(rho A L^4/(E Iy)) at lambda = Omega sqrt(rho A L^4/(E Iy))
 * are the 30-digit references of scripts/refs/beamcol_ref.py cantilever
 * (as tests/test_tmm_pre.c uses them in plane); the torsion modes,
 * (2n - 1)/(4 L) sqrt(G J/(rho Ip)), do not see the preload. */
static void test_oop_rotating_cantilever_southwell(void **state)
{
    (void)state;
    static const double lam[4] = { 0, 2, 5, 12 };
    static const double ref[4][3] = {
        { 3.5160152685001511834, 22.034491564666769905, 61.697214413549101966 },
        { 4.1373195730253577942, 22.614921956504050119, 62.273184105671616562 },
        { 6.4495447485686512342, 25.446080358048940773, 65.205040521861505591 },
        { 13.170150487506176804, 37.603112331191865581, 79.614478489457206781 },
    };
    tf_model *m = read_case("material, steel, 2.06e11, 7800\n"
                            "section, s, 2.0e-4, 1.7e-9, , 3.1e-9, 4.4e-9, 9.7e-9\n"
                            "joint, O, 0.1, 0.2\njoint, B, 0.706217782649107, 0.55\n"
                            "ground, O\nlink, crank, O, B, steel, s, fixed, pin\ndrive, crank, O\n");
    tf_config *c = config_at(m, 0);
    double mu = RHO_ * A_, sc = sqrt(E_ * IY_ / (mu * L_ * L_ * L_ * L_)); /* rad/s per unit */
    double ct = sqrt(E_ / 2.6 * J_ / (RHO_ * IP_)) / L_;                  /* rad/s per unit of kL */
    for (int i = 0; i < 4; i++) {
        double Om = lam[i] * sc, n[3] = { 0.5 * mu * Om * Om * L_ * L_, 0.0, -0.5 * mu * Om * Om };
        double f[8];
        tf_diag d;
        if (tmm_oop_pre(m, c, n, 8, f, &d) != TF_OK) fail_msg("oop: %s", d.msg);
        /* the lowest 8: the bending roots below 80 units and the torsion ones */
        for (int k = 0; k < 3; k++) {
            double x = ref[i][k] * sc / (2 * TPI);
            int found = 0;
            for (int j = 0; j < 8; j++) found |= fabs(f[j] - x) <= 1e-10 * x;
            if (!found) fail_msg("lambda %g mode %d: %.15g Hz not found", lam[i], k + 1, x);
        }
        for (int k = 0; k < 2; k++) {
            double x = (k + 0.5) * TPI * ct / (2 * TPI);
            int found = 0;
            for (int j = 0; j < 8; j++) found |= fabs(f[j] - x) <= 1e-10 * x;
            if (!found) fail_msg("lambda %g torsion %d: %.15g Hz not found", lam[i], k + 1, x);
        }
    }
    tf_config_free(c);
    tf_model_free(m);
}

/* A link on ground joints at both ends is clamped-clamped out of its
 * plane: under a constant compression P it buckles out of the plane at
 * exactly 4 pi^2 E Iy / L^2 (TF_ERR_BUCKLED just above, a full set of
 * frequencies just below, the lowest falling towards 0). */
static void test_oop_clamped_clamped_buckling_load(void **state)
{
    (void)state;
    tf_model *m = read_case("material, steel, 2.06e11, 7800\n"
                            "section, s, 2.0e-4, 1.7e-9, , 3.1e-9, 4.4e-9, 9.7e-9\n"
                            "joint, A, 0.1, 0.2\njoint, B, 0.706217782649107, 0.55\n"
                            "ground, A, B\nlink, l, A, B, steel, s\n");
    tf_config *c = config_at(m, 0);
    double pcr = 4 * TPI * TPI * E_ * IY_ / (L_ * L_), f0[2], f[2];
    tf_diag d;
    double none[3] = { 0, 0, 0 };
    assert_int_equal(tmm_oop_pre(m, c, none, 2, f0, &d), TF_OK);
    double below[3] = { -0.999 * pcr, 0, 0 }, above[3] = { -1.001 * pcr, 0, 0 };
    assert_int_equal(tmm_oop_pre(m, c, below, 2, f, &d), TF_OK);
    assert_true(f[0] < 0.1 * f0[0]);
    assert_int_equal(tmm_oop_pre(m, c, above, 2, f, &d), TF_ERR_BUCKLED);
    assert_non_null(strstr(d.msg, "1 buckled mode"));
    tf_config_free(c);
    tf_model_free(m);
}

/* The four-bar at 3000 rpm (its preload from the in-plane static solution
 * of the solver): the out-of-plane FEM with geometric stiffness converges
 * from above onto the preloaded out-of-plane TMM (the first mode by at
 * least rate1 from 16 to 32 elements), and the preload moves the
 * frequencies by much more than that agreement. */
static void fourbar_at_speed(const char *text, double rate1)
{
    tf_model *m = read_case(text);
    tf_solver_opts so = { TF_METHOD_TMM, 4, 0.0, 1e-12, 8 };
    tf_solver *sol = NULL;
    tf_diag d;
    double *np = calloc(3 * m->nlink, sizeof *np);
    assert_non_null(np);
    if (tf_solver_alloc(m, &so, &sol, &d) != TF_OK || tf_solver_set_speed(sol, 3000.0, &d) != TF_OK)
        fail_msg("solver: %s", d.msg);
    for (int a = 0; a < 2; a++) {
        tf_config *c = config_at(m, a ? 250.0 : 40.0);
        if (tf_solver_preload(sol, c, np, &d) != TF_OK) fail_msg("preload: %s", d.msg);
        double t[6], t0[6], fk[3][6];
        assert_int_equal(tmm_oop_pre(m, c, np, 6, t, &d), TF_OK);
        tmm_oop(m, c, 6, t0);
        assert_true(fabs(t[0] - t0[0]) > 1e-3 * t0[0]);
        for (int k = 0; k < 3; k++) {
            size_t nf = 0;
            double ro;
            if (tf_oop_fem(m, c, (size_t)8 << k, 6, 0.0, np, fk[k], 6, &nf, &ro, &d) != TF_OK)
                fail_msg("fem: %s", d.msg);
            assert_int_equal(nf, 6);
        }
        for (int i = 0; i < 6; i++) {
            double e1 = (fk[1][i] - t[i]) / t[i], e2 = (fk[2][i] - t[i]) / t[i];
            assert_true(e2 > 0 && e2 < 1e-4 && fk[0][i] > fk[1][i] && e1 / e2 > 3.8);
            if (i == 0) assert_true(e1 / e2 > rate1);
        }
        tf_config_free(c);
    }
    free(np);
    tf_solver_free(sol);
    tf_model_free(m);
}

static void test_oopfem_fourbar_at_speed(void **state)
{
    (void)state;
    fourbar_at_speed(FOURBAR("tilt, B, 2e3\n"), 14.0);
}

/* The same with Timoshenko links (the preload on the slope of the
 * deflected axis in both methods). */
static void test_oopfem_fourbar_at_speed_timoshenko(void **state)
{
    (void)state;
    fourbar_at_speed("material, steel, 2.06e11, 7800, 7.9e10\n"
                     "rect, bar, 0.01, 0.006\n"
                     "joint, O2, 0.0, 0.0\njoint, A, 0.05, 0.0, 0.02\njoint, B, 0.26, 0.10, 0.02\n"
                     "joint, O4, 0.25, 0.0\nground, O2, O4\n"
                     "link, crank, O2, A, steel, bar, fixed, pin\nlink, coupler, A, B, steel, bar\n"
                     "link, rocker, B, O4, steel, bar\ndrive, crank, O2\ntilt, B, 2e3\n",
                     4.5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_oopfem_cantilever_closed_forms),
        cmocka_unit_test(test_oopfem_l_grillage_against_the_reference),
        cmocka_unit_test(test_oopfem_fourbar_welded),
        cmocka_unit_test(test_oopfem_fourbar_with_tilt),
        cmocka_unit_test(test_oopfem_fourbar_timoshenko),
        cmocka_unit_test(test_oopfem_slider_crank_and_free_body),
        cmocka_unit_test(test_oop_rotating_cantilever_southwell),
        cmocka_unit_test(test_oop_clamped_clamped_buckling_load),
        cmocka_unit_test(test_oopfem_fourbar_at_speed),
        cmocka_unit_test(test_oopfem_fourbar_at_speed_timoshenko),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
