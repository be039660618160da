/* tmfreq: position analysis of the linkage at a crank angle.
 *
 * Unknowns: positions of the non-ground active joints (m); of a structure
 * (no drive) those not held to the ground through welded links (see
 * tf_kin_mobility).  Constraints:
 * link lengths (from the reference configuration), fixed angles between
 * welded ends at a joint (ends welded at a ground joint keep their absolute
 * angles), slider lines (through the reference position along the guide),
 * and, with a drive, the crank angle (direction from the drive joint to the
 * crank's other joint, degrees CCW from +x).  Solved by Newton / Gauss-Newton
 * (least squares: redundant constraints such as a welded triangle are fine),
 * continued in small steps from the reference configuration so that the
 * assembly branch is kept.  The solution is then polished in long double:
 * Newton corrections with residuals evaluated in long double from the case's
 * numbers as read (tf_joint xe/ye, guide_deg_e; the angle argument below), the
 * corrections from the double Jacobian; the configuration returned is that
 * solution rounded once.  Near a dead centre this keeps digits that the
 * double data would lose (docs/method.md).  The configuration type is in
 * config.h (included here); the rigid-motion (zero-mode) count of a
 * configuration in src/rigid.h.  The rigid-body motion (velocities and
 * accelerations: derivatives of the position solution with respect to the
 * crank angle) is at the end (src/motion.c).  Kernel: no stdio, never exits.
 */
#ifndef TMFREQ_KINEMATICS_H
#define TMFREQ_KINEMATICS_H

#include <stddef.h>

#include "tmfreq/config.h"
#include "tmfreq/model.h"

typedef struct tf_kin tf_kin;

/* Workspace for one finalised model (kept by pointer: it must outlive the
 * workspace); keeps the last solved configuration.  On success *out owns a
 * new workspace (tf_kin_free).  Errors: TF_ERR_NOMEM (out of memory),
 * TF_ERR_NUMERIC (LAPACK failed on the reference configuration),
 * TF_ERR_INTERNAL (no model, or one tf_model_finalize did not check). */
tf_status tf_kin_alloc(const tf_model *m, tf_kin **out, tf_diag *d);
void tf_kin_free(tf_kin *k);

/* Mobility of the model without the drive (number of independent rigid
 * motions of the linkage with ground joints and sliders held, and the
 * spring holds below), from the rank of the constraint Jacobian at the
 * reference configuration.  In a structure (no drive) the joints held to
 * the ground through welded links cannot move and are no unknowns: the
 * rank is that of the other joints' constraints (none, and no SVD, for a
 * welded structure), at most 400 joints and 200 links (limits.h,
 * TF_LIMIT_DENSE_JOINTS, TF_LIMIT_DENSE_LINKS). */
size_t tf_kin_mobility(const tf_kin *k);

/* Spring holds.  A support spring is elastic, not a rigid-body freedom:
 * when the rigid constraints alone leave the crank angle short of
 * determining the configuration, the moving joints with a support spring
 * (`spring`, kx or ky > 0) hold their reference position in the position
 * analysis (an elastic bearing does not move with the mechanism), one
 * direction at a time (x where kx > 0, then y where ky > 0, joints in case
 * order), each kept only if it takes out a freedom other than the crank's,
 * until the crank angle determines the configuration.  If the holds cannot
 * make it so, none is kept.  The frozen vibration model is not affected
 * (the spring stays elastic there).
 * tf_kin_mobility_rigid: the mobility before the holds; tf_kin_nhold: the
 * number kept; tf_kin_hold: the i-th (joint index, axis 0 = x, 1 = y),
 * TF_ERR_INTERNAL for i out of range. */
size_t tf_kin_mobility_rigid(const tf_kin *k);
size_t tf_kin_nhold(const tf_kin *k);
tf_status tf_kin_hold(const tf_kin *k, size_t i, size_t *joint, int *axis);

/* 1 when the crank angle determines the configuration (a drive, mobility 1
 * and the crank angle constraint independent of the others). */
int tf_kin_angle_determines(const tf_kin *k);

/* Conditioning of the current configuration: smallest / largest singular
 * value of the scaled, crank-driven position Jacobian there (the solution
 * of the last tf_kin_at / tf_kin_step).  Near a dead-centre (limit)
 * position it falls like the square root of the distance to it, rad
 * (four-bar of cases/extreme/deadcentre_limit.csv: 3.2e-4 at 1e-6 rad);
 * 1 without a drive or when the crank angle does not determine the
 * configuration. */
double tf_kin_condition(const tf_kin *k);

/* Crank angle of the reference configuration, deg (0 without a drive). */
double tf_kin_reference_angle(const tf_kin *k);

/* Configuration at `angle_deg` (long double: pass the angle as read, e.g.
 * tf_model_ext(m->angle_deg, m->angle_deg_e)) reached from the reference configuration the
 * shorter way, or the other way if it cannot pass (contract).  Makes it the
 * current configuration of k.  TF_ERR_CASE with a message naming the
 * reachable range when the angle cannot be reached; TF_ERR_CASE too (a bad case for
 * that angle, exit 2) when the model's configuration is not determined by the crank
 * angle and the angle differs from the reference one: "the crank angle does
 * not determine the configuration (mobility N): ...". */
tf_status tf_kin_at(tf_kin *k, long double angle_deg, tf_config *out, tf_diag *d);

/* Continue from the current configuration of k to `angle_deg` (unwrapped:
 * 0 -> 360 turns once CCW), in small steps, and make it current.  Used by
 * sweeps: tf_kin_at(FROM) then tf_kin_step for each next angle. */
tf_status tf_kin_step(tf_kin *k, long double angle_deg, tf_config *out, tf_diag *d);

/* Reachable crank range from the reference configuration: *full = 1 when the
 * crank turns fully; otherwise [*lo_deg, *hi_deg] (lo <= ref <= hi, unwrapped)
 * are the limits (dead-centre positions) found to within 1e-6 deg. */
tf_status tf_kin_range(tf_kin *k, int *full, double *lo_deg, double *hi_deg, tf_diag *d);
/* With *full = 1: *lo_deg = reference angle, *hi_deg = reference + 360.
 * No drive, or a crank angle that does not determine the configuration:
 * *full = 0 and *lo_deg = *hi_deg = the reference angle (0 without drive).
 * The limits are cached in k: later calls, and errors of tf_kin_at and
 * tf_kin_step that name the range, cost nothing more. */

/* ---- rigid-body motion (src/motion.c) ------------------------------------
 *
 * Derivatives of the position solution with respect to the crank angle
 * theta (rad), analytic from the constraint Jacobian Phi_p (the constraints
 * above with the drive row): the velocity solves Phi_p p' = -Phi_theta, the
 * acceleration Phi_p p'' = -gamma, gamma the second derivatives of the
 * constraints along p' (lengths, welded and clamped angles, the crank
 * angle; slider lines are linear), both from one SVD of Phi_p by the
 * minimum-norm least-squares solution, exact for the consistent right-hand
 * sides of redundant constraints (a welded triangle).  A slider's p' and p''
 * lie along its guide; ground joints and joints on no link have zero.
 *
 * At constant crank speed Omega (rad/s): joint velocity p' Omega (m/s),
 * acceleration a_j = p_j'' Omega^2 (m/s^2); link angular velocity
 * phi_l' Omega (rad/s, CCW), angular acceleration phi_l'' Omega^2 (rad/s^2). */
typedef struct {
    size_t njoint, nlink;
    double *dx, *dy;     /* per joint: p' = dp/dtheta, m/rad                   */
    double *ddx, *ddy;   /* per joint: p'' = d^2p/dtheta^2, m/rad^2            */
    double *dphi;        /* per link: dphi_l/dtheta (phi: config.h, CCW; the
                            crank's is 1), rad/rad                           */
    double *ddphi;       /* per link: d^2phi_l/dtheta^2, rad/rad^2              */
    double cond;         /* smallest / largest singular value of the scaled
                            Phi_p at the configuration (as tf_kin_condition):
                            falls like sqrt(distance to a dead centre, rad)    */
} tf_motion;

/* A motion sized for m (zeroed); NULL when m is NULL or out of memory.
 * tf_motion_free(NULL) is harmless. */
tf_motion *tf_motion_alloc(const tf_model *m);
void tf_motion_free(tf_motion *mo);

/* The rigid-body motion at configuration c: any configuration of k's model
 * that closes (tf_config_residual below 1e-9), e.g. the one tf_kin_at or
 * tf_kin_step just returned; only c's joint positions are read.  Fills mo
 * (mo->cond also on the dead-centre error).  Errors:
 *   TF_ERR_CASE     no drive ("a speed needs a drive"), or the crank angle
 *                   does not determine the configuration (mobility N);
 *   TF_ERR_NUMERIC  at a dead centre, where Phi_p is singular with the
 *                   crank row (mo->cond below 1e-6: there the velocity is
 *                   not defined, or (a change point) not unique; near one it
 *                   grows like 1/sqrt(distance) and its relative error like
 *                   DBL_EPSILON / cond): "dead centre at crank angle ... deg:
 *                   the rigid-body velocity is not defined (conditioning ...)";
 *   TF_ERR_INTERNAL bad arguments: NULL, sizes not those of the model, or a
 *                   c that does not close.
 * Costs one Jacobian and one SVD of the driven constraint system (no
 * allocation: k's workspace). */
tf_status tf_kin_motion(tf_kin *k, const tf_config *c, tf_motion *mo, tf_diag *d);

/* Position derivatives of the point of link l at arc length s (m) from its
 * end A (m->link[l].joint[0]), from c and mo (rigid link): p' = p_A' + s phi' e_perp and
 * p'' = p_A'' + s (phi'' e_perp - phi'^2 e_l), e_l = (cos phi, sin phi),
 * e_perp = e_l turned by +90 deg; m/rad and m/rad^2 (times Omega^2: the
 * acceleration at crank speed Omega).  Any of the outputs may be NULL. */
void tf_motion_point(const tf_model *m, const tf_config *c, const tf_motion *mo, size_t l, double s,
                     double *vx, double *vy, double *ax, double *ay);

#endif
