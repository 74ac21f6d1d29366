/* scene.c: scenes: shared factors, model instances, placements, tug points,
 * tugging across models, the step, and rendering. */
#include <math.h>
#include <string.h>

#include "detmath.h"
#include "graphic.h"
#include "scene_layout.h"
#include "state.h"
#include "complex.h"
#include <stdio.h>
#include <stdlib.h>

/* scm_scene_default_def, 0.1's name, is a macro for this one since the
 * struct grew past 16 bytes; its exported function is scene_def_0_1.c. */
scm_scene_def scm_scene_def_init(void)
{
    scm_scene_def def;
    memset(&def, 0, sizeof def);
    def.struct_size = sizeof def;
    return def;
}

scm_status scm_scene_create(const scm_scene_def *def, scm_scene **out, scm_error *err)
{
    static const char fn[] = "scm_scene_create";
    scm_allocator alloc;
    scm_scene *sc;
    scm_status st;
    SCM__CHECK_ARG(err, fn, out);
    st = SCM__DEF_ALLOCATOR(def, NULL, &alloc, fn, err);
    if (st != SCM_OK)
        return st;
    sc = scm__calloc(&alloc, 1, sizeof *sc);
    if (sc == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    sc->alloc = alloc;
    st = scm_display_list_create(&alloc, &sc->scratch_list, err);
    if (st != SCM_OK) {
        scm__free(&alloc, sc);
        return scm__within(err, st, fn);
    }
    *out = sc;
    return scm__ok(err);
}

void scm__scene_set_file_owned(scm_scene *sc, int owned) { sc->file_owned = owned; }

void scm_scene_destroy(scm_scene *sc)
{
    scm_allocator a;
    size_t i;
    /* A file's scene is the file's to free: destroying it here would leave
     * the file pointing at freed memory (a host's mistake, refused). */
    if (sc == NULL || sc->file_owned)
        return;
    a = sc->alloc;
    scm__family_leave(sc);
    for (i = 0; i < sc->n_drivers; i++)
        sc->drivers[i].ops->destroy(sc->drivers[i].self, &a);
    scm__free(&a, sc->drivers);
    for (i = 0; i < sc->n_factors; i++) {
        scm__free(&a, sc->factors[i].name);
        scm_state_destroy(sc->factors[i].state);
        scm_space_destroy(sc->factors[i].space);
        scm_complex_destroy(sc->factors[i].complex);
    }
    for (i = 0; i < sc->n_models; i++) {
        smodel *m = &sc->models[i];
        scm__free(&a, m->name);
        scm__free(&a, m->config);
        scm__free(&a, m->factor);
        scm_state_destroy(m->next);
        scm_tugger_destroy(m->tugger);
        scm_instance_destroy(m->inst);
        scm_graphic_destroy(m->graphic);
        scm_model_destroy(m->model);
    }
    for (i = 0; i < sc->n_points; i++) {
        scm__free(&a, sc->points[i].name);
        scm__free(&a, sc->points[i].locked);
        scm__chain_free(sc->points[i].chain);
        scm_space_destroy(sc->points[i].reuse);
    }
    for (i = 0; i < sc->n_zorders; i++)
        scm__free(&a, sc->zorders[i].models);
    scm__free(&a, sc->zorders);
    scm__free(&a, sc->draw_order);
    scm_display_list_destroy(sc->scratch_list);
    scm__free(&a, sc->factors);
    scm__free(&a, sc->factor_marks);
    scm__free(&a, sc->models);
    scm__free(&a, sc->points);
    scm__free(&a, sc);
}

static scm_status run_phase(scm_scene *sc, scm__phase phase, double now, double dt,
                            scm_error *err);
static const size_t *current_order(const scm_scene *sc);

/* ---- names ------------------------------------------------------------- */

/* The index of name among the scene's list `kind`, for public function fn. */
static scm_status find_name(const scm_scene *sc, const char *kind, const char *name,
                            size_t count, const char *(*name_of)(const scm_scene *, size_t),
                            size_t *index, const char *index_name, const char *fn,
                            scm_error *err)
{
    size_t i;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    SCM__CHECK_ARG(err, fn, name);
    SCM__CHECK_PARAM(err, fn, index, index_name);
    for (i = 0; i < count; i++)
        if (strcmp(name_of(sc, i), name) == 0) {
            *index = i;
            return scm__ok(err);
        }
    return scm__fail(err, SCM_ERR_UNKNOWN_NAME, "%s: no %s named '%s'", fn, kind, name);
}

size_t scm_scene_factor_count(const scm_scene *sc) { return sc ? sc->n_factors : 0; }
size_t scm_scene_model_count(const scm_scene *sc) { return sc ? sc->n_models : 0; }
size_t scm_scene_tug_point_count(const scm_scene *sc) { return sc ? sc->n_points : 0; }

const char *scm_scene_factor_name(const scm_scene *sc, size_t f)
{
    return (sc && f < sc->n_factors) ? sc->factors[f].name : NULL;
}

scm_complex *scm_scene_factor_complex(const scm_scene *sc, size_t f)
{
    return (sc && f < sc->n_factors) ? sc->factors[f].complex : NULL;
}

const char *scm_scene_model_name(const scm_scene *sc, size_t m)
{
    return (sc && m < sc->n_models) ? sc->models[m].name : NULL;
}

const char *scm_scene_tug_point_name(const scm_scene *sc, size_t p)
{
    return (sc && p < sc->n_points) ? sc->points[p].name : NULL;
}

const scm_instance *scm_scene_model_instance(const scm_scene *sc, size_t m)
{
    return (sc && m < sc->n_models) ? sc->models[m].inst : NULL;
}

scm_graphic *scm_scene_model_graphic(const scm_scene *sc, size_t m)
{
    return (sc && m < sc->n_models) ? sc->models[m].graphic : NULL;
}

scm_status scm_scene_factor_index(const scm_scene *sc, const char *name, size_t *factor,
                                  scm_error *err)
{
    return find_name(sc, "factor", name, scm_scene_factor_count(sc), scm_scene_factor_name,
                     factor, "factor", "scm_scene_factor_index", err);
}

scm_status scm_scene_model_index(const scm_scene *sc, const char *name, size_t *model,
                                 scm_error *err)
{
    return find_name(sc, "model", name, scm_scene_model_count(sc), scm_scene_model_name,
                     model, "model", "scm_scene_model_index", err);
}

scm_status scm_scene_tug_point_index(const scm_scene *sc, const char *name, size_t *point,
                                     scm_error *err)
{
    return find_name(sc, "tug point", name, scm_scene_tug_point_count(sc),
                     scm_scene_tug_point_name, point, "point", "scm_scene_tug_point_index",
                     err);
}

/* A new distinct name for list `kind`, copied. */
static scm_status new_name(scm_scene *sc, const char *kind, const char *name, size_t count,
                           const char *(*name_of)(const scm_scene *, size_t), char **copy,
                           const char *fn, scm_error *err)
{
    size_t i;
    scm_status st = scm__check_name(name, kind, count, fn, err);
    if (st != SCM_OK)
        return st;
    for (i = 0; i < count; i++)
        if (strcmp(name_of(sc, i), name) == 0)
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: the scene already has a %s "
                             "named '%s'", fn, kind, name);
    *copy = scm__strdup(&sc->alloc, name);
    return *copy ? SCM_OK : scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
}

/* ---- factors ----------------------------------------------------------- */

scm_status scm__scene_push_factor(scm_scene *sc, const char *name, scm_complex *complex,
                                  scm_space *space, const char *fn, scm_error *err)
{
    sfactor f;
    scm_space_def sdef = scm_space_default_def();
    scm_state_def tdef = scm_state_default_def();
    scm_status st;
    memset(&f, 0, sizeof f);
    st = new_name(sc, "factor", name, sc->n_factors, scm_scene_factor_name, &f.name, fn, err);
    sdef.allocator = &sc->alloc;
    tdef.allocator = &sc->alloc;
    if (st == SCM_OK && space != NULL)
        f.space = scm_space_reference(space);
    else if (st == SCM_OK)
        st = scm_space_create(&sdef, 1, &complex, &name, &f.space, err);
    if (st == SCM_OK)
        st = scm_state_create(&tdef, f.space, &f.state, err);
    if (st == SCM_OK && (!scm__grow(&sc->alloc, (void **)&sc->factors, &sc->factors_cap,
                                    sc->n_factors, sizeof f) ||
                         !scm__grow(&sc->alloc, (void **)&sc->factor_marks, &sc->marks_cap,
                                    sc->n_factors, 1)))
        st = scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    if (st != SCM_OK) {
        scm__free(&sc->alloc, f.name);
        scm_state_destroy(f.state);
        scm_space_destroy(f.space);
        return st;
    }
    f.complex = scm_complex_reference(complex);
    sc->factors[sc->n_factors++] = f;
    return SCM_OK;
}

scm_status scm_scene_add_factor(scm_scene *sc, const char *name, scm_complex *complex,
                                size_t *factor, scm_error *err)
{
    static const char fn[] = "scm_scene_add_factor";
    scm_status st;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    SCM__CHECK_ARG(err, fn, complex);
    if (sc->n_models > 0)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: add factors before models", fn);
    st = scm__scene_push_factor(sc, name, complex, NULL, fn, err);
    if (st != SCM_OK)
        return st;
    if (factor != NULL)
        *factor = sc->n_factors - 1;
    return scm__ok(err);
}

static scm_status check_factor(const scm_scene *sc, size_t f, const char *fn,
                               scm_error *err)
{
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    if (f >= sc->n_factors)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: factor %zu is out of range (%zu "
                         "factors)", fn, f, sc->n_factors);
    return SCM_OK;
}

scm_status scm__scene_sync(scm_scene *sc, const unsigned char *changed,
                           const size_t *skip, size_t n_skip, scm_error *err)
{
    size_t m, i;
    for (m = 0; m < sc->n_models; m++) {
        smodel *mo = &sc->models[m];
        int touched = 0, skipped = 0;
        for (i = 0; i < n_skip; i++)
            skipped |= skip[i] == m;
        if (skipped)
            continue;
        for (i = 0; i < mo->n_factors; i++)
            touched |= changed[mo->factor[i]];
        if (!touched)
            continue;
        scm_state_copy(mo->next, scm_instance_state(mo->inst), NULL);
        for (i = 0; i < mo->n_factors; i++) {
            size_t size;
            const scm_state *fs = sc->factors[mo->factor[i]].state;
            const double *w = scm_state_simplex_weights(fs, 0, &size);
            scm_status st = scm_state_set_factor(mo->next, i, scm_state_factor_simplex(fs, 0),
                                                 w, size, err);
            if (st != SCM_OK)
                return st;
        }
        {
            scm_status st = scm_instance_move(mo->inst, mo->next, err);
            if (st != SCM_OK)
                return st;
        }
    }
    return SCM_OK;
}

static scm_status sync_one(scm_scene *sc, size_t f, scm_error *err)
{
    memset(sc->factor_marks, 0, sc->n_factors);
    sc->factor_marks[f] = 1;
    return scm__scene_sync(sc, sc->factor_marks, NULL, 0, err);
}

scm_status scm_scene_set_factor(scm_scene *sc, size_t f, size_t simplex,
                                const double *weights, size_t n, scm_error *err)
{
    static const char fn[] = "scm_scene_set_factor";
    scm_status st = check_factor(sc, f, fn, err);
    if (st == SCM_OK)
        st = scm__within(err, scm_state_set_factor(sc->factors[f].state, 0, simplex, weights,
                                                   n, err), fn);
    if (st == SCM_OK)
        st = sync_one(sc, f, err);
    return st == SCM_OK ? scm__ok(err) : st;
}

/* Sets factor f from dense weights and moves the models using it. */
static scm_status set_dense(scm_scene *sc, size_t f, const double *dense, scm_error *err)
{
    scm_status st = scm_state_set_factor_weights(
        sc->factors[f].state, 0, dense, scm_complex_symbol_count(sc->factors[f].complex), err);
    if (st == SCM_OK)
        st = sync_one(sc, f, err);
    return st;
}

scm_status scm_scene_set_factor_weights(scm_scene *sc, size_t f, const double *weights,
                                        size_t n, scm_error *err)
{
    static const char fn[] = "scm_scene_set_factor_weights";
    scm_status st = check_factor(sc, f, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, weights);
    if (n != scm_complex_symbol_count(sc->factors[f].complex))
        return scm__fail(err, SCM_ERR_SIZE, "%s: factor '%s' has %zu symbols, %zu weights "
                         "given", fn, sc->factors[f].name,
                         scm_complex_symbol_count(sc->factors[f].complex), n);
    st = set_dense(sc, f, weights, err);
    return st == SCM_OK ? scm__ok(err) : st;
}

scm_status scm_scene_get_factor(const scm_scene *sc, size_t f, size_t *simplex,
                                double *weights, size_t n, scm_error *err)
{
    static const char fn[] = "scm_scene_get_factor";
    scm_status st = check_factor(sc, f, fn, err);
    if (st != SCM_OK)
        return st;
    if (simplex != NULL)
        *simplex = scm_state_factor_simplex(sc->factors[f].state, 0);
    if (weights != NULL)
        return scm__within(err, scm_state_factor_weights(sc->factors[f].state, 0, weights, n,
                                                         err), fn);
    return scm__ok(err);
}

/* ---- models ------------------------------------------------------------ */

static int same_structure(const scm_complex *a, const scm_complex *b)
{
    size_t i, j, na, nb;
    if (a == b)
        return 1;
    if (scm_complex_symbol_count(a) != scm_complex_symbol_count(b) ||
        scm_complex_simplex_count(a) != scm_complex_simplex_count(b))
        return 0;
    for (i = 0; i < scm_complex_symbol_count(a); i++)
        if (strcmp(scm_complex_symbol_name(a, i), scm_complex_symbol_name(b, i)) != 0)
            return 0;
    for (i = 0; i < scm_complex_simplex_count(a); i++) {
        const size_t *sa = scm_complex_simplex_symbols(a, i, &na);
        const size_t *sb = scm_complex_simplex_symbols(b, i, &nb);
        if (na != nb)
            return 0;
        for (j = 0; j < na; j++)
            if (sa[j] != sb[j])
                return 0;
    }
    return 1;
}

scm_status scm_scene_add_model(scm_scene *sc, const char *name, scm_model *model,
                               const char *const *factor_names, size_t n,
                               scm_graphic *graphic, size_t *index, scm_error *err)
{
    static const char fn[] = "scm_scene_add_model";
    smodel mo;
    size_t factor[SCM_MAX_FACTORS];
    scm_space *sp;
    scm_instance_def idef = scm_instance_default_def();
    scm_state_def sdef = scm_state_default_def();
    size_t i;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    SCM__CHECK_ARG(err, fn, model);
    SCM__CHECK_ARG(err, fn, factor_names);
    sp = scm_model_space(model);
    if (n != scm_space_factor_count(sp))
        return scm__fail(err, SCM_ERR_SIZE, "%s: the model has %zu factors, %zu names "
                         "given", fn, scm_space_factor_count(sp), n);
    if (graphic != NULL && scm_graphic_param_count(graphic) != scm_model_param_count(model))
        return scm__fail(err, SCM_ERR_MISMATCH, "%s: the graphic reads %zu parameters, the "
                         "model has %zu", fn, scm_graphic_param_count(graphic),
                         scm_model_param_count(model));
    memset(&mo, 0, sizeof mo);
    mo.placed[0] = mo.placed[3] = 1.0; /* at the origin, unturned */
    mo.n_factors = n;
    mo.parent = SCM_SCENE_NONE;
    mo.attach = scm_attach_default_def();
    for (i = 0; i < n; i++) {
        st = scm_scene_factor_index(sc, factor_names[i], &factor[i], err);
        if (st != SCM_OK)
            return scm__fail(err, st, "%s: model factor %zu: no scene factor named '%s'",
                             fn, i, factor_names[i] ? factor_names[i] : "(NULL)");
        if (!same_structure(scm_space_factor(sp, i), sc->factors[factor[i]].complex))
            return scm__fail(err, SCM_ERR_MISMATCH, "%s: model factor %zu and scene factor "
                             "'%s' differ in symbols or simplices", fn, i, factor_names[i]);
    }
    st = new_name(sc, "model", name, sc->n_models, scm_scene_model_name, &mo.name, fn, err);
    idef.allocator = sdef.allocator = &sc->alloc;
    if (st == SCM_OK)
        st = scm_state_create(&sdef, sp, &mo.next, err);
    for (i = 0; i < n && st == SCM_OK; i++) { /* the scene's factor states */
        size_t size;
        const scm_state *fs = sc->factors[factor[i]].state;
        const double *w = scm_state_simplex_weights(fs, 0, &size);
        st = scm_state_set_factor(mo.next, i, scm_state_factor_simplex(fs, 0), w, size, err);
    }
    idef.state = mo.next; /* starts there, actual values from there */
    if (st == SCM_OK)
        st = scm_instance_create(&idef, model, &mo.inst, err);
    if (st == SCM_OK) {
        mo.config = scm__calloc(&sc->alloc, scm_model_param_count(model), sizeof(double));
        mo.factor = scm__memdup(&sc->alloc, factor, n, sizeof(size_t));
        if (mo.config == NULL || (n > 0 && mo.factor == NULL) ||
            !scm__grow(&sc->alloc, (void **)&sc->models, &sc->models_cap, sc->n_models,
                       sizeof mo))
            st = scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    }
    if (st != SCM_OK) {
        scm__free(&sc->alloc, mo.name);
        scm__free(&sc->alloc, mo.config);
        scm__free(&sc->alloc, mo.factor);
        scm_state_destroy(mo.next);
        scm_instance_destroy(mo.inst);
        return scm__within(err, st, fn); /* a state's or instance's refusal */
    }
    scm__family_leave(sc); /* a new structure: the family's scratch no longer fits */
    mo.model = scm_model_reference(model);
    mo.graphic = scm_graphic_reference(graphic);
    sc->models[sc->n_models++] = mo;
    if (index != NULL)
        *index = sc->n_models - 1;
    return scm__ok(err);
}

scm_status scm__scene_check_model(const scm_scene *sc, size_t m, const char *fn,
                                 scm_error *err)
{
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    if (m >= sc->n_models)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: model %zu is out of range (%zu "
                         "models)", fn, m, sc->n_models);
    return SCM_OK;
}

scm_status scm_scene_model_eval(const scm_scene *sc, size_t m, double *out, size_t n,
                                scm_error *err)
{
    static const char fn[] = "scm_scene_model_eval";
    scm_status st = scm__scene_check_model(sc, m, fn, err);
    return st == SCM_OK ? scm__within(err, scm_instance_eval(sc->models[m].inst, out, n, err), fn)
                        : st;
}

scm_status scm_scene_set_model_actual(scm_scene *sc, size_t m, size_t param, double value,
                                      scm_error *err)
{
    static const char fn[] = "scm_scene_set_model_actual";
    scm_status st = scm__scene_check_model(sc, m, fn, err);
    return st == SCM_OK
               ? scm__within(err, scm_instance_set_actual(sc->models[m].inst, param, value, err),
                             fn)
               : st;
}

/* The placement as an affine transform (rotate, then translate). */
static void placement_transform(const double *placement, double *t)
{
    double c = scm__cos(placement[2]), s = scm__sin(placement[2]);
    t[0] = c, t[1] = s, t[2] = -s, t[3] = c;
    t[4] = placement[0], t[5] = placement[1];
}

scm_status scm_scene_set_placement(scm_scene *sc, size_t m, double x, double y,
                                   double angle, scm_error *err)
{
    static const char fn[] = "scm_scene_set_placement";
    scm_status st = scm__scene_check_model(sc, m, fn, err);
    if (st != SCM_OK)
        return st;
    if (!isfinite(x) || !isfinite(y) || !isfinite(angle))
        return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: placement (%g, %g, %g) of model "
                         "'%s'", fn, x, y, angle, sc->models[m].name);
    sc->models[m].placement[0] = x;
    sc->models[m].placement[1] = y;
    sc->models[m].placement[2] = angle;
    placement_transform(sc->models[m].placement, sc->models[m].placed);
    return scm__ok(err);
}

scm_status scm_scene_get_placement(const scm_scene *sc, size_t m, double placement[3],
                                   scm_error *err)
{
    static const char fn[] = "scm_scene_get_placement";
    scm_status st = scm__scene_check_model(sc, m, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, placement);
    memcpy(placement, sc->models[m].placement, 3 * sizeof(double));
    return scm__ok(err);
}

/* ---- tug points -------------------------------------------------------- */

scm_status scm_scene_add_tug_point(scm_scene *sc, const char *name, size_t m,
                                   size_t graphic_point, const char *const *locked,
                                   size_t n_locked, size_t *point, scm_error *err)
{
    static const char fn[] = "scm_scene_add_tug_point";
    spoint p;
    size_t lk[SCM_MAX_FACTORS];
    size_t i;
    scm_status st = scm__scene_check_model(sc, m, fn, err);
    if (st != SCM_OK)
        return st;
    if (sc->models[m].graphic == NULL)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: model '%s' has no graphic", fn,
                         sc->models[m].name);
    if (graphic_point >= scm_graphic_tug_point_count(sc->models[m].graphic))
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: model '%s''s graphic has %zu tug "
                         "points, not %zu", fn, sc->models[m].name,
                         scm_graphic_tug_point_count(sc->models[m].graphic),
                         graphic_point + 1);
    if (n_locked > SCM_MAX_FACTORS)
        return scm__fail(err, SCM_ERR_LIMIT, "%s: more than %d locked factors", fn,
                         SCM_MAX_FACTORS);
    if (n_locked > 0)
        SCM__CHECK_ARG(err, fn, locked);
    memset(&p, 0, sizeof p);
    p.model = m;
    p.graphic_point = graphic_point;
    p.n_locked = n_locked;
    for (i = 0; i < n_locked; i++) {
        st = scm_scene_factor_index(sc, locked[i], &lk[i], err);
        if (st != SCM_OK)
            return scm__fail(err, st, "%s: locked factor '%s' is not a scene factor", fn,
                             locked[i] ? locked[i] : "(NULL)");
    }
    st = new_name(sc, "tug point", name, sc->n_points, scm_scene_tug_point_name, &p.name,
                  fn, err);
    if (st == SCM_OK)
        st = scm__within(err, scm__chain_check(sc, m, err), fn);
    if (st == SCM_OK && ((n_locked > 0 && (p.locked = scm__memdup(&sc->alloc, lk, n_locked,
                                                                  sizeof(size_t))) == NULL) ||
                         !scm__grow(&sc->alloc, (void **)&sc->points, &sc->points_cap,
                                    sc->n_points, sizeof p)))
        st = scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    if (st != SCM_OK) {
        scm__free(&sc->alloc, p.name);
        scm__free(&sc->alloc, p.locked);
        return st;
    }
    scm__family_leave(sc); /* a new structure: the family's scratch no longer fits */
    sc->points[sc->n_points] = p;
    if (point != NULL)
        *point = sc->n_points;
    sc->n_points++;
    return scm__ok(err);
}

static scm_status check_point(const scm_scene *sc, size_t p, const char *fn,
                              scm_error *err)
{
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    if (p >= sc->n_points)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: tug point %zu is out of range (%zu "
                         "tug points)", fn, p, sc->n_points);
    return SCM_OK;
}

scm_status scm_scene_tug_point_model(const scm_scene *sc, size_t p, size_t *model,
                                     scm_error *err)
{
    scm_status st = check_point(sc, p, "scm_scene_tug_point_model", err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, "scm_scene_tug_point_model", model);
    *model = sc->points[p].model;
    return scm__ok(err);
}

scm_status scm_scene_tug_point_position(const scm_scene *sc, size_t p, double xy[2],
                                        scm_error *err)
{
    static const char fn[] = "scm_scene_tug_point_position";
    int sparse;
    scm_status st = check_point(sc, p, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, xy);
    st = scm__scene_point_image(sc, p, xy, &sparse, err);
    if (st == SCM_OK && !sparse)
        st = scm__scene_point_whole(sc, p, xy, err);
    return st == SCM_OK ? scm__ok(err) : scm__within(err, st, fn);
}

scm_status scm_scene_tug(scm_scene *sc, size_t p, const double goal[2],
                         const size_t *extra, size_t n_extra, const scm_tug_options *opts,
                         scm_tug_report *report, scm_error *err)
{
    static const char fn[] = "scm_scene_tug";
    size_t i;
    scm_status st = check_point(sc, p, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, goal);
    for (i = 0; i < 2; i++)
        if (!isfinite(goal[i]))
            return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: goal[%zu] is %g", fn, i, goal[i]);
    if (n_extra > 0)
        SCM__CHECK_PARAM(err, fn, extra, "extra_locked");
    for (i = 0; i < n_extra; i++)
        if (extra[i] >= sc->n_factors)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: extra_locked[%zu] = %zu, but "
                             "the scene has %zu factors", fn, i, extra[i], sc->n_factors);
    st = scm__scene_tug(sc, p, goal, extra, n_extra, opts, report, NULL, err);
    if (st == SCM_OK)
        st = run_phase(sc, SCM__PHASE_RECORD, sc->time, 0.0, err);
    return st == SCM_OK ? scm__ok(err) : scm__within(err, st, fn);
}

scm_status scm_scene_request_tug(scm_scene *sc, size_t p, const double goal[2],
                                 scm_error *err)
{
    static const char fn[] = "scm_scene_request_tug";
    scm_status st = check_point(sc, p, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, goal);
    if (!isfinite(goal[0]) || !isfinite(goal[1]))
        return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: goal (%g, %g)", fn, goal[0], goal[1]);
    sc->points[p].pending = 1;
    sc->points[p].goal[0] = goal[0];
    sc->points[p].goal[1] = goal[1];
    return scm__ok(err);
}

/* ---- drivers ----------------------------------------------------------- */

scm_status scm__scene_add_driver(scm_scene *sc, const scm__driver_ops *ops, void *self,
                                 scm_error *err)
{
    if (!scm__grow(&sc->alloc, (void **)&sc->drivers, &sc->drivers_cap, sc->n_drivers,
                   sizeof *sc->drivers)) {
        ops->destroy(self, &sc->alloc);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
    }
    sc->drivers[sc->n_drivers].ops = ops;
    sc->drivers[sc->n_drivers].self = self;
    sc->n_drivers++;
    return SCM_OK;
}

size_t scm__scene_driver_count(const scm_scene *sc, const scm__driver_ops *ops)
{
    size_t i, n = 0;
    for (i = 0; sc != NULL && i < sc->n_drivers; i++)
        n += sc->drivers[i].ops == ops;
    return n;
}

void *scm__scene_driver(const scm_scene *sc, const scm__driver_ops *ops, size_t index)
{
    size_t i;
    for (i = 0; sc != NULL && i < sc->n_drivers; i++)
        if (sc->drivers[i].ops == ops && index-- == 0)
            return sc->drivers[i].self;
    return NULL;
}

scm_status scm__scene_drive_factor(scm_scene *sc, size_t f, const double *dense,
                                   scm_error *err)
{
    sc->factors[f].driven = 1;
    return set_dense(sc, f, dense, err);
}

const scm_allocator *scm__scene_allocator(const scm_scene *sc) { return &sc->alloc; }

const scm_state *scm__scene_factor_state(const scm_scene *sc, size_t f)
{
    return sc->factors[f].state;
}

/* Runs the drivers of one phase, in the order they were added. */
static scm_status run_phase(scm_scene *sc, scm__phase phase, double now, double dt,
                            scm_error *err)
{
    size_t i;
    for (i = 0; i < sc->n_drivers; i++) {
        const sdriver *d = &sc->drivers[i];
        scm_status st = d->ops->phase == phase ? d->ops->run(d->self, sc, now, dt, err)
                                               : SCM_OK;
        if (st != SCM_OK)
            return st;
    }
    return SCM_OK;
}

/* ---- time -------------------------------------------------------------- */

double scm_scene_time(const scm_scene *sc) { return sc ? sc->time : 0.0; }

scm_status scm_scene_step(scm_scene *sc, double dt, scm_error *err)
{
    static const char fn[] = "scm_scene_step";
    size_t i;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    if (!(dt > 0 && dt <= 1))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: dt %g is not in (0, 1]", fn,
                         dt);
    for (i = 0; i < sc->n_factors; i++)
        sc->factors[i].driven = 0;
    st = run_phase(sc, SCM__PHASE_CLIPS, sc->time + dt, dt, err);
    if (st == SCM_OK)
        st = run_phase(sc, SCM__PHASE_BEHAVIORS, sc->time + dt, dt, err);
    for (i = 0; i < sc->n_points && st == SCM_OK; i++)
        if (sc->points[i].pending) {
            sc->points[i].pending = 0;
            st = scm__scene_tug(sc, i, sc->points[i].goal, NULL, 0, NULL, NULL, NULL, err);
        }
    if (st != SCM_OK)
        return st;
    sc->time += dt;
    st = run_phase(sc, SCM__PHASE_RECORD, sc->time, dt, err);
    return st == SCM_OK ? scm__ok(err) : st;
}

scm_status scm_scene_render(scm_scene *sc, scm_display_list *dl, scm_error *err)
{
    static const char fn[] = "scm_scene_render";
    const size_t *order;
    size_t k;
    scm_status st = SCM_OK;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    SCM__CHECK_PARAM(err, fn, dl, "list");
    order = current_order(sc);
    st = scm__display_list_append(dl, NULL, NULL, SCM_NO_MODEL, err); /* empties it */
    for (k = 0; k < sc->n_models && st == SCM_OK; k++) {
        size_t m = order ? order[k] : k;
        const smodel *mo = &sc->models[m];
        double t[6];
        if (mo->graphic == NULL)
            continue;
        st = scm_instance_render(mo->inst, mo->graphic, sc->scratch_list, err);
        if (st == SCM_OK)
            st = scm__scene_world(sc, m, t, err);
        if (st == SCM_OK)
            st = scm__display_list_append(dl, sc->scratch_list, t, m, err);
    }
    return st == SCM_OK ? scm__ok(err) : scm__within(err, st, fn);
}

/* ---- draw order -------------------------------------------------------- */

/* The order to draw in now: the first zone order whose zone holds, else
 * the default; NULL for the order of addition. */
static const size_t *current_order(const scm_scene *sc)
{
    size_t z, i;
    for (z = 0; z < sc->n_zorders; z++) {
        const szorder *zo = &sc->zorders[z];
        int holds = 1;
        for (i = 0; i < zo->n_factors; i++)
            holds &= scm_state_factor_simplex(sc->factors[zo->factor[i]].state, 0) ==
                     zo->simplex[i];
        if (holds)
            return zo->models;
    }
    return sc->draw_order;
}

/* *copy := a copy of models (n must be the model count, each once). */
static scm_status copy_order(scm_scene *sc, const size_t *models, size_t n, size_t **copy,
                             const char *fn, scm_error *err)
{
    size_t i, j;
    if (n != sc->n_models)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the order has %zu models, the scene %zu", fn,
                         n, sc->n_models);
    if (n > 0)
        SCM__CHECK_ARG(err, fn, models);
    for (i = 0; i < n; i++) {
        if (models[i] >= n)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: models[%zu] = %zu is out of "
                             "range (%zu models)", fn, i, models[i], n);
        for (j = 0; j < i; j++)
            if (models[j] == models[i])
                return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: model '%s' appears "
                                 "twice in the order", fn, sc->models[models[i]].name);
    }
    *copy = scm__calloc(&sc->alloc, n + 1, sizeof **copy);
    if (*copy == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    if (n > 0)
        memcpy(*copy, models, n * sizeof **copy);
    return SCM_OK;
}

scm_status scm_scene_set_draw_order(scm_scene *sc, const size_t *models, size_t n,
                                    scm_error *err)
{
    static const char fn[] = "scm_scene_set_draw_order";
    size_t *copy = NULL;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    if (n > 0) {
        scm_status st = copy_order(sc, models, n, &copy, fn, err);
        if (st != SCM_OK)
            return st;
    }
    scm__free(&sc->alloc, sc->draw_order);
    sc->draw_order = copy;
    return scm__ok(err);
}

scm_status scm_scene_add_zone_draw_order(scm_scene *sc, const size_t *factors,
                                         const size_t *simplices, size_t n_factors,
                                         const size_t *models, size_t n, scm_error *err)
{
    static const char fn[] = "scm_scene_add_zone_draw_order";
    szorder zo;
    size_t i;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    if (n_factors == 0 || n_factors > SCM_MAX_FACTORS)
        return scm__fail(err, SCM_ERR_SIZE, "%s: %zu factors (1 to %d)", fn, n_factors,
                         SCM_MAX_FACTORS);
    SCM__CHECK_ARG(err, fn, factors);
    SCM__CHECK_ARG(err, fn, simplices);
    for (i = 0; i < n_factors; i++) {
        if (factors[i] >= sc->n_factors)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: factors[%zu] = %zu is out of "
                             "range (%zu factors)", fn, i, factors[i], sc->n_factors);
        if (simplices[i] >= scm_complex_simplex_count(sc->factors[factors[i]].complex))
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: factor '%s' has no simplex %zu",
                             fn, sc->factors[factors[i]].name, simplices[i]);
    }
    memset(&zo, 0, sizeof zo);
    zo.n_factors = n_factors;
    memcpy(zo.factor, factors, n_factors * sizeof *factors);
    memcpy(zo.simplex, simplices, n_factors * sizeof *simplices);
    st = copy_order(sc, models, n, &zo.models, fn, err);
    if (st != SCM_OK)
        return st;
    if (!scm__grow(&sc->alloc, (void **)&sc->zorders, &sc->zorders_cap, sc->n_zorders,
                   sizeof zo)) {
        scm__free(&sc->alloc, zo.models);
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    }
    sc->zorders[sc->n_zorders++] = zo;
    return scm__ok(err);
}

scm_status scm_scene_draw_order(const scm_scene *sc, size_t *models, size_t n,
                                scm_error *err)
{
    static const char fn[] = "scm_scene_draw_order";
    const size_t *order;
    size_t i;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    if (n != sc->n_models)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the scene has %zu models, buffer holds %zu",
                         fn, sc->n_models, n);
    if (n > 0)
        SCM__CHECK_ARG(err, fn, models);
    order = current_order(sc);
    for (i = 0; i < n; i++)
        models[i] = order ? order[i] : i;
    return scm__ok(err);
}

/* ---- state specs ------------------------------------------------------- */

scm_status scm_scene_set_spec(scm_scene *sc, const char *spec, scm_error *err)
{
    static const char fn[] = "scm_scene_set_spec";
    /* Two passes: check and collect everything, then apply. */
    double *dense = NULL;
    size_t total = 0, f, pass;
    scm_status st = SCM_OK;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    SCM__CHECK_ARG(err, fn, spec);
    for (f = 0; f < sc->n_factors; f++)
        total += scm_complex_symbol_count(sc->factors[f].complex);
    /* Per symbol its weight, per factor a mark that the spec names it, and
     * per symbol a mark likewise. */
    dense = scm__calloc(&sc->alloc, 2 * total + sc->n_factors, sizeof(double));
    if (dense == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    for (pass = 0; pass < 2 && st == SCM_OK; pass++) {
        const char *p = spec;
        while (*p != '\0' && st == SCM_OK) {
            char name[SCM_NAME_MAX + 1];
            size_t len = strcspn(p, ":;"), off = 0, i, fi = 0;
            double *w, *seen;
            if (len == 0 || len > SCM_NAME_MAX || p[len] != ':') {
                st = scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: expected 'factor:' at "
                               "\"%.20s\"", fn, p);
                break;
            }
            memcpy(name, p, len);
            name[len] = '\0';
            if (scm_scene_factor_index(sc, name, &fi, NULL) != SCM_OK) {
                st = scm__fail(err, SCM_ERR_UNKNOWN_NAME, "%s: no factor named '%s'", fn,
                               name);
                break;
            }
            for (i = 0; i < fi; i++)
                off += scm_complex_symbol_count(sc->factors[i].complex);
            w = dense + off;
            seen = dense + total + fi; /* marks a factor the spec names */
            p += len + 1;
            if (pass == 0) {
                if (*seen) {
                    st = scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: factor '%s' is named "
                                   "twice", fn, name);
                    break;
                }
                memset(w, 0, scm_complex_symbol_count(sc->factors[fi].complex) * sizeof *w);
                *seen = 1;
            }
            while (*p != '\0' && *p != ';') {
                char sym[SCM_NAME_MAX + 1];
                const char *end;
                size_t sl = strcspn(p, "=,;"), si;
                double v;
                if (sl == 0 || sl > SCM_NAME_MAX || p[sl] != '=') {
                    st = scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: factor '%s': expected "
                                   "'symbol=weight' at \"%.20s\"", fn, name, p);
                    break;
                }
                memcpy(sym, p, sl);
                sym[sl] = '\0';
                if (scm_complex_symbol_index(sc->factors[fi].complex, sym, &si, NULL) !=
                    SCM_OK) {
                    st = scm__fail(err, SCM_ERR_UNKNOWN_NAME, "%s: factor '%s' has no "
                                   "symbol '%s'", fn, name, sym);
                    break;
                }
                v = scm__parse_double(p + sl + 1, &end);
                if (end == p + sl + 1 || !isfinite(v) || (*end != ',' && *end != ';' &&
                                                          *end != '\0')) {
                    st = scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: factor '%s', symbol "
                                   "'%s': bad weight \"%.20s\"", fn, name, sym, p + sl + 1);
                    break;
                }
                if (pass == 0) {
                    double *named = dense + total + sc->n_factors + off + si;
                    if (*named) {
                        st = scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: factor '%s': "
                                       "symbol '%s' is named twice", fn, name, sym);
                        break;
                    }
                    *named = 1;
                    w[si] = v;
                }
                p = *end == ',' ? end + 1 : end;
            }
            if (st != SCM_OK)
                break;
            if (pass == 0) { /* is it a point of the complex? */
                size_t simplex;
                char what[SCM_NAME_MAX + 32];
                snprintf(what, sizeof what, "%s: factor '%s'", fn, name);
                st = scm__complex_locate(sc->factors[fi].complex, w, SCM_WEIGHT_TOLERANCE,
                                         SCM__NONE, what, &simplex, err);
            } else {
                st = set_dense(sc, fi, w, err);
            }
            if (*p == ';')
                p++;
        }
    }
    scm__free(&sc->alloc, dense);
    return st == SCM_OK ? scm__ok(err) : st;
}

scm_status scm_scene_get_spec(const scm_scene *sc, char *buf, size_t cap, size_t *length,
                              scm_error *err)
{
    static const char fn[] = "scm_scene_get_spec";
    size_t f, j, len = 0;
    char scratch[1];
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    if (buf == NULL || cap == 0) {
        buf = scratch;
        cap = 1;
    }
    buf[0] = '\0';
    for (f = 0; f < sc->n_factors; f++) {
        const sfactor *fa = &sc->factors[f];
        size_t size;
        const size_t *syms = scm_complex_simplex_symbols(
            fa->complex, scm_state_factor_simplex(fa->state, 0), &size);
        const double *w = scm_state_simplex_weights(fa->state, 0, &size);
        int first = 1;
        len += (size_t)snprintf(len < cap ? buf + len : NULL, len < cap ? cap - len : 0,
                                "%s%s:", f ? ";" : "", fa->name);
        for (j = 0; j < size; j++) {
            if (w[j] == 0.0)
                continue;
            char number[64];
            scm__format_double(number, sizeof number, w[j]);
            len += (size_t)snprintf(len < cap ? buf + len : NULL, len < cap ? cap - len : 0,
                                    "%s%s=%s", first ? "" : ",",
                                    scm_complex_symbol_name(fa->complex, syms[j]), number);
            first = 0;
        }
    }
    if (length != NULL)
        *length = len;
    if (len >= cap)
        buf[cap - 1] = '\0';
    return scm__ok(err);
}
