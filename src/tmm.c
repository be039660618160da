/* tmfreq: transfer matrix engine, multiple shooting in impedance form (see tmm.h). */
#include "tmm.h"
#include "const.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "beam.h"
#include "linalg.h"
#include "dofmap.h"
#include "sparse.h"
#include "tmfreq/limits.h"

/* Segment sizing at the planned maximum frequency.  A segment's first
 * clamped-clamped frequency is at beta*h = 4.730 (bending) and k*h = pi
 * (axial; also the scale of the Timoshenko shear and rotary waves); we stay
 * below both with a margin.  A plain transfer product over beta*h loses about
 * 0.43*beta*h digits (docs/method.md): beta*h <= 4 costs under two digits, and
 * measured on a cantilever's first 30 modes (docs/stability.md) the roots
 * stay within 5e-15 for limits from 1 to 4, while fewer segments make every
 * evaluation cheaper.  The count adds the segments' own clamped-clamped
 * counts anyway (tf_beam_cc_count), so it stays exact whatever the sizing. */
#define TF_TMM_SEG_BENDING 4.0
#define TF_TMM_SEG_WAVE 2.5
#define TF_TMM_MAX_SEGMENTS 100000

/* The per-link steps of the assembly (and their helpers) are inlined into
 * it, so that the frequency evaluations (tr = NULL) carry no trace code and
 * no calls. */
#if defined(__GNUC__)
#define TMM_INLINE static inline __attribute__((always_inline))
#else
#define TMM_INLINE static inline
#endif

/* a * b * size bytes, NULL when that overflows a size_t (or on failure). */
static void *realloc_array(void *p, size_t a, size_t b, size_t size)
{
    if (b && a > SIZE_MAX / b) return NULL;
    if (size && a * b > SIZE_MAX / size) return NULL;
    size_t bytes = a * b * size;
    return realloc(p, bytes > 0 ? bytes : 1);
}
static void *alloc_array(size_t a, size_t b, size_t size) { return realloc_array(NULL, a, b, size); }

/* Local displacement map of one segment end: local d = B q over unknowns idx. */
typedef struct { long idx[3]; double B[3][3]; } endmap;

typedef struct {
    tf_beam b;          /* scaled properties                                  */
    double L;           /* scaled length                                      */
    double c, s;        /* direction cosines of the link in this configuration */
    double ax;          /* out of plane: the factor turning the axial impedance
                           of b into the torsional one (tf_model_beam_oop); 1 in plane */
    int oop;            /* the link of an out-of-plane workspace               */
    long idx[6];        /* dof of (A: t0, t1, rot; B: t0, t1, rot), -1 = none  */
    double C[2][6];     /* end translation maps: global (ux, uy) of end e = C[e] applied to its dofs t0,t1 (2x2 row-major in C[e][0..3]) */
    size_t nseg;        /* segments under the plan                            */
    size_t nnext;       /* tf_tmm_plan: segments of the plan being made       */
    size_t base;        /* first interior-node unknown (3 per interior node)  */
    double pre[3];      /* axial preload N0(x) = pre[0] + pre[1] x + pre[2] x^2,
                           scaled, x from end A (tf_tmm_set_preload)          */
    int haspre;         /* pre is not zero                                     */
    int pseg;           /* under the plan in force its segments carry pre:
                           their polynomials and impedances from w->segN,
                           w->segS at soff (one per segment)                  */
    size_t soff;
    double msc, mlsc;   /* the mixed form: the link's bending scale (mix_scale)
                           and 2 log of it (set at the allocation)          */
    long sup;           /* a link of a run: its run link lk[sup] and its place
                           rk in w->rlink; else -1                            */
    size_t rk;
    size_t rfirst, rcount; /* a run link: its links at w->rlink[rfirst ..]     */
} tmm_link;

/* Below this many unknowns of the condensed joint system the dense
 * factorisation is used (tf_tmm_set_factor AUTO), and below
 * TF_TMM_DENSE_BASIS while the stiff/soft basis T is not the identity (its
 * translation block is dense then): measured crossovers,
 * docs/performance.md. */
#define TF_TMM_SPARSE_MIN 100
#define TF_TMM_DENSE_BASIS 400

struct tf_tmm {
    const tf_model *m;
    int plane;          /* 0: in plane; 1: out of plane (tf_tmm_alloc_oop)   */
    tf_dofmap *omap;    /* out of plane: its map (owned); NULL in plane      */
    const tf_rot *rot;  /* the rotation-role entries of the map: the model's
                           rotation entries, or out of plane its w unknowns  */
    size_t nrot;
    size_t nlink, ndof, ntrans;
    tmm_link *lk;
    const tf_dofmap *map; /* the joint unknowns (the model's)                 */
    double *jmass;      /* ntrans: lumped mass on each translation unknown (scaled) */
    double *jk;         /* ntrans: spring to ground on each translation unknown (scaled,
                           map->kt; out of plane map->ktu) */
    double *rinertia, *rkt;           /* per rotation entry (scaled)           */
    double L0, F0, M0, t0;            /* scales: m, N, kg, s                    */
    double plan_max;                  /* scaled omega                           */
    tf_tmm_refusal over;              /* the last plan refused by its size      */
    size_t ntot, cap;                 /* unknowns under the plan, room for      */
    double *K; int *ipiv; double *work; size_t lwork;
    /* tf_tmm_mode: the mode (every unknown of the uncondensed system), the
     * condensed null vector, and the trace of the condensation (tmm_trace) */
    double *mode, *cmode, *kpre, *ktrace; size_t modecap; double mode_om, mode_plan;
    /* condensation (tf_tmm_eval): per link its condensed impedance, whether
     * it was condensed and which end rotations were eliminated; the unknown
     * of each rotation entry and the first interior unknown of each link */
    double (*klink)[6][6];
    int *lcond, (*lpsi)[2];
    long *rotslot;
    size_t *lbase;
    int *rotpin;        /* rotation entry is free: one end, no inertia, no spring (a
                           pin; also a zero-stiffness drive without flywheel, or a
                           lone fixed end at a free joint) */
    endmap (*emap)[2];  /* per link, its two end maps in the current configuration */
    /* stiff/soft basis of the joint translations (translation_basis, at
     * tf_tmm_set_config and when the plan moves far): T orthogonal (ntk^2,
     * column-major), the right singular vectors of the weighted constraint
     * rows; H row l = T^T g_l (g_l . q = the elongation of link l);
     * KsT, MT = T^T diag(springs) T, T^T diag(masses) T; tident: T is the
     * identity (no translation unknowns, or a spread below TF_TMM_SPREAD) */
    double *T, *H, *KsT, *MT, *tvec;
    int tident;
    int tforce;         /* tf_tmm_static: the basis T whatever the spread      */
    double *Tk, *Hk, *KsTk, *MTk; /* tf_tmm_static: the default basis kept while
                                     the forced one is in use                  */
    double *Tsv;        /* the right singular vectors of the last SVD when T was
                           set to the identity instead (tsv_ok)                */
    int tsv_ok;
    int sv_ok;          /* this configuration's last SVD: squared singular values */
    double sv_lmin, sv_lmax, sv_om; /* extremes, the plan_max of its rows      */
    double *svA;        /* basis workspace: (2 nlink + ntrans) x ntrans rows     */
    size_t svld;
    double basis_om;    /* the plan_max T was made for (mass weights)            */
    int has_mass;       /* some joint has a lumped mass: T depends on the plan   */
    int basis_stale;    /* has_mass and a new configuration: T is made at the
                           next tf_tmm_plan, so that it does not depend on the
                           plan of an earlier configuration (a sweep's output
                           must not depend on which angles a thread did before) */
    double *lke;        /* per condensed link: its elongation stiffness (tf_tmm_eval) */
    /* the mixed form of the elongations (instead of the basis T, for
     * joint systems too big for a dense one; add_points_mixed): mixed says it is
     * in force (T is then the identity and never made: T, H, KsT, MT and
     * their copies are not allocated while tbasis is 0); per link the
     * unknown of its axial force (lmix, -1: none) in this evaluation's
     * system; the number of those whose diagonal is negative (mixneg) and
     * the log of |their diagonal product| (mixlog): the determinant and
     * count of the block of the force unknowns, taken out in factor() */
    int mixed, tbasis;
    long *lmix;
    size_t mixneg;
    double mixlog;
    /* tf_tmm_static: per link its fixed-end forces (6, local, scaled), the
     * right-hand side / solution of the joint system (ndof), every joint
     * unknown (ndof), the moment on each rotation entry (nrot, scaled) */
    double *sfix, *srhs, *sx, *srot;
    /* preload (tf_tmm_set_preload): some link has one (pre_on), and per
     * preloaded segment of the plan in force its polynomial about its own
     * start (segN, scaled) and its impedance at the last assembly (segS);
     * room for segcap segments */
    int pre_on;
    double (*segN)[3];
    double (*segS)[6][6];
    size_t segcap;
    /* work of the dense factorisations since the allocation (n^3 / 3
     * floating-point operations each) and its limit (tf_tmm_set_work_limit) */
    double flops, flops_max;
    /* runs (find_runs): maximal sequences of links through joints that only
     * continue a straight uniform beam (tf_dofmap_run_joint; out of plane
     * tf_dofmap_run_joint_oop).  Run s is
     * the link lk[nlink + s], of the summed length, between the run's end
     * joints, its interior joints not in the joint system: rlink (nlink)
     * the links of every run in order, rrev whether each runs from its end
     * B, rpos the scaled arc length of its start along the run; runs in
     * force under the plan (ron: no preload, not a static solve (norun));
     * tcomp (ntrans) the place of each translation unknown in
     * the joint system and in the basis (-1: interior to a run in force),
     * ntk of them (T, KsT, MT are ntk x ntk, H rows ntk long) */
    size_t nsup;
    size_t *rlink;
    unsigned char *rrev;
    double *rpos;
    int ron, norun;
    int has_config;     /* tf_tmm_set_config was called (the basis is its own) */
    long *tcomp;
    size_t ntk;
    size_t *spx, *spn;  /* to_basis: positions of the nonzero entries       */
    /* the sparse joint system (sparse.h): the factorisation asked
     * (tf_tmm_set_factor); the plan in force has room for a dense system
     * of dcap unknowns (w->K) and, when sp_on, for the sparse one: spcap
     * lower-triangle triplets (spi, spj, spv), and while T is not the
     * identity its translation block sptt (ntrans^2), its (other,
     * translation) entries (spxo, spxp, spxv, spxn of them) gathered into
     * rows sprow (spxcap rows of ntrans) at spslot (per unknown, -1: none);
     * sp_last: the last factorisation was the sparse one; sp_flops: its
     * operations (MUMPS's count) */
    int fmode, sp_on, sp_last;
    tf_sp *sp;
    size_t spcap, spxcap, sptot, spnnz, spttn, spxn;
    int *spi, *spj, *spxo, *spxp;
    double *spv, *spxv, *sptt, *sprow;
    long *spslot;
    double sp_flops;
};

/* Links the assembly goes over: the model's, and with runs in force the run
 * links; lskip: a model link assembled as part of its run. */
static size_t lcount(const tf_tmm *w) { return w->ron ? w->nlink + w->nsup : w->nlink; }
/* The most axial force unknowns of the mixed form (one per link). */
static size_t mix_max(const tf_tmm *w) { return w->mixed ? w->nlink + w->nsup : 0; }
static int lskip(const tf_tmm *w, size_t l) { return w->ron && l < w->nlink && w->lk[l].sup >= 0; }

void tf_tmm_free(tf_tmm *w)
{
    if (!w) return;
    free(w->lk);
    free(w->jmass); free(w->jk);
    free(w->rinertia); free(w->rkt);
    free(w->K); free(w->ipiv); free(w->work);
    free(w->mode); free(w->cmode); free(w->kpre); free(w->ktrace);
    free(w->T); free(w->H); free(w->KsT); free(w->MT); free(w->tvec);
    free(w->Tk); free(w->Hk); free(w->KsTk); free(w->MTk); free(w->Tsv);
    free(w->svA); free(w->lke);
    free(w->sfix); free(w->srhs); free(w->sx); free(w->srot);
    free(w->segN); free(w->segS);
    tf_dofmap_free(w->omap);
    free(w->rlink); free(w->rrev); free(w->rpos); free(w->tcomp); free(w->spx); free(w->spn); free(w->lmix);
    tf_sp_free(w->sp);
    free(w->spi); free(w->spj); free(w->spv); free(w->spxo); free(w->spxp); free(w->spxv);
    free(w->sptt); free(w->sprow); free(w->spslot);
    free(w->emap); free(w->klink); free(w->lcond); free(w->lpsi); free(w->rotslot); free(w->lbase); free(w->rotpin);
    free(w);
}

static void end_map_joint(const tmm_link *k, int e, endmap *em);
static void translation_basis(tf_tmm *w);
static void basis_identity(tf_tmm *w);
static tf_status plan_room(tf_tmm *w, size_t n, size_t links, int *sp);

/* The workspace's arrays, sized from the model (overflow-checked). */
static tf_status alloc_arrays(tf_tmm *w)
{
    const tf_model *m = w->m;
    size_t nl = m->nlink + m->nlink / 2, nr = w->nrot ? w->nrot : 1; /* links and run links */
    size_t nt = w->ntrans ? w->ntrans : 1;
    w->lk = calloc(nl, sizeof *w->lk);
    w->rlink = alloc_array(m->nlink, 1, sizeof *w->rlink);
    w->rrev = alloc_array(m->nlink, 1, sizeof *w->rrev);
    w->rpos = alloc_array(m->nlink, 1, sizeof *w->rpos);
    w->tcomp = alloc_array(nt, 1, sizeof *w->tcomp);
    w->spx = alloc_array(nt, 1, sizeof *w->spx); /* nt^2 with the basis (basis_arrays) */
    w->spn = alloc_array(nt + 1, 1, sizeof *w->spn);
    w->jmass = calloc(nt, sizeof(double));
    w->jk = calloc(nt, sizeof(double));
    w->rinertia = calloc(nr, sizeof(double));
    w->rkt = calloc(nr, sizeof(double));
    w->emap = alloc_array(nl, 1, sizeof *w->emap);
    w->klink = alloc_array(nl, 1, sizeof *w->klink);
    w->lcond = alloc_array(nl, 1, sizeof *w->lcond);
    w->lpsi = alloc_array(nl, 1, sizeof *w->lpsi);
    w->lbase = alloc_array(nl, 1, sizeof *w->lbase);
    w->rotslot = alloc_array(nr, 1, sizeof *w->rotslot);
    w->rotpin = calloc(nr, sizeof *w->rotpin);
    w->lke = calloc(nl, sizeof(double));
    w->lmix = alloc_array(nl, 1, sizeof *w->lmix);
    w->svld = 2 * nl + nt; /* nl and nt are counts of model objects: no overflow */
    w->kpre = alloc_array(nl, 36, sizeof(double));
    w->sfix = alloc_array(nl, 6, sizeof(double));
    w->srhs = alloc_array(w->ndof + nl + 1, 1, sizeof(double)); /* and the axial force unknowns */
    w->sx = alloc_array(w->ndof + 1, 1, sizeof(double));
    w->srot = alloc_array(nr, 1, sizeof(double));
    if (!w->lk || !w->jmass || !w->jk || !w->rinertia || !w->rkt || !w->emap || !w->klink ||
        !w->lcond || !w->lpsi || !w->lbase || !w->rotslot || !w->rotpin || !w->lke || !w->lmix || !w->kpre ||
        !w->sfix || !w->srhs || !w->sx || !w->srot || !w->rlink || !w->rrev || !w->rpos || !w->tcomp || !w->spx ||
        !w->spn)
        return TF_ERR_NOMEM;
    return TF_OK;
}

/* The stiff/soft basis's arrays (nt^2 and nlink nt doubles), once. */
static tf_status basis_arrays(tf_tmm *w)
{
    if (w->tbasis) return TF_OK;
    size_t nl = w->m->nlink + w->m->nlink / 2, nt = w->ntrans ? w->ntrans : 1;
    size_t *x = realloc_array(w->spx, nt, nt, sizeof *x);
    if (!x) return TF_ERR_NOMEM;
    w->spx = x;
    if (!w->T) w->T = alloc_array(nt, nt, sizeof(double));
    if (!w->H) w->H = alloc_array(nl, nt, sizeof(double));
    if (!w->KsT) w->KsT = alloc_array(nt, nt, sizeof(double));
    if (!w->MT) w->MT = alloc_array(nt, nt, sizeof(double));
    if (!w->Tk) w->Tk = alloc_array(nt, nt, sizeof(double));
    if (!w->Hk) w->Hk = alloc_array(nl, nt, sizeof(double));
    if (!w->KsTk) w->KsTk = alloc_array(nt, nt, sizeof(double));
    if (!w->MTk) w->MTk = alloc_array(nt, nt, sizeof(double));
    if (!w->Tsv) w->Tsv = alloc_array(nt, nt, sizeof(double));
    if (!w->tvec) w->tvec = alloc_array(nt + 1, nt, sizeof(double)); /* a vector, then an nt x nt block */
    if (!w->svA) w->svA = alloc_array(w->svld, nt, sizeof(double));
    if (!w->T || !w->H || !w->KsT || !w->MT || !w->Tk || !w->Hk || !w->KsTk || !w->MTk || !w->Tsv || !w->tvec ||
        !w->svA)
        return TF_ERR_NOMEM; /* what was allocated is kept (a retry allocates the rest), freed by tf_tmm_free */
    w->tbasis = 1;
    return TF_OK;
}

/* Reference scales: lengths by the longest link, forces by the largest
 * EI/L0^2, masses by the largest rho A L0. */
static void set_scales(tf_tmm *w)
{
    const tf_model *m = w->m;
    double L0 = 0, EI0 = 0, mu0 = 0;
    for (size_t l = 0; l < m->nlink; l++) {
        tf_beam b = tf_model_beam(m, l);
        double L = tf_model_link_length(m, l);
        if (L > L0) L0 = L;
        if (b.EI > EI0) EI0 = b.EI;
        if (b.mu > mu0) mu0 = b.mu;
    }
    w->L0 = L0;
    w->F0 = EI0 / (L0 * L0);
    w->M0 = mu0 * L0;
    w->t0 = sqrt(w->M0 * L0 / w->F0);
}

/* Point data, scaled: joint masses and springs on the translation
 * unknowns, rotary inertias and springs of the rotation entries, and which
 * rotation entries are free pins. */
static void set_points(tf_tmm *w)
{
    const tf_model *m = w->m;
    const tf_dofmap *map = w->map;
    for (size_t j = 0; j < m->njoint; j++) {
        if (map->tfirst[j] == TF_NONE) continue;
        for (size_t d = 0; d < map->tcount[j]; d++) {
            size_t t = map->tfirst[j] + d;
            w->jmass[t] = m->joint[j].mass / w->M0;
            w->jk[t] = map->kt[2 * j + d] * w->L0 / w->F0;
        }
        if (map->tcount[j] && m->joint[j].mass != 0) w->has_mass = 1;
    }
    /* out of plane: tilt springs to the frame on the rotation pairs */
    for (size_t t = 0; map->ktu && t < w->ntrans; t++) w->jk[t] = map->ktu[t] / (w->F0 * w->L0);
    /* out of plane the rotation-role unknowns are displacements w: their
     * "inertia" a joint mass, scaled as the translations' */
    double isc = w->plane ? w->M0 : w->M0 * w->L0 * w->L0;
    for (size_t r = 0; r < w->nrot; r++) {
        w->rinertia[r] = w->rot[r].inertia / isc;
        w->rkt[r] = w->rot[r].kt / (w->F0 * w->L0);
        w->rotpin[r] = w->rot[r].nends == 1 && w->rot[r].inertia == 0 && w->rot[r].kt == 0;
    }
}

/* Scaled beam properties, lengths and end unknowns of every link, laid
 * along +x until tf_tmm_set_config. */
static void set_links(tf_tmm *w)
{
    const tf_model *m = w->m;
    double L0 = w->L0;
    for (size_t l = 0; l < m->nlink; l++) {
        tmm_link *k = &w->lk[l];
        double ts = 1.0;
        tf_beam b = w->plane ? tf_model_beam_oop(m, l, &ts) : tf_model_beam(m, l);
        k->oop = w->plane;
        k->ax = w->plane ? ts / (L0 * L0) : 1.0; /* rho Ip / mu, scaled */
        k->b.EA = b.EA / w->F0;
        k->b.EI = b.EI / (w->F0 * L0 * L0);
        k->b.mu = b.mu * L0 / w->M0;
        k->b.kGA = b.kGA / w->F0;
        k->b.rhoI = b.rhoI / (w->M0 * L0);
        k->L = tf_model_link_length(m, l) / L0;
        for (int e = 0; e < 2; e++) {
            size_t idx[3];
            double *C = k->C[e];
            memset(C, 0, 6 * sizeof *C);
            tf_dofmap_end(w->map, m, l, e, idx, C);
            for (int i = 0; i < 3; i++) k->idx[3 * e + i] = idx[i] == TF_NONE ? -1 : (long)idx[i];
        }
        k->c = 1.0;
        k->s = 0.0;
        end_map_joint(k, 0, &w->emap[l][0]);
        end_map_joint(k, 1, &w->emap[l][1]);
    }
}

/* ---- runs: links that continue one straight uniform beam ------------------ *
 *
 * A link's end impedance (segment_impedance) has entries of O(EI/h^3), each
 * rounded on its own, so its rigid-body rows (a rigid translation or
 * rotation of the link costs only its inertia, O(mu omega^2 h)) are off by
 * about DBL_EPSILON EI/h^3: a spurious spring of that size at every joint.
 * A low mode of a long chain of short links moves each of them almost
 * rigidly while its own stiffness is of O(EI/L^3) per length L, so those
 * springs move omega^2 by about DBL_EPSILON (L/h)^4 relative, 16 times
 * per doubling of the links: measured on a 12 m cantilever cut into n
 * welded links, mode 1 off by 6.7e-10 at 64 links, 1.1e-8 at 128 and
 * 1.8e-7 at 200 (docs/performance.md), and the basis, the condensation's
 * growth test and the scaling do not change it.  Where the links are one
 * uniform beam (every joint between them a run joint, tf_dofmap_run_joint)
 * the beam is assembled as one member of their summed length, segmented at
 * the plan like any link (beta h <= 4), which keeps every mode to 1e-15
 * there.  Its interior joints leave the joint system: their rotation
 * entries and translation unknowns are not numbered (tcomp), and a mode
 * gives them the member's displacements (mode_run_joints).  Out of plane
 * the run joints are those that continue the beam out of the plane too
 * (tf_dofmap_run_joint_oop): the member is the links' out-of-plane beam,
 * its interior joints' rotation pairs and w leave the system.  The
 * static solve and a preloaded problem keep the links apart (each
 * carries its own loads or preload). */

/* The link at the other side of joint j from link l's end e when j is a
 * run joint of the plane (out of plane: tf_dofmap_run_joint_oop): *e2 its
 * end at j; -1 otherwise. */
static long run_next(const tf_model *m, int plane, size_t l, int e, int *e2)
{
    size_t j = m->link[l].joint[e];
    if (!(plane ? tf_dofmap_run_joint_oop(m, j) : tf_dofmap_run_joint(m, j))) return -1;
    const tf_endref *r = &m->topo->jend[m->topo->jend_start[j]];
    if (r->link == l) r++;
    *e2 = (int)r->end;
    return (long)r->link;
}

/* Run s from link l0 (not in a run yet), its start end e0: its links into
 * rlink (from *nr on), the run link lk[nlink + s] when there are two or
 * more.  Returns the links taken. */
static size_t take_run(tf_tmm *w, size_t l0, int e0, size_t *nr)
{
    const tf_model *m = w->m;
    size_t first = *nr, cnt = 0, l = l0;
    int s = e0, e2;
    double pos = 0;
    for (;;) {
        w->rlink[first + cnt] = l;
        w->rrev[first + cnt] = (unsigned char)s;
        w->rpos[first + cnt] = pos;
        w->lk[l].sup = (long)(w->nlink + w->nsup);
        w->lk[l].rk = first + cnt;
        pos += w->lk[l].L;
        cnt++;
        long nx = run_next(m, w->plane, l, 1 - s, &e2);
        if (nx < 0 || w->lk[nx].sup >= 0) break;
        l = (size_t)nx;
        s = e2;
    }
    if (cnt < 2) {
        w->lk[l0].sup = -1;
        return 0;
    }
    size_t last = w->rlink[first + cnt - 1];
    int fe = 1 - w->rrev[first + cnt - 1];
    tmm_link *k = &w->lk[w->nlink + w->nsup];
    memset(k, 0, sizeof *k);
    k->b = w->lk[l0].b;
    k->L = pos;
    k->ax = w->lk[l0].ax; /* out of plane the torsion factor, its links' */
    k->oop = w->lk[l0].oop;
    k->sup = -1;
    k->rfirst = first;
    k->rcount = cnt;
    for (int i = 0; i < 3; i++) {
        k->idx[i] = w->lk[l0].idx[3 * e0 + i];
        k->idx[3 + i] = w->lk[last].idx[3 * fe + i];
    }
    memcpy(k->C[0], w->lk[l0].C[e0], sizeof k->C[0]);
    memcpy(k->C[1], w->lk[last].C[fe], sizeof k->C[1]);
    k->nseg = k->nnext = 1;
    *nr += cnt;
    w->nsup++;
    return cnt;
}

/* The runs of the model: from every link that is not in one
 * yet and whose end is no run joint, walking through the run joints. */
static void find_runs(tf_tmm *w)
{
    const tf_model *m = w->m;
    size_t nr = 0;
    int e2;
    for (size_t l = 0; l < w->nlink; l++) w->lk[l].sup = -1;
    for (size_t l = 0; l < w->nlink; l++)
        for (int e = 0; e < 2 && w->lk[l].sup < 0; e++)
            if (run_next(m, w->plane, l, e, &e2) < 0 && run_next(m, w->plane, l, 1 - e, &e2) >= 0)
                take_run(w, l, e, &nr);
}

/* The run links' directions in the configuration of their first links. */
static void run_directions(tf_tmm *w)
{
    for (size_t s = 0; s < w->nsup; s++) {
        tmm_link *k = &w->lk[w->nlink + s];
        const tmm_link *f = &w->lk[w->rlink[k->rfirst]];
        double sg = w->rrev[k->rfirst] ? -1.0 : 1.0;
        k->c = sg * f->c;
        k->s = sg * f->s;
        end_map_joint(k, 0, &w->emap[w->nlink + s][0]);
        end_map_joint(k, 1, &w->emap[w->nlink + s][1]);
    }
}

/* The mixed form (docs/method.md, "Stiff links in big structures"): a
 * link's elongation stiffness ke enters the joint system not as ke g g^T
 * (g . q its elongation) but through an unknown p of its own, the axial
 * force over the link's bending scale s (mix_scale; out of plane the twist
 * and the torque in their places), with the rows
 *     [ ...   s g ] [q]
 *     [ s g^T -s^2/ke ] [p]:
 * eliminating p gives back ke g g^T exactly (Haynsworth: the count and
 * the determinant of the whole are those of the joint system plus those
 * of the diagonal -s^2/ke, which factor() takes out), while every entry
 * stays at the scale of the soft motions: a stiff link puts no error of
 * eps ke into them, and no dense basis is needed (the system keeps the
 * sparsity of the structure). */
#define TF_TMM_MIX_RATIO 64.0
static double mix_scale(const tmm_link *k)
{
    /* in plane EI/L^3 against the translations; out of plane the
     * "translations" are the rotation pairs and the "elongation" the
     * twist (G J / L): EI/L against them */
    return k->oop ? k->b.EI / k->L : k->b.EI / (k->L * k->L * k->L);
}

/* The automatic choice: the mixed form for a joint system of more
 * translations and rotations, before any condensation, than a dense
 * factorisation takes (TF_TMM_SPARSE_MIN), else the basis T. */
static int auto_mixed(const tf_tmm *w) { return w->ntrans + w->nrot > TF_TMM_SPARSE_MIN; }

/* The workspace of one problem (plane 0: in plane, 1: out of plane). */
static tf_status alloc_plane(const tf_model *m, int plane, tf_tmm **out, tf_diag *d)
{
    *out = NULL;
    if (!m || m->nlink == 0) return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tmm: a model with no links");
    if (!m->topo || !m->topo->dofs)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tmm: the model has no map of its unknowns");
    if (plane && !tf_model_has_oop(m))
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tmm: a section without out-of-plane data");
    tf_tmm *w = calloc(1, sizeof *w);
    if (!w) return tf_diag_set(d, TF_ERR_NOMEM, 0, "tmm: out of memory");
    w->m = m;
    w->nlink = m->nlink;
    w->plane = plane;
    w->flops_max = TF_LIMIT_WORK;
    w->map = m->topo->dofs;
    w->rot = m->topo->rot;
    w->nrot = m->topo->nrot;
    if (plane) {
        if (tf_dofmap_build_oop(m, &w->omap) != TF_OK) {
            free(w);
            return tf_diag_set(d, TF_ERR_NOMEM, 0, "tmm: out of memory");
        }
        w->map = w->omap;
        w->rot = w->omap->srot;
        w->nrot = w->omap->nrot;
    }
    w->ntrans = w->map->ntrans;
    w->ndof = w->ntrans + w->nrot;
    tf_status st = alloc_arrays(w);
    w->mixed = auto_mixed(w);
    if (st == TF_OK && !w->mixed) st = basis_arrays(w);
    if (st != TF_OK) {
        size_t n = w->map->n; /* the map may be w's own (out of plane): read it first */
        tf_tmm_free(w);
        return tf_diag_set(d, st, 0, "tmm: out of memory (workspace of %zu joint unknowns)", n);
    }
    set_scales(w);
    set_points(w);
    set_links(w);
    find_runs(w);
    run_directions(w);
    for (size_t l = 0; l < w->nlink + w->nsup; l++) {
        w->lk[l].msc = mix_scale(&w->lk[l]);
        w->lk[l].mlsc = 2 * log(w->lk[l].msc);
    }
    for (size_t t = 0; t < w->ntrans; t++) w->tcomp[t] = (long)t;
    w->ntk = w->ntrans;
    basis_identity(w); /* the configuration's own at tf_tmm_set_config */
    st = tf_tmm_plan(w, 0.0);
    if (st != TF_OK) {
        tf_tmm_free(w);
        return tf_diag_set(d, st, 0, "tmm: no plan for the joint system (%s)", tf_status_name(st));
    }
    *out = w;
    return TF_OK;
}

tf_status tf_tmm_alloc(const tf_model *m, tf_tmm **out, tf_diag *d) { return alloc_plane(m, 0, out, d); }

tf_status tf_tmm_alloc_oop(const tf_model *m, tf_tmm **out, tf_diag *d) { return alloc_plane(m, 1, out, d); }

void tf_tmm_set_config(tf_tmm *w, const tf_config *c)
{
    for (size_t l = 0; l < w->nlink; l++) {
        w->lk[l].c = cos(c->phi[l]);
        w->lk[l].s = sin(c->phi[l]);
        end_map_joint(&w->lk[l], 0, &w->emap[l][0]);
        end_map_joint(&w->lk[l], 1, &w->emap[l][1]);
    }
    run_directions(w);
    w->has_config = 1;
    w->sv_ok = w->tsv_ok = 0; /* the rows are this configuration's */
    if (w->has_mass)
        w->basis_stale = 1; /* made at the next plan, from this configuration's own plan */
    else
        translation_basis(w);
}

/* ---- stiff/soft basis of the joint translations ---------------------------- *
 *
 * A link's axial stiffness EA/h is often many orders above the stiffness of
 * the modes that matter (bending of slender links, mechanism motions against
 * soft springs).  Assembled in global Cartesian translations, the rounding
 * of its c^2, cs, s^2 products and of the elimination leaves errors of about
 * DBL_EPSILON * EA/h in the inextensional directions, which carry those soft
 * modes (docs/stability.md).  So the translations are expressed in an
 * orthonormal basis T (q = T q') in which the stiff terms separate: the
 * right singular vectors of the constraint rows: each link's elongation row
 * g_l (g_l . q = e_l . (u_B - u_A), sliders projected) weighted by
 * sqrt(EA/L), its transverse row weighted by the square root of a static
 * bending stiffness, and each translation dof's unit row weighted by
 * sqrt(|k| + omega_max^2 m) (spring, lumped mass at the planned maximum).
 * In that basis a link's elongation stiffness is assembled as
 * k_e (T^T g_l)(T^T g_l)^T from the computed rows T^T g_l, whose components
 * along the (near) null directions are O(eps): the soft block then receives
 * O(eps^2 k_e), not O(eps k_e).  Springs and masses are assembled the same
 * way (T^T diag T, precomputed here); everything else is assembled in
 * Cartesian translations as before and transformed by T^T K T.
 * Validity for the count and Delta: T^T K T is congruent to K (same inertia,
 * Sylvester), and det(T^T K T) = det(T)^2 det K = det K since T is
 * orthogonal (to rounding), so the Wittrick-Williams count and the sign of
 * Delta are those of the Cartesian system.  T is fixed per configuration, so
 * within a plan and a configuration the sign stays consistent. */
/* Below this spread of the constraint stiffnesses (largest over smallest
 * squared singular value of the weighted rows) the Cartesian assembly is
 * kept (T = I, no transform per evaluation): its soft modes then lose no
 * more than about 1e-17 * spread relative (measured on the extreme cases:
 * 0.3e-17 to 1.5e-17 times the spread), i.e. stay within 2e-12, and the
 * ordinary linkages (spreads 40 to 3e4) pay nothing for the basis. */
#define TF_TMM_SPREAD 1e5

/* Add the row wg * (x . (u_B - u_A)) of link l to row r of the basis rows
 * A (leading dimension ld), x the local axis i (0: along, 1: across) of
 * each end map; returns the next free row (r when the link moves none of
 * the translation unknowns). */
static size_t basis_link_row(const tf_tmm *w, size_t l, int i, double wg, double *A, size_t ld, size_t r)
{
    int has = 0;
    for (int e = 0; e < 2; e++) {
        const endmap *em = &w->emap[l][e];
        for (int j = 0; j < 2; j++) {
            if (em->idx[j] < 0 || w->tcomp[em->idx[j]] < 0) continue;
            A[r + ld * (size_t)w->tcomp[em->idx[j]]] += (e ? wg : -wg) * em->B[i][j];
            has = 1;
        }
    }
    return has ? r + 1 : r;
}

/* The weighted constraint rows into w->svA; returns their number. */
static size_t basis_rows(tf_tmm *w)
{
    size_t nt = w->ntrans, ld = w->svld;
    double *A = w->svA;
    memset(A, 0, ld * nt * sizeof *A);
    size_t r = 0;
    for (size_t l = 0; l < lcount(w); l++) {
        if (lskip(w, l)) continue;
        const tmm_link *k = &w->lk[l];
        r = basis_link_row(w, l, 0, sqrt(fabs(k->b.EA / k->L)), A, ld, r);
        /* transverse row n_l . (u_B - u_A), weighted by a static bending
         * stiffness of the link (12, 3 or 0 EI/L^3 for 0, 1 or 2 pinned
         * ends): it only steers the basis, so a rough weight is enough */
        int npin = 0;
        for (int e = 0; e < 2; e++) {
            long g = k->idx[3 * e + 2];
            if (g >= 0 && w->rotpin[(size_t)g - nt]) npin++;
        }
        if (npin == 2) continue;
        double wg = sqrt(fabs((npin ? 3.0 : 12.0) * k->b.EI / (k->L * k->L * k->L)));
        r = basis_link_row(w, l, 1, wg, A, ld, r);
    }
    double om2 = w->plan_max * w->plan_max;
    for (size_t t = 0; t < nt; t++) {
        double kk = fabs(w->jk[t]) + om2 * w->jmass[t];
        if (kk != 0 && w->tcomp[t] >= 0) A[r++ + ld * (size_t)w->tcomp[t]] = sqrt(kk);
    }
    return r;
}

/* T from the r basis rows: their right singular vectors by one-sided
 * Jacobi (LAPACK dgesvj, rows beyond r are zero so that m >= n) where the
 * squared singular values spread more than TF_TMM_SPREAD, else (or on a
 * failure) the identity (tident). */
static void basis_svd(tf_tmm *w, size_t r)
{
    size_t nt = w->ntk; /* the basis is over the translations in the joint system */
    double *T = w->T;
    w->tident = 1;
    w->sv_ok = w->tsv_ok = 0;
    if (r > 0 && nt > 0) {
        size_t mr = r > nt ? r : nt;
        double *sv = w->tvec;
        if (tf_la_jacobi_svd(mr, nt, w->svA, w->svld, sv, T, nt) == TF_OK) {
            double smax = 0, smin = INFINITY;
            for (size_t q = 0; q < nt; q++) {
                double a2 = sv[q] * sv[q];
                if (a2 > smax) smax = a2;
                if (a2 < smin) smin = a2;
            }
            w->tident = !w->tforce && smax <= TF_TMM_SPREAD * smin;
            w->sv_ok = 1;
            w->sv_lmin = smin;
            w->sv_lmax = smax;
            w->sv_om = w->plan_max;
            if (w->tident) memcpy(w->Tsv, T, nt * nt * sizeof *T);
            w->tsv_ok = w->tident;
        }
    }
    if (w->tident) {
        memset(T, 0, nt * nt * sizeof *T);
        for (size_t p = 0; p < nt; p++) T[p + nt * p] = 1.0;
    }
}

/* Link l's elongation row g (g . q = e_l . (u_B - u_A), q the joint
 * system's translations): its nonzero entries, at most 4, into idx, g;
 * returns their number. */
static size_t elong_row(const tf_tmm *w, size_t l, size_t idx[4], double g[4])
{
    size_t c = 0;
    for (int e = 0; e < 2; e++) {
        const endmap *em = &w->emap[l][e];
        for (int j = 0; j < 2; j++) {
            if (em->idx[j] < 0 || w->tcomp[em->idx[j]] < 0) continue;
            double v = e ? em->B[0][j] : -em->B[0][j];
            if (v == 0) continue;
            idx[c] = (size_t)w->tcomp[em->idx[j]];
            g[c++] = v;
        }
    }
    return c;
}

/* What the assembly takes from T: H row l = T^T g_l, and the springs and
 * masses T^T diag T (KsT, MT). */
static void basis_project(tf_tmm *w)
{
    size_t nt = w->ntk;
    const double *T = w->T;
    for (size_t l = 0; l < lcount(w); l++) {
        if (lskip(w, l)) continue;
        double *h = w->H + l * w->ntrans, g[4];
        size_t idx[4], c = elong_row(w, l, idx, g);
        for (size_t q = 0; q < nt; q++) h[q] = 0;
        for (size_t a = 0; a < c; a++)
            for (size_t q = 0; q < nt; q++) h[q] += g[a] * T[idx[a] + nt * q];
    }
    memset(w->KsT, 0, nt * nt * sizeof(double));
    memset(w->MT, 0, nt * nt * sizeof(double));
    for (size_t t = 0; t < w->ntrans; t++) {
        double kk = w->jk[t], ms = w->jmass[t];
        if ((kk == 0 && ms == 0) || w->tcomp[t] < 0) continue;
        size_t a = (size_t)w->tcomp[t];
        for (size_t q2 = 0; q2 < nt; q2++) {
            double t2 = T[a + nt * q2];
            if (t2 == 0) continue;
            for (size_t q1 = 0; q1 < nt; q1++) {
                w->KsT[q1 + nt * q2] += kk * T[a + nt * q1] * t2;
                w->MT[q1 + nt * q2] += ms * T[a + nt * q1] * t2;
            }
        }
    }
}

/* Relative slack of identity_holds against TF_TMM_SPREAD (the computed
 * singular values' rounding). */
#define TF_TMM_SPREAD_SLACK 1e-2

/* 1 when the basis rows at the plan in force are known to spread less than
 * TF_TMM_SPREAD from this configuration's last SVD (at sv_om): the rows'
 * Gram matrix moves by (om^2 - sv_om^2) diag(masses) from om to om' (only
 * the mass weights depend on the plan), so by Weyl the smallest squared
 * singular value falls and the largest rises by at most that change times
 * the largest joint mass.  The basis is then the identity, as the SVD
 * would decide. */
static int identity_holds(const tf_tmm *w)
{
    if (!w->sv_ok || w->tforce || !(w->sv_lmin > 0)) return 0;
    double mmax = 0;
    for (size_t a = 0; a < w->ntrans; a++)
        if (w->jmass[a] > mmax) mmax = w->jmass[a];
    double dl = (w->plan_max * w->plan_max - w->sv_om * w->sv_om) * mmax;
    double lmin = w->sv_lmin + (dl < 0 ? dl : 0), lmax = w->sv_lmax + (dl > 0 ? dl : 0);
    return lmin > 0 && lmax <= TF_TMM_SPREAD * (1 - TF_TMM_SPREAD_SLACK) * lmin;
}

/* The identity basis for the plan in force. */
static void basis_identity(tf_tmm *w)
{
    w->tident = 1;
    if (w->ntk == 0 || w->mixed) return;
    w->basis_om = w->plan_max;
    size_t nt = w->ntk;
    memset(w->T, 0, nt * nt * sizeof *w->T);
    for (size_t p = 0; p < nt; p++) w->T[p + nt * p] = 1.0;
    basis_project(w);
}

static void translation_basis(tf_tmm *w)
{
    w->tident = 1;
    if (w->ntk == 0 || w->mixed) return;
    w->basis_om = w->plan_max;
    if (identity_holds(w)) {
        basis_identity(w);
        return;
    }
    size_t r = basis_rows(w);
    basis_svd(w, r);
    basis_project(w);
}

double tf_tmm_time_scale(const tf_tmm *w) { return w->t0; }
void tf_tmm_set_work_limit(tf_tmm *w, double flops) { w->flops_max = flops; }
double tf_tmm_work(const tf_tmm *w) { return w->flops; }
const tf_dofmap *tf_tmm_map(const tf_tmm *w) { return w->map; }
size_t tf_tmm_joint_dofs(const tf_tmm *w) { return w->ndof; }
/* An evaluation with no plan since tf_tmm_set_config: the basis for the
 * plan in force. */
static void basis_fresh(tf_tmm *w)
{
    if (!w->basis_stale) return;
    translation_basis(w);
    w->basis_stale = 0;
}

double tf_tmm_plan_max(const tf_tmm *w) { return w->plan_max / w->t0; }

/* Segments a link needs at scaled omega. */
static double segments_needed(const tf_beam *b, double om, double L)
{
    double n = tf_beam_beta(b, om) * L / TF_TMM_SEG_BENDING;
    double kw = tf_beam_kaxial(b, om);
    if (b->kGA > 0) {
        double ks = om * sqrt(b->mu / b->kGA);
        if (ks > kw) kw = ks;
    }
    if (b->rhoI > 0) {
        double kr = om * sqrt(b->rhoI / b->EI);
        if (kr > kw) kw = kr;
    }
    if (kw * L / TF_TMM_SEG_WAVE > n) n = kw * L / TF_TMM_SEG_WAVE;
    return ceil(n);
}

/* Segments of link k at scaled omega om, within [1, TF_TMM_MAX_SEGMENTS]. */
static size_t link_segments(const tmm_link *k, double om)
{
    double ns = segments_needed(&k->b, om, k->L);
    if (!(ns >= 1)) ns = 1;
    if (ns > TF_TMM_MAX_SEGMENTS) ns = TF_TMM_MAX_SEGMENTS;
    return (size_t)ns;
}

/* Room for a dense n x n system (K, pivots, LAPACK workspace); on failure
 * the old room is kept. */
static tf_status dense_room(tf_tmm *w, size_t n)
{
    if (n <= w->cap && w->K) return TF_OK;
    size_t c = n > 2 * w->cap ? n : 2 * w->cap;
    if (c < 8) c = 8;
    double *K = realloc_array(w->K, c, c, sizeof *K);
    if (!K) return TF_ERR_NOMEM;
    w->K = K;
    int *ip = realloc_array(w->ipiv, c, 1, sizeof *ip);
    if (!ip) return TF_ERR_NOMEM;
    w->ipiv = ip;
    size_t lw = tf_la_ldlt_lwork(c);
    double *wk = realloc_array(w->work, lw, 1, sizeof *wk);
    if (!wk) return TF_ERR_NOMEM;
    w->work = wk;
    w->cap = c;
    w->lwork = lw;
    return TF_OK;
}

/* Room for the sparse system of a plan of n unknowns whose assembled links
 * have `links` segments in all (spcap triplets: 36 per segment and 94 more
 * per link, the point terms and a mixed-form axial force unknown, and,
 * with the basis T (not the mixed form), its translation block and the
 * rows of the (other, translation) entries: of the rotations and the 6
 * unknowns next to each link end), and the solver; on failure the old
 * room is kept (larger, or unused). */
static tf_status sparse_room(tf_tmm *w, size_t n, size_t links)
{
    size_t nt = w->ntrans, nl = w->nlink + w->nsup;
    double xr = (double)w->nrot + 6.0 * (double)nl, nb = w->mixed ? 0.0 : (double)nt;
    double cap = 36.0 * (double)links + 94.0 * (double)nl + 4.0 * (double)w->map->ncoup + (double)w->nrot +
                 (double)nt + 0.5 * nb * (nb + 1) + xr * nb;
    if (cap > (double)INT_MAX || (double)n > (double)INT_MAX) return TF_ERR_NOMEM;
    if (!w->sp) {
        tf_status st = tf_sp_alloc(&w->sp);
        if (st != TF_OK) return st;
    }
    if (tf_sp_reserve(w->sp, (size_t)cap) != TF_OK) return TF_ERR_NOMEM;
    size_t c = (size_t)cap, cx = (size_t)xr;
    int *a;
    double *v;
    if (c > w->spcap) {
        if (!(a = realloc_array(w->spi, c, 1, sizeof *a))) return TF_ERR_NOMEM;
        w->spi = a;
        if (!(a = realloc_array(w->spj, c, 1, sizeof *a))) return TF_ERR_NOMEM;
        w->spj = a;
        if (!(v = realloc_array(w->spv, c, 1, sizeof *v))) return TF_ERR_NOMEM;
        w->spv = v;
        w->spcap = c;
    }
    if (w->mixed) nt = 0, cx = 0, c = 0; /* T is the identity: no dense translation block */
    if (c > w->spxn || !w->spxo) { /* the (other, translation) entries, as many as the triplets */
        size_t cc = c ? c : 1;
        if (!(a = realloc_array(w->spxo, cc, 1, sizeof *a))) return TF_ERR_NOMEM;
        w->spxo = a;
        if (!(a = realloc_array(w->spxp, cc, 1, sizeof *a))) return TF_ERR_NOMEM;
        w->spxp = a;
        if (!(v = realloc_array(w->spxv, cc, 1, sizeof *v))) return TF_ERR_NOMEM;
        w->spxv = v;
        w->spxn = c;
    }
    if (!w->sptt || w->spttn < nt) {
        double *tt = realloc_array(w->sptt, nt ? nt : 1, nt ? nt : 1, sizeof *tt);
        if (!tt) return TF_ERR_NOMEM;
        w->sptt = tt;
        w->spttn = nt;
    }
    if (cx > w->spxcap) {
        double *r = realloc_array(w->sprow, cx, nt ? nt : 1, sizeof *r);
        if (!r) return TF_ERR_NOMEM;
        w->sprow = r;
        w->spxcap = cx;
    }
    if (n > w->sptot || !w->spslot) {
        long *sl = realloc_array(w->spslot, n ? n : 1, 1, sizeof *sl);
        if (!sl) return TF_ERR_NOMEM;
        for (size_t i = 0; i < n; i++) sl[i] = -1;
        w->spslot = sl;
        w->sptot = n;
    }
    return TF_OK;
}


/* Room for the plan of n unknowns (links: its assembled segments): dense
 * up to TF_TMM_SPARSE_MIN unknowns, or TF_TMM_DENSE_BASIS with joint
 * translations (all n when the dense factorisation is forced), and *sp:
 * sparse beyond (or when forced).  The rooms only grow:
 * on failure those of the plan in force are still there. */
static tf_status plan_room(tf_tmm *w, size_t n, size_t links, int *sp)
{
    *sp = w->fmode == TF_TMM_FACTOR_SPARSE || (w->fmode == TF_TMM_FACTOR_AUTO && n > TF_TMM_SPARSE_MIN);
    size_t dmax = w->ntrans && !w->mixed ? TF_TMM_DENSE_BASIS : TF_TMM_SPARSE_MIN;
    size_t dn = w->fmode == TF_TMM_FACTOR_SPARSE ? 1 : w->fmode == TF_TMM_FACTOR_DENSE || n <= dmax ? n : dmax;
    tf_status st = dense_room(w, dn);
    if (st == TF_OK && *sp) st = sparse_room(w, n, links);
    return st;
}

tf_status tf_tmm_set_factor(tf_tmm *w, int mode)
{
    int mixed = mode == TF_TMM_FACTOR_MIXED || (mode == TF_TMM_FACTOR_AUTO && auto_mixed(w));
    if (!mixed) {
        tf_status st = basis_arrays(w);
        if (st != TF_OK) return st;
    }
    int fmode = mode == TF_TMM_FACTOR_MIXED ? TF_TMM_FACTOR_SPARSE : mode;
    if (fmode == w->fmode && mixed == w->mixed) return TF_OK;
    w->fmode = fmode;
    if (mixed != w->mixed) {
        w->mixed = mixed;
        w->sv_ok = w->tsv_ok = 0;
        if (w->has_config && !w->has_mass) translation_basis(w);
        else if (w->has_config) w->basis_stale = 1;
        else basis_identity(w);
    }
    w->plan_max = -1.0; /* the rooms are the old mode's: no evaluation before a new plan */
    return TF_OK;
}

/* Relative slack of the preloaded segments' certificate over the plan:
 * tf_tmm_eval accepts omega up to plan_max (1 + 1e-12). */
#define TF_TMM_PRE_SLACK 1e-11

/* 1 when every one of the ns equal segments of link k, its preload shifted
 * to the segment's start, has no clamped-clamped frequency below scaled om
 * (tf_beam_pre_no_cc_below). */
static int segments_certified(const tmm_link *k, size_t ns, double om)
{
    double h = k->L / (double)ns;
    for (size_t i = 0; i < ns; i++) {
        double n[3];
        tf_beam_pre_shift(k->pre, (double)i * h, n);
        if (!tf_beam_pre_no_cc_below(&k->b, n, om, h)) return 0;
    }
    return 1;
}

/* The smallest value of n[0] + n[1] x + n[2] x^2 over 0 <= x <= L. */
static double poly_min(const double n[3], double L)
{
    double lo = fmin(n[0], n[0] + L * (n[1] + L * n[2]));
    if (n[2] > 0) {
        double xv = -n[1] / (2.0 * n[2]);
        if (xv > 0 && xv < L) lo = fmin(lo, n[0] + xv * (n[1] + xv * n[2]));
    }
    return lo;
}

/* Segments of preloaded link k at scaled om into *ns: those of the
 * unloaded rule, or more where tf_beam_pre_seglen asks for shorter ones
 * (the beam-column series' accuracy domain and the certificate, at om and
 * so at every lower frequency, omega = 0 included: no compressed segment
 * buckles clamped-clamped), then refined until every segment is certified
 * at om (1 + TF_TMM_PRE_SLACK).
 * TF_ERR_NUMERIC when no segment length certifies it; TF_ERR_CASE, *ns =
 * TF_TMM_MAX_SEGMENTS + 1, when more than TF_TMM_MAX_SEGMENTS would be
 * needed. */
static tf_status pre_segments(const tmm_link *k, double om, size_t *ns)
{
    double omc = om * (1 + TF_TMM_PRE_SLACK);
    double h = tf_beam_pre_seglen(&k->b, k->pre, k->L, omc);
    double need = ceil(k->L / h);
    if (!(h > 0)) return TF_ERR_NUMERIC;
    if (!(need <= TF_TMM_MAX_SEGMENTS)) { /* far beyond the plan limit */
        *ns = TF_TMM_MAX_SEGMENTS + 1;
        return TF_ERR_CASE;
    }
    size_t n = link_segments(k, om);
    if ((size_t)need > n) n = (size_t)need;
    /* a segment carrying the link's smallest preload all along certifies
     * them all (the certificate is monotone in the smallest preload,
     * beam.h), with one test instead of n; else each is tested */
    const double nmin[3] = { poly_min(k->pre, k->L), 0.0, 0.0 };
    while (!tf_beam_pre_no_cc_below(&k->b, nmin, omc, k->L / (double)n) && !segments_certified(k, n, omc)) {
        if (n >= TF_TMM_MAX_SEGMENTS) {
            *ns = TF_TMM_MAX_SEGMENTS + 1;
            return TF_ERR_CASE;
        }
        n += n / 8 + 1;
        if (n > TF_TMM_MAX_SEGMENTS) n = TF_TMM_MAX_SEGMENTS;
    }
    *ns = n;
    return TF_OK;
}

/* Room for the polynomials and impedances of n preloaded segments; on
 * failure the old room is kept. */
static tf_status seg_room(tf_tmm *w, size_t n)
{
    if (n <= w->segcap && w->segN) return TF_OK;
    size_t c = n > 2 * w->segcap ? n : 2 * w->segcap;
    double (*pn)[3] = realloc_array(w->segN, c, 1, sizeof *pn);
    if (!pn) return TF_ERR_NOMEM;
    w->segN = pn;
    double (*ps)[6][6] = realloc_array(w->segS, c, 1, sizeof *ps);
    if (!ps) return TF_ERR_NOMEM;
    w->segS = ps;
    w->segcap = c;
    return TF_OK;
}

/* The segments of every link at scaled om (nnext; TF_ERR_NUMERIC from
 * pre_segments; TF_ERR_CASE and w->over beyond the plan limit, a link
 * beyond TF_TMM_MAX_SEGMENTS counted with one more), the system's size into *nout and the preloaded segments'
 * number into *npseg; the plan in force is not touched. */
static tf_status plan_count(tf_tmm *w, double om, int ron, size_t *nout, size_t *npseg, size_t *nsegs)
{
    size_t n = w->ndof, np = 0, most = 0, segs = 0;
    for (size_t l = 0; l < w->nlink + w->nsup; l++) {
        tmm_link *k = &w->lk[l];
        k->nnext = 1;
        if (l < w->nlink ? ron && k->sup >= 0 : !ron) continue; /* not assembled */
        size_t ns = link_segments(k, om);
        if (w->pre_on && k->haspre) {
            tf_status st = pre_segments(k, om, &ns);
            /* TF_ERR_CASE: more segments than any link may have (ns one
             * more), so the plan is beyond its limit below */
            if (st != TF_OK && st != TF_ERR_CASE) return st;
            np += ns;
        }
        k->nnext = ns;
        segs += ns;
        if (ns > w->lk[most].nnext) most = l;
        n += 3 * (ns - 1); /* ns <= TF_TMM_MAX_SEGMENTS + 1: no overflow */
    }
    if (n > TF_LIMIT_PLAN_UNKNOWNS) {
        w->over.link = most < w->nlink ? most : w->rlink[w->lk[most].rfirst];
        w->over.nseg = w->lk[most].nnext;
        w->over.n = n;
        w->over.omega = om / w->t0;
        return TF_ERR_CASE;
    }
    *nout = n;
    *npseg = np;
    *nsegs = segs;
    return TF_OK;
}

tf_tmm_refusal tf_tmm_plan_refusal(const tf_tmm *w) { return w->over; }

/* Runs in force (ron) or not: the columns of the basis rows (tcomp, ntk),
 * the interior joints' translations left out while they are. */
static void run_slots(tf_tmm *w, int ron)
{
    w->ron = ron;
    w->sv_ok = w->tsv_ok = 0; /* other rows */
    for (size_t t = 0; t < w->ntrans; t++) w->tcomp[t] = 0;
    for (size_t i = 0; ron && i < w->nsup; i++) {
        const tmm_link *k = &w->lk[w->nlink + i];
        for (size_t q = 1; q < k->rcount; q++) { /* the joint at the start of run link q */
            const tmm_link *lq = &w->lk[w->rlink[k->rfirst + q]];
            int e = w->rrev[k->rfirst + q];
            w->tcomp[lq->idx[3 * e]] = w->tcomp[lq->idx[3 * e + 1]] = -1;
        }
    }
    size_t c = 0;
    for (size_t t = 0; t < w->ntrans; t++)
        if (w->tcomp[t] == 0) w->tcomp[t] = (long)c++;
    w->ntk = c;
}

tf_status tf_tmm_plan(tf_tmm *w, double omega_max)
{
    double om = omega_max * w->t0;
    if (!(om >= 0) || !isfinite(om)) return TF_ERR_INTERNAL;
    size_t n, np, segs;
    int ron = w->nsup > 0 && !w->pre_on && !w->norun, sp = 0;
    tf_status st = plan_count(w, om, ron, &n, &np, &segs);
    if (st == TF_OK) st = plan_room(w, n + mix_max(w), segs, &sp);
    if (st == TF_OK && np) st = seg_room(w, np);
    if (st != TF_OK) return st; /* the previous plan stays in force */
    w->plan_max = om;
    w->sp_on = sp;
    n = w->ndof;
    np = 0;
    for (size_t l = 0; l < w->nlink + w->nsup; l++) {
        tmm_link *k = &w->lk[l];
        k->nseg = k->nnext;
        k->base = n;
        n += 3 * (k->nseg - 1);
        k->pseg = w->pre_on && k->haspre;
        if (!k->pseg) continue;
        k->soff = np;
        double h = k->L / (double)k->nseg;
        for (size_t i = 0; i < k->nseg; i++) tf_beam_pre_shift(k->pre, (double)i * h, w->segN[np++]);
    }
    w->ntot = n;
    int rchg = ron != w->ron;
    if (rchg) run_slots(w, ron);
    /* the basis weighs the joint masses at omega_max^2: remake it when the
     * plan moves far (within a plan T stays fixed), and when the runs in
     * force change (its rows) */
    if (rchg && !w->has_config)
        basis_identity(w); /* the configuration's own at tf_tmm_set_config */
    else if (rchg || (w->has_mass && (w->basis_stale || !(om <= 16 * w->basis_om && om >= w->basis_om / 16))))
        translation_basis(w);
    w->basis_stale = 0;
    return TF_OK;
}

tf_status tf_tmm_set_preload(tf_tmm *w, const double *npoly)
{
    int any = 0;
    for (size_t l = 0; npoly && l < w->nlink; l++)
        for (int i = 0; i < 3; i++) {
            if (!isfinite(npoly[3 * l + i])) return TF_ERR_INTERNAL;
            any |= npoly[3 * l + i] != 0;
        }
    if (!any && !w->pre_on) return TF_OK; /* no preload before or after: nothing changes */
    for (size_t l = 0; l < w->nlink; l++) {
        tmm_link *k = &w->lk[l];
        const double *n = any ? npoly + 3 * l : NULL;
        k->pre[0] = n ? n[0] / w->F0 : 0.0;
        k->pre[1] = n ? n[1] * w->L0 / w->F0 : 0.0;
        k->pre[2] = n ? n[2] * w->L0 * w->L0 / w->F0 : 0.0;
        k->haspre = k->pre[0] != 0 || k->pre[1] != 0 || k->pre[2] != 0;
    }
    w->pre_on = any;
    w->mode_plan = NAN; /* a mode of the old preload is gone */
    tf_status st = tf_tmm_plan(w, 0.0);
    if (st != TF_OK) w->plan_max = -1.0; /* no plan in force: evaluations refused */
    return st;
}

tf_status tf_tmm_multiplicity(tf_tmm *w, double omega, double rel, size_t *mult)
{
    size_t lo = 0, hi = 0;
    tf_status st = tf_tmm_plan(w, omega * (1 + 2 * rel));
    if (st == TF_OK) st = tf_tmm_eval(w, omega * (1 - rel), &lo, NULL, NULL);
    if (st == TF_OK) st = tf_tmm_eval(w, omega * (1 + rel), &hi, NULL, NULL);
    *mult = hi > lo ? hi - lo : 1;
    return st;
}

tf_status tf_tmm_buckled(tf_tmm *w, size_t *nneg)
{
    size_t c = 0;
    tf_status st = tf_tmm_eval(w, 0.0, &c, NULL, NULL);
    if (st == TF_OK && nneg) *nneg = c;
    return st;
}

/* Segment impedance in local axes over (uA, wA, psiA, uB, wB, psiB), forces
 * applied ON the segment, from its field matrix F split into displacement
 * and force blocks (d = (u, w, psi), f = (N, T, M)):
 *   P_A = -f_A = Fdf^-1 Fdd d_A - Fdf^-1 d_B,   P_B = f_B = -Fdf^-T d_A + Fff Fdf^-1 d_B
 * (reciprocity makes Fdf^-1 Fdd and Fff Fdf^-1 symmetric and the coupling
 * block's transpose equal to Fdf^-T; we symmetrise).  Axial and bending
 * blocks are inverted apart (they decouple).  The segment of length h has
 * the preload n (tf_beam_field_pre; NULL: none, tf_beam_field).  Returns 0
 * when Fdf is singular (the segment's clamped-clamped frequency: outside
 * any plan). */
static int field_impedance(const double F[36], double S[6][6]);

static int segment_impedance(const tf_beam *bm, const double *n, double om, double h, double S[6][6])
{
    double F[36];
    if (n) tf_beam_field_pre(bm, n, om, h, F);
    else tf_beam_field(bm, om, h, F);
    return field_impedance(F, S);
}

/* segment_impedance of the two consecutive preloaded segments of length h
 * from the first one's start, n its preload (tf_beam_field_pre2: one
 * series for both). */
static int pair_impedances(const tf_beam *bm, const double *n, double om, double h, double S1[6][6],
                           double S2[6][6])
{
    double F1[36], F2[36];
    tf_beam_field_pre2(bm, n, om, h, F1, F2);
    return field_impedance(F1, S1) && field_impedance(F2, S2);
}

/* The impedance of segment_impedance from the segment's field matrix F. */
static int field_impedance(const double F[36], double S[6][6])
{
#define FE(i, j) F[(i) + 6 * (j)]
    double fdf = FE(0, 3);
    /* bending: d = (w, psi) rows/cols 1, 2; f = (T, M) rows/cols 4, 5 */
    double a = FE(1, 4), b = FE(1, 5), c = FE(2, 4), d = FE(2, 5);
    double det = a * d - b * c;
    if (fdf == 0 || det == 0) return 0;
    double i00 = d / det, i01 = -b / det, i10 = -c / det, i11 = a / det; /* Fdf^-1 */
    double d00 = FE(1, 1), d01 = FE(1, 2), d10 = FE(2, 1), d11 = FE(2, 2); /* Fdd */
    double f00 = FE(4, 4), f01 = FE(4, 5), f10 = FE(5, 4), f11 = FE(5, 5); /* Fff */
    memset(S, 0, 36 * sizeof(double));
    S[0][0] = FE(0, 0) / fdf;
    S[0][3] = S[3][0] = -1.0 / fdf;
    S[3][3] = FE(3, 3) / fdf;
#undef FE
    double x00 = i00 * d00 + i01 * d10, x01 = i00 * d01 + i01 * d11;
    double x10 = i10 * d00 + i11 * d10, x11 = i10 * d01 + i11 * d11;
    double z00 = f00 * i00 + f01 * i10, z01 = f00 * i01 + f01 * i11;
    double z10 = f10 * i00 + f11 * i10, z11 = f10 * i01 + f11 * i11;
    S[1][1] = x00; S[1][2] = S[2][1] = 0.5 * (x01 + x10); S[2][2] = x11;
    S[4][4] = z00; S[4][5] = S[5][4] = 0.5 * (z01 + z10); S[5][5] = z11;
    /* coupling A-B: -Fdf^-1 (rows A, cols B); B-A: its transpose */
    S[1][4] = -i00; S[1][5] = -i01; S[2][4] = -i10; S[2][5] = -i11;
    S[4][1] = -i00; S[5][1] = -i01; S[4][2] = -i10; S[5][2] = -i11;
    return 1;
}


/* Out of plane: segment impedance S of the beam of tf_model_beam_oop
 * (local (u, w, psi) = (twist phi, w_z, psi_z = dw_z/ds)) into the torsion
 * and the local order (phi, psi_z, w_z) at each end: the axial entries
 * times ax (the torsional impedance), slots 1, 2 and 4, 5 swapped (a
 * symmetric permutation).  The pair (phi, psi_z) then comes from the
 * joint's rotation pair as (u, w) from its translations in plane, and w_z
 * is the single unknown as the rotation is in plane (end_map_joint), so
 * the assembly and the condensation run unchanged. */
static void oop_local(double S[6][6], double ax)
{
    static const int p[6] = { 0, 2, 1, 3, 5, 4 };
    double T[6][6];
    S[0][0] *= ax; S[0][3] *= ax; S[3][0] *= ax; S[3][3] *= ax;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) T[i][j] = S[p[i]][p[j]];
    memcpy(S, T, sizeof T);
}

static void end_map_joint(const tmm_link *k, int e, endmap *em)
{
    const double *C = k->C[e];
    memset(em, 0, sizeof *em);
    for (int i = 0; i < 3; i++) em->idx[i] = k->idx[3 * e + i];
    /* u = c ux + s uy ; w = -s ux + c uy ; (ux, uy) = [C0 C1; C2 C3] (t0, t1) */
    em->B[0][0] = k->c * C[0] + k->s * C[2];
    em->B[0][1] = k->c * C[1] + k->s * C[3];
    em->B[1][0] = -k->s * C[0] + k->c * C[2];
    em->B[1][1] = -k->s * C[1] + k->c * C[3];
    if (k->oop) { /* (phi, psi_z) = (e_l . r, -e_n . r) of the rotation pair r (oop_local) */
        em->B[1][0] = k->s * C[0] - k->c * C[2];
        em->B[1][1] = k->s * C[1] - k->c * C[3];
    }
    em->B[2][2] = 1.0;
}

static void end_map_interior(size_t first, endmap *em)
{
    memset(em, 0, sizeof *em);
    for (int i = 0; i < 3; i++) {
        em->idx[i] = (long)(first + (size_t)i);
        em->B[i][i] = 1.0;
    }
}

/* The same for an interior section whose axial unknown was condensed: only
 * (w, psi), at first and first + 1. */
static void end_map_interior2(size_t first, endmap *em)
{
    memset(em, 0, sizeof *em);
    em->idx[0] = -1;
    for (int i = 1; i < 3; i++) {
        em->idx[i] = (long)(first + (size_t)i - 1);
        em->B[i][i] = 1.0;
    }
}

/* ---- the joint system's storage ------------------------------------------- *
 *
 * One assembly fills either storage through kadd: dense (K, column-major
 * n x n, both triangles) or sparse (lower-triangle triplets, 1-based, for
 * sparse.h; duplicates are summed by the factorisation).  While the
 * stiff/soft basis T is not the identity, the sparse sink keeps the
 * translation block dense (tt, nt x nt, both triangles, as in K) and the
 * (other, translation) entries apart (xo, xp, xv): to_basis then works on
 * them as on K (sparse_basis). */
typedef struct {
    double *K; size_t n;           /* dense; NULL: sparse                  */
    int *ir, *jc; double *v;       /* sparse triplets, nnz of cap          */
    size_t nnz, cap;
    double *tt; size_t nt;         /* T not the identity: the translation block */
    int *xo, *xp; double *xv;      /* and the (other, translation) entries */
    size_t nx, xcap;
    int over;                      /* more entries than cap (a sizing error) */
} ksink;

/* The triplet (i, j, v), i >= j. */
static void ktriplet(ksink *s, size_t i, size_t j, double v)
{
    if (s->nnz == s->cap) { s->over = 1; return; }
    s->ir[s->nnz] = (int)i + 1;
    s->jc[s->nnz] = (int)j + 1;
    s->v[s->nnz++] = v;
}

static void kadd_sparse(ksink *s, size_t i, size_t j, double v)
{
    if (s->tt && i < s->nt && j < s->nt) {
        s->tt[i + j * s->nt] += v;
        return;
    }
    if (i < j) return; /* the lower triangle */
    if (s->tt && j < s->nt) {
        if (s->nx == s->xcap) { s->over = 1; return; }
        s->xo[s->nx] = (int)i;
        s->xp[s->nx] = (int)j;
        s->xv[s->nx++] = v;
        return;
    }
    ktriplet(s, i, j, v);
}

/* D[i, j] += v; dense: a constant 1 when the caller is the dense
 * instance of an inlined step (the storage's test made once per step), 0
 * to test s->K here. */
TMM_INLINE void kadd(ksink *s, int dense, size_t i, size_t j, double v)
{
    if (dense || s->K) s->K[i + j * s->n] += v;
    else kadd_sparse(s, i, j, v);
}

/* K[idx, idx] += Bt S B for a segment between ends L and R.  Each end map
 * has the form B = [[b00 b01 0]; [b10 b11 0]; [0 0 1]] (a rotation of the
 * translations, possibly onto a slider's guide), so the 6x6 product is done
 * block by block on 3x3 blocks. */
TMM_INLINE void add_segment_to(ksink *K, int dense, double S[6][6], const endmap *L, const endmap *R)
{
    double *Kd = K->K;
    size_t n = K->n;
    /* S couples u only with u (axial) and (w, psi) only with (w, psi)
     * (bending): each 3x3 block is [[a 0 0]; [0 p q]; [0 r t]]. */
    const endmap *E[2] = { L, R };
    for (int e = 0; e < 2; e++) {
        const endmap *Me = E[e];
        for (int f = 0; f < 2; f++) {
            const endmap *Mf = E[f];
            const double *s0 = &S[3 * e][3 * f], *s1 = &S[3 * e + 1][3 * f], *s2 = &S[3 * e + 2][3 * f];
            /* T = S_ef Bf */
            double T00 = s0[0] * Mf->B[0][0], T01 = s0[0] * Mf->B[0][1];
            double T10 = s1[1] * Mf->B[1][0], T11 = s1[1] * Mf->B[1][1], T12 = s1[2];
            double T20 = s2[1] * Mf->B[1][0], T21 = s2[1] * Mf->B[1][1], T22 = s2[2];
            /* Q = Be^T T */
            double Q[3][3] = {
                { Me->B[0][0] * T00 + Me->B[1][0] * T10, Me->B[0][0] * T01 + Me->B[1][0] * T11,
                  Me->B[1][0] * T12 },
                { Me->B[0][1] * T00 + Me->B[1][1] * T10, Me->B[0][1] * T01 + Me->B[1][1] * T11,
                  Me->B[1][1] * T12 },
                { T20, T21, T22 } };
            for (int i = 0; i < 3; i++) {
                long gi = Me->idx[i];
                if (gi < 0) continue;
                for (int j = 0; j < 3; j++) {
                    long gj = Mf->idx[j];
                    if (gj < 0) continue;
                    if (dense) Kd[(size_t)gi + (size_t)gj * n] += Q[i][j];
                    else kadd_sparse(K, (size_t)gi, (size_t)gj, Q[i][j]);
                }
            }
        }
    }
}

static void add_segment_dense(ksink *K, double S[6][6], const endmap *L, const endmap *R)
{
    add_segment_to(K, 1, S, L, R);
}
static void add_segment_sparse(ksink *K, double S[6][6], const endmap *L, const endmap *R)
{
    add_segment_to(K, 0, S, L, R);
}
/* add_segment_dense (dense a constant 1) or add_segment_sparse */
TMM_INLINE void add_segment(ksink *K, int dense, double S[6][6], const endmap *L, const endmap *R)
{
    if (dense) add_segment_dense(K, S, L, R);
    else add_segment_sparse(K, S, L, R);
}

/* A link of nseg >= 2 segments, segment i of impedance S[i * sst] (sst = 0:
 * all equal), its interior sections unknowns from `base` on (3 each, link
 * axes), between end maps ja and jb. */
TMM_INLINE void add_chain(ksink *K, int dense, double (*S)[6][6], size_t sst, size_t nseg, size_t base,
                          const endmap *ja, const endmap *jb)
{
    endmap in;
    end_map_interior(base, &in);
    add_segment(K, dense, S[0], ja, &in);
    /* segments between interior sections: local unknowns, no transform */
    for (size_t sgm = 1; sgm + 1 < nseg; sgm++) {
        size_t b = base + 3 * (sgm - 1);
        double (*Si)[6] = S[sgm * sst];
        for (size_t j = 0; j < 6; j++)
            for (size_t i = 0; i < 6; i++) kadd(K, dense, b + i, b + j, Si[i][j]);
    }
    end_map_interior(base + 3 * (nseg - 2), &in);
    add_segment(K, dense, S[(nseg - 1) * sst], &in, jb);
}

/* ---- condensation of link-internal unknowns -------------------------------- *
 *
 * The interior sections of a link and the rotation of a pinned end belong to
 * that link alone.  Eliminating them before the joint system is factored
 * (static condensation, in the link's own axes, where axial and bending
 * decouple) shrinks the system LAPACK factors from ~20 unknowns to the joint
 * translations and welded rotations.  Eliminating in a fixed order is only
 * safe while the pivots are not small (a link's partial clamped-clamped
 * frequencies make them vanish, and with them the digits: docs/method.md), so
 * every pivot passes a growth test: the update it makes may not exceed
 * TF_TMM_GROWTH times the entries it updates.  A link whose pivots fail keeps
 * its unknowns in the joint system, where Bunch-Kaufman pivoting handles
 * them.  Either way the determinant (product of the eliminated pivots' and
 * the joint system's) and the inertia are those of the same full matrix, so
 * the sign of Delta stays consistent within a plan and the count exact. */
#define TF_TMM_GROWTH 64.0

typedef struct { double a, b, c, d; } m2; /* [a b; c d] */

static m2 m2mul(m2 x, m2 y)
{
    m2 r = { x.a * y.a + x.b * y.c, x.a * y.b + x.b * y.d, x.c * y.a + x.d * y.c, x.c * y.b + x.d * y.d };
    return r;
}
static m2 m2t(m2 x) { m2 r = { x.a, x.c, x.b, x.d }; return r; }
static double m2norm(m2 x)
{
    double n = fabs(x.a);
    if (fabs(x.b) > n) n = fabs(x.b);
    if (fabs(x.c) > n) n = fabs(x.c);
    if (fabs(x.d) > n) n = fabs(x.d);
    return n;
}
/* The largest entry of a bending stiffness block over (w, psi) with the
 * rotation measured as h psi (h: the segment length), where a segment's
 * entries are all of one order (12, 6, 4 times EI / h^3 statically): m2norm
 * of diag(1, 1/h) x diag(1, 1/h).  m2norm_hinv: of the inverse of such a
 * block, diag(1, h) x diag(1, h). */
static double m2norm_h(m2 x, double h)
{
    m2 y = { x.a, x.b / h, x.c / h, x.d / (h * h) };
    return m2norm(y);
}
static double m2norm_hinv(m2 x, double h)
{
    m2 y = { x.a, x.b * h, x.c * h, x.d * h * h };
    return m2norm(y);
}

typedef struct { size_t neg; int sign; double mant; long ex; } pivacc;

static void pivacc_add(pivacc *p, double det, size_t neg)
{
    int e2;
    p->neg += neg;
    if (det < 0) p->sign = -p->sign;
    p->mant = frexp(p->mant * fabs(det), &e2);
    p->ex += e2;
}

/* Inertia of a symmetric 2x2 with determinant det (det != 0). */
static size_t m2neg(m2 x, double det)
{
    if (det < 0) return 1;
    return (x.a + x.d) < 0 ? 2 : 0;
}

/* Axial impedance of one segment of link k (impedance S) in split form:
 * the axial block [[S_aa, S_ab]; [S_ab, S_bb]] = ke [[1, -1]; [-1, 1]] +
 * diag(r, r) with the elongation stiffness ke = -S_ab = 1/F(u,N) =
 * EA/(h sinc(kh)) and the remainder r = S_aa + S_ab = (cos(kh) - 1) ke,
 * written without cancellation: 1 - cos x = sin^2 x/(1 + cos x), with
 * sin(kh) ke = k EA and cos(kh) ke = S_aa, so r = -mu EA omega^2/(ke + S_aa)
 * (~ -mu omega^2 h/2 at low frequency; ke + S_aa > 0 below kh = pi). */
static void axial_split(const tmm_link *k, double om, double S[6][6], double *ke, double *r)
{
    *ke = -S[0][3];
    *r = -(k->b.mu * k->b.EA * k->ax * k->ax * om * om) / (*ke + S[0][0]);
}

enum { LC_NONE = 0, LC_AXIAL = 1, LC_FULL = 2 }; /* what condense_interior did */

/* What a mode shape needs to undo the condensation (tf_tmm_mode only; the
 * frequency evaluations pass none).  kpre: per link (36 doubles) its end
 * impedance before condense_pins, for the eliminated pinned rotations.
 * node: per interior section (TRACE_REC doubles, in the order of the
 * sections' unknowns k->base), the elimination of that section in
 * condense_interior: the axial chain's KE and pivot p there, then the
 * bending chain's (A, section) block BY and the inverse pivot block Pi
 * (row-major 2x2 each). */
#define TRACE_REC 10
typedef struct { double *kpre, *node; } tmm_trace;

static void pivacc_merge(pivacc *acc, const pivacc *loc)
{
    acc->neg += loc->neg;
    acc->sign *= loc->sign;
    pivacc_add(acc, loc->mant, 0);
    acc->ex += loc->ex;
}

/* The bending blocks of a segment impedance S over (A, B): X = S_AA,
 * Y = S_AB, Z = S_BB; *scale raised to the largest of their norms. */
TMM_INLINE void seg_blocks(double S[6][6], double h, m2 *X, m2 *Y, m2 *Z, double *scale)
{
    m2 x = { S[1][1], S[1][2], S[2][1], S[2][2] };
    m2 y = { S[1][4], S[1][5], S[2][4], S[2][5] };
    m2 z = { S[4][4], S[4][5], S[5][4], S[5][5] };
    *X = x;
    *Y = y;
    *Z = z;
    if (m2norm_h(x, h) > *scale) *scale = m2norm_h(x, h);
    if (m2norm_h(y, h) > *scale) *scale = m2norm_h(y, h);
    if (m2norm_h(z, h) > *scale) *scale = m2norm_h(z, h);
}

/* Condense the interior sections of link k (nseg segments, segment i of
 * local impedance S[i * sst] (sst = 0: all equal), all with the same axial
 * block ke [[1,-1];[-1,1]] + diag(r, r): the preload does not enter it) into
 * its 6x6 end impedance C (local, ends A|B).  The axial chain is condensed
 * in the same split form, ke_eff [[1,-1];[-1,1]] + diag(RA, RB): C's axial
 * block holds diag(RA, RB) only and *keo = ke_eff.  Axial and bending
 * chains decouple and are condensed apart.  Returns LC_FULL when both pass
 * the growth test (C is the whole end impedance), LC_AXIAL when only the axial chain
 * does (C holds the axial remainder only; the bending interior unknowns stay
 * in the joint system), LC_NONE when the axial chain fails (nothing is
 * accumulated then). */
static int condense_interior(const tmm_link *k, double (*S)[6][6], size_t sst, double ke, double r,
                             double C[6][6], double *keo, pivacc *acc, double *trace)
{
    /* axial chain over (A, node k): KE [[1,-1];[-1,1]] + diag(RA, RB).
     * Adding a segment (ke, r, r) and eliminating the node between them:
     * pivot p = KE + RB + ke + r, and with m = RB + r (the small part of p)
     * KE' = KE ke / p, RA' = RA + KE m / p, RB' = r + ke m / p, exactly the
     * Schur complement, with no difference of large numbers. */
    double KE = ke, RA = r, RB = r;
    double scale_a = fabs(ke + r) > fabs(ke) ? fabs(ke + r) : fabs(ke);
    pivacc la = { 0, 1, 1.0, 0 }, lb = { 0, 1, 1.0, 0 };
    for (size_t i = 1; i < k->nseg; i++) {
        /* eliminate node i between (A, i) and the next segment (i, i+1) */
        double mm = RB + r, p = KE + ke + mm;
        if (!(p != 0)) return LC_NONE;
        double big = fabs(KE) > fabs(ke) ? fabs(KE) : fabs(ke);
        if (big * big / fabs(p) > TF_TMM_GROWTH * scale_a) return LC_NONE;
        double nKE = KE * ke / p, nRA = RA + KE * mm / p, nRB = r + ke * mm / p;
        pivacc_add(&la, p, p < 0);
        if (trace) {
            trace[TRACE_REC * (i - 1)] = KE;
            trace[TRACE_REC * (i - 1) + 1] = p;
        }
        KE = nKE; RA = nRA; RB = nRB;
    }
    memset(C, 0, 36 * sizeof(double));
    C[0][0] = RA; C[3][3] = RB;
    *keo = KE;
    /* bending chain: 2x2 blocks over (A, node k); X, Y, Z those of the
     * segment being added, the growth test's scale the largest of the
     * segments' entries so far */
    m2 X, Y, Z;
    double scale_b = 0, h = k->L / (double)k->nseg;
    seg_blocks(S[0], h, &X, &Y, &Z, &scale_b);
    m2 BX = X, BY = Y, BZ = Z; /* current (A, node k) blocks */
    int bok = 1;
    for (size_t i = 1; i < k->nseg && bok; i++) {
        if (sst) seg_blocks(S[i], h, &X, &Y, &Z, &scale_b);
        m2 P = { BZ.a + X.a, BZ.b + X.b, BZ.c + X.c, BZ.d + X.d };
        double dp = P.a * P.d - P.b * P.c;
        if (!(dp != 0)) { bok = 0; break; }
        m2 Pi = { P.d / dp, -P.b / dp, -P.c / dp, P.a / dp };
        double by = m2norm_h(BY, h) > m2norm_h(Y, h) ? m2norm_h(BY, h) : m2norm_h(Y, h);
        if (by * by * m2norm_hinv(Pi, h) > TF_TMM_GROWTH * scale_b) { bok = 0; break; }
        m2 BYPi = m2mul(BY, Pi), YtPi = m2mul(m2t(Y), Pi);
        m2 t1 = m2mul(BYPi, m2t(BY)), t2 = m2mul(BYPi, Y), t3 = m2mul(YtPi, Y);
        m2 nX = { BX.a - t1.a, BX.b - 0.5 * (t1.b + t1.c), BX.c - 0.5 * (t1.b + t1.c), BX.d - t1.d };
        m2 nY = { -t2.a, -t2.b, -t2.c, -t2.d };
        m2 nZ = { Z.a - t3.a, Z.b - 0.5 * (t3.b + t3.c), Z.c - 0.5 * (t3.b + t3.c), Z.d - t3.d };
        pivacc_add(&lb, dp, m2neg(P, dp));
        if (trace) {
            double *t = trace + TRACE_REC * (i - 1) + 2;
            t[0] = BY.a; t[1] = BY.b; t[2] = BY.c; t[3] = BY.d;
            t[4] = Pi.a; t[5] = Pi.b; t[6] = Pi.c; t[7] = Pi.d;
        }
        BX = nX; BY = nY; BZ = nZ;
    }
    pivacc_merge(acc, &la);
    if (!bok) return LC_AXIAL;
    C[1][1] = BX.a; C[1][2] = BX.b; C[2][1] = BX.c; C[2][2] = BX.d;
    C[1][4] = BY.a; C[1][5] = BY.b; C[2][4] = BY.c; C[2][5] = BY.d;
    C[4][1] = BY.a; C[5][1] = BY.b; C[4][2] = BY.c; C[5][2] = BY.d;
    C[4][4] = BZ.a; C[4][5] = BZ.b; C[5][4] = BZ.c; C[5][5] = BZ.d;
    pivacc_merge(acc, &lb);
    return LC_FULL;
}

/* Eliminate the pinned end rotations (psi at local index 2 and/or 5) of the
 * end impedance C when they pass the growth test; psi_ok[e] = 1 for those
 * eliminated.  Bending rows/cols of C are 1, 2, 4, 5. */
static void condense_pins(double C[6][6], const int pin[2], int psi_ok[2], pivacc *acc)
{
    static const int bi[4] = { 1, 2, 4, 5 };
    psi_ok[0] = psi_ok[1] = 0;
    double scale = 0;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            if (fabs(C[bi[i]][bi[j]]) > scale) scale = fabs(C[bi[i]][bi[j]]);
    if (pin[0] && pin[1]) {
        m2 P = { C[2][2], C[2][5], C[5][2], C[5][5] };
        double dp = P.a * P.d - P.b * P.c;
        if (dp != 0) {
            m2 Pi = { P.d / dp, -P.b / dp, -P.c / dp, P.a / dp };
            /* couplings of (w_A, w_B) with (psi_A, psi_B) */
            m2 Q = { C[1][2], C[1][5], C[4][2], C[4][5] };
            if (m2norm(Q) * m2norm(Q) * m2norm(Pi) <= TF_TMM_GROWTH * scale) {
                m2 U = m2mul(m2mul(Q, Pi), m2t(Q));
                double o = 0.5 * (U.b + U.c);
                C[1][1] -= U.a; C[4][4] -= U.d;
                C[1][4] -= o; C[4][1] -= o;
                for (int i = 0; i < 6; i++) C[2][i] = C[i][2] = C[5][i] = C[i][5] = 0;
                pivacc_add(acc, dp, m2neg(P, dp));
                psi_ok[0] = psi_ok[1] = 1;
                return;
            }
        }
    }
    for (int e = 0; e < 2; e++) {
        if (!pin[e]) continue;
        int r = e ? 5 : 2;
        double p = C[r][r];
        if (!(p != 0)) continue;
        double big = 0;
        for (int i = 0; i < 4; i++)
            if (bi[i] != r && fabs(C[r][bi[i]]) > big) big = fabs(C[r][bi[i]]);
        if (big * big / fabs(p) > TF_TMM_GROWTH * scale) continue;
        /* C -= c c^T / p over the bending rows, then clear row/col r */
        double cv[6];
        for (int i = 0; i < 6; i++) cv[i] = C[i][r];
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                if (bi[i] != r && bi[j] != r) C[bi[i]][bi[j]] -= cv[bi[i]] * cv[bi[j]] / p;
        for (int i = 0; i < 6; i++) C[r][i] = C[i][r] = 0;
        pivacc_add(acc, p, p < 0);
        psi_ok[e] = 1;
    }
}

/* Transverse end block of a whole pinned-pinned Euler-Bernoulli member
 * (both end moments zero), over (w_A, w_B): D_AA = D_BB = (EI b^3/2)(cot x -
 * coth x), D_AB = (EI b^3/2)(1/sinh x - 1/sin x), x = b L.  Both vanish in
 * statics (the member's rigid rotation is a mechanism) and tend to the rigid
 * mass terms -mu omega^2 L (1/3, 1/6); condensed from the segments they come
 * out as small differences of O(EI/h^3) entries (losing eps EI/h^3, which is
 * what soft mechanism modes feel), so they are written here without
 * cancellation: numerators cos x sinh x - sin x cosh x =
 * sum_k (-1)^(k+1) 4^(k+1) x^(4k+3)/(4k+3)! and sin x - sinh x =
 * -2 sum_k x^(4k+3)/(4k+3)! by their series for x <= 1. */
static void pinned_member(const tf_beam *b, double om, double L, double *daa, double *dab)
{
    double beta = tf_beam_beta(b, om), x = beta * L;
    if (!(x > 0)) {
        *daa = *dab = 0;
        return;
    }
    double n1, n2;
    if (x <= 1.0) {
        double x4 = x * x * x * x, t = x * x * x / 6.0; /* x^(4k+3)/(4k+3)! */
        double s1 = 0, s2 = 0, f4 = 4.0;
        for (int kk = 0; kk < 7; kk++) {
            s1 += (kk % 2 ? f4 : -f4) * t;
            s2 += t;
            double q = 4.0 * kk + 4.0;
            t *= x4 / (q * (q + 1) * (q + 2) * (q + 3));
            f4 *= 4.0;
        }
        n1 = s1;
        n2 = -2.0 * s2;
    } else {
        n1 = cos(x) * sinh(x) - sin(x) * cosh(x);
        n2 = sin(x) - sinh(x);
    }
    double c = 0.5 * b->EI * beta * beta * beta / (sin(x) * sinh(x));
    *daa = c * n1;
    *dab = c * n2;
}


/* Wittrick-Williams J0 of link k's segments at scaled omega om: 0 for
 * Euler-Bernoulli segments within the sizing limits (first clamped-clamped
 * roots beta*h = 4.730, k*h = pi), counted otherwise (Timoshenko segments,
 * or a plan exceeded); 0 for preloaded segments, each certified at the
 * plan's maximum (pre_segments), so at every omega tf_tmm_eval accepts. */
static size_t link_j0(const tmm_link *k, double om)
{
    if (k->pseg) return 0;
    double h = k->L / (double)k->nseg;
    int eb = k->b.kGA == 0 && k->b.rhoI == 0;
    if (!eb || tf_beam_beta(&k->b, om) * h > TF_TMM_SEG_BENDING ||
        tf_beam_kaxial(&k->b, om) * h > TF_TMM_SEG_WAVE)
        return k->nseg * tf_beam_cc_count(&k->b, om, h);
    return 0;
}

/* The segment impedances of link l at scaled om: segment i's is
 * (*S)[i * *sst].  An unloaded link's segments are equal: one impedance,
 * into S0[0] (*sst = 0); a preloaded link's are w->segS (computed when fresh,
 * two consecutive segments at a time from one series, else those of the
 * last call; a constant preload: one, *sst = 0).
 * Returns 0 when a segment's impedance is singular. */
TMM_INLINE int link_impedances(tf_tmm *w, size_t l, double om, int fresh, double (*S0)[6][6],
                           double (**S)[6][6], size_t *sst)
{
    const tmm_link *k = &w->lk[l];
    double h = k->L / (double)k->nseg;
    if (!k->pseg) {
        *S = S0;
        *sst = 0;
        int ok = segment_impedance(&k->b, NULL, om, h, S0[0]);
        if (k->oop) oop_local(S0[0], k->ax);
        return ok;
    }
    double (*P)[6][6] = w->segS + k->soff;
    size_t ns = k->pre[1] == 0 && k->pre[2] == 0 ? 1 : k->nseg;
    *S = P;
    *sst = ns > 1;
    for (size_t i = 0; fresh && i < ns; i += 2) {
        const double *pn = w->segN[k->soff + i];
        int pair = i + 1 < ns;
        if (!(pair ? pair_impedances(&k->b, pn, om, h, P[i], P[i + 1]) : segment_impedance(&k->b, pn, om, h, P[i])))
            return 0;
        if (k->oop) {
            oop_local(P[i], k->ax);
            if (pair) oop_local(P[i + 1], k->ax);
        }
    }
    return 1;
}

/* Pass 1 for link l: its end impedance klink[l] with what can be eliminated
 * eliminated (lcond, lpsi, lke), the eliminated pivots into acc, and what
 * a mode needs into tr (if not NULL). */
TMM_INLINE tf_status condense_link(tf_tmm *w, size_t l, double om, pivacc *acc, const tmm_trace *tr)
{
    const tmm_link *k = &w->lk[l];
    double S0[1][6][6], (*S)[6][6];
    size_t sst;
    if (!link_impedances(w, l, om, 1, S0, &S, &sst)) return TF_ERR_INTERNAL;
    w->lcond[l] = 0;
    w->lpsi[l][0] = w->lpsi[l][1] = 0;
    w->lke[l] = 0;
    double ke, r;
    axial_split(k, om, S[0], &ke, &r);
    if (k->nseg == 1) {
        memcpy(w->klink[l], S[0], sizeof w->klink[l]);
        w->klink[l][0][0] = w->klink[l][3][3] = r;
        w->klink[l][0][3] = w->klink[l][3][0] = 0;
        w->lke[l] = ke;
        w->lcond[l] = LC_FULL;
    } else {
        double *nd = tr ? tr->node + TRACE_REC * ((k->base - w->ndof) / 3) : NULL;
        w->lcond[l] = condense_interior(k, S, sst, ke, r, w->klink[l], &w->lke[l], acc, nd);
        if (w->lcond[l] == LC_NONE) w->lke[l] = 0;
    }
    if (w->lcond[l] != LC_FULL) return TF_OK;
    int pin[2];
    for (int e = 0; e < 2; e++) {
        long g = k->idx[3 * e + 2];
        pin[e] = g >= 0 && w->rotpin[(size_t)g - w->ntrans];
    }
    if (tr) memcpy(tr->kpre + 36 * l, w->klink[l], sizeof w->klink[l]);
    condense_pins(w->klink[l], pin, w->lpsi[l], acc);
    /* pinned-pinned: its transverse block without cancellation, where the
     * stiffness scales are far apart (see TF_TMM_SPREAD; the closed form
     * is the unloaded member's) */
    if ((!w->tident || w->mixed) && !k->oop && w->lpsi[l][0] && w->lpsi[l][1] && k->b.kGA == 0 && k->b.rhoI == 0 &&
        !k->pseg) {
        double daa, dab;
        pinned_member(&k->b, om, k->L, &daa, &dab);
        w->klink[l][1][1] = w->klink[l][4][4] = daa;
        w->klink[l][1][4] = w->klink[l][4][1] = dab;
    }
    return TF_OK;
}

/* Number the unknowns of the joint system: translations, rotations still
 * present (rotslot; -1 for an eliminated pin), interior sections of links
 * that were not condensed (lbase), and last, in the mixed form, the axial
 * force unknowns of the stiff links (lmix; mixneg and mixlog their block's
 * count and log-determinant).  Returns the system's size. */
static size_t number_unknowns(tf_tmm *w)
{
    size_t n = w->ntk, nrot = w->nrot;
    for (size_t r = 0; r < nrot; r++) w->rotslot[r] = -2; /* -2: not seen yet */
    for (size_t l = 0; w->ron && l < w->nlink; l++) /* the run joints' rotations */
        if (w->lk[l].sup >= 0) {
            const tmm_link *k = &w->lk[l];
            for (int e = 0; e < 2; e++)
                if (k->idx[3 * e] >= 0 && w->tcomp[k->idx[3 * e]] < 0)
                    w->rotslot[(size_t)k->idx[3 * e + 2] - w->ntrans] = -1;
        }
    for (size_t l = 0; l < lcount(w); l++)
        for (int e = 0; e < 2; e++) {
            if (lskip(w, l)) break;
            long g = w->lk[l].idx[3 * e + 2];
            if (g < 0) continue;
            size_t r = (size_t)g - w->ntrans;
            if (w->lcond[l] == LC_FULL && w->lpsi[l][e]) w->rotslot[r] = -1;
        }
    for (size_t r = 0; r < nrot; r++)
        if (w->rotslot[r] != -1) w->rotslot[r] = (long)n++;
    for (size_t l = 0; l < lcount(w); l++) {
        w->lbase[l] = n;
        if (lskip(w, l)) continue;
        if (w->lcond[l] == LC_NONE) n += 3 * (w->lk[l].nseg - 1);
        else if (w->lcond[l] == LC_AXIAL) n += 2 * (w->lk[l].nseg - 1);
    }
    /* the mixed form: an axial force unknown for each link whose
     * elongation stiffness is over TF_TMM_MIX_RATIO times its bending
     * scale (mix_scale), last */
    w->mixneg = 0;
    w->mixlog = 0;
    for (size_t l = 0; w->mixed && l < lcount(w); l++) { /* lmix is read in the mixed form only */
        w->lmix[l] = -1;
        if (lskip(w, l)) continue;
        double ke = w->lke[l];
        if (!(ke > TF_TMM_MIX_RATIO * w->lk[l].msc)) continue;
        w->lmix[l] = (long)n++;
        w->mixneg++;
        w->mixlog += w->lk[l].mlsc - log(ke);
    }
    return n;
}

/* E = S with its axial entries zeroed (the bending part of a segment). */
TMM_INLINE void bending_only(double S[6][6], double E[6][6])
{
    memcpy(E, S, 36 * sizeof(double));
    E[0][0] = E[0][3] = E[3][0] = E[3][3] = 0;
}

/* Pass 2 for link l: scatter what is left of it into the system K
 * (Cartesian translations). */
TMM_INLINE tf_status scatter_link(tf_tmm *w, size_t l, double om, ksink *K, int dense)
{
    const tmm_link *k = &w->lk[l];
    endmap ja = w->emap[l][0], jb = w->emap[l][1], in;
    for (int e = 0; e < 2; e++) {
        endmap *em = e ? &jb : &ja;
        long g = k->idx[3 * e + 2];
        em->idx[2] = g < 0 ? -1 : w->rotslot[(size_t)g - w->ntrans];
        for (int i = 0; i < 2; i++)
            if (em->idx[i] >= 0) em->idx[i] = w->tcomp[em->idx[i]];
    }
    if (w->lcond[l] == LC_FULL) {
        add_segment(K, dense, w->klink[l], &ja, &jb);
        return TF_OK;
    }
    double S0[1][6][6], (*S)[6][6];
    size_t sst, ns = k->nseg;
    if (!link_impedances(w, l, om, 0, S0, &S, &sst)) return TF_ERR_INTERNAL;
    if (w->lcond[l] == LC_NONE) {
        add_chain(K, dense, S, sst, ns, w->lbase[l], &ja, &jb);
        return TF_OK;
    }
    /* LC_AXIAL: the axial remainder at the ends (its elongation part is
     * added in the basis T), the bending chain over interior unknowns
     * (w, psi) at lbase + 2 (node - 1) */
    add_segment(K, dense, w->klink[l], &ja, &jb);
    double SE[6][6], Sb[4][4];
    bending_only(S[0], SE);
    end_map_interior2(w->lbase[l], &in);
    add_segment(K, dense, SE, &ja, &in);
    static const int bi[4] = { 1, 2, 4, 5 };
    for (size_t sgm = 1; sgm + 1 < ns; sgm++) {
        size_t b = w->lbase[l] + 2 * (sgm - 1);
        if (sgm == 1 || sst) /* the segment's bending block, local */
            for (size_t j = 0; j < 4; j++)
                for (size_t i = 0; i < 4; i++) Sb[j][i] = S[sgm * sst][bi[i]][bi[j]];
        for (size_t j = 0; j < 4; j++)
            for (size_t i = 0; i < 4; i++) kadd(K, dense, b + i, b + j, Sb[j][i]);
    }
    if (sst) bending_only(S[ns - 1], SE);
    end_map_interior2(w->lbase[l] + 2 * (ns - 2), &in);
    add_segment(K, dense, SE, &in, &jb);
    return TF_OK;
}

/* Translations into the basis T (translation_basis): K <- T^T K T on the
 * translation rows and columns (a congruence: same inertia, and the
 * determinant times det(T)^2 = 1), and the springs and masses as
 * KsT - omega^2 MT.  K symmetric, and only its lower triangle is read by
 * the LDL^T (the upper one is left stale from here on). */
static void to_basis(tf_tmm *w, double om2, double *K, size_t n)
{
    size_t nt = w->ntk;
    const double *T = w->T;
    double *tv = w->tvec;
    size_t *nz = w->spx;
    /* the (other, translation) block becomes K_xt T = (T^T K_tx)^T, one
     * pass over the columns j >= nt (skipping those with no entry in the
     * translation rows); the dot products skip the zero entries of K (the
     * same sums: a product with an exact zero adds nothing) */
    for (size_t j = nt; j < n; j++) {
        double *col = K + j * n;
        size_t cnt = 0;
        for (size_t p = 0; p < nt; p++) {
            tv[p] = col[p];
            if (tv[p] != 0) nz[cnt++] = p;
        }
        if (!cnt) continue;
        /* row j of the (other, translation) block = (T^T K_tx[:, j])^T */
        for (size_t i = 0; i < nt; i++) {
            const double *restrict ti = T + nt * i;
            double a = 0;
            for (size_t q = 0; q < cnt; q++) a += ti[nz[q]] * tv[nz[q]];
            K[j + i * n] = a;
        }
    }
    /* K_tt <- T^T K_tt T + KsT - omega^2 MT (lower triangle), as dot
     * products: M1 = K_tt T by rows of K_tt (symmetric, sparse: its nonzero
     * entries of row i at nz[spn[i] ..]) and columns of T, then the entries
     * T[:, i] . M1[j, :] */
    size_t *spn = w->spn;
    spn[0] = 0;
    for (size_t i = 0; i < nt; i++) {
        const double *ki = K + i * n;
        size_t c = spn[i];
        for (size_t p = 0; p < nt; p++)
            if (ki[p] != 0) nz[c++] = p;
        spn[i + 1] = c;
    }
    double *restrict M1 = w->tvec + nt;
    for (size_t j = 0; j < nt; j++) {
        const double *restrict tj = T + nt * j;
        for (size_t i = 0; i < nt; i++) {
            const double *restrict ki = K + i * n; /* column i = row i */
            double a = 0;
            for (size_t q = spn[i]; q < spn[i + 1]; q++) a += ki[nz[q]] * tj[nz[q]];
            M1[i + nt * j] = a; /* (K_tt T)[i, j] */
        }
    }
    for (size_t j = 0; j < nt; j++) {
        double *restrict kj = K + j * n;
        const double *restrict mj = M1 + nt * j; /* (K_tt T)[:, j] */
        const double *restrict ks = w->KsT + nt * j, *restrict ms = w->MT + nt * j;
        for (size_t i = j; i < nt; i++) {
            const double *restrict ti = T + nt * i;
            double a = ks[i] - om2 * ms[i];
            for (size_t p = 0; p < nt; p++) a += ti[p] * mj[p];
            kj[i] = a;
        }
    }
}

/* The sparse sink's (other, translation) entries into the basis T: row o
 * of that block becomes (T^T K_to)^T, gathered per unknown o into
 * w->sprow, then out as triplets (o, i), i < nt. */
static void sparse_basis_rows(tf_tmm *w, ksink *K)
{
    size_t nt = w->ntk, nrow = 0;
    const double *T = w->T;
    for (size_t e = 0; e < K->nx; e++) {
        size_t o = (size_t)K->xo[e], p = (size_t)K->xp[e];
        if (w->spslot[o] < 0) {
            if (nrow == w->spxcap) { K->over = 1; break; }
            w->spslot[o] = (long)nrow;
            memset(w->sprow + nrow * nt, 0, nt * sizeof *w->sprow);
            nrow++;
        }
        double *restrict row = w->sprow + (size_t)w->spslot[o] * nt, v = K->xv[e];
        for (size_t i = 0; i < nt; i++) row[i] += v * T[p + nt * i];
    }
    for (size_t e = 0; e < K->nx; e++) {
        size_t o = (size_t)K->xo[e];
        if (w->spslot[o] < 0) continue;
        const double *row = w->sprow + (size_t)w->spslot[o] * nt;
        for (size_t i = 0; i < nt; i++) ktriplet(K, o, i, row[i]);
        w->spslot[o] = -1;
    }
}

/* The sparse sink's translation block (lower triangle of K->tt) out as
 * triplets. */
static void sparse_basis_block(ksink *K)
{
    const double *tt = K->tt;
    size_t nt = K->nt;
    for (size_t j = 0; j < nt; j++)
        for (size_t i = j; i < nt; i++) ktriplet(K, i, j, tt[i + j * nt]);
}

/* add_points in the mixed form (T the identity): the springs and masses
 * on the diagonal, each condensed link's elongation stiffness as ke g g^T
 * or, for a stiff one, through its axial force unknown (number_unknowns). */
static void add_points_mixed(tf_tmm *w, double om2, ksink *K, int dense)
{
    for (size_t t = 0; t < w->ntrans; t++) {
        double v = w->jk[t] - om2 * w->jmass[t];
        if (v != 0 && w->tcomp[t] >= 0) kadd(K, dense, (size_t)w->tcomp[t], (size_t)w->tcomp[t], v);
    }
    for (size_t l = 0; l < lcount(w); l++) {
        double ke = w->lke[l];
        if (ke == 0 || lskip(w, l)) continue;
        size_t idx[4];
        double g[4];
        size_t c = elong_row(w, l, idx, g);
        if (w->lmix[l] >= 0) {
            size_t p = (size_t)w->lmix[l];
            double sc = w->lk[l].msc;
            kadd(K, dense, p, p, -sc * sc / ke);
            for (size_t a = 0; a < c; a++) {
                kadd(K, dense, p, idx[a], sc * g[a]);
                kadd(K, dense, idx[a], p, sc * g[a]);
            }
            continue;
        }
        for (size_t a = 0; a < c; a++)
            for (size_t b = 0; b < c; b++) kadd(K, dense, idx[a], idx[b], ke * g[a] * g[b]);
    }
}

/* The point terms of the joint system at omega^2 = om2: rotary inertias and
 * springs of the rotations still present; springs and masses of the
 * translations, and the condensed links' elongation stiffnesses
 * sum ke h_l h_l^T (h_l = T^T g_l), in the basis T. */
TMM_INLINE void add_points(tf_tmm *w, double om2, ksink *K, int dense)
{
    /* out of plane: the tilt springs between rotation pairs, Cartesian
     * (at a tilted joint, never interior to a run) */
    for (size_t i = 0; i < w->map->ncoup; i++) {
        size_t a = (size_t)w->tcomp[w->map->cpl[2 * i]], b = (size_t)w->tcomp[w->map->cpl[2 * i + 1]];
        double k = w->map->cpk[i] / (w->F0 * w->L0);
        kadd(K, dense, a, a, k);
        kadd(K, dense, b, b, k);
        kadd(K, dense, a, b, -k);
        kadd(K, dense, b, a, -k);
    }
    for (size_t r = 0; r < w->nrot; r++) {
        if (w->rotslot[r] < 0) continue;
        size_t a = (size_t)w->rotslot[r];
        kadd(K, dense, a, a, w->rkt[r] - om2 * w->rinertia[r]);
    }
    size_t nt = w->ntk;
    if (w->mixed) {
        add_points_mixed(w, om2, K, dense);
        return;
    }
    /* the translation block as a dense array: K's, or the sparse sink's
     * (T not the identity); NULL: sparse triplets */
    double *D = K->K ? K->K : K->tt;
    size_t ld = K->K ? K->n : nt;
    if (!w->tident) {
        to_basis(w, om2, D, ld);
        if (!dense) sparse_basis_rows(w, K);
    } else if (dense) {
        double *Kd = K->K;
        size_t n = K->n;
        for (size_t j = 0; j < nt; j++)
            for (size_t i = 0; i < nt; i++) Kd[i + j * n] += w->KsT[i + nt * j] - om2 * w->MT[i + nt * j];
    } else { /* T = I: KsT and MT are diagonal */
        for (size_t t = 0; t < nt; t++) kadd(K, 0, t, t, w->KsT[t + nt * t] - om2 * w->MT[t + nt * t]);
    }
    size_t *nz = w->spx; /* the nonzero entries of h (the same sums: a zero adds nothing) */
    for (size_t l = 0; l < lcount(w); l++) {
        double ke = w->lke[l];
        if (ke == 0 || lskip(w, l)) continue;
        const double *h = w->H + l * w->ntrans;
        size_t cnt = 0;
        for (size_t j = 0; j < nt; j++)
            if (h[j] != 0) nz[cnt++] = j;
        for (size_t q = 0; q < cnt; q++) { /* lower triangle */
            size_t j = nz[q];
            double a = ke * h[j];
            if (!dense && !D) {
                for (size_t r = q; r < cnt; r++) kadd_sparse(K, nz[r], j, a * h[nz[r]]);
                continue;
            }
            double *restrict kj = D + j * ld;
            for (size_t r = q; r < cnt; r++) kj[nz[r]] += a * h[nz[r]];
        }
    }
    if (!dense && K->tt) sparse_basis_block(K);
}

/* The storage of the joint system of n unknowns: dense (w->K, cleared)
 * when it fits and is asked for (tf_tmm_set_factor; AUTO: up to
 * TF_TMM_SPARSE_MIN unknowns, TF_TMM_DENSE_BASIS while T is not the
 * identity, or a plan without sparse room), else the
 * sparse triplets (with the translation block, cleared, while T is not the
 * identity).  TF_ERR_INTERNAL when the plan has room for neither. */
static tf_status sink_open(tf_tmm *w, size_t n, ksink *K)
{
    memset(K, 0, sizeof *K);
    int dense = w->fmode != TF_TMM_FACTOR_SPARSE && n <= w->cap &&
                (w->fmode == TF_TMM_FACTOR_DENSE || !w->sp_on || n <= TF_TMM_SPARSE_MIN ||
                 (!w->tident && n <= TF_TMM_DENSE_BASIS));
    if (dense) {
        K->K = w->K;
        K->n = n;
        memset(w->K, 0, n * n * sizeof *w->K);
        return TF_OK;
    }
    if (!w->sp_on) return TF_ERR_INTERNAL;
    K->ir = w->spi;
    K->jc = w->spj;
    K->v = w->spv;
    K->cap = w->spcap;
    K->nt = w->ntk;
    if (!w->tident) {
        K->tt = w->sptt;
        K->xo = w->spxo;
        K->xp = w->spxp;
        K->xv = w->spxv;
        K->xcap = w->spxn;
        memset(K->tt, 0, K->nt * K->nt * sizeof *K->tt);
    }
    return TF_OK;
}

/* Assemble the joint system at scaled omega om (dense into w->K, or
 * sparse: sink_open; w->sp_last says which, w->spnnz its triplets), with
 * link-internal unknowns condensed where that is safe: *nout = its size,
 * *j0out = the segments' own clamped-clamped count, acc = the eliminated
 * pivots; tr (NULL in tf_tmm_eval) records what a mode shape needs. */
static tf_status assemble_condensed(tf_tmm *w, double om, size_t *j0out, size_t *nout, pivacc *acc,
                                    const tmm_trace *tr)
{
    size_t j0 = 0;
    for (size_t l = 0; l < lcount(w); l++) {
        if (lskip(w, l)) continue;
        tf_status st = condense_link(w, l, om, acc, tr);
        if (st != TF_OK) return st;
        j0 += link_j0(&w->lk[l], om);
    }
    size_t n = number_unknowns(w);
    ksink K;
    tf_status st = sink_open(w, n, &K);
    if (st != TF_OK) return st;
    int dense = K.K != NULL;
    for (size_t l = 0; l < lcount(w); l++) {
        if (lskip(w, l)) continue;
        st = dense ? scatter_link(w, l, om, &K, 1) : scatter_link(w, l, om, &K, 0);
        if (st != TF_OK) return st;
    }
    if (dense) add_points(w, om * om, &K, 1);
    else add_points(w, om * om, &K, 0);
    if (K.over) return TF_ERR_INTERNAL;
    w->sp_last = !K.K;
    w->spnnz = K.nnz;
    *nout = n;
    *j0out = j0;
    return TF_OK;
}

/* Factor the assembled n x n joint system (tf_la_ldlt_inertia, or
 * tf_sp_factor when it was assembled sparse), its cost counted against the
 * work limit first (TF_ERR_LIMIT, nothing done, once it would pass it):
 * n^3 / 3 dense; sparse, the operations of the last sparse factorisation
 * as the estimate, then MUMPS's own count. */
static tf_status factor_whole(tf_tmm *w, size_t n, size_t *neg, int *sign, double *logabs)
{
    if (w->sp_last) {
        if (w->flops + w->sp_flops > w->flops_max) return TF_ERR_LIMIT;
        double fl = 0;
        tf_status st = tf_sp_factor(w->sp, n, w->spnnz, w->spi, w->spj, w->spv, neg, sign, logabs, &fl);
        if (st != TF_OK) return st;
        w->flops += fl;
        w->sp_flops = fl;
        return TF_OK;
    }
    double cost = (double)n * (double)n * (double)n / 3.0;
    if (w->flops + cost > w->flops_max) return TF_ERR_LIMIT;
    w->flops += cost;
    return tf_la_ldlt_inertia(n, w->K, n, w->ipiv, w->work, w->lwork, neg, sign, logabs);
}

/* ... and the count and determinant of the joint system proper: those of
 * the mixed form's axial force block (mixneg negative diagonal entries,
 * log |product| mixlog) taken out. */
static tf_status factor(tf_tmm *w, size_t n, size_t *neg, int *sign, double *logabs)
{
    tf_status st = factor_whole(w, n, neg, sign, logabs);
    if (st != TF_OK || !w->mixneg) return st;
    if (*neg < w->mixneg) return TF_ERR_NUMERIC; /* cannot be: the force block's own pivots */
    *neg -= w->mixneg;
    if (w->mixneg & 1) *sign = -*sign;
    *logabs -= w->mixlog;
    return TF_OK;
}

/* Solve with the factors of the last factor(): b (n doubles) becomes x. */
static tf_status solve(const tf_tmm *w, size_t n, double *b)
{
    if (w->sp_last) return tf_sp_solve(w->sp, b);
    return tf_la_ldlt_solve(n, w->K, n, w->ipiv, b);
}

tf_status tf_tmm_eval(tf_tmm *w, double omega, size_t *count, int *sign, double *logabs)
{
    double om = omega * w->t0;
    if (!(om >= 0) || om > w->plan_max * (1 + 1e-12))
        return TF_ERR_INTERNAL;
    basis_fresh(w);
    size_t n = 0, j0 = 0;
    pivacc acc = { 0, 1, 1.0, 0 };
    tf_status ast = assemble_condensed(w, om, &j0, &n, &acc, NULL);
    if (ast != TF_OK) return ast;
    size_t cnt = acc.neg;
    int sg = acc.sign;
    double lg = log(acc.mant) + (double)acc.ex * 0.69314718055994530942;
    if (n) {
        size_t c2;
        int s2;
        double l2;
        tf_status st = factor(w, n, &c2, &s2, &l2);
        if (st != TF_OK) return st;
        cnt += c2;
        sg *= s2;
        lg += l2;
    }
    if (count) *count = cnt + j0;
    if (sign) *sign = sg;
    if (logabs) *logabs = lg;
    return TF_OK;
}

/* ---- mode shapes ----------------------------------------------------------- *
 *
 * The null vector of the condensed joint system (the one tf_tmm_eval
 * factors) by inverse iteration with its LDL^T factors, then what the
 * condensation eliminated, by back-substitution: the joint translations
 * q = T q' (stiff/soft basis), the pinned end rotations (their own rows of
 * the link's end impedance, zero moment), and the interior sections of the
 * condensed links (the eliminations of condense_interior undone in reverse
 * order, from end B to end A).  The Schur complement's null vector extends
 * to the full system's exactly this way.  w->mode ends up holding every
 * unknown of the uncondensed system: joint unknowns (dofmap.h order), then
 * 3 per interior section of each link from its k->base. */

/* The mode-time buffers for the current plan (allocated here, never in
 * tf_tmm_eval). */
static tf_status mode_buffers(tf_tmm *w)
{
    size_t n = w->ntot + mix_max(w), nsec = (w->ntot - w->ndof) / 3;
    if (w->modecap >= n && w->mode) return TF_OK;
    double *p = realloc_array(w->mode, n ? n : 1, 1, sizeof *p);
    if (!p) return TF_ERR_NOMEM;
    w->mode = p;
    p = realloc_array(w->cmode, n ? n : 1, 1, sizeof *p);
    if (!p) return TF_ERR_NOMEM;
    w->cmode = p;
    p = realloc_array(w->ktrace, nsec ? nsec : 1, TRACE_REC, sizeof *p);
    if (!p) return TF_ERR_NOMEM;
    w->ktrace = p;
    w->modecap = n;
    return TF_OK;
}

/* Three steps of inverse iteration on the factored n x n system in w->K,
 * from a fixed start vector; v normalised to a largest entry of 1. */
/* In the L D L^T factors of an exactly singular matrix (dsytrf, lower: D's
 * 1x1 pivots on the diagonal where ipiv > 0), replace each zero 1x1 pivot
 * by DBL_EPSILON times the largest |pivot|.  Returns 0 when a 2x2 pivot
 * block is the singular one (left as it is). */
static int regularise_zero_pivots(double *K, size_t n, const int *ipiv)
{
    double big = 0;
    for (size_t k = 0; k < n; k++)
        if (fabs(K[k * (n + 1)]) > big) big = fabs(K[k * (n + 1)]);
    int ok = 1;
    for (size_t k = 0; k < n;) {
        if (ipiv[k] > 0) {
            if (K[k * (n + 1)] == 0) K[k * (n + 1)] = DBL_EPSILON * (big > 0 ? big : 1.0);
            k += 1;
        } else {
            double a = K[k * (n + 1)], b = K[k + 1 + k * n], c = K[(k + 1) * (n + 1)];
            if (a * c - b * b == 0) ok = 0;
            k += 2;
        }
    }
    return ok;
}

static tf_status inverse_iteration(const tf_tmm *w, size_t n, double *v)
{
    for (size_t i = 0; i < n; i++) v[i] = 1.0 + 0.25 * sin(1.0 + (double)i);
    for (int it = 0; it < 3; it++) {
        tf_status st = solve(w, n, v);
        if (st != TF_OK) return st;
        double big = 0;
        for (size_t i = 0; i < n; i++)
            if (fabs(v[i]) > big) big = fabs(v[i]);
        if (!(big > 0) || !isfinite(big)) return TF_ERR_NUMERIC;
        for (size_t i = 0; i < n; i++) v[i] /= big;
    }
    return TF_OK;
}

/* Local displacement (u, w, psi) of one end of a segment from the vector x
 * of the unknowns (the mode, or the static solution). */
static void end_disp(const double *x, const endmap *em, double d[3])
{
    double q[3];
    for (int i = 0; i < 3; i++) q[i] = em->idx[i] >= 0 ? x[em->idx[i]] : 0.0;
    for (int i = 0; i < 3; i++) {
        double acc = 0;
        for (int j = 0; j < 3; j++) acc += em->B[i][j] * q[j];
        d[i] = acc;
    }
}

/* The pinned end rotations condense_pins eliminated from link l: the rows
 * psi of its end impedance C before that (kpre) say the end moments are
 * the loads fp there (NULL: zero, a mode), C[E][E] psi_E = fp_E -
 * C[E][rest] d_rest over the bending unknowns (w_A, psi_A, w_B, psi_B).
 * Updates dA[2], dB[2] and x (the vector of every joint unknown). */
static void mode_pins(const tf_tmm *w, size_t l, const double *kpre, const double fp[2], double *x,
                      double dA[3], double dB[3])
{
    const tmm_link *k = &w->lk[l];
    double C[6][6], d[6] = { dA[0], dA[1], dA[2], dB[0], dB[1], dB[2] };
    memcpy(C, kpre, sizeof C);
    /* right-hand sides over the unknowns that are not eliminated */
    double g[2] = { fp ? fp[0] : 0.0, fp ? fp[1] : 0.0 };
    static const int bi[4] = { 1, 2, 4, 5 };
    for (int e = 0; e < 2; e++) {
        if (!w->lpsi[l][e]) continue;
        int r = e ? 5 : 2;
        for (int j = 0; j < 4; j++) {
            int c = bi[j];
            if ((c == 2 && w->lpsi[l][0]) || (c == 5 && w->lpsi[l][1])) continue;
            g[e] -= C[r][c] * d[c];
        }
    }
    if (w->lpsi[l][0] && w->lpsi[l][1]) {
        double a = C[2][2], b = C[2][5], c = C[5][2], dd = C[5][5], det = a * dd - b * c;
        d[2] = (dd * g[0] - b * g[1]) / det;
        d[5] = (a * g[1] - c * g[0]) / det;
    } else if (w->lpsi[l][0]) {
        d[2] = g[0] / C[2][2];
    } else {
        d[5] = g[1] / C[5][5];
    }
    for (int e = 0; e < 2; e++) {
        if (!w->lpsi[l][e]) continue;
        x[k->idx[3 * e + 2]] = d[3 * e + 2];
    }
    dA[2] = d[2];
    dB[2] = d[5];
}

/* The interior sections of link l at scaled omega om (the assembly's: a
 * preloaded link's segment impedances are those it left in w->segS), from
 * its end displacements dA, dB (local) and the condensed vector v. */
static tf_status mode_interior(tf_tmm *w, size_t l, double om, const double *v, const double *node,
                               const double dA[3], const double dB[3])
{
    const tmm_link *k = &w->lk[l];
    size_t ns = k->nseg;
    double *x = w->mode + k->base; /* section i (1 .. ns-1) at x + 3 (i - 1) */
    if (w->lcond[l] == LC_NONE) {
        memcpy(x, v + w->lbase[l], 3 * (ns - 1) * sizeof *x);
        return TF_OK;
    }
    double S0[1][6][6], (*S)[6][6], ke, r;
    size_t sst;
    if (!link_impedances(w, l, om, 0, S0, &S, &sst)) return TF_ERR_NUMERIC;
    axial_split(k, om, S[0], &ke, &r);
    /* axial: section i's row -KE_i u_A + p_i u_i - ke u_(i+1) = 0 */
    double ur = dB[0];
    for (size_t i = ns - 1; i >= 1; i--) {
        const double *t = node + TRACE_REC * (i - 1);
        ur = (t[0] * dA[0] + ke * ur) / t[1];
        x[3 * (i - 1)] = ur;
    }
    if (w->lcond[l] == LC_AXIAL) {
        for (size_t i = 1; i < ns; i++) {
            x[3 * (i - 1) + 1] = v[w->lbase[l] + 2 * (i - 1)];
            x[3 * (i - 1) + 2] = v[w->lbase[l] + 2 * (i - 1) + 1];
        }
        return TF_OK;
    }
    /* bending: section i's row BY_i^T d_A + P_i d_i + Y_i d_(i+1) = 0, Y_i
     * the coupling block of segment i (from section i to i + 1) */
    double dr0 = dB[1], dr1 = dB[2];
    for (size_t i = ns - 1; i >= 1; i--) {
        double (*Si)[6] = S[i * sst];
        double Y[4] = { Si[1][4], Si[1][5], Si[2][4], Si[2][5] };
        const double *by = node + TRACE_REC * (i - 1) + 2, *pi = by + 4;
        double g0 = by[0] * dA[1] + by[2] * dA[2] + Y[0] * dr0 + Y[1] * dr1;
        double g1 = by[1] * dA[1] + by[3] * dA[2] + Y[2] * dr0 + Y[3] * dr1;
        double n0 = -(pi[0] * g0 + pi[1] * g1), n1 = -(pi[2] * g0 + pi[3] * g1);
        x[3 * (i - 1) + 1] = dr0 = n0;
        x[3 * (i - 1) + 2] = dr1 = n1;
    }
    return TF_OK;
}

static tf_status mode_state_scaled(const tf_tmm *w, size_t link, double s, double out[6]);

/* Out of plane: the unknowns (r0, r1, w) of the joint at the start of
 * run link lq's end e from the run link k's local displacements d in the
 * beam's order (phi, w_z, psi_z): d in the assembly's local order
 * (phi, psi_z, w_z) is B (r0, r1, w), B the end map of k's axes on the
 * joint's unknowns (end_map_joint), inverted. */
static void run_joint_oop(const tmm_link *k, const tmm_link *lq, int e, const double d[3], double *x)
{
    tmm_link kj = *k;
    endmap em;
    memcpy(kj.C[0], lq->C[e], sizeof kj.C[0]);
    end_map_joint(&kj, 0, &em);
    double det = em.B[0][0] * em.B[1][1] - em.B[0][1] * em.B[1][0];
    x[lq->idx[3 * e]] = (em.B[1][1] * d[0] - em.B[0][1] * d[2]) / det;
    x[lq->idx[3 * e + 1]] = (em.B[0][0] * d[2] - em.B[1][0] * d[0]) / det;
    x[lq->idx[3 * e + 2]] = d[1] / em.B[2][2];
}

/* The unknowns of the run joints in w->mode: the run link's displacements
 * at their arc lengths (in plane global translations and rotation; out of
 * plane the rotation pair and w, run_joint_oop), at scaled om. */
static tf_status mode_run_joints(tf_tmm *w, double om)
{
    double om0 = w->mode_om;
    w->mode_om = om;
    for (size_t i = 0; i < w->nsup; i++) {
        size_t sl = w->nlink + i;
        const tmm_link *k = &w->lk[sl];
        for (size_t q = 1; q < k->rcount; q++) {
            const tmm_link *lq = &w->lk[w->rlink[k->rfirst + q]];
            int e = w->rrev[k->rfirst + q];
            double st[6];
            tf_status r = mode_state_scaled(w, sl, w->rpos[k->rfirst + q], st);
            if (r != TF_OK) return r;
            if (k->oop) {
                run_joint_oop(k, lq, e, st, w->mode);
                continue;
            }
            w->mode[lq->idx[3 * e]] = k->c * st[0] - k->s * st[1];
            w->mode[lq->idx[3 * e + 1]] = k->s * st[0] + k->c * st[1];
            w->mode[lq->idx[3 * e + 2]] = st[2];
        }
    }
    w->mode_om = om0;
    return TF_OK;
}

/* The whole mode in w->mode from the condensed null vector v (size of the
 * condensed system), assembled at scaled omega om with trace tr. */
static tf_status mode_expand(tf_tmm *w, double om, const double *v, const tmm_trace *tr)
{
    size_t nt = w->ntrans, nk = w->ntk;
    double *x = w->mode;
    for (size_t t = 0; t < nt; t++) { /* q = T q'; a run joint's from mode_run_joints */
        double s = 0;
        long a = w->tcomp[t];
        if (a >= 0 && w->tident) s = v[a];
        else if (a >= 0)
            for (size_t q = 0; q < nk; q++) s += w->T[(size_t)a + nk * q] * v[q];
        x[t] = s;
    }
    for (size_t r = 0; r < w->nrot; r++) x[nt + r] = w->rotslot[r] >= 0 ? v[w->rotslot[r]] : 0.0;
    for (size_t l = 0; l < lcount(w); l++) {
        if (lskip(w, l)) continue;
        double dA[3], dB[3];
        end_disp(x, &w->emap[l][0], dA);
        end_disp(x, &w->emap[l][1], dB);
        if (w->lcond[l] == LC_FULL && (w->lpsi[l][0] || w->lpsi[l][1]))
            mode_pins(w, l, tr->kpre + 36 * l, NULL, x, dA, dB);
        if (w->lk[l].nseg < 2) continue;
        const double *nd = tr->node + TRACE_REC * ((w->lk[l].base - w->ndof) / 3);
        tf_status st = mode_interior(w, l, om, v, nd, dA, dB);
        if (st != TF_OK) return st;
    }
    return w->ron ? mode_run_joints(w, om) : TF_OK;
}

tf_status tf_tmm_mode(tf_tmm *w, double omega)
{
    double om = omega * w->t0;
    if (!(om > 0) || om > w->plan_max * (1 + 1e-12)) return TF_ERR_INTERNAL;
    basis_fresh(w);
    tf_status st = mode_buffers(w);
    if (st != TF_OK) return st;
    w->mode_om = om;
    w->mode_plan = w->plan_max;
    if (w->ntot == 0) return TF_OK;
    tmm_trace tr = { w->kpre, w->ktrace };
    /* D is singular at the root up to rounding.  A 1x1 pivot that came out
     * exactly zero is replaced by eps times the largest pivot (inverse
     * iteration then gives the null vector); a singular 2x2 pivot block
     * steps off the root, by 1e-15, 1e-13 and 1e-11 relative (the shape
     * moves by the square of that). */
    static const double step[4] = { 0.0, 1e-15, 1e-13, 1e-11 };
    for (int attempt = 0; attempt < 4; attempt++) {
        double omt = om * (1 + step[attempt]);
        size_t j0, n, cnt;
        int sg;
        double lg;
        pivacc acc = { 0, 1, 1.0, 0 };
        st = assemble_condensed(w, omt, &j0, &n, &acc, &tr);
        if (st != TF_OK) return st;
        if (n == 0) return TF_ERR_NUMERIC; /* no joint system left: no null vector */
        st = factor(w, n, &cnt, &sg, &lg);
        if (st != TF_OK) return st;
        if (sg == 0 && (w->sp_last || !regularise_zero_pivots(w->K, n, w->ipiv))) continue;
        if (inverse_iteration(w, n, w->cmode) == TF_OK) return mode_expand(w, omt, w->cmode, &tr);
    }
    return TF_ERR_NUMERIC;
}

/* The state (u, w, psi, N, T, M) of the mode at scaled arc length s of
 * link l, scaled, link axes: that of the segment holding s at its start
 * (displacements from the mode vector, section forces from the segment
 * impedance) carried by the field matrix to s. */
static tf_status mode_state_scaled(const tf_tmm *w, size_t link, double s, double out[6])
{
    const tmm_link *k = &w->lk[link];
    if (w->ron && link < w->nlink && k->sup >= 0) {
        /* a link of a run in force: the member's state there, in the
         * link's axes.  Where it runs from its end B they are turned by pi
         * about e_z (e_l and e_n change sign, e_z and ds = -ds' too): in
         * plane u, w and M change sign; out of plane (phi = e_l . r,
         * w_z, psi_z = dw_z/ds) the twist, the slope and the shear T
         * (M' = -T), while w_z, the torque and M (psi' = M/EI) stay */
        size_t q = k->rk;
        double sc = s < 0 ? 0 : s > k->L ? k->L : s;
        tf_status r = mode_state_scaled(w, (size_t)k->sup, w->rpos[q] + (w->rrev[q] ? k->L - sc : sc), out);
        if (r == TF_OK && w->rrev[q]) {
            static const int flip[2][3] = { { 0, 1, 5 }, { 0, 2, 4 } };
            for (int i = 0; i < 3; i++) out[flip[k->oop][i]] = -out[flip[k->oop][i]];
        }
        return r;
    }
    double h = k->L / (double)k->nseg;
    if (s < 0) s = 0;
    if (s > k->L) s = k->L;
    size_t j = (size_t)floor(s / h);
    if (j >= k->nseg) j = k->nseg - 1;
    double x = s - (double)j * h;
    endmap L, R;
    if (j == 0) end_map_joint(k, 0, &L);
    else end_map_interior(k->base + 3 * (j - 1), &L);
    if (j + 1 == k->nseg) end_map_joint(k, 1, &R);
    else end_map_interior(k->base + 3 * j, &R);
    double dl[3], dr[3];
    end_disp(w->mode, &L, dl);
    end_disp(w->mode, &R, dr);
    if (k->oop) { /* the assembly's local order (phi, psi_z, w_z) to the beam's (oop_local) */
        double t = dl[1]; dl[1] = dl[2]; dl[2] = t;
        t = dr[1]; dr[1] = dr[2]; dr[2] = t;
    }
    /* forces applied ON the segment at its left end, then the state there */
    const double *pn = k->pseg ? w->segN[k->soff + j] : NULL;
    double S[6][6];
    if (!segment_impedance(&k->b, pn, w->mode_om, h, S)) return TF_ERR_NUMERIC;
    double st0[6];
    for (int i = 0; i < 3; i++) {
        double p = 0;
        for (int c = 0; c < 3; c++) p += S[i][c] * dl[c] + S[i][3 + c] * dr[c];
        st0[i] = dl[i];
        st0[3 + i] = -p; /* section resultant = minus the force applied at A */
    }
    double F[36];
    if (pn) tf_beam_field_pre(&k->b, pn, w->mode_om, x, F);
    else tf_beam_field(&k->b, w->mode_om, x, F);
    for (int r = 0; r < 6; r++) {
        double acc = 0;
        for (int c = 0; c < 6; c++) acc += F[r + 6 * c] * st0[c];
        out[r] = acc;
    }
    return TF_OK;
}

static int mode_ready(const tf_tmm *w) { return w->mode && w->mode_plan == w->plan_max; }

tf_status tf_tmm_mode_displacement(const tf_tmm *w, size_t link, double s_m, double *dx, double *dy)
{
    if (link >= w->nlink || !mode_ready(w) || w->plane) return TF_ERR_INTERNAL;
    const tmm_link *k = &w->lk[link];
    double st[6];
    tf_status r = mode_state_scaled(w, link, s_m / w->L0, st);
    if (r != TF_OK) return r;
    *dx = (k->c * st[0] - k->s * st[1]) * w->L0;
    *dy = (k->s * st[0] + k->c * st[1]) * w->L0;
    return TF_OK;
}

tf_status tf_tmm_mode_state(const tf_tmm *w, size_t link, double s_m, double state[6])
{
    if (link >= w->nlink || !mode_ready(w)) return TF_ERR_INTERNAL;
    double st[6];
    tf_status r = mode_state_scaled(w, link, s_m / w->L0, st);
    if (r != TF_OK) return r;
    /* out of plane: the twist is an angle, the torque the torsional
     * impedance's (ax times the beam's axial force: tf_model_beam_oop) */
    const tmm_link *k = &w->lk[link];
    state[0] = k->oop ? st[0] : st[0] * w->L0;
    state[1] = st[1] * w->L0;
    state[2] = st[2];
    state[3] = k->oop ? k->ax * st[3] * w->F0 * w->L0 : st[3] * w->F0;
    state[4] = st[4] * w->F0;
    state[5] = st[5] * w->F0 * w->L0;
    return TF_OK;
}

size_t tf_tmm_mode_segments(const tf_tmm *w, size_t link)
{
    if (link >= w->nlink) return 0;
    const tmm_link *k = &w->lk[link];
    if (!w->ron || k->sup < 0) return k->nseg;
    const tmm_link *r = &w->lk[k->sup]; /* pieces of a run link's segments */
    double n = ceil(k->L * (double)r->nseg / r->L);
    return n >= 1 ? (size_t)n : 1;
}

tf_status tf_tmm_mode_joints(const tf_tmm *w, double *q)
{
    if (!mode_ready(w)) return TF_ERR_INTERNAL;
    /* out of plane the translation place holds rotations, the rotation place w */
    for (size_t i = 0; i < w->ndof; i++) q[i] = (i < w->ntrans) != (w->plane != 0) ? w->mode[i] * w->L0 : w->mode[i];
    return TF_OK;
}

/* ---- static solve (tf_tmm_static) ------------------------------------------ *
 *
 * The omega = 0 system of tf_tmm_eval (one segment per link), K q = f with
 * f the joint loads minus the fixed-end forces P of every link (the forces
 * that hold the link, clamped at both ends, under its distributed loads:
 * the member's particular solution), condensed and transformed exactly
 * like K.  With q solved, a link's end forces are K_l d + P (d its end
 * displacements), exact to roundoff since the particular solution of a
 * polynomial load is exact. */

/* Fixed-end forces of link k (scaled) under the local loads q_x = ax + bx s,
 * q_y = ay + by s (scaled): the forces applied ON the member, clamped at
 * both ends, in the order of its impedance (u_A, w_A, psi_A, u_B, w_B,
 * psi_B).  The member's equations (beam.h, omega = 0): N' = -q_x,
 * u' = N/EA; T' = -q_y, M' = -T, psi' = M/EI, w' = psi + T/kGA; with
 * u = w = psi = 0 at both ends.  With phi = 12 EI/(kGA L^2) (0 for
 * Euler-Bernoulli):
 *   N(0) = ax L/2 + bx L^2/6,             N(L) = -ax L/2 - bx L^2/3,
 *   T(0) = ay L/2 + by L^2 (18 + 20 phi)/(120 (1 + phi)),
 *   T(L) = -ay L/2 - by L^2 (42 + 40 phi)/(120 (1 + phi)),
 *   M(0) = ay L^2/12 + by L^3 (4 + 5 phi)/(120 (1 + phi)),
 *   M(L) = ay L^2/12 + by L^3 (6 + 5 phi)/(120 (1 + phi))
 * (the two conditions psi(L) = 0: integral M = 0, and w(L) = 0:
 * integral (L - s) M/EI + integral T/kGA = 0; Euler-Bernoulli: the
 * textbook qL/2, qL^2/12 and, for the triangle, 3/20, 7/20, L^2/30,
 * L^2/20); P = -(N, T, M)(0) at A and +(N, T, M)(L) at B. */
static void fixed_end_forces(const tmm_link *k, double ax, double bx, double ay, double by, double P[6])
{
    double L = k->L, L2 = L * L;
    double phi = k->b.kGA > 0 ? 12.0 * k->b.EI / (k->b.kGA * L2) : 0.0;
    double den = 120.0 * (1.0 + phi);
    P[0] = -(0.5 * ax * L + bx * L2 / 6.0);
    P[3] = -(0.5 * ax * L + bx * L2 / 3.0);
    P[1] = -(0.5 * ay * L + by * L2 * (18.0 + 20.0 * phi) / den);
    P[4] = -(0.5 * ay * L + by * L2 * (42.0 + 40.0 * phi) / den);
    P[2] = -(ay * L2 / 12.0 + by * L2 * L * (4.0 + 5.0 * phi) / den);
    P[5] = ay * L2 / 12.0 + by * L2 * L * (6.0 + 5.0 * phi) / den;
}

/* The moment on every rotation entry (scaled) into w->srot: q->mrot, and
 * each joint moment q->mj on the joint's welded group; a ground joint with
 * no welded group passes it to the ground, any other joint with none
 * cannot take it (TF_ERR_CASE). */
static tf_status static_moments(tf_tmm *w, const tf_loadset *q, tf_diag *d)
{
    const tf_model *m = w->m;
    double sc = 1.0 / (w->F0 * w->L0);
    for (size_t r = 0; r < m->topo->nrot; r++) w->srot[r] = q->mrot[r] * sc;
    for (size_t j = 0; j < m->njoint; j++) {
        if (q->mj[j] == 0) continue;
        size_t r = 0;
        while (r < m->topo->nrot && !(m->topo->rot[r].kind == TF_ROT_WELDED && m->topo->rot[r].joint == j)) r++;
        if (r < m->topo->nrot) w->srot[r] += q->mj[j] * sc;
        else if (!m->joint[j].ground && m->topo->active[j])
            return tf_diag_set(d, TF_ERR_CASE, 0,
                               "a moment on joint %s, which has no fixed end to take it",
                               m->joint[j].name);
    }
    return TF_OK;
}

/* kpre of link l, row i, column j (row-major, as klink). */
#define KPRE(w, l, i, j) ((w)->kpre[36 * (l) + 6 * (i) + (j)])

/* Link l's share of the right-hand side f (the joint system's unknowns, as
 * the assembly numbered them): its local loads g = -P (fixed-end forces,
 * kept in w->sfix) plus the moments on its eliminated pinned rotations,
 * those rows folded into the others as condense_pins folded the matrix
 * (g_j - K_jp K_pp^-1 g_p, K the impedance before it, kpre), then B^T g
 * at each end. */
static void static_link_rhs(tf_tmm *w, size_t l, const tf_loadset *q, double *f)
{
    const tmm_link *k = &w->lk[l];
    double *P = w->sfix + 6 * l, g[6];
    double s1 = w->L0 / w->F0, s2 = s1 * w->L0;
    fixed_end_forces(k, q->qx[l][0] * s1, q->qx[l][1] * s2, q->qy[l][0] * s1, q->qy[l][1] * s2, P);
    for (int i = 0; i < 6; i++) g[i] = -P[i];
    int pa = w->lpsi[l][0], pb = w->lpsi[l][1];
    for (int e = 0; e < 2; e++)
        if (w->lpsi[l][e]) g[3 * e + 2] += w->srot[(size_t)k->idx[3 * e + 2] - w->ntrans];
    if (pa && pb) {
        double a = KPRE(w, l, 2, 2), b = KPRE(w, l, 2, 5), c = KPRE(w, l, 5, 2), dd = KPRE(w, l, 5, 5);
        double det = a * dd - b * c;
        double z0 = (dd * g[2] - b * g[5]) / det, z1 = (a * g[5] - c * g[2]) / det;
        g[1] -= KPRE(w, l, 1, 2) * z0 + KPRE(w, l, 1, 5) * z1;
        g[4] -= KPRE(w, l, 4, 2) * z0 + KPRE(w, l, 4, 5) * z1;
        g[2] = g[5] = 0;
    } else if (pa || pb) {
        static const int bi[4] = { 1, 2, 4, 5 };
        int r = pa ? 2 : 5;
        double z = g[r] / KPRE(w, l, r, r);
        for (int i = 0; i < 4; i++)
            if (bi[i] != r) g[bi[i]] -= KPRE(w, l, bi[i], r) * z;
        g[r] = 0;
    }
    for (int e = 0; e < 2; e++) {
        const endmap *em = &w->emap[l][e];
        for (int j = 0; j < 3; j++) {
            long gi = em->idx[j];
            if (gi >= 0 && j == 2) gi = w->rotslot[(size_t)gi - w->ntrans];
            if (gi < 0) continue;
            double a = 0;
            for (int i = 0; i < 3; i++) a += em->B[i][j] * g[3 * e + i];
            f[gi] += a;
        }
    }
}

/* The right-hand side of the condensed n x n joint system into w->srhs:
 * the links' shares, the joint forces on the translation unknowns (a
 * slider: along its guide), the moments on the rotations still present;
 * translations into the basis T (f' = T^T f). */
static void static_rhs(tf_tmm *w, const tf_loadset *q, size_t n)
{
    double *f = w->srhs;
    const tf_dofmap *map = w->map;
    memset(f, 0, (n ? n : 1) * sizeof *f);
    for (size_t l = 0; l < w->nlink; l++) static_link_rhs(w, l, q, f);
    for (size_t j = 0; j < w->m->njoint; j++) {
        size_t t = map->tfirst[j];
        if (t == TF_NONE) continue;
        double fx = q->fx[j] / w->F0, fy = q->fy[j] / w->F0;
        if (map->tcount[j] == 2) {
            f[t] += fx;
            f[t + 1] += fy;
        } else {
            f[t] += fx * map->dir[2 * j] + fy * map->dir[2 * j + 1];
        }
    }
    for (size_t r = 0; r < w->m->topo->nrot; r++)
        if (w->rotslot[r] >= 0) f[w->rotslot[r]] += w->srot[r];
    size_t nt = w->ntrans;
    if (w->tident) return;
    double *tv = w->tvec;
    memcpy(tv, f, nt * sizeof *tv);
    for (size_t i = 0; i < nt; i++) {
        const double *ti = w->T + nt * i;
        double a = 0;
        for (size_t p = 0; p < nt; p++) a += ti[p] * tv[p];
        f[i] = a;
    }
}

/* Link l's end displacements and section resultants (SI) into r from the
 * solution x (every joint unknown, scaled): eliminated pinned rotations
 * first (their rows with their loads), then P = K d + P with the elongation
 * part ke (u_B - u_A) of the axial block apart (axial_split). */
static void static_link_result(tf_tmm *w, size_t l, const tf_loadset *q, double *x, tf_static_link *r)
{
    const tmm_link *k = &w->lk[l];
    const double *P = w->sfix + 6 * l;
    double dA[3], dB[3];
    end_disp(x, &w->emap[l][0], dA);
    end_disp(x, &w->emap[l][1], dB);
    if (w->lpsi[l][0] || w->lpsi[l][1]) {
        double fp[2];
        for (int e = 0; e < 2; e++) {
            long g = k->idx[3 * e + 2];
            fp[e] = -P[3 * e + 2] + (w->lpsi[l][e] ? w->srot[(size_t)g - w->ntrans] : 0.0);
        }
        mode_pins(w, l, w->kpre + 36 * l, fp, x, dA, dB);
    }
    double dd[6] = { dA[0], dA[1], dA[2], dB[0], dB[1], dB[2] }, F[6];
    static const int bi[4] = { 1, 2, 4, 5 };
    for (int i = 0; i < 4; i++) {
        double a = P[bi[i]];
        for (int j = 0; j < 4; j++) a += KPRE(w, l, bi[i], bi[j]) * dd[bi[j]];
        F[bi[i]] = a;
    }
    double el = w->lke[l] * (dB[0] - dA[0]);
    F[0] = -el + KPRE(w, l, 0, 0) * dA[0] + P[0];
    F[3] = el + KPRE(w, l, 3, 3) * dB[0] + P[3];
    double L0 = w->L0, F0 = w->F0;
    for (int e = 0; e < 2; e++) {
        double sg = e ? 1.0 : -1.0; /* resultants: -P at A, +P at B */
        r->d[e][0] = dd[3 * e] * L0;
        r->d[e][1] = dd[3 * e + 1] * L0;
        r->d[e][2] = dd[3 * e + 2];
        r->f[e][0] = sg * F[3 * e] * F0;
        r->f[e][1] = sg * F[3 * e + 1] * F0;
        r->f[e][2] = sg * F[3 * e + 2] * F0 * L0;
    }
    r->n[0] = r->f[0][0];
    r->n[1] = -q->qx[l][0];
    r->n[2] = -0.5 * q->qx[l][1];
}
#undef KPRE

/* Every joint unknown from the solution v of the condensed system (q = T
 * q', rotations still present), then the joints' and links' results. */
static void static_expand(tf_tmm *w, const tf_loadset *q, const double *v, tf_static_result *out)
{
    size_t nt = w->ntrans;
    double *x = w->sx;
    const tf_dofmap *map = w->map;
    for (size_t a = 0; a < nt; a++) {
        double s = 0;
        if (w->tident) s = v[a];
        else
            for (size_t p = 0; p < nt; p++) s += w->T[a + nt * p] * v[p];
        x[a] = s;
    }
    for (size_t r = 0; r < w->nrot; r++) x[nt + r] = w->rotslot[r] >= 0 ? v[w->rotslot[r]] : 0.0;
    for (size_t l = 0; l < w->nlink; l++) static_link_result(w, l, q, x, &out->link[l]);
    for (size_t j = 0; j < w->m->njoint; j++) {
        size_t t = map->tfirst[j];
        out->ux[j] = out->uy[j] = 0;
        if (t == TF_NONE) continue;
        if (map->tcount[j] == 2) {
            out->ux[j] = x[t] * w->L0;
            out->uy[j] = x[t + 1] * w->L0;
        } else {
            out->ux[j] = x[t] * map->dir[2 * j] * w->L0;
            out->uy[j] = x[t] * map->dir[2 * j + 1] * w->L0;
        }
    }
    for (size_t r = 0; r < w->m->topo->nrot; r++) out->rot[r] = x[nt + r];
}

/* Sizes and finiteness of the loads. */
static tf_status static_check(const tf_tmm *w, const tf_loadset *q, const tf_static_result *out,
                              tf_diag *d)
{
    const tf_model *m = w->m;
    if (!q || !out || q->nlink != m->nlink || q->njoint != m->njoint || q->nrot != m->topo->nrot ||
        out->nlink != m->nlink || out->njoint != m->njoint || out->nrot != m->topo->nrot)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tmm: static solve: loads or result not sized for the model");
    int fin = 1;
    for (size_t l = 0; l < m->nlink; l++)
        fin &= isfinite(q->qx[l][0]) && isfinite(q->qx[l][1]) && isfinite(q->qy[l][0]) &&
               isfinite(q->qy[l][1]);
    for (size_t j = 0; j < m->njoint; j++)
        fin &= isfinite(q->fx[j]) && isfinite(q->fy[j]) && isfinite(q->mj[j]);
    for (size_t r = 0; r < m->topo->nrot; r++) fin &= isfinite(q->mrot[r]);
    if (!fin) return tf_diag_set(d, TF_ERR_CASE, 0, "a static load is not finite");
    return TF_OK;
}

/* The static solve proper, with the workspace set and planned at 0. */
static tf_status static_solve(tf_tmm *w, size_t nzero, const tf_loadset *q, tf_static_result *out,
                              tf_diag *d)
{
    size_t n = 0, j0 = 0, neg = 0;
    int sg = 1;
    pivacc acc = { 0, 1, 1.0, 0 };
    tmm_trace tr = { w->kpre, NULL };
    tf_status st = assemble_condensed(w, 0.0, &j0, &n, &acc, &tr);
    if (st != TF_OK) return tf_diag_set(d, st, 0, "tmm: static solve: assembly failed");
    if (nzero == 0 && n > 0) {
        double lg;
        st = factor(w, n, &neg, &sg, &lg);
        if (st == TF_ERR_LIMIT) return tf_diag_set(d, st, 0, "static solve: %s", TF_LIMIT_WORK_TEXT);
        if (st != TF_OK) return tf_diag_set(d, st, 0, "tmm: static solve: factorisation failed");
    }
    neg += acc.neg + j0;
    if (nzero > 0 || neg > 0 || sg == 0) {
        size_t nf = nzero + neg;
        return tf_diag_set(d, TF_ERR_CASE, 0,
                           "the preload needs a model with no zero-frequency mode (%zu found)",
                           nf ? nf : 1);
    }
    static_rhs(w, q, n);
    if (n > 0) {
        st = solve(w, n, w->srhs);
        if (st != TF_OK) return tf_diag_set(d, st, 0, "tmm: static solve: back-substitution failed");
    }
    static_expand(w, q, w->srhs, out);
    return TF_OK;
}

/* The translations are taken in the stiff/soft basis T whatever the spread
 * of the stiffnesses (tforce; the frequency evaluations use it only above
 * TF_TMM_SPREAD): the soft static displacements then carry no error of
 * eps times the spread; the default basis is remade afterwards, so what
 * follows does not depend on the static solve. */
tf_status tf_tmm_static(tf_tmm *w, const tf_config *c, size_t nzero, const tf_loadset *q,
                        tf_static_result *out, tf_diag *d)
{
    return tf_tmm_static_n(w, c, nzero, &q, &out, 1, d);
}

tf_status tf_tmm_static_n(tf_tmm *w, const tf_config *c, size_t nzero, const tf_loadset *const *q,
                          tf_static_result *const *out, size_t nq, tf_diag *d)
{
    tf_status st = TF_OK;
    if (w->plane) return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tmm: the static solution is in plane only");
    for (size_t i = 0; st == TF_OK && i < nq; i++) st = static_check(w, q[i], out[i], d);
    if (st != TF_OK) return st;
    tf_tmm_set_config(w, c);
    int pre = w->pre_on;
    w->pre_on = 0; /* the static solve is of the structure without preload */
    w->norun = 1;  /* nor runs: each link carries its own loads */
    st = tf_tmm_plan(w, 0.0);
    w->norun = 0;
    if (st != TF_OK) {
        w->pre_on = pre;
        return tf_diag_set(d, st, 0, "tmm: static solve: no plan at omega = 0");
    }
    /* the stiff/soft basis whatever the spread: when the default basis is
     * the identity (a spread below TF_TMM_SPREAD), it is kept aside and the
     * forced one made; otherwise the default one is that basis already */
    int forced = w->tident && w->ntrans > 0 && !w->mixed; /* the mixed form needs no basis */
    size_t nt = w->ntrans, nl = w->nlink;
    if (forced) {
        memcpy(w->Tk, w->T, nt * nt * sizeof *w->T);
        memcpy(w->Hk, w->H, nl * nt * sizeof *w->H);
        memcpy(w->KsTk, w->KsT, nt * nt * sizeof *w->KsT);
        memcpy(w->MTk, w->MT, nt * nt * sizeof *w->MT);
        w->tforce = 1;
        if (w->tsv_ok) { /* the SVD of the same rows, made for the default basis */
            memcpy(w->T, w->Tsv, nt * nt * sizeof *w->T);
            w->tident = 0;
            basis_project(w);
        } else {
            translation_basis(w);
        }
    }
    for (size_t i = 0; st == TF_OK && i < nq; i++) {
        st = static_moments(w, q[i], d); /* into w->srot: per load set */
        if (st == TF_OK) st = static_solve(w, nzero, q[i], out[i], d);
    }
    if (forced) {
        w->tforce = 0;
        memcpy(w->T, w->Tk, nt * nt * sizeof *w->T);
        memcpy(w->H, w->Hk, nl * nt * sizeof *w->H);
        memcpy(w->KsT, w->KsTk, nt * nt * sizeof *w->KsT);
        memcpy(w->MT, w->MTk, nt * nt * sizeof *w->MT);
        w->tident = 1;
    }
    w->pre_on = pre;
    if (pre) {
        tf_status ps = tf_tmm_plan(w, 0.0);
        if (ps != TF_OK) w->plan_max = -1.0;
        if (ps != TF_OK && st == TF_OK)
            st = tf_diag_set(d, ps, 0, "tmm: no certified plan at omega = 0 for the preload in force");
    }
    return st;
}
