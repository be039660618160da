/* tmfreq: out-of-plane frequencies of one configuration (oop.h). */
#include "oop.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "const.h"
#include "energy.h"
#include "tmfreq/limits.h"
#include "roots.h"
#include "tmm.h"

static size_t find(size_t *p, size_t i)
{
    while (p[i] != i) i = p[i] = p[p[i]];
    return i;
}

size_t tf_oop_zero_modes(const tf_model *m)
{
    size_t nj = m->njoint, nz = 0;
    size_t *p = malloc((nj ? nj : 1) * sizeof *p);
    unsigned char *held = calloc(nj ? nj : 1, 1), *used = calloc(nj ? nj : 1, 1);
    if (!p || !held || !used) {
        free(p); free(held); free(used);
        return 0;
    }
    for (size_t j = 0; j < nj; j++) p[j] = j;
    for (size_t l = 0; l < m->nlink; l++) p[find(p, m->link[l].joint[0])] = find(p, m->link[l].joint[1]);
    for (size_t l = 0; l < m->nlink; l++)
        for (int e = 0; e < 2; e++) {
            size_t j = m->link[l].joint[e], r = find(p, j);
            used[r] = 1;
            if (m->joint[j].ground || m->joint[j].slider) held[r] = 1;
        }
    for (size_t j = 0; j < nj; j++)
        if (used[j] && p[j] == j && !held[j]) nz += 3;
    free(p); free(held); free(used);
    return nz;
}

static tf_status plan_cb(void *ctx, double om) { return tf_tmm_plan(ctx, om); }
static tf_status eval_cb(void *ctx, double om, size_t *c, int *s, double *l) { return tf_tmm_eval(ctx, om, c, s, l); }

struct tf_oop {
    const tf_model *m;
    tf_tmm *tmm;
    size_t nzero, cap;
    double *guess;         /* cap predicted roots, rad/s */
    tf_roots_stats st;     /* of the last run */
};

tf_status tf_oop_alloc(const tf_model *m, size_t cap, tf_oop **out, tf_diag *d)
{
    *out = NULL;
    tf_oop *w = calloc(1, sizeof *w);
    if (!w || !(w->guess = malloc((cap ? cap : 1) * sizeof *w->guess))) {
        free(w);
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    }
    w->m = m;
    w->cap = cap;
    w->m = m;
    w->nzero = tf_oop_zero_modes(m);
    tf_status st = tf_tmm_alloc_oop(m, &w->tmm, d);
    if (st != TF_OK) {
        tf_oop_free(w);
        return st;
    }
    *out = w;
    return TF_OK;
}

void tf_oop_free(tf_oop *w)
{
    if (!w) return;
    tf_tmm_free(w->tmm);
    free(w->guess);
    free(w);
}

size_t tf_oop_evals(const tf_oop *w) { return w->st.nevals; }

/* A plan beyond TF_LIMIT_PLAN_UNKNOWNS (the root search's TF_ERR_CASE):
 * which link, and its out-of-plane waves at that frequency. */
static tf_status plan_refused(const tf_oop *w, double fmax_hz, tf_diag *d)
{
    tf_tmm_refusal r = tf_tmm_plan_refusal(w->tmm);
    const tf_model *m = w->m;
    const tf_link *k = &m->link[r.link];
    const tf_material *a = &m->mat[k->mat];
    const tf_section *q = &m->sec[k->sec];
    double L = tf_model_link_length(m, r.link), om = r.omega;
    double bl = sqrt(om * sqrt(a->rho * q->A / (a->E * q->Iy))) * L;
    double tl = om * sqrt(a->rho * q->Ip / (tf_model_torsion_G(m, r.link, NULL) * q->J)) * L;
    if (fmax_hz > 0)
        return tf_diag_set(d, TF_ERR_USAGE, 0,
                           "--fmax %.10g Hz: the out-of-plane transfer matrix plan up to it needs %zu unknowns (%zu "
                           "segments on link '%s'), more than the limit %d: ask a lower --fmax or --modes",
                           fmax_hz, r.n, r.nseg, k->name, TF_LIMIT_PLAN_UNKNOWNS);
    return tf_diag_set(d, TF_ERR_CASE, q->line,
                       "link '%s': the out-of-plane transfer matrix plan up to %.6g Hz needs %zu segments on it (%zu "
                       "unknowns in all), more than the limit %d: at that frequency it holds bending waves of beta*L "
                       "= %.3g and torsion waves of k*L = %.3g (check the section's Iy, J and Ip, or ask fewer modes)",
                       k->name, om / (2 * TF_PI), r.nseg, r.n, TF_LIMIT_PLAN_UNKNOWNS, bl, tl);
}

tf_status tf_oop_run(tf_oop *w, const tf_config *c, size_t nmodes, double fmax_hz, double tol,
                     const double *guess_hz, size_t nguess, double *hz, size_t cap, size_t *n, size_t *nzero,
                     tf_diag *d)
{
    *n = 0;
    *nzero = w->nzero;
    memset(&w->st, 0, sizeof w->st);
    tf_tmm_set_config(w->tmm, c);
    size_t ng = guess_hz ? (nguess < w->cap ? nguess : w->cap) : 0;
    for (size_t i = 0; i < ng; i++) w->guess[i] = 2 * TF_PI * guess_hz[i];
    tf_freqfun f = { w->tmm, plan_cb, eval_cb };
    tf_roots_opts o = { 0 };
    o.nmodes = fmax_hz > 0 ? 0 : nmodes;
    o.omega_max = fmax_hz > 0 ? 2 * TF_PI * fmax_hz : 0.0;
    o.tol = tol;
    o.nzero = w->nzero;
    o.guess = ng ? w->guess : NULL;
    o.nguess = ng;
    o.guess_rel = TF_OOP_GUESS_REL;
    tf_status st = tf_roots_find(&f, &o, hz, cap, n, &w->st, d);
    if (st == TF_ERR_CASE) return plan_refused(w, fmax_hz, d);
    for (size_t i = 0; st == TF_OK && i < *n; i++) hz[i] /= 2 * TF_PI;
    return st;
}

tf_status tf_oop_freqs(const tf_model *m, const tf_config *c, size_t nmodes, double fmax_hz, double tol,
                       double *hz, size_t cap, size_t *n, size_t *nzero, tf_diag *d)
{
    tf_oop *w = NULL;
    *n = 0;
    *nzero = tf_oop_zero_modes(m);
    tf_status st = tf_oop_alloc(m, 0, &w, d);
    if (st == TF_OK) st = tf_oop_run(w, c, nmodes, fmax_hz, tol, NULL, 0, hz, cap, n, nzero, d);
    tf_oop_free(w);
    return st;
}

/* ---- modes -------------------------------------------------------------------- */
static tf_status oop_disp(void *ctx, size_t link, double s, double *dz, double *twist)
{
    double st[6];
    tf_status r = tf_tmm_mode_state(ctx, link, s, st);
    *dz = st[1];
    *twist = st[0];
    return r;
}

/* The mode at omega (rad/s) in the workspace, planned for it. */
static tf_status oop_mode(tf_oop *w, double omega)
{
    tf_status st = tf_tmm_plan(w->tmm, omega);
    return st == TF_OK ? tf_tmm_mode(w->tmm, omega) : st;
}

tf_status tf_oop_shape(tf_oop *w, const tf_config *c, double hz, size_t npts, tf_shape_point *pts, tf_diag *d)
{
    tf_status st = oop_mode(w, 2 * TF_PI * hz);
    if (st == TF_OK) st = tf_shape_sample_oop(w->m, c, npts, oop_disp, w->tmm, pts);
    if (st != TF_OK) return tf_diag_set(d, st, 0, "out-of-plane mode shape at %.10g Hz failed (%s)", hz,
                                        tf_status_name(st));
    return TF_OK;
}

tf_status tf_oop_energy(tf_oop *w, double hz, tf_energy *e, tf_diag *d)
{
    double om = 2 * TF_PI * hz, *q = malloc((tf_tmm_joint_dofs(w->tmm) + 1) * sizeof *q);
    size_t lo = 0, hi = 0;
    tf_status st = q ? tf_tmm_plan(w->tmm, om * (1 + 2 * TF_OOP_MULT_REL)) : TF_ERR_NOMEM;
    if (st == TF_OK) st = tf_tmm_eval(w->tmm, om * (1 - TF_OOP_MULT_REL), &lo, NULL, NULL);
    if (st == TF_OK) st = tf_tmm_eval(w->tmm, om * (1 + TF_OOP_MULT_REL), &hi, NULL, NULL);
    e->freq_hz = hz;
    e->multiplicity = hi > lo ? hi - lo : 1;
    e->preload = 0;
    if (st == TF_OK) st = oop_mode(w, om);
    if (st == TF_OK) st = tf_energy_tmm(w->m, w->tmm, om, NULL, q, e);
    free(q);
    if (st != TF_OK) return tf_diag_set(d, st, 0, "out-of-plane mode at %.10g Hz: energies failed (%s)", hz,
                                        tf_status_name(st));
    return TF_OK;
}
