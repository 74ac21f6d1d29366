/* test_tug_quality.c: what a person dragging a picture sees of tugging
 * (issue 11). Every stop is checked by an independent brute-force
 * directional search that uses only the public evaluation API; the figures
 * (share of goals reached, steps per goal, stops by reason) are printed. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const names_xy[] = {"x", "y"};
static const size_t rows_xy[] = {0, 1};

/* ---- random problems --------------------------------------------------- */

static int contains_all(const size_t *big, size_t nb, const size_t *small, size_t ns)
{
    size_t i, j;
    for (i = 0; i < ns; i++) {
        for (j = 0; j < nb && big[j] != small[i]; j++)
            ;
        if (j == nb)
            return 0;
    }
    return 1;
}

/* A connected complex of 1 to max_simplices simplices of dimension 1 to 3:
 * each new simplex keeps a face (a vertex or more) of an earlier one and
 * adds symbols, new or old. */
static scm_complex *connected_complex(test_rng *r, size_t max_simplices)
{
    size_t want = 1 + rng_below(r, max_simplices), sizes[32], members[32 * 4], start[32];
    size_t n_simp = 0, n_sym = 0, total = 0, tries;
    char buf[48][8];
    const char *names[48];
    scm_complex *c = NULL;
    scm_error err;
    for (tries = 0; n_simp < want && tries < 200; tries++) {
        size_t k = 2 + rng_below(r, 3), cand[4], m = 0, s;
        int ok = 1;
        if (n_simp > 0) { /* a face of an earlier simplex */
            size_t base = rng_below(r, n_simp), keep = 1 + rng_below(r, k - 1);
            while (m < keep && m < sizes[base]) {
                size_t x = members[start[base] + rng_below(r, sizes[base])], j;
                for (j = 0; j < m && cand[j] != x; j++)
                    ;
                if (j == m)
                    cand[m++] = x;
            }
        }
        while (m < k) { /* symbols n_sym, n_sym + 1, ... are new */
            size_t fresh = 0, x, j;
            for (j = 0; j < m; j++)
                fresh += cand[j] >= n_sym;
            x = rng_below(r, 3) == 0 && n_sym > 0 ? rng_below(r, n_sym) : n_sym + fresh;
            for (j = 0; j < m && cand[j] != x; j++)
                ;
            if (j < m)
                continue;
            if (x >= 40)
                break;
            cand[m++] = x;
        }
        for (s = 0; s < n_simp && ok; s++)
            ok = !contains_all(members + start[s], sizes[s], cand, m) &&
                 !contains_all(cand, m, members + start[s], sizes[s]);
        if (!ok || m < 2)
            continue;
        for (s = 0; s < m; s++)
            n_sym = cand[s] >= n_sym ? cand[s] + 1 : n_sym;
        start[n_simp] = total;
        sizes[n_simp++] = m;
        memcpy(members + total, cand, m * sizeof(size_t));
        total += m;
    }
    for (tries = 0; tries < n_sym; tries++) {
        snprintf(buf[tries], sizeof buf[tries], "s%zu", tries);
        names[tries] = buf[tries];
    }
    if (scm_complex_create(NULL, n_sym, names, n_simp, sizes, members, &c, &err) != SCM_OK)
        fail_msg("connected_complex: %s", err.message);
    return c;
}

typedef struct problem {
    scm_space *sp;
    scm_model *m;
    scm_state *s;
    scm_tugger *t;
    double scale; /* the spread of the vertex images: the picture's size */
} problem;

static void problem_open(problem *p, size_t k, scm_complex **factors, const double *configs)
{
    size_t i, V;
    memset(p, 0, sizeof *p);
    expect_ok(scm_space_create(NULL, k, factors, NULL, &p->sp, NULL));
    for (i = 0; i < k; i++)
        scm_complex_destroy(factors[i]);
    V = scm_space_vertex_count(p->sp);
    expect_ok(scm_model_create(NULL, p->sp, 2, names_xy, &p->m, NULL));
    expect_ok(scm_model_set_vertices(p->m, configs, 2 * V, NULL));
    expect_ok(scm_state_create(NULL, p->sp, &p->s, NULL));
    expect_ok(scm_tugger_create(NULL, p->sp, 2, &p->t, NULL));
    {
        double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
        for (i = 0; i < 2 * V; i++) {
            lo[i % 2] = configs[i] < lo[i % 2] ? configs[i] : lo[i % 2];
            hi[i % 2] = configs[i] > hi[i % 2] ? configs[i] : hi[i % 2];
        }
        p->scale = fmax(hi[0] - lo[0], hi[1] - lo[1]);
        if (p->scale == 0.0)
            p->scale = 1.0;
    }
}

static void problem_close(problem *p)
{
    scm_tugger_destroy(p->t);
    scm_state_destroy(p->s);
    scm_model_destroy(p->m);
    scm_space_destroy(p->sp);
}

/* A random problem of 1..max_factors random connected complexes with
 * random 2D vertex images in [-2, 2]. */
static void random_problem(problem *p, test_rng *r, size_t max_factors)
{
    scm_complex *fs[4];
    size_t k = 1 + rng_below(r, max_factors), i, V = 1;
    double *configs;
    for (i = 0; i < k; i++) {
        fs[i] = connected_complex(r, 12);
        V *= scm_complex_symbol_count(fs[i]);
    }
    configs = malloc(2 * V * sizeof(double));
    assert_non_null(configs);
    for (i = 0; i < 2 * V; i++)
        configs[i] = rng_uniform(r) * 4 - 2;
    problem_open(p, k, fs, configs);
    free(configs);
}

static double residual_at(const problem *p, const scm_state *s, const double *goal)
{
    double x[2];
    expect_ok(scm_model_eval_subset(p->m, s, rows_xy, 2, x, NULL));
    return hypot(goal[0] - x[0], goal[1] - x[1]);
}

/* ---- the independent check of a stop ------------------------------------ */

/* The steepest relative decrease of the residual that a brute-force search
 * finds from p->s: for every unlocked factor, every simplex holding the
 * factor's support (the owner and every neighbour that shares it), and
 * every move of a small weight t from a symbol of the support to another
 * symbol of that simplex, (|r| - |r(t)|) / (t * scale); also the same
 * moves from every neighbour vertex reached through a hold pose are not
 * searched here (that is the caller's). Positive values are descent. */
static double steepest_probe(const problem *p, const double *goal, const int *locked)
{
    size_t k = scm_space_factor_count(p->sp), f, j;
    double base = residual_at(p, p->s, goal), worst = -HUGE_VAL;
    scm_state *probe = NULL;
    expect_ok(scm_state_clone(p->s, &probe, NULL));
    for (f = 0; f < k; f++) {
        const scm_complex *c = scm_space_factor(p->sp, f);
        size_t owner = scm_state_factor_simplex(p->s, f), size, support[4], ns = 0;
        size_t sibs[64], n_sibs, sb;
        const size_t *syms = scm_complex_simplex_symbols(c, owner, &size);
        const double *w = scm_state_simplex_weights(p->s, f, &size);
        if (locked != NULL && locked[f])
            continue;
        for (j = 0; j < size; j++)
            if (w[j] > 0)
                support[ns++] = syms[j];
        expect_ok(scm_complex_simplices_containing(c, support, ns, sibs, 64, &n_sibs, NULL));
        for (sb = 0; sb < n_sibs; sb++) {
            size_t tsize, a, b;
            const size_t *tsyms = scm_complex_simplex_symbols(c, sibs[sb], &tsize);
            double wt[4];
            for (a = 0; a < tsize; a++) {
                wt[a] = 0;
                for (j = 0; j < size; j++)
                    if (syms[j] == tsyms[a])
                        wt[a] = w[j];
            }
            for (a = 0; a < tsize; a++) {
                if (wt[a] <= 0)
                    continue;
                for (b = 0; b < tsize; b++) {
                    double moved[4], t = 1e-7 * fmin(1.0, wt[a] / 1e-3), rate;
                    if (b == a)
                        continue;
                    t = fmin(t, wt[a]);
                    memcpy(moved, wt, sizeof moved);
                    moved[a] -= t;
                    moved[b] += t;
                    expect_ok(scm_state_copy(probe, p->s, NULL));
                    expect_ok(scm_state_set_factor(probe, f, sibs[sb], moved, tsize, NULL));
                    rate = (base - residual_at(p, probe, goal)) / (t * p->scale);
                    worst = rate > worst ? rate : worst;
                }
            }
        }
    }
    scm_state_destroy(probe);
    return worst;
}

/* A stop short of the goal must be a local optimum: no probe finds a
 * relative decrease rate above this (rounding of |r| at t = 1e-7 is far
 * below it; a real descent direction of the solver's tolerance is too). */
#define PROBE_TOL 1e-6

/* ---- figures ------------------------------------------------------------ */

static int compare_size(const void *a, const void *b)
{
    size_t x = *(const size_t *)a, y = *(const size_t *)b;
    return x < y ? -1 : x > y;
}

typedef struct tally {
    size_t calls, reached, stalled, limited, nonstationary;
    size_t *steps; /* per reached goal */
    double worst_probe;
} tally;

static void tally_stop(tally *t, const problem *p, const double *goal,
                       const scm_tug_report *rep, double reach_tol)
{
    t->calls++;
    if (rep->stop == SCM_TUG_ITERATION_LIMIT) {
        t->limited++;
        print_message("  iteration limit at call %zu: residual %.3g -> %.3g, %zu steps, %zu "
                      "zones, %zu face moves, stationarity %.2g\n", t->calls - 1,
                      rep->residual_before, rep->residual_after, rep->steps,
                      rep->zones_entered, rep->face_moves, rep->stationarity);
    }
    if (rep->residual_after <= reach_tol) {
        t->steps[t->reached++] = rep->steps;
        return;
    }
    if (rep->stop == SCM_TUG_STALLED)
        t->stalled++;
    {
        double probe = steepest_probe(p, goal, NULL);
        t->worst_probe = probe > t->worst_probe ? probe : t->worst_probe;
        if (probe > PROBE_TOL)
            t->nonstationary++;
    }
}

static void print_tally(const char *what, tally *t)
{
    size_t median = 0;
    if (t->reached > 0) {
        qsort(t->steps, t->reached, sizeof(size_t), compare_size);
        median = t->steps[t->reached / 2];
    }
    print_message("%s: %zu calls, %.1f%% reached, median %zu steps per reached goal "
                  "(90th percentile %zu), %zu stalled at local optima, %zu at the "
                  "iteration limit, %zu not stationary (steepest probe %.2g)\n",
                  what, t->calls, 100.0 * (double)t->reached / (double)t->calls, median,
                  t->reached ? t->steps[t->reached * 9 / 10] : 0, t->stalled, t->limited,
                  t->nonstationary, t->worst_probe);
}

static scm_tug_report tug_to(problem *p, const double *goal, const scm_tug_options *opts)
{
    scm_tug_report rep = scm_tug_report_init();
    scm_error err;
    if (scm_tugger_tug_params(p->t, p->s, p->m, rows_xy, 2, goal, NULL, opts, &rep,
                              &err) != SCM_OK)
        fail_msg("tug: %s", err.message);
    if (scm_state_check(p->s, &err) != SCM_OK)
        fail_msg("state invalid after a tug: %s", err.message);
    assert_true(rep.residual_after <= rep.residual_before * (1 + 1e-12) + 1e-300);
    return rep;
}

/* 10^4 random problems of 1-4 factors, goal = the image of a random valid
 * state, start = another, one call at default options. */
static void random_reachable_goals(void **unused)
{
    test_rng rng = {11};
    tally t;
    size_t n = 10000, i;
    (void)unused;
    memset(&t, 0, sizeof t);
    t.steps = calloc(n, sizeof(size_t));
    t.worst_probe = -HUGE_VAL;
    for (i = 0; i < n; i++) {
        problem p;
        double goal[2];
        scm_tug_report rep;
        random_problem(&p, &rng, 4);
        random_state(&rng, p.s);
        expect_ok(scm_model_eval_subset(p.m, p.s, rows_xy, 2, goal, NULL));
        random_state(&rng, p.s);
        rep = tug_to(&p, goal, NULL);
        tally_stop(&t, &p, goal, &rep, 1e-9 * p.scale);
        problem_close(&p);
    }
    print_tally("reachable goals", &t);
    assert_int_equal(t.limited, 0);
    assert_int_equal(t.nonstationary, 0);
    free(t.steps);
}

/* The same with goals anywhere around the picture, most of them out of
 * reach: every stop is a local optimum. */
static void random_unreachable_goals(void **unused)
{
    test_rng rng = {12};
    tally t;
    size_t n = 4000, i;
    (void)unused;
    memset(&t, 0, sizeof t);
    t.steps = calloc(n, sizeof(size_t));
    t.worst_probe = -HUGE_VAL;
    for (i = 0; i < n; i++) {
        problem p;
        double goal[2];
        scm_tug_report rep;
        random_problem(&p, &rng, 4);
        random_state(&rng, p.s);
        goal[0] = rng_uniform(&rng) * 8 - 4;
        goal[1] = rng_uniform(&rng) * 8 - 4;
        rep = tug_to(&p, goal, NULL);
        tally_stop(&t, &p, goal, &rep, 1e-9 * p.scale);
        problem_close(&p);
    }
    print_tally("goals anywhere", &t);
    assert_int_equal(t.limited, 0);
    assert_int_equal(t.nonstationary, 0);
    free(t.steps);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(random_reachable_goals),
        cmocka_unit_test(random_unreachable_goals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
