/* fuzz_api: bytes decoded into a sequence of API calls -- build complexes,
 * a space, a model (some parameters hysteretic), a state, an instance and a
 * tugger, then set weights, tug, tug the instance, move it, evaluate -- with
 * the state invariants checked after every call, whatever it returned. */
#include "fuzz_common.h"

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

static void check(const scm_state *s, const scm_instance *inst)
{
    FUZZ_ASSERT(scm_state_check(s, NULL) == SCM_OK);
    if (inst)
        FUZZ_ASSERT(scm_state_check(scm_instance_state(inst), NULL) == SCM_OK);
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    reader r = {data, size};
    size_t k = 1 + next(&r) % 3, f, i, n_params = 1 + next(&r) % 3;
    scm_complex *factors[3] = {NULL, NULL, NULL};
    scm_space *space = NULL;
    scm_model *model = NULL;
    scm_state *state = NULL, *target = NULL;
    scm_instance *inst = NULL;
    scm_tugger *tugger = NULL;
    double *configs = NULL, weights[6], out[3], jac[3 * 18];
    size_t vertices, steps = 0;
    for (f = 0; f < k; f++)
        if ((factors[f] = complex_from(&r)) == NULL)
            goto done;
    if (scm_space_create(NULL, k, factors, NULL, &space, NULL) != SCM_OK ||
        scm_model_create(NULL, space, n_params, NULL, &model, NULL) != SCM_OK)
        goto done;
    vertices = scm_space_vertex_count(space);
    configs = calloc(vertices * n_params + 1, sizeof *configs);
    FUZZ_ASSERT(configs != NULL);
    for (i = 0; i < vertices * n_params; i++)
        configs[i] = number(&r);
    scm_model_set_vertices(model, configs, vertices * n_params, NULL); /* NaN: refused */
    for (i = 0; i < n_params; i++)
        scm_model_set_param_mode(model, i, (scm_param_mode)(next(&r) % 3), NULL);
    FUZZ_ASSERT(scm_state_create(NULL, space, &state, NULL) == SCM_OK);
    FUZZ_ASSERT(scm_state_create(NULL, space, &target, NULL) == SCM_OK);
    FUZZ_ASSERT(scm_instance_create(NULL, model, &inst, NULL) == SCM_OK);
    FUZZ_ASSERT(scm_tugger_create(NULL, space, 3, &tugger, NULL) == SCM_OK);
    while (r.left > 0 && steps++ < 64) {
        unsigned op = next(&r) % 6;
        size_t params[3] = {0, 1, 2};
        double goal[3];
        f = next(&r) % k;
        goal[0] = number(&r);
        goal[1] = number(&r);
        goal[2] = number(&r);
        switch (op) {
        case 0: { /* weights, often not a point of the complex: refused */
            size_t n = scm_complex_symbol_count(factors[f]);
            for (i = 0; i < n; i++)
                weights[i] = (double)(next(&r) % 5) / 4.0;
            scm_state_set_factor_weights(state, f, weights, n, NULL);
            break;
        }
        case 1:
            scm_tugger_tug_params(tugger, state, model, params, n_params, goal, NULL, NULL,
                                  NULL, NULL);
            break;
        case 2:
            scm_instance_tug(inst, tugger, params, n_params, goal, NULL, NULL, NULL, NULL);
            break;
        case 3: { /* move the instance to where the state is, or elsewhere */
            size_t n = scm_complex_symbol_count(factors[f]);
            for (i = 0; i < n; i++)
                weights[i] = i == next(&r) % n ? 1.0 : 0.0;
            scm_state_set_factor_weights(target, f, weights, n, NULL);
            scm_instance_move(inst, next(&r) % 2 ? target : state, NULL);
            break;
        }
        case 4:
            if (scm_instance_eval(inst, out, n_params, NULL) == SCM_OK)
                for (i = 0; i < n_params; i++)
                    FUZZ_ASSERT(!isnan(out[i]));
            break;
        default: {
            size_t w = scm_state_zone_weight_count(state);
            if (w <= 18 && scm_model_jacobian(model, state, NULL, n_params, jac, n_params * w,
                                              NULL) == SCM_OK)
                for (i = 0; i < n_params * w; i++)
                    FUZZ_ASSERT(!isnan(jac[i]));
            break;
        }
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
    for (f = 0; f < 3; f++)
        scm_complex_destroy(factors[f]);
    free(configs);
    return 0;
}
