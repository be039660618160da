/* tmfreq: the transfer matrix engine, in its stable (Riccati / impedance) form.
 *
 * Sign conventions.  Global axes x right, y up, rotations CCW.  A member's
 * local axes: x from its end A to end B, y = x turned +90 deg.  Member state
 * (u, w, psi, N, T, M) and its field matrix: see beam.h.  Joint unknowns
 * ("dofs"): two global translations (ux, uy) per active non-ground joint, a
 * single translation q along the guide for a slider (ux, uy) = q (cos g, sin g),
 * and one rotation per model rotation entry (model.h: welded group, pinned end,
 * drive-spring end); clamped ends and ground translations are not unknowns.
 *
 * Formulation.  Every link is cut into 2^k equal segments, short enough at the
 * highest frequency of the search (beta*h <= 2 and k_axial*h <= 2) that a plain
 * transfer product over one segment keeps full precision and the segment has
 * no clamped-clamped natural frequency below that frequency.  A segment's field
 * matrix F is turned into its end-impedance (dynamic stiffness) by splitting F
 * into displacement/force blocks: K = [[Fdf^-1 Fdd, -Fdf^-1],
 * [-Fdf^-T, Fff Fdf^-1]]; two equal halves are joined by eliminating their
 * common section (a Riccati / doubling step, Horner & Pilkey 1978), k times.
 * The link impedances, in global axes, are joined at the joints by the point
 * conditions (compatibility of translations, shared rotation of welded ends,
 * zero moment at a pinned end through its own rotation unknown, force and
 * moment balance with the point matrices of lumped masses -omega^2 m, rotary
 * inertias -omega^2 J, springs k, supports).  Nothing frequency-dependent is
 * inverted without its determinant being kept: the frequency determinant
 *     Delta(omega) = prod(det of every eliminated section block) * det(K_joint)
 * is the determinant of the full segmented system, an entire function of
 * omega over the planned range (no poles), carried as sign and log|.|; its
 * zeros are exactly the natural frequencies.  The same factorisations give the
 * Wittrick-Williams count (1971): the number of natural frequencies below
 * omega is J = sum of negative eigenvalues of the eliminated blocks + the
 * negative eigenvalues of K_joint (LDL^T), J0 = 0 since no segment has a
 * clamped-clamped frequency below the planned maximum.
 *
 * Internally everything is scaled: lengths by the longest link, forces by a
 * reference EI/L^2, masses by a reference rho*A*L (so omega is scaled too).
 * Kernel: no stdio, never exits, no allocation in tf_tmm_eval.
 */
#ifndef TMFREQ_TMM_H
#define TMFREQ_TMM_H

#include <stddef.h>

#include "tmfreq/kinematics.h"
#include "tmfreq/model.h"

typedef struct tf_tmm tf_tmm;

/* Workspace for one model.  The caller keeps m alive while it is used. */
tf_tmm *tf_tmm_alloc(const tf_model *m);
void tf_tmm_free(tf_tmm *w);

/* Use configuration c (link directions); copies what it needs. */
void tf_tmm_set_config(tf_tmm *w, const tf_config *c);

/* Fix the segmentation for every omega in [0, omega_max] (rad/s).  The sign
 * of Delta is consistent only between evaluations under one plan. */
void tf_tmm_plan(tf_tmm *w, double omega_max);
double tf_tmm_plan_max(const tf_tmm *w);

/* Evaluate at omega (0 <= omega <= planned maximum, rad/s): *count = number of
 * natural frequencies strictly below omega (zero-frequency modes included),
 * Delta(omega) as *sign (-1, 0, +1) and *logabs.  Any pointer may be NULL. */
tf_status tf_tmm_eval(tf_tmm *w, double omega, size_t *count, int *sign, double *logabs);

/* Number of joint unknowns (size of K_joint) and of all unknowns of the
 * segmented system under the current plan. */
size_t tf_tmm_joint_dofs(const tf_tmm *w);
size_t tf_tmm_total_dofs(const tf_tmm *w);

/* Reference scales used internally: time scale t0 (s) so omega_scaled = omega*t0. */
double tf_tmm_time_scale(const tf_tmm *w);

#endif
