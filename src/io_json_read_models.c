/* io_json_read_models.c: the "models" section: spaces, discrete and
 * hysteresis models, vertices, actual configurations and attachments. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "internal.h" /* SCM__NONE */
#include "io_json_read.h"

/* ---- models ------------------------------------------------------------ */

static scm_status zone_of(loader *ld, const scm_space *sp, json_t *v, size_t *zone)
{
    size_t simplices[SCM_MAX_FACTORS], n, i;
    scm_status st = get_array(ld, v, &n);
    if (st != SCM_OK)
        return st;
    if (n != scm_space_factor_count(sp))
        return fail_at(ld, SCM_ERR_SIZE, "expected %zu simplex indices (one per factor), "
                       "got %zu", scm_space_factor_count(sp), n);
    for (i = 0; i < n; i++) {
        size_t old = enter_index(ld, i);
        st = get_index(ld, json_array_get(v, i), &simplices[i]);
        leave(ld, old);
        if (st != SCM_OK)
            return st;
    }
    st = scm_space_zone_index(sp, simplices, n, zone, ld->err);
    return st == SCM_OK ? SCM_OK : passed_on(ld, st);
}

static scm_status load_discrete(loader *ld, scm_model *m, json_t *obj)
{
    static const char *const allowed[] = {"count", "default", "zones", NULL};
    static const char *const zone_allowed[] = {"zone", "values", NULL};
    size_t D = scm_model_discrete_count(m), n, i, j, *seen;
    double values[1024];
    int32_t iv[1024];
    json_t *zones = json_object_get(obj, "zones");
    scm_status st = check_object(ld, obj, allowed, NULL);
    if (st != SCM_OK)
        return st;
    if (json_object_get(obj, "default")) {
        MEMBER(ld, obj, "default", get_numbers(ld, v_, values, D));
        for (j = 0; j < D; j++)
            iv[j] = (int32_t)values[j];
        st = scm_model_set_discrete_default(m, iv, D, ld->err);
        if (st != SCM_OK)
            return passed_on(ld, st);
    }
    if (zones == NULL)
        return SCM_OK;
    MEMBER(ld, obj, "zones", get_array(ld, v_, &n));
    /* The zones given so far: a second entry for one would silently
     * replace the first. */
    seen = scm__calloc(&ld->file->alloc, n ? n : 1, sizeof *seen);
    if (seen == NULL)
        return fail_at(ld, SCM_ERR_NO_MEMORY, "out of memory");
    for (i = 0; i < n && st == SCM_OK; i++) {
        size_t old = enter_key(ld, "zones"), old2 = enter_index(ld, i), zone, k;
        json_t *z = json_array_get(zones, i);
        st = check_object(ld, z, zone_allowed, zone_allowed);
        if (st == SCM_OK) {
            size_t o = enter_key(ld, "zone");
            st = zone_of(ld, scm_model_space(m), json_object_get(z, "zone"), &zone);
            for (k = 0; k < i && st == SCM_OK; k++)
                if (seen[k] == zone)
                    st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "zone %zu is given twice "
                                 "(also by zones[%zu])", zone, k);
            seen[i] = zone;
            leave(ld, o);
        }
        if (st == SCM_OK) {
            size_t o = enter_key(ld, "values");
            st = get_numbers(ld, json_object_get(z, "values"), values, D);
            leave(ld, o);
        }
        for (j = 0; j < D && st == SCM_OK; j++)
            iv[j] = (int32_t)values[j];
        if (st == SCM_OK && (st = scm_model_set_zone_discrete(m, zone, iv, D, ld->err)))
            st = passed_on(ld, st);
        leave(ld, old2);
        leave(ld, old);
    }
    scm__free(&ld->file->alloc, seen);
    return st;
}

/* Entry i of a model's "hysteresis" (loaded, so well formed) must not
 * repeat an earlier one's parameter and zone: the later would silently
 * win. The error names both entries' paths. */
static scm_status hysteresis_once(loader *ld, const scm_model *m, json_t *entries, size_t i)
{
    json_t *e = json_array_get(entries, i);
    const char *param = json_string_value(json_object_get(e, "parameter"));
    size_t j, zone, other;
    zone_of(ld, scm_model_space(m), json_object_get(e, "zone"), &zone);
    for (j = 0; j < i; j++) {
        json_t *f = json_array_get(entries, j);
        zone_of(ld, scm_model_space(m), json_object_get(f, "zone"), &other);
        if (strcmp(param, json_string_value(json_object_get(f, "parameter"))) == 0 &&
            zone == other) {
            char first[sizeof ld->path];
            const char *bracket = strrchr(ld->path, '[');
            snprintf(first, sizeof first, "%.*s[%zu]",
                     (int)(bracket ? bracket - ld->path : 0), ld->path, j);
            return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "parameter '%s' in this zone has "
                           "data already at %s (give each zone's data once)", param, first);
        }
    }
    return SCM_OK;
}

/* Vertex v's place in the keyed forms: "o,u" (its symbols, one per factor,
 * as the object form's keys are written). */
static void vertex_key(const scm_space *sp, size_t v, char *out, size_t cap)
{
    size_t sym[SCM_MAX_FACTORS], k = scm_space_factor_count(sp), i, len = 0;
    scm_space_vertex_symbols(sp, v, sym, k, NULL);
    out[0] = '\0';
    for (i = 0; i < k; i++)
        scm__append(out, cap, &len, "%s%s", i ? "," : "",
                    scm_complex_symbol_name(scm_space_factor(sp, i), sym[i]));
}

/* Vertex of the keyed forms: "o,u" or {"S1": "o", "S2": "u"}. */
static scm_status keyed_vertex(loader *ld, const scm_space *sp, json_t *at, const char *text,
                               size_t *v)
{
    size_t k = scm_space_factor_count(sp), i;
    const char *names[SCM_MAX_FACTORS];
    char buf[SCM_MAX_FACTORS * (SCM_NAME_MAX + 1)];
    if (text != NULL) { /* "o,u" */
        char *p = buf;
        snprintf(buf, sizeof buf, "%s", text);
        for (i = 0; i < k; i++) {
            names[i] = p;
            p = strchr(p, ',');
            if (p == NULL && i + 1 < k)
                return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "'%s' names %zu symbols, the "
                               "space has %zu factors (write them as \"a,b\")", text, i + 1, k);
            if (p != NULL)
                *p++ = '\0';
        }
        if (p != NULL)
            return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "'%s' names more symbols than the "
                           "space's %zu factors", text, k);
    } else { /* {"S1": "o", "S2": "u"} */
        if (!json_is_object(at) || json_object_size(at) != k)
            return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected an object of %zu "
                           "factor: symbol pairs", k);
        for (i = 0; i < k; i++) {
            json_t *sym = json_object_get(at, scm_space_factor_name(sp, i));
            if (!json_is_string(sym))
                return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "no symbol given for factor "
                               "'%s'", scm_space_factor_name(sp, i));
            names[i] = json_string_value(sym);
        }
    }
    {
        scm_status st = scm_space_vertex_index_named(sp, names, k, v, ld->err);
        return st == SCM_OK ? SCM_OK : passed_on(ld, st);
    }
}

/* "relative": {"o,u": 0, "p,u": 10, ...}: one value per corner of the zone,
 * keyed by its symbols (as vertices are), into corner order. */
static scm_status relative_by_corner(loader *ld, const scm_space *sp, size_t zone,
                                     json_t *keyed, double *values)
{
    size_t corners = scm_space_zone_corner_count(sp, zone), c, v, given = 0;
    size_t vertex[4096];
    const char *key;
    json_t *value;
    scm_status st = SCM_OK;
    if (corners > 4096)
        return fail_at(ld, SCM_ERR_LIMIT, "a zone of %zu corners: give a list", corners);
    scm_space_zone_corners(sp, zone, vertex, corners, NULL);
    for (c = 0; c < corners; c++)
        values[c] = NAN; /* not given yet */
    json_object_foreach(keyed, key, value) {
        size_t o = enter_key(ld, key);
        st = keyed_vertex(ld, sp, NULL, key, &v);
        for (c = 0; st == SCM_OK && c < corners && vertex[c] != v; c++)
            ;
        if (st == SCM_OK && c == corners)
            st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "'%s' is not a corner of this zone",
                         key);
        if (st == SCM_OK)
            st = get_number(ld, value, &values[c]);
        leave(ld, o);
        if (st != SCM_OK)
            return st;
        given++;
    }
    for (c = 0; c < corners; c++)
        if (isnan(values[c])) {
            char name[256];
            vertex_key(sp, vertex[c], name, sizeof name);
            return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "corner '%s' has no value (%zu of "
                           "%zu given)", name, given, corners);
        }
    return SCM_OK;
}

static scm_status load_hysteresis(loader *ld, scm_model *m, json_t *obj)
{
    static const char *const allowed[] = {"parameter", "zone", "relative", "differences",
                                          NULL};
    static const char *const required[] = {"parameter", "zone", NULL};
    const char *pname;
    size_t param, zone, corners, i;
    double *values;
    scm_status st = check_object(ld, obj, allowed, required);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, obj, "parameter", get_string(ld, v_, &pname));
    if (scm_model_param_index(m, pname, &param, NULL) != SCM_OK) {
        size_t old = enter_key(ld, "parameter");
        st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no parameter named '%s'", pname);
        leave(ld, old);
        return st;
    }
    MEMBER(ld, obj, "zone", zone_of(ld, scm_model_space(m), v_, &zone));
    corners = scm_space_zone_corner_count(scm_model_space(m), zone);
    values = scm__calloc(&ld->file->alloc, corners * corners, sizeof(double));
    if (values == NULL)
        return scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    if (json_object_get(obj, "relative")) {
        size_t old = enter_key(ld, "relative");
        if (json_is_object(json_object_get(obj, "relative")))
            st = relative_by_corner(ld, scm_model_space(m), zone,
                                    json_object_get(obj, "relative"), values);
        else
            st = get_numbers(ld, json_object_get(obj, "relative"), values, corners);
        leave(ld, old);
        if (st == SCM_OK &&
            (st = scm_model_set_zone_relative(m, param, zone, values, corners, ld->err)))
            st = passed_on(ld, st);
    } else if (json_object_get(obj, "differences")) {
        json_t *rows = json_object_get(obj, "differences");
        size_t old = enter_key(ld, "differences"), n;
        st = get_array(ld, rows, &n);
        if (st == SCM_OK && n != corners)
            st = fail_at(ld, SCM_ERR_SIZE, "expected %zu rows (one per corner), got %zu",
                         corners, n);
        for (i = 0; i < corners && st == SCM_OK; i++) {
            size_t o = enter_index(ld, i);
            st = get_numbers(ld, json_array_get(rows, i), values + i * corners, corners);
            leave(ld, o);
        }
        if (st == SCM_OK && (st = scm_model_set_zone_differences(m, param, zone, values,
                                                                 corners * corners, ld->err)))
            st = passed_on(ld, st);
        leave(ld, old);
    } else {
        st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "needs 'relative' or 'differences'");
    }
    scm__free(&ld->file->alloc, values);
    return st;
}

/* "vertices": a row-major list of configurations; or a list of {"at":
 * {factor: symbol}, "values": [...]}; or an object {"o,u": [...]}. In the
 * keyed forms every vertex is given once, in any order. */
static scm_status load_vertices(loader *ld, const scm_space *sp, json_t *vertices, size_t P,
                                double *configs)
{
    size_t V = scm_space_vertex_count(sp), n, i, v, *given;
    const char *key;
    json_t *value;
    int keyed = json_is_object(vertices) ||
                (json_is_array(vertices) && json_is_object(json_array_get(vertices, 0)));
    scm_status st = SCM_OK;
    if (!keyed) {
        st = get_array(ld, vertices, &n);
        if (st == SCM_OK && n != V)
            st = fail_at(ld, SCM_ERR_SIZE, "expected %zu vertex configurations (one per "
                         "vertex of the space), got %zu", V, n);
        for (i = 0; i < V && st == SCM_OK; i++) {
            size_t o = enter_index(ld, i);
            st = get_numbers(ld, json_array_get(vertices, i), configs + i * P, P);
            leave(ld, o);
        }
        return st;
    }
    given = scm__calloc(&ld->file->alloc, V, sizeof(size_t)); /* 1 + where it was given */
    if (given == NULL)
        return scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    if (json_is_object(vertices)) {
        i = 0;
        json_object_foreach(vertices, key, value) {
            size_t o = enter_key(ld, key);
            st = keyed_vertex(ld, sp, NULL, key, &v);
            if (st == SCM_OK && given[v])
                st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "vertex '%s' is given twice", key);
            if (st == SCM_OK)
                st = get_numbers(ld, value, configs + v * P, P);
            if (st == SCM_OK)
                given[v] = ++i;
            leave(ld, o);
            if (st != SCM_OK)
                break;
        }
    } else {
        static const char *const allowed[] = {"at", "values", NULL};
        st = get_array(ld, vertices, &n);
        for (i = 0; i < n && st == SCM_OK; i++) {
            json_t *e = json_array_get(vertices, i);
            size_t o = enter_index(ld, i), o2;
            st = check_object(ld, e, allowed, allowed);
            if (st == SCM_OK) {
                o2 = enter_key(ld, "at");
                st = keyed_vertex(ld, sp, json_object_get(e, "at"), NULL, &v);
                leave(ld, o2);
            }
            if (st == SCM_OK && given[v]) {
                char name[256];
                vertex_key(sp, v, name, sizeof name);
                st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "vertex '%s' is given twice, "
                             "also at [%zu]", name, given[v] - 1);
            }
            if (st == SCM_OK) {
                o2 = enter_key(ld, "values");
                st = get_numbers(ld, json_object_get(e, "values"), configs + v * P, P);
                leave(ld, o2);
            }
            if (st == SCM_OK)
                given[v] = i + 1;
            leave(ld, o);
        }
    }
    for (v = 0; v < V && st == SCM_OK; v++)
        if (!given[v]) {
            char name[256];
            vertex_key(sp, v, name, sizeof name);
            st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "vertex '%s' has no configuration "
                         "(every vertex of the space needs one)", name);
        }
    scm__free(&ld->file->alloc, given);
    return st;
}

/* "actual": {"PARAM": value} for hysteretic parameters: the values their
 * history accumulated, as scm_file_write saves them. */
static scm_status load_actual(loader *ld, size_t model, json_t *actual)
{
    scm_scene *sc = ld->file->scene;
    const scm_model *m = scm_instance_model(scm_scene_model_instance(sc, model));
    const char *key;
    json_t *v;
    scm_status st = SCM_OK;
    if (!json_is_object(actual))
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected an object of parameter "
                       "values");
    json_object_foreach(actual, key, v) {
        size_t old = enter_key(ld, key), param;
        double value = 0;
        if (scm_model_param_index(m, key, &param, NULL) != SCM_OK)
            st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no parameter '%s' in this model", key);
        else if (scm_model_param_mode(m, param) == SCM_PARAM_CONSERVATIVE)
            st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "parameter '%s' is conservative: its "
                         "value is a function of state, not saved", key);
        else if ((st = get_number(ld, v, &value)) == SCM_OK &&
                 (st = scm_scene_set_model_actual(sc, model, param, value, ld->err)) != SCM_OK)
            st = passed_on(ld, st);
        leave(ld, old);
        if (st != SCM_OK)
            return st;
    }
    return SCM_OK;
}

/* A true or false member, when present. */
static scm_status get_flag(loader *ld, json_t *obj, const char *key, int *out)
{
    json_t *v = json_object_get(obj, key);
    scm_status st = SCM_OK;
    if (v == NULL)
        return SCM_OK;
    if (json_is_boolean(v)) {
        *out = json_is_true(v);
    } else {
        size_t old = enter_key(ld, key);
        st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected true or false");
        leave(ld, old);
    }
    return st;
}

/* A name the parent model's graphic must know: a frame or a tug point. */
static scm_status graphic_name(loader *ld, json_t *obj, const char *key, const scm_graphic *g,
                               const char *parent, size_t *index)
{
    const char *name;
    scm_status st;
    size_t old;
    MEMBER(ld, obj, key, get_string(ld, v_, &name));
    st = g == NULL ? SCM_ERR_UNKNOWN_NAME
         : strcmp(key, "frame") == 0 ? scm_graphic_frame_index(g, name, index, NULL)
                                     : scm_graphic_tug_point_index(g, name, index, NULL);
    if (st == SCM_OK)
        return SCM_OK;
    old = enter_key(ld, key);
    st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "model '%s''s graphic has no %s named '%s'", parent,
                 strcmp(key, "frame") == 0 ? "frame" : "tug point", name);
    leave(ld, old);
    return st;
}

/* "attach": {"parent": "head", "frame": "skull" | "point": "nose",
 * "parent_follows": true}. */
static scm_status load_attach(loader *ld, size_t model, json_t *obj)
{
    static const char *const allowed[] = {"parent", "frame", "point", "parent_follows", NULL};
    static const char *const required[] = {"parent", NULL};
    scm_scene *sc = ld->file->scene;
    scm_attach_def d = scm_attach_default_def();
    const scm_graphic *g;
    size_t parent;
    scm_status st = check_object(ld, obj, allowed, required);
    if (st == SCM_OK)
        st = find_model(ld, obj, "parent", &parent);
    if (st != SCM_OK)
        return st;
    g = scm_scene_model_graphic(sc, parent);
    if (json_object_get(obj, "frame") && json_object_get(obj, "point"))
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "give a frame or a point to ride on, not "
                       "both");
    if (json_object_get(obj, "frame"))
        st = graphic_name(ld, obj, "frame", g, scm_scene_model_name(sc, parent), &d.frame);
    if (st == SCM_OK && json_object_get(obj, "point"))
        st = graphic_name(ld, obj, "point", g, scm_scene_model_name(sc, parent),
                          &d.tug_point);
    if (st == SCM_OK)
        st = get_flag(ld, obj, "parent_follows", &d.parent_follows);
    if (st == SCM_OK && (st = scm_scene_attach(sc, model, parent, &d, ld->err)) != SCM_OK)
        st = passed_on(ld, st);
    return st;
}

/* A model's factors by name, as their complexes. */
static scm_status model_complexes(loader *ld, const char *const *factor_names, size_t k,
                                  scm_complex **complexes)
{
    scm_scene *sc = ld->file->scene;
    size_t i;
    scm_status st;
    for (i = 0; i < k; i++) {
        size_t f;
        if (scm_scene_factor_index(sc, factor_names[i], &f, NULL) != SCM_OK) {
            size_t old = enter_key(ld, "factors"), old2 = enter_index(ld, i);
            st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no factor named '%s'", factor_names[i]);
            leave(ld, old2);
            leave(ld, old);
            return st;
        }
        complexes[i] = scm_scene_factor_complex(sc, f);
    }
    return SCM_OK;
}

/* The P parameters' names into the array names. */
static scm_status parameter_names(loader *ld, json_t *params, size_t P, json_t *names)
{
    size_t i;
    scm_status st = SCM_OK;
    for (i = 0; i < P; i++) { /* "x" or {"name": "x", "mode": ...} */
        json_t *p = json_array_get(params, i);
        size_t old = enter_key(ld, "parameters"), old2 = enter_index(ld, i);
        if (json_is_object(p)) {
            static const char *const pa[] = {"name", "mode", NULL};
            st = check_object(ld, p, pa, pa);
            if (st == SCM_OK && !json_is_string(json_object_get(p, "name")))
                st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected a string name");
            if (st == SCM_OK)
                json_array_append(names, json_object_get(p, "name"));
        } else if (json_is_string(p)) {
            json_array_append(names, p);
        } else {
            st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected a name or {name, mode}");
        }
        leave(ld, old2);
        leave(ld, old);
        if (st != SCM_OK)
            return st;
    }
    return SCM_OK;
}

/* "discrete": {"count": n}'s count into the def, when present. */
static scm_status discrete_count(loader *ld, json_t *obj, scm_model_def *mdef)
{
    json_t *c = json_object_get(json_object_get(obj, "discrete"), "count");
    size_t old = enter_key(ld, "discrete"), old2 = enter_key(ld, "count");
    scm_status st;
    if (c == NULL)
        st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "missing field 'count'");
    else
        st = get_index(ld, c, &mdef->discrete_count);
    if (st == SCM_OK && mdef->discrete_count > 1024)
        st = fail_at(ld, SCM_ERR_LIMIT, "more than 1024 values");
    leave(ld, old2);
    leave(ld, old);
    return st;
}

/* The model on sp with the parameters named in names. */
static scm_status create_model(loader *ld, const scm_model_def *mdef, scm_space *sp,
                               size_t P, json_t *names, scm_model **m)
{
    const char **pnames = scm__calloc(&ld->file->alloc, P ? P : 1, sizeof *pnames);
    size_t i;
    scm_status st;
    for (i = 0; pnames && i < P; i++)
        pnames[i] = json_string_value(json_array_get(names, i));
    st = pnames ? scm_model_create(mdef, sp, P, pnames, m, ld->err)
                : scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    scm__free(&ld->file->alloc, pnames);
    if (st != SCM_OK) {
        size_t old = enter_key(ld, "parameters");
        st = passed_on(ld, st);
        leave(ld, old);
    }
    return st;
}

/* The modes of parameters given as {"name", "mode"}. */
static scm_status parameter_modes(loader *ld, json_t *params, size_t P, scm_model *m)
{
    static const char *const modes[] = {"conservative", "semi-conservative",
                                        "non-conservative", NULL};
    size_t i;
    scm_status st = SCM_OK;
    for (i = 0; i < P && st == SCM_OK; i++) { /* modes */
        json_t *p = json_array_get(params, i);
        if (json_is_object(p)) {
            int mode;
            size_t old = enter_key(ld, "parameters"), old2 = enter_index(ld, i);
            size_t old3 = enter_key(ld, "mode");
            st = get_enum(ld, json_object_get(p, "mode"), modes, &mode);
            if (st == SCM_OK)
                scm_model_set_param_mode(m, i, (scm_param_mode)mode, NULL);
            leave(ld, old3);
            leave(ld, old2);
            leave(ld, old);
        }
    }
    return st;
}

/* "vertices": every vertex's P parameter values, set on the model. */
static scm_status model_vertices(loader *ld, const scm_space *sp, json_t *vertices, size_t P,
                                 scm_model *m)
{
    size_t V = scm_space_vertex_count(sp);
    double *configs;
    scm_status st;
    size_t old = enter_key(ld, "vertices");
    configs = scm__calloc(&ld->file->alloc, V * P + 1, sizeof(double));
    if (configs == NULL)
        st = scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    else
        st = load_vertices(ld, sp, vertices, P, configs);
    leave(ld, old);
    if (st == SCM_OK && (st = scm_model_set_vertices(m, configs, V * P, ld->err)))
        st = passed_on(ld, st);
    scm__free(&ld->file->alloc, configs);
    return st;
}

/* "hysteresis": the list of hysteresis entries, each once. */
static scm_status model_hysteresis(loader *ld, scm_model *m, json_t *h)
{
    size_t n, i, old = enter_key(ld, "hysteresis");
    scm_status st = get_array(ld, h, &n);
    for (i = 0; i < n && st == SCM_OK; i++) {
        size_t o = enter_index(ld, i);
        st = load_hysteresis(ld, m, json_array_get(h, i));
        if (st == SCM_OK)
            st = hysteresis_once(ld, m, h, i);
        leave(ld, o);
    }
    leave(ld, old);
    return st;
}

/* What a model in the scene may have besides: placement, actual, attach. */
static scm_status model_in_scene(loader *ld, json_t *obj, size_t index)
{
    scm_status st = SCM_OK;
    if (json_object_get(obj, "placement")) {
        double pl[3];
        size_t old = enter_key(ld, "placement");
        st = get_numbers(ld, json_object_get(obj, "placement"), pl, 3);
        if (st == SCM_OK)
            scm_scene_set_placement(ld->file->scene, index, pl[0], pl[1], pl[2], NULL);
        leave(ld, old);
    }
    if (st == SCM_OK && json_object_get(obj, "actual")) {
        size_t old = enter_key(ld, "actual");
        st = load_actual(ld, index, json_object_get(obj, "actual"));
        leave(ld, old);
    }
    if (st == SCM_OK && json_object_get(obj, "attach")) {
        size_t old = enter_key(ld, "attach");
        st = load_attach(ld, index, json_object_get(obj, "attach"));
        leave(ld, old);
    }
    return st;
}

scm_status load_model(loader *ld, json_t *obj)
{
    static const char *const allowed[] = {"name",      "factors",    "parameters", "vertices",
                                          "discrete",  "hysteresis", "graphic",    "placement",
                                          "actual",    "attach",     NULL};
    static const char *const required[] = {"name", "factors", "parameters", "vertices", NULL};
    scm_scene *sc = ld->file->scene;
    const char *name, *factor_names[SCM_MAX_FACTORS];
    scm_complex *complexes[SCM_MAX_FACTORS];
    json_t *params = json_object_get(obj, "parameters"), *names = NULL;
    scm_space *sp = NULL;
    scm_model *m = NULL;
    scm_graphic *g = NULL;
    scm_model_def mdef = scm_model_default_def();
    scm_space_def sdef = scm_space_default_def();
    size_t k, P, index;
    scm_status st = check_object(ld, obj, allowed, required);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, obj, "name", get_string(ld, v_, &name));
    MEMBER(ld, obj, "factors", get_names(ld, v_, factor_names, SCM_MAX_FACTORS, &k));
    if ((st = model_complexes(ld, factor_names, k, complexes)) != SCM_OK)
        return st;
    MEMBER(ld, obj, "parameters", get_array(ld, v_, &P));
    names = json_array();
    if (names == NULL)
        return scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    if ((st = parameter_names(ld, params, P, names)) != SCM_OK)
        goto done;
    sdef.allocator = mdef.allocator = &ld->file->alloc;
    st = scm_space_create(&sdef, k, complexes, factor_names, &sp, ld->err);
    if (st != SCM_OK) {
        st = passed_on(ld, st);
        goto done;
    }
    if (json_object_get(obj, "discrete"))
        st = discrete_count(ld, obj, &mdef);
    if (st == SCM_OK)
        st = create_model(ld, &mdef, sp, P, names, &m);
    if (st == SCM_OK)
        st = parameter_modes(ld, params, P, m);
    if (st == SCM_OK)
        st = model_vertices(ld, sp, json_object_get(obj, "vertices"), P, m);
    if (st == SCM_OK && json_object_get(obj, "discrete")) {
        size_t old = enter_key(ld, "discrete");
        st = load_discrete(ld, m, json_object_get(obj, "discrete"));
        leave(ld, old);
    }
    if (st == SCM_OK && json_object_get(obj, "hysteresis"))
        st = model_hysteresis(ld, m, json_object_get(obj, "hysteresis"));
    if (st == SCM_OK && json_object_get(obj, "graphic")) {
        size_t old = enter_key(ld, "graphic");
        st = load_graphic(ld, json_object_get(obj, "graphic"), names, &g);
        leave(ld, old);
    }
    if (st == SCM_OK) {
        st = scm_scene_add_model(sc, name, m, factor_names, k, g, &index, ld->err);
        if (st != SCM_OK)
            st = passed_on(ld, st);
    }
    if (st == SCM_OK)
        st = model_in_scene(ld, obj, index);
done:
    scm_graphic_destroy(g);
    scm_model_destroy(m);
    scm_space_destroy(sp);
    json_decref(names);
    return st;
}
