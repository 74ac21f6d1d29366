/* space.c: cross products of complexes; vertex and zone numbering. */
#include <stdio.h>
#include <string.h>

#include "space.h"

scm_space_def scm_space_default_def(void)
{
    scm_space_def def;
    memset(&def, 0, sizeof def);
    def.struct_size = sizeof def;
    return def;
}

/* The rule's name (docs/design.md); scm_space_default_def stays for 0.1's hosts. */
scm_space_def scm_space_def_init(void)
{
    return scm_space_default_def();
}

static scm_status set_names(scm_space *sp, const char *const *names, const char *fn,
                            scm_error *err)
{
    size_t i, j;
    for (i = 0; i < sp->n_factors; i++) {
        if (names == NULL) {
            snprintf(sp->names[i], sizeof sp->names[i], "S%zu", i + 1);
            continue;
        }
        {
            scm_status st = scm__check_name(names[i], "factor", i, fn, err);
            if (st != SCM_OK)
                return st;
        }
        for (j = 0; j < i; j++)
            if (strcmp(names[i], names[j]) == 0)
                return scm__fail(err, SCM_ERR_INVALID_ARGUMENT,
                                 "factors %zu and %zu are both named '%s'", j, i,
                                 names[i]);
        memcpy(sp->names[i], names[i], strlen(names[i]) + 1);
    }
    return SCM_OK;
}

/* Strides, counts and offsets; fails only when a count overflows size_t. */
static scm_status set_layout(scm_space *sp, scm_error *err)
{
    size_t i, vertices = 1, zones = 1;
    for (i = sp->n_factors; i-- > 0;) {
        const scm_complex *c = sp->factors[i];
        sp->vertex_stride[i] = vertices;
        sp->zone_stride[i] = zones;
        if (!scm__mul(vertices, c->n_symbols, &vertices) ||
            !scm__mul(zones, c->n_simplices, &zones))
            return scm__fail(err, SCM_ERR_LIMIT,
                             "scm_space_create: the space has more than SIZE_MAX "
                             "vertices or zones");
    }
    sp->vertex_count = vertices;
    sp->zone_count = zones;
    sp->symbol_offset[0] = sp->slot_offset[0] = 0;
    for (i = 0; i < sp->n_factors; i++) {
        sp->symbol_offset[i + 1] = sp->symbol_offset[i] + sp->factors[i]->n_symbols;
        sp->slot_offset[i + 1] = sp->slot_offset[i] + sp->factors[i]->max_simplex_size;
    }
    sp->symbol_count = sp->symbol_offset[sp->n_factors];
    return SCM_OK;
}

scm_status scm_space_create(const scm_space_def *def, size_t n_factors,
                            scm_complex *const *factors,
                            const char *const *factor_names, scm_space **out,
                            scm_error *err)
{
    static const char fn[] = "scm_space_create";
    scm_allocator alloc;
    scm_space *sp;
    scm_status st;
    size_t i;

    SCM__CHECK_ARG(err, fn, out);
    SCM__CHECK_ARG(err, fn, factors);
    st = SCM__DEF_ALLOCATOR(def, NULL, &alloc, fn, err);
    if (st != SCM_OK)
        return st;
    if (n_factors == 0)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: a space needs at least "
                         "one factor", fn);
    if (n_factors > SCM_MAX_FACTORS)
        return scm__fail(err, SCM_ERR_LIMIT, "%s: %zu factors, more than "
                         "SCM_MAX_FACTORS (%d)", fn, n_factors, SCM_MAX_FACTORS);
    for (i = 0; i < n_factors; i++)
        if (factors[i] == NULL)
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: factor %zu is NULL",
                             fn, i);

    sp = scm__calloc(&alloc, 1, sizeof *sp);
    if (sp == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    sp->alloc = alloc;
    sp->n_factors = n_factors;
    for (i = 0; i < n_factors; i++)
        sp->factors[i] = factors[i];
    st = set_names(sp, factor_names, fn, err);
    if (st == SCM_OK)
        st = set_layout(sp, err);
    if (st != SCM_OK) {
        scm__free(&alloc, sp);
        return st;
    }
    scm__ref_init(&sp->refs);
    for (i = 0; i < n_factors; i++)
        scm_complex_reference(sp->factors[i]);
    *out = sp;
    return scm__ok(err);
}

scm_space *scm_space_reference(scm_space *sp)
{
    if (sp != NULL)
        scm__ref_inc(&sp->refs);
    return sp;
}

void scm_space_destroy(scm_space *sp)
{
    size_t i;
    scm_allocator a;
    if (sp == NULL || !scm__ref_dec(&sp->refs))
        return;
    for (i = 0; i < sp->n_factors; i++)
        scm_complex_destroy(sp->factors[i]);
    a = sp->alloc;
    scm__free(&a, sp);
}

size_t scm_space_factor_count(const scm_space *sp) { return sp ? sp->n_factors : 0; }

scm_complex *scm_space_factor(const scm_space *sp, size_t factor)
{
    return (sp != NULL && factor < sp->n_factors) ? sp->factors[factor] : NULL;
}

const char *scm_space_factor_name(const scm_space *sp, size_t factor)
{
    return (sp != NULL && factor < sp->n_factors) ? sp->names[factor] : NULL;
}

size_t scm_space_vertex_count(const scm_space *sp) { return sp ? sp->vertex_count : 0; }
size_t scm_space_zone_count(const scm_space *sp) { return sp ? sp->zone_count : 0; }
size_t scm_space_symbol_count(const scm_space *sp) { return sp ? sp->symbol_count : 0; }

size_t scm_space_symbol_offset(const scm_space *sp, size_t factor)
{
    return (sp != NULL && factor < sp->n_factors) ? sp->symbol_offset[factor] : 0;
}

scm_status scm_space_factor_index(const scm_space *sp, const char *name, size_t *factor,
                                  scm_error *err)
{
    static const char fn[] = "scm_space_factor_index";
    size_t i;
    SCM__CHECK_PARAM(err, fn, sp, "space");
    SCM__CHECK_ARG(err, fn, name);
    SCM__CHECK_ARG(err, fn, factor);
    for (i = 0; i < sp->n_factors; i++)
        if (strcmp(sp->names[i], name) == 0) {
            *factor = i;
            return scm__ok(err);
        }
    return scm__fail(err, SCM_ERR_UNKNOWN_NAME, "%s: no factor named '%s'", fn, name);
}

/* tuple_name: the parameter as the header names it. */
static scm_status check_tuple(const scm_space *sp, const void *tuple, const char *tuple_name,
                              size_t n, const char *fn, scm_error *err)
{
    SCM__CHECK_PARAM(err, fn, sp, "space");
    SCM__CHECK_PARAM(err, fn, tuple, tuple_name);
    if (n != sp->n_factors)
        return scm__fail(err, SCM_ERR_SIZE, "%s: %zu entries given, the space has %zu "
                         "factors", fn, n, sp->n_factors);
    return SCM_OK;
}

scm_status scm_space_vertex_index(const scm_space *sp, const size_t *symbols, size_t n,
                                  size_t *vertex, scm_error *err)
{
    static const char fn[] = "scm_space_vertex_index";
    size_t i, v = 0;
    scm_status st = check_tuple(sp, symbols, "symbols", n, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, vertex);
    for (i = 0; i < n; i++) {
        if (symbols[i] >= sp->factors[i]->n_symbols)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE,
                             "%s: symbol %zu is out of range for factor '%s' (%zu "
                             "symbols)", fn, symbols[i], sp->names[i],
                             sp->factors[i]->n_symbols);
        v += symbols[i] * sp->vertex_stride[i];
    }
    *vertex = v;
    return scm__ok(err);
}

scm_status scm_space_vertex_symbols(const scm_space *sp, size_t vertex, size_t *symbols,
                                    size_t n, scm_error *err)
{
    static const char fn[] = "scm_space_vertex_symbols";
    size_t i;
    scm_status st = check_tuple(sp, symbols, "symbols", n, fn, err);
    if (st != SCM_OK)
        return st;
    if (vertex >= sp->vertex_count)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: vertex %zu is out of range "
                         "(%zu vertices)", fn, vertex, sp->vertex_count);
    for (i = 0; i < n; i++)
        symbols[i] = (vertex / sp->vertex_stride[i]) % sp->factors[i]->n_symbols;
    return scm__ok(err);
}

scm_status scm_space_vertex_index_named(const scm_space *sp, const char *const *names,
                                        size_t n, size_t *vertex, scm_error *err)
{
    static const char fn[] = "scm_space_vertex_index_named";
    size_t i, symbols[SCM_MAX_FACTORS];
    scm_status st = check_tuple(sp, names, "symbols", n, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, vertex);
    for (i = 0; i < n; i++) {
        st = scm_complex_symbol_index(sp->factors[i], names[i], &symbols[i], err);
        if (st != SCM_OK)
            return scm__fail(err, st, "%s: factor '%s' has no symbol named '%s'", fn,
                             sp->names[i], names[i] ? names[i] : "(NULL)");
    }
    return scm__within(err, scm_space_vertex_index(sp, symbols, n, vertex, err), fn);
}

scm_status scm_space_zone_index(const scm_space *sp, const size_t *simplices, size_t n,
                                size_t *zone, scm_error *err)
{
    static const char fn[] = "scm_space_zone_index";
    size_t i, z = 0;
    scm_status st = check_tuple(sp, simplices, "simplices", n, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, zone);
    for (i = 0; i < n; i++) {
        if (simplices[i] >= sp->factors[i]->n_simplices)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE,
                             "%s: simplex %zu is out of range for factor '%s' (%zu "
                             "simplices)", fn, simplices[i], sp->names[i],
                             sp->factors[i]->n_simplices);
        z += simplices[i] * sp->zone_stride[i];
    }
    *zone = z;
    return scm__ok(err);
}

scm_status scm_space_zone_simplices(const scm_space *sp, size_t zone, size_t *simplices,
                                    size_t n, scm_error *err)
{
    static const char fn[] = "scm_space_zone_simplices";
    size_t i;
    scm_status st = check_tuple(sp, simplices, "simplices", n, fn, err);
    if (st != SCM_OK)
        return st;
    if (zone >= sp->zone_count)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: zone %zu is out of range "
                         "(%zu zones)", fn, zone, sp->zone_count);
    for (i = 0; i < n; i++)
        simplices[i] = (zone / sp->zone_stride[i]) % sp->factors[i]->n_simplices;
    return scm__ok(err);
}

size_t scm_space_zone_corner_count(const scm_space *sp, size_t zone)
{
    size_t i, corners = 1;
    if (sp == NULL || zone >= sp->zone_count)
        return 0;
    for (i = 0; i < sp->n_factors; i++) {
        size_t s = (zone / sp->zone_stride[i]) % sp->factors[i]->n_simplices;
        corners *= sp->factors[i]->simplex_start[s + 1] - sp->factors[i]->simplex_start[s];
    }
    return corners;
}

/* ---- names for messages ------------------------------------------------ */

void scm__vertex_name(const scm_space *sp, size_t vertex, char *out, size_t cap)
{
    size_t i, len = 0;
    out[0] = '\0';
    for (i = 0; i < sp->n_factors; i++) {
        const scm_complex *cx = sp->factors[i];
        size_t sym = (vertex / sp->vertex_stride[i]) % cx->n_symbols;
        scm__append(out, cap, &len, "%s%s", i ? ", " : "(", cx->symbol_names[sym]);
    }
    scm__append(out, cap, &len, ")");
}

void scm__zone_name(const scm_space *sp, size_t zone, char *out, size_t cap)
{
    size_t i, j, len = 0;
    out[0] = '\0';
    for (i = 0; i < sp->n_factors; i++) {
        const scm_complex *cx = sp->factors[i];
        size_t s = (zone / sp->zone_stride[i]) % cx->n_simplices;
        scm__append(out, cap, &len, "%s{", i ? " x " : "");
        for (j = cx->simplex_start[s]; j < cx->simplex_start[s + 1]; j++)
            scm__append(out, cap, &len, "%s%s", j > cx->simplex_start[s] ? "," : "",
                        cx->symbol_names[cx->simplex_symbols[j]]);
        scm__append(out, cap, &len, "}");
    }
}

void scm__corner_name(const scm_space *sp, size_t zone, size_t corner, char *out, size_t cap)
{
    size_t i = sp->n_factors, vertex = 0;
    while (i-- > 0) { /* the last factor fastest, as zone data lists corners */
        const scm_complex *cx = sp->factors[i];
        size_t s = (zone / sp->zone_stride[i]) % cx->n_simplices;
        size_t size = cx->simplex_start[s + 1] - cx->simplex_start[s];
        vertex += cx->simplex_symbols[cx->simplex_start[s] + corner % size] *
                  sp->vertex_stride[i];
        corner /= size;
    }
    scm__vertex_name(sp, vertex, out, cap);
}
