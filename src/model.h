/* model.h: the model's layout and zone kernels, shared with tugging. */
#ifndef SCM_MODEL_INTERNAL_H
#define SCM_MODEL_INTERNAL_H

#include "scm_model.h"
#include "state.h"

struct scm_model {
    scm__refcount refs;
    scm_allocator alloc;
    scm_space *space;
    size_t n_params;
    char **param_names;
    double *configs; /* vertex-major: configs[v * n_params + p] */
    size_t discrete_count;
    int32_t *discrete_default;
    /* Zones with a value of their own, sorted by zone. */
    size_t n_zone_discrete, zone_discrete_capacity;
    size_t *zone_discrete_zone;
    int32_t *zone_discrete_values; /* discrete_count per entry */
};

/* out[i] = value of parameter params[i] (params NULL: i) for i < n, at s. */
void scm__model_eval_zone(const scm_model *m, const scm_state *s, const size_t *params,
                          size_t n, double *out);
/* Row-major n x W Jacobian with respect to the zone's weights, as
 * scm_model_jacobian documents; out is overwritten. */
void scm__model_jacobian_zone(const scm_model *m, const scm_state *s,
                              const size_t *params, size_t n, double *out);

#endif
