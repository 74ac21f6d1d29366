/* io_json_read.c: loading scene files: strict JSON (jansson) into scenes.
 * Errors name the JSON path and its line and column (io_json_locate.c). */
#include <math.h>
#include <stdint.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#if !defined(S_ISREG) && defined(S_IFMT) && defined(S_IFREG) /* Windows */
#define S_ISREG(m) (((m) & S_IFMT) == S_IFREG)
#endif

#include "complex.h" /* SCM__NONE */
#include "graphic.h"
#include "io_json.h"
#include "scene.h" /* scm__scene_set_file_owned */
#include "scm_behavior.h"

/* Short local names for the error-location functions every reader calls. */
#define fail_at scm__json_fail
#define passed_on scm__json_passed_on
#define enter_key scm__json_enter_key
#define enter_index scm__json_enter_index
#define leave scm__json_leave

/* Where name is among the first n names (NULL entries are unnamed), or
 * SCM__NONE: clips and behaviours by name. */
static size_t find_name(const char *const *names, size_t n, const char *name)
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
static scm_status check_object(loader *ld, json_t *obj, const char *const *allowed,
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

static scm_status get_array(loader *ld, json_t *v, size_t *n)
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

static scm_status get_number(loader *ld, json_t *v, double *out)
{
    *out = 0.0;
    if (!json_is_number(v))
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected a number");
    *out = json_number_value(v);
    if (!isfinite(*out))
        return fail_at(ld, SCM_ERR_NOT_FINITE, "the number is not finite");
    return SCM_OK;
}

static scm_status get_index(loader *ld, json_t *v, size_t *out)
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

static scm_status get_string(loader *ld, json_t *v, const char **out)
{
    *out = "";
    if (!json_is_string(v))
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected a string");
    *out = json_string_value(v);
    return SCM_OK;
}

/* Member `key` of obj (which must exist) through a reader, with the path. */
#define MEMBER(ld, obj, key, call)                                            \
    do {                                                                      \
        size_t old_ = enter_key((ld), (key));                                 \
        json_t *v_ = json_object_get((obj), (key));                           \
        scm_status st_ = (call);                                              \
        leave((ld), old_);                                                    \
        if (st_ != SCM_OK)                                                    \
            return st_;                                                       \
    } while (0)

/* n numbers from array v into out (exactly n). */
static scm_status get_numbers(loader *ld, json_t *v, double *out, size_t n)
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
static scm_status get_names(loader *ld, json_t *v, const char **out, size_t cap, size_t *n)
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

static scm_status load_factor(loader *ld, json_t *obj)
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

/* ---- graphics ---------------------------------------------------------- */

typedef struct gbuild {
    scm_graphic *g;
    scm__named *params; /* the parameter names sorted, for bindings */
    size_t n_params;
    const char *frame_names[1024];
    size_t frame_index[1024], n_frames;
} gbuild;

static scm_status get_binding(loader *ld, const gbuild *gb, json_t *v, scm_binding *b)
{
    if (json_is_number(v)) {
        double d;
        scm_status st = get_number(ld, v, &d);
        *b = scm_const(d);
        return st;
    }
    if (json_is_string(v)) {
        const scm__named *p = scm__names_find(gb->params, gb->n_params, json_string_value(v));
        if (p == NULL)
            return fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no parameter named '%s'",
                           json_string_value(v));
        *b = scm_param(p->index);
        return SCM_OK;
    }
    return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected a number or a parameter name");
}

static scm_status get_bindings(loader *ld, const gbuild *gb, json_t *v, scm_binding *out,
                               size_t n)
{
    size_t got, i;
    scm_status st = get_array(ld, v, &got);
    if (st != SCM_OK)
        return st;
    if (got != n)
        return fail_at(ld, SCM_ERR_SIZE, "expected %zu values, got %zu", n, got);
    for (i = 0; i < n; i++) {
        size_t old = enter_index(ld, i);
        st = get_binding(ld, gb, json_array_get(v, i), &out[i]);
        leave(ld, old);
        if (st != SCM_OK)
            return st;
    }
    return SCM_OK;
}

static scm_status get_frame(loader *ld, const gbuild *gb, json_t *v, size_t *frame)
{
    const char *name;
    size_t i;
    scm_status st = get_string(ld, v, &name);
    if (st != SCM_OK)
        return st;
    if (strcmp(name, "root") == 0) {
        *frame = 0;
        return SCM_OK;
    }
    for (i = 0; i < gb->n_frames; i++)
        if (strcmp(gb->frame_names[i], name) == 0) {
            *frame = gb->frame_index[i];
            return SCM_OK;
        }
    return fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no frame named '%s' (frames come before the "
                   "frames and paths that use them)", name);
}

static scm_status get_enum(loader *ld, json_t *v, const char *const *names, int *out)
{
    const char *s;
    int i;
    scm_status st = get_string(ld, v, &s);
    *out = 0;
    if (st != SCM_OK)
        return st;
    for (i = 0; names[i]; i++)
        if (strcmp(names[i], s) == 0) {
            *out = i;
            return SCM_OK;
        }
    return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "unknown value '%s'", s);
}

static scm_status load_frame(loader *ld, gbuild *gb, json_t *obj)
{
    static const char *const allowed[] = {"name", "parent", "kind", "params", NULL};
    static const char *const required[] = {"name", "kind", "params", NULL};
    static const char *const kinds[] = {"translate", "rotate", "scale", "affine", "rubber",
                                        NULL};
    static const size_t counts[] = {2, 3, 4, 6, 4};
    const char *name;
    size_t parent = 0, f;
    int kind;
    scm_binding params[6];
    scm_status st = check_object(ld, obj, allowed, required);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, obj, "name", get_string(ld, v_, &name));
    if (json_object_get(obj, "parent"))
        MEMBER(ld, obj, "parent", get_frame(ld, gb, v_, &parent));
    MEMBER(ld, obj, "kind", get_enum(ld, v_, kinds, &kind));
    MEMBER(ld, obj, "params", get_bindings(ld, gb, v_, params, counts[kind]));
    if (gb->n_frames == 1024)
        return fail_at(ld, SCM_ERR_LIMIT, "more than 1024 frames");
    st = scm_graphic_add_frame(gb->g, parent, (scm_transform_kind)kind, params, counts[kind],
                               &f, ld->err);
    if (st != SCM_OK)
        return passed_on(ld, st);
    { /* named in the graphic too: attachments refer to it */
        size_t old = enter_key(ld, "name");
        if ((st = scm_graphic_name_frame(gb->g, f, name, ld->err)) != SCM_OK)
            st = passed_on(ld, st);
        leave(ld, old);
        if (st != SCM_OK)
            return st;
    }
    gb->frame_names[gb->n_frames] = name;
    gb->frame_index[gb->n_frames++] = f;
    return SCM_OK;
}

static scm_status parse_ops(loader *ld, json_t *v, scm_path_op *ops, size_t cap, size_t *n,
                            size_t *points)
{
    const char *s, *p;
    scm_status st;
    *n = *points = 0;
    st = get_string(ld, v, &s);
    if (st != SCM_OK)
        return st;
    for (p = s; *p; p++) {
        scm_path_op op;
        switch (*p) {
        case ' ':
            continue;
        case 'M':
            op = SCM_PATH_MOVE, *points += 1;
            break;
        case 'L':
            op = SCM_PATH_LINE, *points += 1;
            break;
        case 'C':
            op = SCM_PATH_CURVE, *points += 3;
            break;
        case 'Z':
            op = SCM_PATH_CLOSE;
            break;
        default:
            return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "unknown segment '%c' (M, L, C or Z)",
                           *p);
        }
        if (*n == cap)
            return fail_at(ld, SCM_ERR_LIMIT, "more than %zu segments", cap);
        ops[(*n)++] = op;
    }
    return SCM_OK;
}

/* A gradient paint: {"linear": [x1, y1, x2, y2] | "radial": [cx, cy, r, fx,
 * fy, fr], "stops": [[offset, r, g, b, a], ...], "frame": name, "extend":
 * "pad" | "repeat" | "reflect"}, every number a binding. */
static scm_status get_gradient(loader *ld, const gbuild *gb, json_t *obj, scm_gradient_def *g)
{
    static const char *const allowed[] = {"linear", "radial", "stops", "frame", "extend", NULL};
    static const char *const required[] = {"stops", NULL};
    static const char *const extends[] = {"pad", "repeat", "reflect", NULL};
    json_t *stops = json_object_get(obj, "stops");
    size_t n, i;
    int e = 0; /* copied out even after an earlier member failed (then unused) */
    scm_status st = check_object(ld, obj, allowed, required);
    if (st != SCM_OK)
        return st;
    *g = scm_gradient_def_init();
    if ((json_object_get(obj, "linear") != NULL) == (json_object_get(obj, "radial") != NULL))
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "give \"linear\": [x1, y1, x2, y2] or "
                       "\"radial\": [cx, cy, r, fx, fy, fr]");
    if (json_object_get(obj, "linear")) {
        g->kind = SCM_GRADIENT_LINEAR;
        MEMBER(ld, obj, "linear", get_bindings(ld, gb, v_, g->points, 4));
    } else {
        g->kind = SCM_GRADIENT_RADIAL;
        MEMBER(ld, obj, "radial", get_bindings(ld, gb, v_, g->points, 6));
    }
    if (json_object_get(obj, "frame"))
        MEMBER(ld, obj, "frame", get_frame(ld, gb, v_, &g->frame));
    if (json_object_get(obj, "extend")) {
        MEMBER(ld, obj, "extend", get_enum(ld, v_, extends, &e));
        g->extend = (scm_gradient_extend)e;
    }
    MEMBER(ld, obj, "stops", get_array(ld, v_, &n));
    if (n == 0 || n > SCM_MAX_GRADIENT_STOPS) {
        size_t old = enter_key(ld, "stops");
        st = fail_at(ld, SCM_ERR_LIMIT, "%zu stops (1 to %d)", n, SCM_MAX_GRADIENT_STOPS);
        leave(ld, old);
        return st;
    }
    g->n_stops = n;
    for (i = 0; i < n && st == SCM_OK; i++) {
        size_t old = enter_key(ld, "stops"), old2 = enter_index(ld, i);
        st = get_bindings(ld, gb, json_array_get(stops, i), g->stops[i], 5);
        leave(ld, old2);
        leave(ld, old);
    }
    return st;
}

/* "fill" or "stroke": an RGBA list or a gradient object. */
static scm_status get_paint(loader *ld, const gbuild *gb, json_t *v, scm_binding *rgba,
                            scm_gradient_def *g, const scm_gradient_def **use)
{
    if (json_is_object(v)) {
        *use = g;
        return get_gradient(ld, gb, v, g);
    }
    return get_bindings(ld, gb, v, rgba, 4);
}

static scm_status load_path(loader *ld, gbuild *gb, json_t *obj, size_t group)
{
    static const char *const allowed[] = {"ops",  "points", "frame", "frames",  "fill",
                                          "stroke", "width", "join",  "cap", "opacity",
                                          "fill_rule", "miter_limit", "dashes", "dash_offset",
                                          NULL};
    static const char *const rules[] = {"nonzero", "evenodd", NULL};
    scm_gradient_def fill_g, stroke_g;
    scm_binding dashes[SCM_MAX_DASHES];
    static const char *const required[] = {"ops", "points", NULL};
    static const char *const joins[] = {"miter", "round", "bevel", NULL};
    static const char *const caps[] = {"butt", "round", "square", NULL};
    enum { MAX_SEG = 4096 };
    scm_path_op *ops = scm__calloc(&ld->file->alloc, MAX_SEG, sizeof *ops);
    scm_binding *pts = scm__calloc(&ld->file->alloc, 6 * MAX_SEG, sizeof *pts);
    size_t *frames = scm__calloc(&ld->file->alloc, 3 * MAX_SEG, sizeof *frames);
    scm_path_def d = scm_path_def_init();
    size_t n_ops = 0, n_points = 0, i, got = 0;
    int e = 0; /* copied out even after an earlier member failed (then unused) */
    json_t *points = json_object_get(obj, "points");
    scm_status st = check_object(ld, obj, allowed, required);
    if (ops == NULL || pts == NULL || frames == NULL)
        st = scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
#define TRY(call)                                                                 \
    do {                                                                          \
        if (st == SCM_OK)                                                         \
            st = (call);                                                          \
    } while (0)
#define TRY_MEMBER(key, call)                                                     \
    do {                                                                          \
        if (st == SCM_OK) {                                                       \
            size_t old_ = enter_key(ld, (key));                                   \
            json_t *v_ = json_object_get(obj, (key));                             \
            st = (call);                                                          \
            leave(ld, old_);                                                      \
        }                                                                         \
    } while (0)
    TRY_MEMBER("ops", parse_ops(ld, v_, ops, MAX_SEG, &n_ops, &n_points));
    TRY_MEMBER("points", get_array(ld, v_, &got));
    if (st == SCM_OK && got != n_points) {
        size_t old = enter_key(ld, "points");
        st = fail_at(ld, SCM_ERR_SIZE, "the segments take %zu points, got %zu", n_points, got);
        leave(ld, old);
    }
    for (i = 0; i < n_points && st == SCM_OK; i++) {
        size_t old = enter_key(ld, "points"), old2 = enter_index(ld, i);
        st = get_bindings(ld, gb, json_array_get(points, i), pts + 2 * i, 2);
        leave(ld, old2);
        leave(ld, old);
    }
    d.frame = 0;
    if (json_object_get(obj, "frame"))
        TRY_MEMBER("frame", get_frame(ld, gb, v_, &d.frame));
    if (st == SCM_OK && json_object_get(obj, "frames")) {
        json_t *fr = json_object_get(obj, "frames");
        TRY_MEMBER("frames", get_array(ld, v_, &got));
        if (st == SCM_OK && got != n_points) {
            size_t old = enter_key(ld, "frames");
            st = fail_at(ld, SCM_ERR_SIZE, "expected %zu frames, got %zu", n_points, got);
            leave(ld, old);
        }
        for (i = 0; i < n_points && st == SCM_OK; i++) {
            size_t old = enter_key(ld, "frames"), old2 = enter_index(ld, i);
            st = get_frame(ld, gb, json_array_get(fr, i), &frames[i]);
            leave(ld, old2);
            leave(ld, old);
        }
        d.frames = frames;
    }
    if (json_object_get(obj, "fill")) {
        d.fill = 1;
        TRY_MEMBER("fill", get_paint(ld, gb, v_, d.fill_rgba, &fill_g, &d.fill_gradient));
    }
    if (json_object_get(obj, "stroke")) {
        d.stroke = 1;
        TRY_MEMBER("stroke", get_paint(ld, gb, v_, d.stroke_rgba, &stroke_g,
                                       &d.stroke_gradient));
    }
    if (json_object_get(obj, "fill_rule")) {
        TRY_MEMBER("fill_rule", get_enum(ld, v_, rules, &e));
        d.fill_rule = (scm_fill_rule)e;
    }
    if (json_object_get(obj, "miter_limit"))
        TRY_MEMBER("miter_limit", get_binding(ld, gb, v_, &d.miter_limit));
    if (json_object_get(obj, "dash_offset"))
        TRY_MEMBER("dash_offset", get_binding(ld, gb, v_, &d.dash_offset));
    if (json_object_get(obj, "dashes")) {
        TRY_MEMBER("dashes", get_array(ld, v_, &d.n_dashes));
        if (st == SCM_OK && d.n_dashes > SCM_MAX_DASHES) {
            size_t old = enter_key(ld, "dashes");
            st = fail_at(ld, SCM_ERR_LIMIT, "%zu dashes, at most %d", d.n_dashes,
                         SCM_MAX_DASHES);
            leave(ld, old);
        }
        TRY_MEMBER("dashes", get_bindings(ld, gb, v_, dashes, d.n_dashes));
        d.dashes = dashes;
    }
    if (json_object_get(obj, "width"))
        TRY_MEMBER("width", get_binding(ld, gb, v_, &d.stroke_width));
    if (json_object_get(obj, "opacity"))
        TRY_MEMBER("opacity", get_binding(ld, gb, v_, &d.opacity));
    if (json_object_get(obj, "join")) {
        TRY_MEMBER("join", get_enum(ld, v_, joins, &e));
        d.join = (scm_line_join)e;
    }
    if (json_object_get(obj, "cap")) {
        TRY_MEMBER("cap", get_enum(ld, v_, caps, &e));
        d.cap = (scm_line_cap)e;
    }
    if (st == SCM_OK) {
        d.n_ops = n_ops;
        d.ops = ops;
        d.n_points = n_points;
        d.points = pts;
        d.group = group;
        st = scm_graphic_add_path(gb->g, &d, NULL, ld->err);
        if (st != SCM_OK)
            st = passed_on(ld, st);
    }
    scm__free(&ld->file->alloc, ops);
    scm__free(&ld->file->alloc, pts);
    scm__free(&ld->file->alloc, frames);
    return st;
}

static const named_graphic *find_graphic(const loader *ld, const char *name)
{
    size_t i;
    for (i = 0; i < ld->n_graphics; i++)
        if (strcmp(ld->graphics[i].name, name) == 0)
            return &ld->graphics[i];
    return NULL;
}

static scm_status load_instance(loader *ld, gbuild *gb, json_t *obj)
{
    static const char *const allowed[] = {"graphic", "frame", "bind", NULL};
    static const char *const required[] = {"graphic", "bind", NULL};
    const char *name;
    const named_graphic *child;
    size_t frame = 0, n;
    scm_binding bind[1024];
    scm_status st = check_object(ld, obj, allowed, required);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, obj, "graphic", get_string(ld, v_, &name));
    child = find_graphic(ld, name);
    if (child == NULL) {
        size_t old = enter_key(ld, "graphic");
        st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no graphic named '%s' (graphics come before "
                     "the ones that use them)", name);
        leave(ld, old);
        return st;
    }
    if (json_object_get(obj, "frame"))
        MEMBER(ld, obj, "frame", get_frame(ld, gb, v_, &frame));
    n = scm_graphic_param_count(child->graphic);
    if (n > 1024)
        return fail_at(ld, SCM_ERR_LIMIT, "a nested graphic of more than 1024 parameters");
    MEMBER(ld, obj, "bind", get_bindings(ld, gb, v_, bind, n));
    st = scm_graphic_add_instance(gb->g, frame, child->graphic, bind, n, NULL, ld->err);
    return st == SCM_OK ? SCM_OK : passed_on(ld, st);
}

static scm_status load_item(loader *ld, gbuild *gb, json_t *obj)
{
    static const char *const allowed[] = {"path", "group", "instance", NULL};
    static const char *const group_allowed[] = {"opacity", "paths", NULL};
    scm_status st = check_object(ld, obj, allowed, NULL);
    if (st != SCM_OK)
        return st;
    if (json_object_size(obj) != 1)
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "an item is one of path, group or "
                       "instance");
    if (json_object_get(obj, "path"))
        MEMBER(ld, obj, "path", load_path(ld, gb, v_, SCM_NO_GROUP));
    if (json_object_get(obj, "instance"))
        MEMBER(ld, obj, "instance", load_instance(ld, gb, v_));
    if (json_object_get(obj, "group")) {
        size_t old = enter_key(ld, "group"), group, n, i;
        json_t *gobj = json_object_get(obj, "group"), *paths;
        scm_binding opacity = scm_const(1);
        st = check_object(ld, gobj, group_allowed, NULL);
        if (st == SCM_OK && json_object_get(gobj, "opacity")) {
            size_t o = enter_key(ld, "opacity");
            st = get_binding(ld, gb, json_object_get(gobj, "opacity"), &opacity);
            leave(ld, o);
        }
        if (st == SCM_OK) {
            st = scm_graphic_add_group(gb->g, opacity, &group, NULL, ld->err);
            if (st != SCM_OK)
                st = passed_on(ld, st);
        }
        paths = json_object_get(gobj, "paths");
        if (st == SCM_OK && paths != NULL) {
            size_t o = enter_key(ld, "paths");
            st = get_array(ld, paths, &n);
            for (i = 0; i < n && st == SCM_OK; i++) {
                size_t o2 = enter_index(ld, i);
                st = load_path(ld, gb, json_array_get(paths, i), group);
                leave(ld, o2);
            }
            leave(ld, o);
        }
        leave(ld, old);
    }
    return st;
}

static scm_status load_graphic_tug(loader *ld, gbuild *gb, json_t *obj)
{
    static const char *const allowed[] = {"name", "frame", "path", "point", "item", NULL};
    static const char *const required[] = {"name", NULL};
    const char *name;
    scm_status st = check_object(ld, obj, allowed, required);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, obj, "name", get_string(ld, v_, &name));
    if (json_object_get(obj, "frame")) {
        size_t frame;
        MEMBER(ld, obj, "frame", get_frame(ld, gb, v_, &frame));
        st = scm_graphic_add_tug_frame(gb->g, name, frame, NULL, ld->err);
    } else if (json_object_get(obj, "path")) {
        size_t path, point;
        MEMBER(ld, obj, "path", get_index(ld, v_, &path));
        MEMBER(ld, obj, "point", get_index(ld, v_, &point));
        st = scm_graphic_add_tug_point(gb->g, name, path, point, NULL, ld->err);
    } else if (json_object_get(obj, "item")) {
        size_t item, child_point;
        const char *child_name;
        MEMBER(ld, obj, "item", get_index(ld, v_, &item));
        MEMBER(ld, obj, "point", get_string(ld, v_, &child_name));
        /* The child's tug point by name, in the item's own graphic. */
        if (item >= gb->g->n_items || gb->g->items[item].kind != GITEM_INSTANCE ||
            scm_graphic_tug_point_index(gb->g->instances[gb->g->items[item].index].child,
                                        child_name, &child_point, NULL) != SCM_OK)
            return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "item %zu is no instance with a tug "
                           "point '%s'", item, child_name);
        st = scm_graphic_add_tug_nested(gb->g, name, item, child_point, NULL, ld->err);
    } else {
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "a tug point needs frame, path or item");
    }
    return st == SCM_OK ? SCM_OK : passed_on(ld, st);
}

/* Builds a graphic reading the parameters named in params. */
static scm_status load_graphic(loader *ld, json_t *obj, json_t *params, scm_graphic **out)
{
    static const char *const allowed[] = {"name", "parameters", "frames", "items",
                                          "tug_points", NULL};
    gbuild *gb = scm__calloc(&ld->file->alloc, 1, sizeof *gb);
    scm_graphic_def def = scm_graphic_default_def();
    static const char *const lists[] = {"frames", "items", "tug_points"};
    size_t l, i, n;
    scm_status st;
    if (gb == NULL)
        return scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    st = check_object(ld, obj, allowed, NULL);
    def.allocator = &ld->file->alloc;
    if (st == SCM_OK) {
        st = scm_graphic_create(&def, json_array_size(params), &gb->g, ld->err);
        if (st != SCM_OK)
            st = passed_on(ld, st);
    }
    gb->n_params = json_array_size(params);
    gb->params = scm__calloc(&ld->file->alloc, gb->n_params, sizeof *gb->params);
    if (st == SCM_OK && gb->params == NULL && gb->n_params > 0)
        st = scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    for (i = 0; i < gb->n_params && st == SCM_OK; i++) {
        gb->params[i].name = json_string_value(json_array_get(params, i));
        gb->params[i].index = i;
    }
    if (st == SCM_OK)
        scm__names_sort(gb->params, gb->n_params);
    for (l = 0; l < 3 && st == SCM_OK; l++) {
        json_t *list = json_object_get(obj, lists[l]);
        size_t old;
        if (list == NULL)
            continue;
        old = enter_key(ld, lists[l]);
        st = get_array(ld, list, &n);
        for (i = 0; i < n && st == SCM_OK; i++) {
            size_t old2 = enter_index(ld, i);
            json_t *e = json_array_get(list, i);
            st = l == 0 ? load_frame(ld, gb, e)
                 : l == 1 ? load_item(ld, gb, e)
                          : load_graphic_tug(ld, gb, e);
            leave(ld, old2);
        }
        leave(ld, old);
    }
    if (st == SCM_OK)
        *out = gb->g;
    else
        scm_graphic_destroy(gb->g);
    scm__free(&ld->file->alloc, gb->params);
    scm__free(&ld->file->alloc, gb);
    return st;
}

static scm_status load_named_graphic(loader *ld, json_t *obj)
{
    const char *name;
    json_t *params = json_object_get(obj, "parameters");
    size_t n, i;
    scm_status st;
    if (!json_is_object(obj))
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected an object");
    MEMBER(ld, obj, "name", get_string(ld, v_, &name));
    if (params == NULL)
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "missing field 'parameters'");
    MEMBER(ld, obj, "parameters", get_array(ld, v_, &n));
    for (i = 0; i < n; i++)
        if (!json_is_string(json_array_get(params, i))) {
            size_t old = enter_key(ld, "parameters"), old2 = enter_index(ld, i);
            st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected a parameter name");
            leave(ld, old2);
            leave(ld, old);
            return st;
        }
    if (find_graphic(ld, name))
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "two graphics named '%s'", name);
    if (ld->n_graphics == MAX_GRAPHICS)
        return fail_at(ld, SCM_ERR_LIMIT, "more than %d graphics", MAX_GRAPHICS);
    st = load_graphic(ld, obj, params, &ld->graphics[ld->n_graphics].graphic);
    if (st != SCM_OK)
        return st;
    ld->graphics[ld->n_graphics].name = name;
    ld->graphics[ld->n_graphics].params = params;
    ld->n_graphics++;
    return SCM_OK;
}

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

static scm_status find_model(loader *ld, json_t *obj, const char *key, size_t *model);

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

static scm_status load_model(loader *ld, json_t *obj)
{
    static const char *const allowed[] = {"name",      "factors",    "parameters", "vertices",
                                          "discrete",  "hysteresis", "graphic",    "placement",
                                          "actual",    "attach",     NULL};
    static const char *const required[] = {"name", "factors", "parameters", "vertices", NULL};
    static const char *const modes[] = {"conservative", "semi-conservative",
                                        "non-conservative", NULL};
    scm_scene *sc = ld->file->scene;
    const char *name, *factor_names[SCM_MAX_FACTORS];
    scm_complex *complexes[SCM_MAX_FACTORS];
    json_t *params = json_object_get(obj, "parameters"), *names = NULL;
    json_t *vertices = json_object_get(obj, "vertices");
    scm_space *sp = NULL;
    scm_model *m = NULL;
    scm_graphic *g = NULL;
    scm_model_def mdef = scm_model_default_def();
    scm_space_def sdef = scm_space_default_def();
    size_t k, P, V, i, index;
    double *configs = NULL;
    scm_status st = check_object(ld, obj, allowed, required);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, obj, "name", get_string(ld, v_, &name));
    MEMBER(ld, obj, "factors", get_names(ld, v_, factor_names, SCM_MAX_FACTORS, &k));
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
    MEMBER(ld, obj, "parameters", get_array(ld, v_, &P));
    names = json_array();
    if (names == NULL)
        return scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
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
            goto done;
    }
    sdef.allocator = mdef.allocator = &ld->file->alloc;
    st = scm_space_create(&sdef, k, complexes, factor_names, &sp, ld->err);
    if (st != SCM_OK) {
        st = passed_on(ld, st);
        goto done;
    }
    if (json_object_get(obj, "discrete")) {
        json_t *c = json_object_get(json_object_get(obj, "discrete"), "count");
        size_t old = enter_key(ld, "discrete"), old2 = enter_key(ld, "count");
        if (c == NULL)
            st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "missing field 'count'");
        else
            st = get_index(ld, c, &mdef.discrete_count);
        if (st == SCM_OK && mdef.discrete_count > 1024)
            st = fail_at(ld, SCM_ERR_LIMIT, "more than 1024 values");
        leave(ld, old2);
        leave(ld, old);
    }
    if (st == SCM_OK) {
        const char **pnames = scm__calloc(&ld->file->alloc, P ? P : 1, sizeof *pnames);
        for (i = 0; pnames && i < P; i++)
            pnames[i] = json_string_value(json_array_get(names, i));
        st = pnames ? scm_model_create(&mdef, sp, P, pnames, &m, ld->err)
                    : scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
        scm__free(&ld->file->alloc, pnames);
        if (st != SCM_OK) {
            size_t old = enter_key(ld, "parameters");
            st = passed_on(ld, st);
            leave(ld, old);
        }
    }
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
    if (st != SCM_OK)
        goto done;
    V = scm_space_vertex_count(sp);
    {
        size_t old = enter_key(ld, "vertices");
        configs = scm__calloc(&ld->file->alloc, V * P + 1, sizeof(double));
        if (configs == NULL)
            st = scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
        else
            st = load_vertices(ld, sp, vertices, P, configs);
        leave(ld, old);
    }
    if (st == SCM_OK && (st = scm_model_set_vertices(m, configs, V * P, ld->err)))
        st = passed_on(ld, st);
    if (st == SCM_OK && json_object_get(obj, "discrete")) {
        size_t old = enter_key(ld, "discrete");
        st = load_discrete(ld, m, json_object_get(obj, "discrete"));
        leave(ld, old);
    }
    if (st == SCM_OK && json_object_get(obj, "hysteresis")) {
        json_t *h = json_object_get(obj, "hysteresis");
        size_t n, old = enter_key(ld, "hysteresis");
        st = get_array(ld, h, &n);
        for (i = 0; i < n && st == SCM_OK; i++) {
            size_t o = enter_index(ld, i);
            st = load_hysteresis(ld, m, json_array_get(h, i));
            if (st == SCM_OK)
                st = hysteresis_once(ld, m, h, i);
            leave(ld, o);
        }
        leave(ld, old);
    }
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
    if (st == SCM_OK && json_object_get(obj, "placement")) {
        double pl[3];
        size_t old = enter_key(ld, "placement");
        st = get_numbers(ld, json_object_get(obj, "placement"), pl, 3);
        if (st == SCM_OK)
            scm_scene_set_placement(sc, index, pl[0], pl[1], pl[2], NULL);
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
done:
    scm__free(&ld->file->alloc, configs);
    scm_graphic_destroy(g);
    scm_model_destroy(m);
    scm_space_destroy(sp);
    json_decref(names);
    return st;
}

/* ---- tug points, clips, behaviours ------------------------------------- */

typedef scm_status (*scene_index_fn)(const scm_scene *scene, const char *name, size_t *index,
                                     scm_error *err);

/* The index of the scene's model, factor or tug point named by obj[key]. */
static scm_status find_in_scene(loader *ld, json_t *obj, const char *key, const char *what,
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

static scm_status find_model(loader *ld, json_t *obj, const char *key, size_t *model)
{
    return find_in_scene(ld, obj, key, "model", scm_scene_model_index, model);
}

static scm_status find_factor(loader *ld, json_t *obj, const char *key, size_t *factor)
{
    return find_in_scene(ld, obj, key, "factor", scm_scene_factor_index, factor);
}

static scm_status load_tug_point(loader *ld, json_t *obj)
{
    static const char *const allowed[] = {"name", "model", "point", "locked", NULL};
    static const char *const required[] = {"name", "model", "point", NULL};
    const char *name, *point, *locked[SCM_MAX_FACTORS];
    size_t model, gp, n_locked = 0;
    scm_graphic *g;
    scm_status st = check_object(ld, obj, allowed, required);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, obj, "name", get_string(ld, v_, &name));
    st = find_model(ld, obj, "model", &model);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, obj, "point", get_string(ld, v_, &point));
    g = scm_scene_model_graphic(ld->file->scene, model);
    if (g == NULL || scm_graphic_tug_point_index(g, point, &gp, NULL) != SCM_OK) {
        size_t old = enter_key(ld, "point");
        st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "the model's graphic has no tug point '%s'",
                     point);
        leave(ld, old);
        return st;
    }
    if (json_object_get(obj, "locked"))
        MEMBER(ld, obj, "locked", get_names(ld, v_, locked, SCM_MAX_FACTORS, &n_locked));
    st = scm_scene_add_tug_point(ld->file->scene, name, model, gp, locked, n_locked, NULL,
                                 ld->err);
    return st == SCM_OK ? SCM_OK : passed_on(ld, st);
}

/* Weights given by name, {"e": 0.9, "f": 0.1}, into w in the positional
 * order of *simplex (the given simplex, or the lowest that holds every
 * named symbol with a weight). */
static scm_status named_weights(loader *ld, const scm_complex *c, json_t *named,
                               json_t *given_simplex, size_t *simplex, double *w)
{
    size_t n = scm_complex_symbol_count(c), sym, j, size;
    double *dense = scm__calloc(&ld->file->alloc, n, sizeof(double));
    const size_t *syms;
    const char *key;
    json_t *v;
    scm_status st = SCM_OK;
    if (dense == NULL)
        return scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    json_object_foreach(named, key, v) {
        size_t o = enter_key(ld, key);
        if (scm_complex_symbol_index(c, key, &sym, NULL) != SCM_OK)
            st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no symbol '%s' in this factor", key);
        else
            st = get_number(ld, v, &dense[sym]);
        leave(ld, o);
        if (st != SCM_OK)
            break;
    }
    if (st == SCM_OK && given_simplex != NULL) {
        st = get_index(ld, given_simplex, simplex);
        if (st == SCM_OK && *simplex >= scm_complex_simplex_count(c))
            st = fail_at(ld, SCM_ERR_OUT_OF_RANGE, "the factor has no simplex %zu", *simplex);
    } else if (st == SCM_OK &&
               (st = scm_complex_locate(c, dense, n, SCM_WEIGHT_TOLERANCE, simplex,
                                        ld->err)) != SCM_OK) {
        st = passed_on(ld, st);
    }
    if (st == SCM_OK) {
        syms = scm_complex_simplex_symbols(c, *simplex, &size);
        for (j = 0; j < size; j++) {
            w[j] = dense[syms[j]];
            dense[syms[j]] = 0.0;
        }
        for (j = 0; j < n; j++)
            if (dense[j] != 0.0)
                st = fail_at(ld, SCM_ERR_NOT_IN_COMPLEX, "symbol '%s' is not in simplex %zu",
                             scm_complex_symbol_name(c, j), *simplex);
    }
    scm__free(&ld->file->alloc, dense);
    return st;
}

static scm_status load_track(loader *ld, scm_clip *clip, json_t *obj, const char **factor)
{
    static const char *const allowed[] = {"factor", "keys", NULL};
    static const char *const key_allowed[] = {"time", "simplex", "weights", NULL};
    static const char *const key_required[] = {"time", "weights", NULL};
    size_t f, t, n, i;
    json_t *keys = json_object_get(obj, "keys");
    scm_complex *c;
    scm_status st = check_object(ld, obj, allowed, allowed);
    if (st != SCM_OK)
        return st;
    st = find_factor(ld, obj, "factor", &f);
    if (st != SCM_OK)
        return st;
    *factor = scm_scene_factor_name(ld->file->scene, f);
    c = scm_scene_factor_complex(ld->file->scene, f);
    st = scm_clip_add_track(clip, *factor, c, &t, ld->err);
    if (st != SCM_OK)
        return passed_on(ld, st);
    MEMBER(ld, obj, "keys", get_array(ld, v_, &n));
    for (i = 0; i < n && st == SCM_OK; i++) {
        size_t old = enter_key(ld, "keys"), old2 = enter_index(ld, i), simplex = 0;
        json_t *k = json_array_get(keys, i);
        double time = 0, w[SCM_MAX_SIMPLEX_SIZE];
        st = check_object(ld, k, key_allowed, key_required);
        if (st == SCM_OK) {
            size_t o = enter_key(ld, "time");
            st = get_number(ld, json_object_get(k, "time"), &time);
            leave(ld, o);
        }
        if (st == SCM_OK && json_is_object(json_object_get(k, "weights"))) {
            /* {"e": 0.9, "f": 0.1}: the simplex is the one that holds them
             * (given, or found) */
            size_t o = enter_key(ld, "weights");
            st = named_weights(ld, c, json_object_get(k, "weights"),
                               json_object_get(k, "simplex"), &simplex, w);
            leave(ld, o);
        } else if (st == SCM_OK) {
            size_t o = enter_key(ld, "simplex");
            st = json_object_get(k, "simplex") == NULL
                     ? fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "missing: positional weights "
                               "need the simplex they are in (or give {symbol: weight})")
                     : get_index(ld, json_object_get(k, "simplex"), &simplex);
            if (st == SCM_OK && simplex >= scm_complex_simplex_count(c))
                st = fail_at(ld, SCM_ERR_OUT_OF_RANGE, "the factor has no simplex %zu",
                             simplex);
            leave(ld, o);
            if (st == SCM_OK) {
                o = enter_key(ld, "weights");
                st = get_numbers(ld, json_object_get(k, "weights"), w,
                                 scm_complex_simplex_size(c, simplex));
                leave(ld, o);
            }
        }
        if (st == SCM_OK && (st = scm_clip_add_key(clip, t, time, simplex, w,
                                                   scm_complex_simplex_size(c, simplex),
                                                   ld->err)))
            st = passed_on(ld, st);
        leave(ld, old2);
        leave(ld, old);
    }
    return st;
}

/* "play": {"on": ["tide", ...]} plays track i on another scene factor
 * (matched by structure: an isomorphism or a superset, scm_complex_match),
 * and "symbols": [["s", "r", "q"], ...] gives track i's symbol map (one
 * scene symbol per track symbol, in the track factor's symbol order).
 * Writes factors[] and maps[] (names in map_names). */
static scm_status play_targets(loader *ld, json_t *play, const scm_clip *clip,
                               const char **factors, const char *const **maps,
                               const char **map_names)
{
    size_t n_tracks = scm_clip_track_count(clip);
    json_t *on = json_object_get(play, "on"), *symbols = json_object_get(play, "symbols");
    size_t i, j, used = 0, n;
    scm_status st = SCM_OK;
    if (on != NULL) {
        size_t old = enter_key(ld, "on");
        st = get_names(ld, on, factors, SCM_MAX_FACTORS * 4, &n);
        if (st == SCM_OK && n != n_tracks)
            st = fail_at(ld, SCM_ERR_SIZE, "%zu factor names for %zu tracks", n, n_tracks);
        leave(ld, old);
    }
    if (st == SCM_OK && symbols != NULL) {
        size_t old = enter_key(ld, "symbols");
        st = get_array(ld, symbols, &n);
        if (st == SCM_OK && n != n_tracks)
            st = fail_at(ld, SCM_ERR_SIZE, "%zu symbol maps for %zu tracks", n, n_tracks);
        for (i = 0; i < n && st == SCM_OK; i++) {
            size_t o = enter_index(ld, i), m = 0;
            json_t *list = json_array_get(symbols, i);
            size_t want = scm_complex_symbol_count(scm_clip_track_complex(clip, i));
            if (!json_is_array(list) || json_array_size(list) != want ||
                used + want > SCM_MAX_FACTORS * 4 * 8)
                st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected a list of %zu symbol "
                             "names (one per symbol of the track's factor, in its order)",
                             want);
            for (j = 0; st == SCM_OK && j < json_array_size(list); j++) {
                json_t *sym = json_array_get(list, j);
                if (!json_is_string(sym))
                    st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "entry %zu is not a name", j);
                else
                    map_names[used + m++] = json_string_value(sym);
            }
            maps[i] = map_names + used;
            used += m;
            leave(ld, o);
        }
        leave(ld, old);
    }
    return st;
}

/* A clip's or behaviour's name follows the library's rules for names
 * (scm_common.h: no whitespace, control characters or , ; : = { } [ ]), so
 * that scripts and the tools' options can name it. */
static scm_status check_file_name(loader *ld, const char *name, const char *what,
                                  size_t index)
{
    static const char fn[] = "scm_file_load";
    scm_error e;
    if (scm__check_name(name, what, index, fn, &e) == SCM_OK)
        return SCM_OK;
    return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "%s", e.message + sizeof fn + 1);
}

static scm_status load_clip(loader *ld, json_t *obj, size_t index)
{
    static const char *const allowed[] = {"name", "tracks", "play", NULL};
    static const char *const required[] = {"name", "tracks", NULL};
    static const char *const play_allowed[] = {"start", "loop", "on", "symbols", NULL};
    scm_file *file = ld->file;
    json_t *tracks = json_object_get(obj, "tracks"), *play = json_object_get(obj, "play");
    const char *name, *factors[SCM_MAX_FACTORS * 4];
    const char *const *maps[SCM_MAX_FACTORS * 4];
    const char *map_names[SCM_MAX_FACTORS * 4 * 8];
    size_t n, i;
    scm_status st = check_object(ld, obj, allowed, required);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, obj, "name", get_string(ld, v_, &name));
    {
        size_t o = enter_key(ld, "name");
        st = check_file_name(ld, name, "clip", index);
        leave(ld, o);
        if (st != SCM_OK)
            return st;
    }
    if (find_name(file->clip_names, index, name) != SCM__NONE)
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "two clips named '%s'", name);
    st = scm_clip_create(&file->alloc, &file->clips[index], ld->err);
    if (st != SCM_OK)
        return passed_on(ld, st);
    file->clip_names[index] = name;
    file->n_clips = index + 1;
    MEMBER(ld, obj, "tracks", get_array(ld, v_, &n));
    if (n > SCM_MAX_FACTORS * 4)
        return fail_at(ld, SCM_ERR_LIMIT, "more than %d tracks", SCM_MAX_FACTORS * 4);
    for (i = 0; i < n && st == SCM_OK; i++) {
        size_t old = enter_key(ld, "tracks"), old2 = enter_index(ld, i);
        st = load_track(ld, file->clips[index], json_array_get(tracks, i), &factors[i]);
        leave(ld, old2);
        leave(ld, old);
    }
    if (st == SCM_OK && play != NULL) {
        double start = 0;
        int loop = 0;
        size_t old = enter_key(ld, "play");
        st = check_object(ld, play, play_allowed, NULL);
        if (st == SCM_OK && json_object_get(play, "start")) {
            size_t o = enter_key(ld, "start");
            st = get_number(ld, json_object_get(play, "start"), &start);
            leave(ld, o);
        }
        if (st == SCM_OK && json_object_get(play, "loop")) {
            size_t o = enter_key(ld, "loop");
            if (!json_is_boolean(json_object_get(play, "loop")))
                st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected true or false");
            loop = json_is_true(json_object_get(play, "loop"));
            leave(ld, o);
        }
        if (st == SCM_OK)
            st = play_targets(ld, play, file->clips[index], factors, maps, map_names);
        if (st == SCM_OK &&
            (st = scm_scene_play_clip(file->scene, file->clips[index], factors,
                                      json_object_get(play, "symbols") ? maps : NULL, start,
                                      loop, NULL, ld->err)))
            st = passed_on(ld, st);
        leave(ld, old);
    }
    return st;
}

/* Optional number fields of a behaviour's object into a def. */
typedef struct number_field {
    const char *name;
    double *target;
} number_field;

static scm_status read_numbers(loader *ld, json_t *obj, const number_field *fields)
{
    size_t i;
    for (i = 0; fields[i].name; i++)
        if (json_object_get(obj, fields[i].name))
            MEMBER(ld, obj, fields[i].name, get_number(ld, v_, fields[i].target));
    return SCM_OK;
}

static scm_status load_behavior(loader *ld, json_t *obj)
{
    static const char *const kinds[] = {"oscillator", "mass_spring", "squash_stretch", NULL};
    static const char *const osc_allowed[] = {"kind", "name", "factor", "period", "phase",
                                              "path", "ping_pong", NULL};
    static const char *const ms_allowed[] = {"kind", "name", "tug_point", "mass", "stiffness",
                                             "damping", "viscosity", "substep", "anchor", NULL};
    static const char *const sq_allowed[] = {"kind",    "name",      "model",   "factor",
                                             "squash",  "neutral",   "stretch", "full_speed",
                                             "ground",
                                             "radius",      "impact_time", "ballistic",
                                             "gravity",     "restitution", "velocity",
                                             "substep",     "ground_point", NULL};
    scm_scene *sc = ld->file->scene;
    int kind;
    scm_status st;
    if (!json_is_object(obj))
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected an object");
    MEMBER(ld, obj, "kind", get_enum(ld, v_, kinds, &kind));
    if (kind == 0) {
        scm_oscillator_def d = scm_oscillator_default_def();
        const char *path[4096];
        size_t factor;
        double pp = -1;
        number_field fields[] = {{"period", &d.period}, {"phase", &d.phase},
                                 {"ping_pong", &pp}, {NULL, NULL}};
        st = check_object(ld, obj, osc_allowed, NULL);
        if (st == SCM_OK)
            st = find_factor(ld, obj, "factor", &factor);
        if (st == SCM_OK)
            st = read_numbers(ld, obj, fields);
        if (st == SCM_OK && json_object_get(obj, "path")) {
            MEMBER(ld, obj, "path", get_names(ld, v_, path, 4096, &d.n_path));
            d.path = path;
        }
        d.ping_pong = (int)pp;
        if (st == SCM_OK && (st = scm_scene_add_oscillator(sc, factor, &d, NULL, ld->err)))
            st = passed_on(ld, st);
        return st;
    }
    if (kind == 1) {
        scm_mass_spring_def d = scm_mass_spring_default_def();
        size_t point;
        number_field fields[] = {{"mass", &d.mass},         {"stiffness", &d.stiffness},
                                 {"damping", &d.damping},   {"viscosity", &d.viscosity},
                                 {"substep", &d.substep},   {NULL, NULL}};
        st = check_object(ld, obj, ms_allowed, NULL);
        if (st == SCM_OK)
            st = find_in_scene(ld, obj, "tug_point", "tug point", scm_scene_tug_point_index,
                               &point);
        if (st != SCM_OK)
            return st;
        st = read_numbers(ld, obj, fields);
        if (st == SCM_OK && json_is_string(json_object_get(obj, "anchor")))
            st = find_in_scene(ld, obj, "anchor", "tug point", scm_scene_tug_point_index,
                               &d.anchor_point);
        else if (st == SCM_OK && json_object_get(obj, "anchor")) { /* a fixed point */
            MEMBER(ld, obj, "anchor", get_numbers(ld, v_, d.anchor, 2));
            d.anchor_given = 1;
        }
        if (st == SCM_OK && (st = scm_scene_add_mass_spring(sc, point, &d, NULL, ld->err)))
            st = passed_on(ld, st);
        return st;
    }
    {
        scm_squash_def d = scm_squash_default_def();
        size_t model, factor;
        double ballistic = 0;
        number_field fields[] = {{"full_speed", &d.full_speed}, {"ground", &d.ground},
                                 {"radius", &d.radius},         {"impact_time", &d.impact_time},
                                 {"gravity", &d.gravity},       {"restitution", &d.restitution},
                                 {"substep", &d.substep},       {NULL, NULL}};
        st = check_object(ld, obj, sq_allowed, NULL);
        if (st == SCM_OK)
            st = find_model(ld, obj, "model", &model);
        if (st == SCM_OK)
            st = find_factor(ld, obj, "factor", &factor);
        if (st == SCM_OK)
            st = read_numbers(ld, obj, fields);
        if (st == SCM_OK && json_object_get(obj, "velocity"))
            MEMBER(ld, obj, "velocity", get_numbers(ld, v_, d.velocity, 2));
        if (st == SCM_OK && json_object_get(obj, "ground_point"))
            st = find_in_scene(ld, obj, "ground_point", "tug point",
                               scm_scene_tug_point_index, &d.ground_point);
        if (st == SCM_OK && json_object_get(obj, "ballistic")) {
            json_t *b = json_object_get(obj, "ballistic");
            ballistic = json_is_true(b);
            if (!json_is_boolean(b)) {
                size_t old = enter_key(ld, "ballistic");
                st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected true or false");
                leave(ld, old);
            }
        }
        if (st == SCM_OK && json_object_get(obj, "squash"))
            MEMBER(ld, obj, "squash", get_string(ld, v_, &d.squash));
        if (st == SCM_OK && json_object_get(obj, "neutral"))
            MEMBER(ld, obj, "neutral", get_string(ld, v_, &d.neutral));
        if (st == SCM_OK && json_object_get(obj, "stretch"))
            MEMBER(ld, obj, "stretch", get_string(ld, v_, &d.stretch));
        d.ballistic = ballistic != 0;
        if (st == SCM_OK &&
            (st = scm_scene_add_squash_stretch(sc, model, factor, &d, NULL, ld->err)))
            st = passed_on(ld, st);
        return st;
    }
}

/* ---- loading ----------------------------------------------------------- */

scm_file_def scm_file_default_def(void)
{
    scm_file_def d;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.max_bytes = (size_t)64 << 20;
    d.max_depth = 32;
    d.max_items = (size_t)1 << 20;
    return d;
}

/* The rule's name (docs/design.md); scm_file_default_def stays for 0.1's hosts. */
scm_file_def scm_file_def_init(void)
{
    return scm_file_default_def();
}

/* Each top-level section through its loader, entry by entry. */
static scm_status load_section(loader *ld, const char *key,
                               scm_status (*each)(loader *, json_t *, size_t))
{
    json_t *list = json_object_get(ld->file->root, key);
    size_t n, i, old;
    scm_status st = SCM_OK;
    if (list == NULL)
        return SCM_OK;
    old = enter_key(ld, key);
    st = get_array(ld, list, &n);
    if (st == SCM_OK && strcmp(key, "behaviors") == 0) {
        ld->file->behavior_names = scm__calloc(&ld->file->alloc, n + 1, sizeof(char *));
        if (ld->file->behavior_names == NULL)
            st = scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    }
    if (st == SCM_OK && strcmp(key, "clips") == 0) {
        ld->file->clips = scm__calloc(&ld->file->alloc, n + 1, sizeof *ld->file->clips);
        ld->file->clip_names = scm__calloc(&ld->file->alloc, n + 1, sizeof(char *));
        if (!ld->file->clips || !ld->file->clip_names)
            st = scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    }
    for (i = 0; i < n && st == SCM_OK; i++) {
        size_t o = enter_index(ld, i);
        st = each(ld, json_array_get(list, i), i);
        leave(ld, o);
    }
    leave(ld, old);
    return st;
}

static scm_status each_factor(loader *ld, json_t *v, size_t i) { (void)i; return load_factor(ld, v); }
static scm_status each_graphic(loader *ld, json_t *v, size_t i) { (void)i; return load_named_graphic(ld, v); }
static scm_status each_model(loader *ld, json_t *v, size_t i) { (void)i; return load_model(ld, v); }
static scm_status each_point(loader *ld, json_t *v, size_t i) { (void)i; return load_tug_point(ld, v); }
static scm_status each_clip(loader *ld, json_t *v, size_t i) { return load_clip(ld, v, i); }
/* A behaviour, and its optional "name" (distinct; the string lives in the
 * document, which the file keeps). */
static scm_status each_behavior(loader *ld, json_t *v, size_t i)
{
    scm_file *file = ld->file;
    json_t *nv = json_is_object(v) ? json_object_get(v, "name") : NULL;
    scm_status st = load_behavior(ld, v);
    if (st == SCM_OK)
        file->n_behaviors = i + 1;
    if (st != SCM_OK || nv == NULL)
        return st;
    {
        size_t o = enter_key(ld, "name");
        if (!json_is_string(nv))
            st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected a name");
        else
            st = check_file_name(ld, json_string_value(nv), "behaviour", i);
        if (st == SCM_OK &&
            find_name(file->behavior_names, i, json_string_value(nv)) != SCM__NONE)
            st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "two behaviours named '%s'",
                         json_string_value(nv));
        leave(ld, o);
    }
    if (st == SCM_OK)
        file->behavior_names[i] = json_string_value(nv);
    return st;
}

/* A list of every model's name, once each, into order. */
static scm_status model_order(loader *ld, json_t *obj, size_t *order)
{
    scm_scene *sc = ld->file->scene;
    const char **names;
    size_t n, i;
    scm_status st;
    names = scm__calloc(&ld->file->alloc, scm_scene_model_count(sc) + 1, sizeof *names);
    if (names == NULL)
        return scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    {
        size_t old = enter_key(ld, "models");
        st = get_names(ld, json_object_get(obj, "models"), names, scm_scene_model_count(sc) + 1,
                       &n);
        if (st == SCM_OK && n != scm_scene_model_count(sc))
            st = fail_at(ld, SCM_ERR_SIZE, "%zu models named, the scene has %zu (name each "
                         "once)", n, scm_scene_model_count(sc));
        for (i = 0; i < n && st == SCM_OK; i++) {
            size_t o = enter_index(ld, i);
            if (scm_scene_model_index(sc, names[i], &order[i], NULL) != SCM_OK)
                st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no model named '%s'", names[i]);
            leave(ld, o);
        }
        leave(ld, old);
    }
    scm__free(&ld->file->alloc, names);
    return st;
}

/* "draw_order": {"models": [...], "zones": [{"zone": {"turn": 1}, "models":
 * [...]}]}: the scene's draw order and its per-zone alternatives. */
static scm_status load_draw_order(loader *ld)
{
    static const char *const allowed[] = {"models", "zones", NULL};
    static const char *const zone_allowed[] = {"zone", "models", NULL};
    scm_scene *sc = ld->file->scene;
    json_t *obj = json_object_get(ld->file->root, "draw_order"), *zones;
    size_t *order, old, n = 0, i;
    scm_status st;
    if (obj == NULL)
        return SCM_OK;
    old = enter_key(ld, "draw_order");
    order = scm__calloc(&ld->file->alloc, scm_scene_model_count(sc) + 1, sizeof *order);
    st = order ? check_object(ld, obj, allowed, NULL)
               : scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    if (st == SCM_OK && json_object_get(obj, "models")) {
        st = model_order(ld, obj, order);
        if (st == SCM_OK && (st = scm_scene_set_draw_order(sc, order,
                                                           scm_scene_model_count(sc),
                                                           ld->err)) != SCM_OK)
            st = passed_on(ld, st);
    }
    zones = json_object_get(obj, "zones");
    if (st == SCM_OK && zones != NULL) {
        size_t o = enter_key(ld, "zones");
        st = get_array(ld, zones, &n);
        for (i = 0; i < n && st == SCM_OK; i++) {
            json_t *z = json_array_get(zones, i), *zone;
            size_t factors[SCM_MAX_FACTORS], simplices[SCM_MAX_FACTORS], k = 0, o2;
            const char *key;
            json_t *v;
            o2 = enter_index(ld, i);
            st = check_object(ld, z, zone_allowed, zone_allowed);
            zone = st == SCM_OK ? json_object_get(z, "zone") : NULL;
            if (st == SCM_OK && (!json_is_object(zone) || json_object_size(zone) == 0 ||
                                 json_object_size(zone) > SCM_MAX_FACTORS)) {
                size_t o3 = enter_key(ld, "zone");
                st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected an object of 1 to %d "
                             "factors, each with a simplex index", SCM_MAX_FACTORS);
                leave(ld, o3);
            }
            if (st == SCM_OK) {
                size_t o3 = enter_key(ld, "zone");
                json_object_foreach(zone, key, v) {
                    size_t o4 = enter_key(ld, key);
                    if (scm_scene_factor_index(sc, key, &factors[k], NULL) != SCM_OK)
                        st = fail_at(ld, SCM_ERR_UNKNOWN_NAME, "no factor named '%s'", key);
                    else
                        st = get_index(ld, v, &simplices[k]);
                    leave(ld, o4);
                    k++;
                    if (st != SCM_OK)
                        break;
                }
                leave(ld, o3);
            }
            if (st == SCM_OK)
                st = model_order(ld, z, order);
            if (st == SCM_OK &&
                (st = scm_scene_add_zone_draw_order(sc, factors, simplices, k, order,
                                                    scm_scene_model_count(sc), ld->err)))
                st = passed_on(ld, st);
            leave(ld, o2);
        }
        leave(ld, o);
    }
    scm__free(&ld->file->alloc, order);
    leave(ld, old);
    return st;
}

static scm_status load_document(loader *ld)
{
    static const char *const allowed[] = {"format", "version", "factors", "graphics",
                                          "models", "draw_order", "tug_points", "clips",
                                          "behaviors", NULL};
    static const char *const required[] = {"format", "version", NULL};
    const char *format;
    double version;
    scm_status st = check_object(ld, ld->file->root, allowed, required);
    if (st != SCM_OK)
        return st;
    MEMBER(ld, ld->file->root, "format", get_string(ld, v_, &format));
    if (strcmp(format, FORMAT_NAME) != 0) {
        size_t old = enter_key(ld, "format");
        st = fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected \"%s\", got \"%s\"", FORMAT_NAME,
                     format);
        leave(ld, old);
        return st;
    }
    MEMBER(ld, ld->file->root, "version", get_number(ld, v_, &version));
    if (version != FORMAT_VERSION) {
        size_t old = enter_key(ld, "version");
        st = fail_at(ld, SCM_ERR_UNSUPPORTED, "version %g; this libscm reads version %d",
                     version, FORMAT_VERSION);
        leave(ld, old);
        return st;
    }
    if ((st = load_section(ld, "factors", each_factor)) != SCM_OK ||
        (st = load_section(ld, "graphics", each_graphic)) != SCM_OK ||
        (st = load_section(ld, "models", each_model)) != SCM_OK ||
        (st = load_draw_order(ld)) != SCM_OK ||
        (st = load_section(ld, "tug_points", each_point)) != SCM_OK ||
        (st = load_section(ld, "clips", each_clip)) != SCM_OK ||
        (st = load_section(ld, "behaviors", each_behavior)) != SCM_OK)
        return st;
    return SCM_OK;
}

void scm_file_destroy(scm_file *f)
{
    scm_allocator a;
    size_t i;
    if (f == NULL)
        return;
    a = f->alloc;
    for (i = 0; i < f->n_clips; i++)
        scm_clip_destroy(f->clips[i]);
    scm__free(&a, f->clips);
    scm__free(&a, f->clip_names);
    scm__free(&a, f->behavior_names);
    if (f->scene != NULL)
        scm__scene_set_file_owned(f->scene, 0);
    scm_scene_destroy(f->scene);
    json_decref(f->root);
    scm__free(&a, f);
}

scm_status scm_file_load_buffer(const scm_file_def *def, const char *data, size_t len,
                                const char *name, scm_file **out, scm_error *err)
{
    static const char fn[] = "scm_file_load_buffer";
    loader *ld;
    scm_allocator alloc;
    const scm_allocator *previous;
    json_error_t jerr;
    scm_scene_def sdef = scm_scene_default_def();
    scm_status st;
    size_t i;
    SCM__CHECK_ARG(err, fn, data);
    SCM__CHECK_ARG(err, fn, out);
    if (name == NULL)
        name = "(buffer)";
    {
        scm_file_def d = scm_file_default_def();
        if ((st = scm__def_read(&d, def, sizeof d, fn, err)) != SCM_OK)
            return st;
        st = scm__allocator_init(&alloc, d.allocator, fn, err);
        if (st != SCM_OK)
            return st;
        if (len > d.max_bytes)
            return scm__fail(err, SCM_ERR_LIMIT, "%s: %zu bytes, more than the limit %zu",
                             name, len, d.max_bytes);
        ld = scm__calloc(&alloc, 1, sizeof *ld);
        if (ld == NULL)
            return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
        ld->def = d;
    }
    ld->text = data;
    ld->len = len;
    ld->name = name;
    ld->err = err;
    ld->file = scm__calloc(&alloc, 1, sizeof *ld->file);
    if (ld->file == NULL) {
        scm__free(&alloc, ld);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    }
    ld->file->alloc = alloc;
    previous = scm__json_use_allocator(&ld->file->alloc);
    st = scm__json_measure_text(ld, err);
    ld->file->root = st == SCM_OK ? json_loadb(data, len, JSON_REJECT_DUPLICATES, &jerr) : NULL;
    if (st != SCM_OK) {
        /* refused before any tree was built */
    } else if (ld->file->root == NULL) {
        /* jansson says nothing when its first allocation fails */
        if (scm__json_out_of_memory() || json_error_code(&jerr) == json_error_out_of_memory ||
            jerr.text[0] == '\0')
            st = scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory while parsing", name);
        else {
            char where[256];
            scm__json_path_at(data, len, (size_t)(jerr.position > 0 ? jerr.position - 1 : 0), where,
                    sizeof where);
            st = scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s:%d:%d: %s: %s", name, jerr.line,
                           jerr.column, where, jerr.text);
        }
    } else if (scm__json_out_of_memory()) {
        /* jansson's lexer drops a character when its buffer cannot grow
         * and goes on (found failing one allocation at a time): the tree
         * may hold a mangled string, so it is not read at all. */
        st = scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory while parsing", name);
    } else {
        sdef.allocator = &alloc;
        st = scm_scene_create(&sdef, &ld->file->scene, err);
        if (st == SCM_OK) {
            scm__scene_set_file_owned(ld->file->scene, 1);
            st = load_document(ld);
        }
        /* An allocation jansson let pass, whatever the document's reading
         * then made of it, is what went wrong. */
        if (scm__json_out_of_memory() && st != SCM_ERR_NO_MEMORY)
            st = scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", name);
    }
    for (i = 0; i < ld->n_graphics; i++) /* the models hold what they use */
        scm_graphic_destroy(ld->graphics[i].graphic);
    if (st == SCM_OK) {
        *out = ld->file;
        scm__ok(err);
    } else {
        scm_file_destroy(ld->file);
    }
    scm__json_use_allocator(previous);
    scm__free(&alloc, ld);
    return st;
}

/* Reads all of f into a new buffer (*data, *size), at most limit bytes.
 * Reading rather than asking for the size (ftell's long is 32 bits on
 * Windows and on 32-bit targets) keeps the limit exact everywhere. */
static scm_status read_whole(FILE *f, const scm_allocator *alloc, size_t limit, char **data,
                             size_t *size, const char *fn, const char *path, scm_error *err)
{
    size_t cap, n = 0, got;
    char *buf, *bigger;
    if (limit == SIZE_MAX)
        limit = SIZE_MAX - 1; /* so that limit + 1 is a size */
    cap = limit < 65535 ? limit + 1 : 65536;
    buf = scm__calloc(alloc, cap, 1);
    while (buf != NULL && (got = fread(buf + n, 1, cap - n, f)) > 0) {
        n += got;
        if (n > limit) {
            scm__free(alloc, buf);
            return scm__fail(err, SCM_ERR_LIMIT, "%s: '%s' is more than the limit %zu bytes "
                             "(scm_file_def.max_bytes)", fn, path, limit);
        }
        if (n == cap) { /* double, but never past the limit's one byte more */
            size_t next = cap > (limit - 1) / 2 ? limit + 1 : 2 * cap;
            bigger = scm__calloc(alloc, next, 1);
            if (bigger != NULL)
                memcpy(bigger, buf, n);
            scm__free(alloc, buf);
            buf = bigger;
            cap = next;
        }
    }
    if (buf == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    if (ferror(f)) {
        char eb[SCM__ERRNO_BUF];
        int e = errno;
        scm__free(alloc, buf);
        return scm__fail(err, SCM_ERR_IO, "%s: cannot read '%s': %s", fn, path,
                         scm__errno_text(e, eb));
    }
    *data = buf;
    *size = n;
    return SCM_OK;
}

scm_status scm_file_load(const scm_file_def *def, const char *path, scm_file **out,
                         scm_error *err)
{
    static const char fn[] = "scm_file_load";
    char eb[SCM__ERRNO_BUF];
    FILE *f;
    char *data = NULL;
    size_t size = 0, limit = scm_file_default_def().max_bytes;
    scm_allocator alloc;
    scm_status st;
    SCM__CHECK_ARG(err, fn, path);
    st = SCM__DEF_ALLOCATOR(def, NULL, &alloc, fn, err);
    if (st != SCM_OK)
        return st;
    if (def != NULL && SCM__DEF_HAS(def, scm_file_def, max_bytes) && def->max_bytes)
        limit = def->max_bytes;
    {
        /* Only regular files: opening a FIFO blocks until someone writes,
         * and a directory or a device has no size to check. */
        struct stat info;
        if (stat(path, &info) != 0)
            return scm__fail(err, SCM_ERR_IO, "%s: cannot open '%s': %s", fn, path,
                             scm__errno_text(errno, eb));
        if (!S_ISREG(info.st_mode))
            return scm__fail(err, SCM_ERR_IO, "%s: '%s' is not a regular file (a directory, "
                             "pipe or device); give a file, or load a buffer "
                             "(scm_file_load_buffer)", fn, path);
    }
    f = fopen(path, "rb");
    if (f == NULL)
        return scm__fail(err, SCM_ERR_IO, "%s: cannot open '%s': %s", fn, path,
                         scm__errno_text(errno, eb));
    st = read_whole(f, &alloc, limit, &data, &size, fn, path, err);
    fclose(f);
    if (st != SCM_OK)
        return st;
    st = scm_file_load_buffer(def, data, size, path, out, err);
    scm__free(&alloc, data);
    return st;
}

scm_scene *scm_file_scene(const scm_file *f) { return f ? f->scene : NULL; }
size_t scm_file_clip_count(const scm_file *f) { return f ? f->n_clips : 0; }

scm_clip *scm_file_clip(const scm_file *f, size_t i)
{
    return (f && i < f->n_clips) ? f->clips[i] : NULL;
}

const char *scm_file_clip_name(const scm_file *f, size_t i)
{
    return (f && i < f->n_clips) ? f->clip_names[i] : NULL;
}

const char *scm_file_behavior_name(const scm_file *f, size_t behavior)
{
    return (f && behavior < f->n_behaviors) ? f->behavior_names[behavior] : NULL;
}

scm_status scm_file_behavior_index(const scm_file *f, const char *name, size_t *behavior,
                                   scm_error *err)
{
    size_t i;
    SCM__CHECK_PARAM(err, "scm_file_behavior_index", f, "file");
    SCM__CHECK_ARG(err, "scm_file_behavior_index", name);
    SCM__CHECK_ARG(err, "scm_file_behavior_index", behavior);
    i = find_name(f->behavior_names, f->n_behaviors, name);
    if (i == SCM__NONE)
        return scm__fail(err, SCM_ERR_UNKNOWN_NAME, "no behaviour named '%s'", name);
    *behavior = i;
    return scm__ok(err);
}

scm_status scm_file_clip_index(const scm_file *f, const char *name, size_t *clip,
                               scm_error *err)
{
    size_t i;
    SCM__CHECK_PARAM(err, "scm_file_clip_index", f, "file");
    SCM__CHECK_ARG(err, "scm_file_clip_index", name);
    SCM__CHECK_ARG(err, "scm_file_clip_index", clip);
    i = find_name(f->clip_names, f->n_clips, name);
    if (i == SCM__NONE)
        return scm__fail(err, SCM_ERR_UNKNOWN_NAME, "no clip named '%s'", name);
    *clip = i;
    return scm__ok(err);
}
