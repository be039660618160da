/* tmfreq: the documented limits of a case and of a run (docs/reliability.md,
 * "Limits").  Each bounds what a request costs before it is paid: a case
 * or a command line beyond one is refused up front (a case error naming
 * the record, exit 2, or a usage error naming the option, exit 1), never
 * attempted with a multi-gigabyte allocation or hours of work.
 */
#ifndef TMFREQ_LIMITS_H
#define TMFREQ_LIMITS_H

/* ---- size of a case ------------------------------------------------------ */
/* Links and joints of one case.  Reading, finalising and `check` cost
 * time and memory linear in them, about 6 microseconds and 1 kB a link
 * (a cantilever of 10^5 welded links: 0.6 s of CPU, 89 MB; of 10^6: 8 s, 830 MB):
 * the limits bound what a case file can ask for before the work starts. */
enum { TF_LIMIT_LINKS = 100000 };
enum { TF_LIMIT_JOINTS = 200000 };
/* Links and joints whose position analysis is dense in them (the
 * constraint Jacobian, whose rank gives the mobility and with which
 * Newton's method continues the crank angle): a case with a drive has at
 * most these, and so has a structure (no drive) in its links and joints
 * not held to the ground through welded links (a link with a `fixed` end
 * at a ground joint, and every link welded to one, does not move, nor do
 * their joints: the Jacobian of the others gives the mobility). */
enum { TF_LIMIT_DENSE_LINKS = 200 };
enum { TF_LIMIT_DENSE_JOINTS = 400 };
/* Links and joints of a case that the solving commands (every command but
 * `check`) take: their workspaces grow linearly with them (the transfer
 * matrix system is sparse, in the mixed form beyond 100 joint unknowns;
 * the finite element system banded). */
enum { TF_LIMIT_SOLVE_LINKS = 2000 };
enum { TF_LIMIT_SOLVE_JOINTS = 4000 };
/* Joint unknowns (2 translations
 * per moving joint, 1 per slider, 1 rotation per welded group or pinned end:
 * `check` lists them), those of a joint that only continues a straight
 * beam not counted (two `fixed` ends of links of the same material and
 * section in line, nothing else at the joint: the links are assembled as
 * one member, docs/method.md).  Any transfer matrix plan holds them and
 * its links' interior sections, so the plan limit below bounds them
 * too; beyond 100 they are stored and factored sparse (MUMPS) in the mixed
 * form (docs/method.md), in time and memory that grow like the structure
 * (a 64-storey portal ladder, 384 unknowns: 0.08 s for 6 modes; 128
 * storeys, 768: 0.2 s).  Every command but `check` refuses a case beyond
 * it before its work starts (tf_model_check_solvable). */
enum { TF_LIMIT_JOINT_UNKNOWNS = 2000 };

/* ---- scales a double-precision analysis can carry ------------------------- */
/* Slenderness L / r of every link, r = sqrt(I / A) its radius of gyration:
 * at least TF_LIMIT_SLENDER_MIN (a shorter link is no beam: its axial and
 * shear waves need thousands of segments below its first bending mode)
 * and at most TF_LIMIT_SLENDER_MAX (the axial stiffness EA/L is then
 * (L/r)^2 = 1e12 times the bending one EI/L^3: a larger ratio leaves the
 * bending modes fewer than four digits in double precision). */
#define TF_LIMIT_SLENDER_MIN 0.1
#define TF_LIMIT_SLENDER_MAX 1e6
/* Longest link / shortest link, and the largest coordinate (|x|, |y|) /
 * shortest link: lengths are differences of coordinates, so a larger
 * ratio leaves them (and the position analysis) fewer than ten digits. */
#define TF_LIMIT_LENGTH_RATIO 1e6
/* A joint's lumped mass / the links' total mass, and a joint's rotary
 * inertia / the links' total m L^2: beyond it the links' own dynamics sit
 * below the round-off of the joint terms. */
#define TF_LIMIT_MASS_RATIO 1e9
/* A `tilt` at a moving joint (a two-sided spring between its rotation
 * groups) / the largest out-of-plane stiffness E Iy / L, G J / L of the
 * links there: the soft motions keep about 1e-16 times the ratio of
 * relative error (6e-11 at the limit); a stiffer tilt is a welded joint. */
#define TF_LIMIT_TILT_RATIO 1e6
/* The products E A, E I, G A, rho A of every link (SI units) lie within
 * [1 / TF_LIMIT_MAGNITUDE, TF_LIMIT_MAGNITUDE]: their squares and their
 * products with lengths and frequencies stay finite doubles. */
#define TF_LIMIT_MAGNITUDE 1e100

/* ---- size of a run --------------------------------------------------------- */
/* Natural frequencies per configuration: the `modes` record, --modes, the
 * number listed below --fmax, shape --mode K.  The root search's cost grows
 * with the count (in plane, cases/fourbar.csv: 0.16 s for 100 modes, 1.9 s
 * for 300, 18 s for 1000: the high modes' plans hold thousands of segments,
 * within the plan limit below). */
enum { TF_LIMIT_MODES = 1000 };
/* Unknowns of a transfer matrix plan (joint unknowns and 3 per interior
 * section of the links' segments): beyond 100 unknowns of its condensed
 * system it is stored and factored sparse, in memory and time that grow
 * with the plan (a link's interior that cannot be condensed is a banded
 * chain of segments).  The bundled cases need at most 474 for 100 modes,
 * cases/fourbar.csv about 3300 for 1000.  A frequency range whose plan
 * needs more, for instance a link whose slenderness puts thousands of
 * axial wavelengths below the modes asked, is refused (a case error
 * naming the link), as is --fmax beyond it (a usage error). */
enum { TF_LIMIT_PLAN_UNKNOWNS = 20000 };
/* Finite element unknowns of one problem: the joint unknowns its link
 * ends use and 3 per interior node of every link's mesh (--elements per
 * link).  The banded eigenproblem (src/fem.c, tf_fem_cost) takes
 * 8 n (5 bw + nvec + 12) bytes for half bandwidth bw (a chain of links
 * about 6, a portal ladder about 15, an 8 x 8 grid about 55) and nvec
 * modes, and about 6 n^2 bw operations: at the limit 2.4e9 bw, about
 * 35 s of a 2-core machine with the reference BLAS and 14 MB for a portal
 * ladder (bw 14), several minutes for a grid of links (bw about sqrt(n)).
 * A run that solves both planes by the finite elements (compare, freq
 * --method fem) solves two problems one after the other, the in-plane one
 * (translations and rotations; u, w, psi per node) and the out-of-plane
 * one (w and the rotation pairs, a tilt's rotation groups each with its
 * own; w and two rotations per node): each must be within the limit. */
enum { TF_LIMIT_FEM_UNKNOWNS = 20000 };
/* The finite element eigenproblems of one sweep or compare run: angles x
 * the operations of one eigenproblem (tf_fem_cost: 6 n^2 bw for the
 * banded reduction of the transformed problem and its tridiagonal, plus
 * per wanted mode a band LU, 2 n bw^2), summed over the problems solved
 * by the finite elements (a compare over both planes: the in-plane and
 * the out-of-plane one), refused up front beyond it (a usage error naming
 * the most angles).  Measured at about 1e9 operations a second (2-core
 * machine, reference BLAS): the limit is about 100 s.  The Watt six-bar
 * at --elements 32 (672 unknowns, 2.7e7) takes 0.03 s an angle; a
 * 32-storey portal ladder at 8 (2208 unknowns, 4.2e8) 0.5 s. */
#define TF_LIMIT_FEM_WORK 1e11
/* Crank angles of one sweep, compare, buckling or critical run. */
enum { TF_LIMIT_ANGLES = 100000 };
/* critical: modes x harmonics x angles of one run, twice that without
 * --frozen (the inertia preload and the buckling scan): the 5 modes of
 * cases/fourbar.csv over its 73 sweep angles, 730, take about 4 s. */
enum { TF_LIMIT_CRITICAL_WORK = 1500 };
/* Work of one run's factorisations of the transfer matrix system (n^3 / 3
 * floating-point operations each for a dense one of n unknowns, MUMPS's
 * own count for a sparse one, summed per solver workspace: one per thread
 * of a sweep; a sparse one is refused when the last sparse one's count
 * would take the sum past the limit).  The sizes above bound one
 * factorisation; this bounds how many a run may make where its systems
 * are large: a run that reaches it stops with exit status 3 and says so
 * (TF_ERR_LIMIT), instead of running for hours.  About 10 s on a 2-core
 * machine with the reference BLAS; the bundled cases need at most 1.8e9
 * for any command (100 modes of cases/extreme/stubby_cantilever.csv). */
#define TF_LIMIT_WORK 1e10
#define TF_LIMIT_WORK_TEXT "the run reached its work limit, 1e10 floating-point operations of factorisation (docs/reliability.md, Limits)"

#endif
