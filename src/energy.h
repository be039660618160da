/* tmfreq (internal): the energies of a transfer matrix mode (solver.h,
 * tf_energy), integrated along the links.  Kernel: no stdio, never exits. */
#ifndef TMFREQ_ENERGY_H
#define TMFREQ_ENERGY_H

#include <stddef.h>

#include "tmfreq/model.h"
#include "tmfreq/solver.h"
#include "tmm.h"

/* Sub-intervals per TMM segment and Gauss-Legendre points per sub-interval.
 * A segment's wave numbers times its length are at most about 4 (tmm.h), so
 * on a sub-interval of length H the integrands (products of two states)
 * vary at most like exp(a x) with a H <= 2; the n-point rule's relative
 * error on it is about (a H)^2n (n!)^4 / ((2n + 1) ((2n)!)^3): 1.1e-18 for
 * n = 8, below roundoff. */
#define TF_ENERGY_SUB 4
#define TF_ENERGY_GAUSS 8

/* The energies of the mode held by w (tf_tmm_mode at omega, rad/s) into e
 * (its link and joint arrays, the totals; not freq_hz, multiplicity nor
 * preload).
 * npoly: the preload of every link (3 per link, SI, tf_tmm_set_preload),
 * NULL without one.  q: room for tf_tmm_joint_dofs(w) values.  The errors
 * of tf_tmm_mode_state. */
tf_status tf_energy_tmm(const tf_model *m, const tf_tmm *w, double omega, const double *npoly, double *q,
                        tf_energy *e);

/* The joints' and the drive's energies (e->joint, e->drive) of a mode at
 * omega (rad/s) from its joint unknowns q (dofmap.h order, m and rad: the
 * first tf_dofmap n entries of a TMM or FEM mode vector). */
void tf_energy_points(const tf_model *m, double omega, const double *q, tf_energy *e);

/* Out of plane: the joints' energies (e->joint; e->drive = 0) of a mode at
 * omega (rad/s) from its unknowns q on the out-of-plane map (dofmap.h
 * tf_dofmap_build_oop order: rotation pairs in rad, w in m): the joint
 * masses on w, the tilt springs to the frame and between the rotation
 * groups' pairs and the joint's. */
void tf_energy_points_oop(const tf_model *m, const tf_dofmap *map, double omega, const double *q, tf_energy *e);

/* e->strain and e->kinetic from its link, joint and drive energies. */
void tf_energy_totals(const tf_model *m, tf_energy *e);

#endif
