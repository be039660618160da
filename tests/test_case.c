/* Unit tests of case.c: reading case files (docs/case-format.md). */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tmfreq/case.h"

#define TEST_PI 3.14159265358979323846

/* A minimal valid model: a free beam, 5 lines. */
#define MINI                                                                                       \
    "material, m, 2.1e11, 7850\n"                                                                  \
    "section, s, 1e-4, 1e-9\n"                                                                     \
    "joint, A, 0, 0\n"                                                                             \
    "joint, B, 1, 0\n"                                                                             \
    "link, l, A, B, m, s\n"

/* The four-bar of docs/case-format.md (testutil.h). */
#define FOURBAR TF_TEST_FOURBAR

typedef struct {
    const char *text;
    tf_status st;
    long line;
    const char *msg;
} bad_case;

static const bad_case bad[] = {
    /* record syntax */
    {"foo, 1\n" MINI, TF_ERR_CASE, 1, "unknown record 'foo'"},
    {MINI "Joint, C, 0, 1\n", TF_ERR_CASE, 6, "unknown record 'Joint'"},
    {MINI ", joint, C\n", TF_ERR_CASE, 6, "record type) is empty"},
    {MINI "joint, C, 1\n", TF_ERR_CASE, 6, "wrong number of fields: joint record has 2"},
    {MINI "joint, C, 1, 2, 3, 4, 5\n", TF_ERR_CASE, 6, "wrong number of fields"},
    {MINI "link, l2, A, B, m\n", TF_ERR_CASE, 6, "wrong number of fields"},
    {MINI "slider, A\n", TF_ERR_CASE, 6, "wrong number of fields"},
    {MINI "modes\n", TF_ERR_CASE, 6, "wrong number of fields"},
    {MINI "sweep, 0, 360, 5, 1\n", TF_ERR_CASE, 6, "wrong number of fields"},
    {MINI "title\n", TF_ERR_CASE, 6, "wrong number of fields"},
    {MINI "ground\n", TF_ERR_CASE, 6, "wrong number of fields"},
    /* CSV */
    {MINI "title, \"abc\n", TF_ERR_CASE, 6, "unterminated quoted field"},
    {MINI "title, \"a\nb\"\n", TF_ERR_CASE, 6, "unterminated quoted field"},
    {MINI "title, ab\"c\"\n", TF_ERR_CASE, 6, "misplaced quote"},
    {MINI "title, \"ab\"c\n", TF_ERR_CASE, 6, "misplaced quote"},
    {MINI "title, a\rjoint, C, 0, 0\n", TF_ERR_CASE, 6, "carriage return inside the line"},
    /* numbers */
    {MINI "joint, C, abc, 0\n", TF_ERR_CASE, 6, "joint 'C': x 'abc' is not a"},
    {MINI "joint, C, 0, inf\n", TF_ERR_CASE, 6, "joint 'C': y 'inf' is not a"},
    {MINI "joint, C, nan, 0\n", TF_ERR_CASE, 6, "x 'nan' is not a"},
    {MINI "joint, C, 0x1p3, 0\n", TF_ERR_CASE, 6, "x '0x1p3' is not a"},
    {MINI "joint, C, 0x10, 0\n", TF_ERR_CASE, 6, "is not a"},
    {MINI "joint, C, 1e999, 0\n", TF_ERR_CASE, 6, "x '1e999' is out of the range"},
    {MINI "joint, C, -1e400, 0\n", TF_ERR_CASE, 6, "out of the range"},
    {MINI "joint, C, 1.5.2, 0\n", TF_ERR_CASE, 6, "is not a"},
    {MINI "joint, C, 1e, 0\n", TF_ERR_CASE, 6, "is not a"},
    {MINI "joint, C, 1 000, 0\n", TF_ERR_CASE, 6, "is not a"},
    {MINI "joint, C, , 0\n", TF_ERR_CASE, 6, "joint 'C': x is missing"},
    {MINI "joint, C, 0, 1, 2kg\n", TF_ERR_CASE, 6, "mass '2kg' is not a"},
    /* physical values */
    {"material, m, -2.1e11, 7850\n", TF_ERR_CASE, 1, "material 'm': E must be positive, got -2.1e11"},
    {"material, m, 0, 7850\n", TF_ERR_CASE, 1, "E must be positive"},
    {"material, m, 2.1e11, 0\n", TF_ERR_CASE, 1, "rho must be positive"},
    {"material, m, 2.1e11, 7850, -8e10\n", TF_ERR_CASE, 1, "G must be positive"},
    {"section, s, 0, 1e-9\n", TF_ERR_CASE, 1, "section 's': A must be positive"},
    {"section, s, 1e-4, -1e-9\n", TF_ERR_CASE, 1, "I must be positive"},
    {"section, s, 1e-4, 1e-9, 0\n", TF_ERR_CASE, 1, "k must be positive"},
    {MINI "joint, C, 0, 1, -0.5\n", TF_ERR_CASE, 6, "joint 'C': mass must not be negative"},
    {MINI "joint, C, 0, 1, 0.5, -1e-3\n", TF_ERR_CASE, 6, "inertia must not be negative"},
    {MINI "spring, A, -1, 0\n", TF_ERR_CASE, 6, "spring 'A': kx must not be negative"},
    {MINI "spring, A, 1, -2\n", TF_ERR_CASE, 6, "ky must not be negative"},
    {MINI "spring, A, 1, 2, -3\n", TF_ERR_CASE, 6, "kt must not be negative"},
    {MINI "ground, A\ndrive, l, A, -5\n", TF_ERR_CASE, 7, "drive: stiffness must not be negative"},
    /* names */
    {MINI "joint, a b, 0, 0\n", TF_ERR_CASE, 6, "invalid NAME 'a b'"},
    {MINI "joint, \"A,1\", 0, 0\n", TF_ERR_CASE, 6, "invalid NAME 'A,1'"},
    {MINI "joint, A, 3, 3\n", TF_ERR_CASE, 6, "duplicate joint 'A' (first defined on line 3)"},
    {MINI "link, l, B, A, m, s\n", TF_ERR_CASE, 6, "duplicate link 'l' (first defined on line 5)"},
    {MINI "material, m, 1e9, 1000\n", TF_ERR_CASE, 6, "duplicate material 'm' (first defined on line 1)"},
    {MINI "section, s, 1e-4, 1e-9\n", TF_ERR_CASE, 6, "duplicate section 's' (first defined on line 2)"},
    {MINI "link, l2, A, X, m, s\n", TF_ERR_CASE, 6, "unknown joint 'X' in link 'l2'"},
    {MINI "link, l2, X, A, m, s\n", TF_ERR_CASE, 6, "unknown joint 'X' in link 'l2'"},
    {MINI "link, l2, A, B, alu, s\n", TF_ERR_CASE, 6, "unknown material 'alu' in link 'l2'"},
    {MINI "link, l2, A, B, m, tube\n", TF_ERR_CASE, 6, "unknown section 'tube' in link 'l2'"},
    {MINI "link, l2, A, B, m, \n", TF_ERR_CASE, 6, "wrong number of fields"},
    {MINI "link, l2, A, , m, s\n", TF_ERR_CASE, 6, "link 'l2': JOINT_B is missing"},
    {MINI "ground, X\n", TF_ERR_CASE, 6, "unknown joint 'X' in ground"},
    {MINI "ground, A, , B\n", TF_ERR_CASE, 6, "ground: empty joint name in field 3"},
    {MINI "slider, X, 30\n", TF_ERR_CASE, 6, "unknown joint 'X' in slider"},
    {MINI "spring, X, 1, 1\n", TF_ERR_CASE, 6, "unknown joint 'X' in spring"},
    {MINI "ground, A\ndrive, crank, A\n", TF_ERR_CASE, 7, "unknown link 'crank' in drive"},
    {MINI "drive, l, X\n", TF_ERR_CASE, 6, "unknown joint 'X' in drive"},
    {MINI "slider, B, 30\nslider, B, 40\n", TF_ERR_CASE, 7, "second slider record for joint 'B' (the first is on line 6)"},
    {MINI "spring, B, 1, 1\nspring, B, 2, 2\n", TF_ERR_CASE, 7, "second spring record for joint 'B'"},
    /* links */
    {MINI "link, l2, A, A, m, s\n", TF_ERR_CASE, 6, "link 'l2' goes from joint 'A' to itself"},
    {MINI "link, l2, A, B, m, s, weld\n", TF_ERR_CASE, 6, "link 'l2': END_A must be 'pin' or 'fixed', got 'weld'"},
    {MINI "link, l2, A, B, m, s, pin, Fixed\n", TF_ERR_CASE, 6, "END_B must be 'pin' or 'fixed'"},
    {MINI "joint, C, 0, 0\nlink, l2, A, C, m, s\n", TF_ERR_CASE, 7, "link 'l2' has zero length"},
    /* singletons */
    {"title, a\ntitle, b\n" MINI, TF_ERR_CASE, 2, "second title record (the first is on line 1)"},
    {MINI "ground, A\ndrive, l, A\ndrive, l, A, 100\n", TF_ERR_CASE, 8, "second drive record (the first is on line 7)"},
    {MINI "angle, 30\nangle, 40\n", TF_ERR_CASE, 7, "second angle record"},
    {MINI "sweep, 0, 360, 5\nsweep, 0, 90, 1\n", TF_ERR_CASE, 7, "second sweep record"},
    {MINI "modes, 3\nmodes, 4\n", TF_ERR_CASE, 7, "second modes record (the first is on line 6)"},
    {MINI "modes, 0\n", TF_ERR_CASE, 6, "modes: N must be a positive integer"},
    {MINI "modes, 2.5\n", TF_ERR_CASE, 6, "modes: N '2.5' is not a positive integer"},
    {MINI "modes, -3\n", TF_ERR_CASE, 6, "is not a positive integer"},
    {MINI "modes, +3\n", TF_ERR_CASE, 6, "is not a positive integer"},
    {MINI "modes, 99999999999999999999999\n", TF_ERR_CASE, 6, "is too large"},
    {MINI "sweep, 0, 360, 0\n", TF_ERR_CASE, 6, "sweep: STEP must not be zero"},
    {MINI "sweep, 0, 360, -5\n", TF_ERR_CASE, 6, "sweep: STEP -5 moves away from TO"},
    {MINI "sweep, 360, 0, 5\n", TF_ERR_CASE, 6, "moves away from TO"},
    {MINI "sweep, 10, 10, 0\n", TF_ERR_CASE, 6, "STEP must not be zero"},
    {MINI "angle, inf\n", TF_ERR_CASE, 6, "angle: DEG 'inf' is not a"},
    /* whole model */
    {MINI "drive, l, A\n", TF_ERR_CASE, 6, "drive joint 'A' is not a ground joint"},
    {MINI "joint, C, 2, 0\nground, C\ndrive, l, C\n", TF_ERR_CASE, 8, "drive joint 'C' is not an end of the crank 'l'"},
    {MINI "ground, A\nslider, A, 30\n", TF_ERR_CASE, 7, "slider at ground joint 'A'"},
    {"slider, A, 30\n" MINI "ground, A\n", TF_ERR_CASE, 1, "slider at ground joint 'A'"},
    {"material, m, 2.1e11, 7850\nsection, s, 1e-4, 1e-9\njoint, A, 0, 0\n", TF_ERR_CASE, 0,
     "nothing elastic: the case has no link"},
    {"", TF_ERR_CASE, 0, "nothing elastic"},
    {"# only a comment\n\n", TF_ERR_CASE, 0, "nothing elastic"},
    /* forward references report the referring record's line */
    {"link, l0, A, Z, m, s\n" MINI, TF_ERR_CASE, 1, "unknown joint 'Z' in link 'l0'"},
    {"drive, l, A\n" MINI, TF_ERR_CASE, 1, "drive joint 'A' is not a ground joint"},
    /* the first error in the file wins over later reference errors */
    {"link, l2, A, Z, m, s\n" MINI "joint, C, x, 0\n", TF_ERR_CASE, 7, "x 'x' is not a"},
    /* out-of-plane data */
    {"section, s, 1e-4, 1e-9, , 2e-9\n" MINI, TF_ERR_CASE, 1, "section 's': the out-of-plane data are Iy and J "
     "together (and optionally Ip): Iy given without J"},
    {"section, s, 1e-4, 1e-9, , , 2e-9\n", TF_ERR_CASE, 1, "J given without Iy"},
    {"section, s, 1e-4, 1e-9, , , , 2e-9\n", TF_ERR_CASE, 1, "Ip given without Iy and J"},
    {"section, s, 1e-4, 1e-9, , 0, 1e-9\n", TF_ERR_CASE, 1, "section 's': Iy must be positive"},
    {"section, s, 1e-4, 1e-9, , 1e-9, 1e-9, -1\n", TF_ERR_CASE, 1, "Ip must be positive"},
    {"section, s, 1e-4, 1e-9, , 1e-9, 1e-9, 1, 2\n", TF_ERR_CASE, 1, "wrong number of fields"},
    {"rect, r, 0.01\n", TF_ERR_CASE, 1, "wrong number of fields: rect record has 2"},
    {"rect, r, 0.01, -1\n", TF_ERR_CASE, 1, "rect 'r': b must be positive"},
    {"rect, r, 0.01, 0.02, 0\n", TF_ERR_CASE, 1, "rect 'r': k must be positive"},
    {"round, r, 0\n", TF_ERR_CASE, 1, "round 'r': d must be positive"},
    {"tube, t, 0.02, 0\n", TF_ERR_CASE, 1, "tube 't': t must be positive"},
    {"tube, t, 0.02, 0.0101\n", TF_ERR_CASE, 1, "tube 't': the wall t = 0.0101 is thicker than half the diameter"},
    {"tube, t, 0.02\n", TF_ERR_CASE, 1, "wrong number of fields"},
    {MINI "rect, s, 0.01, 0.01\n", TF_ERR_CASE, 6, "duplicate section 's' (first defined on line 2)"},
    {"round, s, 0.01\n" MINI, TF_ERR_CASE, 3, "duplicate section 's' (first defined on line 1)"},
    {MINI "tilt, A, 0\n", TF_ERR_CASE, 6, "tilt 'A': k must be positive"},
    {MINI "tilt, A, 1, -1\n", TF_ERR_CASE, 6, "tilt 'A': k2 must be positive"},
    {MINI "tilt, X, 1\n", TF_ERR_CASE, 6, "unknown joint 'X' in tilt"},
    {MINI "tilt, A, 1\ntilt, A, 2\n", TF_ERR_CASE, 7, "second tilt record for joint 'A' (the first is on line 6)"},
    {MINI "tilt, A\n", TF_ERR_CASE, 6, "wrong number of fields"},
    /* binary garbage */
    {"\x01\x02\xff\xfe,\x80\n", TF_ERR_CASE, 1, "unknown record '\\x01\\x02\\xff\\xfe'"},
};

static void test_case_rejects_each_broken_input_with_its_line_and_message(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        tf_model *m = (tf_model *)1;
        tf_diag d;
        tf_status st;
        memset(&d, 0, sizeof d);
        d.line = -7;
        st = tf_case_read_string(bad[i].text, &m, &d);
        if (st != bad[i].st || d.line != bad[i].line || !strstr(d.msg, bad[i].msg) || m != NULL)
            fail_msg("bad case %zu: status %d line %ld msg '%s'; expected status %d line %ld msg '%s'", i, (int)st,
                     d.line, d.msg, (int)bad[i].st, bad[i].line, bad[i].msg);
    }
    assert_true(sizeof bad / sizeof bad[0] >= 30);
}

static void test_case_reads_the_documented_four_bar_exactly(void **state)
{
    tf_model *m;
    const tf_joint *j;
    (void)state;

    m = tf_test_read_string(FOURBAR);
    assert_string_equal(m->title, "Four-bar linkage (steel crank, coupler, rocker)");
    assert_int_equal(m->nmat, 1);
    assert_string_equal(m->mat[0].name, "steel");
    assert_true(m->mat[0].E == 2.06e11);
    assert_true(m->mat[0].rho == 7800);
    assert_int_equal(m->mat[0].has_G, 0);
    assert_int_equal(m->mat[0].line, 2);
    assert_int_equal(m->nsec, 1);
    assert_true(m->sec[0].A == 1.0e-4);
    assert_true(m->sec[0].I == 8.33e-10);
    assert_int_equal(m->sec[0].has_k, 0);
    assert_int_equal(m->njoint, 4);
    j = &m->joint[tf_model_find_joint(m, "B")];
    assert_true(j->x == 0.26 && j->y == 0.10 && j->mass == 0.02 && j->inertia == 0);
    assert_int_equal(j->line, 6);
    assert_int_equal(j->ground, 0);
    assert_int_equal(m->joint[tf_model_find_joint(m, "O2")].ground, 1);
    assert_int_equal(m->joint[tf_model_find_joint(m, "O2")].ground_line, 8);
    assert_int_equal(m->joint[tf_model_find_joint(m, "O4")].ground, 1);
    assert_int_equal(m->nlink, 3);
    assert_string_equal(m->link[0].name, "crank");
    assert_int_equal(m->link[0].joint[0], tf_model_find_joint(m, "O2"));
    assert_int_equal(m->link[0].joint[1], tf_model_find_joint(m, "A"));
    assert_int_equal(m->link[0].end[0], TF_END_FIXED);
    assert_int_equal(m->link[0].end[1], TF_END_PIN);
    assert_int_equal(m->link[1].end[0], TF_END_PIN);
    assert_int_equal(m->link[1].end[1], TF_END_PIN);
    assert_int_equal(m->link[2].line, 11);
    assert_int_equal(m->drive.present, 1);
    assert_int_equal(m->drive.link, 0);
    assert_int_equal(m->drive.joint, tf_model_find_joint(m, "O2"));
    assert_int_equal(m->drive.end, 0);
    assert_int_equal(m->drive.has_stiffness, 0);
    assert_int_equal(m->drive.line, 12);
    assert_int_equal(m->has_modes, 1);
    assert_int_equal(m->modes, 5);
    assert_int_equal(m->has_sweep, 1);
    assert_true(m->sweep_from == 0 && m->sweep_to == 360 && m->sweep_step == 5);
    assert_int_equal(m->sweep_line, 14);
    assert_int_equal(m->has_angle, 0);
    assert_int_equal(m->nwarn, 0);
    assert_close(tf_model_link_length(m, 0), 0.05, 1e-15, 0);
    tf_model_free(m);
}

/* cases/fourbar.csv, read from a path, is the documented four-bar: the same
 * records, value for value (its comment header aside). */
static void test_case_bundled_four_bar_is_the_documented_one(void **state)
{
    tf_model *a, *b;
    size_t i;
    (void)state;

    a = tf_test_read_string(FOURBAR);
    b = tf_test_read_path(TF_SRC("cases/fourbar.csv"));
    assert_string_equal(a->title, b->title);
    assert_int_equal(a->nmat, b->nmat);
    assert_true(a->mat[0].E == b->mat[0].E && a->mat[0].rho == b->mat[0].rho);
    assert_int_equal(a->nsec, b->nsec);
    assert_true(a->sec[0].A == b->sec[0].A && a->sec[0].I == b->sec[0].I);
    assert_int_equal(a->njoint, b->njoint);
    for (i = 0; i < a->njoint; i++) {
        const tf_joint *ja = &a->joint[i], *jb = &b->joint[tf_model_find_joint(b, ja->name)];
        assert_true(ja->x == jb->x && ja->y == jb->y && ja->mass == jb->mass && ja->inertia == jb->inertia);
        assert_int_equal(ja->ground, jb->ground);
    }
    assert_int_equal(a->nlink, b->nlink);
    for (i = 0; i < a->nlink; i++) {
        assert_string_equal(a->link[i].name, b->link[i].name);
        assert_string_equal(a->joint[a->link[i].joint[0]].name, b->joint[b->link[i].joint[0]].name);
        assert_string_equal(a->joint[a->link[i].joint[1]].name, b->joint[b->link[i].joint[1]].name);
        assert_int_equal(a->link[i].end[0], b->link[i].end[0]);
        assert_int_equal(a->link[i].end[1], b->link[i].end[1]);
    }
    assert_int_equal(b->drive.present, 1);
    assert_int_equal(a->drive.link, b->drive.link);
    assert_int_equal(a->drive.has_stiffness, b->drive.has_stiffness);
    assert_int_equal(a->modes, b->modes);
    assert_true(a->sweep_from == b->sweep_from && a->sweep_to == b->sweep_to && a->sweep_step == b->sweep_step);
    assert_int_equal(b->has_angle, 0);
    assert_int_equal(b->nwarn, 0);
    tf_model_free(a);
    tf_model_free(b);
}

static void test_case_reads_every_optional_field_with_non_round_values(void **state)
{
    static const char text[] =
        "material, steel, 2.385e11, 7812.5, 8.07e10\n"
        "material, alu, 7.03e10, 2712.3\n"
        "section, tube, 3.14e-4, 7.854e-9, 0.5307\n"
        "section, rod, 1.23e-4, 4.56e-10\n"
        "joint, O, -0.125, 0.0375\n"
        "joint, P, 0.731, -0.0412, 0.0183, 2.71e-5\n"
        "joint, Q, 1.4142, 0.3333, , 1.7e-6\n"
        "ground, O\n"
        "slider, Q, 37.5\n"
        "spring, P, 1234.5, 678.25, 9.75\n"
        "spring, Q, 0, 1.5e3\n"
        "link, a, O, P, steel, tube, fixed, fixed\n"
        "link, b, P, Q, alu, rod, fixed\n"
        "drive, a, O, 4.75e3\n"
        "angle, -12.75\n"
        "sweep, 350, -10, -2.5\n"
        "modes, 17\n";
    tf_model *m;
    const tf_joint *p, *q;
    (void)state;

    m = tf_test_read_string(text);
    assert_null(m->title);
    assert_true(m->mat[0].E == 2.385e11 && m->mat[0].rho == 7812.5 && m->mat[0].G == 8.07e10);
    assert_int_equal(m->mat[0].has_G, 1);
    assert_int_equal(m->mat[1].has_G, 0);
    assert_true(m->mat[1].E == 7.03e10 && m->mat[1].rho == 2712.3);
    assert_true(m->sec[0].A == 3.14e-4 && m->sec[0].I == 7.854e-9 && m->sec[0].k == 0.5307);
    assert_int_equal(m->sec[0].has_k, 1);
    assert_int_equal(m->sec[1].has_k, 0);
    assert_close(m->sec[1].k, 5.0 / 6.0, 1e-15, 0);
    p = &m->joint[1];
    q = &m->joint[2];
    assert_true(m->joint[0].x == -0.125 && m->joint[0].y == 0.0375);
    assert_true(p->x == 0.731 && p->y == -0.0412 && p->mass == 0.0183 && p->inertia == 2.71e-5);
    assert_true(q->mass == 0 && q->inertia == 1.7e-6);
    assert_int_equal(q->slider, 1);
    assert_true(q->guide_deg == 37.5);
    assert_int_equal(q->slider_line, 9);
    assert_int_equal(p->has_spring, 1);
    assert_true(p->kx == 1234.5 && p->ky == 678.25 && p->kt == 9.75);
    assert_int_equal(p->spring_line, 10);
    assert_int_equal(q->has_spring, 1);
    assert_true(q->kx == 0 && q->ky == 1.5e3 && q->kt == 0);
    assert_int_equal(m->link[1].mat, 1);
    assert_int_equal(m->link[1].sec, 1);
    assert_int_equal(m->link[1].end[0], TF_END_FIXED);
    assert_int_equal(m->link[1].end[1], TF_END_PIN);
    assert_int_equal(m->drive.has_stiffness, 1);
    assert_true(m->drive.stiffness == 4.75e3);
    assert_true(m->has_angle && m->angle_deg == -12.75);
    assert_int_equal(m->angle_line, 15);
    assert_true(m->sweep_from == 350 && m->sweep_to == -10 && m->sweep_step == -2.5);
    assert_int_equal(m->modes, 17);
    assert_close(tf_model_link_length(m, 0), 0.8596101965425956, 1e-14, 0); /* hypot(0.856, 0.0787) */
    tf_model_free(m);
}

/* Geometry and crank angles are also kept to long double precision (the
 * kinematics near a dead centre need them); the doubles are unchanged. */
static void test_case_keeps_geometry_and_angles_in_long_double(void **state)
{
    static const char text[] =
        "material, steel, 2.1e11, 7850\n"
        "section, rod, 1e-4, 1e-9\n"
        "joint, O, 0.1, -0.3\n"
        "joint, P, 0.06488396433217744, 0.05444411054044988\n"
        "joint, Q, 0.29730000000000000001, 0.7\n"
        "ground, O\n"
        "slider, Q, 30.1\n"
        "link, a, O, P, steel, rod\n"
        "link, b, P, Q, steel, rod\n"
        "drive, a, O\n"
        "angle, 127.52560053998027303\n"
        "sweep, 0.1, 120.3, 0.7\n";
    tf_model *m;
    int i;
    (void)state;

    TF_SKIP_UNLESS_WIDE_LONG_DOUBLE();
    m = tf_test_read_string(text);
    {
        const char *s[] = { "0.1", "-0.3", "0.06488396433217744", "0.05444411054044988",
                            "0.29730000000000000001", "0.7" };
        for (i = 0; i < 6; i++) {
            const tf_joint *j = &m->joint[i / 2];
            double v = i % 2 ? j->y : j->x;
            long double ve = i % 2 ? j->ye : j->xe;
            assert_true(v == strtod(s[i], NULL));
            assert_true(ve == strtold(s[i], NULL));
            assert_true(tf_model_ext(v, ve) == ve);
        }
    }
    /* 0.1 is not a double: the long double is nearer to it */
    assert_true(fabsl(m->joint[0].xe - 0.1L) < fabsl((long double)m->joint[0].x - 0.1L));
    /* the digits after the 17th reach the long double */
    assert_true(m->joint[2].xe != (long double)m->joint[2].x);
    assert_true(m->angle_deg == 127.52560053998027303 && m->angle_deg_e == 127.52560053998027303L);
    assert_true(m->angle_deg_e != (long double)m->angle_deg);
    assert_true(m->joint[2].guide_deg == 30.1 && m->joint[2].guide_deg_e == 30.1L);
    assert_true(m->sweep_from_e == 0.1L && m->sweep_to_e == 120.3L && m->sweep_step_e == 0.7L);
    /* a field changed by hand: its stale long double companion is ignored */
    m->joint[1].x = 0.25;
    assert_true(tf_model_ext(m->joint[1].x, m->joint[1].xe) == 0.25L);
    tf_model_free(m);
}

static void test_case_ignores_comments_blanks_spaces_and_reads_quoted_fields(void **state)
{
    static const char text[] =
        "\xEF\xBB\xBF# a comment with an unbalanced \"quote, and commas,,,\r\n"
        "\r\n"
        "   \t  \n"
        ",,,,\n"
        "  # indented comment\n"
        "\"#quoted comment\", 1, 2\n"
        "title,  \"Frame, welded\" , \"5\"\" pipe\",  rev. 2  \n"
        "  material  ,\"steel\",  2.06e11 ,7800,,,\r\n"
        "section,\" rod \",1e-4,8.33e-10,\n"
        "joint,A,\t0.5\t,0\n"
        "joint, B, \"1.5\", 0, \"\", \"\"\n"
        "link, \"ab\", A, B, steel, rod, \"fixed\", \n"
        "\"modes\", 3\n"
        "# last line without a newline\n"
        "angle, 30";
    tf_model *m;
    (void)state;

    m = tf_test_read_string(text);
    assert_string_equal(m->title, "Frame, welded, 5\" pipe, rev. 2");
    assert_string_equal(m->mat[0].name, "steel");
    assert_true(m->mat[0].E == 2.06e11 && m->mat[0].rho == 7800);
    assert_int_equal(m->mat[0].has_G, 0);
    assert_int_equal(m->mat[0].line, 8);
    assert_string_equal(m->sec[0].name, "rod");
    assert_true(m->joint[0].x == 0.5);
    assert_true(m->joint[1].x == 1.5 && m->joint[1].mass == 0);
    assert_string_equal(m->link[0].name, "ab");
    assert_int_equal(m->link[0].line, 12);
    assert_int_equal(m->link[0].end[0], TF_END_FIXED);
    assert_int_equal(m->link[0].end[1], TF_END_PIN);
    assert_int_equal(m->modes, 3);
    assert_true(m->angle_deg == 30);
    assert_int_equal(m->angle_line, 15);
    tf_model_free(m);
}

static void test_case_resolves_forward_references(void **state)
{
    static const char text[] =
        "drive, crank, O2, 250\n"
        "ground, O4\n"
        "link, crank, O2, A, steel, rod\n"
        "slider, B, 10\n"
        "link, coupler, A, B, steel, rod\n"
        "spring, A, 5, 6, 7\n"
        "ground, O2\n"
        "link, rocker, B, O4, steel, rod\n"
        "joint, O2, 0, 0\n"
        "joint, A, 0.05, 0\n"
        "joint, B, 0.26, 0.1\n"
        "joint, O4, 0.25, 0\n"
        "material, steel, 2.06e11, 7800\n"
        "section, rod, 1e-4, 8.33e-10\n";
    tf_model *m;
    (void)state;

    m = tf_test_read_string(text);
    assert_int_equal(m->drive.link, tf_model_find_link(m, "crank"));
    assert_int_equal(m->drive.joint, tf_model_find_joint(m, "O2"));
    assert_int_equal(m->drive.line, 1);
    assert_int_equal(m->link[1].joint[0], 1);
    assert_int_equal(m->link[1].joint[1], 2);
    assert_int_equal(m->link[2].mat, 0);
    assert_int_equal(m->joint[0].ground, 1);
    assert_int_equal(m->joint[0].ground_line, 7);
    assert_int_equal(m->joint[3].ground_line, 2);
    assert_int_equal(m->joint[2].slider, 1);
    assert_true(m->joint[1].kt == 7);
    tf_model_free(m);
}

/* Sections from dimensions against closed forms, and the rectangle's torsion
 * constant against 30-digit sums of its series (mpmath, scripts/refs/oop_ref.py
 * rect): J / (a c^3) for a / c = 1, 2, 10, and the thin-strip limit
 * J -> (a c^3 / 3) (1 - 0.630247 c / a). */
static void test_case_derives_sections_from_dimensions(void **state)
{
    (void)state;
    tf_model *m = NULL;
    tf_diag d;
    const char *text = "material, m, 2.1e11, 7850\n"
                       "rect, sq, 0.01, 0.01\n"
                       "rect, flat, 0.0254, 0.00254, 0.9\n"
                       "round, rd, 0.02\n"
                       "tube, tb, 0.02, 0.002\n"
                       "section, s, 1e-4, 1e-9, , 2e-9, 3e-9\n"
                       "section, p, 1e-4, 1e-9, , 2e-9, 3e-9, 4e-9\n"
                       "section, plain, 1e-4, 1e-9\n"
                       "joint, A, 0, 0\njoint, B, 1, 0\n"
                       "link, l, A, B, m, plain\n";
    memset(&d, 0, sizeof d);
    assert_int_equal(tf_case_read_string(text, &m, &d), TF_OK);
    const tf_section *sq = &m->sec[0], *fl = &m->sec[1], *rd = &m->sec[2], *tb = &m->sec[3];
    assert_true(sq->has_oop && fl->has_oop && rd->has_oop && tb->has_oop);
    assert_true(m->sec[4].has_oop && m->sec[5].has_oop && !m->sec[6].has_oop);
    assert_close(sq->A, 1e-4, 1e-15, 0);
    assert_close(sq->I, 1e-8 / 12, 1e-15, 0);
    assert_close(sq->Iy, 1e-8 / 12, 1e-15, 0);
    assert_close(sq->J, 0.140577014955153707784876793923e-8, 1e-14, 0);
    assert_close(sq->Ip, 2e-8 / 12, 1e-15, 0);
    assert_false(sq->has_k);
    /* h = 25.4 mm in the plane, b = 2.54 mm out of it: a / c = 10 */
    assert_close(fl->I, 0.00254 * pow(0.0254, 3) / 12, 1e-15, 0);
    assert_close(fl->Iy, 0.0254 * pow(0.00254, 3) / 12, 1e-15, 0);
    assert_close(fl->J, 3.12325037457205398247568252454 * 0.0254 * pow(0.00254, 3) / 10.0, 1e-14, 0);
    assert_true(fl->has_k && fl->k == 0.9);
    assert_close(tf_section_rect_J(2.0, 1.0), 0.457363354239141504662435594246, 1e-14, 0);
    assert_close(tf_section_rect_J(1.0, 2.0), 0.457363354239141504662435594246, 1e-14, 0);
    assert_close(tf_section_rect_J(1000.0, 1.0), 1000.0 / 3.0 * (1.0 - 0.630248876283867 / 1000.0), 1e-9, 0);
    assert_true(isnan(tf_section_rect_J(0.0, 1.0)));
    assert_close(rd->A, TEST_PI * 1e-4, 1e-15, 0);
    assert_close(rd->I, TEST_PI * 1.6e-7 / 64, 1e-15, 0);
    assert_true(rd->Iy == rd->I && rd->J == 2 * rd->I && rd->Ip == 2 * rd->I);
    assert_close(tb->A, TEST_PI / 4 * (4e-4 - 2.56e-4), 1e-14, 0);
    assert_close(tb->I, TEST_PI / 64 * (1.6e-7 - 0.65536e-7), 1e-14, 0);
    assert_true(tb->J == 2 * tb->I && tb->Ip == 2 * tb->I);
    assert_close(m->sec[4].Ip, 1e-9 + 2e-9, 1e-15, 0); /* default I + Iy */
    assert_true(m->sec[5].Ip == 4e-9);
    assert_false(tf_model_has_oop(m)); /* the link uses `plain` */
    tf_model_free(m);
    m = NULL;
    assert_int_equal(tf_case_read_string("material, m, 2.1e11, 7850, 8e10\nround, rd, 0.02\n"
                                         "section, plain, 1e-4, 1e-9\n"
                                         "joint, A, 0, 0\njoint, B, 1, 0\nlink, l, A, B, m, rd\n",
                                         &m, &d), TF_OK);
    assert_true(tf_model_has_oop(m)); /* `plain` is used by no link */
    int assumed = 1;
    assert_true(tf_model_torsion_G(m, 0, &assumed) == 8e10 && assumed == 0);
    m->mat[0].has_G = 0;
    assert_close(tf_model_torsion_G(m, 0, &assumed), 2.1e11 / 2.6, 1e-15, 0);
    assert_int_equal(assumed, 1);
    tf_model_free(m);
}

/* tilt: stiffnesses read (k2 defaults to k); a joint whose ends form a
 * single rotation group warns, ground and slider joints and joints with
 * several groups do not. */
static void test_case_reads_tilt_and_warns_where_it_has_no_effect(void **state)
{
    (void)state;
    tf_model *m = NULL;
    tf_diag d;
    const char *text = "material, m, 2.1e11, 7850\nrect, s, 0.01, 0.01\n"
                       "joint, O, 0, 0\njoint, A, 1, 0\njoint, B, 2, 0\njoint, C, 2, 1\n"
                       "ground, O\n"
                       "link, a, O, A, m, s, pin, fixed\n"
                       "link, b, A, B, m, s, fixed, pin\n"
                       "link, c, B, C, m, s\n"
                       "tilt, O, 100\n"     /* line 11: ground */
                       "tilt, A, 200, 300\n" /* line 12: A's ends are welded: warning */
                       "tilt, B, 400\n"     /* line 13: two pin ends */
                       "tilt, C, 500\n";    /* line 14: a tip, one pin end: warning */
    memset(&d, 0, sizeof d);
    assert_int_equal(tf_case_read_string(text, &m, &d), TF_OK);
    assert_true(m->joint[0].has_tilt && m->joint[0].tilt[0] == 100 && m->joint[0].tilt[1] == 100);
    assert_true(m->joint[1].tilt[0] == 200 && m->joint[1].tilt[1] == 300 && m->joint[1].tilt_line == 12);
    assert_int_equal(tf_model_tilt_groups(m, 1), 1);
    assert_int_equal(tf_model_tilt_groups(m, 2), 2);
    assert_int_equal(m->nwarn, 2);
    assert_int_equal(m->warn_line[0], 12);
    assert_non_null(strstr(m->warn[0], "tilt at joint 'A' has no effect"));
    assert_int_equal(m->warn_line[1], 14);
    tf_model_free(m);
}

static void test_case_collects_warnings_with_their_lines_in_order(void **state)
{
    static const char text[] =
        "material, m, 2.1e11, 7850\n"                /* 1 */
        "section, s, 1e-4, 1e-9\n"                   /* 2 */
        "joint, G, 0, 0, 0.5\n"                      /* 3: mass at ground */
        "joint, P, 1, 0, 0.1, 0.002\n"               /* 4: inertia, no fixed end */
        "joint, Q, 2, 0\n"                           /* 5 */
        "joint, lonely, 5, 5\n"                      /* 6: on no link */
        "ground, G\n"                                /* 7 */
        "ground, G\n"                                /* 8: ground twice */
        "spring, G, 1, 1\n"                          /* 9: spring at ground */
        "spring, Q, 1, 1, 3\n"                       /* 10: kt, no fixed end */
        "link, a, G, P, m, s\n"                      /* 11 */
        "link, b, P, Q, m, s\n";                     /* 12 */
    static const long lines[] = {3, 4, 6, 8, 9, 10};
    static const char *const msgs[] = {
        "joint 'G' is a ground joint: its mass has no effect",
        "joint 'P' has no fixed end: its rotary inertia is ignored",
        "joint 'lonely' is on no link: ignored",
        "joint 'G' is listed as ground twice (lines 7 and 8)",
        "spring at ground joint 'G' has no effect",
        "joint 'Q' has no fixed end: the spring's kt is ignored",
    };
    tf_model *m;
    (void)state;

    m = tf_test_read_string(text);
    assert_int_equal(m->nwarn, 6);
    for (size_t i = 0; i < 6; i++) {
        assert_int_equal(m->warn_line[i], lines[i]);
        assert_non_null(strstr(m->warn[i], msgs[i]));
    }
    tf_model_free(m);
}

static void test_case_warns_nothing_for_effective_inertia_and_springs(void **state)
{
    static const char text[] =
        "material, m, 2.1e11, 7850\n"
        "section, s, 1e-4, 1e-9\n"
        "joint, G, 0, 0, 0, 0.3\n"   /* inertia on the elastic drive: a flywheel */
        "joint, P, 1, 0, 0.1, 0.002\n"
        "ground, G\n"
        "spring, P, 1, 1, 3\n"
        "link, a, G, P, m, s, pin, fixed\n"
        "drive, a, G, 1e4\n";
    tf_model *m;
    (void)state;

    m = tf_test_read_string(text);
    assert_int_equal(m->nwarn, 0);
    tf_model_free(m);
}

/* Write bytes to a temporary stream and read it. */
static tf_status read_bytes(const char *bytes, size_t n, tf_model **m, tf_diag *d)
{
    FILE *fp = tmpfile();
    tf_status st;
    assert_non_null(fp);
    assert_int_equal(fwrite(bytes, 1, n, fp), n);
    rewind(fp);
    st = tf_case_read(fp, m, d);
    fclose(fp);
    return st;
}

static void test_case_rejects_nul_bytes(void **state)
{
    static const char text[] = MINI "joint, C\0, 0, 0\n";
    tf_model *m;
    tf_diag d;
    (void)state;

    assert_int_equal(read_bytes(text, sizeof text - 1, &m, &d), TF_ERR_CASE);
    assert_null(m);
    assert_int_equal(d.line, 6);
    assert_non_null(strstr(d.msg, "NUL byte"));
}

static void test_case_rejects_a_line_longer_than_the_limit(void **state)
{
    size_t n = (size_t)3 << 20;
    char *text = malloc(n);
    tf_model *m;
    tf_diag d;
    (void)state;

    assert_non_null(text);
    memcpy(text, "title, ", 7);
    memset(text + 7, 'x', n - 7);
    assert_int_equal(read_bytes(text, n, &m, &d), TF_ERR_CASE);
    assert_null(m);
    assert_int_equal(d.line, 1);
    assert_non_null(strstr(d.msg, "line is longer than"));
    free(text);
}

static void test_case_accepts_a_long_title_and_many_fields(void **state)
{
    size_t nt = 200000, ng = 3000;
    size_t cap = nt + 64 + sizeof MINI + ng * 16 + 64;
    char *text = malloc(cap), *p;
    tf_model *m;
    (void)state;

    assert_non_null(text);
    p = text;
    p += sprintf(p, "title, ");
    memset(p, 'y', nt);
    p += nt;
    p += sprintf(p, "\n%s", MINI);
    p += sprintf(p, "ground, A");
    for (size_t i = 0; i < ng; i++)
        p += sprintf(p, ", B");
    sprintf(p, "\n");
    m = tf_test_read_string(text);
    assert_int_equal(strlen(m->title), nt);
    assert_int_equal(m->nwarn, ng - 1); /* B listed as ground again and again */
    tf_model_free(m);
    free(text);
}

static void test_case_reads_a_path_and_reports_a_missing_file_as_usage_error(void **state)
{
    char path[] = "/tmp/test_case_XXXXXX";
    tf_model *m = NULL;
    tf_diag d;
    FILE *fp;
    int fd;
    (void)state;

    assert_int_equal(tf_case_read_path("/nonexistent/dir/x.csv", &m, &d), TF_ERR_USAGE);
    assert_null(m);
    assert_int_equal(d.line, 0);
    assert_non_null(strstr(d.msg, "cannot open '/nonexistent/dir/x.csv': No such file or directory"));

    fd = mkstemp(path);
    assert_true(fd >= 0);
    fp = fdopen(fd, "w");
    assert_non_null(fp);
    fputs(FOURBAR, fp);
    fclose(fp);
    assert_int_equal(tf_case_read_path(path, &m, &d), TF_OK);
    assert_non_null(m);
    assert_int_equal(m->nlink, 3);
    tf_model_free(m);
    remove(path);

    assert_int_equal(tf_case_read_path("/", &m, &d), TF_ERR_USAGE);
    assert_null(m);
    assert_non_null(strstr(d.msg, "cannot read '/'"));
}

/* Deterministic pseudo-random numbers for the robustness tests. */
static unsigned long lcg(unsigned long *s)
{
    *s = *s * 6364136223846793005ul + 1442695040888963407ul;
    return *s >> 33;
}

static void test_case_survives_random_bytes_and_mutated_cases(void **state)
{
    static const char alphabet[] = ",\"\n\r #.-+e0123456789 abcfixedpinjointlink\t\x00\xff";
    unsigned long seed = 12345;
    char buf[sizeof FOURBAR + 64];
    (void)state;

    for (int it = 0; it < 3000; it++) {
        tf_model *m = NULL;
        tf_diag d;
        size_t n;
        tf_status st;
        if (it % 3 == 0) { /* random bytes */
            n = lcg(&seed) % 200;
            for (size_t i = 0; i < n; i++)
                buf[i] = (char)(it % 2 ? lcg(&seed) : (unsigned long)alphabet[lcg(&seed) % (sizeof alphabet - 1)]);
        } else { /* the four-bar with a few bytes changed, dropped or doubled */
            n = sizeof FOURBAR - 1;
            memcpy(buf, FOURBAR, n);
            for (int k = 0; k < 1 + it % 4; k++) {
                size_t at = lcg(&seed) % n;
                switch (lcg(&seed) % 3) {
                case 0: buf[at] = alphabet[lcg(&seed) % (sizeof alphabet - 1)]; break;
                case 1: memmove(buf + at, buf + at + 1, n - at - 1); n--; break;
                default:
                    if (n + 1 < sizeof buf) {
                        memmove(buf + at + 1, buf + at, n - at);
                        n++;
                    }
                }
            }
        }
        st = read_bytes(buf, n, &m, &d);
        if (st == TF_OK) {
            assert_non_null(m);
            tf_model_free(m);
        } else {
            assert_null(m);
            assert_int_equal(st, TF_ERR_CASE);
            assert_true(d.line >= 0 && d.line <= 250);
            assert_true(strlen(d.msg) > 0);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_case_rejects_each_broken_input_with_its_line_and_message),
        cmocka_unit_test(test_case_reads_the_documented_four_bar_exactly),
        cmocka_unit_test(test_case_bundled_four_bar_is_the_documented_one),
        cmocka_unit_test(test_case_reads_every_optional_field_with_non_round_values),
        cmocka_unit_test(test_case_keeps_geometry_and_angles_in_long_double),
        cmocka_unit_test(test_case_ignores_comments_blanks_spaces_and_reads_quoted_fields),
        cmocka_unit_test(test_case_resolves_forward_references),
        cmocka_unit_test(test_case_derives_sections_from_dimensions),
        cmocka_unit_test(test_case_reads_tilt_and_warns_where_it_has_no_effect),
        cmocka_unit_test(test_case_collects_warnings_with_their_lines_in_order),
        cmocka_unit_test(test_case_warns_nothing_for_effective_inertia_and_springs),
        cmocka_unit_test(test_case_rejects_nul_bytes),
        cmocka_unit_test(test_case_rejects_a_line_longer_than_the_limit),
        cmocka_unit_test(test_case_accepts_a_long_title_and_many_fields),
        cmocka_unit_test(test_case_reads_a_path_and_reports_a_missing_file_as_usage_error),
        cmocka_unit_test(test_case_survives_random_bytes_and_mutated_cases),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
