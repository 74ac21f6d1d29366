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

scm_tug_options scm_tug_default_options(void)
{
    scm_tug_options o;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.max_iterations = 100;
    o.tolerance = 1e-10;
    o.svd_rtol = 1e-10;
    o.damping = 0.0;
    o.svd = SCM_SVD_AUTO;
    return o;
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
    scm__free(&a, t->cand_resid);
    scm__free(&a, t->ban_stamp);
    scm__svd_work_free(&t->svd, &a);
    scm_space_destroy(t->space);
    scm__free(&a, t);
}

static int alloc_buffers(scm_tugger *t)
{
    const scm_allocator *a = &t->alloc;
    size_t m = t->max_rows, n = t->max_cols, mn, i, simplices = 0;
    if (!scm__mul(m, n, &mn))
        return 0;
    for (i = 0; i < t->space->n_factors; i++) {
        t->ban_offset[i] = simplices;
        simplices += t->space->factors[i]->n_simplices;
    }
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
    t->cand_resid = scm__calloc(a, m, sizeof(double));
    t->ban_stamp = scm__calloc(a, simplices, sizeof(unsigned long));
    return t->values && t->trial_values && t->sqrt_w && t->resid && t->trial_resid &&
           t->grad && t->jac && t->trial_jac && t->a && t->x && t->step &&
           t->trial_step && t->prev && t->free_col && t->blocked_col && t->trial_free &&
           t->trial_blocked && t->mask && t->cand_resid && t->ban_stamp;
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

/* ---- zone transitions -------------------------------------------------- */

static int is_banned(const scm_tugger *t, size_t factor, size_t simplex)
{
    return t->ban_stamp[t->ban_offset[factor] + simplex] == t->generation;
}

/* True when every positive weight of factor i in s lies in simplex. */
static int holds_support(const scm_state *s, size_t i, size_t simplex)
{
    const scm_complex *cx = s->space->factors[i];
    size_t j, size = SCM__STATE_SIMPLEX_SIZE(s, i);
    const size_t *symbols = SCM__STATE_SIMPLEX_SYMBOLS(s, i);
    const double *w = SCM__STATE_WEIGHTS(s, i);
    for (j = 0; j < size; j++)
        if (w[j] > ZERO_WEIGHT && scm__simplex_position(cx, simplex, symbols[j]) == SCM__NONE)
            return 0;
    return 1;
}

/* Moves factor i of dst (a copy of src) into simplex, keeping the weights
 * of the support; the simplex's other symbols get 0. */
static void move_owner(scm_state *dst, const scm_state *src, size_t i, size_t simplex)
{
    const scm_complex *cx = src->space->factors[i];
    size_t j, size = cx->simplex_start[simplex + 1] - cx->simplex_start[simplex];
    const size_t *symbols = cx->simplex_symbols + cx->simplex_start[simplex];
    double *w = SCM__STATE_WEIGHTS(dst, i);
    const double *old = SCM__STATE_WEIGHTS(src, i);
    double sum = 0.0;
    for (j = 0; j < size; j++) {
        size_t pos = scm__simplex_position(cx, src->simplex[i], symbols[j]);
        w[j] = pos == SCM__NONE ? 0.0 : old[pos];
        sum += w[j];
    }
    /* Weights at or below ZERO_WEIGHT left behind: renormalise. */
    if (sum != 1.0)
        for (j = 0; j < size; j++)
            w[j] /= sum;
    dst->simplex[i] = simplex;
}

/* The simplices of factor i that hold the state's support, other than the
 * owner and those banned; written to out (capacity cap), count returned. */
static size_t neighbours(const tug_call *c, const scm_state *s, size_t i, size_t *out,
                         size_t cap)
{
    const scm_complex *cx = s->space->factors[i];
    const size_t *symbols = SCM__STATE_SIMPLEX_SYMBOLS(s, i);
    const double *w = SCM__STATE_WEIGHTS(s, i);
    size_t j, first = SCM__NONE, n = 0, size = SCM__STATE_SIMPLEX_SIZE(s, i);
    for (j = 0; j < size && first == SCM__NONE; j++)
        if (w[j] > ZERO_WEIGHT)
            first = symbols[j];
    for (j = cx->incidence_start[first]; j < cx->incidence_start[first + 1] && n < cap;
         j++) {
        size_t t = cx->incidence[j];
        if (t != s->simplex[i] && !is_banned(c->t, i, t) && holds_support(s, i, t))
            out[n++] = t;
    }
    return n;
}

/* The paper's one-factor test: does some vertex of simplex t outside the
 * face improve upon s, (q(v) - q) . dq > 0 with the other factors fixed? */
static scm_status some_vertex_improves(tug_call *c, const scm_state *s, size_t i,
                                       size_t t, int *improves)
{
    scm_tugger *tg = c->t;
    const scm_complex *cx = s->space->factors[i];
    size_t j, row, size = cx->simplex_start[t + 1] - cx->simplex_start[t];
    const size_t *symbols = cx->simplex_symbols + cx->simplex_start[t];
    *improves = 0;
    for (j = 0; j < size && !*improves; j++) {
        double dot = 0.0, *w;
        size_t pos = scm__simplex_position(cx, s->simplex[i], symbols[j]);
        scm_status st;
        if (pos != SCM__NONE && SCM__STATE_WEIGHTS(s, i)[pos] > ZERO_WEIGHT)
            continue; /* on the face */
        scm_state_copy(tg->candidate, s, NULL);
        tg->candidate->simplex[i] = t;
        w = SCM__STATE_WEIGHTS(tg->candidate, i);
        memset(w, 0, size * sizeof(double));
        w[j] = 1.0;
        st = scm__tug_evaluate(c, tg->candidate, tg->trial_values, NULL);
        if (st != SCM_OK)
            return st;
        for (row = 0; row < c->m; row++) /* dq is sqrt(w)-weighted in resid */
            dot += tg->sqrt_w[row] * (tg->trial_values[row] - tg->values[row]) *
                   tg->resid[row];
        *improves = dot > STEP_EPS;
    }
    return SCM_OK;
}

/* Scores the candidate zone in tg->candidate by the residual its own step
 * leaves; +inf (not a candidate) when the step would leave it at once (no
 * new symbol of a replaced factor gains weight, the paper's local test) or
 * cannot reduce the residual res at all. */
static scm_status score_candidate(tug_call *c, const scm_state *s,
                                  const unsigned char *replaced, double res,
                                  double *score)
{
    scm_tugger *tg = c->t;
    size_t col_start[SCM_MAX_FACTORS], cols, i, j;
    int accepted;
    scm_status st = scm__tug_evaluate(c, tg->candidate, tg->trial_values, tg->trial_jac);
    *score = HUGE_VAL;
    if (st != SCM_OK)
        return st;
    scm__tug_residual(c, tg->trial_values, tg->cand_resid);
    st = scm__tug_active_step(c, tg->candidate, tg->trial_jac, tg->cand_resid, tg->trial_free,
                     tg->trial_blocked, tg->trial_step);
    if (st != SCM_OK)
        return st;
    scm__tug_zone_layout(tg->candidate, col_start, &cols);
    for (i = 0; i < s->space->n_factors; i++) {
        int enters = 0;
        const scm_complex *cx = s->space->factors[i];
        size_t size = SCM__STATE_SIMPLEX_SIZE(tg->candidate, i);
        const size_t *symbols = SCM__STATE_SIMPLEX_SYMBOLS(tg->candidate, i);
        if (!replaced[i])
            continue;
        for (j = 0; j < size; j++)
            if (scm__simplex_position(cx, s->simplex[i], symbols[j]) == SCM__NONE &&
                tg->trial_step[col_start[i] + j] > STEP_EPS)
                enters = 1;
        if (!enters)
            return SCM_OK;
    }
    st = scm__tug_descend(c, tg->candidate, tg->trial_jac, tg->cand_resid, tg->trial_free,
                 tg->trial_step, res, &accepted, score);
    if (st == SCM_OK && !accepted)
        *score = HUGE_VAL;
    return st;
}

/* Does a candidate with this score and zone beat the best so far? Scores
 * within 1e-12 relative are a tie (mirror-image zones differ by rounding
 * only), and ties go to the lower zone index. */
static int ranks_before(double score, size_t zone, double best_score, size_t best_zone)
{
    double tie = 1e-12 * score;
    if (best_zone == SCM__NONE)
        return 1;
    if (score < best_score - tie)
        return 1;
    return score <= best_score + tie && zone < best_zone;
}

/* At a boundary in the factors marked in exits: picks the neighbouring zone
 * to enter (copied into tg->best) or none. */
static scm_status choose_zone(tug_call *c, const scm_state *s, const unsigned char *exits,
                              double res, int *chosen)
{
    scm_tugger *tg = c->t;
    size_t options[SCM_MAX_FACTORS][MAX_CANDIDATES + 1], n_options[SCM_MAX_FACTORS];
    size_t pick[SCM_MAX_FACTORS], i, n_exit = 0, examined = 0;
    size_t best_zone = SCM__NONE;
    double best_score = HUGE_VAL;
    int more = 0;
    *chosen = 0;
    for (i = 0; i < s->space->n_factors; i++) {
        n_options[i] = 1;
        options[i][0] = s->simplex[i];
        pick[i] = 0;
        if (!exits[i])
            continue;
        n_exit++;
        n_options[i] += neighbours(c, s, i, options[i] + 1, MAX_CANDIDATES);
        more |= n_options[i] > 1;
    }
    if (!more)
        return SCM_OK;
    /* Odometer over the exit factors' options; pick all 0 is the current
     * zone itself and is skipped. */
    for (;;) {
        unsigned char replaced[SCM_MAX_FACTORS];
        size_t k = s->space->n_factors;
        int any = 0, keep = 1;
        scm_status st;
        while (k-- > 0) {
            if (++pick[k] < n_options[k])
                break;
            pick[k] = 0;
        }
        if (k == (size_t)-1)
            break;
        scm_state_copy(tg->candidate, s, NULL);
        for (i = 0; i < s->space->n_factors; i++) {
            replaced[i] = pick[i] != 0;
            any |= replaced[i];
            if (replaced[i])
                move_owner(tg->candidate, s, i, options[i][pick[i]]);
        }
        if (!any)
            continue;
        if (n_exit == 1) {
            for (i = 0; !replaced[i]; i++)
                ;
            st = some_vertex_improves(c, s, i, options[i][pick[i]], &keep);
            if (st != SCM_OK)
                return st;
            scm_state_copy(tg->candidate, s, NULL); /* the test used it */
            move_owner(tg->candidate, s, i, options[i][pick[i]]);
        }
        if (keep) {
            double score;
            size_t zone = scm_state_zone(tg->candidate);
            st = score_candidate(c, s, replaced, res, &score);
            if (st != SCM_OK)
                return st;
            if (score < HUGE_VAL && ranks_before(score, zone, best_score, best_zone)) {
                best_score = score;
                best_zone = zone;
                scm_state_copy(tg->best, tg->candidate, NULL);
            }
        }
        if (++examined == MAX_CANDIDATES)
            break;
    }
    *chosen = best_zone != SCM__NONE;
    return SCM_OK;
}

/* ---- the call ---------------------------------------------------------- */

static scm_status read_options(tug_call *c, const scm_tug_options *o, scm_error *err)
{
    static const char fn[] = "scm_tugger_tug";
    scm_tug_options d = scm_tug_default_options();
    size_t i;
    scm_status st;
    if (o != NULL) {
        st = scm__check_def(o->struct_size, sizeof(size_t), sizeof *o, fn, err);
        if (st != SCM_OK)
            return st;
        /* Fields an older caller's struct does not reach keep defaults. */
        memcpy(&d, o, o->struct_size);
        d.struct_size = sizeof d;
    }
    if (!(d.tolerance >= 0.0) || !isfinite(d.tolerance))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: tolerance %g is not a finite "
                         "number >= 0", fn, d.tolerance);
    if (!(d.svd_rtol >= 0.0 && d.svd_rtol < 1.0))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: svd_rtol %g is not in [0, 1)",
                         fn, d.svd_rtol);
    if (!(d.damping >= 0.0) || !isfinite(d.damping))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: damping %g is not a finite "
                         "number >= 0", fn, d.damping);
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

static void ban(scm_tugger *t, size_t factor, size_t simplex)
{
    t->ban_stamp[t->ban_offset[factor] + simplex] = t->generation;
}

static int any_on_boundary(const tug_call *c, const scm_state *s)
{
    size_t i, j;
    for (i = 0; i < s->space->n_factors; i++) {
        const double *w = SCM__STATE_WEIGHTS(s, i);
        if (c->locked[i])
            continue;
        for (j = 0; j < SCM__STATE_SIMPLEX_SIZE(s, i); j++)
            if (w[j] <= ZERO_WEIGHT)
                return 1;
    }
    return 0;
}

/* One iteration: a zone change or a linear step. Sets *done with the reason
 * when the call should stop. */
static scm_status iterate(tug_call *c, scm_state *s, double *res, scm_tug_report *rep,
                          int *done)
{
    scm_tugger *t = c->t;
    size_t col_start[SCM_MAX_FACTORS], cols, i, j;
    unsigned char exits[SCM_MAX_FACTORS];
    int any_exit = 0, chosen = 0, no_step, accepted;
    double tried;
    scm_status st = scm__tug_active_step(c, s, t->jac, t->resid, t->free_col, t->blocked_col,
                                t->step);
    if (st != SCM_OK)
        return st;
    scm__tug_zone_layout(s, col_start, &cols);
    for (j = 0; j < cols && fabs(t->step[j]) <= STEP_EPS; j++)
        ;
    no_step = j == cols;
    /* Neighbouring zones are worth a look where the step would leave the
     * simplex, and also where the simplex offers no step at all from a
     * face (a multiplier of exactly 0 blocks nothing, yet the way on may
     * lie in a neighbour). */
    for (i = 0; i < s->space->n_factors; i++) {
        exits[i] = 0;
        for (j = col_start[i]; j < col_start[i] + SCM__STATE_SIMPLEX_SIZE(s, i); j++)
            exits[i] |= t->blocked_col[j] ||
                        (no_step && !c->locked[i] && !t->free_col[j]);
        any_exit |= exits[i];
    }
    if (any_exit) {
        st = choose_zone(c, s, exits, *res, &chosen);
        if (st != SCM_OK)
            return st;
    }
    if (chosen) {
        for (i = 0; i < s->space->n_factors; i++)
            if (t->best->simplex[i] != s->simplex[i])
                ban(t, i, s->simplex[i]);
        if (c->moved != NULL)
            c->moved(c->target->user_data, s, t->best, 1);
        scm_state_copy(s, t->best, NULL);
        rep->zones_entered++;
        st = scm__tug_evaluate(c, s, t->values, t->jac);
        if (st == SCM_OK)
            *res = scm__tug_residual(c, t->values, t->resid);
        return st;
    }
    if (no_step) {
        *done = 1;
        rep->stop = SCM_TUG_STALLED;
        return SCM_OK;
    }
    st = scm__tug_descend(c, s, t->jac, t->resid, t->free_col, t->step, *res, &accepted, &tried);
    if (st != SCM_OK)
        return st;
    if (!accepted) {
        *done = 1;
        rep->stop = SCM_TUG_STALLED;
        return SCM_OK;
    }
    if (c->moved != NULL)
        c->moved(c->target->user_data, s, t->stepped, 0);
    scm_state_copy(s, t->stepped, NULL);
    rep->steps++;
    /* Progress was made: simplices left before it may be entered again.
     * Zone changes alone cannot cycle, as they never change the residual. */
    t->generation++;
    st = scm__tug_evaluate(c, s, t->values, t->jac);
    if (st == SCM_OK)
        *res = scm__tug_residual(c, t->values, t->resid);
    return st;
}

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
    tug_call c;
    scm_tug_report rep = scm_tug_report_init();
    scm_status st;
    double res;
    size_t iter;
    int done = 0;
    SCM__CHECK_ARG(err, fn, t);
    SCM__CHECK_ARG(err, fn, s);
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
    if (report != NULL && report->struct_size < sizeof(size_t))
        return scm__fail(err, SCM_ERR_INVALID_ARGUMENT, "%s: report->struct_size is not "
                         "set (use scm_tug_report_init)", fn);

    t->generation++;
    scm_state_copy(t->backup, s, NULL);
    st = scm__tug_evaluate(&c, s, t->values, t->jac);
    if (st != SCM_OK)
        return st;
    res = scm__tug_residual(&c, t->values, t->resid);
    rep.residual_before = res;
    rep.stop = SCM_TUG_ITERATION_LIMIT;
    for (iter = 0; iter < c.max_iterations && st == SCM_OK; iter++) {
        if (res <= c.tolerance) {
            rep.stop = SCM_TUG_CONVERGED;
            break;
        }
        st = iterate(&c, s, &res, &rep, &done);
        if (done)
            break;
    }
    if (st == SCM_OK && !done && res <= c.tolerance)
        rep.stop = SCM_TUG_CONVERGED;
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
} param_target;

static scm_status eval_params(void *user_data, const scm_state *s, double *values,
                              double *jacobian, size_t rows, size_t cols, scm_error *err)
{
    const param_target *p = user_data;
    (void)cols;
    (void)err;
    scm__model_eval_zone(p->model, s, p->params, rows, values);
    if (jacobian != NULL)
        scm__model_jacobian_zone(p->model, s, p->params, rows, jacobian);
    return SCM_OK;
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
    SCM__CHECK_ARG(err, fn, t);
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
    target.rows = n;
    target.goal = goal;
    target.row_weights = row_weights;
    target.eval = eval_params;
    target.user_data = &p;
    return scm_tugger_tug(t, s, &target, opts, report, err);
}
