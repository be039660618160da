/* Out-of-plane mode shapes of the finite element cross-check
 * (tf_fem_shape_oop, tf_oop_fem_shape): a cantilever's first bending mode
 * against the closed form cosh - cos - sigma (sinh - sin), its error
 * falling like h^4 with its frequency's; the first torsion mode of a
 * clamped-free link against sin(pi s / 2L), converging like h^2 (linear
 * torsion elements); the out-of-plane modes of the bundled four-bar against
 * the transfer matrix shapes (tf_oop_shape), the difference shrinking like
 * h^2 from 16 to 32 elements; the out-of-plane energies (tf_oop_fem_energy)
 * of tilted four-bars against the transfer matrix ones; the argument
 * errors. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fem.h"
#include "oop.h"
#include "tmfreq/config.h"
#include "tmfreq/kinematics.h"
#include "tmfreq/shape.h"
#include "tmfreq/solver.h"

#define NPTS 41

static tf_model *read_case(const char *text)
{
    tf_model *m = NULL;
    tf_diag d;
    if (tf_case_read_string(text, &m, &d) != TF_OK) fail_msg("case: line %ld: %s", d.line, d.msg);
    return m;
}

/* Out-of-plane mode `mode` (1-based) by the finite elements, nel per link. */
static double fem_shape(const tf_model *m, const tf_config *c, size_t nel, size_t mode, tf_shape_point *pts)
{
    double hz = 0, ro = 0;
    tf_diag d;
    if (tf_oop_fem_shape(m, c, nel, mode, NULL, NPTS, pts, &hz, &ro, &d) != TF_OK) fail_msg("fem: %s", d.msg);
    assert_true(ro < 1.0);
    return hz;
}

/* A cantilever along 30 deg, clamped at A out of plane (a ground joint).
 * Its sections: bending E Iy, torsion G J (G = E / 2.6), rho Ip. */
#define CANTILEVER(sec)                                                                            \
    "material, steel, 2.06e11, 7800\n"                                                             \
    "section, s, 2.0e-4, 1.7e-9, , " sec "\n"                                                      \
    "joint, A, 0.1, 0.2\njoint, B, 0.706217782649107, 0.55\n"                                      \
    "ground, A\nlink, l, A, B, steel, s\n"

#define L_ 0.7
#define BL1 1.8751040687119611 /* first root of 1 + cos x cosh x = 0 */

/* The largest |fem - ref| over the points, dz (twist = 0) or twist (dz = 0). */
static double cantilever_error(const tf_shape_point *p, int torsion)
{
    double sigma = (cosh(BL1) + cos(BL1)) / (sinh(BL1) + sin(BL1)), wtip = 0, err = 0;
    double tip = cosh(BL1) - cos(BL1) - sigma * (sinh(BL1) - sin(BL1));
    for (size_t i = 0; i < NPTS; i++) {
        double x = BL1 * p[i].s / L_, w = (cosh(x) - cos(x) - sigma * (sinh(x) - sin(x))) / tip;
        double ref = torsion ? sin(TF_PI * p[i].s / (2 * L_)) : w;
        double got = torsion ? p[i].twist : p[i].dz, other = torsion ? p[i].dz : p[i].twist;
        assert_close(p[i].dx, 0, 0, 0);
        assert_close(p[i].dy, 0, 0, 0);
        assert_close(other, 0, 0, 1e-8); /* bending and torsion decouple on a straight link */
        err = fmax(err, fabs(got - ref));
        wtip = fmax(wtip, fabs(got));
    }
    assert_close(wtip, 1.0, 1e-15, 0); /* normalised: the largest is 1, at the tip, positive */
    assert_close(torsion ? p[NPTS - 1].twist : p[NPTS - 1].dz, 1.0, 1e-15, 0);
    return err;
}

/* The first bending mode (torsion far above: J large) against the closed
 * form w(s) = cosh - cos - sigma (sinh - sin) of beta s, sigma = (cosh +
 * cos)/(sinh + sin) of beta L, normalised at the tip.  The cubic elements
 * with consistent mass: the frequency's error falls like h^4 (16 from 4 to 8
 * to 16 elements), and so does the shape's (its nodal values converge like
 * the frequency, the Hermite interpolation between them is O(h^4)). */
static void test_oopfemshape_cantilever_bending(void **state)
{
    (void)state;
    tf_model *m = read_case(CANTILEVER("3.1e-9, 4.4e-8, 9.7e-9"));
    tf_config *c = tf_config_alloc(m);
    tf_config_reference(m, c);
    tf_shape_point p[NPTS];
    double f1 = BL1 * BL1 / (2 * TF_PI * L_ * L_) * sqrt(2.06e11 * 3.1e-9 / (7800 * 2.0e-4));
    double ef[3], es[3];
    for (int k = 0; k < 3; k++) {
        double hz = fem_shape(m, c, (size_t)4 << k, 1, p);
        ef[k] = (hz - f1) / f1;
        es[k] = cantilever_error(p, 0);
    }
    assert_true(ef[2] > 0 && ef[2] < 1e-6 && es[2] < 1e-6);
    for (int k = 0; k < 2; k++) {
        assert_true(ef[k] / ef[k + 1] > 14.0);
        assert_true(es[k] / es[k + 1] > 10.0);
    }
    tf_config_free(c);
    tf_model_free(m);
}

/* The first torsion mode (bending far above: Iy large) against the
 * clamped-free phi(s) = sin(pi s / 2L) (dz = 0: scaled to a largest twist
 * of 1 rad): linear elements, the error falling like h^2 (4 from 8 to 16
 * to 32 elements) and within the linear interpolation's bound h^2/8
 * max|phi''| = h^2/8 (pi/2L)^2 plus the nodal error, the same order. */
static void test_oopfemshape_cantilever_torsion(void **state)
{
    (void)state;
    tf_model *m = read_case(CANTILEVER("1e-5, 4.4e-10, 9.7e-9"));
    tf_config *c = tf_config_alloc(m);
    tf_config_reference(m, c);
    tf_shape_point p[NPTS];
    double ft = sqrt(2.06e11 / 2.6 * 4.4e-10 / (7800 * 9.7e-9)) / (4 * L_), e[3];
    for (int k = 0; k < 3; k++) {
        size_t nel = (size_t)8 << k;
        double hz = fem_shape(m, c, nel, 1, p), h = L_ / (double)nel, kt = TF_PI / (2 * L_);
        assert_close(hz, ft, 0.01, 0);
        e[k] = cantilever_error(p, 1);
        assert_true(e[k] < 2 * h * h / 8 * kt * kt);
    }
    for (int k = 0; k < 2; k++) assert_close(e[k] / e[k + 1], 4.0, 0.15, 0);
    tf_config_free(c);
    tf_model_free(m);
}

/* The largest differences of dz and of L * twist (L the longest link)
 * between two sampled shapes. */
static void shape_diff(const tf_shape_point *a, const tf_shape_point *b, size_t n, double L, double *dz, double *tw)
{
    *dz = *tw = 0;
    for (size_t i = 0; i < n; i++) {
        *dz = fmax(*dz, fabs(a[i].dz - b[i].dz));
        *tw = fmax(*tw, L * fabs(a[i].twist - b[i].twist));
    }
}

/* L * h^2/8 max|phi''| over the links (h = length / nel), phi'' from the
 * second differences of the transfer matrix shape's twist t (npts points
 * per link): the linear interpolation's error bound of the twist. */
static double twist_bound(const tf_model *m, const tf_config *c, const tf_shape_point *t, size_t nel, double L)
{
    double b = 0;
    for (size_t l = 0; l < m->nlink; l++) {
        const tf_shape_point *p = t + l * NPTS;
        double ds = c->len[l] / (NPTS - 1), h = c->len[l] / (double)nel, d2 = 0;
        for (size_t i = 1; i + 1 < NPTS; i++)
            d2 = fmax(d2, fabs(p[i - 1].twist - 2 * p[i].twist + p[i + 1].twist) / (ds * ds));
        b = fmax(b, L * h * h / 8 * d2);
    }
    return b;
}

/* The bundled four-bar's first three out-of-plane modes at 0 and 90 deg:
 * the finite element shapes against the transfer matrix ones (exact
 * within each segment), both normalised alike (shape.h).  The FEM's
 * discretisation error of a shape is dominated by the linear twist: between
 * the nodes h^2/8 |phi''| (twist_bound, from the transfer matrix shape),
 * and at the nodes an error of the same order (linear elements, as the
 * clamped-free torsion above).  Asserted at 32 elements: L |twist| within
 * twice that bound (L the longest link); dz - cubic elements - within
 * 1e-5 of its largest 1: its error is about 3.3 times the frequency's
 * relative error, as the cantilever's above (4.3e-7 at 1.3e-7), and the
 * frequencies' are below 1e-6 at 32 elements (asserted); both differences
 * falling by more than 3 from 16 to 32 elements (the twist like h^2, dz
 * like h^4). */
static void test_oopfemshape_fourbar_against_tmm(void **state)
{
    (void)state;
    tf_model *m = tf_test_read_path(TF_SRC("cases/fourbar.csv"));
    tf_config *c = tf_config_alloc(m);
    tf_kin *k = tf_test_kin(m);
    tf_oop *w = NULL;
    tf_diag d;
    size_t n = m->nlink * NPTS;
    tf_shape_point *t = malloc(n * sizeof *t), *f16 = malloc(n * sizeof *f16), *f32 = malloc(n * sizeof *f32);
    assert_true(t && f16 && f32);
    if (tf_oop_alloc(m, 0, &w, &d) != TF_OK) fail_msg("%s", d.msg);
    for (int a = 0; a < 2; a++) {
        if (tf_kin_at(k, a ? 90.0 : 0.0, c, &d) != TF_OK) fail_msg("%s", d.msg);
        double hz[3], L = 0;
        size_t nf = 0, nz = 0;
        for (size_t l = 0; l < m->nlink; l++) L = fmax(L, c->len[l]);
        if (tf_oop_run(w, c, 3, 0, 1e-13, NULL, 0, hz, 3, &nf, &nz, &d) != TF_OK) fail_msg("%s", d.msg);
        assert_int_equal(nf, 3);
        for (size_t mode = 1; mode <= 3; mode++) {
            if (tf_oop_shape(w, c, hz[mode - 1], NPTS, t, &d) != TF_OK) fail_msg("%s", d.msg);
            double h16 = fem_shape(m, c, 16, mode, f16), h32 = fem_shape(m, c, 32, mode, f32);
            assert_true(h32 > hz[mode - 1] && h16 > h32); /* from above */
            double z16, t16, z32, t32;
            shape_diff(t, f16, n, L, &z16, &t16);
            shape_diff(t, f32, n, L, &z32, &t32);
            assert_true(1 - tf_shape_mac(t, f32, n) < 1e-8);
            double tb = twist_bound(m, c, t, 32, L);
            assert_true((h32 - hz[mode - 1]) / hz[mode - 1] < 1e-6);
            assert_true(z32 < 1e-5 && t32 < 2 * tb);
            assert_true(z16 > 3 * z32 && t16 > 3 * t32);
        }
    }
    tf_oop_free(w);
    tf_kin_free(k);
    tf_config_free(c);
    tf_model_free(m);
    free(t);
    free(f16);
    free(f32);
}

/* The four-bar of tests/test_oopfem.c (10 x 6 mm bars, 20 g pins at A
 * and B) with tilt springs: at A from the crank's pin to the coupler (a
 * free joint of two rotation groups: its own pair condensed by the FEM), at
 * the ground joints to the frame; mat: the material record. */
#define TILTED_FOURBAR(mat)                                                                        \
    mat "rect, bar, 0.01, 0.006\n"                                                                 \
        "joint, O2, 0.0, 0.0\njoint, A, 0.05, 0.0, 0.02\njoint, B, 0.26, 0.10, 0.02\n"             \
        "joint, O4, 0.25, 0.0\nground, O2, O4\n"                                                   \
        "link, crank, O2, A, steel, bar, fixed, pin\nlink, coupler, A, B, steel, bar\n"            \
        "link, rocker, B, O4, steel, bar\ndrive, crank, O2\n"                                      \
        "tilt, A, 2e3\ntilt, O2, 1e3\ntilt, O4, 3e3, 5e2\n"

/* The largest difference of the energy shares (every link and joint
 * item) of a and b. */
static double share_diff(const tf_model *m, const tf_energy *a, const tf_energy *b)
{
    double big = 0;
    for (size_t i = 0; i < m->nlink * TF_ENERGY_NLINK; i++) {
        int kin = i % TF_ENERGY_NLINK >= TF_ENERGY_RHOA;
        big = fmax(big, fabs(a->link[i] / (kin ? a->kinetic : a->strain) - b->link[i] / (kin ? b->kinetic : b->strain)));
    }
    for (size_t i = 0; i < m->njoint * TF_ENERGY_NJOINT; i++) {
        int kin = i % TF_ENERGY_NJOINT <= TF_ENERGY_INERTIA;
        big = fmax(big, fabs(a->joint[i] / (kin ? a->kinetic : a->strain) - b->joint[i] / (kin ? b->kinetic : b->strain)));
    }
    return big;
}

/* The out-of-plane energies of the first four modes at 0 and 70 deg by the
 * finite elements (tf_oop_fem_energy) against the transfer matrix's
 * (tf_oop_energy): every mode balanced (strain = kinetic to 1e-9: an
 * eigenpair's v^T K v = omega^2 v^T M v, with the tilt springs' energy
 * from the condensed pair - a wrong recovery of it breaks the balance),
 * the shares' differences below 2e-5 at 32 elements and falling by more
 * than 3 from 16 to 32 (Euler-Bernoulli links: 5e-7 there, falling like
 * h^4 as their frequencies; Timoshenko links, with shear and rho Iy items:
 * 8e-6, falling by about 5, the shear's h^2), the tilt items present
 * where listed and alike. */
static void fourbar_energies(const char *text)
{
    tf_model *m = read_case(text);
    tf_config *c = tf_config_alloc(m);
    tf_kin *k = tf_test_kin(m);
    tf_oop *w = NULL;
    tf_diag d;
    size_t nl = m->nlink * TF_ENERGY_NLINK, nj = m->njoint * TF_ENERGY_NJOINT;
    double *buf = calloc(12 * (nl + nj), sizeof *buf);
    tf_energy e[12];
    assert_non_null(buf);
    for (size_t i = 0; i < 12; i++) {
        e[i].link = buf + i * (nl + nj);
        e[i].joint = e[i].link + nl;
    }
    if (tf_oop_alloc(m, 0, &w, &d) != TF_OK) fail_msg("%s", d.msg);
    for (int a = 0; a < 2; a++) {
        if (tf_kin_at(k, a ? 70.0 : 0.0, c, &d) != TF_OK) fail_msg("%s", d.msg);
        double hz[4], ro;
        size_t nf = 0, nz = 0, n16 = 0, n32 = 0;
        if (tf_oop_run(w, c, 4, 0, 1e-13, NULL, 0, hz, 4, &nf, &nz, &d) != TF_OK) fail_msg("%s", d.msg);
        assert_int_equal(nf, 4);
        for (size_t i = 0; i < 4; i++)
            if (tf_oop_energy(w, hz[i], &e[i], &d) != TF_OK) fail_msg("%s", d.msg);
        if (tf_oop_fem_energy(m, c, 16, 4, NULL, e + 4, &n16, &ro, &d) != TF_OK ||
            tf_oop_fem_energy(m, c, 32, 4, NULL, e + 8, &n32, &ro, &d) != TF_OK)
            fail_msg("%s", d.msg);
        assert_int_equal(n16, 4);
        assert_int_equal(n32, 4);
        for (size_t i = 0; i < 4; i++) {
            const tf_energy *t = &e[i], *f16 = &e[4 + i], *f32 = &e[8 + i];
            assert_close(f32->freq_hz, hz[i], 1e-4, 0); /* Timoshenko: h^2 where shear matters */
            assert_int_equal(f32->multiplicity, 1);
            assert_int_equal(f32->preload, 0);
            assert_close(f16->strain, f16->kinetic, 1e-9, 0);
            assert_close(f32->strain, f32->kinetic, 1e-9, 0);
            double d16 = share_diff(m, t, f16), d32 = share_diff(m, t, f32);
            if (!(d32 < 2e-5 && d16 > 3 * d32))
                fail_msg("angle %d mode %zu: share differences %.3g at 16, %.3g at 32 elements", a ? 70 : 0, i + 1,
                         d16, d32);
            for (size_t j = 0; j < m->njoint; j++)
                for (int q = TF_ENERGY_TILT; q <= TF_ENERGY_TILT2; q++) {
                    double ft = f32->joint[TF_ENERGY_NJOINT * j + q] / f32->strain;
                    double tt = t->joint[TF_ENERGY_NJOINT * j + q] / t->strain;
                    assert_close(ft, tt, 0, 1e-4);
                    assert_true((ft > 0) == tf_energy_joint_listed_oop(m, j, q));
                }
        }
    }
    tf_oop_free(w);
    tf_kin_free(k);
    tf_config_free(c);
    tf_model_free(m);
    free(buf);
}

static void test_oopfemshape_fourbar_energies(void **state)
{
    (void)state;
    fourbar_energies(TILTED_FOURBAR("material, steel, 2.06e11, 7800\n"));
}

static void test_oopfemshape_fourbar_energies_timoshenko(void **state)
{
    (void)state;
    fourbar_energies(TILTED_FOURBAR("material, steel, 2.06e11, 7800, 7.9e10\n"));
}

/* Argument errors of the shapes and the energies: mode 0, a mode beyond
 * those found, a result of another mesh or without vectors, an energy
 * without its arrays. */
static void test_oopfemshape_errors(void **state)
{
    (void)state;
    tf_model *m = read_case(CANTILEVER("3.1e-9, 4.4e-8, 9.7e-9"));
    tf_config *c = tf_config_alloc(m);
    tf_config_reference(m, c);
    tf_shape_point p[NPTS];
    double hz, ro;
    tf_diag d;
    assert_int_equal(tf_oop_fem_shape(m, c, 4, 0, NULL, NPTS, p, &hz, &ro, &d), TF_ERR_USAGE);
    /* 4 elements of one link, clamped: 12 unknowns, 12 modes */
    assert_int_equal(tf_oop_fem_shape(m, c, 4, 13, NULL, NPTS, p, &hz, &ro, &d), TF_ERR_NUMERIC);
    tf_fem_opts o = { 4, 2, 0.0, 1, 1, NULL }; /* in plane the pin at A is a mechanism */
    tf_fem_result r;
    if (tf_fem_solve(m, c, &o, &r, &d) != TF_OK) fail_msg("%s", d.msg);
    assert_int_equal(tf_fem_shape_oop(m, c, &o, &r, 2, NPTS, p), TF_ERR_INTERNAL); /* beyond its modes */
    o.nel = 5; /* another mesh: another DOF count */
    assert_int_equal(tf_fem_shape_oop(m, c, &o, &r, 0, NPTS, p), TF_ERR_INTERNAL);
    o.want_vectors = 0;
    o.nel = 4;
    o.nzero = 0;
    tf_fem_result_clear(&r);
    if (tf_fem_solve_plane(m, c, &o, 1, &r, &d) != TF_OK) fail_msg("%s", d.msg);
    assert_int_equal(tf_fem_shape_oop(m, c, &o, &r, 0, NPTS, p), TF_ERR_INTERNAL); /* no vectors */
    double buf[TF_ENERGY_NLINK + 2 * TF_ENERGY_NJOINT];
    tf_energy e;
    memset(&e, 0, sizeof e);
    assert_int_equal(tf_fem_energy_oop(m, c, &o, &r, 0, 1.0, &e), TF_ERR_INTERNAL); /* no arrays */
    e.link = buf;
    e.joint = buf + TF_ENERGY_NLINK;
    assert_int_equal(tf_fem_energy_oop(m, c, &o, &r, 0, 1.0, &e), TF_ERR_INTERNAL); /* no vectors */
    tf_fem_result_clear(&r);
    tf_config_free(c);
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_oopfemshape_cantilever_bending),
        cmocka_unit_test(test_oopfemshape_cantilever_torsion),
        cmocka_unit_test(test_oopfemshape_fourbar_against_tmm),
        cmocka_unit_test(test_oopfemshape_fourbar_energies),
        cmocka_unit_test(test_oopfemshape_fourbar_energies_timoshenko),
        cmocka_unit_test(test_oopfemshape_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
