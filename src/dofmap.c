/* tmfreq: the map of the joint unknowns and the beam rule (dofmap.h). */
#include "dofmap.h"

#include <math.h>
#include <stdlib.h>

#include "const.h"

void tf_dofmap_free(tf_dofmap *map)
{
    if (!map) return;
    free(map->tfirst);
    free(map->tcount);
    free(map->dir);
    free(map->kt);
    free(map->erot);
    free(map->srot);
    free(map->epair);
    free(map->ktu);
    free(map->cpl);
    free(map->cpk);
    free(map);
}

tf_status tf_dofmap_build(const tf_model *m, tf_dofmap **out)
{
    *out = NULL;
    tf_dofmap *p = calloc(1, sizeof *p);
    if (!p) return TF_ERR_NOMEM;
    size_t nj = m->njoint ? m->njoint : 1;
    p->njoint = m->njoint;
    p->tfirst = malloc(nj * sizeof *p->tfirst);
    p->tcount = calloc(nj, sizeof *p->tcount);
    p->dir = calloc(2 * nj, sizeof *p->dir); /* 2 nj: njoint is bounded by the reader */
    p->kt = calloc(2 * nj, sizeof *p->kt);
    if (!p->tfirst || !p->tcount || !p->dir || !p->kt) {
        tf_dofmap_free(p);
        return TF_ERR_NOMEM;
    }
    size_t nt = 0;
    for (size_t j = 0; j < m->njoint; j++) {
        const tf_joint *jt = &m->joint[j];
        double kx = jt->has_spring ? jt->kx : 0.0, ky = jt->has_spring ? jt->ky : 0.0;
        p->tfirst[j] = TF_NONE;
        p->dir[2 * j] = 1.0;
        if (!m->topo->active[j] || jt->ground) continue;
        p->tfirst[j] = nt;
        if (jt->slider) {
            double g = jt->guide_deg * TF_RAD_PER_DEG, cg = cos(g), sg = sin(g);
            p->tcount[j] = 1;
            p->dir[2 * j] = cg;
            p->dir[2 * j + 1] = sg;
            p->kt[2 * j] = kx * cg * cg + ky * sg * sg;
        } else {
            p->tcount[j] = 2;
            p->kt[2 * j] = kx;
            p->kt[2 * j + 1] = ky;
        }
        nt += p->tcount[j];
    }
    p->ntrans = nt;
    p->nrot = m->topo->nrot;
    p->n = nt + m->topo->nrot;
    *out = p;
    return TF_OK;
}

/* Out of plane, a joint holds its rotations and w when it is ground or a
 * slider (or on no link). */
static int oop_free(const tf_model *m, size_t j)
{
    return m->topo->active[j] && !m->joint[j].ground && !m->joint[j].slider;
}

static int oop_alloc(const tf_model *m, tf_dofmap *p)
{
    size_t nj = m->njoint ? m->njoint : 1, ne = m->nlink ? 2 * m->nlink : 1;
    size_t np = 2 * (m->njoint + 2 * m->nlink) + 1; /* unknowns: a pair per joint and per end at most */
    p->tfirst = malloc(nj * sizeof *p->tfirst);
    p->tcount = calloc(nj, sizeof *p->tcount);
    p->dir = calloc(2 * nj, sizeof *p->dir);
    p->kt = calloc(2 * nj, sizeof *p->kt);
    p->erot = malloc(ne * sizeof *p->erot);
    p->epair = malloc(ne * sizeof *p->epair);
    p->srot = calloc(nj, sizeof *p->srot);
    p->ktu = calloc(np, sizeof *p->ktu);
    p->cpl = malloc(np * sizeof *p->cpl);
    p->cpk = malloc(np * sizeof *p->cpk);
    return p->tfirst && p->tcount && p->dir && p->kt && p->erot && p->epair && p->srot && p->ktu && p->cpl &&
           p->cpk;
}

/* The rotation pairs of joint j's link ends (epair) from unknown *nt on:
 * one for the joint when it is free; with an effective tilt, one more per
 * rotation group (each pin end and the drive end alone, the other fixed
 * ends together), tied by diag(k, k2) to the joint's pair (cpl, cpk) or,
 * at a ground or slider joint, to the frame (ktu). */
static void oop_joint_pairs(const tf_model *m, tf_dofmap *p, size_t j, size_t *nt)
{
    const tf_joint *jt = &m->joint[j];
    int free_j = oop_free(m, j);
    int tilt = jt->has_tilt && (!free_j || tf_model_tilt_groups(m, j) >= 2);
    size_t pj = TF_NONE, welded = TF_NONE;
    if (free_j) {
        pj = *nt;
        *nt += 2;
    }
    for (size_t k = m->topo->jend_start[j]; k < m->topo->jend_start[j + 1]; k++) {
        size_t l = m->topo->jend[k].link, e = m->topo->jend[k].end, g = pj;
        int drive = m->drive.present && m->drive.link == l && m->drive.end == e;
        if (tilt) {
            int weld = m->link[l].end[e] == TF_END_FIXED && !drive;
            g = weld ? welded : TF_NONE;
            if (g == TF_NONE) {
                g = *nt;
                *nt += 2;
                if (weld) welded = g;
                for (size_t d = 0; d < 2; d++) {
                    if (free_j) {
                        p->cpl[2 * p->ncoup] = g + d;
                        p->cpl[2 * p->ncoup + 1] = pj + d;
                        p->cpk[p->ncoup++] = jt->tilt[d];
                    } else {
                        p->ktu[g + d] = jt->tilt[d];
                    }
                }
            }
        }
        p->epair[2 * l + e] = g;
    }
}

tf_status tf_dofmap_build_oop(const tf_model *m, tf_dofmap **out)
{
    *out = NULL;
    tf_dofmap *p = calloc(1, sizeof *p);
    if (!p) return TF_ERR_NOMEM;
    p->njoint = m->njoint;
    p->plane = 1;
    if (!oop_alloc(m, p)) {
        tf_dofmap_free(p);
        return TF_ERR_NOMEM;
    }
    for (size_t i = 0; i < 2 * m->nlink; i++) p->epair[i] = p->erot[i] = TF_NONE;
    size_t nt = 0, nw = 0;
    for (size_t j = 0; j < m->njoint; j++) {
        p->tfirst[j] = TF_NONE;
        p->dir[2 * j] = 1.0;
        if (!m->topo->active[j]) continue;
        p->tfirst[j] = nt;
        oop_joint_pairs(m, p, j, &nt);
        if (nt == p->tfirst[j]) p->tfirst[j] = TF_NONE;
        if (!oop_free(m, j)) continue;
        tf_rot *r = &p->srot[nw];
        r->kind = TF_ROT_WELDED;
        r->joint = j;
        r->inertia = m->joint[j].mass;
        r->kt = 0.0;
        r->nends = m->topo->jend_start[j + 1] - m->topo->jend_start[j];
        for (size_t k = m->topo->jend_start[j]; k < m->topo->jend_start[j + 1]; k++)
            p->erot[2 * m->topo->jend[k].link + m->topo->jend[k].end] = nw;
        nw++;
    }
    p->ntrans = nt;
    p->nrot = nw;
    p->n = nt + nw;
    *out = p;
    return TF_OK;
}

void tf_dofmap_end(const tf_dofmap *map, const tf_model *m, size_t l, int e, size_t idx[3],
                   double C[4])
{
    size_t j = m->link[l].joint[e], t = map->tfirst[j];
    C[0] = C[1] = C[2] = C[3] = 0.0;
    idx[0] = idx[1] = TF_NONE;
    if (map->epair) {
        t = map->epair[2 * l + (size_t)e];
        if (t != TF_NONE) {
            idx[0] = t;
            idx[1] = t + 1;
            C[0] = C[3] = 1.0;
        }
    } else if (t != TF_NONE) {
        idx[0] = t;
        if (map->tcount[j] == 1) {
            C[0] = map->dir[2 * j];     /* ux = cos g q */
            C[2] = map->dir[2 * j + 1]; /* uy = sin g q */
        } else {
            idx[1] = t + 1;
            C[0] = 1.0;
            C[3] = 1.0;
        }
    }
    size_t r = (map->erot ? map->erot : m->topo->end_rot)[2 * l + (size_t)e];
    idx[2] = r == TF_NONE ? TF_NONE : tf_dofmap_rot(map, r);
}

int tf_dofmap_run_joint(const tf_model *m, size_t j)
{
    const tf_topo *tp = m->topo;
    const tf_joint *jt = &m->joint[j];
    if (!tp || !tp->dofs || jt->ground || jt->slider || jt->mass != 0 || jt->inertia != 0 || jt->kx != 0 ||
        jt->ky != 0 || jt->kt != 0 || tp->dofs->tcount[j] != 2)
        return 0;
    size_t k0 = tp->jend_start[j];
    if (tp->jend_start[j + 1] - k0 != 2) return 0;
    const tf_endref *a = &tp->jend[k0], *b = &tp->jend[k0 + 1];
    if (a->link == b->link || m->link[a->link].end[a->end] != TF_END_FIXED ||
        m->link[b->link].end[b->end] != TF_END_FIXED)
        return 0;
    size_t r = tp->end_rot[2 * a->link + a->end];
    if (r == TF_NONE || r != tp->end_rot[2 * b->link + b->end] || tp->rot[r].nends != 2 ||
        tp->rot[r].kt != 0 || tp->rot[r].inertia != 0)
        return 0;
    tf_beam ba = tf_model_beam(m, a->link), bb = tf_model_beam(m, b->link);
    if (ba.EA != bb.EA || ba.EI != bb.EI || ba.mu != bb.mu || ba.kGA != bb.kGA || ba.rhoI != bb.rhoI) return 0;
    /* directions away from j along each link */
    const tf_joint *pa = &m->joint[m->link[a->link].joint[1 - a->end]];
    const tf_joint *pb = &m->joint[m->link[b->link].joint[1 - b->end]];
    double ax = pa->x - jt->x, ay = pa->y - jt->y, bx = pb->x - jt->x, by = pb->y - jt->y;
    double la = hypot(ax, ay), lb = hypot(bx, by);
    if (!(la > 0) || !(lb > 0)) return 0;
    return ax * bx + ay * by < 0 && fabs(ax * by - ay * bx) <= 1e-12 * la * lb;
}

int tf_dofmap_run_joint_oop(const tf_model *m, size_t j)
{
    if (!tf_dofmap_run_joint(m, j) || m->joint[j].has_tilt || !tf_model_has_oop(m)) return 0;
    const tf_endref *a = &m->topo->jend[m->topo->jend_start[j]], *b = a + 1;
    double ta = 1, tb = 1;
    tf_beam ba = tf_model_beam_oop(m, a->link, &ta), bb = tf_model_beam_oop(m, b->link, &tb);
    return ba.EA == bb.EA && ba.EI == bb.EI && ba.mu == bb.mu && ba.kGA == bb.kGA && ba.rhoI == bb.rhoI && ta == tb;
}

tf_beam tf_model_beam(const tf_model *m, size_t l)
{
    const tf_material *mt = &m->mat[m->link[l].mat];
    const tf_section *sc = &m->sec[m->link[l].sec];
    tf_beam b;
    b.EA = mt->E * sc->A;
    b.EI = mt->E * sc->I;
    b.mu = mt->rho * sc->A;
    b.kGA = mt->has_G ? (sc->has_k ? sc->k : TF_SHEAR_K_DEFAULT) * mt->G * sc->A : 0.0;
    b.rhoI = mt->has_G ? mt->rho * sc->I : 0.0;
    return b;
}

tf_beam tf_model_beam_oop(const tf_model *m, size_t l, double *tscale)
{
    const tf_material *mt = &m->mat[m->link[l].mat];
    const tf_section *sc = &m->sec[m->link[l].sec];
    tf_beam b;
    double G = tf_model_torsion_G(m, l, NULL), it = mt->rho * sc->Ip;
    b.mu = mt->rho * sc->A;
    b.EI = mt->E * sc->Iy;
    b.EA = G * sc->J * b.mu / it;
    b.kGA = mt->has_G ? (sc->has_k ? sc->k : TF_SHEAR_K_DEFAULT) * mt->G * sc->A : 0.0;
    b.rhoI = mt->has_G ? mt->rho * sc->Iy : 0.0;
    *tscale = it / b.mu;
    return b;
}
