/* hysteresis.c: relative and actual values (appendix A.2): per-zone data of
 * semi- and non-conservative parameters, and model instances that
 * accumulate actual values as their state moves. */
#include <math.h>
#include <string.h>

#include "hysteresis.h"
#include "tug.h"

/* ---- zone corners ------------------------------------------------------ */

/* A walk over the zone of `zone_of` whose weights are those `weights_of`
 * gives the same symbols (0 for symbols outside its owning simplices), in
 * scratch (one slot per zone weight). With zone_of == weights_of this is
 * the state's own zone walk. */
static void aligned_walk(scm__zone_walk *z, const scm_state *zone_of,
                         const scm_state *weights_of, double *scratch)
{
    size_t i, j, at = 0;
    scm__walk_start(z, zone_of);
    if (zone_of == weights_of)
        return;
    for (i = 0; i < z->k; i++) {
        const scm_complex *c = zone_of->space->factors[i];
        const double *w = SCM__STATE_WEIGHTS(weights_of, i);
        for (j = 0; j < z->size[i]; j++) {
            size_t pos = scm__simplex_position(c, weights_of->simplex[i], z->symbols[i][j]);
            scratch[at + j] = pos == SCM__NONE ? 0.0 : w[pos];
        }
        z->weights[i] = scratch + at;
        at += z->size[i];
    }
}

/* The vertices of a zone's corners, in zone-data order, without a state. */
typedef struct corner_iter {
    const scm_space *space;
    size_t simplices[SCM_MAX_FACTORS];
    size_t corner[SCM_MAX_FACTORS];
} corner_iter;

static void corner_start(corner_iter *it, const scm_space *space, size_t zone)
{
    size_t i;
    it->space = space;
    for (i = 0; i < space->n_factors; i++) {
        it->simplices[i] = (zone / space->zone_stride[i]) % space->factors[i]->n_simplices;
        it->corner[i] = 0;
    }
}

static size_t corner_vertex(const corner_iter *it)
{
    size_t i, v = 0;
    for (i = 0; i < it->space->n_factors; i++) {
        const scm_complex *cx = it->space->factors[i];
        v += cx->simplex_symbols[cx->simplex_start[it->simplices[i]] + it->corner[i]] *
             it->space->vertex_stride[i];
    }
    return v;
}

static int corner_next(corner_iter *it)
{
    size_t k = it->space->n_factors;
    while (k-- > 0) {
        const scm_complex *cx = it->space->factors[k];
        size_t s = it->simplices[k];
        if (++it->corner[k] < cx->simplex_start[s + 1] - cx->simplex_start[s])
            return 1;
        it->corner[k] = 0;
    }
    return 0;
}

scm_status scm_space_zone_corners(const scm_space *space, size_t zone, size_t *vertices,
                                  size_t n, scm_error *err)
{
    static const char fn[] = "scm_space_zone_corners";
    corner_iter it;
    size_t c = 0;
    SCM__CHECK_ARG(err, fn, space);
    SCM__CHECK_ARG(err, fn, vertices);
    if (zone >= space->zone_count)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: zone %zu is out of range (%zu "
                         "zones)", fn, zone, space->zone_count);
    if (n != scm_space_zone_corner_count(space, zone))
        return scm__fail(err, SCM_ERR_SIZE, "%s: zone %zu has %zu corners, buffer holds "
                         "%zu", fn, zone, scm_space_zone_corner_count(space, zone), n);
    corner_start(&it, space, zone);
    do
        vertices[c++] = corner_vertex(&it);
    while (corner_next(&it));
    return scm__ok(err);
}

/* ---- zone data --------------------------------------------------------- */


static void remove_entries(scm_model *m, size_t param)
{
    size_t i, kept = 0;
    for (i = 0; i < m->n_hyst; i++) {
        if (m->hyst[i].param == param)
            scm__free(&m->alloc, m->hyst[i].data);
        else
            m->hyst[kept++] = m->hyst[i];
    }
    m->n_hyst = kept;
}

scm_status scm_model_set_param_mode(scm_model *m, size_t param, scm_param_mode mode,
                                    scm_error *err)
{
    static const char fn[] = "scm_model_set_param_mode";
    SCM__CHECK_PARAM(err, fn, m, "model");
    if (param >= m->n_params)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: parameter %zu is out of range (%zu "
                         "parameters)", fn, param, m->n_params);
    if (mode != SCM_PARAM_CONSERVATIVE && mode != SCM_PARAM_SEMI_CONSERVATIVE &&
        mode != SCM_PARAM_NON_CONSERVATIVE)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: unknown mode %d for parameter "
                         "'%s'", fn, (int)mode, m->param_names[param]);
    if (m->param_mode[param] != (unsigned char)mode)
        remove_entries(m, param);
    m->n_hysteretic -= m->param_mode[param] != SCM_PARAM_CONSERVATIVE;
    m->n_hysteretic += mode != SCM_PARAM_CONSERVATIVE;
    m->param_mode[param] = (unsigned char)mode;
    scm__model_changed(m);
    return scm__ok(err);
}

scm_param_mode scm_model_param_mode(const scm_model *m, size_t param)
{
    if (m == NULL || param >= m->n_params)
        return SCM_PARAM_CONSERVATIVE;
    return (scm_param_mode)m->param_mode[param];
}

/* Checks param, zone and the mode the data is for; *corners receives the
 * zone's corner count. */
static scm_status check_data_target(const scm_model *m, size_t param, size_t zone,
                                    scm_param_mode mode, const char *fn, size_t *corners,
                                    scm_error *err)
{
    SCM__CHECK_PARAM(err, fn, m, "model");
    if (param >= m->n_params)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: parameter %zu is out of range (%zu "
                         "parameters)", fn, param, m->n_params);
    if (zone >= m->space->zone_count)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: zone %zu is out of range (%zu "
                         "zones)", fn, zone, m->space->zone_count);
    if (m->param_mode[param] != (unsigned char)mode)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: parameter '%s' is not %s",
                         fn, m->param_names[param],
                         mode == SCM_PARAM_SEMI_CONSERVATIVE ? "semi-conservative"
                                                             : "non-conservative");
    *corners = scm_space_zone_corner_count(m->space, zone);
    return SCM_OK;
}

/* Stores a copy of n values as (param, zone)'s data, replacing any. The
 * model is unchanged when memory runs out. */
static scm_status store_entry(scm_model *m, size_t param, size_t zone, const double *v,
                              size_t n, const char *fn, scm_error *err)
{
    int found;
    size_t at = scm__model_find_zone_data(m, param, zone, &found);
    double *copy = scm__calloc(&m->alloc, n, sizeof(double));
    if (copy == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    memcpy(copy, v, n * sizeof(double));
    scm__model_changed(m);
    if (found) {
        scm__free(&m->alloc, m->hyst[at].data);
        m->hyst[at].data = copy;
        return scm__ok(err);
    }
    if (m->n_hyst == m->hyst_capacity) {
        size_t cap = m->hyst_capacity ? 2 * m->hyst_capacity : 8;
        struct scm__hyst_entry *grown = scm__calloc(&m->alloc, cap, sizeof *grown);
        if (grown == NULL) {
            scm__free(&m->alloc, copy);
            return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
        }
        if (m->n_hyst > 0)
            memcpy(grown, m->hyst, m->n_hyst * sizeof *grown);
        scm__free(&m->alloc, m->hyst);
        m->hyst = grown;
        m->hyst_capacity = cap;
    }
    memmove(m->hyst + at + 1, m->hyst + at, (m->n_hyst - at) * sizeof *m->hyst);
    m->hyst[at].param = param;
    m->hyst[at].zone = zone;
    m->hyst[at].data = copy;
    m->n_hyst++;
    return scm__ok(err);
}

scm_status scm_model_set_zone_relative(scm_model *m, size_t param, size_t zone,
                                       const double *values, size_t n, scm_error *err)
{
    static const char fn[] = "scm_model_set_zone_relative";
    size_t corners, i;
    scm_status st = check_data_target(m, param, zone, SCM_PARAM_SEMI_CONSERVATIVE, fn,
                                      &corners, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, values);
    if (n != corners)
        return scm__fail(err, SCM_ERR_SIZE, "%s: zone %zu has %zu corners, %zu values "
                         "given", fn, zone, corners, n);
    for (i = 0; i < n; i++)
        if (!isfinite(values[i])) {
            char zname[256], cname[256];
            scm__zone_name(m->space, zone, zname, sizeof zname);
            scm__corner_name(m->space, zone, i, cname, sizeof cname);
            return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: parameter '%s', zone %s, "
                             "corner %s (%zu) is %g", fn, m->param_names[param], zname,
                             cname, i, values[i]);
        }
    return store_entry(m, param, zone, values, n, fn, err);
}

scm_status scm_model_set_zone_differences(scm_model *m, size_t param, size_t zone,
                                          const double *dx, size_t n_values,
                                          scm_error *err)
{
    static const char fn[] = "scm_model_set_zone_differences";
    size_t corners, i;
    scm_status st = check_data_target(m, param, zone, SCM_PARAM_NON_CONSERVATIVE, fn,
                                      &corners, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, dx);
    if (n_values != corners * corners)
        return scm__fail(err, SCM_ERR_SIZE, "%s: zone %zu has %zu corners, so %zu "
                         "differences, %zu given", fn, zone, corners, corners * corners,
                         n_values);
    for (i = 0; i < n_values; i++) {
        int bad_value = !isfinite(dx[i]);
        if (bad_value || (i / corners == i % corners && dx[i] != 0.0)) {
            char zname[256], from[256], to[256];
            scm__zone_name(m->space, zone, zname, sizeof zname);
            scm__corner_name(m->space, zone, i / corners, from, sizeof from);
            scm__corner_name(m->space, zone, i % corners, to, sizeof to);
            return scm__fail(err, bad_value ? SCM_ERR_NOT_FINITE : SCM_ERR_INVALID_ARGUMENT,
                             "%s: parameter '%s', zone %s: dx(%s, %s) is %g%s", fn,
                             m->param_names[param], zname, from, to, dx[i],
                             bad_value ? "" : ", but a corner's difference to itself must "
                                              "be 0");
        }
    }
    return store_entry(m, param, zone, dx, n_values, fn, err);
}

/* Fallbacks from the vertex configurations: x[v][p] at each corner, or the
 * differences x[v'][p] - x[v][p]. */
static void fallback(const scm_model *m, size_t param, size_t zone, int differences,
                     double *out, size_t corners)
{
    corner_iter a, b;
    size_t i = 0, j;
    corner_start(&a, m->space, zone);
    do {
        double xa = m->configs[corner_vertex(&a) * m->n_params + param];
        if (!differences) {
            out[i++] = xa;
            continue;
        }
        corner_start(&b, m->space, zone);
        j = 0;
        do
            out[i * corners + j++] = m->configs[corner_vertex(&b) * m->n_params + param] - xa;
        while (corner_next(&b));
        i++;
    } while (corner_next(&a));
}

static scm_status get_data(const scm_model *m, size_t param, size_t zone,
                           scm_param_mode mode, double *out, size_t n, int *own,
                           const char *fn, scm_error *err)
{
    size_t corners, want;
    const double *data;
    scm_status st = check_data_target(m, param, zone, mode, fn, &corners, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_PARAM(err, fn, out, mode == SCM_PARAM_NON_CONSERVATIVE ? "dx" : "values");
    want = mode == SCM_PARAM_NON_CONSERVATIVE ? corners * corners : corners;
    if (n != want)
        return scm__fail(err, SCM_ERR_SIZE, "%s: zone %zu needs %zu values, buffer holds "
                         "%zu", fn, zone, want, n);
    data = scm__model_zone_data(m, param, zone);
    if (own != NULL)
        *own = data != NULL;
    if (data != NULL) {
        memcpy(out, data, n * sizeof(double));
        return scm__ok(err);
    }
    fallback(m, param, zone, mode == SCM_PARAM_NON_CONSERVATIVE, out, corners);
    return scm__ok(err);
}

scm_status scm_model_get_zone_relative(const scm_model *m, size_t param, size_t zone,
                                       double *values, size_t n, int *own, scm_error *err)
{
    return get_data(m, param, zone, SCM_PARAM_SEMI_CONSERVATIVE, values, n, own,
                    "scm_model_get_zone_relative", err);
}

scm_status scm_model_get_zone_differences(const scm_model *m, size_t param, size_t zone,
                                          double *dx, size_t n_values, int *own,
                                          scm_error *err)
{
    return get_data(m, param, zone, SCM_PARAM_NON_CONSERVATIVE, dx, n_values, own,
                    "scm_model_get_zone_differences", err);
}

scm_status scm_model_clear_zone_data(scm_model *m, size_t param, size_t zone,
                                     scm_error *err)
{
    static const char fn[] = "scm_model_clear_zone_data";
    int found;
    size_t at;
    SCM__CHECK_PARAM(err, fn, m, "model");
    if (param >= m->n_params || zone >= m->space->zone_count)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: parameter %zu or zone %zu is out "
                         "of range", fn, param, zone);
    at = scm__model_find_zone_data(m, param, zone, &found);
    if (found) {
        scm__free(&m->alloc, m->hyst[at].data);
        memmove(m->hyst + at, m->hyst + at + 1, (m->n_hyst - at - 1) * sizeof *m->hyst);
        m->n_hyst--;
        scm__model_changed(m);
    }
    return scm__ok(err);
}

scm_status scm_model_data_zones(const scm_model *m, size_t param, size_t *zones,
                                size_t capacity, size_t *count, scm_error *err)
{
    static const char fn[] = "scm_model_data_zones";
    size_t i, n = 0;
    SCM__CHECK_PARAM(err, fn, m, "model");
    SCM__CHECK_ARG(err, fn, count);
    if (capacity > 0)
        SCM__CHECK_ARG(err, fn, zones);
    if (param >= m->n_params)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: parameter %zu is out of range",
                         fn, param);
    for (i = 0; i < m->n_hyst; i++)
        if (m->hyst[i].param == param) {
            if (n < capacity)
                zones[n] = m->hyst[i].zone;
            n++;
        }
    *count = n;
    return scm__ok(err);
}

/* ---- accumulation kernels ---------------------------------------------- */

/* A parameter's data in one zone: its own, or NULL for the fallback. */
typedef struct zone_param {
    const scm_model *m;
    size_t param, corners;
    const double *data;
} zone_param;

static void zone_param_init(zone_param *h, const scm_model *m, size_t param,
                            const scm_state *s)
{
    size_t zone = scm_state_zone(s);
    h->m = m;
    h->param = param;
    h->corners = scm_space_zone_corner_count(m->space, zone);
    h->data = scm__model_zone_data(m, param, zone);
}

static double corner_relative(const zone_param *h, size_t c, size_t vertex)
{
    return h->data ? h->data[c] : h->m->configs[vertex * h->m->n_params + h->param];
}

static double corner_difference(const zone_param *h, size_t c, size_t v, size_t c2,
                                size_t v2)
{
    const double *x = h->m->configs;
    size_t P = h->m->n_params;
    return h->data ? h->data[c * h->corners + c2] : x[v2 * P + h->param] - x[v * P + h->param];
}

/* What a move from `from` to `to` adds to a hysteretic parameter, computed
 * in to's zone (from's weights read in that zone: `from` is in it, or on
 * its boundary). With grad not NULL, also its gradient with respect to
 * to's zone weights (grad must hold that many values, zeroed). scratch
 * holds one double per zone weight. */
static double increment(const scm_model *m, size_t param, const scm_state *from,
                        const scm_state *to, double *scratch, double *grad)
{
    zone_param h;
    scm__zone_walk zt, zf;
    size_t c2 = 0;
    double total = 0.0;
    zone_param_init(&h, m, param, to);
    scm__walk_start(&zt, to);
    aligned_walk(&zf, to, from, scratch);
    if (m->param_mode[param] == SCM_PARAM_SEMI_CONSERVATIVE) {
        /* The change of the zone's multilinear relative value. */
        do {
            size_t v = scm__walk_vertex(&zt);
            double rel = corner_relative(&h, c2, v);
            total += (scm__walk_weight(&zt) - scm__walk_weight(&zf)) * rel;
            if (grad != NULL)
                scm__walk_add_gradient(&zt, rel, grad);
            c2++;
            scm__walk_next(&zf);
        } while (scm__walk_next(&zt));
        return total;
    }
    /* sum_v sum_v' lambda(v) dx(v, v') lambda'(v'): for each corner v' of
     * the destination, y(v') = sum_v lambda(v) dx(v, v'). */
    do {
        size_t v2 = scm__walk_vertex(&zt), c = 0;
        double y = 0.0;
        scm__zone_walk inner = zf;
        do {
            double lf = scm__walk_weight(&inner);
            if (lf != 0.0)
                y += lf * corner_difference(&h, c, scm__walk_vertex(&inner), c2, v2);
            c++;
        } while (scm__walk_next(&inner));
        total += scm__walk_weight(&zt) * y;
        if (grad != NULL)
            scm__walk_add_gradient(&zt, y, grad);
        c2++;
    } while (scm__walk_next(&zt));
    return total;
}

/* The relative value at s: the map's value (the zone's multilinear
 * relative value for a semi-conservative parameter, see model.h). */
static double relative_value(const scm_model *m, size_t param, const scm_state *s)
{
    double value;
    scm__model_eval_zone(m, s, &param, 1, &value);
    return value;
}

/* ---- instances --------------------------------------------------------- */

scm_instance_def scm_instance_default_def(void)
{
    scm_instance_def def;
    memset(&def, 0, sizeof def);
    def.struct_size = sizeof def;
    return def;
}

/* The rule's name (docs/design.md); scm_instance_default_def stays for 0.1's hosts. */
scm_instance_def scm_instance_def_init(void)
{
    return scm_instance_default_def();
}

static int is_hysteretic(const scm_model *m, size_t p)
{
    return m->param_mode[p] != SCM_PARAM_CONSERVATIVE;
}

void scm_instance_destroy(scm_instance *inst)
{
    scm_allocator a;
    if (inst == NULL)
        return;
    a = inst->alloc;
    scm_state_destroy(inst->state);
    scm_state_destroy(inst->leg_a);
    scm_state_destroy(inst->leg_b);
    scm__free(&a, inst->actual);
    scm__free(&a, inst->saved);
    scm__free(&a, inst->scratch);
    scm__free(&a, inst->row);
    scm_model_destroy(inst->model);
    scm__free(&a, inst);
}

scm_status scm_instance_create(const scm_instance_def *def, scm_model *model,
                               scm_instance **out, scm_error *err)
{
    static const char fn[] = "scm_instance_create";
    scm_allocator alloc;
    scm_instance *inst;
    scm_state *states[3] = {NULL, NULL, NULL};
    scm_status st;
    size_t i;
    const scm_state *start;
    SCM__CHECK_ARG(err, fn, model);
    SCM__CHECK_ARG(err, fn, out);
    st = SCM__DEF_ALLOCATOR(def, &model->alloc, &alloc, fn, err);
    if (st != SCM_OK)
        return st;
    start = def != NULL && SCM__DEF_HAS(def, scm_instance_def, state) ? def->state : NULL;
    if (start != NULL && start->space != model->space)
        return scm__fail(err, SCM_ERR_MISMATCH, "%s: def->state belongs to another space "
                         "than the model", fn);
    inst = scm__calloc(&alloc, 1, sizeof *inst);
    if (inst == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    inst->alloc = alloc;
    inst->model = scm_model_reference(model);
    for (i = 0; i < 3 && st == SCM_OK; i++) {
        scm_state_def sdef = scm_state_default_def();
        sdef.allocator = &alloc;
        st = scm_state_create(&sdef, model->space, &states[i], err);
    }
    inst->state = states[0];
    inst->leg_a = states[1];
    inst->leg_b = states[2];
    inst->actual = scm__calloc(&alloc, model->n_params, sizeof(double));
    inst->scratch = scm__calloc(&alloc, model->space->slot_offset[model->space->n_factors],
                                sizeof(double));
    inst->row = scm__calloc(&alloc, model->space->slot_offset[model->space->n_factors],
                            sizeof(double));
    if (st == SCM_OK && (!inst->actual || !inst->scratch || !inst->row))
        st = scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    if (st != SCM_OK) {
        scm_instance_destroy(inst);
        return scm__within(err, st, fn); /* a state's refusal */
    }
    if (start != NULL)
        scm_state_copy(inst->state, start, NULL);
    scm_instance_reset_actual(inst, NULL);
    *out = inst;
    return scm__ok(err);
}

scm_model *scm_instance_model(const scm_instance *inst) { return inst ? inst->model : NULL; }

const scm_state *scm_instance_state(const scm_instance *inst)
{
    return inst ? inst->state : NULL;
}

int scm__instance_accumulates(const scm_instance *inst)
{
    return inst->model->n_hysteretic > 0;
}

scm_status scm__instance_save(scm_instance *inst, scm_error *err)
{
    size_t n = inst->model->n_params;
    if (!scm__instance_accumulates(inst))
        return SCM_OK;
    if (inst->saved == NULL && (inst->saved = scm__calloc(&inst->alloc, n, sizeof(double))) ==
                                   NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "out of memory");
    memcpy(inst->saved, inst->actual, n * sizeof(double));
    return SCM_OK;
}

void scm__instance_restore(scm_instance *inst)
{
    if (scm__instance_accumulates(inst))
        memcpy(inst->actual, inst->saved, inst->model->n_params * sizeof(double));
}

void scm__instance_accumulate(scm_instance *inst, const scm_state *from,
                              const scm_state *to)
{
    const scm_model *m = inst->model;
    size_t p;
    for (p = 0; p < m->n_params; p++)
        if (is_hysteretic(m, p))
            inst->actual[p] += increment(m, p, from, to, inst->scratch, NULL);
}

/* Factor i's stop on the face shared by its old simplex (in a) and the new
 * one: a's weights on the face renormalised, else to's, else the face's
 * centre. Writes it into a (old simplex) and b (new simplex); returns 0
 * when the simplices share no face. */
static int face_stop(scm_state *a, scm_state *b, const scm_state *to, size_t i)
{
    const scm_complex *cx = a->space->factors[i];
    size_t j, size = SCM__STATE_SIMPLEX_SIZE(a, i), face = 0;
    const size_t *symbols = SCM__STATE_SIMPLEX_SYMBOLS(a, i);
    double *w = SCM__STATE_WEIGHTS(a, i), on_old = 0.0, on_new = 0.0;
    for (j = 0; j < size; j++) {
        size_t pos = scm__simplex_position(cx, to->simplex[i], symbols[j]);
        if (pos == SCM__NONE) {
            w[j] = -1.0; /* mark: not on the face */
            continue;
        }
        face++;
        on_old += w[j];
        on_new += SCM__STATE_WEIGHTS(to, i)[pos];
    }
    if (face == 0)
        return 0;
    for (j = 0; j < size; j++) {
        size_t pos = scm__simplex_position(cx, to->simplex[i], symbols[j]);
        if (w[j] < 0.0)
            w[j] = 0.0;
        else if (on_old > 0.0)
            w[j] /= on_old;
        else if (on_new > 0.0)
            w[j] = SCM__STATE_WEIGHTS(to, i)[pos] / on_new;
        else
            w[j] = 1.0 / (double)face;
    }
    {
        size_t tsize = cx->simplex_start[to->simplex[i] + 1] - cx->simplex_start[to->simplex[i]];
        const size_t *tsym = cx->simplex_symbols + cx->simplex_start[to->simplex[i]];
        double *bw = SCM__STATE_WEIGHTS(b, i);
        for (j = 0; j < tsize; j++) {
            size_t pos = scm__simplex_position(cx, a->simplex[i], tsym[j]);
            bw[j] = pos == SCM__NONE ? 0.0 : w[pos];
        }
        b->simplex[i] = to->simplex[i];
    }
    return 1;
}

scm_status scm_instance_move(scm_instance *inst, const scm_state *to, scm_error *err)
{
    static const char fn[] = "scm_instance_move";
    scm_state *s;
    size_t i;
    int adjacent = 1;
    SCM__CHECK_PARAM(err, fn, inst, "instance");
    SCM__CHECK_ARG(err, fn, to);
    s = inst->state;
    if (to->space != s->space)
        return scm__fail(err, SCM_ERR_MISMATCH, "%s: the state belongs to another space "
                         "than the instance's model", fn);
    if (scm_state_zone(to) == scm_state_zone(s)) {
        scm__instance_accumulate(inst, s, to);
        scm_state_copy(s, to, NULL);
        return scm__ok(err);
    }
    /* Split at the boundary: to the shared face in the old zone, across
     * (nothing added), then on in the new zone. */
    scm_state_copy(inst->leg_a, s, NULL);
    scm_state_copy(inst->leg_b, s, NULL);
    for (i = 0; i < s->space->n_factors && adjacent; i++)
        if (s->simplex[i] != to->simplex[i])
            adjacent = face_stop(inst->leg_a, inst->leg_b, to, i);
    if (adjacent) {
        scm__instance_accumulate(inst, s, inst->leg_a);
        scm__instance_accumulate(inst, inst->leg_b, to);
    }
    scm_state_copy(s, to, NULL);
    return scm__ok(err);
}

static scm_status check_param(const scm_instance *inst, size_t param, const char *fn,
                              scm_error *err)
{
    SCM__CHECK_PARAM(err, fn, inst, "instance");
    if (param >= inst->model->n_params)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: parameter %zu is out of range (%zu "
                         "parameters)", fn, param, inst->model->n_params);
    return SCM_OK;
}

scm_status scm_instance_eval(const scm_instance *inst, double *out, size_t n,
                             scm_error *err)
{
    static const char fn[] = "scm_instance_eval";
    size_t p;
    SCM__CHECK_PARAM(err, fn, inst, "instance");
    SCM__CHECK_ARG(err, fn, out);
    if (n != inst->model->n_params)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the model has %zu parameters, buffer "
                         "holds %zu", fn, inst->model->n_params, n);
    scm__model_eval_zone(inst->model, inst->state, NULL, n, out);
    for (p = 0; p < n; p++)
        if (is_hysteretic(inst->model, p))
            out[p] = inst->actual[p];
    return scm__ok(err);
}

scm_status scm_instance_jacobian(const scm_instance *inst, const size_t *params, size_t n,
                                 double *out, size_t out_len, scm_error *err)
{
    static const char fn[] = "scm_instance_jacobian";
    size_t cols, r;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, inst, "instance");
    /* The conservative rows, and every check, as the model does them. */
    st = scm_model_jacobian(inst->model, inst->state, params, n, out, out_len, err);
    if (st != SCM_OK)
        return scm__within(err, st, fn);
    cols = scm_state_zone_weight_count(inst->state);
    for (r = 0; r < n; r++) {
        size_t p = params ? params[r] : r;
        if (!is_hysteretic(inst->model, p))
            continue;
        memset(out + r * cols, 0, cols * sizeof(double));
        /* From the state to itself: no aligned weights, so no scratch. */
        increment(inst->model, p, inst->state, inst->state, NULL, out + r * cols);
    }
    return scm__ok(err);
}

scm_status scm_instance_get_actual(const scm_instance *inst, size_t param, double *value,
                                   scm_error *err)
{
    static const char fn[] = "scm_instance_get_actual";
    scm_status st = check_param(inst, param, fn, err);
    if (st != SCM_OK)
        return st;
    SCM__CHECK_ARG(err, fn, value);
    *value = is_hysteretic(inst->model, param)
                 ? inst->actual[param] : relative_value(inst->model, param, inst->state);
    return scm__ok(err);
}

scm_status scm_instance_set_actual(scm_instance *inst, size_t param, double value,
                                   scm_error *err)
{
    static const char fn[] = "scm_instance_set_actual";
    scm_status st = check_param(inst, param, fn, err);
    if (st != SCM_OK)
        return st;
    if (!is_hysteretic(inst->model, param))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: parameter '%s' is "
                         "conservative: its value is a function of state", fn,
                         inst->model->param_names[param]);
    if (!isfinite(value))
        return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: value %g for parameter '%s'", fn,
                         value, inst->model->param_names[param]);
    inst->actual[param] = value;
    return scm__ok(err);
}

scm_status scm_instance_reset_actual(scm_instance *inst, scm_error *err)
{
    size_t p;
    SCM__CHECK_PARAM(err, "scm_instance_reset_actual", inst, "instance");
    for (p = 0; p < inst->model->n_params; p++)
        inst->actual[p] = relative_value(inst->model, p, inst->state);
    return scm__ok(err);
}

/* ---- tugging an instance ----------------------------------------------- */

double scm__instance_trial_value(scm_instance *inst, const scm_state *trial, size_t param,
                                 int with_jac)
{
    const scm_model *m = inst->model;
    size_t cols = scm_state_zone_weight_count(trial);
    double value;
    if (!is_hysteretic(m, param)) {
        scm__model_eval_zone(m, trial, &param, 1, &value);
        if (with_jac)
            scm__model_jacobian_zone(m, trial, &param, 1, inst->row);
        return value;
    }
    if (with_jac)
        memset(inst->row, 0, cols * sizeof(double));
    return inst->actual[param] + increment(m, param, inst->state, trial, inst->scratch,
                                           with_jac ? inst->row : NULL);
}

void scm__instance_trial_values(scm_instance *inst, const scm_state *trial,
                                const size_t *params, size_t n, double *out, double *rows)
{
    const scm_model *m = inst->model;
    size_t cols, i;
    int conservative = 1;
    for (i = 0; i < n; i++)
        conservative &= !is_hysteretic(m, params[i]);
    if (conservative) {
        if (out != NULL)
            scm__model_eval_zone(m, trial, params, n, out);
        if (rows != NULL)
            scm__model_jacobian_zone(m, trial, params, n, rows);
        return;
    }
    cols = scm_state_zone_weight_count(trial);
    for (i = 0; i < n; i++) {
        double v = scm__instance_trial_value(inst, trial, params[i], rows != NULL);
        if (out != NULL)
            out[i] = v;
        if (rows != NULL)
            memcpy(rows + i * cols, inst->row, cols * sizeof(double));
    }
}

typedef struct instance_target {
    scm_instance *inst;
    const size_t *params;
} instance_target;

/* Values and Jacobian at a trial state: the map's for conservative rows,
 * actual + what the move from the current state would add for hysteretic
 * ones (so their derivative is the accumulated value's). */
static scm_status eval_instance(void *user_data, const scm_state *trial, double *values,
                                double *jac, size_t rows, size_t cols, scm_error *err)
{
    const instance_target *it = user_data;
    const scm_model *m = it->inst->model;
    size_t r;
    (void)err;
    scm__model_eval_zone(m, trial, it->params, rows, values);
    if (jac != NULL)
        scm__model_jacobian_zone(m, trial, it->params, rows, jac);
    for (r = 0; r < rows; r++) {
        size_t p = it->params[r];
        double *grad = jac ? jac + r * cols : NULL;
        if (!is_hysteretic(m, p))
            continue;
        if (grad != NULL)
            memset(grad, 0, cols * sizeof(double));
        values[r] = it->inst->actual[p] +
                    increment(m, p, it->inst->state, trial, it->inst->scratch, grad);
    }
    return SCM_OK;
}

static void instance_moved(void *user_data, const scm_state *from, const scm_state *to,
                           int crossed)
{
    instance_target *it = user_data;
    if (!crossed) /* crossing a zone boundary adds nothing */
        scm__instance_accumulate(it->inst, from, to);
}

scm_status scm_instance_tug(scm_instance *inst, scm_tugger *tugger, const size_t *params,
                            size_t n, const double *goal, const double *row_weights,
                            const scm_tug_options *opts, scm_tug_report *report,
                            scm_error *err)
{
    static const char fn[] = "scm_instance_tug";
    instance_target it;
    scm_tug_target target = scm_tug_target_init();
    scm_status st;
    size_t i, j;
    SCM__CHECK_PARAM(err, fn, inst, "instance");
    SCM__CHECK_ARG(err, fn, tugger);
    SCM__CHECK_ARG(err, fn, params);
    for (i = 0; i < n; i++) {
        if (params[i] >= inst->model->n_params)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: params[%zu] = %zu, but the "
                             "model has %zu parameters", fn, i, params[i],
                             inst->model->n_params);
        for (j = 0; j < i; j++)
            if (params[j] == params[i])
                return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: parameter '%s' is "
                                 "tugged twice", fn, inst->model->param_names[params[i]]);
    }
    it.inst = inst;
    it.params = params;
    target.rows = n;
    target.goal = goal;
    target.row_weights = row_weights;
    target.eval = eval_instance;
    target.user_data = &it;
    target.moved = scm__instance_accumulates(inst) ? instance_moved : NULL;
    st = scm__instance_save(inst, err);
    if (st == SCM_OK)
        st = scm_tugger_tug(tugger, inst->state, &target, opts, report, err);
    if (st != SCM_OK) /* the tugger restored the state; restore the values */
        scm__instance_restore(inst);
    return scm__within(err, st, fn);
}
