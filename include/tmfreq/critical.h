/* tmfreq: critical crank speeds over the cycle (Campbell bands).
 *
 * A linkage's natural frequencies vary with the crank angle.  Under the
 * frozen-configuration model, harmonic k of the crank speed n (rev/min),
 * i.e. k*n/60 Hz, can excite mode i wherever it equals f_i(theta) for some
 * crank angle theta of the cycle: n in [60*min f_i / k, 60*max f_i / k].
 * Mode i is the i-th lowest non-zero frequency at each angle (modes ordered
 * by rank, as in a sorted sweep), and the extremes are taken over the
 * angles of the sweep (the caller samples the cycle).  Kernel: no stdio.
 */
#ifndef TMFREQ_CRITICAL_H
#define TMFREQ_CRITICAL_H

#include <stddef.h>

typedef struct {
    size_t mode;        /* 1-based                                     */
    size_t harmonic;    /* 1-based                                     */
    double rpm_low, rpm_high;
} tf_band;

/* fmin_hz, fmax_hz: nmodes extremes over the cycle.  Writes every
 * (mode, harmonic) band that meets [rpm_from, rpm_to], clipped to it, mode
 * by mode, harmonics ascending, into out (room for nmodes*nharm); returns
 * how many. */
size_t tf_critical_bands(size_t nmodes, const double *fmin_hz, const double *fmax_hz,
                         size_t nharm, double rpm_from, double rpm_to, tf_band *out);

/* ---- self-consistent bands with the running-speed preload -------------------
 *
 * At crank speed n the linkage carries the inertia preload of that speed
 * (solver.h, docs/speed.md), so its frequencies f_i(theta, n) depend on n.
 * The band of mode i and harmonic k is the set of n in [rpm_from, rpm_to]
 * where k n / 60 lies between min and max over the cycle of f_i(theta, n):
 * where both edge functions n - 60 min f_i / k and 60 max f_i / k - n are
 * >= 0.  The extremes over the cycle are refined between the sampled
 * angles (Brent's minimiser on the crank angle, to 1e-5 deg), the edge
 * functions are sampled at 25 speeds across the range and each sign change
 * is solved by Brent's method to 1e-10 relative; a band may split into
 * several intervals (each a row; two roots of one edge function between
 * neighbouring samples would be missed).  At the 25 speeds only the signs
 * matter: transfer matrix solvers take them from the Wittrick-Williams
 * counts at the harmonic lines k n / 60 over the sampled angles
 * (tf_solver_count), and solve and refine a mode's frequencies only where
 * one of its samples lies within 5 % of a line (a refined extreme moves
 * less than that from its sample: the bound the choice of the extremes to
 * refine assumes) or where a sign change starts.  No band goes beyond the
 * lowest buckling speed over the cycle (tf_campbell_buckling).  frozen:
 * the frozen model (no inertia preload; gravity and loads still act), the
 * extremes refined the same way.
 * track: mode i is the mode that was the i-th lowest at the first sampled
 * angle (at each speed: the ranking there may change with the speed),
 * followed over the cycle by its shape (track.h; the sweep sw then runs
 * nmodes + TF_TRACK_EXTRA modes with TF_TRACK_POINTS shape points, and
 * solver.nmodes is the number of tracked modes); its extremes are those
 * of the sampled angles (not refined between them), and each evaluation of
 * an edge function is a tracked sweep of the cycle (no counts: they
 * cannot say which tracked mode is where).  Kernel: no stdio. */
#include "tmfreq/sweep.h"
#include "tmfreq/track.h"

/* With track: what the step to each row of the first tracked sweep showed
 * (track.h), the angles of the step. */
typedef void (*tf_campbell_track_fn)(void *ctx, const tf_track_event *ev, double from_deg, double to_deg);

typedef struct {
    tf_solver_opts solver;  /* the method, modes, tolerance (TMM for buckling) */
    size_t nharm;           /* harmonics 1..nharm                              */
    double rpm_from, rpm_to;/* the speed range, rev/min, 0 <= from < to        */
    int frozen;             /* 1: the frozen model's bands                     */
    tf_sweep_row_fn row;    /* optional: each sampled row, as the sweep runs   */
    void *row_ctx;          /* also the context of track_note                  */
    int track;              /* 1: mode i is the i-th tracked mode (below)      */
    tf_campbell_track_fn track_note; /* optional, with track                   */
    unsigned planes;        /* TF_SWEEP_IN | TF_SWEEP_OUT (sweep.h; 0: in plane),
                               those of the sweep: mode i of the lowest of the
                               planes selected, merged (with TF_SWEEP_OUT the
                               refinements solve both planes, no counts)      */
} tf_campbell_opts;

typedef struct tf_campbell tf_campbell;

/* Workspace over the angles of sweep sw (set and checked by the caller;
 * kept by pointer, its speed set by the workspace).  TF_ERR_USAGE for a bad
 * range, TF_ERR_NOMEM, the errors of tf_kin_alloc / tf_solver_alloc. */
tf_status tf_campbell_alloc(const tf_model *m, const tf_campbell_opts *o, tf_sweep *sw, tf_campbell **out,
                            tf_diag *d);
void tf_campbell_free(tf_campbell *c);

/* Per sampled angle its buckling speed (row, optional: found = 0 when it
 * does not buckle below twice rpm_to, the only speeds the bands need, or
 * below the lowest one of the angles before it), then the lowest over the
 * cycle, refined between the sampled angles: *found, *rpm, *angle_deg
 * (transfer matrix solvers).  *found = 0 when no sampled angle buckles
 * below twice rpm_to; a lowest speed below that is the one of the search
 * without the cap (the sampled minimum's neighbours are solved in full for
 * the refinement). */
typedef tf_status (*tf_campbell_row_fn)(void *ctx, size_t index, double angle_deg, int found, double rpm,
                                        tf_diag *d);
tf_status tf_campbell_buckling(tf_campbell *c, tf_campbell_row_fn row, void *ctx, int *found, double *rpm,
                               double *angle_deg, tf_diag *d);

/* The bands below rpm_limit (the buckling speed; HUGE_VAL: none), mode by
 * mode, harmonics ascending, intervals ascending: *bands is a new array of
 * *nband entries the caller frees with free(). */
tf_status tf_campbell_bands(tf_campbell *c, double rpm_limit, tf_band **bands, size_t *nband, tf_diag *d);

#endif
