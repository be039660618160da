/* The out-of-plane transfer matrix problem (tf_tmm_alloc_oop) with the
 * certified root search: closed forms of single members (cantilever and
 * clamped-clamped bending with E Iy, torsion with G J, rho Ip, interleaved),
 * and an L-shaped welded grillage (the bending of one arm is the torsion of
 * the other) against an independent 30-digit computation
 * (scripts/refs/oop_ref.py lgrid); mode shapes (tf_oop_shape) of the
 * cantilever's bending and torsion against their closed forms. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "oop.h"
#include "roots.h"
#include "tmfreq/case.h"
#include "tmfreq/config.h"
#include "tmm.h"

#define TPI 3.14159265358979323846

static tf_model *read_case(const char *text)
{
    tf_model *m = NULL;
    tf_diag d;
    if (tf_case_read_string(text, &m, &d) != TF_OK) fail_msg("case: line %ld: %s", d.line, d.msg);
    return m;
}

static tf_status plan_cb(void *ctx, double om) { return tf_tmm_plan(ctx, om); }
static tf_status eval_cb(void *ctx, double om, size_t *c, int *s, double *l) { return tf_tmm_eval(ctx, om, c, s, l); }

/* The n lowest out-of-plane frequencies (Hz) of m at its reference
 * configuration, to relative tolerance 1e-13. */
static void oop_freqs(const tf_model *m, size_t n, double *f)
{
    tf_tmm *w = NULL;
    tf_diag d;
    if (tf_tmm_alloc_oop(m, &w, &d) != TF_OK) fail_msg("tmm: %s", d.msg);
    tf_config *c = tf_config_alloc(m);
    assert_non_null(c);
    tf_config_reference(m, c);
    tf_tmm_set_config(w, c);
    tf_freqfun fn = { w, plan_cb, eval_cb };
    tf_roots_opts o;
    memset(&o, 0, sizeof o);
    o.nmodes = n;
    o.tol = 1e-13;
    size_t nf = 0;
    double *om = malloc(n * sizeof *om);
    assert_non_null(om);
    if (tf_roots_find(&fn, &o, om, n, &nf, NULL, &d) != TF_OK) fail_msg("roots: %s", d.msg);
    assert_int_equal(nf, n);
    for (size_t i = 0; i < n; i++) f[i] = om[i] / (2 * TPI);
    free(om);
    tf_config_free(c);
    tf_tmm_free(w);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Member data: E, rho (no G: torsion with G = E / 2.6), A, I, Iy, J, Ip. */
#define E_ 2.06e11
#define RHO_ 7800.0
#define A_ 2.0e-4
#define IY_ 3.1e-9
#define J_ 4.4e-9
#define IP_ 9.7e-9
#define L_ 0.7
#define MEMBER(ends)                                                                               \
    "material, steel, 2.06e11, 7800\n"                                                             \
    "section, s, 2.0e-4, 1.7e-9, , 3.1e-9, 4.4e-9, 9.7e-9\n"                                       \
    "joint, A, 0.1, 0.2\n"                                                                         \
    "joint, B, 0.706217782649107, 0.55\n" /* L = 0.7 at 30 deg */                                  \
    ends "link, l, A, B, steel, s\n"

/* beta L roots of 1 + cos cosh = 0 and 1 - cos cosh = 0 */
static const double cant[6] = { 1.8751040687119611, 4.6940911329741746, 7.8547574382376126,
                                10.995540734875467, 14.137168391046470, 17.278759532088236 };
static const double clamp[6] = { 4.7300407448627040, 7.8532046240958376, 10.995607838001671,
                                 14.137165491257464, 17.278759657399481, 20.420352245626061 };

/* Bending (from the beta L roots) and torsion (n-th root k L = t(n))
 * frequencies of the member, the lowest nf of both sorted into f. */
static void member_ref(const double lam[6], double t0, double dt, size_t nf, double *f)
{
    double all[12];
    double cb = sqrt(E_ * IY_ / (RHO_ * A_)) / (2 * TPI * L_ * L_);
    double ct = sqrt(E_ / 2.6 * J_ / (RHO_ * IP_)) / (2 * TPI * L_);
    for (int i = 0; i < 6; i++) {
        all[i] = lam[i] * lam[i] * cb;
        all[6 + i] = (t0 + dt * i) * ct;
    }
    qsort(all, 12, sizeof all[0], cmp_double);
    memcpy(f, all, nf * sizeof *f);
}

/* A link on a ground joint, free at the other end: out of the plane it is a
 * cantilever (the ground holds w and both rotations whatever the end kind
 * in the plane), its bending with E Iy interleaved with its torsion
 * f = (2n - 1)/(4 L) sqrt(G J / (rho Ip)). */
static void test_oop_cantilever_bending_and_torsion(void **state)
{
    (void)state;
    tf_model *m = read_case(MEMBER("ground, A\n"));
    double f[7], ref[7];
    oop_freqs(m, 7, f);
    member_ref(cant, TPI / 2, TPI, 7, ref);
    for (int i = 0; i < 7; i++) assert_close(f[i], ref[i], 1e-11, 0);
    tf_model_free(m);
}

/* Pinned to ground at both ends (in the plane a pinned-pinned link): out of
 * the plane clamped-clamped, bending 4.7300^2 ..., torsion f = n/(2L) c_t. */
static void test_oop_link_pinned_at_both_ends_is_clamped_clamped(void **state)
{
    (void)state;
    tf_model *m = read_case(MEMBER("ground, A, B\n"));
    double f[7], ref[7];
    oop_freqs(m, 7, f);
    member_ref(clamp, TPI, TPI, 7, ref);
    for (int i = 0; i < 7; i++) assert_close(f[i], ref[i], 1e-11, 0);
    tf_model_free(m);
}

/* The L-shaped grillage of scripts/refs/oop_ref.py (lgrid): two 10 x 10 mm
 * steel arms at 90 degrees welded at a corner with a 0.1 kg mass, each
 * clamped at its ground end; the corner's bending of one arm twists the
 * other, and the corner mass acts on w only.  30-digit roots of the
 * corner's exact 3 x 3 dynamic stiffness (oop_ref.py lgrid). */
static void test_oop_l_grillage_against_an_independent_reference(void **state)
{
    (void)state;
    static const double ref[6] = { 119.19061695515171219, 468.47394159727635286, 992.68090946750857566,
                                   1387.8378059354859388, 2781.9647896627826943, 3016.0183275478420123 };
    tf_model *m = read_case("material, steel, 2.06e11, 7800\n"
                            "rect, bar, 0.01, 0.01\n"
                            "joint, C, 0, 0, 0.1\n"
                            "joint, Ga, 0.3, 0\n"
                            "joint, Gb, 0, 0.2\n"
                            "ground, Ga, Gb\n"
                            "link, a, C, Ga, steel, bar, fixed, pin\n"
                            "link, b, C, Gb, steel, bar, fixed, pin\n");
    double f[6];
    oop_freqs(m, 6, f);
    for (int i = 0; i < 6; i++) assert_close(f[i], ref[i], 1e-11, 0);
    tf_model_free(m);
}

/* The root of g on (a, b) by bisection (g(a), g(b) of opposite signs). */
static double bisect(double (*g)(double, const double *), const double *par, double a, double b)
{
    double ga = g(a, par);
    for (int i = 0; i < 200; i++) {
        double c = 0.5 * (a + b), gc = g(c, par);
        if ((gc < 0) == (ga < 0)) { a = c; ga = gc; } else b = c;
    }
    return 0.5 * (a + b);
}

/* 1 when some of the n frequencies f is within rtol of x */
static int has_freq(const double *f, size_t n, double x, double rtol)
{
    for (size_t i = 0; i < n; i++)
        if (fabs(f[i] - x) <= rtol * x) return 1;
    return 0;
}

/* par = (L, GJ, k): a shaft free at s = L, a torsion spring k to the frame
 * at s = 0: kappa L tan(kappa L) = k L / GJ, as sin and cos */
static double root_spring(double kap, const double *p)
{
    return kap * p[0] * sin(kap * p[0]) * p[1] - p[2] * p[0] * cos(kap * p[0]);
}
/* a shaft fixed at s = L, a spring k at s = 0: k sin(kappa L) + GJ kappa cos(kappa L) = 0 */
static double near_spring(double kap, const double *p)
{
    return p[2] * sin(kap * p[0]) + p[1] * kap * cos(kap * p[0]);
}

#define GJ_ (E_ / 2.6 * J_)
#define CT_ sqrt(GJ_ / (RHO_ * IP_))

/* A tilt at the ground joint of a cantilever: its root is elastic out of
 * the plane, the torsion on the tilt's k (about global x, the link along
 * x) with kappa L tan(kappa L) = k L / (G J); without the tilt the
 * cantilever's f = c_t / (4 L). */
static void test_oop_tilt_at_ground_is_an_elastic_root(void **state)
{
    (void)state;
    const double k = 350.0;
    tf_model *m = read_case("material, steel, 2.06e11, 7800\n"
                            "section, s, 2.0e-4, 1.7e-9, , 3.1e-9, 4.4e-9, 9.7e-9\n"
                            "joint, A, 0, 0\njoint, B, 0.7, 0\nground, A\n"
                            "link, l, A, B, steel, s\ntilt, A, 350, 2.5e4\n");
    double f[8];
    oop_freqs(m, 8, f);
    const double par[3] = { L_, GJ_, k };
    for (int n = 0; n < 2; n++) {
        double kap = bisect(root_spring, par, (n * TPI + 1e-9) / L_, (n * TPI + TPI / 2 - 1e-9) / L_);
        assert_true(has_freq(f, 8, kap * CT_ / (2 * TPI), 1e-10));
    }
    assert_false(has_freq(f, 8, CT_ / (4 * L_), 1e-3));
    tf_model_free(m);
}

/* Two equal collinear links pinned at a free joint M with a tilt k (each
 * pin end tied to M by k: k/2 from link to link), clamped at their ground
 * ends.  Antisymmetric bending strains no spring (the half is clamped-
 * pinned: beta L = 3.9266, whatever k); the twist antisymmetric about M
 * strains it, each half a shaft fixed at its far end with k at M:
 * k sin(kappa L) + G J kappa cos(kappa L) = 0; the symmetric twist leaves
 * the springs unstrained (each half free at M: c_t / (4 L)). */
static void test_oop_tilt_between_two_links(void **state)
{
    (void)state;
    const double k = 420.0, cp = 3.9266023120479187;
    tf_model *m = read_case("material, steel, 2.06e11, 7800\n"
                            "section, s, 2.0e-4, 1.7e-9, , 3.1e-9, 4.4e-9, 9.7e-9\n"
                            "joint, A, 0, 0\njoint, M, 0.7, 0\njoint, B, 1.4, 0\nground, A, B\n"
                            "link, l1, A, M, steel, s, fixed, pin\nlink, l2, M, B, steel, s, pin, fixed\n"
                            "tilt, M, 420\n");
    double f[12];
    oop_freqs(m, 12, f);
    const double par[3] = { L_, GJ_, k };
    double kap = bisect(near_spring, par, (TPI / 2 + 1e-9) / L_, (TPI - 1e-9) / L_);
    assert_true(has_freq(f, 12, kap * CT_ / (2 * TPI), 1e-10));
    assert_true(has_freq(f, 12, CT_ / (4 * L_), 1e-10)); /* symmetric twist: free at M */
    assert_true(has_freq(f, 12, cp * cp / (2 * TPI * L_ * L_) * sqrt(E_ * IY_ / (RHO_ * A_)), 1e-10));
    tf_model_free(m);
}

/* The out-of-plane mode of m (reference configuration) at the root
 * nearest hz_ref among its lowest nf (within 1e-10 of it), npts points
 * per link into pts. */
static void oop_shape_near(const tf_model *m, double hz_ref, size_t nf, size_t npts, tf_shape_point *pts)
{
    tf_oop *w = NULL;
    tf_diag d;
    if (tf_oop_alloc(m, 0, &w, &d) != TF_OK) fail_msg("oop: %s", d.msg);
    tf_config *c = tf_config_alloc(m);
    assert_non_null(c);
    tf_config_reference(m, c);
    double f[16];
    size_t n = 0, nz = 0, best = 0;
    assert_true(nf <= 16);
    if (tf_oop_run(w, c, nf, 0, 1e-13, NULL, 0, f, nf, &n, &nz, &d) != TF_OK) fail_msg("oop run: %s", d.msg);
    for (size_t i = 1; i < n; i++)
        if (fabs(f[i] - hz_ref) < fabs(f[best] - hz_ref)) best = i;
    assert_close(f[best], hz_ref, 1e-10, 0);
    if (tf_oop_shape(w, c, f[best], npts, pts, &d) != TF_OK) fail_msg("oop shape: %s", d.msg);
    tf_config_free(c);
    tf_oop_free(w);
}

/* Out of plane the cantilever's bending modes are the closed form
 * w = cosh bs - cos bs - sig (sinh bs - sin bs), sig = (cosh bL + cos bL) /
 * (sinh bL + sin bL), largest at the tip: dz = w(s) / w(L); no twist, no
 * in-plane displacement. */
static void test_oop_cantilever_bending_shape_closed_form(void **state)
{
    (void)state;
    tf_model *m = read_case(MEMBER("ground, A\n"));
    enum { NP = 41 };
    tf_shape_point pts[NP];
    double cb = sqrt(E_ * IY_ / (RHO_ * A_)) / (2 * TPI * L_ * L_), worst = 0, tw = 0;
    for (int k = 0; k < 3; k++) {
        double bl = cant[k], sig = (cosh(bl) + cos(bl)) / (sinh(bl) + sin(bl));
        oop_shape_near(m, bl * bl * cb, 8, NP, pts);
        double wl = cosh(bl) - cos(bl) - sig * (sinh(bl) - sin(bl));
        for (int i = 0; i < NP; i++) {
            double x = bl * pts[i].s / L_, ref = (cosh(x) - cos(x) - sig * (sinh(x) - sin(x))) / wl;
            worst = fmax(worst, fabs(pts[i].dz - ref));
            tw = fmax(tw, fabs(pts[i].twist) * L_);
            assert_true(pts[i].dx == 0 && pts[i].dy == 0);
        }
        assert_close(pts[NP - 1].dz, 1.0, 1e-14, 0);
    }
    print_message("cantilever: dz within %.3g of the closed form, |twist| L <= %.3g\n", worst, tw);
    assert_true(worst < 1e-10); /* measured 9.5e-14 */
    assert_true(tw < 1e-10);
    tf_model_free(m);
}

/* The cantilever's torsion modes: twist sin((2n - 1) pi s / (2 L)), the
 * largest 1 rad, no displacement (dz at roundoff).  The second mode's
 * crests at L/3 and L are equal (+1 and -1): either can be the one made
 * positive, so its sign is read at L/3. */
static void test_oop_torsion_mode_twist_is_the_sine(void **state)
{
    (void)state;
    tf_model *m = read_case(MEMBER("ground, A\n"));
    enum { NP = 31 }; /* s = L/3, the second mode's crest, is a point */
    tf_shape_point pts[NP];
    double worst = 0, dz = 0;
    for (int n = 1; n <= 2; n++) {
        oop_shape_near(m, (2 * n - 1) * CT_ / (4 * L_), 8, NP, pts);
        double sg = pts[10].twist < 0 ? -1.0 : 1.0;
        for (int i = 0; i < NP; i++) {
            double ref = sg * sin((2 * n - 1) * TPI * pts[i].s / (2 * L_));
            worst = fmax(worst, fabs(pts[i].twist - ref));
            dz = fmax(dz, fabs(pts[i].dz));
        }
    }
    print_message("torsion: twist within %.3g of the sine, |dz| <= %.3g\n", worst, dz);
    assert_true(worst < 1e-10); /* measured 6.1e-16 */
    assert_true(dz < 1e-12);
    tf_model_free(m);
}

/* The energies of the lowest n out-of-plane modes of m into e (buf: room),
 * under the preload npoly (3 per link, tf_oop_set_preload; NULL: none). */
static void oop_energies_pre(const tf_model *m, const double *npoly, size_t n, tf_energy *e, double *buf)
{
    tf_oop *w = NULL;
    tf_diag d;
    if (tf_oop_alloc(m, 0, &w, &d) != TF_OK) fail_msg("oop: %s", d.msg);
    tf_config *c = tf_config_alloc(m);
    assert_non_null(c);
    tf_config_reference(m, c);
    double f[16];
    size_t nf = 0, nz = 0, per = m->nlink * TF_ENERGY_NLINK + m->njoint * TF_ENERGY_NJOINT;
    if (npoly && tf_oop_set_preload(w, npoly, 0.0, &d) != TF_OK) fail_msg("oop preload: %s", d.msg);
    if (tf_oop_run(w, c, n, 0, 1e-13, NULL, 0, f, n, &nf, &nz, &d) != TF_OK) fail_msg("oop run: %s", d.msg);
    assert_int_equal(nf, n);
    for (size_t i = 0; i < n; i++) {
        e[i].link = buf + i * per;
        e[i].joint = e[i].link + m->nlink * TF_ENERGY_NLINK;
        if (tf_oop_energy(w, f[i], &e[i], &d) != TF_OK) fail_msg("oop energy: %s", d.msg);
    }
    tf_config_free(c);
    tf_oop_free(w);
}

static void oop_energies(const tf_model *m, size_t n, tf_energy *e, double *buf)
{
    oop_energies_pre(m, NULL, n, e, buf);
}

/* Energies out of the plane: the cantilever's bending modes are all E Iy
 * and rho A, its torsion modes all G J and rho Ip (shares 1, the others 0);
 * every mode of the L grillage (bending and torsion coupled at the corner,
 * a mass on w) and of a tilted two-link shaft balances its strain and
 * kinetic energies to roundoff. */
static void test_oop_energies_closed_form_and_balance(void **state)
{
    (void)state;
    enum { N = 7 };
    tf_energy e[N];
    double *buf = calloc(N * (3 * TF_ENERGY_NLINK + 3 * TF_ENERGY_NJOINT), sizeof *buf);
    assert_non_null(buf);
    tf_model *m = read_case(MEMBER("ground, A\n"));
    double ft = CT_ / (4 * L_), worst = 0;
    int ntor = 0;
    oop_energies(m, N, e, buf);
    for (int i = 0; i < N; i++) {
        const double *a = e[i].link;
        int tor = fabs(fmod(e[i].freq_hz / ft, 2.0) - 1.0) < 1e-9; /* (2n - 1) ft */
        ntor += tor;
        worst = fmax(worst, fabs((tor ? a[TF_ENERGY_EA] : a[TF_ENERGY_EI]) / e[i].strain - 1));
        worst = fmax(worst, fabs((tor ? a[TF_ENERGY_RHOIP] : a[TF_ENERGY_RHOA]) / e[i].kinetic - 1));
        worst = fmax(worst, fabs((tor ? a[TF_ENERGY_EI] : a[TF_ENERGY_EA]) / e[i].strain));
        assert_int_equal(e[i].multiplicity, 1);
    }
    print_message("cantilever: %d torsion and %d bending modes, shares within %.3g of 1 and 0\n", ntor, N - ntor,
                  worst);
    assert_true(ntor >= 1 && ntor < N);
    assert_true(worst < 1e-11);
    tf_model_free(m);
    m = read_case("material, steel, 2.06e11, 7800\nrect, bar, 0.01, 0.01\njoint, C, 0, 0, 0.1\n"
                  "joint, Ga, 0.3, 0\njoint, Gb, 0, 0.2\nground, Ga, Gb\n"
                  "link, a, C, Ga, steel, bar, fixed, pin\nlink, b, C, Gb, steel, bar, fixed, pin\n");
    worst = 0;
    oop_energies(m, 6, e, buf);
    for (int i = 0; i < 6; i++) worst = fmax(worst, fabs(e[i].strain - e[i].kinetic) / e[i].strain);
    tf_model_free(m);
    m = read_case("material, steel, 2.06e11, 7800\nsection, s, 2.0e-4, 1.7e-9, , 3.1e-9, 4.4e-9, 9.7e-9\n"
                  "joint, A, 0, 0\njoint, M, 0.7, 0, 0.05\njoint, B, 1.4, 0.3\nground, A, B\n"
                  "link, l1, A, M, steel, s, fixed, pin\nlink, l2, M, B, steel, s, pin, fixed\n"
                  "tilt, M, 420, 900\ntilt, A, 3e3\n");
    oop_energies(m, 6, e, buf);
    double tilt = 0;
    for (int i = 0; i < 6; i++) {
        worst = fmax(worst, fabs(e[i].strain - e[i].kinetic) / e[i].strain);
        tilt = fmax(tilt, (e[i].joint[TF_ENERGY_NJOINT + TF_ENERGY_TILT] + e[i].joint[TF_ENERGY_NJOINT + TF_ENERGY_TILT2] +
                           e[i].joint[TF_ENERGY_TILT]) / e[i].strain);
    }
    print_message("L grillage, tilted shaft: strain and kinetic within %.3g; largest tilt share %.3g\n", worst, tilt);
    assert_true(worst < 1e-11);
    assert_true(tilt > 1e-3);
    tf_model_free(m);
    free(buf);
}

/* The member as a crank on its drive (MEMBER's data, material line mat,
 * Iy = iy) into cs. */
static void crank_case(char *cs, size_t n, const char *mat, double iy)
{
    snprintf(cs, n, "%s\nsection, s, 2.0e-4, 1.7e-9, , %.17g, 4.4e-9, 9.7e-9\n"
             "joint, O, 0.1, 0.2\njoint, B, 0.706217782649107, 0.55\nground, O\n"
             "link, crank, O, B, steel, s, fixed, pin\ndrive, crank, O\n", mat, iy);
}

/* The rotating cantilever crank out of its plane (N(s) = rho A Omega^2
 * (L^2 - s^2)/2, lambda = Omega sqrt(rho A L^4/(E Iy)) = 5, set directly):
 * with the geometric term int N w'^2/2 in the strain energy (the PRELOAD
 * slot) every mode balances its strain and kinetic energies to roundoff,
 * Euler-Bernoulli and Timoshenko, where leaving the term out would miss by
 * its share (above 0.1 for the first bending mode); the torsion modes have
 * no geometric energy (N does not act on the twist).  The sensitivities at
 * the fixed preload: d ln f / d ln N (N scaled as a whole) = share/2, and
 * d ln f / d ln Iy (the section's Iy scaled, N the same) = the E Iy
 * share/2 (minus the rho Iy share/2 for Timoshenko),
 * against central differences of the frequencies (h = 1e-4, roots to
 * 1e-13: O(h^2) + 1e-13/h, so 1e-7).  And against an independent
 * reference: N grows like lambda^2, so the geometric share of a bending
 * mode is d ln omega / d ln lambda, which scripts/refs/beamcol_ref.py sens
 * gives to 20 digits for the first three roots at lambda = 5 from the
 * 30-digit Southwell problem (with E Iy: the roots of
 * tests/test_oopfem.c). */
static void test_oop_energies_under_a_preload(void **state)
{
    (void)state;
    enum { N = 6 };
    static const char *const mat[2] = { "material, steel, 2.06e11, 7800", "material, steel, 2.06e11, 7800, 7.9e10" };
    const double h = 1e-4, mu = RHO_ * A_, sc = sqrt(E_ * IY_ / (mu * L_ * L_ * L_ * L_)), Om = 5 * sc;
    const double n0[3] = { 0.5 * mu * Om * Om * L_ * L_, 0.0, -0.5 * mu * Om * Om };
    tf_energy e[N], ep[N], em[N];
    double *buf = calloc(3 * N * (TF_ENERGY_NLINK + 2 * TF_ENERGY_NJOINT), sizeof *buf);
    assert_non_null(buf);
    for (int timo = 0; timo < 2; timo++) {
        char cs[512];
        crank_case(cs, sizeof cs, mat[timo], IY_);
        tf_model *m = read_case(cs);
        size_t per = TF_ENERGY_NLINK + 2 * TF_ENERGY_NJOINT;
        oop_energies_pre(m, n0, N, e, buf);
        double np[3], nm[3], bal = 0, dn = 0, di = 0, pre1 = e[0].link[TF_ENERGY_PRELOAD] / e[0].strain, tor = 0;
        for (int k = 0; k < 3; k++) np[k] = n0[k] * (1 + h), nm[k] = n0[k] * (1 - h);
        oop_energies_pre(m, np, N, ep, buf + N * per);
        oop_energies_pre(m, nm, N, em, buf + 2 * N * per);
        for (int i = 0; i < N; i++) {
            const double *a = e[i].link;
            double share = a[TF_ENERGY_PRELOAD] / e[i].strain;
            double cd = log(ep[i].freq_hz / em[i].freq_hz) / log((1 + h) / (1 - h));
            assert_int_equal(e[i].preload, 1);
            bal = fmax(bal, fabs(e[i].strain - e[i].kinetic) / e[i].strain);
            dn = fmax(dn, fabs(cd - share / 2));
            if (a[TF_ENERGY_EA] > 0.5 * e[i].strain) tor = fmax(tor, fabs(share)); /* a torsion mode */
        }
        static const double root[3] = { 6.4495447485686512342, 25.446080358048940773, 65.205040521861505591 };
        static const double sens[3] = { 0.69113031980018382006, 0.25008445357657632636, 0.10439234470211916968 };
        double dref = 0;
        int nref = 0;
        for (int k = 0; !timo && k < 3; k++)
            for (int i = 0; i < N; i++)
                if (fabs(e[i].freq_hz - root[k] * sc / (2 * TPI)) <= 1e-10 * e[i].freq_hz) {
                    dref = fmax(dref, fabs(e[i].link[TF_ENERGY_PRELOAD] / e[i].strain - sens[k]));
                    nref++;
                }
        if (!timo) {
            print_message("Euler-Bernoulli: the geometric shares of the first 3 bending modes within %.3g of "
                          "d ln omega / d ln lambda (mpmath)\n", dref);
            assert_int_equal(nref, 3);
            assert_true(dref < 1e-10);
        }
        tf_model_free(m);
        crank_case(cs, sizeof cs, mat[timo], IY_ * (1 + h));
        m = read_case(cs);
        oop_energies_pre(m, n0, N, ep, buf + N * per);
        tf_model_free(m);
        crank_case(cs, sizeof cs, mat[timo], IY_ * (1 - h));
        m = read_case(cs);
        oop_energies_pre(m, n0, N, em, buf + 2 * N * per);
        tf_model_free(m);
        for (int i = 0; i < N; i++) {
            double cd = log(ep[i].freq_hz / em[i].freq_hz) / log((1 + h) / (1 - h));
            const double *a = e[i].link; /* Iy scales E Iy and, Timoshenko, rho Iy */
            di = fmax(di, fabs(cd - a[TF_ENERGY_EI] / e[i].strain / 2 + a[TF_ENERGY_RHOI] / e[i].kinetic / 2));
        }
        print_message("rotating cantilever out of plane (%s): balance %.3g, preload share of mode 1 %.3g, torsion "
                      "modes' %.3g; d ln f / d ln N within %.3g, d ln f / d ln EIy within %.3g\n",
                      timo ? "Timoshenko" : "Euler-Bernoulli", bal, pre1, tor, dn, di);
        assert_true(bal < 1e-10);
        assert_true(pre1 > 0.1);
        assert_true(tor < 1e-12);
        assert_true(dn < 1e-7);
        assert_true(di < 1e-7);
    }
    free(buf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_oop_cantilever_bending_and_torsion),
        cmocka_unit_test(test_oop_link_pinned_at_both_ends_is_clamped_clamped),
        cmocka_unit_test(test_oop_l_grillage_against_an_independent_reference),
        cmocka_unit_test(test_oop_tilt_at_ground_is_an_elastic_root),
        cmocka_unit_test(test_oop_tilt_between_two_links),
        cmocka_unit_test(test_oop_cantilever_bending_shape_closed_form),
        cmocka_unit_test(test_oop_torsion_mode_twist_is_the_sine),
        cmocka_unit_test(test_oop_energies_closed_form_and_balance),
        cmocka_unit_test(test_oop_energies_under_a_preload),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
