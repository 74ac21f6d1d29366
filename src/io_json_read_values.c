/* io_json_read_values.c: the typed readers every section uses: objects
 * checked against their fields, arrays, numbers, indices, strings and names,
 * and names looked up in the scene. */
#include <math.h>
#include <string.h>

#include "internal.h" /* SCM__NONE */
#include "io_json_read.h"

/* Where name is among the first n names (NULL entries are unnamed), or
 * SCM__NONE: clips and behaviours by name. */
size_t find_name(const char *const *names, size_t n, const char *name)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (names[i] != NULL && strcmp(names[i], name) == 0)
            return i;
    return SCM__NONE;
}

/* ---- typed reading ----------------------------------------------------- */

/* Checks that obj is an object with no field outside `allowed` (a
 * NULL-terminated list) and all of `required`. */
scm_status check_object(loader *ld, json_t *obj, const char *const *allowed,
                        const char *const *required)
{
    const char *key;
    json_t *v;
    size_t i;
    if (!json_is_object(obj))
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected an object");
    json_object_foreach(obj, key, v) {
        for (i = 0; allowed[i] && strcmp(allowed[i], key) != 0; i++)
            ;
        if (allowed[i] == NULL) {
            size_t old = enter_key(ld, key);
            scm_status st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "unknown field '%s'", key);
            leave(ld, old);
            return st;
        }
    }
    for (i = 0; required && required[i]; i++)
        if (json_object_get(obj, required[i]) == NULL)
            return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "missing field '%s'", required[i]);
    return SCM_OK;
}

scm_status get_array(loader *ld, json_t *v, size_t *n)
{
    *n = 0;
    if (!json_is_array(v))
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected an array");
    *n = json_array_size(v);
    if (*n > ld->def.max_items)
        return fail_at(ld, SCM_ERR_LIMIT, "%zu entries, more than the limit %zu", *n,
                       ld->def.max_items);
    return SCM_OK;
}

scm_status get_number(loader *ld, json_t *v, double *out)
{
    *out = 0.0;
    if (!json_is_number(v))
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected a number");
    *out = json_number_value(v);
    if (!isfinite(*out))
        return fail_at(ld, SCM_ERR_NOT_FINITE, "the number is not finite");
    return SCM_OK;
}

scm_status get_index(loader *ld, json_t *v, size_t *out)
{
    double d;
    scm_status st = get_number(ld, v, &d);
    *out = 0;
    if (st != SCM_OK)
        return st;
    if (d < 0 || d != floor(d) || d > 1e15)
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected a whole number >= 0, got %g",
                       d);
    *out = (size_t)d;
    return SCM_OK;
}

scm_status get_string(loader *ld, json_t *v, const char **out)
{
    *out = "";
    if (!json_is_string(v))
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected a string");
    *out = json_string_value(v);
    return SCM_OK;
}

/* n numbers from array v into out (exactly n). */
scm_status get_numbers(loader *ld, json_t *v, double *out, size_t n)
{
    size_t got, i;
    scm_status st = get_array(ld, v, &got);
    if (st != SCM_OK)
        return st;
    if (got != n)
        return fail_at(ld, SCM_ERR_SIZE, "expected %zu numbers, got %zu", n, got);
    for (i = 0; i < n; i++) {
        size_t old = enter_index(ld, i);
        st = get_number(ld, json_array_get(v, i), &out[i]);
        leave(ld, old);
        if (st != SCM_OK)
            return st;
    }
    return SCM_OK;
}

/* Strings of array v as a name list (pointers into the document). */
scm_status get_names(loader *ld, json_t *v, const char **out, size_t cap, size_t *n)
{
    size_t i;
    scm_status st = get_array(ld, v, n);
    if (st != SCM_OK)
        return st;
    if (*n > cap)
        return fail_at(ld, SCM_ERR_LIMIT, "%zu names, at most %zu here", *n, cap);
    for (i = 0; i < *n; i++) {
        size_t old = enter_index(ld, i);
        st = get_string(ld, json_array_get(v, i), &out[i]);
        leave(ld, old);
        if (st != SCM_OK)
            return st;
    }
    return SCM_OK;
}

/* ---- tug points, clips, behaviours ------------------------------------- */

/* The index of the scene's model, factor or tug point named by obj[key]. */
scm_status find_in_scene(loader *ld, json_t *obj, const char *key, const char *what,
                         scene_index_fn index_of, size_t *index)
{
    const char *name;
    scm_status st;
    MEMBER(ld, obj, key, get_string(ld, v_, &name));
    if (index_of(ld->file->scene, name, index, NULL) == SCM_OK)
        return SCM_OK;
    {
        size_t old = enter_key(ld, key);
        st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no %s named '%s'", what, name);
        leave(ld, old);
    }
    return st;
}

scm_status find_model(loader *ld, json_t *obj, const char *key, size_t *model)
{
    return find_in_scene(ld, obj, key, "model", scm_scene_model_index, model);
}

scm_status find_factor(loader *ld, json_t *obj, const char *key, size_t *factor)
{
    return find_in_scene(ld, obj, key, "factor", scm_scene_factor_index, factor);
}
