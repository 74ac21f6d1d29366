/* test_locale.c: text the library reads and writes does not depend on the
 * host's locale. A GUI toolkit calls setlocale(LC_ALL, ""), and in a
 * German locale printf writes 0,25: state specs, error messages and scene
 * files must still say 0.25 and read it back.
 *
 * It needs a locale whose decimal point is a comma: scripts/test generates
 * de_DE.UTF-8 into build/locale (LOCPATH). Without one it is skipped
 * (exit 77), saying so. */
#include "support.h"

#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if SCM_HAS_JSON
#include <scm/scm_file.h>
#endif

static const char *const comma_locales[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8",
                                            "de_DE", NULL};

static int use_comma_locale(void)
{
    size_t i;
    for (i = 0; comma_locales[i] != NULL; i++)
        if (setlocale(LC_ALL, comma_locales[i]) != NULL &&
            strcmp(localeconv()->decimal_point, ",") == 0)
            return 1;
    setlocale(LC_ALL, "C");
    return 0;
}

static scm_scene *small_scene(void)
{
    scm_scene *sc = NULL;
    scm_complex *c = make_complex("o p q", "o p q");
    expect_ok(scm_scene_create(NULL, &sc, NULL));
    expect_ok(scm_scene_add_factor(sc, "S", c, NULL, NULL));
    scm_complex_destroy(c);
    return sc;
}

static void specs_read_and_write_points(void **unused)
{
    scm_scene *sc = small_scene();
    char spec[256];
    scm_error err;
    (void)unused;
    /* printf itself writes a comma here: the test is real. */
    snprintf(spec, sizeof spec, "%g", 0.25);
    assert_string_equal(spec, "0,25");
    expect_ok(scm_scene_set_spec(sc, "S:o=0.25,p=0.75", NULL));
    expect_ok(scm_scene_get_spec(sc, spec, sizeof spec, NULL, NULL));
    assert_string_equal(spec, "S:o=0.25,p=0.75");
    expect_ok(scm_scene_set_spec(sc, spec, NULL)); /* and reads its own */
    expect_ok(scm_scene_set_spec(sc, "S:o=2.5e-1,p=7.5E-1", NULL));
    expect_ok(scm_scene_get_spec(sc, spec, sizeof spec, NULL, NULL));
    assert_string_equal(spec, "S:o=0.25,p=0.75");
    /* The comma is the spec's separator, never a decimal point. */
    expect_error(&err, scm_scene_set_spec(sc, "S:o=0,25", &err), SCM_ERR_INVALID_ARGUMENT,
                 "S");
    /* Messages print numbers with a point too. */
    expect_error(&err, scm_scene_set_spec(sc, "S:o=0.5,p=0.75", &err),
                 SCM_ERR_NOT_IN_COMPLEX, "1.25");
    scm_scene_destroy(sc);
}

#if SCM_HAS_JSON
static void files_round_trip(void **unused)
{
    static const char doc[] =
        "{\"format\": \"scm-scene\", \"version\": 1, \"factors\": [{\"name\": \"S\", "
        "\"symbols\": [\"o\", \"p\"], \"simplices\": [[\"o\", \"p\"]], "
        "\"state\": {\"o\": 0.25, \"p\": 0.75}}]}";
    scm_file *f = NULL;
    char spec[128];
    (void)unused;
    expect_ok(scm_file_load_buffer(NULL, doc, sizeof doc - 1, "doc", &f, NULL));
    expect_ok(scm_scene_get_spec(scm_file_scene(f), spec, sizeof spec, NULL, NULL));
    assert_string_equal(spec, "S:o=0.25,p=0.75");
    scm_file_destroy(f);
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(specs_read_and_write_points),
#if SCM_HAS_JSON
        cmocka_unit_test(files_round_trip),
#endif
    };
    if (!use_comma_locale()) {
        fprintf(stderr, "test_locale: no locale with a decimal comma here (generate one: "
                        "localedef -i de_DE -f UTF-8 build/locale/de_DE.UTF-8 and set "
                        "LOCPATH); skipped\n");
        return 77;
    }
    return cmocka_run_group_tests(tests, NULL, NULL);
}
