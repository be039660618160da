/* tmfreq (internal): the model as the numerical methods see it.
 *
 * One map of the joint unknowns, built once by tf_model_finalize and shared
 * by the transfer matrix engine, the finite element cross-check and the
 * rigid-motion (zero-mode) count, and the one rule that turns a link's
 * material and section into beam properties.
 *
 * Joint unknowns, in this order:
 *   1. translations, joint by joint (joint index order): two global
 *      translations (ux, uy), m, per active non-ground joint; one
 *      displacement q along the guide, m, for a slider, with
 *      (ux, uy) = q (cos g, sin g), g the guide angle;
 *   2. one rotation, rad CCW, per rotation entry of the model (model.h:
 *      welded group, pinned end, drive-spring end), in m->topo->rot order.
 * Ground translations and clamped ends (end_rot == TF_NONE) are not
 * unknowns.  A method adds its own unknowns after these (TMM segment
 * boundaries, FEM interior nodes).  The out-of-plane problem has a map of
 * the same layout (tf_dofmap_build_oop).
 */
#ifndef TMFREQ_DOFMAP_H
#define TMFREQ_DOFMAP_H

#include <stddef.h>

#include "beam.h"
#include "tmfreq/model.h"
#include "topo.h"

struct tf_dofmap {
    size_t njoint;
    size_t ntrans;        /* translation unknowns                               */
    size_t nrot;          /* rotation unknowns (= m->topo->nrot)                      */
    size_t n;             /* ntrans + nrot                                      */
    size_t *tfirst;       /* njoint: first translation unknown of the joint,
                             TF_NONE when it does not translate (ground, on no link) */
    unsigned char *tcount;/* njoint: 0, 1 (slider) or 2                         */
    double *dir;          /* 2 njoint: the slider's guide (cos g, sin g); (1, 0)
                             for the others                                     */
    double *kt;           /* 2 njoint: support spring stiffness on the joint's
                             translation unknowns, N/m (a slider: kx cos^2 g +
                             ky sin^2 g on q; 0 without a spring)               */
    /* The out-of-plane problem (tf_dofmap_build_oop; plane = 1) on the same
     * layout: the "translation" unknowns are the joint's rotation pair
     * (rx, ry) about global x and y, rad (two per active joint that is not
     * ground or a slider: welded out of plane; ground and slider joints
     * hold them), and the "rotation" unknowns are one transverse
     * displacement w, m (along global z = x cross y), per such joint, in
     * joint order: erot maps each link end to its w (2 nlink, TF_NONE where
     * held), srot describes each w (joint, nends; inertia: the joint's
     * lumped mass, kg; kt = 0).  In plane: plane = 0, erot and srot NULL
     * (the model's m->topo->end_rot and rot). */
    int plane;
    size_t *erot;
    tf_rot *srot;
    /* Out of plane with `tilt` (tf_dofmap_build_oop): a tilted joint's
     * link ends are in rotation groups (each pin end and the drive end on
     * its own, the other fixed ends together), each with its own pair,
     * tied to the joint's pair (a free joint, whose w they share) by
     * couplings: pair unknowns cpl[2 i], cpl[2 i + 1] through the spring
     * cpk[i], N*m/rad (ncoup of them), or at a ground or slider joint to
     * the frame by ktu[t] on unknown t (ntrans; 0 elsewhere).  epair
     * (2 nlink) is each end's first pair unknown, TF_NONE where held;
     * tfirst[j] the joint's first (tcount unused).  In plane all NULL. */
    size_t *epair;
    double *ktu;
    size_t *cpl;
    double *cpk;
    size_t ncoup;
};

/* Build the map of a model whose topology is derived (end_rot, rot, active
 * set).  On success *out is a new map (tf_dofmap_free).  TF_ERR_NOMEM. */
tf_status tf_dofmap_build(const tf_model *m, tf_dofmap **out);
void tf_dofmap_free(tf_dofmap *map); /* NULL is harmless */

/* The map of the out-of-plane problem of a finalized model (see plane
 * and epair above; a tilt at a free joint with a single rotation group has
 * no effect).  On success
 * *out is a new map (tf_dofmap_free).  TF_ERR_NOMEM. */
tf_status tf_dofmap_build_oop(const tf_model *m, tf_dofmap **out);

/* The unknowns of link l's end e (0 = A, 1 = B): idx[0], idx[1] its
 * translation unknowns (TF_NONE where absent), idx[2] its rotation unknown
 * (TF_NONE: clamped), and C, 2x2 row-major, with (ux, uy)^T = C (q[idx0],
 * q[idx1])^T (zero columns where the index is TF_NONE). */
void tf_dofmap_end(const tf_dofmap *map, const tf_model *m, size_t l, int e, size_t idx[3],
                   double C[4]);

/* 1 when joint j (of a finalized model, in plane) only continues a straight
 * beam: exactly two link ends, both `fixed` (its welded group of two ends,
 * no rotary inertia, no torsional spring), two translation unknowns, no
 * mass, no support spring, not ground; the two links have the same beam
 * properties (tf_model_beam) and lie on one straight line through j (their
 * reference directions within 1e-12).  Such a joint imposes nothing on the
 * beam: the links through it are one uniform member, which the transfer
 * matrix engine assembles as one (tmm.c, runs). */
int tf_dofmap_run_joint(const tf_model *m, size_t j);

/* 1 when joint j is a run joint (tf_dofmap_run_joint) out of the plane
 * too: no tilt at j, and the two links' out-of-plane beams
 * (tf_model_beam_oop: bending, torsion and their inertias) the same. */
int tf_dofmap_run_joint_oop(const tf_model *m, size_t j);

/* Index of rotation entry r among the joint unknowns. */
static inline size_t tf_dofmap_rot(const tf_dofmap *map, size_t r) { return map->ntrans + r; }

/* Out-of-plane beam properties of link l in SI units, in the layout of
 * beam.h with the torsion in the axial place: bending EI = E Iy, mu =
 * rho A, and when the material gives G the Timoshenko terms k G A and
 * rho Iy (as tf_model_beam); torsion with stiffness G J (G: the material's,
 * else E / 2.6) and inertia rho Ip per length, carried as EA = G J mu /
 * (rho Ip), so that tf_beam_field's axial wave number is that of torsion,
 * omega sqrt(rho Ip / (G J)): its axial impedance times *tscale = rho Ip /
 * mu is the torsional one (N*m/rad on the twist).  Needs the section's
 * out-of-plane data (has_oop). */
tf_beam tf_model_beam_oop(const tf_model *m, size_t l, double *tscale);

/* Beam properties of link l in SI units (beam.h): EA, EI, rho A; and, when
 * its material gives a shear modulus G, the Timoshenko terms k G A (k from
 * the section, else TF_SHEAR_K_DEFAULT) and rho I; 0 and 0 otherwise
 * (Euler-Bernoulli). */
tf_beam tf_model_beam(const tf_model *m, size_t l);

#endif
