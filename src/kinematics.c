/* tmfreq: position analysis of a planar linkage (see kinematics.h).
 *
 * Unknowns: (x, y) of every non-ground joint on a link; in a structure (no
 * drive) only of those not held to the ground through welded links
 * (topo.h, held: the others cannot move), with only the constraints on
 * them (a welded structure has none).  Constraints, all
 * dimensionless and of order one per unit relative error:
 *   length   (|d|^2 - L^2) / (2 L^2),        d = p_B - p_A, L reference length
 *   welded   wrap(theta_k - theta_1 - alpha_k)   at a non-ground joint, for
 *            every fixed end k after the first (theta: direction of the end,
 *            from the joint along its link; alpha_k from the reference)
 *   clamped  wrap(theta - theta_ref)         every fixed end at a ground joint,
 *            except the crank's end at the drive joint
 *   slider   (p - p_ref) . n_guide / L_max
 *   drive    wrap(theta_crank - angle)       direction from the drive joint to
 *            the crank's other joint
 * The angle residuals are written as atan2(cross(u, d), dot(u, d)) with u the
 * reference direction turned to the wanted angle: exact in radians, no
 * spurious root at +-pi, no branch cut near the solution.
 *
 * Newton / Gauss-Newton with the minimum-norm least-squares step, rank
 * truncated at KIN_SVD_RTOL, of the Jacobian with columns scaled by the
 * longest link, so redundant constraints (a welded triangle) are harmless.
 * The iterations solve by a complete orthogonal factorisation (LAPACK dgelsy,
 * tf_la_lsq: QR with column pivoting, a third of the cost of an SVD at these
 * sizes); at the solution one SVD (dgesvd, tf_la_svd) gives the conditioning
 * (smallest / largest singular value), the tangent dx/dangle and the
 * corrections of the polish below.  Continuation in crank-angle steps from
 * the reference configuration, with an Euler predictor along that tangent
 * and the corrector above.  A step
 * is accepted only if the corrector converged, no link turned by more than
 * KIN_MAX_TURN, the corrector stayed near the prediction and the tangent did
 * not reverse: this keeps the assembly branch, also through the passable
 * dead centres of a crank-rocker.  Otherwise the step is halved down to
 * KIN_H_MIN_DEG; a failure there, with a nearly singular crank-driven Jacobian,
 * is a dead-centre limit (fold), located to within 2*KIN_H_MIN_DEG because the
 * halving bisects towards it.  The limit reported is the last angle reached,
 * so it is always inside the reachable range.
 *
 * Every configuration made current at a requested angle (kin_commit, the
 * reference) is then polished in long double (kin_polish): the constraints'
 * lengths, reference angles and guide normals are formed in long double from
 * the case's numbers as read (tf_joint xe, ye, guide_deg_e), the residuals
 * kin_resid_e are evaluated in long double at the requested long double
 * angle, and Newton corrections from the double Jacobian's SVD bring them from
 * ~1e-16 to ~1e-20.  Near a dead centre the positions' condition number in
 * their data is ~1/sigma_min (1e3 at 1e-6 rad from a limit), so this keeps 3
 * to 4 more digits in the configuration; elsewhere it changes the last bit.
 * The continuation itself runs in double from the rounded polished solution.
 *
 * Mobility: unknowns minus the rank (KIN_RANK_RTOL) of the Jacobian without
 * the drive row at the reference configuration.  The crank angle determines
 * the configuration when there is a drive, the mobility is 1 and the drive
 * row raises the rank to the number of unknowns.  tf_kin_at always starts at
 * the reference (the result does not depend on earlier calls); tf_kin_step
 * starts at the current configuration.  Requests beyond a known limit (plus
 * KIN_LIMIT_MARGIN_DEG) fail at once.
 *
 * For the rigid-body motion (motion.c, through kinmotion.h): the driven
 * Jacobian at a given configuration and its SVD, and the constraints'
 * second derivatives along a velocity (kin_curvature), next to kin_eval.
 *
 * Kernel rules: no stdio, never exits; the workspace is sized once in
 * tf_kin_alloc.
 */
#include "tmfreq/kinematics.h"

#include "kinmotion.h"
#include "planar.h"
#include "linalg.h"
#include "topo.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- tolerances and knobs (dimensionless unless a unit is given) -------- */

/* Newton has converged when the largest residual is below KIN_RES_TOL, or
 * below KIN_RES_ROUND * DBL_EPSILON * (largest coordinate / shortest link)
 * when that is larger (round-off floor of the residuals). */
#define KIN_RES_TOL 1e-14
#define KIN_RES_ROUND 16.0
/* ... or when it stagnates below KIN_STAG_FACTOR times that tolerance. */
#define KIN_STAG_FACTOR 100.0
/* Singular values below KIN_SVD_RTOL * largest are dropped in a Newton step. */
#define KIN_SVD_RTOL 1e-12
/* Rank of the constraint Jacobian (mobility): relative singular value threshold. */
#define KIN_RANK_RTOL 1e-9
/* Newton iterations per continuation step, and for a start configuration. */
#define KIN_MAXIT 12
/* A Newton step longer than this times the shortest link is divergence. */
#define KIN_NEWTON_MAXSTEP 0.5
/* Continuation step in crank angle: first and largest, smallest, deg. */
#define KIN_H_MAX_DEG 2.0
#define KIN_H_MIN_DEG 1e-7
/* Steps (accepted and rejected) of one continuation, at most: a full turn
 * takes 180 accepted steps of KIN_H_MAX_DEG, each dead-centre limit about
 * 25 more halvings (the bundled cases use at most 214 for a range search);
 * past this budget the continuation ends as a numerical failure at the
 * angle reached (a linkage whose scales force steps far below
 * KIN_H_MAX_DEG all the way round). */
#define KIN_MAX_STEPS 5000
/* Largest turn of any link in one accepted step, rad. */
#define KIN_MAX_TURN 0.2
/* Largest corrector distance, as a fraction of the step's joint displacement. */
#define KIN_PRED_FRAC 0.5
/* Smallest cosine between successive tangents dx/dangle. */
#define KIN_TAN_COS 0.5
/* A failed step at a configuration whose crank-driven Jacobian has
 * smin/smax below this is a dead-centre limit; above it, a numerical failure. */
#define KIN_LIMIT_COND 1e-2
/* At a configuration whose crank-driven Jacobian has smin/smax below this
 * (at or next to a change point of a parallelogram, where two assembly
 * branches cross, or a dead centre) the computed tangent is not to be
 * trusted: Newton converges only linearly at a singular point, so the
 * solution found sits up to ~sqrt(tolerance) (1e-8) off it, where the
 * tangent of the nearby solution curves turns wildly.  The continuation
 * keeps the incoming tangent there (the next step then stays on the same
 * branch) and skips the reversal test. */
#define KIN_SING_COND 1e-6
/* Two crank angles closer than this are the same angle, deg. */
#define KIN_ANGLE_EQ_DEG 1e-9
/* A request further than this beyond a known limit fails without a search, deg. */
#define KIN_LIMIT_MARGIN_DEG 1e-6

#define KIN_DEG TF_RAD_PER_DEG
#define KIN_DEG_E TF_RAD_PER_DEG_L
/* Polishing in long double (kin_polish): at most this many corrections; done
 * when the largest residual is below KIN_POLISH_ROUND * LDBL_EPSILON *
 * (largest coordinate / shortest link). */
#define KIN_POLISH_MAXIT 4
#define KIN_POLISH_ROUND 16.0L

typedef enum { KC_LEN, KC_REL, KC_ABS, KC_SLIDER } kin_con_kind;

typedef struct {
    kin_con_kind kind;
    size_t l1, e1;   /* KC_LEN: the link; KC_REL: first end; KC_ABS: the end */
    size_t l2, e2;   /* KC_REL: the other end                                  */
    size_t j;        /* KC_SLIDER: the joint                                   */
    double c, s;     /* KC_REL/KC_ABS: cos, sin of the reference angle;
                        KC_SLIDER: normal (c, s) of the line the joint keeps to
                        (a slider's guide, or a spring's hold: (1, 0) holds x,
                        (0, 1) holds y)                                        */
    double L;        /* KC_LEN: reference length, m                            */
    long double ce, se, Le; /* c, s, L in long double (c, s, L are these rounded) */
} kin_con;

typedef enum { KIN_REACHED = 0, KIN_LIMIT, KIN_FAILED } kin_outcome;

struct tf_kin {
    const tf_model *m;
    size_t nj, nl;
    size_t nvar;             /* unknowns: 2 per moving joint                  */
    size_t *var;             /* nj: index of x (y = x + 1) or TF_NONE         */
    kin_con *con;            /* constraints without the drive                 */
    size_t ncon;
    int has_drive;
    size_t crank, crank_end; /* drive: link and its end at the drive joint    */
    size_t nrow;             /* max(ncon + 1, nvar)                           */
    double Lmin, Lmax;       /* shortest / longest link, m                    */
    double tol;              /* Newton convergence threshold                  */
    long double tol_e;       /* the same for the polish in long double        */
    double *Pref;            /* 2 nj reference positions                      */
    long double *Pref_e;     /* the same in long double (as read)             */
    double *P, *tan;         /* current configuration and its tangent         */
    long double *P_e;        /* current configuration polished in long double
                                (P is P_e rounded)                            */
    double cur_deg, ref_deg, cur_cond;
    double cur_unw;          /* current angle on the continuation from the
                                reference (cur_deg may differ by 360 k), deg */
    size_t mobility;
    int determines;
    int springs;             /* sprung joints may hold their positions        */
    size_t ncon_rigid;       /* constraints before the spring holds           */
    size_t mobility_rigid;   /* mobility before the spring holds              */
    int hi_known, lo_known, full;
    double hi, lo;           /* reachable limits (unwrapped), deg             */
    /* workspace */
    double *Pw, *tanw, *Ptry, *Ppred, *tantry, *r, *dx;
    long double *r_e, *Pw_e;
    double *Psvd;            /* 2 nj: where k->J, VT, S hold the SVD of the
                                crank-driven Jacobian, when svd_ok           */
    int svd_ok;
    int budget_out;          /* the last continuation ran out of KIN_MAX_STEPS */
    double *J;               /* nrow x nvar, column-major: the scaled Jacobian,
                                U after kin_svd                              */
    double *VT, *S;          /* nvar x nvar: V^T; nvar singular values        */
    double *b;               /* nrow: right-hand side of tf_la_lsq            */
    int *jpvt;               /* nvar: column pivots of tf_la_lsq             */
    double *Pm, *Vm;         /* 2 nj: positions and p' of tf_kin_motion_factor
                                / tf_kin_motion_solve                         */
    double *work;            /* lwork doubles for tf_la_svd and tf_la_lsq   */
    size_t lwork;
};

/* ---- small helpers ------------------------------------------------------ */

/* Direction of link l seen from its end e: from that end's joint to the other. */
static void end_dir(const tf_model *m, const double *P, size_t l, size_t e, double *dx, double *dy)
{
    size_t jh = m->link[l].joint[e], jo = m->link[l].joint[tf_other_end(e)];
    *dx = P[2 * jo] - P[2 * jh];
    *dy = P[2 * jo + 1] - P[2 * jh + 1];
}

static void end_dir_e(const tf_model *m, const long double *P, size_t l, size_t e, long double *dx,
                      long double *dy)
{
    size_t jh = m->link[l].joint[e], jo = m->link[l].joint[tf_other_end(e)];
    *dx = P[2 * jo] - P[2 * jh];
    *dy = P[2 * jo + 1] - P[2 * jh + 1];
}

static long double angle_from_e(long double ux, long double uy, long double dx, long double dy)
{
    return atan2l(ux * dy - uy * dx, ux * dx + uy * dy);
}

/* Reference positions as read (long double) in Pe, and rounded (the
 * joints' doubles) in P. */
static void ref_positions(const tf_model *m, long double *Pe, double *P)
{
    size_t j;
    for (j = 0; j < m->njoint; ++j) {
        Pe[2 * j] = tf_model_ext(m->joint[j].x, m->joint[j].xe);
        Pe[2 * j + 1] = tf_model_ext(m->joint[j].y, m->joint[j].ye);
        P[2 * j] = m->joint[j].x;
        P[2 * j + 1] = m->joint[j].y;
    }
}

/* ---- configurations ----------------------------------------------------- */

/* Reference length of link l (tf_model_link_length: long double, rounded once). */
static double ref_length(const tf_model *m, size_t l) { return tf_model_link_length(m, l); }

/* Fill c from positions P (2 per joint, long double) and the crank angle
 * label: positions and directions are rounded once from long double. */
static void config_fill(const tf_model *m, const long double *P, double crank_deg, tf_config *c)
{
    size_t j, l;
    for (j = 0; j < m->njoint && j < c->njoint; ++j) {
        c->x[j] = (double)P[2 * j];
        c->y[j] = (double)P[2 * j + 1];
    }
    for (l = 0; l < m->nlink && l < c->nlink; ++l) {
        size_t a = m->link[l].joint[0], b = m->link[l].joint[1];
        c->phi[l] = (double)atan2l(P[2 * b + 1] - P[2 * a + 1], P[2 * b] - P[2 * a]);
        c->len[l] = ref_length(m, l);
    }
    c->crank_deg = crank_deg;
}

/* ---- residuals and Jacobian --------------------------------------------- */

static void add_grad(const tf_kin *k, double *J, size_t row, size_t j, double gx, double gy)
{
    size_t v = k->var[j];
    if (!J || v == TF_NONE) return;
    J[row + v * k->nrow] += gx * k->Lmax;
    J[row + (v + 1) * k->nrow] += gy * k->Lmax;
}

/* Gradient of the direction angle of end (l, e), times sign, added to row. */
static void add_angle_grad(const tf_kin *k, double *J, size_t row, size_t l, size_t e,
                           double dx, double dy, double sign)
{
    const tf_model *m = k->m;
    double q = dx * dx + dy * dy;
    double gx = -dy / q * sign, gy = dx / q * sign;
    add_grad(k, J, row, m->link[l].joint[tf_other_end(e)], gx, gy);
    add_grad(k, J, row, m->link[l].joint[e], -gx, -gy);
}

/* Residuals r[0..nrow) and (if J) the scaled Jacobian at P.  Rows: the
 * constraints, then the drive (row ncon) when with_drive, then zeros. */
static void kin_eval(const tf_kin *k, const double *P, int with_drive, double dc, double ds,
                     double *r, double *J)
{
    const tf_model *m = k->m;
    size_t i;
    if (J)
        for (i = 0; i < k->nrow * k->nvar; ++i) J[i] = 0.0;
    for (i = 0; i < k->nrow; ++i) r[i] = 0.0;
    for (i = 0; i < k->ncon; ++i) {
        const kin_con *c = &k->con[i];
        double dx, dy, ux, uy, d2x, d2y;
        switch (c->kind) {
        case KC_LEN: {
            size_t a = m->link[c->l1].joint[0], b = m->link[c->l1].joint[1];
            double L2 = c->L * c->L;
            dx = P[2 * b] - P[2 * a];
            dy = P[2 * b + 1] - P[2 * a + 1];
            r[i] = (dx * dx + dy * dy - L2) / (2.0 * L2);
            add_grad(k, J, i, b, dx / L2, dy / L2);
            add_grad(k, J, i, a, -dx / L2, -dy / L2);
            break;
        }
        case KC_REL:
            end_dir(m, P, c->l1, c->e1, &dx, &dy);
            end_dir(m, P, c->l2, c->e2, &d2x, &d2y);
            ux = dx * c->c - dy * c->s;
            uy = dx * c->s + dy * c->c;
            r[i] = tf_angle_from(ux, uy, d2x, d2y);
            add_angle_grad(k, J, i, c->l2, c->e2, d2x, d2y, 1.0);
            add_angle_grad(k, J, i, c->l1, c->e1, dx, dy, -1.0);
            break;
        case KC_ABS:
            end_dir(m, P, c->l1, c->e1, &dx, &dy);
            r[i] = tf_angle_from(c->c, c->s, dx, dy);
            add_angle_grad(k, J, i, c->l1, c->e1, dx, dy, 1.0);
            break;
        case KC_SLIDER: {
            size_t j = c->j;
            r[i] = ((P[2 * j] - k->Pref[2 * j]) * c->c + (P[2 * j + 1] - k->Pref[2 * j + 1]) * c->s)
                   / k->Lmax;
            add_grad(k, J, i, j, c->c / k->Lmax, c->s / k->Lmax);
            break;
        }
        }
    }
    if (with_drive && k->has_drive) {
        double dx, dy;
        end_dir(m, P, k->crank, k->crank_end, &dx, &dy);
        r[k->ncon] = tf_angle_from(dc, ds, dx, dy);
        add_angle_grad(k, J, k->ncon, k->crank, k->crank_end, dx, dy, 1.0);
    }
}

/* The residuals of kin_eval (with the drive at crank angle angle_deg), in
 * long double from the constraints' long double data: what kin_polish
 * drives to zero. */
static void kin_resid_e(const tf_kin *k, const long double *P, long double angle_deg, long double *r)
{
    const tf_model *m = k->m;
    size_t i;
    for (i = 0; i < k->nrow; ++i) r[i] = 0.0L;
    for (i = 0; i < k->ncon; ++i) {
        const kin_con *c = &k->con[i];
        long double dx, dy, ux, uy, d2x, d2y;
        switch (c->kind) {
        case KC_LEN: {
            size_t a = m->link[c->l1].joint[0], b = m->link[c->l1].joint[1];
            long double L2 = c->Le * c->Le;
            dx = P[2 * b] - P[2 * a];
            dy = P[2 * b + 1] - P[2 * a + 1];
            r[i] = (dx * dx + dy * dy - L2) / (2.0L * L2);
            break;
        }
        case KC_REL:
            end_dir_e(m, P, c->l1, c->e1, &dx, &dy);
            end_dir_e(m, P, c->l2, c->e2, &d2x, &d2y);
            ux = dx * c->ce - dy * c->se;
            uy = dx * c->se + dy * c->ce;
            r[i] = angle_from_e(ux, uy, d2x, d2y);
            break;
        case KC_ABS:
            end_dir_e(m, P, c->l1, c->e1, &dx, &dy);
            r[i] = angle_from_e(c->ce, c->se, dx, dy);
            break;
        case KC_SLIDER: {
            size_t j = c->j;
            r[i] = ((P[2 * j] - k->Pref_e[2 * j]) * c->ce + (P[2 * j + 1] - k->Pref_e[2 * j + 1]) * c->se)
                   / (long double)k->Lmax;
            break;
        }
        }
    }
    if (k->has_drive) {
        long double dx, dy, dc, ds;
        tf_cs_deg_e(angle_deg, &dc, &ds);
        end_dir_e(m, P, k->crank, k->crank_end, &dx, &dy);
        r[k->ncon] = angle_from_e(dc, ds, dx, dy);
    }
}

static long double max_abs_e(const long double *v, size_t n)
{
    long double a = 0.0L;
    size_t i;
    for (i = 0; i < n; ++i) {
        long double t = fabsl(v[i]);
        if (!(t <= a)) a = t; /* NaN propagates */
    }
    return a;
}

static double max_abs(const double *v, size_t n)
{
    double a = 0.0;
    size_t i;
    for (i = 0; i < n; ++i) {
        double t = fabs(v[i]);
        if (!(t <= a)) a = t; /* NaN propagates */
    }
    return a;
}

/* SVD of k->J (overwritten by U; LAPACK dgesvd).  0 on success. */
static int kin_svd(tf_kin *k)
{
    k->svd_ok = 0;
    return tf_la_svd(k->nrow, k->nvar, k->J, k->nrow, k->S, k->VT, k->nvar, k->work, k->lwork) == TF_OK
               ? 0 : -1;
}

/* k->J, VT, S now hold the SVD of the crank-driven Jacobian at P. */
static void kin_svd_mark(tf_kin *k, const double *P)
{
    memcpy(k->Psvd, P, 2 * k->nj * sizeof *P);
    k->svd_ok = 1;
}

/* x = V S^+ U^T rhs (rhs has nrow entries, x nvar), after kin_svd. */
static void kin_svd_apply(tf_kin *k, const double *rhs, double *x)
{
    size_t i, q, n = k->nvar;
    double smax = k->S[0];
    for (i = 0; i < n; ++i) x[i] = 0.0;
    for (q = 0; q < n; ++q) {
        const double *u = k->J + q * k->nrow;
        double s = k->S[q], w = 0.0;
        if (!(s > KIN_SVD_RTOL * smax) || s == 0.0) continue;
        for (i = 0; i < k->nrow; ++i) w += u[i] * rhs[i];
        w /= s;
        for (i = 0; i < n; ++i) x[i] += k->VT[q + i * n] * w;
    }
}

/* The Newton step x = J^+ rhs (rhs: nrow entries, x: nvar): the
 * minimum-norm least-squares solution with k->J (overwritten) by a complete
 * orthogonal factorisation, rank truncated at KIN_SVD_RTOL as in
 * kin_svd_apply.  0 on success. */
static int kin_lss(tf_kin *k, const double *rhs, double *x)
{
    size_t rank, i;
    k->svd_ok = 0;
    for (i = 0; i < k->nrow; ++i) k->b[i] = rhs[i];
    if (tf_la_lsq(k->nrow, k->nvar, k->J, k->nrow, k->b, KIN_SVD_RTOL, k->jpvt, &rank, k->work,
                   k->lwork) != TF_OK)
        return -1;
    for (i = 0; i < k->nvar; ++i) x[i] = k->b[i];
    return 0;
}

static size_t kin_rank(const tf_kin *k, double rtol)
{
    size_t q, rank = 0;
    double smax = k->S[0];
    for (q = 0; q < k->nvar; ++q)
        if (k->S[q] > rtol * smax && k->S[q] > 0.0) ++rank;
    return rank;
}

/* Newton / Gauss-Newton from P (in/out) at drive direction (dc, ds).
 * On success (1) and with a drive, fills tan (m/rad per unknown) and *cond
 * (smin/smax of the crank-driven Jacobian at the solution). */
static int kin_newton(tf_kin *k, double *P, double dc, double ds, int maxit, double *tan, double *cond)
{
    double rn, rn_prev = HUGE_VAL;
    int it, conv = 0;
    size_t j;
    if (k->nvar == 0) return 1;
    for (it = 0;; ++it) {
        kin_eval(k, P, 1, dc, ds, k->r, k->J);
        k->svd_ok = 0;
        rn = max_abs(k->r, k->nrow);
        if (!isfinite(rn)) return 0;
        if (rn <= k->tol) {
            conv = 1;
            break;
        }
        if (it >= 2 && rn <= KIN_STAG_FACTOR * k->tol && rn > 0.5 * rn_prev) {
            conv = 1;
            break;
        }
        if (it >= maxit) break;
        if (kin_lss(k, k->r, k->dx)) return 0;
        if (max_abs(k->dx, k->nvar) * k->Lmax > KIN_NEWTON_MAXSTEP * k->Lmin) return 0;
        for (j = 0; j < k->nj; ++j) {
            size_t v = k->var[j];
            if (v == TF_NONE) continue;
            P[2 * j] -= k->Lmax * k->dx[v];
            P[2 * j + 1] -= k->Lmax * k->dx[v + 1];
        }
        rn_prev = rn;
    }
    if (!conv) return 0;
    if (tan || cond) {
        /* k->J holds the Jacobian at the solution */
        if (kin_svd(k)) return 0;
        kin_svd_mark(k, P);
        if (cond) {
            double smax = k->S[0], smin = k->S[k->nvar - 1];
            *cond = smax > 0 ? smin / smax : 0.0;
        }
        if (tan) {
            size_t i;
            for (i = 0; i < k->nrow; ++i) k->r[i] = 0.0;
            if (k->has_drive) k->r[k->ncon] = 1.0;
            kin_svd_apply(k, k->r, tan);
            for (i = 0; i < k->nvar; ++i) tan[i] *= k->Lmax;
        }
    }
    return 1;
}

/* Mixed-precision polish of a configuration solved in double: residuals in
 * long double (kin_resid_e, from the case's numbers as read), corrections
 * from the double Jacobian's SVD (Newton with the Jacobian frozen at the
 * double solution).  Near a dead centre the crank angle and the link lengths
 * fix the configuration only to (their rounding / the distance to the dead
 * centre): the double solution carries that error times DBL_EPSILON, the
 * polished one times LDBL_EPSILON.  Pe (2 nj) holds the double solution on
 * entry, widened, and the polished one on return; it is never made worse
 * (the smallest residual seen is kept).  Ends when the residual reaches
 * k->tol_e, stops falling by half, or after KIN_POLISH_MAXIT corrections.
 * Uses k->J, VT, S (reused when they hold the SVD at the double solution),
 * work, r, dx, r_e, Pw_e; k->Ptry as scratch. */
static void kin_polish(tf_kin *k, long double *Pe, long double angle_deg)
{
    long double rn, best;
    double c, s;
    size_t i, j;
    int it;
    if (k->nvar == 0) return;
    kin_resid_e(k, Pe, angle_deg, k->r_e);
    best = max_abs_e(k->r_e, k->nrow);
    if (!isfinite(best) || best <= k->tol_e) return;
    for (j = 0; j < 2 * k->nj; ++j) k->Ptry[j] = (double)Pe[j];
    /* the Jacobian's SVD at the double solution: usually the continuation's
     * last Newton step left it */
    if (!k->svd_ok || memcmp(k->Psvd, k->Ptry, 2 * k->nj * sizeof *k->Ptry) != 0) {
        tf_cs_deg((double)angle_deg, &c, &s);
        kin_eval(k, k->Ptry, 1, c, s, k->r, k->J);
        if (kin_svd(k)) return;
        kin_svd_mark(k, k->Ptry);
    }
    for (it = 0; it < KIN_POLISH_MAXIT; ++it) {
        for (i = 0; i < k->nrow; ++i) k->r[i] = (double)k->r_e[i];
        kin_svd_apply(k, k->r, k->dx);
        memcpy(k->Pw_e, Pe, 2 * k->nj * sizeof *Pe);
        for (j = 0; j < k->nj; ++j) {
            size_t v = k->var[j];
            if (v == TF_NONE) continue;
            k->Pw_e[2 * j] = Pe[2 * j] - (long double)k->Lmax * k->dx[v];
            k->Pw_e[2 * j + 1] = Pe[2 * j + 1] - (long double)k->Lmax * k->dx[v + 1];
        }
        kin_resid_e(k, k->Pw_e, angle_deg, k->r_e);
        rn = max_abs_e(k->r_e, k->nrow);
        if (!(rn < best)) break;
        memcpy(Pe, k->Pw_e, 2 * k->nj * sizeof *Pe);
        if (rn <= k->tol_e || rn > 0.5L * best) break;
        best = rn;
    }
}

/* Continue from P (the configuration at from_deg, tangent tan, both in/out)
 * towards to_deg.  *reached_deg is where it stopped. */
static kin_outcome kin_continue(tf_kin *k, double *P, double *tan, double *cond, double from_deg,
                                double to_deg, double *reached_deg)
{
    const tf_model *m = k->m;
    double theta = from_deg, h;
    size_t j, l, n2 = 2 * k->nj;
    *reached_deg = from_deg;
    k->budget_out = 0;
    if (k->nvar == 0 || to_deg == from_deg) return KIN_REACHED;
    h = to_deg > from_deg ? KIN_H_MAX_DEG : -KIN_H_MAX_DEG;
    for (size_t step = 0; theta != to_deg; step++) {
        double th, dt, c, s, move = 0.0, corr = 0.0, turn = 0.0, tt = 0.0, t0 = 0.0, t1 = 0.0;
        double cond_try = 0.0;
        int ok;
        if (fabs(h) < KIN_H_MIN_DEG) {
            *reached_deg = theta;
            return *cond < KIN_LIMIT_COND ? KIN_LIMIT : KIN_FAILED;
        }
        if (step >= KIN_MAX_STEPS) {
            *reached_deg = theta;
            k->budget_out = 1;
            return KIN_FAILED;
        }
        th = theta + h;
        if ((h > 0 && th >= to_deg) || (h < 0 && th <= to_deg)) th = to_deg;
        dt = (th - theta) * KIN_DEG;
        memcpy(k->Ppred, P, n2 * sizeof *P);
        for (j = 0; j < k->nj; ++j) {
            size_t v = k->var[j];
            if (v == TF_NONE) continue;
            k->Ppred[2 * j] += tan[v] * dt;
            k->Ppred[2 * j + 1] += tan[v + 1] * dt;
        }
        memcpy(k->Ptry, k->Ppred, n2 * sizeof *P);
        tf_cs_deg(th, &c, &s);
        ok = kin_newton(k, k->Ptry, c, s, KIN_MAXIT, k->tantry, &cond_try);
        if (ok) {
            for (j = 0; j < k->nj; ++j) {
                double mv = hypot(k->Ptry[2 * j] - P[2 * j], k->Ptry[2 * j + 1] - P[2 * j + 1]);
                double cr = hypot(k->Ptry[2 * j] - k->Ppred[2 * j], k->Ptry[2 * j + 1] - k->Ppred[2 * j + 1]);
                if (mv > move) move = mv;
                if (cr > corr) corr = cr;
            }
            for (l = 0; l < k->nl; ++l) {
                size_t a = m->link[l].joint[0], b = m->link[l].joint[1];
                double ox = P[2 * b] - P[2 * a], oy = P[2 * b + 1] - P[2 * a + 1];
                double nx = k->Ptry[2 * b] - k->Ptry[2 * a], ny = k->Ptry[2 * b + 1] - k->Ptry[2 * a + 1];
                double tu = fabs(tf_angle_from(ox, oy, nx, ny));
                if (tu > turn) turn = tu;
            }
            for (j = 0; j < k->nvar; ++j) {
                tt += tan[j] * k->tantry[j];
                t0 += tan[j] * tan[j];
                t1 += k->tantry[j] * k->tantry[j];
            }
            /* a tangent computed at a singular point means nothing: no
             * reversal test against it */
            ok = turn <= KIN_MAX_TURN && corr <= KIN_PRED_FRAC * move + 1e-12 * k->Lmax
                 && (cond_try < KIN_SING_COND || *cond < KIN_SING_COND || tt > KIN_TAN_COS * sqrt(t0 * t1));
        }
        if (!ok) {
            h *= 0.5;
            continue;
        }
        memcpy(P, k->Ptry, n2 * sizeof *P);
        /* at a singular point (a change point, where two branches cross) keep
         * the incoming tangent: the next step continues the same branch */
        if (cond_try >= KIN_SING_COND) memcpy(tan, k->tantry, k->nvar * sizeof *tan);
        *cond = cond_try;
        theta = th;
        *reached_deg = theta;
        h *= 2.0;
        if (fabs(h) > KIN_H_MAX_DEG) h = h > 0 ? KIN_H_MAX_DEG : -KIN_H_MAX_DEG;
    }
    return KIN_REACHED;
}

/* Start a continuation at the reference: P = Pref, tangent and cond there. */
static int kin_start_ref(tf_kin *k, double *P, double *tan, double *cond)
{
    double c, s;
    memcpy(P, k->Pref, 2 * k->nj * sizeof *P);
    *cond = 1.0;
    if (k->nvar == 0) return 1;
    tf_cs_deg(k->ref_deg, &c, &s);
    return kin_newton(k, P, c, s, KIN_MAXIT, tan, cond);
}

/* ---- derivatives along the motion (kinmotion.h) ------------------------- */

/* Second derivative of the direction angle of d along a motion d' = v with
 * d'' = 0 (d linear in the positions): -2 (d x v)(d . v) / |d|^4. */
static double angle_curv(double dx, double dy, double vx, double vy)
{
    double q = dx * dx + dy * dy;
    return -2.0 * (dx * vy - dy * vx) * (dx * vx + dy * vy) / (q * q);
}

/* gamma[0..nrow): second directional derivative of every residual of
 * kin_eval (with the drive) at P along the joint velocities V (2 per
 * joint, m/rad): lengths |d'|^2 / L^2; angles the difference of angle_curv
 * of their ends; slider lines 0 (linear). */
static void kin_curvature(const tf_kin *k, const double *P, const double *V, double *g)
{
    const tf_model *m = k->m;
    size_t i;
    for (i = 0; i < k->nrow; ++i) g[i] = 0.0;
    for (i = 0; i < k->ncon; ++i) {
        const kin_con *c = &k->con[i];
        double dx, dy, vx, vy, d2x, d2y, v2x, v2y;
        switch (c->kind) {
        case KC_LEN:
            end_dir(m, V, c->l1, 0, &vx, &vy);
            g[i] = (vx * vx + vy * vy) / (c->L * c->L);
            break;
        case KC_REL:
            end_dir(m, P, c->l1, c->e1, &dx, &dy);
            end_dir(m, V, c->l1, c->e1, &vx, &vy);
            end_dir(m, P, c->l2, c->e2, &d2x, &d2y);
            end_dir(m, V, c->l2, c->e2, &v2x, &v2y);
            g[i] = angle_curv(d2x, d2y, v2x, v2y) - angle_curv(dx, dy, vx, vy);
            break;
        case KC_ABS:
            end_dir(m, P, c->l1, c->e1, &dx, &dy);
            end_dir(m, V, c->l1, c->e1, &vx, &vy);
            g[i] = angle_curv(dx, dy, vx, vy);
            break;
        case KC_SLIDER:
            break;
        }
    }
    if (k->has_drive) {
        double dx, dy, vx, vy;
        end_dir(m, P, k->crank, k->crank_end, &dx, &dy);
        end_dir(m, V, k->crank, k->crank_end, &vx, &vy);
        g[k->ncon] = angle_curv(dx, dy, vx, vy);
    }
}

const tf_model *tf_kin_model(const tf_kin *k) { return k->m; }

tf_status tf_kin_motion_factor(tf_kin *k, const double *x, const double *y, double *cond)
{
    size_t j;
    *cond = 0.0;
    if (!k->has_drive || k->nvar == 0) return TF_ERR_INTERNAL;
    for (j = 0; j < k->nj; ++j) {
        k->Pm[2 * j] = x[j];
        k->Pm[2 * j + 1] = y[j];
    }
    kin_eval(k, k->Pm, 1, 1.0, 0.0, k->r, k->J);
    if (kin_svd(k)) return TF_ERR_NUMERIC;
    *cond = k->S[0] > 0.0 ? k->S[k->nvar - 1] / k->S[0] : 0.0;
    return TF_OK;
}

/* Joint values from the scaled unknowns z: out = Lmax z (0 where no unknown). */
static void kin_unscale(const tf_kin *k, const double *z, double *ox, double *oy, double *P)
{
    size_t j;
    for (j = 0; j < k->nj; ++j) {
        size_t v = k->var[j];
        double a = v == TF_NONE ? 0.0 : k->Lmax * z[v], b = v == TF_NONE ? 0.0 : k->Lmax * z[v + 1];
        ox[j] = a;
        oy[j] = b;
        if (P) {
            P[2 * j] = a;
            P[2 * j + 1] = b;
        }
    }
}

void tf_kin_motion_solve(tf_kin *k, double *vx, double *vy, double *ax, double *ay)
{
    size_t i;
    for (i = 0; i < k->nrow; ++i) k->r[i] = 0.0;
    k->r[k->ncon] = 1.0;
    kin_svd_apply(k, k->r, k->dx);
    kin_unscale(k, k->dx, vx, vy, k->Vm);
    kin_curvature(k, k->Pm, k->Vm, k->r);
    for (i = 0; i < k->nrow; ++i) k->r[i] = -k->r[i];
    kin_svd_apply(k, k->r, k->dx);
    kin_unscale(k, k->dx, ax, ay, NULL);
}

/* ---- workspace ---------------------------------------------------------- */

/* Length of link l from the long double reference positions. */
static long double con_length_e(const tf_kin *k, size_t l)
{
    size_t a = k->m->link[l].joint[0], b = k->m->link[l].joint[1];
    return hypotl(k->Pref_e[2 * b] - k->Pref_e[2 * a], k->Pref_e[2 * b + 1] - k->Pref_e[2 * a + 1]);
}

/* A constraint's (cos, sin) pair, kept in long double and rounded. */
static void con_angle(kin_con *c, long double ce, long double se)
{
    c->ce = ce;
    c->se = se;
    c->c = (double)ce;
    c->s = (double)se;
}

/* Number the unknowns: (x, y) of every joint on a link that moves (not
 * held: ground, or in a structure held to the ground through welded links,
 * topo.h), in the order of their first link end. */
static void kin_number(tf_kin *k)
{
    const tf_model *m = k->m;
    size_t j, l, e, nv = 0;
    for (j = 0; j < k->nj; ++j) k->var[j] = TF_NONE;
    for (l = 0; l < k->nl; ++l)
        for (e = 0; e < 2; ++e) {
            size_t jj = m->link[l].joint[e];
            if (!m->topo->held[jj] && k->var[jj] == TF_NONE) {
                k->var[jj] = nv;
                nv += 2;
            }
        }
    k->nvar = nv;
}

/* Shortest and longest link, and the convergence thresholds. */
static void kin_scales(tf_kin *k)
{
    const tf_model *m = k->m;
    size_t j, l;
    double xmax = 0.0;
    k->Lmin = HUGE_VAL;
    k->Lmax = 0.0;
    for (l = 0; l < k->nl; ++l) {
        double L = ref_length(m, l);
        if (L > k->Lmax) k->Lmax = L;
        if (L < k->Lmin) k->Lmin = L;
    }
    if (!(k->Lmax > 0.0)) k->Lmax = k->Lmin = 1.0;
    if (!(k->Lmin > 0.0)) k->Lmin = k->Lmax;
    for (j = 0; j < k->nj; ++j) {
        if (fabs(m->joint[j].x) > xmax) xmax = fabs(m->joint[j].x);
        if (fabs(m->joint[j].y) > xmax) xmax = fabs(m->joint[j].y);
    }
    if (xmax < k->Lmax) xmax = k->Lmax;
    k->tol = KIN_RES_ROUND * DBL_EPSILON * xmax / k->Lmin;
    if (k->tol < KIN_RES_TOL) k->tol = KIN_RES_TOL;
    k->tol_e = KIN_POLISH_ROUND * LDBL_EPSILON * (long double)(xmax / k->Lmin);
}

/* 1 when constraint c involves a joint with unknowns. */
static int kin_con_moves(const tf_kin *k, const kin_con *c)
{
    const tf_link *lk = k->m->link;
    if (c->kind == KC_SLIDER) return k->var[c->j] != TF_NONE;
    if (k->var[lk[c->l1].joint[0]] != TF_NONE || k->var[lk[c->l1].joint[1]] != TF_NONE) return 1;
    return c->kind == KC_REL && (k->var[lk[c->l2].joint[0]] != TF_NONE || k->var[lk[c->l2].joint[1]] != TF_NONE);
}

/* Append constraint c at k->con[*nc] (k->con NULL: only count it); of a
 * structure only one that involves a moving joint (the others are rows of
 * zeros in its Jacobian). */
static void kin_add(tf_kin *k, size_t *nc, const kin_con *c)
{
    if (!k->has_drive && !kin_con_moves(k, c)) return;
    if (k->con) k->con[*nc] = *c;
    ++*nc;
}

/* The constraints at joint j, appended at k->con[*nc]: the angles of its
 * fixed ends (clamped at a ground joint, else relative to the first fixed
 * end) and its slider line. */
static void kin_joint_cons(tf_kin *k, size_t j, size_t *nc)
{
    const tf_model *m = k->m;
    const tf_joint *jt = &m->joint[j];
    size_t first_l = TF_NONE, first_e = 0;
    long double fx = 0.0L, fy = 0.0L;
    /* the ends at j in link, end order (topo.h) */
    for (size_t i = m->topo->jend_start[j]; i < m->topo->jend_start[j + 1]; ++i) {
        size_t l = m->topo->jend[i].link, e = m->topo->jend[i].end;
        const tf_link *lk = &m->link[l];
        kin_con con = { 0 }, *c = &con;
        long double dx, dy, q;
        if (lk->end[e] != TF_END_FIXED) continue;
        end_dir_e(m, k->Pref_e, l, e, &dx, &dy);
        q = hypotl(dx, dy);
        if (jt->ground && !jt->pivot) {
            if (tf_is_crank_drive_end(m, k->has_drive, l, e)) continue;
            if (m->joint[lk->joint[tf_other_end(e)]].ground) continue;
            c->kind = KC_ABS;
            c->l1 = l;
            c->e1 = e;
            con_angle(c, dx / q, dy / q);
            kin_add(k, nc, c);
        } else if (first_l == TF_NONE) {
            first_l = l;
            first_e = e;
            fx = dx;
            fy = dy;
        } else {
            long double q1 = hypotl(fx, fy);
            c->kind = KC_REL;
            c->l1 = first_l;
            c->e1 = first_e;
            c->l2 = l;
            c->e2 = e;
            con_angle(c, (fx * dx + fy * dy) / (q1 * q), (fx * dy - fy * dx) / (q1 * q));
            kin_add(k, nc, c);
        }
    }
    if (jt->slider && !jt->ground && k->var[j] != TF_NONE) {
        long double c, s;
        kin_con con = { 0 };
        tf_cs_deg_e(tf_model_ext(jt->guide_deg, jt->guide_deg_e), &c, &s);
        con.kind = KC_SLIDER;
        con.j = j;
        con_angle(&con, -s, c);
        kin_add(k, nc, &con);
    }
}

/* Candidate spring holds, appended at k->con[*nc]: x and y (where kx, ky >
 * 0) of every moving joint with a support spring, in joint order.
 * kin_analyse keeps those that take out a freedom the rigid constraints
 * leave (k->ncon counts the kept ones). */
static void kin_spring_cons(tf_kin *k, size_t *nc)
{
    const tf_model *m = k->m;
    for (size_t j = 0; j < k->nj; ++j) {
        const tf_joint *jt = &m->joint[j];
        if (!jt->has_spring || k->var[j] == TF_NONE) continue;
        for (int ax = 0; ax < 2; ++ax) {
            if (!((ax ? jt->ky : jt->kx) > 0.0)) continue;
            k->con[*nc].kind = KC_SLIDER;
            k->con[*nc].j = j;
            con_angle(&k->con[*nc], ax ? 0.0L : 1.0L, ax ? 1.0L : 0.0L);
            ++*nc;
        }
    }
}

/* The rigid constraints (kin_add; k->con NULL: only their number): link
 * lengths, then joint by joint the angles and slider lines. */
static size_t kin_rigid_cons(tf_kin *k)
{
    const tf_model *m = k->m;
    size_t nc = 0;
    for (size_t l = 0; l < k->nl; ++l) {
        const tf_link *lk = &m->link[l];
        kin_con c = { 0 };
        if (m->joint[lk->joint[0]].ground && m->joint[lk->joint[1]].ground) continue;
        c.kind = KC_LEN;
        c.l1 = l;
        c.L = ref_length(m, l);
        c.Le = con_length_e(k, l);
        kin_add(k, &nc, &c);
    }
    for (size_t j = 0; j < k->nj; ++j) kin_joint_cons(k, j, &nc);
    return nc;
}

static tf_status kin_build(tf_kin *k)
{
    size_t nc;
    kin_number(k);
    kin_scales(k);
    /* counted first, then stored: with two spring holds per joint at most */
    nc = kin_rigid_cons(k);
    k->con = calloc(nc + (k->springs ? 2 * k->nj : 0) + 1, sizeof *k->con);
    if (!k->con) return TF_ERR_NOMEM;
    nc = kin_rigid_cons(k);
    k->ncon_rigid = nc;
    if (k->springs) kin_spring_cons(k, &nc);
    k->ncon = nc;
    k->nrow = nc + 1 > k->nvar ? nc + 1 : k->nvar;
    return TF_OK;
}

/* The arrays sized by the model and by the constraints (after kin_build). */
static int kin_arrays(tf_kin *k)
{
    size_t n2 = 2 * (k->nj ? k->nj : 1), nv = k->nvar ? k->nvar : 1, nr = k->nrow ? k->nrow : 1;
    k->P = calloc(n2, sizeof *k->P);
    k->Pw = calloc(n2, sizeof *k->Pw);
    k->Ptry = calloc(n2, sizeof *k->Ptry);
    k->Ppred = calloc(n2, sizeof *k->Ppred);
    k->P_e = calloc(n2, sizeof *k->P_e);
    k->Pw_e = calloc(n2, sizeof *k->Pw_e);
    k->Psvd = calloc(n2, sizeof *k->Psvd);
    k->tan = calloc(nv, sizeof *k->tan);
    k->tanw = calloc(nv, sizeof *k->tanw);
    k->tantry = calloc(nv, sizeof *k->tantry);
    k->dx = calloc(nv, sizeof *k->dx);
    k->r = calloc(nr, sizeof *k->r);
    k->r_e = calloc(nr, sizeof *k->r_e);
    k->Pm = calloc(n2, sizeof *k->Pm);
    k->Vm = calloc(n2, sizeof *k->Vm);
    if (!k->P || !k->Pw || !k->Ptry || !k->Ppred || !k->P_e || !k->Pw_e || !k->Psvd || !k->tan ||
        !k->tanw || !k->tantry || !k->dx || !k->r || !k->r_e || !k->Pm || !k->Vm)
        return -1;
    if (k->nvar == 0) return 0;
    k->lwork = tf_la_svd_lwork(k->nrow, k->nvar);
    if (tf_la_lsq_lwork(k->nrow, k->nvar) > k->lwork) k->lwork = tf_la_lsq_lwork(k->nrow, k->nvar);
    k->J = malloc(k->nrow * k->nvar * sizeof *k->J);
    k->VT = malloc(k->nvar * k->nvar * sizeof *k->VT);
    k->S = malloc(k->nvar * sizeof *k->S);
    k->work = malloc(k->lwork * sizeof *k->work);
    k->b = malloc(k->nrow * sizeof *k->b);
    k->jpvt = malloc(k->nvar * sizeof *k->jpvt);
    return k->J && k->VT && k->S && k->work && k->b && k->jpvt ? 0 : -1;
}

/* Rank of the reference Jacobian with the first k->ncon constraints, and
 * the drive row when with_drive.  0 on success. */
static int ref_rank(tf_kin *k, int with_drive, double c, double s, size_t *rank)
{
    kin_eval(k, k->Pref, with_drive, c, s, k->r, k->J);
    if (kin_svd(k)) return -1;
    *rank = kin_rank(k, KIN_RANK_RTOL);
    return 0;
}

/* Of the candidate spring holds con[ncon_rigid .. nall), keep (moved to the
 * front, in order) each that takes out a freedom the rigid constraints and
 * the holds kept so far leave, other than the crank's own (it raises the
 * rank both without and with the drive row), until one freedom is left. */
static int kin_choose_holds(tf_kin *k, size_t nall, double c, double s)
{
    size_t base = k->ncon_rigid, kept = 0, r0, r1, r0n, r1n;
    k->ncon = base;
    if (ref_rank(k, 0, c, s, &r0) || ref_rank(k, 1, c, s, &r1)) return -1;
    k->mobility_rigid = k->nvar - r0;
    for (size_t i = base; i < nall && k->nvar - r0 > 1; ++i) {
        kin_con t = k->con[base + kept];
        k->con[base + kept] = k->con[i];
        k->con[i] = t;
        k->ncon = base + kept + 1;
        if (ref_rank(k, 0, c, s, &r0n) || ref_rank(k, 1, c, s, &r1n)) return -1;
        if (r0n > r0 && r1n > r1) {
            ++kept;
            r0 = r0n;
            r1 = r1n;
        }
    }
    k->ncon = base + kept;
    return 0;
}

/* Mobility (rank without the drive row at the reference), whether the
 * crank angle determines the configuration, and the start there. */
static int kin_analyse(tf_kin *k)
{
    size_t rank0, rank1, n2 = 2 * k->nj, nall = k->ncon;
    double c, s;
    if (k->nvar == 0) return 0;
    tf_cs_deg(k->ref_deg, &c, &s);
    if (k->springs && kin_choose_holds(k, nall, c, s)) return -1;
    if (ref_rank(k, 0, c, s, &rank0)) return -1;
    k->mobility = k->nvar - rank0;
    if (!k->springs) k->mobility_rigid = k->mobility;
    if (k->has_drive) {
        if (ref_rank(k, 1, c, s, &rank1)) return -1;
        k->determines = k->mobility == 1 && rank1 == k->nvar;
    }
    if (k->determines) {
        memcpy(k->P, k->Pref, n2 * sizeof *k->P);
        if (!kin_start_ref(k, k->P, k->tan, &k->cur_cond)) {
            /* the reference does not satisfy its own constraints: cannot happen */
            memcpy(k->P, k->Pref, n2 * sizeof *k->P);
            k->determines = 0;
        }
    }
    return 0;
}

/* A workspace; with springs, sprung joints may hold their positions. */
static tf_status kin_create(const tf_model *m, int springs, tf_kin **out, tf_diag *d)
{
    tf_kin *k;
    size_t n2;
    *out = NULL;
    k = calloc(1, sizeof *k);
    if (!k) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the position solver");
    k->m = m;
    k->nj = m->njoint;
    k->nl = m->nlink;
    k->springs = springs;
    k->has_drive = m->drive.present;
    if (k->has_drive) {
        k->crank = m->drive.link;
        k->crank_end = tf_drive_end(m);
    }
    n2 = 2 * (k->nj ? k->nj : 1);
    k->var = calloc(k->nj ? k->nj : 1, sizeof *k->var);
    k->Pref = calloc(n2, sizeof *k->Pref);
    k->Pref_e = calloc(n2, sizeof *k->Pref_e);
    if (!k->var || !k->Pref || !k->Pref_e) goto nomem;
    ref_positions(m, k->Pref_e, k->Pref);
    if (kin_build(k) != TF_OK || kin_arrays(k)) goto nomem;
    k->ref_deg = tf_reference_crank_deg(m);
    k->cur_deg = k->cur_unw = k->ref_deg;
    memcpy(k->P, k->Pref, n2 * sizeof *k->P);
    memcpy(k->P_e, k->Pref_e, n2 * sizeof *k->P_e);
    k->cur_cond = 1.0;
    if (kin_analyse(k)) {
        tf_kin_free(k);
        return tf_diag_set(d, TF_ERR_NUMERIC, 0,
                           "the singular value decomposition of the position Jacobian failed at the reference configuration");
    }
    *out = k;
    return TF_OK;
nomem:
    tf_kin_free(k);
    return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the position solver of %zu joints", m->njoint);
}

/* A moving joint on a link with a support spring (a candidate hold). */
static int has_sprung_joint(const tf_model *m)
{
    for (size_t l = 0; l < m->nlink; ++l)
        for (size_t e = 0; e < 2; ++e) {
            const tf_joint *jt = &m->joint[m->link[l].joint[e]];
            if (!jt->ground && jt->has_spring && (jt->kx > 0.0 || jt->ky > 0.0)) return 1;
        }
    return 0;
}

tf_status tf_kin_alloc(const tf_model *m, tf_kin **out, tf_diag *d)
{
    tf_kin *k, *ks;
    tf_status st;
    *out = NULL;
    if (!m || !m->topo || !m->topo->held) return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_kin_alloc: no finalised model");
    if (m->drive.present && !tf_drive_valid(m))
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_kin_alloc: the drive of an unchecked model");
    st = kin_create(m, 0, &k, d);
    if (st != TF_OK || k->determines || !k->has_drive || !has_sprung_joint(m)) {
        *out = k;
        return st;
    }
    st = kin_create(m, 1, &ks, d);
    if (st != TF_OK) {
        tf_kin_free(k);
        return st;
    }
    if (ks->determines) {
        tf_kin_free(k);
        k = ks;
    } else {
        tf_kin_free(ks);
    }
    *out = k;
    return TF_OK;
}

size_t tf_kin_nhold(const tf_kin *k) { return k ? k->ncon - k->ncon_rigid : 0; }

size_t tf_kin_mobility_rigid(const tf_kin *k) { return k ? k->mobility_rigid : 0; }

tf_status tf_kin_hold(const tf_kin *k, size_t i, size_t *joint, int *axis)
{
    if (!k || i >= k->ncon - k->ncon_rigid) return TF_ERR_INTERNAL;
    const kin_con *c = &k->con[k->ncon_rigid + i];
    *joint = c->j;
    *axis = c->s > 0.5 ? 1 : 0;
    return TF_OK;
}

void tf_kin_free(tf_kin *k)
{
    if (!k) return;
    free(k->var);
    free(k->con);
    free(k->Pref);
    free(k->P);
    free(k->tan);
    free(k->Pw);
    free(k->tanw);
    free(k->Ptry);
    free(k->Ppred);
    free(k->tantry);
    free(k->r);
    free(k->r_e);
    free(k->Pref_e);
    free(k->P_e);
    free(k->Pw_e);
    free(k->Psvd);
    free(k->dx);
    free(k->J);
    free(k->VT);
    free(k->S);
    free(k->work);
    free(k->b);
    free(k->jpvt);
    free(k->Pm);
    free(k->Vm);
    free(k);
}

size_t tf_kin_mobility(const tf_kin *k) { return k ? k->mobility : 0; }

int tf_kin_angle_determines(const tf_kin *k) { return k ? k->determines : 0; }

double tf_kin_reference_angle(const tf_kin *k) { return k ? k->ref_deg : 0.0; }

double tf_kin_condition(const tf_kin *k)
{
    if (!k || !k->has_drive || !k->determines || k->nvar == 0) return 1.0;
    return k->cur_cond;
}

/* ---- moving the crank --------------------------------------------------- */

static void record_limit(tf_kin *k, double from_deg, double to_deg, double reached)
{
    if (to_deg > from_deg) {
        k->hi_known = 1;
        k->hi = reached;
    } else {
        k->lo_known = 1;
        k->lo = reached;
    }
}

static tf_status kin_numeric(tf_kin *k, tf_diag *d, double angle_deg, double at_deg)
{
    if (k->budget_out)
        return tf_diag_set(d, TF_ERR_NUMERIC, 0,
                           "position analysis gives up on the way to crank angle %.10g deg at %.10g deg: "
                           "more than %d continuation steps (links from %.6g to %.6g m: steps far below "
                           "%g deg are needed all the way)",
                           angle_deg, at_deg, KIN_MAX_STEPS, k->Lmin, k->Lmax, KIN_H_MAX_DEG);
    return tf_diag_set(d, TF_ERR_NUMERIC, 0,
                       "position analysis does not converge on the way to crank angle %.10g deg "
                       "(Newton least squares with continuation, stuck at %.10g deg)",
                       angle_deg, at_deg);
}

/* Work out both limits (continuation from the reference, each way). */
static tf_status kin_find_range(tf_kin *k, tf_diag *d)
{
    double reached, cond;
    kin_outcome o;
    if (k->full || (k->hi_known && k->lo_known)) return TF_OK;
    if (!k->hi_known) {
        if (!kin_start_ref(k, k->Pw, k->tanw, &cond)) return kin_numeric(k, d, k->ref_deg, k->ref_deg);
        o = kin_continue(k, k->Pw, k->tanw, &cond, k->ref_deg, k->ref_deg + 360.0, &reached);
        if (o == KIN_REACHED) {
            k->full = 1;
            return TF_OK;
        }
        if (o == KIN_FAILED) return kin_numeric(k, d, k->ref_deg + 360.0, reached);
        record_limit(k, k->ref_deg, k->ref_deg + 360.0, reached);
    }
    if (!k->lo_known) {
        if (!kin_start_ref(k, k->Pw, k->tanw, &cond)) return kin_numeric(k, d, k->ref_deg, k->ref_deg);
        o = kin_continue(k, k->Pw, k->tanw, &cond, k->ref_deg, k->ref_deg - 360.0, &reached);
        if (o == KIN_REACHED) {
            k->full = 1; /* inconsistent with a limit the other way; trust the turn */
            return TF_OK;
        }
        if (o == KIN_FAILED) return kin_numeric(k, d, k->ref_deg - 360.0, reached);
        record_limit(k, k->ref_deg, k->ref_deg - 360.0, reached);
    }
    return TF_OK;
}

static tf_status kin_unreachable(tf_kin *k, double angle_deg, tf_diag *d)
{
    tf_status st = kin_find_range(k, d);
    if (st != TF_OK) return st;
    if (k->full) return kin_numeric(k, d, angle_deg, angle_deg);
    return tf_diag_set(d, TF_ERR_CASE, 0,
                       "cannot assemble at crank angle %.10g deg: the crank moves only between "
                       "%.4f and %.4f deg",
                       angle_deg, k->lo, k->hi);
}

/* Make the reference configuration the current one. */
static void kin_set_reference(tf_kin *k)
{
    memcpy(k->P, k->Pref, 2 * k->nj * sizeof *k->P);
    memcpy(k->P_e, k->Pref_e, 2 * k->nj * sizeof *k->P_e);
}

/* Not determined by the crank angle: only the reference angle is possible. */
static tf_status kin_undetermined(tf_kin *k, double angle_deg, tf_config *out, tf_diag *d)
{
    if (fabs(tf_wrap180(angle_deg - k->ref_deg)) <= KIN_ANGLE_EQ_DEG) {
        kin_set_reference(k);
        k->cur_deg = angle_deg;
        if (out) config_fill(k->m, k->P_e, angle_deg, out);
        return TF_OK;
    }
    if (k->mobility == 0)
        return tf_diag_set(d, TF_ERR_CASE, 0,
                           "cannot assemble at crank angle %.10g deg: the crank cannot turn from "
                           "its reference angle %.10g deg (mobility 0)",
                           angle_deg, k->ref_deg);
    /* a bad case for that angle (exit 2) */
    return tf_diag_set(d, TF_ERR_CASE, 0,
                       "the crank angle does not determine the configuration (mobility %zu): "
                       "only its reference angle %.10g deg can be analysed",
                       k->mobility, k->ref_deg);
}

/* The working configuration (Pw, tanw), solved in double, reached angle_e
 * (angle_deg is angle_e rounded; target: unwrapped): polish it in long
 * double and make it the current one. */
static void kin_commit(tf_kin *k, double cond, long double angle_e, double angle_deg, double target,
                       tf_config *out)
{
    size_t j;
    for (j = 0; j < k->nj; ++j) {
        int fixed = k->var[j] == TF_NONE; /* ground, or on no link: as read */
        k->P_e[2 * j] = fixed ? k->Pref_e[2 * j] : (long double)k->Pw[2 * j];
        k->P_e[2 * j + 1] = fixed ? k->Pref_e[2 * j + 1] : (long double)k->Pw[2 * j + 1];
    }
    kin_polish(k, k->P_e, angle_e);
    for (j = 0; j < 2 * k->nj; ++j) k->P[j] = (double)k->P_e[j];
    memcpy(k->tan, k->tanw, k->nvar * sizeof *k->tan);
    k->cur_cond = cond;
    k->cur_deg = angle_deg;
    k->cur_unw = target;
    if (out) config_fill(k->m, k->P_e, angle_deg, out);
}

tf_status tf_kin_at(tf_kin *k, long double angle_e, tf_config *out, tf_diag *d)
{
    double angle_deg = (double)angle_e, delta, target, reached, cond;
    kin_outcome o;
    int pass;
    if (!k || !isfinite(angle_deg))
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_kin_at: bad argument");
    if (!k->has_drive) {
        kin_set_reference(k);
        k->cur_deg = 0.0;
        if (out) config_fill(k->m, k->P_e, 0.0, out);
        return TF_OK;
    }
    if (!k->determines) return kin_undetermined(k, angle_deg, out, d);
    delta = tf_wrap180(angle_deg - k->ref_deg);
    for (pass = 0; pass < 2; ++pass) {
        if (pass == 1) delta = delta > 0 ? delta - 360.0 : delta + 360.0;
        target = k->ref_deg + delta;
        /* a limit already known on this side: do not search again */
        if ((delta > 0 && k->hi_known && target > k->hi + KIN_LIMIT_MARGIN_DEG)
            || (delta < 0 && k->lo_known && target < k->lo - KIN_LIMIT_MARGIN_DEG))
            continue;
        if (!kin_start_ref(k, k->Pw, k->tanw, &cond)) return kin_numeric(k, d, angle_deg, k->ref_deg);
        o = kin_continue(k, k->Pw, k->tanw, &cond, k->ref_deg, target, &reached);
        if (o == KIN_REACHED) {
            kin_commit(k, cond, angle_e, angle_deg, target, out);
            return TF_OK;
        }
        if (o == KIN_FAILED) return kin_numeric(k, d, angle_deg, reached);
        record_limit(k, k->ref_deg, target, reached);
        if (delta == 0.0) break;
    }
    return kin_unreachable(k, angle_deg, d);
}

tf_status tf_kin_step(tf_kin *k, long double angle_e, tf_config *out, tf_diag *d)
{
    double angle_deg = (double)angle_e, reached, cond, target;
    kin_outcome o;
    if (!k || !isfinite(angle_deg))
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_kin_step: bad argument");
    if (!k->has_drive) return tf_kin_at(k, angle_e, out, d);
    if (!k->determines) {
        if (fabs(tf_wrap180(angle_deg - k->cur_deg)) <= KIN_ANGLE_EQ_DEG) {
            k->cur_deg = angle_deg;
            if (out) config_fill(k->m, k->P_e, angle_deg, out);
            return TF_OK;
        }
        return kin_undetermined(k, angle_deg, out, d);
    }
    target = k->cur_unw + (angle_deg - k->cur_deg);
    if (!k->full && ((k->hi_known && target > k->hi + KIN_LIMIT_MARGIN_DEG)
                     || (k->lo_known && target < k->lo - KIN_LIMIT_MARGIN_DEG)))
        return kin_unreachable(k, angle_deg, d);
    memcpy(k->Pw, k->P, 2 * k->nj * sizeof *k->P);
    memcpy(k->tanw, k->tan, k->nvar * sizeof *k->tan);
    cond = k->cur_cond;
    o = kin_continue(k, k->Pw, k->tanw, &cond, k->cur_deg, angle_deg, &reached);
    if (o == KIN_REACHED) {
        kin_commit(k, cond, angle_e, angle_deg, target, out);
        return TF_OK;
    }
    if (o == KIN_FAILED) return kin_numeric(k, d, angle_deg, reached);
    /* From a limit position (a fold, where the assembly branches meet) the
     * continuation may set off along the other branch and meet the fold
     * again at once.  With a limited range each angle in it lies on the
     * reference branch's one path from the reference: take that path. */
    if (!k->full && fabs(reached - k->cur_deg) <= KIN_LIMIT_MARGIN_DEG) return tf_kin_at(k, angle_e, out, d);
    return kin_unreachable(k, angle_deg, d);
}

tf_status tf_kin_range(tf_kin *k, int *full, double *lo_deg, double *hi_deg, tf_diag *d)
{
    tf_status st;
    int f = 0;
    double lo, hi;
    if (!k) return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_kin_range: bad argument");
    lo = hi = k->ref_deg;
    if (k->has_drive && k->determines) {
        st = kin_find_range(k, d);
        if (st != TF_OK) return st;
        if (k->full) {
            f = 1;
            hi = k->ref_deg + 360.0;
        } else {
            lo = k->lo;
            hi = k->hi;
        }
    }
    if (full) *full = f;
    if (lo_deg) *lo_deg = lo;
    if (hi_deg) *hi_deg = hi;
    return TF_OK;
}
