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
tf_status tf_oop_run(tf_oop *w, const tf_config *c, size_t nmodes, double fmax_hz, double tol,
                     const double *guess_hz, size_t nguess, double *hz, size_t cap, size_t *n, size_t *nzero,
                     tf_diag *d);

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
 * multiplicity: the count's jump over hz +- TF_OOP_MULT_REL relative;
 * preload 0).  TF_ERR_NOMEM; the errors of the mode. */
#define TF_OOP_MULT_REL 1e-8
tf_status tf_oop_energy(tf_oop *w, double hz, tf_energy *e, tf_diag *d);

#endif
