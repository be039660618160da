/* tmfreq (internal): the derived topology of a finalised model (m->topo).
 *
 * Built by tf_model_finalize (model.c) from the records; read by the
 * numerical methods.  Indices refer to the model's arrays.
 */
#ifndef TMFREQ_TOPO_H
#define TMFREQ_TOPO_H

#include <stddef.h>

#include "tmfreq/model.h"

/* ---- derived topology (tf_model_finalize) --------------------------------
 *
 * Rotation unknowns ("rot" entries).  Every link end maps to one of:
 *   - a welded group: all `fixed` ends at one non-ground joint share it;
 *   - its own rotation: a `pin` end, or the crank's end at the drive joint
 *     when the drive has a stiffness (torsional spring to ground);
 *   - TF_NONE: clamped (a `fixed` end at a ground joint, or the crank's end
 *     at the drive joint under a rigid drive).
 * Pinned ends at ground joints keep their own (free) rotation.
 * A TF_ROT_DRIVE entry carries the drive joint's rotary inertia (a flywheel
 * on the crank shaft) and kt = the drive stiffness; the ground joint's own
 * spring has no effect.  Order: by joint index; at a joint the welded group
 * first, then the other ends in jend order.
 */
typedef enum {
    TF_ROT_WELDED = 0, /* welded group of fixed ends at a joint             */
    TF_ROT_PIN,        /* one pinned end                                    */
    TF_ROT_DRIVE       /* crank end held by the drive's torsional spring    */
} tf_rot_kind;

typedef struct {
    tf_rot_kind kind;
    size_t joint;      /* joint where this rotation lives                    */
    double inertia;    /* kg*m^2 acting on it (welded group: the joint's)   */
    double kt;         /* N*m/rad to ground (welded: spring kt; drive: stiffness) */
    size_t nends;      /* link ends sharing this rotation                    */
} tf_rot;

typedef struct {
    size_t link;       /* link index                                         */
    size_t end;        /* 0 = end A, 1 = end B                               */
} tf_endref;

struct tf_topo {
    size_t *jend_start;  /* njoint+1 offsets into jend                       */
    tf_endref *jend;     /* link ends at each joint, grouped by joint        */
    size_t *end_rot;     /* 2*nlink: rotation index of link l end e at [2l+e], or TF_NONE */
    tf_rot *rot;  size_t nrot;
    int *active;         /* njoint: 1 if the joint is on at least one link   */
    unsigned char *held; /* njoint: 1 if the joint keeps its reference position
                            in the position analysis: ground, on no link, or
                            in a structure (no drive) on a link held to the
                            ground through welded links (model.c, build_held) */
    size_t nrun;         /* joints that only continue a straight beam
                            (tf_dofmap_run_joint): not in the joint system   */
    tf_dofmap *dofs;     /* the joint unknowns (one map for every method)    */
};

#endif
