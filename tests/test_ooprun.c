/* Runs out of the plane (tmm.c, tf_dofmap_run_joint_oop): links through
 * joints that only continue one straight uniform beam, in and out of the
 * plane, are assembled as one member.  A long welded chain against the
 * closed forms of the cantilever (bending with E Iy, torsion with G J,
 * rho Ip); on an L-shaped frame whose runs are partial (a corner, a tilt,
 * links that run from their end B), the frequencies, the mode's joint
 * unknowns and states along the links, and the energies agree with the
 * same frame whose run joints are broken by sections that differ only in
 * their in-plane I (no G: I does not enter the out-of-plane problem). */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dofmap.h"
#include "energy.h"
#include "roots.h"
#include "tmfreq/case.h"
#include "tmfreq/config.h"
#include "tmm.h"

static tf_status plan_cb(void *ctx, double om) { return tf_tmm_plan(ctx, om); }
static tf_status eval_cb(void *ctx, double om, size_t *c, int *s, double *l) { return tf_tmm_eval(ctx, om, c, s, l); }

/* The out-of-plane workspace of m at its reference configuration and its
 * n lowest frequencies om (rad/s, relative tolerance 1e-13). */
static tf_tmm *oop_lowest(const tf_model *m, size_t n, double *om)
{
    tf_tmm *w = NULL;
    tf_diag d;
    if (tf_tmm_alloc_oop(m, &w, &d) != TF_OK) fail_msg("tmm: %s", d.msg);
    tf_config *c = tf_config_alloc(m);
    assert_non_null(c);
    tf_config_reference(m, c);
    tf_tmm_set_config(w, c);
    tf_config_free(c);
    tf_freqfun fn = { w, plan_cb, eval_cb };
    tf_roots_opts o;
    memset(&o, 0, sizeof o);
    o.nmodes = n;
    o.tol = 1e-13;
    size_t nf = 0;
    if (tf_roots_find(&fn, &o, om, n, &nf, NULL, &d) != TF_OK) fail_msg("roots: %s", d.msg);
    assert_int_equal(nf, n);
    return w;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The welded chain of n links (a 12 m cantilever along x, root clamped,
 * every link `fixed, fixed`) out of the plane: its 8 lowest frequencies
 * within 1e-10 of the sorted union of the closed forms, bending
 * lambda_i^2 / (2 pi L^2) sqrt(E Iy / (rho A)) (1 + cos cosh = 0) and
 * torsion (2i - 1) / (4 L) sqrt(G J / (rho Ip)), G = E / 2.6, Ip = I + Iy.
 * (Assembled link by link the error grows like n^4: 1.5e-7 at 256 links.) */
static void test_ooprun_long_welded_chain_is_the_cantilever(void **state)
{
    (void)state;
    static const double lam[8] = { 1.8751040687119611, 4.694091132974175, 7.854757438237613, 10.995540734875467,
                                   14.13716839104647, 17.278759532088237, 20.42035225104125, 23.561944901806445 };
    const double E = 2.06e11, rho = 7800, A = 1e-3, I = 8.33e-7, Iy = 5.1e-7, J = 1.2e-6, L = 12;
    for (size_t n = 256; n <= 400; n += 144) {
        char head[200], *buf;
        snprintf(head, sizeof head, "material, steel, %.17g, %.17g\nsection, bar, %.17g, %.17g, , %.17g, %.17g\n", E,
                 rho, A, I, Iy, J);
        buf = tf_test_welded_chain(n, L, head);
        tf_model *m = tf_test_read_string(buf);
        double om[8], ref[16], worst = 0;
        for (int i = 0; i < 8; i++) {
            ref[i] = lam[i] * lam[i] / (2 * TF_PI * L * L) * sqrt(E * Iy / (rho * A));
            ref[8 + i] = (2.0 * i + 1) / (4 * L) * sqrt(E / 2.6 * J / (rho * (I + Iy)));
        }
        qsort(ref, 16, sizeof ref[0], cmp_double);
        tf_tmm *w = oop_lowest(m, 8, om);
        for (int i = 0; i < 8; i++) worst = fmax(worst, fabs(om[i] / (2 * TF_PI) / ref[i] - 1));
        print_message("%zu links: 8 lowest out-of-plane frequencies within %.3g of the closed forms\n", n, worst);
        assert_true(worst < 1e-10);
        tf_tmm_free(w);
        tf_model_free(m);
        free(buf);
    }
}

/* An L-shaped frame, root J0 clamped: leg 1 along x (6 links of 0.5 m,
 * J0 .. J6), leg 2 along y from the corner J6 (5 links of 0.4 m,
 * J6 .. J11, J11 free); l2 and l8 run from their end B; a tilt at J8 (a
 * single rotation group: no effect, but no run joint).  sec1, sec2: the
 * sections of the even and odd links. */
static char *l_frame(const char *sec1, const char *sec2)
{
    size_t cap = 4096, p = 0;
    char *buf = malloc(cap);
    assert_non_null(buf);
    p += (size_t)snprintf(buf + p, cap - p,
                          "material, steel, 2.06e11, 7800\n"
                          "section, s1, 1.0e-3, 8.33e-7, , 5.1e-7, 1.2e-6, 1.343e-6\n"
                          "section, s2, 1.0e-3, 9.1e-7, , 5.1e-7, 1.2e-6, 1.343e-6\n");
    for (int k = 0; k <= 11; k++)
        p += (size_t)snprintf(buf + p, cap - p, "joint, J%d, %.17g, %.17g\n", k, k <= 6 ? 0.5 * k : 3.0,
                              k <= 6 ? 0.0 : 0.4 * (k - 6));
    p += (size_t)snprintf(buf + p, cap - p, "ground, J0\ntilt, J8, 500\n");
    for (int k = 0; k < 11; k++) {
        int rev = k == 2 || k == 8;
        p += (size_t)snprintf(buf + p, cap - p, "link, l%d, J%d, J%d, steel, %s, fixed, fixed\n", k, rev ? k + 1 : k,
                              rev ? k : k + 1, k % 2 ? sec2 : sec1);
    }
    assert_true(p < cap);
    return buf;
}

enum { LF_MODES = 8, LF_PTS = 5, LF_LINKS = 11 };

/* One mode of the L frame, normalised: its joint unknowns q (unit 2-norm,
 * sign: q . ref >= 0 when ref is given), the states (tf_tmm_mode_state) at
 * LF_PTS points of every link at the same scale, and the energy shares
 * (each link item and joint item over the strain energy). */
typedef struct {
    double q[64];
    double st[LF_LINKS][LF_PTS][6];
    double share[LF_LINKS * TF_ENERGY_NLINK + 12 * TF_ENERGY_NJOINT];
    double balance; /* |strain - kinetic| / strain */
} lf_mode;

static void l_frame_modes(const tf_model *m, double *om, lf_mode *md, const lf_mode *ref)
{
    tf_tmm *w = oop_lowest(m, LF_MODES, om);
    size_t n = tf_tmm_joint_dofs(w);
    assert_true(n <= 64 && m->nlink == LF_LINKS && m->njoint == 12);
    double lb[LF_LINKS * TF_ENERGY_NLINK], jb[12 * TF_ENERGY_NJOINT], qe[64];
    for (int i = 0; i < LF_MODES; i++) {
        lf_mode *x = &md[i];
        assert_int_equal(tf_tmm_plan(w, om[i] * 1.01), TF_OK);
        assert_int_equal(tf_tmm_mode(w, om[i]), TF_OK);
        assert_int_equal(tf_tmm_mode_joints(w, x->q), TF_OK);
        double nn = 0, dot = 0;
        for (size_t k = 0; k < n; k++) {
            nn += x->q[k] * x->q[k];
            dot += ref ? x->q[k] * ref[i].q[k] : x->q[k];
        }
        double sc = (dot < 0 ? -1 : 1) / sqrt(nn);
        for (size_t k = 0; k < n; k++) x->q[k] *= sc;
        for (size_t l = 0; l < LF_LINKS; l++) {
            double L = tf_model_link_length(m, l);
            for (int p = 0; p < LF_PTS; p++) {
                assert_int_equal(tf_tmm_mode_state(w, l, L * (0.05 + 0.9 * p / (LF_PTS - 1)), x->st[l][p]), TF_OK);
                for (int c = 0; c < 6; c++) x->st[l][p][c] *= sc;
            }
        }
        tf_energy e;
        memset(&e, 0, sizeof e);
        e.link = lb;
        e.joint = jb;
        assert_int_equal(tf_energy_tmm(m, w, om[i], NULL, qe, &e), TF_OK);
        for (size_t k = 0; k < LF_LINKS * TF_ENERGY_NLINK; k++) x->share[k] = lb[k] / e.strain;
        for (size_t k = 0; k < 12 * TF_ENERGY_NJOINT; k++) x->share[LF_LINKS * TF_ENERGY_NLINK + k] = jb[k] / e.strain;
        x->balance = fabs(e.strain - e.kinetic) / e.strain;
    }
    tf_tmm_free(w);
}

/* The largest |a - b| of n values over the largest |b|. */
static double rel_diff(const double *a, const double *b, size_t n)
{
    double d = 0, s = 0;
    for (size_t k = 0; k < n; k++) {
        d = fmax(d, fabs(a[k] - b[k]));
        s = fmax(s, fabs(b[k]));
    }
    return d / s;
}

/* Partial runs change nothing but the digits: the L frame of one section
 * (runs J1 .. J5 along leg 1, J7 and J9, J10 along leg 2; the corner J6
 * and the tilted J8 are no run joints) and the same frame of alternating
 * sections that differ only in the in-plane I (no run joint anywhere,
 * the same out-of-plane problem): the 8 lowest out-of-plane frequencies,
 * the modes' joint unknowns, their states along every link (l2 and l8
 * inside runs and reversed: the twist, slope and shear turned) and the
 * energy shares agree to 1e-9; each mode balances its energies. */
static void test_ooprun_partial_runs_change_only_the_digits(void **state)
{
    (void)state;
    char *ta = l_frame("s1", "s1"), *tb = l_frame("s1", "s2");
    tf_model *ma = tf_test_read_string(ta), *mb = tf_test_read_string(tb);
    for (size_t j = 0; j < 12; j++) {
        int run = j >= 1 && j <= 10 && j != 6 && j != 8;
        assert_int_equal(tf_dofmap_run_joint_oop(ma, j), run);
        assert_int_equal(tf_dofmap_run_joint(ma, j), run || j == 8); /* a tilt is out of plane only */
        assert_int_equal(tf_dofmap_run_joint_oop(mb, j), 0);
    }
    static lf_mode a[LF_MODES], b[LF_MODES];
    double oa[LF_MODES], ob[LF_MODES], df = 0, dq = 0, ds = 0, de = 0, bal = 0;
    l_frame_modes(mb, ob, b, NULL);
    l_frame_modes(ma, oa, a, b);
    for (int i = 0; i < LF_MODES; i++) {
        df = fmax(df, fabs(oa[i] / ob[i] - 1));
        dq = fmax(dq, rel_diff(a[i].q, b[i].q, 64));
        for (int c = 0; c < 6; c++) { /* each component over its own scale along the frame */
            double sa[LF_LINKS * LF_PTS], sb[LF_LINKS * LF_PTS];
            for (size_t l = 0; l < LF_LINKS; l++)
                for (int p = 0; p < LF_PTS; p++) {
                    sa[l * LF_PTS + (size_t)p] = a[i].st[l][p][c];
                    sb[l * LF_PTS + (size_t)p] = b[i].st[l][p][c];
                }
            ds = fmax(ds, rel_diff(sa, sb, LF_LINKS * LF_PTS));
        }
        for (size_t k = 0; k < sizeof a[i].share / sizeof a[i].share[0]; k++)
            de = fmax(de, fabs(a[i].share[k] - b[i].share[k]));
        bal = fmax(bal, fmax(a[i].balance, b[i].balance));
    }
    print_message("L frame, runs against none: frequencies %.3g, joint unknowns %.3g, states %.3g, energy shares "
                  "%.3g; balance %.3g\n", df, dq, ds, de, bal);
    assert_true(df < 1e-11);
    assert_true(dq < 1e-9);
    assert_true(ds < 1e-9);
    assert_true(de < 1e-9);
    assert_true(bal < 1e-10);
    tf_model_free(ma);
    tf_model_free(mb);
    free(ta);
    free(tb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ooprun_long_welded_chain_is_the_cantilever),
        cmocka_unit_test(test_ooprun_partial_runs_change_only_the_digits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
