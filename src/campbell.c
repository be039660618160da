/* tmfreq: self-consistent critical speeds with the running-speed preload
 * (critical.h: tf_campbell_*). */
#include "tmfreq/critical.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>

#include "oop.h"
#include "speed.h"
#include "tmfreq/kinematics.h"

#define CAMPBELL_GRID 24        /* speeds sampled between the ends          */
#define CAMPBELL_THETA_TOL 1e-5 /* deg: refinement of an extreme's angle    */
#define CAMPBELL_RPM_RTOL 1e-10 /* band ends, relative                      */
#define CAMPBELL_BUCKLE_RTOL 1e-12
#define CAMPBELL_BUCKLE_CAP 2.0 /* buckling speeds solved up to this x rpm_to */
#define CAMPBELL_MAXIT 200

/* The cycle sampled at one speed. */
typedef struct {
    double *f;              /* nang x nm: frequencies at speed rpm, Hz            */
    size_t *nf;             /* nang: frequencies found per angle                 */
    size_t next;            /* modes found at every angle                        */
    double rpm;             /* speed of the samples (NAN: none)                  */
} cycle;

struct tf_campbell {
    const tf_model *m;
    tf_campbell_opts o;
    tf_sweep *sw;           /* the sampled cycle (the caller's angles)           */
    tf_solver *sol;         /* refinement between sampled angles                 */
    tf_kin *kin;
    tf_config *cfg;
    size_t nang, nm;        /* angles, modes                                     */
    double *ang;            /* nang: sample angles, deg                          */
    cycle cur;              /* the samples of extremes()                         */
    cycle grid[2];          /* the samples of the last two grid speeds (bands)    */
    cycle *dst;             /* where sample_row writes                           */
    int rows;               /* 1: sample_row hands the rows to o.row              */
    double *fmin, *fmax;    /* nm: refined extremes of cur (where `have`)          */
    unsigned char *have;    /* 2 nm: fmin (0..nm-1), fmax (nm..) made for cur       */
    double *amin, *amax;    /* nm: their angles, deg                             */
    size_t next;            /* modes with extremes                               */
    double *work;           /* nm: one solve's frequencies                       */
    tf_oop *oop;            /* TF_SWEEP_OUT: the out-of-plane solves             */
    double *wout, *wmer;    /* TF_SWEEP_OUT: nm each, out of plane and merged    */
    double *npl, *n0, *n1;  /* TF_SWEEP_OUT: 3 per link, the preload and its parts */
    tf_status err;          /* first failure inside a GSL callback                */
    tf_track *trk;          /* track: the tracker of the sampled sweeps           */
    int noted;              /* track: the first tracked sweep has been run        */
    double prev_ang;        /* track: the last sampled row's angle, deg           */
    double alo, ahi;        /* the reachable crank range, deg (alo > ahi: full)   */
    tf_diag *d;
};

/* 1 on success (the arrays of na angles of nm modes), 0 out of memory. */
static int cycle_alloc(cycle *y, size_t na, size_t nm)
{
    y->f = malloc(na * nm * sizeof *y->f);
    y->nf = calloc(na, sizeof *y->nf);
    y->next = 0;
    y->rpm = NAN;
    return y->f && y->nf;
}

static void cycle_free(cycle *y)
{
    free(y->f);
    free(y->nf);
}

void tf_campbell_free(tf_campbell *c)
{
    if (!c) return;
    tf_solver_free(c->sol);
    tf_oop_free(c->oop);
    free(c->wout);
    free(c->wmer);
    free(c->npl); free(c->n0); free(c->n1);
    tf_track_free(c->trk);
    tf_kin_free(c->kin);
    tf_config_free(c->cfg);
    free(c->ang); free(c->fmin); free(c->fmax);
    cycle_free(&c->cur);
    cycle_free(&c->grid[0]);
    cycle_free(&c->grid[1]);
    free(c->amin); free(c->amax); free(c->work); free(c->have);
    free(c);
}

tf_status tf_campbell_alloc(const tf_model *m, const tf_campbell_opts *o, tf_sweep *sw, tf_campbell **out,
                            tf_diag *d)
{
    *out = NULL;
    if (!m || !o || !sw || o->nharm == 0 || !(o->rpm_to > o->rpm_from) || !(o->rpm_from >= 0))
        return tf_diag_set(d, TF_ERR_USAGE, 0, "critical: a speed range 0 <= FROM < TO and harmonics are needed");
    tf_campbell *c = calloc(1, sizeof *c);
    if (!c) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the critical speeds");
    c->m = m;
    c->o = *o;
    c->sw = sw;
    c->nang = tf_sweep_count(sw);
    c->nm = o->solver.nmodes;
    c->rows = 1;
    size_t na = c->nang ? c->nang : 1, nm = c->nm ? c->nm : 1;
    tf_status st = TF_OK;
    if (na > SIZE_MAX / nm / sizeof(double)) st = tf_diag_set(d, TF_ERR_USAGE, 0, "critical: too many angles");
    if (st == TF_OK) st = tf_kin_alloc(m, &c->kin, d);
    if (st == TF_OK) st = tf_solver_alloc(m, &o->solver, &c->sol, d);
    if (st == TF_OK && o->track) {
        tf_solver_opts to = o->solver;
        to.nmodes += TF_TRACK_EXTRA;
        st = tf_track_alloc(m, &to, 0.0, c->nm, &c->trk, d);
        if (st == TF_OK && o->planes & TF_SWEEP_OUT) st = tf_track_set_planes(c->trk, o->planes, d);
    }
    if (st == TF_OK && o->planes & TF_SWEEP_OUT) {
        st = tf_oop_alloc(m, nm, &c->oop, d);
        size_t np = 3 * (m->nlink ? m->nlink : 1);
        c->npl = malloc(np * sizeof *c->npl);
        c->n0 = malloc(np * sizeof *c->n0);
        c->n1 = malloc(np * sizeof *c->n1);
        if (st == TF_OK && (!(c->wout = malloc(nm * sizeof *c->wout)) || !(c->wmer = malloc(nm * sizeof *c->wmer)) ||
                            !c->npl || !c->n0 || !c->n1))
            st = tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the critical speeds");
    }
    if (st == TF_OK) {
        c->cfg = tf_config_alloc(m);
        c->ang = malloc(na * sizeof *c->ang);
        int ok = cycle_alloc(&c->cur, na, nm) & cycle_alloc(&c->grid[0], na, nm) & cycle_alloc(&c->grid[1], na, nm);
        if (!ok) st = tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the critical speeds");
        c->fmin = malloc(nm * sizeof *c->fmin);
        c->fmax = malloc(nm * sizeof *c->fmax);
        c->amin = malloc(nm * sizeof *c->amin);
        c->amax = malloc(nm * sizeof *c->amax);
        c->have = calloc(2 * nm, 1);
        c->work = malloc(nm * sizeof *c->work);
        if (!c->cfg || !c->ang || !c->fmin || !c->fmax || !c->amin || !c->amax || !c->work || !c->have)
            st = tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the critical speeds");
    }
    if (st != TF_OK) {
        tf_campbell_free(c);
        return st;
    }
    for (size_t i = 0; i < c->nang; i++) c->ang[i] = (double)tf_sweep_angle(sw, i);
    int full = 1;
    tf_diag dr = { 0, "" };
    c->alo = 1.0;
    c->ahi = 0.0;
    if (tf_kin_range(c->kin, &full, &c->alo, &c->ahi, &dr) != TF_OK || full || !(c->ahi > c->alo)) {
        c->alo = 1.0;
        c->ahi = 0.0;
    }
    *out = c;
    return TF_OK;
}

/* ---- the cycle at one speed ----------------------------------------------- */

static tf_status sample_row(void *ctx, const tf_sweep_row *r, tf_diag *d)
{
    tf_campbell *c = ctx;
    size_t n = r->n < c->nm ? r->n : c->nm;
    if (c->trk) {
        tf_track_event ev;
        tf_status st = tf_track_row(c->trk, r, c->dst->f + r->index * c->nm, &ev, d);
        if (st != TF_OK) return st;
        n = c->nm;
        if (!c->noted && c->o.track_note && r->index > 0) c->o.track_note(c->o.row_ctx, &ev, c->prev_ang, r->angle_deg);
        c->prev_ang = r->angle_deg;
    } else {
        memcpy(c->dst->f + r->index * c->nm, r->freq_hz, n * sizeof *r->freq_hz);
    }
    c->dst->nf[r->index] = n;
    if (c->o.row && c->rows) return c->o.row(c->o.row_ctx, r, d);
    return TF_OK;
}

/* Mode k's frequency at crank angle a (deg) at the solver's speed: the
 * position continued from the last one (a short step), the roots
 * predicted by the guesses g (ng of them, may be NULL). */
static tf_status freq_at_planes(tf_campbell *c, double a, size_t k, double *f);

static tf_status freq_at(tf_campbell *c, double a, size_t k, const double *g, size_t ng, double *f)
{
    if (c->oop) return freq_at_planes(c, a, k, f);
    tf_status st = tf_kin_step(c->kin, a, c->cfg, c->d);
    size_t n = 0, nz = 0;
    if (st == TF_OK) st = tf_solver_set_modes(c->sol, k + 1);
    if (st == TF_OK) st = tf_solver_run(c->sol, c->cfg, g, ng < k + 1 ? ng : k + 1, c->work, c->nm, &n, &nz, c->d);
    if (st == TF_OK && n <= k) st = tf_diag_set(c->d, TF_ERR_NUMERIC, 0, "mode %zu not found at %.10g deg", k + 1, a);
    if (st == TF_OK) *f = c->work[k];
    return st;
}

/* freq_at over the planes of the sweep (TF_SWEEP_OUT): mode k of the
 * lowest k + 1 of each plane selected, merged as the sweep merges them (an
 * in-plane one first where equal); no guesses (the samples' modes are of
 * either plane).  With a preload (the solver's speed, gravity, loads) the
 * out-of-plane problem carries the configuration's axial forces from the
 * in-plane static solution, as the sweep's samples do. */
static tf_status freq_at_planes(tf_campbell *c, double a, size_t k, double *f)
{
    tf_status st = tf_kin_step(c->kin, a, c->cfg, c->d);
    size_t nin = 0, nout = 0, nz = 0;
    double rpm = tf_solver_speed(c->sol);
    if (st == TF_OK && (rpm > 0 || tf_speed_has_static(c->m))) {
        st = tf_solver_preload(c->sol, c->cfg, c->npl, c->d);
        if (st == TF_OK) st = tf_oop_set_preload(c->oop, c->npl, rpm, c->d);
    }
    if (st == TF_OK && c->o.planes & TF_SWEEP_IN) st = tf_solver_set_modes(c->sol, k + 1);
    if (st == TF_OK && c->o.planes & TF_SWEEP_IN)
        st = tf_solver_run(c->sol, c->cfg, NULL, 0, c->work, c->nm, &nin, &nz, c->d);
    if (st == TF_OK)
        st = tf_oop_run(c->oop, c->cfg, k + 1, 0, c->o.solver.tol, NULL, 0, c->wout, c->nm, &nout, &nz, c->d);
    size_t i = 0, j = 0, r = 0;
    for (; st == TF_OK && r <= k && (i < nin || j < nout); r++)
        c->wmer[r] = j >= nout || (i < nin && c->work[i] <= c->wout[j]) ? c->work[i++] : c->wout[j++];
    if (st == TF_OK && r <= k) st = tf_diag_set(c->d, TF_ERR_NUMERIC, 0, "mode %zu not found at %.10g deg", k + 1, a);
    if (st == TF_OK) *f = c->wmer[k];
    return st;
}

typedef struct { tf_campbell *c; size_t k; double sgn; const double *g; size_t ng; } ext_ctx;

static double ext_fn(double a, void *vp)
{
    ext_ctx *e = vp;
    double f = 0;
    if (e->c->err != TF_OK) return 0;
    tf_status st = freq_at(e->c, a, e->k, e->g, e->ng, &f);
    if (st != TF_OK) {
        e->c->err = st;
        return 0;
    }
    return e->sgn * f;
}

/* Brent's minimiser (GSL) of sgn f_k(theta) on [lo, hi] from x, with the
 * values there (sgn f: flo, fm, fhi, fm below both); guesses g.  On return
 * *fx, *ax hold the best value (f, not sgn f) and its angle. */
static tf_status brent_extreme(tf_campbell *c, size_t k, double sgn, double lo, double x, double hi, double flo,
                               double fm, double fhi, const double *g, size_t ng, double *fx, double *ax)
{
    ext_ctx e = { c, k, sgn, g, ng };
    gsl_function F = { ext_fn, &e };
    gsl_min_fminimizer *s = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    if (!s) return tf_diag_set(c->d, TF_ERR_NOMEM, 0, "out of memory");
    c->err = TF_OK;
    int gs = gsl_min_fminimizer_set_with_values(s, &F, x, fm, lo, flo, hi, fhi);
    for (int it = 0; gs == GSL_SUCCESS && it < CAMPBELL_MAXIT && c->err == TF_OK; it++) {
        if (gsl_min_fminimizer_iterate(s) != GSL_SUCCESS) break;
        double a = gsl_min_fminimizer_x_lower(s), b = gsl_min_fminimizer_x_upper(s);
        if (gsl_min_test_interval(a, b, CAMPBELL_THETA_TOL, 0.0) == GSL_SUCCESS) break;
    }
    double best = sgn * gsl_min_fminimizer_f_minimum(s), at = gsl_min_fminimizer_x_minimum(s);
    gsl_min_fminimizer_free(s);
    if (c->err != TF_OK) return c->err;
    *fx = sgn * fm;
    *ax = x;
    if (sgn * best < fm) {
        *fx = best;
        *ax = at;
    }
    return TF_OK;
}

/* Refine an extreme of mode k sampled at index j of y (sgn +1: minimum,
 * -1: maximum) between the neighbouring samples, at the solver's speed
 * (y's). */
static tf_status refine_extreme(tf_campbell *c, const cycle *y, size_t k, size_t j, double sgn, double *fx,
                                double *ax)
{
    size_t n = c->nang, nm = c->nm;
    const double *f = y->f;
    *fx = f[j * nm + k];
    *ax = c->ang[j];
    if (n < 3 || j == 0 || j + 1 >= n || y->nf[j - 1] <= k || y->nf[j + 1] <= k) return TF_OK;
    double flo = sgn * f[(j - 1) * nm + k], fhi = sgn * f[(j + 1) * nm + k], fm = sgn * *fx;
    if (!(fm < flo && fm < fhi)) return TF_OK; /* flat: the sample is the extreme */
    return brent_extreme(c, k, sgn, c->ang[j - 1], c->ang[j], c->ang[j + 1], flo, fm, fhi, f + j * nm, y->nf[j],
                         fx, ax);
}

/* 1 when the angles x - h .. x + h lie in the reachable crank range. */
static int reachable(const tf_campbell *c, double x, double h)
{
    return c->alo > c->ahi || (x - h >= c->alo && x + h <= c->ahi);
}

/* The extreme of mode k at speed rpm near angle a0 (where it was at a
 * nearby speed): sgn f_k at a0 - h, a0, a0 + h (h: the sample spacing),
 * moved by h towards the better side until bracketed (at most 4 moves),
 * then Brent, all within the reachable crank range.  *ok = 0 when no
 * bracket was found. */
static tf_status local_extreme(tf_campbell *c, size_t k, double sgn, double rpm, double a0, double h, double *fx,
                               double *ax, int *ok)
{
    *ok = 0;
    if (!reachable(c, a0, h)) return TF_OK;
    double speed = c->o.frozen ? 0.0 : rpm;
    tf_status st = tf_solver_set_speed(c->sol, speed, c->d);
    double x = a0, v[3];
    for (int i = 0; st == TF_OK && i < 3; i++) {
        st = freq_at(c, x + (double)(i - 1) * h, k, NULL, 0, &v[i]);
        v[i] *= sgn;
    }
    for (int mv = 0; st == TF_OK && mv < 4 && !(v[1] < v[0] && v[1] < v[2]); mv++) {
        double dir = v[0] < v[2] ? -1.0 : 1.0;
        if (!reachable(c, x + dir * h, h)) break;
        x += dir * h;
        if (dir < 0) { v[2] = v[1]; v[1] = v[0]; }
        else { v[0] = v[1]; v[1] = v[2]; }
        double t = 0;
        st = freq_at(c, x + dir * h, k, NULL, 0, &t);
        if (dir < 0) v[0] = sgn * t;
        else v[2] = sgn * t;
    }
    if (st != TF_OK || !(v[1] < v[0] && v[1] < v[2])) return st;
    *ok = 1;
    return brent_extreme(c, k, sgn, x - h, x, x + h, v[0], v[1], v[2], NULL, 0, fx, ax);
}

/* A candidate for the extreme of mode k (sgn +1: minimum, -1: maximum):
 * sample i of y is a local extreme of the samples within CAMPBELL_NEAR of
 * the global one. */
#define CAMPBELL_NEAR 0.05
static int candidate(const tf_campbell *c, const cycle *y, size_t k, size_t i, double sgn, double best)
{
    const double *f = y->f;
    size_t nm = c->nm, n = c->nang;
    double v = sgn * f[i * nm + k];
    if (i > 0 && sgn * f[(i - 1) * nm + k] < v) return 0;
    if (i + 1 < n && sgn * f[(i + 1) * nm + k] < v) return 0;
    return v <= sgn * best + CAMPBELL_NEAR * fabs(best);
}

/* The sampled extreme of mode k in y (sgn +1: minimum, -1: maximum): *fx,
 * its angle *ax (deg). */
static void sampled_extreme(const tf_campbell *c, const cycle *y, size_t k, double sgn, double *fx, double *ax)
{
    size_t j = 0, nm = c->nm;
    for (size_t i = 1; i < c->nang; i++)
        if (sgn * y->f[i * nm + k] < sgn * y->f[j * nm + k]) j = i;
    *fx = y->f[j * nm + k];
    *ax = c->ang[j];
}

/* The refined extreme of mode k over the cycle y (sgn +1: minimum, -1:
 * maximum) at y's speed: every sampled local extreme near the global one
 * refined between its neighbours, the most extreme kept. */
static tf_status refined_extreme(tf_campbell *c, const cycle *y, size_t k, double sgn, double *fx, double *ax)
{
    tf_status st = tf_solver_set_speed(c->sol, c->o.frozen ? 0.0 : y->rpm, c->d);
    if (st != TF_OK) return st;
    sampled_extreme(c, y, k, sgn, fx, ax);
    if (c->trk) return TF_OK; /* tracked modes: the sampled extremes */
    double best = *fx;
    for (size_t i = 0; i < c->nang; i++) {
        double f, a;
        if (!candidate(c, y, k, i, sgn, best)) continue;
        if ((st = refine_extreme(c, y, k, i, sgn, &f, &a)) != TF_OK) return st;
        if (sgn * f < sgn * *fx) {
            *fx = f;
            *ax = a;
        }
    }
    return TF_OK;
}

/* The cycle sampled at speed rpm into y (the sweep). */
static tf_status sample_cycle(tf_campbell *c, cycle *y, double rpm)
{
    double speed = c->o.frozen ? 0.0 : rpm;
    tf_sweep_fault fault;
    tf_status st = tf_sweep_set_speed(c->sw, speed, c->d);
    c->dst = y;
    y->rpm = NAN;
    if (st == TF_OK && c->trk) st = tf_track_reset(c->trk, speed, c->d);
    if (st == TF_OK) st = tf_sweep_run(c->sw, sample_row, c, &fault, c->d);
    if (st != TF_OK) return st;
    c->noted = 1;
    y->rpm = rpm;
    y->next = c->nm;
    for (size_t i = 0; i < c->nang; i++)
        if (y->nf[i] < y->next) y->next = y->nf[i];
    return TF_OK;
}

/* The refined extreme of mode k over the cycle at speed rpm (side 0: the
 * minimum into fmin[k], amin[k]; 1: the maximum into fmax[k], amax[k]),
 * the cycle sampled into cur unless it is at rpm; c->next: the modes
 * found at every angle (nothing refined for k >= c->next). */
static tf_status extreme_at(tf_campbell *c, double rpm, size_t k, int side)
{
    if (!(c->cur.rpm == rpm)) {
        memset(c->have, 0, 2 * c->nm);
        tf_status st = sample_cycle(c, &c->cur, rpm);
        if (st != TF_OK) return st;
    }
    c->next = c->cur.next;
    unsigned char *h = c->have + (side ? c->nm : 0) + k;
    if (k >= c->next || *h) return TF_OK;
    tf_status st = refined_extreme(c, &c->cur, k, side ? -1.0 : 1.0, side ? &c->fmax[k] : &c->fmin[k],
                                   side ? &c->amax[k] : &c->amin[k]);
    *h = st == TF_OK;
    return st;
}

/* Refined extremes of every mode over the cycle at speed rpm. */
static tf_status extremes(tf_campbell *c, double rpm)
{
    tf_status st = extreme_at(c, rpm, 0, 0);
    for (size_t k = 0; st == TF_OK && k < c->next; k++) {
        st = extreme_at(c, rpm, k, 0);
        if (st == TF_OK) st = extreme_at(c, rpm, k, 1);
    }
    return st;
}

/* ---- the lowest buckling speed over the cycle -------------------------------- */

/* The lowest buckling speed of configuration c->cfg below cap (rpm), in
 * plane and, with TF_SWEEP_OUT, out of plane (searched below the in-plane
 * one): the lower of the two. */
static tf_status buckle_below(tf_campbell *c, double cap, double *rpm, int *found, tf_diag *d)
{
    tf_status st = tf_solver_buckling_below(c->sol, c->cfg, CAMPBELL_BUCKLE_RTOL, cap, rpm, found, d);
    if (st != TF_OK || !c->oop) return st;
    int from_oop;
    return tf_oop_buckling_lower(c->oop, c->sol, c->cfg, c->n0, c->n1, CAMPBELL_BUCKLE_RTOL, cap, rpm, found, &from_oop,
                                 d);
}

typedef struct { tf_campbell *c; } buck_ctx;

static double buck_fn(double a, void *vp)
{
    tf_campbell *c = ((buck_ctx *)vp)->c;
    double rpm = 0;
    int found = 0;
    if (c->err != TF_OK) return 0;
    tf_status st = tf_kin_at(c->kin, a, c->cfg, c->d);
    if (st == TF_OK) st = buckle_below(c, HUGE_VAL, &rpm, &found, c->d);
    if (st != TF_OK) c->err = st;
    return found ? rpm : HUGE_VAL;
}

/* The neighbours of the sampled minimum jbest that were above the cap,
 * solved in full (the refinement brackets the minimum with their values). */
static tf_status uncapped(tf_campbell *c, double *v, size_t jbest, tf_diag *d)
{
    for (size_t j = jbest - 1; j <= jbest + 1; j += 2) {
        if (v[j] < HUGE_VAL) continue;
        int f = 0;
        double r = 0;
        tf_status st = tf_kin_at(c->kin, c->ang[j], c->cfg, d);
        if (st == TF_OK) st = buckle_below(c, HUGE_VAL, &r, &f, d);
        if (st != TF_OK) return st;
        v[j] = f ? r : HUGE_VAL;
    }
    return TF_OK;
}

tf_status tf_campbell_buckling(tf_campbell *c, tf_campbell_row_fn row, void *ctx, int *found, double *rpm,
                               double *angle_deg, tf_diag *d)
{
    c->d = d;
    *found = 0;
    *rpm = HUGE_VAL;
    *angle_deg = 0;
    size_t n = c->nang, jbest = 0;
    double *v = malloc((n ? n : 1) * sizeof *v), cap = CAMPBELL_BUCKLE_CAP * c->o.rpm_to;
    if (!v) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    tf_status st = TF_OK;
    for (size_t i = 0; i < n && st == TF_OK; i++) {
        int f = 0;
        double r = 0;
        st = i == 0 ? tf_kin_at(c->kin, c->ang[i], c->cfg, d) : tf_kin_step(c->kin, c->ang[i], c->cfg, d);
        if (st == TF_OK) st = buckle_below(c, cap, &r, &f, d);
        if (st != TF_OK) break;
        v[i] = f ? r : HUGE_VAL;
        if (v[i] < cap) cap = v[i]; /* only a lower one matters now */
        if (row && (st = row(ctx, i, c->ang[i], f, r, d)) != TF_OK) break;
        if (v[i] < v[jbest]) jbest = i;
    }
    if (st == TF_OK && n >= 3 && jbest > 0 && jbest + 1 < n && v[jbest] < HUGE_VAL)
        st = uncapped(c, v, jbest, d);
    if (st == TF_OK && n > 0 && v[jbest] < HUGE_VAL) {
        *found = 1;
        *rpm = v[jbest];
        *angle_deg = c->ang[jbest];
        if (n >= 3 && jbest > 0 && jbest + 1 < n && v[jbest] > 0 && v[jbest] < v[jbest - 1] &&
            v[jbest] < v[jbest + 1]) {
            buck_ctx b = { c };
            gsl_function F = { buck_fn, &b };
            gsl_min_fminimizer *s = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
            if (!s) st = tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
            c->err = TF_OK;
            if (s && gsl_min_fminimizer_set_with_values(s, &F, c->ang[jbest], v[jbest], c->ang[jbest - 1],
                                                        v[jbest - 1], c->ang[jbest + 1],
                                                        v[jbest + 1]) == GSL_SUCCESS) {
                for (int it = 0; it < CAMPBELL_MAXIT && c->err == TF_OK; it++) {
                    if (gsl_min_fminimizer_iterate(s) != GSL_SUCCESS) break;
                    if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(s), gsl_min_fminimizer_x_upper(s),
                                              CAMPBELL_THETA_TOL, 0.0) == GSL_SUCCESS)
                        break;
                }
                if (c->err == TF_OK && gsl_min_fminimizer_f_minimum(s) < *rpm) {
                    *rpm = gsl_min_fminimizer_f_minimum(s);
                    *angle_deg = gsl_min_fminimizer_x_minimum(s);
                }
            }
            if (c->err != TF_OK) st = c->err;
            gsl_min_fminimizer_free(s);
        }
    }
    free(v);
    return st;
}

/* ---- band ends ------------------------------------------------------------------ */

/* The band-edge function of mode k, harmonic h at speed n (rpm): for the
 * lower edge (lower = 1) n - 60 min f_k / h, for the upper edge
 * 60 max f_k / h - n; the band is where both are >= 0. */
static tf_status edge_fn(tf_campbell *c, size_t k, size_t h, int lower, double n, double *v)
{
    tf_status st = extreme_at(c, n, k, lower ? 0 : 1);
    if (st != TF_OK) return st;
    if (k >= c->next) return tf_diag_set(c->d, TF_ERR_NUMERIC, 0, "mode %zu not found at %.10g rpm", k + 1, n);
    *v = lower ? n - 60.0 * c->fmin[k] / (double)h : 60.0 * c->fmax[k] / (double)h - n;
    return TF_OK;
}

typedef struct { tf_campbell *c; size_t k, h; int lower; double a0, step; } edge_ctx;

/* The edge function from the extreme near angle a0 only (no sweep of the
 * cycle): the extreme moves little between neighbouring speeds. */
static double edge_gsl(double n, void *vp)
{
    edge_ctx *e = vp;
    tf_campbell *c = e->c;
    double v = 0, fx = 0, ax = 0;
    int ok = 0;
    if (c->err != TF_OK) return 0;
    tf_status st = TF_OK;
    if (e->step > 0) st = local_extreme(c, e->k, e->lower ? 1.0 : -1.0, n, e->a0, e->step, &fx, &ax, &ok);
    if (st == TF_OK && ok) {
        e->a0 = ax;
        v = e->lower ? n - 60.0 * fx / (double)e->h : 60.0 * fx / (double)e->h - n;
    } else if (st == TF_OK) {
        st = edge_fn(c, e->k, e->h, e->lower, n, &v);
    }
    if (st != TF_OK) c->err = st;
    return v;
}

/* The root of an edge function in [a, b] (values of opposite signs), by
 * Brent's method (GSL) to CAMPBELL_RPM_RTOL; a0: the extreme's angle at a. */
static tf_status edge_root(tf_campbell *c, size_t k, size_t h, int lower, double a, double b, double a0,
                           double *root)
{
    double step = c->nang >= 2 && !c->trk ? fabs(c->ang[1] - c->ang[0]) : 0.0; /* 0: whole sweeps */
    edge_ctx e = { c, k, h, lower, a0, step };
    gsl_function F = { edge_gsl, &e };
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!s) return tf_diag_set(c->d, TF_ERR_NOMEM, 0, "out of memory");
    c->err = TF_OK;
    *root = 0.5 * (a + b);
    if (gsl_root_fsolver_set(s, &F, a, b) == GSL_SUCCESS) {
        for (int it = 0; it < CAMPBELL_MAXIT && c->err == TF_OK; it++) {
            if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS) break;
            double lo = gsl_root_fsolver_x_lower(s), hi = gsl_root_fsolver_x_upper(s);
            *root = gsl_root_fsolver_root(s);
            if (gsl_root_test_interval(lo, hi, 0.0, CAMPBELL_RPM_RTOL) == GSL_SUCCESS) break;
        }
    }
    gsl_root_fsolver_free(s);
    return c->err;
}

typedef struct { tf_band *b; size_t n, cap; } band_list;

static tf_status band_add(band_list *L, size_t k, size_t h, double lo, double hi, tf_diag *d)
{
    if (L->n > 0) { /* merge with an adjacent interval of the same band */
        tf_band *p = &L->b[L->n - 1];
        if (p->mode == k + 1 && p->harmonic == h && lo <= p->rpm_high * (1 + 1e-14)) {
            if (hi > p->rpm_high) p->rpm_high = hi;
            return TF_OK;
        }
    }
    if (L->n == L->cap) {
        size_t nc = L->cap ? 2 * L->cap : 16;
        tf_band *nb = nc <= SIZE_MAX / sizeof *nb ? realloc(L->b, nc * sizeof *nb) : NULL;
        if (!nb) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the bands");
        L->b = nb;
        L->cap = nc;
    }
    tf_band bd = { k + 1, h, lo, hi };
    L->b[L->n++] = bd;
    return TF_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Bands of mode k, harmonic h on [lo, hi] from the edge functions sampled at
 * the grid speeds g (vl, vu: lower and upper edge values). */
static tf_status band_of(tf_campbell *c, size_t k, size_t h, const double *g, const double *vl, const double *vu,
                         const double *al, const double *au, size_t ng, band_list *L)
{
    double brk[2 * CAMPBELL_GRID + 4];
    size_t nb = 0;
    brk[nb++] = g[0];
    brk[nb++] = g[ng - 1];
    for (int lower = 1; lower >= 0; lower--) {
        const double *v = lower ? vl : vu;
        for (size_t i = 0; i + 1 < ng; i++) {
            if ((v[i] < 0) == (v[i + 1] < 0)) continue;
            double r = 0;
            tf_status st = edge_root(c, k, h, lower, g[i], g[i + 1], (lower ? al : au)[i * c->nm + k], &r);
            if (st != TF_OK) return st;
            brk[nb++] = r;
        }
    }
    qsort(brk, nb, sizeof *brk, cmp_double);
    for (size_t i = 0; i + 1 < nb; i++) {
        double p = brk[i], q = brk[i + 1];
        if (!(q > p)) continue;
        /* the signs in (p, q): at a grid point inside, else at the midpoint */
        double a = 0, b = 0, mid = 0.5 * (p + q);
        size_t j = ng;
        for (size_t t = 0; t < ng; t++)
            if (g[t] > p && g[t] < q) { j = t; break; }
        if (j < ng) {
            a = vl[j];
            b = vu[j];
        } else {
            tf_status st = edge_fn(c, k, h, 1, mid, &a);
            if (st == TF_OK) st = edge_fn(c, k, h, 0, mid, &b);
            if (st != TF_OK) return st;
        }
        if (a >= 0 && b >= 0) {
            tf_status st = band_add(L, k, h, p, q, c->d);
            if (st != TF_OK) return st;
        }
    }
    return TF_OK;
}

/* The band search needs at each grid speed the signs of the edge
 * functions of every mode and harmonic, and the extreme's angle at the
 * lower end of each sign change (its root search starts there).
 *
 * Transfer matrix solvers get the signs from the frequency counts at the
 * harmonic lines w_h = h n / 60 (tf_solver_count, no root solved): mode k
 * (0-based) is above w_h at every sampled angle when the largest count at
 * w_h is <= k, below it when the smallest is > k.  Where a mode's sample
 * lies within CAMPBELL_NEAR of a line (the counts at w_h (1 -+ that)
 * differ) the refinement of its extreme could change the sign, and the
 * cycle is sampled in full at that speed.  Full samples refine an extreme
 * only where the refinement could change a sign (the sampled value within
 * twice the mode's largest step between neighbouring samples of the
 * line) or where a sign change starts. */
typedef struct {
    double *v[2], *a[2];    /* ng x nm: sampled or refined extremes (0: min, 1: max), angles */
    unsigned char *done[2]; /* ng x nm: refined                                       */
    signed char *sg;        /* ng x nm x nharm x 2: -1 where the edge function is < 0   */
    size_t *kfull;          /* ng: the modes sampled in full                          */
    int counts;             /* 1: signs from counts (transfer matrix, a number of modes) */
    size_t *cnt;            /* 3 nharm: one angle's counts                            */
    size_t *cmax, *cmin;    /* nharm: their extremes over the cycle at w_h               */
    double *w;              /* 3 nharm: the frequencies counted, Hz                      */
} grid_ext;

static signed char *grid_sign(const tf_campbell *c, const grid_ext *x, size_t i, size_t k, size_t h, int side)
{
    return x->sg + ((i * c->nm + k) * c->o.nharm + (h - 1)) * 2 + side;
}

/* Mode k's largest step between neighbouring samples of y. */
static double sample_step(const tf_campbell *c, const cycle *y, size_t k)
{
    double s = 0;
    for (size_t i = 0; i + 1 < c->nang; i++) {
        double e = fabs(y->f[(i + 1) * c->nm + k] - y->f[i * c->nm + k]);
        if (e > s) s = e;
    }
    return s;
}

/* The edge function at speed n of harmonic h from the extreme f (side 0:
 * the lower edge n - 60 min f / h, 1: the upper edge 60 max f / h - n). */
static double edge_value(double n, double f, size_t h, int side)
{
    return side ? 60.0 * f / (double)h - n : n - 60.0 * f / (double)h;
}

/* 1 when the refined extreme of side `side` (0: minimum, 1: maximum) of a
 * sampled value fs, within margin of it, could change the sign of an edge
 * function at speed n for some harmonic up to nharm. */
static int sign_may_change(double n, double fs, double margin, int side, size_t nharm)
{
    for (size_t h = 1; h <= nharm; h++)
        if (edge_value(n, fs, h, side) < 0 && edge_value(n, side ? fs + margin : fs - margin, h, side) >= 0)
            return 1;
    return 0;
}

/* 1 when an edge function of mode k changes sign between grid speeds i
 * and i + 1. */
static int sign_changes(const tf_campbell *c, const grid_ext *x, size_t i, size_t k, int side)
{
    for (size_t h = 1; h <= c->o.nharm; h++)
        if (*grid_sign(c, x, i, k, h, side) != *grid_sign(c, x, i + 1, k, h, side)) return 1;
    return 0;
}

static tf_status grid_refine(tf_campbell *c, const cycle *y, grid_ext *x, size_t i, size_t k, int side)
{
    size_t at = i * c->nm + k;
    if (x->done[side][at]) return TF_OK;
    x->done[side][at] = 1;
    return refined_extreme(c, y, k, side ? -1.0 : 1.0, &x->v[side][at], &x->a[side][at]);
}

/* The lowest K modes of the cycle at speed rpm into y, angle after angle
 * on the workspace's own solver (the roots continued from the previous
 * angle); no rows. */
static tf_status sample_modes(tf_campbell *c, cycle *y, double rpm, size_t K)
{
    tf_diag *d = c->d;
    size_t nm = c->nm, nz = 0;
    tf_status st = tf_solver_set_speed(c->sol, rpm, d);
    if (st == TF_OK) st = tf_solver_set_modes(c->sol, K);
    y->rpm = NAN;
    y->next = K;
    for (size_t j = 0; st == TF_OK && j < c->nang; j++) {
        st = j == 0 ? tf_kin_at(c->kin, c->ang[j], c->cfg, d) : tf_kin_step(c->kin, c->ang[j], c->cfg, d);
        const double *prev = j > 0 ? y->f + (j - 1) * nm : NULL;
        if (st == TF_OK)
            st = tf_solver_run(c->sol, c->cfg, prev, j > 0 ? y->nf[j - 1] : 0, y->f + j * nm, K, &y->nf[j], &nz, d);
        if (st == TF_OK && y->nf[j] < y->next) y->next = y->nf[j];
    }
    if (st == TF_OK) y->rpm = rpm;
    return st;
}

/* Grid speed i sampled in full into y, its lowest K modes (counts: on the
 * workspace's solver; else every mode, by the sweep): their sampled
 * extremes, refined where a sign could change; set = 1: their signs
 * recorded.  *nmode: lowered to the modes found at every angle when some
 * are missing. */
static tf_status grid_full(tf_campbell *c, cycle *y, const double *g, grid_ext *x, size_t i, size_t K, int set,
                           size_t *nmode)
{
    size_t nm = c->nm;
    tf_status st = x->counts ? sample_modes(c, y, g[i], K) : sample_cycle(c, y, g[i]);
    if (st != TF_OK) return st;
    if (y->next < K && y->next < *nmode) *nmode = y->next;
    x->kfull[i] = y->next;
    for (size_t k = 0; k < y->next; k++) {
        double margin = 2.0 * sample_step(c, y, k);
        for (int side = 0; side < 2; side++) {
            size_t at = i * nm + k;
            sampled_extreme(c, y, k, side ? -1.0 : 1.0, &x->v[side][at], &x->a[side][at]);
            x->done[side][at] = 0;
            if (sign_may_change(g[i], x->v[side][at], margin, side, c->o.nharm) &&
                (st = grid_refine(c, y, x, i, k, side)) != TF_OK)
                return st;
            for (size_t h = 1; set && h <= c->o.nharm; h++)
                *grid_sign(c, x, i, k, h, side) = edge_value(g[i], x->v[side][at], h, side) < 0 ? -1 : 1;
        }
    }
    return TF_OK;
}

/* One angle of the counted cycle at speed n: its row (the lowest
 * frequency, for the caller's notes) and its counts into x->cnt. */
static tf_status count_angle(tf_campbell *c, size_t j, size_t nw, grid_ext *x, double *f1, int cont)
{
    tf_diag *d = c->d;
    size_t nz = 0;
    if (!cont) *f1 = 0;
    tf_status st = j == 0 ? tf_kin_at(c->kin, c->ang[j], c->cfg, d) : tf_kin_step(c->kin, c->ang[j], c->cfg, d);
    if (st == TF_OK) st = tf_solver_count(c->sol, c->cfg, x->w, nw, x->cnt, c->o.row ? f1 : NULL, &nz, d);
    if (st == TF_OK && c->o.row) {
        tf_sweep_row r = { j, c->nang, c->ang[j], f1, *f1 > 0, NULL, 0, nz, 0.0, tf_kin_condition(c->kin),
                           tf_solver_evals(c->sol), j + 1 == c->nang, { 0, 0, 0 }, NULL, NULL, 0 };
        tf_solver_neglected(c->sol, r.neglected);
        st = c->o.row(c->o.row_ctx, &r, d);
    }
    return st;
}

/* The signs at grid speed i from the counts; *K: 1 + the highest mode
 * with a sample near a harmonic line (0: none), the modes to sample in
 * full. */
static tf_status grid_counts(tf_campbell *c, const double *g, grid_ext *x, size_t i, size_t *K)
{
    size_t H = c->o.nharm, nm = c->nm;
    double f1 = 0;
    *K = 0;
    for (size_t h = 1; h <= H; h++) {
        double wh = g[i] * (double)h / 60.0;
        x->w[3 * (h - 1)] = wh * (1 - CAMPBELL_NEAR);
        x->w[3 * (h - 1) + 1] = wh;
        x->w[3 * (h - 1) + 2] = wh * (1 + CAMPBELL_NEAR);
        x->cmax[h - 1] = 0;
        x->cmin[h - 1] = SIZE_MAX;
    }
    tf_status st = tf_solver_set_speed(c->sol, g[i], c->d);
    for (size_t j = 0; st == TF_OK && j < c->nang; j++) {
        if ((st = count_angle(c, j, 3 * H, x, &f1, j > 0)) != TF_OK) break;
        for (size_t h = 0; h < H; h++) {
            const size_t *q = x->cnt + 3 * h;
            size_t top = q[2] < nm ? q[2] : nm; /* modes q[0] .. q[2]-1 lie near the line */
            if (top > q[0] && top > *K) *K = top;
            if (q[1] > x->cmax[h]) x->cmax[h] = q[1];
            if (q[1] < x->cmin[h]) x->cmin[h] = q[1];
        }
    }
    for (size_t k = 0; st == TF_OK && k < nm; k++)
        for (size_t h = 1; h <= H; h++) {
            *grid_sign(c, x, i, k, h, 0) = x->cmax[h - 1] <= k ? -1 : 1; /* min f_k above w_h */
            *grid_sign(c, x, i, k, h, 1) = x->cmin[h - 1] > k ? -1 : 1;  /* max f_k below w_h */
        }
    return st;
}

/* Where a sign changes between grid speeds i - 1 and i: the extreme at
 * i - 1 refined (the root search starts from its angle), the cycle there
 * sampled in full first where it was not. */
static tf_status grid_changes(tf_campbell *c, const double *g, grid_ext *x, size_t i, size_t *nmode)
{
    cycle *yp = &c->grid[(i + 1) & 1];
    size_t need = 0;
    for (size_t k = 0; k < *nmode; k++)
        for (int side = 0; side < 2; side++)
            if (sign_changes(c, x, i - 1, k, side)) need = k + 1;
    tf_status st = TF_OK;
    if (need > x->kfull[i - 1]) {
        c->rows = 0; /* its rows were delivered */
        st = grid_full(c, yp, g, x, i - 1, x->counts ? need : c->nm, 0, nmode);
        c->rows = 1;
    }
    for (size_t k = 0; st == TF_OK && k < *nmode; k++)
        for (int side = 0; st == TF_OK && side < 2; side++)
            if (sign_changes(c, x, i - 1, k, side)) st = grid_refine(c, yp, x, i - 1, k, side);
    return st;
}

/* The signs at every grid speed g (ng), the extremes where they are
 * needed; *nmode the modes found at every grid speed. */
static tf_status grid_extremes(tf_campbell *c, const double *g, size_t ng, grid_ext *x, size_t *nmode)
{
    *nmode = c->nm;
    for (size_t i = 0; i < ng; i++) {
        size_t K = c->nm;
        tf_status st = x->counts ? grid_counts(c, g, x, i, &K) : TF_OK;
        x->kfull[i] = 0;
        if (st == TF_OK && K > 0) st = grid_full(c, &c->grid[i & 1], g, x, i, K, 1, nmode);
        if (st == TF_OK && i > 0) st = grid_changes(c, g, x, i, nmode);
        if (st != TF_OK) return st;
    }
    return TF_OK;
}

tf_status tf_campbell_bands(tf_campbell *c, double rpm_limit, tf_band **bands, size_t *nband, tf_diag *d)
{
    c->d = d;
    *bands = NULL;
    *nband = 0;
    double lo = c->o.rpm_from, hi = c->o.rpm_to;
    if (rpm_limit < hi) hi = rpm_limit * (1 - 1e-9);
    band_list L = { NULL, 0, 0 };
    if (!(hi > lo)) return TF_OK; /* it buckles below the range */
    int speedless = c->o.frozen || !c->m->drive.present;
    size_t ng = speedless ? 2 : CAMPBELL_GRID + 1, nm = c->nm;
    double *g = malloc(ng * sizeof *g), *vmin = malloc(ng * nm * sizeof *vmin), *vmax = malloc(ng * nm * sizeof *vmax);
    double *vl = malloc(ng * sizeof *vl), *vu = malloc(ng * sizeof *vu);
    double *amin = malloc(ng * nm * sizeof *amin), *amax = malloc(ng * nm * sizeof *amax);
    size_t H = c->o.nharm;
    grid_ext x = { { vmin, vmax }, { amin, amax }, { calloc(ng * nm, 1), calloc(ng * nm, 1) },
                   calloc(ng * nm * H * 2, 1), calloc(ng, sizeof(size_t)),
                   c->o.solver.method == TF_METHOD_TMM && !(c->o.solver.fmax_hz > 0) && !c->trk && !c->oop,
                   malloc(3 * H * sizeof(size_t)),
                   malloc(H * sizeof(size_t)), malloc(H * sizeof(size_t)), malloc(3 * H * sizeof(double)) };
    tf_status st = g && vmin && vmax && vl && vu && amin && amax && x.done[0] && x.done[1] && x.sg && x.kfull &&
                           x.cnt && x.cmax && x.cmin && x.w
                       ? TF_OK
                       : tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    size_t nmode = nm;
    for (size_t i = 0; st == TF_OK && i < ng; i++) g[i] = lo + (hi - lo) * (double)i / (double)(ng - 1);
    if (st == TF_OK && !speedless) st = grid_extremes(c, g, ng, &x, &nmode);
    for (size_t i = 0; speedless && st == TF_OK && i < ng; i++) {
        st = extremes(c, 0.0);
        if (st != TF_OK) break;
        if (c->next < nmode) nmode = c->next;
        memcpy(vmin + i * nm, c->fmin, c->next * sizeof *vmin);
        memcpy(vmax + i * nm, c->fmax, c->next * sizeof *vmax);
        memcpy(amin + i * nm, c->amin, c->next * sizeof *amin);
        memcpy(amax + i * nm, c->amax, c->next * sizeof *amax);
    }
    for (size_t k = 0; st == TF_OK && k < nmode; k++) {
        for (size_t h = 1; st == TF_OK && h <= c->o.nharm; h++) {
            for (size_t i = 0; !speedless && i < ng; i++) {
                vl[i] = *grid_sign(c, &x, i, k, h, 0);
                vu[i] = *grid_sign(c, &x, i, k, h, 1);
            }
            if (speedless) { /* the edges are 60 f / h themselves */
                double a = 60.0 * vmin[k] / (double)h, b = 60.0 * vmax[k] / (double)h;
                if (b >= lo && a <= hi) st = band_add(&L, k, h, a > lo ? a : lo, b < hi ? b : hi, d);
                continue;
            }
            st = band_of(c, k, h, g, vl, vu, amin, amax, ng, &L);
        }
    }
    free(g); free(vmin); free(vmax); free(vl); free(vu); free(amin); free(amax); free(x.done[0]); free(x.done[1]);
    free(x.sg); free(x.kfull); free(x.cnt); free(x.cmax); free(x.cmin); free(x.w);
    if (st != TF_OK) {
        free(L.b);
        return st;
    }
    *bands = L.b;
    *nband = L.n;
    return TF_OK;
}
