/* tug_step.c: the tugging step within one zone (appendix A.1): the
 * pseudo-inverse in redundant coordinates, boundary walking as an active
 * set, and the fallbacks that guarantee descent. */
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
 * residual falls when weight flows into it, and is held again if the step
 * would take it negative. On return `blocked` marks the symbols at 0 whose
 * multiplier is positive: the step would take them out of the simplex. */
scm_status scm__tug_active_step(tug_call *c, const scm_state *s, const double *jac,
                              const double *r, unsigned char *free_col,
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
        st = solve_step(c, s, jac, r, free_col, c->damping, dl);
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
            double mu = 0.0;
            if (c->locked[f])
                continue;
            for (j = col_start[f]; j < col_start[f] + size; j++)
                if (free_col[j]) {
                    mu += t->grad[j];
                    k++;
                }
            mu /= (double)k; /* k >= 1: the support is never empty */
            for (j = col_start[f]; j < col_start[f] + size; j++) {
                double nu = t->grad[j] - mu;
                if (free_col[j])
                    continue;
                blocked[j] = nu > eps_nu;
                if (nu < most) {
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

/* The projected steepest-descent step over the free columns: each factor's
 * part of -grad made to sum to 0, leaving out symbols at 0 it would push
 * down, scaled to the minimum of the linear model along it. */
static void gradient_direction(tug_call *c, const scm_state *s, const double *jac,
                               const double *r, const unsigned char *free_col, double *dl)
{
    scm_tugger *t = c->t;
    size_t col_start[SCM_MAX_FACTORS], cols, i, j, row, f = 0;
    double gp = 0.0, app = 0.0, tau;
    unsigned char *use = t->mask;
    scm__tug_zone_layout(s, col_start, &cols);
    memset(dl, 0, cols * sizeof(double));
    step_gradient(c, jac, r, dl, cols, t->grad);
    memcpy(use, free_col, cols);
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
                    *scm__tug_state_weight(s, j, col_start, &f) <= ZERO_WEIGHT) {
                    use[j] = 0;
                    dropped++;
                }
            }
            if (!dropped)
                break;
        }
        {
            size_t k = 0; /* one symbol left cannot move: no step here */
            for (j = first; j < first + size; j++)
                k += use[j];
            if (k < 2)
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

/* Tries s + alpha dl, alpha from 1 (or the boundary) down by halves, into
 * tg->stepped; *accepted when one lowers the residual below res. */
static scm_status line_search(tug_call *c, const scm_state *s, const double *dl,
                              double res, size_t max_halvings, int *accepted,
                              double *new_res)
{
    scm_tugger *t = c->t;
    size_t cols = scm_state_zone_weight_count(s), hit, halvings;
    double alpha = step_limit(s, dl, &hit);
    *accepted = 0;
    for (halvings = 0; halvings <= max_halvings && !*accepted; halvings++) {
        scm_status st;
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

/* The pseudo-inverse step first, as the paper has it (halved a few times
 * if it overshoots: the map is only multilinear). Where it fails (far from
 * linear, or dominated by an ill-conditioned direction), Levenberg-Marquardt
 * steps of growing damping, and last steepest descent, which cannot fail
 * where the gradient is not 0. The accepted state is left in tg->stepped. */
scm_status scm__tug_descend(tug_call *c, const scm_state *s, const double *jac,
                          const double *r, const unsigned char *free_col, double *dl,
                          double res, int *accepted, double *new_res)
{
    size_t k, j, row, cols = scm_state_zone_weight_count(s);
    scm_status st = line_search(c, s, dl, res, FEW_HALVINGS, accepted, new_res);
    double sigma = 0.0; /* the weighted Jacobian's Frobenius norm: a scale */
    for (row = 0; row < c->m; row++)
        for (j = 0; j < cols; j++)
            if (free_col[j])
                sigma += c->t->sqrt_w[row] * c->t->sqrt_w[row] * jac[row * cols + j] *
                         jac[row * cols + j];
    sigma = sqrt(sigma);
    for (k = 0; st == SCM_OK && !*accepted && k < 6 && sigma > 0.0; k++) {
        st = solve_step(c, s, jac, r, free_col, sigma * pow(10.0, (double)k - 4.0), dl);
        if (st == SCM_OK)
            st = line_search(c, s, dl, res, FEW_HALVINGS, accepted, new_res);
    }
    if (st == SCM_OK && !*accepted) {
        gradient_direction(c, s, jac, r, free_col, dl);
        st = line_search(c, s, dl, res, MAX_HALVINGS, accepted, new_res);
    }
    return st;
}

