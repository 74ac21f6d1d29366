/* io_json_read_graphics.c: the "graphics" section (and a model's own
 * graphic): frames, paths and their paints, instances and tug points. */
#include <math.h>
#include <string.h>

#include "graphic.h"
#include "io_json_read.h"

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

scm_status get_enum(loader *ld, json_t *v, const char *const *names, int *out)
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

/* A path's segments at most, and its members read while st is SCM_OK. */
enum { MAX_SEG = 4096 };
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

/* "ops" and "points": the segments and the bindings of their points. */
static scm_status path_segments(loader *ld, const gbuild *gb, json_t *obj, scm_path_op *ops,
                                scm_binding *pts, size_t *n_ops, size_t *n_points)
{
    json_t *points = json_object_get(obj, "points");
    size_t i, got = 0;
    scm_status st = SCM_OK;
    TRY_MEMBER("ops", parse_ops(ld, v_, ops, MAX_SEG, n_ops, n_points));
    TRY_MEMBER("points", get_array(ld, v_, &got));
    if (st == SCM_OK && got != *n_points) {
        size_t old = enter_key(ld, "points");
        st = fail_at(ld, SCM_ERR_SIZE, "the segments take %zu points, got %zu", *n_points, got);
        leave(ld, old);
    }
    for (i = 0; i < *n_points && st == SCM_OK; i++) {
        size_t old = enter_key(ld, "points"), old2 = enter_index(ld, i);
        st = get_bindings(ld, gb, json_array_get(points, i), pts + 2 * i, 2);
        leave(ld, old2);
        leave(ld, old);
    }
    return st;
}

/* "frame" (the whole path's) or "frames" (one per point). */
static scm_status path_frames(loader *ld, const gbuild *gb, json_t *obj, size_t n_points,
                              size_t *frames, scm_path_def *d)
{
    size_t i, got = 0;
    scm_status st = SCM_OK;
    d->frame = 0;
    if (json_object_get(obj, "frame"))
        TRY_MEMBER("frame", get_frame(ld, gb, v_, &d->frame));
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
        d->frames = frames;
    }
    return st;
}

/* "fill", "stroke" and "fill_rule"; gradients go to fill_g and stroke_g. */
static scm_status path_paint(loader *ld, const gbuild *gb, json_t *obj, scm_path_def *d,
                             scm_gradient_def *fill_g, scm_gradient_def *stroke_g)
{
    static const char *const rules[] = {"nonzero", "evenodd", NULL};
    int e = 0; /* copied out even after an earlier member failed (then unused) */
    scm_status st = SCM_OK;
    if (json_object_get(obj, "fill")) {
        d->fill = 1;
        TRY_MEMBER("fill", get_paint(ld, gb, v_, d->fill_rgba, fill_g, &d->fill_gradient));
    }
    if (json_object_get(obj, "stroke")) {
        d->stroke = 1;
        TRY_MEMBER("stroke", get_paint(ld, gb, v_, d->stroke_rgba, stroke_g,
                                       &d->stroke_gradient));
    }
    if (json_object_get(obj, "fill_rule")) {
        TRY_MEMBER("fill_rule", get_enum(ld, v_, rules, &e));
        d->fill_rule = (scm_fill_rule)e;
    }
    return st;
}

/* The stroke's line: miter limit, dashes, width, opacity, join and cap. */
static scm_status path_line(loader *ld, const gbuild *gb, json_t *obj, scm_path_def *d,
                            scm_binding *dashes)
{
    static const char *const joins[] = {"miter", "round", "bevel", NULL};
    static const char *const caps[] = {"butt", "round", "square", NULL};
    int e = 0; /* copied out even after an earlier member failed (then unused) */
    scm_status st = SCM_OK;
    if (json_object_get(obj, "miter_limit"))
        TRY_MEMBER("miter_limit", get_binding(ld, gb, v_, &d->miter_limit));
    if (json_object_get(obj, "dash_offset"))
        TRY_MEMBER("dash_offset", get_binding(ld, gb, v_, &d->dash_offset));
    if (json_object_get(obj, "dashes")) {
        TRY_MEMBER("dashes", get_array(ld, v_, &d->n_dashes));
        if (st == SCM_OK && d->n_dashes > SCM_MAX_DASHES) {
            size_t old = enter_key(ld, "dashes");
            st = fail_at(ld, SCM_ERR_LIMIT, "%zu dashes, at most %d", d->n_dashes,
                         SCM_MAX_DASHES);
            leave(ld, old);
        }
        TRY_MEMBER("dashes", get_bindings(ld, gb, v_, dashes, d->n_dashes));
        d->dashes = dashes;
    }
    if (json_object_get(obj, "width"))
        TRY_MEMBER("width", get_binding(ld, gb, v_, &d->stroke_width));
    if (json_object_get(obj, "opacity"))
        TRY_MEMBER("opacity", get_binding(ld, gb, v_, &d->opacity));
    if (json_object_get(obj, "join")) {
        TRY_MEMBER("join", get_enum(ld, v_, joins, &e));
        d->join = (scm_line_join)e;
    }
    if (json_object_get(obj, "cap")) {
        TRY_MEMBER("cap", get_enum(ld, v_, caps, &e));
        d->cap = (scm_line_cap)e;
    }
    return st;
}

static scm_status load_path(loader *ld, gbuild *gb, json_t *obj, size_t group)
{
    static const char *const allowed[] = {"ops",  "points", "frame", "frames",  "fill",
                                          "stroke", "width", "join",  "cap", "opacity",
                                          "fill_rule", "miter_limit", "dashes", "dash_offset",
                                          NULL};
    scm_gradient_def fill_g, stroke_g;
    scm_binding dashes[SCM_MAX_DASHES];
    static const char *const required[] = {"ops", "points", NULL};
    scm_path_op *ops = scm__calloc(&ld->file->alloc, MAX_SEG, sizeof *ops);
    scm_binding *pts = scm__calloc(&ld->file->alloc, 6 * MAX_SEG, sizeof *pts);
    size_t *frames = scm__calloc(&ld->file->alloc, 3 * MAX_SEG, sizeof *frames);
    scm_path_def d = scm_path_def_init();
    size_t n_ops = 0, n_points = 0;
    scm_status st = check_object(ld, obj, allowed, required);
    if (ops == NULL || pts == NULL || frames == NULL)
        st = scm__fail(ld->err, SCM_ERR_NO_MEMORY, "out of memory");
    TRY(path_segments(ld, gb, obj, ops, pts, &n_ops, &n_points));
    TRY(path_frames(ld, gb, obj, n_points, frames, &d));
    TRY(path_paint(ld, gb, obj, &d, &fill_g, &stroke_g));
    TRY(path_line(ld, gb, obj, &d, dashes));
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
        const scm_graphic *child;
        MEMBER(ld, obj, "item", get_index(ld, v_, &item));
        MEMBER(ld, obj, "point", get_string(ld, v_, &child_name));
        /* The child's tug point by name, in the item's own graphic. */
        child = scm__graphic_item_child(gb->g, item);
        if (child == NULL ||
            scm_graphic_tug_point_index(child, child_name, &child_point, NULL) != SCM_OK)
            return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "item %zu is no instance with a tug "
                           "point '%s'", item, child_name);
        st = scm_graphic_add_tug_nested(gb->g, name, item, child_point, NULL, ld->err);
    } else {
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "a tug point needs frame, path or item");
    }
    return st == SCM_OK ? SCM_OK : passed_on(ld, st);
}

/* Builds a graphic reading the parameters named in params. */
scm_status load_graphic(loader *ld, json_t *obj, json_t *params, scm_graphic **out)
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

scm_status load_named_graphic(loader *ld, json_t *obj)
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
