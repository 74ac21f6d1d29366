/* scm_state.h: states, the points of a state space.
 *
 * A state holds, for each factor, the top-level simplex that owns it and its
 * barycentric weights in that simplex (one per symbol of the simplex, in the
 * simplex's increasing symbol order). Simplices are closed (paper appendix
 * A.2): a state on a face shared by several simplices still belongs to
 * exactly one of them, and setting a state keeps the current owner whenever
 * it contains the new weights.
 *
 * Invariant after every call, successful or not: every weight is in [0, 1],
 * each factor's weights sum to 1 within SCM_WEIGHT_TOLERANCE, and only the
 * owning simplex's symbols carry weight.
 *
 * A state is mutable and owned by one thread at a time. It holds a reference
 * to its space.
 */
#ifndef SCM_STATE_H
#define SCM_STATE_H

#include "scm_space.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scm_state scm_state;

typedef struct scm_state_def {
    size_t struct_size;              /* sizeof(scm_state_def) */
    const scm_allocator *allocator;  /* NULL: the space's allocator */
} scm_state_def;

SCM_API scm_state_def scm_state_default_def(void);

/* Creates a state of space at its first vertex: in every factor, weight 1 on
 * the first symbol of simplex 0. *out is owned by the caller. */
SCM_API scm_status scm_state_create(const scm_state_def *def, scm_space *space,
                                    scm_state **out, scm_error *err);
/* A new state equal to src, using src's allocator. */
SCM_API scm_status scm_state_clone(const scm_state *src, scm_state **out,
                                   scm_error *err);
SCM_API void scm_state_destroy(scm_state *state);
/* Copies src into dst; SCM_ERR_MISMATCH unless both share one space. */
SCM_API scm_status scm_state_copy(scm_state *dst, const scm_state *src, scm_error *err);

/* Borrowed: valid while the state lives. */
SCM_API scm_space *scm_state_space(const scm_state *state);

/* ---- setting ----------------------------------------------------------- */
/* Every setter validates all of its input first and changes nothing when
 * any of it is bad: SCM_ERR_NOT_FINITE for NaN or infinity,
 * SCM_ERR_NOT_IN_COMPLEX for weights outside the complex (the message says
 * which weight and why), SCM_ERR_SIZE, SCM_ERR_OUT_OF_RANGE,
 * SCM_ERR_UNKNOWN_NAME. Weights within SCM_WEIGHT_TOLERANCE outside [0, 1]
 * are clamped; nothing else is changed, so values read back are the values
 * given. */

/* Puts factor in `simplex` with n weights in the simplex's symbol order. */
SCM_API scm_status scm_state_set_factor(scm_state *state, size_t factor,
                                        size_t simplex, const double *weights,
                                        size_t n, scm_error *err);
/* Sets factor from n dense weights, one per symbol of its complex; the owner
 * is the current simplex if it contains them, else the lowest-numbered one. */
SCM_API scm_status scm_state_set_factor_weights(scm_state *state, size_t factor,
                                                const double *weights, size_t n,
                                                scm_error *err);
/* Sets the factor called factor_name from n (symbol name, weight) pairs;
 * symbols not named get weight 0. */
SCM_API scm_status scm_state_set_factor_named(scm_state *state,
                                              const char *factor_name, size_t n,
                                              const char *const *symbols,
                                              const double *weights, scm_error *err);
/* Sets every factor from dense weights, all factors one after another (n must
 * be scm_space_symbol_count). All or nothing. */
SCM_API scm_status scm_state_set_weights(scm_state *state, const double *weights,
                                         size_t n, scm_error *err);
/* Moves to a vertex given by one symbol index per factor. */
SCM_API scm_status scm_state_set_vertex(scm_state *state, const size_t *symbols,
                                        size_t n, scm_error *err);
/* Moves to a vertex given by its index in the space. */
SCM_API scm_status scm_state_set_vertex_index(scm_state *state, size_t vertex,
                                              scm_error *err);

/* ---- reading ----------------------------------------------------------- */

/* Dense weights of all factors (n must be scm_space_symbol_count). */
SCM_API scm_status scm_state_get_weights(const scm_state *state, double *weights,
                                         size_t n, scm_error *err);
/* Dense weights of one factor (n must be its complex's symbol count). */
SCM_API scm_status scm_state_factor_weights(const scm_state *state, size_t factor,
                                            double *weights, size_t n,
                                            scm_error *err);
/* The simplex that owns factor; (size_t)-1 for a bad state or factor. */
SCM_API size_t scm_state_factor_simplex(const scm_state *state, size_t factor);
/* The factor's weights in its owning simplex, in the simplex's symbol order;
 * *size receives their count. Valid until the state next changes. NULL for a
 * bad state or factor. */
SCM_API const double *scm_state_simplex_weights(const scm_state *state, size_t factor,
                                                size_t *size);
/* The zone the state is in: the tuple of owning simplices. */
SCM_API size_t scm_state_zone(const scm_state *state);
/* Number of weights in the current zone: the sum over factors of the owning
 * simplices' sizes; the column count of scm_model_jacobian. */
SCM_API size_t scm_state_zone_weight_count(const scm_state *state);

/* Checks the invariant above; SCM_ERR_NOT_IN_COMPLEX naming the first
 * violation. The library keeps it, so this is for tests and assertions. */
SCM_API scm_status scm_state_check(const scm_state *state, scm_error *err);

#ifdef __cplusplus
}
#endif

#endif
