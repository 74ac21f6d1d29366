/* tug.h: the tugger's layout and the one-zone step, shared by tug.c (the
 * call, zone transitions) and tug_step.c (the step within a zone). */
#ifndef SCM_TUG_INTERNAL_H
#define SCM_TUG_INTERNAL_H

#include "model.h"
#include "pinv.h"
#include "scm_tug.h"

/* A weight step below this is no step; a multiplier or an improvement below
 * it is no reason to move. Weights live in [0, 1], so it is absolute. */
#define STEP_EPS 1e-13
/* Weights at or below this count as 0: steps snap them to 0, so rounding
 * never leaves a state a hair inside a simplex it should sit on the face of. */
#define ZERO_WEIGHT 1e-14
/* How many halvings a step may take before the call gives up on it: few
 * for the pseudo-inverse and damped steps (a better direction follows),
 * many for steepest descent (the last resort). */
#define FEW_HALVINGS 4
#define MAX_HALVINGS 40
/* Candidate zones examined at one boundary, at most (several factors at a
 * boundary at once multiply their neighbours). */
#define MAX_CANDIDATES 64

struct scm_tugger {
    scm_allocator alloc;
    scm_space *space;
    size_t max_rows, max_cols;
    /* Scratch states: the caller's state as it came in (restored on error),
     * a candidate zone, a stepped trial, and the best candidate so far. */
    scm_state *backup, *candidate, *stepped, *best;
    double *values, *trial_values, *sqrt_w, *resid, *trial_resid, *grad;
    double *jac, *trial_jac;   /* rows x cols, row-major, as eval writes them */
    double *a;                 /* rows x free columns, column-major, for the SVD */
    double *x;                 /* the pseudo-inverse solution, per free column */
    double *step, *trial_step; /* per zone column */
    double *prev;              /* the active set's last feasible step */
    double *cand_resid;        /* a candidate zone's residual vector */
    unsigned char *free_col, *blocked_col, *trial_free, *trial_blocked, *mask;
    /* Simplices left during the current call: banned while their stamp
     * equals the call's generation, so no per-call clearing is needed. */
    unsigned long *ban_stamp;
    size_t ban_offset[SCM_MAX_FACTORS];
    unsigned long generation;
    scm__svd_work svd;
};

typedef struct tug_call {
    scm_tugger *t;
    const scm_tug_target *target;
    scm_tug_moved_fn moved; /* target->moved, or NULL for older targets */
    size_t m;
    int backend; /* SCM__SVD_*, or 0 for SCM_SVD_AUTO */
    double tolerance, rtol, damping;
    size_t max_iterations;
    unsigned char locked[SCM_MAX_FACTORS];
    scm_error *err;
} tug_call;


/* Column where each factor's owning simplex starts in s's zone layout, and
 * the zone's column count. */
void scm__tug_zone_layout(const scm_state *s, size_t *col_start, size_t *cols);
/* The weight behind zone column col, and the factor it belongs to. */
const double *scm__tug_state_weight(const scm_state *s, size_t col,
                                    const size_t *col_start, size_t *factor);
/* Values (and, when jac is not NULL, the Jacobian) of the tugged quantities
 * at s, checked to be finite. */
scm_status scm__tug_evaluate(tug_call *c, const scm_state *s, double *values,
                             double *jac);
/* r = sqrt(w) (goal - values); returns |r|. */
double scm__tug_residual(const tug_call *c, const double *values, double *r);
/* The step within s's zone with boundary walking (see tug_step.c); blocked
 * marks the symbols at 0 the step would take out of the simplex. */
scm_status scm__tug_active_step(tug_call *c, const scm_state *s, const double *jac,
                                const double *r, unsigned char *free_col,
                                unsigned char *blocked, double *dl);
/* Turns the step dl into an accepted move (in tg->stepped) that lowers the
 * residual below res, or reports that none does. */
scm_status scm__tug_descend(tug_call *c, const scm_state *s, const double *jac,
                            const double *r, const unsigned char *free_col, double *dl,
                            double res, int *accepted, double *new_res);

#endif
