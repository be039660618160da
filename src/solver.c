/* tmfreq: frequencies of one configuration (see solver.h). */
#include "tmfreq/solver.h"

#include <math.h>
#include <stdlib.h>

#include "tmfreq/fem.h"
#include "tmfreq/tmm.h"

/* Singular value threshold of the rigid-motion count (kinematics.h). */
#define TF_SOLVER_ZERO_RTOL 1e-9
/* Relative half-width of the brackets around predicted roots. */
#define TF_SOLVER_GUESS_REL 2e-3

struct tf_solver {
    const tf_model *m;
    tf_solver_opts o;
    tf_tmm *tmm;
    tf_roots_stats st;
    double *omega;
    size_t ncap;
};

static void plan_cb(void *ctx, double om) { tf_tmm_plan(ctx, om); }
static tf_status eval_cb(void *ctx, double om, size_t *c, int *s, double *l)
{
    return tf_tmm_eval(ctx, om, c, s, l);
}

tf_solver *tf_solver_alloc(const tf_model *m, const tf_solver_opts *o)
{
    tf_solver *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    s->m = m;
    s->o = *o;
    if (o->method == TF_METHOD_TMM) {
        s->tmm = tf_tmm_alloc(m);
        if (!s->tmm) { free(s); return NULL; }
    }
    return s;
}

void tf_solver_free(tf_solver *s)
{
    if (!s) return;
    tf_tmm_free(s->tmm);
    free(s->omega);
    free(s);
}

const tf_roots_stats *tf_solver_stats(const tf_solver *s) { return &s->st; }

tf_status tf_solver_run(tf_solver *s, const tf_config *c, const double *guess_hz, size_t nguess,
                        double *freq_hz, size_t cap, size_t *n, size_t *nzero, tf_diag *d)
{
    size_t nz = 0;
    tf_status st = tf_kin_zero_modes(s->m, c, TF_SOLVER_ZERO_RTOL, &nz, d);
    if (st != TF_OK) return st;
    *nzero = nz;
    if (s->o.method == TF_METHOD_FEM) {
        tf_fem_opts fo = { s->o.nel, s->o.nmodes, s->o.fmax_hz, nz, 0 };
        tf_fem_result r = { 0 };
        st = tf_fem_solve(s->m, c, &fo, &r, d);
        if (st != TF_OK) return st;
        if (r.nfreq > cap) {
            *n = r.nfreq;
            tf_fem_result_clear(&r);
            return tf_diag_set(d, TF_ERR_USAGE, 0, "too many frequencies");
        }
        for (size_t i = 0; i < r.nfreq; i++) freq_hz[i] = r.freq_hz[i];
        *n = r.nfreq;
        tf_fem_result_clear(&r);
        return TF_OK;
    }
    tf_tmm_set_config(s->tmm, c);
    if (cap > s->ncap) {
        double *p = realloc(s->omega, cap * sizeof *p);
        if (!p) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
        s->omega = p;
        s->ncap = cap;
    }
    double gbuf[64];
    size_t ng = 0;
    if (guess_hz && nguess > 0) {
        ng = nguess < 64 ? nguess : 64;
        for (size_t i = 0; i < ng; i++) gbuf[i] = 2 * TF_PI * guess_hz[i];
    }
    tf_freqfun f = { s->tmm, plan_cb, eval_cb };
    tf_roots_opts ro = { 0 };
    ro.nmodes = s->o.nmodes;
    ro.omega_max = s->o.fmax_hz > 0 ? 2 * TF_PI * s->o.fmax_hz : 0.0;
    ro.tol = s->o.tol;
    ro.nzero = nz;
    ro.omega_start = 1.0 / tf_tmm_time_scale(s->tmm);
    ro.guess = ng ? gbuf : NULL;
    ro.nguess = ng;
    ro.guess_rel = TF_SOLVER_GUESS_REL;
    st = tf_roots_find(&f, &ro, s->omega, cap, n, &s->st, d);
    if (st != TF_OK) return st;
    for (size_t i = 0; i < *n; i++) freq_hz[i] = s->omega[i] / (2 * TF_PI);
    return TF_OK;
}
