/* tmfreq: one uniform member, local axes: field transfer matrix, exact
 * dynamic stiffness, clamped-clamped frequency count (Wittrick-Williams J0).
 *
 * Conventions (state order, signs, units) are those of src/beam.h.
 * Kernel rules: no stdio, no exit, pure functions, no allocation.
 *
 * Notation used throughout (SI units):
 *   m  = mu omega^2      (N/m^2)   translational inertia per length
 *   j  = rhoI omega^2    (N)       rotary inertia per length
 *   s  = 1/kGA           (1/N)     shear flexibility (0: Euler-Bernoulli)
 *   e  = 1/EI            (1/(N m^2))
 *   beta^4 = m e         (1/m^4)
 *
 * Bending, Timoshenko (Timoshenko 1921; Pestel & Leckie 1963): with
 * q = (w, psi, T, M), q' = B q and
 *       [ 0   1   s   0 ]
 *   B = [ 0   0   0   e ]          det(lambda I - B) = lambda^4 + p lambda^2 - Q,
 *       [-m   0   0   0 ]          p = s m + j e,   Q = m e (1 - s j).
 *       [ 0  -j  -1   0 ]
 * The roots in z = lambda^2 are real: z1 = Q/b^2, z2 = -b^2 with
 *   b^2 = (p + D)/2,  D = z1 - z2 = sqrt((s m - j e)^2 + 4 m e) > 0 (omega > 0).
 * z1 > 0 below the cut-off omega_c = sqrt(kGA/rhoI) (z1 = a^2: hyperbolic
 * wave number a), z1 = 0 at it, z1 < 0 above (z1 = -a^2: second trigonometric
 * wave number).  Euler-Bernoulli: a = b = beta.
 *
 * Field matrix (Lagrange-Sylvester / Cayley-Hamilton; e.g. Gantmacher,
 * "The theory of matrices", ch. V): exp(B h) = C(B^2) + B S(B^2) with the
 * entire functions C(z) = cosh(sqrt(z) h), S(z) = sinh(sqrt(z) h)/sqrt(z).
 * Since (B^2 - z1)(B^2 - z2) = 0, any g(B^2) = g0 I + g1 B^2 with
 *   g1 = (g(z1) - g(z2))/(z1 - z2),   g0 = (z1 g(z2) - z2 g(z1))/(z1 - z2),
 * so exp(B h) = c0 I + s0 B + c1 B^2 + s1 B^3.  The four coefficients are
 * written below without any difference of nearly equal terms (weighted
 * means of positive functions, half-angle products), so they are accurate
 * for every omega >= 0, continuous through omega_c and exact at omega = 0
 * (c0 = 1, s0 = h, c1 = h^2/2, s1 = h^3/6).  Euler-Bernoulli: c0, s0/h etc.
 * are the Krylov-Duncan functions S, T/beta, U/beta^2, V/beta^3 (Bishop &
 * Johnson, "The mechanics of vibration", 1960).
 */
#include "beam.h"
#include "const.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define AT(a, i, j) ((a)[(i) + 6 * (j)])

/* State indices (beam.h). */
enum { IU = 0, IW = 1, IPSI = 2, IN = 3, IT = 4, IM = 5 };


/* 1/n!, n = 0..33, correctly rounded. */
static const double INV_FACT[34] = {
    1, 1, 0.5, 0.16666666666666666, 0.041666666666666664,
    0.0083333333333333332, 0.0013888888888888889, 0.00019841269841269841,
    2.4801587301587302e-05, 2.7557319223985893e-06, 2.7557319223985888e-07,
    2.505210838544172e-08, 2.08767569878681e-09, 1.6059043836821613e-10,
    1.1470745597729725e-11, 7.6471637318198164e-13, 4.7794773323873853e-14,
    2.8114572543455206e-15, 1.5619206968586225e-16, 8.2206352466243295e-18,
    4.1103176233121648e-19, 1.9572941063391263e-20, 8.8967913924505741e-22,
    3.8681701706306841e-23, 1.6117375710961184e-24, 6.4469502843844736e-26,
    2.4795962632247976e-27, 9.183689863795546e-29, 3.2798892370698378e-30,
    1.1309962886447716e-31, 3.7699876288159054e-33, 1.2161250415535179e-34,
    3.8003907548547434e-36, 1.1516335620771951e-37};

/* ---------------------------------------------------------------------------
 * Scalar entire functions (dimensionless).
 * ------------------------------------------------------------------------- */

/* sin(x)/x. */
static double sinc_(double x)
{
    double ax = fabs(x);
    if (ax < 1e-4) {
        double y = x * x;
        return 1.0 - y / 6.0 * (1.0 - y / 20.0);
    }
    return sin(x) / x;
}

/* sinh(x)/x (overflows to inf beyond |x| ~ 710). */
static double shc_(double x)
{
    double ax = fabs(x);
    if (ax < 1e-4) {
        double y = x * x;
        return 1.0 + y / 6.0 * (1.0 + y / 20.0);
    }
    return sinh(x) / x;
}

/* Below |x| = SERIES_X3 the functions (sinh x - x)/x^3 and (x - sin x)/x^3
 * are summed as series: there the direct forms lose log10(6/x^2) digits to
 * cancellation (at x = 3 the direct forms lose less than a factor 1.5). */
#define SERIES_X3 3.0

/* phi(x) = (sinh x - x)/x^3 = sum_k x^(2k)/(2k+3)!  (even, positive, 1/6 at 0). */
static double phi_(double x)
{
    double ax = fabs(x);
    if (ax < SERIES_X3) {
        double y = x * x, r = 0.0;
        for (int k = 14; k >= 0; k--) /* term 14 < 1e-22 at x = 3 */
            r = r * y + INV_FACT[2 * k + 3];
        return r;
    }
    return (sinh(ax) - ax) / (ax * ax * ax);
}

/* chi(x) = (x - sin x)/x^3 = sum_k (-1)^k x^(2k)/(2k+3)!  (even, 1/6 at 0). */
static double chi_(double x)
{
    double ax = fabs(x);
    if (ax < SERIES_X3) {
        double y = -x * x, r = 0.0;
        for (int k = 14; k >= 0; k--)
            r = r * y + INV_FACT[2 * k + 3];
        return r;
    }
    return (ax - sin(ax)) / (ax * ax * ax);
}

/* ---------------------------------------------------------------------------
 * Bending wave numbers.
 * ------------------------------------------------------------------------- */

typedef struct {
    double m, j, s, e;  /* see the notation at the top                       */
    double a2;          /* |z1|, 1/m^2                                        */
    double b2;          /* -z2 = b^2, 1/m^2                                   */
    double D;           /* z1 - z2 > 0 (0 only at omega = 0, rhoI omega = 0)   */
    int above;          /* 1 if z1 < 0 (above the cut-off omega_c)            */
    int eb;             /* Euler-Bernoulli: s = 0 and j = 0                   */
} bend_roots;

static void bend_roots_init(const tf_beam *b, double omega, bend_roots *r)
{
    double w2 = omega * omega;
    r->m = b->mu * w2;
    r->j = b->rhoI * w2;
    r->s = b->kGA > 0 ? 1.0 / b->kGA : 0.0;
    r->e = 1.0 / b->EI;
    r->eb = (r->s == 0.0 && r->j == 0.0);
    double me = r->m * r->e; /* beta^4 */
    if (r->eb) {
        double beta2 = sqrt(me);
        r->a2 = r->b2 = beta2;
        r->D = 2.0 * beta2;
        r->above = 0;
        return;
    }
    double sm = r->s * r->m, je = r->j * r->e;
    double p = sm + je;
    r->D = hypot(sm - je, 2.0 * sqrt(me));
    r->b2 = 0.5 * (p + r->D);
    /* z1 = Q/b^2 (z1 z2 = -Q), Q = m e (1 - s j): no cancellation in z1 itself. */
    double z1 = r->b2 > 0 ? me * (1.0 - r->s * r->j) / r->b2 : 0.0;
    r->above = z1 < 0;
    r->a2 = fabs(z1);
}

/* The four Lagrange-Sylvester coefficients of exp(B h), see the top:
 *   c0 (1), s0 (m), c1 (m^2), s1 (m^3). */
static void ls_coeffs(const bend_roots *r, double h, double *c0, double *s0,
                      double *c1, double *s1)
{
    double a = sqrt(r->a2), b = sqrt(r->b2);
    double ah = a * h, bh = b * h;
    if (!r->above) {
        /* z1 = a^2 >= 0: weighted means with weights a^2/D, b^2/D (sum 1):
         *   c0 = (a^2 cos bh + b^2 cosh ah)/D
         *   c1 = (cosh ah - cos bh)/D = h^2/2 (a^2 shc(ah/2)^2 + b^2 sinc(bh/2)^2)/D
         *   s0 = h (a^2 sinc bh + b^2 shc ah)/D
         *   s1 = (sinh(ah)/a - sin(bh)/b)/D = h^3 (a^2 phi(ah) + b^2 chi(bh))/D */
        double wa, wb;
        if (r->eb) {
            wa = wb = 0.5;
        } else if (r->D > 0) {
            wa = r->a2 / r->D;
            wb = r->b2 / r->D;
        } else { /* omega = 0: z1 = z2 = 0, any weights give the limits */
            wa = wb = 0.5;
        }
        double sa = shc_(0.5 * ah), sb = sinc_(0.5 * bh);
        *c0 = wa * cos(bh) + wb * cosh(ah);
        *c1 = 0.5 * h * h * (wa * sa * sa + wb * sb * sb);
        *s0 = h * (wa * sinc_(bh) + wb * shc_(ah));
        *s1 = h * h * h * (wa * phi_(ah) + wb * chi_(bh));
    } else {
        /* z1 = -a^2 < 0 < a^2 < b^2, D = b^2 - a^2:
         *   c1 = (cos ah - cos bh)/D = h^2/2 sinc(sg h) sinc(dl h),
         *        sg = (a+b)/2, dl = (b-a)/2 = D/(4 sg)   (half-angle product)
         *   c0 = (b^2 cos ah - a^2 cos bh)/D = cos ah + a^2 c1
         *   s1 = (sin(ah)/a - sin(bh)/b)/D
         *      = h (sinc ah - sinc bh)/D           (|bh| > 1)
         *      = h^3 (b^2 chi(bh) - a^2 chi(ah))/D (|bh| <= 1)
         *   s0 = (b^2 sin(ah)/a - a^2 sin(bh)/b)/D = h sinc(ah) + a^2 s1
         * The only subtraction is in s1 and costs at most a factor b^2/D
         * (about 2 for physical sections, E/(kG) > 2). */
        double sg = 0.5 * (a + b), dl = r->D / (4.0 * sg);
        *c1 = 0.5 * h * h * sinc_(sg * h) * sinc_(dl * h);
        *c0 = cos(ah) + r->a2 * *c1;
        if (fabs(bh) > 1.0)
            *s1 = h * (sinc_(ah) - sinc_(bh)) / r->D;
        else
            *s1 = h * h * h * (r->b2 * chi_(bh) - r->a2 * chi_(ah)) / r->D;
        *s0 = h * sinc_(ah) + r->a2 * *s1;
    }
}

/* Bending part of F: rows/cols (w, psi, T, M) of the 6-state. From
 * exp(B h) = c0 I + s0 B + c1 B^2 + s1 B^3 with
 *   B^2: [w,w]=-sm [w,M]=e [psi,psi]=-je [psi,T]=-e [T,psi]=-m [T,T]=-ms
 *        [M,w]=m [M,M]=-je
 *   B^3: [w,psi]=-(sm+je) [w,T]=-(s^2 m+e) [psi,w]=em [psi,M]=-je^2
 *        [T,w]=m^2 s [T,M]=-me [M,psi]=m+j^2 e [M,T]=ms+je
 * (every entry of B^2, B^3 is a single-signed sum). */
static void field_bending(const bend_roots *r, double h, double F[36])
{
    double c0, s0, c1, s1;
    ls_coeffs(r, h, &c0, &s0, &c1, &s1);
    double m = r->m, e = r->e;
    if (r->eb) { /* the same with s = j = 0, written out (no 0*inf) */
        AT(F, IW, IW) = c0;
        AT(F, IW, IPSI) = s0;
        AT(F, IW, IT) = -e * s1;
        AT(F, IW, IM) = e * c1;
        AT(F, IPSI, IW) = m * e * s1;
        AT(F, IPSI, IPSI) = c0;
        AT(F, IPSI, IT) = -e * c1;
        AT(F, IPSI, IM) = e * s0;
        AT(F, IT, IW) = -m * s0;
        AT(F, IT, IPSI) = -m * c1;
        AT(F, IT, IT) = c0;
        AT(F, IT, IM) = -m * e * s1;
        AT(F, IM, IW) = m * c1;
        AT(F, IM, IPSI) = m * s1;
        AT(F, IM, IT) = -s0;
        AT(F, IM, IM) = c0;
        return;
    }
    double s = r->s, j = r->j;
    double sm = s * m, je = j * e;
    AT(F, IW, IW) = c0 - sm * c1;
    AT(F, IW, IPSI) = s0 - (sm + je) * s1;
    AT(F, IW, IT) = s * s0 - (s * sm + e) * s1;
    AT(F, IW, IM) = e * c1;
    AT(F, IPSI, IW) = e * m * s1;
    AT(F, IPSI, IPSI) = c0 - je * c1;
    AT(F, IPSI, IT) = -e * c1;
    AT(F, IPSI, IM) = e * s0 - je * e * s1;
    AT(F, IT, IW) = -m * s0 + m * sm * s1;
    AT(F, IT, IPSI) = -m * c1;
    AT(F, IT, IT) = c0 - sm * c1;
    AT(F, IT, IM) = -m * e * s1;
    AT(F, IM, IW) = m * c1;
    AT(F, IM, IPSI) = -j * s0 + (m + j * je) * s1;
    AT(F, IM, IT) = -s0 + (sm + je) * s1;
    AT(F, IM, IM) = c0 - je * c1;
}

double tf_beam_beta(const tf_beam *b, double omega)
{
    /* beta = (mu omega^2/EI)^(1/4), 1/m */
    return sqrt(fabs(omega)) * sqrt(sqrt(b->mu / b->EI));
}

double tf_beam_kaxial(const tf_beam *b, double omega)
{
    /* k = omega sqrt(mu/EA) = omega/c, 1/m */
    return fabs(omega) * sqrt(b->mu / b->EA);
}

/* Zero F, then its axial part (rod):
 *   u = cos(kx) u0 + sin(kx)/(k EA) N0,
 *   N = -EA k sin(kx) u0 + cos(kx) N0,   k^2 = mu omega^2/EA. */
static void field_axial(const tf_beam *b, double omega, double h, double F[36])
{
    for (int i = 0; i < 36; i++)
        F[i] = 0.0;
    double k = tf_beam_kaxial(b, omega), kh = k * h, sk = sinc_(kh);
    AT(F, IU, IU) = cos(kh);
    AT(F, IU, IN) = h * sk / b->EA;                 /* m/N */
    AT(F, IN, IU) = -b->mu * omega * omega * h * sk; /* N/m */
    AT(F, IN, IN) = cos(kh);
}

void tf_beam_field(const tf_beam *b, double omega, double h, double F[36])
{
    field_axial(b, omega, h, F);
    bend_roots r;
    bend_roots_init(b, omega, &r);
    field_bending(&r, h, F);
}

/* ---------------------------------------------------------------------------
 * Dynamic stiffness.
 * ------------------------------------------------------------------------- */

/* DSM dof indices: (u_A, w_A, psi_A, u_B, w_B, psi_B). */
enum { DUA = 0, DWA = 1, DPA = 2, DUB = 3, DWB = 4, DPB = 5 };

/* Fill the 4x4 bending part (dofs w_A, psi_A, w_B, psi_B) of K from the
 * symmetric entries k11 = K[wA,wA], k12 = K[wA,psiA], k13 = K[wA,wB],
 * k14 = K[wA,psiB], k22 = K[psiA,psiA], k24 = K[psiA,psiB] of a uniform
 * member (end symmetry: K[wB,wB] = k11, K[wB,psiB] = -k12,
 * K[psiA,wB] = -k14, K[psiB,psiB] = k22). */
static void put_bending(double K[36], double k11, double k12, double k13,
                        double k14, double k22, double k24)
{
    const int d[4] = {DWA, DPA, DWB, DPB};
    const double kb[4][4] = {{k11, k12, k13, k14},
                             {k12, k22, -k14, k24},
                             {k13, -k14, k11, -k12},
                             {k14, k24, -k12, k22}};
    for (int i = 0; i < 4; i++)
        for (int jj = 0; jj < 4; jj++)
            AT(K, d[i], d[jj]) = kb[i][jj];
}

/* Below lambda = DSM_SERIES_X the Euler-Bernoulli entries are summed as
 * power series in t = lambda^4 (1 - cos cosh cancels like lambda^4/6). */
#define DSM_SERIES_X 1.5

/* Euler-Bernoulli bending DSM.  Closed forms (e.g. Howson & Williams 1973,
 * J. Sound Vib. 26(4) 503-515; Banerjee 1997, Comput. Struct. 63, 101-103),
 * lambda = beta L, delta = 1 - cos(lambda) cosh(lambda):
 *   k11 = EI b^3 (cos sinh + sin cosh)/delta    -> 12 EI/L^3
 *   k12 = EI b^2 sin sinh/delta                 ->  6 EI/L^2
 *   k13 = -EI b^3 (sin + sinh)/delta            -> -12 EI/L^3
 *   k14 = EI b^2 (cosh - cos)/delta             ->  6 EI/L^2
 *   k22 = EI b (sin cosh - cos sinh)/delta      ->  4 EI/L
 *   k24 = EI b (sinh - sin)/delta               ->  2 EI/L
 * For lambda >= DSM_SERIES_X numerators and delta are divided by cosh
 * (tanh, sech), so nothing overflows for any lambda.  Below it, with
 * t = lambda^4 and w = -4t (cos x cosh x = sum (-4)^k x^(4k)/(4k)! etc.):
 *   delta = lambda^4/6 d,  d = 24 sum w^k/(4k+4)!
 *   k11 = 12EI/L^3 p/d,    p = sum w^k/(4k+1)!
 *   k12 = 12EI/L^2 r/d,    r = sum w^k/(4k+2)!
 *   k22 = 24EI/L q/d,      q = sum w^k/(4k+3)!
 *   k13 = -12EI/L^3 u1/d, k14 = 12EI/L^2 u2/d, k24 = 12EI/L u3/d,
 *                          ui = sum t^k/(4k+i)!  */
static void dsm_bending_eb(double EI, double beta, double L, double K[36])
{
    double x = beta * L;
    if (x < DSM_SERIES_X) {
        double t = x * x * x * x, w = -4.0 * t;
        double d = 0, p = 0, r = 0, q = 0, u1 = 0, u2 = 0, u3 = 0;
        for (int k = 7; k >= 0; k--) { /* term 7 < 1e-21 at x = 1.5 */
            d = d * w + INV_FACT[4 * k + 4];
            p = p * w + INV_FACT[4 * k + 1];
            r = r * w + INV_FACT[4 * k + 2];
            q = q * w + INV_FACT[4 * k + 3];
            u1 = u1 * t + INV_FACT[4 * k + 1];
            u2 = u2 * t + INV_FACT[4 * k + 2];
            u3 = u3 * t + INV_FACT[4 * k + 3];
        }
        d *= 24.0;
        double k3 = EI / (L * L * L), k2 = EI / (L * L), k1 = EI / L;
        put_bending(K, 12.0 * k3 * p / d, 12.0 * k2 * r / d, -12.0 * k3 * u1 / d,
                    12.0 * k2 * u2 / d, 24.0 * k1 * q / d, 12.0 * k1 * u3 / d);
        return;
    }
    double c = cos(x), sn = sin(x), th = tanh(x), sh = 1.0 / cosh(x); /* sech -> 0 */
    double den = sh - c;                                  /* delta / cosh */
    /* (sinh - sin)/cosh = x^3 (phi + chi) sech: no cancellation at moderate x */
    double n24 = x < 20.0 ? x * x * x * (phi_(x) + chi_(x)) * sh : th - sn * sh;
    double b1 = EI * beta, b2 = b1 * beta, b3 = b2 * beta;
    put_bending(K, b3 * (c * th + sn) / den, b2 * sn * th / den,
                -b3 * (sn * sh + th) / den, b2 * (1.0 - c * sh) / den,
                b1 * (sn - c * th) / den, b1 * n24 / den);
}

/* DSM threshold on the hyperbolic wave number: below it (and above the
 * cut-off, where nothing grows) the Timoshenko DSM is taken from the field
 * matrix blocks over the whole member; above it from the decaying
 * exponential basis (no growth, no overflow).  Measured against 80-digit
 * references the two agree near 1e-15 around a L = 1.2, the field route
 * losing about cosh(aL)^2 ulps above it, the exponential one losing to the
 * near-dependence of e^{-ax} and e^{-a(L-x)} below it. */
#define DSM_EXP_AL 1.2

/* Solve A Z = B for Z (4x4, row-major, in place in B), Gaussian elimination
 * with complete pivoting.  A is destroyed.  A singular A (a clamped-clamped
 * natural frequency) gives inf/nan, as documented in beam.h. */
static void solve4(double A[4][4], double B[4][4])
{
    int colperm[4] = {0, 1, 2, 3};
    for (int k = 0; k < 4; k++) {
        int pi = k, pj = k;
        double best = -1.0;
        for (int i = k; i < 4; i++)
            for (int jj = k; jj < 4; jj++)
                if (fabs(A[i][jj]) > best) {
                    best = fabs(A[i][jj]);
                    pi = i;
                    pj = jj;
                }
        if (pi != k)
            for (int jj = 0; jj < 4; jj++) {
                double t = A[k][jj]; A[k][jj] = A[pi][jj]; A[pi][jj] = t;
                t = B[k][jj]; B[k][jj] = B[pi][jj]; B[pi][jj] = t;
            }
        if (pj != k) {
            for (int i = 0; i < 4; i++) {
                double t = A[i][k]; A[i][k] = A[i][pj]; A[i][pj] = t;
            }
            int t = colperm[k]; colperm[k] = colperm[pj]; colperm[pj] = t;
        }
        for (int i = k + 1; i < 4; i++) {
            double f = A[i][k] / A[k][k];
            for (int jj = k; jj < 4; jj++)
                A[i][jj] -= f * A[k][jj];
            for (int jj = 0; jj < 4; jj++)
                B[i][jj] -= f * B[k][jj];
        }
    }
    for (int k = 3; k >= 0; k--)
        for (int jj = 0; jj < 4; jj++) {
            double v = B[k][jj];
            for (int i = k + 1; i < 4; i++)
                v -= A[k][i] * B[i][jj];
            B[k][jj] = v / A[k][k];
        }
    /* undo the column permutation: unknown row k of the permuted system is
     * row colperm[k] of Z */
    double Z[4][4];
    for (int k = 0; k < 4; k++)
        for (int jj = 0; jj < 4; jj++)
            Z[colperm[k]][jj] = B[k][jj];
    for (int k = 0; k < 4; k++)
        for (int jj = 0; jj < 4; jj++)
            B[k][jj] = Z[k][jj];
}

/* Timoshenko bending DSM from the exponential basis (below omega_c, a L
 * large).  General solution (Howson & Williams 1973 use the same basis):
 *   q(x) = C1 Re(e^{ibx} v(ib)) + C2 Im(e^{ibx} v(ib))
 *        + C3 e^{-ax} v(-a) + C4 e^{-a(L-x)} v(a),
 * eigenvectors of B: v(lambda) = (lambda, lambda^2 + sm, -m, lambda(lambda^2+sm)/e).
 * In the scaled variables w, psi/b, T/(EI b^3), M/(EI b^2) and divided by b
 * every entry is O(1) and e^{-aL} <= 1.  With X the end displacements and Y
 * the end forces applied on the member, K = Y X^{-1}. */
static void dsm_bending_exp(const bend_roots *r, double L, double K[36])
{
    double a = sqrt(r->a2), b = sqrt(r->b2);
    double sm = r->s * r->m;
    double ga = (r->b2 - sm) / r->b2;   /* g/b^2, g = b^2 - sm >= 0 */
    double ha = (r->a2 + sm) / r->b2;   /* (a^2 + sm)/b^2           */
    double mr = r->m * r->e / (r->b2 * r->b2); /* m e / b^4           */
    double ra = a / b;
    double ep = exp(-a * L), cb = cos(b * L), sb = sin(b * L);
    /* basis functions at x = 0 and x = L, components (w, psi, T, M) scaled */
    const double v0[4][4] = {{0, -ga, -mr, 0},
                             {1, 0, 0, -ga},
                             {-ra, ha, -mr, -ra * ha},
                             {ep * ra, ep * ha, -ep * mr, ep * ra * ha}};
    const double vL[4][4] = {{-sb, -ga * cb, -mr * cb, ga * sb},
                             {cb, -ga * sb, -mr * sb, -ga * cb},
                             {-ep * ra, ep * ha, -ep * mr, -ep * ra * ha},
                             {ra, ha, -mr, ra * ha}};
    /* Xt[col][.] = X^T, Yt = Y^T: row = basis function */
    double Xt[4][4], Yt[4][4];
    for (int c = 0; c < 4; c++) {
        Xt[c][0] = v0[c][0];
        Xt[c][1] = v0[c][1];
        Xt[c][2] = vL[c][0];
        Xt[c][3] = vL[c][1];
        Yt[c][0] = -v0[c][2];
        Yt[c][1] = -v0[c][3];
        Yt[c][2] = vL[c][2];
        Yt[c][3] = vL[c][3];
    }
    solve4(Xt, Yt); /* Yt <- K'^T */
    /* unscale: K_ij = K'_ij * EI b^3 (w,w), EI b^2 (w,psi), EI b (psi,psi) */
    double EI = 1.0 / r->e;
    const double sc[4] = {1.0, 1.0 / b, 1.0, 1.0 / b};
    double Kb[4][4];
    for (int i = 0; i < 4; i++)
        for (int jj = 0; jj < 4; jj++)
            Kb[i][jj] = Yt[jj][i] * EI * b * b * b * sc[i] * sc[jj];
    const int d[4] = {DWA, DPA, DWB, DPB};
    for (int i = 0; i < 4; i++)
        for (int jj = 0; jj < 4; jj++)
            AT(K, d[i], d[jj]) = 0.5 * (Kb[i][jj] + Kb[jj][i]);
}

/* Bending DSM from the field matrix blocks (Pestel & Leckie 1963): with
 * (d, f)(L) = [Fdd Fdf; Ffd Fff] (d, f)(0), f = (T, M), d = (w, psi):
 *   K_AA = Fdf^-1 Fdd,  K_AB = -Fdf^-1,  K_BA = K_AB^T,  K_BB = Fff Fdf^-1
 * (K_BA = Ffd - Fff Fdf^-1 Fdd = -Fdf^-T by the symplectic property of F,
 * which avoids that subtraction; K_AA and K_BB are symmetrised). */
static void dsm_bending_field(const bend_roots *r, double L, double K[36])
{
    double F[36];
    field_bending(r, L, F);
    double dd[2][2] = {{AT(F, IW, IW), AT(F, IW, IPSI)}, {AT(F, IPSI, IW), AT(F, IPSI, IPSI)}};
    double df[2][2] = {{AT(F, IW, IT), AT(F, IW, IM)}, {AT(F, IPSI, IT), AT(F, IPSI, IM)}};
    double ff[2][2] = {{AT(F, IT, IT), AT(F, IT, IM)}, {AT(F, IM, IT), AT(F, IM, IM)}};
    double det = df[0][0] * df[1][1] - df[0][1] * df[1][0];
    double G[2][2] = {{df[1][1] / det, -df[0][1] / det}, {-df[1][0] / det, df[0][0] / det}};
    double kaa[2][2], kbb[2][2];
    for (int i = 0; i < 2; i++)
        for (int jj = 0; jj < 2; jj++) {
            kaa[i][jj] = G[i][0] * dd[0][jj] + G[i][1] * dd[1][jj];
            kbb[i][jj] = ff[i][0] * G[0][jj] + ff[i][1] * G[1][jj];
        }
    const int A_[2] = {DWA, DPA}, B_[2] = {DWB, DPB};
    for (int i = 0; i < 2; i++)
        for (int jj = 0; jj < 2; jj++) {
            AT(K, A_[i], A_[jj]) = 0.5 * (kaa[i][jj] + kaa[jj][i]);
            AT(K, B_[i], B_[jj]) = 0.5 * (kbb[i][jj] + kbb[jj][i]);
            AT(K, A_[i], B_[jj]) = -G[i][jj];
            AT(K, B_[jj], A_[i]) = -G[i][jj];
        }
}

void tf_beam_dsm(const tf_beam *b, double omega, double L, double K[36])
{
    for (int i = 0; i < 36; i++)
        K[i] = 0.0;
    /* Axial: K_AA = K_BB = EA k cot(kL), K_AB = -EA k/sin(kL)
     * (-> EA/L, -EA/L), written with sinc(kL) = sin(kL)/(kL). */
    double kl = tf_beam_kaxial(b, omega) * L, sk = sinc_(kl);
    double ea = b->EA / L; /* N/m */
    AT(K, DUA, DUA) = AT(K, DUB, DUB) = ea * cos(kl) / sk;
    AT(K, DUA, DUB) = AT(K, DUB, DUA) = -ea / sk;
    bend_roots r;
    bend_roots_init(b, omega, &r);
    if (r.eb) {
        dsm_bending_eb(b->EI, tf_beam_beta(b, omega), L, K);
    } else if (!r.above && sqrt(r.a2) * L > DSM_EXP_AL) {
        dsm_bending_exp(&r, L, K);
    } else {
        dsm_bending_field(&r, L, K);
    }
}

/* ---------------------------------------------------------------------------
 * Clamped-clamped counts.
 * ------------------------------------------------------------------------- */

/* #{n >= 1 : n pi < x}, x >= 0 (strictly below). */
static size_t count_npi_below(double x)
{
    if (!(x > 0))
        return 0;
    double c = ceil(x / TF_PI) - 1.0;
    return c > 0 ? (size_t)c : 0;
}

/* Bending part of tf_beam_cc_count (omega > 0, L > 0). */
static size_t bending_cc_count(const tf_beam *b, double omega, double L)
{
    bend_roots r;
    bend_roots_init(b, omega, &r);
    if (r.eb) {
        /* Wittrick & Williams (1971), Q. J. Mech. Appl. Math. 24, 263-284:
         * J = i - (1 - (-1)^i sgn(1 - cosh cos))/2, i = floor(lambda/pi);
         * sgn(1 - cosh cos) = sgn(sech - cos).  The first root is 4.73 > pi,
         * so i = 0 gives 0 (and avoids the lambda^4/6 cancellation). */
        double lam = tf_beam_beta(b, omega) * L;
        double fi = floor(lam / TF_PI);
        if (fi < 1.0)
            return 0;
        size_t i = (size_t)fi;
        double dlt = 1.0 / cosh(lam) - cos(lam);
        int sg = dlt > 0 ? 1 : (dlt < 0 ? -1 : 0);
        int par = (i % 2 == 0) ? 1 : -1;
        if (sg == 0) /* exactly at a root: count only those below it */
            return i - 1;
        return i - (size_t)((1 - par * sg) / 2);
    }
    /* Timoshenko (also shear-only and Rayleigh beams).  W-W theorem on the
     * pinned-pinned member (w clamped, psi free at both ends, Wittrick &
     * Williams 1971): J_pp = J_cc + s{K_psipsi}, hence
     *   J_cc = J_pp - s{K_psipsi},
     * K_psipsi = the 2x2 (psi_A, psi_B) block of the exact DSM.  J_pp is
     * known in closed form: the pinned-pinned modes are w = sin(n pi x/L),
     * psi ~ cos(n pi x/L); mode n has frequency Omega = omega^2 solving
     * (Timoshenko 1921)
     *   mu rhoI Omega^2 - Omega (mu EI a^2 + mu kGA + rhoI kGA a^2)
     *     + kGA EI a^4 = 0,   a = n pi/L,
     * which is z^2 + p z - Q = 0 with z = -a^2: the lower root has b = n pi/L,
     * the upper (above omega_c) has sqrt(-z1) = n pi/L, n = 0 included (the
     * shear mode w = 0, psi = const at omega = omega_c).  Both wave numbers
     * increase with omega, so
     *   J_pp = #{n>=1: n pi < b L} + [omega > omega_c](1 + #{n>=1: n pi < a L}). */
    size_t Jpp = count_npi_below(sqrt(r.b2) * L);
    if (r.above)
        Jpp += 1 + count_npi_below(sqrt(r.a2) * L);
    double K[36];
    tf_beam_dsm(b, omega, L, K);
    double kd = 0.5 * (AT(K, DPA, DPA) + AT(K, DPB, DPB)), ko = AT(K, DPA, DPB);
    /* eigenvalues of [[kd, ko], [ko, kd]] are kd + ko and kd - ko */
    size_t s = (size_t)(kd + ko < 0) + (size_t)(kd - ko < 0);
    return Jpp >= s ? Jpp - s : 0;
}

size_t tf_beam_cc_count(const tf_beam *b, double omega, double L)
{
    if (!(omega > 0) || !(L > 0))
        return 0;
    /* Axial clamped-clamped: omega_n = n pi c/L, c = sqrt(EA/mu). */
    return count_npi_below(tf_beam_kaxial(b, omega) * L) + bending_cc_count(b, omega, L);
}

/* ---------------------------------------------------------------------------
 * Beam-columns: preload N0(x) = n0 + n1 x + n2 x^2 (beam.h).
 * ------------------------------------------------------------------------- */

void tf_beam_pre_shift(const double n[3], double a, double out[3])
{
    double n0 = n[0] + a * (n[1] + a * n[2]), n1 = n[1] + 2.0 * a * n[2];
    out[0] = n0;
    out[1] = n1;
    out[2] = n[2];
}

/* Smallest and largest N0(x) over x between 0 and h (either sign of h). */
static void pre_range(const double n[3], double h, double *lo, double *hi)
{
    double a = fmin(0.0, h), c = fmax(0.0, h);
    double fa = n[0] + a * (n[1] + a * n[2]), fc = n[0] + c * (n[1] + c * n[2]);
    *lo = fmin(fa, fc);
    *hi = fmax(fa, fc);
    if (n[2] != 0.0) {
        double xv = -n[1] / (2.0 * n[2]);
        if (xv > a && xv < c) {
            double fv = n[0] + xv * (n[1] + xv * n[2]);
            *lo = fmin(*lo, fv);
            *hi = fmax(*hi, fv);
        }
    }
}

/* Series length cap and stopping rule of the beam-column series (beam.h). */
#define PRE_TMAX 96
#define PRE_TOL 1.4e-17 /* about 2^-56: a term this small no longer moves the sum */

/* Upper bound (1/m^2, dimensional) on |z^2| over the local characteristic
 * roots z of the bending system with a uniform preload |N| <= nabs:
 * z^4 + B z^2 + C = 0 with |B| <= s m g + j e + g nabs e,
 * |C| <= (j e + g nabs e) g s m + g^2 m e, g = kGA/(kGA - nabs) (1 without
 * shear flexibility); |Z|^2 <= |B||Z| + |C| gives the bound.  inf if the
 * preload reaches -kGA. */
static double pre_wave2(const tf_beam *b, double nabs, double omega)
{
    double w2 = omega * omega, m = b->mu * w2, j = b->rhoI * w2, e = 1.0 / b->EI;
    double s = b->kGA > 0 ? 1.0 / b->kGA : 0.0;
    double g = 1.0;
    if (s > 0) {
        if (!(nabs * s < 1.0))
            return INFINITY;
        g = 1.0 / (1.0 - nabs * s);
    }
    double B = g * s * m + j * e + g * nabs * e;
    double C = (j * e + g * nabs * e) * g * s * m + g * g * m * e;
    return 0.5 * (B + sqrt(B * B + 4.0 * C));
}

/* The balanced coefficients of the series (field_bending_pre). */
typedef struct {
    double aw, aq, at, am, aj; /* w' = aw psi + aq Q, psi' = am M, T' = -at w, M' = -am Q - aj psi */
    double mu0, mu1, mu2;      /* the preload's coefficients            */
    double d1, d2, inv0;       /* shear: sg nu1, sg nu2, 1 / (1 + sg nu0) */
} pre_coef;

/* One order of the series for column c: the new terms from the last ones
 * and the Q they need (q), added to S (the even or the odd part); adds
 * their size to mx. */
#define PRE_ORDER(c, q, r)                                                                                     \
    do {                                                                                                       \
        double nw = (p->aw * ps[c] + p->aq * (q)) * (r), np = p->am * M[c] * (r);                              \
        double nt = -p->at * w[c] * (r), nm = -(p->am * (q) + p->aj * ps[c]) * (r);                            \
        ps2[c] = ps1[c];                                                                                       \
        ps1[c] = ps[c];                                                                                        \
        w[c] = nw;                                                                                             \
        ps[c] = np;                                                                                            \
        T[c] = nt;                                                                                             \
        M[c] = nm;                                                                                             \
        S[0][c] += nw;                                                                                         \
        S[1][c] += np;                                                                                         \
        S[2][c] += nt;                                                                                         \
        S[3][c] += nm;                                                                                         \
        mx += (fabs(nw) + fabs(np)) + (fabs(nt) + fabs(nm));                                                   \
    } while (0)

/* The series with shear (Timoshenko): orders added to Se (even orders,
 * order 0 the identity) and So (odd) until four consecutive ones are below
 * PRE_TOL times the largest one, at most PRE_TMAX. */
static void pre_series(const pre_coef *p, double Se[4][4], double So[4][4])
{
    double w[4] = {1, 0, 0, 0}, ps[4] = {0, 1, 0, 0}, T[4] = {0, 0, 1, 0}, M[4] = {0, 0, 0, 1};
    double ps1[4] = {0}, ps2[4] = {0}, q1[4] = {0}, q2[4] = {0};
    double big = 1.0;
    int quiet = 0;
    for (int k = 0; k < PRE_TMAX && quiet < 4; k++) {
        double r = 1.0 / (double)(k + 1), mx = 0.0;
        double(*S)[4] = (k & 1) ? Se : So; /* the new terms are of order k + 1 */
        for (int c = 0; c < 4; c++) {
            double q = (T[c] - (p->mu0 * ps[c] + p->mu1 * ps1[c] + p->mu2 * ps2[c]) -
                        (p->d1 * q1[c] + p->d2 * q2[c])) * p->inv0;
            q2[c] = q1[c];
            q1[c] = q;
            PRE_ORDER(c, q, r);
        }
        big = big > mx ? big : mx;
        quiet = mx <= PRE_TOL * big ? quiet + 1 : 0;
    }
}

/* The same without shear (Euler-Bernoulli, aq = d1 = d2 = 0, inv0 = 1,
 * aw = am = a): the shear terms, zeros, left out, the four columns as
 * arrays (the compiler's vector code), two orders per pass (odd into So,
 * even into Se). */
#define PRE_ORDER_EB(S)                                                                                        \
    do {                                                                                                       \
        double r = 1.0 / (double)(k + 1), ca = a * r, ct = -at * r, e[4];                                     \
        for (int c = 0; c < 4; c++) {                                                                          \
            double q = T[c] - (m0 * ps[c] + b1[c]);                                                            \
            double nw = ca * ps[c], np = ca * M[c], nt = ct * w[c], nm = -ca * q;                              \
            b1[c] = m1 * ps[c] + b2[c];                                                                        \
            b2[c] = m2 * ps[c];                                                                                \
            w[c] = nw;                                                                                         \
            ps[c] = np;                                                                                        \
            T[c] = nt;                                                                                         \
            M[c] = nm;                                                                                         \
            S[0][c] += nw;                                                                                     \
            S[1][c] += np;                                                                                     \
            S[2][c] += nt;                                                                                     \
            S[3][c] += nm;                                                                                     \
            e[c] = (fabs(nw) + fabs(np)) + (fabs(nt) + fabs(nm));                                              \
        }                                                                                                      \
        double mx = (e[0] + e[1]) + (e[2] + e[3]);                                                             \
        big = big > mx ? big : mx;                                                                             \
        quiet = mx <= PRE_TOL * big ? quiet + 1 : 0;                                                           \
        k++;                                                                                                   \
    } while (0)

static void pre_series_eb(const pre_coef *p, double Se[4][4], double So[4][4])
{
    double w[4] = {1, 0, 0, 0}, ps[4] = {0, 1, 0, 0}, T[4] = {0, 0, 1, 0}, M[4] = {0, 0, 0, 1};
    double b1[4] = {0}, b2[4] = {0}; /* mu1 psi_{k-1} + mu2 psi_{k-2}, mu2 psi_{k-1} */
    double e4[4][4], o4[4][4];
    memcpy(e4, Se, sizeof e4);
    memcpy(o4, So, sizeof o4);
    const double a = p->am, at = p->at, m0 = p->mu0, m1 = p->mu1, m2 = p->mu2;
    double big = 1.0;
    int quiet = 0, k = 0;
    while (k < PRE_TMAX && quiet < 4) {
        PRE_ORDER_EB(o4);
        if (k >= PRE_TMAX || quiet >= 4)
            break;
        PRE_ORDER_EB(e4);
    }
    memcpy(Se, e4, sizeof e4);
    memcpy(So, o4, sizeof o4);
}
#undef PRE_ORDER_EB

/* The 4x4 bending block of the beam-column field matrix by its Taylor series
 * about the segment's midpoint, in t = (x - g)/g in [-1, 1], g = h/2,
 * written into F's (w, psi, T, M) rows and columns.  Dimensionless state
 * (w/g, psi, T g^2/EI, M g/EI), then balanced by the powers
 * (1, kap, kap^3, kap^2) of the dominant wave number kap (g units) so every
 * term is of the size of the terms of exp(kap t).  The size of an order is
 * the sum of its 16 entries' magnitudes.  With
 *   lam4 = mu omega^2 g^4/EI, jh = rhoI omega^2 g^2/EI, sg = EI/(kGA g^2),
 *   p(t) = N0(g + t g) g^2/EI = nu0 + nu1 t + nu2 t^2,
 * the system is (beam.h)
 *   w' = psi + sg Q,  psi' = M,  T' = -lam4 w,  M' = -Q - jh psi,
 *   (1 + sg p) Q = T - p psi,
 * and the coefficients y_k of y(t) = sum y_k t^k (one column per unit
 * state at the midpoint) follow from
 *   (1 + sg nu0) Q_k = T_k - (nu0 psi_k + nu1 psi_{k-1} + nu2 psi_{k-2})
 *                      - sg (nu1 Q_{k-1} + nu2 Q_{k-2})
 *   (k+1) w_{k+1} = psi_k + sg Q_k,   (k+1) psi_{k+1} = M_k,
 *   (k+1) T_{k+1} = -lam4 w_k,        (k+1) M_{k+1} = -Q_k - jh psi_k,
 * (the division by 1 + sg p is the exact recurrence of a power-series
 * quotient; its radius is the distance to the nearest complex root of
 * kGA + N0, at least |h| from x = 0 in the accuracy domain, so at least
 * |g| from the midpoint).  Orders are added until four consecutive ones
 * are below PRE_TOL times the largest one, at most PRE_TMAX, the even and
 * the odd ones apart: the fundamental matrices from the midpoint to the
 * ends are Pp = E + O (t = 1, x = h) and Pm = E - O (t = -1, x = 0), from
 * one series with half the step (about four fifths of the orders a
 * series from x = 0 needs), and F = Pp Pm^-1.  The balanced matrices are
 * symplectic for the same J as F (the scales d of w and T, and of psi and
 * M, have the same product EI kap^3/g), so
 *   Pm^-1 = -J Pm^T J = [D^T, -B^T; -C^T, A^T]  for  Pm = [A, B; C, D]
 * (2x2 blocks over (w, psi) and (T, M)). */
/* The series about x = g (n about x = 0; g may be negative): the balanced
 * even and odd parts E, O and the scales d (above). */
static void pre_about(const tf_beam *b, const double n[3], double omega, double g, double E[4][4],
                      double O[4][4], double d[4])
{
    double EI = b->EI, g2 = g * g, nm[3];
    tf_beam_pre_shift(n, g, nm);
    double lam4 = b->mu * omega * omega * g2 * g2 / EI;
    double jh = b->rhoI * omega * omega * g2 / EI;
    double sg = b->kGA > 0 ? EI / (b->kGA * g2) : 0.0;
    double nu[3] = {nm[0] * g2 / EI, nm[1] * g2 * g / EI, nm[2] * g2 * g2 / EI};
    double nabs = fabs(nu[0]) + fabs(nu[1]) + fabs(nu[2]);
    /* kap^2 = max(1, dimensionless pre_wave2 with nabs, g = 1) */
    double B = sg * lam4 + jh + nabs, C = (jh + nabs) * sg * lam4 + lam4;
    double kap = sqrt(fmax(1.0, 0.5 * (B + sqrt(B * B + 4.0 * C))));
    double k2 = kap * kap, k3 = k2 * kap;
    /* balanced coefficients */
    pre_coef p = { kap, sg * k3, lam4 / k3, kap, jh / kap, nu[0] / k2, nu[1] / k2, nu[2] / k2,
                   sg * nu[1], sg * nu[2], 1.0 / (1.0 + sg * nu[0]) };
    for (int i = 0; i < 4; i++)
        for (int c = 0; c < 4; c++) {
            E[i][c] = i == c;
            O[i][c] = 0.0;
        }
    if (sg == 0)
        pre_series_eb(&p, E, O);
    else
        pre_series(&p, E, O);
    d[0] = g;
    d[1] = kap;
    d[2] = EI * k3 / g2;
    d[3] = EI * k2 / g;
}

/* F's bending block = d S d^-1. */
static void pre_unbalance(double S[4][4], const double d[4], double F[36])
{
    const int id[4] = {IW, IPSI, IT, IM};
    for (int i = 0; i < 4; i++)
        for (int c = 0; c < 4; c++)
            AT(F, id[i], id[c]) = S[i][c] * (d[i] / d[c]);
}

/* Pm^-1 for Pm = E - O: (i, c) = +-Pm(sw(c), sw(i)), sw swapping the
 * blocks, - off the diagonal blocks. */
static void pre_minus_inverse(double E[4][4], double O[4][4], double Mi[4][4])
{
    for (int i = 0; i < 4; i++)
        for (int c = 0; c < 4; c++) {
            double v = E[c ^ 2][i ^ 2] - O[c ^ 2][i ^ 2];
            Mi[i][c] = (i < 2) == (c < 2) ? v : -v;
        }
}

static void field_bending_pre(const tf_beam *b, const double n[3], double omega, double h,
                              double F[36])
{
    double E[4][4], O[4][4], d[4], Mi[4][4], S[4][4];
    pre_about(b, n, omega, 0.5 * h, E, O, d);
    pre_minus_inverse(E, O, Mi);
    for (int i = 0; i < 4; i++) {
        double pp[4] = {E[i][0] + O[i][0], E[i][1] + O[i][1], E[i][2] + O[i][2], E[i][3] + O[i][3]};
        for (int c = 0; c < 4; c++)
            S[i][c] = (pp[0] * Mi[0][c] + pp[1] * Mi[1][c]) + (pp[2] * Mi[2][c] + pp[3] * Mi[3][c]);
    }
    pre_unbalance(S, d, F);
}

void tf_beam_field_pre2(const tf_beam *b, const double n[3], double omega, double h, double F1[36],
                        double F2[36])
{
    if ((n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0) || h == 0.0) {
        double n2[3];
        tf_beam_pre_shift(n, h, n2);
        tf_beam_field_pre(b, n, omega, h, F1);
        tf_beam_field_pre(b, n2, omega, h, F2);
        return;
    }
    double E[4][4], O[4][4], d[4], Mi[4][4], Pp[4][4];
    pre_about(b, n, omega, h, E, O, d);
    pre_minus_inverse(E, O, Mi);
    for (int i = 0; i < 4; i++)
        for (int c = 0; c < 4; c++)
            Pp[i][c] = E[i][c] + O[i][c];
    field_axial(b, omega, h, F1);
    field_axial(b, omega, h, F2);
    pre_unbalance(Mi, d, F1);
    pre_unbalance(Pp, d, F2);
}

void tf_beam_field_pre(const tf_beam *b, const double n[3], double omega, double h, double F[36])
{
    if (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0) {
        tf_beam_field(b, omega, h, F);
        return;
    }
    field_axial(b, omega, h, F);
    if (h == 0.0) {
        AT(F, IW, IW) = AT(F, IPSI, IPSI) = AT(F, IT, IT) = AT(F, IM, IM) = 1.0;
        return;
    }
    field_bending_pre(b, n, omega, h, F);
}

/* First clamped-clamped root of cos(x) cosh(x) = 1 (Euler-Bernoulli). */
#define CC1_X 4.7300407448627040260

/* Relative margin of the certificate against the rounding of its bound. */
#define PRE_CERT_MARGIN 1e-12

/* Clamped-clamped buckling load (N, magnitude) of a uniform segment:
 * 4 pi^2 EI/h^2, with shear flexibility 1/(1/P_E + 1/kGA) (beam.h). */
static double cc_buckling(const tf_beam *b, double h)
{
    double pe = 4.0 * TF_PI * TF_PI * b->EI / (h * h);
    return b->kGA > 0 ? pe * b->kGA / (b->kGA + pe) : pe;
}

int tf_beam_pre_no_cc_below(const tf_beam *b, const double n[3], double omega, double h)
{
    double ah = fabs(h), w2 = omega * omega;
    if (ah == 0.0)
        return 1;
    /* axial: first clamped-clamped frequency at k h = pi */
    if (!(tf_beam_kaxial(b, omega) * ah < TF_PI * (1.0 - PRE_CERT_MARGIN)))
        return 0;
    double pmin, pmax;
    pre_range(n, h, &pmin, &pmax);
    double pcr = cc_buckling(b, ah), comp = pmin < 0 ? -pmin / pcr : 0.0;
    double keep = 1.0 - comp; /* lambda_1 >= lambda_1(0) keep */
    if (!(keep > PRE_CERT_MARGIN))
        return 0;
    if (b->kGA == 0.0 && b->rhoI == 0.0) {
        double x2 = CC1_X * CC1_X / (ah * ah);
        double lb = x2 * x2 * b->EI / b->mu * keep;  /* 1/s^2; inf if mu = 0 */
        if (pmin > 0)
            lb += pmin * TF_PI * TF_PI / (b->mu * ah * ah);
        return lb * (1.0 - PRE_CERT_MARGIN) > w2;
    }
    if (!(omega != 0.0))
        return 1;
    /* Timoshenko: lambda_1(0) >= wr^2 iff no clamped-clamped root below wr */
    double wr = fabs(omega) / sqrt(keep) * (1.0 + PRE_CERT_MARGIN);
    return bending_cc_count(b, wr, ah) == 0;
}

/* Largest X = h^2 with w2 X^2 <= c (1 - q X) + a X (c, q, a >= 0):
 * the positive root, in the form without cancellation. */
static double pos_root(double w2, double c, double q, double a)
{
    double bb = c * q - a; /* w2 X^2 + bb X - c = 0 */
    double dsc = sqrt(bb * bb + 4.0 * w2 * c);
    if (bb >= 0)
        return 2.0 * c / (bb + dsc);
    return w2 > 0 ? (dsc - bb) / (2.0 * w2) : INFINITY;
}

double tf_beam_pre_seglen(const tf_beam *b, const double n[3], double L, double omega)
{
    double pmin, pmax;
    pre_range(n, L, &pmin, &pmax);
    double nabs = fmax(fabs(pmin), fabs(pmax)), w2 = omega * omega;
    /* (1) series domain: h^2 pre_wave2 <= TF_BEAM_PRE_WAVE^2 */
    double h = TF_BEAM_PRE_WAVE / sqrt(pre_wave2(b, nabs, omega));
    /* (2) shear: 2 |n1'| h + 4 |n2| h^2 <= (kGA + pmin)/2 over all starts */
    if (b->kGA > 0) {
        double g1 = fmax(fabs(n[1]), fabs(n[1] + 2.0 * n[2] * L)), g2 = fabs(n[2]);
        double room = 0.5 * (b->kGA + fmin(pmin, 0.0));
        if (!(room > 0))
            return 0.0;
        double bb = 2.0 * g1, hv = 2.0 * room / (bb + sqrt(bb * bb + 16.0 * g2 * room));
        h = fmin(h, hv);
    }
    /* (3) axial: k h < pi */
    double ka = tf_beam_kaxial(b, omega);
    if (ka > 0)
        h = fmin(h, TF_PI / ka * (1.0 - 1e-9));
    /* (4) the certificate, Euler-Bernoulli closed form (an upper bound of
     * the Timoshenko one: shear and rotary inertia lower both
     * lambda_1 and the buckling load) */
    double c1 = pow(CC1_X, 4) * b->EI / b->mu * (1.0 - 2.0 * PRE_CERT_MARGIN);
    double q = pmin < 0 ? -pmin / (4.0 * TF_PI * TF_PI * b->EI) : 0.0;
    double a = pmin > 0 ? pmin * TF_PI * TF_PI / b->mu * (1.0 - 2.0 * PRE_CERT_MARGIN) : 0.0;
    double X = b->mu > 0 ? pos_root(w2, c1, q, a) : (q > 0 ? 1.0 / q : INFINITY);
    if (q > 0)
        X = fmin(X, (1.0 - 1e-9) / q);
    h = fmin(h, sqrt(X) * (1.0 - 1e-9));
    if (b->kGA == 0.0 && b->rhoI == 0.0)
        return h;
    /* Timoshenko: bisection on the certificate of a uniform pmin segment
     * (the certificate is monotone in h and in pmin) */
    const double nc[3] = {fmin(pmin, 0.0), 0.0, 0.0};
    if (tf_beam_pre_no_cc_below(b, nc, omega, h))
        return h;
    double lo = 0.0, hi = h;
    for (int it = 0; it < 60 && hi - lo > 1e-10 * hi; it++) {
        double mid = 0.5 * (lo + hi);
        if (tf_beam_pre_no_cc_below(b, nc, omega, mid))
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}
