/* test_common.c: status codes, version, names; src/memory_sink.h. */
#include "support.h"

#include <string.h>

static void status_names_and_strings(void **unused)
{
    (void)unused;
    assert_string_equal(scm_status_name(SCM_OK), "SCM_OK");
    assert_string_equal(scm_status_name(SCM_ERR_NO_MEMORY), "SCM_ERR_NO_MEMORY");
    assert_string_equal(scm_status_string(SCM_ERR_NO_MEMORY), "out of memory");
    assert_string_equal(scm_status_name(SCM_ERR_UNSUPPORTED), "SCM_ERR_UNSUPPORTED");
    assert_string_equal(scm_status_name((scm_status)-1), "SCM_UNKNOWN_STATUS");
    assert_string_equal(scm_status_string((scm_status)9999), "unknown status");
    /* The enum is append-only: released values keep their numbers. */
    assert_int_equal(SCM_OK, 0);
    assert_int_equal(SCM_ERR_INVALID_ARGUMENT, 1);
    assert_int_equal(SCM_ERR_NO_MEMORY, 2);
    assert_int_equal(SCM_ERR_SIZE, 3);
    assert_int_equal(SCM_ERR_NOT_FINITE, 4);
    assert_int_equal(SCM_ERR_UNKNOWN_NAME, 5);
    assert_int_equal(SCM_ERR_OUT_OF_RANGE, 6);
    assert_int_equal(SCM_ERR_INVALID_COMPLEX, 7);
    assert_int_equal(SCM_ERR_NOT_IN_COMPLEX, 8);
    assert_int_equal(SCM_ERR_MISMATCH, 9);
    assert_int_equal(SCM_ERR_LIMIT, 10);
    assert_int_equal(SCM_ERR_UNSUPPORTED, 11);
    assert_int_equal(SCM_ERR_NUMERIC, 12);
    assert_int_equal(SCM_ERR_IO, 13);
}

static void every_status_has_text(void **unused)
{
    int s;
    (void)unused;
    for (s = 0; s < (int)SCM__STATUS_END; s++) {
        assert_true(strncmp(scm_status_name((scm_status)s), "SCM_", 4) == 0);
        assert_true(strcmp(scm_status_name((scm_status)s), "SCM_UNKNOWN_STATUS") != 0);
        assert_true(strlen(scm_status_string((scm_status)s)) > 0);
    }
}

static void version(void **unused)
{
    char expected[32];
    (void)unused;
    assert_int_equal(scm_version(), SCM_VERSION);
    assert_int_equal(SCM_VERSION, SCM_VERSION_ENCODE(SCM_VERSION_MAJOR, SCM_VERSION_MINOR,
                                                     SCM_VERSION_MICRO));
    snprintf(expected, sizeof expected, "%d.%d.%d", SCM_VERSION_MAJOR, SCM_VERSION_MINOR,
             SCM_VERSION_MICRO);
    assert_string_equal(scm_version_string(), expected);
    assert_true(SCM_HAS_CAIRO == 0 || SCM_HAS_CAIRO == 1);
    assert_true(SCM_HAS_LAPACKE == 0 || SCM_HAS_LAPACKE == 1);
}

/* Names are checked the same way everywhere; the complex is the simplest
 * place to see it. */
static void name_rules(void **unused)
{
    static const char *const bad[] = {"a b", "a,b", "a;b", "a:b", "a=b", "a{", "a}",
                                      "[a",  "a]",  "\t",  "a\nb"};
    char long_name[SCM_NAME_MAX + 2];
    const size_t one = 1, sym = 0;
    const char *names[1];
    scm_complex *c = NULL;
    scm_error err;
    size_t i;
    (void)unused;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        names[0] = bad[i];
        expect_error(&err, scm_complex_create(NULL, 1, names, 1, &one, &sym, &c, &err),
                     SCM_ERR_INVALID_ARGUMENT, "symbol 0");
    }
    memset(long_name, 'x', sizeof long_name - 1);
    long_name[sizeof long_name - 1] = '\0';
    names[0] = long_name;
    expect_error(&err, scm_complex_create(NULL, 1, names, 1, &one, &sym, &c, &err),
                 SCM_ERR_INVALID_ARGUMENT, "more than 64");
    long_name[SCM_NAME_MAX] = '\0';
    expect_ok(scm_complex_create(NULL, 1, names, 1, &one, &sym, &c, &err));
    scm_complex_destroy(c);
    names[0] = "\xc3\xa9l\xc3\xa8ve-1.2_x"; /* UTF-8 and punctuation are fine */
    expect_ok(scm_complex_create(NULL, 1, names, 1, &one, &sym, &c, &err));
    scm_complex_destroy(c);
}

static void error_message_is_cut_not_overrun(void **unused)
{
    char name[SCM_NAME_MAX + 1];
    const char *names[2];
    const size_t sizes[] = {2};
    const size_t syms[] = {0, 1};
    scm_complex *c = NULL;
    scm_error err;
    (void)unused;
    memset(name, 'n', SCM_NAME_MAX);
    name[SCM_NAME_MAX] = '\0';
    names[0] = name;
    names[1] = name;
    expect_error(&err, scm_complex_create(NULL, 2, names, 1, sizes, syms, &c, &err),
                 SCM_ERR_INVALID_COMPLEX, "both named");
    assert_true(strlen(err.message) < SCM_ERROR_MESSAGE_SIZE);
}

/* src/memory_sink.h, the sink the tests, fuzz targets, scm and the JS glue
 * save into: writes add up, NUL-terminated. */
static void memory_sink_appends(void **unused)
{
    memory_sink b = {NULL, 0, 0};
    (void)unused;
    assert_int_equal(memory_sink_write(&b, (const unsigned char *)"ab", 2), 0);
    assert_int_equal(memory_sink_write(&b, (const unsigned char *)"", 0), 0);
    assert_int_equal(memory_sink_write(&b, (const unsigned char *)"cde", 3), 0);
    assert_int_equal(b.len, 5);
    assert_true(b.cap > b.len);
    assert_string_equal(b.data, "abcde");
    free(b.data);
}

/* A length whose sum with what is held (and the NUL) wraps around a size_t
 * is refused and leaves the sink as it was (the four copies this header
 * replaced computed a wrapped, small size and copied past its end). */
static void memory_sink_refuses_a_length_that_wraps(void **unused)
{
    memory_sink b = {NULL, 0, 0};
    const unsigned char byte = 'x';
    (void)unused;
    assert_int_equal(memory_sink_write(&b, &byte, 1), 0);
    assert_int_not_equal(memory_sink_write(&b, &byte, SIZE_MAX - 1), 0);
    assert_int_not_equal(memory_sink_write(&b, &byte, SIZE_MAX), 0);
    assert_int_equal(b.len, 1);
    assert_string_equal(b.data, "x");
    free(b.data);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(status_names_and_strings),
        cmocka_unit_test(every_status_has_text),
        cmocka_unit_test(version),
        cmocka_unit_test(name_rules),
        cmocka_unit_test(error_message_is_cut_not_overrun),
        cmocka_unit_test(memory_sink_appends),
        cmocka_unit_test(memory_sink_refuses_a_length_that_wraps),
    };
    return cmocka_run_group_tests_name("common", tests, NULL, NULL);
}
