/* tmfreq: energies of a transfer matrix mode (energy.h). */
#include "energy.h"

#include <string.h>

#include "dofmap.h"
#include "topo.h"

/* Gauss-Legendre nodes (on [-1, 1], positive half) and weights, 8 points. */
static const double gl_x[4] = { 0.18343464249564980493947614236018398, 0.52553240991632898581773904918924635,
                                0.79666647741362673959155393647583044, 0.96028985649753623168356086856947299 };
static const double gl_w[4] = { 0.36268378337836198296515044927719561, 0.31370664587788728733796220198660131,
                                0.22238103445337447054435599442624088, 0.10122853629037625915253135430996219 };

/* Energy densities (per m) at one section of link b with state st (beam.h)
 * and preload n0 there, added times wt into acc (TF_ENERGY_NLINK).  tor:
 * NULL in plane; out of plane (G J, rho Ip) and st the state of
 * tf_tmm_mode_state there (twist and torque in the axial place). */
static void section_add(const tf_beam *b, const double *tor, double om2, double n0, const double st[6], double wt,
                        double *acc)
{
    double u = st[0], w = st[1], psi = st[2], N = st[3], T = st[4], M = st[5];
    double q = T, slope = psi; /* shear force and the slope w' of the deflected axis */
    if (b->kGA > 0) {
        q = b->kGA * (T - n0 * psi) / (b->kGA + n0);
        slope = psi + q / b->kGA;
    }
    acc[TF_ENERGY_EI] += wt * M * M / (2 * b->EI);
    acc[TF_ENERGY_EA] += wt * N * N / (2 * (tor ? tor[0] : b->EA));
    if (b->kGA > 0) acc[TF_ENERGY_KGA] += wt * q * q / (2 * b->kGA);
    acc[TF_ENERGY_PRELOAD] += wt * n0 * slope * slope / 2;
    if (tor) {
        acc[TF_ENERGY_RHOA] += wt * om2 * b->mu * w * w / 2;
        acc[TF_ENERGY_RHOIP] += wt * om2 * tor[1] * u * u / 2;
    } else {
        acc[TF_ENERGY_RHOA] += wt * om2 * b->mu * (u * u + w * w) / 2;
    }
    acc[TF_ENERGY_RHOI] += wt * om2 * b->rhoI * psi * psi / 2;
}

/* Link l's energies into acc (TF_ENERGY_NLINK), composite Gauss-Legendre on
 * TF_ENERGY_SUB sub-intervals of every TMM segment. */
static tf_status link_energy(const tf_model *m, const tf_tmm *w, size_t l, double om2, const double *npoly,
                             double *acc)
{
    int oop = tf_tmm_map(w)->plane;
    double ts = 1, tor[2];
    tf_beam b = oop ? tf_model_beam_oop(m, l, &ts) : tf_model_beam(m, l);
    tor[0] = b.EA * ts; /* G J, rho Ip (dofmap.h) */
    tor[1] = b.mu * ts;
    double L = tf_model_link_length(m, l);
    size_t nsub = tf_tmm_mode_segments(w, l) * TF_ENERGY_SUB;
    double h = L / (double)nsub;
    const double *n = npoly ? npoly + 3 * l : NULL;
    for (size_t i = 0; i < nsub; i++) {
        double mid = ((double)i + 0.5) * h;
        for (int k = 0; k < TF_ENERGY_GAUSS; k++) {
            double x = k < 4 ? -gl_x[3 - k] : gl_x[k - 4], wt = (k < 4 ? gl_w[3 - k] : gl_w[k - 4]) * h / 2;
            double s = mid + x * h / 2, st[6];
            tf_status r = tf_tmm_mode_state(w, l, s, st);
            if (r != TF_OK) return r;
            section_add(&b, oop ? tor : NULL, om2, n ? n[0] + s * (n[1] + s * n[2]) : 0.0, st, wt, acc);
        }
    }
    return TF_OK;
}

void tf_energy_points(const tf_model *m, double omega, const double *q, tf_energy *e)
{
    double om2 = omega * omega;
    memset(e->joint, 0, m->njoint * TF_ENERGY_NJOINT * sizeof *e->joint);
    e->drive = 0;
    const tf_dofmap *map = m->topo->dofs;
    for (size_t j = 0; j < m->njoint; j++) {
        const tf_joint *jt = &m->joint[j];
        double *acc = e->joint + TF_ENERGY_NJOINT * j;
        size_t t = map->tfirst[j];
        if (t == TF_NONE) continue;
        double ux, uy;
        if (map->tcount[j] == 1) {
            ux = q[t] * map->dir[2 * j];
            uy = q[t] * map->dir[2 * j + 1];
        } else {
            ux = q[t];
            uy = q[t + 1];
        }
        acc[TF_ENERGY_MASS] += om2 * jt->mass * (ux * ux + uy * uy) / 2;
        if (jt->has_spring) {
            acc[TF_ENERGY_KX] += jt->kx * ux * ux / 2;
            acc[TF_ENERGY_KY] += jt->ky * uy * uy / 2;
        }
    }
    for (size_t r = 0; r < m->topo->nrot; r++) {
        const tf_rot *ro = &m->topo->rot[r];
        double th = q[tf_dofmap_rot(map, r)], *acc = e->joint + TF_ENERGY_NJOINT * ro->joint;
        acc[TF_ENERGY_INERTIA] += om2 * ro->inertia * th * th / 2;
        if (ro->kind == TF_ROT_DRIVE) e->drive += ro->kt * th * th / 2;
        else acc[TF_ENERGY_KT] += ro->kt * th * th / 2;
    }
}

/* The joint j whose rotation-pair unknowns hold unknown t of the
 * out-of-plane map (each joint's pairs follow its tfirst), and the axis
 * (0: x, 1: y) of t. */
static size_t pair_joint(const tf_dofmap *map, size_t t, int *axis)
{
    size_t best = 0;
    for (size_t j = 0; j < map->njoint; j++)
        if (map->tfirst[j] != TF_NONE && map->tfirst[j] <= t) best = j;
    *axis = (int)((t - map->tfirst[best]) % 2);
    return best;
}

void tf_energy_points_oop(const tf_model *m, const tf_dofmap *map, double omega, const double *q, tf_energy *e)
{
    double om2 = omega * omega;
    memset(e->joint, 0, m->njoint * TF_ENERGY_NJOINT * sizeof *e->joint);
    e->drive = 0;
    for (size_t r = 0; r < map->nrot; r++) {
        double wz = q[tf_dofmap_rot(map, r)];
        e->joint[TF_ENERGY_NJOINT * map->srot[r].joint + TF_ENERGY_MASS] += om2 * map->srot[r].inertia * wz * wz / 2;
    }
    int ax;
    for (size_t t = 0; t < map->ntrans; t++) {
        if (map->ktu[t] == 0) continue;
        size_t j = pair_joint(map, t, &ax);
        e->joint[TF_ENERGY_NJOINT * j + TF_ENERGY_TILT + ax] += map->ktu[t] * q[t] * q[t] / 2;
    }
    for (size_t i = 0; i < map->ncoup; i++) {
        double dr = q[map->cpl[2 * i]] - q[map->cpl[2 * i + 1]];
        size_t j = pair_joint(map, map->cpl[2 * i + 1], &ax);
        e->joint[TF_ENERGY_NJOINT * j + TF_ENERGY_TILT + ax] += map->cpk[i] * dr * dr / 2;
    }
}

tf_status tf_energy_tmm(const tf_model *m, const tf_tmm *w, double omega, const double *npoly, double *q,
                        tf_energy *e)
{
    double om2 = omega * omega;
    memset(e->link, 0, m->nlink * TF_ENERGY_NLINK * sizeof *e->link);
    for (size_t l = 0; l < m->nlink; l++) {
        tf_status r = link_energy(m, w, l, om2, npoly, e->link + TF_ENERGY_NLINK * l);
        if (r != TF_OK) return r;
    }
    tf_status r = tf_tmm_mode_joints(w, q);
    if (r != TF_OK) return r;
    if (tf_tmm_map(w)->plane) tf_energy_points_oop(m, tf_tmm_map(w), omega, q, e);
    else tf_energy_points(m, omega, q, e);
    tf_energy_totals(m, e);
    return TF_OK;
}

void tf_energy_totals(const tf_model *m, tf_energy *e)
{
    e->strain = e->drive;
    e->kinetic = 0;
    for (size_t l = 0; l < m->nlink; l++) {
        const double *a = e->link + TF_ENERGY_NLINK * l;
        e->strain += a[TF_ENERGY_EI] + a[TF_ENERGY_EA] + a[TF_ENERGY_KGA] + a[TF_ENERGY_PRELOAD];
        e->kinetic += a[TF_ENERGY_RHOA] + a[TF_ENERGY_RHOI] + a[TF_ENERGY_RHOIP];
    }
    for (size_t j = 0; j < m->njoint; j++) {
        const double *a = e->joint + TF_ENERGY_NJOINT * j;
        e->strain += a[TF_ENERGY_KX] + a[TF_ENERGY_KY] + a[TF_ENERGY_KT] + a[TF_ENERGY_TILT] + a[TF_ENERGY_TILT2];
        e->kinetic += a[TF_ENERGY_MASS] + a[TF_ENERGY_INERTIA];
    }
}

int tf_energy_link_listed(const tf_model *m, size_t l, int i, int preload)
{
    int timo = m->mat[m->link[l].mat].has_G;
    if (i == TF_ENERGY_KGA || i == TF_ENERGY_RHOI) return timo;
    if (i == TF_ENERGY_PRELOAD) return preload;
    return i >= 0 && i < TF_ENERGY_RHOIP;
}

int tf_energy_link_listed_oop(const tf_model *m, size_t l, int i, int preload)
{
    return i == TF_ENERGY_RHOIP || tf_energy_link_listed(m, l, i, preload);
}

int tf_energy_joint_listed_oop(const tf_model *m, size_t j, int i)
{
    const tf_joint *jt = &m->joint[j];
    int free_j = m->topo->active[j] && !jt->ground && !jt->slider;
    int tilt = m->topo->active[j] && jt->has_tilt && (!free_j || tf_model_tilt_groups(m, j) >= 2);
    switch (i) {
    case TF_ENERGY_MASS: return free_j && jt->mass > 0;
    case TF_ENERGY_TILT: case TF_ENERGY_TILT2: return tilt;
    default: return 0;
    }
}

int tf_energy_joint_listed(const tf_model *m, size_t j, int i)
{
    const tf_joint *jt = &m->joint[j];
    int moves = m->topo->dofs->tfirst[j] != TF_NONE, rot_i = 0, rot_kt = 0;
    for (size_t r = 0; r < m->topo->nrot; r++) {
        const tf_rot *ro = &m->topo->rot[r];
        if (ro->joint != j) continue;
        if (ro->inertia > 0) rot_i = 1;
        if (ro->kind != TF_ROT_DRIVE && ro->kt > 0) rot_kt = 1;
    }
    switch (i) {
    case TF_ENERGY_MASS: return moves && jt->mass > 0;
    case TF_ENERGY_INERTIA: return rot_i;
    case TF_ENERGY_KX: return moves && jt->has_spring && jt->kx > 0;
    case TF_ENERGY_KY: return moves && jt->has_spring && jt->ky > 0;
    case TF_ENERGY_KT: return rot_kt;
    default: return 0;
    }
}

int tf_energy_drive_listed(const tf_model *m)
{
    for (size_t r = 0; r < m->topo->nrot; r++)
        if (m->topo->rot[r].kind == TF_ROT_DRIVE) return 1;
    return 0;
}
