/* test_hysteresis.c: relative vs actual values (appendix A.2): the paper's
 * wheel and walk/crawl gait, the properties of non-conservative
 * accumulation, tugging hysteretic parameters, and errors. */
#include "support.h"

#include <math.h>
#include <string.h>

/* ---- the wheel --------------------------------------------------------- */

#define RADIUS 0.5
#define WIDTH 10.0

typedef struct wheel {
    scm_space *sp;
    scm_model *m;
    scm_instance *inst;
    scm_state *s; /* scratch for building moves */
} wheel;

/* Parameters (x, y, theta). Factor "pos": L - R, x from 0 to WIDTH. Factor
 * "height": G - C - A; {G, C} is the zone on the surface (y from RADIUS to
 * just above it), {C, A} the air. theta is semi-conservative: -x / RADIUS
 * on the surface (rolling without slipping), constant in the air. */
static void wheel_open(wheel *w)
{
    static const char *const params[] = {"x", "y", "theta"};
    scm_complex *f[2];
    size_t zone, tuple[2], corners[4], v;
    double on_surface[4], in_air[4] = {0, 0, 0, 0};
    f[0] = make_complex("L R", "L R");
    f[1] = make_complex("G C A", "G C|C A");
    w->sp = make_space(2, f);
    expect_ok(scm_model_create(NULL, w->sp, 3, params, &w->m, NULL));
    {
        /* vertex (pos, height): x, y, theta (the conservative fallback). */
        const double configs[] = {
            0, RADIUS, 0, 0, RADIUS + 0.01, 0, 0, RADIUS + 3, 0,
            WIDTH, RADIUS, 0, WIDTH, RADIUS + 0.01, 0, WIDTH, RADIUS + 3, 0,
        };
        expect_ok(scm_model_set_vertices(w->m, configs, 18, NULL));
    }
    expect_ok(scm_model_set_param_mode(w->m, 2, SCM_PARAM_SEMI_CONSERVATIVE, NULL));
    tuple[0] = 0;
    tuple[1] = 0;
    expect_ok(scm_space_zone_index(w->sp, tuple, 2, &zone, NULL));
    expect_ok(scm_space_zone_corners(w->sp, zone, corners, 4, NULL));
    for (v = 0; v < 4; v++) { /* x of each corner, from the vertex index */
        size_t sym[2];
        expect_ok(scm_space_vertex_symbols(w->sp, corners[v], sym, 2, NULL));
        on_surface[v] = -(sym[0] == 1 ? WIDTH : 0.0) / RADIUS;
    }
    expect_ok(scm_model_set_zone_relative(w->m, 2, zone, on_surface, 4, NULL));
    tuple[1] = 1;
    expect_ok(scm_space_zone_index(w->sp, tuple, 2, &zone, NULL));
    expect_ok(scm_model_set_zone_relative(w->m, 2, zone, in_air, 4, NULL));
    expect_ok(scm_instance_create(NULL, w->m, &w->inst, NULL));
    expect_ok(scm_state_create(NULL, w->sp, &w->s, NULL));
}

static void wheel_close(wheel *w)
{
    scm_state_destroy(w->s);
    scm_instance_destroy(w->inst);
    scm_model_destroy(w->m);
    scm_space_destroy(w->sp);
}

/* Moves the wheel to x (0..WIDTH) at height h: 0 on the ground, 1 at the
 * boundary, 2 up in the air. */
static void wheel_go(wheel *w, double x, double h)
{
    double pos[2], hw[3] = {0, 0, 0};
    pos[0] = 1 - x / WIDTH;
    pos[1] = x / WIDTH;
    if (h <= 1) {
        hw[0] = 1 - h;
        hw[1] = h;
    } else {
        hw[1] = 2 - h;
        hw[2] = h - 1;
    }
    expect_ok(scm_state_copy(w->s, scm_instance_state(w->inst), NULL));
    expect_ok(scm_state_set_factor_weights(w->s, 0, pos, 2, NULL));
    expect_ok(scm_state_set_factor_weights(w->s, 1, hw, 3, NULL));
    expect_ok(scm_instance_move(w->inst, w->s, NULL));
}

static double wheel_param(const wheel *w, size_t p)
{
    double out[3];
    expect_ok(scm_instance_eval(w->inst, out, 3, NULL));
    return out[p];
}

static void paper_wheel(void **unused)
{
    wheel w;
    const double d = 4.0;
    int i;
    (void)unused;
    wheel_open(&w);
    assert_near(wheel_param(&w, 2), 0.0, 0);
    /* Roll right by d in 8 moves: the wheel turns by -d / r. */
    for (i = 1; i <= 8; i++)
        wheel_go(&w, d * i / 8.0, 0);
    assert_near(wheel_param(&w, 0), d, 1e-12);
    assert_near(wheel_param(&w, 2), -d / RADIUS, 1e-12);
    /* Lift it: crossing into the air turns nothing. */
    wheel_go(&w, d, 1.0);
    wheel_go(&w, d, 1.7);
    assert_near(wheel_param(&w, 2), -d / RADIUS, 1e-12);
    /* Moving in the air does not turn it either. */
    for (i = 7; i >= 0; i--)
        wheel_go(&w, d * i / 8.0, 1.7);
    assert_near(wheel_param(&w, 2), -d / RADIUS, 1e-12);
    /* Lower it at the start: the loop closes in x and y, not in theta. */
    wheel_go(&w, 0, 0.5);
    wheel_go(&w, 0, 0);
    assert_near(wheel_param(&w, 0), 0.0, 1e-12);
    assert_near(wheel_param(&w, 1), RADIUS, 1e-12);
    assert_near(wheel_param(&w, 2), -d / RADIUS, 1e-12);
    /* One move straight from the ground into the air that also changes x:
     * split at the face, the height goes to the boundary first (x stays),
     * then everything moves in the air. So no turn. */
    wheel_go(&w, 2.0, 0);
    assert_near(wheel_param(&w, 2), -(d + 2.0) / RADIUS, 1e-12);
    wheel_go(&w, 3.0, 1.5);
    assert_near(wheel_param(&w, 0), 3.0, 1e-12);
    assert_near(wheel_param(&w, 2), -(d + 2.0) / RADIUS, 1e-12);
    wheel_close(&w);
}

/* The model's map gives a zone's relative values where it has them (the
 * instance gives the actual ones): on the surface theta = -x / r, with
 * that Jacobian; in the air the air zone's 0. */
static void map_gives_the_zones_relative_values(void **unused)
{
    wheel w;
    const size_t theta[] = {2};
    double value, jac[4], h = 1e-6;
    size_t j;
    (void)unused;
    wheel_open(&w);
    wheel_go(&w, 4.5, 0.4); /* on the surface, x = 4.5 */
    expect_ok(scm_model_eval_subset(w.m, scm_instance_state(w.inst), theta, 1, &value, NULL));
    assert_near(value, -4.5 / RADIUS, 1e-12);
    expect_ok(scm_model_jacobian(w.m, scm_instance_state(w.inst), theta, 1, jac, 4, NULL));
    for (j = 0; j < 2; j++) { /* moves within each factor, against differences */
        double plus, minus, wp[2], wm[2];
        size_t n, owner = scm_state_factor_simplex(scm_instance_state(w.inst), j);
        const double *wt = scm_state_simplex_weights(scm_instance_state(w.inst), j, &n);
        wp[0] = wt[0] - h;
        wp[1] = wt[1] + h;
        wm[0] = wt[0] + h;
        wm[1] = wt[1] - h;
        expect_ok(scm_state_copy(w.s, scm_instance_state(w.inst), NULL));
        expect_ok(scm_state_set_factor(w.s, j, owner, wp, 2, NULL));
        expect_ok(scm_model_eval_subset(w.m, w.s, theta, 1, &plus, NULL));
        expect_ok(scm_state_set_factor(w.s, j, owner, wm, 2, NULL));
        expect_ok(scm_model_eval_subset(w.m, w.s, theta, 1, &minus, NULL));
        assert_near(jac[2 * j + 1] - jac[2 * j], (plus - minus) / (2 * h), 1e-6);
    }
    assert_true(fabs(jac[1] - jac[0]) > 1.0); /* rolling turns it */
    wheel_go(&w, 4.5, 1.5); /* in the air: the air zone's relative value */
    expect_ok(scm_model_eval_subset(w.m, scm_instance_state(w.inst), theta, 1, &value, NULL));
    assert_near(value, 0.0, 0);
    wheel_close(&w);
}

/* An instance starts where it is told, its actual values the map's there
 * (no accumulation on the way from the first vertex). */
static void instance_starts_at_the_given_state(void **unused)
{
    wheel w;
    scm_instance *at = NULL;
    scm_instance_def def = scm_instance_default_def();
    scm_space *other = NULL;
    scm_state *foreign = NULL;
    scm_error err;
    double theta;
    (void)unused;
    wheel_open(&w);
    wheel_go(&w, 4.5, 0.4);
    expect_ok(scm_state_copy(w.s, scm_instance_state(w.inst), NULL));
    def.state = w.s;
    expect_ok(scm_instance_create(&def, w.m, &at, NULL));
    assert_int_equal(scm_state_zone(scm_instance_state(at)), scm_state_zone(w.s));
    expect_ok(scm_instance_get_actual(at, 2, &theta, NULL));
    assert_near(theta, -4.5 / RADIUS, 1e-12);
    {
        scm_complex *c = make_complex("a b", "a b");
        other = make_space(1, &c);
        expect_ok(scm_state_create(NULL, other, &foreign, NULL));
        def.state = foreign;
        expect_error(&err, scm_instance_create(&def, w.m, &at, &err), SCM_ERR_MISMATCH,
                     "def->state");
    }
    scm_instance_destroy(at);
    scm_state_destroy(foreign);
    scm_space_destroy(other);
    wheel_close(&w);
}

static void tugging_the_wheel(void **unused)
{
    /* Tug theta: on the ground the only way to turn is to roll. */
    wheel w;
    scm_tugger *t = NULL;
    scm_tug_report rep = scm_tug_report_init();
    const size_t theta[] = {2}, x_theta[] = {0, 2};
    double goal[2];
    (void)unused;
    wheel_open(&w);
    expect_ok(scm_tugger_create(NULL, w.sp, 2, &t, NULL));
    wheel_go(&w, 5.0, 0);
    goal[0] = wheel_param(&w, 2) - 2.0; /* turn by -2 rad: roll right by 1 */
    expect_ok(scm_instance_tug(w.inst, t, theta, 1, goal, NULL, NULL, &rep, NULL));
    assert_true(rep.residual_after < 1e-9);
    assert_near(wheel_param(&w, 0), 5.0 + 2.0 * RADIUS, 1e-9);
    assert_near(wheel_param(&w, 2), goal[0], 1e-9);
    /* In the air, tugging x moves it without turning it. */
    wheel_go(&w, wheel_param(&w, 0), 1.8);
    goal[0] = 2.0;
    goal[1] = wheel_param(&w, 2);
    expect_ok(scm_instance_tug(w.inst, t, x_theta, 2, goal, NULL, NULL, &rep, NULL));
    assert_true(rep.residual_after < 1e-9);
    assert_near(wheel_param(&w, 0), 2.0, 1e-9);
    /* Out of reach: a hysteretic instance's map depends on the path, so
     * the stop is not restarted elsewhere (that jump would turn it). */
    goal[0] = 2 * WIDTH;
    expect_ok(scm_instance_tug(w.inst, t, x_theta, 2, goal, NULL, NULL, &rep, NULL));
    assert_int_equal(rep.stop, SCM_TUG_STALLED);
    assert_int_equal(rep.restarts, 0);
    scm_tugger_destroy(t);
    wheel_close(&w);
}

/* ---- walk and crawl (figure 3) ----------------------------------------- */

#define PHASES 4
#define WALK_STRIDE 1.2
#define CRAWL_STRIDE 0.5

typedef struct walker {
    scm_space *sp;
    scm_model *m;
    scm_instance *inst;
    scm_state *s;
} walker;

/* A ring of PHASES gait phases x a chain walk - crawl; X (parameter 0) is
 * non-conservative: a step forward in phase advances by a quarter of the
 * gait's stride (the mean of the two gaits' between them). */
static void walker_open(walker *w)
{
    static const char *const params[] = {"X", "lean"};
    scm_complex *f[2];
    size_t zone;
    f[0] = make_complex("p0 p1 p2 p3", "p0 p1|p1 p2|p2 p3|p3 p0");
    f[1] = make_complex("walk crawl", "walk crawl");
    w->sp = make_space(2, f);
    expect_ok(scm_model_create(NULL, w->sp, 2, params, &w->m, NULL));
    expect_ok(scm_model_set_param_mode(w->m, 0, SCM_PARAM_NON_CONSERVATIVE, NULL));
    for (zone = 0; zone < scm_space_zone_count(w->sp); zone++) {
        size_t corners[4], a, b;
        double dx[16];
        expect_ok(scm_space_zone_corners(w->sp, zone, corners, 4, NULL));
        for (a = 0; a < 4; a++)
            for (b = 0; b < 4; b++) {
                size_t sa[2], sb[2];
                double stride, fwd;
                expect_ok(scm_space_vertex_symbols(w->sp, corners[a], sa, 2, NULL));
                expect_ok(scm_space_vertex_symbols(w->sp, corners[b], sb, 2, NULL));
                stride = 0.5 * ((sa[1] == 0 ? WALK_STRIDE : CRAWL_STRIDE) +
                                (sb[1] == 0 ? WALK_STRIDE : CRAWL_STRIDE));
                fwd = sb[0] == (sa[0] + 1) % PHASES   ? 1.0
                      : sa[0] == (sb[0] + 1) % PHASES ? -1.0
                                                      : 0.0;
                dx[a * 4 + b] = stride * fwd / PHASES;
            }
        expect_ok(scm_model_set_zone_differences(w->m, 0, zone, dx, 16, NULL));
    }
    expect_ok(scm_instance_create(NULL, w->m, &w->inst, NULL));
    expect_ok(scm_state_create(NULL, w->sp, &w->s, NULL));
}

static void walker_close(walker *w)
{
    scm_state_destroy(w->s);
    scm_instance_destroy(w->inst);
    scm_model_destroy(w->m);
    scm_space_destroy(w->sp);
}

static double walker_x(const walker *w)
{
    double x;
    expect_ok(scm_instance_get_actual(w->inst, 0, &x, NULL));
    return x;
}

/* At fraction `frac` along the ring's edge e (from p_e to p_e+1), owned by
 * that edge, gait g in [0, 1]. The edge is named explicitly: a vertex
 * alone would not say which of its two edges a move runs along. */
static void walker_go(walker *w, size_t e, double frac, double g)
{
    double ring[2], gait[2];
    /* Edge 3 is {p3, p0}, whose symbols are kept as (p0, p3). */
    ring[e == PHASES - 1 ? 1 : 0] = 1 - frac;
    ring[e == PHASES - 1 ? 0 : 1] = frac;
    gait[0] = 1 - g;
    gait[1] = g;
    expect_ok(scm_state_copy(w->s, scm_instance_state(w->inst), NULL));
    expect_ok(scm_state_set_factor(w->s, 0, e, ring, 2, NULL));
    expect_ok(scm_state_set_factor(w->s, 1, 0, gait, 2, NULL));
    expect_ok(scm_instance_move(w->inst, w->s, NULL));
}

/* A full gait cycle at gait g, `steps` moves an edge, forward or back. */
static void cycle(walker *w, double g, int steps, int direction)
{
    size_t k;
    int i;
    for (k = 0; k < PHASES; k++) {
        size_t e = direction > 0 ? k : PHASES - 1 - k;
        for (i = 1; i <= steps; i++)
            walker_go(w, e, direction > 0 ? (double)i / steps : 1.0 - (double)i / steps, g);
    }
}

static void paper_walk_and_crawl(void **unused)
{
    walker w;
    double x0;
    (void)unused;
    walker_open(&w);
    x0 = walker_x(&w);
    cycle(&w, 0.0, 1, +1); /* one full gait cycle walking, phase by phase */
    assert_near(walker_x(&w) - x0, WALK_STRIDE, 1e-12);
    x0 = walker_x(&w);
    cycle(&w, 0.0, 7, +1); /* the same cut into 28 moves */
    assert_near(walker_x(&w) - x0, WALK_STRIDE, 1e-12);
    walker_go(&w, PHASES - 1, 1.0, 1.0); /* switch to crawling in place */
    x0 = walker_x(&w);
    cycle(&w, 1.0, 5, +1);
    assert_near(walker_x(&w) - x0, CRAWL_STRIDE, 1e-12);
    /* A closed loop in state space: a cycle forward walking, then back
     * crawling. The translation does not return. */
    walker_go(&w, PHASES - 1, 1.0, 0.0);
    x0 = walker_x(&w);
    cycle(&w, 0.0, 3, +1);
    walker_go(&w, PHASES - 1, 1.0, 1.0);
    cycle(&w, 1.0, 3, -1);
    walker_go(&w, 0, 0.0, 0.0);
    assert_near(walker_x(&w) - x0, WALK_STRIDE - CRAWL_STRIDE, 1e-12);
    /* Halfway between the gaits: the mean stride. */
    walker_go(&w, PHASES - 1, 1.0, 0.5);
    x0 = walker_x(&w);
    cycle(&w, 0.5, 4, +1);
    assert_near(walker_x(&w) - x0, 0.5 * (WALK_STRIDE + CRAWL_STRIDE), 1e-12);
    walker_close(&w);
}

/* ---- properties of the non-conservative map ---------------------------- */

/* A model on S1 x S2 with one non-conservative parameter whose zones get
 * random differences with a zero diagonal: antisymmetric or not. */
static scm_model *random_differences(test_rng *rng, scm_space *sp, int antisymmetric)
{
    static const char *const params[] = {"h", "c"};
    scm_model *m = NULL;
    size_t zone;
    expect_ok(scm_model_create(NULL, sp, 2, params, &m, NULL));
    expect_ok(scm_model_set_param_mode(m, 0, SCM_PARAM_NON_CONSERVATIVE, NULL));
    for (zone = 0; zone < scm_space_zone_count(sp); zone++) {
        size_t n = scm_space_zone_corner_count(sp, zone), a, b;
        double dx[36];
        for (a = 0; a < n; a++)
            for (b = 0; b <= a; b++) {
                double r = rng_uniform(rng) * 2 - 1;
                dx[a * n + b] = a == b ? 0.0 : r;
                dx[b * n + a] = a == b ? 0.0 : (antisymmetric ? -r : rng_uniform(rng));
            }
        expect_ok(scm_model_set_zone_differences(m, 0, zone, dx, n * n, NULL));
    }
    return m;
}

static scm_space *s1xs2(void)
{
    scm_complex *f[2];
    f[0] = make_s1();
    f[1] = make_s2();
    return make_space(2, f);
}

static void vertex_to_vertex_adds_dx(void **unused)
{
    test_rng rng = {9};
    scm_space *sp = s1xs2();
    scm_model *m = random_differences(&rng, sp, 0);
    scm_instance *inst = NULL;
    scm_state *s = NULL;
    size_t zone;
    (void)unused;
    expect_ok(scm_instance_create(NULL, m, &inst, NULL));
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    for (zone = 0; zone < 4; zone++) {
        size_t n = scm_space_zone_corner_count(sp, zone), corners[6], simp[2], a, b;
        double dx[36];
        expect_ok(scm_space_zone_corners(sp, zone, corners, n, NULL));
        expect_ok(scm_space_zone_simplices(sp, zone, simp, 2, NULL));
        expect_ok(scm_model_get_zone_differences(m, 0, zone, dx, n * n, NULL, NULL));
        for (a = 0; a < n; a++)
            for (b = 0; b < n; b++) {
                size_t sym[2], i;
                double before, after;
                /* Put the instance at corner a, owned by this zone. */
                for (i = 0; i < 2; i++) {
                    double w[3] = {0, 0, 0};
                    size_t size, j;
                    const size_t *syms;
                    expect_ok(scm_space_vertex_symbols(sp, corners[a], sym, 2, NULL));
                    syms = scm_complex_simplex_symbols(scm_space_factor(sp, i), simp[i], &size);
                    for (j = 0; j < size; j++)
                        w[j] = syms[j] == sym[i];
                    expect_ok(scm_state_set_factor(s, i, simp[i], w, size, NULL));
                }
                expect_ok(scm_instance_move(inst, s, NULL));
                expect_ok(scm_instance_set_actual(inst, 0, 0.0, NULL));
                expect_ok(scm_instance_get_actual(inst, 0, &before, NULL));
                for (i = 0; i < 2; i++) {
                    double w[3] = {0, 0, 0};
                    size_t size, j;
                    const size_t *syms;
                    expect_ok(scm_space_vertex_symbols(sp, corners[b], sym, 2, NULL));
                    syms = scm_complex_simplex_symbols(scm_space_factor(sp, i), simp[i], &size);
                    for (j = 0; j < size; j++)
                        w[j] = syms[j] == sym[i];
                    expect_ok(scm_state_set_factor(s, i, simp[i], w, size, NULL));
                }
                expect_ok(scm_instance_move(inst, s, NULL));
                expect_ok(scm_instance_get_actual(inst, 0, &after, NULL));
                assert_true(before == 0.0 && after == dx[a * n + b]); /* exactly */
            }
    }
    scm_state_destroy(s);
    scm_instance_destroy(inst);
    scm_model_destroy(m);
    scm_space_destroy(sp);
}

static void antisymmetric_paths_do_not_depend_on_steps(void **unused)
{
    test_rng rng = {10};
    int round;
    (void)unused;
    for (round = 0; round < 100; round++) {
        scm_space *sp = s1xs2();
        scm_model *m = random_differences(&rng, sp, 1);
        scm_state *from = NULL, *to = NULL, *s = NULL;
        double totals[3];
        static const int steps[] = {1, 10, 1000};
        size_t factor = rng_below(&rng, 2), k;
        expect_ok(scm_state_create(NULL, sp, &from, NULL));
        expect_ok(scm_state_create(NULL, sp, &s, NULL));
        random_state(&rng, from);
        expect_ok(scm_state_clone(from, &to, NULL));
        {
            /* Another point of the same simplex of one factor. */
            size_t size;
            const double *w0 = scm_state_simplex_weights(from, factor, &size);
            double w[3], sum = 0;
            size_t j;
            (void)w0;
            for (j = 0; j < size; j++) {
                w[j] = rng_uniform(&rng) + 0.01;
                sum += w[j];
            }
            for (j = 0; j < size; j++)
                w[j] /= sum;
            expect_ok(scm_state_set_factor(to, factor, scm_state_factor_simplex(from, factor),
                                           w, size, NULL));
        }
        for (k = 0; k < 3; k++) {
            scm_instance *inst = NULL;
            size_t size, j;
            int i;
            const double *wa = scm_state_simplex_weights(from, factor, &size);
            const double *wb = scm_state_simplex_weights(to, factor, &size);
            double start;
            expect_ok(scm_instance_create(NULL, m, &inst, NULL));
            expect_ok(scm_instance_move(inst, from, NULL));
            expect_ok(scm_instance_get_actual(inst, 0, &start, NULL));
            expect_ok(scm_state_copy(s, from, NULL));
            for (i = 1; i <= steps[k]; i++) {
                double t = (double)i / steps[k], w[3];
                for (j = 0; j < size; j++)
                    w[j] = (1 - t) * wa[j] + t * wb[j];
                expect_ok(scm_state_set_factor(s, factor, scm_state_factor_simplex(from, factor),
                                               w, size, NULL));
                expect_ok(scm_instance_move(inst, s, NULL));
            }
            expect_ok(scm_instance_get_actual(inst, 0, &totals[k], NULL));
            totals[k] -= start;
            scm_instance_destroy(inst);
        }
        assert_near(totals[1], totals[0], 1e-12);
        assert_near(totals[2], totals[0], 1e-12);
        scm_state_destroy(from);
        scm_state_destroy(to);
        scm_state_destroy(s);
        scm_model_destroy(m);
        scm_space_destroy(sp);
    }
}

static void conservative_differences_equal_semi_conservative(void **unused)
{
    /* dx(v, v') = f(v') - f(v) per zone in one model; relative values f in
     * the other: the same actual values along random paths, across zones. */
    static const char *const params[] = {"h"};
    test_rng rng = {11};
    scm_space *sp = s1xs2();
    scm_model *non = NULL, *semi = NULL;
    scm_instance *a = NULL, *b = NULL;
    scm_state *s = NULL;
    size_t zone;
    int step;
    (void)unused;
    expect_ok(scm_model_create(NULL, sp, 1, params, &non, NULL));
    expect_ok(scm_model_create(NULL, sp, 1, params, &semi, NULL));
    expect_ok(scm_model_set_param_mode(non, 0, SCM_PARAM_NON_CONSERVATIVE, NULL));
    expect_ok(scm_model_set_param_mode(semi, 0, SCM_PARAM_SEMI_CONSERVATIVE, NULL));
    for (zone = 0; zone < 4; zone++) {
        size_t n = scm_space_zone_corner_count(sp, zone), i, j;
        double f[6], dx[36];
        for (i = 0; i < n; i++)
            f[i] = rng_uniform(&rng) * 10 - 5;
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++)
                dx[i * n + j] = f[j] - f[i];
        expect_ok(scm_model_set_zone_relative(semi, 0, zone, f, n, NULL));
        expect_ok(scm_model_set_zone_differences(non, 0, zone, dx, n * n, NULL));
    }
    expect_ok(scm_instance_create(NULL, non, &a, NULL));
    expect_ok(scm_instance_create(NULL, semi, &b, NULL));
    expect_ok(scm_instance_set_actual(a, 0, 0.0, NULL));
    expect_ok(scm_instance_set_actual(b, 0, 0.0, NULL));
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    for (step = 0; step < 2000; step++) {
        double va, vb;
        if (step % 3 == 0) {
            random_state(&rng, s); /* anywhere: across zones, or a jump */
        } else {
            /* A small move within the zone of one factor. */
            size_t f = rng_below(&rng, 2), size, j;
            const double *w = scm_state_simplex_weights(s, f, &size);
            double nw[3], sum = 0;
            for (j = 0; j < size; j++) {
                nw[j] = w[j] + 0.1 * rng_uniform(&rng);
                sum += nw[j];
            }
            for (j = 0; j < size; j++)
                nw[j] /= sum;
            expect_ok(scm_state_set_factor(s, f, scm_state_factor_simplex(s, f), nw, size,
                                           NULL));
        }
        expect_ok(scm_instance_move(a, s, NULL));
        expect_ok(scm_instance_move(b, s, NULL));
        expect_ok(scm_instance_get_actual(a, 0, &va, NULL));
        expect_ok(scm_instance_get_actual(b, 0, &vb, NULL));
        assert_near(va, vb, 1e-9);
    }
    scm_state_destroy(s);
    scm_instance_destroy(a);
    scm_instance_destroy(b);
    scm_model_destroy(non);
    scm_model_destroy(semi);
    scm_space_destroy(sp);
}

/* ---- Jacobians --------------------------------------------------------- */

static void instance_jacobian_matches_finite_differences(void **unused)
{
    /* d(actual after a move)/dt along feasible directions within the zone,
     * for semi- and non-conservative parameters and a conservative one. */
    test_rng rng = {12};
    int round;
    (void)unused;
    for (round = 0; round < 100; round++) {
        static const char *const params[] = {"semi", "non", "plain"};
        const size_t all[] = {0, 1, 2};
        scm_space *sp = s1xs2();
        scm_model *m = NULL;
        scm_instance *inst = NULL, *still = NULL;
        scm_state *s = NULL;
        double configs[36], jac[3 * 5], before[3], after[3];
        size_t zone = rng_below(&rng, 4), n = scm_space_zone_corner_count(sp, zone), i, j;
        size_t simp[2], W, f, a, b, size;
        double rel[6], dx[36], t = 1e-6;
        for (i = 0; i < 36; i++)
            configs[i] = rng_uniform(&rng) * 4 - 2;
        expect_ok(scm_model_create(NULL, sp, 3, params, &m, NULL));
        expect_ok(scm_model_set_vertices(m, configs, 36, NULL));
        expect_ok(scm_model_set_param_mode(m, 0, SCM_PARAM_SEMI_CONSERVATIVE, NULL));
        expect_ok(scm_model_set_param_mode(m, 1, SCM_PARAM_NON_CONSERVATIVE, NULL));
        for (i = 0; i < n; i++) {
            rel[i] = rng_uniform(&rng) * 4 - 2;
            for (j = 0; j < n; j++)
                dx[i * n + j] = i == j ? 0.0 : rng_uniform(&rng) * 4 - 2;
        }
        expect_ok(scm_model_set_zone_relative(m, 0, zone, rel, n, NULL));
        expect_ok(scm_model_set_zone_differences(m, 1, zone, dx, n * n, NULL));
        expect_ok(scm_instance_create(NULL, m, &inst, NULL));
        expect_ok(scm_instance_create(NULL, m, &still, NULL));
        expect_ok(scm_state_create(NULL, sp, &s, NULL));
        /* A random interior point of the zone. */
        expect_ok(scm_space_zone_simplices(sp, zone, simp, 2, NULL));
        for (f = 0; f < 2; f++) {
            double w[3], sum = 0;
            size = scm_complex_simplex_size(scm_space_factor(sp, f), simp[f]);
            for (j = 0; j < size; j++) {
                w[j] = 0.1 + rng_uniform(&rng);
                sum += w[j];
            }
            for (j = 0; j < size; j++)
                w[j] /= sum;
            expect_ok(scm_state_set_factor(s, f, simp[f], w, size, NULL));
        }
        expect_ok(scm_instance_move(inst, s, NULL));
        expect_ok(scm_instance_move(still, s, NULL));
        for (i = 0; i < 2; i++) { /* both instances start level */
            double v;
            expect_ok(scm_instance_get_actual(inst, i, &v, NULL));
            expect_ok(scm_instance_set_actual(still, i, v, NULL));
        }
        W = scm_state_zone_weight_count(s);
        expect_ok(scm_instance_jacobian(inst, all, 3, jac, 3 * W, NULL));
        /* Move t of weight from symbol a to b of factor f; the other
         * instance makes the move of length 0 (which the differences'
         * symmetric part makes count), so the difference is the derivative. */
        f = rng_below(&rng, 2);
        size = scm_complex_simplex_size(scm_space_factor(sp, f), simp[f]);
        a = rng_below(&rng, size);
        b = (a + 1) % size;
        {
            size_t n_w, col0 = f == 0 ? 0 : scm_complex_simplex_size(scm_space_factor(sp, 0),
                                                                      simp[0]);
            const double *w = scm_state_simplex_weights(s, f, &n_w);
            double nw[3];
            memcpy(nw, w, n_w * sizeof(double));
            nw[a] -= t;
            nw[b] += t;
            expect_ok(scm_instance_move(still, s, NULL));
            expect_ok(scm_instance_eval(still, before, 3, NULL));
            expect_ok(scm_state_set_factor(s, f, simp[f], nw, n_w, NULL));
            expect_ok(scm_instance_move(inst, s, NULL));
            expect_ok(scm_instance_eval(inst, after, 3, NULL));
            for (i = 0; i < 3; i++)
                assert_near((after[i] - before[i]) / t,
                            jac[i * W + col0 + b] - jac[i * W + col0 + a], 1e-5);
        }
        scm_instance_destroy(still);
        scm_state_destroy(s);
        scm_instance_destroy(inst);
        scm_model_destroy(m);
        scm_space_destroy(sp);
    }
}

/* ---- a long session ---------------------------------------------------- */

static void long_mixed_session_stays_finite(void **unused)
{
    walker w;
    scm_tugger *t = NULL;
    test_rng rng = {13};
    const size_t both[] = {0, 1};
    int step;
    (void)unused;
    walker_open(&w);
    expect_ok(scm_tugger_create(NULL, w.sp, 2, &t, NULL));
    for (step = 0; step < 100000; step++) {
        double x;
        if (step % 2 == 0) {
            walker_go(&w, rng_below(&rng, PHASES), rng_uniform(&rng), rng_uniform(&rng));
        } else {
            double goal[2];
            scm_tug_options opts = scm_tug_default_options();
            opts.max_iterations = 5;
            expect_ok(scm_instance_get_actual(w.inst, 0, &x, NULL));
            goal[0] = x + rng_uniform(&rng) - 0.5;
            goal[1] = rng_uniform(&rng);
            expect_ok(scm_instance_tug(w.inst, t, both, 2, goal, NULL, &opts, NULL, NULL));
        }
        expect_ok(scm_instance_get_actual(w.inst, 0, &x, NULL));
        if (!isfinite(x))
            fail_msg("step %d: X is %g", step, x);
        assert_int_equal(scm_state_check(scm_instance_state(w.inst), NULL), SCM_OK);
    }
    scm_tugger_destroy(t);
    walker_close(&w);
}

/* ---- data, modes and errors -------------------------------------------- */

static void zone_data_modes_and_errors(void **unused)
{
    static const char *const params[] = {"a", "b"};
    scm_space *sp = s1xs2(), *other = s1xs2();
    scm_model *m = NULL;
    scm_instance *inst = NULL;
    scm_state *foreign = NULL;
    scm_error err;
    double configs[24], rel[6] = {1, 2, 3, 4, 5, 6}, got[36], dx[36] = {0};
    size_t corners[6], zones[4], count, i;
    int own = -1;
    (void)unused;
    for (i = 0; i < 24; i++)
        configs[i] = (double)i;
    expect_ok(scm_model_create(NULL, sp, 2, params, &m, NULL));
    expect_ok(scm_model_set_vertices(m, configs, 24, NULL));
    assert_int_equal(scm_model_param_mode(m, 0), SCM_PARAM_CONSERVATIVE);
    expect_error(&err, scm_model_set_param_mode(m, 2, SCM_PARAM_NON_CONSERVATIVE, &err),
                 SCM_ERR_OUT_OF_RANGE, "parameter 2");
    expect_error(&err, scm_model_set_param_mode(m, 0, (scm_param_mode)9, &err),
                 SCM_ERR_INVALID_ARGUMENT, "unknown mode 9", "'a'");
    expect_error(&err, scm_model_set_zone_relative(m, 0, 0, rel, 6, &err),
                 SCM_ERR_INVALID_ARGUMENT, "'a' is not semi-conservative");
    expect_ok(scm_model_set_param_mode(m, 0, SCM_PARAM_SEMI_CONSERVATIVE, NULL));
    expect_ok(scm_model_set_param_mode(m, 1, SCM_PARAM_NON_CONSERVATIVE, NULL));

    /* Zone 0 is triangle x edge: 6 corners, in zone-data order. */
    expect_ok(scm_space_zone_corners(sp, 0, corners, 6, NULL));
    assert_int_equal(corners[0], 0);  /* (o, u) */
    assert_int_equal(corners[1], 1);  /* (o, v) */
    assert_int_equal(corners[2], 3);  /* (p, u) */
    assert_int_equal(corners[5], 7);  /* (q, v) */
    expect_error(&err, scm_space_zone_corners(sp, 0, corners, 5, &err), SCM_ERR_SIZE,
                 "6 corners");
    expect_error(&err, scm_space_zone_corners(sp, 4, corners, 6, &err),
                 SCM_ERR_OUT_OF_RANGE, "zone 4");

    /* Fallbacks, then own data. */
    expect_ok(scm_model_get_zone_relative(m, 0, 0, got, 6, &own, NULL));
    assert_int_equal(own, 0);
    assert_true(got[2] == configs[3 * 2 + 0]); /* x[(p,u)][a] */
    expect_ok(scm_model_get_zone_differences(m, 1, 0, got, 36, &own, NULL));
    assert_true(got[0 * 6 + 2] == configs[3 * 2 + 1] - configs[0 * 2 + 1]);
    expect_ok(scm_model_set_zone_relative(m, 0, 2, rel, 4, NULL));
    expect_ok(scm_model_set_zone_relative(m, 0, 0, rel, 6, NULL));
    expect_ok(scm_model_get_zone_relative(m, 0, 0, got, 6, &own, NULL));
    assert_int_equal(own, 1);
    assert_memory_equal(got, rel, sizeof rel);
    expect_ok(scm_model_data_zones(m, 0, zones, 4, &count, NULL));
    assert_int_equal(count, 2);
    assert_int_equal(zones[0], 0);
    assert_int_equal(zones[1], 2);
    expect_ok(scm_model_clear_zone_data(m, 0, 0, NULL));
    expect_ok(scm_model_data_zones(m, 0, NULL, 0, &count, NULL));
    assert_int_equal(count, 1);

    expect_error(&err, scm_model_set_zone_relative(m, 0, 0, rel, 5, &err), SCM_ERR_SIZE,
                 "6 corners");
    rel[3] = NAN;
    expect_error(&err, scm_model_set_zone_relative(m, 0, 0, rel, 6, &err),
                 SCM_ERR_NOT_FINITE, "corner (p, v) (3)", "zone {o,p,q} x {u,v}");
    expect_error(&err, scm_model_set_zone_relative(m, 0, 4, rel, 6, &err),
                 SCM_ERR_OUT_OF_RANGE, "zone 4");
    dx[7] = 1.0; /* dx(1, 1) */
    expect_error(&err, scm_model_set_zone_differences(m, 1, 0, dx, 36, &err),
                 SCM_ERR_INVALID_ARGUMENT, "dx((o, v), (o, v)) is 1", "must be 0");
    dx[7] = 0.0;
    dx[8] = INFINITY;
    expect_error(&err, scm_model_set_zone_differences(m, 1, 0, dx, 36, &err),
                 SCM_ERR_NOT_FINITE, "dx((o, v), (p, u))");
    expect_error(&err, scm_model_set_zone_differences(m, 1, 0, dx, 35, &err), SCM_ERR_SIZE,
                 "36 differences");
    expect_error(&err, scm_model_get_zone_relative(m, 0, 0, got, 4, NULL, &err),
                 SCM_ERR_SIZE, "6 values");
    /* A mode change drops the parameter's data. */
    expect_ok(scm_model_set_param_mode(m, 0, SCM_PARAM_NON_CONSERVATIVE, NULL));
    expect_ok(scm_model_data_zones(m, 0, NULL, 0, &count, NULL));
    assert_int_equal(count, 0);

    expect_ok(scm_instance_create(NULL, m, &inst, NULL));
    assert_ptr_equal(scm_instance_model(inst), m);
    expect_error(&err, scm_instance_set_actual(inst, 0, NAN, &err), SCM_ERR_NOT_FINITE,
                 "'a'");
    expect_ok(scm_model_set_param_mode(m, 0, SCM_PARAM_CONSERVATIVE, NULL));
    expect_error(&err, scm_instance_set_actual(inst, 0, 1.0, &err),
                 SCM_ERR_INVALID_ARGUMENT, "'a' is conservative");
    expect_error(&err, scm_instance_get_actual(inst, 5, got, &err), SCM_ERR_OUT_OF_RANGE,
                 "parameter 5");
    expect_error(&err, scm_instance_eval(inst, got, 3, &err), SCM_ERR_SIZE, "2 parameters");
    expect_ok(scm_state_create(NULL, other, &foreign, NULL));
    expect_error(&err, scm_instance_move(inst, foreign, &err), SCM_ERR_MISMATCH,
                 "another space");
    {
        scm_tugger *t = NULL;
        const size_t dup[] = {1, 1};
        const double goal[] = {0, 0}, nan_goal[] = {NAN, 0};
        double before, after;
        expect_ok(scm_tugger_create(NULL, sp, 2, &t, NULL));
        expect_error(&err, scm_instance_tug(inst, t, dup, 2, goal, NULL, NULL, NULL, &err),
                     SCM_ERR_INVALID_ARGUMENT, "tugged twice");
        expect_ok(scm_instance_get_actual(inst, 1, &before, NULL));
        expect_error(&err, scm_instance_tug(inst, t, dup, 1, nan_goal, NULL, NULL, NULL,
                                            &err),
                     SCM_ERR_NOT_FINITE, "goal[0]");
        expect_ok(scm_instance_get_actual(inst, 1, &after, NULL));
        assert_true(before == after);
        scm_tugger_destroy(t);
    }
    scm_state_destroy(foreign);
    scm_instance_destroy(inst);
    scm_model_destroy(m);
    scm_space_destroy(other);
    scm_space_destroy(sp);
}

static void allocation_failures(void **unused)
{
    scm_space *sp = s1xs2();
    static const char *const params[] = {"a"};
    const double rel[6] = {1, 2, 3, 4, 5, 6};
    long fail_at;
    int done = 0;
    (void)unused;
    for (fail_at = 0; !done; fail_at++) {
        test_allocator t;
        scm_model_def def = scm_model_default_def();
        scm_model *m = NULL;
        scm_instance *inst = NULL;
        scm_error err;
        scm_status st;
        int stored = 0;
        test_allocator_init(&t, fail_at);
        def.allocator = &t.hooks;
        st = scm_model_create(&def, sp, 1, params, &m, &err);
        if (st == SCM_OK)
            st = scm_model_set_param_mode(m, 0, SCM_PARAM_SEMI_CONSERVATIVE, &err);
        if (st == SCM_OK)
            st = scm_model_set_zone_relative(m, 0, 0, rel, 6, &err);
        stored = st == SCM_OK;
        if (st == SCM_OK)
            st = scm_instance_create(NULL, m, &inst, &err);
        if (st == SCM_OK) {
            done = 1;
        } else {
            expect_error(&err, st, SCM_ERR_NO_MEMORY, "out of memory");
            if (m != NULL && !stored) {
                size_t count;
                expect_ok(scm_model_data_zones(m, 0, NULL, 0, &count, NULL));
                assert_int_equal(count, 0);
            }
        }
        scm_instance_destroy(inst);
        scm_model_destroy(m);
        assert_int_equal(t.allocs, t.frees);
    }
    scm_space_destroy(sp);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_wheel),
        cmocka_unit_test(map_gives_the_zones_relative_values),
        cmocka_unit_test(instance_starts_at_the_given_state),
        cmocka_unit_test(tugging_the_wheel),
        cmocka_unit_test(paper_walk_and_crawl),
        cmocka_unit_test(vertex_to_vertex_adds_dx),
        cmocka_unit_test(antisymmetric_paths_do_not_depend_on_steps),
        cmocka_unit_test(conservative_differences_equal_semi_conservative),
        cmocka_unit_test(instance_jacobian_matches_finite_differences),
        cmocka_unit_test(long_mixed_session_stays_finite),
        cmocka_unit_test(zone_data_modes_and_errors),
        cmocka_unit_test(allocation_failures),
    };
    return cmocka_run_group_tests_name("hysteresis", tests, NULL, NULL);
}
