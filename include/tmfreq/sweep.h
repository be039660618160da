/* tmfreq: natural frequencies over a range of crank angles (a sweep).
 *
 * A workspace in the GSL style: tf_sweep_alloc for one model and one set of
 * solver options, then the angles (tf_sweep_set_range, tf_sweep_set_cycle or
 * tf_sweep_set_at), then tf_sweep_run, which calls a row callback once per
 * angle, in angle order; tf_sweep_free.
 *
 * What a run does:
 *  - first the kinematic check (tf_sweep_check): where the crank cannot turn
 *    fully, the whole sweep's positions are walked on a separate position
 *    solver, so that a sweep that cannot be assembled fails before any row,
 *    with the message of the first unreachable angle;
 *  - then blocks of up to 256 angles: the configurations in order (the
 *    positions continue from angle to angle), then the frequencies in
 *    parallel (OpenMP) by chunks of 16 angles; within a chunk each angle's
 *    root search starts from the previous angle's frequencies (solver.h
 *    guesses), the chunk's first angle is solved from scratch.  The chunks do
 *    not depend on the number of threads: the rows are bit-identical for any
 *    thread count;
 *  - compare mode: at each angle the transfer matrix frequencies and the
 *    finite element ones (solver.method is then ignored);
 *  - planes with TF_SWEEP_OUT: at each angle also (or, without
 *    TF_SWEEP_IN, only) the out-of-plane frequencies of the same
 *    configuration (docs/out-of-plane.md), their roots continued from the
 *    previous angle's out-of-plane roots in the same chunk; the row then
 *    holds the lowest nmodes of the planes selected (with fmax_hz, every
 *    one below it of each plane), merged in ascending order (an in-plane
 *    value first where two are equal).  With a preload the out-of-plane
 *    problem carries the axial forces of the in-plane static solution
 *    (docs/out-of-plane.md), and the check before any row covers its
 *    buckling too.  In compare mode each plane is also solved by the
 *    finite element model (fem.h, tf_fem_solve_plane) and each merged
 *    transfer matrix value is paired with the finite element value of
 *    the same plane and rank (fem_hz, nfem: as long as there is one);
 *
 * Angles in degrees (crank angle, unwrapped as in kinematics.h), frequencies
 * in Hz, ascending, repeated roots repeated.
 *
 * Ownership: the model must outlive the workspace; the workspace owns its
 * position solvers, configurations, solvers and row buffers.  A row and its
 * arrays are owned by the workspace and valid only during the callback.
 * Errors: every fallible call returns a tf_status and fills the caller's
 * tf_diag; tf_sweep_check and tf_sweep_run also say where in a
 * tf_sweep_fault.  No stdio; never exits.  A workspace is used by one
 * thread at a time (it starts its own threads inside tf_sweep_run).
 */
#ifndef TMFREQ_SWEEP_H
#define TMFREQ_SWEEP_H

#include <stddef.h>

#include "tmfreq/model.h"
#include "tmfreq/solver.h"
#include "tmfreq/status.h"

typedef struct {
    tf_solver_opts solver; /* method, modes, fmax, tol, elements (solver.h: with
                              fmax_hz > 0, nmodes is the most per angle)       */
    int compare;           /* 1: transfer matrix and finite element at each angle */
    size_t threads;        /* 0: OpenMP's default (all cores); at most 16 are used */
    size_t shape_points;   /* > 0 (not with compare): each row also carries the
                              mode shapes of its frequencies, this many points
                              per link (solver.h tf_solver_shapes)             */
    unsigned planes;       /* TF_SWEEP_IN | TF_SWEEP_OUT; 0: TF_SWEEP_IN.  With
                              TF_SWEEP_OUT: the transfer matrix (or compare);
                              shapes of both planes (shape.h: dz and twist out
                              of plane), not with compare                      */
} tf_sweep_opts;

enum { TF_SWEEP_IN = 1, TF_SWEEP_OUT = 2 };

/* One angle's results, handed to the row callback. */
typedef struct {
    size_t index;          /* 0-based position of the angle in the sweep        */
    size_t count;          /* angles in the sweep                               */
    double angle_deg;      /* crank angle, deg (0 for a model without a drive)  */
    const double *freq_hz; /* n frequencies, Hz (compare: the transfer matrix;
                              TF_SWEEP_OUT: both planes merged)                */
    size_t n;
    const double *fem_hz;  /* compare: nfem finite element frequencies (with
                              TF_SWEEP_OUT paired with freq_hz by plane and
                              rank); else NULL                                 */
    size_t nfem;
    size_t nzero;          /* zero-frequency modes, not listed (kinematics.h;
                              in plane: 0 without TF_SWEEP_IN)                 */
    double fem_roundoff;   /* finite element solves: tf_solver_fem_roundoff; else 0 */
    double kin_condition;  /* tf_kin_condition of this configuration (1 without a drive) */
    size_t nevals;         /* transfer matrix solves: evaluations of the frequency
                              function (tf_solver_evals; TF_SWEEP_OUT: of both
                              problems); else 0                                */
    int block_end;         /* 1 on the last row of a block solved together: the
                              rows so far are final (a streaming client flushes) */
    double neglected[3];   /* at a speed: tf_solver_neglected of this angle's solve */
    const tf_shape_point *shapes; /* shape_points > 0: n shapes of nlink *
                              shape_points points each, mode after mode; else NULL */
    const unsigned char *out; /* TF_SWEEP_OUT: n flags, 1 where freq_hz[i] is an
                              out-of-plane frequency; else NULL                */
    size_t nzero_out;      /* TF_SWEEP_OUT: out-of-plane zero-frequency modes
                              (oop.h tf_oop_zero_modes), not listed; else 0    */
} tf_sweep_row;

/* Row callback: a status other than TF_OK stops the run, which returns it
 * (stage TF_SWEEP_STAGE_CLIENT). */
typedef tf_status (*tf_sweep_row_fn)(void *ctx, const tf_sweep_row *row, tf_diag *d);

typedef enum {
    TF_SWEEP_STAGE_NONE = 0,
    TF_SWEEP_STAGE_KINEMATICS, /* the positions (TF_ERR_CASE: unreachable angle)   */
    TF_SWEEP_STAGE_TMM,        /* the transfer matrix solve                        */
    TF_SWEEP_STAGE_FEM,        /* the finite element solve                         */
    TF_SWEEP_STAGE_CLIENT      /* the row callback                                 */
} tf_sweep_stage;

/* Where a check or run failed. */
typedef struct {
    tf_sweep_stage stage;
    size_t index;          /* the angle's position in the sweep                 */
    double angle_deg;      /* its crank angle, deg (solves: of the configuration) */
    double kin_condition;  /* solves: tf_kin_condition of the configuration (the
                              row's field, for a row never delivered); else 1 */
} tf_sweep_fault;

typedef struct tf_sweep tf_sweep;

/* Workspace for model m (kept by pointer) and options o (copied).
 * TF_ERR_NOMEM, or TF_ERR_USAGE for options no solver accepts; *out = NULL
 * on failure. */
tf_status tf_sweep_alloc(const tf_model *m, const tf_sweep_opts *o, tf_sweep **out, tf_diag *d);

/* The crank speed of the sweep's solvers, rpm >= 0 (solver.h
 * tf_solver_set_speed); with a speed, gravity or a load, tf_sweep_check
 * also checks every angle's configuration for buckling under its preload
 * before any row (TF_ERR_BUCKLED, stage TF_SWEEP_STAGE_TMM or _FEM, the
 * angle in the fault). */
tf_status tf_sweep_set_speed(tf_sweep *s, double rpm, tf_diag *d);
void tf_sweep_free(tf_sweep *s); /* NULL: nothing */

/* 1 when the model has a drive and the crank angle determines its
 * configuration (kinematics.h): the only models with more than one
 * configuration to sweep. */
int tf_sweep_angle_determines(const tf_sweep *s);

/* Crank angle i (0-based, < tf_sweep_count) of the angles set, deg
 * (unwrapped as in kinematics.h); the reference angle for tf_sweep_set_at(NULL). */
long double tf_sweep_angle(const tf_sweep *s, size_t i);

/* Angles from_deg, from_deg + step_deg, ..., to_deg (included; a last step
 * may be shorter), each from_deg + i*step_deg in long double (pass the
 * numbers as read, tf_model_ext).  The crank is first brought from the
 * reference configuration to from_deg.  TF_ERR_USAGE when step_deg is zero
 * or points away from to_deg, for more than 1e7 angles, and without a
 * drive (nothing to sweep). */
tf_status tf_sweep_set_range(tf_sweep *s, long double from_deg, long double to_deg,
                             long double step_deg, tf_diag *d);

/* nsteps + 1 angles sampling the crank's cycle: a full turn from the
 * reference angle when the crank turns fully, else from one limit position
 * to the other (tf_kin_range).  TF_ERR_USAGE when the crank angle does not
 * determine the configuration; the kinematics' errors otherwise. */
tf_status tf_sweep_set_cycle(tf_sweep *s, size_t nsteps, tf_diag *d);

/* One configuration: at *angle_deg, or at the reference crank angle when
 * angle_deg is NULL; without a drive the reference configuration (the
 * angle is not used). */
void tf_sweep_set_at(tf_sweep *s, const long double *angle_deg);

/* Angles of the sweep set (0 before a set_* call succeeded). */
size_t tf_sweep_count(const tf_sweep *s);

/* The kinematic check: every configuration of the sweep can be assembled
 * (a range the crank cannot turn fully is walked angle by angle; a single
 * configuration is placed).  tf_sweep_run does it first unless it was done
 * since the last set_* call.  Errors: stage TF_SWEEP_STAGE_KINEMATICS, the
 * kinematics' status and message (TF_ERR_CASE for an unreachable angle). */
tf_status tf_sweep_check(tf_sweep *s, tf_sweep_fault *fault, tf_diag *d);

/* Run the sweep: row(ctx, ...) for every angle in order.  On a failure the
 * rows before the failing angle have been delivered and the run stops:
 * kinematic errors as tf_sweep_check; a solver's TF_ERR_USAGE (more
 * frequencies below fmax_hz than solver.nmodes) as it is, its other failures
 * as TF_ERR_NUMERIC except TF_ERR_NOMEM and TF_ERR_INTERNAL; the callback's
 * status.  fault may be NULL. */
tf_status tf_sweep_run(tf_sweep *s, tf_sweep_row_fn row, void *ctx, tf_sweep_fault *fault,
                       tf_diag *d);

#endif
