/* tmfreq: rigid motions and the zero-frequency mode count (see rigid.h).
 *
 * Each row of the constraint matrix is first formed in the space of the
 * physical motions of the joints it touches (ux, uy per joint, at most two
 * joints, and at most one rotation), scaled to unit norm there, then
 * written into the columns of the DOF map: a joint with two translation
 * unknowns takes (ux, uy) as they are, a slider the component along its
 * guide, (ux, uy) . (cos g, sin g).  Normalising before the map keeps a row
 * that is nearly orthogonal to a guide small, so it does not count as a
 * constraint of full strength.
 */
#include "rigid.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "dofmap.h"
#include "linalg.h"
#include "topo.h"

/* One row in physical coordinates: up to two joints' (gx, gy) and one
 * rotation coefficient. */
typedef struct {
    size_t nj;
    size_t j[2];
    double g[2][2];
    size_t rot;  /* rotation entry or TF_NONE */
    double grot;
} rm_row;

typedef struct {
    const tf_model *m;
    const tf_dofmap *map;
    double *A;        /* column-major nrow x ncol, or NULL (count rows only) */
    size_t nrow, row;
} rm_out;

static void row_joint(rm_row *r, const tf_dofmap *map, size_t j, double gx, double gy)
{
    size_t i;
    if (map->tfirst[j] == TF_NONE) return; /* ground: not an unknown */
    for (i = 0; i < r->nj; ++i)
        if (r->j[i] == j) break;
    if (i == r->nj) {
        r->j[r->nj++] = j;
        r->g[i][0] = r->g[i][1] = 0.0;
    }
    r->g[i][0] += gx;
    r->g[i][1] += gy;
}

/* Scale r to unit norm and write it as the next row. */
static void row_emit(rm_out *o, const rm_row *r)
{
    const tf_dofmap *map = o->map;
    size_t i, row = o->row++;
    double nr2 = 0.0, s;
    if (!o->A) return;
    for (i = 0; i < r->nj; ++i) nr2 += r->g[i][0] * r->g[i][0] + r->g[i][1] * r->g[i][1];
    if (r->rot != TF_NONE) nr2 += r->grot * r->grot;
    if (!(nr2 > 0)) return;
    s = 1.0 / sqrt(nr2);
    for (i = 0; i < r->nj; ++i) {
        size_t j = r->j[i], t = map->tfirst[j];
        double gx = r->g[i][0] * s, gy = r->g[i][1] * s;
        if (map->tcount[j] == 1) {
            o->A[row + t * o->nrow] += gx * map->dir[2 * j] + gy * map->dir[2 * j + 1];
        } else {
            o->A[row + t * o->nrow] += gx;
            o->A[row + (t + 1) * o->nrow] += gy;
        }
    }
    if (r->rot != TF_NONE) o->A[row + tf_dofmap_rot(map, r->rot) * o->nrow] += r->grot * s;
}

static double link_length(const tf_model *m, const tf_config *c, size_t l)
{
    return c->len[l] > 0 ? c->len[l] : tf_model_link_length(m, l);
}

/* The three rows of link l: elongation, and the end rotations against the
 * link's rotation.  Translations in units of Lmax. */
static void link_rows(rm_out *o, const tf_config *c, size_t l, double Lmax)
{
    const tf_model *m = o->m;
    size_t a = m->link[l].joint[0], b = m->link[l].joint[1], e;
    double ex = cos(c->phi[l]), ey = sin(c->phi[l]), s = Lmax / link_length(m, c, l);
    rm_row r = { 0, { 0, 0 }, { { 0, 0 }, { 0, 0 } }, TF_NONE, 0.0 };
    /* (uB - uA).e / L = 0 */
    row_joint(&r, o->map, b, s * ex, s * ey);
    row_joint(&r, o->map, a, -s * ex, -s * ey);
    row_emit(o, &r);
    /* (uB - uA).n / L - theta_end = 0 for each end */
    for (e = 0; e < 2; ++e) {
        size_t rr = m->topo->end_rot[2 * l + e];
        rm_row q = { 0, { 0, 0 }, { { 0, 0 }, { 0, 0 } }, TF_NONE, 0.0 };
        row_joint(&q, o->map, b, -s * ey, s * ex);
        row_joint(&q, o->map, a, s * ey, -s * ex);
        if (rr != TF_NONE && rr < m->topo->nrot) {
            q.rot = rr;
            q.grot = -1.0;
        }
        row_emit(o, &q);
    }
}

/* All rows (o->A == NULL: only counts them in o->row). */
static void rigid_rows(rm_out *o, const tf_config *c)
{
    const tf_model *m = o->m;
    size_t j, l, r;
    double Lmax = 0.0;
    for (l = 0; l < m->nlink; ++l) {
        double L = link_length(m, c, l);
        if (L > Lmax) Lmax = L;
    }
    if (!(Lmax > 0)) Lmax = 1.0;
    o->row = 0;
    for (l = 0; l < m->nlink; ++l) link_rows(o, c, l, Lmax);
    for (j = 0; j < m->njoint; ++j) {
        const tf_joint *jt = &m->joint[j];
        rm_row q = { 0, { 0, 0 }, { { 0, 0 }, { 0, 0 } }, TF_NONE, 0.0 };
        if (o->map->tfirst[j] == TF_NONE || !jt->has_spring) continue;
        if (jt->kx > 0) {
            row_joint(&q, o->map, j, 1.0, 0.0);
            row_emit(o, &q);
        }
        if (jt->ky > 0) {
            q.nj = 0;
            row_joint(&q, o->map, j, 0.0, 1.0);
            row_emit(o, &q);
        }
    }
    for (r = 0; r < m->topo->nrot; ++r)
        if (m->topo->rot[r].kt > 0) {
            rm_row q = { 0, { 0, 0 }, { { 0, 0 }, { 0, 0 } }, r, 1.0 };
            row_emit(o, &q);
        }
}

tf_status tf_rigid_matrix(const tf_model *m, const tf_config *c, double *A, size_t cap,
                          size_t *nrow, size_t *ncol, tf_diag *d)
{
    rm_out o;
    size_t n, i;
    if (!m || !c || !nrow || !ncol || c->njoint != m->njoint || c->nlink != m->nlink)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_rigid_matrix: bad argument");
    *nrow = *ncol = 0;
    if (!m->topo || !m->topo->dofs || (m->nlink > 0 && !m->topo->end_rot))
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_rigid_matrix: model not finalised");
    n = m->topo->dofs->n;
    if (n == 0) return TF_OK;
    o.m = m;
    o.map = m->topo->dofs;
    o.A = NULL;
    rigid_rows(&o, c);
    o.nrow = o.row < n ? n : o.row;
    *nrow = o.nrow;
    *ncol = n;
    if (!A) return TF_OK;
    if (o.nrow > cap / n)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_rigid_matrix: no room");
    for (i = 0; i < o.nrow * n; ++i) A[i] = 0.0;
    o.A = A;
    rigid_rows(&o, c);
    return TF_OK;
}

size_t tf_rigid_rank(const double *sv, size_t n, double rtol)
{
    size_t rank = 0;
    for (size_t q = 0; q < n; ++q)
        if (sv[q] > rtol * sv[0] && sv[q] > 0) ++rank;
    return rank;
}

int tf_rigid_none(const tf_model *m)
{
    if (!m || m->drive.present || !m->topo || !m->topo->held) return 0;
    for (size_t j = 0; j < m->njoint; j++)
        if (!m->topo->held[j]) return 0;
    return 1;
}

tf_status tf_rigid_zero_modes(const tf_model *m, const tf_config *c, double rtol, size_t *nzero,
                              tf_diag *d)
{
    size_t nrow = 0, n = 0;
    double *A, *sv;
    tf_status st;
    if (!nzero || !(rtol > 0.0))
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_rigid_zero_modes: bad argument");
    *nzero = 0;
    st = tf_rigid_matrix(m, c, NULL, 0, &nrow, &n, d);
    if (st == TF_OK && tf_rigid_none(m)) return TF_OK;
    if (st != TF_OK || n == 0) return st;
    if (nrow > SIZE_MAX / sizeof *A / n)
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "rigid-motion matrix %zu x %zu: too large", nrow, n);
    A = malloc(nrow * n * sizeof *A);
    sv = malloc(n * sizeof *sv);
    if (!A || !sv) {
        st = tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
        goto done;
    }
    st = tf_rigid_matrix(m, c, A, nrow * n, &nrow, &n, d);
    if (st != TF_OK) goto done;
    st = tf_la_svals(nrow, n, A, nrow, sv);
    if (st != TF_OK) {
        st = tf_diag_set(d, st, 0, "SVD of the rigid-motion constraints failed");
        goto done;
    }
    *nzero = n - tf_rigid_rank(sv, n, rtol);
done:
    free(A);
    free(sv);
    return st;
}
