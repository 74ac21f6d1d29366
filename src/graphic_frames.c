/* graphic_frames.c: the graphic's frames with derivatives (section 3):
 * world transforms keyed by the top-level parameters they depend on, tug
 * points' image positions with analytic Jacobians, and tugging them
 * (image-space tugging). The primitives are affine.c's. */
#include <math.h>
#include <string.h>

#include "graphic.h"
#include "hysteresis.h"
#include "tug.h"

/* ---- transforms with sparse derivatives -------------------------------- */

/* The linear part of a acting on the derivative db: [La dLb, La dtb]. */
static void linear_compose(const double *a, const double *db, double *out)
{
    double r[6];
    r[0] = a[0] * db[0] + a[2] * db[1];
    r[1] = a[1] * db[0] + a[3] * db[1];
    r[2] = a[0] * db[2] + a[2] * db[3];
    r[3] = a[1] * db[2] + a[3] * db[3];
    r[4] = a[0] * db[4] + a[2] * db[5];
    r[5] = a[1] * db[4] + a[3] * db[5];
    memcpy(out, r, sizeof r);
}

static const double identity[6] = {1, 0, 0, 1, 0, 0};

/* The derivative slot of parameter key (added, zeroed, if new); NULL when
 * more than SCM_MAX_POINT_PARAMS parameters are involved. */
static double *slot(scm__sparse_tf *st, size_t key)
{
    size_t i;
    for (i = 0; i < st->n; i++)
        if (st->key[i] == key)
            return st->d[i];
    if (st->n == SCM_MAX_POINT_PARAMS)
        return NULL;
    st->key[st->n] = key;
    memset(st->d[st->n], 0, sizeof st->d[0]);
    return st->d[st->n++];
}

void scm__sparse_set(scm__sparse_tf *st, const double *t)
{
    memcpy(st->t, t, sizeof st->t);
    st->n = 0;
}

void scm__sparse_then(scm__sparse_tf *st, const double *t)
{
    size_t i;
    for (i = 0; i < st->n; i++) /* d(W T) = dW T */
        scm__affine_compose(st->d[i], t, st->d[i]);
    scm__affine_compose(st->t, t, st->t);
}

/* The derivative pair of key in p (added, zeroed, if new); NULL when more
 * than SCM_MAX_POINT_PARAMS parameters are involved. */
static double *point_slot(scm__sparse_point *p, size_t key)
{
    size_t i;
    for (i = 0; i < p->n; i++)
        if (p->key[i] == key)
            return p->dxy[i];
    if (p->n == SCM_MAX_POINT_PARAMS)
        return NULL;
    p->key[p->n] = key;
    p->dxy[p->n][0] = p->dxy[p->n][1] = 0.0;
    return p->dxy[p->n++];
}

static scm_status too_many_params(scm_error *err)
{
    return scm__fail(err, SCM_ERR_LIMIT, "tug point depends on more than "
                     "SCM_MAX_POINT_PARAMS (%d) parameters", SCM_MAX_POINT_PARAMS);
}

scm_status scm__sparse_follow(scm__sparse_tf *st, const scm__sparse_tf *t, scm_error *err)
{
    size_t i, n = st->n;
    /* d(S T) = dS T + L_S dT: st's own derivatives first, then t's added
     * through st's linear part (before st itself changes) */
    for (i = 0; i < n; i++)
        scm__affine_compose(st->d[i], t->t, st->d[i]);
    for (i = 0; i < t->n; i++) {
        double *d = slot(st, t->key[i]), pd[6];
        size_t c;
        if (d == NULL)
            return too_many_params(err);
        linear_compose(st->t, t->d[i], pd);
        for (c = 0; c < 6; c++)
            d[c] += pd[c];
    }
    scm__affine_compose(st->t, t->t, st->t);
    return SCM_OK;
}

scm_status scm__sparse_apply(const scm__sparse_tf *outer, scm__sparse_point *p,
                             scm_error *err)
{
    const double *t = outer->t;
    double x = p->xy[0], y = p->xy[1];
    size_t i;
    /* d(O p) = L_O dp + dO p */
    for (i = 0; i < p->n; i++) {
        double dx = p->dxy[i][0], dy = p->dxy[i][1];
        p->dxy[i][0] = t[0] * dx + t[2] * dy;
        p->dxy[i][1] = t[1] * dx + t[3] * dy;
    }
    for (i = 0; i < outer->n; i++) {
        const double *d = outer->d[i];
        double *dp = point_slot(p, outer->key[i]);
        if (dp == NULL)
            return too_many_params(err);
        dp[0] += d[0] * x + d[2] * y + d[4];
        dp[1] += d[1] * x + d[3] * y + d[5];
    }
    scm__affine_apply(t, x, y, p->xy);
    return SCM_OK;
}

/* st := st (the parent's world transform) followed by frame f. */
static scm_status sparse_frame(scm__sparse_tf *st, const gframe *f, const gnest *ctx,
                               scm_error *err)
{
    double v[6], local[6], dv[6][6];
    int64_t key[6];
    size_t k, i;
    for (k = 0; k < f->n_params; k++)
        v[k] = scm__resolve(ctx, f->params[k], &key[k]);
    scm__local_transform(f->kind, v, local, dv);
    if (f->kind == SCM_TRANSFORM_RUBBER) {
        double origin[2], parent[6];
        memcpy(parent, st->t, sizeof parent);
        /* d(origin) = d(parent)(o) + L_parent do; the linear part depends
         * on the angle and stretch only. */
        for (i = 0; i < st->n; i++) {
            double *d = st->d[i], dorigin[2];
            dorigin[0] = d[0] * local[4] + d[2] * local[5] + d[4];
            dorigin[1] = d[1] * local[4] + d[3] * local[5] + d[5];
            memset(d, 0, 4 * sizeof(double));
            d[4] = dorigin[0], d[5] = dorigin[1];
        }
        scm__affine_apply(parent, local[4], local[5], origin);
        memcpy(st->t, local, 4 * sizeof(double));
        st->t[4] = origin[0], st->t[5] = origin[1];
        for (k = 0; k < 4; k++) {
            double *d;
            if (key[k] < 0 || ctx->values->values_only)
                continue;
            if ((d = slot(st, ctx->values->key_base + (size_t)key[k])) == NULL)
                goto too_many;
            if (k < 2) { /* ox, oy: through the parent's linear part */
                d[4] += parent[k == 0 ? 0 : 2];
                d[5] += parent[k == 0 ? 1 : 3];
            } else {
                for (i = 0; i < 4; i++)
                    d[i] += dv[k][i];
            }
        }
        return SCM_OK;
    }
    /* d(P L) = dP L + P dL */
    {
        double parent[6];
        memcpy(parent, st->t, sizeof parent);
        for (i = 0; i < st->n; i++) /* dP L: [dLp Ll, dLp tl + dtp] */
            scm__affine_compose(st->d[i], local, st->d[i]);
        scm__affine_compose(parent, local, st->t);
        for (k = 0; k < f->n_params; k++) {
            double *d, pd[6];
            if (key[k] < 0 || ctx->values->values_only)
                continue;
            if ((d = slot(st, ctx->values->key_base + (size_t)key[k])) == NULL)
                goto too_many;
            linear_compose(parent, dv[k], pd);
            for (i = 0; i < 6; i++)
                d[i] += pd[i];
        }
    }
    return SCM_OK;
too_many:
    return scm__fail(err, SCM_ERR_LIMIT, "tug point depends on more than "
                     "SCM_MAX_POINT_PARAMS (%d) parameters", SCM_MAX_POINT_PARAMS);
}

/* World transform of frame f of ctx's graphic, from its root transform. */
static scm_status sparse_world(scm__sparse_tf *st, const gnest *ctx, size_t f, scm_error *err)
{
    const scm_graphic *g = ctx->graphic;
    size_t chain[SCM_MAX_FRAME_DEPTH + 1], n = 0;
    while (f != 0) {
        chain[n++] = f;
        f = g->frames[f].parent;
    }
    while (n-- > 0) {
        scm_status st2 = sparse_frame(st, &g->frames[chain[n]], ctx, err);
        if (st2 != SCM_OK)
            return st2;
    }
    return SCM_OK;
}

static scm_status eval_point(const gnest *ctx, size_t point, scm__sparse_tf *st,
                             scm__sparse_point *out, scm_error *err)
{
    const scm_graphic *g = ctx->graphic;
    const gtug *tp = &g->tugs[point];
    double q[2];
    int64_t qkey[2];
    size_t frame, i;
    scm_status s;
    if (tp->kind == GTUG_NESTED) {
        const ginstance *in = &g->instances[g->items[tp->a].index];
        gnest inner;
        s = sparse_world(st, ctx, in->frame, err);
        if (s != SCM_OK)
            return s;
        inner.graphic = in->child;
        inner.bind = in->bind;
        inner.outer = ctx;
        inner.values = ctx->values;
        return eval_point(&inner, tp->b, st, out, err);
    }
    if (tp->kind == GTUG_FRAME) {
        frame = tp->a;
        q[0] = q[1] = 0.0;
        qkey[0] = qkey[1] = -1;
    } else {
        const gpath *p = &g->paths[tp->a];
        frame = p->frames[tp->b];
        q[0] = scm__resolve(ctx, p->points[2 * tp->b], &qkey[0]);
        q[1] = scm__resolve(ctx, p->points[2 * tp->b + 1], &qkey[1]);
    }
    s = sparse_world(st, ctx, frame, err);
    if (s != SCM_OK)
        return s;
    scm__affine_apply(st->t, q[0], q[1], out->xy);
    out->n = st->n;
    for (i = 0; i < st->n; i++) { /* dW(q) */
        const double *d = st->d[i];
        out->key[i] = st->key[i];
        out->dxy[i][0] = d[0] * q[0] + d[2] * q[1] + d[4];
        out->dxy[i][1] = d[1] * q[0] + d[3] * q[1] + d[5];
    }
    for (i = 0; i < 2; i++) { /* + L dq */
        size_t j, key;
        if (qkey[i] < 0 || ctx->values->values_only)
            continue;
        key = ctx->values->key_base + (size_t)qkey[i];
        for (j = 0; j < out->n && out->key[j] != key; j++)
            ;
        if (j == out->n) {
            if (out->n == SCM_MAX_POINT_PARAMS)
                return scm__fail(err, SCM_ERR_LIMIT, "tug point '%s' depends on more "
                                 "than SCM_MAX_POINT_PARAMS (%d) parameters", tp->name,
                                 SCM_MAX_POINT_PARAMS);
            out->key[j] = key;
            out->dxy[j][0] = out->dxy[j][1] = 0.0;
            out->n++;
        }
        out->dxy[j][0] += st->t[i == 0 ? 0 : 2];
        out->dxy[j][1] += st->t[i == 0 ? 1 : 3];
    }
    return SCM_OK;
}

scm_status scm__sparse_tug_point(const scm_graphic *g, size_t point, const gvalues *values,
                                 scm__sparse_tf *st, scm__sparse_point *out, scm_error *err)
{
    gnest top;
    top.graphic = g;
    top.bind = NULL;
    top.outer = NULL;
    top.values = values;
    return eval_point(&top, point, st, out, err);
}

scm_status scm__sparse_frame_world(const scm_graphic *g, size_t frame, const gvalues *values,
                                   scm__sparse_tf *st, scm_error *err)
{
    gnest top;
    top.graphic = g;
    top.bind = NULL;
    top.outer = NULL;
    top.values = values;
    return sparse_world(st, &top, frame, err);
}

static scm_status eval_top_point(const scm_graphic *g, size_t point, const gvalues *values,
                                 scm__sparse_point *out, scm_error *err)
{
    scm__sparse_tf st;
    scm__sparse_set(&st, identity);
    return scm__sparse_tug_point(g, point, values, &st, out, err);
}

scm_status scm_graphic_tug_point_position(const scm_graphic *g, size_t point,
                                          const double *config, size_t n, double xy[2],
                                          double *jac, size_t jac_len, scm_error *err)
{
    static const char fn[] = "scm_graphic_tug_point_position";
    gvalues values;
    scm__sparse_point sp;
    scm_status st;
    size_t i;
    SCM__CHECK_PARAM(err, fn, g, "graphic");
    SCM__CHECK_ARG(err, fn, xy);
    if (g->n_params > 0)
        SCM__CHECK_ARG(err, fn, config);
    if (point >= g->n_tugs)
        return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: tug point %zu is out of range "
                         "(%zu tug points)", fn, point, g->n_tugs);
    if (n != g->n_params)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the graphic reads %zu parameters, %zu "
                         "given", fn, g->n_params, n);
    if (jac != NULL && jac_len != 2 * n)
        return scm__fail(err, SCM_ERR_SIZE, "%s: the Jacobian is 2 x %zu = %zu values, "
                         "buffer holds %zu", fn, n, 2 * n, jac_len);
    for (i = 0; i < n; i++)
        if (!isfinite(config[i]))
            return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: config[%zu] is %g", fn, i,
                             config[i]);
    memset(&values, 0, sizeof values);
    values.dense = config;
    st = eval_top_point(g, point, &values, &sp, err);
    if (st != SCM_OK)
        return st;
    xy[0] = sp.xy[0];
    xy[1] = sp.xy[1];
    if (jac != NULL) {
        memset(jac, 0, 2 * n * sizeof(double));
        for (i = 0; i < sp.n; i++) {
            jac[sp.key[i]] = sp.dxy[i][0];
            jac[n + sp.key[i]] = sp.dxy[i][1];
        }
    }
    return scm__ok(err);
}

/* ---- tugging tug points ------------------------------------------------ */

#define MAX_TUG_POINTS 16

typedef struct point_target {
    scm_instance *inst;
    const scm_graphic *graphic;
    const size_t *points;
    size_t n_points;
    size_t keys[MAX_TUG_POINTS * SCM_MAX_POINT_PARAMS]; /* all points' parameters */
    double vals[MAX_TUG_POINTS * SCM_MAX_POINT_PARAMS];
    size_t n_keys;
    scm__sparse_point sp; /* scratch */
} point_target;

static scm_status eval_points(void *user_data, const scm_state *trial, double *values,
                              double *jac, size_t rows, size_t cols, scm_error *err)
{
    point_target *pt = user_data;
    gvalues gv;
    size_t i, j;
    (void)rows;
    scm__instance_trial_values(pt->inst, trial, pt->keys, pt->n_keys, pt->vals, NULL);
    memset(&gv, 0, sizeof gv);
    gv.keys = pt->keys;
    gv.vals = pt->vals;
    gv.n_keys = pt->n_keys;
    gv.key_base = 0;
    if (jac != NULL)
        memset(jac, 0, 2 * pt->n_points * cols * sizeof(double));
    for (i = 0; i < pt->n_points; i++) {
        scm_status st = eval_top_point(pt->graphic, pt->points[i], &gv, &pt->sp, err);
        if (st != SCM_OK)
            return st;
        values[2 * i] = pt->sp.xy[0];
        values[2 * i + 1] = pt->sp.xy[1];
        if (jac == NULL)
            continue;
        /* d(image)/d(weights) = sum over parameters of d(image)/d(param)
         * times the parameter's row of the model's (or instance's) Jacobian. */
        for (j = 0; j < pt->sp.n; j++) {
            const double *row;
            double dx = pt->sp.dxy[j][0], dy = pt->sp.dxy[j][1];
            size_t c;
            scm__instance_trial_value(pt->inst, trial, pt->sp.key[j], 1);
            row = pt->inst->row;
            for (c = 0; c < cols; c++) {
                jac[(2 * i) * cols + c] += dx * row[c];
                jac[(2 * i + 1) * cols + c] += dy * row[c];
            }
        }
    }
    return SCM_OK;
}

static void points_moved(void *user_data, const scm_state *from, const scm_state *to,
                         int crossed)
{
    point_target *pt = user_data;
    if (!crossed)
        scm__instance_accumulate(pt->inst, from, to);
}

scm_status scm_instance_tug_points(scm_instance *inst, scm_tugger *tugger,
                                   const scm_graphic *graphic, const size_t *points,
                                   size_t n_points, const double *goals,
                                   const double *row_weights, const scm_tug_options *opts,
                                   scm_tug_report *report, scm_error *err)
{
    static const char fn[] = "scm_instance_tug_points";
    point_target pt;
    scm_tug_target target = scm_tug_target_init();
    gvalues none;
    size_t i, j, k;
    scm_status st;
    SCM__CHECK_PARAM(err, fn, inst, "instance");
    SCM__CHECK_ARG(err, fn, tugger);
    SCM__CHECK_ARG(err, fn, graphic);
    SCM__CHECK_ARG(err, fn, points);
    if (graphic->n_params != inst->model->n_params)
        return scm__fail(err, SCM_ERR_MISMATCH, "%s: the graphic reads %zu parameters, the "
                         "model has %zu", fn, graphic->n_params, inst->model->n_params);
    if (n_points == 0 || n_points > MAX_TUG_POINTS)
        return scm__fail(err, SCM_ERR_SIZE, "%s: %zu tug points, 1 to %d at once", fn,
                         n_points, MAX_TUG_POINTS);
    /* Which parameters the points depend on: evaluate with no values. */
    memset(&none, 0, sizeof none);
    pt.n_keys = 0;
    for (i = 0; i < n_points; i++) {
        if (points[i] >= graphic->n_tugs)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: points[%zu] = %zu, but the "
                             "graphic has %zu tug points", fn, i, points[i],
                             graphic->n_tugs);
        st = eval_top_point(graphic, points[i], &none, &pt.sp, err);
        if (st != SCM_OK)
            return st;
        for (j = 0; j < pt.sp.n; j++) {
            for (k = 0; k < pt.n_keys && pt.keys[k] != pt.sp.key[j]; k++)
                ;
            if (k == pt.n_keys)
                pt.keys[pt.n_keys++] = pt.sp.key[j];
        }
    }
    pt.inst = inst;
    pt.graphic = graphic;
    pt.points = points;
    pt.n_points = n_points;
    target.rows = 2 * n_points;
    target.goal = goals;
    target.row_weights = row_weights;
    target.eval = eval_points;
    target.user_data = &pt;
    target.moved = scm__instance_accumulates(inst) ? points_moved : NULL;
    st = scm__instance_save(inst, err);
    if (st == SCM_OK)
        st = scm_tugger_tug(tugger, inst->state, &target, opts, report, err);
    if (st != SCM_OK)
        scm__instance_restore(inst);
    return scm__within(err, st, fn);
}
