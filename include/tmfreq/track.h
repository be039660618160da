/* tmfreq: modes followed by their shapes along a sweep (mode tracking).
 *
 * A sorted sweep ranks the frequencies at each angle, so where two modes
 * cross or veer a column changes physical meaning.  A tracker follows each
 * mode's identity instead: column k is the mode that was the k-th lowest
 * at the sweep's first angle, followed by the continuity of its shape.
 *
 * Rows come from a sweep run with nmodes = ntrack + TF_TRACK_EXTRA and
 * tf_sweep_opts.shape_points = TF_TRACK_POINTS (its rows carry the shapes,
 * sweep.h).  At every angle the tracker knows ntrack + TF_TRACK_EXTRA
 * candidates (the lowest frequencies and their shapes, shape.h) and the
 * reference shape of each column (its shape at the last angle).  Between
 * neighbouring angles it matches columns to candidates by the modal
 * assurance criterion (MAC, shape.h tf_shape_mac): the one-to-one
 * assignment of maximal total MAC (Hungarian method).
 *
 *  - Refinement: when a column's MAC in that assignment is below
 *    TF_TRACK_MAC_MIN, the step is halved (a new solve at the middle
 *    angle: the columns are followed to it, then on to the end), at most
 *    TF_TRACK_BISECT times (up to 2^TF_TRACK_BISECT sub-steps).
 *  - Repeated frequencies: where two candidates agree to within
 *    max(TF_TRACK_REPEAT, TF_TRACK_REPEAT_TOL x the root search's relative
 *    tolerance), the shapes there are arbitrary vectors of the eigenspace
 *    (or, for roots closer than the search resolves, mixtures of the two
 *    modes); the matching then uses the shapes of a solve beside that
 *    angle (TF_TRACK_BESIDE of the step towards the previous angle, or
 *    towards the next one at the first angle; 10 and 100 times that while
 *    they are still repeated there), where the frequencies have
 *    separated, and hands each column the value at the angle nearest to
 *    its own beside it.  Modes that stay repeated there too (a persistent
 *    degeneracy) keep their columns' reference shapes.
 *  - A lost mode: when even the finest sub-step leaves a column below
 *    TF_TRACK_MAC_MIN (its mode rose above the candidates, or changed
 *    faster than the finest sub-step), the column keeps the candidate the
 *    assignment gave it and follows that mode from there on.
 *
 * Events of a step (between the last angle and this one):
 *  - crossing: two columns j < k whose frequencies change order: f_j - f_k
 *    has the sign opposite to the one at the last angle where the two were
 *    apart by more than the repeated-frequency tolerance above (cross_from: that angle;
 *    a crossing exactly at a sampled angle is reported from the angle
 *    before it);
 *  - veer: two columns j, k, matched to candidates p, q, where the
 *    assignment is ambiguous, on the step or on any accepted sub-step:
 *    MAC(j,p) + MAC(k,q) - MAC(j,q) - MAC(k,p) < TF_TRACK_VEER_MARGIN (the
 *    swapped assignment is nearly as good); or where on the sweep's own
 *    step (before any refinement) the MAC of either is below
 *    TF_TRACK_MAC_MIN while their frequencies are within TF_TRACK_VEER_GAP
 *    relative of each other at one of the two angles (modes changing
 *    shape fast where their frequencies come close).
 *
 * Ownership: the model must outlive the tracker, which owns its solver,
 * positions and buffers.  Kernel: no stdio, never exits.
 */
#ifndef TMFREQ_TRACK_H
#define TMFREQ_TRACK_H

#include <stddef.h>

#include "tmfreq/model.h"
#include "tmfreq/solver.h"
#include "tmfreq/sweep.h"

#define TF_TRACK_MAX 100          /* columns at most                             */
#define TF_TRACK_EXTRA 2          /* candidates above the tracked columns        */
#define TF_TRACK_POINTS 11        /* shape points per link                       */
#define TF_TRACK_MAC_MIN 0.8      /* below it a step is refined                  */
#define TF_TRACK_BISECT 4         /* halvings of a step at most                  */
#define TF_TRACK_REPEAT 1e-6      /* relative: frequencies taken as repeated,    */
#define TF_TRACK_REPEAT_TOL 100   /* or this many root tolerances if more        */
#define TF_TRACK_BESIDE 1e-3      /* fraction of the step to the solve beside    */
#define TF_TRACK_VEER_MARGIN 0.5  /* of the total MAC: an ambiguous pair         */
#define TF_TRACK_VEER_GAP 0.1     /* relative: frequencies approaching           */

/* What the step to one row showed (columns 0-based). */
typedef struct {
    size_t ncross;          /* pairs of columns that crossed                     */
    size_t cross[2];        /* the first of them                                 */
    double cross_from;      /* the angle of its last strict order before, deg    */
    size_t nveer;           /* pairs of columns that veered                      */
    size_t veer[2];         /* the first of them                                 */
    size_t nlost;           /* columns below TF_TRACK_MAC_MIN after refinement   */
    size_t lost;            /* the first of them                                 */
    double lost_mac;        /* its MAC                                           */
    size_t nsolve;          /* extra solves (refinement and beside)              */
    double mac_min;         /* the smallest MAC of a column over the sub-steps    */
} tf_track_event;

typedef struct tf_track tf_track;

/* A tracker of 1 <= ntrack <= TF_TRACK_MAX columns for model m; so: the sweep's solver
 * options (nmodes = ntrack + TF_TRACK_EXTRA, no fmax), rpm its speed.
 * TF_ERR_USAGE for other options; TF_ERR_NOMEM; the errors of
 * tf_solver_alloc, tf_solver_set_speed and tf_kin_alloc. */
tf_status tf_track_alloc(const tf_model *m, const tf_solver_opts *so, double rpm, size_t ntrack,
                         tf_track **out, tf_diag *d);
void tf_track_free(tf_track *t); /* NULL: nothing */

/* Both planes (docs/out-of-plane.md): planes TF_SWEEP_IN | TF_SWEEP_OUT
 * (sweep.h), those of the sweep whose rows follow (with TF_SWEEP_OUT they
 * carry the out flags, and the shapes of both planes: shape.h).  The
 * candidates are the lowest of the planes selected, merged; the MAC of an
 * in-plane and an out-of-plane shape is 0, so the assignment never hands
 * a column to the other plane's mode, also where the two cross exactly;
 * a frequency is taken as repeated only with one of its own plane (one
 * of the other plane leaves its shape its own).  With a preload (the
 * speed of tf_track_alloc or tf_track_reset, gravity, loads) the
 * out-of-plane solves carry it as a sweep's do (sweep.h): the axial
 * forces of each configuration's in-plane static solution.  TF_ERR_USAGE
 * for other planes; TF_ERR_NOMEM; the errors of tf_oop_alloc. */
tf_status tf_track_set_planes(tf_track *t, unsigned planes, tf_diag *d);

/* Start again (the next row is a first row) at crank speed rpm (the
 * speed of the sweep that follows; tf_solver_set_speed's errors). */
tf_status tf_track_reset(tf_track *t, double rpm, tf_diag *d);

/* The next row of the sweep (in order; its n candidates and shapes):
 * out_hz (ntrack) the tracked frequencies in column order, *ev what the
 * step from the last row showed (zeros at the first row).  The errors of
 * the refinement solves (TF_ERR_NUMERIC for fewer candidates than
 * ntrack + TF_TRACK_EXTRA). */
tf_status tf_track_row(tf_track *t, const tf_sweep_row *r, double *out_hz, tf_track_event *ev, tf_diag *d);

#endif
