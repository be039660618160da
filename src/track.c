/* tmfreq: modes followed by their shapes along a sweep (see track.h). */
#include "tmfreq/track.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "oop.h"
#include "speed.h"
#include "tmfreq/kinematics.h"

#define TRACK_REMAP 1e-4 /* relative: values handed over by nearness, not by rank */

/* One solve's candidates: nc frequencies (Hz) and their shapes; out of
 * the plane too (tf_track_set_planes): pl, 1 for an out-of-plane one (NULL
 * in plane only), and each plane's own frequencies fin, fout. */
typedef struct {
    double *f;
    tf_shape_point *S;
    unsigned char *pl;
    double *fin, *fout;
} cand;

struct tf_track {
    const tf_model *m;
    tf_solver *sol;          /* refinement and beside solves                    */
    tf_oop *oop;             /* out of plane too: their out-of-plane solves     */
    double *npl;             /* 3 nlink: out of plane, the preload of the solve */
    unsigned planes;         /* TF_SWEEP_IN | TF_SWEEP_OUT                      */
    tf_kin *kin;
    tf_config *cfg;
    size_t nt, nc, per;      /* columns, candidates per angle, points per shape */
    size_t rows;             /* rows seen                                       */
    double rep;              /* relative: repeated frequencies (track.h)        */
    double tol;              /* the root search's relative tolerance            */
    int first_repeated;      /* the first row had repeated frequencies          */
    double prev_ang;         /* the last row's angle, deg                       */
    double *prevf;           /* nt: the last row's tracked values               */
    signed char *ord;        /* nt x nt, j < k: the last strict order of f_j, f_k */
    double *ord_ang;         /* nt x nt: the angle of that order, deg            */
    tf_shape_point *ref;     /* nt x per: each column's reference shape         */
    cand mid[TF_TRACK_BISECT + 1], beside[TF_TRACK_BISECT + 1];
    double *mac;             /* nt x nc                                          */
    size_t *asg;             /* nt: the candidate of each column                 */
    /* the Hungarian method's workspace */
    double *u, *v, *minv;
    size_t *p, *way;
    unsigned char *used;
    tf_track_event ev;       /* of the row in progress                           */
};

static void cand_free(cand *c)
{
    free(c->f);
    free(c->S);
    free(c->pl);
    free(c->fin);
    free(c->fout);
}

void tf_track_free(tf_track *t)
{
    if (!t) return;
    tf_solver_free(t->sol);
    tf_oop_free(t->oop);
    free(t->npl);
    tf_kin_free(t->kin);
    tf_config_free(t->cfg);
    free(t->prevf);
    free(t->ord);
    free(t->ord_ang);
    free(t->ref);
    for (int i = 0; i <= TF_TRACK_BISECT; i++) {
        cand_free(&t->mid[i]);
        cand_free(&t->beside[i]);
    }
    free(t->mac); free(t->asg);
    free(t->u); free(t->v); free(t->minv); free(t->p); free(t->way); free(t->used);
    free(t);
}

static int cand_alloc(cand *c, size_t nc, size_t per)
{
    c->f = malloc(nc * sizeof *c->f);
    c->S = malloc(nc * per * sizeof *c->S);
    return c->f && c->S;
}

tf_status tf_track_alloc(const tf_model *m, const tf_solver_opts *so, double rpm, size_t ntrack,
                         tf_track **out, tf_diag *d)
{
    *out = NULL;
    if (ntrack > TF_TRACK_MAX)
        return tf_diag_set(d, TF_ERR_USAGE, 0, "mode tracking follows at most %d modes, not %zu", TF_TRACK_MAX, ntrack);
    if (!m || !so || ntrack == 0 || so->fmax_hz > 0 || so->nmodes != ntrack + TF_TRACK_EXTRA)
        return tf_diag_set(d, TF_ERR_USAGE, 0, "track: %zu columns need %zu modes per angle and no fmax", ntrack,
                           ntrack + TF_TRACK_EXTRA);
    size_t nc = so->nmodes, per = m->nlink * TF_TRACK_POINTS;
    if (per == 0 || nc > SIZE_MAX / per / sizeof(tf_shape_point) / 4)
        return tf_diag_set(d, TF_ERR_USAGE, 0, "track: %zu modes of %zu links are too many", nc, m->nlink);
    tf_track *t = calloc(1, sizeof *t);
    if (!t) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the tracker");
    t->m = m;
    t->nt = ntrack;
    t->nc = nc;
    t->per = per;
    t->rep = fmax(TF_TRACK_REPEAT, TF_TRACK_REPEAT_TOL * so->tol);
    t->tol = so->tol;
    t->planes = TF_SWEEP_IN;
    tf_status st = tf_solver_alloc(m, so, &t->sol, d);
    if (st == TF_OK) st = tf_solver_set_speed(t->sol, rpm, d);
    if (st == TF_OK) st = tf_kin_alloc(m, &t->kin, d);
    int ok = st == TF_OK && (t->cfg = tf_config_alloc(m)) != NULL;
    ok = ok && (t->prevf = malloc(ntrack * sizeof *t->prevf)) && (t->ref = malloc(ntrack * per * sizeof *t->ref));
    for (int i = 0; ok && i <= TF_TRACK_BISECT; i++)
        ok = cand_alloc(&t->mid[i], nc, per) && cand_alloc(&t->beside[i], nc, per);
    ok = ok && (t->ord = calloc(ntrack * ntrack, 1)) && (t->ord_ang = calloc(ntrack * ntrack, sizeof *t->ord_ang));
    ok = ok && (t->mac = malloc(ntrack * nc * sizeof *t->mac)) && (t->asg = malloc(ntrack * sizeof *t->asg));
    ok = ok && (t->u = malloc((ntrack + 1) * sizeof *t->u)) && (t->v = malloc((nc + 1) * sizeof *t->v));
    ok = ok && (t->minv = malloc((nc + 1) * sizeof *t->minv)) && (t->p = malloc((nc + 1) * sizeof *t->p));
    ok = ok && (t->way = malloc((nc + 1) * sizeof *t->way)) && (t->used = malloc(nc + 1));
    if (!ok) {
        tf_track_free(t);
        return st != TF_OK ? st : tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the tracker");
    }
    *out = t;
    return TF_OK;
}

tf_status tf_track_set_planes(tf_track *t, unsigned planes, tf_diag *d)
{
    if (!planes || planes & ~(unsigned)(TF_SWEEP_IN | TF_SWEEP_OUT))
        return tf_diag_set(d, TF_ERR_USAGE, 0, "track: planes %u", planes);
    t->planes = planes;
    if (!(planes & TF_SWEEP_OUT) || t->oop) return TF_OK;
    tf_status st = tf_oop_alloc(t->m, t->nc, &t->oop, d);
    if (st == TF_OK && !(t->npl = malloc(3 * t->m->nlink * sizeof *t->npl)))
        st = tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the tracker");
    for (int i = 0; st == TF_OK && i <= TF_TRACK_BISECT; i++) {
        cand *c[2] = { &t->mid[i], &t->beside[i] };
        for (int k = 0; k < 2; k++)
            if (!(c[k]->pl = malloc(t->nc)) || !(c[k]->fin = malloc(t->nc * sizeof(double))) ||
                !(c[k]->fout = malloc(t->nc * sizeof(double))))
                st = tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory for the tracker");
    }
    return st;
}

tf_status tf_track_reset(tf_track *t, double rpm, tf_diag *d)
{
    t->rows = 0;
    t->first_repeated = 0;
    memset(t->ord, 0, t->nt * t->nt);
    return tf_solver_set_speed(t->sol, rpm, d);
}

/* ---- the assignment ----------------------------------------------------------- */

/* The assignment of the nt columns to distinct candidates of maximal total
 * MAC (t->mac), into t->asg: the Hungarian method on the cost -MAC
 * (rows = columns, 1-based in the workspace, potentials u, v). */
static void hungarian(tf_track *t)
{
    size_t n = t->nt, mc = t->nc;
    for (size_t j = 0; j <= mc; j++) t->v[j] = 0, t->p[j] = 0, t->way[j] = 0;
    for (size_t i = 0; i <= n; i++) t->u[i] = 0;
    for (size_t i = 1; i <= n; i++) {
        size_t j0 = 0;
        t->p[0] = i;
        for (size_t j = 0; j <= mc; j++) t->minv[j] = HUGE_VAL, t->used[j] = 0;
        do {
            t->used[j0] = 1;
            size_t i0 = t->p[j0], j1 = 0;
            double delta = HUGE_VAL;
            for (size_t j = 1; j <= mc; j++) {
                if (t->used[j]) continue;
                double cur = -t->mac[(i0 - 1) * mc + (j - 1)] - t->u[i0] - t->v[j];
                if (cur < t->minv[j]) t->minv[j] = cur, t->way[j] = j0;
                if (t->minv[j] < delta) delta = t->minv[j], j1 = j;
            }
            for (size_t j = 0; j <= mc; j++) {
                if (t->used[j]) {
                    t->u[t->p[j]] += delta;
                    t->v[j] -= delta;
                } else {
                    t->minv[j] -= delta;
                }
            }
            j0 = j1;
        } while (t->p[j0] != 0);
        do {
            size_t j1 = t->way[j0];
            t->p[j0] = t->p[j1];
            j0 = j1;
        } while (j0 != 0);
    }
    for (size_t j = 1; j <= mc; j++)
        if (t->p[j]) t->asg[t->p[j] - 1] = j - 1;
}

/* MAC of every column's reference against the candidates S, then the
 * assignment; returns the smallest MAC of a column in it. */
static double match(tf_track *t, const tf_shape_point *S)
{
    for (size_t k = 0; k < t->nt; k++)
        for (size_t j = 0; j < t->nc; j++)
            t->mac[k * t->nc + j] = tf_shape_mac(t->ref + k * t->per, S + j * t->per, t->per);
    hungarian(t);
    double worst = HUGE_VAL;
    for (size_t k = 0; k < t->nt; k++) {
        double a = t->mac[k * t->nc + t->asg[k]];
        if (a < worst) worst = a;
    }
    return worst;
}

static void note_pair(size_t *count, size_t pair[2], size_t j, size_t k)
{
    if ((*count)++ == 0) {
        pair[0] = j;
        pair[1] = k;
    }
}

/* Veers of the assignment just made (track.h): ambiguous pairs; with
 * coarse (the sweep's own step), also pairs with a MAC below
 * TF_TRACK_MAC_MIN and close frequencies at either end (f: the
 * candidates'; the last row's values). */
static void veers(tf_track *t, const double *f, int coarse)
{
    size_t nc = t->nc;
    for (size_t j = 0; j < t->nt; j++)
        for (size_t k = j + 1; k < t->nt; k++) {
            size_t p = t->asg[j], q = t->asg[k];
            double mjp = t->mac[j * nc + p], mkq = t->mac[k * nc + q];
            double margin = mjp + mkq - t->mac[j * nc + q] - t->mac[k * nc + p];
            int low = coarse && (mjp < TF_TRACK_MAC_MIN || mkq < TF_TRACK_MAC_MIN) &&
                      (fabs(f[p] - f[q]) <= TF_TRACK_VEER_GAP * fmax(f[p], f[q]) ||
                       fabs(t->prevf[j] - t->prevf[k]) <= TF_TRACK_VEER_GAP * fmax(t->prevf[j], t->prevf[k]));
            if (margin < TF_TRACK_VEER_MARGIN || low) note_pair(&t->ev.nveer, t->ev.veer, j, k);
        }
}

static tf_status solve_at(tf_track *t, double a, cand *c, tf_diag *d);

/* 1 when candidate j of f (nc ascending) is repeated to relative tolerance
 * rel; pl (NULL: one plane): the candidates' planes, a frequency repeated
 * only by one of the other plane is not (its shape is its plane's own: the
 * MAC of shapes of the two planes is 0). */
static int repeated(const double *f, const unsigned char *pl, size_t nc, size_t j, double rel)
{
    if (!pl) return (j > 0 && f[j] - f[j - 1] <= rel * f[j]) || (j + 1 < nc && f[j + 1] - f[j] <= rel * f[j + 1]);
    for (size_t i = 0; i < nc; i++)
        if (i != j && pl[i] == pl[j] && fabs(f[i] - f[j]) <= rel * fmax(f[i], f[j])) return 1;
    return 0;
}

static int any_repeated(const tf_track *t, const double *f, const unsigned char *pl)
{
    for (size_t j = 0; j < t->nc; j++)
        if (repeated(f, pl, t->nc, j, t->rep)) return 1;
    return 0;
}

/* Candidates beside angle x towards y, where repeated frequencies of x
 * have separated: TF_TRACK_BESIDE of the way, else ten and a hundred
 * times that. */
static tf_status solve_beside(tf_track *t, double x, double y, cand *c, tf_diag *d)
{
    tf_status st = TF_OK;
    double frac = TF_TRACK_BESIDE;
    for (int i = 0; i < 3 && st == TF_OK; i++, frac *= 10) {
        st = solve_at(t, x + frac * (y - x), c, d);
        if (st == TF_OK && !any_repeated(t, c->f, c->pl)) break;
    }
    return st;
}

/* ---- solves between the rows ---------------------------------------------------- */

/* Both planes' candidates at t->cfg into c: the lowest nc of the planes
 * selected, merged (an in-plane one first where equal), with their shapes
 * and planes (the in-plane shapes computed into c->S, then moved back to
 * their merged places, each at or after its rank).  With a preload (a
 * speed, gravity, loads) the out-of-plane solve carries the one of t->cfg
 * at the solver's speed, from the in-plane static solution, as a sweep's. */
static tf_status solve_planes(tf_track *t, cand *c, size_t *n, tf_diag *d)
{
    size_t nin = 0, nout = 0, nz = 0, per = t->per;
    double rpm = tf_solver_speed(t->sol);
    tf_status st = TF_OK;
    if (t->planes & TF_SWEEP_IN) st = tf_solver_run(t->sol, t->cfg, NULL, 0, c->fin, t->nc, &nin, &nz, d);
    if (st == TF_OK && (rpm > 0 || tf_speed_has_static(t->m))) {
        st = tf_solver_preload(t->sol, t->cfg, t->npl, d);
        if (st == TF_OK) st = tf_oop_set_preload(t->oop, t->npl, rpm, d);
    } else if (st == TF_OK) {
        st = tf_oop_set_preload(t->oop, NULL, rpm, d);
    }
    if (st == TF_OK) st = tf_oop_run(t->oop, t->cfg, t->nc, 0, t->tol, NULL, 0, c->fout,
                                     t->nc, &nout, &nz, d);
    size_t a = 0, b = 0, k = 0, used = 0;
    for (; st == TF_OK && k < t->nc && (a < nin || b < nout); k++) {
        int in = b >= nout || (a < nin && c->fin[a] <= c->fout[b]);
        c->f[k] = in ? c->fin[a++] : c->fout[b++];
        c->pl[k] = (unsigned char)!in;
    }
    *n = k;
    used = a;
    if (st == TF_OK && used > 0) st = tf_solver_shapes(t->sol, t->cfg, TF_TRACK_POINTS, c->S, d);
    for (size_t q = k, r = used; st == TF_OK && q-- > 0;)
        if (!c->pl[q] && --r != q) memcpy(c->S + q * per, c->S + r * per, per * sizeof *c->S);
    for (size_t q = 0, r = 0; st == TF_OK && q < k; q++)
        if (c->pl[q]) st = tf_oop_shape(t->oop, t->cfg, c->fout[r++], TF_TRACK_POINTS, c->S + q * per, d);
    return st;
}

/* Candidates at crank angle a (deg) on the tracker's own solver. */
static tf_status solve_at(tf_track *t, double a, cand *c, tf_diag *d)
{
    size_t n = 0, nz = 0;
    tf_status st = tf_kin_at(t->kin, (long double)a, t->cfg, d);
    if (st == TF_OK && t->oop) st = solve_planes(t, c, &n, d);
    else if (st == TF_OK) st = tf_solver_run(t->sol, t->cfg, NULL, 0, c->f, t->nc, &n, &nz, d);
    if (st == TF_OK && n < t->nc)
        st = tf_diag_set(d, TF_ERR_NUMERIC, 0, "track: %zu frequencies at %.10g deg, %zu needed", n, a, t->nc);
    if (st == TF_OK && !t->oop) st = tf_solver_shapes(t->sol, t->cfg, TF_TRACK_POINTS, c->S, d);
    t->ev.nsolve++;
    return st;
}

/* The columns matched to candidates beside (fs) get the values of fb: by
 * index, except within each run of values of fb that lie within
 * TRACK_REMAP of their neighbours, which go to the columns whose values
 * beside are nearest (nearest pair first). */
static void remap(tf_track *t, const double *fs, const double *fb)
{
    size_t nt = t->nt, nc = t->nc, *orig = t->p; /* the candidates beside; SIZE_MAX: placed */
    unsigned char *taken = t->used;
    memcpy(orig, t->asg, nt * sizeof *orig);
    memset(taken, 0, nc);
    for (size_t lo = 0; lo < nc;) {
        size_t hi = lo;
        while (hi + 1 < nc && fb[hi + 1] - fb[hi] <= TRACK_REMAP * fb[hi + 1]) hi++;
        for (int more = hi > lo; more;) {
            size_t bc = nt, bj = lo;
            double best = HUGE_VAL;
            for (size_t c = 0; c < nt; c++) {
                if (orig[c] == SIZE_MAX || orig[c] < lo || orig[c] > hi) continue;
                for (size_t i = lo; i <= hi; i++) {
                    double e = fabs(fs[orig[c]] - fb[i]);
                    if (!taken[i] && e < best) best = e, bc = c, bj = i;
                }
            }
            more = bc < nt;
            if (more) {
                taken[bj] = 1;
                t->asg[bc] = bj;
                orig[bc] = SIZE_MAX;
            }
        }
        lo = hi + 1;
    }
}

/* Follow the columns from their references (at angle a) to angle b, whose
 * candidates are cb; depth: halvings left.  On return t->asg maps the
 * columns to cb's candidates and the references are their shapes at b. */
static tf_status follow(tf_track *t, double a, double b, const double *fb, const unsigned char *plb,
                        const tf_shape_point *Sb, size_t depth, tf_diag *d)
{
    const double *f = fb;
    const unsigned char *pl = plb;
    const tf_shape_point *S = Sb;
    tf_status st = TF_OK;
    if (any_repeated(t, fb, plb)) { /* the shapes beside b, where they separate */
        cand *cs = &t->beside[depth];
        st = solve_beside(t, b, a, cs, d);
        if (st != TF_OK) return st;
        f = cs->f;
        pl = cs->pl;
        S = cs->S;
    }
    double worst = match(t, S);
    if (depth == TF_TRACK_BISECT && worst < TF_TRACK_MAC_MIN) veers(t, f, 1);
    if (worst < TF_TRACK_MAC_MIN && depth > 0) {
        double mid = 0.5 * (a + b);
        cand *cm = &t->mid[depth];
        st = solve_at(t, mid, cm, d);
        if (st == TF_OK) st = follow(t, a, mid, cm->f, cm->pl, cm->S, depth - 1, d);
        if (st == TF_OK) st = follow(t, mid, b, fb, plb, Sb, depth - 1, d);
        return st;
    }
    if (worst < t->ev.mac_min) t->ev.mac_min = worst;
    veers(t, f, 0);
    for (size_t k = 0; k < t->nt; k++) {
        size_t j = t->asg[k];
        if (t->mac[k * t->nc + j] < TF_TRACK_MAC_MIN && t->ev.nlost++ == 0) {
            t->ev.lost = k;
            t->ev.lost_mac = t->mac[k * t->nc + j];
        }
        if (!repeated(f, pl, t->nc, j, t->rep)) /* else: persistent, keep the reference */
            memcpy(t->ref + k * t->per, S + j * t->per, t->per * sizeof *t->ref);
    }
    if (f != fb) remap(t, f, fb);
    return TF_OK;
}

/* Crossings (track.h): pairs whose strict order (values apart by more
 * than t->rep relative) is the reverse of the last strict one. */
static void crossings(tf_track *t, const double *f, double ang)
{
    size_t nt = t->nt;
    for (size_t j = 0; j < nt; j++)
        for (size_t k = j + 1; k < nt; k++) {
            double gap = f[j] - f[k];
            signed char sg = fabs(gap) <= t->rep * fmax(f[j], f[k]) ? 0 : gap < 0 ? -1 : 1;
            if (sg == 0) continue;
            size_t i = j * nt + k;
            if (t->ord[i] != 0 && sg != t->ord[i] && t->ev.ncross == 0) t->ev.cross_from = t->ord_ang[i];
            if (t->ord[i] != 0 && sg != t->ord[i]) note_pair(&t->ev.ncross, t->ev.cross, j, k);
            t->ord[i] = sg;
            t->ord_ang[i] = ang;
        }
}

tf_status tf_track_row(tf_track *t, const tf_sweep_row *r, double *out_hz, tf_track_event *ev, tf_diag *d)
{
    memset(&t->ev, 0, sizeof t->ev);
    t->ev.mac_min = 1.0;
    if (r->n < t->nc || !r->shapes)
        return tf_diag_set(d, TF_ERR_NUMERIC, 0, "track: %zu frequencies at %.10g deg, %zu needed", r->n,
                           r->angle_deg, t->nc);
    tf_status st = TF_OK;
    if (t->rows == 0) {
        for (size_t k = 0; k < t->nt; k++) t->asg[k] = k;
        memcpy(t->ref, r->shapes, t->nt * t->per * sizeof *t->ref);
        t->first_repeated = any_repeated(t, r->freq_hz, r->out);
    } else {
        if (t->first_repeated) { /* the first row's references, beside it towards this one */
            cand *c0 = &t->beside[TF_TRACK_BISECT];
            st = solve_beside(t, t->prev_ang, r->angle_deg, c0, d);
            if (st == TF_OK) memcpy(t->ref, c0->S, t->nt * t->per * sizeof *t->ref);
            t->first_repeated = 0;
        }
        if (st == TF_OK) st = follow(t, t->prev_ang, r->angle_deg, r->freq_hz, r->out, r->shapes, TF_TRACK_BISECT, d);
        if (st != TF_OK) return st;
    }
    for (size_t k = 0; k < t->nt; k++) out_hz[k] = r->freq_hz[t->asg[k]];
    crossings(t, out_hz, r->angle_deg);
    memcpy(t->prevf, out_hz, t->nt * sizeof *out_hz);
    t->prev_ang = r->angle_deg;
    t->rows++;
    *ev = t->ev;
    return TF_OK;
}
