/* scm_js.c: the WebAssembly module's interface for bindings/js/scm.mjs.
 *
 * JavaScript cannot read the library's structs without mirroring their
 * layout, so every call here takes plain numbers and UTF-8 strings and
 * returns one JSON text (malloc'd; the caller frees it with scm_js_free):
 *   {"ok": true, ...}   or   {"ok": false, "status": "SCM_ERR_...", "message": "..."}
 * The scene itself stays in the module's memory; a handle is the address of
 * its scm_file. Doubles are written with 17 significant digits, so a state
 * read here is the state in memory, bit for bit. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>
#include <scm/scm.h>
#include <scm/scm_clip.h>
#include <scm/scm_file.h>

#include "../../src/memory_sink.h"

#define SCM_JS_EXPORT __attribute__((visibility("default")))

/* ---- memory and results --------------------------------------------- */

SCM_JS_EXPORT void *scm_js_alloc(size_t n) { return malloc(n ? n : 1); }
SCM_JS_EXPORT void scm_js_free(void *p) { free(p); }

/* The text of v (consumed), or a fixed refusal when memory ran out. */
static char *dump(json_t *v)
{
    /* Into malloc's memory (json_dumps' would come from libscm's hooks on
     * jansson, which free() cannot release): measure, then write. */
    const size_t flags = JSON_COMPACT | JSON_REAL_PRECISION(17);
    size_t size = v ? json_dumpb(v, NULL, 0, flags) : 0;
    char *text = size ? malloc(size + 1) : NULL;
    if (text != NULL && json_dumpb(v, text, size, flags) == size)
        text[size] = '\0';
    else {
        free(text);
        text = NULL;
    }
    json_decref(v);
    if (text == NULL) {
        static const char oom[] =
            "{\"ok\":false,\"status\":\"SCM_ERR_NO_MEMORY\",\"message\":\"out of memory\"}";
        text = malloc(sizeof oom);
        if (text)
            memcpy(text, oom, sizeof oom);
    }
    return text;
}

static char *failed(const scm_error *err)
{
    return dump(json_pack("{s:b,s:s,s:s}", "ok", 0, "status", scm_status_name(err->status),
                          "message", err->message));
}

static char *refused(scm_status status, const char *message)
{
    scm_error err;
    err.status = status;
    strncpy(err.message, message, sizeof err.message - 1);
    err.message[sizeof err.message - 1] = '\0';
    return failed(&err);
}

/* {"ok": true} with the members of extra (consumed) added; a NULL extra
 * is what a failed json_pack returns, so it means out of memory. */
static char *ok(json_t *extra)
{
    json_t *v = extra ? json_pack("{s:b}", "ok", 1) : NULL;
    if (v && json_object_update(v, extra) != 0) {
        json_decref(v);
        v = NULL;
    }
    json_decref(extra);
    return dump(v);
}

static char *ok_empty(void) { return ok(json_object()); }

/* Appends v (consumed) to a; 0 when either is missing (out of memory), so
 * that a result is never silently short. */
static int push(json_t *a, json_t *v)
{
    if (a == NULL || v == NULL || json_array_append_new(a, v) != 0) {
        if (a == NULL)
            json_decref(v);
        return 0;
    }
    return 1;
}

static json_t *doubles(const double *x, size_t n)
{
    json_t *a = json_array();
    size_t i;
    for (i = 0; a && i < n; i++)
        if (!push(a, json_real(x[i]))) {
            json_decref(a);
            return NULL;
        }
    return a;
}

static json_t *sizes(const size_t *x, size_t n)
{
    json_t *a = json_array();
    size_t i;
    for (i = 0; a && i < n; i++)
        if (!push(a, json_integer((json_int_t)x[i]))) {
            json_decref(a);
            return NULL;
        }
    return a;
}

static scm_scene *scene_of(scm_file *f) { return f ? scm_file_scene(f) : NULL; }

/* ---- loading and saving --------------------------------------------- */

SCM_JS_EXPORT char *scm_js_load(const char *text, size_t length, const char *name)
{
    scm_file *f = NULL;
    scm_error err;
    if (scm_file_load_buffer(NULL, text, length, name, &f, &err) != SCM_OK)
        return failed(&err);
    return ok(json_pack("{s:I}", "handle", (json_int_t)(uintptr_t)f));
}

SCM_JS_EXPORT void scm_js_destroy(scm_file *f) { scm_file_destroy(f); }

SCM_JS_EXPORT char *scm_js_save(scm_file *f)
{
    memory_sink b = {NULL, 0, 0};
    scm_error err;
    char *result;
    if (scm_file_write(f, memory_sink_write, &b, &err) != SCM_OK) {
        free(b.data);
        return failed(&err);
    }
    result = ok(json_pack("{s:s#}", "text", b.data ? b.data : "", b.len));
    free(b.data);
    return result;
}

/* ---- what the scene is made of --------------------------------------- */

static json_t *factor_info(const scm_scene *sc, size_t f)
{
    const scm_complex *c = scm_scene_factor_complex(sc, f);
    size_t n = scm_complex_symbol_count(c), i, s;
    double (*pos)[2] = calloc(n + 1, sizeof *pos);
    json_t *symbols = json_array(), *simplices = json_array(), *layout = json_array();
    json_t *v = NULL;
    int good = pos != NULL;
    if (good && scm_complex_layout(c, &pos[0][0], 2 * n, NULL) != SCM_OK)
        good = 0;
    if (good) {
        for (i = 0; i < n; i++)
            good &= push(symbols, json_string(scm_complex_symbol_name(c, i))) &
                    push(layout, doubles(pos[i], 2));
        for (s = 0; s < scm_complex_simplex_count(c); s++) {
            size_t size;
            const size_t *sym = scm_complex_simplex_symbols(c, s, &size);
            good &= push(simplices, sizes(sym, size));
        }
    }
    if (good)
        v = json_pack("{s:s,s:O,s:O,s:O}", "name", scm_scene_factor_name(sc, f), "symbols",
                      symbols, "simplices", simplices, "layout", layout);
    json_decref(symbols);
    json_decref(simplices);
    json_decref(layout);
    free(pos);
    return v;
}

SCM_JS_EXPORT char *scm_js_info(scm_file *f)
{
    scm_scene *sc = scene_of(f);
    json_t *factors = json_array(), *models = json_array(), *points = json_array();
    json_t *behaviors = json_array(), *clips = json_array();
    size_t i, model;
    int good = 1;
    if (sc == NULL)
        return refused(SCM_ERR_INVALID_ARGUMENT, "scm_js_info: no scene");
    for (i = 0; i < scm_scene_factor_count(sc); i++)
        good &= push(factors, factor_info(sc, i));
    for (i = 0; i < scm_scene_model_count(sc); i++)
        good &= push(models, json_string(scm_scene_model_name(sc, i)));
    for (i = 0; i < scm_scene_tug_point_count(sc); i++)
        good &= scm_scene_tug_point_model(sc, i, &model, NULL) == SCM_OK &&
                push(points, json_pack("{s:s,s:s}", "name", scm_scene_tug_point_name(sc, i),
                                       "model", scm_scene_model_name(sc, model)));
    for (i = 0; scm_file_behavior_name(f, i) != NULL; i++)
        good &= push(behaviors, json_string(scm_file_behavior_name(f, i)));
    for (i = 0; i < scm_file_clip_count(f); i++)
        good &= push(clips, json_string(scm_file_clip_name(f, i)));
    if (!good) {
        json_decref(factors);
        json_decref(models);
        json_decref(points);
        json_decref(behaviors);
        json_decref(clips);
        return refused(SCM_ERR_NO_MEMORY, "scm_js_info: out of memory");
    }
    return ok(json_pack("{s:o,s:o,s:o,s:o,s:o}", "factors", factors, "models", models,
                        "tug_points", points, "behaviors", behaviors, "clips", clips));
}

/* ---- the state ------------------------------------------------------- */

SCM_JS_EXPORT char *scm_js_state(scm_file *f)
{
    scm_scene *sc = scene_of(f);
    json_t *factors = json_array();
    char *spec = NULL;
    size_t length = 0, i;
    scm_error err;
    char *result;
    if (sc == NULL)
        return refused(SCM_ERR_INVALID_ARGUMENT, "scm_js_state: no scene");
    if (scm_scene_get_spec(sc, NULL, 0, &length, &err) != SCM_OK)
        return failed(&err);
    spec = malloc(length + 1);
    if (spec == NULL || factors == NULL ||
        scm_scene_get_spec(sc, spec, length + 1, NULL, &err) != SCM_OK) {
        free(spec);
        json_decref(factors);
        return spec ? failed(&err) : refused(SCM_ERR_NO_MEMORY, "out of memory");
    }
    for (i = 0; i < scm_scene_factor_count(sc); i++) {
        size_t n = scm_complex_symbol_count(scm_scene_factor_complex(sc, i)), simplex;
        double *w = calloc(n + 1, sizeof *w);
        int good = w != NULL && scm_scene_get_factor(sc, i, &simplex, w, n, &err) == SCM_OK &&
                   push(factors, json_pack("{s:I,s:o}", "simplex", (json_int_t)simplex,
                                           "weights", doubles(w, n)));
        free(w);
        if (!good) {
            free(spec);
            json_decref(factors);
            return refused(SCM_ERR_NO_MEMORY, "scm_js_state: out of memory");
        }
    }
    result = ok(json_pack("{s:s,s:f,s:o}", "spec", spec, "time", scm_scene_time(sc), "factors",
                          factors));
    free(spec);
    return result;
}

SCM_JS_EXPORT char *scm_js_set_spec(scm_file *f, const char *spec)
{
    scm_error err;
    if (scm_scene_set_spec(scene_of(f), spec, &err) != SCM_OK)
        return failed(&err);
    return ok_empty();
}

SCM_JS_EXPORT char *scm_js_step(scm_file *f, double dt)
{
    scm_error err;
    if (scm_scene_step(scene_of(f), dt, &err) != SCM_OK)
        return failed(&err);
    return ok_empty();
}

/* Plays the file's clip from now, looping or holding its last key. */
SCM_JS_EXPORT char *scm_js_play_clip(scm_file *f, const char *name, int loop)
{
    scm_scene *sc = scene_of(f);
    size_t c, player;
    scm_error err;
    if (scm_file_clip_index(f, name, &c, &err) != SCM_OK ||
        scm_scene_play_clip(sc, scm_file_clip(f, c), NULL, NULL, scm_scene_time(sc), loop != 0,
                            &player, &err) != SCM_OK)
        return failed(&err);
    return ok(json_pack("{s:I}", "player", (json_int_t)player));
}

/* ---- tugging ---------------------------------------------------------- */

SCM_JS_EXPORT char *scm_js_tug_positions(scm_file *f)
{
    scm_scene *sc = scene_of(f);
    json_t *points = json_array();
    size_t i;
    scm_error err;
    for (i = 0; sc && i < scm_scene_tug_point_count(sc); i++) {
        double xy[2];
        if (scm_scene_tug_point_position(sc, i, xy, &err) != SCM_OK) {
            json_decref(points);
            return failed(&err);
        }
        if (!push(points, doubles(xy, 2))) {
            json_decref(points);
            return refused(SCM_ERR_NO_MEMORY, "scm_js_tug_positions: out of memory");
        }
    }
    return ok(json_pack("{s:o}", "points", points));
}

/* locked: factor names separated by newlines ("" for none). */
SCM_JS_EXPORT char *scm_js_tug(scm_file *f, const char *point, double x, double y,
                               const char *locked)
{
    scm_scene *sc = scene_of(f);
    size_t p, extra[SCM_MAX_FACTORS], n_extra = 0;
    double goal[2];
    scm_tug_report r = scm_tug_report_init();
    scm_error err;
    const char *at = locked;
    goal[0] = x;
    goal[1] = y;
    if (scm_scene_tug_point_index(sc, point, &p, &err) != SCM_OK)
        return failed(&err);
    while (at && *at) {
        char name[256];
        size_t len = strcspn(at, "\n");
        if (len >= sizeof name)
            return refused(SCM_ERR_INVALID_ARGUMENT, "scm_js_tug: a locked factor name is too long");
        if (n_extra == SCM_MAX_FACTORS)
            return refused(SCM_ERR_LIMIT, "scm_js_tug: too many locked factors");
        memcpy(name, at, len);
        name[len] = '\0';
        if (scm_scene_factor_index(sc, name, &extra[n_extra], &err) != SCM_OK)
            return failed(&err);
        n_extra++;
        at += len + (at[len] == '\n');
    }
    if (scm_scene_tug(sc, p, goal, extra, n_extra, NULL, &r, &err) != SCM_OK)
        return failed(&err);
    return ok(json_pack("{s:{s:i,s:f,s:f,s:I,s:I,s:I,s:b}}", "report", "stop", (int)r.stop,
                        "residual_before", r.residual_before, "residual_after",
                        r.residual_after, "steps", (json_int_t)r.steps, "zones_entered",
                        (json_int_t)r.zones_entered, "restarts", (json_int_t)r.restarts,
                        "on_boundary", r.on_boundary));
}

SCM_JS_EXPORT char *scm_js_request_tug(scm_file *f, const char *point, double x, double y)
{
    scm_scene *sc = scene_of(f);
    size_t p;
    double goal[2];
    scm_error err;
    goal[0] = x;
    goal[1] = y;
    if (scm_scene_tug_point_index(sc, point, &p, &err) != SCM_OK ||
        scm_scene_request_tug(sc, p, goal, &err) != SCM_OK)
        return failed(&err);
    return ok_empty();
}

/* ---- the picture ----------------------------------------------------- */

static const char *const joins[] = {"miter", "round", "bevel"};
static const char *const caps[] = {"butt", "round", "square"};
static const char *const extends[] = {"pad", "repeat", "reflect"};

static json_t *gradient(const scm_display_gradient *g)
{
    json_t *stops = json_array();
    size_t i;
    if (g == NULL)
        return json_null();
    for (i = 0; i < g->n_stops; i++)
        if (!push(stops, doubles(g->stops[i], 5))) {
            json_decref(stops);
            return NULL;
        }
    return json_pack("{s:s,s:s,s:o,s:o}", "kind",
                     g->kind == SCM_GRADIENT_RADIAL ? "radial" : "linear", "extend",
                     extends[g->extend], "points",
                     doubles(g->points, g->kind == SCM_GRADIENT_RADIAL ? 6 : 4), "stops", stops);
}

static json_t *item_json(const scm_display_item *it)
{
    json_t *ops;
    size_t i;
    if (it->kind == SCM_ITEM_GROUP_BEGIN)
        return json_pack("{s:s,s:f}", "kind", "begin", "opacity", it->opacity);
    if (it->kind == SCM_ITEM_GROUP_END)
        return json_pack("{s:s}", "kind", "end");
    ops = json_array();
    for (i = 0; ops && i < it->n_ops; i++)
        if (!push(ops, json_integer((json_int_t)it->ops[i]))) {
            json_decref(ops);
            return NULL;
        }
    return json_pack("{s:s,s:i,s:o,s:o,s:o,s:o,s:o,s:o,s:f,s:s,s:s,s:f,s:s,s:o,s:f,s:f}",
                     "kind", "path", "model",
                     it->model == SCM_NO_MODEL ? -1 : (int)it->model, "ops", ops, "points",
                     doubles(it->points, 2 * it->n_points), "fill",
                     it->fill ? doubles(it->fill_rgba, 4) : json_null(), "fill_gradient",
                     it->fill ? gradient(it->fill_gradient) : json_null(), "stroke",
                     it->stroke ? doubles(it->stroke_rgba, 4) : json_null(), "stroke_gradient",
                     it->stroke ? gradient(it->stroke_gradient) : json_null(), "width",
                     it->stroke_width, "join", joins[it->join], "cap", caps[it->cap],
                     "miter_limit", it->miter_limit, "fill_rule",
                     it->fill_rule == SCM_FILL_EVEN_ODD ? "evenodd" : "nonzero", "dashes",
                     doubles(it->dashes, it->n_dashes), "dash_offset", it->dash_offset,
                     "opacity", it->opacity);
}

SCM_JS_EXPORT char *scm_js_render(scm_file *f)
{
    scm_scene *sc = scene_of(f);
    scm_display_list *dl = NULL;
    json_t *items;
    size_t i;
    scm_error err;
    if (scm_display_list_create(NULL, &dl, &err) != SCM_OK)
        return failed(&err);
    if (scm_scene_render(sc, dl, &err) != SCM_OK) {
        scm_display_list_destroy(dl);
        return failed(&err);
    }
    items = json_array();
    for (i = 0; items && i < scm_display_list_count(dl); i++) {
        scm_display_item it = scm_display_item_init();
        if (scm_display_list_item(dl, i, &it, &err) != SCM_OK) {
            json_decref(items);
            scm_display_list_destroy(dl);
            return failed(&err);
        }
        if (!push(items, item_json(&it))) {
            json_decref(items);
            scm_display_list_destroy(dl);
            return refused(SCM_ERR_NO_MEMORY, "scm_js_render: out of memory");
        }
    }
    scm_display_list_destroy(dl);
    return ok(json_pack("{s:o}", "items", items));
}
