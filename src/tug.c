/* tug.c: tugging (appendix A.1): the call, factor locking and zone
 * transitions; the step within one zone is tug_step.c. See scm_tug.h. */
#include <math.h>
#include <string.h>

#include "tug.h"

scm_tugger_def scm_tugger_default_def(void)
{
    scm_tugger_def def;
    memset(&def, 0, sizeof def);
    def.struct_size = sizeof def;
    return def;
}

/* The rule's name (docs/design.md); scm_tugger_default_def stays for 0.1's hosts. */
scm_tugger_def scm_tugger_def_init(void)
{
    return scm_tugger_default_def();
}

scm_tug_options scm_tug_default_options(void)
{
    scm_tug_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.max_iterations = 500;
    o.tolerance = 1e-10;
    o.svd_rtol = 1e-10;
    o.damping = 0.0;
    o.svd = SCM_SVD_AUTO;
    o.max_face_moves = 0;
    o.stationarity_tol = 1e-7;
    o.max_restarts = 16;
    return o;
}

/* The rule's name (docs/design.md); scm_tug_default_options stays for 0.1's hosts. */
scm_tug_options scm_tug_options_init(void)
{
    return scm_tug_default_options();
}

scm_tug_report scm_tug_report_init(void)
{
    scm_tug_report r;
    memset(&r, 0, sizeof r);
    r.struct_size = sizeof r;
    return r;
}

scm_tug_target scm_tug_target_init(void)
{
    scm_tug_target t;
    memset(&t, 0, sizeof t);
    t.struct_size = sizeof t;
    return t;
}

/* ---- creation ---------------------------------------------------------- */

void scm_tugger_destroy(scm_tugger *t)
{
    scm_allocator a;
    if (t == NULL)
        return;
    a = t->alloc;
    scm_state_destroy(t->backup);
    scm_state_destroy(t->candidate);
    scm_state_destroy(t->stepped);
    scm_state_destroy(t->best);
    scm_state_destroy(t->stopped);
    scm__free(&a, t->values);
    scm__free(&a, t->trial_values);
    scm__free(&a, t->sqrt_w);
    scm__free(&a, t->resid);
    scm__free(&a, t->trial_resid);
    scm__free(&a, t->grad);
    scm__free(&a, t->jac);
    scm__free(&a, t->trial_jac);
    scm__free(&a, t->a);
    scm__free(&a, t->x);
    scm__free(&a, t->step);
    scm__free(&a, t->trial_step);
    scm__free(&a, t->prev);
    scm__free(&a, t->free_col);
    scm__free(&a, t->blocked_col);
    scm__free(&a, t->trial_free);
    scm__free(&a, t->trial_blocked);
    scm__free(&a, t->mask);
    scm__free(&a, t->fresh);
    scm__free(&a, t->cand_resid);
    scm__free(&a, t->ban_stamp);
    scm__free(&a, t->hold_stamp);
    scm__free(&a, t->hold_parent);
    scm__free(&a, t->hold_via);
    scm__free(&a, t->hold_queue);
    scm__free(&a, t->plus);
    scm__free(&a, t->minus);
    scm__free(&a, t->hess);
    scm__free(&a, t->hess_s);
    scm__free(&a, t->chol);
    scm__free(&a, t->ngrad);
    scm__free(&a, t->zone_mem);
    scm__free(&a, t->block_params);
    scm__free(&a, t->block_indices);
    scm__svd_work_free(&t->svd, &a);
    scm_space_destroy(t->space);
    scm__free(&a, t);
}

static int alloc_buffers(scm_tugger *t)
{
    const scm_allocator *a = &t->alloc;
    size_t m = t->max_rows, n = t->max_cols, mn, nn, i, simplices = 0, symbols = 0;
    if (!scm__mul(m, n, &mn) || !scm__mul(n, n, &nn))
        return 0;
    for (i = 0; i < t->space->n_factors; i++) {
        t->ban_offset[i] = simplices;
        simplices += t->space->factors[i]->n_simplices;
        if (t->space->factors[i]->n_symbols > symbols)
            symbols = t->space->factors[i]->n_symbols;
    }
    t->hold_stamp = scm__calloc(a, symbols, sizeof(uint64_t));
    t->hold_parent = scm__calloc(a, symbols, sizeof(size_t));
    t->hold_via = scm__calloc(a, symbols, sizeof(size_t));
    t->hold_queue = scm__calloc(a, symbols, sizeof(size_t));
    t->plus = scm__calloc(a, n, sizeof(size_t));
    t->minus = scm__calloc(a, n, sizeof(size_t));
    t->hess = scm__calloc(a, nn, sizeof(double));
    t->hess_s = scm__calloc(a, nn, sizeof(double));
    t->chol = scm__calloc(a, nn, sizeof(double));
    t->ngrad = scm__calloc(a, n, sizeof(double));
    t->zone_doubles = scm__zone_block_doubles(t->space, m);
    t->zone_mem = t->zone_doubles ? scm__calloc(a, t->zone_doubles, sizeof(double)) : NULL;
    t->block_params = scm__calloc(a, m, sizeof(size_t));
    t->block_indices = scm__calloc(a, SCM__ZONE_BLOCK_INDICES(t->space->n_factors),
                                   sizeof(size_t));
    t->values = scm__calloc(a, m, sizeof(double));
    t->trial_values = scm__calloc(a, m, sizeof(double));
    t->sqrt_w = scm__calloc(a, m, sizeof(double));
    t->resid = scm__calloc(a, m, sizeof(double));
    t->trial_resid = scm__calloc(a, m, sizeof(double));
    t->grad = scm__calloc(a, n, sizeof(double));
    t->jac = scm__calloc(a, mn, sizeof(double));
    t->trial_jac = scm__calloc(a, mn, sizeof(double));
    t->a = scm__calloc(a, mn, sizeof(double));
    t->x = scm__calloc(a, n, sizeof(double));
    t->step = scm__calloc(a, n, sizeof(double));
    t->trial_step = scm__calloc(a, n, sizeof(double));
    t->prev = scm__calloc(a, n, sizeof(double));
    t->free_col = scm__calloc(a, n, 1);
    t->blocked_col = scm__calloc(a, n, 1);
    t->trial_free = scm__calloc(a, n, 1);
    t->trial_blocked = scm__calloc(a, n, 1);
    t->mask = scm__calloc(a, n, 1);
    t->fresh = scm__calloc(a, n, 1);
    t->cand_resid = scm__calloc(a, m, sizeof(double));
    t->ban_stamp = scm__calloc(a, simplices, sizeof(uint64_t));
    return t->values && t->trial_values && t->sqrt_w && t->resid && t->trial_resid &&
           t->grad && t->jac && t->trial_jac && t->a && t->x && t->step &&
           t->trial_step && t->prev && t->free_col && t->blocked_col && t->trial_free &&
           t->trial_blocked && t->mask && t->fresh && t->cand_resid && t->ban_stamp &&
           t->hold_stamp && t->hold_parent && t->hold_via && t->hold_queue && t->plus &&
           t->minus && t->hess && t->hess_s && t->chol && t->ngrad &&
           (t->zone_mem || !t->zone_doubles) && t->block_params && t->block_indices;
}

scm_status scm_tugger_create(const scm_tugger_def *def, scm_space *space,
                             size_t max_rows, scm_tugger **out, scm_error *err)
{
    static const char fn[] = "scm_tugger_create";
    scm_allocator alloc;
    scm_tugger *t;
    scm_status st;
    SCM__CHECK_ARG(err, fn, space);
    SCM__CHECK_ARG(err, fn, out);
    st = SCM__DEF_ALLOCATOR(def, &space->alloc, &alloc, fn, err);
    if (st != SCM_OK)
        return st;
    if (max_rows == 0)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: max_rows must be at least 1",
                         fn);
    if (max_rows > ((size_t)1 << 20))
        return scm__fail(err, SCM_ERR_LIMIT, "%s: max_rows %zu is more than 2^20", fn,
                         max_rows);
    t = scm__calloc(&alloc, 1, sizeof *t);
    if (t == NULL)
        return scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    t->alloc = alloc;
    t->space = scm_space_reference(space);
    t->max_rows = max_rows;
    t->max_cols = space->slot_offset[space->n_factors];
    st = scm__state_alloc(&alloc, space, &t->backup, fn, err);
    if (st == SCM_OK)
        st = scm__state_alloc(&alloc, space, &t->candidate, fn, err);
    if (st == SCM_OK)
        st = scm__state_alloc(&alloc, space, &t->stepped, fn, err);
    if (st == SCM_OK)
        st = scm__state_alloc(&alloc, space, &t->best, fn, err);
    if (st == SCM_OK)
        st = scm__state_alloc(&alloc, space, &t->stopped, fn, err);
    if (st == SCM_OK && !alloc_buffers(t))
        st = scm__fail(err, SCM_ERR_NO_MEMORY, "%s: out of memory", fn);
    if (st == SCM_OK)
        st = scm__svd_work_init(&t->svd, &alloc, max_rows, t->max_cols, err);
    if (st != SCM_OK) {
        scm_tugger_destroy(t);
        return st;
    }
    *out = t;
    return scm__ok(err);
}

/* ---- the call ---------------------------------------------------------- */

static scm_status read_options(tug_call *c, const scm_tug_options *o, scm_error *err)
{
    static const char fn[] = "scm_tugger_tug";
    scm_tug_options d = scm_tug_default_options();
    size_t i;
    scm_status st;
    if ((st = scm__def_read(&d, o, sizeof d, fn, err)) != SCM_OK)
        return st;
    if (!(d.tolerance >= 0.0) || !isfinite(d.tolerance))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: tolerance %g is not a finite "
                         "number >= 0", fn, d.tolerance);
    if (!(d.svd_rtol >= 0.0 && d.svd_rtol < 1.0))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: svd_rtol %g is not in [0, 1)",
                         fn, d.svd_rtol);
    if (!(d.damping >= 0.0) || !isfinite(d.damping))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: damping %g is not a finite "
                         "number >= 0", fn, d.damping);
    if (!(d.stationarity_tol >= 0.0 && d.stationarity_tol < 1.0))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: stationarity_tol %g is not in "
                         "[0, 1)", fn, d.stationarity_tol);
    switch (d.svd) {
    case SCM_SVD_AUTO:
        c->backend = 0; /* chosen per solve, by the matrix's shape */
        break;
    case SCM_SVD_LAPACKE:
        if (!SCM_HAS_LAPACKE)
            return scm__fail(err, SCM_ERR_UNSUPPORTED, "%s: this libscm was built without "
                             "LAPACKE (SCM_SVD_LAPACKE)", fn);
        c->backend = SCM__SVD_LAPACKE;
        break;
    case SCM_SVD_INTERNAL:
        c->backend = SCM__SVD_INTERNAL;
        break;
    default:
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: unknown svd backend %d", fn,
                         (int)d.svd);
    }
    memset(c->locked, 0, sizeof c->locked);
    if (d.n_locked_factors > 0 && d.locked_factors == NULL)
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: %zu locked factors but "
                         "locked_factors is NULL", fn, d.n_locked_factors);
    for (i = 0; i < d.n_locked_factors; i++) {
        if (d.locked_factors[i] >= c->t->space->n_factors)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: locked_factors[%zu] = %zu, "
                             "but the space has %zu factors", fn, i, d.locked_factors[i],
                             c->t->space->n_factors);
        c->locked[d.locked_factors[i]] = 1;
    }
    c->max_iterations = d.max_iterations;
    c->max_face_moves = d.max_face_moves;
    c->max_restarts = d.max_restarts;
    if (c->max_face_moves == 0) { /* room to cross every simplex a few times */
        size_t simplices = 100;
        for (i = 0; i < c->t->space->n_factors; i++)
            if (!c->locked[i])
                simplices += 4 * c->t->space->factors[i]->n_simplices;
        c->max_face_moves = simplices;
    }
    c->stationarity_tol = d.stationarity_tol;
    c->tolerance = d.tolerance;
    c->rtol = d.svd_rtol;
    c->damping = d.damping;
    return SCM_OK;
}

static scm_status read_target(tug_call *c, const scm_tug_target *target, scm_error *err)
{
    static const char fn[] = "scm_tugger_tug";
    size_t i;
    scm_status st = scm__check_def(target->struct_size,
                                   offsetof(scm_tug_target, user_data) + sizeof(void *),
                                   sizeof *target, fn, err);
    if (st != SCM_OK)
        return st;
    if (target->rows == 0 || target->rows > c->t->max_rows)
        return scm__fail(err, SCM_ERR_SIZE, "%s: %zu tugged quantities, the tugger takes "
                         "1 to %zu", fn, target->rows, c->t->max_rows);
    SCM__CHECK_ARG(err, fn, target->goal);
    SCM__CHECK_ARG(err, fn, target->eval);
    for (i = 0; i < target->rows; i++) {
        double w = target->row_weights ? target->row_weights[i] : 1.0;
        if (!isfinite(target->goal[i]))
            return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: goal[%zu] is %g", fn, i,
                             target->goal[i]);
        if (!isfinite(w))
            return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: row_weights[%zu] is %g", fn, i,
                             w);
        if (w < 0.0)
            return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: row_weights[%zu] is %g, "
                             "below 0", fn, i, w);
        c->t->sqrt_w[i] = sqrt(w);
    }
    c->target = target;
    c->m = target->rows;
    c->moved = SCM__DEF_HAS(target, scm_tug_target, moved) ? target->moved : NULL;
    return SCM_OK;
}

static int any_on_boundary(const tug_call *c, const scm_state *s)
{
    size_t i;
    for (i = 0; i < s->space->n_factors; i++)
        if (!c->locked[i] && scm__tug_has_zero_weight(s, i))
            return 1;
    return 0;
}

/* What one iteration did. */
typedef enum move { MOVE_INTERIOR, MOVE_FACE, MOVE_NONE } move;

/* Re-evaluates the tugged quantities at s after a move. */
static scm_status refresh(tug_call *c, const scm_state *s, double *res)
{
    scm_status st = scm__tug_evaluate(c, s, c->t->values, c->t->jac);
    if (st == SCM_OK)
        *res = scm__tug_residual(c, c->t->values, c->t->resid);
    return st;
}

/* Enters the zone in tg->best: a change of owner, the weights as they are. */
static void enter_best(tug_call *c, scm_state *s, scm_tug_report *rep)
{
    scm_tugger *t = c->t;
    size_t i;
    for (i = 0; i < s->space->n_factors; i++)
        if (t->best->simplex[i] != s->simplex[i])
            scm__tug_ban(t, i, s->simplex[i]);
    if (c->moved != NULL)
        c->moved(c->target->user_data, s, t->best, 1);
    scm_state_copy(s, t->best, NULL);
    rep->zones_entered++;
    rep->face_moves++;
}

/* Marks the free factors that have a symbol at weight 0 and, where `only`
 * is not NULL, one of its columns marked there. */
static int mark_exits(const tug_call *c, const scm_state *s, const unsigned char *only,
                      unsigned char *exits)
{
    size_t col_start[SCM_MAX_FACTORS], cols, i, j;
    int any = 0;
    scm__tug_zone_layout(s, col_start, &cols);
    for (i = 0; i < s->space->n_factors; i++) {
        exits[i] = 0;
        for (j = 0; j < SCM__STATE_SIMPLEX_SIZE(s, i) && !c->locked[i]; j++)
            exits[i] |= SCM__STATE_WEIGHTS(s, i)[j] <= ZERO_WEIGHT &&
                        (only == NULL || only[col_start[i] + j]);
        any |= exits[i];
    }
    return any;
}

/* Marks in tg->fresh the symbols the step from s to next took to 0, and
 * holds them (c->hold) from now on in this zone. */
static void note_fresh_zeros(tug_call *c, const scm_state *s, const scm_state *next)
{
    size_t col_start[SCM_MAX_FACTORS], cols, i, j;
    if (c->hold == NULL)
        memset(c->t->fresh, 0, scm_state_zone_weight_count(s));
    scm__tug_zone_layout(s, col_start, &cols);
    for (i = 0; i < s->space->n_factors; i++)
        for (j = 0; j < SCM__STATE_SIMPLEX_SIZE(s, i); j++)
            if (SCM__STATE_WEIGHTS(s, i)[j] > ZERO_WEIGHT &&
                SCM__STATE_WEIGHTS(next, i)[j] <= ZERO_WEIGHT) {
                c->t->fresh[col_start[i] + j] = 1;
                c->hold = c->t->fresh;
            }
}

/* True when the free columns are exactly the support of the free factors. */
static int support_only(const tug_call *c, const scm_state *s, const unsigned char *free_col)
{
    size_t col_start[SCM_MAX_FACTORS], cols, i, j;
    scm__tug_zone_layout(s, col_start, &cols);
    for (i = 0; i < s->space->n_factors; i++)
        for (j = 0; j < SCM__STATE_SIMPLEX_SIZE(s, i) && !c->locked[i]; j++)
            if (free_col[col_start[i] + j] != (SCM__STATE_WEIGHTS(s, i)[j] > ZERO_WEIGHT))
                return 0;
    return 1;
}

/* One iteration. Where the step wants to leave the simplex through a face
 * (a blocked symbol), the neighbouring zones that hold the face are tried
 * first. Then the step within the zone. Where the zone offers no step,
 * every neighbouring zone of every free factor, then the hold poses. */
static scm_status iterate(tug_call *c, scm_state *s, double *res, scm_tug_report *rep,
                          move *done)
{
    scm_tugger *t = c->t;
    size_t cols = scm_state_zone_weight_count(s);
    unsigned char exits[SCM_MAX_FACTORS];
    int chosen = 0, accepted = 0, on_face = 0, walked = 0, blocked_exit;
    double new_res;
    scm_status st = scm__tug_active_step(c, s, t->jac, t->resid, c->mu, t->free_col,
                                         t->blocked_col, t->step);
    if (st == SCM_OK && c->hold != NULL && scm__tug_zero_step(t->step, cols)) {
        /* The face is solved: the symbols held there may come back. */
        c->hold = NULL;
        st = scm__tug_active_step(c, s, t->jac, t->resid, c->mu, t->free_col,
                                  t->blocked_col, t->step);
    }
    if (st != SCM_OK)
        return st;
    blocked_exit = !c->stay && mark_exits(c, s, t->blocked_col, exits);
    if (blocked_exit) {
        st = scm__tug_choose_zone(c, s, exits, *res, &chosen);
        if (st != SCM_OK)
            return st;
    }
    /* Newton's step works on the support's faces: only where the active
     * set lets no held symbol in. */
    if (!chosen && c->slow && support_only(c, s, t->free_col)) {
        st = scm__tug_newton(c, s, t->jac, t->resid, *res, &accepted, &new_res, &on_face);
        if (st != SCM_OK)
            return st;
        c->slow = accepted && new_res < 0.9 * *res; /* on while it works well */
    }
    if (!chosen && !accepted) {
        st = scm__tug_descend(c, s, t->jac, t->resid, t->free_col, t->blocked_col, t->step,
                              *res, &c->mu, &accepted, &new_res, &on_face);
        if (st != SCM_OK)
            return st;
        /* Gauss-Newton is slow where a step inside the zone leaves more
         * than half the residual: the valley is curved. */
        c->slow = accepted && !on_face && new_res > 0.5 * *res;
    }
    if (accepted) {
        if (c->moved != NULL)
            c->moved(c->target->user_data, s, t->stepped, 0);
        note_fresh_zeros(c, s, t->stepped);
        scm_state_copy(s, t->stepped, NULL);
        rep->steps++;
        rep->face_moves += on_face;
        c->walked = 0;
        /* Progress was made: simplices left before it may be entered again.
         * Zone changes alone cannot cycle, as they never change the residual. */
        t->generation++;
        *done = on_face ? MOVE_FACE : MOVE_INTERIOR;
        if (new_res <= c->tolerance && c->moved == NULL) {
            /* Converged: the trial's values are the state's (no hook moved
             * hysteretic values since), and no step needs its Jacobian. */
            memcpy(t->values, t->trial_values, c->m * sizeof(double));
            memcpy(t->resid, t->trial_resid, c->m * sizeof(double));
            *res = new_res;
            return SCM_OK;
        }
        return refresh(c, s, res);
    }
    /* No move in the zone lowers the residual: every way out. */
    if (!chosen && !c->stay && mark_exits(c, s, NULL, exits)) {
        st = scm__tug_choose_zone(c, s, exits, *res, &chosen);
        if (st != SCM_OK)
            return st;
    }
    c->hold = NULL; /* a zone change or a hold walk: a new layout */
    if (chosen) {
        enter_best(c, s, rep);
        *done = MOVE_FACE;
        return refresh(c, s, res);
    }
    /* One walk across hold poses between two steps that lower the
     * residual: where the walk leads nowhere, the plateau is a stop. */
    if (c->walked || c->stay)
        return SCM_OK;
    st = scm__tug_cross_holds(c, s, *res, rep, &walked);
    if (st != SCM_OK)
        return st;
    c->walked = walked;
    *done = walked ? MOVE_FACE : MOVE_NONE;
    return walked ? refresh(c, s, res) : SCM_OK;
}

/* Iterates from s (refreshed: its residual is *res) until a stop. */
static scm_status solve(tug_call *c, scm_state *s, double *res, scm_tug_report *rep)
{
    size_t interior = 0;
    scm_status st = SCM_OK;
    c->t->generation++; /* no simplex banned, no hold pose visited yet */
    while (st == SCM_OK) {
        move done = MOVE_NONE;
        if (*res <= c->tolerance) {
            rep->stop = SCM_TUG_CONVERGED;
            break;
        }
        if (interior >= c->max_iterations || rep->face_moves >= c->max_face_moves) {
            rep->stop = SCM_TUG_ITERATION_LIMIT;
            break;
        }
        st = iterate(c, s, res, rep, &done);
        if (st == SCM_OK && done == MOVE_NONE) {
            rep->stop = SCM_TUG_STALLED;
            break;
        }
        interior += done == MOVE_INTERIOR;
    }
    return st;
}

/* Where a restart may begin: the zone of the stop or (from_start) of the
 * call's start, with up to two factors moved (factor[k] != SCM__NONE) into
 * other simplices; at the zone's centre, or (corner != SCM__NONE) half-way
 * from the centre to the zone's corner of that index (mixed radix over the
 * free factors, the first fastest). res: the residual there. */
typedef struct restart_point {
    int from_start;
    size_t factor[2], simplex[2], corner;
    double res;
} restart_point;

/* Candidates gathered per restart allowed, and at most. */
#define POINTS_PER_RESTART 4
#define MAX_RESTART_POINTS 64

typedef struct restart_run {
    tug_call *c;
    scm_state *s;
    restart_point points[MAX_RESTART_POINTS];
    size_t n_points, max_points;
} restart_run;

/* Puts s (a copy of the stop) at point p. */
static void place(const tug_call *c, scm_state *s, const restart_point *p)
{
    const scm_state *zone_of = p->from_start ? c->t->backup : c->t->stopped;
    size_t i, j, corner = p->corner;
    for (i = 0; i < s->space->n_factors; i++) {
        size_t size, pick = SCM__NONE;
        if (c->locked[i])
            continue;
        s->simplex[i] = i == p->factor[0]   ? p->simplex[0]
                        : i == p->factor[1] ? p->simplex[1]
                                            : zone_of->simplex[i];
        size = SCM__STATE_SIMPLEX_SIZE(s, i);
        if (corner != SCM__NONE) {
            pick = corner % size;
            corner /= size;
        }
        for (j = 0; j < size; j++)
            SCM__STATE_WEIGHTS(s, i)[j] = (pick == SCM__NONE ? 1.0 : 0.5) / (double)size +
                                          (j == pick ? 0.5 : 0.0);
    }
}

/* Adds a candidate, with its residual, while there is room. */
static scm_status add_point(restart_run *r, const restart_point *p)
{
    scm_tugger *t = r->c->t;
    scm_status st;
    if (r->n_points >= r->max_points)
        return SCM_OK;
    scm_state_copy(r->s, t->stopped, NULL);
    place(r->c, r->s, p);
    st = scm__tug_evaluate(r->c, r->s, t->values, NULL);
    if (st == SCM_OK) {
        r->points[r->n_points] = *p;
        r->points[r->n_points++].res = scm__tug_residual(r->c, t->values, t->resid);
    }
    return st;
}

static restart_point zone_point(int from_start, size_t corner)
{
    restart_point p;
    p.from_start = from_start;
    p.factor[0] = p.factor[1] = SCM__NONE;
    p.simplex[0] = p.simplex[1] = 0;
    p.corner = corner;
    p.res = 0.0;
    return p;
}

/* The half-way corners of a zone, as candidates. */
static scm_status add_corners(restart_run *r, int from_start)
{
    const scm_state *zone_of = from_start ? r->c->t->backup : r->c->t->stopped;
    size_t corners = 1, i, k;
    scm_status st = SCM_OK;
    for (i = 0; i < zone_of->space->n_factors; i++)
        if (!r->c->locked[i])
            corners *= SCM__STATE_SIMPLEX_SIZE(zone_of, i);
    for (k = 0; k < corners && st == SCM_OK && r->n_points < r->max_points; k++) {
        restart_point p = zone_point(from_start, k);
        st = add_point(r, &p);
    }
    return st;
}

/* The next simplex that shares a symbol with factor i's simplex in the
 * stop, other than that one, after the first *cursor (0 at first) entries
 * of its symbols' incidence lists; SCM__NONE after the last. A simplex is
 * met once, through its first shared symbol. */
static size_t next_adjacent(const scm_state *stop, size_t i, size_t *cursor)
{
    const scm_complex *cx = stop->space->factors[i];
    const size_t *symbols = SCM__STATE_SIMPLEX_SYMBOLS(stop, i);
    size_t size = SCM__STATE_SIMPLEX_SIZE(stop, i), pos = 0, j, k, earlier;
    for (j = 0; j < size; j++)
        for (k = cx->incidence_start[symbols[j]]; k < cx->incidence_start[symbols[j] + 1];
             k++) {
            size_t next = cx->incidence[k];
            if (pos++ < *cursor)
                continue;
            (*cursor)++;
            for (earlier = 0; earlier < j; earlier++)
                if (scm__simplex_position(cx, next, symbols[earlier]) != SCM__NONE)
                    break;
            if (next != stop->simplex[i] && earlier == j)
                return next;
        }
    return SCM__NONE;
}

/* The centres of the zones next to the stop's: one free factor, then two,
 * in another simplex that shares a symbol with its own (a drag that began
 * at a vertex shared by several zones may have left in the wrong one). */
static scm_status add_neighbours(restart_run *r)
{
    const scm_state *stop = r->c->t->stopped;
    size_t n = stop->space->n_factors, i, j, ci, cj, a, b;
    scm_status st = SCM_OK;
    restart_point p = zone_point(0, SCM__NONE);
    for (i = 0; i < n && st == SCM_OK; i++)
        for (ci = 0; !r->c->locked[i] && st == SCM_OK &&
                     (a = next_adjacent(stop, i, &ci)) != SCM__NONE;) {
            p.factor[0] = i;
            p.simplex[0] = a;
            st = add_point(r, &p);
        }
    for (i = 0; i < n && st == SCM_OK; i++)
        for (ci = 0; !r->c->locked[i] && st == SCM_OK &&
                     (a = next_adjacent(stop, i, &ci)) != SCM__NONE;)
            for (j = i + 1; j < n && st == SCM_OK; j++)
                for (cj = 0; !r->c->locked[j] && st == SCM_OK &&
                             (b = next_adjacent(stop, j, &cj)) != SCM__NONE;) {
                    p.factor[0] = i;
                    p.simplex[0] = a;
                    p.factor[1] = j;
                    p.simplex[1] = b;
                    st = add_point(r, &p);
                }
    return st;
}

/* A stop short of the goal at a local optimum. In a drag, the preimage the
 * walk follows can run into a fold of the map, or onto a boundary, while
 * the goal is still in the image elsewhere: the map is multilinear, so a
 * point can have several preimages in a zone. The solve begins again (see
 * "Restarts" in scm_tug.h) from the candidates nearest the goal among the
 * centres of the stop's zone, of the start's and of the zones next to the
 * stop's, and the points half-way to the corners of the stop's and the
 * start's zones. A result is taken only where it reaches the goal;
 * otherwise the state is the first stop. */
static scm_status restart(tug_call *c, const tug_call *fresh, scm_state *s, double *res,
                          scm_tug_report *rep)
{
    scm_tugger *t = c->t;
    size_t i, j;
    int moved_zone = memcmp(s->simplex, t->backup->simplex,
                            s->space->n_factors * sizeof(size_t)) != 0;
    double stopped_res = *res;
    restart_point centre = zone_point(0, SCM__NONE), start = zone_point(1, SCM__NONE);
    restart_run r;
    scm_status st;
    r.c = c;
    r.s = s;
    r.n_points = 0;
    r.max_points = fresh->max_restarts <= MAX_RESTART_POINTS / POINTS_PER_RESTART
                       ? POINTS_PER_RESTART * fresh->max_restarts
                       : MAX_RESTART_POINTS;
    scm_state_copy(t->stopped, s, NULL);
    st = add_point(&r, &centre);
    if (st == SCM_OK && moved_zone)
        st = add_point(&r, &start);
    if (st == SCM_OK)
        st = add_neighbours(&r);
    if (st == SCM_OK)
        st = add_corners(&r, 0);
    if (st == SCM_OK && moved_zone)
        st = add_corners(&r, 1);
    for (i = 1; i < r.n_points; i++) { /* nearest the goal first; stable */
        restart_point p = r.points[i];
        for (j = i; j > 0 && r.points[j - 1].res > p.res; j--)
            r.points[j] = r.points[j - 1];
        r.points[j] = p;
    }
    for (i = 0; i < r.n_points && i < fresh->max_restarts && st == SCM_OK; i++) {
        scm_tug_report again = scm_tug_report_init();
        *c = *fresh;
        c->stay = 1;
        scm_state_copy(s, t->stopped, NULL);
        place(c, s, &r.points[i]);
        st = refresh(c, s, res);
        if (st == SCM_OK)
            st = solve(c, s, res, &again);
        rep->restarts++;
        if (st == SCM_OK && again.stop == SCM_TUG_CONVERGED) {
            rep->steps += again.steps;
            rep->zones_entered += again.zones_entered;
            rep->face_moves += again.face_moves;
            rep->stop = SCM_TUG_CONVERGED;
            return SCM_OK;
        }
    }
    if (st != SCM_OK)
        return st;
    *c = *fresh; /* no hold mask, no zone lock: the stop as it was */
    scm_state_copy(s, t->stopped, NULL);
    *res = stopped_res;
    return refresh(c, s, res);
}

/* Every way a call ends successfully leaves t->values at its state: a
 * refresh there, or a converged trial's values. */
const double *scm__tugger_values(const scm_tugger *t) { return t->values; }

static void write_report(scm_tug_report *out, const scm_tug_report *r)
{
    if (out == NULL || out->struct_size < sizeof(size_t))
        return;
    {
        size_t n = out->struct_size < sizeof *r ? out->struct_size : sizeof *r;
        memcpy((char *)out + sizeof(size_t), (const char *)r + sizeof(size_t),
               n - sizeof(size_t));
    }
}

scm_status scm_tugger_tug(scm_tugger *t, scm_state *s, const scm_tug_target *target,
                          const scm_tug_options *opts, scm_tug_report *report,
                          scm_error *err)
{
    static const char fn[] = "scm_tugger_tug";
    scm_tug_report rep = scm_tug_report_init();
    tug_call c, fresh;
    scm_status st;
    double res = 0.0;
    SCM__CHECK_PARAM(err, fn, t, "tugger");
    SCM__CHECK_PARAM(err, fn, s, "state");
    SCM__CHECK_ARG(err, fn, target);
    if (s->space != t->space)
        return scm__fail(err, SCM_ERR_MISMATCH, "%s: the state belongs to another space "
                         "than the tugger", fn);
    memset(&c, 0, sizeof c);
    c.t = t;
    c.err = err;
    st = read_options(&c, opts, err);
    if (st == SCM_OK)
        st = read_target(&c, target, err);
    if (st != SCM_OK)
        return st;
    if (report != NULL &&
        (st = scm__check_struct(report->struct_size, sizeof(size_t), sizeof *report, fn,
                                "report", "scm_tug_report_init()", err)) != SCM_OK)
        return st;

    scm_state_copy(t->backup, s, NULL);
    fresh = c;
    st = refresh(&c, s, &res);
    rep.residual_before = res;
    if (st == SCM_OK && !isfinite(res))
        return scm__fail(err, SCM_ERR_NOT_FINITE, "%s: the residual overflows: the goal is "
                         "too far from the tugged quantities' values (or the row weights "
                         "too large) for double precision", fn);
    if (st == SCM_OK)
        st = solve(&c, s, &res, &rep);
    if (st == SCM_OK && rep.stop == SCM_TUG_STALLED && c.moved == NULL)
        st = restart(&c, &fresh, s, &res, &rep);
    if (st == SCM_OK && rep.stop != SCM_TUG_CONVERGED)
        st = scm__tug_steepest(&c, s, res, &rep.stationarity);
    if (st != SCM_OK) {
        scm_state_copy(s, t->backup, NULL); /* errors leave the state as it was */
        return st;
    }
    rep.residual_after = res;
    rep.on_boundary = any_on_boundary(&c, s);
    write_report(report, &rep);
    return scm__ok(err);
}

/* ---- tugging model parameters ------------------------------------------ */

typedef struct param_target {
    const scm_model *model;
    const size_t *params;
    scm__zone_block *block; /* NULL: walk the zone each time */
} param_target;

static scm_status eval_params(void *user_data, const scm_state *s, double *values,
                              double *jacobian, size_t rows, size_t cols, scm_error *err)
{
    param_target *p = user_data;
    (void)cols;
    (void)err;
    if (p->block != NULL) {
        scm__zone_block_eval(p->block, s, values, jacobian);
        return SCM_OK;
    }
    scm__model_eval_zone(p->model, s, p->params, rows, values);
    if (jacobian != NULL)
        scm__model_jacobian_zone(p->model, s, p->params, rows, jacobian);
    return SCM_OK;
}

/* The tugger's block for model's params: the last call's when it was for
 * the same parameters of the same model unchanged since, else a new one;
 * NULL where the space's zones are too large for a block. */
static scm__zone_block *zone_block(scm_tugger *t, const scm_model *model,
                                   const size_t *params, size_t n)
{
    if (t->zone_doubles == 0)
        return NULL;
    if (t->block_model != model->id || t->block_version != model->version ||
        t->block.n != n || memcmp(t->block_params, params, n * sizeof *params) != 0) {
        memcpy(t->block_params, params, n * sizeof *params);
        scm__zone_block_init(&t->block, model, t->block_params, n, t->zone_mem,
                             t->block_indices);
        t->block_model = model->id;
        t->block_version = model->version;
    }
    return &t->block;
}

scm_status scm_tugger_tug_params(scm_tugger *t, scm_state *s, const scm_model *model,
                                 const size_t *params, size_t n, const double *goal,
                                 const double *row_weights, const scm_tug_options *opts,
                                 scm_tug_report *report, scm_error *err)
{
    static const char fn[] = "scm_tugger_tug_params";
    param_target p;
    scm_tug_target target = scm_tug_target_init();
    size_t i, j;
    SCM__CHECK_PARAM(err, fn, t, "tugger");
    SCM__CHECK_ARG(err, fn, model);
    SCM__CHECK_ARG(err, fn, params);
    if (model->space != t->space)
        return scm__fail(err, SCM_ERR_MISMATCH, "%s: the model belongs to another space "
                         "than the tugger", fn);
    if (n == 0 || n > t->max_rows)
        return scm__fail(err, SCM_ERR_SIZE, "%s: %zu tugged quantities, the tugger takes "
                         "1 to %zu", fn, n, t->max_rows);
    for (i = 0; i < n; i++) {
        if (params[i] >= model->n_params)
            return scm__fail(err, SCM_ERR_OUT_OF_RANGE, "%s: params[%zu] = %zu, but the "
                             "model has %zu parameters", fn, i, params[i], model->n_params);
        for (j = 0; j < i; j++)
            if (params[j] == params[i])
                return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: parameter '%s' is "
                                 "tugged twice", fn, model->param_names[params[i]]);
    }
    p.model = model;
    p.params = params;
    p.block = zone_block(t, model, params, n);
    target.rows = n;
    target.goal = goal;
    target.row_weights = row_weights;
    target.eval = eval_params;
    target.user_data = &p;
    return scm__within(err, scm_tugger_tug(t, s, &target, opts, report, err), fn);
}
