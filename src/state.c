/* state.c: states: per factor an owning simplex and barycentric weights. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "state.h"

scm_state_def scm_state_default_def(void)
{
    scm_state_def def;
    memset(&def, 0, sizeof def);
    def.struct_size = sizeof def;
    return def;
}

/* The rule's name (docs/design.md); scm_state_default_def stays for 0.1's hosts. */
scm_state_def scm_state_def_init(void)
{
    return scm_state_default_def();
}

/* Puts factor i at the symbol at position `pos` of `simplex`. */
static void put_vertex(scm_state *s, size_t i, size_t simplex, size_t pos)
{
    size_t j, n;
    double *w = SCM__STATE_WEIGHTS(s, i);
    s->simplex[i] = simplex;
    n = SCM__STATE_SIMPLEX_SIZE(s, i);
    for (j = 0; j < n; j++)
        w[j] = (j == pos) ? 1.0 : 0.0;
}

/* One allocation of a state of space: the struct, the weights, the
 * simplices. The space's sizes were counted without overflow when it was
 * made, and a state's arrays are no larger than its own. */
static size_t state_bytes(const scm_space *space)
{
    return sizeof(scm_state) + space->slot_offset[space->n_factors] * sizeof(double) +
           space->n_factors * sizeof(size_t);
}

scm_status scm__state_alloc(const scm_allocator *requested, scm_space *space,
                            scm_state **out, const char *fn, scm_error *err)
{
    scm_state *s;
    scm_status st;
    scm_allocator alloc;
    if (requested == NULL)
        requested = &space->alloc;
    st = scm__allocator_init(&alloc, requested, fn, err);
    if (st != SCM_OK)
        return st;
    /* The struct, then the weights (doubles stay aligned: the struct's size
     * is a multiple of a pointer's, and so of a double's alignment on every
     * target we build for), then the simplices. */
    s = scm__calloc(&alloc, 1, state_bytes(space));
    if (s == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    s->weights = (double *)(void *)(s + 1);
    s->simplex = (size_t *)(void *)(s->weights + space->slot_offset[space->n_factors]);
    s->alloc = alloc;
    s->space = scm_space_reference(space);
    *out = s;
    return SCM_OK;
}

scm_status scm_state_create(const scm_state_def *def, scm_space *space, scm_state **out,
                            scm_error *err)
{
    static const char fn[] = "scm_state_create";
    scm_state *s;
    scm_status st;
    size_t i;
    SCM__CHECK_ARG(err, fn, space);
    SCM__CHECK_ARG(err, fn, out);
    if (def != NULL) {
        st = scm__check_def(def->struct_size, sizeof(size_t), sizeof *def, fn, err);
        if (st != SCM_OK)
            return st;
    }
    st = scm__state_alloc(def && SCM__DEF_HAS(def, scm_state_def, allocator)
                         ? def->allocator : NULL,
                     space, &s, fn, err);
    if (st != SCM_OK)
        return st;
    for (i = 0; i < space->n_factors; i++)
        put_vertex(s, i, 0, 0);
    *out = s;
    return scm__ok(err);
}

scm_status scm_state_clone(const scm_state *src, scm_state **out, scm_error *err)
{
    static const char fn[] = "scm_state_clone";
    scm_state *s;
    scm_status st;
    SCM__CHECK_ARG(err, fn, src);
    SCM__CHECK_ARG(err, fn, out);
    st = scm__state_alloc(&src->alloc, src->space, &s, fn, err);
    if (st != SCM_OK)
        return st;
    scm_state_copy(s, src, NULL);
    *out = s;
    return scm__ok(err);
}

void scm_state_destroy(scm_state *s)
{
    scm_allocator a;
    if (s == NULL)
        return;
    a = s->alloc;
    scm_space_destroy(s->space);
    scm__free(&a, s);
}

scm_status scm_state_copy(scm_state *dst, const scm_state *src, scm_error *err)
{
    static const char fn[] = "scm_state_copy";
    const scm_space *sp;
    SCM__CHECK_ARG(err, fn, dst);
    SCM__CHECK_ARG(err, fn, src);
    if (dst->space != src->space)
        return scm__fail(err, SCM_ERR_MISMATCH, "%s: the states belong to different "
                         "spaces", fn);
    sp = src->space;
    memcpy(dst->simplex, src->simplex, sp->n_factors * sizeof(size_t));
    memcpy(dst->weights, src->weights, sp->slot_offset[sp->n_factors] * sizeof(double));
    return scm__ok(err);
}

scm_space *scm_state_space(const scm_state *s) { return s ? s->space : NULL; }

/* ---- setting ----------------------------------------------------------- */

static scm_status check_factor(const scm_state *s, size_t factor, const char *fn,
                               scm_error *err)
{
    SCM__CHECK_PARAM(err, fn, s, "state");
    if (factor >= s->space->n_factors)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: factor %zu is out of range "
                         "(%zu factors)", fn, factor, s->space->n_factors);
    return SCM_OK;
}

static double clamp01(double w) { return w < 0.0 ? 0.0 : (w > 1.0 ? 1.0 : w); }

/* Validates n weights for `simplex` of factor i, in the simplex's order. */
static scm_status check_local(const scm_state *s, size_t i, size_t simplex,
                              const double *w, size_t n, const char *fn,
                              scm_error *err)
{
    const scm_complex *c = s->space->factors[i];
    const char *factor = s->space->names[i];
    size_t j, size = c->simplex_start[simplex + 1] - c->simplex_start[simplex];
    double sum = 0.0;
    if (n != size)
        return scm__fail(err, SCM_ERR_SIZE, "%s: factor '%s' simplex %zu has %zu "
                         "symbols, %zu weights given", fn, factor, simplex, size, n);
    for (j = 0; j < n; j++) {
        const char *sym = c->symbol_names[c->simplex_symbols[c->simplex_start[simplex] + j]];
        if (!isfinite(w[j]))
            return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: factor '%s': weight of "
                             "symbol '%s' is %g", fn, factor, sym, w[j]);
        if (w[j] < -SCM_WEIGHT_TOLERANCE || w[j] > 1.0 + SCM_WEIGHT_TOLERANCE)
            return scm__fail(err, SCM_ERR_NOT_IN_COMPLEX, "%s: factor '%s': weight of "
                             "symbol '%s' is %.17g, outside [0, 1]", fn, factor, sym,
                             w[j]);
        sum += w[j];
    }
    if (fabs(sum - 1.0) > SCM_WEIGHT_TOLERANCE)
        return scm__fail(err, SCM_ERR_NOT_IN_COMPLEX, "%s: factor '%s': weights sum "
                         "to %.17g, not 1", fn, factor, sum);
    return SCM_OK;
}

static void put_local(scm_state *s, size_t i, size_t simplex, const double *w)
{
    size_t j, n;
    double *dst = SCM__STATE_WEIGHTS(s, i);
    s->simplex[i] = simplex;
    n = SCM__STATE_SIMPLEX_SIZE(s, i);
    for (j = 0; j < n; j++)
        dst[j] = clamp01(w[j]);
}

/* Copies the owning simplex's entries out of dense weights, clamped. */
static void put_dense(scm_state *s, size_t i, size_t simplex, const double *dense)
{
    size_t j, n;
    const size_t *symbols;
    double *dst = SCM__STATE_WEIGHTS(s, i);
    s->simplex[i] = simplex;
    n = SCM__STATE_SIMPLEX_SIZE(s, i);
    symbols = SCM__STATE_SIMPLEX_SYMBOLS(s, i);
    for (j = 0; j < n; j++)
        dst[j] = clamp01(dense[symbols[j]]);
}

static scm_status locate_dense(const scm_state *s, size_t i, const double *dense,
                               const char *fn, size_t *simplex, scm_error *err)
{
    char what[SCM_NAME_MAX + 64];
    snprintf(what, sizeof what, "%s: factor '%s'", fn, s->space->names[i]);
    return scm__complex_locate(s->space->factors[i], dense, SCM_WEIGHT_TOLERANCE,
                               s->simplex[i], what, simplex, err);
}

scm_status scm_state_set_factor(scm_state *s, size_t factor, size_t simplex,
                                const double *weights, size_t n, scm_error *err)
{
    static const char fn[] = "scm_state_set_factor";
    scm_status st = check_factor(s, factor, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, weights);
    if (simplex >= s->space->factors[factor]->n_simplices)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: factor '%s' has no simplex %zu",
                         fn, s->space->names[factor], simplex);
    st = check_local(s, factor, simplex, weights, n, fn, err);
    if (st != SCM_OK)
        return st;
    put_local(s, factor, simplex, weights);
    return scm__ok(err);
}

scm_status scm_state_set_factor_weights(scm_state *s, size_t factor,
                                        const double *weights, size_t n, scm_error *err)
{
    static const char fn[] = "scm_state_set_factor_weights";
    size_t simplex;
    scm_status st = check_factor(s, factor, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, weights);
    if (n != s->space->factors[factor]->n_symbols)
        return scm__fail(err, SCM_ERR_SIZE, "%s: factor '%s' has %zu symbols, %zu "
                         "weights given", fn, s->space->names[factor],
                         s->space->factors[factor]->n_symbols, n);
    st = locate_dense(s, factor, weights, fn, &simplex, err);
    if (st != SCM_OK)
        return st;
    put_dense(s, factor, simplex, weights);
    return scm__ok(err);
}

scm_status scm_state_set_factor_named(scm_state *s, const char *factor_name, size_t n,
                                      const char *const *symbols, const double *weights,
                                      scm_error *err)
{
    static const char fn[] = "scm_state_set_factor_named";
    const scm_complex *c;
    double *dense;
    size_t factor, i, simplex;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, s, "state");
    SCM__CHECK_ARG(err, fn, factor_name);
    if (n > 0) {
        SCM__CHECK_ARG(err, fn, symbols);
        SCM__CHECK_ARG(err, fn, weights);
    }
    st = scm_space_factor_index(s->space, factor_name, &factor, err);
    if (st != SCM_OK)
        return scm__fail(err, st, "%s: no factor named '%s'", fn, factor_name);
    c = s->space->factors[factor];
    dense = scm__calloc(&s->alloc, c->n_symbols, sizeof(double));
    if (dense == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    for (i = 0; i < n && st == SCM_OK; i++) {
        size_t sym, j;
        const char *name = symbols[i] ? symbols[i] : "(NULL)";
        st = scm_complex_symbol_index(c, name, &sym, err);
        if (st != SCM_OK) {
            st = scm__fail(err, st, "%s: factor '%s' has no symbol named '%s'", fn,
                           factor_name, name);
            break;
        }
        for (j = 0; j < i; j++)
            if (strcmp(symbols[j], name) == 0)
                st = scm__fail(err, SCM_ERR_INVALID_ARGUMENT,
                               "%s: factor '%s': symbol '%s' is named twice", fn,
                               factor_name, name);
        dense[sym] = weights[i];
    }
    if (st == SCM_OK)
        st = locate_dense(s, factor, dense, fn, &simplex, err);
    if (st == SCM_OK)
        put_dense(s, factor, simplex, dense);
    scm__free(&s->alloc, dense);
    return st == SCM_OK ? scm__ok(err) : st;
}

scm_status scm_state_set_weights(scm_state *s, const double *weights, size_t n,
                                 scm_error *err)
{
    static const char fn[] = "scm_state_set_weights";
    size_t i, simplices[SCM_MAX_FACTORS];
    const scm_space *sp;
    SCM__CHECK_PARAM(err, fn, s, "state");
    SCM__CHECK_ARG(err, fn, weights);
    sp = s->space;
    if (n != sp->symbol_count)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the space has %zu symbols, %zu weights "
                         "given", fn, sp->symbol_count, n);
    for (i = 0; i < sp->n_factors; i++) {
        scm_status st = locate_dense(s, i, weights + sp->symbol_offset[i], fn,
                                     &simplices[i], err);
        if (st != SCM_OK)
            return st;
    }
    for (i = 0; i < sp->n_factors; i++)
        put_dense(s, i, simplices[i], weights + sp->symbol_offset[i]);
    return scm__ok(err);
}

scm_status scm_state_set_vertex(scm_state *s, const size_t *symbols, size_t n,
                                scm_error *err)
{
    static const char fn[] = "scm_state_set_vertex";
    size_t i, vertex;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, s, "state");
    st = scm_space_vertex_index(s->space, symbols, n, &vertex, err);
    if (st != SCM_OK)
        return scm__within(err, st, fn);
    for (i = 0; i < n; i++) {
        const scm_complex *c = s->space->factors[i];
        size_t simplex = scm__complex_find_simplex(c, &symbols[i], 1, s->simplex[i]);
        put_vertex(s, i, simplex, scm__simplex_position(c, simplex, symbols[i]));
    }
    return scm__ok(err);
}

scm_status scm_state_set_vertex_index(scm_state *s, size_t vertex, scm_error *err)
{
    static const char fn[] = "scm_state_set_vertex_index";
    size_t symbols[SCM_MAX_FACTORS];
    scm_status st;
    SCM__CHECK_PARAM(err, fn, s, "state");
    st = scm_space_vertex_symbols(s->space, vertex, symbols, s->space->n_factors, err);
    if (st == SCM_OK)
        st = scm_state_set_vertex(s, symbols, s->space->n_factors, err);
    return scm__within(err, st, fn);
}

/* ---- reading ----------------------------------------------------------- */

static void get_dense(const scm_state *s, size_t i, double *dense)
{
    size_t j, n = SCM__STATE_SIMPLEX_SIZE(s, i);
    const size_t *symbols = SCM__STATE_SIMPLEX_SYMBOLS(s, i);
    const double *w = SCM__STATE_WEIGHTS(s, i);
    memset(dense, 0, s->space->factors[i]->n_symbols * sizeof(double));
    for (j = 0; j < n; j++)
        dense[symbols[j]] = w[j];
}

scm_status scm_state_get_weights(const scm_state *s, double *weights, size_t n,
                                 scm_error *err)
{
    static const char fn[] = "scm_state_get_weights";
    size_t i;
    SCM__CHECK_PARAM(err, fn, s, "state");
    SCM__CHECK_ARG(err, fn, weights);
    if (n != s->space->symbol_count)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the space has %zu symbols, buffer "
                         "holds %zu", fn, s->space->symbol_count, n);
    for (i = 0; i < s->space->n_factors; i++)
        get_dense(s, i, weights + s->space->symbol_offset[i]);
    return scm__ok(err);
}

scm_status scm_state_factor_weights(const scm_state *s, size_t factor, double *weights,
                                    size_t n, scm_error *err)
{
    static const char fn[] = "scm_state_factor_weights";
    scm_status st = check_factor(s, factor, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, weights);
    if (n != s->space->factors[factor]->n_symbols)
        return scm__fail(err, SCM_ERR_SIZE, "%s: factor '%s' has %zu symbols, buffer "
                         "holds %zu", fn, s->space->names[factor],
                         s->space->factors[factor]->n_symbols, n);
    get_dense(s, factor, weights);
    return scm__ok(err);
}

size_t scm_state_factor_simplex(const scm_state *s, size_t factor)
{
    if (s == NULL || factor >= s->space->n_factors)
        return SCM__NONE;
    return s->simplex[factor];
}

const double *scm_state_simplex_weights(const scm_state *s, size_t factor, size_t *size)
{
    if (s == NULL || factor >= s->space->n_factors) {
        if (size != NULL)
            *size = 0;
        return NULL;
    }
    if (size != NULL)
        *size = SCM__STATE_SIMPLEX_SIZE(s, factor);
    return SCM__STATE_WEIGHTS(s, factor);
}

size_t scm_state_zone(const scm_state *s)
{
    size_t i, zone = 0;
    if (s == NULL)
        return SCM__NONE;
    for (i = 0; i < s->space->n_factors; i++)
        zone += s->simplex[i] * s->space->zone_stride[i];
    return zone;
}

size_t scm_state_zone_weight_count(const scm_state *s)
{
    size_t i, total = 0;
    if (s == NULL)
        return 0;
    for (i = 0; i < s->space->n_factors; i++)
        total += SCM__STATE_SIMPLEX_SIZE(s, i);
    return total;
}

scm_status scm_state_check(const scm_state *s, scm_error *err)
{
    static const char fn[] = "scm_state_check";
    size_t i;
    SCM__CHECK_PARAM(err, fn, s, "state");
    for (i = 0; i < s->space->n_factors; i++) {
        const scm_complex *c = s->space->factors[i];
        size_t j, n;
        const double *w = SCM__STATE_WEIGHTS(s, i);
        double sum = 0.0;
        if (s->simplex[i] >= c->n_simplices)
            return scm__fail(err, SCM_ERR_NOT_IN_COMPLEX, "%s: factor '%s' is owned by "
                             "simplex %zu, which does not exist", fn, s->space->names[i],
                             s->simplex[i]);
        n = SCM__STATE_SIMPLEX_SIZE(s, i);
        for (j = 0; j < n; j++) {
            if (!(w[j] >= 0.0 && w[j] <= 1.0))
                return scm__fail(err, SCM_ERR_NOT_IN_COMPLEX, "%s: factor '%s': weight "
                                 "%zu is %.17g, outside [0, 1]", fn, s->space->names[i],
                                 j, w[j]);
            sum += w[j];
        }
        if (fabs(sum - 1.0) > SCM_WEIGHT_TOLERANCE)
            return scm__fail(err, SCM_ERR_NOT_IN_COMPLEX, "%s: factor '%s': weights sum "
                             "to %.17g, not 1", fn, s->space->names[i], sum);
    }
    return scm__ok(err);
}
