/* tmfreq: certified root search (see roots.h). */
#include "roots.h"

#include "tmfreq/limits.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#define TF_ROOTS_MAX_DEPTH 400     /* bisection levels; a double has ~2100 */
#define TF_ROOTS_BRENT_ITERS 200
#define TF_ROOTS_DELTA 1.0          /* Brent's step test, relative to tol (see below) */
#define TF_ROOTS_GROW 2.0          /* factor of the upper-bound search */
/* Brent only on an interval with b <= TF_ROOTS_BRENT_SPAN * a: wider ones
 * are split first (by the count, at the geometric mean), so that a root is
 * refined under a plan near its own frequency.  The frequency function's
 * rounding depends on its plan (the engine's stiff/soft basis weighs joint
 * masses at the plan's top frequency): a 0.11 Hz mode refined under a 52 Hz
 * plan, where a sweep's prediction had missed it, came out 7.5e-9 off. */
#define TF_ROOTS_BRENT_SPAN 2.0
#define TF_ROOTS_MAX_GROW 400

typedef struct {
    double om;
    long n;        /* count of non-zero roots below om */
    int sign;      /* of Delta, under the plan `plan`  */
    double logabs;
    double plan;   /* omega_max of the plan it was evaluated under */
} point;

typedef struct {
    const tf_freqfun *f;
    const tf_roots_opts *o;
    double *out;
    size_t cap, nout, want;  /* want: stop after this many (SIZE_MAX for fmax) */
    tf_roots_stats st;
    size_t max_evals;
    tf_status err;
    tf_diag *d;
    double cur_plan;   /* the plan in force (0: none yet) */
} search;

/* Evaluate at om under the plan for plan_om (>= om).  A count is exact
 * under any valid plan and most accurate under the plan for om itself;
 * Brent's evaluations keep the plan of their bracket, so that the sign of
 * Delta is consistent within it. */
static int eval_at(search *s, double om, double plan_om, point *p)
{
    size_t c = 0;
    int sg = 0;
    double lg = 0;
    if (s->st.nevals >= s->max_evals) {
        s->err = tf_diag_set(s->d, TF_ERR_NUMERIC, 0,
                             "root search: more than %zu evaluations", s->max_evals);
        return 0;
    }
    s->st.nevals++;
    if (plan_om != s->cur_plan) {
        tf_status pst = s->f->plan(s->f->ctx, plan_om);
        if (pst != TF_OK) {
            s->err = tf_diag_set(s->d, pst, 0, "frequency function: no plan up to omega = %.6g rad/s%s",
                                 plan_om, pst == TF_ERR_NOMEM ? " (out of memory)" : "");
            return 0;
        }
        s->cur_plan = plan_om;
    }
    tf_status st = s->f->eval(s->f->ctx, om, &c, &sg, &lg);
    if (st == TF_ERR_LIMIT) {
        s->err = tf_diag_set(s->d, st, 0, "root search stopped at omega = %.6g rad/s: %s", om, TF_LIMIT_WORK_TEXT);
        return 0;
    }
    if (st != TF_OK) {
        s->err = tf_diag_set(s->d, st, 0, "frequency function failed at omega = %.6g rad/s%s", om,
                             st == TF_ERR_NOMEM ? " (out of memory)" : "");
        return 0;
    }
    if (c < s->o->nzero) {
        s->err = tf_diag_set(s->d, TF_ERR_NUMERIC, 0,
                             "root count %zu below the %zu zero-frequency modes at omega = %.6g rad/s",
                             c, s->o->nzero, om);
        return 0;
    }
    p->om = om;
    p->n = (long)(c - s->o->nzero);
    p->sign = sg;
    p->logabs = lg;
    p->plan = plan_om;
    return 1;
}

static int eval_point(search *s, double om, point *p) { return eval_at(s, om, om, p); }

static void emit(search *s, double om, long mult)
{
    for (long i = 0; i < mult && s->nout < s->want; i++) {
        if (s->nout >= s->cap) {
            s->nout++;
            continue;
        }
        s->out[s->nout++] = om;
    }
}

typedef struct {
    search *s;
    double lref;
    int failed;
    double plan;   /* the bracket's plan */
    point ends[2]; /* the bracket's ends, already evaluated under it */
} brent_ctx;

static double brent_value(const brent_ctx *b, const point *p)
{
    if (p->sign == 0) return 0.0;
    double e = p->logabs - b->lref;
    if (e > 700) e = 700;
    return p->sign * exp(e);
}

static double brent_fn(double om, void *vp)
{
    brent_ctx *b = vp;
    point p;
    for (int i = 0; i < 2; i++)
        if (om == b->ends[i].om) return brent_value(b, &b->ends[i]);
    if (b->failed || !eval_at(b->s, om, b->plan, &p)) {
        b->failed = 1;
        return 0.0; /* stops the solver at once */
    }
    return brent_value(b, &p);
}

/* One root in (a.om, b.om): fix the plan for the bracket, and if Delta
 * changes sign over it, Brent.  Returns 1 when done, 0 when Brent cannot be
 * used (no sign change), -1 on failure (s->err set: an evaluation failed or
 * out of memory). */
static int refine_brent(search *s, const point *a, const point *b, double *root)
{
    point pa = *a, pb = *b;
    double plan = a->plan;
    if (!(a->plan == b->plan && b->plan >= b->om)) {
        plan = b->om;
        if (!eval_at(s, a->om, plan, &pa) || !eval_at(s, b->om, plan, &pb)) return -1;
    }
    if (pa.sign * pb.sign >= 0) return 0;
    brent_ctx bc = { s, pa.logabs > pb.logabs ? pa.logabs : pb.logabs, 0, plan, { pa, pb } };
    gsl_function F = { brent_fn, &bc };
    gsl_root_fsolver *so = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!so) {
        s->err = tf_diag_set(s->d, TF_ERR_NOMEM, 0, "out of memory");
        return -1;
    }
    int ok = 0;
    if (gsl_root_fsolver_set(so, &F, a->om, b->om) == GSL_SUCCESS) {
        double rprev = 0.5 * (a->om + b->om);
        for (int it = 0; it < TF_ROOTS_BRENT_ITERS && !bc.failed; it++) {
            int rs = gsl_root_fsolver_iterate(so);
            double lo = gsl_root_fsolver_x_lower(so), hi = gsl_root_fsolver_x_upper(so);
            double r = gsl_root_fsolver_root(so);
            if (rs != GSL_SUCCESS) break;
            /* done when the bracket is within tol, or when the last step
             * moved the estimate by less than tol (GSL's delta test): after
             * an interpolation step (superlinear) the error is far below the
             * step, after a bisection step it is below the half-bracket */
            if (gsl_root_test_interval(lo, hi, 0.0, s->o->tol) == GSL_SUCCESS ||
                (it > 0 && gsl_root_test_delta(r, rprev, 0.0, TF_ROOTS_DELTA * s->o->tol) == GSL_SUCCESS)) {
                *root = r;
                ok = 1;
                break;
            }
            rprev = r;
        }
    }
    gsl_root_fsolver_free(so);
    if (bc.failed) return -1;
    return ok;
}

static int solve(search *s, const point *a, const point *b, int depth)
{
    if (s->nout >= s->want) return 1;
    long k = b->n - a->n;
    if (k <= 0) return 1;
    double width = b->om - a->om;
    if (width <= s->o->tol * b->om || depth > TF_ROOTS_MAX_DEPTH) {
        /* k roots within the tolerance: a root of multiplicity k.  When k is
         * odd Delta still changes sign: let Brent place it more finely. */
        double r = 0.5 * (a->om + b->om);
        if ((k % 2) == 1 && a->om > 0) {
            double rb;
            int rc = refine_brent(s, a, b, &rb);
            if (rc < 0) return 0;
            if (rc == 1) r = rb;
        }
        emit(s, r, k);
        s->st.nbisect_only++;
        return 1;
    }
    if (k == 1 && a->om > 0 && b->om <= TF_ROOTS_BRENT_SPAN * a->om) {
        double r;
        int rc = refine_brent(s, a, b, &r);
        if (rc < 0) return 0;
        if (rc == 1) {
            emit(s, r, 1);
            s->st.nbrent++;
            return 1;
        }
    }
    point m;
    double mid = a->om > 0 && b->om > TF_ROOTS_BRENT_SPAN * a->om ? sqrt(a->om * b->om) : 0.5 * (a->om + b->om);
    if (!eval_point(s, mid, &m)) return 0;
    if (m.n < a->n || m.n > b->n) {
        s->err = tf_diag_set(s->d, TF_ERR_NUMERIC, 0,
                             "root count not monotone near omega = %.6g rad/s (%ld, %ld, %ld)",
                             m.om, a->n, m.n, b->n);
        return 0;
    }
    return solve(s, a, &m, depth + 1) && solve(s, &m, b, depth + 1);
}

tf_status tf_roots_find(const tf_freqfun *f, const tf_roots_opts *o, double *omega_out,
                        size_t cap, size_t *nfound, tf_roots_stats *stats, tf_diag *d)
{
    if (!f || !f->eval || !f->plan || !o || !nfound || !(o->tol > 0) ||
        (o->omega_max <= 0 && o->nmodes == 0) || (cap > 0 && !omega_out))
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_roots_find: bad arguments");
    search s = { 0 };
    s.f = f;
    s.o = o;
    s.out = omega_out;
    s.cap = cap;
    s.d = d;
    s.max_evals = o->max_evals ? o->max_evals : 100000;
    s.want = o->omega_max > 0 ? (size_t)-1 : o->nmodes;
    *nfound = 0;

    point prev = { 0.0, 0, 0, 0.0, 0.0 }, ptop;
    int ok = 1, have_top = 0;
    if (o->omega_max > 0) {
        if (!eval_point(&s, o->omega_max, &ptop)) return s.err;
        have_top = 1;
        if ((size_t)ptop.n > cap) { /* the count says so before any root is sought */
            *nfound = (size_t)ptop.n;
            return tf_diag_set(d, TF_ERR_USAGE, 0, "%zu frequencies found, room for %zu", *nfound, cap);
        }
    }
    /* brackets around the predicted roots, both ends under the bracket's
     * plan so that Brent can use them as they are */
    if (o->guess && o->nguess > 0 && o->guess_rel > 0) {
        for (size_t i = 0; i < o->nguess && ok && s.nout < s.want; i++) {
            double lo = o->guess[i] * (1 - o->guess_rel), hi = o->guess[i] * (1 + o->guess_rel);
            if (i + 1 < o->nguess) {
                /* keep the brackets of neighbours apart */
                double mid = sqrt(o->guess[i] * o->guess[i + 1]);
                if (hi > mid) hi = mid;
            }
            if (lo < prev.om) lo = prev.om;
            if (!(hi > lo) || (have_top && hi >= ptop.om)) break;
            point pl, ph;
            if (lo > prev.om) {
                if (!eval_at(&s, lo, hi, &pl)) return s.err;
                ok = solve(&s, &prev, &pl, 0);
                prev = pl;
            }
            if (!ok) break;
            if (!eval_at(&s, hi, hi, &ph)) return s.err;
            ok = solve(&s, &prev, &ph, 0);
            prev = ph;
        }
    }
    if (ok && s.nout < s.want && !have_top) {
        /* the upper bound: grow until the count covers the wanted modes,
         * solving each stretch on the way */
        double top = prev.om > 0 ? prev.om * TF_ROOTS_GROW
                                 : (o->omega_start > 0 ? o->omega_start : 1.0);
        for (int grown = 0; ok && s.nout < s.want; grown++) {
            if (grown > TF_ROOTS_MAX_GROW || !isfinite(top))
                return tf_diag_set(d, TF_ERR_NUMERIC, 0,
                                   "root search: found only %zu of %zu frequencies below %.6g rad/s",
                                   s.nout, o->nmodes, top);
            if (!eval_point(&s, top, &ptop)) return s.err;
            ok = solve(&s, &prev, &ptop, 0);
            prev = ptop;
            top *= TF_ROOTS_GROW;
        }
        s.st.omega_top = prev.om;
    } else if (ok && s.nout < s.want) {
        ok = solve(&s, &prev, &ptop, 0);
        s.st.omega_top = ptop.om;
    }
    if (!ok || s.err != TF_OK) return s.err;
    if (s.nout > cap) {
        *nfound = s.nout;
        return tf_diag_set(d, TF_ERR_USAGE, 0, "%zu frequencies found, room for %zu", s.nout, cap);
    }
    if (o->omega_max <= 0 && s.nout < o->nmodes)
        return tf_diag_set(d, TF_ERR_NUMERIC, 0, "root search found %zu of %zu frequencies",
                           s.nout, o->nmodes);
    *nfound = s.nout;
    if (stats) *stats = s.st;
    return TF_OK;
}
