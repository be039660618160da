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
 * Krylov-Duncan functions as in Bishop & Johnson, "The mechanics of vibration".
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

#endif
