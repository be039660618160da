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

#endif
