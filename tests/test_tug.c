/* test_tug.c: tugging (appendix A.1): exact reach, nearest points, zone
 * transitions on chains, rings and branching complexes, several factors,
 * locking, singular maps, invariants, errors. */
#include "support.h"

#include <math.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const char *const xyz[] = {"x", "y", "z"};
static const size_t xy_params[] = {0, 1, 2}; /* the first m of x, y, z */

/* ---- building blocks --------------------------------------------------- */

static scm_complex *numbered(const char *prefix, size_t n_symbols, size_t n_simplices,
                             const size_t *sizes, const size_t *members)
{
    char names[64][8];
    const char *ptrs[64];
    scm_complex *c = NULL;
    scm_error err;
    size_t i;
    for (i = 0; i < n_symbols; i++) {
        snprintf(names[i], sizeof names[i], "%s%zu", prefix, i);
        ptrs[i] = names[i];
    }
    if (scm_complex_create(NULL, n_symbols, ptrs, n_simplices, sizes, members, &c, &err))
        fail_msg("%s", err.message);
    return c;
}

/* c0 - c1 - ... - c(n-1) */
static scm_complex *chain(size_t n)
{
    size_t sizes[64], members[128], i;
    for (i = 0; i + 1 < n; i++) {
        sizes[i] = 2;
        members[2 * i] = i;
        members[2 * i + 1] = i + 1;
    }
    return numbered("c", n, n - 1, sizes, members);
}

/* r0 - r1 - ... - r(n-1) - r0 */
static scm_complex *ring(size_t n)
{
    size_t sizes[64], members[128], i;
    for (i = 0; i < n; i++) {
        sizes[i] = 2;
        members[2 * i] = i;
        members[2 * i + 1] = (i + 1) % n;
    }
    return numbered("r", n, n, sizes, members);
}

/* Symbol 0 is the hub; triangles {0, i, i+1} around it, closed. */
static scm_complex *fan(size_t n)
{
    size_t sizes[64], members[192], i;
    for (i = 0; i < n; i++) {
        sizes[i] = 3;
        members[3 * i] = 0;
        members[3 * i + 1] = 1 + i;
        members[3 * i + 2] = 1 + (i + 1) % n;
    }
    return numbered("f", n + 1, n, sizes, members);
}

static scm_space *space1(scm_complex *c) { return make_space(1, &c); }

/* A P-parameter model with the given vertex-major configurations. */
static scm_model *model_of(scm_space *sp, size_t P, const double *configs)
{
    scm_model *m = NULL;
    expect_ok(scm_model_create(NULL, sp, P, xyz, &m, NULL));
    expect_ok(scm_model_set_vertices(m, configs, scm_space_vertex_count(sp) * P, NULL));
    return m;
}

typedef struct fixture {
    scm_space *sp;
    scm_model *m;
    scm_state *s;
    scm_tugger *t;
} fixture;

static void fixture_open(fixture *f, scm_space *sp, size_t P, const double *configs)
{
    f->sp = sp;
    f->m = model_of(sp, P, configs);
    expect_ok(scm_state_create(NULL, sp, &f->s, NULL));
    expect_ok(scm_tugger_create(NULL, sp, 4, &f->t, NULL));
}

static void fixture_close(fixture *f)
{
    scm_tugger_destroy(f->t);
    scm_state_destroy(f->s);
    scm_model_destroy(f->m);
    scm_space_destroy(f->sp);
}

static scm_tug_report tug(fixture *f, size_t m, const double *goal,
                          const scm_tug_options *opts)
{
    scm_tug_report rep = scm_tug_report_init();
    scm_error err;
    if (scm_tugger_tug_params(f->t, f->s, f->m, xy_params, m, goal, NULL, opts, &rep,
                              &err) != SCM_OK)
        fail_msg("tug: %s", err.message);
    if (scm_state_check(f->s, &err) != SCM_OK)
        fail_msg("state invalid after tug: %s", err.message);
    return rep;
}

static double distance_to(const fixture *f, size_t m, const double *goal)
{
    double x[3], sum = 0;
    size_t i;
    expect_ok(scm_model_eval_subset(f->m, f->s, xy_params, m, x, NULL));
    for (i = 0; i < m; i++)
        sum += (x[i] - goal[i]) * (x[i] - goal[i]);
    return sqrt(sum);
}

/* The nearest image point of a one-factor model over a barycentric grid of
 * resolution n on every simplex (of size 2 or 3). */
static double brute_nearest(const fixture *f, size_t m, const double *goal, int n)
{
    const scm_complex *c = scm_space_factor(f->sp, 0);
    scm_state *probe = NULL;
    double best = HUGE_VAL;
    size_t s;
    expect_ok(scm_state_create(NULL, f->sp, &probe, NULL));
    for (s = 0; s < scm_complex_simplex_count(c); s++) {
        size_t size = scm_complex_simplex_size(c, s);
        int i, j;
        for (i = 0; i <= n; i++)
            for (j = 0; j <= (size == 3 ? n - i : 0); j++) {
                double w[3], x[3], d = 0;
                size_t r;
                if (size == 2) {
                    w[0] = (double)i / n;
                    w[1] = 1 - w[0];
                } else {
                    w[0] = (double)i / n;
                    w[1] = (double)j / n;
                    w[2] = (double)(n - i - j) / n;
                }
                expect_ok(scm_state_set_factor(probe, 0, s, w, size, NULL));
                expect_ok(scm_model_eval_subset(f->m, probe, xy_params, m, x, NULL));
                for (r = 0; r < m; r++)
                    d += (x[r] - goal[r]) * (x[r] - goal[r]);
                if (sqrt(d) < best)
                    best = sqrt(d);
            }
    }
    scm_state_destroy(probe);
    return best;
}

/* No admissible direction reduces |goal - x|: for every factor, every
 * simplex that holds the factor's support (the owner and its siblings) and
 * every move of weight from a support symbol a to a symbol b of it, the
 * directional derivative of |r|^2 / 2 is >= -tol. */
static void assert_stationary(const fixture *f, size_t m, const double *goal, double tol)
{
    size_t k = scm_space_factor_count(f->sp), fct, r;
    double x[3], res[3];
    expect_ok(scm_model_eval_subset(f->m, f->s, xy_params, m, x, NULL));
    for (r = 0; r < m; r++)
        res[r] = goal[r] - x[r];
    for (fct = 0; fct < k; fct++) {
        const scm_complex *c = scm_space_factor(f->sp, fct);
        size_t owner = scm_state_factor_simplex(f->s, fct), size, support[8], ns = 0, j;
        size_t sibs[16], n_sibs, sb;
        const size_t *syms = scm_complex_simplex_symbols(c, owner, &size);
        const double *w = scm_state_simplex_weights(f->s, fct, &size);
        for (j = 0; j < size; j++)
            if (w[j] > 0)
                support[ns++] = syms[j];
        expect_ok(scm_complex_simplices_containing(c, support, ns, sibs, 16, &n_sibs, NULL));
        for (sb = 0; sb < n_sibs; sb++) {
            scm_state *sib = NULL;
            double wt[8], jac[3 * 64];
            size_t tsize, col0 = 0, a, b, g, W;
            const size_t *tsyms = scm_complex_simplex_symbols(c, sibs[sb], &tsize);
            for (a = 0; a < tsize; a++) {
                wt[a] = 0;
                for (j = 0; j < size; j++)
                    if (syms[j] == tsyms[a])
                        wt[a] = w[j];
            }
            expect_ok(scm_state_clone(f->s, &sib, NULL));
            expect_ok(scm_state_set_factor(sib, fct, sibs[sb], wt, tsize, NULL));
            W = scm_state_zone_weight_count(sib);
            expect_ok(scm_model_jacobian(f->m, sib, xy_params, m, jac, m * W, NULL));
            for (g = 0; g < fct; g++) {
                size_t gs;
                scm_state_simplex_weights(sib, g, &gs);
                col0 += gs;
            }
            for (a = 0; a < tsize; a++) {
                if (wt[a] <= 0)
                    continue;
                for (b = 0; b < tsize; b++) {
                    double deriv = 0;
                    if (b == a)
                        continue;
                    for (r = 0; r < m; r++)
                        deriv -= (jac[r * W + col0 + b] - jac[r * W + col0 + a]) * res[r];
                    if (deriv < -tol)
                        fail_msg("factor %zu, simplex %zu (owner %zu, %zu siblings, %zu "
                                 "in support): moving weight from symbol %zu to %zu "
                                 "reduces the residual (derivative %g)", fct, sibs[sb],
                                 owner, n_sibs, ns, tsyms[a], tsyms[b], deriv);
                }
            }
            scm_state_destroy(sib);
        }
    }
}

/* ---- one simplex ------------------------------------------------------- */

static void one_simplex_reachable_exactly(void **unused)
{
    test_rng rng = {11};
    int round;
    (void)unused;
    for (round = 0; round < 200; round++) {
        /* A triangle in 2D or a tetrahedron in 3D, random vertices. */
        int tet = round % 2;
        size_t n = tet ? 4 : 3, P = tet ? 3 : 2, i, sz = n, mem[4] = {0, 1, 2, 3};
        double configs[12], w[4], sum = 0, goal[3];
        fixture f;
        scm_tug_report rep;
        scm_state *target = NULL;
        for (i = 0; i < n * P; i++)
            configs[i] = rng_uniform(&rng) * 10 - 5;
        fixture_open(&f, space1(numbered("v", n, 1, &sz, mem)), P, configs);
        for (i = 0; i < n; i++) {
            w[i] = 0.05 + rng_uniform(&rng);
            sum += w[i];
        }
        for (i = 0; i < n; i++)
            w[i] /= sum;
        expect_ok(scm_state_create(NULL, f.sp, &target, NULL));
        expect_ok(scm_state_set_factor(target, 0, 0, w, n, NULL));
        expect_ok(scm_model_eval_subset(f.m, target, xy_params, P, goal, NULL));
        rep = tug(&f, P, goal, NULL);
        assert_int_equal(rep.stop, SCM_TUG_CONVERGED);
        assert_true(rep.residual_after < 1e-9);
        assert_true(distance_to(&f, P, goal) < 1e-9);
        assert_true(rep.residual_before > rep.residual_after);
        scm_state_destroy(target);
        fixture_close(&f);
    }
}

static void one_simplex_unreachable_gives_nearest(void **unused)
{
    test_rng rng = {12};
    int round;
    (void)unused;
    for (round = 0; round < 40; round++) {
        /* 3 parameters on a triangle: the image is a flat triangle in 3D and
         * most goals are off it; the problem is convex. */
        size_t sz = 3, mem[3] = {0, 1, 2}, i;
        size_t P = round % 2 ? 3 : 2;
        double configs[9], goal[3];
        fixture f;
        scm_tug_report rep;
        double brute;
        for (i = 0; i < 3 * P; i++)
            configs[i] = rng_uniform(&rng) * 4 - 2;
        fixture_open(&f, space1(numbered("v", 3, 1, &sz, mem)), P, configs);
        for (i = 0; i < P; i++)
            goal[i] = rng_uniform(&rng) * 12 - 6;
        expect_ok(scm_state_set_vertex_index(f.s, rng_below(&rng, 3), NULL));
        rep = tug(&f, P, goal, NULL);
        brute = brute_nearest(&f, P, goal, 300);
        /* Never worse than the sampling, and no better than it by more than
         * the sampling's spacing allows. */
        assert_true(rep.residual_after <= brute + 1e-9);
        assert_true(rep.residual_after >= brute - 0.1);
        assert_stationary(&f, P, goal, 1e-7);
        assert_true(rep.stop != SCM_TUG_ITERATION_LIMIT);
        fixture_close(&f);
    }
}

/* ---- one factor, many zones -------------------------------------------- */

static void chain_reached_in_one_call_and_by_dragging(void **unused)
{
    /* A chain of 8 on a parabola: the distance to a point on its last edge
     * falls all along it, so one call walks all seven zones. */
    double configs[16], goal[2];
    size_t i;
    fixture f;
    scm_tug_report rep;
    (void)unused;
    for (i = 0; i < 8; i++) {
        configs[2 * i] = (double)i;
        configs[2 * i + 1] = 0.1 * (double)(i * i);
    }
    fixture_open(&f, space1(chain(8)), 2, configs);
    goal[0] = 0.3 * configs[12] + 0.7 * configs[14]; /* on edge c6-c7 */
    goal[1] = 0.3 * configs[13] + 0.7 * configs[15];
    rep = tug(&f, 2, goal, NULL);
    assert_int_equal(rep.stop, SCM_TUG_CONVERGED);
    assert_true(rep.residual_after < 1e-9);
    assert_int_equal(scm_state_factor_simplex(f.s, 0), 6);
    assert_int_equal(rep.zones_entered, 6);
    assert_true(rep.steps >= 7);
    fixture_close(&f);

    /* A zigzag chain has local minima of the distance (a point on edge
     * c6-c7 is nearer the middle of c5-c6 than c6 is), so one call from c0
     * stops early; a mouse dragged along the drawing, 10 moves an edge,
     * gets there. */
    for (i = 0; i < 8; i++) {
        configs[2 * i] = (double)i;
        configs[2 * i + 1] = (i % 2) ? 1.0 : 0.0;
    }
    fixture_open(&f, space1(chain(8)), 2, configs);
    goal[0] = 6.25;
    goal[1] = 0.75;
    rep = tug(&f, 2, goal, NULL);
    assert_int_equal(rep.stop, SCM_TUG_STALLED);
    assert_true(rep.residual_after > 0.5);
    assert_stationary(&f, 2, goal, 1e-9);
    expect_ok(scm_state_set_vertex_index(f.s, 0, NULL));
    for (i = 1; i <= 63; i++) {
        double t = 6.3 * (double)i / 63.0;
        size_t edge = (size_t)floor(t);
        double frac = t - (double)edge;
        goal[0] = t;
        goal[1] = (edge % 2 ? 1.0 - frac : frac);
        rep = tug(&f, 2, goal, NULL);
        if (rep.residual_after >= 1e-9)
            fail_msg("drag step %zu: residual %g", i, rep.residual_after);
    }
    assert_int_equal(scm_state_factor_simplex(f.s, 0), 6);
    fixture_close(&f);
}

static void ring_of_eight(void **unused)
{
    /* The trapeze guy's rotation factor: 8 symbols on a circle. */
    double configs[16], goal[2];
    size_t i, lap;
    fixture f;
    scm_tug_report rep;
    (void)unused;
    for (i = 0; i < 8; i++) {
        configs[2 * i] = cos(2 * M_PI * (double)i / 8);
        configs[2 * i + 1] = sin(2 * M_PI * (double)i / 8);
    }
    fixture_open(&f, space1(ring(8)), 2, configs);
    /* Opposite vertex in one call: the distance falls monotonically along
     * either way round, and a way is chosen deterministically. */
    goal[0] = configs[8];
    goal[1] = configs[9];
    rep = tug(&f, 2, goal, NULL);
    assert_int_equal(rep.stop, SCM_TUG_CONVERGED);
    assert_true(rep.residual_after < 1e-9);
    assert_int_equal(rep.zones_entered, 3);
    assert_int_equal(scm_state_factor_simplex(f.s, 0), 3); /* went by r1, r2, r3 */

    /* Two full laps as a dragged mouse, 20 moves per edge, on the octagon. */
    for (lap = 0; lap < 2 * 8 * 20; lap++) {
        double t = 4.0 + (double)(lap + 1) / 20.0;
        size_t e = (size_t)floor(t) % 8, e1 = (e + 1) % 8;
        double frac = t - floor(t);
        goal[0] = (1 - frac) * configs[2 * e] + frac * configs[2 * e1];
        goal[1] = (1 - frac) * configs[2 * e + 1] + frac * configs[2 * e1 + 1];
        rep = tug(&f, 2, goal, NULL);
        if (rep.residual_after >= 1e-9)
            fail_msg("drag step %zu: residual %g", lap, rep.residual_after);
    }
    fixture_close(&f);
}

static void branching_complexes(void **unused)
{
    /* A "Y": hub c0 with three arms of two edges each, 120 degrees apart. */
    static const size_t sizes[] = {2, 2, 2, 2, 2, 2};
    static const size_t members[] = {0, 1, 1, 2, 0, 3, 3, 4, 0, 5, 5, 6};
    double configs[14], goal[2];
    size_t arm, i;
    fixture f;
    scm_tug_report rep;
    (void)unused;
    configs[0] = configs[1] = 0;
    for (arm = 0; arm < 3; arm++)
        for (i = 1; i <= 2; i++) {
            double a = 2 * M_PI * (double)arm / 3 + M_PI / 2;
            configs[2 * (1 + 2 * arm + i - 1)] = (double)i * cos(a);
            configs[2 * (1 + 2 * arm + i - 1) + 1] = (double)i * sin(a);
        }
    fixture_open(&f, space1(numbered("y", 7, 6, sizes, members)), 2, configs);
    /* From the tip of arm 0 to the middle of arm 1's outer edge. */
    expect_ok(scm_state_set_vertex_index(f.s, 2, NULL));
    goal[0] = 0.5 * (configs[6] + configs[8]);
    goal[1] = 0.5 * (configs[7] + configs[9]);
    rep = tug(&f, 2, goal, NULL);
    assert_int_equal(rep.stop, SCM_TUG_CONVERGED);
    assert_true(rep.residual_after < 1e-9);
    assert_int_equal(scm_state_factor_simplex(f.s, 0), 3); /* {y3, y4} */
    assert_int_equal(rep.zones_entered, 3);

    /* A tie: from the tip of arm 0 to a goal straight behind the hub, as
     * near arm 1 as arm 2. Both neighbours of the hub improve equally; the
     * rule takes the lowest zone index, arm 1's inner edge {y0, y3}. */
    expect_ok(scm_state_set_vertex_index(f.s, 2, NULL));
    goal[0] = -0.5 * configs[2];
    goal[1] = -0.5 * configs[3];
    rep = tug(&f, 2, goal, NULL);
    assert_int_equal(rep.stop, SCM_TUG_STALLED);
    assert_int_equal(scm_state_factor_simplex(f.s, 0), 2);
    assert_stationary(&f, 2, goal, 1e-9);
    fixture_close(&f);

    {
        /* A "book": three triangles sharing the spine {p, q}; from the page
         * of x to a point inside the page of z, across the spine. */
        static const size_t bsizes[] = {3, 3, 3};
        static const size_t bmembers[] = {0, 1, 2, 0, 1, 3, 0, 1, 4};
        const double bconfigs[] = {0, -1, 0, 1, 2, 0, -1, 1.5, -1, -1.5};
        fixture b;
        fixture_open(&b, space1(numbered("b", 5, 3, bsizes, bmembers)), 2, bconfigs);
        expect_ok(scm_state_set_vertex_index(b.s, 2, NULL)); /* at x = (2, 0) */
        goal[0] = -0.6;
        goal[1] = -0.8;
        rep = tug(&b, 2, goal, NULL);
        assert_int_equal(rep.stop, SCM_TUG_CONVERGED);
        assert_true(rep.residual_after < 1e-9);
        assert_int_equal(scm_state_factor_simplex(b.s, 0), 2);
        fixture_close(&b);
    }
}

static void convex_fan_unreachable_gives_nearest(void **unused)
{
    /* Six triangles around a hub: the image is a convex hexagon. Goals
     * outside it end on its boundary at the nearest point. */
    double configs[14], goal[2];
    test_rng rng = {5};
    size_t i, round;
    fixture f;
    (void)unused;
    configs[0] = 0.2;
    configs[1] = -0.1;
    for (i = 0; i < 6; i++) {
        configs[2 + 2 * i] = 2 * cos(M_PI * (double)i / 3);
        configs[3 + 2 * i] = 1.5 * sin(M_PI * (double)i / 3);
    }
    fixture_open(&f, space1(fan(6)), 2, configs);
    for (round = 0; round < 30; round++) {
        scm_tug_report rep;
        double a = rng_uniform(&rng) * 2 * M_PI, radius = 2.5 + 3 * rng_uniform(&rng);
        double brute;
        goal[0] = radius * cos(a);
        goal[1] = radius * sin(a);
        random_state(&rng, f.s);
        rep = tug(&f, 2, goal, NULL);
        brute = brute_nearest(&f, 2, goal, 120);
        assert_true(rep.residual_after <= brute + 1e-9);
        assert_true(rep.residual_after >= brute - 0.05);
        assert_true(rep.on_boundary);
        assert_stationary(&f, 2, goal, 1e-7);
    }
    fixture_close(&f);
}

/* ---- several factors --------------------------------------------------- */

static void grid_of_two_chains(void **unused)
{
    /* The arm's state space: {{e1,e2},{e2,e3}} x {{s1,s2},{s2,s3}}, nine
     * configurations on a warped grid; the bilinear map has four zones and
     * the centre vertex is a boundary in both factors at once. */
    double configs[18], goal[2];
    size_t a, b;
    scm_complex *f2[2];
    fixture f;
    scm_tug_report rep;
    test_rng rng = {77};
    int round;
    (void)unused;
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            configs[2 * (3 * a + b)] = (double)a + 0.3 * (double)(b * b) - 0.2 * (double)(a * b);
            configs[2 * (3 * a + b) + 1] = (double)b + 0.25 * (double)(a * a);
        }
    f2[0] = chain(3);
    f2[1] = chain(3);
    fixture_open(&f, make_space(2, f2), 2, configs);
    /* Corner to opposite corner: through the centre. */
    goal[0] = configs[16];
    goal[1] = configs[17];
    rep = tug(&f, 2, goal, NULL);
    assert_int_equal(rep.stop, SCM_TUG_CONVERGED);
    assert_true(rep.residual_after < 1e-9);
    assert_int_equal(scm_state_zone(f.s), 3);
    /* Random reachable goals from random states. */
    for (round = 0; round < 300; round++) {
        scm_state *target = NULL;
        expect_ok(scm_state_create(NULL, f.sp, &target, NULL));
        random_state(&rng, target);
        expect_ok(scm_model_eval_subset(f.m, target, xy_params, 2, goal, NULL));
        random_state(&rng, f.s);
        rep = tug(&f, 2, goal, NULL);
        if (rep.residual_after >= 1e-9)
            fail_msg("round %d: residual %g, stop %d", round, rep.residual_after,
                     (int)rep.stop);
        scm_state_destroy(target);
    }
    fixture_close(&f);
}

static void locked_factors_never_move(void **unused)
{
    double configs[18], goal[2] = {2.0, 2.0}, before[6], after[6];
    size_t a, b, locked[] = {0};
    scm_complex *f2[2];
    fixture f;
    scm_tug_options opts = scm_tug_default_options();
    scm_tug_report rep;
    test_rng rng = {3};
    int round;
    (void)unused;
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            configs[2 * (3 * a + b)] = (double)a;
            configs[2 * (3 * a + b) + 1] = (double)b;
        }
    f2[0] = chain(3);
    f2[1] = chain(3);
    fixture_open(&f, make_space(2, f2), 2, configs);
    opts.locked_factors = locked;
    opts.n_locked_factors = 1;
    for (round = 0; round < 100; round++) {
        random_state(&rng, f.s);
        goal[0] = rng_uniform(&rng) * 2;
        goal[1] = rng_uniform(&rng) * 2; /* y spans [0, 2] */
        expect_ok(scm_state_get_weights(f.s, before, 6, NULL));
        rep = tug(&f, 2, goal, &opts);
        expect_ok(scm_state_get_weights(f.s, after, 6, NULL));
        assert_memory_equal(before, after, 3 * sizeof(double)); /* factor 0 */
        /* x depends only on factor 0 here, so only y can be met. */
        {
            double x[2];
            expect_ok(scm_model_eval(f.m, f.s, x, 2, NULL));
            assert_near(x[1], goal[1], 1e-9);
        }
        (void)rep;
    }
    {
        size_t both[] = {0, 1};
        opts.locked_factors = both;
        opts.n_locked_factors = 2;
        expect_ok(scm_state_get_weights(f.s, before, 6, NULL));
        rep = tug(&f, 2, goal, &opts);
        expect_ok(scm_state_get_weights(f.s, after, 6, NULL));
        assert_memory_equal(before, after, sizeof before);
        assert_int_equal(rep.stop, SCM_TUG_STALLED);
        assert_int_equal(rep.steps, 0);
    }
    fixture_close(&f);
}

static void singular_jacobian_does_not_move(void **unused)
{
    /* Every vertex has the same configuration: J = 0. */
    double configs[8] = {1, 2, 1, 2, 1, 2, 1, 2}, goal[2] = {5, -3}, before[4], after[4];
    fixture f;
    scm_tug_report rep;
    test_rng rng = {8};
    (void)unused;
    fixture_open(&f, space1(ring(4)), 2, configs);
    random_state(&rng, f.s);
    expect_ok(scm_state_get_weights(f.s, before, 4, NULL));
    rep = tug(&f, 2, goal, NULL);
    expect_ok(scm_state_get_weights(f.s, after, 4, NULL));
    assert_memory_equal(before, after, sizeof before);
    assert_int_equal(rep.stop, SCM_TUG_STALLED);
    assert_near(rep.residual_after, sqrt(16.0 + 25.0), 1e-12);
    assert_true(isfinite(rep.residual_after));
    fixture_close(&f);
}

/* A map whose every move changes the residual by less than rounding: the
 * stop is stationary (no such move counts as a descent, however well it
 * points), and no restart changes anything. */
static void rounding_sized_moves_are_no_descent(void **unused)
{
    double configs[8] = {0, 0, 6.7e-86, 0, 0, 0, 0, 0}, goal[2] = {1, 0}, before[4], after[4];
    fixture f;
    scm_tug_report rep;
    (void)unused;
    fixture_open(&f, space1(ring(4)), 2, configs);
    expect_ok(scm_state_get_weights(f.s, before, 4, NULL));
    rep = tug(&f, 2, goal, NULL);
    expect_ok(scm_state_get_weights(f.s, after, 4, NULL));
    assert_memory_equal(before, after, sizeof before);
    assert_int_equal(rep.stop, SCM_TUG_STALLED);
    assert_true(rep.stationarity == 0.0);
    assert_true(rep.restarts >= 1);
    fixture_close(&f);
    {
        /* At the nearest point of a segment whose ends are 10 apart, the
         * residual (2e-9) is far below the rounding of the ends' values:
         * the slope measured there is noise, not a way on. */
        double ends[4] = {1e-8, 1e-300, -10, 2}, zero[2] = {0, 0}, one[] = {0, 1};
        fixture_open(&f, space1(make_complex("a b", "a b")), 2, ends);
        expect_ok(scm_state_set_factor(f.s, 0, 0, one, 2, NULL));
        rep = tug(&f, 2, zero, NULL);
        assert_true(rep.residual_after < 2e-9);
        assert_true(rep.stop == SCM_TUG_CONVERGED || rep.stationarity <= 1e-7);
        fixture_close(&f);
    }
}

static void several_points_and_a_colour(void **unused)
{
    /* A triangle whose vertices carry two points (x0 y0 x1 y1) and a
     * colour (r g b): any m of the 7 parameters can be tugged at once. */
    static const char *const names[] = {"x0", "y0", "x1", "y1", "r", "g", "b"};
    const double configs[] = {0, 0, 1, 0, 1, 0, 0,  /* vertex a: red */
                              2, 0, 3, 1, 0, 1, 0,  /* vertex b: green */
                              0, 2, 1, 3, 0, 0, 1}; /* vertex c: blue */
    const size_t points[] = {0, 1, 2, 3}, colour[] = {4, 5, 6}, one[] = {3};
    const double w[] = {0.2, 0.3, 0.5};
    size_t sz = 3, mem[3] = {0, 1, 2}, i;
    double goal[4], x[7];
    scm_space *sp = space1(numbered("t", 3, 1, &sz, mem));
    scm_model *m = NULL;
    scm_state *s = NULL, *target = NULL;
    scm_tugger *t = NULL;
    scm_tug_report rep = scm_tug_report_init();
    (void)unused;
    expect_ok(scm_model_create(NULL, sp, 7, names, &m, NULL));
    expect_ok(scm_model_set_vertices(m, configs, 21, NULL));
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    expect_ok(scm_state_create(NULL, sp, &target, NULL));
    expect_ok(scm_tugger_create(NULL, sp, 4, &t, NULL));
    expect_ok(scm_state_set_factor(target, 0, 0, w, 3, NULL));
    /* Both points at once (4 rows): consistent, so exactly reached. */
    expect_ok(scm_model_eval_subset(m, target, points, 4, goal, NULL));
    expect_ok(scm_tugger_tug_params(t, s, m, points, 4, goal, NULL, NULL, &rep, NULL));
    assert_true(rep.residual_after < 1e-9);
    expect_ok(scm_model_eval(m, s, x, 7, NULL));
    for (i = 0; i < 3; i++)
        assert_near(x[4 + i], w[i], 1e-9); /* the colour followed */
    /* The colour alone, toward pure blue. */
    goal[0] = 0;
    goal[1] = 0;
    goal[2] = 1;
    expect_ok(scm_tugger_tug_params(t, s, m, colour, 3, goal, NULL, NULL, &rep, NULL));
    assert_true(rep.residual_after < 1e-9);
    expect_ok(scm_model_eval(m, s, x, 7, NULL));
    assert_near(x[2], 1.0, 1e-9);
    assert_near(x[3], 3.0, 1e-9);
    /* One row: y1 from 3 down to 1.5; the rest is free. */
    goal[0] = 1.5;
    expect_ok(scm_tugger_tug_params(t, s, m, one, 1, goal, NULL, NULL, &rep, NULL));
    expect_ok(scm_model_eval(m, s, x, 7, NULL));
    assert_near(x[3], 1.5, 1e-9);
    scm_tugger_destroy(t);
    scm_state_destroy(target);
    scm_state_destroy(s);
    scm_model_destroy(m);
    scm_space_destroy(sp);
}

/* ---- properties over random models ------------------------------------- */

static void random_models_invariants_and_stationarity(void **unused)
{
    test_rng rng = {2024};
    int round, calls = 0, limited = 0;
    (void)unused;
    for (round = 0; round < 150; round++) {
        scm_complex *fs[2];
        size_t k = 1 + rng_below(&rng, 2), i, V;
        double *configs;
        fixture f;
        scm_tug_options opts = scm_tug_default_options();
        int call;
        for (i = 0; i < k; i++)
            fs[i] = random_complex(&rng, 6, 3);
        f.sp = make_space(k, fs);
        V = scm_space_vertex_count(f.sp);
        configs = test_malloc(2 * V * sizeof(double));
        for (i = 0; i < 2 * V; i++)
            configs[i] = rng_uniform(&rng) * 4 - 2;
        fixture_open(&f, f.sp, 2, configs);
        opts.max_iterations = 2000;
        opts.svd = round % 2 ? SCM_SVD_INTERNAL : SCM_SVD_AUTO;
        for (call = 0; call < 20; call++) {
            double goal[2];
            scm_tug_report rep;
            goal[0] = rng_uniform(&rng) * 5 - 2.5;
            goal[1] = rng_uniform(&rng) * 5 - 2.5;
            if (call % 4 == 0)
                random_state(&rng, f.s);
            rep = tug(&f, 2, goal, &opts); /* checks the state's invariant */
            calls++;
            assert_true(rep.residual_after <= rep.residual_before * (1 + 1e-12) + 1e-15);
            assert_near(rep.residual_after, distance_to(&f, 2, goal), 1e-12);
            if (rep.stop == SCM_TUG_ITERATION_LIMIT) {
                /* Slow (large-residual valleys of a multilinear map): more
                 * calls, as more frames of a drag would make, keep going
                 * down and end where nothing reduces the residual. */
                int more;
                limited++;
                for (more = 0; more < 50 && rep.stop == SCM_TUG_ITERATION_LIMIT; more++) {
                    double before = rep.residual_after;
                    rep = tug(&f, 2, goal, &opts);
                    assert_true(rep.residual_after <= before);
                }
                assert_int_equal(rep.stop, SCM_TUG_STALLED);
            }
            if (rep.stop == SCM_TUG_STALLED) {
                assert_stationary(&f, 2, goal, 1e-6);
            }
        }
        test_free(configs);
        fixture_close(&f);
    }
    assert_int_equal(calls, 3000);
    assert_int_equal(limited, 0); /* every call ends at a goal or a local optimum */
}

static void backends_agree(void **unused)
{
#if SCM_HAS_LAPACKE
    /* The same tugs with LAPACKE's SVD and the internal one: the same
     * outcome (reached, or stopped at the same residual). */
    test_rng rng = {404};
    int round;
    (void)unused;
    for (round = 0; round < 100; round++) {
        double configs[2 * 9], goal[2];
        size_t i;
        scm_complex *f2[2];
        fixture f;
        scm_state *start = NULL;
        scm_tug_options opts = scm_tug_default_options();
        scm_tug_report a, b;
        for (i = 0; i < 18; i++)
            configs[i] = rng_uniform(&rng) * 4 - 2;
        f2[0] = chain(3);
        f2[1] = chain(3);
        fixture_open(&f, make_space(2, f2), 2, configs);
        random_state(&rng, f.s);
        expect_ok(scm_state_clone(f.s, &start, NULL));
        if (round % 2) { /* reachable: the image of a random state */
            random_state(&rng, f.s);
            expect_ok(scm_model_eval(f.m, f.s, goal, 2, NULL));
            expect_ok(scm_state_copy(f.s, start, NULL));
        } else {
            goal[0] = rng_uniform(&rng) * 6 - 3;
            goal[1] = rng_uniform(&rng) * 6 - 3;
        }
        opts.svd = SCM_SVD_INTERNAL;
        a = tug(&f, 2, goal, &opts);
        expect_ok(scm_state_copy(f.s, start, NULL));
        opts.svd = SCM_SVD_LAPACKE;
        b = tug(&f, 2, goal, &opts);
        assert_int_equal(a.stop, b.stop);
        assert_near(a.residual_after, b.residual_after, 1e-8);
        scm_state_destroy(start);
        fixture_close(&f);
    }
#else
    (void)unused;
    skip();
#endif
}

/* Found by hypothesis: two tugged quantities 1500 times apart in
 * sensitivity along a curved valley. Reachable, but the damped steps crawl
 * (153 of them): the default budget must hold that. */
static void badly_scaled_valley_is_reached(void **unused)
{
    double configs[36] = {0};
    const double goal[2] = {0, -1};
    scm_complex *fs[3];
    fixture f;
    scm_tug_report rep;
    (void)unused;
    fs[0] = make_complex("a b c", "a b|b c");
    fs[1] = make_complex("a b", "a b");
    fs[2] = make_complex("a b c", "a b c");
    configs[2 * 7 + 1] = -3.0;        /* vertex (b, a, b) */
    configs[2 * 13] = 0.001953125;    /* vertex (c, a, b) */
    fixture_open(&f, make_space(3, fs), 2, configs);
    expect_ok(scm_state_set_vertex_index(f.s, 13, NULL));
    rep = tug(&f, 2, goal, NULL);
    assert_int_equal(rep.stop, SCM_TUG_CONVERGED);
    assert_true(rep.steps > 100); /* the known limit: linear convergence here */
    fixture_close(&f);
}

static void damping_still_reaches(void **unused)
{
    double configs[16], goal[2];
    size_t i;
    fixture f;
    scm_tug_options opts = scm_tug_default_options();
    scm_tug_report plain, damped;
    (void)unused;
    for (i = 0; i < 8; i++) {
        configs[2 * i] = (double)i; /* the parabola of the chain test */
        configs[2 * i + 1] = 0.1 * (double)(i * i);
    }
    goal[0] = 0.3 * configs[12] + 0.7 * configs[14];
    goal[1] = 0.3 * configs[13] + 0.7 * configs[15];
    fixture_open(&f, space1(chain(8)), 2, configs);
    plain = tug(&f, 2, goal, NULL);
    assert_int_equal(plain.stop, SCM_TUG_CONVERGED);
    expect_ok(scm_state_set_vertex_index(f.s, 0, NULL));
    opts.damping = 0.05;
    opts.max_iterations = 1000;
    damped = tug(&f, 2, goal, &opts);
    assert_int_equal(damped.stop, SCM_TUG_CONVERGED);
    assert_true(damped.residual_after < 1e-9);
    assert_true(damped.steps >= plain.steps); /* damping shortens steps */
    fixture_close(&f);
}

static void report_and_weights(void **unused)
{
    /* Row weights: an unreachable goal is traded off by weight. A segment
     * from (0,0) to (1,1); goal (1, 0): with equal weights the nearest
     * point is (0.5, 0.5); weighting x heavily pulls it toward (1, 1). */
    const double configs[] = {0, 0, 1, 1};
    const double goal[] = {1, 0}, heavy_x[] = {100, 1};
    size_t sz = 2, mem[2] = {0, 1};
    double x[2];
    fixture f;
    scm_tug_report rep = scm_tug_report_init();
    (void)unused;
    fixture_open(&f, space1(numbered("s", 2, 1, &sz, mem)), 2, configs);
    expect_ok(scm_tugger_tug_params(f.t, f.s, f.m, xy_params, 2, goal, NULL, NULL, &rep,
                                    NULL));
    expect_ok(scm_model_eval(f.m, f.s, x, 2, NULL));
    assert_near(x[0], 0.5, 1e-12);
    assert_near(rep.residual_before, 1.0, 1e-15);
    assert_near(rep.residual_after, sqrt(0.5), 1e-12);
    assert_int_equal(rep.stop, SCM_TUG_STALLED);
    assert_false(rep.on_boundary);
    assert_int_equal(rep.zones_entered, 0);
    expect_ok(scm_tugger_tug_params(f.t, f.s, f.m, xy_params, 2, goal, heavy_x, NULL, &rep,
                                    NULL));
    expect_ok(scm_model_eval(f.m, f.s, x, 2, NULL));
    assert_near(x[0], 100.0 / 101.0, 1e-12);
    {
        /* An older, shorter report struct only gets the fields it has. */
        scm_tug_report small;
        memset(&small, 0x5a, sizeof small);
        small.struct_size = offsetof(scm_tug_report, residual_after);
        expect_ok(scm_tugger_tug_params(f.t, f.s, f.m, xy_params, 2, goal, NULL, NULL,
                                        &small, NULL));
        assert_near(small.residual_before, sqrt(1.0 / 101.0 * 1.0 / 101.0 +
                                                100.0 / 101.0 * 100.0 / 101.0) ,
                    1e-9);
        {
            scm_tug_report pattern;
            memset(&pattern, 0x5a, sizeof pattern);
            assert_memory_equal(&small.residual_after, &pattern.residual_after,
                                sizeof small.residual_after);
        }
    }
    fixture_close(&f);
}

/* ---- errors ------------------------------------------------------------ */

static scm_status failing_eval(void *user_data, const scm_state *s, double *values,
                               double *jacobian, size_t rows, size_t cols, scm_error *err)
{
    int *calls = user_data;
    (void)s;
    (void)jacobian;
    (void)cols;
    memset(values, 0, rows * sizeof(double));
    if (jacobian != NULL)
        memset(jacobian, 0, rows * cols * sizeof(double));
    if (jacobian != NULL)
        jacobian[0] = 1.0;
    if (++*calls >= 3) {
        if (err != NULL) {
            err->status = SCM_ERR_INVALID_ARGUMENT;
            snprintf(err->message, sizeof err->message, "host says no");
        }
        return SCM_ERR_INVALID_ARGUMENT;
    }
    return SCM_OK;
}

static scm_status nan_eval(void *user_data, const scm_state *s, double *values,
                           double *jacobian, size_t rows, size_t cols, scm_error *err)
{
    (void)user_data;
    (void)s;
    (void)err;
    memset(values, 0, rows * sizeof(double));
    if (jacobian != NULL) {
        memset(jacobian, 0, rows * cols * sizeof(double));
        jacobian[cols - 1] = NAN;
    }
    return SCM_OK;
}

static void errors_leave_state_unchanged(void **unused)
{
    double configs[16], before[8], after[8];
    const double goal[] = {1, 1}, nan_goal[] = {NAN, 1}, inf_goal[] = {1, INFINITY};
    const double neg_w[] = {1, -1}, nan_w[] = {1, NAN};
    size_t i, dup[] = {1, 1}, out_of_range[] = {0, 5}, bad_lock[] = {3};
    fixture f;
    scm_space *other = space1(ring(8));
    scm_state *foreign = NULL;
    scm_model *foreign_model = NULL;
    scm_tug_options opts;
    scm_tug_report bad_report;
    scm_tug_target target = scm_tug_target_init();
    scm_error err;
    test_rng rng = {1};
    int calls = 0;
    (void)unused;
    for (i = 0; i < 16; i++)
        configs[i] = (double)i;
    fixture_open(&f, space1(ring(8)), 2, configs);
    random_state(&rng, f.s);
    expect_ok(scm_state_get_weights(f.s, before, 8, NULL));
    expect_ok(scm_state_create(NULL, other, &foreign, NULL));
    foreign_model = model_of(other, 2, configs);

#define TUG(g, w, o, r) scm_tugger_tug_params(f.t, f.s, f.m, xy_params, 2, (g), (w), (o), (r), &err)
    expect_error(&err, TUG(nan_goal, NULL, NULL, NULL), SCM_ERR_NOT_FINITE, "goal[0]");
    expect_error(&err, TUG(inf_goal, NULL, NULL, NULL), SCM_ERR_NOT_FINITE, "goal[1]");
    expect_error(&err, TUG(goal, neg_w, NULL, NULL), SCM_ERR_INVALID_ARGUMENT,
                 "row_weights[1]", "below 0");
    expect_error(&err, TUG(goal, nan_w, NULL, NULL), SCM_ERR_NOT_FINITE, "row_weights[1]");
    {
        const double far[] = {1e200, -1e200}; /* |r|^2 overflows */
        expect_error(&err, TUG(far, NULL, NULL, NULL), SCM_ERR_NOT_FINITE,
                     "residual overflows");
    }
    expect_error(&err, TUG(NULL, NULL, NULL, NULL), SCM_ERR_INVALID_ARGUMENT, "goal");
    opts = scm_tug_default_options();
    opts.tolerance = -1;
    expect_error(&err, TUG(goal, NULL, &opts, NULL), SCM_ERR_INVALID_ARGUMENT, "tolerance");
    opts = scm_tug_default_options();
    opts.svd_rtol = 1.0;
    expect_error(&err, TUG(goal, NULL, &opts, NULL), SCM_ERR_INVALID_ARGUMENT, "svd_rtol");
    opts = scm_tug_default_options();
    opts.damping = NAN;
    expect_error(&err, TUG(goal, NULL, &opts, NULL), SCM_ERR_INVALID_ARGUMENT, "damping");
    opts = scm_tug_default_options();
    opts.svd = (scm_svd_backend)7;
    expect_error(&err, TUG(goal, NULL, &opts, NULL), SCM_ERR_INVALID_ARGUMENT,
                 "unknown svd backend 7");
#if !SCM_HAS_LAPACKE
    opts.svd = SCM_SVD_LAPACKE;
    expect_error(&err, TUG(goal, NULL, &opts, NULL), SCM_ERR_UNSUPPORTED, "LAPACKE");
#endif
    opts = scm_tug_default_options();
    opts.locked_factors = bad_lock;
    opts.n_locked_factors = 1;
    expect_error(&err, TUG(goal, NULL, &opts, NULL), SCM_ERR_OUT_OF_RANGE,
                 "locked_factors[0] = 3");
    opts.locked_factors = NULL;
    expect_error(&err, TUG(goal, NULL, &opts, NULL), SCM_ERR_INVALID_ARGUMENT,
                 "locked_factors is NULL");
    opts = scm_tug_default_options();
    opts.struct_size = sizeof opts + 1;
    expect_error(&err, TUG(goal, NULL, &opts, NULL), SCM_ERR_INVALID_ARGUMENT,
                 "struct_size");
    memset(&bad_report, 0, sizeof bad_report);
    expect_error(&err, TUG(goal, NULL, NULL, &bad_report), SCM_ERR_INVALID_ARGUMENT,
                 "scm_tug_report_init");
#undef TUG
    expect_error(&err, scm_tugger_tug_params(f.t, f.s, f.m, dup, 2, goal, NULL, NULL, NULL,
                                             &err),
                 SCM_ERR_INVALID_ARGUMENT, "'y' is tugged twice");
    expect_error(&err, scm_tugger_tug_params(f.t, f.s, f.m, out_of_range, 2, goal, NULL,
                                             NULL, NULL, &err),
                 SCM_ERR_OUT_OF_RANGE, "params[1] = 5");
    expect_error(&err, scm_tugger_tug_params(f.t, f.s, f.m, xy_params, 5, goal, NULL, NULL,
                                             NULL, &err),
                 SCM_ERR_SIZE, "5 tugged quantities", "1 to 4");
    expect_error(&err, scm_tugger_tug_params(f.t, f.s, f.m, xy_params, 0, goal, NULL, NULL,
                                             NULL, &err),
                 SCM_ERR_SIZE, "0 tugged quantities");
    expect_error(&err, scm_tugger_tug_params(f.t, foreign, f.m, xy_params, 2, goal, NULL,
                                             NULL, NULL, &err),
                 SCM_ERR_MISMATCH, "state belongs to another space");
    expect_error(&err, scm_tugger_tug_params(f.t, f.s, foreign_model, xy_params, 2, goal,
                                             NULL, NULL, NULL, &err),
                 SCM_ERR_MISMATCH, "model belongs to another space");

    /* A host's evaluation that fails mid-call: its error comes back and the
     * state is restored. */
    target.rows = 2;
    target.goal = goal;
    target.eval = failing_eval;
    target.user_data = &calls;
    expect_error(&err, scm_tugger_tug(f.t, f.s, &target, NULL, NULL, &err),
                 SCM_ERR_INVALID_ARGUMENT, "host says no");
    assert_true(calls >= 3);
    target.eval = nan_eval;
    expect_error(&err, scm_tugger_tug(f.t, f.s, &target, NULL, NULL, &err),
                 SCM_ERR_NOT_FINITE, "Jacobian entry (0, 1)");
    target.eval = NULL;
    expect_error(&err, scm_tugger_tug(f.t, f.s, &target, NULL, NULL, &err),
                 SCM_ERR_INVALID_ARGUMENT, "eval");
    target.struct_size = 0;
    expect_error(&err, scm_tugger_tug(f.t, f.s, &target, NULL, NULL, &err),
                 SCM_ERR_INVALID_ARGUMENT, "struct_size");

    expect_ok(scm_state_get_weights(f.s, after, 8, NULL));
    assert_memory_equal(before, after, sizeof before);

    {
        scm_tugger *t = NULL;
        expect_error(&err, scm_tugger_create(NULL, f.sp, 0, &t, &err),
                     SCM_ERR_INVALID_ARGUMENT, "max_rows");
        expect_error(&err, scm_tugger_create(NULL, NULL, 2, &t, &err),
                     SCM_ERR_INVALID_ARGUMENT, "space");
        assert_null(t);
    }
    scm_model_destroy(foreign_model);
    scm_state_destroy(foreign);
    scm_space_destroy(other);
    fixture_close(&f);
}

static void allocation_failures_and_quiet_hot_path(void **unused)
{
    double configs[16];
    size_t i;
    scm_space *sp = space1(ring(8));
    scm_model *m;
    long fail_at;
    int done = 0;
    (void)unused;
    for (i = 0; i < 8; i++) {
        configs[2 * i] = cos(2 * M_PI * (double)i / 8);
        configs[2 * i + 1] = sin(2 * M_PI * (double)i / 8);
    }
    m = model_of(sp, 2, configs);
    for (fail_at = 0; !done; fail_at++) {
        test_allocator t;
        scm_tugger_def def = scm_tugger_default_def();
        scm_tugger *tg = NULL;
        scm_error err;
        scm_status st;
        test_allocator_init(&t, fail_at);
        def.allocator = &t.hooks;
        st = scm_tugger_create(&def, sp, 2, &tg, &err);
        if (st == SCM_OK) {
            scm_state_def sdef = scm_state_default_def();
            scm_state *s = NULL;
            const double goal[] = {-1, 0.2};
            long before;
            done = 1;
            sdef.allocator = &t.hooks;
            t.fail_at = -1;
            expect_ok(scm_state_create(&sdef, sp, &s, NULL));
            t.fail_at = -1;
            before = t.allocs;
            for (i = 0; i < 10; i++)
                expect_ok(scm_tugger_tug_params(tg, s, m, xy_params, 2, goal, NULL, NULL,
                                                NULL, NULL));
            assert_int_equal(t.allocs, before); /* tugging allocates nothing */
            scm_state_destroy(s);
        } else {
            expect_error(&err, st, SCM_ERR_NO_MEMORY, "out of memory");
        }
        scm_tugger_destroy(tg);
        assert_int_equal(t.allocs, t.frees);
    }
    scm_model_destroy(m);
    scm_space_destroy(sp);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(one_simplex_reachable_exactly),
        cmocka_unit_test(one_simplex_unreachable_gives_nearest),
        cmocka_unit_test(chain_reached_in_one_call_and_by_dragging),
        cmocka_unit_test(ring_of_eight),
        cmocka_unit_test(branching_complexes),
        cmocka_unit_test(convex_fan_unreachable_gives_nearest),
        cmocka_unit_test(grid_of_two_chains),
        cmocka_unit_test(locked_factors_never_move),
        cmocka_unit_test(singular_jacobian_does_not_move),
        cmocka_unit_test(rounding_sized_moves_are_no_descent),
        cmocka_unit_test(several_points_and_a_colour),
        cmocka_unit_test(random_models_invariants_and_stationarity),
        cmocka_unit_test(backends_agree),
        cmocka_unit_test(badly_scaled_valley_is_reached),
        cmocka_unit_test(damping_still_reaches),
        cmocka_unit_test(report_and_weights),
        cmocka_unit_test(errors_leave_state_unchanged),
        cmocka_unit_test(allocation_failures_and_quiet_hot_path),
    };
    return cmocka_run_group_tests_name("tug", tests, NULL, NULL);
}
