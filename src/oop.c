/* tmfreq: out-of-plane frequencies of one configuration (oop.h). */
#include "oop.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "const.h"
#include "energy.h"
#include "tmfreq/limits.h"
#include "dofmap.h"
#include "fem.h"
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
    tf_tmm *tmm;
    const tf_model *m;
    int pre;               /* a preload is set (tf_oop_set_preload) */
    int given;             /* a preload was given (tf_oop_set_preload with npoly), zero or not */
    double rpm;            /* its crank speed, for the messages */
    double *np;            /* 3 nlink: the preload set on tmm while pre */
    size_t nzero, cap;
    double *guess;         /* cap predicted roots, rad/s */
    tf_roots_stats st;     /* of the last run */
};

tf_status tf_oop_alloc(const tf_model *m, size_t cap, tf_oop **out, tf_diag *d)
{
    *out = NULL;
    tf_oop *w = calloc(1, sizeof *w);
    if (!w || !(w->guess = malloc((cap ? cap : 1) * sizeof *w->guess)) ||
        !(w->np = malloc(3 * m->nlink * sizeof *w->np + 1))) {
        if (w) free(w->guess);
        free(w);
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    }
    w->m = m;
    w->cap = cap;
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
    free(w->np);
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

tf_status tf_oop_set_preload(tf_oop *w, const double *npoly, double rpm, tf_diag *d)
{
    int any = 0;
    for (size_t i = 0; npoly && i < 3 * w->m->nlink; i++) any |= npoly[i] != 0;
    w->given = npoly != NULL;
    if (!any && !w->pre) return TF_OK;
    if (any) memcpy(w->np, npoly, 3 * w->m->nlink * sizeof *w->np);
    tf_status st = tf_tmm_set_preload(w->tmm, any ? w->np : NULL);
    w->pre = any && st == TF_OK;
    w->rpm = rpm;
    if (st == TF_ERR_NUMERIC || st == TF_ERR_CASE)
        return tf_diag_set(d, TF_ERR_BUCKLED, 0, "out of the plane the linkage buckles under its preload: a link's "
                           "compression is beyond any certified segmentation (the buckled modes are not counted)");
    if (st != TF_OK) return tf_diag_set(d, st, 0, "out of plane: the preload cannot be set (%s)", tf_status_name(st));
    return TF_OK;
}

/* TF_ERR_BUCKLED when the preloaded configuration c has negative
 * out-of-plane eigenvalues (the count at omega = 0). */
static tf_status check_buckled(tf_oop *w, const tf_config *c, tf_diag *d)
{
    size_t nb = 0;
    tf_status st = tf_tmm_plan(w->tmm, 0.0);
    if (st == TF_OK) st = tf_tmm_buckled(w->tmm, &nb);
    if (st != TF_OK) return tf_diag_set(d, st, 0, "out of plane: the preloaded system failed (%s)", tf_status_name(st));
    if (nb == 0) return TF_OK;
    if (!w->m->drive.present)
        return tf_diag_set(d, TF_ERR_BUCKLED, 0, "the structure buckles out of its plane under its loads (%zu "
                           "buckled mode%s)", nb, nb == 1 ? "" : "s");
    return tf_diag_set(d, TF_ERR_BUCKLED, 0, "at crank angle %.10g deg and %.10g rpm the linkage buckles out of its "
                       "plane under its preload (%zu buckled mode%s)", c->crank_deg, w->rpm, nb, nb == 1 ? "" : "s");
}

tf_status tf_oop_buckled(tf_oop *w, const tf_config *c, tf_diag *d)
{
    tf_tmm_set_config(w->tmm, c);
    return w->pre ? check_buckled(w, c, d) : TF_OK;
}

tf_status tf_oop_run(tf_oop *w, const tf_config *c, size_t nmodes, double fmax_hz, double tol,
                     const double *guess_hz, size_t nguess, double *hz, size_t cap, size_t *n, size_t *nzero,
                     tf_diag *d)
{
    *n = 0;
    *nzero = w->nzero;
    memset(&w->st, 0, sizeof w->st);
    tf_tmm_set_config(w->tmm, c);
    if (w->pre) {
        tf_status bst = check_buckled(w, c, d);
        if (bst != TF_OK) return bst;
    }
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
    o.omega_start = 1.0 / tf_tmm_time_scale(w->tmm); /* the case's own time scale, as in plane */
    tf_status st = tf_roots_find(&f, &o, hz, cap, n, &w->st, d);
    if (st == TF_ERR_CASE) return plan_refused(w, fmax_hz, d);
    for (size_t i = 0; st == TF_OK && i < *n; i++) hz[i] /= 2 * TF_PI;
    return st;
}

tf_status tf_oop_count(tf_oop *w, const tf_config *c, double hz, size_t *count, tf_diag *d)
{
    *count = 0;
    if (!(hz > 0) || !isfinite(hz)) return tf_diag_set(d, TF_ERR_USAGE, 0, "out-of-plane count at %g Hz", hz);
    tf_tmm_set_config(w->tmm, c);
    double om = 2 * TF_PI * hz;
    size_t cnt = 0;
    tf_status st = tf_tmm_plan(w->tmm, om);
    if (st == TF_OK) st = tf_tmm_eval(w->tmm, om, &cnt, NULL, NULL);
    if (st != TF_OK)
        return tf_diag_set(d, st, 0, "out-of-plane count at %.6g Hz failed (%s)", hz, tf_status_name(st));
    if (cnt < w->nzero)
        return tf_diag_set(d, TF_ERR_NUMERIC, 0, "out-of-plane count %zu below the %zu zero-frequency modes", cnt,
                           w->nzero);
    *count = cnt - w->nzero;
    return TF_OK;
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
    tf_status st = q ? tf_tmm_multiplicity(w->tmm, om, TF_OOP_MULT_REL, &e->multiplicity) : TF_ERR_NOMEM;
    e->freq_hz = hz;
    e->preload = w->given || w->pre;
    if (st == TF_OK) st = oop_mode(w, om);
    if (st == TF_OK) st = tf_energy_tmm(w->m, w->tmm, om, w->pre ? w->np : NULL, q, e);
    free(q);
    if (st != TF_OK) return tf_diag_set(d, st, 0, "out-of-plane mode at %.10g Hz: energies failed (%s)", hz,
                                        tf_status_name(st));
    return TF_OK;
}

/* The buckled-mode count out of plane at lambda = Omega^2 (rad^2/s^2):
 * the preload n0 + lambda n1, the workspace at the configuration. */
static tf_status oop_count_at(tf_oop *w, const double *n0, const double *n1, double lambda, size_t *nb)
{
    for (size_t i = 0; i < 3 * w->m->nlink; i++) w->np[i] = n0[i] + lambda * n1[i];
    tf_status st = tf_tmm_set_preload(w->tmm, w->np);
    if (st == TF_OK) st = tf_tmm_buckled(w->tmm, nb);
    return st;
}

/* Largest compression of N(s) = n0 + n1 s + n2 s^2 on [0, L] (0 if none), N. */
static double max_compression(const double n[3], double L)
{
    double worst = fmax(-n[0], -(n[0] + n[1] * L + n[2] * L * L));
    if (n[2] != 0) {
        double sv = -n[1] / (2 * n[2]);
        if (sv > 0 && sv < L) worst = fmax(worst, -(n[0] + n[1] * sv + n[2] * sv * sv));
    }
    return worst > 0 ? worst : 0;
}

tf_status tf_oop_buckling_below(tf_oop *w, const tf_config *c, const double *n0, const double *n1, double rtol,
                                double rpm_cap, double *rpm, int *found, tf_diag *d)
{
    const tf_model *m = w->m;
    size_t nb = 0;
    *found = 0;
    *rpm = 0;
    tf_tmm_set_config(w->tmm, c);
    w->pre = 1; /* the workspace's preload is the search's from here on */
    tf_status st = oop_count_at(w, n0, n1, 0.0, &nb);
    if (st == TF_OK && nb > 0) { /* buckled at rest by gravity and loads */
        *found = 1;
        return TF_OK;
    }
    double cmax = 0; /* the compression per unit Omega^2 against each link's Euler load out of plane */
    for (size_t l = 0; st == TF_OK && l < m->nlink; l++) {
        double ts, L = c->len[l];
        tf_beam b = tf_model_beam_oop(m, l, &ts);
        cmax = fmax(cmax, max_compression(n1 + 3 * l, L) / (TF_PI * TF_PI * b.EI / (L * L)));
    }
    double lo = 0, hi = 0.5 / cmax, om_cap = rpm_cap * (2 * TF_PI / 60.0), lcap = om_cap * om_cap;
    for (int capped = 0; st == TF_OK && cmax > 0;) {
        if (hi > lcap && !capped) { /* one count says whether it buckles below the cap */
            if ((st = oop_count_at(w, n0, n1, lcap, &nb)) != TF_OK || nb == 0) break;
            capped = 1;
        }
        if ((st = oop_count_at(w, n0, n1, hi, &nb)) != TF_OK || nb > 0) break;
        lo = hi;
        hi *= 2;
        if (hi * cmax > TF_OOP_BUCKLE_EULER) break; /* no buckling up to that compression */
    }
    if (st == TF_OK && nb > 0) { /* the count is monotone in Omega^2 (docs/speed.md) */
        while (st == TF_OK && hi - lo > rtol * hi) {
            double mid = 0.5 * (lo + hi);
            if ((st = oop_count_at(w, n0, n1, mid, &nb)) != TF_OK) break;
            if (nb > 0) hi = mid;
            else lo = mid;
        }
        *found = st == TF_OK;
        *rpm = sqrt(0.5 * (lo + hi)) * 60.0 / (2 * TF_PI);
    }
    if (st == TF_ERR_CASE) { /* a plan beyond TF_LIMIT_PLAN_UNKNOWNS at a trial speed */
        tf_tmm_refusal r = tf_tmm_plan_refusal(w->tmm);
        const tf_link *k = &m->link[r.link];
        return tf_diag_set(d, st, k->line,
                           "link '%s': out of the plane its preload at a trial speed needs %zu segments for a "
                           "certified count (%zu unknowns in all, more than the limit %d): the linkage does not "
                           "buckle out of its plane below %.6g rpm, and the buckling speed above it cannot be "
                           "searched", k->name, r.nseg, r.n, TF_LIMIT_PLAN_UNKNOWNS, sqrt(lo) * 60.0 / (2 * TF_PI));
    }
    if (st != TF_OK)
        return tf_diag_set(d, st, 0, "out of plane: the buckling count failed (%s): a link's compression beyond "
                           "what the transfer matrix plan can certify", tf_status_name(st));
    return TF_OK;
}

/* TF_ERR_BUCKLED for a finite element solve at c with nb buckled modes. */
static tf_status fem_buckled(const tf_config *c, size_t nb, tf_diag *d)
{
    return tf_diag_set(d, TF_ERR_BUCKLED, 0, "fem: at crank angle %.10g deg the linkage buckles out of its plane "
                       "under its preload (%zu buckled mode%s)", c->crank_deg, nb, nb == 1 ? "" : "s");
}

tf_status tf_oop_fem(const tf_model *m, const tf_config *c, size_t nel, size_t nmodes, double fmax_hz,
                     const double *npoly, double *hz, size_t cap, size_t *n, double *roundoff, tf_diag *d)
{
    tf_fem_opts o = { nel, fmax_hz > 0 ? 0 : nmodes, fmax_hz, tf_oop_zero_modes(m), 0, npoly };
    tf_fem_result r;
    *n = 0;
    *roundoff = 0.0;
    tf_status st = tf_fem_solve_plane(m, c, &o, 1, &r, d);
    if (st != TF_OK) return st;
    if (r.nbuckled > 0)
        st = fem_buckled(c, r.nbuckled, d);
    else if (r.nfreq > cap) {
        st = tf_diag_set(d, TF_ERR_USAGE, 0, "fem: more than %zu out-of-plane frequencies below %.10g Hz", cap,
                         fmax_hz);
        *n = r.nfreq;
    }
    if (st == TF_OK) {
        memcpy(hz, r.freq_hz, r.nfreq * sizeof *hz);
        *n = r.nfreq;
        *roundoff = r.roundoff_rel;
    }
    tf_fem_result_clear(&r);
    return st;
}

tf_status tf_oop_fem_shape(const tf_model *m, const tf_config *c, size_t nel, size_t mode, const double *npoly,
                           size_t npts, tf_shape_point *pts, double *hz, double *roundoff, tf_diag *d)
{
    tf_fem_opts o = { nel, mode, 0.0, tf_oop_zero_modes(m), 1, npoly };
    tf_fem_result r;
    *hz = 0.0;
    *roundoff = 0.0;
    if (mode == 0) return tf_diag_set(d, TF_ERR_USAGE, 0, "modes are numbered from 1");
    tf_status st = tf_fem_solve_plane(m, c, &o, 1, &r, d);
    if (st != TF_OK) return st;
    if (r.nbuckled > 0) {
        st = fem_buckled(c, r.nbuckled, d);
    } else if (r.nfreq < mode) {
        st = tf_diag_set(d, TF_ERR_NUMERIC, 0, "fem found only %zu out-of-plane modes", r.nfreq);
    } else {
        *hz = r.freq_hz[mode - 1];
        *roundoff = r.roundoff_rel;
        st = tf_fem_shape_oop(m, c, &o, &r, mode - 1, npts, pts);
        if (st != TF_OK)
            tf_diag_set(d, st, 0, "fem out-of-plane mode shape %zu failed (%s)", mode, tf_status_name(st));
    }
    tf_fem_result_clear(&r);
    return st;
}

tf_status tf_oop_fem_energy(const tf_model *m, const tf_config *c, size_t nel, size_t n, const double *npoly,
                            tf_energy *e, size_t *nout, double *roundoff, tf_diag *d)
{
    tf_fem_opts o = { nel, n, 0.0, tf_oop_zero_modes(m), 1, npoly };
    tf_fem_result r;
    *nout = 0;
    *roundoff = 0.0;
    tf_status st = tf_fem_solve_plane(m, c, &o, 1, &r, d);
    if (st != TF_OK) return st;
    if (r.nbuckled > 0) st = fem_buckled(c, r.nbuckled, d);
    else *roundoff = r.roundoff_rel;
    for (size_t i = 0; st == TF_OK && i < r.nfreq; i++) {
        e[i].freq_hz = r.freq_hz[i];
        e[i].preload = npoly != NULL;
        e[i].multiplicity = 0;
        for (size_t j = 0; j < r.nfreq; j++)
            if (fabs(r.freq_hz[j] - r.freq_hz[i]) <= TF_OOP_MULT_REL * r.freq_hz[i]) e[i].multiplicity++;
        st = tf_fem_energy_oop(m, c, &o, &r, i, 2 * TF_PI * r.freq_hz[i], &e[i]);
        if (st != TF_OK)
            tf_diag_set(d, st, 0, "fem out-of-plane mode %zu: energies failed (%s)", i + 1, tf_status_name(st));
        else
            *nout = i + 1;
    }
    tf_fem_result_clear(&r);
    return st;
}

tf_status tf_oop_buckling_lower(tf_oop *w, tf_solver *s, const tf_config *c, double *n0, double *n1, double rtol,
                                double rpm_cap, double *rpm, int *found, int *from_oop, tf_diag *d)
{
    double ro = 0;
    int fo = 0;
    *from_oop = 0;
    tf_status st = tf_solver_preload_parts(s, c, n0, n1, d);
    if (st == TF_OK) st = tf_oop_buckling_below(w, c, n0, n1, rtol, *found ? *rpm : rpm_cap, &ro, &fo, d);
    if (st == TF_OK && fo && (!*found || ro < *rpm)) {
        *rpm = ro;
        *found = *from_oop = 1;
    }
    return st;
}
