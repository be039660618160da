/* Energies of a mode (tf_solver_energy): closed forms of pinned-pinned
 * beams (Euler-Bernoulli: all bending; Timoshenko: the bending/shear and
 * translation/rotation splits of the sine mode), the energy balance, and
 * the lumped items' d ln f / d ln p against central differences of the
 * frequencies. */
#include "testutil.h"
#include "const.h"

#include <stdio.h>
#include <stdlib.h>

#include "tmfreq/case.h"
#include "tmfreq/config.h"
#include "tmfreq/solver.h"

#define NM 4 /* modes per test */

/* The energies of the lowest n modes of m in its reference configuration
 * at crank speed rpm. */
static void energies_at(const tf_model *m, double rpm, size_t n, tf_energy *e, double *buf)
{
    tf_solver_opts o = { TF_METHOD_TMM, n, 0.0, 1e-14, 0 };
    tf_solver *s = tf_test_solver(m, &o);
    tf_diag ds = { 0, "" };
    if (tf_solver_set_speed(s, rpm, &ds) != TF_OK) fail_msg("speed: %s", ds.msg);
    tf_config *c = tf_config_alloc(m);
    assert_non_null(c);
    tf_config_reference(m, c);
    size_t per = m->nlink * TF_ENERGY_NLINK + m->njoint * TF_ENERGY_NJOINT, nf = 0, nz = 0;
    for (size_t k = 0; k < n; k++) {
        e[k].link = buf + k * per;
        e[k].joint = e[k].link + m->nlink * TF_ENERGY_NLINK;
    }
    tf_diag d = { 0, "" };
    if (tf_solver_energy(s, c, n, e, &nf, &nz, &d) != TF_OK) fail_msg("energy: %s", d.msg);
    assert_int_equal(nf, n);
    assert_int_equal(nz, 0);
    for (size_t k = 0; k < n; k++) { /* exact modes: strain = kinetic */
        assert_int_equal(e[k].multiplicity, 1);
        assert_close(e[k].strain, e[k].kinetic, 1e-11, 0);
    }
    tf_config_free(c);
    tf_solver_free(s);
}

static void energies(const tf_model *m, size_t n, tf_energy *e, double *buf) { energies_at(m, 0.0, n, e, buf); }

static void test_energy_pinned_pinned_bending_is_all_ei_and_rhoa(void **state)
{
    (void)state;
    tf_model *m = tf_test_read_path(TF_SRC("cases/beam_pinned_pinned.csv"));
    tf_energy e[NM];
    double *buf = calloc(NM * (TF_ENERGY_NLINK + 2 * TF_ENERGY_NJOINT), sizeof *buf);
    energies(m, NM, e, buf);
    for (size_t k = 0; k < NM; k++) {
        const double *a = e[k].link;
        assert_close(a[TF_ENERGY_EI] / e[k].strain, 1.0, 1e-13, 0);
        assert_close(a[TF_ENERGY_EA] / e[k].strain, 0.0, 0, 1e-20);
        assert_close(a[TF_ENERGY_RHOA] / e[k].kinetic, 1.0, 1e-13, 0);
        /* the frequency of the sine mode, (k pi/L)^2 sqrt(EI/(rho A)) */
        double L = 0.731, kk = (double)(k + 1) * TF_PI / L;
        assert_close(e[k].freq_hz, kk * kk * sqrt(2.06e11 * 1.28e-9 / (7800 * 2.4e-4)) / (2 * TF_PI), 1e-12, 0);
    }
    free(buf);
    tf_model_free(m);
}

/* A stocky Timoshenko beam, pinned-pinned: mode n is w = W sin(kx),
 * psi = P cos(kx), k = n pi/L, with (kGA k^2 - mu om^2) W = kGA k P and
 * om^2 the lower root of mu rhoI l^2 - (mu (EI k^2 + kGA) + rhoI kGA k^2) l
 * + kGA EI k^4 = 0.  Over [0, L] sin^2 and cos^2 both integrate to L/2, so
 * the energies are in the ratios EI k^2 P^2 (bending), kGA (k W - P)^2
 * (shear), mu om^2 W^2, rhoI om^2 P^2. */
static void test_energy_timoshenko_sine_modes_closed_form(void **state)
{
    (void)state;
    const double E = 2.06e11, G = 7.92e10, rho = 7800, A = 1e-3, I = 2.0833333333333333e-7, L = 0.6;
    tf_model *m = tf_test_read_string("material, steel, 2.06e11, 7800, 7.92e10\n"
                                      "section, block, 1e-3, 2.0833333333333333e-7\n"
                                      "joint, A, 0, 0\njoint, B, 0.6, 0\nground, A, B\n"
                                      "link, beam, A, B, steel, block, pin, pin\n");
    tf_energy e[3];
    double *buf = calloc(3 * (TF_ENERGY_NLINK + 2 * TF_ENERGY_NJOINT), sizeof *buf);
    energies(m, 3, e, buf);
    double EI = E * I, kGA = 5.0 / 6.0 * G * A, mu = rho * A, rI = rho * I;
    for (size_t n = 0; n < 3; n++) {
        double k = (double)(n + 1) * TF_PI / L;
        double a = mu * rI, b = mu * (EI * k * k + kGA) + rI * kGA * k * k, c = kGA * EI * k * k * k * k;
        double lam = 2 * c / (b + sqrt(b * b - 4 * a * c));
        assert_close(2 * TF_PI * e[n].freq_hz, sqrt(lam), 1e-12, 0);
        double W = 1.0, P = (kGA * k * k - mu * lam) * W / (kGA * k);
        double ub = EI * k * k * P * P, us = kGA * (k * W - P) * (k * W - P);
        double ta = mu * lam * W * W, ti = rI * lam * P * P;
        const double *en = e[n].link;
        assert_close(en[TF_ENERGY_EI] / e[n].strain, ub / (ub + us), 1e-11, 0);
        assert_close(en[TF_ENERGY_KGA] / e[n].strain, us / (ub + us), 1e-11, 0);
        assert_close(en[TF_ENERGY_RHOA] / e[n].kinetic, ta / (ta + ti), 1e-11, 0);
        assert_close(en[TF_ENERGY_RHOI] / e[n].kinetic, ti / (ta + ti), 1e-11, 0);
        assert_true(us / (ub + us) > 0.01 * (double)(n + 1)); /* the shear is not negligible */
    }
    free(buf);
    tf_model_free(m);
}

/* A cantilever with a tip mass, a rotary inertia and a spring (kx, ky, kt)
 * at its tip: joint B. */
static const char *tip_case = "material, steel, 2.06e11, 7800\n"
                              "section, flat, 2.4e-4, 1.28e-9\n"
                              "joint, A, 0, 0\njoint, B, 0.35, 0.12, 0.8, 2e-3\nground, A\n"
                              "spring, B, 3e5, 2e4, 150\n"
                              "link, beam, A, B, steel, flat, fixed, fixed\n";

/* The lowest NM frequencies of m (Hz). */
static void freqs(tf_model *m, double *f)
{
    tf_diag d = { 0, "" };
    if (tf_model_finalize(m, &d) != TF_OK) fail_msg("finalize: %s", d.msg);
    tf_solver_opts o = { TF_METHOD_TMM, NM, 0.0, 1e-15, 0 };
    tf_solver *s = tf_test_solver(m, &o);
    tf_config *c = tf_config_alloc(m);
    tf_config_reference(m, c);
    size_t n = 0, nz = 0;
    if (tf_solver_run(s, c, NULL, 0, f, NM, &n, &nz, &d) != TF_OK) fail_msg("run: %s", d.msg);
    assert_int_equal(n, NM);
    tf_config_free(c);
    tf_solver_free(s);
}

/* d ln f / d ln p of the lowest modes by central differences, p scaled by
 * (1 +- h): the error is O(h^2) (1e-8 for h = 1e-4, times the curvature of
 * ln f in ln p, of order 1) plus the frequencies' roundoff (about 1e-14
 * relative, divided by 2h: 5e-11). */
static void central(tf_model *m, double *p, double *dl)
{
    const double h = 1e-4, p0 = *p;
    double fp[NM], fm[NM];
    *p = p0 * (1 + h);
    freqs(m, fp);
    *p = p0 * (1 - h);
    freqs(m, fm);
    *p = p0;
    for (size_t k = 0; k < NM; k++) dl[k] = log(fp[k] / fm[k]) / log((1 + h) / (1 - h));
}

static void test_energy_lumped_items_match_central_differences(void **state)
{
    (void)state;
    tf_model *m = tf_test_read_string(tip_case);
    tf_energy e[NM];
    double *buf = calloc(NM * (TF_ENERGY_NLINK + 2 * TF_ENERGY_NJOINT), sizeof *buf);
    energies(m, NM, e, buf);
    tf_joint *B = &m->joint[1];
    double *par[5] = { &B->mass, &B->inertia, &B->kx, &B->ky, &B->kt };
    int idx[5] = { TF_ENERGY_MASS, TF_ENERGY_INERTIA, TF_ENERGY_KX, TF_ENERGY_KY, TF_ENERGY_KT };
    double seen[5] = { 0 };
    for (int i = 0; i < 5; i++) {
        assert_true(tf_energy_joint_listed(m, 1, idx[i]));
        double dl[NM];
        central(m, par[i], dl);
        for (size_t k = 0; k < NM; k++) {
            double v = e[k].joint[TF_ENERGY_NJOINT + idx[i]];
            double pred = i < 2 ? -v / (2 * e[k].kinetic) : v / (2 * e[k].strain);
            assert_close(pred, dl[k], 0, 1e-7);
            if (fabs(pred) > seen[i]) seen[i] = fabs(pred);
        }
        assert_true(seen[i] > 1e-3); /* every item matters in some mode */
    }
    assert_false(tf_energy_joint_listed(m, 0, TF_ENERGY_MASS)); /* the ground joint */
    assert_false(tf_energy_drive_listed(m));
    free(buf);
    tf_model_free(m);
}

/* With a preload the geometric strain energy int N0 w'^2/2 (Timoshenko:
 * w' the slope of the deflected axis, psi + Q/kGA) closes the balance of
 * strain and kinetic energy (energies_at checks it to 1e-11); without it
 * the balance would be off by the preload's share, here above 1 %, and with
 * the section rotation psi in place of the slope by 4e-3. */
static void test_energy_preload_balances_timoshenko_fourbar(void **state)
{
    (void)state;
    tf_model *m = tf_test_read_string("material, steel, 2.06e11, 7800, 7.92e10\n"
                                      "section, rod, 1.0e-4, 8.33e-10\n"
                                      "section, bar, 4.0e-4, 1.33e-8\n"
                                      "joint, O2, 0.0, 0.0\njoint, A, 0.05, 0.0, 0.02\n"
                                      "joint, B, 0.26, 0.10, 0.05\njoint, O4, 0.25, 0.0\n"
                                      "ground, O2, O4\n"
                                      "link, crank, O2, A, steel, rod, fixed, pin\n"
                                      "link, coupler, A, B, steel, bar\n"
                                      "link, rocker, B, O4, steel, rod\n"
                                      "drive, crank, O2\n");
    tf_energy e[3];
    double *buf = calloc(3 * (3 * TF_ENERGY_NLINK + 4 * TF_ENERGY_NJOINT), sizeof *buf);
    energies_at(m, 6000.0, 3, e, buf);
    double most = 0;
    for (size_t k = 0; k < 3; k++) {
        assert_int_equal(e[k].preload, 1);
        double pre = 0;
        for (size_t l = 0; l < 3; l++) pre += e[k].link[TF_ENERGY_NLINK * l + TF_ENERGY_PRELOAD];
        if (fabs(pre) / e[k].strain > most) most = fabs(pre) / e[k].strain;
    }
    assert_true(most > 0.01);
    free(buf);
    tf_model_free(m);
}

/* The finite element energies: strain = kinetic to roundoff for every
 * eigenpair (v^T K v = lambda v^T M v), and the shares converge onto the
 * transfer matrix ones as the mesh is refined (Timoshenko elements like
 * h^2: halving h divides the error by about 4). */
static void test_energy_fem_converges_onto_tmm(void **state)
{
    (void)state;
    tf_model *m = tf_test_read_string("material, steel, 2.06e11, 7800, 7.92e10\n"
                                      "section, block, 1e-3, 2.0833333333333333e-7\n"
                                      "joint, A, 0, 0\njoint, B, 0.6, 0.1, 0.3\nground, A\n"
                                      "spring, B, 2e5, 5e4\n"
                                      "link, beam, A, B, steel, block, fixed, pin\n");
    size_t per = TF_ENERGY_NLINK + 2 * TF_ENERGY_NJOINT;
    double *buf = calloc(3 * 3 * per, sizeof *buf);
    tf_energy e[3][3];
    energies(m, 3, e[0], buf);
    tf_config *c = tf_config_alloc(m);
    tf_config_reference(m, c);
    double err[2] = { 0, 0 };
    for (int k = 0; k < 2; k++) {
        tf_solver_opts o = { TF_METHOD_FEM, 3, 0.0, 1e-14, k ? 32 : 16 };
        tf_solver *s = tf_test_solver(m, &o);
        tf_energy *f = e[k + 1];
        for (size_t i = 0; i < 3; i++) {
            f[i].link = buf + (size_t)(k + 1) * 3 * per + i * per;
            f[i].joint = f[i].link + TF_ENERGY_NLINK;
        }
        size_t nf = 0, nz = 0;
        tf_diag d = { 0, "" };
        if (tf_solver_energy(s, c, 3, f, &nf, &nz, &d) != TF_OK) fail_msg("fem energy: %s", d.msg);
        assert_int_equal(nf, 3);
        for (size_t i = 0; i < 3; i++) {
            assert_close(f[i].strain, f[i].kinetic, 1e-11, 0);
            const tf_energy *t = &e[0][i];
            for (int p = 0; p < TF_ENERGY_NLINK; p++) {
                double tot = p >= TF_ENERGY_RHOA ? 1 : 0;
                double a = f[i].link[p] / (tot ? f[i].kinetic : f[i].strain);
                double b = t->link[p] / (tot ? t->kinetic : t->strain);
                if (fabs(a - b) > err[k]) err[k] = fabs(a - b);
            }
            double a = f[i].joint[TF_ENERGY_NJOINT + TF_ENERGY_KX] / f[i].strain;
            double b = t->joint[TF_ENERGY_NJOINT + TF_ENERGY_KX] / t->strain;
            if (fabs(a - b) > err[k]) err[k] = fabs(a - b);
        }
        tf_solver_free(s);
    }
    assert_true(err[1] < 2e-4); /* measured 9.5e-5, and 4.0e-4 at 16 elements */
    assert_true(err[1] < err[0] / 3);
    tf_config_free(c);
    free(buf);
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_energy_pinned_pinned_bending_is_all_ei_and_rhoa),
        cmocka_unit_test(test_energy_timoshenko_sine_modes_closed_form),
        cmocka_unit_test(test_energy_lumped_items_match_central_differences),
        cmocka_unit_test(test_energy_preload_balances_timoshenko_fourbar),
        cmocka_unit_test(test_energy_fem_converges_onto_tmm),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
