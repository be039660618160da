/* tmfreq: finite element cross-check (plane frame elements, consistent mass).
 *
 * Element (local axes x along the link from end A to end B, y = x + 90 deg,
 * DOFs d = (u1, w1, theta1, u2, w2, theta2), element length h):
 *
 *   Stiffness in "strain" form, K_e = B^T D B with
 *     delta = u2 - u1                       (elongation, m)
 *     beta  = (w2 - w1)/h                   (chord rotation, rad)
 *     a = theta1 - beta,  b = theta2 - beta (end rotations relative to the chord)
 *     D = diag(EA/h, Kab),
 *     Kab = EI/((1+phi) h) [4+phi 2-phi; 2-phi 4+phi],  phi = 12 EI/(kGA h^2)
 *   (phi = 0: Euler-Bernoulli; phi > 0: the Timoshenko element with
 *   interdependent interpolation, Friedman & Kosmatka, Computers & Structures
 *   47 (1993) 473-481; it reproduces the standard 12, 6h, 4h^2, 2h^2 matrix).
 *   The same strain form computes K v and v^T K v, so a slender member's large
 *   axial stiffness multiplies only its (small) elongation: this is what keeps
 *   the Rayleigh quotient accurate where a dense eigensolver is not.
 *
 *   Consistent mass: axial rho A h/6 [2 1; 1 2]; bending rho A h/420 [156 22h
 *   54 -13h; ...] (Przemieniecki 1968), Timoshenko: Friedman & Kosmatka's
 *   translational mass plus rotary inertia rho I (both reduce to the
 *   Euler-Bernoulli matrices at phi = 0; Euler-Bernoulli links carry no rotary
 *   inertia).
 *
 * Scaling: translations stay in m, rotations are multiplied by the largest
 * link length Lref (so every DOF is a length), K is divided by
 * kref = max EI / Lref^3 (N/m) and M by mref = max rho A * Lref (kg): LAPACK
 * sees O(1) numbers and lambda_scaled = lambda * mref / kref.
 *
 *   Geometric stiffness of a preload N(s) (fem.h): K_g = sum over the
 *   4-point Gauss rule of w_q N(s_q) c_q c_q^T, c_q the gradient of the
 *   slope w'(s_q) = beta + a Na'(s_q) + b Nb'(s_q) with respect to the
 *   element's values (the slopes, like the strains, from differences).
 *   Its products and energy go through those slopes too.
 *
 *   Consistent loads (static solve): axial with the linear bar functions
 *   (closed form), transverse with the element's transverse shape functions
 *   (the same Gauss rule: cubic times linear, exact).
 *
 * One element traversal (sys_scatter) hands every element - its link, its
 * index along the link, its slots (DOF index and coefficient per element
 * DOF) and through the link its matrices - and then every DOF's lumped
 * terms (and springs between two DOFs: the out-of-plane tilt springs)
 * to a target: dense storage, LAPACK band storage, a matrix-vector
 * product, the strain energy form, the DOF graph for the band ordering, or
 * the consistent load vector.  A matrix is one FEM_NMAT entry: its element
 * entries (filled by link_setup; G: its Gauss-point slopes there, the
 * element's piece of N in elem_geo), its lumped terms (sys_lumped; G has
 * none) and its element action (elem_act); assembly and products then take
 * it.  A new element with the same six slots (X, Y, theta at each end) is
 * a new link_setup; one with other slots also a new elem_slots.
 *
 * Eigenproblem (see fem.h): the DOFs renumbered by reverse Cuthill-McKee
 * for a small bandwidth, K and M assembled in band storage; the eigenvalues
 * of the transformed problem M v = mu (K - sigma M) v (dsbgvx, values
 * only), then per cluster block inverse iteration with a banded LU of
 * K - theta M and Rayleigh-Ritz in the strain energy form.
 *
 * Out of plane (fem.h) the same element on the slots (rx, ry, w) at each
 * end: local (twist, w, slope) = R (rx, ry, w) with R = [c s 0; 0 0 1;
 * s -c 0] (link_rot), the twist in the axial place (G J, rho Ip).
 *
 * Kernel: no stdio, never exits.
 */
#include "fem.h"
#include "const.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "dofmap.h"
#include "energy.h"
#include "rigid.h"
#include "tmfreq/shape.h"
#include "tmfreq/config.h"
#include "tmfreq/solver.h"

/* Block inverse iteration steps per cluster of eigenpairs (one band LU of
 * K - theta M each cluster); they stop earlier once the values settle. */
#define FEM_INVIT_STEPS 4
/* A Ritz value of inverse iteration may move from the transformed
 * problem's by at most this many times its roundoff estimate (plus half
 * the cluster width FEM_CLUSTER_REL): farther, the iteration has found a
 * neighbouring eigenvalue. */
#define FEM_REFINE_GUARD 64.0
/* Shifts tried (each 4 times lower) until K + K_g - sigma M is positive
 * definite. */
#define FEM_SHIFT_TRIES 40
/* A refined eigenvalue at or below FEM_ZERO_REL times its rounding level
 * aerr = eps |v|^T |K| |v| (cluster_vectors) is a zero-frequency mode: its
 * strains vanish to the roundoff of v, so refined it comes out near
 * eps aerr; an elastic mode that low would have a roundoff estimate
 * aerr / lambda above 1e8, far beyond what refinement recovers. */
#define FEM_ZERO_REL 1e-8
/* Consecutive eigenvalues closer than this (relative), or within the
 * roundoff level, are refined together as one cluster. */
#define FEM_CLUSTER_REL 1e-6
#define FEM_CLUSTER_MAX 8 /* largest block refined together */

/* The matrices of the system: stiffness, mass, geometric stiffness of the
 * preload.  K and M have the same element entries in every element of a
 * link (the first FEM_NCONST); G's depend on the element's piece of N.
 * Per DOF the lumped terms (springs to ground; joint masses and inertias;
 * G: none). */
enum { FEM_K, FEM_M, FEM_G, FEM_NMAT };
#define FEM_NCONST FEM_G
/* Gauss-Legendre points of the geometric stiffness and the consistent
 * loads: exact to degree 7 (K_g's integrand has degree 6, the loads' 4). */
#define FEM_NGAUSS 4

/* One link: identical elements, matrices in global axes. */
typedef struct {
    double h;       /* element length, m                                  */
    double cs, sn;  /* direction of the link (cos, sin of c->phi)         */
    double ea_h;    /* EA/h / kref, dimensionless (per m^2 of elongation) */
    double kab[3];  /* Kab / kref: (1,1), (1,2), (2,2), m^2/rad^2          */
    double phi;     /* Timoshenko shear parameter (0: Euler-Bernoulli)    */
    int oop;        /* out of plane: slots (rx, ry, w) at each end, local
                     * (twist, w, slope) = (e_l . r, w, -e_n . r)          */
    double e[FEM_NCONST][36]; /* element K / kref and M / mref, global slot
                               * order (X1,Y1,T1,X2,Y2,T2), column-major */
    /* preload (G; zero without one) */
    double npl[3];  /* N(s) / kref = npl0 + npl1 s + npl2 s^2, m (s in m) */
    double gx[FEM_NGAUSS];  /* Gauss abscissae from the element's end A, m */
    double gw[FEM_NGAUSS];  /* their weights times h, m                   */
    double ga[FEM_NGAUSS], gb[FEM_NGAUSS]; /* Na', Nb' there (slope per
                             * unit end rotation relative to the chord)   */
    double gs[FEM_NGAUSS][6]; /* gradient of the slope there with respect to
                             * the global element values                  */
} fem_link;

typedef struct {
    size_t n;         /* DOFs                                              */
    size_t nel;
    size_t nlink;
    size_t rot0;      /* first rotation-entry DOF                          */
    size_t int0;      /* first interior-node DOF                           */
    double Lref;      /* m                                                 */
    double kref;      /* N/m                                               */
    double mref;      /* kg                                                */
    fem_link *lk;     /* nlink                                             */
    size_t *eidx;     /* nlink*nel*6 slot DOF indices (TF_NONE: none)      */
    double *ecoef;    /* same: physical value = coef * scaled DOF          */
    double *lumped[FEM_NMAT]; /* n each: springs / kref, masses / mref; NULL:
                               * none (G)                                 */
    int geo;          /* 1: a preload is given (G in the stiffness)        */
    const double *preload; /* 3 per link, N (see fem.h), or NULL           */
    double *dsc;      /* n: physical value per scaled unit (1 or 1/Lref)   */
    int plane;        /* 0: in plane; 1: out of plane                      */
    tf_dofmap *omap;  /* out of plane: the map (tf_dofmap_build_oop), owned */
    size_t *jdof;     /* out of plane: DOF of each map unknown (TF_NONE: a
                       * tilted joint's own massless pair, condensed)      */
    size_t nspr;      /* springs between two DOFs (K only): out of plane the
                       * tilt springs, the massless joint pairs condensed  */
    size_t *spr;      /* 2 nspr: their DOFs                                */
    double *sprk;     /* nspr: their stiffnesses / (Lref^2 kref)           */
    size_t *iperm;    /* n: position of each DOF in the band ordering      */
    size_t bw;        /* half bandwidth of K and M in that ordering        */
    double lam0;      /* min over the links of EI / (rho A L^4), scaled:
                       * the scale of the lowest elastic eigenvalues       */
} fem_sys;

/* A linear combination sum_k c[k] X_k of the system's matrices. */
typedef struct {
    double c[FEM_NMAT];
} fem_comb;

static const fem_comb FEM_STIFFNESS = {{1.0, 0.0, 0.0}}; /* K alone        */
static const fem_comb FEM_MASS = {{0.0, 1.0, 0.0}};
static const fem_comb FEM_GEOMETRIC = {{0.0, 0.0, 1.0}};

/* The stiffness of the vibration: K, plus G where a preload is given. */
static fem_comb sys_stiffness(const fem_sys *s)
{
    fem_comb c = FEM_STIFFNESS;
    if (s->geo)
        c.c[FEM_G] = 1.0;
    return c;
}

/* ---- small helpers ------------------------------------------------------- */

static int mul_ok(size_t a, size_t b, size_t *out)
{
    if (a != 0 && b > SIZE_MAX / a)
        return 0;
    *out = a * b;
    return 1;
}

static int add_ok(size_t a, size_t b, size_t *out)
{
    if (b > SIZE_MAX - a)
        return 0;
    *out = a + b;
    return 1;
}

/* Zeroed array of count objects of size bytes; NULL when count * size
 * overflows or the allocation fails (callers check every size first). */
static void *alloc_array(size_t count, size_t size)
{
    size_t bytes;
    if (!mul_ok(count ? count : 1, size, &bytes))
        return NULL;
    return calloc(1, bytes);
}

static double dot(size_t n, const double *a, const double *b)
{
    double t = 0.0;
    for (size_t i = 0; i < n; i++)
        t += a[i] * b[i];
    return t;
}

static const char *link_name(const tf_model *m, size_t l)
{
    return m->link[l].name ? m->link[l].name : "?";
}

/* ---- slots: element DOFs -> system DOFs ---------------------------------- */

/* The translation slots (X, Y) of joint j (the model's map of unknowns:
 * a slider's X and Y are one unknown along its guide). */
static void joint_slots(const tf_model *m, size_t j, size_t idx[2], double coef[2])
{
    const tf_dofmap *map = m->topo->dofs;
    size_t nd = map->tcount[j], d0 = map->tfirst[j];
    if (nd == 0) {
        idx[0] = idx[1] = TF_NONE;
        coef[0] = coef[1] = 0.0;
    } else if (nd == 1) {
        idx[0] = idx[1] = d0;
        coef[0] = map->dir[2 * j];
        coef[1] = map->dir[2 * j + 1];
    } else {
        idx[0] = d0;
        idx[1] = d0 + 1;
        coef[0] = coef[1] = 1.0;
    }
}

/* Slots of element e of link l: (X1, Y1, T1, X2, Y2, T2) -> DOF and coefficient.
 * rc: coefficient of a rotation DOF. */
static void elem_slots(const tf_model *m, size_t nel, size_t rot0, size_t int0,
                       size_t l, size_t e, double rc, size_t idx[6], double coef[6])
{
    for (int side = 0; side < 2; side++) {
        size_t node = e + (size_t)side; /* 0..nel along the link */
        size_t *ix = idx + 3 * side;
        double *cf = coef + 3 * side;
        if (node == 0 || node == nel) {
            size_t end = node == 0 ? 0 : 1;
            size_t j = m->link[l].joint[end];
            joint_slots(m, j, ix, cf);
            size_t r = m->topo->end_rot[2 * l + end];
            if (r == TF_NONE) {
                ix[2] = TF_NONE;
                cf[2] = 0.0;
            } else {
                ix[2] = rot0 + r;
                cf[2] = rc;
            }
        } else {
            size_t base = int0 + 3 * (l * (nel - 1) + (node - 1));
            ix[0] = base;
            ix[1] = base + 1;
            ix[2] = base + 2;
            cf[0] = cf[1] = 1.0;
            cf[2] = rc;
        }
    }
}

/* Element values in global axes from a DOF vector. */
static void gather(const size_t ix[6], const double cf[6], const double *v, double g[6])
{
    for (int i = 0; i < 6; i++)
        g[i] = ix[i] == TF_NONE ? 0.0 : cf[i] * v[ix[i]];
}

/* Distinct DOFs of element slots (a slider's X and Y share one). */
static size_t elem_dofs(const size_t ix[6], size_t u[6])
{
    size_t q = 0;
    for (int i = 0; i < 6; i++) {
        if (ix[i] == TF_NONE)
            continue;
        size_t k = 0;
        while (k < q && u[k] != ix[i])
            k++;
        if (k == q)
            u[q++] = ix[i];
    }
    return q;
}

/* ---- element matrices ---------------------------------------------------- */

/* Timoshenko shear parameter 12 EI/(kGA h^2) of an element of length h (m);
 * 0 for a link rigid in shear (Euler-Bernoulli). */
static double shear_phi(const tf_beam *b, double h)
{
    return b->kGA > 0 ? 12.0 * b->EI / (b->kGA * h * h) : 0.0;
}

/* Local stiffness K = B^T D B (order u1 w1 t1 u2 w2 t2), physical units;
 * B rows: delta, a, b.  kab: D's bending block (1,1), (1,2), (2,2). */
static void elem_local_k(double h, double EA, double phi, double EI, double kl[36],
                         double kab[3])
{
    double f = EI / ((1.0 + phi) * h);
    kab[0] = f * (4.0 + phi);
    kab[1] = f * (2.0 - phi);
    kab[2] = f * (4.0 + phi);
    double B[3][6] = {
        {-1.0, 0.0, 0.0, 1.0, 0.0, 0.0},
        {0.0, 1.0 / h, 1.0, 0.0, -1.0 / h, 0.0},
        {0.0, 1.0 / h, 0.0, 0.0, -1.0 / h, 1.0},
    };
    double D[3][3] = {{EA / h, 0.0, 0.0}, {0.0, kab[0], kab[1]}, {0.0, kab[1], kab[2]}};
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0.0;
            for (int p = 0; p < 3; p++)
                for (int q = 0; q < 3; q++)
                    s += B[p][i] * D[p][q] * B[q][j];
            kl[i + 6 * j] = s;
        }
}

/* Local consistent mass (order u1 w1 t1 u2 w2 t2), physical units:
 * mu = rho A (kg/m), rhoI (kg m). */
static void elem_local_m(double h, double mu, double rhoI, double phi, double ml[36])
{
    for (int i = 0; i < 36; i++)
        ml[i] = 0.0;
    /* axial: rho A h / 6 [2 1; 1 2] */
    double ma = mu * h / 6.0;
    ml[0 + 6 * 0] = 2.0 * ma;
    ml[3 + 6 * 3] = 2.0 * ma;
    ml[0 + 6 * 3] = ma;
    ml[3 + 6 * 0] = ma;

    /* bending, on (w1 t1 w2 t2): Friedman & Kosmatka (1993) eq. (23)-(24);
     * phi = 0 gives rho A h/420 [156 22h 54 -13h; 22h 4h^2 13h -3h^2; ...]. */
    double p2 = phi * phi, g = 1.0 + phi;
    double ct = mu * h / (210.0 * g * g);
    double t11 = 70.0 * p2 + 147.0 * phi + 78.0;
    double t12 = (35.0 * p2 + 77.0 * phi + 44.0) * h / 4.0;
    double t13 = 35.0 * p2 + 63.0 * phi + 27.0;
    double t14 = -(35.0 * p2 + 63.0 * phi + 26.0) * h / 4.0;
    double t22 = (7.0 * p2 + 14.0 * phi + 8.0) * h * h / 4.0;
    double t24 = -(7.0 * p2 + 14.0 * phi + 6.0) * h * h / 4.0;
    double mt[4][4] = {
        {t11, t12, t13, t14},
        {t12, t22, -t14, t24},
        {t13, -t14, t11, -t12},
        {t14, t24, -t12, t22},
    };
    /* rotary inertia rho I/(30 (1+phi)^2 h) [36 (3-15phi)h -36 (3-15phi)h; ...] */
    double cr = rhoI / (30.0 * g * g * h);
    double r12 = (3.0 - 15.0 * phi) * h;
    double r22 = (10.0 * p2 + 5.0 * phi + 4.0) * h * h;
    double r24 = (5.0 * p2 - 5.0 * phi - 1.0) * h * h;
    double mr[4][4] = {
        {36.0, r12, -36.0, r12},
        {r12, r22, -r12, r24},
        {-36.0, -r12, 36.0, -r12},
        {r12, r24, -r12, r22},
    };
    static const int map[4] = {1, 2, 4, 5};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            ml[map[i] + 6 * map[j]] = ct * mt[i][j] + cr * mr[i][j];
}

/* Transverse shape functions on (w1, t1, w2, t2), xi in [0, 1]
 * (Friedman & Kosmatka 1993; phi = 0: cubic Hermite). */
static void shape_w(double xi, double h, double phi, double N[4])
{
    double x2 = xi * xi, x3 = x2 * xi, g = 1.0 / (1.0 + phi);
    N[0] = g * (2.0 * x3 - 3.0 * x2 - phi * xi + 1.0 + phi);
    N[1] = g * h * (x3 - (2.0 + 0.5 * phi) * x2 + (1.0 + 0.5 * phi) * xi);
    N[2] = -g * (2.0 * x3 - 3.0 * x2 - phi * xi);
    N[3] = g * h * (x3 - (1.0 - 0.5 * phi) * x2 - 0.5 * phi * xi);
}

static void strains(const fem_link *lk, const double g[6], double e[3]);

/* Gauss-Legendre rule of FEM_NGAUSS points on [0, 1]: abscissae x, weights w. */
static void gauss4(double x[FEM_NGAUSS], double w[FEM_NGAUSS])
{
    double r = sqrt(6.0 / 5.0), s30 = sqrt(30.0);
    double t[2] = {sqrt((3.0 - 2.0 * r) / 7.0), sqrt((3.0 + 2.0 * r) / 7.0)};
    double wt[2] = {(18.0 + s30) / 36.0, (18.0 - s30) / 36.0};
    for (int k = 0; k < 2; k++) {
        x[2 * k] = 0.5 * (1.0 - t[k]);
        x[2 * k + 1] = 0.5 * (1.0 + t[k]);
        w[2 * k] = w[2 * k + 1] = 0.5 * wt[k];
    }
}

/* The preload's data of link lk: N / kref, and at each Gauss point the
 * slope's terms w' = beta + a Na' + b Nb' (the derivatives along s of the
 * rotation shape functions of shape_w) and its gradient with respect to the
 * global element values (beta = (-sn dX + cs dY) / h). */
static void link_geo(const fem_sys *s, size_t l, fem_link *lk)
{
    double xi[FEM_NGAUSS], w[FEM_NGAUSS], h = lk->h, phi = lk->phi, g = 1.0 / (1.0 + phi);
    double db[6] = {lk->sn / h, -lk->cs / h, 0.0, -lk->sn / h, lk->cs / h, 0.0};
    if (lk->oop) { /* beta = (w2 - w1) / h */
        db[0] = db[1] = db[3] = db[4] = 0.0;
        db[2] = -1.0 / h;
        db[5] = 1.0 / h;
    }
    for (int k = 0; k < 3; k++)
        lk->npl[k] = s->preload ? s->preload[3 * l + (size_t)k] / s->kref : 0.0;
    gauss4(xi, w);
    for (int q = 0; q < FEM_NGAUSS; q++) {
        double x = xi[q];
        lk->gx[q] = x * h;
        lk->gw[q] = w[q] * h;
        lk->ga[q] = g * (3.0 * x * x - (4.0 + phi) * x + 1.0 + 0.5 * phi);
        lk->gb[q] = g * (3.0 * x * x - (2.0 - phi) * x - 0.5 * phi);
        for (int i = 0; i < 6; i++)
            lk->gs[q][i] = db[i] * (1.0 - lk->ga[q] - lk->gb[q]);
        if (lk->oop) { /* the end slopes s rx - c ry */
            lk->gs[q][0] += lk->sn * lk->ga[q];
            lk->gs[q][1] -= lk->cs * lk->ga[q];
            lk->gs[q][3] += lk->sn * lk->gb[q];
            lk->gs[q][4] -= lk->cs * lk->gb[q];
        } else {
            lk->gs[q][2] += lk->ga[q];
            lk->gs[q][5] += lk->gb[q];
        }
    }
}

/* The rotation R (local = R global) of one end's slots: in plane
 * [c s 0; -s c 0; 0 0 1] on (X, Y, theta); out of plane [c s 0; 0 0 1;
 * s -c 0] on (rx, ry, w), local (twist, w, slope). */
static void link_rot(const fem_link *lk, double R[9])
{
    double cs = lk->cs, sn = lk->sn;
    double ri[9] = {cs, sn, 0.0, -sn, cs, 0.0, 0.0, 0.0, 1.0};
    double ro[9] = {cs, sn, 0.0, 0.0, 0.0, 1.0, sn, -cs, 0.0};
    memcpy(R, lk->oop ? ro : ri, sizeof ri);
}

/* G = T^T L T with T = blockdiag(R, R) (link_rot, row-major). */
static void to_global(const double R[9], const double L[36], double G[36])
{
    double T[36] = {0};
    for (int b = 0; b < 2; b++) {
        int o = 3 * b;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                T[(o + i) + 6 * (o + j)] = R[3 * i + j];
    }
    double LT[36];
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0.0;
            for (int k = 0; k < 6; k++)
                s += L[i + 6 * k] * T[k + 6 * j];
            LT[i + 6 * j] = s;
        }
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0.0;
            for (int k = 0; k < 6; k++)
                s += T[k + 6 * i] * LT[k + 6 * j];
            G[i + 6 * j] = s;
        }
    /* exact symmetry */
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < i; j++) {
            double s = 0.5 * (G[i + 6 * j] + G[j + 6 * i]);
            G[i + 6 * j] = G[j + 6 * i] = s;
        }
}

/* Link l's element (identical along the link) in the scaled system. */
static void link_setup(const tf_model *m, const tf_config *c, const fem_sys *s, size_t l,
                       fem_link *lk)
{
    double ts = 1.0; /* out of plane: rho Ip / rho A (tf_model_beam_oop) */
    tf_beam b = s->plane ? tf_model_beam_oop(m, l, &ts) : tf_model_beam(m, l);
    double kl[36], ml[36], kab[3], R[9];
    double ea = s->plane ? b.EA * ts : b.EA; /* out of plane G J */
    lk->h = c->len[l] / (double)s->nel;
    lk->cs = cos(c->phi[l]);
    lk->sn = sin(c->phi[l]);
    lk->oop = s->plane;
    lk->phi = shear_phi(&b, lk->h);
    elem_local_k(lk->h, ea, lk->phi, b.EI, kl, kab);
    elem_local_m(lk->h, b.mu, b.rhoI, lk->phi, ml);
    if (s->plane) { /* torsional inertia rho Ip h / 6 [2 1; 1 2] on the twist */
        double mt = b.mu * ts * lk->h / 6.0;
        ml[0 + 6 * 0] = ml[3 + 6 * 3] = 2.0 * mt;
        ml[0 + 6 * 3] = ml[3 + 6 * 0] = mt;
    }
    lk->ea_h = ea / lk->h / s->kref;
    for (int i = 0; i < 3; i++)
        lk->kab[i] = kab[i] / s->kref;
    link_rot(lk, R);
    to_global(R, kl, lk->e[FEM_K]);
    to_global(R, ml, lk->e[FEM_M]);
    for (int i = 0; i < 36; i++) {
        lk->e[FEM_K][i] /= s->kref;
        lk->e[FEM_M][i] /= s->mref;
    }
    if (s->geo)
        link_geo(s, l, lk);
}

/* Weights of element e's Gauss points in G: w_q N(s_q) / kref, m. */
static void geo_weights(const fem_link *lk, size_t e, double c[FEM_NGAUSS])
{
    double s0 = (double)e * lk->h;
    for (int q = 0; q < FEM_NGAUSS; q++) {
        double x = s0 + lk->gx[q];
        c[q] = lk->gw[q] * (lk->npl[0] + x * (lk->npl[1] + x * lk->npl[2]));
    }
}

/* Slopes of the deflected axis at element e's Gauss points from global
 * element values, differences first. */
static void slopes(const fem_link *lk, const double g[6], double sl[FEM_NGAUSS])
{
    double st[3];
    strains(lk, g, st);
    double beta = lk->oop ? (g[5] - g[2]) / lk->h : (-lk->sn * (g[3] - g[0]) + lk->cs * (g[4] - g[1])) / lk->h;
    double a = st[1], b = st[2];
    for (int q = 0; q < FEM_NGAUSS; q++)
        sl[q] = beta + a * lk->ga[q] + b * lk->gb[q];
}

/* Element e's geometric stiffness entries G / kref (global slot order,
 * column-major) added into E times cg. */
static void elem_geo(const fem_link *lk, size_t e, double cg, double E[36])
{
    double c[FEM_NGAUSS];
    geo_weights(lk, e, c);
    for (int q = 0; q < FEM_NGAUSS; q++) {
        const double *v = lk->gs[q];
        double cq = cg * c[q];
        for (int j = 0; j < 6; j++)
            for (int i = 0; i < 6; i++)
                E[i + 6 * j] += cq * v[i] * v[j];
    }
}

/* f = G_e g through the slopes. */
static void apply_g(const fem_link *lk, size_t e, const double g[6], double f[6])
{
    double c[FEM_NGAUSS], sl[FEM_NGAUSS];
    geo_weights(lk, e, c);
    slopes(lk, g, sl);
    for (int i = 0; i < 6; i++)
        f[i] = 0.0;
    for (int q = 0; q < FEM_NGAUSS; q++)
        for (int i = 0; i < 6; i++)
            f[i] += c[q] * sl[q] * lk->gs[q][i];
}

/* ga^T G_e gb through the slopes. */
static double form_g(const fem_link *lk, size_t e, const double ga[6], const double gb[6])
{
    double c[FEM_NGAUSS], sa[FEM_NGAUSS], sb[FEM_NGAUSS], t = 0.0;
    geo_weights(lk, e, c);
    slopes(lk, ga, sa);
    slopes(lk, gb, sb);
    for (int q = 0; q < FEM_NGAUSS; q++)
        t += c[q] * sa[q] * sb[q];
    return t;
}

/* Element strains (delta, a, b) from global element values, differences
 * first (out of plane: delta the twist's difference, a and b the end
 * slopes s rx - c ry relative to the chord). */
static void strains(const fem_link *lk, const double g[6], double e[3])
{
    double dX = g[3] - g[0], dY = g[4] - g[1];
    if (lk->oop) {
        double beta = (g[5] - g[2]) / lk->h;
        e[0] = lk->cs * dX + lk->sn * dY;
        e[1] = (lk->sn * g[0] - lk->cs * g[1]) - beta;
        e[2] = (lk->sn * g[3] - lk->cs * g[4]) - beta;
        return;
    }
    double delta = lk->cs * dX + lk->sn * dY;
    double beta = (-lk->sn * dX + lk->cs * dY) / lk->h;
    e[0] = delta;
    e[1] = g[2] - beta;
    e[2] = g[5] - beta;
}

/* f = K_e g in strain form: strains first, then the nodal forces. */
static void apply_k(const fem_link *lk, const double g[6], double f[6])
{
    double st[3];
    strains(lk, g, st);
    double N = lk->ea_h * st[0];
    double ma = lk->kab[0] * st[1] + lk->kab[1] * st[2];
    double mb = lk->kab[1] * st[1] + lk->kab[2] * st[2];
    double fw = (ma + mb) / lk->h;
    /* local nodal forces (u1 w1 t1 u2 w2 t2) = (-N, fw, ma, N, -fw, mb),
     * rotated to global axes (R^T, link_rot) */
    if (lk->oop) {
        f[0] = lk->cs * (-N) + lk->sn * ma;
        f[1] = lk->sn * (-N) - lk->cs * ma;
        f[2] = fw;
        f[3] = lk->cs * N + lk->sn * mb;
        f[4] = lk->sn * N - lk->cs * mb;
        f[5] = -fw;
        return;
    }
    f[0] = lk->cs * (-N) - lk->sn * fw;
    f[1] = lk->sn * (-N) + lk->cs * fw;
    f[2] = ma;
    f[3] = -f[0];
    f[4] = -f[1];
    f[5] = mb;
}

/* Element strain energy form ga^T K_e gb: the large axial stiffness
 * multiplies only elongations, so nothing cancels. */
static double form_k(const fem_link *lk, const double ga[6], const double gb[6])
{
    double ea[3], eb[3];
    strains(lk, ga, ea);
    strains(lk, gb, eb);
    return lk->ea_h * ea[0] * eb[0] +
           lk->kab[0] * ea[1] * eb[1] + lk->kab[1] * (ea[1] * eb[2] + ea[2] * eb[1]) +
           lk->kab[2] * ea[2] * eb[2];
}

/* E = sum_k c[k] X_k of one link's element matrices with the same entries
 * in every element (K, M). */
static void elem_comb(const fem_link *lk, const fem_comb *c, double E[36])
{
    for (int i = 0; i < 36; i++) {
        double v = c->c[0] * lk->e[0][i];
        for (int k = 1; k < FEM_NCONST; k++)
            v += c->c[k] * lk->e[k][i];
        E[i] = v;
    }
}

/* sum_k c[k] X_k of DOF i's lumped terms (matrices without any skipped). */
static double lumped_comb(const fem_sys *s, const fem_comb *c, size_t i)
{
    double v = c->c[0] * s->lumped[0][i];
    for (int k = 1; k < FEM_NMAT; k++)
        if (s->lumped[k])
            v += c->c[k] * s->lumped[k][i];
    return v;
}

/* ---- the element traversal and its targets ------------------------------- */

/* A target of sys_scatter.  Concrete targets embed it as their first
 * member. */
typedef struct fem_target fem_target;

/* One element: its link, its index e along the link (0 at end A), and its
 * slots (DOF index, TF_NONE where none, and the coefficient: slot value =
 * cf * DOF value). */
typedef void fem_elem_fn(fem_target *t, const fem_link *lk, size_t e, const size_t ix[6],
                         const double cf[6]);

struct fem_target {
    /* before the elements of a link (NULL: nothing to prepare) */
    void (*link)(fem_target *t, const fem_link *lk);
    fem_elem_fn *elem;
    /* after every element, the lumped terms of every DOF, in DOF order
     * (NULL: none) */
    void (*lumped)(fem_target *t, const fem_sys *s);
    /* before the lumped terms, every spring between two DOFs i, j of
     * (scaled) stiffness k, a term of K (NULL: none) */
    void (*spring)(fem_target *t, size_t i, size_t j, double k);
};

/* Every element, link by link from end A, then every DOF: the one order in
 * which each target accumulates (so its sums are reproducible). */
static void sys_scatter(const fem_sys *s, fem_target *t)
{
    for (size_t l = 0; l < s->nlink; l++) {
        const fem_link *lk = &s->lk[l];
        if (t->link)
            t->link(t, lk);
        for (size_t e = 0; e < s->nel; e++) {
            size_t k = 6 * (l * s->nel + e);
            t->elem(t, lk, e, s->eidx + k, s->ecoef + k);
        }
    }
    for (size_t i = 0; t->spring && i < s->nspr; i++)
        t->spring(t, s->spr[2 * i], s->spr[2 * i + 1], s->sprk[i]);
    if (t->lumped)
        t->lumped(t, s);
}

/* Assembly of a combination of the matrices into dense (perm == NULL:
 * A[r + lda c]) or LAPACK band storage (rows and columns in the band order
 * perm, A(r, c) at A[off + r - c + lda c]: off = 2 bw, lda = 3 bw + 1 for
 * dgbtrf, both triangles; off = bw, lda = bw + 1 for the symmetric upper
 * band storage of dsbgvx, upper = 1: r <= c only). */
typedef struct {
    fem_target base;
    fem_comb c;
    double *A;
    size_t lda;
    const size_t *perm;
    size_t off;
    int upper;
    double E[36];  /* the current link's combined element matrix (K, M)  */
    double Ee[36]; /* the current element's, with its G                  */
} asm_target;

static void asm_link(fem_target *t, const fem_link *lk)
{
    asm_target *a = (asm_target *)t;
    elem_comb(lk, &a->c, a->E);
}

/* The combined entries of element e: the link's, plus c[G] times its G. */
static const double *asm_entries(asm_target *a, const fem_link *lk, size_t e)
{
    if (a->c.c[FEM_G] == 0.0)
        return a->E;
    memcpy(a->Ee, a->E, sizeof a->Ee);
    elem_geo(lk, e, a->c.c[FEM_G], a->Ee);
    return a->Ee;
}

static void asm_elem_dense(fem_target *t, const fem_link *lk, size_t e, const size_t ix[6],
                           const double cf[6])
{
    asm_target *a = (asm_target *)t;
    const double *E = asm_entries(a, lk, e);
    for (int j = 0; j < 6; j++) {
        if (ix[j] == TF_NONE)
            continue;
        for (int i = 0; i < 6; i++) {
            if (ix[i] == TF_NONE)
                continue;
            a->A[ix[i] + a->lda * ix[j]] += cf[i] * cf[j] * E[i + 6 * j];
        }
    }
}

static void asm_lumped_dense(fem_target *t, const fem_sys *s)
{
    asm_target *a = (asm_target *)t;
    for (size_t i = 0; i < s->n; i++)
        a->A[i + a->lda * i] += lumped_comb(s, &a->c, i);
}

static void asm_elem_band(fem_target *t, const fem_link *lk, size_t e, const size_t ix[6],
                          const double cf[6])
{
    asm_target *a = (asm_target *)t;
    const double *E = asm_entries(a, lk, e);
    for (int j = 0; j < 6; j++) {
        if (ix[j] == TF_NONE)
            continue;
        size_t cj = a->perm[ix[j]];
        for (int i = 0; i < 6; i++) {
            if (ix[i] == TF_NONE)
                continue;
            size_t ri = a->perm[ix[i]];
            if (a->upper && ri > cj)
                continue;
            a->A[a->off + ri - cj + a->lda * cj] += cf[i] * cf[j] * E[i + 6 * j];
        }
    }
}

static void asm_lumped_band(fem_target *t, const fem_sys *s)
{
    asm_target *a = (asm_target *)t;
    for (size_t i = 0; i < s->n; i++)
        a->A[a->off + a->lda * a->perm[i]] += lumped_comb(s, &a->c, i);
}

/* Entry (i, j) of the storage (dense, or band in the order perm), or NULL
 * for the lower triangle of an upper band storage. */
static double *asm_at(asm_target *a, size_t i, size_t j)
{
    if (!a->perm)
        return &a->A[i + a->lda * j];
    size_t ri = a->perm[i], cj = a->perm[j];
    if (a->upper && ri > cj)
        return NULL;
    return &a->A[a->off + ri - cj + a->lda * cj];
}

static void asm_spring(fem_target *t, size_t i, size_t j, double k)
{
    asm_target *a = (asm_target *)t;
    double v = a->c.c[FEM_K] * k, *p;
    *asm_at(a, i, i) += v;
    *asm_at(a, j, j) += v;
    if ((p = asm_at(a, i, j)))
        *p -= v;
    if ((p = asm_at(a, j, i)))
        *p -= v;
}

/* A = c (scaled), n x n, lda = n. */
static void sys_assemble(const fem_sys *s, const fem_comb *c, double *A)
{
    asm_target a = {{asm_link, asm_elem_dense, asm_lumped_dense, asm_spring}, *c, A, s->n, NULL, 0, 0, {0}, {0}};
    memset(A, 0, s->n * s->n * sizeof *A);
    sys_scatter(s, &a.base);
}

/* AB = c (scaled) in LAPACK band storage, ldab = 3 bw + 1, in the band
 * ordering (iperm). */
static void sys_assemble_band(const fem_sys *s, const fem_comb *c, double *AB, size_t ldab)
{
    asm_target a = {{asm_link, asm_elem_band, asm_lumped_band, asm_spring}, *c, AB, ldab, s->iperm, 2 * s->bw,
                    0, {0}, {0}};
    memset(AB, 0, ldab * s->n * sizeof *AB);
    sys_scatter(s, &a.base);
}

/* AB = c (scaled) in LAPACK's symmetric upper band storage, ldab = bw + 1,
 * in the band ordering (iperm): (r, c), r <= c, at AB[bw + r - c + ldab c]. */
static void sys_assemble_sband(const fem_sys *s, const fem_comb *c, double *AB, size_t ldab)
{
    asm_target a = {{asm_link, asm_elem_band, asm_lumped_band, asm_spring}, *c, AB, ldab, s->iperm, s->bw,
                    1, {0}, {0}};
    memset(AB, 0, ldab * s->n * sizeof *AB);
    sys_scatter(s, &a.base);
}

/* Element actions f = X_e g, each matrix by its most accurate form. */
typedef void fem_act_fn(const fem_link *lk, size_t e, const double g[6], double f[6]);

/* K: through the strains. */
static void act_k(const fem_link *lk, size_t e, const double g[6], double f[6])
{
    (void)e;
    apply_k(lk, g, f);
}

/* M: by its entries. */
static void act_m(const fem_link *lk, size_t e, const double g[6], double f[6])
{
    const double *E = lk->e[FEM_M];
    (void)e;
    for (int i = 0; i < 6; i++) {
        double v = 0.0;
        for (int j = 0; j < 6; j++)
            v += E[i + 6 * j] * g[j];
        f[i] = v;
    }
}

/* G: through the slopes. */
static void act_g(const fem_link *lk, size_t e, const double g[6], double f[6])
{
    apply_g(lk, e, g, f);
}

static fem_act_fn *const elem_act[FEM_NMAT] = {act_k, act_m, act_g};

/* out = c v (scaled), each matrix with a non-zero coefficient by its
 * element action and its lumped terms. */
typedef struct {
    fem_target base;
    fem_comb c;
    const double *v;
    double *out;
} prod_target;

static void prod_elem(fem_target *t, const fem_link *lk, size_t e, const size_t ix[6],
                      const double cf[6])
{
    prod_target *p = (prod_target *)t;
    double g[6], f[6];
    gather(ix, cf, p->v, g);
    for (int k = 0; k < FEM_NMAT; k++) {
        double ck = p->c.c[k];
        if (ck == 0.0)
            continue;
        elem_act[k](lk, e, g, f);
        for (int i = 0; i < 6; i++)
            if (ix[i] != TF_NONE)
                p->out[ix[i]] += cf[i] * (ck * f[i]);
    }
}

static void prod_lumped(fem_target *t, const fem_sys *s)
{
    prod_target *p = (prod_target *)t;
    for (int k = 0; k < FEM_NMAT; k++) {
        const double *x = s->lumped[k];
        double ck = p->c.c[k];
        if (ck == 0.0 || !x)
            continue;
        for (size_t i = 0; i < s->n; i++)
            p->out[i] += (ck * x[i]) * p->v[i];
    }
}

static void prod_spring(fem_target *t, size_t i, size_t j, double k)
{
    prod_target *p = (prod_target *)t;
    double f = (p->c.c[FEM_K] * k) * (p->v[i] - p->v[j]);
    p->out[i] += f;
    p->out[j] -= f;
}

static void sys_product(const fem_sys *s, const fem_comb *c, const double *v, double *out)
{
    prod_target p = {{NULL, prod_elem, prod_lumped, prod_spring}, *c, v, out};
    memset(out, 0, s->n * sizeof *out);
    sys_scatter(s, &p.base);
}

/* The stiffness of the vibration times v (scaled): K in strain form, plus
 * G through the slopes where a preload is given. */
static void sys_kv(const fem_sys *s, const double *v, double *out)
{
    fem_comb c = sys_stiffness(s);
    sys_product(s, &c, v, out);
}

/* M v (scaled). */
static void sys_mv(const fem_sys *s, const double *v, double *out)
{
    sys_product(s, &FEM_MASS, v, out);
}

/* a^T (K [+ G]) b (scaled) in the strain energy form (geo: with G). */
typedef struct {
    fem_target base;
    const double *a, *b;
    int geo;
    double acc;
} form_target;

static void form_elem(fem_target *t, const fem_link *lk, size_t e, const size_t ix[6],
                      const double cf[6])
{
    form_target *f = (form_target *)t;
    double ga[6], gb[6];
    gather(ix, cf, f->a, ga);
    gather(ix, cf, f->b, gb);
    f->acc += form_k(lk, ga, gb);
    if (f->geo)
        f->acc += form_g(lk, e, ga, gb);
}

static void form_lumped(fem_target *t, const fem_sys *s)
{
    form_target *f = (form_target *)t;
    const double *x = s->lumped[FEM_K];
    double acc = f->acc;
    for (size_t i = 0; i < s->n; i++)
        acc += x[i] * f->a[i] * f->b[i];
    f->acc = acc;
}

static void form_spring(fem_target *t, size_t i, size_t j, double k)
{
    form_target *f = (form_target *)t;
    f->acc += k * (f->a[i] - f->a[j]) * (f->b[i] - f->b[j]);
}

/* a^T b in the stiffness of the vibration (K, plus G with a preload). */
static double sys_energy(const fem_sys *s, const double *a, const double *b)
{
    form_target f = {{NULL, form_elem, form_lumped, form_spring}, a, b, s->geo, 0.0};
    sys_scatter(s, &f.base);
    return f.acc;
}

/* |v|^T |K [+ G]| |v| (scaled), the absolute values of the element
 * entries as assembled (and of the lumped terms and springs): eps times it
 * bounds what the rounding of the assembled entries changes in v^T K v. */
typedef struct {
    asm_target a;
    const double *v;
    double acc;
} abs_target;

static void abs_elem(fem_target *t, const fem_link *lk, size_t e, const size_t ix[6], const double cf[6])
{
    abs_target *b = (abs_target *)t;
    const double *E = asm_entries(&b->a, lk, e);
    for (int j = 0; j < 6; j++)
        for (int i = 0; ix[j] != TF_NONE && i < 6; i++)
            if (ix[i] != TF_NONE)
                b->acc += fabs(cf[i] * cf[j] * E[i + 6 * j] * b->v[ix[i]] * b->v[ix[j]]);
}

static void abs_lumped(fem_target *t, const fem_sys *s)
{
    abs_target *b = (abs_target *)t;
    for (size_t i = 0; i < s->n; i++)
        b->acc += fabs(lumped_comb(s, &b->a.c, i)) * b->v[i] * b->v[i];
}

static void abs_spring(fem_target *t, size_t i, size_t j, double k)
{
    abs_target *b = (abs_target *)t;
    double x = fabs(b->v[i]) + fabs(b->v[j]);
    b->acc += fabs(k) * x * x;
}

static double sys_abs_energy(const fem_sys *s, const double *v)
{
    abs_target b = {{{asm_link, abs_elem, abs_lumped, abs_spring}, sys_stiffness(s), NULL, 0, NULL, 0, 0, {0}, {0}},
                    v, 0.0};
    sys_scatter(s, &b.a.base);
    return b.acc;
}

/* The DOF graph (DOFs coupled by an element), in compressed rows: pass 0
 * counts each DOF's neighbours into start[i + 1], pass 1 fills adj. */
typedef struct {
    fem_target base;
    int pass;
    size_t *start, *fill, *adj;
} graph_target;

static void graph_elem(fem_target *t, const fem_link *lk, size_t e, const size_t ix[6],
                       const double cf[6])
{
    graph_target *g = (graph_target *)t;
    size_t u[6], q = elem_dofs(ix, u);
    (void)lk;
    (void)e;
    (void)cf;
    for (size_t i = 0; i < q; i++) {
        if (g->pass == 0) {
            g->start[u[i] + 1] += q - 1;
            continue;
        }
        for (size_t j = 0; j < q; j++)
            if (i != j)
                g->adj[g->start[u[i]] + g->fill[u[i]]++] = u[j];
    }
}

static void graph_spring(fem_target *t, size_t i, size_t j, double k)
{
    graph_target *g = (graph_target *)t;
    (void)k;
    if (g->pass == 0) {
        g->start[i + 1]++;
        g->start[j + 1]++;
        return;
    }
    g->adj[g->start[i] + g->fill[i]++] = j;
    g->adj[g->start[j] + g->fill[j]++] = i;
}

/* ---- the system ---------------------------------------------------------- */

static void sys_free(fem_sys *s)
{
    free(s->lk);
    free(s->eidx);
    free(s->ecoef);
    for (int k = 0; k < FEM_NMAT; k++)
        free(s->lumped[k]);
    free(s->dsc);
    free(s->iperm);
    tf_dofmap_free(s->omap);
    free(s->jdof);
    free(s->spr);
    free(s->sprk);
    memset(s, 0, sizeof *s);
}

/* DOF i is a rotation (in plane the rotation entries and the interior
 * nodes' theta; out of plane the rotation pairs and the interior nodes'
 * rx, ry). */
static int is_rot_dof(const fem_sys *s, size_t i)
{
    if (i < s->rot0)
        return s->plane;
    if (i < s->int0)
        return !s->plane;
    return s->plane ? (i - s->int0) % 3 < 2 : (i - s->int0) % 3 == 2;
}

static tf_status check_args(const tf_model *m, const tf_config *c, size_t nel, tf_diag *d)
{
    if (!m || !c || !m->topo || !m->topo->active || !m->topo->dofs || !m->topo->end_rot || (m->topo->nrot && !m->topo->rot) || !m->link ||
        !m->joint || m->nlink == 0)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: model not finalised or empty");
    if (c->njoint != m->njoint || c->nlink != m->nlink || !c->len || !c->phi)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: configuration does not match the model");
    if (nel == 0)
        return tf_diag_set(d, TF_ERR_USAGE, 0, "fem: the number of elements per link must be at least 1");
    for (size_t l = 0; l < m->nlink; l++) {
        if (!(c->len[l] > 0) || !isfinite(c->len[l]) || !isfinite(c->phi[l]))
            return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: link %s has no valid length or angle",
                               link_name(m, l));
        if (m->link[l].mat >= m->nmat || m->link[l].sec >= m->nsec ||
            m->link[l].joint[0] >= m->njoint || m->link[l].joint[1] >= m->njoint)
            return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: link %s has bad indices",
                               link_name(m, l));
        for (int e = 0; e < 2; e++) {
            size_t r = m->topo->end_rot[2 * l + (size_t)e];
            if (r != TF_NONE && r >= m->topo->nrot)
                return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: link %s has a bad rotation index",
                                   link_name(m, l));
        }
    }
    return TF_OK;
}

/* The DOF count n = njd joint DOFs + 3 nlink (nel - 1) interior-node DOFs
 * and the element slot count 6 nlink nel.  TF_ERR_NOMEM when a count
 * overflows size_t. */
static tf_status count_dofs_n(const tf_model *m, size_t njd, size_t nel, size_t *n, size_t *nslot,
                              tf_diag *d)
{
    size_t nint, tot, ns;
    if (!mul_ok(m->nlink, nel - 1, &nint) || !mul_ok(nint, 3, &nint) || !add_ok(njd, nint, &tot))
        return tf_diag_set(d, TF_ERR_NOMEM, 0,
                           "fem: the DOF count of %zu links with %zu elements each "
                           "overflows size_t", m->nlink, nel);
    if (!mul_ok(m->nlink, nel, &ns) || !mul_ok(ns, 6, &ns) || ns > SIZE_MAX / sizeof(double))
        return tf_diag_set(d, TF_ERR_NOMEM, 0,
                           "fem: the element table of %zu links with %zu elements each "
                           "overflows size_t", m->nlink, nel);
    *n = tot;
    *nslot = ns;
    return TF_OK;
}

/* The same in plane: njd = translation unknowns + rotation entries (no
 * overflow: both count model objects); *ntr: translation unknowns. */
static tf_status count_dofs(const tf_model *m, size_t nel, size_t *ntr, size_t *n,
                            size_t *nslot, tf_diag *d)
{
    *ntr = m->topo->dofs->ntrans;
    return count_dofs_n(m, m->topo->dofs->ntrans + m->topo->nrot, nel, n, nslot, d);
}

/* The banded eigensolver's LAPACK int indexes the n DOFs: TF_ERR_NOMEM
 * beyond it, before anything is allocated. */
static tf_status index_range(size_t n, tf_diag *d)
{
    if (n > (size_t)INT_MAX)
        return tf_diag_set(d, TF_ERR_NOMEM, 0,
                           "fem: %zu DOFs exceed the index range of the banded eigensolver (fewer elements)", n);
    return TF_OK;
}

/* n x n doubles: TF_ERR_NOMEM when the byte count overflows size_t. */
static tf_status dense_size(size_t n, size_t *nn, tf_diag *d)
{
    if (!mul_ok(n, n, nn) || *nn > SIZE_MAX / sizeof(double))
        return tf_diag_set(d, TF_ERR_NOMEM, 0,
                           "fem: the dense %zu x %zu matrices overflow size_t (fewer elements)",
                           n, n);
    return TF_OK;
}

/* Reverse Cuthill-McKee ordering of the DOF graph (Cuthill & McKee 1969;
 * George 1971): each component from a least-connected DOF, neighbours by
 * increasing degree, the whole order reversed. */
static void rcm(size_t n, const size_t *start, const size_t *adj, unsigned char *seen,
                size_t *order)
{
    size_t head = 0, tail = 0;
    while (tail < n) {
        size_t best = TF_NONE;
        for (size_t i = 0; i < n; i++) /* start a component at a least-connected DOF */
            if (!seen[i] && (best == TF_NONE || start[i + 1] - start[i] < start[best + 1] - start[best]))
                best = i;
        seen[best] = 1;
        order[tail++] = best;
        while (head < tail) {
            size_t v = order[head++], first = tail;
            for (size_t k = start[v]; k < start[v + 1]; k++) {
                size_t wv = adj[k];
                if (seen[wv])
                    continue;
                seen[wv] = 1;
                order[tail++] = wv;
            }
            for (size_t i = first + 1; i < tail; i++) /* by increasing degree */
                for (size_t j = i; j > first; j--) {
                    size_t a = order[j - 1], b = order[j];
                    if (start[a + 1] - start[a] <= start[b + 1] - start[b])
                        break;
                    order[j - 1] = b;
                    order[j] = a;
                }
        }
    }
}

/* The band ordering s->iperm and half bandwidth s->bw: a closed loop of
 * links gets a bandwidth of a few nodes instead of n, so the shift-invert
 * factorisations are banded, O(n bw^2). */
static tf_status sys_order(fem_sys *s, tf_diag *d)
{
    size_t n = s->n, nadj;
    size_t *start = NULL, *adj = NULL, *fill = NULL, *order = NULL;
    unsigned char *seen = NULL;
    tf_status st = TF_OK;
    /* at most 6*5 neighbours per element: 5 times the slot count, and 2
     * per spring, checked */
    if (!mul_ok(s->nlink * s->nel, 30, &nadj) || !add_ok(nadj, 2 * s->nspr, &nadj) ||
        nadj > SIZE_MAX / sizeof *adj)
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "fem: the DOF graph of %zu DOFs overflows size_t",
                           n);
    s->iperm = alloc_array(n, sizeof *s->iperm);
    start = alloc_array(n + 1, sizeof *start);
    fill = alloc_array(n, sizeof *fill);
    order = alloc_array(n, sizeof *order);
    seen = alloc_array(n, sizeof *seen);
    adj = alloc_array(nadj, sizeof *adj);
    if (!s->iperm || !start || !fill || !order || !seen || !adj) {
        st = tf_diag_set(d, TF_ERR_NOMEM, 0,
                         "fem: out of memory for the band ordering of %zu DOFs (%zu neighbours)",
                         n, nadj);
        goto cleanup;
    }
    graph_target g = {{NULL, graph_elem, NULL, graph_spring}, 0, start, fill, adj};
    sys_scatter(s, &g.base);
    for (size_t i = 0; i < n; i++)
        start[i + 1] += start[i];
    g.pass = 1;
    sys_scatter(s, &g.base);
    rcm(n, start, adj, seen, order);
    for (size_t i = 0; i < n; i++)
        s->iperm[order[n - 1 - i]] = i;
    s->bw = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t k = start[i]; k < start[i + 1]; k++) {
            size_t a = s->iperm[i], b = s->iperm[adj[k]], dd = a > b ? a - b : b - a;
            if (dd > s->bw) s->bw = dd;
        }

cleanup:
    free(start);
    free(adj);
    free(fill);
    free(order);
    free(seen);
    return st;
}

/* Reference scales Lref (largest link length, m), kref = max EI / Lref^3
 * (N/m), mref = max rho A * Lref (kg), and lam0; TF_ERR_INTERNAL for a link without
 * positive finite EA, EI, rho A. */
static tf_status sys_scales(const tf_model *m, const tf_config *c, fem_sys *s, tf_diag *d)
{
    double Lref = 0.0, EImax = 0.0, mumax = 0.0, lam0 = HUGE_VAL;
    for (size_t l = 0; l < m->nlink; l++) {
        double ts = 1.0; /* out of plane (EA: torsion, EI: E Iy) */
        tf_beam b = s->plane ? tf_model_beam_oop(m, l, &ts) : tf_model_beam(m, l);
        if (!(b.EA > 0) || !(b.EI > 0) || !(b.mu > 0) || !isfinite(b.EA) || !isfinite(b.EI) ||
            !isfinite(b.mu) || !(ts > 0) || !isfinite(ts))
            return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: link %s has non-positive EA, EI or rho A",
                               link_name(m, l));
        if (c->len[l] > Lref) Lref = c->len[l];
        if (b.EI > EImax) EImax = b.EI;
        if (b.mu > mumax) mumax = b.mu;
        double L2 = c->len[l] * c->len[l], q = b.EI / (b.mu * L2 * L2);
        if (q < lam0) lam0 = q;
    }
    s->Lref = Lref;
    s->kref = EImax / (Lref * Lref * Lref);
    s->mref = mumax * Lref;
    s->lam0 = lam0 * (s->mref / s->kref);
    return TF_OK;
}

/* Lumped terms: joint masses and support springs on the translation
 * unknowns (a slider's projected on its guide); each rotation entry's
 * inertia (kg m^2) and spring to ground (N m/rad) as tf_model_finalize set
 * them (welded group: the joint's inertia and kt; drive: the drive
 * stiffness; pin: none), on a DOF scaled by Lref. */
static void sys_lumped(const tf_model *m, fem_sys *s)
{
    const tf_dofmap *map = m->topo->dofs;
    double *kd = s->lumped[FEM_K], *md = s->lumped[FEM_M];
    if (s->plane) { /* joint masses on w, tilt springs to the frame on the pairs */
        const tf_dofmap *om = s->omap;
        for (size_t r = 0; r < om->nrot; r++)
            md[s->jdof[om->ntrans + r]] += om->srot[r].inertia / s->mref;
        for (size_t t = 0; t < om->ntrans; t++)
            if (s->jdof[t] != TF_NONE)
                kd[s->jdof[t]] += om->ktu[t] / (s->Lref * s->Lref) / s->kref;
        return;
    }
    for (size_t j = 0; j < m->njoint; j++) {
        size_t t = map->tfirst[j];
        for (size_t q = 0; q < map->tcount[j]; q++) {
            md[t + q] += m->joint[j].mass / s->mref;
            kd[t + q] += map->kt[2 * j + q] / s->kref;
        }
    }
    for (size_t r = 0; r < m->topo->nrot; r++) {
        const tf_rot *rt = &m->topo->rot[r];
        size_t i = s->rot0 + r;
        double L2 = s->Lref * s->Lref;
        md[i] += rt->inertia / L2 / s->mref;
        kd[i] += rt->kt / L2 / s->kref;
    }
}

/* Out of plane, slots of element e of link l (rx1, ry1, w1, rx2, ry2,
 * w2): the map's unknowns of its end (tf_dofmap_end) or of its interior
 * nodes, rotations with coefficient 1/Lref. */
static void elem_slots_oop(const tf_model *m, const fem_sys *s, size_t l, size_t e, size_t idx[6],
                           double coef[6])
{
    double rc = 1.0 / s->Lref;
    for (int side = 0; side < 2; side++) {
        size_t node = e + (size_t)side, *ix = idx + 3 * side;
        double *cf = coef + 3 * side;
        if (node == 0 || node == s->nel) {
            size_t u[3];
            double C[4];
            tf_dofmap_end(s->omap, m, l, node == 0 ? 0 : 1, u, C);
            for (int i = 0; i < 3; i++) {
                ix[i] = u[i] == TF_NONE ? TF_NONE : s->jdof[u[i]];
                cf[i] = u[i] == TF_NONE ? 0.0 : i < 2 ? rc : 1.0;
            }
        } else {
            size_t base = s->int0 + 3 * (l * (s->nel - 1) + (node - 1));
            for (int i = 0; i < 3; i++) {
                ix[i] = base + (size_t)i;
                cf[i] = i < 2 ? rc : 1.0;
            }
        }
    }
}

/* jdof[u] (om->n) = 0 for the out-of-plane joint unknowns u that a link
 * end uses, TF_NONE for the others (a tilted joint's own pair). */
static void oop_used(const tf_model *m, const tf_dofmap *om, size_t *jdof)
{
    for (size_t u = 0; u < om->n; u++)
        jdof[u] = TF_NONE;
    for (size_t l = 0; l < m->nlink; l++)
        for (int e = 0; e < 2; e++) {
            size_t u[3];
            double C[4];
            tf_dofmap_end(om, m, l, e, u, C);
            for (int i = 0; i < 3; i++)
                if (u[i] != TF_NONE)
                    jdof[u[i]] = 0;
        }
}

/* Out of plane: the map (s->omap), the DOF of each of its unknowns in map
 * order (s->jdof; *njd of them, the pairs first: s->rot0), except the
 * unknowns no link end uses - a tilted free joint's own pair, massless -,
 * which are condensed exactly: the star of springs k_i from the joint's
 * pair to its groups' becomes springs k_i k_j / sum k between the groups'
 * pairs (s->spr, s->sprk, physical N*m/rad until sys_build scales them). */
static tf_status sys_oop_map(const tf_model *m, fem_sys *s, size_t *njd, tf_diag *d)
{
    double *ksum = NULL;
    size_t nc, room;
    if (tf_dofmap_build_oop(m, &s->omap) != TF_OK)
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "fem: out of memory for the out-of-plane map");
    const tf_dofmap *om = s->omap;
    nc = om->ncoup;
    if (!mul_ok(nc, nc, &room) || !add_ok(room, 1, &room))
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "fem: %zu tilt springs overflow size_t", nc);
    s->jdof = alloc_array(om->n, sizeof *s->jdof);
    s->spr = alloc_array(2 * room, sizeof *s->spr);
    s->sprk = alloc_array(room, sizeof *s->sprk);
    ksum = alloc_array(om->n, sizeof *ksum);
    if (!s->jdof || !s->spr || !s->sprk || !ksum) {
        free(ksum);
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "fem: out of memory for the out-of-plane map");
    }
    oop_used(m, om, s->jdof);
    *njd = s->rot0 = 0;
    for (size_t u = 0; u < om->n; u++)
        if (s->jdof[u] != TF_NONE) {
            s->jdof[u] = (*njd)++;
            if (u < om->ntrans)
                s->rot0++;
        }
    for (size_t i = 0; i < nc; i++)
        ksum[om->cpl[2 * i + 1]] += om->cpk[i];
    for (size_t a = 0; a < nc; a++) {
        size_t ua = om->cpl[2 * a + 1];
        if (s->jdof[ua] != TF_NONE) { /* a joint side with DOFs: the spring itself */
            s->spr[2 * s->nspr] = s->jdof[om->cpl[2 * a]];
            s->spr[2 * s->nspr + 1] = s->jdof[ua];
            s->sprk[s->nspr++] = om->cpk[a];
            continue;
        }
        for (size_t b = a + 1; b < nc; b++)
            if (om->cpl[2 * b + 1] == ua) {
                s->spr[2 * s->nspr] = s->jdof[om->cpl[2 * a]];
                s->spr[2 * s->nspr + 1] = s->jdof[om->cpl[2 * b]];
                s->sprk[s->nspr++] = om->cpk[a] * om->cpk[b] / ksum[ua];
            }
    }
    free(ksum);
    return TF_OK;
}

/* Build the scaled system of m in configuration c with nel elements per
 * link and the preload (3 per link, or NULL: none), in plane or out of
 * plane (plane 1): element matrices, slots, lumped terms, springs, band
 * ordering. */
static tf_status sys_build(const tf_model *m, const tf_config *c, size_t nel,
                           const double *preload, int plane, fem_sys *s, tf_diag *d)
{
    tf_status st;
    size_t ntr = 0, n, nslot, njd = 0;
    memset(s, 0, sizeof *s);
    s->plane = plane;
    if (plane && (st = sys_oop_map(m, s, &njd, d)) != TF_OK)
        goto cleanup;
    if ((st = plane ? count_dofs_n(m, njd, nel, &n, &nslot, d) : count_dofs(m, nel, &ntr, &n, &nslot, d)) != TF_OK)
        goto cleanup;
    s->geo = preload != NULL;
    s->preload = preload;
    s->n = n;
    s->nel = nel;
    s->nlink = m->nlink;
    if (!plane)
        s->rot0 = ntr;
    s->int0 = plane ? njd : ntr + m->topo->nrot;
    s->lk = alloc_array(m->nlink, sizeof *s->lk);
    s->eidx = alloc_array(nslot, sizeof *s->eidx);
    s->ecoef = alloc_array(nslot, sizeof *s->ecoef);
    for (int k = 0; k < FEM_NCONST; k++) /* G has no lumped terms */
        s->lumped[k] = alloc_array(n, sizeof *s->lumped[k]);
    s->dsc = alloc_array(n, sizeof *s->dsc);
    if (!s->lk || !s->eidx || !s->ecoef || !s->lumped[FEM_K] || !s->lumped[FEM_M] || !s->dsc) {
        st = tf_diag_set(d, TF_ERR_NOMEM, 0, "fem: out of memory for the system of %zu DOFs", n);
        goto cleanup;
    }
    if ((st = sys_scales(m, c, s, d)) != TF_OK)
        goto cleanup;
    for (size_t i = 0; i < n; i++)
        s->dsc[i] = is_rot_dof(s, i) ? 1.0 / s->Lref : 1.0;
    for (size_t l = 0; l < m->nlink; l++) {
        link_setup(m, c, s, l, &s->lk[l]);
        for (size_t e = 0; e < nel; e++)
            if (plane)
                elem_slots_oop(m, s, l, e, s->eidx + 6 * (l * nel + e), s->ecoef + 6 * (l * nel + e));
            else
                elem_slots(m, nel, s->rot0, s->int0, l, e, 1.0 / s->Lref,
                           s->eidx + 6 * (l * nel + e), s->ecoef + 6 * (l * nel + e));
    }
    for (size_t i = 0; i < s->nspr; i++)
        s->sprk[i] /= s->Lref * s->Lref * s->kref;
    sys_lumped(m, s);
    if (n > 0)
        st = sys_order(s, d);

cleanup:
    if (st != TF_OK)
        sys_free(s);
    return st;
}

/* ---- refinement ---------------------------------------------------------- */

/* Eigen-decomposition of a small symmetric p x p matrix A (column-major,
 * destroyed) by cyclic Jacobi rotations: ascending values in th, vectors in
 * Q (p x p, columns). */
static void small_jacobi(size_t p, double *A, double *th, double *Q)
{
    for (size_t i = 0; i < p; i++)
        for (size_t j = 0; j < p; j++)
            Q[i + p * j] = i == j ? 1.0 : 0.0;
    for (int sweep = 0; sweep < 60; sweep++) {
        double off = 0.0, dia = 0.0;
        for (size_t i = 0; i < p; i++) {
            dia += A[i + p * i] * A[i + p * i];
            for (size_t j = i + 1; j < p; j++)
                off += A[i + p * j] * A[i + p * j];
        }
        if (!(off > 1e-32 * dia))
            break;
        for (size_t i = 0; i < p; i++)
            for (size_t j = i + 1; j < p; j++) {
                double apq = A[i + p * j];
                if (apq == 0.0)
                    continue;
                double tau = (A[j + p * j] - A[i + p * i]) / (2.0 * apq);
                double t = (tau >= 0 ? 1.0 : -1.0) / (fabs(tau) + sqrt(1.0 + tau * tau));
                double c = 1.0 / sqrt(1.0 + t * t), sn = t * c;
                for (size_t k = 0; k < p; k++) { /* columns i, j */
                    double aki = A[k + p * i], akj = A[k + p * j];
                    A[k + p * i] = c * aki - sn * akj;
                    A[k + p * j] = sn * aki + c * akj;
                }
                for (size_t k = 0; k < p; k++) { /* rows i, j */
                    double aik = A[i + p * k], ajk = A[j + p * k];
                    A[i + p * k] = c * aik - sn * ajk;
                    A[j + p * k] = sn * aik + c * ajk;
                }
                for (size_t k = 0; k < p; k++) {
                    double qki = Q[k + p * i], qkj = Q[k + p * j];
                    Q[k + p * i] = c * qki - sn * qkj;
                    Q[k + p * j] = sn * qki + c * qkj;
                }
            }
    }
    for (size_t i = 0; i < p; i++)
        th[i] = A[i + p * i];
    for (size_t i = 1; i < p; i++) { /* insertion sort, columns along */
        for (size_t j = i; j > 0 && th[j - 1] > th[j]; j--) {
            double t = th[j];
            th[j] = th[j - 1];
            th[j - 1] = t;
            for (size_t k = 0; k < p; k++) {
                t = Q[k + p * j];
                Q[k + p * j] = Q[k + p * (j - 1)];
                Q[k + p * (j - 1)] = t;
            }
        }
    }
}

/* Scratch of inverse iteration. */
typedef struct {
    double *kv, *mv, *t; /* n each                           */
    double *W;           /* n x FEM_CLUSTER_MAX              */
} fem_scr;

/* M-orthonormalise the p columns of Y (modified Gram-Schmidt, twice).
 * 0 when a column is lost (rank deficient). */
static int m_orthonormalise(const fem_sys *s, size_t p, double *Y, double *mv)
{
    size_t n = s->n;
    for (size_t j = 0; j < p; j++) {
        double *y = Y + n * j;
        sys_mv(s, y, mv);
        double n0 = dot(n, y, mv);
        if (!(n0 > 0) || !isfinite(n0))
            return 0;
        for (int pass = 0; pass < 2; pass++)
            for (size_t i = 0; i < j; i++) {
                const double *q = Y + n * i;
                sys_mv(s, q, mv);
                double c = dot(n, y, mv);
                for (size_t k = 0; k < n; k++)
                    y[k] -= c * q[k];
            }
        sys_mv(s, y, mv);
        double n1 = dot(n, y, mv);
        if (!(n1 > 1e-20 * n0) || !isfinite(n1))
            return 0;
        double sc = 1.0 / sqrt(n1);
        for (size_t k = 0; k < n; k++)
            y[k] *= sc;
    }
    return 1;
}

/* Rayleigh-Ritz on the M-orthonormal columns of Y (p <= FEM_CLUSTER_MAX):
 * Ritz values th (ascending) and vectors into W; returns the largest
 * residual ||K w - th M w|| / ||M w|| (strain form), or -1 on failure. */
static double rayleigh_ritz(const fem_sys *s, size_t p, const double *Y, double *W,
                            double *th, fem_scr *w)
{
    size_t n = s->n;
    double A[FEM_CLUSTER_MAX * FEM_CLUSTER_MAX], Q[FEM_CLUSTER_MAX * FEM_CLUSTER_MAX];
    for (size_t i = 0; i < p; i++)
        for (size_t j = 0; j <= i; j++)
            A[i + p * j] = A[j + p * i] = sys_energy(s, Y + n * i, Y + n * j);
    small_jacobi(p, A, th, Q);
    double worst = 0.0;
    for (size_t j = 0; j < p; j++) {
        double *v = W + n * j;
        for (size_t k = 0; k < n; k++) {
            double t = 0.0;
            for (size_t i = 0; i < p; i++)
                t += Y[k + n * i] * Q[i + p * j];
            v[k] = t;
        }
        sys_kv(s, v, w->kv);
        sys_mv(s, v, w->mv);
        double rn = 0.0, mn = 0.0;
        for (size_t k = 0; k < n; k++) {
            double r = w->kv[k] - th[j] * w->mv[k];
            rn += r * r;
            mn += w->mv[k] * w->mv[k];
        }
        if (!isfinite(rn) || !(mn > 0) || !isfinite(th[j]))
            return -1.0;
        double r = sqrt(rn / mn);
        if (r > worst) worst = r;
    }
    return worst;
}

/* A deterministic start block for inverse iteration: p columns of n
 * pseudo-random values in [-1, 1) (a fixed linear congruential sequence,
 * so that every run computes the same numbers). */
static void start_block(size_t n, size_t p, double *Y)
{
    uint64_t x = 0x9E3779B97F4A7C15u;
    for (size_t k = 0; k < n * p; k++) {
        x = x * 6364136223846793005u + 1442695040888963407u;
        Y[k] = (double)(x >> 11) * (2.0 / 9007199254740992.0) - 1.0;
    }
}

/* Y = (K [+ G] - theta M)^-1 M Y, column by column, with the band LU
 * factors in AB (band order). */
static tf_status invit_step(const fem_sys *s, size_t p, double *Y, const double *AB, size_t ldab,
                            const int *ipiv, fem_scr *w)
{
    size_t n = s->n;
    for (size_t j = 0; j < p; j++) {
        double *y = Y + n * j;
        sys_mv(s, y, w->kv);
        for (size_t i = 0; i < n; i++)
            w->t[s->iperm[i]] = w->kv[i];
        tf_status st = tf_la_band_solve(n, s->bw, s->bw, AB, ldab, ipiv, w->t);
        if (st != TF_OK)
            return st;
        for (size_t i = 0; i < n; i++)
            y[i] = w->t[s->iperm[i]];
    }
    return TF_OK;
}

/* The eigenvectors of a cluster of p <= FEM_CLUSTER_MAX eigenvalues lam
 * (scaled, from the transformed problem), by block inverse iteration from
 * start_block with the banded LU of K [+ G] - theta M at their mean theta
 * (one factorisation), Rayleigh-Ritz in the strain energy form after each
 * step, until the values settle to working precision (at most
 * FEM_INVIT_STEPS steps).  lam is replaced by the Ritz values, V (n x p)
 * receives the M-orthonormal Ritz vectors, aerr[j] the rounding level of
 * the assembled matrices along them, eps |v|^T |K| |v|.  TF_ERR_NUMERIC
 * when a Ritz value lands more than tol[j] + FEM_REFINE_GUARD aerr[j] from
 * lam[j] (the iteration found another eigenvalue) or the block loses rank.
 * AB: ldab x n band scratch (ldab = 3 bw + 1); ipiv: n. */
static tf_status cluster_vectors(const fem_sys *s, size_t p, double *lam, double *V,
                                 const double *tol, double *aerr, double *AB, size_t ldab, int *ipiv,
                                 fem_scr *w)
{
    size_t n = s->n;
    double th[FEM_CLUSTER_MAX], prev[FEM_CLUSTER_MAX], theta = 0.0;
    int singular;
    for (size_t j = 0; j < p; j++)
        theta += lam[j] / (double)p;
    fem_comb shifted = sys_stiffness(s);
    shifted.c[FEM_M] = -theta;
    sys_assemble_band(s, &shifted, AB, ldab);
    tf_status st0 = tf_la_band_lu(n, s->bw, s->bw, AB, ldab, ipiv, &singular);
    if (st0 != TF_OK)
        return st0;
    if (singular) {
        /* theta is an eigenvalue of the assembled pencil to roundoff (a
         * bar's rigid motion at 0, where theta M is below the rounding of
         * K): as in LAPACK's dstein, an exactly zero pivot of U becomes eps
         * times the largest, so that the solve amplifies that null
         * direction instead of dividing by zero */
        double big = 0.0;
        for (size_t j = 0; j < n; j++)
            if (fabs(AB[2 * s->bw + ldab * j]) > big) big = fabs(AB[2 * s->bw + ldab * j]);
        for (size_t j = 0; j < n; j++)
            if (AB[2 * s->bw + ldab * j] == 0.0)
                AB[2 * s->bw + ldab * j] = DBL_EPSILON * (big > 0 ? big : 1.0);
    }
    start_block(n, p, V);
    for (int it = 0; it < FEM_INVIT_STEPS; it++) {
        tf_status st = invit_step(s, p, V, AB, ldab, ipiv, w);
        if (st != TF_OK)
            return st;
        if (!m_orthonormalise(s, p, V, w->mv) || rayleigh_ritz(s, p, V, w->W, th, w) < 0)
            return TF_ERR_NUMERIC;
        memcpy(V, w->W, n * p * sizeof *V);
        double moved = it == 0 ? HUGE_VAL : 0.0;
        for (size_t j = 0; it > 0 && j < p; j++)
            if (fabs(th[j] - prev[j]) > moved * fabs(th[j]))
                moved = fabs(th[j] - prev[j]) / fabs(th[j]);
        memcpy(prev, th, p * sizeof *prev);
        if (moved <= 16.0 * DBL_EPSILON)
            break; /* settled: another step buys nothing */
    }
    for (size_t j = 0; j < p; j++) {
        aerr[j] = DBL_EPSILON * sys_abs_energy(s, V + n * j);
        if (!(fabs(th[j] - lam[j]) <= tol[j] + FEM_REFINE_GUARD * aerr[j]))
            return TF_ERR_NUMERIC;
    }
    memcpy(lam, th, p * sizeof *lam);
    return TF_OK;
}

/* ---- the solve, step by step ---------------------------------------------- */

/* The arrays of one solve (memory O(n bw), no n x n matrix). */
typedef struct {
    double *SA, *SB; /* ldsb x n upper band storage: M and K [+ G] - sigma M */
    size_t ldsb;     /* bw + 1                                            */
    double *mu;      /* n: eigenvalues of M x = mu (K [+ G] - sigma M) x  */
    double *w;       /* n: eigenvalues lambda = sigma + 1/mu (scaled),
                      * ascending                                         */
    double *aerr;    /* n: rounding level of the assembled matrices along
                      * each refined vector (cluster_vectors)             */
    double *Z;       /* n x mfound: their eigenvectors, M-orthonormal      */
    size_t *order;   /* mfound: the kept pairs by ascending eigenvalue     */
    double *AB;      /* ldab x n: band LU scratch of K - theta M           */
    size_t ldab;     /* 3 bw + 1                                           */
    int *ipiv;       /* n                                                  */
    double tol[FEM_CLUSTER_MAX]; /* guards of cluster_vectors             */
    fem_scr scr;     /* inverse iteration vectors                          */
    size_t mfound;   /* eigenvalues the transformed problem returned       */
    double sigma;    /* the shift (scaled), below every eigenvalue         */
    double lmax;     /* lower bound of the largest eigenvalue: max K_ii/M_ii */
    size_t nbuck;    /* buckled modes: negative eigenvalues of K + G       */
    size_t skip;     /* nbuck + o->nzero: the lowest pairs not reported     */
} fem_work;

static void work_free(fem_work *w)
{
    free(w->SA);
    free(w->SB);
    free(w->mu);
    free(w->w);
    free(w->aerr);
    free(w->Z);
    free(w->order);
    free(w->AB);
    free(w->ipiv);
    free(w->scr.kv);
    free(w->scr.mv);
    free(w->scr.t);
    free(w->scr.W);
    memset(w, 0, sizeof *w);
}

tf_status tf_fem_solve_cost(size_t n, size_t bw, size_t nvec, double *work, double *bytes)
{
    double dn = (double)n, db = (double)bw, dv = (double)nvec;
    if (!work || !bytes)
        return TF_ERR_INTERNAL;
    /* transformed eigenvalues (dsbgvx): reduction and tridiagonalisation
     * ~6 n^2 bw, split Cholesky n bw^2; per wanted vector a band LU
     * ~2 n bw^2 and a few band solves */
    *work = 6.0 * dn * dn * db + dn * db * db + dv * (2.0 * dn * db * db + 24.0 * dn * db);
    /* two symmetric bands, the LU band, the vectors and 8 scratch columns */
    *bytes = sizeof(double) * dn * (2.0 * (db + 1.0) + 3.0 * db + 1.0 + dv + 3.0 + FEM_CLUSTER_MAX);
    return TF_OK;
}

tf_status tf_fem_cost(const tf_model *m, size_t nel, int plane, size_t nvec, size_t *n, double *work,
                      double *bytes, tf_diag *d)
{
    tf_status st;
    fem_sys s;
    size_t ntr, nslot;
    if (!m || !n || !work || !bytes)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: NULL argument");
    if (!m->topo || !m->topo->dofs || (plane && !tf_model_has_oop(m)))
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: model not finalised or without out-of-plane data");
    if (nel == 0)
        return tf_diag_set(d, TF_ERR_USAGE, 0, "fem: the number of elements per link must be at least 1");
    if ((st = count_dofs(m, nel, &ntr, n, &nslot, d)) != TF_OK || (st = index_range(*n, d)) != TF_OK)
        return st;
    tf_config *c = tf_config_alloc(m);
    if (!c)
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "fem: out of memory for a configuration");
    tf_config_reference(m, c);
    if ((st = check_args(m, c, nel, d)) == TF_OK && (st = sys_build(m, c, nel, NULL, plane, &s, d)) == TF_OK) {
        *n = s.n;
        st = tf_fem_solve_cost(s.n, s.bw, nvec < s.n ? nvec : s.n, work, bytes);
        sys_free(&s);
    }
    tf_config_free(c);
    return st;
}

/* Everything but the eigenvectors.  TF_ERR_NOMEM when a band storage
 * overflows size_t or an allocation fails. */
static tf_status work_alloc(const fem_sys *s, fem_work *w, tf_diag *d)
{
    size_t n = s->n, nab, nsb, nblk;
    w->ldab = 3 * s->bw + 1; /* bw < n: no overflow */
    w->ldsb = s->bw + 1;
    if (!mul_ok(w->ldab, n, &nab) || nab > SIZE_MAX / sizeof(double) || !mul_ok(w->ldsb, n, &nsb) ||
        !mul_ok(n, FEM_CLUSTER_MAX, &nblk) || nblk > SIZE_MAX / sizeof(double))
        return tf_diag_set(d, TF_ERR_NOMEM, 0,
                           "fem: the band storage (%zu x %zu) overflows size_t (fewer elements)",
                           w->ldab, n);
    w->SA = alloc_array(nsb, sizeof *w->SA);
    w->SB = alloc_array(nsb, sizeof *w->SB);
    w->mu = alloc_array(n, sizeof *w->mu);
    w->w = alloc_array(n, sizeof *w->w);
    w->aerr = alloc_array(n, sizeof *w->aerr);
    w->AB = alloc_array(nab, sizeof *w->AB);
    w->ipiv = alloc_array(n, sizeof *w->ipiv);
    w->scr.kv = alloc_array(n, sizeof *w->scr.kv);
    w->scr.mv = alloc_array(n, sizeof *w->scr.mv);
    w->scr.t = alloc_array(n, sizeof *w->scr.t);
    w->scr.W = alloc_array(nblk, sizeof *w->scr.W);
    if (!w->SA || !w->SB || !w->mu || !w->w || !w->aerr || !w->AB || !w->ipiv || !w->scr.kv || !w->scr.mv ||
        !w->scr.t || !w->scr.W)
        return tf_diag_set(d, TF_ERR_NOMEM, 0,
                           "fem: out of memory for the band matrices of %zu DOFs (%.3g MB)", n,
                           (2.0 * (double)nsb + (double)nab) * sizeof(double) / 1e6);
    return TF_OK;
}

/* The eigenvectors of the ncol lowest pairs (ncol <= n). */
static tf_status work_alloc_vectors(const fem_sys *s, fem_work *w, size_t ncol, tf_diag *d)
{
    size_t nz;
    if (!mul_ok(s->n, ncol, &nz) || nz > SIZE_MAX / sizeof(double))
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "fem: %zu eigenvectors of %zu DOFs overflow size_t",
                           ncol, s->n);
    w->Z = alloc_array(nz, sizeof *w->Z);
    w->order = alloc_array(ncol, sizeof *w->order);
    if (!w->Z || !w->order)
        return tf_diag_set(d, TF_ERR_NOMEM, 0,
                           "fem: out of memory for %zu eigenvectors of %zu DOFs (%.3g MB)", ncol,
                           s->n, (double)nz * sizeof(double) / 1e6);
    return TF_OK;
}

/* Arguments, options and the problem size, before anything is built. */
static tf_status solve_check(const tf_model *m, const tf_config *c, const tf_fem_opts *o, int plane,
                             tf_diag *d)
{
    tf_status st;
    if ((st = check_args(m, c, o->nel, d)) != TF_OK)
        return st;
    if (o->nmodes == 0 && !(o->fmax_hz > 0))
        return tf_diag_set(d, TF_ERR_USAGE, 0, "fem: neither a number of modes nor a frequency limit asked");
    if (o->fmax_hz > 0 && !isfinite(o->fmax_hz))
        return tf_diag_set(d, TF_ERR_USAGE, 0, "fem: frequency limit is not finite");
    if (o->preload)
        for (size_t k = 0; k < 3 * m->nlink; k++)
            if (!isfinite(o->preload[k]))
                return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: the preload of link %s is not finite",
                                   link_name(m, k / 3));
    if (plane && !tf_model_has_oop(m))
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: a section without out-of-plane data");
    /* the in-plane count (out of plane it is about the same: 3 per node) */
    size_t ntr, n, nslot;
    if ((st = count_dofs(m, o->nel, &ntr, &n, &nslot, d)) != TF_OK)
        return st;
    return index_range(n, d);
}

/* SA = M, SB = K [+ G] - sigma M in upper band storage; the first time
 * (w->lmax == 0) also w->lmax = max K_ii / M_ii. */
static void band_pencil(const fem_sys *s, fem_work *w)
{
    size_t n = s->n, ld = w->ldsb, bw = s->bw;
    fem_comb kc = sys_stiffness(s);
    sys_assemble_sband(s, &FEM_MASS, w->SA, ld);
    sys_assemble_sband(s, &kc, w->SB, ld);
    if (w->lmax == 0.0)
        for (size_t j = 0; j < n; j++) {
            double q = w->SB[bw + ld * j] / w->SA[bw + ld * j];
            if (q > w->lmax) w->lmax = q;
        }
    for (size_t k = 0; k < ld * n; k++)
        w->SB[k] -= w->sigma * w->SA[k];
}

/* The lowest eigenvalues lambda of (K [+ G]) v = lambda M v into
 * w->w[0..w->mfound), ascending, through the transformed problem
 * M v = mu (K [+ G] - sigma M) v, mu = 1 / (lambda - sigma): its largest mu
 * are the lowest lambda, each computed to about eps mu_max absolute, so the
 * lowest modes are the best-conditioned however fine or graded the mesh
 * (the largest eigenvalues, of the shortest elements, become the smallest
 * mu).  r > 0: the r lowest; r == 0: every one below lam_hi.  sigma starts
 * at -s->lam0 and is moved down (times 4) while K [+ G] - sigma M is not
 * positive definite (a buckled preload). */
static tf_status band_eigenvalues(const fem_sys *s, fem_work *w, size_t r, double lam_hi, tf_diag *d)
{
    size_t n = s->n;
    w->sigma = -s->lam0;
    for (int attempt = 0; attempt < FEM_SHIFT_TRIES; attempt++, w->sigma *= 4.0) {
        int notpd;
        size_t m = 0;
        band_pencil(s, w);
        tf_status st = r > 0 ? tf_la_sbgv_values(n, s->bw, w->SA, w->SB, w->ldsb, n - r + 1, n, 0.0,
                                                 0.0, w->mu, &m, &notpd)
                             : tf_la_sbgv_values(n, s->bw, w->SA, w->SB, w->ldsb, 0, 0,
                                                 1.0 / (lam_hi - w->sigma), DBL_MAX, w->mu, &m, &notpd);
        if (st != TF_OK)
            return tf_diag_set(d, st, 0, "fem: banded generalized eigenproblem (dsbgvx) failed on %zu DOFs: %s",
                               n, tf_status_name(st));
        if (notpd)
            continue;
        for (size_t k = 0; k < m; k++)
            w->w[k] = w->sigma + 1.0 / w->mu[m - 1 - k];
        w->mfound = m;
        return TF_OK;
    }
    return tf_diag_set(d, TF_ERR_NUMERIC, 0,
                       "fem: K + K_g - sigma M is not positive definite for any shift down to %g "
                       "rad^2/s^2: the preload is not bounded by the mass", w->sigma * (s->kref / s->mref));
}

/* Absolute roundoff of w->w[k] from the transformed problem:
 * eps mu_max / mu_k^2 = eps (lambda_k - sigma)^2 / (lambda_0 - sigma). */
static double eig_err(const fem_work *w, size_t k)
{
    double a = w->w[k] - w->sigma, b = w->w[0] - w->sigma;
    return DBL_EPSILON * a * a / b;
}

/* The eigenvalues the solve needs: w->nbuck (the negative eigenvalues of
 * K + G; with zero modes to skip, those below -TF_FEM_BUCKLE_REL
 * lambda_max, so that roundoff on the zero modes is not counted), w->skip
 * = w->nbuck + o->nzero, then the o->nmodes lowest after them, or every
 * one below the frequency limit (plus those within 1e-8 above it: the
 * limit is settled after refinement). */
static tf_status solve_eigenvalues(const fem_sys *s, const tf_fem_opts *o, fem_work *w, tf_diag *d)
{
    size_t n = s->n, r = 0;
    double lam_hi = 0.0;
    if (o->fmax_hz > 0) {
        double wf = 2.0 * TF_PI * o->fmax_hz;
        lam_hi = wf * wf / (s->kref / s->mref) * (1.0 + 1e-8);
    } else {
        r = o->nzero + o->nmodes;
        if (r < o->nzero || r > n) r = n;
    }
    for (;;) {
        tf_status st = band_eigenvalues(s, w, r, lam_hi, d);
        if (st != TF_OK)
            return st;
        double below = o->nzero > 0 ? -TF_FEM_BUCKLE_REL * w->lmax : 0.0;
        w->nbuck = 0;
        while (s->geo && w->nbuck < w->mfound && w->w[w->nbuck] < below)
            w->nbuck++;
        w->skip = w->nbuck + o->nzero; /* both <= n */
        /* the buckled ones took places of the wanted: ask for more */
        if (r == 0 || r == n || w->skip + o->nmodes <= r)
            return TF_OK;
        r = w->skip + o->nmodes < n ? w->skip + o->nmodes : n;
    }
}

/* End (exclusive) of the cluster of (nearly) equal eigenvalues from k0. */
static size_t cluster_end(const fem_work *w, size_t k0, size_t kend)
{
    const double *lam = w->w;
    size_t k1;
    for (k1 = k0 + 1; k1 < kend && k1 - k0 < FEM_CLUSTER_MAX; k1++)
        if (!(lam[k1] - lam[k1 - 1] <=
              FEM_CLUSTER_REL * fabs(lam[k1]) + FEM_REFINE_GUARD * (eig_err(w, k1) + eig_err(w, k1 - 1))))
            break;
    return k1;
}

/* The vectors of the pairs k0..k1-1 (cluster_vectors), their values
 * replaced by the Ritz values. */
static tf_status vectors_of(const fem_sys *s, fem_work *w, size_t k0, size_t k1, tf_diag *d)
{
    for (size_t k = k0; k < k1; k++)
        w->tol[k - k0] = FEM_REFINE_GUARD * eig_err(w, k) + 0.5 * FEM_CLUSTER_REL * fabs(w->w[k]);
    tf_status st = cluster_vectors(s, k1 - k0, w->w + k0, w->Z + s->n * k0, w->tol, w->aerr + k0,
                                   w->AB, w->ldab, w->ipiv, &w->scr);
    if (st != TF_OK)
        return tf_diag_set(d, st, 0, "fem: inverse iteration on eigenvalues %zu to %zu failed: %s",
                           k0 + 1, k1, tf_status_name(st));
    return TF_OK;
}

/* The vectors and refined values of the kept pairs, in clusters of (nearly)
 * equal eigenvalues so that their vectors stay independent; a kept value
 * must then be elastic. */
static tf_status refine_kept(const fem_sys *s, const tf_fem_opts *o, fem_work *w, tf_diag *d)
{
    double *lam = w->w;
    for (size_t k0 = w->skip, k1; k0 < w->mfound; k0 = k1) {
        k1 = cluster_end(w, k0, w->mfound);
        tf_status st = vectors_of(s, w, k0, k1, d);
        if (st != TF_OK)
            return st;
        /* A zero-frequency mode refines to ~eps aerr (its strains vanish
         * to roundoff); an elastic one stays far above. */
        for (size_t k = k0; k < k1; k++)
            if (!(lam[k] > FEM_ZERO_REL * w->aerr[k]) || !isfinite(lam[k]))
                return tf_diag_set(d, TF_ERR_NUMERIC, 0,
                                   "fem: eigenvalue %zu (after %zu zero modes) is zero to roundoff "
                                   "(%g rad^2/s^2): more zero-frequency modes than expected",
                                   k + 1, o->nzero, lam[k] * (s->kref / s->mref));
    }
    return TF_OK;
}

/* The skipped modes after the buckled ones must be zero modes: refine the
 * top cluster of them and check (a missed elastic mode is worse than an
 * error; with a preload, so is a missed buckled one). */
static tf_status check_skipped(const fem_sys *s, const tf_fem_opts *o, fem_work *w, tf_diag *d)
{
    double *lam = w->w;
    if (o->nzero == 0)
        return TF_OK;
    size_t k1 = w->skip, k0 = k1 - 1;
    while (k0 > w->nbuck && k1 - k0 < FEM_CLUSTER_MAX &&
           lam[k0] - lam[k0 - 1] <= FEM_CLUSTER_REL * fabs(lam[k0]) +
                                       FEM_REFINE_GUARD * (eig_err(w, k0) + eig_err(w, k0 - 1)))
        k0--;
    tf_status st = vectors_of(s, w, k0, k1, d);
    if (st != TF_OK)
        return st;
    /* with a preload a zero mode's refined value is polluted by the
     * (possibly negative, near) geometric terms: the counting threshold */
    for (size_t k = k0; k < k1; k++) {
        double tol = s->geo ? TF_FEM_BUCKLE_REL * w->lmax : FEM_ZERO_REL * w->aerr[k];
        if (lam[k] > tol)
            return tf_diag_set(d, TF_ERR_NUMERIC, 0,
                               "fem: eigenvalue %zu of the %zu skipped as zero-frequency modes "
                               "is not zero (%g Hz): fewer zero modes than expected",
                               k + 1, o->nzero, sqrt(lam[k] * (s->kref / s->mref)) / (2.0 * TF_PI));
        else if (s->geo && lam[k] < -tol)
            return tf_diag_set(d, TF_ERR_NUMERIC, 0,
                               "fem: eigenvalue %zu of the %zu skipped as zero-frequency modes "
                               "is negative (%g rad^2/s^2): a buckled mode too close to zero to "
                               "count, or fewer zero modes than expected",
                               k + 1, o->nzero, lam[k] * (s->kref / s->mref));
    }
    return TF_OK;
}

/* w->order[0..nkeep): the kept pairs by ascending eigenvalue (refinement
 * may swap near-equal ones); returns how many of them to report: those
 * below the frequency limit, or the o->nmodes lowest. */
static size_t select_kept(const fem_sys *s, const tf_fem_opts *o, fem_work *w)
{
    size_t nkeep = w->mfound - w->skip, *order = w->order, nout = 0;
    const double *lam = w->w;
    double lam_scale = s->kref / s->mref;
    for (size_t i = 0; i < nkeep; i++)
        order[i] = w->skip + i;
    for (size_t i = 1; i < nkeep; i++) {
        size_t t = order[i], j = i;
        while (j > 0 && lam[order[j - 1]] > lam[t]) {
            order[j] = order[j - 1];
            j--;
        }
        order[j] = t;
    }
    for (size_t i = 0; i < nkeep; i++) {
        double f = sqrt(lam[order[i]] * lam_scale) / (2.0 * TF_PI);
        if (o->fmax_hz > 0 && !(f < o->fmax_hz))
            break;
        nout++;
    }
    if (o->fmax_hz <= 0 && nout > o->nmodes)
        nout = o->nmodes;
    return nout;
}

/* res from the nout first selected pairs: frequencies, vectors in physical
 * units with their sign fixed, the roundoff estimate. */
static tf_status fill_result(const fem_sys *s, const tf_fem_opts *o, const fem_work *w,
                             size_t nout, tf_fem_result *res, tf_diag *d)
{
    size_t n = s->n;
    double lam_scale = s->kref / s->mref;
    res->freq_hz = alloc_array(nout, sizeof *res->freq_hz);
    if (o->want_vectors)
        res->vec = alloc_array(n * nout, sizeof *res->vec); /* nout <= n, n * n fits */
    if (!res->freq_hz || (o->want_vectors && !res->vec))
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "fem: out of memory for %zu modes of %zu DOFs",
                           nout, n);
    double vsc = 1.0 / sqrt(s->mref); /* M-normalised in physical units */
    for (size_t i = 0; i < nout; i++) {
        size_t k = w->order[i];
        res->freq_hz[i] = sqrt(w->w[k] * lam_scale) / (2.0 * TF_PI);
        if (res->vec) {
            const double *v = w->Z + n * k;
            double big = 0.0;
            for (size_t j = 0; j < n; j++)
                if (fabs(v[j]) > fabs(big)) big = v[j];
            double sg = big < 0 ? -1.0 : 1.0;
            for (size_t j = 0; j < n; j++)
                res->vec[j + n * i] = sg * v[j] * s->dsc[j] * vsc;
        }
    }
    res->nfreq = nout;
    /* the transformed problem's roundoff relative to the kept eigenvalues */
    res->roundoff_rel = 0.0;
    for (size_t i = 0; i < nout; i++) {
        size_t k = w->order[i];
        double q = (eig_err(w, k) + w->aerr[k]) / w->w[k];
        if (q > res->roundoff_rel) res->roundoff_rel = q;
    }
    return TF_OK;
}

void tf_fem_result_clear(tf_fem_result *res)
{
    if (!res)
        return;
    free(res->freq_hz);
    free(res->vec);
    memset(res, 0, sizeof *res);
}

tf_status tf_fem_solve(const tf_model *m, const tf_config *c, const tf_fem_opts *o,
                       tf_fem_result *res, tf_diag *d)
{
    return tf_fem_solve_plane(m, c, o, 0, res, d);
}

tf_status tf_fem_unknowns(const tf_model *m, size_t nel, int plane, size_t *n, tf_diag *d)
{
    size_t ntr, nslot, njd = 0, *jdof = NULL;
    tf_dofmap *om = NULL;
    *n = 0;
    if (nel == 0)
        return tf_diag_set(d, TF_ERR_USAGE, 0, "fem: no elements per link");
    if (!plane)
        return count_dofs(m, nel, &ntr, n, &nslot, d);
    if (!tf_model_has_oop(m))
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: a section without out-of-plane data");
    if (tf_dofmap_build_oop(m, &om) != TF_OK || !(jdof = alloc_array(om->n, sizeof *jdof))) {
        tf_dofmap_free(om);
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "fem: out of memory for the out-of-plane map");
    }
    oop_used(m, om, jdof);
    for (size_t u = 0; u < om->n; u++)
        njd += jdof[u] != TF_NONE;
    free(jdof);
    tf_dofmap_free(om);
    return count_dofs_n(m, njd, nel, n, &nslot, d);
}

tf_status tf_fem_solve_plane(const tf_model *m, const tf_config *c, const tf_fem_opts *o, int plane,
                             tf_fem_result *res, tf_diag *d)
{
    tf_status st;
    fem_sys s;
    fem_work w;
    size_t nout;
    if (!res || !o)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: NULL argument");
    memset(res, 0, sizeof *res);
    if ((st = solve_check(m, c, o, plane, d)) != TF_OK)
        return st;
    if ((st = sys_build(m, c, o->nel, o->preload, plane, &s, d)) != TF_OK)
        return st;
    memset(&w, 0, sizeof w);
    res->ndof = s.n;
    if (s.n == 0 || o->nzero >= s.n)
        goto done; /* nothing elastic to solve for */
    if ((st = work_alloc(&s, &w, d)) != TF_OK)
        goto done;
    if ((st = solve_eigenvalues(&s, o, &w, d)) != TF_OK || w.mfound <= w.skip)
        goto done;
    if ((st = work_alloc_vectors(&s, &w, w.mfound, d)) != TF_OK)
        goto done;
    if ((st = refine_kept(&s, o, &w, d)) != TF_OK || (st = check_skipped(&s, o, &w, d)) != TF_OK)
        goto done;
    nout = select_kept(&s, o, &w);
    if (nout > 0)
        st = fill_result(&s, o, &w, nout, res, d);

done:
    if (st != TF_OK)
        tf_fem_result_clear(res);
    else
        res->nbuckled = w.nbuck;
    work_free(&w);
    sys_free(&s);
    return st;
}

/* ---- mode shapes and matrices --------------------------------------------- */

tf_status tf_fem_link_displacement(const tf_model *m, const tf_config *c,
                                   const tf_fem_opts *o, const tf_fem_result *res,
                                   size_t mode, size_t link, double s_m,
                                   double *dx, double *dy)
{
    tf_status st;
    if (!o || !res || !dx || !dy)
        return TF_ERR_INTERNAL;
    if ((st = check_args(m, c, o->nel, NULL)) != TF_OK)
        return st;
    if (!res->vec || mode >= res->nfreq || link >= m->nlink)
        return TF_ERR_INTERNAL;
    size_t ntr, n, nslot, nel = o->nel;
    if ((st = count_dofs(m, nel, &ntr, &n, &nslot, NULL)) != TF_OK)
        return st;
    if (n != res->ndof)
        return TF_ERR_INTERNAL;
    double L = c->len[link], tol = 1e-9 * L;
    if (!(s_m >= -tol && s_m <= L + tol))
        return TF_ERR_INTERNAL;
    if (s_m < 0) s_m = 0;
    if (s_m > L) s_m = L;

    double h = L / (double)nel;
    size_t e = (size_t)(s_m / h);
    if (e >= nel) e = nel - 1;
    double xi = (s_m - (double)e * h) / h;
    if (xi < 0) xi = 0;
    if (xi > 1) xi = 1;

    size_t idx[6];
    double coef[6], g[6];
    elem_slots(m, nel, ntr, ntr + m->topo->nrot, link, e, 1.0, idx, coef);
    gather(idx, coef, res->vec + n * mode, g);

    tf_beam b = tf_model_beam(m, link);
    double phi = shear_phi(&b, h);
    double cs = cos(c->phi[link]), sn = sin(c->phi[link]);
    double u1 = cs * g[0] + sn * g[1], w1 = -sn * g[0] + cs * g[1];
    double u2 = cs * g[3] + sn * g[4], w2 = -sn * g[3] + cs * g[4];
    double N[4];
    shape_w(xi, h, phi, N);
    double u = (1.0 - xi) * u1 + xi * u2;
    double wv = N[0] * w1 + N[1] * g[2] + N[2] * w2 + N[3] * g[5];
    *dx = cs * u - sn * wv;
    *dy = sn * u + cs * wv;
    return TF_OK;
}

/* Out of plane: the displacement sampler of one mode (tf_fem_shape_oop). */
typedef struct {
    const tf_model *m;
    const tf_config *c;
    const fem_sys *s; /* its out-of-plane map and slots only, Lref = 1 */
    const double *v;  /* the mode's vector, physical units            */
} oop_sample_ctx;

/* dz (m) and twist (rad) at arc length s_m of link, in physical units:
 * local (twist, w, slope) = R (rx, ry, w) at both element ends (link_rot),
 * w by the transverse shape functions on (w, slope), the twist linear. */
static tf_status oop_sample(void *ctx, size_t link, double s_m, double *dz, double *twist)
{
    const oop_sample_ctx *q = ctx;
    size_t nel = q->s->nel, idx[6];
    double L = q->c->len[link], h = L / (double)nel, coef[6], g[6], N[4], ts = 1.0;
    double sc = fmin(fmax(s_m, 0.0), L);
    size_t e = (size_t)(sc / h);
    if (e >= nel) e = nel - 1;
    double xi = fmin(fmax((sc - (double)e * h) / h, 0.0), 1.0);
    elem_slots_oop(q->m, q->s, link, e, idx, coef);
    gather(idx, coef, q->v, g);
    double cs = cos(q->c->phi[link]), sn = sin(q->c->phi[link]);
    double t1 = cs * g[0] + sn * g[1], t2 = cs * g[3] + sn * g[4];
    double r1 = sn * g[0] - cs * g[1], r2 = sn * g[3] - cs * g[4];
    tf_beam b = tf_model_beam_oop(q->m, link, &ts);
    shape_w(xi, h, shear_phi(&b, h), N);
    *dz = N[0] * g[2] + N[1] * r1 + N[2] * g[5] + N[3] * r2;
    *twist = (1.0 - xi) * t1 + xi * t2;
    return TF_OK;
}

/* Out of plane: the map and slots of the system of res's mesh (o->nel) in
 * physical units (Lref = kref = 1, o->preload; no matrices), for reading
 * mode `mode` of res.  TF_ERR_INTERNAL, with no message, for arguments
 * that do not fit (tf_fem_shape_oop); TF_ERR_NOMEM.  On failure s is
 * freed. */
static tf_status oop_reader(const tf_model *m, const tf_config *c, const tf_fem_opts *o, const tf_fem_result *res,
                            size_t mode, fem_sys *s)
{
    tf_status st;
    size_t njd = 0, n = 0, nslot;
    memset(s, 0, sizeof *s);
    if (!o || !res)
        return TF_ERR_INTERNAL;
    if ((st = check_args(m, c, o->nel, NULL)) != TF_OK)
        return st;
    if (!res->vec || mode >= res->nfreq || !tf_model_has_oop(m))
        return TF_ERR_INTERNAL;
    s->plane = 1;
    s->nel = o->nel;
    s->nlink = m->nlink;
    s->Lref = 1.0; /* slots with coefficient 1: res->vec is physical */
    s->kref = 1.0;
    s->preload = o->preload;
    if ((st = sys_oop_map(m, s, &njd, NULL)) == TF_OK &&
        (st = count_dofs_n(m, njd, o->nel, &n, &nslot, NULL)) == TF_OK && n != res->ndof)
        st = TF_ERR_INTERNAL;
    s->n = n;
    s->int0 = njd;
    if (st != TF_OK)
        sys_free(s);
    return st;
}

tf_status tf_fem_shape_oop(const tf_model *m, const tf_config *c, const tf_fem_opts *o, const tf_fem_result *res,
                           size_t mode, size_t npts, tf_shape_point *pts)
{
    fem_sys s;
    tf_status st = pts ? oop_reader(m, c, o, res, mode, &s) : TF_ERR_INTERNAL;
    if (st != TF_OK)
        return st;
    oop_sample_ctx q = {m, c, &s, res->vec + s.n * mode};
    st = tf_shape_sample_oop(m, c, npts, oop_sample, &q, pts);
    sys_free(&s);
    return st;
}

/* Element e of link l's energies at omega into a (TF_ENERGY_NLINK), from
 * its global element values g; lk set up in physical units (kref = 1),
 * ea the axial stiffness (out of plane G J, the twist in the axial
 * place), kab the element's bending block, ma and mr its local
 * translational and rotary mass matrices, mt (out of plane; NULL in plane)
 * its torsional one, geo: with the preload's Gauss data. */
static void elem_energy(const fem_link *lk, size_t e, const tf_beam *b, double ea, const double kab[3],
                        const double ma[36], const double mr[36], const double *mt, int geo, double om2,
                        const double g[6], double *a)
{
    double st[3], loc[6], R[9];
    strains(lk, g, st);
    link_rot(lk, R);
    for (int k = 0; k < 6; k++) { /* local = R global at each end */
        const double *r = R + 3 * (k % 3), *gk = g + 3 * (k / 3);
        loc[k] = r[0] * gk[0] + r[1] * gk[1] + r[2] * gk[2];
    }
    /* end moments and the constant shear force of the exact static element:
     * its strain energy is int M^2/(2 EI) + Q^2 h/(2 kGA) */
    double mA = kab[0] * st[1] + kab[1] * st[2], mB = kab[1] * st[1] + kab[2] * st[2];
    double q = (mA + mB) / lk->h, shear = b->kGA > 0 ? 0.5 * q * q * lk->h / b->kGA : 0.0;
    a[TF_ENERGY_EA] += 0.5 * ea / lk->h * st[0] * st[0];
    a[TF_ENERGY_EI] += 0.5 * (st[1] * mA + st[2] * mB) - shear;
    a[TF_ENERGY_KGA] += shear;
    double ta = 0.0, tr = 0.0, tt = 0.0;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            ta += loc[i] * ma[i + 6 * j] * loc[j];
            tr += loc[i] * mr[i + 6 * j] * loc[j];
            if (mt) tt += loc[i] * mt[i + 6 * j] * loc[j];
        }
    a[TF_ENERGY_RHOA] += 0.5 * om2 * ta;
    a[TF_ENERGY_RHOI] += 0.5 * om2 * tr;
    if (mt) a[TF_ENERGY_RHOIP] += 0.5 * om2 * tt;
    if (geo) {
        double c[FEM_NGAUSS], sl[FEM_NGAUSS];
        geo_weights(lk, e, c);
        slopes(lk, g, sl);
        for (int k = 0; k < FEM_NGAUSS; k++)
            a[TF_ENERGY_PRELOAD] += 0.5 * c[k] * sl[k] * sl[k];
    }
}

tf_status tf_fem_link_energies(const tf_model *m, const tf_config *c, const tf_fem_opts *o,
                               const tf_fem_result *res, size_t mode, double omega, double *en)
{
    tf_status st;
    if (!o || !res || !en)
        return TF_ERR_INTERNAL;
    if ((st = check_args(m, c, o->nel, NULL)) != TF_OK)
        return st;
    size_t ntr, n, nslot, nel = o->nel;
    if ((st = count_dofs(m, nel, &ntr, &n, &nslot, NULL)) != TF_OK)
        return st;
    if (!res->vec || mode >= res->nfreq || n != res->ndof)
        return TF_ERR_INTERNAL;
    fem_sys s0;
    memset(&s0, 0, sizeof s0);
    s0.preload = o->preload;
    s0.kref = 1.0; /* physical units */
    for (size_t l = 0; l < m->nlink; l++) {
        tf_beam b = tf_model_beam(m, l);
        fem_link lk;
        memset(&lk, 0, sizeof lk);
        lk.h = c->len[l] / (double)nel;
        lk.cs = cos(c->phi[l]);
        lk.sn = sin(c->phi[l]);
        lk.phi = shear_phi(&b, lk.h);
        double kl[36], kab[3], ma[36], mr[36];
        elem_local_k(lk.h, b.EA, lk.phi, b.EI, kl, kab);
        elem_local_m(lk.h, b.mu, 0.0, lk.phi, ma);
        elem_local_m(lk.h, 0.0, b.rhoI, lk.phi, mr);
        if (o->preload)
            link_geo(&s0, l, &lk);
        double *a = en + TF_ENERGY_NLINK * l;
        for (int i = 0; i < TF_ENERGY_NLINK; i++)
            a[i] = 0.0;
        for (size_t e = 0; e < nel; e++) {
            size_t idx[6];
            double coef[6], g[6];
            elem_slots(m, nel, ntr, ntr + m->topo->nrot, l, e, 1.0, idx, coef);
            gather(idx, coef, res->vec + n * mode, g);
            elem_energy(&lk, e, &b, b.EA, kab, ma, mr, NULL, o->preload != NULL, omega * omega, g, a);
        }
    }
    return TF_OK;
}

/* Out of plane: link l's energies of the mode v (physical) at om2 =
 * omega^2 into a (TF_ENERGY_NLINK), element by element as in plane, the
 * twist in the axial place: G J and the torsional mass rho Ip h/6 [2 1; 1 2]
 * (link_setup), the translational mass on w only. */
static void link_energies_oop(const tf_model *m, const tf_config *c, const fem_sys *s, size_t l, const double *v,
                              double om2, double *a)
{
    double ts = 1.0, kl[36], kab[3], ma[36], mr[36], mt[36] = {0};
    tf_beam b = tf_model_beam_oop(m, l, &ts);
    fem_link lk;
    memset(&lk, 0, sizeof lk);
    lk.h = c->len[l] / (double)s->nel;
    lk.cs = cos(c->phi[l]);
    lk.sn = sin(c->phi[l]);
    lk.oop = 1;
    lk.phi = shear_phi(&b, lk.h);
    elem_local_k(lk.h, b.EA * ts, lk.phi, b.EI, kl, kab);
    elem_local_m(lk.h, b.mu, 0.0, lk.phi, ma);
    elem_local_m(lk.h, 0.0, b.rhoI, lk.phi, mr);
    double mtw = b.mu * ts * lk.h / 6.0;
    ma[0 + 6 * 0] = ma[3 + 6 * 3] = ma[0 + 6 * 3] = ma[3 + 6 * 0] = 0.0; /* the twist: in mt */
    mt[0 + 6 * 0] = mt[3 + 6 * 3] = 2.0 * mtw;
    mt[0 + 6 * 3] = mt[3 + 6 * 0] = mtw;
    if (s->preload)
        link_geo(s, l, &lk);
    for (int i = 0; i < TF_ENERGY_NLINK; i++)
        a[i] = 0.0;
    for (size_t e = 0; e < s->nel; e++) {
        size_t idx[6];
        double coef[6], g[6];
        elem_slots_oop(m, s, l, e, idx, coef);
        gather(idx, coef, v, g);
        elem_energy(&lk, e, &b, b.EA * ts, kab, ma, mr, mt, s->preload != NULL, om2, g, a);
    }
}

/* Out of plane: the unknowns of the map (s->omap order) of the mode v:
 * those with DOFs from v, a tilted free joint's own pair (massless,
 * condensed) by the equilibrium of its springs, sum k_i (r - r_i) = 0. */
static void oop_map_unknowns(const fem_sys *s, const double *v, double *q)
{
    const tf_dofmap *om = s->omap;
    for (size_t u = 0; u < om->n; u++) {
        if (s->jdof[u] != TF_NONE) {
            q[u] = v[s->jdof[u]];
            continue;
        }
        double num = 0.0, den = 0.0;
        for (size_t i = 0; i < om->ncoup; i++)
            if (om->cpl[2 * i + 1] == u) {
                num += om->cpk[i] * v[s->jdof[om->cpl[2 * i]]];
                den += om->cpk[i];
            }
        q[u] = den > 0 ? num / den : 0.0;
    }
}

tf_status tf_fem_energy_oop(const tf_model *m, const tf_config *c, const tf_fem_opts *o, const tf_fem_result *res,
                            size_t mode, double omega, tf_energy *e)
{
    fem_sys s;
    tf_status st = e && e->link && e->joint ? oop_reader(m, c, o, res, mode, &s) : TF_ERR_INTERNAL;
    if (st != TF_OK)
        return st;
    const double *v = res->vec + s.n * mode;
    double *q = alloc_array(s.omap->n + 1, sizeof *q);
    if (!q) {
        sys_free(&s);
        return TF_ERR_NOMEM;
    }
    for (size_t l = 0; l < m->nlink; l++)
        link_energies_oop(m, c, &s, l, v, omega * omega, e->link + TF_ENERGY_NLINK * l);
    oop_map_unknowns(&s, v, q);
    tf_energy_points_oop(m, s.omap, omega, q, e);
    tf_energy_totals(m, e);
    free(q);
    sys_free(&s);
    return TF_OK;
}

/* The system of m in c for the dense inspection functions: *n DOFs, *nn
 * entries of a dense matrix (checked). */
static tf_status dense_setup(const tf_model *m, const tf_config *c, size_t nel, const double *preload,
                             fem_sys *s, size_t *n, size_t *nn, tf_diag *d)
{
    size_t ntr, nslot;
    tf_status st;
    *n = *nn = 0;
    if ((st = check_args(m, c, nel, d)) != TF_OK || (st = count_dofs(m, nel, &ntr, n, &nslot, d)) != TF_OK ||
        (st = dense_size(*n, nn, d)) != TF_OK)
        return st;
    return sys_build(m, c, nel, preload, 0, s, d);
}

/* A new dense matrix of combination comb in physical DOFs (q = dsc .*
 * q_scaled, times ref: kref or mref), or NULL when out of memory. */
static double *dense_physical(const fem_sys *s, size_t nn, const fem_comb *comb, double ref)
{
    size_t n = s->n;
    double *A = alloc_array(nn, sizeof *A);
    if (!A) return NULL;
    sys_assemble(s, comb, A);
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) A[i + n * j] *= (1.0 / (s->dsc[i] * s->dsc[j])) * ref;
    return A;
}

tf_status tf_fem_matrices(const tf_model *m, const tf_config *c, size_t nel,
                          size_t *n_out, double **K_out, double **M_out, tf_diag *d)
{
    fem_sys s;
    size_t n = 0, nn = 0;
    if (!n_out || !K_out || !M_out)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: NULL argument");
    *n_out = 0;
    *K_out = *M_out = NULL;
    tf_status st = dense_setup(m, c, nel, NULL, &s, &n, &nn, d);
    if (st != TF_OK) return st;
    if (n > 0) {
        double *K = dense_physical(&s, nn, &FEM_STIFFNESS, s.kref), *M = dense_physical(&s, nn, &FEM_MASS, s.mref);
        if (!K || !M) {
            free(K);
            free(M);
            st = tf_diag_set(d, TF_ERR_NOMEM, 0, "fem: out of memory for the matrices of %zu DOFs", n);
        } else {
            *n_out = n;
            *K_out = K;
            *M_out = M;
        }
    }
    sys_free(&s);
    return st;
}

tf_status tf_fem_geometric(const tf_model *m, const tf_config *c, size_t nel,
                           const double *preload, size_t *n_out, double **G_out, tf_diag *d)
{
    fem_sys s;
    size_t n = 0, nn = 0;
    if (!n_out || !G_out || !preload)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: NULL argument");
    *n_out = 0;
    *G_out = NULL;
    tf_status st = dense_setup(m, c, nel, preload, &s, &n, &nn, d);
    if (st != TF_OK) return st;
    if (n > 0) {
        double *G = dense_physical(&s, nn, &FEM_GEOMETRIC, s.kref);
        if (!G) st = tf_diag_set(d, TF_ERR_NOMEM, 0, "fem: out of memory for the matrices of %zu DOFs", n);
        else {
            *n_out = n;
            *G_out = G;
        }
    }
    sys_free(&s);
    return st;
}

/* ---- static solve ---------------------------------------------------------- */

/* Consistent load of element e of a link under ql = (qx0, qx1, qy0, qy1)
 * (NULL: none), local (u1 w1 t1 u2 w2 t2) into floc and global slot order
 * into fglob, N and N*m: axial with the linear functions (closed form),
 * transverse with shape_w by the Gauss rule (degree 4: exact). */
static void elem_load(const fem_link *lk, const double *ql, size_t e, double floc[6],
                      double fglob[6])
{
    double h = lk->h, s0 = (double)e * h;
    for (int i = 0; i < 6; i++)
        floc[i] = 0.0;
    if (ql) {
        double xi[FEM_NGAUSS], w[FEM_NGAUSS], qa = ql[0] + ql[1] * s0, qb = ql[1];
        floc[0] = h * (0.5 * qa + qb * h / 6.0);
        floc[3] = h * (0.5 * qa + qb * h / 3.0);
        gauss4(xi, w);
        for (int q = 0; q < FEM_NGAUSS; q++) {
            double Nw[4], cq = w[q] * h * (ql[2] + ql[3] * (s0 + xi[q] * h));
            shape_w(xi[q], h, lk->phi, Nw);
            floc[1] += cq * Nw[0];
            floc[2] += cq * Nw[1];
            floc[4] += cq * Nw[2];
            floc[5] += cq * Nw[3];
        }
    }
    for (int b = 0; b < 6; b += 3) {
        fglob[b] = lk->cs * floc[b] - lk->sn * floc[b + 1];
        fglob[b + 1] = lk->sn * floc[b] + lk->cs * floc[b + 1];
        fglob[b + 2] = floc[b + 2];
    }
}

/* The consistent load vector (scaled: f / kref on the scaled DOFs) of the
 * distributed loads, element by element. */
typedef struct {
    fem_target base;
    const fem_sys *s;
    const double *qlink; /* 4 per link, or NULL */
    const double *ql;    /* the current link's, or NULL */
    double *f;
} load_target;

static void load_link(fem_target *t, const fem_link *lk)
{
    load_target *q = (load_target *)t;
    q->ql = q->qlink ? q->qlink + 4 * (size_t)(lk - q->s->lk) : NULL;
}

static void load_elem(fem_target *t, const fem_link *lk, size_t e, const size_t ix[6],
                      const double cf[6])
{
    load_target *q = (load_target *)t;
    double floc[6], fg[6];
    elem_load(lk, q->ql, e, floc, fg);
    for (int i = 0; i < 6; i++)
        if (ix[i] != TF_NONE)
            q->f[ix[i]] += cf[i] * fg[i] / q->s->kref;
}

/* f (scaled, n) = the consistent load vector of q. */
static void static_rhs(const tf_model *m, const fem_sys *s, const tf_fem_loads *q, double *f)
{
    load_target lt = {{load_link, load_elem, NULL, NULL}, s, q->link, NULL, f};
    double rsc = 1.0 / (s->Lref * s->kref); /* a moment on a scaled rotation */
    memset(f, 0, s->n * sizeof *f);
    sys_scatter(s, &lt.base);
    for (size_t j = 0; q->joint && j < m->njoint; j++) {
        size_t idx[2];
        double coef[2];
        joint_slots(m, j, idx, coef);
        for (int k = 0; k < 2; k++)
            if (idx[k] != TF_NONE)
                f[idx[k]] += coef[k] * q->joint[3 * j + (size_t)k] / s->kref;
        for (size_t r = 0; r < m->topo->nrot; r++)
            if (m->topo->rot[r].kind == TF_ROT_WELDED && m->topo->rot[r].joint == j)
                f[s->rot0 + r] += q->joint[3 * j + 2] * rsc;
    }
    for (size_t r = 0; q->rot && r < m->topo->nrot; r++)
        f[s->rot0 + r] += q->rot[r] * rsc;
}

/* K u = f (scaled) by a banded LU in the band ordering, then two steps of
 * iterative refinement with the residual f - K u in strain form.
 * TF_ERR_CASE when a pivot is exactly zero. */
static tf_status static_solve(const fem_sys *s, const double *f, double *u, tf_diag *d)
{
    size_t n = s->n, ldab = 3 * s->bw + 1, nab;
    double *AB = NULL, *r = NULL, *t = NULL;
    int *ipiv = NULL, singular = 0;
    tf_status st = TF_OK;
    if (!mul_ok(ldab, n, &nab) || nab > SIZE_MAX / sizeof(double))
        return tf_diag_set(d, TF_ERR_NOMEM, 0,
                           "fem: the band storage (%zu x %zu) overflows size_t (fewer elements)",
                           ldab, n);
    AB = alloc_array(nab, sizeof *AB);
    r = alloc_array(n, sizeof *r);
    t = alloc_array(n, sizeof *t);
    ipiv = alloc_array(n, sizeof *ipiv);
    if (!AB || !r || !t || !ipiv) {
        st = tf_diag_set(d, TF_ERR_NOMEM, 0, "fem: out of memory for the static solve of %zu DOFs", n);
        goto cleanup;
    }
    sys_assemble_band(s, &FEM_STIFFNESS, AB, ldab);
    if ((st = tf_la_band_lu(n, s->bw, s->bw, AB, ldab, ipiv, &singular)) != TF_OK) {
        st = tf_diag_set(d, st, 0, "fem: banded LU of K (%zu DOFs) failed: %s", n, tf_status_name(st));
        goto cleanup;
    }
    if (singular) {
        st = tf_diag_set(d, TF_ERR_CASE, 0,
                         "fem: the preload needs a model with no zero-frequency mode "
                         "(the stiffness is singular)");
        goto cleanup;
    }
    memset(u, 0, n * sizeof *u);
    memcpy(r, f, n * sizeof *r);
    for (int it = 0; it < 3; it++) {
        for (size_t i = 0; i < n; i++)
            t[s->iperm[i]] = r[i];
        if ((st = tf_la_band_solve(n, s->bw, s->bw, AB, ldab, ipiv, t)) != TF_OK) {
            st = tf_diag_set(d, TF_ERR_CASE, 0,
                             "fem: the preload needs a model with no zero-frequency mode "
                             "(the static solution is not finite)");
            goto cleanup;
        }
        for (size_t i = 0; i < n; i++)
            u[i] += t[s->iperm[i]];
        sys_kv(s, u, r);
        for (size_t i = 0; i < n; i++)
            r[i] = f[i] - r[i];
    }

cleanup:
    free(AB);
    free(r);
    free(t);
    free(ipiv);
    return st;
}

/* Per link from the static solution u (scaled): the axial force polynomial
 * (N_l(0) from the end-A element, then equilibrium) and, when ends is not
 * NULL, the end forces K_e u_e - f_e of its first and last elements. */
static void static_recover(const fem_sys *s, const tf_fem_loads *q, const double *u,
                           double *npoly, double *ends)
{
    for (size_t l = 0; l < s->nlink; l++) {
        const fem_link *lk = &s->lk[l];
        const double *ql = q->link ? q->link + 4 * l : NULL;
        for (int side = 0; side < 2; side++) {
            size_t e = side == 0 ? 0 : s->nel - 1, k = 6 * (l * s->nel + e);
            double g[6], st[3], fk[6], floc[6], fg[6];
            gather(s->eidx + k, s->ecoef + k, u, g);
            elem_load(lk, ql, e, floc, fg);
            if (side == 0) {
                strains(lk, g, st);
                npoly[3 * l] = s->kref * lk->ea_h * st[0] + floc[0];
                npoly[3 * l + 1] = ql ? -ql[0] : 0.0;
                npoly[3 * l + 2] = ql ? -0.5 * ql[1] : 0.0;
            }
            if (!ends)
                continue;
            apply_k(lk, g, fk);
            for (int i = 0; i < 3; i++)
                ends[6 * l + 3 * (size_t)side + (size_t)i] = s->kref * fk[3 * side + i] - fg[3 * side + i];
        }
    }
}

/* The loads' values must be finite. */
static tf_status static_check(const tf_model *m, const tf_fem_loads *q, tf_diag *d)
{
    const double *arr[3] = {q->link, q->joint, q->rot};
    size_t cnt[3] = {4 * m->nlink, 3 * m->njoint, m->topo->nrot};
    for (int a = 0; a < 3; a++)
        for (size_t k = 0; arr[a] && k < cnt[a]; k++)
            if (!isfinite(arr[a][k]))
                return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: a static load is not finite");
    return TF_OK;
}

tf_status tf_fem_static(const tf_model *m, const tf_config *c, size_t nel, const tf_fem_loads *q,
                        double *npoly, double *ends, tf_diag *d)
{
    tf_status st;
    fem_sys s;
    size_t ntr, n = 0, nslot, nz = 0;
    double *f = NULL, *u = NULL;
    if (!q || !npoly)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "fem: NULL argument");
    if ((st = check_args(m, c, nel, d)) != TF_OK || (st = static_check(m, q, d)) != TF_OK ||
        (st = count_dofs(m, nel, &ntr, &n, &nslot, d)) != TF_OK)
        return st;
    if ((st = tf_rigid_zero_modes(m, c, 1e-6, &nz, d)) != TF_OK)
        return st;
    if (nz > 0)
        return tf_diag_set(d, TF_ERR_CASE, 0,
                           "fem: the preload needs a model with no zero-frequency mode "
                           "(this configuration has %zu)", nz);
    if ((st = sys_build(m, c, nel, NULL, 0, &s, d)) != TF_OK)
        return st;
    f = alloc_array(n, sizeof *f);
    u = alloc_array(n, sizeof *u);
    if (!f || !u) {
        st = tf_diag_set(d, TF_ERR_NOMEM, 0, "fem: out of memory for the static solve of %zu DOFs", n);
        goto cleanup;
    }
    static_rhs(m, &s, q, f);
    if (n > 0 && (st = static_solve(&s, f, u, d)) != TF_OK)
        goto cleanup;
    static_recover(&s, q, u, npoly, ends);

cleanup:
    free(f);
    free(u);
    sys_free(&s);
    return st;
}
