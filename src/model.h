/* model.h: the model's layout and zone kernels, shared by model.c and
 * model_block.c with tugging (tug.h) and instances (hysteresis.h). */
#ifndef SCM_MODEL_INTERNAL_H
#define SCM_MODEL_INTERNAL_H

#include "scm_model.h"
#include "state.h"

struct scm_model {
    scm__refcount refs;
    scm_allocator alloc;
    /* Which model this is and how often its values changed (configurations,
     * modes, zone data): a tugger's zone block gathered from it stays good
     * while both are the same (tug.c). Ids are never reused. */
    uint64_t id, version;
    scm_space *space;
    size_t n_params;
    char **param_names;
    struct scm__named *param_sorted; /* the names sorted, for look-ups */
    double *configs; /* vertex-major: configs[v * n_params + p] */
    size_t discrete_count;
    int32_t *discrete_default;
    /* Zones with a value of their own, sorted by zone. */
    size_t n_zone_discrete, zone_discrete_capacity;
    size_t *zone_discrete_zone;
    int32_t *zone_discrete_values; /* discrete_count per entry */
    /* Hysteresis (hysteresis.c): a scm_param_mode per parameter, and the
     * zones' own data sorted by (param, zone): corner values for a
     * semi-conservative parameter, corners x corners differences for a
     * non-conservative one. */
    unsigned char *param_mode;
    size_t n_hysteretic; /* parameters whose mode is not conservative */
    size_t n_hyst, hyst_capacity;
    struct scm__hyst_entry *hyst;
};

struct scm__hyst_entry {
    size_t param, zone;
    double *data;
};

/* The zone of a state as kernels walk it: per factor the owning simplex's
 * symbols and weights, and an odometer over the zone's corners (factor 0
 * slowest, each factor in its simplex's symbol order). The corners' visiting
 * order is the order of per-zone corner data (hysteresis). */
typedef struct scm__zone_walk {
    size_t k;
    size_t size[SCM_MAX_FACTORS];
    const size_t *symbols[SCM_MAX_FACTORS];
    const double *weights[SCM_MAX_FACTORS];
    size_t stride[SCM_MAX_FACTORS];
    size_t corner[SCM_MAX_FACTORS];
} scm__zone_walk;

static inline void scm__walk_start(scm__zone_walk *z, const scm_state *s)
{
    size_t i;
    z->k = s->space->n_factors;
    for (i = 0; i < z->k; i++) {
        z->size[i] = SCM__STATE_SIMPLEX_SIZE(s, i);
        z->symbols[i] = SCM__STATE_SIMPLEX_SYMBOLS(s, i);
        z->weights[i] = SCM__STATE_WEIGHTS(s, i);
        z->stride[i] = s->space->vertex_stride[i];
        z->corner[i] = 0;
    }
}

/* Advances to the next corner; 0 after the last. */
static inline int scm__walk_next(scm__zone_walk *z)
{
    size_t i = z->k;
    while (i-- > 0) {
        if (++z->corner[i] < z->size[i])
            return 1;
        z->corner[i] = 0;
    }
    return 0;
}

/* The current corner's vertex index in the space. */
static inline size_t scm__walk_vertex(const scm__zone_walk *z)
{
    size_t i, v = 0;
    for (i = 0; i < z->k; i++)
        v += z->symbols[i][z->corner[i]] * z->stride[i];
    return v;
}

/* lambda(v) of the current corner: the product of its symbols' weights. */
static inline double scm__walk_weight(const scm__zone_walk *z)
{
    size_t i;
    double w = 1.0;
    for (i = 0; i < z->k; i++)
        w *= z->weights[i][z->corner[i]];
    return w;
}

/* The same walk keeping each corner's weight and vertex up to date digit by
 * digit as the odometer turns (on average two factors a corner rather than
 * K): prod[K] is lambda(corner), multiplied in scm__walk_weight's order, so
 * the same bits; off[K] its vertex. */
typedef struct scm__corner_walk {
    scm__zone_walk z;
    double prod[SCM_MAX_FACTORS + 1];
    size_t off[SCM_MAX_FACTORS + 1];
} scm__corner_walk;

static inline void scm__corner_fill(scm__corner_walk *c, size_t from)
{
    size_t i;
    for (i = from; i < c->z.k; i++) {
        c->prod[i + 1] = c->prod[i] * c->z.weights[i][c->z.corner[i]];
        c->off[i + 1] = c->off[i] + c->z.symbols[i][c->z.corner[i]] * c->z.stride[i];
    }
}

static inline void scm__corner_start(scm__corner_walk *c, const scm_state *s)
{
    scm__walk_start(&c->z, s);
    c->prod[0] = 1.0;
    c->off[0] = 0;
    scm__corner_fill(c, 0);
}

/* Advances to the next corner; 0 after the last. */
static inline int scm__corner_next(scm__corner_walk *c)
{
    size_t i = c->z.k;
    while (i-- > 0) {
        if (++c->z.corner[i] < c->z.size[i]) {
            scm__corner_fill(c, i);
            return 1;
        }
        c->z.corner[i] = 0;
    }
    return 0;
}

/* grad += y * d lambda(corner) / d weights for the walk's current corner
 * (columns laid out as scm_model_jacobian's); prefix and suffix products
 * avoid dividing by a weight that may be 0. */
static inline void scm__walk_add_gradient(const scm__zone_walk *z, double y, double *grad)
{
    double prefix[SCM_MAX_FACTORS + 1], suffix[SCM_MAX_FACTORS + 1];
    size_t i, col = 0;
    prefix[0] = 1.0;
    for (i = 0; i < z->k; i++)
        prefix[i + 1] = prefix[i] * z->weights[i][z->corner[i]];
    suffix[z->k] = 1.0;
    for (i = z->k; i-- > 0;)
        suffix[i] = suffix[i + 1] * z->weights[i][z->corner[i]];
    for (i = 0; i < z->k; i++) {
        grad[col + z->corner[i]] += y * prefix[i] * suffix[i + 1];
        col += z->size[i];
    }
}

/* Every change to what the model evaluates to calls this. */
static inline void scm__model_changed(scm_model *m) { m->version++; }

/* Where (param, zone)'s entry is or would go in m->hyst; *found says
 * whether it is there. */
size_t scm__model_find_zone_data(const scm_model *m, size_t param, size_t zone, int *found);
/* The zone's own data for param (NULL: none). */
const double *scm__model_zone_data(const scm_model *m, size_t param, size_t zone);

/* The relative values of row r's parameter (params[r], or r without params)
 * in s's zone, in corner order, where it is semi-conservative and the zone
 * has them; else NULL. *zone caches s's zone (SCM__NONE: not looked up). */
const double *scm__model_relative_data(const scm_model *m, const scm_state *s,
                                      const size_t *params, size_t r, size_t *zone);

/* out[i] = value of parameter params[i] (params NULL: i) for i < n, at s:
 * the multilinear interpolation of the vertex configurations, or, for a
 * semi-conservative parameter in a zone with relative values of its own,
 * of those (the map is then discontinuous at the zone's boundary). */
void scm__model_eval_zone(const scm_model *m, const scm_state *s, const size_t *params,
                          size_t n, double *out);
/* Row-major n x W Jacobian with respect to the zone's weights, as
 * scm_model_jacobian documents; out is overwritten. */
void scm__model_jacobian_zone(const scm_model *m, const scm_state *s,
                              const size_t *params, size_t n, double *out);

/* A zone's corner values of a few parameters (a tug's), gathered once and
 * then contracted factor by factor (model_block.c): a tug evaluates the
 * same zone many times, and reading the corners' configurations, strided by
 * the model's parameter count, is what walking the zone costs most. The
 * values and the Jacobian agree with scm__model_eval_zone and
 * scm__model_jacobian_zone to rounding (the sums are nested, not in corner
 * order). */
typedef struct scm__zone_block {
    const scm_model *m;
    const size_t *params; /* NULL: rows 0 .. n-1 */
    size_t n;
    double *mem; /* scm__zone_block_doubles of them, the caller's */
    /* The zone gathered, and where its arrays are: per factor (k + 1 each,
     * in the caller's SCM__ZONE_BLOCK_INDICES(k)), the owning simplex, its
     * size, run[i] = prod_{j>=i} size_j, and where level i and factor i's
     * suffix weights start. */
    int gathered, contracted;
    size_t k, cols; /* the zone's corners: run[0] */
    size_t *simplex, *size, *run, *level_start, *suffix_start;
    double *x;      /* n x corners: each row's corner values in corner order */
    double *levels; /* levels 1 .. K: n x run[i] partial sums each */
    double *suffix; /* per factor i, the run[i + 1] suffix weights */
    double *at;     /* the zone's weights the levels were contracted at */
} scm__zone_block;

/* Doubles a block needs for n rows in the space's largest zone; 0 when that
 * is more than a block is for (SCM__ZONE_BLOCK_MAX): callers then walk the
 * zone with the kernels above. */
#define SCM__ZONE_BLOCK_MAX ((size_t)1 << 17)
size_t scm__zone_block_doubles(const scm_space *sp, size_t n);
#define SCM__ZONE_BLOCK_INDICES(k) (5 * ((k) + 1))
void scm__zone_block_init(scm__zone_block *b, const scm_model *m, const size_t *params,
                          size_t n, double *mem, size_t *indices);
/* values (n) and, when jac is not NULL, the n x W Jacobian at s, as
 * scm__model_eval_zone and scm__model_jacobian_zone write them; gathers s's
 * zone when it is not the block's, and contracts only when s's weights
 * differ from the last contraction's. */
void scm__zone_block_eval(scm__zone_block *b, const scm_state *s, double *values,
                          double *jac);

#endif
