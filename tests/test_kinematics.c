/* Unit tests of the position analysis (src/kinematics.c), of the
 * configuration's closure check (src/config.c) and of the rigid-motion
 * count (src/rigid.c).
 * Run from the repository root: the bundled cases are read from cases/. */
#include "testutil.h"

#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "tmfreq/case.h"
#include "tmfreq/kinematics.h"
#include "linalg.h"
#include "rigid.h"
#include "tmfreq/model.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* ---- helpers ------------------------------------------------------------- */

static tf_model *load(const char *path)
{
    tf_model *m = NULL;
    tf_diag d = {0, ""};
    tf_status st = tf_case_read_path(path, &m, &d);
    if (st != TF_OK) fail_msg("%s:%ld: %s", path, d.line, d.msg);
    return m;
}

static tf_model *parse(const char *text)
{
    tf_model *m = NULL;
    tf_diag d = {0, ""};
    tf_status st = tf_case_read_string(text, &m, &d);
    if (st != TF_OK) fail_msg("<string>:%ld: %s", d.line, d.msg);
    return m;
}

static size_t J(const tf_model *m, const char *name)
{
    size_t j = tf_model_find_joint(m, name);
    if (j == TF_NONE) fail_msg("no joint %s", name);
    return j;
}

/* Every link's phi is the direction from its end A to its end B. */
static void assert_phi_consistent(const tf_model *m, const tf_config *c)
{
    size_t l;
    for (l = 0; l < m->nlink; ++l) {
        size_t a = m->link[l].joint[0], b = m->link[l].joint[1];
        double phi = atan2(c->y[b] - c->y[a], c->x[b] - c->x[a]);
        assert_close(remainder(c->phi[l] - phi, 2 * PI), 0.0, 0.0, 1e-12);
        assert_close(c->len[l], tf_model_link_length(m, l), 1e-15, 0.0);
    }
}

/* Rocker angle of a four-bar O2 = (0,0), O4 = (d,0) by Freudenstein's
 * equation (Freudenstein 1955): K1 cos t4 - K2 cos t2 + K3 = cos(t2 - t4),
 * K1 = d/a, K2 = d/c, K3 = (a^2 - b^2 + c^2 + d^2)/(2 a c); with
 * P = K1 - cos t2, Q = -sin t2, R = K2 cos t2 - K3:
 * t4 = atan2(Q, P) + sigma acos(R / hypot(P, Q)), sigma = +-1 the branch. */
static double freudenstein_t4(double a, double b, double c, double d, double t2, int sigma)
{
    double K1 = d / a, K2 = d / c, K3 = (a * a - b * b + c * c + d * d) / (2 * a * c);
    double P = K1 - cos(t2), Q = -sin(t2), R = K2 * cos(t2) - K3;
    return atan2(Q, P) + sigma * acos(R / hypot(P, Q));
}

/* ---- four-bar against Freudenstein --------------------------------------- */

static void test_kin_fourbar_matches_freudenstein_on_one_branch(void **state)
{
    tf_model *m = load("cases/fourbar.csv");
    tf_kin *k = tf_test_kin(m);
    tf_config *c = tf_config_alloc(m);
    tf_diag d;
    size_t O2 = J(m, "O2"), A = J(m, "A"), B = J(m, "B"), O4 = J(m, "O4");
    double a, b, cc, dd, t4ref;
    int sigma = 0, s;
    static const double angles[] = {0.0, 17.3, 63.0, 90.0, 141.7, 180.0, 205.5, 271.0, 333.3, -48.2, 359.0};
    size_t i;
    (void)state;
    assert_non_null(k);
    assert_non_null(c);
    a = hypot(m->joint[A].x - m->joint[O2].x, m->joint[A].y - m->joint[O2].y);
    b = hypot(m->joint[B].x - m->joint[A].x, m->joint[B].y - m->joint[A].y);
    cc = hypot(m->joint[B].x - m->joint[O4].x, m->joint[B].y - m->joint[O4].y);
    dd = m->joint[O4].x - m->joint[O2].x;
    /* which branch is the reference on */
    t4ref = atan2(m->joint[B].y, m->joint[B].x - dd);
    for (s = -1; s <= 1; s += 2)
        if (fabs(remainder(freudenstein_t4(a, b, cc, dd, 0.0, s) - t4ref, 2 * PI)) < 1e-12) sigma = s;
    assert_int_not_equal(sigma, 0);
    assert_close(tf_kin_reference_angle(k), 0.0, 0.0, 1e-12);
    assert_int_equal(tf_kin_mobility(k), 1);
    assert_true(tf_kin_angle_determines(k));

    for (i = 0; i < sizeof angles / sizeof angles[0]; ++i) {
        double t2 = angles[i] * DEG, t4 = freudenstein_t4(a, b, cc, dd, t2, sigma);
        assert_int_equal(tf_kin_at(k, angles[i], c, &d), TF_OK);
        assert_close(c->crank_deg, angles[i], 0.0, 1e-12);
        assert_close(c->x[A], a * cos(t2), 0.0, 1e-13);
        assert_close(c->y[A], a * sin(t2), 0.0, 1e-13);
        assert_close(c->x[B], dd + cc * cos(t4), 0.0, 1e-12);
        assert_close(c->y[B], cc * sin(t4), 0.0, 1e-12);
        assert_close(c->x[O4], dd, 0.0, 0.0);
        assert_true(tf_config_residual(m, c) < 1e-13);
        assert_phi_consistent(m, c);
    }
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

/* ---- near a dead centre: the case's digits beyond a double count ---------- */

/* 1e-6 rad from a limit position the crank angle and the lengths fix the
 * configuration only to (their rounding / 1e-3: the smallest singular value
 * of the scaled position Jacobian there is about 1e-3): solved in double
 * from doubles, B of this four-bar is 1.4e-15 m off.  The kinematics read
 * the case's numbers to long double and polish the double solution with
 * long double residuals: the error is then LDBL_EPSILON (1.1e-19) * 1e3 *
 * the link length (0.3 m), about 3e-17 m, plus the rounding of the result
 * to double (<= 1.4e-17 m here).  Allowed: 1e-16 m.  The references are
 * exact to 25 digits (mpmath closed forms, scripts/refs/kin_refs.py). */
static void assert_near(double got, long double want)
{
    if (!(fabsl((long double)got - want) <= 1e-16L))
        fail_msg("%.17g, exact %.21Lg: %.3g m off (allowed 1e-16 m)", got, want,
                 (double)fabsl((long double)got - want));
    if (getenv("TF_TEST_VERBOSE"))
        fprintf(stderr, "near limit: %.3g m off\n", (double)fabsl((long double)got - want));
}

static void test_kin_near_a_limit_uses_every_digit_of_the_case(void **state)
{
    static const char fourbar[] =
        "material, steel, 2.06e11, 7800\n"
        "section, rod, 1.0e-4, 8.33e-10\n"
        "joint, O2, 0.0, 0.0\n"
        "joint, A, 0.06488396433217744, 0.05444411054044988\n"
        "joint, B, 0.23324095996461033, 0.1490143596763223\n"
        "joint, O4, 0.2973, 0.0\n"
        "ground, O2, O4\n"
        "link, crank, O2, A, steel, rod\n"
        "link, coupler, A, B, steel, rod\n"
        "link, rocker, B, O4, steel, rod\n"
        "drive, crank, O2\n";
    static const char slider[] =
        "material, steel, 2.06e11, 7800\n"
        "section, rod, 1.0e-4, 8.33e-10\n"
        "joint, O, 0, 0\n"
        "joint, A, 0.09396926207859083840541093, 0.03420201433256687330440996\n"
        "joint, C, 0.1428226683625711528879697, 0.1438074188272921902958687\n"
        "ground, O\n"
        "slider, C, 30.1\n"
        "link, crank, O, A, steel, rod\n"
        "link, coupler, A, C, steel, rod\n"
        "drive, crank, O\n";
    tf_model *m;
    tf_kin *k;
    tf_config *c;
    tf_diag d;
    (void)state;

    TF_SKIP_UNLESS_WIDE_LONG_DOUBLE();
    m = parse(fourbar);
    k = tf_test_kin(m);
    c = tf_config_alloc(m);
    assert_true(k && c);
    assert_int_equal(tf_kin_at(k, 127.52560053998027303L, c, &d), TF_OK);
    assert_near(c->x[J(m, "A")], -0.05159211244259221012306408L);
    assert_near(c->y[J(m, "A")], 0.06717398256550613365683369L);
    assert_near(c->x[J(m, "B")], 0.1380441264584106144445216L);
    assert_near(c->y[J(m, "B")], 0.03076372445763509878741813L);
    /* a step of a sweep gets there the same */
    assert_int_equal(tf_kin_at(k, 120.0L, c, &d), TF_OK);
    assert_int_equal(tf_kin_step(k, 127.52560053998027303L, c, &d), TF_OK);
    assert_near(c->x[J(m, "B")], 0.1380441264584106144445216L);
    assert_near(c->y[J(m, "B")], 0.03076372445763509878741813L);
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);

    /* an offset slider-crank 1e-6 rad inside its limit (-12.1308286 deg),
     * guide at 30.1 deg (not a double either) */
    m = parse(slider);
    k = tf_test_kin(m);
    c = tf_config_alloc(m);
    assert_true(k && c);
    assert_int_equal(tf_kin_at(k, -12.13077132369997811708451L, c, &d), TF_OK);
    assert_near(c->x[J(m, "A")], 0.09776705178139140631345942L);
    assert_near(c->y[J(m, "A")], -0.02101436618065678052745394L);
    assert_near(c->x[J(m, "C")], 0.03770113080677311624398547L);
    assert_near(c->y[J(m, "C")], 0.08287059489394203248482883L);
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

/* ---- change points: a parallelogram keeps its branch ---------------------- */

/* A parallelogram four-bar (crank = rocker = 0.1 m, coupler = ground = 0.3 m)
 * has change points at crank angles 0 and 180 deg: all links collinear, where
 * the parallelogram and the antiparallelogram branches cross and the
 * Jacobian is singular.  Stepping through them, by 1 deg and landing on
 * them, over two turns, B - A must stay (0.3, 0) (the parallelogram) up to
 * the position's uncertainty at the change point itself (Newton converges
 * linearly there: about sqrt(1e-16) = 1e-8, measured 6e-9); assembled
 * crossed (antiparallelogram), it must stay crossed: B on the circle
 * intersection that is not A + (0.3, 0), in closed form. */
static void test_kin_parallelogram_keeps_its_branch_through_change_points(void **state)
{
    static const char para[] =
        "material, steel, 2.06e11, 7800\n"
        "section, rod, 1.0e-4, 8.33e-10\n"
        "joint, O2, 0.0, 0.0\n"
        "joint, A, 0.07071067811865475, 0.07071067811865475\n"
        "joint, B, %s\n"
        "joint, O4, 0.3, 0.0\n"
        "ground, O2, O4\n"
        "link, crank, O2, A, steel, rod\n"
        "link, coupler, A, B, steel, rod\n"
        "link, rocker, O4, B, steel, rod\n"
        "drive, crank, O2\n";
    /* B of the parallelogram, and of the antiparallelogram at 45 deg */
    static const char *Bs[2] = { "0.37071067811865475, 0.07071067811865475",
                                 "0.3186034560926086, -0.09825432011576075" };
    char text[1024];
    int crossed, deg;
    (void)state;
    for (crossed = 0; crossed < 2; ++crossed) {
        tf_model *m;
        tf_kin *k;
        tf_config *c;
        tf_diag d;
        size_t A, B;
        snprintf(text, sizeof text, para, Bs[crossed]);
        m = parse(text);
        k = tf_test_kin(m);
        c = tf_config_alloc(m);
        assert_true(k && c);
        assert_true(tf_kin_angle_determines(k));
        A = J(m, "A");
        B = J(m, "B");
        for (deg = 0; deg <= 720; ++deg) {
            double t = deg * DEG, ax = 0.1 * cos(t), ay = 0.1 * sin(t), bx, by;
            assert_int_equal(deg == 0 ? tf_kin_at(k, 0.0L, c, &d) : tf_kin_step(k, (long double)deg, c, &d),
                             TF_OK);
            if (!crossed) {
                bx = ax + 0.3;
                by = ay;
            } else {
                /* circle(A, 0.3) and circle(O4, 0.1): the point other than A + (0.3, 0) */
                double ex = 0.3 - ax, ey = -ay, e = hypot(ex, ey), ux = ex / e, uy = ey / e;
                double x = (0.09 - 0.01 + e * e) / (2 * e), h = sqrt(fmax(0.09 - x * x, 0.0));
                double b1x = ax + x * ux - h * uy, b1y = ay + x * uy + h * ux;
                double b2x = ax + x * ux + h * uy, b2y = ay + x * uy - h * ux;
                int first = hypot(b1x - ax - 0.3, b1y - ay) > hypot(b2x - ax - 0.3, b2y - ay);
                bx = first ? b1x : b2x;
                by = first ? b1y : b2y;
            }
            if (!(hypot(c->x[B] - bx, c->y[B] - by) < 1e-7))
                fail_msg("%s at %d deg: B = (%.12g, %.12g), want (%.12g, %.12g)",
                         crossed ? "antiparallelogram" : "parallelogram", deg, c->x[B], c->y[B], bx, by);
            assert_close(c->x[A], ax, 0.0, 1e-13);
        }
        tf_config_free(c);
        tf_kin_free(k);
        tf_model_free(m);
    }
}

/* ---- slider-crank closed form -------------------------------------------- */

static void test_kin_slider_crank_matches_closed_form(void **state)
{
    tf_model *m = load("cases/slider_crank.csv");
    tf_kin *k = tf_test_kin(m);
    tf_config *c = tf_config_alloc(m);
    tf_diag d;
    size_t A = J(m, "A"), B = J(m, "B");
    double r = hypot(m->joint[A].x, m->joint[A].y);
    double l = hypot(m->joint[B].x - m->joint[A].x, m->joint[B].y - m->joint[A].y);
    double t;
    (void)state;
    assert_non_null(k);
    assert_close(tf_kin_reference_angle(k), 35.0, 1e-13, 0.0);
    assert_int_equal(tf_kin_at(k, 0.0, c, &d), TF_OK);
    for (t = 0.0; t <= 720.0; t += 7.5) {
        double tr = t * DEG;
        assert_int_equal(tf_kin_step(k, t, c, &d), TF_OK);
        /* x_B = r cos t + sqrt(l^2 - r^2 sin^2 t), y_B = 0 */
        assert_close(c->x[B], r * cos(tr) + sqrt(l * l - r * r * sin(tr) * sin(tr)), 0.0, 1e-13);
        assert_close(c->y[B], 0.0, 0.0, 1e-13);
        assert_close(c->x[A], r * cos(tr), 0.0, 1e-13);
        assert_close(c->y[A], r * sin(tr), 0.0, 1e-13);
    }
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

/* ---- closure of every bundled linkage over a 1-degree sweep --------------- */

static void sweep_residual(const char *path, double from, double to)
{
    tf_model *m = load(path);
    tf_kin *k = tf_test_kin(m);
    tf_config *c = tf_config_alloc(m);
    tf_diag d;
    double t, worst = 0.0;
    assert_non_null(k);
    assert_true(tf_kin_angle_determines(k));
    if (tf_kin_at(k, from, c, &d) != TF_OK) fail_msg("%s at %g: %s", path, from, d.msg);
    for (t = from; t <= to + 1e-9; t += 1.0) {
        double r;
        if (tf_kin_step(k, t, c, &d) != TF_OK) fail_msg("%s step %g: %s", path, t, d.msg);
        r = tf_config_residual(m, c);
        if (r > worst) worst = r;
    }
    if (!(worst < 1e-12)) fail_msg("%s: closure residual %g", path, worst);
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

static void test_kin_every_bundled_linkage_closes_over_a_full_sweep(void **state)
{
    static const char *full[] = {"cases/fourbar.csv", "cases/slider_crank.csv", "cases/fourbar_arm.csv",
                                 "cases/watt_sixbar.csv", "cases/stephenson_sixbar.csv"};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof full / sizeof full[0]; ++i) sweep_residual(full[i], 0.0, 360.0);
    sweep_residual("cases/nongrashof_fourbar.csv", -127.0, 127.0);
}

/* The sweep record of every bundled linkage is reachable. */
static void test_kin_bundled_sweep_records_are_reachable(void **state)
{
    static const char *cases[] = {"cases/fourbar.csv", "cases/slider_crank.csv", "cases/fourbar_arm.csv",
                                  "cases/watt_sixbar.csv", "cases/stephenson_sixbar.csv",
                                  "cases/nongrashof_fourbar.csv"};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        tf_model *m = load(cases[i]);
        tf_kin *k = tf_test_kin(m);
        tf_diag d;
        double t;
        assert_true(m->has_sweep);
        assert_int_equal(tf_kin_at(k, m->sweep_from, NULL, &d), TF_OK);
        for (t = m->sweep_from + m->sweep_step; t <= m->sweep_to + 1e-9; t += m->sweep_step)
            if (tf_kin_step(k, t, NULL, &d) != TF_OK) fail_msg("%s at %g: %s", cases[i], t, d.msg);
        tf_kin_free(k);
        tf_model_free(m);
    }
}

/* Structures: the reference configuration closes and is returned for any angle. */
static void test_kin_structures_stay_in_their_reference_configuration(void **state)
{
    static const char *cases[] = {"cases/beam_pinned_pinned.csv", "cases/beam_clamped_clamped.csv",
                                  "cases/beam_cantilever.csv", "cases/beam_cantilever_tipmass.csv",
                                  "cases/portal_frame.csv", "cases/star_cantilevers.csv"};
    size_t i, j;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        tf_model *m = load(cases[i]);
        tf_kin *k = tf_test_kin(m);
        tf_config *c = tf_config_alloc(m);
        tf_diag d;
        size_t nz = 99;
        assert_non_null(k);
        assert_false(m->drive.present);
        assert_int_equal(tf_kin_mobility(k), 0);
        assert_false(tf_kin_angle_determines(k));
        assert_int_equal(tf_kin_at(k, 37.5, c, &d), TF_OK);
        for (j = 0; j < m->njoint; ++j) {
            assert_close(c->x[j], m->joint[j].x, 0.0, 0.0);
            assert_close(c->y[j], m->joint[j].y, 0.0, 0.0);
        }
        assert_true(tf_config_residual(m, c) < 1e-15);
        assert_phi_consistent(m, c);
        assert_int_equal(tf_rigid_zero_modes(m, c, 1e-9, &nz, &d), TF_OK);
        assert_int_equal(nz, 0);
        tf_config_free(c);
        tf_kin_free(k);
        tf_model_free(m);
    }
}

/* ---- non-Grashof limits --------------------------------------------------- */

/* Limit of the input angle where coupler and rocker align:
 * |O4 - A|^2 = a^2 + d^2 - 2 a d cos t = (b + c)^2 (law of cosines). */
static double nongrashof_limit_deg(const tf_model *m)
{
    size_t O2 = J(m, "O2"), A = J(m, "A"), B = J(m, "B"), O4 = J(m, "O4");
    double a = hypot(m->joint[A].x - m->joint[O2].x, m->joint[A].y - m->joint[O2].y);
    double b = hypot(m->joint[B].x - m->joint[A].x, m->joint[B].y - m->joint[A].y);
    double c = hypot(m->joint[B].x - m->joint[O4].x, m->joint[B].y - m->joint[O4].y);
    double d = hypot(m->joint[O4].x - m->joint[O2].x, m->joint[O4].y - m->joint[O2].y);
    return acos((a * a + d * d - (b + c) * (b + c)) / (2 * a * d)) / DEG;
}

static void test_kin_nongrashof_limits_match_law_of_cosines(void **state)
{
    tf_model *m = load("cases/nongrashof_fourbar.csv");
    tf_kin *k = tf_test_kin(m);
    tf_diag d;
    int full = 1;
    double lo = 0, hi = 0, lim = nongrashof_limit_deg(m);
    (void)state;
    assert_close(lim, 127.5256578, 0.0, 1e-6);
    assert_int_equal(tf_kin_range(k, &full, &lo, &hi, &d), TF_OK);
    assert_int_equal(full, 0);
    assert_close(hi, lim, 0.0, 1e-6);
    assert_close(lo, -lim, 0.0, 1e-6);
    assert_true(lo <= tf_kin_reference_angle(k) && tf_kin_reference_angle(k) <= hi);
    /* asking twice gives the same (cached) answer */
    assert_int_equal(tf_kin_range(k, &full, &lo, &hi, &d), TF_OK);
    assert_close(hi, lim, 0.0, 1e-6);
    tf_kin_free(k);
    tf_model_free(m);
}

static void test_kin_beyond_the_range_is_a_case_error_naming_it(void **state)
{
    tf_model *m = load("cases/nongrashof_fourbar.csv");
    tf_kin *k = tf_test_kin(m);
    tf_config *c = tf_config_alloc(m);
    tf_diag d = {0, ""};
    char lo[32], hi[32];
    double lim = nongrashof_limit_deg(m);
    size_t B = J(m, "B");
    double xb, yb;
    (void)state;
    snprintf(lo, sizeof lo, "%.4f", -lim);
    snprintf(hi, sizeof hi, "%.4f", lim);
    assert_int_equal(tf_kin_at(k, 170.0, c, &d), TF_ERR_CASE);
    assert_non_null(strstr(d.msg, "cannot assemble at crank angle 170 deg"));
    assert_non_null(strstr(d.msg, lo));
    assert_non_null(strstr(d.msg, hi));
    /* a failed request leaves the current configuration alone */
    assert_int_equal(tf_kin_at(k, 120.0, c, &d), TF_OK);
    xb = c->x[B];
    yb = c->y[B];
    d.msg[0] = '\0';
    assert_int_equal(tf_kin_step(k, 130.0, c, &d), TF_ERR_CASE);
    assert_non_null(strstr(d.msg, "cannot assemble at crank angle 130 deg"));
    assert_non_null(strstr(d.msg, hi));
    assert_int_equal(tf_kin_step(k, 120.0, c, &d), TF_OK);
    assert_close(c->x[B], xb, 0.0, 1e-13);
    assert_close(c->y[B], yb, 0.0, 1e-13);
    /* up to the limit and back: same branch */
    assert_int_equal(tf_kin_step(k, lim - 1e-5, c, &d), TF_OK);
    assert_true(tf_config_residual(m, c) < 1e-12);
    assert_int_equal(tf_kin_step(k, 120.0, c, &d), TF_OK);
    assert_close(c->x[B], xb, 0.0, 1e-11);
    assert_close(c->y[B], yb, 0.0, 1e-11);
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

/* The non-Grashof four-bar with its reference near the upper limit (120 deg):
 * -100 deg is 140 deg away counter-clockwise through the limit, so it is
 * reached the other (clockwise, 220 deg) way. */
static void test_kin_turns_the_other_way_when_the_short_way_is_blocked(void **state)
{
    const double a = 0.0847, b = 0.1931, cl = 0.1622, dl = 0.2973, t = 120.0 * DEG;
    double ax = a * cos(t), ay = a * sin(t), ex, ey, dd, p, h, bx, by, lim;
    char text[1024];
    tf_model *m;
    tf_kin *k;
    tf_config *c;
    tf_diag d;
    size_t A, B;
    (void)state;
    /* B: circle (A, b) meets circle (O4, c), on the left of A -> O4 */
    ex = dl - ax;
    ey = -ay;
    dd = hypot(ex, ey);
    p = (b * b - cl * cl + dd * dd) / (2 * dd);
    h = sqrt(b * b - p * p);
    bx = ax + (p * ex - h * ey) / dd;
    by = ay + (p * ey + h * ex) / dd;
    snprintf(text, sizeof text,
             "material, steel, 2.06e11, 7800\nsection, rod, 1e-4, 8.33e-10\n"
             "joint, O2, 0, 0\njoint, A, %.17g, %.17g\njoint, B, %.17g, %.17g\njoint, O4, %.17g, 0\n"
             "ground, O2, O4\nlink, crank, O2, A, steel, rod, fixed, pin\n"
             "link, coupler, A, B, steel, rod\nlink, rocker, B, O4, steel, rod\ndrive, crank, O2\n",
             ax, ay, bx, by, dl);
    m = parse(text);
    k = tf_test_kin(m);
    c = tf_config_alloc(m);
    A = J(m, "A");
    B = J(m, "B");
    lim = nongrashof_limit_deg(m);
    assert_int_equal(tf_kin_at(k, -100.0, c, &d), TF_OK);
    assert_close(c->crank_deg, -100.0, 0.0, 1e-12);
    assert_close(c->x[A], a * cos(-100.0 * DEG), 0.0, 1e-13);
    assert_close(c->y[A], a * sin(-100.0 * DEG), 0.0, 1e-13);
    assert_true(tf_config_residual(m, c) < 1e-12);
    /* it came the long way without crossing a limit: same branch, so B is on
     * the left of A -> O4 as in the reference */
    assert_true((dl - c->x[A]) * (c->y[B] - c->y[A]) - (-c->y[A]) * (c->x[B] - c->x[A]) > 0);
    {
        int full;
        double lo, hi;
        assert_int_equal(tf_kin_range(k, &full, &lo, &hi, &d), TF_OK);
        assert_close(hi, lim, 0.0, 1e-6);
        assert_close(lo, -lim, 0.0, 1e-6);
    }
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

/* ---- branch kept over full turns ------------------------------------------ */

static void full_turn_returns(const char *path)
{
    tf_model *m = load(path);
    tf_kin *k = tf_test_kin(m);
    tf_config *c0 = tf_config_alloc(m), *c = tf_config_alloc(m);
    tf_diag d;
    double t;
    size_t j;
    int full = 0;
    double lo, hi;
    assert_int_equal(tf_kin_range(k, &full, &lo, &hi, &d), TF_OK);
    assert_int_equal(full, 1);
    assert_int_equal(tf_kin_at(k, 0.0, c0, &d), TF_OK);
    for (t = 5.0; t <= 720.0; t += 5.0) assert_int_equal(tf_kin_step(k, t, c, &d), TF_OK);
    assert_close(c->crank_deg, 720.0, 0.0, 0.0);
    for (j = 0; j < m->njoint; ++j) {
        assert_close(c->x[j], c0->x[j], 0.0, 1e-12);
        assert_close(c->y[j], c0->y[j], 0.0, 1e-12);
    }
    /* backwards too */
    for (t = 705.0; t >= -360.0; t -= 15.0) assert_int_equal(tf_kin_step(k, t, c, &d), TF_OK);
    for (j = 0; j < m->njoint; ++j) {
        assert_close(c->x[j], c0->x[j], 0.0, 1e-12);
        assert_close(c->y[j], c0->y[j], 0.0, 1e-12);
    }
    /* tf_kin_at from the reference agrees with the sweep */
    assert_int_equal(tf_kin_at(k, 0.0, c, &d), TF_OK);
    for (j = 0; j < m->njoint; ++j) {
        assert_close(c->x[j], c0->x[j], 0.0, 1e-12);
        assert_close(c->y[j], c0->y[j], 0.0, 1e-12);
    }
    tf_config_free(c0);
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

static void test_kin_branch_is_kept_through_full_turns(void **state)
{
    (void)state;
    full_turn_returns("cases/fourbar.csv");
    full_turn_returns("cases/fourbar_arm.csv");
    full_turn_returns("cases/slider_crank.csv");
    full_turn_returns("cases/watt_sixbar.csv");
    full_turn_returns("cases/stephenson_sixbar.csv");
}

/* In a crank-rocker the rocker reverses (its dead centres: crank and coupler
 * aligned) while the crank-driven Jacobian stays regular.  Steps straddling
 * those positions stay on the reference branch: B never crosses the line
 * A-O4 (that would be the other assembly). */
static void test_kin_crank_rocker_passes_its_rocker_dead_centres(void **state)
{
    tf_model *m = load("cases/fourbar.csv");
    tf_kin *k = tf_test_kin(m);
    tf_config *c = tf_config_alloc(m);
    tf_diag d;
    size_t A = J(m, "A"), B = J(m, "B"), O4 = J(m, "O4");
    double t, a, b, dd, tdc[2];
    int i;
    (void)state;
    a = hypot(m->joint[A].x, m->joint[A].y);
    b = hypot(m->joint[B].x - m->joint[A].x, m->joint[B].y - m->joint[A].y);
    dd = m->joint[O4].x;
    /* extended dead centre: |O4 B| = c at |O2 B| = a + b; folded: b - a */
    {
        size_t Bj = B;
        double cr = hypot(m->joint[Bj].x - dd, m->joint[Bj].y);
        double s1 = a + b, s2 = b - a;
        /* angle of O2->B at the dead centres (B above the ground line) */
        tdc[0] = acos((s1 * s1 + dd * dd - cr * cr) / (2 * s1 * dd)) / DEG;
        tdc[1] = 180.0 + acos((s2 * s2 + dd * dd - cr * cr) / (2 * s2 * dd)) / DEG;
    }
    for (i = 0; i < 2; ++i) {
        /* straddle the dead centre with a single large request */
        assert_int_equal(tf_kin_at(k, tdc[i] - 3.0, c, &d), TF_OK);
        assert_int_equal(tf_kin_step(k, tdc[i] + 3.0, c, &d), TF_OK);
        assert_true(tf_config_residual(m, c) < 1e-12);
        /* exactly at it */
        assert_int_equal(tf_kin_at(k, tdc[i], c, &d), TF_OK);
        assert_close(hypot(c->x[B], c->y[B]), i == 0 ? a + b : b - a, 0.0, 1e-12);
    }
    for (t = 0.0; t <= 360.0; t += 0.5) {
        double cross;
        assert_int_equal(tf_kin_step(k, t, c, &d), TF_OK);
        cross = (dd - c->x[A]) * (c->y[B] - c->y[A]) - (0.0 - c->y[A]) * (c->x[B] - c->x[A]);
        assert_true(cross > 0);
    }
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

/* ---- redundant constraints, mobility -------------------------------------- */

static const char FOURBAR_NODRIVE[] =
    "material, steel, 2.06e11, 7800\nsection, rod, 1e-4, 8.33e-10\n"
    "joint, O2, 0, 0\njoint, A, 0.05, 0\njoint, B, 0.26, 0.10\njoint, O4, 0.25, 0\n"
    "ground, O2, O4\nlink, crank, O2, A, steel, rod\nlink, coupler, A, B, steel, rod\n"
    "link, rocker, B, O4, steel, rod\n";

static void test_kin_welded_triangle_solves(void **state)
{
    /* a four-bar whose coupler is a triangle A-B-E welded at all three
     * corners: six constraints for three degrees of freedom of the body */
    tf_model *m = parse("material, steel, 2.06e11, 7800\nsection, rod, 1e-4, 8.33e-10\n"
                        "joint, O2, 0, 0\njoint, A, 0.0437, 0.0213\njoint, B, 0.2519, 0.1071\n"
                        "joint, E, 0.1204, 0.1622\njoint, O4, 0.2462, 0\nground, O2, O4\n"
                        "link, crank, O2, A, steel, rod, fixed, pin\n"
                        "link, ab, A, B, steel, rod, fixed, fixed\n"
                        "link, be, B, E, steel, rod, fixed, fixed\n"
                        "link, ea, E, A, steel, rod, fixed, fixed\n"
                        "link, rocker, B, O4, steel, rod\ndrive, crank, O2\n");
    tf_kin *k = tf_test_kin(m);
    tf_config *c = tf_config_alloc(m);
    tf_diag d;
    double t;
    size_t nz = 9;
    (void)state;
    assert_int_equal(tf_kin_mobility(k), 1);
    assert_true(tf_kin_angle_determines(k));
    for (t = 0.0; t <= 360.0; t += 10.0) {
        assert_int_equal(tf_kin_at(k, t, c, &d), TF_OK);
        assert_true(tf_config_residual(m, c) < 1e-12);
    }
    assert_int_equal(tf_rigid_zero_modes(m, c, 1e-9, &nz, &d), TF_OK);
    assert_int_equal(nz, 0);
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

static void test_kin_mobility_counts(void **state)
{
    tf_model *m;
    tf_kin *k;
    tf_diag d;
    (void)state;
    /* four-bar without drive: one */
    m = parse(FOURBAR_NODRIVE);
    k = tf_test_kin(m);
    assert_int_equal(tf_kin_mobility(k), 1);
    assert_false(tf_kin_angle_determines(k));
    tf_kin_free(k);
    tf_model_free(m);
    /* the bundled linkages: one, and the crank determines the configuration */
    {
        static const char *cases[] = {"cases/fourbar.csv", "cases/slider_crank.csv", "cases/fourbar_arm.csv",
                                      "cases/watt_sixbar.csv", "cases/stephenson_sixbar.csv",
                                      "cases/nongrashof_fourbar.csv"};
        size_t i;
        for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
            m = load(cases[i]);
            k = tf_test_kin(m);
            assert_int_equal(tf_kin_mobility(k), 1);
            assert_true(tf_kin_angle_determines(k));
            tf_kin_free(k);
            tf_model_free(m);
        }
    }
    /* a structure: zero */
    m = load("cases/portal_frame.csv");
    k = tf_test_kin(m);
    assert_int_equal(tf_kin_mobility(k), 0);
    tf_kin_free(k);
    tf_model_free(m);
    (void)d;
}

/* A cantilever of n welded 0.1 m links along x from the ground joint W0
 * (clamped), then `tail` (more records), in one case text (free it). */
static char *welded_chain(size_t n, const char *tail)
{
    size_t cap = 200 + 120 * n + strlen(tail), o = 0;
    char *t = malloc(cap);
    assert_non_null(t);
    o += (size_t)snprintf(t + o, cap - o, "material, steel, 2.06e11, 7800\nsection, bar, 1e-4, 8.33e-10\n");
    for (size_t i = 0; i <= n; i++) o += (size_t)snprintf(t + o, cap - o, "joint, W%zu, %g, 0\n", i, 0.1 * (double)i);
    o += (size_t)snprintf(t + o, cap - o, "ground, W0\n");
    for (size_t i = 0; i < n; i++)
        o += (size_t)snprintf(t + o, cap - o, "link, w%zu, W%zu, W%zu, steel, bar, fixed, fixed\n", i, i, i + 1);
    snprintf(t + o, cap - o, "%s", tail);
    return t;
}

/* The mobility of a structure, and its zero-frequency modes, are those of
 * its links not held to the ground
 * through welded links (the others are clamped: their joints keep their
 * positions and leave the position analysis): closed forms of pinned
 * pendulums, a four-bar and a free body, on and off a welded frame of 300
 * links (more than the 200 links the position analysis takes: the frame
 * does not count). */
static void test_kin_structure_mobility_is_that_of_its_moving_part(void **state)
{
    (void)state;
    static const struct {
        size_t n;
        const char *tail;
        size_t mobility;
    } c[] = {
        /* the welded cantilever alone */
        { 300, "", 0 },
        /* a double pendulum pinned at the tip: two rotations */
        { 300, "joint, P1, 30.05, -0.08\njoint, P2, 30.1, -0.2\n"
               "link, p1, W300, P1, steel, bar\nlink, p2, P1, P2, steel, bar\n", 2 },
        /* a four-bar whose ground link is the frame between W100 and W103 */
        { 300, "joint, A, 10.02, 0.1\njoint, B, 10.25, 0.14\n"
               "link, a, W100, A, steel, bar\nlink, b, A, B, steel, bar\nlink, c, B, W103, steel, bar\n", 1 },
        /* a welded L of two links, on no ground: a free body */
        { 1, "joint, F0, 1, 1\njoint, F1, 1.2, 1\njoint, F2, 1.2, 1.3\n"
             "link, f1, F0, F1, steel, bar, fixed, fixed\nlink, f2, F1, F2, steel, bar, fixed, fixed\n", 3 },
        /* a pivot: the fixed ends at a ground joint turn together on a hinge */
        { 1, "joint, Q0, 0, 1\njoint, Q1, 0.2, 1\njoint, Q2, 0.2, 1.3\npivot, Q0\nground, Q0\n"
             "link, q1, Q0, Q1, steel, bar, fixed, fixed\nlink, q2, Q1, Q2, steel, bar, fixed, fixed\n", 1 },
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        char *t = welded_chain(c[i].n, c[i].tail);
        tf_model *m = parse(t);
        free(t);
        tf_kin *k = tf_test_kin(m);
        if (tf_kin_mobility(k) != c[i].mobility)
            fail_msg("case %zu: mobility %zu, expected %zu", i, tf_kin_mobility(k), c[i].mobility);
        /* the zero-frequency modes are those rigid motions (the pendulums'
         * pinned ends turn with their links), none and no SVD for the
         * welded structure */
        tf_config *cf = tf_config_alloc(m);
        tf_diag d = { 0, "" };
        size_t nz = 99;
        assert_non_null(cf);
        assert_int_equal(tf_kin_at(k, 0.0L, cf, &d), TF_OK);
        assert_int_equal(tf_rigid_zero_modes(m, cf, 1e-9, &nz, &d), TF_OK);
        assert_int_equal(nz, c[i].mobility);
        assert_int_equal(tf_rigid_none(m), c[i].mobility == 0);
        tf_config_free(cf);
        tf_kin_free(k);
        tf_model_free(m);
    }
    /* what tf_rigid_none skips: the SVD of a welded chain's rigid-motion
     * constraints has full rank */
    {
        char *t = welded_chain(30, "");
        tf_model *m = parse(t);
        free(t);
        tf_kin *k = tf_test_kin(m);
        tf_config *cf = tf_config_alloc(m);
        tf_diag d = { 0, "" };
        size_t nr = 0, nc = 0;
        assert_non_null(cf);
        assert_int_equal(tf_kin_at(k, 0.0L, cf, &d), TF_OK);
        assert_int_equal(tf_rigid_matrix(m, cf, NULL, 0, &nr, &nc, &d), TF_OK);
        assert_int_equal(nc, 90);
        double *A = malloc(nr * nc * sizeof *A), *sv = malloc(nc * sizeof *sv);
        assert_non_null(A);
        assert_non_null(sv);
        assert_int_equal(tf_rigid_matrix(m, cf, A, nr * nc, &nr, &nc, &d), TF_OK);
        assert_int_equal(tf_la_svals(nr, nc, A, nr, sv), TF_OK);
        assert_int_equal(tf_rigid_rank(sv, nc, 1e-9), nc);
        assert_true(tf_rigid_none(m));
        free(A);
        free(sv);
        tf_config_free(cf);
        tf_kin_free(k);
        tf_model_free(m);
    }
    /* 201 pinned links hanging from the frame move: beyond the limit */
    char tail[201 * 96], *p = tail;
    for (size_t i = 1; i <= 201; i++)
        p += sprintf(p, "joint, H%zu, %g, -0.5\nlink, h%zu, %s%zu, H%zu, steel, bar\n", i, 0.1 * (double)i, i,
                     "W", i, i);
    char *t = welded_chain(300, tail);
    tf_model *m = NULL;
    tf_diag d = { 0, "" };
    assert_int_equal(tf_case_read_string(t, &m, &d), TF_ERR_CASE);
    assert_non_null(strstr(d.msg, "link 'h201': the case has more than 200 links not held to the ground"));
    free(t);
}

static void test_kin_fivebar_has_mobility_two_and_only_its_reference(void **state)
{
    tf_model *m = parse("material, steel, 2.06e11, 7800\nsection, rod, 1e-4, 8.33e-10\n"
                        "joint, O1, 0, 0\njoint, A, 0.043, 0.061\njoint, B, 0.151, 0.173\n"
                        "joint, C, 0.262, 0.088\njoint, O5, 0.297, 0\nground, O1, O5\n"
                        "link, crank, O1, A, steel, rod, fixed, pin\nlink, l2, A, B, steel, rod\n"
                        "link, l3, B, C, steel, rod\nlink, l4, C, O5, steel, rod\n"
                        "drive, crank, O1\n");
    tf_kin *k = tf_test_kin(m);
    tf_config *c = tf_config_alloc(m);
    tf_diag d = {0, ""};
    double ref;
    size_t nz = 0;
    (void)state;
    assert_int_equal(tf_kin_mobility(k), 2);
    assert_false(tf_kin_angle_determines(k));
    ref = tf_kin_reference_angle(k);
    assert_close(ref, atan2(0.061, 0.043) / DEG, 1e-14, 0.0);
    assert_int_equal(tf_kin_at(k, ref, c, &d), TF_OK);
    assert_close(c->x[J(m, "B")], 0.151, 0.0, 0.0);
    assert_int_equal(tf_kin_at(k, ref + 360.0, c, &d), TF_OK);
    assert_int_equal(tf_kin_at(k, ref + 10.0, c, &d), TF_ERR_CASE);
    assert_non_null(strstr(d.msg, "the crank angle does not determine the configuration (mobility 2)"));
    assert_int_equal(tf_kin_step(k, ref + 1.0, c, &d), TF_ERR_CASE);
    /* with the crank clamped one rigid motion is left */
    tf_config_reference(m, c);
    assert_int_equal(tf_rigid_zero_modes(m, c, 1e-9, &nz, &d), TF_OK);
    assert_int_equal(nz, 1);
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

/* ---- zero-frequency modes -------------------------------------------------- */

static size_t zero_modes_of(const char *text_or_path, int is_path)
{
    tf_model *m = is_path ? load(text_or_path) : parse(text_or_path);
    tf_config *c = tf_config_alloc(m);
    tf_diag d;
    size_t nz = 99;
    tf_config_reference(m, c);
    if (tf_rigid_zero_modes(m, c, 1e-9, &nz, &d) != TF_OK) fail_msg("zero modes: %s", d.msg);
    tf_config_free(c);
    tf_model_free(m);
    return nz;
}

static void test_kin_zero_mode_counts(void **state)
{
    char text[1024];
    (void)state;
    /* four-bar with a rigid drive: none */
    assert_int_equal(zero_modes_of("cases/fourbar.csv", 1), 0);
    assert_int_equal(zero_modes_of("cases/slider_crank.csv", 1), 0);
    assert_int_equal(zero_modes_of("cases/watt_sixbar.csv", 1), 0);
    assert_int_equal(zero_modes_of("cases/stephenson_sixbar.csv", 1), 0);
    assert_int_equal(zero_modes_of("cases/fourbar_arm.csv", 1), 0);
    /* all ends pinned and no drive: the mechanism's own motion */
    assert_int_equal(zero_modes_of(FOURBAR_NODRIVE, 0), 1);
    /* the same with a drive spring: held */
    snprintf(text, sizeof text, "%sdrive, crank, O2, 150\n", FOURBAR_NODRIVE);
    assert_int_equal(zero_modes_of(text, 0), 0);
    /* ... and with a zero drive stiffness: not held */
    snprintf(text, sizeof text, "%sdrive, crank, O2, 0\n", FOURBAR_NODRIVE);
    assert_int_equal(zero_modes_of(text, 0), 1);
    /* a support spring on the coupler pin holds the mechanism */
    snprintf(text, sizeof text, "%sspring, B, 0, 2.5e4\n", FOURBAR_NODRIVE);
    assert_int_equal(zero_modes_of(text, 0), 0);
    /* free-free beam: three rigid motions of the plane */
    assert_int_equal(zero_modes_of("material, steel, 2.06e11, 7800\nsection, rod, 1e-4, 8.33e-10\n"
                                   "joint, A, 0.1, 0.2\njoint, B, 0.613, 0.347\n"
                                   "link, beam, A, B, steel, rod\n", 0), 3);
    /* free-free L-frame (welded corner): still three */
    assert_int_equal(zero_modes_of("material, steel, 2.06e11, 7800\nsection, rod, 1e-4, 8.33e-10\n"
                                   "joint, A, 0, 0\njoint, B, 0.4, 0\njoint, C, 0.4, 0.3\n"
                                   "link, a, A, B, steel, rod, pin, fixed\n"
                                   "link, b, B, C, steel, rod, fixed, pin\n", 0), 3);
    /* ... pinned corner instead: four (the hinge) */
    assert_int_equal(zero_modes_of("material, steel, 2.06e11, 7800\nsection, rod, 1e-4, 8.33e-10\n"
                                   "joint, A, 0, 0\njoint, B, 0.4, 0\njoint, C, 0.4, 0.3\n"
                                   "link, a, A, B, steel, rod\nlink, b, B, C, steel, rod\n", 0), 4);
    /* pinned-pinned beam with both ends ground: none */
    assert_int_equal(zero_modes_of("cases/beam_pinned_pinned.csv", 1), 0);
    /* a beam pinned at one ground end, free at the other: it swings */
    assert_int_equal(zero_modes_of("material, steel, 2.06e11, 7800\nsection, rod, 1e-4, 8.33e-10\n"
                                   "joint, A, 0, 0\njoint, B, 0.5, 0.1\nground, A\n"
                                   "link, beam, A, B, steel, rod\n", 0), 1);
    /* the same on a slider along the beam: the slider is blocked only across */
    assert_int_equal(zero_modes_of("material, steel, 2.06e11, 7800\nsection, rod, 1e-4, 8.33e-10\n"
                                   "joint, A, 0, 0\njoint, B, 0.5, 0\nground, A\nslider, B, 0\n"
                                   "link, beam, A, B, steel, rod\n", 0), 0);
    assert_int_equal(zero_modes_of("material, steel, 2.06e11, 7800\nsection, rod, 1e-4, 8.33e-10\n"
                                   "joint, A, 0, 0\njoint, B, 0.5, 0\njoint, C, 0.5, 0.2\nground, A\n"
                                   "slider, C, 0\nlink, beam, A, B, steel, rod\n"
                                   "link, arm, B, C, steel, rod\n", 0), 1);
    /* a slider on a vertical guide swings the beam about A; a support spring
     * across the guide (x) does not hold it, one along it (y) does */
    assert_int_equal(zero_modes_of("material, steel, 2.06e11, 7800\nsection, rod, 1e-4, 8.33e-10\n"
                                   "joint, A, 0, 0\njoint, B, 0.5, 0\nground, A\nslider, B, 90\n"
                                   "link, beam, A, B, steel, rod\nspring, B, 3e4, 0\n", 0), 1);
    assert_int_equal(zero_modes_of("material, steel, 2.06e11, 7800\nsection, rod, 1e-4, 8.33e-10\n"
                                   "joint, A, 0, 0\njoint, B, 0.5, 0\nground, A\nslider, B, 90\n"
                                   "link, beam, A, B, steel, rod\nspring, B, 0, 3e4\n", 0), 0);
    /* structures */
    assert_int_equal(zero_modes_of("cases/portal_frame.csv", 1), 0);
    assert_int_equal(zero_modes_of("cases/beam_cantilever.csv", 1), 0);
}

/* A four-bar with no drive is a structure: any angle gives the reference. */
static void test_kin_no_drive_ignores_the_angle(void **state)
{
    tf_model *m = parse(FOURBAR_NODRIVE);
    tf_kin *k = tf_test_kin(m);
    tf_config *c = tf_config_alloc(m);
    tf_diag d;
    int full = 1;
    double lo = 1, hi = 1;
    (void)state;
    assert_close(tf_kin_reference_angle(k), 0.0, 0.0, 0.0);
    assert_int_equal(tf_kin_at(k, 77.0, c, &d), TF_OK);
    assert_close(c->x[J(m, "B")], 0.26, 0.0, 0.0);
    assert_close(c->crank_deg, 0.0, 0.0, 0.0);
    assert_int_equal(tf_kin_step(k, 99.0, c, &d), TF_OK);
    assert_close(c->y[J(m, "B")], 0.10, 0.0, 0.0);
    assert_int_equal(tf_kin_range(k, &full, &lo, &hi, &d), TF_OK);
    assert_int_equal(full, 0);
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

/* Welded angles are kept: the arm of fourbar_arm turns with the coupler. */
static void test_kin_welded_arm_turns_with_the_coupler(void **state)
{
    tf_model *m = load("cases/fourbar_arm.csv");
    tf_kin *k = tf_test_kin(m);
    tf_config *c = tf_config_alloc(m);
    tf_diag d;
    size_t cp = tf_model_find_link(m, "coupler"), arm = tf_model_find_link(m, "arm");
    double t, ref;
    (void)state;
    tf_config_reference(m, c);
    ref = c->phi[arm] - c->phi[cp];
    for (t = 0.0; t < 360.0; t += 30.0) {
        assert_int_equal(tf_kin_at(k, t, c, &d), TF_OK);
        assert_close(remainder(c->phi[arm] - c->phi[cp] - ref, 2 * PI), 0.0, 0.0, 1e-13);
    }
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

/* The residual sees a broken configuration. */
static void test_kin_residual_detects_violations(void **state)
{
    tf_model *m = load("cases/fourbar_arm.csv");
    tf_config *c = tf_config_alloc(m);
    size_t C = J(m, "C"), B = J(m, "B");
    (void)state;
    tf_config_reference(m, c);
    assert_true(tf_config_residual(m, c) < 1e-15);
    assert_close(c->crank_deg, 0.0, 0.0, 1e-15);
    /* move the arm tip along a circle about B: length kept, welded angle broken by 0.01 rad */
    {
        double dx = c->x[C] - c->x[B], dy = c->y[C] - c->y[B];
        c->x[C] = c->x[B] + dx * cos(0.01) - dy * sin(0.01);
        c->y[C] = c->y[B] + dx * sin(0.01) + dy * cos(0.01);
    }
    assert_close(tf_config_residual(m, c), 0.01, 1e-9, 0.0);
    tf_config_reference(m, c);
    c->crank_deg = 1.0; /* the crank is not at the angle the config claims */
    assert_close(tf_config_residual(m, c), 1.0 * DEG, 1e-9, 0.0);
    tf_config_free(c);
    tf_model_free(m);
}

static void test_kin_bad_arguments(void **state)
{
    tf_model *m = load("cases/fourbar.csv");
    tf_kin *k = tf_test_kin(m);
    tf_config *c = tf_config_alloc(m);
    tf_diag d;
    size_t nz;
    (void)state;
    { tf_kin *kn = NULL; assert_int_equal(tf_kin_alloc(NULL, &kn, NULL), TF_ERR_INTERNAL); assert_null(kn); }
    assert_null(tf_config_alloc(NULL));
    tf_kin_free(NULL);
    tf_config_free(NULL);
    assert_int_equal(tf_kin_at(k, NAN, c, &d), TF_ERR_INTERNAL);
    assert_int_equal(tf_kin_step(NULL, 1.0, c, &d), TF_ERR_INTERNAL);
    assert_int_equal(tf_rigid_zero_modes(m, c, 0.0, &nz, &d), TF_ERR_INTERNAL);
    assert_int_equal(tf_rigid_zero_modes(m, NULL, 1e-9, &nz, &d), TF_ERR_INTERNAL);
    assert_int_equal(tf_kin_mobility(NULL), 0);
    tf_config_free(c);
    tf_kin_free(k);
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kin_fourbar_matches_freudenstein_on_one_branch),
        cmocka_unit_test(test_kin_slider_crank_matches_closed_form),
        cmocka_unit_test(test_kin_near_a_limit_uses_every_digit_of_the_case),
        cmocka_unit_test(test_kin_parallelogram_keeps_its_branch_through_change_points),
        cmocka_unit_test(test_kin_every_bundled_linkage_closes_over_a_full_sweep),
        cmocka_unit_test(test_kin_bundled_sweep_records_are_reachable),
        cmocka_unit_test(test_kin_structures_stay_in_their_reference_configuration),
        cmocka_unit_test(test_kin_nongrashof_limits_match_law_of_cosines),
        cmocka_unit_test(test_kin_beyond_the_range_is_a_case_error_naming_it),
        cmocka_unit_test(test_kin_turns_the_other_way_when_the_short_way_is_blocked),
        cmocka_unit_test(test_kin_branch_is_kept_through_full_turns),
        cmocka_unit_test(test_kin_crank_rocker_passes_its_rocker_dead_centres),
        cmocka_unit_test(test_kin_welded_triangle_solves),
        cmocka_unit_test(test_kin_mobility_counts),
        cmocka_unit_test(test_kin_fivebar_has_mobility_two_and_only_its_reference),
        cmocka_unit_test(test_kin_structure_mobility_is_that_of_its_moving_part),
        cmocka_unit_test(test_kin_zero_mode_counts),
        cmocka_unit_test(test_kin_no_drive_ignores_the_angle),
        cmocka_unit_test(test_kin_welded_arm_turns_with_the_coupler),
        cmocka_unit_test(test_kin_residual_detects_violations),
        cmocka_unit_test(test_kin_bad_arguments),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests(tests, NULL, NULL);
}
