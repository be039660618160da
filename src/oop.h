/* tmfreq (internal): the out-of-plane frequencies of one configuration.
 *
 * The certified root search (roots.h) on the out-of-plane transfer matrix
 * problem (tmm.h: tf_tmm_alloc_oop), for the commands.  Kernel: no stdio,
 * never exits.
 */
#ifndef TMFREQ_OOP_H
#define TMFREQ_OOP_H

#include <stddef.h>

#include "tmfreq/config.h"
#include "tmfreq/model.h"
#include "tmfreq/shape.h"
#include "tmfreq/solver.h"

/* Zero-frequency modes of the out-of-plane problem: 3 (w and the two
 * rotations of a rigid body) for every connected set of links that meets
 * no ground or slider joint (every other one is held: its joints are
 * welded out of plane, and a ground or slider joint holds w and both
 * rotations). */
size_t tf_oop_zero_modes(const tf_model *m);

/* The nmodes lowest non-zero out-of-plane natural frequencies of m in
 * configuration c (Hz, ascending), or with fmax_hz > 0 every one below
 * fmax_hz (at most cap), to relative tolerance tol, into hz; *n their
 * number, *nzero the zero-frequency modes (not listed).  TF_ERR_INTERNAL
 * when a section that a link uses has no out-of-plane data; TF_ERR_USAGE
 * when more than cap lie below fmax_hz; the errors of the root search. */
tf_status tf_oop_freqs(const tf_model *m, const tf_config *c, size_t nmodes, double fmax_hz, double tol,
                       double *hz, size_t cap, size_t *n, size_t *nzero, tf_diag *d);

/* A workspace for repeated out-of-plane solves of m (a sweep: one per
 * thread), with room for cap guesses.  TF_ERR_NOMEM; TF_ERR_INTERNAL as
 * tf_oop_freqs; *out = NULL on failure. */
typedef struct tf_oop tf_oop;
tf_status tf_oop_alloc(const tf_model *m, size_t cap, tf_oop **out, tf_diag *d);
void tf_oop_free(tf_oop *w); /* NULL: nothing */

/* tf_oop_freqs on the workspace; guess_hz: NULL, or nguess predicted
 * frequencies (Hz, ascending: the previous configuration's), bracketed by
 * a relative half-width of TF_OOP_GUESS_REL (the root search's count keeps
 * them certified: a guess only places the brackets). */
#define TF_OOP_GUESS_REL 2e-3

/* The number of out-of-plane natural frequencies of c strictly below hz
 * (> 0, Hz), its zero-frequency modes left out: the Wittrick-Williams count
 * of the workspace's problem (with the preload set, if any), no root
 * solved.  TF_ERR_CASE when the plan up to hz is beyond the plan limit. */
tf_status tf_oop_count(tf_oop *w, const tf_config *c, double hz, size_t *count, tf_diag *d);
tf_status tf_oop_run(tf_oop *w, const tf_config *c, size_t nmodes, double fmax_hz, double tol,
                     const double *guess_hz, size_t nguess, double *hz, size_t cap, size_t *n, size_t *nzero,
                     tf_diag *d);

/* The axial preload of every link (tmm.h tf_tmm_set_preload: 3 per link,
 * N(s) = n0 + n1 s + n2 s^2, N, tension positive; NULL or all zero: none)
 * in the out-of-plane bending of the following runs, at crank speed rpm
 * (for the messages).  TF_ERR_BUCKLED when a link's compression is beyond
 * any certified segmentation; TF_ERR_NOMEM. */
tf_status tf_oop_set_preload(tf_oop *w, const double *npoly, double rpm, tf_diag *d);

/* With a preload set: TF_ERR_BUCKLED ("... buckles out of its plane ...",
 * naming the crank angle, the speed and the number of buckled modes) when
 * configuration c has negative out-of-plane eigenvalues (the certified
 * count at omega = 0); TF_OK otherwise.  tf_oop_run checks the same first. */
tf_status tf_oop_buckled(tf_oop *w, const tf_config *c, tf_diag *d);

/* The lowest crank speed (rpm) at which configuration c buckles out of
 * its plane under the preload n0 + Omega^2 n1 (tf_solver_preload_parts),
 * searched below rpm_cap (HUGE_VAL: no cap) as tf_solver_buckling_below
 * does in plane: *found = 0 when it does not buckle below the cap, nor
 * before the compression reaches TF_OOP_BUCKLE_EULER times a link's
 * out-of-plane Euler load pi^2 E Iy / L^2; else *rpm (0: buckled at rest),
 * by bisection on the certified count at omega = 0 to the relative
 * tolerance rtol in Omega^2.  Leaves that preload set on w. */
#define TF_OOP_BUCKLE_EULER 1e3
tf_status tf_oop_buckling_below(tf_oop *w, const tf_config *c, const double *n0, const double *n1, double rtol,
                                double rpm_cap, double *rpm, int *found, tf_diag *d);

/* The lower of the two planes' buckling speeds of configuration c.  On
 * entry *rpm and *found are the in-plane result (tf_solver_buckling_rpm or
 * _below of solver s; *found 0: none, or none below rpm_cap); the
 * out-of-plane search (tf_oop_buckling_below with the preload parts of s,
 * up to the in-plane speed when there is one, else rpm_cap) lowers them
 * where it buckles first, and then sets *from_oop to 1 (else 0).  n0, n1:
 * the caller's room for the preload parts (3 per link each). */
tf_status tf_oop_buckling_lower(tf_oop *w, tf_solver *s, const tf_config *c, double *n0, double *n1, double rtol,
                                double rpm_cap, double *rpm, int *found, int *from_oop, tf_diag *d);

/* Evaluations of the frequency function by the last tf_oop_run. */
size_t tf_oop_evals(const tf_oop *w);

/* The mode shape at hz, an out-of-plane natural frequency of
 * configuration c found by the last tf_oop_run (on c), sampled and scaled
 * as shape.h says (tf_shape_sample_oop: dz and twist; dx = dy = 0): the
 * transfer matrix mode (tmm.h tf_tmm_mode) at that root.  For a repeated
 * frequency one vector of its eigenspace.  The errors of tf_tmm_plan,
 * tf_tmm_mode and the sampling. */
tf_status tf_oop_shape(tf_oop *w, const tf_config *c, double hz, size_t npts, tf_shape_point *pts, tf_diag *d);

/* The energies (solver.h tf_energy, the out-of-plane slots) of the mode at
 * hz, found as tf_oop_shape's, into e (its link and joint arrays; freq_hz,
 * multiplicity: the count's jump over hz +- TF_OOP_MULT_REL relative).
 * With a preload set (tf_oop_set_preload, npoly not NULL) e->preload is 1
 * and each link's PRELOAD slot is the geometric strain energy of the
 * out-of-plane bending, int N(s) w'^2/2 (w' the slope of the deflected
 * axis; N held fixed), integrated as in plane (energy.h tf_energy_tmm);
 * else e->preload is 0.  TF_ERR_NOMEM; the errors of the mode. */
#define TF_OOP_MULT_REL 1e-8
tf_status tf_oop_energy(tf_oop *w, double hz, tf_energy *e, tf_diag *d);

/* The out-of-plane frequencies of c by the finite element cross-check
 * (fem.h tf_fem_solve_plane, nel elements per link): the nmodes lowest, or
 * with fmax_hz > 0 every one below it, into hz (room for cap: TF_ERR_USAGE
 * beyond); npoly (3 per link, or NULL) the preload as geometric stiffness
 * (TF_ERR_BUCKLED when K + K_g has negative eigenvalues).  *n the number,
 * *roundoff the solve's roundoff_rel.  The errors of tf_fem_solve_plane. */
tf_status tf_oop_fem(const tf_model *m, const tf_config *c, size_t nel, size_t nmodes, double fmax_hz,
                     const double *npoly, double *hz, size_t cap, size_t *n, double *roundoff, tf_diag *d);

/* The shape of out-of-plane mode `mode` (1-based) of c by the finite
 * element cross-check (nel elements per link, npoly as tf_oop_fem), sampled
 * and scaled as tf_oop_shape's (fem.h tf_fem_shape_oop): npts points per
 * link into pts, its frequency into *hz (Hz), the solve's roundoff_rel
 * into *roundoff.  TF_ERR_USAGE for mode 0; TF_ERR_BUCKLED as tf_oop_fem;
 * TF_ERR_NUMERIC when the model has fewer modes; the errors of
 * tf_fem_solve_plane and the sampling. */
tf_status tf_oop_fem_shape(const tf_model *m, const tf_config *c, size_t nel, size_t mode, const double *npoly,
                           size_t npts, tf_shape_point *pts, double *hz, double *roundoff, tf_diag *d);

/* The energies of the n lowest out-of-plane modes of c by the finite
 * element cross-check (nel elements per link, npoly as tf_oop_fem) into
 * e[0 .. *nout - 1] (their link and joint arrays: fem.h tf_fem_energy_oop;
 * freq_hz; multiplicity: the frequencies found within TF_OOP_MULT_REL
 * relative, no count to certify it; preload: npoly != NULL); *roundoff the
 * solve's roundoff_rel.  TF_ERR_BUCKLED as tf_oop_fem; the errors of
 * tf_fem_solve_plane and tf_fem_energy_oop. */
tf_status tf_oop_fem_energy(const tf_model *m, const tf_config *c, size_t nel, size_t n, const double *npoly,
                            tf_energy *e, size_t *nout, double *roundoff, tf_diag *d);

#endif
