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
 * Formulation (multiple shooting in impedance form; docs/method.md).  Every
 * link is cut into equal segments (a preloaded link: see
 * tf_tmm_set_preload), short enough at the highest frequency of
 * the plan that beta*h <= 4 (bending) and k*h <= 2.5 for the axial wave and
 * the Timoshenko shear and rotary waves: a plain transfer product over one
 * segment then loses under two digits (docs/stability.md), and an
 * Euler-Bernoulli segment has no clamped-clamped natural frequency (first at
 * beta*h = 4.730, k*h = pi) below the planned maximum.  A segment's field
 * matrix F (beam.h) is turned into its end impedance by splitting F into
 * displacement/force blocks: K = [[Fdf^-1 Fdd, -Fdf^-1], [-Fdf^-T, Fff Fdf^-1]].
 * The displacements at every segment boundary inside a link (3 per
 * boundary: u, w, psi in link axes) and the joint unknowns are the unknowns
 * of one symmetric system D(omega): the segment impedances, rotated to
 * global axes at the link ends, joined at the joints by the point
 * conditions (one translation pair per joint shared by every end, one
 * rotation per welded group and per pinned end, force and moment balance
 * with the point matrices of lumped masses -omega^2 m, rotary inertias
 * -omega^2 J, springs and supports).  D is entire in omega over the planned
 * range and det D vanishes exactly at the natural frequencies.
 *
 * Condensation (docs/method.md, "Condensation, guarded").  Before D is
 * factored, the unknowns that belong to one link (its interior sections,
 * axial and bending chains apart, and the rotation of a pinned end with no
 * inertia or spring) are eliminated link by link, each pivot under a growth
 * test (an update at most 64 times the entries it updates); a link whose
 * pivots fail keeps its unknowns.  The rest, the joint system, is factored
 * as L D L^T with Bunch-Kaufman pivoting (LAPACK dsytrf), or beyond 100
 * unknowns sparse (sparse.h, MUMPS; tf_tmm_set_factor).  Delta(omega) is
 * the product of the eliminated pivots and the joint system's determinant,
 * and s{D} the number of negative ones among both: those of the full D.
 * By Wittrick and Williams (1971) the number of natural frequencies below
 * omega is J = J0 + s{D(omega)}, J0 the segments' own clamped-clamped
 * frequencies below omega (tf_beam_cc_count): counted for Timoshenko
 * segments and for any segment beyond the sizing limits, 0 for
 * Euler-Bernoulli segments within them and for preloaded segments (each
 * certified: tf_tmm_set_preload).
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

#include "preload.h"
#include "tmfreq/kinematics.h"
#include "tmfreq/model.h"

typedef struct tf_tmm tf_tmm;

/* Workspace for model m (finalized: its map of unknowns built), planned
 * for omega = 0.  On success *out is a new workspace (tf_tmm_free); on
 * failure *out is NULL and d (if not NULL) says why: TF_ERR_NOMEM, or
 * TF_ERR_INTERNAL for a model with no links or no map.  The caller keeps m
 * alive while the workspace is used. */
tf_status tf_tmm_alloc(const tf_model *m, tf_tmm **out, tf_diag *d);
void tf_tmm_free(tf_tmm *w); /* NULL is harmless */

/* The same for the out-of-plane problem of m (docs/out-of-plane.md; every
 * section a link uses has out-of-plane data, else TF_ERR_INTERNAL): on the
 * map of tf_dofmap_build_oop (rotation pairs in the place of the
 * translations, w in the place of the rotations), each link's segments
 * with the beam of tf_model_beam_oop (bending E Iy, Euler-Bernoulli or
 * Timoshenko as in plane; torsion G J, rho Ip in the axial place), each
 * segment's impedance in the local order (twist, slope psi_z, w_z),
 * psi_z = dw_z/ds = -e_n . r, so that the end maps, the condensation, the
 * stiff/soft basis (twist in the place of elongation) and the factored
 * count are those of the in-plane problem; joint masses act on w.  The
 * Wittrick-Williams J0 is that of the segments' torsion (k h = n pi,
 * k = omega sqrt(rho Ip / (G J))) and bending.  Joints are welded out of
 * plane; ground and slider joints hold w and both rotations; a `tilt`
 * gives each rotation group its own pair, tied by its springs to the
 * joint's pair (assembled with the link terms, before the basis) or to
 * the frame (with the support springs).  tf_tmm_set_preload puts the axial
 * preload into the bending with E Iy as in plane (the same beam-column
 * segments, plans and certified counts; torsion does not see it).
 * Frequency evaluations and the mode (tf_tmm_mode, tf_tmm_mode_state,
 * tf_tmm_mode_joints: the same code as in plane, the state in the
 * out-of-plane quantities said there); tf_tmm_mode_displacement and
 * tf_tmm_static return
 * TF_ERR_INTERNAL. */
tf_status tf_tmm_alloc_oop(const tf_model *m, tf_tmm **out, tf_diag *d);

/* Use configuration c (link directions); copies what it needs. */
void tf_tmm_set_config(tf_tmm *w, const tf_config *c);

/* The work limit (tmfreq/limits.h TF_LIMIT_WORK, the default): the
 * factorisations of the joint system (tf_tmm_eval, tf_tmm_buckled,
 * tf_tmm_mode, tf_tmm_static), n^3 / 3 floating-point operations each for
 * a dense one of n unknowns, MUMPS's count of its operations for a sparse
 * one, summed over the workspace's life; one that would take the sum past
 * flops (a sparse one: by the operations of the last sparse one) is not
 * made, and its function returns TF_ERR_LIMIT.  tf_tmm_work: the sum so
 * far. */
void tf_tmm_set_work_limit(tf_tmm *w, double flops);
double tf_tmm_work(const tf_tmm *w);

/* How the joint system is stored and factored, from the next tf_tmm_plan
 * on, and how its stiff elongations are kept apart from the soft motions.
 * AUTO (the default): a joint system of at most 100 translations and
 * rotations (before any condensation) takes the stiff/soft basis T where
 * the stiffnesses spread, and is factored dense (LAPACK dsytrf,
 * Bunch-Kaufman) up to 100 unknowns of the condensed system (400 while T
 * is not the identity: its translation block is dense) and sparse beyond
 * (sparse.h: MUMPS, AMD ordering, 1x1 and 2x2 pivots; the same inertia and
 * determinant); a bigger one takes the mixed form (each stiff link's axial
 * force an unknown of its own, docs/method.md), dense up to 100 unknowns
 * and sparse beyond, in memory and work that grow with the structure.
 * DENSE or SPARSE: that storage whatever the size, with the basis T;
 * MIXED: sparse, in the mixed form (the tests compare the three).  A
 * change of mode leaves no plan in force: evaluations are refused
 * (TF_ERR_INTERNAL) until tf_tmm_plan.  TF_ERR_NOMEM when the basis's
 * arrays (nt^2 doubles) do not fit. */
enum { TF_TMM_FACTOR_AUTO = 0, TF_TMM_FACTOR_DENSE = 1, TF_TMM_FACTOR_SPARSE = 2, TF_TMM_FACTOR_MIXED = 3 };
tf_status tf_tmm_set_factor(tf_tmm *w, int mode);

/* Fix the segmentation for every omega in [0, omega_max] (rad/s).  The sign
 * of Delta is consistent only between evaluations under one plan.  Returns
 * TF_ERR_CASE when the plan's system would have more than
 * TF_LIMIT_PLAN_UNKNOWNS unknowns (tf_tmm_plan_refusal says why),
 * TF_ERR_NOMEM when the system of that plan does not fit in memory,
 * TF_ERR_INTERNAL for a negative or non-finite omega_max, TF_ERR_NUMERIC
 * when no segment length certifies a preloaded link's count up to
 * omega_max (a Timoshenko link's preload reaching -kGA/2: a case outside
 * what the engine can certify); a preloaded link that would need more than
 * TF_TMM_MAX_SEGMENTS (100000) segments for it (a compression far beyond
 * its buckling loads) is refused as beyond the plan limit (TF_ERR_CASE,
 * tf_tmm_plan_refusal naming it with 100001 segments); on failure the
 * previous plan stays in force. */
tf_status tf_tmm_plan(tf_tmm *w, double omega_max);

/* A plan whose system would have more than TF_LIMIT_PLAN_UNKNOWNS unknowns
 * (tmfreq/limits.h) is refused by tf_tmm_plan with
 * TF_ERR_CASE; this says which: the link with the most segments, their
 * number, the plan's unknowns and its omega_max (rad/s). */
typedef struct {
    size_t link, nseg, n;
    double omega;
} tf_tmm_refusal;
tf_tmm_refusal tf_tmm_plan_refusal(const tf_tmm *w);
double tf_tmm_plan_max(const tf_tmm *w);

/* Axial preload of every link (beam-columns, beam.h: tf_beam_field_pre):
 * npoly[3 l .. 3 l + 2] = (n0, n1, n2) of link l, N(s) = n0 + n1 s + n2 s^2
 * in N (tension positive), s in m from the link's end A; copied, kept
 * until the next call (tf_tmm_static solves without it and keeps it).
 * NULL or all zero: no preload, the engine's arithmetic and cost exactly
 * those of a workspace that never had one.  The bending equation of link
 * l becomes EI w'''' - (N w')' - rho A omega^2 w = 0 (Timoshenko: N on the
 * slope of the deflected axis), T the total transverse force; axial
 * equations and point conditions are unchanged.  Plans and counts with a
 * preload: a preloaded link keeps equal segments, as many as the unloaded
 * rule asks and at least L / tf_beam_pre_seglen(omega_max) (the beam-column
 * series' accuracy domain, and no clamped-clamped frequency of a segment
 * below omega_max, so none buckles either), refined until each segment,
 * with its own shifted polynomial, is certified by
 * tf_beam_pre_no_cc_below: every preloaded segment has J0 = 0, and the
 * count is certified for Euler-Bernoulli and Timoshenko links alike.  The
 * count is then the number of eigenvalues omega_n^2 of the preloaded
 * structure below omega^2, negative ones (buckled modes) included.
 * A changed preload leaves the workspace planned for omega = 0 (a mode of
 * tf_tmm_mode is gone): plan again before frequency evaluations.  Returns
 * TF_ERR_INTERNAL for a coefficient that is not finite (nothing changed),
 * TF_ERR_NUMERIC (see tf_tmm_plan) or TF_ERR_NOMEM when not even the
 * omega = 0 plan can be made: then no plan is in force and evaluations
 * return TF_ERR_INTERNAL until a tf_tmm_plan succeeds. */
tf_status tf_tmm_set_preload(tf_tmm *w, const double *npoly);

/* Number of buckled modes under the preload in force: the number of
 * negative eigenvalues of the preloaded static stiffness, the count of
 * tf_tmm_eval at omega = 0 under the plan in force (certified: each
 * preloaded segment is certified at the plan's maximum, hence at 0).
 * Meaningful for a configuration with no zero-frequency mode (a driven
 * linkage, a held structure).  The errors of tf_tmm_eval. */
tf_status tf_tmm_buckled(tf_tmm *w, size_t *nneg);

/* The multiplicity of the root at omega (rad/s): the jump of the count
 * over omega (1 +- rel), under a plan made for omega (1 + 2 rel); 1 when it
 * does not jump.  The errors of tf_tmm_plan and tf_tmm_eval. */
tf_status tf_tmm_multiplicity(tf_tmm *w, double omega, double rel, size_t *mult);

/* Evaluate at omega (0 <= omega <= planned maximum, rad/s): *count = number of
 * natural frequencies strictly below omega (zero-frequency modes included),
 * Delta(omega) as *sign (-1, 0, +1) and *logabs.  Any pointer may be NULL.
 * TF_ERR_INTERNAL for omega outside the plan. */
tf_status tf_tmm_eval(tf_tmm *w, double omega, size_t *count, int *sign, double *logabs);

/* Number of joint unknowns (dofmap.h: translations and rotation entries). */
size_t tf_tmm_joint_dofs(const tf_tmm *w);

/* Mode shape at a natural frequency omega (rad/s; plan first with
 * tf_tmm_plan(w, omega) or above): the null vector of the condensed joint
 * system that tf_tmm_eval factors, by inverse iteration with its L D L^T
 * factors, then by back-substitution the joint translations from the basis
 * T, the eliminated pinned end rotations and the interior sections of the
 * condensed links; kept in w until the next call.  For a repeated
 * frequency it is one vector of the eigenspace.  Allocates its buffers
 * (TF_ERR_NOMEM); TF_ERR_NUMERIC when no null vector is found,
 * TF_ERR_INTERNAL for omega outside the plan. */
tf_status tf_tmm_mode(tf_tmm *w, double omega);

/* Modal displacement of that mode (in plane), global axes, arbitrary common scale, at
 * arc length s (m) from end A of `link`: the state at the start of the
 * segment holding s (its displacements from the mode vector, its section
 * forces from the segment impedance) carried by the field matrix to s
 * (a preloaded link: that segment's, with its own shifted polynomial).
 * TF_ERR_INTERNAL for a link out of range, or with no mode under the plan
 * in force. */
tf_status tf_tmm_mode_displacement(const tf_tmm *w, size_t link, double s, double *dx, double *dy);

/* The whole state of that mode at arc length s (m) from end A of `link`,
 * in the link's axes (beam.h): state = (u, w, psi, N, T, M) in m, m, rad,
 * N, N, N*m, the same common scale as tf_tmm_mode_displacement (whose
 * (dx, dy) are (u, w) turned to global axes).  With a preload T is the
 * total transverse force (beam.h, tf_tmm_set_preload).  Out of plane
 * (tf_tmm_alloc_oop): state = (phi, w, psi, Tq, T, M) in rad, m, rad,
 * N*m, N, N*m: phi the twist (rotation about the link's axis from end A to
 * B, right-handed), w the displacement along global z = x cross y, psi =
 * dw/ds (Euler-Bernoulli; Timoshenko: the section's rotation), Tq the
 * torque, T and M the shear force and the bending moment (M = E Iy psi').
 * Computed as tf_tmm_mode_displacement does; the same errors. */
tf_status tf_tmm_mode_state(const tf_tmm *w, size_t link, double s, double state[6]);

/* Segments of `link` under the plan in force (equal lengths; 0 for a link
 * out of range): inside each the state of tf_tmm_mode_state is an entire
 * function of s whose wave numbers times the segment length are at most
 * about 4 (the plan's sizing rules; not for a link held at
 * TF_TMM_MAX_SEGMENTS). */
size_t tf_tmm_mode_segments(const tf_tmm *w, size_t link);

/* The joint unknowns of that mode (tf_tmm_joint_dofs of them, dofmap.h
 * order: translations in m, rotations in rad; out of plane the rotation
 * pairs in rad, then w in m), the same scale, into q.
 * TF_ERR_INTERNAL with no mode under the plan in force. */
tf_status tf_tmm_mode_joints(const tf_tmm *w, double *q);

/* Static solution of configuration c under the loads q (preload.h) into out
 * (both sized for the workspace's model): the omega = 0 system of
 * tf_tmm_eval, assembled the same way (set to c, planned for omega = 0:
 * one segment per link; pinned end rotations condensed; translations in
 * the stiff/soft basis T), with the right-hand side of the joint loads and
 * of each link's exact fixed-end forces (the particular solution of its
 * linear distributed loads on the member clamped at both ends:
 * Euler-Bernoulli, or Timoshenko with the shear flexibility in the end
 * moments and shears), condensed like the matrix (f_j - K_jp K_pp^-1 f_p)
 * and transformed by T^T; solved with the L D L^T factors, then the
 * eliminated rotations and the translations q = T q' recovered.  Exact to
 * roundoff: the end resultants from the end displacements and the
 * particular solution, N(s) = N(0) - integral_0^s q_x.
 * nzero: the model's number of zero-frequency modes in c, as the solver
 * counts them (tf_rigid_zero_modes: the count at omega = 0+).  The static
 * stiffness must be positive definite: when nzero > 0, or the factored
 * omega = 0 system has negative or exactly zero pivots (negative
 * eigenvalues: modes below omega = 0), TF_ERR_CASE "the preload needs a
 * model with no zero-frequency mode (N found)", N = nzero + the number of
 * negative eigenvalues (at least 1).  TF_ERR_CASE too for a moment on a
 * joint with no fixed end or a load that is not finite; TF_ERR_INTERNAL
 * for sizes that do not match the model.  The structure is solved
 * without the preload of tf_tmm_set_preload (the linear static solution
 * that gives one); that preload stays set.  Leaves w set to c and planned
 * for omega = 0 (a previous mode of tf_tmm_mode is gone): plan again before
 * frequency evaluations; with a preload set, TF_ERR_NUMERIC when that plan
 * cannot be made (as tf_tmm_set_preload).  No allocation without a
 * preload (the workspace is sized at tf_tmm_alloc; a preloaded plan sizes
 * its segments' storage). */
/* The same for nq load sets q[i] into out[i] at once (one configuration and
 * one stiff/soft basis for all). */
tf_status tf_tmm_static_n(tf_tmm *w, const tf_config *c, size_t nzero, const tf_loadset *const *q,
                          tf_static_result *const *out, size_t nq, tf_diag *d);
tf_status tf_tmm_static(tf_tmm *w, const tf_config *c, size_t nzero, const tf_loadset *q,
                        tf_static_result *out, tf_diag *d);

/* Reference scales used internally: time scale t0 (s) so omega_scaled = omega*t0. */
double tf_tmm_time_scale(const tf_tmm *w);

/* The map of the joint unknowns the workspace solves on (the model's, or
 * out of plane its own: dofmap.h, plane = 1). */
const tf_dofmap *tf_tmm_map(const tf_tmm *w);

#endif
