/* The sweep object (sweep.h) against independent single-angle solves: its
 * rows come in angle order with the frequencies that tf_solver_run gives at
 * each angle on its own; any number of threads gives the same doubles; a
 * range the crank cannot reach fails before any row; the finite element
 * rows of compare mode lie above the transfer matrix ones (consistent mass:
 * Rayleigh-Ritz upper bounds).  The solver's frequency counts step at
 * the roots it finds, and its capped buckling search is the uncapped one
 * below the cap. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "tmfreq/case.h"
#include "tmfreq/kinematics.h"
#include "tmfreq/solver.h"
#include "tmfreq/sweep.h"
#include "fem.h"
#include "oop.h"

#define NM 4
#define MAXROWS 128

/* A Grashof crank-rocker: the crank turns fully. */
static const char *fourbar =
    "material, steel, 2.06e11, 7800\n"
    "section, rod, 1.0e-4, 8.33e-10\n"
    "joint, O2, 0.0, 0.0\n"
    "joint, A, 0.05, 0.0, 0.02\n"
    "joint, B, 0.26, 0.10, 0.02\n"
    "joint, O4, 0.25, 0.0\n"
    "ground, O2, O4\n"
    "link, crank, O2, A, steel, rod, fixed, pin\n"
    "link, coupler, A, B, steel, rod\n"
    "link, rocker, B, O4, steel, rod\n"
    "drive, crank, O2\n";

/* A non-Grashof four-bar: the crank rocks between -127.5 and 127.5 deg. */
static const char *rocker =
    "material, steel, 2.06e11, 7800\n"
    "section, rod, 1.0e-4, 8.33e-10\n"
    "joint, O2, 0.0, 0.0\n"
    "joint, A, 0.0648839643321774, 0.0544441105404499, 0.02\n"
    "joint, B, 0.23324095996461, 0.149014359676322, 0.02\n"
    "joint, O4, 0.2973, 0.0\n"
    "ground, O2, O4\n"
    "link, crank, O2, A, steel, rod, fixed, pin\n"
    "link, coupler, A, B, steel, rod\n"
    "link, rocker, B, O4, steel, rod\n"
    "drive, crank, O2\n";

typedef struct {
    size_t nrow;
    size_t index[MAXROWS];
    double angle[MAXROWS];
    size_t n[MAXROWS], nfem[MAXROWS];
    double f[MAXROWS][NM], fem[MAXROWS][NM];
    unsigned char out[MAXROWS][NM]; /* TF_SWEEP_OUT: the plane flags */
} rows;

static tf_status keep_row(void *ctx, const tf_sweep_row *r, tf_diag *d)
{
    rows *rs = ctx;
    (void)d;
    if (rs->nrow >= MAXROWS || r->n > NM || r->nfem > NM) fail_msg("row %zu: too many", r->index);
    size_t k = rs->nrow++;
    rs->index[k] = r->index;
    rs->angle[k] = r->angle_deg;
    rs->n[k] = r->n;
    rs->nfem[k] = r->nfem;
    memcpy(rs->f[k], r->freq_hz, r->n * sizeof *r->freq_hz);
    if (r->fem_hz) memcpy(rs->fem[k], r->fem_hz, r->nfem * sizeof *r->fem_hz);
    if (r->out) memcpy(rs->out[k], r->out, r->n);
    return TF_OK;
}

static tf_model *read_model(const char *text)
{
    tf_model *m = NULL;
    tf_diag d = { 0, "" };
    if (tf_case_read_string(text, &m, &d) != TF_OK) fail_msg("case: %ld: %s", d.line, d.msg);
    return m;
}

/* Sweep m over from..to by step on `threads` threads into rs. */
static tf_status sweep(const tf_model *m, double from, double to, double step, size_t threads,
                       int compare, rows *rs, tf_sweep_fault *f, tf_diag *d)
{
    tf_sweep_opts o = { { TF_METHOD_TMM, NM, 0.0, 1e-10, 16 }, compare, threads, 0, 0 };
    tf_sweep *s = NULL;
    memset(rs, 0, sizeof *rs);
    assert_int_equal(tf_sweep_alloc(m, &o, &s, d), TF_OK);
    assert_int_equal(tf_sweep_set_range(s, from, to, step, d), TF_OK);
    tf_status st = tf_sweep_run(s, keep_row, rs, f, d);
    tf_sweep_free(s);
    return st;
}

static void test_sweep_rows_are_single_angle_solves_in_order(void **state)
{
    (void)state;
    tf_model *m = read_model(fourbar);
    rows *rs = malloc(sizeof *rs);
    tf_sweep_fault f;
    tf_diag d = { 0, "" };
    /* 21 angles: a chunk of 16 continued angles and the start of the next */
    assert_int_equal(sweep(m, 0.0, 100.0, 5.0, 1, 0, rs, &f, &d), TF_OK);
    assert_int_equal(rs->nrow, 21);
    tf_solver_opts so = { TF_METHOD_TMM, NM, 0.0, 1e-10, 0 };
    tf_solver *sol = tf_test_solver(m, &so);
    tf_config *c = tf_config_alloc(m);
    assert_non_null(sol);
    for (size_t i = 0; i < rs->nrow; i++) {
        assert_int_equal(rs->index[i], i);
        assert_close(rs->angle[i], 5.0 * (double)i, 0, 1e-12);
        tf_kin *k = tf_test_kin(m); /* from the reference, as a lone `freq` */
        assert_int_equal(tf_kin_at(k, 5.0L * (long double)i, c, &d), TF_OK);
        tf_kin_free(k);
        double g[NM];
        size_t n = 0, nz = 0;
        assert_int_equal(tf_solver_run(sol, c, NULL, 0, g, NM, &n, &nz, &d), TF_OK);
        assert_int_equal(rs->n[i], n);
        for (size_t j = 0; j < n; j++) assert_close(rs->f[i][j], g[j], 1e-9, 0);
    }
    tf_config_free(c);
    tf_solver_free(sol);
    free(rs);
    tf_model_free(m);
}

static void test_sweep_threads_give_identical_doubles(void **state)
{
    (void)state;
    tf_model *m = read_model(fourbar);
    rows *r1 = malloc(sizeof *r1), *r2 = malloc(sizeof *r2);
    tf_sweep_fault f;
    tf_diag d = { 0, "" };
    assert_int_equal(sweep(m, 0.0, 355.0, 5.0, 1, 0, r1, &f, &d), TF_OK);
    assert_int_equal(sweep(m, 0.0, 355.0, 5.0, 2, 0, r2, &f, &d), TF_OK);
    assert_int_equal(r1->nrow, 72);
    assert_int_equal(r2->nrow, 72);
    assert_memory_equal(r1, r2, sizeof *r1);
    free(r1);
    free(r2);
    tf_model_free(m);
}

static size_t ncalls;
static tf_status count_row(void *ctx, const tf_sweep_row *r, tf_diag *d)
{
    (void)ctx; (void)r; (void)d;
    ncalls++;
    return TF_OK;
}

static void test_sweep_unreachable_range_fails_before_any_row(void **state)
{
    (void)state;
    tf_model *m = read_model(rocker);
    tf_sweep_opts o = { { TF_METHOD_TMM, NM, 0.0, 1e-10, 16 }, 0, 2, 0, 0 };
    tf_sweep *s = NULL;
    tf_sweep_fault f;
    tf_diag d = { 0, "" };
    assert_int_equal(tf_sweep_alloc(m, &o, &s, &d), TF_OK);
    /* -100, -90, ..., 170: 130 (index 23) is the first beyond 127.5 */
    assert_int_equal(tf_sweep_set_range(s, -100.0L, 170.0L, 10.0L, &d), TF_OK);
    assert_int_equal(tf_sweep_count(s), 28);
    ncalls = 0;
    assert_int_equal(tf_sweep_run(s, count_row, NULL, &f, &d), TF_ERR_CASE);
    assert_int_equal(ncalls, 0);
    assert_int_equal(f.stage, TF_SWEEP_STAGE_KINEMATICS);
    assert_int_equal(f.index, 23);
    assert_non_null(strstr(d.msg, "cannot assemble at crank angle 130 deg"));
    /* inside the range it runs */
    assert_int_equal(tf_sweep_set_range(s, -100.0L, 120.0L, 10.0L, &d), TF_OK);
    assert_int_equal(tf_sweep_run(s, count_row, NULL, &f, &d), TF_OK);
    assert_int_equal(ncalls, 23);
    tf_sweep_free(s);
    tf_model_free(m);
}

static void test_sweep_compare_fem_above_tmm(void **state)
{
    (void)state;
    tf_model *m = read_model(fourbar);
    rows *rs = malloc(sizeof *rs);
    tf_sweep_fault f;
    tf_diag d = { 0, "" };
    assert_int_equal(sweep(m, 10.0, 50.0, 20.0, 2, 1, rs, &f, &d), TF_OK);
    assert_int_equal(rs->nrow, 3);
    for (size_t i = 0; i < rs->nrow; i++) {
        assert_int_equal(rs->nfem[i], rs->n[i]);
        for (size_t j = 0; j < rs->n[i]; j++) {
            assert_true(rs->fem[i][j] >= rs->f[i][j] * (1 - 1e-9));
            assert_close(rs->fem[i][j], rs->f[i][j], 1e-3, 0);
        }
    }
    free(rs);
    tf_model_free(m);
}

static void test_sweep_bad_ranges_are_usage_errors(void **state)
{
    (void)state;
    tf_model *m = read_model(fourbar);
    tf_sweep_opts o = { { TF_METHOD_TMM, NM, 0.0, 1e-10, 16 }, 0, 1, 0, 0 };
    tf_sweep *s = NULL;
    tf_diag d = { 0, "" };
    assert_int_equal(tf_sweep_alloc(m, &o, &s, &d), TF_OK);
    assert_int_equal(tf_sweep_set_range(s, 0.0L, 10.0L, 0.0L, &d), TF_ERR_USAGE);
    assert_true(d.msg[0] != '\0');
    assert_int_equal(tf_sweep_set_range(s, 0.0L, 10.0L, -1.0L, &d), TF_ERR_USAGE);
    assert_int_equal(tf_sweep_count(s), 0);
    /* 0, 3, 6, 9 and the end 10 */
    assert_int_equal(tf_sweep_set_range(s, 0.0L, 10.0L, 3.0L, &d), TF_OK);
    assert_int_equal(tf_sweep_count(s), 5);
    tf_sweep_free(s);
    tf_model_free(m);
}

/* Configuration of m at crank angle a (deg) into a new *c. */
static void place_at(const tf_model *m, double a, tf_config **c)
{
    tf_kin *k = NULL;
    tf_diag d = { 0, "" };
    *c = tf_config_alloc(m);
    assert_non_null(*c);
    assert_int_equal(tf_kin_alloc(m, &k, &d), TF_OK);
    assert_int_equal(tf_kin_at(k, a, *c, &d), TF_OK);
    tf_kin_free(k);
}

/* Row callback: every shape of a row with planes is of its plane's kind
 * (in plane: dz = twist = 0, the largest displacement 1; out of plane:
 * dx = dy = 0, the largest |dz| 1, or the largest twist in a torsion
 * mode); ctx counts them (size_t[2]: in, out). */
static tf_status plane_shapes_row(void *ctx, const tf_sweep_row *r, tf_diag *d)
{
    size_t *kinds = ctx, per = 4 * 3; /* 3 links */
    if (!r->shapes || !r->out) return tf_diag_set(d, TF_ERR_INTERNAL, 0, "no shapes or planes");
    for (size_t k = 0; k < r->n; k++) {
        const tf_shape_point *p = r->shapes + k * per;
        double in = 0, oop = 0, big = 0, bigt = 0;
        for (size_t i = 0; i < per; i++) {
            in += fabs(p[i].dx) + fabs(p[i].dy);
            oop += fabs(p[i].dz) + fabs(p[i].twist);
            big = fmax(big, r->out[k] ? fabs(p[i].dz) : hypot(p[i].dx, p[i].dy));
            bigt = fmax(bigt, fabs(p[i].twist));
        }
        if (r->out[k] && big < 1e-6) big = bigt; /* a torsion mode (shape.h) */
        if ((r->out[k] ? in : oop) != 0 || !(fabs(big - 1) < 1e-14))
            return tf_diag_set(d, TF_ERR_NUMERIC, 0, "mode %zu at %g deg: not a shape of its plane", k, r->angle_deg);
        kinds[r->out[k]]++;
    }
    return TF_OK;
}

/* The four-bar with 10 x 10 mm bars (out-of-plane data). */
static tf_model *square_fourbar(void)
{
    char text[1024];
    snprintf(text, sizeof text, "%srect, sq, 0.01, 0.01\n", fourbar);
    for (char *p = strstr(text, "steel, rod"); p; p = strstr(p, "steel, rod")) memcpy(p, "steel, sq ", 10);
    return read_model(text);
}

/* Both planes: each row is the lowest NM of the in-plane frequencies of
 * tf_solver_run and the out-of-plane ones of tf_oop_freqs at that angle
 * (the first angle, solved from scratch, to the last bit; the continued
 * ones to the tolerance), each flagged with its plane; the options the
 * out-of-plane problem does not take (the finite elements outside compare)
 * are usage errors; with shapes, each row's shapes are of their planes'
 * kinds. */
static void test_sweep_both_planes_are_the_single_angle_solves_merged(void **state)
{
    (void)state;
    tf_model *m = square_fourbar();
    rows *rs = malloc(sizeof *rs);
    tf_diag d = { 0, "" };
    tf_sweep_opts o = { { TF_METHOD_TMM, NM, 0.0, 1e-10, 16 }, 0, 1, 0, TF_SWEEP_IN | TF_SWEEP_OUT };
    tf_sweep *s = NULL;
    memset(rs, 0, sizeof *rs);
    assert_int_equal(tf_sweep_alloc(m, &o, &s, &d), TF_OK);
    assert_int_equal(tf_sweep_set_range(s, 0.0L, 60.0L, 20.0L, &d), TF_OK);
    assert_int_equal(tf_sweep_run(s, keep_row, rs, NULL, &d), TF_OK);
    tf_sweep_free(s);
    assert_int_equal(rs->nrow, 4);
    tf_solver_opts so = { TF_METHOD_TMM, NM, 0.0, 1e-10, 0 };
    tf_solver *sol = tf_test_solver(m, &so);
    assert_non_null(sol);
    size_t nout_total = 0;
    for (size_t i = 0; i < rs->nrow; i++) {
        tf_config *c = NULL;
        place_at(m, 20.0 * (double)i, &c);
        double g[NM], h[NM];
        size_t n = 0, nz = 0, no = 0, nzo = 0, a = 0, b = 0;
        assert_int_equal(tf_solver_run(sol, c, NULL, 0, g, NM, &n, &nz, &d), TF_OK);
        assert_int_equal(tf_oop_freqs(m, c, NM, 0.0, 1e-10, h, NM, &no, &nzo, &d), TF_OK);
        assert_int_equal(rs->n[i], NM);
        for (size_t j = 0; j < NM; j++) {
            double want = rs->out[i][j] ? h[b++] : g[a++];
            if (i == 0) assert_true(rs->f[i][j] == want);
            else assert_close(rs->f[i][j], want, 1e-9, 0);
            if (j > 0) assert_true(rs->f[i][j] >= rs->f[i][j - 1]);
        }
        /* the lowest NM: what was left of each plane is not below the last taken */
        if (a < n) assert_true(g[a] >= rs->f[i][NM - 1] * (1 - 1e-9));
        if (b < no) assert_true(h[b] >= rs->f[i][NM - 1] * (1 - 1e-9));
        nout_total += b;
        tf_config_free(c);
    }
    assert_true(nout_total > 0 && nout_total < NM * rs->nrow); /* both planes in the rows */
    tf_solver_free(sol);
    free(rs);
    tf_sweep_opts bad = o;
    bad.shape_points = 4; /* shapes of both planes, each flagged row's own kind */
    assert_int_equal(tf_sweep_alloc(m, &bad, &s, &d), TF_OK);
    assert_int_equal(tf_sweep_set_range(s, 0.0L, 90.0L, 45.0L, &d), TF_OK);
    size_t kinds[2] = { 0, 0 };
    if (tf_sweep_run(s, plane_shapes_row, kinds, NULL, &d) != TF_OK) fail_msg("shapes: %s", d.msg);
    assert_true(kinds[0] > 0 && kinds[1] > 0);
    tf_sweep_free(s);
    s = NULL;
    bad = o;
    bad.solver.method = TF_METHOD_FEM;
    assert_int_equal(tf_sweep_alloc(m, &bad, &s, &d), TF_ERR_USAGE);
    assert_null(s);
    tf_model_free(m);
}


/* compare with both planes: the transfer matrix row is that of the
 * planes merged, and each value's finite element partner is the finite
 * element value of the same plane and rank (tf_solver's FEM in plane,
 * tf_oop_fem out of plane), bit for bit; at 3000 rpm too (the
 * out-of-plane problem with the in-plane static solution's preload). */
static void test_sweep_compare_pairs_the_planes(void **state)
{
    (void)state;
    tf_model *m = square_fourbar();
    rows *rs = malloc(sizeof *rs);
    tf_diag d = { 0, "" };
    const double rpm[2] = { 0.0, 3000.0 };
    for (int sp = 0; sp < 2; sp++) {
        tf_sweep_opts o = { { TF_METHOD_TMM, NM, 0.0, 1e-10, 6 }, 1, 1, 0, TF_SWEEP_IN | TF_SWEEP_OUT };
        tf_sweep *s = NULL;
        memset(rs, 0, sizeof *rs);
        assert_int_equal(tf_sweep_alloc(m, &o, &s, &d), TF_OK);
        assert_int_equal(tf_sweep_set_speed(s, rpm[sp], &d), TF_OK);
        assert_int_equal(tf_sweep_set_range(s, 0.0L, 60.0L, 30.0L, &d), TF_OK);
        assert_int_equal(tf_sweep_run(s, keep_row, rs, NULL, &d), TF_OK);
        tf_sweep_free(s);
        assert_int_equal(rs->nrow, 3);
        tf_solver_opts sf = { TF_METHOD_FEM, NM, 0.0, 1e-10, 6 }, st = { TF_METHOD_TMM, NM, 0.0, 1e-10, 6 };
        tf_solver *fem = tf_test_solver(m, &sf), *tmm = tf_test_solver(m, &st);
        assert_int_equal(tf_solver_set_speed(fem, rpm[sp], &d), TF_OK);
        assert_int_equal(tf_solver_set_speed(tmm, rpm[sp], &d), TF_OK);
        size_t nout_total = 0;
        for (size_t i = 0; i < rs->nrow; i++) {
            tf_config *c = NULL;
            place_at(m, 30.0 * (double)i, &c);
            double g[NM], h[NM], np[9];
            size_t n = 0, nz = 0, no = 0, a = 0, b = 0;
            double ro;
            assert_int_equal(tf_solver_run(fem, c, NULL, 0, g, NM, &n, &nz, &d), TF_OK);
            assert_int_equal(tf_solver_preload(tmm, c, np, &d), TF_OK);
            assert_int_equal(tf_oop_fem(m, c, 6, NM, 0.0, sp ? np : NULL, h, NM, &no, &ro, &d), TF_OK);
            assert_int_equal(rs->n[i], NM);
            assert_int_equal(rs->nfem[i], NM);
            for (size_t j = 0; j < NM; j++) {
                assert_true(rs->fem[i][j] == (rs->out[i][j] ? h[b++] : g[a++]));
                assert_true(rs->fem[i][j] > rs->f[i][j] && rs->fem[i][j] < rs->f[i][j] * (1 + 1e-3));
            }
            nout_total += b;
            tf_config_free(c);
        }
        assert_true(nout_total > 0 && nout_total < NM * rs->nrow);
        tf_solver_free(fem);
        tf_solver_free(tmm);
    }
    free(rs);
    tf_model_free(m);
}

/* The Wittrick-Williams counts of tf_solver_count against the roots the
 * root search finds (an independent use of the count: Brent's method on
 * the determinant): none below the lowest root, i below the midpoint of
 * roots i and i + 1, and the count steps at each root; with and without
 * the speed's preload; the lowest frequency it solves is the run's. */
static void test_solver_counts_step_at_the_roots(void **state)
{
    (void)state;
    tf_model *m = read_model(fourbar);
    tf_config *c = NULL;
    place_at(m, 30.0, &c);
    tf_solver_opts so = { TF_METHOD_TMM, NM, 0.0, 1e-12, 16 };
    tf_solver *s = NULL;
    tf_diag d = { 0, "" };
    assert_int_equal(tf_solver_alloc(m, &so, &s, &d), TF_OK);
    const double rpm[2] = { 0.0, 3000.0 };
    double f1[2];
    for (int r = 0; r < 2; r++) {
        double f[NM], w[2 * NM + 1], lowest = 0;
        size_t n = 0, nz = 0, cnt[2 * NM + 1];
        assert_int_equal(tf_solver_set_speed(s, rpm[r], &d), TF_OK);
        assert_int_equal(tf_solver_run(s, c, NULL, 0, f, NM, &n, &nz, &d), TF_OK);
        assert_int_equal(n, NM);
        w[0] = 0.5 * f[0];
        for (size_t i = 0; i < NM; i++) {
            w[2 * i + 1] = f[i] * (1 - 1e-9);
            w[2 * i + 2] = i + 1 < NM ? 0.5 * (f[i] + f[i + 1]) : f[i] * (1 + 1e-9);
        }
        assert_int_equal(tf_solver_count(s, c, w, 2 * NM + 1, cnt, &lowest, &nz, &d), TF_OK);
        assert_int_equal(nz, 0);
        assert_int_equal(cnt[0], 0);
        for (size_t i = 0; i < NM; i++) {
            assert_int_equal(cnt[2 * i + 1], i);
            assert_int_equal(cnt[2 * i + 2], i + 1);
        }
        assert_true(fabs(lowest - f[0]) <= 1e-10 * f[0]);
        f1[r] = f[0];
    }
    assert_true(fabs(f1[1] - f1[0]) > 1e-5 * f1[0]); /* the preload acts */
    double bad = -1.0;
    size_t cnt1, nz1;
    assert_int_equal(tf_solver_count(s, c, &bad, 1, &cnt1, NULL, &nz1, &d), TF_ERR_USAGE);
    tf_solver_free(s);
    tf_config_free(c);
    tf_model_free(m);
}

/* tf_solver_buckling_below: the speed of the uncapped search, bit for bit,
 * when it is below the cap; not found when the cap is below it. */
static void test_solver_buckling_below_a_cap(void **state)
{
    (void)state;
    tf_model *m = read_model(fourbar);
    tf_config *c = NULL;
    place_at(m, 0.0, &c);
    tf_solver_opts so = { TF_METHOD_TMM, 1, 0.0, 1e-10, 16 };
    tf_solver *s = NULL;
    tf_diag d = { 0, "" };
    assert_int_equal(tf_solver_alloc(m, &so, &s, &d), TF_OK);
    double r0 = 0, r1 = 0, r2 = 0;
    int f0 = 0, f1 = 0, f2 = 1;
    assert_int_equal(tf_solver_buckling_rpm(s, c, 1e-12, &r0, &f0, &d), TF_OK);
    assert_true(f0 && r0 > 1e4 && r0 < 1e6);
    assert_int_equal(tf_solver_buckling_below(s, c, 1e-12, 1.5 * r0, &r1, &f1, &d), TF_OK);
    assert_true(f1);
    assert_true(r1 == r0);
    assert_int_equal(tf_solver_buckling_below(s, c, 1e-12, 0.9 * r0, &r2, &f2, &d), TF_OK);
    assert_false(f2);
    tf_solver_free(s);
    tf_config_free(c);
    tf_model_free(m);
}

/* The finite element size and work counted over both planes: the square
 * four-bar with a tilt at every joint has 9 in-plane joint unknowns (A and
 * B: translations and two pin rotations each; O4's pin) and 14 out of the
 * plane (A and B: w and a rotation pair per pin end; a pair to the frame
 * at O2 and at O4), then 3 per interior node in each plane: the counts of
 * tf_fem_unknowns, the sizes of the systems that tf_fem_solve_plane
 * solves.  With 256 elements per link (2304 and 2309 unknowns, each
 * eigenproblem about 1.6e8 operations by tf_fem_cost) a compare of 451
 * angles is within TF_LIMIT_FEM_WORK (1e11) in the plane alone (at most
 * 614 angles) and out of it alone (611), refused up front over both (the
 * sum of the two: 307 angles at most, for the 4 modes asked here). */
static void test_sweep_fem_work_counts_both_planes(void **state)
{
    (void)state;
    char text[2048];
    snprintf(text, sizeof text, "%srect, sq, 0.01, 0.01\ntilt, O2, 1e3\ntilt, A, 1e3\ntilt, B, 1e3\ntilt, O4, 1e3\n",
             fourbar);
    for (char *p = strstr(text, "steel, rod"); p; p = strstr(p, "steel, rod")) memcpy(p, "steel, sq ", 10);
    tf_model *m = read_model(text);
    tf_diag d;
    size_t ni = 0, no = 0;
    assert_int_equal(tf_fem_unknowns(m, 32, 0, &ni, &d), TF_OK);
    assert_int_equal(tf_fem_unknowns(m, 32, 1, &no, &d), TF_OK);
    assert_int_equal(ni, 9 + 9 * 31);
    assert_int_equal(no, 14 + 9 * 31);
    tf_kin *k = NULL;
    tf_config *c = tf_config_alloc(m);
    assert_non_null(c);
    assert_int_equal(tf_kin_alloc(m, &k, &d), TF_OK);
    assert_int_equal(tf_kin_at(k, 30.0L, c, &d), TF_OK);
    for (int plane = 0; plane < 2; plane++) {
        tf_fem_opts fo = { 2, 2, 0.0, 0, 0, NULL };
        tf_fem_result r;
        size_t n = 0;
        assert_int_equal(tf_fem_solve_plane(m, c, &fo, plane, &r, &d), TF_OK);
        assert_int_equal(tf_fem_unknowns(m, 2, plane, &n, &d), TF_OK);
        assert_int_equal(r.ndof, n);
        assert_int_equal(n, plane ? 14 + 9 : 9 + 9);
        tf_fem_result_clear(&r);
    }
    tf_kin_free(k);
    tf_config_free(c);
    static const unsigned planes[3] = { TF_SWEEP_IN, TF_SWEEP_OUT, TF_SWEEP_IN | TF_SWEEP_OUT };
    for (int i = 0; i < 3; i++) {
        tf_sweep_opts o = { { TF_METHOD_TMM, NM, 0.0, 1e-10, 256 }, 1, 1, 0, planes[i] };
        tf_sweep *s = NULL;
        tf_sweep_fault f;
        assert_int_equal(tf_sweep_alloc(m, &o, &s, &d), TF_OK);
        assert_int_equal(tf_sweep_set_range(s, 0.0L, 225.0L, 0.5L, &d), TF_OK);
        tf_status st = tf_sweep_check(s, &f, &d);
        if (i < 2) {
            assert_int_equal(st, TF_OK);
        } else {
            assert_int_equal(st, TF_ERR_USAGE);
            if (!strstr(d.msg, "2304 unknowns in the plane and 2309 out of it") ||
                !strstr(d.msg, "ask at most 307 angles"))
                fail_msg("%s", d.msg);
        }
        tf_sweep_free(s);
    }
    tf_model_free(m);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sweep_rows_are_single_angle_solves_in_order),
        cmocka_unit_test(test_sweep_threads_give_identical_doubles),
        cmocka_unit_test(test_sweep_unreachable_range_fails_before_any_row),
        cmocka_unit_test(test_sweep_compare_fem_above_tmm),
        cmocka_unit_test(test_sweep_bad_ranges_are_usage_errors),
        cmocka_unit_test(test_sweep_both_planes_are_the_single_angle_solves_merged),
        cmocka_unit_test(test_sweep_compare_pairs_the_planes),
        cmocka_unit_test(test_solver_counts_step_at_the_roots),
        cmocka_unit_test(test_solver_buckling_below_a_cap),
        cmocka_unit_test(test_sweep_fem_work_counts_both_planes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
