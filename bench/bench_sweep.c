/* Benchmark: time per configuration of a crank-angle sweep, by method.
 * usage: bench_sweep CASE [--method tmm|fem] [--modes N] [--tol T]
 *                         [--elements N] [--angles N] [--repeat R]
 * Prints CSV: case,method,modes,tol,elements,angles,repeat,median_sweep_s,
 *             median_per_config_us,evals_per_config
 * The kinematics (positions at every angle) are solved once, outside the
 * timed loop: the figure is the frequency solution per configuration.
 * Each repeat runs the whole sweep with continuation from the previous
 * angle's roots, as `tmfreq sweep` does.  Times are CPU time of this
 * (single-threaded) process, so a busy machine does not inflate them. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_errno.h>

#include "tmfreq/case.h"
#include "tmfreq/kinematics.h"
#include "tmfreq/solver.h"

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

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    if (argc < 2) {
        fprintf(stderr, "usage: bench_sweep CASE [options]\n");
        return 1;
    }
    const char *path = argv[1];
    tf_solver_opts o = { TF_METHOD_TMM, 6, 0.0, 1e-10, 8 };
    size_t nang = 360, rep = 7;
    for (int i = 2; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--method")) o.method = strcmp(argv[i + 1], "fem") ? TF_METHOD_TMM : TF_METHOD_FEM;
        else if (!strcmp(argv[i], "--modes")) o.nmodes = (size_t)atol(argv[i + 1]);
        else if (!strcmp(argv[i], "--tol")) o.tol = atof(argv[i + 1]);
        else if (!strcmp(argv[i], "--elements")) o.nel = (size_t)atol(argv[i + 1]);
        else if (!strcmp(argv[i], "--angles")) nang = (size_t)atol(argv[i + 1]);
        else if (!strcmp(argv[i], "--repeat")) rep = (size_t)atol(argv[i + 1]);
        else { fprintf(stderr, "bench_sweep: unknown option %s\n", argv[i]); return 1; }
    }
    tf_model *m = NULL;
    tf_diag d;
    if (tf_case_read_path(path, &m, &d) != TF_OK) {
        fprintf(stderr, "%s:%ld: %s\n", path, d.line, d.msg);
        return 2;
    }
    tf_kin *k = tf_kin_alloc(m);
    tf_config **cfg = calloc(nang, sizeof *cfg);
    double a0 = tf_kin_reference_angle(k);
    for (size_t i = 0; i < nang; i++) {
        cfg[i] = tf_config_alloc(m);
        tf_status st = !m->drive.present ? (tf_config_reference(m, cfg[i]), TF_OK)
                     : i == 0 ? tf_kin_at(k, a0, cfg[i], &d)
                              : tf_kin_step(k, a0 + 360.0 * (double)i / (double)nang, cfg[i], &d);
        if (st != TF_OK) {
            fprintf(stderr, "bench_sweep: %s: kinematics: %s\n", path, d.msg);
            return 2;
        }
    }
    tf_solver *s = tf_solver_alloc(m, &o);
    double *f = malloc(o.nmodes * sizeof *f), *prev = malloc(o.nmodes * sizeof *prev);
    double *times = malloc(rep * sizeof *times);
    size_t evals = 0;
    for (size_t r = 0; r < rep; r++) {
        size_t np = 0;
        evals = 0;
        double t0 = now();
        for (size_t i = 0; i < nang; i++) {
            size_t n, nz;
            if (tf_solver_run(s, cfg[i], np ? prev : NULL, np, f, o.nmodes, &n, &nz, &d) != TF_OK) {
                fprintf(stderr, "bench_sweep: %s: angle %zu: %s\n", path, i, d.msg);
                return 3;
            }
            evals += tf_solver_stats(s)->nevals;
            memcpy(prev, f, n * sizeof *f);
            np = n;
        }
        times[r] = now() - t0;
    }
    qsort(times, rep, sizeof *times, cmpd);
    double med = times[rep / 2];
    printf("%s,%s,%zu,%g,%zu,%zu,%zu,%.6g,%.6g,%.4g\n", path, o.method == TF_METHOD_TMM ? "tmm" : "fem",
           o.nmodes, o.tol, o.method == TF_METHOD_FEM ? o.nel : 0, nang, rep, med,
           1e6 * med / (double)nang, o.method == TF_METHOD_TMM ? (double)evals / (double)nang : 0.0);
    for (size_t i = 0; i < nang; i++) tf_config_free(cfg[i]);
    free(cfg); free(f); free(prev); free(times);
    tf_solver_free(s);
    tf_kin_free(k);
    tf_model_free(m);
    return 0;
}
