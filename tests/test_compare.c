/* The finite element cross-check against the transfer matrix method on the
 * bundled linkages: consistent-mass frequencies lie above the transfer
 * matrix ones and approach them at the elements' rate (h^4 for bending,
 * h^2 where the linear axial shape functions matter: the gap shrinks by 4 to
 * 16 per halving); 32 elements per link are within 1e-4 on the first six
 * modes; and a Richardson extrapolation of 16, 32, 64 elements that removes
 * both the h^2 and the h^4 terms, f = (64 f64 - 20 f32 + f16) / 45, agrees
 * with the transfer matrix result to 1e-7: two independent methods. */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>

#include "tmfreq/case.h"
#include "tmfreq/kinematics.h"
#include "tmfreq/solver.h"

#define NM 6

typedef struct {
    tf_model *m;
    tf_config *c;
} setup;

static setup place(const char *path, double angle)
{
    setup s;
    tf_diag d;
    s.m = tf_test_read_path(path);
    s.c = tf_config_alloc(s.m);
    if (s.m->drive.present) {
        tf_kin *k = tf_test_kin(s.m);
        if (tf_kin_at(k, angle, s.c, &d) != TF_OK) fail_msg("%s: %s", path, d.msg);
        tf_kin_free(k);
    } else {
        tf_config_reference(s.m, s.c);
    }
    return s;
}

static void freqs(const setup *s, tf_method meth, size_t nel, double *f)
{
    tf_solver_opts o = { meth, NM, 0.0, 1e-13, nel };
    tf_solver *sv = tf_test_solver(s->m, &o);
    size_t n = 0, nz = 0;
    tf_diag d;
    if (tf_solver_run(sv, s->c, NULL, 0, f, NM, &n, &nz, &d) != TF_OK) fail_msg("solver: %s", d.msg);
    assert_int_equal(n, NM);
    tf_solver_free(sv);
}

static void richardson(const char *path, double angle)
{
    setup s = place(path, angle);
    double t[NM], f16[NM], f32[NM], f64[NM];
    freqs(&s, TF_METHOD_TMM, 0, t);
    freqs(&s, TF_METHOD_FEM, 16, f16);
    freqs(&s, TF_METHOD_FEM, 32, f32);
    freqs(&s, TF_METHOD_FEM, 64, f64);
    for (size_t i = 0; i < NM; i++) {
        double g16 = f16[i] - t[i], g32 = f32[i] - t[i], g64 = f64[i] - t[i];
        /* from above, shrinking at the elements' rate */
        assert_true(g64 > 0 && g32 > g64 && g16 > g32);
        double r = g32 / g64;
        if (!(r > 3.5 && r < 17.0)) fail_msg("%s mode %zu: gap ratio 32->64 = %.3g", path, i + 1, r);
        double fr = (64 * f64[i] - 20 * f32[i] + f16[i]) / 45;
        assert_close(fr, t[i], 1e-7, 0);
    }
    tf_config_free(s.c);
    tf_model_free(s.m);
}

static void test_compare_richardson_agrees_with_tmm_fourbar(void **state) { (void)state; richardson(TF_SRC("cases/fourbar.csv"), 37.0); }
static void test_compare_richardson_agrees_with_tmm_slider_crank(void **state) { (void)state; richardson(TF_SRC("cases/slider_crank.csv"), 123.0); }
static void test_compare_richardson_agrees_with_tmm_branched(void **state) { (void)state; richardson(TF_SRC("cases/fourbar_arm.csv"), 123.0); }

/* A graded linkage (tests/fixtures/graded_fourbar.csv: a 1 mm crank, a 1 m
 * coupler and rocker): with the same --elements on every link the crank's
 * elements are 1000 times shorter, their eigenvalues 1e12 times the rod's,
 * so a solver whose error is eps times the largest eigenvalue loses the
 * lowest modes (eps 1e12 (32)^4 / 10 is about 20 times the first).  The
 * finite elements must converge to the transfer matrix frequencies like
 * the bending elements' h^4 (these six modes bend the coupler and the
 * rocker; their axial h^2 part is below 1 % of the gap): the relative gap
 * falls by 14 to 18 per halving (16 by the rate; measured 15.5 to 16.0)
 * from 8 to 16 and 16 to 32 elements, from above, and at 32 elements it is
 * within 1.25 times the h^4 prediction from 8 elements, gap8 / 256 (at most
 * 5.2e-6 here), far above the transfer matrix's 1e-13. */
static void test_compare_graded_fourbar_converges_like_h4(void **state)
{
    (void)state;
    setup s = place(TF_SRC("tests/fixtures/graded_fourbar.csv"), 60.0);
    double t[NM], f[3][NM];
    const size_t nel[3] = {8, 16, 32};
    freqs(&s, TF_METHOD_TMM, 0, t);
    for (int k = 0; k < 3; k++)
        freqs(&s, TF_METHOD_FEM, nel[k], f[k]);
    for (size_t i = 0; i < NM; i++) {
        double g[3];
        for (int k = 0; k < 3; k++)
            g[k] = (f[k][i] - t[i]) / t[i];
        assert_true(g[2] > 0 && g[1] > g[2] && g[0] > g[1]);
        for (int k = 0; k < 2; k++) {
            double r = g[k] / g[k + 1];
            if (!(r > 14.0 && r < 18.0))
                fail_msg("graded four-bar mode %zu: gap ratio %zu->%zu elements = %.4g", i + 1, nel[k],
                         nel[k + 1], r);
        }
        assert_true(g[2] <= 1.25 * g[0] / 256.0);
    }
    tf_config_free(s.c);
    tf_model_free(s.m);
}

static void gap32(const char *path, double angle)
{
    setup s = place(path, angle);
    double t[NM], f[NM];
    freqs(&s, TF_METHOD_TMM, 0, t);
    freqs(&s, TF_METHOD_FEM, 32, f);
    for (size_t i = 0; i < NM; i++) {
        double g = (f[i] - t[i]) / t[i];
        if (!(g > -1e-12 && g < 1e-4)) fail_msg("%s at %g deg mode %zu: fem32 gap %.3g", path, angle, i + 1, g);
    }
    tf_config_free(s.c);
    tf_model_free(s.m);
}

static void test_compare_32_elements_within_1e4_every_bundled_linkage(void **state)
{
    (void)state;
    static const char *cases[] = { TF_SRC("cases/fourbar.csv"), TF_SRC("cases/slider_crank.csv"), TF_SRC("cases/fourbar_arm.csv"),
                                    TF_SRC("cases/watt_sixbar.csv"), TF_SRC("cases/stephenson_sixbar.csv"),
                                    TF_SRC("cases/nongrashof_fourbar.csv"), TF_SRC("cases/portal_frame.csv") };
    static const double angles[] = { 15.0, 200.0, 95.0 };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        for (size_t a = 0; a < 2; a++) {
            double ang = angles[(c + a) % 3];
            if (c == 5) ang = a ? -100.0 : 60.0; /* the non-Grashof's range is +-127.5 deg */
            gap32(cases[c], ang);
        }
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_compare_richardson_agrees_with_tmm_fourbar),
        cmocka_unit_test(test_compare_richardson_agrees_with_tmm_slider_crank),
        cmocka_unit_test(test_compare_richardson_agrees_with_tmm_branched),
        cmocka_unit_test(test_compare_32_elements_within_1e4_every_bundled_linkage),
        cmocka_unit_test(test_compare_graded_fourbar_converges_like_h4),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
