/* arm_model.h: the paper's arm (section 3), built with libscm: one outline
 * spline around two rotation joints, its points split between the
 * upper-arm, forearm and absolute frames, over the state space
 * {{e1,e2},{e2,e3}} x {{s1,s2},{s2,s3}} (elbow x shoulder): nine example
 * configurations. Used by examples/arm.c and tests/test_arm.c. */
#ifndef ARM_MODEL_H
#define ARM_MODEL_H

#include <scm/scm.h>

typedef struct arm {
    scm_space *space;
    scm_model *model;
    scm_graphic *graphic;
    size_t hand;      /* tug point: the hand's frame origin */
    size_t outline;   /* document index of the outline path */
} arm;

/* The elbow and shoulder angles of the nine configurations, in radians. */
extern const double arm_elbow_angles[3], arm_shoulder_angles[3];

/* Builds the arm. With reparameterized = 0 every configuration keeps the
 * straight arm's outline and only the joint angles differ, so the outline
 * folds at the elbow when it bends far; with 1 the bent configurations move
 * the inner elbow points to the crease, as an artist would. */
scm_status arm_build(arm *a, int reparameterized, scm_error *err);
void arm_free(arm *a);

#endif
