/* tmfreq (internal): rigid motions of the elastic model, the count of its
 * zero-frequency modes.
 *
 * A rigid motion is a small motion of the joint unknowns (dofmap.h:
 * translations, a slider's displacement along its guide, then the rotation
 * entries) with every member rigid: no elongation of a link, and each end's
 * rotation equal to the rotation of its link.  Ground joints and clamped
 * ends do not move (they are not unknowns); a support spring with k > 0
 * holds its direction, a drive with stiffness (or a torsional spring, kt > 0)
 * holds its rotation.  The frequency solvers skip one zero-frequency mode
 * per independent rigid motion.  Kernel: no stdio, never exits.
 */
#ifndef TMFREQ_RIGID_H
#define TMFREQ_RIGID_H

#include <stddef.h>

#include "tmfreq/config.h"
#include "tmfreq/model.h"

/* 1 when model m (finalised) has no rigid motion in any configuration: a
 * structure (no drive) whose every joint is held to the ground through
 * welded links (topo.h, held).  Its links then have both ends fixed, so
 * every translation and rotation unknown of the rigid-motion constraints
 * is zero: no zero-frequency mode, no SVD needed. */
int tf_rigid_none(const tf_model *m);

/* Number of zero-frequency modes of the model m (finalised) in
 * configuration c: the dimension of the space of rigid motions, from an SVD
 * (tf_la_svals) of tf_rigid_matrix with relative singular value threshold
 * rtol > 0 (the solver uses 1e-6: a double-precision configuration at a
 * dead centre is only determined to about 1e-7 from singular); 0 at once
 * where tf_rigid_none.  Allocates per call.  TF_ERR_INTERNAL on bad arguments, TF_ERR_NOMEM,
 * TF_ERR_NUMERIC when the SVD fails. */
tf_status tf_rigid_zero_modes(const tf_model *m, const tf_config *c, double rtol, size_t *nzero,
                              tf_diag *d);

/* The matrix behind tf_rigid_zero_modes, column-major *nrow x *ncol
 * (nrow >= ncol), written into A (room for cap doubles; A == NULL: only the
 * sizes).  Columns: the joint unknowns of m->topo->dofs, translations in units of
 * the longest link (u = Lmax t), rotations in rad.  Rows, each scaled to unit
 * Euclidean norm in the space of the physical motions (ux, uy per moving
 * joint, then the rotations) before a slider's (ux, uy) are mapped onto its
 * one unknown along the guide (so a row that only just touches a guide
 * keeps its small entry): per link its elongation (uB - uA).e / L and, per
 * end, (uB - uA).n / L - theta_end (e: the link direction c->phi, n: e
 * turned by +90 deg); a row per support spring kx > 0 (ux) and ky > 0 (uy);
 * a row per rotation entry with kt > 0; zero rows to make nrow >= ncol.
 * Its entries depend smoothly on the configuration, so by Weyl's inequality
 * (|sigma_i(A) - sigma_i(B)| <= ||A - B||_F) a caller can tell that the
 * count cannot have changed without a new SVD (solver.c).
 * TF_ERR_INTERNAL on bad arguments or when cap is too small. */
tf_status tf_rigid_matrix(const tf_model *m, const tf_config *c, double *A, size_t cap,
                          size_t *nrow, size_t *ncol, tf_diag *d);

/* Rank from singular values sv[0..n) (descending): those above rtol*sv[0]. */
size_t tf_rigid_rank(const double *sv, size_t n, double rtol);

#endif
