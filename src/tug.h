/* tug.h: the tugger's layout and the one-zone step, shared by tug.c (the
 * call, zone transitions), tug_step.c (the step within a zone) and
 * tug_zone.c (the zone block), and used by hysteresis.c, graphic_frames.c
 * (image-space tugging) and scene_attach.c. */
#ifndef SCM_TUG_INTERNAL_H
#define SCM_TUG_INTERNAL_H

#include <stdint.h>

#include "model.h"
#include "pinv.h"
#include "scm_tug.h"

/* A weight step below this is no step; a multiplier or an improvement below
 * it is no reason to move. Weights live in [0, 1], so it is absolute. */
#define STEP_EPS 1e-13
/* Weights at or below this count as 0: steps snap them to 0, so rounding
 * never leaves a state a hair inside a simplex it should sit on the face of. */
#define ZERO_WEIGHT 1e-14
/* Below this share of |r|^2, a decrease is lost in the rounding of the
 * residual: a step that promises no more cannot be told from noise, and
 * taking it could move the state while the residual only seems to fall. So
 * the residual is converged to rounding along such a step, and such a move
 * is no descent at a stop. */
#define NOISE_SHARE 1e-15
/* How many halvings the steepest-descent step, the last resort, may take. */
#define MAX_HALVINGS 40
/* Neighbouring simplices examined per factor at one boundary, at most. */
#define MAX_CANDIDATES 64
/* Trial steps of growing damping one iteration may try before it falls
 * back on projected steepest descent. */
#define MAX_TRIALS 20

struct scm_tugger {
    scm_allocator alloc;
    scm_space *space;
    size_t max_rows, max_cols;
    /* Scratch states: the caller's state as it came in (restored on error),
     * a candidate zone, a stepped trial, the best candidate so far, and
     * where the first solve stopped while a restart runs. */
    scm_state *backup, *candidate, *stepped, *best, *stopped;
    double *values, *trial_values, *sqrt_w, *resid, *trial_resid, *grad;
    double *jac, *trial_jac;   /* rows x cols, row-major, as eval writes them */
    double *a;                 /* rows x free columns, column-major, for the SVD */
    double *x;                 /* the pseudo-inverse solution, per free column */
    double *step, *trial_step; /* per zone column */
    double *prev;              /* the active set's last feasible step */
    double *cand_resid;        /* a candidate zone's residual vector */
    unsigned char *free_col, *blocked_col, *trial_free, *trial_blocked, *mask;
    unsigned char *fresh;      /* per zone column: taken to 0 by a recent step */
    /* Simplices left during the current call: banned while their stamp
     * equals the call's generation, so no per-call clearing is needed. */
    uint64_t *ban_stamp;
    size_t ban_offset[SCM_MAX_FACTORS];
    uint64_t generation; /* 64 bits everywhere: a stamp never wraps */
    /* The search across hold poses (tug_zone.c), per symbol of a factor:
     * visited while the stamp equals hold_generation, the symbol it was
     * reached from and through which simplex, and the queue. */
    uint64_t *hold_stamp, hold_generation;
    size_t *hold_parent, *hold_via, *hold_queue;
    /* Newton's step over the support's faces (tug_step.c): the directions
     * (weight from column minus[k] to plus[k]), the Hessian, its
     * second-order part, its factor, and the gradient. */
    size_t *plus, *minus;
    double *hess, *hess_s, *chol, *ngrad;
    scm__svd_work svd;
    /* scm_tugger_tug_params' zone block (model.h) in zone_doubles (0 where
     * the space's zones are too large for one: the kernels walk them then),
     * kept between calls for the same model (id and version) and
     * parameters: a drag tugs them again and again in one zone. */
    double *zone_mem;
    size_t zone_doubles;
    scm__zone_block block;
    uint64_t block_model, block_version; /* 0: no block yet */
    size_t *block_params;                /* max_rows */
    size_t *block_indices;               /* SCM__ZONE_BLOCK_INDICES(factors) */
};

typedef struct tug_call {
    scm_tugger *t;
    const scm_tug_target *target;
    scm_tug_moved_fn moved; /* target->moved, or NULL for older targets */
    size_t m;
    int backend; /* SCM__SVD_*, or 0 for SCM_SVD_AUTO */
    double tolerance, rtol, damping, stationarity_tol;
    double mu;     /* the Levenberg-Marquardt damping now in force (squared) */
    int walked;    /* crossed hold poses since the residual last fell */
    int slow;      /* Gauss-Newton's last step fell short: try Newton's */
    int stay;      /* a restart: no zone changes, no hold walks */
    /* Zone columns the active set may not let back in (NULL: none): the
     * symbols recent steps took to 0, held while steps in the face make
     * progress, so that two faces are not visited by turns (zigzag). */
    const unsigned char *hold;
    double newton_mu; /* the damping (a diagonal shift) of Newton's steps */
    size_t max_iterations, max_face_moves, max_restarts;
    unsigned char locked[SCM_MAX_FACTORS];
    scm_error *err;
} tug_call;


/* Column where each factor's owning simplex starts in s's zone layout, and
 * the zone's column count. */
void scm__tug_zone_layout(const scm_state *s, size_t *col_start, size_t *cols);
/* The weight behind zone column col, and the factor it belongs to. */
const double *scm__tug_state_weight(const scm_state *s, size_t col,
                                    const size_t *col_start, size_t *factor);
/* The tugged quantities' values at the state the tugger's last successful
 * call left (its target's rows): what a caller that wants the image it
 * reached would otherwise evaluate again. */
const double *scm__tugger_values(const scm_tugger *t);
/* Values (and, when jac is not NULL, the Jacobian) of the tugged quantities
 * at s, checked to be finite. */
scm_status scm__tug_evaluate(tug_call *c, const scm_state *s, double *values,
                             double *jac);
/* True when every entry of the step dl is at most STEP_EPS. */
int scm__tug_zero_step(const double *dl, size_t cols);
/* True when factor i of s has a symbol at weight 0 (its support is a face). */
int scm__tug_has_zero_weight(const scm_state *s, size_t i);
/* r = sqrt(w) (goal - values); returns |r|. */
double scm__tug_residual(const tug_call *c, const double *values, double *r);
/* The step within s's zone with boundary walking at Levenberg-Marquardt
 * damping mu (see tug_step.c); blocked marks the symbols at 0 the step
 * would take out of the simplex. */
scm_status scm__tug_active_step(tug_call *c, const scm_state *s, const double *jac,
                                const double *r, double mu, unsigned char *free_col,
                                unsigned char *blocked, double *dl);
/* Turns the step dl (from scm__tug_active_step at damping *mu) into an
 * accepted move (in tg->stepped) that lowers the residual below res, or
 * reports that none does; raises the damping *mu while trial steps fail
 * and adapts it to how well the accepted one was predicted. *on_face is set
 * when the move ended on a face (a weight reached 0). */
scm_status scm__tug_descend(tug_call *c, const scm_state *s, const double *jac,
                            const double *r, unsigned char *free_col, unsigned char *blocked,
                            double *dl, double res, double *mu, int *accepted,
                            double *new_res, int *on_face);
/* Where Gauss-Newton converges slowly (a curved valley whose residual is
 * not 0): a damped Newton step over the faces of the support, with the
 * second-order term from differences of the Jacobian. Leaves an accepted
 * move in tg->stepped. */
scm_status scm__tug_newton(tug_call *c, const scm_state *s, const double *jac,
                           const double *r, double res, int *accepted, double *new_res,
                           int *on_face);
/* How steeply the residual falls, at first order, when weight moves from a
 * symbol of factor f's support to another symbol of its simplex in s's
 * zone: the largest cosine between the residual r (of norm res) and the
 * image of such a move, over the moves to the symbols marked in `to` (NULL:
 * all) that could lower |r|^2 by more than rounding (NOISE_SHARE). 0 or
 * less: no such move lowers the residual. */
double scm__tug_descent_rate(const tug_call *c, const scm_state *s, const double *jac,
                             const double *r, double res, size_t f,
                             const unsigned char *to);

/* Zone transitions (tug_zone.c). */

/* Bans factor's simplex until the next step that lowers the residual. */
void scm__tug_ban(scm_tugger *t, size_t factor, size_t simplex);
/* At a face in the factors marked in exits: picks the neighbouring zone
 * to go on in (copied into tg->best), or none. A neighbour is a candidate
 * when moving weight into its empty symbols lowers the residual faster
 * than the stationarity tolerance, its own step moves into them and lowers
 * the residual res; the one whose step leaves the least residual wins. */
scm_status scm__tug_choose_zone(tug_call *c, const scm_state *s, const unsigned char *exits,
                                double res, int *chosen);
/* Where no move lowers the residual: looks across the hold poses (vertices
 * whose image is the state's own) of every free factor for a vertex from
 * which the residual falls, and walks there (*walked), every hop reported
 * to the target and counted in rep. */
scm_status scm__tug_cross_holds(tug_call *c, scm_state *s, double res, scm_tug_report *rep,
                                int *walked);
/* The steepest first-order descent left at s (the largest
 * scm__tug_descent_rate over the zone and every neighbouring zone);
 * tg->jac and tg->resid must hold s's Jacobian and residual. */
scm_status scm__tug_steepest(tug_call *c, const scm_state *s, double res, double *rate);

#endif
