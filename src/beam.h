/* tmfreq: one uniform straight member in its own plane, in LOCAL axes.
 *
 * Local axes: x along the member from end A to end B, y = x rotated +90 deg
 * (CCW), rotation psi CCW positive.  Harmonic motion at circular frequency
 * omega (rad/s); amplitudes are real.
 *
 * State vector at a section x (this order everywhere, 6 entries):
 *   s = (u, w, psi, N, T, M)
 *   u   axial displacement, m            w   transverse displacement, m
 *   psi section rotation, rad (Euler-Bernoulli: psi = dw/dx)
 *   N, T, M: resultants (N, N, N*m) that the part beyond x (larger x) applies
 *   on the part before it, along +x, +y and CCW:
 *   N = EA u' (tension positive),  M = EI psi',
 *   T = kGA (w' - psi) (Timoshenko) ; Euler-Bernoulli: T = -EI w'''.
 *   Virtual work of the section forces: N du + T dw + M dpsi.
 * Equations of motion (s' = A s):
 *   u'   = N/EA                 N' = -mu omega^2 u
 *   w'   = psi + T/kGA          T' = -mu omega^2 w
 *   psi' = M/EI                 M' = -T - rhoI omega^2 psi
 * (Euler-Bernoulli: 1/kGA = 0 and rhoI = 0.)
 * So the forces applied ON a member [0, L] by its surroundings are
 * -(N, T, M)(0) at end A and +(N, T, M)(L) at end B.
 *
 * Matrices are 6x6 column-major doubles: a[i + 6*j] is row i, column j.
 * All functions are pure and thread-safe.
 * References: Pestel & Leckie (1963); Zhang Ce et al. (1989) sec. 3.5;
 * Krylov-Duncan functions as in Bishop & Johnson, "The mechanics of vibration";
 * Wittrick & Williams (1971), Q. J. Mech. Appl. Math. 24, 263-284;
 * Howson & Williams (1973), J. Sound Vib. 26, 503-515 (axially loaded
 * members); Wright, Smith, Thresher & Wang (1982), J. Appl. Mech. 49,
 * 197-202 (centrifugally stiffened beams, an anchor of the tests).
 */
#ifndef TMFREQ_BEAM_H
#define TMFREQ_BEAM_H

#include <stddef.h>

typedef struct {
    double EA;   /* axial stiffness, N                                  */
    double EI;   /* bending stiffness, N*m^2                            */
    double mu;   /* mass per length rho*A, kg/m                         */
    double kGA;  /* shear stiffness k*G*A, N; 0 means rigid in shear (Euler-Bernoulli) */
    double rhoI; /* rotary inertia per length rho*I, kg*m; 0 for Euler-Bernoulli */
} tf_beam;

/* Field transfer matrix over length h (m) at omega (rad/s):
 * s(h) = F s(0), F = exp(A h).  Exact (closed forms, entire in omega), with
 * series where beta*h is small so nothing cancels.  Axial and bending parts
 * decouple: F[u|N rows] x [w,psi,T,M columns] are zero. */
void tf_beam_field(const tf_beam *b, double omega, double h, double F[36]);

/* Exact member dynamic stiffness matrix, local axes: P = K d with
 * d = (u_A, w_A, psi_A, u_B, w_B, psi_B) and P the forces/moment applied ON
 * the member at its ends (same order and senses).  Symmetric.  Written in
 * forms divided through by cosh(beta L) so it never overflows; at omega -> 0
 * it tends to the static stiffness matrix.  Undefined (inf) exactly at a
 * clamped-clamped natural frequency of the member. */
void tf_beam_dsm(const tf_beam *b, double omega, double L, double K[36]);

/* Wittrick-Williams J0 term: number of natural frequencies of the member
 * clamped at both ends (axial and bending) strictly below omega. */
size_t tf_beam_cc_count(const tf_beam *b, double omega, double L);

/* Bending wave number beta (1/m) with beta^4 = mu omega^2 / EI, and axial
 * wave number k = omega sqrt(mu/EA) (1/m). (Euler-Bernoulli values; used
 * to size segments.) */
double tf_beam_beta(const tf_beam *b, double omega);
double tf_beam_kaxial(const tf_beam *b, double omega);

/* Beam-columns: a segment carrying a quasi-static axial preload (N, tension
 * positive) varying quadratically along it,
 *   N0(x) = n[0] + n[1] x + n[2] x^2,   x (m) from the segment's start,
 * n in N, N/m, N/m^2.  Same state and layout as tf_beam_field; the axial
 * part is that of tf_beam_field (the axial equation does not see N0).
 * T is the total transverse force in the member's reference local axes, so
 * that joint equilibrium in global axes contains the preload's rotation
 * (the geometric stiffness, string term included):
 *   Euler-Bernoulli:  T = -EI w''' + N0 w',  M = EI w'',
 *     w' = psi,  psi' = M/EI,  M' = -T + N0 psi,  T' = -mu omega^2 w,
 *     i.e. EI w'''' - (N0 w')' - mu omega^2 w = 0.
 *   Timoshenko (kGA > 0): shear force Q = kGA (w' - psi), T = Q + N0 w'
 *   (the preload acts on the slope of the deflected axis), M = EI psi',
 *     w' = (kGA psi + T)/(kGA + N0),  psi' = M/EI,
 *     M' = -Q - rhoI omega^2 psi,     T' = -mu omega^2 w,
 *   with Q = kGA (T - N0 psi)/(kGA + N0).  (The Rayleigh beam, rhoI > 0
 *   with kGA = 0, has w' = psi and M' = -T + N0 psi - rhoI omega^2 psi.)
 * The system matrix has zero trace (det F = 1) and J A is symmetric, so
 * F^T J F = J as for tf_beam_field (J = [0 I; -I 0] on (d, f)): the
 * preloaded member is reciprocal.  Its bending strain energy is
 *   1/2 int (EI psi'^2 + kGA (w' - psi)^2 + N0 w'^2) dx.
 *
 * tf_beam_field_pre: s(h) = F s(0) over the segment [0, h] (h < 0 allowed:
 * the segment [h, 0] backwards, n still about x = 0).  With n = {0, 0, 0}
 * it returns exactly tf_beam_field's matrix (that function is called).
 * Otherwise the bending block is F = P(h) P(0)^-1 from the Taylor series
 * of the fundamental matrix P about the segment's midpoint, summed to
 * roundoff (its even and odd orders apart give both ends; P(0)^-1 by the
 * symplectic identity; src/beam.c).  Accuracy: every
 * entry within 1e-14 of the entries' scale |F(h/2; n shifted)| |F(h/2; n)|
 * (measured against the four 40-digit references of tests/test_beam.c, up
 * to h^2 Z = 15: at most 9.6e-16) when the segment is in the domain
 *   h^2 Z <= TF_BEAM_PRE_WAVE^2 (= 16), with
 *   Z = (B + sqrt(B^2 + 4C))/2 (1/m^2), a bound on the squares of the
 *   local wave numbers: B = g s m + j e + g Nmax e,
 *   C = (j e + g Nmax e) g s m + g^2 m e, m = mu omega^2, j = rhoI omega^2,
 *   e = 1/EI, s = 1/kGA, g = kGA/(kGA - Nmax), Nmax = max |N0| on the
 *   segment (Euler-Bernoulli: Z = Nmax/(2 EI) + sqrt(Nmax^2/(4 EI^2)
 *   + mu omega^2/EI); beta h <= 4 with no preload, sqrt(Nmax/EI) h <= 4 at
 *   omega = 0);
 * and, with shear flexibility, 2 |n1| |h| + 4 |n2| h^2 <= (kGA + min N0)/2
 * (the series of 1/(kGA + N0) then converges at least like 2^-k).
 * The caller must stay in this domain (tf_beam_pre_seglen gives a length
 * that does); outside it the series is still summed (at most 96 orders)
 * but the accuracy is not certified.  Cost: 14 to 28 series orders of
 * about 100 flops and a 4x4 product, about 2.5 times tf_beam_field's time;
 * no allocation. */
#define TF_BEAM_PRE_WAVE 4.0

void tf_beam_field_pre(const tf_beam *b, const double n[3], double omega, double h,
                       double F[36]);

/* The field matrices of the two consecutive segments [0, h] and [h, 2h]
 * (n about x = 0, the first one's start; h < 0 allowed) from one series
 * about their common end x = h: F2 = P(2h), F1 = P(0)^-1 (P the
 * fundamental matrix from x = h; the even and odd orders of its series
 * apart give both).  Each is tf_beam_field_pre's matrix of its segment to
 * the same accuracy, for segments in the same domain (h^2 Z <= 16 with Z
 * from the largest |N0| over both), at the cost of one series over twice
 * the half-length tf_beam_field_pre uses: about 40 % less than two
 * tf_beam_field_pre.  With n = {0, 0, 0} or h = 0: tf_beam_field_pre of
 * each. */
void tf_beam_field_pre2(const tf_beam *b, const double n[3], double omega, double h, double F1[36],
                        double F2[36]);

/* The coefficients about x = a of the same polynomial: out(x') = N0(a + x')
 * (out may alias n). */
void tf_beam_pre_shift(const double n[3], double a, double out[3]);

/* Wittrick-Williams J0 of a preloaded segment of length |h|: returns 1 only
 * if the segment clamped at both ends (u, w, psi = 0) has no natural
 * frequency strictly below omega, so that J0 = 0 for it (0: not certified;
 * the caller shortens the segment).  At omega = 0: 1 only if the clamped-
 * clamped segment does not buckle (Pmin > -Pcr).  Proof (Wittrick &
 * Williams 1971 for J0; beam-columns as in Howson & Williams 1973): the
 * first eigenvalue lambda_1 = omega_1^2 of the clamped-clamped segment is
 *   min over (w, psi) of [int EI psi'^2 + kGA (w' - psi)^2 + N0 w'^2]
 *                       / [int mu w^2 + rhoI psi^2]
 * (Euler-Bernoulli: psi = w'), monotone in N0, so lambda_1(N0) >=
 * lambda_1(Pmin), Pmin = min N0 on the segment; for a uniform P it is a
 * minimum of affine functions of P, hence concave, and lambda_1(-Pcr) = 0
 * at the clamped-clamped buckling load Pcr, so for -Pcr <= P <= 0
 *   lambda_1(P) >= lambda_1(0) (1 - |P|/Pcr).
 *   Euler-Bernoulli: lambda_1(0) = (4.7300407448627/h)^4 EI/mu,
 *     Pcr = 4 pi^2 EI/h^2; in tension (Pmin > 0) also
 *     lambda_1 >= lambda_1(0) + Pmin pi^2/(mu h^2) (int w'^2 >= (pi/h)^2
 *     int w^2 for w = 0 at both ends).
 *   Timoshenko: Pcr = 1/(1/P_E + 1/kGA), P_E = 4 pi^2 EI/h^2 (Engesser's
 *     form, exact for T = Q + N0 w': the static clamped-clamped problem is
 *     psi'' + k^2 psi = const, k^2 = |P| kGA/((kGA - |P|) EI), with the
 *     roots sin(kh/2) = 0 and tan(kh/2) = (1 - |P|/kGA) kh/2, the first of
 *     them kh = 2 pi); lambda_1(0) >= wr^2 is certified by the bending
 *     part of tf_beam_cc_count being 0 at wr = omega/sqrt(1 - |Pmin|/Pcr)
 *     (no tension credit).
 * Axial: k h < pi (the axial equation does not see N0).  Every bound is
 * applied with a relative margin of 1e-12 against its own rounding. */
int tf_beam_pre_no_cc_below(const tf_beam *b, const double n[3], double omega, double h);

/* Sizing rule for a member of length L (m) carrying N0(x) = n (x from its
 * end A) up to omega (rad/s): the largest h (m) such that EVERY segment of
 * length <= h inside [0, L] (its polynomial shifted, tf_beam_pre_shift)
 * is in the accuracy domain of tf_beam_field_pre at omega and certified by
 * tf_beam_pre_no_cc_below at omega (hence at every lower frequency).  It
 * may exceed L (one segment will do) and is INFINITY when nothing limits
 * it; 0 when the member's preload reaches -kGA/2 (shear flexibility).
 * Euler-Bernoulli: the closed-form largest h with
 *   omega^2 <= (4.73004/h)^4 (EI/mu) (1 - |Pmin| h^2/(4 pi^2 EI))
 *              + max(Pmin, 0) pi^2/(mu h^2),
 * Pmin = min N0 on [0, L], together with k h < pi and the accuracy domain
 * (Nmax = max |N0| on [0, L]); Timoshenko: that value reduced by bisection
 * on the certificate (monotone in h and in Pmin). */
double tf_beam_pre_seglen(const tf_beam *b, const double n[3], double L, double omega);

/* Implementation notes (src/beam.c).
 *
 * Preconditions: EA > 0, EI > 0, mu >= 0, kGA >= 0, rhoI >= 0, L > 0; h may
 * be negative (F(-h) = F(h)^-1) and omega of either sign (only omega^2 and
 * |omega| enter).
 *
 * tf_beam_field: F = exp(A h) = c0 I + s0 B + c1 B^2 + s1 B^3 on the bending
 *   block B (Cayley-Hamilton / Lagrange-Sylvester with the two roots of the
 *   biquadratic), coefficients written as weighted means of positive entire
 *   functions (no cancellation), series below beta h = 3.  Measured against
 *   60-digit references: every entry within about 1e-15 of the entries'
 *   scale, and never worse than the change that one ulp of omega causes
 *   (~beta h ulps); exact at omega = 0; continuous through omega_c.  Entries
 *   grow like cosh(beta h) and overflow beyond beta h ~ 710: keep segments
 *   short (docs/method.md).  For Timoshenko members the hyperbolic wave number
 *   a <= beta (a^2 = beta^4 (1 - omega^2/omega_c^2)/b^2, b >= beta), so
 *   segments sized with tf_beam_beta bound the growth as well; the second
 *   wave number b > beta is trigonometric and causes no growth.
 *
 * tf_beam_dsm: Euler-Bernoulli: closed forms divided by cosh(lambda), power
 *   series in lambda^4 below lambda = 1.5 (about 1e-15 per entry, any
 *   lambda).  Timoshenko / Rayleigh / shear beams: from the field-matrix
 *   blocks over the whole member while the hyperbolic wave number a has
 *   a L <= 1.2 (and always above omega_c, where nothing grows), otherwise
 *   from the decaying exponential basis e^{-ax}, e^{-a(L-x)} with the two
 *   trigonometric solutions, K = Y X^-1 by a pivoted 4x4 solve (no overflow
 *   for any L).  Symmetric by construction.
 *
 * tf_beam_cc_count: axial #{n: n pi < k L}.  Euler-Bernoulli: the
 *   Wittrick-Williams formula.  Timoshenko: J_cc = J_pp - s{K_psipsi}
 *   (the W-W theorem applied to the pinned-pinned member), with J_pp in
 *   closed form from the two wave numbers, including the shear mode
 *   w = 0, psi = const at omega_c (see the comment in the source).
 */

#endif
