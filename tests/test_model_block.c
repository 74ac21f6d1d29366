/* test_model_block.c: a zone's block of corner values (model_block.c), the
 * fast path of scm_tugger_tug_params, against the zone kernels it stands in
 * for -- scm__model_eval_zone and scm__model_jacobian_zone, each checked
 * against brute force in test_model.c. White-box: links the static library
 * for its internal functions. */
#include "support.h"

#include <math.h>
#include <string.h>

#include "model.h"
#include "space.h"

static scm_space *edges(size_t k)
{
    scm_complex *f[SCM_MAX_FACTORS];
    size_t i;
    for (i = 0; i < k; i++)
        f[i] = make_complex("a b", "a b");
    return make_space(k, f);
}

static scm_model *random_model(test_rng *rng, scm_space *sp, size_t P)
{
    char names[8][4];
    const char *ptrs[8];
    scm_model *m = NULL;
    size_t i, V = scm_space_vertex_count(sp);
    double *configs = test_malloc(V * P * sizeof(double));
    for (i = 0; i < P; i++) {
        snprintf(names[i], sizeof names[i], "p%zu", i);
        ptrs[i] = names[i];
    }
    expect_ok(scm_model_create(NULL, sp, P, ptrs, &m, NULL));
    for (i = 0; i < V * P; i++)
        configs[i] = rng_uniform(rng) * 10.0 - 5.0;
    expect_ok(scm_model_set_vertices(m, configs, V * P, NULL));
    test_free(configs);
    return m;
}

/* Gives a semi-conservative parameter relative values of its own in s's
 * zone, so that the block gathers them instead of the configurations. */
static void own_relative_values(test_rng *rng, scm_model *m, size_t param,
                                const scm_state *s)
{
    size_t zone = scm_state_zone(s), c;
    size_t n = scm_space_zone_corner_count(scm_state_space(s), zone);
    double values[4096];
    assert_true(n <= sizeof values / sizeof values[0]);
    for (c = 0; c < n; c++)
        values[c] = rng_uniform(rng) * 4.0 - 2.0;
    expect_ok(scm_model_set_zone_relative(m, param, zone, values, n, NULL));
}

/* Moves s to other weights in the simplices it is in: the same zone. */
static void reweigh(test_rng *rng, scm_state *s)
{
    scm_space *sp = scm_state_space(s);
    size_t f, j;
    for (f = 0; f < scm_space_factor_count(sp); f++) {
        size_t simplex = scm_state_factor_simplex(s, f);
        size_t n = scm_complex_simplex_size(scm_space_factor(sp, f), simplex);
        double w[SCM_MAX_SIMPLEX_SIZE], sum = 0.0;
        for (j = 0; j < n; j++)
            sum += (w[j] = rng_below(rng, 5) == 0 ? 0.0 : 0.05 + rng_uniform(rng));
        if (sum == 0.0)
            sum = w[0] = 1.0;
        for (j = 0; j < n; j++)
            w[j] /= sum;
        expect_ok(scm_state_set_factor(s, f, simplex, w, n, NULL));
    }
}

static void expect_block_matches(scm__zone_block *b, const scm_model *m,
                                 const scm_state *s, const size_t *params, size_t n,
                                 int with_jacobian)
{
    double values[8], want[8], jac[8 * 64], want_jac[8 * 64];
    size_t i, W = scm_state_zone_weight_count(s);
    assert_true(n * W <= sizeof jac / sizeof jac[0]);
    scm__zone_block_eval(b, s, values, with_jacobian ? jac : NULL);
    scm__model_eval_zone(m, s, params, n, want);
    for (i = 0; i < n; i++)
        assert_near(values[i], want[i], 1e-12);
    if (!with_jacobian)
        return;
    scm__model_jacobian_zone(m, s, params, n, want_jac);
    for (i = 0; i < n * W; i++)
        assert_near(jac[i], want_jac[i], 1e-12);
}

/* Random spaces of 1 to 6 factors (simplices of 1 to 4 symbols), random
 * rows in random order (or all, params NULL), relative values of a zone's
 * own in half the rounds; each round moves the state within its zone (the
 * block reuses its gather, and its contraction when the weights are the
 * same) and to other zones (it gathers again), values with and without the
 * Jacobian. */
static void block_matches_zone_kernels(void **unused)
{
    test_rng rng = {41};
    int round;
    (void)unused;
    for (round = 0; round < 300; round++) {
        scm_complex *f[6];
        size_t k = 1 + rng_below(&rng, 6), P = 1 + rng_below(&rng, 6), i, n, trial;
        size_t params[6], *rows = params, need;
        scm_space *sp;
        scm_model *m;
        scm_state *s = NULL;
        scm__zone_block b;
        size_t indices[SCM__ZONE_BLOCK_INDICES(6)];
        double *mem;
        for (i = 0; i < k; i++)
            f[i] = random_complex(&rng, 5, 4);
        sp = make_space(k, f);
        m = random_model(&rng, sp, P);
        for (i = 0; i < P; i++)
            params[i] = i;
        for (i = P; i-- > 1;) { /* shuffled */
            size_t j = rng_below(&rng, i + 1), t = params[i];
            params[i] = params[j];
            params[j] = t;
        }
        n = 1 + rng_below(&rng, P);
        if (rng_below(&rng, 4) == 0) {
            rows = NULL;
            n = P;
        }
        need = scm__zone_block_doubles(sp, n);
        assert_true(need > 0); /* at most 4^6 corners */
        mem = test_malloc(need * sizeof(double));
        scm__zone_block_init(&b, m, rows, n, mem, indices);
        expect_ok(scm_state_create(NULL, sp, &s, NULL));
        random_state(&rng, s);
        if (round % 2 == 1) {
            size_t semi = rows ? rows[0] : 0;
            expect_ok(scm_model_set_param_mode(m, semi, SCM_PARAM_SEMI_CONSERVATIVE, NULL));
            own_relative_values(&rng, m, semi, s);
        }
        for (trial = 0; trial < 12; trial++) {
            if (trial % 3 == 0)
                random_state(&rng, s);
            else if (trial % 3 == 1)
                reweigh(&rng, s);
            expect_block_matches(&b, m, s, rows, n, trial % 4 != 3);
            expect_block_matches(&b, m, s, rows, n, 1); /* the same weights again */
        }
        test_free(mem);
        scm_state_destroy(s);
        scm_model_destroy(m);
        scm_space_destroy(sp);
    }
}

/* What a block needs: the largest zone's corners per row, its levels per
 * row, the prefix weights and the zone's weights; none past the cap, where
 * tugs walk the zone instead. */
static void block_size(void **unused)
{
    scm_space *sp = edges(12);
    scm_complex *tet[9];
    size_t i;
    (void)unused;
    /* 4096 corners x 2, levels 1 + 2 + ... + 2048 per row, 4095 prefixes, 24. */
    assert_int_equal(scm__zone_block_doubles(sp, 2), 4096 * 2 + 4095 * 2 + 4095 + 24);
    assert_int_equal(scm__zone_block_doubles(sp, 64), 0);
    scm_space_destroy(sp);
    for (i = 0; i < 9; i++) {
        size_t sizes[] = {4};
        const size_t syms[] = {0, 1, 2, 3};
        const char *names[] = {"a", "b", "c", "d"};
        tet[i] = NULL;
        expect_ok(scm_complex_create(NULL, 4, names, 1, sizes, syms, &tet[i], NULL));
    }
    sp = make_space(9, tet); /* 4^9 corners */
    assert_int_equal(scm__zone_block_doubles(sp, 1), 0);
    scm_space_destroy(sp);
}

/* The same tugs through a block (a tugger of 2 rows) and through the zone
 * kernels (a tugger of 2048 rows, whose block would pass the cap), on 6
 * edges and on S1 x S2 x a triangle: the same stops, states and residuals
 * to rounding. */
static void tugs_agree_with_and_without_block(void **unused)
{
    test_rng rng = {5};
    int space_kind;
    (void)unused;
    for (space_kind = 0; space_kind < 2; space_kind++) {
        scm_complex *f[3];
        scm_space *sp;
        scm_model *m;
        scm_tugger *fast = NULL, *walk = NULL;
        scm_state *a = NULL, *b = NULL;
        size_t call, rows[2] = {1, 0};
        if (space_kind == 0) {
            sp = edges(6);
        } else {
            f[0] = make_s1();
            f[1] = make_s2();
            f[2] = make_complex("a b c", "a b|b c");
            sp = make_space(3, f);
        }
        m = random_model(&rng, sp, 3);
        expect_ok(scm_tugger_create(NULL, sp, 2, &fast, NULL));
        expect_ok(scm_tugger_create(NULL, sp, 2048, &walk, NULL));
        expect_ok(scm_state_create(NULL, sp, &a, NULL));
        expect_ok(scm_state_create(NULL, sp, &b, NULL));
        for (call = 0; call < 40; call++) {
            scm_tug_report ra = scm_tug_report_init(), rb = scm_tug_report_init();
            double goal[2], wa[64], wb[64], at[3];
            size_t i, W = scm_space_symbol_count(sp);
            if (call % 8 == 0)
                random_state(&rng, a);
            expect_ok(scm_state_copy(b, a, NULL));
            expect_ok(scm_model_eval(m, a, at, 3, NULL));
            goal[0] = at[1] + rng_uniform(&rng) - 0.5;
            goal[1] = at[0] + rng_uniform(&rng) - 0.5;
            expect_ok(scm_tugger_tug_params(fast, a, m, rows, 2, goal, NULL, NULL, &ra,
                                            NULL));
            expect_ok(scm_tugger_tug_params(walk, b, m, rows, 2, goal, NULL, NULL, &rb,
                                            NULL));
            assert_int_equal(ra.stop, rb.stop);
            assert_near(ra.residual_after, rb.residual_after, 1e-9);
            expect_ok(scm_state_get_weights(a, wa, W, NULL));
            expect_ok(scm_state_get_weights(b, wb, W, NULL));
            for (i = 0; i < W; i++)
                assert_near(wa[i], wb[i], 1e-7);
        }
        scm_state_destroy(a);
        scm_state_destroy(b);
        scm_tugger_destroy(fast);
        scm_tugger_destroy(walk);
        scm_model_destroy(m);
        scm_space_destroy(sp);
    }
}

/* A tug of model's rows from `from` to goal, by tugger and by a fresh
 * tugger (no block kept from earlier calls): the same weights. */
static void expect_as_fresh(scm_tugger *tugger, const scm_model *m, const size_t *rows,
                            const scm_state *from, const double *goal)
{
    scm_space *sp = scm_model_space(m);
    scm_tugger *fresh = NULL;
    scm_state *a = NULL, *b = NULL;
    double wa[64], wb[64];
    size_t i, W = scm_space_symbol_count(sp);
    expect_ok(scm_tugger_create(NULL, sp, 2, &fresh, NULL));
    expect_ok(scm_state_clone(from, &a, NULL));
    expect_ok(scm_state_clone(from, &b, NULL));
    expect_ok(scm_tugger_tug_params(tugger, a, m, rows, 2, goal, NULL, NULL, NULL, NULL));
    expect_ok(scm_tugger_tug_params(fresh, b, m, rows, 2, goal, NULL, NULL, NULL, NULL));
    expect_ok(scm_state_get_weights(a, wa, W, NULL));
    expect_ok(scm_state_get_weights(b, wb, W, NULL));
    for (i = 0; i < W; i++)
        assert_true(wa[i] == wb[i]);
    scm_state_destroy(a);
    scm_state_destroy(b);
    scm_tugger_destroy(fresh);
}

/* A tugger keeps its block between calls for the same parameters of the
 * same model: every change that moves what they evaluate to -- vertex
 * configurations one at a time or all, a parameter's mode, a zone's
 * relative values set or cleared, other rows, another model where the old
 * one was (destroyed, a new one made) -- makes the next call gather again:
 * each tug lands where a fresh tugger's does, to the bit. */
static void kept_block_follows_model_changes(void **unused)
{
    test_rng rng = {17};
    scm_space *sp = edges(4);
    scm_model *m = random_model(&rng, sp, 3);
    scm_tugger *tugger = NULL;
    scm_state *s = NULL;
    size_t rows[2] = {0, 1}, swapped[2] = {1, 2}, symbols[4] = {0, 1, 1, 0};
    double goal[2] = {0.3, -0.2}, config[3] = {4.0, -4.0, 2.5}, values[16];
    double *all = test_malloc(16 * 3 * sizeof(double));
    size_t i, zone;
    (void)unused;
    expect_ok(scm_tugger_create(NULL, sp, 2, &tugger, NULL));
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    random_state(&rng, s);
    zone = scm_state_zone(s);
    expect_as_fresh(tugger, m, rows, s, goal);
    expect_as_fresh(tugger, m, rows, s, goal); /* the kept block */
    expect_ok(scm_model_set_vertex(m, symbols, 4, config, 3, NULL));
    expect_as_fresh(tugger, m, rows, s, goal);
    for (i = 0; i < 16 * 3; i++)
        all[i] = rng_uniform(&rng) * 6.0 - 3.0;
    expect_ok(scm_model_set_vertices(m, all, 16 * 3, NULL));
    expect_as_fresh(tugger, m, rows, s, goal);
    expect_ok(scm_model_set_param_mode(m, 1, SCM_PARAM_SEMI_CONSERVATIVE, NULL));
    expect_as_fresh(tugger, m, rows, s, goal);
    for (i = 0; i < 16; i++)
        values[i] = rng_uniform(&rng) * 2.0 - 1.0;
    expect_ok(scm_model_set_zone_relative(m, 1, zone, values, 16, NULL));
    expect_as_fresh(tugger, m, rows, s, goal);
    expect_ok(scm_model_clear_zone_data(m, 1, zone, NULL));
    expect_as_fresh(tugger, m, rows, s, goal);
    expect_as_fresh(tugger, m, swapped, s, goal);
    scm_model_destroy(m);
    m = random_model(&rng, sp, 3); /* perhaps where the old one was */
    expect_as_fresh(tugger, m, swapped, s, goal);
    test_free(all);
    scm_state_destroy(s);
    scm_tugger_destroy(tugger);
    scm_model_destroy(m);
    scm_space_destroy(sp);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(block_matches_zone_kernels),
        cmocka_unit_test(block_size),
        cmocka_unit_test(tugs_agree_with_and_without_block),
        cmocka_unit_test(kept_block_follows_model_changes),
    };
    return cmocka_run_group_tests_name("model_block", tests, NULL, NULL);
}
