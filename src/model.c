/* tmfreq: the model of a planar elastic linkage (see model.h).
 *
 * Allocation and release, warnings, look-up by name, and tf_model_finalize:
 * the whole-model checks and the derived topology (link ends per joint,
 * rotation unknowns).  tf_model_topology summarises the graph for `check`.
 */
#include "tmfreq/model.h"
#include "tmfreq/limits.h"

#include "const.h"
#include "dofmap.h"
#include "topo.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

tf_model *tf_model_alloc(void)
{
    tf_model *m = calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->drive.link = TF_NONE;
    m->drive.joint = TF_NONE;
    m->drive.end = TF_NONE;
    return m;
}

static void free_derived(tf_model *m)
{
    tf_topo *t = m->topo;
    if (!t)
        return;
    free(t->jend_start);
    free(t->jend);
    free(t->end_rot);
    free(t->rot);
    free(t->active);
    free(t->held);
    tf_dofmap_free(t->dofs);
    free(t);
    m->topo = NULL;
}

void tf_model_free(tf_model *m)
{
    if (!m)
        return;
    free(m->title);
    for (size_t i = 0; i < m->nmat; i++)
        free(m->mat[i].name);
    free(m->mat);
    for (size_t i = 0; i < m->nsec; i++)
        free(m->sec[i].name);
    free(m->sec);
    for (size_t i = 0; i < m->njoint; i++)
        free(m->joint[i].name);
    free(m->joint);
    for (size_t i = 0; i < m->nlink; i++)
        free(m->link[i].name);
    free(m->link);
    free_derived(m);
    for (size_t i = 0; i < m->nwarn; i++)
        free(m->warn[i]);
    free(m->warn);
    free(m->warn_line);
    free(m);
}

tf_status tf_model_warn(tf_model *m, long line, const char *fmt, ...)
{
    va_list ap;
    int n;
    char *s, **w;
    long *wl;

    if (!m || !fmt)
        return TF_ERR_INTERNAL;
    va_start(ap, fmt);
    n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0)
        return TF_ERR_INTERNAL;
    s = malloc((size_t)n + 1);
    if (!s)
        return TF_ERR_NOMEM;
    va_start(ap, fmt);
    vsnprintf(s, (size_t)n + 1, fmt, ap);
    va_end(ap);

    /* The arrays hold a power of two of entries (one joint on no link is
     * one warning: a case may have many): they grow when nwarn reaches
     * one, doubling. */
    if ((m->nwarn & (m->nwarn - 1)) == 0) {
        size_t cap = m->nwarn ? 2 * m->nwarn : 1;
        if (cap > SIZE_MAX / sizeof *w) {
            free(s);
            return TF_ERR_NOMEM;
        }
        w = realloc(m->warn, cap * sizeof *w);
        if (!w) {
            free(s);
            return TF_ERR_NOMEM;
        }
        m->warn = w;
        wl = realloc(m->warn_line, cap * sizeof *wl);
        if (!wl) {
            free(s);
            return TF_ERR_NOMEM;
        }
        m->warn_line = wl;
    }
    m->warn[m->nwarn] = s;
    m->warn_line[m->nwarn] = line;
    m->nwarn++;
    return TF_OK;
}

/* ---- look-up -------------------------------------------------------------- */

size_t tf_model_find_joint(const tf_model *m, const char *name)
{
    if (m && name)
        for (size_t i = 0; i < m->njoint; i++)
            if (m->joint[i].name && strcmp(m->joint[i].name, name) == 0)
                return i;
    return TF_NONE;
}

size_t tf_model_find_link(const tf_model *m, const char *name)
{
    if (m && name)
        for (size_t i = 0; i < m->nlink; i++)
            if (m->link[i].name && strcmp(m->link[i].name, name) == 0)
                return i;
    return TF_NONE;
}

size_t tf_model_find_material(const tf_model *m, const char *name)
{
    if (m && name)
        for (size_t i = 0; i < m->nmat; i++)
            if (m->mat[i].name && strcmp(m->mat[i].name, name) == 0)
                return i;
    return TF_NONE;
}

size_t tf_model_find_section(const tf_model *m, const char *name)
{
    if (m && name)
        for (size_t i = 0; i < m->nsec; i++)
            if (m->sec[i].name && strcmp(m->sec[i].name, name) == 0)
                return i;
    return TF_NONE;
}

/* ---- out-of-plane data ------------------------------------------------------ */

double tf_section_rect_J(double h, double b)
{
    /* lambda(5) = sum over odd n of 1/n^5 = (31/32) zeta(5) */
    const double lambda5 = 1.00452376279513962;
    if (!(h > 0) || !(b > 0) || !isfinite(h) || !isfinite(b)) return NAN;
    double a = h > b ? h : b, c = h > b ? b : h, rest = 0.0;
    for (double n = 1.0;; n += 2.0) {
        double e = exp(-n * TF_PI * a / c);       /* e^{-2x}, x = n pi a / (2 c) */
        double t = 2.0 * e / (1.0 + e) / pow(n, 5.0); /* (1 - tanh x) / n^5 */
        rest += t;
        if (t <= 1e-18 * lambda5) break;
    }
    return a * c * c * c / 3.0 * (1.0 - 192.0 / pow(TF_PI, 5.0) * (c / a) * (lambda5 - rest));
}

int tf_model_has_oop(const tf_model *m)
{
    if (!m || m->nlink == 0) return 0;
    for (size_t l = 0; l < m->nlink; l++)
        if (m->link[l].sec >= m->nsec || !m->sec[m->link[l].sec].has_oop) return 0;
    return 1;
}

double tf_model_torsion_G(const tf_model *m, size_t l, int *assumed)
{
    const tf_material *mt = &m->mat[m->link[l].mat];
    if (assumed) *assumed = !mt->has_G;
    return mt->has_G ? mt->G : mt->E / 2.6;
}

double tf_model_link_length(const tf_model *m, size_t l)
{
    const tf_joint *a, *b;
    if (!m || l >= m->nlink || m->link[l].joint[0] >= m->njoint || m->link[l].joint[1] >= m->njoint)
        return NAN;
    a = &m->joint[m->link[l].joint[0]];
    b = &m->joint[m->link[l].joint[1]];
    return (double)hypotl(tf_model_ext(b->x, b->xe) - tf_model_ext(a->x, a->xe),
                          tf_model_ext(b->y, b->ye) - tf_model_ext(a->y, a->ye));
}

/* ---- finalize: checks ----------------------------------------------------- */

static const char *nm(const char *s) { return s ? s : "?"; }

/* 1 if x is a finite number > 0, resp. >= 0 */
static int positive(double x) { return isfinite(x) && x > 0; }
static int nonneg(double x) { return isfinite(x) && x >= 0; }

static tf_status check_values(const tf_model *m, tf_diag *d)
{
    for (size_t i = 0; i < m->nmat; i++) {
        const tf_material *a = &m->mat[i];
        if (!positive(a->E))
            return tf_diag_set(d, TF_ERR_CASE, a->line, "material '%s': E must be positive, got %g", nm(a->name), a->E);
        if (!positive(a->rho))
            return tf_diag_set(d, TF_ERR_CASE, a->line, "material '%s': rho must be positive, got %g", nm(a->name), a->rho);
        if (a->has_G && !positive(a->G))
            return tf_diag_set(d, TF_ERR_CASE, a->line, "material '%s': G must be positive, got %g", nm(a->name), a->G);
    }
    for (size_t i = 0; i < m->nsec; i++) {
        const tf_section *s = &m->sec[i];
        if (!positive(s->A))
            return tf_diag_set(d, TF_ERR_CASE, s->line, "section '%s': A must be positive, got %g", nm(s->name), s->A);
        if (!positive(s->I))
            return tf_diag_set(d, TF_ERR_CASE, s->line, "section '%s': I must be positive, got %g", nm(s->name), s->I);
        if (s->has_k && !positive(s->k))
            return tf_diag_set(d, TF_ERR_CASE, s->line, "section '%s': k must be positive, got %g", nm(s->name), s->k);
        if (s->has_oop && (!positive(s->Iy) || !positive(s->J) || !positive(s->Ip)))
            return tf_diag_set(d, TF_ERR_CASE, s->line, "section '%s': Iy, J and Ip must be positive", nm(s->name));
    }
    for (size_t i = 0; i < m->njoint; i++) {
        const tf_joint *j = &m->joint[i];
        if (!isfinite(j->x) || !isfinite(j->y))
            return tf_diag_set(d, TF_ERR_CASE, j->line, "joint '%s': position is not finite", nm(j->name));
        if (!nonneg(j->mass))
            return tf_diag_set(d, TF_ERR_CASE, j->line, "joint '%s': mass must not be negative, got %g", nm(j->name), j->mass);
        if (!nonneg(j->inertia))
            return tf_diag_set(d, TF_ERR_CASE, j->line, "joint '%s': inertia must not be negative, got %g", nm(j->name),
                               j->inertia);
        if (j->has_spring && (!nonneg(j->kx) || !nonneg(j->ky) || !nonneg(j->kt)))
            return tf_diag_set(d, TF_ERR_CASE, j->spring_line, "spring at joint '%s': stiffness must not be negative",
                               nm(j->name));
        if (j->has_tilt && (!positive(j->tilt[0]) || !positive(j->tilt[1])))
            return tf_diag_set(d, TF_ERR_CASE, j->tilt_line, "tilt at joint '%s': stiffness must be positive",
                               nm(j->name));
        if (j->slider && !isfinite(j->guide_deg))
            return tf_diag_set(d, TF_ERR_CASE, j->slider_line, "slider at joint '%s': guide angle is not finite",
                               nm(j->name));
    }
    return TF_OK;
}

/* ---- scales and sizes (tmfreq/limits.h) ------------------------------------- */

/* 1 when x lies within [1 / TF_LIMIT_MAGNITUDE, TF_LIMIT_MAGNITUDE]. */
static int magnitude_ok(double x) { return x >= 1.0 / TF_LIMIT_MAGNITUDE && x <= TF_LIMIT_MAGNITUDE; }

/* The products of each link's material and section (E A, E I, G A, rho A). */
static tf_status check_products(const tf_model *m, tf_diag *d)
{
    for (size_t l = 0; l < m->nlink; l++) {
        const tf_material *a = &m->mat[m->link[l].mat];
        const tf_section *s = &m->sec[m->link[l].sec];
        const char *what = NULL;
        double v = 0;
        if (!magnitude_ok(v = a->E * s->A)) what = "E*A";
        else if (!magnitude_ok(v = a->E * s->I)) what = "E*I";
        else if (!magnitude_ok(v = a->rho * s->A)) what = "rho*A";
        else if (a->has_G && !magnitude_ok(v = a->G * s->A)) what = "G*A";
        else if (s->has_oop && !magnitude_ok(v = a->E * s->Iy)) what = "E*Iy";
        else if (s->has_oop && !magnitude_ok(v = tf_model_torsion_G(m, l, NULL) * s->J)) what = "G*J";
        else if (s->has_oop && !magnitude_ok(v = a->rho * s->Ip)) what = "rho*Ip";
        if (what)
            return tf_diag_set(d, TF_ERR_CASE, s->line,
                               "section '%s' with material '%s' (link '%s'): %s = %g is outside [1e-100, 1e100] "
                               "(SI units): not a size a double-precision analysis can carry",
                               nm(s->name), nm(a->name), nm(m->link[l].name), what, v);
    }
    return TF_OK;
}

/* Slenderness of each link, and its length against the others' and the
 * coordinates. */
static tf_status check_lengths(const tf_model *m, tf_diag *d)
{
    double lmin = HUGE_VAL, lmax = 0;
    size_t imin = 0, imax = 0;
    for (size_t l = 0; l < m->nlink; l++) {
        const tf_link *k = &m->link[l];
        const tf_section *s = &m->sec[k->sec];
        double len = tf_model_link_length(m, l), r = sqrt(s->I / s->A), sl = len / r;
        if (len < lmin) lmin = len, imin = l;
        if (len > lmax) lmax = len, imax = l;
        if (!(sl >= TF_LIMIT_SLENDER_MIN && sl <= TF_LIMIT_SLENDER_MAX))
            return tf_diag_set(d, TF_ERR_CASE, k->line,
                               "link '%s': slenderness L/r = %.3g (length %g m, radius of gyration sqrt(I/A) = %.3g m "
                               "of section '%s') is outside [%g, %g]: %s",
                               nm(k->name), sl, len, r, nm(s->name), TF_LIMIT_SLENDER_MIN, TF_LIMIT_SLENDER_MAX,
                               sl < TF_LIMIT_SLENDER_MIN ? "not a beam (check A and I)"
                                                         : "its bending is lost beside its axial stiffness "
                                                           "in double precision (check A and I)");
    }
    if (lmax > TF_LIMIT_LENGTH_RATIO * lmin)
        return tf_diag_set(d, TF_ERR_CASE, m->link[imax].line,
                           "link '%s' (%g m) is more than %g times as long as link '%s' (%g m)",
                           nm(m->link[imax].name), lmax, TF_LIMIT_LENGTH_RATIO, nm(m->link[imin].name), lmin);
    for (size_t j = 0; j < m->njoint; j++) {
        const tf_joint *jt = &m->joint[j];
        double x = fmax(fabs(jt->x), fabs(jt->y));
        if (x > TF_LIMIT_LENGTH_RATIO * lmin)
            return tf_diag_set(d, TF_ERR_CASE, jt->line,
                               "joint '%s': coordinate %g m is more than %g times the shortest link '%s' (%g m): "
                               "the lengths would lose their digits (move the origin nearer)",
                               nm(jt->name), x, TF_LIMIT_LENGTH_RATIO, nm(m->link[imin].name), lmin);
    }
    return TF_OK;
}

/* The links' total mass, kg, and (mL2 not NULL) their total m L^2, kg*m^2. */
static double links_mass(const tf_model *m, double *mL2)
{
    double ml = 0, jl = 0;
    for (size_t l = 0; l < m->nlink; l++) {
        const tf_material *a = &m->mat[m->link[l].mat];
        const tf_section *s = &m->sec[m->link[l].sec];
        double len = tf_model_link_length(m, l), mass = a->rho * s->A * len;
        ml += mass;
        jl += mass * len * len;
    }
    if (mL2) *mL2 = jl;
    return ml;
}

/* Joint masses and inertias against the links'. */
static tf_status check_masses(const tf_model *m, tf_diag *d)
{
    double jl = 0, ml = links_mass(m, &jl);
    for (size_t j = 0; j < m->njoint; j++) {
        const tf_joint *jt = &m->joint[j];
        if (jt->mass > TF_LIMIT_MASS_RATIO * ml)
            return tf_diag_set(d, TF_ERR_CASE, jt->line,
                               "joint '%s': mass %g kg is more than %g times the links' total mass %g kg (the "
                               "links' dynamics would be lost in the round-off of the joint's)",
                               nm(jt->name), jt->mass, TF_LIMIT_MASS_RATIO, ml);
        if (jt->inertia > TF_LIMIT_MASS_RATIO * jl)
            return tf_diag_set(d, TF_ERR_CASE, jt->line,
                               "joint '%s': inertia %g kg*m^2 is more than %g times the links' total m*L^2, "
                               "%g kg*m^2",
                               nm(jt->name), jt->inertia, TF_LIMIT_MASS_RATIO, jl);
    }
    return TF_OK;
}

/* Tilt springs between the rotation groups of a moving joint, against the
 * out-of-plane stiffnesses of its links (the largest E Iy / L, G J / L):
 * two-sided springs that stiff leave the soft motions in the round-off
 * (about 1e-16 times the ratio, relative).  A tilt to the frame (ground,
 * slider) is one-sided and any stiffness is carried. */
static tf_status check_tilts(const tf_model *m, tf_diag *d)
{
    if (!tf_model_has_oop(m)) return TF_OK;
    size_t ntilt = 0;
    for (size_t j = 0; j < m->njoint; j++)
        ntilt += m->joint[j].has_tilt && !m->joint[j].ground && !m->joint[j].slider;
    if (ntilt == 0) return TF_OK;
    /* kl[j]: the largest E Iy / L, G J / L of the links at joint j */
    double *kl = calloc(m->njoint, sizeof *kl);
    if (!kl) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory while checking the tilts");
    for (size_t l = 0; l < m->nlink; l++) {
        const tf_material *a = &m->mat[m->link[l].mat];
        const tf_section *sc = &m->sec[m->link[l].sec];
        double len = tf_model_link_length(m, l), eiy = a->E * sc->Iy / len;
        double gj = tf_model_torsion_G(m, l, NULL) * sc->J / len, k = eiy > gj ? eiy : gj;
        for (size_t e = 0; e < 2; e++)
            if (k > kl[m->link[l].joint[e]]) kl[m->link[l].joint[e]] = k;
    }
    tf_status st = TF_OK;
    for (size_t j = 0; j < m->njoint && st == TF_OK; j++) {
        const tf_joint *jt = &m->joint[j];
        if (!jt->has_tilt || jt->ground || jt->slider) continue;
        double k = jt->tilt[0] > jt->tilt[1] ? jt->tilt[0] : jt->tilt[1];
        if (kl[j] > 0 && k > TF_LIMIT_TILT_RATIO * kl[j])
            st = tf_diag_set(d, TF_ERR_CASE, jt->tilt_line,
                             "joint '%s': tilt stiffness %g N*m/rad is more than %g times the out-of-plane "
                             "stiffness of its links (E Iy / L, G J / L: %g N*m/rad): the joint is welded out of "
                             "plane to double precision; leave its tilt out",
                             nm(jt->name), k, TF_LIMIT_TILT_RATIO, kl[j]);
    }
    free(kl);
    return st;
}

/* The number of links and joints against the limits maxl and maxj (`of`
 * after the limit in the message: whose it is). */
static tf_status check_counts(const tf_model *m, size_t maxl, size_t maxj, const char *of, tf_diag *d)
{
    if (m->nlink > maxl)
        return tf_diag_set(d, TF_ERR_CASE, m->link[maxl].line, "link '%s': the case has %zu links, more than the limit %zu%s",
                           nm(m->link[maxl].name), m->nlink, maxl, of);
    if (m->njoint > maxj)
        return tf_diag_set(d, TF_ERR_CASE, m->joint[maxj].line,
                           "joint '%s': the case has %zu joints, more than the limit %zu%s", nm(m->joint[maxj].name),
                           m->njoint, maxj, of);
    return TF_OK;
}

/* ... those of the dense position analysis. */
static tf_status check_dense_sizes(const tf_model *m, tf_diag *d)
{
    return check_counts(m, TF_LIMIT_DENSE_LINKS, TF_LIMIT_DENSE_JOINTS, "", d);
}

/* The number of links and joints. */
static tf_status check_sizes(const tf_model *m, tf_diag *d)
{
    if (m->nlink > TF_LIMIT_LINKS)
        return tf_diag_set(d, TF_ERR_CASE, m->link[TF_LIMIT_LINKS].line,
                           "link '%s': the case has %zu links, more than the limit %d", nm(m->link[TF_LIMIT_LINKS].name),
                           m->nlink, TF_LIMIT_LINKS);
    if (m->njoint > TF_LIMIT_JOINTS)
        return tf_diag_set(d, TF_ERR_CASE, m->joint[TF_LIMIT_JOINTS].line,
                           "joint '%s': the case has %zu joints, more than the limit %d",
                           nm(m->joint[TF_LIMIT_JOINTS].name), m->njoint, TF_LIMIT_JOINTS);
    return m->drive.present ? check_dense_sizes(m, d) : TF_OK; /* a structure: build_held counts what moves */
}

/* Sizes and scales of a model whose values and links are valid. */
static tf_status check_scales(const tf_model *m, tf_diag *d)
{
    tf_status st = check_sizes(m, d);
    if (st == TF_OK) st = check_products(m, d);
    if (st == TF_OK) st = check_lengths(m, d);
    if (st == TF_OK) st = check_masses(m, d);
    if (st == TF_OK) st = check_tilts(m, d);
    return st;
}

static tf_status check_model(const tf_model *m, tf_diag *d)
{
    tf_status st;

    if (m->nlink == 0)
        return tf_diag_set(d, TF_ERR_CASE, 0, "nothing elastic: the case has no link");
    if ((m->nmat && !m->mat) || (m->nsec && !m->sec) || !m->joint || !m->link)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "model arrays missing");
    st = check_values(m, d);
    if (st != TF_OK)
        return st;

    for (size_t l = 0; l < m->nlink; l++) {
        const tf_link *k = &m->link[l];
        double len;
        if (k->joint[0] >= m->njoint || k->joint[1] >= m->njoint || k->mat >= m->nmat || k->sec >= m->nsec)
            return tf_diag_set(d, TF_ERR_INTERNAL, k->line, "link '%s': joint, material or section index out of range",
                               nm(k->name));
        if ((k->end[0] != TF_END_PIN && k->end[0] != TF_END_FIXED) ||
            (k->end[1] != TF_END_PIN && k->end[1] != TF_END_FIXED))
            return tf_diag_set(d, TF_ERR_INTERNAL, k->line, "link '%s': bad end kind", nm(k->name));
        if (k->joint[0] == k->joint[1])
            return tf_diag_set(d, TF_ERR_CASE, k->line, "link '%s' goes from joint '%s' to itself", nm(k->name),
                               nm(m->joint[k->joint[0]].name));
        len = tf_model_link_length(m, l);
        if (!isfinite(len))
            return tf_diag_set(d, TF_ERR_CASE, k->line, "link '%s': length is not finite", nm(k->name));
        if (!(len > 0))
            return tf_diag_set(d, TF_ERR_CASE, k->line, "link '%s' has zero length (joints '%s' and '%s' coincide)",
                               nm(k->name), nm(m->joint[k->joint[0]].name), nm(m->joint[k->joint[1]].name));
    }
    st = check_scales(m, d);
    if (st != TF_OK)
        return st;

    if (m->drive.present) {
        const tf_drive *dr = &m->drive;
        const tf_link *c;
        if (dr->link >= m->nlink || dr->joint >= m->njoint)
            return tf_diag_set(d, TF_ERR_INTERNAL, dr->line, "drive: link or joint index out of range");
        c = &m->link[dr->link];
        if (c->joint[0] != dr->joint && c->joint[1] != dr->joint)
            return tf_diag_set(d, TF_ERR_CASE, dr->line, "drive joint '%s' is not an end of the crank '%s'",
                               nm(m->joint[dr->joint].name), nm(c->name));
        if (!m->joint[dr->joint].ground)
            return tf_diag_set(d, TF_ERR_CASE, dr->line,
                               "drive joint '%s' is not a ground joint (the crank turns about a ground joint)",
                               nm(m->joint[dr->joint].name));
        if (dr->has_stiffness && !nonneg(dr->stiffness))
            return tf_diag_set(d, TF_ERR_CASE, dr->line, "drive: stiffness must not be negative, got %g", dr->stiffness);
        if (m->joint[dr->joint].pivot)
            return tf_diag_set(d, TF_ERR_CASE, m->joint[dr->joint].pivot_line,
                               "pivot at the drive joint '%s': the crank is held by the drive there",
                               nm(m->joint[dr->joint].name));
    }
    for (size_t j = 0; j < m->njoint; j++)
        if (m->joint[j].pivot && !m->joint[j].ground)
            return tf_diag_set(d, TF_ERR_CASE, m->joint[j].pivot_line,
                               "pivot joint '%s' is not a ground joint (a pivot turns on a hinge to the frame)",
                               nm(m->joint[j].name));

    for (size_t i = 0; i < m->njoint; i++) {
        const tf_joint *j = &m->joint[i];
        if (j->slider && j->ground)
            return tf_diag_set(d, TF_ERR_CASE, j->slider_line ? j->slider_line : j->line,
                               "slider at ground joint '%s': a ground joint cannot slide", nm(j->name));
    }
    return TF_OK;
}

/* ---- finalize: derived topology ------------------------------------------- */

static int is_drive_end(const tf_model *m, size_t l, size_t e)
{
    return m->drive.present && m->drive.link == l && m->drive.end == e;
}

size_t tf_model_tilt_groups(const tf_model *m, size_t j)
{
    size_t n = 0;
    int welded = 0;
    if (!m || !m->topo || j >= m->njoint) return 0;
    for (size_t k = m->topo->jend_start[j]; k < m->topo->jend_start[j + 1]; k++) {
        size_t l = m->topo->jend[k].link, e = m->topo->jend[k].end;
        if (m->link[l].end[e] == TF_END_FIXED && !is_drive_end(m, l, e))
            welded = 1;
        else
            n++;
    }
    return n + (size_t)welded;
}

static tf_status build_ends(tf_model *m)
{
    size_t nj = m->njoint, *fill = NULL;

    if (m->nlink > SIZE_MAX / 2 / sizeof(tf_endref) || nj > SIZE_MAX / sizeof(size_t) - 1)
        return TF_ERR_NOMEM;
    m->topo->jend_start = calloc(nj + 1, sizeof *m->topo->jend_start);
    m->topo->jend = malloc(2 * m->nlink * sizeof *m->topo->jend);
    m->topo->active = calloc(nj ? nj : 1, sizeof *m->topo->active);
    fill = calloc(nj ? nj : 1, sizeof *fill);
    if (!m->topo->jend_start || !m->topo->jend || !m->topo->active || !fill) {
        free(fill);
        return TF_ERR_NOMEM;
    }
    /* counting sort of the link ends by joint; within a joint by link, end */
    for (size_t l = 0; l < m->nlink; l++)
        for (size_t e = 0; e < 2; e++)
            m->topo->jend_start[m->link[l].joint[e] + 1]++;
    for (size_t j = 0; j < nj; j++)
        m->topo->jend_start[j + 1] += m->topo->jend_start[j];
    for (size_t l = 0; l < m->nlink; l++)
        for (size_t e = 0; e < 2; e++) {
            size_t j = m->link[l].joint[e];
            tf_endref *r = &m->topo->jend[m->topo->jend_start[j] + fill[j]++];
            r->link = l;
            r->end = e;
        }
    for (size_t j = 0; j < nj; j++)
        m->topo->active[j] = m->topo->jend_start[j + 1] > m->topo->jend_start[j];
    if (m->drive.present) {
        const tf_link *c = &m->link[m->drive.link];
        m->drive.end = c->joint[0] == m->drive.joint ? 0 : 1;
    }
    free(fill);
    return TF_OK;
}

static size_t add_rot(tf_model *m, tf_rot_kind kind, size_t joint, double inertia, double kt, size_t nends)
{
    tf_rot *r = &m->topo->rot[m->topo->nrot];
    r->kind = kind;
    r->joint = joint;
    r->inertia = inertia;
    r->kt = kt;
    r->nends = nends;
    return m->topo->nrot++;
}

static tf_status build_rot(tf_model *m)
{
    size_t n2 = 2 * m->nlink; /* no overflow: checked in build_ends */

    m->topo->end_rot = malloc(n2 * sizeof *m->topo->end_rot);
    m->topo->rot = malloc(n2 * sizeof *m->topo->rot); /* at most one rotation per end */
    if (!m->topo->end_rot || !m->topo->rot)
        return TF_ERR_NOMEM;
    m->topo->nrot = 0;
    for (size_t i = 0; i < n2; i++)
        m->topo->end_rot[i] = TF_NONE;

    for (size_t j = 0; j < m->njoint; j++) {
        const tf_joint *jt = &m->joint[j];
        size_t weld = TF_NONE, nfixed = 0;

        if (!jt->ground || jt->pivot) {
            for (size_t k = m->topo->jend_start[j]; k < m->topo->jend_start[j + 1]; k++)
                if (m->link[m->topo->jend[k].link].end[m->topo->jend[k].end] == TF_END_FIXED)
                    nfixed++;
            if (nfixed > 0)
                weld = add_rot(m, TF_ROT_WELDED, j, jt->inertia, jt->has_spring ? jt->kt : 0.0, nfixed);
        }
        for (size_t k = m->topo->jend_start[j]; k < m->topo->jend_start[j + 1]; k++) {
            size_t l = m->topo->jend[k].link, e = m->topo->jend[k].end, r;
            if (is_drive_end(m, l, e)) {
                /* the drive overrides the END written in the case */
                r = m->drive.has_stiffness ? add_rot(m, TF_ROT_DRIVE, j, jt->inertia, m->drive.stiffness, 1) : TF_NONE;
            } else if (m->link[l].end[e] == TF_END_PIN) {
                r = add_rot(m, TF_ROT_PIN, j, 0.0, 0.0, 1);
            } else {
                r = jt->ground && !jt->pivot ? TF_NONE : weld; /* fixed at ground: clamped, unless a pivot */
            }
            m->topo->end_rot[2 * l + e] = r;
        }
    }
    return TF_OK;
}

/* Warnings about parts of the case that have no effect.  Only on the first
 * finalisation, so that finalize stays idempotent. */
/* Magnitudes no engineering material has: the likely unit slip named.
 * Plausible ranges: E from 1e8 Pa (soft polymers) to 1.3e12 Pa (diamond),
 * rho from 100 kg/m^3 (foams) to 25000 kg/m^3 (osmium is 22600). */
static tf_status material_warnings(tf_model *m)
{
    tf_status st = TF_OK;
    for (size_t i = 0; i < m->nmat && st == TF_OK; i++) {
        const tf_material *a = &m->mat[i];
        if (a->E < 1e8)
            st = tf_model_warn(m, a->line,
                               "material '%s': E = %g Pa is implausibly small for a structural material: given "
                               "in %s? (steel: 2.1e11 Pa)",
                               nm(a->name), a->E, a->E < 1e4 ? "GPa" : "MPa");
        else if (a->E > 1.3e12)
            st = tf_model_warn(m, a->line, "material '%s': E = %g Pa is stiffer than any material (steel: 2.1e11 Pa)",
                               nm(a->name), a->E);
        if (st == TF_OK && a->rho < 100)
            st = tf_model_warn(m, a->line,
                               "material '%s': rho = %g kg/m^3 is implausibly small: given in g/cm^3 or t/m^3? "
                               "(steel: 7850 kg/m^3)",
                               nm(a->name), a->rho);
        else if (st == TF_OK && a->rho > 25000)
            st = tf_model_warn(m, a->line, "material '%s': rho = %g kg/m^3 is denser than any material (steel: 7850 kg/m^3)",
                               nm(a->name), a->rho);
    }
    return st;
}

/* Sections and parts no machine or frame has: the likely unit slip named.
 * A above 1 m^2 or I above 1 m^4 (mm^2, mm^4 read as m^2, m^4); I / A^2
 * outside 1e-4 (a strip 800 times wider than deep) to 100 (no real
 * section: a tube with d / t = 2500 has 10): A and I in different units.  Links: slenderness L / r
 * (r = sqrt(I / A)) above 3000 (the slenderest machine links and frames
 * are near 1000: lengths in mm with the section in m?) or below 2 (shorter
 * than deep: beam theory does not hold; not for a link welded at both ends,
 * which may be a piece of a longer member), the extreme link named, the
 * others counted; a joint mass above 1000 times the links' total mass
 * (given in g?), the heaviest named. */
static tf_status part_warnings(tf_model *m)
{
    tf_status st = TF_OK;
    for (size_t i = 0; i < m->nsec && st == TF_OK; i++) {
        const tf_section *c = &m->sec[i];
        double q = c->I / (c->A * c->A);
        if (c->A > 1)
            st = tf_model_warn(m, c->line, "section '%s': A = %g m^2 is larger than any machine part: given in mm^2 or "
                               "cm^2? (a 10 mm square bar: 1e-4 m^2)", nm(c->name), c->A);
        else if (c->I > 1)
            st = tf_model_warn(m, c->line, "section '%s': I = %g m^4 is larger than any machine part: given in mm^4 or "
                               "cm^4? (a 10 mm square bar: 8.33e-10 m^4)", nm(c->name), c->I);
        else if (q > 100 || q < 1e-4)
            st = tf_model_warn(m, c->line, "section '%s': I / A^2 = %g is outside what real sections have (a solid "
                               "square: 0.083, a thin tube with d/t = 100: 0.4): A and I in different units?",
                               nm(c->name), q);
    }
    double lmass = links_mass(m, NULL), rmax = 0, rmin = HUGE_VAL;
    size_t lmax = 0, lmin = 0, nhi = 0, nlo = 0;
    for (size_t l = 0; l < m->nlink; l++) {
        const tf_section *c = &m->sec[m->link[l].sec];
        double L = tf_model_link_length(m, l), sr = L / sqrt(c->I / c->A);
        /* a link welded at both ends may be a piece of a longer member */
        int piece = m->link[l].end[0] == TF_END_FIXED && m->link[l].end[1] == TF_END_FIXED;
        nhi += sr > 3000;
        nlo += sr < 2 && !piece;
        if (sr > rmax) { rmax = sr; lmax = l; }
        if (sr < rmin && !piece) { rmin = sr; lmin = l; }
    }
    if (st == TF_OK && nhi)
        st = tf_model_warn(m, m->link[lmax].line, "link '%s'%s: slenderness L/r = %.3g is beyond any machine link "
                           "(about 1000 at most): lengths in mm with the section in m?", nm(m->link[lmax].name),
                           nhi > 1 ? " and others" : "", rmax);
    if (st == TF_OK && nlo)
        st = tf_model_warn(m, m->link[lmin].line, "link '%s'%s: slenderness L/r = %.3g: shorter than it is deep, "
                           "beam theory does not hold (Euler-Bernoulli needs L/r above about 10, Timoshenko above "
                           "about 3)", nm(m->link[lmin].name), nlo > 1 ? " and others" : "", rmin);
    size_t jbig = TF_NONE, nbig = 0;
    for (size_t j = 0; j < m->njoint; j++) {
        const tf_joint *jt = &m->joint[j];
        if (jt->ground || !(jt->mass > 1000 * lmass)) continue;
        nbig++;
        if (jbig == TF_NONE || jt->mass > m->joint[jbig].mass) jbig = j;
    }
    if (st == TF_OK && nbig)
        st = tf_model_warn(m, m->joint[jbig].line, "joint '%s'%s: mass %g kg is %.3g times the links' total mass: "
                           "given in g?", nm(m->joint[jbig].name), nbig > 1 ? " and others" : "",
                           m->joint[jbig].mass, m->joint[jbig].mass / lmass);
    return st;
}

static tf_status collect_warnings(tf_model *m)
{
    tf_status st = material_warnings(m);
    if (st == TF_OK) st = part_warnings(m);

    for (size_t j = 0; j < m->njoint && st == TF_OK; j++) {
        const tf_joint *jt = &m->joint[j];
        int has_fixed = 0, flywheel;


        if (!m->topo->active[j]) {
            st = tf_model_warn(m, jt->line, "joint '%s' is on no link: ignored", nm(jt->name));
            continue;
        }
        if (jt->has_tilt && !jt->ground && !jt->slider && tf_model_tilt_groups(m, j) == 1)
            st = tf_model_warn(m, jt->tilt_line, "tilt at joint '%s' has no effect: its link ends form a single "
                               "rotation group (welded out of plane)", nm(jt->name));
        if (st != TF_OK) break;
        for (size_t k = m->topo->jend_start[j]; k < m->topo->jend_start[j + 1]; k++)
            if (m->link[m->topo->jend[k].link].end[m->topo->jend[k].end] == TF_END_FIXED &&
                !is_drive_end(m, m->topo->jend[k].link, m->topo->jend[k].end))
                has_fixed = 1;
        if (jt->ground) {
            /* an elastic drive's rotation carries the joint's inertia, a
             * pivot's group its inertia and kt */
            flywheel = m->drive.present && m->drive.has_stiffness && m->drive.joint == j;
            size_t nclamp = 0;
            for (size_t k = m->topo->jend_start[j]; k < m->topo->jend_start[j + 1]; k++)
                if (m->link[m->topo->jend[k].link].end[m->topo->jend[k].end] == TF_END_FIXED &&
                    !is_drive_end(m, m->topo->jend[k].link, m->topo->jend[k].end))
                    nclamp++;
            if (jt->mass > 0)
                st = tf_model_warn(m, jt->line, "joint '%s' is a ground joint: its mass has no effect", nm(jt->name));
            if (st == TF_OK && jt->inertia > 0 && !flywheel && !(jt->pivot && has_fixed))
                st = tf_model_warn(m, jt->line, "joint '%s' is a ground joint: its rotary inertia has no effect",
                                   nm(jt->name));
            if (st == TF_OK && jt->has_spring && !(jt->pivot && has_fixed && jt->kx == 0 && jt->ky == 0))
                st = tf_model_warn(m, jt->spring_line, jt->pivot && has_fixed
                                   ? "spring at ground joint '%s': its kx and ky have no effect (kt acts on the pivot)"
                                   : "spring at ground joint '%s' has no effect", nm(jt->name));
            if (st == TF_OK && nclamp >= 2 && !jt->pivot)
                st = tf_model_warn(m, jt->line,
                                   "%zu fixed ends are clamped together to the frame at ground joint '%s'; for a bell "
                                   "crank (a ternary link turning on a hinge there) write `pivot, %s`",
                                   nclamp, nm(jt->name), nm(jt->name));
            if (st == TF_OK && jt->pivot && !has_fixed)
                st = tf_model_warn(m, jt->pivot_line, "pivot '%s' has no fixed end: it has no effect", nm(jt->name));
        } else if (!has_fixed) {
            if (jt->inertia > 0)
                st = tf_model_warn(m, jt->line, "joint '%s' has no fixed end: its rotary inertia is ignored",
                                   nm(jt->name));
            if (st == TF_OK && jt->has_spring && jt->kt > 0)
                st = tf_model_warn(m, jt->spring_line, "joint '%s' has no fixed end: the spring's kt is ignored",
                                   nm(jt->name));
        }
    }
    return st;
}

static tf_status build_held(tf_model *m, tf_diag *d);

tf_status tf_model_finalize(tf_model *m, tf_diag *d)
{
    tf_status st;

    if (!m)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_model_finalize: no model");
    free_derived(m);
    st = check_model(m, d);
    if (st != TF_OK)
        goto fail;
    if (!(m->topo = calloc(1, sizeof *m->topo))) {
        st = TF_ERR_NOMEM;
        tf_diag_set(d, st, 0, "out of memory while deriving the topology");
        goto fail;
    }
    st = build_ends(m);
    if (st == TF_OK)
        st = build_rot(m);
    if (st == TF_OK)
        st = tf_dofmap_build(m, &m->topo->dofs);
    if (st == TF_OK && !m->finalized)
        st = collect_warnings(m);
    if (st != TF_OK) {
        tf_diag_set(d, st, 0, "out of memory while deriving the topology");
        goto fail;
    }
    st = build_held(m, d);
    if (st != TF_OK)
        goto fail;
    m->topo->nrun = 0; /* joints inside straight runs: not in the joint system */
    for (size_t j = 0; j < m->njoint; j++) m->topo->nrun += (size_t)tf_dofmap_run_joint(m, j);
    m->finalized = 1;
    return TF_OK;
fail:
    free_derived(m);
    return st;
}

tf_status tf_model_check_solvable(const tf_model *m, tf_diag *d)
{
    if (!m || !m->topo || !m->topo->dofs)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_model_check_solvable: model not finalized");
    tf_status st = check_counts(m, TF_LIMIT_SOLVE_LINKS, TF_LIMIT_SOLVE_JOINTS, " of the solving commands", d);
    if (st != TF_OK) return st;
    const tf_dofmap *q = m->topo->dofs;
    size_t nrun = m->topo->nrun;
    if (q->n - 3 * nrun <= TF_LIMIT_JOINT_UNKNOWNS) return TF_OK;
    return tf_diag_set(d, TF_ERR_CASE, m->link[m->nlink - 1].line,
                       "the case has %zu joint unknowns (%zu translations, %zu rotations), more than the limit %d",
                       q->n - 3 * nrun, q->ntrans - 2 * nrun, q->nrot - nrun, TF_LIMIT_JOINT_UNKNOWNS);
}

/* ---- topology summary ------------------------------------------------------ */

static size_t uf_find(size_t *p, size_t a)
{
    while (p[a] != a) {
        p[a] = p[p[a]];
        a = p[a];
    }
    return a;
}

static void uf_union(size_t *p, size_t a, size_t b)
{
    a = uf_find(p, a);
    b = uf_find(p, b);
    if (a != b)
        p[a < b ? b : a] = a < b ? a : b;
}

/* The joints that keep their reference position in the position analysis
 * (topo.h, held) and, in a structure, the limits on what moves.  Links
 * that cannot move: those with a fixed end clamped at a ground joint (not
 * a pivot), those between two ground joints, and every link welded to one
 * of them (union-find, the frame at index nlink). */
static tf_status build_held(tf_model *m, tf_diag *d)
{
    size_t nl = m->nlink, nj = m->njoint, frame = nl, *body = NULL;
    unsigned char *held = calloc(nj ? nj : 1, 1);
    tf_status st = TF_OK;
    if (!held || !(body = malloc((nl + 1) * sizeof *body))) {
        st = tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory while deriving the topology");
        goto done;
    }
    for (size_t j = 0; j < nj; j++) held[j] = m->joint[j].ground || !m->topo->active[j];
    if (m->drive.present) goto done; /* every other joint moves with the crank */
    for (size_t i = 0; i <= nl; i++) body[i] = i;
    for (size_t l = 0; l < nl; l++)
        if (m->joint[m->link[l].joint[0]].ground && m->joint[m->link[l].joint[1]].ground) uf_union(body, l, frame);
    for (size_t j = 0; j < nj; j++) {
        size_t first = TF_NONE;
        for (size_t k = m->topo->jend_start[j]; k < m->topo->jend_start[j + 1]; k++) {
            size_t l = m->topo->jend[k].link;
            if (m->link[l].end[m->topo->jend[k].end] != TF_END_FIXED) continue;
            if (m->joint[j].ground && !m->joint[j].pivot) uf_union(body, l, frame);
            else if (first == TF_NONE) first = l;
            else uf_union(body, first, l);
        }
    }
    size_t nmove = 0, lmove = 0, root = uf_find(body, frame);
    for (size_t l = 0; l < nl; l++)
        if (uf_find(body, l) == root) held[m->link[l].joint[0]] = held[m->link[l].joint[1]] = 1;
    for (size_t j = 0; j < nj && st == TF_OK; j++)
        if (!held[j] && ++nmove > TF_LIMIT_DENSE_JOINTS)
            st = tf_diag_set(d, TF_ERR_CASE, m->joint[j].line,
                             "joint '%s': the case has more than %d joints not held to the ground through welded "
                             "links, the limit of its position analysis (dense)",
                             nm(m->joint[j].name), TF_LIMIT_DENSE_JOINTS);
    for (size_t l = 0; l < nl && st == TF_OK; l++)
        if ((!held[m->link[l].joint[0]] || !held[m->link[l].joint[1]]) && ++lmove > TF_LIMIT_DENSE_LINKS)
            st = tf_diag_set(d, TF_ERR_CASE, m->link[l].line,
                             "link '%s': the case has more than %d links not held to the ground through welded "
                             "links, the limit of its position analysis (dense)",
                             nm(m->link[l].name), TF_LIMIT_DENSE_LINKS);
done:
    free(body);
    if (st == TF_OK) m->topo->held = held;
    else free(held);
    return st;
}

static size_t degree(const tf_model *m, size_t j) { return m->topo->jend_start[j + 1] - m->topo->jend_start[j]; }

/* chain ends: ground joints, joints with three or more link ends, and tips */
static int is_junction(const tf_model *m, size_t j)
{
    return m->topo->active[j] && (m->joint[j].ground || degree(m, j) != 2);
}

/* a free tip: one link end, no ground, no slider guide */
static int is_free_tip(const tf_model *m, size_t j)
{
    return m->topo->active[j] && !m->joint[j].ground && !m->joint[j].slider && degree(m, j) == 1;
}

/* Walk the chain that leaves through end (l, e); mark its links; return the
 * joint where it ends (a junction, or the start again for a closed ring). */
static size_t walk_chain(const tf_model *m, size_t l, size_t e, unsigned char *seen)
{
    for (;;) {
        size_t k, other = 1 - e, nl = TF_NONE, ne = 0;
        seen[l] = 1;
        k = m->link[l].joint[other];
        if (is_junction(m, k))
            return k;
        /* pass-through joint: exactly two ends, continue with the other one */
        for (size_t i = m->topo->jend_start[k]; i < m->topo->jend_start[k + 1]; i++)
            if (!(m->topo->jend[i].link == l && m->topo->jend[i].end == other)) {
                nl = m->topo->jend[i].link;
                ne = m->topo->jend[i].end;
            }
        if (nl == TF_NONE || seen[nl])
            return k; /* closed ring back at its start */
        l = nl;
        e = ne;
    }
}

/* Topology counts.
 *
 * Rigid bodies: union-find over the links, joined by the welded group at
 * every non-ground joint; a link with a fixed end at a ground joint is
 * clamped, so it joins the frame.  The drive is not counted: the crank's end
 * at the drive joint is treated as a pin there.  nbody = moving bodies
 * (components other than the frame).
 *
 * Mobility, planar Kutzbach (Gruebler) criterion M = 3(n - 1) - 2 j1 - j2,
 * n = nbody + 1 (the frame counted): at every active joint where g distinct
 * bodies meet (the frame being one of them at a ground joint), j1 += g - 1
 * pin joints; every slider adds a pin-in-slot, j2 += 1.  Springs do not
 * constrain.  Kutzbach is wrong for overconstrained linkages (a parallelogram
 * with a redundant link): treat M as a hint, not as the rank of the
 * constraints.
 *
 * Loops: the cycle rank E - V + C of the graph whose edges are the links and
 * whose nodes are the active joints, all ground joints merged into one node.
 */
/* Joints, ground joints, junctions and unknowns. */
static void topo_counts(const tf_model *m, tf_topology *t)
{
    for (size_t j = 0; j < m->njoint; j++) {
        if (!m->topo->active[j])
            continue;
        t->njoint_active++;
        if (m->joint[j].ground)
            t->nground++;
        if (is_junction(m, j))
            t->njunction++;
    }
    t->ntrans = m->topo->dofs->ntrans;
    t->nrot = m->topo->nrot;
    t->nrun = m->topo->nrun;
}

/* Rigid bodies: links joined by welded (non-drive) fixed ends, the frame
 * (index nlink) holding those fixed at ground; body[] is the union-find. */
static size_t topo_bodies(const tf_model *m, size_t *body)
{
    size_t nl = m->nlink, frame = nl, nbody = 0;
    for (size_t i = 0; i <= nl; i++)
        body[i] = i;
    for (size_t j = 0; j < m->njoint; j++) {
        size_t first = TF_NONE;
        for (size_t k = m->topo->jend_start[j]; k < m->topo->jend_start[j + 1]; k++) {
            size_t l = m->topo->jend[k].link, e = m->topo->jend[k].end;
            if (m->link[l].end[e] != TF_END_FIXED || is_drive_end(m, l, e))
                continue;
            if (m->joint[j].ground && !m->joint[j].pivot)
                uf_union(body, l, frame);
            else if (first == TF_NONE)
                first = l;
            else
                uf_union(body, first, l);
        }
    }
    for (size_t l = 0; l < nl; l++)
        if (uf_find(body, l) == l && uf_find(body, frame) != l)
            nbody++;
    return nbody;
}

/* Kutzbach: distinct bodies at each joint (stamp[root] = joint + 1). */
static long topo_kutzbach(const tf_model *m, size_t *body, size_t *stamp, size_t nbody)
{
    size_t frame = m->nlink, j1 = 0, j2 = 0;
    for (size_t i = 0; i <= m->nlink; i++)
        stamp[i] = 0;
    for (size_t j = 0; j < m->njoint; j++) {
        size_t g = 0;
        if (!m->topo->active[j])
            continue;
        if (m->joint[j].ground) {
            stamp[uf_find(body, frame)] = j + 1;
            g = 1;
        }
        for (size_t k = m->topo->jend_start[j]; k < m->topo->jend_start[j + 1]; k++) {
            size_t r = uf_find(body, m->topo->jend[k].link);
            if (stamp[r] != j + 1) {
                stamp[r] = j + 1;
                g++;
            }
        }
        j1 += g - 1;
        if (m->joint[j].slider && !m->joint[j].ground)
            j2++;
    }
    return 3 * (long)nbody - 2 * (long)j1 - (long)j2;
}

/* Independent circuits: nodes are the active joints, the ground joints merged. */
static size_t topo_loops(const tf_model *m, size_t *node, size_t *nodeuf)
{
    size_t nnode = 0, ncomp = 0, ground_node = TF_NONE;
    for (size_t j = 0; j < m->njoint; j++) {
        node[j] = TF_NONE;
        if (!m->topo->active[j])
            continue;
        if (m->joint[j].ground) {
            if (ground_node == TF_NONE)
                ground_node = nnode++;
            node[j] = ground_node;
        } else {
            node[j] = nnode++;
        }
    }
    for (size_t i = 0; i < nnode; i++)
        nodeuf[i] = i;
    for (size_t l = 0; l < m->nlink; l++)
        uf_union(nodeuf, node[m->link[l].joint[0]], node[m->link[l].joint[1]]);
    for (size_t i = 0; i < nnode; i++)
        if (uf_find(nodeuf, i) == i)
            ncomp++;
    return m->nlink + ncomp - nnode;
}

/* Chains from every junction, then closed rings without a junction. */
static void topo_chains(const tf_model *m, unsigned char *seen, tf_topology *t)
{
    for (size_t j = 0; j < m->njoint; j++) {
        if (!is_junction(m, j))
            continue;
        for (size_t k = m->topo->jend_start[j]; k < m->topo->jend_start[j + 1]; k++) {
            size_t l = m->topo->jend[k].link, endj;
            if (seen[l])
                continue;
            endj = walk_chain(m, l, m->topo->jend[k].end, seen);
            t->nchain++;
            if (is_free_tip(m, j) || is_free_tip(m, endj))
                t->nbranch++;
        }
    }
    for (size_t l = 0; l < m->nlink; l++)
        if (!seen[l]) {
            walk_chain(m, l, 0, seen);
            t->nchain++;
        }
}

tf_status tf_model_topology(const tf_model *m, tf_topology *t, tf_diag *d)
{
    if (!m || !t)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_model_topology: no model");
    if (!m->topo || !m->topo->jend_start || !m->topo->jend || !m->topo->active || !m->topo->end_rot || !m->topo->dofs)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_model_topology: model not finalized");
    memset(t, 0, sizeof *t);
    size_t nl = m->nlink, nj = m->njoint;
    if (nl >= SIZE_MAX / sizeof(size_t) - 1 || nj >= SIZE_MAX / sizeof(size_t) - 1)
        return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory: the model is too large to summarise");
    tf_status st = TF_OK;
    size_t *body = malloc((nl + 1) * sizeof *body);
    size_t *stamp = malloc((nl + 1) * sizeof *stamp);
    size_t *node = malloc((nj + 1) * sizeof *node);
    size_t *nodeuf = malloc((nj + 1) * sizeof *nodeuf);
    unsigned char *seen = calloc(nl + 1, 1);
    if (!body || !stamp || !node || !nodeuf || !seen) {
        st = tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory in the topology summary");
        goto cleanup;
    }
    topo_counts(m, t);
    t->nbody = topo_bodies(m, body);
    t->gruebler = topo_kutzbach(m, body, stamp, t->nbody);
    t->nloop = topo_loops(m, node, nodeuf);
    topo_chains(m, seen, t);
cleanup:
    free(body);
    free(stamp);
    free(node);
    free(nodeuf);
    free(seen);
    return st;
}
