/* tmfreq: the model of a planar elastic linkage or frame.
 *
 * Filled by case.c (raw records) and completed by tf_model_finalize (derived
 * topology).  Units: SI throughout (m, kg, Pa, kg/m^3, N/m, N*m/rad);
 * angles in the model are stored in DEGREES where the name says _deg, in
 * radians otherwise.  Global axes: x to the right, y up, rotations and
 * angles counter-clockwise positive.
 *
 * Ownership: a tf_model is created by tf_model_alloc (or tf_case_read) and
 * released by tf_model_free; every string and array inside belongs to it.
 * Numerical modules take `const tf_model *` and never modify it.
 */
#ifndef TMFREQ_MODEL_H
#define TMFREQ_MODEL_H

#include <stddef.h>

#include "tmfreq/status.h"

#define TF_NONE ((size_t)-1) /* "no index" for size_t index fields */

/* Derived data of a finalised model (internal: src/topo.h, src/dofmap.h). */
typedef struct tf_topo tf_topo;
typedef struct tf_dofmap tf_dofmap;

typedef struct {
    char *name;
    double E;   /* Young's modulus, Pa                                   */
    double rho; /* density, kg/m^3                                       */
    double G;   /* shear modulus, Pa; 0 when absent (Euler-Bernoulli)    */
    int has_G;  /* 1: links of this material are Timoshenko beams        */
    long line;
} tf_material;

typedef struct {
    char *name;
    double A;  /* area, m^2                                              */
    double I;  /* second moment about the out-of-plane axis, m^4         */
    double k;  /* shear coefficient (default 5/6), dimensionless         */
    int has_k;
    long line;
    /* out-of-plane data (docs/out-of-plane.md); has_oop 0: none given */
    int has_oop;
    double Iy; /* second moment for bending out of the plane (about the
                  link's in-plane normal), m^4                          */
    double J;  /* torsion constant, m^4 (torsional stiffness G J)        */
    double Ip; /* polar moment for the torsional inertia rho Ip, m^4     */
} tf_section;

typedef enum { TF_END_PIN = 0, TF_END_FIXED = 1 } tf_end_kind;

typedef struct {
    char *name;
    double x, y;       /* reference position, m                             */
    long double xe, ye;/* the same as read, to long double precision: the
                          kinematics solve positions from these (x, y are
                          these rounded to double)                          */
    double mass;       /* lumped mass, kg (both translations)               */
    double inertia;    /* rotary inertia, kg*m^2 (on the welded group)      */
    int ground;        /* 1: does not translate                             */
    int pivot;         /* 1 (a ground joint): its fixed ends are welded to
                          each other and turn together on a hinge to the
                          frame (a bell crank), not clamped                  */
    long pivot_line;   /* line of the pivot record, 0 if none               */
    int slider;        /* 1: moves along a guide through (x, y)             */
    double guide_deg;  /* guide direction, degrees CCW from +x              */
    long double guide_deg_e; /* the same to long double precision           */
    int has_spring;
    double kx, ky;     /* support springs to ground, N/m                    */
    double kt;         /* torsional support spring, N*m/rad (welded group)  */
    long line;         /* line of the joint record                          */
    int has_load;
    double load[3];    /* static working load: Fx, Fy (N, global axes) and a
                          moment M (N*m, CCW) on the joint's welded group   */
    long ground_line, slider_line, spring_line, load_line; /* lines of those records, 0 if none */
    int has_tilt;      /* out of plane: each rotation group tied to the
                          joint's rotations (or the frame's) by springs    */
    double tilt[2];    /* tilt stiffness about global x and y, N*m/rad    */
    long tilt_line;    /* line of the tilt record, 0 if none              */
} tf_joint;

typedef struct {
    char *name;
    size_t joint[2];        /* joint index of end A (0) and end B (1)        */
    size_t mat, sec;        /* material and section index                    */
    tf_end_kind end[2];     /* as written in the case (default pin)          */
    long line;
} tf_link;

typedef struct {
    int present;
    size_t link;       /* the crank                                          */
    size_t joint;      /* ground joint it turns about (one of its ends)      */
    size_t end;        /* which end of the crank (0 or 1) is at `joint`      */
    int has_stiffness;
    double stiffness;  /* torsional drive stiffness, N*m/rad                 */
    long line;
} tf_drive;


typedef struct {
    char *title;              /* NULL when absent                              */

    tf_material *mat;  size_t nmat;
    tf_section  *sec;  size_t nsec;
    tf_joint    *joint; size_t njoint;
    tf_link     *link; size_t nlink;
    tf_drive drive;

    int has_angle;  double angle_deg;   long angle_line;
    int has_sweep;  double sweep_from, sweep_to, sweep_step; long sweep_line;
    /* angle and sweep as read, to long double precision (the doubles above
     * are these rounded): crank angles close to a dead centre determine the
     * configuration only to (rounding / distance to the dead centre), so the
     * kinematics take the angle from these (kinematics.h) */
    long double angle_deg_e, sweep_from_e, sweep_to_e, sweep_step_e;
    int has_modes;  size_t modes;       long modes_line;
    /* the quasi-static preload's sources (docs/speed.md) */
    int has_speed;  double speed_rpm;   long speed_line;   /* crank speed, rev/min (>= 0) */
    int has_gravity; double gravity[2]; long gravity_line; /* gx, gy, m/s^2       */

    /* derived by tf_model_finalize: the topology (link ends per joint,
     * rotation entries, the map of the joint unknowns); NULL before.  Its
     * layout is internal to the library (src/topo.h): use
     * tf_model_topology for a summary. */
    tf_topo *topo;

    /* warnings collected while reading/finalising: "LINE\tmessage" pairs */
    char **warn; long *warn_line; size_t nwarn;

    /* set by tf_model_finalize: a later call rebuilds the derived data but
     * does not repeat its warnings */
    int finalized;
} tf_model;

/* An empty model (no records; the drive absent); NULL only when out of
 * memory.  Fill it field by field or with tf_case_read, then
 * tf_model_finalize. */
tf_model *tf_model_alloc(void);
void tf_model_free(tf_model *m); /* NULL is harmless */

/* Record a warning (copied).  Returns TF_ERR_NOMEM on allocation failure. */
tf_status tf_model_warn(tf_model *m, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Derive topology and check whole-model rules (non-zero link lengths,
 * something elastic, drive joint is ground and an end of the crank, ...).
 * Idempotent.  Errors carry the line of the offending record. */
tf_status tf_model_finalize(tf_model *m, tf_diag *d);

/* The long double companion `e` of a double field `v` (joint xe/ye,
 * guide_deg_e, angle_deg_e, sweep_*_e): e when it rounds to v (the value
 * as read), else v itself (a model built or changed field by field). */
static inline long double tf_model_ext(double v, long double e)
{
    return (double)e == v ? e : (long double)v;
}

/* Reference length of link l, m (from the joints' xe, ye in long double,
 * rounded once). */
double tf_model_link_length(const tf_model *m, size_t l);

/* Topology summary for `check` and for sizing. */
typedef struct {
    size_t njoint_active;  /* joints on at least one link                   */
    size_t nground;        /* active ground joints                          */
    size_t nbody;          /* rigid bodies: links welded together count once */
    size_t nloop;          /* independent circuits (ground joints merged)   */
    size_t nbranch;        /* open chains ending at a free tip              */
    size_t nchain;         /* chains between junctions (docs/cli.md, check) */
    size_t njunction;      /* ground joints, joints with >= 3 ends, tips    */
    size_t ntrans;         /* translational unknowns (2 per free joint, 1 per slider) */
    size_t nrot;           /* rotation unknowns (welded groups, pinned ends, spring-held drive end) */
    long gruebler;         /* 3(n_body_moving) - 2 j_pin-type - ... (planar Gruebler), with the drive not counted */
    size_t nrun;           /* joints that only continue a straight beam: their 3 unknowns
                              (2 translations, 1 rotation) are not in the joint system */
} tf_topology;

/* Needs a finalized model (else TF_ERR_INTERNAL).  Definitions (model.c):
 * nbody counts moving bodies: links joined by welded groups at non-ground
 * joints; a link with a fixed end at a ground joint belongs to the frame; the
 * drive counts as a pin.  gruebler = 3 nbody - 2 j1 - j2 (Kutzbach, frame not
 * moving): at a joint where g bodies meet (the frame one of them at ground)
 * j1 += g - 1; each slider j2 += 1.  nloop = E - V + C of the link graph with
 * all ground joints merged into one node (a welded triangle counts as a loop,
 * a beam from ground to ground too).  A slider tip ends a chain but is not a
 * free tip (no branch). */
tf_status tf_model_topology(const tf_model *m, tf_topology *t, tf_diag *d);

/* Whether the solving commands take a finalized model: at most
 * TF_LIMIT_DENSE_LINKS links and TF_LIMIT_DENSE_JOINTS joints (their
 * workspaces are dense in them), and at most TF_LIMIT_JOINT_UNKNOWNS joint
 * unknowns, those of joints that only continue a straight beam not
 * counted (tmfreq/limits.h).  TF_OK, or TF_ERR_CASE at the record of the
 * first link or joint beyond the limit ("link 'X': the case has N links,
 * more than the limit ...") or at the last link's line ("the case has N
 * joint unknowns (...), more than the limit ...").  Every solving command
 * calls it before its work starts; tf_model_finalize does not (for a case
 * with a drive it checks the links and joints): `check` reads and
 * summarises structures beyond it. */
tf_status tf_model_check_solvable(const tf_model *m, tf_diag *d);

/* Sections from dimensions (m): the torsion constant of a solid h x b
 * rectangle by the exact series of Saint-Venant torsion, with a >= c the
 * longer and shorter sides,
 *   J = (a c^3 / 3) [1 - (192 / pi^5) (c / a) sum_{n odd} tanh(n pi a / (2 c)) / n^5],
 * the sum taken as lambda(5) = (31/32) zeta(5) less the exponentially
 * small remainders sum_{n odd} (1 - tanh(n pi a / (2 c))) / n^5 (to
 * roundoff).  NaN unless h, b > 0. */
double tf_section_rect_J(double h, double b);

/* 1 when every section that a link uses has out-of-plane data (Iy, J,
 * Ip), so that the out-of-plane problem can be built; 0 otherwise (also
 * for a model with no links). */
int tf_model_has_oop(const tf_model *m);

/* Shear modulus for the torsion of link l, Pa: its material's G, or
 * E / 2.6 (nu = 0.3) without one (*assumed = 1 then, else 0; assumed may
 * be NULL). */
double tf_model_torsion_G(const tf_model *m, size_t l, int *assumed);

/* Out-of-plane rotation groups at joint j of a finalized model: each pin
 * end is its own group, all the fixed ends together one (the drive end
 * counts as fixed).  0 for a joint on no link. */
size_t tf_model_tilt_groups(const tf_model *m, size_t j);

/* Find by name; TF_NONE when absent. */
size_t tf_model_find_joint(const tf_model *m, const char *name);
size_t tf_model_find_link(const tf_model *m, const char *name);
size_t tf_model_find_material(const tf_model *m, const char *name);
size_t tf_model_find_section(const tf_model *m, const char *name);

#endif
