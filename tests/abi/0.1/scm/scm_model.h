/* scm_model.h: the re-parameterization map (paper section 2.4).
 *
 * A model maps states of a space to configurations: vectors of P named
 * configuration parameters. The author gives one configuration per vertex of
 * the space (all zeros until set); within a zone the map is multilinear:
 *
 *     x'[p] = sum over the zone's corners v of  lambda(v) * x[v][p],
 *
 * where lambda(v) multiplies each factor's weight of v's symbol. Evaluation
 * visits only the current zone's corners, so it costs O(corners x P) (or
 * O(corners x m) for a subset of m parameters) whatever the size of the
 * complexes, and allocates nothing.
 *
 * A model may also carry a discrete value per zone (section 2.4): a vector
 * of D integers, such as the front-to-back order of a graphic's primitives,
 * with a default for zones given none.
 *
 * A model is reference counted and holds a reference to its space. It is
 * mutable while authored; evaluation only reads it, so any number of threads
 * may evaluate one model at once as long as nobody changes it meanwhile.
 */
#ifndef SCM_MODEL_H
#define SCM_MODEL_H

#include "scm_state.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scm_model scm_model;

typedef struct scm_model_def {
    size_t struct_size;              /* sizeof(scm_model_def) */
    const scm_allocator *allocator;  /* NULL: the space's allocator */
    size_t discrete_count;           /* D, integers per zone (default 0) */
} scm_model_def;

SCM_API scm_model_def scm_model_default_def(void);

/* Creates a model over space with n_params parameters (at least one) named by
 * param_names (distinct, copied). All vertex configurations start at 0, the
 * discrete default at all zeros. SCM_ERR_INVALID_ARGUMENT, SCM_ERR_LIMIT when
 * vertices x parameters overflows, SCM_ERR_NO_MEMORY. */
SCM_API scm_status scm_model_create(const scm_model_def *def, scm_space *space,
                                    size_t n_params, const char *const *param_names,
                                    scm_model **out, scm_error *err);
SCM_API scm_model *scm_model_reference(scm_model *model);
SCM_API void scm_model_destroy(scm_model *model);

/* Queries; 0 or NULL for a NULL model or index out of range. */
SCM_API scm_space *scm_model_space(const scm_model *model);
SCM_API size_t scm_model_param_count(const scm_model *model);
SCM_API const char *scm_model_param_name(const scm_model *model, size_t param);
SCM_API scm_status scm_model_param_index(const scm_model *model, const char *name,
                                         size_t *param, scm_error *err);

/* ---- vertex configurations --------------------------------------------- */
/* Setters check every value first and change nothing on error:
 * SCM_ERR_NOT_FINITE names the vertex and parameter of a NaN or infinity. */

/* Sets the configuration (n must be P) of the vertex given by one symbol
 * index per factor (n_symbols must be the factor count). */
SCM_API scm_status scm_model_set_vertex(scm_model *model, const size_t *symbols,
                                        size_t n_symbols, const double *config,
                                        size_t n, scm_error *err);
/* The same with the vertex given by one symbol name per factor. */
SCM_API scm_status scm_model_set_vertex_named(scm_model *model,
                                              const char *const *symbols,
                                              size_t n_symbols, const double *config,
                                              size_t n, scm_error *err);
/* Sets every configuration from vertex-major data: configs[v * P + p]
 * (n must be vertex count x P). */
SCM_API scm_status scm_model_set_vertices(scm_model *model, const double *configs,
                                          size_t n, scm_error *err);
/* Reads one vertex's configuration (by vertex index) or all of them. */
SCM_API scm_status scm_model_get_vertex(const scm_model *model, size_t vertex,
                                        double *config, size_t n, scm_error *err);
SCM_API scm_status scm_model_get_vertices(const scm_model *model, double *configs,
                                          size_t n, scm_error *err);

/* ---- evaluation -------------------------------------------------------- */
/* All evaluation functions need a state of the model's own space
 * (SCM_ERR_MISMATCH otherwise) and allocate nothing. */

/* The map's value: the multilinear interpolation of the vertex
 * configurations within the state's zone, except for a semi-conservative
 * parameter in a zone given relative values of its own
 * (scm_model_set_zone_relative): there it interpolates those, so the map
 * is multilinear in each zone and may jump at zone boundaries (the paper's
 * "relative values are present in the range of the map"). An instance's
 * actual values are another thing (scm_instance_eval). */

/* The configuration at state; n must be P. */
SCM_API scm_status scm_model_eval(const scm_model *model, const scm_state *state,
                                  double *out, size_t n, scm_error *err);
/* The n parameters listed in params (indices, repeats allowed) at state,
 * out[i] for params[i]. */
SCM_API scm_status scm_model_eval_subset(const scm_model *model, const scm_state *state,
                                         const size_t *params, size_t n, double *out,
                                         scm_error *err);
/* Jacobian of the n listed parameters (params NULL: all P, in order) with
 * respect to the weights of the current zone, each factor's taken with the
 * other factors' fixed. Row-major, n rows by W = scm_state_zone_weight_count
 * columns: columns are factor 0's owning-simplex weights in simplex order,
 * then factor 1's, and so on. out_len must be n x W. */
SCM_API scm_status scm_model_jacobian(const scm_model *model, const scm_state *state,
                                      const size_t *params, size_t n, double *out,
                                      size_t out_len, scm_error *err);

/* ---- discrete per-zone values ------------------------------------------ */

SCM_API size_t scm_model_discrete_count(const scm_model *model);
/* Sets the value of zones that have none of their own (n must be D). */
SCM_API scm_status scm_model_set_discrete_default(scm_model *model,
                                                  const int32_t *values, size_t n,
                                                  scm_error *err);
/* Gives zone its own value (n must be D); SCM_ERR_OUT_OF_RANGE for a bad zone. */
SCM_API scm_status scm_model_set_zone_discrete(scm_model *model, size_t zone,
                                               const int32_t *values, size_t n,
                                               scm_error *err);
/* Makes zone fall back on the default again. */
SCM_API scm_status scm_model_clear_zone_discrete(scm_model *model, size_t zone,
                                                 scm_error *err);
/* The value for zone: its own or the default (n must be D). */
SCM_API scm_status scm_model_zone_discrete(const scm_model *model, size_t zone,
                                           int32_t *values, size_t n, scm_error *err);
/* The value for the state's current zone. */
SCM_API scm_status scm_model_discrete(const scm_model *model, const scm_state *state,
                                      int32_t *values, size_t n, scm_error *err);

#ifdef __cplusplus
}
#endif

#endif
