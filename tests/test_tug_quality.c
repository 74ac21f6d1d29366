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
            ok = !is_subset(cand, m, members + start[s], sizes[s]) &&
                 !is_subset(members + start[s], sizes[s], cand, m);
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

/* The same owners and bit-identical weights. */
static int states_equal(const scm_state *a, const scm_state *b)
{
    size_t f, n = scm_space_factor_count(scm_state_space(a)), na, nb;
    for (f = 0; f < n; f++) {
        const double *wa = scm_state_simplex_weights(a, f, &na);
        const double *wb = scm_state_simplex_weights(b, f, &nb);
        if (scm_state_factor_simplex(a, f) != scm_state_factor_simplex(b, f) || na != nb ||
            memcmp(wa, wb, na * sizeof(double)) != 0)
            return 0;
    }
    return 1;
}

/* n random problems of 1-4 factors, one call each at default options from a
 * random state: the goal is the image of another random valid state
 * (reachable) or a random point around the picture (mostly out of reach). */
static void random_goals(uint64_t seed, size_t n, int reachable, const char *what)
{
    test_rng rng = {seed};
    tally t;
    size_t i, restarted = 0;
    scm_tug_options no_restarts = scm_tug_default_options();
    no_restarts.max_restarts = 0;
    memset(&t, 0, sizeof t);
    t.steps = calloc(n, sizeof(size_t));
    t.worst_probe = -HUGE_VAL;
    for (i = 0; i < n; i++) {
        problem p;
        double goal[2];
        scm_tug_report rep;
        scm_state *start = NULL;
        random_problem(&p, &rng, 4);
        random_state(&rng, p.s);
        if (reachable) {
            expect_ok(scm_model_eval_subset(p.m, p.s, rows_xy, 2, goal, NULL));
            random_state(&rng, p.s);
        } else {
            goal[0] = rng_uniform(&rng) * 8 - 4;
            goal[1] = rng_uniform(&rng) * 8 - 4;
        }
        expect_ok(scm_state_clone(p.s, &start, NULL));
        rep = tug_to(&p, goal, NULL);
        tally_stop(&t, &p, goal, &rep, 1e-9 * p.scale);
        restarted += rep.restarts > 0 && rep.stop == SCM_TUG_CONVERGED;
        {
            /* Without restarts: the first stop. A restart is kept only
             * where it reaches the goal; otherwise the state is that stop. */
            scm_state *with = NULL;
            scm_tug_report first;
            expect_ok(scm_state_clone(p.s, &with, NULL));
            expect_ok(scm_state_copy(p.s, start, NULL));
            first = tug_to(&p, goal, &no_restarts);
            assert_int_equal(first.restarts, 0);
            assert_true(rep.restarts <= scm_tug_default_options().max_restarts);
            if (rep.restarts == 0 || rep.stop != SCM_TUG_CONVERGED) {
                assert_true(states_equal(p.s, with));
                assert_true(first.residual_after == rep.residual_after);
                assert_true(first.stop == rep.stop);
            } else {
                assert_int_equal(first.stop, SCM_TUG_STALLED);
            }
            scm_state_destroy(with);
        }
        scm_state_destroy(start);
        problem_close(&p);
    }
    print_tally(what, &t);
    print_message("  of those reached, %zu by a restart\n", restarted);
    assert_int_equal(t.limited, 0);
    assert_int_equal(t.nonstationary, 0);
    free(t.steps);
}

static void random_reachable_goals(void **unused)
{
    (void)unused;
    random_goals(11, 10000, 1, "reachable goals");
}

/* Every stop is a local optimum also where the goal is out of reach. */
static void random_unreachable_goals(void **unused)
{
    (void)unused;
    random_goals(12, 4000, 0, "goals anywhere");
}

/* ---- shapes from the issue --------------------------------------------- */

/* The paper's S1 x S2 with random vertex images: a goal that is the image
 * of a state with the same S2 weights and other S1 weights is reached in
 * one call, in a handful of steps. */
static void s1xs2_reachable_goals(void **unused)
{
    test_rng rng = {21};
    size_t i, limited = 0, reached = 0, steps[1000];
    (void)unused;
    for (i = 0; i < 1000; i++) {
        scm_complex *fs[2] = {make_s1(), make_s2()};
        double configs[24], goal[2], w2[3];
        problem p;
        scm_tug_report rep;
        size_t j, simplex2;
        for (j = 0; j < 24; j++)
            configs[j] = rng_uniform(&rng) * 4 - 2;
        problem_open(&p, 2, fs, configs);
        random_state(&rng, p.s);
        expect_ok(scm_model_eval_subset(p.m, p.s, rows_xy, 2, goal, NULL));
        simplex2 = scm_state_factor_simplex(p.s, 1);
        {
            const double *w = scm_state_simplex_weights(p.s, 1, &j);
            memcpy(w2, w, j * sizeof(double));
        }
        random_state(&rng, p.s); /* other S1 weights ... */
        expect_ok(scm_state_set_factor(p.s, 1, simplex2, w2, j, NULL)); /* ... same S2 */
        rep = tug_to(&p, goal, NULL);
        limited += rep.stop == SCM_TUG_ITERATION_LIMIT;
        if (rep.residual_after <= 1e-9 * p.scale)
            steps[reached++] = rep.steps;
        else
            assert_true(steepest_probe(&p, goal, NULL) <= PROBE_TOL);
        problem_close(&p);
    }
    qsort(steps, reached, sizeof(size_t), compare_size);
    print_message("S1 x S2, same S2 weights: %zu of 1000 reached, median %zu steps, max %zu\n",
                  reached, steps[reached / 2], steps[reached - 1]);
    assert_int_equal(limited, 0);
    assert_true(steps[reached / 2] <= 10);
}

/* One drag: n mouse events along the image of the straight path from
 * state a to state b (weights blended factor by factor, both in one zone
 * or along a chain's vertices); one call per event from where the last
 * left off. Returns the events where the point did not follow. */
static size_t drag(problem *p, const scm_state *from, const double *path_goals, size_t n)
{
    size_t k, stuck = 0;
    expect_ok(scm_state_copy(p->s, from, NULL));
    for (k = 0; k < n; k++) {
        scm_tug_report rep = tug_to(p, path_goals + 2 * k, NULL);
        if (rep.residual_after > 1e-9 * p->scale) {
            /* Where the point cannot follow, it is held at a local optimum. */
            assert_int_equal(rep.stop, SCM_TUG_STALLED);
            assert_true(steepest_probe(p, path_goals + 2 * k, NULL) <= PROBE_TOL);
            stuck++;
        }
    }
    return stuck;
}

static void drags_inside_one_zone(void **unused)
{
    test_rng rng = {31};
    size_t round, stuck = 0, events = 0, stuck_drags = 0;
    (void)unused;
    for (round = 0; round < 1000; round++) {
        scm_complex *fs[2] = {make_s1(), make_s2()};
        double configs[24], goals[2 * 200], wa[2][3], wb[2][3];
        size_t n = 40 + rng_below(&rng, 161), j, k, f, owner[2], size[2];
        scm_state *a = NULL, *probe = NULL;
        problem p;
        for (j = 0; j < 24; j++)
            configs[j] = rng_uniform(&rng) * 4 - 2;
        problem_open(&p, 2, fs, configs);
        random_state(&rng, p.s);
        expect_ok(scm_state_clone(p.s, &a, NULL));
        expect_ok(scm_state_clone(p.s, &probe, NULL));
        for (f = 0; f < 2; f++) { /* b: random weights in a's simplices */
            double sum = 0;
            owner[f] = scm_state_factor_simplex(a, f);
            const double *w = scm_state_simplex_weights(a, f, &size[f]);
            memcpy(wa[f], w, size[f] * sizeof(double));
            for (j = 0; j < size[f]; j++)
                sum += wb[f][j] = 0.05 + rng_uniform(&rng);
            for (j = 0; j < size[f]; j++)
                wb[f][j] /= sum;
        }
        for (k = 0; k < n; k++) {
            double t = (double)(k + 1) / (double)n;
            for (f = 0; f < 2; f++) {
                double w[3];
                for (j = 0; j < size[f]; j++)
                    w[j] = (1 - t) * wa[f][j] + t * wb[f][j];
                expect_ok(scm_state_set_factor(probe, f, owner[f], w, size[f], NULL));
            }
            expect_ok(scm_model_eval_subset(p.m, probe, rows_xy, 2, goals + 2 * k, NULL));
        }
        j = drag(&p, a, goals, n);
        stuck += j;
        stuck_drags += j > 0;
        events += n;
        scm_state_destroy(a);
        scm_state_destroy(probe);
        problem_close(&p);
    }
    print_message("drags inside a zone of S1 x S2: %zu drags, %zu events, %zu where the "
                  "point did not follow (in %zu drags)\n", round, events, stuck, stuck_drags);
    /* The walk follows the image, not the path's preimage: where its sheet
     * ends at a fold or a boundary, a restart finds the other preimage. */
    assert_int_equal(stuck, 0);
}

/* c0 - c1 - ... - c(n-1) with the given images. */
static void open_chain(problem *p, size_t n, const double *images)
{
    size_t *sizes = malloc(n * sizeof(size_t)), *members = malloc(2 * n * sizeof(size_t)), i;
    char (*buf)[12] = malloc(n * sizeof *buf);
    const char **names = malloc(n * sizeof(char *));
    scm_complex *c = NULL;
    for (i = 0; i < n; i++) {
        snprintf(buf[i], sizeof buf[i], "c%zu", i);
        names[i] = buf[i];
    }
    for (i = 0; i + 1 < n; i++) {
        sizes[i] = 2;
        members[2 * i] = i;
        members[2 * i + 1] = i + 1;
    }
    expect_ok(scm_complex_create(NULL, n, names, n - 1, sizes, members, &c, NULL));
    problem_open(p, 1, &c, images);
    free(sizes);
    free(members);
    free(buf);
    free(names);
}

/* Along a chain of 20 and around a ring of 12 whose images lie on convex
 * arcs with random jitter: the goal follows the image of the walk through
 * the vertices, 2 to 10 events per edge; the point follows at every event
 * (at a sharp turn of a polyline image, a goal past the corner can be
 * nearer to the edge being left: a local optimum, not tested here). */
static void drags_across_zones(void **unused)
{
    test_rng rng = {41};
    size_t round, stuck = 0, events = 0;
    (void)unused;
    for (round = 0; round < 100; round++) {
        int ring = round % 2;
        size_t n = ring ? 12 : 20, n_edges = ring ? 24 : 19; /* rings: two laps */
        size_t per = 2 + rng_below(&rng, 9), k = 0, e, j;
        double images[2 * 20], goals[2 * 240], radius = 0.5 + rng_uniform(&rng);
        scm_state *start = NULL;
        problem p;
        for (j = 0; j < n; j++) {
            double a = (ring ? 2.0 : 1.0) * 3.14159265358979 * ((double)j + 0.3 *
                       rng_uniform(&rng)) / (double)n;
            images[2 * j] = radius * cos(a);
            images[2 * j + 1] = radius * sin(a);
        }
        if (ring) {
            scm_complex *c = make_complex("r0 r1 r2 r3 r4 r5 r6 r7 r8 r9 r10 r11",
                                          "r0 r1|r1 r2|r2 r3|r3 r4|r4 r5|r5 r6|r6 r7|r7 r8|"
                                          "r8 r9|r9 r10|r10 r11|r11 r0");
            problem_open(&p, 1, &c, images);
        } else {
            open_chain(&p, n, images);
        }
        expect_ok(scm_state_clone(p.s, &start, NULL)); /* at the first vertex */
        for (e = 0; e < n_edges && k + per <= 240; e++) {
            size_t q, from = e % n, to = (e + 1) % n;
            for (q = 1; q <= per; q++, k++) {
                double t = (double)q / (double)per;
                goals[2 * k] = (1 - t) * images[2 * from] + t * images[2 * to];
                goals[2 * k + 1] = (1 - t) * images[2 * from + 1] + t * images[2 * to + 1];
            }
        }
        stuck += drag(&p, start, goals, k);
        events += k;
        scm_state_destroy(start);
        problem_close(&p);
    }
    print_message("drags along chains and around rings: %zu events, %zu where the point did "
                  "not follow\n", events, stuck);
    assert_int_equal(stuck, 0);
}

/* A chain of n edges whose image is monotone: one call at default options
 * reaches the far end. */
static void long_chain(size_t n, int straight)
{
    double *images = malloc(2 * (n + 1) * sizeof(double)), goal[2];
    problem p;
    scm_tug_report rep;
    size_t i;
    for (i = 0; i <= n; i++) {
        double x = (double)i / (double)n;
        images[2 * i] = x;
        images[2 * i + 1] = straight ? 0.5 * x : x * x;
    }
    open_chain(&p, n + 1, images);
    goal[0] = images[2 * n];
    goal[1] = images[2 * n + 1];
    rep = tug_to(&p, goal, NULL);
    print_message("chain of %zu edges (%s image): stop %d, residual %.3g, %zu steps, %zu "
                  "zones entered\n", n, straight ? "straight" : "curved", (int)rep.stop,
                  rep.residual_after, rep.steps, rep.zones_entered);
    assert_int_equal(rep.stop, SCM_TUG_CONVERGED);
    assert_true(rep.zones_entered >= n - 1);
    problem_close(&p);
    free(images);
}

static void long_chains_in_one_call(void **unused)
{
    (void)unused;
    long_chain(120, 1);
    long_chain(10000, 0);
}

/* Hold poses: repeated drawings (an edge whose ends are drawn alike, a
 * triangle drawn as a point) between the start and the goal are crossed. */
static void hold_poses_are_not_walls(void **unused)
{
    /* a-b-c-d-e-f: a = b and c = d = e repeat; the goal is f's image. */
    static const double images[] = {0, 0, 0, 0, 1, 0, 1, 0, 1, 0, 2, 1};
    scm_complex *c;
    problem p;
    scm_tug_report rep;
    double goal[2] = {2, 1};
    (void)unused;
    open_chain(&p, 6, images);
    rep = tug_to(&p, goal, NULL);
    assert_int_equal(rep.stop, SCM_TUG_CONVERGED);
    assert_int_equal(scm_state_factor_simplex(p.s, 0), 4);
    problem_close(&p);
    /* A triangle {a, b, c} all drawn at the origin, an edge {c, d} beyond. */
    c = make_complex("a b c d", "a b c|c d");
    {
        static const double tri[] = {0, 0, 0, 0, 0, 0, 3, 1};
        problem_open(&p, 1, &c, tri);
    }
    goal[0] = 3;
    goal[1] = 1;
    rep = tug_to(&p, goal, NULL); /* from a */
    assert_int_equal(rep.stop, SCM_TUG_CONVERGED);
    problem_close(&p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(random_reachable_goals),
        cmocka_unit_test(random_unreachable_goals),
        cmocka_unit_test(s1xs2_reachable_goals),
        cmocka_unit_test(drags_inside_one_zone),
        cmocka_unit_test(drags_across_zones),
        cmocka_unit_test(long_chains_in_one_call),
        cmocka_unit_test(hold_poses_are_not_walls),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
