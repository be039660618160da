/* tmfreq: mode shapes sampled along the links.
 *
 * A mode shape is reported as points along every link: arc length s from
 * the link's first joint (end A), position (x, y) in the configuration, and
 * the modal displacement (dx, dy) in global axes, scaled so that the largest
 * displacement magnitude over all points is 1, with its sign fixed so that
 * the displacement component of largest magnitude is positive.  The same
 * normalisation for both methods makes TMM and FEM shapes comparable.
 *
 * An out-of-plane mode (docs/out-of-plane.md) has instead the displacement
 * dz along global z = x cross y and the twist (rad, about the link's axis
 * from end A to end B, right-handed), dx = dy = 0; an in-plane mode has
 * dz = twist = 0.  One factor scales the whole mode: the largest |dz| is
 * 1 (its sign positive) and the twist is in rad under the same factor, so
 * that twist and displacement keep their physical ratio (rad per metre of
 * the largest displacement).  A mode with no displacement to speak of (a
 * pure torsion mode: every |dz| at most TF_SHAPE_TWIST_ONLY times the
 * largest |twist| times the longest link) is scaled instead so that its
 * largest |twist| is 1 rad, positive; its dz then carry the same factor.
 * Kernel: no stdio.
 */
#ifndef TMFREQ_SHAPE_H
#define TMFREQ_SHAPE_H

#include <stddef.h>

#include "tmfreq/config.h"
#include "tmfreq/model.h"

typedef struct {
    size_t link;
    double s;       /* arc length from end A, m          */
    double x, y;    /* position, m                       */
    double dx, dy;  /* normalised modal displacement     */
    double dz;      /* out of plane: displacement along z */
    double twist;   /* out of plane: twist, rad           */
} tf_shape_point;

#define TF_SHAPE_TWIST_ONLY 1e-8

/* Displacement of the mode at arc length s (m) of link, any common scale. */
typedef tf_status (*tf_disp_fn)(void *ctx, size_t link, double s, double *dx, double *dy);

/* Sample npts >= 2 equally spaced points (ends included) on every link into
 * pts (room for nlink*npts) and normalise.  TF_ERR_NUMERIC if the shape is
 * zero or not finite. */
tf_status tf_shape_sample(const tf_model *m, const tf_config *c, size_t npts, tf_disp_fn fn,
                          void *ctx, tf_shape_point *pts);

/* Out-of-plane displacement dz (m) and twist (rad) of the mode at arc
 * length s (m) of link, any common scale. */
typedef tf_status (*tf_oop_disp_fn)(void *ctx, size_t link, double s, double *dz, double *twist);

/* tf_shape_sample for an out-of-plane mode (dx = dy = 0; scaled as said
 * above).  TF_ERR_NUMERIC if the shape is zero or not finite. */
tf_status tf_shape_sample_oop(const tf_model *m, const tf_config *c, size_t npts, tf_oop_disp_fn fn, void *ctx,
                              tf_shape_point *pts);

/* Modal assurance criterion of two sampled shapes (same points):
 * (a.b)^2 / ((a.a)(b.b)) over all (dx, dy, dz, L twist), L the largest
 * arc length among the points (the longest link); 1 = same shape, 0 for
 * an in-plane and an out-of-plane shape. */
double tf_shape_mac(const tf_shape_point *a, const tf_shape_point *b, size_t n);

#endif
