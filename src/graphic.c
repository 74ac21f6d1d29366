/* graphic.c: building a graphic (frames, paths, groups, nested instances,
 * tug points) and rendering it into a display list. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "graphic.h"

#define FN_PATH "scm_graphic_add_path"

scm_graphic_def scm_graphic_default_def(void)
{
    scm_graphic_def def;
    memset(&def, 0, sizeof def);
    def.struct_size = sizeof def;
    return def;
}

/* The rule's name (docs/design.md); scm_graphic_default_def stays for 0.1's hosts. */
scm_graphic_def scm_graphic_def_init(void)
{
    return scm_graphic_default_def();
}

scm_path_def scm_path_def_init(void)
{
    scm_path_def d;
    size_t i;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.group = SCM_NO_GROUP;
    for (i = 0; i < 4; i++) {
        d.fill_rgba[i] = scm_const(i == 3 ? 1.0 : 0.0);
        d.stroke_rgba[i] = scm_const(i == 3 ? 1.0 : 0.0);
    }
    d.stroke_width = scm_const(1.0);
    d.opacity = scm_const(1.0);
    d.fill_rule = SCM_FILL_NONZERO;
    d.miter_limit = scm_const(SCM_MITER_LIMIT);
    d.dash_offset = scm_const(0.0);
    return d;
}

scm_gradient_def scm_gradient_def_init(void)
{
    scm_gradient_def d;
    size_t i, k;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.kind = SCM_GRADIENT_LINEAR;
    d.extend = SCM_EXTEND_PAD;
    for (i = 0; i < 6; i++)
        d.points[i] = scm_const(0.0);
    for (i = 0; i < SCM_MAX_GRADIENT_STOPS; i++)
        for (k = 0; k < 5; k++)
            d.stops[i][k] = scm_const(k == 4 ? 1.0 : 0.0);
    return d;
}

static void graphic_free(scm_graphic *g)
{
    scm_allocator a = g->alloc;
    size_t i;
    for (i = 0; i < g->n_paths; i++) {
        scm__free(&a, g->paths[i].ops);
        scm__free(&a, g->paths[i].points);
        scm__free(&a, g->paths[i].frames);
        scm__free(&a, g->paths[i].gradient[0]);
        scm__free(&a, g->paths[i].gradient[1]);
    }
    for (i = 0; i < g->n_groups; i++)
        scm__free(&a, g->groups[i].paths);
    for (i = 0; i < g->n_instances; i++) {
        scm_graphic_destroy(g->instances[i].child);
        scm__free(&a, g->instances[i].bind);
    }
    for (i = 0; i < g->n_tugs; i++)
        scm__free(&a, g->tugs[i].name);
    for (i = 0; i < g->n_frames; i++)
        scm__free(&a, g->frames[i].name);
    scm__free(&a, g->frames);
    scm__free(&a, g->paths);
    scm__free(&a, g->groups);
    scm__free(&a, g->instances);
    scm__free(&a, g->items);
    scm__free(&a, g->tugs);
    scm__free(&a, g);
}

scm_status scm_graphic_create(const scm_graphic_def *def, size_t n_params,
                              scm_graphic **out, scm_error *err)
{
    static const char fn[] = "scm_graphic_create";
    scm_allocator alloc;
    scm_graphic *g;
    scm_status st;
    SCM__CHECK_ARG(err, fn, out);
    st = SCM__DEF_ALLOCATOR(def, NULL, &alloc, fn, err);
    if (st != SCM_OK)
        return st;
    if (n_params > SIZE_MAX / (2 * sizeof(double))) /* what any buffer of them could hold */
        return scm__fail(err, SCM_ERR_LIMIT, "%s: %zu parameters is too many", fn, n_params);
    g = scm__calloc(&alloc, 1, sizeof *g);
    if (g == NULL || !scm__grow(&alloc, (void **)&g->frames, &g->frames_cap, 0,
                                sizeof *g->frames)) {
        scm__free(&alloc, g);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    }
    g->alloc = alloc;
    g->n_params = n_params;
    g->frames[0].kind = SCM_TRANSFORM_TRANSLATE; /* the root: the identity */
    g->frames[0].n_params = 2;
    g->frames[0].params[0] = g->frames[0].params[1] = scm_const(0.0);
    g->n_frames = 1;
    scm__ref_init(&g->refs);
    *out = g;
    return scm__ok(err);
}

scm_graphic *scm_graphic_reference(scm_graphic *g)
{
    if (g != NULL)
        scm__ref_inc(&g->refs);
    return g;
}

void scm_graphic_destroy(scm_graphic *g)
{
    if (g != NULL && scm__ref_dec(&g->refs))
        graphic_free(g);
}

size_t scm_graphic_param_count(const scm_graphic *g) { return g ? g->n_params : 0; }
size_t scm_graphic_frame_count(const scm_graphic *g) { return g ? g->n_frames : 0; }
size_t scm_graphic_item_count(const scm_graphic *g) { return g ? g->n_items : 0; }
size_t scm_graphic_tug_point_count(const scm_graphic *g) { return g ? g->n_tugs : 0; }

/* ---- building ---------------------------------------------------------- */

static scm_status check_binding(const scm_graphic *g, scm_binding b, const char *fn,
                                const char *what, size_t index, scm_error *err)
{
    if (b.param >= 0 && (uint64_t)b.param >= g->n_params)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: %s %zu is bound to parameter "
                         "%lld, but the graphic reads %zu", fn, what, index,
                         (long long)b.param, g->n_params);
    if (b.param < 0 && !isfinite(b.value))
        return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: %s %zu is the constant %g", fn, what,
                         index, b.value);
    return SCM_OK;
}

static scm_status add_item(scm_graphic *g, int kind, size_t index, size_t *item,
                           const char *fn, scm_error *err)
{
    if (!scm__grow(&g->alloc, (void **)&g->items, &g->items_cap, g->n_items,
                   sizeof *g->items))
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    g->items[g->n_items].kind = kind;
    g->items[g->n_items].index = index;
    if (item != NULL)
        *item = g->n_items;
    g->n_items++;
    return SCM_OK;
}

scm_status scm_graphic_add_frame(scm_graphic *g, size_t parent, scm_transform_kind kind,
                                 const scm_binding *params, size_t n, size_t *frame,
                                 scm_error *err)
{
    static const char fn[] = "scm_graphic_add_frame";
    static const size_t counts[] = {2, 3, 4, 6, 4};
    gframe *f;
    size_t i;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, g, "graphic");
    SCM__CHECK_ARG(err, fn, params);
    if ((int)kind < 0 || (int)kind > (int)SCM_TRANSFORM_RUBBER)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: unknown transform kind %d", fn,
                         (int)kind);
    if (n != counts[kind])
        return scm__fail(err, SCM_ERR_SIZE, "%s: this transform takes %zu parameters, %zu "
                         "given", fn, counts[kind], n);
    if (parent >= g->n_frames)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: parent frame %zu does not exist "
                         "(%zu frames)", fn, parent, g->n_frames);
    if (g->frames[parent].depth + 1 > SCM_MAX_FRAME_DEPTH)
        return scm__fail(err, SCM_ERR_LIMIT, "%s: frames nest more than %d deep", fn,
                         SCM_MAX_FRAME_DEPTH);
    for (i = 0; i < n; i++) {
        st = check_binding(g, params[i], fn, "transform parameter", i, err);
        if (st != SCM_OK)
            return st;
    }
    if (!scm__grow(&g->alloc, (void **)&g->frames, &g->frames_cap, g->n_frames,
                   sizeof *g->frames))
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    f = &g->frames[g->n_frames];
    f->name = NULL;
    f->parent = parent;
    f->depth = g->frames[parent].depth + 1;
    f->kind = kind;
    f->n_params = n;
    memcpy(f->params, params, n * sizeof *params);
    if (frame != NULL)
        *frame = g->n_frames;
    g->n_frames++;
    return scm__ok(err);
}

static scm_status check_gradient(const scm_graphic *g, const scm_gradient_def *gd,
                                 const char *which, scm_error *err)
{
    size_t i, k, n_points;
    double last = -1e300;
    scm_status st = scm__check_def(gd->struct_size, sizeof *gd, sizeof *gd, FN_PATH, err);
    if (st != SCM_OK)
        return st;
    if ((int)gd->kind < 0 || (int)gd->kind > SCM_GRADIENT_RADIAL ||
        (int)gd->extend < 0 || (int)gd->extend > SCM_EXTEND_REFLECT)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, FN_PATH ": %s gradient: unknown kind "
                         "%d or extend %d", which, (int)gd->kind, (int)gd->extend);
    if (gd->frame >= g->n_frames)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, FN_PATH ": %s gradient: frame %zu does "
                         "not exist (%zu frames)", which, gd->frame, g->n_frames);
    if (gd->n_stops == 0 || gd->n_stops > SCM_MAX_GRADIENT_STOPS)
        return scm__fail(err, SCM_ERR_LIMIT, FN_PATH ": %s gradient: %zu stops (1 to %d)",
                         which, gd->n_stops, SCM_MAX_GRADIENT_STOPS);
    n_points = gd->kind == SCM_GRADIENT_LINEAR ? 4 : 6;
    for (i = 0; i < n_points; i++)
        if ((st = check_binding(g, gd->points[i], FN_PATH, "gradient point", i, err)))
            return st;
    for (i = 0; i < gd->n_stops; i++) {
        for (k = 0; k < 5; k++)
            if ((st = check_binding(g, gd->stops[i][k], FN_PATH, "gradient stop", i, err)))
                return st;
        if (gd->stops[i][0].param < 0) { /* constant offsets must not go back */
            if (gd->stops[i][0].value < last)
                return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, FN_PATH ": %s gradient: stop "
                                 "%zu's offset %g is before the previous one's %g", which,
                                 i, gd->stops[i][0].value, last);
            last = gd->stops[i][0].value;
        }
    }
    return SCM_OK;
}

/* The paint fields added after 0.1: fill rule, miter limit, dashes,
 * gradients (present only when the caller's struct holds them). */
static scm_status check_paint(const scm_graphic *g, const scm_path_def *d, scm_error *err)
{
    size_t i;
    int all_zero = 1, all_constant = 1;
    scm_status st;
    if ((int)d->fill_rule < 0 || (int)d->fill_rule > SCM_FILL_EVEN_ODD)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, FN_PATH ": unknown fill rule %d",
                         (int)d->fill_rule);
    if ((st = check_binding(g, d->miter_limit, FN_PATH, "miter limit", 0, err)) ||
        (st = check_binding(g, d->dash_offset, FN_PATH, "dash offset", 0, err)))
        return st;
    if (d->miter_limit.param < 0 && !(d->miter_limit.value >= 1))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, FN_PATH ": miter limit %g is below 1",
                         d->miter_limit.value);
    if (d->n_dashes > SCM_MAX_DASHES)
        return scm__fail(err, SCM_ERR_LIMIT, FN_PATH ": %zu dashes, at most %d", d->n_dashes,
                         SCM_MAX_DASHES);
    if (d->n_dashes > 0 && d->dashes == NULL)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, FN_PATH ": dashes is NULL");
    for (i = 0; i < d->n_dashes; i++) {
        if ((st = check_binding(g, d->dashes[i], FN_PATH, "dash", i, err)))
            return st;
        if (d->dashes[i].param >= 0) {
            all_constant = 0;
        } else if (!(d->dashes[i].value >= 0)) {
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, FN_PATH ": dash %zu is %g, not a "
                             "length >= 0", i, d->dashes[i].value);
        } else if (d->dashes[i].value > 0) {
            all_zero = 0;
        }
    }
    if (d->n_dashes > 0 && all_constant && all_zero)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, FN_PATH ": the dashes are all 0");
    if (d->fill_gradient && (st = check_gradient(g, d->fill_gradient, "fill", err)))
        return st;
    if (d->stroke_gradient && (st = check_gradient(g, d->stroke_gradient, "stroke", err)))
        return st;
    return SCM_OK;
}

static scm_status check_path_def(const scm_graphic *g, const scm_path_def *d,
                                 scm_error *err)
{
    size_t i, need = 0;
    scm_status st;
    if (d->n_ops == 0 || d->ops == NULL)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, FN_PATH ": the path has no "
                         "segments");
    if (d->ops[0] != SCM_PATH_MOVE)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, FN_PATH ": the path must start "
                         "with a move");
    for (i = 0; i < d->n_ops; i++) {
        switch (d->ops[i]) {
        case SCM_PATH_MOVE:
        case SCM_PATH_LINE:
            need += 1;
            break;
        case SCM_PATH_CURVE:
            need += 3;
            break;
        case SCM_PATH_CLOSE:
            break;
        default:
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, FN_PATH ": segment %zu has "
                             "unknown operation %d", i, (int)d->ops[i]);
        }
    }
    if (need != d->n_points)
        return scm__fail(err, SCM_ERR_SIZE, FN_PATH ": the segments take %zu points, %zu "
                         "given", need, d->n_points);
    if (d->n_points > 0 && d->points == NULL)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, FN_PATH ": points is NULL");
    for (i = 0; i < 2 * d->n_points; i++) {
        st = check_binding(g, d->points[i], FN_PATH, "point coordinate", i, err);
        if (st != SCM_OK)
            return st;
    }
    for (i = 0; i < d->n_points; i++) {
        size_t f = d->frames ? d->frames[i] : d->frame;
        if (f >= g->n_frames)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE, FN_PATH ": point %zu is in frame "
                             "%zu, which does not exist (%zu frames)", i, f, g->n_frames);
    }
    for (i = 0; i < 4; i++) {
        if ((st = check_binding(g, d->fill_rgba[i], FN_PATH, "fill channel", i, err)) ||
            (st = check_binding(g, d->stroke_rgba[i], FN_PATH, "stroke channel", i, err)))
            return st;
    }
    if ((st = check_binding(g, d->stroke_width, FN_PATH, "stroke width", 0, err)) ||
        (st = check_binding(g, d->opacity, FN_PATH, "opacity", 0, err)))
        return st;
    if ((int)d->join < 0 || (int)d->join > SCM_JOIN_BEVEL || (int)d->cap < 0 ||
        (int)d->cap > SCM_CAP_SQUARE)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, FN_PATH ": unknown join %d or cap "
                         "%d", (int)d->join, (int)d->cap);
    if (d->group != SCM_NO_GROUP && d->group >= g->n_groups)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, FN_PATH ": group %zu does not exist "
                         "(%zu groups)", d->group, g->n_groups);
    return check_paint(g, d, err);
}

/* A copy of a gradient def for the path to keep (NULL for none). */
static int copy_gradient(scm_graphic *g, const scm_gradient_def *in, scm_gradient_def **out)
{
    *out = NULL;
    if (in == NULL)
        return 1;
    *out = scm__calloc(&g->alloc, 1, sizeof **out);
    if (*out == NULL)
        return 0;
    **out = *in;
    return 1;
}

scm_status scm_graphic_add_path(scm_graphic *g, const scm_path_def *in, size_t *item,
                                scm_error *err)
{
    const scm_path_def *d;
    gpath p;
    size_t i;
    scm_status st;
    scm_path_def full = scm_path_def_init();
    SCM__CHECK_PARAM(err, FN_PATH, g, "graphic");
    SCM__CHECK_ARG(err, FN_PATH, in);
    /* A struct of 0.1's size (up to group) keeps the paint defaults. */
    st = scm__check_def(in->struct_size, offsetof(scm_path_def, fill_rule), sizeof *in,
                        FN_PATH, err);
    if (st == SCM_OK)
        st = scm__def_read(&full, in, sizeof full, FN_PATH, err);
    d = &full;
    if (st == SCM_OK)
        st = check_path_def(g, d, err);
    if (st != SCM_OK)
        return st;
    memset(&p, 0, sizeof p);
    p.n_ops = d->n_ops;
    if (!copy_gradient(g, d->fill_gradient, &p.gradient[0]) ||
        !copy_gradient(g, d->stroke_gradient, &p.gradient[1])) {
        scm__free(&g->alloc, p.gradient[0]);
        return scm__fail(err, SCM_ERR_NO_MEMORY, FN_PATH ": out of memory");
    }
    p.n_points = d->n_points;
    p.ops = scm__calloc(&g->alloc, d->n_ops, sizeof *p.ops);
    p.points = scm__calloc(&g->alloc, 2 * d->n_points, sizeof *p.points);
    p.frames = scm__calloc(&g->alloc, d->n_points, sizeof *p.frames);
    if (!p.ops || !p.points || !p.frames ||
        !scm__grow(&g->alloc, (void **)&g->paths, &g->paths_cap, g->n_paths, sizeof p) ||
        (d->group == SCM_NO_GROUP
             ? !scm__grow(&g->alloc, (void **)&g->items, &g->items_cap, g->n_items,
                          sizeof *g->items)
             : !scm__grow(&g->alloc, (void **)&g->groups[d->group].paths,
                          &g->groups[d->group].capacity, g->groups[d->group].n_paths,
                          sizeof(size_t)))) {
        scm__free(&g->alloc, p.ops);
        scm__free(&g->alloc, p.points);
        scm__free(&g->alloc, p.frames);
        scm__free(&g->alloc, p.gradient[0]);
        scm__free(&g->alloc, p.gradient[1]);
        return scm__fail(err, SCM_ERR_NO_MEMORY, FN_PATH ": out of memory");
    }
    memcpy(p.ops, d->ops, d->n_ops * sizeof *p.ops);
    if (d->n_points > 0)
        memcpy(p.points, d->points, 2 * d->n_points * sizeof *p.points);
    for (i = 0; i < d->n_points; i++)
        p.frames[i] = d->frames ? d->frames[i] : d->frame;
    p.fill = d->fill != 0;
    p.stroke = d->stroke != 0;
    memcpy(p.fill_rgba, d->fill_rgba, sizeof p.fill_rgba);
    memcpy(p.stroke_rgba, d->stroke_rgba, sizeof p.stroke_rgba);
    p.stroke_width = d->stroke_width;
    p.opacity = d->opacity;
    p.join = d->join;
    p.cap = d->cap;
    p.group = d->group;
    p.fill_rule = d->fill_rule;
    p.miter_limit = d->miter_limit;
    p.dash_offset = d->dash_offset;
    p.n_dashes = d->n_dashes;
    if (d->n_dashes > 0)
        memcpy(p.dashes, d->dashes, d->n_dashes * sizeof *p.dashes);
    g->paths[g->n_paths] = p;
    if (d->group == SCM_NO_GROUP) {
        add_item(g, GITEM_PATH, g->n_paths, item, FN_PATH, err); /* room was made */
    } else {
        ggroup *gr = &g->groups[d->group];
        gr->paths[gr->n_paths++] = g->n_paths;
        if (item != NULL)
            *item = SCM_NO_GROUP;
    }
    g->n_paths++;
    return scm__ok(err);
}

scm_status scm_graphic_add_group(scm_graphic *g, scm_binding opacity, size_t *group,
                                 size_t *item, scm_error *err)
{
    static const char fn[] = "scm_graphic_add_group";
    scm_status st;
    SCM__CHECK_PARAM(err, fn, g, "graphic");
    st = check_binding(g, opacity, fn, "opacity", 0, err);
    if (st != SCM_OK)
        return st;
    if (!scm__grow(&g->alloc, (void **)&g->groups, &g->groups_cap, g->n_groups,
                   sizeof *g->groups) ||
        !scm__grow(&g->alloc, (void **)&g->items, &g->items_cap, g->n_items,
                   sizeof *g->items))
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    memset(&g->groups[g->n_groups], 0, sizeof *g->groups);
    g->groups[g->n_groups].opacity = opacity;
    add_item(g, GITEM_GROUP, g->n_groups, item, fn, err);
    if (group != NULL)
        *group = g->n_groups;
    g->n_groups++;
    return scm__ok(err);
}

/* Nesting depth below g (1 for a graphic with no instances). */
static size_t nest_depth(const scm_graphic *g)
{
    size_t i, deepest = 0;
    for (i = 0; i < g->n_instances; i++) {
        size_t d = nest_depth(g->instances[i].child);
        deepest = d > deepest ? d : deepest;
    }
    return deepest + 1;
}

static int contains(const scm_graphic *g, const scm_graphic *target)
{
    size_t i;
    if (g == target)
        return 1;
    for (i = 0; i < g->n_instances; i++)
        if (contains(g->instances[i].child, target))
            return 1;
    return 0;
}

scm_status scm_graphic_add_instance(scm_graphic *g, size_t frame, scm_graphic *child,
                                    const scm_binding *bind, size_t n, size_t *item,
                                    scm_error *err)
{
    static const char fn[] = "scm_graphic_add_instance";
    ginstance in;
    size_t i;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, g, "graphic");
    SCM__CHECK_ARG(err, fn, child);
    if (child->n_params > 0)
        SCM__CHECK_ARG(err, fn, bind);
    if (frame >= g->n_frames)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: frame %zu does not exist (%zu "
                         "frames)", fn, frame, g->n_frames);
    if (n != child->n_params)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the child reads %zu parameters, %zu "
                         "bindings given", fn, child->n_params, n);
    if (contains(child, g))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: the child contains this "
                         "graphic (a graphic cannot contain itself)", fn);
    if (nest_depth(child) + 1 > SCM__MAX_NEST)
        return scm__fail(err, SCM_ERR_LIMIT, "%s: instances nest more than %d deep", fn,
                         SCM__MAX_NEST);
    for (i = 0; i < n; i++) {
        st = check_binding(g, bind[i], fn, "child parameter", i, err);
        if (st != SCM_OK)
            return st;
    }
    in.frame = frame;
    in.child = child;
    in.bind = scm__calloc(&g->alloc, n, sizeof *in.bind);
    if (in.bind == NULL ||
        !scm__grow(&g->alloc, (void **)&g->instances, &g->instances_cap, g->n_instances,
                   sizeof in) ||
        !scm__grow(&g->alloc, (void **)&g->items, &g->items_cap, g->n_items,
                   sizeof *g->items)) {
        scm__free(&g->alloc, in.bind);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    }
    if (n > 0)
        memcpy(in.bind, bind, n * sizeof *bind);
    scm_graphic_reference(child);
    g->instances[g->n_instances] = in;
    add_item(g, GITEM_INSTANCE, g->n_instances, item, fn, err);
    g->n_instances++;
    return scm__ok(err);
}

static scm_status add_tug(scm_graphic *g, const char *name, int kind, size_t a, size_t b,
                          size_t *point, const char *fn, scm_error *err)
{
    size_t i;
    char *copy;
    scm_status st = scm__check_name(name, "tug point", g->n_tugs, fn, err);
    if (st != SCM_OK)
        return st;
    for (i = 0; i < g->n_tugs; i++)
        if (strcmp(g->tugs[i].name, name) == 0)
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: there is already a tug "
                             "point named '%s'", fn, name);
    copy = scm__strdup(&g->alloc, name);
    if (copy == NULL || !scm__grow(&g->alloc, (void **)&g->tugs, &g->tugs_cap, g->n_tugs,
                                   sizeof *g->tugs)) {
        scm__free(&g->alloc, copy);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    }
    g->tugs[g->n_tugs].name = copy;
    g->tugs[g->n_tugs].kind = kind;
    g->tugs[g->n_tugs].a = a;
    g->tugs[g->n_tugs].b = b;
    if (point != NULL)
        *point = g->n_tugs;
    g->n_tugs++;
    return scm__ok(err);
}

scm_status scm_graphic_add_tug_point(scm_graphic *g, const char *name, size_t path,
                                     size_t index, size_t *point, scm_error *err)
{
    static const char fn[] = "scm_graphic_add_tug_point";
    SCM__CHECK_PARAM(err, fn, g, "graphic");
    if (path >= g->n_paths)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: path %zu does not exist (%zu "
                         "paths)", fn, path, g->n_paths);
    if (index >= g->paths[path].n_points)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: path %zu has %zu points, not %zu",
                         fn, path, g->paths[path].n_points, index + 1);
    return add_tug(g, name, GTUG_POINT, path, index, point, fn, err);
}

scm_status scm_graphic_add_tug_frame(scm_graphic *g, const char *name, size_t frame,
                                     size_t *point, scm_error *err)
{
    static const char fn[] = "scm_graphic_add_tug_frame";
    SCM__CHECK_PARAM(err, fn, g, "graphic");
    if (frame >= g->n_frames)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: frame %zu does not exist (%zu "
                         "frames)", fn, frame, g->n_frames);
    return add_tug(g, name, GTUG_FRAME, frame, 0, point, fn, err);
}

const scm_graphic *scm__graphic_item_child(const scm_graphic *g, size_t item)
{
    if (g == NULL || item >= g->n_items || g->items[item].kind != GITEM_INSTANCE)
        return NULL;
    return g->instances[g->items[item].index].child;
}

scm_status scm_graphic_add_tug_nested(scm_graphic *g, const char *name, size_t item,
                                      size_t child_point, size_t *point, scm_error *err)
{
    static const char fn[] = "scm_graphic_add_tug_nested";
    const scm_graphic *child;
    SCM__CHECK_PARAM(err, fn, g, "graphic");
    child = scm__graphic_item_child(g, item);
    if (child == NULL)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: item %zu is not a nested "
                         "instance", fn, item);
    if (child_point >= child->n_tugs)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: the child has %zu tug points, not "
                         "%zu", fn, child->n_tugs, child_point + 1);
    return add_tug(g, name, GTUG_NESTED, item, child_point, point, fn, err);
}

const char *scm_graphic_tug_point_name(const scm_graphic *g, size_t point)
{
    return (g != NULL && point < g->n_tugs) ? g->tugs[point].name : NULL;
}

scm_status scm_graphic_tug_point_index(const scm_graphic *g, const char *name,
                                       size_t *point, scm_error *err)
{
    static const char fn[] = "scm_graphic_tug_point_index";
    size_t i;
    SCM__CHECK_PARAM(err, fn, g, "graphic");
    SCM__CHECK_ARG(err, fn, name);
    SCM__CHECK_ARG(err, fn, point);
    for (i = 0; i < g->n_tugs; i++)
        if (strcmp(g->tugs[i].name, name) == 0) {
            *point = i;
            return scm__ok(err);
        }
    return scm__fail(err, SCM_ERR_UNKNOWN_NAME, "no tug point named '%s'", name);
}

/* ---- frame names ------------------------------------------------------- */

scm_status scm_graphic_name_frame(scm_graphic *g, size_t frame, const char *name,
                                  scm_error *err)
{
    static const char fn[] = "scm_graphic_name_frame";
    size_t i;
    char *copy;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, g, "graphic");
    if (frame == 0 || frame >= g->n_frames)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: frame %zu is not an added frame (1 "
                         "to %zu)", fn, frame, g->n_frames - 1);
    st = scm__check_name(name, "frame", g->n_frames, fn, err);
    if (st != SCM_OK)
        return st;
    for (i = 0; i < g->n_frames; i++)
        if (i != frame && strcmp(scm_graphic_frame_name(g, i) ? scm_graphic_frame_name(g, i)
                                                              : "", name) == 0)
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: frame %zu is already named "
                             "'%s'", fn, i, name);
    copy = scm__strdup(&g->alloc, name);
    if (copy == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    scm__free(&g->alloc, g->frames[frame].name);
    g->frames[frame].name = copy;
    return scm__ok(err);
}

const char *scm_graphic_frame_name(const scm_graphic *g, size_t frame)
{
    if (g == NULL || frame >= g->n_frames)
        return NULL;
    return frame == 0 ? "root" : g->frames[frame].name;
}

scm_status scm_graphic_frame_index(const scm_graphic *g, const char *name, size_t *frame,
                                   scm_error *err)
{
    static const char fn[] = "scm_graphic_frame_index";
    size_t i;
    SCM__CHECK_PARAM(err, fn, g, "graphic");
    SCM__CHECK_ARG(err, fn, name);
    SCM__CHECK_ARG(err, fn, frame);
    for (i = 0; i < g->n_frames; i++)
        if (scm_graphic_frame_name(g, i) && strcmp(scm_graphic_frame_name(g, i), name) == 0) {
            *frame = i;
            return scm__ok(err);
        }
    return scm__fail(err, SCM_ERR_UNKNOWN_NAME, "no frame named '%s'", name);
}

/* ---- display lists ----------------------------------------------------- */

typedef struct ditem {
    scm_item_kind kind;
    size_t path, op_start, n_ops, point_start, n_points;
    size_t model, nest_start, n_nest; /* where it came from (scm_display_item) */
    scm_fill_rule fill_rule;
    double miter_limit, dash_offset;
    size_t dash_start, n_dashes;
    size_t gradient[2]; /* fill, stroke: index into the list's gradients, or SCM__NONE */
    int fill, stroke;
    double fill_rgba[4], stroke_rgba[4], stroke_width, opacity;
    scm_line_join join;
    scm_line_cap cap;
} ditem;

struct scm_display_list {
    scm_allocator alloc;
    ditem *items;
    size_t n_items, items_cap;
    scm_path_op *ops;
    size_t n_ops, ops_cap;
    double *points; /* x, y */
    size_t n_points, points_cap; /* in doubles */
    size_t *nest;   /* per path, the instances it is nested in */
    size_t n_nest, nest_cap;
    double *dashes; /* per path, its dash lengths */
    size_t n_dashes, dashes_cap;
    scm_display_gradient *gradients;
    size_t n_gradients, gradients_cap;
    double *frames; /* world transforms, a stack over nesting levels */
    size_t n_frames, frames_cap; /* in doubles */
    double *config; /* scm_instance_render's configuration */
    size_t config_cap;
    int32_t *order;
    size_t order_cap;
};

scm_status scm_display_list_create(const scm_allocator *allocator, scm_display_list **out,
                                   scm_error *err)
{
    static const char fn[] = "scm_display_list_create";
    scm_allocator alloc;
    scm_display_list *dl;
    scm_status st;
    SCM__CHECK_ARG(err, fn, out);
    st = scm__allocator_init(&alloc, allocator, fn, err);
    if (st != SCM_OK)
        return st;
    dl = scm__calloc(&alloc, 1, sizeof *dl);
    if (dl == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    dl->alloc = alloc;
    *out = dl;
    return scm__ok(err);
}

void scm_display_list_destroy(scm_display_list *dl)
{
    scm_allocator a;
    if (dl == NULL)
        return;
    a = dl->alloc;
    scm__free(&a, dl->items);
    scm__free(&a, dl->ops);
    scm__free(&a, dl->points);
    scm__free(&a, dl->frames);
    scm__free(&a, dl->config);
    scm__free(&a, dl->order);
    scm__free(&a, dl->nest);
    scm__free(&a, dl->dashes);
    scm__free(&a, dl->gradients);
    scm__free(&a, dl);
}

/* Ensures room for n more elements; 0 when memory runs out. */
static int reserve(const scm_allocator *a, void **array, size_t *cap, size_t count,
                   size_t n, size_t elem)
{
    while (count + n > *cap)
        if (!scm__grow(a, array, cap, *cap, elem))
            return 0;
    return 1;
}

static double clamp01(double v) { return v < 0 ? 0 : (v > 1 ? 1 : v); }

typedef struct render_ctx {
    scm_display_list *dl;
    scm_error *err;
    size_t nest[SCM__MAX_NEST]; /* the instances being rendered, outermost first */
    size_t depth;
} render_ctx;

static scm_status out_of_memory(render_ctx *rc)
{
    return scm__fail(rc->err, SCM_ERR_NO_MEMORY, "scm_graphic_render: out of memory");
}

static scm_status emit_marker(render_ctx *rc, scm_item_kind kind, double opacity)
{
    scm_display_list *dl = rc->dl;
    ditem *it;
    if (!reserve(&dl->alloc, (void **)&dl->items, &dl->items_cap, dl->n_items, 1,
                 sizeof *dl->items))
        return out_of_memory(rc);
    it = &dl->items[dl->n_items++];
    memset(it, 0, sizeof *it);
    it->kind = kind;
    it->model = SCM_NO_MODEL;
    it->gradient[0] = it->gradient[1] = SCM__NONE;
    it->opacity = clamp01(opacity);
    return SCM_OK;
}

/* A gradient resolved for drawing: its points through its frame's world
 * transform, its stops' numbers clamped, offsets kept in order. */
static void resolve_gradient(const gnest *ctx, const scm_gradient_def *gd, const double *world,
                             scm_display_gradient *out)
{
    const double *t = world + 6 * gd->frame;
    double v[6], scale = sqrt(fabs(t[0] * t[3] - t[1] * t[2]));
    int64_t key;
    size_t i, k;
    for (i = 0; i < 6; i++)
        v[i] = scm__resolve(ctx, gd->points[i], &key);
    out->kind = gd->kind;
    out->extend = gd->extend;
    memset(out->points, 0, sizeof out->points);
    scm__affine_apply(t, v[0], v[1], out->points);
    if (gd->kind == SCM_GRADIENT_LINEAR) {
        scm__affine_apply(t, v[2], v[3], out->points + 2);
    } else { /* centre, radius, focus, focal radius */
        out->points[2] = fabs(v[2]) * scale;
        scm__affine_apply(t, v[3], v[4], out->points + 3);
        out->points[5] = fabs(v[5]) * scale;
    }
    out->n_stops = gd->n_stops;
    for (i = 0; i < gd->n_stops; i++) {
        for (k = 0; k < 5; k++)
            out->stops[i][k] = clamp01(scm__resolve(ctx, gd->stops[i][k], &key));
        if (i > 0 && out->stops[i][0] < out->stops[i - 1][0])
            out->stops[i][0] = out->stops[i - 1][0];
    }
}

/* The paint fields of a path's item: fill rule, miter limit, dashes (room
 * reserved), gradients (room for two reserved). */
static void emit_paint(scm_display_list *dl, ditem *it, const gnest *ctx, const gpath *p,
                       const double *world)
{
    int64_t key;
    size_t i, k;
    double total = 0;
    it->fill_rule = p->fill_rule;
    it->miter_limit = scm__resolve(ctx, p->miter_limit, &key);
    if (!(it->miter_limit >= 1))
        it->miter_limit = 1;
    it->dash_offset = scm__resolve(ctx, p->dash_offset, &key);
    it->dash_start = dl->n_dashes;
    for (i = 0; i < p->n_dashes; i++) {
        double len = scm__resolve(ctx, p->dashes[i], &key);
        dl->dashes[dl->n_dashes + i] = len > 0 ? len : 0;
        total += dl->dashes[dl->n_dashes + i];
    }
    it->n_dashes = total > 0 ? p->n_dashes : 0; /* all 0: solid */
    dl->n_dashes += it->n_dashes;
    for (k = 0; k < 2; k++) {
        it->gradient[k] = SCM__NONE;
        if (p->gradient[k] == NULL)
            continue;
        resolve_gradient(ctx, p->gradient[k], world, &dl->gradients[dl->n_gradients]);
        it->gradient[k] = dl->n_gradients++;
    }
}

static scm_status emit_path(render_ctx *rc, const gnest *ctx, size_t index,
                            const double *world)
{
    scm_display_list *dl = rc->dl;
    const gpath *p = &ctx->graphic->paths[index];
    ditem *it;
    int64_t key;
    size_t i;
    if (!reserve(&dl->alloc, (void **)&dl->items, &dl->items_cap, dl->n_items, 1,
                 sizeof *dl->items) ||
        !reserve(&dl->alloc, (void **)&dl->ops, &dl->ops_cap, dl->n_ops, p->n_ops,
                 sizeof *dl->ops) ||
        !reserve(&dl->alloc, (void **)&dl->points, &dl->points_cap, dl->n_points,
                 2 * p->n_points, sizeof(double)) ||
        !reserve(&dl->alloc, (void **)&dl->nest, &dl->nest_cap, dl->n_nest, rc->depth,
                 sizeof *dl->nest) ||
        !reserve(&dl->alloc, (void **)&dl->dashes, &dl->dashes_cap, dl->n_dashes, p->n_dashes,
                 sizeof *dl->dashes) ||
        !reserve(&dl->alloc, (void **)&dl->gradients, &dl->gradients_cap, dl->n_gradients, 2,
                 sizeof *dl->gradients))
        return out_of_memory(rc);
    it = &dl->items[dl->n_items++];
    it->kind = SCM_ITEM_PATH;
    it->path = index;
    it->model = SCM_NO_MODEL;
    it->nest_start = dl->n_nest;
    it->n_nest = rc->depth;
    if (rc->depth > 0)
        memcpy(dl->nest + dl->n_nest, rc->nest, rc->depth * sizeof *rc->nest);
    dl->n_nest += rc->depth;
    it->op_start = dl->n_ops;
    it->n_ops = p->n_ops;
    it->point_start = dl->n_points;
    it->n_points = p->n_points;
    memcpy(dl->ops + dl->n_ops, p->ops, p->n_ops * sizeof *p->ops);
    dl->n_ops += p->n_ops;
    for (i = 0; i < p->n_points; i++) {
        double x = scm__resolve(ctx, p->points[2 * i], &key);
        double y = scm__resolve(ctx, p->points[2 * i + 1], &key);
        scm__affine_apply(world + 6 * p->frames[i], x, y, dl->points + dl->n_points);
        dl->n_points += 2;
    }
    it->fill = p->fill;
    it->stroke = p->stroke;
    for (i = 0; i < 4; i++) {
        it->fill_rgba[i] = clamp01(scm__resolve(ctx, p->fill_rgba[i], &key));
        it->stroke_rgba[i] = clamp01(scm__resolve(ctx, p->stroke_rgba[i], &key));
    }
    it->stroke_width = scm__resolve(ctx, p->stroke_width, &key);
    if (it->stroke_width < 0)
        it->stroke_width = 0;
    it->opacity = clamp01(scm__resolve(ctx, p->opacity, &key));
    it->join = p->join;
    it->cap = p->cap;
    emit_paint(dl, it, ctx, p, world);
    return SCM_OK;
}

/* Renders ctx's graphic whose root frame has world transform root, its
 * top-level items in `order` (NULL: document order). */
static scm_status render_graphic(render_ctx *rc, const gnest *ctx, const double *root,
                                 const int32_t *order)
{
    scm_display_list *dl = rc->dl;
    const scm_graphic *g = ctx->graphic;
    size_t base = dl->n_frames, f, k;
    scm_status st = SCM_OK;
    double *world;
    if (!reserve(&dl->alloc, (void **)&dl->frames, &dl->frames_cap, dl->n_frames,
                 6 * g->n_frames, sizeof(double)))
        return out_of_memory(rc);
    dl->n_frames += 6 * g->n_frames;
    world = dl->frames + base;
    memcpy(world, root, 6 * sizeof(double));
    for (f = 1; f < g->n_frames; f++) { /* parents come before children */
        const gframe *fr = &g->frames[f];
        double v[6];
        int64_t key;
        for (k = 0; k < fr->n_params; k++)
            v[k] = scm__resolve(ctx, fr->params[k], &key);
        scm__frame_world(fr, v, world + 6 * fr->parent, world + 6 * f);
    }
    for (k = 0; k < g->n_items && st == SCM_OK; k++) {
        const gitem *item = &g->items[order ? (size_t)order[k] : k];
        int64_t key;
        if (item->kind == GITEM_PATH) {
            st = emit_path(rc, ctx, item->index, world);
        } else if (item->kind == GITEM_GROUP) {
            const ggroup *gr = &g->groups[item->index];
            size_t j;
            st = emit_marker(rc, SCM_ITEM_GROUP_BEGIN, scm__resolve(ctx, gr->opacity, &key));
            for (j = 0; j < gr->n_paths && st == SCM_OK; j++)
                st = emit_path(rc, ctx, gr->paths[j], world);
            if (st == SCM_OK)
                st = emit_marker(rc, SCM_ITEM_GROUP_END, 1.0);
        } else {
            const ginstance *in = &g->instances[item->index];
            gnest inner;
            double at[6];
            inner.graphic = in->child;
            inner.bind = in->bind;
            inner.outer = ctx;
            inner.values = ctx->values;
            memcpy(at, world + 6 * in->frame, sizeof at); /* the stack may move */
            rc->nest[rc->depth++] = order ? (size_t)order[k] : k;
            st = render_graphic(rc, &inner, at, NULL);
            rc->depth--;
            world = dl->frames + base;
        }
    }
    dl->n_frames = base;
    return st;
}

scm_status scm_graphic_render(const scm_graphic *g, const double *config, size_t n,
                              const int32_t *order, size_t n_order, scm_display_list *dl,
                              scm_error *err)
{
    static const char fn[] = "scm_graphic_render";
    static const double identity[6] = {1, 0, 0, 1, 0, 0};
    unsigned char seen_small[256];
    render_ctx rc;
    gvalues values;
    gnest top;
    size_t i;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, g, "graphic");
    SCM__CHECK_PARAM(err, fn, dl, "list");
    if (g->n_params > 0)
        SCM__CHECK_ARG(err, fn, config);
    if (n != g->n_params)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the graphic reads %zu parameters, %zu "
                         "given", fn, g->n_params, n);
    for (i = 0; i < n; i++)
        if (!isfinite(config[i]))
            return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: config[%zu] is %g", fn, i,
                             config[i]);
    if (order != NULL) {
        /* A permutation: each item once. Checked pairwise beyond 256 items
         * to need no memory. */
        if (n_order != g->n_items)
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: the order has %zu entries, "
                             "the graphic %zu items", fn, n_order, g->n_items);
        memset(seen_small, 0, sizeof seen_small);
        for (i = 0; i < n_order; i++) {
            size_t j;
            if (order[i] < 0 || (size_t)order[i] >= g->n_items)
                return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: order[%zu] = %ld is "
                                 "not an item (0 to %zu)", fn, i, (long)order[i],
                                 g->n_items - 1);
            if (g->n_items <= sizeof seen_small) {
                if (seen_small[order[i]]++)
                    return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: item %ld appears "
                                     "twice in the order", fn, (long)order[i]);
            } else {
                for (j = 0; j < i; j++)
                    if (order[j] == order[i])
                        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: item %ld "
                                         "appears twice in the order", fn, (long)order[i]);
            }
        }
    }
    dl->n_items = dl->n_ops = dl->n_points = dl->n_frames = dl->n_nest = 0;
    dl->n_dashes = dl->n_gradients = 0;
    memset(&values, 0, sizeof values);
    values.dense = config;
    top.graphic = g;
    top.bind = NULL;
    top.outer = NULL;
    top.values = &values;
    rc.dl = dl;
    rc.err = err;
    rc.depth = 0;
    st = render_graphic(&rc, &top, identity, order);
    if (st != SCM_OK) {
        dl->n_items = dl->n_ops = dl->n_points = 0; /* no half list */
        return st;
    }
    return scm__ok(err);
}

scm_status scm_instance_render(const scm_instance *inst, const scm_graphic *g,
                               scm_display_list *dl, scm_error *err)
{
    static const char fn[] = "scm_instance_render";
    const scm_model *m;
    size_t P, D;
    int use_order;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, inst, "instance");
    SCM__CHECK_PARAM(err, fn, g, "graphic");
    SCM__CHECK_PARAM(err, fn, dl, "list");
    m = scm_instance_model(inst);
    P = scm_model_param_count(m);
    D = scm_model_discrete_count(m);
    if (g->n_params != P)
        return scm__fail(err, SCM_ERR_MISMATCH, "%s: the graphic reads %zu parameters, the "
                         "model has %zu", fn, g->n_params, P);
    use_order = D > 0 && D == g->n_items;
    if (!reserve(&dl->alloc, (void **)&dl->config, &dl->config_cap, 0, P, sizeof(double)) ||
        (use_order &&
         !reserve(&dl->alloc, (void **)&dl->order, &dl->order_cap, 0, D, sizeof(int32_t))))
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    st = scm_instance_eval(inst, dl->config, P, err);
    if (st == SCM_OK && use_order)
        st = scm_model_discrete(m, scm_instance_state(inst), dl->order, D, err);
    if (st == SCM_OK)
        st = scm_graphic_render(g, dl->config, P, use_order ? dl->order : NULL,
                                use_order ? D : 0, dl, err);
    return scm__within(err, st, fn);
}

scm_display_item scm_display_item_init(void)
{
    scm_display_item it;
    memset(&it, 0, sizeof it);
    it.struct_size = sizeof it;
    it.model = SCM_NO_MODEL;
    return it;
}

size_t scm_display_list_count(const scm_display_list *dl) { return dl ? dl->n_items : 0; }

scm_status scm_display_list_item(const scm_display_list *dl, size_t index,
                                 scm_display_item *item, scm_error *err)
{
    static const char fn[] = "scm_display_list_item";
    scm_display_item full;
    const ditem *d;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, dl, "list");
    SCM__CHECK_ARG(err, fn, item);
    st = scm__check_def(item->struct_size, sizeof(size_t), sizeof *item, fn, err);
    if (st != SCM_OK)
        return st;
    if (index >= dl->n_items)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: item %zu is out of range (%zu "
                         "items)", fn, index, dl->n_items);
    d = &dl->items[index];
    full = scm_display_item_init();
    full.kind = d->kind;
    full.path = d->path;
    full.n_ops = d->n_ops;
    full.ops = d->n_ops ? dl->ops + d->op_start : NULL;
    full.n_points = d->n_points;
    full.points = d->n_points ? dl->points + d->point_start : NULL;
    full.fill = d->fill;
    full.stroke = d->stroke;
    memcpy(full.fill_rgba, d->fill_rgba, sizeof full.fill_rgba);
    memcpy(full.stroke_rgba, d->stroke_rgba, sizeof full.stroke_rgba);
    full.stroke_width = d->stroke_width;
    full.join = d->join;
    full.cap = d->cap;
    full.opacity = d->opacity;
    full.model = d->model;
    full.n_nesting = d->n_nest;
    full.nesting = d->n_nest ? dl->nest + d->nest_start : NULL;
    full.fill_rule = d->fill_rule;
    full.miter_limit = d->kind == SCM_ITEM_PATH ? d->miter_limit : SCM_MITER_LIMIT;
    full.n_dashes = d->n_dashes;
    full.dashes = d->n_dashes ? dl->dashes + d->dash_start : NULL;
    full.dash_offset = d->dash_offset;
    full.fill_gradient = d->gradient[0] != SCM__NONE ? dl->gradients + d->gradient[0] : NULL;
    full.stroke_gradient = d->gradient[1] != SCM__NONE ? dl->gradients + d->gradient[1] : NULL;
    scm__def_write(item, &full, sizeof full, fn, err); /* as much as the caller's holds */
    return scm__ok(err);
}

scm_status scm_display_list_bounds(const scm_display_list *dl, double box[4],
                                   scm_error *err)
{
    static const char fn[] = "scm_display_list_bounds";
    size_t i, j;
    int any = 0;
    SCM__CHECK_PARAM(err, fn, dl, "list");
    SCM__CHECK_ARG(err, fn, box);
    for (i = 0; i < dl->n_items; i++) {
        const ditem *d = &dl->items[i];
        double grow = d->stroke ? d->stroke_width / 2 : 0.0;
        for (j = 0; j < d->n_points; j++) {
            const double *p = dl->points + d->point_start + 2 * j;
            if (!any) {
                box[0] = box[2] = p[0];
                box[1] = box[3] = p[1];
                any = 1;
            }
            box[0] = p[0] - grow < box[0] ? p[0] - grow : box[0];
            box[1] = p[1] - grow < box[1] ? p[1] - grow : box[1];
            box[2] = p[0] + grow > box[2] ? p[0] + grow : box[2];
            box[3] = p[1] + grow > box[3] ? p[1] + grow : box[3];
        }
    }
    if (!any)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the display list has no points", fn);
    return scm__ok(err);
}

scm_status scm_display_list_fit(const scm_display_list *dl, double width, double height,
                                double margin, double view[6], scm_error *err)
{
    static const char fn[] = "scm_display_list_fit";
    double box[4], bw, bh, s;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, dl, "list");
    SCM__CHECK_ARG(err, fn, view);
    if (!(width > 0 && height > 0 && width < 1e9 && height < 1e9))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: size %g x %g is not positive "
                         "and finite", fn, width, height);
    if (!(margin >= 0) || 2 * margin >= width || 2 * margin >= height)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: margin %g does not fit %g x %g",
                         fn, margin, width, height);
    if ((st = scm_display_list_bounds(dl, box, err)) != SCM_OK)
        return scm__within(err, st, fn);
    bw = box[2] - box[0] > 0 ? box[2] - box[0] : 1;
    bh = box[3] - box[1] > 0 ? box[3] - box[1] : 1;
    s = fmin((width - 2 * margin) / bw, (height - 2 * margin) / bh);
    view[0] = view[3] = s;
    view[1] = view[2] = 0;
    view[4] = width / 2 - s * (box[0] + box[2]) / 2;
    view[5] = height / 2 - s * (box[1] + box[3]) / 2;
    return scm__ok(err);
}

scm_status scm_display_list_append(scm_display_list *dst, const scm_display_list *src,
                                   const double *transform, scm_error *err)
{
    static const char fn[] = "scm_display_list_append";
    static const double identity[6] = {1, 0, 0, 1, 0, 0};
    size_t i;
    SCM__CHECK_ARG(err, fn, dst);
    SCM__CHECK_ARG(err, fn, src);
    if (dst == src)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: dst and src are the same list",
                         fn);
    for (i = 0; transform != NULL && i < 6; i++)
        if (!isfinite(transform[i]))
            return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: transform[%zu] is %g", fn, i,
                             transform[i]);
    {
        scm_status st = scm__display_list_append(dst, src, transform ? transform : identity,
                                                 SCM_NO_MODEL, err);
        return st == SCM_OK ? scm__ok(err) : scm__fail(err, st, "%s: out of memory", fn);
    }
}

const scm_allocator *scm__display_list_allocator(const scm_display_list *dl)
{
    return &dl->alloc;
}

/* A drawn gradient moved by t (radii by its scale, as resolve_gradient). */
static void transform_gradient(const scm_display_gradient *in, const double *t,
                               scm_display_gradient *out)
{
    double scale = sqrt(fabs(t[0] * t[3] - t[1] * t[2]));
    *out = *in;
    scm__affine_apply(t, in->points[0], in->points[1], out->points);
    if (in->kind == SCM_GRADIENT_LINEAR) {
        scm__affine_apply(t, in->points[2], in->points[3], out->points + 2);
    } else {
        out->points[2] = in->points[2] * scale;
        scm__affine_apply(t, in->points[3], in->points[4], out->points + 3);
        out->points[5] = in->points[5] * scale;
    }
}

scm_status scm__display_list_append(scm_display_list *dst, const scm_display_list *src,
                                    const double *t, size_t model, scm_error *err)
{
    size_t i, k, op0, pt0, it0, nest0;
    if (src == NULL) { /* start over */
        dst->n_items = dst->n_ops = dst->n_points = dst->n_nest = 0;
        dst->n_dashes = dst->n_gradients = 0;
        return SCM_OK;
    }
    if (!reserve(&dst->alloc, (void **)&dst->items, &dst->items_cap, dst->n_items,
                 src->n_items, sizeof *dst->items) ||
        !reserve(&dst->alloc, (void **)&dst->ops, &dst->ops_cap, dst->n_ops, src->n_ops,
                 sizeof *dst->ops) ||
        !reserve(&dst->alloc, (void **)&dst->points, &dst->points_cap, dst->n_points,
                 src->n_points, sizeof(double)) ||
        !reserve(&dst->alloc, (void **)&dst->nest, &dst->nest_cap, dst->n_nest, src->n_nest,
                 sizeof *dst->nest) ||
        !reserve(&dst->alloc, (void **)&dst->dashes, &dst->dashes_cap, dst->n_dashes,
                 src->n_dashes, sizeof *dst->dashes) ||
        !reserve(&dst->alloc, (void **)&dst->gradients, &dst->gradients_cap,
                 dst->n_gradients, src->n_gradients, sizeof *dst->gradients))
        return scm__fail(err, SCM_ERR_NO_MEMORY, "scm_scene_render: out of memory");
    op0 = dst->n_ops;
    pt0 = dst->n_points;
    it0 = dst->n_items;
    nest0 = dst->n_nest;
    if (src->n_ops > 0) /* an empty list may have no buffers: memcpy(NULL) is undefined */
        memcpy(dst->ops + op0, src->ops, src->n_ops * sizeof *src->ops);
    if (src->n_nest > 0)
        memcpy(dst->nest + nest0, src->nest, src->n_nest * sizeof *src->nest);
    if (src->n_dashes > 0)
        memcpy(dst->dashes + dst->n_dashes, src->dashes, src->n_dashes * sizeof *src->dashes);
    for (i = 0; i < src->n_gradients; i++) /* their points through t too */
        transform_gradient(&src->gradients[i], t, &dst->gradients[dst->n_gradients + i]);
    for (i = 0; i < src->n_points; i += 2)
        scm__affine_apply(t, src->points[i], src->points[i + 1], dst->points + pt0 + i);
    for (i = 0; i < src->n_items; i++) {
        ditem *d = &dst->items[it0 + i];
        *d = src->items[i];
        d->op_start += op0;
        d->point_start += pt0;
        d->nest_start += nest0;
        d->dash_start += dst->n_dashes;
        for (k = 0; k < 2; k++)
            if (d->gradient[k] != SCM__NONE)
                d->gradient[k] += dst->n_gradients;
        if (model != SCM_NO_MODEL)
            d->model = model;
    }
    dst->n_dashes += src->n_dashes;
    dst->n_gradients += src->n_gradients;
    dst->n_ops += src->n_ops;
    dst->n_points += src->n_points;
    dst->n_nest += src->n_nest;
    dst->n_items += src->n_items;
    return SCM_OK;
}
