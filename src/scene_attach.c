/* scene_attach.c: the hierarchy across models (paper section 3): models
 * attached to a frame or tug point of another model, their world
 * transforms, and tugging a point through the chain of models it rides on
 * (the image depends on every model's configuration through the chained
 * frames; the Jacobian chains analytically). */
#include <stdio.h>
#include <string.h>

#include "graphic.h"
#include "hysteresis.h"
#include "scene_layout.h"
#include "state.h"
#include "tug.h"

static const double identity[6] = {1, 0, 0, 1, 0, 0};

scm_attach_def scm_attach_default_def(void)
{
    scm_attach_def d;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.tug_point = SCM_SCENE_NONE;
    d.parent_follows = 1;
    return d;
}

/* The rule's name (docs/design.md); scm_attach_default_def stays for 0.1's hosts. */
scm_attach_def scm_attach_def_init(void)
{
    return scm_attach_default_def();
}

/* ---- world transforms -------------------------------------------------- */

/* Every position in the scene -- a model's world transform, a tug point's
 * position, the image a tug drives to the goal -- comes from chain_world
 * and chain_point below, so the point a tug optimises, the point reported
 * and the point drawn are one function of the state. Only where the
 * parameters come from differs: whole configurations (positions, the
 * picture) or the few a point depends on, with derivatives (tugs). */

/* w := w (the parent's world transform) followed by what carries a child
 * attached by `at`: the parent's frame as the parent's picture draws it
 * (in the picture's own coordinates, so a rubber sheet's axis is the
 * picture's, turned with the picture by the placement), or a translation
 * to the parent's tug point keeping the scene's axes. */
static scm_status carry(const smodel *parent, const scm_attach_def *at,
                        const gvalues *values, scm__sparse_tf *w, scm_error *err)
{
    scm__sparse_tf local;
    scm__sparse_point p;
    scm_status st;
    size_t i;
    scm__sparse_set(&local, identity);
    if (at->tug_point == SCM_SCENE_NONE) {
        st = scm__sparse_frame_world(parent->graphic, at->frame, values, &local, err);
        return st == SCM_OK ? scm__sparse_follow(w, &local, err) : st;
    }
    st = scm__sparse_tug_point(parent->graphic, at->tug_point, values, &local, &p, err);
    if (st == SCM_OK)
        st = scm__sparse_apply(w, &p, err);
    if (st != SCM_OK)
        return st;
    scm__sparse_set(w, identity);
    w->t[4] = p.xy[0];
    w->t[5] = p.xy[1];
    w->n = p.n;
    for (i = 0; i < p.n; i++) {
        w->key[i] = p.key[i];
        memset(w->d[i], 0, 4 * sizeof(double));
        w->d[i][4] = p.dxy[i][0];
        w->d[i][5] = p.dxy[i][1];
    }
    return SCM_OK;
}

/* w := the world transform of models[0], which rides on models[1], and so
 * on up to models[n - 1], which rides on nothing; model models[k]'s
 * parameters in values[k]. */
static scm_status chain_world(const scm_scene *sc, const size_t *models, size_t n,
                              const gvalues *values, scm__sparse_tf *w, scm_error *err)
{
    size_t k = n - 1;
    scm__sparse_set(w, sc->models[models[k]].placed);
    for (; k > 0; k--) {
        const smodel *child = &sc->models[models[k - 1]];
        scm_status st = carry(&sc->models[models[k]], &child->attach, &values[k], w, err);
        if (st != SCM_OK)
            return st;
        scm__sparse_then(w, child->placed);
    }
    return SCM_OK;
}

/* The scene image of tug point `point` of models[0]'s graphic: the point in
 * the picture's coordinates, then the model's world transform. */
static scm_status chain_point(const scm_scene *sc, const size_t *models, size_t n,
                              size_t point, const gvalues *values, scm__sparse_point *out,
                              scm_error *err)
{
    scm__sparse_tf w, local;
    scm_status st = chain_world(sc, models, n, values, &w, err);
    scm__sparse_set(&local, identity);
    if (st == SCM_OK)
        st = scm__sparse_tug_point(sc->models[models[0]].graphic, point, &values[0], &local,
                                   out, err);
    return st == SCM_OK ? scm__sparse_apply(&w, out, err) : st;
}

/* Model m and the models it rides on into models (n of them), and their
 * configurations, whole (no derivatives), into values; model m's own only
 * when with_own (its world transform does not read it). */
static scm_status whole_values(const scm_scene *sc, size_t m, int with_own, size_t *models,
                               gvalues *values, size_t *n, scm_error *err)
{
    size_t k = 0;
    for (; m != SCM_SCENE_NONE; m = sc->models[m].parent, k++) {
        const smodel *mo = &sc->models[m];
        if (k == SCM_MAX_ATTACH_DEPTH) /* scm_scene_attach keeps chains shorter */
            return scm__fail(err, SCM_ERR_LIMIT, "model '%s' rides on more than %d models",
                             sc->models[models[0]].name, SCM_MAX_ATTACH_DEPTH - 1);
        memset(&values[k], 0, sizeof values[k]);
        values[k].dense = mo->config;
        values[k].values_only = 1;
        models[k] = m;
        if (k > 0 || with_own) {
            scm_status st = scm_instance_eval(mo->inst, mo->config,
                                              scm_model_param_count(mo->model), err);
            if (st != SCM_OK)
                return st;
        }
    }
    *n = k;
    return SCM_OK;
}

scm_status scm__scene_world(const scm_scene *sc, size_t m, double *t, scm_error *err)
{
    size_t models[SCM_MAX_ATTACH_DEPTH], n;
    gvalues values[SCM_MAX_ATTACH_DEPTH];
    scm__sparse_tf w;
    scm_status st = whole_values(sc, m, 0, models, values, &n, err);
    if (st == SCM_OK)
        st = chain_world(sc, models, n, values, &w, err);
    if (st == SCM_OK)
        memcpy(t, w.t, sizeof w.t);
    return st;
}

scm_status scm__scene_point_whole(const scm_scene *sc, size_t p, double xy[2], scm_error *err)
{
    size_t models[SCM_MAX_ATTACH_DEPTH], n;
    gvalues values[SCM_MAX_ATTACH_DEPTH];
    scm__sparse_point sp;
    scm_status st = whole_values(sc, sc->points[p].model, 1, models, values, &n, err);
    if (st == SCM_OK)
        st = chain_point(sc, models, n, sc->points[p].graphic_point, values, &sp, err);
    if (st == SCM_OK) {
        xy[0] = sp.xy[0];
        xy[1] = sp.xy[1];
    }
    return st;
}

scm_status scm_scene_model_transform(const scm_scene *sc, size_t m, double transform[6],
                                     scm_error *err)
{
    static const char fn[] = "scm_scene_model_transform";
    scm_status st = scm__scene_check_model(sc, m, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, transform);
    st = scm__scene_world(sc, m, transform, err);
    return st == SCM_OK ? scm__ok(err) : st;
}

/* ---- chains ------------------------------------------------------------ */

/* A chain's columns are bytes. */
typedef char scm__chain_columns_fit[SCM_MAX_FACTORS < 255 ? 1 : -1];

void scm__chain_free(schain *ch)
{
    scm_allocator a;
    size_t k;
    if (ch == NULL)
        return;
    a = ch->alloc;
    for (k = 0; k < ch->n_models; k++) {
        scm_state_destroy(ch->part[k]);
        scm_state_destroy(ch->before[k]);
    }
    scm__free(&a, ch->rows);
    scm__free(&a, ch->key);
    scm_tugger_destroy(ch->tugger);
    scm_state_destroy(ch->state);
    scm_space_destroy(ch->space);
    scm__free(&a, ch);
}

/* The chain factor of scene factor f, added when new; SCM_SCENE_NONE when
 * the chain already has SCM_MAX_FACTORS. */
static size_t chain_factor(schain *ch, size_t f)
{
    size_t c;
    for (c = 0; c < ch->n_factors; c++)
        if (ch->factor[c] == f)
            return c;
    if (ch->n_factors == SCM_MAX_FACTORS)
        return SCM_SCENE_NONE;
    ch->factor[ch->n_factors] = f;
    return ch->n_factors++;
}

/* The chain's own space, state and tugger, and per model its scratch
 * states (only for chains of more than one model). */
static scm_status chain_space(scm_scene *sc, schain *ch, scm_space *reuse, scm_error *err)
{
    scm_complex *complexes[SCM_MAX_FACTORS];
    const char *names[SCM_MAX_FACTORS];
    scm_space_def sdef = scm_space_default_def();
    scm_state_def tdef = scm_state_default_def();
    scm_tugger_def gdef = scm_tugger_default_def();
    size_t c, k;
    scm_status st;
    for (c = 0; c < ch->n_factors; c++) {
        complexes[c] = sc->factors[ch->factor[c]].complex;
        names[c] = sc->factors[ch->factor[c]].name;
    }
    sdef.allocator = tdef.allocator = gdef.allocator = &ch->alloc;
    if (reuse != NULL) {
        ch->space = scm_space_reference(reuse);
        st = SCM_OK;
    } else
        st = scm_space_create(&sdef, ch->n_factors, complexes, names, &ch->space, err);
    if (st == SCM_OK)
        st = scm_state_create(&tdef, ch->space, &ch->state, err);
    if (st == SCM_OK)
        st = scm_tugger_create(&gdef, ch->space, 2, &ch->tugger, err);
    for (k = 0; k < ch->n_models && st == SCM_OK; k++) {
        scm_space *sp = scm_model_space(sc->models[ch->model[k]].model);
        st = scm_state_create(&tdef, sp, &ch->part[k], err);
        if (st == SCM_OK)
            st = scm_state_create(&tdef, sp, &ch->before[k], err);
    }
    return st;
}

/* The models and factors of the chain a point on model m tugs, into ch
 * (zeroed); SCM_ERR_LIMIT when they exceed the chain's arrays. */
static scm_status chain_layout(const scm_scene *sc, size_t m, schain *ch, scm_error *err)
{
    int following = 1;
    size_t k, i;
    for (; m != SCM_SCENE_NONE; m = sc->models[m].parent) {
        const smodel *mo = &sc->models[m];
        if (ch->n_models == SCM_MAX_ATTACH_DEPTH)
            return scm__fail(err, SCM_ERR_LIMIT, "model '%s' rides on more than %d models",
                             sc->models[ch->model[0]].name, SCM_MAX_ATTACH_DEPTH - 1);
        k = ch->n_models++;
        ch->model[k] = m;
        if (following)
            ch->n_followers = k + 1;
        following = following && mo->attach.parent_follows;
        for (i = 0; i < mo->n_factors; i++) {
            size_t c = chain_factor(ch, mo->factor[i]);
            ch->column[k][i] = (unsigned char)c;
            if (c == SCM_SCENE_NONE)
                return scm__fail(err, SCM_ERR_LIMIT, "model '%s' and the models it rides on "
                                 "use more than %d factors", sc->models[ch->model[0]].name,
                                 SCM_MAX_FACTORS);
        }
    }
    return SCM_OK;
}

scm_status scm__chain_check(const scm_scene *sc, size_t m, scm_error *err)
{
    schain ch;
    memset(&ch, 0, sizeof ch);
    return chain_layout(sc, m, &ch, err);
}

/* Where point pt's chain is kept: the point's, or its scene's family's. */
static schain **chain_slot(scm_scene *sc, const spoint *pt)
{
    return sc->family ? &sc->family->chain[pt - sc->points] : (schain **)&pt->chain;
}

schain *scm__point_chain(const scm_scene *sc, size_t p)
{
    return *chain_slot((scm_scene *)sc, &sc->points[p]);
}

static scm_status chain_keys(scm_scene *sc, const spoint *pt, schain *ch, scm_error *err);

/* The chain of point pt, built at its first use: a scene's points cost
 * nothing until tugged (crowds of clones, scm_scene_clone). */
static scm_status point_chain(scm_scene *sc, spoint *pt, schain **out, scm_error *err)
{
    schain **slot = chain_slot(sc, pt), *ch;
    const scm_allocator *a = sc->family ? &sc->family->alloc : &sc->alloc;
    scm_status st;
    *out = *slot;
    if (*slot != NULL)
        return SCM_OK;
    ch = scm__calloc(a, 1, sizeof *ch);
    if (ch == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
    ch->alloc = *a;
    st = chain_layout(sc, pt->model, ch, err);
    if (st == SCM_OK && ch->n_models > 1)
        st = chain_space(sc, ch, pt->reuse, err);
    if (st == SCM_OK)
        st = chain_keys(sc, pt, ch, err);
    if (st != SCM_OK) {
        scm__chain_free(ch);
        return st;
    }
    *out = *slot = ch;
    return SCM_OK;
}

/* ---- families of clones ------------------------------------------------ */

static void family_free(sfamily *f)
{
    scm_allocator a = f->alloc;
    size_t i;
    for (i = 0; i < f->n_points && f->chain != NULL; i++)
        scm__chain_free(f->chain[i]);
    for (i = 0; i < f->n_models && f->tugger != NULL; i++)
        scm_tugger_destroy(f->tugger[i]);
    scm__free(&a, f->chain);
    scm__free(&a, f->tugger);
    scm__free(&a, f);
}

scm_status scm__family_join(scm_scene *sc, const scm_scene *src, scm_error *err)
{
    sfamily *f = src->family;
    if (f == NULL) {
        f = scm__calloc(&sc->alloc, 1, sizeof *f);
        if (f == NULL)
            return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
        f->alloc = sc->alloc;
        f->n_points = sc->n_points;
        f->n_models = sc->n_models;
        f->chain = scm__calloc(&sc->alloc, sc->n_points + 1, sizeof *f->chain);
        f->tugger = scm__calloc(&sc->alloc, sc->n_models + 1, sizeof *f->tugger);
        scm__ref_init(&f->refs);
        if (f->chain == NULL || f->tugger == NULL) {
            family_free(f);
            return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
        }
    } else {
        scm__ref_inc(&f->refs);
    }
    sc->family = f;
    return SCM_OK;
}

void scm__family_leave(scm_scene *sc)
{
    if (sc->family != NULL && scm__ref_dec(&sc->family->refs))
        family_free(sc->family);
    sc->family = NULL;
}

/* After an attachment changed: every tug point's chain still fits
 * (SCM_ERR_LIMIT otherwise), and the old chains are dropped, to be built
 * again at their next use. */
static scm_status reset_chains(scm_scene *sc, scm_error *err)
{
    size_t p;
    for (p = 0; p < sc->n_points; p++) {
        scm_status st = scm__chain_check(sc, sc->points[p].model, err);
        if (st != SCM_OK)
            return st;
    }
    scm__family_leave(sc);
    for (p = 0; p < sc->n_points; p++) {
        scm__chain_free(sc->points[p].chain);
        scm_space_destroy(sc->points[p].reuse);
        sc->points[p].chain = NULL;
        sc->points[p].reuse = NULL;
    }
    return SCM_OK;
}

/* ---- attaching --------------------------------------------------------- */

/* The chain parent -> ... as "a -> b -> c" (for a cycle's message). */
static void chain_names(const scm_scene *sc, size_t from, size_t to, char *out, size_t cap)
{
    size_t n = 0, m;
    out[0] = '\0';
    for (m = from; m != SCM_SCENE_NONE && n < cap; m = sc->models[m].parent) {
        n += (size_t)snprintf(out + n, cap - n, "%s%s", n ? " -> " : "", sc->models[m].name);
        if (m == to)
            break;
    }
}

/* How many models ride one on the other from m up to the root (m
 * included), and the longest such run from m down (m included). */
static size_t depth_above(const scm_scene *sc, size_t m)
{
    size_t n = 0;
    for (; m != SCM_SCENE_NONE; m = sc->models[m].parent)
        n++;
    return n;
}

static size_t depth_below(const scm_scene *sc, size_t m)
{
    size_t k, deepest = 1;
    for (k = 0; k < sc->n_models; k++) {
        size_t a, n = 1;
        for (a = k; a != SCM_SCENE_NONE && a != m; a = sc->models[a].parent)
            n++;
        if (a == m && n > deepest)
            deepest = n;
    }
    return deepest;
}

static scm_status check_attach(const scm_scene *sc, size_t child, size_t parent,
                               const scm_attach_def *d, const char *fn, scm_error *err)
{
    const smodel *pa = &sc->models[parent];
    size_t m;
    if (child == parent)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: model '%s' cannot ride on "
                         "itself", fn, pa->name);
    for (m = parent; m != SCM_SCENE_NONE; m = sc->models[m].parent)
        if (m == child) {
            char path[256];
            chain_names(sc, parent, child, path, sizeof path);
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: attaching '%s' to '%s' "
                             "makes a cycle: %s", fn, sc->models[child].name, pa->name, path);
        }
    if (depth_above(sc, parent) + depth_below(sc, child) > SCM_MAX_ATTACH_DEPTH)
        return scm__fail(err, SCM_ERR_LIMIT, "%s: attaching '%s' to '%s' makes a chain of %zu "
                         "models, more than %d", fn, sc->models[child].name, pa->name,
                         depth_above(sc, parent) + depth_below(sc, child),
                         SCM_MAX_ATTACH_DEPTH);
    if (d->tug_point != SCM_SCENE_NONE) {
        size_t n = pa->graphic ? scm_graphic_tug_point_count(pa->graphic) : 0;
        if (d->tug_point >= n)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: model '%s''s graphic has %zu tug "
                             "points, not %zu", fn, pa->name, n, d->tug_point + 1);
    } else {
        size_t n = pa->graphic ? scm_graphic_frame_count(pa->graphic) : 1;
        if (d->frame >= n)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: model '%s''s graphic has %zu "
                             "frames, not %zu", fn, pa->name, n, d->frame + 1);
    }
    return SCM_OK;
}

/* Sets child's attachment (parent SCM_SCENE_NONE: none) and resets the
 * tug points' chains; on failure everything is as it was. */
static scm_status set_attachment(scm_scene *sc, size_t child, size_t parent,
                                 const scm_attach_def *d, scm_error *err)
{
    smodel *mo = &sc->models[child];
    size_t old_parent = mo->parent;
    scm_attach_def old = mo->attach;
    scm_status st;
    mo->parent = parent;
    mo->attach = *d;
    st = reset_chains(sc, err);
    if (st != SCM_OK) {
        mo->parent = old_parent;
        mo->attach = old;
    }
    return st;
}

scm_status scm_scene_attach(scm_scene *sc, size_t child, size_t parent,
                            const scm_attach_def *def, scm_error *err)
{
    static const char fn[] = "scm_scene_attach";
    scm_attach_def d = scm_attach_default_def();
    scm_status st = scm__scene_check_model(sc, child, fn, err);
    if (st == SCM_OK)
        st = scm__scene_check_model(sc, parent, fn, err);
    if (st != SCM_OK)
        return st;
    st = scm__def_read(&d, def, sizeof d, fn, err);
    if (st != SCM_OK)
        return st;
    d.parent_follows = d.parent_follows != 0;
    st = check_attach(sc, child, parent, &d, fn, err);
    if (st == SCM_OK)
        st = scm__within(err, set_attachment(sc, child, parent, &d, err), fn);
    return st == SCM_OK ? scm__ok(err) : st;
}

scm_status scm_scene_detach(scm_scene *sc, size_t child, scm_error *err)
{
    static const char fn[] = "scm_scene_detach";
    scm_attach_def d = scm_attach_default_def();
    scm_status st = scm__scene_check_model(sc, child, fn, err);
    if (st == SCM_OK)
        st = scm__within(err, set_attachment(sc, child, SCM_SCENE_NONE, &d, err), fn);
    return st == SCM_OK ? scm__ok(err) : st;
}

scm_status scm_scene_model_parent(const scm_scene *sc, size_t m, size_t *parent,
                                  scm_attach_def *def, scm_error *err)
{
    static const char fn[] = "scm_scene_model_parent";
    scm_status st = scm__scene_check_model(sc, m, fn, err);
    if (st != SCM_OK)
        return st;
    if (def != NULL && (st = scm__def_write(def, &sc->models[m].attach, sizeof *def, fn,
                                            err)) != SCM_OK)
        return st;
    if (parent != NULL)
        *parent = sc->models[m].parent;
    return scm__ok(err);
}

/* ---- tugging through the chain ----------------------------------------- */

/* A tug of one scene tug point, as a target of scm_tugger_tug: the image
 * of the point through every model of its chain, at a trial state of the
 * chain's space. */
typedef struct chain_target {
    scm_scene *sc;
    const spoint *pt;
    schain *ch;
    double val[SCM_MAX_POINT_PARAMS]; /* the values of ch->key */
    gvalues values[SCM_MAX_ATTACH_DEPTH];
    scm__sparse_point sp;
} chain_target;

/* A target for point pt's chain ch, its keys' values in ct->val. */
static void chain_target_init(chain_target *ct, scm_scene *sc, const spoint *pt, schain *ch)
{
    size_t k;
    ct->sc = sc;
    ct->pt = pt;
    ct->ch = ch;
    for (k = 0; k < ch->n_models; k++) {
        memset(&ct->values[k], 0, sizeof ct->values[k]);
        ct->values[k].key_base = ch->base[k];
        ct->values[k].keys = ch->key ? ch->key + ch->key_start[k] : NULL;
        ct->values[k].vals = ct->val + ch->key_start[k];
        ct->values[k].n_keys = ch->key_start[k + 1] - ch->key_start[k];
    }
}

/* Model k's part of a state of the chain's space: the state itself for a
 * chain of one model. */
static const scm_state *part_of(const schain *ch, size_t k, const scm_state *s)
{
    size_t i, n;
    if (ch->space == NULL)
        return s;
    n = scm_space_factor_count(ch->part[k]->space);
    for (i = 0; i < n; i++) {
        size_t c = ch->column[k][i];
        ch->part[k]->simplex[i] = s->simplex[c];
        memcpy(SCM__STATE_WEIGHTS(ch->part[k], i), SCM__STATE_WEIGHTS(s, c),
               SCM__STATE_SIMPLEX_SIZE(s, c) * sizeof(double));
    }
    return ch->part[k];
}

/* The image of the point and its derivatives with respect to the keyed
 * parameters, for the values in ct->values. */
static scm_status image(chain_target *ct, scm_error *err)
{
    return chain_point(ct->sc, ct->ch->model, ct->ch->n_models, ct->pt->graphic_point,
                       ct->values, &ct->sp, err);
}

/* Which model a key belongs to. */
static size_t model_of_key(const schain *ch, size_t key)
{
    size_t k = ch->n_models - 1;
    while (k > 0 && key < ch->base[k])
        k--;
    return k;
}

/* Finds the keys the image depends on (by evaluating it with no values)
 * and lays them out per model, at the chain's building: which parameters
 * they are follows from the graphics' bindings alone, which never change. */
static scm_status chain_keys(scm_scene *sc, const spoint *pt, schain *ch, scm_error *err)
{
    chain_target ct;
    size_t k, i, n = 0, base = 0;
    scm_status st;
    for (k = 0; k < ch->n_models; k++) {
        ch->base[k] = base;
        base += scm_model_param_count(sc->models[ch->model[k]].model);
    }
    chain_target_init(&ct, sc, pt, ch); /* no keys yet: n_keys 0 */
    st = image(&ct, err);
    if (st != SCM_OK)
        return st;
    if (ct.sp.n > 0 && (ch->key = scm__calloc(&ch->alloc, 2 * ct.sp.n, sizeof(size_t))) == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
    ch->key_of = ch->key ? ch->key + ct.sp.n : NULL;
    for (k = 0; k < ch->n_models; k++) { /* by model, in model order */
        ch->key_start[k] = n;
        for (i = 0; i < ct.sp.n; i++)
            if (model_of_key(ch, ct.sp.key[i]) == k) {
                ch->key_of[i] = n;
                ch->key[n++] = ct.sp.key[i] - ch->base[k];
            }
    }
    ch->key_start[ch->n_models] = n;
    return SCM_OK;
}

/* Column offsets of each factor's zone weights in state s. */
static void zone_offsets(const scm_state *s, size_t *off)
{
    size_t i, n = scm_space_factor_count(s->space), total = 0;
    for (i = 0; i < n; i++) {
        off[i] = total;
        total += SCM__STATE_SIMPLEX_SIZE(s, i);
    }
}

/* Room for count doubles in the chain's scratch (NULL: out of memory). */
static double *chain_rows(schain *ch, size_t count)
{
    if (count > ch->rows_cap) {
        double *grown = scm__calloc(&ch->alloc, count, sizeof(double));
        if (grown == NULL)
            return NULL;
        scm__free(&ch->alloc, ch->rows);
        ch->rows = grown;
        ch->rows_cap = count;
    }
    return ch->rows;
}

static scm_status eval_chain(void *user_data, const scm_state *trial, double *values,
                             double *jac, size_t rows, size_t cols, scm_error *err)
{
    chain_target *ct = user_data;
    schain *ch = ct->ch;
    const scm_state *part[SCM_MAX_ATTACH_DEPTH];
    size_t k, j, chain_off[SCM_MAX_FACTORS], row_at[SCM_MAX_ATTACH_DEPTH];
    size_t m_cols[SCM_MAX_ATTACH_DEPTH], m_off[SCM_MAX_FACTORS], off_of = SCM__NONE_MODEL;
    size_t total;
    scm_status st;
    (void)rows;
    for (k = 0; k < ch->n_models; k++) { /* each model's keys in one walk */
        part[k] = part_of(ch, k, trial);
        scm__instance_trial_values(ct->sc->models[ch->model[k]].inst, part[k],
                                   ct->values[k].keys, ct->values[k].n_keys,
                                   ct->val + ch->key_start[k], NULL);
    }
    st = image(ct, err);
    if (st != SCM_OK)
        return st;
    values[0] = ct->sp.xy[0];
    values[1] = ct->sp.xy[1];
    if (jac == NULL)
        return SCM_OK;
    /* d(image)/d(weights): per parameter its d(image) times its row of the
     * model's Jacobian (each model's rows in one walk), each model's
     * columns put in the chain's, the parameters in the image's order. */
    for (k = 0, total = 0; k < ch->n_models; k++) {
        row_at[k] = total;
        m_cols[k] = scm_state_zone_weight_count(part[k]);
        total += ct->values[k].n_keys * m_cols[k];
    }
    if (total > 0 && chain_rows(ch, total) == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
    for (k = 0; k < ch->n_models; k++)
        if (ct->values[k].n_keys > 0)
            scm__instance_trial_values(ct->sc->models[ch->model[k]].inst, part[k],
                                       ct->values[k].keys, ct->values[k].n_keys, NULL,
                                       ch->rows + row_at[k]);
    memset(jac, 0, 2 * cols * sizeof(double));
    zone_offsets(trial, chain_off);
    for (j = 0; j < ct->sp.n; j++) {
        size_t i, c, n;
        double dx = ct->sp.dxy[j][0], dy = ct->sp.dxy[j][1];
        const double *row;
        k = model_of_key(ch, ct->sp.key[j]);
        row = ch->rows + row_at[k] + (ch->key_of[j] - ch->key_start[k]) * m_cols[k];
        if (k != off_of) /* the image's keys come model by model */
            zone_offsets(part[off_of = k], m_off);
        n = scm_space_factor_count(part[k]->space);
        for (i = 0; i < n; i++) {
            size_t size = SCM__STATE_SIMPLEX_SIZE(part[k], i);
            const double *r = row + m_off[i];
            double *jx = jac + chain_off[ch->column[k][i]], *jy = jx + cols;
            for (c = 0; c < size; c++) {
                jx[c] += dx * r[c];
                jy[c] += dy * r[c];
            }
        }
    }
    return SCM_OK;
}

/* Told of every committed move: the chain's models accumulate their
 * hysteresis, and (for a chain of its own space) follow the move. */
static void chain_moved(void *user_data, const scm_state *from, const scm_state *to,
                        int crossed)
{
    chain_target *ct = user_data;
    const schain *ch = ct->ch;
    size_t k;
    (void)from;
    for (k = 0; k < ch->n_models; k++) {
        scm_instance *inst = ct->sc->models[ch->model[k]].inst;
        const scm_state *next = part_of(ch, k, to);
        if (!crossed)
            scm__instance_accumulate(inst, inst->state, next);
        if (ch->space != NULL)
            scm_state_copy(inst->state, next, NULL);
    }
}

static int chain_accumulates(const scm_scene *sc, const schain *ch)
{
    size_t k;
    for (k = 0; k < ch->n_models; k++)
        if (scm__instance_accumulates(sc->models[ch->model[k]].inst))
            return 1;
    return 0;
}

/* Whether scene factor f may move in a tug of pt: a factor of a follower
 * and not locked by the point, the caller or a driver. */
static int is_free(const scm_scene *sc, const spoint *pt, const schain *ch, size_t f,
                   const size_t *extra, size_t n_extra)
{
    size_t k, i;
    int follower = 0;
    if (sc->factors[f].driven)
        return 0;
    for (i = 0; i < pt->n_locked; i++)
        if (pt->locked[i] == f)
            return 0;
    for (i = 0; i < n_extra; i++)
        if (extra[i] == f)
            return 0;
    for (k = 0; k < ch->n_followers; k++) {
        const smodel *mo = &sc->models[ch->model[k]];
        for (i = 0; i < mo->n_factors; i++)
            follower |= mo->factor[i] == f;
    }
    return follower;
}

/* The chain's own state (if any) from the scene factors' states. */
static void load_chain_state(const scm_scene *sc, schain *ch)
{
    size_t c;
    for (c = 0; c < ch->n_factors && ch->space != NULL; c++) {
        const scm_state *fs = sc->factors[ch->factor[c]].state;
        ch->state->simplex[c] = fs->simplex[0];
        memcpy(SCM__STATE_WEIGHTS(ch->state, c), SCM__STATE_WEIGHTS(fs, 0),
               SCM__STATE_SIMPLEX_SIZE(fs, 0) * sizeof(double));
    }
}

/* The chain's state from the scene, and each model's state and actual
 * values kept to restore after a failure. */
static scm_status begin_tug(scm_scene *sc, schain *ch, scm_error *err)
{
    size_t k;
    load_chain_state(sc, ch);
    for (k = 0; k < ch->n_models; k++) {
        scm_instance *inst = sc->models[ch->model[k]].inst;
        scm_status st = scm__instance_save(inst, err);
        if (st != SCM_OK)
            return st;
        if (ch->space != NULL)
            scm_state_copy(ch->before[k], inst->state, NULL);
    }
    return SCM_OK;
}

static void undo_tug(scm_scene *sc, schain *ch)
{
    size_t k;
    for (k = 0; k < ch->n_models; k++) {
        scm_instance *inst = sc->models[ch->model[k]].inst;
        scm__instance_restore(inst);
        if (ch->space != NULL)
            scm_state_copy(inst->state, ch->before[k], NULL);
    }
}

/* After a tug: the chain's models at the new state (when no hook moved
 * them), the scene factors from it, then every other model sharing them. */
static scm_status end_tug(scm_scene *sc, schain *ch, const scm_state *s, int hooked,
                          scm_error *err)
{
    unsigned char *changed = sc->factor_marks;
    size_t c, k;
    memset(changed, 0, sc->n_factors);
    for (k = 0; k < ch->n_models && ch->space != NULL && !hooked; k++)
        scm_state_copy(sc->models[ch->model[k]].inst->state, part_of(ch, k, s), NULL);
    for (c = 0; c < ch->n_factors; c++) {
        sfactor *f = &sc->factors[ch->factor[c]];
        f->state->simplex[0] = s->simplex[c];
        memcpy(SCM__STATE_WEIGHTS(f->state, 0), SCM__STATE_WEIGHTS(s, c),
               SCM__STATE_SIMPLEX_SIZE(s, c) * sizeof(double));
        changed[ch->factor[c]] = 1;
    }
    return scm__scene_sync(sc, changed, ch->model, ch->n_models, err);
}

/* The tugger of pt's chain: the chain's own, or its one model's, made at
 * the model's first tug. */
static scm_status chain_tugger(scm_scene *sc, const spoint *pt, const schain *ch,
                               scm_tugger **out, scm_error *err)
{
    smodel *mo = &sc->models[pt->model];
    scm_tugger **slot = sc->family ? &sc->family->tugger[pt->model] : &mo->tugger;
    scm_tugger_def def = scm_tugger_default_def();
    scm_status st = SCM_OK;
    if (ch->space != NULL) {
        *out = ch->tugger;
        return SCM_OK;
    }
    def.allocator = sc->family ? &sc->family->alloc : &sc->alloc;
    if (*slot == NULL)
        st = scm_tugger_create(&def, scm_model_space(mo->model), 2, slot, err);
    *out = *slot;
    return st;
}

/* The state a tug of pt moves: the chain's own, or its one model's. */
static scm_state *tugged_state(const scm_scene *sc, const spoint *pt, const schain *ch)
{
    return ch->space ? ch->state : sc->models[pt->model].inst->state;
}

scm_status scm__scene_tug(scm_scene *sc, size_t p, const double *goal, const size_t *extra,
                          size_t n_extra, const scm_tug_options *opts,
                          scm_tug_report *report, double *reached, scm_error *err)
{
    spoint *pt = &sc->points[p];
    schain *ch;
    scm_tug_options o = scm_tug_default_options();
    scm_tug_target target = scm_tug_target_init();
    size_t locked[SCM_MAX_FACTORS], n_locked = 0, c;
    chain_target ct;
    scm_tugger *tugger;
    scm_state *s;
    /* An older caller's struct is shorter: only as much as it holds is read. */
    scm_status st = scm__def_read(&o, opts, sizeof o, "scm_scene_tug", err);
    if (st == SCM_OK)
        st = point_chain(sc, pt, &ch, err);
    if (st == SCM_OK)
        st = chain_tugger(sc, pt, ch, &tugger, err);
    if (st != SCM_OK)
        return st;
    for (c = 0; c < ch->n_factors; c++)
        if (!is_free(sc, pt, ch, ch->factor[c], extra, n_extra))
            locked[n_locked++] = c;
    o.locked_factors = locked;
    o.n_locked_factors = n_locked;
    chain_target_init(&ct, sc, pt, ch);
    target.rows = 2;
    target.goal = goal;
    target.eval = eval_chain;
    target.user_data = &ct;
    target.moved = chain_accumulates(sc, ch) ? chain_moved : NULL;
    st = begin_tug(sc, ch, err); /* changes nothing when it fails */
    if (st != SCM_OK)
        return st;
    s = tugged_state(sc, pt, ch);
    st = scm_tugger_tug(tugger, s, &target, &o, report, err);
    if (st != SCM_OK) {
        undo_tug(sc, ch);
        return st;
    }
    st = end_tug(sc, ch, s, target.moved != NULL, err);
    if (st == SCM_OK && reached != NULL)
        memcpy(reached, scm__tugger_values(tugger), 2 * sizeof(double));
    return st;
}

scm_status scm__scene_point_image(const scm_scene *scene, size_t p, double xy[2], int *done,
                                  scm_error *err)
{
    scm_scene *sc = (scm_scene *)scene; /* evaluation writes scratch only */
    schain *ch = scm__point_chain(sc, p);
    chain_target ct;
    size_t k;
    scm_status st;
    *done = 0;
    if (ch == NULL)
        return SCM_OK;
    chain_target_init(&ct, sc, &sc->points[p], ch);
    for (k = 0; k < ch->n_models; k++) {
        scm_instance *inst = sc->models[ch->model[k]].inst;
        scm__instance_trial_values(inst, inst->state, ct.values[k].keys,
                                   ct.values[k].n_keys, ct.val + ch->key_start[k], NULL);
    }
    st = image(&ct, err);
    if (st != SCM_OK)
        return st;
    xy[0] = ct.sp.xy[0];
    xy[1] = ct.sp.xy[1];
    *done = 1;
    return SCM_OK;
}

scm_status scm_scene_tug_point_jacobian(const scm_scene *scene, size_t p, double *jac,
                                        size_t jac_len, scm_error *err)
{
    static const char fn[] = "scm_scene_tug_point_jacobian";
    scm_scene *sc = (scm_scene *)scene; /* evaluation writes scratch only */
    chain_target ct;
    schain *ch;
    const scm_state *s;
    double xy[2], *zone_jac;
    size_t f, total = 0, cols, c, zone_col = 0;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, sc, "scene");
    SCM__CHECK_ARG(err, fn, jac);
    if (p >= sc->n_points)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: tug point %zu is out of range (%zu "
                         "tug points)", fn, p, sc->n_points);
    for (f = 0; f < sc->n_factors; f++)
        total += scm_complex_symbol_count(sc->factors[f].complex);
    if (jac_len != 2 * total)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the Jacobian is 2 x %zu = %zu values, "
                         "buffer holds %zu", fn, total, 2 * total, jac_len);
    st = point_chain(sc, &sc->points[p], &ch, err);
    if (st != SCM_OK)
        return scm__within(err, st, fn);
    load_chain_state(sc, ch);
    s = tugged_state(sc, &sc->points[p], ch);
    cols = scm_state_zone_weight_count(s);
    zone_jac = scm__calloc(&sc->alloc, 2 * cols, sizeof(double));
    if (zone_jac == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    chain_target_init(&ct, sc, &sc->points[p], ch);
    st = eval_chain(&ct, s, xy, zone_jac, 2, cols, err);
    if (st == SCM_OK) { /* zone columns to the dense columns of each factor */
        memset(jac, 0, 2 * total * sizeof(double));
        for (c = 0; c < ch->n_factors; c++) {
            size_t first = 0, size = SCM__STATE_SIMPLEX_SIZE(s, c), i;
            const size_t *syms = SCM__STATE_SIMPLEX_SYMBOLS(s, c);
            for (f = 0; f < ch->factor[c]; f++)
                first += scm_complex_symbol_count(sc->factors[f].complex);
            for (i = 0; i < size; i++) {
                jac[first + syms[i]] = zone_jac[zone_col + i];
                jac[total + first + syms[i]] = zone_jac[cols + zone_col + i];
            }
            zone_col += size;
        }
    }
    scm__free(&sc->alloc, zone_jac);
    return st == SCM_OK ? scm__ok(err) : st;
}
