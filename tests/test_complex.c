/* test_complex.c: simplicial complexes (paper section 2.3). */
#include "support.h"

#include <math.h>
#include <string.h>

static void paper_s1_membership(void **unused)
{
    scm_complex *s1 = make_s1();
    scm_error err;
    size_t simplex = 99;
    const double a[] = {0.75, 0.125, 0.125, 0.0};
    const double b[] = {0.0, 0.0, 1.0 / 3.0, 2.0 / 3.0};
    const double outside[] = {0.5, 0.0, 0.0, 0.5};
    (void)unused;

    assert_int_equal(scm_complex_symbol_count(s1), 4);
    assert_int_equal(scm_complex_simplex_count(s1), 2);
    assert_int_equal(scm_complex_locate(s1, a, 4, 1e-12, &simplex, &err), SCM_OK);
    assert_int_equal(simplex, 0);
    assert_int_equal(scm_complex_locate(s1, b, 4, 1e-12, &simplex, &err), SCM_OK);
    assert_int_equal(simplex, 1);
    expect_error(&err, scm_complex_locate(s1, outside, 4, 1e-12, &simplex, &err),
                 SCM_ERR_NOT_IN_COMPLEX, "{o,r}", "lie in no simplex");
    scm_complex_destroy(s1);
}

static void locate_reasons(void **unused)
{
    scm_complex *s1 = make_s1();
    scm_error err;
    size_t simplex = 7;
    const double negative[] = {0.6, -0.2, 0.6, 0.0};
    const double above[] = {1.5, 0.0, 0.0, 0.0};
    const double short_sum[] = {0.5, 0.4, 0.0, 0.0};
    const double nan_w[] = {NAN, 0.0, 1.0, 0.0};
    const double shared[] = {0.0, 0.0, 1.0, 0.0};
    const double tiny_negative[] = {0.5, 0.5 + 1e-10, -1e-10, 0.0};
    (void)unused;

    expect_error(&err, scm_complex_locate(s1, negative, 4, 1e-9, &simplex, &err),
                 SCM_ERR_NOT_IN_COMPLEX, "'p'", "below 0");
    expect_error(&err, scm_complex_locate(s1, above, 4, 1e-9, &simplex, &err),
                 SCM_ERR_NOT_IN_COMPLEX, "'o'", "above 1");
    expect_error(&err, scm_complex_locate(s1, short_sum, 4, 1e-9, &simplex, &err),
                 SCM_ERR_NOT_IN_COMPLEX, "sum to 0.9");
    expect_error(&err, scm_complex_locate(s1, nan_w, 4, 1e-9, &simplex, &err),
                 SCM_ERR_NOT_FINITE, "'o'");
    expect_error(&err, scm_complex_locate(s1, shared, 3, 1e-9, &simplex, &err),
                 SCM_ERR_SIZE, "3 weights", "4 symbols");
    expect_error(&err, scm_complex_locate(s1, shared, 4, -1.0, &simplex, &err),
                 SCM_ERR_INVALID_ARGUMENT, "tolerance");
    expect_error(&err, scm_complex_locate(s1, shared, 4, NAN, &simplex, &err),
                 SCM_ERR_INVALID_ARGUMENT, "tolerance");
    expect_error(&err, scm_complex_locate(NULL, shared, 4, 0.0, &simplex, &err),
                 SCM_ERR_INVALID_ARGUMENT, "'complex'");
    assert_int_equal(simplex, 7); /* untouched by failures */

    /* The vertex q is shared: the lowest-numbered simplex owns it. */
    assert_int_equal(scm_complex_locate(s1, shared, 4, 0.0, &simplex, &err), SCM_OK);
    assert_int_equal(simplex, 0);
    assert_int_equal(err.status, SCM_OK);
    assert_string_equal(err.message, "");
    /* Within tolerance, a tiny negative weight is accepted. */
    assert_int_equal(scm_complex_locate(s1, tiny_negative, 4, 1e-9, &simplex, &err),
                     SCM_OK);
    assert_int_equal(simplex, 0);
    scm_complex_destroy(s1);
}

static void queries_and_adjacency(void **unused)
{
    /* A "kite": triangle {a,b,c}, triangle {b,c,d}, tail edges {d,e}, {e,f}. */
    scm_complex *c = make_complex("a b c d e f", "c b a|b c d|e d|e f");
    scm_error err;
    size_t size, out[8], count;
    const size_t *syms;
    size_t sym;
    const size_t face_bc[] = {1, 2}, face_d[] = {3}, face_abd[] = {0, 3};
    const size_t bad_face[] = {1, 1}, range_face[] = {9};
    (void)unused;

    assert_int_equal(scm_complex_symbol_count(c), 6);
    assert_string_equal(scm_complex_symbol_name(c, 4), "e");
    assert_null(scm_complex_symbol_name(c, 6));
    assert_int_equal(scm_complex_simplex_count(c), 4);
    assert_int_equal(scm_complex_max_simplex_size(c), 3);
    syms = scm_complex_simplex_symbols(c, 0, &size);
    assert_int_equal(size, 3); /* dimension 2, symbols sorted */
    assert_int_equal(syms[0], 0);
    assert_int_equal(syms[1], 1);
    assert_int_equal(syms[2], 2);
    syms = scm_complex_simplex_symbols(c, 2, &size);
    assert_int_equal(size, 2);
    assert_int_equal(syms[0], 3);
    assert_int_equal(syms[1], 4);
    assert_null(scm_complex_simplex_symbols(c, 4, &size));
    assert_int_equal(size, 0);
    assert_int_equal(scm_complex_simplex_size(c, 3), 2);
    assert_int_equal(scm_complex_simplex_size(NULL, 0), 0);

    assert_int_equal(scm_complex_symbol_index(c, "d", &sym, &err), SCM_OK);
    assert_int_equal(sym, 3);
    expect_error(&err, scm_complex_symbol_index(c, "z", &sym, &err), SCM_ERR_UNKNOWN_NAME,
                 "'z'");

    assert_int_equal(scm_complex_simplices_containing(c, face_bc, 2, out, 8, &count, &err),
                     SCM_OK);
    assert_int_equal(count, 2);
    assert_int_equal(out[0], 0);
    assert_int_equal(out[1], 1);
    assert_int_equal(scm_complex_simplices_containing(c, face_d, 1, out, 8, &count, &err),
                     SCM_OK);
    assert_int_equal(count, 2);
    assert_int_equal(out[0], 1);
    assert_int_equal(out[1], 2);
    assert_int_equal(scm_complex_simplices_containing(c, face_abd, 2, out, 8, &count, &err),
                     SCM_OK);
    assert_int_equal(count, 0);
    /* Capacity 0 only counts. */
    assert_int_equal(scm_complex_simplices_containing(c, face_bc, 2, NULL, 0, &count, &err),
                     SCM_OK);
    assert_int_equal(count, 2);
    expect_error(&err, scm_complex_simplices_containing(c, bad_face, 2, out, 8, &count, &err),
                 SCM_ERR_INVALID_ARGUMENT, "'b' appears twice");
    expect_error(&err, scm_complex_simplices_containing(c, range_face, 1, out, 8, &count,
                                                        &err),
                 SCM_ERR_OUT_OF_RANGE, "face[0] = 9");
    expect_error(&err, scm_complex_simplices_containing(c, face_bc, 0, out, 8, &count, &err),
                 SCM_ERR_INVALID_ARGUMENT, "empty");
    scm_complex_destroy(c);
}

static void noop_free(void *ptr, void *user_data)
{
    (void)ptr;
    (void)user_data;
}

static void construction_errors(void **unused)
{
    scm_error err;
    scm_complex *c = NULL;
    const char *names[] = {"o", "p", "q", "r"};
    const char *dup_names[] = {"o", "p", "o"};
    const char *bad_names[] = {"o", "p q"};
    const char *empty_names[] = {"o", ""};
    const size_t sizes2[] = {3, 2};
    const size_t tri_edge[] = {0, 1, 2, 2, 3};
    const size_t face_sizes[] = {3, 2};
    const size_t face_syms[] = {0, 1, 2, 0, 2};
    const size_t same_sizes[] = {2, 2, 2};
    const size_t same_syms[] = {0, 1, 2, 3, 3, 2};
    const size_t rep_sizes[] = {3, 2};
    const size_t rep_syms[] = {0, 1, 1, 2, 3};
    const size_t range_syms[] = {0, 1, 2, 2, 7};
    const size_t empty_sizes[] = {3, 0};
    const size_t lonely_sizes[] = {3};
    const size_t one[] = {2};
    const size_t two[] = {0, 1};
    const char *unknown_members[] = {"o", "p", "q", "q", "x"};
    scm_complex_def def = scm_complex_default_def();
    scm_allocator half = {NULL, noop_free, NULL};
    (void)unused;

    expect_error(&err, scm_complex_create(NULL, 0, names, 1, one, two, &c, &err),
                 SCM_ERR_INVALID_COMPLEX, "no symbols");
    expect_error(&err, scm_complex_create(NULL, 4, names, 0, one, two, &c, &err),
                 SCM_ERR_INVALID_COMPLEX, "no simplices");
    expect_error(&err, scm_complex_create(NULL, 3, dup_names, 1, one, two, &c, &err),
                 SCM_ERR_INVALID_COMPLEX, "symbols 0 and 2", "'o'");
    expect_error(&err, scm_complex_create(NULL, 2, bad_names, 1, one, two, &c, &err),
                 SCM_ERR_INVALID_ARGUMENT, "symbol 1", "'p q'", "forbidden");
    expect_error(&err, scm_complex_create(NULL, 2, empty_names, 1, one, two, &c, &err),
                 SCM_ERR_INVALID_ARGUMENT, "symbol 1", "empty name");
    expect_error(&err, scm_complex_create(NULL, 4, names, 2, empty_sizes, tri_edge, &c, &err),
                 SCM_ERR_INVALID_COMPLEX, "simplex 1 is empty");
    expect_error(&err, scm_complex_create(NULL, 4, names, 2, rep_sizes, rep_syms, &c, &err),
                 SCM_ERR_INVALID_COMPLEX, "simplex 0", "'p' appears more than once");
    expect_error(&err, scm_complex_create(NULL, 4, names, 2, sizes2, range_syms, &c, &err),
                 SCM_ERR_INVALID_COMPLEX, "simplex 1", "index 7");
    expect_error(&err, scm_complex_create(NULL, 3, names, 2, face_sizes, face_syms, &c,
                                          &err),
                 SCM_ERR_INVALID_COMPLEX, "simplex 1 {o,q} is a face of simplex 0 {o,p,q}");
    expect_error(&err, scm_complex_create(NULL, 4, names, 3, same_sizes, same_syms, &c,
                                          &err),
                 SCM_ERR_INVALID_COMPLEX, "simplex 2 {q,r} repeats simplex 1 {q,r}");
    expect_error(&err, scm_complex_create(NULL, 4, names, 1, lonely_sizes, tri_edge, &c,
                                          &err),
                 SCM_ERR_INVALID_COMPLEX, "symbol 'r' (3) belongs to no simplex");
    expect_error(&err, scm_complex_create_named(NULL, 4, names, 2, sizes2, unknown_members,
                                                &c, &err),
                 SCM_ERR_UNKNOWN_NAME, "simplex 1", "'x'");
    expect_error(&err, scm_complex_create(NULL, 4, NULL, 2, sizes2, tri_edge, &c, &err),
                 SCM_ERR_INVALID_ARGUMENT, "symbol_names");
    expect_error(&err, scm_complex_create(NULL, 4, names, 2, sizes2, tri_edge, NULL, &err),
                 SCM_ERR_INVALID_ARGUMENT, "'out'");

    def.struct_size = sizeof def + 8; /* from a newer header */
    expect_error(&err, scm_complex_create(&def, 4, names, 2, sizes2, tri_edge, &c, &err),
                 SCM_ERR_INVALID_ARGUMENT, "struct_size");
    def = scm_complex_default_def();
    def.allocator = &half;
    expect_error(&err, scm_complex_create(&def, 4, names, 2, sizes2, tri_edge, &c, &err),
                 SCM_ERR_INVALID_ARGUMENT, "allocator has free but not alloc");
    assert_null(c);

    /* A def from an older header (struct_size covering struct_size only)
     * takes the defaults for the missing fields. */
    def.struct_size = sizeof(size_t);
    assert_int_equal(scm_complex_create(&def, 4, names, 2, sizes2, tri_edge, &c, &err),
                     SCM_OK);
    scm_complex_destroy(c);
}

static void size_limit(void **unused)
{
    char buf[SCM_MAX_SIMPLEX_SIZE + 1][8];
    const char *names[SCM_MAX_SIMPLEX_SIZE + 1];
    size_t syms[SCM_MAX_SIMPLEX_SIZE + 1], size = SCM_MAX_SIMPLEX_SIZE + 1, i;
    scm_complex *c = NULL;
    scm_error err;
    (void)unused;
    for (i = 0; i < size; i++) {
        snprintf(buf[i], sizeof buf[i], "x%zu", i);
        names[i] = buf[i];
        syms[i] = i;
    }
    expect_error(&err, scm_complex_create(NULL, size, names, 1, &size, syms, &c, &err),
                 SCM_ERR_LIMIT, "SCM_MAX_SIMPLEX_SIZE");
    size = SCM_MAX_SIMPLEX_SIZE;
    assert_int_equal(scm_complex_create(NULL, size, names, 1, &size, syms, &c, &err),
                     SCM_OK);
    assert_int_equal(scm_complex_max_simplex_size(c), SCM_MAX_SIMPLEX_SIZE);
    scm_complex_destroy(c);
}

static void allocation_failures(void **unused)
{
    const char *names[] = {"o", "p", "q", "r"};
    const size_t sizes[] = {3, 2};
    const size_t syms[] = {0, 1, 2, 2, 3};
    long fail_at;
    int succeeded = 0;
    (void)unused;
    for (fail_at = 0; !succeeded && fail_at < 100; fail_at++) {
        test_allocator t;
        scm_complex_def def = scm_complex_default_def();
        scm_complex *c = NULL;
        scm_error err;
        scm_status st;
        test_allocator_init(&t, fail_at);
        def.allocator = &t.hooks;
        st = scm_complex_create(&def, 4, names, 2, sizes, syms, &c, &err);
        if (st == SCM_OK) {
            succeeded = 1;
            scm_complex_destroy(c);
        } else {
            expect_error(&err, st, SCM_ERR_NO_MEMORY, "out of memory");
            assert_null(c);
        }
        assert_int_equal(t.allocs, t.frees); /* nothing leaks either way */
    }
    assert_true(succeeded);
}

static void reference_counting(void **unused)
{
    test_allocator t;
    scm_complex_def def = scm_complex_default_def();
    const char *names[] = {"a", "b"};
    const size_t sizes[] = {2}, syms[] = {0, 1};
    scm_complex *c = NULL;
    (void)unused;
    test_allocator_init(&t, -1);
    def.allocator = &t.hooks;
    expect_ok(scm_complex_create(&def, 2, names, 1, sizes, syms, &c, NULL));
    assert_ptr_equal(scm_complex_reference(c), c);
    scm_complex_destroy(c);
    assert_true(t.frees < t.allocs); /* still alive */
    assert_string_equal(scm_complex_symbol_name(c, 1), "b");
    scm_complex_destroy(c);
    assert_int_equal(t.allocs, t.frees);
    assert_null(scm_complex_reference(NULL));
    scm_complex_destroy(NULL);
}

/* Random complexes: locate agrees with a brute-force scan of all simplices. */
/* The diagram layout: chains straight and evenly spaced, rings round, the
 * same bits every call, every refusal named, out of memory leaving xy. */
static void diagram_layouts(void **unused)
{
    scm_complex *chain = make_complex("a b c d e", "a b|b c|c d|d e");
    scm_complex *ring = make_complex("a b c d e f g h", "a b|b c|c d|d e|e f|f g|g h|h a");
    scm_complex *one = make_complex("a", "a");
    double xy[16], again[16], r[8], mean = 0, step;
    scm_error err;
    size_t i;
    (void)unused;
    expect_ok(scm_complex_layout(chain, xy, 10, NULL));
    step = xy[2] - xy[0];
    for (i = 0; i < 5; i++) {
        assert_true(fabs(xy[2 * i + 1]) < 1e-9); /* straight */
        if (i > 0)
            assert_true(fabs((xy[2 * i] - xy[2 * i - 2]) - step) < 1e-9); /* even */
    }
    assert_true(fabs(step) > 0.1);
    expect_ok(scm_complex_layout(ring, xy, 16, NULL));
    for (i = 0; i < 8; i++)
        mean += (r[i] = hypot(xy[2 * i], xy[2 * i + 1])) / 8;
    for (i = 0; i < 8; i++)
        assert_true(fabs(r[i] - mean) < 0.1 * mean); /* round */
    expect_ok(scm_complex_layout(ring, again, 16, NULL));
    assert_memory_equal(xy, again, sizeof xy);
    expect_ok(scm_complex_layout(one, xy, 2, NULL));
    assert_true(xy[0] == 0.5 && xy[1] == 0.5);
    expect_error(&err, scm_complex_layout(NULL, xy, 2, &err), SCM_ERR_INVALID_ARGUMENT,
                 "scm_complex_layout");
    expect_error(&err, scm_complex_layout(ring, NULL, 16, &err), SCM_ERR_INVALID_ARGUMENT,
                 "scm_complex_layout");
    expect_error(&err, scm_complex_layout(ring, xy, 8, &err), SCM_ERR_SIZE, "n is 8",
                 "8 symbols", "must be 16");
    scm_complex_destroy(chain);
    scm_complex_destroy(ring);
    scm_complex_destroy(one);
    {
        /* A chain past the limit is refused before anything is allocated. */
        enum { N = SCM_MAX_LAYOUT_SYMBOLS + 1 };
        static char names_buf[N][8];
        static const char *names[N];
        static size_t sizes[N - 1], syms[2 * (N - 1)];
        static double big[2 * N];
        scm_complex *c = NULL;
        for (i = 0; i < N; i++) {
            snprintf(names_buf[i], sizeof names_buf[i], "s%zu", i);
            names[i] = names_buf[i];
        }
        for (i = 0; i + 1 < N; i++) {
            sizes[i] = 2;
            syms[2 * i] = i;
            syms[2 * i + 1] = i + 1;
        }
        expect_ok(scm_complex_create(NULL, N, names, N - 1, sizes, syms, &c, NULL));
        expect_error(&err, scm_complex_layout(c, big, 2 * N, &err), SCM_ERR_LIMIT, "1025 symbols",
                     "limit 1024");
        scm_complex_destroy(c);
    }
    {
        /* Allocation failure: each of the four buffers in turn. */
        const char *names[] = {"o", "p", "q", "r"};
        const size_t sizes[] = {3, 2}, syms[] = {0, 1, 2, 2, 3};
        long fail_at;
        for (fail_at = 0; fail_at < 40; fail_at++) {
            test_allocator t;
            scm_complex_def def = scm_complex_default_def();
            scm_complex *c = NULL;
            double out[8] = {7, 7, 7, 7, 7, 7, 7, 7};
            scm_status st;
            test_allocator_init(&t, -1);
            def.allocator = &t.hooks;
            expect_ok(scm_complex_create(&def, 4, names, 2, sizes, syms, &c, NULL));
            t.fail_at = t.allocs + fail_at;
            st = scm_complex_layout(c, out, 8, &err);
            if (st == SCM_OK) {
                scm_complex_destroy(c);
                assert_int_equal(t.allocs, t.frees);
                break;
            }
            expect_error(&err, st, SCM_ERR_NO_MEMORY, "scm_complex_layout", "out of memory");
            for (i = 0; i < 8; i++)
                assert_true(out[i] == 7); /* untouched */
            scm_complex_destroy(c);
            assert_int_equal(t.allocs, t.frees);
        }
        assert_true(fail_at > 0 && fail_at < 40);
    }
}

/* The label boxes scm_complex.h promises hosts: no two nearer than an
 * eighth of a line, in x or in y. */
static void assert_labels_apart(const scm_complex *c, const double *xy)
{
    size_t n = scm_complex_symbol_count(c), i, j;
    const double h = SCM_LAYOUT_LABEL_HEIGHT;
    for (i = 0; i < n; i++)
        for (j = 0; j < i; j++) {
            size_t ci = 0, cj = 0;
            const unsigned char *p;
            double wi, wj, dx, dy;
            for (p = (const unsigned char *)scm_complex_symbol_name(c, i); *p; p++)
                ci += (*p & 0xC0) != 0x80;
            for (p = (const unsigned char *)scm_complex_symbol_name(c, j); *p; p++)
                cj += (*p & 0xC0) != 0x80;
            wi = (double)(ci < 2 ? 2 : ci) * SCM_LAYOUT_LABEL_CHAR;
            wj = (double)(cj < 2 ? 2 : cj) * SCM_LAYOUT_LABEL_CHAR;
            dx = fabs(xy[2 * i] - xy[2 * j]) - (wi + wj) / 2;
            dy = fabs(xy[2 * i + 1] - xy[2 * j + 1]) - 1.5 * h;
            if (dx < h / 8 && dy < h / 8)
                fail_msg("labels %s and %s overlap: %g, %g apart in x and y (%g needed)",
                         scm_complex_symbol_name(c, i), scm_complex_symbol_name(c, j), dx, dy,
                         h / 8);
        }
}

/* Names never overlap: the cartoon's chain of long names and its mouth,
 * whose symmetric symbols land together, the fern's unfurling chains, names
 * of multibyte characters, a crowd in one simplex, random complexes. */
static void layout_labels_never_overlap(void **unused)
{
    scm_complex *turn = make_complex("front three_quarter side", "front three_quarter|three_quarter side");
    scm_complex *mouth = make_complex("rest smile open frown pout grin laugh sulk cry",
                                      "rest smile open|rest frown pout|smile grin|open grin|"
                                      "grin laugh|frown sulk|pout sulk|sulk cry");
    scm_complex *utf8 = make_complex("\xc3\xa9t\xc3\xa9 hiver printemps automne",
                                     "\xc3\xa9t\xc3\xa9 automne|automne hiver|hiver printemps");
    scm_complex *crowd = make_complex("a b c d e f g h", "a b c d e f g h");
    scm_complex *all[] = {turn, mouth, utf8, crowd};
    test_rng rng = {777};
    double xy[128], again[128];
    size_t i, round;
    (void)unused;
    for (i = 0; i < sizeof all / sizeof *all; i++) {
        size_t n = scm_complex_symbol_count(all[i]);
        expect_ok(scm_complex_layout(all[i], xy, 2 * n, NULL));
        assert_labels_apart(all[i], xy);
        expect_ok(scm_complex_layout(all[i], again, 2 * n, NULL));
        assert_memory_equal(xy, again, 2 * n * sizeof *xy);
        scm_complex_destroy(all[i]);
    }
    for (round = 0; round < 200; round++) {
        scm_complex *c = random_complex(&rng, 40, 6);
        expect_ok(scm_complex_layout(c, xy, 2 * scm_complex_symbol_count(c), NULL));
        assert_labels_apart(c, xy);
        scm_complex_destroy(c);
    }
}

static void random_locate_brute_force(void **unused)
{
    test_rng rng = {12345};
    int round;
    (void)unused;
    for (round = 0; round < 300; round++) {
        scm_complex *c = random_complex(&rng, 12, 4);
        size_t n = scm_complex_symbol_count(c), i, s, got;
        double w[16] = {0};
        size_t support[16], n_support = 0, want = (size_t)-1;
        scm_status st;
        /* A point on a random set of symbols, often not a simplex. */
        for (i = 0; i < n; i++)
            if (rng_below(&rng, 3) == 0)
                support[n_support++] = i;
        if (n_support == 0)
            support[n_support++] = rng_below(&rng, n);
        for (i = 0; i < n_support; i++)
            w[support[i]] = 1.0 / (double)n_support;
        for (s = 0; s < scm_complex_simplex_count(c) && want == (size_t)-1; s++) {
            size_t size, j, k;
            const size_t *syms = scm_complex_simplex_symbols(c, s, &size);
            for (j = 0; j < n_support; j++) {
                for (k = 0; k < size && syms[k] != support[j]; k++)
                    ;
                if (k == size)
                    break;
            }
            if (j == n_support)
                want = s;
        }
        st = scm_complex_locate(c, w, n, 1e-9, &got, NULL);
        if (want == (size_t)-1) {
            assert_int_equal(st, SCM_ERR_NOT_IN_COMPLEX);
        } else {
            assert_int_equal(st, SCM_OK);
            assert_int_equal(got, want);
        }
        scm_complex_destroy(c);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_s1_membership),
        cmocka_unit_test(locate_reasons),
        cmocka_unit_test(queries_and_adjacency),
        cmocka_unit_test(construction_errors),
        cmocka_unit_test(size_limit),
        cmocka_unit_test(allocation_failures),
        cmocka_unit_test(reference_counting),
        cmocka_unit_test(random_locate_brute_force),
        cmocka_unit_test(diagram_layouts),
        cmocka_unit_test(layout_labels_never_overlap),
    };
    return cmocka_run_group_tests_name("complex", tests, NULL, NULL);
}
