/* test_model.c: the multilinear re-parameterization map (section 2.4). */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static scm_space *make_s1xs2(void)
{
    scm_complex *f[2];
    f[0] = make_s1();
    f[1] = make_s2();
    return make_space(2, f);
}

/* Brute force: the sum over every vertex of the space of lambda(v) x[v],
 * from dense weights; independent of the library's zone walk. */
static void brute_eval(const scm_space *sp, const double *configs, size_t P,
                       const double *dense, double *out)
{
    size_t v, p, i, k = scm_space_factor_count(sp), sym[SCM_MAX_FACTORS];
    memset(out, 0, P * sizeof(double));
    for (v = 0; v < scm_space_vertex_count(sp); v++) {
        double w = 1.0;
        expect_ok(scm_space_vertex_symbols(sp, v, sym, k, NULL));
        for (i = 0; i < k; i++)
            w *= dense[scm_space_symbol_offset(sp, i) + sym[i]];
        for (p = 0; p < P; p++)
            out[p] += w * configs[v * P + p];
    }
}

static const char *const xy_names[] = {"x", "y"};

static void paper_formula(void **unused)
{
    scm_space *sp = make_s1xs2();
    scm_model *m = NULL;
    scm_state *s = NULL;
    const double l1[] = {0.25, 0.5, 0.25, 0.0}, l2[] = {3.0 / 7.0, 4.0 / 7.0, 0.0};
    double dense[7], x[12][2], out[2];
    size_t a, b;
    (void)unused;
    expect_ok(scm_model_create(NULL, sp, 2, xy_names, &m, NULL));
    for (a = 0; a < 4; a++)
        for (b = 0; b < 3; b++) {
            size_t tuple[2];
            double config[2];
            tuple[0] = a;
            tuple[1] = b;
            config[0] = 10.0 * (double)a + (double)b;
            config[1] = (double)(a * a) - 2.0 * (double)b * (double)a;
            x[a * 3 + b][0] = config[0];
            x[a * 3 + b][1] = config[1];
            expect_ok(scm_model_set_vertex(m, tuple, 2, config, 2, NULL));
        }
    memcpy(dense, l1, sizeof l1);
    memcpy(dense + 4, l2, sizeof l2);
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    expect_ok(scm_state_set_weights(s, dense, 7, NULL));
    expect_ok(scm_model_eval(m, s, out, 2, NULL));
    {
        /* x' = sum_a sum_b l1[a] l2[b] x[a][b], written out as in the paper. */
        double want0 = 0.0, want1 = 0.0;
        for (a = 0; a < 4; a++)
            for (b = 0; b < 3; b++) {
                want0 += l1[a] * l2[b] * x[a * 3 + b][0];
                want1 += l1[a] * l2[b] * x[a * 3 + b][1];
            }
        assert_near(out[0], want0, 1e-12);
        assert_near(out[1], want1, 1e-12);
    }
    /* At every vertex the map gives that vertex's configuration exactly. */
    for (a = 0; a < 12; a++) {
        expect_ok(scm_state_set_vertex_index(s, a, NULL));
        expect_ok(scm_model_eval(m, s, out, 2, NULL));
        assert_true(out[0] == x[a][0] && out[1] == x[a][1]);
    }
    scm_state_destroy(s);
    scm_model_destroy(m);
    scm_space_destroy(sp);
}

/* Random models on 1 to 4 factors: the zone walk equals the brute force. */
static void random_models_match_brute_force(void **unused)
{
    test_rng rng = {4242};
    int round;
    (void)unused;
    for (round = 0; round < 200; round++) {
        scm_complex *f[4];
        size_t k = 1 + rng_below(&rng, 4), i, P = 1 + rng_below(&rng, 5), V, trial;
        scm_space *sp;
        scm_model *m = NULL;
        scm_state *s = NULL;
        char pname[5][4];
        const char *pnames[5];
        double *configs, dense[64], out[5], want[5];
        for (i = 0; i < k; i++)
            f[i] = random_complex(&rng, 5, 3);
        sp = make_space(k, f);
        for (i = 0; i < P; i++) {
            snprintf(pname[i], sizeof pname[i], "p%zu", i);
            pnames[i] = pname[i];
        }
        expect_ok(scm_model_create(NULL, sp, P, pnames, &m, NULL));
        V = scm_space_vertex_count(sp);
        configs = test_malloc(V * P * sizeof(double));
        for (i = 0; i < V * P; i++)
            configs[i] = rng_uniform(&rng) * 200.0 - 100.0;
        expect_ok(scm_model_set_vertices(m, configs, V * P, NULL));
        expect_ok(scm_state_create(NULL, sp, &s, NULL));
        for (trial = 0; trial < 10; trial++) {
            random_state(&rng, s);
            expect_ok(scm_state_get_weights(s, dense, scm_space_symbol_count(sp), NULL));
            expect_ok(scm_model_eval(m, s, out, P, NULL));
            brute_eval(sp, configs, P, dense, want);
            for (i = 0; i < P; i++)
                assert_near(out[i], want[i], 1e-10);
        }
        test_free(configs);
        scm_state_destroy(s);
        scm_model_destroy(m);
        scm_space_destroy(sp);
    }
}

/* The Jacobian against central differences of the brute-force map (exact
 * for a multilinear map, up to rounding), and against differences of the
 * library's own map along directions that stay in the simplex. */
/* The Jacobian's two ways, against each other: a few rows go depth first
 * through the zone's corners (each subtree's value once), many rows corner
 * by corner (prefix and suffix products); a row alone and the same row
 * among 24 agree to rounding, on random complexes and states that visit
 * faces and vertices (zero weights). */
static void jacobian_tree_matches_corner_walk(void **unused)
{
    test_rng rng = {7};
    int round;
    (void)unused;
    for (round = 0; round < 100; round++) {
        enum { P = 24 };
        scm_complex *f[4];
        size_t k = 1 + rng_below(&rng, 4), i, r, V, W;
        scm_space *sp;
        scm_model *m = NULL;
        scm_state *s = NULL;
        char pn[P][8];
        const char *pnames[P];
        double *configs, all[P * 64], one[64];
        for (i = 0; i < P; i++) {
            snprintf(pn[i], sizeof pn[i], "p%zu", i);
            pnames[i] = pn[i];
        }
        for (i = 0; i < k; i++)
            f[i] = random_complex(&rng, 5, 3);
        sp = make_space(k, f);
        expect_ok(scm_model_create(NULL, sp, P, pnames, &m, NULL));
        V = scm_space_vertex_count(sp);
        configs = test_malloc(V * P * sizeof(double));
        for (i = 0; i < V * P; i++)
            configs[i] = rng_uniform(&rng) * 10.0 - 5.0;
        expect_ok(scm_model_set_vertices(m, configs, V * P, NULL));
        expect_ok(scm_state_create(NULL, sp, &s, NULL));
        random_state(&rng, s);
        W = scm_state_zone_weight_count(s);
        if (P * W <= sizeof all / sizeof all[0]) {
            expect_ok(scm_model_jacobian(m, s, NULL, P, all, P * W, NULL));
            for (r = 0; r < P; r++) {
                expect_ok(scm_model_jacobian(m, s, &r, 1, one, W, NULL));
                for (i = 0; i < W; i++)
                    assert_near(one[i], all[r * W + i], 1e-12);
            }
        }
        test_free(configs);
        scm_state_destroy(s);
        scm_model_destroy(m);
        scm_space_destroy(sp); /* make_space dropped the complexes */
    }
}

static void jacobian_matches_finite_differences(void **unused)
{
    test_rng rng = {99};
    int round;
    (void)unused;
    for (round = 0; round < 150; round++) {
        scm_complex *f[4];
        size_t k = 1 + rng_below(&rng, 4), i, j, P = 1 + rng_below(&rng, 4), V, W;
        size_t params[3], m_rows;
        scm_space *sp;
        scm_model *m = NULL;
        scm_state *s = NULL, *moved = NULL;
        const char *pnames[] = {"a", "b", "c", "d"};
        double *configs, dense[64], jac[3 * 64], plus[4], minus[4], x0[3], x1[3];
        for (i = 0; i < k; i++)
            f[i] = random_complex(&rng, 5, 3);
        sp = make_space(k, f);
        expect_ok(scm_model_create(NULL, sp, P, pnames, &m, NULL));
        V = scm_space_vertex_count(sp);
        configs = test_malloc(V * P * sizeof(double));
        for (i = 0; i < V * P; i++)
            configs[i] = rng_uniform(&rng) * 10.0 - 5.0;
        expect_ok(scm_model_set_vertices(m, configs, V * P, NULL));
        expect_ok(scm_state_create(NULL, sp, &s, NULL));
        random_state(&rng, s);
        expect_ok(scm_state_get_weights(s, dense, scm_space_symbol_count(sp), NULL));
        m_rows = 1 + rng_below(&rng, 3);
        for (i = 0; i < m_rows; i++)
            params[i] = rng_below(&rng, P);
        W = scm_state_zone_weight_count(s);
        expect_ok(scm_model_jacobian(m, s, params, m_rows, jac, m_rows * W, NULL));

        /* Column by column: factor f's owning-simplex symbol j. */
        {
            size_t col = 0, fct;
            const double h = 1e-6;
            for (fct = 0; fct < k; fct++) {
                size_t size, off = scm_space_symbol_offset(sp, fct);
                const size_t *syms = scm_complex_simplex_symbols(
                    scm_space_factor(sp, fct), scm_state_factor_simplex(s, fct), &size);
                for (j = 0; j < size; j++, col++) {
                    double saved = dense[off + syms[j]];
                    dense[off + syms[j]] = saved + h;
                    brute_eval(sp, configs, P, dense, plus);
                    dense[off + syms[j]] = saved - h;
                    brute_eval(sp, configs, P, dense, minus);
                    dense[off + syms[j]] = saved;
                    for (i = 0; i < m_rows; i++)
                        assert_near(jac[i * W + col],
                                            (plus[params[i]] - minus[params[i]]) / (2 * h),
                                            1e-6);
                }
            }
        }

        /* A feasible direction in factor 0: move t of weight between two
         * symbols of its simplex; J . d predicts the change. */
        {
            size_t size, a, b;
            const double *w = scm_state_simplex_weights(s, 0, &size);
            double moved_w[SCM_MAX_SIMPLEX_SIZE], t = 1e-7;
            if (size >= 2) {
                a = rng_below(&rng, size);
                b = (a + 1) % size;
                memcpy(moved_w, w, size * sizeof(double));
                if (moved_w[b] < t) { /* keep it inside */
                    size_t tmp = a;
                    a = b;
                    b = tmp;
                }
                if (moved_w[b] >= t) {
                    moved_w[a] += t;
                    moved_w[b] -= t;
                    expect_ok(scm_state_clone(s, &moved, NULL));
                    expect_ok(scm_state_set_factor(moved, 0, scm_state_factor_simplex(s, 0),
                                                   moved_w, size, NULL));
                    expect_ok(scm_model_eval_subset(m, s, params, m_rows, x0, NULL));
                    expect_ok(scm_model_eval_subset(m, moved, params, m_rows, x1, NULL));
                    for (i = 0; i < m_rows; i++)
                        assert_near((x1[i] - x0[i]) / t,
                                            jac[i * W + a] - jac[i * W + b], 1e-5);
                    scm_state_destroy(moved);
                }
            }
        }
        test_free(configs);
        scm_state_destroy(s);
        scm_model_destroy(m);
        scm_space_destroy(sp);
    }
}

static void subset_and_jacobian_of_all(void **unused)
{
    scm_space *sp = make_s1xs2();
    scm_model *m = NULL;
    scm_state *s = NULL;
    const char *names[] = {"x", "y", "hue"};
    const size_t params[] = {2, 0, 2};
    double configs[36], full[3], sub[3], jac_all[3 * 5], jac_sub[3 * 5];
    const double dense[] = {0.2, 0.3, 0.5, 0.0, 0.0, 0.6, 0.4};
    size_t i, c;
    (void)unused;
    for (i = 0; i < 36; i++)
        configs[i] = (double)((i * 7919) % 101) - 50.0;
    expect_ok(scm_model_create(NULL, sp, 3, names, &m, NULL));
    expect_ok(scm_model_set_vertices(m, configs, 36, NULL));
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    expect_ok(scm_state_set_weights(s, dense, 7, NULL));
    assert_int_equal(scm_state_zone(s), 1); /* triangle x {v,w} */
    expect_ok(scm_model_eval(m, s, full, 3, NULL));
    expect_ok(scm_model_eval_subset(m, s, params, 3, sub, NULL));
    assert_true(sub[0] == full[2] && sub[1] == full[0] && sub[2] == full[2]);
    expect_ok(scm_model_jacobian(m, s, NULL, 3, jac_all, 15, NULL));
    expect_ok(scm_model_jacobian(m, s, params, 3, jac_sub, 15, NULL));
    for (c = 0; c < 5; c++) {
        assert_true(jac_sub[0 * 5 + c] == jac_all[2 * 5 + c]);
        assert_true(jac_sub[1 * 5 + c] == jac_all[0 * 5 + c]);
    }
    scm_state_destroy(s);
    scm_model_destroy(m);
    scm_space_destroy(sp);
}

static void discrete_zone_values(void **unused)
{
    scm_space *sp = make_s1xs2();
    scm_model_def def = scm_model_default_def();
    scm_model *m = NULL;
    scm_state *s = NULL;
    scm_error err;
    const int32_t order_default[] = {0, 1, 2}, order_back[] = {2, 1, 0};
    int32_t got[3];
    const size_t zone_tuple[] = {1, 1};
    size_t zone;
    (void)unused;
    def.discrete_count = 3;
    expect_ok(scm_model_create(&def, sp, 2, xy_names, &m, NULL));
    assert_int_equal(scm_model_discrete_count(m), 3);
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    expect_ok(scm_model_discrete(m, s, got, 3, NULL));
    assert_true(got[0] == 0 && got[1] == 0 && got[2] == 0);
    expect_ok(scm_model_set_discrete_default(m, order_default, 3, NULL));
    expect_ok(scm_space_zone_index(sp, zone_tuple, 2, &zone, NULL));
    expect_ok(scm_model_set_zone_discrete(m, zone, order_back, 3, NULL));
    expect_ok(scm_model_set_zone_discrete(m, 0, order_default, 3, NULL));
    expect_ok(scm_model_set_zone_discrete(m, 0, order_back, 3, NULL)); /* replaces */
    expect_ok(scm_model_clear_zone_discrete(m, 0, NULL));
    expect_ok(scm_model_clear_zone_discrete(m, 2, NULL)); /* had none: no-op */
    expect_ok(scm_model_discrete(m, s, got, 3, NULL)); /* zone 0: default */
    assert_memory_equal(got, order_default, sizeof got);
    expect_ok(scm_state_set_vertex_index(s, 3 * 3 + 2, NULL)); /* (r, w): zone 3 */
    assert_int_equal(scm_state_zone(s), zone);
    expect_ok(scm_model_discrete(m, s, got, 3, NULL));
    assert_memory_equal(got, order_back, sizeof got);

    expect_error(&err, scm_model_set_zone_discrete(m, 4, order_back, 3, &err),
                 SCM_ERR_OUT_OF_RANGE, "zone 4");
    expect_error(&err, scm_model_set_zone_discrete(m, 1, order_back, 2, &err), SCM_ERR_SIZE,
                 "3 discrete values");
    expect_error(&err, scm_model_zone_discrete(m, 9, got, 3, &err), SCM_ERR_OUT_OF_RANGE,
                 "zone 9");
    expect_error(&err, scm_model_clear_zone_discrete(m, 9, &err), SCM_ERR_OUT_OF_RANGE,
                 "zone 9");
    expect_error(&err, scm_model_set_discrete_default(m, NULL, 3, &err),
                 SCM_ERR_INVALID_ARGUMENT, "values");
    scm_state_destroy(s);
    scm_model_destroy(m);
    scm_space_destroy(sp);
}

static void many_zone_values(void **unused)
{
    /* A chain of 40 edges x a chain of 40 edges: 1600 zones, filled in a
     * scrambled order so the sorted table grows and shifts. */
    char names[41][8], simp_names[80][8];
    const char *sym[41], *members[80];
    size_t sizes[40], i, z;
    scm_complex *chain = NULL, *f[2];
    scm_space *sp;
    scm_model_def def = scm_model_default_def();
    scm_model *m = NULL;
    (void)unused;
    for (i = 0; i <= 40; i++) {
        snprintf(names[i], sizeof names[i], "c%zu", i);
        sym[i] = names[i];
    }
    for (i = 0; i < 40; i++) {
        sizes[i] = 2;
        memcpy(simp_names[2 * i], names[i], sizeof names[i]);
        memcpy(simp_names[2 * i + 1], names[i + 1], sizeof names[i]);
        members[2 * i] = simp_names[2 * i];
        members[2 * i + 1] = simp_names[2 * i + 1];
    }
    expect_ok(scm_complex_create_named(NULL, 41, sym, 40, sizes, members, &chain, NULL));
    f[0] = chain;
    f[1] = scm_complex_reference(chain);
    sp = make_space(2, f);
    def.discrete_count = 1;
    expect_ok(scm_model_create(&def, sp, 1, xy_names, &m, NULL));
    for (i = 0; i < 1600; i++) {
        int32_t v;
        z = (i * 977) % 1600;
        v = (int32_t)z * 3;
        expect_ok(scm_model_set_zone_discrete(m, z, &v, 1, NULL));
    }
    for (z = 0; z < 1600; z++) {
        int32_t v;
        expect_ok(scm_model_zone_discrete(m, z, &v, 1, NULL));
        assert_int_equal(v, (int32_t)z * 3);
    }
    scm_model_destroy(m);
    scm_space_destroy(sp);
}

static void vertex_io_and_errors(void **unused)
{
    scm_space *sp = make_s1xs2();
    scm_space *sp2 = make_s1xs2();
    scm_model *m = NULL;
    scm_state *s = NULL, *foreign = NULL;
    scm_error err;
    const char *qv[] = {"q", "v"};
    const char *bad_sym[] = {"q", "nope"};
    const char *dup[] = {"x", "x"};
    const double config[] = {1.5, -2.5}, nan_config[] = {1.0, NAN};
    double got[2], all[24], jac[10], big[24];
    size_t tuple[] = {1, 2}, params[] = {0, 2}, v;
    (void)unused;
    expect_error(&err, scm_model_create(NULL, sp, 2, dup, &m, &err), SCM_ERR_INVALID_ARGUMENT,
                 "parameters 0 and 1", "'x'");
    expect_error(&err, scm_model_create(NULL, sp, 0, xy_names, &m, &err),
                 SCM_ERR_INVALID_ARGUMENT, "at least one parameter");
    expect_ok(scm_model_create(NULL, sp, 2, xy_names, &m, NULL));
    assert_int_equal(scm_model_param_count(m), 2);
    assert_string_equal(scm_model_param_name(m, 1), "y");
    assert_null(scm_model_param_name(m, 2));
    assert_ptr_equal(scm_model_space(m), sp);
    expect_ok(scm_model_param_index(m, "y", &v, NULL));
    assert_int_equal(v, 1);
    expect_error(&err, scm_model_param_index(m, "z", &v, &err), SCM_ERR_UNKNOWN_NAME, "'z'");

    expect_ok(scm_model_set_vertex_named(m, qv, 2, config, 2, NULL));
    expect_ok(scm_model_get_vertex(m, 2 * 3 + 1, got, 2, NULL));
    assert_true(got[0] == 1.5 && got[1] == -2.5);
    expect_error(&err, scm_model_set_vertex(m, tuple, 2, nan_config, 2, &err),
                 SCM_ERR_NOT_FINITE, "vertex (p, w) (5)", "parameter 'y'");
    expect_error(&err, scm_model_set_vertex(m, tuple, 2, config, 3, &err), SCM_ERR_SIZE,
                 "2 parameters");
    expect_error(&err, scm_model_set_vertex_named(m, bad_sym, 2, config, 2, &err),
                 SCM_ERR_UNKNOWN_NAME, "'nope'");
    expect_ok(scm_model_get_vertices(m, all, 24, NULL));
    memcpy(big, all, sizeof big);
    big[23] = INFINITY;
    expect_error(&err, scm_model_set_vertices(m, big, 24, &err), SCM_ERR_NOT_FINITE,
                 "vertex (r, w) (11)", "parameter 'y'");
    expect_error(&err, scm_model_set_vertices(m, big, 23, &err), SCM_ERR_SIZE, "24 values");
    expect_error(&err, scm_model_get_vertex(m, 12, got, 2, &err), SCM_ERR_OUT_OF_RANGE,
                 "vertex 12");
    expect_error(&err, scm_model_get_vertices(m, all, 2, &err), SCM_ERR_SIZE, "24 values");
    {
        double again[24];
        expect_ok(scm_model_get_vertices(m, again, 24, NULL));
        assert_memory_equal(again, all, sizeof all); /* failures changed nothing */
    }

    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    expect_ok(scm_state_create(NULL, sp2, &foreign, NULL));
    expect_error(&err, scm_model_eval(m, foreign, got, 2, &err), SCM_ERR_MISMATCH,
                 "another space");
    expect_error(&err, scm_model_eval(m, s, got, 3, &err), SCM_ERR_SIZE, "2 parameters");
    expect_error(&err, scm_model_eval_subset(m, s, params, 2, got, &err),
                 SCM_ERR_OUT_OF_RANGE, "params[1] = 2");
    expect_error(&err, scm_model_jacobian(m, s, NULL, 2, jac, 9, &err), SCM_ERR_SIZE,
                 "2 rows x 5 columns");
    expect_error(&err, scm_model_jacobian(m, s, NULL, 1, jac, 5, &err), SCM_ERR_SIZE,
                 "params is NULL");
    expect_error(&err, scm_model_discrete(m, foreign, NULL, 0, &err), SCM_ERR_MISMATCH,
                 "another space");
    expect_error(&err, scm_model_eval(NULL, s, got, 2, &err), SCM_ERR_INVALID_ARGUMENT,
                 "'model'");
    scm_state_destroy(foreign);
    scm_state_destroy(s);
    scm_model_destroy(m);
    scm_space_destroy(sp2);
    scm_space_destroy(sp);
}

static void limits(void **unused)
{
    /* A space whose vertex count fits a size_t but whose corner values do
     * not: 2^40 vertices x 2^30 parameters with a 64-bit size_t, 2^20 x
     * 2^12 with a 32-bit one. */
    const int wide = sizeof(size_t) >= 8;
    const size_t factors = wide ? 40 : 20, params = (size_t)1 << (wide ? 30 : 12);
    scm_complex *edge = make_complex("a b", "a b");
    scm_complex *f[40];
    scm_space *sp;
    scm_model *m = NULL;
    scm_error err;
    size_t i;
    (void)unused;
    for (i = 0; i < factors; i++)
        f[i] = scm_complex_reference(edge);
    sp = make_space(factors, f);
    assert_non_null(sp);
    expect_error(&err, scm_model_create(NULL, sp, params, xy_names, &m, &err), SCM_ERR_LIMIT,
                 "too large");
    assert_null(m);
    scm_space_destroy(sp);
    scm_complex_destroy(edge);
}

static void allocation_failures_and_no_allocation_on_eval(void **unused)
{
    scm_space *sp = make_s1xs2();
    long fail_at;
    int done = 0;
    (void)unused;
    for (fail_at = 0; !done; fail_at++) {
        test_allocator t;
        scm_model_def def = scm_model_default_def();
        scm_state_def sdef = scm_state_default_def();
        scm_model *m = NULL;
        scm_state *s = NULL;
        scm_error err;
        scm_status st;
        int32_t v = 5;
        test_allocator_init(&t, fail_at);
        def.allocator = &t.hooks;
        def.discrete_count = 1;
        sdef.allocator = &t.hooks;
        int inserted = 0;
        st = scm_model_create(&def, sp, 2, xy_names, &m, &err);
        if (st == SCM_OK)
            st = scm_model_set_zone_discrete(m, 1, &v, 1, &err);
        inserted = st == SCM_OK;
        if (st == SCM_OK)
            st = scm_state_create(&sdef, sp, &s, &err);
        if (st == SCM_OK) {
            double out[2], jac[10];
            long before = t.allocs;
            size_t params[] = {1};
            done = 1;
            expect_ok(scm_model_eval(m, s, out, 2, NULL));
            expect_ok(scm_model_eval_subset(m, s, params, 1, out, NULL));
            expect_ok(scm_model_jacobian(m, s, NULL, 2, jac, 10, NULL));
            expect_ok(scm_model_discrete(m, s, &v, 1, NULL));
            assert_int_equal(t.allocs, before); /* the hot path allocates nothing */
        } else {
            expect_error(&err, st, SCM_ERR_NO_MEMORY, "out of memory");
            if (m != NULL && !inserted) { /* a failed insert changes nothing */
                expect_ok(scm_model_zone_discrete(m, 1, &v, 1, NULL));
                assert_int_equal(v, 0);
            }
        }
        scm_state_destroy(s);
        scm_model_destroy(m);
        assert_int_equal(t.allocs, t.frees);
    }
    scm_space_destroy(sp);
}

/* Parameter names by the tens of thousands: every one found where it is,
 * names given twice refused naming both positions, in O(P log P). */
static void many_parameter_names(void **unused)
{
    enum { P = 20000 };
    scm_complex *c = make_complex("a b", "a b");
    scm_space *sp = NULL;
    scm_model *m = NULL;
    char (*names)[16] = malloc(P * sizeof *names);
    const char **ptrs = malloc(P * sizeof *ptrs);
    size_t i, found;
    scm_error err;
    (void)unused;
    expect_ok(scm_space_create(NULL, 1, &c, NULL, &sp, NULL));
    for (i = 0; i < P; i++) { /* not in sorted order */
        snprintf(names[i], sizeof names[i], "q%zu", (i * 7919) % P);
        ptrs[i] = names[i];
    }
    expect_ok(scm_model_create(NULL, sp, P, ptrs, &m, NULL));
    for (i = 0; i < P; i++) {
        expect_ok(scm_model_param_index(m, ptrs[i], &found, NULL));
        assert_int_equal(found, i);
    }
    expect_error(&err, scm_model_param_index(m, "q20000", &found, &err), SCM_ERR_UNKNOWN_NAME,
                 "scm_model_param_index", "'q20000'");
    scm_model_destroy(m);
    ptrs[15000] = ptrs[137];
    ptrs[19999] = ptrs[3];
    expect_error(&err, scm_model_create(NULL, sp, P, ptrs, &m, &err), SCM_ERR_INVALID_ARGUMENT,
                 "both named");
    /* Which pair is named: both positions of one of the two names. */
    assert_true(strstr(err.message, "parameters 137 and 15000") != NULL ||
                strstr(err.message, "parameters 3 and 19999") != NULL);
    free(names);
    free(ptrs);
    scm_space_destroy(sp);
    scm_complex_destroy(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_formula),
        cmocka_unit_test(many_parameter_names),
        cmocka_unit_test(random_models_match_brute_force),
        cmocka_unit_test(jacobian_matches_finite_differences),
        cmocka_unit_test(jacobian_tree_matches_corner_walk),
        cmocka_unit_test(subset_and_jacobian_of_all),
        cmocka_unit_test(discrete_zone_values),
        cmocka_unit_test(many_zone_values),
        cmocka_unit_test(vertex_io_and_errors),
        cmocka_unit_test(limits),
        cmocka_unit_test(allocation_failures_and_no_allocation_on_eval),
    };
    return cmocka_run_group_tests_name("model", tests, NULL, NULL);
}
