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

#endif
