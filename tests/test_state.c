/* test_state.c: states, closed simplices, validation. */
#include "support.h"

#include <math.h>
#include <string.h>

static scm_space *make_s1xs2(void)
{
    scm_complex *f[2];
    scm_space *sp = NULL;
    f[0] = make_s1();
    f[1] = make_s2();
    expect_ok(scm_space_create(NULL, 2, f, NULL, &sp, NULL));
    scm_complex_destroy(f[0]);
    scm_complex_destroy(f[1]);
    return sp;
}

static void assert_weights(const scm_state *s, const double *want, size_t n)
{
    double got[16];
    size_t i;
    assert_int_equal(scm_state_get_weights(s, got, n, NULL), SCM_OK);
    for (i = 0; i < n; i++)
        assert_true(got[i] == want[i]);
}

static void initial_state_is_first_vertex(void **unused)
{
    scm_space *sp = make_s1xs2();
    scm_state *s = NULL;
    const double want[] = {1, 0, 0, 0, 1, 0, 0};
    (void)unused;
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    assert_weights(s, want, 7);
    assert_int_equal(scm_state_zone(s), 0);
    assert_int_equal(scm_state_check(s, NULL), SCM_OK);
    assert_ptr_equal(scm_state_space(s), sp);
    scm_space_destroy(sp); /* the state keeps the space alive */
    assert_int_equal(scm_state_zone_weight_count(s), 5);
    scm_state_destroy(s);
}

static void paper_states(void **unused)
{
    scm_space *sp = make_s1xs2();
    scm_state *s = NULL;
    scm_error err;
    const double inside[] = {0.25, 0.5, 0.25, 0.0, 3.0 / 7.0, 4.0 / 7.0, 0.0};
    const double vertex[] = {0, 0, 1, 0, 0, 1, 0};
    size_t n;
    const double *w;
    (void)unused;
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    assert_int_equal(scm_state_set_weights(s, inside, 7, &err), SCM_OK);
    assert_weights(s, inside, 7);
    assert_int_equal(scm_state_factor_simplex(s, 0), 0);
    assert_int_equal(scm_state_factor_simplex(s, 1), 0);
    w = scm_state_simplex_weights(s, 1, &n);
    assert_int_equal(n, 2);
    /* Against the stored doubles: a constant expression may be evaluated
     * in long double (x87, FLT_EVAL_METHOD 2). */
    assert_true(w[0] == inside[4] && w[1] == inside[5]);

    /* The vertex (0,0,1,0; 0,1,0) lies on shared faces in both factors: the
     * state keeps its current owners (closed simplices). */
    assert_int_equal(scm_state_set_weights(s, vertex, 7, &err), SCM_OK);
    assert_weights(s, vertex, 7);
    assert_int_equal(scm_state_factor_simplex(s, 0), 0);
    assert_int_equal(scm_state_factor_simplex(s, 1), 0);
    assert_int_equal(scm_state_check(s, &err), SCM_OK);
    scm_state_destroy(s);
    scm_space_destroy(sp);
}

static void owner_follows_and_stays(void **unused)
{
    scm_space *sp = make_s1xs2();
    scm_state *s = NULL;
    const double edge_qr[] = {0, 0, 1.0 / 3.0, 2.0 / 3.0};
    const double at_q[] = {0, 0, 1, 0};
    const double tri[] = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
    const double at_q_local[] = {0, 0, 1};
    size_t vertex_q_v[] = {2, 1};
    (void)unused;
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    expect_ok(scm_state_set_factor_weights(s, 0, edge_qr, 4, NULL));
    assert_int_equal(scm_state_factor_simplex(s, 0), 1);
    /* Moving to q, a face of both simplices, keeps the edge as owner. */
    expect_ok(scm_state_set_factor_weights(s, 0, at_q, 4, NULL));
    assert_int_equal(scm_state_factor_simplex(s, 0), 1);
    /* Its sibling in the triangle is set explicitly. */
    expect_ok(scm_state_set_factor(s, 0, 0, at_q_local, 3, NULL));
    assert_int_equal(scm_state_factor_simplex(s, 0), 0);
    expect_ok(scm_state_set_factor(s, 0, 0, tri, 3, NULL));
    expect_ok(scm_state_set_vertex(s, vertex_q_v, 2, NULL));
    assert_int_equal(scm_state_factor_simplex(s, 0), 0); /* stays in the triangle */
    assert_int_equal(scm_state_zone(s), 0);
    expect_ok(scm_state_set_vertex_index(s, 3 * 3 + 2, NULL)); /* (r, w) */
    assert_int_equal(scm_state_factor_simplex(s, 0), 1);
    assert_int_equal(scm_state_factor_simplex(s, 1), 1);
    assert_int_equal(scm_state_zone(s), 3);
    scm_state_destroy(s);
    scm_space_destroy(sp);
}

static void named_setting(void **unused)
{
    scm_space *sp = make_s1xs2();
    scm_state *s = NULL;
    scm_error err;
    const char *syms[] = {"w", "v"};
    const char *twice[] = {"v", "v"};
    const char *unknown[] = {"v", "zz"};
    const double w[] = {0.25, 0.75};
    const double half[] = {0.5, 0.5};
    double dense[3];
    (void)unused;
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    assert_int_equal(scm_state_set_factor_named(s, "S2", 2, syms, w, &err), SCM_OK);
    assert_int_equal(scm_state_factor_simplex(s, 1), 1);
    expect_ok(scm_state_factor_weights(s, 1, dense, 3, NULL));
    assert_true(dense[0] == 0.0 && dense[1] == 0.75 && dense[2] == 0.25);
    expect_error(&err, scm_state_set_factor_named(s, "S9", 2, syms, w, &err),
                 SCM_ERR_UNKNOWN_NAME, "'S9'");
    expect_error(&err, scm_state_set_factor_named(s, "S2", 2, twice, half, &err),
                 SCM_ERR_INVALID_ARGUMENT, "'v' is named twice");
    expect_error(&err, scm_state_set_factor_named(s, "S2", 2, unknown, half, &err),
                 SCM_ERR_UNKNOWN_NAME, "factor 'S2'", "'zz'");
    expect_error(&err, scm_state_set_factor_named(s, "S2", 0, NULL, NULL, &err),
                 SCM_ERR_NOT_IN_COMPLEX, "sum to 0");
    expect_ok(scm_state_factor_weights(s, 1, dense, 3, NULL));
    assert_true(dense[1] == 0.75); /* unchanged by the failures */
    scm_state_destroy(s);
    scm_space_destroy(sp);
}

static void bad_input_leaves_state_unchanged(void **unused)
{
    scm_space *sp = make_s1xs2();
    scm_state *s = NULL, *other = NULL;
    scm_space *sp2 = make_s1xs2();
    scm_error err;
    const double good[] = {0.25, 0.5, 0.25, 0.0, 3.0 / 7.0, 4.0 / 7.0, 0.0};
    const double bad_second[] = {1, 0, 0, 0, 0.5, 0.2, 0.3};
    const double nan_w[] = {NAN, 1, 0, 0, 1, 0, 0};
    const double inf_w[] = {1, 0, 0, 0, INFINITY, 0, 0};
    const double big[] = {1.5, -0.5, 0};
    const double sum_off[] = {0.5, 0.4, 0.0};
    const double fine[] = {0.5, 0.5};
    size_t bad_vertex[] = {0, 3};
    (void)unused;
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    expect_ok(scm_state_create(NULL, sp2, &other, NULL));
    expect_ok(scm_state_set_weights(s, good, 7, NULL));

    expect_error(&err, scm_state_set_weights(s, bad_second, 7, &err), SCM_ERR_NOT_IN_COMPLEX,
                 "factor 'S2'", "{u,v,w}");
    expect_error(&err, scm_state_set_weights(s, nan_w, 7, &err), SCM_ERR_NOT_FINITE,
                 "factor 'S1'", "'o'");
    expect_error(&err, scm_state_set_weights(s, inf_w, 7, &err), SCM_ERR_NOT_FINITE,
                 "'u'", "inf");
    expect_error(&err, scm_state_set_weights(s, good, 6, &err), SCM_ERR_SIZE, "7 symbols");
    expect_error(&err, scm_state_set_factor(s, 0, 0, big, 3, &err), SCM_ERR_NOT_IN_COMPLEX,
                 "'o'", "outside [0, 1]");
    expect_error(&err, scm_state_set_factor(s, 0, 0, sum_off, 3, &err),
                 SCM_ERR_NOT_IN_COMPLEX, "sum to 0.9");
    expect_error(&err, scm_state_set_factor(s, 0, 0, fine, 2, &err), SCM_ERR_SIZE,
                 "simplex 0 has 3 symbols");
    expect_error(&err, scm_state_set_factor(s, 0, 5, fine, 2, &err), SCM_ERR_OUT_OF_RANGE,
                 "no simplex 5");
    expect_error(&err, scm_state_set_factor(s, 2, 0, fine, 2, &err), SCM_ERR_OUT_OF_RANGE,
                 "factor 2");
    expect_error(&err, scm_state_set_factor_weights(s, 1, fine, 2, &err), SCM_ERR_SIZE,
                 "3 symbols");
    expect_error(&err, scm_state_set_vertex(s, bad_vertex, 2, &err), SCM_ERR_OUT_OF_RANGE,
                 "symbol 3");
    expect_error(&err, scm_state_set_vertex_index(s, 12, &err), SCM_ERR_OUT_OF_RANGE,
                 "vertex 12");
    expect_error(&err, scm_state_copy(s, other, &err), SCM_ERR_MISMATCH,
                 "different spaces");
    expect_error(&err, scm_state_set_weights(NULL, good, 7, &err), SCM_ERR_INVALID_ARGUMENT,
                 "NULL");
    assert_weights(s, good, 7);
    assert_int_equal(scm_state_check(s, &err), SCM_OK);
    assert_null(scm_state_simplex_weights(s, 2, NULL));
    assert_int_equal(scm_state_factor_simplex(s, 9), (size_t)-1);
    scm_state_destroy(other);
    scm_state_destroy(s);
    scm_space_destroy(sp2);
    scm_space_destroy(sp);
}

static void clamping_within_tolerance(void **unused)
{
    scm_space *sp = make_s1xs2();
    scm_state *s = NULL;
    const double nearly[] = {-1e-12, 1.0 + 1e-12, 0.0};
    size_t n;
    const double *w;
    (void)unused;
    expect_ok(scm_state_create(NULL, sp, &s, NULL));
    expect_ok(scm_state_set_factor(s, 0, 0, nearly, 3, NULL));
    w = scm_state_simplex_weights(s, 0, &n);
    assert_true(w[0] == 0.0 && w[1] == 1.0 && w[2] == 0.0);
    assert_int_equal(scm_state_check(s, NULL), SCM_OK);
    scm_state_destroy(s);
    scm_space_destroy(sp);
}

static void clone_copy_and_allocation_failures(void **unused)
{
    scm_space *sp = make_s1xs2();
    const double good[] = {0.25, 0.5, 0.25, 0.0, 3.0 / 7.0, 4.0 / 7.0, 0.0};
    scm_state *a = NULL, *b = NULL;
    long fail_at;
    int done = 0;
    (void)unused;
    expect_ok(scm_state_create(NULL, sp, &a, NULL));
    expect_ok(scm_state_set_weights(a, good, 7, NULL));
    expect_ok(scm_state_clone(a, &b, NULL));
    assert_weights(b, good, 7);
    scm_state_destroy(b);
    for (fail_at = 0; !done; fail_at++) {
        test_allocator t;
        scm_state_def def = scm_state_default_def();
        scm_state *s = NULL, *c = NULL;
        scm_error err;
        scm_status st;
        test_allocator_init(&t, fail_at);
        def.allocator = &t.hooks;
        st = scm_state_create(&def, sp, &s, &err);
        if (st == SCM_OK)
            st = scm_state_clone(s, &c, &err); /* clones use the same allocator */
        if (st == SCM_OK) {
            done = 1;
            expect_ok(scm_state_copy(c, a, NULL));
            assert_weights(c, good, 7);
        } else {
            expect_error(&err, st, SCM_ERR_NO_MEMORY, "out of memory");
        }
        scm_state_destroy(c);
        scm_state_destroy(s);
        assert_int_equal(t.allocs, t.frees);
    }
    scm_state_destroy(a);
    scm_space_destroy(sp);
}

/* Random complexes and states: invariants hold and dense round-trips. */
static void random_round_trips(void **unused)
{
    test_rng rng = {777};
    int round;
    (void)unused;
    for (round = 0; round < 200; round++) {
        scm_complex *f[3];
        scm_space *sp = NULL;
        scm_state *s = NULL, *t = NULL;
        size_t k = 1 + rng_below(&rng, 3), i, n;
        double dense[64], back[64];
        for (i = 0; i < k; i++)
            f[i] = random_complex(&rng, 8, 4);
        expect_ok(scm_space_create(NULL, k, f, NULL, &sp, NULL));
        expect_ok(scm_state_create(NULL, sp, &s, NULL));
        expect_ok(scm_state_create(NULL, sp, &t, NULL));
        random_state(&rng, s);
        assert_int_equal(scm_state_check(s, NULL), SCM_OK);
        n = scm_space_symbol_count(sp);
        expect_ok(scm_state_get_weights(s, dense, n, NULL));
        expect_ok(scm_state_set_weights(t, dense, n, NULL));
        expect_ok(scm_state_get_weights(t, back, n, NULL));
        assert_memory_equal(dense, back, n * sizeof(double));
        for (i = 0; i < k; i++)
            scm_complex_destroy(f[i]);
        scm_state_destroy(s);
        scm_state_destroy(t);
        scm_space_destroy(sp);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(initial_state_is_first_vertex),
        cmocka_unit_test(paper_states),
        cmocka_unit_test(owner_follows_and_stays),
        cmocka_unit_test(named_setting),
        cmocka_unit_test(bad_input_leaves_state_unchanged),
        cmocka_unit_test(clamping_within_tolerance),
        cmocka_unit_test(clone_copy_and_allocation_failures),
        cmocka_unit_test(random_round_trips),
    };
    return cmocka_run_group_tests_name("state", tests, NULL, NULL);
}
