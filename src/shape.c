/* tmfreq: mode shapes sampled along the links (see shape.h). */
#include "tmfreq/shape.h"

#include <math.h>

/* Point k of link l, i of npts, its position and arc length. */
static void place_point(const tf_model *m, const tf_config *c, size_t l, size_t i, size_t npts, tf_shape_point *p)
{
    size_t ja = m->link[l].joint[0];
    double L = c->len[l], cs = cos(c->phi[l]), sn = sin(c->phi[l]);
    double s = L * (double)i / (double)(npts - 1);
    p->link = l;
    p->s = s;
    p->x = c->x[ja] + s * cs;
    p->y = c->y[ja] + s * sn;
    p->dz = p->twist = 0;
}

tf_status tf_shape_sample(const tf_model *m, const tf_config *c, size_t npts, tf_disp_fn fn,
                          void *ctx, tf_shape_point *pts)
{
    if (!m || !c || !fn || !pts || npts < 2) return TF_ERR_INTERNAL;
    size_t k = 0;
    double big = 0, bigc = 0;
    for (size_t l = 0; l < m->nlink; l++) {
        for (size_t i = 0; i < npts; i++, k++) {
            tf_shape_point *p = &pts[k];
            place_point(m, c, l, i, npts, p);
            tf_status st = fn(ctx, l, p->s, &p->dx, &p->dy);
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

tf_status tf_shape_sample_oop(const tf_model *m, const tf_config *c, size_t npts, tf_oop_disp_fn fn, void *ctx,
                              tf_shape_point *pts)
{
    if (!m || !c || !fn || !pts || npts < 2) return TF_ERR_INTERNAL;
    size_t k = 0;
    double bigz = 0, bigt = 0, lmax = 0;
    for (size_t l = 0; l < m->nlink; l++) {
        if (c->len[l] > lmax) lmax = c->len[l];
        for (size_t i = 0; i < npts; i++, k++) {
            tf_shape_point *p = &pts[k];
            place_point(m, c, l, i, npts, p);
            p->dx = p->dy = 0;
            tf_status st = fn(ctx, l, p->s, &p->dz, &p->twist);
            if (st != TF_OK) return st;
            if (!isfinite(p->dz) || !isfinite(p->twist)) return TF_ERR_NUMERIC;
            if (fabs(p->dz) > fabs(bigz)) bigz = p->dz;
            if (fabs(p->twist) > fabs(bigt)) bigt = p->twist;
        }
    }
    double big = fabs(bigz) > TF_SHAPE_TWIST_ONLY * fabs(bigt) * lmax ? bigz : bigt;
    if (!(fabs(big) > 0)) return TF_ERR_NUMERIC;
    double scale = 1.0 / big;
    for (size_t i = 0; i < k; i++) {
        pts[i].dz *= scale;
        pts[i].twist *= scale;
    }
    return TF_OK;
}

double tf_shape_mac(const tf_shape_point *a, const tf_shape_point *b, size_t n)
{
    double ab = 0, aa = 0, bb = 0, L = 0;
    double z[3] = { 0, 0, 0 }, t[3] = { 0, 0, 0 }; /* ab, aa, bb out of plane: dz and twist */
    for (size_t i = 0; i < n; i++) {
        ab += a[i].dx * b[i].dx + a[i].dy * b[i].dy;
        aa += a[i].dx * a[i].dx + a[i].dy * a[i].dy;
        bb += b[i].dx * b[i].dx + b[i].dy * b[i].dy;
        z[0] += a[i].dz * b[i].dz;
        z[1] += a[i].dz * a[i].dz;
        z[2] += b[i].dz * b[i].dz;
        t[0] += a[i].twist * b[i].twist;
        t[1] += a[i].twist * a[i].twist;
        t[2] += b[i].twist * b[i].twist;
        if (a[i].s > L) L = a[i].s;
    }
    double L2 = L * L; /* in plane the added terms are exact zeros */
    ab += z[0] + L2 * t[0];
    aa += z[1] + L2 * t[1];
    bb += z[2] + L2 * t[2];
    return aa > 0 && bb > 0 ? ab * ab / (aa * bb) : 0.0;
}
