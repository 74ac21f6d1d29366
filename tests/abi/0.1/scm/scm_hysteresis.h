/* scm_hysteresis.h: hysteresis (paper appendix A.2) and model instances.
 *
 * Some configuration parameters must not be a function of state: a wheel's
 * rotation, a walker's horizontal position. The map then gives *relative*
 * values, and an instance of the model accumulates the parameter's *actual*
 * value as its state moves. A parameter is
 *
 *  - conservative (the default): actual = relative, a function of state;
 *  - semi-conservative: each zone has its own relative value at each of its
 *    corners (a vertex may have different values in different zones). A
 *    move within a zone adds the change of the zone's multilinear relative
 *    value; crossing into another zone adds nothing (the jump is ignored);
 *  - non-conservative: each zone has a difference dx(v, v') for every
 *    ordered pair of its corners, dx(v, v) = 0. A move within a zone from
 *    lambda to lambda' adds  sum_v sum_v' lambda(v) dx(v, v') lambda'(v'),
 *    lambda(v) being the product of the corner's symbols' weights; crossing
 *    a zone boundary adds nothing. With antisymmetric differences
 *    (dx(v', v) = -dx(v, v')) a straight path in one factor adds the same
 *    however many steps it is cut into; with a symmetric part, even a move
 *    of length 0 adds lambda^T dx lambda (so do not give one).
 *
 * Zone data lists a zone's corners in the order scm_space_zone_corners
 * gives: factor 0 slowest, each factor in its simplex's symbol order.
 * Zones given no data fall back on the vertex configurations: relative value
 * x[v][p] (semi-conservative) and differences x[v'][p] - x[v][p]
 * (non-conservative), which make the parameter behave conservatively there.
 *
 * An instance owns a state of the model's space and the actual values, and
 * every change of its state goes through accumulation: scm_instance_move
 * for driving (a move between zones is split at their shared face) and
 * scm_instance_tug for tugging (every tug step stays in one zone).
 */
#ifndef SCM_HYSTERESIS_H
#define SCM_HYSTERESIS_H

#include "scm_tug.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum scm_param_mode {
    SCM_PARAM_CONSERVATIVE = 0,
    SCM_PARAM_SEMI_CONSERVATIVE = 1,
    SCM_PARAM_NON_CONSERVATIVE = 2
} scm_param_mode;

/* The vertex indices of a zone's corners, in zone-data order (n must be
 * scm_space_zone_corner_count). */
SCM_API scm_status scm_space_zone_corners(const scm_space *space, size_t zone,
                                          size_t *vertices, size_t n, scm_error *err);

/* Sets a parameter's mode. Changing it discards the parameter's zone data.
 * SCM_ERR_OUT_OF_RANGE, SCM_ERR_INVALID_ARGUMENT for an unknown mode. */
SCM_API scm_status scm_model_set_param_mode(scm_model *model, size_t param,
                                            scm_param_mode mode, scm_error *err);
/* The mode; SCM_PARAM_CONSERVATIVE for a bad model or parameter. */
SCM_API scm_param_mode scm_model_param_mode(const scm_model *model, size_t param);

/* Semi-conservative data: the relative values at zone's n corners (n must
 * be the corner count). SCM_ERR_INVALID_ARGUMENT unless the parameter is
 * semi-conservative; SCM_ERR_NOT_FINITE names the corner. */
SCM_API scm_status scm_model_set_zone_relative(scm_model *model, size_t param,
                                               size_t zone, const double *values,
                                               size_t n, scm_error *err);
/* Non-conservative data: dx as a row-major corners x corners matrix,
 * dx[v * n + v'] for the move from corner v to corner v' (n_values must be
 * corners^2). A non-zero diagonal entry is SCM_ERR_INVALID_ARGUMENT. */
SCM_API scm_status scm_model_set_zone_differences(scm_model *model, size_t param,
                                                  size_t zone, const double *dx,
                                                  size_t n_values, scm_error *err);
/* Reads a zone's data into values (n as above): the zone's own data when
 * *own is set to 1, else the fallback from the vertex configurations. */
SCM_API scm_status scm_model_get_zone_relative(const scm_model *model, size_t param,
                                               size_t zone, double *values, size_t n,
                                               int *own, scm_error *err);
SCM_API scm_status scm_model_get_zone_differences(const scm_model *model, size_t param,
                                                  size_t zone, double *dx,
                                                  size_t n_values, int *own,
                                                  scm_error *err);
/* Drops a zone's own data (it falls back on the vertex configurations). */
SCM_API scm_status scm_model_clear_zone_data(scm_model *model, size_t param,
                                             size_t zone, scm_error *err);
/* The zones with data of their own for param, increasing: up to capacity
 * written, *count the total (capacity 0 counts). */
SCM_API scm_status scm_model_data_zones(const scm_model *model, size_t param,
                                        size_t *zones, size_t capacity, size_t *count,
                                        scm_error *err);

/* ---- instances --------------------------------------------------------- */

typedef struct scm_instance scm_instance;

typedef struct scm_instance_def {
    size_t struct_size;              /* sizeof(scm_instance_def) */
    const scm_allocator *allocator;  /* NULL: the model's allocator */
    /* Added after 0.1 (appended; older callers keep the default). */
    const scm_state *state;          /* where it starts (copied; a state of the
                                        model's space); NULL: the first vertex */
} scm_instance_def;

SCM_API scm_instance_def scm_instance_default_def(void);

/* Creates an instance of model (it takes a reference) at def->state (or
 * the space's first vertex), each actual value starting at the map's
 * (relative) value there: nothing is accumulated on the way. For a
 * non-conservative parameter the relative value is the multilinear value of
 * the vertex configurations (a base the differences accumulate onto).
 * SCM_ERR_MISMATCH for a start state of another space. */
SCM_API scm_status scm_instance_create(const scm_instance_def *def, scm_model *model,
                                       scm_instance **out, scm_error *err);
SCM_API void scm_instance_destroy(scm_instance *instance);

/* Borrowed; the state changes only through the functions below. */
SCM_API scm_model *scm_instance_model(const scm_instance *instance);
SCM_API const scm_state *scm_instance_state(const scm_instance *instance);

/* Moves the instance to the state `to` (of the model's space), accumulating.
 * Within a zone: one move from the current weights to to's. Into another
 * zone: each factor whose simplex changes first moves, in the old zone, to
 * the face its old and new simplices share (keeping its weights there,
 * renormalised; or the new weights on the face when the old have none
 * there; or the face's centre), the zone boundary is crossed (nothing is
 * added), and the move ends in the new zone. Simplices that share no face
 * are a jump: nothing is added at all. SCM_ERR_MISMATCH for a state of
 * another space. */
SCM_API scm_status scm_instance_move(scm_instance *instance, const scm_state *to,
                                     scm_error *err);

/* The configuration: conservative parameters from the map, hysteretic ones
 * their actual values (n must be the parameter count). */
SCM_API scm_status scm_instance_eval(const scm_instance *instance, double *out,
                                     size_t n, scm_error *err);

/* Jacobian of the n listed parameters' values with respect to the current
 * zone's weights, laid out as scm_model_jacobian's; for a hysteretic
 * parameter it is the derivative of the accumulated value (of the relative
 * value in this zone, or of the non-conservative increment from here). */
SCM_API scm_status scm_instance_jacobian(const scm_instance *instance,
                                         const size_t *params, size_t n, double *out,
                                         size_t out_len, scm_error *err);

/* Actual values of hysteretic parameters (a conservative parameter's is its
 * relative value, and setting it is SCM_ERR_INVALID_ARGUMENT). */
SCM_API scm_status scm_instance_get_actual(const scm_instance *instance, size_t param,
                                           double *value, scm_error *err);
SCM_API scm_status scm_instance_set_actual(scm_instance *instance, size_t param,
                                           double value, scm_error *err);
/* Sets every hysteretic parameter's actual value to its relative value at
 * the current state (also the way to resynchronise after a mode change). */
SCM_API scm_status scm_instance_reset_actual(scm_instance *instance, scm_error *err);

/* Tugs n of the model's parameters (hysteretic ones included: their
 * derivative is that of the accumulated value) toward goal, accumulating at
 * every step; see scm_tugger_tug_params for the arguments. tugger must be
 * made for the model's space. On error the instance is left as it was. */
SCM_API scm_status scm_instance_tug(scm_instance *instance, scm_tugger *tugger,
                                    const size_t *params, size_t n, const double *goal,
                                    const double *row_weights,
                                    const scm_tug_options *opts, scm_tug_report *report,
                                    scm_error *err);

#ifdef __cplusplus
}
#endif

#endif
