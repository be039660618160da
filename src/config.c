/* tmfreq: configurations and their closure check (see config.h). */
#include "tmfreq/config.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "planar.h"

tf_config *tf_config_alloc(const tf_model *m)
{
    tf_config *c;
    size_t nj, nl;
    if (!m) return NULL;
    nj = m->njoint ? m->njoint : 1;
    nl = m->nlink ? m->nlink : 1;
    c = calloc(1, sizeof *c);
    if (!c) return NULL;
    c->njoint = m->njoint;
    c->nlink = m->nlink;
    c->x = calloc(nj, sizeof *c->x);
    c->y = calloc(nj, sizeof *c->y);
    c->phi = calloc(nl, sizeof *c->phi);
    c->len = calloc(nl, sizeof *c->len);
    if (!c->x || !c->y || !c->phi || !c->len) {
        tf_config_free(c);
        return NULL;
    }
    return c;
}

void tf_config_free(tf_config *c)
{
    if (!c) return;
    free(c->x);
    free(c->y);
    free(c->phi);
    free(c->len);
    free(c);
}

void tf_config_copy(tf_config *dst, const tf_config *src)
{
    size_t nj, nl;
    if (!dst || !src || dst == src) return;
    nj = dst->njoint < src->njoint ? dst->njoint : src->njoint;
    nl = dst->nlink < src->nlink ? dst->nlink : src->nlink;
    if (nj) {
        memcpy(dst->x, src->x, nj * sizeof *dst->x);
        memcpy(dst->y, src->y, nj * sizeof *dst->y);
    }
    if (nl) {
        memcpy(dst->phi, src->phi, nl * sizeof *dst->phi);
        memcpy(dst->len, src->len, nl * sizeof *dst->len);
    }
    dst->crank_deg = src->crank_deg;
}

void tf_config_reference(const tf_model *m, tf_config *c)
{
    size_t j, l;
    if (!m || !c) return;
    for (j = 0; j < m->njoint && j < c->njoint; ++j) {
        c->x[j] = m->joint[j].x;
        c->y[j] = m->joint[j].y;
    }
    for (l = 0; l < m->nlink && l < c->nlink; ++l) {
        const tf_joint *a = &m->joint[m->link[l].joint[0]], *b = &m->joint[m->link[l].joint[1]];
        c->phi[l] = (double)atan2l(tf_model_ext(b->y, b->ye) - tf_model_ext(a->y, a->ye),
                                   tf_model_ext(b->x, b->xe) - tf_model_ext(a->x, a->xe));
        c->len[l] = tf_model_link_length(m, l);
    }
    c->crank_deg = tf_reference_crank_deg(m);
}

/* ---- residual ------------------------------------------------------------ */

static void upd(double *res, double v)
{
    double t = fabs(v);
    if (!(t <= *res)) *res = t; /* NaN propagates */
}

/* The angle residuals of the fixed ends at joint j: at a ground joint each
 * end against its reference direction (the crank's end at the drive joint
 * excepted), at a pivot (whose welded group turns) and elsewhere each end
 * after the first against the first. */
static void joint_angles(const tf_model *m, const tf_config *c, int has_drive, size_t j, double *res)
{
    const tf_joint *jt = &m->joint[j];
    int first = 1;
    double fx = 0, fy = 0, rfx = 0, rfy = 0;
    size_t l, e;
    for (l = 0; l < m->nlink; ++l)
        for (e = 0; e < 2; ++e) {
            const tf_link *lk = &m->link[l];
            size_t jo = lk->joint[tf_other_end(e)];
            double dx, dy, rx, ry;
            if (lk->joint[e] != j || lk->end[e] != TF_END_FIXED) continue;
            dx = c->x[jo] - c->x[j];
            dy = c->y[jo] - c->y[j];
            rx = m->joint[jo].x - jt->x;
            ry = m->joint[jo].y - jt->y;
            if (jt->ground && !jt->pivot) { /* a pivot group turns: relative angles */
                if (tf_is_crank_drive_end(m, has_drive, l, e)) continue;
                upd(res, tf_angle_from(rx, ry, dx, dy));
            } else if (first) {
                first = 0;
                fx = dx;
                fy = dy;
                rfx = rx;
                rfy = ry;
            } else {
                /* (angle of d from f) - (reference angle of r from rf) */
                double ang = tf_angle_from(fx, fy, dx, dy) - tf_angle_from(rfx, rfy, rx, ry);
                upd(res, tf_wrap180(ang / TF_RAD_PER_DEG) * TF_RAD_PER_DEG);
            }
        }
}

double tf_config_residual(const tf_model *m, const tf_config *c)
{
    size_t j, l;
    double res = 0.0, Lmax = 0.0;
    int has_drive;
    if (!m || !c) return HUGE_VAL;
    has_drive = tf_drive_valid(m);
    for (l = 0; l < m->nlink; ++l) {
        double L = tf_model_link_length(m, l);
        if (L > Lmax) Lmax = L;
    }
    if (!(Lmax > 0)) Lmax = 1.0;
    for (l = 0; l < m->nlink; ++l) {
        size_t a = m->link[l].joint[0], b = m->link[l].joint[1];
        double L = tf_model_link_length(m, l);
        upd(&res, (hypot(c->x[b] - c->x[a], c->y[b] - c->y[a]) - L) / L);
    }
    for (j = 0; j < m->njoint; ++j) {
        const tf_joint *jt = &m->joint[j];
        if (jt->ground) upd(&res, hypot(c->x[j] - jt->x, c->y[j] - jt->y) / Lmax);
        if (jt->slider && !jt->ground) {
            double cg, sg;
            tf_cs_deg(jt->guide_deg, &cg, &sg);
            upd(&res, ((c->y[j] - jt->y) * cg - (c->x[j] - jt->x) * sg) / Lmax);
        }
        joint_angles(m, c, has_drive, j, &res);
    }
    if (has_drive) {
        size_t e = tf_drive_end(m);
        size_t jh = m->link[m->drive.link].joint[e], jo = m->link[m->drive.link].joint[tf_other_end(e)];
        double cc, ss;
        tf_cs_deg(c->crank_deg, &cc, &ss);
        upd(&res, tf_angle_from(cc, ss, c->x[jo] - c->x[jh], c->y[jo] - c->y[jh]));
    }
    return res;
}
