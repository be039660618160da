/* Benchmark: time per configuration of a crank-angle sweep, by method.
 * usage: bench_sweep CASE [--method tmm|fem] [--modes N] [--tol T]
 *                         [--elements N] [--angles N] [--repeat R] [--threads T]
 *                         [--rpm N]
 * Prints CSV: case,method,modes,tol,elements,angles,repeat,median_sweep_s,
 *             median_per_config_us,evals_per_config
 * Each repeat runs the product's own sweep (sweep.h, as `tmfreq sweep`
 * does: kinematic check, positions, chunks with continuation) over `angles`
 * angles of a full turn from the reference angle (one configuration for a
 * structure).  Times are CPU time of this process, summed over its threads
 * (default 1), so a busy machine does not inflate them. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_errno.h>

#include "tmfreq/case.h"
#include "tmfreq/kinematics.h"

/* A position solver, or NULL (reported where it is used). */
static tf_kin *new_kin(const tf_model *m)
{
    tf_kin *k = NULL;
    return tf_kin_alloc(m, &k, NULL) == TF_OK ? k : NULL;
}
#include "tmfreq/sweep.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmpd(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static tf_status count_evals(void *ctx, const tf_sweep_row *r, tf_diag *d)
{
    (void)d;
    *(size_t *)ctx += r->nevals;
    return TF_OK;
}

/* The sweep's angles: nang of a full turn from the reference angle. */
static tf_status set_angles(tf_sweep *s, const tf_model *m, size_t nang, tf_diag *d)
{
    if (!m->drive.present) {
        tf_sweep_set_at(s, NULL);
        return TF_OK;
    }
    tf_kin *k = new_kin(m);
    if (!k) return tf_diag_set(d, TF_ERR_NOMEM, 0, "out of memory");
    long double a0 = tf_kin_reference_angle(k), step = 360.0L / (long double)nang;
    tf_kin_free(k);
    return tf_sweep_set_range(s, a0, a0 + step * (long double)(nang - 1), step, d);
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    if (argc < 2) {
        fprintf(stderr, "usage: bench_sweep CASE [options]\n");
        return 1;
    }
    const char *path = argv[1];
    tf_sweep_opts so = { { TF_METHOD_TMM, 6, 0.0, 1e-10, 8 }, 0, 1, 0, 0 };
    tf_solver_opts *o = &so.solver;
    size_t nang = 360, rep = 7;
    double rpm = 0; /* --rpm N: the running-speed preload at N rev/min */
    for (int i = 2; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--method")) o->method = strcmp(argv[i + 1], "fem") ? TF_METHOD_TMM : TF_METHOD_FEM;
        else if (!strcmp(argv[i], "--modes")) o->nmodes = (size_t)atol(argv[i + 1]);
        else if (!strcmp(argv[i], "--tol")) o->tol = atof(argv[i + 1]);
        else if (!strcmp(argv[i], "--elements")) o->nel = (size_t)atol(argv[i + 1]);
        else if (!strcmp(argv[i], "--angles")) nang = (size_t)atol(argv[i + 1]);
        else if (!strcmp(argv[i], "--repeat")) rep = (size_t)atol(argv[i + 1]);
        else if (!strcmp(argv[i], "--threads")) so.threads = (size_t)atol(argv[i + 1]);
        else if (!strcmp(argv[i], "--rpm")) rpm = atof(argv[i + 1]);
        else { fprintf(stderr, "bench_sweep: unknown option %s\n", argv[i]); return 1; }
    }
    if (nang == 0 || rep == 0) {
        fprintf(stderr, "bench_sweep: --angles and --repeat must be positive\n");
        return 1;
    }
    tf_model *m = NULL;
    tf_diag d = { 0, "" };
    if (tf_case_read_path(path, &m, &d) != TF_OK) {
        fprintf(stderr, "%s:%ld: %s\n", path, d.line, d.msg);
        return 2;
    }
    tf_sweep *s = NULL;
    double *times = malloc(rep * sizeof *times);
    tf_status st = times ? tf_sweep_alloc(m, &so, &s, &d) : tf_diag_set(&d, TF_ERR_NOMEM, 0, "out of memory");
    if (st == TF_OK) st = set_angles(s, m, nang, &d);
    if (st == TF_OK) st = tf_sweep_set_speed(s, rpm, &d);
    size_t evals = 0;
    for (size_t r = 0; st == TF_OK && r < rep; r++) {
        tf_sweep_fault f;
        evals = 0;
        double t0 = now();
        st = tf_sweep_run(s, count_evals, &evals, &f, &d);
        times[r] = now() - t0;
        if (st != TF_OK)
            fprintf(stderr, "bench_sweep: %s: angle %zu (%.10g deg): ", path, f.index, f.angle_deg);
    }
    int rc = 0;
    if (st != TF_OK) {
        fprintf(stderr, "%s\n", d.msg);
        rc = 3;
    } else {
        size_t n = tf_sweep_count(s);
        qsort(times, rep, sizeof *times, cmpd);
        double med = times[rep / 2];
        printf("%s,%s,%zu,%g,%zu,%zu,%zu,%.6g,%.6g,%.4g\n", path, o->method == TF_METHOD_TMM ? "tmm" : "fem",
               o->nmodes, o->tol, o->method == TF_METHOD_FEM ? o->nel : 0, n, rep, med,
               1e6 * med / (double)n, o->method == TF_METHOD_TMM ? (double)evals / (double)n : 0.0);
    }
    free(times);
    tf_sweep_free(s);
    tf_model_free(m);
    return rc;
}
