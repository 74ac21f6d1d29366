/* scene_clone.c: scm_scene_clone, a scene sharing another's complexes,
 * models and graphics (reference counted, only read) with a copy of what
 * moves: factor states, instances, placements, attachments, tug points,
 * draw orders, clip players and behaviours. What a crowd needs: a loaded
 * file's scene cloned per character, each copy only its state. */
#include <string.h>

#include "hysteresis.h"
#include "scene_layout.h"
#include "state.h"

static scm_status clone_factors(scm_scene *sc, const scm_scene *src, scm_error *err)
{
    size_t f;
    for (f = 0; f < src->n_factors; f++) {
        const sfactor *from = &src->factors[f];
        scm_status st = scm__scene_push_factor(sc, from->name, from->complex, from->space,
                                               "scm_scene_clone", err);
        if (st != SCM_OK)
            return st;
        scm_state_copy(sc->factors[f].state, from->state, NULL);
        sc->factors[f].driven = from->driven;
    }
    return SCM_OK;
}

/* Each model bound to the same factors, its instance where the source's
 * is (hysteretic values included), placed and attached the same way. */
static scm_status clone_models(scm_scene *sc, const scm_scene *src, scm_error *err)
{
    size_t m, i;
    for (m = 0; m < src->n_models; m++) {
        const smodel *from = &src->models[m];
        const char *names[SCM_MAX_FACTORS];
        smodel *to;
        scm_status st;
        for (i = 0; i < from->n_factors; i++)
            names[i] = src->factors[from->factor[i]].name;
        st = scm_scene_add_model(sc, from->name, from->model, names, from->n_factors,
                                 from->graphic, NULL, err);
        if (st != SCM_OK)
            return st;
        to = &sc->models[m];
        scm_state_copy(to->inst->state, from->inst->state, NULL);
        memcpy(to->inst->actual, from->inst->actual,
               scm_model_param_count(from->model) * sizeof(double));
        memcpy(to->placement, from->placement, sizeof to->placement);
        memcpy(to->placed, from->placed, sizeof to->placed);
    }
    for (m = 0; m < src->n_models; m++) { /* the source has no cycles */
        sc->models[m].parent = src->models[m].parent;
        sc->models[m].attach = src->models[m].attach;
    }
    return SCM_OK;
}

static scm_status clone_points(scm_scene *sc, const scm_scene *src, scm_error *err)
{
    size_t p, i;
    for (p = 0; p < src->n_points; p++) {
        const spoint *from = &src->points[p];
        const schain *chain = scm__point_chain(src, p);
        const char *locked[SCM_MAX_FACTORS];
        scm_status st;
        for (i = 0; i < from->n_locked; i++)
            locked[i] = src->factors[from->locked[i]].name;
        st = scm_scene_add_tug_point(sc, from->name, from->model, from->graphic_point, locked,
                                     from->n_locked, NULL, err);
        if (st != SCM_OK)
            return st;
        sc->points[p].pending = from->pending;
        if (chain != NULL && chain->space != NULL)
            sc->points[p].reuse = scm_space_reference(chain->space);
        else if (from->reuse != NULL)
            sc->points[p].reuse = scm_space_reference(from->reuse);
        memcpy(sc->points[p].goal, from->goal, sizeof from->goal);
    }
    return SCM_OK;
}

static scm_status clone_orders(scm_scene *sc, const scm_scene *src, scm_error *err)
{
    size_t z;
    if (src->draw_order != NULL) {
        sc->draw_order = scm__memdup(&sc->alloc, src->draw_order, src->n_models,
                                     sizeof(size_t));
        if (sc->draw_order == NULL)
            return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
    }
    if (src->n_zorders > 0) {
        sc->zorders = scm__calloc(&sc->alloc, src->n_zorders, sizeof *sc->zorders);
        if (sc->zorders == NULL)
            return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
        sc->zorders_cap = src->n_zorders;
    }
    for (z = 0; z < src->n_zorders; z++) {
        szorder o = src->zorders[z];
        o.models = scm__memdup(&sc->alloc, o.models, src->n_models, sizeof(size_t));
        if (o.models == NULL)
            return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
        sc->zorders[sc->n_zorders++] = o;
    }
    return SCM_OK;
}

/* Every driver that copies (not the recorder), in the same order. */
static scm_status clone_drivers(scm_scene *sc, const scm_scene *src, scm_error *err)
{
    size_t i;
    for (i = 0; i < src->n_drivers; i++) {
        const sdriver *d = &src->drivers[i];
        void *copy;
        scm_status st;
        if (d->ops->clone == NULL)
            continue;
        st = d->ops->clone(d->self, sc, &copy, err);
        if (st == SCM_OK)
            st = scm__scene_add_driver(sc, d->ops, copy, err);
        if (st != SCM_OK)
            return st;
    }
    return SCM_OK;
}

/* The clone's arrays at their final sizes (a crowd holds many scenes; the
 * additions that follow then never grow them). */
static scm_status reserve(scm_scene *sc, const scm_scene *src, scm_error *err)
{
    if (src->n_factors > 0) {
        sc->factors = scm__calloc(&sc->alloc, src->n_factors, sizeof *sc->factors);
        sc->factor_marks = scm__calloc(&sc->alloc, src->n_factors, 1);
        sc->factors_cap = sc->factors ? src->n_factors : 0;
        sc->marks_cap = sc->factor_marks ? src->n_factors : 0;
    }
    if (src->n_models > 0) {
        sc->models = scm__calloc(&sc->alloc, src->n_models, sizeof *sc->models);
        sc->models_cap = sc->models ? src->n_models : 0;
    }
    if (src->n_points > 0) {
        sc->points = scm__calloc(&sc->alloc, src->n_points, sizeof *sc->points);
        sc->points_cap = sc->points ? src->n_points : 0;
    }
    if (src->n_drivers > 0) {
        sc->drivers = scm__calloc(&sc->alloc, src->n_drivers, sizeof *sc->drivers);
        sc->drivers_cap = sc->drivers ? src->n_drivers : 0;
    }
    if (sc->factors_cap < src->n_factors || sc->marks_cap < src->n_factors ||
        sc->models_cap < src->n_models || sc->points_cap < src->n_points ||
        sc->drivers_cap < src->n_drivers)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
    return SCM_OK;
}

scm_status scm_scene_clone(const scm_scene *src, const scm_scene_def *def, scm_scene **out,
                           scm_error *err)
{
    static const char fn[] = "scm_scene_clone";
    scm_scene_def d = scm_scene_default_def();
    scm_scene *sc;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, src, "scene");
    SCM__CHECK_ARG(err, fn, out);
    d.allocator = &src->alloc;
    if (def != NULL && (st = scm__def_read(&d, def, sizeof d, fn, err)) != SCM_OK)
        return st;
    st = scm_scene_create(&d, &sc, err);
    if (st != SCM_OK)
        return scm__within(err, st, fn);
    st = reserve(sc, src, err);
    if (st == SCM_OK)
        st = clone_factors(sc, src, err);
    if (st == SCM_OK)
        st = clone_models(sc, src, err);
    if (st == SCM_OK)
        st = clone_points(sc, src, err);
    if (st == SCM_OK)
        st = clone_orders(sc, src, err);
    if (st == SCM_OK)
        st = clone_drivers(sc, src, err);
    if (st == SCM_OK && d.share_scratch)
        st = scm__family_join(sc, src, err);
    if (st != SCM_OK) {
        scm_scene_destroy(sc);
        return scm__within(err, st, fn);
    }
    sc->time = src->time;
    *out = sc;
    return scm__ok(err);
}
