/* fuzz_api: bytes decoded into a sequence of API calls -- build complexes,
 * a space, a model (some parameters hysteretic), a state, an instance and a
 * tugger, then set weights, tug (with options), tug the instance, move it,
 * evaluate the model and the instance, take Jacobians, give zones
 * hysteresis data and discrete values and read them back, change vertices
 * and actual values, set the state by each setter and locate it -- with the
 * state invariants checked after every call, whatever it returned.
 * tests/fuzz/reach/api.txt lists what its corpus must reach. */
#include "fuzz_common.h"

#include <scm/scm_hysteresis.h>

enum { MAX_FACTORS = 3, MAX_PARAMS = 3, MAX_STEPS = 64, MAX_CORNERS = 64, MAX_DISCRETE = 2 };

typedef struct reader {
    const unsigned char *p;
    size_t left;
} reader;

static unsigned next(reader *r)
{
    if (r->left == 0)
        return 0;
    r->left--;
    return *r->p++;
}

/* A number in [-8, 8), or now and then an extreme or a NaN. */
static double number(reader *r)
{
    unsigned b = next(r);
    if (b == 255)
        return NAN;
    if (b == 254)
        return 1e300;
    return ((double)b - 128.0) / 16.0;
}

static scm_complex *complex_from(reader *r)
{
    static const char *const names[] = {"a", "b", "c", "d", "e", "f"};
    size_t n = 2 + next(r) % 5, m = 1 + next(r) % 4, sizes[4], syms[4 * 6], k = 0, s, i;
    scm_complex *c = NULL;
    for (s = 0; s < m; s++) {
        unsigned mask = next(r) % (1u << n);
        sizes[s] = 0;
        for (i = 0; i < n; i++)
            if (mask & (1u << i)) {
                syms[k++] = i;
                sizes[s]++;
            }
    }
    if (scm_complex_create(NULL, n, names, m, sizes, syms, &c, NULL) != SCM_OK)
        FUZZ_ASSERT(c == NULL);
    return c;
}

/* Every vertex configuration: the first ones from the input, the rest
 * spread from a salt, so that a big space does not eat the whole input
 * before the first call. */
static double *configs_from(reader *r, size_t count)
{
    double *configs = calloc(count + 1, sizeof *configs);
    unsigned salt = next(r);
    size_t i;
    FUZZ_ASSERT(configs != NULL);
    for (i = 0; i < count; i++)
        configs[i] = i < 8 ? number(r) : (double)((i * (2 * salt + 1) * 37) % 256) / 16.0 - 8.0;
    return configs;
}

/* Tug options from one byte: the defaults, or damping, the internal SVD,
 * a locked factor, few iterations, no restarts. */
static const scm_tug_options *options_from(reader *r, scm_tug_options *o, size_t *locked,
                                           size_t k)
{
    unsigned b = next(r);
    if ((b & 1) == 0)
        return NULL;
    *o = scm_tug_default_options();
    if (b & 2)
        o->damping = 0.01 * (double)(1 + (b >> 5));
    if (b & 4)
        o->svd = SCM_SVD_INTERNAL;
    if (b & 8) {
        *locked = (b >> 5) % (k + 1); /* k: out of range, refused */
        o->locked_factors = locked;
        o->n_locked_factors = 1;
    }
    if (b & 16) {
        o->max_iterations = 1 + (b >> 6);
        o->max_restarts = 0;
    }
    return o;
}

static void check_report(scm_status st, const scm_tug_report *rep)
{
    if (st == SCM_OK)
        FUZZ_ASSERT(!isnan(rep->residual_before) && !isnan(rep->residual_after));
}

static void check(const scm_state *s, const scm_instance *inst)
{
    FUZZ_ASSERT(scm_state_check(s, NULL) == SCM_OK);
    if (inst)
        FUZZ_ASSERT(scm_state_check(scm_instance_state(inst), NULL) == SCM_OK);
}

/* Hysteresis data for the zone the instance is in: relative values or
 * differences (a non-zero diagonal, or a NaN, is refused). */
static void zone_data(reader *r, scm_model *model, const scm_instance *inst, size_t param)
{
    const scm_state *s = scm_instance_state(inst);
    size_t zone = scm_state_zone(s);
    size_t n = scm_space_zone_corner_count(scm_model_space(model), zone), i;
    double values[MAX_CORNERS * MAX_CORNERS], back[MAX_CORNERS * MAX_CORNERS];
    int own = -1;
    if (n == 0 || n > MAX_CORNERS)
        return;
    if (scm_model_param_mode(model, param) == SCM_PARAM_NON_CONSERVATIVE) {
        for (i = 0; i < n * n; i++)
            values[i] = i % (n + 1) == 0 && next(r) % 8 != 0 ? 0.0 : number(r);
        if (scm_model_set_zone_differences(model, param, zone, values, n * n, NULL) ==
            SCM_OK) {
            FUZZ_ASSERT(scm_model_get_zone_differences(model, param, zone, back, n * n, &own,
                                                       NULL) == SCM_OK && own == 1);
            FUZZ_ASSERT(memcmp(values, back, n * n * sizeof *back) == 0);
        }
    } else {
        for (i = 0; i < n; i++)
            values[i] = number(r);
        if (scm_model_set_zone_relative(model, param, zone, values, n, NULL) == SCM_OK) {
            FUZZ_ASSERT(scm_model_get_zone_relative(model, param, zone, back, n, &own, NULL) ==
                            SCM_OK && own == 1);
            FUZZ_ASSERT(memcmp(values, back, n * sizeof *back) == 0);
        }
    }
    if (next(r) % 4 == 0) { /* dropped again: the zone falls back */
        size_t count = 0;
        scm_model_clear_zone_data(model, param, zone, NULL);
        FUZZ_ASSERT(scm_model_data_zones(model, param, NULL, 0, &count, NULL) == SCM_OK);
        if (scm_model_param_mode(model, param) == SCM_PARAM_SEMI_CONSERVATIVE)
            FUZZ_ASSERT(scm_model_get_zone_relative(model, param, zone, back, n, &own, NULL) ==
                            SCM_OK && own == 0);
    }
}

/* A discrete value for the state's zone, or the default; what the zone
 * then reads is what was set (or, cleared, the default). */
static void discrete(reader *r, scm_model *model, const scm_state *state)
{
    size_t d = scm_model_discrete_count(model), zone = scm_state_zone(state), i;
    int32_t values[MAX_DISCRETE], back[MAX_DISCRETE], dflt[MAX_DISCRETE];
    unsigned how = next(r) % 3;
    for (i = 0; i < d; i++)
        values[i] = (int32_t)next(r) - 128;
    if (how == 0 && scm_model_set_zone_discrete(model, zone, values, d, NULL) == SCM_OK) {
        FUZZ_ASSERT(scm_model_discrete(model, state, back, d, NULL) == SCM_OK);
        FUZZ_ASSERT(d == 0 || memcmp(values, back, d * sizeof *back) == 0);
    } else if (how == 1) {
        scm_model_set_discrete_default(model, values, d, NULL);
    } else if (scm_model_clear_zone_discrete(model, zone, NULL) == SCM_OK && d > 0) {
        FUZZ_ASSERT(scm_model_zone_discrete(model, zone, back, d, NULL) == SCM_OK);
        FUZZ_ASSERT(scm_model_zone_discrete(model, (size_t)-1, dflt, d, NULL) != SCM_OK);
    }
}

/* The state set by one of its other setters; a state that took it is a
 * point of each complex, which locate finds. */
static void set_state(reader *r, scm_state *state, scm_complex *const *factors, size_t k,
                      size_t f)
{
    scm_space *space = scm_state_space(state);
    size_t n = scm_space_symbol_count(space), i, simplex;
    double dense[MAX_FACTORS * 6], w[6];
    scm_state *copy = NULL;
    switch (next(r) % 4) {
    case 0:
        scm_state_set_vertex_index(state, next(r) % (scm_space_vertex_count(space) + 1), NULL);
        break;
    case 1: { /* weights in one simplex, given in its symbol order */
        size_t s = next(r) % (scm_complex_simplex_count(factors[f]) + 1); /* +1: refused */
        size_t m = s < scm_complex_simplex_count(factors[f]) ? scm_complex_simplex_size(factors[f], s) : 1;
        for (i = 0; i < m; i++)
            w[i] = (double)(next(r) % 5) / 4.0;
        scm_state_set_factor(state, f, s, w, m, NULL);
        break;
    }
    case 2:
        for (i = 0; i < n; i++)
            dense[i] = (double)(next(r) % 3) / 2.0;
        scm_state_set_weights(state, dense, n, NULL);
        break;
    default: /* a clone reads the same */
        FUZZ_ASSERT(scm_state_clone(state, &copy, NULL) == SCM_OK);
        FUZZ_ASSERT(scm_state_get_weights(copy, dense, n, NULL) == SCM_OK);
        scm_state_destroy(copy);
        break;
    }
    for (i = 0; i < k; i++) {
        size_t m = scm_complex_symbol_count(factors[i]);
        FUZZ_ASSERT(scm_state_factor_weights(state, i, w, m, NULL) == SCM_OK);
        FUZZ_ASSERT(scm_complex_locate(factors[i], w, m, 1e-9, &simplex, NULL) == SCM_OK);
    }
}

static void eval_checked(const scm_model *model, const scm_state *state, const size_t *params,
                         size_t n_params)
{
    double out[MAX_PARAMS];
    size_t i;
    if (scm_model_eval(model, state, out, n_params, NULL) == SCM_OK)
        for (i = 0; i < n_params; i++)
            FUZZ_ASSERT(!isnan(out[i]));
    if (scm_model_eval_subset(model, state, params, n_params, out, NULL) == SCM_OK)
        for (i = 0; i < n_params; i++)
            FUZZ_ASSERT(!isnan(out[i]));
}

static void jacobian_checked(const scm_model *model, const scm_state *state,
                             const scm_instance *inst, const size_t *params, size_t n_params)
{
    double jac[MAX_PARAMS * 18];
    size_t w = scm_state_zone_weight_count(state), i;
    if (w > 18)
        return;
    if (scm_model_jacobian(model, state, NULL, n_params, jac, n_params * w, NULL) == SCM_OK)
        for (i = 0; i < n_params * w; i++)
            FUZZ_ASSERT(!isnan(jac[i]));
    w = scm_state_zone_weight_count(scm_instance_state(inst));
    if (w <= 18 &&
        scm_instance_jacobian(inst, params, n_params, jac, n_params * w, NULL) == SCM_OK)
        for (i = 0; i < n_params * w; i++)
            FUZZ_ASSERT(!isnan(jac[i]));
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    static const char *const param_names[MAX_PARAMS] = {"x", "y", "z"};
    reader r = {data, size};
    size_t k = 1 + next(&r) % MAX_FACTORS, f, i;
    unsigned shape = next(&r); /* parameters, and (above 2) integers per zone */
    size_t n_params = 1 + shape % MAX_PARAMS;
    scm_model_def mdef = scm_model_default_def();
    scm_complex *factors[MAX_FACTORS] = {NULL, NULL, NULL};
    scm_space *space = NULL;
    scm_model *model = NULL;
    scm_state *state = NULL, *target = NULL;
    scm_instance *inst = NULL;
    scm_tugger *tugger = NULL;
    double *configs = NULL, weights[6], out[MAX_PARAMS];
    size_t vertices, steps = 0;
    mdef.discrete_count = (shape / MAX_PARAMS) % (MAX_DISCRETE + 1);
    for (f = 0; f < k; f++)
        if ((factors[f] = complex_from(&r)) == NULL)
            goto done;
    if (scm_space_create(NULL, k, factors, NULL, &space, NULL) != SCM_OK ||
        scm_model_create(&mdef, space, n_params, param_names, &model, NULL) != SCM_OK)
        goto done;
    vertices = scm_space_vertex_count(space);
    configs = configs_from(&r, vertices * n_params);
    scm_model_set_vertices(model, configs, vertices * n_params, NULL); /* NaN: refused */
    for (i = 0; i < n_params; i++)
        scm_model_set_param_mode(model, i, (scm_param_mode)(next(&r) % 4), NULL); /* 3: refused */
    FUZZ_ASSERT(scm_state_create(NULL, space, &state, NULL) == SCM_OK);
    FUZZ_ASSERT(scm_state_create(NULL, space, &target, NULL) == SCM_OK);
    FUZZ_ASSERT(scm_instance_create(NULL, model, &inst, NULL) == SCM_OK);
    FUZZ_ASSERT(scm_tugger_create(NULL, space, MAX_PARAMS, &tugger, NULL) == SCM_OK);
    while (r.left > 0 && steps++ < MAX_STEPS) {
        unsigned op = next(&r) % 12;
        size_t params[MAX_PARAMS] = {0, 1, 2}, locked = 0;
        double goal[MAX_PARAMS], row_weights[MAX_PARAMS];
        scm_tug_options o;
        scm_tug_report rep = scm_tug_report_init();
        f = next(&r) % k;
        for (i = 0; i < MAX_PARAMS; i++) {
            goal[i] = number(&r);
            row_weights[i] = (double)(next(&r) % 4) / 2.0;
        }
        switch (op) {
        case 0: { /* weights, often not a point of the complex: refused */
            size_t n = scm_complex_symbol_count(factors[f]);
            for (i = 0; i < n; i++)
                weights[i] = (double)(next(&r) % 5) / 4.0;
            scm_state_set_factor_weights(state, f, weights, n, NULL);
            break;
        }
        case 1: {
            const scm_tug_options *opts = options_from(&r, &o, &locked, k);
            check_report(scm_tugger_tug_params(tugger, state, model, params, n_params, goal,
                                               goal[0] > 0 ? row_weights : NULL, opts, &rep,
                                               NULL),
                         &rep);
            break;
        }
        case 2: {
            const scm_tug_options *opts = options_from(&r, &o, &locked, k);
            check_report(scm_instance_tug(inst, tugger, params, n_params, goal,
                                          goal[0] > 0 ? row_weights : NULL, opts, &rep, NULL),
                         &rep);
            break;
        }
        case 3: { /* move the instance to where the state is, or to a vertex */
            size_t n = scm_complex_symbol_count(factors[f]), vertex = next(&r) % n;
            for (i = 0; i < n; i++)
                weights[i] = i == vertex ? 1.0 : 0.0;
            scm_state_set_factor_weights(target, f, weights, n, NULL);
            scm_instance_move(inst, next(&r) % 2 ? target : state, NULL);
            break;
        }
        case 4:
            if (scm_instance_eval(inst, out, n_params, NULL) == SCM_OK)
                for (i = 0; i < n_params; i++)
                    FUZZ_ASSERT(!isnan(out[i]));
            break;
        case 5:
            jacobian_checked(model, state, inst, params, n_params);
            break;
        case 6:
            eval_checked(model, state, params, n_params);
            break;
        case 7:
            zone_data(&r, model, inst, next(&r) % n_params);
            break;
        case 8: { /* one vertex changes: the tugger's kept corners are stale */
            size_t symbols[MAX_FACTORS], g;
            for (g = 0; g < k; g++)
                symbols[g] = next(&r) % scm_complex_symbol_count(factors[g]);
            scm_model_set_vertex(model, symbols, k, goal, n_params, NULL);
            break;
        }
        case 9: /* actual values: set (refused for a conservative one) or reset */
            if (goal[1] > 0)
                scm_instance_set_actual(inst, next(&r) % n_params, goal[2], NULL);
            else
                scm_instance_reset_actual(inst, NULL);
            break;
        case 10:
            discrete(&r, model, state);
            break;
        default:
            set_state(&r, state, factors, k, f);
            break;
        }
        check(state, inst);
        check(target, NULL);
    }
done:
    scm_tugger_destroy(tugger);
    scm_instance_destroy(inst);
    scm_state_destroy(state);
    scm_state_destroy(target);
    scm_model_destroy(model);
    scm_space_destroy(space);
    for (f = 0; f < MAX_FACTORS; f++)
        scm_complex_destroy(factors[f]);
    free(configs);
    return 0;
}
