/* tmfreq: finite element cross-check of a configuration.
 *
 * Independent of the transfer matrix code: it shares only the model, its
 * map of the joint unknowns and the configuration.  Kernel: no stdio, never
 * exits.
 *
 * Model.  Plane frame elements, `nel` identical ones per link: axial bar
 * (linear) plus bending, Euler-Bernoulli (cubic Hermite), or Timoshenko
 * where the material gives a shear modulus G (interdependent interpolation,
 * Friedman & Kosmatka 1993: constant shear strain per element, exact
 * statics).  Consistent mass, axial and transverse; Timoshenko links add
 * their rotary inertia rho I.  Lumped joint masses and rotary inertias,
 * support springs, ground, the drive (clamped, or a torsional spring to
 * ground), sliders (the translation normal to the guide removed).
 *
 * DOF vector (length res->ndof), in this order:
 *   1. joints, in joint order, each active non-ground joint: (ux, uy), m,
 *      or for a slider one displacement q along its guide, m, with
 *      (ux, uy) = q (cos g, sin g);
 *   2. one rotation per model rotation entry, in m->topo->rot order (welded
 *      group, pinned end, drive-spring end), rad CCW; an end with
 *      m->topo->end_rot == TF_NONE is clamped and has no DOF;
 *   3. interior nodes, link by link, nodes 1..nel-1 from end A, each
 *      (ux, uy, theta), m, m, rad; Timoshenko: theta is the section
 *      rotation psi.
 *
 * Eigenproblem.  K v = lambda M v, lambda = omega^2 (rad^2/s^2), on
 * matrices scaled to O(1) (rotations times the largest link length Lref,
 * K / (max EI / Lref^3), M / (max rho A * Lref)); results are returned in
 * physical units.  The DOFs are ordered by reverse Cuthill-McKee over the
 * element connectivity (a chain or a ladder of links gets a constant half
 * bandwidth bw, a grid about sqrt(n)) and K and M are assembled in LAPACK
 * band storage: memory O(n bw), no n x n matrix.
 *   1. Eigenvalues: the transformed problem M v = mu (K - sigma M) v,
 *      mu = 1 / (lambda - sigma), by LAPACK's dsbgvx (values only; about
 *      6 n^2 bw operations).  Its largest mu are the lowest lambda and are
 *      computed to eps mu_max absolute, so the lowest modes are the
 *      best-conditioned however fine or graded the mesh (the eigenvalues
 *      of the shortest elements, which swamp a direct solve as eps
 *      lambda_max, become the smallest mu).  sigma = -lam0, lam0 the
 *      smallest EI / (rho A L^4) of the links: below every eigenvalue (K -
 *      sigma M is positive definite, a mechanism's zero modes included) and
 *      at the scale of the lowest elastic ones, whose bending eigenvalues are
 *      (beta L)^4 EI / (rho A L^4) with beta L from 1.875 up, so that the
 *      wanted lambda map to mu within a factor of their own spread of the
 *      largest (absolute error about eps (lambda - sigma)^2 / (lambda_0 -
 *      sigma), lambda_0 the lowest eigenvalue: eps lambda for lambda near
 *      -sigma).  With a buckled preload sigma is moved down until
 *      K + K_g - sigma M is positive definite.  For --fmax, every mu above
 *      1 / (lambda_f - sigma).
 *   2. Vectors and refinement: each cluster of (nearly) equal eigenvalues
 *      by block inverse iteration with one banded LU of K - theta M at its
 *      mean (about 2 n bw^2 operations) and Rayleigh-Ritz in the
 *      strain-energy form of K (accurate where the assembled K is not: a
 *      slender link's axial stiffness, a short link's EI/h^3, rounded
 *      entry by entry, change v^T K v by about eps |v|^T |K| |v|; the
 *      strain form does not), until the values settle (at most 4 steps).
 *      The Ritz values are returned; each must lie within 64 times the
 *      roundoff of its transformed value (plus half FEM_CLUSTER_REL of
 *      it), else the iteration found a neighbour: TF_ERR_NUMERIC.
 * The lowest o->nzero eigenvalues are the configuration's zero-frequency
 * modes (tf_kin_zero_modes) and are skipped after a check that they are
 * zero: a refined eigenvalue at or below 1e-8 eps |v|^T |K| |v| is a zero
 * mode (refined, those come out near eps^2 |v|^T |K| |v|; an elastic one
 * that low would have a roundoff_rel above 1e8).  res->vec holds the
 * eigenvectors normalised to v^T M v = 1 (so in m/sqrt(kg) and
 * rad/sqrt(kg)), sign fixed so that the component of largest magnitude
 * (rotations weighed by Lref) is positive; a repeated eigenvalue's vectors
 * are one basis of its eigenspace.
 *
 * Preload (o->preload, optional).  Link l carries the axial force
 * N_l(s) = n0 + n1 s + n2 s^2 (N, tension positive, s = arc length from end
 * A, m), given as preload[3 l .. 3 l + 2] = (n0, n1, n2) in N, N/m, N/m^2.
 * Each element adds its consistent geometric stiffness
 *   K_g = integral over the element of N(s) w'(s)^2 (as a quadratic form),
 * w' the slope of the element's transverse displacement interpolation
 * (cubic Hermite; Timoshenko: the slope of the deflected axis of the
 * interdependent interpolation, not the section rotation), with the
 * element's own piece of N_l.  w' = beta + a Na'(s) + b Nb'(s) (chord
 * rotation plus the end rotations relative to the chord), so a rigid
 * rotation of the chord keeps its string term N beta^2; axial DOFs get no
 * geometric term.  The integrand is a polynomial of degree 6 (N quadratic,
 * w' quadratic), integrated exactly by 4-point Gauss-Legendre (exact to
 * degree 7).  Constant N on an Euler-Bernoulli element gives the classical
 * N/(30 h) [36 3h -36 3h; 3h 4h^2 -3h -h^2; ...].  The eigenproblem is then
 * (K + K_g) v = lambda M v; lambda may be negative (buckled):
 * res->nbuckled is the number of negative eigenvalues of K + K_g (its
 * inertia at omega = 0, by LDL^T; when o->nzero > 0, those below
 * -TF_FEM_BUCKLE_REL lambda_max, so that roundoff on the zero modes is not
 * counted; lambda_max estimated by the largest K_ii/M_ii), and the frequencies returned are those after the nbuckled
 * buckled and the o->nzero zero modes (o->nzero counts the zero modes of
 * K + K_g: a preload that loads a mechanism's motion changes it).  A
 * buckled configuration is not an error: the caller decides.  preload ==
 * NULL: no geometric stiffness, exactly the arithmetic of the model
 * without it; an all-zero preload gives the same numbers bit for bit.
 *
 * Out of plane (tf_fem_solve_plane, plane 1; docs/out-of-plane.md).  The
 * same elements, traversal and targets with the out-of-plane beam of
 * tf_model_beam_oop: per node the rotations (rx, ry) about global x and
 * y (rad) and the displacement w along z (m); in the link's axes the twist
 * e_l . r takes the axial place (linear, G J, consistent torsional mass
 * rho Ip h/6 [2 1; 1 2]), w and the slope dw/ds = -(e_n . r) the bending
 * places (E Iy, rho A; Timoshenko with k G A and rho Iy where the
 * material gives G).  DOF vector on the map of tf_dofmap_build_oop:
 *   1. its rotation pairs (rx, ry), in map order, except the own pair of
 *      a tilted free joint (massless: condensed exactly, the star of its
 *      springs k_i to the joint's rotation groups becoming springs
 *      k_i k_j / sum k between the groups' pairs);
 *   2. its w unknowns (one per free joint, the joint's mass on it);
 *   3. interior nodes, link by link, each (rx, ry, w).
 * Ground and slider joints hold w and their pairs (tilt springs to the
 * frame on the groups' pairs there).  A preload enters as K_g on the slope
 * of w, exactly as in plane.
 *
 * Convergence.  Euler-Bernoulli bending frequencies converge from above
 * like h^4 (h = link length / nel), with or without a preload; axial modes
 * (out of plane: torsion) like h^2; Timoshenko links like h^2 where shear
 * matters.
 *
 * Errors.  Every failure returns its status and, where the function takes a
 * tf_diag, says why in it ("fem: ..."):
 *   TF_ERR_USAGE     nel == 0; neither o->nmodes nor o->fmax_hz asked; a
 *                    frequency limit that is not finite;
 *   TF_ERR_INTERNAL  NULL or inconsistent arguments (a model not finalised,
 *                    a configuration of another model, a link without
 *                    positive EA, EI, rho A, a preload or load that is not
 *                    finite);
 *   TF_ERR_NOMEM     a size overflows size_t, checked before anything is
 *                    allocated: the DOF count, the element table (6 nlink
 *                    nel entries), a DOF count beyond LAPACK's int (the
 *                    banded eigensolver's index range), the band storage
 *                    ((3 bw + 1) x n doubles), the eigenvectors; and
 *                    tf_fem_matrices' dense n x n matrices; or an
 *                    allocation fails (the message names what and how
 *                    large);
 *   TF_ERR_NUMERIC   LAPACK reports a failure; inverse iteration finds
 *                    another eigenvalue than the transformed problem's
 *                    (see above); a preload not bounded below by any
 *                    shift; or o->nzero disagrees with the model:
 *                    a kept eigenvalue is zero to roundoff after
 *                    refinement, or the highest skipped one is not.
 */
#ifndef TMFREQ_FEM_H
#define TMFREQ_FEM_H

#include <stddef.h>

#include "tmfreq/kinematics.h"
#include "tmfreq/model.h"
#include "tmfreq/shape.h"
#include "tmfreq/solver.h"

/* With zero modes to skip, an eigenvalue of K + K_g counts as buckled below
 * -TF_FEM_BUCKLE_REL lambda_max (the zero modes' roundoff in LDL^T is a
 * few n eps lambda_max). */
#define TF_FEM_BUCKLE_REL 1e-12

typedef struct {
    size_t nel;       /* elements per link (>= 1)                          */
    size_t nmodes;    /* number of lowest non-zero frequencies wanted, or  */
    double fmax_hz;   /* > 0: instead every frequency below fmax_hz, Hz    */
    size_t nzero;     /* zero-frequency modes to skip (tf_rigid_zero_modes) */
    int want_vectors; /* 1: keep eigenvectors for mode shapes              */
    const double *preload; /* 3 per link: N_l(s) = n0 + n1 s + n2 s^2 (N,
                            * tension positive, s from end A), or NULL    */
} tf_fem_opts;

typedef struct {
    size_t nfreq;        /* frequencies returned                            */
    double *freq_hz;     /* ascending, Hz                                   */
    size_t ndof;         /* size of the eigenproblem                        */
    double *vec;         /* ndof x nfreq column-major, or NULL              */
    double roundoff_rel; /* the roundoff of the eigenproblem relative to
                          * the returned modes (largest over them): the
                          * transformed problem's, eps (lambda - sigma)^2 /
                          * (lambda_0 - sigma), plus the assembled
                          * matrices' eps |v|^T |K| |v|, over lambda (an
                          * upper bound of the error before refinement;
                          * it grows like nel^4).  Refinement recovers
                          * values up to about 10; above it (a mesh too
                          * fine) the values may be wrong: the CLI warns. */
    size_t nbuckled;     /* negative eigenvalues of K + K_g (buckled
                          * modes; 0 without a preload)                    */
} tf_fem_result;

/* The lowest non-zero natural frequencies of m in configuration c: the
 * o->nmodes lowest after the o->nzero zero modes (all there are when the
 * model has fewer), or with o->fmax_hz > 0 every one below it.  *res is
 * overwritten (its previous contents are not freed: clear it first) and
 * filled with arrays it owns (tf_fem_result_clear); on failure it is left
 * empty.  Finding no frequency is not an error (res->nfreq = 0). */
tf_status tf_fem_solve(const tf_model *m, const tf_config *c, const tf_fem_opts *o,
                       tf_fem_result *res, tf_diag *d);

/* The same for the in-plane problem (plane 0: tf_fem_solve) or the
 * out-of-plane one (plane 1; o->nzero then tf_oop_zero_modes, oop.h;
 * every section a link uses has out-of-plane data, else TF_ERR_INTERNAL):
 * see "Out of plane" above.  res->vec is then in the out-of-plane DOFs;
 * tf_fem_link_displacement and tf_fem_link_energies take in-plane results
 * only, tf_fem_shape_oop out-of-plane ones. */
tf_status tf_fem_solve_plane(const tf_model *m, const tf_config *c, const tf_fem_opts *o, int plane,
                             tf_fem_result *res, tf_diag *d);

/* The unknowns *n of the finite element system with nel >= 1 elements per
 * link: the joint unknowns that the link ends use and 3 per interior node
 * (in plane, plane 0: the map's translations and rotations, then u, w,
 * psi; out of the plane, plane 1: the out-of-plane map's rotation pairs
 * and w, a tilted joint's own pair condensed, then w and the rotations
 * about x and y), the size of the eigenproblem tf_fem_solve_plane
 * solves.  TF_ERR_USAGE for nel = 0; TF_ERR_INTERNAL out of the plane
 * without the out-of-plane data; TF_ERR_NOMEM (also on overflow). */
tf_status tf_fem_unknowns(const tf_model *m, size_t nel, int plane, size_t *n, tf_diag *d);

/* The estimated cost of one eigenproblem of n unknowns with half
 * bandwidth bw and nvec wanted modes (the skipped zero and buckled ones
 * included): *work in floating-point operations (the banded reduction and
 * tridiagonalisation of the transformed problem, about 6 n^2 bw, plus per
 * vector a band LU and its solves, about 2 n bw^2), *bytes the memory of
 * its arrays (O(n bw + n nvec)).  TF_ERR_INTERNAL for NULL outputs. */
tf_status tf_fem_solve_cost(size_t n, size_t bw, size_t nvec, double *work, double *bytes);

/* The same for one eigenproblem of m with nel elements per link in plane
 * 0 or 1 (the DOFs and the band ordering built on the case's reference
 * configuration, O(n); the bandwidth does not depend on the
 * configuration), nvec modes: *n its DOFs.  Errors as tf_fem_solve
 * (TF_ERR_NOMEM: a DOF count beyond the eigensolver's index range). */
tf_status tf_fem_cost(const tf_model *m, size_t nel, int plane, size_t nvec, size_t *n, double *work,
                      double *bytes, tf_diag *d);

/* Free res's arrays and zero it; NULL and a cleared result are harmless. */
void tf_fem_result_clear(tf_fem_result *res);

/* Modal displacement (global axes, same units as res->vec) of mode `mode`
 * (0-based, < res->nfreq) at arc length s (m, 0 <= s <= c->len[link], from
 * end A) along `link`, interpolated inside its element: axial displacement
 * linear, transverse by the element's own shape functions (cubic Hermite;
 * Timoshenko: the interdependent interpolation).  m, c and o must be those
 * of the tf_fem_solve call that made res, with want_vectors set.  s is
 * clamped to [0, len] within 1e-9*len.  An argument outside these (a mode
 * or link out of range, s off the link, res without vectors or of another
 * mesh) is TF_ERR_INTERNAL, with no message: the call is a sampling query
 * of tf_shape_sample (shape.h), whose caller reports it. */
tf_status tf_fem_link_displacement(const tf_model *m, const tf_config *c,
                                   const tf_fem_opts *o, const tf_fem_result *res,
                                   size_t mode, size_t link, double s,
                                   double *dx, double *dy);

/* Mode `mode` (0-based, < res->nfreq) of an out-of-plane result (res of
 * tf_fem_solve_plane, plane 1, with m, c and o of that call and
 * want_vectors set) sampled on every link into pts as tf_shape_sample_oop
 * samples a transfer matrix mode (shape.h: npts >= 2 points per link, dz
 * and twist, dx = dy = 0, one factor for the whole mode, the largest |dz|
 * 1 and positive; a pure torsion mode by its twist).  Inside an element
 * dz is the element's transverse interpolation of w and the slope
 * dw/ds = -(e_n . r) (cubic Hermite; Timoshenko: the interdependent
 * interpolation, the slope there the section rotation), the twist e_l . r
 * linear between the nodes.  TF_ERR_INTERNAL, with no message, for
 * arguments outside these (a mode out of range, res without vectors or of
 * another mesh, a section without out-of-plane data); TF_ERR_NOMEM;
 * TF_ERR_NUMERIC for a zero or non-finite shape. */
tf_status tf_fem_shape_oop(const tf_model *m, const tf_config *c, const tf_fem_opts *o, const tf_fem_result *res,
                           size_t mode, size_t npts, tf_shape_point *pts);

/* The energies of mode `mode` (0-based) at omega (rad/s, its frequency)
 * in every link (solver.h, tf_energy: TF_ENERGY_NLINK per link into en),
 * in J at the eigenvector's scale (v^T M v = 1), element by element: axial
 * EA/(2h) delta^2; bending and shear from the element's end moments, whose
 * interpolation is the exact static solution (Euler-Bernoulli, and the
 * interdependent Timoshenko element): int M^2/(2 EI) and Q^2 h/(2 kGA)
 * (Q = (M_A + M_B)/h); kinetic omega^2/2 v^T M_e v with M_e split into its
 * rho A (axial, translational) and rho I (rotary) parts; geometric 1/2 int
 * N w'^2 as K_g (4-point Gauss).  Their sum with the lumped terms is
 * v^T K v / 2 and omega^2 v^T M v / 2, so for an eigenpair the strain and
 * kinetic totals agree to roundoff.  m, c and o must be those of the
 * tf_fem_solve call that made res, with want_vectors set (o->preload
 * included); otherwise TF_ERR_INTERNAL. */
tf_status tf_fem_link_energies(const tf_model *m, const tf_config *c, const tf_fem_opts *o,
                               const tf_fem_result *res, size_t mode, double omega, double *en);

/* The out-of-plane counterpart: the energies of mode `mode` (0-based) of
 * an out-of-plane result (as tf_fem_shape_oop) at omega (rad/s, its
 * frequency) into e (its link and joint arrays and the totals: solver.h
 * tf_energy, the out-of-plane slots; not freq_hz, multiplicity nor
 * preload), in J at the eigenvector's scale.  Per link, element by element
 * as tf_fem_link_energies: bending with E Iy and shear from the end moments
 * (EI, KGA), torsion G J / (2 h) times the twist's difference squared (EA),
 * kinetic omega^2/2 v^T M_e v split into rho A on w (RHOA), the rotary
 * rho Iy (RHOI, Timoshenko links) and rho Ip on the twist (RHOIP), the
 * geometric term of o->preload (PRELOAD).  The joints as the transfer
 * matrix mode's (energy.h tf_energy_points_oop: masses on w, tilt springs),
 * a tilted free joint's own massless pair recovered from its springs'
 * equilibrium.  For an eigenpair the strain and kinetic totals agree to
 * roundoff.  Errors as tf_fem_shape_oop. */
tf_status tf_fem_energy_oop(const tf_model *m, const tf_config *c, const tf_fem_opts *o, const tf_fem_result *res,
                            size_t mode, double omega, tf_energy *e);

/* The assembled stiffness and mass matrices (n x n, column-major, full
 * symmetric storage) in the physical DOFs above: K in N/m, N and N*m/rad,
 * M in kg, kg*m and kg*m^2 by DOF kind.  On success *K and *M are new
 * arrays the caller frees with free(); *n is the DOF count (it may be 0,
 * with *K = *M = NULL).  Errors as tf_fem_solve.  For tests and
 * inspection. */
tf_status tf_fem_matrices(const tf_model *m, const tf_config *c, size_t nel,
                          size_t *n, double **K, double **M, tf_diag *d);

/* The assembled geometric stiffness K_g of the preload (3 per link, as
 * tf_fem_opts), in the DOFs and units of tf_fem_matrices; *G a new array
 * (free()).  Errors as tf_fem_matrices.  For tests and inspection. */
tf_status tf_fem_geometric(const tf_model *m, const tf_config *c, size_t nel,
                           const double *preload, size_t *n, double **G, tf_diag *d);

/* Loads of the static solve (tf_fem_static); a NULL array: none.
 *   link:  4 per link (qx0, qx1, qy0, qy1): distributed load in the link's
 *          local axes (x from end A to end B, y = x turned +90 deg),
 *          q_x(s) = qx0 + qx1 s, q_y(s) = qy0 + qy1 s, N/m (qx1, qy1:
 *          N/m^2), s = arc length from end A, m;
 *   joint: 3 per joint (Fx, Fy, Mz): a force in global axes, N (on a
 *          slider, its component along the guide; on a ground joint, none),
 *          and a moment, N*m CCW, on the joint's welded group (the rotation
 *          entry of kind TF_ROT_WELDED at the joint; ignored at a joint
 *          without one);
 *   rot:   1 per rotation entry (m->topo->rot order): a moment, N*m CCW. */
typedef struct {
    const double *link;
    const double *joint;
    const double *rot;
} tf_fem_loads;

/* Linear elastic static solution of m in configuration c (nel elements per
 * link, no preload) under the loads q, with consistent nodal loads (exact
 * integrals of the shape functions times the linear loads: the axial
 * ones with the linear bar functions, the transverse ones with the
 * element's transverse interpolation), K u = f solved by a banded LU with
 * two steps of iterative refinement (residual in the strain form).
 * npoly (3 per link) receives N_l(s) = n0 + n1 s + n2 s^2, the link's axial
 * force (N, tension positive, s from end A): n0 = N_l(0) from the end-A
 * element's nodal force (K_e u_e - f_e, axial), n1 = -qx0, n2 = -qx1 / 2
 * (equilibrium N' = -q_x).  Euler-Bernoulli and Timoshenko (interdependent
 * interpolation) elements with consistent loads have exact nodal
 * displacements for loads linear in s, so npoly is exact, to roundoff, at
 * any nel.  ends (6 per link, or NULL): the force and moment each link end
 * receives from its joint, global axes, (Fx, Fy, Mz) at end A then at end
 * B, N and N*m.  TF_ERR_CASE "the preload needs a model with no
 * zero-frequency mode" when m in c has a rigid motion (tf_rigid_zero_modes,
 * relative threshold 1e-6, as the solver counts them) or K turns out
 * singular; other errors as tf_fem_matrices. */
tf_status tf_fem_static(const tf_model *m, const tf_config *c, size_t nel, const tf_fem_loads *q,
                        double *npoly, double *ends, tf_diag *d);

#endif
