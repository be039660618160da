/* Mode shapes: a pinned-pinned beam's shapes are its sine modes; transfer
 * matrix and finite element shapes of the bundled linkages agree (MAC); the
 * shapes of all the roots of a run are those of each mode alone. */
#include "testutil.h"
#include "const.h"

#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>

#include "tmfreq/case.h"
#include "tmfreq/critical.h"
#include "tmfreq/kinematics.h"
#include "tmfreq/shape.h"
#include "tmfreq/solver.h"

#define NPTS 41

static void shape_of(const tf_model *m, const tf_config *c, tf_method meth, size_t nel, size_t mode,
                     tf_shape_point *pts, double *f)
{
    tf_solver_opts o = { meth, mode, 0.0, 1e-12, nel };
    tf_solver *s = tf_test_solver(m, &o);
    assert_non_null(s);
    tf_diag d;
    tf_status st = tf_solver_shape(s, c, mode, NPTS, pts, f, &d);
    if (st != TF_OK) fail_msg("shape %zu: %s", mode, d.msg);
    tf_solver_free(s);
}

static void test_shape_pinned_pinned_beam_modes_are_sines(void **state)
{
    (void)state;
    tf_model *m = tf_test_read_path(TF_SRC("cases/beam_pinned_pinned.csv"));
    tf_config *c = tf_config_alloc(m);
    tf_config_reference(m, c);
    tf_shape_point pts[NPTS];
    for (size_t k = 1; k <= 5; k++) {
        double f;
        shape_of(m, c, TF_METHOD_TMM, 0, k, pts, &f);
        double L = c->len[0];
        /* transverse displacement, normalised to a peak of 1 (sign free) */
        double sg = 0, best = 0;
        for (size_t i = 0; i < NPTS; i++) {
            double ref = sin((double)k * TF_PI * pts[i].s / L);
            double wt = -sin(c->phi[0]) * pts[i].dx + cos(c->phi[0]) * pts[i].dy;
            if (fabs(ref) > best) {
                best = fabs(ref);
                sg = (wt * ref > 0) ? 1 : -1;
            }
        }
        for (size_t i = 0; i < NPTS; i++) {
            double ref = sin((double)k * TF_PI * pts[i].s / L);
            double wt = -sin(c->phi[0]) * pts[i].dx + cos(c->phi[0]) * pts[i].dy;
            assert_close(sg * wt, ref, 0, 1e-9);
            /* no axial component in a bending mode */
            double ax = cos(c->phi[0]) * pts[i].dx + sin(c->phi[0]) * pts[i].dy;
            assert_close(ax, 0, 0, 1e-9);
        }
    }
    tf_config_free(c);
    tf_model_free(m);
}

static void check_mac(const char *path, double angle)
{
    tf_model *m = tf_test_read_path(path);
    tf_config *c = tf_config_alloc(m);
    tf_kin *k = tf_test_kin(m);
    tf_diag d;
    if (m->drive.present) {
        if (tf_kin_at(k, angle, c, &d) != TF_OK) fail_msg("%s: %s", path, d.msg);
    } else {
        tf_config_reference(m, c);
    }
    size_t n = m->nlink * NPTS;
    tf_shape_point *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    for (size_t mode = 1; mode <= 6; mode++) {
        double fa, fb;
        shape_of(m, c, TF_METHOD_TMM, 0, mode, a, &fa);
        shape_of(m, c, TF_METHOD_FEM, 32, mode, b, &fb);
        assert_close(fb, fa, 1e-4, 0);
        double mac = tf_shape_mac(a, b, n);
        if (!(mac > 0.999)) fail_msg("%s mode %zu: MAC %.6f", path, mode, mac);
    }
    free(a);
    free(b);
    tf_kin_free(k);
    tf_config_free(c);
    tf_model_free(m);
}

static void test_shape_tmm_and_fem_agree_fourbar(void **state) { (void)state; check_mac(TF_SRC("cases/fourbar.csv"), 37.0); }
static void test_shape_tmm_and_fem_agree_slider_crank(void **state) { (void)state; check_mac(TF_SRC("cases/slider_crank.csv"), 123.0); }
static void test_shape_tmm_and_fem_agree_branched(void **state) { (void)state; check_mac(TF_SRC("cases/fourbar_arm.csv"), 250.0); }
static void test_shape_tmm_and_fem_agree_watt_sixbar(void **state) { (void)state; check_mac(TF_SRC("cases/watt_sixbar.csv"), 200.0); }
static void test_shape_tmm_and_fem_agree_portal_frame(void **state) { (void)state; check_mac(TF_SRC("cases/portal_frame.csv"), 0.0); }
/* tf_solver_shapes: the shapes of every root of one run are the shapes
 * tf_solver_shape finds for each mode on its own (same points, same
 * normalisation), for both methods; none before a run. */
static void shapes_of_run(tf_method meth, size_t nel)
{
    tf_model *m = tf_test_read_path(TF_SRC("cases/fourbar.csv"));
    tf_config *c = tf_config_alloc(m);
    tf_kin *k = tf_test_kin(m);
    tf_diag d;
    if (tf_kin_at(k, 37.0, c, &d) != TF_OK) fail_msg("%s", d.msg);
    tf_solver_opts o = { meth, 6, 0.0, 1e-12, nel };
    tf_solver *s = tf_test_solver(m, &o);
    size_t per = m->nlink * NPTS;
    tf_shape_point *all = malloc(6 * per * sizeof *all), *one = malloc(per * sizeof *one);
    assert_int_equal(tf_solver_shapes(s, c, NPTS, all, &d), TF_ERR_USAGE);
    double f[6];
    size_t n = 0, nz = 0;
    assert_int_equal(tf_solver_run(s, c, NULL, 0, f, 6, &n, &nz, &d), TF_OK);
    assert_int_equal(n, 6);
    if (tf_solver_shapes(s, c, NPTS, all, &d) != TF_OK) fail_msg("shapes: %s", d.msg);
    for (size_t mode = 1; mode <= 6; mode++) {
        double fm;
        shape_of(m, c, meth, nel, mode, one, &fm);
        assert_close(fm, f[mode - 1], 1e-9, 0);
        const tf_shape_point *a = all + (mode - 1) * per;
        for (size_t i = 0; i < per; i++) {
            assert_int_equal(a[i].link, one[i].link);
            assert_close(a[i].dx, one[i].dx, 0, 1e-7);
            assert_close(a[i].dy, one[i].dy, 0, 1e-7);
        }
        for (size_t j = 1; j < mode; j++) /* distinct modes: distinct shapes */
            if (!(tf_shape_mac(a, all + (j - 1) * per, per) < 0.9)) fail_msg("modes %zu and %zu alike", j, mode);
    }
    free(all);
    free(one);
    tf_solver_free(s);
    tf_kin_free(k);
    tf_config_free(c);
    tf_model_free(m);
}

static void test_shapes_of_a_run_tmm(void **state) { (void)state; shapes_of_run(TF_METHOD_TMM, 0); }
static void test_shapes_of_a_run_fem(void **state) { (void)state; shapes_of_run(TF_METHOD_FEM, 16); }

/* Near its limit the non-Grashof four-bar's condensed joint system has an
 * exactly zero last pivot at the converged root (124, 125 and 127 deg):
 * the shape must still come out (a zero pivot is regularised). */
static void test_shape_exactly_singular_pivot_at_the_root(void **state)
{
    (void)state;
    check_mac(TF_SRC("cases/nongrashof_fourbar.csv"), 124.0);
    check_mac(TF_SRC("cases/nongrashof_fourbar.csv"), 125.0);
    check_mac(TF_SRC("cases/nongrashof_fourbar.csv"), 127.0);
}

static void test_critical_bands_are_the_frequency_ranges_over_harmonics(void **state)
{
    (void)state;
    const double fmin[2] = { 100.0, 250.0 }, fmax[2] = { 120.0, 400.0 };
    tf_band b[6];
    size_t n = tf_critical_bands(2, fmin, fmax, 3, 5000.0, 20000.0, b);
    /* mode 1: k=1 [6000, 7200]; k=2 [3000, 3600] out; k=3 out.
     * mode 2: k=1 [15000, 24000] -> [15000, 20000]; k=2 [7500, 12000]; k=3 [5000, 8000]. */
    assert_int_equal(n, 4);
    assert_int_equal(b[0].mode, 1);
    assert_int_equal(b[0].harmonic, 1);
    assert_close(b[0].rpm_low, 6000.0, 1e-15, 0);
    assert_close(b[0].rpm_high, 7200.0, 1e-15, 0);
    assert_close(b[1].rpm_high, 20000.0, 1e-15, 0);
    assert_int_equal(b[2].harmonic, 2);
    assert_close(b[2].rpm_low, 7500.0, 1e-15, 0);
    assert_int_equal(b[3].harmonic, 3);
    assert_close(b[3].rpm_low, 5000.0, 1e-15, 0);
    assert_close(b[3].rpm_high, 8000.0, 1e-15, 0);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shape_pinned_pinned_beam_modes_are_sines),
        cmocka_unit_test(test_shape_tmm_and_fem_agree_fourbar),
        cmocka_unit_test(test_shape_tmm_and_fem_agree_slider_crank),
        cmocka_unit_test(test_shape_tmm_and_fem_agree_branched),
        cmocka_unit_test(test_shape_tmm_and_fem_agree_watt_sixbar),
        cmocka_unit_test(test_shape_tmm_and_fem_agree_portal_frame),
        cmocka_unit_test(test_shape_exactly_singular_pivot_at_the_root),
        cmocka_unit_test(test_shapes_of_a_run_tmm),
        cmocka_unit_test(test_shapes_of_a_run_fem),
        cmocka_unit_test(test_critical_bands_are_the_frequency_ranges_over_harmonics),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
