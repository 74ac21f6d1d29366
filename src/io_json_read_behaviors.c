/* io_json_read_behaviors.c: the "behaviors" section: oscillators,
 * mass-springs and squash-and-stretch. */
#include <string.h>

#include "io_json_read.h"
#include "scm_behavior.h"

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

static scm_status load_oscillator(loader *ld, json_t *obj)
{
    static const char *const osc_allowed[] = {"kind", "name", "factor", "period", "phase",
                                              "path", "ping_pong", NULL};
    scm_scene *sc = ld->file->scene;
    scm_status st;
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

static scm_status load_mass_spring(loader *ld, json_t *obj)
{
    static const char *const ms_allowed[] = {"kind", "name", "tug_point", "mass", "stiffness",
                                             "damping", "viscosity", "substep", "anchor", NULL};
    scm_scene *sc = ld->file->scene;
    scm_status st;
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

static scm_status load_squash(loader *ld, json_t *obj)
{
    static const char *const sq_allowed[] = {"kind",    "name",      "model",   "factor",
                                             "squash",  "neutral",   "stretch", "full_speed",
                                             "ground",
                                             "radius",      "impact_time", "ballistic",
                                             "gravity",     "restitution", "velocity",
                                             "substep",     "ground_point", NULL};
    scm_scene *sc = ld->file->scene;
    scm_status st;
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

scm_status load_behavior(loader *ld, json_t *obj)
{
    static const char *const kinds[] = {"oscillator", "mass_spring", "squash_stretch", NULL};
    int kind;
    if (!json_is_object(obj))
        return fail_at(ld, SCM_ERR_INVALID_ARGUMENT, "expected an object");
    MEMBER(ld, obj, "kind", get_enum(ld, v_, kinds, &kind));
    if (kind == 0)
        return load_oscillator(ld, obj);
    if (kind == 1)
        return load_mass_spring(ld, obj);
    return load_squash(ld, obj);
}
