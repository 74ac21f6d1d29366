/* tug.c: tugging (appendix A.1): pseudo-inverse steps, boundary walking,
 * zone transitions, factor locking. See scm_tug.h for the algorithm. */
#include <math.h>
#include <string.h>

#include "model.h"
#include "pinv.h"
#include "scm_tug.h"

/* A weight step below this is no step; a multiplier or an improvement below
 * it is no reason to move. Weights live in [0, 1], so it is absolute. */
#define STEP_EPS 1e-13
/* Weights at or below this count as 0: steps snap them to 0, so rounding
 * never leaves a state a hair inside a simplex it should sit on the face of. */
#define ZERO_WEIGHT 1e-14
/* How many halvings a step may take before the call gives up on it: few
 * for the pseudo-inverse and damped steps (a better direction follows),
 * many for steepest descent (the last resort). */
#define FEW_HALVINGS 4
#define MAX_HALVINGS 40
/* Candidate zones examined at one boundary, at most (several factors at a
 * boundary at once multiply their neighbours). */
#define MAX_CANDIDATES 64

struct scm_tugger {
    scm_allocator alloc;
    scm_space *space;
    size_t max_rows, max_cols;
    /* Scratch states: the caller's state as it came in (restored on error),
     * a candidate zone, a stepped trial, and the best candidate so far. */
    scm_state *backup, *candidate, *stepped, *best;
    double *values, *trial_values, *sqrt_w, *resid, *trial_resid, *grad;
    double *jac, *trial_jac;   /* rows x cols, row-major, as eval writes them */
    double *a;                 /* rows x free columns, column-major, for the SVD */
    double *x;                 /* the pseudo-inverse solution, per free column */
    double *step, *trial_step; /* per zone column */
    double *prev;              /* the active set's last feasible step */
    double *cand_resid;        /* a candidate zone's residual vector */
    unsigned char *free_col, *blocked_col, *trial_free, *trial_blocked, *mask;
    /* Simplices left during the current call: banned while their stamp
     * equals the call's generation, so no per-call clearing is needed. */
    unsigned long *ban_stamp;
    size_t ban_offset[SCM_MAX_FACTORS];
    unsigned long generation;
    scm__svd_work svd;
};

typedef struct tug_call {
    scm_tugger *t;
    const scm_tug_target *target;
    size_t m;
    int backend; /* SCM__SVD_*, or 0 for SCM_SVD_AUTO */
    double tolerance, rtol, damping;
    size_t max_iterations;
    unsigned char locked[SCM_MAX_FACTORS];
    scm_error *err;
} tug_call;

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
    if (def != NULL) {
        st = scm__check_def(def->struct_size, sizeof(size_t), sizeof *def, fn, err);
        if (st != SCM_OK)
            return st;
    }
    st = scm__allocator_init(&alloc,
                             def && SCM__DEF_HAS(def, scm_tugger_def, allocator) &&
                                     def->allocator
                                 ? def->allocator : &space->alloc,
                             fn, err);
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

/* ---- evaluation and residuals ------------------------------------------ */

/* Values (and, when jac is not NULL, the Jacobian) of the tugged quantities
 * at s, checked to be finite. */
static scm_status evaluate(tug_call *c, const scm_state *s, double *values, double *jac)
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
static double residual(const tug_call *c, const double *values, double *r)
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
static void zone_layout(const scm_state *s, size_t *col_start, size_t *cols)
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
    zone_layout(s, col_start, &cols);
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

static const double *state_weight(const scm_state *s, size_t col, const size_t *col_start,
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
static scm_status active_step(tug_call *c, const scm_state *s, const double *jac,
                              const double *r, unsigned char *free_col,
                              unsigned char *blocked, double *dl)
{
    scm_tugger *t = c->t;
    size_t col_start[SCM_MAX_FACTORS], cols, j, f = 0, round, released = SCM__NONE;
    double eps_nu, gmax = 0.0;
    scm_status st;
    zone_layout(s, col_start, &cols);
    for (j = 0; j < cols; j++) {
        double w = *state_weight(s, j, col_start, &f);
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
            state_weight(s, released, col_start, &f);
            descent_step(c, s, jac, col_start, cols, f, released, dl);
            return SCM_OK;
        }
        released = SCM__NONE;
        /* A released symbol the new step takes below 0: go from the last
         * feasible step toward the new one only as far as it allows, hold
         * the symbol at 0 there, and solve again. */
        for (j = 0; j < cols; j++)
            if (free_col[j] && *state_weight(s, j, col_start, &f) <= ZERO_WEIGHT &&
                dl[j] < -STEP_EPS && t->prev[j] / (t->prev[j] - dl[j]) < reach)
                reach = t->prev[j] / (t->prev[j] - dl[j]);
        if (reach < 1.0) {
            for (j = 0; j < cols; j++) {
                t->prev[j] += reach * (dl[j] - t->prev[j]);
                if (free_col[j] && *state_weight(s, j, col_start, &f) <= ZERO_WEIGHT &&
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
    zone_layout(s, col_start, &cols);
    *hit = cols;
    for (j = 0; j < cols; j++) {
        double w = *state_weight(s, j, col_start, &f);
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
    zone_layout(src, col_start, &cols);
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
    zone_layout(s, col_start, &cols);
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
                    *state_weight(s, j, col_start, &f) <= ZERO_WEIGHT) {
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
        st = evaluate(c, t->stepped, t->trial_values, NULL);
        if (st != SCM_OK)
            return st;
        *new_res = residual(c, t->trial_values, t->trial_resid);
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
static scm_status descend(tug_call *c, const scm_state *s, const double *jac,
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
        st = evaluate(c, tg->candidate, tg->trial_values, NULL);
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
    scm_status st = evaluate(c, tg->candidate, tg->trial_values, tg->trial_jac);
    *score = HUGE_VAL;
    if (st != SCM_OK)
        return st;
    residual(c, tg->trial_values, tg->cand_resid);
    st = active_step(c, tg->candidate, tg->trial_jac, tg->cand_resid, tg->trial_free,
                     tg->trial_blocked, tg->trial_step);
    if (st != SCM_OK)
        return st;
    zone_layout(tg->candidate, col_start, &cols);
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
    st = descend(c, tg->candidate, tg->trial_jac, tg->cand_resid, tg->trial_free,
                 tg->trial_step, res, &accepted, score);
    if (st == SCM_OK && !accepted)
        *score = HUGE_VAL;
    return st;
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
            if (score < best_score || (score == best_score && zone < best_zone &&
                                       score < HUGE_VAL)) {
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
    scm_status st = scm__check_def(target->struct_size, sizeof *target, sizeof *target,
                                   fn, err);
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
    scm_status st = active_step(c, s, t->jac, t->resid, t->free_col, t->blocked_col,
                                t->step);
    if (st != SCM_OK)
        return st;
    zone_layout(s, col_start, &cols);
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
        scm_state_copy(s, t->best, NULL);
        rep->zones_entered++;
        st = evaluate(c, s, t->values, t->jac);
        if (st == SCM_OK)
            *res = residual(c, t->values, t->resid);
        return st;
    }
    if (no_step) {
        *done = 1;
        rep->stop = SCM_TUG_STALLED;
        return SCM_OK;
    }
    st = descend(c, s, t->jac, t->resid, t->free_col, t->step, *res, &accepted, &tried);
    if (st != SCM_OK)
        return st;
    if (!accepted) {
        *done = 1;
        rep->stop = SCM_TUG_STALLED;
        return SCM_OK;
    }
    scm_state_copy(s, t->stepped, NULL);
    rep->steps++;
    /* Progress was made: simplices left before it may be entered again.
     * Zone changes alone cannot cycle, as they never change the residual. */
    t->generation++;
    st = evaluate(c, s, t->values, t->jac);
    if (st == SCM_OK)
        *res = residual(c, t->values, t->resid);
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
    st = evaluate(&c, s, t->values, t->jac);
    if (st != SCM_OK)
        return st;
    res = residual(&c, t->values, t->resid);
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
