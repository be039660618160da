/* tmfreq: natural frequencies of one configuration, by either method.
 *
 * Ties kinematics (zero-mode count), the transfer matrix engine (tmm.h) with
 * the certified root search (roots.h), and the finite element cross-check
 * (fem.h) behind one call, so the command line and the benchmarks share it.
 * Frequencies in Hz, ascending, repeated roots repeated.  Kernel: no stdio.
 */
#ifndef TMFREQ_SOLVER_H
#define TMFREQ_SOLVER_H

#include <stddef.h>

#include "tmfreq/kinematics.h"
#include "tmfreq/model.h"
#include "tmfreq/shape.h"

typedef enum { TF_METHOD_TMM = 0, TF_METHOD_FEM } tf_method;

typedef struct {
    tf_method method;
    size_t nmodes;     /* the lowest non-zero frequencies wanted; with fmax_hz
                          > 0 the most a run returns (the solver's capacity:
                          its buffers are sized from it at alloc)           */
    double fmax_hz;    /* > 0: every frequency below it, Hz                  */
    double tol;        /* relative tolerance of the TMM root search          */
    size_t nel;        /* FEM elements per link                              */
} tf_solver_opts;

typedef struct tf_solver tf_solver;

/* A solver for model m (finalised; it must outlive the solver) with options
 * o (copied).  On success *out owns a new solver (tf_solver_free).  Errors:
 * TF_ERR_NOMEM (the message says for what), TF_ERR_USAGE (nmodes too large
 * to size), TF_ERR_CASE (more links, joints or joint unknowns than their
 * limits: tf_model_check_solvable), TF_ERR_INTERNAL (no model).  GSL: the library's only use of GSL
 * is the root search, which works on return codes; tf_solver_alloc turns
 * GSL's default handler (which aborts) off with gsl_set_error_handler_off(),
 * a process-wide setting, so a caller needs to do nothing. */
tf_status tf_solver_alloc(const tf_model *m, const tf_solver_opts *o, tf_solver **out, tf_diag *d);
void tf_solver_free(tf_solver *s);

/* Frequencies of configuration c.  guess_hz (may be NULL): nguess predicted
 * roots, ascending, e.g. the previous sweep angle's, used only to start the
 * brackets (the count still certifies every root); those beyond nmodes
 * predict roots a run cannot return and are not used.  freq_hz has room
 * for cap values; a run returns at most min(cap, nmodes) of them:
 * TF_ERR_USAGE with *n = the number found when there are more below
 * fmax_hz.  *nzero = zero-frequency modes (not listed). */
tf_status tf_solver_run(tf_solver *s, const tf_config *c, const double *guess_hz, size_t nguess,
                        double *freq_hz, size_t cap, size_t *n, size_t *nzero, tf_diag *d);

/* Mode shape of mode `mode` (1-based, counting non-zero frequencies) in
 * configuration c: its frequency in *freq_hz and npts points per link in pts
 * (room for nlink*npts; see shape.h).  TMM: the null vector of the
 * frequency determinant at the root; FEM: the eigenvector. */
tf_status tf_solver_shape(tf_solver *s, const tf_config *c, size_t mode, size_t npts,
                          tf_shape_point *pts, double *freq_hz, tf_diag *d);

/* Mode shapes of every frequency the last tf_solver_run found (it ran on
 * configuration c, which must not have changed since): npts points per
 * link for each of them, mode after mode (pts: room for n*nlink*npts, n
 * the number of frequencies of that run), sampled and normalised as
 * tf_solver_shape does.  TMM: the null vector at each root found (no new
 * root search); FEM: the eigenvectors of a new solve.  A repeated
 * frequency gives one vector of its eigenspace, the same for each copy.
 * TF_ERR_USAGE before any run. */
tf_status tf_solver_shapes(tf_solver *s, const tf_config *c, size_t npts, tf_shape_point *pts, tf_diag *d);

/* FEM: the last solve's roundoff level relative to its modes (fem.h
 * roundoff_rel); 0 for TMM. */
double tf_solver_fem_roundoff(const tf_solver *s);
#define TF_FEM_ROUNDOFF_WARN 1e-2 /* above it the CLI warns */

/* The running speed (docs/speed.md): crank speed rpm (rev/min, >= 0) for
 * the following runs, shapes and preloads.  With a speed, gravity or a load
 * (model.h) every configuration carries the quasi-static preload: the
 * linear static solution of the frozen configuration under gravity, the
 * loads and the d'Alembert loads of the rigid-body motion at that speed;
 * its axial forces enter the bending of every link (beam-columns).
 * Without any of them nothing of this runs.  Errors: TF_ERR_USAGE (rpm not
 * finite or negative), TF_ERR_CASE (a speed without a drive), TF_ERR_NOMEM.
 * A later run then fails with TF_ERR_CASE when the model has a
 * zero-frequency mode (the preload needs a held model), and with
 * TF_ERR_BUCKLED when the preloaded configuration buckles (its message
 * names the angle, the speed and the number of buckled modes). */
tf_status tf_solver_set_speed(tf_solver *s, double rpm, tf_diag *d);
double tf_solver_speed(const tf_solver *s);

/* The relative sizes of the rotating-frame terms the running-speed model
 * neglects (docs/speed.md), from the last run at a speed: out[0] spin
 * softening (phi_l' Omega / omega_1)^2, out[1] Coriolis phi_l' Omega /
 * omega_1, out[2] tangential phi_l'' Omega^2 / omega_1^2, the largest over
 * the links (omega_1 the lowest frequency found); zeros without a speed. */
void tf_solver_neglected(const tf_solver *s, double out[3]);

/* The number of frequencies the following runs find, at most the nmodes
 * the solver was made for (its capacity), not with fmax_hz: TF_ERR_USAGE. */
tf_status tf_solver_set_modes(tf_solver *s, size_t nmodes);

/* Only the checks of a run with a preload, at the solver's speed: the
 * model is held and configuration c does not buckle (TF_ERR_BUCKLED
 * otherwise).  TF_OK at once without a preload. */
tf_status tf_solver_check(tf_solver *s, const tf_config *c, tf_diag *d);

/* The preload's axial force of every link in configuration c at the
 * solver's speed: npoly[3 l .. 3 l + 2] = (n0, n1, n2), N(s) = n0 + n1 s +
 * n2 s^2 (N, tension positive, s in m from end A). */
tf_status tf_solver_preload(tf_solver *s, const tf_config *c, double *npoly, tf_diag *d);

/* The same split by speed, whatever the solver's speed: the preload at
 * crank speed Omega (rad/s) is n0 + Omega^2 n1 (3 per link each, as
 * npoly; n0 from gravity and the loads, n1 the inertia's per (rad/s)^2).
 * A model without a drive has n1 = 0. */
tf_status tf_solver_preload_parts(tf_solver *s, const tf_config *c, double *n0, double *n1, tf_diag *d);

/* The lowest crank speed at which configuration c buckles (transfer matrix
 * solvers): *found = 0 when it does not (nothing in compression, or no
 * buckling before the compression reaches 1000 times a link's Euler load);
 * else *rpm, 0 when gravity and loads buckle it at rest.  A root of the
 * buckled-mode count in Omega^2 (monotone: docs/speed.md) by bisection to
 * the relative tolerance rtol in Omega^2. */
tf_status tf_solver_buckling_rpm(tf_solver *s, const tf_config *c, double rtol, double *rpm, int *found,
                                 tf_diag *d);

/* Energy distribution of a mode (docs/cli.md, `energy`).  For a mode phi
 * at omega (rad/s) of K phi = omega^2 M phi, at an arbitrary common scale
 * (only ratios mean anything), in J:
 *   link[TF_ENERGY_NLINK l + i]: link l's strain energies (EI: bending,
 *     int M^2/(2 EI); EA: axial, int N^2/(2 EA); KGA: shear, int Q^2/(2 kGA),
 *     Timoshenko links; PRELOAD: geometric, int N0 w'^2/2 with the preload
 *     N0 held fixed, 0 without one) and kinetic energies (RHOA: omega^2
 *     int rho A (u^2 + w^2)/2; RHOI: omega^2 int rho I psi^2/2, Timoshenko);
 *   joint[TF_ENERGY_NJOINT j + i]: joint j's kinetic energies (MASS:
 *     omega^2 m |d|^2/2; INERTIA: omega^2 J theta^2/2 on its welded group,
 *     pivot or elastic drive) and its springs' strain energies (KX, KY:
 *     kx dx^2/2, ky dy^2/2; KT: kt theta^2/2);
 *   drive: an elastic drive's k theta^2/2;
 *   strain, kinetic: the totals, equal for an exact mode (their relative
 *     difference is the energy balance check);
 *   preload: 1 when the configuration carries a preload (the PRELOAD terms
 *     are then listed).
 * Every parameter p here enters K or M linearly, so for a simple mode
 *   d ln f / d ln p = +E_p / (2 strain) (stiffness), -E_p / (2 kinetic) (mass)
 * (Rayleigh).  multiplicity: the number of natural frequencies at freq_hz
 * (the count's jump across it); above 1 the energies are those of one
 * arbitrary vector of the eigenspace.  The caller provides link (nlink *
 * TF_ENERGY_NLINK) and joint (njoint * TF_ENERGY_NJOINT). */
enum { TF_ENERGY_EI, TF_ENERGY_EA, TF_ENERGY_KGA, TF_ENERGY_PRELOAD, TF_ENERGY_RHOA, TF_ENERGY_RHOI,
       TF_ENERGY_RHOIP, TF_ENERGY_NLINK };
enum { TF_ENERGY_MASS, TF_ENERGY_INERTIA, TF_ENERGY_KX, TF_ENERGY_KY, TF_ENERGY_KT, TF_ENERGY_TILT,
       TF_ENERGY_TILT2, TF_ENERGY_NJOINT };
/* An out-of-plane mode (docs/out-of-plane.md; oop.h) uses the same slots
 * for its own quantities: EI is the bending with E Iy (int M^2/(2 E Iy)),
 * EA the torsion (int Tq^2/(2 G J)), KGA its Timoshenko shear, RHOA
 * omega^2 int rho A w^2/2, RHOI omega^2 int rho Iy psi^2/2 (Timoshenko),
 * RHOIP the torsional inertia omega^2 int rho Ip phi^2/2 (0 in plane);
 * MASS the joint mass on w, TILT and TILT2 the tilt springs about global
 * x and y (k and k2 of the `tilt` record: k (r - r')^2/2 between a
 * rotation group and its joint, or to the frame; 0 in plane); the
 * in-plane joint and drive items are 0. */

typedef struct {
    double freq_hz;          /* the mode's frequency, Hz                      */
    size_t multiplicity;     /* natural frequencies at freq_hz (1: simple)    */
    double *link, *joint;    /* energies, J at the mode's arbitrary scale     */
    double drive;            /* J, same scale                                 */
    double strain, kinetic;  /* totals, J, same scale                         */
    int preload;             /* 1: the PRELOAD terms are listed               */
} tf_energy;

/* Which parameters a listing of the energies shows: link l's parameter i
 * (TF_ENERGY_EI ...): EI, EA, rhoA always, kGA and rhoI for a Timoshenko
 * link, PRELOAD when preload is 1; joint j's parameter i (TF_ENERGY_MASS
 * ...) when the case gives it and it acts (a translating joint's mass and
 * springs, the inertia and kt of a rotation the joint carries); the drive
 * when it is elastic.  The model must be finalised. */
int tf_energy_link_listed(const tf_model *m, size_t l, int i, int preload);
int tf_energy_joint_listed(const tf_model *m, size_t j, int i);
int tf_energy_drive_listed(const tf_model *m);
/* The same for an out-of-plane mode: link l's EI (E Iy), EA (G J), RHOA,
 * RHOIP always, KGA and RHOI for a Timoshenko link, PRELOAD when preload
 * is 1; joint j's MASS where it moves out of plane (not ground or slider)
 * with a mass, TILT and TILT2 where its tilt springs act. */
int tf_energy_link_listed_oop(const tf_model *m, size_t l, int i, int preload);
int tf_energy_joint_listed_oop(const tf_model *m, size_t j, int i);

/* The lowest n modes of configuration c (n at most the solver's capacity;
 * not with fmax_hz) into e[0 .. n-1].  TMM: each from the transfer matrix
 * mode shape (the null vector at the root), its energies integrated along
 * every link by Gauss-Legendre quadrature accurate to roundoff, the
 * multiplicity from the count.  FEM: from the eigenvectors, element by
 * element (fem.h, tf_fem_link_energies), the multiplicity the number of
 * frequencies found within 1e-8 relative (not certified).  *nout:
 * the modes found (fewer than n when the model has fewer); *nzero: the
 * zero-frequency modes (not listed).  With a preload
 * (tf_solver_set_speed) the one of c at the solver's speed.  Errors: those
 * of tf_solver_run and tf_solver_shape; TF_ERR_USAGE for n out of range;
 * TF_ERR_NUMERIC when a mode shape is not found. */
tf_status tf_solver_energy(tf_solver *s, const tf_config *c, size_t n, tf_energy *e, size_t *nout, size_t *nzero,
                           tf_diag *d);

/* tf_solver_buckling_rpm when the caller needs the buckling speed only
 * below rpm_cap (rev/min): *found = 0 also when c does not buckle below it
 * (one count at rpm_cap instead of the search beyond); a speed below the
 * cap is the one tf_solver_buckling_rpm gives, bit for bit (the same
 * bisection). */
tf_status tf_solver_buckling_below(tf_solver *s, const tf_config *c, double rtol, double rpm_cap, double *rpm,
                                   int *found, tf_diag *d);

/* The number of non-zero natural frequencies of configuration c strictly
 * below each of freq_hz[0..n-1] (Hz, >= 0) into count, at the solver's
 * speed (the Wittrick-Williams count of the transfer matrix method, exact:
 * no root is solved); *nzero the zero-frequency modes.  lowest_hz (may be
 * NULL): on entry a prediction of the lowest non-zero frequency (<= 0:
 * none), on return that frequency (0: none), solved as by a run of one
 * mode (tf_solver_neglected then holds its terms).  TF_ERR_USAGE for the
 * FEM or a bad frequency; the errors of a run (a held model, buckling). */
tf_status tf_solver_count(tf_solver *s, const tf_config *c, const double *freq_hz, size_t n, size_t *count,
                          double *lowest_hz, size_t *nzero, tf_diag *d);

/* Evaluations of the frequency function in the last TMM run (0 for FEM). */
size_t tf_solver_evals(const tf_solver *s);

#endif
