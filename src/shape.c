/* tmfreq: mode shapes sampled along the links (see shape.h). */
#include "tmfreq/shape.h"

#include <math.h>

tf_status tf_shape_sample(const tf_model *m, const tf_config *c, size_t npts, tf_disp_fn fn,
                          void *ctx, tf_shape_point *pts)
{
    if (!m || !c || !fn || !pts || npts < 2) return TF_ERR_INTERNAL;
    size_t k = 0;
    double big = 0, bigc = 0;
    for (size_t l = 0; l < m->nlink; l++) {
        size_t ja = m->link[l].joint[0];
        double L = c->len[l], cs = cos(c->phi[l]), sn = sin(c->phi[l]);
        for (size_t i = 0; i < npts; i++, k++) {
            double s = L * (double)i / (double)(npts - 1);
            tf_shape_point *p = &pts[k];
            p->link = l;
            p->s = s;
            p->x = c->x[ja] + s * cs;
            p->y = c->y[ja] + s * sn;
            tf_status st = fn(ctx, l, s, &p->dx, &p->dy);
            if (st != TF_OK) return st;
            if (!isfinite(p->dx) || !isfinite(p->dy)) return TF_ERR_NUMERIC;
            double mag = hypot(p->dx, p->dy);
            if (mag > big) big = mag;
            if (fabs(p->dx) > fabs(bigc)) bigc = p->dx;
            if (fabs(p->dy) > fabs(bigc)) bigc = p->dy;
        }
    }
    if (!(big > 0)) return TF_ERR_NUMERIC;
    double scale = (bigc < 0 ? -1.0 : 1.0) / big;
    for (size_t i = 0; i < k; i++) {
        pts[i].dx *= scale;
        pts[i].dy *= scale;
    }
    return TF_OK;
}

double tf_shape_mac(const tf_shape_point *a, const tf_shape_point *b, size_t n)
{
    double ab = 0, aa = 0, bb = 0;
    for (size_t i = 0; i < n; i++) {
        ab += a[i].dx * b[i].dx + a[i].dy * b[i].dy;
        aa += a[i].dx * a[i].dx + a[i].dy * a[i].dy;
        bb += b[i].dx * b[i].dx + b[i].dy * b[i].dy;
    }
    return aa > 0 && bb > 0 ? ab * ab / (aa * bb) : 0.0;
}
