/* tmfreq: the transfer matrix engine (multiple shooting in impedance form).
 *
 * Sign conventions.  Global axes x right, y up, rotations CCW.  A member's
 * local axes: x from its end A to end B, y = x turned +90 deg.  Member state
 * (u, w, psi, N, T, M) and its field matrix: see beam.h.  Joint unknowns
 * ("dofs"): two global translations (ux, uy) per active non-ground joint, a
 * single translation q along the guide for a slider (ux, uy) = q (cos g, sin g),
 * and one rotation per model rotation entry (model.h: welded group, pinned end,
 * drive-spring end); clamped ends and ground translations are not unknowns.
 *
 * Formulation (multiple shooting in impedance form).  Every link is cut
 * into equal segments, short enough at the highest frequency of the search
 * (beta*h <= 2, k_axial*h <= 2, and the same for the Timoshenko shear and
 * rotary wave numbers) that a plain transfer product over one segment keeps
 * full precision (DESIGN.md, "Stability") and the segment has no
 * clamped-clamped natural frequency below that frequency.  A segment's field
 * matrix F (beam.h) is turned into its end impedance by splitting F into
 * displacement/force blocks: K = [[Fdf^-1 Fdd, -Fdf^-1], [-Fdf^-T, Fff Fdf^-1]]
 * (no pole below the planned frequency).  The state at every segment boundary
 * inside a link is an unknown (3 per boundary: u, w, psi in link axes); the
 * segment impedances, rotated to global axes at the link ends, are joined at
 * the joints by the point conditions: one translation pair per joint shared
 * by every end (compatibility), one rotation per welded group and per pinned
 * end (a pin's own rotation carries its zero moment), force and moment
 * balance with the point matrices of lumped masses -omega^2 m, rotary
 * inertias -omega^2 J, springs and supports.  The resulting symmetric system
 * matrix D(omega) is entire in omega over the planned range (no inversion of
 * a frequency-dependent block is left in it), and det D vanishes exactly at
 * the natural frequencies.  It is factored as L D L^T with Bunch-Kaufman
 * pivoting (LAPACK dsytrf): pivoting keeps the factorisation stable where an
 * elimination in a fixed order (the Riccati recursion along a chain) loses
 * every digit near a link's clamped-clamped frequency.  The factorisation
 * gives det D as sign and log|.| and its inertia: by Wittrick and Williams
 * (1971) the number of natural frequencies below omega is
 * J = J0 + s{D(omega)}, with J0 = 0 since no segment has a clamped-clamped
 * frequency below the planned maximum.
 *
 * Soft modes in stiff structures (docs/stability.md, item 3): each
 * segment's axial impedance is kept split into its elongation stiffness and
 * a remainder computed without cancellation, and where the constraint
 * stiffnesses of a configuration span more than 1e5 the joint translations
 * are taken in an orthonormal basis T (singular vectors of the weighted
 * elongation, transverse, spring and mass rows) in which each elongation
 * stiffness is assembled as ke (T^T g)(T^T g)^T: T^T D T is congruent to D
 * with det T^2 = 1, so count and Delta are unchanged.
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

/* Mode shape at a natural frequency omega (rad/s; plan first with
 * tf_tmm_plan(w, omega) or above): the null vector of D(omega) by inverse
 * iteration (LDL^T solves), kept in w until the next call.  For a repeated
 * frequency it is one vector of the eigenspace. */
tf_status tf_tmm_mode(tf_tmm *w, double omega);

/* Modal displacement of that mode, global axes, arbitrary common scale, at
 * arc length s (m) from end A of `link`: the state at the start of the
 * segment holding s (its displacements from the mode vector, its section
 * forces from the segment impedance) carried by the field matrix to s. */
tf_status tf_tmm_mode_displacement(const tf_tmm *w, size_t link, double s, double *dx, double *dy);

/* Reference scales used internally: time scale t0 (s) so omega_scaled = omega*t0. */
double tf_tmm_time_scale(const tf_tmm *w);

#endif
