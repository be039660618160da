/* tmfreq: frequencies over a range of crank angles (see sweep.h). */
#include "tmfreq/sweep.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "tmfreq/kinematics.h"
#include "tmfreq/limits.h"
#include "fem.h"
#include "oop.h"
#include "speed.h"

#define SWEEP_CHUNK 16         /* angles that continue their roots from one another */
#define SWEEP_BLOCK 256        /* angles in memory at once (a multiple of SWEEP_CHUNK) */
#define SWEEP_MAX_THREADS (SWEEP_BLOCK / SWEEP_CHUNK)
#define SWEEP_BLOCK_BYTES ((size_t)8 << 20) /* a block's rows: about this at most */
#define SWEEP_MAX_ANGLES ((double)TF_LIMIT_ANGLES)

typedef enum { ANGLES_NONE = 0, ANGLES_RANGE, ANGLES_AT } angles_kind;

/* One angle's solve. */
typedef struct {
    tf_status st;
    tf_diag d;
    int fem;            /* the failure was the finite element solver's */
    size_t n, n2, nzero, nevals;
    size_t nin, nout, nzero_out; /* TF_SWEEP_OUT: the frequencies of each plane */
    size_t n2in, n2out; /* TF_SWEEP_OUT with compare: the finite element ones */
    double roundoff;    /* finite element solves: fem.h roundoff_rel */
    double neglected[3];/* tf_solver_neglected */
} angle_result;

struct tf_sweep {
    const tf_model *m;
    tf_sweep_opts o;
    size_t cap;              /* frequencies per angle: solver.nmodes */
    tf_kin *kin;             /* the sweep's positions */
    tf_config *at;           /* ANGLES_AT: the configuration placed by the check */
    double at_cond;
    /* the angles */
    angles_kind kind;
    long double from, to, step;
    size_t n;
    int has_at;
    long double at_deg;
    int checked;             /* the kinematic check passed since the last set_* */
    double rpm;              /* crank speed of the solvers (tf_sweep_set_speed) */
    int pre;                 /* 1: the configurations carry a preload          */
    /* per thread */
    size_t nth_max, nth;     /* threads allowed, solvers allocated */
    tf_solver **sol, **fem;
    tf_oop **oop;            /* TF_SWEEP_OUT: the out-of-plane workspaces      */
    /* one block */
    size_t nblk, ncfg;       /* angles per block; configurations allocated */
    tf_config *cfg[SWEEP_BLOCK];
    double angle[SWEEP_BLOCK], cond[SWEEP_BLOCK];
    angle_result res[SWEEP_BLOCK];
    double *f, *f2;          /* ncfg x cap (f2: compare only) */
    double *fo, *fm;         /* TF_SWEEP_OUT: ncfg x cap out of plane; ncfg x 2 cap merged */
    unsigned char *pl;       /* TF_SWEEP_OUT: ncfg x 2 cap, 1 for out of plane  */
    double *fo2, *fm2;       /* TF_SWEEP_OUT with compare: ncfg x cap finite element
                                out of plane; ncfg x 2 cap paired with fm's   */
    double *npl;             /* TF_SWEEP_OUT with a preload: 3 nlink per thread */
    size_t per;              /* shape points per mode: nlink x shape_points (0: none) */
    tf_shape_point *shp;     /* ncfg x cap x per (shape_points > 0 only) */
};

static size_t thread_count(size_t asked)
{
    size_t nth = asked > 0 ? asked : 1;
#ifdef _OPENMP
    if (asked == 0) {
        int t = omp_get_max_threads();
        nth = t > 0 ? (size_t)t : 1;
    }
#else
    nth = 1;
#endif
    return nth < SWEEP_MAX_THREADS ? nth : SWEEP_MAX_THREADS;
}

tf_status tf_sweep_alloc(const tf_model *m, const tf_sweep_opts *o, tf_sweep **out, tf_diag *d)
{
    *out = NULL;
    if (!m || !o || !(o->solver.tol > 0) || (o->solver.nmodes == 0 && !(o->solver.fmax_hz > 0)))
        return tf_diag_set(d, TF_ERR_USAGE, 0, "sweep: no frequencies asked (nmodes 0, no fmax)");
    if (o->solver.nmodes > SIZE_MAX / SWEEP_BLOCK / sizeof(double))
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "sweep: %zu frequencies per angle do not fit in memory",
                           o->solver.nmodes);
    tf_sweep *s = calloc(1, sizeof *s);
    if (!s) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    s->m = m;
    s->o = *o;
    s->cap = o->solver.nmodes;
    if (o->shape_points > 0 && (o->compare || o->shape_points == 1 || !(o->solver.fmax_hz == 0))) {
        free(s);
        return tf_diag_set(d, TF_ERR_USAGE, 0, "sweep: mode shapes need nmodes, 2 points or more and no compare");
    }
    if (!s->o.planes) s->o.planes = TF_SWEEP_IN;
    if (s->o.planes & ~(unsigned)(TF_SWEEP_IN | TF_SWEEP_OUT) ||
        (s->o.planes & TF_SWEEP_OUT && !o->compare && o->solver.method != TF_METHOD_TMM)) {
        free(s);
        return tf_diag_set(d, TF_ERR_USAGE, 0, "sweep: out-of-plane frequencies by the transfer matrix (or "
                           "compare)");
    }
    s->per = o->shape_points * m->nlink;
    s->nth_max = thread_count(o->threads);
    tf_status kst = tf_kin_alloc(m, &s->kin, d);
    if (kst != TF_OK) {
        tf_sweep_free(s);
        return kst;
    }
    s->at = tf_config_alloc(m);
    s->sol = calloc(s->nth_max, sizeof *s->sol);
    s->fem = o->compare ? calloc(s->nth_max, sizeof *s->fem) : NULL;
    s->oop = s->o.planes & TF_SWEEP_OUT ? calloc(s->nth_max, sizeof *s->oop) : NULL;
    s->npl = s->oop ? calloc(3 * m->nlink * s->nth_max, sizeof *s->npl) : NULL;
    if (!s->at || !s->sol || (o->compare && !s->fem) || (s->o.planes & TF_SWEEP_OUT && (!s->oop || !s->npl))) {
        tf_sweep_free(s);
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    }
    /* long rows (fmax: up to nmodes values; mode shapes): fewer angles per block, so
     * that a block's rows stay within SWEEP_BLOCK_BYTES */
    s->nblk = SWEEP_BLOCK;
    size_t row_bytes = s->cap * (sizeof(double) + s->per * sizeof(tf_shape_point));
    if (s->oop) row_bytes = s->cap * ((o->compare ? 8 : 4) * sizeof(double) + 2 + s->per * sizeof(tf_shape_point));
    while (s->nblk > SWEEP_CHUNK * s->nth_max && s->nblk * row_bytes > SWEEP_BLOCK_BYTES)
        s->nblk -= SWEEP_CHUNK;
    *out = s;
    return TF_OK;
}

void tf_sweep_free(tf_sweep *s)
{
    if (!s) return;
    for (size_t t = 0; t < s->nth; t++) {
        tf_solver_free(s->sol[t]);
        if (s->fem) tf_solver_free(s->fem[t]);
        if (s->oop) tf_oop_free(s->oop[t]);
    }
    free(s->sol);
    free(s->fem);
    free(s->oop);
    free(s->fo);
    free(s->fm);
    free(s->pl);
    free(s->fo2);
    free(s->fm2);
    free(s->npl);
    for (size_t i = 0; i < s->ncfg; i++) tf_config_free(s->cfg[i]);
    free(s->f);
    free(s->f2);
    free(s->shp);
    tf_config_free(s->at);
    tf_kin_free(s->kin);
    free(s);
}

int tf_sweep_angle_determines(const tf_sweep *s)
{
    return s->m->drive.present && tf_kin_angle_determines(s->kin);
}

size_t tf_sweep_count(const tf_sweep *s) { return s->kind == ANGLES_NONE ? 0 : s->n; }

/* ---- the angles ------------------------------------------------------------- */
tf_status tf_sweep_set_range(tf_sweep *s, long double from_deg, long double to_deg,
                             long double step_deg, tf_diag *d)
{
    s->kind = ANGLES_NONE;
    s->checked = 0;
    if (!s->m->drive.present)
        return tf_diag_set(d, TF_ERR_USAGE, 0, "the case has no drive (a structure): nothing to sweep");
    double from = (double)from_deg, to = (double)to_deg, step = (double)step_deg;
    if (!isfinite(from) || !isfinite(to) || step == 0 || !isfinite(step) || (to - from) * step < 0)
        return tf_diag_set(d, TF_ERR_USAGE, 0,
                           "the sweep step must be non-zero and go from FROM towards TO");
    double span = (to - from) / step;
    if (span > SWEEP_MAX_ANGLES)
        return tf_diag_set(d, TF_ERR_USAGE, 0, "a sweep of %.6g angles: more than the limit %d (a larger --step)",
                           floor(span) + 1, TF_LIMIT_ANGLES);
    size_t k = (size_t)floor(span + 1e-9);
    s->n = k + 1;
    if (fabs(from + (double)k * step - to) > 1e-9 * (fabs(step) + fabs(to))) s->n++;
    s->from = from_deg;
    s->to = to_deg;
    s->step = step_deg;
    s->kind = ANGLES_RANGE;
    return TF_OK;
}

tf_status tf_sweep_set_cycle(tf_sweep *s, size_t nsteps, tf_diag *d)
{
    s->kind = ANGLES_NONE;
    s->checked = 0;
    if (!tf_sweep_angle_determines(s))
        return tf_diag_set(d, TF_ERR_USAGE, 0,
                           "no cycle to sample: the crank angle does not determine the configuration");
    if (nsteps == 0 || (double)nsteps > SWEEP_MAX_ANGLES)
        return tf_diag_set(d, TF_ERR_USAGE, 0, "a cycle of %zu steps: more than the limit %d (a larger --step)",
                           nsteps, TF_LIMIT_ANGLES);
    int full = 0;
    double lo = 0, hi = 0;
    tf_status st = tf_kin_range(s->kin, &full, &lo, &hi, d);
    if (st != TF_OK) return st;
    if (full) {
        lo = tf_kin_reference_angle(s->kin);
        hi = lo + 360.0;
    }
    s->from = lo;
    s->to = hi;
    s->step = (hi - lo) / (double)nsteps;
    s->n = nsteps + 1;
    s->kind = ANGLES_RANGE;
    return TF_OK;
}

void tf_sweep_set_at(tf_sweep *s, const long double *angle_deg)
{
    s->kind = ANGLES_AT;
    s->checked = 0;
    s->n = 1;
    s->has_at = angle_deg != NULL;
    s->at_deg = angle_deg ? *angle_deg : 0.0L;
}

/* Angle i of a range, to long double precision (the last one: TO itself). */
static long double angle_at(const tf_sweep *s, size_t i)
{
    return i + 1 == s->n ? s->to : s->from + (long double)i * s->step;
}

/* ---- the kinematic check ---------------------------------------------------- */
static tf_status fault_at(tf_sweep_fault *fault, tf_sweep_stage stage, size_t i, double angle,
                          tf_status st)
{
    if (fault) {
        fault->stage = stage;
        fault->index = i;
        fault->angle_deg = angle;
        fault->kin_condition = 1.0;
    }
    return st;
}

/* Walk every angle of the range on a position solver of its own. */
long double tf_sweep_angle(const tf_sweep *s, size_t i)
{
    if (s->kind == ANGLES_AT) return s->has_at ? s->at_deg : (long double)tf_kin_reference_angle(s->kin);
    return angle_at(s, i);
}

tf_status tf_sweep_set_speed(tf_sweep *s, double rpm, tf_diag *d)
{
    tf_status cs = tf_speed_check(s->m, rpm, d);
    if (cs != TF_OK) return cs;
    s->rpm = rpm;
    s->pre = rpm > 0 || tf_speed_has_static(s->m);
    s->checked = 0;
    for (size_t t = 0; t < s->nth; t++) {
        tf_status st = tf_solver_set_speed(s->sol[t], rpm, d);
        if (st == TF_OK && s->fem) st = tf_solver_set_speed(s->fem[t], rpm, d);
        if (st != TF_OK) return st;
    }
    return TF_OK;
}

/* Configuration c's check with a preload on chk: in plane, and with
 * TF_SWEEP_OUT out of plane too (on oop, npl its preload). */
static tf_status scan_one(tf_sweep *s, tf_solver *chk, tf_oop *oop, double *npl, const tf_config *c, tf_diag *d)
{
    tf_status st = tf_solver_check(chk, c, d);
    if (st != TF_OK || !oop) return st;
    st = tf_solver_preload(chk, c, npl, d);
    if (st == TF_OK) st = tf_oop_set_preload(oop, npl, s->rpm, d);
    return st == TF_OK ? tf_oop_buckled(oop, c, d) : st;
}

/* With a preload: every angle's configuration is checked for buckling
 * (and for a held model) before any row, on a solver of its own. */
static tf_status preload_scan(tf_sweep *s, tf_sweep_fault *fault, tf_diag *d)
{
    tf_solver_opts so = s->o.solver;
    if (s->o.compare) so.method = TF_METHOD_TMM;
    so.nmodes = 1;
    so.fmax_hz = 0;
    tf_solver *chk = NULL;
    tf_oop *oop = NULL;
    tf_kin *dry = NULL;
    tf_config *dc = tf_config_alloc(s->m);
    tf_status st = tf_kin_alloc(s->m, &dry, d);
    if (st == TF_OK && !dc) st = tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    if (st == TF_OK) st = tf_solver_alloc(s->m, &so, &chk, d);
    if (st == TF_OK) st = tf_solver_set_speed(chk, s->rpm, d);
    if (st == TF_OK && s->oop) st = tf_oop_alloc(s->m, 0, &oop, d);
    tf_sweep_stage stage = so.method == TF_METHOD_FEM ? TF_SWEEP_STAGE_FEM : TF_SWEEP_STAGE_TMM;
    if (st == TF_OK && s->kind == ANGLES_AT) {
        st = scan_one(s, chk, oop, s->npl, s->at, d);
        if (st != TF_OK) fault_at(fault, stage, 0, s->at->crank_deg, st);
    }
    for (size_t i = 0; st == TF_OK && s->kind != ANGLES_AT && i < s->n; i++) {
        long double a = angle_at(s, i);
        st = i == 0 ? tf_kin_at(dry, a, dc, d) : tf_kin_step(dry, a, dc, d);
        if (st != TF_OK) {
            fault_at(fault, TF_SWEEP_STAGE_KINEMATICS, i, (double)a, st);
            break;
        }
        st = scan_one(s, chk, oop, s->npl, dc, d);
        if (st != TF_OK) fault_at(fault, stage, i, (double)a, st);
    }
    tf_oop_free(oop);
    tf_solver_free(chk);
    tf_kin_free(dry);
    tf_config_free(dc);
    return st;
}

static tf_status walk_range(const tf_sweep *s, tf_sweep_fault *fault, tf_diag *d)
{
    tf_kin *dry = NULL;
    tf_config *dc = tf_config_alloc(s->m);
    tf_status st = tf_kin_alloc(s->m, &dry, d);
    if (st == TF_OK && !dc) st = tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    for (size_t i = 0; st == TF_OK && i < s->n; i++) {
        long double a = angle_at(s, i);
        st = i == 0 ? tf_kin_at(dry, a, dc, d) : tf_kin_step(dry, a, dc, d);
        if (st != TF_OK) fault_at(fault, TF_SWEEP_STAGE_KINEMATICS, i, (double)a, st);
    }
    tf_kin_free(dry);
    tf_config_free(dc);
    return st;
}

/* The single configuration of ANGLES_AT, into s->at. */
static tf_status place(tf_sweep *s, tf_sweep_fault *fault, tf_diag *d)
{
    if (!s->m->drive.present) {
        tf_config_reference(s->m, s->at);
        s->at_cond = 1.0;
        return TF_OK;
    }
    long double a = s->has_at ? s->at_deg : tf_kin_reference_angle(s->kin);
    tf_status st = tf_kin_at(s->kin, a, s->at, d);
    if (st != TF_OK) return fault_at(fault, TF_SWEEP_STAGE_KINEMATICS, 0, (double)a, st);
    s->at_cond = tf_kin_condition(s->kin);
    return TF_OK;
}

/* The finite element eigenproblems of the whole sweep against
 * TF_LIMIT_FEM_WORK: the floating-point operations of one banded
 * eigenproblem (tf_fem_cost: on the case's reference configuration, its
 * lowest modes and 3 zero modes at most) at every angle, for each problem
 * the sweep solves by the finite elements (in plane; out of the plane too
 * with compare over TF_SWEEP_OUT); TF_ERR_USAGE up front beyond it. */
static tf_status fem_work(const tf_sweep *s, tf_diag *d)
{
    if (!s->o.compare && s->o.solver.method != TF_METHOD_FEM) return TF_OK;
    size_t nel = s->o.solver.nel ? s->o.solver.nel : 1, ni = 0, no = 0, nv = s->o.solver.nmodes + 3;
    int in = (s->o.planes & TF_SWEEP_IN) != 0, out = s->o.compare && (s->o.planes & TF_SWEEP_OUT);
    double wi = 0.0, wo = 0.0, bytes = 0.0;
    tf_diag d1 = { 0, "" };
    if ((in && tf_fem_cost(s->m, nel, 0, nv, &ni, &wi, &bytes, &d1) != TF_OK) ||
        (out && tf_fem_cost(s->m, nel, 1, nv, &no, &wo, &bytes, &d1) != TF_OK))
        return TF_OK; /* the solve reports it */
    double per = wi + wo, work = (double)s->n * per;
    if (work <= TF_LIMIT_FEM_WORK) return TF_OK;
    double most = floor(TF_LIMIT_FEM_WORK / per);
    if (!out || !in)
        return tf_diag_set(d, TF_ERR_USAGE, 0,
                           "%zu angles x a%s finite element eigenproblem of %zu unknowns (%zu elements per link, "
                           "%.3g operations): %.3g, more than the limit %.3g: ask at most %.0f angles (a larger "
                           "--step) or fewer --elements",
                           s->n, out ? "n out-of-plane" : "", out ? no : ni, nel, per, work, TF_LIMIT_FEM_WORK,
                           most < 1 ? 1 : most);
    return tf_diag_set(d, TF_ERR_USAGE, 0,
                       "%zu angles x finite element eigenproblems of %zu unknowns in the plane and %zu out of it "
                       "(%zu elements per link, %.3g operations): %.3g, more than the limit %.3g: ask at most %.0f "
                       "angles (a larger --step), fewer --elements or one plane (--plane)",
                       s->n, ni, no, nel, per, work, TF_LIMIT_FEM_WORK, most < 1 ? 1 : most);
}

tf_status tf_sweep_check(tf_sweep *s, tf_sweep_fault *fault, tf_diag *d)
{
    fault_at(fault, TF_SWEEP_STAGE_NONE, 0, 0.0, TF_OK);
    if (s->kind == ANGLES_NONE)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_sweep_check: no angles set");
    tf_status st = fem_work(s, d);
    if (st != TF_OK) return st;
    if (s->kind == ANGLES_AT) {
        st = place(s, fault, d);
    } else {
        /* A bad case never yields numbers: where the crank cannot turn
         * fully, walk the whole sweep's kinematics first, so that an
         * unreachable angle is reported before any row. */
        int full = 1;
        double lo, hi;
        st = tf_kin_range(s->kin, &full, &lo, &hi, d);
        if (st != TF_OK) fault_at(fault, TF_SWEEP_STAGE_KINEMATICS, 0, (double)s->from, st);
        else if (!full) st = walk_range(s, fault, d);
    }
    if (st == TF_OK && s->pre) st = preload_scan(s, fault, d);
    s->checked = st == TF_OK;
    return st;
}

/* ---- the work of one block ---------------------------------------------------- */
/* Solvers for nth threads and room for nb angles. */
static tf_status grow(tf_sweep *s, size_t nth, size_t nb, tf_diag *d)
{
    tf_solver_opts so = s->o.solver;
    if (s->o.compare) so.method = TF_METHOD_TMM;
    for (; s->nth < nth; s->nth++) {
        tf_solver_opts sf = so;
        sf.method = TF_METHOD_FEM;
        tf_status st = tf_solver_alloc(s->m, &so, &s->sol[s->nth], d);
        if (st == TF_OK && s->o.compare) st = tf_solver_alloc(s->m, &sf, &s->fem[s->nth], d);
        if (st == TF_OK && s->pre) st = tf_solver_set_speed(s->sol[s->nth], s->rpm, d);
        if (st == TF_OK && s->pre && s->o.compare) st = tf_solver_set_speed(s->fem[s->nth], s->rpm, d);
        if (st == TF_OK && s->oop) st = tf_oop_alloc(s->m, s->cap, &s->oop[s->nth], d);
        if (st != TF_OK) {
            s->nth++; /* freed by tf_sweep_free */
            return st;
        }
    }
    if (nb <= s->ncfg) return TF_OK;
    double *f = realloc(s->f, nb * s->cap * sizeof *f);
    if (f) s->f = f;
    double *f2 = s->o.compare ? realloc(s->f2, nb * s->cap * sizeof *f2) : NULL;
    if (f2) s->f2 = f2;
    if (!f || (s->o.compare && !f2)) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    if (s->oop) {
        double *fo = realloc(s->fo, nb * s->cap * sizeof *fo);
        if (fo) s->fo = fo;
        double *fm = realloc(s->fm, 2 * nb * s->cap * sizeof *fm);
        if (fm) s->fm = fm;
        unsigned char *pl = realloc(s->pl, 2 * nb * s->cap);
        if (pl) s->pl = pl;
        if (!fo || !fm || !pl) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    }
    if (s->oop && s->o.compare) {
        double *fo2 = realloc(s->fo2, nb * s->cap * sizeof *fo2);
        if (fo2) s->fo2 = fo2;
        double *fm2 = realloc(s->fm2, 2 * nb * s->cap * sizeof *fm2);
        if (fm2) s->fm2 = fm2;
        if (!fo2 || !fm2) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    }
    if (s->per > 0) {
        tf_shape_point *p = nb * s->cap <= SIZE_MAX / s->per / sizeof *p
                                ? realloc(s->shp, nb * s->cap * s->per * sizeof *p) : NULL;
        if (!p) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the mode shapes");
        s->shp = p;
    }
    for (; s->ncfg < nb; s->ncfg++)
        if (!(s->cfg[s->ncfg] = tf_config_alloc(s->m)))
            return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    return TF_OK;
}

/* The configurations of angles b0 .. b0+nb-1, in order. */
static tf_status configure(tf_sweep *s, size_t b0, size_t nb, tf_sweep_fault *fault, tf_diag *d)
{
    for (size_t i = 0; i < nb; i++) {
        if (s->kind == ANGLES_AT) {
            tf_config_copy(s->cfg[i], s->at);
            s->angle[i] = s->m->drive.present ? s->at->crank_deg : 0.0;
            s->cond[i] = s->at_cond;
            continue;
        }
        long double a = angle_at(s, b0 + i);
        tf_status st = b0 + i == 0 ? tf_kin_at(s->kin, a, s->cfg[i], d)
                                   : tf_kin_step(s->kin, a, s->cfg[i], d);
        if (st != TF_OK) return fault_at(fault, TF_SWEEP_STAGE_KINEMATICS, b0 + i, (double)a, st);
        s->angle[i] = (double)a;
        s->cond[i] = tf_kin_condition(s->kin);
    }
    return TF_OK;
}

/* Frequencies of angle i of the block on thread t; cont: continue the roots
 * from angle i-1 (same chunk). */
static void solve_oop(tf_sweep *s, size_t t, size_t i, int cont);

static void solve_one(tf_sweep *s, size_t t, size_t i, int cont)
{
    angle_result *ar = &s->res[i];
    size_t cap = s->cap;
    double *f = s->f + i * cap;
    const double *prev = cont ? s->f + (i - 1) * cap : NULL;
    size_t nprev = cont ? s->res[i - 1].n : 0;
    memset(ar, 0, sizeof *ar);
    if (s->oop) {
        solve_oop(s, t, i, cont);
        return;
    }
    ar->st = tf_solver_run(s->sol[t], s->cfg[i], prev, nprev, f, cap, &ar->n, &ar->nzero, &ar->d);
    ar->roundoff = tf_solver_fem_roundoff(s->sol[t]);
    tf_solver_neglected(s->sol[t], ar->neglected);
    if (ar->st == TF_OK && (s->o.compare || s->o.solver.method == TF_METHOD_TMM))
        ar->nevals = tf_solver_evals(s->sol[t]);
    if (ar->st == TF_OK && s->per > 0 && ar->n > 0)
        ar->st = tf_solver_shapes(s->sol[t], s->cfg[i], s->o.shape_points, s->shp + i * s->cap * s->per, &ar->d);
    if (ar->st != TF_OK || !s->o.compare) return;
    size_t nz2;
    ar->st = tf_solver_run(s->fem[t], s->cfg[i], NULL, 0, s->f2 + i * cap, cap, &ar->n2, &nz2, &ar->d);
    ar->fem = ar->st != TF_OK;
    ar->roundoff = tf_solver_fem_roundoff(s->fem[t]);
}

/* The merged row of angle i: the lowest cap of both planes (fmax: all). */
static void merge_planes(tf_sweep *s, size_t i)
{
    angle_result *ar = &s->res[i];
    const double *fi = s->f + i * s->cap, *fo = s->fo + i * s->cap;
    double *fm = s->fm + 2 * i * s->cap;
    unsigned char *pl = s->pl + 2 * i * s->cap;
    size_t a = 0, b = 0, k = 0;
    while ((a < ar->nin || b < ar->nout) && (s->o.solver.fmax_hz > 0 || k < s->cap)) {
        int in = b >= ar->nout || (a < ar->nin && fi[a] <= fo[b]);
        fm[k] = in ? fi[a++] : fo[b++];
        pl[k++] = (unsigned char)!in;
    }
    ar->n = k;
    if (!s->o.compare) return;
    /* compare: each merged value's finite element partner, the one of the
     * same plane and rank, as long as there is one */
    const double *gi = s->f2 + i * s->cap, *go = s->fo2 + i * s->cap;
    double *fm2 = s->fm2 + 2 * i * s->cap;
    size_t ra = 0, rb = 0;
    for (ar->n2 = 0; ar->n2 < k; ar->n2++) {
        size_t j = ar->n2, r = pl[j] ? rb++ : ra++;
        if (r >= (pl[j] ? ar->n2out : ar->n2in)) break;
        fm2[j] = pl[j] ? go[r] : gi[r];
    }
}

/* TF_SWEEP_OUT with compare: the finite element frequencies of angle i on
 * thread t, in plane (when selected) and out of plane (npl: the preload, or
 * NULL). */
static void solve_fem_planes(tf_sweep *s, size_t t, size_t i, const double *npl)
{
    angle_result *ar = &s->res[i];
    const tf_solver_opts *so = &s->o.solver;
    size_t cap = s->cap, nz2;
    double ro = 0.0;
    if (s->o.planes & TF_SWEEP_IN) {
        ar->st = tf_solver_run(s->fem[t], s->cfg[i], NULL, 0, s->f2 + i * cap, cap, &ar->n2in, &nz2, &ar->d);
        ar->roundoff = tf_solver_fem_roundoff(s->fem[t]);
        if (ar->st != TF_OK) {
            ar->fem = 1;
            ar->n2 = ar->n2in;
            return;
        }
    }
    ar->st = tf_oop_fem(s->m, s->cfg[i], so->nel, so->nmodes, so->fmax_hz, npl, s->fo2 + i * cap, cap, &ar->n2out,
                        &ro, &ar->d);
    if (ro > ar->roundoff) ar->roundoff = ro;
    if (ar->st != TF_OK) {
        ar->fem = 1;
        ar->n2 = ar->n2out;
    }
}

/* TF_SWEEP_OUT with shapes: the shapes of angle i's merged row, in its
 * order: the in-plane ones (tf_solver_shapes of the run, into the row's
 * room, then moved back to their merged places: each in-plane mode's
 * place is at or after its rank), then the out-of-plane ones. */
static void merged_shapes(tf_sweep *s, size_t t, size_t i)
{
    angle_result *ar = &s->res[i];
    const unsigned char *pl = s->pl + 2 * i * s->cap;
    const double *fo = s->fo + i * s->cap;
    tf_shape_point *S = s->shp + i * s->cap * s->per;
    size_t per = s->per, nin = 0;
    for (size_t k = 0; k < ar->n; k++) nin += !pl[k];
    if (nin > 0) ar->st = tf_solver_shapes(s->sol[t], s->cfg[i], s->o.shape_points, S, &ar->d);
    for (size_t k = ar->n, a = nin; ar->st == TF_OK && k-- > 0;)
        if (!pl[k] && --a != k) memcpy(S + k * per, S + a * per, per * sizeof *S);
    for (size_t k = 0, b = 0; ar->st == TF_OK && k < ar->n; k++)
        if (pl[k]) ar->st = tf_oop_shape(s->oop[t], s->cfg[i], fo[b++], s->o.shape_points, S + k * per, &ar->d);
}

/* TF_SWEEP_OUT: the selected planes of angle i on thread t, merged; cont:
 * each plane continues its roots from angle i-1. */
static void solve_oop(tf_sweep *s, size_t t, size_t i, int cont)
{
    angle_result *ar = &s->res[i];
    size_t cap = s->cap;
    const tf_solver_opts *so = &s->o.solver;
    if (s->o.planes & TF_SWEEP_IN) {
        const double *prev = cont ? s->f + (i - 1) * cap : NULL;
        ar->st = tf_solver_run(s->sol[t], s->cfg[i], prev, cont ? s->res[i - 1].nin : 0, s->f + i * cap, cap,
                               &ar->nin, &ar->nzero, &ar->d);
        if (ar->st != TF_OK) {
            ar->n = ar->nin;
            return;
        }
        tf_solver_neglected(s->sol[t], ar->neglected);
        ar->nevals = tf_solver_evals(s->sol[t]);
    }
    double *npl = s->pre ? s->npl + 3 * s->m->nlink * t : NULL;
    if (npl) { /* the configuration's preload, from the in-plane static solution */
        ar->st = tf_solver_preload(s->sol[t], s->cfg[i], npl, &ar->d);
        if (ar->st == TF_OK) ar->st = tf_oop_set_preload(s->oop[t], npl, s->rpm, &ar->d);
        if (ar->st != TF_OK) return;
    }
    const double *prev = cont ? s->fo + (i - 1) * cap : NULL;
    ar->st = tf_oop_run(s->oop[t], s->cfg[i], so->nmodes, so->fmax_hz, so->tol, prev,
                        cont ? s->res[i - 1].nout : 0, s->fo + i * cap, cap, &ar->nout, &ar->nzero_out, &ar->d);
    ar->nevals += tf_oop_evals(s->oop[t]);
    if (ar->st != TF_OK) {
        ar->n = ar->nout;
        return;
    }
    if (s->o.compare) {
        solve_fem_planes(s, t, i, npl);
        if (ar->st != TF_OK) return;
    }
    merge_planes(s, i);
    if (s->per > 0 && ar->n > 0) merged_shapes(s, t, i);
}

/* The block's frequencies, in parallel by chunks of SWEEP_CHUNK angles;
 * each chunk continues its roots from its own first angle.  The chunks do
 * not depend on the number of threads. */
static void solve_block(tf_sweep *s, size_t nb)
{
    long nchunk = (long)((nb + SWEEP_CHUNK - 1) / SWEEP_CHUNK);
#ifdef _OPENMP
    int nth = (int)(s->nth < (size_t)nchunk ? s->nth : (size_t)nchunk);
#pragma omp parallel for schedule(dynamic, 1) num_threads(nth)
#endif
    for (long c = 0; c < nchunk; c++) {
        size_t t = 0;
#ifdef _OPENMP
        t = (size_t)omp_get_thread_num();
#endif
        size_t i0 = (size_t)c * SWEEP_CHUNK, i1 = i0 + SWEEP_CHUNK < nb ? i0 + SWEEP_CHUNK : nb;
        for (size_t i = i0; i < i1; i++) {
            solve_one(s, t, i, i > i0);
            if (s->res[i].st != TF_OK) {
                for (size_t j = i + 1; j < i1; j++) s->res[j].st = TF_ERR_INTERNAL; /* not run */
                break;
            }
        }
    }
}

/* The status of a failed solve (sweep.h). */
static tf_status solve_failure(const tf_sweep *s, const angle_result *ar)
{
    if (ar->st == TF_ERR_USAGE && (ar->fem ? ar->n2 : ar->n) > s->cap) return TF_ERR_USAGE;
    if (ar->st == TF_ERR_USAGE || ar->st == TF_ERR_NUMERIC) return TF_ERR_NUMERIC;
    return ar->st;
}

/* Hand the block's rows to the callback, in order, up to a failure. */
static tf_status deliver(tf_sweep *s, size_t b0, size_t nb, tf_sweep_row_fn row, void *ctx,
                         tf_sweep_fault *fault, tf_diag *d)
{
    for (size_t i = 0; i < nb; i++) {
        const angle_result *ar = &s->res[i];
        if (ar->st != TF_OK) {
            int fem = ar->fem || (s->o.solver.method == TF_METHOD_FEM && !s->o.compare);
            *d = ar->d;
            if (!d->msg[0]) /* every failing status carries a message */
                tf_diag_set(d, ar->st, 0, "the %s solver failed (%s)", fem ? "finite element" : "transfer matrix",
                            tf_status_name(ar->st));
            fault_at(fault, fem ? TF_SWEEP_STAGE_FEM : TF_SWEEP_STAGE_TMM, b0 + i,
                     s->cfg[i]->crank_deg, TF_OK);
            if (fault) fault->kin_condition = s->cond[i];
            return solve_failure(s, ar);
        }
        tf_sweep_row r = { b0 + i, s->n, s->angle[i], s->oop ? s->fm + 2 * i * s->cap : s->f + i * s->cap, ar->n,
                           !s->o.compare ? NULL : s->oop ? s->fm2 + 2 * i * s->cap : s->f2 + i * s->cap, ar->n2,
                           ar->nzero,
                           ar->roundoff, s->cond[i], ar->nevals, i + 1 == nb,
                           { ar->neglected[0], ar->neglected[1], ar->neglected[2] },
                           s->per > 0 ? s->shp + i * s->cap * s->per : NULL,
                           s->oop ? s->pl + 2 * i * s->cap : NULL, ar->nzero_out };
        tf_status st = row(ctx, &r, d);
        if (st != TF_OK) return fault_at(fault, TF_SWEEP_STAGE_CLIENT, b0 + i, s->angle[i], st);
    }
    return TF_OK;
}

tf_status tf_sweep_run(tf_sweep *s, tf_sweep_row_fn row, void *ctx, tf_sweep_fault *fault,
                       tf_diag *d)
{
    fault_at(fault, TF_SWEEP_STAGE_NONE, 0, 0.0, TF_OK);
    if (!row) return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_sweep_run: no row callback");
    tf_status st = s->checked ? TF_OK : tf_sweep_check(s, fault, d);
    if (st != TF_OK) return st;
    size_t nchunks = (s->n + SWEEP_CHUNK - 1) / SWEEP_CHUNK;
    size_t nb_max = s->n < s->nblk ? nchunks * SWEEP_CHUNK : s->nblk;
    if (nb_max > s->nblk) nb_max = s->nblk;
    st = grow(s, nchunks < s->nth_max ? nchunks : s->nth_max, nb_max, d);
    if (st != TF_OK) return st;
    for (size_t b0 = 0; b0 < s->n; b0 += s->nblk) {
        size_t nb = s->n - b0 < s->nblk ? s->n - b0 : s->nblk;
        st = configure(s, b0, nb, fault, d);
        if (st != TF_OK) return st;
        solve_block(s, nb);
        st = deliver(s, b0, nb, row, ctx, fault, d);
        if (st != TF_OK) return st;
    }
    return TF_OK;
}
