/* tug_zone.c: tugging across zones (appendix A.1): which neighbouring zone
 * a walk that reaches a face goes on in, how the flat stretches that hold
 * poses make are crossed, and how steeply the residual can still fall at a
 * stop. See scm_tug.h for the rules. */
#include <math.h>
#include <string.h>

#include "tug.h"

/* Two images closer than this (relative to their size) are the same: a
 * hold pose repeats a drawing, so its vertices agree to the last bits. */
#define HOLD_TOL 1e-12

static int is_banned(const scm_tugger *t, size_t factor, size_t simplex)
{
    return t->ban_stamp[t->ban_offset[factor] + simplex] == t->generation;
}

void scm__tug_ban(scm_tugger *t, size_t factor, size_t simplex)
{
    t->ban_stamp[t->ban_offset[factor] + simplex] = t->generation;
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

/* The next simplex of factor i, after those *cursor (0 at first) has
 * passed, that holds s's support and is not its owner; SCM__NONE after the
 * last. */
static size_t next_neighbour(const scm_state *s, size_t i, size_t *cursor)
{
    const scm_complex *cx = s->space->factors[i];
    const size_t *symbols = SCM__STATE_SIMPLEX_SYMBOLS(s, i);
    const double *w = SCM__STATE_WEIGHTS(s, i);
    size_t j, first = SCM__NONE, size = SCM__STATE_SIMPLEX_SIZE(s, i), n;
    for (j = 0; j < size && first == SCM__NONE; j++)
        if (w[j] > ZERO_WEIGHT)
            first = symbols[j];
    n = cx->incidence_start[first + 1] - cx->incidence_start[first];
    while (*cursor < n) {
        size_t t = cx->incidence[cx->incidence_start[first] + (*cursor)++];
        if (t != s->simplex[i] && holds_support(s, i, t))
            return t;
    }
    return SCM__NONE;
}

/* Marks the symbols of factor i's simplex in s that carry no weight. */
static void zero_symbols(const scm_state *s, size_t i, unsigned char *out)
{
    size_t j;
    for (j = 0; j < SCM__STATE_SIMPLEX_SIZE(s, i); j++)
        out[j] = SCM__STATE_WEIGHTS(s, i)[j] <= ZERO_WEIGHT;
}

/* Evaluates the candidate zone in tg->candidate (s with factor i moved
 * into a neighbour) into tg->trial_jac and tg->cand_resid: *rate, how
 * steeply moving weight into the neighbour's empty symbols (marked in
 * empty) lowers the residual res. */
static scm_status candidate_rate(tug_call *c, size_t i, double res, unsigned char *empty,
                                 double *rate)
{
    scm_tugger *tg = c->t;
    scm_status st = scm__tug_evaluate(c, tg->candidate, tg->trial_values, tg->trial_jac);
    *rate = 0.0;
    if (st != SCM_OK)
        return st;
    scm__tug_residual(c, tg->trial_values, tg->cand_resid);
    zero_symbols(tg->candidate, i, empty);
    *rate = scm__tug_descent_rate(c, tg->candidate, tg->trial_jac, tg->cand_resid, res, i,
                                  empty);
    return SCM_OK;
}

/* Scores the candidate zone in tg->candidate by the residual its own step
 * leaves, or +inf when it is no way on: moving into the neighbour does not
 * lower the residual, the step there would not move into it at all (the
 * paper's "would leave at once"), or it cannot lower the residual res.
 * c->hold must be NULL: the candidate has a layout of its own. */
static scm_status score_candidate(tug_call *c, size_t i, double res, double *score)
{
    scm_tugger *tg = c->t;
    const scm_state *cand = tg->candidate;
    size_t col_start[SCM_MAX_FACTORS], cols, j;
    unsigned char empty[SCM_MAX_SIMPLEX_SIZE];
    double mu = c->mu, rate;
    int accepted, on_face, enters = 0;
    scm_status st = candidate_rate(c, i, res, empty, &rate);
    *score = HUGE_VAL;
    if (st != SCM_OK || rate <= c->stationarity_tol)
        return st;
    st = scm__tug_active_step(c, cand, tg->trial_jac, tg->cand_resid, mu, tg->trial_free,
                              tg->trial_blocked, tg->trial_step);
    if (st != SCM_OK)
        return st;
    scm__tug_zone_layout(cand, col_start, &cols);
    for (j = 0; j < SCM__STATE_SIMPLEX_SIZE(cand, i); j++)
        enters |= empty[j] && tg->trial_step[col_start[i] + j] > STEP_EPS;
    if (!enters)
        return SCM_OK;
    st = scm__tug_descend(c, cand, tg->trial_jac, tg->cand_resid, tg->trial_free,
                          tg->trial_blocked, tg->trial_step, res, &mu, &accepted, score,
                          &on_face);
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

/* See tug.h. */
scm_status scm__tug_choose_zone(tug_call *c, const scm_state *s, const unsigned char *exits,
                                double res, int *chosen)
{
    scm_tugger *tg = c->t;
    const unsigned char *hold = c->hold; /* the call's zone's, not the candidates' */
    size_t best_zone = SCM__NONE, i;
    double best_score = HUGE_VAL;
    scm_status st = SCM_OK;
    *chosen = 0;
    c->hold = NULL;
    for (i = 0; i < s->space->n_factors && st == SCM_OK; i++) {
        size_t cursor = 0, simplex;
        if (!exits[i] || c->locked[i])
            continue;
        while (st == SCM_OK && (simplex = next_neighbour(s, i, &cursor)) != SCM__NONE) {
            double score;
            size_t zone;
            if (is_banned(tg, i, simplex))
                continue;
            scm_state_copy(tg->candidate, s, NULL);
            move_owner(tg->candidate, s, i, simplex);
            st = score_candidate(c, i, res, &score);
            zone = scm_state_zone(tg->candidate);
            if (st == SCM_OK && score < HUGE_VAL &&
                ranks_before(score, zone, best_score, best_zone)) {
                best_score = score;
                best_zone = zone;
                scm_state_copy(tg->best, tg->candidate, NULL);
            }
        }
    }
    c->hold = hold;
    *chosen = st == SCM_OK && best_zone != SCM__NONE;
    return st;
}

/* See tug.h. */
scm_status scm__tug_steepest(tug_call *c, const scm_state *s, double res, double *rate)
{
    scm_tugger *tg = c->t;
    size_t i;
    *rate = 0.0;
    for (i = 0; i < s->space->n_factors; i++) {
        size_t cursor = 0, simplex;
        double r;
        if (c->locked[i])
            continue;
        r = scm__tug_descent_rate(c, s, tg->jac, tg->resid, res, i, NULL);
        *rate = r > *rate ? r : *rate;
        if (!scm__tug_has_zero_weight(s, i))
            continue;
        while ((simplex = next_neighbour(s, i, &cursor)) != SCM__NONE) {
            unsigned char empty[SCM_MAX_SIMPLEX_SIZE];
            scm_status st;
            scm_state_copy(tg->candidate, s, NULL);
            move_owner(tg->candidate, s, i, simplex);
            st = candidate_rate(c, i, res, empty, &r);
            if (st != SCM_OK)
                return st;
            *rate = r > *rate ? r : *rate;
        }
    }
    return SCM_OK;
}

/* ---- hold poses ------------------------------------------------------- */

/* dst = s with factor i at the vertex `symbol` of simplex. */
static void vertex_state(scm_state *dst, const scm_state *s, size_t i, size_t simplex,
                         size_t symbol)
{
    const scm_complex *cx = s->space->factors[i];
    scm_state_copy(dst, s, NULL);
    dst->simplex[i] = simplex;
    memset(SCM__STATE_WEIGHTS(dst, i), 0,
           (cx->simplex_start[simplex + 1] - cx->simplex_start[simplex]) * sizeof(double));
    SCM__STATE_WEIGHTS(dst, i)[scm__simplex_position(cx, simplex, symbol)] = 1.0;
}

/* Is the tugged image at tg->candidate the one at the call's state (held in
 * tg->values)? */
static scm_status same_image(tug_call *c, int *same)
{
    scm_tugger *tg = c->t;
    size_t row;
    double diff = 0.0, size = 0.0;
    scm_status st = scm__tug_evaluate(c, tg->candidate, tg->trial_values, NULL);
    if (st != SCM_OK)
        return st;
    for (row = 0; row < c->m; row++) {
        double d = tg->sqrt_w[row] * (tg->trial_values[row] - tg->values[row]);
        double v = tg->sqrt_w[row] * tg->values[row];
        diff += d * d;
        size += v * v;
    }
    *same = sqrt(diff) <= HOLD_TOL * (1.0 + sqrt(size));
    return SCM_OK;
}

/* From the vertex state at `symbol` of factor i, does a move within some
 * simplex that holds the vertex lower the residual? The other factors are
 * tried as they stand. */
static scm_status descends_from(tug_call *c, const scm_state *s, size_t i, size_t symbol,
                                double res, int *descends)
{
    scm_tugger *tg = c->t;
    const scm_complex *cx = s->space->factors[i];
    size_t k, f;
    *descends = 0;
    for (k = cx->incidence_start[symbol]; k < cx->incidence_start[symbol + 1]; k++) {
        scm_status st;
        vertex_state(tg->candidate, s, i, cx->incidence[k], symbol);
        st = scm__tug_evaluate(c, tg->candidate, tg->trial_values, tg->trial_jac);
        if (st != SCM_OK)
            return st;
        scm__tug_residual(c, tg->trial_values, tg->cand_resid);
        for (f = 0; f < s->space->n_factors; f++)
            if (!c->locked[f] && scm__tug_descent_rate(c, tg->candidate, tg->trial_jac,
                                                       tg->cand_resid, res, f, NULL) >
                                     c->stationarity_tol) {
                *descends = 1;
                return SCM_OK;
            }
    }
    return SCM_OK;
}

/* Visits the symbols of simplex (of factor i) that nothing has visited:
 * those whose vertex state has the call's image join the queue, reached
 * from `parent` through simplex. */
static scm_status visit(tug_call *c, const scm_state *s, size_t i, size_t simplex,
                        size_t parent, size_t *tail)
{
    scm_tugger *tg = c->t;
    const scm_complex *cx = s->space->factors[i];
    size_t j;
    for (j = cx->simplex_start[simplex]; j < cx->simplex_start[simplex + 1]; j++) {
        size_t v = cx->simplex_symbols[j];
        int same;
        scm_status st;
        if (tg->hold_stamp[v] == tg->hold_generation)
            continue;
        tg->hold_stamp[v] = tg->hold_generation;
        vertex_state(tg->candidate, s, i, simplex, v);
        st = same_image(c, &same);
        if (st != SCM_OK)
            return st;
        if (same) {
            tg->hold_parent[v] = parent;
            tg->hold_via[v] = simplex;
            tg->hold_queue[(*tail)++] = v;
        }
    }
    return SCM_OK;
}

/* Commits the move of factor i to the vertex `symbol` of simplex: a zone
 * change first when simplex is not the owner, then the step. */
static void hop(tug_call *c, scm_state *s, size_t i, size_t simplex, size_t symbol,
                scm_tug_report *rep)
{
    scm_tugger *tg = c->t;
    if (s->simplex[i] != simplex) {
        scm_state_copy(tg->candidate, s, NULL);
        move_owner(tg->candidate, s, i, simplex);
        if (c->moved != NULL)
            c->moved(c->target->user_data, s, tg->candidate, 1);
        scm_state_copy(s, tg->candidate, NULL);
        rep->zones_entered++;
        rep->face_moves++;
    }
    vertex_state(tg->candidate, s, i, simplex, symbol);
    if (memcmp(SCM__STATE_WEIGHTS(tg->candidate, i), SCM__STATE_WEIGHTS(s, i),
               SCM__STATE_SIMPLEX_SIZE(s, i) * sizeof(double)) != 0) {
        if (c->moved != NULL)
            c->moved(c->target->user_data, s, tg->candidate, 0);
        scm_state_copy(s, tg->candidate, NULL);
        rep->steps++;
        rep->face_moves++;
    }
}

/* Breadth-first over the vertices of factor i whose image is the call's,
 * starting from the simplices that hold s's support; walks to the first
 * from which the residual can fall. */
static scm_status cross_factor(tug_call *c, scm_state *s, size_t i, double res,
                               scm_tug_report *rep, int *walked)
{
    scm_tugger *tg = c->t;
    const scm_complex *cx = s->space->factors[i];
    size_t head = 0, tail = 0, cursor = 0, simplex, target = SCM__NONE, k, moves;
    scm_status st;
    tg->hold_generation++;
    st = visit(c, s, i, s->simplex[i], SCM__NONE, &tail);
    while (st == SCM_OK && (simplex = next_neighbour(s, i, &cursor)) != SCM__NONE)
        st = visit(c, s, i, simplex, SCM__NONE, &tail);
    while (st == SCM_OK && head < tail && target == SCM__NONE) {
        size_t v = tg->hold_queue[head++];
        int descends;
        st = descends_from(c, s, i, v, res, &descends);
        if (st != SCM_OK || descends) {
            target = v;
            break;
        }
        for (k = cx->incidence_start[v]; k < cx->incidence_start[v + 1] && st == SCM_OK; k++)
            st = visit(c, s, i, cx->incidence[k], v, &tail);
    }
    if (st != SCM_OK || target == SCM__NONE)
        return st;
    /* The path back to the start, reversed into the queue's front. */
    for (tail = 0, k = target; k != SCM__NONE; k = tg->hold_parent[k])
        tg->hold_queue[tail++] = k;
    moves = rep->face_moves;
    while (tail-- > 0) {
        size_t v = tg->hold_queue[tail];
        hop(c, s, i, tg->hold_via[v], v, rep);
    }
    *walked = rep->face_moves > moves;
    return SCM_OK;
}

/* See tug.h. */
scm_status scm__tug_cross_holds(tug_call *c, scm_state *s, double res, scm_tug_report *rep,
                                int *walked)
{
    size_t i;
    *walked = 0;
    for (i = 0; i < s->space->n_factors && !*walked; i++) {
        scm_status st;
        if (c->locked[i])
            continue;
        st = cross_factor(c, s, i, res, rep, walked);
        if (st != SCM_OK)
            return st;
    }
    return SCM_OK;
}
