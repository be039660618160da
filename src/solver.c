/* tmfreq: frequencies of one configuration (see solver.h). */
#include "tmfreq/solver.h"
#include "topo.h"
#include "const.h"
#include "rigid.h"
#include "roots.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "dofmap.h"
#include "energy.h"
#include "linalg.h"
#include "fem.h"
#include "preload.h"
#include "speed.h"
#include "tmm.h"
#include "tmfreq/limits.h"

/* Singular value threshold of the rigid-motion count (rigid.h). */
#define TF_SOLVER_ZERO_RTOL 1e-6
/* Relative half-width of the brackets around predicted roots: without a
 * history, and the bounds of the one estimated from the history. */
#define TF_SOLVER_GUESS_REL 2e-3
#define TF_SOLVER_GUESS_MIN 1e-7
#define TF_SOLVER_HIST 3 /* past results kept for extrapolation */
/* tf_solver_buckling_rpm: a configuration that has not buckled when its
 * inertia compression reaches this many times the largest Euler load ratio
 * of a link is reported as not buckling (the compression of a buckled
 * linkage is of the order of its links' Euler loads). */
#define TF_SOLVER_BUCKLE_EULER 1e3

struct tf_solver {
    const tf_model *m;
    tf_solver_opts o;
    size_t ncap;          /* capacity: most frequencies a run returns (nmodes) */
    tf_tmm *tmm;
    tf_roots_stats st;
    double fem_roundoff;  /* of the last FEM solve (fem.h roundoff_rel) */
    double *omega;        /* ncap roots, rad/s                         */
    size_t nlast;         /* frequencies found by the last run (0: none) */
    double *guess;        /* ncap predicted roots, rad/s               */
    /* zero-mode count: the last matrix factored and its singular values */
    double *zA, *zB, *zW, *zsv;
    size_t zcap, zr, zn, zrank;
    int zvalid;
    /* continuation: the last results (Hz, ncap each), newest first */
    double *hist[TF_SOLVER_HIST];
    size_t nhist, hn;  /* results kept, frequencies in each */
    /* the quasi-static preload (speed.h): off unless a speed, gravity or a
     * load asks for it */
    double rpm;           /* crank speed, rev/min                          */
    int pre;              /* 1: the configuration carries a preload        */
    tf_kin *kin;          /* rigid-body motion of a configuration          */
    tf_motion *mo;
    tf_loadset *q[2];     /* 0: gravity and loads; 1: inertia at 1 rad/s   */
    tf_static_result *sr, *sr2; /* the TMM static solves of the two parts   */
    double *npart[2];     /* 3 per link: N of each part (N, N/m, N/m^2)    */
    double *npoly;        /* 3 per link: N at the speed                    */
    double *fl;           /* FEM loads: 4 per link, 3 per joint, 1 per rotation */
    double neglect[3];    /* the neglected rotating-frame terms of the last run */
    /* tf_solver_run on a preload: the buckled count (the count at omega = 0)
     * is certified by the root search's first evaluation under its own plan
     * (eval_cb): 0 when that count is 0 (the count only grows with omega),
     * else counted at omega = 0 under the same plan */
    int bk_pending;       /* the first evaluation has not been seen yet      */
    size_t bk_nb;         /* buckled modes found there                      */
};

static tf_status plan_cb(void *ctx, double om) { return tf_tmm_plan(((tf_solver *)ctx)->tmm, om); }

/* The frequency function of the root search (ctx: the solver), with the
 * pending buckled check at its first evaluation (bk_pending):
 * TF_ERR_BUCKLED when the count at omega = 0 is not 0 (bk_nb). */
static tf_status eval_cb(void *ctx, double om, size_t *c, int *sg, double *l)
{
    tf_solver *s = ctx;
    tf_status st = tf_tmm_eval(s->tmm, om, c, sg, l);
    if (st != TF_OK || !s->bk_pending) return st;
    s->bk_pending = 0;
    if (*c == 0) return TF_OK;
    st = tf_tmm_eval(s->tmm, 0.0, &s->bk_nb, NULL, NULL);
    if (st != TF_OK) return st;
    return s->bk_nb > 0 ? TF_ERR_BUCKLED : TF_OK;
}


/* Zero-frequency modes of configuration c: the nullity of the rigid-motion
 * constraints (rigid.h).  Along a sweep the matrix changes little from
 * one angle to the next; by Weyl's inequality each singular value moves by at
 * most delta = ||A - A_ref||_F from those of the last matrix factored, so
 * when every kept value stays above the threshold and every dropped one
 * below it, the count is the same and no new SVD is needed.  The answer is
 * exactly the one a new SVD would give.  A structure held to the ground
 * through welded links has none (tf_rigid_none): no SVD at all. */
static tf_status zero_count(tf_solver *s, const tf_config *c, size_t *nz, tf_diag *d)
{
    size_t nr = 0, nc = 0;
    tf_status st = tf_rigid_matrix(s->m, c, NULL, 0, &nr, &nc, d);
    if (st != TF_OK) return st;
    *nz = 0;
    if (nc == 0 || tf_rigid_none(s->m)) return TF_OK;
    size_t need = nr * nc;
    if (need > s->zcap || !s->zsv || s->zn < nc) {
        double *a = realloc(s->zA, need * sizeof *a);
        if (a) s->zA = a;
        double *b = realloc(s->zB, need * sizeof *b);
        if (b) s->zB = b;
        double *w = realloc(s->zW, need * sizeof *w);
        if (w) s->zW = w;
        double *v = realloc(s->zsv, nc * sizeof *v);
        if (v) s->zsv = v;
        if (!a || !b || !w || !v) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
        s->zcap = need;
        s->zvalid = 0;
    }
    st = tf_rigid_matrix(s->m, c, s->zB, s->zcap, &nr, &nc, d);
    if (st != TF_OK) return st;
    if (s->zvalid && nr == s->zr && nc == s->zn) {
        double dl = 0;
        for (size_t i = 0; i < need; i++) {
            double e = s->zB[i] - s->zA[i];
            dl += e * e;
        }
        dl = sqrt(dl);
        const double *sv = s->zsv;
        int same = sv[0] - dl > 0;
        for (size_t i = 0; same && i < nc; i++) {
            if (i < s->zrank)
                same = sv[i] - dl > TF_SOLVER_ZERO_RTOL * (sv[0] + dl);
            else
                same = sv[i] + dl <= TF_SOLVER_ZERO_RTOL * (sv[0] - dl);
        }
        if (same) {
            *nz = nc - s->zrank;
            return TF_OK;
        }
    }
    memcpy(s->zW, s->zB, need * sizeof *s->zW);
    st = tf_la_svals(nr, nc, s->zW, nr, s->zsv);
    if (st != TF_OK) {
        s->zvalid = 0;
        return tf_diag_set(d, TF_ERR_NUMERIC, 0, "SVD of the rigid-motion constraints failed");
    }
    memcpy(s->zA, s->zB, need * sizeof *s->zA);
    s->zr = nr;
    s->zn = nc;
    s->zrank = tf_rigid_rank(s->zsv, nc, TF_SOLVER_ZERO_RTOL);
    s->zvalid = 1;
    *nz = nc - s->zrank;
    return TF_OK;
}

/* The message of a plan refused by its size (tf_tmm_plan_refusal): a case
 * error at the link with the most segments, or with fmax (--fmax asked
 * beyond what a plan holds) a usage error. */
static tf_status plan_refused(const tf_solver *s, int fmax, tf_diag *d)
{
    tf_tmm_refusal r = tf_tmm_plan_refusal(s->tmm);
    const tf_model *m = s->m;
    const tf_link *k = &m->link[r.link];
    const tf_material *a = &m->mat[k->mat];
    const tf_section *q = &m->sec[k->sec];
    double L = tf_model_link_length(m, r.link), om = r.omega;
    double bl = sqrt(om * sqrt(a->rho * q->A / (a->E * q->I))) * L, kl = om * sqrt(a->rho / a->E) * L;
    if (fmax)
        return tf_diag_set(d, TF_ERR_USAGE, 0,
                           "--fmax %.10g Hz: the transfer matrix plan up to it needs %zu unknowns (%zu segments "
                           "on link '%s'), more than the limit %d: ask a lower --fmax or --modes",
                           s->o.fmax_hz, r.n, r.nseg, k->name, TF_LIMIT_PLAN_UNKNOWNS);
    return tf_diag_set(d, TF_ERR_CASE, k->line,
                       "link '%s': the transfer matrix plan up to %.6g Hz needs %zu segments on it (%zu unknowns in "
                       "all), more than the limit %d: at that frequency it holds bending waves of beta*L = %.3g "
                       "and axial waves of k*L = %.3g (slenderness L/r = %.3g; check A and I, or ask fewer modes)",
                       k->name, om / (2 * TF_PI), r.nseg, r.n, TF_LIMIT_PLAN_UNKNOWNS, bl, kl,
                       L / sqrt(q->I / q->A));
}

tf_status tf_solver_alloc(const tf_model *m, const tf_solver_opts *o, tf_solver **out, tf_diag *d)
{
    *out = NULL;
    if (!m || !o || !m->topo || !m->topo->dofs)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_solver_alloc: no finalised model or options");
    tf_status lst = tf_model_check_solvable(m, d); /* before any allocation sized by them */
    if (lst != TF_OK) return lst;
    gsl_set_error_handler_off(); /* GSL errors are statuses, never an abort */
    size_t ncap = o->nmodes > 0 ? o->nmodes : 1;
    if (ncap > SIZE_MAX / sizeof(double))
        return tf_diag_set(d, TF_ERR_USAGE, 0, "%zu modes asked: too many", ncap);
    tf_solver *s = calloc(1, sizeof *s);
    if (!s) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the solver");
    s->m = m;
    s->o = *o;
    s->ncap = ncap;
    if (o->method == TF_METHOD_TMM) {
        tf_status st = tf_tmm_alloc(m, &s->tmm, d);
        int ok = st == TF_OK;
        ok = ok && (s->omega = malloc(ncap * sizeof *s->omega)) != NULL;
        ok = ok && (s->guess = malloc(ncap * sizeof *s->guess)) != NULL;
        for (int i = 0; ok && i < TF_SOLVER_HIST; i++)
            ok = (s->hist[i] = malloc(ncap * sizeof *s->hist[i])) != NULL;
        if (!ok) {
            tf_solver_free(s);
            return st != TF_OK ? st : tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for %zu modes", ncap);
        }
        /* --fmax: the plan up to it must be within TF_LIMIT_PLAN_UNKNOWNS */
        if (o->fmax_hz > 0 && (st = tf_tmm_plan(s->tmm, 2 * TF_PI * o->fmax_hz)) != TF_OK) {
            st = st == TF_ERR_CASE ? plan_refused(s, 1, d)
                                   : tf_diag_set(d, st, 0, "no transfer matrix plan up to --fmax (%s)", tf_status_name(st));
            tf_solver_free(s);
            return st;
        }
        if (o->fmax_hz > 0 && (st = tf_tmm_plan(s->tmm, 0.0)) != TF_OK) {
            tf_solver_free(s);
            return tf_diag_set(d, st, 0, "no transfer matrix plan at omega = 0 (%s)", tf_status_name(st));
        }
    }
    *out = s;
    return TF_OK;
}

void tf_solver_free(tf_solver *s)
{
    if (!s) return;
    tf_tmm_free(s->tmm);
    free(s->omega);
    free(s->guess);
    for (int i = 0; i < TF_SOLVER_HIST; i++) free(s->hist[i]);
    free(s->zA); free(s->zB); free(s->zW); free(s->zsv);
    tf_kin_free(s->kin);
    tf_motion_free(s->mo);
    tf_loadset_free(s->q[0]);
    tf_loadset_free(s->q[1]);
    tf_static_free(s->sr);
    tf_static_free(s->sr2);
    free(s->npart[0]); free(s->npart[1]); free(s->npoly); free(s->fl);
    free(s);
}

/* ---- the quasi-static preload ---------------------------------------------- */

/* The preload's workspace, made at the first tf_solver_set_speed that needs it. */
static tf_status pre_alloc(tf_solver *s, tf_diag *d)
{
    const tf_model *m = s->m;
    if (s->npoly) return TF_OK;
    size_t nl = m->nlink, nf = 4 * nl + 3 * m->njoint + m->topo->nrot;
    s->q[0] = tf_loadset_alloc(m);
    s->q[1] = tf_loadset_alloc(m);
    s->sr = tf_static_alloc(m);
    s->sr2 = tf_static_alloc(m);
    s->mo = tf_motion_alloc(m);
    s->npart[0] = calloc(3 * nl, sizeof(double));
    s->npart[1] = calloc(3 * nl, sizeof(double));
    s->fl = calloc(nf ? nf : 1, sizeof(double));
    s->npoly = calloc(3 * nl, sizeof(double));
    if (!s->q[0] || !s->q[1] || !s->sr || !s->sr2 || !s->mo || !s->npart[0] || !s->npart[1] || !s->fl || !s->npoly)
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the preload of %zu links", nl);
    if (m->drive.present) return tf_kin_alloc(m, &s->kin, d);
    return TF_OK;
}

tf_status tf_solver_set_speed(tf_solver *s, double rpm, tf_diag *d)
{
    tf_status cs = tf_speed_check(s->m, rpm, d);
    if (cs != TF_OK) return cs;
    s->rpm = rpm;
    s->pre = rpm > 0 || tf_speed_has_static(s->m);
    if (!s->pre) return s->tmm ? tf_tmm_set_preload(s->tmm, NULL) : TF_OK;
    return pre_alloc(s, d);
}

double tf_solver_speed(const tf_solver *s) { return s->rpm; }

void tf_solver_neglected(const tf_solver *s, double out[3])
{
    for (int i = 0; i < 3; i++) out[i] = s->neglect[i];
}

static double rpm_omega(double rpm) { return rpm * (2 * TF_PI / 60.0); }

/* The sizes of the rotating-frame terms the model leaves out, against the
 * lowest frequency omega1 (rad/s) of the run just made: spin softening
 * (phi' Omega / omega1)^2, Coriolis phi' Omega / omega1, tangential
 * phi'' Omega^2 / omega1^2, the largest over the links. */
static void neglected_terms(tf_solver *s, double omega1)
{
    s->neglect[0] = s->neglect[1] = s->neglect[2] = 0;
    if (!s->pre || !(s->rpm > 0) || !(omega1 > 0)) return;
    double om = rpm_omega(s->rpm);
    for (size_t l = 0; l < s->m->nlink; l++) {
        double w = fabs(s->mo->dphi[l]) * om / omega1, a = fabs(s->mo->ddphi[l]) * om * om / (omega1 * omega1);
        if (w * w > s->neglect[0]) s->neglect[0] = w * w;
        if (w > s->neglect[1]) s->neglect[1] = w;
        if (a > s->neglect[2]) s->neglect[2] = a;
    }
}

tf_status tf_solver_set_modes(tf_solver *s, size_t nmodes)
{
    if (nmodes == 0 || nmodes > s->ncap || s->o.fmax_hz > 0) return TF_ERR_USAGE;
    s->o.nmodes = nmodes;
    return TF_OK;
}

/* The FEM's loads (fem.h layout) from a load set. */
static tf_fem_loads fem_loads(const tf_solver *s, const tf_loadset *q)
{
    const tf_model *m = s->m;
    double *lk = s->fl, *jt = lk + 4 * m->nlink, *rt = jt + 3 * m->njoint;
    for (size_t l = 0; l < m->nlink; l++) {
        lk[4 * l] = q->qx[l][0];
        lk[4 * l + 1] = q->qx[l][1];
        lk[4 * l + 2] = q->qy[l][0];
        lk[4 * l + 3] = q->qy[l][1];
    }
    for (size_t j = 0; j < m->njoint; j++) {
        jt[3 * j] = q->fx[j];
        jt[3 * j + 1] = q->fy[j];
        jt[3 * j + 2] = q->mj[j];
    }
    for (size_t r = 0; r < m->topo->nrot; r++) rt[r] = q->mrot[r];
    tf_fem_loads f = { lk, jt, rt };
    return f;
}

/* The axial force polynomials n[i] (3 per link) of the static solutions
 * under the load sets q[i], by the solver's own method (TMM or FEM: the FEM
 * cross-checks the whole chain).  The TMM solves them together (one
 * configuration, one basis) and leaves its workspace at c. */
static tf_status pre_solve(tf_solver *s, const tf_config *c, size_t nz, const tf_loadset *const *q,
                           double *const *n, size_t nq, tf_diag *d)
{
    tf_status st = TF_OK;
    if (s->o.method == TF_METHOD_FEM) {
        for (size_t i = 0; st == TF_OK && i < nq; i++) {
            tf_fem_loads fq = fem_loads(s, q[i]);
            st = tf_fem_static(s->m, c, s->o.nel, &fq, n[i], NULL, d);
        }
        return st;
    }
    tf_static_result *out[2] = { s->sr, s->sr2 };
    st = tf_tmm_set_preload(s->tmm, NULL);
    if (st == TF_OK) st = tf_tmm_static_n(s->tmm, c, nz, q, out, nq, d);
    for (size_t i = 0; st == TF_OK && i < nq; i++)
        for (size_t l = 0; l < s->m->nlink; l++)
            for (int k = 0; k < 3; k++) n[i][3 * l + k] = out[i]->link[l].n[k];
    return st;
}

/* The two parts of the preload of configuration c: npart[0] (gravity and
 * loads), npart[1] (inertia at 1 rad/s); zero where absent. */
static tf_status pre_parts(tf_solver *s, const tf_config *c, size_t nz, int inertia, tf_diag *d)
{
    const tf_model *m = s->m;
    if (nz > 0)
        return tf_diag_set(d, TF_ERR_CASE, 0,
                           "the preload needs a model with no zero-frequency mode (%zu found): hold it", nz);
    memset(s->npart[0], 0, 3 * m->nlink * sizeof(double));
    memset(s->npart[1], 0, 3 * m->nlink * sizeof(double));
    const tf_loadset *q[2];
    double *n[2];
    size_t nq = 0;
    if (tf_speed_has_static(m)) {
        tf_speed_static_loads(m, c, s->q[0]);
        q[nq] = s->q[0];
        n[nq++] = s->npart[0];
    }
    if (inertia) {
        tf_status st = tf_kin_motion(s->kin, c, s->mo, d);
        if (st != TF_OK) return st;
        tf_speed_inertia_loads(m, c, s->mo, s->q[1]);
        q[nq] = s->q[1];
        n[nq++] = s->npart[1];
    }
    if (s->o.method == TF_METHOD_TMM && nq == 0) tf_tmm_set_config(s->tmm, c);
    return nq ? pre_solve(s, c, nz, q, n, nq, d) : TF_OK;
}

/* npoly = npart[0] + omega2 npart[1]. */
static void pre_combine(tf_solver *s, double omega2)
{
    for (size_t i = 0; i < 3 * s->m->nlink; i++) s->npoly[i] = s->npart[0][i] + omega2 * s->npart[1][i];
}


static tf_status buckled_error(const tf_solver *s, const tf_config *c, size_t nb, tf_diag *d)
{
    if (!s->m->drive.present)
        return tf_diag_set(d, TF_ERR_BUCKLED, 0, "the structure buckles under its loads (%zu buckled mode%s)", nb,
                           nb == 1 ? "" : "s");
    return tf_diag_set(d, TF_ERR_BUCKLED, 0,
                       "at crank angle %.10g deg and %.10g rpm the linkage buckles under its preload (%zu buckled "
                       "mode%s)",
                       c->crank_deg, s->rpm, nb, nb == 1 ? "" : "s");
}

/* TF_ERR_CASE when the combined preload s->npoly is not finite (a speed,
 * gravity or load beyond what doubles carry). */
static tf_status pre_finite(const tf_solver *s, const tf_config *c, tf_diag *d)
{
    for (size_t i = 0; i < 3 * s->m->nlink; i++)
        if (!isfinite(s->npoly[i]))
            return tf_diag_set(d, TF_ERR_CASE, 0,
                               "at crank angle %.10g deg and %.10g rpm the preload of link '%s' is not a finite "
                               "number: the speed, gravity or loads are beyond what a double-precision analysis "
                               "can carry",
                               c->crank_deg, s->rpm, s->m->link[i / 3].name);
    return TF_OK;
}

/* Set the preload of configuration c in the TMM workspace and check that it
 * does not buckle (lazy: the check is left to the root search, bk_pending). */
static tf_status pre_tmm(tf_solver *s, const tf_config *c, size_t nz, int lazy, tf_diag *d)
{
    double om = rpm_omega(s->rpm);
    tf_status st = pre_parts(s, c, nz, s->rpm > 0, d);
    if (st != TF_OK) return st;
    pre_combine(s, om * om);
    if ((st = pre_finite(s, c, d)) != TF_OK) return st;
    st = tf_tmm_set_preload(s->tmm, s->npoly); /* the workspace is at c (pre_parts) */
    /* more segments than TF_TMM_MAX_SEGMENTS to certify a link, or more
     * plan unknowns than TF_LIMIT_PLAN_UNKNOWNS */
    if (st == TF_ERR_NUMERIC || st == TF_ERR_CASE)
        return tf_diag_set(d, TF_ERR_BUCKLED, 0,
                           "at crank angle %.10g deg and %.10g rpm the linkage buckles under its preload: a link's "
                           "compression is beyond any certified segmentation (billions of times its Euler load; "
                           "the buckled modes are not counted)",
                           c->crank_deg, s->rpm);
    size_t nb = 0;
    if (st == TF_OK && lazy) {
        s->bk_pending = 1;
        return TF_OK;
    }
    if (st == TF_OK) st = tf_tmm_buckled(s->tmm, &nb);
    if (st != TF_OK) return tf_diag_set(d, st, 0, "the preloaded transfer matrix system failed (%s)", tf_status_name(st));
    if (nb > 0) return buckled_error(s, c, nb, d);
    return TF_OK;
}

size_t tf_solver_evals(const tf_solver *s) { return s->st.nevals; }
double tf_solver_fem_roundoff(const tf_solver *s) { return s->fem_roundoff; }

static tf_status fem_run(tf_solver *s, const tf_config *c, size_t nz, tf_fem_opts *fo, tf_fem_result *r,
                         tf_diag *d);

tf_status tf_solver_check(tf_solver *s, const tf_config *c, tf_diag *d)
{
    if (!s->pre) return TF_OK;
    size_t nz = 0;
    tf_status st = zero_count(s, c, &nz, d);
    if (st != TF_OK) return st;
    if (s->o.method == TF_METHOD_TMM) return pre_tmm(s, c, nz, 0, d);
    tf_fem_opts fo = { s->o.nel, 1, 0.0, nz, 0, NULL };
    tf_fem_result r = { 0 };
    st = fem_run(s, c, nz, &fo, &r, d);
    if (st == TF_OK) tf_fem_result_clear(&r);
    return st;
}

tf_status tf_solver_preload(tf_solver *s, const tf_config *c, double *npoly, tf_diag *d)
{
    size_t nz = 0;
    tf_status st = pre_alloc(s, d);
    if (st == TF_OK) st = zero_count(s, c, &nz, d);
    if (st == TF_OK) st = pre_parts(s, c, nz, s->rpm > 0, d);
    if (st != TF_OK) return st;
    double om = rpm_omega(s->rpm);
    pre_combine(s, om * om);
    if ((st = pre_finite(s, c, d)) != TF_OK) return st;
    memcpy(npoly, s->npoly, 3 * s->m->nlink * sizeof *npoly);
    return TF_OK;
}

tf_status tf_solver_preload_parts(tf_solver *s, const tf_config *c, double *n0, double *n1, tf_diag *d)
{
    size_t nz = 0;
    tf_status st = pre_alloc(s, d);
    if (st == TF_OK) st = zero_count(s, c, &nz, d);
    if (st == TF_OK) st = pre_parts(s, c, nz, s->m->drive.present, d);
    if (st != TF_OK) return st;
    memcpy(n0, s->npart[0], 3 * s->m->nlink * sizeof *n0);
    memcpy(n1, s->npart[1], 3 * s->m->nlink * sizeof *n1);
    return TF_OK;
}

/* Largest compression of N(s) = n0 + n1 s + n2 s^2 on [0, L] (0 if none), N. */
static double max_compression(const double n[3], double L)
{
    double worst = -n[0], e = -(n[0] + n[1] * L + n[2] * L * L);
    if (e > worst) worst = e;
    if (n[2] != 0) {
        double sv = -n[1] / (2 * n[2]);
        if (sv > 0 && sv < L) {
            double v = -(n[0] + n[1] * sv + n[2] * sv * sv);
            if (v > worst) worst = v;
        }
    }
    return worst > 0 ? worst : 0.0;
}

/* The message of a failed buckling count at lambda = Omega^2 (rad/s)^2: a
 * plan refused by its size (TF_ERR_CASE) names the link whose preload needs
 * the segments; the speeds below the last count that succeeded did not
 * buckle (lo, rad^2/s^2). */
static tf_status buckle_failed(const tf_solver *s, tf_status st, double lambda, double lo, tf_diag *d)
{
    double rpm = sqrt(lambda) * 60 / (2 * TF_PI), rlo = sqrt(lo) * 60 / (2 * TF_PI);
    if (st == TF_ERR_LIMIT) return tf_diag_set(d, st, 0, "buckling search stopped at %.6g rpm: %s", rpm, TF_LIMIT_WORK_TEXT);
    if (st != TF_ERR_CASE)
        return tf_diag_set(d, st, 0, "buckling count at %.6g rpm failed (%s)", rpm, tf_status_name(st));
    tf_tmm_refusal r = tf_tmm_plan_refusal(s->tmm);
    const tf_link *k = &s->m->link[r.link];
    if (!(lo > 0))
        return tf_diag_set(d, TF_ERR_CASE, k->line,
                           "link '%s': at %.6g rpm, the buckling search's first trial speed, its preload needs %zu "
                           "segments for a certified count (%zu unknowns in all, more than the limit %d): the "
                           "buckling speed cannot be searched",
                           k->name, rpm, r.nseg, r.n, TF_LIMIT_PLAN_UNKNOWNS);
    return tf_diag_set(d, TF_ERR_CASE, k->line,
                       "link '%s': at %.6g rpm its preload needs %zu segments for a certified count (%zu unknowns "
                       "in all, more than the limit %d): the linkage does not buckle below %.6g rpm, and the "
                       "buckling speed above it cannot be searched",
                       k->name, rpm, r.nseg, r.n, TF_LIMIT_PLAN_UNKNOWNS, rlo);
}

/* Buckled modes with N = npart[0] + lambda npart[1] (lambda = Omega^2). */
static tf_status count_at(tf_solver *s, const tf_config *c, double lambda, size_t *nb)
{
    (void)c; /* the workspace is at c since pre_parts */
    pre_combine(s, lambda);
    tf_status st = tf_tmm_set_preload(s->tmm, s->npoly);
    if (st == TF_OK) st = tf_tmm_buckled(s->tmm, nb);
    return st;
}

tf_status tf_solver_buckling_rpm(tf_solver *s, const tf_config *c, double rtol, double *rpm, int *found,
                                 tf_diag *d)
{
    return tf_solver_buckling_below(s, c, rtol, HUGE_VAL, rpm, found, d);
}

tf_status tf_solver_buckling_below(tf_solver *s, const tf_config *c, double rtol, double rpm_cap, double *rpm,
                                   int *found, tf_diag *d)
{
    const tf_model *m = s->m;
    *found = 0;
    *rpm = 0;
    if (s->o.method != TF_METHOD_TMM)
        return tf_diag_set(d, TF_ERR_USAGE, 0, "buckling speeds are computed by the transfer matrix method only");
    if (!m->drive.present) return tf_diag_set(d, TF_ERR_CASE, 0, "a speed needs a drive: this model has none");
    size_t nz = 0, nb = 0;
    tf_status st = pre_alloc(s, d);
    if (st == TF_OK) st = zero_count(s, c, &nz, d);
    if (st == TF_OK) st = pre_parts(s, c, nz, 1, d);
    if (st != TF_OK) return st; /* d says why */
    st = count_at(s, c, 0.0, &nb);
    if (st != TF_OK) return buckle_failed(s, st, 0.0, 0.0, d);
    if (nb > 0) { /* buckled at rest by gravity and loads */
        *found = 1;
        return TF_OK;
    }
    /* the compression per unit Omega^2 against each link's Euler load */
    double cmax = 0;
    for (size_t l = 0; l < m->nlink; l++) {
        tf_beam b = tf_model_beam(m, l);
        double L = c->len[l], pe = TF_PI * TF_PI * b.EI / (L * L);
        double r = max_compression(s->npart[1] + 3 * l, L) / pe;
        if (r > cmax) cmax = r;
    }
    if (!(cmax > 0)) return TF_OK; /* the inertia puts nothing in compression */
    double lo = 0, hi = 0.5 / cmax, om_cap = rpm_omega(rpm_cap), lcap = om_cap * om_cap;
    for (int capped = 0;;) {
        if (hi > lcap && !capped) { /* one count says whether it buckles below the cap */
            if ((st = count_at(s, c, lcap, &nb)) != TF_OK) return buckle_failed(s, st, lcap, lo, d);
            if (nb == 0) return TF_OK;
            capped = 1;
        }
        if ((st = count_at(s, c, hi, &nb)) != TF_OK) return buckle_failed(s, st, hi, lo, d);
        if (nb > 0) break;
        lo = hi;
        hi *= 2;
        if (hi * cmax > TF_SOLVER_BUCKLE_EULER) return TF_OK; /* no buckling up to that compression */
    }
    /* the count is monotone in Omega^2 (N0 unbuckled: docs/speed.md) */
    while (hi - lo > rtol * hi) {
        double mid = 0.5 * (lo + hi);
        if ((st = count_at(s, c, mid, &nb)) != TF_OK) return buckle_failed(s, st, mid, lo, d);
        if (nb > 0) hi = mid;
        else lo = mid;
    }
    *found = 1;
    *rpm = sqrt(0.5 * (lo + hi)) * 60.0 / (2 * TF_PI);
    return TF_OK;
}

/* The FEM options' preload for configuration c (none without one). */
static tf_status fem_preload(tf_solver *s, const tf_config *c, size_t nz, tf_fem_opts *fo, tf_diag *d)
{
    if (!s->pre) return TF_OK;
    tf_status st = pre_parts(s, c, nz, s->rpm > 0, d);
    if (st != TF_OK) return st;
    double om = rpm_omega(s->rpm);
    pre_combine(s, om * om);
    if ((st = pre_finite(s, c, d)) != TF_OK) return st;
    fo->preload = s->npoly;
    return TF_OK;
}

/* A finite element solve of c with its preload (fo: elements, modes, zero
 * modes, vectors); a buckled configuration is TF_ERR_BUCKLED.  On success
 * *r holds the result (tf_fem_result_clear). */
static tf_status fem_run(tf_solver *s, const tf_config *c, size_t nz, tf_fem_opts *fo, tf_fem_result *r, tf_diag *d)
{
    tf_status st = fem_preload(s, c, nz, fo, d);
    if (st == TF_OK) st = tf_fem_solve(s->m, c, fo, r, d);
    if (st != TF_OK) return st;
    if (r->nbuckled > 0) {
        size_t nb = r->nbuckled;
        tf_fem_result_clear(r);
        return buckled_error(s, c, nb, d);
    }
    return TF_OK;
}

/* Finite element frequencies of c into freq_hz (room for cap). */
static tf_status run_fem(tf_solver *s, const tf_config *c, size_t nz, double *freq_hz, size_t cap,
                         size_t *n, tf_diag *d)
{
    tf_fem_opts fo = { s->o.nel, s->o.nmodes, s->o.fmax_hz, nz, 0, NULL };
    tf_fem_result r = { 0 };
    tf_status st = fem_run(s, c, nz, &fo, &r, d);
    if (st != TF_OK) return st;
    *n = r.nfreq;
    if (r.nfreq > cap) {
        tf_fem_result_clear(&r);
        return tf_diag_set(d, TF_ERR_USAGE, 0, "%zu frequencies found, room for %zu", *n, cap);
    }
    for (size_t i = 0; i < r.nfreq; i++) freq_hz[i] = r.freq_hz[i];
    s->nlast = r.nfreq;
    s->fem_roundoff = r.roundoff_rel;
    neglected_terms(s, r.nfreq ? 2 * TF_PI * r.freq_hz[0] : 0.0);
    tf_fem_result_clear(&r);
    return TF_OK;
}

/* Predicted roots (rad/s) into s->guess from the first ng guesses (Hz);
 * returns the brackets' relative half-width.  When the guess is our own last
 * result (cont), extrapolate along the history (linear, or quadratic with
 * three results) and size the brackets from how far the last extrapolation
 * would have missed. */
static double predict(tf_solver *s, const double *guess_hz, size_t ng, int cont)
{
    double miss = 0;
    int extra = cont && s->nhist >= 2;
    for (size_t i = 0; i < ng; i++) {
        double g = guess_hz[i];
        if (extra) {
            double f1 = s->hist[0][i], f2 = s->hist[1][i];
            g = 2 * f1 - f2;
            double e = fabs(f1 - f2) / f1; /* what a constant guess misses by */
            if (s->nhist >= 3) {
                double f3 = s->hist[2][i];
                g = 3 * f1 - 3 * f2 + f3;
                e = fabs(f1 - 2 * f2 + f3) / f1; /* what linear missed by */
            }
            if (e > miss) miss = e;
        }
        s->guess[i] = 2 * TF_PI * g;
    }
    for (size_t i = 1; i < ng; i++)
        if (s->guess[i] < s->guess[i - 1]) s->guess[i] = s->guess[i - 1]; /* keep them ascending */
    if (!extra) return TF_SOLVER_GUESS_REL;
    double rel = 4 * miss;
    if (rel < TF_SOLVER_GUESS_MIN) rel = TF_SOLVER_GUESS_MIN;
    if (rel > TF_SOLVER_GUESS_REL) rel = TF_SOLVER_GUESS_REL;
    return rel;
}

/* Remember the n frequencies just found for continuation. */
static void remember(tf_solver *s, const double *freq_hz, size_t n, int cont)
{
    if (!cont || n != s->hn) s->nhist = 0;
    if (n == 0) {
        s->nhist = 0;
        return;
    }
    double *last = s->hist[TF_SOLVER_HIST - 1];
    for (int i = TF_SOLVER_HIST - 1; i > 0; i--) s->hist[i] = s->hist[i - 1];
    s->hist[0] = last;
    memcpy(last, freq_hz, n * sizeof *freq_hz);
    s->hn = n;
    if (s->nhist < TF_SOLVER_HIST) s->nhist++;
}

/* The transfer matrix engine set to configuration c with its preload (nz
 * zero-frequency modes; lazy: the buckled check left to tmm_roots). */
static tf_status tmm_prepare(tf_solver *s, const tf_config *c, size_t nz, int lazy, tf_diag *d)
{
    s->bk_pending = 0;
    if (s->pre) return pre_tmm(s, c, nz, lazy, d);
    tf_tmm_set_config(s->tmm, c);
    return TF_OK;
}

/* A root search that failed (st) with the buckled check of configuration
 * c pending or failed: the buckling error if it buckles (counted under a
 * plan at omega = 0, as pre_tmm does), else st. */
static tf_status roots_failed(tf_solver *s, const tf_config *c, tf_status st, tf_diag *d)
{
    size_t nb = s->bk_nb;
    if (nb == 0 && s->bk_pending && tf_tmm_plan(s->tmm, 0.0) == TF_OK && tf_tmm_buckled(s->tmm, &nb) != TF_OK)
        nb = 0; /* not counted: the search's own failure stands */
    s->bk_pending = 0;
    return nb > 0 ? buckled_error(s, c, nb, d) : st;
}

/* The root search of a run on the prepared engine (tmm_prepare) at
 * configuration c. */
static tf_status tmm_roots(tf_solver *s, const tf_config *c, size_t nz, const double *guess_hz, size_t nguess,
                           double *freq_hz, size_t room, size_t *n, tf_diag *d)
{
    tf_status st;
    size_t ng = guess_hz ? (nguess < s->ncap ? nguess : s->ncap) : 0;
    int cont = ng > 0 && s->nhist > 0 && nguess == s->hn &&
               memcmp(guess_hz, s->hist[0], nguess * sizeof *guess_hz) == 0;
    double rel = ng > 0 ? predict(s, guess_hz, ng, cont) : TF_SOLVER_GUESS_REL;
    tf_freqfun f = { s, plan_cb, eval_cb };
    tf_roots_opts ro = { 0 };
    ro.nmodes = s->o.nmodes;
    ro.omega_max = s->o.fmax_hz > 0 ? 2 * TF_PI * s->o.fmax_hz : 0.0;
    ro.tol = s->o.tol;
    ro.nzero = nz;
    ro.omega_start = 1.0 / tf_tmm_time_scale(s->tmm);
    ro.guess = ng ? s->guess : NULL;
    ro.nguess = ng;
    ro.guess_rel = rel;
    s->bk_nb = 0;
    st = tf_roots_find(&f, &ro, s->omega, room, n, &s->st, d);
    if (st != TF_OK && (s->bk_pending || s->bk_nb > 0)) return roots_failed(s, c, st, d);
    s->bk_pending = 0;
    if (st == TF_ERR_CASE) return plan_refused(s, 0, d); /* only a plan refused by its size */
    if (st != TF_OK) return st;
    neglected_terms(s, *n ? s->omega[0] : 0.0);
    for (size_t i = 0; i < *n; i++) freq_hz[i] = s->omega[i] / (2 * TF_PI);
    s->nlast = *n;
    remember(s, freq_hz, *n, cont);
    return TF_OK;
}

tf_status tf_solver_run(tf_solver *s, const tf_config *c, const double *guess_hz, size_t nguess,
                        double *freq_hz, size_t cap, size_t *n, size_t *nzero, tf_diag *d)
{
    size_t nz = 0;
    s->nlast = 0;
    tf_status st = zero_count(s, c, &nz, d);
    if (st != TF_OK) return st;
    *nzero = nz;
    size_t room = cap < s->ncap ? cap : s->ncap;
    if (s->o.method == TF_METHOD_FEM) return run_fem(s, c, nz, freq_hz, room, n, d);
    if ((st = tmm_prepare(s, c, nz, 1, d)) != TF_OK) return st;
    return tmm_roots(s, c, nz, guess_hz, nguess, freq_hz, room, n, d);
}

tf_status tf_solver_count(tf_solver *s, const tf_config *c, const double *freq_hz, size_t n, size_t *count,
                          double *lowest_hz, size_t *nzero, tf_diag *d)
{
    if (s->o.method != TF_METHOD_TMM)
        return tf_diag_set(d, TF_ERR_USAGE, 0, "frequency counts are made by the transfer matrix method only");
    size_t nz = 0;
    tf_status st = zero_count(s, c, &nz, d);
    if (st == TF_OK) st = tmm_prepare(s, c, nz, 0, d);
    if (st != TF_OK) return st;
    *nzero = nz;
    if (lowest_hz) {
        size_t nm = s->o.nmodes, nf = 0, ng = *lowest_hz > 0 ? 1 : 0;
        double g = *lowest_hz;
        s->o.nmodes = 1;
        st = tmm_roots(s, c, nz, ng ? &g : NULL, ng, lowest_hz, 1, &nf, d);
        s->o.nmodes = nm;
        if (st != TF_OK) return st;
        if (nf == 0) *lowest_hz = 0;
    }
    double top = 0;
    for (size_t i = 0; i < n; i++) {
        if (!(freq_hz[i] >= 0) || !isfinite(freq_hz[i]))
            return tf_diag_set(d, TF_ERR_USAGE, 0, "frequency count at %g Hz", freq_hz[i]);
        if (freq_hz[i] > top) top = freq_hz[i];
    }
    if ((st = tf_tmm_plan(s->tmm, 2 * TF_PI * top)) != TF_OK)
        return tf_diag_set(d, st, 0, "no transfer matrix plan up to %.6g Hz (%s)", top, tf_status_name(st));
    for (size_t i = 0; i < n; i++) {
        size_t cnt = 0;
        st = tf_tmm_eval(s->tmm, 2 * TF_PI * freq_hz[i], &cnt, NULL, NULL);
        if (st != TF_OK)
            return tf_diag_set(d, st, 0, "frequency count at %.6g Hz failed (%s)", freq_hz[i], tf_status_name(st));
        if (cnt < nz)
            return tf_diag_set(d, TF_ERR_NUMERIC, 0, "count %zu below the %zu zero-frequency modes at %.6g Hz", cnt,
                               nz, freq_hz[i]);
        count[i] = cnt - nz;
    }
    return TF_OK;
}

/* ---- mode shapes ----------------------------------------------------------- */
static tf_status tmm_disp(void *ctx, size_t link, double s, double *dx, double *dy)
{
    return tf_tmm_mode_displacement(ctx, link, s, dx, dy);
}

typedef struct {
    const tf_model *m;
    const tf_config *c;
    const tf_fem_opts *o;
    const tf_fem_result *r;
    size_t mode;
} fem_shape_ctx;

static tf_status fem_disp(void *ctx, size_t link, double s, double *dx, double *dy)
{
    const fem_shape_ctx *f = ctx;
    return tf_fem_link_displacement(f->m, f->c, f->o, f->r, f->mode, link, s, dx, dy);
}

/* TMM mode shape: the lowest `mode` frequencies, by a solver of that
 * capacity when s is smaller, then the null vector at the last one. */
static tf_status tmm_shape(tf_solver *s, const tf_config *c, size_t mode, size_t npts,
                           tf_shape_point *pts, double *freq_hz, tf_diag *d)
{
    tf_solver_opts keep = s->o, so = s->o;
    so.nmodes = mode;
    so.fmax_hz = 0;
    tf_solver *t = s;
    if (mode > s->ncap) {
        tf_status ast = tf_solver_alloc(s->m, &so, &t, d);
        if (ast == TF_OK) ast = tf_solver_set_speed(t, s->rpm, d);
        if (ast != TF_OK) {
            tf_solver_free(t);
            return ast;
        }
    }
    double *f = mode <= SIZE_MAX / sizeof *f ? malloc(mode * sizeof *f) : NULL;
    if (!f) {
        if (t != s) tf_solver_free(t);
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for %zu modes", mode);
    }
    t->o = so;
    size_t n = 0, nz = 0;
    tf_status st = tf_solver_run(t, c, NULL, 0, f, mode, &n, &nz, d);
    if (st == TF_OK) {
        double om = 2 * TF_PI * f[mode - 1];
        *freq_hz = f[mode - 1];
        st = tf_tmm_plan(t->tmm, om);
        if (st == TF_OK) st = tf_tmm_mode(t->tmm, om);
        if (st == TF_OK) st = tf_shape_sample(s->m, c, npts, tmm_disp, t->tmm, pts);
        if (st != TF_OK) tf_diag_set(d, st, 0, "tmm mode shape %zu failed (%s)", mode, tf_status_name(st));
    }
    if (t != s) tf_solver_free(t);
    s->o = keep;
    free(f);
    return st;
}

tf_status tf_solver_shape(tf_solver *s, const tf_config *c, size_t mode, size_t npts,
                          tf_shape_point *pts, double *freq_hz, tf_diag *d)
{
    if (mode == 0) return tf_diag_set(d, TF_ERR_USAGE, 0, "modes are numbered from 1");
    size_t nz = 0;
    tf_status st = zero_count(s, c, &nz, d);
    if (st != TF_OK) return st;
    if (s->o.method == TF_METHOD_FEM) {
        tf_fem_opts fo = { s->o.nel, mode, 0.0, nz, 1, NULL };
        tf_fem_result r = { 0 };
        st = fem_run(s, c, nz, &fo, &r, d);
        if (st != TF_OK) return st;
        if (r.nfreq < mode) {
            tf_fem_result_clear(&r);
            return tf_diag_set(d, TF_ERR_NUMERIC, 0, "fem found only %zu modes", r.nfreq);
        }
        *freq_hz = r.freq_hz[mode - 1];
        s->fem_roundoff = r.roundoff_rel;
        fem_shape_ctx fc = { s->m, c, &fo, &r, mode - 1 };
        st = tf_shape_sample(s->m, c, npts, fem_disp, &fc, pts);
        tf_fem_result_clear(&r);
        if (st != TF_OK) return tf_diag_set(d, st, 0, "fem mode shape %zu failed", mode);
        return TF_OK;
    }
    return tmm_shape(s, c, mode, npts, pts, freq_hz, d);
}

/* FEM: the eigenvectors of the last run's nlast modes, by a new solve at c. */
static tf_status fem_shapes(tf_solver *s, const tf_config *c, size_t npts, tf_shape_point *pts, tf_diag *d)
{
    size_t nz = 0;
    tf_status st = zero_count(s, c, &nz, d);
    if (st != TF_OK) return st;
    tf_fem_opts fo = { s->o.nel, s->nlast, 0.0, nz, 1, NULL };
    tf_fem_result r = { 0 };
    st = fem_run(s, c, nz, &fo, &r, d);
    if (st != TF_OK) return st;
    size_t per = s->m->nlink * npts;
    for (size_t k = 0; st == TF_OK && k < s->nlast; k++) {
        if (k >= r.nfreq) {
            st = tf_diag_set(d, TF_ERR_NUMERIC, 0, "fem found only %zu modes", r.nfreq);
            break;
        }
        fem_shape_ctx fc = { s->m, c, &fo, &r, k };
        st = tf_shape_sample(s->m, c, npts, fem_disp, &fc, pts + k * per);
        if (st != TF_OK) tf_diag_set(d, st, 0, "fem mode shape %zu failed", k + 1);
    }
    tf_fem_result_clear(&r);
    return st;
}

tf_status tf_solver_shapes(tf_solver *s, const tf_config *c, size_t npts, tf_shape_point *pts, tf_diag *d)
{
    if (s->nlast == 0) return tf_diag_set(d, TF_ERR_USAGE, 0, "tf_solver_shapes: no frequencies found by a last run");
    if (s->o.method == TF_METHOD_FEM) return fem_shapes(s, c, npts, pts, d);
    size_t per = s->m->nlink * npts;
    for (size_t k = 0; k < s->nlast; k++) {
        double om = s->omega[k];
        tf_status st = tf_tmm_plan(s->tmm, om);
        if (st == TF_OK) st = tf_tmm_mode(s->tmm, om);
        if (st == TF_OK) st = tf_shape_sample(s->m, c, npts, tmm_disp, s->tmm, pts + k * per);
        if (st != TF_OK) return tf_diag_set(d, st, 0, "tmm mode shape %zu failed (%s)", k + 1, tf_status_name(st));
    }
    return TF_OK;
}

/* ---- energies -------------------------------------------------------------- */
/* Relative half-width of the interval around a root whose count jump is
 * the root's multiplicity (far wider than the root search's tolerance,
 * far narrower than any two distinct frequencies of a model). */
#define TF_SOLVER_MULT_REL 1e-8

/* The multiplicity of the root omega (rad/s): the count's jump across it;
 * leaves the workspace planned above omega. */

/* FEM: the multiplicity of frequency i among the n found, those within
 * TF_SOLVER_MULT_REL of it (no count to certify it). */
static size_t fem_multiplicity(const double *f, size_t n, size_t i)
{
    size_t k = 0;
    for (size_t j = 0; j < n; j++)
        if (fabs(f[j] - f[i]) <= TF_SOLVER_MULT_REL * f[i]) k++;
    return k;
}

/* The energies of the n lowest finite element modes (eigenvectors, v^T M v = 1). */
static tf_status energy_fem(tf_solver *s, const tf_config *c, size_t n, size_t nz, tf_energy *e, size_t *nout,
                            tf_diag *d)
{
    tf_fem_opts fo = { s->o.nel, n, 0.0, nz, 1, NULL };
    tf_fem_result r = { 0 };
    tf_status st = fem_run(s, c, nz, &fo, &r, d);
    if (st != TF_OK) return st;
    s->fem_roundoff = r.roundoff_rel;
    for (size_t i = 0; st == TF_OK && i < r.nfreq; i++) {
        double om = 2 * TF_PI * r.freq_hz[i];
        e[i].freq_hz = r.freq_hz[i];
        e[i].preload = s->pre;
        e[i].multiplicity = fem_multiplicity(r.freq_hz, r.nfreq, i);
        st = tf_fem_link_energies(s->m, c, &fo, &r, i, om, e[i].link);
        if (st != TF_OK) {
            tf_diag_set(d, st, 0, "fem mode %zu: energies failed (%s)", i + 1, tf_status_name(st));
            break;
        }
        tf_energy_points(s->m, om, r.vec + r.ndof * i, &e[i]);
        tf_energy_totals(s->m, &e[i]);
        *nout = i + 1;
    }
    tf_fem_result_clear(&r);
    return st;
}

/* The energies of the n lowest transfer matrix modes. */
static tf_status energy_tmm(tf_solver *s, const tf_config *c, size_t n, tf_energy *e, size_t *nout, size_t *nzero,
                            tf_diag *d)
{
    double *f = malloc(n * sizeof *f), *q = malloc((s->m->topo->dofs->n + 1) * sizeof *q);
    size_t keep = s->o.nmodes, nf = 0;
    s->o.nmodes = n;
    tf_status st = f && q ? TF_OK : tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for %zu modes", n);
    if (st == TF_OK) st = tf_solver_run(s, c, NULL, 0, f, n, &nf, nzero, d);
    s->o.nmodes = keep;
    for (size_t i = 0; st == TF_OK && i < nf; i++) {
        double om = 2 * TF_PI * f[i];
        e[i].freq_hz = f[i];
        e[i].preload = s->pre;
        st = tf_tmm_multiplicity(s->tmm, om, TF_SOLVER_MULT_REL, &e[i].multiplicity);
        if (st == TF_OK) st = tf_tmm_mode(s->tmm, om);
        if (st == TF_OK) st = tf_energy_tmm(s->m, s->tmm, om, s->pre ? s->npoly : NULL, q, &e[i]);
        if (st != TF_OK) tf_diag_set(d, st, 0, "tmm mode %zu: energies failed (%s)", i + 1, tf_status_name(st));
        else *nout = i + 1;
    }
    free(f);
    free(q);
    return st;
}

tf_status tf_solver_energy(tf_solver *s, const tf_config *c, size_t n, tf_energy *e, size_t *nout, size_t *nzero,
                           tf_diag *d)
{
    *nout = 0;
    *nzero = 0;
    if (n == 0 || n > s->ncap || s->o.fmax_hz > 0)
        return tf_diag_set(d, TF_ERR_USAGE, 0, "energies of %zu modes asked, room for %zu", n, s->ncap);
    if (s->o.method == TF_METHOD_TMM) return energy_tmm(s, c, n, e, nout, nzero, d);
    tf_status st = zero_count(s, c, nzero, d);
    return st == TF_OK ? energy_fem(s, c, n, *nzero, e, nout, d) : st;
}
