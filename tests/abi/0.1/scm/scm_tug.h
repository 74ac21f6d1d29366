/* scm_tug.h: tugging, the inverse of the re-parameterization map (paper
 * section 2.6 and appendix A.1).
 *
 * Given tugged quantities q(state) (configuration parameters, or anything
 * computed from them, such as a point of the picture) and a goal for them, a
 * tug moves the state so that q approaches the goal as closely as the state
 * space allows, following the paper:
 *
 *  - In a zone, the step is dlambda = J^+ dq, where J is the Jacobian with
 *    respect to the redundant coordinates rho of each free factor
 *    (lambda_i = rho_i + (1 - R)/k, so J = J_lambda (I - 11^T/k)) and ^+ is
 *    the Moore-Penrose pseudo-inverse from an SVD whose small singular
 *    values (below svd_rtol times the largest) are dropped. Steps keep each
 *    factor's weights summing to 1 by construction.
 *  - Multilinear maps: the call iterates such steps until the goal is met,
 *    no admissible move reduces the residual, or a budget runs out. The
 *    steps are Gauss-Newton steps in a trust region of Levenberg-Marquardt
 *    form: each call starts undamped (the paper's step), and a step is
 *    taken only when the residual falls by a fair share of what the linear
 *    model predicted; otherwise the damping grows, which turns the step
 *    toward steepest descent, and last, projected steepest descent is
 *    used. So every step lowers the residual, and a call stops short of the
 *    goal only at a local optimum (see "Stops" below).
 *  - Boundary walking: a step that would leave a simplex stops at its
 *    boundary; symbols whose weight is 0 and would go negative are held at
 *    0 and the step is recomputed in the remaining face, down to a vertex
 *    (an active set). A held symbol is let back in when weight flowing into
 *    it lowers the residual: its Lagrange multiplier in the damped linear
 *    problem, which the damping makes follow the gradient of the true
 *    residual whenever the linear model predicts poorly.
 *  - Zone transitions: when the step wants to leave a simplex through a face
 *    in some factor, the candidates replace that factor's simplex by a
 *    neighbour that contains the face (scm_complex_simplices_containing).
 *    A neighbour is kept when moving weight from the face into one of its
 *    other symbols lowers the residual at first order (which holds whenever
 *    the paper's test, some vertex v outside the face "improves upon" the
 *    state, (q(v) - q) . dq > 0, holds), its own step moves into it and
 *    lowers the residual. Of the neighbours kept, the one whose step leaves
 *    the smallest residual is entered; ties (within 1e-12 relative) go to
 *    the lowest zone index. With none, the state walks on in the face.
 *    Where the zone offers no step at all, every neighbour of every free
 *    factor is tried the same way. A simplex that was left is not entered
 *    again until a step has reduced the residual (zone changes alone never
 *    change it), so a call cannot loop between zones.
 *  - Hold poses: an artist repeats a drawing to hold a pose (an edge whose
 *    two vertices have the same configuration, a face drawn as a point). A
 *    walk that stops on such a flat stretch would find no direction that
 *    lowers the residual, as A.1's literal rule ("zero neighbouring
 *    simplices remain") says. libscm goes on: where no move lowers the
 *    residual, it searches, factor by factor, the vertices connected to the
 *    state through simplices whose image is the state's own (their tugged
 *    quantities equal to 1e-12 relative) and walks, a vertex at a time, to
 *    the nearest from which the residual falls. Holds that need two factors
 *    to move at once are not crossed.
 *  - Factor locking: locked factors' weights never change.
 *
 * Stops. SCM_TUG_CONVERGED: the residual is at most `tolerance`.
 * SCM_TUG_STALLED: a local optimum of the weighted residual over the
 * complexes, locked factors fixed: no feasible move -- from a symbol of a
 * factor's support to any other symbol of its simplex or of a neighbouring
 * simplex that holds the support -- lowers the residual at first order
 * faster than `stationarity_tol` (the cosine between the residual and the
 * move's image J d), and no hold pose leads to one that does. The report's
 * `stationarity` is that steepest rate, measured at every stop short of
 * the goal. SCM_TUG_ITERATION_LIMIT: a budget ran out. Two budgets: steps
 * that end inside the zone (`max_iterations`, default 500: Gauss-Newton
 * needs a handful on a reachable goal, but a curved valley whose tugged
 * quantities differ in sensitivity by a thousand times converges only
 * linearly, a hundred steps and more), and moves that end on a face or
 * change the zone (`max_face_moves`, by default 100 plus 4 times the
 * simplices of the free factors, so that a walk along a whole chain of 10^4
 * edges fits in one call). A local optimum is what tugging promises (the
 * paper: "local solutions"); it need not be the goal.
 *
 * Restarts. A point of the picture can have several preimages in a zone
 * (the map is multilinear: folds), and in a drag the walk can reach the
 * end of the sheet it follows while the goal lies on another. A stall
 * short of the goal therefore begins the solve again from other points:
 * the centres of the zone it stopped in, of the zone the call started in
 * and of the zones next to the stop's (one or two factors in a simplex
 * sharing a symbol with their own), and the points half-way from the
 * centre to each corner of the stop's and the start's zones; nearest the
 * goal first, `max_restarts` (default 16) solves at most, each with fresh
 * budgets and inside its zone (no zone changes). They are counted in the
 * report's `restarts`. A result is taken only where it reaches the goal
 * (the state then jumps to the other preimage, and the stop is CONVERGED);
 * otherwise the state, residual and stationarity are the first stop's, bit
 * for bit. No restart where the target has a `moved` hook: a jump would add
 * to hysteretic values (instances of models without hysteretic parameters
 * pass no hook). `steps`, `zones_entered` and `face_moves` count the first
 * solve and the restart that was kept.
 *
 * Every step stays in one zone (it halts at boundaries), and every committed
 * move is reported to the target's `moved` hook, so hysteresis accumulates
 * per step (scm_hysteresis.h). A tug call allocates nothing: the tugger holds all
 * scratch memory, sized when it is created. Its cost per step depends on the
 * current zone and the number of tugged quantities, not on the size of the
 * complexes nor on the model's parameter count.
 *
 * A tugger is mutable scratch: one thread at a time.
 */
#ifndef SCM_TUG_H
#define SCM_TUG_H

#include "scm_model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scm_tugger scm_tugger;

typedef struct scm_tugger_def {
    size_t struct_size;              /* sizeof(scm_tugger_def) */
    const scm_allocator *allocator;  /* NULL: the space's allocator */
} scm_tugger_def;

SCM_API scm_tugger_def scm_tugger_default_def(void);

/* Creates a tugger for states of space, for up to max_rows tugged quantities
 * per call (at least 1). SCM_ERR_INVALID_ARGUMENT, SCM_ERR_LIMIT,
 * SCM_ERR_NO_MEMORY. */
SCM_API scm_status scm_tugger_create(const scm_tugger_def *def, scm_space *space,
                                     size_t max_rows, scm_tugger **out,
                                     scm_error *err);
SCM_API void scm_tugger_destroy(scm_tugger *tugger);

/* Which SVD computes the pseudo-inverse. */
typedef enum scm_svd_backend {
    SCM_SVD_AUTO = 0,     /* internal for small matrices (up to 6 rows or
                             columns, where it is measured faster), LAPACKE
                             for larger ones when built with it */
    SCM_SVD_LAPACKE = 1,  /* dgesvd; SCM_ERR_UNSUPPORTED without LAPACKE */
    SCM_SVD_INTERNAL = 2  /* one-sided Jacobi, always available */
} scm_svd_backend;

typedef struct scm_tug_options {
    size_t struct_size;      /* sizeof(scm_tug_options) */
    size_t max_iterations;   /* steps that end inside a zone; default 500 */
    double tolerance;        /* stop when the residual is at most this; 1e-10 */
    double svd_rtol;         /* drop singular values <= svd_rtol * largest; 1e-10 */
    double damping;          /* > 0: damped least squares; default 0, the paper's */
    scm_svd_backend svd;     /* default SCM_SVD_AUTO */
    const size_t *locked_factors; /* factors that must not move; may be NULL */
    size_t n_locked_factors;
    /* Added after 0.1 (appended; older callers keep the defaults). */
    size_t max_face_moves;   /* steps that end on a face, zone changes and hold
                                hops; 0 (default): 100 + 4 x the simplices of
                                the free factors */
    double stationarity_tol; /* a stall is a local optimum to this cosine;
                                in [0, 1), default 1e-7 (decreases of
                                |r|^2 finer than about 1e-15 |r|^2 are lost
                                in rounding, so the cosine a stop can be
                                checked to is about 3e-8) */
    size_t max_restarts;     /* solves begun again after a stop short of the
                                goal ("Restarts"); default 16, 0: none */
} scm_tug_options;

SCM_API scm_tug_options scm_tug_default_options(void);

/* Why a tug call stopped. */
typedef enum scm_tug_stop {
    SCM_TUG_CONVERGED = 0,      /* residual <= tolerance */
    SCM_TUG_STALLED = 1,        /* a local optimum: no admissible move reduces
                                   the residual (see "Stops" above) */
    SCM_TUG_ITERATION_LIMIT = 2 /* max_iterations or max_face_moves reached */
} scm_tug_stop;

/* Filled by a tug call when the caller passes one; struct_size must be set
 * (scm_tug_report_init does it), and only the fields it covers are written. */
typedef struct scm_tug_report {
    size_t struct_size;
    double residual_before;  /* weighted Euclidean norm of goal - q */
    double residual_after;
    size_t steps;            /* linear steps taken */
    size_t zones_entered;    /* zone changes */
    int on_boundary;         /* a free factor ended with a zero weight */
    scm_tug_stop stop;
    /* Added after 0.1 (appended; older callers keep the defaults). */
    size_t face_moves;       /* steps that ended on a face, zone changes and
                                hold hops: what max_face_moves counts */
    double stationarity;     /* at a stop short of the goal, the steepest
                                first-order descent left (a cosine, see
                                "Stops"); 0 when converged */
    size_t restarts;         /* solves begun again from a zone's centre after
                                a stop short of the goal ("Restarts") */
} scm_tug_report;

SCM_API scm_tug_report scm_tug_report_init(void);

/* The tugged quantities: evaluate `rows` values at state and, when jacobian
 * is not NULL, their Jacobian with respect to the state's current zone
 * weights, row-major rows x cols, columns laid out as scm_model_jacobian
 * lays them out (cols is scm_state_zone_weight_count(state)). Return
 * SCM_OK or an error, which the tug call passes on. */
typedef scm_status (*scm_tug_eval_fn)(void *user_data, const scm_state *state,
                                      double *values, double *jacobian, size_t rows,
                                      size_t cols, scm_error *err);

/* Told of every move a tug commits, just before the state changes: `from`
 * is the state as it is, `to` what it becomes; `crossed` is 1 for a zone
 * change (the same weights in another zone), 0 for a step within the zone.
 * Hysteresis accumulates here (scm_instance_tug). */
typedef void (*scm_tug_moved_fn)(void *user_data, const scm_state *from,
                                 const scm_state *to, int crossed);

typedef struct scm_tug_target {
    size_t struct_size;          /* sizeof(scm_tug_target) */
    size_t rows;                 /* m >= 1 quantities, at most the tugger's max_rows */
    const double *goal;          /* m goal values */
    const double *row_weights;   /* m weights >= 0 (NULL: all 1) */
    scm_tug_eval_fn eval;
    void *user_data;
    scm_tug_moved_fn moved;      /* may be NULL */
} scm_tug_target;

SCM_API scm_tug_target scm_tug_target_init(void);

/* Tugs state toward target's goal. opts and report may be NULL. The goal and
 * the weights must be finite and the start's residual |r|^2 representable
 * (SCM_ERR_NOT_FINITE, "the residual overflows"), the state of the
 * tugger's space (SCM_ERR_MISMATCH), locked factors in range
 * (SCM_ERR_OUT_OF_RANGE); an error from target->eval, or a non-finite value
 * or Jacobian entry from it, ends the call with that error. On any error the
 * state is left exactly as it was. */
SCM_API scm_status scm_tugger_tug(scm_tugger *tugger, scm_state *state,
                                  const scm_tug_target *target,
                                  const scm_tug_options *opts, scm_tug_report *report,
                                  scm_error *err);

/* Tugs n of model's parameters (indices in params, each at most once) toward
 * goal, with optional per-row weights. */
SCM_API scm_status scm_tugger_tug_params(scm_tugger *tugger, scm_state *state,
                                         const scm_model *model, const size_t *params,
                                         size_t n, const double *goal,
                                         const double *row_weights,
                                         const scm_tug_options *opts,
                                         scm_tug_report *report, scm_error *err);

#ifdef __cplusplus
}
#endif

#endif
