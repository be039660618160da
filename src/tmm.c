/* tmfreq: transfer matrix engine in Riccati / impedance form (see tmm.h). */
#include "tmfreq/tmm.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tmfreq/beam.h"
#include "tmfreq/eig.h"

/* Segment sizing: beta*h and k*h at the planned maximum frequency stay below
 * this (DESIGN.md: "beta*h below about 2"); clamped-clamped frequencies of a
 * segment start at beta*h = 4.730 (bending) and k*h = pi (axial). */
#define TF_TMM_SEG_LAMBDA 2.0
#define TF_TMM_MAX_DOUBLINGS 40

typedef struct {
    tf_beam b;          /* scaled properties                                  */
    double L;           /* scaled length                                      */
    double c, s;        /* direction cosines of the link in this configuration */
    long idx[6];        /* dof of (A: t0, t1, rot; B: t0, t1, rot), -1 = none  */
    double C[2][6];     /* end translation maps: global (ux, uy) of end e = C[e] applied to its dofs t0,t1 (2x2 row-major in C[e][0..3]) */
    unsigned k;         /* 2^k segments under the plan                        */
} tmm_link;

struct tf_tmm {
    const tf_model *m;
    size_t nlink, ndof, ntrans;
    tmm_link *lk;
    long *jdof;         /* njoint: first translation dof, -1 if none          */
    int *jslider;       /* njoint                                             */
    double *jmass, *jkx, *jky, *jkxy; /* per joint translation terms (scaled), slider-projected in jkx */
    double *rinertia, *rkt;           /* per rotation entry (scaled)           */
    double L0, F0, M0, t0;            /* scales: m, N, kg, s                    */
    double plan_max;                  /* scaled omega                           */
    double *K; int *ipiv; double *work; size_t lwork;
};

static tf_beam beam_of(const tf_model *m, size_t l)
{
    const tf_material *mt = &m->mat[m->link[l].mat];
    const tf_section *sc = &m->sec[m->link[l].sec];
    tf_beam b;
    b.EA = mt->E * sc->A;
    b.EI = mt->E * sc->I;
    b.mu = mt->rho * sc->A;
    b.kGA = mt->has_G ? (sc->has_k ? sc->k : 5.0 / 6.0) * mt->G * sc->A : 0.0;
    b.rhoI = mt->has_G ? mt->rho * sc->I : 0.0;
    return b;
}

void tf_tmm_free(tf_tmm *w)
{
    if (!w) return;
    free(w->lk); free(w->jdof); free(w->jslider);
    free(w->jmass); free(w->jkx); free(w->jky); free(w->jkxy);
    free(w->rinertia); free(w->rkt);
    free(w->K); free(w->ipiv); free(w->work);
    free(w);
}

tf_tmm *tf_tmm_alloc(const tf_model *m)
{
    if (!m || m->nlink == 0) return NULL;
    tf_tmm *w = calloc(1, sizeof *w);
    if (!w) return NULL;
    w->m = m;
    w->nlink = m->nlink;
    size_t nj = m->njoint ? m->njoint : 1, nr = m->nrot ? m->nrot : 1;
    w->lk = calloc(m->nlink, sizeof *w->lk);
    w->jdof = malloc(nj * sizeof *w->jdof);
    w->jslider = calloc(nj, sizeof *w->jslider);
    w->jmass = calloc(nj, sizeof(double));
    w->jkx = calloc(nj, sizeof(double));
    w->jky = calloc(nj, sizeof(double));
    w->jkxy = calloc(nj, sizeof(double));
    w->rinertia = calloc(nr, sizeof(double));
    w->rkt = calloc(nr, sizeof(double));
    if (!w->lk || !w->jdof || !w->jslider || !w->jmass || !w->jkx || !w->jky || !w->jkxy ||
        !w->rinertia || !w->rkt)
        goto fail;

    /* scales */
    double L0 = 0, EI0 = 0, mu0 = 0;
    for (size_t l = 0; l < m->nlink; l++) {
        tf_beam b = beam_of(m, l);
        double L = tf_model_link_length(m, l);
        if (L > L0) L0 = L;
        if (b.EI > EI0) EI0 = b.EI;
        if (b.mu > mu0) mu0 = b.mu;
    }
    w->L0 = L0;
    w->F0 = EI0 / (L0 * L0);
    w->M0 = mu0 * L0;
    w->t0 = sqrt(w->M0 * L0 / w->F0);

    /* translation dofs */
    size_t nd = 0;
    for (size_t j = 0; j < m->njoint; j++) {
        const tf_joint *jt = &m->joint[j];
        w->jdof[j] = -1;
        if (!m->active[j] || jt->ground) continue;
        w->jdof[j] = (long)nd;
        w->jslider[j] = jt->slider;
        nd += jt->slider ? 1 : 2;
        double mass = jt->mass / w->M0;
        double kx = jt->has_spring ? jt->kx * L0 / w->F0 : 0.0;
        double ky = jt->has_spring ? jt->ky * L0 / w->F0 : 0.0;
        w->jmass[j] = mass;
        if (jt->slider) {
            double g = jt->guide_deg * (TF_PI / 180.0), cg = cos(g), sg = sin(g);
            w->jkx[j] = kx * cg * cg + ky * sg * sg;
        } else {
            w->jkx[j] = kx;
            w->jky[j] = ky;
        }
    }
    w->ntrans = nd;
    for (size_t r = 0; r < m->nrot; r++) {
        w->rinertia[r] = m->rot[r].inertia / (w->M0 * L0 * L0);
        w->rkt[r] = m->rot[r].kt / (w->F0 * L0);
    }
    w->ndof = nd + m->nrot;

    for (size_t l = 0; l < m->nlink; l++) {
        tmm_link *k = &w->lk[l];
        tf_beam b = beam_of(m, l);
        k->b.EA = b.EA / w->F0;
        k->b.EI = b.EI / (w->F0 * L0 * L0);
        k->b.mu = b.mu * L0 / w->M0;
        k->b.kGA = b.kGA / w->F0;
        k->b.rhoI = b.rhoI / (w->M0 * L0);
        k->L = tf_model_link_length(m, l) / L0;
        for (int e = 0; e < 2; e++) {
            size_t j = m->link[l].joint[e];
            long t = w->jdof[j];
            double *C = k->C[e];
            memset(C, 0, 6 * sizeof *C);
            k->idx[3 * e + 0] = -1;
            k->idx[3 * e + 1] = -1;
            if (t >= 0) {
                if (w->jslider[j]) {
                    double g = m->joint[j].guide_deg * (TF_PI / 180.0);
                    k->idx[3 * e + 0] = t;
                    C[0] = cos(g); /* ux = C[0] q0 */
                    C[2] = sin(g); /* uy = C[2] q0 */
                } else {
                    k->idx[3 * e + 0] = t;
                    k->idx[3 * e + 1] = t + 1;
                    C[0] = 1; C[3] = 1;
                }
            }
            size_t r = m->end_rot[2 * l + (size_t)e];
            k->idx[3 * e + 2] = r == TF_NONE ? -1 : (long)(nd + r);
        }
    }

    size_t n = w->ndof ? w->ndof : 1;
    w->K = malloc(n * n * sizeof *w->K);
    w->ipiv = malloc(n * sizeof *w->ipiv);
    w->lwork = tf_eig_ldlt_lwork(n);
    w->work = malloc(w->lwork * sizeof *w->work);
    if (!w->K || !w->ipiv || !w->work) goto fail;
    tf_tmm_plan(w, 0.0);
    return w;
fail:
    tf_tmm_free(w);
    return NULL;
}

void tf_tmm_set_config(tf_tmm *w, const tf_config *c)
{
    for (size_t l = 0; l < w->nlink; l++) {
        w->lk[l].c = cos(c->phi[l]);
        w->lk[l].s = sin(c->phi[l]);
    }
}

double tf_tmm_time_scale(const tf_tmm *w) { return w->t0; }
size_t tf_tmm_joint_dofs(const tf_tmm *w) { return w->ndof; }
double tf_tmm_plan_max(const tf_tmm *w) { return w->plan_max / w->t0; }

size_t tf_tmm_total_dofs(const tf_tmm *w)
{
    size_t n = w->ndof;
    for (size_t l = 0; l < w->nlink; l++)
        n += 3 * (((size_t)1 << w->lk[l].k) - 1);
    return n;
}

/* Largest wave number of a (scaled) beam at scaled omega. */
static double wave_number(const tf_beam *b, double om)
{
    double kmax = tf_beam_beta(b, om);
    double ka = tf_beam_kaxial(b, om);
    if (ka > kmax) kmax = ka;
    if (b->kGA > 0) {
        double ks = om * sqrt(b->mu / b->kGA);
        if (ks > kmax) kmax = ks;
    }
    if (b->rhoI > 0) {
        double kr = om * sqrt(b->rhoI / b->EI);
        if (kr > kmax) kmax = kr;
    }
    return kmax;
}

void tf_tmm_plan(tf_tmm *w, double omega_max)
{
    double om = omega_max * w->t0;
    w->plan_max = om;
    for (size_t l = 0; l < w->nlink; l++) {
        tmm_link *k = &w->lk[l];
        double lam = wave_number(&k->b, om) * k->L;
        unsigned d = 0;
        while (lam > TF_TMM_SEG_LAMBDA && d < TF_TMM_MAX_DOUBLINGS) {
            lam *= 0.5;
            d++;
        }
        k->k = d;
    }
}

/* ---- small dense helpers (2x2, row-major [a b; c d]) ---------------------- */
typedef struct { double a, b, c, d; } m2;

static m2 m2mul(m2 x, m2 y)
{
    m2 r = { x.a * y.a + x.b * y.c, x.a * y.b + x.b * y.d,
             x.c * y.a + x.d * y.c, x.c * y.b + x.d * y.d };
    return r;
}
static m2 m2t(m2 x) { m2 r = { x.a, x.c, x.b, x.d }; return r; }
static double m2det(m2 x) { return x.a * x.d - x.b * x.c; }
static m2 m2inv(m2 x, double det)
{
    m2 r = { x.d / det, -x.b / det, -x.c / det, x.a / det };
    return r;
}
static m2 m2sym(m2 x) { double o = 0.5 * (x.b + x.c); m2 r = { x.a, o, o, x.d }; return r; }
static m2 m2sub(m2 x, m2 y) { m2 r = { x.a - y.a, x.b - y.b, x.c - y.c, x.d - y.d }; return r; }
static m2 m2add(m2 x, m2 y) { m2 r = { x.a + y.a, x.b + y.b, x.c + y.c, x.d + y.d }; return r; }
static m2 m2neg(m2 x) { m2 r = { -x.a, -x.b, -x.c, -x.d }; return r; }

/* Inertia of a symmetric 2x2 with determinant det. */
static size_t m2neg_count(m2 x, double det)
{
    if (det < 0) return 1;
    if (det > 0) return (x.a + x.d) < 0 ? 2 : 0;
    return (x.a + x.d) < 0 ? 1 : 0;
}

/* Link impedance at scaled omega: axial (xa, ya, za) and bending (X, Y, Z)
 * blocks of K = [[X, Y], [Y^T, Z]] over dofs (A | B); accumulates the count
 * and determinant of the eliminated sections.  Returns 0 if a block was
 * exactly singular. */
static int link_impedance(const tmm_link *k, double om, double *xa, double *ya, double *za,
                          m2 *X, m2 *Y, m2 *Z, size_t *count, int *sign, double *logabs)
{
    double h = k->L / (double)((size_t)1 << k->k);
    double F[36];
    tf_beam_field(&k->b, om, h, F);
#define FE(i, j) F[(i) + 6 * (j)]
    /* axial: d = u (0), f = N (3) */
    double fdf = FE(0, 3);
    if (fdf == 0) return 0;
    double ax = FE(0, 0) / fdf, ay = -1.0 / fdf, az = FE(3, 3) / fdf;
    /* bending: d = (w, psi) (1, 2), f = (T, M) (4, 5) */
    m2 Tdd = { FE(1, 1), FE(1, 2), FE(2, 1), FE(2, 2) };
    m2 Tdf = { FE(1, 4), FE(1, 5), FE(2, 4), FE(2, 5) };
    m2 Tff = { FE(4, 4), FE(4, 5), FE(5, 4), FE(5, 5) };
#undef FE
    double dt = m2det(Tdf);
    if (dt == 0) return 0;
    m2 Ti = m2inv(Tdf, dt);
    m2 bx = m2sym(m2mul(Ti, Tdd)), by = m2neg(Ti), bz = m2sym(m2mul(Tff, Ti));

    size_t cnt = 0;
    int sg = 1;
    double lg = 0;
    for (unsigned i = 0; i < k->k; i++) {
        /* join two equal halves: eliminate the middle section */
        double p = az + ax;
        if (p == 0) return 0;
        double nax = ax - ay * ay / p, nay = -ay * ay / p, naz = az - ay * ay / p;
        size_t c2 = 2 * cnt + (p < 0);
        double lg2 = 2 * lg + log(fabs(p));
        int sg2 = (p < 0) ? -1 : 1;

        m2 P = m2add(bz, bx);
        double dp = m2det(P);
        if (dp == 0) return 0;
        m2 Pi = m2inv(P, dp);
        m2 YPi = m2mul(by, Pi);
        m2 nX = m2sym(m2sub(bx, m2mul(YPi, m2t(by))));
        m2 nY = m2neg(m2mul(YPi, by));
        m2 nZ = m2sym(m2sub(bz, m2mul(m2mul(m2t(by), Pi), by)));
        c2 += m2neg_count(P, dp);
        lg2 += log(fabs(dp));
        if (dp < 0) sg2 = -sg2;

        ax = nax; ay = nay; az = naz;
        bx = nX; by = nY; bz = nZ;
        cnt = c2; lg = lg2; sg = sg2;
    }
    *xa = ax; *ya = ay; *za = az;
    *X = bx; *Y = by; *Z = bz;
    *count += cnt;
    *sign *= sg;
    *logabs += lg;
    return 1;
}

tf_status tf_tmm_eval(tf_tmm *w, double omega, size_t *count, int *sign, double *logabs)
{
    double om = omega * w->t0;
    if (!(om >= 0) || om > w->plan_max * (1 + 1e-12))
        return TF_ERR_INTERNAL;
    size_t n = w->ndof, cnt = 0;
    int sg = 1;
    double lg = 0;
    double om2 = om * om;
    double *K = w->K;
    if (n) memset(K, 0, n * n * sizeof *K);

    for (size_t l = 0; l < w->nlink; l++) {
        const tmm_link *k = &w->lk[l];
        double xa, ya, za;
        m2 X, Y, Z;
        if (!link_impedance(k, om, &xa, &ya, &za, &X, &Y, &Z, &cnt, &sg, &lg)) {
            sg = 0;
            continue;
        }
        /* local 6x6 over (uA, wA, psiA, uB, wB, psiB) */
        double Kl[6][6] = { { 0 } };
        Kl[0][0] = xa; Kl[0][3] = ya; Kl[3][0] = ya; Kl[3][3] = za;
        static const int bi[4] = { 1, 2, 4, 5 };
        double Bm[4][4] = { { X.a, X.b, Y.a, Y.b }, { X.c, X.d, Y.c, Y.d },
                            { Y.a, Y.c, Z.a, Z.b }, { Y.b, Y.d, Z.c, Z.d } };
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) Kl[bi[i]][bi[j]] = Bm[i][j];
        /* B: local d = B q, q = (A: t0, t1, rot; B: t0, t1, rot) */
        double B[6][6] = { { 0 } };
        for (int e = 0; e < 2; e++) {
            const double *C = k->C[e];
            int o = 3 * e;
            /* u = c ux + s uy ; w = -s ux + c uy ; (ux, uy) = [C0 C1; C2 C3] (t0, t1) */
            B[o + 0][o + 0] = k->c * C[0] + k->s * C[2];
            B[o + 0][o + 1] = k->c * C[1] + k->s * C[3];
            B[o + 1][o + 0] = -k->s * C[0] + k->c * C[2];
            B[o + 1][o + 1] = -k->s * C[1] + k->c * C[3];
            B[o + 2][o + 2] = 1.0;
        }
        double KB[6][6];
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) {
                double sacc = 0;
                for (int p = 0; p < 6; p++) sacc += Kl[i][p] * B[p][j];
                KB[i][j] = sacc;
            }
        for (int i = 0; i < 6; i++) {
            long gi = k->idx[i];
            if (gi < 0) continue;
            for (int j = 0; j < 6; j++) {
                long gj = k->idx[j];
                if (gj < 0) continue;
                double sacc = 0;
                for (int p = 0; p < 6; p++) sacc += B[p][i] * KB[p][j];
                K[(size_t)gi + (size_t)gj * n] += sacc;
            }
        }
    }
    /* point matrices */
    const tf_model *m = w->m;
    for (size_t j = 0; j < m->njoint; j++) {
        long t = w->jdof[j];
        if (t < 0) continue;
        size_t a = (size_t)t;
        K[a + a * n] += w->jkx[j] - om2 * w->jmass[j];
        if (!w->jslider[j])
            K[(a + 1) + (a + 1) * n] += w->jky[j] - om2 * w->jmass[j];
    }
    for (size_t r = 0; r < m->nrot; r++) {
        size_t a = w->ntrans + r;
        K[a + a * n] += w->rkt[r] - om2 * w->rinertia[r];
    }
    if (n) {
        size_t nn;
        int s2;
        double l2;
        tf_status st = tf_eig_ldlt_inertia(n, K, n, w->ipiv, w->work, w->lwork, &nn, &s2, &l2);
        if (st != TF_OK) return st;
        cnt += nn;
        sg *= s2;
        lg += l2;
    }
    if (count) *count = cnt;
    if (sign) *sign = sg;
    if (logabs) *logabs = lg;
    return TF_OK;
}
