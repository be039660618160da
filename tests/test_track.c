/* Mode tracking over both planes (track.h, tf_track_set_planes): an
 * in-plane and an out-of-plane mode that cross exactly at a sampled angle
 * are kept apart by their shapes (the MAC of shapes of the two planes is
 * 0) with no extra solve (a tie across the planes is not a repeated
 * frequency), and the crossing is reported; the same rows with the planes
 * unknown (in plane only, no flags) would take the tie for a repeated
 * frequency and solve beside it. */
#include "testutil.h"

#include <stdlib.h>

#include "tmfreq/track.h"

#define NP TF_TRACK_POINTS
#define NC (2 + TF_TRACK_EXTRA)

/* Candidate shape k (one link of NP points): 0, 2, 3 in plane (dy of
 * sin((k + 1) pi x)), 1 out of plane (dz of sin(pi x), twist x). */
static void shape_of(int k, tf_shape_point *p)
{
    for (int i = 0; i < NP; i++) {
        double x = (double)i / (NP - 1), s = sin((k == 1 ? 1 : k + 1) * TF_PI * x);
        memset(&p[i], 0, sizeof p[i]);
        p[i].s = 0.5 * x;
        if (k == 1) {
            p[i].dz = s;
            p[i].twist = x;
        } else {
            p[i].dy = s;
        }
    }
}

/* A row at angle a: the in-plane mode A at fa, the out-of-plane mode B at
 * fb, two in-plane modes above; sorted (A first where equal). */
static void make_row(double a, double fa, double fb, double *f, unsigned char *out, tf_shape_point *S,
                     tf_sweep_row *r)
{
    int order[NC] = { 0, 1, 2, 3 };
    double fk[NC] = { fa, fb, 200.0, 300.0 };
    if (fb < fa) order[0] = 1, order[1] = 0;
    for (int j = 0; j < NC; j++) {
        f[j] = fk[order[j]];
        out[j] = order[j] == 1;
        shape_of(order[j], S + j * NP);
    }
    memset(r, 0, sizeof *r);
    r->angle_deg = a;
    r->freq_hz = f;
    r->n = NC;
    r->shapes = S;
    r->out = out;
}

static void test_track_keeps_an_exact_crossing_of_the_planes_apart(void **state)
{
    (void)state;
    tf_model *m = tf_test_read_string("material, steel, 2.06e11, 7800\nrect, bar, 0.01, 0.01\n"
                                      "joint, A, 0, 0\njoint, B, 0.5, 0\nground, A\n"
                                      "link, l, A, B, steel, bar\n");
    tf_solver_opts so = { TF_METHOD_TMM, NC, 0.0, 1e-10, 8 };
    tf_track *t = NULL;
    tf_diag d = { 0, "" };
    if (tf_track_alloc(m, &so, 0.0, 2, &t, &d) != TF_OK) fail_msg("track: %s", d.msg);
    if (tf_track_set_planes(t, TF_SWEEP_IN | TF_SWEEP_OUT, &d) != TF_OK) fail_msg("planes: %s", d.msg);
    static const double fa[3] = { 100, 110, 120 }, fb[3] = { 120, 110, 100 };
    double f[NC], col[2];
    unsigned char out[NC];
    tf_shape_point S[NC * NP];
    tf_sweep_row r;
    size_t solves = 0, cross = 0;
    for (int k = 0; k < 3; k++) {
        tf_track_event ev;
        make_row(k, fa[k], fb[k], f, out, S, &r);
        if (tf_track_row(t, &r, col, &ev, &d) != TF_OK) fail_msg("row %d: %s", k, d.msg);
        assert_true(col[0] == fa[k] && col[1] == fb[k]); /* column 1 the in-plane mode, 2 the other */
        solves += ev.nsolve;
        cross += ev.ncross;
        assert_true(ev.nveer == 0 && ev.nlost == 0);
    }
    assert_int_equal(solves, 0); /* the tie at 110 Hz is not a repeated frequency */
    assert_int_equal(cross, 1);
    /* the MAC of an in-plane and an out-of-plane shape */
    shape_of(0, S);
    shape_of(1, S + NP);
    assert_true(tf_shape_mac(S, S + NP, NP) == 0.0);
    assert_close(tf_shape_mac(S + NP, S + NP, NP), 1.0, 1e-15, 0);
    tf_track_free(t);
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_track_keeps_an_exact_crossing_of_the_planes_apart),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
