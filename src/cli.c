/* tmfreq: command line.  Thin: parses options, reads the case, calls the
 * library, prints CSV on stdout and messages on stderr, picks the exit code. */
#define _GNU_SOURCE 1 /* getopt_long */
#include "cli.h"
#include "const.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tmfreq/case.h"
#include "tmfreq/critical.h"
#include "tmfreq/kinematics.h"
#include "tmfreq/limits.h"
#include "tmfreq/model.h"
#include "tmfreq/solver.h"
#include "tmfreq/sweep.h"
#include "tmfreq/track.h"

#include "fem.h"
#include "oop.h"

#define EXIT_USAGE 1
#define EXIT_CASE 2
#define EXIT_NUMERIC 3
#define EXIT_INTERNAL 4
#define EXIT_BUCKLED 5

#define DEFAULT_MODES 6
#define DEFAULT_ELEMENTS 8
#define DEFAULT_TOL 1e-10
#define MAX_FREQ TF_LIMIT_MODES /* --fmax: at most this many frequencies per angle */
/* --fmax above this is refused at once (the plan limit, tmfreq/limits.h,
 * refuses lower ones a case cannot hold) */
#define MAX_FMAX_HZ 1e12
#define SHAPE_POINTS 41 /* points per link in `shape` output */
#define CRITICAL_STEPS 72 /* angles sampled over the cycle by `critical` without a sweep */

static const char *prog = "tmfreq";

typedef struct {
    const char *cmd;
    const char *path;      /* case path as given                          */
    const char *shown;     /* name in messages ("<stdin>" for -)          */
    int has_angle; double angle;
    int has_from, has_to, has_step; double from, to, step;
    long double angle_e, from_e, to_e, step_e; /* the same to long double precision */
    int has_modes; size_t modes;
    int has_fmax; double fmax;
    tf_method method;
    size_t elements;
    double tol;
    int has_mode; size_t mode;
    int has_rpm; double rpm_lo, rpm_hi;   /* --rpm FROM:TO (critical)          */
    int has_speed; double speed;          /* --rpm N: the crank speed, rev/min */
    int frozen;                           /* --frozen (critical)               */
    int reachable;                        /* --reachable (sweep, compare, critical) */
    int track;                            /* --track (sweep, critical)            */
    size_t harmonics;
    size_t threads;        /* 0: all (OpenMP default)                     */
    int plane;             /* --plane: 0 not given, else PLANE_IN | PLANE_OUT */
} opts;

enum { PLANE_IN = 1, PLANE_OUT = 2 };

static int exit_of(tf_status st)
{
    switch (st) {
    case TF_OK: return 0;
    case TF_ERR_USAGE: return EXIT_USAGE;
    case TF_ERR_CASE: return EXIT_CASE;
    case TF_ERR_NUMERIC:
    case TF_ERR_LIMIT: return EXIT_NUMERIC;
    case TF_ERR_BUCKLED: return EXIT_BUCKLED;
    default: return EXIT_INTERNAL;
    }
}

static void usage_line(FILE *fp)
{
    fprintf(fp, "usage: %s COMMAND CASE [options]   (%s --help for more)\n", prog, prog);
}

static const char *help_text =
    "tmfreq " TF_VERSION " - natural frequencies of elastic planar linkages and frames,\n"
    "in their plane and out of it, by the transfer matrix method, with a finite\n"
    "element cross-check.\n"
    "\n"
    "usage: tmfreq COMMAND CASE [options]     (CASE '-' reads standard input)\n"
    "\n"
    "commands:\n"
    "  freq CASE [--angle DEG]                 mode,freq_hz\n"
    "  sweep CASE [--from A --to B --step S]   angle_deg,f1_hz,...,fN_hz\n"
    "  compare CASE [--angle DEG | --from/--to/--step]\n"
    "                                          angle_deg,mode,tmm_hz,fem_hz,rel_diff\n"
    "  shape CASE --mode K [--angle DEG]       link,s,x,y,dx,dy (out of plane:\n"
    "                                          also dz,twist)\n"
    "  preload CASE [--angle DEG] [--rpm N]    link,s,axial_n,euler_ratio\n"
    "  buckling CASE [--from A --to B --step S]\n"
    "                                          angle_deg,rpm_buckle\n"
    "  critical CASE --rpm FROM:TO [--harmonics K] [--frozen]\n"
    "                                          mode,harmonic,rpm_low,rpm_high\n"
    "  energy CASE [--angle DEG] [--modes N]   mode,freq_hz,item,parameter,share,\n"
    "                                          dlnf_dlnp\n"
    "  check CASE                              summary of the model\n"
    "  help COMMAND                            help on one command\n"
    "\n"
    "options of the solving commands:\n"
    "  --modes N        number of lowest non-zero frequencies (case's modes, else 6)\n"
    "  --fmax HZ        instead of --modes: every frequency below HZ\n"
    "  --method M       tmm (transfer matrix method, default) or fem\n"
    "  --elements N     finite elements per link for fem (default 8)\n"
    "  --tol REL        relative tolerance of the root search (default 1e-10)\n"
    "  --rpm N          crank speed (rev/min) of freq, sweep, compare, shape,\n"
    "                   preload, energy: the quasi-static preload of the running\n"
    "                   linkage (overrides the case's speed; 0: none)\n"
    "  --frozen         critical: the bands of the frozen model (no inertia preload)\n"
    "  --reachable      sweep, compare, critical: the whole reachable crank range\n"
    "                   (a full turn, or limit to limit) in steps of at most --step\n"
    "  --track          sweep, critical: column k follows the mode that was\n"
    "                   k-th lowest at the first angle by its shape (MAC) through\n"
    "                   crossings and veers, which stderr names\n"
    "  --threads N      sweep/compare: threads (default: all cores); the output\n"
    "                   does not depend on it\n"
    "  --plane P        freq, sweep, compare, buckling, shape, energy, critical:\n"
    "                   in, out (out-of-plane modes) or both; default both when\n"
    "                   every section has out-of-plane data, else in; with\n"
    "                   out-of-plane modes freq prints mode,freq_hz,plane, sweep\n"
    "                   the lowest N of the planes selected (--track: modes of\n"
    "                   both), compare adds a column plane, buckling takes the\n"
    "                   lower of the planes, shape adds dz,twist, energy lists\n"
    "                   EIy, GJ, rhoIp, tilt_k, tilt_k2, critical their bands\n"
    "                   (at speed: the preload in both planes)\n"
    "  --version        print the version\n"
    "\n"
    "exit status: 0 ok, 1 usage error, 2 bad case (FILE:LINE: message),\n"
    "3 numerical failure, 4 internal error, 5 buckled under the preload.\n";

static int cmd_help(const char *cmd)
{
    static const struct { const char *name, *text; } h[] = {
        { "freq", "tmfreq freq CASE [--angle DEG] [--rpm N] [--modes N | --fmax HZ]\n"
                  "  [--method tmm|fem] [--elements N] [--tol REL]\n"
                  "Natural frequencies at one crank angle (the case's `angle`, else the\n"
                  "reference configuration).  Output: mode,freq_hz.  Zero-frequency modes are\n"
                  "counted on stderr and not listed.  With a crank speed (--rpm N, else the\n"
                  "case's `speed`), `gravity` or a `load` the links carry the quasi-static\n"
                  "preload (docs/speed.md); a configuration that buckles under it exits 5.\n" },
        { "sweep", "tmfreq sweep CASE [--from A --to B --step S] [--rpm N] [solver options]\n"
                   "Frequencies over a range of crank angles (default: the case's `sweep`).\n"
                   "The crank first turns from the reference angle to FROM, then steps to TO\n"
                   "(TO included).  Output: angle_deg,f1_hz,...,fN_hz, one row per angle,\n"
                   "streamed.  With --fmax the rows are collected first and padded with empty\n"
                   "fields to the largest count.  With a preload (--rpm N, the case's `speed`,\n"
                   "`gravity`, `load`) every angle is checked for buckling before any row is\n"
                   "printed (exit 5).  --track: column k follows the mode that was the k-th\n"
                   "lowest at the first angle, by the continuity of its shape (MAC between\n"
                   "neighbouring angles, steps refined where it drops below 0.8), instead of\n"
                   "the k-th lowest frequency; stderr names the angles of each crossing and\n"
                   "veer (docs/cli.md).\n" },
        { "compare", "tmfreq compare CASE [--angle DEG | --from A --to B --step S] [--elements N]\n"
                     "  [--rpm N]\n"
                     "Transfer matrix against finite element frequencies.  Output:\n"
                     "angle_deg,mode,tmm_hz,fem_hz,rel_diff with rel_diff = (fem-tmm)/tmm.\n" },
        { "shape", "tmfreq shape CASE --mode K [--angle DEG] [--rpm N] [--plane in|out|both]\n"
                   "Mode shape K: link,s,x,y,dx,dy along every link.  With out-of-plane modes\n"
                   "(--plane, default as freq) K counts over the planes selected and the\n"
                   "columns dz,twist are added (docs/out-of-plane.md).\n" },
        { "preload", "tmfreq preload CASE [--angle DEG] [--rpm N]\n"
                     "The quasi-static preload at one crank angle: the axial force of the static\n"
                     "solution under gravity, the loads and the inertia forces of the rigid-body\n"
                     "motion at the crank speed (--rpm N, else the case's `speed`), at 41 points\n"
                     "along every link.  Output: link,s,axial_n,euler_ratio (s from the link's\n"
                     "JOINT_A, m; axial_n in N, tension positive; euler_ratio = axial_n over the\n"
                     "pinned-pinned Euler load pi^2 EI/L^2, -1 at it in compression).\n" },
        { "buckling", "tmfreq buckling CASE [--from A --to B --step S]\n"
                      "The lowest crank speed at which the linkage buckles under its preload, at\n"
                      "each crank angle of the range (default: the case's `sweep`), gravity and\n"
                      "loads included: a certified root of the buckled-mode count.  Output:\n"
                      "angle_deg,rpm_buckle (0: it buckles at rest; empty: at no speed), then on\n"
                      "stderr the lowest speed over the angles, refined between them, and its\n"
                      "angle.\n" },
        { "critical", "tmfreq critical CASE --rpm FROM:TO [--harmonics K] [--frozen] [--track]\n"
                      "Crank speeds where harmonic k of the running speed meets mode i somewhere\n"
                      "in the cycle, each speed with its own inertia preload (the frozen model\n"
                      "with --frozen); the bands stop at the lowest buckling speed.  Output:\n"
                      "mode,harmonic,rpm_low,rpm_high.  --track: mode i is the i-th tracked\n"
                      "mode (as sweep --track, at each speed), its band from its extremes over\n"
                      "the sampled angles.  --plane (default as freq, the preload that of the\n"
                      "speeds): the modes of both planes, out of plane with --frozen only.\n" },
        { "energy", "tmfreq energy CASE [--angle DEG] [--modes N] [--rpm N] [--method tmm|fem]\n"
                    "Per mode, every link's (EI, EA, kGA, rhoA, rhoI; preload with one), joint's\n"
                    "(mass, inertia, kx, ky, kt) and elastic drive's (drive, k) share of the\n"
                    "mode's strain energy (stiffnesses) or kinetic energy (masses), and\n"
                    "d ln f / d ln p = +share/2 (stiffness), -share/2 (mass).  Output:\n"
                    "mode,freq_hz,item,parameter,share,dlnf_dlnp.  A repeated frequency is\n"
                    "flagged on stderr.  With a preload the sensitivities hold its axial force\n"
                    "field fixed (docs/speed.md).  --method fem: from the finite element\n"
                    "eigenvectors, element by element.  With out-of-plane modes (--plane,\n"
                    "default as freq) the modes of both planes, an out-of-plane one with EIy,\n"
                    "GJ, rhoA, rhoIp (kGA, rhoIy), mass, tilt_k, tilt_k2.\n" },
        { "check", "tmfreq check CASE\n"
                   "Reads and validates the case; prints joints, links, loops, branches,\n"
                   "chains, unknowns and the reachable crank range (human readable).\n" },
    };
    for (size_t i = 0; i < sizeof h / sizeof h[0]; i++)
        if (strcmp(cmd, h[i].name) == 0) {
            fputs(h[i].text, stdout);
            return 0;
        }
    fprintf(stderr, "%s: no help for '%s'\n", prog, cmd);
    usage_line(stderr);
    return EXIT_USAGE;
}

static int usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage_error(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s: ", prog);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    usage_line(stderr);
    return EXIT_USAGE;
}

static int parse_double(const char *s, double *v)
{
    char *end;
    if (!s || !*s) return 0;
    for (const char *p = s; *p; p++)
        if (*p == 'x' || *p == 'X' || *p == 'n' || *p == 'N' || *p == 'i' || *p == 'I')
            return 0; /* no hex, inf, nan */
    errno = 0;
    double x = strtod(s, &end);
    if (*end != '\0' || errno == ERANGE || !isfinite(x)) return 0;
    *v = x;
    return 1;
}

/* parse_double, and the same number to long double precision (*ve): crank
 * angles, which near a dead centre need more than a double's digits. */
static int parse_double_e(const char *s, double *v, long double *ve)
{
    if (!parse_double(s, v)) return 0;
    long double x = strtold(s, NULL);
    *ve = tf_model_ext(*v, x);
    return 1;
}

static int parse_size(const char *s, size_t *v)
{
    char *end;
    if (!s || !*s || *s == '-' || *s == '+') return 0;
    errno = 0;
    unsigned long long x = strtoull(s, &end, 10);
    if (*end != '\0' || errno == ERANGE || x == 0 || x > 1000000) return 0;
    *v = (size_t)x;
    return 1;
}

static void print_warnings(const tf_model *m, const char *shown)
{
    for (size_t i = 0; i < m->nwarn; i++)
        fprintf(stderr, "%s:%ld: warning: %s\n", shown, m->warn_line[i] > 0 ? m->warn_line[i] : 1,
                m->warn[i]);
}

/* A diagnostic's message, or the status' name when a callee left it empty
 * (a bug: every failing status carries a message; a build with
 * -DTF_DEBUG_DIAG aborts there so that the tests find it). */
static const char *diag_text(const tf_diag *d, tf_status st)
{
#ifdef TF_DEBUG_DIAG
    if (!d || !d->msg[0]) abort();
#endif
    return d && d->msg[0] ? d->msg : tf_status_name(st);
}

/* Case-level error: FILE:LINE: message. */
static int case_error(const opts *o, const tf_diag *d, long fallback_line)
{
    long line = d && d->line > 0 ? d->line : (fallback_line > 0 ? fallback_line : 1);
    fprintf(stderr, "%s:%ld: %s\n", o->shown, line, diag_text(d, TF_ERR_CASE));
    return EXIT_CASE;
}

/* A failure of step `what` (may be NULL) by its status: a bad case as
 * FILE:LINE (line: the record to blame when d has none), a usage error,
 * else the step and message. */
static int report(const opts *o, tf_status st, const tf_diag *d, long line, const char *what)
{
    if (st == TF_ERR_CASE) return case_error(o, d, line);
    if (st == TF_ERR_USAGE) {
        fprintf(stderr, "%s: %s: %s\n", prog, o->shown, diag_text(d, st));
        return EXIT_USAGE;
    }
    fprintf(stderr, "%s: %s: %s%s%s\n", prog, o->shown, what ? what : "", what ? ": " : "",
            diag_text(d, st));
    return exit_of(st);
}

/* ---- check ---------------------------------------------------------------- */
/* The Grashof class of a four-bar of lengths len: input (crank), coupler,
 * output (rocker), ground. */
static const char *grashof_text(const double len[4])
{
    size_t is = 0, il = 0;
    for (size_t i = 1; i < 4; i++) {
        if (len[i] < len[is]) is = i;
        if (len[i] > len[il]) il = i;
    }
    double sl = len[is] + len[il], pq = len[0] + len[1] + len[2] + len[3] - sl;
    if (fabs(sl - pq) <= 1e-12 * pq) return "change point (s + l = p + q: the linkage can fold)";
    if (sl > pq) return "non-Grashof (s + l > p + q: a triple rocker, the crank does not turn fully)";
    static const char *const cls[4] = { "Grashof crank-rocker (s + l < p + q, the crank shortest)",
                                        "Grashof double-rocker (s + l < p + q, the coupler shortest)",
                                        "Grashof rocker-crank (s + l < p + q, the rocker shortest)",
                                        "Grashof double-crank (s + l < p + q, the ground shortest)" };
    return cls[is];
}

/* Transmission angle of a four-bar (len: crank a, coupler b, rocker c,
 * ground d) at crank angle theta2 from the ground line: the angle mu at the
 * coupler-rocker joint, 0..pi, from cos mu = (b^2 + c^2 - a^2 - d^2 +
 * 2 a d cos theta2) / (2 b c) (the diagonal from the crank pin to the
 * rocker's pivot, by the law of cosines twice). */
static double transmission(const double len[4], double cos2)
{
    double a = len[0], b = len[1], c = len[2], dd = len[3];
    double cm = (b * b + c * c - a * a - dd * dd + 2 * a * dd * cos2) / (2 * b * c);
    return acos(cm > 1 ? 1 : cm < -1 ? -1 : cm);
}

/* The four-bar's transmission angle range over the crank range (full, or lo
 * to hi deg, gdir the ground line's direction, rad): mu falls as cos theta2
 * rises, so its extremes are at the ends of the range or where theta2 is a
 * multiple of pi inside it. */
static void check_transmission(const double len[4], double gdir, int full, double lo, double hi)
{
    double g = gdir / TF_RAD_PER_DEG, t0 = full ? g : lo, t1 = full ? g + 360 : hi;
    double cand[8];
    size_t nc = 0;
    cand[nc++] = t0;
    cand[nc++] = t1;
    for (double t = g + 180 * ceil((t0 - g) / 180); t <= t1 && nc < 8; t += 180) cand[nc++] = t;
    double mu_lo = 181, mu_hi = -1, at_lo = 0, at_hi = 0;
    for (size_t i = 0; i < nc; i++) {
        double mu = transmission(len, cos((cand[i] - g) * TF_RAD_PER_DEG)) / TF_RAD_PER_DEG;
        if (mu < mu_lo) { mu_lo = mu; at_lo = cand[i]; }
        if (mu > mu_hi) { mu_hi = mu; at_hi = cand[i]; }
    }
    printf("transmission: %.6g to %.6g deg (the coupler-rocker angle, 90 ideal; %.6g at crank %.6g deg, "
           "%.6g at %.6g deg)\n",
           mu_lo, mu_hi, mu_lo, full ? fmod(at_lo + 720, 360) : at_lo, mu_hi, full ? fmod(at_hi + 720, 360) : at_hi);
}

/* ---- check: the four-bar loops ------------------------------------------------ */
/* Union-find root of link l's body. */
static size_t body_root(size_t *p, size_t l)
{
    while (p[l] != l) l = p[l] = p[p[l]];
    return l;
}

/* Bodies: links welded at a moving joint or at a pivot are one body
 * (p: union-find parents); frame[l] = 1 for a link clamped to the frame by
 * a fixed end at a ground joint without pivot (not the crank at its drive). */
static void body_map(const tf_model *m, size_t *p, unsigned char *frame)
{
    for (size_t l = 0; l < m->nlink; l++) {
        p[l] = l;
        frame[l] = 0;
    }
    for (size_t j = 0; j < m->njoint; j++) {
        const tf_joint *jt = &m->joint[j];
        size_t first = TF_NONE;
        for (size_t l = 0; l < m->nlink; l++)
            for (int e = 0; e < 2; e++) {
                if (m->link[l].joint[e] != j || m->link[l].end[e] != TF_END_FIXED) continue;
                int crank_end = m->drive.present && m->drive.link == l && m->drive.joint == j;
                if (jt->ground && !jt->pivot) {
                    if (!crank_end) frame[l] = 1;
                    continue;
                }
                if (first == TF_NONE) first = l;
                else p[body_root(p, l)] = body_root(p, first);
            }
    }
}

/* 1 when body b (a root) has a link end at joint j. */
static int body_at(const tf_model *m, size_t *p, size_t b, size_t j)
{
    for (size_t l = 0; l < m->nlink; l++)
        if (body_root(p, l) == b && (m->link[l].joint[0] == j || m->link[l].joint[1] == j)) return 1;
    return 0;
}

/* Body b's joints (unique) into js; returns their number. */
static size_t body_joints(const tf_model *m, size_t *p, size_t b, size_t *js)
{
    size_t n = 0;
    for (size_t l = 0; l < m->nlink; l++) {
        if (body_root(p, l) != b) continue;
        for (int e = 0; e < 2; e++) {
            size_t j = m->link[l].joint[e], i = 0;
            while (i < n && js[i] != j) i++;
            if (i == n) js[n++] = j;
        }
    }
    return n;
}

/* The first link of body b (its name names the body). */
static size_t body_link(size_t *p, size_t nl, size_t b)
{
    for (size_t l = 0; l < nl; l++)
        if (body_root(p, l) == b) return l;
    return b;
}

#define CHECK_MAX_LOOPS 16

typedef struct {
    size_t g1, a, b, g2;     /* joints: input pivot, input-coupler, coupler-output, output pivot */
    size_t b1, b2, b3;       /* bodies: input, coupler, output                                   */
    double mu_lo, mu_hi, at_lo, at_hi; /* transmission extremes, deg, and their crank angles      */
} fb_loop;

/* Of a loop's two orientations, the one taken: from the drive joint when
 * the loop has it, else from the body of lower index. */
static int loop_forward(const tf_model *m, size_t g1, size_t g2, size_t b1, size_t b3)
{
    size_t dj = m->drive.present ? m->drive.joint : TF_NONE;
    if (g1 == dj || g2 == dj) return g1 == dj;
    return b1 < b3;
}

/* Every four-bar loop: a body pinned to ground at g1, one pinned to it at a
 * moving joint a, one pinned to that at b and to ground at g2 != g1 (no
 * slider at a, b); each found once (loop_forward).  Returns the number (at
 * most cap). */
static size_t find_loops(const tf_model *m, size_t *p, const unsigned char *frame, size_t *js, size_t *js2,
                         fb_loop *out, size_t cap)
{
    size_t n = 0, nl = m->nlink;
    for (size_t l1 = 0; l1 < nl && n < cap; l1++) {
        size_t b1 = body_root(p, l1);
        if (frame[l1] || body_link(p, nl, b1) != l1) continue;
        size_t n1 = body_joints(m, p, b1, js);
        for (size_t i = 0; i < n1; i++) {
            size_t g1 = js[i];
            if (!m->joint[g1].ground) continue;
            for (size_t ia = 0; ia < n1; ia++) {
                size_t a = js[ia];
                if (m->joint[a].ground || m->joint[a].slider) continue;
                for (size_t l2 = 0; l2 < nl && n < cap; l2++) {
                    size_t b2 = body_root(p, l2);
                    if (frame[l2] || b2 == b1 || body_link(p, nl, b2) != l2 || !body_at(m, p, b2, a)) continue;
                    size_t n2 = body_joints(m, p, b2, js2);
                    for (size_t ib = 0; ib < n2 && n < cap; ib++) {
                        size_t bj = js2[ib];
                        if (bj == a || m->joint[bj].ground || m->joint[bj].slider) continue;
                        for (size_t l3 = 0; l3 < nl && n < cap; l3++) {
                            size_t b3 = body_root(p, l3);
                            if (frame[l3] || b3 == b1 || b3 == b2 || body_link(p, nl, b3) != l3 ||
                                !body_at(m, p, b3, bj))
                                continue;
                            for (size_t g2 = 0; g2 < m->njoint && n < cap; g2++)
                                if (g2 != g1 && m->joint[g2].ground && body_at(m, p, b3, g2) &&
                                    loop_forward(m, g1, g2, b1, b3))
                                    out[n++] = (fb_loop){ g1, a, bj, g2, b1, b2, b3, 181, -1, 0, 0 };
                        }
                    }
                }
            }
        }
    }
    return n;
}

/* Distance of joints i and j in the reference configuration, m. */
static double ref_dist(const tf_model *m, size_t i, size_t j)
{
    return hypot(m->joint[i].x - m->joint[j].x, m->joint[i].y - m->joint[j].y);
}

/* The transmission angle of loop q in configuration c (deg): at b, between
 * b->a and b->g2. */
static double loop_mu(const fb_loop *q, const tf_config *c)
{
    double ux = c->x[q->a] - c->x[q->b], uy = c->y[q->a] - c->y[q->b];
    double vx = c->x[q->g2] - c->x[q->b], vy = c->y[q->g2] - c->y[q->b];
    return atan2(fabs(ux * vy - uy * vx), ux * vx + uy * vy) / TF_RAD_PER_DEG;
}

/* The loops' transmission angles sampled every 1 deg of the crank over
 * its range (full, or lo to hi deg). 0 on success, -1 if a position could
 * not be found, -2 out of memory. */
static int sample_loops(const tf_model *m, tf_kin *k, int full, double lo, double hi, fb_loop *q, size_t n)
{
    tf_config *c = tf_config_alloc(m);
    if (!c) return -2;
    double a0 = full ? 0 : lo, a1 = full ? 360 : hi;
    size_t ns = (size_t)ceil(a1 - a0);
    tf_diag d = { 0, "" };
    int rc = 0;
    for (size_t i = 0; i <= ns && !rc; i++) {
        double a = i == ns ? a1 : a0 + (double)i;
        tf_status st = i == 0 ? tf_kin_at(k, a, c, &d) : tf_kin_step(k, a, c, &d);
        if (st != TF_OK) {
            rc = st == TF_ERR_NOMEM ? -2 : -1;
            break;
        }
        for (size_t r = 0; r < n; r++) {
            double mu = loop_mu(&q[r], c);
            if (mu < q[r].mu_lo) { q[r].mu_lo = mu; q[r].at_lo = a; }
            if (mu > q[r].mu_hi) { q[r].mu_hi = mu; q[r].at_hi = a; }
        }
    }
    tf_config_free(c);
    return rc;
}

/* check: the four-bar loops of a driven linkage.  The linkage's only loop,
 * from the drive joint through the crank, without a slider: its Grashof
 * class and (range known: full, or lo to hi deg) the closed-form
 * transmission angle range; with more loops, each four-bar loop's class and
 * (range known) its transmission angle sampled every crank degree.  0, or
 * -1 out of memory (nothing printed). */
static int check_fourbars(const tf_model *m, tf_kin *k, size_t nloop, int ranged, int full, double lo, double hi)
{
    size_t nl = m->nlink, n = 0;
    int rc = 0;
    if (!m->drive.present || nloop == 0 || (nloop > 1 && !ranged)) return 0;
    int slider = 0;
    for (size_t j = 0; j < m->njoint; j++) slider |= m->joint[j].slider;
    size_t *p = malloc(nl * sizeof *p), *js = malloc(2 * nl * sizeof *js), *js2 = malloc(2 * nl * sizeof *js2);
    unsigned char *frame = malloc(nl);
    fb_loop q[CHECK_MAX_LOOPS];
    if (!p || !js || !js2 || !frame) {
        rc = -1;
        goto done;
    }
    body_map(m, p, frame);
    n = find_loops(m, p, frame, js, js2, q, CHECK_MAX_LOOPS);
    if (nloop == 1) {
        const fb_loop *f = q;
        if (n != 1 || slider || f->g1 != m->drive.joint || f->b1 != body_root(p, m->drive.link)) goto done;
        double len[4] = { ref_dist(m, f->g1, f->a), ref_dist(m, f->a, f->b), ref_dist(m, f->b, f->g2),
                          ref_dist(m, f->g1, f->g2) };
        printf("four-bar:  %s; crank %.6g, coupler %.6g, rocker %.6g, ground %.6g m\n", grashof_text(len), len[0],
               len[1], len[2], len[3]);
        double gdir = atan2(m->joint[f->g2].y - m->joint[f->g1].y, m->joint[f->g2].x - m->joint[f->g1].x);
        if (ranged) check_transmission(len, gdir, full, lo, hi);
        goto done;
    }
    int sr = n > 0 ? sample_loops(m, k, full, lo, hi, q, n) : -1, sampled = sr == 0;
    if (sr == -2) {
        rc = -1;
        goto done;
    }
    for (size_t r = 0; r < n; r++) {
        const fb_loop *f = &q[r];
        double len[4] = { ref_dist(m, f->g1, f->a), ref_dist(m, f->a, f->b), ref_dist(m, f->b, f->g2),
                          ref_dist(m, f->g1, f->g2) };
        printf("four-bar:  loop %s-%s-%s-%s (%s, %s, %s): %s; input %.6g, coupler %.6g, output %.6g, ground %.6g m\n",
               m->joint[f->g1].name, m->joint[f->a].name, m->joint[f->b].name, m->joint[f->g2].name,
               m->link[body_link(p, nl, f->b1)].name, m->link[body_link(p, nl, f->b2)].name,
               m->link[body_link(p, nl, f->b3)].name, grashof_text(len), len[0], len[1], len[2], len[3]);
        if (sampled)
            printf("transmission: %.6g to %.6g deg at '%s' (%.6g at crank %.6g deg, %.6g at %.6g deg; sampled every "
                   "1 deg of the crank)\n",
                   f->mu_lo, f->mu_hi, m->joint[f->b].name, f->mu_lo, f->at_lo, f->mu_hi, f->at_hi);
    }
done:
    free(p);
    free(js);
    free(js2);
    free(frame);
    return rc;
}

/* Every link's length, mass and EI, the moving mass, a four-bar's Grashof
 * class and (range known: full, or lo to hi deg) its transmission angle range.
 * 0, or -1 out of memory. */
static int check_links(const tf_model *m, tf_kin *k, size_t nloop, int ranged, int full, double lo, double hi)
{
    double mass = 0;
    printf("link lengths, masses and bending stiffnesses:\n");
    for (size_t l = 0; l < m->nlink; l++) {
        const tf_material *mt = &m->mat[m->link[l].mat];
        const tf_section *sc = &m->sec[m->link[l].sec];
        double L = tf_model_link_length(m, l), ml = mt->rho * sc->A * L;
        mass += ml;
        printf("           %-12s %.6g m, %.6g kg, EI %.6g N*m^2\n", m->link[l].name, L, ml, mt->E * sc->I);
    }
    for (size_t j = 0; j < m->njoint; j++)
        if (!m->joint[j].ground) mass += m->joint[j].mass;
    printf("mass:      %.6g kg (the links and the joint masses off the ground)\n", mass);
    return check_fourbars(m, k, nloop, ranged, full, lo, hi);
}

/* check: the joints that their support springs hold in the position analysis. */
static void print_holds(const tf_model *m, const tf_kin *k)
{
    size_t n = tf_kin_nhold(k), j, jprev = SIZE_MAX;
    int ax;
    if (n == 0) return;
    printf("held:      ");
    for (size_t i = 0; i < n; i++) {
        if (tf_kin_hold(k, i, &j, &ax) != TF_OK) continue;
        if (j != jprev) printf("%s'%s' %s", i ? "; " : "", m->joint[j].name, ax ? "y" : "x");
        else printf(", %s", ax ? "y" : "x");
        jprev = j;
    }
    printf(" by its spring in the position analysis (without: mobility %zu)\n",
           tf_kin_mobility_rigid(k));
}

static int cmd_check(const opts *o, const tf_model *m)
{
    tf_diag d = { 0, "" };
    tf_topology t;
    tf_status st = tf_model_topology(m, &t, &d);
    if (st != TF_OK) return report(o, st, &d, 0, "topology");
    printf("case:      %s\n", o->shown);
    if (m->title) printf("title:     %s\n", m->title);
    printf("joints:    %zu (%zu on links, %zu ground)\n", m->njoint, t.njoint_active, t.nground);
    printf("links:     %zu\n", m->nlink);
    printf("bodies:    %zu\n", t.nbody);
    printf("loops:     %zu\n", t.nloop);
    printf("branches:  %zu\n", t.nbranch);
    printf("chains:    %zu between %zu junctions\n", t.nchain, t.njunction);
    tf_kin *k = NULL;
    st = tf_kin_alloc(m, &k, &d);
    if (st != TF_OK) return report(o, st, &d, 0, "kinematics");
    printf("mobility:  %zu (without the drive; Kutzbach count %ld)\n", tf_kin_mobility(k),
           t.gruebler);
    print_holds(m, k);
    if (m->drive.present) {
        printf("drive:     crank '%s' about '%s', %s\n", m->link[m->drive.link].name,
               m->joint[m->drive.joint].name, m->drive.has_stiffness ? "torsional spring" : "rigid");
    } else {
        printf("drive:     none (a structure: one configuration)\n");
    }
    printf("unknowns:  %zu joint unknowns (%zu translations, %zu rotations) of the transfer\n"
           "           matrix system; each link adds 3 per extra segment at high frequency\n",
           t.ntrans + t.nrot, t.ntrans, t.nrot);
    if (tf_model_check_solvable(m, &d) == TF_ERR_CASE)
        printf("limit:     the other commands refuse the case (line %ld): %s\n", d.line, d.msg);
    int ranged = 0, full = 0;
    double lo = 0, hi = 0;
    if (m->drive.present && tf_kin_angle_determines(k)) {
        ranged = 1;
        st = tf_kin_range(k, &full, &lo, &hi, &d);
        if (st != TF_OK) {
            tf_kin_free(k);
            return report(o, st, &d, m->drive.line, "kinematics");
        }
        printf("reference: crank angle %.10g deg\n", tf_kin_reference_angle(k));
        if (full)
            printf("range:     the crank turns fully (0 to 360 deg)\n");
        else
            printf("range:     the crank moves between %.10g and %.10g deg\n", lo, hi);
    } else if (m->drive.present) {
        printf("range:     the crank angle does not determine the configuration: reference only\n");
    }
    int rc = check_links(m, k, t.nloop, ranged, full, lo, hi);
    tf_kin_free(k);
    if (rc) {
        return report(o, tf_diag_set(&d, TF_ERR_NOMEM, 0, "out of memory"), &d, 0, "check");
    }
    return 0;
}

/* ---- notes on stderr ------------------------------------------------------------ */
/* What has been said on stderr during one command (each note once, or when
 * it changes). */
typedef struct {
    const opts *o;
    const tf_model *m;
    size_t last_nzero;
    int zero_reported;
    int roundoff_warned;
    int deadcentre_warned;
    int neglect_noted;
} notes;

static void note_zero(notes *nt, size_t nzero)
{
    if (nzero > 0 && (!nt->zero_reported || nzero != nt->last_nzero))
        fprintf(stderr, "%s: note: %zu zero-frequency mode%s (mechanism or free motion) not listed\n",
                nt->o->shown, nzero, nzero == 1 ? "" : "s");
    nt->zero_reported = 1;
    nt->last_nzero = nzero;
}

/* "crank angle A deg" and sep, or "" for a structure (no drive): the
 * prefix of messages about one configuration. */
static const char *at_angle(const tf_model *m, double angle, const char *sep, char *buf, size_t n)
{
    if (!m->drive.present) return "";
    snprintf(buf, n, "crank angle %.10g deg%s", angle, sep);
    return buf;
}

/* Warn (once per run) when a finite element solve was dominated by roundoff. */
static void note_roundoff(notes *nt, double q, double angle)
{
    if (q > TF_FEM_ROUNDOFF_WARN && !nt->roundoff_warned) {
        char b[64];
        fprintf(stderr,
                "%s: warning: %sfem: the eigensolver's roundoff is %.3g times "
                "a mode's eigenvalue (a mesh too fine for --elements %zu): "
                "the finite element frequencies may be wrong; use fewer elements\n",
                nt->o->shown, at_angle(nt->m, angle, ": ", b, sizeof b), q, nt->o->elements);
        nt->roundoff_warned = 1;
    }
}

/* Warn (once per run) when a configuration is at or very near a dead
 * centre: the smallest singular value ratio of its position Jacobian
 * (tf_kin_condition) below DEADCENTRE_WARN.  Measured on the four-bar of
 * cases/extreme/deadcentre_limit.csv (docs/stability.md, item 7): the ratio
 * is 3.2e-4, 3.2e-5, 3.2e-6 at 1e-6, 1e-8, 1e-10 rad before its limit and
 * the soft mode's error 1e-13, 1.8e-12, 2.3e-10; at 1e-5 the warning comes
 * about one decade of distance before 10 digits are lost.  The ratio also
 * falls with the spread of link lengths (1e-3 for a 1 mm crank on a 1 m rod),
 * so the warning errs on the early side on graded linkages. */
#define DEADCENTRE_WARN 1e-5

static void note_deadcentre(notes *nt, double cond, double angle)
{
    if (cond < DEADCENTRE_WARN && !nt->deadcentre_warned) {
        fprintf(stderr,
                "%s: warning: crank angle %.10g deg: the configuration is at or near a dead centre "
                "(position Jacobian singular value ratio %.2g): it is ill-conditioned there, and the "
                "modes that soften at the dead centre may have fewer than 10 correct digits\n",
                nt->o->shown, angle, cond);
        nt->deadcentre_warned = 1;
    }
}

/* The notes of one solved angle, in the order of its steps. */
/* The rotating-frame terms the model neglects, once, where spin softening or
 * the tangential term first exceeds 1e-3 (the Coriolis coupling shifts the
 * frequencies to second order, like them). */
#define NEGLECT_NOTE 1e-3
static void note_neglected_at(notes *nt, double angle_deg, const double g[3])
{
    if (nt->neglect_noted || !(g[0] > NEGLECT_NOTE || g[2] > NEGLECT_NOTE)) return; /* Coriolis: second order */
    nt->neglect_noted = 1;
    char b[64];
    fprintf(stderr,
            "%s: note: %sthe neglected rotating-frame terms are of relative size %.2g (spin softening, "
            "(phi'/omega_1)^2), %.2g (Coriolis, phi'/omega_1), %.2g (tangential, phi''/omega_1^2) "
            "(docs/speed.md)\n",
            nt->o->shown, at_angle(nt->m, angle_deg, ": ", b, sizeof b), g[0], g[1], g[2]);
}

static void note_neglected(notes *nt, const tf_sweep_row *r) { note_neglected_at(nt, r->angle_deg, r->neglected); }

static void note_row(notes *nt, const tf_sweep_row *r)
{
    note_neglected(nt, r);
    note_deadcentre(nt, r->kin_condition, r->angle_deg);
    note_zero(nt, r->nzero);
    note_roundoff(nt, r->fem_roundoff, r->angle_deg);
}

static void print_num(double v)
{
    printf("%.15g", v + 0.0); /* + 0.0: no "-0" */
}

/* ---- one configuration: the angle asked ------------------------------------------ */
/* The crank angle asked by --angle or the case (NULL: the reference one),
 * and the line of the record it comes from. */
static const long double *chosen_angle(const opts *o, const tf_model *m, long double *buf, long *line)
{
    *line = m->drive.line;
    if (o->has_angle) {
        *buf = tf_model_ext(o->angle, o->angle_e);
        return buf;
    }
    if (m->has_angle) {
        *line = m->angle_line;
        *buf = tf_model_ext(m->angle_deg, m->angle_deg_e);
        return buf;
    }
    return NULL;
}

static void warn_angle_ignored(const opts *o, const tf_model *m)
{
    if (!m->drive.present && o->has_angle)
        fprintf(stderr, "%s: warning: the case has no drive (a structure): --angle ignored\n", o->shown);
}

/* ---- the sweep object: options, angles, failures ----------------------------------- */
/* The crank speed of a solving command: --rpm N, else the case's speed. */
static double chosen_rpm(const opts *o, const tf_model *m)
{
    if (o->has_speed) return o->speed;
    return m->has_speed ? m->speed_rpm : 0.0;
}

static tf_solver_opts solver_opts(const opts *o, const tf_model *m)
{
    size_t modes = o->has_modes ? o->modes : (m->has_modes ? m->modes : DEFAULT_MODES);
    tf_solver_opts so = { o->method, o->has_fmax ? MAX_FREQ : modes, o->has_fmax ? o->fmax : 0.0,
                          o->tol, o->elements };
    return so;
}

/* The sweep of a command on sw; planes: TF_SWEEP_IN | TF_SWEEP_OUT (0: in plane). */
static int open_sweep_planes(const opts *o, const tf_model *m, int compare, unsigned planes, tf_sweep **sw)
{
    tf_sweep_opts so = { solver_opts(o, m), compare, o->threads, 0, planes };
    if (o->track && !compare) { /* the candidates and shapes of the tracker (track.h) */
        so.solver.nmodes += TF_TRACK_EXTRA;
        so.shape_points = TF_TRACK_POINTS;
    }
    tf_diag d = { 0, "" };
    tf_status st = tf_sweep_alloc(m, &so, sw, &d);
    if (st != TF_OK) {
        fprintf(stderr, "%s: %s\n", prog, diag_text(&d, st));
        return exit_of(st);
    }
    st = tf_sweep_set_speed(*sw, chosen_rpm(o, m), &d);
    if (st != TF_OK) return report(o, st, &d, o->has_speed ? 0 : m->speed_line, "speed");
    return 0;
}

static int open_sweep(const opts *o, const tf_model *m, int compare, tf_sweep **sw)
{
    return open_sweep_planes(o, m, compare, 0, sw);
}

/* The range of a sweep from --from/--to/--step or the case's sweep record,
 * set on sw; *line: the record it comes from. */
static int set_range(const opts *o, const tf_model *m, tf_sweep *sw, long *line)
{
    *line = m->sweep_line;
    int any = o->has_from || o->has_to || o->has_step;
    if (any && !(o->has_from && o->has_to && o->has_step) && !m->has_sweep) {
        fprintf(stderr, "%s: --from, --to and --step go together (or give the case a sweep record)\n",
                prog);
        usage_line(stderr);
        return EXIT_USAGE;
    }
    if (!any && !m->has_sweep) {
        fprintf(stderr, "%s: %s: no sweep range: give --from A --to B --step S or a sweep record\n",
                prog, o->shown);
        return EXIT_USAGE;
    }
    if (any) *line = m->drive.line;
    long double from = o->has_from ? tf_model_ext(o->from, o->from_e) : tf_model_ext(m->sweep_from, m->sweep_from_e);
    long double to = o->has_to ? tf_model_ext(o->to, o->to_e) : tf_model_ext(m->sweep_to, m->sweep_to_e);
    long double step = o->has_step ? tf_model_ext(o->step, o->step_e) : tf_model_ext(m->sweep_step, m->sweep_step_e);
    tf_diag d = { 0, "" };
    tf_status st = tf_sweep_set_range(sw, from, to, step, &d);
    if (st != TF_OK) {
        fprintf(stderr, "%s: %s\n", prog, diag_text(&d, st));
        return exit_of(st);
    }
    return 0;
}

/* The line of the first record that asks for the preload (speed, gravity,
 * load), else the drive's: where a preload's case error points. */
static long preload_line(const tf_model *m)
{
    if (m->has_speed && m->speed_rpm > 0) return m->speed_line;
    if (m->has_gravity) return m->gravity_line;
    for (size_t j = 0; j < m->njoint; j++)
        if (m->joint[j].has_load) return m->joint[j].load_line;
    return m->drive.line;
}

/* --reachable: the whole reachable range (a full turn from the reference
 * angle, or from one limit position to the other) in equal steps of at most
 * --step, else the case's sweep step, else 5 deg. */
#define REACHABLE_STEP 5.0
static int set_reachable(const opts *o, const tf_model *m, tf_sweep *sw, long *line)
{
    tf_diag d = { 0, "" };
    tf_kin *k = NULL;
    int full = 0;
    double lo = 0, hi = 0;
    *line = m->drive.line;
    tf_status st = tf_kin_alloc(m, &k, &d);
    if (st == TF_OK) st = tf_kin_range(k, &full, &lo, &hi, &d);
    tf_kin_free(k);
    if (st != TF_OK) return report(o, st, &d, *line, "kinematics");
    double span = full ? 360.0 : hi - lo;
    double step = fabs(o->has_step ? o->step : (m->has_sweep ? m->sweep_step : REACHABLE_STEP));
    double ns = ceil(span / step - 1e-9);
    st = tf_sweep_set_cycle(sw, ns >= 1 ? (size_t)ns : 1, &d);
    return st == TF_OK ? 0 : report(o, st, &d, *line, "kinematics");
}

/* Report a failed check or run of a sweep; returns the exit code. */
static int sweep_failure(notes *nt, tf_status st, const tf_sweep_fault *f, const tf_diag *d, long line)
{
    const opts *o = nt->o;
    const tf_model *m = nt->m;
    switch (f->stage) {
    case TF_SWEEP_STAGE_KINEMATICS:
        return report(o, st, d, line, "kinematics");
    case TF_SWEEP_STAGE_TMM:
    case TF_SWEEP_STAGE_FEM:
        note_deadcentre(nt, f->kin_condition, f->angle_deg);
        if (st == TF_ERR_CASE) return case_error(o, d, preload_line(m));
        if (st == TF_ERR_USAGE) {
            fprintf(stderr, "%s: %s: more than %d frequencies below --fmax\n", prog, o->shown, MAX_FREQ);
            return EXIT_USAGE;
        } else {
            char b[64];
            fprintf(stderr, "%s: %s: %smethod %s: %s\n", prog, o->shown,
                    at_angle(m, f->angle_deg, ": ", b, sizeof b),
                    f->stage == TF_SWEEP_STAGE_FEM ? "fem" : "tmm", diag_text(d, st));
            return exit_of(st);
        }
    default:
        fprintf(stderr, "%s: %s: %s\n", prog, o->shown, diag_text(d, st));
        return exit_of(st);
    }
}

/* Check, then `header` (may be NULL), then run; 0 or the exit code.  ctx
 * starts with the command's notes. */
static int run_sweep(tf_sweep *sw, long line, void (*header)(void *), tf_sweep_row_fn row, notes *ctx)
{
    tf_diag d = { 0, "" };
    tf_sweep_fault f;
    tf_status st = tf_sweep_check(sw, &f, &d);
    if (st != TF_OK) return sweep_failure(ctx, st, &f, &d, line);
    if (header) header(ctx);
    st = tf_sweep_run(sw, row, ctx, &f, &d);
    if (st == TF_OK) return 0;
    int rc = sweep_failure(ctx, st, &f, &d, line);
    const opts *o = ctx->o;
    if (tf_sweep_count(sw) > 1 && (strcmp(o->cmd, "compare") == 0 || !o->has_fmax))
        fprintf(stderr, "%s: %s: stopped after %zu of %zu angles (the rows printed are complete)%s\n", prog, o->shown,
                f.index, tf_sweep_count(sw), f.stage == TF_SWEEP_STAGE_CLIENT ? "" : "; the next one failed");
    return rc;
}

/* ---- freq ---------------------------------------------------------------------- */
static tf_status freq_row(void *ctx, const tf_sweep_row *r, tf_diag *d)
{
    notes *nt = ctx;
    (void)d;
    note_row(nt, r);
    printf("mode,freq_hz\n");
    for (size_t i = 0; i < r->n; i++) {
        printf("%zu,", i + 1);
        print_num(r->freq_hz[i]);
        putchar('\n');
    }
    if (r->n == 0 && nt->o->has_fmax)
        fprintf(stderr, "%s: note: no frequency below %.10g Hz\n", nt->o->shown, nt->o->fmax);
    return TF_OK;
}

static int cmd_freq_planes(const opts *o, const tf_model *m, int plane);
static int freq_plane(const opts *o, const tf_model *m);

static int cmd_freq(const opts *o, const tf_model *m)
{
    int plane = freq_plane(o, m);
    if (plane < 0) return EXIT_USAGE;
    if (plane & PLANE_OUT) return cmd_freq_planes(o, m, plane);
    notes nt = { o, m, 0, 0, 0, 0, 0 };
    tf_sweep *sw = NULL;
    int rc = open_sweep(o, m, 0, &sw);
    if (!rc) {
        long double a;
        long line;
        warn_angle_ignored(o, m);
        tf_sweep_set_at(sw, chosen_angle(o, m, &a, &line));
        rc = run_sweep(sw, line, NULL, freq_row, &nt);
    }
    tf_sweep_free(sw);
    return rc;
}

/* ---- freq in and out of the plane (docs/out-of-plane.md) ---------------------------- */
/* A section that a link uses and has out-of-plane data (some), else one
 * that has none (the first of either); NULL for none. */
static const tf_section *oop_section(const tf_model *m, int some)
{
    for (size_t l = 0; l < m->nlink; l++) {
        const tf_section *sc = &m->sec[m->link[l].sec];
        if (!sc->has_oop == !some) return sc;
    }
    return NULL;
}

/* A preload (speed, gravity, loads) is in force. */
static int preloaded(const opts *o, const tf_model *m)
{
    if (chosen_rpm(o, m) > 0 || m->has_gravity) return 1;
    for (size_t j = 0; j < m->njoint; j++)
        if (m->joint[j].has_load) return 1;
    return 0;
}

/* The planes freq, sweep, compare, buckling, shape, energy and critical
 * compute: --plane, else both when every section that a link uses has
 * out-of-plane data (in plane only, with a note: sweep with --method fem),
 * else in plane, with a note when some of them have the data (none:
 * nothing said, the output of the in-plane tool).  -1 after a usage
 * error. */
static int freq_plane(const opts *o, const tf_model *m)
{
    const tf_section *with = oop_section(m, 1), *without = oop_section(m, 0);
    if (o->plane & PLANE_OUT) {
        if (without) {
            fprintf(stderr, "%s: --plane %s needs the out-of-plane data (Iy, J) of every section a link uses: "
                    "section '%s' (line %ld) has none\n", prog, o->plane & PLANE_IN ? "both" : "out",
                    without->name, without->line);
            return -1;
        }
        return o->plane;
    }
    if (o->plane || !with) return PLANE_IN;
    if (without)
        fprintf(stderr, "%s: note: out-of-plane modes not computed: section '%s' has no out-of-plane data\n",
                o->shown, without->name);
    else if (o->method == TF_METHOD_FEM && strcmp(o->cmd, "sweep") == 0)
        fprintf(stderr, "%s: note: out-of-plane modes not computed: the finite element model is in plane only\n",
                o->shown);
    else
        return PLANE_IN | PLANE_OUT;
    return PLANE_IN;
}

/* The in-plane rows of freq collected (one angle). */
typedef struct {
    notes nt;                   /* first: run_sweep passes &nt as the context */
    double *hz;
    size_t n, cap;
} freq_collect;

static tf_status freq_collect_row(void *ctx, const tf_sweep_row *r, tf_diag *d)
{
    freq_collect *c = ctx;
    note_row(&c->nt, r);
    if (r->n > c->cap) return tf_diag_set(d, TF_ERR_NOMEM, 0, "too many frequencies");
    memcpy(c->hz, r->freq_hz, r->n * sizeof *c->hz);
    c->n = r->n;
    return TF_OK;
}

/* Each material without G, once: torsion uses G = E / 2.6. */
static void note_torsion_g(const opts *o, const tf_model *m)
{
    for (size_t i = 0; i < m->nmat; i++) {
        int used = 0;
        for (size_t l = 0; l < m->nlink; l++) used |= m->link[l].mat == i;
        if (used && !m->mat[i].has_G)
            fprintf(stderr, "%s: note: material '%s' gives no G: its torsion uses G = E/2.6 (nu = 0.3)\n",
                    o->shown, m->mat[i].name);
    }
}

static int place(const opts *o, const tf_model *m, tf_kin *kin, tf_config *cfg, notes *nt);
static tf_status place_quiet(const opts *o, const tf_model *m, tf_kin *kin, tf_config *cfg, long *line, tf_diag *d);

/* The preload (speed, gravity, loads) of cfg at the chosen speed on w:
 * its axial forces from the in-plane static solution, which must not
 * buckle in plane either, into np (3 per link). */
static tf_status oop_preload(const opts *o, const tf_model *m, const tf_config *cfg, tf_solver_opts so, tf_oop *w,
                             double *np, tf_diag *d)
{
    tf_solver *sol = NULL;
    so.method = TF_METHOD_TMM;
    so.nmodes = 1;
    so.fmax_hz = 0;
    tf_status st = tf_solver_alloc(m, &so, &sol, d);
    if (st == TF_OK) st = tf_solver_set_speed(sol, chosen_rpm(o, m), d);
    if (st == TF_OK) st = tf_solver_check(sol, cfg, d);
    if (st == TF_OK) st = tf_solver_preload(sol, cfg, np, d);
    if (st == TF_OK) st = tf_oop_set_preload(w, np, chosen_rpm(o, m), d);
    tf_solver_free(sol);
    return st;
}

/* The out-of-plane frequencies of cfg at the chosen speed, by --method,
 * with the preload of oop_preload. */
static tf_status oop_at_speed(const opts *o, const tf_model *m, const tf_config *cfg, tf_solver_opts so, double *out,
                              size_t cap, size_t *n, size_t *nz, tf_diag *d)
{
    tf_oop *w = NULL;
    double *np = NULL;
    tf_status st = tf_oop_alloc(m, 0, &w, d);
    if (st == TF_OK && preloaded(o, m)) {
        if (!(np = malloc(3 * m->nlink * sizeof *np))) st = tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
        if (st == TF_OK) st = oop_preload(o, m, cfg, so, w, np, d);
    }
    so = solver_opts(o, m);
    double ro = 0.0;
    if (st == TF_OK && o->method == TF_METHOD_FEM) {
        *nz = tf_oop_zero_modes(m);
        st = tf_oop_fem(m, cfg, so.nel, so.nmodes, so.fmax_hz, np, out, cap, n, &ro, d);
    } else if (st == TF_OK) {
        st = tf_oop_run(w, cfg, so.nmodes, so.fmax_hz, o->tol, NULL, 0, out, cap, n, nz, d);
    }
    tf_oop_free(w);
    free(np);
    return st;
}

/* The out-of-plane frequencies at the chosen configuration into out. */
static int freq_out(const opts *o, const tf_model *m, notes *nt, double *out, size_t cap, size_t *n)
{
    tf_diag d = { 0, "" };
    tf_kin *kin = NULL;
    tf_config *cfg = NULL;
    tf_status st = tf_kin_alloc(m, &kin, &d);
    if (st == TF_OK && !(cfg = tf_config_alloc(m))) st = tf_diag_set(&d, TF_ERR_NOMEM, 0, "out of memory");
    int rc = st != TF_OK ? report(o, st, &d, 0, "set-up") : place(o, m, kin, cfg, nt);
    if (!rc) {
        tf_solver_opts so = solver_opts(o, m);
        size_t nz = 0;
        note_torsion_g(o, m);
        st = oop_at_speed(o, m, cfg, so, out, cap, n, &nz, &d);
        if (st != TF_OK) rc = report(o, st, &d, preloaded(o, m) ? preload_line(m) : 0, "out of plane");
        else if (nz)
            fprintf(stderr, "%s: note: %zu out-of-plane zero-frequency modes (free motion out of the plane) "
                    "not listed\n", o->shown, nz);
    }
    tf_config_free(cfg);
    tf_kin_free(kin);
    return rc;
}

/* From this many modes on, freq over both planes first splits them
 * between the planes by their counts (freq_split). */
#define FREQ_SPLIT_MIN 50

/* The in-plane and out-of-plane counts of cfg strictly below hz, their
 * zero-frequency modes left out. */
static tf_status count_both(tf_solver *s, tf_oop *w, const tf_config *cfg, double hz, size_t *cin, size_t *cout,
                            tf_diag *d)
{
    size_t nz = 0;
    tf_status st = tf_solver_count(s, cfg, &hz, 1, cin, NULL, &nz, d);
    return st == TF_OK ? tf_oop_count(w, cfg, hz, cout, d) : st;
}

/* freq over both planes, `want` modes with no preload, by the TMM: a
 * frequency *hz below which the two planes hold at least `want` modes in
 * all and neither more than `want` (their Wittrick-Williams counts, no
 * root solved; within 1e-3 of the lowest such frequency), so that each
 * plane solves only its own modes below it, not `want` each.  Returns 0
 * when there is none to be had (a configuration that cannot be placed, a
 * count that fails, a plan beyond its limit): freq then solves `want` in
 * each plane, and reports any error there. */
static int freq_split(const opts *o, const tf_model *m, size_t want, double *hz)
{
    tf_kin *kin = NULL;
    tf_config *cfg = NULL;
    tf_solver *s = NULL;
    tf_oop *w = NULL;
    tf_diag d = { 0, "" };
    tf_solver_opts so = solver_opts(o, m);
    so.nmodes = 1;
    so.fmax_hz = 0;
    int ok = 0;
    long line;
    tf_status st = tf_kin_alloc(m, &kin, &d);
    if (st == TF_OK && !(cfg = tf_config_alloc(m))) st = TF_ERR_NOMEM;
    if (st == TF_OK) st = place_quiet(o, m, kin, cfg, &line, &d);
    if (st == TF_OK) st = tf_solver_alloc(m, &so, &s, &d);
    if (st == TF_OK) st = tf_oop_alloc(m, 0, &w, &d);
    size_t ci = 0, co = 0, a = 0, b = 0;
    double lo = 0, hi = 1.0; /* Hz: fewer than want in all below lo (or lo = 0), at least want below hi */
    if (st == TF_OK) st = count_both(s, w, cfg, hi, &ci, &co, &d);
    for (int i = 0; st == TF_OK && i < 128 && ci + co < want; i++) { /* up from 1 Hz */
        lo = hi;
        hi *= 2;
        st = count_both(s, w, cfg, hi, &ci, &co, &d);
    }
    for (int i = 0; st == TF_OK && lo == 0 && i < 128; i++) { /* or down */
        st = count_both(s, w, cfg, hi / 2, &a, &b, &d);
        if (st == TF_OK && a + b >= want) hi /= 2, ci = a, co = b;
        else if (st == TF_OK) lo = hi / 2;
    }
    for (int i = 0; st == TF_OK && lo > 0 && i < 64 && hi - lo > 1e-3 * hi; i++) {
        double mid = sqrt(lo * hi);
        st = count_both(s, w, cfg, mid, &a, &b, &d);
        if (st == TF_OK && a + b >= want) hi = mid, ci = a, co = b;
        else if (st == TF_OK) lo = mid;
    }
    ok = st == TF_OK && lo > 0 && ci + co >= want && ci <= want && co <= want;
    *hz = hi;
    tf_oop_free(w);
    tf_solver_free(s);
    tf_config_free(cfg);
    tf_kin_free(kin);
    return ok;
}

/* freq with out-of-plane modes: the lowest modes of the planes asked, or
 * every one below --fmax, as mode,freq_hz,plane. */
static int cmd_freq_planes(const opts *o, const tf_model *m, int plane)
{
    size_t nout = 0, want = solver_opts(o, m).nmodes, cap = want > MAX_FREQ ? want : MAX_FREQ;
    opts split = *o; /* the planes' own modes below a split frequency */
    if (plane == (PLANE_IN | PLANE_OUT) && !o->has_fmax && o->method == TF_METHOD_TMM && !preloaded(o, m) &&
        want >= FREQ_SPLIT_MIN && freq_split(o, m, want, &split.fmax))
        split.has_fmax = 1;
    freq_collect c = { { o, m, 0, 0, 0, 0, 0 }, NULL, 0, cap };
    double *hout = NULL;
    int rc = 0;
    c.hz = malloc(cap * sizeof *c.hz);
    hout = malloc(cap * sizeof *hout);
    if (!c.hz || !hout) rc = report(o, TF_ERR_NOMEM, NULL, 0, "set-up");
    if (!rc && plane & PLANE_IN) {
        tf_sweep *sw = NULL;
        rc = open_sweep(&split, m, 0, &sw);
        if (!rc) {
            long double a;
            long line;
            tf_sweep_set_at(sw, chosen_angle(o, m, &a, &line)); /* --angle on a structure: place() warns */
            rc = run_sweep(sw, line, NULL, freq_collect_row, &c.nt);
        }
        tf_sweep_free(sw);
    }
    if (!rc) rc = freq_out(&split, m, &c.nt, hout, cap, &nout);
    if (!rc) {
        size_t i = 0, k = 0, mode = 0;
        printf("mode,freq_hz,plane\n");
        while ((i < c.n || k < nout) && (o->has_fmax || mode < want)) {
            int in = k >= nout || (i < c.n && c.hz[i] <= hout[k]);
            printf("%zu,", ++mode);
            print_num(in ? c.hz[i++] : hout[k++]);
            printf(",%s\n", in ? "in" : "out");
        }
        if (mode == 0 && o->has_fmax)
            fprintf(stderr, "%s: note: no frequency below %.10g Hz\n", o->shown, o->fmax);
    }
    free(c.hz);
    free(hout);
    return rc;
}

/* ---- sweep and compare ------------------------------------------------------------- */
typedef struct {
    notes nt;                   /* first: run_sweep passes &nt as the context */
    int compare, collect, tty;
    int planes;                 /* compare: TF_SWEEP_OUT adds the plane column */
    size_t cap;                 /* frequencies per angle                 */
    size_t nbelow;              /* compare rows with fem below tmm       */
    double *rows;               /* collect (--fmax): angle, then values  */
    size_t *rown, rows_len, rows_cap, maxn;
    tf_track *trk;              /* --track: the tracker and its row */
    double *tf;
    double tlast;               /* the last row's angle, deg */
    int oop_zero_noted;         /* the out-of-plane zero-frequency modes said */
} sweep_client;

static void sweep_header(void *ctx)
{
    const sweep_client *c = ctx;
    if (c->compare) {
        printf("angle_deg,mode,tmm_hz,fem_hz,rel_diff%s\n", c->planes & TF_SWEEP_OUT ? ",plane" : "");
    } else if (!c->collect) {
        printf("angle_deg");
        for (size_t i = 0; i < c->cap; i++) printf(",f%zu_hz", i + 1);
        putchar('\n');
    }
}

static void compare_row(sweep_client *c, const tf_sweep_row *r)
{
    const double *f = r->freq_hz, *f2 = r->fem_hz;
    size_t nn = r->n < r->nfem ? r->n : r->nfem;
    char b[64];
    for (size_t j = 0; j < nn; j++) {
        print_num(r->angle_deg);
        printf(",%zu,", j + 1);
        print_num(f[j]);
        putchar(',');
        print_num(f2[j]);
        putchar(',');
        print_num((f2[j] - f[j]) / f[j]);
        if (r->out) printf(",%s", r->out[j] ? "out" : "in");
        putchar('\n');
        /* consistent-mass elements bound the exact frequencies from above
         * (Rayleigh-Ritz): a finite element value clearly below the
         * certified transfer matrix one means roundoff has corrupted the
         * eigenproblem (a mesh too fine or too graded) */
        double below = (f[j] - f2[j]) / f[j];
        if (below > 10 * c->nt.o->tol && below > 1e-8 && c->nbelow++ == 0)
            fprintf(stderr,
                    "%s: warning: %smode %zu: fem is %.3g below tmm; "
                    "consistent-mass elements converge from above, so the finite element "
                    "eigenproblem is corrupted by roundoff (try fewer --elements)\n",
                    c->nt.o->shown, at_angle(c->nt.m, r->angle_deg, ", ", b, sizeof b), j + 1, below);
    }
    if (r->n != r->nfem)
        fprintf(stderr, "%s: %stmm found %zu and fem %zu frequencies\n", c->nt.o->shown,
                at_angle(c->nt.m, r->angle_deg, ": ", b, sizeof b), r->n, r->nfem);
}

/* --fmax: rows of varying length, appended (angle, then its values). */
static tf_status collect_row(sweep_client *c, const tf_sweep_row *r, tf_diag *d)
{
    size_t need = c->rows_len + 1 + r->n;
    if (need > c->rows_cap) {
        size_t nc = c->rows_cap ? 2 * c->rows_cap : 4096;
        while (nc < need) nc *= 2;
        double *nr = nc <= SIZE_MAX / sizeof *nr ? realloc(c->rows, nc * sizeof *nr) : NULL;
        if (!nr) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
        c->rows = nr;
        c->rows_cap = nc;
    }
    size_t *nn = realloc(c->rown, (r->index + 1) * sizeof *nn);
    if (!nn) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    c->rown = nn;
    c->rows[c->rows_len++] = r->angle_deg;
    for (size_t j = 0; j < r->n; j++) c->rows[c->rows_len++] = r->freq_hz[j];
    c->rown[r->index] = r->n;
    if (r->n > c->maxn) c->maxn = r->n;
    return TF_OK;
}

static void print_collected(const sweep_client *c, size_t nang)
{
    printf("angle_deg");
    for (size_t j = 0; j < c->maxn; j++) printf(",f%zu_hz", j + 1);
    putchar('\n');
    for (size_t i = 0, at = 0; i < nang; i++) {
        print_num(c->rows[at]);
        for (size_t j = 0; j < c->maxn; j++) {
            putchar(',');
            if (j < c->rown[i]) print_num(c->rows[at + 1 + j]);
        }
        putchar('\n');
        at += 1 + c->rown[i];
    }
}

/* --track: what the step to this row showed, on stderr (track.h). */
static void track_notes(const char *sh, const tf_track_event *ev, double from, double to)
{
    if (ev->ncross)
        fprintf(stderr, "%s: track: crossing of f%zu and f%zu between %.10g and %.10g deg", sh, ev->cross[0] + 1,
                ev->cross[1] + 1, ev->cross_from, to);
    if (ev->ncross > 1) fprintf(stderr, " (and %zu more pairs)", ev->ncross - 1);
    if (ev->ncross) fputc('\n', stderr);
    if (ev->nveer)
        fprintf(stderr, "%s: track: veer of f%zu and f%zu between %.10g and %.10g deg", sh, ev->veer[0] + 1,
                ev->veer[1] + 1, from, to);
    if (ev->nveer > 1) fprintf(stderr, " (and %zu more pairs)", ev->nveer - 1);
    if (ev->nveer) fputc('\n', stderr);
    if (ev->nlost)
        fprintf(stderr, "%s: warning: track: f%zu lost between %.10g and %.10g deg (MAC %.3g after refinement): "
                "it follows another mode from there\n", sh, ev->lost + 1, from, to, ev->lost_mac);
}

/* --track: the tracked values of row r into c->tf, and its notes. */
static tf_status track_row(sweep_client *c, const tf_sweep_row *r, tf_diag *d)
{
    tf_track_event ev;
    tf_status st = tf_track_row(c->trk, r, c->tf, &ev, d);
    if (st != TF_OK) return st;
    if (r->index > 0) track_notes(c->nt.o->shown, &ev, c->tlast, r->angle_deg);
    c->tlast = r->angle_deg;
    return TF_OK;
}

/* --track: the tracker of c's columns at crank speed rpm over the planes
 * of the sweep (TF_SWEEP_IN | TF_SWEEP_OUT); 0 or the exit code. */
static int track_open(const opts *o, const tf_model *m, double rpm, unsigned planes, sweep_client *c)
{
    tf_solver_opts so = solver_opts(o, m);
    so.nmodes += TF_TRACK_EXTRA;
    tf_diag d = { 0, "" };
    tf_status st = tf_track_alloc(m, &so, rpm, c->cap, &c->trk, &d);
    if (st == TF_OK && planes & TF_SWEEP_OUT) st = tf_track_set_planes(c->trk, planes, &d);
    if (st == TF_OK && !(c->tf = malloc(c->cap * sizeof *c->tf))) st = tf_diag_set(&d, TF_ERR_NOMEM, 0, "out of memory");
    return st == TF_OK ? 0 : report(o, st, &d, o->has_speed ? 0 : m->speed_line, "set-up");
}

static void track_close(sweep_client *c)
{
    tf_track_free(c->trk);
    free(c->tf);
}

static tf_status sweep_row(void *ctx, const tf_sweep_row *r, tf_diag *d)
{
    sweep_client *c = ctx;
    note_row(&c->nt, r);
    if (r->nzero_out && !c->oop_zero_noted) {
        c->oop_zero_noted = 1;
        fprintf(stderr, "%s: note: %zu out-of-plane zero-frequency modes (free motion out of the plane) "
                "not listed\n", c->nt.o->shown, r->nzero_out);
    }
    if (c->trk) {
        tf_status st = track_row(c, r, d);
        if (st != TF_OK) return st;
        print_num(r->angle_deg);
        for (size_t j = 0; j < c->cap; j++) {
            putchar(',');
            print_num(c->tf[j]);
        }
        putchar('\n');
    } else if (c->compare) {
        compare_row(c, r);
    } else if (!c->collect) {
        print_num(r->angle_deg);
        for (size_t j = 0; j < r->n; j++) {
            putchar(',');
            print_num(r->freq_hz[j]);
        }
        putchar('\n');
    } else {
        tf_status st = collect_row(c, r, d);
        if (st != TF_OK) return st;
    }
    /* each row reaches the output whole, and a write error ends the run
     * at the next row (exit 1, as for a request that cannot be carried
     * out: exit 4 is kept for out of memory and internal errors) */
    if (fflush(stdout) != 0 || ferror(stdout))
        return tf_diag_set(d, TF_ERR_USAGE, 0, "write error on standard output: %s", strerror(errno));
    if (r->block_end) {
        if (c->tty && r->count > 1)
            fprintf(stderr, "\r%s: angle %.6g deg (%zu/%zu)", prog, r->angle_deg, r->index + 1, r->count);
    }
    return TF_OK;
}

/* The angles of sweep / compare on sw: a range, or (compare without one,
 * or a structure) the one configuration asked. */
static int sweep_angles(const opts *o, const tf_model *m, int compare, tf_sweep *sw, long *line)
{
    int single = compare && !o->reachable && (o->has_angle || !(o->has_from || o->has_to || o->has_step || m->has_sweep));
    if (m->drive.present && o->reachable && tf_sweep_angle_determines(sw)) return set_reachable(o, m, sw, line);
    if (m->drive.present && !single) return set_range(o, m, sw, line);
    long double a;
    warn_angle_ignored(o, m);
    tf_sweep_set_at(sw, chosen_angle(o, m, &a, line));
    return 0;
}

/* The planes of sweep (TF_SWEEP_IN | TF_SWEEP_OUT) as freq chooses them;
 * -1 after a usage error. */
static int sweep_planes(const opts *o, const tf_model *m)
{
    int plane = freq_plane(o, m);
    if (plane < 0) return -1;
    return (plane & PLANE_IN ? TF_SWEEP_IN : 0) | (plane & PLANE_OUT ? TF_SWEEP_OUT : 0);
}

static int cmd_sweep_like(const opts *o, const tf_model *m, int compare)
{
    if (!m->drive.present && !compare) {
        fprintf(stderr, "%s: %s: the case has no drive (a structure): nothing to sweep; use freq\n",
                prog, o->shown);
        return EXIT_USAGE;
    }
    sweep_client c;
    memset(&c, 0, sizeof c);
    c.nt = (notes){ o, m, 0, 0, 0, 0, 0 };
    c.compare = compare;
    c.collect = o->has_fmax && !compare;
    c.tty = isatty(STDERR_FILENO);
    c.cap = solver_opts(o, m).nmodes;
    int planes = sweep_planes(o, m);
    if (planes < 0) return EXIT_USAGE;
    c.planes = planes;
    if (planes & TF_SWEEP_OUT) note_torsion_g(o, m);
    tf_sweep *sw = NULL;
    long line = 0;
    int rc = open_sweep_planes(o, m, compare, (unsigned)planes, &sw);
    if (!rc) rc = sweep_angles(o, m, compare, sw, &line);
    if (!rc && o->track) rc = track_open(o, m, chosen_rpm(o, m), (unsigned)planes, &c);
    size_t nang = sw ? tf_sweep_count(sw) : 0;
    if (!rc) {
        rc = run_sweep(sw, line, sweep_header, sweep_row, &c.nt);
        if (c.tty && nang > 1) fputc('\n', stderr);
        if (c.nbelow > 1) fprintf(stderr, "%s: warning: fem below tmm in %zu rows\n", o->shown, c.nbelow);
        if (c.collect && !rc) print_collected(&c, nang);
    }
    free(c.rows);
    free(c.rown);
    track_close(&c);
    tf_sweep_free(sw);
    return rc;
}

/* ---- shape ---------------------------------------------------------------- */
/* The configuration asked by --angle / the case into cfg; 0 or exit code. */
/* The configuration at the chosen crank angle (a structure: its
 * reference) into cfg, saying nothing; *line: the record of the angle. */
static tf_status place_quiet(const opts *o, const tf_model *m, tf_kin *kin, tf_config *cfg, long *line, tf_diag *d)
{
    *line = 0;
    if (!m->drive.present) {
        tf_config_reference(m, cfg);
        return TF_OK;
    }
    long double buf;
    const long double *a = chosen_angle(o, m, &buf, line);
    return tf_kin_at(kin, a ? *a : tf_kin_reference_angle(kin), cfg, d);
}

static int place(const opts *o, const tf_model *m, tf_kin *kin, tf_config *cfg, notes *nt)
{
    warn_angle_ignored(o, m);
    long line;
    tf_diag d = { 0, "" };
    tf_status st = place_quiet(o, m, kin, cfg, &line, &d);
    if (st != TF_OK) return report(o, st, &d, line, "kinematics");
    if (m->drive.present) note_deadcentre(nt, tf_kin_condition(kin), cfg->crank_deg);
    return 0;
}

static int shape_print(const opts *o, const tf_model *m, tf_solver *sol, const tf_config *cfg,
                       tf_shape_point *pts, notes *nt)
{
    tf_diag d = { 0, "" };
    double f = 0;
    tf_status st = tf_solver_shape(sol, cfg, o->mode, SHAPE_POINTS, pts, &f, &d);
    if (st != TF_OK) {
        char b[64];
        if (st == TF_ERR_CASE) return report(o, st, &d, preload_line(m), "preload");
        if (st != TF_ERR_USAGE && st != TF_ERR_NOMEM && st != TF_ERR_INTERNAL && st != TF_ERR_BUCKLED)
            st = TF_ERR_NUMERIC;
        fprintf(stderr, "%s: %s: %smethod %s: %s\n", prog, o->shown,
                at_angle(m, cfg->crank_deg, ": ", b, sizeof b), o->method == TF_METHOD_FEM ? "fem" : "tmm",
                diag_text(&d, st));
        return exit_of(st);
    }
    fprintf(stderr, "%s: mode %zu: %.12g Hz\n", o->shown, o->mode, f);
    if (o->method == TF_METHOD_FEM) note_roundoff(nt, tf_solver_fem_roundoff(sol), cfg->crank_deg);
    printf("link,s,x,y,dx,dy\n");
    for (size_t i = 0; i < m->nlink * SHAPE_POINTS; i++) {
        const tf_shape_point *p = &pts[i];
        printf("%s,%.15g,%.15g,%.15g,%.15g,%.15g\n", m->link[p->link].name, p->s + 0.0,
               p->x + 0.0, p->y + 0.0, p->dx + 0.0, p->dy + 0.0);
    }
    return 0;
}

/* One configuration and a solver at the chosen speed, for shape and preload. */
typedef struct {
    tf_kin *kin;
    tf_config *cfg;
    tf_solver *sol;
} one_config;

static void one_free(one_config *c)
{
    tf_solver_free(c->sol);
    tf_config_free(c->cfg);
    tf_kin_free(c->kin);
}

/* Set up c and place it at the chosen angle; 0 or the exit code. */
static int one_open(const opts *o, const tf_model *m, one_config *c, notes *nt)
{
    tf_solver_opts so = solver_opts(o, m);
    tf_diag d = { 0, "" };
    memset(c, 0, sizeof *c);
    tf_status st = tf_kin_alloc(m, &c->kin, &d);
    if (st == TF_OK) st = tf_solver_alloc(m, &so, &c->sol, &d);
    if (st == TF_OK) st = tf_solver_set_speed(c->sol, chosen_rpm(o, m), &d);
    if (st == TF_OK && !(c->cfg = tf_config_alloc(m))) st = tf_diag_set(&d, TF_ERR_NOMEM, 0, "out of memory");
    if (st != TF_OK) return report(o, st, &d, o->has_speed ? 0 : m->speed_line, "set-up");
    return place(o, m, c->kin, c->cfg, nt);
}

/* ---- shape and energy over both planes (docs/out-of-plane.md) ------------------ */
/* The lowest k frequencies of each plane asked at cfg: in plane by a
 * solver of capacity k (*sk, the caller frees it), out of plane on *ow
 * (the caller frees it), or with fem (--method fem) by the finite elements
 * (tf_oop_fem; *ro its roundoff estimate) with the preload into np (room
 * for 3 per link, 0 without one); *nin, *nout found; 0 or the exit code. */
static int planes_lowest(const opts *o, const tf_model *m, int plane, const tf_config *cfg, size_t k, int fem,
                         tf_solver **sk, tf_oop **ow, double *fin, size_t *nin, double *fout, size_t *nout, double *np,
                         double *ro)
{
    tf_diag d = { 0, "" };
    tf_solver_opts so = solver_opts(o, m);
    size_t nz = 0;
    so.nmodes = k;
    so.fmax_hz = 0;
    *nin = *nout = 0;
    tf_status st = TF_OK;
    int pre = preloaded(o, m);
    long line = pre ? preload_line(m) : 0;
    if (plane & PLANE_IN) {
        st = tf_solver_alloc(m, &so, sk, &d);
        if (st == TF_OK && pre) st = tf_solver_set_speed(*sk, chosen_rpm(o, m), &d);
        if (st == TF_OK) st = tf_solver_run(*sk, cfg, NULL, 0, fin, k, nin, &nz, &d);
        if (st != TF_OK) return report(o, st, &d, line, "in plane");
    }
    if (!(plane & PLANE_OUT)) return 0;
    note_torsion_g(o, m);
    memset(np, 0, 3 * m->nlink * sizeof *np);
    st = tf_oop_alloc(m, 0, ow, &d);
    if (st == TF_OK && pre) st = oop_preload(o, m, cfg, so, *ow, np, &d);
    if (st == TF_OK && fem) st = tf_oop_fem(m, cfg, so.nel, k, 0, pre ? np : NULL, fout, k, nout, ro, &d);
    else if (st == TF_OK) st = tf_oop_run(*ow, cfg, k, 0, o->tol, NULL, 0, fout, k, nout, &nz, &d);
    return st == TF_OK ? 0 : report(o, st, &d, line, "out of plane");
}

/* The plane and the rank within it of mode `mode` (1-based) of the merged
 * ascending list (an in-plane frequency first where both are equal);
 * 0 when there are fewer. */
static size_t merged_rank(size_t mode, const double *fin, size_t nin, const double *fout, size_t nout, int *out)
{
    size_t i = 0, k = 0;
    for (size_t r = 0; r < mode; r++) {
        if (i >= nin && k >= nout) return 0;
        *out = !(k >= nout || (i < nin && fin[i] <= fout[k]));
        if (*out) k++;
        else i++;
    }
    return *out ? k : i;
}

/* shape with out-of-plane modes: columns dz,twist added. */
static int shape_planes(const opts *o, const tf_model *m, int plane, tf_shape_point *pts, notes *nt)
{
    tf_kin *kin = NULL;
    tf_config *cfg = NULL;
    tf_solver *sk = NULL;
    tf_oop *ow = NULL;
    tf_diag d = { 0, "" };
    size_t k = o->mode, nin = 0, nout = 0;
    int fem = o->method == TF_METHOD_FEM;
    double *fin = malloc(k * sizeof *fin), *fout = malloc(k * sizeof *fout), f = 0, ro = 0, ro2 = 0;
    double *np = malloc(3 * m->nlink * sizeof *np);
    tf_status st = fin && fout && np ? tf_kin_alloc(m, &kin, &d) : TF_ERR_NOMEM;
    if (st == TF_OK && !(cfg = tf_config_alloc(m))) st = TF_ERR_NOMEM;
    int rc = st != TF_OK ? report(o, st, &d, 0, "set-up") : place(o, m, kin, cfg, nt);
    if (!rc) rc = planes_lowest(o, m, plane, cfg, k, fem, &sk, &ow, fin, &nin, fout, &nout, np, &ro);
    int out = 0;
    size_t r = rc ? 0 : merged_rank(k, fin, nin, fout, nout, &out);
    if (!rc && r == 0) {
        fprintf(stderr, "%s: %s: mode %zu: only %zu modes found\n", prog, o->shown, k, nin + nout);
        rc = EXIT_NUMERIC;
    }
    if (!rc) {
        if (out && fem)
            st = tf_oop_fem_shape(m, cfg, solver_opts(o, m).nel, r, preloaded(o, m) ? np : NULL, SHAPE_POINTS, pts,
                                  &f, &ro2, &d);
        else if (out)
            st = tf_oop_shape(ow, cfg, f = fout[r - 1], SHAPE_POINTS, pts, &d);
        else
            st = tf_solver_shape(sk, cfg, r, SHAPE_POINTS, pts, &f, &d);
        if (st != TF_OK) rc = report(o, st, &d, 0, "mode shape");
    }
    if (!rc && fem) note_roundoff(nt, fmax(fmax(ro, ro2), sk ? tf_solver_fem_roundoff(sk) : 0.0), cfg->crank_deg);
    if (!rc) {
        fprintf(stderr, "%s: mode %zu: %.12g Hz (%s plane)\n", o->shown, o->mode, f, out ? "out of" : "in");
        printf("link,s,x,y,dx,dy,dz,twist\n");
        for (size_t i = 0; i < m->nlink * SHAPE_POINTS; i++) {
            const tf_shape_point *p = &pts[i];
            printf("%s,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g\n", m->link[p->link].name, p->s + 0.0,
                   p->x + 0.0, p->y + 0.0, p->dx + 0.0, p->dy + 0.0, p->dz + 0.0, p->twist + 0.0);
        }
    }
    tf_oop_free(ow);
    tf_solver_free(sk);
    tf_config_free(cfg);
    tf_kin_free(kin);
    free(fin);
    free(fout);
    free(np);
    return rc;
}

static int cmd_shape(const opts *o, const tf_model *m)
{
    notes nt = { o, m, 0, 0, 0, 0, 0 };
    int plane = freq_plane(o, m);
    if (plane < 0) return EXIT_USAGE;
    one_config c;
    tf_shape_point *pts = m->nlink <= SIZE_MAX / SHAPE_POINTS / sizeof *pts
                              ? malloc(m->nlink * SHAPE_POINTS * sizeof *pts) : NULL;
    if (pts && plane & PLANE_OUT) {
        int rc = shape_planes(o, m, plane, pts, &nt);
        free(pts);
        return rc;
    }
    int rc = pts ? one_open(o, m, &c, &nt) : report(o, TF_ERR_NOMEM, NULL, 0, "set-up");
    if (!rc) rc = shape_print(o, m, c.sol, c.cfg, pts, &nt);
    if (pts) one_free(&c);
    free(pts);
    return rc;
}

/* ---- preload ------------------------------------------------------------------ */
static int preload_print(const opts *o, const tf_model *m, tf_solver *sol, const tf_config *cfg, double *np)
{
    tf_diag d = { 0, "" };
    tf_status st = tf_solver_preload(sol, cfg, np, &d);
    if (st != TF_OK) return report(o, st, &d, preload_line(m), "preload");
    printf("link,s,axial_n,euler_ratio\n");
    for (size_t l = 0; l < m->nlink; l++) {
        const tf_material *mt = &m->mat[m->link[l].mat];
        const tf_section *sc = &m->sec[m->link[l].sec];
        double L = cfg->len[l], pe = 9.8696044010893586188 * mt->E * sc->I / (L * L); /* pi^2 EI/L^2 */
        const double *n = np + 3 * l;
        for (size_t i = 0; i < SHAPE_POINTS; i++) {
            double s = L * (double)i / (double)(SHAPE_POINTS - 1);
            double v = n[0] + s * (n[1] + s * n[2]);
            printf("%s,%.15g,%.15g,%.15g\n", m->link[l].name, s, v + 0.0, v / pe + 0.0);
        }
    }
    return 0;
}

static int cmd_preload(const opts *o, const tf_model *m)
{
    notes nt = { o, m, 0, 0, 0, 0, 0 };
    one_config c;
    double *np = calloc(3 * m->nlink, sizeof *np);
    int rc = np ? one_open(o, m, &c, &nt) : report(o, TF_ERR_NOMEM, NULL, 0, "set-up");
    if (!rc) rc = preload_print(o, m, c.sol, c.cfg, np);
    if (np) one_free(&c);
    free(np);
    return rc;
}

/* ---- energy ------------------------------------------------------------------ */
/* Above this relative difference of a mode's strain and kinetic energies
 * its shape is flagged (an exact mode has them equal to roundoff; the
 * tests see at most about 1e-12). */
#define ENERGY_BALANCE_WARN 1e-6

static const char *const link_param[TF_ENERGY_NLINK] = { "EI", "EA", "kGA", "preload", "rhoA", "rhoI", "rhoIp" };
static const char *const joint_param[TF_ENERGY_NJOINT] = { "mass", "inertia", "kx", "ky", "kt", "tilt_k", "tilt_k2" };
/* the same slots of an out-of-plane mode (solver.h) */
static const char *const link_param_oop[TF_ENERGY_NLINK] = { "EIy", "GJ", "kGA", "preload", "rhoA", "rhoIy",
                                                              "rhoIp" };

/* One row: stiffness (kinetic 0) or mass parameter of energy v. */
static void energy_row(size_t mode, const tf_energy *e, const char *item, const char *param, double v, int kinetic)
{
    double share = v / (kinetic ? e->kinetic : e->strain);
    printf("%zu,", mode);
    print_num(e->freq_hz);
    printf(",%s,%s,%.15g,%.15g\n", item, param, share + 0.0, (kinetic ? -share : share) / 2 + 0.0);
}

/* Mode k (1-based) with energies e[k - 1]: its notes and rows (out: NULL,
 * in plane; else 1 where all[i] is an out-of-plane mode). */
static void energy_mode(const opts *o, const tf_model *m, size_t k, const tf_energy *all, const unsigned char *out)
{
    int oop = out && out[k - 1];
    const char *const *lp = oop ? link_param_oop : link_param;
    const tf_energy *e = &all[k - 1], *prev = k > 1 ? &all[k - 2] : NULL;
    double imb = fabs(e->strain - e->kinetic) / fmax(e->strain, e->kinetic);
    int same = prev && prev->multiplicity > 1 && fabs(e->freq_hz - prev->freq_hz) <= 1e-8 * e->freq_hz;
    if (e->multiplicity > 1 && !same) /* once per repeated frequency */
        fprintf(stderr,
                "%s: note: mode %zu (%.10g Hz) is a repeated frequency (multiplicity %zu): the shares of each of "
                "its modes are those of one arbitrary vector of its eigenspace\n",
                o->shown, k, e->freq_hz, e->multiplicity);
    if (!(imb <= ENERGY_BALANCE_WARN))
        fprintf(stderr,
                "%s: warning: mode %zu (%.10g Hz): strain and kinetic energies differ by %.3g (relative): "
                "the mode shape is inaccurate\n",
                o->shown, k, e->freq_hz, imb);
    for (size_t l = 0; l < m->nlink; l++)
        for (int i = 0; i < TF_ENERGY_NLINK; i++)
            if (oop ? tf_energy_link_listed_oop(m, l, i, e->preload) : tf_energy_link_listed(m, l, i, e->preload))
                energy_row(k, e, m->link[l].name, lp[i], e->link[TF_ENERGY_NLINK * l + i], i >= TF_ENERGY_RHOA);
    for (size_t j = 0; j < m->njoint; j++)
        for (int i = 0; i < TF_ENERGY_NJOINT; i++)
            if (oop ? tf_energy_joint_listed_oop(m, j, i) : tf_energy_joint_listed(m, j, i))
                energy_row(k, e, m->joint[j].name, joint_param[i], e->joint[TF_ENERGY_NJOINT * j + i],
                           i <= TF_ENERGY_INERTIA);
    if (!oop && tf_energy_drive_listed(m)) energy_row(k, e, "drive", "k", e->drive, 0);
}

static int energy_print(const opts *o, const tf_model *m, tf_solver *sol, const tf_config *cfg, tf_energy *e,
                        size_t n, notes *nt)
{
    tf_diag d = { 0, "" };
    size_t nf = 0, nz = 0;
    tf_status st = tf_solver_energy(sol, cfg, n, e, &nf, &nz, &d);
    if (st != TF_OK) {
        char b[64];
        if (st == TF_ERR_CASE || st == TF_ERR_USAGE) return report(o, st, &d, preload_line(m), "energy");
        fprintf(stderr, "%s: %s: %smethod %s: %s\n", prog, o->shown, at_angle(m, cfg->crank_deg, ": ", b, sizeof b),
                o->method == TF_METHOD_FEM ? "fem" : "tmm", diag_text(&d, st));
        return exit_of(st);
    }
    double g[3];
    tf_solver_neglected(sol, g);
    note_neglected_at(nt, cfg->crank_deg, g);
    note_zero(nt, nz);
    if (o->method == TF_METHOD_FEM) note_roundoff(nt, tf_solver_fem_roundoff(sol), cfg->crank_deg);
    printf("mode,freq_hz,item,parameter,share,dlnf_dlnp\n");
    for (size_t k = 0; k < nf; k++) energy_mode(o, m, k + 1, e, NULL);
    return 0;
}

/* energy over both planes: the n lowest modes of the planes selected, each
 * plane's energies (in plane from sk, out of plane from ow) merged in
 * ascending order into e, buf: room for 2 n modes. */
static int energy_merge(const opts *o, const tf_model *m, int plane, const tf_config *cfg, size_t n, tf_energy *e,
                        notes *nt)
{
    tf_solver *sk = NULL;
    tf_oop *ow = NULL;
    tf_diag d = { 0, "" };
    size_t nin = 0, nout = 0, nz = 0;
    tf_energy *ein = e + n, *eout = e + 2 * n;
    int fem = o->method == TF_METHOD_FEM;
    double *fin = malloc(n * sizeof *fin), *fout = malloc(n * sizeof *fout), ro = 0, ro2 = 0;
    double *np = malloc(3 * m->nlink * sizeof *np);
    unsigned char *out = malloc(n);
    int rc = fin && fout && out && np
                 ? planes_lowest(o, m, plane, cfg, n, fem, &sk, &ow, fin, &nin, fout, &nout, np, &ro)
                 : report(o, TF_ERR_NOMEM, NULL, 0, "set-up");
    tf_status st = TF_OK;
    if (!rc && nin) st = tf_solver_energy(sk, cfg, nin, ein, &nin, &nz, &d);
    if (!rc && st == TF_OK && sk) {
        double g[3];
        tf_solver_neglected(sk, g);
        note_neglected_at(nt, cfg->crank_deg, g);
    }
    if (!rc && st == TF_OK) note_zero(nt, nz);
    if (!rc && st == TF_OK && fem && nout)
        st = tf_oop_fem_energy(m, cfg, solver_opts(o, m).nel, nout, preloaded(o, m) ? np : NULL, eout, &nout, &ro2,
                               &d);
    for (size_t i = 0; !rc && !fem && st == TF_OK && i < nout; i++) st = tf_oop_energy(ow, fout[i], &eout[i], &d);
    if (!rc && st != TF_OK) rc = report(o, st, &d, 0, "energy");
    if (!rc && fem) note_roundoff(nt, fmax(fmax(ro, ro2), sk ? tf_solver_fem_roundoff(sk) : 0.0), cfg->crank_deg);
    size_t i = 0, k = 0, r = 0;
    for (; !rc && r < n && (i < nin || k < nout); r++) {
        out[r] = !(k >= nout || (i < nin && ein[i].freq_hz <= eout[k].freq_hz));
        e[r] = out[r] ? eout[k++] : ein[i++];
    }
    if (!rc) {
        printf("mode,freq_hz,item,parameter,share,dlnf_dlnp\n");
        for (size_t q = 0; q < r; q++) energy_mode(o, m, q + 1, e, out);
    }
    tf_oop_free(ow);
    tf_solver_free(sk);
    free(fin);
    free(fout);
    free(np);
    free(out);
    return rc;
}

static int energy_planes(const opts *o, const tf_model *m, int plane, notes *nt)
{
    size_t n = solver_opts(o, m).nmodes, nl = m->nlink * TF_ENERGY_NLINK, nj = m->njoint * TF_ENERGY_NJOINT;
    tf_energy *e = calloc(3 * n, sizeof *e);
    double *buf = calloc(2 * n * (nl + nj) + 1, sizeof *buf);
    tf_kin *kin = NULL;
    tf_config *cfg = NULL;
    tf_diag d = { 0, "" };
    tf_status st = e && buf ? tf_kin_alloc(m, &kin, &d) : TF_ERR_NOMEM;
    if (st == TF_OK && !(cfg = tf_config_alloc(m))) st = TF_ERR_NOMEM;
    int rc = st != TF_OK ? report(o, st, &d, 0, "set-up") : place(o, m, kin, cfg, nt);
    for (size_t k = 0; !rc && k < 2 * n; k++) { /* the planes' own: e[n ..] */
        e[n + k].link = buf + k * (nl + nj);
        e[n + k].joint = e[n + k].link + nl;
    }
    if (!rc) rc = energy_merge(o, m, plane, cfg, n, e, nt);
    tf_config_free(cfg);
    tf_kin_free(kin);
    free(e);
    free(buf);
    return rc;
}

static int cmd_energy(const opts *o, const tf_model *m)
{
    notes nt = { o, m, 0, 0, 0, 0, 0 };
    int plane = freq_plane(o, m);
    if (plane < 0) return EXIT_USAGE;
    if (plane & PLANE_OUT) return energy_planes(o, m, plane, &nt);
    size_t n = solver_opts(o, m).nmodes, nl = m->nlink * TF_ENERGY_NLINK, nj = m->njoint * TF_ENERGY_NJOINT;
    tf_energy *e = calloc(n, sizeof *e);
    double *buf = calloc(n * (nl + nj) + 1, sizeof *buf);
    one_config c;
    int rc = e && buf ? one_open(o, m, &c, &nt) : report(o, TF_ERR_NOMEM, NULL, 0, "set-up");
    if (e && buf) {
        for (size_t k = 0; k < n; k++) {
            e[k].link = buf + k * (nl + nj);
            e[k].joint = e[k].link + nl;
        }
        if (!rc) rc = energy_print(o, m, c.sol, c.cfg, e, n, &nt);
        one_free(&c);
    }
    free(e);
    free(buf);
    return rc;
}

/* ---- buckling ----------------------------------------------------------------- */
typedef struct {
    const opts *o;
    const tf_model *m;
    tf_solver *sol;
    tf_kin *kin;
    tf_config *cfg;
    int plane;          /* PLANE_IN | PLANE_OUT: the planes searched      */
    tf_oop *oop;        /* PLANE_OUT: the out-of-plane workspace          */
    double *n0, *n1;    /* PLANE_OUT: the preload's parts (3 per link)    */
} buckle_ctx;

#define BUCKLE_RTOL 1e-12 /* relative tolerance of the buckling speed's square */

/* The lower of the planes' buckling speeds of b->cfg (out of plane:
 * searched below the in-plane one); *out 1 when it is out of plane. */
static tf_status buckle_planes(buckle_ctx *b, double *rpm, int *found, int *out, tf_diag *d)
{
    tf_status st = TF_OK;
    *out = *found = 0;
    *rpm = 0;
    if (b->plane & PLANE_IN) st = tf_solver_buckling_rpm(b->sol, b->cfg, BUCKLE_RTOL, rpm, found, d);
    if (st != TF_OK || !(b->plane & PLANE_OUT)) return st;
    return tf_oop_buckling_lower(b->oop, b->sol, b->cfg, b->n0, b->n1, BUCKLE_RTOL, HUGE_VAL, rpm, found, out, d);
}

/* Buckling speed at crank angle a, reached from the reference (a fresh
 * placement: used to refine between sweep angles). */
static tf_status buckle_at(buckle_ctx *b, long double a, double *rpm, int *found, int *out, tf_diag *d)
{
    tf_status st = tf_kin_at(b->kin, a, b->cfg, d);
    if (st == TF_OK) st = buckle_planes(b, rpm, found, out, d);
    return st;
}

/* The minimum of the buckling speed between angles lo and hi around the
 * sampled minimum at mid (golden-section search to 1e-6 deg); *best_out:
 * its plane. */
static void buckle_refine(buckle_ctx *b, double lo, double mid, double hi, double *best_rpm, double *best_deg,
                          int *best_out)
{
    const double g = 0.3819660112501051;
    double x = mid, fx = *best_rpm;
    for (int it = 0; it < 60 && hi - lo > 1e-6; it++) {
        double u = (x - lo > hi - x) ? x - g * (x - lo) : x + g * (hi - x), fu;
        int found = 0, out = 0;
        tf_diag d = { 0, "" };
        if (buckle_at(b, u, &fu, &found, &out, &d) != TF_OK || !found) fu = HUGE_VAL;
        if (fu < fx) {
            if (u < x) hi = x; else lo = x;
            x = u;
            fx = fu;
            *best_out = out;
        } else {
            if (u < x) lo = u; else hi = u;
        }
    }
    *best_rpm = fx;
    *best_deg = x;
}

static int buckling_rows(buckle_ctx *b, tf_sweep *sw, long line)
{
    const opts *o = b->o;
    size_t n = tf_sweep_count(sw);
    double best = HUGE_VAL, best_deg = 0;
    size_t ibest = 0;
    int best_out = 0;
    double *ang = calloc(n ? n : 1, sizeof *ang), *val = malloc((n ? n : 1) * sizeof *val);
    if (!ang || !val) {
        free(ang);
        free(val);
        return report(o, TF_ERR_NOMEM, NULL, 0, "buckling");
    }
    printf("angle_deg,rpm_buckle\n");
    int rc = 0;
    for (size_t i = 0; i < n && !rc; i++) {
        tf_diag d = { 0, "" };
        long double a = tf_sweep_angle(sw, i);
        tf_status st = i == 0 ? tf_kin_at(b->kin, a, b->cfg, &d) : tf_kin_step(b->kin, a, b->cfg, &d);
        double rpm = 0;
        int found = 0, out = 0;
        if (st == TF_OK) st = buckle_planes(b, &rpm, &found, &out, &d);
        if (st != TF_OK) {
            rc = report(o, st, &d, line, "buckling");
            break;
        }
        ang[i] = (double)a;
        val[i] = found ? rpm : HUGE_VAL;
        print_num(ang[i]);
        putchar(',');
        if (found) print_num(rpm);
        putchar('\n');
        if (val[i] < best) {
            best = val[i];
            ibest = i;
            best_out = out;
        }
    }
    if (!rc && best < HUGE_VAL) {
        best_deg = ang[ibest];
        if (n > 2 && best > 0) {
            double lo = ang[ibest > 0 ? ibest - 1 : 0], hi = ang[ibest + 1 < n ? ibest + 1 : n - 1];
            buckle_refine(b, lo < hi ? lo : hi, ang[ibest], lo < hi ? hi : lo, &best, &best_deg, &best_out);
        }
        fprintf(stderr, "%s: lowest buckling speed %.10g rpm at crank angle %.10g deg%s\n", o->shown, best, best_deg,
                best_out ? " (out of the plane)" : "");
    } else if (!rc) {
        fprintf(stderr, "%s: no buckling at any speed over these angles\n", o->shown);
    }
    free(ang);
    free(val);
    return rc;
}

static int cmd_buckling(const opts *o, const tf_model *m)
{
    if (!m->drive.present) {
        fprintf(stderr, "%s: %s: the case has no drive (a structure): no running speed\n", prog, o->shown);
        return EXIT_USAGE;
    }
    tf_solver_opts so = solver_opts(o, m);
    so.method = TF_METHOD_TMM;
    so.nmodes = 1;
    so.fmax_hz = 0;
    buckle_ctx b = { o, m, NULL, NULL, tf_config_alloc(m), freq_plane(o, m), NULL, NULL, NULL };
    tf_sweep *sw = NULL;
    long line = 0;
    tf_diag d = { 0, "" };
    if (b.plane < 0) {
        tf_config_free(b.cfg);
        return EXIT_USAGE;
    }
    int rc = open_sweep(o, m, 0, &sw);
    if (!rc) rc = sweep_angles(o, m, 0, sw, &line);
    tf_status st = TF_OK;
    if (!rc) {
        tf_sweep_fault f;
        st = tf_sweep_set_speed(sw, 0.0, &d); /* the check below is kinematic only */
        if (st == TF_OK) st = tf_sweep_check(sw, &f, &d);
        if (st != TF_OK) rc = report(o, st, &d, line, "kinematics");
    }
    if (!rc) st = tf_kin_alloc(m, &b.kin, &d);
    if (!rc && st == TF_OK) st = tf_solver_alloc(m, &so, &b.sol, &d);
    if (!rc && st == TF_OK && b.plane & PLANE_OUT) {
        st = tf_oop_alloc(m, 0, &b.oop, &d);
        b.n0 = malloc(3 * m->nlink * sizeof *b.n0);
        b.n1 = malloc(3 * m->nlink * sizeof *b.n1);
        if (st == TF_OK && (!b.n0 || !b.n1)) st = tf_diag_set(&d, TF_ERR_NOMEM, 0, "out of memory");
    }
    if (!rc && st != TF_OK) rc = report(o, st, &d, 0, "set-up");
    if (!rc && !b.cfg) rc = report(o, TF_ERR_NOMEM, NULL, 0, "set-up");
    if (!rc) rc = buckling_rows(&b, sw, line);
    tf_oop_free(b.oop);
    free(b.n0);
    free(b.n1);
    tf_solver_free(b.sol);
    tf_kin_free(b.kin);
    tf_config_free(b.cfg);
    tf_sweep_free(sw);
    return rc;
}

/* ---- critical --------------------------------------------------------------- */
static tf_status critical_row(void *ctx, const tf_sweep_row *r, tf_diag *d)
{
    (void)d;
    note_row(ctx, r);
    return TF_OK;
}

/* The angles of critical: a range asked, else the whole cycle in
 * CRITICAL_STEPS steps; one configuration when the crank angle does not
 * determine it. */
static int critical_angles(const opts *o, const tf_model *m, tf_sweep *sw, long *line)
{
    long double a;
    if (!tf_sweep_angle_determines(sw)) {
        warn_angle_ignored(o, m);
        tf_sweep_set_at(sw, chosen_angle(o, m, &a, line));
        return 0;
    }
    if (o->reachable) return set_reachable(o, m, sw, line);
    if (o->has_from || o->has_to || o->has_step || m->has_sweep) return set_range(o, m, sw, line);
    *line = m->drive.line;
    tf_diag d = { 0, "" };
    tf_status st = tf_sweep_set_cycle(sw, CRITICAL_STEPS, &d);
    return st == TF_OK ? 0 : report(o, st, &d, *line, "kinematics");
}

/* The lowest buckling speed over the cycle (HUGE_VAL: none), said on stderr. */
static int critical_limit(const opts *o, const tf_model *m, tf_campbell *cb, double *limit)
{
    *limit = HUGE_VAL;
    if (o->frozen || !m->drive.present) return 0;
    tf_diag d = { 0, "" };
    int found = 0;
    double rpm = 0, at = 0;
    tf_status st = tf_campbell_buckling(cb, NULL, NULL, &found, &rpm, &at, &d);
    if (st != TF_OK) return report(o, st, &d, 0, "buckling");
    if (found) {
        *limit = rpm;
        if (rpm < o->rpm_hi)
            fprintf(stderr, "%s: note: the bands stop at the lowest buckling speed, %.10g rpm (crank angle %.10g deg)\n",
                    o->shown, rpm, at);
    }
    return 0;
}

/* critical --track: the crossings and veers of the first tracked sweep. */
static void critical_track_note(void *ctx, const tf_track_event *ev, double from, double to)
{
    const notes *nt = ctx;
    track_notes(nt->o->shown, ev, from, to);
}

/* The work of critical (modes x harmonics x angles, twice that without
 * --frozen: the preload and the buckling scan) against
 * TF_LIMIT_CRITICAL_WORK: 0 or the exit code of a usage error. */
static int critical_work(const opts *o, const tf_model *m, const tf_sweep *sw)
{
    double nm = (double)solver_opts(o, m).nmodes, na = (double)tf_sweep_count(sw);
    double w = nm * (double)o->harmonics * na * (o->frozen ? 1 : 2);
    if (w <= TF_LIMIT_CRITICAL_WORK) return 0;
    fprintf(stderr,
            "%s: %s: critical: %.0f modes x %zu harmonics x %.0f angles%s = %.0f, more than the limit %d: "
            "ask fewer --modes or --harmonics, or a larger --step\n",
            prog, o->shown, nm, o->harmonics, na, o->frozen ? "" : " x 2 (not --frozen)", w, TF_LIMIT_CRITICAL_WORK);
    return EXIT_USAGE;
}

/* The planes of critical (TF_SWEEP_IN | TF_SWEEP_OUT) by the rule of
 * freq: both planes carry the preload of the speeds (not --frozen),
 * gravity and the loads, --track too; -1 after a usage error. */
static int critical_planes(const opts *o, const tf_model *m)
{
    int plane = freq_plane(o, m);
    if (plane < 0) return -1;
    if (plane & PLANE_OUT) note_torsion_g(o, m);
    return (plane & PLANE_IN ? TF_SWEEP_IN : 0) | (plane & PLANE_OUT ? TF_SWEEP_OUT : 0);
}

static int cmd_critical(const opts *o, const tf_model *m)
{
    notes nt = { o, m, 0, 0, 0, 0, 0 };
    tf_sweep *sw = NULL;
    tf_campbell *cb = NULL;
    tf_band *bands = NULL;
    size_t nb = 0;
    long line = 0;
    tf_diag d = { 0, "" };
    int planes = critical_planes(o, m);
    if (planes < 0) return EXIT_USAGE;
    int rc = open_sweep_planes(o, m, 0, (unsigned)planes, &sw);
    if (!rc) rc = critical_angles(o, m, sw, &line);
    if (!rc) {
        tf_sweep_fault f;
        tf_status st = tf_sweep_set_speed(sw, 0.0, &d);
        if (st == TF_OK) st = tf_sweep_check(sw, &f, &d);
        if (st != TF_OK) rc = sweep_failure(&nt, st, &f, &d, line);
    }
    if (!rc) rc = critical_work(o, m, sw);
    if (!rc) {
        tf_campbell_opts co = { solver_opts(o, m), o->harmonics, o->rpm_lo, o->rpm_hi, o->frozen, critical_row, &nt,
                                o->track, critical_track_note, (unsigned)planes };
        tf_status st = tf_campbell_alloc(m, &co, sw, &cb, &d);
        if (st != TF_OK) rc = report(o, st, &d, 0, "critical");
    }
    double limit = HUGE_VAL;
    if (!rc) rc = critical_limit(o, m, cb, &limit);
    if (!rc) {
        tf_status st = tf_campbell_bands(cb, limit, &bands, &nb, &d);
        if (st != TF_OK) rc = report(o, st, &d, line, "critical");
    }
    if (!rc) {
        printf("mode,harmonic,rpm_low,rpm_high\n");
        for (size_t i = 0; i < nb; i++)
            printf("%zu,%zu,%.15g,%.15g\n", bands[i].mode, bands[i].harmonic, bands[i].rpm_low,
                   bands[i].rpm_high);
    }
    free(bands);
    tf_campbell_free(cb);
    tf_sweep_free(sw);
    return rc;
}

/* ---- options -------------------------------------------------------------- */
enum { OPT_ANGLE = 256, OPT_FROM, OPT_TO, OPT_STEP, OPT_MODES, OPT_FMAX, OPT_METHOD,
       OPT_ELEMENTS, OPT_TOL, OPT_MODE, OPT_RPM, OPT_HARMONICS, OPT_THREADS, OPT_FROZEN, OPT_REACHABLE, OPT_TRACK, OPT_HELP, OPT_VERSION,
       OPT_PLANE };

static const struct option longopts[] = {
    { "angle", required_argument, NULL, OPT_ANGLE },
    { "from", required_argument, NULL, OPT_FROM },
    { "to", required_argument, NULL, OPT_TO },
    { "step", required_argument, NULL, OPT_STEP },
    { "modes", required_argument, NULL, OPT_MODES },
    { "fmax", required_argument, NULL, OPT_FMAX },
    { "method", required_argument, NULL, OPT_METHOD },
    { "elements", required_argument, NULL, OPT_ELEMENTS },
    { "tol", required_argument, NULL, OPT_TOL },
    { "mode", required_argument, NULL, OPT_MODE },
    { "rpm", required_argument, NULL, OPT_RPM },
    { "harmonics", required_argument, NULL, OPT_HARMONICS },
    { "frozen", no_argument, NULL, OPT_FROZEN },
    { "reachable", no_argument, NULL, OPT_REACHABLE },
    { "track", no_argument, NULL, OPT_TRACK },
    { "threads", required_argument, NULL, OPT_THREADS },
    { "plane", required_argument, NULL, OPT_PLANE },
    { "help", no_argument, NULL, OPT_HELP },
    { "version", no_argument, NULL, OPT_VERSION },
    { NULL, 0, NULL, 0 },
};

/* --rpm FROM:TO */
static int parse_rpm(const char *a, opts *o)
{
    const char *colon = strchr(a, ':');
    char buf[128];
    if (!colon) {
        if (!parse_double(a, &o->speed) || !(o->speed >= 0))
            return usage_error("--rpm needs a crank speed >= 0 (rev/min), or FROM:TO for critical, not '%s'", a);
        o->has_speed = 1;
        return 0;
    }
    if ((size_t)(colon - a) >= sizeof buf)
        return usage_error("--rpm needs FROM:TO, not '%s'", a);
    memcpy(buf, a, (size_t)(colon - a));
    buf[colon - a] = '\0';
    if (!parse_double(buf, &o->rpm_lo) || !parse_double(colon + 1, &o->rpm_hi) ||
        o->rpm_lo < 0 || o->rpm_hi <= o->rpm_lo)
        return usage_error("--rpm needs FROM:TO with 0 <= FROM < TO, not '%s'", a);
    o->has_rpm = 1;
    return 0;
}

/* An option with a value: 0 or the exit code of a usage error. */
static int set_option(opts *o, int c, const char *a)
{
    switch (c) {
    case OPT_ANGLE:
        if (!parse_double_e(a, &o->angle, &o->angle_e)) return usage_error("--angle needs a number, not '%s'", a);
        o->has_angle = 1;
        break;
    case OPT_FROM:
        if (!parse_double_e(a, &o->from, &o->from_e)) return usage_error("--from needs a number, not '%s'", a);
        o->has_from = 1;
        break;
    case OPT_TO:
        if (!parse_double_e(a, &o->to, &o->to_e)) return usage_error("--to needs a number, not '%s'", a);
        o->has_to = 1;
        break;
    case OPT_STEP:
        if (!parse_double_e(a, &o->step, &o->step_e) || o->step == 0)
            return usage_error("--step needs a non-zero number, not '%s'", a);
        o->has_step = 1;
        break;
    case OPT_MODES:
        if (!parse_size(a, &o->modes) || o->modes > TF_LIMIT_MODES)
            return usage_error("--modes needs a positive integer (at most %d), not '%s'", TF_LIMIT_MODES, a);
        o->has_modes = 1;
        break;
    case OPT_FMAX:
        if (!parse_double(a, &o->fmax) || o->fmax <= 0 || o->fmax > MAX_FMAX_HZ)
            return usage_error("--fmax needs a positive number of Hz (at most %g), not '%s'", MAX_FMAX_HZ, a);
        o->has_fmax = 1;
        break;
    case OPT_METHOD:
        if (strcmp(a, "tmm") == 0) o->method = TF_METHOD_TMM;
        else if (strcmp(a, "fem") == 0) o->method = TF_METHOD_FEM;
        else return usage_error("--method is tmm or fem, not '%s'", a);
        break;
    case OPT_ELEMENTS:
        if (!parse_size(a, &o->elements) || o->elements > 100000)
            return usage_error("--elements needs a positive integer, not '%s'", a);
        break;
    case OPT_TOL:
        if (!parse_double(a, &o->tol) || !(o->tol > 0) || o->tol >= 1)
            return usage_error("--tol needs a number in (0, 1), not '%s'", a);
        if (o->tol < 1e-15) o->tol = 1e-15;
        break;
    case OPT_MODE:
        if (!parse_size(a, &o->mode) || o->mode > TF_LIMIT_MODES)
            return usage_error("--mode needs a positive integer (at most %d), not '%s'", TF_LIMIT_MODES, a);
        o->has_mode = 1;
        break;
    case OPT_RPM:
        return parse_rpm(a, o);
    case OPT_FROZEN:
        o->frozen = 1;
        break;
    case OPT_REACHABLE:
        o->reachable = 1;
        break;
    case OPT_TRACK:
        o->track = 1;
        break;
    case OPT_HARMONICS:
        if (!parse_size(a, &o->harmonics) || o->harmonics > 1000)
            return usage_error("--harmonics needs a positive integer, not '%s'", a);
        break;
    case OPT_THREADS:
        if (!parse_size(a, &o->threads) || o->threads > 1024)
            return usage_error("--threads needs a positive integer, not '%s'", a);
        break;
    case OPT_PLANE:
        if (strcmp(a, "in") == 0) o->plane = PLANE_IN;
        else if (strcmp(a, "out") == 0) o->plane = PLANE_OUT;
        else if (strcmp(a, "both") == 0) o->plane = PLANE_IN | PLANE_OUT;
        else return usage_error("--plane is in, out or both, not '%s'", a);
        break;
    }
    return 0;
}

static int parse_opts(int argc, char **argv, opts *o, int *done)
{
    *done = 0;
    opterr = 0;
    optind = 1;
    int c;
    /* "-" as an argument is the case, not an option: getopt leaves it alone. */
    while ((c = getopt_long(argc, argv, ":h", longopts, NULL)) != -1) {
        switch (c) {
        case 'h':
        case OPT_HELP:
            fputs(help_text, stdout);
            *done = 1;
            return 0;
        case OPT_VERSION:
            printf("tmfreq %s\n", TF_VERSION);
            *done = 1;
            return 0;
        case ':':
            return usage_error("option '%s' needs an argument", argv[optind - 1]);
        default: {
            if ((c < OPT_ANGLE || c > OPT_TRACK) && c != OPT_PLANE)
                return usage_error("unknown option '%s'", argv[optind - 1]);
            int rc = set_option(o, c, optarg);
            if (rc) return rc;
        }
        }
    }
    return 0;
}

/* The options energy does not take: 0 or the exit code. */
static int check_energy(const opts *o)
{
    if (o->has_mode) return usage_error("energy takes --modes N (the lowest N modes), not --mode");
    if (o->has_fmax) return usage_error("energy takes --modes N, not --fmax");
    if (o->has_from || o->has_to || o->has_step || o->reachable)
        return usage_error("energy is computed at one crank angle (--angle DEG), not over a range");
    return 0;
}

/* The command and its arguments (after the options): 0 or exit code. */
static int check_command(opts *o, int npos, char **pos)
{
    static const char *cmds[] = { "freq", "sweep", "compare", "shape", "critical", "check", "preload", "buckling",
                                  "energy" };
    int known = 0;
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++)
        if (strcmp(o->cmd, cmds[i]) == 0) known = 1;
    if (!known) return usage_error("unknown command '%s'", o->cmd);
    if (npos < 2) return usage_error("%s needs a CASE file ('-' for standard input)", o->cmd);
    if (npos > 2) return usage_error("unexpected argument '%s'", pos[2]);
    o->path = pos[1];
    o->shown = strcmp(o->path, "-") == 0 ? "<stdin>" : o->path;
    if (strcmp(o->cmd, "shape") == 0 && !o->has_mode)
        return usage_error("%s needs --mode K", "shape");
    if (strcmp(o->cmd, "critical") == 0 && !o->has_rpm)
        return usage_error("%s needs --rpm FROM:TO", "critical");
    if (strcmp(o->cmd, "critical") != 0 && o->has_rpm)
        return usage_error("--rpm FROM:TO is a speed range of critical; %s takes --rpm N (one speed)", o->cmd);
    if (strcmp(o->cmd, "critical") == 0 && o->has_speed)
        return usage_error("critical takes a speed range --rpm FROM:TO, not one speed");
    if (strcmp(o->cmd, "buckling") == 0 && o->has_speed)
        return usage_error("buckling finds the speed itself: no --rpm");
    if (o->track && strcmp(o->cmd, "sweep") != 0 && strcmp(o->cmd, "critical") != 0)
        return usage_error("--track is an option of sweep and critical, not of %s", o->cmd);
    if (o->track && o->has_fmax)
        return usage_error("--track follows a number of modes: give --modes N, not --fmax");
    if (o->track && o->has_modes && o->modes > TF_TRACK_MAX)
        return usage_error("--track follows at most %d modes, not %zu", TF_TRACK_MAX, o->modes);
    if (o->plane & PLANE_OUT && strcmp(o->cmd, "freq") != 0 && strcmp(o->cmd, "sweep") != 0 &&
        strcmp(o->cmd, "shape") != 0 && strcmp(o->cmd, "energy") != 0 && strcmp(o->cmd, "critical") != 0 &&
        strcmp(o->cmd, "compare") != 0 && strcmp(o->cmd, "buckling") != 0)
        return usage_error("--plane %s: only freq, sweep, compare, buckling, shape, energy and critical compute "
                           "out-of-plane modes", o->plane & PLANE_IN ? "both" : "out");
    if (o->plane & PLANE_OUT && o->method == TF_METHOD_FEM && strcmp(o->cmd, "freq") != 0 &&
        strcmp(o->cmd, "compare") != 0 && strcmp(o->cmd, "shape") != 0 && strcmp(o->cmd, "energy") != 0)
        return usage_error("--plane %s: %s solves out of plane by the transfer matrix method only (freq, shape, "
                           "energy and compare by the finite elements too)", o->plane & PLANE_IN ? "both" : "out",
                           o->cmd);
    if (strcmp(o->cmd, "energy") == 0) return check_energy(o);
    return 0;
}

/* The most elements per link for which the finite element problem of the
 * plane (0 in, 1 out) has at most TF_LIMIT_FEM_UNKNOWNS unknowns; 0 when
 * it cannot be counted (the command reports the failure itself). */
static size_t most_elements(const tf_model *m, int plane)
{
    size_t nj = 0, per = 3 * m->nlink; /* the joint unknowns, those of one element more per link */
    tf_diag d = { 0, "" };
    if (per == 0 || tf_fem_unknowns(m, 1, plane, &nj, &d) != TF_OK) return 0;
    return nj < TF_LIMIT_FEM_UNKNOWNS ? (TF_LIMIT_FEM_UNKNOWNS - nj) / per + 1 : 1;
}

/* --elements against TF_LIMIT_FEM_UNKNOWNS when the command solves by the
 * finite element method, for each problem it solves so (compare and freq
 * --method fem out of the plane too, with the planes of freq_plane): 0 or
 * the exit code of a usage error. */
static int check_elements(const opts *o, const tf_model *m)
{
    int fem = strcmp(o->cmd, "compare") == 0 || (o->method == TF_METHOD_FEM && strcmp(o->cmd, "check") != 0 &&
                                                 strcmp(o->cmd, "buckling") != 0);
    int out = (strcmp(o->cmd, "compare") == 0 || strcmp(o->cmd, "freq") == 0) &&
              (o->plane ? (o->plane & PLANE_OUT) != 0 : tf_model_has_oop(m));
    int in = !o->plane || (o->plane & PLANE_IN);
    if (!fem) return 0;
    size_t mi = in ? most_elements(m, 0) : 0, mo = out ? most_elements(m, 1) : 0;
    if (mi > 0 && o->elements > mi && !(mo > 0 && mo < mi)) {
        fprintf(stderr,
                "%s: %s: --elements %zu: the finite element model would have more than %d unknowns (the limit of "
                "its banded eigenproblem); this case takes at most %zu elements per link\n",
                prog, o->shown, o->elements, TF_LIMIT_FEM_UNKNOWNS, mi);
        return EXIT_USAGE;
    }
    if (mo > 0 && o->elements > mo) {
        char also[80] = "";
        if (in) snprintf(also, sizeof also, " (%zu in the plane: --plane in)", mi);
        fprintf(stderr,
                "%s: %s: --elements %zu: the out-of-plane finite element model would have more than %d unknowns "
                "(the limit of its banded eigenproblem); this case takes at most %zu elements per link out of the "
                "plane%s\n",
                prog, o->shown, o->elements, TF_LIMIT_FEM_UNKNOWNS, mo, also);
        return EXIT_USAGE;
    }
    return 0;
}

/* Read the case and run the command on it: 0 or exit code. */
static int run_command(const opts *o)
{
    tf_model *m = NULL;
    tf_diag d = { 0, "" };
    tf_status st = tf_case_read_path(o->path, &m, &d);
    if (st != TF_OK) {
        if (st == TF_ERR_CASE) return case_error(o, &d, 1);
        fprintf(stderr, "%s: %s\n", prog, diag_text(&d, st));
        return exit_of(st);
    }
    /* every command but check solves: the joint unknowns' limit first */
    if (strcmp(o->cmd, "check") != 0 && (st = tf_model_check_solvable(m, &d)) != TF_OK) {
        tf_model_free(m);
        return case_error(o, &d, 1);
    }
    print_warnings(m, o->shown);
    int rc = check_elements(o, m);
    if (rc) {
        tf_model_free(m);
        return rc;
    }
    if (strcmp(o->cmd, "check") == 0) rc = cmd_check(o, m);
    else if (strcmp(o->cmd, "freq") == 0) rc = cmd_freq(o, m);
    else if (strcmp(o->cmd, "sweep") == 0) rc = cmd_sweep_like(o, m, 0);
    else if (strcmp(o->cmd, "compare") == 0) rc = cmd_sweep_like(o, m, 1);
    else if (strcmp(o->cmd, "shape") == 0) rc = cmd_shape(o, m);
    else if (strcmp(o->cmd, "preload") == 0) rc = cmd_preload(o, m);
    else if (strcmp(o->cmd, "buckling") == 0) rc = cmd_buckling(o, m);
    else if (strcmp(o->cmd, "energy") == 0) rc = cmd_energy(o, m);
    else rc = cmd_critical(o, m);
    tf_model_free(m);
    return rc;
}

int tf_cli_main(int argc, char **argv)
{
    opts o;
    memset(&o, 0, sizeof o);
    o.method = TF_METHOD_TMM;
    o.elements = DEFAULT_ELEMENTS;
    o.tol = DEFAULT_TOL;
    o.harmonics = 1;
    int done = 0;
    int rc = parse_opts(argc, argv, &o, &done);
    if (rc) return rc;
    int npos = argc - optind;
    char **pos = argv + optind;
    if (done) {
        /* --help, --version: printed */
    } else if (npos < 1) {
        fprintf(stderr, "%s: no command\n", prog);
        usage_line(stderr);
        return EXIT_USAGE;
    } else if (strcmp(pos[0], "help") == 0) {
        if (npos < 2) fputs(help_text, stdout);
        else rc = cmd_help(pos[1]);
    } else {
        o.cmd = pos[0];
        rc = check_command(&o, npos, pos);
        if (!rc) rc = run_command(&o);
    }
    if ((fflush(stdout) != 0 || ferror(stdout)) && !rc) {
        fprintf(stderr, "%s: write error: %s\n", prog, strerror(errno));
        rc = EXIT_USAGE;
    }
    return rc;
}
