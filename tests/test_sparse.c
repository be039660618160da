/* Sparse symmetric indefinite factorisation (src/sparse.c, MUMPS) against
 * matrices of known inertia and determinant and against the dense LAPACK
 * factorisation; the transfer matrix engine's sparse and dense joint
 * systems against each other on random linkages (counts, signs and
 * frequencies) and against closed forms. */
#include "testutil.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "roots.h"
#include "sparse.h"
#include "tmm.h"
#include "tmfreq/case.h"
#include "tmfreq/kinematics.h"
#include "tmfreq/limits.h"

/* ---- a small deterministic generator (splitmix64) ---------------------- */
static uint64_t rng_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}
/* uniform in [0, 1) */
static double urand(uint64_t *s) { return (double)(rng_next(s) >> 11) * 0x1.0p-53; }
static double urange(uint64_t *s, double a, double b) { return a + (b - a) * urand(s); }

/* The lower triangle of the dense n x n A (column-major) as triplets. */
static size_t to_triplets(size_t n, const double *A, int *ir, int *jc, double *v)
{
    size_t k = 0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = j; i < n; i++)
            if (A[i + j * n] != 0) {
                ir[k] = (int)i + 1;
                jc[k] = (int)j + 1;
                v[k++] = A[i + j * n];
            }
    return k;
}

/* A = Q diag(lam) Q^T, Q a product of three random Householder
 * reflections: its inertia and determinant are those of diag(lam). */
static void make_spectral(size_t n, const double *lam, uint64_t *s, double *A)
{
    memset(A, 0, n * n * sizeof *A);
    for (size_t i = 0; i < n; i++) A[i + i * n] = lam[i];
    double *u = malloc(n * sizeof *u), *y = malloc(n * sizeof *y);
    assert_non_null(u);
    assert_non_null(y);
    for (int r = 0; r < 3; r++) {
        double nn = 0;
        for (size_t i = 0; i < n; i++) {
            u[i] = urange(s, -1, 1);
            nn += u[i] * u[i];
        }
        for (size_t i = 0; i < n; i++) u[i] /= sqrt(nn);
        /* A <- H A H, H = I - 2 u u^T: y = A u, c = u^T y,
         * A - 2 u y^T - 2 y u^T + 4 c u u^T */
        double c = 0;
        for (size_t i = 0; i < n; i++) {
            y[i] = 0;
            for (size_t j = 0; j < n; j++) y[i] += A[i + j * n] * u[j];
            c += u[i] * y[i];
        }
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                A[i + j * n] += -2 * u[i] * y[j] - 2 * y[i] * u[j] + 4 * c * u[i] * u[j];
    }
    free(u);
    free(y);
}

/* Dense and sparse factorisations of symmetric matrices with a known
 * spectrum (random signs, magnitudes over four decades) give its negative
 * count, the determinant's sign and log|det| (1e-10), twice with the same
 * pattern (the second reuses the analysis: the spectrum negated), and the
 * sparse solve returns x of A x = b. */
static void test_sparse_inertia_and_determinant_of_known_spectra(void **state)
{
    (void)state;
    static const size_t ns[] = { 1, 2, 3, 7, 24, 61 };
    uint64_t s = 12345;
    tf_sp *sp = NULL;
    assert_int_equal(tf_sp_alloc(&sp), TF_OK);
    for (size_t t = 0; t < sizeof ns / sizeof *ns; t++) {
        size_t n = ns[t], nn = n * n;
        double *A = malloc(nn * sizeof *A), *lam = malloc(n * sizeof *lam), *v = malloc(nn * sizeof *v);
        double *work = malloc(tf_la_ldlt_lwork(n) * sizeof *work), *x = malloc(n * sizeof *x),
               *b = malloc(n * sizeof *b);
        int *ir = malloc(nn * sizeof *ir), *jc = malloc(nn * sizeof *jc), *ipiv = malloc(n * sizeof *ipiv);
        assert_true(A && lam && v && work && x && b && ir && jc && ipiv);
        for (int trial = 0; trial < 4; trial++) {
            size_t neg = 0;
            double logdet = 0;
            int sg = 1;
            for (size_t i = 0; i < n; i++) {
                lam[i] = exp(urange(&s, -4.6, 4.6)) * (urand(&s) < 0.4 ? -1 : 1);
                if (lam[i] < 0) { neg++; sg = -sg; }
                logdet += log(fabs(lam[i]));
            }
            make_spectral(n, lam, &s, A);
            for (int flip = 0; flip < 2; flip++) {
                size_t nz = to_triplets(n, A, ir, jc, v), cnt = 99;
                int sgn = 7;
                double lg = 0, fl = -1;
                assert_int_equal(tf_sp_factor(sp, n, nz, ir, jc, v, &cnt, &sgn, &lg, &fl), TF_OK);
                size_t want = flip ? n - neg : neg;
                int wsg = flip && n % 2 ? -sg : sg;
                assert_int_equal(cnt, want);
                assert_int_equal(sgn, wsg);
                assert_close(lg, logdet, 1e-10, 1e-10);
                assert_true(fl >= 0);
                /* x0 -> b = A x0 -> solve */
                for (size_t i = 0; i < n; i++) x[i] = urange(&s, -1, 1);
                for (size_t i = 0; i < n; i++) {
                    b[i] = 0;
                    for (size_t j = 0; j < n; j++) b[i] += A[i + j * n] * x[j];
                }
                assert_int_equal(tf_sp_solve(sp, b), TF_OK);
                for (size_t i = 0; i < n; i++) assert_close(b[i], x[i], 0, 1e-8);
                /* dense */
                double *Ad = malloc(nn * sizeof *Ad);
                assert_non_null(Ad);
                memcpy(Ad, A, nn * sizeof *A);
                size_t cd;
                int sd;
                double ld;
                assert_int_equal(tf_la_ldlt_inertia(n, Ad, n, ipiv, work, tf_la_ldlt_lwork(n), &cd, &sd, &ld), TF_OK);
                assert_int_equal(cd, want);
                assert_int_equal(sd, wsg);
                assert_close(ld, logdet, 1e-10, 1e-10);
                free(Ad);
                for (size_t i = 0; i < nn; i++) A[i] = -A[i];
            }
        }
        free(A); free(lam); free(v); free(work); free(x); free(b); free(ir); free(jc); free(ipiv);
    }
    tf_sp_free(sp);
}

/* Matrices that need 2x2 pivots (a zero diagonal) and a long tridiagonal
 * one: the counts against Sylvester's law on independent factorisations.
 * Saddle [[0, B], [B^T, 0]], B k x k diagonal-dominant: eigenvalues
 * +-sigma(B), k negative, det = (-1)^k det(B)^2.  Tridiagonal with random
 * entries: the negative count and log|det| of the recurrence
 * d_i = a_i - b_i^2 / d_(i-1) (a Sturm sequence). */
static void test_sparse_two_by_two_pivots_and_sturm_count(void **state)
{
    (void)state;
    uint64_t s = 777;
    tf_sp *sp = NULL;
    assert_int_equal(tf_sp_alloc(&sp), TF_OK);
    enum { K = 9, NT = 2000 };
    {
        size_t n = 2 * K, k = 0;
        int ir[2 * K * K], jc[2 * K * K];
        double v[2 * K * K], B[K][K], logb = 0;
        for (size_t i = 0; i < K; i++)
            for (size_t j = 0; j < K; j++) B[i][j] = i == j ? 0 : urange(&s, -0.1, 0.1);
        for (size_t i = 0; i < K; i++) B[i][i] = urange(&s, 2, 3) * (i % 3 ? 1 : -1);
        /* det B: by a dense LU of its copy (partial pivoting) */
        double C[K][K];
        memcpy(C, B, sizeof C);
        int sb = 1;
        for (size_t c = 0; c < K; c++) {
            size_t p = c;
            for (size_t r = c + 1; r < K; r++)
                if (fabs(C[r][c]) > fabs(C[p][c])) p = r;
            if (p != c) {
                sb = -sb;
                for (size_t j = 0; j < K; j++) { double t = C[c][j]; C[c][j] = C[p][j]; C[p][j] = t; }
            }
            logb += log(fabs(C[c][c]));
            for (size_t r = c + 1; r < K; r++) {
                double f = C[r][c] / C[c][c];
                for (size_t j = c; j < K; j++) C[r][j] -= f * C[c][j];
            }
        }
        (void)sb;
        /* lower triangle: rows K.. (the B^T block's rows), columns 0..K-1 */
        for (size_t j = 0; j < K; j++)
            for (size_t i = 0; i < K; i++) {
                ir[k] = (int)(K + i) + 1;
                jc[k] = (int)j + 1;
                v[k++] = B[j][i];
            }
        size_t cnt;
        int sg;
        double lg, fl;
        assert_int_equal(tf_sp_factor(sp, n, k, ir, jc, v, &cnt, &sg, &lg, &fl), TF_OK);
        assert_int_equal(cnt, K);
        assert_int_equal(sg, K % 2 ? -1 : 1);
        assert_close(lg, 2 * logb, 1e-12, 1e-12);
    }
    {
        int *ir = malloc(2 * NT * sizeof *ir), *jc = malloc(2 * NT * sizeof *jc);
        double *v = malloc(2 * NT * sizeof *v);
        assert_true(ir && jc && v);
        for (int trial = 0; trial < 3; trial++) {
            size_t k = 0, neg = 0;
            double d = 0, logd = 0;
            int sgn = 1;
            for (size_t i = 0; i < NT; i++) {
                double a = urange(&s, -1, 1), b = i ? urange(&s, -1, 1) : 0;
                ir[k] = jc[k] = (int)i + 1;
                v[k++] = a;
                if (i) {
                    ir[k] = (int)i + 1;
                    jc[k] = (int)i;
                    v[k++] = b;
                }
                d = i ? a - b * b / d : a;
                if (d < 0) { neg++; sgn = -sgn; }
                logd += log(fabs(d));
            }
            size_t cnt;
            int sg;
            double lg, fl;
            assert_int_equal(tf_sp_factor(sp, NT, k, ir, jc, v, &cnt, &sg, &lg, &fl), TF_OK);
            assert_int_equal(cnt, neg);
            assert_int_equal(sg, sgn);
            assert_close(lg, logd, 1e-8, 1e-8);
        }
        free(ir); free(jc); free(v);
    }
    tf_sp_free(sp);
}

/* ---- random linkages ------------------------------------------------------ */
#define SECTION "section, s, %.17g, %.17g, , %.17g, %.17g\n"

static const char *endtype(uint64_t *s) { return urand(s) < 0.5 ? "pin" : "fixed"; }

/* A four-bar of random proportions at a random crank angle, random end
 * types and joint masses, driven at its crank; *slender: a section whose
 * axial stiffness is 1e8 times the bending one (the stiff/soft basis T is
 * not the identity). */
static char *random_fourbar(uint64_t *s, int slender)
{
    char *buf = malloc(4096);
    assert_non_null(buf);
    double xa, ya, xb, yb, d = 0.25;
    for (;;) {
        double a = urange(s, 0.03, 0.08), b = urange(s, 0.18, 0.32), c = urange(s, 0.12, 0.25);
        double th = urange(s, 0, 2 * TF_PI);
        xa = a * cos(th);
        ya = a * sin(th);
        double dx = d - xa, dy = -ya, r = sqrt(dx * dx + dy * dy);
        if (r >= b + c || r <= fabs(b - c)) continue;
        double p = (b * b - c * c + r * r) / (2 * r), h = sqrt(b * b - p * p);
        xb = xa + p * dx / r - h * dy / r;
        yb = ya + p * dy / r + h * dx / r;
        break;
    }
    double A = 1e-4, I = slender ? 1e-4 * 0.25 * 0.25 / 1e8 : 8.3e-10;
    snprintf(buf, 4096,
             "material, steel, 2.06e11, 7800\n" SECTION
             "joint, O2, 0, 0\njoint, A, %.17g, %.17g, %.17g\njoint, B, %.17g, %.17g, %.17g\n"
             "joint, O4, %.17g, 0\nground, O2, O4\n"
             "link, crank, O2, A, steel, s, fixed, %s\n"
             "link, coupler, A, B, steel, s, %s, %s\n"
             "link, rocker, B, O4, steel, s, %s, %s\n"
             "drive, crank, O2\n",
             A, I, I * urange(s, 0.5, 2), 2 * I * urange(s, 0.8, 1.2), xa, ya, urange(s, 0, 0.05), xb, yb,
             urange(s, 0, 0.05), d, endtype(s), endtype(s), endtype(s), endtype(s), endtype(s));
    return buf;
}

/* A portal ladder of k storeys with random storey heights, bay width,
 * random beam end types and floor masses, both feet clamped. */
static char *random_ladder(uint64_t *s, size_t k, int slender)
{
    size_t cap = 400 + 220 * (5 * k + 4), p = 0;
    char *buf = malloc(cap);
    assert_non_null(buf);
    double A = 1e-2, I = slender ? 1e-10 : 1e-4 * urange(s, 0.5, 2), wdt = urange(s, 3, 8), y = 0;
    p += (size_t)snprintf(buf + p, cap - p, "material, steel, 2.06e11, 7800\n" SECTION, A, I, I, 2 * I);
    for (size_t i = 0; i <= k; i++) {
        double m = i ? urange(s, 0, 500) : 0;
        p += (size_t)snprintf(buf + p, cap - p, "joint, L%zu, 0, %.17g, %.17g\njoint, R%zu, %.17g, %.17g\n", i, y, m,
                              i, wdt, y);
        y += urange(s, 2.5, 4);
    }
    p += (size_t)snprintf(buf + p, cap - p, "ground, L0, R0\n");
    for (size_t i = 0; i < k; i++) {
        p += (size_t)snprintf(buf + p, cap - p,
                              "link, cl%zu, L%zu, L%zu, steel, s, fixed, fixed\n"
                              "link, cr%zu, R%zu, R%zu, steel, s, fixed, fixed\n"
                              "link, b%zu, L%zu, R%zu, steel, s, %s, %s\n",
                              i, i, i + 1, i, i, i + 1, i, i + 1, i + 1, endtype(s), "fixed");
    }
    assert_true(p < cap);
    return buf;
}

static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    char *buf = malloc(1 << 16);
    assert_non_null(buf);
    size_t n = fread(buf, 1, (1 << 16) - 1, f);
    buf[n] = 0;
    fclose(f);
    return buf;
}

/* The model of the case text (which must be valid; printed if it is not)
 * and its reference configuration *c (tf_config_free). */
static tf_model *reference_model(const char *text, tf_config **c)
{
    tf_model *m = NULL;
    tf_diag d;
    if (tf_case_read_string(text, &m, &d) != TF_OK) fail_msg("case: line %ld: %s\n%s", d.line, d.msg, text);
    *c = tf_config_alloc(m);
    assert_non_null(*c);
    tf_config_reference(m, *c);
    return m;
}

static tf_status plan_cb(void *ctx, double om) { return tf_tmm_plan(ctx, om); }
static tf_status eval_cb(void *ctx, double om, size_t *c, int *sg, double *l)
{
    return tf_tmm_eval(ctx, om, c, sg, l);
}

/* A workspace for m in plane (oop = 0) or out of it, factoring as asked,
 * set to the reference configuration c. */
static tf_tmm *workspace(const tf_model *m, int oop, int mode, const tf_config *c)
{
    tf_tmm *w = NULL;
    tf_diag d;
    tf_status st = oop ? tf_tmm_alloc_oop(m, &w, &d) : tf_tmm_alloc(m, &w, &d);
    if (st != TF_OK) fail_msg("tmm: %s", d.msg);
    assert_int_equal(tf_tmm_set_factor(w, mode), TF_OK);
    tf_tmm_set_config(w, c);
    return w;
}

/* The lowest nm natural frequencies (rad/s) of workspace w, tolerance
 * 1e-13, zero-frequency modes (the count just above 0) left out. */
static void lowest(tf_tmm *w, size_t nm, double *om)
{
    size_t nz = 0;
    assert_int_equal(tf_tmm_plan(w, 1e-3), TF_OK);
    assert_int_equal(tf_tmm_eval(w, 1e-6, &nz, NULL, NULL), TF_OK);
    tf_freqfun f = { w, plan_cb, eval_cb };
    tf_roots_opts o = { nm, 0.0, 1e-13, nz, 0.0, NULL, 0, 0.0, 0 };
    size_t nf = 0;
    tf_diag d;
    if (tf_roots_find(&f, &o, om, nm, &nf, NULL, &d) != TF_OK) fail_msg("roots: %s", d.msg);
    assert_int_equal(nf, nm);
}

/* Dense and sparse (each with the basis T), or dense and the mixed form
 * (mixed), give the same count and determinant sign at 24 random omegas
 * below 1.3 times the 8th frequency, and the same 8 frequencies to rtol
 * relative. */
static void compare_two(const char *text, int oop, uint64_t *s, double rtol, int mixed)
{
    tf_config *c = NULL;
    tf_model *m = reference_model(text, &c);
    tf_tmm *wd = workspace(m, oop, TF_TMM_FACTOR_DENSE, c),
           *ws = workspace(m, oop, mixed ? TF_TMM_FACTOR_MIXED : TF_TMM_FACTOR_SPARSE, c);
    enum { NM = 8 };
    double fd[NM], fs[NM];
    lowest(wd, NM, fd);
    lowest(ws, NM, fs);
    for (size_t i = 0; i < NM; i++) assert_close(fs[i], fd[i], rtol, 0);
    double top = 1.3 * fd[NM - 1];
    assert_int_equal(tf_tmm_plan(wd, top), TF_OK);
    assert_int_equal(tf_tmm_plan(ws, top), TF_OK);
    for (int i = 0; i < 24; i++) {
        double om = top * urand(s);
        size_t cd, cs;
        int sd, ss;
        double ld, ls;
        assert_int_equal(tf_tmm_eval(wd, om, &cd, &sd, &ld), TF_OK);
        assert_int_equal(tf_tmm_eval(ws, om, &cs, &ss, &ls), TF_OK);
        if (cd != cs || sd != ss)
            fail_msg("omega %.17g: dense count %zu sign %d, %s %zu %d\n%s", om, cd, sd, mixed ? "mixed" : "sparse", cs,
                     ss, text);
        assert_close(ls, ld, 1e-9, 1e-9);
    }
    tf_tmm_free(wd);
    tf_tmm_free(ws);
    tf_config_free(c);
    tf_model_free(m);
}

static void compare_paths(const char *text, int oop, uint64_t *s, double rtol)
{
    compare_two(text, oop, s, rtol, 0);
    compare_two(text, oop, s, rtol, 1);
}

static void test_sparse_and_dense_agree_on_random_linkages(void **state)
{
    (void)state;
    uint64_t s = 2026;
    for (int t = 0; t < 6; t++) {
        char *txt = random_fourbar(&s, t >= 4);
        compare_paths(txt, 0, &s, 1e-12);
        compare_paths(txt, 1, &s, 1e-12);
        free(txt);
    }
    for (int t = 0; t < 4; t++) {
        char *txt = random_ladder(&s, 2 + (size_t)t * 3, t == 3);
        compare_paths(txt, 0, &s, 1e-12);
        compare_paths(txt, 1, &s, 1e-12);
        free(txt);
    }
    static const char *six[] = { "cases/watt_sixbar.csv", "cases/stephenson_sixbar.csv", "cases/slider_crank.csv",
                                 "cases/fourbar_arm.csv" };
    for (size_t i = 0; i < sizeof six / sizeof *six; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/%s", TF_SOURCE_DIR, six[i]);
        char *txt = read_text(path);
        compare_paths(txt, 0, &s, 1e-12);
        if (strstr(txt, "slider") == NULL) compare_paths(txt, 1, &s, 1e-12);
        free(txt);
    }
}

/* The mode shape from the sparse factors (MUMPS solves in the inverse
 * iteration), with the basis T or in the mixed form, is the dense one's:
 * the joint vectors of the first 4 modes of a ladder and a four-bar
 * parallel to 1e-8. */
static void test_sparse_mode_shapes_are_the_dense_ones(void **state)
{
    (void)state;
    uint64_t s = 99;
    for (int t = 0; t < 4; t++) {
        char *txt = t & 1 ? random_fourbar(&s, 0) : random_ladder(&s, 5, 0);
        tf_config *c = NULL;
        tf_model *m = reference_model(txt, &c);
        tf_tmm *wd = workspace(m, 0, TF_TMM_FACTOR_DENSE, c),
               *ws = workspace(m, 0, t < 2 ? TF_TMM_FACTOR_SPARSE : TF_TMM_FACTOR_MIXED, c);
        double om[4];
        lowest(wd, 4, om);
        size_t n = tf_tmm_joint_dofs(wd);
        double *qd = malloc(n * sizeof *qd), *qs = malloc(n * sizeof *qs);
        assert_true(qd && qs);
        for (int i = 0; i < 4; i++) {
            assert_int_equal(tf_tmm_plan(wd, om[i] * 1.01), TF_OK);
            assert_int_equal(tf_tmm_plan(ws, om[i] * 1.01), TF_OK);
            assert_int_equal(tf_tmm_mode(wd, om[i]), TF_OK);
            assert_int_equal(tf_tmm_mode(ws, om[i]), TF_OK);
            assert_int_equal(tf_tmm_mode_joints(wd, qd), TF_OK);
            assert_int_equal(tf_tmm_mode_joints(ws, qs), TF_OK);
            double dd = 0, ss = 0, ds = 0;
            for (size_t k = 0; k < n; k++) {
                dd += qd[k] * qd[k];
                ss += qs[k] * qs[k];
                ds += qd[k] * qs[k];
            }
            assert_true(dd > 0 && ss > 0);
            assert_close(fabs(ds) / sqrt(dd * ss), 1.0, 1e-8, 0);
        }
        free(qd);
        free(qs);
        tf_tmm_free(wd);
        tf_tmm_free(ws);
        tf_config_free(c);
        tf_model_free(m);
        free(txt);
    }
}

/* The welded chain of 256 and of 400 links (a 12 m cantilever: steel bar,
 * root clamped) factored sparse: its first six frequencies within 1e-10 of
 * the closed form lambda_i^2 / (2 pi L^2) sqrt(EI / rho A), lambda_i the
 * roots of 1 + cos cosh = 0 (to 20 digits, Blevins table 8-1).  (Its
 * joints only continue one straight beam: it is assembled as one member,
 * whatever the number of links.) */
static void test_sparse_long_welded_chain_is_the_cantilever(void **state)
{
    (void)state;
    static const double lam[6] = { 1.8751040687119611664, 4.6940911329741745764, 7.8547574382376125649,
                                   10.995540734875466991, 14.137168391046470581, 17.278759532088236334 };
    const double E = 2.06e11, rho = 7800, A = 1e-3, I = 8.33e-7, L = 12;
    for (size_t n = 256; n <= 400; n += 144) {
        char head[200];
        snprintf(head, sizeof head, "material, steel, %.17g, %.17g\nsection, bar, %.17g, %.17g\n", E, rho, A, I);
        char *buf = tf_test_welded_chain(n, L, head);
        tf_config *c = NULL;
        tf_model *m = reference_model(buf, &c);
        tf_tmm *w = workspace(m, 0, TF_TMM_FACTOR_SPARSE, c);
        double om[6];
        lowest(w, 6, om);
        for (int i = 0; i < 6; i++) {
            double f = lam[i] * lam[i] / (2 * TF_PI * L * L) * sqrt(E * I / (rho * A));
            assert_close(om[i] / (2 * TF_PI), f, 1e-10, 0);
        }
        tf_tmm_free(w);
        tf_config_free(c);
        tf_model_free(m);
        free(buf);
    }
}

/* A ladder of 48 storeys (144 links, 288 joint unknowns, its stiff/soft
 * basis T not the identity) has the same 8 lowest frequencies dense and
 * sparse and the same counts.  To 5e-12: its sway modes are 1e-5 of the
 * stiffnesses' spread (the basis T), and the two paths sum T^T K T in
 * different orders (1.1e-12 measured on mode 1). */
static void test_sparse_tall_ladder_agrees_with_dense(void **state)
{
    (void)state;
    uint64_t s = 4242;
    char *txt = random_ladder(&s, 48, 0);
    compare_paths(txt, 0, &s, 5e-12);
    free(txt);
}

/* The portal ladder of 32 storeys (scripts/gen-scaling.py ladder 32: two
 * columns of welded 3 m steel links, A 1e-2, I 1e-4, a welded 6 m beam per
 * floor, both feet clamped; 96 links, 192 joint unknowns: the mixed form
 * by default) against the independent 60-digit solution of
 * scripts/refs/mpref.py (exact member dynamic stiffnesses in mpmath, 22
 * digits printed): its 3 lowest frequencies within 5e-12 in the mixed form
 * (1.2e-12 measured on mode 1, the sway of the whole tower, whose stiffness
 * is a small remainder of the columns' axial ones: the roundoff of a nodal
 * formulation, growing with the storeys) and within 5e-13 with the dense
 * basis T (4.4e-14 measured). */
static void test_sparse_ladder_of_32_storeys_matches_the_60_digit_reference(void **state)
{
    (void)state;
    static const double ref[3] = { 0.3974608143729675658920, 1.283476848542683364776, 2.396879410767085080083 };
    enum { K = 32 };
    size_t cap = 200 + 160 * (5 * K + 4), p = 0;
    char *buf = malloc(cap);
    assert_non_null(buf);
    p += (size_t)snprintf(buf + p, cap - p, "material, steel, 2.06e11, 7800\nsection, col, 1.0e-2, 1.0e-4\n");
    for (size_t k = 0; k <= K; k++)
        p += (size_t)snprintf(buf + p, cap - p, "joint, L%zu, 0, %.17g\njoint, R%zu, 6, %.17g\n", k, 3.0 * (double)k,
                              k, 3.0 * (double)k);
    p += (size_t)snprintf(buf + p, cap - p, "ground, L0, R0\n");
    for (size_t k = 0; k < K; k++)
        p += (size_t)snprintf(buf + p, cap - p,
                              "link, cl%zu, L%zu, L%zu, steel, col, fixed, fixed\n"
                              "link, cr%zu, R%zu, R%zu, steel, col, fixed, fixed\n"
                              "link, b%zu, L%zu, R%zu, steel, col, fixed, fixed\n",
                              k, k, k + 1, k, k, k + 1, k + 1, k + 1, k + 1);
    assert_true(p < cap);
    tf_config *c = NULL;
    tf_model *m = reference_model(buf, &c);
    for (int t = 0; t < 2; t++) {
        tf_tmm *w = workspace(m, 0, t ? TF_TMM_FACTOR_DENSE : TF_TMM_FACTOR_AUTO, c);
        double om[3];
        lowest(w, 3, om);
        for (int i = 0; i < 3; i++) assert_close(om[i] / (2 * TF_PI), ref[i], t ? 5e-13 : 5e-12, 0);
        tf_tmm_free(w);
    }
    tf_config_free(c);
    tf_model_free(m);
    free(buf);
}

/* A change of factorisation mode leaves no plan in force (the rooms were
 * sized for the old one): an evaluation is refused until the next plan,
 * which then gives the count of the old mode (a 64-storey ladder: the
 * mixed form, then the basis T sparse and dense). */
static void test_sparse_mode_change_needs_a_new_plan(void **state)
{
    (void)state;
    uint64_t s = 77;
    char *txt = random_ladder(&s, 64, 0);
    tf_config *c = NULL;
    tf_model *m = reference_model(txt, &c);
    tf_tmm *w = workspace(m, 0, TF_TMM_FACTOR_AUTO, c);
    assert_int_equal(tf_tmm_plan(w, 200.0), TF_OK);
    size_t c0 = 0, c1 = 0;
    assert_int_equal(tf_tmm_eval(w, 150.0, &c0, NULL, NULL), TF_OK);
    static const int modes[2] = { TF_TMM_FACTOR_SPARSE, TF_TMM_FACTOR_DENSE };
    for (int i = 0; i < 2; i++) {
        assert_int_equal(tf_tmm_set_factor(w, modes[i]), TF_OK);
        assert_int_equal(tf_tmm_eval(w, 150.0, &c1, NULL, NULL), TF_ERR_INTERNAL);
        assert_int_equal(tf_tmm_plan(w, 200.0), TF_OK);
        assert_int_equal(tf_tmm_eval(w, 150.0, &c1, NULL, NULL), TF_OK);
        assert_int_equal(c1, c0);
    }
    tf_tmm_free(w);
    tf_config_free(c);
    tf_model_free(m);
    free(txt);
}

/* The work limit with sparse factorisations: each adds MUMPS's count of its
 * operations (positive, far below the dense n^3 / 3 on a long chain of
 * segments), and one that the last one's count would take past the limit
 * is refused (TF_ERR_LIMIT, nothing counted). */
static void test_sparse_work_is_counted_against_the_limit(void **state)
{
    (void)state;
    uint64_t s = 5;
    char *txt = random_ladder(&s, 8, 0);
    tf_config *c = NULL;
    tf_model *m = reference_model(txt, &c);
    tf_tmm *w = workspace(m, 0, TF_TMM_FACTOR_SPARSE, c);
    assert_int_equal(tf_tmm_plan(w, 2 * TF_PI * 200.0), TF_OK);
    size_t n1 = 0, n2 = 0;
    assert_int_equal(tf_tmm_eval(w, 2 * TF_PI * 100.0, &n1, NULL, NULL), TF_OK);
    double w1 = tf_tmm_work(w);
    size_t nj = tf_tmm_joint_dofs(w);
    assert_true(w1 > 0 && w1 < (double)nj * nj * nj / 3.0);
    tf_tmm_set_work_limit(w, 2 * w1 - 1e-6 * w1);
    assert_int_equal(tf_tmm_eval(w, 2 * TF_PI * 100.0, &n2, NULL, NULL), TF_ERR_LIMIT);
    assert_true(tf_tmm_work(w) == w1);
    tf_tmm_set_work_limit(w, 2 * w1);
    assert_int_equal(tf_tmm_eval(w, 2 * TF_PI * 100.0, &n2, NULL, NULL), TF_OK);
    assert_int_equal(n2, n1);
    assert_true(tf_tmm_work(w) == 2 * w1);
    tf_tmm_free(w);
    tf_config_free(c);
    tf_model_free(m);
    free(txt);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sparse_inertia_and_determinant_of_known_spectra),
        cmocka_unit_test(test_sparse_two_by_two_pivots_and_sturm_count),
        cmocka_unit_test(test_sparse_and_dense_agree_on_random_linkages),
        cmocka_unit_test(test_sparse_mode_shapes_are_the_dense_ones),
        cmocka_unit_test(test_sparse_long_welded_chain_is_the_cantilever),
        cmocka_unit_test(test_sparse_tall_ladder_agrees_with_dense),
        cmocka_unit_test(test_sparse_ladder_of_32_storeys_matches_the_60_digit_reference),
        cmocka_unit_test(test_sparse_mode_change_needs_a_new_plan),
        cmocka_unit_test(test_sparse_work_is_counted_against_the_limit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
