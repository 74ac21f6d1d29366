/* test_space.c: cross products, vertex and zone numbering. */
#include "support.h"

#include <string.h>

static scm_space *make_s1xs2(void)
{
    scm_complex *f[2];
    scm_space *sp = NULL;
    scm_error err;
    f[0] = make_s1();
    f[1] = make_s2();
    if (scm_space_create(NULL, 2, f, NULL, &sp, &err) != SCM_OK)
        fail_msg("%s", err.message);
    scm_complex_destroy(f[0]); /* the space keeps its own references */
    scm_complex_destroy(f[1]);
    return sp;
}

static void paper_s1xs2_counts(void **unused)
{
    scm_space *sp = make_s1xs2();
    (void)unused;
    assert_int_equal(scm_space_factor_count(sp), 2);
    assert_int_equal(scm_space_vertex_count(sp), 12); /* {o,p,q,r} x {u,v,w} */
    assert_int_equal(scm_space_zone_count(sp), 4);
    assert_int_equal(scm_space_symbol_count(sp), 7);
    assert_int_equal(scm_space_symbol_offset(sp, 1), 4);
    assert_string_equal(scm_space_factor_name(sp, 0), "S1");
    assert_string_equal(scm_space_factor_name(sp, 1), "S2");
    assert_int_equal(scm_complex_symbol_count(scm_space_factor(sp, 1)), 3);
    scm_space_destroy(sp);
}

static void vertex_numbering_is_row_major(void **unused)
{
    scm_space *sp = make_s1xs2();
    scm_error err;
    size_t v, a, b, back[2], tuple[2];
    const char *names[] = {"q", "w"};
    (void)unused;
    /* x[a][b] is vertex a * 3 + b, every one reached exactly once. */
    for (a = 0; a < 4; a++)
        for (b = 0; b < 3; b++) {
            tuple[0] = a;
            tuple[1] = b;
            assert_int_equal(scm_space_vertex_index(sp, tuple, 2, &v, &err), SCM_OK);
            assert_int_equal(v, a * 3 + b);
            assert_int_equal(scm_space_vertex_symbols(sp, v, back, 2, &err), SCM_OK);
            assert_int_equal(back[0], a);
            assert_int_equal(back[1], b);
        }
    assert_int_equal(scm_space_vertex_index_named(sp, names, 2, &v, &err), SCM_OK);
    assert_int_equal(v, 2 * 3 + 2);
    scm_space_destroy(sp);
}

static void zone_numbering(void **unused)
{
    scm_space *sp = make_s1xs2();
    scm_error err;
    size_t z, tuple[2], back[2], seen[4] = {0}, s1, s2;
    (void)unused;
    for (s1 = 0; s1 < 2; s1++)
        for (s2 = 0; s2 < 2; s2++) {
            tuple[0] = s1;
            tuple[1] = s2;
            assert_int_equal(scm_space_zone_index(sp, tuple, 2, &z, &err), SCM_OK);
            assert_true(z < 4);
            seen[z]++;
            assert_int_equal(scm_space_zone_simplices(sp, z, back, 2, &err), SCM_OK);
            assert_int_equal(back[0], s1);
            assert_int_equal(back[1], s2);
            /* Triangle x edge has 6 corners, edge x edge 4. */
            assert_int_equal(scm_space_zone_corner_count(sp, z), (s1 == 0 ? 3 : 2) * 2);
        }
    for (z = 0; z < 4; z++)
        assert_int_equal(seen[z], 1);
    assert_int_equal(scm_space_zone_corner_count(sp, 4), 0);
    scm_space_destroy(sp);
}

static void lookups_and_errors(void **unused)
{
    scm_space *sp = make_s1xs2();
    scm_error err;
    size_t f, v = 77, tuple[2] = {4, 0}, three[3] = {0, 0, 0}, simp[2] = {0, 2};
    const char *bad_names[] = {"q", "x"};
    (void)unused;
    assert_int_equal(scm_space_factor_index(sp, "S2", &f, &err), SCM_OK);
    assert_int_equal(f, 1);
    expect_error(&err, scm_space_factor_index(sp, "S3", &f, &err), SCM_ERR_UNKNOWN_NAME,
                 "'S3'");
    expect_error(&err, scm_space_vertex_index(sp, tuple, 2, &v, &err), SCM_ERR_OUT_OF_RANGE,
                 "symbol 4", "factor 'S1'");
    expect_error(&err, scm_space_vertex_index(sp, three, 3, &v, &err), SCM_ERR_SIZE,
                 "3 entries", "2 factors");
    expect_error(&err, scm_space_vertex_symbols(sp, 12, tuple, 2, &err),
                 SCM_ERR_OUT_OF_RANGE, "vertex 12");
    expect_error(&err, scm_space_vertex_index_named(sp, bad_names, 2, &v, &err),
                 SCM_ERR_UNKNOWN_NAME, "factor 'S2'", "'x'");
    expect_error(&err, scm_space_zone_index(sp, simp, 2, &v, &err), SCM_ERR_OUT_OF_RANGE,
                 "simplex 2", "'S2'");
    expect_error(&err, scm_space_zone_simplices(sp, 4, simp, 2, &err), SCM_ERR_OUT_OF_RANGE,
                 "zone 4");
    expect_error(&err, scm_space_vertex_index(NULL, tuple, 2, &v, &err),
                 SCM_ERR_INVALID_ARGUMENT, "NULL");
    assert_int_equal(v, 77);
    assert_null(scm_space_factor(sp, 2));
    assert_null(scm_space_factor_name(sp, 2));
    assert_int_equal(scm_space_factor_count(NULL), 0);
    scm_space_destroy(sp);
}

static void creation_errors(void **unused)
{
    scm_complex *s1 = make_s1();
    scm_complex *many[SCM_MAX_FACTORS + 1];
    scm_complex *pair[2];
    const char *dup[] = {"A", "A"};
    const char *bad[] = {"A", "B C"};
    const char *named[] = {"sun", "shore"};
    scm_space *sp = NULL;
    scm_error err;
    size_t i;
    (void)unused;
    pair[0] = s1;
    pair[1] = NULL;
    expect_error(&err, scm_space_create(NULL, 0, pair, NULL, &sp, &err),
                 SCM_ERR_INVALID_ARGUMENT, "at least one factor");
    expect_error(&err, scm_space_create(NULL, 2, pair, NULL, &sp, &err),
                 SCM_ERR_INVALID_ARGUMENT, "factor 1 is NULL");
    pair[1] = s1;
    expect_error(&err, scm_space_create(NULL, 2, pair, dup, &sp, &err),
                 SCM_ERR_INVALID_ARGUMENT, "both named 'A'");
    expect_error(&err, scm_space_create(NULL, 2, pair, bad, &sp, &err),
                 SCM_ERR_INVALID_ARGUMENT, "factor 1", "'B C'");
    for (i = 0; i <= SCM_MAX_FACTORS; i++)
        many[i] = s1;
    expect_error(&err, scm_space_create(NULL, SCM_MAX_FACTORS + 1, many, NULL, &sp, &err),
                 SCM_ERR_LIMIT, "SCM_MAX_FACTORS");
    /* 4^64 vertices do not fit in size_t. */
    expect_error(&err, scm_space_create(NULL, SCM_MAX_FACTORS, many, NULL, &sp, &err),
                 SCM_ERR_LIMIT, "SIZE_MAX");
    assert_null(sp);
    /* The same complex twice, with names. */
    expect_ok(scm_space_create(NULL, 2, pair, named, &sp, &err));
    assert_string_equal(scm_space_factor_name(sp, 1), "shore");
    assert_int_equal(scm_space_vertex_count(sp), 16);
    scm_space_destroy(sp);
    scm_complex_destroy(s1);
}

static void allocation_failures_and_lifetimes(void **unused)
{
    scm_complex *s1 = make_s1();
    long fail_at;
    int done = 0;
    (void)unused;
    for (fail_at = 0; !done; fail_at++) {
        test_allocator t;
        scm_space_def def = scm_space_default_def();
        scm_space *sp = NULL;
        scm_error err;
        scm_status st;
        test_allocator_init(&t, fail_at);
        def.allocator = &t.hooks;
        st = scm_space_create(&def, 1, &s1, NULL, &sp, &err);
        if (st == SCM_OK) {
            done = 1;
            /* The space outlives the caller's reference to the complex. */
            assert_ptr_equal(scm_space_reference(sp), sp);
            scm_space_destroy(sp);
            scm_space_destroy(sp);
        } else {
            expect_error(&err, st, SCM_ERR_NO_MEMORY, "out of memory");
        }
        assert_int_equal(t.allocs, t.frees);
    }
    scm_complex_destroy(s1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_s1xs2_counts),
        cmocka_unit_test(vertex_numbering_is_row_major),
        cmocka_unit_test(zone_numbering),
        cmocka_unit_test(lookups_and_errors),
        cmocka_unit_test(creation_errors),
        cmocka_unit_test(allocation_failures_and_lifetimes),
    };
    return cmocka_run_group_tests_name("space", tests, NULL, NULL);
}
