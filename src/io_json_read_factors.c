/* io_json_read_factors.c: the "factors" section: each factor's complex
 * and its starting state. */
#include <string.h>

#include "internal.h" /* SCM__NONE */
#include "io_json_read.h"

/* ---- factors ----------------------------------------------------------- */

static scm_status build_complex(loader *ld, json_t *obj, scm_complex **out)
{
    const char *symbols[4096];
    size_t n_sym, n_simp, i, total = 0;
    json_t *simplices;
    size_t *sizes = NULL;
    const char **members = NULL;
    scm_complex_def def = scm_complex_default_def();
    scm_status st;
    MEMBER(ld, obj, "symbols", get_names(ld, v_, symbols, 4096, &n_sym));
    simplices = json_object_get(obj, "simplices");
    MEMBER(ld, obj, "simplices", get_array(ld, v_, &n_simp));
    for (i = 0; i < n_simp; i++)
        total += json_is_array(json_array_get(simplices, i))
                     ? json_array_size(json_array_get(simplices, i)) : 0;
    sizes = scm__calloc(&ld->file->alloc, n_simp, sizeof *sizes);
    members = scm__calloc(&ld->file->alloc, total, sizeof *members);
    if (sizes == NULL || members == NULL) {
        st = scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
        goto done;
    }
    total = 0;
    for (i = 0; i < n_simp; i++) {
        size_t old = enter_key(ld, "simplices"), old2 = enter_index(ld, i);
        st = get_names(ld, json_array_get(simplices, i), members + total, SCM_MAX_SIMPLEX_SIZE,
                       &sizes[i]);
        leave(ld, old2);
        leave(ld, old);
        if (st != SCM_OK)
            goto done;
        total += sizes[i];
    }
    def.allocator = &ld->file->alloc;
    st = scm_complex_create_named(&def, n_sym, symbols, n_simp, sizes, members, out, ld->err);
    if (st != SCM_OK)
        st = passed_on(ld, st);
done:
    scm__free(&ld->file->alloc, sizes);
    scm__free(&ld->file->alloc, members);
    return st;
}

static scm_status factor_state(loader *ld, size_t f, json_t *state)
{
    scm_scene *sc = ld->file->scene;
    const scm_complex *c = scm_scene_factor_complex(sc, f);
    size_t n = scm_complex_symbol_count(c), sym;
    double *dense = scm__calloc(&ld->file->alloc, n, sizeof(double));
    const char *key;
    json_t *v;
    scm_status st = SCM_OK;
    if (dense == NULL)
        return scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    if (!json_is_object(state))
        st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected an object of symbol weights");
    json_object_foreach(state, key, v) {
        size_t old;
        if (st != SCM_OK)
            break;
        old = enter_key(ld, key);
        if (scm_complex_symbol_index(c, key, &sym, NULL) != SCM_OK)
            st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no symbol '%s' in this factor", key);
        else
            st = get_number(ld, v, &dense[sym]);
        leave(ld, old);
    }
    if (st == SCM_OK) {
        st = scm_scene_set_factor_weights(sc, f, dense, n, ld->err);
        if (st != SCM_OK)
            st = passed_on(ld, st);
    }
    scm__free(&ld->file->alloc, dense);
    return st;
}

scm_status load_factor(loader *ld, json_t *obj)
{
    static const char *const allowed[] = {"name", "symbols", "simplices", "state", NULL};
    static const char *const required[] = {"name", "symbols", "simplices", NULL};
    const char *name;
    scm_complex *c = NULL;
    size_t f;
    scm_status st = check_object(ld, obj, allowed, required);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, obj, "name", get_string(ld, v_, &name));
    st = build_complex(ld, obj, &c);
    if (st != SCM_OK)
        return st;
    st = scm_scene_add_factor(ld->file->scene, name, c, &f, ld->err);
    scm_complex_destroy(c);
    if (st != SCM_OK)
        return passed_on(ld, st);
    if (json_object_get(obj, "state") != NULL) {
        MEMBER(ld, obj, "state", factor_state(ld, f, v_));
    } else { /* the first symbol of the first simplex, as written */
        const scm_complex *fc = scm_scene_factor_complex(ld->file->scene, f);
        json_t *first = json_array_get(json_array_get(json_object_get(obj, "simplices"), 0), 0);
        size_t n = scm_complex_symbol_count(fc), sym;
        double *dense = scm__calloc(&ld->file->alloc, n, sizeof(double));
        if (dense == NULL)
            return scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
        if (scm_complex_symbol_index(fc, json_string_value(first), &sym, NULL) == SCM_OK) {
            dense[sym] = 1.0;
            st = scm_scene_set_factor_weights(ld->file->scene, f, dense, n, ld->err);
        }
        scm__free(&ld->file->alloc, dense);
        if (st != SCM_OK)
            return passed_on(ld, st);
    }
    return SCM_OK;
}
