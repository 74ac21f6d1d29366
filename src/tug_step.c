/* tug_step.c: the tugging step within one zone (appendix A.1): the
 * pseudo-inverse in redundant coordinates, boundary walking as an active
 * set, and the fallbacks that guarantee descent. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "tug.h"

/* ---- evaluation and residuals ------------------------------------------ */

/* Values (and, when jac is not NULL, the Jacobian) of the tugged quantities
 * at s, checked to be finite. */
scm_status scm__tug_evaluate(tug_call *c, const scm_state *s, double *values, double *jac)
{
    size_t cols = scm_state_zone_weight_count(s), i;
    scm_status st = c->target->eval(c->target->user_data, s, values, jac, c->m, cols,
                                    c->err);
    if (st != SCM_OK)
        return st;
    for (i = 0; i < c->m; i++)
        if (!isfinite(values[i]))
            return scm__fail(c->err, SCM_ERR_NOT_FINITE, "scm_tugger_tug: tugged "
                             "quantity %zu evaluated to %g", i, values[i]);
    if (jac != NULL)
        for (i = 0; i < c->m * cols; i++)
            if (!isfinite(jac[i]))
                return scm__fail(c->err, SCM_ERR_NOT_FINITE, "scm_tugger_tug: Jacobian "
                                 "entry (%zu, %zu) is %g", i / cols, i % cols, jac[i]);
    return SCM_OK;
}

/* r = sqrt(w) (goal - values); returns |r|. */
double scm__tug_residual(const tug_call *c, const double *values, double *r)
{
    size_t i;
    double sum = 0.0;
    for (i = 0; i < c->m; i++) {
        r[i] = c->t->sqrt_w[i] * (c->target->goal[i] - values[i]);
        sum += r[i] * r[i];
    }
    return sqrt(sum);
}

/* ---- the linear step in one zone --------------------------------------- */

/* Column where factor i's owning simplex starts in s's zone layout. */
void scm__tug_zone_layout(const scm_state *s, size_t *col_start, size_t *cols)
{
    size_t i, at = 0;
    for (i = 0; i < s->space->n_factors; i++) {
        col_start[i] = at;
        at += SCM__STATE_SIMPLEX_SIZE(s, i);
    }
    *cols = at;
}

/* dl = pseudo-inverse step for the columns marked in free_col, each free
 * factor's columns taken in its redundant coordinates: a factor with k free
 * columns contributes J_F (I - 11^T/k), whose solution sums to 0. */
static scm_status solve_step(tug_call *c, const scm_state *s, const double *jac,
                             const double *r, const unsigned char *free_col,
                             double damping, double *dl)
{
    scm_tugger *t = c->t;
    size_t col_start[SCM_MAX_FACTORS], cols, i, j, row, n = 0, k;
    int backend;
    scm__tug_zone_layout(s, col_start, &cols);
    memset(dl, 0, cols * sizeof(double));
    for (i = 0; i < s->space->n_factors; i++) {
        size_t size = SCM__STATE_SIMPLEX_SIZE(s, i), first = n;
        for (k = 0, j = 0; j < size; j++)
            k += free_col[col_start[i] + j];
        if (k < 2)
            continue; /* a single free symbol cannot move: weights sum to 1 */
        for (j = 0; j < size; j++) {
            if (!free_col[col_start[i] + j])
                continue;
            for (row = 0; row < c->m; row++)
                t->a[n * c->m + row] = t->sqrt_w[row] * jac[row * cols + col_start[i] + j];
            n++;
        }
        /* Right-multiply this factor's block by I - 11^T/k. */
        for (row = 0; row < c->m; row++) {
            double mean = 0.0;
            for (j = first; j < n; j++)
                mean += t->a[j * c->m + row];
            mean /= (double)k;
            for (j = first; j < n; j++)
                t->a[j * c->m + row] -= mean;
        }
    }
    if (n == 0)
        return SCM_OK;
    backend = c->backend;
    if (backend == 0) /* SCM_SVD_AUTO */
        backend = SCM_HAS_LAPACKE && (n < c->m ? n : c->m) > SCM__SVD_SMALL
                      ? SCM__SVD_LAPACKE : SCM__SVD_INTERNAL;
    if (scm__svd(&t->svd, backend, c->m, n, t->a) != 0)
        return scm__fail(c->err, SCM_ERR_NUMERIC, "scm_tugger_tug: the SVD of the %zu x "
                         "%zu Jacobian did not converge", c->m, n);
    scm__pinv_apply(&t->svd, c->m, n, r, c->rtol, damping, t->x);
    /* Scatter back, projecting each factor's part onto sum zero so that
     * rounding never drifts the weights off the simplex's plane. */
    for (n = 0, i = 0; i < s->space->n_factors; i++) {
        size_t size = SCM__STATE_SIMPLEX_SIZE(s, i), first = n;
        double mean = 0.0;
        for (k = 0, j = 0; j < size; j++)
            k += free_col[col_start[i] + j];
        if (k < 2)
            continue;
        for (j = 0; j < size; j++)
            if (free_col[col_start[i] + j])
                mean += t->x[n++];
        mean /= (double)k;
        for (n = first, j = 0; j < size; j++)
            if (free_col[col_start[i] + j])
                dl[col_start[i] + j] = t->x[n++] - mean;
    }
    return SCM_OK;
}

const double *scm__tug_state_weight(const scm_state *s, size_t col, const size_t *col_start,
                                  size_t *factor)
{
    size_t i = s->space->n_factors;
    while (i-- > 0)
        if (col >= col_start[i]) {
            *factor = i;
            return SCM__STATE_WEIGHTS(s, i) + (col - col_start[i]);
        }
    return NULL;
}

/* Gradient of |A d - r|^2 / 2 with respect to the zone's weights at step d:
 * grad = A^T (A d - r), A being the weighted Jacobian. */
static void step_gradient(const tug_call *c, const double *jac, const double *r,
                          const double *d, size_t cols, double *grad)
{
    scm_tugger *t = c->t;
    size_t row, j;
    for (row = 0; row < c->m; row++) {
        double ad = 0.0;
        for (j = 0; j < cols; j++)
            ad += jac[row * cols + j] * d[j];
        t->trial_values[row] = t->sqrt_w[row] * ad - r[row]; /* scratch */
    }
    for (j = 0; j < cols; j++) {
        grad[j] = 0.0;
        for (row = 0; row < c->m; row++)
            grad[j] += t->sqrt_w[row] * jac[row * cols + j] * t->trial_values[row];
    }
}

/* The Tikhonov parameter of solve_step at Levenberg-Marquardt damping mu:
 * the caller's fixed damping is a floor. */
static double damping_at(const tug_call *c, double mu)
{
    return sqrt(mu > c->damping * c->damping ? mu : c->damping * c->damping);
}

/* When the least-squares step after releasing symbol `rel` does not raise
 * its weight (a rank-deficient problem's minimum-norm solution need not),
 * steepest descent does: from the last feasible step prev, move along the
 * projected negative gradient over rel and the factor's symbols that can
 * give weight (positive weight, or raised by prev), as far as the quadratic
 * model's minimum (a Cauchy step), and no farther than keeps them >= 0. */
static void descent_step(tug_call *c, const scm_state *s, const double *jac,
                         const size_t *col_start, size_t cols, size_t f, size_t rel,
                         double *dl)
{
    scm_tugger *t = c->t;
    size_t first = col_start[f], size = SCM__STATE_SIMPLEX_SIZE(s, f), j, row, k = 0;
    const double *w = SCM__STATE_WEIGHTS(s, f);
    unsigned char member[SCM_MAX_SIMPLEX_SIZE];
    double mean = 0.0, gp = 0.0, app = 0.0, tau, *p = t->x;
    memset(p, 0, cols * sizeof(double));
    for (j = 0; j < size; j++) {
        member[j] = first + j == rel || w[j] > ZERO_WEIGHT || t->prev[first + j] > STEP_EPS;
        if (member[j]) {
            mean += t->grad[first + j];
            k++;
        }
    }
    mean /= (double)k;
    for (j = 0; j < size; j++)
        if (member[j]) {
            p[first + j] = -(t->grad[first + j] - mean);
            gp += t->grad[first + j] * p[first + j];
        }
    for (row = 0; row < c->m; row++) {
        double ap = 0.0;
        for (j = 0; j < size; j++)
            ap += t->sqrt_w[row] * jac[row * cols + first + j] * p[first + j];
        app += ap * ap;
    }
    tau = (gp < 0.0 && app > 0.0) ? -gp / app : 0.0;
    for (j = 0; j < size; j++) /* weights the step raised from 0 stay >= 0 */
        if (member[j] && w[j] <= ZERO_WEIGHT && p[first + j] < 0.0 &&
            t->prev[first + j] + tau * p[first + j] < 0.0)
            tau = t->prev[first + j] / -p[first + j];
    for (j = 0; j < cols; j++)
        dl[j] = t->prev[j] + tau * p[j];
}

/* The step from s with boundary walking, as a small bound-constrained least
 * squares problem solved by an active set (Lawson and Hanson's scheme with
 * the weights' sum constraint): symbols with positive weight move freely;
 * a symbol at weight 0 is held at 0 unless its Lagrange multiplier says the
 * residual falls when weight flows into it (and c->hold does not mark it),
 * and is held again if the step would take it negative. On return `blocked` marks the symbols at 0 whose
 * multiplier is positive: the step would take them out of the simplex. */
scm_status scm__tug_active_step(tug_call *c, const scm_state *s, const double *jac,
                              const double *r, double mu, unsigned char *free_col,
                              unsigned char *blocked, double *dl)
{
    scm_tugger *t = c->t;
    size_t col_start[SCM_MAX_FACTORS], cols, j, f = 0, round, released = SCM__NONE;
    double eps_nu, gmax = 0.0;
    scm_status st;
    scm__tug_zone_layout(s, col_start, &cols);
    for (j = 0; j < cols; j++) {
        double w = *scm__tug_state_weight(s, j, col_start, &f);
        free_col[j] = !c->locked[f] && w > ZERO_WEIGHT;
        blocked[j] = 0;
        t->prev[j] = 0.0;
    }
    /* Multipliers below this (relative to the gradient at d = 0) are 0. */
    step_gradient(c, jac, r, t->prev, cols, t->grad);
    for (j = 0; j < cols; j++)
        gmax = fabs(t->grad[j]) > gmax ? fabs(t->grad[j]) : gmax;
    eps_nu = 1e-10 * gmax;
    for (round = 0; round < 3 * cols + 8; round++) {
        size_t release = cols;
        double most = -eps_nu, reach = 1.0;
        st = solve_step(c, s, jac, r, free_col, damping_at(c, mu), dl);
        if (st != SCM_OK)
            return st;
        if (released != SCM__NONE && dl[released] <= STEP_EPS) {
            scm__tug_state_weight(s, released, col_start, &f);
            descent_step(c, s, jac, col_start, cols, f, released, dl);
            return SCM_OK;
        }
        released = SCM__NONE;
        /* A released symbol the new step takes below 0: go from the last
         * feasible step toward the new one only as far as it allows, hold
         * the symbol at 0 there, and solve again. */
        for (j = 0; j < cols; j++)
            if (free_col[j] && *scm__tug_state_weight(s, j, col_start, &f) <= ZERO_WEIGHT &&
                dl[j] < -STEP_EPS && t->prev[j] / (t->prev[j] - dl[j]) < reach)
                reach = t->prev[j] / (t->prev[j] - dl[j]);
        if (reach < 1.0) {
            for (j = 0; j < cols; j++) {
                t->prev[j] += reach * (dl[j] - t->prev[j]);
                if (free_col[j] && *scm__tug_state_weight(s, j, col_start, &f) <= ZERO_WEIGHT &&
                    t->prev[j] <= STEP_EPS) {
                    t->prev[j] = 0.0;
                    free_col[j] = 0;
                }
            }
            continue;
        }
        memcpy(t->prev, dl, cols * sizeof(double));
        /* Multipliers of the held symbols: nu_j = grad_j - mu, mu being the
         * gradient shared by the factor's free symbols at the optimum. */
        step_gradient(c, jac, r, dl, cols, t->grad);
        for (f = 0; f < s->space->n_factors; f++) {
            size_t size = SCM__STATE_SIMPLEX_SIZE(s, f), k = 0;
            double shared = 0.0;
            if (c->locked[f])
                continue;
            for (j = col_start[f]; j < col_start[f] + size; j++)
                if (free_col[j]) {
                    shared += t->grad[j];
                    k++;
                }
            shared /= (double)k; /* k >= 1: the support is never empty */
            for (j = col_start[f]; j < col_start[f] + size; j++) {
                double nu = t->grad[j] - shared;
                if (free_col[j])
                    continue;
                blocked[j] = nu > eps_nu;
                if (nu < most && (c->hold == NULL || !c->hold[j])) {
                    most = nu;
                    release = j;
                }
            }
        }
        if (release == cols)
            return SCM_OK;
        free_col[release] = 1;
        blocked[release] = 0;
        released = release;
    }
    memcpy(dl, t->prev, cols * sizeof(double)); /* the round cap: last feasible */
    return SCM_OK;
}

/* Largest alpha in (0, 1] keeping s + alpha dl in its simplices, and the
 * column that reaches 0 first (cols if none limits the step). */
static double step_limit(const scm_state *s, const double *dl, size_t *hit)
{
    size_t col_start[SCM_MAX_FACTORS], cols, j, f = 0;
    double alpha = 1.0;
    scm__tug_zone_layout(s, col_start, &cols);
    *hit = cols;
    for (j = 0; j < cols; j++) {
        double w = *scm__tug_state_weight(s, j, col_start, &f);
        /* Symbols at 0 are held or move up; a rounding-sized negative step
         * on one is clamped by take_step, not a reason to stop. */
        if (dl[j] < 0.0 && w > ZERO_WEIGHT && w + dl[j] < 0.0 && w / -dl[j] <= alpha) {
            alpha = w / -dl[j];
            *hit = j;
        }
    }
    return alpha;
}

/* dst = src + alpha dl, clamped into the simplex, column `hit` exactly 0;
 * each factor that moves is renormalised to sum 1 against rounding, and a
 * factor with no step is copied bit for bit. */
static void take_step(scm_state *dst, const scm_state *src, const double *dl, double alpha,
                      size_t hit)
{
    size_t col_start[SCM_MAX_FACTORS], cols, i, j;
    scm_state_copy(dst, src, NULL);
    scm__tug_zone_layout(src, col_start, &cols);
    for (i = 0; i < src->space->n_factors; i++) {
        size_t size = SCM__STATE_SIMPLEX_SIZE(src, i);
        double *w = SCM__STATE_WEIGHTS(dst, i), sum = 0.0;
        int moves = 0;
        for (j = 0; j < size; j++)
            moves |= dl[col_start[i] + j] != 0.0 || col_start[i] + j == hit;
        if (!moves)
            continue;
        for (j = 0; j < size; j++) {
            size_t col = col_start[i] + j;
            double v = col == hit ? 0.0 : w[j] + alpha * dl[col];
            w[j] = v <= ZERO_WEIGHT ? 0.0 : (v > 1.0 ? 1.0 : v);
            sum += w[j];
        }
        if (sum != 1.0 && sum > 0.0)
            for (j = 0; j < size; j++)
                w[j] /= sum;
    }
}

/* ---- taking steps ----------------------------------------------------- */

/* The projected steepest-descent step over every unlocked symbol, held or
 * not (the true residual's gradient decides, not the active set): each
 * factor's part of -grad made to sum to 0, leaving out symbols at 0 it would
 * push down, scaled to the minimum of the linear model along it. It is 0
 * only where no move within the zone lowers the residual at first order. */
static void gradient_direction(tug_call *c, const scm_state *s, const double *jac,
                               const double *r, double *dl)
{
    scm_tugger *t = c->t;
    size_t col_start[SCM_MAX_FACTORS], cols, i, j, row;
    double gp = 0.0, app = 0.0, tau;
    unsigned char *use = t->mask;
    scm__tug_zone_layout(s, col_start, &cols);
    memset(dl, 0, cols * sizeof(double));
    step_gradient(c, jac, r, dl, cols, t->grad);
    for (i = 0; i < s->space->n_factors; i++)
        memset(use + col_start[i], !c->locked[i], SCM__STATE_SIMPLEX_SIZE(s, i));
    for (i = 0; i < s->space->n_factors; i++) {
        size_t first = col_start[i], size = SCM__STATE_SIMPLEX_SIZE(s, i), pass;
        for (pass = 0; pass <= size; pass++) {
            double mean = 0.0;
            size_t k = 0, dropped = 0;
            for (j = first; j < first + size; j++)
                if (use[j]) {
                    mean += t->grad[j];
                    k++;
                }
            if (k < 2)
                break;
            mean /= (double)k;
            for (j = first; j < first + size; j++) {
                dl[j] = use[j] ? -(t->grad[j] - mean) : 0.0;
                if (use[j] && dl[j] < 0.0 &&
                    SCM__STATE_WEIGHTS(s, i)[j - first] <= ZERO_WEIGHT) {
                    use[j] = 0;
                    dropped++;
                }
            }
            if (!dropped)
                break;
        }
        {
            /* One symbol left cannot move; gradients that differ only by
             * their rounding give no direction (scaled up, such a
             * difference would move the weights off their sum). */
            size_t k = 0;
            double lo = HUGE_VAL, hi = -HUGE_VAL, big = 0.0;
            for (j = first; j < first + size; j++)
                if (use[j]) {
                    k++;
                    lo = t->grad[j] < lo ? t->grad[j] : lo;
                    hi = t->grad[j] > hi ? t->grad[j] : hi;
                    big = fabs(t->grad[j]) > big ? fabs(t->grad[j]) : big;
                }
            if (k < 2 || hi - lo <= 64 * DBL_EPSILON * big)
                for (j = first; j < first + size; j++)
                    dl[j] = 0.0;
        }
    }
    for (j = 0; j < cols; j++)
        gp += t->grad[j] * dl[j];
    for (row = 0; row < c->m; row++) {
        double ap = 0.0;
        for (j = 0; j < cols; j++)
            ap += t->sqrt_w[row] * jac[row * cols + j] * dl[j];
        app += ap * ap;
    }
    tau = (gp < 0.0 && app > 0.0) ? -gp / app : 0.0;
    for (j = 0; j < cols; j++)
        dl[j] *= tau;
}

static double predicted_decrease(const tug_call *c, const double *jac, const double *r,
                                 const double *dl, double alpha, size_t cols);
static double actual_decrease(const tug_call *c, const double *r, const double *r_new);

/* Tries s + alpha dl, alpha from 1 (or the boundary) down by halves, into
 * tg->stepped; *accepted when one lowers the residual below res by a
 * decrease the linear model can resolve. */
static scm_status line_search(tug_call *c, const scm_state *s, const double *jac,
                              const double *r, const double *dl, double res,
                              int *accepted, double *new_res)
{
    scm_tugger *t = c->t;
    size_t cols = scm_state_zone_weight_count(s), hit, halvings;
    double alpha = step_limit(s, dl, &hit);
    *accepted = 0;
    for (halvings = 0; halvings <= MAX_HALVINGS && !*accepted; halvings++) {
        scm_status st;
        if (predicted_decrease(c, jac, r, dl, alpha, cols) <= NOISE_SHARE * res * res)
            break;
        take_step(t->stepped, s, dl, alpha, halvings == 0 ? hit : cols);
        st = scm__tug_evaluate(c, t->stepped, t->trial_values, NULL);
        if (st != SCM_OK)
            return st;
        *new_res = scm__tug_residual(c, t->trial_values, t->trial_resid);
        *accepted = *new_res < res;
        alpha *= 0.5;
    }
    return SCM_OK;
}

/* The squared Frobenius norm of the weighted Jacobian's unlocked columns:
 * the scale of the damping. */
static double jacobian_scale(const tug_call *c, const scm_state *s, const double *jac)
{
    size_t col_start[SCM_MAX_FACTORS], cols, i, j, row;
    double sum = 0.0;
    scm__tug_zone_layout(s, col_start, &cols);
    for (i = 0; i < s->space->n_factors; i++) {
        if (c->locked[i])
            continue;
        for (j = col_start[i]; j < col_start[i] + SCM__STATE_SIMPLEX_SIZE(s, i); j++)
            for (row = 0; row < c->m; row++) {
                double a = c->t->sqrt_w[row] * jac[row * cols + j];
                sum += a * a;
            }
    }
    return sum;
}

/* How much the linear model says the step alpha dl lowers |r|^2:
 * |r|^2 - |r - A d|^2 = (2 r - A d) . A d, written so that the residual's
 * own size does not cancel. */
static double predicted_decrease(const tug_call *c, const double *jac, const double *r,
                                 const double *dl, double alpha, size_t cols)
{
    size_t row, j;
    double sum = 0.0;
    for (row = 0; row < c->m; row++) {
        double ad = 0.0;
        for (j = 0; j < cols; j++)
            ad += jac[row * cols + j] * dl[j];
        ad *= alpha * c->t->sqrt_w[row];
        sum += (2.0 * r[row] - ad) * ad;
    }
    return sum;
}

/* |r|^2 - |r'|^2 row by row, so that rows that did not change cancel
 * exactly instead of leaving their rounding. */
static double actual_decrease(const tug_call *c, const double *r, const double *r_new)
{
    size_t row;
    double sum = 0.0;
    for (row = 0; row < c->m; row++)
        sum += (r[row] - r_new[row]) * (r[row] + r_new[row]);
    return sum;
}

/* See tug.h. */
int scm__tug_zero_step(const double *dl, size_t cols)
{
    size_t j;
    for (j = 0; j < cols && fabs(dl[j]) <= STEP_EPS; j++)
        ;
    return j == cols;
}

/* See tug.h. */
int scm__tug_has_zero_weight(const scm_state *s, size_t i)
{
    size_t j;
    for (j = 0; j < SCM__STATE_SIMPLEX_SIZE(s, i); j++)
        if (SCM__STATE_WEIGHTS(s, i)[j] <= ZERO_WEIGHT)
            return 1;
    return 0;
}

/* A trust region in Levenberg-Marquardt form: the step of the active set at
 * the damping in force, cut at the first face it reaches (the paper's
 * boundary walking), is taken when the residual falls by at least a small
 * share of what the linear model predicted; otherwise the damping grows
 * and the active set is solved again, which turns the step toward the
 * true residual's steepest descent and lets held symbols back in where
 * that descent wants them. The damping starts at 0 in every call (the
 * paper's undamped pseudo-inverse) and falls back toward 0 after well
 * predicted steps. Last, projected steepest descent over every unlocked
 * symbol, halved up to MAX_HALVINGS times, which fails only where no move
 * in the zone lowers the residual. The accepted state is left in
 * tg->stepped. */
scm_status scm__tug_descend(tug_call *c, const scm_state *s, const double *jac,
                            const double *r, unsigned char *free_col, unsigned char *blocked,
                            double *dl, double res, double *mu, int *accepted,
                            double *new_res, int *on_face)
{
    scm_tugger *t = c->t;
    size_t cols = scm_state_zone_weight_count(s), trial, hit;
    double scale = jacobian_scale(c, s, jac), alpha;
    scm_status st = SCM_OK;
    *accepted = 0;
    *on_face = 0;
    if (!(scale > 0.0))
        return SCM_OK; /* nothing the zone can do moves the tugged quantities */
    for (trial = 0; trial < MAX_TRIALS; trial++) {
        double pred, actual;
        if (trial > 0) {
            *mu = *mu > 0.0 ? 4.0 * *mu : 1e-4 * scale;
            st = scm__tug_active_step(c, s, jac, r, *mu, free_col, blocked, dl);
            if (st != SCM_OK)
                return st;
        }
        if (scm__tug_zero_step(dl, cols))
            break;
        alpha = step_limit(s, dl, &hit);
        pred = predicted_decrease(c, jac, r, dl, alpha, cols);
        if (pred <= NOISE_SHARE * res * res)
            break; /* converged to rounding in the zone */
        take_step(t->stepped, s, dl, alpha, hit);
        st = scm__tug_evaluate(c, t->stepped, t->trial_values, NULL);
        if (st != SCM_OK)
            return st;
        *new_res = scm__tug_residual(c, t->trial_values, t->trial_resid);
        actual = actual_decrease(c, r, t->trial_resid);
        if (*new_res < res && actual >= 1e-4 * pred) {
            double ratio = pred > 0.0 ? actual / pred : 1.0;
            if (ratio < 0.25)
                *mu = *mu > 0.0 ? 2.0 * *mu : 1e-4 * scale;
            else if (ratio > 0.75)
                *mu = *mu / 3.0 < 1e-12 * scale ? 0.0 : *mu / 3.0;
            *accepted = 1;
            *on_face = hit < cols;
            return SCM_OK;
        }
    }
    gradient_direction(c, s, jac, r, dl);
    if (scm__tug_zero_step(dl, cols))
        return SCM_OK;
    return line_search(c, s, jac, r, dl, res, accepted, new_res);
}

/* See tug.h. */
/* How far the weighted residual's value can be off by rounding: each
 * tugged value is a sum of terms as large as its Jacobian's entries (the
 * corners' values), each rounded, and the goal is subtracted from it. */
static double residual_noise(const tug_call *c, const double *jac, size_t cols)
{
    size_t row, col;
    double sum = 0.0;
    for (row = 0; row < c->m; row++) {
        double scale = fabs(c->target->goal[row]), e;
        for (col = 0; col < cols; col++)
            scale = fmax(scale, fabs(jac[row * cols + col]));
        e = 16.0 * DBL_EPSILON * c->t->sqrt_w[row] * scale;
        sum += e * e;
    }
    return sqrt(sum);
}

double scm__tug_descent_rate(const tug_call *c, const scm_state *s, const double *jac,
                             const double *r, double res, size_t f,
                             const unsigned char *to)
{
    size_t col_start[SCM_MAX_FACTORS], cols, size = SCM__STATE_SIMPLEX_SIZE(s, f), a, b, row;
    const double *w = SCM__STATE_WEIGHTS(s, f);
    double g[SCM_MAX_SIMPLEX_SIZE], best = 0.0, noise;
    if (!(res > 0.0))
        return 0.0;
    scm__tug_zone_layout(s, col_start, &cols);
    noise = residual_noise(c, jac, cols);
    for (b = 0; b < size; b++) { /* the gradient of |r|^2 / 2 */
        g[b] = 0.0;
        for (row = 0; row < c->m; row++)
            g[b] -= c->t->sqrt_w[row] * jac[row * cols + col_start[f] + b] * r[row];
    }
    for (a = 0; a < size; a++) {
        if (w[a] <= ZERO_WEIGHT)
            continue;
        for (b = 0; b < size; b++) {
            double norm = 0.0, rate;
            /* Moving all of w[a] lowers |r|^2 by 2 (g[a] - g[b]) w[a] at
             * first order: where that is lost in rounding, it is no way on. */
            if (b == a || (to != NULL && !to[b]) ||
                !(2.0 * (g[a] - g[b]) * w[a] > NOISE_SHARE * res * res))
                continue;
            for (row = 0; row < c->m; row++) {
                double d = c->t->sqrt_w[row] *
                           (jac[row * cols + col_start[f] + b] - jac[row * cols + col_start[f] + a]);
                norm += d * d;
            }
            /* Nor is a slope within the rounding of r itself. */
            rate = norm > 0.0 && g[a] - g[b] > noise * sqrt(norm)
                       ? (g[a] - g[b]) / (sqrt(norm) * res)
                       : 0.0;
            best = rate > best ? rate : best;
        }
    }
    return best;
}

/* ---- the Newton step --------------------------------------------------- */

/* Cholesky factorisation of the n x n symmetric matrix a + shift I into l
 * (lower, row-major); 0 when it is not positive definite. */
static int cholesky(const double *a, double shift, size_t n, double *l)
{
    size_t i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j <= i; j++) {
            double sum = a[i * n + j] + (i == j ? shift : 0.0);
            for (k = 0; k < j; k++)
                sum -= l[i * n + k] * l[j * n + k];
            if (i == j) {
                if (!(sum > 0.0))
                    return 0;
                l[i * n + i] = sqrt(sum);
            } else {
                l[i * n + j] = sum / l[j * n + j];
            }
        }
    return 1;
}

/* x = -(l l^T)^-1 g. */
static void cholesky_solve(const double *l, const double *g, size_t n, double *x)
{
    size_t i = 0, k;
    for (i = 0; i < n; i++) {
        double sum = -g[i];
        for (k = 0; k < i; k++)
            sum -= l[i * n + k] * x[k];
        x[i] = sum / l[i * n + i];
    }
    while (i-- > 0) {
        double sum = x[i];
        for (k = i + 1; k < n; k++)
            sum -= l[k * n + i] * x[k];
        x[i] = sum / l[i * n + i];
    }
}

/* The directions of the support's faces: for each free factor, weight
 * moved from its heaviest symbol (the pivot) to each other symbol of the
 * support. Returns how many, into t->plus / t->minus. */
static size_t face_basis(const tug_call *c, const scm_state *s, const size_t *col_start)
{
    size_t i, j, n = 0;
    for (i = 0; i < s->space->n_factors; i++) {
        const double *w = SCM__STATE_WEIGHTS(s, i);
        size_t size = SCM__STATE_SIMPLEX_SIZE(s, i), pivot = 0;
        if (c->locked[i])
            continue;
        for (j = 1; j < size; j++)
            if (w[j] > w[pivot])
                pivot = j;
        for (j = 0; j < size; j++)
            if (j != pivot && w[j] > ZERO_WEIGHT) {
                c->t->plus[n] = col_start[i] + j;
                c->t->minus[n++] = col_start[i] + pivot;
            }
    }
    return n;
}

/* The weighted Jacobian along basis direction k: out[row]. */
static double basis_image(const tug_call *c, const double *jac, size_t cols, size_t row,
                          size_t k)
{
    return c->t->sqrt_w[row] *
           (jac[row * cols + c->t->plus[k]] - jac[row * cols + c->t->minus[k]]);
}

/* The Hessian of |r|^2 / 2 over the face basis, into t->hess, and the
 * gradient into t->ngrad: Gauss-Newton's J^T J plus the second-order term
 * -sum_i r_i d2q_i, from differences of the Jacobian along each direction
 * (the multilinear map is linear in each factor's weights, so they are
 * exact there up to rounding). Costs n Jacobian evaluations. */
static scm_status face_hessian(tug_call *c, const scm_state *s, const double *jac,
                               const double *r, size_t cols, size_t n)
{
    scm_tugger *t = c->t;
    size_t k, l, row, f = 0;
    const double h = 1e-6; /* the pivot carries at least 1/size of the weight */
    for (k = 0; k < n; k++) {
        t->ngrad[k] = 0.0;
        for (row = 0; row < c->m; row++)
            t->ngrad[k] -= basis_image(c, jac, cols, row, k) * r[row];
        for (l = 0; l <= k; l++) {
            double sum = 0.0;
            for (row = 0; row < c->m; row++)
                sum += basis_image(c, jac, cols, row, k) * basis_image(c, jac, cols, row, l);
            t->hess[k * n + l] = t->hess[l * n + k] = sum;
        }
    }
    for (k = 0; k < n; k++) {
        size_t col_start[SCM_MAX_FACTORS], c2;
        scm_status st;
        scm_state_copy(t->candidate, s, NULL);
        scm__tug_zone_layout(s, col_start, &c2);
        /* The two columns are one factor's: move h of weight between them. */
        scm__tug_state_weight(s, t->plus[k], col_start, &f);
        SCM__STATE_WEIGHTS(t->candidate, f)[t->plus[k] - col_start[f]] += h;
        SCM__STATE_WEIGHTS(t->candidate, f)[t->minus[k] - col_start[f]] -= h;
        st = scm__tug_evaluate(c, t->candidate, t->trial_values, t->trial_jac);
        if (st != SCM_OK)
            return st;
        for (l = 0; l < n; l++) {
            double sum = 0.0;
            for (row = 0; row < c->m; row++)
                sum -= r[row] * (basis_image(c, t->trial_jac, cols, row, l) -
                                 basis_image(c, jac, cols, row, l)) / h;
            t->hess_s[k * n + l] = sum;
        }
    }
    for (k = 0; k < n; k++) /* symmetrised: differences are not exactly */
        for (l = 0; l < n; l++)
            t->hess[k * n + l] += 0.5 * (t->hess_s[k * n + l] + t->hess_s[l * n + k]);
    return SCM_OK;
}

/* See tug.h. */
scm_status scm__tug_newton(tug_call *c, const scm_state *s, const double *jac,
                           const double *r, double res, int *accepted, double *new_res,
                           int *on_face)
{
    scm_tugger *t = c->t;
    size_t col_start[SCM_MAX_FACTORS], cols, n, k, l, trial, hit;
    double scale = 0.0;
    scm_status st;
    *accepted = 0;
    *on_face = 0;
    scm__tug_zone_layout(s, col_start, &cols);
    n = face_basis(c, s, col_start);
    if (n == 0)
        return SCM_OK;
    st = face_hessian(c, s, jac, r, cols, n);
    if (st != SCM_OK)
        return st;
    for (k = 0; k < n; k++)
        scale += fabs(t->hess[k * n + k]);
    if (!(scale > 0.0))
        return SCM_OK;
    for (trial = 0; trial < MAX_TRIALS; trial++) {
        double pred = 0.0, actual, alpha;
        if (!cholesky(t->hess, c->newton_mu, n, t->chol)) {
            c->newton_mu = c->newton_mu > 0.0 ? 4.0 * c->newton_mu : 1e-8 * scale;
            continue;
        }
        cholesky_solve(t->chol, t->ngrad, n, t->x);
        memset(t->step, 0, cols * sizeof(double));
        for (k = 0; k < n; k++) {
            t->step[t->plus[k]] += t->x[k];
            t->step[t->minus[k]] -= t->x[k];
        }
        alpha = step_limit(s, t->step, &hit);
        for (k = 0; k < n; k++) { /* -(g.d + d.H.d / 2), the model's decrease */
            double hx = 0.0;
            for (l = 0; l < n; l++)
                hx += t->hess[k * n + l] * t->x[l];
            pred -= alpha * t->x[k] * (t->ngrad[k] + 0.5 * alpha * hx);
        }
        if (pred <= 0.5 * NOISE_SHARE * res * res)
            return SCM_OK; /* converged to rounding: nothing to gain */
        take_step(t->stepped, s, t->step, alpha, hit);
        st = scm__tug_evaluate(c, t->stepped, t->trial_values, NULL);
        if (st != SCM_OK)
            return st;
        *new_res = scm__tug_residual(c, t->trial_values, t->trial_resid);
        actual = 0.5 * actual_decrease(c, r, t->trial_resid);
        if (*new_res < res && actual >= 1e-4 * pred) {
            double ratio = pred > 0.0 ? actual / pred : 1.0;
            if (ratio > 0.75)
                c->newton_mu /= 3.0;
            else if (ratio < 0.25)
                c->newton_mu = c->newton_mu > 0.0 ? 2.0 * c->newton_mu : 1e-8 * scale;
            *accepted = 1;
            *on_face = hit < cols;
            return SCM_OK;
        }
        c->newton_mu = c->newton_mu > 0.0 ? 4.0 * c->newton_mu : 1e-8 * scale;
    }
    return SCM_OK;
}
