/* tmfreq: critical crank speeds (see critical.h). */
#include "tmfreq/critical.h"

size_t tf_critical_bands(size_t nmodes, const double *fmin_hz, const double *fmax_hz,
                         size_t nharm, double rpm_from, double rpm_to, tf_band *out)
{
    size_t n = 0;
    for (size_t i = 0; i < nmodes; i++) {
        for (size_t k = 1; k <= nharm; k++) {
            double lo = 60.0 * fmin_hz[i] / (double)k; /* rev/min */
            double hi = 60.0 * fmax_hz[i] / (double)k;
            if (hi < rpm_from || lo > rpm_to) continue;
            if (lo < rpm_from) lo = rpm_from;
            if (hi > rpm_to) hi = rpm_to;
            out[n].mode = i + 1;
            out[n].harmonic = k;
            out[n].rpm_low = lo;
            out[n].rpm_high = hi;
            n++;
        }
    }
    return n;
}
